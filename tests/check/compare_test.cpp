// comparePlates: metrics against hand-computed values, idiff-style thresholds at their
// boundaries, and where the error is located (isolated, uniform, edges, seams, horizon).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "check/localize.h"
#include "clouds/check.h"
#include "common/check_plates.h"
#include "clouds/error.h"

using namespace clouds;

namespace {

/// A cloud-like plate: soft-edged discs of premultiplied white-blue, shaded top to bottom,
/// over empty sky (alpha 0).
CheckPlate cloudPlate(int w, int h) {
  CheckPlate p;
  p.width = w, p.height = h;
  p.rgba.assign(size_t(w) * h * 4, 0.f);
  const double discs[3][3] = {{0.3, 0.4, 0.22}, {0.7, 0.55, 0.28}, {0.5, 0.8, 0.15}};  // centre, radius in w units
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double a = 0;
      for (const auto& d : discs) {
        const double dist = std::hypot(x + 0.5 - d[0] * w, y + 0.5 - d[1] * h);
        a = std::max(a, std::clamp((d[2] * w - dist) / 4.0, 0.0, 1.0));
      }
      const double shade = 1.0 - 0.4 * y / h;
      float* px = &p.rgba[(size_t(y) * w + x) * 4];
      px[0] = float(0.85 * shade * a), px[1] = float(0.9 * shade * a), px[2] = float(1.0 * shade * a);
      px[3] = float(a);
    }
  return p;
}

using clouds::testing::at;
using clouds::testing::constantPlate;

CheckOptions noFlip(CheckThresholds t = {}) {
  CheckOptions o;
  o.thresholds = t;
  o.flip = false;
  return o;
}

}  // namespace

TEST(Compare, IdenticalPlatesPassWithZeroMetrics) {
  const CheckPlate a = cloudPlate(64, 40);
  const CheckReport r = comparePlates(a, a);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass);
  EXPECT_EQ(verdictExitCode(r.verdict), 0);
  for (const ChannelError& c : r.channels) {
    EXPECT_EQ(c.maxAbs, 0.0);
    EXPECT_EQ(c.meanAbs, 0.0);
    EXPECT_EQ(c.rmse, 0.0);
    EXPECT_EQ(c.relMse, 0.0);
    EXPECT_TRUE(std::isinf(c.psnr));
    EXPECT_EQ(c.maxX, -1);
  }
  EXPECT_EQ(r.pixelsOverWarn, 0u);
  EXPECT_EQ(r.pixelsOverFail, 0u);
  ASSERT_TRUE(r.flipComputed);
  EXPECT_EQ(r.meanFlip, 0.0);
  EXPECT_EQ(r.localisation.pattern, "none");
  EXPECT_EQ(r.localisation.pixels, 0u);
}

TEST(Compare, MetricsMatchHandComputedValues) {
  // 4x1 plate of 0.5; the candidate's R of pixel 0 is 0.75: d = (0.25, 0, 0, 0) in R
  CheckPlate ref = constantPlate(4, 1, 0.5f), cand = ref;
  at(cand, 0, 0, 0) = 0.75f;
  const CheckReport r = comparePlates(ref, cand, noFlip());
  const ChannelError& R = r.channels[0];
  EXPECT_DOUBLE_EQ(R.maxAbs, 0.25);
  EXPECT_EQ(R.maxX, 0);
  EXPECT_EQ(R.maxY, 0);
  EXPECT_DOUBLE_EQ(R.meanAbs, 0.0625);
  EXPECT_DOUBLE_EQ(R.bias, 0.0625);
  EXPECT_DOUBLE_EQ(R.rmse, 0.125);                         // sqrt(0.0625 / 4)
  EXPECT_NEAR(R.psnr, 10.0 * std::log10(64.0), 1e-12);      // 18.06 dB
  EXPECT_NEAR(R.relMse, 0.0625 / (0.25 + 0.01) / 4.0, 1e-15);
  for (int c = 1; c < 4; ++c) EXPECT_EQ(r.channels[c].maxAbs, 0.0);
  // over all 16 values
  EXPECT_DOUBLE_EQ(r.all.rmse, 0.0625);
  EXPECT_NEAR(r.all.psnr, 10.0 * std::log10(256.0), 1e-12);  // 24.08 dB
  EXPECT_EQ(r.all.maxChannel, 0);
  EXPECT_DOUBLE_EQ(r.all.meanAbs, 0.25 / 16.0);
}

TEST(Compare, OnePixelChangeIsFoundAndLocated) {
  const CheckPlate ref = cloudPlate(64, 40);
  CheckPlate cand = ref;
  at(cand, 13, 7, 2) += 0.3f;
  CheckOptions pure;
  pure.warnIsolatedHardFail = false;
  const CheckReport r = comparePlates(ref, cand, pure);
  EXPECT_EQ(r.verdict, CheckVerdict::Fail);  // 0.3 > --hardfail 0.25
  // one isolated pixel is all that fails: without the scene's allowance, a warning
  EXPECT_EQ(comparePlates(ref, cand).verdict, CheckVerdict::Warn);
  EXPECT_EQ(r.channels[2].maxX, 13);
  EXPECT_EQ(r.channels[2].maxY, 7);
  EXPECT_EQ(r.all.maxX, 13);
  EXPECT_EQ(r.all.maxY, 7);
  EXPECT_EQ(r.all.maxChannel, 2);
  EXPECT_EQ(r.pixelsOverFail, 1u);
  const ErrorLocalisation& l = r.localisation;
  EXPECT_EQ(l.pixels, 1u);
  EXPECT_EQ(l.x0, 13);
  EXPECT_EQ(l.y0, 7);
  EXPECT_EQ(l.x1, 13);
  EXPECT_EQ(l.y1, 7);
  EXPECT_DOUBLE_EQ(l.centroidX, 13.0);
  EXPECT_DOUBLE_EQ(l.centroidY, 7.0);
  EXPECT_EQ(l.pattern, "isolated");
  EXPECT_EQ(l.classPixels[int(ErrorClass::Isolated)], 1u);
  EXPECT_DOUBLE_EQ(l.classEnergy[int(ErrorClass::Isolated)], 1.0);
  EXPECT_GT(r.meanFlip, 0.0);
  // FLIP sees it where it is
  const size_t peak = std::max_element(r.flipMap.begin(), r.flipMap.end()) - r.flipMap.begin();
  EXPECT_LE(std::abs(int(peak % 64) - 13), 1);
  EXPECT_LE(std::abs(int(peak / 64) - 7), 1);
}

TEST(Compare, OffsetOfOneChannelFailsUnderDefaultsAndIsUniform) {
  const CheckPlate ref = cloudPlate(80, 48);
  for (int c = 0; c < 4; ++c) {
    CheckPlate cand = ref;
    for (size_t i = 0; i < cand.rgba.size() / 4; ++i) cand.rgba[i * 4 + c] += 0.05f;
    const CheckReport r = comparePlates(ref, cand, noFlip());
    EXPECT_EQ(r.verdict, CheckVerdict::Fail) << "channel " << c;
    EXPECT_EQ(verdictExitCode(r.verdict), 2);
    EXPECT_NEAR(r.percentOverFail, 100.0, 1e-9);
    EXPECT_NEAR(r.channels[c].meanAbs, 0.05, 1e-6);
    EXPECT_NEAR(r.channels[c].bias, 0.05, 1e-6);
    EXPECT_EQ(r.localisation.pattern, "uniform") << r.localisation.hint;
    EXPECT_TRUE(r.localisation.uniform);
    EXPECT_EQ(r.localisation.uniformChannel, c);
    EXPECT_NEAR(r.localisation.uniformOffset, 0.05, 1e-6);
    EXPECT_NE(r.localisation.hint.find("real bug"), std::string::npos);
  }
  // only where there is cloud: still uniform over the covered pixels
  CheckPlate cand = ref;
  for (size_t i = 0; i < cand.rgba.size() / 4; ++i)
    if (cand.rgba[i * 4 + 3] > 0.02f) cand.rgba[i * 4 + 1] -= 0.05f;
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.localisation.pattern, "uniform");
  EXPECT_NEAR(r.localisation.uniformOffset, -0.05, 1e-6);
}

TEST(Compare, ScaledColourIsWidespreadNotUniform) {
  const CheckPlate ref = cloudPlate(80, 48);
  CheckPlate cand = ref;
  for (size_t i = 0; i < cand.rgba.size(); ++i)
    if (i % 4 != 3) cand.rgba[i] *= 1.1f + 0.2f * float(i % 7) / 7.f;
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.verdict, CheckVerdict::Fail);
  EXPECT_FALSE(r.localisation.uniform);
  EXPECT_EQ(r.localisation.pattern, "widespread") << r.localisation.hint;
}

// ---- thresholds, idiff semantics: strict comparisons at every boundary ----

TEST(Thresholds, FailIsStrictPerPixelAnyChannel) {
  // 20x10 = 200 pixels; one pixel's G off by 2^-5 (exact in float)
  CheckPlate ref = constantPlate(20, 10, 0.5f), cand = ref;
  at(cand, 3, 4, 1) = 0.5f + 0.03125f;
  CheckThresholds t;
  t.failPercent = 0, t.warn = 1, t.hardWarn = 1;
  t.fail = 0.03125;  // equal: not over
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Pass);
  t.fail = 0.03;  // over, and 0.5% > 0 %
  const CheckReport r = comparePlates(ref, cand, noFlip(t));
  EXPECT_EQ(r.verdict, CheckVerdict::Fail);
  EXPECT_EQ(r.pixelsOverFail, 1u);
  EXPECT_DOUBLE_EQ(r.percentOverFail, 0.5);
}

TEST(Thresholds, FailPercentIsStrict) {
  CheckPlate ref = constantPlate(20, 10, 0.5f), cand = ref;  // 1 pixel = 0.5%
  at(cand, 0, 0, 0) = 0.5625f;                               // d = 1/16
  at(cand, 5, 5, 3) = 0.4375f;
  CheckThresholds t;
  t.fail = 0.05, t.hardFail = 1, t.warn = 1, t.hardWarn = 1;
  t.failPercent = 1.0;  // 2 pixels = 1.0%: not more than
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Pass);
  t.failPercent = 0.99;
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Fail);
}

TEST(Thresholds, HardFailIgnoresThePercentage) {
  CheckPlate ref = constantPlate(20, 10, 0.5f), cand = ref;
  at(cand, 19, 9, 2) = 0.25f;  // d = 0.25
  CheckThresholds t;
  t.failPercent = 100, t.warn = 1, t.hardWarn = 1;
  t.hardFail = 0.25;  // equal: not over
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Pass);
  t.hardFail = 0.2499;
  CheckOptions pure = noFlip(t);
  pure.warnIsolatedHardFail = false;  // idiff's rule as it is (a lone outlier only warns by default)
  const CheckReport r = comparePlates(ref, cand, pure);
  EXPECT_EQ(r.verdict, CheckVerdict::Fail);
  EXPECT_NE(r.reason.find("hardfail"), std::string::npos);
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Warn);
}

TEST(Thresholds, WarnWarnPercentAndHardWarn) {
  CheckPlate ref = constantPlate(20, 10, 0.5f), cand = ref;
  at(cand, 1, 1, 0) = 0.5f + 0.015625f;  // d = 2^-6
  CheckThresholds t;
  t.fail = 1, t.hardFail = 1, t.hardWarn = 1, t.warnPercent = 0;
  t.warn = 0.015625;  // equal: not over
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Pass);
  t.warn = 0.015;
  CheckReport r = comparePlates(ref, cand, noFlip(t));
  EXPECT_EQ(r.verdict, CheckVerdict::Warn);
  EXPECT_EQ(verdictExitCode(r.verdict), 1);
  t.warnPercent = 0.5;  // 1 pixel = 0.5%: not more than
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Pass);
  t.hardWarn = 0.015625;  // equal: no warning
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Pass);
  t.hardWarn = 0.0156;
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Warn);
  // a failure outranks a warning
  t.fail = 0.01, t.failPercent = 0;
  EXPECT_EQ(comparePlates(ref, cand, noFlip(t)).verdict, CheckVerdict::Fail);
}

TEST(Thresholds, DefaultsAsDocumented) {
  const CheckThresholds t;
  EXPECT_EQ(t.warn, 0.01);
  EXPECT_EQ(t.warnPercent, 0.25);
  EXPECT_EQ(t.hardWarn, 0.1);
  EXPECT_EQ(t.fail, 0.02);
  EXPECT_EQ(t.failPercent, 0.5);
  EXPECT_EQ(t.hardFail, 0.25);
  // 20x10: one pixel 0.05 off is 0.5% over --fail (allowed) but 0.5% over --warn (> 0.25%): warn
  CheckPlate ref = constantPlate(20, 10, 0.5f), cand = ref;
  at(cand, 2, 2, 0) += 0.05f;
  EXPECT_EQ(comparePlates(ref, cand, noFlip()).verdict, CheckVerdict::Warn);
  // two such pixels: 1% over --fail: fail
  at(cand, 3, 2, 0) += 0.05f;
  EXPECT_EQ(comparePlates(ref, cand, noFlip()).verdict, CheckVerdict::Fail);
  // filtering-like noise: 0.06% of pixels 0.012 off passes (1 pixel in 100x20 = 0.05%)
  CheckPlate big = constantPlate(100, 20, 0.5f), noisy = big;
  at(noisy, 50, 10, 1) += 0.012f;
  EXPECT_EQ(comparePlates(big, noisy, noFlip()).verdict, CheckVerdict::Pass);
}

TEST(Thresholds, BadValuesAreRejected) {
  const CheckPlate a = constantPlate(4, 4, 0.5f);
  CheckThresholds t;
  t.failPercent = 101;
  EXPECT_THROW(comparePlates(a, a, noFlip(t)), Error);
  t = {};
  t.fail = -1;
  EXPECT_THROW(comparePlates(a, a, noFlip(t)), Error);
}

TEST(Compare, SizeMismatchIsAnError) {
  try {
    comparePlates(constantPlate(4, 4, 0.f), constantPlate(4, 5, 0.f));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("size mismatch"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("4x5"), std::string::npos);
  }
}

TEST(Compare, NanInTheCandidateFails) {
  CheckPlate ref = constantPlate(10, 10, 0.5f), cand = ref;
  at(cand, 4, 4, 1) = std::nanf("");
  CheckThresholds t;
  t.fail = 1, t.hardFail = 2, t.failPercent = 100;  // nothing else could fail it
  const CheckReport r = comparePlates(ref, cand, noFlip(t));
  EXPECT_EQ(r.verdict, CheckVerdict::Fail);
  EXPECT_EQ(r.nonFinite, 1u);
  EXPECT_EQ(r.all.maxX, 4);
  EXPECT_EQ(r.all.maxY, 4);
  // NaN in both at the same place is not a difference
  at(ref, 4, 4, 1) = std::nanf("");
  EXPECT_EQ(comparePlates(ref, cand, noFlip()).verdict, CheckVerdict::Pass);
}

// ---- localisation ----

TEST(Localise, RimNoiseIsCloudEdge) {
  const CheckPlate ref = cloudPlate(96, 64);
  CheckPlate cand = ref;
  // what fixed-point filter weights do: small errors where the cloud thins out
  size_t rim = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x) {
      const float a = at(ref, x, y, 3);
      if (a > 0.05f && a < 0.95f) at(cand, x, y, 3) += ((x + y) % 2 ? 0.03f : -0.03f), ++rim;
    }
  ASSERT_GT(rim, 50u);
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.localisation.pattern, "cloud_edge") << r.localisation.hint;
  EXPECT_GT(r.localisation.classEnergy[int(ErrorClass::CloudEdge)], 0.9);
  EXPECT_NE(r.localisation.hint.find("filtering/float"), std::string::npos);
}

TEST(Localise, ColumnIsASeam) {
  CheckPlate ref = constantPlate(96, 64, 0.f);
  for (size_t i = 0; i < ref.rgba.size(); ++i) ref.rgba[i] = 0.6f;  // a sky full of cloud
  CheckPlate cand = ref;
  for (int y = 0; y < 64; ++y) at(cand, 40, y, 0) += 0.04f;
  for (int y = 0; y < 64; y += 2) at(cand, 41, y, 0) += 0.03f;  // a ragged second column
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.localisation.pattern, "seam") << r.localisation.hint;
  ASSERT_FALSE(r.localisation.seamColumns.empty());
  EXPECT_EQ(r.localisation.seamColumns[0], 40);
  EXPECT_TRUE(r.localisation.seamRows.empty());
  EXPECT_NE(r.localisation.hint.find("columns 40"), std::string::npos);
}

TEST(Localise, HorizonBandFromTheCamera) {
  CheckPlate ref = constantPlate(120, 90, 0.7f);
  ref.camera = demoScene().camera;  // pitch 0: the horizon crosses the middle row
  const auto mask = check::horizonMaskFromCamera(*ref.camera, 120, 90, 2.0);
  CheckPlate cand = ref;
  size_t band = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x)
      if (mask[size_t(y) * 120 + x]) at(cand, x, y, 2) += 0.03f + 0.01f * (x % 3), ++band;
  ASSERT_GT(band, 0u);
  EXPECT_FALSE(mask[0]);                    // the top row looks 30 degrees up
  EXPECT_TRUE(mask[size_t(44) * 120 + 60]);  // the middle looks level
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.localisation.horizonSource, "camera");
  EXPECT_EQ(r.localisation.pattern, "horizon") << r.localisation.hint;
  EXPECT_EQ(r.localisation.classPixels[int(ErrorClass::Horizon)], band);

  // without a camera the same error is a band of rows; --horizon-row names it
  ref.camera.reset(), cand.camera.reset();
  CheckOptions o = noFlip();
  o.horizonRow = 45;
  const CheckReport withRow = comparePlates(ref, cand, o);
  EXPECT_EQ(withRow.localisation.horizonSource, "horizon-row");
  EXPECT_EQ(withRow.localisation.pattern, "horizon") << withRow.localisation.hint;
  const CheckReport unknown = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(unknown.localisation.horizonSource, "unknown");
  EXPECT_NE(unknown.localisation.pattern, "horizon");
}

TEST(Localise, ScatteredPixelsAreIsolated) {
  const CheckPlate ref = cloudPlate(96, 64);
  CheckPlate cand = ref;
  for (int k = 0; k < 12; ++k) at(cand, 5 + 7 * k, 3 + 5 * k, k % 4) += 0.04f;  // hash-mode-like outliers
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.localisation.pixels, 12u);
  EXPECT_EQ(r.localisation.pattern, "isolated");
  EXPECT_EQ(r.localisation.x0, 5);
  EXPECT_EQ(r.localisation.x1, 5 + 7 * 11);
  EXPECT_TRUE(r.localisation.seamRows.empty());
  EXPECT_TRUE(r.localisation.seamColumns.empty());
}

TEST(Localise, WarnLevelErrorsAreLocatedWhenNothingFails) {
  const CheckPlate ref = cloudPlate(64, 40);
  CheckPlate cand = ref;
  at(cand, 30, 20, 0) += 0.015f;
  const CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.pixelsOverFail, 0u);
  EXPECT_EQ(r.localisation.threshold, r.thresholds.warn);
  EXPECT_EQ(r.localisation.pixels, 1u);
  EXPECT_EQ(r.localisation.x0, 30);
}
