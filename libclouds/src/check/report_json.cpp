// The JSON report of a plate comparison (clouds/check.h). Not-finite numbers (the PSNR of
// identical channels) are written as null.
#include <nlohmann/json.hpp>

#include "clouds/check.h"
#include "io/atomic_write.h"

namespace clouds {

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json channelJson(const ChannelError& c, bool withChannel) {
  json j = {{"max_abs", c.maxAbs},
            {"max_at", c.maxX >= 0 ? json::array({c.maxX, c.maxY}) : json(nullptr)},
            {"mean_abs", c.meanAbs},
            {"bias", c.bias},
            {"rmse", c.rmse},
            {"psnr", number(c.psnr)},
            {"relmse", c.relMse}};
  if (withChannel) j["max_channel"] = c.maxChannel >= 0 ? json(std::string(1, "RGBA"[c.maxChannel])) : json(nullptr);
  return j;
}

}  // namespace

std::string checkReportJson(const CheckReport& r) {
  const CheckThresholds& t = r.thresholds;
  const ErrorLocalisation& l = r.localisation;
  json j;
  j["tool"] = "cloudcheck";
  j["format"] = "libclouds-check/1";
  j["reference"] = r.reference;
  j["candidate"] = r.candidate;
  j["width"] = r.width;
  j["height"] = r.height;
  j["verdict"] = verdictName(r.verdict);
  j["exit_code"] = verdictExitCode(r.verdict);
  j["reason"] = r.reason;
  j["thresholds"] = {{"warn", t.warn},         {"warnpercent", t.warnPercent}, {"hardwarn", number(t.hardWarn)},
                     {"fail", t.fail},         {"failpercent", t.failPercent}, {"hardfail", number(t.hardFail)},
                     {"biaswarn", number(t.biasWarn)}, {"biasfail", number(t.biasFail)}};
  json channels;
  for (int c = 0; c < 4; ++c) channels[std::string(1, "RGBA"[c])] = channelJson(r.channels[c], false);
  j["channels"] = channels;
  j["all_channels"] = channelJson(r.all, true);
  j["relmse_epsilon"] = kRelMseEpsilon;
  j["psnr_peak"] = 1.0;
  const double n = double(size_t(r.width) * r.height);
  j["pixels"] = {{"total", size_t(r.width) * r.height},
                 {"over_warn", r.pixelsOverWarn},
                 {"over_warn_percent", r.percentOverWarn},
                 {"over_fail", r.pixelsOverFail},
                 {"over_fail_percent", r.percentOverFail},
                 {"non_finite", r.nonFinite},
                 {"non_finite_percent", n > 0 ? 100.0 * double(r.nonFinite) / n : 0.0}};
  if (r.flipComputed)
    j["flip"] = {{"mean", r.meanFlip},
                 {"variant", "LDR-FLIP"},
                 {"pixels_per_degree", r.pixelsPerDegree},
                 {"background", json::array({r.flipBackground[0], r.flipBackground[1], r.flipBackground[2]})}};
  else
    j["flip"] = nullptr;
  json classes;
  for (int c = 0; c < kErrorClassCount; ++c)
    classes[errorClassName(ErrorClass(c))] = {{"pixels", l.classPixels[c]}, {"energy_fraction", l.classEnergy[c]}};
  json loc = {{"threshold", l.threshold},
              {"pixels", l.pixels},
              {"pattern", l.pattern},
              {"hint", l.hint},
              {"classes", classes},
              {"horizon_source", l.horizonSource},
              {"seam_rows", l.seamRows},
              {"seam_columns", l.seamColumns},
              {"covered_fraction", l.coveredFraction},
              {"uniform", l.uniform}};
  loc["bbox"] = l.pixels ? json::array({l.x0, l.y0, l.x1, l.y1}) : json(nullptr);
  loc["centroid"] = l.pixels ? json::array({l.centroidX, l.centroidY}) : json(nullptr);
  if (l.uniform) loc["uniform_offset"] = {{"channel", std::string(1, "RGBA"[l.uniformChannel])}, {"mean", l.uniformOffset}};
  j["localisation"] = loc;
  const FragilityReport& f = r.fragility;
  json frag = {{"measured", f.measured}};
  if (f.measured) {
    const EnsembleOptions& e = f.ensemble;
    frag["ensemble"] = {{"members", e.members},   {"weather", e.weather},           {"shape", e.shape},
                        {"detail", e.detail},     {"position_m", e.position},       {"dilate", e.dilate}};
    frag["factor"] = f.rules.factor;
    frag["max_allowance"] = f.maxAllowance;
    frag["fragile_pixels"] = f.fragilePixels;
    frag["fragile_percent"] = f.fragilePercent;
    frag["fragile_energy_fraction"] = f.fragileEnergy;
    frag["max_fragile_percent"] = f.rules.maxFragilePercent;
    frag["trusted"] = f.trusted;
    frag["explained_over_warn"] = f.explainedOverWarn;
    frag["explained_over_fail"] = f.explainedOverFail;
    frag["steady_bias"] = {{"value", f.steadyBias},
                           {"channel", f.steadyBiasChannel >= 0 ? json(std::string(1, "RGBA"[f.steadyBiasChannel])) : json(nullptr)},
                           {"pixels", f.steadyPixels}};
    frag["excess"] = {{"max", f.maxExcess},
                      {"max_at", f.maxExcessX >= 0 ? json::array({f.maxExcessX, f.maxExcessY}) : json(nullptr)},
                      {"over_warn", f.excessOverWarn},
                      {"over_warn_percent", f.percentExcessOverWarn},
                      {"over_fail", f.excessOverFail},
                      {"over_fail_percent", f.percentExcessOverFail}};
  } else {
    frag["unknown"] = f.unknown;
    frag["isolated_over_hardfail"] = f.isolatedOverHardFail;
    frag["isolated_warned"] = f.isolatedWarned;
  }
  j["fragility"] = frag;
  return j.dump(2) + "\n";
}

void writeCheckReportJson(const std::filesystem::path& path, const CheckReport& report) {
  const std::string text = checkReportJson(report);
  io::atomicWriteBytes(path, std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace clouds
