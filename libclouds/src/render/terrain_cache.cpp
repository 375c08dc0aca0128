// A plate's terrain kept for the next render into it (render/terrain_cache.h).
#include "render/terrain_cache.h"

#include <chrono>
#include <filesystem>
#include <system_error>
#include <utility>

#include "scene/scene_path.h"
#include "terrain/terrain_params.h"

namespace clouds {

const Terrain& detail::CachedTerrain::embree() {
  if (!terrain) {
    try {
      terrain = Terrain::create(std::move(*heights), params);
    } catch (...) {
      key.clear();  // the heights are gone: never reuse this entry
      throw;
    }
    heights.reset();
  }
  return *terrain;
}

std::string terrainCacheKey(const Scene& scene) {
  const TerrainParams& p = *scene.terrain;
  std::string key = terrainToJson(p).dump();
  if (p.heightmap.empty()) return key;  // procedural: the parameters say everything
  // the file makeHeightfield reads
  const std::filesystem::path file = resolveScenePath(scene.baseDir, p.heightmap);
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return {};
  const auto time = std::filesystem::last_write_time(file, ec);
  if (ec) return {};
  // the absolute path: the same relative name under another working directory is another file
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  if (ec) return {};
  key += '\n' + absolute.string() + '\n' + std::to_string(size) + ' ' +
         std::to_string(time.time_since_epoch().count());
  return key;
}

detail::CachedTerrain& acquireTerrain(PlateCache& cache, const Scene& scene, bool& reused) {
  std::string key = terrainCacheKey(scene);
  reused = cache.terrain && !key.empty() && cache.terrain->key == key;
  if (reused) return *cache.terrain;
  cache.terrain.reset();
  auto fresh = std::make_shared<detail::CachedTerrain>();
  fresh->key = std::move(key);
  fresh->params = *scene.terrain;
  fresh->heights = makeHeightfield(*scene.terrain, scene.baseDir, "terrain");
  cache.terrain = std::move(fresh);
  return *cache.terrain;
}

}  // namespace clouds
