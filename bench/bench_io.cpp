// Benchmarks of writing a plate's EXR (writePlateExr): every compression, the default layers
// against the writer's former layout (four FLOAT layers, samples included, ZIP), one thread
// against all cores, on three 1080p plates: the default scene, the seed-asset scene (the
// original's textures, downsample 1) and the terrain plate (seven layers). Also the read of
// the main layer, as cloudcheck does, per compression.
//
// Wall-clock time of the write alone (manual timing): each iteration first copies the plate
// (untimed), then times the consuming writer as cloudrender calls it. `MB` is the file size,
// `cpu_s` the process CPU seconds of the write (every thread), so that a machine shared with
// other work, which stretches the wall time, still shows what the compression costs.
// Each plate is rendered once, untimed, before its first case. See bench/README.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/textures.h"
#include "render/seed_scene.h"

namespace {

namespace fs = std::filesystem;
using clouds::ExrCompression;

constexpr ExrCompression kCompressions[] = {ExrCompression::None, ExrCompression::Rle, ExrCompression::Zips,
                                            ExrCompression::Zip,  ExrCompression::Piz, ExrCompression::B44,
                                            ExrCompression::Dwaa};

clouds::Scene sceneNamed(const std::string& name) {
  if (name == "terrain") return clouds::loadScene(fs::path(CLOUDS_SOURCE_DIR) / "scenes" / "terrain.json");
  clouds::Scene s = clouds::test::testView();
  if (name == "seed") {  // the original's textures, at 1080p
    s = clouds::test::withSeedAssetTextures(s);
    s.clouds.downsample = 1;
  }
  return s;
}

struct Rendered {
  clouds::Scene scene;
  clouds::Plate plate;
};

const Rendered& plateOf(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Rendered>> cache;
  auto& r = cache[name];
  if (!r) {
    r = std::make_unique<Rendered>();
    r->scene = sceneNamed(name);
    r->plate = clouds::renderPlate(r->scene, *clouds::loadTextures(r->scene));
  }
  return *r;
}

fs::path outPath(const std::string& what) {
  return fs::temp_directory_path() / ("bench_io_" + what + "_" + std::to_string(::getpid()) + ".exr");
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The writer's former layout: RGBA, transmittance.Y, cloud_distance.Z, samples.Y (and the
// terrain's three), every one FLOAT, ZIP.
void writeFormerLayout(const fs::path& p, const Rendered& r, clouds::Plate&& plate, int threads) {
  using L = clouds::ExrLayer;
  std::vector<L> layers;
  layers.push_back(L{"", {"R", "G", "B", "A"}, std::move(plate.rgba)});
  layers.push_back(L{"transmittance", {"Y"}, std::move(plate.volumeAlpha)});
  for (float& v : layers.back().pixels) v = 1.f - v;
  layers.push_back(L{"cloud_distance", {"Z"}, std::move(plate.cloudDistance)});
  layers.push_back(L{"samples", {"Y"}, std::move(plate.samples)});
  if (!plate.beauty.empty()) {
    layers.push_back(L{"beauty", {"R", "G", "B", "A"}, std::move(plate.beauty)});
    layers.push_back(L{"depth", {"Z"}, std::move(plate.depth)});
    layers.push_back(L{"cloud_shadow", {"Y"}, std::move(plate.cloudShadow)});
  }
  clouds::writeLayeredExr(p, plate.width, plate.height, layers, {{"libclouds:scene", clouds::sceneToJson(r.scene)}},
                          {ExrCompression::Zip, threads});
}

// args: scene, compression (-1: the former layout), threads (0: all cores)
void BM_WritePlate(benchmark::State& state, const std::string& scene, int compression, int threads) {
  const Rendered& r = plateOf(scene);
  const fs::path p = outPath(scene);
  double cpu = 0;
  for (auto _ : state) {
    clouds::Plate copy = r.plate;
    const double c0 = processCpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    if (compression < 0) {
      writeFormerLayout(p, r, std::move(copy), threads);
    } else {
      clouds::PlateExrOptions o;
      o.compression = ExrCompression(compression);
      o.threads = threads;
      clouds::writePlateExr(p, r.scene, std::move(copy), o);
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    cpu += processCpuSeconds() - c0;
  }
  state.counters["MB"] = double(fs::file_size(p)) * 1e-6;
  state.counters["cpu_s"] = cpu / double(state.iterations());
  fs::remove(p);
}

// The main layer read back (cloudcheck's read of a plate), per compression.
void BM_ReadMainLayer(benchmark::State& state, int compression) {
  const Rendered& r = plateOf("default");
  const fs::path p = outPath("read");
  clouds::PlateExrOptions o;
  o.compression = ExrCompression(compression);
  clouds::writePlateExr(p, r.scene, r.plate, o);
  for (auto _ : state) benchmark::DoNotOptimize(clouds::readExrLayer(p, "", nullptr, nullptr));
  state.counters["MB"] = double(fs::file_size(p)) * 1e-6;
  fs::remove(p);
}

const bool kRegistered = [] {
  for (const char* scene : {"default", "seed", "terrain"}) {
    for (int threads : {0, 1}) {
      const std::string t = threads == 0 ? "all" : "1";
      benchmark::RegisterBenchmark(("BM_WritePlate/" + std::string(scene) + "/former-zip/threads:" + t).c_str(),
                                   BM_WritePlate, std::string(scene), -1, threads)
          ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
      for (ExrCompression c : kCompressions)
        benchmark::RegisterBenchmark(("BM_WritePlate/" + std::string(scene) + "/" + clouds::exrCompressionName(c) +
                                      "/threads:" + t).c_str(),
                                     BM_WritePlate, std::string(scene), int(c), threads)
            ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);
    }
  }
  for (ExrCompression c : kCompressions)
    benchmark::RegisterBenchmark(("BM_ReadMainLayer/" + std::string(clouds::exrCompressionName(c))).c_str(),
                                 BM_ReadMainLayer, int(c))
        ->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(3);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
