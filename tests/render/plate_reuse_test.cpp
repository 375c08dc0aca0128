// renderPlate into a reused Plate: the bits of a fresh plate whatever the plate held before,
// the buffers kept across a sequence of one size, and no stale terrain layers.
#include <gtest/gtest.h>

#include "clouds/renderer.h"
#include "common/same_bits.h"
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
  Scene s = small(48, 27);
  s.camera.rotation_deg = {-20.f, 77.9f, 0.f};  // the default terrain's hills in view
  auto t = loadTextures(s);
  const Plate bare = renderPlate(s, *t);
  Scene withTerrain = s;
  withTerrain.terrain = TerrainParams{};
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
