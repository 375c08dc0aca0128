// A plate's terrain kept for the next render into it (clouds::PlateCache).
//
// Why: the heights and the Embree BVH depend only on the scene's `terrain` object and its
// heightmap file, not on the camera, the sun or the clouds; for the default procedural
// terrain they are 0.12-0.15 s of a 0.46-0.65 s two-core 1080p terrain plate. A sequence
// of plates (an animation, a run of GPU frames to check) rendered into one Plate builds them
// once. The camera's parts (the horizon cull, whether any ray can reach the terrain) and the
// cloud-shadow map stay per plate.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "clouds/renderer.h"
#include "terrain/heightfield.h"
#include "terrain/terrain.h"

namespace clouds {

namespace detail {

struct CachedTerrain {
  std::string key;                     ///< terrainCacheKey() of the scene it was made for
  TerrainParams params;                ///< (the material and fog of the Embree terrain built later)
  std::optional<Heightfield> heights;  ///< until the Embree terrain is built; it owns them then
  std::unique_ptr<Terrain> terrain;

  const Heightfield& heightfield() const { return terrain ? terrain->heightfield() : *heights; }
  /// The Embree terrain, built from the heights on first use (a plate whose camera looks
  /// over the whole terrain needs only the heights).
  const Terrain& embree();
};

}  // namespace detail

/// What decides scene.terrain's heights and BVH: its JSON, the heightmap file it names
/// (resolved against scene.baseDir), and that file's size and modification time. Empty
/// where the file cannot be examined: such a terrain is never reused (building it reports
/// the error).
std::string terrainCacheKey(const Scene& scene);

/// cache's terrain where it was made for a scene of the same key (`reused` = true), else
/// the heights made anew; the cache's old terrain is released before they are made, so
/// that two terrains are never held at once.
detail::CachedTerrain& acquireTerrain(PlateCache& cache, const Scene& scene, bool& reused);

}  // namespace clouds
