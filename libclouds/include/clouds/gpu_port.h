// libclouds: what a GPU port of the shader takes from the reference, so that it renders the
// same scene with the same constants (docs/PORTING.md is the guide; apps/cloudgpu the
// example port).
//
// The uniform block is the reference's own ShaderUniforms (SHADER.md 1.1-1.5 as libclouds
// derives them from a scene), laid out by std140 rules: a port uploads packShaderUniforms'
// bytes into a block declared as glslUniformBlock() declares it, and never derives a value
// itself. The per-plate and per-frame values (camera basis, cloud-image size, the jitter
// sequence) come from portFrame and portFrameJitter.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "clouds/scene.h"
#include "clouds/textures.h"

namespace clouds {

enum class UniformKind { Float, Int, Vec2, Vec3, Vec4 };

/// One member of the uniform block, in block order.
struct UniformField {
  std::string name;        ///< the ShaderUniforms member (and GLSL member) name
  UniformKind kind;
  const char* glslType;    ///< "float", "int", "vec2", "vec3", "vec4"
  size_t std140Offset;     ///< byte offset in the std140 block
};

/// The block's members with their std140 offsets.
const std::vector<UniformField>& shaderUniformLayout();
/// The std140 block's size in bytes (a multiple of 16).
size_t shaderUniformBlockSize();
/// The GLSL declaration of the block: `layout(std140, binding = B) uniform ShaderUniforms
/// { ... } u;`, members in the order and with the names of shaderUniformLayout().
std::string glslUniformBlock(int binding = 0);
/// The scene's uniforms as std140 bytes (shaderUniformBlockSize() of them, padding zero).
std::vector<uint8_t> packShaderUniforms(const Scene& scene);

/// Per-plate constants of a port besides the block.
struct PortFrame {
  int width = 0, height = 0;            ///< the plate
  int cloudWidth = 0, cloudHeight = 0;  ///< the cloud image: (max(1, floor(w/ds)), max(1, floor(h/ds)))
  /// Camera basis (Unity Euler, SCENE.md), rounded to float from the reference's double.
  /// The ray through cloud-image pixel (x, y), y from the top, is normalize(right * px +
  /// up * py + forward), px = (2 (x + 0.5) / cloudWidth - 1) tanHalfFov aspect,
  /// py = (2 (1 - (y + 0.5) / cloudHeight) - 1) tanHalfFov, with the PLATE's aspect.
  float right[3] = {}, up[3] = {}, forward[3] = {};
  float tanHalfFov = 0, aspect = 0;
  int frames = 1;  ///< jittered frames averaged (1 when temporal is off)
  int jitter = 2;  ///< 0 off, 1 white (sin hash), 2 blue noise
};
PortFrame portFrame(const Scene& scene);

/// Frame k's jitter inputs: the blue-noise offset o (SHADER.md 3) and the white-noise time tau.
struct PortJitter {
  float ox = 0, oy = 0, tau = 0;
};
PortJitter portFrameJitter(const Scene& scene, int frame);

/// Everything above for a scene as JSON: the block's members (value, GLSL type, std140
/// offset), the plate constants and every frame's jitter (`cloudrender --dump-uniforms`).
std::string portConstantsJson(const Scene& scene);

/// The texels a port uploads, for an engine that cannot link libclouds (`cloudrender
/// --dump-textures`): into `dir`, every mip level of the two volumes in the original's
/// TGA-slice layout (shape.mip0.tga, ...: slices side by side, bottom row first), the four 2D
/// textures as uncompressed TGA (weather.tga, curl.tga, blue_noise.tga, alto.tga; bottom row
/// first = v = 0), and textures.json naming each file with its size, channels, wrap and levels.
/// Each file is written atomically; throws clouds::Error naming the file on failure.
void writePortTextures(const std::filesystem::path& dir, const TextureSet& textures);

}  // namespace clouds
