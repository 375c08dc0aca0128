// The zero test of cloudDensity (kernel/density.h, DensityBound): wherever it returns
// before sampling the shape, the full evaluation gives exactly +0, whatever the textures hold.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "clouds/textures.h"
#include "common/every_float.h"
#include "kernel/density.h"
#include "kernel/uniforms.h"
#include "render/texture_views.h"
#include "render/tile_kernel.h"

using namespace clouds;
using namespace clouds::kernel;
using L = ScalarLanes;

namespace {

/// Default textures with the shape volume replaced by `shape` (n^3 bytes from fill(x, y, z)).
template <class Fill>
TextureSet withShape(int n, Fill&& fill) {
  TextureSet t = *loadTextures(defaultScene());
  Volume8 v(n, n, n, 1);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) v.at(x, y, z) = fill(x, y, z);
  t.shape = buildMipChain(v);
  return t;
}

}  // namespace

TEST(DensityBound, HeightPowerStaysUnderItsBound) {
  // h = saturate(...) is in [0, 1], so the argument 1.2 - h is in [1.2f - 1, 1.2f], inside
  // [0.2f, 1.2f]: every float there
  FlushDenormals ftz;  // as the kernels run
  float most = 0.f;
  test::forEveryFloat(0.2f, 1.2f, [&](float x) { most = std::max(most, powInRange(x, 0.1f)); });
  EXPECT_LE(most, kHeightPowMax);
  EXPECT_GT(most, 1.0183f);  // 1.2^0.1 = 1.018399: the bound is not loose by much
}

TEST(DensityBound, TrilinearSamplesOfBytesStayInZeroOne) {
  // volumes at the byte range's ends, where a lerp's rounding could leave [0, 255]
  std::mt19937 rng(11);
  for (int base : {0, 250}) {
    TextureSet t = withShape(16, [&](int, int, int) { return uint8_t(base + int(rng() % 6)); });
    PaddedTextures storage;
    ShaderTextures tx = makeShaderTextures(t, storage);
    std::uniform_real_distribution<float> coord(-3.f, 3.f);
    float lowest = 2.f, highest = -1.f;
    for (int i = 0; i < 200000; ++i) {
      const float v = sample3D<L>(tx.shape, 0, Vec3<float>{coord(rng), coord(rng), coord(rng)});
      lowest = std::min(lowest, v);
      highest = std::max(highest, v);
    }
    EXPECT_GE(lowest, 0.f) << base;
    EXPECT_LE(highest, kShapeSampleMax) << base;
  }
}

TEST(DensityBound, ProvenZeroIsTheFullEvaluation) {
  // Both ends of the shape's range (every texel 255: the largest shape term; 0: the
  // smallest, which a negative cloud-type gradient turns into the largest) and noise, several
  // LowFreq ranges, any coverage, type and height: the early return and the full evaluation
  // give the same bits, and the test does run both paths.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.f, 1.f), coord(-40000.f, 40000.f);
  const ShaderUniforms base = computeUniforms(defaultScene());
  struct Range {
    float lo, hi;
  };
  for (int shape : {255, 0, -1}) {
    TextureSet t = withShape(8, [&](int, int, int) { return uint8_t(shape >= 0 ? shape : int(rng() % 256)); });
    PaddedTextures storage;
    const ShaderTextures tx = makeShaderTextures(t, storage);
    for (Range r : {Range{0.47f, 0.8f}, Range{0.f, 0.5f}, Range{-0.3f, 0.2f}, Range{0.9f, 0.95f}}) {
      ShaderUniforms u = base;
      u.lowFreqMin = r.lo, u.lowFreqMax = r.hi;
      const DensityBound bound = densityBound(u);
      ASSERT_TRUE(bound.enabled);
      int proven = 0, open = 0;
      for (int i = 0; i < 20000; ++i) {
        const Vec3<float> p{coord(rng), 1500.f + 3000.f * unit(rng), coord(rng)};
        // the ends of each range as well as the inside
        auto pick = [&](float x) { return i % 7 == 0 ? 0.f : (i % 7 == 1 ? 1.f : x); };
        const float h = pick(unit(rng));
        const Weather<float> w{i % 5 == 2 ? 0.f : pick(unit(rng)), pick(unit(rng)), unit(rng)};
        const float lod = i % 3 == 0 ? 1.5f : 0.f;
        const bool detail = i % 4 != 0;
        const float full = cloudDensity<L>(u, tx, p, h, w, lod, detail, true, DensityBound{});
        const float tested = cloudDensity<L>(u, tx, p, h, w, lod, detail, true, bound);
        ASSERT_EQ(std::memcmp(&full, &tested, 4), 0)
            << "shape " << shape << " range " << r.lo << ".." << r.hi << " h " << h << " coverage " << w.coverage
            << " type " << w.type << ": " << full << " vs " << tested;
        const float most = shapeTermMost(bound, cloudTypeGradient(u, w.type, h));
        (most > saturate(h / w.coverage) ? open : proven)++;
      }
      EXPECT_GT(proven, 1000) << shape << " " << r.lo;
      EXPECT_GT(open, 1000) << shape << " " << r.lo;
    }
  }
}

TEST(DensityBound, OffWhereTheShapeTermIsNotTheSamplesOwn) {
  ShaderUniforms u = computeUniforms(defaultScene());
  EXPECT_TRUE(densityBound(u).enabled);
  ShaderUniforms v = u;
  v.debugNoLowFreq = 1;  // a constant shape term
  EXPECT_FALSE(densityBound(v).enabled);
  v = u;
  v.debugNoHighFreq = 1;  // remap(0, 0.2, 1) * a negative multiplier is positive
  EXPECT_FALSE(densityBound(v).enabled);
  v = u;
  v.lowFreqMax = v.lowFreqMin;  // remap divides by zero: not monotone
  EXPECT_FALSE(densityBound(v).enabled);
  v.lowFreqMax = v.lowFreqMin - 0.1f;  // decreasing
  EXPECT_FALSE(densityBound(v).enabled);
}
