// Loading the shader's textures from files, or baking the defaults once per process.
#include "clouds/textures.h"

#include <map>
#include <mutex>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "render/prepared_textures.h"
#include "scene/scene_path.h"

namespace clouds {

namespace {

bool isPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

/// Keep channels [0, n) of an image; missing channels read 0 as on a GPU (R8 gives (r,0,0)).
Image8 channelsOf(const Image8& img, int n) {
  Image8 out(img.width, img.height, n);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < n; ++c) out.at(x, y, c) = c < img.channels ? img.at(x, y, c) : 0;
  return out;
}

std::filesystem::path resolve(const Scene& s, const std::string& p) { return resolveScenePath(s.baseDir, p); }

// ---- the process-wide cache of baked defaults ----------------------------------------------
std::mutex gCacheMutex;
std::map<std::string, std::shared_ptr<const void>> gCache;

template <class T, class Bake>
std::shared_ptr<const T> cached(const std::string& key, Bake&& bake) {
  {
    std::lock_guard<std::mutex> lock(gCacheMutex);
    auto it = gCache.find(key);
    if (it != gCache.end()) return std::static_pointer_cast<const T>(it->second);
  }
  auto value = std::make_shared<const T>(bake());
  std::lock_guard<std::mutex> lock(gCacheMutex);
  gCache.emplace(key, value);
  return value;
}

Image8 defaultWeather(const WeatherParams& w) {
  ImageF map = bakeWeather({512, w.seed});
  if (w.next_seed && w.blend > 0.f) map = blendWeather(map, bakeWeather({512, *w.next_seed}), w.blend);
  return quantizeNearest(map);
}

}  // namespace

std::vector<Volume8> buildMipChain(const Volume8& v, int channel, const std::string& what) {
  if (v.width != v.height || v.width != v.depth || !isPowerOfTwo(v.width))
    throw Error(what + ": volume must be cubic with a power-of-two size, got " + std::to_string(v.width) + "x" +
                std::to_string(v.height) + "x" + std::to_string(v.depth));
  if (channel >= v.channels) throw Error(what + ": volume has no channel " + std::to_string(channel));
  std::vector<Volume8> chain;
  Volume8 level0(v.width, v.height, v.depth, 1);
  for (size_t i = 0, n = size_t(v.width) * v.height * v.depth; i < n; ++i)
    level0.texels[i] = v.texels[i * v.channels + channel];
  chain.push_back(std::move(level0));
  while (chain.back().width > 1) {
    const Volume8& src = chain.back();
    const int n = src.width / 2;
    Volume8 dst(n, n, n, 1);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          unsigned sum = 4;  // round half up: (sum + 4) / 8
          for (int k = 0; k < 8; ++k) sum += src.at(2 * x + (k & 1), 2 * y + ((k >> 1) & 1), 2 * z + (k >> 2));
          dst.at(x, y, z) = uint8_t(sum / 8);
        }
    chain.push_back(std::move(dst));
  }
  return chain;
}

std::shared_ptr<const TextureSet> loadTextures(const Scene& scene, const ProgressFn& progress) {
  auto set = std::make_shared<TextureSet>();
  const TexturePaths& t = scene.textures;
  int done = 0;
  auto step = [&] {
    if (progress) progress(float(++done) / 6.f);
  };
  auto source = [&](const char* name, const std::string& path, const std::string& dflt) {
    set->provenance.emplace_back(name, path.empty() ? dflt : resolve(scene, path).string());
  };

  // volumes: channel r of the file, GPU mip chain
  if (t.shape.empty()) {
    set->shape = *cached<std::vector<Volume8>>("shape", [] {
      ShapeBakeOptions opt;
      opt.packedOnly = true;  // 8 MiB instead of 40 of float texels while baking
      return buildMipChain(quantizeFloor(bakeShape(opt).packed), 0, "baked shape");
    });
  } else {
    auto p = resolve(scene, t.shape);
    set->shape = buildMipChain(readVolume8(p), 0, "textures.shape '" + p.string() + "'");
  }
  source("shape", t.shape, "baked default 128^3");
  step();
  if (t.detail.empty()) {
    set->detail = *cached<std::vector<Volume8>>("detail", [] {
      return buildMipChain(quantizeFloor(bakeDetail().packed), 0, "baked detail");
    });
  } else {
    auto p = resolve(scene, t.detail);
    set->detail = buildMipChain(readVolume8(p), 0, "textures.detail '" + p.string() + "'");
  }
  source("detail", t.detail, "baked default 32^3");
  step();

  // 2D textures
  auto image = [&](const std::string& path, int channels, const std::string& key, auto&& bake) {
    if (path.empty()) return *cached<Image8>(key, bake);
    return channelsOf(readImage8(resolve(scene, path)), channels);
  };
  set->weather = image(t.weather, 3,
                       "weather:" + std::to_string(scene.weather.seed) + ":" +
                           (scene.weather.next_seed ? std::to_string(*scene.weather.next_seed) : "-") + ":" +
                           std::to_string(scene.weather.blend),
                       [&] { return defaultWeather(scene.weather); });
  source("weather", t.weather, "procedural seed " + std::to_string(scene.weather.seed));
  step();
  set->curl = image(t.curl, 3, "curl", [] { return quantizeNearest(bakeCurl()); });
  source("curl", t.curl, "baked default 128^2");
  step();
  set->blueNoise = image(t.blue_noise, 1, "blue", [] { return quantizeBlueNoise(bakeBlueNoise()); });
  source("blue_noise", t.blue_noise, "baked default 128^2");
  step();
  set->alto = image(t.alto, 1, "alto", [] { return quantizeNearest(bakeAlto()); });
  source("alto", t.alto, "baked default 1024x512");
  step();
  return withPreparedTextures(std::move(*set));  // the kernels' layouts, made once
}

}  // namespace clouds
