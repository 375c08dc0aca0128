// libclouds: the cloud layer as an OpenVDB fog volume, for DCC tools (Houdini, Blender).
//
// Part of the library libclouds_vdb (CMake target libclouds::vdb), which links OpenVDB, so
// that libclouds itself stays free of it. docs/VDB.md describes the file.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "clouds/query.h"

namespace clouds {

/// A world box [x0, x1] x [y0, y1] x [z0, z1] in the scene's frame, metres.
using WorldBox = std::array<float, 6>;

struct VdbExportOptions {
  float voxelSize = 50.f;          ///< metres per voxel edge (> 0)
  std::optional<WorldBox> box;     ///< none: defaultVdbBox(scene)
  bool light = false;              ///< also the grid `light`: the sun's transmittance at each active voxel
  /// What the file's metadata names as the scene (a file name; empty: "built-in default scene").
  std::string sceneName;
};

/// What an export did.
struct VdbExportStats {
  int64_t voxels = 0;        ///< voxel centres evaluated (the box's grid)
  int64_t activeVoxels = 0;  ///< those with density > 0, written
  int64_t leaves = 0;        ///< 8^3 leaf nodes written
  int64_t fileBytes = 0;
  double seconds = 0;        ///< wall time of the evaluation and the write
  std::array<int, 3> dims{}; ///< voxels along x, y, z
};

/// The region exported when none is given: 20 km either side of the camera in x and z, and
/// in y from the layer's base where the planet's curvature has lowered it at the box's
/// corners up to its top (cloud_start_height + cloud_thickness).
WorldBox defaultVdbBox(const Scene& scene);

/// Writes the cloud layer's density over `options.box` as the fog volume grid `density`
/// (background 0; active exactly where the density is > 0; its value the query's
/// CloudQuery::density(..., Full) at the voxel's centre, bit for bit) and, with `light`, the
/// grid `light`. Voxel (i, j, k) is centred at the scene point (-i s, j s, k s), s = voxelSize:
/// the file's right-handed frame is the scene's left-handed one with x negated (as the sky
/// dome's, clouds/renderer.h Projection), y up, metres. Evaluated in 8^3 leaf bricks, one
/// slab of bricks at a time, so memory holds the active voxels and one slab, never a dense
/// grid. Atomic: a failure leaves no file. Throws clouds::Error on a bad box, voxel size or path.
VdbExportStats writeCloudVdb(const std::filesystem::path& path, const CloudQuery& query,
                             const VdbExportOptions& options = {});

}  // namespace clouds
