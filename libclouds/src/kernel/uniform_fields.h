// Every field of ShaderUniforms (kernel/types.h) once, in declaration order, with its GLSL
// type: the single list from which the GPU port's std140 block, its packing and
// `cloudrender --dump-uniforms` are made (gpu/port_uniforms.cpp), so that a port never holds
// a second copy of the constants or of their order.
//
// X(kind, name): kind is Float, Int, Vec2, Vec3 or Vec4 (of float).
#pragma once
#include "kernel/types.h"

#define CLOUDS_SHADER_UNIFORM_FIELDS(X)                                                              \
  X(Vec3, cameraPos) X(Vec3, zeroPoint) X(Vec3, planetCenter) X(Float, sphereSize)                  \
  X(Float, cloudHeightMin) X(Float, cloudHeightMax) X(Float, thickness) X(Float, farPlane)          \
  X(Float, scale) X(Float, detailScale) X(Float, curlDistortScale) X(Float, curlDistortAmount)      \
  X(Float, weatherScale) X(Float, lowFreqMin) X(Float, lowFreqMax) X(Float, highFreqModifier)       \
  X(Float, coverage) X(Float, coverageHigh) X(Float, coverageHighScale) X(Float, highCloudsScale)   \
  X(Float, sampleMultiplier) X(Vec4, gradientLow) X(Vec4, gradientMed) X(Vec4, gradientHigh)        \
  X(Vec3, windDirection) X(Vec3, windOffset) X(Vec2, coverageWindOffset)                            \
  X(Vec2, highCloudsWindOffset) X(Vec3, sunDir) X(Vec3, sunColor) X(Vec3, cloudBaseColor)           \
  X(Vec3, cloudTopColor) X(Float, ambientLightFactor) X(Float, sunLightFactor) X(Float, gForward)   \
  X(Float, gBackward) X(Float, lightStepLength) X(Float, lightConeRadius) X(Float, density)         \
  X(Float, steps) X(Int, allowInClouds) X(Int, randomUnitSphere) X(Int, slowLighting)               \
  X(Int, debugNoLowFreq) X(Int, debugNoHighFreq) X(Int, debugNoCurl) X(Int, gpuFloatIntersection)  \
  X(Int, convergent) X(Float, sigmaPerDensity) X(Int, bigSteps) X(Float, earlyTermination)          \
  X(Float, lightCutoff)

namespace clouds::kernel::uniform_fields {

// A field left out of the list (or a new member not added to it) changes the sum.
#define CLOUDS_UNIFORM_FIELD_SIZE(kind, name) +sizeof(ShaderUniforms::name)
inline constexpr size_t kListedBytes = 0 CLOUDS_SHADER_UNIFORM_FIELDS(CLOUDS_UNIFORM_FIELD_SIZE);
#undef CLOUDS_UNIFORM_FIELD_SIZE
static_assert(kListedBytes == sizeof(ShaderUniforms), "CLOUDS_SHADER_UNIFORM_FIELDS must list every ShaderUniforms member");

}  // namespace clouds::kernel::uniform_fields
