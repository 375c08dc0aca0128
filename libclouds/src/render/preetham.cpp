// The Preetham, Shirley and Smits daylight model (render/preetham.h), from the paper's
// equations and appendix A.2.
#include "render/preetham.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clouds::sky {

double perez(const PerezCoefficients& c, double cosTheta, double gamma) {
  // 1 + A exp(B / cos theta): B < 0 over the model's turbidities, so the term falls to 0
  // at the horizon; at and below it that limit is taken instead of dividing by <= 0.
  const double gradation = 1.0 + (cosTheta > 0.0 ? c.A * std::exp(c.B / cosTheta) : 0.0);
  const double cg = std::cos(gamma);
  const double indicatrix = 1.0 + c.C * std::exp(c.D * gamma) + c.E * cg * cg;
  return gradation * indicatrix;
}

PerezCoefficients luminanceCoefficients(double T) {
  return {0.1787 * T - 1.4630, -0.3554 * T + 0.4275, -0.0227 * T + 5.3251, 0.1206 * T - 2.5771, -0.0670 * T + 0.3703};
}

PerezCoefficients chromaticityXCoefficients(double T) {
  return {-0.0193 * T - 0.2592, -0.0665 * T + 0.0008, -0.0004 * T + 0.2125, -0.0641 * T - 0.8989, -0.0033 * T + 0.0452};
}

PerezCoefficients chromaticityYCoefficients(double T) {
  return {-0.0167 * T - 0.2608, -0.0950 * T + 0.0092, -0.0079 * T + 0.2102, -0.0441 * T - 1.6537, -0.0109 * T + 0.0529};
}

double zenithLuminance(double T, double sunZenith) {
  const double chi = (4.0 / 9.0 - T / 120.0) * (std::numbers::pi - 2.0 * sunZenith);
  return (4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192;
}

namespace {

/// (T^2, T, 1) M (theta^3, theta^2, theta, 1)^T, the paper's zenith chromaticity fit.
double zenithPolynomial(const double (&m)[3][4], double T, double theta) {
  const double t[3] = {T * T, T, 1.0};
  const double th[4] = {theta * theta * theta, theta * theta, theta, 1.0};
  double s = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) s += t[i] * m[i][j] * th[j];
  return s;
}

constexpr double kZenithX[3][4] = {{0.00166, -0.00375, 0.00209, 0.0},
                                   {-0.02903, 0.06377, -0.03202, 0.00394},
                                   {0.11693, -0.21196, 0.06052, 0.25886}};
constexpr double kZenithY[3][4] = {{0.00275, -0.00610, 0.00317, 0.0},
                                   {-0.04214, 0.08970, -0.04153, 0.00516},
                                   {0.15346, -0.26756, 0.06670, 0.26688}};

double angleBetween(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

double zenithChromaticityX(double T, double sunZenith) { return zenithPolynomial(kZenithX, T, sunZenith); }
double zenithChromaticityY(double T, double sunZenith) { return zenithPolynomial(kZenithY, T, sunZenith); }

std::array<double, 3> xyYToXyz(double x, double y, double Y) {
  if (!(y > 0.0)) return {0.0, 0.0, 0.0};
  return {x / y * Y, Y, (1.0 - x - y) / y * Y};
}

std::array<double, 3> xyzToLinearSrgb(const std::array<double, 3>& c) {
  // IEC 61966-2-1 (D65)
  return {3.2406 * c[0] - 1.5372 * c[1] - 0.4986 * c[2], -0.9689 * c[0] + 1.8758 * c[1] + 0.0415 * c[2],
          0.0557 * c[0] - 0.2040 * c[1] + 1.0570 * c[2]};
}

PreethamSky::PreethamSky(double turbidity, const std::array<double, 3>& sunDirection) {
  const double len = std::sqrt(sunDirection[0] * sunDirection[0] + sunDirection[1] * sunDirection[1] +
                               sunDirection[2] * sunDirection[2]);
  // A sun below the horizon is taken onto it: the model's fit ends there.
  double h = std::sqrt(sunDirection[0] * sunDirection[0] + sunDirection[2] * sunDirection[2]);
  if (sunDirection[1] >= 0.0 || !(h > 0.0)) {
    sun_ = {sunDirection[0] / len, sunDirection[1] / len, sunDirection[2] / len};
  } else {
    sun_ = {sunDirection[0] / h, 0.0, sunDirection[2] / h};
  }
  sunZenith_ = std::acos(std::clamp(sun_[1], -1.0, 1.0));
  const double T = turbidity;
  cx_ = chromaticityXCoefficients(T);
  cy_ = chromaticityYCoefficients(T);
  cY_ = luminanceCoefficients(T);
  zenith_ = {zenithChromaticityX(T, sunZenith_), zenithChromaticityY(T, sunZenith_), zenithLuminance(T, sunZenith_)};
  // F(0, theta_sun): at the zenith, gamma is the sun's zenith angle
  norm_ = {1.0 / perez(cx_, 1.0, sunZenith_), 1.0 / perez(cy_, 1.0, sunZenith_), 1.0 / perez(cY_, 1.0, sunZenith_)};
}

std::array<double, 3> PreethamSky::xyY(const std::array<double, 3>& dIn) const {
  std::array<double, 3> d = dIn;
  if (d[1] < 0.0) {  // below the horizon: the horizon's value at the same azimuth
    const double h = std::sqrt(d[0] * d[0] + d[2] * d[2]);
    d = h > 0.0 ? std::array<double, 3>{d[0] / h, 0.0, d[2] / h} : std::array<double, 3>{1.0, 0.0, 0.0};
  }
  const double cosTheta = d[1], gamma = angleBetween(d, sun_);
  return {zenith_[0] * perez(cx_, cosTheta, gamma) * norm_[0], zenith_[1] * perez(cy_, cosTheta, gamma) * norm_[1],
          zenith_[2] * perez(cY_, cosTheta, gamma) * norm_[2]};
}

}  // namespace clouds::sky
