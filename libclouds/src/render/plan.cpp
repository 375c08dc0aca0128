// Plate-wide skips (render/plan.h). Each rule states why the skipped work is exactly 0.
#include "render/plan.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "kernel/density.h"
#include "kernel/gpu_math.h"
#include "render/prepared_textures.h"

namespace clouds {

kernel::CoverageGridView buildCoverageGrid(const Image8& w, int shift, std::vector<uint8_t>& storage) {
  const int cell = 1 << shift;
  kernel::CoverageGridView g;
  g.shift = shift;
  g.width = (w.width + cell - 1) / cell;
  g.height = (w.height + cell - 1) / cell;
  while ((1 << g.rowShift) < g.width) ++g.rowShift;
  storage.assign((size_t(g.height) << g.rowShift) + 4, 0);
  // rows of cells in parallel: serial, this was a visible part of a 16-thread plate's setup
  tbb::parallel_for(0, g.height, [&](int gy) {
    for (int gx = 0; gx < g.width; ++gx) {
      // the cell's texels and a 1-texel border; with mirror wrap the border beyond the
      // map's edge is the edge texel itself, which the clamp reproduces
      uint8_t m = 0;
      for (int y = std::max(0, gy * cell - 1); y <= std::min(w.height - 1, gy * cell + cell); ++y)
        for (int x = std::max(0, gx * cell - 1); x <= std::min(w.width - 1, gx * cell + cell); ++x)
          m = std::max(m, w.at(x, y, 0));
      storage[(size_t(gy) << g.rowShift) + gx] = m;
    }
  });
  g.cells = storage.data();
  return g;
}

kernel::MarchPlan makeMarchPlan(const kernel::ShaderUniforms& u, const TextureSet& t, std::vector<uint8_t>& gridStorage) {
  kernel::MarchPlan plan;
  // Empty steps: a march step whose grid cell bounds the coverage at <= 0.1 needs no weather
  // sample. The cells' verdict for this plate's Coverage is decided here, once per cell, with
  // the kernel's own float operations (it was a division and four more vector operations
  // on every march step).
  // (a set from loadTextures has its max-coverage cells already, render/prepared_textures.h)
  if (const PreparedTextures* p = preparedTextures(t)) {
    gridStorage = p->coverageCells;
    plan.coverageGrid = p->coverageMax;
    plan.coverageGrid.cells = gridStorage.data();
  } else {
    plan.coverageGrid = buildCoverageGrid(t.weather, kCoverageGridShift, gridStorage);
  }
  // High layer: cov = saturate(bilinear(weather.r) - CoverageHigh) and the layer's alpha is
  // remap(a, 1 - cov, 1, 0, 1) * cov, which saturate() turns into 0 (or NaN -> 0) at cov = 0.
  // Bilinear filtering never exceeds the largest texel, so max(r)/255 <= CoverageHigh
  // (with a margin of a few ulp for the filter's rounding) means cov = 0 everywhere. Every
  // texel lies in a grid cell, so the largest cell is the largest texel.
  uint8_t maxR = 0;
  for (size_t i = 0; i + 4 < gridStorage.size(); ++i) maxR = std::max(maxR, gridStorage[i]);
  if (float(maxR) / 255.f * (1.f + 1e-5f) - u.coverageHigh <= 0.f) plan.highLayer = 0;
  for (size_t i = 0; i + 4 < gridStorage.size(); ++i)
    gridStorage[i] = kernel::saturate(float(gridStorage[i]) / 255.f - u.coverage) <= 0.1f ? 1 : 0;
  // Light march: direct = lightCone(...) * SunLightFactor with lightCone = energy * SunColor.
  // energy is finite when both HG lobes are (|g| < 1: the denominator is >= (1 - |g|)^2 > 0)
  // and beer, powder <= 1, so at SunLightFactor = 0 direct is exactly +0 (SunColor >= 0).
  if (u.sunLightFactor == 0.f && std::fabs(u.gForward) < 1.f && std::fabs(u.gBackward) < 1.f &&
      u.sunColor.x >= 0.f && u.sunColor.y >= 0.f && u.sunColor.z >= 0.f)
    plan.lightMarch = 0;
  // Zero densities: samples above the height that the coverage allows or outside the cloud
  // type's profile are +0 whatever the shape texture holds (kernel/density.h).
  plan.densityBound = kernel::densityBound(u);
  return plan;
}

}  // namespace clouds
