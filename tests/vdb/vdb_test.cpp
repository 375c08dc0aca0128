// The cloud VDB (clouds/vdb.h, cloudvdb) read back with OpenVDB: the grid's values are the
// density query's at the voxel centres, bit for bit, active exactly where it is > 0; the file
// opens in OpenVDB's own tools; bad input is refused with no file left.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "clouds/vdb.h"
#include "common/scratch.h"
#include "render/seed_scene.h"

using namespace clouds;
using clouds::testing::ScratchDir;

namespace {

class Vdb : public ScratchDir {};

/// A small box of the default scene that holds clouds (found by the density query).
WorldBox cloudyBox() { return {-3000.f, 1200.f, 2000.f, 1000.f, 2600.f, 6000.f}; }

std::string run(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  status = p ? pclose(p) : -1;
  return out;
}

}  // namespace

TEST_F(Vdb, GridValuesAreTheDensityQueryAtVoxelCentres) {
  const Scene s = defaultScene();
  auto textures = loadTextures(s);
  const CloudQuery q(s, textures);
  VdbExportOptions o;
  o.voxelSize = 100.f;
  o.box = cloudyBox();
  o.light = true;
  const auto file = path("clouds.vdb");
  const VdbExportStats st = writeCloudVdb(file, q, o);
  ASSERT_GT(st.activeVoxels, 100);
  openvdb::initialize();
  openvdb::io::File f(file.string());
  f.open();
  auto density = openvdb::gridPtrCast<openvdb::FloatGrid>(f.readGrid("density"));
  auto light = openvdb::gridPtrCast<openvdb::FloatGrid>(f.readGrid("light"));
  ASSERT_TRUE(density && light);
  EXPECT_EQ(density->getGridClass(), openvdb::GRID_FOG_VOLUME);
  EXPECT_EQ(density->background(), 0.f);
  EXPECT_EQ(int64_t(density->activeVoxelCount()), st.activeVoxels);
  EXPECT_EQ(density->metaValue<std::string>("libclouds:scene"), "built-in default scene");
  EXPECT_DOUBLE_EQ(density->voxelSize()[0], 100.0);
  // every voxel centre of the box: the query at its world point (x negated), active iff > 0
  std::vector<float> x, y, z;
  std::vector<openvdb::Coord> ijk;
  for (int i = int(std::ceil(-o.box->at(3) / 100.0)); i <= int(std::floor(-o.box->at(0) / 100.0)); ++i)
    for (int j = int(std::ceil(o.box->at(1) / 100.0)); j <= int(std::floor(o.box->at(4) / 100.0)); ++j)
      for (int k = int(std::ceil(o.box->at(2) / 100.0)); k <= int(std::floor(o.box->at(5) / 100.0)); ++k) {
        const openvdb::Vec3d w = density->indexToWorld(openvdb::Coord(i, j, k));
        x.push_back(float(-w.x())), y.push_back(float(w.y())), z.push_back(float(w.z()));
        ijk.push_back(openvdb::Coord(i, j, k));
      }
  ASSERT_EQ(int64_t(x.size()), st.voxels);
  std::vector<float> d(x.size()), t(x.size());
  q.density({x, y, z}, d);
  q.sunTransmittance({x, y, z}, t);
  auto acc = density->getConstAccessor();
  auto lacc = light->getConstAccessor();
  int64_t active = 0;
  for (size_t v = 0; v < x.size(); ++v) {
    const bool on = acc.isValueOn(ijk[v]);
    ASSERT_EQ(on, d[v] > 0.f) << ijk[v];
    if (!on) continue;
    ++active;
    const float g = acc.getValue(ijk[v]), l = lacc.getValue(ijk[v]);
    ASSERT_EQ(std::memcmp(&g, &d[v], 4), 0) << ijk[v];
    ASSERT_EQ(std::memcmp(&l, &t[v], 4), 0) << ijk[v];
  }
  EXPECT_EQ(active, st.activeVoxels);
}

TEST_F(Vdb, OpenVdbsOwnToolsOpenTheFile) {
  const auto file = path("cli.vdb");
  int status = 0;
  const std::string out = run(std::string(CLOUDS_CLOUDVDB) + " -o " + file.string() +
                                  " --voxel-size 200 --box -3000,1200,2000,1000,2600,6000",
                              status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("active"), std::string::npos) << out;
  if (std::system("command -v vdb_print > /dev/null 2>&1") == 0) {
    const std::string printed = run("vdb_print -l " + file.string(), status);
    EXPECT_EQ(status, 0) << printed;
    EXPECT_NE(printed.find("density"), std::string::npos) << printed;
    EXPECT_NE(printed.find("fog"), std::string::npos) << printed;
  } else {
    const std::string printed =
        run("python3 -c \"import pyopenvdb as v; g = v.readAll('" + file.string() + "')[0][0]; print(g.name, g.gridClass, g.activeVoxelCount())\"", status);
    EXPECT_EQ(status, 0) << printed;
    EXPECT_NE(printed.find("density"), std::string::npos) << printed;
  }
}

TEST_F(Vdb, BadInputIsRefusedWithNoFile) {
  const Scene s = test::smallDefaultScene(16, 9, 8);
  const CloudQuery q(s, loadTextures(s));
  const auto file = path("bad.vdb");
  VdbExportOptions o;
  o.box = WorldBox{0.f, 0.f, 0.f, 0.f, 10.f, 10.f};
  EXPECT_THROW(writeCloudVdb(file, q, o), Error);
  o.box = WorldBox{0.f, 0.f, 0.f, 10.f, 10.f, 10.f};
  o.voxelSize = 0.f;
  EXPECT_THROW(writeCloudVdb(file, q, o), Error);
  o.voxelSize = 100.f;
  o.box = WorldBox{1.f, 1.f, 1.f, 10.f, 10.f, 10.f};
  EXPECT_THROW(writeCloudVdb(file, q, o), Error) << "no voxel centre lies in the box";
  EXPECT_FALSE(std::filesystem::exists(file));
  int status = 0;
  const std::string out = run(std::string(CLOUDS_CLOUDVDB) + " -o " + file.string() + " --box 1,2,3", status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--box"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(file));
}
