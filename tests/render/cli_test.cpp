// cloudrender on bad input: a clear message naming the file or key, a non-zero exit, and
// no output file left behind; its dump of a GPU port's constants (--dump-uniforms); and its
// sky domes (--projection), read back with OpenEXR itself.
#include <OpenEXR/ImfEnvmap.h>
#include <OpenEXR/ImfEnvmapAttribute.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

#include "clouds/error.h"
#include "clouds/gpu_port.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "clouds/scene.h"

#ifdef CLOUDS_CLOUDRENDER

namespace fs = std::filesystem;

namespace {

struct ProcessResult {
  int status;
  std::string output;
};

ProcessResult run(const std::string& args) {
  std::string cmd = std::string(CLOUDS_CLOUDRENDER) + " " + args + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (f && fgets(buf, sizeof buf, f)) out += buf;
  int st = f ? pclose(f) : -1;
  return {st, out};
}

class CloudrenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("cloudrender_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
  bool dirHasOnly(std::initializer_list<std::string> names) {
    size_t n = 0;
    for (auto& e : fs::directory_iterator(dir)) {
      (void)e;
      ++n;
    }
    if (n != names.size()) return false;
    for (const std::string& name : names)
      if (!fs::exists(dir / name)) return false;
    return true;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static int exitStatus(const ProcessResult& r) { return WIFEXITED(r.status) ? WEXITSTATUS(r.status) : -1; }
  fs::path dir;
};

}  // namespace

TEST_F(CloudrenderCli, RendersATinyPlateAndPreview) {
  ProcessResult r = run("--width 32 --height 18 --steps 8 -q -o " + (dir / "p.exr").string() + " --preview " +
              (dir / "p.png").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "p.exr"));
  EXPECT_TRUE(fs::exists(dir / "p.png"));
  EXPECT_NE(r.output.find("32x18"), std::string::npos) << r.output;
}

TEST_F(CloudrenderCli, MissingSceneFile) {
  ProcessResult r = run((dir / "nope.json").string() + " -o " + (dir / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("nope.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "p.exr"));
}

TEST_F(CloudrenderCli, MalformedJsonAndUnknownKeyAndRange) {
  auto bad = write("bad.json", "{\"clouds\": {");
  ProcessResult r = run(bad.string() + " -o " + (dir / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("bad.json: malformed JSON"), std::string::npos) << r.output;
  auto unk = write("unk.json", "{\"clouds\": {\"steps\": 8, \"colour\": 1}}");
  r = run(unk.string() + " -o " + (dir / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("clouds.colour: unknown key"), std::string::npos) << r.output;
  auto rng = write("rng.json", "{\"clouds\": {\"coverage\": 7}}");
  r = run(rng.string() + " -o " + (dir / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("clouds.coverage: expected a number in [0, 2], got 7"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "p.exr"));
}

TEST_F(CloudrenderCli, MissingTextureNamesTheFile) {
  auto s = write("tex.json", "{\"textures\": {\"weather\": \"missing-weather.png\"}}");
  ProcessResult r = run(s.string() + " --width 8 --height 8 -o " + (dir / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("missing-weather.png"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "p.exr"));
}

TEST_F(CloudrenderCli, UnwritableOutput) {
  write("afile", "x");
  ProcessResult r = run("--width 8 --height 8 --steps 4 -q -o " + (dir / "afile" / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("afile"), std::string::npos) << r.output;
  EXPECT_TRUE(dirHasOnly({"afile"}));
}

TEST_F(CloudrenderCli, BadOptionValue) {
  ProcessResult r = run("--steps 999 -o " + (dir / "p.exr").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--steps"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "p.exr"));
}

// The dump is portConstantsJson of exactly the scene that would be rendered: the file with
// every command-line override applied.
TEST_F(CloudrenderCli, DumpUniformsIsTheSceneWithItsOverrides) {
  auto scene = write("s.json", "{\"clouds\": {\"coverage\": 0.6, \"temporal\": false}, \"sun\": {\"elevation_deg\": -10}}");
  ProcessResult r = run(scene.string() + " --width 64 --height 36 --steps 16 --downsample 4 --frames 3 --seed 7 "
                        "--time 12.5 --dump-uniforms " + (dir / "u.json").string());
  ASSERT_EQ(exitStatus(r), 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "u.json"));
  clouds::Scene s = clouds::loadScene(scene);
  s.width = 64, s.height = 36, s.clouds.steps = 16, s.clouds.downsample = 4;
  s.clouds.frames = 3, s.clouds.temporal = true, s.clouds.seed = 7, s.time_s = 12.5f;
  EXPECT_EQ(read(dir / "u.json"), clouds::portConstantsJson(s));
  // and not the file's scene alone
  EXPECT_NE(read(dir / "u.json"), clouds::portConstantsJson(clouds::loadScene(scene)));
}

TEST_F(CloudrenderCli, DumpUniformsWithoutOutputRendersNothing) {
  // a texture that does not exist: a render would fail on it, the dump needs none
  auto scene = write("s.json", "{\"textures\": {\"weather\": \"missing-weather.png\"}}");
  ProcessResult r = run(scene.string() + " --width 32 --height 18 --dump-uniforms " + (dir / "u.json").string());
  EXPECT_EQ(exitStatus(r), 0) << r.output;
  EXPECT_TRUE(dirHasOnly({"s.json", "u.json"}));
  EXPECT_EQ(r.output.find("Mpx/s"), std::string::npos) << r.output;  // no render summary
  EXPECT_NE(r.output.find("u.json"), std::string::npos) << r.output;
}

TEST_F(CloudrenderCli, DumpUniformsAndRender) {
  ProcessResult r = run("--width 32 --height 18 --steps 8 -q -o " + (dir / "p.exr").string() + " --dump-uniforms " +
                        (dir / "u.json").string());
  EXPECT_EQ(exitStatus(r), 0) << r.output;
  EXPECT_TRUE(dirHasOnly({"p.exr", "u.json"}));
  EXPECT_NE(r.output.find("Mpx/s"), std::string::npos) << r.output;
  clouds::Scene s = clouds::defaultScene();
  s.width = 32, s.height = 18, s.clouds.steps = 8;
  EXPECT_EQ(read(dir / "u.json"), clouds::portConstantsJson(s));
}

TEST_F(CloudrenderCli, DumpUniformsUnwritablePath) {
  write("afile", "x");
  const std::string bad = (dir / "afile" / "u.json").string();
  ProcessResult r = run("--width 8 --height 8 --dump-uniforms " + bad);
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
  EXPECT_TRUE(dirHasOnly({"afile"}));
  // a directory in the file's place: refused, nothing written into it
  fs::create_directories(dir / "d");
  r = run("--width 8 --height 8 --dump-uniforms " + (dir / "d").string());
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find((dir / "d").string()), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir / "d"));
  EXPECT_TRUE(dirHasOnly({"afile", "d"}));
}

TEST_F(CloudrenderCli, FailedRenderLeavesNoDump) {
  auto scene = write("s.json", "{\"textures\": {\"weather\": \"missing-weather.png\"}}");
  ProcessResult r = run(scene.string() + " --width 8 --height 8 -o " + (dir / "p.exr").string() + " --dump-uniforms " +
                        (dir / "u.json").string());
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find("missing-weather.png"), std::string::npos) << r.output;
  EXPECT_TRUE(dirHasOnly({"s.json"}));
}

TEST_F(CloudrenderCli, NeedsAnOutputOrADump) {
  ProcessResult r = run("--width 8 --height 8");
  EXPECT_NE(exitStatus(r), 0) << r.output;
  EXPECT_NE(r.output.find("--output"), std::string::npos) << r.output;
  EXPECT_TRUE(dirHasOnly({}));
}

// --- --aovs and --compression ---

namespace {

// The compression byte of an EXR header (attribute "compression" of type "compression"):
// read from the file's bytes, not through OpenEXR or libclouds.
int exrCompressionByte(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string key("compression\0compression\0\x01\0\0\0", 28);
  const size_t at = bytes.find(key);
  return at == std::string::npos ? -1 : int(uint8_t(bytes[at + key.size()]));
}

// Whether the file has the layer (readExrLayer refuses one it lacks).
bool hasLayer(const fs::path& p, const std::string& layer) {
  try {
    (void)clouds::readExrLayer(p, layer, nullptr, nullptr);
    return true;
  } catch (const clouds::Error&) {
    return false;
  }
}

}  // namespace

TEST_F(CloudrenderCli, AovsAndCompressionChooseTheLayersAndTheMethod) {
  const std::string tiny = "--width 32 --height 18 --steps 8 --frames 1 -q ";
  ProcessResult r = run(tiny + "--aovs rgba,samples --compression piz -o " + (dir / "p.exr").string());
  ASSERT_EQ(exitStatus(r), 0) << r.output;
  EXPECT_EQ(exrCompressionByte(dir / "p.exr"), 4);  // PIZ_COMPRESSION
  EXPECT_EQ(clouds::readExrLayer(dir / "p.exr", "", nullptr, nullptr).type, clouds::ExrPixelType::Float);
  const clouds::ExrLayer samples = clouds::readExrLayer(dir / "p.exr", "samples", nullptr, nullptr);
  EXPECT_EQ(samples.type, clouds::ExrPixelType::Uint);  // one frame: the counts
  for (float v : samples.pixels) ASSERT_EQ(v, std::nearbyint(v));
  EXPECT_FALSE(hasLayer(dir / "p.exr", "transmittance"));
  EXPECT_FALSE(hasLayer(dir / "p.exr", "cloud_distance"));
  // The defaults: a lossless compression, the compositor's layers, no sample counts.
  r = run(tiny + "-o " + (dir / "d.exr").string());
  ASSERT_EQ(exitStatus(r), 0) << r.output;
  const std::map<std::string, int> byteOf = {{"none", 0}, {"rle", 1}, {"zips", 2}, {"zip", 3}, {"piz", 4}};
  const std::string defaultName = clouds::exrCompressionName(clouds::PlateExrOptions{}.compression);
  ASSERT_TRUE(byteOf.count(defaultName)) << defaultName << " is not lossless";
  EXPECT_EQ(exrCompressionByte(dir / "d.exr"), byteOf.at(defaultName));
  EXPECT_EQ(clouds::readExrLayer(dir / "d.exr", "transmittance", nullptr, nullptr).type, clouds::ExrPixelType::Half);
  EXPECT_TRUE(hasLayer(dir / "d.exr", "cloud_distance"));
  EXPECT_FALSE(hasLayer(dir / "d.exr", "samples"));
  // The same main layer whatever the compression and thread count (lossless ones), and an
  // --aovs none file is that layer alone.
  const clouds::ExrLayer main = clouds::readExrLayer(dir / "d.exr", "", nullptr, nullptr);
  for (const char* c : {"none", "rle", "zips", "zip", "piz"}) {
    SCOPED_TRACE(c);
    r = run(tiny + "--aovs none --threads 1 --compression " + std::string(c) + " -o " + (dir / "c.exr").string());
    ASSERT_EQ(exitStatus(r), 0) << r.output;
    EXPECT_EQ(clouds::readExrLayer(dir / "c.exr", "", nullptr, nullptr).pixels, main.pixels);
    EXPECT_FALSE(hasLayer(dir / "c.exr", "transmittance"));
  }
  // DWAA is lossy on the main layer.
  r = run(tiny + "--compression dwaa -o " + (dir / "w.exr").string());
  ASSERT_EQ(exitStatus(r), 0) << r.output;
  EXPECT_EQ(exrCompressionByte(dir / "w.exr"), 8);  // DWAA_COMPRESSION
  EXPECT_NE(clouds::readExrLayer(dir / "w.exr", "", nullptr, nullptr).pixels, main.pixels);
}

// --write-after writes the file that the band-by-band write does, after the render.
TEST_F(CloudrenderCli, WriteAfterGivesTheSameLayers) {
  const std::string tiny = "--width 48 --height 30 --steps 8 -q --aovs all --tile 4 ";
  ASSERT_EQ(exitStatus(run(tiny + "-o " + (dir / "s.exr").string())), 0);
  ASSERT_EQ(exitStatus(run(tiny + "--write-after -o " + (dir / "a.exr").string())), 0);
  for (const char* layer : {"", "transmittance", "cloud_distance", "samples"}) {
    SCOPED_TRACE(layer);
    const clouds::ExrLayer s = clouds::readExrLayer(dir / "s.exr", layer, nullptr, nullptr);
    const clouds::ExrLayer a = clouds::readExrLayer(dir / "a.exr", layer, nullptr, nullptr);
    EXPECT_EQ(s.type, a.type);
    ASSERT_EQ(s.pixels.size(), a.pixels.size());
    EXPECT_EQ(std::memcmp(s.pixels.data(), a.pixels.data(), s.pixels.size() * sizeof(float)), 0);
  }
  EXPECT_TRUE(dirHasOnly({"s.exr", "a.exr"}));
}

TEST_F(CloudrenderCli, BadAovsOrCompressionIsAnErrorAndNoFile) {
  const std::string out = " -o " + (dir / "p.exr").string() + " --preview " + (dir / "p.png").string();
  ProcessResult r = run("--width 8 --height 8 --steps 4 -q --compression lzw" + out);
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find("--compression: unknown EXR compression 'lzw'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("piz"), std::string::npos) << r.output;  // the valid names
  r = run("--width 8 --height 8 --steps 4 -q --aovs rgba,alpha" + out);
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find("--aovs: layer list 'rgba,alpha': unknown layer 'alpha'"), std::string::npos) << r.output;
  r = run("--width 8 --height 8 --steps 4 -q --aovs rgba," + out);
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find("--aovs"), std::string::npos) << r.output;
  // terrain layers only, of a scene without a terrain: nothing to write
  r = run("--width 8 --height 8 --steps 4 -q --aovs beauty,depth" + out);
  EXPECT_EQ(exitStatus(r), 1) << r.output;
  EXPECT_NE(r.output.find((dir / "p.exr").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("need a terrain"), std::string::npos) << r.output;
  EXPECT_TRUE(dirHasOnly({}));
}

// --- --projection ---

namespace {

/// What OpenEXR itself reads of a plate's header: its data and display windows' sizes and
/// the envmap attribute (-1 where there is none).
struct EnvmapHeader {
  int width = 0, height = 0, displayWidth = 0, displayHeight = 0, envmap = -1;
};
EnvmapHeader envmapHeader(const fs::path& p) {
  Imf::InputFile in(p.c_str());
  const Imf::Header& h = in.header();
  EnvmapHeader e;
  e.width = h.dataWindow().max.x - h.dataWindow().min.x + 1;
  e.height = h.dataWindow().max.y - h.dataWindow().min.y + 1;
  e.displayWidth = h.displayWindow().max.x - h.displayWindow().min.x + 1;
  e.displayHeight = h.displayWindow().max.y - h.displayWindow().min.y + 1;
  if (const auto* a = h.findTypedAttribute<Imf::EnvmapAttribute>("envmap")) e.envmap = int(a->value());
  return e;
}

}  // namespace

// A sky dome's size follows from the one side given (lat-long 2:1, the cube's six faces
// stacked N x 6N, as main.cpp derives them), and its EXR carries OpenEXR's envmap attribute
// so that a DCC reads it as an environment without being told.
TEST_F(CloudrenderCli, ProjectionsWriteEnvmapExrsOfTheirLayout) {
  const std::string tiny = "--steps 8 --frames 1 -q --aovs none ";
  struct Case {
    std::string args;
    int width, height, envmap;
  };
  const Case cases[] = {
      {"--projection latlong --width 64", 64, 32, Imf::ENVMAP_LATLONG},
      {"--projection latlong --height 20", 40, 20, Imf::ENVMAP_LATLONG},
      {"--projection latlong --width 48 --height 24", 48, 24, Imf::ENVMAP_LATLONG},
      {"--projection cubemap --width 8", 8, 48, Imf::ENVMAP_CUBE},
      {"--projection cubemap --height 60", 10, 60, Imf::ENVMAP_CUBE},
      {"--projection pinhole --width 32 --height 18", 32, 18, -1},  // the scene's camera: no envmap
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const fs::path out = dir / "dome.exr";
    ProcessResult r = run(tiny + c.args + " -o " + out.string());
    ASSERT_EQ(exitStatus(r), 0) << r.output;
    EXPECT_NE(r.output.find(std::to_string(c.width) + "x" + std::to_string(c.height)), std::string::npos) << r.output;
    const EnvmapHeader h = envmapHeader(out);
    EXPECT_EQ(h.width, c.width);
    EXPECT_EQ(h.height, c.height);
    EXPECT_EQ(h.displayWidth, c.width);
    EXPECT_EQ(h.displayHeight, c.height);
    EXPECT_EQ(h.envmap, c.envmap);
    // the pixels are there and hold the sky, not an empty map
    int w = 0, hh = 0;
    const clouds::ExrLayer main = clouds::readExrLayer(out, "", &w, &hh);
    ASSERT_EQ(main.pixels.size(), size_t(c.width) * c.height * 4);
    double sum = 0;
    for (float v : main.pixels) sum += v;
    EXPECT_GT(sum, 0.0);
    fs::remove(out);
    EXPECT_TRUE(dirHasOnly({}));
  }
}

// A projection the tool lacks, or a size its layout cannot have, is refused with a message
// that names the flag, exit 1, and neither the plate nor its preview written.
TEST_F(CloudrenderCli, BadProjectionOrDomeSizeIsAnErrorNamingTheFlag) {
  const std::string out = " --steps 8 --frames 1 -q -o " + (dir / "p.exr").string() + " --preview " +
                          (dir / "p.png").string();
  struct Case {
    std::string args, message, detail;
  };
  const Case cases[] = {
      {"--projection fisheye --width 32 --height 16", "--projection: unknown projection 'fisheye'",
       "(expected pinhole, latlong or cubemap)"},
      {"--projection latlong --width 65", "--projection latlong: ", "2:1 (width = 2 x height), not 65x32"},  // an odd width
      {"--projection latlong --width 64 --height 40", "--projection latlong: ", "not 64x40"},
      {"--projection cubemap --width 8 --height 50", "--projection cubemap: ", "N x 6N (height = 6 x width), not 8x50"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    ProcessResult r = run(c.args + out);
    EXPECT_EQ(exitStatus(r), 1) << r.output;
    EXPECT_NE(r.output.find("cloudrender: error: " + c.message), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.detail), std::string::npos) << r.output;
    EXPECT_TRUE(dirHasOnly({})) << r.output;
  }
}

#endif
