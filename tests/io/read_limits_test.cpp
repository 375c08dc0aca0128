// The readers' resource limits (docs/FUZZING.md, "Limits"): a file whose header claims more
// than it can hold (a 10^9-pixel image, a 65535^3 volume) is refused, naming the file, before
// anything of that size is allocated; scene text too long or nested too deep is refused
// before it is parsed; the bound on a file's decoded texels is what io_util.h states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "clouds/image_io.h"
#include "clouds/scene.h"
#include "io/io_util.h"
#include "io/tga.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using testing::expectError;

class ReadLimits : public testing::ScratchDir {};

// Offset of `marker` in `bytes` (the test fails if it is not there).
size_t find(const std::vector<uint8_t>& bytes, const std::string& marker) {
  const auto it = std::search(bytes.begin(), bytes.end(), marker.begin(), marker.end());
  EXPECT_NE(it, bytes.end()) << marker;
  return size_t(it - bytes.begin());
}
void put32le(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}
void put32be(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * (3 - i)));
}
// PNG's chunk checksum (CRC-32 of ISO 3309), so that a patched IHDR still reads as intact.
uint32_t crc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// A small EXR whose data window is patched to claim width x height pixels (max corner moved).
std::vector<uint8_t> exrClaiming(const std::filesystem::path& p, uint32_t width, uint32_t height) {
  writeImageExr(p, ImageF(4, 4, 1));
  std::vector<uint8_t> b = testing::fileBytes(p);
  const size_t box = find(b, std::string("dataWindow\0box2i\0", 17)) + 17 + 4;  // past the size
  put32le(b, box + 8, width - 1);
  put32le(b, box + 12, height - 1);
  return b;
}

TEST_F(ReadLimits, ExrClaimingABillionPixelsIsRefused) {
  const auto p = path("huge.exr");
  testing::writeBytes(p, exrClaiming(p, 40000, 25000));
  for (const auto& read : std::vector<std::function<void()>>{[&] { (void)readImageF(p); },
                                                             [&] { (void)readExrWindow(p); },
                                                             [&] { (void)readImageMetadata(p); }})
    expectError(read, {p.string(), "data window 40000x25000 is too large for the file's"});
  // past INT_MAX a side, whatever the file size
  testing::writeBytes(p, exrClaiming(p, 0x80000000u, 1));
  expectError([&] { (void)readImageF(p); }, {p.string(), "pixels a side"});
}

TEST_F(ReadLimits, ExrVolumeClaiming65535CubedIsRefused) {
  // the layout attributes claim a 65535^3 volume over 4x4 texels
  const Metadata claims = {{"libclouds:kind", "volume"},       {"libclouds:width", "65535"},
                           {"libclouds:height", "65535"},      {"libclouds:depth", "65535"},
                           {"libclouds:channels", "1"},        {"libclouds:atlasColumns", "256"}};
  const auto p = path("v.exr");
  writeLayeredExr(p, 4, 4, {{"", {"Y"}, std::vector<float>(16, 0.5f)}}, claims);
  expectError([&] { (void)readVolumeExr(p); }, {p.string(), "the attributes say 16776960x16776960"});
  expectError([&] { (void)readVolume8(p); }, {p.string(), "the attributes say"});
  // and a data window as large as that atlas
  testing::writeBytes(p, exrClaiming(p, 65535u * 16, 65535u * 16));
  expectError([&] { (void)readVolumeExr(p); }, {p.string(), "too large for the file's"});
}

TEST_F(ReadLimits, TgaClaiming65535SquaredIsRefused) {
  for (const int type : {2, 10}) {  // uncompressed, RLE
    std::vector<uint8_t> b = io::encodeTga(testing::randomImage8(2, 2, 4, 1), "x");
    b[2] = uint8_t(type);
    b[12] = b[13] = b[14] = b[15] = 0xff;
    const auto p = path("huge" + std::to_string(type) + ".tga");
    testing::writeBytes(p, b);
    expectError([&] { (void)readImage8(p); }, {p.string(), "truncated"});
  }
  // a 255^3 slice volume's header over a few bytes
  std::vector<uint8_t> b = io::encodeTga(testing::randomImage8(2, 2, 4, 1), "x");
  put32le(b, 12, 65025u | (255u << 16));
  const auto p = path("v.tga");
  testing::writeBytes(p, b);
  expectError([&] { (void)readVolume8(p); }, {p.string(), "truncated"});
  expectError([&] { (void)readVolume8(p, {.unityLoaderShift = true}); }, {p.string(), "truncated"});
}

TEST_F(ReadLimits, PngClaimingABillionPixelsIsRefused) {
  const auto p = path("huge.png");
  writePng(p, testing::randomImage8(2, 2, 1, 3));
  std::vector<uint8_t> b = testing::fileBytes(p);
  const size_t ihdr = find(b, "IHDR");  // type, then width, height, ..., then the CRC
  put32be(b, ihdr + 4, 40000);
  put32be(b, ihdr + 8, 25000);
  put32be(b, ihdr + 4 + 13, crc32(&b[ihdr], 4 + 13));
  testing::writeBytes(p, b);
  expectError([&] { (void)readImage8(p); }, {p.string(), "image 40000x25000x1 is too large for the file's"});
  expectError([&] { (void)readImageF(p); }, {p.string(), "too large"});
}

TEST_F(ReadLimits, DecodedTexelsAreBoundByTheFileSize) {
  const auto p = path("f.bin");
  testing::writeBytes(p, std::vector<uint8_t>(1000, 7));
  const double bound = io::kReadAllowanceValues + io::kValuesPerFileByte * 1000;
  io::checkDecodedSize("cannot read", p, bound, "the texels");  // at the bound: allowed
  expectError([&] { io::checkDecodedSize("cannot read", p, bound + 1, "the texels"); },
              {"cannot read '" + p.string() + "': the texels is too large for the file's 1000 bytes"});
  // a file with no size (missing, a device) gets the allowance alone
  io::checkDecodedSize("cannot read", path("missing"), io::kReadAllowanceValues, "x");
  expectError([&] { io::checkDecodedSize("cannot read", path("missing"), io::kReadAllowanceValues + 1, "x"); },
              {"missing"});
}

TEST_F(ReadLimits, SceneNestedTooDeepIsRefusedBeforeParsing) {
  // well-formed, and deep enough to overflow the stack where the error message describes the
  // value (recursively, as nlohmann::json copies and prints values): a crash before the limit
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expectError([&] { (void)parseScene(deep, "deep.json"); }, {"deep.json", "nested deeper than 64 levels"});
  expectError([&] { (void)parseScene(R"({"camera": {"position": )" + deep + "}}", "deep.json"); },
              {"deep.json", "nested deeper than 64 levels (at byte"});
  // 64 levels are parsed (and refused for what they say, not for their depth)
  const std::string allowed = R"({"clouds": )" + std::string(63, '[') + std::string(63, ']') + "}";
  expectError([&] { (void)parseScene(allowed, "s.json"); }, {"clouds: expected an object"});
  // brackets inside strings are text
  const Scene s = parseScene(R"({"textures": {"shape": ")" + std::string(1000, '[') + R"(\"{"}})", "s.json");
  EXPECT_EQ(s.textures.shape, std::string(1000, '[') + "\"{");
}

TEST_F(ReadLimits, SceneLargerThanTheLimitIsRefused) {
  const std::string big = "{" + std::string(kMaxSceneBytes, ' ') + "}";
  expectError([&] { (void)parseScene(big, "big.json"); }, {"big.json", "bytes of JSON, more than a scene may have"});
  testing::writeBytes(path("big.json"), std::vector<uint8_t>(big.begin(), big.end()));
  expectError([&] { (void)loadScene(path("big.json")); }, {path("big.json").string(), "more than a scene may have"});
  // a device that never ends is read up to the limit, not to the end
  if (std::filesystem::exists("/dev/zero"))
    expectError([&] { (void)loadScene("/dev/zero"); }, {"/dev/zero", "more than a scene may have"});
  // at the limit: parsed
  const std::string most = "{" + std::string(kMaxSceneBytes - 2, ' ') + "}";
  EXPECT_EQ(parseScene(most).width, demoScene().width);
}

}  // namespace
}  // namespace clouds
