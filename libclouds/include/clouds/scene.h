// libclouds: the scene description shared with GPU ports (spec/SCENE.md).
//
// Field names follow SHADER.md section 1 and SCENE.md exactly; every default is the
// original demo's. parseScene() reports unknown keys, wrong types and out-of-range values
// as clouds::Error naming the key path.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "clouds/terrain.h"

namespace clouds {

using Float3 = std::array<float, 3>;

enum class Jitter { Off, White, Blue };
/// How the cloud shells are hit: "robust" (accurate at any planet size, the default) or
/// "gpu-float" (the shader's plain float quadratic, for bit-parity with a GPU port using it).
enum class SphereIntersection { Robust, GpuFloat };
/// How a march step adds to the pixel: "reference" (the original: alpha = the sample's
/// density, so the result depends on the step count) or "convergent" (step-size-independent
/// Beer transmittance and energy-conserving in-step scattering; see docs/DECISIONS.md).
enum class Integration { Reference, Convergent };

/// Every user parameter of SHADER.md section 1 (the `clouds` object of a scene file).
/// Most march steps of the convergent integration (a libclouds extension: its references
/// converge as the steps grow, so they may take more than the original's 256).
constexpr int kMaxConvergentSteps = 4096;

struct CloudParams {
  int steps = 128;  ///< 1..256; up to kMaxConvergentSteps with Integration::Convergent (libclouds extension)
  bool adjust_density = true;
  bool allow_in_clouds = true;
  int downsample = 2;
  Jitter jitter = Jitter::Blue;
  bool temporal = true;
  int frames = 1;      ///< jittered frames averaged when temporal is true
  uint32_t seed = 0;   ///< jitter sequence
  float cloud_start_height = 1500.f;
  float cloud_thickness = 3500.f;
  float planet_radius = 400000.f;
  float scale = 0.3f;
  float detail_scale = 13.9f;
  float low_freq_min = 0.47f, low_freq_max = 0.8f;
  float high_freq_modifier = 0.4f;
  float curl_distort_scale = 2.9f;
  float curl_distort_amount = 231.f;
  float weather_scale = 0.1f;
  float coverage = 1.05f;
  float cloud_sample_multiplier = 1.0f;
  float coverage_high = 1.24f;
  float high_coverage_scale = 0.18f;
  float high_clouds_scale = 0.028f;
  Float3 cloud_base_color = {0.7794118f, 0.8646881f, 1.0f};
  Float3 cloud_top_color = {1.f, 1.f, 1.f};
  float ambient_light_factor = 0.3f;
  float sun_light_factor = 1.0f;
  Float3 high_sun_color = {1.f, 0.9882353f, 0.8235294f};
  Float3 low_sun_color = {1.f, 0.31034485f, 0.f};
  float hg_g_forward = 0.54f;
  float hg_g_backward = 0.5f;
  float light_step_length = 48.f;
  float light_cone_radius = 0.4f;
  bool random_unit_sphere = false;
  float density = 1.0f;
  bool slow_lighting = false;
  float global_multiplier = 1.0f;
  float wind_speed = 15.9f, wind_direction = -22.4f;
  float coverage_wind_speed = 25.f, coverage_wind_direction = 5.f;
  float high_clouds_wind_speed = 49.2f, high_clouds_wind_direction = 77.8f;
  /// Cloud-type height profiles (x, y, z, w) in [0,1] of the layer, SHADER.md 1.3.
  std::array<float, 4> gradient_low = {0.f, 4433.f / 65535.f, 7903.f / 65535.f, 18119.f / 65535.f};
  std::array<float, 4> gradient_med = {0.f, 5012.f / 65535.f, 25443.f / 65535.f, 38936.f / 65535.f};
  std::array<float, 4> gradient_high = {0.f, 4433.f / 65535.f, 57825.f / 65535.f, 1.f};
  bool debug_no_low_freq = false, debug_no_high_freq = false, debug_no_curl = false;
  SphereIntersection sphere_intersection = SphereIntersection::Robust;
  Integration integration = Integration::Reference;
  /// libclouds extension: the march's big steps (stepLength 3 after more than 10 empty steps,
  /// backing up on the first hit), as the original takes them. false: every step is one
  /// small step (no growth, no back-up).
  bool big_steps = true;
  /// libclouds extension: the march stops once the pixel's alpha reaches this value; the
  /// original's 0.99. 1 makes the stop exact (an alpha of 1 lets nothing more through).
  float early_termination = 0.99f;
  /// libclouds extension, an approximate skip (bench/ACCURACY.md measures it): a hit whose
  /// transmittance in front (1 - alpha so far) is below this marches no light cone and
  /// reuses the ray's last marched direct light (0 before the first); 0, the default, is
  /// the original (every hit marches its cone).
  float light_cutoff = 0.f;
};

struct CameraParams {
  Float3 position = {-0.063f, 3.69f, 0.2f};
  Float3 rotation_deg = {0.f, 77.9f, 0.f};  ///< Unity Euler: x pitch (+ looks down), y yaw, z roll
  float fov_deg = 60.f;                      ///< vertical
  float far_plane = 10000.f;
};

struct SunParams {
  float elevation_deg = 50.f;
  float azimuth_deg = -30.f;
};

/// Texture files; empty = the built-in baked default. Paths are resolved against the scene's folder.
struct TexturePaths {
  std::string shape, detail, weather, curl, blue_noise, alto;
};

struct WeatherParams {
  uint32_t seed = 1;
  std::optional<uint32_t> next_seed;
  float blend = 0.f;
};

/// What the preview and the beauty layer show behind the clouds (never the plate itself):
/// "sky" the analytic daylight sky with the sun's disc (docs/SKY.md), "gradient" the flat
/// zenith-to-horizon gradient of earlier versions, "none" transparent, a colour or an image.
enum class BackgroundKind { Sky, Gradient, None, Color, Image };
struct Background {
  BackgroundKind kind = BackgroundKind::Sky;
  Float3 color = {0.f, 0.f, 0.f};
  std::string image;
};

/// The atmosphere of the analytic sky (the `sky` object of a scene file, a libclouds
/// extension): the backdrop of background "sky", and the terrain's sky fill and fog colour
/// for every background but "gradient".
struct SkyParams {
  /// Preetham et al.'s turbidity, in [2, 10]: 2 a very clear sky (the demo's deep blue), 3
  /// clear, 6 light haze, 10 hazy.
  float turbidity = 2.f;
};

struct Scene {
  int width = 1920, height = 1080;
  CameraParams camera;
  SunParams sun;
  float time_s = 0.f;
  TexturePaths textures;
  WeatherParams weather;
  CloudParams clouds;
  Background background;
  SkyParams sky;
  std::optional<TerrainParams> terrain;  ///< none: no terrain, no ray-tracing device
  std::filesystem::path baseDir;  ///< folder relative texture paths are resolved against
};

/// The scene every key defaults to: the original demo's start view (SCENE.md).
Scene demoScene();
/// The built-in default plate of `cloudrender` with no scene file: the demo settings with
/// the camera tilted up 30 degrees at a sky of cumulus (weather seed 41, weather_scale 0.18),
/// 8 jittered frames averaged (the demo's converged look; docs/SCENE.md).
Scene defaultScene();
/// The most a scene's JSON text may hold: a scene is a few KiB nested 4 deep (terrain.procedural
/// and its values). Longer or deeper text is refused, naming the source, before it is parsed:
/// JSON values take up to ~20 times their text in memory, and nlohmann::json copies, compares
/// and prints them recursively, which a text nested thousands deep would run off the stack.
constexpr size_t kMaxSceneBytes = size_t(1) << 20;
constexpr int kMaxSceneDepth = 64;

/// Parse a scene from JSON text; `origin` names the source in error messages.
Scene parseScene(const std::string& json, const std::string& origin = "<scene>",
                 const std::filesystem::path& baseDir = {});
/// Read and parse a scene file.
Scene loadScene(const std::filesystem::path& path);
/// The scene as JSON text (every key written), for headers and reproducibility.
std::string sceneToJson(const Scene& s);
/// Check every range of the scene; throws clouds::Error naming the key path.
void validateScene(const Scene& s);

}  // namespace clouds
