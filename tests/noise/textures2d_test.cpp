// The 2D textures of SHADER.md §2.3: curl (divergence-free), blue noise (spectrum,
// histogram), alto (streaks), and the tileable gradient noise under curl and alto.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <vector>

#include "clouds/noise.h"
#include "common/texture_stats.h"
#include "noise/gradient_noise2d.h"
#include "noise/hash.h"

namespace clouds {
namespace {

// Mean |difference| across the wrap seam (column W-1 to 0, or row H-1 to 0) and across the
// interior column/row pairs next to it (see shape_detail_test.cpp for why the nearby ones).
struct SeamStats { double seam, nearby; };
SeamStats seamStats(const ImageF& img, int channel, bool alongX) {
  const int n = alongX ? img.width : img.height, m = alongX ? img.height : img.width;
  auto at = [&](int i, int j) { return alongX ? img.at(i, j, channel) : img.at(j, i, channel); };
  auto lineDiff = [&](int i, int k) {
    double sum = 0;
    for (int j = 0; j < m; ++j) sum += std::fabs(at(k, j) - at(i, j));
    return sum / m;
  };
  SeamStats s{lineDiff(n - 1, 0), 0};
  for (int i : {n - 3, n - 2, 0, 1}) s.nearby = std::max(s.nearby, lineDiff(i, i + 1));
  return s;
}
void expectSeamless(const ImageF& img, const char* what, double tolerance = 1.25) {
  for (int c = 0; c < img.channels; ++c)
    for (bool alongX : {true, false}) {
      const SeamStats s = seamStats(img, c, alongX);
      EXPECT_LE(s.seam, tolerance * s.nearby + 1e-6) << what << " channel " << c << (alongX ? " x" : " y");
    }
}

template <class Bake>
void expectSameAcrossThreadCounts(Bake&& bake) {
  ImageF one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = bake();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = bake();
  }
  ASSERT_EQ(one.texels.size(), two.texels.size());
  EXPECT_EQ(std::memcmp(one.texels.data(), two.texels.data(), one.texels.size() * sizeof(float)), 0);
}

// ---- gradient noise ---------------------------------------------------------------------

TEST(GradientNoise2D, PeriodicAndBounded) {
  const noise::PeriodicNoise2D n(5, 7, 3);
  noise::SplitMix64 rng(4);
  for (int i = 0; i < 2000; ++i) {
    const float x = rng.nextFloat() * 5.f, y = rng.nextFloat() * 7.f;
    const float v = n(x, y);
    ASSERT_LE(std::fabs(v), 0.7072f);
    EXPECT_NEAR(v, n(x + 5.f, y), 1e-5f);
    EXPECT_NEAR(v, n(x, y - 7.f), 1e-5f);
  }
  EXPECT_EQ(n(2.f, 3.f), 0.f);  // zero at lattice points
  const noise::PeriodicFbm2D f(3, 12, 4, 0.5f, 9);
  for (int i = 0; i < 500; ++i) {
    const float u = rng.nextFloat(), v = rng.nextFloat();
    EXPECT_NEAR(f(u, v), f(u + 1.f, v - 1.f), 1e-4f);
  }
}

// ---- curl -------------------------------------------------------------------------------

TEST(CurlBake, RangeAndChannels) {
  const ImageF c = bakeCurl(128, 0);
  ASSERT_EQ(c.width, 128);
  ASSERT_EQ(c.channels, 3);
  float lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
  double mean[3] = {0, 0, 0};
  for (int i = 0; i < 128 * 128; ++i)
    for (int k = 0; k < 3; ++k) {
      const float v = c.texels[3 * i + k];
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
      mean[k] += v / (128.0 * 128.0);
    }
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(lo[k], 0.f);
    EXPECT_LE(hi[k], 1.f);
    EXPECT_NEAR(mean[k], 0.5, 0.08) << k;  // centred on "no offset"
  }
  // The common scale puts the largest of |r|, |g| at exactly 1 (one of them touches 0 or 1).
  EXPECT_TRUE(lo[0] == 0.f || hi[0] == 1.f || lo[1] == 0.f || hi[1] == 1.f);
  // b is normalised on its own.
  EXPECT_TRUE(lo[2] == 0.f || hi[2] == 1.f);
  expectSeamless(c, "curl");
}

// Mean |divergence| of the (r, g) field by central differences, relative to the mean size
// of the differences it is made of.
double relativeDivergence(const ImageF& c, int rx, int gz) {
  const int N = c.width;
  auto comp = [&](int x, int y, int k) { return 2.f * c.at((x + N) % N, (y + N) % N, k) - 1.f; };
  double div = 0, scale = 0;
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) {
      const double dx = comp(x + 1, y, rx) - comp(x - 1, y, rx);  // d(offset x)/dx
      const double dz = comp(x, y + 1, gz) - comp(x, y - 1, gz);  // d(offset z)/dz
      div += std::fabs(dx + dz);
      scale += std::fabs(dx) + std::fabs(dz);
    }
  return div / scale;
}

TEST(CurlBake, DivergenceFree) {
  const ImageF c = bakeCurl(128, 1);
  // r is the x offset (texture u = world x), g the z offset (texture v = world z).
  EXPECT_LT(relativeDivergence(c, 0, 1), 1e-4);
  // The measure can fail: the same field with its components swapped is not divergence-free.
  EXPECT_GT(relativeDivergence(c, 1, 0), 0.1);
}

TEST(CurlBake, DeterministicAndSeeded) {
  expectSameAcrossThreadCounts([] { return bakeCurl(64, 2); });
  const ImageF a = bakeCurl(32, 0), b = bakeCurl(32, 1);
  EXPECT_NE(std::memcmp(a.texels.data(), b.texels.data(), a.texels.size() * 4), 0);
}

// ---- blue noise -------------------------------------------------------------------------

// Power spectrum (|DFT|^2 of the zero-mean image), by separable naive DFT.
std::vector<double> powerSpectrum(const std::vector<double>& img, int N) {
  std::vector<std::complex<double>> a(img.size()), b(img.size());
  double mean = 0;
  for (double v : img) mean += v / img.size();
  for (size_t i = 0; i < img.size(); ++i) a[i] = img[i] - mean;
  std::vector<std::complex<double>> w(N);
  for (int k = 0; k < N; ++k) w[k] = std::polar(1.0, -2.0 * M_PI * k / N);
  for (int y = 0; y < N; ++y)
    for (int k = 0; k < N; ++k) {
      std::complex<double> s = 0;
      for (int x = 0; x < N; ++x) s += a[size_t(y) * N + x] * w[(size_t(k) * x) % N];
      b[size_t(y) * N + k] = s;
    }
  std::vector<double> p(img.size());
  for (int kx = 0; kx < N; ++kx)
    for (int ky = 0; ky < N; ++ky) {
      std::complex<double> s = 0;
      for (int y = 0; y < N; ++y) s += b[size_t(y) * N + kx] * w[(size_t(ky) * y) % N];
      p[size_t(ky) * N + kx] = std::norm(s);
    }
  return p;
}

// Spectral energy at radial frequencies 0 < |k| <= N/8, relative to white noise of the
// same variance (whose expected power is N^2 * variance in every bin).
double lowFrequencyRatio(const std::vector<double>& img, int N) {
  double mean = 0, var = 0;
  for (double v : img) mean += v / img.size();
  for (double v : img) var += (v - mean) * (v - mean) / img.size();
  const std::vector<double> p = powerSpectrum(img, N);
  double low = 0;
  int bins = 0;
  for (int ky = 0; ky < N; ++ky)
    for (int kx = 0; kx < N; ++kx) {
      const int fx = kx <= N / 2 ? kx : kx - N, fy = ky <= N / 2 ? ky : ky - N;
      const double r = std::sqrt(double(fx * fx + fy * fy));
      if (r > 0 && r <= N / 8.0) {
        low += p[size_t(ky) * N + kx];
        ++bins;
      }
    }
  return low / (bins * double(N) * N * var);
}

TEST(BlueNoiseBake, UniformHistogram) {
  const ImageF b = bakeBlueNoise(64, 0);
  ASSERT_EQ(b.channels, 1);
  std::vector<float> sorted = b.texels;
  std::sort(sorted.begin(), sorted.end());
  // Every rank exactly once: sorted values are (i + 0.5) / N^2.
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], (float(i) + 0.5f) / 4096.f) << i;
  // The 8-bit file keeps the histogram exactly uniform: 16 texels per byte value.
  const Image8 q = quantizeBlueNoise(b);
  std::vector<int> hist(256, 0);
  for (uint8_t v : q.texels) ++hist[v];
  for (int v = 0; v < 256; ++v) ASSERT_EQ(hist[v], 16) << v;
}

TEST(BlueNoiseBake, LowFrequenciesSuppressed) {
  const int N = 64;
  const ImageF b = bakeBlueNoise(N, 3);
  const std::vector<double> blue(b.texels.begin(), b.texels.end());
  const double ratio = lowFrequencyRatio(blue, N);
  EXPECT_LT(ratio, 0.1) << "low-frequency energy relative to white noise";
  // The measure can fail: white noise of the same histogram scores about 1.
  std::vector<double> white = blue;
  noise::SplitMix64 rng(1);
  for (size_t i = white.size() - 1; i > 0; --i) std::swap(white[i], white[rng.below(uint32_t(i + 1))]);
  EXPECT_GT(lowFrequencyRatio(white, N), 0.5);
}

TEST(BlueNoiseBake, NeighboursDiffer) {
  // Blue noise has no low-frequency clumps: adjacent texels are anticorrelated, and the
  // wrap seam is like any other neighbour pair.
  const ImageF b = bakeBlueNoise(128, 0);
  double c = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) c += (b.at(x, y) - 0.5) * (b.at((x + 1) % 128, y) - 0.5);
  EXPECT_LT(c / (128 * 128) / (1.0 / 12.0), -0.1);
  expectSeamless(b, "blue noise", 1.3);
}

TEST(BlueNoiseBake, Deterministic) {
  const ImageF a = bakeBlueNoise(32, 5), b = bakeBlueNoise(32, 5), c = bakeBlueNoise(32, 6);
  EXPECT_EQ(std::memcmp(a.texels.data(), b.texels.data(), a.texels.size() * 4), 0);
  EXPECT_NE(std::memcmp(a.texels.data(), c.texels.data(), a.texels.size() * 4), 0);
  // Tiny sizes (kernel window wider than the image) still rank every texel.
  const ImageF t = bakeBlueNoise(4, 0);
  std::vector<float> s = t.texels;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < 16; ++i) EXPECT_EQ(s[i], (float(i) + 0.5f) / 16.f);
}

// ---- alto -------------------------------------------------------------------------------

TEST(AltoBake, StreaksWithGaps) {
  const ImageF a = bakeAlto(512, 256, 0);
  ASSERT_EQ(a.width, 512);
  ASSERT_EQ(a.height, 256);
  ASSERT_EQ(a.channels, 1);
  int dark = 0;
  float hi = 0;
  double dx = 0, dy = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 512; ++x) {
      const float v = a.at(x, y);
      ASSERT_GE(v, 0.f);
      ASSERT_LE(v, 1.f);
      dark += v < 0.05f;
      hi = std::max(hi, v);
      dx += std::fabs(a.at((x + 1) % 512, y) - v);
      dy += std::fabs(a.at(x, (y + 1) % 256) - v);
    }
  // dim gaps between the streaks (a faint veil, as in the original's painted texture, whose
  // texels are under 0.05 on 44 % of it)
  const double darkFraction = dark / (512.0 * 256.0);
  EXPECT_GT(darkFraction, 0.25);
  EXPECT_LT(darkFraction, 0.7);
  const test::TextureStats st = test::textureStats(a);
  EXPECT_LT(st.gaps, 0.04);
  EXPECT_GT(st.cores, 0.45);
  EXPECT_GT(hi, 0.6f);  // bright strand cores
  // Stretched along u: a texel differs from its neighbour along v much more than along u.
  EXPECT_GT(dy, 3.0 * dx);
  expectSeamless(a, "alto");
}

TEST(AltoBake, DeterministicAcrossThreadCounts) {
  expectSameAcrossThreadCounts([] { return bakeAlto(256, 128, 4); });
}

}  // namespace
}  // namespace clouds
