// Every input the fuzz targets found a bug with (tests/fuzz/regressions/<target>/, docs/FUZZING.md),
// read here as its target reads it, with the fix it guards: each is refused with a message
// naming the file (or option), or read as what it says, as the fixed reader does.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/scene.h"
#include "common/scratch.h"
#include "crop_box.h"
#include "frame_range.h"

namespace clouds {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(CLOUDS_SOURCE_DIR) / "tests/fuzz/regressions";

// The message of the clouds::Error that `f` throws ("" and a failure if it throws none).
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-clouds exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no clouds::Error thrown";
  return "";
}

// A file's readers refuse it: each message names the file and holds `why`.
void expectRefused(const fs::path& file, const std::string& why,
                   const std::vector<std::function<void(const fs::path&)>>& readers) {
  for (const auto& read : readers) {
    const std::string e = errorOf([&] { read(file); });
    EXPECT_NE(e.find(file.string()), std::string::npos) << e;
    EXPECT_NE(e.find(why), std::string::npos) << "message: " << e << "\nlacks: " << why;
  }
}

// Every EXR reader the fuzz targets reach (plates, volumes, images, windows, metadata).
const std::vector<std::function<void(const fs::path&)>> kExrReaders = {
    [](const fs::path& p) { (void)readCheckPlate(p); },   [](const fs::path& p) { (void)readExrWindow(p); },
    [](const fs::path& p) { (void)readVolumeExr(p); },    [](const fs::path& p) { (void)readVolume8(p); },
    [](const fs::path& p) { (void)readImageF(p); },       [](const fs::path& p) { (void)readImageMetadata(p); },
    [](const fs::path& p) { (void)readExrLayers(p); }};

// A cli target input: selector byte, then the parser's bytes (cli_fuzz.cpp).
std::string cliText(const std::vector<uint8_t>& input, size_t skip) {
  return std::string(input.begin() + 1 + skip, input.end());
}

struct Regression {
  const char* file;  ///< under tests/fuzz/regressions/
  const char* fix;   ///< what was wrong and where it is fixed
  std::function<void(const fs::path& file, const std::vector<uint8_t>& bytes)> check;
};

const Regression kRegressions_[] = {
    {"scene/number-past-double",
     "a number past double (9e400) made nlohmann::json throw out_of_range, which parseScene let through "
     "as a bare std::exception (it caught parse_error only); it now names the file as malformed JSON",
     [](const fs::path& p, const std::vector<uint8_t>& b) {
       EXPECT_NE(errorOf([&] { (void)parseScene(std::string(b.begin(), b.end()), "regression.json"); })
                     .find("regression.json: malformed JSON"),
                 std::string::npos);
       EXPECT_NE(errorOf([&] { (void)loadScene(p); }).find(p.string() + ": malformed JSON"), std::string::npos);
       EXPECT_NE(errorOf([] { (void)parseScene(R"({"clouds": {"coverage": 1e400}})", "s.json"); }).find("malformed JSON"),
                 std::string::npos);
     }},
    {"cli/crop-int-overflow",
     "--crop read its numbers with sscanf's %d, which wraps a number past int into a box inside the "
     "frame; parseCropBox (apps/cloudrender/crop_box.cpp) reads ints with from_chars",
     [](const fs::path&, const std::vector<uint8_t>& b) {
       EXPECT_NE(errorOf([&] { cloudrender::parseCropBox(cliText(b, 4), 1920, 1080); }).find("--crop: expected X0,Y0,X1,Y1"),
                 std::string::npos);
       // the same wrap, where it showed: 4294967306 read as 10
       EXPECT_NE(errorOf([] { cloudrender::parseCropBox("0,0,4294967306,18", 1920, 1080); }).find("expected"),
                 std::string::npos);
     }},
    {"cli/crop-text-after-nul",
     "--crop stopped reading at a NUL (sscanf over c_str()) and took the text before it; parseCropBox "
     "reads the whole string",
     [](const fs::path&, const std::vector<uint8_t>& b) {
       const int w = 1 + (b[1] | (b[2] << 8)) % 16384, h = 1 + (b[3] | (b[4] << 8)) % 16384;
       EXPECT_NE(errorOf([&] { cloudrender::parseCropBox(cliText(b, 4), w, h); }).find("--crop: expected"),
                 std::string::npos);
     }},
    {"cli/frame-pattern-long-run",
     "a run of more than 31 '#' was padded in a 32-byte buffer that cut the frame number off, so every "
     "frame had one name; expandFramePattern (apps/cloudrender/frame_range.cpp) pads a string",
     [](const fs::path&, const std::vector<uint8_t>& b) {
       int frame = 0;
       std::memcpy(&frame, &b[1], 4);
       const std::string pattern = cliText(b, 4);
       const size_t start = pattern.find('#'), end = pattern.find_first_not_of('#', start);
       ASSERT_GT(end - start, 31u);
       std::string digits = std::to_string(std::abs(int64_t(frame)));
       digits.insert(0, end - start - std::min(end - start, digits.size()), '0');
       EXPECT_EQ(cloudrender::expandFramePattern(pattern, frame),
                 pattern.substr(0, start) + (frame < 0 ? "-" : "") + digits + pattern.substr(end));
       EXPECT_EQ(cloudrender::expandFramePattern("p." + std::string(40, '#'), 7), "p." + std::string(39, '0') + "7");
       EXPECT_EQ(cloudrender::expandFramePattern("p.###", INT_MIN), "p.-2147483648");
     }},
    {"exr_volume/string-attribute-2gb",
     "OpenEXR 3.1 allocated a string attribute's claimed 1.9 GB before reading it; io::checkExrHeaders "
     "(libclouds/src/io/exr_header.cpp) refuses values the file cannot hold first",
     [](const fs::path& p, const std::vector<uint8_t>&) {
       expectRefused(p, "claims 1953693697 bytes, more than the file holds", kExrReaders);
     }},
    {"exr_volume/opaque-attribute-1.7gb",
     "a channel list shorter than its attribute's size: OpenEXR reads a channel list to its end, not by "
     "the size, took the bytes after it for an attribute of a type it does not know and allocated the "
     "1.7 GB that claimed; checkExrHeaders reads channel lists as OpenEXR does and refuses a size that "
     "differs from the value",
     [](const fs::path& p, const std::vector<uint8_t>&) {
       expectRefused(p, "attribute 'channels' of type chlist has 73 bytes, its value 37", kExrReaders);
     }},
    {"exr_plate/channel-list-size-mismatch",
     "the same with a channel list longer than its size (the header check, which then skipped by the "
     "size, and OpenEXR were at different places in the file, and OpenEXR allocated 850 MB)",
     [](const fs::path& p, const std::vector<uint8_t>&) {
       expectRefused(p, "attribute 'channels' of type chlist has 73 bytes, its value 74", kExrReaders);
     }},
    {"exr_volume/wide-window-no-display-window",
     "without a display window the header check skipped the data window, and OpenEXR's line buffers "
     "for 117440520 pixels a row took 940 MB; the data window is checked whether or not a display "
     "window is there",
     [](const fs::path& p, const std::vector<uint8_t>&) {
       expectRefused(p, "data window 117440520x1 is too large for the file's", kExrReaders);
     }},
    {"exr_volume/one-row-zip-block",
     "a 17302273x1 data window passed the bound, but OpenEXR decodes ZIP in blocks of 16 lines and "
     "allocated its buffers for 16 such lines (1.1 GB); checkExrHeaders bounds a chunk (a block of "
     "lines or a tile) as it bounds the data window",
     [](const fs::path& p, const std::vector<uint8_t>&) {
       expectRefused(p, "a block of 17302273x16 pixels is too large for the file's", kExrReaders);
     }},
};

std::vector<uint8_t> bytesOf(const fs::path& p) { return testing::fileBytes(p); }

TEST(FuzzRegressions, EachInputIsReadAsItsFixSays) {
  for (const Regression& r : kRegressions_) {
    SCOPED_TRACE(std::string(r.file) + ": " + r.fix);
    const fs::path p = kRegressions / r.file;
    ASSERT_TRUE(fs::is_regular_file(p));
    r.check(p, bytesOf(p));
  }
}

TEST(FuzzRegressions, EveryInputInTheTreeHasItsTest) {
  std::set<std::string> listed, found;
  for (const Regression& r : kRegressions_) listed.insert(r.file);
  for (const auto& e : fs::recursive_directory_iterator(kRegressions))
    if (e.is_regular_file()) found.insert(fs::relative(e.path(), kRegressions).string());
  EXPECT_EQ(found, listed);
}

// The scene dictionary (tests/fuzz/scene.dict) names every key a scene file has, so that the
// scene target's mutations reach every key.
TEST(FuzzRegressions, SceneDictionaryHasEveryKey) {
  std::ifstream f(fs::path(CLOUDS_SOURCE_DIR) / "tests/fuzz/scene.dict");
  const std::string dict((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Scene full = demoScene();
  full.terrain = TerrainParams{};
  const std::string json = sceneToJson(full);
  // every "key": of the serialised scene
  size_t keys = 0;
  for (size_t at = json.find("\": "); at != std::string::npos; at = json.find("\": ", at + 1)) {
    const size_t open = json.rfind('"', at - 1);
    const std::string key = json.substr(open + 1, at - open - 1);
    EXPECT_NE(dict.find("=\"\\\"" + key + "\\\":\""), std::string::npos) << key;
    ++keys;
  }
  EXPECT_GT(keys, 80u);
}

}  // namespace
}  // namespace clouds
