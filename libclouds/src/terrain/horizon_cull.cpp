// The horizon table of terrain/horizon_cull.h.
#include "terrain/horizon_cull.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clouds {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The "diamond angle" of (x, z) != 0: in [0, 4), increasing with the azimuth atan2(z, x)
/// (a quarter turn per unit) and far cheaper than it. The sectors are equal steps of it.
double diamond(double x, double z) {
  if (z >= 0) return x >= 0 ? z / (x + z) : 1.0 - x / (z - x);
  return x < 0 ? 2.0 - z / (-x - z) : 3.0 + x / (x - z);
}

/// Sector k of the unwrapped diamond axis, wrapped onto the table.
int wrapSector(int k) { return ((k % HorizonCull::kBins) + HorizonCull::kBins) % HorizonCull::kBins; }

/// The sector of a diamond angle on the unwrapped axis (wrapSector puts it on the table).
int unwrappedSector(double a) { return int(std::floor(a * (HorizonCull::kBins / 4.0))); }

/// Nearest horizontal distance from the eye (the origin) to the footprint [x0, x1] x [z0, z1].
double nearestDistance(double x0, double x1, double z0, double z1) {
  const double nx = x0 > 0 ? x0 : (x1 < 0 ? -x1 : 0.0), nz = z0 > 0 ? z0 : (z1 < 0 ? -z1 : 0.0);
  return std::sqrt(nx * nx + nz * nz);
}

}  // namespace

HorizonCull::HorizonCull(const Heightfield& hf, const float eye[3]) {
  bound_.assign(kBins, -kInf);
  const double ex = eye[0], ey = eye[1], ez = eye[2];
  // Raise the bound of every sector the footprint [x0, x1] x [z0, z1] (eye-relative) spans
  // to the tangent its surface gives: its highest point `top`, capped by `slope`.
  auto footprint = [&](double x0, double x1, double z0, double z1, double top, double slope) {
    const double nearest = nearestDistance(x0, x1, z0, z1);
    const double fx = std::max(std::fabs(x0), std::fabs(x1)), fz = std::max(std::fabs(z0), std::fabs(z1));
    const double farthest = std::sqrt(fx * fx + fz * fz);
    const double rise = top - ey;
    double tangent = rise > 0 ? (nearest > 0 ? rise / nearest : double(kInf)) : (farthest > 0 ? rise / farthest : double(kInf));
    tangent = std::min(tangent, slope);
    const float t = float(tangent);
    if (!(nearest > 0)) {  // around the eye: every sector
      for (float& b : bound_) b = std::max(b, t);
      return;
    }
    // between the corners' azimuths, taken relative to the centre's (a convex footprint
    // beside the eye spans less than half a turn, 2 diamond units)
    const double ac = diamond(0.5 * (x0 + x1), 0.5 * (z0 + z1));
    double lo = 0, hi = 0;
    for (double cx : {x0, x1})
      for (double cz : {z0, z1}) {
        double d = diamond(cx, cz) - ac;
        if (d > 2) d -= 4;
        if (d < -2) d += 4;
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
    const int first = unwrappedSector(ac + lo) - 1, last = unwrappedSector(ac + hi) + 1;  // a sector of margin
    for (int k = first; k <= last; ++k) {
      float& b = bound_[size_t(wrapSector(k))];
      b = std::max(b, t);
    }
  };
  const int cellsX = hf.nx - 1, cellsZ = hf.nz - 1;
  const double blockDiagonal = kBlock * std::sqrt(double(hf.dx) * hf.dx + double(hf.dz) * hf.dz);
  for (int bj = 0; bj < cellsZ; bj += kBlock) {
    for (int bi = 0; bi < cellsX; bi += kBlock) {
      const int i1 = std::min(bi + kBlock, cellsX), j1 = std::min(bj + kBlock, cellsZ);
      const double x0 = double(hf.vertexX(bi)) - ex, x1 = double(hf.vertexX(i1)) - ex;
      const double z0 = double(hf.vertexZ(bj)) - ez, z1 = double(hf.vertexZ(j1)) - ez;
      if (nearestDistance(x0, x1, z0, z1) > 2.0 * blockDiagonal) {
        float top = -kInf;
        for (int j = bj; j <= j1; ++j)
          for (int i = bi; i <= i1; ++i) top = std::max(top, hf.at(i, j));
        footprint(x0, x1, z0, z1, top, double(kInf));
        continue;
      }
      // Near the eye, cell by cell, and a second bound per triangle: where the eye lies above
      // the triangle's plane (extended), h(p) - eyeY < |gradient| * r, so its tangent stays
      // under its slope (an eye on a hillside sees the sky above the slope's angle).
      for (int j = bj; j < j1; ++j) {
        for (int i = bi; i < i1; ++i) {
          const double h00 = hf.at(i, j), h10 = hf.at(i + 1, j), h01 = hf.at(i, j + 1), h11 = hf.at(i + 1, j + 1);
          const double cx0 = double(hf.vertexX(i)) - ex, cx1 = double(hf.vertexX(i + 1)) - ex;
          const double cz0 = double(hf.vertexZ(j)) - ez, cz1 = double(hf.vertexZ(j + 1)) - ez;
          // the grid's two triangles, split along (i+1, j)-(i, j+1): planes through v00 and v11
          const double ga[2] = {(h10 - h00) / hf.dx, (h11 - h01) / hf.dx};
          const double gb[2] = {(h01 - h00) / hf.dz, (h11 - h10) / hf.dz};
          const double at[2] = {h00 + ga[0] * (0 - cx0) + gb[0] * (0 - cz0), h11 + ga[1] * (0 - cx1) + gb[1] * (0 - cz1)};
          const double top[2] = {std::max({h00, h10, h01}), std::max({h11, h01, h10})};
          for (int k = 0; k < 2; ++k) {
            const bool under = ey > at[k] + 1e-3 * (1.0 + std::fabs(at[k]));  // the eye is above the plane
            const double slope = under ? std::sqrt(ga[k] * ga[k] + gb[k] * gb[k]) : double(kInf);
            footprint(cx0, cx1, cz0, cz1, top[k], slope);
          }
        }
      }
    }
  }
  // Round each bound up: a ray must clear it by far more than the float rounding of its
  // direction and of Embree's hit test.
  for (float& b : bound_) b = b + 1e-4f * std::fabs(b) + 1e-5f;
}

float HorizonCull::largestBound() const {
  if (bound_.empty()) return kInf;
  return *std::max_element(bound_.begin(), bound_.end());
}

bool HorizonCull::surelyMisses(float dx, float dy, float dz) const {
  if (bound_.empty()) return false;
  const double h = std::sqrt(double(dx) * dx + double(dz) * dz);
  if (!(h > 0) || !std::isfinite(dy)) return false;
  const double tangent = double(dy) / h;
  const int s = unwrappedSector(diamond(double(dx), double(dz)));
  const float b = std::max({bound_[size_t(wrapSector(s - 1))], bound_[size_t(wrapSector(s))], bound_[size_t(wrapSector(s + 1))]});
  return tangent > double(b);
}

}  // namespace clouds
