// cloudcheck: compare a candidate plate (e.g. from a GPU port) with the reference, as
// OpenImageIO's idiff does, plus FLIP, a heat map, a JSON report and where the error lies.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/scene.h"

namespace {

constexpr int kExitBadInput = 3;

const char* kExitCodes =
    "Exit status: 0 pass, 1 warn, 2 fail, 3 bad input (missing or corrupt file, size mismatch, bad option).\n"
    "A pixel is over --warn/--fail when any channel differs by more than the threshold; the check fails when\n"
    "more than --failpercent % of the pixels are over --fail or any value differs by more than --hardfail, and\n"
    "warns likewise (idiff's rules; every comparison is strict). The defaults suit a GPU cross-check of the\n"
    "exact modes: GPU fixed-point texture filtering alone leaves ~0.06% of pixels more than 0.01 off, so\n"
    "--warn 0.01/--warnpercent 0.25 allows four times that, --fail 0.02/--failpercent 0.5 eight times at\n"
    "twice the size, and --hardfail 0.25 catches a single grossly wrong pixel (docs/CLOUDCHECK.md).\n"
    "\n"
    "Allowance (docs/CLOUDCHECK.md): a one-ulp difference can flip a discontinuous decision of the march\n"
    "(big-step back-up, early stop, coverage threshold) and move an isolated pixel of a correct port by up to\n"
    "the whole range. With a scene (SCENE.json, or a reference EXR whose libclouds:scene header re-renders its\n"
    "bits) the reference is also rendered under --ensemble N fixed perturbations of its weather, shape and\n"
    "detail samples and camera position, of the size of a GPU's fixed-point filtering error; a pixel's\n"
    "allowance is how far they move it, dilated by\n"
    "--dilate cloud-image pixels. The rules above then judge each pixel's error beyond --allowance-factor x its\n"
    "allowance, and the report gives the fragile pixels (allowance over --fail), their share of the error\n"
    "energy and how many pixels over --fail they explain; if more than 60% of pixels are fragile the allowance\n"
    "vouches for no pass. Where the reference is not fragile, a steady offset (the mean signed difference of a\n"
    "channel) over --biaswarn/--biasfail warns/fails: noise averages out, a wrong constant does not. Without a\n"
    "scene, --hardfail on isolated pixels only (no neighbour over --fail) warns instead of failing.\n"
    "--no-ensemble: idiff's rules alone.";

/// A scene file, told by its extension or by JSON's opening brace (an EXR starts with its magic number).
bool isSceneFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".json") return true;
  std::ifstream f(path, std::ios::binary);
  char c = 0;
  while (f.get(c) && std::isspace(static_cast<unsigned char>(c))) {
  }
  return f && c == '{';
}

void printChannel(const char* name, const clouds::ChannelError& c) {
  char at[32] = "-";
  if (c.maxX >= 0) std::snprintf(at, sizeof at, "(%d, %d)", c.maxX, c.maxY);
  char psnr[32] = "inf";
  if (std::isfinite(c.psnr)) std::snprintf(psnr, sizeof psnr, "%.2f", c.psnr);
  std::printf("  %-4s %11.6g  %-13s %11.6g %+11.4g %11.6g %9s %11.4g\n", name, c.maxAbs, at, c.meanAbs, c.bias, c.rmse, psnr,
              c.relMse);
}

void printReport(const clouds::CheckReport& r) {
  const auto& t = r.thresholds;
  const auto& l = r.localisation;
  std::printf("cloudcheck: %s vs %s (%dx%d)\n", r.reference.c_str(), r.candidate.c_str(), r.width, r.height);
  std::printf("  chan     max abs  at (x, y)        mean abs        bias        RMSE   PSNR dB      relMSE\n");
  for (int c = 0; c < 4; ++c) printChannel(std::string(1, "RGBA"[c]).c_str(), r.channels[c]);
  printChannel("all", r.all);
  std::printf("  pixels over --warn %g: %.4g%% (%zu); over --fail %g: %.4g%% (%zu)", t.warn, r.percentOverWarn,
              r.pixelsOverWarn, t.fail, r.percentOverFail, r.pixelsOverFail);
  if (r.nonFinite) std::printf("; NaN/inf in one plate only: %zu", r.nonFinite);
  std::printf("\n");
  if (r.flipComputed)
    std::printf("  mean FLIP %.6f (LDR-FLIP, %.1f ppd, plates over sky %.2f %.2f %.2f)\n", r.meanFlip, r.pixelsPerDegree,
                r.flipBackground[0], r.flipBackground[1], r.flipBackground[2]);
  if (l.pixels) {
    std::printf("  located: %zu pixels over %g, bbox (%d, %d)-(%d, %d), centroid (%.1f, %.1f), %.0f%% of covered pixels\n",
                l.pixels, l.threshold, l.x0, l.y0, l.x1, l.y1, l.centroidX, l.centroidY, 100.0 * l.coveredFraction);
    std::printf("  error energy:");
    for (int c = 0; c < clouds::kErrorClassCount; ++c)
      std::printf(" %s %.0f%%", clouds::errorClassName(clouds::ErrorClass(c)), 100.0 * l.classEnergy[c]);
    std::printf(" (horizon from %s)\n", l.horizonSource.c_str());
  }
  std::printf("  where: %s\n", l.hint.c_str());
  const clouds::FragilityReport& f = r.fragility;
  if (f.measured) {
    std::printf("  fragile: %.4g%% of pixels (%zu) where the reference's own ensemble (%d members, dilated %d) moves it "
                "more than --fail (largest %.4g); they hold %.0f%% of the error energy\n",
                f.fragilePercent, f.fragilePixels, f.ensemble.members, f.ensemble.dilate, f.maxAllowance,
                100.0 * f.fragileEnergy);
    std::printf("  beyond %g x allowance: %.4g%% over --warn, %.4g%% over --fail, largest %.6g", f.rules.factor,
                f.percentExcessOverWarn, f.percentExcessOverFail, f.maxExcess);
    if (f.maxExcessX >= 0) std::printf(" at (%d, %d)", f.maxExcessX, f.maxExcessY);
    std::printf("; explained: %zu over --fail, %zu over --warn\n", f.explainedOverFail, f.explainedOverWarn);
    if (f.steadyBiasChannel >= 0)
      std::printf("  steady offset where the reference is not fragile (%zu pixels): %+.3g in %c (--biaswarn %g, --biasfail %g)\n",
                  f.steadyPixels, f.steadyBias, "RGBA"[f.steadyBiasChannel], r.thresholds.biasWarn, r.thresholds.biasFail);
    if (!f.trusted)
      std::printf("  fragile share over %g%%: the allowance vouches for no pass\n", f.rules.maxFragilePercent);
  } else {
    std::printf("  fragility: %s\n", f.unknown.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cloudcheck: compare a candidate plate with the reference (libclouds GPU cross-check)"};
  app.footer(kExitCodes);
  std::string referencePath, candidatePath, heatmapPath, flipmapPath, jsonPath;
  std::optional<int> width, height;
  int horizonRow = -1;
  bool noFlip = false, quiet = false, noEnsemble = false;
  clouds::CheckOptions opt;
  clouds::EnsembleOptions ensemble;
  clouds::CheckThresholds& t = opt.thresholds;
  app.add_option("reference", referencePath, "reference plate (EXR), or a scene file (JSON) to render it from")
      ->required();
  app.add_option("candidate", candidatePath, "candidate plate (EXR, main RGBA layer)")->required();
  app.add_option("--warn", t.warn, "a pixel is over warn when any channel differs by more")->capture_default_str();
  app.add_option("--warnpercent", t.warnPercent, "warn when more than this % of pixels are over --warn")
      ->capture_default_str();
  app.add_option("--hardwarn", t.hardWarn, "warn when any one value differs by more")->capture_default_str();
  app.add_option("--fail", t.fail, "a pixel fails when any channel differs by more")->capture_default_str();
  app.add_option("--failpercent", t.failPercent, "fail when more than this % of pixels fail")->capture_default_str();
  app.add_option("--hardfail", t.hardFail, "fail when any one value differs by more")->capture_default_str();
  app.add_option("--biaswarn", t.biasWarn,
                 "with an allowance: warn when a channel's mean signed difference over the pixels where the reference "
                 "is not fragile is more")
      ->capture_default_str();
  app.add_option("--biasfail", t.biasFail, "with an allowance: fail when that steady offset is more")->capture_default_str();
  app.add_option("--heatmap", heatmapPath, "write a PNG of the per-pixel error (log scale, legend strip)");
  app.add_option("--flipmap", flipmapPath, "write a PNG of the per-pixel FLIP error");
  app.add_option("--json", jsonPath, "write the report as JSON");
  app.add_option("--width", width, "render the scene at this width (scene reference only)")->check(CLI::Range(1, 16384));
  app.add_option("--height", height, "render the scene at this height (scene reference only)")
      ->check(CLI::Range(1, 16384));
  app.add_option("--horizon-row", horizonRow,
                 "the horizon's row (0 = top) when no camera is known, to locate near-tangent rays")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ensemble", ensemble.members,
                 "perturbed renders of the reference that measure where it is fragile (with a scene)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_flag("--no-ensemble", noEnsemble, "no allowance: idiff's rules alone, isolated --hardfail pixels included");
  app.add_option("--allowance-factor", opt.allowance.factor,
                 "a pixel is judged by its error beyond this many times its allowance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--dilate", ensemble.dilate, "max-filter radius of the allowance, cloud-image pixels")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app.add_flag("--no-flip", noFlip, "skip FLIP");
  app.add_flag("-q,--quiet", quiet, "print the verdict line only");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    if (noFlip && !flipmapPath.empty()) throw clouds::Error("--flipmap needs FLIP: drop --no-flip");
    opt.flip = !noFlip;
    opt.horizonRow = horizonRow;
    // the candidate first: a missing or broken file fails before a reference is rendered
    const clouds::CheckPlate candidate = clouds::readCheckPlate(candidatePath);
    clouds::CheckPlate reference;
    const auto t0 = std::chrono::steady_clock::now();
    if (noEnsemble) ensemble.members = 0;
    if (isSceneFile(referencePath)) {
      clouds::Scene scene = clouds::loadScene(referencePath);
      if (width) scene.width = *width;
      if (height) scene.height = *height;
      if (scene.width != candidate.width || scene.height != candidate.height) {
        // comparePlates reports the size mismatch; the ensemble's renders would be wasted
        reference.width = scene.width, reference.height = scene.height;
      } else {
        reference = clouds::renderCheckReference(scene, ensemble);
      }
    } else {
      if (width || height) throw clouds::Error("--width/--height apply to a scene reference only");
      reference = clouds::readCheckPlate(referencePath);
      const bool sameSize = reference.width == candidate.width && reference.height == candidate.height;
      if (noEnsemble) {
        reference.allowanceNote = "the ensemble is off";
      } else if (!reference.scene) {
        reference.allowanceNote = "the reference EXR carries no libclouds:scene header";
      } else if (sameSize) {
        try {
          clouds::addAllowance(reference, ensemble);
        } catch (const clouds::Error& e) {
          reference.allowanceNote = std::string("the scene in its header cannot be rendered here: ") + e.what();
        }
      }
    }
    const double referenceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    opt.warnIsolatedHardFail = !noEnsemble;
    clouds::CheckReport report = clouds::comparePlates(reference, candidate, opt);
    report.reference = referencePath;
    report.candidate = candidatePath;
    if (!heatmapPath.empty()) clouds::writeErrorHeatmap(heatmapPath, report);
    if (!flipmapPath.empty()) clouds::writeFlipHeatmap(flipmapPath, report);
    if (!jsonPath.empty()) clouds::writeCheckReportJson(jsonPath, report);
    if (!quiet) {
      printReport(report);
      if (!reference.allowance.empty())
        std::printf("  reference and its %d perturbed members rendered in %.2f s\n", ensemble.members, referenceSeconds);
    }
    std::string verdict = clouds::verdictName(report.verdict);
    std::transform(verdict.begin(), verdict.end(), verdict.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    std::printf("%s: %s\n", verdict.c_str(), report.reason.c_str());
    return clouds::verdictExitCode(report.verdict);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cloudcheck: error: %s\n", e.what());
    return kExitBadInput;
  }
}
