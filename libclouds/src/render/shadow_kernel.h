// The cloud-shadow kernel: sun transmittance through the cloud layer from ground points,
// for the terrain's cloud-shadow map (render/terrain_pass.cpp). One lane per ground point.
//
// Included by one translation unit per instruction set (render/isa_*.cpp), like the tile
// kernel: every width runs the same float32 operations per lane, so the map has the same
// bits whichever ISA renders it.
#pragma once
#include "kernel/density.h"
#include "kernel/gpu_math.h"
#include "render/tile_job.h"

CLOUDS_KERNEL_BEGIN

template <class L>
void cloudShadowLanes(const ShadowJob& job) {
  using F = typename L::F;
  using M = typename L::M;
  constexpr int W = L::width;
  const ShaderUniforms& u = *job.uniforms;
  const ShaderTextures& tx = *job.textures;
  // Optical depth in the shader's own unit: one density sample per light_step_length of path,
  // as the light cone counts it.
  const float perMetre = u.density / (u.lightStepLength > 0.f ? u.lightStepLength : 48.f);
  const DensityBound bound = densityBound(u);
  for (int k0 = 0; k0 < job.n; k0 += W) {
    const Vec3<F> p{loadLanes<L>(job.px + k0), loadLanes<L>(job.py + k0), loadLanes<L>(job.pz + k0)};
    const F enter = loadLanes<L>(job.enter + k0), step = loadLanes<L>(job.step + k0);
    const M live = step > F(0.f);
    F depth(0.f);
    if (any(live)) {
      for (int s = 0; s < ShadowJob::kSteps; ++s) {
        const F t = enter + step * (float(s) + 0.5f);
        const Vec3<F> q = p + u.sunDir * t;
        const Weather<F> w = sampleWeather<L>(u, tx, q);
        const M m = live & (w.coverage > F(0.f));
        if (none(m)) continue;
        const F h = heightFraction<L>(u, q);
        const F d = saturate(cloudDensity<L>(u, tx, q, h, w, 0.f, true, m, bound));
        depth = depth + select(m, d * step, F(0.f));
      }
    }
    storeLanes(select(live, expL(-(depth * perMetre)), F(1.f)), job.transmittance + k0);
  }
}

CLOUDS_KERNEL_END
