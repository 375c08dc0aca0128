// Every SIMD width gives the scalar reference's bits (SHADER.md's contract; docs/SIMD.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "clouds/error.h"
#include "clouds/renderer.h"
#include "render/isa.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

// 53 x 29: ragged packets at every width
Scene seedScene() { return test::seedAssetScene(53, 29, 40); }

size_t firstDifference(const std::vector<float>& a, const std::vector<float>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) return i;
  return a.size();
}

/// Compares every width's plate of s with the scalar reference's, which goes to *reference
/// when given.
void expectSameBitsOnEveryIsa(const Scene& s, const char* what, Plate* reference = nullptr) {
  auto t = loadTextures(s);
  RenderOptions o;
  o.isa = Isa::Scalar;
  o.tileSize = 13;
  Plate ref = renderPlate(s, *t, o);
  if (reference) *reference = ref;
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (!isaSupported(isa)) continue;
    o.isa = isa;
    Plate p = renderPlate(s, *t, o);
    ASSERT_EQ(p.rgba.size(), ref.rgba.size());
    size_t d = firstDifference(ref.rgba, p.rgba);
    EXPECT_EQ(d, ref.rgba.size()) << what << " " << isaName(isa) << ": first difference at float " << d << ": "
                                  << ref.rgba[d] << " vs " << p.rgba[d];
    EXPECT_EQ(firstDifference(ref.samples, p.samples), ref.samples.size()) << what << " " << isaName(isa);
    EXPECT_EQ(firstDifference(ref.cloudDistance, p.cloudDistance), ref.cloudDistance.size()) << what << " " << isaName(isa);
  }
}

}  // namespace

// The parity tests compare the widths this CPU can run: one without AVX-512 (this project's
// CI has been both kinds) shows as a skip here rather than passing in silence.
TEST(IsaParity, WidthsThisCpuLacks) {
  std::string lacking;
  Isa widest = Isa::Scalar;
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (isaSupported(isa)) widest = isa;
    else lacking += std::string(lacking.empty() ? "" : ", ") + isaName(isa);
  }
  EXPECT_EQ(resolveIsa(Isa::Auto), widest);  // auto takes the widest kernels the CPU runs
  // asking for kernels the CPU lacks is an error that names them and what it has instead
  const Scene s = test::seedAssetScene(8, 4, 8);
  auto t = loadTextures(s);
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (isaSupported(isa)) continue;
    RenderOptions o;
    o.isa = isa;
    try {
      renderPlate(s, *t, o);
      ADD_FAILURE() << isaName(isa) << " rendered on a CPU without it";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("cannot run the ") + isaName(isa)), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("widest are ") + isaName(widest)), std::string::npos) << what;
    }
  }
  if (!lacking.empty())
    GTEST_SKIP() << "no parity test ran the " << lacking << " kernels: this CPU lacks them "
                 << "(bench/scaling_probe's parity mode checks them on a machine that has them)";
}

TEST(IsaParity, BelowInsideAbove) {
  Scene s = seedScene();
  expectSameBitsOnEveryIsa(s, "below");
  s.camera.position = {0.f, 3000.f, 0.f};
  s.camera.rotation_deg = {0.f, 40.f, 0.f};
  expectSameBitsOnEveryIsa(s, "inside");
  s.camera.position = {0.f, 8000.f, 0.f};
  s.camera.rotation_deg = {35.f, 40.f, 0.f};
  expectSameBitsOnEveryIsa(s, "above");
}

// With a terrain, each packet's depth rays go to Embree (in chunks of its 16-ray packets
// where the kernels' packets are wider): the cloud layers must still be the scalar's.
TEST(IsaParity, TerrainDepth) {
  Scene s = seedScene();
  s.terrain = TerrainParams{};
  Plate ref;
  expectSameBitsOnEveryIsa(s, "terrain", &ref);
  // the view must hold terrain in front of some clouds for the test to mean anything
  const float sky = 100.f * s.camera.far_plane;
  ASSERT_EQ(ref.depth.size(), ref.cloudDistance.size());
  size_t ground = 0;
  for (float d : ref.depth) ground += d < sky;
  EXPECT_GT(ground, ref.depth.size() / 10);
}

TEST(IsaParity, EverySwitch) {
  Scene s = seedScene();
  s.clouds.random_unit_sphere = true;
  s.clouds.slow_lighting = true;
  s.clouds.jitter = Jitter::White;
  s.clouds.frames = 2;
  expectSameBitsOnEveryIsa(s, "random cone, slow lighting, white jitter");
  s.clouds.integration = Integration::Convergent;
  expectSameBitsOnEveryIsa(s, "convergent integration");
  s = seedScene();
  s.clouds.debug_no_curl = true;
  s.clouds.allow_in_clouds = false;
  s.sun.elevation_deg = -12.f;
  expectSameBitsOnEveryIsa(s, "no curl, no in-cloud, sunset");
  s.clouds.debug_no_low_freq = true;
  s.clouds.debug_no_high_freq = true;
  expectSameBitsOnEveryIsa(s, "debug switches");
}

TEST(IsaParity, ShortcutsOff) {
  // big steps off and early termination at 1, alone and together, in both integration modes;
  // weather1 leaves empty sky, so the coverage grid's steps without a weather sample run too
  for (Integration mode : {Integration::Reference, Integration::Convergent}) {
    Scene s = seedScene();
    s.clouds.integration = mode;
    const Plate orig = renderPlate(s, *loadTextures(s));
    s.clouds.big_steps = false;
    expectSameBitsOnEveryIsa(s, "no big steps");
    const Plate small = renderPlate(s, *loadTextures(s));
    s.clouds.early_termination = 1.f;
    expectSameBitsOnEveryIsa(s, "no big steps, no early termination");
    s.clouds.big_steps = true;
    expectSameBitsOnEveryIsa(s, "no early termination");
    s.clouds.early_termination = 0.9f;
    expectSameBitsOnEveryIsa(s, "early termination at 0.9");
    // the switch changed the plate, so the comparisons above are not of the default again
    EXPECT_NE(firstDifference(orig.rgba, small.rgba), orig.rgba.size());
    EXPECT_NE(firstDifference(orig.samples, small.samples), orig.samples.size());
  }
  Scene s = test::seedAssetScene(53, 29, 40);
  s.camera.position = {0.f, 3000.f, 0.f};
  s.camera.rotation_deg = {0.f, 40.f, 0.f};
  s.clouds.big_steps = false;
  s.clouds.early_termination = 1.f;
  expectSameBitsOnEveryIsa(s, "inside, shortcuts off");
}

TEST(IsaParity, LightCutoff) {
  // the approximate skip: hits behind nearly opaque cloud reuse the lane's last cone, in the
  // scalar inline loop and in the deferred batches alike
  for (Integration mode : {Integration::Reference, Integration::Convergent}) {
    Scene s = seedScene();
    s.clouds.integration = mode;
    const Plate orig = renderPlate(s, *loadTextures(s));
    s.clouds.light_cutoff = 0.3f;
    expectSameBitsOnEveryIsa(s, "light cutoff 0.3");
    const Plate cut = renderPlate(s, *loadTextures(s));
    double before = 0, after = 0;
    for (size_t i = 0; i < orig.samples.size(); ++i) before += orig.samples[i], after += cut.samples[i];
    EXPECT_LT(after, before);  // fewer cones...
    for (size_t i = 0; i < orig.rgba.size(); i += 4)  // ...and alpha untouched
      ASSERT_EQ(orig.rgba[i + 3], cut.rgba[i + 3]) << i;
  }
}

TEST(IsaParity, LongMarchesFlushTheDeferredLight) {
  // The SIMD widths keep a packet's hits for its light cones as rows (kernel/deferred_light.h)
  // and resolve them mid-march when the rows run out (64 of them): the colour replayed so far
  // carries over. Inside the layer with 1024 small steps and no early termination, rays hit
  // far more often than that; the samples AOV proves it (6 cone samples per hit, at most
  // 2 march samples per step).
  Scene s = test::seedAssetScene(29, 17, 40);
  s.camera.position = {0.f, 3000.f, 0.f};
  s.camera.rotation_deg = {0.f, 40.f, 0.f};
  s.clouds.integration = Integration::Convergent;
  s.clouds.steps = 1024;
  s.clouds.big_steps = false;
  s.clouds.early_termination = 1.f;
  Plate ref;
  expectSameBitsOnEveryIsa(s, "long marches", &ref);
  float most = 0;
  for (float v : ref.samples) most = std::max(most, v);
  const float hits = (most - 2.f * s.clouds.steps) / 6.f;
  EXPECT_GT(hits, 200.f) << "no ray hit often enough to flush the rows";
  s.clouds.light_cutoff = 0.3f;  // the last cone carries over the flush too
  expectSameBitsOnEveryIsa(s, "long marches, light cutoff");
}

TEST(IsaParity, NaNLobesAndEqualBounds) {
  // HG at g = 1 is 0/0 looking into the sun: max() must drop the NaN lobe on every width
  // (xsimd's != is an ordered compare, so a NaN test written as x != x fails there)
  Scene s = seedScene();
  s.sun.elevation_deg = 90.f;
  s.camera.rotation_deg = {-90.f, 0.f, 0.f};
  s.clouds.hg_g_backward = -1.f;  // backward lobe g = +1
  s.clouds.coverage = 2.f;  // clouds everywhere, so the centre ray (rd = sun exactly) hits
  expectSameBitsOnEveryIsa(s, "g = 1 lobe");
  s.clouds.low_freq_max = s.clouds.low_freq_min;  // remap with equal bounds
  expectSameBitsOnEveryIsa(s, "g = 1 lobe, equal remap bounds");
}

TEST(IsaParity, DownsampledDefaultScene) {
  const Scene s = test::smallDefaultScene(70, 41, 64);
  expectSameBitsOnEveryIsa(s, "default");
}

// The float vocabulary itself, on the values scenes rarely produce: each width's bits
// (NaN payloads included) equal the scalar ones, for every pair of special inputs.
TEST(IsaParity, MathVocabularyOnSpecialValues) {
  const float special[] = {NAN, -NAN, 0.f, -0.f, INFINITY, -INFINITY, 1e-40f, -1e-40f, 1.17549435e-38f,
                           3.4e38f, -3.4e38f, 1e-30f, 0.25f, 0.5f, 0.7f, 1.f, 1.5f, 2.f, -1.f, -0.5f,
                           127.5f, 128.f, -252.5f, 254.f, 300.f, -104.f, 88.8f, 88.9f, 0.34f, 0.36f,
                           1073741824.f, -1073741824.f, 5e9f, 511.f, 512.f, 1023.5f, -1.5f, 499.f, 999.f};
  std::vector<float> x, y;
  for (float a : special)
    for (float b : special) x.push_back(a), y.push_back(b);
  while (x.size() % 16 != 0) x.push_back(0.5f), y.push_back(0.25f);
  const int n = int(x.size());
  auto run = [&](Isa isa) {
    std::vector<float> out(size_t(n) * kMathProbeOps);
    selectMathProbeFunction(isa)(x.data(), y.data(), n, out.data());
    return out;
  };
  const std::vector<float> ref = run(Isa::Scalar);
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (!isaSupported(isa)) continue;
    const std::vector<float> got = run(isa);
    const size_t d = firstDifference(ref, got);
    EXPECT_EQ(d, ref.size()) << isaName(isa) << ": operation " << d / n << " of (" << x[d % n] << ", " << y[d % n]
                             << "): " << ref[d] << " vs " << got[d];
  }
}

// The compile-time variant with the original's switches fixed (kernel/switches.h) gives the
// general kernel's bits, on every ISA, and runs exactly where the switches allow it.
TEST(SwitchVariants, OriginalSwitchesGiveTheGeneralKernelsBits) {
  Scene s = seedScene();
  s.clouds.frames = 2;  // blue jitter, two frames
  auto t = loadTextures(s);
  for (Isa isa : {Isa::Scalar, Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (!isaSupported(isa)) continue;
    RenderOptions o;
    o.isa = isa;
    o.tileSize = 11;
    Plate fixed = renderPlate(s, *t, o);
    o.fixedSwitches = false;
    Plate general = renderPlate(s, *t, o);
    EXPECT_EQ(fixed.kernel, std::string(isaName(isa)) + ", original switches");
    EXPECT_EQ(general.kernel, std::string(isaName(isa)) + ", general");
    EXPECT_EQ(firstDifference(general.rgba, fixed.rgba), general.rgba.size()) << isaName(isa);
    EXPECT_EQ(firstDifference(general.samples, fixed.samples), general.samples.size()) << isaName(isa);
    EXPECT_EQ(firstDifference(general.cloudDistance, fixed.cloudDistance), general.cloudDistance.size()) << isaName(isa);
  }
}

TEST(SwitchVariants, AnyOtherSwitchRunsTheGeneralKernel) {
  const Scene base = test::seedAssetScene(16, 9, 8);
  auto t = loadTextures(base);
  auto kernelOf = [&](const Scene& s) { return renderPlate(s, *t, {}).kernel; };
  ASSERT_NE(kernelOf(base).find("original switches"), std::string::npos);
  std::vector<std::pair<const char*, std::function<void(CloudParams&)>>> flips = {
      {"allow_in_clouds", [](CloudParams& c) { c.allow_in_clouds = false; }},
      {"random_unit_sphere", [](CloudParams& c) { c.random_unit_sphere = true; }},
      {"slow_lighting", [](CloudParams& c) { c.slow_lighting = true; }},
      {"debug_no_low_freq", [](CloudParams& c) { c.debug_no_low_freq = true; }},
      {"debug_no_high_freq", [](CloudParams& c) { c.debug_no_high_freq = true; }},
      {"debug_no_curl", [](CloudParams& c) { c.debug_no_curl = true; }},
      {"sphere_intersection", [](CloudParams& c) { c.sphere_intersection = SphereIntersection::GpuFloat; }},
      {"integration", [](CloudParams& c) { c.integration = Integration::Convergent; }},
      {"big_steps", [](CloudParams& c) { c.big_steps = false; }},
      {"light_cutoff", [](CloudParams& c) { c.light_cutoff = 0.05f; }},
      {"jitter white", [](CloudParams& c) { c.jitter = Jitter::White; }},
      {"jitter off", [](CloudParams& c) { c.jitter = Jitter::Off; }},
  };
  for (const auto& [what, flip] : flips) {
    Scene s = base;
    flip(s.clouds);
    EXPECT_NE(kernelOf(s).find(", general"), std::string::npos) << what;
  }
}
