// The baked alto texture against the original's painted one (wispyClouds.jpg): the same
// brightness, spread and contrast between streak cores and gaps (docs/LOOK.md).
#include <gtest/gtest.h>

#include "clouds/image_io.h"
#include "clouds/noise.h"
#include "common/texture_stats.h"

using namespace clouds;

TEST(AltoStats, BakeMatchesThePaintedTexture) {
  const test::TextureStats painted = test::textureStats(readImageF(CLOUDS_SEED_ASSETS "/wispyClouds.jpg"));
  // the painted texture's own numbers (R channel, 2048x1024), so that a change of the
  // measure itself shows
  EXPECT_NEAR(painted.mean, 0.1569, 5e-4);
  EXPECT_NEAR(painted.spread, 0.1838, 5e-4);
  EXPECT_NEAR(painted.streakContrast, 0.936, 1e-3);
  // the default bake (1024x512, seed 0): the statistics do not depend on the size
  const test::TextureStats baked = test::textureStats(bakeAlto(1024, 512, 0));
  EXPECT_NEAR(baked.mean, painted.mean, 0.07 * painted.mean);
  EXPECT_NEAR(baked.spread, painted.spread, 0.05 * painted.spread);
  EXPECT_NEAR(baked.streakContrast, painted.streakContrast, 0.01);
  EXPECT_NEAR(baked.cores, painted.cores, 0.05 * painted.cores);
  EXPECT_NEAR(baked.gaps, painted.gaps, 0.15 * painted.gaps);
  // other seeds stay near it
  for (uint32_t seed : {1u, 7u}) {
    const test::TextureStats other = test::textureStats(bakeAlto(512, 256, seed));
    EXPECT_NEAR(other.mean, painted.mean, 0.15 * painted.mean) << seed;
    EXPECT_NEAR(other.spread, painted.spread, 0.15 * painted.spread) << seed;
    EXPECT_NEAR(other.streakContrast, painted.streakContrast, 0.03) << seed;
  }
}
