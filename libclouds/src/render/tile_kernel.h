// The tile kernel: packets of L::width adjacent pixels of a row, each lane one ray.
//
// Included by one translation unit per instruction set (render/isa_*.cpp), each with its
// own CLOUDS_ISA_NAMESPACE, so the same source is the scalar reference and the SIMD build.
#pragma once
#include <xmmintrin.h>

#include <algorithm>
#include <memory>

#include "kernel/march.h"
#include "render/jitter.h"
#include "render/tile_job.h"

CLOUDS_KERNEL_BEGIN

/// Flush denormals to zero (FTZ + DAZ) while alive, as Direct3D does; restores MXCSR.
class FlushDenormals {
 public:
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushDenormals() { _mm_setcsr(saved_); }
  FlushDenormals(const FlushDenormals&) = delete;
  FlushDenormals& operator=(const FlushDenormals&) = delete;

 private:
  unsigned saved_;
};

/// The tile kernel of switch set S (kernel/switches.h).
template <class L, class S>
void renderTileLanes(const TileJob& job, int x0, int y0, int x1, int y1) {
  using F = typename L::F;
  constexpr int W = L::width;
  static_assert(W <= kMaxPacketRays, "a packet's depth rays must fit the depth function's arrays");
  FlushDenormals ftz;
  const ShaderUniforms& u = *job.uniforms;
  const ShaderTextures& tx = *job.textures;
  const float skyDepth = 100.f * u.farPlane;
  const int jitter = S::jitter(job.jitter);
  alignas(64) float rdx[W], rdy[W], rdz[W], jit[W], uu[W], vv[W], pxf[W], pyf[W];
  alignas(64) float outR[W], outG[W], outB[W], outA[W], outVA[W], outFirst[W], outSamples[W];
  double sum[W][6];
  // SIMD widths defer the light cones into dense batches (kernel/deferred_light.h); the
  // scalar reference keeps the inline loop. Both give the same bits (tests/render/isa_test).
  // (default-initialised: value-initialising would zero its 48 KiB of rows for every 16x16
  // tile. clear() sets the sums; the rows are written before they are read, and the cone
  // light of a lane that marched no cone is loaded with its row but never selected)
  std::unique_ptr<DeferredLight<L>> deferred;
  if constexpr (W > 1) deferred.reset(new DeferredLight<L>);
  float first[W];
  // the frame mean; s / 1 is s, and skipping the division matters at 6 per pixel
  auto mean = [&](double s) { return job.frames == 1 ? float(s) : float(s / job.frames); };

  // Packets are PW x PH blocks of pixels (4x4 for 16 lanes, 8x4 for 32): neighbours in both
  // directions march alike, so fewer lanes idle while the slowest ray of the packet
  // finishes. (32 lanes as 8x4 rather than 4x8: AVX2 plate 2 % faster on Zen 3.)
  constexpr int PW = W >= 32 ? 8 : W >= 4 ? 4 : W, PH = W / PW;
  int px[W], py[W];
  bool live[W];
  // each lane's offset in its packet, for the packet's lane mask: a vector compare of
  // these (written once per tile) rather than a load of 16 flags that scalar stores had
  // just written, which stalled on store-to-load forwarding (0.5 % of the SIMD plate)
  alignas(64) float laneX[W], laneY[W];
  for (int j = 0; j < W; ++j) laneX[j] = float(j % PW), laneY[j] = float(j / PW);
  for (int ys = y0; ys < y1; ys += PH) {
    for (int xs = x0; xs < x1; xs += PW) {
      for (int j = 0; j < W; ++j) {
        const int x = xs + j % PW, y = ys + j / PW;
        live[j] = x < x1 && y < y1;
        // spare lanes repeat a pixel of the packet and are masked off
        px[j] = std::min(x, x1 - 1);
        py[j] = std::min(y, y1 - 1);
      }
      // The per-packet set-up is a sixth of a SIMD plate's time when written lane by lane
      // (a dozen double divisions per ray): this loop is plain SoA arithmetic, which the
      // compiler vectorises at the build's width with the same IEEE operations. (The pixel
      // forms again from j rather than read back from px/py: a vector load of what scalar
      // stores just wrote stalls.)
      if (job.rays) {
        // the caller's rays (or a projection's): read, not formed (a loop of its own, so that
        // the pinhole loop below stays the vectorised one it was)
        for (int j = 0; j < W; ++j) {
          const int x = std::min(xs + j % PW, x1 - 1), y = std::min(ys + j / PW, y1 - 1);
          const float* d = job.rays + (size_t(y) * job.width + x) * 3;
          rdx[j] = d[0], rdy[j] = d[1], rdz[j] = d[2];
          pxf[j] = float(x), pyf[j] = float(y);
          first[j] = skyDepth;
        }
      } else {
        for (int j = 0; j < W; ++j) {
          const int x = std::min(xs + j % PW, x1 - 1), y = std::min(ys + j / PW, y1 - 1);
          Vec3<float> d = cameraDirection(job.camera, (x + 0.5) / job.width, 1.0 - (y + 0.5) / job.height);
          rdx[j] = d.x, rdy[j] = d.y, rdz[j] = d.z;
          pxf[j] = float(x), pyf[j] = float(y);
          first[j] = skyDepth;
        }
      }
      for (int j = 0; j < W; ++j)
        for (double& s : sum[j]) s = 0;
      // the jitter's normalised pixel centres
      const F U = (loadLanes<L>(pxf) + 0.5f) / float(job.width);
      const F V = 1.f - (loadLanes<L>(pyf) + 0.5f) / float(job.height);
      if (jitter == 1) storeLanes(U, uu), storeLanes(V, vv);
      RayInput<L> in;
      in.rd = {loadLanes<L>(rdx), loadLanes<L>(rdy), loadLanes<L>(rdz)};
      in.valid = ((loadLanes<L>(laneX) + float(xs)) < F(float(x1))) & ((loadLanes<L>(laneY) + float(ys)) < F(float(y1)));
      const LayerSpan<L> span = layerSpan<L, S>(u, in.rd, in.valid);
      if (job.depth) {
        // the terrain (one packet), for the lanes whose result can depend on it
        alignas(64) float depth[W];
        alignas(64) float needed[W];
        storeLanes(select(span.live, F(1.f), F(0.f)), needed);
        bool need[W];
        for (int j = 0; j < W; ++j) need[j] = needed[j] != 0.f;
        job.depth(job.depthContext, W, rdx, rdy, rdz, need, depth);
        in.depth = loadLanes<L>(depth);
      } else {
        in.depth = F(skyDepth);
      }
      for (int f = 0; f < job.frames; ++f) {
        const FrameJitter fj = frameJitter(job.seed, f);
        if (jitter == 1) {
          for (int j = 0; j < W; ++j) jit[j] = whiteJitter(uu[j], vv[j], fj.tau);
          in.jitter = loadLanes<L>(jit);
        } else {
          in.jitter = jitter == 2 ? blueJitter<L>(tx.blueNoise, U, V, fj, job.width, job.height) : F(0.f);
        }
        if (deferred) deferred->clear();
        RayOutput<L> out = shadePixel<L, S>(u, tx, in, span, job.plan, deferred.get());
        storeLanes(out.rgba.x, outR);
        storeLanes(out.rgba.y, outG);
        storeLanes(out.rgba.z, outB);
        storeLanes(out.rgba.w, outA);
        storeLanes(out.volumeAlpha, outVA);
        storeLanes(out.firstHit, outFirst);
        storeLanes(out.samples, outSamples);
        for (int j = 0; j < W; ++j) {
          sum[j][0] += outR[j], sum[j][1] += outG[j], sum[j][2] += outB[j], sum[j][3] += outA[j];
          sum[j][4] += outVA[j], sum[j][5] += outSamples[j];
          first[j] = std::min(first[j], outFirst[j]);
        }
      }
      for (int j = 0; j < W; ++j) {
        if (!live[j]) continue;
        const size_t i = size_t(py[j]) * job.width + px[j];
        for (int k = 0; k < 4; ++k) job.rgba[i * 4 + k] = mean(sum[j][k]);
        job.volumeAlpha[i] = mean(sum[j][4]);
        job.samples[i] = mean(sum[j][5]);
        job.cloudDistance[i] = first[j];
      }
    }
  }
}

CLOUDS_KERNEL_END
