// What a plate can skip without changing a bit of its output (issue: skip what a scene
// does not need).
#pragma once
#include <vector>

#include "clouds/textures.h"
#include "kernel/types.h"

namespace clouds {

/// Decide the plate-wide skips of kernel::MarchPlan from the uniforms and textures; the
/// coarse coverage grid (its cells 1 where the weather's coverage is surely <= 0.1 for
/// these uniforms, else 0) lives in `gridStorage`, which must outlive the plan.
kernel::MarchPlan makeMarchPlan(const kernel::ShaderUniforms& u, const TextureSet& textures,
                                std::vector<uint8_t>& gridStorage);
/// The coarse max-coverage grid of a weather map (r channel, mirror wrap), cells of 2^shift
/// texels with their 1-texel border; 4 bytes of padding for 32-bit gathers.
kernel::CoverageGridView buildCoverageGrid(const Image8& weather, int shift, std::vector<uint8_t>& storage);

}  // namespace clouds
