// EXR compressions, stored pixel types and threads: the lossless methods give back every bit,
// the lossy ones change only what they document, half and uint channels are rounded as
// documented and typed so in the header, and the bytes do not depend on the thread count.
#include <gtest/gtest.h>

#include <OpenEXR/ImfThreading.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "clouds/image_io.h"
#include "common/same_bits.h"
#include "exr_header.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using test::sameBits;
using testing::expectError;

constexpr ExrCompression kAll[] = {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips,
                                   ExrCompression::Zip,  ExrCompression::Piz, ExrCompression::B44,
                                   ExrCompression::Dwaa};

// A smooth cloud-like field with noise, the kind of image the lossy methods are built for,
// plus the special values any lossless path must keep (NaN, infinities, -0, denormals).
std::vector<float> plateLike(int w, int h, int channels, uint32_t seed, bool specials) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.01f, 0.01f);
  std::vector<float> v(size_t(w) * h * channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        v[(size_t(y) * w + x) * channels + c] =
            0.5f + 0.4f * std::sin(0.11f * x + 0.07f * y + float(c)) + noise(rng);
  if (specials) {
    const float s[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(), -0.f, 1e-40f, std::numeric_limits<float>::max(),
                       1.f / 3.f, 1.0000001f};
    for (size_t i = 0; i < std::size(s); ++i) v[(i * 7919) % v.size()] = s[i];
  }
  return v;
}

class ExrCompressionTest : public testing::ScratchDir {
 protected:
  static constexpr int w = 67, h = 45;  // ragged against 16-line and 32-line blocks, and 4x4 B44 tiles
};

TEST_F(ExrCompressionTest, NamesRoundTripAndUnknownNamesAreRefused) {
  for (ExrCompression c : kAll) EXPECT_EQ(parseExrCompression(exrCompressionName(c)), c);
  EXPECT_STREQ(exrCompressionName(ExrCompression::Dwaa), "dwaa");
  for (ExrCompression c : kAll)
    EXPECT_EQ(exrCompressionIsLossless(c), c != ExrCompression::B44 && c != ExrCompression::Dwaa)
        << exrCompressionName(c);
  expectError([] { parseExrCompression("lzw"); }, {"'lzw'", "zip", "piz", "dwaa"});
  expectError([] { parseExrCompression("ZIP"); }, {"'ZIP'"});
  expectError([] { parseExrCompression(""); }, {"''"});
}

// Every lossless method gives back the bits of every FLOAT, HALF and UINT channel, and the
// header names the method that was asked for.
TEST_F(ExrCompressionTest, LosslessMethodsRoundTripBitForBit) {
  std::vector<ExrLayer> layers = {{"", {"R", "G", "B", "A"}, plateLike(w, h, 4, 1, true)},
                                  {"cloud_distance", {"Z"}, plateLike(w, h, 1, 2, true)},
                                  {"transmittance", {"Y"}, plateLike(w, h, 1, 3, false), ExrPixelType::Half},
                                  {"samples", {"Y"}, std::vector<float>(size_t(w) * h), ExrPixelType::Uint}};
  for (size_t i = 0; i < layers[3].pixels.size(); ++i) layers[3].pixels[i] = float((i * 2654435761u) % 100000);
  // Halves that are exact: the round trip then shows the compression alone.
  for (float& v : layers[2].pixels) v = std::ldexp(std::round(std::ldexp(v, 10)), -10);
  int k = 0;
  for (ExrCompression c : kAll) {
    if (!exrCompressionIsLossless(c)) continue;
    SCOPED_TRACE(exrCompressionName(c));
    const auto p = path(std::string(exrCompressionName(c)) + ".exr");
    writeLayeredExr(p, w, h, layers, {{"k", "v"}}, {c, 0});
    EXPECT_EQ(testing::readExrHeader(p).compression, testing::imfCompressionOf(c));
    ++k;
    for (const ExrLayer& layer : layers) {
      const ExrLayer back = readExrLayer(p, layer.name, nullptr, nullptr);
      EXPECT_EQ(back.type, layer.type) << "layer '" << layer.name << "'";
      EXPECT_TRUE(sameBits(back.pixels, layer.pixels)) << "layer '" << layer.name << "'";
    }
  }
  EXPECT_EQ(k, 5);
}

// B44 compresses HALF channels only (lossily) and stores FLOAT ones as they are; DWAA rounds
// R, G, B and Y to half and quantises them, and keeps A and the other channels (Z) exact.
TEST_F(ExrCompressionTest, LossyMethodsChangeOnlyWhatTheyDocument) {
  const std::vector<ExrLayer> layers = {{"", {"R", "G", "B", "A"}, plateLike(w, h, 4, 4, false)},
                                        {"cloud_distance", {"Z"}, plateLike(w, h, 1, 5, true)},
                                        {"transmittance", {"Y"}, plateLike(w, h, 1, 6, false), ExrPixelType::Half}};
  auto maxError = [](const std::vector<float>& a, const std::vector<float>& b, size_t stride, size_t offset) {
    double m = 0;
    for (size_t i = offset; i < a.size(); i += stride) m = std::max(m, std::fabs(double(a[i]) - double(b[i])));
    return m;
  };
  for (ExrCompression c : {ExrCompression::B44, ExrCompression::Dwaa}) {
    SCOPED_TRACE(exrCompressionName(c));
    const auto p = path(std::string(exrCompressionName(c)) + ".exr");
    writeLayeredExr(p, w, h, layers, {}, {c, 0});
    const ExrLayer rgba = readExrLayer(p, "", nullptr, nullptr);
    const ExrLayer z = readExrLayer(p, "cloud_distance", nullptr, nullptr);
    const ExrLayer t = readExrLayer(p, "transmittance", nullptr, nullptr);
    EXPECT_TRUE(sameBits(z.pixels, layers[1].pixels));  // Z: never touched
    const double alphaError = maxError(rgba.pixels, layers[0].pixels, 4, 3);
    const double colourError = maxError(rgba.pixels, layers[0].pixels, 4, 0);
    const double matteError = maxError(t.pixels, layers[2].pixels, 1, 0);
    EXPECT_EQ(alphaError, 0.0);
    if (c == ExrCompression::B44) {
      EXPECT_TRUE(sameBits(rgba.pixels, layers[0].pixels));  // FLOAT: stored raw
    } else {
      EXPECT_GT(colourError, 0.0);  // lossy on the FLOAT colour channels
      EXPECT_LT(colourError, 0.1);  // yet an image of the same plate
    }
    EXPECT_GT(matteError, 1e-3);    // lossy beyond half's own rounding (2^-11)
    EXPECT_LT(matteError, 0.1);
  }
}

TEST_F(ExrCompressionTest, HalfAndUintAreRoundedAsDocumentedAndTypedInTheHeader) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> in = {0.f, 1.f / 3.f, 1.f + 0x1p-11f, 1.f + 0x3p-11f, 65504.f, 70000.f, -2.5f, 1e-8f, nan};
  const std::vector<float> counts = {0.f, 2.5f, 3.5f, 7.49f, -3.f, nan, 1e10f, 4294967040.f, 1.f};
  const int n = int(in.size());
  writeLayeredExr(path("t.exr"), n, 1,
                  {{"h", {"Y"}, in, ExrPixelType::Half},
                   {"u", {"Y"}, counts, ExrPixelType::Uint},
                   {"f", {"Z"}, in},
                   {"m", {"Y"}, in, ExrPixelType::Half},
                   {"m", {"Z"}, counts, ExrPixelType::Uint}});
  const testing::ExrHeader header = testing::readExrHeader(path("t.exr"));
  EXPECT_EQ(header.channels.at("h.Y"), Imf::HALF);
  EXPECT_EQ(header.channels.at("u.Y"), Imf::UINT);
  EXPECT_EQ(header.channels.at("f.Z"), Imf::FLOAT);
  EXPECT_EQ(header.channels.size(), 5u);
  const ExrLayer h = readExrLayer(path("t.exr"), "h", nullptr, nullptr);
  EXPECT_EQ(h.type, ExrPixelType::Half);
  // binary16 to nearest (1/3 to 1365 * 2^-12), ties to even (above 1 the step is 2^-10: 1 +
  // 2^-11 goes down to 1, 1 + 3 * 2^-11 up to 1 + 2^-9), overflow to infinity, underflow to 0.
  const std::vector<float> halfExpected = {0.f,    0.333251953125f, 1.f, 1.f + 0x1p-9f, 65504.f,
                                           std::numeric_limits<float>::infinity(), -2.5f, 0.f};
  for (size_t i = 0; i < halfExpected.size(); ++i) EXPECT_EQ(h.pixels[i], halfExpected[i]) << i;
  EXPECT_TRUE(std::isnan(h.pixels[8]));
  const ExrLayer u = readExrLayer(path("t.exr"), "u", nullptr, nullptr);
  EXPECT_EQ(u.type, ExrPixelType::Uint);
  // ties to even, negatives and NaN to 0, saturated at 2^32 - 1 (read back as the float nearest it)
  EXPECT_EQ(u.pixels, (std::vector<float>{0.f, 2.f, 4.f, 7.f, 0.f, 0.f, 4294967295.f, 4294967040.f, 1.f}));
  EXPECT_EQ(readExrLayer(path("t.exr"), "f", nullptr, nullptr).type, ExrPixelType::Float);
  // A layer whose channels differ in type reads as Float, each channel converted from its own.
  const ExrLayer m = readExrLayer(path("t.exr"), "m", nullptr, nullptr);
  EXPECT_EQ(header.channels.at("m.Y"), Imf::HALF);
  EXPECT_EQ(m.type, ExrPixelType::Float);
  ASSERT_EQ(m.channels, (std::vector<std::string>{"Y", "Z"}));
  EXPECT_EQ(m.pixels[2 * 1], h.pixels[1]);
  EXPECT_EQ(m.pixels[2 * 2 + 1], u.pixels[2]);
}

// OpenEXR compresses the line blocks on several threads and writes them in order: the file's
// bytes are those of a one-thread write, whatever the thread count and whatever the pool
// already holds (it grows for a write that asks for more and never shrinks).
TEST_F(ExrCompressionTest, ThreadedWritesGiveTheBytesOfOneThread) {
  const int tw = 301, th = 217;  // 14 blocks of 16 lines, the last one short
  const std::vector<ExrLayer> layers = {{"", {"R", "G", "B", "A"}, plateLike(tw, th, 4, 7, true)},
                                        {"transmittance", {"Y"}, plateLike(tw, th, 1, 8, false), ExrPixelType::Half},
                                        {"samples", {"Y"}, plateLike(tw, th, 1, 9, false), ExrPixelType::Uint}};
  for (ExrCompression c : {ExrCompression::Zip, ExrCompression::Piz, ExrCompression::Zips, ExrCompression::Dwaa}) {
    SCOPED_TRACE(exrCompressionName(c));
    writeLayeredExr(path("one.exr"), tw, th, layers, {}, {c, 1});
    const std::vector<uint8_t> one = testing::fileBytes(path("one.exr"));
    ASSERT_GT(one.size(), 1000u);
    for (int threads : {0, 2, 3, 8, 1}) {
      writeLayeredExr(path("n.exr"), tw, th, layers, {}, {c, threads});
      EXPECT_TRUE(testing::fileBytes(path("n.exr")) == one) << threads << " threads";
    }
  }
  EXPECT_GE(Imf::globalThreadCount(), 8);  // grown for the 8-thread write, not shrunk by the later 1
  expectError([&] { writeLayeredExr(path("bad.exr"), 1, 1, {{"", {"R"}, {1.f}}}, {}, {ExrCompression::Zip, -1}); },
              {path("bad.exr").string(), "thread count"});
  EXPECT_FALSE(std::filesystem::exists(path("bad.exr")));
}

}  // namespace
}  // namespace clouds
