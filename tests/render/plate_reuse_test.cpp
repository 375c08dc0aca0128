// renderPlate into a reused Plate: the bits of a fresh plate whatever the plate held before,
// the buffers kept across a sequence of one size, no stale terrain layers, and the terrain
// built once while the scene keeps it (PlateCache).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "common/scratch.h"
#include "render/seed_scene.h"

using namespace clouds;
using test::sameBits;

namespace {

void expectSamePlate(const Plate& fresh, const Plate& reused, const char* what) {
  EXPECT_EQ(fresh.width, reused.width) << what;
  EXPECT_EQ(fresh.height, reused.height) << what;
  EXPECT_TRUE(sameBits(fresh.rgba, reused.rgba)) << what;
  EXPECT_TRUE(sameBits(fresh.volumeAlpha, reused.volumeAlpha)) << what;
  EXPECT_TRUE(sameBits(fresh.cloudDistance, reused.cloudDistance)) << what;
  EXPECT_TRUE(sameBits(fresh.samples, reused.samples)) << what;
  EXPECT_TRUE(sameBits(fresh.beauty, reused.beauty)) << what;
  EXPECT_TRUE(sameBits(fresh.depth, reused.depth)) << what;
  EXPECT_TRUE(sameBits(fresh.cloudShadow, reused.cloudShadow)) << what;
  EXPECT_EQ(fresh.densitySamples, reused.densitySamples) << what;
  EXPECT_EQ(fresh.kernel, reused.kernel) << what;
  EXPECT_EQ(fresh.timings.rays, reused.timings.rays) << what;
}

Scene small(int w, int h) { return test::smallDefaultScene(w, h, 24); }

/// The small default scene looking at the default procedural terrain's hills.
Scene terrainScene() {
  Scene s = small(48, 27);
  s.camera.rotation_deg = {-20.f, 77.9f, 0.f};
  s.terrain = TerrainParams{};
  return s;
}

}  // namespace

TEST(PlateReuse, SameBitsAsAFreshPlateAcrossSizes) {
  const Scene a = small(64, 36), b = small(96, 54);
  Scene c = small(64, 36);
  c.clouds.downsample = 1;  // the same plate size from a larger cloud image
  c.time_s = 30.f;
  auto t = loadTextures(a);
  const Plate freshA = renderPlate(a, *t), freshB = renderPlate(b, *t), freshC = renderPlate(c, *t);
  Plate p;
  renderPlate(a, *t, p);
  expectSamePlate(freshA, p, "first");
  renderPlate(b, *t, p);  // larger
  expectSamePlate(freshB, p, "larger");
  renderPlate(a, *t, p);  // smaller again
  expectSamePlate(freshA, p, "smaller");
  renderPlate(c, *t, p);  // same size, other content: nothing of the last plate may survive
  expectSamePlate(freshC, p, "same size");
}

TEST(PlateReuse, KeepsItsBuffersForASequenceOfOneSize) {
  Scene s = small(64, 36);
  auto t = loadTextures(s);
  Plate p;
  renderPlate(s, *t, p);
  const float* rgba = p.rgba.data();
  const float* samples = p.samples.data();
  for (float time : {1.f, 2.f}) {
    s.time_s = time;
    renderPlate(s, *t, p);
    EXPECT_EQ(p.rgba.data(), rgba);
    EXPECT_EQ(p.samples.data(), samples);
    expectSamePlate(renderPlate(s, *t), p, "frame of a sequence");
  }
}

TEST(PlateReuse, DropsTheTerrainLayersOfAnEarlierPlate) {
  const Scene withTerrain = terrainScene();
  Scene s = withTerrain;
  s.terrain.reset();
  auto t = loadTextures(s);
  const Plate bare = renderPlate(s, *t);
  const Plate terrain = renderPlate(withTerrain, *t);
  ASSERT_FALSE(terrain.beauty.empty());
  ASSERT_GT(terrain.timings.rays, 0);
  Plate p;
  renderPlate(withTerrain, *t, p);
  expectSamePlate(terrain, p, "terrain");
  renderPlate(s, *t, p);
  EXPECT_TRUE(p.beauty.empty());
  EXPECT_TRUE(p.depth.empty());
  EXPECT_TRUE(p.cloudShadow.empty());
  expectSamePlate(bare, p, "after a terrain plate");
  renderPlate(withTerrain, *t, p);
  expectSamePlate(terrain, p, "terrain again");
}

TEST(PlateReuse, BuildsTheTerrainOnceWhileTheSceneKeepsIt) {
  Scene s = terrainScene();
  auto t = loadTextures(s);
  Plate p;
  renderPlate(s, *t, p);
  EXPECT_FALSE(p.timings.terrainReused);
  EXPECT_TRUE(p.cache.holdsTerrain());
  // the next frame of an animation: other time, camera and sun, the same terrain
  s.time_s = 12.f;
  s.camera.rotation_deg[1] = 70.f;
  s.sun.elevation_deg += 5.f;
  renderPlate(s, *t, p);
  EXPECT_TRUE(p.timings.terrainReused);
  const Plate fresh = renderPlate(s, *t);
  EXPECT_FALSE(fresh.timings.terrainReused);
  EXPECT_FALSE(fresh.cache.holdsTerrain());  // a one-off plate holds no terrain
  ASSERT_GT(fresh.timings.rays, 0);
  expectSamePlate(fresh, p, "reused terrain");  // (rays: this plate's, not the terrain's total)
  // another terrain: built anew
  for (auto change : {+[](TerrainParams& tp) { tp.height_scale_m *= 1.5f; },
                      +[](TerrainParams& tp) { tp.material.rock_slope_deg += 10.f; }}) {
    Scene other = s;
    change(*other.terrain);
    renderPlate(other, *t, p);
    EXPECT_FALSE(p.timings.terrainReused);
    expectSamePlate(renderPlate(other, *t), p, "changed terrain");
  }
  // a scene without terrain releases it
  Scene bare = s;
  bare.terrain.reset();
  renderPlate(bare, *t, p);
  EXPECT_FALSE(p.cache.holdsTerrain());
}

TEST(PlateReuse, BuildsTheBvhWhenTheTerrainFirstComesIntoView) {
  Scene up = terrainScene();
  up.camera.rotation_deg[0] = -60.f;  // looking up: no ray can reach the terrain, only heights are made
  auto t = loadTextures(up);
  Plate p;
  renderPlate(up, *t, p);
  EXPECT_EQ(p.timings.rays, 0);
  EXPECT_TRUE(p.cache.holdsTerrain());
  const Scene down = terrainScene();
  renderPlate(down, *t, p);
  EXPECT_TRUE(p.timings.terrainReused);
  EXPECT_GT(p.timings.rays, 0);
  expectSamePlate(renderPlate(down, *t), p, "terrain come into view");
}

TEST(PlateReuse, ACopyStartsWithoutTheTerrain) {
  const Scene s = terrainScene();
  auto t = loadTextures(s);
  Plate p;
  renderPlate(s, *t, p);
  Plate copy = p;
  EXPECT_FALSE(copy.cache.holdsTerrain());
  EXPECT_TRUE(p.cache.holdsTerrain());
  renderPlate(s, *t, copy);
  EXPECT_FALSE(copy.timings.terrainReused);
  Plate moved = std::move(p);
  EXPECT_TRUE(moved.cache.holdsTerrain());
}

using PlateReuseFile = clouds::testing::ScratchDir;

TEST_F(PlateReuseFile, BuildsAnewWhenTheHeightmapFileChanges) {
  auto heights = [&](float top) {
    ImageF img(32, 32, 1);
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) img.at(x, y) = x > 16 ? top : 0.f;
    return img;
  };
  Scene s = terrainScene();
  s.baseDir = dir_;
  s.terrain->heightmap = "heights.exr";  // relative to the scene's folder
  s.terrain->height_scale_m = 400.f;
  writeImageExr(path("heights.exr"), heights(1.f));
  auto t = loadTextures(s);
  Plate p;
  renderPlate(s, *t, p);
  renderPlate(s, *t, p);
  EXPECT_TRUE(p.timings.terrainReused);
  const Plate before = renderPlate(s, *t);
  // the same name, other heights (and a later time, whatever the file system's clock step)
  writeImageExr(path("heights.exr"), heights(0.25f));
  std::filesystem::last_write_time(path("heights.exr"),
                                   std::filesystem::last_write_time(path("heights.exr")) + std::chrono::seconds(2));
  renderPlate(s, *t, p);
  EXPECT_FALSE(p.timings.terrainReused);
  const Plate after = renderPlate(s, *t);
  expectSamePlate(after, p, "changed heightmap");
  EXPECT_FALSE(test::sameBits(before.depth, after.depth));  // the change shows
  // a heightmap gone: the error names it, even with its terrain in the cache
  std::filesystem::remove(path("heights.exr"));
  try {
    renderPlate(s, *t, p);
    FAIL() << "no error for a missing heightmap";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("terrain.heightmap"), std::string::npos) << e.what();
  }
}
