// Renders a tiny plate through the installed public API only, and writes a PNG preview and
// reads it back (the reading through the installed OpenImageIO plugin).
#include <clouds/clouds.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

int main() {
  clouds::Scene scene = clouds::defaultScene();
  scene.width = 32;
  scene.height = 18;
  scene.clouds.steps = 16;
  auto textures = clouds::loadTextures(scene);
  clouds::Plate plate = clouds::renderPlate(scene, *textures);
  double alpha = 0;
  for (size_t i = 3; i < plate.rgba.size(); i += 4) alpha += plate.rgba[i];
  std::printf("consumer: %dx%d mean alpha %.4f\n", plate.width, plate.height, alpha / (plate.width * plate.height));
  clouds::Image8 png(plate.width, plate.height, 4);
  for (size_t i = 0; i < png.texels.size(); ++i) png.texels[i] = uint8_t(255.f * std::min(1.f, plate.rgba[i]));
  const auto file = std::filesystem::temp_directory_path() / "libclouds-consumer.png";
  clouds::writePng(file, png);
  const bool same = clouds::readImage8(file).texels == png.texels;
  std::filesystem::remove(file);
  std::printf("consumer: PNG round trip %s\n", same ? "ok" : "DIFFERS");
  return plate.width == 32 && alpha > 0 && same ? 0 : 1;
}
