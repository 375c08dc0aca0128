// GPU float semantics and the shader's helper functions, over lanes (SHADER.md intro).
//
// float32 everywhere; min/max are IEEE minNum/maxNum (the non-NaN operand wins, as GPU
// min/max); saturate(NaN) = 0 (HLSL). exp/log2/pow are libclouds' own float32 polynomial
// versions built from + - * / only, so that every lane width and every compiler gives the
// same bits (the library is built with -ffp-contract=off); their error is about 1-2 ulp,
// well inside what any GPU's exp/pow deliver.
#pragma once
#include "kernel/config.h"
#include "kernel/lanes.h"
#include "kernel/types.h"

CLOUDS_KERNEL_BEGIN

/// IEEE maxNum: the larger operand, or the non-NaN one.
template <class F>
CLOUDS_WIDE_INLINE F gmax(F a, F b) {
  return select(isNaN(a), b, select(isNaN(b), a, select(a > b, a, b)));
}
/// IEEE minNum: the smaller operand, or the non-NaN one.
template <class F>
CLOUDS_WIDE_INLINE F gmin(F a, F b) {
  return select(isNaN(a), b, select(isNaN(b), a, select(a < b, a, b)));
}
/// maxNum(x, c) and minNum(x, c) for a uniform c, and clamp(x, lo, hi) = minNum(maxNum(x, lo),
/// hi): the same values as gmax/gmin, in the form a SIMD build does with one vector max or
/// min (lanes_simd.h overloads these three and saturate; a lane's NaN takes the bound).
template <class F>
CLOUDS_WIDE_INLINE F maxL(F x, float c) { return gmax(x, F(c)); }
template <class F>
CLOUDS_WIDE_INLINE F minL(F x, float c) { return gmin(x, F(c)); }
template <class F>
CLOUDS_WIDE_INLINE F clampL(F x, float lo, float hi) { return minL(maxL(x, lo), hi); }
/// clamp(x, 0, 1) with saturate(NaN) = 0.
template <class F>
CLOUDS_WIDE_INLINE F saturate(F x) {
  F zero(0.f), one(1.f);
  return select(x > zero, select(x < one, x, one), zero);
}
/// a + (b - a) t, the spec's lerp.
template <class F, class T>
CLOUDS_WIDE_INLINE F lerp(F a, F b, T t) { return a + (b - a) * t; }
/// c + (v-a)/(b-a)*(d-c), no clamping (GPU Pro 7).
template <class F, class A, class B>
CLOUDS_WIDE_INLINE F remap(F v, A a, B b, float c, float d) {
  return c + (v - a) / (b - a) * (d - c);
}
template <class F, class A, class B>
CLOUDS_WIDE_INLINE F smoothstep(A e0, B e1, F x) {
  F t = saturate((x - e0) / (e1 - e0));
  return t * t * (3.f - 2.f * t);
}
template <class F>
CLOUDS_WIDE_INLINE F frac(F x) { return x - floorL(x); }

/// 2^n for integer-valued n in [-252, 254], as the product of two exact powers of two.
inline float pow2i(float n) {
  int32_t i = int32_t(n);
  int32_t a = i / 2, b = i - a;
  auto bits = [](int32_t e) {
    if (e < -126) return 0.f;  // flush: the reference flushes denormals
    uint32_t u = uint32_t(e + 127) << 23;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  };
  return bits(a) * bits(b);
}

/// 2^n for integer-valued n in [-126, 127]: pow2i's value (a product of two exact powers of
/// two is exact there) in one exponent construction.
inline float pow2iNormal(float n) {
  uint32_t u = uint32_t(int32_t(n) + 127) << 23;
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

/// Split a positive normal float into m in [sqrt(1/2), sqrt(2)) and integer e, x = m 2^e.
inline void frexpL(float x, float& m, float& e) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  int32_t ex = int32_t((u >> 23) & 0xff) - 127;
  uint32_t mu = (u & 0x007fffffu) | 0x3f800000u;  // mantissa in [1, 2)
  float mf;
  std::memcpy(&mf, &mu, 4);
  if (mf >= 1.41421356f) {
    mf *= 0.5f;
    ex += 1;
  }
  m = mf;
  e = float(ex);
}

// ---- exp2 / log2 / exp / pow --------------------------------------------------------------
// exp2: x = n + f with n = round(x), f in [-0.5, 0.5]; 2^f by a degree-7 polynomial
// (Taylor of e^(f ln2), relative error < 2e-9 before rounding); 2^n by exponent bits,
// split in two factors so that n down to -252 still produces (flushed) results.
/// 2^f for f in [-0.5, 0.5]: exp2's polynomial.
template <class F>
CLOUDS_WIDE_INLINE F exp2Poly(F f) {
  const float ln2 = 0.693147180559945309f;
  F t = f * ln2;
  // Horner form of sum t^k/k!, k = 0..7
  F p = F(1.f / 5040.f);
  p = p * t + (1.f / 720.f);
  p = p * t + (1.f / 120.f);
  p = p * t + (1.f / 24.f);
  p = p * t + (1.f / 6.f);
  p = p * t + 0.5f;
  p = p * t + 1.f;
  p = p * t + 1.f;
  return p;
}
template <class F>
CLOUDS_WIDE_INLINE F exp2L(F x) {
  x = clampL(x, -252.f, 254.f);  // NaN -> -252 -> 0; GPU exp2(NaN) is NaN, see callers
  F n = floorL(x + 0.5f);
  return exp2Poly(x - n) * pow2i(n);
}

// exp: n = round(x log2 e), r = x - n ln2 with ln2 split in two (Cody-Waite, the first
// part has few enough bits that n*C1 is exact), e^r by a degree-7 Taylor polynomial.
template <class F>
CLOUDS_WIDE_INLINE F expL(F x) {
  F xc = clampL(x, -104.f, 88.8f);
  F n = floorL(xc * 1.44269504088896341f + 0.5f);
  const float C1 = 0.693359375f, C2 = -2.12194440e-4f;
  F r = (xc - n * C1) - n * C2;
  F p = F(1.f / 5040.f);
  p = p * r + (1.f / 720.f);
  p = p * r + (1.f / 120.f);
  p = p * r + (1.f / 24.f);
  p = p * r + (1.f / 6.f);
  p = p * r + 0.5f;
  p = p * r + 1.f;
  p = p * r + 1.f;
  F e = p * pow2i(n);
  e = select(x > F(88.8f), F(INFINITY), e);
  return select(isNaN(x), x, e);
}

/// e^x - 1, exact as x -> 0: a degree-8 Taylor polynomial for |x| < 0.35, expL(x) - 1 beyond.
template <class F>
CLOUDS_WIDE_INLINE F expm1L(F x) {
  F p = F(1.f / 40320.f);
  p = p * x + (1.f / 5040.f);
  p = p * x + (1.f / 720.f);
  p = p * x + (1.f / 120.f);
  p = p * x + (1.f / 24.f);
  p = p * x + (1.f / 6.f);
  p = p * x + 0.5f;
  p = p * x + 1.f;
  p = p * x;
  return select(absL(x) < F(0.35f), p, expL(x) - 1.f);
}

// log2 for x > 0: x = m 2^e with m in [sqrt(1/2), sqrt(2)); log2(m) from the series of
// atanh: ln m = 2 (s + s^3/3 + s^5/5 + ...), s = (m-1)/(m+1), |s| < 0.1716.
template <class F>
CLOUDS_WIDE_INLINE F log2Core(F x) {  // x positive and normal
  F m, e;
  frexpL(x, m, e);
  F s = (m - 1.f) / (m + 1.f);
  F s2 = s * s;
  F p = F(1.f / 13.f);
  p = p * s2 + (1.f / 11.f);
  p = p * s2 + (1.f / 9.f);
  p = p * s2 + (1.f / 7.f);
  p = p * s2 + (1.f / 5.f);
  p = p * s2 + (1.f / 3.f);
  p = p * s2 + 1.f;
  const float twoOverLn2 = 2.88539008177792681f;
  return e + s * p * twoOverLn2;
}
template <class F>
CLOUDS_WIDE_INLINE F log2L(F x) {
  F r = log2Core(x);
  r = select(x == F(0.f), F(-INFINITY), r);
  r = select((x < F(0.f)) | isNaN(x), F(NAN), r);
  return select(x == F(INFINITY), F(INFINITY), r);
}


/// x^y for the shader's pow with a uniform exponent y > 0: 0 for x = 0, NaN for x < 0.
template <class F>
CLOUDS_WIDE_INLINE F powL(F x, float y) {
  if (y == 1.5f) return x * sqrtL(x);  // exact to 1 ulp and cheaper; sqrt(-x) is NaN as pow
  F r = exp2L(log2L(x) * y);
  r = select(x == F(0.f), F(0.f), r);
  return select((x < F(0.f)) | isNaN(x), F(NAN), r);
}

/// powL(x, y) for a positive normal x with |y log2 x| < 126, where none of its special cases
/// (zero, negative, NaN or infinite x; exp2's clamp and underflow) can arise: the same
/// operations without them (about twenty fewer vector operations), so the same bits.
template <class F>
CLOUDS_WIDE_INLINE F powInRange(F x, float y) {
  if (y == 1.5f) return x * sqrtL(x);
  F t = log2Core(x) * y;
  F n = floorL(t + 0.5f);
  return exp2Poly(t - n) * pow2iNormal(n);
}

// ---- small vectors -----------------------------------------------------------------------
template <class A, class B>
CLOUDS_WIDE_INLINE auto operator+(const Vec3<A>& a, const Vec3<B>& b) {
  return Vec3<decltype(a.x + b.x)>{a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class A, class B>
CLOUDS_WIDE_INLINE auto operator-(const Vec3<A>& a, const Vec3<B>& b) {
  return Vec3<decltype(a.x - b.x)>{a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class A, class S>
CLOUDS_WIDE_INLINE auto operator*(const Vec3<A>& a, const S& s) {
  return Vec3<decltype(a.x * s)>{a.x * s, a.y * s, a.z * s};
}
template <class T>
CLOUDS_WIDE_INLINE T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
CLOUDS_WIDE_INLINE T length(const Vec3<T>& a) { return sqrtL(dot(a, a)); }
template <class A, class B>
CLOUDS_WIDE_INLINE auto distance(const Vec3<A>& a, const Vec3<B>& b) {
  auto d = a - b;
  return sqrtL(dot(d, d));
}
template <class M, class T>
CLOUDS_WIDE_INLINE Vec3<T> select(M m, const Vec3<T>& a, const Vec3<T>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
template <class M, class T>
CLOUDS_WIDE_INLINE Vec4<T> select(M m, const Vec4<T>& a, const Vec4<T>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z), select(m, a.w, b.w)};
}
/// Broadcast a uniform vector to lanes.
template <class F>
CLOUDS_WIDE_INLINE Vec3<F> splat3(const Vec3<float>& v) { return {F(v.x), F(v.y), F(v.z)}; }

CLOUDS_KERNEL_END
