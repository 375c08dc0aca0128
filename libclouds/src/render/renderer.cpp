// The plate renderer: tiles over oneTBB, frames accumulated per pixel, banded upscale (render/upscale.h).
//
// Determinism: every pixel is a pure function of (scene, textures, seed, frame, pixel);
// tiles only partition the work, and each pixel's frames are summed in frame order in
// double, so the plate has the same bits for any thread count or tile size.
#include "clouds/renderer.h"
#include "clouds/error.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <cmath>
#include <mutex>
#include <numeric>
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
#include "render/upscale.h"

namespace clouds {

namespace {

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

/// RenderOptions::perturbation applied to the uniforms (clouds/renderer.h says what each
/// field means). Done before the march plan is made, so that its exact skips (the empty-step
/// grid, the zero-density bound, the empty high layer) are proven for the shifted uniforms.
/// A zero perturbation leaves them untouched: the reference's bits.
void perturbUniforms(const RenderPerturbation& p, kernel::ShaderUniforms& u) {
  if (p.isZero()) return;
  u.coverage -= p.weather;
  u.coverageHigh -= p.weather;
  u.lowFreqMin -= p.shape;
  u.lowFreqMax -= p.shape;
  u.highFreqModifier *= 1.f + p.detail;
  u.cameraPos.x += p.position[0];
  u.cameraPos.y += p.position[1];
  u.cameraPos.z += p.position[2];
}

}  // namespace

Plate renderPlate(const Scene& scene, const TextureSet& textures, const RenderOptions& options) {
  Plate plate;
  renderPlate(scene, textures, plate, options);
  plate.cache.clear();  // a one-off plate: its terrain's ~35 MiB are not held while it is written
  return plate;
}

void renderPlate(const Scene& scene, const TextureSet& textures, Plate& plate, const RenderOptions& options) {
  validateScene(scene);
  const RenderOptions::PixelBox& crop = options.crop;
  const bool cropped = !crop.empty();
  if (cropped && (crop.x0 < 0 || crop.y0 < 0 || crop.x1 > scene.width || crop.y1 > scene.height))
    throw Error("crop box " + std::to_string(crop.x0) + "," + std::to_string(crop.y0) + "," + std::to_string(crop.x1) +
                "," + std::to_string(crop.y1) + " is not inside the " + std::to_string(scene.width) + "x" +
                std::to_string(scene.height) + " plate");
  const auto t0 = std::chrono::steady_clock::now();
  // the rays: the pinhole camera's (formed in the tile kernel), the caller's or a projection's
  const int ds = scene.clouds.downsample;
  const int imageWidth = std::max(1, scene.width / ds), imageHeight = std::max(1, scene.height / ds);
  std::vector<float> projected;
  const float* rays = nullptr;
  if (!options.rays.empty()) {
    const size_t n = size_t(imageWidth) * imageHeight;
    if (options.rays.size() != 3 * n)
      throw Error("RenderOptions::rays has " + std::to_string(options.rays.size()) + " floats, expected 3 per pixel of the " +
                  std::to_string(imageWidth) + "x" + std::to_string(imageHeight) + " cloud image (" +
                  std::to_string(3 * n) + ")");
    for (size_t i = 0; i < n; ++i) {
      const float* d = &options.rays[3 * i];
      const double len = std::sqrt(double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2]);
      if (!(std::fabs(len - 1.0) <= 1e-3))
        throw Error("RenderOptions::rays: ray " + std::to_string(i) + " is not a finite unit vector");
    }
    rays = options.rays.data();
  } else if (options.projection != Projection::Pinhole) {
    projected = projectionRays(scene, options.projection);
    rays = projected.data();
  }
  if (rays && scene.terrain)
    throw Error(std::string("a terrain is drawn through the pinhole camera only (") +
                (options.rays.empty() ? std::string("projection ") + projectionName(options.projection)
                                      : std::string("caller-supplied rays")) +
                " with a scene terrain)");
  kernel::ShaderUniforms u = kernel::computeUniforms(scene);
  perturbUniforms(options.perturbation, u);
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
  // (released once upscaled, below)
  auto image = std::make_unique<CloudImage>(imageWidth, imageHeight);
  CloudImage& img = *image;
  double densityTotal = 0;
  const CloudParams& c = scene.clouds;
  std::vector<uint8_t> gridStorage;
  // a terrain (and its Embree device) exists only when the scene has one; it is built in
  // the render's arena (below), so that --threads bounds its BVH build and shadow map too
  std::unique_ptr<TerrainPass> terrain;
  kernel::MarchPlan plan;
  inArena([&] { plan = makeMarchPlan(u, textures, gridStorage); });
  TileJob job{&u, &tx, plan, makeCameraFrame(scene.camera, scene.width, scene.height), img.width, img.height,
              c.temporal ? c.frames : 1, c.seed, c.jitter == Jitter::Off ? 0 : (c.jitter == Jitter::White ? 1 : 2),
              rays, nullptr, nullptr,
              img.rgba.data(), img.volumeAlpha.data(), img.cloudDistance.data(), img.samples.data()};

  // the compile-time variant where the plate's switches allow it (kernel/switches.h)
  const bool fixed = options.fixedSwitches && kernel::OriginalSwitches::matches(u, job.jitter);
  const TileFunction renderTile = fixed ? kernels.original : kernels.general;

  const int tile = std::max(1, options.tileSize);
  const int tilesX = (img.width + tile - 1) / tile, tilesY = (img.height + tile - 1) / tile;
  const int tiles = tilesX * tilesY;
  // A crop renders the tiles that hold the cloud pixels its upscale reads; the others are
  // zeros that no pixel of the crop reads (each pixel is a pure function of its coordinates,
  // so the rendered ones have the whole plate's bits).
  int needX0 = 0, needX1 = img.width, needY0 = 0, needY1 = img.height;
  if (cropped) {
    upscaleSourceSpan(crop.x0, crop.x1, img.width, scene.width, needX0, needX1);
    upscaleSourceSpan(crop.y0, crop.y1, img.height, scene.height, needY0, needY1);
  }
  auto needed = [&](int x0, int y0, int x1, int y1) { return x0 < needX1 && needX0 < x1 && y0 < needY1 && needY0 < y1; };
  std::atomic<int> done{0};
  std::mutex progressMutex;
  plate.width = scene.width;
  plate.height = scene.height;
  plate.timings = {};
  if (!scene.terrain) {  // (a reused plate may hold an earlier terrain plate's layers and terrain)
    plate.beauty.clear();
    plate.depth.clear();
    plate.cloudShadow.clear();
    plate.cache.clear();
  }
  plate.x0 = plate.y0 = 0;
  plate.displayWidth = scene.width;
  plate.displayHeight = scene.height;
  // rows reported band by band as they are upscaled (RenderOptions::rowsDone); a terrain
  // plate's rows are final only after its full-resolution pass, a crop's once cut out
  const bool streamRows = options.rowsDone && !scene.terrain && !cropped;
  plate.projection = options.rays.empty() ? options.projection : Projection::Pinhole;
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
      terrain = std::make_unique<TerrainPass>(scene, u, tx, options.isa, &plate.cache);
      job.depth = &TerrainPass::traceDepth;
      job.depthContext = terrain.get();
      timings.terrainBuild = terrain->buildSeconds();
      timings.terrainReused = terrain->reused();
      timings.cloudShadowMap = since(t) - timings.terrainBuild;
    }
    // The plate's (zero-filled) vectors are allocated by other tasks while the tiles render
    // (those of a reused plate of this size are kept as they are); the last one lets the
    // upscale start on the bands whose tiles are done.
    BandedUpscale upscale(img, tile, tilesX, plate, streamRows ? options.rowsDone : std::function<void(int, int)>());
    tbb::task_group allocate;
    std::vector<std::vector<float>*> layers = {&plate.rgba, &plate.volumeAlpha, &plate.cloudDistance, &plate.samples};
    if (terrain) layers.insert(layers.end(), {&plate.beauty, &plate.depth, &plate.cloudShadow});
    std::atomic<int> allocating{int(layers.size())};
    for (std::vector<float>* layer : layers)
      allocate.run([&, layer] {
        resizeOnHugePages(*layer, layer == &plate.rgba || layer == &plate.beauty ? full * 4 : full);
        if (--allocating == 0) upscale.buffersReady();
      });
    // Every worker takes the next tile of the costliest-first order until none is left, so
    // that the last tiles to finish are cheap ones and no core waits on a long horizon
    // tile at the end (the tiles are independent: the order changes no bit).
    //
    // A writer streaming the rows out wants them top first: then the tiles go in rows (tiles
    // are small, so the cores still finish within about one tile of each other).
    std::vector<int> order(static_cast<size_t>(tiles));
    if (streamRows) std::iota(order.begin(), order.end(), 0);
    else order = tileOrder(job.camera, img.width, img.height, tile, tilesX, tilesY);
    std::atomic<int> next{0};
    tbb::parallel_for(0, tbb::this_task_arena::max_concurrency(), [&](int) {
      for (int k = next++; k < tiles; k = next++) {
        const int t = order[size_t(k)];
        const int tx0 = (t % tilesX) * tile, ty0 = (t / tilesX) * tile;
        const int tx1 = std::min(tx0 + tile, img.width), ty1 = std::min(ty0 + tile, img.height);
        if (needed(tx0, ty0, tx1, ty1)) {
          renderTile(job, tx0, ty0, tx1, ty1);
        } else {
          for (int y = ty0; y < ty1; ++y) {
            const size_t row = size_t(y) * img.width;
            std::fill(img.rgba.data() + (row + tx0) * 4, img.rgba.data() + (row + tx1) * 4, 0.f);
            for (float* layer : {img.volumeAlpha.data(), img.cloudDistance.data(), img.samples.data()})
              std::fill(layer + row + tx0, layer + row + tx1, 0.f);
          }
        }
        upscale.tileDone(t / tilesX);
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
    // the bands the tiles' threads did not upscale (those of the last tile rows to finish)
    densityTotal = upscale.finish();
    timings.upscale = since(t);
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
  if (cropped) {
    // the box out of every layer the render made
    const int cw = crop.x1 - crop.x0, ch = crop.y1 - crop.y0;
    auto cut = [&](std::vector<float>& layer, int channels) {
      if (layer.empty()) return;
      std::vector<float> box(size_t(cw) * ch * channels);
      for (int y = 0; y < ch; ++y)
        std::copy_n(layer.data() + (size_t(crop.y0 + y) * scene.width + crop.x0) * channels, size_t(cw) * channels,
                    box.data() + size_t(y) * cw * channels);
      layer = std::move(box);
    };
    cut(plate.rgba, 4), cut(plate.volumeAlpha, 1), cut(plate.cloudDistance, 1), cut(plate.samples, 1);
    cut(plate.beauty, 4), cut(plate.depth, 1), cut(plate.cloudShadow, 1);
    plate.width = cw, plate.height = ch;
    plate.x0 = crop.x0, plate.y0 = crop.y0;
  }
  plate.densitySamples = densityTotal * (scene.clouds.temporal ? scene.clouds.frames : 1);
  plate.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.rowsDone && !streamRows) options.rowsDone(0, plate.height);
}

}  // namespace clouds
