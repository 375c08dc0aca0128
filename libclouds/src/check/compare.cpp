// Comparing two plates (clouds/check.h): per-channel error metrics, the idiff-style verdict,
// FLIP of the plates over a sky, then the localisation (check/localize.cpp).
//
// Metrics, per channel, d = candidate - reference over the N pixels:
//   max |d| (and its first pixel in raster order), mean |d|, bias = mean d (noise of the
//   sin-hash modes averages out of it, a wrong constant does not), RMSE = sqrt(mean d^2),
//   PSNR = 10 log10(peak^2 / MSE) with peak 1 (values are display-referred, mostly in [0,1]),
//   relMSE = mean d^2 / (reference^2 + 0.01) (Rousselle et al.'s relative MSE; the epsilon
//   caps the weight of near-black reference values at 100, where a plain relative error
//   would explode in the empty sky of every plate).
// A value that is not finite in one plate (or differs in bits where both are not finite)
// counts as an error of 1 in the metrics and as over every threshold in the verdict: a NaN
// out of a GPU port is always a bug.
//
// With the reference's allowance a (check/ensemble.cpp), the idiff rules judge each pixel's
// excess x = max(0, e - factor * a) instead of its error e (the largest channel
// difference): a pixel moves that far only where the reference itself moves under ulp-scale
// perturbations, and everywhere else a = ~0 and x = e. The report says how many pixels that
// excused and what share of the error energy lies in fragile pixels (a > fail); when that
// share of pixels is too large to mean "a few discontinuities", the allowance vouches for no
// pass. Without an allowance, --hardfail failing only on isolated pixels is a warning
// (CheckOptions::warnIsolatedHardFail): such a pixel is what a flipped decision looks like.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "check/localize.h"
#include "clouds/check.h"
#include "clouds/error.h"

namespace clouds {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

void checkThresholds(const CheckThresholds& t) {
  auto nonNegative = [](double v, const char* name) {
    if (!(v >= 0)) throw Error(std::string("threshold ") + name + " must be >= 0 (got " + fmt("%g", v) + ")");
  };
  auto percent = [](double v, const char* name) {
    if (!(v >= 0 && v <= 100))
      throw Error(std::string("threshold ") + name + " must be a percentage in [0, 100] (got " + fmt("%g", v) + ")");
  };
  nonNegative(t.warn, "warn");
  nonNegative(t.fail, "fail");
  nonNegative(t.hardWarn, "hardwarn");
  nonNegative(t.hardFail, "hardfail");
  nonNegative(t.biasWarn, "biaswarn");
  nonNegative(t.biasFail, "biasfail");
  percent(t.warnPercent, "warnpercent");
  percent(t.failPercent, "failpercent");
}

/// The plate over a flat sky, premultiplied: bg (1 - a) + rgb, clamped to the display range.
std::vector<float> overSky(const CheckPlate& p, const Float3& bg) {
  const size_t n = size_t(p.width) * p.height;
  std::vector<float> rgb(n * 3);
  for (size_t i = 0; i < n; ++i) {
    const float* px = &p.rgba[i * 4];
    const float a = std::isfinite(px[3]) ? px[3] : 0.f;
    for (int c = 0; c < 3; ++c) {
      const float v = bg[c] * (1.f - a) + (std::isfinite(px[c]) ? px[c] : 0.f);
      rgb[i * 3 + c] = std::clamp(v, 0.f, 1.f);
    }
  }
  return rgb;
}

/// Sums of one channel (or all) as the metrics need them, in double.
struct Accum {
  double sumAbs = 0, sumSigned = 0, sumSq = 0, sumRel = 0, maxAbs = 0;
  size_t count = 0, maxIndex = 0;
  int maxChannel = -1;
  void add(double d, double ref, size_t pixel, int channel) {
    const double e = std::abs(d);
    sumAbs += e;
    sumSigned += d;
    sumSq += e * e;
    sumRel += e * e / (ref * ref + kRelMseEpsilon);
    ++count;
    if (e > maxAbs) maxAbs = e, maxIndex = pixel, maxChannel = channel;
  }
  ChannelError finish(int width) const {
    ChannelError c;
    c.maxAbs = maxAbs;
    if (maxAbs > 0) c.maxX = int(maxIndex % width), c.maxY = int(maxIndex / width), c.maxChannel = maxChannel;
    const double n = double(std::max<size_t>(count, 1));
    c.meanAbs = sumAbs / n;
    c.bias = sumSigned / n;
    const double mse = sumSq / n;
    c.rmse = std::sqrt(mse);
    c.psnr = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    c.relMse = sumRel / n;
    return c;
  }
};

/// What idiff's rules look at: the NaN/inf pixels, the largest judged value, and the shares
/// of pixels whose judged value is over --fail and --warn.
struct RuleInputs {
  size_t nonFinite = 0;
  double maxValue = 0;
  double percentOverFail = 0, percentOverWarn = 0;
};

/// idiff's verdict on `in`; `beyond` qualifies the judged value in the reason ("" for the
/// plain difference).
CheckVerdict idiffVerdict(const RuleInputs& in, const CheckThresholds& th, const char* beyond, std::string& reason) {
  const double maxValue = in.nonFinite ? std::numeric_limits<double>::infinity() : in.maxValue;
  if (in.nonFinite) {
    reason = std::to_string(in.nonFinite) + " pixel(s) are NaN or infinite in one plate only";
    return CheckVerdict::Fail;
  }
  if (maxValue > th.hardFail) {
    reason = fmt("a value differs by %.6g", maxValue) + beyond + fmt(", more than --hardfail %g", th.hardFail);
    return CheckVerdict::Fail;
  }
  if (in.percentOverFail > th.failPercent) {
    reason = fmt("%.4g%% of pixels differ by more than --fail %g", in.percentOverFail, th.fail) + beyond +
             fmt(" (allowed: %g%%)", th.failPercent);
    return CheckVerdict::Fail;
  }
  if (maxValue > th.hardWarn) {
    reason = fmt("a value differs by %.6g", maxValue) + beyond + fmt(", more than --hardwarn %g", th.hardWarn);
    return CheckVerdict::Warn;
  }
  if (in.percentOverWarn > th.warnPercent) {
    reason = fmt("%.4g%% of pixels differ by more than --warn %g", in.percentOverWarn, th.warn) + beyond +
             fmt(" (allowed: %g%%)", th.warnPercent);
    return CheckVerdict::Warn;
  }
  reason = fmt("%.4g%% of pixels over --warn %g, %.4g%% over --fail", in.percentOverWarn, th.warn, in.percentOverFail) +
           fmt(" %g", th.fail) + beyond;
  return CheckVerdict::Pass;
}

std::string pixels(size_t n) { return std::to_string(n) + (n == 1 ? " pixel" : " pixels"); }

}  // namespace

const char* verdictName(CheckVerdict v) {
  switch (v) {
    case CheckVerdict::Pass: return "pass";
    case CheckVerdict::Warn: return "warn";
    case CheckVerdict::Fail: return "fail";
  }
  return "?";
}

int verdictExitCode(CheckVerdict v) { return v == CheckVerdict::Pass ? 0 : v == CheckVerdict::Warn ? 1 : 2; }

CheckReport comparePlates(const CheckPlate& reference, const CheckPlate& candidate, const CheckOptions& options) {
  const int w = reference.width, h = reference.height;
  if (w != candidate.width || h != candidate.height)
    throw Error("size mismatch: reference is " + std::to_string(w) + "x" + std::to_string(h) + ", candidate is " +
                std::to_string(candidate.width) + "x" + std::to_string(candidate.height));
  const size_t n = size_t(w) * h;
  if (n == 0 || reference.rgba.size() != n * 4 || candidate.rgba.size() != n * 4)
    throw Error("comparePlates: plates must be non-empty with width*height*4 floats");
  checkThresholds(options.thresholds);
  const CheckThresholds& th = options.thresholds;

  const bool withAllowance = !reference.allowance.empty();
  if (withAllowance && reference.allowance.size() != n)
    throw Error("comparePlates: the reference's allowance has " + std::to_string(reference.allowance.size()) +
                " values, its plate " + std::to_string(n) + " pixels");
  for (float a : reference.allowance)
    if (!(a >= 0.f && std::isfinite(a)))  // a NaN allowance would excuse any error
      throw Error("comparePlates: the reference's allowance must be finite and >= 0 (got " + fmt("%g", a) + ")");
  const AllowanceRules& rules = options.allowance;
  if (!(rules.factor >= 0 && std::isfinite(rules.factor)))
    throw Error("allowance factor must be finite and >= 0 (got " + fmt("%g", rules.factor) + ")");
  if (!(rules.maxFragilePercent >= 0 && rules.maxFragilePercent <= 100))
    throw Error("the fragile-pixel bound must be a percentage in [0, 100] (got " + fmt("%g", rules.maxFragilePercent) +
                ")");

  CheckReport rep;
  rep.width = w;
  rep.height = h;
  rep.thresholds = th;
  rep.errorMap.assign(n, 0.f);
  FragilityReport& fr = rep.fragility;
  fr.measured = withAllowance;
  fr.rules = rules;
  if (reference.ensemble) fr.ensemble = *reference.ensemble;
  // per pixel: 1 over --fail (or --hardfail if lower), 2 over --hardfail (raw), for the
  // isolated-outlier rule
  std::vector<uint8_t> over(n, 0);
  const double neighbourLimit = std::min(th.fail, th.hardFail);
  double energyAll = 0, energyFragile = 0;
  double steadySum[4] = {0, 0, 0, 0};  // signed differences where the reference is not fragile

  // ---- per-channel metrics and the per-pixel error map ----
  Accum ch[4], all;
  for (size_t i = 0; i < n; ++i) {
    double pixelMax = 0;  // in double, so that thresholds compare the exact float difference
    bool bad = false;
    double signedDiff[4];
    for (int c = 0; c < 4; ++c) {
      const float r = reference.rgba[i * 4 + c], t = candidate.rgba[i * 4 + c];
      double d;  // signed difference
      if (std::isfinite(r) && std::isfinite(t)) {
        d = double(t) - double(r);
      } else {
        const bool same = std::isnan(r) ? std::isnan(t) : r == t;
        d = same ? 0.0 : 1.0;
        bad |= !same;
      }
      signedDiff[c] = d;
      const double rv = std::isfinite(r) ? r : 0.0;
      ch[c].add(d, rv, i, c);
      all.add(d, rv, i, c);
      pixelMax = std::max(pixelMax, std::abs(d));
    }
    rep.nonFinite += bad;
    rep.pixelsOverWarn += bad || pixelMax > th.warn;
    rep.pixelsOverFail += bad || pixelMax > th.fail;
    over[i] = uint8_t((bad || pixelMax > neighbourLimit ? 1 : 0) | (bad || pixelMax > th.hardFail ? 2 : 0));
    rep.errorMap[i] = float(pixelMax);
    if (withAllowance) {
      const double a = reference.allowance[i];
      const double excess = bad ? std::numeric_limits<double>::infinity() : std::max(0.0, pixelMax - rules.factor * a);
      const bool fragile = a > th.fail;
      const double e = bad ? 1.0 : std::min(pixelMax, 1.0);  // as the localisation weighs energy
      energyAll += e * e;
      if (fragile) ++fr.fragilePixels, energyFragile += e * e;
      if (!fragile && !bad) {
        for (int k = 0; k < 4; ++k) steadySum[k] += signedDiff[k];
        ++fr.steadyPixels;
      }
      fr.maxAllowance = std::max(fr.maxAllowance, a);
      fr.excessOverWarn += excess > th.warn;
      fr.excessOverFail += excess > th.fail;
      fr.explainedOverWarn += !bad && pixelMax > th.warn && !(excess > th.warn);
      fr.explainedOverFail += !bad && pixelMax > th.fail && !(excess > th.fail);
      if (!bad && excess > fr.maxExcess) fr.maxExcess = excess, fr.maxExcessX = int(i % w), fr.maxExcessY = int(i / w);
    }
  }
  if (withAllowance) {
    fr.fragilePercent = 100.0 * double(fr.fragilePixels) / double(n);
    fr.fragileEnergy = energyAll > 0 ? energyFragile / energyAll : 0.0;
    fr.percentExcessOverWarn = 100.0 * double(fr.excessOverWarn) / double(n);
    fr.percentExcessOverFail = 100.0 * double(fr.excessOverFail) / double(n);
    fr.trusted = !(fr.fragilePercent > rules.maxFragilePercent);
    for (int k = 0; k < 4 && fr.steadyPixels; ++k) {
      const double b = steadySum[k] / double(fr.steadyPixels);
      if (std::abs(b) > std::abs(fr.steadyBias)) fr.steadyBias = b, fr.steadyBiasChannel = k;
    }
  }
  for (int c = 0; c < 4; ++c) rep.channels[c] = ch[c].finish(w);
  rep.all = all.finish(w);
  rep.percentOverWarn = 100.0 * double(rep.pixelsOverWarn) / double(n);
  rep.percentOverFail = 100.0 * double(rep.pixelsOverFail) / double(n);

  // ---- verdict, as idiff decides it (on the excess, with an allowance) ----
  RuleInputs raw;
  raw.nonFinite = rep.nonFinite;
  raw.maxValue = rep.all.maxAbs;
  raw.percentOverFail = rep.percentOverFail;
  raw.percentOverWarn = rep.percentOverWarn;
  std::string rawReason;
  const CheckVerdict rawVerdict = idiffVerdict(raw, th, "", rawReason);
  if (withAllowance) {
    RuleInputs ex = raw;
    ex.maxValue = fr.maxExcess;
    ex.percentOverFail = fr.percentExcessOverFail;
    ex.percentOverWarn = fr.percentExcessOverWarn;
    rep.verdict = idiffVerdict(ex, th, " beyond the reference's allowance", rep.reason);
    if (rep.verdict == CheckVerdict::Pass)
      rep.reason = rep.all.maxAbs == 0 && !rep.nonFinite ? std::string("the plates are identical")
                                                         : rep.reason + fmt("; largest difference %.6g", rep.all.maxAbs);
    auto explained = [](size_t k, const char* threshold) {
      return "; " + pixels(k) + " over " + threshold + (k == 1 ? " lies" : " lie") +
             " where the reference itself is fragile";
    };
    if (fr.explainedOverFail) rep.reason += explained(fr.explainedOverFail, "--fail");
    else if (fr.explainedOverWarn) rep.reason += explained(fr.explainedOverWarn, "--warn");
    // a coherent shift of the pixels the reference is sure of: what noise does not do
    const double bias = std::abs(fr.steadyBias);
    const CheckVerdict biasVerdict =
        bias > th.biasFail ? CheckVerdict::Fail : bias > th.biasWarn ? CheckVerdict::Warn : CheckVerdict::Pass;
    if (int(biasVerdict) > int(rep.verdict)) {
      const bool fail = biasVerdict == CheckVerdict::Fail;
      rep.reason = "a steady offset: where the reference is not fragile, channel " +
                   std::string(1, "RGBA"[fr.steadyBiasChannel]) +
                   fmt(" differs by %+.3g on average, more than ", fr.steadyBias) + (fail ? "--biasfail" : "--biaswarn") +
                   fmt(" %g", fail ? th.biasFail : th.biasWarn) +
                   (rep.verdict == CheckVerdict::Pass ? "" : "; " + rep.reason);
      rep.verdict = biasVerdict;
    }
    // too broad an allowance vouches for no pass (where the plain rules pass, none was needed)
    if (!fr.trusted && rawVerdict != CheckVerdict::Pass) {
      const std::string broad = fmt("the reference is fragile at %.3g%% of its pixels, more than %g%%", fr.fragilePercent,
                                    rules.maxFragilePercent);
      if (rep.verdict == CheckVerdict::Pass) {
        rep.verdict = CheckVerdict::Warn;
        rep.reason = broad + ": its allowance cannot vouch for a pass (without it: " + rawReason + ")";
      } else {
        rep.reason += "; " + broad;
      }
    }
  } else {
    rep.verdict = rawVerdict;
    rep.reason = rawReason;
    if (rawVerdict == CheckVerdict::Pass)
      rep.reason = rep.all.maxAbs == 0 ? std::string("the plates are identical")
                                       : rawReason + fmt("; largest difference %.6g", rep.all.maxAbs);
    // the isolated outliers: over --hardfail, no 8-neighbour over --fail (nor over --hardfail,
    // should that be the lower: an offset over every pixel is no outlier)
    size_t overHard = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!(over[size_t(y) * w + x] & 2)) continue;
        ++overHard;
        bool neighbour = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if ((dx || dy) && xx >= 0 && yy >= 0 && xx < w && yy < h) neighbour |= (over[size_t(yy) * w + xx] & 1) != 0;
          }
        fr.isolatedOverHardFail += !neighbour;
      }
    const bool onlyHardFail = !rep.nonFinite && rep.all.maxAbs > th.hardFail && !(rep.percentOverFail > th.failPercent);
    if (options.warnIsolatedHardFail && onlyHardFail && overHard == fr.isolatedOverHardFail) {
      fr.isolatedWarned = true;
      rep.verdict = CheckVerdict::Warn;
      rep.reason = pixels(overHard) + fmt(" differ by more than --hardfail %g (largest %.6g), each isolated (no ",
                                           th.hardFail, rep.all.maxAbs) +
                   "neighbour over --fail): a march decision a one-ulp difference flips looks so, and without the "
                   "scene's allowance it cannot be told from a bug";
    }
    const std::string why = reference.allowanceNote.empty() ? std::string("no scene") : reference.allowanceNote;
    fr.unknown = "no allowance (" + why + "): where the reference itself is fragile is unknown, so " +
                 (options.warnIsolatedHardFail
                      ? "isolated pixels over --hardfail warn instead of failing and every other rule is idiff's"
                      : "idiff's rules judge every pixel as it is");
  }

  // ---- FLIP of what a viewer sees: each plate over the same flat sky ----
  rep.pixelsPerDegree = options.pixelsPerDegree;
  rep.flipBackground = options.flipBackground;
  if (options.flip) {
    rep.flipMap = ldrFlip(w, h, overSky(reference, options.flipBackground), overSky(candidate, options.flipBackground),
                          options.pixelsPerDegree);
    double s = 0;
    for (float v : rep.flipMap) s += v;
    rep.meanFlip = s / double(n);
    rep.flipComputed = true;
  }

  check::localiseErrors(reference, candidate, options, rep);
  return rep;
}

}  // namespace clouds
