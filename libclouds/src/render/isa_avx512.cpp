// The tile, cloud-shadow and query kernels built for one instruction set: avx512 (see render/isa.cpp for the choice).
// Compiled with this ISA's -m flags (libclouds/CMakeLists.txt); nothing else lives here.
#define CLOUDS_ISA_NAMESPACE isa_avx512
#include "kernel/lanes_pumped.h"
#include "render/isa.h"
#include "render/math_probe.h"
#include "render/shadow_kernel.h"
#include "render/tile_kernel.h"
#include "query/query_kernel.h"

// Registers per varying value (kernel/lanes_pumped.h); -DCLOUDS_AVX512_REGISTERS=N builds another
// count, for measuring it on a new CPU.
#ifndef CLOUDS_AVX512_REGISTERS
#define CLOUDS_AVX512_REGISTERS 1
#endif

namespace clouds {
namespace {
using Lanes = kernel::PumpedLanes<xsimd::avx512bw, CLOUDS_AVX512_REGISTERS>;
}  // namespace

TileKernels tileKernels_avx512() {
  return {&kernel::renderTileLanes<Lanes, kernel::DynamicSwitches>,
          &kernel::renderTileLanes<Lanes, kernel::OriginalSwitches>};
}
ShadowFunction shadowFunction_avx512() { return &kernel::cloudShadowLanes<Lanes>; }

QueryKernels queryKernels_avx512() { return kernel::queryKernelsOf<Lanes>(); }

MathProbeFunction mathProbeFunction_avx512() { return &kernel::mathProbeLanes<Lanes>; }

}  // namespace clouds
