// CloudQuery (clouds/query.h) against the plate: the radiance of the plate's own rays is its
// pixels, the density at the march's sample points rebuilds its alpha, the sun transmittance
// is the terrain's cloud-shadow map; and the batch's split, the threads and the ISA change
// no bit, bad input is refused.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "clouds/error.h"
#include "clouds/query.h"
#include "clouds/renderer.h"
#include "common/same_bits.h"
#include "common/uniform_clouds.h"
#include "kernel/march.h"
#include "kernel/uniforms.h"
#include "render/seed_scene.h"
#include "render/terrain_pass.h"
#include "render/texture_views.h"

using namespace clouds;

namespace {

/// Every cloud-image pixel's ray of `q`'s plate, row-major.
struct PlateRays {
  std::vector<int> px, py;
  std::vector<float> dx, dy, dz, jitter;
};
PlateRays plateRays(const CloudQuery& q) {
  const Scene& s = q.scene();
  const int w = s.width / s.clouds.downsample, h = s.height / s.clouds.downsample;
  PlateRays r;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) r.px.push_back(x), r.py.push_back(y);
  const size_t n = r.px.size();
  r.dx.resize(n), r.dy.resize(n), r.dz.resize(n);
  if (s.clouds.jitter != Jitter::Off) r.jitter.resize(n * size_t(q.frames()));
  q.cameraRays(r.px, r.py, r.dx, r.dy, r.dz, r.jitter);
  return r;
}

struct Radiance {
  std::vector<float> rgba, alpha, distance, samples;
};
Radiance radianceOf(const CloudQuery& q, const PlateRays& r) {
  const size_t n = r.dx.size();
  Radiance o{std::vector<float>(4 * n), std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
  QueryRays rays{r.dx, r.dy, r.dz, r.jitter, q.frames()};
  q.radiance(rays, {o.rgba, o.alpha, o.distance, o.samples});
  return o;
}

std::shared_ptr<const TextureSet> texturesOf(const Scene& s) { return loadTextures(s); }

void expectRadianceIsThePlate(const Scene& s) {
  auto textures = texturesOf(s);
  const Plate plate = renderPlate(s, *textures);
  CloudQuery q(s, textures);
  const Radiance r = radianceOf(q, plateRays(q));
  EXPECT_TRUE(test::sameBits(r.rgba, plate.rgba));
  EXPECT_TRUE(test::sameBits(r.alpha, plate.volumeAlpha));
  EXPECT_TRUE(test::sameBits(r.distance, plate.cloudDistance));
  EXPECT_TRUE(test::sameBits(r.samples, plate.samples));
  double alpha = 0;
  for (float a : r.alpha) alpha += a;
  EXPECT_GT(alpha, 1.0) << "the view must hold clouds for the comparison to mean something";
}

}  // namespace

TEST(QueryRadiance, IsThePlatePixelForThePlatesRays) {
  // the default scene: blue-noise jitter, the plate's fixed-switch kernel against the query's general one
  Scene s = test::smallDefaultScene(64, 36, 48);
  s.clouds.downsample = 1;
  expectRadianceIsThePlate(s);
}

TEST(QueryRadiance, IsThePlatePixelWithFramesWhiteJitterAndConvergence) {
  Scene s = test::smallDefaultScene(40, 24, 40);
  s.clouds.downsample = 1;
  s.clouds.frames = 3;
  s.clouds.jitter = Jitter::White;
  expectRadianceIsThePlate(s);
  s.clouds.jitter = Jitter::Blue;
  s.clouds.integration = Integration::Convergent;
  s.clouds.big_steps = false;
  expectRadianceIsThePlate(s);
}

TEST(QueryDensity, AtTheMarchsSamplesRebuildsThePlatesAlpha) {
  // Without big steps and jitter the march's sample points are rs + k v, in the march's own
  // float recurrence, whatever it finds there. Its alpha is then a function of the weather's
  // coverage and the density at those points alone: rebuilt here from the queries, it must be
  // the plate's, bit for bit.
  Scene s = test::smallDefaultScene(32, 18, 40);
  s.clouds.downsample = 1;
  s.clouds.jitter = Jitter::Off;
  s.clouds.big_steps = false;
  auto textures = texturesOf(s);
  const Plate plate = renderPlate(s, *textures);
  CloudQuery q(s, textures);
  const PlateRays r = plateRays(q);
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  using L = kernel::ScalarLanes;
  std::vector<float> x, y, z;
  std::vector<size_t> first(r.dx.size() + 1, 0);
  std::vector<float> stepCount(r.dx.size());
  for (size_t i = 0; i < r.dx.size(); ++i) {
    first[i] = x.size();
    const kernel::Vec3<float> rd{r.dx[i], r.dy[i], r.dz[i]};
    const kernel::LayerSpan<L> span = kernel::layerSpan<L>(u, rd, true);
    if (!span.live) continue;
    const float steps = kernel::lerp(u.steps, u.steps * 0.5f, rd.y);
    stepCount[i] = steps;
    const kernel::Vec3<float> v = rd * (kernel::distance(span.re, span.rs) / steps);
    kernel::Vec3<float> pos = span.rs;
    for (float k = 0; k < steps && !(pos.y < u.zeroPoint.y); k = k + 1.f, pos = pos + v * 1.f)
      x.push_back(pos.x), y.push_back(pos.y), z.push_back(pos.z);
  }
  first.back() = x.size();
  std::vector<float> d(x.size()), cov(x.size());
  q.density({x, y, z}, d);
  q.weather({x, y, z}, {cov});
  size_t hits = 0;
  for (size_t i = 0; i < r.dx.size(); ++i) {
    float alpha = 0.f;
    for (size_t k = first[i]; k < first[i + 1] && !(alpha >= u.earlyTermination); ++k) {
      if (cov[k] <= 0.1f) continue;
      const float dk = kernel::saturate(d[k]);
      if (dk > 0.f) alpha = (1.f - alpha) * dk + alpha, ++hits;
    }
    ASSERT_EQ(std::memcmp(&alpha, &plate.volumeAlpha[i], 4), 0) << "pixel " << i << ": " << alpha << " vs " << plate.volumeAlpha[i];
  }
  EXPECT_GT(hits, 100u);
}

TEST(QueryDensity, BaseAndFullAreTheShadersTwoDensities) {
  // the scalar kernel's own call, against the query's (widest ISA)
  Scene s = test::smallDefaultScene(16, 9, 16);
  auto textures = texturesOf(s);
  CloudQuery q(s, textures);
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  PaddedTextures padded;
  const kernel::ShaderTextures tx = makeShaderTextures(*textures, padded);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> xz(-20000.f, 20000.f), alt(1400.f, 5100.f);
  const size_t n = 3001;
  std::vector<float> x(n), y(n), z(n), full(n), base(n);
  for (size_t i = 0; i < n; ++i) x[i] = xz(rng), y[i] = alt(rng), z[i] = xz(rng);
  q.density({x, y, z}, full, DensityDetail::Full);
  q.density({x, y, z}, base, DensityDetail::Base);
  int eroded = 0, positive = 0;
  for (size_t i = 0; i < n; ++i) {
    using L = kernel::ScalarLanes;
    const kernel::Vec3<float> p{x[i], y[i], z[i]};
    const float h = kernel::heightFraction<L>(u, p);
    const auto w = kernel::sampleWeather<L>(u, tx, p);
    const float f = kernel::cloudDensity<L>(u, tx, p, h, w, 0.f, true, true, {});
    const float b = kernel::cloudDensity<L>(u, tx, p, h, w, 0.f, false, true, {});
    ASSERT_EQ(std::memcmp(&f, &full[i], 4), 0) << i;
    ASSERT_EQ(std::memcmp(&b, &base[i], 4), 0) << i;
    eroded += full[i] < base[i];
    positive += full[i] > 0.f;
  }
  EXPECT_GT(eroded, 20);
  EXPECT_GT(positive, 20);
}

TEST(QueryBatches, ThreadsSplitsAndIsaChangeNoBit) {
  Scene s = test::smallDefaultScene(48, 27, 32);
  s.clouds.frames = 2;
  auto textures = texturesOf(s);
  CloudQuery wide(s, textures), scalar(s, textures, {Isa::Scalar});
  const PlateRays r = plateRays(wide);
  const size_t n = r.dx.size();
  std::vector<float> x(n), y(n), z(n);
  for (size_t i = 0; i < n; ++i) x[i] = r.dx[i] * 6000.f, y[i] = 1500.f + 3000.f * std::fabs(r.dy[i]), z[i] = r.dz[i] * 6000.f;
  auto everything = [&](const CloudQuery& q, size_t chunk) {
    std::vector<float> d(n), t(n), tau(n), sun(n), rgba(4 * n);
    for (size_t b = 0; b < n; b += chunk) {
      const size_t e = std::min(n, b + chunk), m = e - b;
      auto sub = [&](const std::vector<float>& v) { return std::span<const float>(v).subspan(b, m); };
      auto out = [&](std::vector<float>& v, size_t k = 1) { return std::span<float>(v).subspan(b * k, m * k); };
      q.density({sub(x), sub(y), sub(z)}, out(d));
      q.transmittance({sub(x), sub(y), sub(z), sub(z), sub(y), sub(x)}, {out(t), out(tau)}, SegmentRule::Converged, 24);
      q.sunTransmittance({sub(x), sub(y), sub(z)}, out(sun));
      std::vector<float> jit(m * 2);
      for (int f = 0; f < 2; ++f)
        std::copy_n(r.jitter.begin() + ptrdiff_t(f * n + b), m, jit.begin() + ptrdiff_t(f * m));
      q.radiance({sub(r.dx), sub(r.dy), sub(r.dz), jit, 2}, {out(rgba, 4)});
    }
    std::vector<float> all = d;
    for (const auto* v : {&t, &tau, &sun, &rgba}) all.insert(all.end(), v->begin(), v->end());
    return all;
  };
  std::vector<float> one;
  tbb::task_arena(1).execute([&] { one = everything(wide, n); });
  std::vector<float> two;
  tbb::task_arena(2).execute([&] { two = everything(wide, n); });
  EXPECT_TRUE(test::sameBits(one, two));
  EXPECT_TRUE(test::sameBits(one, everything(wide, 7)));
  EXPECT_TRUE(test::sameBits(one, everything(wide, 33)));
  EXPECT_TRUE(test::sameBits(one, everything(scalar, 257)));
}

TEST(QuerySun, IsTheTerrainsCloudShadowMap) {
  Scene s = loadScene(CLOUDS_SOURCE_DIR "/scenes/terrain.json");
  s.width = 64, s.height = 36, s.clouds.steps = 16;
  auto textures = texturesOf(s);
  const kernel::ShaderUniforms u = kernel::computeUniforms(s);
  PaddedTextures padded;
  const kernel::ShaderTextures tx = makeShaderTextures(*textures, padded);
  const TerrainPass pass(s, u, tx);
  ASSERT_NE(pass.terrain(), nullptr);
  const TerrainPass::ShadowMap& map = pass.shadowMap();
  CloudQuery q(s, textures);
  std::vector<float> x, y, z;
  for (int j = 0; j < map.size; j += 5)
    for (int i = 0; i < map.size; ++i) {
      const float px = map.x0 + float(i) * map.dx, pz = map.z0 + float(j) * map.dz;
      x.push_back(px), y.push_back(pass.terrain()->heightAt(px, pz)), z.push_back(pz);
    }
  std::vector<float> t(x.size());
  q.sunTransmittance({x, y, z}, t);
  int shadowed = 0;
  for (size_t k = 0, j = 0; j < size_t(map.size); j += 5)
    for (int i = 0; i < map.size; ++i, ++k) {
      const float m = map.transmittance[j * map.size + size_t(i)];
      ASSERT_EQ(std::memcmp(&m, &t[k], 4), 0) << i << "," << j;
      shadowed += m < 0.9f;
    }
  EXPECT_GT(shadowed, 50);
}

TEST(QuerySegments, ConvergedIsBeerOnAUniformCloud) {
  // density m everywhere in the layer: tau = m * sigma per density * length
  Scene s = test::uniformColumnScene(64, 0.25f);
  auto textures = std::make_shared<const TextureSet>(test::uniformCloudTextures(2, [](int, int) { return 255; }));
  CloudQuery q(s, textures);
  const float sigma = 64.f / s.clouds.cloud_thickness;
  std::vector<float> x0{0.f, 100.f}, y0{2000.f, 2500.f}, z0{0.f, 50.f}, x1{0.f, 900.f}, y1{3000.f, 2600.f}, z1{0.f, -300.f};
  std::vector<float> t(2), tau(2), n(2);
  q.transmittance({x0, y0, z0, x1, y1, z1}, {t, tau, n}, SegmentRule::Converged, 100);
  for (int k = 0; k < 2; ++k) {
    const double len = std::hypot(x1[k] - x0[k], y1[k] - y0[k], z1[k] - z0[k]);
    EXPECT_NEAR(tau[k], 0.25 * sigma * len, 1e-4 * tau[k]) << k;
    EXPECT_NEAR(t[k], std::exp(-0.25 * sigma * len), 1e-5) << k;
    EXPECT_EQ(n[k], 100.f);
  }
}

TEST(QuerySegments, ConvergedConvergesAndTheMarchAgreesWithIt) {
  Scene s = test::smallDefaultScene(16, 9, 128);
  s.clouds.integration = Integration::Convergent;
  s.clouds.big_steps = false;
  s.clouds.early_termination = 1.f;
  auto textures = texturesOf(s);
  CloudQuery q(s, textures);
  // segments through the layer along the camera's rays
  const PlateRays r = plateRays(q);
  std::vector<float> x0, y0, z0, x1, y1, z1;
  for (size_t i = 0; i < r.dx.size(); ++i) {
    const float a = 1500.f / std::max(r.dy[i], 0.2f), b = 5000.f / std::max(r.dy[i], 0.2f);
    x0.push_back(r.dx[i] * a), y0.push_back(r.dy[i] * a), z0.push_back(r.dz[i] * a);
    x1.push_back(r.dx[i] * b), y1.push_back(r.dy[i] * b), z1.push_back(r.dz[i] * b);
  }
  const size_t n = x0.size();
  auto tauOf = [&](SegmentRule rule, int steps) {
    std::vector<float> tau(n);
    q.transmittance({x0, y0, z0, x1, y1, z1}, {{}, tau}, rule, steps);
    return tau;
  };
  const std::vector<float> ref = tauOf(SegmentRule::Converged, 8192);
  double last = 1e30, total = 0;
  for (float v : ref) total += v;
  ASSERT_GT(total / n, 0.05) << "the segments must cross clouds";
  for (int steps : {16, 64, 256, 1024}) {
    const std::vector<float> tau = tauOf(SegmentRule::Converged, steps);
    double err = 0;
    for (size_t i = 0; i < n; ++i) err += std::fabs(tau[i] - ref[i]);
    EXPECT_LT(err, last) << steps;
    last = err;
  }
  EXPECT_LT(last / total, 0.02);
  // the march's own rule (128 steps, left sums) lands near the converged answer (compared as
  // transmittance: the float alpha of an opaque march reaches 1, where -ln T is infinite)
  std::vector<float> march(n);
  q.transmittance({x0, y0, z0, x1, y1, z1}, {march}, SegmentRule::March);
  double diff = 0, lit = 0;
  for (size_t i = 0; i < n; ++i) diff += std::fabs(march[i] - std::exp(-double(ref[i]))), lit += std::exp(-double(ref[i]));
  EXPECT_LT(diff / n, 0.03);
  EXPECT_LT(lit / n, 0.97) << "some light must be taken out";
}

TEST(QueryErrors, BadInputIsAClearError) {
  Scene s = test::smallDefaultScene(16, 9, 16);
  auto textures = texturesOf(s);
  CloudQuery q(s, textures);
  std::vector<float> x{0.f, 1.f, NAN}, y{2000.f, 2000.f, 2000.f}, z{0.f, 0.f, 0.f}, out(3, -7.f), two(2);
  auto message = [](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { q.density({x, y, z}, out); }).find("x[2] is not finite"), std::string::npos);
  EXPECT_EQ(out[0], -7.f) << "nothing is written before the checks pass";
  x[2] = 2.f;
  EXPECT_NE(message([&] { q.density({x, y, z}, two); }).find("out has 2 elements, expected 3"), std::string::npos);
  EXPECT_NE(message([&] { q.density({x, two, z}, out); }).find("y has 2 elements"), std::string::npos);
  EXPECT_NE(message([&] { q.weather({x, y, z}, {two}); }).find("coverage has 2 elements, expected 3 (or none)"),
            std::string::npos);
  EXPECT_NE(message([&] { q.sunTransmittance({x, y, z}, two); }).find("sunTransmittance"), std::string::npos);
  EXPECT_NE(message([&] { q.transmittance({x, y, z, x, y, z}, {out}, SegmentRule::Converged, 0); }).find("steps 0"),
            std::string::npos);
  std::vector<float> dx{0.f, 0.f, 0.5f}, dy{1.f, 1.f, 0.5f}, dz{0.f, 0.f, 0.f}, rgba(12);
  EXPECT_NE(message([&] { q.radiance({dx, dy, dz}, {rgba}); }).find("direction 2 is not a unit vector"), std::string::npos);
  dx[2] = 0.f, dy[2] = 1.f;
  EXPECT_NE(message([&] { q.radiance({dx, dy, dz, two}, {rgba}); }).find("jitter has 2 elements, expected 3"),
            std::string::npos);
  EXPECT_NE(message([&] { q.radiance({dx, dy, dz}, {out}); }).find("rgba has 3 elements, expected 12"), std::string::npos);
  EXPECT_NE(message([&] { q.radiance({dx, dy, dz, {}, 0}, {rgba}); }).find("frames 0"), std::string::npos);
  const std::vector<int> px{0, 99}, py{0, 0};
  std::vector<float> a(2), b(2), c(2), j(2);
  EXPECT_NE(message([&] { q.cameraRays(px, py, a, b, c, j); }).find("pixel 1 (99, 0) is outside the 8x4 cloud image"),
            std::string::npos);
  Scene bad = s;
  bad.clouds.steps = 0;
  EXPECT_NE(message([&] { CloudQuery(bad, textures); }).find("steps"), std::string::npos);
  EXPECT_NE(message([&] { CloudQuery(s, nullptr); }).find("no texture set"), std::string::npos);
}
