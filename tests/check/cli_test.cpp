// cloudcheck end to end: the built binary on EXR plates written here (and on a scene it
// renders itself): exit status 0/1/2 by verdict, 3 with the file named on bad input, the
// heat maps and the JSON report.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "clouds/check.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "render/seed_scene.h"

#ifdef CLOUDS_CLOUDCHECK

namespace fs = std::filesystem;
using namespace clouds;

namespace {

struct Result {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class CloudcheckCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() / ("cloudcheck-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  Result run(const std::string& args) {
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cmd = std::string(CLOUDS_CLOUDCHECK) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
  }
  /// A soft-edged cloud disc plate, premultiplied, with `offsetR` added to R everywhere and
  /// 0.3 to G at (bumpX, bumpY). Values are multiples of 2^-10, so that the differences are exact.
  fs::path plate(const std::string& name, int w, int h, float offsetR = 0.f, int bumpX = -1, int bumpY = -1) {
    std::vector<float> px(size_t(w) * h * 4, 0.f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double a = std::clamp((0.35 * w - std::hypot(x + 0.5 - 0.5 * w, y + 0.5 - 0.5 * h)) / 3.0, 0.0, 1.0);
        auto q = [](double v) { return float(std::round(v * 1024.0) / 1024.0); };
        float* p = &px[(size_t(y) * w + x) * 4];
        p[0] = q(0.8 * a) + offsetR, p[1] = q(0.85 * a), p[2] = q(0.95 * a), p[3] = q(a);
        if (x == bumpX && y == bumpY) p[1] += 0.3f;
      }
    const fs::path p = dir / name;
    writeLayeredExr(p, w, h, {{"", {"R", "G", "B", "A"}, px}});
    return p;
  }
  fs::path dir;
};

}  // namespace

TEST_F(CloudcheckCli, IdenticalPlatesPass) {
  const auto a = plate("a.exr", 48, 32);
  const Result r = run(a.string() + " " + a.string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PASS: the plates are identical"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean FLIP 0.000000"), std::string::npos) << r.out;
}

TEST_F(CloudcheckCli, OffsetFailsWithReportAndMaps) {
  const auto a = plate("a.exr", 48, 32), b = plate("b.exr", 48, 32, 0.05f);
  const fs::path json = dir / "r.json", heat = dir / "heat.png", flip = dir / "flip.png";
  const Result r = run(a.string() + " " + b.string() + " --json " + json.string() + " --heatmap " + heat.string() +
                       " --flipmap " + flip.string());
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL:"), std::string::npos);
  EXPECT_NE(r.out.find("uniform offset"), std::string::npos) << r.out;

  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_NEAR(j["channels"]["R"]["max_abs"].get<double>(), 0.05, 1e-6);
  EXPECT_NEAR(j["channels"]["R"]["mean_abs"].get<double>(), 0.05, 1e-6);
  EXPECT_TRUE(j["channels"]["G"]["psnr"].is_null());  // identical channel: infinite PSNR
  EXPECT_NEAR(j["channels"]["R"]["psnr"].get<double>(), 10 * std::log10(1 / 0.0025), 1e-3);
  EXPECT_DOUBLE_EQ(j["pixels"]["over_fail_percent"].get<double>(), 100.0);
  EXPECT_EQ(j["thresholds"]["fail"], 0.02);
  EXPECT_EQ(j["thresholds"]["failpercent"], 0.5);
  EXPECT_EQ(j["localisation"]["pattern"], "uniform");
  EXPECT_EQ(j["localisation"]["uniform_offset"]["channel"], "R");
  EXPECT_GT(j["flip"]["mean"].get<double>(), 0.0);
  EXPECT_EQ(j["localisation"]["bbox"], nlohmann::json::array({0, 0, 47, 31}));

  const Image8 hm = readImage8(heat), fm = readImage8(flip);
  EXPECT_EQ(hm.width, 48);
  EXPECT_GT(hm.height, 32);  // the legend strip below the image
  EXPECT_EQ(fm.width, 48);
  // 0.05 everywhere: one colour over the whole image part (row 0 of an Image8 is the bottom)
  const int top = hm.height - 1;
  for (int c = 0; c < 3; ++c) EXPECT_EQ(hm.at(0, top, c), hm.at(47, top - 31, c));
}

TEST_F(CloudcheckCli, OnePixelIsLocated) {
  const auto a = plate("a.exr", 48, 32), b = plate("b.exr", 48, 32, 0.f, 20, 11);
  const fs::path json = dir / "r.json";
  // 0.3 > --hardfail, on one isolated pixel: without a scene that warns, with idiff's rules it fails
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --no-ensemble").status, 2);
  const Result r = run(a.string() + " " + b.string() + " -q --json " + json.string());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("isolated"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["fragility"]["measured"], false);
  EXPECT_EQ(j["fragility"]["isolated_warned"], true);
  EXPECT_NE(j["fragility"]["unknown"].get<std::string>().find("no libclouds:scene header"), std::string::npos);
  EXPECT_EQ(j["all_channels"]["max_at"], nlohmann::json::array({20, 11}));
  EXPECT_EQ(j["all_channels"]["max_channel"], "G");
  EXPECT_EQ(j["localisation"]["pattern"], "isolated");
  EXPECT_EQ(j["localisation"]["centroid"], nlohmann::json::array({20.0, 11.0}));
  EXPECT_EQ(j["localisation"]["classes"]["isolated"]["pixels"], 1);
}

TEST_F(CloudcheckCli, ThresholdOptionsDecideTheExitStatus) {
  const auto a = plate("a.exr", 40, 20), b = plate("b.exr", 40, 20, 0.0625f);  // exact: 1/16 everywhere
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q").status, 2);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 0.0625 --warn 0.0625").status, 0);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 0.0625 --warn 0.06").status, 1);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 0.06 --failpercent 100 --warn 1").status, 0);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 0.06 --failpercent 99.9 --warn 1").status, 2);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 1 --warn 1 --hardfail 0.06").status, 2);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 1 --warn 1 --hardwarn 0.06").status, 1);
  EXPECT_EQ(run(a.string() + " " + b.string() + " -q --fail 1 --warn 1 --hardwarn 0.0625").status, 0);
}

TEST_F(CloudcheckCli, BadInputExitsThreeNamingTheFile) {
  const auto a = plate("a.exr", 16, 8), small = plate("small.exr", 8, 8);
  Result r = run(a.string() + " " + (dir / "missing.exr").string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("missing.exr"), std::string::npos) << r.err;

  std::ofstream(dir / "corrupt.exr", std::ios::binary) << "v/1\x01 this is not an EXR file at all";
  r = run((dir / "corrupt.exr").string() + " " + a.string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("corrupt.exr"), std::string::npos) << r.err;

  r = run(a.string() + " " + small.string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("size mismatch"), std::string::npos) << r.err;

  writeLayeredExr(dir / "y.exr", 16, 8, {{"", {"Y"}, std::vector<float>(16 * 8, 0.5f)}});
  r = run(a.string() + " " + (dir / "y.exr").string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("y.exr"), std::string::npos) << r.err;

  std::ofstream(dir / "bad.json") << "{\"clouds\": {";
  r = run((dir / "bad.json").string() + " " + a.string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;

  EXPECT_EQ(run(a.string() + " " + a.string() + " --failpercent 200").status, 3);
  EXPECT_EQ(run(a.string()).status, 3);
  EXPECT_EQ(run("--help").status, 0);
}

TEST_F(CloudcheckCli, SceneReferenceIsRenderedAndCompared) {
  const fs::path scene = dir / "scene.json";
  std::ofstream(scene) << R"({"image": {"width": 40, "height": 24}, "clouds": {"steps": 8, "downsample": 1}})";
  // the candidate: the same scene rendered through the library, at the --width/--height override
  Scene s = loadScene(scene);
  s.width = 32, s.height = 20;
  const CheckPlate ref = renderCheckPlate(s);
  writeLayeredExr(dir / "gpu.exr", 32, 20, {{"", {"R", "G", "B", "A"}, ref.rgba}});
  Result r = run(scene.string() + " " + (dir / "gpu.exr").string() + " --width 32 --height 20");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
  // at the scene's own size the sizes differ: bad input
  r = run(scene.string() + " " + (dir / "gpu.exr").string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("size mismatch"), std::string::npos) << r.err;
}

// A missing candidate fails before the reference is rendered (a 1080p reference is seconds
// of work): with a scene whose own textures are missing too, the candidate is what it names.
TEST_F(CloudcheckCli, MissingCandidateFailsBeforeTheRender) {
  const fs::path scene = dir / "unrenderable.json";
  std::ofstream(scene) << R"({"textures": {"weather": "no-such-weather.png"}})";
  const Result r = run(scene.string() + " " + (dir / "no-such-frame.exr").string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("no-such-frame.exr"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("no-such-weather.png"), std::string::npos) << r.err;
}

// The allowance end to end: a plate rendered under a small perturbation outside the
// ensemble's list (what a correct GPU port is) fails idiff's rules on a few flipped pixels
// and passes with the allowance, from a scene file and from a reference EXR whose header
// carries the scene.
TEST_F(CloudcheckCli, EnsembleExcusesFlippedPixelsOnly) {
  Scene s = test::seedAssetScene(240, 135, 64);
  for (std::string* t : {&s.textures.weather, &s.textures.detail, &s.textures.curl, &s.textures.blue_noise,
                         &s.textures.alto})
    *t = (s.baseDir / *t).string();  // absolute: the scene file and the EXR header work from anywhere
  s.baseDir.clear();
  const fs::path scene = dir / "seed.json";
  std::ofstream(scene) << sceneToJson(s);
  auto textures = loadTextures(s);
  RenderOptions gpuLike;
  gpuLike.perturbation.weather = 2.5e-4f, gpuLike.perturbation.shape = 2e-4f, gpuLike.perturbation.detail = -1e-4f;
  gpuLike.perturbation.position[1] = -8e-4f;
  const Plate port = renderPlate(s, *textures, gpuLike);
  writeLayeredExr(dir / "gpu.exr", port.width, port.height, {{"", {"R", "G", "B", "A"}, port.rgba}});
  const std::string gpu = (dir / "gpu.exr").string();
  const fs::path json = dir / "r.json";

  Result r = run(scene.string() + " " + gpu + " --json " + json.string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("fragile: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lie where the reference itself is fragile"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("perturbed members rendered in"), std::string::npos) << r.out;
  auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["fragility"]["measured"], true);
  EXPECT_EQ(j["fragility"]["ensemble"]["members"], 8);
  EXPECT_EQ(j["fragility"]["factor"], 1.5);
  EXPECT_GT(j["fragility"]["explained_over_fail"].get<int>(), 0);
  EXPECT_LT(j["fragility"]["fragile_percent"].get<double>(), 15.0);
  EXPECT_LT(j["fragility"]["excess"]["max"].get<double>(), 0.01);  // under --warn: what is left is noise
  EXPECT_GT(j["all_channels"]["max_abs"].get<double>(), 0.25);  // the raw metrics as they are

  // idiff's rules alone fail it: one value is over --hardfail
  r = run(scene.string() + " " + gpu + " -q --no-ensemble");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_EQ(run(scene.string() + " " + gpu + " -q --allowance-factor 0").status, 2);
  EXPECT_EQ(run(scene.string() + " " + gpu + " -q --ensemble 0").status, 3);  // at least one member

  // the reference as an EXR: its header's scene re-renders its bits, so the allowance is measured
  writePlateExr(dir / "ref.exr", s, renderPlate(s, *textures));
  r = run((dir / "ref.exr").string() + " " + gpu + " --json " + json.string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["fragility"]["measured"], true);
  EXPECT_GT(j["fragility"]["explained_over_fail"].get<int>(), 0);

  // a real bug is not excused: the jitter of another seed
  Scene bug = s;
  bug.clouds.seed = 1;
  const Plate wrong = renderPlate(bug, *textures);
  writeLayeredExr(dir / "bug.exr", wrong.width, wrong.height, {{"", {"R", "G", "B", "A"}, wrong.rgba}});
  EXPECT_EQ(run(scene.string() + " " + (dir / "bug.exr").string() + " -q").status, 2);
}

#endif  // CLOUDS_CLOUDCHECK
