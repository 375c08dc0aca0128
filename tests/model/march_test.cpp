// The march's control flow on synthetic textures, against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "clouds/renderer.h"
#include "common/uniform_clouds.h"
#include "kernel/march.h"
#include "render/texture_views.h"

using namespace clouds;

namespace {

TextureSet uniformTextures(uint8_t shape = 255, uint8_t coverage = 255) {
  return test::uniformCloudTextures(2, [&](int, int) { return coverage; }, shape);
}

Scene uniformScene(int steps, float m) { return test::uniformColumnScene(steps, m); }

}  // namespace

TEST(March, UniformVolumeAlphaMatchesTheHandCount) {
  // Straight up: steps/2 march steps; the first sample hits after the initial big step
  // and backs up 2 steps, so the loop runs steps/2 + 2 samples, each of density m.
  for (int steps : {8, 16, 64}) {
    for (float sun : {0.f, 1e-30f}) {
      const float m = 0.05f;
      Scene s = uniformScene(steps, m);
      s.clouds.sun_light_factor = sun;  // 0: the light march is skipped (exactly 0 direct light)
      TextureSet t = uniformTextures();
      Plate p = renderPlate(s, t);
      const int n = steps / 2 + 2;
      const double alpha = 1.0 - std::pow(1.0 - m, n);
      EXPECT_NEAR(p.rgba[3], alpha, 2e-6) << steps;
      EXPECT_NEAR(p.rgba[0], 0.5 * alpha, 2e-6) << steps;
      EXPECT_NEAR(p.rgba[1], 0.5 * alpha, 2e-6);
      EXPECT_NEAR(p.rgba[2], 0.5 * alpha, 2e-6);
      EXPECT_FLOAT_EQ(p.volumeAlpha[0], p.rgba[3]);
      // every marched sample plus the back-up resample, and each hit's light cone (5 + 1)
      // unless the sun contributes nothing
      EXPECT_FLOAT_EQ(p.samples[0], float(n + 1 + (sun > 0.f ? 6 * n : 0))) << steps << " sun " << sun;
    }
  }
}

TEST(March, EarlyTerminationAtAlpha099) {
  // density 0.5: alpha after k samples is 1 - 0.5^k; the march stops once it reaches 0.99
  // (k = 7: 0.9921875) however many steps remain.
  Scene s = uniformScene(128, 0.5f);
  Plate p = renderPlate(s, uniformTextures());
  EXPECT_NEAR(p.rgba[3], 1.0 - std::pow(0.5, 7), 1e-6);
}

TEST(March, LowCoverageIsSkippedWithBigSteps) {
  // coverage 0.1 everywhere: W.r <= 0.1 is never sampled; the result is empty
  Scene s = uniformScene(64, 0.5f);
  Plate p = renderPlate(s, uniformTextures(255, 25));
  EXPECT_EQ(p.rgba[3], 0.f);
  EXPECT_EQ(p.samples[0], 0.f);
  EXPECT_EQ(p.cloudDistance[0], 100.f * s.camera.far_plane);
}

TEST(March, BelowTheHorizonFromTheGroundIsEmpty) {
  Scene s = uniformScene(16, 0.5f);
  s.camera.position = {0.f, 2.f, 0.f};
  s.camera.rotation_deg = {30.f, 0.f, 0.f};  // looking down
  Plate p = renderPlate(s, uniformTextures());
  EXPECT_EQ(p.rgba[3], 0.f);
  EXPECT_EQ(p.samples[0], 0.f);
}

TEST(March, FromBelowTheFirstHitIsAtTheLayerBase) {
  Scene s = uniformScene(16, 0.05f);
  s.camera.position = {0.f, 2.f, 0.f};
  Plate p = renderPlate(s, uniformTextures());
  EXPECT_GT(p.rgba[3], 0.f);
  // from below straight up: rs is at 1500 m; the first sample with density > 0 is one
  // small step in (h = 0 exactly has a zero gradient) after the 2-step back-up quirk
  EXPECT_GT(p.cloudDistance[0], 1498.f - 3 * 3500.f / 8);
  EXPECT_LT(p.cloudDistance[0], 1500.f + 2 * 3500.f / 8);
}

TEST(March, HighLayerAloneFromBelow) {
  // no volume (coverage below threshold) but a fully covered high layer: alpha is
  // saturate(remap(2*alto, 1 - cov, 1, 0, 1) * cov) with cov = saturate(r - CoverageHigh)
  Scene s = uniformScene(16, 0.5f);
  s.camera.position = {0.f, 2.f, 0.f};
  TextureSet t = uniformTextures(255, 25);
  t.alto.texels.assign(4, 153);  // 0.6 -> a = 1.2
  s.clouds.coverage_high = 1.f;  // CoverageHigh = 0: cov = 25/255
  Plate p = renderPlate(s, t);
  float cov = 25.f / 255.f, a = 2.f * 153.f / 255.f;
  float expect = (a - (1.f - cov)) / cov * cov;
  EXPECT_NEAR(p.rgba[3], std::min(1.f, expect), 1e-5f);
}

// ---- the two shortcut switches: clouds.big_steps and clouds.early_termination -------------

namespace {

/// A column with an empty gap: from 1600 m straight up (far plane 3000 m, 64 steps: 32 steps of
/// 93.75 m), full coverage, but the height profile (0.6, 0.6, 1, 1) makes the density 0 below
/// h = 0.6 (3600 m) and m above it.
Scene gapColumnScene(float m) {
  Scene s = uniformScene(64, m);
  s.camera.position = {0.f, 1600.f, 0.f};
  s.camera.far_plane = 3000.f;
  s.clouds.gradient_low = s.clouds.gradient_med = s.clouds.gradient_high = {0.6f, 0.6f, 1.f, 1.f};
  return s;
}

}  // namespace

TEST(March, WithoutBigStepsTheUniformColumnTakesOneSampleAStep) {
  // big_steps false: stepLength is 1 from the start, so the first hit does not back up and
  // the march takes exactly steps/2 samples (against steps/2 + 2 and a resample with them).
  for (Integration mode : {Integration::Reference, Integration::Convergent})
    for (int steps : {8, 16, 64}) {
      const float m = 0.05f;
      Scene s = uniformScene(steps, m);
      s.clouds.integration = mode;
      s.clouds.big_steps = false;
      Plate p = renderPlate(s, uniformTextures());
      const int n = steps / 2;
      const double dt = 400.0 / n, sigma = m * 64.0 / 3500.0;
      const double alpha = mode == Integration::Reference ? 1.0 - std::pow(1.0 - m, n) : 1.0 - std::exp(-sigma * n * dt);
      EXPECT_NEAR(p.rgba[3], alpha, 2e-6) << steps;
      EXPECT_NEAR(p.rgba[0], 0.5 * alpha, 2e-6) << steps;
      EXPECT_EQ(p.samples[0], float(n)) << steps;
      // the first sample is the march's start, the camera itself
      EXPECT_EQ(p.cloudDistance[0], 0.f) << steps;
      s.clouds.big_steps = true;
      EXPECT_EQ(renderPlate(s, uniformTextures()).samples[0], float(n + 3)) << steps;
    }
}

TEST(March, BigStepsOverAnEmptyGapBackUpIntoIt) {
  // Step k is at 1600 + 93.75 k m; the density is m from k = 22 (3662.5 m) on.
  // Big steps: k = 0..10 sampled empty, then stepLength 3: 13, 16, 19, 22 (a hit) -> back up to
  // 20 and resample there with the stale h of 22 (the quirk: density m), 21 is empty, 22..31
  // hit: 11 hits, 11 + 4 + 1 + 11 = 27 samples, first hit at 20 steps (1875 m).
  // No big steps: every k = 0..31 sampled, 22..31 hit: 10 hits, 32 samples, first hit 2062.5 m.
  const float m = 0.05f;
  Scene s = gapColumnScene(m);
  Plate on = renderPlate(s, uniformTextures());
  s.clouds.big_steps = false;
  Plate off = renderPlate(s, uniformTextures());
  EXPECT_NEAR(on.rgba[3], 1.0 - std::pow(1.0 - m, 11), 2e-6);
  EXPECT_EQ(on.samples[0], 27.f);
  EXPECT_NEAR(on.cloudDistance[0], 1875.f, 1e-2f);
  EXPECT_NEAR(off.rgba[3], 1.0 - std::pow(1.0 - m, 10), 2e-6);
  EXPECT_NEAR(off.rgba[0], 0.5 * (1.0 - std::pow(1.0 - m, 10)), 2e-6);
  EXPECT_EQ(off.samples[0], 32.f);
  EXPECT_NEAR(off.cloudDistance[0], 2062.5f, 1e-2f);
}

TEST(March, EarlyTerminationStopsAtTheFirstStepOverTheThreshold) {
  // density 0.5: alpha after k samples is 1 - 0.5^k, exact in float. The march stops at the
  // first k with alpha >= t (>=: t = 0.75 stops at k = 2 exactly); each hit is one sample, the
  // big steps' back-up adds one resample.
  const std::pair<float, int> cases[] = {{0.f, 0}, {0.5f, 1}, {0.75f, 2}, {0.8f, 3}, {0.9f, 4}, {0.99f, 7}, {0.999f, 10}};
  for (bool big : {true, false})
    for (auto [t, k] : cases) {
      Scene s = uniformScene(128, 0.5f);
      s.clouds.big_steps = big;
      s.clouds.early_termination = t;
      Plate p = renderPlate(s, uniformTextures());
      EXPECT_EQ(p.rgba[3], k ? float(1.0 - std::pow(0.5, k)) : 0.f) << t << " big " << big;
      EXPECT_EQ(p.samples[0], float(k + (big && k ? 1 : 0))) << t << " big " << big;
    }
}

TEST(March, EarlyTerminationInConvergentModeStopsAtTheFirstStepOverTheThreshold) {
  // convergent, density 1, 16 steps straight up: 8 + 2 steps of 50 m, each of opacity
  // a = 1 - exp(-64/3500 * 50); alpha after k steps is 1 - (1 - a)^k
  const double a = -std::expm1(-64.0 / 3500.0 * 50.0);
  for (bool big : {true, false})
    for (float t : {0.7f, 0.9f, 0.95f, 0.99f}) {
      int k = 1;
      while (1.0 - std::pow(1.0 - a, k) < t) ++k;
      ASSERT_GT(1.0 - std::pow(1.0 - a, k) - t, 1e-4) << "the threshold must not sit on a step";
      Scene s = uniformScene(16, 1.f);
      s.clouds.integration = Integration::Convergent;
      s.clouds.big_steps = big;
      s.clouds.early_termination = t;
      Plate p = renderPlate(s, uniformTextures());
      EXPECT_NEAR(p.rgba[3], 1.0 - std::pow(1.0 - a, k), 2e-6) << t;
      EXPECT_EQ(p.samples[0], float(k + (big ? 1 : 0))) << t << " big " << big;
    }
}

TEST(March, AlphaPassesTheOriginalThresholdOnlyWithoutEarlyTermination) {
  // 128 steps straight up: 66 steps of 6.25 m are there (64 without big steps), each of
  // opacity a: the density m = 0.1 (reference) or 1 - exp(-(64 / 3500) * 6.25) at m = 1
  // (convergent). At 0.99 the march stops at the first k with 1 - (1 - a)^k >= 0.99 (k = 44
  // and 41); at 1 it takes every step and alpha ends well past 0.99.
  for (Integration mode : {Integration::Reference, Integration::Convergent})
    for (bool big : {true, false}) {
      const bool ref = mode == Integration::Reference;
      const float m = ref ? 0.1f : 1.f;
      const double a = ref ? 0.1 : -std::expm1(-64.0 / 3500.0 * 6.25);
      int k = 1;
      while (1.0 - std::pow(1.0 - a, k) < 0.99) ++k;
      EXPECT_EQ(k, ref ? 44 : 41);
      Scene s = uniformScene(128, m);
      s.clouds.integration = mode;
      s.clouds.big_steps = big;
      Plate orig = renderPlate(s, uniformTextures());
      s.clouds.early_termination = 1.f;
      Plate exact = renderPlate(s, uniformTextures());
      const int n = big ? 66 : 64;
      EXPECT_NEAR(orig.rgba[3], 1.0 - std::pow(1.0 - a, k), 4e-6) << "big " << big;
      EXPECT_GE(orig.rgba[3], 0.99f);
      EXPECT_LT(orig.rgba[3], 0.992f);
      EXPECT_EQ(orig.samples[0], float(k + big));
      EXPECT_NEAR(exact.rgba[3], 1.0 - std::pow(1.0 - a, n), 4e-6) << "big " << big;
      EXPECT_GT(exact.rgba[3], 0.998f) << "big " << big;
      EXPECT_EQ(exact.samples[0], float(n + big));
    }
}

TEST(March, LightCutoffMarchesConesOnlyInFrontOfTheCutoff) {
  // Reference mode, density 0.2 a step, no big steps or early termination: the hit k sees
  // transmittance 0.8^k in front, so with cutoff 0.5 the hits 0..3 (1, 0.8, 0.64, 0.512)
  // march their cone and the rest reuse the cone of hit 3; with cutoff 1 only hit 0 does.
  // The cloud ends at h = 0.9 (4650 m; the profile (0, 0, 0.9, 0.9)) above the camera at
  // 4300 m, so the cones of higher hits leave it sooner: the light they would get differs.
  const int steps = 32, n = steps / 2;
  Scene s = uniformScene(steps, 0.2f);
  s.camera.position = {0.f, 4300.f, 0.f};
  s.clouds.gradient_low = s.clouds.gradient_med = s.clouds.gradient_high = {0.f, 0.f, 0.9f, 0.9f};
  s.clouds.big_steps = false;
  s.clouds.early_termination = 1.f;
  s.clouds.sun_light_factor = 1.f;
  const Plate all = renderPlate(s, uniformTextures());
  s.clouds.light_cutoff = 1.f;
  const Plate one = renderPlate(s, uniformTextures());
  const float perCone = one.samples[0] - float(n);
  ASSERT_GT(perCone, 0.f);
  s.clouds.light_cutoff = 0.5f;
  const Plate half = renderPlate(s, uniformTextures());
  EXPECT_EQ(half.samples[0], float(n) + 4.f * perCone);
  EXPECT_GT(all.samples[0], float(n) + 10.f * perCone);
  // the light does not touch alpha; the colour changes only by the light of the hits behind
  // the cutoff, and less the later the cutoff
  EXPECT_EQ(half.rgba[3], all.rgba[3]);
  EXPECT_EQ(one.rgba[3], all.rgba[3]);
  EXPECT_NE(half.rgba[0], all.rgba[0]);
  s.clouds.light_cutoff = 0.15f;  // hits 0..8 (0.8^8 = 0.168): the reused cone is near the cloud top
  const Plate late = renderPlate(s, uniformTextures());
  EXPECT_EQ(late.samples[0], float(n) + 9.f * perCone);
  EXPECT_LT(std::fabs(late.rgba[0] - all.rgba[0]), std::fabs(half.rgba[0] - all.rgba[0]));
  EXPECT_LE(std::fabs(half.rgba[0] - all.rgba[0]), std::fabs(one.rgba[0] - all.rgba[0]));
}
