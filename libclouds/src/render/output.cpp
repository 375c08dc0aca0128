// The plate's preview: composited over the scene's background (SHADER.md 7).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "render/camera.h"
#include "render/sky.h"
#include "scene/scene_path.h"

namespace clouds {

namespace {

uint8_t toByte(float v) { return uint8_t(std::lround(255.f * std::clamp(std::isnan(v) ? 0.f : v, 0.f, 1.f))); }

/// The analytic sky's haze (its double-precision model, a few pow, exp and cos per pixel: as
/// long as the render of a one-frame plate) at the pixel centres of every kGridStep-th column
/// and row of a pinhole frame, the last column and row included, for bilinear interpolation in
/// between. The haze varies over degrees, a grid cell spans a fraction of one (0.1 degrees at
/// 1080p and 60 degrees of field of view): the preview's bytes move by at most one step
/// (tests/render/sky_test.cpp). The sun's disc, sharp-edged, and the sky near the horizon
/// are per pixel.
class HazeGrid {
 public:
  static constexpr int kGridStep = 4;
  /// Near the horizon the model steepens (its exp(B / cos theta) term) and bends into the
  /// ground haze below it: directions under this height (about 6 degrees up) take the
  /// per-pixel sky.
  static constexpr float kMinY = 0.1f;

  HazeGrid(const SkyBackdrop& sky, const CameraFrame& cam, int w, int h)
      : w_(w), h_(h), nx_(nodes(w)), ny_(nodes(h)), haze_(size_t(nx_) * ny_) {
    tbb::parallel_for(0, ny_, [&](int j) {
      for (int i = 0; i < nx_; ++i)
        haze_[size_t(j) * nx_ + i] = sky.haze(direction(cam, coord(i, w_), coord(j, h_), w_, h_));
    });
  }

  static kernel::Vec3<float> direction(const CameraFrame& cam, int x, int y, int w, int h) {
    return kernel::cameraDirection(cam, (x + 0.5) / w, 1.0 - (y + 0.5) / h);
  }

  kernel::Vec3<float> at(int x, int y) const {
    const int i = std::min(x / kGridStep, nx_ - 2), j = std::min(y / kGridStep, ny_ - 2);
    const int x0 = coord(i, w_), x1 = coord(i + 1, w_), y0 = coord(j, h_), y1 = coord(j + 1, h_);
    const float fx = float(x - x0) / float(x1 - x0), fy = float(y - y0) / float(y1 - y0);
    const auto& a = haze_[size_t(j) * nx_ + i], &b = haze_[size_t(j) * nx_ + i + 1];
    const auto& c = haze_[size_t(j + 1) * nx_ + i], &d = haze_[size_t(j + 1) * nx_ + i + 1];
    auto lerp = [](float p, float q, float t) { return p + (q - p) * t; };
    return {lerp(lerp(a.x, b.x, fx), lerp(c.x, d.x, fx), fy), lerp(lerp(a.y, b.y, fx), lerp(c.y, d.y, fx), fy),
            lerp(lerp(a.z, b.z, fx), lerp(c.z, d.z, fx), fy)};
  }

 private:
  // nodes at 0, k, 2k, ... and at n - 1 (at least two, so that every pixel has a cell)
  static int nodes(int n) { return std::max(2, (n - 1 + kGridStep - 1) / kGridStep + 1); }
  static int coord(int i, int n) { return std::min(i * kGridStep, std::max(n - 1, 1)); }

  int w_, h_, nx_, ny_;
  std::vector<kernel::Vec3<float>> haze_;
};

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
  std::optional<HazeGrid> grid;
  if (backdrop && backdrop->analytic() && plate.projection == Projection::Pinhole) grid.emplace(*backdrop, cam, w, h);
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
            d = HazeGrid::direction(cam, x, y, w, h);
            if (grid && d.y > HazeGrid::kMinY) {
              auto c = backdrop->withDisc(grid->at(x, y), d);
              bg[0] = c.x, bg[1] = c.y, bg[2] = c.z;
              break;
            }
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
