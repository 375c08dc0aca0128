// Benchmarks of the whole cloud plate (SHADER.md 3-7): the default scene at 1080p against
// the scalar reference, every instruction set, the thread scaling, peak memory, a texel-fetch
// cost model and the GLSL-on-llvmpipe anchor.
//
// Wall-clock time (UseRealTime): the render is parallel, and what matters is how long one
// waits for a plate. A plate takes well under a second with SIMD and a few seconds scalar,
// so every case runs a small fixed number of iterations and the whole binary stays well
// under two minutes on the 2-core build machine. Textures are baked once, before any timing,
// and each case's peak RSS is measured from the RSS at its start (VmHWM reset). Targets on that machine
// (printed, never asserted): SIMD >= 8x scalar; 1080p at downsample 2 <= 1.0 s; at
// downsample 1 <= 3 s; peak RSS < 200 MiB. CLOUDS_BENCH_THREADS="1,2,4,8,16" adds one
// case per thread count (the scaling curve on a many-core machine). See bench/README.md.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/textures.h"
#include "render/seed_scene.h"

namespace {

using clouds::Isa;

// ---- anchors and targets -----------------------------------------------------------------
// The same shader as a GLSL compute shader on Mesa llvmpipe (8-wide AVX2, both cores of the
// 2-core build machine), 128 steps: 960x540 cloud image (1080p plate, downsample 2) and the
// full 1920x1080 cloud image (downsample 1).
constexpr double kLlvmpipeDs2Seconds = 3.4;
constexpr double kLlvmpipeDs1Seconds = 13.1;
constexpr double kTargetSimdSpeedup = 8.0;
constexpr double kTargetDs2Seconds = 1.0;
constexpr double kTargetDs1Seconds = 3.0;
constexpr double kTargetPeakMiB = 200.0;
constexpr double kTargetTraceShare = 0.10;  ///< issue: terrain tracing "well under 10%" of the plate

// ---- texel fetches of one density() call (kernel/density.h, kernel/sampling.h) ---------------
// weather: bilinear, 4 texels x 3 channels; a call that the zero test (DensityBound) proves
// +0 reads nothing more. Otherwise the shape: trilinear, 8 texels; and the detail branch
// (taken where s > 0 and detail is asked for) adds curl (bilinear, 4 x 3) and detail (8).
constexpr double kFetchesProvenZero = 4 * 3;
constexpr double kFetchesWithDetail = kFetchesProvenZero + 8 + 4 * 3 + 8;
// What the gathers load (sampling.h): one 32-bit word per multi-channel texel, one per 2x2
// quad of a volume (kernel/types.h VolumeLevelView): weather 4, shape 2, and curl 4 +
// detail 2 with the detail branch.
constexpr double kLoadsProvenZero = 4;
constexpr double kLoadsWithDetail = kLoadsProvenZero + 2 + 4 + 2;
// 2 loads per cycle per core: the load-port limit the fetch rate is compared with (a 16-lane
// gather counts as 16 loads).
constexpr double kLoadsPerCycle = 2;

// ---- the machine -----------------------------------------------------------------------------
/// "cpu MHz" of the first core in /proc/cpuinfo (0 if unreadable).
double cpuMHz() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("cpu MHz", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return std::atof(line.c_str() + colon + 1);
    }
  return 0;
}
int cores() { return std::max(1u, std::thread::hardware_concurrency()); }
/// Texel loads per second the load ports allow over all cores.
double loadPortLimit() { return kLoadsPerCycle * cpuMHz() * 1e6 * cores(); }

// ---- peak memory -------------------------------------------------------------------------------
/// A "Vm...: N kB" line of /proc/self/status, in MiB (-1 if unreadable).
double statusMiB(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + std::string(key).size() + 1) / 1024.0;
  return -1;
}
/// Reset the peak RSS (VmHWM) to the current RSS, so that a case's peak excludes the
/// texture bake and earlier cases (Linux >= 4.0); false where the kernel refuses.
bool resetPeakRss() {
  // first hand back what malloc keeps from earlier cases (freed plates and terrain stay
  // resident in glibc's per-thread arenas), so that a case's peak is its own
  malloc_trim(0);
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return bool(out);
}
/// Peak RSS since the last reset (VmHWM), falling back to the process's ru_maxrss.
double peakRssMiB() {
  const double hwm = statusMiB("VmHWM:");
  if (hwm >= 0) return hwm;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}
/// CPU seconds (user + system) of the whole process so far, every thread.
double processCpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return sec(ru.ru_utime) + sec(ru.ru_stime);
}
/// Peak RSS of the whole process so far (ru_maxrss), bake included.
double processPeakMiB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

// ---- the scene and its textures, loaded once ---------------------------------------------------
struct Fixture {
  clouds::Scene scene = clouds::test::testView();
  std::shared_ptr<const clouds::TextureSet> textures;
  double textureSeconds = 0;
  double peakAfterBakeMiB = 0;
};
Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    const auto t0 = std::chrono::steady_clock::now();
    x.textures = clouds::loadTextures(x.scene);
    x.textureSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    x.peakAfterBakeMiB = processPeakMiB();
    return x;
  }();
  return f;
}

/// One benchmark case: kernels, threads and the plate's resolution.
struct Case {
  Isa isa = Isa::Auto;
  int threads = 0;  ///< 0: all cores
  int downsample = 2;
  int plateWidth = 1920, plateHeight = 1080;
  int terrain = 0;  ///< 1: the camera of scenes/terrain.json, 2: that view over the default procedural terrain
  bool sequence = false;  ///< render into one reused Plate, as a sequence of frames does
};

/// The default scene (128 steps, 1 frame) at the case's plate size and downsample factor.
clouds::Scene sceneOf(const Case& c) {
  clouds::Scene s = fixture().scene;
  s.width = c.plateWidth;
  s.height = c.plateHeight;
  s.clouds.downsample = c.downsample;
  if (c.terrain > 0) s.camera.rotation_deg = {-20.f, 77.9f, 0.f};
  if (c.terrain > 1) s.terrain = clouds::TerrainParams{};
  return s;
}

/// One plate, timed by the caller's clock around renderPlate (what a user waits for).
struct Render {
  double seconds = 0;
  double densitySamples = 0;
  clouds::RenderTimings timings;
};
/// The plate the sequence cases render into (emptied after each such case, so that its
/// 58 MiB do not count in the next case's memory).
clouds::Plate& sequencePlate() {
  static clouds::Plate plate;
  return plate;
}
Render renderOnce(const Case& c) {
  const clouds::Scene scene = sceneOf(c);
  const clouds::RenderOptions opt{c.isa, c.threads, 16, {}};
  clouds::Plate fresh;
  clouds::Plate& plate = c.sequence ? sequencePlate() : fresh;
  const auto t0 = std::chrono::steady_clock::now();
  clouds::renderPlate(scene, *fixture().textures, plate, opt);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(plate.rgba.data());
  return {s, plate.densitySamples, plate.timings};
}

// ---- references measured once per run ------------------------------------------------------------
// The scalar plate (for speedup_vs_scalar) and the one-thread plate (for thread_scaling):
// set by their own cases, which are registered first; a case run alone (--benchmark_filter)
// renders its reference once, untimed, before its loop.
struct Reference {
  Case c;
  double seconds = 0;
  double get() {
    if (seconds == 0) seconds = renderOnce(c).seconds;
    return seconds;
  }
};
Reference gScalarDs2{{Isa::Scalar, 0, 2}};
Reference gScalarCloudImage{{Isa::Scalar, 0, 1, 960, 540}};
Reference gOneThreadDs2{{Isa::Auto, 1, 2}};

// ---- results, for the cost model printed after the run ------------------------------------------
struct Result {
  std::string name;
  Case c;
  double seconds = 0;         ///< mean wall seconds per plate
  double bestSeconds = 0;     ///< fastest plate
  double coresUsed = 0;       ///< process CPU seconds / wall seconds while timing
  double relative = 0;        ///< speedup_vs_scalar or thread_scaling (0: none)
  double densitySamples = 0;  ///< per plate
  double cloudPixels = 0;
  double peakMiB = 0;
  double baseMiB = 0;      ///< RSS when the case started (libraries, textures, retained heap)
  double peakAnonMiB = 0;  ///< peakMiB less the file-backed pages (shared libraries)
  clouds::RenderTimings timings;  ///< mean stage times per plate (renderPlate's own clocks)
};
std::vector<Result> gResults;

/// The comparison counter of a case: none, speedup_vs_scalar or thread_scaling.
enum class Extra { None, SpeedupVsScalar, ThreadScaling };
/// The reference a case's counter divides: the scalar or one-thread run of the same image.
Reference* referenceOf(const Case& c, Extra extra) {
  if (extra == Extra::ThreadScaling) return &gOneThreadDs2;
  if (extra == Extra::SpeedupVsScalar) return c.plateWidth == 960 ? &gScalarCloudImage : &gScalarDs2;
  return nullptr;
}

/// Times `iterations` plates of case `c` and reports seconds, Mpx/s, Msamples/s, peak_MiB
/// and the case's comparison counters.
void benchPlate(benchmark::State& state, const std::string& name, Case c, Extra extra, Reference* self) {
  if (!clouds::isaSupported(c.isa)) {
    state.SkipWithError((std::string("this CPU cannot run ") + clouds::isaName(c.isa)).c_str());
    for (auto _ : state) {
    }
    return;
  }
  const clouds::Scene scene = sceneOf(c);  // bakes the textures on first use, untimed
  const double cloudPixels = double(scene.width / c.downsample) * double(scene.height / c.downsample);
  // references first, untimed
  double reference = 0;
  if (Reference* ref = referenceOf(c, extra)) reference = ref->get();
  if (c.sequence) renderOnce(c);  // the sequence's first plate allocates; the timed ones reuse
  const bool hwmReset = resetPeakRss();
  const double baseMiB = statusMiB("VmRSS:");

  double total = 0, best = 1e30, samples = 0;
  clouds::RenderTimings stages;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    const Render r = renderOnce(c);
    total += r.seconds;
    best = std::min(best, r.seconds);
    samples = r.densitySamples;
    const clouds::RenderTimings& t = r.timings;
    stages.terrainBuild += t.terrainBuild, stages.cloudShadowMap += t.cloudShadowMap, stages.clouds += t.clouds;
    stages.upscale += t.upscale, stages.terrainCompose += t.terrainCompose, stages.traceCpu += t.traceCpu;
    stages.rays = t.rays;
  }
  const double perPlate = total / double(state.iterations());
  for (double* v : {&stages.terrainBuild, &stages.cloudShadowMap, &stages.clouds, &stages.upscale, &stages.terrainCompose,
                    &stages.traceCpu})
    *v /= double(state.iterations());
  // cores this process kept busy: below the thread count, other work shared the machine
  const double coresUsed = (processCpuSeconds() - cpu0) / total;
  const double peak = peakRssMiB();
  // VmHWM counts the shared libraries' resident file pages too (OpenEXR, TBB, Embree, ...;
  // OpenImageIO only once a PNG was used); RssFile at the end is a fair estimate of their share.
  const double fileMiB = statusMiB("RssFile:") + std::max(0.0, statusMiB("RssShmem:"));
  if (self) self->seconds = perPlate;
  if (c.sequence) sequencePlate() = {};

  state.counters["seconds"] = perPlate;
  state.counters["best_s"] = best;
  state.counters["cores_used"] = coresUsed;
  state.counters["Mpx/s"] = cloudPixels / perPlate * 1e-6;
  state.counters["Msamples/s"] = samples / perPlate * 1e-6;
  state.counters["samples/px"] = samples / cloudPixels;
  state.counters["peak_MiB"] = peak;
  state.counters["base_MiB"] = baseMiB;
  state.counters["peak_anon_MiB"] = peak - fileMiB;
  if (extra == Extra::SpeedupVsScalar) state.counters["speedup_vs_scalar"] = reference / perPlate;
  if (extra == Extra::ThreadScaling) state.counters["thread_scaling"] = reference / perPlate;
  if (c.isa != Isa::Scalar && scene.width == 1920 && scene.height == 1080 && (c.downsample == 1 || c.downsample == 2))
    state.counters["x_llvmpipe"] = (c.downsample == 2 ? kLlvmpipeDs2Seconds : kLlvmpipeDs1Seconds) / perPlate;

  const int threads = c.threads > 0 ? c.threads : cores();
  std::ostringstream label;
  label << clouds::isaName(clouds::resolveIsa(c.isa)) << ", " << threads << " thread" << (threads == 1 ? "" : "s")
        << ", " << scene.width / c.downsample << "x" << scene.height / c.downsample << " clouds"
        << (hwmReset ? "" : ", peak incl. bake");
  state.SetLabel(label.str());
  if (c.terrain > 1) {
    state.counters["terrain_s"] = stages.terrainBuild + stages.cloudShadowMap + stages.terrainCompose;
    state.counters["trace_cpu_s"] = stages.traceCpu;
    state.counters["Mrays"] = double(stages.rays) * 1e-6;
  }
  gResults.push_back({name, c, perPlate, best, coresUsed, extra == Extra::None ? 0 : reference / perPlate, samples,
                      cloudPixels, peak, baseMiB, peak - fileMiB, stages});
}

/// Register one plate case with the common settings (wall time, milliseconds, fixed iterations).
void registerPlate(const std::string& name, Case c, Extra extra, int iterations, Reference* self = nullptr) {
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { benchPlate(s, name, c, extra, self); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(iterations);
}

/// The SIMD/scalar ratio from interleaved pairs. This VM's speed drifts by up to 1.7x within
/// minutes (the host's load), and BM_Plate's scalar and SIMD cases run seconds apart, so
/// their means' ratio moved between 7.2x and 8.6x over identical binaries. Here each pair
/// renders both plates back to back (the order alternating), so a pair sees one machine
/// speed: the median of the pairs' ratios is the verdict, and the best-of-each ratio (noise
/// only ever adds time) is printed beside it.
struct RatioResult {
  int pairs = 0;
  double bestScalar = 0, bestSimd = 0, medianPairRatio = 0, minPairRatio = 0, maxPairRatio = 0;
};
RatioResult gRatio, gSequenceRatio, gOneThreadRatio;

bool anyRatio() { return gRatio.pairs > 0 || gSequenceRatio.pairs > 0 || gOneThreadRatio.pairs > 0; }

/// The pairs' verdict into `result`. `sequence`: both plates rendered into one reused Plate
/// (BM_SimdRatio/sequence). `threads` 1: both on one thread (BM_SimdRatio/one-thread), the
/// code's own ratio, apart from how each path scales to this VM's second core (bench/README.md).
void benchRatio(benchmark::State& state, RatioResult& result, bool sequence, int threads) {
  Case scalar{Isa::Scalar, threads, 2}, simd{Isa::Auto, threads, 2};
  scalar.sequence = simd.sequence = sequence;
  sceneOf(scalar);  // (bakes the textures on first use, untimed)
  if (sequence) renderOnce(simd);  // the first plate of the sequence allocates, untimed
  std::vector<double> ratios;
  double bestScalar = 1e30, bestSimd = 1e30;
  for (auto _ : state) {
    const bool scalarFirst = ratios.size() % 2 == 0;
    const double a = renderOnce(scalarFirst ? scalar : simd).seconds;
    const double b = renderOnce(scalarFirst ? simd : scalar).seconds;
    const double sc = scalarFirst ? a : b, si = scalarFirst ? b : a;
    bestScalar = std::min(bestScalar, sc), bestSimd = std::min(bestSimd, si);
    ratios.push_back(sc / si);
  }
  std::vector<double> sorted = ratios;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  result = {int(n), bestScalar, bestSimd, n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
            sorted.front(), sorted.back()};
  if (sequence) sequencePlate() = {};
  state.counters["median_pair_ratio"] = result.medianPairRatio;
  state.counters["best_ratio"] = bestScalar / bestSimd;
  state.counters["best_scalar_s"] = bestScalar;
  state.counters["best_simd_s"] = bestSimd;
  state.SetLabel(std::string("scalar vs ") + clouds::isaName(clouds::resolveIsa(Isa::Auto)) + ", pairs interleaved" +
                (sequence ? ", one reused plate" : "") + (threads == 1 ? ", one thread" : ""));
}

/// CLOUDS_BENCH_THREADS="1,2,4,8,16": the thread counts of the scaling curve (empty if unset).
std::vector<int> envThreadCounts() {
  std::vector<int> out;
  const char* env = std::getenv("CLOUDS_BENCH_THREADS");
  if (!env) return out;
  std::stringstream ss(env);
  for (std::string item; std::getline(ss, item, ',');) {
    const int n = std::atoi(item.c_str());
    if (n > 0) out.push_back(n);
    else if (!item.empty()) std::fprintf(stderr, "bench_render: CLOUDS_BENCH_THREADS: ignoring '%s'\n", item.c_str());
  }
  return out;
}

void registerAll() {
  // 1. Whole plate: scalar first (the reference of every speedup), then the widest ISA,
  //    full resolution, and each ISA on its own.
  registerPlate("BM_Plate/isa:scalar/ds:2", {Isa::Scalar, 0, 2}, Extra::None, 2, &gScalarDs2);
  registerPlate("BM_Plate/isa:auto/ds:2", {Isa::Auto, 0, 2}, Extra::SpeedupVsScalar, 5);
  registerPlate("BM_Plate/isa:auto/ds:1", {Isa::Auto, 0, 1}, Extra::None, 3);
  struct RatioCase {
    const char* name;
    RatioResult* result;
    bool sequence;
    int threads;
  };
  for (const RatioCase& c : {RatioCase{"BM_SimdRatio/interleaved/ds:2", &gRatio, false, 0},
                             RatioCase{"BM_SimdRatio/sequence/ds:2", &gSequenceRatio, true, 0},
                             RatioCase{"BM_SimdRatio/one-thread/ds:2", &gOneThreadRatio, false, 1}})
    benchmark::RegisterBenchmark(c.name, [c](benchmark::State& s) { benchRatio(s, *c.result, c.sequence, c.threads); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(5);
  // A sequence of plates rendered into one reused Plate (an animation): no fresh 58 MiB of
  // layers to allocate and first-touch per plate.
  {
    Case c{Isa::Auto, 0, 2};
    c.sequence = true;
    registerPlate("BM_Sequence/isa:auto/ds:2", c, Extra::None, 5);
  }
  // The 960x540 cloud image alone (a 960x540 plate at downsample 1: the same rays as the
  // 1080p ds 2 plate, no upscale): the difference is the plate's upscale and 1080p buffers.
  registerPlate("BM_CloudImage/isa:scalar/960x540", {Isa::Scalar, 0, 1, 960, 540}, Extra::None, 1, &gScalarCloudImage);
  registerPlate("BM_CloudImage/isa:auto/960x540", {Isa::Auto, 0, 1, 960, 540}, Extra::SpeedupVsScalar, 3);
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512})
    registerPlate(std::string("BM_Plate/isa:") + clouds::isaName(isa) + "/ds:2", {isa, 0, 2}, Extra::SpeedupVsScalar, 3);
  // The terrain plate (Embree build, depth rays, shadow map, 1080p beauty) and the same
  // view without terrain: the difference is what the terrain costs.
  registerPlate("BM_Terrain/isa:auto/ds:2", {Isa::Auto, 0, 2, 1920, 1080, 2}, Extra::None, 3);
  registerPlate("BM_TerrainView/no-terrain/ds:2", {Isa::Auto, 0, 2, 1920, 1080, 1}, Extra::None, 3);
  // The terrain plate as a frame of a sequence: into one reused Plate, whose cache keeps the
  // heights and BVH (PlateCache); the camera's horizon cull and the shadow map stay per plate.
  {
    Case c{Isa::Auto, 0, 2, 1920, 1080, 2};
    c.sequence = true;
    registerPlate("BM_TerrainSequence/isa:auto/ds:2", c, Extra::None, 3);
  }
  // 2. Threads: one thread (the reference of thread_scaling), then all cores.
  registerPlate("BM_Threads/threads:1", {Isa::Auto, 1, 2}, Extra::None, 3, &gOneThreadDs2);
  registerPlate("BM_Threads/threads:0", {Isa::Auto, 0, 2}, Extra::ThreadScaling, 3);
  for (int n : envThreadCounts())
    registerPlate("BM_ThreadCurve/threads:" + std::to_string(n), {Isa::Auto, n, 2}, Extra::ThreadScaling, 3);
}

// ---- the report after the run: plates, cost model, memory, anchors, targets -----------------------
const Result* find(const std::string& name) {
  for (const Result& r : gResults)
    if (r.name == name) return &r;
  return nullptr;
}

void printReport(std::FILE* out) {
  if (gResults.empty() && !anyRatio()) return;
  const Fixture& fx = fixture();
  const double mhz = cpuMHz(), limit = loadPortLimit();
  std::fprintf(out, "\n== textures: baked in %.2f s; process peak RSS after the bake %.1f MiB (ru_maxrss)\n",
              fx.textureSeconds, fx.peakAfterBakeMiB);
  std::fprintf(out, "\n== plates (wall seconds per plate; cores used = process CPU time / wall time)\n");
  std::fprintf(out, "   %-32s %8s %8s %6s %8s %10s %8s %8s\n", "case", "mean s", "best s", "cores", "Mpx/s", "Msamples/s",
              "x scalar", "x 1 thr");
  for (const Result& r : gResults) {
    const bool scaling = r.name.find("threads:") != std::string::npos;
    std::fprintf(out, "   %-32s %8.3f %8.3f %6.2f %8.3f %10.2f ", r.name.c_str(), r.seconds, r.bestSeconds, r.coresUsed,
                r.cloudPixels / r.seconds * 1e-6, r.densitySamples / r.seconds * 1e-6);
    if (r.relative > 0 && !scaling) std::fprintf(out, "%8.2f %8s\n", r.relative, "");
    else if (r.relative > 0) std::fprintf(out, "%8s %8.2f\n", "", r.relative);
    else std::fprintf(out, "\n");
  }

  std::fprintf(out, "\n== cost model: texel fetches per plate, estimated from the kernels' structure\n");
  std::fprintf(out, "   per density() call: lower bound %.0f texels (weather bilinear 4 x 3 channels only, as if the\n"
              "   zero test proved every sample +0), upper bound %.0f (+ shape trilinear 8, curl 4 x 3 and\n"
              "   detail 8, as if every sample took the detail branch); which did cannot be seen from outside\n"
              "   the library. Not counted: the weather lookups of empty march steps, 4 blue-noise and 8\n"
              "   high-layer texels per pixel, and the fetches of inactive SIMD lanes (a gather loads all its lanes).\n",
              kFetchesProvenZero, kFetchesWithDetail);
  std::fprintf(out, "   gather loads: a 16-lane gather counts as 16 loads; one 32-bit load brings a whole RGB\n"
              "   texel or a volume's 2x2 quad, so the loads are %.0f..%.0f per sample, not %.0f..%.0f.\n",
              kLoadsProvenZero, kLoadsWithDetail, kFetchesProvenZero, kFetchesWithDetail);
  std::fprintf(out, "   load-port limit: %.0f loads/cycle/core x %.0f MHz (cpu MHz of core 0) x %d cores = %.2f G loads/s\n",
              kLoadsPerCycle, mhz, cores(), limit * 1e-9);
  std::fprintf(out, "   %-32s %8s %9s %7s %13s %13s %13s %13s\n", "case", "s/plate", "Msamples", "smp/px", "Gtexels lo-hi",
              "Gtexel/s", "of limit", "loads of lim.");
  auto pct = [&](double perSecond) { return limit > 0 ? 100 * perSecond / limit : 0; };
  for (const Result& r : gResults) {
    const double lo = r.densitySamples * kFetchesProvenZero / r.seconds;
    const double hi = r.densitySamples * kFetchesWithDetail / r.seconds;
    const double loadsLo = r.densitySamples * kLoadsProvenZero / r.seconds;
    const double loadsHi = r.densitySamples * kLoadsWithDetail / r.seconds;
    std::fprintf(out, "   %-32s %8.3f %9.1f %7.1f %6.2f-%-6.2f %6.2f-%-6.2f %5.1f-%-5.1f%% %5.1f-%-5.1f%%\n", r.name.c_str(),
                r.seconds, r.densitySamples * 1e-6, r.densitySamples / r.cloudPixels,
                r.densitySamples * kFetchesProvenZero * 1e-9, r.densitySamples * kFetchesWithDetail * 1e-9,
                lo * 1e-9, hi * 1e-9, pct(lo), pct(hi), pct(loadsLo), pct(loadsHi));
  }

  if (const Result* t = find("BM_Terrain/isa:auto/ds:2")) {
    const clouds::RenderTimings& s = t->timings;
    const double terrain = s.terrainBuild + s.cloudShadowMap + s.terrainCompose;
    // the tracing's share of the plate: its CPU seconds over the plate's (wall x cores used)
    const double share = s.traceCpu / (t->seconds * std::max(1e-9, t->coresUsed));
    std::fprintf(out, "\n== terrain plate: where its %.3f s go (mean per plate, renderPlate's own clocks)\n", t->seconds);
    std::fprintf(out, "   heightfield + BVH %.3f s, cloud-shadow map %.3f s, cloud tiles (with depth rays) %.3f s,\n"
                "   upscale %.3f s, full-resolution pass (rays, ground shading, layers) %.3f s: terrain stages %.3f s\n",
                s.terrainBuild, s.cloudShadowMap, s.clouds, s.upscale, s.terrainCompose, terrain);
    std::fprintf(out, "   Embree queries: %.2f M rays (horizon-culled rays not counted), %.3f CPU s = %.1f%% of the\n"
                "   plate's CPU time\n", double(s.rays) * 1e-6, s.traceCpu, 100 * share);
    if (t->coresUsed < 0.9 * double(cores()))
      std::fprintf(out, "   (the machine was shared: %.2f of %d cores used; the queries' clock time, and so\n"
                  "   their share, is overstated: rerun on a quiet machine)\n", t->coresUsed, cores());
    if (const Result* v = find("BM_TerrainView/no-terrain/ds:2"))
      std::fprintf(out, "   the same view without terrain: %.3f s (the terrain adds %.3f s, %.0f%%)\n", v->seconds,
                  t->seconds - v->seconds, 100 * (t->seconds - v->seconds) / t->seconds);
    if (const Result* q = find("BM_TerrainSequence/isa:auto/ds:2"))
      std::fprintf(out, "   as a frame of a sequence (terrain kept in the plate): %.3f s, heightfield + BVH %.3f s\n",
                  q->seconds, q->timings.terrainBuild);
  }

  std::fprintf(out, "\n== memory (VmHWM of each case, reset to the RSS at its start; MiB)\n");
  std::fprintf(out, "   %-32s %9s %9s %9s %9s\n", "case", "peak", "at start", "growth", "peak anon");
  for (const Result& r : gResults)
    std::fprintf(out, "   %-32s %9.1f %9.1f %9.1f %9.1f\n", r.name.c_str(), r.peakMiB, r.baseMiB, r.peakMiB - r.baseMiB,
                r.peakAnonMiB);

  std::fprintf(out, "\n== anchors: the same shader as GLSL on Mesa llvmpipe (8-wide AVX2, 2 cores)\n");
  if (const Result* r = find("BM_Plate/isa:auto/ds:2"))
    std::fprintf(out, "   960x540 clouds (ds 2):   %.3f s vs %.1f s: %.1f x faster than llvmpipe\n", r->seconds,
                kLlvmpipeDs2Seconds, kLlvmpipeDs2Seconds / r->seconds);
  if (const Result* r = find("BM_Plate/isa:auto/ds:1"))
    std::fprintf(out, "   1920x1080 clouds (ds 1): %.3f s vs %.1f s: %.1f x faster than llvmpipe\n", r->seconds,
                kLlvmpipeDs1Seconds, kLlvmpipeDs1Seconds / r->seconds);

  std::fprintf(out, "\n== targets (on the 2-core build machine; reported, not asserted)\n");
  auto verdict = [](bool ok) { return ok ? "met" : "MISSED"; };
  const Result* scalar = find("BM_Plate/isa:scalar/ds:2");
  const Result* ds2 = find("BM_Plate/isa:auto/ds:2");
  const Result* ds1 = find("BM_Plate/isa:auto/ds:1");
  // one BM_SimdRatio case: its verdict, the pairs' range and the best-of-each ratio
  auto printRatio = [&](const char* label, const RatioResult& q, const char* pairs) {
    std::fprintf(out, "   %-26s %.2fx (%s): median of %d %s (range %.2f-%.2f);\n"
                "                              best of each %.3f s / %.3f s = %.2fx\n",
                label, q.medianPairRatio, verdict(q.medianPairRatio >= kTargetSimdSpeedup), q.pairs, pairs,
                q.minPairRatio, q.maxPairRatio, q.bestScalar, q.bestSimd, q.bestScalar / q.bestSimd);
  };
  const std::string simdTarget = "SIMD >= " + std::to_string(int(kTargetSimdSpeedup)) + "x scalar:";
  if (gRatio.pairs > 0) {
    printRatio(simdTarget.c_str(), gRatio, "interleaved pairs");
    if (scalar && ds2)
      std::fprintf(out, "                              (the BM_Plate cases' means, seconds apart: %.2fx)\n",
                  scalar->seconds / ds2->seconds);
  }
  if (gSequenceRatio.pairs > 0) printRatio("... in a sequence:", gSequenceRatio, "pairs into one reused plate");
  if (gOneThreadRatio.pairs > 0) printRatio("... on one thread:", gOneThreadRatio, "pairs, one thread each");
  if (!anyRatio() && scalar && ds2) {
    std::fprintf(out, "   SIMD >= %.0fx scalar:       %.2fx (%s) (BM_Plate means; run BM_SimdRatio for the verdict)\n",
                kTargetSimdSpeedup, scalar->seconds / ds2->seconds,
                verdict(scalar->seconds / ds2->seconds >= kTargetSimdSpeedup));
  }
  if (ds2)
    std::fprintf(out, "   1080p ds2 plate <= %.1f s:  %.3f s (%s)\n", kTargetDs2Seconds, ds2->seconds,
                verdict(ds2->seconds <= kTargetDs2Seconds));
  if (ds1)
    std::fprintf(out, "   1080p ds1 plate <= %.1f s:  %.3f s (%s)\n", kTargetDs1Seconds, ds1->seconds,
                verdict(ds1->seconds <= kTargetDs1Seconds));
  if (const Result* t = find("BM_Terrain/isa:auto/ds:2")) {
    const double share = t->timings.traceCpu / (t->seconds * std::max(1e-9, t->coresUsed));
    std::fprintf(out, "   terrain tracing < %.0f%% of the plate: %.1f%% (%s)\n", 100 * kTargetTraceShare, 100 * share,
                verdict(share < kTargetTraceShare));
  }
  if (gResults.empty()) return;
  const Result* worst = &gResults.front();
  for (const Result& r : gResults)
    if (r.peakMiB > worst->peakMiB) worst = &r;
  std::fprintf(out, "   peak RSS < %.0f MiB:        %.1f MiB in %s (%s), of which %.1f MiB anonymous\n"
              "                              (textures, buffers, heap) and the rest shared-library file pages\n",
              kTargetPeakMiB, worst->peakMiB, worst->name.c_str(), verdict(worst->peakMiB < kTargetPeakMiB),
              worst->peakAnonMiB);
  std::fflush(out);
}

}  // namespace

int main(int argc, char** argv) {
  // Large blocks always mapped, as in a fresh process: glibc raises its mmap threshold
  // after the first large free, and the cases after it then got their plates from the
  // heap, whose ~55 MiB it kept through malloc_trim, so a case's peak depended on the
  // cases before it (the terrain plate read 198-203 MiB here against 176 MiB in a fresh
  // cloudrender).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  // the report goes to stdout beside the console table, to stderr when stdout carries JSON or CSV
  std::FILE* reportOut = stdout;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind("--benchmark_format=", 0) == 0 && std::string(argv[i]) != "--benchmark_format=console")
      reportOut = stderr;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  registerAll();  // the textures are baked by the first case, before its timing
  benchmark::RunSpecifiedBenchmarks();
  printReport(reportOut);
  benchmark::Shutdown();
  return 0;
}
