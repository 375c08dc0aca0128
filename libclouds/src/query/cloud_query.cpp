// Prepared queries of the cloud field (clouds/query.h): argument checks, the batch split
// over oneTBB, and the kernels of the chosen ISA (query/query_kernel.h).
#include "clouds/query.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <vector>

#include "clouds/error.h"
#include "kernel/uniforms.h"
#include "query/query_job.h"
#include "render/camera.h"
#include "render/isa.h"
#include "render/jitter.h"
#include "render/plan.h"
#include "render/sun_segment.h"
#include "render/texture_views.h"
#include "render/tile_kernel.h"

namespace clouds {

struct CloudQuery::Impl {
  Scene scene;
  std::shared_ptr<const TextureSet> textures;
  PaddedTextures padded;
  kernel::ShaderTextures tx;
  kernel::ShaderUniforms u;
  std::vector<uint8_t> gridStorage;
  kernel::MarchPlan plan;
  QueryKernels kernels;
  ShadowFunction shadow;
  Isa isa;
  CameraFrame camera;
  int imageWidth, imageHeight;  ///< the cloud image
  int jitter;                   ///< 0 off, 1 white, 2 blue (TileJob::jitter)

  QueryJob job() const {
    QueryJob j{};
    j.uniforms = &u;
    j.textures = &tx;
    j.plan = plan;
    return j;
  }
};

namespace {

/// Elements per task of a parallel batch: large enough that a task's set-up is nothing
/// against its work (a density sample is ~50 ns), small enough to balance a few thousand.
constexpr size_t kChunk = 256;

/// Runs fn over [0, n) in chunks on the caller's arena (each element's result is its own,
/// so the split changes no bit).
template <class Fn>
void runBatch(size_t n, Fn&& fn) {
  if (n == 0) return;
  if (n <= kChunk) return fn(size_t(0), n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, (n + kChunk - 1) / kChunk, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t c = r.begin(); c != r.end(); ++c) fn(c * kChunk, std::min(n, (c + 1) * kChunk));
  });
}

[[noreturn]] void bad(const std::string& what, const std::string& why) {
  throw Error("CloudQuery::" + what + ": " + why);
}

void checkSize(const std::string& what, const char* name, size_t size, size_t n, bool optional = false) {
  if (optional && size == 0) return;
  if (size != n)
    bad(what, std::string(name) + " has " + std::to_string(size) + " elements, expected " + std::to_string(n) +
                  (optional ? " (or none)" : ""));
}

void checkFinite(const std::string& what, const char* name, std::span<const float> v) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) bad(what, std::string(name) + "[" + std::to_string(i) + "] is not finite (" + std::to_string(v[i]) + ")");
}

size_t checkPoints(const std::string& what, const QueryPoints& p) {
  const size_t n = p.x.size();
  checkSize(what, "y", p.y.size(), n);
  checkSize(what, "z", p.z.size(), n);
  checkFinite(what, "x", p.x), checkFinite(what, "y", p.y), checkFinite(what, "z", p.z);
  return n;
}

float* ptr(std::span<float> s) { return s.empty() ? nullptr : s.data(); }

}  // namespace

CloudQuery::CloudQuery(const Scene& scene, std::shared_ptr<const TextureSet> textures, const QueryOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!textures) throw Error("CloudQuery: no texture set");
  validateScene(scene);
  Impl& m = *impl_;
  m.scene = scene;
  m.textures = std::move(textures);
  m.u = kernel::computeUniforms(scene);
  m.tx = makeShaderTextures(*m.textures, m.padded);
  m.plan = makeMarchPlan(m.u, *m.textures, m.gridStorage);
  m.kernels = selectQueryKernels(options.isa);
  m.shadow = selectShadowFunction(options.isa);
  m.isa = resolveIsa(options.isa);
  const int ds = scene.clouds.downsample;
  m.imageWidth = std::max(1, scene.width / ds), m.imageHeight = std::max(1, scene.height / ds);
  m.camera = makeCameraFrame(scene.camera, scene.width, scene.height);
  const CloudParams& c = scene.clouds;
  m.jitter = c.jitter == Jitter::Off ? 0 : (c.jitter == Jitter::White ? 1 : 2);
}

CloudQuery::~CloudQuery() = default;

const Scene& CloudQuery::scene() const { return impl_->scene; }
const char* CloudQuery::isa() const { return isaName(impl_->isa); }
int CloudQuery::frames() const { return impl_->scene.clouds.temporal ? impl_->scene.clouds.frames : 1; }

void CloudQuery::density(const QueryPoints& p, std::span<float> out, DensityDetail detail) const {
  const size_t n = checkPoints("density", p);
  checkSize("density", "out", out.size(), n);
  QueryJob j = impl_->job();
  j.in[0] = p.x.data(), j.in[1] = p.y.data(), j.in[2] = p.z.data();
  j.out[0] = out.data();
  j.detail = detail == DensityDetail::Full;
  j.n = n;
  const QueryFunction fn = impl_->kernels.density;
  runBatch(n, [&](size_t b, size_t e) { fn(j, b, e); });
}

void CloudQuery::weather(const QueryPoints& p, const WeatherOutput& out) const {
  const size_t n = checkPoints("weather", p);
  checkSize("weather", "coverage", out.coverage.size(), n, true);
  checkSize("weather", "type", out.type.size(), n, true);
  checkSize("weather", "precipitation", out.precipitation.size(), n, true);
  checkSize("weather", "heightFraction", out.heightFraction.size(), n, true);
  QueryJob j = impl_->job();
  j.in[0] = p.x.data(), j.in[1] = p.y.data(), j.in[2] = p.z.data();
  j.out[0] = ptr(out.coverage), j.out[1] = ptr(out.type), j.out[2] = ptr(out.precipitation);
  j.out[3] = ptr(out.heightFraction);
  j.n = n;
  const QueryFunction fn = impl_->kernels.weather;
  runBatch(n, [&](size_t b, size_t e) { fn(j, b, e); });
}

void CloudQuery::transmittance(const QuerySegments& s, const SegmentOutput& out, SegmentRule rule, int steps) const {
  const std::string what = "transmittance";
  const size_t n = s.x0.size();
  checkSize(what, "y0", s.y0.size(), n), checkSize(what, "z0", s.z0.size(), n);
  checkSize(what, "x1", s.x1.size(), n), checkSize(what, "y1", s.y1.size(), n), checkSize(what, "z1", s.z1.size(), n);
  checkFinite(what, "x0", s.x0), checkFinite(what, "y0", s.y0), checkFinite(what, "z0", s.z0);
  checkFinite(what, "x1", s.x1), checkFinite(what, "y1", s.y1), checkFinite(what, "z1", s.z1);
  checkSize(what, "transmittance", out.transmittance.size(), n, true);
  checkSize(what, "opticalDepth", out.opticalDepth.size(), n, true);
  checkSize(what, "samples", out.samples.size(), n, true);
  if (rule == SegmentRule::Converged && (steps < 1 || steps > 1000000))
    bad(what, "steps " + std::to_string(steps) + " is outside 1..1000000");
  QueryJob j = impl_->job();
  j.in[0] = s.x0.data(), j.in[1] = s.y0.data(), j.in[2] = s.z0.data();
  j.in[3] = s.x1.data(), j.in[4] = s.y1.data(), j.in[5] = s.z1.data();
  j.out[0] = ptr(out.transmittance), j.out[1] = ptr(out.opticalDepth), j.out[2] = ptr(out.samples);
  j.steps = steps;
  j.n = n;
  const QueryFunction fn = rule == SegmentRule::March ? impl_->kernels.marchSegments : impl_->kernels.convergedSegments;
  runBatch(n, [&](size_t b, size_t e) { fn(j, b, e); });
}

void CloudQuery::sunTransmittance(const QueryPoints& p, std::span<float> out) const {
  const size_t n = checkPoints("sunTransmittance", p);
  checkSize("sunTransmittance", "out", out.size(), n);
  const Impl& m = *impl_;
  if (!sunShadowsAtAll(m.u)) {
    std::fill(out.begin(), out.end(), 1.f);
    return;
  }
  // The terrain pass's rule exactly: the segment in double per point (render/sun_segment.h),
  // then the cloud-shadow kernel over packets padded to 16 (ShadowJob's arrays).
  constexpr size_t kBlock = 64;
  runBatch(n, [&](size_t b, size_t e) {
    for (size_t k0 = b; k0 < e; k0 += kBlock) {
      alignas(64) float px[kBlock], py[kBlock], pz[kBlock], enter[kBlock], step[kBlock], t[kBlock];
      const size_t count = std::min(kBlock, e - k0);
      kernel::FlushDenormals ftz;  // (before the segments, as the terrain pass's rows)
      for (size_t i = 0; i < kBlock; ++i) {
        const size_t k = k0 + std::min(i, count - 1);
        px[i] = p.x[k], py[i] = p.y[k], pz[i] = p.z[k];
        const double q[3] = {p.x[k], p.y[k], p.z[k]};
        sunSegment(m.u, q, enter[i], step[i]);
      }
      m.shadow(ShadowJob{&m.u, &m.tx, int32_t((count + 15) / 16 * 16), px, py, pz, enter, step, t});
      std::copy(t, t + count, out.begin() + ptrdiff_t(k0));
    }
  });
}

void CloudQuery::radiance(const QueryRays& r, const RadianceOutput& out) const {
  const std::string what = "radiance";
  const size_t n = r.dx.size();
  checkSize(what, "dy", r.dy.size(), n), checkSize(what, "dz", r.dz.size(), n);
  checkFinite(what, "dx", r.dx), checkFinite(what, "dy", r.dy), checkFinite(what, "dz", r.dz);
  for (size_t i = 0; i < n; ++i) {
    const double len = std::sqrt(double(r.dx[i]) * r.dx[i] + double(r.dy[i]) * r.dy[i] + double(r.dz[i]) * r.dz[i]);
    if (!(std::fabs(len - 1.0) <= 1e-3))
      bad(what, "direction " + std::to_string(i) + " is not a unit vector (length " + std::to_string(len) + ")");
  }
  if (r.frames < 1 || r.frames > 1024) bad(what, "frames " + std::to_string(r.frames) + " is outside 1..1024");
  checkSize(what, "jitter", r.jitter.size(), n * size_t(r.frames), true);
  checkFinite(what, "jitter", r.jitter);
  checkSize(what, "depth", r.depth.size(), n, true);
  for (size_t i = 0; i < r.depth.size(); ++i)
    if (!(r.depth[i] >= 0.f)) bad(what, "depth[" + std::to_string(i) + "] is negative or NaN");
  if (r.origin)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(r.origin[c])) bad(what, "origin[" + std::to_string(c) + "] is not finite");
  checkSize(what, "rgba", out.rgba.size(), 4 * n, true);
  checkSize(what, "volumeAlpha", out.volumeAlpha.size(), n, true);
  checkSize(what, "cloudDistance", out.cloudDistance.size(), n, true);
  checkSize(what, "samples", out.samples.size(), n, true);
  // the rays' origin is the shader's camera (its uniforms are a small copy)
  kernel::ShaderUniforms u = impl_->u;
  if (r.origin) u.cameraPos = {r.origin[0], r.origin[1], r.origin[2]};
  QueryJob j = impl_->job();
  j.uniforms = &u;
  j.in[0] = r.dx.data(), j.in[1] = r.dy.data(), j.in[2] = r.dz.data();
  j.in[3] = r.jitter.empty() ? nullptr : r.jitter.data();
  j.in[4] = r.depth.empty() ? nullptr : r.depth.data();
  j.out[0] = ptr(out.rgba), j.out[1] = ptr(out.volumeAlpha), j.out[2] = ptr(out.cloudDistance);
  j.out[3] = ptr(out.samples);
  j.frames = r.frames;
  j.n = n;
  const QueryFunction fn = impl_->kernels.radiance;
  runBatch(n, [&](size_t b, size_t e) { fn(j, b, e); });
}

void CloudQuery::cameraRays(std::span<const int> px, std::span<const int> py, std::span<float> dx, std::span<float> dy,
                            std::span<float> dz, std::span<float> jitter) const {
  const std::string what = "cameraRays";
  const Impl& m = *impl_;
  const size_t n = px.size();
  const int frames = this->frames();
  checkSize(what, "py", py.size(), n);
  checkSize(what, "dx", dx.size(), n), checkSize(what, "dy", dy.size(), n), checkSize(what, "dz", dz.size(), n);
  checkSize(what, "jitter", jitter.size(), n * size_t(frames), m.jitter == 0);
  for (size_t i = 0; i < n; ++i)
    if (px[i] < 0 || px[i] >= m.imageWidth || py[i] < 0 || py[i] >= m.imageHeight)
      bad(what, "pixel " + std::to_string(i) + " (" + std::to_string(px[i]) + ", " + std::to_string(py[i]) +
                    ") is outside the " + std::to_string(m.imageWidth) + "x" + std::to_string(m.imageHeight) +
                    " cloud image");
  using L = kernel::ScalarLanes;
  const int w = m.imageWidth, h = m.imageHeight;
  for (size_t i = 0; i < n; ++i) {
    // the tile kernel's own expressions (render/tile_kernel.h)
    const kernel::Vec3<float> d = kernel::cameraDirection(m.camera, (px[i] + 0.5) / w, 1.0 - (py[i] + 0.5) / h);
    dx[i] = d.x, dy[i] = d.y, dz[i] = d.z;
    if (jitter.empty()) continue;
    const float U = (float(px[i]) + 0.5f) / float(w), V = 1.f - (float(py[i]) + 0.5f) / float(h);
    for (int f = 0; f < frames; ++f) {
      const FrameJitter fj = kernel::frameJitter(m.scene.clouds.seed, f);
      float& j = jitter[size_t(f) * n + i];
      if (m.jitter == 1) j = kernel::whiteJitter(U, V, fj.tau);
      else if (m.jitter == 2) j = kernel::blueJitter<L>(m.tx.blueNoise, U, V, fj, w, h);
      else j = 0.f;
    }
  }
}

}  // namespace clouds
