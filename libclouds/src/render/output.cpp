// Plate outputs: the layered EXR and the preview composited over a background (SHADER.md 7).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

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
          auto c = backdrop->color(kernel::cameraDirection(cam, (x + 0.5) / w, 1.0 - (y + 0.5) / h));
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

PlateLayers PlateLayers::all() {
  PlateLayers l;
  l.samples = true;
  return l;
}

PlateLayers PlateLayers::none() { return {false, false, false, false, false, false, false}; }

namespace {

// Each layer's name (its layer name in the file, "rgba" for the main one), flag and buffer.
struct LayerName {
  const char* name;
  bool PlateLayers::*flag;
  std::vector<float> Plate::*buffer;
};
constexpr LayerName kLayerNames[] = {{"rgba", &PlateLayers::rgba, &Plate::rgba},
                                     {"transmittance", &PlateLayers::transmittance, &Plate::volumeAlpha},
                                     {"cloud_distance", &PlateLayers::cloudDistance, &Plate::cloudDistance},
                                     {"samples", &PlateLayers::samples, &Plate::samples},
                                     {"beauty", &PlateLayers::beauty, &Plate::beauty},
                                     {"depth", &PlateLayers::depth, &Plate::depth},
                                     {"cloud_shadow", &PlateLayers::cloudShadow, &Plate::cloudShadow}};

}  // namespace

PlateLayers parsePlateLayers(const std::string& list) {
  auto bad = [&](const std::string& why) {
    std::string valid = "all, default, none";
    for (const LayerName& l : kLayerNames) valid += std::string(", ") + l.name;
    throw Error("layer list '" + list + "': " + why + " (expected comma-separated names of " + valid + ")");
  };
  if (list == "none") {
    PlateLayers rgbaOnly = PlateLayers::none();
    rgbaOnly.rgba = true;
    return rgbaOnly;
  }
  PlateLayers out = PlateLayers::none();
  size_t begin = 0;
  while (true) {
    const size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    if (name.empty()) bad("empty name");
    if (name == "none") bad("'none' stands alone");
    if (name == "all") {
      out = PlateLayers::all();
    } else if (name == "default") {
      const PlateLayers d;
      for (const LayerName& l : kLayerNames) out.*l.flag = out.*l.flag || d.*l.flag;
    } else {
      const LayerName* found = nullptr;
      for (const LayerName& l : kLayerNames)
        if (name == l.name) found = &l;
      if (!found) bad("unknown layer '" + name + "'");
      out.*found->flag = true;
    }
    if (end == list.size()) return out;
    begin = end + 1;
  }
}

namespace {

// The selected layers' buffers of `plate`: moved out of a Plate&&, copied from a const Plate&
// (so that a write from a const plate copies only what it writes).
template <class P>
Plate selectedBuffers(P&& plate, const PlateLayers& l) {
  Plate b;
  for (const LayerName& layer : kLayerNames)
    if (l.*layer.flag) b.*layer.buffer = std::forward<P>(plate).*layer.buffer;
  return b;
}

// Writes the selected layers, taking their pixels from `b` (selectedBuffers) and the rest
// from `plate`; `terrain`: the plate has the terrain's layers.
void writeLayers(const std::filesystem::path& path, const Scene& scene, const Plate& plate, Plate&& b, bool terrain,
                 const PlateExrOptions& options) {
  const PlateLayers& l = options.layers;
  const size_t n = size_t(plate.width) * plate.height;
  std::vector<ExrLayer> layers;
  if (l.rgba) layers.push_back({"", {"R", "G", "B", "A"}, std::move(b.rgba)});
  if (l.transmittance) {
    // HALF: a matte in [0, 1] needs no more than half's 11 bits (steps of 2^-11 near 1,
    // finer below), far finer than any display or keyer resolves, at half the bytes.
    layers.push_back({"transmittance", {"Y"}, std::move(b.volumeAlpha), ExrPixelType::Half});
    std::vector<float>& t = layers.back().pixels;
    for (size_t i = 0; i < n && i < t.size(); ++i) t[i] = 1.f - t[i];
  }
  if (l.cloudDistance) layers.push_back({"cloud_distance", {"Z"}, std::move(b.cloudDistance)});
  if (l.samples) {
    // One frame's counts are whole numbers: UINT says so and stores them exactly. Over
    // several frames the plate holds their mean, a multiple of 1/frames that rounding
    // would coarsen where the heat map matters (a few samples per pixel): FLOAT keeps it.
    const int frames = scene.clouds.temporal ? scene.clouds.frames : 1;
    layers.push_back({"samples", {"Y"}, std::move(b.samples), frames == 1 ? ExrPixelType::Uint : ExrPixelType::Float});
  }
  if (terrain) {
    if (l.beauty) layers.push_back({"beauty", {"R", "G", "B", "A"}, std::move(b.beauty)});
    if (l.depth) layers.push_back({"depth", {"Z"}, std::move(b.depth)});
    if (l.cloudShadow) layers.push_back({"cloud_shadow", {"Y"}, std::move(b.cloudShadow), ExrPixelType::Half});
  }
  if (layers.empty())
    throw Error("cannot write '" + path.string() + "': no layer selected that the plate has" +
                (terrain ? "" : " (beauty, depth and cloud_shadow need a terrain)"));
  std::ostringstream secs;
  secs << plate.renderSeconds;
  Metadata meta{{"libclouds:scene", sceneToJson(scene)},
                {"libclouds:render_seconds", secs.str()},
                {"libclouds:density_samples", std::to_string(int64_t(plate.densitySamples))},
                {"libclouds:premultiplied", "true"},
                {"software", "libclouds 0.1"}};
  ExrWriteOptions w;
  w.compression = options.compression;
  w.threads = options.threads;
  if (plate.displayWidth > 0 && (plate.displayWidth != plate.width || plate.displayHeight != plate.height)) {
    // a crop: its box as the data window of the whole frame's display window
    w.originX = plate.x0, w.originY = plate.y0;
    w.displayWidth = plate.displayWidth, w.displayHeight = plate.displayHeight;
  }
  writeLayeredExr(path, plate.width, plate.height, layers, meta, w);
}

}  // namespace

void writePlateExr(const std::filesystem::path& path, const Scene& scene, const Plate& plate,
                   const PlateExrOptions& options) {
  writeLayers(path, scene, plate, selectedBuffers(plate, options.layers), !plate.beauty.empty(), options);
}

void writePlateExr(const std::filesystem::path& path, const Scene& scene, Plate&& plate,
                   const PlateExrOptions& options) {
  const bool terrain = !plate.beauty.empty();
  Plate buffers = selectedBuffers(std::move(plate), options.layers);
  writeLayers(path, scene, plate, std::move(buffers), terrain, options);
}

}  // namespace clouds
