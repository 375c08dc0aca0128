// SPMD lane types for the shader kernels (STYLE.md 3-4).
//
// Every kernel is a template over a lane description L with
//   L::F  varying float, L::I varying int32, L::M varying mask, L::width lanes.
// The free functions below are the whole vocabulary a kernel may use on varying values;
// ScalarLanes (width 1) is the readable reference, wider lane types supply the same
// functions over SIMD registers, so the same source compiles to both.
#pragma once
#include "kernel/config.h"
#include <cmath>
#include <cstdint>
#include <cstring>

CLOUDS_KERNEL_BEGIN

/// Width-1 lanes: plain float/int/bool. The scalar reference renderer.
struct ScalarLanes {
  static constexpr int width = 1;
  using F = float;
  using I = int32_t;
  using M = bool;
};

// ---- masks -------------------------------------------------------------------------
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }
inline bool none(bool m) { return !m; }
inline bool andNot(bool a, bool b) { return a && !b; }  ///< a & ~b
/// The mask as bits, lane k in bit k.
inline uint32_t laneBits(bool m) { return m ? 1u : 0u; }

// ---- selection: masked assignment ---------------------------------------------------
inline float select(bool m, float a, float b) { return m ? a : b; }
inline int32_t select(bool m, int32_t a, int32_t b) { return m ? a : b; }

// ---- float basics ---------------------------------------------------------------------
inline float floorL(float x) { return std::floor(x); }
inline float sqrtL(float x) { return std::sqrt(x); }
inline float absL(float x) { return std::fabs(x); }
inline bool isNaN(float x) { return x != x; }
/// Float to int32 of an integer-valued float already clamped to a safe range.
inline int32_t toInt(float x) { return int32_t(x); }
inline float toFloat(int32_t i) { return float(i); }
inline int32_t minI(int32_t a, int32_t b) { return a < b ? a : b; }

// ---- gathers ----------------------------------------------------------------------------
/// texels[idx] converted to float.
inline float gatherU8(const uint8_t* texels, int32_t idx) { return float(texels[idx]); }
/// The C interleaved channels of the texel at byte offset idx (C <= 4).
template <int C>
inline void gatherTexelU8(const uint8_t* texels, int32_t idx, float (&out)[C]) {
  for (int c = 0; c < C; ++c) out[c] = float(texels[idx + c]);
}
/// Two texels of a row: a = texels[idx], b = texels[idxB], where idxB == idx + 1 except on
/// the lanes of `wrapped` (the pair straddles the wrap). SIMD builds fetch both with one
/// 32-bit gather; the values are the same.
inline void gatherPairU8(const uint8_t* texels, int32_t idx, int32_t idxB, bool /*wrapped*/, float& a, float& b) {
  a = float(texels[idx]);
  b = float(texels[idxB]);
}

/// A 2x2 quad of a volume level's pair rows: the four bytes at idx (one 32-bit gather in SIMD
/// builds), in memory order.
inline void gatherQuadU8(const uint8_t* texels, int32_t idx, float& a, float& b, float& c, float& d) {
  a = float(texels[idx]);
  b = float(texels[idx + 1]);
  c = float(texels[idx + 2]);
  d = float(texels[idx + 3]);
}

// ---- moving lanes to and from memory ---------------------------------------------------
template <class L>
inline typename L::F loadLanes(const float* p);
template <>
inline float loadLanes<ScalarLanes>(const float* p) { return *p; }
inline void storeLanes(float v, float* p) { *p = v; }

/// Compress store: the lanes of m of v, lowest first, to dst[0, count); returns the count.
/// dst must have room for a whole L::width (wide builds may store every lane).
inline int compressStore(float* dst, bool m, float v) {
  dst[0] = v;
  return m ? 1 : 0;
}

/// fn applied lane by lane.
template <class Fn>
inline float mapLanes(float x, Fn&& fn) { return fn(x); }

CLOUDS_KERNEL_END
