// Every query kind on every SIMD width this CPU runs gives the scalar kernel's bits, at batch
// sizes that leave a ragged last packet (clouds/query.h: an element's result does not depend
// on the ISA or on its neighbours in the padded lanes). A width the CPU lacks is a skip of
// its instance, named in the test list, not a pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "clouds/query.h"
#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "render/isa.h"
#include "render/seed_scene.h"

using namespace clouds;

namespace {

// 1: a packet of one live lane; 7: one ragged packet at every width; 45: whole packets and
// a ragged one; 257: two of query.cpp's 256-element chunks, the second a single lane.
constexpr size_t kCounts[] = {1, 7, 45, 257};
constexpr size_t kMost = 257;

/// The scene, its textures and inputs shared by every instance: points in and around the
/// cloud layer ordered so that each prefix holds both cloud and clear air, and the plate's
/// own rays (blue-noise jitter, two frames).
struct Inputs {
  Scene scene;
  std::shared_ptr<const TextureSet> textures;
  std::vector<float> x, y, z;        ///< points
  std::vector<float> x1, y1, z1;     ///< segment ends (segment 1 has length 0)
  std::vector<float> dx, dy, dz, jitter, depth;

  static const Inputs& get() {
    static const Inputs in = make();
    return in;
  }

 private:
  static Inputs make() {
    Inputs in;
    in.scene = test::smallDefaultScene(48, 27, 32);
    in.scene.clouds.frames = 2;
    in.textures = loadTextures(in.scene);
    const CloudQuery scalar(in.scene, in.textures, {Isa::Scalar});
    // A pool of points from the ground to above the layer; the cloudy ones and the clear
    // ones taken in turn, so that even the one-point batch is a point inside a cloud.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> xz(-20000.f, 20000.f), alt(0.f, 6000.f);
    const size_t pool = 8000;
    std::vector<float> px(pool), py(pool), pz(pool), d(pool);
    for (size_t i = 0; i < pool; ++i) px[i] = xz(rng), py[i] = alt(rng), pz[i] = xz(rng);
    scalar.density({px, py, pz}, d);
    std::vector<size_t> cloudy, clear;
    for (size_t i = 0; i < pool; ++i) (d[i] > 0.f ? cloudy : clear).push_back(i);
    for (size_t k = 0; in.x.size() < kMost; ++k)
      for (const std::vector<size_t>* v : {&cloudy, &clear})
        if (k < v->size() && in.x.size() < kMost) {
          const size_t i = (*v)[k];
          in.x.push_back(px[i]), in.y.push_back(py[i]), in.z.push_back(pz[i]);
        }
    // segments of 1 to 8 km in every direction, and one of length 0 (its own branch)
    std::uniform_real_distribution<float> off(-4000.f, 4000.f);
    for (size_t i = 0; i < kMost; ++i)
      in.x1.push_back(in.x[i] + off(rng)), in.y1.push_back(in.y[i] + off(rng)), in.z1.push_back(in.z[i] + off(rng));
    in.x1[1] = in.x[1], in.y1[1] = in.y[1], in.z1[1] = in.z[1];
    // the plate's rays over its whole cloud image, cut to kMost, with a terrain-like depth
    const int w = in.scene.width / in.scene.clouds.downsample, h = in.scene.height / in.scene.clouds.downsample;
    std::vector<int> ix, iy;
    for (int yy = 0; yy < h; ++yy)
      for (int xx = 0; xx < w; ++xx) ix.push_back(xx), iy.push_back(yy);
    const size_t n = ix.size();
    EXPECT_GE(n, kMost);
    std::vector<float> dx(n), dy(n), dz(n), jit(n * size_t(scalar.frames()));
    scalar.cameraRays(ix, iy, dx, dy, dz, jit);
    in.dx.assign(dx.begin(), dx.begin() + kMost);
    in.dy.assign(dy.begin(), dy.begin() + kMost);
    in.dz.assign(dz.begin(), dz.begin() + kMost);
    in.jitter.resize(kMost * 2);
    for (size_t i = 0; i < kMost * 2; ++i) in.jitter[i] = jit[(i / kMost) * n + i % kMost];
    std::uniform_real_distribution<float> far(500.f, 60000.f);
    for (size_t i = 0; i < kMost; ++i) in.depth.push_back(far(rng));
    return in;
  }
};

/// The first n of v.
std::span<const float> first(const std::vector<float>& v, size_t n) { return std::span<const float>(v).first(n); }

/// The index of the first float whose bits differ (a.size() where none does).
size_t firstDifference(const std::vector<float>& a, const std::vector<float>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (!test::sameBits({a[i]}, {b[i]})) return i;
  return a.size();
}

/// Whether the outputs of a query kind hold anything but one value (a parity of constants
/// would prove little).
bool varies(const std::vector<float>& v) {
  return std::any_of(v.begin(), v.end(), [&](float a) { return a != v.front(); });
}

class QueryIsaParity : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    if (!isaSupported(GetParam()))
      GTEST_SKIP() << "this CPU lacks " << isaName(GetParam())
                   << " (bench/scaling_probe's parity mode checks it on a machine that has it)";
    in = &Inputs::get();
    wide = std::make_unique<CloudQuery>(in->scene, in->textures, QueryOptions{GetParam()});
    scalar = std::make_unique<CloudQuery>(in->scene, in->textures, QueryOptions{Isa::Scalar});
    ASSERT_STREQ(wide->isa(), isaName(GetParam()));
  }

  /// Runs fn(q, n) -> outputs on both kernels for every count and compares the bits; returns
  /// the scalar outputs of the largest count.
  template <class Fn>
  std::vector<float> expectScalarBits(Fn&& fn) {
    std::vector<float> last;
    for (size_t n : kCounts) {
      SCOPED_TRACE("count " + std::to_string(n));
      const std::vector<float> ref = fn(*scalar, n), got = fn(*wide, n);
      EXPECT_EQ(ref.size(), got.size());
      if (ref.size() != got.size()) return ref;
      const size_t d = firstDifference(ref, got);
      EXPECT_EQ(d, ref.size()) << "first difference at float " << d << ": " << ref[d] << " vs " << got[d];
      last = ref;
    }
    return last;
  }

  QueryPoints points(size_t n) const { return {first(in->x, n), first(in->y, n), first(in->z, n)}; }
  QuerySegments segments(size_t n) const {
    return {first(in->x, n), first(in->y, n), first(in->z, n), first(in->x1, n), first(in->y1, n), first(in->z1, n)};
  }

  const Inputs* in = nullptr;
  std::unique_ptr<CloudQuery> wide, scalar;
};

}  // namespace

TEST_P(QueryIsaParity, Density) {
  for (DensityDetail detail : {DensityDetail::Full, DensityDetail::Base}) {
    SCOPED_TRACE(detail == DensityDetail::Full ? "full" : "base");
    const std::vector<float> d = expectScalarBits([&](const CloudQuery& q, size_t n) {
      std::vector<float> out(n);
      q.density(points(n), out, detail);
      return out;
    });
    EXPECT_GT(std::count_if(d.begin(), d.end(), [](float v) { return v > 0.f; }), 50);
  }
}

TEST_P(QueryIsaParity, Weather) {
  const std::vector<float> all = expectScalarBits([&](const CloudQuery& q, size_t n) {
    std::vector<float> out(4 * n);
    std::span<float> o(out);
    q.weather(points(n), {o.subspan(0, n), o.subspan(n, n), o.subspan(2 * n, n), o.subspan(3 * n, n)});
    return out;
  });
  for (int c = 0; c < 4; ++c)
    EXPECT_TRUE(varies(std::vector<float>(all.begin() + c * ptrdiff_t(kMost), all.begin() + (c + 1) * ptrdiff_t(kMost)))) << "output " << c;
}

TEST_P(QueryIsaParity, Segments) {
  for (SegmentRule rule : {SegmentRule::March, SegmentRule::Converged}) {
    SCOPED_TRACE(rule == SegmentRule::March ? "march" : "converged");
    const std::vector<float> all = expectScalarBits([&](const CloudQuery& q, size_t n) {
      std::vector<float> out(3 * n);
      std::span<float> o(out);
      q.transmittance(segments(n), {o.subspan(0, n), o.subspan(n, n), o.subspan(2 * n, n)}, rule, 24);
      return out;
    });
    EXPECT_EQ(all[1], 1.f) << "the segment of length 0 transmits everything";
    const auto t = all.begin();
    EXPECT_GT(std::count_if(t, t + ptrdiff_t(kMost), [](float v) { return v < 0.99f; }), 20);
  }
}

TEST_P(QueryIsaParity, SunTransmittance) {
  const std::vector<float> t = expectScalarBits([&](const CloudQuery& q, size_t n) {
    std::vector<float> out(n);
    q.sunTransmittance(points(n), out);
    return out;
  });
  EXPECT_GT(std::count_if(t.begin(), t.end(), [](float v) { return v < 0.9f; }), 20);
}

TEST_P(QueryIsaParity, Radiance) {
  // the plate's rays with their two frames of jitter from the camera; then with a depth per
  // ray from inside a cloud (the shader's in-layer span case: point 0 is a cloudy one)
  const float inside[3] = {in->x[0], in->y[0], in->z[0]};
  for (bool terrainLike : {false, true}) {
    SCOPED_TRACE(terrainLike ? "depth, origin in the layer" : "the plate's rays");
    const std::vector<float> all = expectScalarBits([&](const CloudQuery& q, size_t n) {
      std::vector<float> out(7 * n), jit(2 * n);
      for (int f = 0; f < 2; ++f)
        std::copy_n(in->jitter.begin() + ptrdiff_t(f * kMost), n, jit.begin() + ptrdiff_t(f * n));
      std::span<float> o(out);
      QueryRays rays{first(in->dx, n), first(in->dy, n), first(in->dz, n), jit, 2};
      if (terrainLike) rays.depth = first(in->depth, n), rays.origin = inside;
      q.radiance(rays, {o.subspan(0, 4 * n), o.subspan(4 * n, n), o.subspan(5 * n, n), o.subspan(6 * n, n)});
      return out;
    });
    const auto alpha = all.begin() + 4 * ptrdiff_t(kMost);
    EXPECT_GT(std::count_if(alpha, alpha + ptrdiff_t(kMost), [](float v) { return v > 0.05f; }), 20);
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, QueryIsaParity, ::testing::Values(Isa::Sse4, Isa::Avx2, Isa::Avx512),
                         [](const ::testing::TestParamInfo<Isa>& i) { return std::string(isaName(i.param)); });
