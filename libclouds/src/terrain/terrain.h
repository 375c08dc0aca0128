// The terrain as the renderer sees it: an Embree scene over the heightfield, ray and
// shadow-ray queries in packets, heights, bounds and ground shading.
//
// Lifecycle (STYLE.md 6): Terrain::create() builds everything (Embree device, scene, BVH)
// and is the only code in libclouds that creates an Embree object; a scene without
// terrain never calls it, so no device exists. After create() every query is const and
// safe to call from any number of threads at once. Embree's headers stay inside
// terrain.cpp.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "clouds/terrain.h"
#include "terrain/ground_shading.h"
#include "terrain/heightfield.h"

namespace clouds {

/// Embree geometry of the heightfield (terrain.cpp's header comment compares them).
enum class TerrainGeometry { Grid, Triangles };

struct TerrainBuildOptions {
  TerrainGeometry geometry = TerrainGeometry::Grid;
};

/// What building a terrain cost, for benchmarks and logs.
struct TerrainStats {
  TerrainGeometry geometry = TerrainGeometry::Grid;
  double buildSeconds = 0;      ///< Embree device, scene and BVH (heights not included)
  int64_t embreeBytes = 0;      ///< memory Embree holds after the build (buffers + BVH)
  int64_t embreePeakBytes = 0;  ///< most Embree memory at any time during the build
  int64_t heightBytes = 0;      ///< the float height grid kept for heightAt() and normals
  int64_t vertices = 0, triangles = 0;
};

class Terrain {
 public:
  using Geometry = TerrainGeometry;
  using BuildOptions = TerrainBuildOptions;
  using Stats = TerrainStats;
  /// The widest packet of one Embree call; longer inputs are split into packets of 16.
  static constexpr int kMaxPacket = 16;
  static constexpr float kNoLimit = std::numeric_limits<float>::infinity();

  /// Build the terrain of the scene's parameters: the heightfield (heightmap relative to
  /// baseDir, or procedural), then the Embree scene. Throws clouds::Error naming `keyPath`
  /// (and the file) on bad parameters or input, or if Embree fails.
  static std::unique_ptr<Terrain> create(const TerrainParams& params, const std::filesystem::path& baseDir,
                                         const std::string& keyPath = "terrain");
  /// Build over given heights (tests, benchmarks); params supply the material and fog.
  static std::unique_ptr<Terrain> create(Heightfield heights, const TerrainParams& params,
                                         const BuildOptions& options = {});
  ~Terrain();
  Terrain(const Terrain&) = delete;
  Terrain& operator=(const Terrain&) = delete;

  // ---- ray queries ---------------------------------------------------------------------
  /// Nearest hits of n rays (structure of arrays), traced as one Embree packet of 4, 8 or 16
  /// (the smallest that holds n; n = 1 uses the single-ray call; n > 16 is split). tHit[k]
  /// is the Euclidean distance from the origin to the hit (directions need not be unit
  /// length), +inf where the ray misses or the hit is beyond maxDistance (metres); rays with
  /// non-finite components miss. nx, ny, nz (each may be null) receive the unit shading
  /// normal of Heightfield::normalAt at the hit, (0, 1, 0) on a miss.
  void intersect(int n, const float* ox, const float* oy, const float* oz, const float* dx, const float* dy,
                 const float* dz, float* tHit, float* nx, float* ny, float* nz, float maxDistance = kNoLimit) const;
  /// One ray: the Euclidean hit distance (+inf on a miss) and, if `normal` is given, the shading normal.
  float intersect1(float ox, float oy, float oz, float dx, float dy, float dz, float* normal = nullptr,
                   float maxDistance = kNoLimit) const;
  /// Shadow rays: occluded[k] = whether anything lies along ray k within maxDistance (metres)
  /// of its origin (the origin itself included: offset it off the surface). Packets as intersect().
  void occluded(int n, const float* ox, const float* oy, const float* oz, const float* dx, const float* dy,
                const float* dz, bool* occluded, float maxDistance = kNoLimit) const;
  /// One shadow ray.
  bool occluded1(float ox, float oy, float oz, float dx, float dy, float dz, float maxDistance = kNoLimit) const;
  /// Whether a ray can meet the terrain's bounding box within maxDistance; a caller skips a
  /// packet where no lane can (e.g. every ray looks up from above maxHeight()).
  bool mayHit(float ox, float oy, float oz, float dx, float dy, float dz, float maxDistance = kNoLimit) const;

  // ---- the surface -----------------------------------------------------------------------
  /// Height of the traced surface at (x, z); -inf off the footprint.
  float heightAt(float x, float z) const { return heights_.heightAt(x, z); }
  /// Unit shading normal at (x, z) (clamped to the footprint).
  void normalAt(float x, float z, float n[3]) const { heights_.normalAt(x, z, n); }
  float minHeight() const { return heights_.minY; }
  float maxHeight() const { return heights_.maxY; }
  /// Axis-aligned bounds of the surface: (x0, minHeight, z0) and (x1, maxHeight, z1).
  std::array<float, 3> boundsMin() const { return {heights_.x0, heights_.minY, heights_.z0}; }
  std::array<float, 3> boundsMax() const { return {heights_.x1(), heights_.maxY, heights_.z1()}; }
  const Heightfield& heightfield() const { return heights_; }

  // ---- shading -----------------------------------------------------------------------------
  /// Per-ray inputs of shadeGround(), structure of arrays (the caller's scratch).
  struct GroundRays {
    const float *px, *py, *pz;        ///< hit points (origin + tHit * unit direction)
    const float *nx, *ny, *nz;        ///< shading normals from intersect()
    const float* distance;            ///< metres from the eye (fog)
    const float* cloudTransmittance;  ///< sun transmittance through the clouds above the point, [0, 1]
    const float *skyR, *skyG, *skyB;  ///< sky colour behind the point (what the fog fades to)
  };
  /// Ground colours of n hits: traces one shadow ray per lane towards the sun against the
  /// terrain (in full packets; lanes facing away from the sun or under opaque cloud trace none)
  /// and applies ground_shading.h. Writes r, g, b[k] for k < n.
  void shadeGround(int n, const GroundRays& rays, const GroundLight& light, float* r, float* g, float* b) const;
  /// One hit: the same as shadeGround() with n = 1.
  void shadeGround1(const float p[3], const float n[3], float distance, float cloudTransmittance,
                    const float skyColor[3], const GroundLight& light, float rgb[3]) const;
  /// The material and fog the shading uses.
  const GroundShading& groundShading() const { return shading_; }

  const Stats& stats() const { return stats_; }
  /// Rays traced by intersect() and occluded() so far (their single-ray calls
  /// intersect1()/occluded1() are not counted) and the CPU seconds spent in them, summed
  /// over the calling threads: the "tracing" share of a render.
  struct TraceStats {
    double seconds = 0;
    int64_t rays = 0;
  };
  TraceStats traceStats() const { return {double(traceNanos_.load()) * 1e-9, tracedRays_.load()}; }
  /// Embree devices alive in this process (every Terrain owns one; tests check that none
  /// exists without a terrain).
  static int liveDevices();

 private:
  struct Embree;
  Terrain(Heightfield heights, const GroundShading& shading);
  template <int N>
  void intersectPacket(int n, const float* ox, const float* oy, const float* oz, const float* dx, const float* dy,
                       const float* dz, float* tHit, float* nx, float* ny, float* nz, float maxDistance) const;
  template <int N>
  void occludedPacket(int n, const float* ox, const float* oy, const float* oz, const float* dx, const float* dy,
                      const float* dz, bool* occluded, float maxDistance) const;
  /// Shadow-ray origin offset for a hit at p seen from `distance`.
  static float shadowBias(const float p[3], float distance);

  Heightfield heights_;
  float cullLo_[3] = {}, cullHi_[3] = {};  ///< bounds grown by a rounding margin, for mayHit()
  GroundShading shading_{};
  Stats stats_;
  std::unique_ptr<Embree> rtc_;
  // one relaxed update per intersect()/occluded() call: callers pass whole rows or packets
  mutable std::atomic<int64_t> traceNanos_{0}, tracedRays_{0};
};

/// The shading constants of the parameters' material and fog over these heights.
GroundShading makeGroundShading(const TerrainParams& params, const Heightfield& heights);

}  // namespace clouds
