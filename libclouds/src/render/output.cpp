// The plate's preview: composited over the scene's background (SHADER.md 7).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "render/camera.h"
#include "render/sky.h"
#include "scene/scene_path.h"

namespace clouds {

namespace {

uint8_t toByte(float v) { return uint8_t(std::lround(255.f * std::clamp(std::isnan(v) ? 0.f : v, 0.f, 1.f))); }

}  // namespace

Image8 compositePreview(const Scene& scene, const Plate& plate) {
  const int w = plate.width, h = plate.height;
  const bool transparent = scene.background.kind == BackgroundKind::None;
  Image8 out(w, h, transparent ? 4 : 3);
  if (!plate.beauty.empty()) {  // the terrain's composite, already over its background
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* b = &plate.beauty[(size_t(y) * w + x) * 4];
        for (int k = 0; k < 3; ++k) out.at(x, h - 1 - y, k) = toByte(b[k]);
        if (transparent) out.at(x, h - 1 - y, 3) = toByte(b[3]);
      }
    return out;
  }
  ImageF bgImage;
  if (scene.background.kind == BackgroundKind::Image) {
    try {
      bgImage = readImageF(resolveScenePath(scene.baseDir, scene.background.image));
    } catch (const Error& e) {
      throw Error(std::string("background: ") + e.what());
    }
  }
  const bool sky = scene.background.kind == BackgroundKind::Sky || scene.background.kind == BackgroundKind::Gradient;
  const std::optional<SkyBackdrop> backdrop = sky ? std::optional<SkyBackdrop>(scene) : std::nullopt;
  const CameraFrame cam = makeCameraFrame(scene.camera, w, h);
  // rows in parallel: the analytic sky costs a few transcendental functions per pixel
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const float* px = &plate.rgba[(size_t(y) * w + x) * 4];
      float bg[3] = {0, 0, 0};
      switch (scene.background.kind) {
        case BackgroundKind::Sky:
        case BackgroundKind::Gradient: {
          kernel::Vec3<float> d;
          if (plate.projection == Projection::Pinhole) {
            d = kernel::cameraDirection(cam, (x + 0.5) / w, 1.0 - (y + 0.5) / h);
          } else {  // a sky dome: the sky in the map's own directions
            const Float3 e = envmapDirection(plate.projection, plate.displayWidth, plate.displayHeight, x + plate.x0, y + plate.y0);
            d = {e[0], e[1], e[2]};
          }
          auto c = backdrop->color(d);
          bg[0] = c.x, bg[1] = c.y, bg[2] = c.z;
          break;
        }
        case BackgroundKind::Color:
          for (int k = 0; k < 3; ++k) bg[k] = scene.background.color[k];
          break;
        case BackgroundKind::Image: {
          // nearest texel of the image stretched over the plate (image row 0 = bottom)
          int ix = std::min(bgImage.width - 1, int(int64_t(x) * bgImage.width / w));
          int iy = std::min(bgImage.height - 1, int(int64_t(h - 1 - y) * bgImage.height / h));
          for (int k = 0; k < 3; ++k) bg[k] = bgImage.at(ix, iy, std::min(k, bgImage.channels - 1));
          break;
        }
        case BackgroundKind::None: break;
      }
      const int row = h - 1 - y;  // Image8 row 0 is the bottom
      for (int k = 0; k < 3; ++k) out.at(x, row, k) = toByte(bg[k] * (1.f - px[3]) + px[k]);
      if (transparent) out.at(x, row, 3) = toByte(px[3]);
    }
  });
  return out;
}

}  // namespace clouds
