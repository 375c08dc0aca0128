// The plate is bit-identical for any thread count and tile size, run after run.
#include <gtest/gtest.h>

#include <string>

#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "render/seed_scene.h"

using namespace clouds;
using test::sameBits;

TEST(Determinism, ThreadsTilesAndRuns) {
  // downsample 1 (the upscale is a copy) and 3 (bilinear bands of the tile rows, render/upscale.h)
  for (int ds : {1, 3}) {
    Scene s = test::smallDefaultScene(61 * ds, 37 * ds + ds - 1, 32);  // ragged tiles
    s.clouds.downsample = ds;
    s.clouds.frames = 2;
    auto t = loadTextures(s);
    RenderOptions base;
    base.threads = 1;
    base.tileSize = 16;
    Plate ref = renderPlate(s, *t, base);
    for (int threads : {1, 2, 16}) {
      for (int tile : {1, 7, 16, 64}) {
        RenderOptions o;
        o.threads = threads;
        o.tileSize = tile;
        Plate p = renderPlate(s, *t, o);
        const std::string what = "ds " + std::to_string(ds) + ", " + std::to_string(threads) + " threads, tile " +
                                 std::to_string(tile);
        EXPECT_TRUE(sameBits(ref.rgba, p.rgba)) << what;
        EXPECT_TRUE(sameBits(ref.volumeAlpha, p.volumeAlpha)) << what;
        EXPECT_TRUE(sameBits(ref.cloudDistance, p.cloudDistance)) << what;
        EXPECT_TRUE(sameBits(ref.samples, p.samples)) << what;
        EXPECT_EQ(ref.densitySamples, p.densitySamples) << what;
      }
    }
  }
}

TEST(Determinism, SeedChangesTheJitterOnly) {
  Scene s = test::smallDefaultScene(32, 18, 16);
  auto t = loadTextures(s);
  Plate a = renderPlate(s, *t);
  s.clouds.seed = 5;
  Plate b = renderPlate(s, *t);
  EXPECT_FALSE(sameBits(a.rgba, b.rgba));  // the seed must reach the jitter
  s.clouds.jitter = Jitter::Off;
  Plate c = renderPlate(s, *t);
  s.clouds.seed = 0;
  Plate d = renderPlate(s, *t);
  EXPECT_TRUE(sameBits(c.rgba, d.rgba));  // without jitter the seed changes nothing
}

// The stage timings partition the render: each is measured, none overlaps another, and the
// tile loop is part of the cloud stage (what scaling_probe reads to find serial work).
TEST(RenderTimings, StagesAreOrderedParts) {
  const Scene s = test::smallDefaultScene(64, 36, 16);
  auto t = loadTextures(s);
  const Plate p = renderPlate(s, *t);
  const RenderTimings& k = p.timings;
  EXPECT_GT(k.tiles, 0.0);
  EXPECT_LE(k.tiles, k.clouds);
  EXPECT_GE(k.upscale, 0.0);
  EXPECT_GE(k.afterUpscale, 0.0);
  EXPECT_LE(k.setup + k.clouds + k.upscale + k.afterUpscale, p.renderSeconds);
}
