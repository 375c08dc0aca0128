// The tile and cloud-shadow kernels built for one instruction set: avx2 (see render/isa.cpp for the choice).
// Compiled with this ISA's -m flags (libclouds/CMakeLists.txt); nothing else lives here.
#define CLOUDS_ISA_NAMESPACE isa_avx2
#include "kernel/lanes_simd.h"
#include "render/isa.h"
#include "render/math_probe.h"
#include "render/shadow_kernel.h"
#include "render/tile_kernel.h"

namespace clouds {

TileKernels tileKernels_avx2() {
  return {&kernel::renderTileLanes<kernel::SimdLanes<xsimd::avx2>, kernel::DynamicSwitches>,
          &kernel::renderTileLanes<kernel::SimdLanes<xsimd::avx2>, kernel::OriginalSwitches>};
}
ShadowFunction shadowFunction_avx2() { return &kernel::cloudShadowLanes<kernel::SimdLanes<xsimd::avx2>>; }

MathProbeFunction mathProbeFunction_avx2() { return &kernel::mathProbeLanes<kernel::SimdLanes<xsimd::avx2>>; }

}  // namespace clouds
