// Plate-wide skips change no bit of the result (render/plan.cpp).
#include <gtest/gtest.h>

#include <cstring>

#include "kernel/march.h"
#include "kernel/uniforms.h"
#include "render/camera.h"
#include "render/plan.h"
#include "render/texture_views.h"

using namespace clouds;
using namespace clouds::kernel;
using L = ScalarLanes;

namespace {

void expectSkipsChangeNothing(const Scene& s, bool expectHighSkip, bool expectLightSkip) {
  auto t = loadTextures(s);
  ShaderUniforms u = computeUniforms(s);
  PaddedTextures storage;
  ShaderTextures tx = makeShaderTextures(*t, storage);
  std::vector<uint8_t> grid;
  MarchPlan plan = makeMarchPlan(u, *t, grid);
  EXPECT_EQ(plan.highLayer == 0, expectHighSkip);
  EXPECT_EQ(plan.lightMarch == 0, expectLightSkip);
  EXPECT_TRUE(plan.densityBound.enabled);  // (MarchPlan{} below has it off)
  CameraFrame cam = makeCameraFrame(s.camera, 64, 36);
  int differing = 0, nonZero = 0;
  for (int y = 0; y < 36; y += 3) {
    for (int x = 0; x < 64; x += 3) {
      RayInput<L> in{cameraDirection(cam, (x + 0.5) / 64, 1.0 - (y + 0.5) / 36), 0.f, 100.f * u.farPlane, true};
      RayOutput<L> full = shadePixel<L>(u, tx, in, MarchPlan{});  // no skips at all
      RayOutput<L> skipped = shadePixel<L>(u, tx, in, plan);
      differing += std::memcmp(&full.rgba, &skipped.rgba, sizeof full.rgba) != 0;
      nonZero += full.rgba.w > 0.f;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(nonZero, 10);  // the comparison covered clouds, not only empty sky
}

}  // namespace

TEST(MarchPlan, NightSkyAndNoHighLayerSkipExactly) {
  Scene s = defaultScene();
  s.sun.elevation_deg = -40.f;  // ramp 0: SunLightFactor 0
  s.clouds.coverage_high = 0.f; // CoverageHigh 1: no weather texel reaches it
  expectSkipsChangeNothing(s, true, true);
}

TEST(MarchPlan, DaylightSkipsNothing) {
  Scene s = defaultScene();
  expectSkipsChangeNothing(s, false, false);
  s.sun.elevation_deg = -40.f;
  s.clouds.hg_g_forward = 1.f;  // a NaN lobe: direct could be NaN * 0, so no skip
  expectSkipsChangeNothing(s, false, false);
}

TEST(MarchPlan, SkipsAreExactWithTheShortcutsOff) {
  // without big steps and early termination the grid's empty steps advance by 1, as the
  // weather-sampled ones do
  Scene s = defaultScene();
  s.clouds.big_steps = false;
  expectSkipsChangeNothing(s, false, false);
  s.clouds.early_termination = 1.f;
  expectSkipsChangeNothing(s, false, false);
  s.sun.elevation_deg = -40.f;
  s.clouds.coverage_high = 0.f;
  expectSkipsChangeNothing(s, true, true);
}

TEST(MarchPlan, CoverageGridIsConservative) {
  // wherever the grid says "empty", the weather sample agrees, at random points and wind
  Scene s = defaultScene();
  s.baseDir = CLOUDS_SEED_ASSETS;
  s.textures.weather = "weather3.png";  // a hand-made map with sharp edges, not a power of two
  auto t = loadTextures(s);
  PaddedTextures storage;
  ShaderTextures tx = makeShaderTextures(*t, storage);
  std::vector<uint8_t> grid;
  uint32_t state = 12345;
  auto rnd = [&] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / float(1 << 24);
  };
  int sure = 0, notSure = 0;
  for (float coverage : {0.6f, 1.05f, 1.4f}) {
    s.clouds.coverage = coverage;
    s.time_s = 1000.f * rnd();
    ShaderUniforms u = computeUniforms(s);
    MarchPlan plan = makeMarchPlan(u, *t, grid);
    for (int i = 0; i < 200000; ++i) {
      Vec3<float> p{(rnd() - 0.5f) * 120000.f, 2000.f, (rnd() - 0.5f) * 120000.f};
      if (surelyEmpty<L>(u, tx, plan.coverageGrid, p)) {
        ++sure;
        ASSERT_LE(sampleWeather<L>(u, tx, p).coverage, 0.1f) << p.x << " " << p.z;
      } else {
        ++notSure;
      }
    }
  }
  EXPECT_GT(sure, 1000);  // the grid does prove emptiness somewhere
  EXPECT_GT(notSure, 1000);
}
