// Loading the shader's textures from files, or baking the defaults, through the caches of
// render/texture_cache.h.
#include "clouds/textures.h"

#include <functional>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "render/prepared_textures.h"
#include "render/texture_cache.h"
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

// ---- the built-in defaults: each bake's parameters, which are its cache key ----------------
std::string shapeKey(const ShapeBakeOptions& o) {
  return "shape size " + std::to_string(o.size) + " seed " + std::to_string(o.seed) + " perlin " +
         std::to_string(o.perlinFrequency) + "x" + std::to_string(o.perlinOctaves) + " worley base " +
         std::to_string(o.worleyBase) + ", packed channel, quantizeFloor, buildMipChain";
}
std::string detailKey(const DetailBakeOptions& o) {
  return "detail size " + std::to_string(o.size) + " seed " + std::to_string(o.seed) +
         ", packed channel, quantizeFloor, buildMipChain";
}
std::string weatherKey(const WeatherBakeOptions& o) {
  return "weather size " + std::to_string(o.size) + " seed " + std::to_string(o.seed) + ", float";
}
// the 2D defaults' sizes and seeds (each used for the bake and for its key)
constexpr int kWeatherSize = 512, kCurlSize = 128, kBlueNoiseSize = 128, kAltoWidth = 1024, kAltoHeight = 512;
constexpr uint32_t kCurlSeed = 0, kBlueNoiseSeed = 0, kAltoSeed = 0;

/// The weather map of the scene's seeds: each seed's float bake comes from the cache, so a
/// blend between two seeds (an animation's per-frame factor) costs only the blend.
Image8 defaultWeather(const WeatherParams& w, TextureCache& cache) {
  const auto bake = [&](uint32_t seed) {
    const WeatherBakeOptions opt{kWeatherSize, seed};
    return cache.baked<ImageF>("weather", weatherKey(opt), [opt] { return bakeWeather(opt); });
  };
  const std::shared_ptr<const ImageF> map = bake(w.seed);
  if (w.next_seed && w.blend > 0.f) return quantizeNearest(blendWeather(*map, *bake(*w.next_seed), w.blend));
  return quantizeNearest(*map);
}

// ---- file textures, decoded through the cache --------------------------------------------------
std::vector<Volume8> fileVolume(TextureCache& cache, const char* name, const std::filesystem::path& p,
                                const std::string& sceneKey) {
  // (readVolume8 with its default options: the decoder's key says so)
  return cache.decoded<std::vector<Volume8>>(name, p, "readVolume8 unityLoaderShift 0, channel 0, buildMipChain", [&] {
    return buildMipChain(readVolume8(p), 0, sceneKey + " '" + p.string() + "'");
  });
}
Image8 fileImage(TextureCache& cache, const char* name, const std::filesystem::path& p, int channels) {
  return cache.decoded<Image8>(name, p, "readImage8, channels " + std::to_string(channels),
                               [&] { return channelsOf(readImage8(p), channels); });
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

std::shared_ptr<const TextureSet> loadTextures(const Scene& scene, const ProgressFn& progress,
                                               const TextureCacheOptions& cacheOptions) {
  TextureCache cache(cacheOptions);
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
    ShapeBakeOptions opt;
    opt.packedOnly = true;  // 8 MiB instead of 40 of float texels while baking (the same packed bytes)
    set->shape = *cache.baked<std::vector<Volume8>>("shape", shapeKey(opt), [opt] {
      return buildMipChain(quantizeFloor(bakeShape(opt).packed), 0, "baked shape");
    });
  } else {
    set->shape = fileVolume(cache, "shape", resolve(scene, t.shape), "textures.shape");
  }
  source("shape", t.shape, "baked default 128^3");
  step();
  if (t.detail.empty()) {
    const DetailBakeOptions opt;
    set->detail = *cache.baked<std::vector<Volume8>>("detail", detailKey(opt), [opt] {
      return buildMipChain(quantizeFloor(bakeDetail(opt).packed), 0, "baked detail");
    });
  } else {
    set->detail = fileVolume(cache, "detail", resolve(scene, t.detail), "textures.detail");
  }
  source("detail", t.detail, "baked default 32^3");
  step();

  // 2D textures
  auto image = [&](const char* name, const std::string& path, int channels, const std::string& key,
                   const std::function<Image8()>& bake) {
    if (path.empty()) return *cache.baked<Image8>(name, key, bake);
    return fileImage(cache, name, resolve(scene, path), channels);
  };
  set->weather = t.weather.empty() ? defaultWeather(scene.weather, cache)
                                   : fileImage(cache, "weather", resolve(scene, t.weather), 3);
  source("weather", t.weather, "procedural seed " + std::to_string(scene.weather.seed));
  step();
  set->curl = image("curl", t.curl, 3,
                    "curl size " + std::to_string(kCurlSize) + " seed " + std::to_string(kCurlSeed) + ", quantizeNearest",
                    [] { return quantizeNearest(bakeCurl(kCurlSize, kCurlSeed)); });
  source("curl", t.curl, "baked default 128^2");
  step();
  set->blueNoise = image("blue_noise", t.blue_noise, 1,
                         "blue_noise size " + std::to_string(kBlueNoiseSize) + " seed " + std::to_string(kBlueNoiseSeed) +
                             ", quantizeBlueNoise",
                         [] { return quantizeBlueNoise(bakeBlueNoise(kBlueNoiseSize, kBlueNoiseSeed)); });
  source("blue_noise", t.blue_noise, "baked default 128^2");
  step();
  set->alto = image("alto", t.alto, 1,
                    "alto size " + std::to_string(kAltoWidth) + "x" + std::to_string(kAltoHeight) + " seed " +
                        std::to_string(kAltoSeed) + ", quantizeNearest",
                    [] { return quantizeNearest(bakeAlto(kAltoWidth, kAltoHeight, kAltoSeed)); });
  source("alto", t.alto, "baked default 1024x512");
  step();
  return withPreparedTextures(std::move(*set));  // the kernels' layouts, made once
}

}  // namespace clouds
