// Renders a tiny plate through the installed public API only, and writes a PNG preview and
// reads it back (the reading through the installed OpenImageIO plugin); then asks the query
// API (clouds/query.h) for the plate's own rays and checks that it returns the plate's pixels.
#include <clouds/clouds.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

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
  // (a name of this process's own: ctest runs the CMake and the pkg-config consumers at once)
  const auto file = std::filesystem::temp_directory_path() / ("libclouds-consumer-" + std::to_string(getpid()) + ".png");
  clouds::writePng(file, png);
  const bool same = clouds::readImage8(file).texels == png.texels;
  std::filesystem::remove(file);
  std::printf("consumer: PNG round trip %s\n", same ? "ok" : "DIFFERS");
  // the query API: the radiance of the plate's rays is the plate (downsample 1), and density,
  // weather, segments and the sun's transmittance answer over the same batch
  scene.clouds.downsample = 1;
  const clouds::Plate full = clouds::renderPlate(scene, *textures);
  const clouds::CloudQuery query(scene, textures);
  std::vector<int> px, py;
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) px.push_back(x), py.push_back(y);
  const size_t n = px.size();
  std::vector<float> dx(n), dy(n), dz(n), jitter(n * size_t(query.frames())), rgba(4 * n);
  query.cameraRays(px, py, dx, dy, dz, jitter);
  query.radiance({dx, dy, dz, jitter, query.frames()}, {rgba});
  const bool plateBits = std::memcmp(rgba.data(), full.rgba.data(), rgba.size() * sizeof(float)) == 0;
  std::vector<float> x(n), y(n, 2500.f), z(n), density(n), coverage(n), t(n), sun(n);
  for (size_t i = 0; i < n; ++i) x[i] = dx[i] * 8000.f, z[i] = dz[i] * 8000.f;
  query.density({x, y, z}, density);
  query.weather({x, y, z}, {coverage});
  query.transmittance({x, y, z, z, y, x}, {t}, clouds::SegmentRule::Converged, 64);
  query.sunTransmittance({x, y, z}, sun);
  bool finite = true;
  double dense = 0;
  for (size_t i = 0; i < n; ++i) {
    finite = finite && std::isfinite(density[i]) && t[i] >= 0.f && t[i] <= 1.f && sun[i] >= 0.f && sun[i] <= 1.f;
    dense += density[i];
  }
  std::printf("consumer: query (%s) radiance %s the plate, mean density %.4f at 2500 m\n", query.isa(),
              plateBits ? "is" : "DIFFERS FROM", dense / double(n));
  bool refused = false;
  try {
    x[0] = NAN;
    query.density({x, y, z}, density);
  } catch (const clouds::Error& e) {
    refused = std::strstr(e.what(), "x[0] is not finite") != nullptr;
  }
  return plate.width == 32 && alpha > 0 && same && plateBits && finite && refused ? 0 : 1;
}
