// Plain data shared by every instruction-set build of the kernels (STYLE.md 2).
//
// Only aggregates live here: no functions, so that the per-ISA copies of the kernels
// (compiled with different -m flags, each in its own inline namespace, see config.h)
// can share these types without any ODR hazard.
#pragma once
#include <cstdint>
#include <type_traits>

namespace clouds::kernel {

template <class T>
struct Vec2 {
  T x, y;
};
template <class T>
struct Vec3 {
  T x, y, z;
};
template <class T>
struct Vec4 {
  T x, y, z, w;
};

enum class Wrap : int32_t { Repeat, Mirror };

/// A 2D 8-bit texture as the kernels see it: row 0 = v = 0 (bottom). The texel buffer
/// has at least 3 readable bytes past its end (32-bit gathers of byte texels).
struct Texture2DView {
  const uint8_t* texels = nullptr;
  int32_t width = 0, height = 0;
  int32_t channels = 0;  ///< bytes per texel in this buffer (render/texture_views.cpp stores RGB as 4)
  Wrap wrap = Wrap::Repeat;
  int32_t rowShift = -1;  ///< log2(width) where width is a power of two (the row offset is a shift), else -1
};

/// One level of a cubic single-channel 8-bit volume T(x, y, z), n = size texels per axis, as
/// rows of n + 1 byte pairs: row r = z n + y holds, for x = 0..n, the pair T(x, y, z),
/// T(x, y + 1, z) (x and y + 1 taken modulo n). The 32-bit word at pair x of row r is then the
/// 2x2 quad T(x..x+1, y..y+1, z) of the trilinear footprint for every x and y, the repeat wrap
/// included: a trilinear sample is two 32-bit fetches (z and z + 1), no wrap test. Built by
/// render/texture_views.cpp; the buffer has 3 readable bytes past its end.
struct VolumeLevelView {
  const uint8_t* texels = nullptr;
  int32_t size = 0;   ///< texels per axis
  int32_t shift = 0;  ///< log2(size)
};
/// A full mip chain; level 0 is the finest.
struct VolumeView {
  static constexpr int kMaxLevels = 16;
  VolumeLevelView levels[kMaxLevels];
  int32_t levelCount = 0;
};

/// The six textures of the shader (SHADER.md section 2 table).
struct ShaderTextures {
  VolumeView shape;         ///< packed base shape, repeat, mip chain
  VolumeView detail;        ///< packed detail, repeat, mip chain
  Texture2DView weather;    ///< r coverage, g type, b precipitation; mirror
  Texture2DView curl;       ///< rgb = curl*0.5+0.5; repeat
  Texture2DView blueNoise;  ///< r; repeat
  Texture2DView alto;       ///< r; repeat
};

/// The values the shader receives (SHADER.md 1.1-1.5), a plain constant buffer a GPU port
/// can fill the same way.
struct ShaderUniforms {
  // geometry
  Vec3<float> cameraPos;
  Vec3<float> zeroPoint;
  Vec3<float> planetCenter;
  float sphereSize;  ///< planet radius
  float cloudHeightMin, cloudHeightMax;
  float thickness;
  float farPlane;
  // noise
  float scale, detailScale, curlDistortScale, curlDistortAmount, weatherScale;
  float lowFreqMin, lowFreqMax, highFreqModifier;
  float coverage;  ///< 1 - coverage
  float coverageHigh, coverageHighScale, highCloudsScale;
  float sampleMultiplier;
  Vec4<float> gradientLow, gradientMed, gradientHigh;
  // wind
  Vec3<float> windDirection, windOffset;
  Vec2<float> coverageWindOffset, highCloudsWindOffset;
  // light
  Vec3<float> sunDir, sunColor;
  Vec3<float> cloudBaseColor, cloudTopColor;
  float ambientLightFactor, sunLightFactor;
  float gForward, gBackward;
  float lightStepLength, lightConeRadius;
  float density;
  // march
  float steps;
  int32_t allowInClouds, randomUnitSphere, slowLighting;
  int32_t debugNoLowFreq, debugNoHighFreq, debugNoCurl;
  int32_t gpuFloatIntersection;  ///< 1: the shader's plain float quadratic for the shells
  int32_t convergent;            ///< 1: step-size-independent integration (Integration::Convergent)
  float sigmaPerDensity;         ///< convergent: extinction per metre of a sample density of 1
  int32_t bigSteps;              ///< 1: stepLength 3 after more than 10 empty steps, with the back-up (the original)
  float earlyTermination;        ///< the march stops at alpha >= this (the original's 0.99)
  float lightCutoff;             ///< > 0: hits with 1 - alpha below it reuse the last direct light
};
static_assert(std::is_trivially_copyable_v<ShaderUniforms> && std::is_standard_layout_v<ShaderUniforms>,
              "ShaderUniforms must stay a plain constant buffer");
static_assert(sizeof(ShaderUniforms) % 4 == 0 && alignof(ShaderUniforms) == 4, "floats and ints only");

/// A conservative coarse grid of the weather map's coverage: each cell holds 1 where the
/// largest r byte m of its 2^shift x 2^shift texels and their 1-texel border (the bilinear
/// footprint) gives saturate(m / 255 - Coverage) <= 0.1, else 0; m bounds every bilinear
/// sample whose first texel lies in the cell, so a 1 proves the march step empty.
struct CoverageGridView {
  const uint8_t* cells = nullptr;  ///< null: no grid (padded like the textures)
  int32_t width = 0, height = 0, shift = 0;
  int32_t rowShift = 0;  ///< rows are 2^rowShift >= width cells apart (the offset is a shift)
};

/// The range of the density's shape term s = remap(shape * pow(1.2 - h, 0.1), LowFreqMin,
/// LowFreqMax, 0, 1) over every shape value a texture can hold, for the zero test of
/// cloudDensity (kernel/density.h): with the cloud-type gradient G, s * G is at most
/// `high` * G (G >= 0) or `low` * G (G < 0), and where that bound does not exceed the
/// coverage's height limit saturate(h / coverage) the density is exactly +0.
struct DensityBound {
  int32_t enabled = 0;  ///< 0: no zero test (the debug paths, LowFreqMax <= LowFreqMin)
  float low = 0.f, high = 0.f;
};

/// Work a whole plate can skip with output identical to not skipping, decided once per plate
/// (render/plan.cpp) from the uniforms and the textures.
struct MarchPlan {
  int32_t highLayer = 1;   ///< 0: the high 2D layer is empty everywhere (its coverage is 0)
  int32_t lightMarch = 1;  ///< 0: the sun factor is 0 and the lobes are finite, so direct light is exactly 0
  CoverageGridView coverageGrid;  ///< march steps it proves empty skip the weather sample
  DensityBound densityBound;      ///< density samples it proves 0 skip the shape and detail textures
};

}  // namespace clouds::kernel
