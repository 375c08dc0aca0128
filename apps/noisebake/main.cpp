// noisebake: bakes the textures of SHADER.md §2 into a directory.
//
// Thin app (STYLE.md 10): parse options, call the bakers of clouds/noise.h, write files with
// clouds/image_io.h. For each texture it writes what the renderer reads and a lossless copy:
//   shape    shapePacked.tga (the original's TGA-slice layout, floor quantisation, §2.1),
//            shape.tga (RGBA channels), shapePacked.exr, shape.exr
//   detail   detailPacked.tga, detail.tga (RGB), detailPacked.exr, detail.exr
//   curl     curl.png, curl.exr
//   blue     blueNoise.png (uniform byte histogram), blueNoise.exr
//   weather  weather.png (nearest quantisation, as a GPU render target), weather.exr
//   alto     alto.png, alto.exr
// --preview adds PNG contact sheets of the volumes. EXR files carry metadata: what, size,
// seed and the bake parameters.
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/task_group.h>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/noise.h"
#include "texture_size.h"

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTextures = {"shape", "detail", "curl", "blue", "weather", "alto"};

struct Options {
  clouds::ExrCompression volumeCompression = clouds::ExrCompression::None;
  fs::path out;
  std::vector<std::string> only;
  uint32_t seed = 0;
  int shapeSize = 128, detailSize = 32, curlSize = 128, blueSize = 128, weatherSize = 512;
  std::string altoSize = "1024x512";
  uint32_t weatherSeed = 1;
  bool preview = false, quiet = false;
};

// A one-line progress bar on stderr, drawn only when stderr is a terminal.
class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled) : label_(std::move(label)), enabled_(enabled) {}
  ~ProgressBar() {
    if (drawn_) std::fprintf(stderr, "\r\033[K");
  }
  void operator()(float fraction) {
    if (!enabled_) return;
    const int percent = int(fraction * 100.f + 0.5f);
    if (percent == last_) return;
    last_ = percent;
    const int width = 30, filled = percent * width / 100;
    std::fprintf(stderr, "\r%-8s [%s%s] %3d%%", label_.c_str(), std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), percent);
    std::fflush(stderr);
    drawn_ = true;
  }
  clouds::ProgressFn fn() {
    return [this](float f) { (*this)(f); };
  }

 private:
  std::string label_;
  bool enabled_;
  int last_ = -1;
  bool drawn_ = false;
};

class Baker {
 public:
  explicit Baker(const Options& opt) : opt_(opt), tty_(!opt.quiet && isatty(STDERR_FILENO)) {}

  void run(const std::string& what) {
    const auto t0 = std::chrono::steady_clock::now();
    written_.clear();
    std::string size;
    if (what == "shape") size = shape();
    else if (what == "detail") size = detail();
    else if (what == "curl") size = curl();
    else if (what == "blue") size = blue();
    else if (what == "weather") size = weather();
    else if (what == "alto") size = alto();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!opt_.quiet) {
      std::printf("%-8s %-10s bake %7.3f s  write %7.3f s ->", what.c_str(), size.c_str(), bakeSeconds_,
                  seconds - bakeSeconds_);
      for (const std::string& f : written_) std::printf(" %s", f.c_str());
      std::printf("\n");
      std::fflush(stdout);
    }
  }

 private:
  clouds::Metadata meta(const std::string& what, const std::string& size, uint32_t seed, const std::string& params) {
    return {{"what", what},
            {"size", size},
            {"seed", std::to_string(seed)},
            {"parameters", params},
            {"generator", "libclouds noisebake"}};
  }
  fs::path path(const std::string& name) {
    written_.push_back(name);
    return opt_.out / name;
  }
  // Runs a bake and records its duration (the timing line separates baking from writing).
  template <class F>
  auto timed(F&& bake) {
    const auto t0 = std::chrono::steady_clock::now();
    auto result = bake();
    bakeSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }
  static std::string cube(int n) { return std::to_string(n) + "^3"; }
  static std::string square(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

  /// The files of one texture, written at once: each is independent and atomic, and the
  /// float EXR of the shape alone was most of the bake's time when written after the others.
  /// The first error is rethrown once all have finished.
  static void writeAll(const std::vector<std::function<void()>>& writes) {
    tbb::task_group g;
    for (const auto& w : writes) g.run(w);
    g.wait();
  }

  void writeVolume(const fs::path& p, const clouds::VolumeF& v, const clouds::Metadata& md) const {
    clouds::ExrWriteOptions o;
    o.compression = opt_.volumeCompression;
    clouds::writeVolumeExr(p, v, md, o);
  }

  std::string shape() {
    clouds::ShapeBakeOptions o;
    o.size = opt_.shapeSize;
    o.seed = opt_.seed;
    ProgressBar bar("shape", tty_);
    const clouds::ShapeVolumes v = timed([&] { return clouds::bakeShape(o, bar.fn()); });
    std::ostringstream params;
    params << "SHADER.md 2.1 base shape; perlin(c, " << o.perlinFrequency << ", " << o.perlinOctaves
           << ") (glm 4D periodic); worley cells PW " << o.worleyBase * 2 << "," << o.worleyBase * 8 << ","
           << o.worleyBase * 14 << "; G 8,16,32; B 16,32,64; A 32,64; distances in cell units";
    const std::string size = cube(o.size);
    writeAll({[&] { clouds::writeVolumeTga(path("shapePacked.tga"), clouds::quantizeFloor(v.packed)); },
              [&] { clouds::writeVolumeTga(path("shape.tga"), clouds::quantizeFloor(v.rgba)); },
              [&] { writeVolume(path("shapePacked.exr"), v.packed, meta("shape packed", size, o.seed, params.str())); },
              [&] { writeVolume(path("shape.exr"), v.rgba, meta("shape rgba (PW, G, B, A)", size, o.seed, params.str())); }});
    if (opt_.preview) {
      clouds::writeVolumeContactSheet(path("shapePacked_preview.png"), v.packed);
      clouds::writeVolumeContactSheet(path("shape_preview.png"), v.rgba);
    }
    return size;
  }

  std::string detail() {
    clouds::DetailBakeOptions o;
    o.size = opt_.detailSize;
    o.seed = opt_.seed;
    ProgressBar bar("detail", tty_);
    const clouds::DetailVolumes v = timed([&] { return clouds::bakeDetail(o, bar.fn()); });
    const std::string params = "SHADER.md 2.1 detail; worley cells R 2,4,8; G 4,8,16; B 8,16; distances in cell units";
    const std::string size = cube(o.size);
    writeAll({[&] { clouds::writeVolumeTga(path("detailPacked.tga"), clouds::quantizeFloor(v.packed)); },
              [&] { clouds::writeVolumeTga(path("detail.tga"), clouds::quantizeFloor(v.rgb)); },
              [&] { writeVolume(path("detailPacked.exr"), v.packed, meta("detail packed", size, o.seed, params)); },
              [&] { writeVolume(path("detail.exr"), v.rgb, meta("detail rgb", size, o.seed, params)); }});
    if (opt_.preview) {
      clouds::writeVolumeContactSheet(path("detailPacked_preview.png"), v.packed);
      clouds::writeVolumeContactSheet(path("detail_preview.png"), v.rgb);
    }
    return size;
  }

  std::string curl() {
    const clouds::ImageF img = timed([&] { return clouds::bakeCurl(opt_.curlSize, opt_.seed); });
    const std::string size = square(img.width, img.height);
    const std::string params = "SHADER.md 2.3 curl; r = dpsi/dz, g = -dpsi/dx (x, z offsets), b = second field (y offset); "
                               "rgb = v*0.5+0.5";
    clouds::writePng(path("curl.png"), clouds::quantizeNearest(img), meta("curl", size, opt_.seed, params));
    clouds::writeImageExr(path("curl.exr"), img, meta("curl", size, opt_.seed, params));
    return size;
  }

  std::string blue() {
    ProgressBar bar("blue", tty_);
    const clouds::ImageF img = timed([&] { return clouds::bakeBlueNoise(opt_.blueSize, opt_.seed, bar.fn()); });
    const std::string size = square(img.width, img.height);
    const std::string params = "SHADER.md 2.3 blue noise; void and cluster, gaussian sigma 1.5; value (rank+0.5)/N^2";
    clouds::writePng(path("blueNoise.png"), clouds::quantizeBlueNoise(img), meta("blue noise", size, opt_.seed, params));
    clouds::writeImageExr(path("blueNoise.exr"), img, meta("blue noise", size, opt_.seed, params));
    return size;
  }

  std::string weather() {
    clouds::WeatherBakeOptions o;
    o.size = opt_.weatherSize;
    o.seed = opt_.weatherSeed;
    const clouds::ImageF img = timed([&] { return clouds::bakeWeather(o); });
    const clouds::WeatherRandom R = clouds::weatherRandom(o.seed);
    std::ostringstream params;
    params.precision(9);
    params << "SHADER.md 2.2 weather; R = (" << R.x << ", " << R.y << ", " << R.z << "); uv at texel centres";
    const std::string size = square(img.width, img.height);
    clouds::writePng(path("weather.png"), clouds::quantizeNearest(img), meta("weather", size, o.seed, params.str()));
    clouds::writeImageExr(path("weather.exr"), img, meta("weather", size, o.seed, params.str()));
    return size;
  }

  std::string alto() {
    const noisebake::TextureSize altoSize = noisebake::parseTextureSize(opt_.altoSize);
    const int w = altoSize.width, h = altoSize.height;
    const clouds::ImageF img = timed([&] { return clouds::bakeAlto(w, h, opt_.seed); });
    const std::string size = square(w, h);
    const std::string params = "SHADER.md 2.3 alto; warped anisotropic envelope x ridged fibres";
    clouds::writePng(path("alto.png"), clouds::quantizeNearest(img), meta("alto", size, opt_.seed, params));
    clouds::writeImageExr(path("alto.exr"), img, meta("alto", size, opt_.seed, params));
    return size;
  }

  const Options& opt_;
  bool tty_;
  double bakeSeconds_ = 0;
  std::vector<std::string> written_;
};

// Create the output directory and prove it writable before any bake starts.
void prepareOutput(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw clouds::Error("--out " + dir.string() + ": cannot create directory: " + ec.message());
  if (!fs::is_directory(dir)) throw clouds::Error("--out " + dir.string() + ": not a directory");
  const fs::path probe = dir / (".noisebake-probe-" + std::to_string(getpid()));
  {
    std::ofstream f(probe);
    if (!f) throw clouds::Error("--out " + dir.string() + ": directory is not writable");
  }
  fs::remove(probe, ec);
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"noisebake: bake the noise, curl, blue-noise, weather and alto textures of libclouds (SHADER.md 2)"};
  app.add_option("--out", opt.out, "output directory (created if missing)")->required();
  app.add_option("--only", opt.only, "comma-separated subset of: shape,detail,curl,blue,weather,alto")
      ->delimiter(',')
      ->check(CLI::IsMember(kTextures));
  app.add_option("--seed", opt.seed, "seed of the shape, detail, curl, blue-noise and alto bakes")->capture_default_str();
  app.add_option("--shape-size", opt.shapeSize, "shape volume texels per axis")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--detail-size", opt.detailSize, "detail volume texels per axis")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--curl-size", opt.curlSize, "curl texture side")->check(CLI::Range(3, 8192))->capture_default_str();
  app.add_option("--blue-size", opt.blueSize, "blue-noise texture side")->check(CLI::Range(2, 4096))->capture_default_str();
  app.add_option("--weather-size", opt.weatherSize, "weather map side")->check(CLI::Range(1, 16384))->capture_default_str();
  app.add_option("--alto-size", opt.altoSize, "alto texture size WxH")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            try {
              noisebake::parseTextureSize(s);
              return {};
            } catch (const clouds::Error& e) {
              return e.what();
            }
          },
          "WxH"))
      ->capture_default_str();
  app.add_option("--weather-seed", opt.weatherSeed, "seed of the weather map's random triple R")->capture_default_str();
  app.add_flag("--preview", opt.preview, "also write PNG contact sheets of the volumes");
  std::string volumeCompression = clouds::exrCompressionName(opt.volumeCompression);
  app.add_option("--volume-compression", volumeCompression,
                 "compression of the volumes' float EXRs: none, zip, zips, piz, rle (lossless); zip, piz and the others "
                 "save 5-8% of the 128^3 shape's 34 MB and take most of the write time")
      ->capture_default_str();
  app.add_flag("--quiet", opt.quiet, "no timing lines, no progress bar");
  CLI11_PARSE(app, argc, argv);
  try {
    opt.volumeCompression = clouds::parseExrCompression(volumeCompression);
    if (!clouds::exrCompressionIsLossless(opt.volumeCompression))
      throw clouds::Error("--volume-compression: " + volumeCompression + " is lossy; the volumes' EXRs are the lossless copies");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "noisebake: error: %s\n", e.what());
    return 1;
  }

  // Bake in the canonical order, each texture once.
  const std::set<std::string> chosen(opt.only.begin(), opt.only.end());
  try {
    prepareOutput(opt.out);
    Baker baker(opt);
    for (const std::string& t : kTextures)
      if (chosen.empty() || chosen.count(t)) baker.run(t);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "noisebake: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
