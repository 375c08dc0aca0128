// Texture sampling semantics (SHADER.md 2): wrap modes, texel centres, mip choice, orientation.
#include <gtest/gtest.h>

#include <cmath>

#include "clouds/error.h"
#include "clouds/textures.h"
#include "kernel/sampling.h"
#include "render/texture_views.h"

using namespace clouds;
using namespace clouds::kernel;
using L = ScalarLanes;

namespace {
float s2(const Texture2DView& t, float u, float v) {
  float r[1];
  sample2D<L, 1>(t, u, v, r);
  return r[0];
}
}  // namespace

TEST(Sampling, TexelCentresReturnTheTexelExactly) {
  // 4x2 image, row 0 = bottom (v = 0)
  const uint8_t texels[8] = {0, 51, 102, 153, 255, 204, 153, 102};
  Texture2DView t{texels, 4, 2, 1, Wrap::Repeat};
  EXPECT_FLOAT_EQ(s2(t, 0.5f / 4, 0.5f / 2), 0.f);
  EXPECT_FLOAT_EQ(s2(t, 1.5f / 4, 0.5f / 2), 51.f / 255.f);
  EXPECT_FLOAT_EQ(s2(t, 0.5f / 4, 1.5f / 2), 1.f);  // v up: the second row
  // halfway between two centres: the mean
  EXPECT_FLOAT_EQ(s2(t, 1.f / 4, 0.5f / 2), 25.5f / 255.f);
}

TEST(Sampling, RepeatAndMirrorAtTheEdges) {
  const uint8_t texels[4] = {0, 100, 200, 255};
  Texture2DView rep{texels, 4, 1, 1, Wrap::Repeat};
  Texture2DView mir{texels, 4, 1, 1, Wrap::Mirror};
  // u = 0 lies between texel -1 and 0: repeat blends texel 3 and 0; mirror texel 0 with itself
  EXPECT_FLOAT_EQ(s2(rep, 0.f, 0.5f), 127.5f / 255.f);
  EXPECT_FLOAT_EQ(s2(mir, 0.f, 0.5f), 0.f);
  EXPECT_FLOAT_EQ(s2(rep, 1.f, 0.5f), 127.5f / 255.f);
  EXPECT_FLOAT_EQ(s2(mir, 1.f, 0.5f), 1.f);
  // one period further: repeat is periodic with 1, mirror reflects: texel 4.5 -> texel 3
  EXPECT_FLOAT_EQ(s2(rep, 1.f + 1.5f / 4, 0.5f), 100.f / 255.f);
  EXPECT_FLOAT_EQ(s2(mir, 1.f + 0.5f / 4, 0.5f), 1.f);
  EXPECT_FLOAT_EQ(s2(mir, 1.f + 1.5f / 4, 0.5f), 200.f / 255.f);
  EXPECT_FLOAT_EQ(s2(mir, -0.5f / 4, 0.5f), 0.f);  // texel -1 mirrors to 0
  EXPECT_FLOAT_EQ(s2(mir, 2.f + 0.5f / 4, 0.5f), 0.f);  // period 2
  EXPECT_FLOAT_EQ(s2(rep, -1.f + 2.5f / 4, 0.5f), 200.f / 255.f);
}

TEST(Sampling, GarbageCoordinatesStayInsideTheTexture) {
  const uint8_t texels[4] = {10, 20, 30, 40};
  Texture2DView t{texels, 2, 2, 1, Wrap::Mirror};
  for (float u : {NAN, INFINITY, -INFINITY, 1e30f, -1e30f}) {
    float v = s2(t, u, 0.3f);
    (void)v;  // must not crash or read out of bounds (ASan build checks the latter)
  }
  SUCCEED();
}

TEST(Sampling, MipLevelIsNearestWithTiesUp) {
  Volume8 v(8, 8, 8, 1);
  auto chain = buildMipChain(v);
  ASSERT_EQ(chain.size(), 4u);
  VolumeView view;
  view.levelCount = 4;
  EXPECT_EQ(mipLevel(view, 0.f), 0);
  EXPECT_EQ(mipLevel(view, 0.49f), 0);
  EXPECT_EQ(mipLevel(view, 0.5f), 1);  // the light cone's lod 0.5 reads level 1
  EXPECT_EQ(mipLevel(view, 1.f), 1);
  EXPECT_EQ(mipLevel(view, 1.5f), 2);  // and 1.5 reads level 2
  EXPECT_EQ(mipLevel(view, 2.f), 2);
  EXPECT_EQ(mipLevel(view, 9.f), 3);  // clamped to the chain
  EXPECT_EQ(mipLevel(view, -3.f), 0);
}

TEST(Sampling, MipChainIsRoundedBoxAverage) {
  Volume8 v(2, 2, 2, 1);
  const uint8_t b[8] = {0, 1, 2, 3, 4, 5, 6, 7};  // sum 28: (28 + 4) / 8 = 4
  for (int i = 0; i < 8; ++i) v.texels[i] = b[i];
  auto chain = buildMipChain(v);
  ASSERT_EQ(chain.size(), 2u);
  EXPECT_EQ(chain[1].texels[0], 4);
  v.texels.assign(8, 0);
  v.texels[0] = 3;  // (3 + 4) / 8 = 0
  EXPECT_EQ(buildMipChain(v)[1].texels[0], 0);
  v.texels[0] = 4;  // (4 + 4) / 8 = 1
  EXPECT_EQ(buildMipChain(v)[1].texels[0], 1);
  EXPECT_THROW(buildMipChain(Volume8(6, 6, 6, 1)), Error);
  EXPECT_THROW(buildMipChain(Volume8(8, 8, 4, 1)), Error);
}

// The pair rows (kernel::VolumeLevelView) against trilinear filtering of the volume itself,
// at texel centres, between them, and across every wrapping edge; n = 8 takes the byte loop
// of fillVolumeRows, n = 32 its 16-pair steps as well.
TEST(Sampling, VolumePairRowsMatchTrilinearWithRepeat) {
  for (int n : {8, 32}) {
    Volume8 v(n, n, n, 1);
    uint32_t state = 12345u + uint32_t(n);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) v.at(x, y, z) = uint8_t((state = state * 1664525u + 1013904223u) >> 24);
    std::vector<uint8_t> rows;
    fillVolumeRows(v, rows);
    ASSERT_EQ(rows.size(), volumeRowsSize(n));
    VolumeView view;
    view.levelCount = 1;
    int shift = 0;
    while ((1 << shift) < n) ++shift;
    view.levels[0] = {rows.data(), n, shift};
    auto texel = [&](int x, int y, int z) { return float(v.at(x & (n - 1), y & (n - 1), z & (n - 1))); };
    for (float fx : {0.f, 0.25f, 0.5f}) {
      for (int i = -1; i <= n; ++i) {  // every texel, and one past each edge
        const int j = (i * 7 + 3) % (n + 2) - 1, k = (i * 5 + 1) % (n + 2) - 1;
        const float x = float(i) + fx, y = float(j) + 0.75f * fx, z = float(k) + 0.5f * fx;
        const Vec3<float> p{(x + 0.5f) / float(n), (y + 0.5f) / float(n), (z + 0.5f) / float(n)};
        // the expected value with sample3D's own operations: floor, fractions, lerps in order
        const float px = p.x * float(n) - 0.5f, py = p.y * float(n) - 0.5f, pz = p.z * float(n) - 0.5f;
        const int x0 = int(std::floor(px)), y0 = int(std::floor(py)), z0 = int(std::floor(pz));
        const float tx = px - float(x0), ty = py - float(y0), tz = pz - float(z0);
        auto row = [&](int dy, int dz) { return lerp(texel(x0, y0 + dy, z0 + dz), texel(x0 + 1, y0 + dy, z0 + dz), tx); };
        const float want = lerp(lerp(row(0, 0), row(1, 0), ty), lerp(row(0, 1), row(1, 1), ty), tz) / 255.f;
        ASSERT_EQ(sample3D<L>(view, 0, p), want) << "n " << n << " at " << x << ", " << y << ", " << z;
      }
    }
  }
}

TEST(Sampling, VolumeOrientationAndTrilinear) {
  Volume8 v(4, 4, 4, 1);
  v.at(1, 2, 3) = 255;  // x = 1, y = 2, z = 3
  auto chain = buildMipChain(v);
  VolumeView view;
  view.levelCount = int(chain.size());
  std::vector<std::vector<uint8_t>> rows(chain.size());
  for (int l = 0; l < view.levelCount; ++l) {
    fillVolumeRows(chain[l], rows[l]);
    view.levels[l] = {rows[l].data(), chain[l].width, 2 - l};
  }
  Vec3<float> centre{1.5f / 4, 2.5f / 4, 3.5f / 4};
  EXPECT_FLOAT_EQ(sample3D<L>(view, 0, centre), 1.f);
  EXPECT_FLOAT_EQ(sample3D<L>(view, 0, Vec3<float>{2.5f / 4, 2.5f / 4, 3.5f / 4}), 0.f);
  // halfway to the x neighbour in all three axes: 1/8 of the texel
  EXPECT_FLOAT_EQ(sample3D<L>(view, 0, Vec3<float>{2.f / 4, 3.f / 4, 4.f / 4}), 0.125f);
  // repeat in z: z = 3.5/4 + 1 is the same texel
  EXPECT_FLOAT_EQ(sample3D<L>(view, 0, Vec3<float>{1.5f / 4, 2.5f / 4, 3.5f / 4 + 1.f}), 1.f);
  // level 1 (2^3): the 2x2x2 block holding (1,2,3) averages to (255 + 4) / 8 = 32
  EXPECT_FLOAT_EQ(sample3D<L>(view, 1, Vec3<float>{0.25f, 0.75f, 0.75f}), 32.f / 255.f);
}
