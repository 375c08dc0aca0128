// cloudrender --range: a frame range in one process, frame n bit-identical alone or in the
// sequence, '#' padding, --skip-existing resuming, the weather blend following the frames.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "clouds/image_io.h"
#include "common/scratch.h"

#ifdef CLOUDS_CLOUDRENDER

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string output;
};

Result cloudrender(const std::string& args) {
  const std::string cmd = std::string(CLOUDS_CLOUDRENDER) + " " + args + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (f && fgets(buf, sizeof buf, f)) out += buf;
  const int st = f ? pclose(f) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::vector<float> pixels(const fs::path& exr) {
  int w = 0, h = 0;
  return clouds::readExrLayer(exr, "", &w, &h).pixels;
}

bool same(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

class Sequence : public clouds::testing::ScratchDir {
 protected:
  const std::string small = "--width 64 --height 36 --steps 32 -q";
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
};

}  // namespace

TEST_F(Sequence, FramesAreTheSingleFrameBitsAndMove) {
  Result r = cloudrender(small + " --range 2-6x2 --fps 2 -o " + at("p.###.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(listing(), (std::vector<std::string>{"p.002.exr", "p.004.exr", "p.006.exr"}));
  // frame 4 alone: the same bits as in the sequence
  r = cloudrender(small + " --range 4 --fps 2 -o " + at("one.#.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(same(pixels(path("one.4.exr")), pixels(path("p.004.exr"))));
  // and the same as the scene at time_s + n / fps rendered without a range
  r = cloudrender(small + " --time 2 -o " + at("t2.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(same(pixels(path("t2.exr")), pixels(path("p.004.exr"))));
  // the winds move: frames differ
  EXPECT_FALSE(same(pixels(path("p.002.exr")), pixels(path("p.006.exr"))));
}

TEST_F(Sequence, SkipExistingResumes) {
  ASSERT_EQ(cloudrender(small + " --range 1-3 -o " + at("p.####.exr")).status, 0);
  const auto before = fs::last_write_time(path("p.0002.exr"));
  fs::remove(path("p.0003.exr"));                       // a stopped run
  std::ofstream(path("p.0001.exr")) << "not an EXR";    // and a damaged frame
  const Result r = cloudrender(small + " --range 1-3 --skip-existing -o " + at("p.####.exr"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 frames of 1-3 rendered, 1 skipped"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(path("p.0002.exr")), before);  // left as it was
  ASSERT_EQ(cloudrender(small + " --range 1 -o " + at("ref.#.exr")).status, 0);
  EXPECT_TRUE(same(pixels(path("ref.1.exr")), pixels(path("p.0001.exr"))));  // re-rendered
}

TEST_F(Sequence, BadRangesAndNamesAreClearErrors) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {Case{"--range 5-1 -o " + at("p.#.exr"), "the last frame is before the first"},
                        Case{"--range 1-4x0 -o " + at("p.#.exr"), "the step must be at least 1"},
                        Case{"--range one -o " + at("p.#.exr"), "--range: expected FIRST"},
                        Case{"--range 1-4 -o " + at("p.exr"), "need '#' in the name"},
                        Case{"--range 1-4 -o " + at("p.#.#.exr"), "more than one run of '#'"},
                        Case{"--range 1-4 --fps 0 -o " + at("p.#.exr"), "--fps"},
                        Case{"--range 1-4 --blend-range 1-4 -o " + at("p.#.exr"), "weather.next_seed"}}) {
    const Result r = cloudrender(small + " " + c.args);
    EXPECT_EQ(r.status, 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
  }
  EXPECT_TRUE(listing().empty());  // no output of a refused command
}

TEST_F(Sequence, WeatherBlendFollowsTheFrames) {
  const fs::path scene = path("blend.json");
  std::ofstream(scene) << R"({"format": "libclouds-scene/1", "weather": {"seed": 3, "next_seed": 9}})";
  const std::string s = scene.string() + " " + small;
  ASSERT_EQ(cloudrender(s + " --range 0-2 --blend-range 0-2 -o " + at("b.#.exr")).status, 0);
  // the ends are the two maps unblended
  std::ofstream(path("w3.json")) << R"({"format": "libclouds-scene/1", "weather": {"seed": 3}})";
  ASSERT_EQ(cloudrender(at("w3.json") + " " + small + " -o " + at("w3.exr")).status, 0);
  EXPECT_TRUE(same(pixels(path("w3.exr")), pixels(path("b.0.exr"))));  // frame 0: blend 0, time 0
  // frame 1 is the scene with blend 0.5 at time 1/24 s
  std::ofstream(path("half.json")) << R"({"format": "libclouds-scene/1", "time_s": 0.041666668,
                                          "weather": {"seed": 3, "next_seed": 9, "blend": 0.5}})";
  ASSERT_EQ(cloudrender(at("half.json") + " " + small + " -o " + at("half.exr")).status, 0);
  EXPECT_TRUE(same(pixels(path("half.exr")), pixels(path("b.1.exr"))));
  EXPECT_FALSE(same(pixels(path("b.1.exr")), pixels(path("b.0.exr"))));
}

#endif  // CLOUDS_CLOUDRENDER
