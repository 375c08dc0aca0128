// Rays from one eye that provably pass over the terrain: a horizon table per azimuth.
//
// Most rays of a plate leave the eye above the terrain's horizon (the sky), yet from an eye
// inside the terrain's bounding box Embree still walks them through the BVH until they
// climb out of it: from the demo camera an all-sky view cost about 75 ns per ray. The
// table bounds, for each of kBins azimuth sectors around the eye, the largest tangent of
// elevation under which any point of the surface can be seen; a ray steeper than the bound
// of its sector (and of the neighbouring ones, with a margin far above float rounding)
// cannot hit, so its answer, a miss, is the one Embree would give: culling changes no bit
// of the output (tests/terrain).
//
// The bound is taken over blocks of kBlock x kBlock cells: the triangulated surface of a
// block lies under the block's highest vertex, and each of its points is at least the
// block's nearest horizontal distance from the eye, so (maxY - eyeY) / nearest bounds its
// tangent when the block rises above the eye, and (maxY - eyeY) / farthest when it does not.
// Within two block diagonals of the eye the same is done per triangle, which also bounds
// the tangent by the triangle's slope where the eye lies above its plane: without it the
// ground under the eye (nearest distance 0) would allow every ray.
#pragma once
#include <vector>

#include "terrain/heightfield.h"

namespace clouds {

class HorizonCull {
 public:
  /// Azimuth sectors around the eye: equal steps of a pseudo-angle that grows with the
  /// azimuth (horizon_cull.cpp), each at most about 0.35 degrees wide.
  static constexpr int kBins = 2048;
  static constexpr int kBlock = 8;    ///< cells per block side

  /// An empty table culls nothing.
  HorizonCull() = default;
  /// The table of the heightfield seen from eye (world position).
  HorizonCull(const Heightfield& heights, const float eye[3]);

  /// True when the ray from the eye along (dx, dy, dz) (any length) surely misses the
  /// surface. False is no claim: the ray may hit or miss.
  bool surelyMisses(float dx, float dy, float dz) const;

  bool empty() const { return bound_.empty(); }
  /// The largest bound of any sector: a ray steeper than it misses whatever its azimuth
  /// (+inf for an empty table).
  float largestBound() const;

 private:
  std::vector<float> bound_;  ///< per sector: the largest tangent of elevation of the surface
};

}  // namespace clouds
