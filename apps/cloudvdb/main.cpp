// cloudvdb: the cloud layer's density (and optionally its sun light) as an OpenVDB fog
// volume, for DCC tools (docs/VDB.md). A thin front end of clouds/vdb.h.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "clouds/error.h"
#include "clouds/vdb.h"

int main(int argc, char** argv) {
  CLI::App app{"cloudvdb: the cloud layer of a scene as an OpenVDB fog volume (grid `density`)"};
  std::string scenePath, outPath, boxText, isa = "auto";
  float voxelSize = 50.f;
  bool light = false, quiet = false;
  app.add_option("scene", scenePath, "scene file (libclouds-scene/1 JSON); default: the built-in scene");
  app.add_option("-o,--output", outPath, "the VDB file to write")->required();
  app.add_option("--voxel-size", voxelSize, "voxel edge in metres")->capture_default_str();
  app.add_option("--box", boxText,
                 "x0,y0,z0,x1,y1,z1: the world box in metres (scene frame); default: 20 km either side of the "
                 "camera in x and z, the layer's height in y (docs/VDB.md)");
  app.add_flag("--light", light, "also the grid `light`: the sun's transmittance at each active voxel");
  app.add_option("--isa", isa, "kernel instruction set (the values do not depend on it)")->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "no summary line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const clouds::Scene scene = scenePath.empty() ? clouds::defaultScene() : clouds::loadScene(scenePath);
    clouds::VdbExportOptions o;
    o.voxelSize = voxelSize;
    o.light = light;
    o.sceneName = scenePath.empty() ? "" : scenePath;
    if (!boxText.empty()) {
      clouds::WorldBox b;
      char tail = 0;
      if (std::sscanf(boxText.c_str(), "%f,%f,%f,%f,%f,%f%c", &b[0], &b[1], &b[2], &b[3], &b[4], &b[5], &tail) != 6)
        throw clouds::Error("--box: expected x0,y0,z0,x1,y1,z1 (metres), got \"" + boxText + "\"");
      o.box = b;
    }
    const clouds::QueryOptions qo{clouds::parseIsa(isa)};
    const clouds::CloudQuery query(scene, clouds::loadTextures(scene), qo);
    const clouds::VdbExportStats st = clouds::writeCloudVdb(outPath, query, o);
    if (!quiet)
      std::printf("cloudvdb: %s: %dx%dx%d voxels of %g m, %lld active in %lld leaves, %.1f MB, %.2f s\n", outPath.c_str(),
                  st.dims[0], st.dims[1], st.dims[2], double(voxelSize), (long long)st.activeVoxels, (long long)st.leaves,
                  double(st.fileBytes) / 1e6, st.seconds);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cloudvdb: %s\n", e.what());
    return 1;
  }
}
