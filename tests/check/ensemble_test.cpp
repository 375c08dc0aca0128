// The reference's allowance (clouds/check.h, docs/CLOUDCHECK.md): the render perturbation is
// exact at zero and reaches the uniforms it names; the ensemble is a fixed balanced list;
// on the seed-asset scene the allowance is large only at a small share of pixels; a plate
// rendered under another ulp-scale perturbation (what a correct GPU port is) passes with the
// allowance where its plain check fails, while real bugs still fail; the verdict arithmetic
// on hand-made plates; the reference read back from an EXR with its scene header.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "clouds/check.h"
#include "common/check_plates.h"
#include "clouds/error.h"
#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "common/scratch.h"
#include "render/seed_scene.h"

using namespace clouds;
using test::sameBits;

namespace {

/// The seed-asset scene at the size of the ensemble tests (a cumulus sky from below).
Scene seedScene() { return test::seedAssetScene(240, 135, 64); }

CheckOptions noFlip() {
  CheckOptions o;
  o.flip = false;
  return o;
}

/// The plate as a CheckPlate without an allowance (what a foreign EXR is).
CheckPlate asCandidate(const Plate& p) {
  CheckPlate c;
  c.width = p.width, c.height = p.height, c.rgba = p.rgba;
  return c;
}

CheckPlate render(const Scene& s, const RenderPerturbation& p = {}) {
  auto t = loadTextures(s);
  RenderOptions o;
  o.perturbation = p;
  return asCandidate(renderPlate(s, *t, o));
}

/// The reference of the seed scene with its allowance, rendered once for the tests that share it.
const CheckPlate& seedReference() {
  static const CheckPlate ref = renderCheckReference(seedScene());
  return ref;
}

using clouds::testing::at;
using clouds::testing::constantPlate;

}  // namespace

// ---- the render perturbation ----

TEST(Perturbation, ZeroIsTheReferenceBits) {
  const Scene s = seedScene();
  auto t = loadTextures(s);
  const Plate plain = renderPlate(s, *t);
  RenderOptions o;
  o.perturbation.weather = -0.f;  // a negative zero is a zero too
  const Plate zero = renderPlate(s, *t, o);
  EXPECT_TRUE(sameBits(plain.rgba, zero.rgba));
  EXPECT_TRUE(sameBits(plain.cloudDistance, zero.cloudDistance));
  EXPECT_TRUE(sameBits(plain.samples, zero.samples));
  // every field reaches the plate (else the ensemble would measure nothing)
  for (int field = 0; field < 6; ++field) {
    RenderPerturbation p;
    if (field == 0) p.weather = 3e-4f;
    if (field == 1) p.shape = 3e-4f;
    if (field == 2) p.detail = 3e-4f;
    if (field >= 3) p.position[field - 3] = 1e-3f;
    o.perturbation = p;
    EXPECT_FALSE(sameBits(plain.rgba, renderPlate(s, *t, o).rgba)) << "field " << field;
  }
}

// Each field is the uniform shift its header comment names: the same bits as the scene whose
// parameter is shifted likewise (where the uniform is the parameter itself).
TEST(Perturbation, FieldsAreTheNamedUniformShifts) {
  const Scene s = seedScene();
  auto t = loadTextures(s);
  RenderOptions o;
  o.perturbation.shape = 0.01f;
  Scene shifted = s;
  shifted.clouds.low_freq_min -= 0.01f;
  shifted.clouds.low_freq_max -= 0.01f;
  EXPECT_TRUE(sameBits(renderPlate(s, *t, o).rgba, renderPlate(shifted, *t).rgba)) << "shape";

  o.perturbation = {};
  o.perturbation.detail = 0.05f;
  shifted = s;
  shifted.clouds.high_freq_modifier *= 1.05f;
  EXPECT_TRUE(sameBits(renderPlate(s, *t, o).rgba, renderPlate(shifted, *t).rgba)) << "detail";

  o.perturbation = {};
  o.perturbation.position[0] = 0.5f, o.perturbation.position[1] = -0.25f, o.perturbation.position[2] = 2.f;
  shifted = s;
  shifted.camera.position[0] += 0.5f, shifted.camera.position[1] -= 0.25f, shifted.camera.position[2] += 2.f;
  EXPECT_TRUE(sameBits(renderPlate(s, *t, o).rgba, renderPlate(shifted, *t).rgba)) << "position";

  // weather adds to the coverage samples: more coverage, more cloud
  auto meanAlpha = [](const Plate& p) {
    double a = 0;
    for (size_t i = 3; i < p.rgba.size(); i += 4) a += p.rgba[i];
    return a;
  };
  o.perturbation = {};
  o.perturbation.weather = 0.02f;
  const double more = meanAlpha(renderPlate(s, *t, o));
  o.perturbation.weather = -0.02f;
  const double less = meanAlpha(renderPlate(s, *t, o));
  EXPECT_GT(more, meanAlpha(renderPlate(s, *t)));
  EXPECT_LT(less, meanAlpha(renderPlate(s, *t)));
}

// ---- the ensemble ----

TEST(Ensemble, MembersAreAFixedBalancedList) {
  const EnsembleOptions o;
  const auto list = ensemblePerturbations(o);
  ASSERT_EQ(int(list.size()), o.members);
  const auto again = ensemblePerturbations(o);
  for (size_t k = 0; k < list.size(); ++k) {
    const RenderPerturbation& p = list[k];
    EXPECT_EQ(std::fabs(p.weather), o.weather);
    EXPECT_EQ(std::fabs(p.shape), o.shape);
    EXPECT_EQ(std::fabs(p.detail), o.detail);
    for (float v : p.position) EXPECT_EQ(std::fabs(v), o.position);
    EXPECT_EQ(p.weather, again[k].weather);
    EXPECT_EQ(p.position[2], again[k].position[2]);
    if (k % 2) {  // antithetic pairs
      EXPECT_EQ(p.weather, -list[k - 1].weather);
      EXPECT_EQ(p.detail, -list[k - 1].detail);
      EXPECT_EQ(p.position[1], -list[k - 1].position[1]);
    }
  }
  // each field is pushed both ways, and each pair of the fields weather, shape, detail alike
  // as often as opposed
  auto sign = [](float v) { return v > 0 ? 1 : -1; };
  int sum[3] = {0, 0, 0}, ws = 0, wd = 0, sd = 0;
  for (const auto& p : list) {
    sum[0] += sign(p.weather), sum[1] += sign(p.shape), sum[2] += sign(p.detail);
    ws += sign(p.weather) * sign(p.shape), wd += sign(p.weather) * sign(p.detail), sd += sign(p.shape) * sign(p.detail);
  }
  EXPECT_EQ(sum[0], 0);
  EXPECT_EQ(sum[1], 0);
  EXPECT_EQ(sum[2], 0);
  EXPECT_EQ(ws, 0);
  EXPECT_EQ(wd, 0);
  EXPECT_EQ(sd, 0);
  // 16 distinct sign patterns, then the list again at half the magnitudes
  EnsembleOptions many = o;
  many.members = 20;
  const auto longer = ensemblePerturbations(many);
  for (size_t a = 0; a < 16; ++a)
    for (size_t b = a + 1; b < 16; ++b) {
      const auto& p = longer[a];
      const auto& q = longer[b];
      EXPECT_FALSE(p.weather == q.weather && p.shape == q.shape && p.detail == q.detail &&
                   p.position[0] == q.position[0] && p.position[1] == q.position[1] && p.position[2] == q.position[2])
          << a << " " << b;
    }
  EXPECT_EQ(longer[17].weather, 0.5f * longer[1].weather);
  EXPECT_EQ(longer[19].position[0], 0.5f * longer[3].position[0]);
  EnsembleOptions bad = o;
  bad.members = -1;
  EXPECT_THROW(ensemblePerturbations(bad), Error);
}

TEST(Ensemble, AllowanceIsLargeOnlyAtASmallShareOfPixels) {
  const CheckPlate& ref = seedReference();
  ASSERT_EQ(ref.allowance.size(), size_t(ref.width) * ref.height);
  ASSERT_TRUE(ref.ensemble.has_value());
  // the exact plate is renderCheckPlate's
  EXPECT_TRUE(sameBits(ref.rgba, renderCheckPlate(seedScene()).rgba));
  std::vector<float> sorted = ref.allowance;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double fragile = double(std::count_if(sorted.begin(), sorted.end(), [](float a) { return a > 0.02f; })) / n;
  std::printf("allowance: median %.3g, 90%% %.3g, 99%% %.3g, max %.3g; over 0.02: %.3f%% of %zu pixels\n",
              sorted[n / 2], sorted[n * 9 / 10], sorted[n * 99 / 100], sorted.back(), 100.0 * fragile, n);
  EXPECT_GT(fragile, 0.0);   // the march's discontinuities are there, and the ensemble finds them
  // but only at a share of the pixels (9.8 % here, a view into a broken layer at 64 steps)
  EXPECT_LT(fragile, 0.15);
  // elsewhere it moves the plate by what filtering noise does: the median pixel and nine in ten
  // keep their allowance under --warn and --fail, so the plain thresholds judge them
  EXPECT_LT(sorted[n / 2], 0.01f);
  EXPECT_LT(sorted[n * 9 / 10], 0.02f);
  EXPECT_GT(sorted.back(), 0.1f);         // and where a decision flips, by a jump
}

// The dilation is a max filter of the undilated allowance, its radius in cloud-image pixels.
TEST(Ensemble, AllowanceIsDilatedInCloudImagePixels) {
  for (int ds : {1, 2}) {
    Scene s = test::smallDefaultScene(96, 54, 32);
    s.clouds.downsample = ds;
    EnsembleOptions o;
    o.members = 4;
    o.dilate = 0;
    const CheckPlate raw = renderCheckReference(s, o);
    o.dilate = 1;
    const CheckPlate dilated = renderCheckReference(s, o);
    ASSERT_EQ(raw.allowance.size(), dilated.allowance.size());
    size_t grown = 0;
    for (int y = 0; y < 54; ++y)
      for (int x = 0; x < 96; ++x) {
        float m = 0.f;
        for (int yy = std::max(0, y - ds); yy <= std::min(53, y + ds); ++yy)
          for (int xx = std::max(0, x - ds); xx <= std::min(95, x + ds); ++xx) m = std::max(m, raw.allowance[yy * 96 + xx]);
        ASSERT_EQ(dilated.allowance[y * 96 + x], m) << "ds " << ds << " at " << x << ", " << y;
        grown += m > raw.allowance[y * 96 + x];
      }
    EXPECT_GT(grown, 0u) << ds;
  }
}

TEST(Ensemble, AnotherSmallPerturbationPassesWithTheAllowance) {
  const CheckPlate& ref = seedReference();
  CheckPlate plain = ref;
  plain.allowance.clear();
  // perturbations not in the list: half the magnitudes, other sign patterns, other offsets
  std::vector<RenderPerturbation> gpuLike(3);
  gpuLike[0].weather = 1.5e-4f, gpuLike[0].shape = -1.5e-4f, gpuLike[0].detail = 1.5e-4f;
  gpuLike[0].position[0] = -5e-4f, gpuLike[0].position[1] = 3e-4f;
  gpuLike[1].weather = -2e-4f, gpuLike[1].shape = -1e-4f, gpuLike[1].detail = -2.5e-4f, gpuLike[1].position[2] = 7e-4f;
  gpuLike[2].weather = 2.5e-4f, gpuLike[2].shape = 2e-4f, gpuLike[2].detail = -1e-4f, gpuLike[2].position[1] = -8e-4f;
  size_t rawFailing = 0;
  for (size_t k = 0; k < gpuLike.size(); ++k) {
    const CheckPlate cand = render(seedScene(), gpuLike[k]);
    CheckOptions pure = noFlip();
    pure.warnIsolatedHardFail = false;
    const CheckReport raw = comparePlates(plain, cand, pure);
    const CheckReport r = comparePlates(ref, cand, noFlip());
    std::printf("member-like %zu: raw %s (%s); with the allowance %s (%s)\n", k, verdictName(raw.verdict),
                raw.reason.c_str(), verdictName(r.verdict), r.reason.c_str());
    EXPECT_GT(raw.pixelsOverFail, 0u) << k;  // flipped decisions: the plain check sees them
    rawFailing += raw.verdict != CheckVerdict::Pass;
    EXPECT_EQ(r.verdict, CheckVerdict::Pass) << k << ": " << r.reason;
    EXPECT_TRUE(r.fragility.measured);
    EXPECT_TRUE(r.fragility.trusted);
    EXPECT_GT(r.fragility.explainedOverFail, 0u) << k;
    EXPECT_NE(r.reason.find("lie where the reference itself is fragile"), std::string::npos) << r.reason;
    EXPECT_GT(r.fragility.fragileEnergy, 0.5) << k;  // most of the error is where the reference is fragile
    // the raw metrics are those of the plain difference
    EXPECT_EQ(r.all.maxAbs, raw.all.maxAbs);
    EXPECT_EQ(r.pixelsOverFail, raw.pixelsOverFail);
  }
  EXPECT_GT(rawFailing, 0u);  // at least one would fail without the allowance
}

// What the allowance must not hide: bugs that change many pixels (a constant, the jitter's
// noise-like pattern, an offset on a few percent of the plate) fail as they do without it,
// and one the plain rules only warn about still warns.
TEST(Ensemble, RealBugsStillFail) {
  const CheckPlate& ref = seedReference();
  CheckPlate plain = ref;
  plain.allowance.clear();
  const Scene s = seedScene();
  struct Bug {
    std::string name;
    CheckPlate plate;
    bool fails;  // under the plain rules too (else they warn)
  };
  std::vector<Bug> bugs;
  auto sceneBug = [&](const std::string& name, auto&& change, bool fails) {
    Scene b = s;
    change(b);
    bugs.push_back({name, render(b), fails});
  };
  sceneBug("hg_g_forward + 0.05", [](Scene& b) { b.clouds.hg_g_forward += 0.05f; }, false);
  sceneBug("hg_g_forward + 0.1", [](Scene& b) { b.clouds.hg_g_forward += 0.1f; }, true);
  // another blue-noise offset: the jitter differs pixel by pixel, like noise
  sceneBug("jitter seed", [](Scene& b) { b.clouds.seed = 1; }, true);
  sceneBug("coverage + 0.01", [](Scene& b) { b.clouds.coverage += 0.01f; }, true);
  sceneBug("light_step_length + 1", [](Scene& b) { b.clouds.light_step_length += 1.f; }, true);
  {
    // 0.03 on the R of 4% of the pixels, the brightest: where the cloud is, and the fragility
    CheckPlate b = plain;
    std::vector<std::pair<float, size_t>> bright;
    for (size_t i = 0; i < b.rgba.size() / 4; ++i) bright.push_back({b.rgba[i * 4], i});
    std::sort(bright.rbegin(), bright.rend());
    for (size_t k = 0; k < bright.size() * 4 / 100; ++k) b.rgba[bright[k].second * 4] += 0.03f;
    bugs.push_back({"0.03 on the brightest 4% of pixels", b, true});
  }
  {
    CheckPlate b = plain;  // and on 4% scattered over the plate
    for (size_t i = 0; i < b.rgba.size() / 4; ++i)
      if ((i * 2654435761u) % 100 < 4) b.rgba[i * 4 + 1] += 0.03f;
    bugs.push_back({"0.03 on 4% of pixels", b, true});
  }
  for (const Bug& bug : bugs) {
    CheckOptions pure = noFlip();
    pure.warnIsolatedHardFail = false;
    const CheckReport raw = comparePlates(plain, bug.plate, pure);
    const CheckReport r = comparePlates(ref, bug.plate, noFlip());
    std::printf("%s: %s (%s); fragile %.3g%%, error energy there %.2f\n", bug.name.c_str(), verdictName(r.verdict),
                r.reason.c_str(), r.fragility.fragilePercent, r.fragility.fragileEnergy);
    EXPECT_EQ(raw.verdict, bug.fails ? CheckVerdict::Fail : CheckVerdict::Warn) << bug.name << ": " << raw.reason;
    // the allowance judges no bug more leniently than idiff's rules alone (the steady offset
    // judges some more strictly: hg_g_forward + 0.05 fails by it)
    EXPECT_GE(int(r.verdict), int(raw.verdict)) << bug.name << ": " << r.reason;
    if (bug.fails) EXPECT_EQ(r.verdict, CheckVerdict::Fail) << bug.name << ": " << r.reason;
  }
}

TEST(Ensemble, PlateAgainstItselfIsExact) {
  const CheckPlate& ref = seedReference();
  CheckPlate cand = ref;
  cand.allowance.clear();
  const CheckReport r = comparePlates(ref, cand);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass);
  EXPECT_EQ(r.reason, "the plates are identical");
  EXPECT_EQ(r.all.maxAbs, 0.0);
  EXPECT_EQ(r.fragility.maxExcess, 0.0);
  EXPECT_EQ(r.fragility.explainedOverWarn, 0u);
  EXPECT_EQ(r.fragility.fragileEnergy, 0.0);
  EXPECT_EQ(r.meanFlip, 0.0);
}

// ---- the verdict with an allowance, on hand-made plates ----

TEST(AllowanceVerdict, ExcessIsTheErrorBeyondFactorTimesTheAllowance) {
  // 20x10 = 200 pixels of 0.5; pixel (3, 4) is 0.25 off (exact in float), its allowance 0.125
  CheckPlate ref = constantPlate(20, 10, 0.5f), cand = ref;
  ref.allowance.assign(200, 0.f);
  ref.allowance[4 * 20 + 3] = 0.125f;
  at(cand, 3, 4, 2) = 0.75f;
  CheckOptions o = noFlip();
  o.allowance.factor = 1.5;  // excess 0.25 - 0.1875 = 0.0625: over --fail (1 pixel, 0.5%: allowed) and --warn
  CheckReport r = comparePlates(ref, cand, o);
  EXPECT_DOUBLE_EQ(r.fragility.maxExcess, 0.0625);
  EXPECT_EQ(r.fragility.maxExcessX, 3);
  EXPECT_EQ(r.fragility.maxExcessY, 4);
  EXPECT_EQ(r.fragility.excessOverFail, 1u);
  EXPECT_EQ(r.fragility.explainedOverFail, 0u);
  EXPECT_EQ(r.fragility.fragilePixels, 1u);
  EXPECT_DOUBLE_EQ(r.fragility.fragilePercent, 0.5);
  EXPECT_DOUBLE_EQ(r.fragility.fragileEnergy, 1.0);
  EXPECT_EQ(r.verdict, CheckVerdict::Warn);  // 0.5% over --warn > 0.25%
  EXPECT_NE(r.reason.find("beyond the reference's allowance"), std::string::npos) << r.reason;
  EXPECT_EQ(r.all.maxAbs, 0.25);  // the raw metrics stay
  EXPECT_EQ(r.pixelsOverFail, 1u);
  o.allowance.factor = 2.0;  // excess exactly 0: explained
  r = comparePlates(ref, cand, o);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass);
  EXPECT_EQ(r.fragility.maxExcess, 0.0);
  EXPECT_EQ(r.fragility.explainedOverFail, 1u);
  EXPECT_EQ(r.fragility.explainedOverWarn, 1u);
  EXPECT_NE(r.reason.find("1 pixel over --fail lies where the reference itself is fragile"), std::string::npos)
      << r.reason;
  o.allowance.factor = 0.0;  // no allowance at all: the plain rules (0.25 is not over --hardfail 0.25)
  r = comparePlates(ref, cand, o);
  EXPECT_EQ(r.verdict, CheckVerdict::Warn);
  EXPECT_NE(r.reason.find("--hardwarn"), std::string::npos) << r.reason;
  // the same error one pixel beside the allowance is not excused (the steady offset it makes,
  // 0.75 over 199 pixels, is left out here: SteadyOffset tests it)
  CheckPlate beside = ref;
  at(beside, 4, 4, 2) = 0.75f;
  o.allowance.factor = 2.0;
  o.thresholds.biasWarn = o.thresholds.biasFail = 1.0;
  r = comparePlates(ref, beside, o);
  EXPECT_EQ(r.fragility.explainedOverFail, 0u);
  EXPECT_EQ(r.verdict, CheckVerdict::Warn);
  // NaN rules are unchanged by any allowance
  CheckPlate nan = ref;
  at(nan, 3, 4, 1) = std::nanf("");
  r = comparePlates(ref, nan, o);
  EXPECT_EQ(r.verdict, CheckVerdict::Fail);
  EXPECT_EQ(r.nonFinite, 1u);
  // an allowance of the wrong size, or one that is not a finite distance, is an error
  CheckPlate broken = ref;
  broken.allowance[7] = std::nanf("");
  EXPECT_THROW(comparePlates(broken, cand, o), Error);
  broken.allowance[7] = -1.f;
  EXPECT_THROW(comparePlates(broken, cand, o), Error);
  ref.allowance.resize(199);
  EXPECT_THROW(comparePlates(ref, cand, o), Error);
}

TEST(AllowanceVerdict, TooBroadAnAllowanceVouchesForNoPass) {
  // 50x40 = 2000 pixels; the reference "fragile" at 60 pixels (3%), each 0.3 off in the candidate
  CheckPlate ref = constantPlate(50, 40, 0.4f), cand = ref;
  ref.allowance.assign(2000, 0.f);
  for (int k = 0; k < 60; ++k) {
    const int x = (k * 7) % 50, y = (k * 13) % 40;
    ref.allowance[size_t(y) * 50 + x] = 0.25f;
    at(cand, x, y, 0) = 0.7f;
  }
  CheckOptions o = noFlip();
  o.allowance.maxFragilePercent = 2.0;
  CheckReport r = comparePlates(ref, cand, o);
  EXPECT_NEAR(r.fragility.fragilePercent, 3.0, 1e-9);
  EXPECT_FALSE(r.fragility.trusted);
  EXPECT_EQ(r.fragility.maxExcess, 0.0);
  EXPECT_EQ(r.verdict, CheckVerdict::Warn);
  EXPECT_NE(r.reason.find("cannot vouch for a pass"), std::string::npos) << r.reason;
  o.allowance.maxFragilePercent = 5.0;
  r = comparePlates(ref, cand, o);
  EXPECT_TRUE(r.fragility.trusted);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass) << r.reason;
  EXPECT_EQ(r.fragility.explainedOverFail, 60u);
}

// ---- without a scene ----

TEST(NoScene, IsolatedHardFailWarns) {
  CheckPlate ref = constantPlate(40, 30, 0.5f), cand = ref;
  at(cand, 10, 10, 1) = 0.9f;  // 0.4 off, alone
  at(cand, 30, 5, 3) = 0.f;    // 0.5 off, alone
  CheckReport r = comparePlates(ref, cand, noFlip());
  EXPECT_EQ(r.verdict, CheckVerdict::Warn) << r.reason;
  EXPECT_TRUE(r.fragility.isolatedWarned);
  EXPECT_EQ(r.fragility.isolatedOverHardFail, 2u);
  EXPECT_NE(r.reason.find("isolated"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.fragility.measured);
  EXPECT_NE(r.fragility.unknown.find("no scene"), std::string::npos) << r.fragility.unknown;
  // idiff's rules as they are
  CheckOptions pure = noFlip();
  pure.warnIsolatedHardFail = false;
  EXPECT_EQ(comparePlates(ref, cand, pure).verdict, CheckVerdict::Fail);
  // a neighbour over --fail makes it a blob, not an outlier
  CheckPlate blob = cand;
  at(blob, 11, 11, 0) = 0.53f;
  r = comparePlates(ref, blob, noFlip());
  EXPECT_EQ(r.verdict, CheckVerdict::Fail) << r.reason;
  EXPECT_EQ(r.fragility.isolatedOverHardFail, 1u);
  // a neighbour under --fail does not
  CheckPlate near = cand;
  at(near, 11, 11, 0) = 0.515f;
  EXPECT_EQ(comparePlates(ref, near, noFlip()).verdict, CheckVerdict::Warn);
  // other failing rules still fail: many pixels over --fail besides the outlier
  CheckPlate many = cand;
  for (int x = 0; x < 40; ++x) at(many, x, 25, 2) = 0.53f;
  EXPECT_EQ(comparePlates(ref, many, noFlip()).verdict, CheckVerdict::Fail);
}

// ---- a reference read from an EXR with its scene header ----

class EnsembleExr : public clouds::testing::ScratchDir {};

TEST_F(EnsembleExr, HeaderSceneGivesTheSameAllowance) {
  const Scene s = test::smallDefaultScene(96, 54, 32);  // the built-in textures (null paths)
  const CheckPlate direct = renderCheckReference(s);
  {
    auto t = loadTextures(s);
    writePlateExr(path("ref.exr"), s, renderPlate(s, *t));
  }
  CheckPlate read = readCheckPlate(path("ref.exr"));
  ASSERT_TRUE(read.scene.has_value());
  EXPECT_TRUE(read.allowance.empty());
  addAllowance(read);
  EXPECT_TRUE(read.allowanceNote.empty()) << read.allowanceNote;
  EXPECT_TRUE(sameBits(read.allowance, direct.allowance));
  // an EXR the header's scene does not reproduce gets no allowance, and says why
  CheckPlate other = readCheckPlate(path("ref.exr"));
  other.rgba[100] += 0.01f;
  addAllowance(other);
  EXPECT_TRUE(other.allowance.empty());
  EXPECT_NE(other.allowanceNote.find("renders 1 values differently"), std::string::npos) << other.allowanceNote;
  const CheckReport r = comparePlates(other, direct);
  EXPECT_NE(r.fragility.unknown.find("renders 1 values differently"), std::string::npos) << r.fragility.unknown;
}

TEST_F(EnsembleExr, RelativeTexturesAreFoundBesideTheExr) {
  Scene s = test::smallDefaultScene(64, 36, 16);
  s.baseDir = CLOUDS_SEED_ASSETS;
  s.textures.weather = "weather1.png";
  {
    auto t = loadTextures(s);
    writePlateExr(path("ref.exr"), s, renderPlate(s, *t));
  }
  // not beside the EXR: resolved against the working directory, where it is not
  CheckPlate away = readCheckPlate(path("ref.exr"));
  ASSERT_TRUE(away.scene.has_value());
  EXPECT_EQ(away.scene->textures.weather, "weather1.png");
  EXPECT_THROW(addAllowance(away), Error);
  // beside it
  std::filesystem::copy_file(std::filesystem::path(CLOUDS_SEED_ASSETS) / "weather1.png", path("weather1.png"));
  CheckPlate beside = readCheckPlate(path("ref.exr"));
  EXPECT_EQ(beside.scene->baseDir, dir_);
  addAllowance(beside);
  EXPECT_TRUE(beside.allowanceNote.empty()) << beside.allowanceNote;
  EXPECT_EQ(beside.allowance.size(), size_t(64 * 36));
}

// Where the reference is not fragile, a coherent shift of a channel is a bug that no pixel
// shows: the mean signed difference over those pixels is judged by --biaswarn/--biasfail.
TEST(AllowanceVerdict, SteadyOffset) {
  CheckPlate ref = constantPlate(50, 40, 0.4f);
  ref.allowance.assign(2000, 0.f);
  for (int k = 0; k < 100; ++k) ref.allowance[size_t(k) * 20] = 0.5f;  // 5% fragile
  const CheckOptions o = noFlip();
  auto shifted = [&](float d) {
    CheckPlate c = ref;
    c.allowance.clear();
    for (size_t i = 0; i < 2000; ++i) at(c, int(i % 50), int(i / 50), 1) += d;
    return c;
  };
  CheckReport r = comparePlates(ref, shifted(0.f), o);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass) << r.reason;
  EXPECT_EQ(r.fragility.steadyPixels, 1900u);
  r = comparePlates(ref, shifted(1e-4f), o);  // over --biaswarn 7.5e-5, under --biasfail 1.5e-4
  EXPECT_EQ(r.verdict, CheckVerdict::Warn) << r.reason;
  EXPECT_EQ(r.fragility.steadyBiasChannel, 1);
  EXPECT_NEAR(r.fragility.steadyBias, 1e-4, 1e-6);
  EXPECT_NE(r.reason.find("steady offset"), std::string::npos) << r.reason;
  r = comparePlates(ref, shifted(-2e-4f), o);
  EXPECT_EQ(r.verdict, CheckVerdict::Fail) << r.reason;
  EXPECT_NE(r.reason.find("--biasfail"), std::string::npos) << r.reason;
  // errors where the reference is fragile are no offset, however large
  CheckPlate flips = ref;
  flips.allowance.clear();
  for (int k = 0; k < 100; ++k) at(flips, (k * 20) % 50, (k * 20) / 50, 0) += 0.3f;
  r = comparePlates(ref, flips, o);
  EXPECT_EQ(r.fragility.steadyBias, 0.0);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass) << r.reason;
  // without an allowance the offset is not judged: the flips of a correct port would move it
  CheckPlate plain = ref;
  plain.allowance.clear();
  r = comparePlates(plain, shifted(-2e-4f), o);
  EXPECT_EQ(r.verdict, CheckVerdict::Pass) << r.reason;
}
