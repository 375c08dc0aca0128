// Build configuration of the kernels: the inline namespace of one instruction-set build.
//
// The kernel headers are compiled once per ISA (scalar/base, SSE4, AVX2, AVX-512) with
// different -m flags. Every function of theirs lives in an inline namespace named after
// the build, so the copies never collide at link time (Highway's HWY_NAMESPACE idea);
// a TU selects its build by defining CLOUDS_ISA_NAMESPACE before including any kernel header.
#pragma once

#ifndef CLOUDS_ISA_NAMESPACE
#define CLOUDS_ISA_NAMESPACE isa_base
#endif

// Forced inlining for the wide builds only (lanes_simd.h defines it before this header):
// there GCC would call sample2D and sampleWeather out of line and pass their channels through
// the stack, which costs the AVX-512 plate 1-1.5 % each; the scalar reference is 4 % faster
// with GCC's own choice. The small helpers (gpu_math.h, the lane vocabulary, the lighting
// terms, wrapIndex) are forced too: for pumped lanes (lanes_pumped.h), whose values are two
// or four registers, GCC's limits leave them out of line and the AVX2 plate 1.8x slower.
#ifndef CLOUDS_WIDE_INLINE
#define CLOUDS_WIDE_INLINE inline
#endif

#define CLOUDS_KERNEL_BEGIN namespace clouds::kernel { inline namespace CLOUDS_ISA_NAMESPACE {
#define CLOUDS_KERNEL_END } }
