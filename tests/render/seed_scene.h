// The default scene over the original's textures (../shared/seed-assets), for render tests.
#pragma once
#include "clouds/scene.h"

namespace clouds::test {

/// defaultScene() (its baked textures, downsample 2) at a small size and step count: the
/// quick plate of the render tests.
inline Scene smallDefaultScene(int width, int height, int steps) {
  Scene s = defaultScene();
  s.width = width;
  s.height = height;
  s.clouds.steps = steps;
  return s;
}

/// defaultScene() with every texture the original shipped (the shape stays the baked one:
/// the original's is not in the seed assets), at a small size with downsample 1.
/// `s` reading every texture the original shipped but the shape (CLOUDS_SEED_ASSETS).
inline Scene withSeedAssetTextures(Scene s) {
  s.baseDir = CLOUDS_SEED_ASSETS;
  s.textures.weather = "weather1.png";
  s.textures.detail = "noiseErosionPacked.bytes";
  s.textures.curl = "curlNoise.tga";
  s.textures.blue_noise = "blueNoise.png";
  s.textures.alto = "wispyClouds.jpg";
  return s;
}

inline Scene seedAssetScene(int width, int height, int steps) {
  Scene s = withSeedAssetTextures(defaultScene());
  s.width = width;
  s.height = height;
  s.clouds.steps = steps;
  s.clouds.downsample = 1;
  return s;
}

}  // namespace clouds::test
