// The shader's switches as a kernel parameter: compile-time variants of the kernels.
//
// Every kernel that tests a switch takes a switch set S and asks it (`if (S::slowLighting(u))`).
// DynamicSwitches reads the uniforms, so one build serves every scene. OriginalSwitches fixes
// each switch, as a constant, at the original shader's default (the built-in scene's), so the
// compiler drops the code of every feature it leaves off: hashed cone vectors, the slow light
// march, the debug paths, the plain float shell quadratic, convergent integration, the light
// cutoff, white or no jitter. The tile kernel is built in both variants for every ISA and the
// renderer runs the fixed one whenever a plate's switches match it (render/isa.cpp); the two
// give the same bits on such a plate (tests/render/isa_test.cpp).
#pragma once
#include "kernel/config.h"
#include "kernel/types.h"

// (in the ISA build's namespace like every kernel function: an out-of-line copy compiled
// with AVX-512 flags must never serve the scalar build)
CLOUDS_KERNEL_BEGIN

/// The switches as the uniforms set them (any scene).
struct DynamicSwitches {
  static bool allowInClouds(const ShaderUniforms& u) { return u.allowInClouds != 0; }
  static bool randomUnitSphere(const ShaderUniforms& u) { return u.randomUnitSphere != 0; }
  static bool slowLighting(const ShaderUniforms& u) { return u.slowLighting != 0; }
  static bool debugNoLowFreq(const ShaderUniforms& u) { return u.debugNoLowFreq != 0; }
  static bool debugNoHighFreq(const ShaderUniforms& u) { return u.debugNoHighFreq != 0; }
  static bool debugNoCurl(const ShaderUniforms& u) { return u.debugNoCurl != 0; }
  static bool gpuFloatIntersection(const ShaderUniforms& u) { return u.gpuFloatIntersection != 0; }
  static bool convergent(const ShaderUniforms& u) { return u.convergent != 0; }
  static bool bigSteps(const ShaderUniforms& u) { return u.bigSteps != 0; }
  static bool lightCutoff(const ShaderUniforms& u) { return u.lightCutoff > 0.f; }
  static int jitter(int mode) { return mode; }  ///< 0 off, 1 white, 2 blue (TileJob::jitter)
};

/// The original shader's switches, fixed: the camera may enter the layer, the five fixed
/// cone vectors, the 5 + 1 light samples, no debug path, the robust shell intersection,
/// the reference integration with big steps, no light cutoff, blue-noise jitter.
struct OriginalSwitches {
  static constexpr bool allowInClouds(const ShaderUniforms&) { return true; }
  static constexpr bool randomUnitSphere(const ShaderUniforms&) { return false; }
  static constexpr bool slowLighting(const ShaderUniforms&) { return false; }
  static constexpr bool debugNoLowFreq(const ShaderUniforms&) { return false; }
  static constexpr bool debugNoHighFreq(const ShaderUniforms&) { return false; }
  static constexpr bool debugNoCurl(const ShaderUniforms&) { return false; }
  static constexpr bool gpuFloatIntersection(const ShaderUniforms&) { return false; }
  static constexpr bool convergent(const ShaderUniforms&) { return false; }
  static constexpr bool bigSteps(const ShaderUniforms&) { return true; }
  static constexpr bool lightCutoff(const ShaderUniforms&) { return false; }
  static constexpr int jitter(int) { return 2; }

  /// Whether a plate with these uniforms and jitter mode may run this variant: every switch
  /// above equals what DynamicSwitches would read.
  static bool matches(const ShaderUniforms& u, int jitterMode) {
    return DynamicSwitches::allowInClouds(u) == allowInClouds(u) &&
           DynamicSwitches::randomUnitSphere(u) == randomUnitSphere(u) &&
           DynamicSwitches::slowLighting(u) == slowLighting(u) && DynamicSwitches::debugNoLowFreq(u) == debugNoLowFreq(u) &&
           DynamicSwitches::debugNoHighFreq(u) == debugNoHighFreq(u) && DynamicSwitches::debugNoCurl(u) == debugNoCurl(u) &&
           DynamicSwitches::gpuFloatIntersection(u) == gpuFloatIntersection(u) &&
           DynamicSwitches::convergent(u) == convergent(u) && DynamicSwitches::bigSteps(u) == bigSteps(u) &&
           DynamicSwitches::lightCutoff(u) == lightCutoff(u) && DynamicSwitches::jitter(jitterMode) == jitter(jitterMode);
  }
};

CLOUDS_KERNEL_END
