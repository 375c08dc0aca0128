// The GPU port's constants (clouds/gpu_port.h): the std140 block a port uploads, its bytes,
// the JSON of `cloudrender --dump-uniforms`, and the per-plate and per-frame values. A port
// is only as right as these, so each is checked against the rule it claims, not against
// itself: std140's alignment rules, the reference's own ShaderUniforms, SHADER.md 1.1 and
// 1.4, SCENE.md's camera and the jitter sequence of render/jitter.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "clouds/gpu_port.h"
#include "clouds/scene.h"
#include "kernel/uniform_fields.h"
#include "kernel/uniforms.h"

namespace {

using nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;

ordered_json dump(const clouds::Scene& s) { return ordered_json::parse(clouds::portConstantsJson(s)); }

size_t kindBytes(clouds::UniformKind k) {
  using K = clouds::UniformKind;
  return k == K::Vec2 ? 8 : k == K::Vec3 ? 12 : k == K::Vec4 ? 16 : 4;
}

uint32_t bitsAt(const std::vector<uint8_t>& bytes, size_t offset) {
  uint32_t b;
  std::memcpy(&b, bytes.data() + offset, 4);
  return b;
}
uint32_t floatBits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// The dumped value's components (a scalar is one).
std::vector<ordered_json> components(const ordered_json& v) {
  if (v.is_array()) return std::vector<ordered_json>(v.begin(), v.end());
  return {v};
}

// A scene unlike the default in most values, so that two fields swapped in the block or in
// the packing show up as a changed value.
clouds::Scene unusualScene() {
  clouds::Scene s = clouds::demoScene();
  s.width = 640, s.height = 360;
  s.time_s = 37.5f;
  s.camera.position = {12.f, 850.f, -40.f};
  s.camera.rotation_deg = {-12.f, 31.f, 3.f};
  s.sun = {-12.f, 140.f};
  s.clouds.coverage = 0.83f;
  s.clouds.coverage_high = 0.61f;
  s.clouds.steps = 77;
  s.clouds.slow_lighting = true;
  s.clouds.random_unit_sphere = true;
  s.clouds.debug_no_curl = true;
  s.clouds.big_steps = false;
  s.clouds.early_termination = 0.97f;
  s.clouds.light_cutoff = 0.03f;
  return s;
}

// Every member of ShaderUniforms, by name, as the field list declares it.
std::vector<std::string> listedNames() {
  std::vector<std::string> v;
#define CLOUDS_TEST_NAME(K, N) v.push_back(#N);
  CLOUDS_SHADER_UNIFORM_FIELDS(CLOUDS_TEST_NAME)
#undef CLOUDS_TEST_NAME
  return v;
}

}  // namespace

TEST(PortConstants, DumpListsEveryUniformInBlockOrder) {
  const auto& layout = clouds::shaderUniformLayout();
  const std::vector<std::string> names = listedNames();
  ASSERT_EQ(layout.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(layout[i].name, names[i]) << i;

  const ordered_json j = dump(clouds::defaultScene());
  EXPECT_EQ(j.at("format"), "libclouds-port-constants/1");
  EXPECT_EQ(j.at("block").at("layout"), "std140");
  EXPECT_EQ(j.at("block").at("size").get<size_t>(), clouds::shaderUniformBlockSize());
  const ordered_json& u = j.at("uniforms");
  ASSERT_EQ(u.size(), layout.size());
  size_t i = 0;
  for (auto it = u.begin(); it != u.end(); ++it, ++i) {
    EXPECT_EQ(it.key(), layout[i].name) << i;
    EXPECT_EQ(it.value().at("type"), layout[i].glslType) << it.key();
    EXPECT_EQ(it.value().at("std140_offset").get<size_t>(), layout[i].std140Offset) << it.key();
    EXPECT_EQ(components(it.value().at("value")).size(), kindBytes(layout[i].kind) / 4) << it.key();
  }
}

TEST(PortConstants, LayoutObeysStd140) {
  using K = clouds::UniformKind;
  const auto& layout = clouds::shaderUniformLayout();
  ASSERT_FALSE(layout.empty());
  size_t end = 0;
  for (const clouds::UniformField& f : layout) {
    // std140 base alignment: scalars 4, vec2 8, vec3 and vec4 16
    const size_t align = f.kind == K::Vec2 ? 8 : (f.kind == K::Vec3 || f.kind == K::Vec4) ? 16 : 4;
    EXPECT_EQ(f.std140Offset % align, 0u) << f.name << " at " << f.std140Offset;
    EXPECT_GE(f.std140Offset, end) << f.name << " overlaps the member before it";
    // a member goes at the first aligned offset after the one before it (no extra gaps)
    EXPECT_EQ(f.std140Offset, (end + align - 1) / align * align) << f.name;
    const char* want = f.kind == K::Float ? "float" : f.kind == K::Int ? "int" : f.kind == K::Vec2 ? "vec2"
                                                      : f.kind == K::Vec3 ? "vec3" : "vec4";
    EXPECT_STREQ(f.glslType, want) << f.name;
    end = f.std140Offset + kindBytes(f.kind);
  }
  const size_t size = clouds::shaderUniformBlockSize();
  EXPECT_EQ(size % 16, 0u);
  EXPECT_GE(size, end);
  EXPECT_LT(size, end + 16);
}

TEST(PortConstants, GlslBlockDeclaresTheLayout) {
  const std::string glsl = clouds::glslUniformBlock(3);
  EXPECT_EQ(glsl.rfind("layout(std140, binding = 3) uniform ShaderUniforms {\n", 0), 0u) << glsl;
  size_t at = 0;
  for (const clouds::UniformField& f : clouds::shaderUniformLayout()) {
    const std::string member = "  " + std::string(f.glslType) + " " + f.name + ";\n";
    const size_t next = glsl.find(member, at);
    ASSERT_NE(next, std::string::npos) << member << " missing or out of order in\n" << glsl;
    at = next + member.size();
  }
  EXPECT_EQ(glsl.substr(at), "} u;\n");
}

TEST(PortConstants, PackedBytesEqualDumpedValues) {
  for (const clouds::Scene& scene : {clouds::defaultScene(), clouds::demoScene(), unusualScene()}) {
    const std::vector<uint8_t> bytes = clouds::packShaderUniforms(scene);
    ASSERT_EQ(bytes.size(), clouds::shaderUniformBlockSize());
    const ordered_json u = dump(scene).at("uniforms");
    std::vector<bool> covered(bytes.size(), false);
    for (const clouds::UniformField& f : clouds::shaderUniformLayout()) {
      const ordered_json& entry = u.at(f.name);
      const size_t offset = entry.at("std140_offset").get<size_t>();
      const std::vector<ordered_json> values = components(entry.at("value"));
      for (size_t c = 0; c < values.size(); ++c) {
        const size_t at = offset + 4 * c;
        ASSERT_LE(at + 4, bytes.size()) << f.name;
        if (f.kind == clouds::UniformKind::Int) {
          ASSERT_TRUE(values[c].is_number_integer()) << f.name;
          int32_t i;
          std::memcpy(&i, bytes.data() + at, 4);
          EXPECT_EQ(i, values[c].get<int32_t>()) << f.name;
        } else {
          // JSON holds the float's exact value as a double: bit for bit after rounding back
          ASSERT_TRUE(values[c].is_number()) << f.name << " = " << values[c].dump();
          EXPECT_EQ(bitsAt(bytes, at), floatBits(float(values[c].get<double>())))
              << f.name << "[" << c << "] = " << values[c].dump();
        }
        for (size_t k = 0; k < 4; ++k) covered[at + k] = true;
      }
    }
    for (size_t k = 0; k < bytes.size(); ++k)
      if (!covered[k]) EXPECT_EQ(bytes[k], 0) << "padding byte " << k;
  }
}

TEST(PortConstants, PackedBytesAreTheReferenceUniforms) {
  const clouds::Scene scene = unusualScene();
  const clouds::kernel::ShaderUniforms ref = clouds::kernel::computeUniforms(scene);
  const std::vector<uint8_t> bytes = clouds::packShaderUniforms(scene);
  const auto& layout = clouds::shaderUniformLayout();
  size_t i = 0;
#define CLOUDS_TEST_MEMBER(K, N)                                                                \
  {                                                                                             \
    ASSERT_LT(i, layout.size());                                                                \
    EXPECT_EQ(layout[i].name, #N);                                                              \
    EXPECT_EQ(kindBytes(layout[i].kind), sizeof(ref.N)) << #N;                                  \
    EXPECT_EQ(std::memcmp(bytes.data() + layout[i].std140Offset, &ref.N, sizeof(ref.N)), 0)     \
        << #N << " at " << layout[i].std140Offset;                                              \
    ++i;                                                                                        \
  }
  CLOUDS_SHADER_UNIFORM_FIELDS(CLOUDS_TEST_MEMBER)
#undef CLOUDS_TEST_MEMBER
  EXPECT_EQ(i, layout.size());
}

TEST(PortConstants, ValuesFollowTheScene) {
  auto value = [](const clouds::Scene& s, const char* name) { return dump(s).at("uniforms").at(name).at("value"); };
  auto packed = [](const clouds::Scene& s, const char* name) {
    const std::vector<uint8_t> bytes = clouds::packShaderUniforms(s);
    for (const clouds::UniformField& f : clouds::shaderUniformLayout())
      if (f.name == name) {
        float x;
        std::memcpy(&x, bytes.data() + f.std140Offset, 4);
        return x;
      }
    ADD_FAILURE() << name << " not in the layout";
    return NAN;
  };
  clouds::Scene s = clouds::demoScene();
  // Coverage = 1 - coverage (SHADER.md 1.1)
  s.clouds.coverage = 0.5f;
  EXPECT_EQ(value(s, "coverage").get<float>(), 0.5f);
  EXPECT_EQ(packed(s, "coverage"), 0.5f);
  s.clouds.coverage = 0.25f;
  EXPECT_EQ(value(s, "coverage").get<float>(), 0.75f);
  EXPECT_EQ(packed(s, "coverage"), 0.75f);

  // the sun's ramp below the horizon (SHADER.md 1.4)
  s.clouds.sun_light_factor = 0.8f;
  s.clouds.ambient_light_factor = 0.3f;
  s.sun.elevation_deg = 20.f;
  EXPECT_EQ(packed(s, "sunLightFactor"), 0.8f);
  EXPECT_EQ(packed(s, "ambientLightFactor"), 0.3f);
  EXPECT_EQ(packed(s, "gBackward"), -s.clouds.hg_g_backward);
  s.sun.elevation_deg = -15.f;  // ramp 0.5
  EXPECT_FLOAT_EQ(packed(s, "sunLightFactor"), 0.4f);
  EXPECT_FLOAT_EQ(value(s, "sunLightFactor").get<float>(), 0.4f);
  EXPECT_FLOAT_EQ(packed(s, "ambientLightFactor"), 0.15f);
  EXPECT_FLOAT_EQ(packed(s, "gBackward"), -s.clouds.hg_g_backward * 0.125f);
  s.sun.elevation_deg = -45.f;  // ramp 0: the ambient floor stays
  EXPECT_EQ(packed(s, "sunLightFactor"), 0.f);
  EXPECT_EQ(packed(s, "ambientLightFactor"), 0.02f);

  // the wind moves with time, the march takes the scene's steps
  s.time_s = 0.f;
  const ordered_json still = value(s, "windOffset");
  EXPECT_EQ(still, ordered_json::array({0.0, 0.0, 0.0}));
  s.time_s = 10.f;
  EXPECT_NE(value(s, "windOffset"), still);
  s.clouds.steps = 64;
  EXPECT_EQ(packed(s, "steps"), 64.f);
}

TEST(PortConstants, PlateAndFrames) {
  clouds::Scene s = clouds::demoScene();
  s.width = 101, s.height = 57;
  s.clouds.downsample = 2;
  s.camera.rotation_deg = {10.f, 30.f, 0.f};
  s.camera.fov_deg = 60.f;
  s.clouds.temporal = true;
  s.clouds.frames = 4;
  s.clouds.seed = 0;
  s.clouds.jitter = clouds::Jitter::Blue;
  clouds::PortFrame p = clouds::portFrame(s);
  EXPECT_EQ(p.width, 101);
  EXPECT_EQ(p.height, 57);
  EXPECT_EQ(p.cloudWidth, 50);  // floor(w / ds)
  EXPECT_EQ(p.cloudHeight, 28);
  EXPECT_EQ(p.frames, 4);
  EXPECT_EQ(p.jitter, 2);
  EXPECT_FLOAT_EQ(p.aspect, 101.f / 57.f);  // the plate's, not the cloud image's
  EXPECT_FLOAT_EQ(p.tanHalfFov, float(std::tan(kPi / 6)));
  // SCENE.md: forward = (sin y cos x, -sin x, cos y cos x)
  const double x = 10 * kPi / 180, y = 30 * kPi / 180;
  EXPECT_NEAR(p.forward[0], std::sin(y) * std::cos(x), 1e-6);
  EXPECT_NEAR(p.forward[1], -std::sin(x), 1e-6);
  EXPECT_NEAR(p.forward[2], std::cos(y) * std::cos(x), 1e-6);
  // no roll: right is horizontal, and the basis is orthonormal
  EXPECT_NEAR(p.right[1], 0, 1e-7);
  double dot = 0, len = 0;
  for (int k = 0; k < 3; ++k) dot += double(p.right[k]) * p.up[k], len += double(p.up[k]) * p.up[k];
  EXPECT_NEAR(dot, 0, 1e-6);
  EXPECT_NEAR(len, 1, 1e-6);

  // frame k of seed s: o = frac((s*4096 + k) * (0.7548776662, 0.5698402910)), tau = s*4096 + k
  const ordered_json j = dump(s);
  ASSERT_EQ(j.at("frames").size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const clouds::PortJitter pj = clouds::portFrameJitter(s, k);
    const double a = k * 0.75487766624669276, b = k * 0.56984029099805327;
    EXPECT_NEAR(pj.ox, a - std::floor(a), 1e-6) << k;
    EXPECT_NEAR(pj.oy, b - std::floor(b), 1e-6) << k;
    EXPECT_EQ(pj.tau, float(k));
    const ordered_json& f = j.at("frames").at(size_t(k));
    EXPECT_EQ(f.at("blue_noise_offset").at(0).get<float>(), pj.ox);
    EXPECT_EQ(f.at("blue_noise_offset").at(1).get<float>(), pj.oy);
    EXPECT_EQ(f.at("white_noise_tau").get<float>(), pj.tau);
  }
  EXPECT_EQ(j.at("frames").at(0).at("blue_noise_offset"), ordered_json::array({0.0, 0.0}));
  EXPECT_EQ(j.at("plate").at("cloud_width"), 50);
  EXPECT_EQ(j.at("plate").at("jitter"), "blue");
  EXPECT_EQ(j.at("plate").at("aspect").get<float>(), p.aspect);
  s.clouds.seed = 3;
  EXPECT_EQ(clouds::portFrameJitter(s, 2).tau, float(3 * 4096 + 2));

  // temporal off renders one frame whatever `frames` says; the jitter modes by name
  s.clouds.temporal = false;
  s.clouds.jitter = clouds::Jitter::White;
  EXPECT_EQ(clouds::portFrame(s).frames, 1);
  EXPECT_EQ(dump(s).at("frames").size(), 1u);
  EXPECT_EQ(dump(s).at("plate").at("jitter"), "white");
  s.clouds.jitter = clouds::Jitter::Off;
  EXPECT_EQ(clouds::portFrame(s).jitter, 0);
  EXPECT_EQ(dump(s).at("plate").at("jitter"), "off");
  // a cloud image never has a zero side
  s.width = 8, s.height = 8, s.clouds.downsample = 16;
  EXPECT_EQ(clouds::portFrame(s).cloudWidth, 1);
  EXPECT_EQ(clouds::portFrame(s).cloudHeight, 1);
}

// docs/PORTING.md lists the block's members in a table; it must be the layout, row for row.
TEST(PortConstants, PortingGuideTableIsTheLayout) {
  std::ifstream in(std::string(CLOUDS_SOURCE_DIR) + "/docs/PORTING.md");
  ASSERT_TRUE(in) << "docs/PORTING.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::regex row(R"(\n\| (\w+) \| (float|int|vec2|vec3|vec4) \| (\d+) \|)");
  std::vector<std::string> rows;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator(); ++it)
    rows.push_back((*it)[1].str() + " " + (*it)[2].str() + " " + (*it)[3].str());
  const auto& layout = clouds::shaderUniformLayout();
  ASSERT_EQ(rows.size(), layout.size());
  for (size_t i = 0; i < layout.size(); ++i)
    EXPECT_EQ(rows[i], layout[i].name + " " + layout[i].glslType + " " + std::to_string(layout[i].std140Offset));
  EXPECT_NE(doc.find("The block is " + std::to_string(clouds::shaderUniformBlockSize()) + " bytes."), std::string::npos);
}
