// The GPU cross-check proven on a real port: the GLSL port (apps/cloudgpu) renders the suite
// of seed-asset scenes (tests/gpu/scenes) on whatever GL the machine has (Mesa llvmpipe in CI,
// a GPU driver on a GPU machine), and cloudcheck's rules must PASS the correct port on every
// scene and FAIL every porting-mistake variant on the scenes where it shows. Real-GPU frames
// kept in tests/gpu/frames must PASS too.
//
// Environment: CLOUDS_PORT_SUITE_SIZE=WxH (default 240x135, the CI size) renders the suite at
// another size; CLOUDS_PORT_SUITE_OUT=DIR writes one line of metrics per case to
// DIR/port_suite.tsv and the correct port's plates as half-float EXRs; CLOUDS_PORT_SUITE_SCENES=DIR
// reads the scenes from DIR (bench/device/port_run.sh runs it so on a GPU machine).
#include <gtest/gtest.h>

#include <ImfRgbaFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/scene.h"
#include "clouds/textures.h"
#include "egl_context.h"
#include "gl_port.h"

using namespace clouds;

namespace {

const char* kScenes[] = {"below", "inside", "above", "sunset", "weather2-wind", "deck"};

/// Where each porting mistake must FAIL, as measured at 240x135 on llvmpipe (bench/README.md,
/// "GPU port", has the whole matrix, and the H200's). Every variant fails on at least one
/// scene; elsewhere it may pass or warn where it changes little: the blue noise does not
/// matter with jitter off (inside, deck), the driver's mip rounding shows only as the steady
/// offset of the lit stratus deck, the recomputed height fraction not at all in the deck.
const std::set<std::string> kAll = {"below", "inside", "above", "sunset", "weather2-wind", "deck"};
const std::map<std::string, std::set<std::string>> kMustFail = {
    {"hg-4pi", kAll},
    {"mip-driver", {"deck"}},
    {"type-lerp-clamped", {"below", "inside", "above", "sunset", "weather2-wind"}},
    {"blue-noise-v-down", {"below", "above", "sunset"}},
    {"weather-repeat", kAll},
    {"powder-sign", kAll},
    {"half-texel", kAll},
    {"curl-swizzle", {"below", "inside", "above", "deck"}},
    {"steps-unlerped", kAll},
    {"linear-output", kAll},
    {"cone-unscaled", kAll},
    {"height-recomputed", {"below", "inside", "above", "sunset"}},
};

std::pair<int, int> suiteSize() {
  int w = 240, h = 135;
  if (const char* s = std::getenv("CLOUDS_PORT_SUITE_SIZE")) {
    if (std::sscanf(s, "%dx%d", &w, &h) != 2 || w < 1 || h < 1) throw Error("CLOUDS_PORT_SUITE_SIZE: expected WxH, got " + std::string(s));
  }
  return {w, h};
}

std::filesystem::path outDir() {
  const char* d = std::getenv("CLOUDS_PORT_SUITE_OUT");
  return d ? std::filesystem::path(d) : std::filesystem::path();
}

/// One EGL context for the process (a context per test would cost llvmpipe's start-up each time).
cloudgpu::EglContext& context() {
  static std::unique_ptr<cloudgpu::EglContext> ctx = std::make_unique<cloudgpu::EglContext>();
  return *ctx;
}

/// tests/gpu/scenes, or CLOUDS_PORT_SUITE_SCENES (the device bundle's copy, its textures as TGA).
std::filesystem::path sceneDir() {
  const char* d = std::getenv("CLOUDS_PORT_SUITE_SCENES");
  return d ? std::filesystem::path(d) : std::filesystem::path(CLOUDS_SOURCE_DIR) / "tests/gpu/scenes";
}

Scene suiteScene(const std::string& name) {
  Scene s = loadScene(sceneDir() / (name + ".json"));
  const auto [w, h] = suiteSize();
  s.width = w;
  s.height = h;
  return s;
}

/// The suite's verdicts are cloudcheck's defaults; FLIP is left out (it judges nothing).
CheckOptions checkOptions() {
  CheckOptions o;
  o.flip = false;
  return o;
}

CheckPlate asCandidate(Plate&& p) {
  CheckPlate c;
  c.width = p.width;
  c.height = p.height;
  c.rgba = std::move(p.rgba);
  return c;
}

/// The 99.9th percentile of the per-pixel error (the floor's tail, for the benchmark record).
double percentile(std::vector<float> e, double q) {
  if (e.empty()) return 0;
  const size_t k = std::min(e.size() - 1, size_t(q * double(e.size())));
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
  return e[k];
}

void record(const std::string& scene, const std::string& variant, const CheckReport& r, double seconds) {
  const std::filesystem::path dir = outDir();
  if (dir.empty()) return;
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "port_suite.tsv";
  const bool fresh = !std::filesystem::exists(file);
  std::ofstream f(file, std::ios::app);
  if (fresh)
    f << "scene\tvariant\tsize\tverdict\tmean_abs\tp99.9\tmax\tpct_over_0.01\tpct_over_0.02\tisolated\tfragile_pct\t"
         "explained_over_fail\tpct_excess_over_fail\tmax_excess\tsteady_bias\tport_seconds\treason\n";
  f << scene << '\t' << variant << '\t' << r.width << 'x' << r.height << '\t' << verdictName(r.verdict) << '\t'
    << r.all.meanAbs << '\t' << percentile(r.errorMap, 0.999) << '\t' << r.all.maxAbs << '\t' << r.percentOverWarn << '\t'
    << r.percentOverFail << '\t' << r.localisation.classPixels[size_t(ErrorClass::Isolated)] << '\t'
    << r.fragility.fragilePercent << '\t' << r.fragility.explainedOverFail << '\t' << r.fragility.percentExcessOverFail
    << '\t' << r.fragility.maxExcess << '\t' << std::abs(r.fragility.steadyBias) << '\t' << seconds << '\t' << r.reason << '\n';
}

/// The correct port's plate as a half-float RGBA EXR (what tests/gpu/frames keeps of a real GPU).
void writeHalfFrame(const std::filesystem::path& path, const CheckPlate& p) {
  std::vector<Imf::Rgba> px(size_t(p.width) * p.height);
  for (size_t i = 0; i < px.size(); ++i)
    px[i] = Imf::Rgba(p.rgba[i * 4], p.rgba[i * 4 + 1], p.rgba[i * 4 + 2], p.rgba[i * 4 + 3]);
  Imf::RgbaOutputFile out(path.c_str(), p.width, p.height, Imf::WRITE_RGBA, 1, Imath::V2f(0, 0), 1, Imf::INCREASING_Y,
                          Imf::ZIP_COMPRESSION);
  out.setFrameBuffer(px.data(), 1, size_t(p.width));
  out.writePixels(p.height);
}

class PortSuite : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST(PortSuiteVariants, EveryVariantMustFailSomewhere) {
  for (const cloudgpu::BugVariant& b : cloudgpu::bugVariants()) {
    auto it = kMustFail.find(b.name);
    ASSERT_NE(it, kMustFail.end()) << b.name << " has no scene where it must fail";
    EXPECT_FALSE(it->second.empty()) << b.name;
  }
  EXPECT_EQ(kMustFail.size(), cloudgpu::bugVariants().size());
}

TEST_P(PortSuite, CorrectPortPassesEveryVariantFails) {
  const std::string name = GetParam();
  const Scene scene = suiteScene(name);
  auto textures = loadTextures(scene);
  const CheckPlate reference = renderCheckReference(scene);
  ASSERT_FALSE(reference.allowance.empty());
  const std::string renderer = context().description();

  auto render = [&](const std::vector<std::string>& defines, double& seconds) {
    cloudgpu::PortOptions o;
    o.defines = defines;
    cloudgpu::PortTimings t;
    Plate p = cloudgpu::renderPort(scene, *textures, o, renderer, t);
    seconds = t.render;
    return asCandidate(std::move(p));
  };
  double seconds = 0;
  const CheckPlate correct = render({}, seconds);
  const CheckReport ok = comparePlates(reference, correct, checkOptions());
  record(name, "correct", ok, seconds);
  EXPECT_EQ(ok.verdict, CheckVerdict::Pass) << name << " on " << renderer << ": the correct port: " << ok.reason;
  if (!outDir().empty()) writeHalfFrame(outDir() / (name + ".exr"), correct);

  for (const cloudgpu::BugVariant& b : cloudgpu::bugVariants()) {
    const CheckReport r = comparePlates(reference, render({b.define}, seconds), checkOptions());
    record(name, b.name, r, seconds);
    // a variant must change the image where the suite says it fails (no silent no-op variant)
    if (kMustFail.at(b.name).count(name)) {
      EXPECT_EQ(r.verdict, CheckVerdict::Fail) << name << ", --bug " << b.name << " (" << b.what << "): " << r.reason;
    } else {
      // elsewhere it must at least not look better than the correct port
      EXPECT_GE(r.all.meanAbs, ok.all.meanAbs * 0.5) << name << ", --bug " << b.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PortSuite, ::testing::ValuesIn(kScenes),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string s = i.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

/// Frames a real GPU rendered with the correct port (tests/gpu/frames/<scene>.<gpu>.exr, half
/// float, 240x135) pass against the reference this machine renders.
TEST(PortSuiteFrames, RealGpuFramesPass) {
  const std::filesystem::path dir = std::filesystem::path(CLOUDS_SOURCE_DIR) / "tests/gpu/frames";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".exr") continue;
    const std::string file = entry.path().filename().string();
    const std::string scene = file.substr(0, file.find('.'));
    const CheckPlate frame = readCheckPlate(entry.path());
    Scene s = loadScene(sceneDir() / (scene + ".json"));
    s.width = frame.width;
    s.height = frame.height;
    const CheckReport r = comparePlates(renderCheckReference(s), frame, checkOptions());
    EXPECT_EQ(r.verdict, CheckVerdict::Pass) << file << ": " << r.reason;
    ++checked;
  }
  EXPECT_GE(checked, 1) << "no real-GPU frame in " << dir;
}
