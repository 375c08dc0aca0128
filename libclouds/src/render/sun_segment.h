// The sun ray's segment through the cloud layer from a point: the cloud-shadow rule of the
// terrain pass (render/terrain_pass.cpp) and of CloudQuery::sunTransmittance, in one place
// so that both give the same bits.
#pragma once
#include "kernel/types.h"

namespace clouds {

/// Whether any sun ray can be shadowed: the sun is above the horizon and the density is
/// not 0 (otherwise every transmittance is 1).
bool sunShadowsAtAll(const kernel::ShaderUniforms& u);

/// The segment of the sun ray from p through the layer, as ShadowJob takes it: the ray
/// parameter where it leaves the inner shell (0 from inside the layer) and the length of
/// each of ShadowJob::kSteps steps up to the outer shell. Shells in double (the robust
/// quadratic of kernel/geometry.h). False, with both 0, where the layer is not above p.
bool sunSegment(const kernel::ShaderUniforms& u, const double p[3], float& enter, float& step);

}  // namespace clouds
