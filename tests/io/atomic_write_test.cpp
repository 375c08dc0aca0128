// Crash-safe writes: failures leave neither a target nor a temporary behind.
#include <gtest/gtest.h>

#include "clouds/image_io.h"
#include "io/atomic_write.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using testing::expectError;

class AtomicWrite : public testing::ScratchDir {
 protected:
  // Every public writer, writing a small valid object to `p`.
  void writeEach(const std::function<void(const std::string&, const std::function<void()>&)>& check,
                 const std::filesystem::path& dir) {
    const auto at = [&](const char* name) { return dir / name; };
    check("png", [&] { writePng(at("a.png"), Image8(2, 2, 3)); });
    check("tga", [&] { writeTga(at("a.tga"), Image8(2, 2, 3)); });
    check("exr", [&] { writeImageExr(at("a.exr"), ImageF(2, 2, 3)); });
    check("plate", [&] { writeLayeredExr(at("p.exr"), 1, 1, {{"", {"R"}, {1.f}}}); });
    check("volume tga", [&] { writeVolumeTga(at("v.tga"), Volume8(2, 2, 2, 1)); });
    check("volume exr", [&] { writeVolumeExr(at("v.exr"), VolumeF(2, 2, 2, 1)); });
    check("contact sheet", [&] { writeVolumeContactSheet(at("c.png"), VolumeF(2, 2, 2, 1)); });
  }
};

TEST_F(AtomicWrite, MissingDirectoryFailsNamingTheTarget) {
  const auto missing = dir_ / "no" / "such" / "dir";
  writeEach(
      [&](const std::string& what, const std::function<void()>& write) {
        SCOPED_TRACE(what);
        expectError(write, {"cannot write '" + missing.string(), "does not exist"});
      },
      missing);
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicWrite, FileInPlaceOfTheDirectoryFails) {
  testing::writeBytes(path("file"), {1, 2, 3});
  writeEach(
      [&](const std::string& what, const std::function<void()>& write) {
        SCOPED_TRACE(what);
        expectError(write, {path("file").string(), "not a directory"});
      },
      path("file"));
  EXPECT_EQ(listing(), std::vector<std::string>{"file"});
}

TEST_F(AtomicWrite, DirectoryInPlaceOfTheTargetFails) {
  std::filesystem::create_directory(path("a.png"));
  expectError([&] { writePng(path("a.png"), Image8(1, 1, 1)); }, {path("a.png").string(), "is a directory"});
  EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});
}

TEST_F(AtomicWrite, SuccessfulWritesLeaveOnlyTheirTargets) {
  writeEach([](const std::string&, const std::function<void()>& write) { write(); }, dir_);
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.exr", "a.png", "a.tga", "c.png", "p.exr", "v.exr", "v.tga"}));
}

TEST_F(AtomicWrite, FailingWriterKeepsTheOldTargetAndRemovesItsTemporary) {
  testing::writeBytes(path("t.bin"), {9, 9});
  expectError(
      [&] {
        io::atomicWrite(path("t.bin"), [](const std::filesystem::path& tmp) {
          testing::writeBytes(tmp, {1, 2, 3, 4});  // half a file ...
          throw std::runtime_error("disk on fire");  // ... then a failure
        });
      },
      {"cannot write '" + path("t.bin").string() + "'", "disk on fire"});
  EXPECT_EQ(listing(), std::vector<std::string>{"t.bin"});
  EXPECT_EQ(testing::fileBytes(path("t.bin")), (std::vector<uint8_t>{9, 9}));
  // The temporary lives beside the target, carries the process id, and is another for each
  // writer (two writers of one target with one pid must not share it).
  const auto tmp = io::temporaryPathFor(path("t.bin"));
  EXPECT_EQ(tmp.parent_path(), dir_);
  const std::string prefix = "t.bin.tmp-" + std::to_string(::getpid()) + "-";
  EXPECT_EQ(tmp.filename().string().substr(0, prefix.size()), prefix);
  EXPECT_EQ(tmp.filename().string().size(), prefix.size() + 16);
  EXPECT_NE(io::temporaryPathFor(path("t.bin")), tmp);
  // And a successful one replaces the old content.
  io::atomicWriteBytes(path("t.bin"), {5});
  EXPECT_EQ(testing::fileBytes(path("t.bin")), std::vector<uint8_t>{5});
  EXPECT_EQ(listing(), std::vector<std::string>{"t.bin"});
}

TEST_F(AtomicWrite, UnwritableDirectoryLeavesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  std::filesystem::create_directory(path("ro"));
  std::filesystem::permissions(path("ro"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  expectError([&] { writePng(path("ro") / "a.png", Image8(1, 1, 1)); }, {"a.png"});
  expectError([&] { writeTga(path("ro") / "a.tga", Image8(1, 1, 1)); }, {"a.tga", "Permission denied"});
  expectError([&] { writeImageExr(path("ro") / "a.exr", ImageF(1, 1, 1)); }, {"a.exr"});
  EXPECT_TRUE(std::filesystem::is_empty(path("ro")));
  std::filesystem::permissions(path("ro"), std::filesystem::perms::owner_all);
}

}  // namespace
}  // namespace clouds
