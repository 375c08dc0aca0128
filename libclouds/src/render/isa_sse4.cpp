// The tile, cloud-shadow and query kernels built for one instruction set: sse4 (see render/isa.cpp for the choice).
// Compiled with this ISA's -m flags (libclouds/CMakeLists.txt); nothing else lives here.
#define CLOUDS_ISA_NAMESPACE isa_sse4
#include "kernel/lanes_pumped.h"
#include "render/isa.h"
#include "render/math_probe.h"
#include "render/shadow_kernel.h"
#include "render/tile_kernel.h"
#include "query/query_kernel.h"

// Registers per varying value (kernel/lanes_pumped.h); -DCLOUDS_SSE4_REGISTERS=N builds another
// count, for measuring it on a new CPU.
#ifndef CLOUDS_SSE4_REGISTERS
#define CLOUDS_SSE4_REGISTERS 4
#endif

namespace clouds {
namespace {
using Lanes = kernel::PumpedLanes<xsimd::sse4_2, CLOUDS_SSE4_REGISTERS>;
}  // namespace

TileKernels tileKernels_sse4() {
  return {&kernel::renderTileLanes<Lanes, kernel::DynamicSwitches>,
          &kernel::renderTileLanes<Lanes, kernel::OriginalSwitches>};
}
ShadowFunction shadowFunction_sse4() { return &kernel::cloudShadowLanes<Lanes>; }

QueryKernels queryKernels_sse4() { return kernel::queryKernelsOf<Lanes>(); }

MathProbeFunction mathProbeFunction_sse4() { return &kernel::mathProbeLanes<Lanes>; }

}  // namespace clouds
