// Float EXR images and layered plates: bit-exact round trips, layout, metadata, corrupt files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "clouds/image_io.h"
#include "common/same_bits.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using testing::expectError;

// Floats that a lossy or converting path would change: negatives, tiny, huge, -0, inf.
std::vector<float> awkwardFloats(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-3.f, 3.f);
  std::vector<float> v(n);
  for (auto& x : v) x = u(rng);
  const float special[] = {0.f, -0.f, 1e-40f, std::numeric_limits<float>::max(), 1.f / 3.f,
                           std::numeric_limits<float>::infinity(), 65504.5f, 1.0000001f};
  for (size_t i = 0; i < n && i < std::size(special); ++i) v[i * 3 % n] = special[i];
  return v;
}
using test::sameBits;

class Exr : public testing::ScratchDir {};

TEST_F(Exr, ImageRoundTripIsBitExact) {
  for (int c : {1, 2, 3, 4, 6}) {
    ImageF img(9, 4, c);
    img.texels = awkwardFloats(img.texels.size(), 30 + c);
    const auto p = path("img" + std::to_string(c) + ".exr");
    writeImageExr(p, img, {{"note", "round trip"}});
    const ImageF back = readImageF(p);
    EXPECT_EQ(back.width, 9);
    EXPECT_EQ(back.height, 4);
    EXPECT_EQ(back.channels, c);
    EXPECT_TRUE(sameBits(back.texels, img.texels)) << c << " channels";
    EXPECT_EQ(readImageMetadata(p).at("note"), "round trip");
  }
}

TEST_F(Exr, ImageIsStoredTopRowFirstWithViewerChannelNames) {
  // Row 0 (bottom) of a texture is the last row of the EXR: the main layer of the same
  // file read as a plate (row 0 = top) shows it last.
  ImageF img(2, 3, 4);
  for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = float(i);
  writeImageExr(path("o.exr"), img);
  int w = 0, h = 0;
  const ExrLayer main = readExrLayer(path("o.exr"), "", &w, &h);
  EXPECT_EQ(main.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
  ASSERT_EQ(h, 3);
  EXPECT_EQ(main.pixels[(2 * 2 + 0) * 4 + 0], img.at(0, 0, 0));  // plate row 2 = texture row 0
  EXPECT_EQ(main.pixels[0], img.at(0, 2, 0));
  ImageF grey(2, 2, 1);
  writeImageExr(path("y.exr"), grey);
  EXPECT_EQ(readExrLayer(path("y.exr"), "", nullptr, nullptr).channels, std::vector<std::string>{"Y"});
  // 8-bit read of a float file: saturated and rounded to nearest.
  ImageF q(3, 1, 1);
  q.texels = {-1.f, 0.5f, 2.f};
  writeImageExr(path("q.exr"), q);
  EXPECT_EQ(readImage8(path("q.exr")).texels, (std::vector<uint8_t>{0, 128, 255}));
}

TEST_F(Exr, LayeredPlateRoundTripsWithMetadata) {
  const int w = 5, h = 3;
  std::vector<ExrLayer> layers = {{"", {"R", "G", "B", "A"}, awkwardFloats(w * h * 4, 1)},
                                  {"depth", {"Z"}, awkwardFloats(w * h, 2)},
                                  {"transmittance", {"R", "G", "B"}, awkwardFloats(w * h * 3, 3)}};
  const Metadata md = {{"libclouds:scene", "scenes/demo.json"}, {"libclouds:version", "0.1.0"}, {"empty", ""}};
  writeLayeredExr(path("plate.exr"), w, h, layers, md);
  for (const ExrLayer& layer : layers) {
    int rw = 0, rh = 0;
    Metadata rmd;
    const ExrLayer back = readExrLayer(path("plate.exr"), layer.name, &rw, &rh, &rmd);
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
    EXPECT_EQ(back.name, layer.name);
    EXPECT_EQ(back.channels, layer.channels);
    EXPECT_TRUE(sameBits(back.pixels, layer.pixels)) << "layer '" << layer.name << "'";
    for (const auto& [k, v] : md) EXPECT_EQ(rmd.count(k) ? rmd.at(k) : "<missing>", v) << k;
  }
  // The main layer is what a plain float read sees, flipped to row 0 = bottom.
  const ImageF main = readImageF(path("plate.exr"));
  ASSERT_EQ(main.channels, 4);
  EXPECT_EQ(main.at(0, h - 1, 0), layers[0].pixels[0]);
  // Channels come back R, G, B, A first, then by name, whatever order they were written in.
  writeLayeredExr(path("order.exr"), 1, 1, {{"x", {"A", "Z", "R"}, {1.f, 2.f, 3.f}}});
  const ExrLayer x = readExrLayer(path("order.exr"), "x", nullptr, nullptr);
  EXPECT_EQ(x.channels, (std::vector<std::string>{"R", "A", "Z"}));
  EXPECT_EQ(x.pixels, (std::vector<float>{3.f, 1.f, 2.f}));
}

TEST_F(Exr, PlateErrorsNameTheFile) {
  const auto p = path("bad.exr");
  expectError([&] { writeLayeredExr(p, 2, 2, {{"", {"R"}, {1.f, 2.f, 3.f}}}); }, {p.string(), "expected 4"});
  expectError([&] { writeLayeredExr(p, 1, 1, {{"a", {"R.x"}, {1.f}}}); }, {p.string(), "channel name"});
  expectError([&] { writeLayeredExr(p, 1, 1, {{"", {"R"}, {1.f}}, {"", {"R"}, {1.f}}}); }, {p.string(), "duplicate"});
  expectError([&] { writeLayeredExr(p, 1, 1, {{"", {"R"}, {1.f}}}, {{"compression", "none"}}); },
              {p.string(), "reserved"});
  expectError([&] { writeLayeredExr(p, 0, 1, {}); }, {p.string()});
  EXPECT_TRUE(listing().empty());
  writeLayeredExr(path("ok.exr"), 1, 1, {{"", {"R"}, {1.f}}});
  expectError([&] { readExrLayer(path("ok.exr"), "nope", nullptr, nullptr); }, {"ok.exr", "no layer 'nope'"});
}

TEST_F(Exr, TruncatedAndGarbageFilesThrowNamingTheFile) {
  ImageF img(64, 64, 4);
  img.texels = awkwardFloats(img.texels.size(), 9);
  writeImageExr(path("full.exr"), img);
  const size_t size = std::filesystem::file_size(path("full.exr"));
  for (size_t keep : {size - 7, size / 2, size_t(40), size_t(3)}) {
    const auto p = path("cut" + std::to_string(keep) + ".exr");
    testing::writeTruncated(path("full.exr"), p, keep);
    expectError([&] { readImageF(p); }, {p.string()});
    expectError([&] { readExrLayer(p, "", nullptr, nullptr); }, {p.string()});
    expectError([&] { readVolumeExr(p); }, {p.string()});
  }
  // Valid magic number, garbage after it.
  std::vector<uint8_t> junk = testing::fileBytes(path("full.exr"));
  std::mt19937 rng(1);
  for (size_t i = 8; i < junk.size(); ++i) junk[i] = uint8_t(rng());
  testing::writeBytes(path("junk.exr"), junk);
  expectError([&] { readImageF(path("junk.exr")); }, {path("junk.exr").string()});
}

}  // namespace
}  // namespace clouds
