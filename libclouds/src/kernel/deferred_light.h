// Deferred light cones: the march records its hits, the cones run afterwards in full
// batches, and the colour is replayed in the march's order (an exact reordering).
//
// Why: the light cone (6 density samples) is most of the work, and in the march only the
// lanes that hit a cloud at that step run it, so a wide packet idles most of its lanes.
// Alpha and early termination do not depend on the light, so the march can finish with
// alpha alone; the recorded hits of all lanes are then packed densely into batches of
// L::width, and each lane's colour is accumulated hit by hit with exactly the operations
// and order of the inline loop (res = t * particle + res), so the bits do not change.
#pragma once
#include "kernel/lighting.h"

CLOUDS_KERNEL_BEGIN

template <class L>
struct DeferredLight {
  static constexpr int W = L::width;
  static constexpr int kCapacity = 96;  ///< hits per lane before a flush (resolve) mid-march
  struct Hit {
    float x, y, z, d, a, h, t;  ///< position, density, the step's opacity, height fraction, 1 - alpha before
  };
  Hit hits[W][kCapacity];
  int count[W];
  float rgb[W][3];        ///< colour replayed so far
  float lightSamples[W];  ///< density evaluations of the cones, per lane
  float lastDirect[W][3];  ///< light_cutoff: the lane's last marched cone's light

  void clear() {
    for (int j = 0; j < W; ++j) {
      count[j] = 0;
      rgb[j][0] = rgb[j][1] = rgb[j][2] = 0.f;
      lightSamples[j] = 0.f;
      lastDirect[j][0] = lastDirect[j][1] = lastDirect[j][2] = 0.f;
    }
  }
  bool full() const {
    for (int j = 0; j < W; ++j)
      if (count[j] == kCapacity) return true;
    return false;
  }

  /// Record this step's hits (lanes of m).
  void record(typename L::M m, const Vec3<typename L::F>& pos, typename L::F d, typename L::F a,
              typename L::F h, typename L::F t) {
    alignas(64) float px[W], py[W], pz[W], pd[W], pa[W], ph[W], pt[W];
    storeLanes(pos.x, px), storeLanes(pos.y, py), storeLanes(pos.z, pz);
    storeLanes(d, pd), storeLanes(a, pa), storeLanes(h, ph), storeLanes(t, pt);
    // only the set lanes, lowest first (a branch per lane would mispredict)
    for (uint32_t bits = laneBits(m); bits != 0; bits &= bits - 1) {
      const int j = __builtin_ctz(bits);
      hits[j][count[j]++] = {px[j], py[j], pz[j], pd[j], pa[j], ph[j], pt[j]};
    }
  }

  /// Run the cones of every recorded hit in dense batches and replay each lane's colour.
  template <class S = DynamicSwitches>
  void resolve(const ShaderUniforms& u, const ShaderTextures& tx, typename L::F cosAngle, const MarchPlan& plan) {
    using F = typename L::F;
    alignas(64) float cos[W];
    storeLanes(cosAngle, cos);
    // the (lane, hit) pairs in order, and their direct light; with light_cutoff, pairs
    // behind nearly opaque cloud march no cone (they reuse the lane's last, in the replay)
    const float cutoff = u.lightCutoff;
    auto marched = [&](const Hit& hh) { return !(S::lightCutoff(u) && hh.t < cutoff); };
    int total = 0, cones = 0;
    for (int j = 0; j < W; ++j) {
      total += count[j];
      for (int k = 0; k < count[j]; ++k) cones += marched(hits[j][k]);
    }
    if (total == 0) return;
    static thread_local float direct[W * kCapacity][3];
    static thread_local float samplesOf[W * kCapacity];
    if (plan.lightMarch) {
      alignas(64) float bx[W], by[W], bz[W], bd[W], bc[W], bm[W], ox[W], oy[W], oz[W], oc[W];
      int lane = 0, k = 0, pair = 0;  // cursor over the pairs
      int slot[W];                     // the pair of each batch lane
      for (int base = 0; base < cones; base += W) {
        const int n = std::min(W, cones - base);
        for (int s = 0; s < W; ++s) {
          if (s < n) {
            while (k >= count[lane] || !marched(hits[lane][k])) {
              if (k >= count[lane]) ++lane, k = 0;
              else ++k, ++pair;
            }
            const Hit& hh = hits[lane][k];
            bx[s] = hh.x, by[s] = hh.y, bz[s] = hh.z, bd[s] = hh.d, bc[s] = cos[lane], bm[s] = 1.f;
            slot[s] = pair;
            ++k, ++pair;
          } else {  // spare lanes repeat the first pair of the batch, masked off
            bx[s] = bx[0], by[s] = by[0], bz[s] = bz[0], bd[s] = bd[0], bc[s] = bc[0], bm[s] = 0.f;
          }
        }
        F count0(0.f);
        auto m = loadLanes<L>(bm) > F(0.f);
        Vec3<F> e = lightCone<L, S>(u, tx, Vec3<F>{loadLanes<L>(bx), loadLanes<L>(by), loadLanes<L>(bz)},
                                 loadLanes<L>(bc), loadLanes<L>(bd), 0.f, m, count0) *
                    u.sunLightFactor;
        storeLanes(e.x, ox), storeLanes(e.y, oy), storeLanes(e.z, oz), storeLanes(count0, oc);
        for (int s = 0; s < n; ++s) {
          direct[slot[s]][0] = ox[s], direct[slot[s]][1] = oy[s], direct[slot[s]][2] = oz[s];
          samplesOf[slot[s]] = oc[s];
        }
      }
    }
    // replay: particle = ((direct + ambient) * a, a); res = t * particle + res, hit by hit
    int pair = 0;
    for (int j = 0; j < W; ++j) {
      for (int k = 0; k < count[j]; ++k, ++pair) {
        const Hit& hh = hits[j][k];
        const bool own = marched(hh);
        for (int c = 0; c < 3; ++c) {
          const float base = (&u.cloudBaseColor.x)[c], top = (&u.cloudTopColor.x)[c];
          const float ambient = lerp(base, top, hh.h) * u.ambientLightFactor;
          const float dl = !plan.lightMarch ? 0.f : own ? direct[pair][c] : lastDirect[j][c];
          lastDirect[j][c] = dl;
          rgb[j][c] = hh.t * ((dl + ambient) * hh.a) + rgb[j][c];
        }
        if (plan.lightMarch && own) lightSamples[j] += samplesOf[pair];
      }
      count[j] = 0;
    }
  }
};

CLOUDS_KERNEL_END
