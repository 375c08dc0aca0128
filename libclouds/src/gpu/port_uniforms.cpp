// The GPU port's constants (clouds/gpu_port.h), made from the one field list of
// kernel/uniform_fields.h.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>

#include "clouds/gpu_port.h"
#include "kernel/uniform_fields.h"
#include "kernel/uniforms.h"
#include "render/camera.h"
#include "render/jitter.h"

namespace clouds {

namespace {

struct FieldInfo {
  UniformField field;
  size_t cppOffset;  ///< offset in kernel::ShaderUniforms
};

constexpr size_t kindBytes(UniformKind k) {
  return k == UniformKind::Vec2 ? 8 : k == UniformKind::Vec3 ? 12 : k == UniformKind::Vec4 ? 16 : 4;
}
// std140: scalars align to 4, vec2 to 8, vec3 and vec4 to 16
constexpr size_t kindAlign(UniformKind k) {
  return k == UniformKind::Vec2 ? 8 : (k == UniformKind::Vec3 || k == UniformKind::Vec4) ? 16 : 4;
}
constexpr const char* kindGlsl(UniformKind k) {
  switch (k) {
    case UniformKind::Float: return "float";
    case UniformKind::Int: return "int";
    case UniformKind::Vec2: return "vec2";
    case UniformKind::Vec3: return "vec3";
    case UniformKind::Vec4: return "vec4";
  }
  return "?";
}

const std::vector<FieldInfo>& fields() {
  static const std::vector<FieldInfo> list = [] {
    std::vector<FieldInfo> v;
    size_t at = 0;
    auto add = [&](const char* name, UniformKind kind, size_t cppOffset) {
      const size_t a = kindAlign(kind);
      at = (at + a - 1) / a * a;
      v.push_back({{name, kind, kindGlsl(kind), at}, cppOffset});
      at += kindBytes(kind);
    };
#define CLOUDS_ADD_FIELD(kind, name) add(#name, UniformKind::kind, offsetof(kernel::ShaderUniforms, name));
    CLOUDS_SHADER_UNIFORM_FIELDS(CLOUDS_ADD_FIELD)
#undef CLOUDS_ADD_FIELD
    return v;
  }();
  return list;
}

int jitterCode(Jitter j) { return j == Jitter::Off ? 0 : j == Jitter::White ? 1 : 2; }

}  // namespace

const std::vector<UniformField>& shaderUniformLayout() {
  static const std::vector<UniformField> layout = [] {
    std::vector<UniformField> v;
    for (const FieldInfo& f : fields()) v.push_back(f.field);
    return v;
  }();
  return layout;
}

size_t shaderUniformBlockSize() {
  const UniformField& last = fields().back().field;
  return (last.std140Offset + kindBytes(last.kind) + 15) / 16 * 16;
}

std::string glslUniformBlock(int binding) {
  std::string s = "layout(std140, binding = " + std::to_string(binding) + ") uniform ShaderUniforms {\n";
  for (const FieldInfo& f : fields()) s += "  " + std::string(f.field.glslType) + " " + f.field.name + ";\n";
  s += "} u;\n";
  return s;
}

std::vector<uint8_t> packShaderUniforms(const Scene& scene) {
  const kernel::ShaderUniforms u = kernel::computeUniforms(scene);
  std::vector<uint8_t> bytes(shaderUniformBlockSize(), 0);
  const auto* src = reinterpret_cast<const uint8_t*>(&u);
  for (const FieldInfo& f : fields()) std::memcpy(bytes.data() + f.field.std140Offset, src + f.cppOffset, kindBytes(f.field.kind));
  return bytes;
}

PortFrame portFrame(const Scene& scene) {
  PortFrame p;
  p.width = scene.width;
  p.height = scene.height;
  const int ds = scene.clouds.downsample;
  p.cloudWidth = std::max(1, scene.width / ds);
  p.cloudHeight = std::max(1, scene.height / ds);
  const CameraFrame cam = makeCameraFrame(scene.camera, scene.width, scene.height);
  for (int k = 0; k < 3; ++k) {
    p.right[k] = float(cam.right[k]);
    p.up[k] = float(cam.up[k]);
    p.forward[k] = float(cam.forward[k]);
  }
  p.tanHalfFov = float(cam.tanHalfFov);
  p.aspect = float(cam.aspect);
  p.frames = scene.clouds.temporal ? scene.clouds.frames : 1;
  p.jitter = jitterCode(scene.clouds.jitter);
  return p;
}

PortJitter portFrameJitter(const Scene& scene, int frame) {
  const FrameJitter j = kernel::frameJitter(scene.clouds.seed, frame);
  return {j.ox, j.oy, j.tau};
}

std::string portConstantsJson(const Scene& scene) {
  using nlohmann::ordered_json;
  const kernel::ShaderUniforms u = kernel::computeUniforms(scene);
  const auto* src = reinterpret_cast<const uint8_t*>(&u);
  ordered_json block = ordered_json::object();
  for (const FieldInfo& f : fields()) {
    const UniformField& uf = f.field;
    ordered_json value;
    if (uf.kind == UniformKind::Int) {
      int32_t i;
      std::memcpy(&i, src + f.cppOffset, 4);
      value = i;
    } else {
      const size_t n = kindBytes(uf.kind) / 4;
      float x[4];
      std::memcpy(x, src + f.cppOffset, n * 4);
      if (n == 1) value = x[0];
      else value = std::vector<float>(x, x + n);
    }
    block[uf.name] = {{"type", uf.glslType}, {"std140_offset", uf.std140Offset}, {"value", value}};
  }
  const PortFrame p = portFrame(scene);
  ordered_json frames = ordered_json::array();
  for (int k = 0; k < p.frames; ++k) {
    const PortJitter j = portFrameJitter(scene, k);
    frames.push_back({{"blue_noise_offset", {j.ox, j.oy}}, {"white_noise_tau", j.tau}});
  }
  ordered_json out;
  out["format"] = "libclouds-port-constants/1";
  out["block"] = {{"name", "ShaderUniforms"}, {"layout", "std140"}, {"size", shaderUniformBlockSize()}};
  out["uniforms"] = block;
  out["plate"] = {{"width", p.width},
                  {"height", p.height},
                  {"cloud_width", p.cloudWidth},
                  {"cloud_height", p.cloudHeight},
                  {"camera_right", p.right},
                  {"camera_up", p.up},
                  {"camera_forward", p.forward},
                  {"tan_half_fov", p.tanHalfFov},
                  {"aspect", p.aspect},
                  {"jitter", p.jitter == 0 ? "off" : p.jitter == 1 ? "white" : "blue"},
                  {"frames", p.frames}};
  out["frames"] = frames;
  return out.dump(2) + "\n";
}

}  // namespace clouds
