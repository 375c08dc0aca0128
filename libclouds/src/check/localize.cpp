// Where the error of a plate comparison concentrates (check/localize.h).
//
// The located pixels are those over --fail (over --warn when none fails). Each is put in
// one class, the first that applies:
//   isolated   no located pixel among its 8 neighbours: float noise, or the sin-hash modes
//              (white jitter, random cone vectors) that GPUs only match statistically;
//   horizon    its camera ray is within 2 degrees of the horizon (near-tangent rays through
//              the layer, where the sphere intersections lose precision); needs the camera
//              (a scene, or the libclouds:scene header of the reference) or --horizon-row;
//   seam       on a row or column whose mean error is more than 5x the median row (column)
//              mean, more than 3x the rows two away on either side (a line, not a band), and
//              that holds at least max(3, 1/20 of its length) located pixels: a texture seam
//              (wrap mode, texel centre) projects to such a straight line;
//   cloud_edge the reference alpha changes fast (|grad a| > 0.05 per pixel), the cloud is thin
//              (alpha in (0.02, 0.98): density near the coverage threshold, where fixed-point
//              filter weights show), or a 3x3 neighbourhood holds both sky and cloud;
//   interior   anything else: inside dense cloud or in empty sky.
// Each class gets its share of the error energy sum(e^2) of the located pixels, e the
// pixel's largest channel difference. A uniform offset is recognised before any class: more
// than 90% of the covered pixels (alpha > 0.02 in either plate; every pixel if none is) are
// located and the signed difference of the channel with the largest error has a standard
// deviation under a quarter of its mean. "widespread" is more than half of them, not uniform.
#include "check/localize.h"

#include <cstdio>
#include <numeric>

#include "render/camera.h"

namespace clouds::check {

namespace {

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * f);
  return buf;
}

std::string listOf(const std::vector<int>& v) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < 6; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > 6) s += ", ...";
  return s;
}

/// Lines (rows or columns) that stand out as a seam; `mean[k]` the line's mean error,
/// `count[k]` its located pixels, `length` the line's length.
std::vector<int> seamLines(const std::vector<double>& mean, const std::vector<size_t>& count, int length) {
  std::vector<double> sorted = mean;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const size_t minCount = std::max<size_t>(3, size_t(length) / 20);
  std::vector<int> out;
  const int n = int(mean.size());
  for (int k = 0; k < n; ++k) {
    const double around = std::max(k >= 2 ? mean[k - 2] : 0.0, k + 2 < n ? mean[k + 2] : 0.0);
    if (mean[k] > 5.0 * median && mean[k] > 3.0 * around && count[k] >= minCount) out.push_back(k);
  }
  return out;
}

const char* className(ErrorClass c) { return errorClassName(c); }

std::string classPhrase(ErrorClass c) {
  switch (c) {
    case ErrorClass::Isolated: return "isolated pixels";
    case ErrorClass::Horizon: return "near-tangent rays by the horizon";
    case ErrorClass::Seam: return "straight rows/columns";
    case ErrorClass::CloudEdge: return "cloud edges";
    case ErrorClass::Interior: return "cloud interiors / empty sky";
  }
  return "?";
}

}  // namespace

std::vector<uint8_t> horizonMaskFromCamera(const CameraParams& camera, int width, int height, double bandDeg) {
  const CameraFrame frame = makeCameraFrame(camera, width, height);
  const double sinBand = std::sin(bandDeg * 3.14159265358979323846 / 180.0);
  std::vector<uint8_t> mask(size_t(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // the renderer's own pixel-centre ray (docs/DECISIONS.md: camera rays); its y is the sine of the elevation
      const auto d = kernel::cameraDirection(frame, (x + 0.5) / width, 1.0 - (y + 0.5) / height);
      mask[size_t(y) * width + x] = std::abs(double(d.y)) < sinBand;
    }
  return mask;
}

void localiseErrors(const CheckPlate& reference, const CheckPlate& candidate, const CheckOptions& options,
                    CheckReport& report) {
  const int w = report.width, h = report.height;
  const size_t n = size_t(w) * h;
  const CheckThresholds& th = options.thresholds;
  ErrorLocalisation& loc = report.localisation;
  loc = {};

  // ---- the horizon band ----
  std::vector<uint8_t> horizon;
  const std::optional<CameraParams>& camera = reference.camera ? reference.camera : candidate.camera;
  if (camera) {
    horizon = horizonMaskFromCamera(*camera, w, h, options.horizonBandDeg);
    loc.horizonSource = "camera";
  } else if (options.horizonRow >= 0) {
    // without a camera the band is as many rows as bandDeg spans at the default 60 degree fov
    const int band = std::max(1, int(std::lround(h * options.horizonBandDeg / 60.0)));
    horizon.assign(n, 0);
    for (int y = std::max(0, options.horizonRow - band); y <= std::min(h - 1, options.horizonRow + band); ++y)
      std::fill(horizon.begin() + size_t(y) * w, horizon.begin() + size_t(y + 1) * w, uint8_t(1));
    loc.horizonSource = "horizon-row";
  } else {
    loc.horizonSource = "unknown";
  }

  // ---- which pixels are located ----
  if (report.pixelsOverWarn == 0) {
    loc.threshold = th.warn;
    loc.pattern = "none";
    loc.hint = report.all.maxAbs == 0 ? "the plates are identical"
                                      : "no pixel differs by more than --warn: the plates agree";
    return;
  }
  loc.threshold = report.pixelsOverFail > 0 ? th.fail : th.warn;
  std::vector<uint8_t> located(n), covered(n);
  std::vector<double> energy(n, 0.0);
  size_t coveredCount = 0, coveredLocated = 0;
  for (size_t i = 0; i < n; ++i) {
    const double e = pixelDifference(&reference.rgba[i * 4], &candidate.rgba[i * 4]);
    located[i] = e > loc.threshold;
    const float ar = reference.rgba[i * 4 + 3], ac = candidate.rgba[i * 4 + 3];
    covered[i] = (std::isfinite(ar) && ar > kCoveredAlpha) || (std::isfinite(ac) && ac > kCoveredAlpha);
    const double ee = std::min(e, 1.0);
    if (located[i]) energy[i] = ee * ee;
    coveredCount += covered[i];
    coveredLocated += covered[i] && located[i];
  }
  if (coveredCount == 0) {  // an empty sky: every pixel counts as "covered"
    std::fill(covered.begin(), covered.end(), uint8_t(1));
    coveredCount = n;
    coveredLocated = std::accumulate(located.begin(), located.end(), size_t(0));
  }
  loc.coveredFraction = double(coveredLocated) / double(coveredCount);

  // ---- seams: rows and columns whose mean error stands out ----
  std::vector<double> rowMean(h, 0.0), colMean(w, 0.0);
  std::vector<size_t> rowCount(h, 0), colCount(w, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      const double e = std::min(double(report.errorMap[i]), 1.0);
      rowMean[y] += e / w;
      colMean[x] += e / h;
      rowCount[y] += located[i];
      colCount[x] += located[i];
    }
  loc.seamRows = seamLines(rowMean, rowCount, w);
  loc.seamColumns = seamLines(colMean, colCount, h);
  std::vector<uint8_t> seamRow(h, 0), seamCol(w, 0);
  for (int r : loc.seamRows) seamRow[r] = 1;
  for (int c : loc.seamColumns) seamCol[c] = 1;

  // ---- classify every located pixel ----
  auto alpha = [&](int x, int y) {
    const float a = reference.rgba[(size_t(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)) * 4 + 3];
    return std::isfinite(a) ? double(a) : 0.0;
  };
  double energyTotal = 0, sx = 0, sy = 0;
  loc.x0 = w, loc.y0 = h, loc.x1 = -1, loc.y1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      if (!located[i]) continue;
      ++loc.pixels;
      sx += x, sy += y;
      loc.x0 = std::min(loc.x0, x), loc.x1 = std::max(loc.x1, x);
      loc.y0 = std::min(loc.y0, y), loc.y1 = std::max(loc.y1, y);
      bool neighbour = false, sky = false, cloud = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          if ((dx || dy) && located[size_t(yy) * w + xx]) neighbour = true;
          (alpha(xx, yy) > kCoveredAlpha ? cloud : sky) = true;
        }
      const double a = alpha(x, y);
      const double grad = std::hypot(0.5 * (alpha(x + 1, y) - alpha(x - 1, y)), 0.5 * (alpha(x, y + 1) - alpha(x, y - 1)));
      ErrorClass c;
      if (!neighbour) c = ErrorClass::Isolated;
      else if (!horizon.empty() && horizon[i]) c = ErrorClass::Horizon;
      else if (seamRow[y] || seamCol[x]) c = ErrorClass::Seam;
      else if (grad > 0.05 || (a > kCoveredAlpha && a < 0.98) || (sky && cloud)) c = ErrorClass::CloudEdge;
      else c = ErrorClass::Interior;
      ++loc.classPixels[int(c)];
      loc.classEnergy[int(c)] += energy[i];
      energyTotal += energy[i];
    }
  loc.centroidX = sx / double(loc.pixels);
  loc.centroidY = sy / double(loc.pixels);
  for (double& e : loc.classEnergy) e = energyTotal > 0 ? e / energyTotal : 0.0;

  // ---- a uniform offset: nearly every covered pixel, nearly the same signed difference ----
  int channel = 0;
  {
    double best = -1;
    for (int c = 0; c < 4; ++c)
      if (report.channels[c].meanAbs > best) best = report.channels[c].meanAbs, channel = c;
  }
  double sum = 0, sumSq = 0;
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!located[i]) continue;
    const double d = double(candidate.rgba[i * 4 + channel]) - double(reference.rgba[i * 4 + channel]);
    if (!std::isfinite(d)) continue;
    sum += d, sumSq += d * d, ++count;
  }
  const double mean = count ? sum / double(count) : 0.0;
  const double sd = count ? std::sqrt(std::max(0.0, sumSq / double(count) - mean * mean)) : 0.0;
  loc.uniform = loc.coveredFraction > 0.9 && count > 0 && sd < 0.25 * std::abs(mean);
  loc.uniformChannel = loc.uniform ? channel : -1;
  loc.uniformOffset = loc.uniform ? mean : 0.0;

  // ---- the pattern and a one-line hint ----
  static const char* kChannel = "RGBA";
  char buf[256];
  if (loc.uniform) {
    loc.pattern = "uniform";
    std::snprintf(buf, sizeof buf,
                  "uniform offset over the whole plate (channel %c, %+.4g on %s of covered pixels): likely a real bug "
                  "(a constant or colour space)",
                  kChannel[channel], mean, percent(loc.coveredFraction).c_str());
    loc.hint = buf;
    return;
  }
  if (loc.coveredFraction > 0.5) {
    loc.pattern = "widespread";
    loc.hint = "error spread over " + percent(loc.coveredFraction) +
               " of the covered pixels, not a constant offset: likely a real bug (a parameter, formula or colour space)";
    return;
  }
  int order[kErrorClassCount];
  std::iota(order, order + kErrorClassCount, 0);
  std::stable_sort(order, order + kErrorClassCount,
                   [&](int a, int b) { return loc.classEnergy[a] > loc.classEnergy[b]; });
  const ErrorClass top = ErrorClass(order[0]), second = ErrorClass(order[1]);
  if (loc.classEnergy[order[0]] >= 0.5) {
    loc.pattern = className(top);
    const std::string share = percent(loc.classEnergy[order[0]]) + " of the error energy";
    switch (top) {
      case ErrorClass::Isolated:
        loc.hint = "isolated pixels (" + share +
                   "): float noise or the sin-hash modes (white jitter, random cone vectors), unless the values are large";
        break;
      case ErrorClass::Horizon:
        loc.hint = "error concentrated at near-tangent rays by the horizon (" + share +
                   "): likely float precision of the layer intersections";
        break;
      case ErrorClass::Seam: {
        std::string lines;
        if (!loc.seamRows.empty()) lines += "rows " + listOf(loc.seamRows);
        if (!loc.seamColumns.empty()) lines += std::string(lines.empty() ? "" : "; ") + "columns " + listOf(loc.seamColumns);
        loc.hint = "error along straight lines (" + lines + ", " + share +
                   "): likely a texture seam (wrap mode or texel-centre offset)";
        break;
      }
      case ErrorClass::CloudEdge:
        loc.hint = "error concentrated at cloud edges (" + share + "): likely filtering/float differences";
        break;
      case ErrorClass::Interior:
        loc.hint = "error inside dense cloud or in empty sky, away from edges (" + share +
                   "): likely a real difference (density, lighting or compositing)";
        break;
    }
    return;
  }
  loc.pattern = "mixed";
  loc.hint = "error split between " + classPhrase(top) + " (" + percent(loc.classEnergy[order[0]]) + ") and " +
             classPhrase(second) + " (" + percent(loc.classEnergy[order[1]]) + " of the error energy)";
}

}  // namespace clouds::check

namespace clouds {

const char* errorClassName(ErrorClass c) {
  switch (c) {
    case ErrorClass::Isolated: return "isolated";
    case ErrorClass::Horizon: return "horizon";
    case ErrorClass::Seam: return "seam";
    case ErrorClass::CloudEdge: return "cloud_edge";
    case ErrorClass::Interior: return "interior";
  }
  return "?";
}

}  // namespace clouds
