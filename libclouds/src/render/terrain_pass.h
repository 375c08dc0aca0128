// The terrain's part of a plate (issue: terrain through Embree): depth for the march, the
// cloud-shadow map, and the full-resolution beauty, depth and cloud-shadow images.
#pragma once
#include <vector>

#include "clouds/renderer.h"
#include "kernel/types.h"
#include "render/camera.h"
#include "render/terrain_cache.h"
#include "terrain/horizon_cull.h"
#include "terrain/terrain.h"

namespace clouds {

class TerrainPass {
 public:
  /// Builds the Embree terrain of scene.terrain (which must be set) and the cloud-shadow map
  /// (with the ISA's kernel: the map has the same bits for every ISA); neither where the
  /// camera looks over the whole terrain (then only its heights are made, for that test).
  /// With a cache, the heights and BVH come from it where it holds those of the same terrain
  /// (render/terrain_cache.h), and it keeps them for the next plate.
  TerrainPass(const Scene& scene, const kernel::ShaderUniforms& u, const kernel::ShaderTextures& tx,
              Isa isa = Isa::Auto, PlateCache* cache = nullptr);
  ~TerrainPass();

  /// DepthFunction of the tile kernel: terrain hit distance, or 100 * far_plane.
  static void traceDepth(const void* self, int n, const float* dx, const float* dy, const float* dz,
                         const bool* needed, float* depth);

  /// Fill plate.beauty, plate.depth, plate.cloudShadow and hold the cloud plate out where
  /// the terrain lies in front of the first cloud sample.
  void compose(const Scene& scene, Plate& plate) const;

  /// Sun transmittance through the clouds above ground point (x, z), bilinear in the map.
  float cloudShadow(float x, float z) const;

  /// The map itself: transmittance exp(-density * optical depth) along the sun ray through
  /// the layer from each ground texel (ShadowJob::kSteps midpoint samples), with the optical
  /// depth in the shader's own unit (one density sample per light_step_length of path, as
  /// the light cone counts it).
  struct ShadowMap {
    int size = 0;
    float x0 = 0, z0 = 0, dx = 1, dz = 1;
    std::vector<float> transmittance;
  };
  const ShadowMap& shadowMap() const { return shadow_; }
  /// The Embree terrain; null where no ray of the view can reach it (see the constructor).
  const Terrain* terrain() const { return terrain_; }

  /// Wall seconds the constructor spent on the heightfield and its BVH (the rest of it is the shadow map).
  double buildSeconds() const { return buildSeconds_; }
  /// Whether the heights (and the BVH, where built before) came from the cache.
  bool reused() const { return reused_; }
  /// This pass's ray-query counters (none where the terrain was not built).
  Terrain::TraceStats traceStats() const;

 private:
  const kernel::ShaderUniforms& u_;
  PlateCache own_;  ///< the terrain's home where the caller gives no cache
  const Terrain* terrain_ = nullptr;
  Terrain::TraceStats traceBase_;  ///< the terrain's counters before this pass (a cached one counts on)
  ShadowMap shadow_;
  HorizonCull cull_;  ///< primary rays (all from the camera) that surely pass over the terrain
  float skyDepth_;
  double buildSeconds_ = 0;
  bool reused_ = false;
};

}  // namespace clouds
