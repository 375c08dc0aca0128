// Formulas of SHADER.md against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "common/every_float.h"
#include "kernel/lighting.h"
#include "kernel/uniforms.h"
#include "render/tile_kernel.h"

using namespace clouds;
using namespace clouds::kernel;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

ShaderUniforms demoUniforms() { return computeUniforms(demoScene()); }
}  // namespace

TEST(GpuSemantics, SaturateMinMaxWithNaN) {
  EXPECT_EQ(saturate(kNaN), 0.f);
  EXPECT_EQ(saturate(-kInf), 0.f);
  EXPECT_EQ(saturate(kInf), 1.f);
  EXPECT_EQ(saturate(0.25f), 0.25f);
  EXPECT_EQ(gmax(kNaN, 2.f), 2.f);
  EXPECT_EQ(gmax(2.f, kNaN), 2.f);
  EXPECT_EQ(gmin(kNaN, -1.f), -1.f);
  EXPECT_EQ(gmin(3.f, 1.f), 1.f);
}

TEST(GpuSemantics, RemapWithEqualBoundsIsSaturatedToZeroOrOne) {
  // The light-cone case of SHADER.md: zero coverage makes remap(s, 1, 1, 0, 1).
  EXPECT_TRUE(std::isnan(remap(1.f, 1.f, 1.f, 0.f, 1.f)));
  EXPECT_EQ(saturate(remap(1.f, 1.f, 1.f, 0.f, 1.f)), 0.f);
  EXPECT_EQ(saturate(remap(0.5f, 1.f, 1.f, 0.f, 1.f)), 0.f);  // -inf
  EXPECT_EQ(saturate(remap(1.5f, 1.f, 1.f, 0.f, 1.f)), 1.f);  // +inf
  EXPECT_FLOAT_EQ(remap(0.6f, 0.47f, 0.8f, 0.f, 1.f), (0.6f - 0.47f) / (0.8f - 0.47f));
  EXPECT_FLOAT_EQ(remap(0.5f, 0.f, 1.f, 2.f, 4.f), 3.f);  // no clamping either side
  EXPECT_FLOAT_EQ(remap(2.f, 0.f, 1.f, 0.f, 1.f), 2.f);
}

TEST(GpuSemantics, SmoothstepAndFrac) {
  EXPECT_FLOAT_EQ(smoothstep(0.f, 1.f, 0.5f), 0.5f);
  EXPECT_FLOAT_EQ(smoothstep(0.f, 1.f, 0.25f), 0.15625f);
  EXPECT_EQ(smoothstep(0.f, 0.f, 0.f), 0.f);  // 0/0 -> NaN -> saturate 0
  EXPECT_EQ(smoothstep(0.f, 0.f, 0.1f), 1.f);
  EXPECT_FLOAT_EQ(frac(-0.25f), 0.75f);
}

TEST(GpuMath, ExpLog2PowAgreeWithLibmToAFewUlp) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ex(-80.f, 80.f), pos(1e-6f, 100.f);
  for (int i = 0; i < 20000; ++i) {
    float x = ex(rng);
    float ref = float(std::exp(double(x)));
    EXPECT_NEAR(expL(x), ref, 4e-7f * ref) << x;
    float y = pos(rng);
    EXPECT_NEAR(log2L(y), float(std::log2(double(y))), 3e-7f * std::max(1.f, std::fabs(std::log2(y)))) << y;
    EXPECT_NEAR(powL(y, 0.1f), float(std::pow(double(y), 0.1)), 4e-7f * float(std::pow(double(y), 0.1))) << y;
    EXPECT_NEAR(powL(y, 1.5f), float(std::pow(double(y), 1.5)), 3e-7f * float(std::pow(double(y), 1.5))) << y;
  }
  EXPECT_EQ(expL(0.f), 1.f);
  EXPECT_EQ(expL(-200.f), 0.f);  // underflow flushes to zero, never a denormal
  EXPECT_EQ(powL(0.f, 0.1f), 0.f);
  EXPECT_TRUE(std::isnan(powL(-1.f, 0.1f)));
  EXPECT_TRUE(std::isnan(expL(kNaN)));
}

// The density's (1.2 - h)^0.1 uses powInRange, powL without its special cases: the same bits
// on every float of its domain [0.2, 1.2], and on a wider range of exponents.
TEST(GpuMath, PowInRangeIsPowLOnItsDomain) {
  FlushDenormals ftz;  // as the kernels run
  size_t differ = 0;
  test::forEveryFloat(0.2f, 1.2f, [&](float x) {
    const float p = powL(x, 0.1f), q = powInRange(x, 0.1f);
    differ += std::memcmp(&p, &q, 4) != 0;
  });
  EXPECT_EQ(differ, 0u);
  for (float y : {0.5f, 1.5f, 2.f, 7.f})
    for (float x : {1e-30f, 1e-3f, 0.5f, 1.f, 3.f, 1e6f, 1e12f}) {
      if (std::fabs(y * std::log2(x)) >= 125.f) continue;  // outside its domain (exp2 underflows or overflows)
      const float p = powL(x, y), q = powInRange(x, y);
      EXPECT_EQ(std::memcmp(&p, &q, 4), 0) << x << "^" << y;
    }
}

TEST(Lighting, HenyeyGreensteinUsesTheOriginalConstant) {
  // (1 - g^2) / (1 + g^2 - 2gc)^1.5 / 4 * 3.1415, hand-evaluated
  EXPECT_NEAR(henyeyGreenstein(1.f, 0.54f), 5.7158672f, 2e-5f);
  EXPECT_NEAR(henyeyGreenstein(-0.5f, 0.54f), 0.2244449f, 1e-6f);
  EXPECT_NEAR(henyeyGreenstein(0.3f, 0.f), 3.1415f / 4.f, 1e-6f);
  // g = 1 at c = 1 is 0/0 = NaN on a GPU; max() then returns the other lobe
  EXPECT_TRUE(std::isnan(henyeyGreenstein(1.f, 1.f)));
  EXPECT_EQ(gmax(henyeyGreenstein(1.f, 1.f), 0.5f), 0.5f);
}

TEST(Lighting, BothLobesDegenerateIsTheOriginalsNaN) {
  // g_forward = -1 and the backward lobe at -1 too, looking exactly away from the sun:
  // both lobes are 0/0, so the original's energy is NaN (kept in reference mode)
  ShaderUniforms u = demoUniforms();
  u.gForward = -1.f;
  u.gBackward = -1.f;
  EXPECT_TRUE(std::isnan(lightEnergy(u, 0.5f, -1.f, 0.3f)));
  EXPECT_FALSE(std::isnan(lightEnergy(u, 0.5f, -0.999f, 0.3f)));
}

TEST(Lighting, BeerPowderEnergy) {
  ShaderUniforms u = demoUniforms();
  EXPECT_FLOAT_EQ(beer(u, 0.f), 1.f);
  EXPECT_NEAR(beer(u, 0.5f), std::exp(-0.5f), 1e-6f);  // exp(-x) wins for small x
  EXPECT_NEAR(beer(u, 4.f), 0.7f * std::exp(-2.f), 1e-6f);  // the 0.7 exp(-x/2) tail
  u.density = 2.f;
  EXPECT_NEAR(beer(u, 2.f), 0.7f * std::exp(-2.f), 1e-6f);
  EXPECT_FLOAT_EQ(powder(0.3f, 1.f), 1.f);  // facing the sun: no powder
  EXPECT_NEAR(powder(0.3f, -1.f), 1.f - std::exp(-0.6f), 1e-6f);
  EXPECT_NEAR(powder(0.3f, 0.f), 1.f + (1.f - std::exp(-0.6f) - 1.f) * 0.5f, 1e-6f);
  u = demoUniforms();
  float c = 0.2f, x = 0.7f, d = 0.4f;
  float hg = std::max(henyeyGreenstein(c, 0.54f), henyeyGreenstein(c, -0.5f));
  float expect = 2.f * std::max(std::exp(-x), 0.7f * std::exp(-0.5f * x)) *
                 (1.f + (1.f - std::exp(-2.f * d) - 1.f) * (0.5f - 0.5f * c)) * (0.07f * hg + 0.8f);
  EXPECT_NEAR(lightEnergy(u, x, c, d), expect, 1e-5f);
}

TEST(Uniforms, StepCurveHitsItsKeysAndClamps) {
  EXPECT_NEAR(stepDensityCurve(0.2500767f), 1.0782424f, 1e-6f);
  EXPECT_NEAR(stepDensityCurve(0.49958354f), 0.9970559f, 1e-6f);
  EXPECT_NEAR(stepDensityCurve(0.9988698f), 0.9138626f, 1e-6f);
  EXPECT_FLOAT_EQ(stepDensityCurve(-1.f), 2.48885f);
  EXPECT_FLOAT_EQ(stepDensityCurve(2.f), 0.9138626f);
  // 128 steps: t = 0.5, just past the third key, slope -0.208904
  EXPECT_NEAR(stepDensityCurve(0.5f), 0.9970559f - 0.208904f * (0.5f - 0.49958354f), 1e-6f);
  // monotone decreasing between keys (all slopes negative)
  for (float t = 0.f; t < 0.98f; t += 0.01f) EXPECT_GT(stepDensityCurve(t), stepDensityCurve(t + 0.01f)) << t;
}

TEST(Uniforms, DerivedValuesOfTheDemo) {
  ShaderUniforms u = demoUniforms();
  EXPECT_FLOAT_EQ(u.scale, 0.00001f + 0.3f * 0.0004f);
  EXPECT_FLOAT_EQ(u.detailScale, 13.9f * u.scale);
  EXPECT_FLOAT_EQ(u.curlDistortAmount, 381.f);
  EXPECT_FLOAT_EQ(u.weatherScale, 0.000025f);
  EXPECT_FLOAT_EQ(u.coverage, 1.f - 1.05f);
  EXPECT_FLOAT_EQ(u.coverageHighScale, 0.18f * 0.1f * 0.001f);
  EXPECT_FLOAT_EQ(u.highCloudsScale, 0.028f * 0.002f);
  EXPECT_FLOAT_EQ(u.gBackward, -0.5f);
  EXPECT_FLOAT_EQ(u.planetCenter.y, -400000.f);
  EXPECT_FLOAT_EQ(u.sampleMultiplier, stepDensityCurve(0.5f));
  EXPECT_NEAR(u.coverageWindOffset.x, 20000.f, 1e-3f);  // t = 0: 0.5 / WeatherScale
  EXPECT_FLOAT_EQ(u.highCloudsWindOffset.x, 1500.f);
  EXPECT_FLOAT_EQ(u.highCloudsWindOffset.y, -900.f);
}

TEST(Uniforms, SunDirectionAndRamp) {
  Vec3<float> d = sunDirection(50.f, -30.f);
  EXPECT_NEAR(d.x, -std::sin(-30.f * 3.14159265f / 180) * std::cos(50.f * 3.14159265f / 180), 1e-6f);
  EXPECT_NEAR(d.y, std::sin(50.f * 3.14159265f / 180), 1e-6f);
  EXPECT_NEAR(d.z, -std::cos(-30.f * 3.14159265f / 180) * std::cos(50.f * 3.14159265f / 180), 1e-6f);
  EXPECT_NEAR(sunDirection(90.f, 0.f).y, 1.f, 1e-7f);

  Scene s = demoScene();
  s.sun.elevation_deg = -15.f;  // ramp = 0.5
  ShaderUniforms u = computeUniforms(s);
  EXPECT_FLOAT_EQ(u.sunLightFactor, 0.5f);
  EXPECT_FLOAT_EQ(u.ambientLightFactor, 0.15f);
  EXPECT_FLOAT_EQ(u.gBackward, -0.5f * 0.125f);
  EXPECT_FLOAT_EQ(u.sunColor.y, 0.31034485f + (0.9882353f - 0.31034485f) * 0.25f);
  s.sun.elevation_deg = -45.f;  // ramp = 0: ambient floor 0.02
  u = computeUniforms(s);
  EXPECT_EQ(u.sunLightFactor, 0.f);
  EXPECT_FLOAT_EQ(u.ambientLightFactor, 0.02f);
  EXPECT_FLOAT_EQ(u.sunColor.z, 0.f);
}

TEST(Uniforms, WindOffsetsGrowLinearlyWithTime) {
  Scene s = demoScene();
  s.time_s = 10.f;
  ShaderUniforms u = computeUniforms(s);
  const float d2r = 3.14159265358979f / 180.f;
  EXPECT_NEAR(u.windDirection.x, std::cos(-22.4f * d2r), 1e-6f);
  EXPECT_FLOAT_EQ(u.windDirection.y, -0.25f);
  EXPECT_NEAR(u.windOffset.x, 159.f * std::cos(-22.4f * d2r), 1e-3f);
  EXPECT_NEAR(u.windOffset.y, 159.f * -0.25f, 1e-3f);
  EXPECT_NEAR(u.coverageWindOffset.y, 20000.f + 250.f * std::sin(5.f * d2r), 1e-2f);
  EXPECT_NEAR(u.highCloudsWindOffset.x, 1500.f + 492.f * std::cos(77.8f * d2r), 1e-3f);
  s.clouds.global_multiplier = 0.f;
  EXPECT_FLOAT_EQ(computeUniforms(s).windOffset.x, 0.f);
}

TEST(Density, CloudTypeGradients) {
  ShaderUniforms u = demoUniforms();
  // cumulus (type 1) is full through the middle of the layer
  EXPECT_FLOAT_EQ(cloudTypeGradient(u, 1.f, 0.5f), 1.f);
  // half-way up the first ramp: smoothstep = 0.5
  EXPECT_NEAR(cloudTypeGradient(u, 1.f, 0.5f * 4433.f / 65535.f), 0.5f, 1e-6f);
  // stratus (type 0) is gone above 18119/65535
  EXPECT_EQ(cloudTypeGradient(u, 0.f, 0.3f), 0.f);
  // the unclamped 2*type quirk: type 0.75 extrapolates lerp(low, med, 1.5) then blends halfway to high
  float gz = (25443.f + 0.5f * (25443.f - 7903.f)) / 65535.f;
  gz = gz + (57825.f / 65535.f - gz) * 0.5f;
  float gw = (38936.f + 0.5f * (38936.f - 18119.f)) / 65535.f;
  gw = gw + (1.f - gw) * 0.5f;
  float h = 0.5f * (gz + gw);
  EXPECT_NEAR(cloudTypeGradient(u, 0.75f, h), 1.f - 0.5f, 1e-4f);
}

TEST(GpuSemantics, TilesFlushDenormalsAndRestoreTheCallersMode) {
  volatile float tiny = 1e-30f, scale = 1e-10f;
  {
    clouds::kernel::FlushDenormals ftz;  // what every tile of the renderer runs under
    EXPECT_EQ(tiny * scale, 0.f);        // 1e-40 is a denormal: flushed, as Direct3D does
  }
  EXPECT_GT(tiny * scale, 0.f);  // the caller's floating-point mode is back
}
