// SIMD lane types over xsimd batches, the wide builds of the kernels (STYLE.md 3-5).
//
// Included (before any other kernel header, so that the templates see these overloads)
// only by the per-ISA translation units render/isa_*.cpp, which are compiled with that
// ISA's -m flags. Every operation here is a plain IEEE float32 operation lane by lane, so
// a wide build gives the same bits as ScalarLanes (the build has no FMA contraction).
#pragma once
#ifndef CLOUDS_NO_FORCED_INLINE  // (sanitizer builds: see the top CMakeLists.txt)
#define CLOUDS_WIDE_INLINE [[gnu::always_inline]] inline  // see kernel/config.h
#endif
#include <immintrin.h>

#include <xsimd/xsimd.hpp>

#include "kernel/lanes.h"

CLOUDS_KERNEL_BEGIN

template <class Arch>
struct SimdLanes {
  using F = xsimd::batch<float, Arch>;
  using I = xsimd::batch<int32_t, Arch>;
  using M = xsimd::batch_bool<float, Arch>;
  static constexpr int width = int(F::size);
};

// ---- masks -------------------------------------------------------------------------------
template <class A>
CLOUDS_WIDE_INLINE bool any(const xsimd::batch_bool<float, A>& m) { return xsimd::any(m); }
template <class A>
CLOUDS_WIDE_INLINE bool all(const xsimd::batch_bool<float, A>& m) { return xsimd::all(m); }
template <class A>
CLOUDS_WIDE_INLINE bool none(const xsimd::batch_bool<float, A>& m) { return !xsimd::any(m); }
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch_bool<float, A> andNot(const xsimd::batch_bool<float, A>& a, const xsimd::batch_bool<float, A>& b) {
  return a & ~b;
}

/// The mask as bits, lane k in bit k (to visit only the set lanes of a scalar loop).
template <class A>
CLOUDS_WIDE_INLINE uint32_t laneBits(const xsimd::batch_bool<float, A>& m) {
  using R = typename xsimd::batch_bool<float, A>::register_type;
  // (by size: is_same of a vector register type drops its attributes, with a warning)
  if constexpr (sizeof(R) == sizeof(__mmask16)) return uint32_t(R(m));
  else if constexpr (sizeof(R) == 32) return uint32_t(_mm256_movemask_ps(R(m)));
  else return uint32_t(_mm_movemask_ps(R(m)));
}

// ---- selection and float basics --------------------------------------------------------------
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> select(const xsimd::batch_bool<float, A>& m, const xsimd::batch<float, A>& a,
                                     const xsimd::batch<float, A>& b) {
  return xsimd::select(m, a, b);
}
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> floorL(const xsimd::batch<float, A>& x) { return xsimd::floor(x); }
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> sqrtL(const xsimd::batch<float, A>& x) { return xsimd::sqrt(x); }
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> absL(const xsimd::batch<float, A>& x) { return xsimd::abs(x); }
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch_bool<float, A> isNaN(const xsimd::batch<float, A>& x) {
  return xsimd::isnan(x);  // not x != x: xsimd's != is an ordered compare, false for NaN
}
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<int32_t, A> toInt(const xsimd::batch<float, A>& x) { return xsimd::to_int(x); }
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> toFloat(const xsimd::batch<int32_t, A>& i) { return xsimd::to_float(i); }
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<int32_t, A> minI(const xsimd::batch<int32_t, A>& a, const xsimd::batch<int32_t, A>& b) {
  return xsimd::min(a, b);
}

// ---- min/max against a uniform -------------------------------------------------------------
// x86 max(x, c) is x > c ? x : c and min(x, c) is x < c ? x : c, so a NaN lane (or equal
// zeros) takes c: exactly the select chains of gpu_math.h's gmax/gmin when c is not NaN,
// in one instruction instead of five.
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> maxps(const xsimd::batch<float, A>& x, const xsimd::batch<float, A>& c) {
  if constexpr (sizeof(x) == 64) return _mm512_max_ps(x, c);
  else if constexpr (sizeof(x) == 32) return _mm256_max_ps(x, c);
  else return _mm_max_ps(x, c);
}
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> minps(const xsimd::batch<float, A>& x, const xsimd::batch<float, A>& c) {
  if constexpr (sizeof(x) == 64) return _mm512_min_ps(x, c);
  else if constexpr (sizeof(x) == 32) return _mm256_min_ps(x, c);
  else return _mm_min_ps(x, c);
}
/// gmax(x, NaN) and gmin(x, NaN): x, or the NaN c where x is NaN too.
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> byNaNBound(const xsimd::batch<float, A>& x, float c) {
  return xsimd::select(xsimd::isnan(x), xsimd::batch<float, A>(c), x);
}
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> maxL(const xsimd::batch<float, A>& x, float c) {
  return c != c ? byNaNBound(x, c) : maxps(x, xsimd::batch<float, A>(c));
}
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> minL(const xsimd::batch<float, A>& x, float c) {
  return c != c ? byNaNBound(x, c) : minps(x, xsimd::batch<float, A>(c));
}
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> clampL(const xsimd::batch<float, A>& x, float lo, float hi) {
  return minL(maxL(x, lo), hi);
}
/// saturate: NaN -> 0 as the scalar select chain (max(NaN, 0) = 0).
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> saturate(const xsimd::batch<float, A>& x) {
  return minps(maxps(x, xsimd::batch<float, A>(0.f)), xsimd::batch<float, A>(1.f));
}

// ---- gathers of 8-bit texels -------------------------------------------------------------------
// A 32-bit gather at byte offsets, masked to the low byte: one instruction for all lanes
// (texel buffers carry 3 bytes of padding, see texture_views.cpp).
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> gatherU8(const uint8_t* texels, const xsimd::batch<int32_t, A>& idx) {
  using I = xsimd::batch<int32_t, A>;
#if defined(__AVX512F__)
  if constexpr (I::size == 16) {
    __m512i v = _mm512_i32gather_epi32(__m512i(idx), reinterpret_cast<const void*>(texels), 1);
    return xsimd::batch<float, A>(_mm512_cvtepi32_ps(_mm512_and_si512(v, _mm512_set1_epi32(0xff))));
  } else
#endif
#if defined(__AVX2__)
  if constexpr (I::size == 8) {
    __m256i v = _mm256_i32gather_epi32(reinterpret_cast<const int*>(texels), __m256i(idx), 1);
    return xsimd::batch<float, A>(_mm256_cvtepi32_ps(_mm256_and_si256(v, _mm256_set1_epi32(0xff))));
  } else
#endif
  {
    alignas(64) int32_t i[I::size];
    alignas(64) float f[I::size];
    idx.store_aligned(i);
    for (size_t k = 0; k < I::size; ++k) f[k] = float(texels[i[k]]);
    return xsimd::batch<float, A>::load_aligned(f);
  }
}

/// Four bytes at byte offset idx per lane, as one 32-bit word (little endian).
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<int32_t, A> gatherWordU8(const uint8_t* texels, const xsimd::batch<int32_t, A>& idx) {
  using I = xsimd::batch<int32_t, A>;
#if defined(__AVX512F__)
  if constexpr (I::size == 16) {
    return I(_mm512_i32gather_epi32(__m512i(idx), reinterpret_cast<const void*>(texels), 1));
  } else
#endif
#if defined(__AVX2__)
  if constexpr (I::size == 8) {
    return I(_mm256_i32gather_epi32(reinterpret_cast<const int*>(texels), __m256i(idx), 1));
  } else
#endif
  {
    alignas(64) int32_t i[I::size];
    idx.store_aligned(i);
    for (size_t k = 0; k < I::size; ++k) std::memcpy(&i[k], texels + i[k], 4);
    return I::load_aligned(i);
  }
}

template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> byteOf(const xsimd::batch<int32_t, A>& w, int k) {
  return xsimd::to_float((w >> (8 * k)) & xsimd::batch<int32_t, A>(0xff));
}

template <int C, class A>
CLOUDS_WIDE_INLINE void gatherTexelU8(const uint8_t* texels, const xsimd::batch<int32_t, A>& idx, xsimd::batch<float, A> (&out)[C]) {
  auto w = gatherWordU8(texels, idx);
  for (int c = 0; c < C; ++c) out[c] = byteOf(w, c);
}

template <class A>
CLOUDS_WIDE_INLINE void gatherQuadU8(const uint8_t* texels, const xsimd::batch<int32_t, A>& idx, xsimd::batch<float, A>& a,
                         xsimd::batch<float, A>& b, xsimd::batch<float, A>& c, xsimd::batch<float, A>& d) {
  auto w = gatherWordU8(texels, idx);
  a = byteOf(w, 0);
  b = byteOf(w, 1);
  c = byteOf(w, 2);
  d = byteOf(w, 3);
}

template <class A>
CLOUDS_WIDE_INLINE void gatherPairU8(const uint8_t* texels, const xsimd::batch<int32_t, A>& idx,
                         const xsimd::batch<int32_t, A>& idxB, const xsimd::batch_bool<float, A>& wrapped,
                         xsimd::batch<float, A>& a, xsimd::batch<float, A>& b) {
  auto w = gatherWordU8(texels, idx);
  a = byteOf(w, 0);
  b = byteOf(w, 1);
  if (xsimd::any(wrapped)) b = xsimd::select(wrapped, gatherU8(texels, idxB), b);
}

// ---- lanes and memory ----------------------------------------------------------------------------
template <class L>
  requires(L::width > 1)
CLOUDS_WIDE_INLINE typename L::F loadLanes(const float* p) {
  return L::F::load_aligned(p);
}
template <class A>
CLOUDS_WIDE_INLINE void storeLanes(const xsimd::batch<float, A>& v, float* p) { v.store_aligned(p); }

/// Compress store (lanes.h): AVX-512 packs the set lanes in one instruction; narrower
/// widths store the vector and copy the set lanes.
template <class A>
CLOUDS_WIDE_INLINE int compressStore(float* dst, const xsimd::batch_bool<float, A>& m, const xsimd::batch<float, A>& v) {
  const uint32_t bits = laneBits(m);
#if defined(__AVX512F__)
  if constexpr (sizeof(v) == 64) {
    _mm512_storeu_ps(dst, _mm512_maskz_compress_ps(__mmask16(bits), v));
    return __builtin_popcount(bits);
  } else
#endif
  {
    alignas(64) float f[xsimd::batch<float, A>::size];
    v.store_aligned(f);
    int n = 0;
    for (uint32_t b = bits; b != 0; b &= b - 1) dst[n++] = f[__builtin_ctz(b)];
    return n;
  }
}

/// fn applied lane by lane (the sin hashes, which must match the scalar double sin).
template <class A, class Fn>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> mapLanes(const xsimd::batch<float, A>& x, Fn&& fn) {
  constexpr size_t n = xsimd::batch<float, A>::size;
  alignas(64) float v[n];
  x.store_aligned(v);
  for (size_t k = 0; k < n; ++k) v[k] = fn(v[k]);
  return xsimd::batch<float, A>::load_aligned(v);
}

// ---- exponent bits (gpu_math.h's exp2/log2 building blocks) ---------------------------------------
/// 2^n for integer-valued n in [-252, 254], as two exact powers of two (0 below 2^-126).
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> pow2i(const xsimd::batch<float, A>& n) {
  using I = xsimd::batch<int32_t, A>;
  using F = xsimd::batch<float, A>;
  I i = xsimd::to_int(n);
  I a = (i - (i >> 31)) >> 1;  // i / 2 rounded toward zero, as the scalar int division
  I b = i - a;
  auto bits = [](const I& e) {
    F f = xsimd::bitwise_cast<F>((e + I(127)) << 23);
    return xsimd::select(xsimd::to_float(e) < F(-126.f), F(0.f), f);
  };
  return bits(a) * bits(b);
}

/// 2^n for integer-valued n in [-126, 127] (pow2i's value there).
template <class A>
CLOUDS_WIDE_INLINE xsimd::batch<float, A> pow2iNormal(const xsimd::batch<float, A>& n) {
  using I = xsimd::batch<int32_t, A>;
  return xsimd::bitwise_cast<xsimd::batch<float, A>>((xsimd::to_int(n) + I(127)) << 23);
}

/// x = m 2^e with m in [sqrt(1/2), sqrt(2)), for positive normal x.
template <class A>
CLOUDS_WIDE_INLINE void frexpL(const xsimd::batch<float, A>& x, xsimd::batch<float, A>& m, xsimd::batch<float, A>& e) {
  using I = xsimd::batch<int32_t, A>;
  using F = xsimd::batch<float, A>;
  I u = xsimd::bitwise_cast<I>(x);
  I ex = ((u >> 23) & I(0xff)) - I(127);
  F mf = xsimd::bitwise_cast<F>((u & I(0x007fffff)) | I(0x3f800000));
  auto big = mf >= F(1.41421356f);
  m = xsimd::select(big, mf * 0.5f, mf);
  e = xsimd::to_float(ex) + xsimd::select(big, F(1.f), F(0.f));
}

CLOUDS_KERNEL_END
