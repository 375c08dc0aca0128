// Deferred light cones: the march records its hits, the cones run afterwards in full
// batches, and the colour is replayed in the march's order (an exact reordering).
//
// Why: the light cone (6 density samples) is most of the work, and in the march only the
// lanes that hit a cloud at that step run it, so a wide packet idles most of its lanes.
// Alpha and early termination do not depend on the light, so the march can finish with
// alpha alone; the recorded hits of all lanes are then packed densely into batches of
// L::width, and each lane's colour is accumulated hit by hit with exactly the operations
// and order of the inline loop (res = t * particle + res), so the bits do not change.
//
// The record is one row per march step that hit (the packet's vectors and the hit mask),
// so recording is a few vector stores, packing is a compress store per row, and the
// replay runs over rows with every lane at once: a lane's hits are its rows in order. (A
// record per lane and hit, filled, packed and replayed lane by lane in scalar code, left
// the one-thread AVX-512 plate 3-4 % slower.)
#pragma once
#include "kernel/lighting.h"

CLOUDS_KERNEL_BEGIN

template <class L>
struct DeferredLight {
  static constexpr int W = L::width;
  static constexpr int kRows = 64;  ///< march steps with a hit before a flush (resolve) mid-march
  struct alignas(64) Row {
    /// position, density, the step's opacity, height fraction, 1 - alpha before, hit (1 or 0)
    float x[W], y[W], z[W], d[W], a[W], h[W], t[W], m[W];
  };
  Row rows[kRows];
  /// each row's cone light (x, y, z) and its density evaluations, where the lane marched one
  alignas(64) float direct[kRows][4][W];
  alignas(64) float rgb[3][W];         ///< colour replayed so far
  alignas(64) float lightSamples[W];   ///< density evaluations of the cones, per lane
  alignas(64) float lastDirect[3][W];  ///< light_cutoff: the lane's last marched cone's light
  int rowCount;

  void clear() {
    rowCount = 0;
    for (int j = 0; j < W; ++j) {
      rgb[0][j] = rgb[1][j] = rgb[2][j] = 0.f;
      lightSamples[j] = 0.f;
      lastDirect[0][j] = lastDirect[1][j] = lastDirect[2][j] = 0.f;
    }
  }
  bool full() const { return rowCount == kRows; }

  /// Record this step's hits (lanes of m).
  void record(typename L::M m, const Vec3<typename L::F>& pos, typename L::F d, typename L::F a,
              typename L::F h, typename L::F t) {
    using F = typename L::F;
    Row& r = rows[rowCount++];
    storeLanes(pos.x, r.x), storeLanes(pos.y, r.y), storeLanes(pos.z, r.z);
    storeLanes(d, r.d), storeLanes(a, r.a), storeLanes(h, r.h), storeLanes(t, r.t);
    storeLanes(select(m, F(1.f), F(0.f)), r.m);
  }

  /// Run the cones of every recorded hit in dense batches and replay each lane's colour.
  template <class S = DynamicSwitches>
  void resolve(const ShaderUniforms& u, const ShaderTextures& tx, typename L::F cosAngle, const MarchPlan& plan) {
    using F = typename L::F;
    using M = typename L::M;
    if (rowCount == 0) return;
    // the hits that march a cone: with light_cutoff, those behind nearly opaque cloud reuse
    // the lane's last cone instead (in the replay)
    auto marched = [&](const Row& r) {
      M hit = loadLanes<L>(r.m) > F(0.f);
      return S::lightCutoff(u) ? andNot(hit, loadLanes<L>(r.t) < F(u.lightCutoff)) : hit;
    };
    alignas(64) float lane[W];
    for (int j = 0; j < W; ++j) lane[j] = float(j);
    const F laneIndex = loadLanes<L>(lane);

    if (plan.lightMarch) {
      // the batch being packed: position, density, cos angle and slot (row * W + lane)
      // of each cone; up to 2W - 1 entries before a batch of W runs
      alignas(64) float bx[2 * W], by[2 * W], bz[2 * W], bd[2 * W], bc[2 * W], bs[2 * W];
      alignas(64) float ox[W], oy[W], oz[W], oc[W], bm[W];
      auto run = [&](int n) {
        for (int s = n; s < W; ++s)  // spare lanes repeat the batch's first cone, masked off
          bx[s] = bx[0], by[s] = by[0], bz[s] = bz[0], bd[s] = bd[0], bc[s] = bc[0];
        for (int s = 0; s < W; ++s) bm[s] = s < n ? 1.f : 0.f;
        F count0(0.f);
        Vec3<F> e = lightCone<L, S>(u, tx, Vec3<F>{loadLanes<L>(bx), loadLanes<L>(by), loadLanes<L>(bz)},
                                    loadLanes<L>(bc), loadLanes<L>(bd), 0.f, loadLanes<L>(bm) > F(0.f), count0,
                                    plan.densityBound) *
                    u.sunLightFactor;
        storeLanes(e.x, ox), storeLanes(e.y, oy), storeLanes(e.z, oz), storeLanes(count0, oc);
        for (int s = 0; s < n; ++s) {
          const int slot = int(bs[s]), r = slot / W, j = slot % W;
          direct[r][0][j] = ox[s], direct[r][1][j] = oy[s], direct[r][2][j] = oz[s], direct[r][3][j] = oc[s];
        }
      };
      int n = 0;
      for (int r = 0; r < rowCount; ++r) {
        const Row& row = rows[r];
        const M own = marched(row);
        if (none(own)) continue;
        compressStore(bx + n, own, loadLanes<L>(row.x));
        compressStore(by + n, own, loadLanes<L>(row.y));
        compressStore(bz + n, own, loadLanes<L>(row.z));
        compressStore(bd + n, own, loadLanes<L>(row.d));
        compressStore(bc + n, own, cosAngle);
        n += compressStore(bs + n, own, laneIndex + float(r * W));
        if (n >= W) {
          run(W);
          n -= W;
          for (int s = 0; s < n; ++s)
            bx[s] = bx[W + s], by[s] = by[W + s], bz[s] = bz[W + s], bd[s] = bd[W + s], bc[s] = bc[W + s],
            bs[s] = bs[W + s];
        }
      }
      if (n > 0) run(n);
    }

    // replay, all lanes at once: particle = ((direct + ambient) * a, a); res = t * particle +
    // res, row by row (a lane's hits in its march order)
    Vec3<F> colour{loadLanes<L>(rgb[0]), loadLanes<L>(rgb[1]), loadLanes<L>(rgb[2])};
    Vec3<F> last{loadLanes<L>(lastDirect[0]), loadLanes<L>(lastDirect[1]), loadLanes<L>(lastDirect[2])};
    F samples = loadLanes<L>(lightSamples);
    F* c[3] = {&colour.x, &colour.y, &colour.z};
    F* l[3] = {&last.x, &last.y, &last.z};
    for (int r = 0; r < rowCount; ++r) {
      const Row& row = rows[r];
      const M hit = loadLanes<L>(row.m) > F(0.f);
      const M own = marched(row);
      const F h = loadLanes<L>(row.h), a = loadLanes<L>(row.a), t = loadLanes<L>(row.t);
      for (int k = 0; k < 3; ++k) {
        const float base = (&u.cloudBaseColor.x)[k], top = (&u.cloudTopColor.x)[k];
        const F ambient = lerp(F(base), F(top), h) * u.ambientLightFactor;
        const F dl = !plan.lightMarch ? F(0.f) : select(own, loadLanes<L>(direct[r][k]), *l[k]);
        *l[k] = select(hit, dl, *l[k]);
        *c[k] = select(hit, t * ((dl + ambient) * a) + *c[k], *c[k]);
      }
      if (plan.lightMarch) samples = select(own, samples + loadLanes<L>(direct[r][3]), samples);
    }
    storeLanes(colour.x, rgb[0]), storeLanes(colour.y, rgb[1]), storeLanes(colour.z, rgb[2]);
    storeLanes(last.x, lastDirect[0]), storeLanes(last.y, lastDirect[1]), storeLanes(last.z, lastDirect[2]);
    storeLanes(samples, lightSamples);
    rowCount = 0;
  }
};

CLOUDS_KERNEL_END
