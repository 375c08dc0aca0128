// Light: Beer, powder, Henyey-Greenstein and the cone light march (SHADER.md section 5).
//
// GPU Pro 7 ch. II-4 as the original implements it; HG keeps its "* pi/4" constant and
// its NaN at g = +-1 (max() then picks the other lobe, as on a GPU).
#pragma once
#include "kernel/config.h"
#include "kernel/density.h"

CLOUDS_KERNEL_BEGIN

template <class F>
CLOUDS_WIDE_INLINE F beer(const ShaderUniforms& u, F x) {
  F d = -x * u.density;
  return gmax(expL(d), expL(d * 0.5f) * 0.7f);
}

/// Henyey-Greenstein with the original's constant: (1-g^2)/(1+g^2-2gc)^1.5 / 4 * 3.1415.
template <class F>
CLOUDS_WIDE_INLINE F henyeyGreenstein(F c, float g) {
  float g2 = g * g;
  return (1.f - g2) / powL(1.f + g2 - 2.f * g * c, 1.5f) / 4.f * 3.1415f;
}

template <class F>
CLOUDS_WIDE_INLINE F powder(F x, F c) {
  F p = 1.f - expL(x * -2.f);
  return lerp(F(1.f), p, saturate(c * -0.5f + 0.5f));
}

/// The same lobe in the form that stays finite for |g| < 1 (convergent mode): (1-g)(1+g) /
/// ((1-g)^2 + 2g(1-c))^1.5, with the original's constant.
template <class F>
CLOUDS_WIDE_INLINE F henyeyGreensteinStable(F c, float g) {
  return ((1.f - g) * (1.f + g)) / powL(F((1.f - g) * (1.f - g)) + (2.f * g) * (1.f - c), 1.5f) / 4.f * 3.1415f;
}

/// max of the two lobes, in the mode's form.
template <class S = DynamicSwitches, class F>
CLOUDS_WIDE_INLINE F phaseMax(const ShaderUniforms& u, F c) {
  if (S::convergent(u)) return gmax(henyeyGreensteinStable(c, u.gForward), henyeyGreensteinStable(c, u.gBackward));
  return gmax(henyeyGreenstein(c, u.gForward), henyeyGreenstein(c, u.gBackward));
}

template <class S = DynamicSwitches, class F>
CLOUDS_WIDE_INLINE F lightEnergy(const ShaderUniforms& u, F x, F c, F d) {
  F bp = 2.f * beer(u, x) * powder(d, c);
  F hg = phaseMax<S>(u, c) * 0.07f + 0.8f;
  return bp * hg;
}

/// The original's sin hash h(n) = 2 frac(sin(n) 43758.5453123) - 1, sin in double.
inline float hashSin(float n) {
  float s = float(std::sin(double(n)));
  float v = s * 43758.5453123f;
  return (v - std::floor(v)) * 2.f - 1.f;
}

/// normalize(hash3(p)) per lane (random_unit_sphere cone offsets).
template <class F>
CLOUDS_WIDE_INLINE Vec3<F> hashUnitVector(const Vec3<F>& p) {
  Vec3<F> v{mapLanes(p.x, hashSin), mapLanes(p.y, hashSin), mapLanes(p.z, hashSin)};
  F len = sqrtL(dot(v, v));
  return {v.x / len, v.y / len, v.z / len};
}

/// rain(W) = W.b + 1
template <class F>
CLOUDS_WIDE_INLINE F rain(const Weather<F>& W) { return W.precip + 1.f; }

/// lightCone(p, L, c, d, lod): sun energy reaching p, times SunColor. `count` gathers
/// the density evaluations of the active lanes m.
template <class L, class S = DynamicSwitches>
inline Vec3<typename L::F> lightCone(const ShaderUniforms& u, const ShaderTextures& tx,
                                     Vec3<typename L::F> p, typename L::F cosAngle,
                                     typename L::F d, float lod, typename L::M m,
                                     typename L::F& count, const DensityBound& bound) {
  using F = typename L::F;
  static constexpr Vec3<float> K[5] = {
      {-0.6f, -0.8f, -0.2f}, {1.f, -0.3f, 0.f}, {-0.7f, 0.f, 0.7f}, {-0.2f, 0.6f, -0.8f}, {0.4f, 0.3f, 0.9f}};
  const Vec3<float> Ls = u.sunDir;
  F acc(0.f);
  for (int k = 0; k < 5; ++k) {
    p = p + Ls * u.lightStepLength;
    Vec3<F> dir = S::randomUnitSphere(u) ? hashUnitVector(p) : splat3<F>(K[k]);
    Vec3<F> o = ((dir * u.lightStepLength) * u.lightConeRadius) * float(k + 1);
    Vec3<F> x = p + o;
    F h = heightFraction<L>(u, x);
    Weather<F> W = sampleWeather<L>(u, tx, x);
    acc = acc + cloudDensity<L, S>(u, tx, x, h, W, lod + float(k) * 0.5f, true, m, bound) * rain(W);
  }
  if (S::slowLighting(u)) {
    p = p + Ls * (24.f * u.lightStepLength);
    Weather<F> W = sampleWeather<L>(u, tx, p);
    F h = heightFraction<L>(u, p);
    acc = acc + cloudDensity<L, S>(u, tx, p, h, W, lod, true, m, bound) * 2.f;
    count = count + select(m, F(6.f), F(0.f));
    for (int j = 0; j < 23; ++j) {
      p = p + Ls * (4.25f * u.lightStepLength);
      W = sampleWeather<L>(u, tx, p);
      auto live = m & (W.coverage > F(0.05f));
      if (any(live)) {
        h = heightFraction<L>(u, p);
        acc = acc + select(live, cloudDensity<L, S>(u, tx, p, h, W, lod, true, live, bound), F(0.f));
        count = count + select(live, F(1.f), F(0.f));
      }
    }
  } else {
    p = p + Ls * (32.f * u.lightStepLength);
    Weather<F> W = sampleWeather<L>(u, tx, p);
    F h = heightFraction<L>(u, p);
    acc = acc + (cloudDensity<L, S>(u, tx, p, h, W, lod + 2.f, false, m, bound) * rain(W)) * 3.f;
    count = count + select(m, F(6.f), F(0.f));
  }
  F e = lightEnergy<S>(u, acc, cosAngle, d);
  return Vec3<F>{e * u.sunColor.x, e * u.sunColor.y, e * u.sunColor.z};
}

CLOUDS_KERNEL_END
