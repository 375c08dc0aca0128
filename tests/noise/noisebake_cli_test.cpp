// noisebake end to end: files written, readable and equal to the library's bakes; bad
// options and unwritable directories fail with a message naming the option.
// Skipped when the noisebake binary has not been built next to the tests.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "clouds/image_io.h"
#include "clouds/noise.h"

namespace clouds {
namespace {

namespace fs = std::filesystem;

const fs::path kNoisebake = fs::path(CLOUDS_BINARY_DIR) / "apps" / "noisebake" / "noisebake";

struct CliRun { int rc; std::string out, err; };
CliRun run(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd = kNoisebake.string() + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

class NoisebakeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kNoisebake)) GTEST_SKIP() << "noisebake not built at " << kNoisebake;
    scratch_ = fs::temp_directory_path() / ("clouds_noisebake_test_" + std::to_string(::getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override {
    if (!scratch_.empty()) fs::remove_all(scratch_);
  }
  fs::path scratch_;
};

TEST_F(NoisebakeCli, WritesEveryTextureAsTheLibraryBakesIt) {
  const fs::path dir = scratch_ / "new" / "dir";  // created, parents included
  const CliRun r = run("--out " + dir.string() +
                        " --shape-size 16 --detail-size 8 --curl-size 16 --blue-size 16 --weather-size 24"
                        " --alto-size 32x16 --seed 3 --weather-seed 5 --preview",
                    scratch_);
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* f : {"shapePacked.tga", "shape.tga", "shapePacked.exr", "shape.exr", "shapePacked_preview.png",
                        "detailPacked.tga", "detail.tga", "detailPacked.exr", "detail.exr", "curl.png", "curl.exr",
                        "blueNoise.png", "blueNoise.exr", "weather.png", "weather.exr", "alto.png", "alto.exr"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // One timing line per texture on stdout; no progress bar (stderr is not a terminal).
  int lines = 0;
  for (char c : r.out) lines += c == '\n';
  EXPECT_EQ(lines, 6) << r.out;
  EXPECT_EQ(r.err, "");

  ShapeBakeOptions so;
  so.size = 16;
  so.seed = 3;
  const ShapeVolumes shape = bakeShape(so);
  const Volume8 packed = readVolume8(dir / "shapePacked.tga");
  EXPECT_EQ(packed.width, 16);
  ASSERT_EQ(packed.channels, 4);  // r, g, b, a of the TGA; the packed value in r, g and b
  const Volume8 expectedPacked = quantizeFloor(shape.packed);
  for (size_t i = 0; i < expectedPacked.texels.size(); ++i) ASSERT_EQ(packed.texels[4 * i], expectedPacked.texels[i]) << i;
  Metadata md;
  const VolumeF exr = readVolumeExr(dir / "shape.exr", &md);
  EXPECT_EQ(exr.texels, shape.rgba.texels);
  EXPECT_EQ(md["seed"], "3");
  EXPECT_NE(md["what"].find("shape"), std::string::npos);

  WeatherBakeOptions wo;
  wo.size = 24;
  wo.seed = 5;
  const Image8 weather = readImage8(dir / "weather.png");
  const Image8 expected = quantizeNearest(bakeWeather(wo));
  ASSERT_EQ(weather.width, 24);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(weather.at(x, y, c), expected.at(x, y, c)) << x << "," << y;
  const ImageF alto = readImageF(dir / "alto.exr");
  EXPECT_EQ(alto.width, 32);
  EXPECT_EQ(alto.height, 16);
}

TEST_F(NoisebakeCli, OnlyAndQuiet) {
  const CliRun r = run("--out " + scratch_.string() + " --only curl,blue --curl-size 8 --blue-size 8 --quiet", scratch_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(fs::exists(scratch_ / "curl.png"));
  EXPECT_TRUE(fs::exists(scratch_ / "blueNoise.exr"));
  EXPECT_FALSE(fs::exists(scratch_ / "shapePacked.tga"));
}

TEST_F(NoisebakeCli, BadOptionsNameTheOption) {
  struct Case { std::string args, option; };
  for (const Case& c : {Case{"--only shape,clouds", "--only"}, Case{"--shape-size 0", "--shape-size"},
                        Case{"--alto-size 1024", "--alto-size"}, Case{"--blue-size many", "--blue-size"}}) {
    const CliRun r = run("--out " + scratch_.string() + " " + c.args, scratch_);
    EXPECT_NE(r.rc, 0) << c.args;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << c.args << ": " << r.err;
  }
  const CliRun missing = run("--seed 1", scratch_);
  EXPECT_NE(missing.rc, 0);
  EXPECT_NE(missing.err.find("--out"), std::string::npos) << missing.err;
}

TEST_F(NoisebakeCli, UnwritableDirectoryFails) {
  std::ofstream(scratch_ / "a_file") << "x";
  const CliRun r = run("--out " + (scratch_ / "a_file" / "sub").string() + " --only curl", scratch_);
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

// The volumes' float EXRs in any lossless compression hold the same floats; a lossy one is refused.
TEST_F(NoisebakeCli, VolumeCompressionIsLosslessOnly) {
  std::vector<float> first;
  for (const char* c : {"none", "zip", "piz"}) {
    const fs::path out = scratch_ / c;
    const CliRun r = run("--out " + out.string() + " --only detail --detail-size 8 --quiet --volume-compression " + c, scratch_);
    ASSERT_EQ(r.rc, 0) << c << ": " << r.err;
    const clouds::VolumeF v = clouds::readVolumeExr(out / "detail.exr");
    if (first.empty()) first = v.texels;
    EXPECT_EQ(v.texels, first) << c;
  }
  const CliRun lossy = run("--out " + (scratch_ / "l").string() + " --only detail --volume-compression dwaa", scratch_);
  EXPECT_EQ(lossy.rc, 1);
  EXPECT_NE(lossy.err.find("--volume-compression: dwaa is lossy"), std::string::npos) << lossy.err;
  EXPECT_FALSE(fs::exists(scratch_ / "l" / "detail.exr"));
}

}  // namespace
}  // namespace clouds
