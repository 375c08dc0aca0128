// One plate's tile work as plain data: what every ISA build of the tile kernel reads.
#pragma once
#include <cstdint>

#include "kernel/types.h"
#include "render/camera.h"

namespace clouds {

/// The most rays a tile kernel's packet holds (render/tile_kernel.h asserts its width).
inline constexpr int kMaxPacketRays = 32;

/// Depth of n <= kMaxPacketRays primary rays from the camera (directions as arrays), written
/// to depth[]: the distance to the first opaque surface, 100 * far_plane where there is none.
/// Lanes with needed[k] false may get any value (their march result does not depend on it).
using DepthFunction = void (*)(const void* context, int n, const float* dx, const float* dy, const float* dz,
                               const bool* needed, float* depth);

struct TileJob {
  const kernel::ShaderUniforms* uniforms;
  const kernel::ShaderTextures* textures;
  kernel::MarchPlan plan;
  CameraFrame camera;
  int32_t width, height;  ///< the cloud image (downsampled)
  int32_t frames;         ///< jittered frames averaged per pixel
  uint32_t seed;
  int32_t jitter;         ///< 0 off, 1 white, 2 blue
  /// null: the pinhole camera's rays; else a unit direction per cloud-image pixel, 3 floats
  /// each, row-major (RenderOptions::rays, a projection's)
  const float* rays;
  DepthFunction depth;    ///< null: every ray sees the sky (no terrain)
  const void* depthContext;
  // outputs, width*height pixels, row 0 = top
  float* rgba;
  float* volumeAlpha;
  float* cloudDistance;
  float* samples;
};

/// Renders pixels [x0, x1) x [y0, y1) of the cloud image.
using TileFunction = void (*)(const TileJob& job, int x0, int y0, int x1, int y1);

/// Sun rays through the cloud layer from n ground points (render/shadow_kernel.h): each
/// takes kSteps density samples at the midpoints of kSteps equal steps of its segment.
/// The arrays hold n rounded up to a multiple of 16 entries, 64-byte aligned.
struct ShadowJob {
  static constexpr int kSteps = 24;
  const kernel::ShaderUniforms* uniforms;
  const kernel::ShaderTextures* textures;
  int32_t n;
  const float *px, *py, *pz;  ///< the ground points
  const float *enter, *step;  ///< sun-ray parameter where the layer starts, and the step; step 0: no layer
  float* transmittance;       ///< out: exp(-density * optical depth), 1 where step is 0
};
using ShadowFunction = void (*)(const ShadowJob& job);

}  // namespace clouds
