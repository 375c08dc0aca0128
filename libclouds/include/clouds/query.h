// libclouds: queries of the cloud field at points and along rays, for offline tools.
//
// A CloudQuery is made once from a scene and its textures (create) and then asked any
// number of batched questions (query), from any number of threads at once: it holds the
// kernels' uniforms, texture layouts and march plan, and a call allocates nothing. Every
// batch is structure of arrays (one span per coordinate, any count), so that an array
// library's columns (numpy, Eigen) are passed without copies; results are written into the
// caller's spans. The same SIMD kernels as the renderer's answer, lanes of 1 to 32 rays or
// points: the result of one element is a pure function of that element, whatever the ISA,
// the thread count or how the caller splits its batches (the tail of a batch runs in
// padded lanes). docs/QUERY.md says what each query returns, in which unit, and where it
// agrees bit for bit with the plate.
#pragma once
#include <cstddef>
#include <memory>
#include <span>

#include "clouds/error.h"
#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/textures.h"

namespace clouds {

/// Points in world metres (Unity's left-handed frame, y up: SCENE.md).
struct QueryPoints {
  std::span<const float> x, y, z;
};

/// Segments from (x0, y0, z0) to (x1, y1, z1), world metres.
struct QuerySegments {
  std::span<const float> x0, y0, z0, x1, y1, z1;
};

/// Rays from one origin (the scene's camera unless set): the shader marches every ray of a
/// frame from one point, and decides once per frame whether that point lies below, inside
/// or above the layer (SHADER.md 3).
struct QueryRays {
  std::span<const float> dx, dy, dz;  ///< unit directions (as the plate's, rounded to float)
  /// The march start's jitter j in [-1, 1] per ray and frame, frame-major (frames x count
  /// values; CloudQuery::cameraRays gives the plate's); empty: no jitter (j = 0).
  std::span<const float> jitter;
  int frames = 1;  ///< jittered frames averaged per ray (the plate's clouds.frames)
  /// Metres to the first opaque surface per ray (the terrain's depth); empty: the sky,
  /// 100 x far_plane.
  std::span<const float> depth;
  const float* origin = nullptr;  ///< 3 floats; null: the scene's camera position
};

/// What CloudQuery::density evaluates.
enum class DensityDetail {
  Full,  ///< the march's sample: the shape eroded by the detail noise (the shader's density(..., true))
  Base,  ///< without the detail erosion (density(..., false), the light cone's far sample)
};

/// The weather there (SHADER.md 4, sampleWeather); an empty span is not written.
struct WeatherOutput {
  std::span<float> coverage;        ///< saturate(weather.r - Coverage): what the density is scaled by
  std::span<float> type;            ///< weather.g, the cloud type (0 stratus .. 1 cumulonimbus)
  std::span<float> precipitation;   ///< weather.b
  std::span<float> heightFraction;  ///< saturate((|p - planet centre| - (R + start)) / thickness)
};

/// How CloudQuery::transmittance integrates a segment.
enum class SegmentRule {
  /// The primary march's own rules over the segment, as the plate marches a camera ray: its
  /// step count lerp(steps, steps / 2, dir.y), the scene's integration mode, big steps,
  /// early termination and coverage test. Transmittance 1 - alpha of the march's alpha.
  March,
  /// The convergent integration: `steps` midpoint samples of the convergent mode's
  /// extinction sigma = density x 64 / cloud_thickness per metre; it converges as steps grow.
  Converged,
};

/// Along-segment results; an empty span is not written.
struct SegmentOutput {
  std::span<float> transmittance;  ///< fraction of light that passes, in [0, 1]
  /// Dimensionless: Converged, the integral of sigma; March, -ln(transmittance).
  std::span<float> opticalDepth;
  std::span<float> samples;        ///< density evaluations spent
};

/// A ray's radiance; an empty span is not written.
struct RadianceOutput {
  std::span<float> rgba;           ///< 4 per ray, premultiplied RGBA as the plate's main layer holds it
  std::span<float> volumeAlpha;    ///< alpha of the volumetric layer alone (1 - the plate's transmittance AOV)
  std::span<float> cloudDistance;  ///< metres to the first sample with density > 0 (100 x far_plane: none)
  std::span<float> samples;        ///< density evaluations (march and light cones), frame mean
};

struct QueryOptions {
  Isa isa = Isa::Auto;  ///< kernel instruction set (results do not depend on it)
};

/// A prepared query object over one scene and texture set (both copied or shared in; the
/// textures are kept alive). Immutable once made: every method is const and thread-safe.
/// Each method checks its arguments and throws clouds::Error naming the argument (a span
/// of the wrong size, a non-finite coordinate with its index) before writing anything.
/// Batches run on the calling thread; large ones are split over the caller's oneTBB arena
/// (a tbb::task_arena bounds it), which changes no bit.
class CloudQuery {
 public:
  /// Validates the scene (clouds::Error names the key) and prepares the kernels' views.
  CloudQuery(const Scene& scene, std::shared_ptr<const TextureSet> textures, const QueryOptions& options = {});
  ~CloudQuery();
  CloudQuery(const CloudQuery&) = delete;
  CloudQuery& operator=(const CloudQuery&) = delete;

  const Scene& scene() const;
  /// The kernel that answers, e.g. "avx512".
  const char* isa() const;

  /// The shader's density at each point (dimensionless, >= 0; the march's sample is its
  /// saturate, the same value where cloud_sample_multiplier <= 1), at mip level 0.
  void density(const QueryPoints& p, std::span<float> out, DensityDetail detail = DensityDetail::Full) const;

  /// The weather map's values at each point (and the height fraction there).
  void weather(const QueryPoints& p, const WeatherOutput& out) const;

  /// Transmittance and optical depth of each segment; `steps` is the Converged rule's
  /// sample count (1..1,000,000; ignored by March, which takes the scene's).
  void transmittance(const QuerySegments& s, const SegmentOutput& out, SegmentRule rule = SegmentRule::Converged,
                     int steps = 256) const;

  /// The sun's transmittance through the cloud layer from each point, exactly as the
  /// terrain pass's cloud-shadow map computes it for a ground texel there (1 where the sun
  /// is below the horizon, the density is 0, or the layer is not above along the sun ray).
  void sunTransmittance(const QueryPoints& p, std::span<float> out) const;

  /// The radiance of each ray: what the cloud image's pixel holds for that ray (with
  /// downsample 1 the plate's pixel, every layer), for the same direction, jitter and depth.
  void radiance(const QueryRays& rays, const RadianceOutput& out) const;

  /// The plate's own rays for cloud-image pixels (px[i], py[i]) (row 0 = top, in the
  /// (width / downsample) x (height / downsample) cloud image): the directions and the
  /// jitter of every frame (frames x count values, frame-major, `jitter` may be empty when
  /// the scene's jitter is off) that the renderer marches there.
  void cameraRays(std::span<const int> px, std::span<const int> py, std::span<float> dx, std::span<float> dy,
                  std::span<float> dz, std::span<float> jitter) const;
  /// The frames the plate averages per pixel (clouds.frames when temporal, else 1).
  int frames() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace clouds
