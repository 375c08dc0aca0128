// Per-ray jitter of the march start (SHADER.md 3): off, white (sin hash) or blue noise.
//
// Frame sequence: frame k of a render with seed s has sequence index n = s*4096 + k; the
// blue-noise offset is o = frac(n * (0.7548776662, 0.5698402910)) (the R2 low-discrepancy
// sequence, so accumulated frames cover the tile evenly; o = (0,0) for n = 0) and the
// white-noise time is tau = n.
#pragma once
#include <cmath>
#include <cstdint>

#include "kernel/sampling.h"

namespace clouds {

struct FrameJitter {
  float ox = 0, oy = 0;  ///< blue-noise offset
  float tau = 0;         ///< white-noise time
};

}  // namespace clouds

CLOUDS_KERNEL_BEGIN

inline FrameJitter frameJitter(uint32_t seed, int frame) {
  double n = double(seed) * 4096.0 + frame;
  double a = n * 0.75487766624669276, b = n * 0.56984029099805327;
  return {float(a - std::floor(a)), float(b - std::floor(b)), float(n)};
}

/// The original's rand(): 2 frac(sin(fmod(dot(u, (12.9898, 78.233)), 3.14)) * 43758.5453) - 1.
inline float whiteJitter(float u, float v, float tau) {
  float x = u + 2.f * tau, y = v + 3.f * tau;
  float dt = x * 12.9898f + y * 78.233f;
  float sn = std::fmod(dt, 3.14f);
  float s = float(std::sin(double(sn))) * 43758.5453f;
  return 2.f * (s - std::floor(s)) - 1.f;
}

/// Blue-noise jitter 2 BlueNoise(((u, v) + o) * (W, H) * texelSize) - 1, over lanes.
template <class L>
inline typename L::F blueJitter(const Texture2DView& bn, typename L::F u, typename L::F v, const FrameJitter& f, int w,
                                int h) {
  using F = typename L::F;
  F x = ((u + f.ox) * float(w)) * (1.f / float(bn.width));
  F y = ((v + f.oy) * float(h)) * (1.f / float(bn.height));
  F r[1];
  sample2D<L, 1>(bn, x, y, r);
  return r[0] * 2.f - 1.f;
}

CLOUDS_KERNEL_END
