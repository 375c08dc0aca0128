// The kernels' float vocabulary (gpu_math.h, the lane types' min/max/saturate) on given
// inputs, for the test that every width gives the scalar bits on special values (NaN, signed
// zeros, infinities, denormals, the clamps' bounds), not only on the values a scene happens
// to produce. Included by each render/isa_*.cpp, like the tile kernel.
#pragma once
#include <cmath>

#include "render/isa.h"
#include "render/tile_kernel.h"

CLOUDS_KERNEL_BEGIN

/// out[k n + i] = operation k of (x[i], y[i]); n must be a multiple of 16.
///
/// The inputs first pass through a multiplication by 1, under the tile kernel's FTZ/DAZ:
/// every value the kernels hand these functions is an arithmetic result, so a denormal
/// never reaches them (it would tell the two forms apart: a select chain keeps it, a
/// vector min/max under DAZ flushes it).
template <class L>
void mathProbeLanes(const float* x, const float* y, int n, float* out) {
  using F = typename L::F;
  constexpr int W = L::width;
  FlushDenormals ftz;  // as the tile kernel runs
  alignas(64) float xa[W], ya[W], r[W];
  static const volatile float one = 1.f;  // not folded away: a real multiplication
  for (int i = 0; i < n; i += W) {
    for (int j = 0; j < W; ++j) xa[j] = x[i + j], ya[j] = y[i + j];
    const F a = loadLanes<L>(xa) * float(one), b = loadLanes<L>(ya) * float(one);
    const F ops[kMathProbeOps] = {saturate(a),        clampL(a, -1.f, 2.f), maxL(a, 0.f),       minL(a, 0.7f),
                                  maxL(a, NAN),       gmax(a, b),           gmin(a, b),         exp2L(a),
                                  expL(a),            expm1L(a),            log2L(a),           powL(a, 0.1f),
                                  powL(a, 1.5f),      floorL(a),            smoothstep(a, b, F(0.25f)),
                                  remap(a, b, 1.f, 0.f, 1.f), toFloat(wrapIndex(floorL(a), 128, Wrap::Repeat)),
                                  toFloat(wrapIndex(floorL(a), 512, Wrap::Mirror)),
                                  toFloat(wrapIndex(floorL(a), 500, Wrap::Mirror)),
                                  toFloat(wrapIndex(floorL(a), 500, Wrap::Repeat)),
                                  powInRange(clampL(absL(a), 0.2f, 1.2f), 0.1f)};
    for (int k = 0; k < kMathProbeOps; ++k) {
      storeLanes(ops[k], r);
      for (int j = 0; j < W; ++j) out[size_t(k) * n + i + j] = r[j];
    }
  }
}

CLOUDS_KERNEL_END
