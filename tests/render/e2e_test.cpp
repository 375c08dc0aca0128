// End to end: the original's textures from ../shared/seed-assets, from below, inside and
// above the layer; properties every plate must have.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "clouds/renderer.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

Scene seedAssetScene() { return test::seedAssetScene(96, 54, 48); }

struct Stats {
  double meanAlpha = 0, coverage = 0;
  int nonFinite = 0, alphaOutOfRange = 0;
};

Stats stats(const Plate& p) {
  Stats st;
  const size_t n = size_t(p.width) * p.height;
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) st.nonFinite += !std::isfinite(p.rgba[i * 4 + k]);
    float a = p.rgba[i * 4 + 3];
    st.alphaOutOfRange += !(a >= 0.f && a <= 1.f);
    st.meanAlpha += a;
    st.coverage += a > 0.05f;
  }
  st.meanAlpha /= n;
  st.coverage /= n;
  return st;
}

}  // namespace

TEST(EndToEnd, SeedAssetsFromBelow) {
  Scene s = seedAssetScene();
  auto t = loadTextures(s);
  Plate p = renderPlate(s, *t);
  Stats st = stats(p);
  EXPECT_EQ(st.nonFinite, 0);
  EXPECT_EQ(st.alphaOutOfRange, 0);
  EXPECT_GT(st.coverage, 0.2);  // a cumulus sky, not an empty one
  EXPECT_LT(st.coverage, 1.0);  // and not a wall
  // colour is premultiplied: rgb <= the lighting bound times alpha
  for (size_t i = 0; i < p.rgba.size(); i += 4) EXPECT_LE(p.rgba[i], 4.f * p.rgba[i + 3] + 1e-5f);
}

TEST(EndToEnd, SeedAssetsInsideAndAbove) {
  Scene s = seedAssetScene();
  auto t = loadTextures(s);
  for (float y : {3000.f, 9000.f}) {
    s.camera.position = {0.f, y, 0.f};
    s.camera.rotation_deg = {y > 5000.f ? 30.f : 0.f, 77.9f, 0.f};
    Plate p = renderPlate(s, *t);
    Stats st = stats(p);
    EXPECT_EQ(st.nonFinite, 0) << y;
    EXPECT_EQ(st.alphaOutOfRange, 0) << y;
    EXPECT_GT(st.coverage, 0.05) << y;
  }
}

TEST(EndToEnd, DefaultsNeedNoFiles) {
  Scene s = test::smallDefaultScene(64, 36, 32);
  auto t = loadTextures(s);
  Plate p = renderPlate(s, *t);
  Stats st = stats(p);
  EXPECT_EQ(st.nonFinite, 0);
  EXPECT_GT(st.coverage, 0.1);
  EXPECT_EQ(p.width, 64);
  EXPECT_EQ(p.rgba.size(), 64u * 36u * 4u);
}
