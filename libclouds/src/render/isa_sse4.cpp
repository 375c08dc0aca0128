// The tile and cloud-shadow kernels built for one instruction set: sse4 (see render/isa.cpp for the choice).
// Compiled with this ISA's -m flags (libclouds/CMakeLists.txt); nothing else lives here.
#define CLOUDS_ISA_NAMESPACE isa_sse4
#include "kernel/lanes_simd.h"
#include "render/isa.h"
#include "render/math_probe.h"
#include "render/shadow_kernel.h"
#include "render/tile_kernel.h"

namespace clouds {

TileKernels tileKernels_sse4() {
  return {&kernel::renderTileLanes<kernel::SimdLanes<xsimd::sse4_2>, kernel::DynamicSwitches>,
          &kernel::renderTileLanes<kernel::SimdLanes<xsimd::sse4_2>, kernel::OriginalSwitches>};
}
ShadowFunction shadowFunction_sse4() { return &kernel::cloudShadowLanes<kernel::SimdLanes<xsimd::sse4_2>>; }

MathProbeFunction mathProbeFunction_sse4() { return &kernel::mathProbeLanes<kernel::SimdLanes<xsimd::sse4_2>>; }

}  // namespace clouds
