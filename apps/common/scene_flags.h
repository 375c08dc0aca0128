// The command-line changes to a scene that cloudrender and cloudgpu share, so that a port's
// frame and the reference are rendered from the same scene with the same flags.
#pragma once
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "clouds/error.h"
#include "clouds/scene.h"

namespace apps {

struct SceneFlags {
  std::optional<int> width, height, steps, downsample, frames;
  std::optional<float> timeS;
  std::optional<uint32_t> seed;

  void add(CLI::App& app) {
    app.add_option("--width", width, "image width (overrides image.width)")->check(CLI::Range(1, 16384));
    app.add_option("--height", height, "image height (overrides image.height)")->check(CLI::Range(1, 16384));
    app.add_option("--steps", steps,
                   "march steps (overrides clouds.steps; 1..256, up to 4096 in convergent integration)")
        ->check(CLI::Range(1, clouds::kMaxConvergentSteps));
    app.add_option("--downsample", downsample, "cloud resolution divisor (overrides clouds.downsample)")
        ->check(CLI::Range(1, 16));
    app.add_option("--frames", frames, "jittered frames averaged (overrides clouds.frames)")->check(CLI::Range(1, 1024));
    app.add_option("--time", timeS, "time in seconds for the winds (overrides time_s)");
    app.add_option("--seed", seed, "jitter sequence seed (overrides clouds.seed)");
  }

  /// The given flags over `scene` (validateScene() is the caller's, after its own changes).
  void apply(clouds::Scene& scene) const {
    if (width) scene.width = *width;
    if (height) scene.height = *height;
    if (steps) {
      // named by the flag: validateScene() would name the scene key the flag has overridden
      if (*steps > 256 && scene.clouds.integration != clouds::Integration::Convergent)
        throw clouds::Error("--steps: " + std::to_string(*steps) +
                            " is over 256, the most of the original's integration (up to " +
                            std::to_string(clouds::kMaxConvergentSteps) + " with clouds.integration \"convergent\")");
      scene.clouds.steps = *steps;
    }
    if (downsample) scene.clouds.downsample = *downsample;
    if (frames) scene.clouds.frames = *frames, scene.clouds.temporal = true;
    if (timeS) scene.time_s = *timeS;
    if (seed) scene.clouds.seed = *seed;
  }
};

}  // namespace apps
