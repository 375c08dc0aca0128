// Weather lookup and cloud density (SHADER.md section 4: sampleWeather, density).
//
// GPU Pro 7 ch. II-4 "Real-time volumetric cloudscapes" as the original implements it,
// quirks included (the unclamped 2*type lerp; the caller's stale h after a back-up).
#pragma once
#include "kernel/config.h"
#include "kernel/sampling.h"
#include "kernel/switches.h"
#include "kernel/uniforms.h"

CLOUDS_KERNEL_BEGIN

template <class F>
struct Weather {
  F coverage, type, precip;  ///< r (after - Coverage, saturated), g, b
};

/// saturate((|p - PlanetCenter| - (R + start)) / thickness)
template <class L>
CLOUDS_WIDE_INLINE typename L::F heightFraction(const ShaderUniforms& u, const Vec3<typename L::F>& p) {
  return saturate((distance(p, u.planetCenter) - (u.sphereSize + u.cloudHeightMin)) / u.thickness);
}

/// sampleWeather(p): the weather map at p.xz (coverage wind), r reduced by Coverage.
template <class L>
CLOUDS_WIDE_INLINE Weather<typename L::F> sampleWeather(const ShaderUniforms& u, const ShaderTextures& tx,
                                                        const Vec3<typename L::F>& p) {
  using F = typename L::F;
  F w[3];
  sample2D<L, 3>(tx.weather, (p.x + u.coverageWindOffset.x) * u.weatherScale,
                 (p.z + u.coverageWindOffset.y) * u.weatherScale, w);
  return {saturate(w[0] - u.coverage), w[1], w[2]};
}

/// True on lanes where the coarse grid proves sampleWeather(p).coverage <= 0.1: the grid
/// cell's max byte m bounds the bilinear value (each float op of the filter is monotone and
/// exact at the texels), so saturate(m / 255 - Coverage) bounds W.r, with the same
/// operations; render/plan.cpp evaluates that per cell, and the cell holds the verdict.
/// Why the float filter cannot exceed m (texels are the integers 0..255, lerp is
/// a + (b - a) * t, t in [0, 1]): in the first lerp b - a is exact and rounding is monotone,
/// so the result lies between a and b. In the second, a + fl(b - a) is within half an ulp of b,
/// and the one tie that could round past m = b would need m's last mantissa bit set; an integer
/// of at most 8 bits has it clear. Below m, a half ulp cannot pass the float m. The / 255 and
/// saturate(x - Coverage) that follow are monotone.
template <class L>
CLOUDS_WIDE_INLINE typename L::M surelyEmpty(const ShaderUniforms& u, const ShaderTextures& tx,
                                             const CoverageGridView& g, const Vec3<typename L::F>& p) {
  using F = typename L::F;
  const Texture2DView& t = tx.weather;
  F x = ((p.x + u.coverageWindOffset.x) * u.weatherScale) * float(t.width) - 0.5f;
  F y = ((p.z + u.coverageWindOffset.y) * u.weatherScale) * float(t.height) - 0.5f;
  auto ix0 = wrapIndex(floorL(x), t.width, t.wrap), iy0 = wrapIndex(floorL(y), t.height, t.wrap);
  return gatherU8(g.cells, ((iy0 >> g.shift) << g.rowShift) + (ix0 >> g.shift)) > F(0.f);
}


/// The cloud-type height profile at h: lerp(lerp(low, med, 2*type), high, saturate(2*(type-0.5)))
/// sampled as smoothstep(g.x, g.y, h) - smoothstep(g.z, g.w, h). 2*type is NOT clamped (quirk).
template <class F>
CLOUDS_WIDE_INLINE F cloudTypeGradient(const ShaderUniforms& u, F type, F h) {
  F t1 = type * 2.f;
  F t2 = saturate((type - 0.5f) * 2.f);
  auto grad = [&](float lo, float me, float hi) { return lerp(lerp(F(lo), F(me), t1), F(hi), t2); };
  F gx = grad(u.gradientLow.x, u.gradientMed.x, u.gradientHigh.x);
  F gy = grad(u.gradientLow.y, u.gradientMed.y, u.gradientHigh.y);
  F gz = grad(u.gradientLow.z, u.gradientMed.z, u.gradientHigh.z);
  F gw = grad(u.gradientLow.w, u.gradientMed.w, u.gradientHigh.w);
  return smoothstep(gx, gy, h) - smoothstep(gz, gw, h);
}

/// Bounds of the shape term's factors for DensityBound (render/plan.cpp): a trilinear sample
/// of bytes is in [0, 1] (each lerp stays within its two operands up to a rounding, three
/// levels deep), and powInRange(1.2 - h, 0.1) for h in [0, 1] is at most 1.2^0.1 = 1.01840
/// (tests/model/density_bound_test.cpp checks both, the pow at every float argument).
inline constexpr float kShapeSampleMax = 1.0001f;
inline constexpr float kHeightPowMax = 1.0185f;

/// The shape term's range for these uniforms (DensityBound), with the same float operations
/// as cloudDensity; disabled where the zero test would not hold: the debug paths replace the
/// shape term or the erosion, and remap needs LowFreqMax - LowFreqMin > 0 to be monotone.
inline DensityBound densityBound(const ShaderUniforms& u) {
  DensityBound b;
  const float lo = u.lowFreqMin, hi = u.lowFreqMax;
  if (u.debugNoLowFreq || u.debugNoHighFreq || !(hi - lo > 0.f)) return b;
  b.low = remap(0.f, lo, hi, 0.f, 1.f);
  b.high = remap(kShapeSampleMax * kHeightPowMax, lo, hi, 0.f, 1.f);
  b.enabled = std::isfinite(b.low) && std::isfinite(b.high);
  return b;
}

/// The largest shape term times the cloud-type gradient can give (DensityBound): the
/// bound's high end for a gradient >= 0, its low end for a negative one.
template <class F>
CLOUDS_WIDE_INLINE F shapeTermMost(const DensityBound& bound, F gradient) {
  return select(gradient >= F(0.f), gradient * bound.high, gradient * bound.low);
}

/// density(p, h, W, lod, detail) for the active lanes `m` (inactive lanes compute junk).
/// With `bound` enabled, a call whose every active lane is proven +0 returns before
/// sampling the shape (most of the march's samples lie above the height that the coverage
/// allows or outside the cloud type's profile).
template <class L, class S = DynamicSwitches>
inline typename L::F cloudDensity(const ShaderUniforms& u, const ShaderTextures& tx,
                                  const Vec3<typename L::F>& p, typename L::F h,
                                  const Weather<typename L::F>& W, float lod, bool detail,
                                  typename L::M m, const DensityBound& bound) {
  using F = typename L::F;
  // Neither the cloud-type profile nor the coverage's height limit depends on the shape.
  const F gradient = cloudTypeGradient(u, W.type, h);
  const F heightLimit = saturate(h / W.coverage);
  if (bound.enabled) {
    // The shape term s lies in [low, high] (DensityBound), so s * gradient is at most
    // shapeTermMost (a float product is monotone in each factor). Where that is <= the height
    // limit q, remap(s * gradient, q, 1, 0, 1) is <= 0, -inf or NaN (q = 1), which saturate
    // makes +0: s is +0 * Coverage = +0, no lane erodes, and the function's last line
    // returns what this one does.
    if (none(m & (shapeTermMost(bound, gradient) > heightLimit))) return maxL(F(0.f) * u.sampleMultiplier, 0.f);
  }
  // shear: the wind offset grows with height
  Vec3<F> q = p + u.windOffset;
  q = q + (u.windDirection * h) * 700.f;
  F s;
  if (S::debugNoLowFreq(u)) {
    s = F(remap(0.7f, u.lowFreqMin, u.lowFreqMax, 0.f, 1.f));
  } else {
    const int level = mipLevel(tx.shape, lod);
    F shape = sample3D<L>(tx.shape, level, q * u.scale);
    // h = saturate(...) is in [0, 1] (never NaN), so 1.2 - h is in [0.2, 1.2]: powL's value
    s = remap(shape * powInRange(1.2f - h, 0.1f), u.lowFreqMin, u.lowFreqMax, 0.f, 1.f);
  }
  s = s * gradient;
  // coverage: remap by height over coverage, then scale by coverage (GPU Pro 7)
  s = saturate(remap(s, heightLimit, 1.f, 0.f, 1.f)) * W.coverage;

  if (S::debugNoHighFreq(u)) {
    s = remap(s, 0.2f, 1.f, 0.f, 1.f);
  } else if (detail) {
    auto erode = m & (s > F(0.f));
    if (any(erode)) {
      if (!S::debugNoCurl(u)) {
        F c[3];
        sample2D<L, 3>(tx.curl, p.x * u.curlDistortScale, p.z * u.curlDistortScale, c);
        // (c.r, c.b, c.g) * h * CurlDistortAmount, in the shader's order of operations
        Vec3<F> cv{c[0] * 2.f - 1.f, c[2] * 2.f - 1.f, c[1] * 2.f - 1.f};
        q = q + (cv * h) * u.curlDistortAmount;
      }
      const int level = mipLevel(tx.detail, lod);
      F n = sample3D<L>(tx.detail, level, q * u.detailScale);
      F mod = lerp(1.f - n, n, saturate(h * 10.f));
      s = select(erode, remap(s, mod * u.highFreqModifier, 1.f, 0.f, 1.f), s);
    }
  }
  return maxL(s * u.sampleMultiplier, 0.f);
}

CLOUDS_KERNEL_END
