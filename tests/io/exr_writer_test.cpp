// io::ExrWriter: rows written in runs give the file one run gives; the header's numbers,
// written before the pixels, hold the values set at the end (as OpenEXR reads them); a file
// committed short of its rows, or never committed, leaves nothing at the target.
#include <gtest/gtest.h>

#include <vector>

#include "common/scratch.h"
#include "exr_header.h"
#include "io/exr.h"
#include "io_test_util.h"

namespace clouds {
namespace {

class ExrWriterTest : public testing::ScratchDir {};

struct Image {
  int w = 29, h = 41;
  std::vector<float> rgb;
  Image() : rgb(size_t(w) * h * 3) {
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float((i * 2654435761u) % 1000) / 7.f;
  }
  std::vector<io::ExrSlice> slices() const {
    std::vector<io::ExrSlice> s;
    for (int c = 0; c < 3; ++c)
      s.push_back({std::string(1, "RGB"[c]), rgb.data() + c, 12, 12 * size_t(w), ExrPixelType::Float});
    return s;
  }
};

TEST_F(ExrWriterTest, RunsOfRowsAndNumbersSetLate) {
  const Image img;
  ExrWriteOptions o;
  o.compression = ExrCompression::Zip;
  io::writeExr(path("whole.exr"), img.w, img.h, img.slices(), {{"note", "x"}}, {}, o);
  {
    io::ExrWriter w(path("runs.exr"), img.w, img.h, img.slices(), {{"note", "x"}}, {}, o, {{"seconds", 0.0}, {"count", 0.0}});
    w.setSlices(img.slices());
    for (int rows : {1, 15, 3, 22}) w.writeRows(rows);
    EXPECT_EQ(w.rowsWritten(), img.h);
    EXPECT_FALSE(std::filesystem::exists(path("runs.exr")));  // nothing at the target before commit
    w.setNumber("seconds", 1.5);
    w.setNumber("count", 12345678901234.0);  // past 2^32: a count a 4K plate at 1024 steps reaches
    w.commit();
  }
  const testing::ExrHeader h = testing::readExrHeader(path("runs.exr"));
  EXPECT_EQ(h.numbers.at("seconds"), 1.5);
  EXPECT_EQ(h.numbers.at("count"), 12345678901234.0);
  int w = 0, hh = 0;
  const ExrLayer a = readExrLayer(path("whole.exr"), "", &w, &hh), b = readExrLayer(path("runs.exr"), "", &w, &hh);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.pixels, img.rgb);
  EXPECT_EQ(listing(), (std::vector<std::string>{"runs.exr", "whole.exr"}));
}

TEST_F(ExrWriterTest, ShortOrAbandonedFilesLeaveNothing) {
  const Image img;
  {
    io::ExrWriter w(path("short.exr"), img.w, img.h, img.slices(), {}, {}, {});
    w.setSlices(img.slices());
    w.writeRows(img.h - 1);
    testing::expectError([&] { w.commit(); }, {path("short.exr").string(), "40 of 41 rows"});
    testing::expectError([&] { w.writeRows(2); }, {path("short.exr").string(), "42 rows of 41"});
  }
  {
    io::ExrWriter w(path("abandoned.exr"), img.w, img.h, img.slices(), {}, {}, {}, {{"n", 1.0}});
    w.setSlices(img.slices());
    w.writeRows(10);
    testing::expectError([&] { w.setNumber("m", 2.0); }, {"'m'"});
  }
  testing::expectError([&] { io::ExrWriter(path("k.exr"), img.w, img.h, img.slices(), {{"n", "s"}}, {}, {}, {{"n", 1.0}}); },
                       {"'n'"});
  EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace clouds
