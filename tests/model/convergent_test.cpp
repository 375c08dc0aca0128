// Convergent integration (clouds.integration "convergent"): step-size-independent Beer
// transmittance and in-step scattering, the stable HG form, and convergence with steps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clouds/error.h"
#include "clouds/renderer.h"
#include "common/uniform_clouds.h"
#include "kernel/lighting.h"
#include "kernel/uniforms.h"

using namespace clouds;
using namespace clouds::kernel;

TEST(Convergent, Expm1IsExactNearZeroAndAgreesFarFromIt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> small(-0.35f, 0.35f), big(-60.f, 10.f);
  for (int i = 0; i < 20000; ++i) {
    float x = small(rng);
    double ref = std::expm1(double(x));
    EXPECT_NEAR(expm1L(x), ref, 3e-7 * std::fabs(ref) + 1e-45) << x;
    x = big(rng);
    ref = std::expm1(double(x));
    EXPECT_NEAR(expm1L(x), ref, 4e-7 * std::fabs(ref) + 6e-8) << x;
  }
  EXPECT_EQ(expm1L(0.f), 0.f);
  EXPECT_EQ(expm1L(1e-30f), 1e-30f);  // where 1 - exp(-x) would give 0
}

TEST(Convergent, StableHenyeyGreensteinMatchesAndStaysFinite) {
  for (float g : {-0.9f, -0.3f, 0.f, 0.54f, 0.9f})
    for (float c : {-1.f, -0.5f, 0.f, 0.7f, 1.f})
      EXPECT_NEAR(henyeyGreensteinStable(c, g), henyeyGreenstein(c, g), 2e-5f * henyeyGreenstein(c, g)) << g << " " << c;
  // the original is 0/0 at g = 1, c = 1; the convergent mode clamps g to 0.9999 and is finite
  Scene s = demoScene();
  s.clouds.integration = Integration::Convergent;
  s.clouds.hg_g_forward = 1.f;
  ShaderUniforms u = computeUniforms(s);
  EXPECT_FLOAT_EQ(u.gForward, 0.9999f);
  EXPECT_TRUE(std::isfinite(phaseMax(u, 1.f)));
  EXPECT_TRUE(std::isnan(henyeyGreenstein(1.f, 1.f)));
}

namespace {

/// One pixel looking straight up inside a uniform layer of density m (common/uniform_clouds.h).
Plate uniformColumn(int steps, float m, Integration mode) {
  Scene s = test::uniformColumnScene(steps, m);
  s.clouds.integration = mode;
  return renderPlate(s, test::uniformCloudTextures(2, [](int, int) { return uint8_t(255); }));
}

}  // namespace

TEST(Convergent, UniformColumnIsBeerOfThePathAndConverges) {
  // n = steps/2 + 2 samples (the back-up quirk adds two) of length dt = 400 / (steps/2):
  // alpha = 1 - exp(-sigma n dt) with sigma = m * 64 / thickness, converging to
  // 1 - exp(-sigma * 400) as the steps grow; the reference mode's 1 - (1 - m)^n does not.
  const float m = 0.05f;
  const double sigma = m * 64.0 / 3500.0, limit = 1 - std::exp(-sigma * 400.0);
  double lastError = 1;
  for (int steps : {8, 16, 32, 64, 128, 256}) {
    const int n = steps / 2 + 2;
    const double dt = 400.0 / (steps / 2);
    Plate p = uniformColumn(steps, m, Integration::Convergent);
    EXPECT_NEAR(p.rgba[3], 1 - std::exp(-sigma * n * dt), 2e-6) << steps;
    EXPECT_NEAR(p.rgba[0], 0.5 * p.rgba[3], 2e-6) << steps;  // in-step scattering: L times the opacity
    const double error = std::fabs(p.rgba[3] - limit);
    EXPECT_LT(error, lastError) << steps;  // monotone convergence
    lastError = error;
  }
  EXPECT_LT(lastError, 5e-3);  // the back-up quirk's two extra samples: an O(1/steps) excess
  // the reference mode keeps growing with the step count instead
  EXPECT_GT(uniformColumn(256, m, Integration::Reference).rgba[3] - uniformColumn(64, m, Integration::Reference).rgba[3],
            0.1f);
}

TEST(Convergent, PlateErrorFallsMonotonicallyWithSteps) {
  Scene s = defaultScene();
  s.width = 48;
  s.height = 27;
  s.clouds.downsample = 1;
  s.clouds.jitter = Jitter::Off;
  s.clouds.integration = Integration::Convergent;
  auto t = loadTextures(s);
  s.clouds.steps = 256;
  Plate ref = renderPlate(s, *t);
  double last = 1e9;
  for (int steps : {16, 32, 64, 128}) {
    s.clouds.steps = steps;
    Plate p = renderPlate(s, *t);
    double se = 0;
    for (size_t i = 0; i < p.rgba.size(); ++i) se += double(p.rgba[i] - ref.rgba[i]) * (p.rgba[i] - ref.rgba[i]);
    const double rmse = std::sqrt(se / p.rgba.size());
    EXPECT_LT(rmse, last) << steps << " steps";
    last = rmse;
  }
}

TEST(Convergent, BeyondTheOriginalsStepsTheColumnKeepsConvergingInFloat) {
  // Without big steps (no back-up excess) the column's alpha is 1 - exp(-sigma * 400) for any
  // step count; the references may take up to kMaxConvergentSteps: the float32 accumulation of
  // thousands of tiny steps must stay near that value (its rounding grows about as sqrt(n)).
  const float m = 0.05f;
  const double sigma = m * 64.0 / 3500.0, exact = 1 - std::exp(-sigma * 400.0);
  for (int steps : {256, 1024, kMaxConvergentSteps}) {
    Scene s = test::uniformColumnScene(steps, m);
    s.clouds.integration = Integration::Convergent;
    s.clouds.big_steps = false;
    const Plate p = renderPlate(s, test::uniformCloudTextures(2, [](int, int) { return uint8_t(255); }));
    EXPECT_EQ(p.samples[0], float(steps / 2)) << steps;
    EXPECT_NEAR(p.rgba[3], exact, 2e-5) << steps;
    EXPECT_NEAR(p.rgba[0], 0.5 * exact, 2e-5) << steps;
  }
}

TEST(Convergent, StepsAbove256OnlyInTheConvergentIntegration) {
  Scene s = defaultScene();
  s.clouds.steps = 1024;
  EXPECT_THROW(validateScene(s), Error);  // the original's integration: 1..256 (SHADER.md)
  s.clouds.integration = Integration::Convergent;
  EXPECT_NO_THROW(validateScene(s));
  s.clouds.steps = kMaxConvergentSteps + 1;
  EXPECT_THROW(validateScene(s), Error);
  const Scene r = parseScene(R"({"clouds":{"steps":2048,"integration":"convergent"}})");
  EXPECT_EQ(r.clouds.steps, 2048);
  EXPECT_EQ(parseScene(sceneToJson(r)).clouds.steps, 2048);
  try {
    parseScene(R"({"clouds":{"steps":300}})", "test.json");
    FAIL() << "300 steps accepted in the reference integration";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "test.json: clouds.steps: expected an integer in [1, 256], got 300");
  }
}
