// The cloud layer as an OpenVDB fog volume (clouds/vdb.h).
//
// Bricks of 8^3 voxels (the float tree's leaf nodes) are evaluated with the density query
// one slab of bricks (one row of leaves in z) at a time, in parallel, and only the bricks
// holding a voxel with density > 0 become leaves of the tree; the tree's content does not
// depend on the order (every voxel is a pure function of its index).
#include "clouds/vdb.h"

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "clouds/error.h"
#include "io/atomic_write.h"

namespace clouds {

namespace {

constexpr int kLeaf = 8;  ///< voxels per leaf edge (openvdb::FloatTree's leaf nodes)

/// The scene coordinate of voxel index i along an axis (x is negated: the file's frame).
inline float worldOf(int i, double s, bool negate) { return float((negate ? -double(i) : double(i)) * s); }

}  // namespace

WorldBox defaultVdbBox(const Scene& scene) {
  const double half = 20000.0, R = scene.clouds.planet_radius;
  const double corner = std::sqrt(2.0) * half, drop = R - std::sqrt(std::max(0.0, R * R - corner * corner));
  const auto& c = scene.camera.position;
  const float base = float(scene.clouds.cloud_start_height - drop);
  const float top = scene.clouds.cloud_start_height + scene.clouds.cloud_thickness;
  return {float(c[0] - half), base, float(c[2] - half), float(c[0] + half), top, float(c[2] + half)};
}

VdbExportStats writeCloudVdb(const std::filesystem::path& path, const CloudQuery& query, const VdbExportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const double s = o.voxelSize;
  if (!(s > 0.0) || !std::isfinite(s)) throw Error("cloud VDB: the voxel size must be a positive number of metres");
  const WorldBox b = o.box ? *o.box : defaultVdbBox(query.scene());
  for (float v : b)
    if (!std::isfinite(v)) throw Error("cloud VDB: the box has a non-finite coordinate");
  if (!(b[0] < b[3] && b[1] < b[4] && b[2] < b[5]))
    throw Error("cloud VDB: the box is empty (it needs x0 < x1, y0 < y1, z0 < z1)");
  // the voxels whose centres lie in the box; index i <-> file x = i s = -scene x
  const int i0 = int(std::ceil(-b[3] / s)), i1 = int(std::floor(-b[0] / s));
  const int j0 = int(std::ceil(b[1] / s)), j1 = int(std::floor(b[4] / s));
  const int k0 = int(std::ceil(b[2] / s)), k1 = int(std::floor(b[5] / s));
  VdbExportStats st;
  st.dims = {i1 - i0 + 1, j1 - j0 + 1, k1 - k0 + 1};
  if (st.dims[0] <= 0 || st.dims[1] <= 0 || st.dims[2] <= 0)
    throw Error("cloud VDB: the box holds no voxel centre at a voxel size of " + std::to_string(o.voxelSize) + " m");
  const double count = double(st.dims[0]) * st.dims[1] * st.dims[2];
  if (count > 4e10) throw Error("cloud VDB: the box holds " + std::to_string(count) + " voxels, more than 4e10");

  openvdb::initialize();
  auto density = openvdb::FloatGrid::create(0.f);
  density->setName("density");
  density->setGridClass(openvdb::GRID_FOG_VOLUME);
  density->setTransform(openvdb::math::Transform::createLinearTransform(s));
  openvdb::FloatGrid::Ptr light;
  if (o.light) {
    light = openvdb::FloatGrid::create(0.f);
    light->setName("light");
    light->setGridClass(openvdb::GRID_FOG_VOLUME);
    light->setTransform(density->transform().copy());
  }
  using Leaf = openvdb::FloatTree::LeafNodeType;
  auto floorLeaf = [](int i) { return int(std::floor(double(i) / kLeaf)) * kLeaf; };
  const int bi0 = floorLeaf(i0), bj0 = floorLeaf(j0), bk0 = floorLeaf(k0);
  const int nbi = (i1 - bi0) / kLeaf + 1, nbj = (j1 - bj0) / kLeaf + 1, nbk = (k1 - bk0) / kLeaf + 1;
  std::mutex treeMutex;
  std::atomic<int64_t> active{0}, leaves{0};
  // one slab (a z row of bricks) at a time: its bricks in parallel, each brick one batch
  for (int bk = 0; bk < nbk; ++bk) {
    tbb::parallel_for(0, nbi * nbj, [&](int cell) {
      const int ox = bi0 + (cell % nbi) * kLeaf, oy = bj0 + (cell / nbi) * kLeaf, oz = bk0 + bk * kLeaf;
      constexpr int N = kLeaf * kLeaf * kLeaf;
      // the brick's voxels in the leaf's own order (x slowest, z fastest)
      float x[N], y[N], z[N], d[N], t[N];
      int offset[N];
      int n = 0;
      for (int a = 0; a < kLeaf; ++a)
        for (int c = 0; c < kLeaf; ++c)
          for (int e = 0; e < kLeaf; ++e) {
            const int i = ox + a, j = oy + c, k = oz + e;
            if (i < i0 || i > i1 || j < j0 || j > j1 || k < k0 || k > k1) continue;
            x[n] = worldOf(i, s, true), y[n] = worldOf(j, s, false), z[n] = worldOf(k, s, false);
            offset[n++] = (a << 6) | (c << 3) | e;
          }
      if (n == 0) return;
      query.density({std::span<const float>(x, n), std::span<const float>(y, n), std::span<const float>(z, n)},
                    std::span<float>(d, n));
      int live = 0;
      for (int v = 0; v < n; ++v) live += d[v] > 0.f;
      if (live == 0) return;
      auto leaf = std::make_unique<Leaf>(openvdb::Coord(ox, oy, oz), 0.f, false);
      for (int v = 0; v < n; ++v)
        if (d[v] > 0.f) leaf->setValueOn(openvdb::Index(offset[v]), d[v]);
      std::unique_ptr<Leaf> lightLeaf;
      if (light) {
        query.sunTransmittance({std::span<const float>(x, n), std::span<const float>(y, n), std::span<const float>(z, n)},
                               std::span<float>(t, n));
        lightLeaf = std::make_unique<Leaf>(openvdb::Coord(ox, oy, oz), 0.f, false);
        for (int v = 0; v < n; ++v)
          if (d[v] > 0.f) lightLeaf->setValueOn(openvdb::Index(offset[v]), t[v]);
      }
      active += live;
      ++leaves;
      std::lock_guard<std::mutex> lock(treeMutex);
      density->tree().addLeaf(leaf.release());
      if (lightLeaf) light->tree().addLeaf(lightLeaf.release());
    });
  }
  st.voxels = int64_t(count);
  st.activeVoxels = active;
  st.leaves = leaves;
  const Scene& scene = query.scene();
  for (const auto& g : {density, light}) {
    if (!g) continue;
    g->insertMeta("libclouds:scene", openvdb::StringMetadata(o.sceneName.empty() ? "built-in default scene" : o.sceneName));
    g->insertMeta("libclouds:scene_json", openvdb::StringMetadata(sceneToJson(scene)));
    g->insertMeta("libclouds:voxel_size_m", openvdb::FloatMetadata(o.voxelSize));
    g->insertMeta("libclouds:frame", openvdb::StringMetadata("scene (Unity, left-handed, y up) with x negated: right-handed, y up, metres"));
  }
  density->insertMeta("libclouds:values", openvdb::StringMetadata("CloudQuery::density (the shader's density, with detail) at voxel centres"));
  if (light) light->insertMeta("libclouds:values", openvdb::StringMetadata("CloudQuery::sunTransmittance at the active voxels' centres"));
  openvdb::GridPtrVec grids{density};
  if (light) grids.push_back(light);
  io::atomicWrite(path, [&](const std::filesystem::path& tmp) {
    openvdb::io::File file(tmp.string());
    openvdb::MetaMap meta;
    meta.insertMeta("creator", openvdb::StringMetadata("libclouds cloudvdb"));
    meta.insertMeta("libclouds:scene", openvdb::StringMetadata(o.sceneName.empty() ? "built-in default scene" : o.sceneName));
    file.write(grids, meta);
    file.close();
  });
  st.fileBytes = int64_t(std::filesystem::file_size(path));
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace clouds
