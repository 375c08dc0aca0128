// Pixel-to-direction mappings of a plate (clouds/renderer.h, Projection): the pinhole camera
// and OpenEXR's two environment-map layouts (ImfEnvmap.h), in double.
#include <cmath>
#include <string>

#include "clouds/error.h"
#include "clouds/renderer.h"
#include "render/camera.h"

namespace clouds {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// OpenEXR's envmap direction (its right-handed frame) to the scene's: x negated.
Float3 toScene(double x, double y, double z) {
  const double len = std::sqrt(x * x + y * y + z * z);
  return {float(-x / len), float(y / len), float(z / len)};
}

void checkLayout(Projection p, int width, int height) {
  if (p == Projection::LatLong && width != 2 * height)
    throw Error("projection latlong needs a 2:1 plate (width = 2 x height), not " + std::to_string(width) + "x" +
                std::to_string(height));
  if (p == Projection::CubeMap && height != 6 * width)
    throw Error("projection cubemap needs a 1:6 plate (height = 6 x width, one face per width), not " +
                std::to_string(width) + "x" + std::to_string(height));
}

}  // namespace

const char* projectionName(Projection p) {
  switch (p) {
    case Projection::Pinhole: return "pinhole";
    case Projection::LatLong: return "latlong";
    case Projection::CubeMap: return "cubemap";
  }
  return "?";
}

Projection parseProjection(const std::string& name) {
  for (Projection p : {Projection::Pinhole, Projection::LatLong, Projection::CubeMap})
    if (name == projectionName(p)) return p;
  throw Error("unknown projection '" + name + "' (expected pinhole, latlong or cubemap)");
}

Float3 envmapDirection(Projection p, int width, int height, double x, double y) {
  checkLayout(p, width, height);
  if (p == Projection::LatLong) {
    // LatLongMap::latLong and direction: the data window's first and last pixel rows and
    // columns lie on the poles and on longitude +-pi
    const double lat = height > 1 ? -kPi * (y / (height - 1) - 0.5) : 0.0;
    const double lon = width > 1 ? -2.0 * kPi * (x / (width - 1) - 0.5) : 0.0;
    return toScene(std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat));
  }
  if (p == Projection::CubeMap) {
    // CubeMap::pixelPosition inverted per face, then CubeMap::direction: a face's edge pixels
    // lie on the cube's edges
    const int n = width;
    int face = int(std::floor((y + 0.5) / n));
    face = face < 0 ? 0 : face > 5 ? 5 : face;
    const double maxX = n - 1, minY = double(face) * n, maxY = minY + n - 1;
    double fx = 0, fy = 0;  // the position in the face
    switch (face) {
      case 0: fx = maxY - y, fy = x; break;         // +X
      case 1: fx = maxY - y, fy = maxX - x; break;  // -X
      case 2: fx = x, fy = maxY - y; break;         // +Y
      case 3: fx = x, fy = y - minY; break;         // -Y
      case 4: fx = maxX - x, fy = maxY - y; break;  // +Z
      default: fx = x, fy = maxY - y; break;        // -Z
    }
    const double a = n > 1 ? fx / (n - 1) * 2 - 1 : 0.0, b = n > 1 ? fy / (n - 1) * 2 - 1 : 0.0;
    switch (face) {
      case 0: return toScene(1, a, b);
      case 1: return toScene(-1, a, b);
      case 2: return toScene(a, 1, b);
      case 3: return toScene(a, -1, b);
      case 4: return toScene(a, b, 1);
      default: return toScene(a, b, -1);
    }
  }
  throw Error("envmapDirection: the pinhole projection is not an environment map");
}

std::vector<float> projectionRays(const Scene& scene, Projection projection) {
  const int W = scene.width, H = scene.height, ds = scene.clouds.downsample;
  if (projection != Projection::Pinhole) checkLayout(projection, W, H);
  const int w = std::max(1, W / ds), h = std::max(1, H / ds);
  std::vector<float> rays(size_t(w) * h * 3);
  const CameraFrame camera = makeCameraFrame(scene.camera, W, H);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* d = &rays[(size_t(y) * w + x) * 3];
      if (projection == Projection::Pinhole) {
        const kernel::Vec3<float> v = kernel::cameraDirection(camera, (x + 0.5) / w, 1.0 - (y + 0.5) / h);
        d[0] = v.x, d[1] = v.y, d[2] = v.z;
        continue;
      }
      // the plate's pixel position at this cloud pixel's centre (the upscale's mapping)
      const double X = (x + 0.5) * double(W) / w - 0.5, Y = (y + 0.5) * double(H) / h - 0.5;
      const Float3 v = envmapDirection(projection, W, H, X, Y);
      d[0] = v[0], d[1] = v[1], d[2] = v[2];
    }
  return rays;
}

}  // namespace clouds
