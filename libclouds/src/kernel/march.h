// The volumetric march, the high 2D layer and the per-pixel set-up (SHADER.md 3, 4, 6, 7).
//
// Written ISPC style over lanes: each lane is one ray, `active` says which rays still
// march, and every branch of the original is a masked assignment; the loop runs while any
// lane is active. With ScalarLanes this is the reference, line for line the shader's loop.
#pragma once
#include "kernel/config.h"
#include "kernel/geometry.h"
#include "kernel/deferred_light.h"

CLOUDS_KERNEL_BEGIN

/// Per-ray inputs of the march (varying).
template <class L>
struct RayInput {
  Vec3<typename L::F> rd;     ///< normalised direction
  typename L::F jitter;       ///< j in [-1, 1], 0 when jitter is off
  typename L::F depth;        ///< distance to the first opaque surface (100*far for sky)
  typename L::M valid;        ///< lanes that carry a pixel
};

/// Per-ray outputs: premultiplied RGBA and the AOVs.
template <class L>
struct RayOutput {
  Vec4<typename L::F> rgba;       ///< combined volumetric + high layer
  typename L::F volumeAlpha;      ///< alpha of the volumetric part alone
  typename L::F firstHit;         ///< distance to the first sample with density > 0 (or noHit)
  typename L::F samples;          ///< density() evaluations (march + light)
};

/// raymarch(): §4. `rs` start, `v` step vector, `steps` float step count per lane. Two
/// libclouds switches (uniforms, default the original's): `bigSteps` 0 keeps stepLength at 1
/// (no growth, so no back-up either), and the stop at res.a >= 0.99 uses `earlyTermination`.
template <class L, class S = DynamicSwitches>
inline Vec4<typename L::F> raymarch(const ShaderUniforms& u, const ShaderTextures& tx,
                                    Vec3<typename L::F> pos, const Vec3<typename L::F>& v,
                                    typename L::F steps, typename L::F depth, typename L::F cosAngle,
                                    typename L::M active, typename L::F& firstHit,
                                    typename L::F& samples, const MarchPlan& plan,
                                    DeferredLight<L>* deferred = nullptr) {
  using F = typename L::F;
  using M = typename L::M;
  const Vec3<F> ro = splat3<F>(u.cameraPos);
  Vec4<F> res{F(0.f), F(0.f), F(0.f), F(0.f)};
  // BIG_STEP is 3 in the original; without big steps it is 1, so every stepLength below is 1,
  // the back-up never fires and the empty-step paths (grid and weather) advance by 1 per step
  const F one(1.f), big(S::bigSteps(u) ? 3.f : 1.f);
  F zeroCount(0.f), stepLength = big, i(0.f);
  const F stepLen = length(v);  // metres per small step (convergent mode)
  const F alphaStop(u.earlyTermination);
  auto nextStep = [&](F zc) { return select(zc > F(10.f), big, one); };
  Vec3<F> lastDirect{F(0.f), F(0.f), F(0.f)};  // light_cutoff: the last marched cone's light

  while (true) {
    // loop condition and the two early exits
    M stop = (!(i < steps)) | (distance(ro, pos) >= depth) | (res.w >= alphaStop);
    F h = heightFraction<L>(u, pos);
    if (S::allowInClouds(u)) stop = stop | (pos.y < F(u.zeroPoint.y)) | (h < F(0.f)) | (h > F(1.f));
    active = andNot(active, stop);
    if (none(active)) break;

    // coverage too low: step on without sampling (note: pos moves by the old stepLength,
    // i by the new one). The coarse grid decides most such steps without the weather map.
    M sure = plan.coverageGrid.cells ? active & surelyEmpty<L>(u, tx, plan.coverageGrid, pos) : active & !active;
    Weather<F> W{F(0.f), F(0.f), F(0.f)};
    if (any(andNot(active, sure))) W = sampleWeather<L>(u, tx, pos);
    M empty = active & (sure | (W.coverage <= F(0.1f)));
    if (any(empty)) {
      pos = select(empty, pos + v * stepLength, pos);
      zeroCount = select(empty, zeroCount + 1.f, zeroCount);
      stepLength = select(empty, nextStep(zeroCount), stepLength);
      i = select(empty, i + stepLength, i);
    }
    M full = andNot(active, empty);
    if (none(full)) continue;

    F d = saturate(cloudDensity<L, S>(u, tx, pos, h, W, 0.f, true, full, plan.densityBound));
    samples = samples + select(full, one, F(0.f));
    M hit = full & (d > F(0.f));
    if (any(hit)) {
      zeroCount = select(hit, F(0.f), zeroCount);
      // came in with a big step: back up to one small step after the last empty sample
      M back = hit & (stepLength > one);
      if (any(back)) {
        F delta = stepLength - 1.f;
        i = select(back, i - delta, i);
        pos = select(back, pos - v * delta, pos);
        Weather<F> W2 = sampleWeather<L>(u, tx, pos);
        F d2 = saturate(cloudDensity<L, S>(u, tx, pos, h, W2, 0.f, true, back, plan.densityBound));  // h not recomputed (quirk)
        samples = samples + select(back, one, F(0.f));
        d = select(back, d2, d);
      }
      firstHit = select(hit & (firstHit > distance(ro, pos)), distance(ro, pos), firstHit);
      F t = 1.f - res.w;
      // The step's opacity: the sample density itself (reference), or 1 - exp(-sigma dt)
      // over the step's length (convergent; -expm1 keeps it exact as sigma dt -> 0). The
      // in-step scattering integral (S - S exp(-sigma dt)) / sigma with S = sigma L is then
      // L times that opacity, so both modes share the particle ((direct + ambient) a, a).
      F a = d;
      if (S::convergent(u)) a = -expm1L(-(d * u.sigmaPerDensity) * stepLen);
      if (deferred) {
        // alpha now (it alone decides termination); colour in resolve(), same operations
        res.w = select(hit, t * a + res.w, res.w);
        deferred->record(hit, pos, d, a, h, t);
        if (deferred->full()) deferred->template resolve<S>(u, tx, cosAngle, plan);
      } else {
        Vec3<F> direct{F(0.f), F(0.f), F(0.f)};  // lightCone(...) * 0 is exactly +0 when skipped (plan)
        if (plan.lightMarch) {
          // with light_cutoff, hits behind nearly opaque cloud take the ray's last cone instead
          const M lit = S::lightCutoff(u) ? hit & !(t < F(u.lightCutoff)) : hit;
          if (any(lit)) direct = lightCone<L, S>(u, tx, pos, cosAngle, d, 0.f, lit, samples, plan.densityBound) * u.sunLightFactor;
          direct = select(lit, direct, lastDirect);
          lastDirect = select(hit, direct, lastDirect);
        }
        Vec3<F> ambient{lerp(F(u.cloudBaseColor.x), F(u.cloudTopColor.x), h) * u.ambientLightFactor,
                        lerp(F(u.cloudBaseColor.y), F(u.cloudTopColor.y), h) * u.ambientLightFactor,
                        lerp(F(u.cloudBaseColor.z), F(u.cloudTopColor.z), h) * u.ambientLightFactor};
        Vec4<F> particle{(direct.x + ambient.x) * a, (direct.y + ambient.y) * a, (direct.z + ambient.z) * a, a};
        Vec4<F> acc{t * particle.x + res.x, t * particle.y + res.y, t * particle.z + res.z, t * particle.w + res.w};
        res = select(hit, acc, res);
      }
    }
    zeroCount = select(andNot(full, hit), zeroCount + 1.f, zeroCount);
    stepLength = select(full, nextStep(zeroCount), stepLength);
    pos = select(full, pos + v * stepLength, pos);
    i = select(full, i + stepLength, i);
  }
  if (deferred) {
    deferred->template resolve<S>(u, tx, cosAngle, plan);
    res.x = loadLanes<L>(deferred->rgb[0]), res.y = loadLanes<L>(deferred->rgb[1]), res.z = loadLanes<L>(deferred->rgb[2]);
    samples = samples + loadLanes<L>(deferred->lightSamples);
  }
  return res;
}

/// altoClouds(): the high 2D layer, §6.
template <class L, class S = DynamicSwitches>
inline Vec4<typename L::F> highClouds(const ShaderUniforms& u, const ShaderTextures& tx,
                                      const Vec3<typename L::F>& ro, const Vec3<typename L::F>& rd,
                                      typename L::F depth, typename L::F cosAngle, typename L::M m) {
  using F = typename L::F;
  Vec4<F> zero{F(0.f), F(0.f), F(0.f), F(0.f)};
  Vec3<F> p = shellHit<L, S>(u, ro, rd, u.sphereSize + u.cloudHeightMax + 3000.f, double(u.cloudHeightMax) + 3000.0);
  F dist = distance(ro, p);
  auto live = m & (dist < depth) & (p.y > F(u.zeroPoint.y)) & (dist > F(0.f));
  if (none(live)) return zero;
  F a[1], w[1];
  F px = p.x + u.highCloudsWindOffset.x, pz = p.z + u.highCloudsWindOffset.y;
  sample2D<L, 1>(tx.alto, px * u.highCloudsScale, pz * u.highCloudsScale, a);
  sample2D<L, 1>(tx.weather, px * u.coverageHighScale, pz * u.coverageHighScale, w);
  F alto = a[0] * 2.f;
  F cov = saturate(w[0] - u.coverageHigh);
  alto = remap(alto, 1.f - cov, 1.f, 0.f, 1.f) * cov;
  F hg = phaseMax<S>(u, cosAngle);
  F sl = u.sunLightFactor * 0.2f;
  auto channel = [&](float sun, float top) {
    F direct = (hg * sun) * sl;
    F ambient = F(top * u.ambientLightFactor * 1.5f);
    return saturate(minL(ambient + direct, 0.7f) * alto);
  };
  Vec4<F> res{channel(u.sunColor.x, u.cloudTopColor.x), channel(u.sunColor.y, u.cloudTopColor.y),
              channel(u.sunColor.z, u.cloudTopColor.z), saturate(alto)};
  return select(live, res, zero);
}

/// Where the march of rays rd runs: from rs to re, on the lanes `live`.
template <class L>
struct LayerSpan {
  Vec3<typename L::F> rs, re;
  typename L::M live;
  bool above;  ///< the camera is above the layer (the march starts at its top)
};

/// The march span of shadePixel: below, inside or above the layer, a uniform choice since
/// the camera is one point. From below, lanes whose ray meets the layer's base below the
/// horizon are dropped from `valid`: their whole result is 0, whatever the scene depth
/// (the tile kernel traces no depth ray for them).
template <class L, class S = DynamicSwitches>
inline LayerSpan<L> layerSpan(const ShaderUniforms& u, const Vec3<typename L::F>& rd, typename L::M valid) {
  using F = typename L::F;
  const Vec3<F> ro = splat3<F>(u.cameraPos);
  const float rIn = u.sphereSize + u.cloudHeightMin, rOut = u.sphereSize + u.cloudHeightMax;
  const float camDist = distance(u.cameraPos, u.planetCenter);
  LayerSpan<L> s{ro, ro, valid, false};
  if (!S::allowInClouds(u) || camDist < rIn) {
    s.rs = shellHit<L, S>(u, ro, rd, rIn, u.cloudHeightMin);
    s.live = andNot(valid, s.rs.y < F(u.zeroPoint.y));  // below the horizon: the whole result is 0
    s.re = shellHit<L, S>(u, ro, rd, rOut, u.cloudHeightMax);
  } else if (camDist > rOut) {
    s.rs = shellHit<L, S>(u, ro, rd, rOut, u.cloudHeightMax);
    s.re = s.rs + rd * u.farPlane;
    s.above = true;
  } else {
    s.re = ro + rd * u.farPlane;
  }
  return s;
}

/// The whole fragment: ray set-up (§3), march (§4), high layer (§6) and combining (§7).
/// `span` is layerSpan(u, in.rd, in.valid): the tile kernel computes it once per packet, for
/// its depth rays and every frame (it does not depend on the jitter).
template <class L, class S = DynamicSwitches>
inline RayOutput<L> shadePixel(const ShaderUniforms& u, const ShaderTextures& tx, const RayInput<L>& in,
                               const LayerSpan<L>& span, const MarchPlan& plan, DeferredLight<L>* deferred) {
  using F = typename L::F;
  using M = typename L::M;
  const Vec3<F> ro = splat3<F>(u.cameraPos);
  const Vec3<F>& rd = in.rd;
  RayOutput<L> out;
  Vec4<F> zero{F(0.f), F(0.f), F(0.f), F(0.f)};
  out.rgba = zero;
  out.volumeAlpha = F(0.f);
  out.firstHit = F(100.f * u.farPlane);
  out.samples = F(0.f);

  Vec3<F> rs = span.rs;
  const Vec3<F>& re = span.re;
  const M live = span.live;
  const bool above = span.above;
  if (none(live)) return out;
  F steps = lerp(F(u.steps), F(u.steps * 0.5f), rd.y);
  F stepSize = distance(re, rs) / steps;
  rs = rs + ((rd * stepSize) * in.jitter) * (3.f * 0.75f);
  F cosAngle = dot(rd, splat3<F>(u.sunDir));

  Vec4<F> high = plan.highLayer ? highClouds<L, S>(u, tx, ro, rd, in.depth, cosAngle, live) : zero;
  Vec4<F> vol =
      raymarch<L, S>(u, tx, rs, rd * stepSize, steps, in.depth, cosAngle, live, out.firstHit, out.samples, plan, deferred);
  auto over = [](const Vec4<F>& top, const Vec4<F>& bottom) {
    F t = 1.f - top.w;
    return Vec4<F>{bottom.x * t + top.x, bottom.y * t + top.y, bottom.z * t + top.z, bottom.w * t + top.w};
  };
  out.rgba = select(live, above ? over(high, vol) : over(vol, high), zero);
  out.volumeAlpha = select(live, vol.w, F(0.f));
  return out;
}

/// shadePixel with the span computed here.
template <class L, class S = DynamicSwitches>
inline RayOutput<L> shadePixel(const ShaderUniforms& u, const ShaderTextures& tx, const RayInput<L>& in,
                               const MarchPlan& plan = {}, DeferredLight<L>* deferred = nullptr) {
  return shadePixel<L, S>(u, tx, in, layerSpan<L, S>(u, in.rd, in.valid), plan, deferred);
}

CLOUDS_KERNEL_END
