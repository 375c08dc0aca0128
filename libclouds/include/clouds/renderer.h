// libclouds: rendering a cloud plate.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "clouds/image_io.h"
#include "clouds/scene.h"
#include "clouds/textures.h"

namespace clouds {

/// Instruction set of the render kernels. Every choice gives the same bits (SIMD lanes do
/// exactly the scalar reference's float32 operations); Auto picks the widest the CPU runs.
enum class Isa { Auto, Scalar, Sse4, Avx2, Avx512 };
/// Whether this CPU can run the kernels of an ISA.
bool isaSupported(Isa isa);
/// Auto resolved to the widest supported ISA; others unchanged.
Isa resolveIsa(Isa isa);
/// "auto", "scalar", "sse4", "avx2", "avx512".
const char* isaName(Isa isa);
/// Parse an ISA name; throws clouds::Error on an unknown one.
Isa parseIsa(const std::string& name);

/// A small, deliberate change of what the shader samples, for measuring where the reference
/// is fragile (cloudcheck's ensemble, docs/CLOUDCHECK.md): a GPU port's texture filtering
/// (fixed-point weights) and fast exp/pow move the sampled values by about this much, and
/// at a pixel where the march takes a discontinuous decision that is enough to flip it.
/// Each field shifts one uniform (SHADER.md 1.1), so the plate stays a pure function of its
/// inputs and the exact skips are planned from the shifted uniforms. All zero: the reference.
struct RenderPerturbation {
  /// Added to every weather coverage sample, low and high layer (W.r = saturate(r + weather
  /// - Coverage)): Coverage and CoverageHigh are lowered by it.
  float weather = 0.f;
  /// Added to every shape-term sample S: remap(S + shape, lo, hi) = remap(S, lo - shape, hi -
  /// shape), so LowFreqMin and LowFreqMax are lowered by it.
  float shape = 0.f;
  /// Relative change of the detail erosion: HighFreqModifier is scaled by 1 + detail (the
  /// erosion threshold n * HighFreqModifier moves as an error of the detail sample moves it).
  float detail = 0.f;
  /// Metres added to the camera position (the rays' origin; their directions stay).
  float position[3] = {0.f, 0.f, 0.f};

  /// Every field zero: a render with it is the reference.
  bool isZero() const {
    return weather == 0.f && shape == 0.f && detail == 0.f && position[0] == 0.f && position[1] == 0.f &&
           position[2] == 0.f;
  }
};

/// How a plate's pixels map to directions. Pinhole is the scene's camera (SHADER.md 3); the
/// two sky-dome layouts follow OpenEXR's environment-map conventions (ImfEnvmap.h, the
/// `envmap` header attribute the plate's EXR then carries), +Y up, around the camera:
/// LatLong is 2N x N, pixel (0, 0) at latitude +pi/2 and longitude +pi; CubeMap is N x 6N,
/// the faces +X, -X, +Y, -Y, +Z, -Z from top to bottom. The envmap's right-handed frame is
/// the scene's left-handed Unity frame with x negated (as Unity's own FBX export converts),
/// so the map reads as the scene's camera sees it: its centre column (longitude 0) looks
/// along the scene's +z, the scene's +x lies to the right of it. docs/QUERY.md has the formulas.
enum class Projection { Pinhole, LatLong, CubeMap };
/// "pinhole", "latlong", "cubemap".
const char* projectionName(Projection p);
/// Parse a projection name; throws clouds::Error on an unknown one.
Projection parseProjection(const std::string& name);
/// The world direction (unit, scene frame) of an environment map's pixel position (x, y) in
/// OpenEXR's convention (pixel centres at integers, (0, 0) the top left) for a map of
/// width x height (LatLong or CubeMap). In double, rounded once to float.
Float3 envmapDirection(Projection p, int width, int height, double x, double y);
/// The directions the renderer marches for every cloud-image pixel of `scene` under
/// `projection` (3 floats per pixel, row-major, row 0 = top, over the
/// (width / downsample) x (height / downsample) cloud image): each pixel's centre mapped to
/// the full plate's pixel position it covers. Pinhole: the camera's own rays. Throws
/// clouds::Error where the plate's size does not fit the layout (2:1, 1:6).
std::vector<float> projectionRays(const Scene& scene, Projection projection);

struct RenderOptions {
  Isa isa = Isa::Auto;    ///< kernel instruction set (the result does not depend on it)
  int threads = 0;        ///< 0: all cores (the result does not depend on it)
  int tileSize = 16;      ///< cloud-image pixels per tile side (the result does not depend on it)
  ProgressFn progress;    ///< fraction of the cloud image done
  /// Run the tile kernel compiled with the original shader's switches fixed (hashed cone
  /// vectors, slow lighting, debug paths, ... compiled out) when the scene's switches are
  /// those; false: always the general kernel. The result does not depend on it.
  bool fixedSwitches = true;
  /// Zero (the default): the exact reference, the same bits as a render without it.
  RenderPerturbation perturbation;
  /// Render only this box of plate pixels, [x0, x1) x [y0, y1) (row 0 = top); an empty box is
  /// the whole plate. Every pixel of it, AOVs included, has the bits it has in the whole plate:
  /// the tiles of the cloud image that the box's upscale reads are rendered, the others not.
  struct PixelBox {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
  } crop;
  /// Called as rows [y0, y1) of the plate (row 0 = top) are final in every layer, so that a
  /// writer can compress and write them while the rest renders: from any thread, each row
  /// once, before renderPlate returns; the plate's size and buffers are set before the first
  /// call. A plate without a terrain or crop reports its bands as they are upscaled, in about
  /// row order (its tiles are then rendered in rows, top first; the order changes no bit);
  /// a terrain plate or a crop reports all its rows once, at the end.
  std::function<void(int y0, int y1)> rowsDone;
  /// The mapping of pixels to directions (Pinhole: the scene's camera). A sky dome (LatLong,
  /// CubeMap) needs a plate of its layout's shape and a scene without a terrain.
  Projection projection = Projection::Pinhole;
  /// Caller-supplied rays, overriding the projection: a unit direction (scene frame) per
  /// cloud-image pixel, 3 floats each, row-major, row 0 = top (projectionRays' layout), all
  /// from the scene's camera. The jitter, frames and upscale are the plate's as ever. Empty:
  /// the projection's rays. Read while the render runs; the caller keeps it alive.
  std::span<const float> rays;
};

/// Where a render's wall time went, in seconds (0 for a stage that did not run).
struct RenderTimings {
  double setup = 0;           ///< uniforms, the kernels' texture layouts, the march plan (serial)
  double terrainBuild = 0;    ///< heightfield (file or procedural) and its Embree BVH
  /// The plate's terrain (heights and BVH) was the one its previous render built (PlateCache):
  /// terrainBuild is then only the check.
  bool terrainReused = false;
  double cloudShadowMap = 0;  ///< the terrain's cloud-shadow map
  double clouds = 0;          ///< the cloud image's tiles (with a terrain, their depth rays included)
  /// Of `clouds`, the tile loop alone (the rest waits for the plate's buffers). The tiles'
  /// threads also upscale each band of rows to the plate's resolution as soon as its tiles
  /// are done, so most of the upscale is inside this.
  double tiles = 0;
  double upscale = 0;         ///< the bands left to upscale after the tile loop (the last tile rows')
  double afterUpscale = 0;    ///< the cloud image's release
  double terrainCompose = 0;  ///< full-resolution terrain rays, ground shading, beauty/depth/shadow images
  /// Seconds spent inside Embree's ray queries (depth, primary and shadow rays), summed over
  /// threads: their CPU seconds while every thread has a core of its own (clock time inside
  /// the calls, so a machine shared with other work overstates it).
  double traceCpu = 0;
  int64_t rays = 0;  ///< rays those queries traced
};

namespace detail {
struct CachedTerrain;
}

/// What a Plate keeps from one render for the next render into it: the scene's terrain (its
/// heights and Embree BVH, about 35 MiB for the default procedural terrain), which depends only
/// on the scene's `terrain` object and its heightmap file, not on the camera, sun or clouds. A
/// sequence of plates over one terrain so builds it once; a scene with another terrain (or a
/// changed heightmap file) builds anew, one without a terrain releases it. The bits do not
/// depend on it. Opaque; a copy of a Plate starts with an empty cache.
class PlateCache {
 public:
  PlateCache() = default;
  PlateCache(const PlateCache&) noexcept {}
  PlateCache& operator=(const PlateCache&) noexcept {
    terrain.reset();
    return *this;
  }
  PlateCache(PlateCache&&) noexcept = default;
  PlateCache& operator=(PlateCache&&) noexcept = default;
  /// Release what it holds.
  void clear() { terrain.reset(); }
  bool holdsTerrain() const { return terrain != nullptr; }

  std::shared_ptr<detail::CachedTerrain> terrain;  ///< (the renderer's)
};

/// A rendered plate at the scene's full resolution; every array is row-major, row 0 = TOP.
/// With a terrain, rgba is the cloud plate held out by the terrain and `beauty` the composite.
struct Plate {
  int width = 0, height = 0;
  /// The frame this plate is a part of: its pixels are [x0, x0 + width) x [y0, y0 + height) of
  /// a displayWidth x displayHeight frame (RenderOptions::crop; the whole frame otherwise).
  int x0 = 0, y0 = 0;
  int displayWidth = 0, displayHeight = 0;
  std::vector<float> rgba;           ///< premultiplied RGBA as the shader computes it
  std::vector<float> volumeAlpha;    ///< alpha of the volumetric layer alone
  std::vector<float> cloudDistance;  ///< metres to the first cloud sample (100*far_plane if none)
  std::vector<float> samples;        ///< density evaluations per pixel (march + light), frame mean
  // With a terrain only (empty otherwise):
  std::vector<float> beauty;         ///< RGBA: terrain (or the background) with the clouds over it
  std::vector<float> depth;          ///< metres to the terrain (100*far_plane where the ray sees sky)
  std::vector<float> cloudShadow;    ///< sun transmittance through the clouds at the ground hit (1 elsewhere)
  double renderSeconds = 0;
  double densitySamples = 0;         ///< total density evaluations of the render
  std::string kernel;                ///< the tile kernel that ran, e.g. "avx512, original switches"
  Projection projection = Projection::Pinhole;  ///< RenderOptions::projection (the EXR's envmap attribute)
  RenderTimings timings;
  PlateCache cache;                  ///< for the next render into this plate
};

/// Render the scene's cloud plate (SHADER.md sections 3-7) with the given textures. The
/// plate's cache is empty (the terrain is released before it returns).
Plate renderPlate(const Scene& scene, const TextureSet& textures, const RenderOptions& options = {});

/// The same, into `plate`, reusing its buffers: a sequence of plates (an animation, a run of
/// GPU frames to check) rendered into one Plate allocates and first-touches its ~58 MiB of
/// 1080p layers once rather than per plate, and builds the terrain once while the scene's
/// terrain stays the same (PlateCache). Every field but the cache is overwritten and the bits
/// are those of a fresh plate; the layers a scene does not produce (the terrain's, without a
/// terrain) are emptied. If it throws, the plate's contents are unspecified.
void renderPlate(const Scene& scene, const TextureSet& textures, Plate& plate, const RenderOptions& options = {});

/// The plate composited over the scene's background (with a terrain: the beauty image),
/// 8-bit as-is ("Gamma" space), row 0 = bottom like every Image8.
Image8 compositePreview(const Scene& scene, const Plate& plate);

/// The layers of a plate's EXR. The three terrain layers exist in a plate with a terrain
/// only; selected without one, they are left out.
struct PlateLayers {
  bool rgba = true;           ///< R,G,B,A FLOAT: the cloud plate, the reference a GPU port is checked against
  bool transmittance = true;  ///< transmittance.Y HALF: 1 - alpha of the volumetric layer (a matte)
  bool cloudDistance = true;  ///< cloud_distance.Z FLOAT: metres to the first cloud sample
  /// samples.Y: density evaluations per pixel (a cost heat map, not an image to composite):
  /// UINT, the count, for one frame; FLOAT, the mean over the frames, for several.
  bool samples = false;
  bool beauty = true;         ///< beauty.R,G,B,A FLOAT: terrain, sky and clouds
  bool depth = true;          ///< depth.Z FLOAT: metres to the terrain
  bool cloudShadow = true;    ///< cloud_shadow.Y HALF: sun transmittance at the ground (a matte)

  /// Every layer.
  static PlateLayers all();
  /// No layer (the list a selection starts from).
  static PlateLayers none();
};
/// Parse a comma-separated list of layer names: rgba, transmittance, cloud_distance, samples,
/// beauty, depth, cloud_shadow, or `all`, `default` (PlateLayers{}: what a compositor takes,
/// every layer but samples), `none` (alone: the main RGBA only, no AOV). Names add up.
/// Throws clouds::Error naming the valid names on an unknown or empty one.
PlateLayers parsePlateLayers(const std::string& list);

/// How writePlateExr encodes the file; the pixels do not depend on `threads`.
struct PlateExrOptions {
  /// Lossless by default, since the main RGBA is a reference plate; B44 and DWAA are lossy
  /// (exrCompressionIsLossless; DWAA rounds the FLOAT R, G, B to half and quantises them).
  /// RLE by measurement (bench_io, 2 cores): the default 1080p plate in 0.15 s and 24.1 MB,
  /// against 0.38-0.40 s and 15.3-16.5 MB for ZIP, ZIPS and PIZ, which take longer than
  /// its render; 0.05 s but 45.6 MB uncompressed. PIZ is the smallest lossless choice on
  /// detailed plates (seed-asset scene: 25.4 MB against RLE's 36.8 MB, in 0.43 s).
  ExrCompression compression = ExrCompression::Rle;
  PlateLayers layers;
  int threads = 0;  ///< threads compressing the file; 0: one per core
};

/// Write the plate as a layered OpenEXR: by default RGBA (the cloud plate), transmittance.Y,
/// cloud_distance.Z, and with a terrain beauty.RGBA, depth.Z, cloud_shadow.Y (`options`
/// choose the layers, samples.Y among them, and the compression); the scene (JSON), render
/// time and sample count in the header (the DOUBLE attributes libclouds:render_seconds and
/// libclouds:density_samples). Atomic: a failure leaves no file; an unwritable
/// path throws clouds::Error naming it.
void writePlateExr(const std::filesystem::path& path, const Scene& scene, const Plate& plate,
                   const PlateExrOptions& options = {});
/// The same, releasing the plate's buffers once written.
void writePlateExr(const std::filesystem::path& path, const Scene& scene, Plate&& plate,
                   const PlateExrOptions& options = {});

/// renderPlate into `plate`, writing the EXR that writePlateExr would write of it while it
/// renders: each band of rows is compressed and written as soon as it is final, so that the
/// write overlaps the render rather than following it (a plate with a terrain, or a crop, is
/// written after its render). A bad path or layer list fails before the render; a failed
/// render or write leaves no file. The plate keeps its buffers (for a preview, or the next
/// frame of a sequence).
void renderPlateExr(const std::filesystem::path& path, const Scene& scene, const TextureSet& textures, Plate& plate,
                    const RenderOptions& options = {}, const PlateExrOptions& exrOptions = {});

}  // namespace clouds
