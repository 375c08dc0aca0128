// renderPlateExr: the EXR written band by band while the plate renders is, byte for byte, the
// file writePlateExr writes of the finished plate, for any compression, thread count and tile
// size; RenderOptions::rowsDone reports every row once; a bad path fails before the render,
// and a render that fails leaves no file behind.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <vector>

#include "clouds/error.h"
#include "clouds/renderer.h"
#include "clouds/textures.h"
#include "common/same_bits.h"
#include "common/scratch.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

class PlateStream : public clouds::testing::ScratchDir {};

void expectSamePlate(const Plate& a, const Plate& b) {
  EXPECT_TRUE(test::sameBits(a.rgba, b.rgba));
  EXPECT_TRUE(test::sameBits(a.volumeAlpha, b.volumeAlpha));
  EXPECT_TRUE(test::sameBits(a.cloudDistance, b.cloudDistance));
  EXPECT_TRUE(test::sameBits(a.samples, b.samples));
  EXPECT_EQ(a.densitySamples, b.densitySamples);
}

TEST_F(PlateStream, StreamedFileIsTheFinishedPlatesFile) {
  Scene s = test::seedAssetScene(83, 47, 24);
  auto textures = loadTextures(s);
  const Plate reference = renderPlate(s, *textures);
  const struct {
    ExrCompression compression;
    int threads, tile, frames;
  } cases[] = {{ExrCompression::Rle, 0, 5, 1},
               {ExrCompression::Zip, 1, 16, 1},  // 16-row blocks across the bands
               {ExrCompression::Piz, 2, 3, 1},   // 32-row blocks, many bands
               {ExrCompression::None, 0, 7, 3}};
  for (const auto& c : cases) {
    SCOPED_TRACE(exrCompressionName(c.compression));
    Scene scene = s;
    if (c.frames > 1) scene.clouds.temporal = true, scene.clouds.frames = c.frames;
    RenderOptions o;
    o.threads = c.threads;
    o.tileSize = c.tile;
    PlateExrOptions e;
    e.compression = c.compression;
    e.layers = PlateLayers::all();
    Plate plate;
    renderPlateExr(path("streamed.exr"), scene, *textures, plate, o, e);
    if (c.frames == 1) expectSamePlate(plate, reference);
    writePlateExr(path("after.exr"), scene, plate, e);
    EXPECT_TRUE(clouds::testing::fileBytes(path("streamed.exr")) == clouds::testing::fileBytes(path("after.exr")));
    EXPECT_EQ(listing(), (std::vector<std::string>{"after.exr", "streamed.exr"}));
  }
  // a sky dome: its header's envmap attribute too
  Scene dome = s;
  dome.width = 64, dome.height = 32;
  RenderOptions o;
  o.projection = Projection::LatLong;
  Plate plate;
  renderPlateExr(path("streamed.exr"), dome, *textures, plate, o);
  EXPECT_EQ(plate.projection, Projection::LatLong);
  writePlateExr(path("after.exr"), dome, plate);
  EXPECT_TRUE(clouds::testing::fileBytes(path("streamed.exr")) == clouds::testing::fileBytes(path("after.exr")));
}

// A terrain plate and a crop are final only at the end: written after the render, the same file.
TEST_F(PlateStream, TerrainAndCropPlatesAreWrittenWhole) {
  Scene t = test::smallDefaultScene(40, 24, 12);
  t.terrain = TerrainParams{};
  Scene c = test::seedAssetScene(40, 24, 12);
  for (const Scene* s : {&t, &c}) {
    auto textures = loadTextures(*s);
    RenderOptions o;
    if (s == &c) o.crop = {5, 3, 31, 20};
    Plate plate;
    renderPlateExr(path("streamed.exr"), *s, *textures, plate, o);
    EXPECT_EQ(plate.beauty.empty(), s == &c);
    writePlateExr(path("after.exr"), *s, plate);
    EXPECT_TRUE(clouds::testing::fileBytes(path("streamed.exr")) == clouds::testing::fileBytes(path("after.exr")));
  }
}

TEST(PlateRows, EveryRowIsReportedOnce) {
  Scene plain = test::seedAssetScene(61, 37, 12);
  Scene terrain = test::smallDefaultScene(32, 18, 8);
  terrain.terrain = TerrainParams{};
  const struct {
    const Scene* scene;
    RenderOptions::PixelBox crop;
    int height;
    bool banded;
  } cases[] = {{&plain, {}, 37, true}, {&plain, {4, 5, 50, 30}, 25, false}, {&terrain, {}, 18, false}};
  for (const auto& c : cases) {
    auto textures = loadTextures(*c.scene);
    for (int ds : {1, 2, 3}) {
      Scene s = *c.scene;
      s.clouds.downsample = ds;
      std::vector<std::atomic<int>> hits(size_t(c.height));
      std::atomic<int> calls{0};
      RenderOptions o;
      o.tileSize = 4;
      o.crop = c.crop;
      Plate plate;
      o.rowsDone = [&](int y0, int y1) {
        ASSERT_EQ(plate.height, c.height);  // the size is set before the first call
        ASSERT_FALSE(plate.rgba.empty());
        ++calls;
        for (int y = y0; y < y1; ++y) ++hits[size_t(y)];
      };
      renderPlate(s, *textures, plate, o);
      for (int y = 0; y < c.height; ++y) ASSERT_EQ(hits[size_t(y)].load(), 1) << "row " << y << ", ds " << ds;
      if (c.banded) EXPECT_GT(calls.load(), 1) << "ds " << ds;  // band by band, not once at the end
      else EXPECT_EQ(calls.load(), 1) << "ds " << ds;
    }
  }
}

TEST_F(PlateStream, BadPathFailsBeforeTheRender) {
  Scene terrain = test::smallDefaultScene(32, 18, 8);
  terrain.terrain = TerrainParams{};
  for (const Scene& s : {test::seedAssetScene(32, 18, 8), terrain}) {
    auto textures = loadTextures(s);
    const auto missing = dir_ / "no" / "such" / "p.exr";
    Plate plate;
    bool rendered = false;
    RenderOptions o;
    o.progress = [&](float) { rendered = true; };
    try {
      renderPlateExr(missing, s, *textures, plate, o);
      ADD_FAILURE() << "wrote into a missing directory";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(rendered);
  }
  EXPECT_TRUE(listing().empty());
}

// A render that stops part way (here its progress callback throws, as a cancelled render
// would) leaves neither the file nor its temporary.
TEST_F(PlateStream, FailedRenderLeavesNoFile) {
  Scene s = test::seedAssetScene(64, 40, 12);
  auto textures = loadTextures(s);
  RenderOptions o;
  o.tileSize = 4;
  std::atomic<int> tiles{0};
  o.progress = [&](float) {
    if (++tiles == 60) throw std::runtime_error("cancelled");
  };
  Plate plate;
  EXPECT_THROW(renderPlateExr(path("p.exr"), s, *textures, plate, o), std::runtime_error);
  EXPECT_TRUE(listing().empty());
}

}  // namespace
