// Query throughput (clouds/query.h) against the plate's own samples per second, on the default
// scene (1920x1080, downsample 2, 128 steps): density and weather at points, converged
// segments, the sun's transmittance, and the radiance of the plate's own 960x540 rays.
//
//   build/bench/bench_query                       # every case, ~20 s on 2 cores
//   build/bench/bench_query --benchmark_filter=Density
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "clouds/query.h"
#include "clouds/renderer.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

struct Fixture {
  Scene scene = test::testView();
  std::shared_ptr<const TextureSet> textures = loadTextures(scene);
  CloudQuery query{scene, textures};
  std::vector<float> x, y, z, x1, y1, z1, out, out2, rgba;
  std::vector<int> px, py;
  std::vector<float> dx, dy, dz, jitter;
  Fixture() {
    // points in the layer's box around the camera (20 km either side), fixed seed
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> xz(-20000.f, 20000.f), alt(1500.f, 5000.f);
    const size_t n = 1 << 20;
    for (size_t i = 0; i < n; ++i) {
      x.push_back(xz(rng)), y.push_back(alt(rng)), z.push_back(xz(rng));
      x1.push_back(x.back() + 2000.f), y1.push_back(y.back() + 1000.f), z1.push_back(z.back() - 1000.f);
    }
    out.resize(n), out2.resize(n);
    const int w = scene.width / scene.clouds.downsample, h = scene.height / scene.clouds.downsample;
    for (int yy = 0; yy < h; ++yy)
      for (int xx = 0; xx < w; ++xx) px.push_back(xx), py.push_back(yy);
    const size_t r = px.size();
    dx.resize(r), dy.resize(r), dz.resize(r), jitter.resize(r * size_t(query.frames())), rgba.resize(4 * r);
    query.cameraRays(px, py, dx, dy, dz, jitter);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_PlateSamples(benchmark::State& state) {
  Fixture& f = fixture();
  double samples = 0;
  for (auto _ : state) {
    const Plate p = renderPlate(f.scene, *f.textures);
    samples += p.densitySamples;
  }
  state.counters["samples_per_s"] = benchmark::Counter(samples, benchmark::Counter::kIsRate);
}

void BM_Density(benchmark::State& state) {
  Fixture& f = fixture();
  const DensityDetail detail = state.range(0) ? DensityDetail::Full : DensityDetail::Base;
  for (auto _ : state) f.query.density({f.x, f.y, f.z}, f.out, detail);
  state.counters["points_per_s"] = benchmark::Counter(double(state.iterations()) * f.x.size(), benchmark::Counter::kIsRate);
}

void BM_Weather(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.query.weather({f.x, f.y, f.z}, {f.out});
  state.counters["points_per_s"] = benchmark::Counter(double(state.iterations()) * f.x.size(), benchmark::Counter::kIsRate);
}

void BM_ConvergedSegments(benchmark::State& state) {
  Fixture& f = fixture();
  const size_t n = 1 << 16;
  const auto s = [&](const std::vector<float>& v) { return std::span<const float>(v).first(n); };
  std::vector<float> samples(n);
  double total = 0;
  for (auto _ : state) {
    f.query.transmittance({s(f.x), s(f.y), s(f.z), s(f.x1), s(f.y1), s(f.z1)},
                          {std::span<float>(f.out).first(n), {}, samples}, SegmentRule::Converged, 64);
    for (float v : samples) total += v;
  }
  state.counters["segments_per_s"] = benchmark::Counter(double(state.iterations()) * n, benchmark::Counter::kIsRate);
  state.counters["samples_per_s"] = benchmark::Counter(total, benchmark::Counter::kIsRate);
}

void BM_SunTransmittance(benchmark::State& state) {
  Fixture& f = fixture();
  const size_t n = 1 << 16;
  const auto s = [&](const std::vector<float>& v) { return std::span<const float>(v).first(n); };
  for (auto _ : state) f.query.sunTransmittance({s(f.x), s(f.y), s(f.z)}, std::span<float>(f.out).first(n));
  state.counters["points_per_s"] = benchmark::Counter(double(state.iterations()) * n, benchmark::Counter::kIsRate);
}

void BM_RadianceOfThePlatesRays(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<float> samples(f.dx.size());
  double total = 0;
  for (auto _ : state) {
    f.query.radiance({f.dx, f.dy, f.dz, f.jitter, f.query.frames()}, {f.rgba, {}, {}, samples});
    for (float v : samples) total += v;
  }
  state.counters["rays_per_s"] = benchmark::Counter(double(state.iterations()) * f.dx.size(), benchmark::Counter::kIsRate);
  state.counters["samples_per_s"] = benchmark::Counter(total, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_PlateSamples)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Density)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_Weather)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_ConvergedSegments)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_SunTransmittance)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_RadianceOfThePlatesRays)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
