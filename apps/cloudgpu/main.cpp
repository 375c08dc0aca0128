// cloudgpu: the GLSL port of the cloud shader, rendered headless through EGL (Mesa llvmpipe or
// a GPU driver), written as the same EXR plate as cloudrender's, for cloudcheck to judge.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/scene_flags.h"
#include "clouds/clouds.h"
#include "egl_context.h"
#include "gl_port.h"

int main(int argc, char** argv) {
  CLI::App app{"cloudgpu: the GLSL compute port of the libclouds shader (a test client and an example port)"};
  std::string scenePath, outPath, shaderPath;
  apps::SceneFlags flags;
  std::vector<std::string> bugs, defines;
  int eglDevice = -1;
  bool quiet = false, listBugs = false;
  app.add_option("scene", scenePath, "scene file (libclouds-scene/1 JSON); default: the built-in scene")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", outPath, "output plate (OpenEXR, the layout of cloudrender's)");
  flags.add(app);
  app.add_option("--bug", bugs, "build a porting-mistake variant of the shader (repeatable; --list-bugs names them)");
  app.add_option("--define", defines, "an extra #define for the shader (repeatable)");
  app.add_option("--shader", shaderPath, "compile this GLSL file instead of the built-in clouds.comp")->check(CLI::ExistingFile);
  app.add_option("--egl-device", eglDevice, "use this EGL device (default: the first that gives OpenGL 4.3)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--list-bugs", listBugs, "list the porting-mistake variants and exit");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (listBugs) {
    for (const cloudgpu::BugVariant& b : cloudgpu::bugVariants()) std::printf("%-18s %s\n", b.name, b.what);
    return 0;
  }
  if (outPath.empty()) return app.exit(CLI::RequiredError("--output"));

  try {
    const auto t0 = std::chrono::steady_clock::now();
    clouds::Scene scene = scenePath.empty() ? clouds::defaultScene() : clouds::loadScene(scenePath);
    flags.apply(scene);
    clouds::validateScene(scene);
    cloudgpu::PortOptions options;
    for (const std::string& b : bugs) options.defines.push_back(cloudgpu::findBug(b).define);
    options.defines.insert(options.defines.end(), defines.begin(), defines.end());
    if (!shaderPath.empty()) {
      std::ifstream f(shaderPath, std::ios::binary);
      std::stringstream text;
      text << f.rdbuf();
      if (!f.good() && !f.eof()) throw clouds::Error("--shader: cannot read '" + shaderPath + "'");
      options.shaderSource = text.str();
      options.shaderName = shaderPath;
    }
    auto textures = clouds::loadTextures(scene);
    const double textureSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cloudgpu::EglContext context(eglDevice);
    cloudgpu::PortTimings timings;
    clouds::Plate plate = cloudgpu::renderPort(scene, *textures, options, context.description(), timings);
    const auto tw = std::chrono::steady_clock::now();
    clouds::writePlateExr(outPath, scene, std::move(plate));
    const double writeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet)
      std::printf("cloudgpu: %dx%d, %d steps, %d frame%s%s on %s [%s]: render %.3f s (compile %.3f, upload %.3f, "
                  "read-back %.3f, textures %.3f, write %.3f), total %.3f s -> %s\n",
                  scene.width, scene.height, scene.clouds.steps, scene.clouds.temporal ? scene.clouds.frames : 1,
                  (scene.clouds.temporal ? scene.clouds.frames : 1) == 1 ? "" : "s",
                  options.defines.empty() ? "" : (" with " + [&] {
                    std::string s;
                    for (const std::string& d : options.defines) s += (s.empty() ? "" : ",") + d;
                    return s;
                  }()).c_str(),
                  context.description().c_str(), context.platform().c_str(), timings.render, timings.compile,
                  timings.upload, timings.readback, textureSeconds, writeSeconds, total, outPath.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cloudgpu: error: %s\n", e.what());
    return 1;
  }
}
