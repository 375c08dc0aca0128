// Where the reference is fragile (clouds/check.h, docs/CLOUDCHECK.md): the exact plate and a
// fixed ensemble of plates rendered under ulp-scale perturbations of what the shader samples
// (RenderPerturbation). Where the march takes a discontinuous decision (the big-step back-up,
// the early stop at 0.99, density exactly 0 or barely positive, coverage <= 0.1, the tangent
// rule), a perturbation that small flips it, and the pixel moves by the jump; everywhere else
// it moves by the perturbation times a smooth derivative, far under any threshold.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/renderer.h"
#include "clouds/textures.h"
#include "check/exact_reference.h"

namespace clouds {

namespace {

/// Sign of row r, column c of the 8x8 Sylvester-Hadamard matrix: (-1)^popcount(r & c).
float hadamardSign(int r, int c) { return (std::popcount(unsigned(r & c)) & 1) ? -1.f : 1.f; }

/// The Hadamard rows in the order members use them. Rows {0, 3, 5, 6} first: over those four
/// the columns of weather, shape and detail (1, 2, 4) are balanced and pairwise orthogonal,
/// so the default 8 members push each field both ways and each pair of fields both alike and
/// opposed (a pixel where two fields' effects cancel for one member does not for the next).
constexpr int kRowOrder[8] = {0, 3, 5, 6, 1, 2, 4, 7};
/// Columns of weather, shape, detail, position x, y, z.
constexpr int kColumns[6] = {1, 2, 4, 6, 5, 3};

/// Per pixel, the largest channel difference of two plates, into `allowance` (max);
/// differences that are not finite are left out: NaN rules do not use the allowance, and an
/// infinite allowance would excuse anything.
void accumulate(const std::vector<float>& exact, const std::vector<float>& member, std::vector<float>& allowance) {
  const size_t n = allowance.size();
  for (size_t i = 0; i < n; ++i) {
    float m = allowance[i];
    for (int c = 0; c < 4; ++c) {
      const float d = std::fabs(member[i * 4 + c] - exact[i * 4 + c]);
      if (std::isfinite(d)) m = std::max(m, d);
    }
    allowance[i] = m;
  }
}

/// Max filter over a (2r+1)^2 square, separable: rows, then columns.
void dilate(std::vector<float>& a, int w, int h, int r) {
  if (r <= 0) return;
  std::vector<float> tmp(a.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float m = 0.f;
      for (int k = std::max(0, x - r); k <= std::min(w - 1, x + r); ++k) m = std::max(m, a[size_t(y) * w + k]);
      tmp[size_t(y) * w + x] = m;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float m = 0.f;
      for (int k = std::max(0, y - r); k <= std::min(h - 1, y + r); ++k) m = std::max(m, tmp[size_t(k) * w + x]);
      a[size_t(y) * w + x] = m;
    }
}

void checkOptions(const EnsembleOptions& o) {
  if (o.members < 0) throw Error("ensemble: members must be >= 0 (got " + std::to_string(o.members) + ")");
  if (o.dilate < 0) throw Error("ensemble: dilate must be >= 0 (got " + std::to_string(o.dilate) + ")");
  for (float v : {o.weather, o.shape, o.detail, o.position})
    if (!(std::isfinite(v) && v >= 0.f)) throw Error("ensemble: magnitudes must be finite and >= 0");
}

/// The allowance of `exact` (a plate of `scene` rendered with `textures`) under the ensemble.
std::vector<float> measure(const Scene& scene, const TextureSet& textures, const std::vector<float>& exact,
                           const EnsembleOptions& options) {
  std::vector<float> allowance(size_t(scene.width) * scene.height, 0.f);
  Plate member;  // one plate for every member: its buffers are reused
  for (const RenderPerturbation& p : ensemblePerturbations(options)) {
    RenderOptions ro;
    ro.perturbation = p;
    renderPlate(scene, textures, member, ro);
    accumulate(exact, member.rgba, allowance);
  }
  // A flip at one cloud-image pixel reaches the plate pixels within `downsample` of its centre
  // through the bilinear upscale; the port's flip one cloud pixel further lies that much
  // further: the radius is in cloud-image pixels.
  dilate(allowance, scene.width, scene.height, options.dilate * std::max(1, scene.clouds.downsample));
  return allowance;
}

}  // namespace

std::vector<RenderPerturbation> ensemblePerturbations(const EnsembleOptions& o) {
  checkOptions(o);
  std::vector<RenderPerturbation> list;
  for (int k = 0; k < o.members; ++k) {
    const int row = kRowOrder[(k % 16) / 2];
    const float sign = k % 2 ? -1.f : 1.f;       // +v, then -v: every direction both ways
    const float scale = std::ldexp(1.f, -(k / 16));  // later rounds at half the magnitudes
    auto s = [&](int field) { return sign * scale * hadamardSign(row, kColumns[field]); };
    RenderPerturbation p;
    p.weather = s(0) * o.weather;
    p.shape = s(1) * o.shape;
    p.detail = s(2) * o.detail;
    for (int a = 0; a < 3; ++a) p.position[a] = s(3 + a) * o.position;
    list.push_back(p);
  }
  return list;
}

CheckPlate renderCheckReference(const Scene& scene, const EnsembleOptions& options) {
  checkOptions(options);
  validateScene(scene);
  auto textures = loadTextures(scene);
  CheckPlate p = check::exactReference(scene, *textures);
  if (options.members > 0) {
    p.allowance = measure(scene, *textures, p.rgba, options);
    p.ensemble = options;
  } else {
    p.allowanceNote = "the ensemble is off";
  }
  return p;
}

void addAllowance(CheckPlate& reference, const EnsembleOptions& options) {
  checkOptions(options);
  if (!reference.scene) throw Error("addAllowance: the reference plate carries no scene");
  Scene scene = *reference.scene;
  scene.width = reference.width;
  scene.height = reference.height;
  reference.allowance.clear();
  reference.ensemble.reset();
  if (options.members == 0) {
    reference.allowanceNote = "the ensemble is off";
    return;
  }
  validateScene(scene);
  auto textures = loadTextures(scene);
  const Plate exact = renderPlate(scene, *textures);
  // the bits must be the plate's: an allowance measured on another plate proves nothing here
  size_t differ = 0;
  double largest = 0;
  for (size_t i = 0; i < exact.rgba.size(); ++i) {
    const float a = exact.rgba[i], b = reference.rgba[i];
    if (a == b || (std::isnan(a) && std::isnan(b))) continue;
    ++differ;
    const double d = std::fabs(double(a) - double(b));
    largest = std::isfinite(d) ? std::max(largest, d) : largest;
  }
  if (differ) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the scene in the reference's header renders %zu values differently (largest by %.3g): another "
                  "libclouds version or other textures, so its allowance is not measured",
                  differ, largest);
    reference.allowanceNote = buf;
    return;
  }
  reference.allowance = measure(scene, *textures, exact.rgba, options);
  reference.ensemble = options;
  reference.allowanceNote.clear();
}

}  // namespace clouds
