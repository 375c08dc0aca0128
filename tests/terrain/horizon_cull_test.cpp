// The horizon cull: a ray it rejects misses the surface (Embree agrees), and it rejects
// most of the sky from inside the terrain's box, where Embree would walk the BVH.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "terrain/horizon_cull.h"
#include "terrain/terrain.h"
#include "terrain_test_util.h"

namespace clouds {
namespace {

using namespace terrain_testing;

/// Rolling hills up to about 340 m over 4 km (257^2 vertices, 15.6 m apart) and a 400 m
/// spike on one vertex near the centre.
Heightfield hills() {
  return analyticHeightfield(257, 257, layout(-2000.f, -2000.f, 4000.f, 4000.f), [](float x, float z) {
    const float spike = (std::fabs(x - 15.625f) < 1.f && std::fabs(z + 15.625f) < 1.f) ? 400.f : 0.f;  // one vertex
    return 150.f + 150.f * std::sin(x * 0.003f) * std::cos(z * 0.0021f + 0.4f) + 40.f * std::sin(x * 0.011f + z * 0.013f) +
           spike;
  });
}

/// Fraction of culled rays among `count` random directions from eye; every culled ray
/// must miss in Embree (intersect1), or the cull would change the image.
double checkCull(const Terrain& t, const float eye[3], int count, float minUp, unsigned seed) {
  const HorizonCull cull(t.heightfield(), eye);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f), up(minUp, 1.f);
  int culled = 0;
  for (int k = 0; k < count; ++k) {
    const float dx = u(rng), dy = up(rng), dz = u(rng);
    if (!cull.surelyMisses(dx, dy, dz)) continue;
    ++culled;
    EXPECT_EQ(t.intersect1(eye[0], eye[1], eye[2], dx, dy, dz), INFINITY)
        << "ray " << k << " (" << dx << ", " << dy << ", " << dz << ") was culled but hits";
  }
  return double(culled) / count;
}

TEST(HorizonCull, CulledRaysMissAndMostOfTheSkyIsCulled) {
  auto t = Terrain::create(hills(), TerrainParams{});
  // inside the box, low in a valley: most upward rays leave over the hills
  const float low[3] = {-700.f, t->heightAt(-700.f, 300.f) + 5.f, 300.f};
  EXPECT_GT(checkCull(*t, low, 20000, 0.0f, 1), 0.5);
  // every direction, including down and grazing ones: the cull must never claim a hit ray
  checkCull(*t, low, 20000, -1.f, 2);
  // nearly tangent rays, a few metres above the surface
  const float skim[3] = {500.f, t->heightAt(500.f, -800.f) + 2.f, -800.f};
  checkCull(*t, skim, 20000, -0.05f, 3);
  // right next to the spike (in its block): rays up at it are still traced
  const float bySpike[3] = {5.f, t->heightAt(5.f, -15.625f) + 2.f, -15.625f};
  const HorizonCull near(t->heightfield(), bySpike);
  EXPECT_FALSE(near.surelyMisses(1.f, 0.2f, 0.f));
  EXPECT_LT(t->intersect1(bySpike[0], bySpike[1], bySpike[2], 1.f, 0.2f, 0.f), 50.f);
  checkCull(*t, bySpike, 20000, -1.f, 4);
  // off the footprint, far above: looking down is traced, looking up is culled
  const float above[3] = {-5000.f, 3000.f, 1000.f};
  const HorizonCull high(t->heightfield(), above);
  EXPECT_TRUE(high.surelyMisses(1.f, 0.01f, 0.f));
  EXPECT_FALSE(high.surelyMisses(1.f, -0.5f, 0.f));
  checkCull(*t, above, 20000, -1.f, 5);
}

TEST(HorizonCull, EmptyCullsNothing) {
  const HorizonCull none;
  EXPECT_FALSE(none.surelyMisses(0.f, 1.f, 0.f));
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace clouds
