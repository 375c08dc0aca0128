// Any camera (clouds/renderer.h Projection, RenderOptions::rays): caller-supplied rays, the
// lat-long and cube sky domes against OpenEXR's own envmap functions, against the radiance
// query of their directions, and the lat-long dome against the pinhole plate of the same
// directions.
#include <gtest/gtest.h>
#include <OpenEXR/ImfEnvmap.h>
#include <OpenEXR/ImfEnvmapAttribute.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "clouds/error.h"
#include "clouds/query.h"
#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "render/camera.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

Scene smallScene(int w, int h) {
  Scene s = test::smallDefaultScene(w, h, 32);
  s.clouds.downsample = 1;
  s.clouds.jitter = Jitter::Off;  // the jitter is a function of the pixel, not of the direction
  return s;
}

}  // namespace

TEST(Projection, CallerRaysOfThePinholeAreThePinholePlate) {
  // the rays the tile kernel forms, handed in: every layer's bits (blue jitter, downsample 2)
  Scene s = test::smallDefaultScene(64, 36, 32);
  auto textures = loadTextures(s);
  const Plate pinhole = renderPlate(s, *textures);
  const std::vector<float> rays = projectionRays(s, Projection::Pinhole);
  RenderOptions o;
  o.rays = rays;
  const Plate given = renderPlate(s, *textures, o);
  EXPECT_TRUE(test::sameBits(pinhole.rgba, given.rgba));
  EXPECT_TRUE(test::sameBits(pinhole.volumeAlpha, given.volumeAlpha));
  EXPECT_TRUE(test::sameBits(pinhole.cloudDistance, given.cloudDistance));
  EXPECT_TRUE(test::sameBits(pinhole.samples, given.samples));
}

TEST(Projection, EnvmapDirectionsAreOpenExrsWithXNegated) {
  const Imath::Box2i ll(Imath::V2i(0, 0), Imath::V2i(63, 31)), cube(Imath::V2i(0, 0), Imath::V2i(15, 95));
  for (int y = 0; y < 32; y += 3)
    for (int x = 0; x < 64; x += 5) {
      const Imath::V3f e = Imf::LatLongMap::direction(ll, Imath::V2f(float(x), float(y))).normalized();
      const Float3 d = envmapDirection(Projection::LatLong, 64, 32, x, y);
      EXPECT_NEAR(d[0], -e.x, 2e-6) << x << "," << y;
      EXPECT_NEAR(d[1], e.y, 2e-6);
      EXPECT_NEAR(d[2], e.z, 2e-6);
    }
  for (int f = 0; f < 6; ++f)
    for (int b = 0; b < 16; b += 3)
      for (int a = 0; a < 16; a += 3) {
        const Imf::CubeMapFace face = Imf::CubeMapFace(f);
        const Imath::V2f pos = Imf::CubeMap::pixelPosition(face, cube, Imath::V2f(float(a), float(b)));
        const Imath::V3f e = Imf::CubeMap::direction(face, cube, Imath::V2f(float(a), float(b))).normalized();
        const Float3 d = envmapDirection(Projection::CubeMap, 16, 96, pos.x, pos.y);
        EXPECT_NEAR(d[0], -e.x, 2e-6) << f << ": " << a << "," << b;
        EXPECT_NEAR(d[1], e.y, 2e-6);
        EXPECT_NEAR(d[2], e.z, 2e-6);
      }
}

TEST(Projection, DomePixelsAreTheRadianceOfTheirDirections) {
  for (Projection p : {Projection::LatLong, Projection::CubeMap}) {
    Scene s = p == Projection::LatLong ? smallScene(64, 32) : smallScene(12, 72);
    auto textures = loadTextures(s);
    RenderOptions o;
    o.projection = p;
    const Plate plate = renderPlate(s, *textures, o);
    EXPECT_EQ(plate.projection, p);
    std::vector<float> dx, dy, dz;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const Float3 d = envmapDirection(p, s.width, s.height, x, y);
        dx.push_back(d[0]), dy.push_back(d[1]), dz.push_back(d[2]);
      }
    CloudQuery q(s, textures);
    std::vector<float> rgba(dx.size() * 4);
    q.radiance({dx, dy, dz}, {rgba});
    EXPECT_TRUE(test::sameBits(rgba, plate.rgba)) << projectionName(p);
    double alpha = 0;
    for (size_t i = 3; i < rgba.size(); i += 4) alpha += rgba[i];
    EXPECT_GT(alpha, 1.0);
  }
}

TEST(Projection, LatLongPixelsAreThePinholePixelsOfTheirDirections) {
  // The pinhole plate, sampled bilinearly at the pinhole image position of each lat-long
  // pixel's direction, against the lat-long pixel: the same clouds up to the resampling
  // (a mirrored or rotated map would put other clouds there).
  Scene pin = smallScene(320, 180);
  pin.camera.rotation_deg = {-25.f, 40.f, 0.f};
  auto textures = loadTextures(pin);
  const Plate pinhole = renderPlate(pin, *textures);
  Scene dome = pin;
  dome.width = 1440, dome.height = 720;
  RenderOptions o;
  o.projection = Projection::LatLong;
  const Plate ll = renderPlate(dome, *textures, o);
  const CameraFrame f = makeCameraFrame(pin.camera, pin.width, pin.height);
  auto compare = [&](bool mirror) {
    double err = 0, signal = 0;
    int n = 0;
    for (int y = 0; y < dome.height; ++y)
      for (int x = 0; x < dome.width; ++x) {
        Float3 d = envmapDirection(Projection::LatLong, dome.width, dome.height, x, y);
        if (mirror) d[0] = -d[0];
        // camera coordinates of d, then its image position
        double c[3];
        for (int k = 0; k < 3; ++k) c[k] = (k == 0 ? f.right : k == 1 ? f.up : f.forward)[0] * d[0] +
                                           (k == 0 ? f.right : k == 1 ? f.up : f.forward)[1] * d[1] +
                                           (k == 0 ? f.right : k == 1 ? f.up : f.forward)[2] * d[2];
        if (c[2] <= 0) continue;
        const double u = 0.5 * (c[0] / c[2] / (f.tanHalfFov * f.aspect) + 1), v = 0.5 * (c[1] / c[2] / f.tanHalfFov + 1);
        const double px = u * pin.width - 0.5, py = (1 - v) * pin.height - 0.5;
        if (px < 1 || py < 1 || px > pin.width - 2 || py > pin.height - 2) continue;
        const int x0 = int(px), y0 = int(py);
        const double tx = px - x0, ty = py - y0;
        auto at = [&](int a, int b) { return double(pinhole.rgba[(size_t(b) * pin.width + a) * 4 + 3]); };
        const double s = (at(x0, y0) * (1 - tx) + at(x0 + 1, y0) * tx) * (1 - ty) + (at(x0, y0 + 1) * (1 - tx) + at(x0 + 1, y0 + 1) * tx) * ty;
        const double l = ll.rgba[(size_t(y) * dome.width + x) * 4 + 3];
        err += std::fabs(s - l), signal += s, ++n;
      }
    EXPECT_GT(n, 5000);
    EXPECT_GT(signal / n, 0.05) << "the view must hold clouds";
    return err / n;
  };
  const double right = compare(false), mirrored = compare(true);
  std::printf("lat-long vs pinhole: mean alpha difference %.4f, mirrored map %.4f\n", right, mirrored);
  EXPECT_LT(right, 0.02);
  EXPECT_GT(mirrored, 4 * right);
}

TEST(Projection, TheExrCarriesTheEnvmapAttribute) {
  Scene s = smallScene(32, 16);
  auto textures = loadTextures(s);
  RenderOptions o;
  o.projection = Projection::LatLong;
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "libclouds-envmap-test.exr";
  writePlateExr(file, s, renderPlate(s, *textures, o));
  {
    Imf::InputFile in(file.c_str());
    const auto* a = in.header().findTypedAttribute<Imf::EnvmapAttribute>("envmap");
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->value(), Imf::ENVMAP_LATLONG);
  }
  writePlateExr(file, s, renderPlate(s, *textures));
  {
    Imf::InputFile in(file.c_str());
    EXPECT_EQ(in.header().findTypedAttribute<Imf::EnvmapAttribute>("envmap"), nullptr);
  }
  std::filesystem::remove(file);
}

TEST(Projection, BadLayoutsAreClearErrors) {
  Scene s = smallScene(30, 20);
  auto textures = loadTextures(s);
  RenderOptions o;
  o.projection = Projection::LatLong;
  EXPECT_THROW(renderPlate(s, *textures, o), Error);
  o.projection = Projection::CubeMap;
  EXPECT_THROW(renderPlate(s, *textures, o), Error);
  Scene t = s;
  t.width = 40, t.height = 20;
  t.terrain = TerrainParams{};
  o.projection = Projection::LatLong;
  EXPECT_THROW(renderPlate(t, *textures, o), Error);
  RenderOptions r;
  std::vector<float> rays(5);
  r.rays = rays;
  EXPECT_THROW(renderPlate(s, *textures, r), Error);
  EXPECT_THROW(parseProjection("fisheye"), Error);
}
