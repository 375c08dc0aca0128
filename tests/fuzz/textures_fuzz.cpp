// Fuzz target: the texture set loader (loadTextures) with one of the scene's six textures
// read from the input (its first byte picks which: shape, detail, weather, curl, blue_noise,
// alto; the rest is the file) and the other five from small valid files. The persistent
// cache is off: every load decodes.
//
// Beyond "no crash": a loaded volume is the file's volume (readVolume8) as a cubic
// power-of-two mip chain, each level half the last down to 1^3, level 0 its first channel;
// a loaded 2D texture is the file's image (readImage8) with the channels the shader
// samples (missing ones 0, as a GPU reads them), its size unchanged.
#include <cstdint>
#include <string>
#include <vector>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/textures.h"
#include "fuzz_util.h"
#include "oiio_target.h"

namespace {

using namespace clouds;
using clouds::fuzz::require;

constexpr const char* kSlots[] = {"shape", "detail", "weather", "curl", "blue_noise", "alto"};
constexpr int kSlotChannels[] = {0, 0, 3, 3, 1, 1};  // of the 2D textures

// A valid small file for every texture, written once: volumes 4^3 and 2^3, images 4x4 / 8x4.
Scene baseScene() {
  static const Scene s = [] {
    Scene scene;
    auto gradient = [](Image8 img) {
      for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = uint8_t(i * 37);
      return img;
    };
    auto volume = [&](int n, const char* name) {
      Volume8 v(n, n, n, 4);
      for (size_t i = 0; i < v.texels.size(); ++i) v.texels[i] = uint8_t(i * 13);
      writeVolumeTga(clouds::fuzz::scratchDir() / name, v);
      return (clouds::fuzz::scratchDir() / name).string();
    };
    auto image = [&](int w, int h, int c, const char* name) {
      writeTga(clouds::fuzz::scratchDir() / name, gradient(Image8(w, h, c)));
      return (clouds::fuzz::scratchDir() / name).string();
    };
    scene.textures = {volume(4, "shape.tga"),     volume(2, "detail.tga"),      image(4, 4, 3, "weather.tga"),
                      image(4, 4, 3, "curl.tga"), image(4, 4, 1, "blue.tga"), image(8, 4, 1, "alto.tga")};
    return scene;
  }();
  return s;
}

std::string& slotPath(TexturePaths& t, int slot) {
  std::string* paths[] = {&t.shape, &t.detail, &t.weather, &t.curl, &t.blue_noise, &t.alto};
  return *paths[slot];
}

void requireMipChain(const std::vector<Volume8>& chain, const Volume8& file) {
  require(!chain.empty() && chain[0].width == file.width, "level 0 has the file's size");
  for (size_t k = 0; k < chain.size(); ++k) {
    const Volume8& l = chain[k];
    require(l.width == (file.width >> k) && l.height == l.width && l.depth == l.width && l.channels == 1 &&
                l.texels.size() == size_t(l.width) * l.width * l.width,
            "each level cubic, half the last, one channel");
  }
  require(chain.back().width == 1, "the chain ends at 1^3");
  for (size_t i = 0; i < chain[0].texels.size(); ++i)
    require(chain[0].texels[i] == file.texels[i * file.channels], "level 0 is the file's first channel");
}

void requireImage(const Image8& loaded, const Image8& file, int channels) {
  require(loaded.width == file.width && loaded.height == file.height && loaded.channels == channels,
          "the file's size, the shader's channels");
  for (int y = 0; y < file.height; ++y)
    for (int x = 0; x < file.width; ++x)
      for (int c = 0; c < channels; ++c)
        require(loaded.at(x, y, c) == (c < file.channels ? file.at(x, y, c) : 0), "the file's texels, missing ones 0");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int slot = data[0] % 6;
  Scene scene = baseScene();
  const auto path = clouds::fuzz::writeScratch(clouds::fuzz::nameByMagic("texture", data + 1, size - 1), data + 1, size - 1);
  slotPath(scene.textures, slot) = path.string();
  TextureCacheOptions noCache;
  noCache.persistent = false;
  std::shared_ptr<const TextureSet> set;
  try {
    set = loadTextures(scene, {}, noCache);
  } catch (const Error&) {
    return 0;
  }
  bool named = false;
  for (const auto& [name, from] : set->provenance) named = named || (name == kSlots[slot] && from == path.string());
  require(named, "the provenance names the file");
  if (slot < 2) {
    requireMipChain(slot == 0 ? set->shape : set->detail, readVolume8(path));
  } else {
    const Image8* loaded[] = {nullptr, nullptr, &set->weather, &set->curl, &set->blueNoise, &set->alto};
    requireImage(*loaded[slot], readImage8(path), kSlotChannels[slot]);
  }
  return 0;
}
