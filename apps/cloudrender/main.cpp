// cloudrender: render a cloud plate from a scene file (or the built-in default scene), and
// dump the constants a GPU port of the shader takes for it (docs/PORTING.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <random>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "common/scene_flags.h"
#include "clouds/clouds.h"
#include "clouds/gpu_port.h"
#include "clouds/image_io.h"
#include "crop_box.h"
#include "frame_range.h"

namespace {

/// A one-line progress bar on stderr, drawn only when stderr is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void operator()(const char* what, float f) {
    if (!enabled_) return;
    int pct = int(f * 100.f + 0.5f);
    if (pct == last_) return;
    last_ = pct;
    const int width = 40, fill = int(f * width);
    std::fprintf(stderr, "\r%-9s [%.*s%*s] %3d%%", what, fill, "########################################",
                 width - fill, "", pct);
    if (pct >= 100) std::fprintf(stderr, "\n"), last_ = -1;
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  int last_ = -1;
};

void ensureParent(const std::filesystem::path& p, const char* flag) {
  auto dir = p.parent_path();
  std::error_code ec;
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (ec || (!dir.empty() && !std::filesystem::is_directory(dir)))
    throw clouds::Error(std::string(flag) + ": cannot create output directory '" + dir.string() + "'" +
                        (ec ? ": " + ec.message() : std::string(": a file of that name is in the way")));
  if (std::filesystem::is_directory(p)) throw clouds::Error(std::string(flag) + ": '" + p.string() + "' is a directory");
}

/// Writes `text` to `path` through a temporary beside it renamed over it, as libclouds'
/// own writers do, so that a reader never sees half a file and a failed write leaves none.
void writeTextAtomically(const std::filesystem::path& path, const std::string& text, const char* flag) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& why) {
    throw clouds::Error(std::string(flag) + ": cannot write '" + path.string() + "': " + why);
  };
  if (path.filename().empty()) fail("not a file path");
  const fs::path dir = path.parent_path();
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (!dir.empty() && !fs::is_directory(dir)) fail("cannot create its directory '" + dir.string() + "'");
  if (fs::is_directory(path, ec)) fail("is a directory");
  fs::path tmp = path;
  // unique to this writer, as libclouds' own temporaries are (two writers may share a pid)
  std::random_device rd;
  char tail[24];
  std::snprintf(tail, sizeof tail, "-%08x%08x", unsigned(rd()), unsigned(rd()));
  tmp += ".tmp-" + std::to_string(::getpid()) + tail;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail(std::strerror(errno));
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int writeErrno = errno;
  // fclose flushes: a full disk shows up here, not in fwrite
  const bool closed = std::fclose(f) == 0;
  const int closeErrno = errno;
  if (!wrote || !closed) {
    fs::remove(tmp, ec);
    fail(std::strerror(wrote ? closeErrno : writeErrno));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    fail("rename of the temporary file failed: " + why);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cloudrender: render a Nubis-style volumetric cloud plate (libclouds)"};
  std::string scenePath, outPath, previewPath, dumpPath, dumpTexturesDir;
  apps::SceneFlags flags;
  int threads = 0, tile = 16;
  std::string isa = "auto", rangeText, blendText, cropText, projection = "pinhole";
  double fps = 24;
  bool quiet = false, skipExisting = false, noTextureCache = false, writeAfter = false;
  app.add_option("scene", scenePath, "scene file (libclouds-scene/1 JSON); default: the built-in scene")
      ->check(CLI::ExistingFile);
  CLI::Option* output =
      app.add_option("-o,--output", outPath, "output plate (OpenEXR, premultiplied RGBA + AOV layers); required "
                                             "unless --dump-uniforms is given");
  app.add_option("--preview", previewPath, "also write a PNG of the plate over the scene's background")->needs(output);
  app.add_option("--dump-textures", dumpTexturesDir,
                 "write the texels a GPU port uploads (both volumes' mip levels as TGA slices, the 2D textures as "
                 "TGA, textures.json) into this directory; without -o nothing is rendered");
  app.add_option("--dump-uniforms", dumpPath,
                 "write the constants a GPU port takes for this scene (uniform block with std140 offsets, camera, "
                 "cloud-image size, every frame's jitter; docs/PORTING.md) as JSON; without -o nothing is rendered");
  flags.add(app);
  app.add_option("--threads", threads, "worker threads, 0 = all cores (the result does not depend on it)")
      ->check(CLI::Range(0, 1024));
  app.add_option("--tile", tile, "tile size in cloud pixels (the result does not depend on it)")
      ->check(CLI::Range(1, 4096));
  app.add_flag("--write-after", writeAfter,
               "write the EXR after the render rather than band by band while it renders (the same file; the "
               "summary's render time is then the render alone)");
  app.add_option("--projection", projection,
                 "pinhole (the scene's camera), latlong (a 2:1 sky dome, OpenEXR envmap layout, +Y up; the height "
                 "defaults to width / 2) or cubemap (OpenEXR cube layout N x 6N; the height defaults to 6 x width)")
      ->capture_default_str();
  app.add_option("--isa", isa, "kernel instruction set (the result does not depend on it)")
      ->check(CLI::IsMember({"auto", "scalar", "sse4", "avx2", "avx512"}));
  std::string compression = clouds::exrCompressionName(clouds::PlateExrOptions{}.compression), aovs = "default";
  app.add_option("--compression", compression,
                 "EXR compression: rle, zip, zips, piz, none (lossless; rle the fastest that compresses, zip and piz "
                 "the smallest), b44 (lossy on the HALF layers), dwaa (lossy: rounds R, G, B and the Y mattes to half and "
                 "quantises them; not for a reference plate)")
      ->capture_default_str();
  app.add_option("--aovs", aovs,
                 "EXR layers, comma-separated: rgba, transmittance, cloud_distance, samples, beauty, depth, "
                 "cloud_shadow, all, default (all but samples), none (the main RGBA only)")
      ->capture_default_str();
  app.add_option("--range", rangeText,
                 "render frames FIRST-LAST[xSTEP] (e.g. 1-240, 1-240x2, 7) in one process: frame n at time_s + n / "
                 "fps; '#' in -o and --preview marks the zero-padded frame number (plate.####.exr)");
  app.add_option("--fps", fps, "frames per second of --range")->capture_default_str();
  app.add_option("--blend-range", blendText,
                 "with --range: weather.blend follows the frames, 0 at FIRST to 1 at LAST (towards weather.next_seed)");
  app.add_option("--crop", cropText,
                 "render only the pixel box X0,Y0,X1,Y1 ([X0, X1) x [Y0, Y1), row 0 = top), written as the EXR's data "
                 "window of the whole frame: its pixels have the whole frame's bits (paste the parts with cloudstitch)");
  app.add_flag("--skip-existing", skipExisting, "with --range: leave frames whose plate (and preview) is already there");
  app.add_flag("--no-texture-cache", noTextureCache,
               "bake and decode the textures without the persistent cache (also: CLOUDS_CACHE=off)");
  app.add_flag("-q,--quiet", quiet, "no progress bar");
  app.footer(
      "Renders SCENE (or the built-in scene) to -o; with --dump-uniforms as well it first writes the GPU port's\n"
      "constants of that same scene, flags applied; --dump-uniforms without -o only writes them (no textures are\n"
      "loaded, nothing is rendered). --range renders a sequence in one process, each frame with the bits it has\n"
      "alone; --skip-existing resumes a stopped one. Any bad input: a message naming the file or key, exit 1, no\n"
      "output file.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (outPath.empty() && dumpPath.empty() && dumpTexturesDir.empty())
    return app.exit(CLI::RequiredError("--output (or --dump-uniforms, --dump-textures)"));

  bool dumped = false;
  try {
    // parsed before anything is read or written: a bad value fails at once and leaves no file
    auto parsed = [](const char* flag, auto parse) {
      try {
        return parse();
      } catch (const clouds::Error& e) {
        throw clouds::Error(std::string(flag) + ": " + e.what());
      }
    };
    clouds::PlateExrOptions exrOptions;
    exrOptions.threads = threads;
    exrOptions.compression = parsed("--compression", [&] { return clouds::parseExrCompression(compression); });
    exrOptions.layers = parsed("--aovs", [&] { return clouds::parsePlateLayers(aovs); });
    const auto t0 = std::chrono::steady_clock::now();
    clouds::Scene scene = scenePath.empty() ? clouds::defaultScene() : clouds::loadScene(scenePath);
    flags.apply(scene);
    const clouds::Projection proj = parsed("--projection", [&] { return clouds::parseProjection(projection); });
    // a sky dome's height follows from its width unless given (and its width from the height)
    if (proj == clouds::Projection::LatLong) {
      if (!flags.height) scene.height = std::max(1, scene.width / 2);
      else if (!flags.width) scene.width = 2 * scene.height;
    } else if (proj == clouds::Projection::CubeMap) {
      if (!flags.height) scene.height = 6 * scene.width;
      else if (!flags.width) scene.width = std::max(1, scene.height / 6);
    }
    clouds::validateScene(scene);
    // A dome's size that its layout cannot have: refused here, before the textures load, and
    // named by the flag (the renderer refuses it too, but cannot say where the size came from).
    const std::string size = std::to_string(scene.width) + "x" + std::to_string(scene.height);
    if (proj == clouds::Projection::LatLong && scene.width != 2 * scene.height)
      throw clouds::Error("--projection latlong: a lat-long map is 2:1 (width = 2 x height), not " + size +
                          " (--width, --height or the scene's image size; the height defaults to width / 2, so an "
                          "odd width has none)");
    if (proj == clouds::Projection::CubeMap && scene.height != 6 * scene.width)
      throw clouds::Error("--projection cubemap: a cube map is N x 6N (height = 6 x width), not " + size +
                          " (--width, --height or the scene's image size; the height defaults to 6 x width)");
    // The dump is of exactly the scene that would be rendered (the flags applied), and is
    // written first: it needs no textures, and a bad path fails before a long render.
    if (!dumpPath.empty()) {
      writeTextAtomically(dumpPath, clouds::portConstantsJson(scene), "--dump-uniforms");
      dumped = true;
      if (outPath.empty() && dumpTexturesDir.empty()) {
        const clouds::PortFrame p = clouds::portFrame(scene);
        std::printf("cloudrender: port constants of %dx%d (clouds %dx%d, %zu uniforms in a %zu-byte std140 block, "
                    "%d frame%s) -> %s\n",
                    p.width, p.height, p.cloudWidth, p.cloudHeight, clouds::shaderUniformLayout().size(),
                    clouds::shaderUniformBlockSize(), p.frames, p.frames == 1 ? "" : "s", dumpPath.c_str());
        return 0;
      }
    }
    ProgressBar bar(!quiet);
    clouds::TextureCacheOptions cacheOptions;
    cacheOptions.persistent = !noTextureCache;
    if (!dumpTexturesDir.empty() && outPath.empty()) {
      auto textures = clouds::loadTextures(scene, [&](float f) { bar("textures", f); }, cacheOptions);
      clouds::writePortTextures(dumpTexturesDir, *textures);
      std::printf("cloudrender: the scene's textures as a port uploads them -> %s\n", dumpTexturesDir.c_str());
      return 0;
    }
    // The frames: the scene itself, or --range, frame n at time_s + n / fps. Each frame is a
    // pure function of the scene and n, so it has the same bits alone or in a sequence; the
    // sequence reuses the loaded textures, the plate's buffers and its terrain.
    const bool sequence = !rangeText.empty();
    std::vector<int> frameList = {0};
    if (sequence) {
      frameList = cloudrender::parseFrameRange(rangeText).frames();
      if (!(fps > 0) || !std::isfinite(fps)) throw clouds::Error("--fps: expected a number > 0");
      if (frameList.size() > 1 && !cloudrender::hasFramePlaceholder(outPath))
        throw clouds::Error("--output: " + std::to_string(frameList.size()) + " frames need '#' in the name for the "
                            "frame number (e.g. plate.####.exr), got \"" + outPath + "\"");
      if (frameList.size() > 1 && !previewPath.empty() && !cloudrender::hasFramePlaceholder(previewPath))
        throw clouds::Error("--preview: " + std::to_string(frameList.size()) + " frames need '#' in the name, got \"" +
                            previewPath + "\"");
      cloudrender::expandFramePattern(outPath, frameList[0], "--output");  // one run of '#' only
      if (!previewPath.empty()) cloudrender::expandFramePattern(previewPath, frameList[0], "--preview");
    }
    if (!blendText.empty()) {
      if (!scene.weather.next_seed)
        throw clouds::Error("--blend-range: the weather blends towards weather.next_seed, which the scene does not set");
      if (!scene.textures.weather.empty())
        throw clouds::Error("--blend-range: the scene reads its weather map from a file (textures.weather), which "
                            "does not blend");
    }
    const cloudrender::FrameRange blendRange =
        blendText.empty() ? cloudrender::FrameRange{} : cloudrender::parseFrameRange(blendText, "--blend-range");
    clouds::RenderOptions::PixelBox crop;
    if (!cropText.empty()) {
      crop = cloudrender::parseCropBox(cropText, scene.width, scene.height);
      if (!previewPath.empty()) throw clouds::Error("--crop: a preview is of a whole frame; render the preview without --crop");
    }
    const clouds::Scene base = scene;
    auto frameScene = [&](int n) {
      clouds::Scene s = base;
      if (sequence) s.time_s = float(double(base.time_s) + double(n) / fps);
      if (!blendText.empty()) {
        const double span = double(blendRange.last) - double(blendRange.first);
        const double t = span > 0 ? (double(n) - double(blendRange.first)) / span : (n >= blendRange.first ? 1.0 : 0.0);
        s.weather.blend = float(std::clamp(t, 0.0, 1.0));
      }
      return s;
    };
    auto outputOf = [&](int n) { return sequence ? cloudrender::expandFramePattern(outPath, n) : outPath; };
    auto previewOf = [&](int n) { return sequence ? cloudrender::expandFramePattern(previewPath, n) : previewPath; };
    /// A frame already there: a complete EXR plate (the writers are atomic, so a file is whole
    /// or absent; one that does not read is rendered again).
    auto alreadyRendered = [&](int n) {
      if (!std::filesystem::exists(outputOf(n)) || (!previewPath.empty() && !std::filesystem::exists(previewOf(n))))
        return false;
      try {
        // a plate of this frame: the crop's box in the scene's frame, or the whole frame
        const clouds::ExrWindow w = clouds::readExrWindow(outputOf(n));
        int lw = 0, lh = 0;
        clouds::readExrLayer(outputOf(n), "", &lw, &lh);  // (and its pixels read)
        const bool frameOk = w.displayWidth == base.width && w.displayHeight == base.height;
        return frameOk && (crop.empty() ? w.x0 == 0 && w.y0 == 0 && w.width == base.width && w.height == base.height
                                        : w.x0 == crop.x0 && w.y0 == crop.y0 && w.width == crop.x1 - crop.x0 &&
                                              w.height == crop.y1 - crop.y0);
      } catch (const clouds::Error&) {
        return false;
      }
    };

    clouds::Plate plate;  // reused by every frame: its buffers and terrain
    size_t done = 0, skipped = 0;
    const auto tSeq = std::chrono::steady_clock::now();
    for (size_t k = 0; k < frameList.size(); ++k) {
      const int n = frameList[k];
      const std::string out = outputOf(n), previewOut = previewOf(n);
      if (skipExisting && alreadyRendered(n)) {
        ++skipped;
        if (!quiet && sequence) std::fprintf(stderr, "cloudrender: frame %d exists, skipped (%s)\n", n, out.c_str());
        continue;
      }
      const clouds::Scene frame = frameScene(n);
      clouds::validateScene(frame);
      ensureParent(out, "--output");
      if (!previewOut.empty()) ensureParent(previewOut, "--preview");
      const auto tf = std::chrono::steady_clock::now();
      auto textures = clouds::loadTextures(frame, [&](float f) { bar("textures", f); }, cacheOptions);
      if (!dumpTexturesDir.empty() && k == 0) clouds::writePortTextures(dumpTexturesDir, *textures);
      const auto t1 = std::chrono::steady_clock::now();
      clouds::RenderOptions opt;
      opt.threads = threads;
      opt.tileSize = tile;
      opt.isa = clouds::parseIsa(isa);
      opt.progress = [&](float f) { bar("render", f); };
      opt.crop = crop;
      opt.projection = proj;
      // The EXR is written while the plate renders, band by band: "write" below is what is
      // left of it after the render (the last rows, the header's numbers, the rename) and
      // the preview.
      const auto tr = std::chrono::steady_clock::now();
      if (writeAfter) {
        clouds::renderPlate(frame, *textures, plate, opt);
        clouds::writePlateExr(out, frame, plate, exrOptions);
      } else {
        clouds::renderPlateExr(out, frame, *textures, plate, opt, exrOptions);
      }
      const double renderSeconds = plate.renderSeconds, densitySamples = plate.densitySamples;
      const clouds::RenderTimings timings = plate.timings;
      const std::string kernel = plate.kernel;
      if (!previewOut.empty()) {
        try {
          clouds::writePng(previewOut, clouds::compositePreview(frame, plate));
        } catch (...) {
          std::filesystem::remove(out);  // all or nothing
          throw;
        }
      }
      const double writeSecs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count() - renderSeconds;
      ++done;
      const double texSecs = std::chrono::duration<double>(t1 - (sequence ? tf : t0)).count();
      const int ds = frame.clouds.downsample;
      const double cloudPixels = double(frame.width / ds) * (frame.height / ds);
      if (sequence) {
        // progress and an ETA over the whole range, from the frames rendered so far
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - tSeq).count();
        const size_t left = frameList.size() - k - 1;
        if (!quiet)
          std::fprintf(stderr, "cloudrender: frame %d (%zu/%zu, %.0f%%) %.3f s render, %.3f s in all; ETA %.1f s -> %s\n",
                       n, k + 1, frameList.size(), 100.0 * double(k + 1) / double(frameList.size()), renderSeconds,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count(),
                       left ? elapsed / double(done) * double(left) : 0.0, out.c_str());
        continue;
      }
      std::printf("cloudrender: %dx%d (clouds %dx%d, %d steps, %d frame%s) in %.3f s render + %.3f s textures + "
                  "%.3f s write, %.2f Mpx/s, %.1f M density samples, %s -> %s\n",
                  frame.width, frame.height, frame.width / ds, frame.height / ds, frame.clouds.steps,
                  frame.clouds.temporal ? frame.clouds.frames : 1,
                  (frame.clouds.temporal ? frame.clouds.frames : 1) == 1 ? "" : "s", renderSeconds, texSecs, writeSecs,
                  cloudPixels / renderSeconds * 1e-6, densitySamples * 1e-6, kernel.c_str(), out.c_str());
      if (frame.terrain)
        std::printf("cloudrender: terrain %.3f s of it: build %.3f s, cloud-shadow map %.3f s, full-resolution pass "
                    "%.3f s; ray queries %.3f CPU s for %.2f M rays (clouds %.3f s, upscale %.3f s)\n",
                    timings.terrainBuild + timings.cloudShadowMap + timings.terrainCompose, timings.terrainBuild,
                    timings.cloudShadowMap, timings.terrainCompose, timings.traceCpu, double(timings.rays) * 1e-6,
                    timings.clouds, timings.upscale);
    }
    if (sequence)
      std::printf("cloudrender: %zu frame%s of %s rendered, %zu skipped, in %.2f s -> %s\n", done, done == 1 ? "" : "s",
                  rangeText.c_str(), skipped,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - tSeq).count(), outPath.c_str());
  } catch (const std::exception& e) {
    std::error_code ec;
    if (dumped) std::filesystem::remove(dumpPath, ec);  // all or nothing: no dump of a failed render
    std::fprintf(stderr, "cloudrender: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
