// cloudrender --crop and cloudstitch: a part of a frame is an EXR whose data window is its box
// of the frame's display window, and the parts pasted are the whole frame, every layer bit for bit.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "clouds/image_io.h"
#include "common/scratch.h"

#if defined(CLOUDS_CLOUDRENDER) && defined(CLOUDS_CLOUDSTITCH)

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& exe, const std::string& args) {
  FILE* f = popen((exe + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[512];
  while (f && fgets(buf, sizeof buf, f)) out += buf;
  const int st = f ? pclose(f) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

class Stitch : public clouds::testing::ScratchDir {
 protected:
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  std::string render(const std::string& args) { return run(CLOUDS_CLOUDRENDER, args).output; }
};

void expectSameLayers(const fs::path& a, const fs::path& b) {
  clouds::ExrWindow wa, wb;
  const auto la = clouds::readExrLayers(a, &wa), lb = clouds::readExrLayers(b, &wb);
  ASSERT_EQ(la.size(), lb.size());
  EXPECT_EQ(wa.width, wb.width);
  EXPECT_EQ(wa.height, wb.height);
  for (size_t i = 0; i < la.size(); ++i) {
    EXPECT_EQ(la[i].name, lb[i].name);
    EXPECT_EQ(la[i].type, lb[i].type) << la[i].name;
    ASSERT_EQ(la[i].pixels.size(), lb[i].pixels.size()) << la[i].name;
    EXPECT_EQ(std::memcmp(la[i].pixels.data(), lb[i].pixels.data(), la[i].pixels.size() * sizeof(float)), 0)
        << "layer '" << la[i].name << "'";
  }
}

}  // namespace

TEST_F(Stitch, PartsPasteToTheWholeFrame) {
  const std::string scene = std::string(CLOUDS_SOURCE_DIR) + "/scenes/terrain.json";
  const std::string common = scene + " --width 61 --height 35 --steps 16 --aovs all -q";
  ASSERT_EQ(run(CLOUDS_CLOUDRENDER, common + " -o " + at("whole.exr")).status, 0);
  // a 2 x 2 split at odd places (the terrain scene renders at downsample 2)
  const char* boxes[] = {"0,0,23,17", "23,0,61,17", "0,17,30,35", "30,17,61,35"};
  std::string parts;
  for (const char* b : boxes) {
    const std::string part = at(std::string("part.") + b + ".exr");
    const Result r = run(CLOUDS_CLOUDRENDER, common + " --crop " + b + " -o " + part);
    ASSERT_EQ(r.status, 0) << r.output;
    parts += " " + part;
  }
  const clouds::ExrWindow w = clouds::readExrWindow(at("part.23,0,61,17.exr"));
  EXPECT_EQ(w.x0, 23);
  EXPECT_EQ(w.y0, 0);
  EXPECT_EQ(w.width, 38);
  EXPECT_EQ(w.height, 17);
  EXPECT_EQ(w.displayWidth, 61);
  EXPECT_EQ(w.displayHeight, 35);
  const Result r = run(CLOUDS_CLOUDSTITCH, "-o " + at("stitched.exr") + parts);
  ASSERT_EQ(r.status, 0) << r.output;
  expectSameLayers(at("whole.exr"), at("stitched.exr"));
}

TEST_F(Stitch, PartsThatDoNotTileTheFrameAreRefused) {
  const std::string common = "--width 32 --height 18 --steps 8 -q";
  ASSERT_EQ(run(CLOUDS_CLOUDRENDER, common + " --crop 0,0,20,18 -o " + at("a.exr")).status, 0);
  ASSERT_EQ(run(CLOUDS_CLOUDRENDER, common + " --crop 16,0,32,18 -o " + at("b.exr")).status, 0);
  ASSERT_EQ(run(CLOUDS_CLOUDRENDER, "--width 40 --height 18 --steps 8 -q --crop 20,0,40,18 -o " + at("c.exr")).status, 0);
  Result r = run(CLOUDS_CLOUDSTITCH, "-o " + at("x.exr") + " " + at("a.exr"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("no part holds pixel (20, 0)"), std::string::npos) << r.output;
  r = run(CLOUDS_CLOUDSTITCH, "-o " + at("x.exr") + " " + at("a.exr") + " " + at("b.exr"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("both hold pixel (16, 0)"), std::string::npos) << r.output;
  r = run(CLOUDS_CLOUDSTITCH, "-o " + at("x.exr") + " " + at("a.exr") + " " + at("c.exr"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("a part of a 40x18 frame"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(at("x.exr")));
  // and a box outside the frame, or a preview of a part, is refused by cloudrender
  r = run(CLOUDS_CLOUDRENDER, common + " --crop 0,0,33,18 -o " + at("y.exr"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("not a box inside the 32x18 frame"), std::string::npos) << r.output;
  r = run(CLOUDS_CLOUDRENDER, common + " --crop 0,0,8,8 -o " + at("y.exr") + " --preview " + at("y.png"));
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(fs::exists(at("y.exr")));
}

#endif
