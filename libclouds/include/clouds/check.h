// libclouds: comparing two plates the way a GPU port is checked against the reference
// (the library side of `cloudcheck`).
//
// Lifecycle: load or render two plates (readCheckPlate, renderCheckPlate, or
// renderCheckReference / addAllowance for a reference that knows where it is fragile),
// compare them (comparePlates -> CheckReport), then write what the report holds
// (writeErrorHeatmap, writeFlipHeatmap, writeCheckReportJson). The verdict follows
// OpenImageIO's idiff: a pixel fails when any channel differs by more than `fail`; the
// comparison fails when more than `failPercent` % of the pixels fail or any value differs by
// more than `hardFail`; warn likewise. Every threshold is strict ("more than"), so a
// difference equal to it passes.
//
// The allowance (docs/CLOUDCHECK.md): the march takes discontinuous decisions (the big-step
// back-up, the 0.99 early stop, density exactly 0, the coverage threshold), and a one-ulp
// difference upstream (GPU fixed-point filtering, fast exp/pow) flips one of them at a few
// isolated pixels of a correct port, by up to the whole range. The reference measures where
// that can happen by rendering itself under a fixed ensemble of ulp-scale perturbations
// (RenderPerturbation); a pixel's allowance is how far the ensemble moved it. The idiff rules
// then judge each pixel's error beyond `factor` times its allowance, and the report says how
// many pixels that excused and how much of the error lies there.
#pragma once
#include <array>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "clouds/renderer.h"
#include "clouds/scene.h"

namespace clouds {

/// The perturbation ensemble that measures where the reference is fragile: every magnitude
/// of the method (with AllowanceRules) is here, in one place, to be tuned against real GPU
/// ports. The members are a fixed list (ensemblePerturbations), so the verdict is reproducible.
struct EnsembleOptions {
  int members = 8;           ///< perturbed renders besides the exact one (0: no allowance)
  // The magnitudes are those of a GPU's fixed-point filtering: 8 sub-texel bits put a bilinear
  // weight up to 1/512 off, which moves a filtered value by up to a 512th of its neighbouring
  // texels' difference, ~1e-3..3e-3 in the steep parts of the weather and noise textures. At
  // a tenth of this (3e-4) the ensemble missed most flips of the GLSL port on llvmpipe and on
  // an H200 (bench/README.md, "GPU port"); at this size every correct-port pixel over --fail
  // on both lay in the allowance.
  float weather = 3e-3f;     ///< RenderPerturbation::weather of a member, before its sign
  float shape = 3e-3f;       ///< RenderPerturbation::shape
  float detail = 3e-3f;      ///< RenderPerturbation::detail (relative)
  float position = 1e-2f;    ///< metres the camera moves along each axis
  /// The allowance is dilated by a max filter of this radius in cloud-image pixels (plate
  /// pixels times the scene's downsample): a discontinuity is a curve in the image, and a GPU
  /// may flip it one pixel beside where the ensemble did.
  int dilate = 1;
};

/// How comparePlates uses a reference's allowance.
struct AllowanceRules {
  /// A pixel's error e is judged as max(0, e - factor * allowance): the GPU's perturbation
  /// is not the ensemble's, so it may move a fragile pixel somewhat further.
  double factor = 1.5;
  /// When more than this % of pixels are fragile (allowance over --fail) the allowance is
  /// too broad to vouch for a pass: the verdict is then at least a warning, unless the
  /// plain rules pass. (A view from above the layer, whose rays enter and leave many clouds,
  /// is fragile at 43-48 % of its pixels; past 60 % more of the plate would be judged through
  /// the allowance than through the plain thresholds.)
  double maxFragilePercent = 60.0;
};

/// A plate as cloudcheck compares it: premultiplied RGBA floats, interleaved, row 0 = TOP
/// (the layout of an EXR plate and of Plate::rgba).
struct CheckPlate {
  int width = 0, height = 0;
  std::vector<float> rgba;                 ///< width*height*4
  std::optional<CameraParams> camera;      ///< the camera that made it, when known (horizon rays)
  /// The scene that made it, when known (a scene reference, or an EXR's libclouds:scene
  /// header, its relative paths resolved as readCheckPlate says): what addAllowance renders.
  std::optional<Scene> scene;
  /// Per pixel (row 0 = top), how far the reference itself moves under its perturbation
  /// ensemble (renderCheckReference); empty when not measured.
  std::vector<float> allowance;
  std::optional<EnsembleOptions> ensemble;  ///< how the allowance was measured
  std::string allowanceNote;  ///< why there is no allowance, when there is none and that is known
};

/// idiff-style thresholds on absolute differences of premultiplied gamma-space values.
/// The defaults suit a GPU cross-check of the exact modes (docs/CLOUDCHECK.md says why):
/// GPU fixed-point texture filtering alone leaves ~0.06% of pixels more than 0.01 off.
struct CheckThresholds {
  double warn = 0.01;          ///< a pixel is "over warn" when any channel differs by more
  double warnPercent = 0.25;   ///< warn when more than this % of pixels are over warn
  double hardWarn = 0.1;       ///< warn when any one value differs by more
  double fail = 0.02;          ///< a pixel fails when any channel differs by more
  double failPercent = 0.5;    ///< fail when more than this % of pixels fail
  double hardFail = 0.25;      ///< fail when any one value differs by more
  /// With an allowance only: the steady bias, the largest per-channel mean signed difference
  /// over the pixels where the reference is not fragile (allowance within --fail). A correct
  /// port's error there is filtering and rounding noise that averages out (|bias| <= 3e-5 on
  /// llvmpipe and an H200 over the port suite: warn at 2.5x that, fail at 5x); a wrong
  /// constant, mip level or light term shifts it coherently even where no pixel is over --warn.
  double biasWarn = 7.5e-5;    ///< warn when the steady bias is more
  double biasFail = 1.5e-4;    ///< fail when the steady bias is more
};

/// What comparePlates does besides the per-channel metrics.
struct CheckOptions {
  CheckThresholds thresholds;
  bool flip = true;                            ///< compute the LDR-FLIP map and mean
  Float3 flipBackground = {0.42f, 0.62f, 0.81f};  ///< sky the plates are composited over for FLIP
  double pixelsPerDegree = 0.7 * 3840.0 / 0.7 * 3.14159265358979323846 / 180.0;  ///< FLIP's 67 ppd
  int horizonRow = -1;          ///< when no camera is known: the horizon's row (0 = top), -1 none
  double horizonBandDeg = 2.0;  ///< rays within this elevation of the horizon are near-tangent
  AllowanceRules allowance;     ///< used when the reference carries an allowance
  /// Without an allowance: when --hardfail is the only rule that fails and every pixel over
  /// it is isolated (no 8-neighbour over --fail), warn instead of failing, since such a pixel
  /// may be a flipped decision of the march that only the scene's ensemble could vouch for.
  /// false: idiff's rules as they are.
  bool warnIsolatedHardFail = true;
};

/// Error statistics of one channel (or of all four together).
struct ChannelError {
  double maxAbs = 0;              ///< largest |candidate - reference|
  int maxX = -1, maxY = -1;       ///< where it is (first in raster order, y = 0 top); -1 if zero
  int maxChannel = -1;            ///< for the all-channel summary: which channel (0..3)
  double meanAbs = 0;
  double bias = 0;                ///< mean of candidate - reference: what averages out of noise but not of a bug
  double rmse = 0;
  double psnr = std::numeric_limits<double>::infinity();  ///< 10 log10(1 / MSE), peak 1; inf if identical
  double relMse = 0;              ///< mean of (c - r)^2 / (r^2 + 0.01)
};

/// Relative-MSE epsilon: keeps near-black reference values from dominating the mean.
inline constexpr double kRelMseEpsilon = 0.01;

enum class CheckVerdict { Pass, Warn, Fail };

/// Where the located pixels are; classes are exclusive, assigned in this order of priority.
enum class ErrorClass { Isolated, Horizon, Seam, CloudEdge, Interior };
inline constexpr int kErrorClassCount = 5;

/// Where the error concentrates, to tell float noise from a real bug.
struct ErrorLocalisation {
  double threshold = 0;           ///< pixels over this were located: fail, or warn when none fails
  size_t pixels = 0;              ///< located pixels
  int x0 = -1, y0 = -1, x1 = -1, y1 = -1;  ///< bounding box of the located pixels (inclusive)
  double centroidX = -1, centroidY = -1;   ///< their mean position
  std::array<size_t, kErrorClassCount> classPixels{};
  std::array<double, kErrorClassCount> classEnergy{};  ///< fraction of sum(e^2) of located pixels
  std::string horizonSource;      ///< "camera", "horizon-row" or "unknown"
  std::vector<int> seamRows, seamColumns;
  double coveredFraction = 0;     ///< located share of the covered (cloud) pixels
  bool uniform = false;           ///< a near-constant offset over (almost) every covered pixel
  int uniformChannel = -1;        ///< the channel of that offset
  double uniformOffset = 0;       ///< its mean signed value (candidate - reference)
  std::string pattern;            ///< none, uniform, widespread, isolated, horizon, seam, cloud_edge, interior, mixed
  std::string hint;               ///< one line for a human
};

/// The reference's fragility and what the verdict made of it (CheckPlate::allowance).
struct FragilityReport {
  bool measured = false;          ///< the reference carried an allowance
  std::string unknown;            ///< without one: what the check cannot know, and why
  EnsembleOptions ensemble;       ///< how it was measured (when known)
  AllowanceRules rules;
  double maxAllowance = 0;
  size_t fragilePixels = 0;       ///< allowance over --fail
  double fragilePercent = 0;
  double fragileEnergy = 0;       ///< share of the error energy sum(e^2) that lies in fragile pixels
  bool trusted = true;            ///< fragilePercent is within rules.maxFragilePercent
  /// The steady bias (CheckThresholds::biasWarn): the largest per-channel mean signed
  /// difference over the pixels that are not fragile, its channel, and how many pixels.
  double steadyBias = 0;
  int steadyBiasChannel = -1;
  size_t steadyPixels = 0;
  size_t explainedOverFail = 0;   ///< pixels over --fail whose excess is not
  size_t explainedOverWarn = 0;   ///< pixels over --warn whose excess is not
  /// The idiff rules' inputs, on the excess e - factor * allowance (0 where negative).
  size_t excessOverWarn = 0, excessOverFail = 0;
  double percentExcessOverWarn = 0, percentExcessOverFail = 0;
  double maxExcess = 0;
  int maxExcessX = -1, maxExcessY = -1;
  /// Without an allowance: pixels over --hardfail with no 8-neighbour over --fail, and
  /// whether that made the verdict a warning (CheckOptions::warnIsolatedHardFail).
  size_t isolatedOverHardFail = 0;
  bool isolatedWarned = false;
};

/// Everything comparePlates finds.
struct CheckReport {
  int width = 0, height = 0;
  std::string reference, candidate;   ///< names of the inputs, for the report (set by the caller)
  CheckThresholds thresholds;
  std::array<ChannelError, 4> channels;  ///< R, G, B, A
  ChannelError all;                      ///< over all four channels
  size_t pixelsOverWarn = 0, pixelsOverFail = 0, nonFinite = 0;
  double percentOverWarn = 0, percentOverFail = 0;
  bool flipComputed = false;
  double meanFlip = 0;
  double pixelsPerDegree = 0;
  Float3 flipBackground{};
  CheckVerdict verdict = CheckVerdict::Pass;
  std::string reason;                    ///< why the verdict, one line
  ErrorLocalisation localisation;
  FragilityReport fragility;
  std::vector<float> errorMap;           ///< per pixel max channel |difference|, row 0 = top
  std::vector<float> flipMap;            ///< per pixel FLIP, row 0 = top (empty without FLIP)
};

/// Read the main RGBA layer of an EXR plate (and the scene and camera from its
/// libclouds:scene header, when there is one: relative paths in it are resolved against the
/// EXR's folder where every such file is found there, else against the working directory).
/// Throws clouds::Error naming the file if it is missing, corrupt or has no R, G, B and A
/// channels.
CheckPlate readCheckPlate(const std::filesystem::path& path);
/// Render the scene's plate with its textures as the reference (camera and scene included,
/// no allowance).
CheckPlate renderCheckPlate(const Scene& scene);

/// The ensemble's members, in order: antithetic pairs (+v, -v) of the sign rows of an 8x8
/// Hadamard matrix over (weather, shape, detail, position x, y, z), so that every field is
/// pushed both ways and no two fields' signs always agree; after 16 members the list repeats
/// at half the magnitudes. The same list on every run.
std::vector<RenderPerturbation> ensemblePerturbations(const EnsembleOptions& options = {});
/// The reference as renderCheckPlate renders it, plus its allowance: the exact plate and
/// options.members perturbed ones, rendered in sequence with one texture set; per pixel the
/// largest |member - exact| over members and channels (non-finite differences ignored),
/// dilated by options.dilate cloud-image pixels.
CheckPlate renderCheckReference(const Scene& scene, const EnsembleOptions& options = {});
/// Measure the allowance of a reference read from an EXR (reference.scene, rendered at the
/// plate's size). The exact render must reproduce the plate's bits, or the allowance would
/// describe another plate: where it does not (another libclouds version, other textures),
/// the allowance stays empty and allowanceNote says why. Throws clouds::Error where the scene
/// cannot be rendered (a texture missing) or the plate has no scene.
void addAllowance(CheckPlate& reference, const EnsembleOptions& options = {});

/// Compare candidate against reference. Where the reference carries an allowance, the idiff
/// rules judge each pixel's error beyond options.allowance.factor times it (NaN/inf rules
/// unchanged); the raw metrics stay those of the plain difference. Throws clouds::Error on a
/// size mismatch (of the plates or the allowance) or bad thresholds.
CheckReport comparePlates(const CheckPlate& reference, const CheckPlate& candidate, const CheckOptions& options = {});

/// "pass", "warn", "fail".
const char* verdictName(CheckVerdict v);
/// cloudcheck's exit status of a verdict: 0 pass, 1 warn, 2 fail (3 is bad input).
int verdictExitCode(CheckVerdict v);
/// "isolated", "horizon", "seam", "cloud_edge", "interior".
const char* errorClassName(ErrorClass c);

/// LDR-FLIP (Andersson et al. 2020) of two sRGB-encoded RGB images in [0,1] (3 floats per
/// pixel, row-major): the per-pixel error map in [0,1].
std::vector<float> ldrFlip(int width, int height, const std::vector<float>& referenceRgb,
                           const std::vector<float>& testRgb, double pixelsPerDegree);

/// Heat map PNG of report.errorMap: log10 scale from 1e-5 to 1 through black, blue, magenta,
/// yellow, white, with a legend strip (decades and the warn/fail thresholds) below the image.
void writeErrorHeatmap(const std::filesystem::path& path, const CheckReport& report);
/// PNG of report.flipMap on the same ramp, linear from 0 to 1, with a legend strip.
void writeFlipHeatmap(const std::filesystem::path& path, const CheckReport& report);
/// The report as JSON text (every metric, the thresholds, the verdict, the localisation).
std::string checkReportJson(const CheckReport& report);
/// Write checkReportJson to a file (atomically).
void writeCheckReportJson(const std::filesystem::path& path, const CheckReport& report);

}  // namespace clouds
