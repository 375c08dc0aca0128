// Time-vs-error benchmark of the cloud plate (issue 6, sections 1-2): what each shortcut of
// the original (low resolution + upscale, jitter with N accumulated frames, the light cone
// variants, the march's big steps and early termination, the step count itself) costs in error
// and saves in time, in both integration modes, on six scenes built from a fixed view
// (test::testView(), not the built-in default, so that the logged figures stay comparable). See
// bench/ACCURACY.md.
//
// A plain main() (no Google Benchmark registrations): every point is rendered `--runs` times
// (default 3) with the default RenderOptions (all cores), the median wall time (and the median
// process CPU time, which other work on a shared machine moves far less) is kept and the
// last plate is compared with check.h's comparePlates (RMSE, relMSE, max abs of premultiplied
// RGBA; mean LDR-FLIP over the flat sky) against three references, all "exact" renders
// (family "exact": downsample 1, jitter off, 1 frame, default light, big_steps false,
// early_termination 1, so no shortcut of the march is left):
//   own    - the point's own-mode reference: reference mode: the exact render of the same step
//            count; convergent mode: the exact render at kRefSteps = 1024 steps.
//   common - one reference for every point of a scene: convergent, 1024 steps, exact (the
//            converged integral; used for the verdict).
//   orig   - the original default's exact render: reference mode, 128 steps, exact.
// and, where it is swept, against the point's twin with big_steps false and early_termination 1
// and every other setting the same ("short": the error of the two march shortcuts alone).
// Writes DIR/accuracy.csv (every point), DIR/accuracy.md (summary tables) and prints them.
//
// Points with a clouds.light_cutoff (family "cutoff", or a preset file's) are also compared
// with their twin at light_cutoff 0 ("cut": the error the skipped light cones add).
// Per scene, a reference-convergence check renders the exact convergent image once more at 2048
// and 4096 steps (--refcheck N: up to N steps, 0: off) and compares 256 (the sweep's), 512 and
// 2048 steps with the 1024-step reference, and 4096 with 2048 (DIR/refcheck.csv).
//   bench_accuracy [--out DIR] [--size WxH] [--runs N] [--quick] [--scenes a,b,...] [--match s1,s2,...]
//                  [--preset scenes/presets/NAME.json] [--refcheck 4096]
//   CLOUDS_ACC_SIZE=WxH overrides the default 320x180 as --size does.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <sys/resource.h>

#include "clouds/check.h"
#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/textures.h"
#include "render/seed_scene.h"

namespace {

using namespace clouds;
namespace fs = std::filesystem;

struct NamedScene {
  std::string name;
  Scene scene;
};

std::vector<NamedScene> makeScenes(int w, int h) {
  std::vector<NamedScene> out;
  auto base = [&] {
    Scene s = test::testView();
    s.width = w;
    s.height = h;
    return s;
  };
  {  // the built-in default plate: on the ground, looking up at scattered cumulus
    Scene s = base();
    out.push_back({"below", s});
  }
  {  // inside the layer (1500..5000 m), looking level
    Scene s = base();
    s.camera.position = {-0.063f, 2600.f, 0.2f};
    s.camera.rotation_deg = {-3.f, 77.9f, 0.f};
    out.push_back({"inside", s});
  }
  {  // above the layer, looking down across the cloud tops
    Scene s = base();
    s.camera.position = {-0.063f, 6500.f, 0.2f};
    s.camera.rotation_deg = {30.f, 77.9f, 0.f};
    out.push_back({"above", s});
  }
  {  // sunset: the sun 10 degrees below the horizon, looking toward it
    Scene s = base();
    s.sun.elevation_deg = -10.f;
    s.camera.rotation_deg = {-12.f, s.sun.azimuth_deg, 0.f};
    out.push_back({"sunset", s});
  }
  {  // heavy overcast
    Scene s = base();
    s.clouds.coverage = 1.4f;
    out.push_back({"overcast", s});
  }
  {  // sparse cumulus
    Scene s = base();
    s.clouds.coverage = 0.9f;
    out.push_back({"sparse", s});
  }
  return out;
}

// the step count of the convergent reference (common_, and own_ in convergent mode): far past the
// original's 256 (clouds.steps goes up to kMaxConvergentSteps in convergent mode), so that it is
// converged well below the errors it measures (the reference-convergence check shows how far)
constexpr int kRefSteps = 1024;
static_assert(kRefSteps <= clouds::kMaxConvergentSteps);

struct Config {
  Integration mode = Integration::Reference;
  std::string family;  // "grid", "fine", "light", "exact", "shortcut" or "preset"
  int steps = 128, downsample = 2;
  Jitter jitter = Jitter::Blue;
  int frames = 1;
  bool slow = false, rus = false;
  bool bigSteps = true;            // clouds.big_steps
  float earlyTermination = 0.99f;  // clouds.early_termination
  float lightCutoff = 0.f;         // clouds.light_cutoff (0: off, the original)

  // the render's settings; the family is only where the point came from
  auto settings() const {
    return std::make_tuple(int(mode), steps, downsample, int(jitter), frames, slow, rus, bigSteps, earlyTermination,
                           lightCutoff);
  }
  // the same settings with both march shortcuts off (the "short" twin)
  auto twinSettings() const {
    return std::make_tuple(int(mode), steps, downsample, int(jitter), frames, slow, rus, false, 1.f, lightCutoff);
  }
  // the same settings with light_cutoff 0 (the "cut" twin)
  auto cutTwinSettings() const {
    return std::make_tuple(int(mode), steps, downsample, int(jitter), frames, slow, rus, bigSteps, earlyTermination,
                           0.f);
  }
  /// A point of `family` at these settings, the defaults for the rest.
  static Config at(Integration m, const char* family, int steps, int downsample, Jitter jitter) {
    Config c;
    c.mode = m;
    c.family = family;
    c.steps = steps;
    c.downsample = downsample;
    c.jitter = jitter;
    return c;
  }
  /// The exact render of mode m at `steps` (see isExact).
  static Config exact(Integration m, int steps) {
    Config c = at(m, "exact", steps, 1, Jitter::Off);
    c.bigSteps = false;
    c.earlyTermination = 1.f;
    return c;
  }
  bool operator<(const Config& o) const { return settings() < o.settings(); }
  bool shortcutsOff() const { return !bigSteps && earlyTermination == 1.f; }
  // an exact render: the references are these (ds1, jitter off, default light, no march shortcut)
  bool isExact() const {
    return downsample == 1 && jitter == Jitter::Off && !slow && !rus && shortcutsOff() && lightCutoff == 0.f;
  }
  bool isDefault() const {
    return mode == Integration::Reference && steps == 128 && downsample == 2 && jitter == Jitter::Blue &&
           frames == 1 && !slow && !rus && bigSteps && earlyTermination == 0.99f && lightCutoff == 0.f;
  }
  std::string modeName() const { return mode == Integration::Reference ? "reference" : "convergent"; }
  std::string jitterName() const { return jitter == Jitter::Off ? "off" : jitter == Jitter::Blue ? "blue" : "white"; }
  std::string label() const {
    std::ostringstream o;
    o << modeName() << " s" << steps << " ds" << downsample << " " << jitterName();
    if (jitter != Jitter::Off) o << "x" << frames;
    if (slow) o << " slow";
    if (rus) o << " rus";
    if (!bigSteps) o << " nobig";
    if (earlyTermination != 0.99f) {
      char b[32];
      std::snprintf(b, sizeof b, " et%g", double(earlyTermination));
      o << b;
    }
    if (lightCutoff != 0.f) {
      char b[32];
      std::snprintf(b, sizeof b, " lc%g", double(lightCutoff));
      o << b;
    }
    if (family == "preset") o << " (preset file)";
    return o.str();
  }
};

std::vector<Config> makeConfigs(bool quick) {
  std::vector<Config> cs;
  const std::vector<int> steps = quick ? std::vector<int>{16, 32, 64, 128, 256} : std::vector<int>{16, 32, 64, 128, 256};
  const std::vector<int> dss = {1, 2, 4};
  const std::vector<std::pair<Jitter, int>> jit =
      quick ? std::vector<std::pair<Jitter, int>>{{Jitter::Off, 1}, {Jitter::Blue, 1}, {Jitter::Blue, 4}}
            : std::vector<std::pair<Jitter, int>>{
                  {Jitter::Off, 1}, {Jitter::Blue, 1}, {Jitter::Blue, 2}, {Jitter::Blue, 4}, {Jitter::Blue, 8}};
  for (Integration m : {Integration::Reference, Integration::Convergent})
    for (int s : steps)
      for (int ds : dss)
        for (auto [j, f] : jit) {
          Config c = Config::at(m, "grid", s, ds, j);
          c.frames = f;
          cs.push_back(c);
        }
  // finer step counts where the Pareto front runs: convergent mode, downsample 2 and 4
  for (int s : {24, 48, 96})
    for (int ds : {2, 4})
      for (Jitter j : {Jitter::Off, Jitter::Blue}) {
        cs.push_back(Config::at(Integration::Convergent, "fine", s, ds, j));
      }
  // light cone variants: at the default's ds2 + blue x1 and at the exact ds1 + off (no march
  // shortcut either, so that their own error in reference mode is the light's alone)
  for (Integration m : {Integration::Reference, Integration::Convergent})
    for (int s : {32, 64, 128})
      for (auto [ds, j] : {std::pair{2, Jitter::Blue}, std::pair{1, Jitter::Off}})
        for (auto [slow, rus] : {std::pair{true, false}, std::pair{false, true}, std::pair{true, true}}) {
          if (quick && ds == 1 && s != 128) continue;
          Config c = Config::at(m, "light", s, ds, j);
          c.slow = slow;
          c.rus = rus;
          if (ds == 1) c.bigSteps = false, c.earlyTermination = 1.f;  // exact apart from the light
          cs.push_back(c);
        }
  // the exact renders, both modes, every grid step count: the own references of reference
  // mode and the convergence tables; and the convergent one at kRefSteps, the common reference
  auto exactSteps = steps;
  exactSteps.push_back(kRefSteps);
  for (Integration m : {Integration::Reference, Integration::Convergent})
    for (int s : exactSteps) {
      if (m == Integration::Reference && s > 256) continue;  // the original's range
      cs.push_back(Config::exact(m, s));
    }
  // the march shortcuts: big steps on/off x early termination 0.9 / 0.99 / 1, at reference
  // 128 steps ds1 off and ds2 blue x1 (the default) and at convergent 64 steps ds2 off
  for (auto [m, s, ds, j] : {std::tuple{Integration::Reference, 128, 1, Jitter::Off},
                             std::tuple{Integration::Reference, 128, 2, Jitter::Blue},
                             std::tuple{Integration::Convergent, 64, 2, Jitter::Off}})
    for (bool big : {true, false})
      for (float et : {0.9f, 0.99f, 1.f}) {
        Config c = Config::at(m, "shortcut", s, ds, j);
        c.bigSteps = big;
        c.earlyTermination = et;
        cs.push_back(c);
      }
  // light_cutoff 0.05 / 0.1 / 0.2 (and 0, the twin each is measured against) at the default,
  // at convergent 64 steps ds2 off without big steps (the fast preset's settings) and at the same
  // with ds4 (the quarter preset's)
  for (auto [m, s, ds, j, big] : {std::tuple{Integration::Reference, 128, 2, Jitter::Blue, true},
                                  std::tuple{Integration::Convergent, 64, 2, Jitter::Off, false},
                                  std::tuple{Integration::Convergent, 64, 4, Jitter::Off, false}})
    for (float lc : {0.f, 0.05f, 0.1f, 0.2f}) {
      Config c = Config::at(m, "cutoff", s, ds, j);
      c.bigSteps = big;
      c.lightCutoff = lc;
      cs.push_back(c);
    }
  // references first, so later points find them: the common (convergent kRefSteps) and orig
  // (reference 128) exact renders, the other exact ones, then the shortcut-free twins
  auto rank = [](const Config& c) {
    if (c.isExact() && c.mode == Integration::Convergent && c.steps == kRefSteps) return 0;
    if (c.isExact() && c.mode == Integration::Reference && c.steps == 128) return 1;
    if (c.isExact()) return 2;
    if (c.shortcutsOff()) return 3;
    return 4;
  };
  std::stable_sort(cs.begin(), cs.end(), [&](const Config& a, const Config& b) { return rank(a) < rank(b); });
  // one point per setting (the shortcut family repeats the grid's default-switch points and an
  // exact one): the first family named keeps it
  std::set<Config> seen;
  std::erase_if(cs, [&](const Config& c) { return !seen.insert(c).second; });
  return cs;
}

struct Err {
  double rmse = 0, relMse = 0, maxAbs = 0, flip = 0;
};

Err compare(const CheckPlate& ref, const CheckPlate& cand) {
  CheckReport r = comparePlates(ref, cand);
  return {r.all.rmse, r.all.relMse, r.all.maxAbs, r.meanFlip};
}

struct Row {
  std::string scene;
  Config cfg;
  double time = 0, tmin = 0, tmax = 0, cpu = 0, samplesPerPx = 0;
  Err own, common, orig;
  Err shortcut{NAN, NAN, NAN, NAN};  // against the twin without march shortcuts, where swept
  double twinTime = NAN, twinCpu = NAN, twinSamplesPerPx = NAN;
  Err cut{NAN, NAN, NAN, NAN};  // against the twin with light_cutoff 0 (points with a cutoff only)
  double cutTime = NAN, cutCpu = NAN, cutSamplesPerPx = NAN;
  size_t cutTwin = size_t(-1);  // that twin's row
};

/// A config's means over the scenes against its twin (the same settings with one switch
/// reverted): time and CPU as geometric means of the ratios, samples as the ratio of the sums,
/// the errors against the twin (max: the largest), and the point's own and common errors.
struct TwinAgg {
  Config cfg;
  double logTime = 0, logCpu = 0, samples = 0, twinSamples = 0, rmse = 0, relMse = 0, maxAbs = 0, flip = 0, own = 0,
         common = 0, commonFlip = 0;
  int n = 0;
  void add(const Row& r, const Err& vsTwin, double twinTime, double twinCpu, double twinSamplesPerPx) {
    cfg = r.cfg;
    logTime += std::log(r.time / twinTime);
    logCpu += std::log(r.cpu / twinCpu);
    samples += r.samplesPerPx;
    twinSamples += twinSamplesPerPx;
    rmse += vsTwin.rmse;
    relMse += vsTwin.relMse;
    maxAbs = std::max(maxAbs, vsTwin.maxAbs);
    flip += vsTwin.flip;
    own += r.own.rmse;
    common += r.common.rmse;
    commonFlip += r.common.flip;
    ++n;
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU seconds of the whole process (every render thread), user + system: on a machine shared
// with other work this moves much less than the wall time does
double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

fs::path defaultOutDir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "accuracy_results";
  return exe.parent_path() / "accuracy_results";
}

std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path outDir = defaultOutDir();
  int W = 320, H = 180, runs = 3;
  int refcheckMax = 4096;  // the reference-convergence check's largest step count (0: no check)
  bool quick = false;
  std::set<std::string> only;
  std::vector<std::string> match;
  std::vector<fs::path> presets;  // --preset FILE: its clouds settings as one more config (family "preset")  // --match: keep configs whose label contains one of these (and the references)
  auto parseSize = [&](const std::string& s) {
    if (std::sscanf(s.c_str(), "%dx%d", &W, &H) != 2 || W < 8 || H < 8) {
      std::fprintf(stderr, "bad size '%s' (want WxH)\n", s.c_str());
      std::exit(3);
    }
  };
  if (const char* e = std::getenv("CLOUDS_ACC_SIZE")) parseSize(e);
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(3);
      }
      return argv[++i];
    };
    if (a == "--out") outDir = next();
    else if (a == "--size") parseSize(next());
    else if (a == "--runs") runs = std::max(1, std::atoi(next().c_str()));
    else if (a == "--quick") quick = true;
    else if (a == "--preset") presets.push_back(next());
    else if (a == "--refcheck") refcheckMax = std::atoi(next().c_str());
    else if (a == "--match") {
      std::stringstream ss(next());
      for (std::string t; std::getline(ss, t, ',');) match.push_back(t);
    }
    else if (a == "--scenes") {
      std::stringstream ss(next());
      for (std::string t; std::getline(ss, t, ',');) only.insert(t);
    } else {
      std::fprintf(stderr,
                   "usage: bench_accuracy [--out DIR] [--size WxH] [--runs N] [--quick] [--scenes below,inside,...]\n"
                   "       [--match 'convergent s32 ds2,...' (only configs whose label contains one)]\n"
                   "       [--preset FILE.json (its clouds settings as one more config)]\n"
                   "       [--refcheck N (reference-convergence check up to N steps, 0: off; default 4096)]\n");
      return a == "--help" || a == "-h" ? 0 : 3;
    }
  }
  fs::create_directories(outDir);

  auto scenes = makeScenes(W, H);
  auto configs = makeConfigs(quick);
  for (const auto& pf : presets) {
    const CloudParams pc = loadScene(pf).clouds;
    Config c = Config::at(pc.integration, "preset", pc.steps, pc.downsample, pc.jitter);
    c.frames = pc.temporal ? pc.frames : 1;
    c.slow = pc.slow_lighting;
    c.rus = pc.random_unit_sphere;
    c.bigSteps = pc.big_steps;
    c.earlyTermination = pc.early_termination;
    c.lightCutoff = pc.light_cutoff;
    configs.push_back(c);
    std::printf("preset %s: %s\n", pf.string().c_str(), c.label().c_str());
  }
  // the points with a light cutoff last, so that their twins without one come first
  std::stable_sort(configs.begin(), configs.end(),
                   [](const Config& a, const Config& b) { return (a.lightCutoff > 0) < (b.lightCutoff > 0); });
  if (!match.empty()) {
    auto kept = [&](const Config& c) {
      // the common and orig references and the default always run
      if (c.isExact() && ((c.mode == Integration::Convergent && c.steps == kRefSteps) ||
                          (c.mode == Integration::Reference && c.steps == 128)))
        return true;
      if (c.isDefault() || c.family == "preset") return true;
      for (const auto& m : match)
        if (c.label().find(m) != std::string::npos) return true;
      return false;
    };
    // and the own reference of every kept reference-mode point
    std::set<int> ownSteps;
    for (const Config& c : configs)
      if (kept(c) && c.mode == Integration::Reference) ownSteps.insert(c.steps);
    // and the light_cutoff 0 twin of every kept point with a cutoff
    std::set<decltype(Config{}.settings())> cutTwins;
    for (const Config& c : configs)
      if (kept(c) && c.lightCutoff > 0) cutTwins.insert(c.cutTwinSettings());
    std::erase_if(configs, [&](const Config& c) {
      return !kept(c) && !(c.isExact() && c.mode == Integration::Reference && ownSteps.count(c.steps)) &&
             !cutTwins.count(c.settings());
    });
  }
  const auto textures = loadTextures(scenes.front().scene);
  std::printf("bench_accuracy: %dx%d, %zu configs x %zu scenes, %d runs each, out %s\n", W, H, configs.size(),
              only.empty() ? scenes.size() : only.size(), runs, outDir.string().c_str());

  std::vector<Row> rows;
  struct RefCheck {
    std::string scene;
    int steps, against;
    Err e;
    double time;  // one render of `steps` (s), untimed runs aside
  };
  std::vector<RefCheck> refChecks;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& ns : scenes) {
    if (!only.empty() && !only.count(ns.name)) continue;
    std::map<std::pair<int, int>, CheckPlate> refs;  // (mode, steps) -> the exact render
    std::map<decltype(Config{}.settings()), std::pair<size_t, CheckPlate>> twins;  // shortcut-free plates by settings
    std::vector<std::pair<size_t, CheckPlate>> pending;
    // the plates without a light cutoff that a point with one is measured against
    std::set<decltype(Config{}.settings())> cutNeeded;
    for (const Config& c : configs)
      if (c.lightCutoff > 0) cutNeeded.insert(c.cutTwinSettings());
    std::map<decltype(Config{}.settings()), std::pair<size_t, CheckPlate>> cutTwins;
    auto sceneOf = [&](const Config& c) {
      Scene s = ns.scene;
      s.clouds.integration = c.mode;
      s.clouds.steps = c.steps;
      s.clouds.downsample = c.downsample;
      s.clouds.jitter = c.jitter;
      s.clouds.temporal = true;
      s.clouds.frames = c.frames;
      s.clouds.slow_lighting = c.slow;
      s.clouds.random_unit_sphere = c.rus;
      s.clouds.big_steps = c.bigSteps;
      s.clouds.early_termination = c.earlyTermination;
      s.clouds.light_cutoff = c.lightCutoff;
      return s;
    };
    // The runs of a point are spread over `runs` passes through the scene's configs, so that
    // other work on a shared machine slows every config alike rather than a few in a row.
    std::vector<std::vector<double>> times(configs.size()), cpus(configs.size());
    auto timedRender = [&](size_t k, const Scene& s) {
      const double c0 = processCpuSeconds();
      const auto a = std::chrono::steady_clock::now();
      Plate plate = renderPlate(s, *textures);
      times[k].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      cpus[k].push_back(processCpuSeconds() - c0);
      return plate;
    };
    for (int r = 1; r < runs; ++r)
      for (size_t k = 0; k < configs.size(); ++k) timedRender(k, sceneOf(configs[k]));
    for (size_t k = 0; k < configs.size(); ++k) {  // the last pass keeps the plates
      const Config& c = configs[k];
      const Scene s = sceneOf(c);
      Plate plate = timedRender(k, s);
      CheckPlate cp{plate.width, plate.height, std::move(plate.rgba), s.camera};
      double samples = 0;
      for (float v : plate.samples) samples += v;
      Row row;
      row.scene = ns.name;
      row.cfg = c;
      row.time = median(times[k]);
      row.tmin = *std::min_element(times[k].begin(), times[k].end());
      row.tmax = *std::max_element(times[k].begin(), times[k].end());
      row.cpu = median(cpus[k]);
      row.samplesPerPx = plate.samples.empty() ? 0 : samples / double(plate.samples.size());
      if (c.isExact()) refs[{int(c.mode), c.steps}] = cp;
      // the march shortcuts alone: against the same settings with both switched off (rendered
      // earlier: the shortcut-free points come first)
      if (auto t = twins.find(c.twinSettings()); t != twins.end()) {
        row.shortcut = compare(t->second.second, cp);
        row.twinTime = rows[t->second.first].time;
        row.twinCpu = rows[t->second.first].cpu;
        row.twinSamplesPerPx = rows[t->second.first].samplesPerPx;
      }
      if (c.lightCutoff > 0)
        if (auto t = cutTwins.find(c.cutTwinSettings()); t != cutTwins.end()) {
          row.cut = compare(t->second.second, cp);
          row.cutTime = rows[t->second.first].time;
          row.cutCpu = rows[t->second.first].cpu;
          row.cutSamplesPerPx = rows[t->second.first].samplesPerPx;
          row.cutTwin = t->second.first;
        }
      rows.push_back(row);
      if (c.lightCutoff == 0 && cutNeeded.count(c.settings())) cutTwins[c.settings()] = {rows.size() - 1, cp};
      if (c.shortcutsOff()) {
        twins[c.settings()] = {rows.size() - 1, cp};
        rows.back().shortcut = {0, 0, 0, 0};
        rows.back().twinTime = row.time;
        rows.back().twinCpu = row.cpu;
        rows.back().twinSamplesPerPx = row.samplesPerPx;
      }
      pending.emplace_back(rows.size() - 1, std::move(cp));
      // compare once the references are there (the first two points are the common and orig ones)
      const std::pair<int, int> kc{int(Integration::Convergent), kRefSteps}, ko{int(Integration::Reference), 128};
      if (!refs.count(kc) || !refs.count(ko)) continue;
      for (auto& [i, p] : pending) {
        Row& rr = rows[i];
        const int mm = int(rr.cfg.mode);
        const std::pair<int, int> kown = rr.cfg.mode == Integration::Reference ? std::pair{mm, rr.cfg.steps} : kc;
        if (refs.count(kown)) rr.own = compare(refs.at(kown), p);
        else rr.own = {NAN, NAN, NAN, NAN};  // --match left its own-mode reference out
        rr.common = compare(refs.at(kc), p);
        rr.orig = compare(refs.at(ko), p);
        std::printf("%-8s %-40s %8.4f s  own rmse %.3e flip %.4f  common rmse %.3e flip %.4f\n", rr.scene.c_str(),
                    rr.cfg.label().c_str(), rr.time, rr.own.rmse, rr.own.flip, rr.common.rmse, rr.common.flip);
      }
      pending.clear();
      std::fflush(stdout);
    }
    // ---- reference convergence: is the kRefSteps reference converged? One render each of the
    // exact convergent image at 512, 2048 and 4096 steps (256 from the sweep), against kRefSteps
    // (4096 against 2048).
    if (refcheckMax > 0) {
      std::map<int, CheckPlate> ex;
      std::map<int, double> exTime;
      for (const Row& r : rows)
        if (r.scene == ns.name && r.cfg.isExact() && r.cfg.mode == Integration::Convergent) exTime[r.cfg.steps] = r.time;
      for (auto& [k, p] : refs)
        if (k.first == int(Integration::Convergent)) ex[k.second] = p;
      auto exact = [&](int st) -> const CheckPlate& {
        if (!ex.count(st)) {
          const Scene s = sceneOf(Config::exact(Integration::Convergent, st));
          const auto a = std::chrono::steady_clock::now();
          Plate plate = renderPlate(s, *textures);
          exTime[st] = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
          ex[st] = CheckPlate{plate.width, plate.height, std::move(plate.rgba), s.camera};
        }
        return ex.at(st);
      };
      std::vector<std::pair<int, int>> pairs;
      for (int st : {256, 512, 2048})
        if (st <= refcheckMax) pairs.push_back({st, kRefSteps});
      if (4096 <= refcheckMax) pairs.push_back({4096, 2048});
      for (auto [st, against] : pairs) {
        const CheckPlate& ref = exact(against);
        RefCheck rc{ns.name, st, against, compare(ref, exact(st)), exTime.at(st)};
        refChecks.push_back(rc);
        std::printf("%-8s refcheck convergent exact s%d vs s%d: rmse %.3e max %.3e flip %.5f (%.3f s)\n",
                    ns.name.c_str(), st, against, rc.e.rmse, rc.e.maxAbs, rc.e.flip, rc.time);
        std::fflush(stdout);
      }
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // ---- CSV ----------------------------------------------------------------------------------
  {
    std::ofstream csv(outDir / "accuracy.csv");
    csv << "scene,mode,family,steps,downsample,jitter,frames,slow_lighting,random_unit_sphere,big_steps,"
           "early_termination,light_cutoff,is_default,time_s,time_min_s,time_max_s,cpu_s,samples_per_px,"
           "own_rmse,own_relmse,own_maxabs,own_flip,common_rmse,common_relmse,common_maxabs,common_flip,"
           "orig_rmse,orig_relmse,orig_maxabs,orig_flip,short_rmse,short_relmse,short_maxabs,short_flip,"
           "twin_time_s,twin_cpu_s,cut_rmse,cut_relmse,cut_maxabs,cut_flip,cut_twin_time_s,cut_twin_cpu_s,width,height\n";
    char b[1024];
    for (const Row& r : rows) {
      const Config& c = r.cfg;
      std::snprintf(b, sizeof b,
                    "%s,%s,%s,%d,%d,%s,%d,%d,%d,%d,%g,%g,%d,%.6f,%.6f,%.6f,%.6f,%.2f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,"
                    "%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6f,%.6f,%.6e,%.6e,%.6e,%.6e,%.6f,%.6f,%d,%d\n",
                    r.scene.c_str(), c.modeName().c_str(), c.family.c_str(), c.steps, c.downsample,
                    c.jitterName().c_str(), c.frames, int(c.slow), int(c.rus), int(c.bigSteps),
                    double(c.earlyTermination), double(c.lightCutoff), int(c.isDefault()), r.time, r.tmin, r.tmax, r.cpu, r.samplesPerPx,
                    r.own.rmse, r.own.relMse, r.own.maxAbs, r.own.flip, r.common.rmse, r.common.relMse,
                    r.common.maxAbs, r.common.flip, r.orig.rmse, r.orig.relMse, r.orig.maxAbs, r.orig.flip,
                    r.shortcut.rmse, r.shortcut.relMse, r.shortcut.maxAbs, r.shortcut.flip, r.twinTime, r.twinCpu,
                    r.cut.rmse, r.cut.relMse, r.cut.maxAbs, r.cut.flip, r.cutTime, r.cutCpu, W, H);
      csv << b;
    }
  }

  // ---- summary across scenes ------------------------------------------------------------------
  // Per config: time ratio to the default (geometric mean over scenes) and, per error metric on
  // the common and the orig reference, the worst ratio to the default's error over the scenes.
  std::vector<std::string> sceneNames;
  for (const Row& r : rows)
    if (std::find(sceneNames.begin(), sceneNames.end(), r.scene) == sceneNames.end()) sceneNames.push_back(r.scene);
  std::map<std::string, const Row*> def;
  for (const Row& r : rows)
    if (r.cfg.isDefault()) def[r.scene] = &r;
  struct Agg {
    Config cfg;
    double timeRatio = 0, meanTime = 0;
    double worstRmseC = 0, worstFlipC = 0, worstRmseO = 0, worstFlipO = 0;
    double meanRmseC = 0, meanFlipC = 0;
    int n = 0;
  };
  std::map<Config, Agg> agg;
  auto ratio = [](double a, double b) { return b > 0 ? a / b : (a > 0 ? 1e9 : 1.0); };
  for (const Row& r : rows) {
    const Row* d = def.at(r.scene);
    Agg& a = agg[r.cfg];
    a.cfg = r.cfg;
    a.timeRatio += std::log(r.time / d->time);
    a.meanTime += r.time;
    a.meanRmseC += r.common.rmse;
    a.meanFlipC += r.common.flip;
    a.worstRmseC = std::max(a.worstRmseC, ratio(r.common.rmse, d->common.rmse));
    a.worstFlipC = std::max(a.worstFlipC, ratio(r.common.flip, d->common.flip));
    a.worstRmseO = std::max(a.worstRmseO, ratio(r.orig.rmse, d->orig.rmse));
    a.worstFlipO = std::max(a.worstFlipO, ratio(r.orig.flip, d->orig.flip));
    ++a.n;
  }
  std::vector<Agg> aggs;
  for (auto& [k, a] : agg) {
    a.timeRatio = std::exp(a.timeRatio / a.n);
    a.meanTime /= a.n;
    a.meanRmseC /= a.n;
    a.meanFlipC /= a.n;
    aggs.push_back(a);
  }
  std::sort(aggs.begin(), aggs.end(), [](const Agg& a, const Agg& b) { return a.timeRatio < b.timeRatio; });
  // Pareto front of (time ratio, mean common RMSE): no other config is both faster and better.
  std::vector<const Agg*> front;
  double best = 1e300;
  for (const Agg& a : aggs)
    if (a.meanRmseC < best) {
      best = a.meanRmseC;
      front.push_back(&a);
    }

  std::ostringstream md;
  md << "# bench_accuracy results\n\n" << W << "x" << H << ", " << runs << " runs per point (median), "
     << rows.size() << " points, " << fmt(total, 3) << " s in all.\n\n";
  md << "## The original default per scene (reference mode, 128 steps, downsample 2, blue jitter, 1 frame)\n\n";
  md << "| scene | time s | own RMSE | own FLIP | common RMSE | common relMSE | common max | common FLIP | orig RMSE | orig FLIP |\n";
  md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& sn : sceneNames) {
    const Row* d = def.at(sn);
    md << "| " << sn << " | " << fmt(d->time) << " | " << fmt(d->own.rmse) << " | " << fmt(d->own.flip) << " | "
       << fmt(d->common.rmse) << " | " << fmt(d->common.relMse) << " | " << fmt(d->common.maxAbs) << " | "
       << fmt(d->common.flip) << " | " << fmt(d->orig.rmse) << " | " << fmt(d->orig.flip) << " |\n";
  }
  auto aggRow = [&](const Agg& a) {
    std::ostringstream o;
    o << "| " << a.cfg.label() << (a.cfg.isDefault() ? " **(default)**" : "") << " | " << fmt(a.meanTime) << " | "
      << fmt(a.timeRatio, 3) << " | " << fmt(a.meanRmseC) << " | " << fmt(a.meanFlipC) << " | "
      << fmt(a.worstRmseC, 3) << " | " << fmt(a.worstFlipC, 3) << " | " << fmt(a.worstRmseO, 3) << " | "
      << fmt(a.worstFlipO, 3) << " |\n";
    return o.str();
  };
  const std::string head =
      "| config | mean time s | time / default (geomean) | mean common RMSE | mean common FLIP | worst common "
      "RMSE / default | worst common FLIP / default | worst orig RMSE / default | worst orig FLIP / default |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  md << "\n## Pareto front over all scenes (time ratio vs mean common RMSE)\n\n" << head;
  bool defaultOnFront = false;
  for (const Agg* a : front) {
    md << aggRow(*a);
    defaultOnFront |= a->cfg.isDefault();
  }
  if (!defaultOnFront)
    for (const Agg& a : aggs)
      if (a.cfg.isDefault()) md << aggRow(a);
  const Agg* defAgg = nullptr;
  for (const Agg& a : aggs)
    if (a.cfg.isDefault()) defAgg = &a;
  auto table = [&](const std::string& title, auto ok) {
    md << "\n## " << title << "\n\n" << head;
    int n = 0;
    for (const Agg& a : aggs)
      if (a.timeRatio <= 0.25 && ok(a) && n < 15) {
        md << aggRow(a);
        ++n;
      }
    if (!n) md << "| (none) | | | | | | | | |\n";
    // the nearest misses: the fastest configs at or under the default's mean errors
    md << "\nFastest configurations at or under the default's error (any time):\n\n" << head;
    n = 0;
    for (const Agg& a : aggs)
      if (ok(a) && !a.cfg.isDefault() && n < 8) {
        md << aggRow(a);
        ++n;
      }
  };
  table("Quarter-time candidates: time <= 0.25 x default, mean common RMSE and mean common FLIP <= the default's",
        [&](const Agg& a) { return a.meanRmseC <= defAgg->meanRmseC && a.meanFlipC <= defAgg->meanFlipC; });
  table("Quarter-time candidates, strict: common RMSE and FLIP <= the default's in every scene",
        [&](const Agg& a) { return a.worstRmseC <= 1 && a.worstFlipC <= 1; });
  table("Quarter-time candidates on the orig reference (reference mode, 128 steps, ds1, jitter off), every scene",
        [&](const Agg& a) { return a.worstRmseO <= 1 && a.worstFlipO <= 1; });

  // ---- the march shortcuts: each point against its twin with big steps off and no early
  // termination (same everything else): time and samples saved, error added -----------------
  {
    std::map<Config, TwinAgg> sa;
    for (const Row& r : rows) {
      if (std::isnan(r.shortcut.rmse)) continue;
      // the shortcut family's three bases (grid, exact and default points included: the
      // de-duplication kept those families for some of its settings)
      const bool base = (r.cfg.mode == Integration::Reference && r.cfg.steps == 128 &&
                         ((r.cfg.downsample == 1 && r.cfg.jitter == Jitter::Off) ||
                          (r.cfg.downsample == 2 && r.cfg.jitter == Jitter::Blue && r.cfg.frames == 1))) ||
                        (r.cfg.mode == Integration::Convergent && r.cfg.steps == 64 && r.cfg.downsample == 2 &&
                         r.cfg.jitter == Jitter::Off);
      if (!base || r.cfg.slow || r.cfg.rus) continue;
      sa[r.cfg].add(r, r.shortcut, r.twinTime, r.twinCpu, r.twinSamplesPerPx);
    }
    md << "\n## The march shortcuts: each point against the same settings with big steps off and early "
          "termination 1 (means over the scenes; time: geometric mean of the ratio; max: largest over the scenes)\n\n";
    md << "| config | big steps | early termination | time / shortcut-free | CPU time / shortcut-free | samples/px / "
          "shortcut-free | short RMSE | short relMSE | short max | short FLIP | own RMSE | common RMSE | common FLIP |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (auto& [k, a] : sa) {
      const double n = a.n;
      char et[32];
      std::snprintf(et, sizeof et, "%g", double(a.cfg.earlyTermination));
      md << "| " << a.cfg.label() << " | " << (a.cfg.bigSteps ? "on" : "off") << " | " << et << " | "
         << fmt(std::exp(a.logTime / n), 3) << " | " << fmt(std::exp(a.logCpu / n), 3) << " | " << fmt(a.samples / a.twinSamples, 3) << " | " << fmt(a.rmse / n)
         << " | " << fmt(a.relMse / n) << " | " << fmt(a.maxAbs, 3) << " | " << fmt(a.flip / n) << " | "
         << fmt(a.own / n) << " | " << fmt(a.common / n) << " | " << fmt(a.commonFlip / n) << " |\n";
    }
  }

  // ---- light_cutoff: each point with a cutoff against the same settings with light_cutoff 0 --
  {
    std::map<Config, TwinAgg> ca;
    std::map<Config, std::pair<double, double>> twinCommon;  // the twins' common RMSE and FLIP, summed
    for (const Row& r : rows) {
      if (r.cutTwin == size_t(-1)) continue;
      ca[r.cfg].add(r, r.cut, r.cutTime, r.cutCpu, r.cutSamplesPerPx);
      twinCommon[r.cfg].first += rows[r.cutTwin].common.rmse;
      twinCommon[r.cfg].second += rows[r.cutTwin].common.flip;
    }
    md << "\n## light_cutoff: each point against the same settings with light_cutoff 0 (means over the scenes; "
          "time: geometric mean of the ratio; max: largest over the scenes)\n\n";
    md << "| config | time / cutoff 0 | CPU time / cutoff 0 | samples/px / cutoff 0 | cut RMSE | cut relMSE | cut max "
          "| cut FLIP | common RMSE (cutoff 0) | common FLIP (cutoff 0) |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    if (ca.empty()) md << "| (none swept) | | | | | | | | | |\n";
    for (auto& [k, a] : ca) {
      const double n = a.n;
      md << "| " << a.cfg.label() << " | " << fmt(std::exp(a.logTime / n), 3) << " | " << fmt(std::exp(a.logCpu / n), 3)
         << " | " << fmt(a.samples / a.twinSamples, 3) << " | " << fmt(a.rmse / n) << " | " << fmt(a.relMse / n)
         << " | " << fmt(a.maxAbs, 3) << " | " << fmt(a.flip / n) << " | " << fmt(a.common / n) << " ("
         << fmt(twinCommon[k].first / n) << ") | " << fmt(a.commonFlip / n) << " (" << fmt(twinCommon[k].second / n)
         << ") |\n";
    }
  }

  // ---- the reference's own convergence ---------------------------------------------------------
  if (!refChecks.empty()) {
    md << "\n## Reference convergence: exact convergent renders against the " << kRefSteps
       << "-step reference (4096 against 2048)\n\n";
    md << "| scene | steps | against | RMSE | max abs | FLIP | time s (one render) |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& rc : refChecks)
      md << "| " << rc.scene << " | " << rc.steps << " | " << rc.against << " | " << fmt(rc.e.rmse, 3) << " | "
         << fmt(rc.e.maxAbs, 3) << " | " << fmt(rc.e.flip, 3) << " | " << fmt(rc.time, 3) << " |\n";
    std::ofstream f(outDir / "refcheck.csv");
    f << "scene,steps,against,rmse,relmse,maxabs,flip,time_s,width,height\n";
    for (const auto& rc : refChecks)
      f << rc.scene << "," << rc.steps << "," << rc.against << "," << rc.e.rmse << "," << rc.e.relMse << ","
        << rc.e.maxAbs << "," << rc.e.flip << "," << rc.time << "," << W << "," << H << "\n";
  }

  // ---- convergence of the convergent mode: exact renders (ds1, jitter off, no march shortcut)
  // against kRefSteps ------------------------------------------------------------------------
  md << "\n## Convergent mode: error against " << kRefSteps
     << " steps (exact renders: downsample 1, jitter off, no big steps, no early termination; slope over 16-256)\n\n";
  md << "| scene | RMSE 16 | 32 | 64 | 128 | 256 | slope log RMSE / log steps | monotonic |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  auto convRow = [&](const std::string& label, Integration mode, auto errOf) {
    for (const auto& sn : sceneNames) {
      std::vector<double> xs, ys;
      for (const Row& r : rows)
        if (r.scene == sn && r.cfg.mode == mode && r.cfg.family == "exact" && r.cfg.steps <= 256) {
          xs.push_back(std::log(double(r.cfg.steps)));
          ys.push_back(errOf(r));
        }
      bool mono = true;
      for (size_t i = 1; i < ys.size(); ++i) mono &= ys[i] < ys[i - 1];
      double mx = 0, my = 0;
      for (size_t i = 0; i < xs.size(); ++i) mx += xs[i], my += std::log(ys[i]);
      mx /= xs.size();
      my /= xs.size();
      double sxy = 0, sxx = 0;
      for (size_t i = 0; i < xs.size(); ++i) sxy += (xs[i] - mx) * (std::log(ys[i]) - my), sxx += (xs[i] - mx) * (xs[i] - mx);
      md << "| " << sn << label;
      for (double y : ys) md << " | " << fmt(y, 3);
      md << " | " << fmt(sxy / sxx, 3) << " | " << (mono ? "yes" : "NO") << " |\n";
    }
  };
  convRow("", Integration::Convergent, [](const Row& r) { return r.common.rmse; });
  md << "\nThe same in mean FLIP:\n\n";
  md << "| scene | FLIP 16 | 32 | 64 | 128 | 256 | slope | monotonic |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  convRow(" (FLIP)", Integration::Convergent, [](const Row& r) { return r.common.flip; });
  md << "\nFor contrast, reference mode against the same convergent " << kRefSteps
     << "-step render (it converges to a different image):\n\n";
  md << "| scene | RMSE 16 | 32 | 64 | 128 | 256 | slope | monotonic |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  convRow(" (reference mode)", Integration::Reference, [](const Row& r) { return r.common.rmse; });

  {
    std::ofstream f(outDir / "accuracy.md");
    f << md.str();
  }
  std::printf("\n%s\nwrote %s and %s\n", md.str().c_str(), (outDir / "accuracy.csv").string().c_str(),
              (outDir / "accuracy.md").string().c_str());
  return 0;
}
