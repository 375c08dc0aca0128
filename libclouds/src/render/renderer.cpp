// The plate renderer: tiles over oneTBB, frames accumulated per pixel, bilinear upscale.
//
// Determinism: every pixel is a pure function of (scene, textures, seed, frame, pixel);
// tiles only partition the work, and each pixel's frames are summed in frame order in
// double, so the plate has the same bits for any thread count or tile size.
#include "clouds/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#include <xmmintrin.h>
#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <cmath>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "kernel/gpu_math.h"
#include "kernel/switches.h"
#include "kernel/uniforms.h"
#include "render/huge_pages.h"
#include "render/isa.h"
#include "render/plan.h"
#include "render/terrain_pass.h"
#include "render/texture_views.h"

namespace clouds {

namespace {

/// The cloud image at (floor(w/ds), floor(h/ds)) before upscaling, uninitialised: the tile
/// kernel writes every element, and zero-filling (and first-touching) tens of MiB on one
/// thread was a third of a 16-thread render.
struct CloudImage {
  int width = 0, height = 0;
  HugeFloatBuffer rgba, volumeAlpha, cloudDistance, samples;
  CloudImage(int w, int h)
      : width(w), height(h), rgba(size_t(w) * h * 4), volumeAlpha(size_t(w) * h), cloudDistance(size_t(w) * h),
        samples(size_t(w) * h) {}
};

/// out[x] = value(x) for x in [0, n), the 16-byte-aligned middle by streaming stores: the
/// plate's layers are written once and not read back by the render, so fetching each line
/// before writing it (read-for-ownership) is wasted bandwidth. Ends with a fence, so the row
/// is in memory for whoever reads it next.
template <class Fn>
void streamRow(float* out, int n, Fn&& value) {
  int x = 0;
  for (; x < n && (reinterpret_cast<uintptr_t>(out + x) & 15) != 0; ++x) out[x] = value(x);
  for (; x + 4 <= n; x += 4) _mm_stream_ps(out + x, _mm_setr_ps(value(x), value(x + 1), value(x + 2), value(x + 3)));
  for (; x < n; ++x) out[x] = value(x);
  _mm_sfence();
}

/// Bilinear upscale with clamp-to-edge (the GPU sampling the low-resolution target), rows
/// in parallel (each output pixel is a pure function of the source). The channel count is a
/// template parameter so that the compiler vectorises a pixel's channels (the same float
/// operations lane by lane: the same bits).
template <int ch>
void upscaleBilinear(const HugeFloatBuffer& src, int sw, int sh, std::vector<float>& dst, int dw, int dh) {
  dst.resize(size_t(dw) * dh * ch);
  if (sw == dw && sh == dh) {  // same size: an exact copy (the float texel-centre maths need not round back)
    tbb::parallel_for(0, dh, [&](int y) {
      std::copy(&src[size_t(y) * sw * ch], &src[size_t(y) * sw * ch] + size_t(sw) * ch, &dst[size_t(y) * dw * ch]);
    });
    return;
  }
  // The columns' taps and weights are the same for every row: computed once (the same
  // float operations as per pixel, so the same bits).
  struct Tap {
    int x0, x1;
    float t;
  };
  std::vector<Tap> taps(static_cast<size_t>(dw));
  for (int x = 0; x < dw; ++x) {
    float fx = (float(x) + 0.5f) / float(dw) * float(sw) - 0.5f;
    int ix = int(std::floor(fx));
    taps[size_t(x)] = {std::clamp(ix, 0, sw - 1) * ch, std::clamp(ix + 1, 0, sw - 1) * ch, fx - float(ix)};
  }
  tbb::parallel_for(0, dh, [&](int y) {
    float fy = (float(y) + 0.5f) / float(dh) * float(sh) - 0.5f;
    int iy = int(std::floor(fy));
    float ty = fy - float(iy);
    // (__restrict: the output row never overlaps the source, which lets the compiler keep
    // a pixel's channels in one vector)
    const float* __restrict r0 = &src[size_t(std::clamp(iy, 0, sh - 1)) * sw * ch];
    const float* __restrict r1 = &src[size_t(std::clamp(iy + 1, 0, sh - 1)) * sw * ch];
    const Tap* __restrict tap = taps.data();
    float* __restrict out = &dst[size_t(y) * dw * ch];
    if constexpr (ch == 4) {
      // an RGBA pixel is one SSE2 vector (every x86-64 CPU has it; the rows are 16-byte
      // aligned), lerp's operations, stored streaming as in streamRow
      using V = xsimd::batch<float, xsimd::sse2>;
      for (int x = 0; x < dw; ++x) {
        const Tap& k = tap[x];
        const V t(k.t);
        const V a0 = V::load_unaligned(r0 + k.x0), a1 = V::load_unaligned(r0 + k.x1);
        const V b0 = V::load_unaligned(r1 + k.x0), b1 = V::load_unaligned(r1 + k.x1);
        const V a = a0 + (a1 - a0) * t, b = b0 + (b1 - b0) * t;
        _mm_stream_ps(out + x * ch, (a + (b - a) * V(ty)));
      }
      _mm_sfence();
    } else {
      static_assert(ch == 1, "RGBA or one channel");
      streamRow(out, dw, [&](int x) {
        const Tap& k = tap[x];
        const float a = kernel::lerp(r0[k.x0], r0[k.x1], k.t), b = kernel::lerp(r1[k.x0], r1[k.x1], k.t);
        return kernel::lerp(a, b, ty);
      });
    }
  });
}

/// Nearest upscale, for AOVs where interpolation means nothing (distances, counts).
void upscaleNearest(const HugeFloatBuffer& src, int sw, int sh, std::vector<float>& dst, int dw, int dh) {
  dst.resize(size_t(dw) * dh);
  std::vector<int> column(static_cast<size_t>(dw));
  for (int x = 0; x < dw; ++x) column[size_t(x)] = std::min(sw - 1, int(int64_t(x) * sw / dw));
  tbb::parallel_for(0, dh, [&](int y) {
    const float* row = &src[size_t(std::min(sh - 1, int(int64_t(y) * sh / dh))) * sw];
    streamRow(&dst[size_t(y) * dw], dw, [&](int x) { return row[column[size_t(x)]]; });
  });
}

/// The tiles, costliest first by a cheap estimate: rays near the horizontal cross the
/// most layer (their march is longest, SHADER.md 4: steps = lerp(steps, steps/2, rd.y)),
/// so tiles are ordered by |rd.y| of their centre ray, ties by index.
std::vector<int> tileOrder(const CameraFrame& camera, int width, int height, int tile, int tilesX, int tilesY) {
  std::vector<std::pair<float, int>> keyed(size_t(tilesX) * tilesY);
  for (int t = 0; t < tilesX * tilesY; ++t) {
    const int x0 = (t % tilesX) * tile, y0 = (t / tilesX) * tile;
    const double cx = 0.5 * (x0 + std::min(x0 + tile, width)), cy = 0.5 * (y0 + std::min(y0 + tile, height));
    keyed[size_t(t)] = {std::fabs(kernel::cameraDirection(camera, cx / width, 1.0 - cy / height).y), t};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(keyed.size());
  for (size_t k = 0; k < keyed.size(); ++k) order[k] = keyed[k].second;
  return order;
}

}  // namespace

Plate renderPlate(const Scene& scene, const TextureSet& textures, const RenderOptions& options) {
  Plate plate;
  renderPlate(scene, textures, plate, options);
  return plate;
}

void renderPlate(const Scene& scene, const TextureSet& textures, Plate& plate, const RenderOptions& options) {
  validateScene(scene);
  const auto t0 = std::chrono::steady_clock::now();
  const kernel::ShaderUniforms u = kernel::computeUniforms(scene);
  const TileKernels kernels = selectTileKernels(options.isa);
  // every parallel part of the render runs in this arena: --threads bounds them all
  std::optional<tbb::task_arena> arena;
  if (options.threads > 0) arena.emplace(options.threads);
  auto inArena = [&](auto&& fn) {
    if (arena) arena->execute(fn);
    else fn();
  };
  PaddedTextures padded;
  kernel::ShaderTextures tx;
  inArena([&] { tx = makeShaderTextures(textures, padded); });
  const int ds = scene.clouds.downsample;
  // (released once upscaled, below)
  auto image = std::make_unique<CloudImage>(std::max(1, scene.width / ds), std::max(1, scene.height / ds));
  CloudImage& img = *image;
  double densityTotal = 0;
  const size_t n = size_t(img.width) * img.height;
  const CloudParams& c = scene.clouds;
  std::vector<uint8_t> gridStorage;
  // a terrain (and its Embree device) exists only when the scene has one; it is built in
  // the render's arena (below), so that --threads bounds its BVH build and shadow map too
  std::unique_ptr<TerrainPass> terrain;
  kernel::MarchPlan plan;
  inArena([&] { plan = makeMarchPlan(u, textures, gridStorage); });
  TileJob job{&u, &tx, plan, makeCameraFrame(scene.camera, scene.width, scene.height), img.width, img.height,
              c.temporal ? c.frames : 1, c.seed, c.jitter == Jitter::Off ? 0 : (c.jitter == Jitter::White ? 1 : 2),
              nullptr, nullptr,
              img.rgba.data(), img.volumeAlpha.data(), img.cloudDistance.data(), img.samples.data()};

  // the compile-time variant where the plate's switches allow it (kernel/switches.h)
  const bool fixed = options.fixedSwitches && kernel::OriginalSwitches::matches(u, job.jitter);
  const TileFunction renderTile = fixed ? kernels.original : kernels.general;

  const int tile = std::max(1, options.tileSize);
  const int tilesX = (img.width + tile - 1) / tile, tilesY = (img.height + tile - 1) / tile;
  const int tiles = tilesX * tilesY;
  std::atomic<int> done{0};
  std::mutex progressMutex;
  plate.width = scene.width;
  plate.height = scene.height;
  plate.timings = {};
  if (!scene.terrain) {  // (a reused plate may hold an earlier terrain plate's layers)
    plate.beauty.clear();
    plate.depth.clear();
    plate.cloudShadow.clear();
  }
  plate.kernel = std::string(isaName(resolveIsa(options.isa))) + (fixed ? ", original switches" : ", general");
  const size_t full = size_t(scene.width) * scene.height;
  RenderTimings& timings = plate.timings;
  auto since = [](std::chrono::steady_clock::time_point& t) {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  };
  timings.setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto work = [&] {
    auto t = std::chrono::steady_clock::now();
    if (scene.terrain) {
      terrain = std::make_unique<TerrainPass>(scene, u, tx, options.isa);
      job.depth = &TerrainPass::traceDepth;
      job.depthContext = terrain.get();
      timings.terrainBuild = terrain->buildSeconds();
      timings.cloudShadowMap = since(t) - timings.terrainBuild;
    }
    // the plate's (zero-filled) vectors are allocated by other tasks while the tiles render
    // (those of a reused plate of this size are kept as they are)
    tbb::task_group allocate;
    allocate.run([&] { resizeOnHugePages(plate.rgba, full * 4); });
    allocate.run([&] { resizeOnHugePages(plate.volumeAlpha, full); });
    allocate.run([&] { resizeOnHugePages(plate.cloudDistance, full); });
    allocate.run([&] { resizeOnHugePages(plate.samples, full); });
    if (terrain) {
      allocate.run([&] { resizeOnHugePages(plate.beauty, full * 4); });
      allocate.run([&] { resizeOnHugePages(plate.depth, full); });
      allocate.run([&] { resizeOnHugePages(plate.cloudShadow, full); });
    }
    // Every worker takes the next tile of the costliest-first order until none is left, so
    // that the last tiles to finish are cheap ones and no core waits on a long horizon
    // tile at the end (the tiles are independent: the order changes no bit).
    const std::vector<int> order = tileOrder(job.camera, img.width, img.height, tile, tilesX, tilesY);
    std::atomic<int> next{0};
    tbb::parallel_for(0, tbb::this_task_arena::max_concurrency(), [&](int) {
      for (int k = next++; k < tiles; k = next++) {
        const int t = order[size_t(k)];
        const int tx0 = (t % tilesX) * tile, ty0 = (t / tilesX) * tile;
        renderTile(job, tx0, ty0, std::min(tx0 + tile, img.width), std::min(ty0 + tile, img.height));
        const int d = ++done;
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progressMutex);
          options.progress(float(d) / float(tiles));
        }
      }
    }, tbb::simple_partitioner());
    timings.tiles = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    allocate.wait();
    timings.clouds = since(t);
    // (at ds = 1 both upscales are exact copies)
    upscaleBilinear<4>(img.rgba, img.width, img.height, plate.rgba, scene.width, scene.height);
    upscaleBilinear<1>(img.volumeAlpha, img.width, img.height, plate.volumeAlpha, scene.width, scene.height);
    upscaleNearest(img.cloudDistance, img.width, img.height, plate.cloudDistance, scene.width, scene.height);
    upscaleNearest(img.samples, img.width, img.height, plate.samples, scene.width, scene.height);
    timings.upscale = since(t);
    // (a deterministic reduction: the same partition and order for any thread count)
    densityTotal = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<size_t>(0, n, 16384), 0.0,
        [&](const tbb::blocked_range<size_t>& r, double acc) {
          for (size_t i = r.begin(); i != r.end(); ++i) acc += img.samples[i];
          return acc;
        },
        std::plus<double>());
    // the cloud image is done with: its 14.5 MiB (1080p, ds 2) are not held through the
    // terrain's full-resolution pass
    image.reset();
    timings.afterUpscale = since(t);
    if (terrain) {
      terrain->compose(scene, plate);
      timings.terrainCompose = since(t);
      const auto traced = terrain->traceStats();
      timings.traceCpu = traced.seconds;
      timings.rays = traced.rays;
    }
  };
  inArena(work);
  plate.densitySamples = densityTotal * (scene.clouds.temporal ? scene.clouds.frames : 1);
  plate.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace clouds
