// The sun ray's segment through the cloud layer (render/sun_segment.h).
#include "render/sun_segment.h"

#include <algorithm>
#include <cmath>

#include "kernel/geometry.h"
#include "render/tile_job.h"

namespace clouds {

namespace {

/// Distances along d from point p (world) to the shell at altitude alt, in double (the robust
/// quadratic of kernel/geometry.h); false when the line misses it.
bool shellRoots(const kernel::ShaderUniforms& u, const double p[3], const double d[3], double alt, double& t0,
                double& t1) {
  const auto [a, bh, c] = kernel::shellQuadratic(u, p, d, alt);
  const double D = bh * bh - a * c;
  if (D < 0) return false;
  const double s = std::sqrt(D), q = bh > 0 ? -(bh + s) : -(bh - s);
  t0 = std::min(q / a, c / q);
  t1 = std::max(q / a, c / q);
  return true;
}

}  // namespace

bool sunShadowsAtAll(const kernel::ShaderUniforms& u) { return double(u.sunDir.y) > 0.0 && u.density != 0.f; }

bool sunSegment(const kernel::ShaderUniforms& u, const double p[3], float& enter, float& step) {
  enter = 0.f, step = 0.f;
  const double sun[3] = {u.sunDir.x, u.sunDir.y, u.sunDir.z};
  const double rIn = u.cloudHeightMin, rOut = u.cloudHeightMax;
  double a0, a1, b0, b1;
  if (!shellRoots(u, p, sun, rOut, b0, b1) || b1 <= 0) return false;  // the layer is not above
  const double in = shellRoots(u, p, sun, rIn, a0, a1) && a1 > 0 ? a1 : 0.0;  // leave the inner shell
  if (b1 <= in) return false;
  enter = float(in);
  step = float((b1 - in) / ShadowJob::kSteps);
  return true;
}

}  // namespace clouds
