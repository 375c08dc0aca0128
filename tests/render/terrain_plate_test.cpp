// The terrain in a plate: depth for the march, held-out clouds, the hidden high layer, cloud
// shadows that match Beer's law and follow the sun, and no Embree device without terrain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "common/uniform_clouds.h"
#include "kernel/uniforms.h"
#include "render/terrain_pass.h"
#include "render/seed_scene.h"
#include "render/texture_views.h"
#include "render/tile_job.h"
#include "terrain/terrain.h"

using namespace clouds;

namespace {

/// Full-coverage weather inside a disc of `radius` texels at the map's centre (everywhere if 0).
TextureSet blobTextures(int size, float radius) {
  return test::uniformCloudTextures(size, [&](int x, int y) {
    const float dx = x + 0.5f - size / 2.f, dy = y + 0.5f - size / 2.f;
    return uint8_t(radius <= 0 || dx * dx + dy * dy < radius * radius ? 255 : 0);
  });
}

/// A uniform cloud layer of density m over a flat terrain at y = 0, layer [1500, 2500].
Scene flatScene(float m) {
  Scene s = demoScene();
  s.width = 48;
  s.height = 27;
  CloudParams& c = s.clouds;
  test::makeDensityUniform(c, m);
  c.cloud_thickness = 1000.f;
  c.weather_scale = 0.5f;  // the weather map spans 8 km, centred on the origin
  TerrainParams t;
  t.height_scale_m = 0.f;  // flat at position.y = 0
  t.size_m = {16000.f, 16000.f};
  t.position = {-8000.f, 0.f, -8000.f};
  t.procedural.resolution = 65;
  s.terrain = t;
  return s;
}

}  // namespace

TEST(TerrainPlate, NoTerrainCreatesNoDevice) {
  Scene s = defaultScene();
  s.width = 16;
  s.height = 9;
  auto t = loadTextures(s);
  Plate p = renderPlate(s, *t);
  EXPECT_EQ(Terrain::liveDevices(), 0);
  EXPECT_TRUE(p.beauty.empty());
  EXPECT_TRUE(p.depth.empty());
}

TEST(TerrainPlate, FlatGroundDepthIsThePlaneDistance) {
  Scene s = flatScene(0.02f);
  s.camera.position = {0.f, 10.f, 0.f};
  s.camera.rotation_deg = {30.f, 0.f, 0.f};  // looking down: every pixel sees the ground
  TextureSet t = blobTextures(64, 0);
  Plate p = renderPlate(s, t);
  ASSERT_EQ(p.depth.size(), size_t(s.width) * s.height);
  const CameraFrame cam = makeCameraFrame(s.camera, s.width, s.height);
  for (int y = 0; y < s.height; y += 5)
    for (int x = 0; x < s.width; x += 7) {
      auto d = kernel::cameraDirection(cam, (x + 0.5) / s.width, 1.0 - (y + 0.5) / s.height);
      ASSERT_LT(d.y, 0.f);
      const float expect = 10.f / -d.y;
      EXPECT_NEAR(p.depth[size_t(y) * s.width + x], expect, 1e-3f * expect) << x << " " << y;
      // the clouds are above the camera and the ground is in front of them: held out
      EXPECT_EQ(p.rgba[(size_t(y) * s.width + x) * 4 + 3], 0.f);
      EXPECT_EQ(p.beauty[(size_t(y) * s.width + x) * 4 + 3], 1.f);
    }
}

TEST(TerrainPlate, DepthQueriesWiderThanEmbreePacketsMatchOneRayAtATime) {
  // The tile kernel asks for one packet's depths at once, and AVX2's packets (32 lanes, the
  // widest allowed) are wider than Embree's 16-ray packets: every ray must get its own
  // ground distance.
  Scene s = flatScene(0.02f);
  s.camera.position = {0.f, 10.f, 0.f};
  s.camera.rotation_deg = {30.f, 0.f, 0.f};
  TextureSet t = blobTextures(64, 0);
  PaddedTextures storage;
  auto tx = makeShaderTextures(t, storage);
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  const TerrainPass pass(s, u, tx, Isa::Scalar);
  constexpr int n = kMaxPacketRays;
  float dx[n], dy[n], dz[n], depth[n];
  bool needed[n];
  for (int k = 0; k < n; ++k) {
    const float a = 0.05f * k, down = 0.2f + 0.01f * k, len = std::sqrt(1.f + down * down);
    dx[k] = std::sin(a) / len, dy[k] = -down / len, dz[k] = std::cos(a) / len;
    needed[k] = k % 7 != 3;  // a few lanes need no depth: they keep the sky's
  }
  TerrainPass::traceDepth(&pass, n, dx, dy, dz, needed, depth);
  const float sky = 100.f * s.camera.far_plane;
  for (int k = 0; k < n; ++k) {
    if (!needed[k]) {
      EXPECT_EQ(depth[k], sky) << k;
      continue;
    }
    float one;
    const bool yes = true;
    TerrainPass::traceDepth(&pass, 1, &dx[k], &dy[k], &dz[k], &yes, &one);
    EXPECT_EQ(depth[k], one) << k;
    EXPECT_NEAR(one, 10.f / -dy[k], 1e-3f * one) << k;  // the flat ground at y = 0
  }
}

TEST(TerrainPlate, CloudsAndHighLayerBehindAMountainDoNotAppear) {
  // a 20 km wall across the view 1 km ahead: every ray that meets it does so before the
  // cloud layer and before the high layer
  Scene s = flatScene(0.05f);
  s.camera.position = {0.f, 2.f, 0.f};
  s.camera.rotation_deg = {-20.f, 0.f, 0.f};
  s.clouds.coverage_high = 2.f;  // a visible high layer everywhere
  TextureSet t = blobTextures(64, 0);
  t.alto.texels.assign(4, 200);
  Scene open = s;
  open.terrain.reset();
  Plate sky = renderPlate(open, t);
  // heightmap: rows j (along z) 0 and 1 at height 0, rows 2 and 3 at 1 (x 20 km)
  const auto dir = std::filesystem::temp_directory_path() / ("terrain_wall_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ImageF wall(4, 4, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) wall.at(x, y) = y >= 2 ? 1.f : 0.f;
  writeImageExr(dir / "wall.exr", wall);
  s.terrain->heightmap = (dir / "wall.exr").string();
  s.terrain->height_scale_m = 20000.f;
  s.terrain->size_m = {40000.f, 1020.f};  // rows at z = 0, 340, 680, 1020: the wall rises over 340 m
  s.terrain->position = {-20000.f, 0.f, 0.f};
  Plate p = renderPlate(s, t);
  std::filesystem::remove_all(dir);
  int blocked = 0;
  const CameraFrame cam = makeCameraFrame(s.camera, s.width, s.height);
  for (size_t i = 0; i < p.depth.size(); ++i) {
    const int x = int(i % s.width), y = int(i / s.width);
    if (kernel::cameraDirection(cam, (x + 0.5) / s.width, 1.0 - (y + 0.5) / s.height).y < 0.05f) continue;
    if (p.depth[i] >= 100.f * s.camera.far_plane) continue;  // over the wall: sky
    ++blocked;
    EXPECT_GT(sky.rgba[i * 4 + 3], 0.f);  // without the wall this pixel shows cloud
    EXPECT_EQ(p.rgba[i * 4 + 3], 0.f) << i;  // with it, nothing: no volume, no high layer
  }
  EXPECT_GT(blocked, int(p.depth.size() / 4));
}

TEST(TerrainPlate, BlobShadowMatchesBeerAndFollowsTheSun) {
  const float m = 0.02f;
  Scene s = flatScene(m);
  TextureSet t = blobTextures(64, 12.f);  // a disc of radius 12/64 * 8 km = 1.5 km at the origin
  PaddedTextures storage;
  auto tx = makeShaderTextures(t, storage);
  // sun overhead: the shadow is below the blob, as dark as Beer's law through 1000 m
  s.sun.elevation_deg = 90.f;
  kernel::ShaderUniforms u = kernel::computeUniforms(s);
  TerrainPass over(s, u, tx);
  const double beer = std::exp(-double(m) * 1000.0 / 48.0 * s.clouds.density);
  EXPECT_NEAR(over.cloudShadow(0.f, 0.f), beer, 2e-3);
  EXPECT_NEAR(over.cloudShadow(3000.f, 0.f), 1.f, 1e-6);  // open sky beside it
  // sun at 60 degrees towards -z: the shadow moves to +z by about 2000 * cot(60) = 1155 m
  // (the layer's middle is at 2000 m)
  s.sun.elevation_deg = 60.f;
  s.sun.azimuth_deg = 0.f;
  u = kernel::computeUniforms(s);
  TerrainPass tilted(s, u, tx);
  const auto& map = tilted.shadowMap();
  double darkest = 2, weight = 0, moment = 0;
  for (int j = 0; j < map.size; ++j) {
    const float z = map.z0 + j * map.dz, v = tilted.cloudShadow(0.f, z);
    if (std::fabs(z) > 3500.f) continue;  // the mirrored weather map repeats the blob at +-8 km
    darkest = std::min<double>(darkest, v);
    weight += 1.0 - v;
    moment += (1.0 - v) * z;
  }
  EXPECT_NEAR(moment / weight, 1155.0, 100.0);  // the shadow's centre
  // the slanted path through the layer is 1000 / sin(60) m long
  EXPECT_NEAR(darkest, std::exp(-double(m) * 1000.0 / std::sin(60.0 * M_PI / 180.0) / 48.0), 5e-3);
}

TEST(TerrainPlate, CloudShadowMapHasTheSameBitsForEveryIsa) {
  // The seed-asset clouds over the default procedural terrain: a map with real structure.
  Scene s = test::seedAssetScene(32, 18, 64);
  s.terrain = TerrainParams{};
  auto t = loadTextures(s);
  PaddedTextures storage;
  auto tx = makeShaderTextures(*t, storage);
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  const TerrainPass scalar(s, u, tx, Isa::Scalar);
  const auto& ref = scalar.shadowMap().transmittance;
  const auto [lo, hi] = std::minmax_element(ref.begin(), ref.end());
  ASSERT_LT(*lo, 0.5f);  // some ground lies under thick cloud...
  ASSERT_EQ(*hi, 1.f);   // ...and some under open sky
  for (Isa isa : {Isa::Sse4, Isa::Avx2, Isa::Avx512}) {
    if (!isaSupported(isa)) continue;
    const TerrainPass simd(s, u, tx, isa);
    const auto& map = simd.shadowMap().transmittance;
    ASSERT_EQ(map.size(), ref.size());
    size_t differ = 0;
    for (size_t i = 0; i < ref.size(); ++i) differ += std::memcmp(&map[i], &ref[i], sizeof(float)) != 0;
    EXPECT_EQ(differ, 0u) << isaName(isa);
  }
}

TEST(TerrainPlate, ATerrainOutOfViewBuildsNothingAndChangesNothing) {
  // From the demo camera looking 60 degrees up (the view spans 30..90): every ray passes over
  // the hills, so the terrain costs its heights only: no Embree scene, no shadow map, and the
  // cloud plate is the one without terrain, bit for bit.
  Scene s = test::seedAssetScene(40, 24, 32);
  s.camera.rotation_deg = {-60.f, 77.9f, 0.f};
  auto t = loadTextures(s);
  const Plate bare = renderPlate(s, *t);
  s.terrain = TerrainParams{};
  PaddedTextures storage;
  auto tx = makeShaderTextures(*t, storage);
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  EXPECT_EQ(TerrainPass(s, u, tx).terrain(), nullptr);
  const Plate p = renderPlate(s, *t);
  ASSERT_EQ(p.rgba.size(), bare.rgba.size());
  EXPECT_EQ(std::memcmp(p.rgba.data(), bare.rgba.data(), p.rgba.size() * sizeof(float)), 0);
  for (size_t i = 0; i < p.depth.size(); ++i) {
    ASSERT_EQ(p.depth[i], 100.f * s.camera.far_plane) << i;
    ASSERT_EQ(p.cloudShadow[i], 1.f) << i;
  }
  EXPECT_EQ(p.timings.rays, 0);
  // looking level again, the hills are in view and the terrain is built
  s.camera.rotation_deg = {-20.f, 77.9f, 0.f};
  const kernel::ShaderUniforms level = kernel::computeUniforms(s);
  EXPECT_NE(TerrainPass(s, level, tx).terrain(), nullptr);
}
