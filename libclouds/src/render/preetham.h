// The analytic daylight sky of Preetham, Shirley and Smits, "A Practical Analytic Model for
// Daylight" (SIGGRAPH 1999), written from the paper's equations.
//
// The sky's luminance Y and its CIE chromaticity (x, y) in a view direction each follow the
// Perez et al. distribution
//     F(theta, gamma) = (1 + A exp(B / cos theta)) (1 + C exp(D gamma) + E cos^2 gamma)
// (theta: the view's zenith angle, gamma: its angle to the sun), scaled to the value at the
// zenith:  Y = Y_zenith F(theta, gamma) / F(0, theta_sun), and the same for x and y. The five
// coefficients of each are linear in the turbidity T (the paper's appendix A.2), the zenith
// luminance is the paper's fit in T and the sun's zenith angle, and the zenith chromaticities
// are its cubic-in-theta_sun, quadratic-in-T polynomials.
//
// This is not shader code: it makes the preview's and the beauty layer's background, never
// the plate, so it is plain double-precision C++.
#pragma once
#include <array>

namespace clouds::sky {

/// The five coefficients A..E of one Perez distribution.
struct PerezCoefficients {
  double A, B, C, D, E;
};

/// The Perez distribution F(theta, gamma), with cos theta given (a direction at or below the
/// horizon has cos theta <= 0: the exponent's term is then 0, its limit at the horizon).
double perez(const PerezCoefficients& c, double cosTheta, double gamma);

/// The paper's coefficients for luminance Y and chromaticities x, y at turbidity T.
PerezCoefficients luminanceCoefficients(double turbidity);
PerezCoefficients chromaticityXCoefficients(double turbidity);
PerezCoefficients chromaticityYCoefficients(double turbidity);

/// Zenith luminance in kcd/m^2 for turbidity T and the sun's zenith angle (radians, 0..pi/2).
double zenithLuminance(double turbidity, double sunZenith);
/// Zenith chromaticities x and y for turbidity T and the sun's zenith angle (radians).
double zenithChromaticityX(double turbidity, double sunZenith);
double zenithChromaticityY(double turbidity, double sunZenith);

/// CIE xyY to XYZ (0 where y is not positive).
std::array<double, 3> xyYToXyz(double x, double y, double Y);
/// CIE XYZ to linear sRGB (Rec. 709 primaries, D65 white), in the same unit.
std::array<double, 3> xyzToLinearSrgb(const std::array<double, 3>& xyz);

/// The model for one sun and turbidity.
class PreethamSky {
 public:
  /// `sunDirection`: unit vector towards the sun (y up). The model covers the sun at or above
  /// the horizon; a sun below it is evaluated on the horizon (its zenith angle clamped to pi/2).
  PreethamSky(double turbidity, const std::array<double, 3>& sunDirection);

  /// CIE (x, y, Y) of the sky in unit direction d (d.y < 0 is evaluated on the horizon), Y in kcd/m^2.
  std::array<double, 3> xyY(const std::array<double, 3>& d) const;

  double sunZenith() const { return sunZenith_; }
  const std::array<double, 3>& zenith() const { return zenith_; }  ///< (x, y, Y) at the zenith

 private:
  std::array<double, 3> sun_;
  double sunZenith_;
  PerezCoefficients cx_, cy_, cY_;
  std::array<double, 3> zenith_;  // x, y, Y
  std::array<double, 3> norm_;    // 1 / F(0, theta_sun) for x, y, Y
};

}  // namespace clouds::sky
