// Ray / cloud-shell geometry (SHADER.md section 3), over lanes.
#pragma once
#include "kernel/config.h"
#include <algorithm>
#include <cmath>

#include "kernel/gpu_math.h"
#include "kernel/switches.h"

CLOUDS_KERNEL_BEGIN

/// The original's findRayStartPos: nearest non-negative root of |ro + t rd - c| = R as a
/// point, ro itself when the sphere is missed or behind, the tangent point when the
/// discriminant is within 0.00005 of zero. Float quadratic exactly as the shader forms it.
template <class L>
inline Vec3<typename L::F> sphereHit(const Vec3<typename L::F>& ro, const Vec3<typename L::F>& rd,
                                     const Vec3<float>& center, float radius) {
  using F = typename L::F;
  Vec3<F> l = ro - center;
  F b = 2.f * dot(rd, l);
  F c = dot(l, l) - radius * radius;
  F D = b * b - 4.f * c;
  // Citardauq form: q = -0.5 (b + sign(b) sqrt(D)), roots q and c/q.
  F sq = sqrtL(maxL(D, 0.f));
  F q = select(b > F(0.f), -0.5f * (b + sq), -0.5f * (b - sq));
  F h1 = q, h2 = c / q;
  F t0 = gmin(h1, h2), t1 = gmax(h1, h2);
  F t = select(t0 < F(0.f), t1, t0);
  auto behind = t < F(0.f);
  F tangentT = -0.5f * b;
  auto tangent = (absL(D) - 0.00005f) <= F(0.f);
  t = select(tangent, tangentT, t);
  auto miss = (D < F(0.f)) | (andNot(behind, tangent));
  t = select(miss, F(0.f), t);
  return ro + rd * t;
}

/// The quadratic a t^2 + 2 bh t + c = 0 of the point p + t d (world, double) on the shell at
/// altitude `alt` above the planet, formed so that it stays accurate at any planet size: the
/// constant term from altitude differences, c = |q.xz|^2 + (q.y - alt)(2R + q.y + alt) with
/// q = p - zero_point, instead of |p - C|^2 - r^2; a = |d|^2 (1 to within float rounding for
/// a unit float direction, which matters at thousands of kilometres).
struct ShellQuadratic {
  double a, bh, c;  ///< bh = b / 2
};
inline ShellQuadratic shellQuadratic(const ShaderUniforms& u, const double p[3], const double d[3], double alt) {
  const double R = u.sphereSize;
  const double qx = p[0] - u.zeroPoint.x, qy = p[1] - u.zeroPoint.y, qz = p[2] - u.zeroPoint.z;
  return {d[0] * d[0] + d[1] * d[1] + d[2] * d[2], d[0] * qx + d[1] * (qy + R) + d[2] * qz,
          qx * qx + qz * qz + (qy - alt) * (2.0 * R + qy + alt)};
}

/// Distance to the shell at altitude `alt` along rd from the camera, with sphere_hit's root
/// choice (0 where it returns ro), from the robust quadratic above (one per ray and shell).
/// Branch-free: every case is computed and the one that applies selected (a NaN or an
/// infinity in a case not taken is never seen), so shellHit's loop over lanes vectorises.
inline float shellDistance(const ShaderUniforms& u, float rdx, float rdy, float rdz, double alt) {
  const double p[3] = {u.cameraPos.x, u.cameraPos.y, u.cameraPos.z}, d[3] = {rdx, rdy, rdz};
  const auto [a, bh, c] = shellQuadratic(u, p, d, alt);
  const double D = 4.0 * (bh * bh - a * c);  // the shader's discriminant b^2 - 4ac
  // (only selections below: an operation under a condition would keep the loop scalar)
  const double s = std::sqrt(0.25 * D);
  const double qPos = -(bh + s), qNeg = -(bh - s);
  const double q = bh > 0.0 ? qPos : qNeg;
  const double r0 = q / a, r1 = c / q;
  const double t0 = r1 < r0 ? r1 : r0, t1 = r0 < r1 ? r1 : r0;  // std::min, std::max
  const double tangent = -bh / a;                                // the tangent point
  const bool isTangent = std::fabs(D) - 0.00005 <= 0.0;
  double t = t0 < 0.0 ? t1 : t0;
  t = t < 0.0 ? 0.0 : t;
  t = isTangent ? tangent : t;
  return float(D < 0.0 ? 0.0 : t);
}

/// sphere_hit(ro, rd, R + alt) for the planet's shells: the robust form (shellDistance) by
/// default, or the shader's plain float quadratic with clouds.sphere_intersection "gpu-float"
/// for bit-parity with a GPU port that uses it. `radius` is the float R + alt of the shader.
template <class L, class S = DynamicSwitches>
inline Vec3<typename L::F> shellHit(const ShaderUniforms& u, const Vec3<typename L::F>& ro,
                                    const Vec3<typename L::F>& rd, float radius, double alt) {
  if (S::gpuFloatIntersection(u)) return sphereHit<L>(ro, rd, u.planetCenter, radius);
  constexpr int W = L::width;
  alignas(64) float x[W], y[W], z[W], t[W];
  storeLanes(rd.x, x), storeLanes(rd.y, y), storeLanes(rd.z, z);
  for (int j = 0; j < W; ++j) t[j] = shellDistance(u, x[j], y[j], z[j], alt);
  return ro + rd * loadLanes<L>(t);
}

CLOUDS_KERNEL_END
