// The high-altitude (cirrus) texture of SHADER.md §2.3 and §6: wispy, stretched streaks.
//
// The original used a hand-painted texture (wispyClouds.jpg); this one is procedural and
// tileable:
//   envelope anisotropic FBM (4:1 along u, in texels), thresholded: where streaks are,
//            with soft edges;
//   fibres   ridged anisotropic FBM (16:1), the thin strands inside a streak;
//   warp     a low-frequency isotropic FBM bends both (offsets v, a little u);
//   shaping  envelope * (a floor + fibres), plus a faint veil of fibres wherever the
//            envelope's noise is high, so that the gaps between streaks are dim, not empty.
// Every noise spans whole periods of the texture, and the warp is itself periodic, so the
// texture tiles. The shader reads 2*Alto and then remaps by the coverage (§6). The shaping's
// constants bring the texture's statistics to those of the original's painted texture
// (mean, spread and the contrast between streak cores and gaps; tests/noise/alto_stats_test.cpp
// measures both, docs/LOOK.md has the numbers).
#include <tbb/parallel_for.h>

#include <cmath>

#include "clouds/error.h"
#include "clouds/noise.h"
#include "noise/gradient_noise2d.h"
#include "noise/hash.h"
#include "noise/noise_math.h"

namespace clouds {

namespace {
// Periods are per texture; with width = 2*height (the default 1024x512 and the original's
// 2048x1024) periods (2k, k) are isotropic in texels, (3, 6) stretch 4:1 along u and
// (3, 24) 16:1.
constexpr int kEnvelopePeriodU = 3, kEnvelopePeriodV = 6, kEnvelopeOctaves = 4;
constexpr int kFibrePeriodU = 3, kFibrePeriodV = 24, kFibreOctaves = 4;
constexpr int kWarpPeriodU = 4, kWarpPeriodV = 2, kWarpOctaves = 3;
constexpr float kWarpV = 0.07f, kWarpU = 0.04f;
constexpr float kEnvelopeThreshold = 0.46f, kEnvelopeContrast = 2.5f;
constexpr float kStreakFloor = 0.45f;  // a streak's brightness between its fibres
constexpr float kVeil = 0.08f;         // the veil's strength where the envelope noise is 1
}  // namespace

ImageF bakeAlto(int width, int height, uint32_t seed) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error("bakeAlto: size must be in [1, 16384]^2, got " + std::to_string(width) + "x" + std::to_string(height));
  const uint64_t key = noise::hashCombine(0x416C746Full /* "Alto" */, seed);
  const noise::PeriodicFbm2D envelope(kEnvelopePeriodU, kEnvelopePeriodV, kEnvelopeOctaves, 0.5f, noise::hashCombine(key, 0));
  const noise::PeriodicFbm2D fibres(kFibrePeriodU, kFibrePeriodV, kFibreOctaves, 0.5f, noise::hashCombine(key, 1));
  const noise::PeriodicFbm2D warpV(kWarpPeriodU, kWarpPeriodV, kWarpOctaves, 0.5f, noise::hashCombine(key, 2));
  const noise::PeriodicFbm2D warpU(kWarpPeriodU, kWarpPeriodV, kWarpOctaves, 0.5f, noise::hashCombine(key, 3));
  // Gradient noise stays within about +-0.7 per octave; these bring each FBM to about [-1, 1].
  const float envelopeNorm = 1.f / (0.5f * envelope.amplitudeSum());
  const float fibreNorm = 1.f / (0.5f * fibres.amplitudeSum());

  ImageF out(width, height, 1);
  tbb::parallel_for(0, height, [&](int y) {
    const float v = (float(y) + 0.5f) / float(height);
    for (int x = 0; x < width; ++x) {
      const float u = (float(x) + 0.5f) / float(width);
      // Warped coordinates: a periodic offset keeps the texture periodic in u and v.
      const float wu = u + kWarpU * warpU(u, v);
      const float wv = v + kWarpV * warpV(u, v);
      // Where streaks are: a thresholded, soft-edged envelope (the gaps between them).
      const float e = 0.5f + 0.5f * envelope(wu, wv) * envelopeNorm;
      const float env = noise::saturate((e - kEnvelopeThreshold) * kEnvelopeContrast);
      // What they are made of: ridged fibres along u (1 - |n| peaks on the zero lines of n).
      const float r = 1.f - std::fabs(fibres(wu, wv) * fibreNorm);
      const float fibre = r * r;
      const float streak = noise::saturate(env * (kStreakFloor + (1.f - kStreakFloor) * fibre));
      out.at(x, y) = noise::saturate(streak + kVeil * e * e * fibre);
    }
  });
  return out;
}

}  // namespace clouds
