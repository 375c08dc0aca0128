// The terrain's Embree scene: building it over the heightfield, packet ray queries,
// shadow rays and ground shading.
//
// Grid geometry (RTC_GEOMETRY_TYPE_GRID) rather than triangles, measured on this project's
// 2-core AVX-512 Xeon with Debian's Embree 3.13.5 (TBB tasking) for a 1024 x 1024 heightmap
// (2.09 M triangles) with both cores free: tests/terrain/bench_test.cpp, 1024 x 576 views in
// 4 x 4-pixel packets, "level" = the demo camera looking along the horizon (58% of the rays
// hit), "down" = from 600 m looking 35 degrees down (98% hit):
//
//                 BVH build   Embree memory    primary rays, packets of 16, Mrays/s
//                 (2 cores)   after (peak)     1 thread level/down   2 threads level/down
//   grid          0.05 s       30 (40) MiB         8.0 / 5.0             14.6 / 9.8
//   triangles     0.38 s      168 (232) MiB        9.7 / 6.0             19.7 / 12.1
//
// Embree memory is what rtcSetDeviceMemoryMonitorFunction reports: buffers plus BVH (the
// grid's 30 MiB include its 12 MiB vertex buffer; the triangles' 168 MiB 12 MiB of vertices
// and 24 MiB of indices); both keep the 4 MiB float height grid besides. Triangles trace
// 20-35% faster, but a grid builds 7.7x faster (0.08 s against 0.72 s with one core) and needs
// 5.5x less memory: its leaves are 3 x 3-quad sub-grids that read the vertex buffer instead
// of storing triangles. Per 1080p plate (2.07 M primary rays) the faster traversal would
// save about 40 ms on two cores, while the triangle build costs 0.33 s more and 190 MiB
// more at its peak, which alone breaks the plate's 200 MiB peak-RSS target
// (bench/README.md). Grids are watertight by construction (neighbouring cells share their
// vertices), so the scene needs no robust mode (tests/terrain: no cracks at vertices, edges
// and diagonals); the default build quality is kept.
//
// Packets are traced with RTC_INTERSECT_CONTEXT_FLAG_COHERENT (Embree's default context
// says incoherent, which traverses lane by lane): the renderer's packets are 4 x 4 pixel
// blocks or 16 neighbours of a row, and shadow packets share the sun's direction. On the
// demo terrain plate (one thread) it cut the ray queries from 0.143 to 0.057 CPU s with the
// same hits (the plates compare equal bit for bit). The numbers below predate it.
//
// Other measurements, same run: two threads scale 1.8-2.0x; packets of 8 trace 7-13% faster
// than packets of 16 on this CPU (and give the same bits), packets of 4 about as fast as 8,
// single rays (rtcIntersect1) 11-18% slower than 16; shading normals cost 12-19% of a
// primary ray (pass null where they are not needed); shadow rays (packets of 16, two threads) run at
// 24 Mrays/s from ground points of the down view. Packets of every width give the bits of
// the single-ray call (tests/terrain), so the renderer's output stays the same for every
// lane width. Procedural 1025^2 heights take 38 ms (two threads).
#include "terrain/terrain.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "clouds/error.h"

namespace clouds {

namespace {

std::atomic<int> gLiveDevices{0};

constexpr float kInf = std::numeric_limits<float>::infinity();

bool finite3(float a, float b, float c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

// ---- packet call per width: RTCRayHit4/8/16 and their intersect/occluded calls -------------------
template <int N>
struct Packet;
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  using Ray = RTCRay4;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect4(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded4(v, s, c, r); }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  using Ray = RTCRay8;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded8(v, s, c, r); }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  using Ray = RTCRay16;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded16(v, s, c, r); }
};

/// The context of a packet query: coherent (rtcInitIntersectContext's default, incoherent,
/// makes Embree traverse a packet lane by lane). The renderer's packets are 4x4 pixel blocks,
/// runs of a row, and shadow rays sharing the sun's direction; the header comment has the gain.
RTCIntersectContext packetContext() {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return ctx;
}

/// Lane k of a packet ray of any width: origin, direction, parameter range [tnear, tfar].
template <class R>
void setLane(R& ray, int k, float ox, float oy, float oz, float dx, float dy, float dz, float tnear, float tfar) {
  ray.org_x[k] = ox, ray.org_y[k] = oy, ray.org_z[k] = oz;
  ray.dir_x[k] = dx, ray.dir_y[k] = dy, ray.dir_z[k] = dz;
  ray.tnear[k] = tnear, ray.tfar[k] = tfar;
  ray.time[k] = 0.f;
  ray.mask[k] = 0xFFFFFFFFu;
  ray.id[k] = unsigned(k);
  ray.flags[k] = 0;
}

/// Adds the CPU time of one query call and its ray count to the terrain's counters.
class TraceTimer {
 public:
  TraceTimer(std::atomic<int64_t>& nanos, std::atomic<int64_t>& rays, int n)
      : nanos_(nanos), t0_(std::chrono::steady_clock::now()) {
    rays.fetch_add(n, std::memory_order_relaxed);
  }
  ~TraceTimer() {
    const auto dt = std::chrono::steady_clock::now() - t0_;
    nanos_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(dt).count(), std::memory_order_relaxed);
  }
  TraceTimer(const TraceTimer&) = delete;
  TraceTimer& operator=(const TraceTimer&) = delete;

 private:
  std::atomic<int64_t>& nanos_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

// ---- the Embree objects --------------------------------------------------------------------------
struct Terrain::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::atomic<int64_t> bytes{0}, peakBytes{0};
  std::mutex errorMutex;   // the callback may run on any of the BVH builder's threads
  std::string firstError;  // from the error callback, during create() only

  Embree() {
    device = rtcNewDevice("verbose=0");
    if (!device) throw Error("terrain: cannot create an Embree device (error " +
                             std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    ++gLiveDevices;
    rtcSetDeviceErrorFunction(device, &Embree::onError, this);
    rtcSetDeviceMemoryMonitorFunction(device, &Embree::onMemory, this);
  }
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    --gLiveDevices;
  }
  Embree(const Embree&) = delete;
  Embree& operator=(const Embree&) = delete;

  static void onError(void* self, RTCError code, const char* what) {
    auto* e = static_cast<Embree*>(self);
    std::lock_guard<std::mutex> lock(e->errorMutex);
    if (e->firstError.empty()) e->firstError = "Embree error " + std::to_string(int(code)) + ": " + (what ? what : "");
  }
  // Called on every allocation (bytes > 0) and free (bytes < 0), from any build thread.
  static bool onMemory(void* self, ssize_t bytes, bool /*post*/) {
    auto* e = static_cast<Embree*>(self);
    const int64_t now = e->bytes.fetch_add(int64_t(bytes)) + int64_t(bytes);
    int64_t peak = e->peakBytes.load();
    while (now > peak && !e->peakBytes.compare_exchange_weak(peak, now)) {
    }
    return true;
  }
  /// p, after check(step); a null p is a failure even without an Embree error code.
  template <class T>
  T* need(T* p, const char* step) {
    check(step);
    if (!p) throw Error(std::string("terrain: ") + step + " failed");
    return p;
  }
  void check(const char* step) {
    std::lock_guard<std::mutex> lock(errorMutex);
    if (!firstError.empty() || rtcGetDeviceError(device) != RTC_ERROR_NONE)
      throw Error(std::string("terrain: ") + step + " failed: " + (firstError.empty() ? "Embree error" : firstError));
  }
};

int Terrain::liveDevices() { return gLiveDevices.load(); }

// ---- construction ---------------------------------------------------------------------------------
GroundShading makeGroundShading(const TerrainParams& params, const Heightfield& hf) {
  const GroundMaterialParams& m = params.material;
  GroundShading g{};
  for (int c = 0; c < 3; ++c) {
    g.grassAlbedo[c] = m.grass_albedo[c];
    g.dirtAlbedo[c] = m.dirt_albedo[c];
    g.rockAlbedo[c] = m.rock_albedo[c];
  }
  // Slopes as n.y = cos(slope): the cover starts 5 degrees below its slope and is complete
  // 5 degrees above it.
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  auto cosDeg = [&](double deg) { return float(std::cos(std::clamp(deg, 0.0, 90.0) * kDeg)); };
  g.dirtCosStart = cosDeg(m.dirt_slope_deg - 5.0);
  g.dirtCosFull = cosDeg(m.dirt_slope_deg + 5.0);
  g.rockCosStart = cosDeg(m.rock_slope_deg - 5.0);
  g.rockCosFull = cosDeg(m.rock_slope_deg + 5.0);
  // Summit rock grows in over 8% of the relief above its threshold.
  const float relief = hf.maxY - hf.minY;
  if (relief > 0 && m.rock_height_fraction < 1.f) {
    g.rockHeightStart = hf.minY + m.rock_height_fraction * relief;
    g.rockHeightInvRange = 1.f / (0.08f * relief);
  } else {
    g.rockHeightStart = kInf;
    g.rockHeightInvRange = 1.f;
  }
  g.variation = m.variation;
  g.invFogDistance = std::isinf(params.fog.distance_m) ? 0.f : 1.f / params.fog.distance_m;
  return g;
}

Terrain::Terrain(Heightfield heights, const GroundShading& shading) : heights_(std::move(heights)), shading_(shading) {}
Terrain::~Terrain() = default;

std::unique_ptr<Terrain> Terrain::create(const TerrainParams& params, const std::filesystem::path& baseDir,
                                         const std::string& keyPath) {
  return create(makeHeightfield(params, baseDir, keyPath), params);
}

std::unique_ptr<Terrain> Terrain::create(Heightfield heights, const TerrainParams& params, const BuildOptions& options) {
  if (heights.nx < 2 || heights.nz < 2 || heights.nx > kMaxHeightfieldSide || heights.nz > kMaxHeightfieldSide ||
      heights.y.size() != size_t(heights.nx) * size_t(heights.nz) || !(heights.dx > 0) || !(heights.dz > 0) ||
      !std::all_of(heights.y.begin(), heights.y.end(), [](float y) { return std::isfinite(y); }))
    throw Error("terrain: invalid heightfield of " + std::to_string(heights.nx) + "x" + std::to_string(heights.nz) +
                " vertices (sides 2 to " + std::to_string(kMaxHeightfieldSide) + ", finite heights)");
  const GroundShading shading = makeGroundShading(params, heights);
  std::unique_ptr<Terrain> t(new Terrain(std::move(heights), shading));
  const Heightfield& hf = t->heights_;
  // Culling box: the bounds grown by a margin far above float rounding of the coordinates,
  // so that mayHit() never rejects a ray Embree would hit.
  const std::array<float, 3> lo = t->boundsMin(), hi = t->boundsMax();
  for (int a = 0; a < 3; ++a) {
    const float margin = 1e-4f + 1e-5f * std::max(std::fabs(lo[a]), std::fabs(hi[a]));
    t->cullLo_[a] = lo[a] - margin;
    t->cullHi_[a] = hi[a] + margin;
  }
  const auto t0 = std::chrono::steady_clock::now();
  t->rtc_ = std::make_unique<Embree>();
  Embree& e = *t->rtc_;

  const size_t nx = size_t(hf.nx), nz = size_t(hf.nz), vertices = nx * nz;
  const RTCGeometryType type =
      options.geometry == Geometry::Grid ? RTC_GEOMETRY_TYPE_GRID : RTC_GEOMETRY_TYPE_TRIANGLE;
  // The geometry is released once attached to the scene (which keeps it), or on any error.
  std::unique_ptr<RTCGeometryTy, void (*)(RTCGeometry)> owned(rtcNewGeometry(e.device, type), &rtcReleaseGeometry);
  RTCGeometry geom = e.need(owned.get(), "creating the geometry");
  auto* v = e.need(static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), vertices)),
                   "allocating the vertex buffer");
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nz), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t j = r.begin(); j != r.end(); ++j) {
      const float z = hf.vertexZ(int(j));
      for (size_t i = 0; i < nx; ++i) {
        float* p = v + 3 * (j * nx + i);
        p[0] = hf.vertexX(int(i)), p[1] = hf.y[j * nx + i], p[2] = z;
      }
    }
  });
  size_t triangles = 2 * (nx - 1) * (nz - 1);
  if (options.geometry == Geometry::Grid) {
    // One grid over the whole vertex buffer (sides <= 16384 < the 32767 a grid allows).
    auto* grid = e.need(static_cast<RTCGrid*>(
                            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), 1)),
                        "allocating the grid buffer");
    grid->startVertexID = 0;
    grid->stride = unsigned(nx);
    grid->width = static_cast<unsigned short>(nx);
    grid->height = static_cast<unsigned short>(nz);
  } else {
    // The same two triangles per cell as the grid: split along (i+1, j)-(i, j+1).
    auto* idx = e.need(static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                      3 * sizeof(unsigned), triangles)),
                       "allocating the index buffer");
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nz - 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t j = r.begin(); j != r.end(); ++j) {
        for (size_t i = 0; i + 1 < nx; ++i) {
          const unsigned v00 = unsigned(j * nx + i), v10 = v00 + 1, v01 = unsigned(v00 + nx), v11 = v01 + 1;
          unsigned* q = idx + 6 * (j * (nx - 1) + i);
          q[0] = v00, q[1] = v10, q[2] = v01;
          q[3] = v11, q[4] = v01, q[5] = v10;
        }
      }
    });
  }
  rtcCommitGeometry(geom);
  e.check("committing the geometry");
  e.scene = e.need(rtcNewScene(e.device), "creating the scene");
  rtcAttachGeometry(e.scene, geom);
  e.check("attaching the geometry");
  rtcCommitScene(e.scene);
  e.check("building the BVH");

  Stats& s = t->stats_;
  s.geometry = options.geometry;
  s.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.embreeBytes = e.bytes.load();
  s.embreePeakBytes = e.peakBytes.load();
  s.heightBytes = int64_t(hf.y.size() * sizeof(float));
  s.vertices = int64_t(vertices);
  s.triangles = int64_t(triangles);
  return t;
}

// ---- ray queries ------------------------------------------------------------------------------------
bool Terrain::mayHit(float ox, float oy, float oz, float dx, float dy, float dz, float maxDistance) const {
  // Slab test against the bounding box, in the ray's own parameter (t in units of |d|).
  const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(len > 0) || !finite3(ox, oy, oz) || !finite3(dx, dy, dz)) return false;
  float t0 = 0.f, t1 = maxDistance / len;
  const float o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz};
  const float* lo = cullLo_;
  const float* hi = cullHi_;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    const float inv = 1.f / d[a];
    float ta = (lo[a] - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

template <int N>
void Terrain::intersectPacket(int n, const float* ox, const float* oy, const float* oz, const float* dx,
                              const float* dy, const float* dz, float* tHit, float* nx, float* ny, float* nz,
                              float maxDistance) const {
  using P = Packet<N>;
  alignas(64) int valid[N];
  alignas(64) typename P::RayHit rh;
  float len[N];
  bool any = false;
  for (int k = 0; k < N; ++k) {
    const bool live = k < n && mayHit(ox[k], oy[k], oz[k], dx[k], dy[k], dz[k], maxDistance);
    len[k] = live ? std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]) : 1.f;
    valid[k] = live ? -1 : 0;
    any |= live;
    if (live) setLane(rh.ray, k, ox[k], oy[k], oz[k], dx[k], dy[k], dz[k], 0.f, maxDistance / len[k]);
    else setLane(rh.ray, k, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f);
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
  }
  if (any) {
    RTCIntersectContext ctx = packetContext();
    P::intersect(valid, rtc_->scene, &ctx, &rh);
  }
  for (int k = 0; k < n; ++k) {
    const bool hit = valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    const float t = rh.ray.tfar[k];
    tHit[k] = hit ? t * len[k] : kInf;
    if (nx || ny || nz) {
      float nrm[3] = {0.f, 1.f, 0.f};
      if (hit) heights_.normalAt(ox[k] + t * dx[k], oz[k] + t * dz[k], nrm);
      if (nx) nx[k] = nrm[0];
      if (ny) ny[k] = nrm[1];
      if (nz) nz[k] = nrm[2];
    }
  }
}

void Terrain::intersect(int n, const float* ox, const float* oy, const float* oz, const float* dx, const float* dy,
                        const float* dz, float* tHit, float* nx, float* ny, float* nz, float maxDistance) const {
  TraceTimer timer(traceNanos_, tracedRays_, n);
  for (int k0 = 0; k0 < n; k0 += kMaxPacket) {
    const int m = std::min(kMaxPacket, n - k0);
    auto off = [&](float* p) { return p ? p + k0 : nullptr; };
    if (m == 1) {
      float nrm[3];
      tHit[k0] = intersect1(ox[k0], oy[k0], oz[k0], dx[k0], dy[k0], dz[k0], nrm, maxDistance);
      if (nx) nx[k0] = nrm[0];
      if (ny) ny[k0] = nrm[1];
      if (nz) nz[k0] = nrm[2];
    } else if (m <= 4) {
      intersectPacket<4>(m, ox + k0, oy + k0, oz + k0, dx + k0, dy + k0, dz + k0, tHit + k0, off(nx), off(ny), off(nz),
                         maxDistance);
    } else if (m <= 8) {
      intersectPacket<8>(m, ox + k0, oy + k0, oz + k0, dx + k0, dy + k0, dz + k0, tHit + k0, off(nx), off(ny), off(nz),
                         maxDistance);
    } else {
      intersectPacket<16>(m, ox + k0, oy + k0, oz + k0, dx + k0, dy + k0, dz + k0, tHit + k0, off(nx), off(ny),
                          off(nz), maxDistance);
    }
  }
}

float Terrain::intersect1(float ox, float oy, float oz, float dx, float dy, float dz, float* normal,
                          float maxDistance) const {
  if (normal) normal[0] = 0.f, normal[1] = 1.f, normal[2] = 0.f;
  if (!mayHit(ox, oy, oz, dx, dy, dz, maxDistance)) return kInf;
  const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
  RTCRayHit rh;
  rh.ray.org_x = ox, rh.ray.org_y = oy, rh.ray.org_z = oz;
  rh.ray.dir_x = dx, rh.ray.dir_y = dy, rh.ray.dir_z = dz;
  rh.ray.tnear = 0.f, rh.ray.tfar = maxDistance / len;
  rh.ray.time = 0.f, rh.ray.mask = 0xFFFFFFFFu, rh.ray.id = 0, rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(rtc_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return kInf;
  const float t = rh.ray.tfar;
  if (normal) heights_.normalAt(ox + t * dx, oz + t * dz, normal);
  return t * len;
}

template <int N>
void Terrain::occludedPacket(int n, const float* ox, const float* oy, const float* oz, const float* dx,
                             const float* dy, const float* dz, bool* occluded, float maxDistance) const {
  using P = Packet<N>;
  alignas(64) int valid[N];
  alignas(64) typename P::Ray ray;
  bool any = false;
  for (int k = 0; k < N; ++k) {
    const bool live = k < n && mayHit(ox[k], oy[k], oz[k], dx[k], dy[k], dz[k], maxDistance);
    valid[k] = live ? -1 : 0;
    any |= live;
    if (live) {
      const float len = std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]);
      setLane(ray, k, ox[k], oy[k], oz[k], dx[k], dy[k], dz[k], 0.f, maxDistance / len);
    } else {
      setLane(ray, k, 0.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f);
    }
  }
  if (any) {
    RTCIntersectContext ctx = packetContext();
    P::occluded(valid, rtc_->scene, &ctx, &ray);
  }
  // Embree marks an occluded ray by setting its tfar to -inf.
  for (int k = 0; k < n; ++k) occluded[k] = valid[k] && ray.tfar[k] == -kInf;
}

void Terrain::occluded(int n, const float* ox, const float* oy, const float* oz, const float* dx, const float* dy,
                       const float* dz, bool* occluded, float maxDistance) const {
  TraceTimer timer(traceNanos_, tracedRays_, n);
  for (int k0 = 0; k0 < n; k0 += kMaxPacket) {
    const int m = std::min(kMaxPacket, n - k0);
    if (m == 1)
      occluded[k0] = occluded1(ox[k0], oy[k0], oz[k0], dx[k0], dy[k0], dz[k0], maxDistance);
    else if (m <= 4)
      occludedPacket<4>(m, ox + k0, oy + k0, oz + k0, dx + k0, dy + k0, dz + k0, occluded + k0, maxDistance);
    else if (m <= 8)
      occludedPacket<8>(m, ox + k0, oy + k0, oz + k0, dx + k0, dy + k0, dz + k0, occluded + k0, maxDistance);
    else
      occludedPacket<16>(m, ox + k0, oy + k0, oz + k0, dx + k0, dy + k0, dz + k0, occluded + k0, maxDistance);
  }
}

bool Terrain::occluded1(float ox, float oy, float oz, float dx, float dy, float dz, float maxDistance) const {
  if (!mayHit(ox, oy, oz, dx, dy, dz, maxDistance)) return false;
  const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
  RTCRay ray;
  ray.org_x = ox, ray.org_y = oy, ray.org_z = oz;
  ray.dir_x = dx, ray.dir_y = dy, ray.dir_z = dz;
  ray.tnear = 0.f, ray.tfar = maxDistance / len;
  ray.time = 0.f, ray.mask = 0xFFFFFFFFu, ray.id = 0, ray.flags = 0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(rtc_->scene, &ctx, &ray);
  return ray.tfar == -kInf;
}

// ---- shading ---------------------------------------------------------------------------------------
float Terrain::shadowBias(const float p[3], float distance) {
  // The hit point carries the rounding of origin + t*d (a few ulp of the larger of |p| and
  // the distance); lifting the shadow ray's origin by a few hundred times that along the
  // normal keeps it clear of its own triangle, and stays far below a grid cell.
  const float scale = std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2]), std::isfinite(distance) ? distance : 0.f});
  return 1e-3f + 2e-5f * scale;
}

void Terrain::shadeGround(int n, const GroundRays& rays, const GroundLight& light, float* r, float* g,
                          float* b) const {
  const float* L = light.sunDirection;
  // Shadow rays only where the sun could light the point (facing it, under some light),
  // packed densely so that the packets of the one occluded() call are full.
  thread_local std::vector<float> scratch;
  thread_local std::vector<int> lane;
  thread_local std::unique_ptr<bool[]> blocked;
  thread_local int blockedSize = 0;
  scratch.resize(size_t(n) * 6);
  lane.resize(size_t(n));
  if (blockedSize < n) blocked = std::make_unique<bool[]>(size_t(blockedSize = n));
  float *sox = scratch.data(), *soy = sox + n, *soz = soy + n, *sdx = soz + n, *sdy = sdx + n, *sdz = sdy + n;
  int lanes = 0;
  for (int i = 0; i < n; ++i) {
    const float nDotL = rays.nx[i] * L[0] + rays.ny[i] * L[1] + rays.nz[i] * L[2];
    lane[i] = -1;
    if (!(nDotL > 0.f && rays.cloudTransmittance[i] > 0.f)) continue;
    const float p[3] = {rays.px[i], rays.py[i], rays.pz[i]};
    const float bias = shadowBias(p, rays.distance[i]);
    sox[lanes] = p[0] + rays.nx[i] * bias;
    soy[lanes] = p[1] + rays.ny[i] * bias;
    soz[lanes] = p[2] + rays.nz[i] * bias;
    sdx[lanes] = L[0], sdy[lanes] = L[1], sdz[lanes] = L[2];
    lane[i] = lanes++;
  }
  if (lanes > 0) occluded(lanes, sox, soy, soz, sdx, sdy, sdz, blocked.get());
  for (int i = 0; i < n; ++i) {
    const float visibility = lane[i] >= 0 && !blocked[lane[i]] ? rays.cloudTransmittance[i] : 0.f;
    const float p[3] = {rays.px[i], rays.py[i], rays.pz[i]};
    const float nrm[3] = {rays.nx[i], rays.ny[i], rays.nz[i]};
    const float sky[3] = {rays.skyR[i], rays.skyG[i], rays.skyB[i]};
    float rgb[3];
    ground::shade(shading_, light, p, nrm, visibility, rays.distance[i], sky, rgb);
    r[i] = rgb[0], g[i] = rgb[1], b[i] = rgb[2];
  }
}

void Terrain::shadeGround1(const float p[3], const float n[3], float distance, float cloudTransmittance,
                           const float skyColor[3], const GroundLight& light, float rgb[3]) const {
  GroundRays rays{&p[0], &p[1], &p[2], &n[0], &n[1], &n[2], &distance, &cloudTransmittance,
                  &skyColor[0], &skyColor[1], &skyColor[2]};
  shadeGround(1, rays, light, &rgb[0], &rgb[1], &rgb[2]);
}

}  // namespace clouds
