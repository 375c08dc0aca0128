// RenderOptions::crop: a box of the plate has, pixel for pixel and layer for layer, the bits of
// the whole plate, for any box, downsample and terrain; and its parts tile the frame.
#include <gtest/gtest.h>

#include <cstring>

#include "clouds/error.h"
#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/textures.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

/// Every layer of `part` equals the box [x0, x0 + w) x [y0, y0 + h) of `whole`, bit for bit.
void expectBoxOf(const Plate& whole, const Plate& part, const char* what) {
  ASSERT_EQ(part.displayWidth, whole.width) << what;
  ASSERT_EQ(part.displayHeight, whole.height) << what;
  auto layer = [&](const std::vector<float>& a, const std::vector<float>& b, int channels, const char* name) {
    ASSERT_EQ(b.size(), size_t(part.width) * part.height * channels) << what << " " << name;
    for (int y = 0; y < part.height; ++y) {
      const float* w = a.data() + (size_t(part.y0 + y) * whole.width + part.x0) * channels;
      const float* p = b.data() + size_t(y) * part.width * channels;
      ASSERT_EQ(std::memcmp(w, p, size_t(part.width) * channels * sizeof(float)), 0)
          << what << " " << name << ": row " << part.y0 + y;
    }
  };
  layer(whole.rgba, part.rgba, 4, "rgba");
  layer(whole.volumeAlpha, part.volumeAlpha, 1, "volumeAlpha");
  layer(whole.cloudDistance, part.cloudDistance, 1, "cloudDistance");
  layer(whole.samples, part.samples, 1, "samples");
  if (!whole.beauty.empty()) {
    layer(whole.beauty, part.beauty, 4, "beauty");
    layer(whole.depth, part.depth, 1, "depth");
    layer(whole.cloudShadow, part.cloudShadow, 1, "cloudShadow");
  }
}

void expectCropsMatch(const Scene& s, const char* what) {
  auto textures = loadTextures(s);
  const Plate whole = renderPlate(s, *textures);
  const int w = s.width, h = s.height;
  // odd boxes: a corner, a strip through the middle, the frame's far edge, one pixel
  const RenderOptions::PixelBox boxes[] = {
      {0, 0, w / 3, h / 2}, {w / 3, 0, w / 3 + 7, h}, {w - 5, h - 9, w, h}, {w / 2, h / 2, w / 2 + 1, h / 2 + 1}};
  Plate reused;  // a plate reused across crops of other sizes, as a farm task renders them
  for (const RenderOptions::PixelBox& b : boxes) {
    RenderOptions o;
    o.crop = b;
    o.tileSize = 5;  // tiles that straddle the box's edges
    renderPlate(s, *textures, reused, o);
    EXPECT_EQ(reused.x0, b.x0);
    EXPECT_EQ(reused.y0, b.y0);
    EXPECT_EQ(reused.width, b.x1 - b.x0);
    EXPECT_EQ(reused.height, b.y1 - b.y0);
    expectBoxOf(whole, reused, what);
  }
}

}  // namespace

TEST(Crop, EveryBoxHasTheWholePlatesBits) {
  Scene s = test::seedAssetScene(61, 37, 24);
  s.clouds.downsample = 1;
  expectCropsMatch(s, "downsample 1");
  s.clouds.downsample = 2;
  expectCropsMatch(s, "downsample 2");
  s.clouds.downsample = 3;  // a plate size that does not divide
  expectCropsMatch(s, "downsample 3");
  s.clouds.frames = 3;
  s.clouds.temporal = true;
  expectCropsMatch(s, "three frames");
}

TEST(Crop, WithTerrain) {
  Scene s = test::smallDefaultScene(48, 27, 16);
  s.terrain = TerrainParams{};
  expectCropsMatch(s, "terrain");
}

TEST(Crop, BoxOutsideThePlateIsAnError) {
  const Scene s = test::seedAssetScene(16, 9, 8);
  auto textures = loadTextures(s);
  RenderOptions o;
  o.crop = {10, 0, 17, 9};
  try {
    renderPlate(s, *textures, o);
    ADD_FAILURE() << "rendered a box past the plate's edge";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not inside the 16x9 plate"), std::string::npos) << e.what();
  }
}
