// The GLSL port's host (gl_port.h).
#include "gl_port.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "clouds/error.h"
#include "clouds/gpu_port.h"
#include "clouds_comp_source.h"  // kCloudsCompSource: clouds.comp, embedded at build time

namespace cloudgpu {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void checkGl(const char* what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw clouds::Error(std::string("OpenGL error 0x") + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%04x", unsigned(e));
      return std::string(b);
    }() + " after " + what);
}

GLuint compileProgram(const std::vector<std::string>& parts, const std::string& name) {
  std::vector<const char*> strings;
  for (const std::string& p : parts) strings.push_back(p.c_str());
  GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  glShaderSource(shader, GLsizei(strings.size()), strings.data(), nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  auto log = [](GLint len, auto get) {
    std::string s(size_t(std::max(len, 1)), '\0');
    get(GLsizei(s.size()), s.data());
    return s.c_str();
  };
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
    std::string text = log(len, [&](GLsizei n, char* b) { glGetShaderInfoLog(shader, n, nullptr, b); });
    glDeleteShader(shader);
    throw clouds::Error(name + ": the GLSL compiler refused it (line numbers count from the prepended "
                        "#version/#define/uniform block strings as separate sources):\n" + text);
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, shader);
  glLinkProgram(program);
  glDeleteShader(shader);
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
    std::string text = log(len, [&](GLsizei n, char* b) { glGetProgramInfoLog(program, n, nullptr, b); });
    glDeleteProgram(program);
    throw clouds::Error(name + ": link failed:\n" + text);
  }
  return program;
}

/// The driver's std140 offsets must be the ones packShaderUniforms wrote: a mismatch would
/// feed the shader shifted constants, so it is an error, not a warning.
void verifyBlockLayout(GLuint program) {
  for (const clouds::UniformField& f : clouds::shaderUniformLayout()) {
    const std::string member = "ShaderUniforms." + f.name;
    const GLuint index = glGetProgramResourceIndex(program, GL_UNIFORM, member.c_str());
    if (index == GL_INVALID_INDEX) continue;  // (a driver may drop an unused member from the list)
    const GLenum prop = GL_OFFSET;
    GLint offset = -1;
    glGetProgramResourceiv(program, GL_UNIFORM, index, 1, &prop, 1, nullptr, &offset);
    if (offset != GLint(f.std140Offset))
      throw clouds::Error("uniform block layout: the driver puts " + member + " at byte " + std::to_string(offset) +
                          ", packShaderUniforms at " + std::to_string(f.std140Offset));
  }
}

GLenum formatOf(int channels) {
  switch (channels) {
    case 1: return GL_RED;
    case 2: return GL_RG;
    case 3: return GL_RGB;
    default: return GL_RGBA;
  }
}
GLenum internalFormatOf(int channels) {
  switch (channels) {
    case 1: return GL_R8;
    case 2: return GL_RG8;
    case 3: return GL_RGB8;
    default: return GL_RGBA8;
  }
}

/// An 8-bit UNORM 2D texture of an Image8 (row 0 = v = 0, as GL's first row), no mips.
GLuint upload2D(const clouds::Image8& img, const char* what) {
  if (img.empty()) throw clouds::Error(std::string("texture set has no ") + what);
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internalFormatOf(img.channels)), img.width, img.height, 0,
               formatOf(img.channels), GL_UNSIGNED_BYTE, img.texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  checkGl(what);
  return tex;
}

/// An 8-bit UNORM 3D texture with the reference's own mip chain ((sum + 4) / 8 per level,
/// clouds::buildMipChain), not one the driver would build.
GLuint upload3D(const std::vector<clouds::Volume8>& chain, const char* what) {
  if (chain.empty()) throw clouds::Error(std::string("texture set has no ") + what);
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_3D, tex);
  for (size_t l = 0; l < chain.size(); ++l) {
    const clouds::Volume8& v = chain[l];
    if (v.channels != 1) throw clouds::Error(std::string(what) + ": a mip level with " + std::to_string(v.channels) + " channels");
    glTexImage3D(GL_TEXTURE_3D, GLint(l), GL_R8, v.width, v.height, v.depth, 0, GL_RED, GL_UNSIGNED_BYTE, v.texels.data());
  }
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, GLint(chain.size()) - 1);
  checkGl(what);
  return tex;
}

GLuint makeSampler(GLint wrap, GLint minFilter, bool volume) {
  GLuint s = 0;
  glGenSamplers(1, &s);
  glSamplerParameteri(s, GL_TEXTURE_WRAP_S, wrap);
  glSamplerParameteri(s, GL_TEXTURE_WRAP_T, wrap);
  if (volume) glSamplerParameteri(s, GL_TEXTURE_WRAP_R, wrap);
  glSamplerParameteri(s, GL_TEXTURE_MIN_FILTER, minFilter);
  glSamplerParameteri(s, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  return s;
}

GLuint makeImage(int w, int h) {
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, w, h);
  return tex;
}

/// Every GL object of one render, released on the way out (also when a step throws).
struct GlObjects {
  std::vector<GLuint> textures, samplers, buffers, programs;
  ~GlObjects() {
    if (!textures.empty()) glDeleteTextures(GLsizei(textures.size()), textures.data());
    if (!samplers.empty()) glDeleteSamplers(GLsizei(samplers.size()), samplers.data());
    if (!buffers.empty()) glDeleteBuffers(GLsizei(buffers.size()), buffers.data());
    for (GLuint p : programs) glDeleteProgram(p);
  }
};

void bindTexture(GLuint unit, GLenum target, GLuint tex, GLuint sampler) {
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(target, tex);
  glBindSampler(unit, sampler);
}

}  // namespace

const std::vector<BugVariant>& bugVariants() {
  static const std::vector<BugVariant> list = {
      {"hg-4pi", "BUG_HG_4PI", "Henyey-Greenstein normalised by 1/(4 pi) instead of the original's * pi/4"},
      {"mip-driver", "BUG_MIP_DRIVER", "textureLod with the raw lod: the driver's tie rule instead of floor(lod + 0.5)"},
      {"type-lerp-clamped", "BUG_TYPE_LERP_CLAMPED", "the cloud-type lerp's 2*type clamped to [0, 1]"},
      {"blue-noise-v-down", "BUG_BLUE_NOISE_V_DOWN", "the blue noise read with v growing downward"},
      {"weather-repeat", "BUG_WEATHER_REPEAT", "the weather map sampled with repeat instead of mirrored repeat"},
      {"powder-sign", "BUG_POWDER_SIGN", "the powder term's cosine with the wrong sign"},
      {"half-texel", "BUG_HALF_TEXEL", "a half-texel offset in the weather lookup"},
      {"curl-swizzle", "BUG_CURL_SWIZZLE", "the curl offset applied as (r, g, b) instead of (r, b, g)"},
      {"steps-unlerped", "BUG_STEPS_UNLERPED", "the step count not lerped by the ray's height"},
      {"linear-output", "BUG_LINEAR_OUTPUT", "the colour linearised (pow 2.2), as an engine in linear space would"},
      {"cone-unscaled", "BUG_CONE_UNSCALED", "the light-cone offsets not scaled by (k + 1)"},
      {"height-recomputed", "BUG_HEIGHT_RECOMPUTED", "the height fraction recomputed after the back-up (the quirk fixed)"},
  };
  return list;
}

const BugVariant& findBug(const std::string& name) {
  std::string names;
  for (const BugVariant& b : bugVariants()) {
    if (name == b.name) return b;
    names += std::string(names.empty() ? "" : ", ") + b.name;
  }
  throw clouds::Error("--bug: no variant '" + name + "' (variants: " + names + ")");
}

clouds::Plate renderPort(const clouds::Scene& scene, const clouds::TextureSet& textures, const PortOptions& options,
                         const std::string& rendererName, PortTimings& timings) {
  if (scene.terrain)
    throw clouds::Error("scene has a terrain: the GLSL port renders the cloud plate only (set \"terrain\": null)");
  const clouds::PortFrame frame = clouds::portFrame(scene);
  const auto t0 = Clock::now();
  GlObjects gl;
  const std::string version = "#version 430 core\n";
  std::string defines;
  for (const std::string& d : options.defines) defines += "#define " + d + "\n";
  const std::string source = options.shaderSource.empty() ? std::string(kCloudsCompSource) : options.shaderSource;
  const std::string block = clouds::glslUniformBlock(0);
  const GLuint march = compileProgram({version, "#define PASS_MARCH\n", defines, block, source}, options.shaderName);
  gl.programs.push_back(march);
  const GLuint upscale = compileProgram({version, "#define PASS_UPSCALE\n", defines, block, source}, options.shaderName);
  gl.programs.push_back(upscale);
  verifyBlockLayout(march);
  timings.compile = since(t0);

  const auto t1 = Clock::now();
  const std::vector<uint8_t> bytes = clouds::packShaderUniforms(scene);
  GLuint ubo = 0;
  glGenBuffers(1, &ubo);
  gl.buffers.push_back(ubo);
  glBindBuffer(GL_UNIFORM_BUFFER, ubo);
  glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(bytes.size()), bytes.data(), GL_STATIC_DRAW);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo);

  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const GLuint shape = upload3D(textures.shape, "shape volume");
  const GLuint detail = upload3D(textures.detail, "detail volume");
  const GLuint weather = upload2D(textures.weather, "weather map");
  const GLuint curl = upload2D(textures.curl, "curl texture");
  const GLuint blue = upload2D(textures.blueNoise, "blue-noise texture");
  const GLuint alto = upload2D(textures.alto, "alto texture");
  gl.textures.insert(gl.textures.end(), {shape, detail, weather, curl, blue, alto});
  // SHADER.md 2: volumes bilinear within the nearest level; weather mirrored; the rest repeat
  const GLuint volumeSampler = makeSampler(GL_REPEAT, GL_LINEAR_MIPMAP_NEAREST, true);
  const GLuint mirrorSampler = makeSampler(GL_MIRRORED_REPEAT, GL_LINEAR, false);
  const GLuint repeatSampler = makeSampler(GL_REPEAT, GL_LINEAR, false);
  const GLuint clampSampler = makeSampler(GL_CLAMP_TO_EDGE, GL_LINEAR, false);
  gl.samplers.insert(gl.samplers.end(), {volumeSampler, mirrorSampler, repeatSampler, clampSampler});
  bindTexture(0, GL_TEXTURE_3D, shape, volumeSampler);
  bindTexture(1, GL_TEXTURE_3D, detail, volumeSampler);
  bindTexture(2, GL_TEXTURE_2D, weather, mirrorSampler);
  bindTexture(3, GL_TEXTURE_2D, curl, repeatSampler);
  bindTexture(4, GL_TEXTURE_2D, blue, repeatSampler);
  bindTexture(5, GL_TEXTURE_2D, alto, repeatSampler);
  bindTexture(6, GL_TEXTURE_2D, weather, repeatSampler);

  const int cw = frame.cloudWidth, ch = frame.cloudHeight, pw = frame.width, ph = frame.height;
  const GLuint sum = makeImage(cw, ch), aux = makeImage(cw, ch), plateRgba = makeImage(pw, ph), plateAux = makeImage(pw, ph);
  gl.textures.insert(gl.textures.end(), {sum, aux, plateRgba, plateAux});
  checkGl("texture upload");

  auto setUniforms = [&](GLuint p) {
    auto loc = [&](const char* n) { return glGetUniformLocation(p, n); };
    glProgramUniform3fv(p, loc("camRight"), 1, frame.right);
    glProgramUniform3fv(p, loc("camUp"), 1, frame.up);
    glProgramUniform3fv(p, loc("camForward"), 1, frame.forward);
    glProgramUniform1f(p, loc("tanHalfFov"), frame.tanHalfFov);
    glProgramUniform1f(p, loc("aspect"), frame.aspect);
    glProgramUniform2i(p, loc("cloudSize"), cw, ch);
    glProgramUniform2i(p, loc("plateSize"), pw, ph);
    glProgramUniform1i(p, loc("jitterMode"), frame.jitter);
    glProgramUniform1i(p, loc("frameCount"), frame.frames);
    glProgramUniform1i(p, loc("shapeLevels"), GLint(textures.shape.size()));
    glProgramUniform1i(p, loc("detailLevels"), GLint(textures.detail.size()));
    glProgramUniform1f(p, loc("depthSky"), 100.f * scene.camera.far_plane);
  };
  setUniforms(march);
  setUniforms(upscale);
  checkGl("uniforms");
  glFinish();
  timings.upload = since(t1);

  // the frames, each added to the sums, then the upscale
  const auto t2 = Clock::now();
  glUseProgram(march);
  glBindImageTexture(0, sum, 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindImageTexture(1, aux, 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA32F);
  const GLint frameLoc = glGetUniformLocation(march, "frameIndex"), jitterLoc = glGetUniformLocation(march, "frameJitter");
  for (int f = 0; f < frame.frames; ++f) {
    const clouds::PortJitter j = clouds::portFrameJitter(scene, f);
    glUniform1i(frameLoc, f);
    glUniform3f(jitterLoc, j.ox, j.oy, j.tau);
    glDispatchCompute(GLuint((cw + 7) / 8), GLuint((ch + 7) / 8), 1);
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
  }
  glUseProgram(upscale);
  bindTexture(7, GL_TEXTURE_2D, sum, clampSampler);
  bindTexture(8, GL_TEXTURE_2D, aux, clampSampler);
  glBindImageTexture(2, plateRgba, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glBindImageTexture(3, plateAux, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glDispatchCompute(GLuint((pw + 7) / 8), GLuint((ph + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT);
  glFinish();
  checkGl("dispatch");
  timings.render = since(t2);

  const auto t3 = Clock::now();
  const size_t n = size_t(pw) * ph;
  clouds::Plate plate;
  plate.width = pw;
  plate.height = ph;
  plate.rgba.resize(n * 4);
  std::vector<float> auxFull(n * 4), auxLow(size_t(cw) * ch * 4);
  glBindTexture(GL_TEXTURE_2D, plateRgba);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, plate.rgba.data());
  glBindTexture(GL_TEXTURE_2D, plateAux);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, auxFull.data());
  glBindTexture(GL_TEXTURE_2D, aux);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, auxLow.data());
  checkGl("read-back");
  plate.volumeAlpha.resize(n);
  plate.cloudDistance.resize(n);
  plate.samples.resize(n);
  for (size_t i = 0; i < n; ++i) {
    plate.volumeAlpha[i] = auxFull[i * 4 + 0];
    plate.cloudDistance[i] = auxFull[i * 4 + 1];
    plate.samples[i] = auxFull[i * 4 + 2];
  }
  double total = 0;  // the sums over frames already
  for (size_t i = 0; i < size_t(cw) * ch; ++i) total += auxLow[i * 4 + 2];
  plate.densitySamples = total;
  plate.renderSeconds = timings.render;
  plate.kernel = "GLSL port, " + rendererName;
  timings.readback = since(t3);
  return plate;
}

}  // namespace cloudgpu
