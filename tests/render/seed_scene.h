// The default scene over the original's textures (../shared/seed-assets), for render tests.
#pragma once
#include "clouds/scene.h"

namespace clouds::test {

/// The view the render tests are tuned on and the benchmarks measure, fixed so that a change
/// of the built-in default's look leaves their thresholds and their logged figures as they
/// are: the demo pitched up 18 degrees at the scattered cumulus of weather seed 23, one frame
/// as the shader renders it.
inline Scene testView() {
  Scene s = demoScene();
  s.camera.rotation_deg = {-18.f, 77.9f, 0.f};
  s.weather.seed = 23;
  return s;
}

/// testView() (its baked textures, downsample 2) at a small size and step count: the quick
/// plate of the render tests.
inline Scene smallDefaultScene(int width, int height, int steps) {
  Scene s = testView();
  s.width = width;
  s.height = height;
  s.clouds.steps = steps;
  return s;
}

/// testView() with every texture the original shipped (the shape stays the baked one:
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
  Scene s = withSeedAssetTextures(testView());
  s.width = width;
  s.height = height;
  s.clouds.steps = steps;
  s.clouds.downsample = 1;
  return s;
}

}  // namespace clouds::test
