// The query kernels: density, weather, segments and radiance over batches of points or
// rays, one lane per element (clouds/query.h).
//
// Included by one translation unit per instruction set (render/isa_*.cpp), like the tile
// kernel, and written once over the lane type: the shader's own functions (kernel/density.h,
// kernel/march.h) answer, so every width gives the scalar reference's bits. A packet's
// inputs are copied into aligned lane arrays; the lanes past the batch's end repeat its
// last element and are masked off (their results are never stored), so an element's
// result does not depend on its neighbours or on where a batch is split.
#pragma once
#include <algorithm>
#include <cstddef>

#include "kernel/march.h"
#include "query/query_job.h"
#include "render/tile_kernel.h"

CLOUDS_KERNEL_BEGIN

/// Lane arrays of one packet: elements [k0, k0 + W) of a batch ending at `end`.
template <int W>
struct QueryPacket {
  size_t k0, end;
  int count;  ///< live lanes
  /// in[k0 + j] for the live lanes, the last element for the others.
  void load(const float* in, float* lanes) const {
    for (int j = 0; j < W; ++j) lanes[j] = in[std::min(k0 + size_t(j), end - 1)];
  }
  void store(const float* lanes, float* out, size_t stride = 1, size_t offset = 0) const {
    if (out)
      for (int j = 0; j < count; ++j) out[(k0 + size_t(j)) * stride + offset] = lanes[j];
  }
  template <class L>
  typename L::M valid() const {
    alignas(64) float v[W];
    for (int j = 0; j < W; ++j) v[j] = float(j);
    return loadLanes<L>(v) < typename L::F(float(count));
  }
};

/// Calls body(packet) for each packet of [begin, end).
template <int W, class Body>
inline void forEachPacket(size_t begin, size_t end, Body&& body) {
  for (size_t k0 = begin; k0 < end; k0 += W) body(QueryPacket<W>{k0, end, int(std::min<size_t>(W, end - k0))});
}

/// Loads three input arrays as a varying point.
template <class L>
inline Vec3<typename L::F> loadPoint(const QueryPacket<L::width>& k, const float* x, const float* y, const float* z) {
  alignas(64) float a[L::width], b[L::width], c[L::width];
  k.load(x, a), k.load(y, b), k.load(z, c);
  return {loadLanes<L>(a), loadLanes<L>(b), loadLanes<L>(c)};
}

/// The opening every point query shares: denormals flushed for the batch (as the tile kernel
/// flushes them for a tile: the same bits at every width), then body(k, u, tx, p) for each
/// packet k with its point p loaded from in[0], in[1], in[2].
template <class L, class Body>
inline void forEachPointPacket(const QueryJob& job, size_t begin, size_t end, Body&& body) {
  FlushDenormals ftz;
  const ShaderUniforms& u = *job.uniforms;
  const ShaderTextures& tx = *job.textures;
  forEachPacket<L::width>(begin, end, [&](const QueryPacket<L::width>& k) {
    body(k, u, tx, loadPoint<L>(k, job.in[0], job.in[1], job.in[2]));
  });
}

template <class L>
inline void storeOut(const QueryPacket<L::width>& k, typename L::F v, float* out, size_t stride = 1, size_t offset = 0) {
  if (!out) return;
  alignas(64) float a[L::width];
  storeLanes(v, a);
  k.store(a, out, stride, offset);
}

/// The shader's density at points: density(p, heightFraction(p), sampleWeather(p), lod 0,
/// detail), exactly the call the march makes at a sample (before its saturate).
template <class L>
void densityLanes(const QueryJob& job, size_t begin, size_t end) {
  using F = typename L::F;
  forEachPointPacket<L>(job, begin, end, [&](const QueryPacket<L::width>& k, const ShaderUniforms& u,
                                             const ShaderTextures& tx, const Vec3<F>& p) {
    const F h = heightFraction<L>(u, p);
    const Weather<F> w = sampleWeather<L>(u, tx, p);
    storeOut<L>(k, cloudDensity<L>(u, tx, p, h, w, 0.f, job.detail != 0, k.template valid<L>(), job.plan.densityBound),
                job.out[0]);
  });
}

/// sampleWeather and heightFraction at points.
template <class L>
void weatherLanes(const QueryJob& job, size_t begin, size_t end) {
  using F = typename L::F;
  forEachPointPacket<L>(job, begin, end, [&](const QueryPacket<L::width>& k, const ShaderUniforms& u,
                                             const ShaderTextures& tx, const Vec3<F>& p) {
    const Weather<F> w = sampleWeather<L>(u, tx, p);
    storeOut<L>(k, w.coverage, job.out[0]);
    storeOut<L>(k, w.type, job.out[1]);
    storeOut<L>(k, w.precip, job.out[2]);
    storeOut<L>(k, heightFraction<L>(u, p), job.out[3]);
  });
}

/// Segments by the primary march's rules: raymarch() from the start with the step count of
/// the segment's direction, lerp(steps, steps / 2, dir.y), over its length, alpha only (the
/// plan's light march off: alpha never depends on the light). A zero-length segment
/// transmits everything.
template <class L>
void marchSegmentLanes(const QueryJob& job, size_t begin, size_t end) {
  using F = typename L::F;
  MarchPlan plan = job.plan;
  plan.lightMarch = 0;
  forEachPointPacket<L>(job, begin, end, [&](const QueryPacket<L::width>& k, const ShaderUniforms& u,
                                             const ShaderTextures& tx, const Vec3<F>& a) {
    const Vec3<F> b = loadPoint<L>(k, job.in[3], job.in[4], job.in[5]);
    const Vec3<F> d = b - a;
    const F len = length(d);
    const auto live = k.template valid<L>() & (len > F(0.f));
    const F safe = select(live, len, F(1.f));
    const Vec3<F> rd{d.x / safe, d.y / safe, d.z / safe};
    const F steps = lerp(F(u.steps), F(u.steps * 0.5f), rd.y);
    const F stepSize = len / steps;
    F firstHit(0.f), samples(0.f);
    const Vec4<F> res = raymarch<L>(u, tx, a, rd * stepSize, steps, F(INFINITY), F(0.f), live, firstHit, samples, plan);
    const F t = select(live, 1.f - res.w, F(1.f));
    storeOut<L>(k, t, job.out[0]);
    // -ln T from the kernels' log2 (ln 2 = 0.6931472), as 0 - x: xsimd negates by flipping the
    // sign bit on SSE and AVX but as 0 - x on AVX-512, so -(+0) would be -0 on one and +0 on
    // the other where T = 1; 0 - x is +0 on every width (docs/SIMD.md)
    storeOut<L>(k, select(live, F(0.f) - log2L(t) * 0.693147180559945309f, F(0.f)), job.out[1]);
    storeOut<L>(k, select(live, samples, F(0.f)), job.out[2]);
  });
}

/// Segments by the convergent integration: `steps` midpoint samples of the march's sample
/// density d = saturate(density(...)) with extinction sigma = d * sigmaPerDensity per metre,
/// tau = sum(d) * sigmaPerDensity * length / steps (the sum compensated, Kahan), T = exp(-tau).
/// Samples whose coverage is 0 are exactly 0 and are not evaluated.
template <class L>
void convergedSegmentLanes(const QueryJob& job, size_t begin, size_t end) {
  using F = typename L::F;
  using M = typename L::M;
  const int n = job.steps;
  forEachPointPacket<L>(job, begin, end, [&](const QueryPacket<L::width>& k, const ShaderUniforms& u,
                                             const ShaderTextures& tx, const Vec3<F>& a) {
    const Vec3<F> b = loadPoint<L>(k, job.in[3], job.in[4], job.in[5]);
    const Vec3<F> d = b - a;
    const F len = length(d);
    const M live = k.template valid<L>();
    F sum(0.f), carry(0.f), samples(0.f);
    for (int s = 0; s < n; ++s) {
      const Vec3<F> q = a + d * ((float(s) + 0.5f) / float(n));
      const Weather<F> w = sampleWeather<L>(u, tx, q);
      const M m = live & (w.coverage > F(0.f));
      if (none(m)) continue;
      const F h = heightFraction<L>(u, q);
      const F x = select(m, saturate(cloudDensity<L>(u, tx, q, h, w, 0.f, true, m, job.plan.densityBound)), F(0.f));
      samples = samples + select(m, F(1.f), F(0.f));
      const F y = x - carry, t = sum + y;
      carry = (t - sum) - y;
      sum = t;
    }
    const F tau = sum * u.sigmaPerDensity * (len / float(n));
    storeOut<L>(k, expL(-tau), job.out[0]);
    storeOut<L>(k, tau, job.out[1]);
    storeOut<L>(k, samples, job.out[2]);
  });
}

/// The radiance of rays: what the tile kernel (render/tile_kernel.h) computes for a pixel
/// with this direction, jitter and depth: shadePixel per frame, the frames summed in double
/// in frame order and their mean rounded once, the first-hit distance their minimum. The
/// uniforms' camera position is the rays' origin.
template <class L, class S>
void radianceLanes(const QueryJob& job, size_t begin, size_t end) {
  using F = typename L::F;
  constexpr int W = L::width;
  FlushDenormals ftz;
  const ShaderUniforms& u = *job.uniforms;
  const ShaderTextures& tx = *job.textures;
  const float skyDepth = 100.f * u.farPlane;
  // (on the stack: a query allocates nothing; the scalar reference keeps the inline loop,
  // as the tile kernel does)
  DeferredLight<L> deferredStorage;
  DeferredLight<L>* deferred = W > 1 ? &deferredStorage : nullptr;
  auto mean = [&](double s) { return job.frames == 1 ? float(s) : float(s / job.frames); };
  forEachPacket<W>(begin, end, [&](const QueryPacket<W>& k) {
    RayInput<L> in;
    in.rd = loadPoint<L>(k, job.in[0], job.in[1], job.in[2]);
    in.valid = k.template valid<L>();
    if (job.in[4]) {
      alignas(64) float depth[W];
      k.load(job.in[4], depth);
      in.depth = loadLanes<L>(depth);
    } else {
      in.depth = F(skyDepth);
    }
    const LayerSpan<L> span = layerSpan<L, S>(u, in.rd, in.valid);
    double sum[W][6] = {};
    float first[W];
    for (int j = 0; j < W; ++j) first[j] = skyDepth;
    alignas(64) float o[7][W];
    for (int f = 0; f < job.frames; ++f) {
      if (job.in[3]) {
        alignas(64) float jit[W];
        k.load(job.in[3] + size_t(f) * job.n, jit);
        in.jitter = loadLanes<L>(jit);
      } else {
        in.jitter = F(0.f);
      }
      if (deferred) deferred->clear();
      const RayOutput<L> out = shadePixel<L, S>(u, tx, in, span, job.plan, deferred);
      storeLanes(out.rgba.x, o[0]), storeLanes(out.rgba.y, o[1]), storeLanes(out.rgba.z, o[2]);
      storeLanes(out.rgba.w, o[3]), storeLanes(out.volumeAlpha, o[4]), storeLanes(out.samples, o[5]);
      storeLanes(out.firstHit, o[6]);
      for (int j = 0; j < W; ++j) {
        for (int c = 0; c < 6; ++c) sum[j][c] += o[c][j];
        first[j] = std::min(first[j], o[6][j]);
      }
    }
    for (int j = 0; j < k.count; ++j) {
      const size_t i = k.k0 + size_t(j);
      if (job.out[0])
        for (int c = 0; c < 4; ++c) job.out[0][i * 4 + c] = mean(sum[j][c]);
      if (job.out[1]) job.out[1][i] = mean(sum[j][4]);
      if (job.out[2]) job.out[2][i] = first[j];
      if (job.out[3]) job.out[3][i] = mean(sum[j][5]);
    }
  });
}

/// The query kernels of lane type L.
template <class L>
QueryKernels queryKernelsOf() {
  return {&densityLanes<L>, &weatherLanes<L>, &marchSegmentLanes<L>, &convergedSegmentLanes<L>,
          &radianceLanes<L, DynamicSwitches>};
}

CLOUDS_KERNEL_END
