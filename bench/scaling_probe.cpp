// Thread scaling of the plate renderer, as a self-contained program for another machine
// (the 16-core device of DEVELOPERS.md): built from the library's render, kernel, noise and
// scene sources with the file I/O stubbed out (io_stub.cpp), so it needs only libtbb.
//
//   scaling_probe [threads,...] [repeats] [isa] [terrain|calibrate|reuse|pairs|parity]   e.g. scaling_probe 1,2,4,8,16 3 auto
// ("terrain": the default scene over the default procedural terrain, camera as scenes/terrain.json;
// "calibrate": first the host's own ceiling, see calibrate() below; "reuse": every render into
// one Plate, as a sequence does, so that no run pays for fresh pages; "pairs": the same n plates
// as n one-thread plates at once and in turn on n threads, interleaved, see below; "parity":
// every ISA this CPU has against scalar, bit for bit, for a build machine without AVX-512)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <immintrin.h>

#include "clouds/renderer.h"
#include "render/seed_scene.h"

namespace {

// The host's own scaling ceiling: n threads each run the same fixed chain of arithmetic that
// never touches memory, and the aggregate rate is compared with one thread's. A plate cannot
// scale better than this; a host whose clock falls as cores wake (turbo bins, AVX-512
// licences, a busy neighbour on a shared host) shows it here. Two loops: 512-bit FMAs and
// scalar double adds.
__attribute__((target("avx512f"), noinline)) double vectorChain(long iterations) {
  __m512 a[8];
  for (int k = 0; k < 8; ++k) a[k] = _mm512_set1_ps(1.f + 1e-3f * float(k));
  const __m512 m = _mm512_set1_ps(0.999999f), c = _mm512_set1_ps(1e-7f);
  for (long i = 0; i < iterations; ++i)
    for (int k = 0; k < 8; ++k) a[k] = _mm512_fmadd_ps(a[k], m, c);
  __m512 s = a[0];
  for (int k = 1; k < 8; ++k) s = _mm512_add_ps(s, a[k]);
  return double(_mm512_reduce_add_ps(s));
}

__attribute__((noinline)) double scalarChain(long iterations) {
  volatile double seed = 1.0;
  double a[4] = {seed, seed + 1, seed + 2, seed + 3};
  for (long i = 0; i < iterations; ++i)
    for (double& x : a) x = x * 0.9999999 + 1e-9;
  return a[0] + a[1] + a[2] + a[3];
}

double calibrate(int n, bool wide) {
  const long iterations = wide ? 80'000'000 : 120'000'000;
  std::vector<std::thread> pool;
  std::vector<double> results(static_cast<size_t>(n));
  double* out = results.data();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k)
    pool.emplace_back([out, k, wide, iterations] { out[k] = wide ? vectorChain(iterations) : scalarChain(iterations); });
  for (auto& t : pool) t.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// n independent one-thread plates on n threads at once (no shared tiles, no TBB between
/// them): the slowest plate's render seconds.
double platesAtOnce(int n, const clouds::Scene& scene, const clouds::TextureSet& textures, clouds::Isa isa) {
  clouds::RenderOptions o;
  o.threads = 1;
  o.isa = isa;
  std::vector<std::thread> pool;
  std::vector<double> seconds(static_cast<size_t>(n));
  double* out = seconds.data();
  for (int k = 0; k < n; ++k)
    pool.emplace_back([&, out, k] { out[k] = clouds::renderPlate(scene, textures, o).renderSeconds; });
  for (auto& t : pool) t.join();
  return *std::max_element(seconds.begin(), seconds.end());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> threads;
  {
    std::stringstream ss(argc > 1 ? argv[1] : "1,2,4,8,16");
    for (std::string t; std::getline(ss, t, ',');) threads.push_back(std::atoi(t.c_str()));
  }
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const clouds::Isa isa = clouds::parseIsa(argc > 3 ? argv[3] : "auto");
  clouds::Scene scene = clouds::test::testView();  // 1920x1080, downsample 2, 128 steps, 1 frame
  const std::string mode = argc > 4 ? argv[4] : "";  // terrain, calibrate, reuse or none
  if (mode == "terrain") {
    scene.terrain = clouds::TerrainParams{};
    scene.camera.rotation_deg = {-20.f, 77.9f, 0.f};
  }
  if (mode == "calibrate") {
    for (bool wide : {true, false}) {
      double t1 = 0;
      for (int n : threads) {
        double best = 1e30;
        for (int r = 0; r < 5; ++r) best = std::min(best, calibrate(n, wide));
        if (n == threads.front()) t1 = best / n;
        std::printf("calibrate %s  threads %2d  %.4f s  ceiling %.2fx\n", wide ? "avx512 fma " : "scalar add ", n, best,
                    t1 * n / best);
      }
    }
  }
  auto textures = clouds::loadTextures(scene);
  if (mode == "calibrate") {
    // The workload's own ceiling: n independent one-thread plates at once (no sharing of
    // tiles, no TBB between them), against one alone. Where these slow down too, the cores
    // contend for something (memory, caches, clock), not for the tile loop.
    double alone = 0;
    for (int n : threads) {
      double best = 1e30;
      for (int r = 0; r < 2; ++r) best = std::min(best, platesAtOnce(n, scene, *textures, isa));
      if (n == threads.front()) alone = best;
      std::printf("calibrate %d one-thread plates at once: slowest %.4f s  ceiling %.2fx\n", n, best, alone * n / best);
    }
  }
  if (mode == "parity") {
    // The default plate, the terrain view and a camera inside the layer, on the last thread
    // count given: every supported ISA's layers against the scalar kernels'. Exit status 1 on
    // any difference.
    int differences = 0;
    for (int view = 0; view < 3; ++view) {
      clouds::Scene s = clouds::test::testView();
      const char* name = "default";
      if (view == 1) {
        s.terrain = clouds::TerrainParams{};
        s.camera.rotation_deg = {-20.f, 77.9f, 0.f};
        name = "terrain";
      } else if (view == 2) {
        s.camera.position = {0.f, 3000.f, 0.f};
        s.camera.rotation_deg = {0.f, 40.f, 0.f};
        name = "inside";
      }
      auto tx = clouds::loadTextures(s);
      clouds::RenderOptions o;
      o.threads = threads.back();
      o.tileSize = 13;  // ragged tiles
      o.isa = clouds::Isa::Scalar;
      const clouds::Plate ref = clouds::renderPlate(s, *tx, o);
      for (clouds::Isa other : {clouds::Isa::Sse4, clouds::Isa::Avx2, clouds::Isa::Avx512}) {
        if (!clouds::isaSupported(other)) {
          std::printf("parity %-8s %-7s not supported here\n", name, clouds::isaName(other));
          continue;
        }
        o.isa = other;
        const clouds::Plate p = clouds::renderPlate(s, *tx, o);
        size_t first = SIZE_MAX;
        const char* layer = "";
        auto compare = [&](const std::vector<float>& a, const std::vector<float>& b, const char* what) {
          if (first != SIZE_MAX) return;
          if (a.size() != b.size()) first = 0, layer = what;
          for (size_t i = 0; i < a.size() && first == SIZE_MAX; ++i)
            if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) first = i, layer = what;
        };
        compare(ref.rgba, p.rgba, "rgba");
        compare(ref.samples, p.samples, "samples");
        compare(ref.cloudDistance, p.cloudDistance, "cloud_distance");
        compare(ref.beauty, p.beauty, "beauty");
        compare(ref.depth, p.depth, "depth");
        compare(ref.cloudShadow, p.cloudShadow, "cloud_shadow");
        if (first == SIZE_MAX) {
          std::printf("parity %-8s %-7s identical to scalar (%s)\n", name, clouds::isaName(other), p.kernel.c_str());
        } else {
          ++differences;
          std::printf("parity %-8s %-7s DIFFERS from scalar: %s float %zu\n", name, clouds::isaName(other), layer, first);
        }
      }
    }
    return differences ? 1 : 0;
  }
  if (mode == "pairs") {
    // The tile loop's own efficiency, free of the host's drift: each round renders n plates'
    // work twice, back to back, as n one-thread plates at once (no shared tiles) and as n
    // plates in turn on n threads. The ratio of their render times (the slowest plate at
    // once, the sum in turn) is what sharing a plate costs.
    for (int n : threads) {
      if (n < 2) continue;
      clouds::RenderOptions all;
      all.threads = n;
      all.isa = isa;
      std::vector<double> ratios;
      for (int r = -1; r < repeats; ++r) {  // (round -1 warms both up, untimed)
        const double apart = platesAtOnce(n, scene, *textures, isa);
        double shared = 0;
        for (int k = 0; k < n; ++k) shared += clouds::renderPlate(scene, *textures, all).renderSeconds;
        if (r < 0) continue;
        ratios.push_back(apart / shared);
        std::printf("pairs %2d threads  round %d  %d plates at once %.4f s  in turn on %d threads %.4f s  ratio %.3f\n", n,
                    r, n, apart, n, shared, apart / shared);
      }
      if (ratios.empty()) continue;  // (repeats 0)
      std::sort(ratios.begin(), ratios.end());
      std::printf("pairs %2d threads  median ratio %.3f (range %.3f-%.3f)\n", n, ratios[ratios.size() / 2], ratios.front(),
                  ratios.back());
    }
    return 0;
  }
  const bool reuse = mode == "reuse";
  std::printf("scaling_probe: default plate%s%s %dx%d ds%d steps %d, isa %s, %u hardware threads\n",
              scene.terrain ? " over terrain" : "", reuse ? " into a reused plate" : "", scene.width,
              scene.height, scene.clouds.downsample, scene.clouds.steps,
              clouds::isaName(clouds::resolveIsa(isa)), std::thread::hardware_concurrency());
  double t1 = 0;
  for (int n : threads) {
    clouds::RenderOptions o;
    o.threads = n;
    o.isa = isa;
    if (const char* t = std::getenv("CLOUDS_PROBE_TILE")) o.tileSize = std::atoi(t);  // tile side (default 16)
    std::vector<std::pair<double, clouds::RenderTimings>> runs;
    clouds::Plate kept;
    if (reuse) clouds::renderPlate(scene, *textures, kept, o);  // the first touch of its pages, untimed
    for (int r = 0; r < repeats; ++r) {
      if (reuse) {
        clouds::renderPlate(scene, *textures, kept, o);
        runs.emplace_back(kept.renderSeconds, kept.timings);
      } else {
        const clouds::Plate p = clouds::renderPlate(scene, *textures, o);
        runs.emplace_back(p.renderSeconds, p.timings);
      }
    }
    std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const double med = runs[runs.size() / 2].first;
    if (n == threads.front()) t1 = med * n;  // normalise to one thread
    std::printf("threads %2d  median %.4f s  (min %.4f)  speedup %.2fx  efficiency %.0f%%\n", n, med, runs.front().first,
                t1 / med, 100.0 * t1 / med / n);
    const clouds::RenderTimings& t = runs[runs.size() / 2].second;  // the median run's stages
    std::printf("           setup %.4f  clouds %.4f (tiles %.4f)  upscale %.4f  after %.4f", t.setup, t.clouds, t.tiles,
                t.upscale, t.afterUpscale);
    if (scene.terrain)
      std::printf("  terrain build %.4f  shadow map %.4f  full-res pass %.4f  trace %.4f CPU s (%.2f M rays)",
                  t.terrainBuild, t.cloudShadowMap, t.terrainCompose, t.traceCpu, double(t.rays) * 1e-6);
    std::printf("\n");
  }
  return 0;
}
