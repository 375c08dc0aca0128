// A plate's EXR (writePlateExr): the layers chosen and nothing else, each in its stored type
// as OpenEXR's own header says, the main RGBA exact under every lossless compression, the
// sample counts as UINT for one frame, and no file on any failure.
#include <gtest/gtest.h>

#include <Imath/half.h>

#include <cmath>
#include <random>
#include <set>

#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "exr_header.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using test::sameBits;
using testing::expectError;
using Types = std::map<std::string, Imf::PixelType>;

// A hand-made plate (no render): smooth layers with noise, whole-number sample counts.
Plate makePlate(int w, int h, bool terrain) {
  std::mt19937 rng(uint32_t(w * 31 + h + terrain));
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const size_t n = size_t(w) * h;
  auto layer = [&](size_t channels, float scale) {
    std::vector<float> v(n * channels);
    for (float& x : v) x = scale * u(rng);
    return v;
  };
  Plate p;
  p.width = w, p.height = h;
  p.rgba = layer(4, 1.f);
  p.volumeAlpha = layer(1, 1.f);
  p.cloudDistance = layer(1, 30000.f);
  p.samples = layer(1, 0.f);
  for (size_t i = 0; i < n; ++i) p.samples[i] = float((i * 2654435761u) % 3000);
  if (terrain) {
    p.beauty = layer(4, 1.f);
    p.depth = layer(1, 20000.f);
    p.cloudShadow = layer(1, 1.f);
  }
  p.renderSeconds = 0.25;
  p.densitySamples = 123456;
  return p;
}

Scene oneFrameScene() {
  Scene s = defaultScene();
  s.clouds.temporal = false;
  return s;
}

const Types kRgba = {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}, {"A", Imf::FLOAT}};
const Types kCloudAovs = {{"transmittance.Y", Imf::HALF}, {"cloud_distance.Z", Imf::FLOAT}};
const Types kTerrainAovs = {{"beauty.R", Imf::FLOAT}, {"beauty.G", Imf::FLOAT}, {"beauty.B", Imf::FLOAT},
                            {"beauty.A", Imf::FLOAT}, {"depth.Z", Imf::FLOAT},   {"cloud_shadow.Y", Imf::HALF}};

Types join(std::initializer_list<Types> parts) {
  Types out;
  for (const Types& p : parts) out.insert(p.begin(), p.end());
  return out;
}

class PlateExr : public testing::ScratchDir {};

// The default is what a compositor takes: the cloud plate, its matte and Z, and with a
// terrain the composite, its Z and the clouds' shadow; not the sample counts.
TEST_F(PlateExr, DefaultLayersAreTheCompositorsInTheirTypes) {
  for (bool terrain : {false, true}) {
    SCOPED_TRACE(terrain ? "terrain" : "no terrain");
    const Plate plate = makePlate(37, 21, terrain);
    const auto p = path("p.exr");
    writePlateExr(p, oneFrameScene(), plate);
    const testing::ExrHeader header = testing::readExrHeader(p);
    EXPECT_EQ(header.channels, terrain ? join({kRgba, kCloudAovs, kTerrainAovs}) : join({kRgba, kCloudAovs}));
    EXPECT_TRUE(exrCompressionIsLossless(PlateExrOptions{}.compression));
    Metadata md;
    const ExrLayer rgba = readExrLayer(p, "", nullptr, nullptr, &md);
    EXPECT_TRUE(sameBits(rgba.pixels, plate.rgba));
    EXPECT_EQ(md.at("libclouds:scene"), sceneToJson(oneFrameScene()));
    EXPECT_EQ(header.numbers.at("libclouds:density_samples"), 123456.0);
    EXPECT_EQ(header.numbers.at("libclouds:render_seconds"), 0.25);
    EXPECT_TRUE(sameBits(readExrLayer(p, "cloud_distance", nullptr, nullptr).pixels, plate.cloudDistance));
    // the matte: 1 - alpha rounded to the nearest half
    const ExrLayer t = readExrLayer(p, "transmittance", nullptr, nullptr);
    ASSERT_EQ(t.pixels.size(), plate.volumeAlpha.size());
    for (size_t i = 0; i < t.pixels.size(); ++i)
      ASSERT_EQ(t.pixels[i], float(half(1.f - plate.volumeAlpha[i]))) << i;
    if (terrain) {
      EXPECT_TRUE(sameBits(readExrLayer(p, "beauty", nullptr, nullptr).pixels, plate.beauty));
      EXPECT_TRUE(sameBits(readExrLayer(p, "depth", nullptr, nullptr).pixels, plate.depth));
      const ExrLayer s = readExrLayer(p, "cloud_shadow", nullptr, nullptr);
      for (size_t i = 0; i < s.pixels.size(); ++i) ASSERT_EQ(s.pixels[i], float(half(plate.cloudShadow[i]))) << i;
    }
    expectError([&] { readExrLayer(p, "samples", nullptr, nullptr); }, {"no layer 'samples'"});
  }
}

TEST_F(PlateExr, SelectionWritesExactlyTheChosenLayers) {
  const Types samples = {{"samples.Y", Imf::UINT}};
  const Types distance = {{"cloud_distance.Z", Imf::FLOAT}};
  const Types depth = {{"depth.Z", Imf::FLOAT}};
  const struct {
    const char* list;
    Types cloudsOnly, withTerrain;
  } cases[] = {
      {"rgba", kRgba, kRgba},
      {"none", kRgba, kRgba},
      {"samples", samples, samples},
      {"cloud_distance,depth", distance, join({distance, depth})},
      {"depth,rgba", kRgba, join({kRgba, depth})},
      {"default,samples", join({kRgba, kCloudAovs, samples}), join({kRgba, kCloudAovs, kTerrainAovs, samples})},
      {"all", join({kRgba, kCloudAovs, samples}), join({kRgba, kCloudAovs, kTerrainAovs, samples})},
      {"samples,samples,rgba", join({kRgba, samples}), join({kRgba, samples})},
  };
  for (const auto& c : cases)
    for (bool terrain : {false, true}) {
      SCOPED_TRACE(std::string(c.list) + (terrain ? ", terrain" : ""));
      PlateExrOptions options;
      options.layers = parsePlateLayers(c.list);
      writePlateExr(path("p.exr"), oneFrameScene(), makePlate(9, 7, terrain), options);
      EXPECT_EQ(testing::readExrHeader(path("p.exr")).channels, terrain ? c.withTerrain : c.cloudsOnly);
    }
}

TEST_F(PlateExr, SamplesAreUintCountsForOneFrameAndFloatMeansForSeveral) {
  Plate plate = makePlate(23, 19, false);
  // a few values that are not whole (a plate's one-frame counts always are): they round
  plate.samples[0] = 2.5f, plate.samples[1] = 7.75f, plate.samples[2] = 1e6f + 0.5f;
  PlateExrOptions options;
  options.layers = parsePlateLayers("samples");
  writePlateExr(path("one.exr"), oneFrameScene(), plate, options);
  EXPECT_EQ(testing::readExrHeader(path("one.exr")).channels.at("samples.Y"), Imf::UINT);
  const ExrLayer counts = readExrLayer(path("one.exr"), "samples", nullptr, nullptr);
  EXPECT_EQ(counts.type, ExrPixelType::Uint);
  ASSERT_EQ(counts.pixels.size(), plate.samples.size());
  for (size_t i = 0; i < counts.pixels.size(); ++i) ASSERT_EQ(counts.pixels[i], std::nearbyint(plate.samples[i])) << i;
  EXPECT_EQ(counts.pixels[0], 2.f);
  EXPECT_EQ(counts.pixels[1], 8.f);
  // Over four frames the plate holds the mean: FLOAT, exactly.
  Scene four = defaultScene();
  four.clouds.temporal = true, four.clouds.frames = 4;
  writePlateExr(path("four.exr"), four, plate, options);
  EXPECT_EQ(testing::readExrHeader(path("four.exr")).channels.at("samples.Y"), Imf::FLOAT);
  EXPECT_TRUE(sameBits(readExrLayer(path("four.exr"), "samples", nullptr, nullptr).pixels, plate.samples));
}

// Through every compression the main RGBA is the plate's bits where the method is lossless;
// the header says which method wrote it.
TEST_F(PlateExr, EveryCompressionKeepsTheMainLayerWhereLossless) {
  const Plate plate = makePlate(40, 33, true);
  for (ExrCompression c : {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips, ExrCompression::Zip,
                           ExrCompression::Piz, ExrCompression::B44, ExrCompression::Dwaa}) {
    SCOPED_TRACE(exrCompressionName(c));
    PlateExrOptions options;
    options.compression = c;
    options.layers = PlateLayers::all();
    writePlateExr(path("p.exr"), oneFrameScene(), plate, options);
    EXPECT_EQ(testing::readExrHeader(path("p.exr")).compression, testing::imfCompressionOf(c));
    const bool exact = sameBits(readExrLayer(path("p.exr"), "", nullptr, nullptr).pixels, plate.rgba);
    // B44 leaves FLOAT channels raw; DWAA quantises R, G, B
    EXPECT_EQ(exact, c != ExrCompression::Dwaa);
    EXPECT_TRUE(sameBits(readExrLayer(path("p.exr"), "depth", nullptr, nullptr).pixels, plate.depth));
    EXPECT_EQ(readExrLayer(path("p.exr"), "samples", nullptr, nullptr).pixels, plate.samples);
  }
}

// The two writers give the same file; the one from a const plate leaves it as it was.
TEST_F(PlateExr, ConstAndConsumingWritersGiveTheSameFile) {
  const Plate plate = makePlate(31, 17, true);
  PlateExrOptions options;
  options.layers = parsePlateLayers("rgba,transmittance,samples,depth");
  options.compression = ExrCompression::Piz;
  writePlateExr(path("const.exr"), oneFrameScene(), plate, options);
  const Plate before = plate;
  EXPECT_TRUE(sameBits(plate.volumeAlpha, before.volumeAlpha));
  Plate moved = plate;
  writePlateExr(path("moved.exr"), oneFrameScene(), std::move(moved), options);
  EXPECT_TRUE(testing::fileBytes(path("const.exr")) == testing::fileBytes(path("moved.exr")));
  EXPECT_TRUE(sameBits(plate.volumeAlpha, makePlate(31, 17, true).volumeAlpha));  // not 1 - alpha in place
}

TEST_F(PlateExr, LayerListsParseAndBadOnesAreRefused) {
  const PlateLayers d = parsePlateLayers("default");
  const PlateLayers fresh;
  EXPECT_TRUE(d.rgba && d.transmittance && d.cloudDistance && !d.samples && d.beauty && d.depth && d.cloudShadow);
  EXPECT_EQ(fresh.samples, d.samples);
  const PlateLayers none = parsePlateLayers("none");
  EXPECT_TRUE(none.rgba && !none.transmittance && !none.cloudDistance && !none.samples && !none.beauty &&
              !none.depth && !none.cloudShadow);
  const PlateLayers a = parsePlateLayers("all");
  EXPECT_TRUE(a.rgba && a.transmittance && a.cloudDistance && a.samples && a.beauty && a.depth && a.cloudShadow);
  const PlateLayers two = parsePlateLayers("cloud_shadow,transmittance");
  EXPECT_TRUE(!two.rgba && two.transmittance && !two.cloudDistance && two.cloudShadow && !two.depth);
  for (const char* bad : {"", "rgba,", ",rgba", "rgba,,depth", "RGBA", "alpha", "none,rgba", "rgba,none", "depth z"})
    expectError([&] { parsePlateLayers(bad); }, {"'" + std::string(bad) + "'", "cloud_distance", "all"});
  expectError([&] { parsePlateLayers("rgba,foo"); }, {"unknown layer 'foo'"});
}

TEST_F(PlateExr, FailuresLeaveNoFileAndNameIt) {
  const Plate clouds = makePlate(8, 8, false);
  // an unwritable path
  const auto missing = dir_ / "no" / "such" / "p.exr";
  expectError([&] { writePlateExr(missing, oneFrameScene(), clouds); }, {missing.string(), "does not exist"});
  // terrain layers alone from a plate without a terrain: nothing to write
  PlateExrOptions terrainOnly;
  terrainOnly.layers = parsePlateLayers("beauty,depth");
  expectError([&] { writePlateExr(path("t.exr"), oneFrameScene(), clouds, terrainOnly); },
              {path("t.exr").string(), "need a terrain"});
  // a selected layer the plate lacks
  Plate noSamples = makePlate(8, 8, false);
  noSamples.samples.clear();
  PlateExrOptions all;
  all.layers = PlateLayers::all();
  expectError([&] { writePlateExr(path("s.exr"), oneFrameScene(), std::move(noSamples), all); },
              {path("s.exr").string(), "samples"});
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace clouds
