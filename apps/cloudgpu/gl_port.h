// The GLSL port's host: uploads a scene's uniforms and textures as a real port does, runs
// clouds.comp per frame and its upscale pass, and reads the plate back.
#pragma once
#include <string>
#include <vector>

#include "clouds/renderer.h"
#include "clouds/scene.h"
#include "clouds/textures.h"

namespace cloudgpu {

/// A porting mistake built into clouds.comp behind a define (docs/PORTING.md gives each one's
/// measured effect).
struct BugVariant {
  const char* name;    ///< --bug NAME
  const char* define;  ///< the shader's #define
  const char* what;
};
const std::vector<BugVariant>& bugVariants();
/// The variant named `name`; throws clouds::Error listing the names when there is none.
const BugVariant& findBug(const std::string& name);

struct PortOptions {
  std::vector<std::string> defines;  ///< #define NAME lines for the shader (BUG_* variants)
  std::string shaderSource;          ///< empty: the clouds.comp built into the program
  std::string shaderName = "clouds.comp";  ///< for compile errors
};

/// Where the port's time went, in seconds.
struct PortTimings {
  double compile = 0;   ///< both programs
  double upload = 0;    ///< uniform block and textures
  double render = 0;    ///< every frame's dispatch and the upscale, to glFinish
  double readback = 0;  ///< the plate's layers back to the host
};

/// Render `scene` with the current GL context (an EglContext). The plate has the layers of
/// cloudrender's (rgba, volumeAlpha, cloudDistance, samples); `kernel` names the GL renderer.
/// Throws clouds::Error for a scene the port does not cover (a terrain) or a GL failure.
clouds::Plate renderPort(const clouds::Scene& scene, const clouds::TextureSet& textures, const PortOptions& options,
                         const std::string& rendererName, PortTimings& timings);

}  // namespace cloudgpu
