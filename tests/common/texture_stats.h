// Statistics of a one-channel texture in [0, 1], for comparing a baked texture with the
// original's painted one (tests/noise/alto_stats_test.cpp, docs/LOOK.md).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "clouds/image.h"

namespace clouds::test {

struct TextureStats {
  double mean = 0;    ///< mean texel
  double spread = 0;  ///< standard deviation
  double gaps = 0;    ///< mean of the darkest half of the texels: between the streaks
  double cores = 0;   ///< mean of the brightest tenth: the streaks' cores
  /// Michelson contrast of cores against gaps, (cores - gaps) / (cores + gaps): how much the
  /// streaks stand out from what lies between them (1: the gaps are black).
  double streakContrast = 0;
};

/// Channel 0 of `img`, each texel first rounded to 8 bits as the shader's texture holds it.
inline TextureStats textureStats(const ImageF& img) {
  std::vector<double> v;
  v.reserve(size_t(img.width) * img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) v.push_back(std::round(std::clamp(double(img.at(x, y, 0)), 0.0, 1.0) * 255) / 255);
  TextureStats s;
  for (double t : v) s.mean += t;
  s.mean /= double(v.size());
  for (double t : v) s.spread += (t - s.mean) * (t - s.mean);
  s.spread = std::sqrt(s.spread / double(v.size()));
  std::sort(v.begin(), v.end());
  const size_t half = v.size() / 2, tenth = v.size() / 10;
  for (size_t i = 0; i < half; ++i) s.gaps += v[i];
  s.gaps /= double(half);
  for (size_t i = v.size() - tenth; i < v.size(); ++i) s.cores += v[i];
  s.cores /= double(tenth);
  s.streakContrast = (s.cores - s.gaps) / (s.cores + s.gaps);
  return s;
}

}  // namespace clouds::test
