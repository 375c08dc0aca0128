// The one place that picks the instruction set of the tile, cloud-shadow and query kernels (STYLE.md 5).
#pragma once
#include "clouds/renderer.h"
#include "query/query_job.h"
#include "render/tile_job.h"

namespace clouds {

/// The tile kernel of one ISA in both switch variants (kernel/switches.h).
struct TileKernels {
  TileFunction general;   ///< DynamicSwitches: any plate
  TileFunction original;  ///< OriginalSwitches: plates whose switches are the original shader's
};
TileKernels tileKernels_scalar();
TileKernels tileKernels_sse4();
TileKernels tileKernels_avx2();
TileKernels tileKernels_avx512();
ShadowFunction shadowFunction_scalar();
ShadowFunction shadowFunction_sse4();
ShadowFunction shadowFunction_avx2();
ShadowFunction shadowFunction_avx512();
QueryKernels queryKernels_scalar();
QueryKernels queryKernels_sse4();
QueryKernels queryKernels_avx2();
QueryKernels queryKernels_avx512();
/// The float vocabulary of the kernels on given inputs (render/math_probe.h), for tests:
/// out[k n + i] is operation k of (x[i], y[i]), k < kMathProbeOps.
inline constexpr int kMathProbeOps = 21;
using MathProbeFunction = void (*)(const float* x, const float* y, int n, float* out);
MathProbeFunction mathProbeFunction_scalar();
MathProbeFunction mathProbeFunction_sse4();
MathProbeFunction mathProbeFunction_avx2();
MathProbeFunction mathProbeFunction_avx512();

/// The tile kernels of an ISA; Isa::Auto is the widest this CPU runs. Throws clouds::Error
/// when the CPU lacks the ISA asked for.
TileKernels selectTileKernels(Isa isa);
/// The cloud-shadow kernel of an ISA, chosen the same way.
ShadowFunction selectShadowFunction(Isa isa);
/// The query kernels of an ISA (clouds/query.h), chosen the same way.
QueryKernels selectQueryKernels(Isa isa);
/// The math probe of an ISA, chosen the same way.
MathProbeFunction selectMathProbeFunction(Isa isa);

}  // namespace clouds
