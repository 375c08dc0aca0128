// 2D images through OpenImageIO: the seed PNG/JPG textures, orientation, PNG metadata and
// corrupt files; the OpenImageIO plugin loaded only when a format needs it.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "clouds/image_io.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using testing::expectError;
using testing::seedAsset;
using testing::writeBytes;

// ---- a PNG written by hand (zlib "stored" blocks), independent of any PNG library ----

uint32_t crc32(const uint8_t* p, size_t n, uint32_t crc = 0) {
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}
void putBe32(std::vector<uint8_t>& b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(v >> s));
}
void putChunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& data) {
  putBe32(png, uint32_t(data.size()));
  std::vector<uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  putBe32(png, crc32(body.data(), body.size()));
}
// An 8-bit RGB PNG whose rows are given top row first, as PNG stores them.
std::vector<uint8_t> handMadePng(int w, int h, const std::vector<uint8_t>& rgbTopFirst) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  putBe32(ihdr, uint32_t(w));
  putBe32(ihdr, uint32_t(h));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, filter 0, no interlace
  putChunk(png, "IHDR", ihdr);
  std::vector<uint8_t> raw;  // each row: filter type 0, then the pixels
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgbTopFirst.begin() + y * w * 3, rgbTopFirst.begin() + (y + 1) * w * 3);
  }
  std::vector<uint8_t> z = {0x78, 0x01, 0x01, uint8_t(raw.size() & 0xff), uint8_t(raw.size() >> 8),
                            uint8_t(~raw.size() & 0xff), uint8_t((~raw.size() >> 8) & 0xff)};
  z.insert(z.end(), raw.begin(), raw.end());
  uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  putBe32(z, (b << 16) | a);
  putChunk(png, "IDAT", z);
  putChunk(png, "IEND", {});
  return png;
}

class Image : public testing::ScratchDir {};

TEST_F(Image, SeedTexturesHaveTheirSizesAndChannels) {
  struct Expect {
    const char* name;
    int w, h, c;
  };
  for (const Expect& e : {Expect{"blueNoise.png", 512, 512, 4}, Expect{"weather1.png", 435, 434, 4},
                          Expect{"weather2.png", 435, 434, 3}, Expect{"weather3.png", 472, 460, 4},
                          Expect{"wispyClouds.jpg", 2048, 1024, 3}, Expect{"look-reference-sky.png", 717, 404, 4},
                          Expect{"look-reference-terrain.png", 707, 404, 3}}) {
    const Image8 img = readImage8(seedAsset(e.name));
    EXPECT_EQ(img.width, e.w) << e.name;
    EXPECT_EQ(img.height, e.h) << e.name;
    EXPECT_EQ(img.channels, e.c) << e.name;
    EXPECT_EQ(img.texels.size(), size_t(e.w) * e.h * e.c) << e.name;
  }
}

TEST_F(Image, BlueNoiseKeepsItsColourChannelsUnpremultiplied) {
  // R = G = B in the file; a premultiplying reader would break that wherever alpha < 255.
  const Image8 img = readImage8(seedAsset("blueNoise.png"));
  size_t unequal = 0;
  double sum = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      unequal += img.at(x, y, 0) != img.at(x, y, 1) || img.at(x, y, 0) != img.at(x, y, 2);
      sum += img.at(x, y, 0);
    }
  EXPECT_EQ(unequal, 0u);
  EXPECT_NEAR(sum / (512.0 * 512.0), 127.5, 2.0);  // a uniform histogram
}

TEST_F(Image, FloatAndByteReadsAgree) {
  const Image8 b = readImage8(seedAsset("weather2.png"));
  const ImageF f = readImageF(seedAsset("weather2.png"));
  ASSERT_EQ(f.texels.size(), b.texels.size());
  for (size_t i = 0; i < b.texels.size(); i += 97) EXPECT_EQ(f.texels[i], float(b.texels[i]) / 255.f);
}

TEST_F(Image, PngTopRowIsReadAsTheLastRow) {
  // 2x3 picture, rows top first: the bottom-left pixel is (7, 8, 9).
  const std::vector<uint8_t> rgb = {1, 2, 3, 4, 5, 6,  //
                                    10, 11, 12, 13, 14, 15,  //
                                    7, 8, 9, 16, 17, 18};
  writeBytes(path("hand.png"), handMadePng(2, 3, rgb));
  const Image8 img = readImage8(path("hand.png"));
  ASSERT_EQ(img.width, 2);
  ASSERT_EQ(img.height, 3);
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(img.at(0, 0, 0), 7);
  EXPECT_EQ(img.at(0, 0, 2), 9);
  EXPECT_EQ(img.at(1, 0, 0), 16);
  EXPECT_EQ(img.at(0, 2, 0), 1);  // the top row
  EXPECT_EQ(img.at(1, 1, 1), 14);
}

TEST_F(Image, PngAndTgaWritersAgreeOnOrientation) {
  const Image8 img = testing::randomImage8(5, 4, 3, 11);
  writePng(path("a.png"), img);
  writeTga(path("a.tga"), img);
  EXPECT_EQ(readImage8(path("a.png")).texels, img.texels);
  EXPECT_EQ(readImage8(path("a.tga")).texels, img.texels);
}

TEST_F(Image, PngRoundTripsEveryChannelCountAndMetadata) {
  for (int c = 1; c <= 4; ++c) {
    Image8 img = testing::randomImage8(6, 3, c, 20 + c);
    if (c == 2 || c == 4)  // including alpha 0, where a premultiplying path would lose colour
      for (int x = 0; x < 6; ++x) img.at(x, 1, c - 1) = 0;
    std::string name = "m";  // (not "m" + std::to_string(c): GCC 12 warns falsely, -Wrestrict)
    name += char('0' + c);
    const auto p = path(name + ".png");
    writePng(p, img, {{"libclouds:scene", "demo"}, {"seed", "42"}});
    const Image8 back = readImage8(p);
    EXPECT_EQ(back.channels, c);
    EXPECT_EQ(back.texels, img.texels) << c << " channels";
    const Metadata md = readImageMetadata(p);
    EXPECT_EQ(md.count("libclouds:scene") ? md.at("libclouds:scene") : "", "demo");
    EXPECT_EQ(md.count("seed") ? md.at("seed") : "", "42");
  }
  EXPECT_EQ(listing().size(), 4u);  // no temporaries left
}

// Our PNG encoder (io/png.h) against OpenImageIO's decoder: rows that favour each of the five
// filters (flat, ramps across and down, noise), UTF-8 text, and a key PNG cannot hold.
TEST_F(Image, PngEncoderFiltersTextAndBadKeys) {
  for (int c : {1, 3, 4}) {
    Image8 img(97, 40, c);
    const Image8 noise = testing::randomImage8(97, 40, c, 7);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 97; ++x)
        for (int k = 0; k < c; ++k) {
          const int band = y / 8;  // flat, x ramp, y ramp, diagonal, noise
          img.at(x, y, k) = uint8_t(band == 0 ? 200 : band == 1 ? 3 * x + k : band == 2 ? 5 * y : band == 3 ? x + 2 * y
                                                                                                         : noise.at(x, y, k));
        }
    const auto p = path("f" + std::string(1, char('0' + c)) + ".png");
    writePng(p, img, {{"libclouds:note", "Wolke \u2601 caf\u00e9"}});
    EXPECT_EQ(readImage8(p).texels, img.texels) << c << " channels";
    EXPECT_EQ(readImageMetadata(p).at("libclouds:note"), "Wolke \u2601 caf\u00e9");
  }
  const auto bad = path("bad.png");
  expectError([&] { writePng(bad, Image8(2, 2, 1), {{std::string(80, 'k'), "v"}}); }, {bad.string(), "PNG keyword"});
  expectError([&] { writePng(bad, Image8(2, 2, 1), {{" lead", "v"}}); }, {bad.string(), "PNG keyword"});
  EXPECT_FALSE(std::filesystem::exists(bad));
}

TEST_F(Image, CorruptPngAndJpgThrowNamingTheFile) {
  // Garbage with a .png name.
  std::vector<uint8_t> garbage(4000);
  std::mt19937 rng(5);
  for (auto& g : garbage) g = uint8_t(rng());
  writeBytes(path("garbage.png"), garbage);
  expectError([&] { readImage8(path("garbage.png")); }, {path("garbage.png").string()});
  // A real PNG signature and header followed by garbage.
  std::vector<uint8_t> png = testing::fileBytes(seedAsset("weather2.png"));
  for (size_t i = 100; i < png.size(); ++i) png[i] = uint8_t(rng());
  writeBytes(path("scrambled.png"), png);
  expectError([&] { readImage8(path("scrambled.png")); }, {path("scrambled.png").string()});
  expectError([&] { readImageF(path("scrambled.png")); }, {path("scrambled.png").string()});
  // Files cut in half.
  testing::writeTruncated(seedAsset("blueNoise.png"), path("half.png"), 392823 / 2);
  expectError([&] { readImage8(path("half.png")); }, {path("half.png").string()});
  testing::writeTruncated(seedAsset("wispyClouds.jpg"), path("half.jpg"), 113758 / 2);
  expectError([&] { readImage8(path("half.jpg")); }, {path("half.jpg").string()});
}

TEST_F(Image, MissingFilesSayNoSuchFile) {
  const auto p = path("nothere.png");
  for (auto read : {+[](const std::filesystem::path& q) { (void)readImage8(q); },
                    +[](const std::filesystem::path& q) { (void)readImageF(q); },
                    +[](const std::filesystem::path& q) { (void)readImageMetadata(q); },
                    +[](const std::filesystem::path& q) { (void)readVolume8(q); },
                    +[](const std::filesystem::path& q) { (void)readVolumeExr(q); },
                    +[](const std::filesystem::path& q) { (void)readExrLayer(q, "", nullptr, nullptr); }})
    expectError([&] { read(p); }, {"cannot open '" + p.string() + "'", "No such file"});
  expectError([&] { readImage8(dir_); }, {dir_.string(), "directory"});
}

TEST_F(Image, PngWriterRefusesBadImages) {
  expectError([&] { writePng(path("e.png"), Image8()); }, {"e.png", "empty"});
  expectError([&] { writePng(path("c.png"), Image8(2, 2, 6)); }, {"c.png", "channels"});
  EXPECT_TRUE(listing().empty());
}

// Whether the process has OpenImageIO's library mapped.
bool oiioMapped() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("libOpenImageIO") != std::string::npos) return true;
  return false;
}

TEST_F(Image, OpenImageIOIsLoadedOnlyWhenAFormatNeedsIt) {
  // ctest runs each test in its own process, where nothing has loaded it yet; in one
  // process running many tests an earlier one may have
  if (::testing::UnitTest::GetInstance()->test_to_run_count() > 1 && oiioMapped())
    GTEST_SKIP() << "OpenImageIO already loaded by an earlier test in this process";
  ASSERT_FALSE(oiioMapped()) << "libclouds or the test binary links OpenImageIO (it must load it on demand)";
  Image8 img(3, 2, 3);
  for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = uint8_t(40 * i);
  // EXR and TGA are libclouds' own, and so is writing PNG: no OpenImageIO
  writeTga(path("a.tga"), img);
  EXPECT_EQ(readImage8(path("a.tga")).texels, img.texels);
  ImageF f(3, 2, 1);
  writeImageExr(path("a.exr"), f);
  EXPECT_EQ(readImage8(path("a.exr")).width, 3);
  writePng(path("a.png"), img, {{"libclouds:scene", "demo"}});
  EXPECT_FALSE(oiioMapped());
  // reading PNG goes through the plugin, which brings OpenImageIO in
  EXPECT_EQ(readImage8(path("a.png")).texels, img.texels);
  EXPECT_TRUE(oiioMapped());
}

}  // namespace
}  // namespace clouds
