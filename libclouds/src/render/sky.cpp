// The sky behind the clouds (render/sky.h).
#include "render/sky.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kernel/uniforms.h"

namespace clouds {

kernel::Vec3<float> gradientSkyColor(const kernel::Vec3<float>& d) {
  const float zenith[3] = {0.16f, 0.45f, 0.72f}, horizon[3] = {0.68f, 0.80f, 0.90f}, ground[3] = {0.42f, 0.45f, 0.47f};
  float out[3];
  if (d.y >= 0.f) {
    float t = std::pow(d.y, 0.45f);
    for (int k = 0; k < 3; ++k) out[k] = horizon[k] + (zenith[k] - horizon[k]) * t;
  } else {
    float t = std::min(1.f, -d.y * 8.f);
    for (int k = 0; k < 3; ++k) out[k] = horizon[k] + (ground[k] - horizon[k]) * t;
  }
  return {out[0], out[1], out[2]};
}

namespace {

// The gradient's sky fill: a pale blue (the demo's ambient factor 0.3 gives about 0.4, so
// ground under a thick cloud, which passes no direct sun, stays visibly green).
constexpr std::array<float, 3> kGradientFill = {0.30f, 0.38f, 0.45f};

// Luminance (kcd/m^2) to the tone curve's input: the clear sky's zenith at the default sun
// (elevation 50, turbidity 2: 4.9 kcd/m^2) comes out at about 0.25 before the curve, a mid
// blue after it, and the bright sky around the sun saturates towards white.
constexpr double kExposure = 0.05;
// The white balance is set on the horizon of the scene's sky with the sun this high: the
// mean colour of that ring is taken to white (as an eye or a camera adapts to daylight, and
// the model's own horizon is a little magenta of D65), while a low sun keeps its warmth.
constexpr double kWhiteBalanceSunDeg = 50.0;
// The disc's angular radius: twice the real sun's 0.27 degrees, so that it reads at preview
// sizes (5 pixels across at 1920x1080 and a 60-degree field of view).
constexpr double kSunRadiusDeg = 0.5;
// The share of the disc's radius over which its edge fades (anti-aliasing).
constexpr double kSunEdge = 0.15;
// Below the horizon the sky fades to a ground haze: darker and greyer, reached 1/8 down.
constexpr double kGroundDepth = 8.0, kGroundLevel = 0.6, kGroundGrey = 0.5;
// The analytic sky's fill: this share of its cosine-weighted mean over the upper hemisphere,
// so that the default sky (sun 50 degrees up, turbidity 2) lights the ground as brightly as
// the gradient's fixed fill does (luminance 0.37; docs/SKY.md).
constexpr double kFillShare = 0.64;

// Bradford cone response (von Kries adaptation in it), and its inverse.
constexpr double kBradford[3][3] = {{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}};
constexpr double kBradfordInverse[3][3] = {
    {0.9869929, -0.1470543, 0.1599627}, {0.4323053, 0.5183603, 0.0492912}, {-0.0085287, 0.0400428, 0.9684867}};

std::array<double, 3> mul3(const double (&m)[3][3], const std::array<double, 3>& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

double srgbEncode(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

SkyBackdrop::SkyBackdrop(const Scene& scene) {
  if (scene.background.kind == BackgroundKind::Gradient) {
    fill_ = kGradientFill;
    return;
  }
  const kernel::Vec3<float> s = kernel::sunDirection(scene.sun.elevation_deg, scene.sun.azimuth_deg);
  sun_ = {s.x, s.y, s.z};
  const double len = std::sqrt(sun_[0] * sun_[0] + sun_[1] * sun_[1] + sun_[2] * sun_[2]);
  for (double& c : sun_) c /= len;
  model_.emplace(scene.sky.turbidity, sun_);
  // White balance: the mean horizon of the midday sky (XYZ at unit luminance) to D65.
  {
    const double e = kWhiteBalanceSunDeg * std::numbers::pi / 180.0;
    const sky::PreethamSky midday(scene.sky.turbidity, {0.0, std::sin(e), std::cos(e)});
    constexpr int kRing = 64;
    std::array<double, 3> white{};
    for (int i = 0; i < kRing; ++i) {
      const double a = 2.0 * std::numbers::pi * (i + 0.5) / kRing;
      const std::array<double, 3> c = midday.xyY({std::cos(a), 0.0, std::sin(a)});
      const std::array<double, 3> w = sky::xyYToXyz(c[0], c[1], 1.0);
      for (int k = 0; k < 3; ++k) white[size_t(k)] += w[size_t(k)] / kRing;
    }
    const std::array<double, 3> from = mul3(kBradford, white), to = mul3(kBradford, sky::xyYToXyz(0.3127, 0.3290, 1.0));
    // XYZ -> cone -> scaled -> XYZ -> sRGB, one column (unit XYZ vector) at a time
    for (int j = 0; j < 3; ++j) {
      std::array<double, 3> unit{};
      unit[size_t(j)] = 1.0;
      std::array<double, 3> cone = mul3(kBradford, unit);
      for (int k = 0; k < 3; ++k) cone[size_t(k)] *= to[size_t(k)] / from[size_t(k)];
      const std::array<double, 3> rgb = sky::xyzToLinearSrgb(mul3(kBradfordInverse, cone));
      for (int k = 0; k < 3; ++k) xyzToCamera_[k][j] = rgb[size_t(k)] * kExposure;
    }
  }
  const kernel::ShaderUniforms u = kernel::computeUniforms(scene);
  sunColor_ = {u.sunColor.x, u.sunColor.y, u.sunColor.z};
  // The shader's sun ramp (SHADER.md 1.4): 1 with the sun up, falling to 0 at 30 degrees below.
  const double e = scene.sun.elevation_deg;
  dim_ = e >= 0.0 ? 1.0 : std::clamp((e + 30.0) / 30.0, 0.0, 1.0);
  // Cosine-weighted mean of the haze over the upper hemisphere, on a fixed midpoint grid
  // (cos theta = sqrt(1 - a) spreads the samples as the cosine weights them).
  constexpr int kRings = 16, kSectors = 64;
  double sum[3] = {0, 0, 0};
  for (int i = 0; i < kRings; ++i) {
    const double cosTheta = std::sqrt(1.0 - (i + 0.5) / kRings), sinTheta = std::sqrt(1.0 - cosTheta * cosTheta);
    for (int j = 0; j < kSectors; ++j) {
      const double phi = 2.0 * std::numbers::pi * (j + 0.5) / kSectors;
      const kernel::Vec3<float> c =
          haze({float(sinTheta * std::cos(phi)), float(cosTheta), float(sinTheta * std::sin(phi))});
      sum[0] += c.x, sum[1] += c.y, sum[2] += c.z;
    }
  }
  for (int k = 0; k < 3; ++k) fill_[size_t(k)] = float(kFillShare * sum[k] / (kRings * kSectors));
}

kernel::Vec3<float> SkyBackdrop::haze(const kernel::Vec3<float>& d) const {
  if (!model_) return gradientSkyColor(d);
  const std::array<double, 3> xyY = model_->xyY({d.x, d.y, d.z});  // (below the horizon: the horizon's)
  const std::array<double, 3> rgb = mul3(xyzToCamera_, sky::xyYToXyz(xyY[0], xyY[1], xyY[2]));
  double c[3];
  for (int k = 0; k < 3; ++k) c[k] = srgbEncode(1.0 - std::exp(-std::max(0.0, rgb[size_t(k)] * dim_)));
  if (d.y < 0.f) {
    const double t = std::min(1.0, -double(d.y) * kGroundDepth), grey = (c[0] + c[1] + c[2]) / 3.0;
    for (double& v : c) {
      const double ground = kGroundLevel * (v + (grey - v) * kGroundGrey);
      v += (ground - v) * t;
    }
  }
  return {float(c[0]), float(c[1]), float(c[2])};
}

kernel::Vec3<float> SkyBackdrop::withDisc(kernel::Vec3<float> c, const kernel::Vec3<float>& d) const {
  if (!model_ || d.y < 0.f) return c;
  const double cosAngle = std::clamp(d.x * sun_[0] + d.y * sun_[1] + d.z * sun_[2], -1.0, 1.0);
  // Nearly every pixel is well outside the disc's edge, where it adds nothing: the cosine
  // says so without the acos (with a margin of 1 % of the radius, so no edge pixel is lost).
  static const double kOutsideCos = std::cos(kSunRadiusDeg * (1.0 + kSunEdge) * 1.01 * (std::numbers::pi / 180.0));
  if (cosAngle < kOutsideCos) return c;
  const double angle = std::acos(cosAngle) * (180.0 / std::numbers::pi);
  const double w = 1.0 - smoothstep(kSunRadiusDeg * (1.0 - kSunEdge), kSunRadiusDeg * (1.0 + kSunEdge), angle);
  if (w <= 0.0) return c;
  float* out[3] = {&c.x, &c.y, &c.z};
  for (int k = 0; k < 3; ++k) {
    const double disc = std::clamp(double(sunColor_[size_t(k)]), 0.0, 1.0);
    *out[k] = float(*out[k] + (disc - *out[k]) * w);
  }
  return c;
}

}  // namespace clouds
