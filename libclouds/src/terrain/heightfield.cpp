// Heightfields: heightmap images and procedural noise as a float grid of world heights.
//
// Procedural heights: fractional Brownian motion of 2D gradient noise (Perlin, "Improving
// noise", SIGGRAPH 2002: quintic fade, gradients hashed per lattice point) and the ridged
// multifractal of Musgrave (Ebert et al., "Texturing and Modeling", 3rd ed., ch. 16), with
// integer lattice periods so that the terrain tiles over its extent.
#include "terrain/heightfield.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "scene/scene_path.h"

namespace clouds {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- periodic 2D gradient noise -------------------------------------------------------------
uint32_t hashLattice(int32_t ix, int32_t iz, uint32_t seed) {
  // murmur3's finaliser over a mix of the three words: cheap and well spread.
  uint32_t h = seed * 0x9E3779B9u ^ uint32_t(ix) * 0x85EBCA6Bu ^ uint32_t(iz) * 0xC2B2AE35u;
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

// Eight unit gradients: the four axes and the four diagonals.
constexpr double kDiag = 0.70710678118654752;
constexpr double kGradX[8] = {1, -1, 0, 0, kDiag, -kDiag, kDiag, -kDiag};
constexpr double kGradZ[8] = {0, 0, 1, -1, kDiag, kDiag, -kDiag, -kDiag};

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

int32_t wrapIndex(int64_t i, int32_t period) {
  // The grid only asks for [0, period] (+1 for the far corner); skip the division there.
  if (i >= 0 && i < period) return int32_t(i);
  if (i >= period && i < 2 * int64_t(period)) return int32_t(i - period);
  const int64_t m = i % period;
  return int32_t(m < 0 ? m + period : m);
}

/// floor() for |x| < 2^62 without the libm call that baseline x86-64 makes of std::floor.
int64_t floorToInt(double x) {
  const int64_t i = int64_t(x);
  return double(i) > x ? i - 1 : i;
}

/// One octave of gradient noise along a grid row: out[i] = noise(u_i, v) with
/// u_i = i / (n - 1) * cellsU (so that u_{n-1} is exactly the period), v in lattice units,
/// periodic with (cellsU, periodV); about [-0.71, 0.71]. The four corner gradients are
/// hashed once per lattice cell, not once per vertex (most vertices share their cell).
void noiseRow(int n, int32_t cellsU, double v, int32_t periodV, uint32_t seed, double* out) {
  const int64_t iv = floorToInt(v);
  const double sv = v - double(iv), wv = fade(sv);
  const int32_t j0 = wrapIndex(iv, periodV), j1 = wrapIndex(iv + 1, periodV);
  int64_t cell = std::numeric_limits<int64_t>::min();
  double g[4][2] = {};  // gradients at (iu, iv), (iu+1, iv), (iu, iv+1), (iu+1, iv+1)
  for (int i = 0; i < n; ++i) {
    const double u = double(i) / double(n - 1) * double(cellsU);
    const int64_t iu = floorToInt(u);
    if (iu != cell) {
      cell = iu;
      const int32_t i0 = wrapIndex(iu, cellsU), i1 = wrapIndex(iu + 1, cellsU);
      const uint32_t h[4] = {hashLattice(i0, j0, seed), hashLattice(i1, j0, seed), hashLattice(i0, j1, seed),
                             hashLattice(i1, j1, seed)};
      for (int k = 0; k < 4; ++k) g[k][0] = kGradX[h[k] & 7u], g[k][1] = kGradZ[h[k] & 7u];
    }
    const double su = u - double(iu), wu = fade(su);
    const double a = g[0][0] * su + g[0][1] * sv, b = g[1][0] * (su - 1) + g[1][1] * sv;
    const double c = g[2][0] * su + g[2][1] * (sv - 1), d = g[3][0] * (su - 1) + g[3][1] * (sv - 1);
    const double ab = a + (b - a) * wu, cd = c + (d - c) * wu;
    out[i] = ab + (cd - ab) * wv;
  }
}

/// fBm or ridged multifractal along grid row j: octave o has 2^o times the first octave's
/// cells (cellsX x cellsZ over the extent), each its own seed.
void terrainRow(int nx, int nz, int j, int32_t cellsX, int32_t cellsZ, const ProceduralTerrainParams& p,
                std::vector<double>& octave, std::vector<double>& weight, double* out) {
  std::fill(out, out + nx, 0.0);
  std::fill(weight.begin(), weight.end(), 1.0);
  double amplitude = 1;
  for (int o = 0; o < p.octaves; ++o) {
    const int32_t periodU = cellsX << o, periodV = cellsZ << o;
    const double v = double(j) / double(nz - 1) * double(periodV);
    noiseRow(nx, periodU, v, periodV, p.seed + uint32_t(o) * 0x632BE5ABu, octave.data());
    for (int i = 0; i < nx; ++i) {
      if (p.ridged) {
        // Musgrave's ridged multifractal: crests where the noise crosses zero, each octave
        // weighted by the previous one so that detail gathers on the ridges.
        double s = 1 - std::fabs(octave[i]);
        s *= s;
        s *= weight[i];
        weight[i] = std::clamp(s * 2, 0.0, 1.0);
        out[i] += s * amplitude;
      } else {
        out[i] += octave[i] * amplitude;
      }
    }
    amplitude *= p.gain;
  }
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

void finishBounds(Heightfield& hf) {
  const auto [lo, hi] = std::minmax_element(hf.y.begin(), hf.y.end());
  hf.minY = *lo;
  hf.maxY = *hi;
}

void layOut(Heightfield& hf, const TerrainParams& p) {
  hf.x0 = p.position[0];
  hf.z0 = p.position[2];
  hf.dx = float(double(p.size_m[0]) / double(hf.nx - 1));
  hf.dz = float(double(p.size_m[1]) / double(hf.nz - 1));
}

}  // namespace

// ---- evaluation ---------------------------------------------------------------------------------
bool Heightfield::contains(float x, float z) const {
  const float fx = (x - x0) / dx, fz = (z - z0) / dz;
  return fx >= 0 && fx <= float(nx - 1) && fz >= 0 && fz <= float(nz - 1);
}

float Heightfield::heightAt(float x, float z) const {
  const float fx = (x - x0) / dx, fz = (z - z0) / dz;
  if (!(fx >= 0 && fx <= float(nx - 1) && fz >= 0 && fz <= float(nz - 1))) return -kInf;
  const int i = std::min(int(fx), nx - 2), j = std::min(int(fz), nz - 2);
  const float s = fx - float(i), t = fz - float(j);
  // The cell's two triangles share the diagonal (i+1, j)-(i, j+1), as Embree's grids do.
  // Barycentric weights, so that a vertex (weights 0 and 1) returns its height exactly.
  const float h10 = at(i + 1, j), h01 = at(i, j + 1);
  if (s + t <= 1.f) return at(i, j) * (1.f - s - t) + h10 * s + h01 * t;
  return at(i + 1, j + 1) * (s + t - 1.f) + h01 * (1.f - s) + h10 * (1.f - t);
}

void Heightfield::normalAt(float x, float z, float n[3]) const {
  const float fx = std::clamp((x - x0) / dx, 0.f, float(nx - 1));
  const float fz = std::clamp((z - z0) / dz, 0.f, float(nz - 1));
  const int i = std::min(int(fx), nx - 2), j = std::min(int(fz), nz - 2);
  const float s = fx - float(i), t = fz - float(j);
  // Unnormalised vertex normal (-dh/dx, 1, -dh/dz) from central differences.
  auto vertexNormal = [&](int a, int b, float& gx, float& gz) {
    const int a0 = std::max(a - 1, 0), a1 = std::min(a + 1, nx - 1);
    const int b0 = std::max(b - 1, 0), b1 = std::min(b + 1, nz - 1);
    gx = (at(a1, b) - at(a0, b)) / (float(a1 - a0) * dx);
    gz = (at(a, b1) - at(a, b0)) / (float(b1 - b0) * dz);
  };
  float gx[4], gz[4];
  vertexNormal(i, j, gx[0], gz[0]);
  vertexNormal(i + 1, j, gx[1], gz[1]);
  vertexNormal(i, j + 1, gx[2], gz[2]);
  vertexNormal(i + 1, j + 1, gx[3], gz[3]);
  const float w[4] = {(1 - s) * (1 - t), s * (1 - t), (1 - s) * t, s * t};
  float sx = 0, sz = 0;
  for (int k = 0; k < 4; ++k) sx += w[k] * gx[k], sz += w[k] * gz[k];
  const float inv = 1.f / std::sqrt(sx * sx + 1.f + sz * sz);
  n[0] = -sx * inv;
  n[1] = inv;
  n[2] = -sz * inv;
}

// ---- construction ---------------------------------------------------------------------------------
Heightfield heightfieldFromImage(const ImageF& image, const TerrainParams& p, const std::string& origin) {
  if (image.width < 2 || image.height < 2 || image.width > kMaxHeightfieldSide || image.height > kMaxHeightfieldSide)
    throw Error(origin + ": expected a heightmap of 2x2 to " + std::to_string(kMaxHeightfieldSide) + "x" +
                std::to_string(kMaxHeightfieldSide) + " pixels, got " + std::to_string(image.width) + "x" +
                std::to_string(image.height));
  if (image.channels < 1) throw Error(origin + ": the heightmap has no channels");
  Heightfield hf;
  hf.nx = image.width;
  hf.nz = image.height;
  layOut(hf, p);
  hf.y.resize(size_t(hf.nx) * size_t(hf.nz));
  for (int j = 0; j < hf.nz; ++j) {
    for (int i = 0; i < hf.nx; ++i) {
      const float v = image.at(i, j, 0);
      const float y = p.position[1] + v * p.height_scale_m;
      if (!std::isfinite(y)) {
        // Pixels counted as a viewer shows them: from the top-left corner.
        const std::string where = "pixel (" + std::to_string(i) + ", " + std::to_string(hf.nz - 1 - j) + ")";
        const std::string what = std::isnan(v)   ? "is NaN"
                                 : std::isinf(v) ? "is infinite"
                                                 : "overflows with height_scale_m";
        throw Error(origin + ": heightmap value at " + where + " (from the top-left) " + what +
                    " (heights must be finite)");
      }
      hf.y[size_t(j) * size_t(hf.nx) + size_t(i)] = y;
    }
  }
  finishBounds(hf);
  return hf;
}

int proceduralRowsZ(const TerrainParams& p) {
  const double rows = std::round(double(p.procedural.resolution - 1) * double(p.size_m[1]) / double(p.size_m[0]));
  return int(std::clamp(rows, 1.0, double(kMaxHeightfieldSide - 1))) + 1;
}

Heightfield proceduralHeightfield(const TerrainParams& p) {
  const ProceduralTerrainParams& q = p.procedural;
  Heightfield hf;
  hf.nx = q.resolution;
  hf.nz = proceduralRowsZ(p);
  layOut(hf, p);
  // Square noise cells: as many along z as fit the aspect, at least one (periodic needs whole cells).
  const int32_t cellsX = q.base_frequency;
  const int32_t cellsZ = int32_t(std::max(1.0, std::round(double(q.base_frequency) * p.size_m[1] / p.size_m[0])));
  std::vector<double> raw(size_t(hf.nx) * size_t(hf.nz));
  // Rows are independent, so the result does not depend on the thread count.
  tbb::parallel_for(tbb::blocked_range<int>(0, hf.nz), [&](const tbb::blocked_range<int>& r) {
    std::vector<double> octave(size_t(hf.nx)), weight(size_t(hf.nx));
    for (int j = r.begin(); j != r.end(); ++j)
      terrainRow(hf.nx, hf.nz, j, cellsX, cellsZ, q, octave, weight, &raw[size_t(j) * size_t(hf.nx)]);
  });
  const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
  const double minRaw = *lo, range = *hi - *lo;
  // Valley: distances from the centre measured in vertex steps from the middle index, so
  // that mirrored vertices get the same weight and the edges stay periodic.
  const double r = q.valley_radius_m;
  const double ci = 0.5 * double(hf.nx - 1), cj = 0.5 * double(hf.nz - 1);
  hf.y.resize(raw.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, hf.nz), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j != rows.end(); ++j) {
      for (int i = 0; i < hf.nx; ++i) {
        const size_t k = size_t(j) * size_t(hf.nx) + size_t(i);
        double h = range > 0 ? (raw[k] - minRaw) / range : 0.0;
        if (r > 0) {
          const double ddx = (double(i) - ci) * double(hf.dx), ddz = (double(j) - cj) * double(hf.dz);
          h *= smoothstep(r, 3 * r, std::sqrt(ddx * ddx + ddz * ddz));
        }
        hf.y[k] = p.position[1] + float(h) * p.height_scale_m;
      }
    }
  });
  finishBounds(hf);
  return hf;
}

Heightfield makeHeightfield(const TerrainParams& p, const std::filesystem::path& baseDir, const std::string& keyPath) {
  validateTerrainParams(p, keyPath);
  if (p.heightmap.empty()) return proceduralHeightfield(p);
  const std::filesystem::path file = resolveScenePath(baseDir, p.heightmap);
  const std::string key = keyPath + ".heightmap";
  ImageF image;
  try {
    image = readImageF(file);
  } catch (const Error& e) {
    throw Error(key + ": " + e.what());
  }
  return heightfieldFromImage(image, p, key + ": '" + file.string() + "'");
}

}  // namespace clouds
