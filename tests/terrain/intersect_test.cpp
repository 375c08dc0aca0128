// Ray queries against analytic surfaces: exact plane distances, a sphere cap within the
// grid's interpolation error, packets against single rays, shadow rays behind a ridge.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "terrain/terrain.h"
#include "terrain_test_util.h"

namespace clouds {
namespace {

using namespace terrain_testing;

constexpr float kInf = INFINITY;

struct Ray {
  float o[3], d[3];
};

std::unique_ptr<Terrain> build(Heightfield hf, Terrain::Geometry g = Terrain::Geometry::Grid) {
  Terrain::BuildOptions opt;
  opt.geometry = g;
  return Terrain::create(std::move(hf), TerrainParams{}, opt);
}

/// Flat ground at y = 12.5 over [-500, 500]^2, 65 x 65 vertices.
std::unique_ptr<Terrain> flatTerrain(Terrain::Geometry g = Terrain::Geometry::Grid) {
  return build(analyticHeightfield(65, 65, layout(-500.f, -500.f, 1000.f, 1000.f), [](float, float) { return 12.5f; }), g);
}

TEST(TerrainIntersect, FlatGroundGivesThePlaneDistance) {
  for (auto g : {Terrain::Geometry::Grid, Terrain::Geometry::Triangles}) {
    auto t = flatTerrain(g);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    int hits = 0, misses = 0;
    for (int k = 0; k < 2000; ++k) {
      const float ox = -400.f + 800.f * u(rng), oz = -400.f + 800.f * u(rng), oy = 13.f + 2000.f * u(rng);
      // Unit and non-unit directions alike: the distance is Euclidean either way.
      float dx = 2.f * u(rng) - 1.f, dy = -0.02f - u(rng), dz = 2.f * u(rng) - 1.f;
      const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
      const float scale = 0.3f + 7.f * u(rng);
      dx *= scale / len, dy *= scale / len, dz *= scale / len;
      const double expected = double(oy - 12.5f) / (-double(dy) / scale);
      const double hx = ox + expected * dx / scale, hz = oz + expected * dz / scale;
      const float got = t->intersect1(ox, oy, oz, dx, dy, dz);
      if (std::fabs(hx) < 499.f && std::fabs(hz) < 499.f) {
        ++hits;
        EXPECT_NEAR(got, expected, 1e-3 * expected) << k;
        EXPECT_NEAR(got, expected, 1e-5 * expected + 1e-4) << k;  // far tighter in fact
      } else if (std::fabs(hx) > 501.f || std::fabs(hz) > 501.f) {
        ++misses;
        EXPECT_EQ(got, kInf) << k;
      }
    }
    EXPECT_GT(hits, 300);
    EXPECT_GT(misses, 100);
  }
}

TEST(TerrainIntersect, NoCracksAtVerticesEdgesAndDiagonals) {
  // Vertical and slanted rays aimed exactly at vertices, edge midpoints and diagonals.
  auto t = flatTerrain();
  int n = 0;
  for (int j = 0; j <= 128; ++j)
    for (int i = 0; i <= 128; ++i) {
      const float x = -500.f + 1000.f * float(i) / 128.f, z = -500.f + 1000.f * float(j) / 128.f;
      EXPECT_NEAR(t->intersect1(x, 100.f, z, 0.f, -1.f, 0.f), 87.5f, 1e-4f) << i << "," << j;
      if (i > 0 && i < 128 && j > 0 && j < 128) {
        // 45 degrees along the diagonal direction of the split (+x, -z).
        const float s = 87.5f;
        EXPECT_NEAR(t->intersect1(x - s, 100.f, z + s, 1.f, -1.f, -1.f), std::sqrt(3.f) * s, 1e-3f) << i << "," << j;
      }
      ++n;
    }
  EXPECT_EQ(n, 129 * 129);
}

TEST(TerrainIntersect, VerticalRaysHitHeightAt) {
  // heightAt() describes the traced surface (same triangle split as Embree's grid).
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> h(0.f, 40.f), u(0.f, 1.f);
  const Heightfield hf = analyticHeightfield(33, 17, layout(0.f, 0.f, 320.f, 160.f), [&](float, float) { return h(rng); });
  for (auto g : {Terrain::Geometry::Grid, Terrain::Geometry::Triangles}) {
    auto t = build(hf, g);
    for (int k = 0; k < 3000; ++k) {
      const float x = 320.f * u(rng), z = 160.f * u(rng);
      EXPECT_NEAR(t->intersect1(x, 100.f, z, 0.f, -1.f, 0.f), 100.f - t->heightAt(x, z), 2e-4f) << x << "," << z;
    }
  }
}

TEST(TerrainIntersect, SphereCapMatchesTheSphereWithinTheGridError) {
  // Cap of a sphere (radius 1000, centre 800 m below the ground) rising from y = 0 at r = 600.
  const double R = 1000, cy = -800;
  auto cap = [&](float x, float z) {
    const double r2 = double(x) * x + double(z) * z;
    return float(std::max(0.0, cy + std::sqrt(std::max(0.0, R * R - r2))));
  };
  const Heightfield hf = analyticHeightfield(257, 257, layout(-800.f, -800.f, 1600.f, 1600.f), cap);
  const double spacing = hf.dx;  // 6.25 m
  // Linear interpolation over triangles of longest edge e errs by at most e^2/8 * max|f''|;
  // |f''| <= R^2 / (R^2 - r^2)^1.5 < 1/400 inside r = 500, and e = sqrt(2) * spacing.
  const double vertical = 2.0 * spacing * spacing / 8.0 / 400.0;
  auto t = build(hf);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tested = 0;
  for (int k = 0; k < 2000; ++k) {
    // A target on the cap and an origin 1000 m away on its outer side, above it.
    const double r = 480.0 * std::sqrt(u(rng)), phi = 6.283185307 * u(rng);
    const double px = r * std::cos(phi), pz = r * std::sin(phi), py = cy + std::sqrt(R * R - r * r);
    const double n[3] = {px / R, (py - cy) / R, pz / R};
    double w[3] = {2 * u(rng) - 1, 0.2 + u(rng), 2 * u(rng) - 1};
    const double wl = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    for (double& c : w) c /= wl;
    const double cosN = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
    if (cosN < 0.3) continue;
    const double o[3] = {px + 1000 * w[0], py + 1000 * w[1], pz + 1000 * w[2]};
    // Analytic nearest sphere root along d = -w: |o - c + t d| = R.
    const double oc[3] = {o[0], o[1] - cy, o[2]};
    const double b = -(oc[0] * w[0] + oc[1] * w[1] + oc[2] * w[2]);
    const double c = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - R * R;
    const double expected = -b - std::sqrt(b * b - c);
    float nrm[3];
    const float got = t->intersect1(float(o[0]), float(o[1]), float(o[2]), float(-w[0]), float(-w[1]), float(-w[2]), nrm);
    // The facets lie below the sphere by up to `vertical`, so the ray travels up to
    // vertical / cos further; a little slack for float rounding of the 1 km ray.
    EXPECT_NEAR(got, expected, vertical / cosN + 2e-3) << k;
    EXPECT_GE(got, expected - 2e-3) << "facets lie inside the sphere";
    const double dot = nrm[0] * n[0] + nrm[1] * n[1] + nrm[2] * n[2];
    EXPECT_GT(dot, std::cos(3 * spacing / R)) << k;
    ++tested;
  }
  EXPECT_GT(tested, 1000);
}

/// A fan of rays from above a procedural terrain: hits, misses (up, out of the footprint),
/// and broken rays (NaN, zero direction).
std::vector<Ray> mixedRays(int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Ray> rays(count);
  for (int k = 0; k < count; ++k) {
    Ray& r = rays[k];
    r.o[0] = -100.f + 200.f * u(rng), r.o[1] = 30.f + 200.f * u(rng), r.o[2] = -100.f + 200.f * u(rng);
    r.d[0] = 2.f * u(rng) - 1.f, r.d[1] = 0.6f - 1.2f * u(rng), r.d[2] = 2.f * u(rng) - 1.f;
    if (k % 13 == 5) r.d[0] = NAN;
    if (k % 17 == 3) r.d[0] = r.d[1] = r.d[2] = 0.f;
  }
  return rays;
}

std::unique_ptr<Terrain> proceduralTerrain() {
  TerrainParams p;
  p.procedural.resolution = 129;
  p.size_m = {1000.f, 1000.f};
  p.position = {-500.f, 0.f, -500.f};
  p.height_scale_m = 120.f;
  p.procedural.valley_radius_m = 0.f;
  return Terrain::create(p, {});
}

TEST(TerrainIntersect, PacketsOfEveryWidthGiveTheBitsOfSingleRays) {
  auto t = proceduralTerrain();
  const std::vector<Ray> rays = mixedRays(4000, 21);
  int hits = 0, misses = 0;
  size_t next = 0;
  for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 12, 15, 16, 37}) {
    for (int rep = 0; rep < 8; ++rep) {
      float ox[64], oy[64], oz[64], dx[64], dy[64], dz[64], th[64], nx[64], ny[64], nz[64];
      for (int k = 0; k < n; ++k) {
        const Ray& r = rays[next++ % rays.size()];
        ox[k] = r.o[0], oy[k] = r.o[1], oz[k] = r.o[2], dx[k] = r.d[0], dy[k] = r.d[1], dz[k] = r.d[2];
      }
      t->intersect(n, ox, oy, oz, dx, dy, dz, th, nx, ny, nz);
      for (int k = 0; k < n; ++k) {
        float n1[3];
        const float t1 = t->intersect1(ox[k], oy[k], oz[k], dx[k], dy[k], dz[k], n1);
        if (std::isinf(t1)) {
          EXPECT_EQ(th[k], kInf) << "n=" << n << " lane " << k;
          ++misses;
          continue;
        }
        ++hits;
        // The same bits: Embree's packet kernels and its single-ray kernel intersect a grid
        // with the same operations, and the normal is computed here from the same hit. The
        // renderer's same-bits policy across lane widths (docs/SIMD.md) relies on this.
        EXPECT_EQ(th[k], t1) << "n=" << n << " lane " << k;
        EXPECT_EQ(nx[k], n1[0]);
        EXPECT_EQ(ny[k], n1[1]);
        EXPECT_EQ(nz[k], n1[2]);
      }
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 50);
}

TEST(TerrainIntersect, NormalsAreOptionalAndMissesPointUp) {
  auto t = flatTerrain();
  const float ox[2] = {0.f, 0.f}, oy[2] = {50.f, 50.f}, oz[2] = {0.f, 0.f};
  const float dx[2] = {0.f, 0.f}, dy[2] = {-1.f, 1.f}, dz[2] = {0.f, 0.f};
  float th[2], ny[2] = {-5.f, -5.f};
  t->intersect(2, ox, oy, oz, dx, dy, dz, th, nullptr, ny, nullptr);
  EXPECT_NEAR(th[0], 37.5f, 1e-4f);
  EXPECT_EQ(th[1], kInf);
  EXPECT_FLOAT_EQ(ny[0], 1.f);
  EXPECT_FLOAT_EQ(ny[1], 1.f);
}

TEST(TerrainIntersect, MaxDistanceCutsHits) {
  auto t = flatTerrain();
  EXPECT_EQ(t->intersect1(0.f, 112.5f, 0.f, 0.f, -1.f, 0.f, nullptr, 99.f), kInf);
  EXPECT_NEAR(t->intersect1(0.f, 112.5f, 0.f, 0.f, -1.f, 0.f, nullptr, 101.f), 100.f, 1e-4f);
  // In metres, not in units of the direction's length.
  EXPECT_NEAR(t->intersect1(0.f, 112.5f, 0.f, 0.f, -4.f, 0.f, nullptr, 101.f), 100.f, 1e-4f);
  float th[4];
  const float o0[4] = {0, 0, 0, 0}, oy[4] = {112.5f, 112.5f, 112.5f, 112.5f}, dm[4] = {-1, -1, -1, -1};
  t->intersect(4, o0, oy, o0, o0, dm, o0, th, nullptr, nullptr, nullptr, 99.f);
  for (float v : th) EXPECT_EQ(v, kInf);
}

TEST(TerrainIntersect, BoundsTellWhichRaysCannotHit) {
  auto t = flatTerrain();
  EXPECT_FLOAT_EQ(t->minHeight(), 12.5f);
  EXPECT_FLOAT_EQ(t->maxHeight(), 12.5f);
  EXPECT_FLOAT_EQ(t->boundsMin()[0], -500.f);
  EXPECT_FLOAT_EQ(t->boundsMax()[2], 500.f);
  EXPECT_FALSE(t->mayHit(0.f, 20.f, 0.f, 0.3f, 0.1f, 0.f));    // looking up from above the top
  EXPECT_FALSE(t->mayHit(0.f, 20.f, 0.f, 1.f, 0.f, 0.f));      // level, above the top
  EXPECT_TRUE(t->mayHit(0.f, 20.f, 0.f, 1.f, -0.1f, 0.f));      // meets the ground at x = 75
  EXPECT_FALSE(t->mayHit(900.f, 20.f, 0.f, 1.f, -0.5f, 0.f));  // heading away outside
  EXPECT_FALSE(t->mayHit(0.f, 20.f, 0.f, 0.f, -1.f, 0.f, 5.f)); // too short
  EXPECT_FALSE(t->mayHit(0.f, 20.f, 0.f, NAN, -1.f, 0.f));
}

TEST(TerrainIntersect, GridAndTrianglesTraceTheSameSurface) {
  TerrainParams p;
  p.procedural.resolution = 65;
  p.size_m = {640.f, 640.f};
  p.position = {-320.f, 0.f, -320.f};
  p.height_scale_m = 90.f;
  const Heightfield hf = proceduralHeightfield(p);
  auto grid = build(hf, Terrain::Geometry::Grid), tris = build(hf, Terrain::Geometry::Triangles);
  EXPECT_EQ(grid->stats().triangles, 2 * 64 * 64);
  for (const Ray& r : mixedRays(3000, 5)) {
    const float a = grid->intersect1(r.o[0], r.o[1], r.o[2], r.d[0], r.d[1], r.d[2]);
    const float b = tris->intersect1(r.o[0], r.o[1], r.o[2], r.d[0], r.d[1], r.d[2]);
    if (std::isinf(a) || std::isinf(b)) EXPECT_EQ(a, b);
    else EXPECT_NEAR(a, b, 1e-5f * a);
  }
}

// ---- shadow rays ---------------------------------------------------------------------------------
/// A 100 m ridge along z at x = 0 over flat ground, and the sun 30 degrees up in +x.
std::unique_ptr<Terrain> ridgeTerrain() {
  return build(analyticHeightfield(201, 201, layout(-500.f, -500.f, 1000.f, 1000.f), [](float x, float) {
    return 100.f * std::exp(-(x / 15.f) * (x / 15.f));
  }));
}
const float kSun[3] = {0.8660254f, 0.5f, 0.f};

TEST(TerrainShadow, BehindTheRidgeIsOccludedInTheOpenIsNot) {
  auto t = ridgeTerrain();
  auto occ = [&](float x, float z, float maxDistance = INFINITY) {
    return t->occluded1(x, t->heightAt(x, z) + 0.05f, z, kSun[0], kSun[1], kSun[2], maxDistance);
  };
  EXPECT_TRUE(occ(-50.f, 0.f));     // the ridge stands between the point and the sun
  EXPECT_TRUE(occ(-120.f, 37.f));
  EXPECT_FALSE(occ(50.f, 0.f));     // sunny side
  EXPECT_FALSE(occ(-300.f, 0.f));   // far enough that the ray clears the crest (173 m > 100 m)
  EXPECT_FALSE(occ(-50.f, 0.f, 20.f));  // the ridge is beyond the ray's length
  // A shadow ray that starts under the surface is occluded at once.
  EXPECT_TRUE(t->occluded1(50.f, -1.f, 0.f, kSun[0], kSun[1], kSun[2]));
}

TEST(TerrainShadow, PacketsEqualSingleShadowRays) {
  auto t = ridgeTerrain();
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-450.f, 450.f);
  int blocked = 0, open = 0;
  for (int n : {1, 3, 4, 6, 8, 11, 16, 20}) {
    for (int rep = 0; rep < 20; ++rep) {
      float ox[32], oy[32], oz[32], dx[32], dy[32], dz[32];
      bool got[32];
      for (int k = 0; k < n; ++k) {
        ox[k] = u(rng), oz[k] = u(rng), oy[k] = t->heightAt(ox[k], oz[k]) + 0.05f;
        dx[k] = kSun[0], dy[k] = kSun[1], dz[k] = kSun[2];
      }
      t->occluded(n, ox, oy, oz, dx, dy, dz, got);
      for (int k = 0; k < n; ++k) {
        const bool one = t->occluded1(ox[k], oy[k], oz[k], dx[k], dy[k], dz[k]);
        EXPECT_EQ(got[k], one) << "n=" << n << " lane " << k;
        (one ? blocked : open)++;
      }
    }
  }
  EXPECT_GT(blocked, 50);
  EXPECT_GT(open, 50);
}

// ---- Embree objects exist only when asked for -----------------------------------------------------
TEST(TerrainLifecycle, NoDeviceUnlessATerrainIsCreated) {
  EXPECT_EQ(Terrain::liveDevices(), 0);
  // Parsing, validating and generating heights create no Embree object.
  TerrainParams p;
  p.procedural.resolution = 33;
  validateTerrainParams(p);
  const Heightfield hf = makeHeightfield(p, {});
  EXPECT_EQ(Terrain::liveDevices(), 0);
  {
    auto a = Terrain::create(p, {});
    EXPECT_EQ(Terrain::liveDevices(), 1);
    auto b = Terrain::create(hf, p);
    EXPECT_EQ(Terrain::liveDevices(), 2);
  }
  EXPECT_EQ(Terrain::liveDevices(), 0);
  // Bad parameters fail before any device exists.
  p.size_m[0] = -1.f;
  EXPECT_THROW(Terrain::create(p, {}), Error);
  EXPECT_EQ(Terrain::liveDevices(), 0);
}

TEST(TerrainLifecycle, QueriesRunConcurrently) {
  auto t = proceduralTerrain();
  const std::vector<Ray> rays = mixedRays(2000, 4);
  std::vector<float> serial(rays.size());
  for (size_t k = 0; k < rays.size(); ++k)
    serial[k] = t->intersect1(rays[k].o[0], rays[k].o[1], rays[k].o[2], rays[k].d[0], rays[k].d[1], rays[k].d[2]);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      for (size_t k = w; k < rays.size(); k += 4) {
        const Ray& r = rays[k];
        const float v = t->intersect1(r.o[0], r.o[1], r.o[2], r.d[0], r.d[1], r.d[2]);
        if (!(v == serial[k])) ++mismatches[w];
      }
    });
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace clouds
