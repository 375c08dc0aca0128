// The sky behind the clouds: the preview's and the beauty layer's backdrop, what far terrain
// fades into, and the terrain's sky fill (docs/SKY.md). None of it reaches the plate.
#pragma once
#include <array>
#include <optional>

#include "clouds/scene.h"
#include "kernel/types.h"
#include "render/preetham.h"

namespace clouds {

/// Background "gradient": zenith blue to a pale horizon, a muted haze below it, in the
/// shader's gamma space. The sky of earlier versions, kept as it was.
kernel::Vec3<float> gradientSkyColor(const kernel::Vec3<float>& direction);

/// A scene's sky, in the shader's gamma space (SHADER.md 7: display values).
///
/// With background "gradient" it is gradientSkyColor() and the fixed sky fill of earlier
/// versions. With every other background it is the analytic daylight sky of Preetham et al.
/// (render/preetham.h) for the scene's sun and `sky.turbidity`, photographed: white-balanced
/// so that the horizon of the same sky at midday is white, times a fixed exposure (dimmed
/// below the horizon as the shader dims the sun), tone-mapped 1 - exp(-x) per channel and
/// sRGB-encoded, with the sun's disc drawn in the sun's colour.
class SkyBackdrop {
 public:
  explicit SkyBackdrop(const Scene& scene);

  /// The sky in unit direction d, the sun's disc included.
  kernel::Vec3<float> color(const kernel::Vec3<float>& d) const { return withDisc(haze(d), d); }
  /// `hazeColor` (the haze in direction d, or a close estimate of it) with the sun's disc
  /// drawn over it where d meets the disc.
  kernel::Vec3<float> withDisc(kernel::Vec3<float> hazeColor, const kernel::Vec3<float>& d) const;
  /// The same without the disc: the colour that distant terrain fades into.
  kernel::Vec3<float> haze(const kernel::Vec3<float>& d) const;
  /// The sky light on a horizontal surface (before the scene's ambient factor scales it).
  const std::array<float, 3>& fill() const { return fill_; }
  /// Whether this is the analytic sky (false: the gradient).
  bool analytic() const { return model_.has_value(); }

 private:
  std::optional<sky::PreethamSky> model_;
  double xyzToCamera_[3][3] = {};  // XYZ to white-balanced linear sRGB, the exposure included
  std::array<double, 3> sun_{};  // unit vector towards the sun
  std::array<float, 3> sunColor_{};
  double dim_ = 1.0;  // below the horizon: the shader's sun ramp
  std::array<float, 3> fill_{};
};

}  // namespace clouds
