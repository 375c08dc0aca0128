// Thread scaling of the plate renderer, as a self-contained program for another machine
// (the 16-core device of DEVELOPERS.md): built from the library's render, kernel, noise and
// scene sources with the file I/O stubbed out (io_stub.cpp), so it needs only libtbb.
//
//   scaling_probe [threads,...] [repeats] [isa] [terrain]   e.g. scaling_probe 1,2,4,8,16 3 auto
// ("terrain": the default scene over the default procedural terrain, camera as scenes/terrain.json)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "clouds/renderer.h"

int main(int argc, char** argv) {
  std::vector<int> threads;
  {
    std::stringstream ss(argc > 1 ? argv[1] : "1,2,4,8,16");
    for (std::string t; std::getline(ss, t, ',');) threads.push_back(std::atoi(t.c_str()));
  }
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const clouds::Isa isa = clouds::parseIsa(argc > 3 ? argv[3] : "auto");
  clouds::Scene scene = clouds::defaultScene();  // 1920x1080, downsample 2, 128 steps
  if (argc > 4 && std::string(argv[4]) == "terrain") {
    scene.terrain = clouds::TerrainParams{};
    scene.camera.rotation_deg = {-20.f, 77.9f, 0.f};
  }
  auto textures = clouds::loadTextures(scene);
  std::printf("scaling_probe: default plate%s %dx%d ds%d steps %d, isa %s, %u hardware threads\n",
              scene.terrain ? " over terrain" : "", scene.width,
              scene.height, scene.clouds.downsample, scene.clouds.steps,
              clouds::isaName(clouds::resolveIsa(isa)), std::thread::hardware_concurrency());
  double t1 = 0;
  for (int n : threads) {
    clouds::RenderOptions o;
    o.threads = n;
    o.isa = isa;
    std::vector<std::pair<double, clouds::RenderTimings>> runs;
    for (int r = 0; r < repeats; ++r) {
      const clouds::Plate p = clouds::renderPlate(scene, *textures, o);
      runs.emplace_back(p.renderSeconds, p.timings);
    }
    std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const double med = runs[runs.size() / 2].first;
    if (n == threads.front()) t1 = med * n;  // normalise to one thread
    std::printf("threads %2d  median %.4f s  (min %.4f)  speedup %.2fx  efficiency %.0f%%\n", n, med, runs.front().first,
                t1 / med, 100.0 * t1 / med / n);
    const clouds::RenderTimings& t = runs[runs.size() / 2].second;  // the median run's stages
    std::printf("           setup %.4f  clouds %.4f  upscale %.4f", t.setup, t.clouds, t.upscale);
    if (scene.terrain)
      std::printf("  terrain build %.4f  shadow map %.4f  full-res pass %.4f  trace %.4f CPU s (%.2f M rays)",
                  t.terrainBuild, t.cloudShadowMap, t.terrainCompose, t.traceCpu, double(t.rays) * 1e-6);
    std::printf("\n");
  }
  return 0;
}
