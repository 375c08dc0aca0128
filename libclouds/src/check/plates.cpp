// The two inputs of a plate comparison (clouds/check.h): an EXR plate's main RGBA layer, or
// a reference rendered from a scene.
#include <algorithm>
#include <string>
#include <vector>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "clouds/textures.h"
#include "check/exact_reference.h"

namespace clouds {

namespace {

/// The folder the relative paths of a header's scene (textures, heightmap) are resolved
/// against. The header keeps them as the scene file gave them, relative to a folder it does
/// not record: the EXR's own folder where every one of them is found there (a plate written
/// beside its scene), else the working directory (a render run from the scene's folder).
/// Empty paths are the built-in textures and need no folder.
std::filesystem::path headerSceneFolder(const Scene& scene, const std::filesystem::path& exr) {
  std::vector<std::string> relative;
  for (const std::string* t : {&scene.textures.shape, &scene.textures.detail, &scene.textures.weather,
                               &scene.textures.curl, &scene.textures.blue_noise, &scene.textures.alto})
    if (!t->empty()) relative.push_back(*t);
  if (scene.terrain && !scene.terrain->heightmap.empty()) relative.push_back(scene.terrain->heightmap);
  std::erase_if(relative, [](const std::string& f) { return std::filesystem::path(f).is_absolute(); });
  const std::filesystem::path folder = exr.parent_path();
  std::error_code ec;
  const bool besideTheExr = std::all_of(relative.begin(), relative.end(), [&](const std::string& f) {
    return std::filesystem::exists(folder / f, ec);
  });
  return besideTheExr && !folder.empty() ? folder : std::filesystem::path();
}

}  // namespace

CheckPlate readCheckPlate(const std::filesystem::path& path) {
  int w = 0, h = 0;
  Metadata meta;
  ExrLayer layer = readExrLayer(path, "", &w, &h, &meta);
  int index[4] = {-1, -1, -1, -1};
  static const char* kNames[4] = {"R", "G", "B", "A"};
  std::string have;
  for (size_t c = 0; c < layer.channels.size(); ++c) {
    have += (c ? "," : "") + layer.channels[c];
    for (int k = 0; k < 4; ++k)
      if (layer.channels[c] == kNames[k]) index[k] = int(c);
  }
  if (std::find(index, index + 4, -1) != index + 4)
    throw Error("cannot compare '" + path.string() + "': its main layer has channels {" + have +
                "}, a plate needs R, G, B and A");
  CheckPlate p;
  p.width = w;
  p.height = h;
  const size_t n = size_t(w) * h, nc = layer.channels.size();
  p.rgba.resize(n * 4);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) p.rgba[i * 4 + k] = layer.pixels[i * nc + index[k]];
  // a libclouds plate carries its scene: its camera tells which rays graze the horizon, and
  // the whole scene lets the reference's allowance be measured (addAllowance)
  auto it = meta.find("libclouds:scene");
  if (it != meta.end()) {
    try {
      Scene scene = parseScene(it->second, path.string() + " (libclouds:scene)");
      scene.baseDir = headerSceneFolder(scene, path);
      p.camera = scene.camera;
      p.scene = std::move(scene);
    } catch (const Error&) {
      // a header from another version: compare without the camera
    }
  }
  return p;
}

namespace check {

CheckPlate exactReference(const Scene& scene, const TextureSet& textures) {
  Plate plate = renderPlate(scene, textures);
  CheckPlate p;
  p.width = plate.width;
  p.height = plate.height;
  p.rgba = std::move(plate.rgba);
  p.camera = scene.camera;
  p.scene = scene;
  return p;
}

}  // namespace check

CheckPlate renderCheckPlate(const Scene& scene) {
  validateScene(scene);
  return check::exactReference(scene, *loadTextures(scene));
}

}  // namespace clouds
