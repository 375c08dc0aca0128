// The tile, cloud-shadow and query kernels built for one instruction set: scalar (see render/isa.cpp for the choice).

#define CLOUDS_ISA_NAMESPACE isa_base

#include "render/isa.h"
#include "render/math_probe.h"
#include "render/shadow_kernel.h"
#include "render/tile_kernel.h"
#include "query/query_kernel.h"

namespace clouds {

TileKernels tileKernels_scalar() {
  return {&kernel::renderTileLanes<kernel::ScalarLanes, kernel::DynamicSwitches>,
          &kernel::renderTileLanes<kernel::ScalarLanes, kernel::OriginalSwitches>};
}
ShadowFunction shadowFunction_scalar() { return &kernel::cloudShadowLanes<kernel::ScalarLanes>; }

QueryKernels queryKernels_scalar() { return kernel::queryKernelsOf<kernel::ScalarLanes>(); }

MathProbeFunction mathProbeFunction_scalar() { return &kernel::mathProbeLanes<kernel::ScalarLanes>; }

}  // namespace clouds
