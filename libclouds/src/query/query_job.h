// One batch of queries as plain data: what every ISA build of the query kernels reads
// (query/query_kernel.h), like render/tile_job.h for the plate.
#pragma once
#include <cstddef>
#include <cstdint>

#include "kernel/types.h"

namespace clouds {

/// The inputs and outputs of one query over elements [0, n): spans as plain pointers (the
/// caller, query/cloud_query.cpp, has checked their sizes). What in[] and out[] hold is
/// each kernel's own (query/query_kernel.h names them); an output may be null (not wanted).
struct QueryJob {
  const kernel::ShaderUniforms* uniforms;
  const kernel::ShaderTextures* textures;
  kernel::MarchPlan plan;
  const float* in[6];
  float* out[7];
  int32_t detail;  ///< density: 1 with the detail erosion
  int32_t steps;   ///< converged segments: samples per segment
  int32_t frames;  ///< radiance: jittered frames per ray (in[3] holds frames x n jitter values)
  size_t n;        ///< elements of the whole batch (the jitter's frame stride)
};

/// Elements [begin, end) of a job (any split gives the same bits: each element is a pure
/// function of its own inputs).
using QueryFunction = void (*)(const QueryJob& job, size_t begin, size_t end);

/// The query kernels of one ISA.
struct QueryKernels {
  QueryFunction density;            ///< in x, y, z; out density
  QueryFunction weather;            ///< in x, y, z; out coverage, type, precipitation, height fraction
  QueryFunction marchSegments;      ///< in x0, y0, z0, x1, y1, z1; out transmittance, optical depth, samples
  QueryFunction convergedSegments;  ///< the same, the convergent midpoint rule
  QueryFunction radiance;           ///< in dx, dy, dz, jitter, depth; out r, g, b, a, volume alpha, distance, samples
};

}  // namespace clouds
