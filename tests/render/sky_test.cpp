// The analytic daylight sky (render/preetham.h) and the backdrop made from it (render/sky.h):
// the paper's formulas at hand-computed points, the shape a clear sky has, the sun's disc
// where the sun is, the terrain's fog and fill from the same sky, and a plate it leaves alone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "kernel/uniforms.h"
#include "render/camera.h"
#include "render/preetham.h"
#include "render/seed_scene.h"
#include "render/sky.h"

using namespace clouds;

namespace {

constexpr double kPi = std::numbers::pi;

std::array<double, 3> dirAt(double elevationDeg, double azimuthDeg) {
  const double e = elevationDeg * kPi / 180, a = azimuthDeg * kPi / 180;
  return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

kernel::Vec3<float> toVec(const std::array<double, 3>& d) { return {float(d[0]), float(d[1]), float(d[2])}; }

double luminance(const sky::PreethamSky& s, double elevationDeg, double azimuthDeg) {
  return s.xyY(dirAt(elevationDeg, azimuthDeg))[2];
}

/// A plate with nothing in it: the preview is the backdrop alone.
Plate emptyPlate(int w, int h) {
  Plate p;
  p.width = w, p.height = h;
  p.rgba.assign(size_t(w) * h * 4, 0.f);
  return p;
}

/// The camera that looks straight at the scene's sun (Unity Euler: x pitch, + looks down).
CameraParams lookingAtTheSun(const SunParams& sun, float fovDeg) {
  CameraParams c;
  c.rotation_deg = {-sun.elevation_deg, sun.azimuth_deg + 180.f, 0.f};
  c.fov_deg = fovDeg;
  return c;
}

}  // namespace

// ---- the paper's formulas ------------------------------------------------------------------

TEST(Preetham, ZenithLuminanceAtHandComputedPoints) {
  // sun on the horizon: chi = 0, tan chi = 0, so Y_z = 2.4192 - 0.2155 T
  EXPECT_NEAR(sky::zenithLuminance(2.0, kPi / 2), 1.9882, 1e-12);
  EXPECT_NEAR(sky::zenithLuminance(6.0, kPi / 2), 1.1262, 1e-12);
  // sun at the zenith, T = 2: chi = (4/9 - 1/60) pi, tan chi = 4.331476
  EXPECT_NEAR(sky::zenithLuminance(2.0, 0.0), 15.50067, 1e-4);
  // T = 3, sun 40 degrees from the zenith
  EXPECT_NEAR(sky::zenithLuminance(3.0, 40.0 * kPi / 180), 8.21144, 1e-4);
}

TEST(Preetham, ZenithChromaticityAtHandComputedPoints) {
  // sun at the zenith: only the matrices' last column counts
  EXPECT_NEAR(sky::zenithChromaticityX(2.0, 0.0), 0.00394 * 2 + 0.25886, 1e-12);
  EXPECT_NEAR(sky::zenithChromaticityY(2.0, 0.0), 0.00516 * 2 + 0.26688, 1e-12);
  // theta_s = 1 rad: the rows' sums, (0, 0.00666, 0.22435) for x, dotted with (T^2, T, 1)
  EXPECT_NEAR(sky::zenithChromaticityX(2.0, 1.0), 0.23767, 1e-12);
  EXPECT_NEAR(sky::zenithChromaticityY(2.0, 1.0), 4 * (0.00275 - 0.00610 + 0.00317) +
                                                      2 * (-0.04214 + 0.08970 - 0.04153 + 0.00516) +
                                                      (0.15346 - 0.26756 + 0.06670 + 0.26688),
              1e-12);
}

TEST(Preetham, PerezDistributionAndItsHorizonLimit) {
  const sky::PerezCoefficients c = sky::luminanceCoefficients(2.0);
  EXPECT_NEAR(c.A, 0.1787 * 2 - 1.4630, 1e-15);
  EXPECT_NEAR(c.E, -0.0670 * 2 + 0.3703, 1e-15);
  // at the zenith looking at the sun: (1 + A e^B)(1 + C + E)
  EXPECT_NEAR(sky::perez(c, 1.0, 0.0), (1 + c.A * std::exp(c.B)) * (1 + c.C + c.E), 1e-12);
  // at the horizon the gradation term is 1 (B < 0), at and below it alike
  const double g = 0.7, indicatrix = 1 + c.C * std::exp(c.D * g) + c.E * std::cos(g) * std::cos(g);
  EXPECT_NEAR(sky::perez(c, 0.0, g), indicatrix, 1e-12);
  EXPECT_NEAR(sky::perez(c, -0.3, g), indicatrix, 1e-12);
  EXPECT_NEAR(sky::perez(c, 1e-4, g), indicatrix, 1e-9);  // continuous into the limit
}

TEST(Preetham, TheZenithIsTheZenithFit) {
  for (double T : {2.0, 4.0, 9.0})
    for (double e : {5.0, 30.0, 70.0}) {
      const sky::PreethamSky s(T, dirAt(e, 40));
      const std::array<double, 3> z = s.xyY({0, 1, 0});
      const double thetaS = (90 - e) * kPi / 180;
      EXPECT_NEAR(z[0], sky::zenithChromaticityX(T, thetaS), 1e-9) << T << " " << e;
      EXPECT_NEAR(z[1], sky::zenithChromaticityY(T, thetaS), 1e-9);
      EXPECT_NEAR(z[2], sky::zenithLuminance(T, thetaS), 1e-9 * z[2]);
    }
}

// ---- the shape of a clear sky ----------------------------------------------------------------

TEST(Preetham, BrightestNearTheSunFallingAwayAlongItsAltitude) {
  for (double T : {2.0, 3.0, 6.0}) {
    const sky::PreethamSky s(T, dirAt(30, 0));
    double last = luminance(s, 30, 2);
    for (double az = 4; az <= 90; az += 2) {  // the almucantar, away from the sun
      const double y = luminance(s, 30, az);
      EXPECT_LT(y, last) << "T " << T << " azimuth " << az;
      last = y;
    }
    EXPECT_GT(luminance(s, 30, 2), 3 * s.zenith()[2]);  // the circumsolar glow
  }
}

TEST(Preetham, ClearSkiesBrightenTowardsTheHorizonHazyOnesDarken) {
  // Away from the sun the gradation term 1 + A exp(B / cos theta) decides: A < 0 for a clear
  // sky, so the horizon (where the term is 1) is brighter than higher up; A > 0 above
  // T = 1.4630 / 0.1787 = 8.19, and a hazy sky darkens towards the horizon instead.
  for (double e : {20.0, 50.0}) {
    const sky::PreethamSky clear(2.0, dirAt(e, 0)), hazy(10.0, dirAt(e, 0));
    EXPECT_GT(luminance(clear, 0, 180), clear.zenith()[2]) << e;
    EXPECT_GT(luminance(clear, 0, 180), luminance(clear, 45, 180)) << e;
    EXPECT_GT(luminance(clear, 45, 180), luminance(clear, 70, 180)) << e;
    EXPECT_LT(luminance(hazy, 0, 180), luminance(hazy, 45, 180)) << e;
  }
  EXPECT_LT(sky::luminanceCoefficients(8.1).A, 0.0);
  EXPECT_GT(sky::luminanceCoefficients(8.3).A, 0.0);
}

TEST(Preetham, ZenithDarkensAsTheSunSinks) {
  for (double T : {2.0, 4.0, 8.0}) {
    double last = sky::zenithLuminance(T, 0);
    for (double deg = 5; deg <= 90; deg += 5) {
      const double y = sky::zenithLuminance(T, deg * kPi / 180);
      EXPECT_LT(y, last) << T << " " << deg;
      EXPECT_GT(y, 0);
      last = y;
    }
  }
}

TEST(Preetham, HazeWhitensTheZenith) {
  // the zenith chromaticity moves towards the white point as the turbidity grows
  const double wx = 0.3127, wy = 0.3290, thetaS = 40 * kPi / 180;
  double last = 1;
  for (double T : {2.0, 4.0, 6.0, 8.0, 10.0}) {
    const double dx = sky::zenithChromaticityX(T, thetaS) - wx, dy = sky::zenithChromaticityY(T, thetaS) - wy;
    const double d = std::sqrt(dx * dx + dy * dy);
    EXPECT_LT(d, last) << T;
    EXPECT_LT(sky::zenithChromaticityX(T, thetaS), wx);  // still blue of white
    last = d;
  }
}

TEST(Preetham, BelowTheHorizonIsTheHorizon) {
  const sky::PreethamSky s(3, dirAt(25, 10));
  const std::array<double, 3> h = s.xyY(dirAt(0, 70)), b = s.xyY(dirAt(-20, 70));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[size_t(k)], h[size_t(k)], 1e-9 * std::fabs(h[size_t(k)]) + 1e-12);
}

// ---- the backdrop ------------------------------------------------------------------------------

TEST(SkyBackdrop, TheDefaultSkyIsBlueAboveAndPaleAtTheHorizon) {
  const Scene s = defaultScene();
  const SkyBackdrop sky(s);
  ASSERT_TRUE(sky.analytic());
  const kernel::Vec3<float> z = sky.color({0, 1, 0});
  EXPECT_GT(z.z, z.y);
  EXPECT_GT(z.y, z.x);
  EXPECT_GT(z.z - z.x, 0.2f);  // clearly blue, not grey
  // the horizon away from the sun: lighter and less saturated than the zenith
  const kernel::Vec3<float> sunDir = kernel::sunDirection(s.sun.elevation_deg, s.sun.azimuth_deg);
  const kernel::Vec3<float> h = sky.color({-sunDir.x, 0.f, -sunDir.z});
  EXPECT_GT(h.x + h.y + h.z, z.x + z.y + z.z);
  EXPECT_LT(h.z - h.x, z.z - z.x);
  for (float el : {-30.f, -1.f, 0.f, 10.f, 45.f, 89.f})
    for (float az : {0.f, 90.f, 200.f}) {
      const std::array<double, 3> d = dirAt(el, az);
      const kernel::Vec3<float> c = sky.color(toVec(d));
      for (float v : {c.x, c.y, c.z}) {
        EXPECT_GE(v, 0.f);
        EXPECT_LE(v, 1.f);
      }
    }
  // the sky fill is a bluish light, of the order of the gradient's
  EXPECT_GT(sky.fill()[2], sky.fill()[0]);
  EXPECT_GT(sky.fill()[1], 0.2f);
  EXPECT_LT(sky.fill()[2], 0.8f);
}

TEST(SkyBackdrop, GradientIsTheEarlierSky) {
  Scene s = defaultScene();
  s.background.kind = BackgroundKind::Gradient;
  const SkyBackdrop sky(s);
  EXPECT_FALSE(sky.analytic());
  for (float el : {-20.f, -2.f, 0.f, 5.f, 40.f, 90.f}) {
    const kernel::Vec3<float> d = toVec(dirAt(el, 30));
    const kernel::Vec3<float> a = sky.color(d), b = gradientSkyColor(d), c = sky.haze(d);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(c.x, b.x);
  }
  EXPECT_EQ(sky.fill(), (std::array<float, 3>{0.30f, 0.38f, 0.45f}));
}

TEST(SkyBackdrop, TurbidityAndTheSunMoveTheSky) {
  Scene clear = defaultScene(), hazy = defaultScene();
  clear.sky.turbidity = 2.f;
  hazy.sky.turbidity = 8.f;
  const kernel::Vec3<float> a = SkyBackdrop(clear).color({0, 1, 0}), b = SkyBackdrop(hazy).color({0, 1, 0});
  EXPECT_GT(a.z - a.x, b.z - b.x);  // haze whitens the zenith
  // the sun sinking below the horizon dims the sky (the shader's sun ramp)
  Scene dusk = defaultScene(), night = defaultScene();
  dusk.sun.elevation_deg = 0.f;
  night.sun.elevation_deg = -20.f;
  const kernel::Vec3<float> d = SkyBackdrop(dusk).color({0, 1, 0}), n = SkyBackdrop(night).color({0, 1, 0});
  EXPECT_LT(n.x + n.y + n.z, 0.8f * (d.x + d.y + d.z));
}

// ---- the sun's disc ----------------------------------------------------------------------------

TEST(SkyBackdrop, SunDiscWhereTheSunIs) {
  for (float elevation : {50.f, 12.f, 3.f}) {
    Scene s = defaultScene();
    s.sun = {elevation, -30.f};
    s.width = 64, s.height = 64;
    // a narrow view beside the sun: the disc (0.5 degrees) spans several pixels off-centre
    s.camera = lookingAtTheSun(s.sun, 4.f);
    s.camera.rotation_deg[1] += 0.6f;
    s.camera.rotation_deg[0] -= 0.3f;
    const Image8 img = compositePreview(s, emptyPlate(s.width, s.height));
    const kernel::Vec3<float> sun = kernel::sunDirection(s.sun.elevation_deg, s.sun.azimuth_deg);
    const kernel::ShaderUniforms u = kernel::computeUniforms(s);
    const int disc[3] = {int(std::lround(255 * u.sunColor.x)), int(std::lround(255 * u.sunColor.y)),
                         int(std::lround(255 * u.sunColor.z))};
    const CameraFrame cam = makeCameraFrame(s.camera, s.width, s.height);
    int inside = 0, outside = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const kernel::Vec3<float> d = kernel::cameraDirection(cam, (x + 0.5) / s.width, 1.0 - (y + 0.5) / s.height);
        const double deg = std::acos(std::min(1.0, double(d.x * sun.x + d.y * sun.y + d.z * sun.z))) * 180 / kPi;
        int off = 0;  // how far the pixel is from the disc's colour
        for (int k = 0; k < 3; ++k) off = std::max(off, std::abs(int(img.at(x, s.height - 1 - y, k)) - disc[k]));
        if (deg < 0.4) {
          EXPECT_LE(off, 1) << "elevation " << elevation << ": pixel " << x << "," << y << " inside the disc";
          ++inside;
        } else if (deg > 0.65) {
          EXPECT_GT(off, 8) << "elevation " << elevation << ": pixel " << x << "," << y << " " << deg << " deg away";
          ++outside;
        }
      }
    EXPECT_GT(inside, 20) << elevation;
    EXPECT_GT(outside, 3000) << elevation;
  }
}

TEST(SkyBackdrop, NoDiscOutOfViewOrOnTheGradient) {
  Scene s = defaultScene();
  s.width = 48, s.height = 48;
  s.camera = lookingAtTheSun(s.sun, 6.f);
  s.background.kind = BackgroundKind::Gradient;
  const Image8 grad = compositePreview(s, emptyPlate(s.width, s.height));
  // the gradient has no disc: the centre is its plain sky colour
  const CameraFrame cam = makeCameraFrame(s.camera, s.width, s.height);
  const kernel::Vec3<float> g = gradientSkyColor(kernel::cameraDirection(cam, 24.5 / 48, 1.0 - 24.5 / 48));
  EXPECT_EQ(int(grad.at(24, 48 - 1 - 24, 2)), int(std::lround(255 * g.z)));
  // looking away from the sun: nowhere in the image is the disc's colour
  s.background.kind = BackgroundKind::Sky;
  s.camera.rotation_deg[1] += 180.f;
  const Image8 away = compositePreview(s, emptyPlate(s.width, s.height));
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  int discLike = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      discLike += std::abs(int(away.at(x, y, 2)) - int(std::lround(255 * u.sunColor.z))) <= 1 &&
                  std::abs(int(away.at(x, y, 0)) - 255) <= 1;
  EXPECT_EQ(discLike, 0);
}

// The preview interpolates the analytic sky's haze over a grid of a few pixels (render/
// output.cpp): against the sky evaluated at every pixel, no byte moves by more than one step,
// and hardly any moves at all; over the horizon's bend and around the sun too.
TEST(SkyBackdrop, PreviewSkyIsThePerPixelSkyWithinOneStep) {
  for (float pitch : {-30.f, 0.f, 45.f}) {  // (45: the horizon across the middle)
    Scene s = defaultScene();
    s.width = 333, s.height = 187;  // not multiples of the grid's step
    s.camera = lookingAtTheSun(s.sun, 40.f);
    s.camera.rotation_deg[0] += pitch;
    const Image8 img = compositePreview(s, emptyPlate(s.width, s.height));
    const SkyBackdrop sky(s);
    const CameraFrame cam = makeCameraFrame(s.camera, s.width, s.height);
    int moved = 0, worst = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const auto c = sky.color(kernel::cameraDirection(cam, (x + 0.5) / s.width, 1.0 - (y + 0.5) / s.height));
        const float want[3] = {c.x, c.y, c.z};
        for (int k = 0; k < 3; ++k) {
          const int d = std::abs(int(img.at(x, s.height - 1 - y, k)) - int(std::lround(255 * want[k])));
          worst = std::max(worst, d);
          moved += d != 0;
        }
      }
    EXPECT_LE(worst, 1) << pitch;
    EXPECT_LT(moved, s.width * s.height * 3 / 100) << pitch;  // under 1 % of the bytes
  }
}

// ---- the plate it leaves alone, and the terrain it lights ----------------------------------

TEST(SkyBackdrop, ThePlateDoesNotDependOnTheBackground) {
  Scene base = test::smallDefaultScene(48, 27, 24);
  auto tex = loadTextures(base);
  const Plate ref = renderPlate(base, *tex);
  auto variant = [&](auto change) {
    Scene s = base;
    change(s);
    return renderPlate(s, *tex);
  };
  for (const Plate& p : {variant([](Scene& s) { s.background.kind = BackgroundKind::Gradient; }),
                         variant([](Scene& s) { s.background.kind = BackgroundKind::None; }),
                         variant([](Scene& s) {
                           s.background.kind = BackgroundKind::Color;
                           s.background.color = {1, 0, 0};
                         }),
                         variant([](Scene& s) { s.sky.turbidity = 9.f; })}) {
    EXPECT_TRUE(test::sameBits(p.rgba, ref.rgba));
    EXPECT_TRUE(test::sameBits(p.volumeAlpha, ref.volumeAlpha));
    EXPECT_TRUE(test::sameBits(p.cloudDistance, ref.cloudDistance));
  }
}

TEST(SkyBackdrop, TerrainFogAndFillComeFromTheSky) {
  Scene s = demoScene();
  s.width = 40, s.height = 24;
  s.clouds.steps = 8;
  s.clouds.density = 0.f;  // no clouds: the beauty is the terrain and the sky
  TerrainParams t;
  t.height_scale_m = 0.f;
  t.size_m = {4000.f, 4000.f};
  t.position = {-2000.f, 0.f, -2000.f};
  t.procedural.resolution = 33;
  t.fog.distance_m = 1.f;  // every hit is fogged all the way: the ground shows the fog colour
  s.terrain = t;
  s.camera.position = {0.f, 20.f, 0.f};
  s.camera.rotation_deg = {10.f, 0.f, 0.f};  // the lower rows see the ground, the upper ones the sky
  auto tex = loadTextures(s);
  Scene gradient = s;
  gradient.background.kind = BackgroundKind::Gradient;
  const Plate sky = renderPlate(s, *tex), grad = renderPlate(gradient, *tex);
  EXPECT_TRUE(test::sameBits(sky.rgba, grad.rgba));
  EXPECT_TRUE(test::sameBits(sky.depth, grad.depth));
  EXPECT_TRUE(test::sameBits(sky.cloudShadow, grad.cloudShadow));
  const SkyBackdrop backdrop(s);
  const CameraFrame cam = makeCameraFrame(s.camera, s.width, s.height);
  int hits = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const size_t i = size_t(y) * s.width + x;
      if (!(sky.depth[i] < 1e5f)) continue;  // a sky pixel
      ++hits;
      const kernel::Vec3<float> d = kernel::cameraDirection(cam, (x + 0.5) / s.width, 1.0 - (y + 0.5) / s.height);
      const kernel::Vec3<float> fog = backdrop.haze(d), old = gradientSkyColor(d);
      EXPECT_NEAR(sky.beauty[i * 4 + 0], fog.x, 1e-4f) << x << "," << y;
      EXPECT_NEAR(sky.beauty[i * 4 + 2], fog.z, 1e-4f);
      EXPECT_NEAR(grad.beauty[i * 4 + 2], old.z, 1e-4f);
    }
  EXPECT_GT(hits, 100);
  // and the ground's sky light is the sky's fill: fog off, the two skies light it differently
  s.terrain->fog.distance_m = std::numeric_limits<float>::infinity();
  gradient.terrain->fog.distance_m = std::numeric_limits<float>::infinity();
  const Plate litSky = renderPlate(s, *tex), litGrad = renderPlate(gradient, *tex);
  EXPECT_FALSE(test::sameBits(litSky.beauty, litGrad.beauty));
}
