// Texture sampling with the GPU's semantics (SHADER.md section 2), over lanes.
//
// Normalised coordinates, texel centres at (i + 0.5)/N, the wrap applied to each of the
// 4 (2D) or 8 (3D) texel indices, bilinear/trilinear filtering in float32 (the exact value
// that a GPU's fixed-point filter approximates), and for volumes the nearest mip level
// floor(lod + 0.5). Texels are 8-bit UNORM: we filter the byte values and divide by 255
// once at the end (the same value as filtering byte/255, up to rounding).
#pragma once
#include "kernel/config.h"
#include <cstdint>

#include "kernel/gpu_math.h"

CLOUDS_KERNEL_BEGIN

/// Mip level of tex3Dlod for a uniform lod: floor(lod + 0.5) clamped to the chain.
inline int mipLevel(const VolumeView& v, float lod) {
  int l = int(std::floor(lod + 0.5f));
  return l < 0 ? 0 : (l >= v.levelCount ? v.levelCount - 1 : l);
}

/// Texel index of integer-valued float i after the wrap, in [0, n).
template <class F>
CLOUDS_WIDE_INLINE auto wrapIndex(F i, int32_t n, Wrap wrap) {
  const float nf = float(n);
  if ((n & (n - 1)) == 0) {
    // power-of-two size: the wrap is a bit mask of the integer index (two's complement
    // makes it right for negative i too); the clamp to +-2^30 keeps NaN and absurd
    // coordinates in int range (NaN -> -2^30 -> texel 0)
    const float lim = 1073741824.f;
    auto ii = toInt(clampL(i, -lim, lim));
    if (wrap == Wrap::Repeat) return ii & (n - 1);
    // period 2n, then reflect the upper half: m < n exactly where m < 2n - 1 - m
    auto m = ii & (2 * n - 1);
    return minI(m, decltype(m)(2 * n - 1) - m);
  }
  F w;
  if (wrap == Wrap::Repeat) {
    w = i - nf * floorL(i / nf);
  } else {
    F m = i - 2.f * nf * floorL(i / (2.f * nf));  // period 2n, then reflect the upper half
    w = select(m < F(nf), m, F(2.f * nf - 1.f) - m);
  }
  // One correction step for the rounding of i/n at huge |i| (non-power-of-two n); then a
  // clamp so that NaN or absurd coordinates can never index outside the texture.
  const float period = wrap == Wrap::Repeat ? nf : 2.f * nf;
  if (wrap == Wrap::Mirror) {
    // (already reflected; a stray -1 or 2n reflects onto the edge texels by the clamp)
  } else {
    w = select(w < F(0.f), w + period, w);
    w = select(w >= F(period), w - period, w);
  }
  w = clampL(w, 0.f, nf - 1.f);
  return toInt(w);
}

/// Bilinear sample of channels [0, C) of a 2D texture at normalised (u, v); out[c] in [0, 1].
template <class L, int C>
CLOUDS_WIDE_INLINE void sample2D(const Texture2DView& t, typename L::F u, typename L::F v,
                                 typename L::F (&out)[C]) {
  using F = typename L::F;
  F x = u * float(t.width) - 0.5f, y = v * float(t.height) - 0.5f;
  F x0 = floorL(x), y0 = floorL(y);
  F fx = x - x0, fy = y - y0;
  auto ix0 = wrapIndex(x0, t.width, t.wrap), ix1 = wrapIndex(x0 + 1.f, t.width, t.wrap);
  auto iy0 = wrapIndex(y0, t.height, t.wrap), iy1 = wrapIndex(y0 + 1.f, t.height, t.wrap);
  // texel offsets by shifts where the sizes allow (a vector multiply is slow): rows of a
  // power-of-two width, 4-byte texels
  auto row = [&](auto iy) { return t.rowShift >= 0 ? iy << t.rowShift : iy * t.width; };
  auto at = [&](auto i) { return t.channels == 4 ? i << 2 : i * t.channels; };
  auto r0 = row(iy0), r1 = row(iy1);
  auto i00 = at(r0 + ix0), i10 = at(r0 + ix1);
  auto i01 = at(r1 + ix0), i11 = at(r1 + ix1);
  if (C == 1 && t.channels == 1) {
    // a row's two texels from one fetch where they are adjacent
    auto wrapped = toFloat(ix1) != toFloat(ix0) + 1.f;
    F a0, a1, b0, b1;
    gatherPairU8(t.texels, i00, i10, wrapped, a0, a1);
    gatherPairU8(t.texels, i01, i11, wrapped, b0, b1);
    out[0] = lerp(lerp(a0, a1, fx), lerp(b0, b1, fx), fy) / 255.f;
    for (int c = 1; c < C; ++c) out[c] = out[0];  // (C == 1 here; keeps every out[] defined)
  } else {
    // all channels of a texel from one fetch
    F v00[C], v10[C], v01[C], v11[C];
    gatherTexelU8<C>(t.texels, i00, v00);
    gatherTexelU8<C>(t.texels, i10, v10);
    gatherTexelU8<C>(t.texels, i01, v01);
    gatherTexelU8<C>(t.texels, i11, v11);
    for (int c = 0; c < C; ++c) out[c] = lerp(lerp(v00[c], v10[c], fx), lerp(v01[c], v11[c], fx), fy) / 255.f;
  }
}

/// tex3Dlod(.r) of a cubic power-of-two volume with repeat wrap at normalised p, mip level
/// `level`: two fetches of a 2x2 quad (the volume's rows carry the wrapped texels).
template <class L>
inline typename L::F sample3D(const VolumeView& vol, int level, const Vec3<typename L::F>& p) {
  using F = typename L::F;
  const VolumeLevelView& lv = vol.levels[level];
  const int32_t n = lv.size;
  F x = p.x * float(n) - 0.5f, y = p.y * float(n) - 0.5f, z = p.z * float(n) - 0.5f;
  F x0 = floorL(x), y0 = floorL(y), z0 = floorL(z);
  F fx = x - x0, fy = y - y0, fz = z - z0;
  auto ix0 = wrapIndex(x0, n, Wrap::Repeat), iy0 = wrapIndex(y0, n, Wrap::Repeat);
  auto iz0 = wrapIndex(z0, n, Wrap::Repeat), iz1 = wrapIndex(z0 + 1.f, n, Wrap::Repeat);
  const int32_t sh = lv.shift;
  // byte offset of pair x0 of a row, rows of n + 1 pairs: 2 (row n + row + x0)
  auto at = [&](auto row) { return ((row << sh) + row + ix0) << 1; };
  const uint8_t* tx = lv.texels;
  // a/b: x0/x0 + 1, then the y and z offsets (a10 = (x0, y0 + 1, z0)); a quad's bytes are
  // (x0, y0), (x0, y0 + 1), (x0 + 1, y0), (x0 + 1, y0 + 1).
  // Two gathers rather than four: the march waits on them (AVX-512 plate 3 % faster for
  // twice the bytes, which the caches hold as well: see docs/SIMD.md, "Data layouts").
  F a00, b00, a10, b10, a01, b01, a11, b11;
  gatherQuadU8(tx, at((iz0 << sh) + iy0), a00, a10, b00, b10);
  gatherQuadU8(tx, at((iz1 << sh) + iy0), a01, a11, b01, b11);
  F c00 = lerp(a00, b00, fx), c10 = lerp(a10, b10, fx);
  F c01 = lerp(a01, b01, fx), c11 = lerp(a11, b11, fx);
  F c0 = lerp(c00, c10, fy), c1 = lerp(c01, c11, fy);
  return lerp(c0, c1, fz) / 255.f;
}

CLOUDS_KERNEL_END
