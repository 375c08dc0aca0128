// Pumped lanes: one varying value as N SIMD registers (ISPC's double-pumped targets, such
// as avx2-i32x16).
//
// Why: the march is a chain of dependent steps per packet, and each step waits on its
// gathers. With two registers per value the out-of-order core has two independent chains to
// interleave where one register's chain leaves its ports idle, and the march's per-step
// uniform work (the any/none tests, the loop's branches, the deferred light's rows) is paid
// once per more lanes. Measured on one Zen 3 core (bench/README.md, commit 9ca49b3), the
// default plate: AVX2 0.49 s with one register -> 0.455 s with two -> 0.42 s with four (32
// lanes); SSE4 0.84 s -> 0.68 s -> 0.64 s. Every operation is the base lane type's operation
// on each register, so the bits are the base width's, and thus the scalar reference's
// (tests/render/isa_test.cpp).
//
// Dual<B> is generic over B, so Dual<Dual<B>> is four registers. The kernels' helpers are
// small templates that GCC inlines for one register but would call out of line for two or
// four, with the values passed through the stack. The wide units force them inline
// (CLOUDS_WIDE_INLINE, kernel/config.h).
#pragma once
#include <type_traits>

#include "kernel/lanes_simd.h"

CLOUDS_KERNEL_BEGIN

/// A varying value of twice the base register's lanes: lanes [0, n) in lo, [n, 2n) in hi.
template <class B>
struct Dual {
  B lo, hi;
  static constexpr size_t size = 2 * B::size;

  Dual() = default;
  CLOUDS_WIDE_INLINE Dual(const B& l, const B& h) : lo(l), hi(h) {}
  /// A uniform broadcast to every lane.
  template <class T>
    requires std::is_arithmetic_v<T>
  CLOUDS_WIDE_INLINE Dual(T s) : lo(s), hi(s) {}

  CLOUDS_WIDE_INLINE static Dual load_aligned(const float* p) {
    return {B::load_aligned(p), B::load_aligned(p + B::size)};
  }
};

/// N registers of B per varying value, N a power of two: Dual<Dual<...>> (lanes in register order).
template <class B, int N>
struct PumpedOf {
  using type = Dual<typename PumpedOf<B, N / 2>::type>;
};
template <class B>
struct PumpedOf<B, 1> {
  using type = B;
};

/// Lanes of N registers of Arch each: N x Arch's width lanes.
template <class A, int N>
struct PumpedLanes {
  using F = typename PumpedOf<xsimd::batch<float, A>, N>::type;
  using I = typename PumpedOf<xsimd::batch<int32_t, A>, N>::type;
  using M = typename PumpedOf<xsimd::batch_bool<float, A>, N>::type;
  static constexpr int width = int(F::size);
  static_assert(width <= 32, "laneBits() holds a mask in 32 bits");
};

// ---- operators: each half by the base type's operator --------------------------------------------
#define CLOUDS_DUAL_BINARY(op)                                                                       \
  template <class B>                                                                                 \
  CLOUDS_WIDE_INLINE auto operator op(const Dual<B>& a, const Dual<B>& b) {                          \
    return Dual<decltype(a.lo op b.lo)>{a.lo op b.lo, a.hi op b.hi};                                 \
  }                                                                                                  \
  template <class B, class S>                                                                        \
    requires std::is_arithmetic_v<S>                                                                 \
  CLOUDS_WIDE_INLINE auto operator op(const Dual<B>& a, S s) {                                       \
    return Dual<decltype(a.lo op s)>{a.lo op s, a.hi op s};                                          \
  }                                                                                                  \
  template <class B, class S>                                                                        \
    requires std::is_arithmetic_v<S>                                                                 \
  CLOUDS_WIDE_INLINE auto operator op(S s, const Dual<B>& a) {                                       \
    return Dual<decltype(s op a.lo)>{s op a.lo, s op a.hi};                                          \
  }
CLOUDS_DUAL_BINARY(+)
CLOUDS_DUAL_BINARY(-)
CLOUDS_DUAL_BINARY(*)
CLOUDS_DUAL_BINARY(/)
CLOUDS_DUAL_BINARY(&)
CLOUDS_DUAL_BINARY(|)
CLOUDS_DUAL_BINARY(^)
CLOUDS_DUAL_BINARY(<)
CLOUDS_DUAL_BINARY(<=)
CLOUDS_DUAL_BINARY(>)
CLOUDS_DUAL_BINARY(>=)
CLOUDS_DUAL_BINARY(==)
CLOUDS_DUAL_BINARY(!=)
#undef CLOUDS_DUAL_BINARY

template <class B>
CLOUDS_WIDE_INLINE Dual<B> operator<<(const Dual<B>& a, int32_t s) { return {a.lo << s, a.hi << s}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> operator>>(const Dual<B>& a, int32_t s) { return {a.lo >> s, a.hi >> s}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> operator-(const Dual<B>& a) { return {-a.lo, -a.hi}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> operator~(const Dual<B>& a) { return {~a.lo, ~a.hi}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> operator!(const Dual<B>& a) { return {!a.lo, !a.hi}; }

// ---- masks -----------------------------------------------------------------------------------------
template <class B>
CLOUDS_WIDE_INLINE bool any(const Dual<B>& m) { return any(m.lo | m.hi); }
template <class B>
CLOUDS_WIDE_INLINE bool all(const Dual<B>& m) { return all(m.lo & m.hi); }
template <class B>
CLOUDS_WIDE_INLINE bool none(const Dual<B>& m) { return none(m.lo | m.hi); }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> andNot(const Dual<B>& a, const Dual<B>& b) { return {andNot(a.lo, b.lo), andNot(a.hi, b.hi)}; }
template <class B>
CLOUDS_WIDE_INLINE uint32_t laneBits(const Dual<B>& m) { return laneBits(m.lo) | laneBits(m.hi) << B::size; }

// ---- element-wise functions --------------------------------------------------------------------------
template <class MB, class B>
CLOUDS_WIDE_INLINE Dual<B> select(const Dual<MB>& m, const Dual<B>& a, const Dual<B>& b) {
  return {select(m.lo, a.lo, b.lo), select(m.hi, a.hi, b.hi)};
}
#define CLOUDS_DUAL_UNARY(fn)                                         \
  template <class B>                                                  \
  CLOUDS_WIDE_INLINE auto fn(const Dual<B>& x) {                      \
    return Dual<decltype(fn(x.lo))>{fn(x.lo), fn(x.hi)};              \
  }
CLOUDS_DUAL_UNARY(floorL)
CLOUDS_DUAL_UNARY(sqrtL)
CLOUDS_DUAL_UNARY(absL)
CLOUDS_DUAL_UNARY(isNaN)
CLOUDS_DUAL_UNARY(toInt)
CLOUDS_DUAL_UNARY(toFloat)
CLOUDS_DUAL_UNARY(saturate)
CLOUDS_DUAL_UNARY(pow2i)
CLOUDS_DUAL_UNARY(pow2iNormal)
#undef CLOUDS_DUAL_UNARY

template <class B>
CLOUDS_WIDE_INLINE Dual<B> minI(const Dual<B>& a, const Dual<B>& b) { return {minI(a.lo, b.lo), minI(a.hi, b.hi)}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> maxL(const Dual<B>& x, float c) { return {maxL(x.lo, c), maxL(x.hi, c)}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> minL(const Dual<B>& x, float c) { return {minL(x.lo, c), minL(x.hi, c)}; }
template <class B>
CLOUDS_WIDE_INLINE Dual<B> clampL(const Dual<B>& x, float lo, float hi) {
  return {clampL(x.lo, lo, hi), clampL(x.hi, lo, hi)};
}
template <class B>
CLOUDS_WIDE_INLINE void frexpL(const Dual<B>& x, Dual<B>& m, Dual<B>& e) {
  frexpL(x.lo, m.lo, e.lo);
  frexpL(x.hi, m.hi, e.hi);
}

// ---- gathers of 8-bit texels ---------------------------------------------------------------------------
template <class B>
CLOUDS_WIDE_INLINE auto gatherU8(const uint8_t* texels, const Dual<B>& idx) {
  return Dual<decltype(gatherU8(texels, idx.lo))>{gatherU8(texels, idx.lo), gatherU8(texels, idx.hi)};
}
template <int C, class IB, class FB>
CLOUDS_WIDE_INLINE void gatherTexelU8(const uint8_t* texels, const Dual<IB>& idx, Dual<FB> (&out)[C]) {
  FB lo[C], hi[C];
  gatherTexelU8<C>(texels, idx.lo, lo);
  gatherTexelU8<C>(texels, idx.hi, hi);
  for (int c = 0; c < C; ++c) out[c] = {lo[c], hi[c]};
}
template <class IB, class FB>
CLOUDS_WIDE_INLINE void gatherQuadU8(const uint8_t* texels, const Dual<IB>& idx, Dual<FB>& a, Dual<FB>& b,
                                     Dual<FB>& c, Dual<FB>& d) {
  gatherQuadU8(texels, idx.lo, a.lo, b.lo, c.lo, d.lo);
  gatherQuadU8(texels, idx.hi, a.hi, b.hi, c.hi, d.hi);
}
template <class IB, class MB, class FB>
CLOUDS_WIDE_INLINE void gatherPairU8(const uint8_t* texels, const Dual<IB>& idx, const Dual<IB>& idxB,
                                     const Dual<MB>& wrapped, Dual<FB>& a, Dual<FB>& b) {
  gatherPairU8(texels, idx.lo, idxB.lo, wrapped.lo, a.lo, b.lo);
  gatherPairU8(texels, idx.hi, idxB.hi, wrapped.hi, a.hi, b.hi);
}

// ---- lanes and memory -------------------------------------------------------------------------------------
template <class B>
CLOUDS_WIDE_INLINE void storeLanes(const Dual<B>& v, float* p) {
  storeLanes(v.lo, p);
  storeLanes(v.hi, p + B::size);
}
template <class MB, class B>
CLOUDS_WIDE_INLINE int compressStore(float* dst, const Dual<MB>& m, const Dual<B>& v) {
  const int n = compressStore(dst, m.lo, v.lo);
  return n + compressStore(dst + n, m.hi, v.hi);
}
template <class B, class Fn>
CLOUDS_WIDE_INLINE Dual<B> mapLanes(const Dual<B>& x, Fn&& fn) {
  return {mapLanes(x.lo, fn), mapLanes(x.hi, fn)};
}

CLOUDS_KERNEL_END
