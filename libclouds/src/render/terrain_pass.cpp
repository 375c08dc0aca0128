// The terrain's part of a plate (render/terrain_pass.h).
#include "render/terrain_pass.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "kernel/density.h"
#include "kernel/geometry.h"
#include "render/isa.h"
#include "render/sky.h"
#include "render/sun_segment.h"
#include "render/tile_kernel.h"
#include "terrain/heightfield.h"
#include "terrain/terrain.h"

namespace clouds {

namespace {

using L = kernel::ScalarLanes;

constexpr int kShadowMapSize = 256;

/// Whether every ray of the camera passes over the terrain: no ray of the frustum points
/// down, and the shallowest is steeper than the cull's largest bound. Exact as a bound:
/// over the image plane d = forward + u right + v up (|u| <= tan * aspect, |v| <= tan),
/// d.y is linear (its interval is exact) and |d.xz| convex (largest at a corner).
bool frustumPassesOver(const CameraFrame& f, const HorizonCull& cull) {
  const double a = f.tanHalfFov * f.aspect, b = f.tanHalfFov;
  const double yMin = f.forward[1] - a * std::fabs(f.right[1]) - b * std::fabs(f.up[1]);
  if (!(yMin > 0)) return false;
  double hMax = 0;
  for (double su : {-a, a})
    for (double sv : {-b, b}) {
      const double x = f.forward[0] + su * f.right[0] + sv * f.up[0], z = f.forward[2] + su * f.right[2] + sv * f.up[2];
      hMax = std::max(hMax, std::sqrt(x * x + z * z));
    }
  if (!(hMax > 0)) return false;  // straight up: the cull makes no claim either
  // the rays are rounded to float afterwards: a margin far above that
  const double bound = double(cull.largestBound());
  return yMin / hMax > bound + 1e-4 * std::fabs(bound) + 1e-6;
}

}  // namespace

TerrainPass::TerrainPass(const Scene& scene, const kernel::ShaderUniforms& u, const kernel::ShaderTextures& tx,
                         Isa isa, PlateCache* cache)
    : u_(u), skyDepth_(100.f * u.farPlane) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::CachedTerrain* cached = &acquireTerrain(cache ? *cache : own_, scene, reused_);
  const float eye[3] = {u.cameraPos.x, u.cameraPos.y, u.cameraPos.z};
  cull_ = HorizonCull(cached->heightfield(), eye);
  // A terrain no ray of the view can reach (the camera looks over it) costs its heights and
  // nothing more: no Embree device or BVH, no shadow map; every ray sees the sky.
  if (!frustumPassesOver(makeCameraFrame(scene.camera, scene.width, scene.height), cull_))
    terrain_ = &cached->embree();
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!terrain_) return;
  traceBase_ = terrain_->traceStats();
  // ---- cloud-shadow map over the terrain's footprint ------------------------------------
  const auto lo = terrain_->boundsMin(), hi = terrain_->boundsMax();
  const int n = kShadowMapSize;
  shadow_.size = n;
  shadow_.x0 = lo[0];
  shadow_.z0 = lo[2];
  shadow_.dx = (hi[0] - lo[0]) / float(n - 1);
  shadow_.dz = (hi[2] - lo[2]) / float(n - 1);
  shadow_.transmittance.assign(size_t(n) * n, 1.f);
  if (!sunShadowsAtAll(u)) return;  // no sun through the layer (the ground is unlit by it anyway)
  const ShadowFunction kernel = selectShadowFunction(isa);
  // One row of the map per task: the segments in double (scalar), the density samples in
  // the ISA's lanes (render/shadow_kernel.h); the arrays are padded to whole packets.
  constexpr int kPad = 16;
  const int padded = (n + kPad - 1) / kPad * kPad;
  tbb::parallel_for(0, n, [&](int j) {
    kernel::FlushDenormals ftz;
    struct alignas(64) Row {
      float px[kShadowMapSize + kPad], py[kShadowMapSize + kPad], pz[kShadowMapSize + kPad];
      float enter[kShadowMapSize + kPad], step[kShadowMapSize + kPad], out[kShadowMapSize + kPad];
    };
    auto row = std::make_unique<Row>();
    for (int i = 0; i < padded; ++i) {
      const float x = shadow_.x0 + float(std::min(i, n - 1)) * shadow_.dx, z = shadow_.z0 + float(j) * shadow_.dz;
      const double p[3] = {x, terrain_->heightAt(x, z), z};
      row->px[i] = float(p[0]), row->py[i] = float(p[1]), row->pz[i] = float(p[2]);
      row->enter[i] = 0.f, row->step[i] = 0.f;
      if (i < n) sunSegment(u, p, row->enter[i], row->step[i]);  // (0, 0 where the layer is not above)
    }
    kernel(ShadowJob{&u, &tx, padded, row->px, row->py, row->pz, row->enter, row->step, row->out});
    std::copy(row->out, row->out + n, shadow_.transmittance.begin() + size_t(j) * n);
  });
}

TerrainPass::~TerrainPass() = default;

Terrain::TraceStats TerrainPass::traceStats() const {
  if (!terrain_) return {};
  const Terrain::TraceStats now = terrain_->traceStats();
  return {now.seconds - traceBase_.seconds, now.rays - traceBase_.rays};
}

float TerrainPass::cloudShadow(float x, float z) const {
  const int n = shadow_.size;
  if (n < 2) return 1.f;  // (no map: the terrain is out of view)
  const float fx = std::clamp((x - shadow_.x0) / shadow_.dx, 0.f, float(n - 1));
  const float fz = std::clamp((z - shadow_.z0) / shadow_.dz, 0.f, float(n - 1));
  const int i = std::min(int(fx), n - 2), j = std::min(int(fz), n - 2);
  const float tx = fx - float(i), tz = fz - float(j);
  auto at = [&](int a, int b) { return shadow_.transmittance[size_t(b) * n + a]; };
  const float r0 = at(i, j) + (at(i + 1, j) - at(i, j)) * tx, r1 = at(i, j + 1) + (at(i + 1, j + 1) - at(i, j + 1)) * tx;
  return r0 + (r1 - r0) * tz;
}

void TerrainPass::traceDepth(const void* selfPtr, int n, const float* dx, const float* dy, const float* dz,
                             const bool* needed, float* depth) {
  const auto& self = *static_cast<const TerrainPass*>(selfPtr);
  std::fill(depth, depth + n, self.skyDepth_);
  if (!self.terrain_) return;
  const kernel::Vec3<float> o = self.u_.cameraPos;
  // a whole packet at once: Terrain::intersect splits it into Embree's 16-ray packets
  constexpr int P = kMaxPacketRays;
  float ox[P], oy[P], oz[P], lx[P], ly[P], lz[P], t[P];
  int lane[P];
  int live = 0;  // the needed rays that may hit, packed (the rest pass over the horizon: sky)
  for (int k = 0; k < n; ++k) {
    if (!needed[k] || self.cull_.surelyMisses(dx[k], dy[k], dz[k])) continue;
    ox[live] = o.x, oy[live] = o.y, oz[live] = o.z;
    lx[live] = dx[k], ly[live] = dy[k], lz[live] = dz[k];
    lane[live++] = k;
  }
  if (live == 0) return;
  self.terrain_->intersect(live, ox, oy, oz, lx, ly, lz, t, nullptr, nullptr, nullptr);
  for (int k = 0; k < live; ++k)
    if (std::isfinite(t[k])) depth[lane[k]] = t[k];
}

void TerrainPass::compose(const Scene& scene, Plate& plate) const {
  const int w = plate.width, h = plate.height;
  const size_t npx = size_t(w) * h;
  plate.beauty.resize(npx * 4);  // (no-ops where the renderer allocated them while the tiles ran)
  plate.depth.resize(npx);
  plate.cloudShadow.resize(npx);
  const CameraFrame cam = makeCameraFrame(scene.camera, w, h);
  GroundLight light{};
  const kernel::ShaderUniforms& u = u_;
  light.sunDirection[0] = u.sunDir.x, light.sunDirection[1] = u.sunDir.y, light.sunDirection[2] = u.sunDir.z;
  // Sky fill: the sky's light on a horizontal surface, scaled with the scene's ambient
  // factor (relative to the demo's 0.3)
  const SkyBackdrop sky(scene);
  const float ambientScale = u.ambientLightFactor / 0.3f;
  for (int c = 0; c < 3; ++c) {
    light.sunColor[c] = (&u.sunColor.x)[c] * u.sunLightFactor;
    light.ambientColor[c] = sky.fill()[size_t(c)] * ambientScale;
  }
  const bool transparent = scene.background.kind == BackgroundKind::None;
  // Whole rows per query call: the terrain splits them into packets itself. Only the rays
  // that may hit are traced (the horizon cull), and only the hits are shaded, all packed
  // densely (so are the shadow rays of a row: Terrain::shadeGround).
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    // per pixel of the row: the background colour (sky, then ground where hit), the hit
    // distance (0: a miss) and the cloud shadow; packed: the rays traced, then the hits
    std::vector<float> scratch(size_t(w) * 26);
    std::vector<int> which(static_cast<size_t>(w));
    float* f = scratch.data();
    auto next = [&] { return std::exchange(f, f + w); };
    float *bgR = next(), *bgG = next(), *bgB = next(), *dist = next(), *shadow = next();
    float *ox = next(), *oy = next(), *oz = next(), *dx = next(), *dy = next(), *dz = next(), *t = next();
    float *nx = next(), *ny = next(), *nz = next(), *hx = next(), *hy = next(), *hz = next(), *hd = next();
    float *tr = next(), *sr = next(), *sg = next(), *sb = next(), *r = next(), *g = next(), *b = next();
    for (int y = rows.begin(); y != rows.end(); ++y) {
      int live = 0;
      for (int k = 0; k < w; ++k) {
        kernel::Vec3<float> d = kernel::cameraDirection(cam, (k + 0.5) / w, 1.0 - (y + 0.5) / h);
        // behind a hit: the haze it fades into; where nothing is hit, the sky with the sun
        const kernel::Vec3<float> c = sky.haze(d);
        bgR[k] = c.x, bgG[k] = c.y, bgB[k] = c.z;
        dist[k] = 0.f;
        if (!terrain_ || cull_.surelyMisses(d.x, d.y, d.z)) continue;
        ox[live] = u.cameraPos.x, oy[live] = u.cameraPos.y, oz[live] = u.cameraPos.z;
        dx[live] = d.x, dy[live] = d.y, dz[live] = d.z;
        which[size_t(live++)] = k;
      }
      if (live > 0) terrain_->intersect(live, ox, oy, oz, dx, dy, dz, t, nx, ny, nz);
      int hits = 0;  // the hits, packed over the traced rays (which[] too)
      for (int k = 0; k < live; ++k) {
        if (!std::isfinite(t[k])) continue;
        const int i = which[size_t(k)];
        which[size_t(hits)] = i;
        dist[i] = hd[hits] = t[k];
        nx[hits] = nx[k], ny[hits] = ny[k], nz[hits] = nz[k];
        hx[hits] = ox[k] + dx[k] * t[k], hy[hits] = oy[k] + dy[k] * t[k], hz[hits] = oz[k] + dz[k] * t[k];
        shadow[i] = tr[hits] = cloudShadow(hx[hits], hz[hits]);
        sr[hits] = bgR[i], sg[hits] = bgG[i], sb[hits] = bgB[i];
        ++hits;
      }
      if (hits > 0) {
        Terrain::GroundRays rays{hx, hy, hz, nx, ny, nz, hd, tr, sr, sg, sb};
        terrain_->shadeGround(hits, rays, light, r, g, b);
      }
      for (int k = 0; k < hits; ++k) {
        const int i = which[size_t(k)];
        bgR[i] = r[k], bgG[i] = g[k], bgB[i] = b[k];  // the ground replaces the sky
      }
      for (int k = 0; k < w; ++k) {
        const size_t i = size_t(y) * w + k;
        const bool hit = dist[k] > 0.f;
        float* cloud = &plate.rgba[i * 4];
        // hold the plate out where the terrain is nearer than the first cloud sample
        if (hit && dist[k] < plate.cloudDistance[i]) cloud[0] = cloud[1] = cloud[2] = cloud[3] = 0.f;
        float bg[3] = {bgR[k], bgG[k], bgB[k]};
        if (!hit && scene.background.kind == BackgroundKind::Color) {
          for (int c = 0; c < 3; ++c) bg[c] = scene.background.color[c];
        } else if (!hit && transparent) {
          bg[0] = bg[1] = bg[2] = 0.f;
        } else if (!hit && sky.analytic()) {  // the sky itself: with the sun's disc
          const kernel::Vec3<float> c = sky.color(kernel::cameraDirection(cam, (k + 0.5) / w, 1.0 - (y + 0.5) / h));
          bg[0] = c.x, bg[1] = c.y, bg[2] = c.z;
        }
        float* out = &plate.beauty[i * 4];
        for (int c = 0; c < 3; ++c) out[c] = bg[c] * (1.f - cloud[3]) + cloud[c];
        out[3] = (transparent && !hit) ? cloud[3] : 1.f;
        plate.depth[i] = hit ? dist[k] : skyDepth_;
        plate.cloudShadow[i] = hit ? shadow[k] : 1.f;
      }
    }
  });
}

}  // namespace clouds
