// The persistent cache's entry files (io/cache_file.h): what is written reads back, and
// anything else at the path (a cut, a flipped byte, another key, another kind of file) is
// rejected, never trusted; concurrent writers of one key leave one complete entry.
#include "io/cache_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "io/xxhash64.h"
#include "io_test_util.h"

namespace clouds {
namespace {

using io::CacheGridIn;
using io::CacheRead;

// The reference values of the xxHash specification (seed 0); the last two are long enough
// for the 32-byte stripes and reach every tail step.
TEST(Xxh64, MatchesTheReferenceValues) {
  EXPECT_EQ(io::xxh64(""), 0xEF46DB3751D8E999ull);
  EXPECT_EQ(io::xxh64("a"), 0xD24EC4F1A98C6E5Bull);
  EXPECT_EQ(io::xxh64("abc"), 0x44BC2CF5AD770999ull);
  EXPECT_EQ(io::xxh64("Nobody inspects the spammish repetition"), 0xFBCEA83C8A378BF1ull);
  EXPECT_EQ(io::xxh64("The quick brown fox jumps over the lazy dog"), 0x0B242D361FDA71BCull);
  EXPECT_NE(io::xxh64("abc", 1), io::xxh64("abc", 0));
}

class CacheFile : public testing::ScratchDir {
 protected:
  // Two grids of different shapes and element sizes, every byte distinct from its neighbours.
  void SetUp() override {
    ScratchDir::SetUp();
    for (size_t i = 0; i < bytes_.size(); ++i) bytes_[i] = uint8_t(i * 7 + 3);
    for (size_t i = 0; i < floats_.size(); ++i) floats_[i] = float(i) * 0.25f - 1.f;
    grids_ = {{{4, 3, 2, 1, 1}, bytes_.data()}, {{2, 2, 1, 3, 4}, floats_.data()}};
  }
  std::vector<uint8_t> bytes_ = std::vector<uint8_t>(4 * 3 * 2);
  std::vector<float> floats_ = std::vector<float>(2 * 2 * 3);
  std::vector<CacheGridIn> grids_;
  const std::string key_ = "test entry\nsize 4x3x2";

  void expectGrids(const io::CacheEntry& e) {
    ASSERT_EQ(e.status, CacheRead::Hit);
    ASSERT_EQ(e.grids.size(), 2u);
    EXPECT_EQ(e.grids[0].shape, grids_[0].shape);
    EXPECT_EQ(e.grids[1].shape, grids_[1].shape);
    EXPECT_EQ(e.grids[0].bytes, bytes_);
    ASSERT_EQ(e.grids[1].bytes.size(), floats_.size() * 4);
    EXPECT_EQ(std::memcmp(e.grids[1].bytes.data(), floats_.data(), floats_.size() * 4), 0);
  }
};

TEST_F(CacheFile, WhatIsWrittenReadsBack) {
  ASSERT_TRUE(io::writeCacheEntry(path("e.tex"), key_, grids_));
  expectGrids(io::readCacheEntry(path("e.tex"), key_));
  EXPECT_EQ(listing(), std::vector<std::string>{"e.tex"});  // no temporary left
  // a second write of the key replaces the entry
  bytes_[5] ^= 0xff;
  ASSERT_TRUE(io::writeCacheEntry(path("e.tex"), key_, grids_));
  expectGrids(io::readCacheEntry(path("e.tex"), key_));
}

TEST_F(CacheFile, AbsentAndForeignFilesAreNotEntries) {
  EXPECT_EQ(io::readCacheEntry(path("none.tex"), key_).status, CacheRead::Absent);
  testing::writeBytes(path("empty.tex"), {});
  EXPECT_EQ(io::readCacheEntry(path("empty.tex"), key_).status, CacheRead::Rejected);
  testing::writeBytes(path("text.tex"), std::vector<uint8_t>(200, 'x'));
  EXPECT_EQ(io::readCacheEntry(path("text.tex"), key_).status, CacheRead::Rejected);
  std::filesystem::create_directory(path("dir.tex"));
  EXPECT_EQ(io::readCacheEntry(path("dir.tex"), key_).status, CacheRead::Rejected);
  // a FIFO must not block the reader
  ASSERT_EQ(::mkfifo(path("fifo.tex").c_str(), 0600), 0);
  EXPECT_EQ(io::readCacheEntry(path("fifo.tex"), key_).status, CacheRead::Rejected);
}

TEST_F(CacheFile, AnotherKeyIsRejected) {
  ASSERT_TRUE(io::writeCacheEntry(path("e.tex"), key_, grids_));
  EXPECT_EQ(io::readCacheEntry(path("e.tex"), key_ + " ").status, CacheRead::Rejected);
  std::string other = key_;
  other.back() = '3';  // the same length
  EXPECT_EQ(io::readCacheEntry(path("e.tex"), other).status, CacheRead::Rejected);
  EXPECT_EQ(io::readCacheEntry(path("e.tex"), key_).status, CacheRead::Hit);
}

TEST_F(CacheFile, EveryFlippedByteIsRejected) {
  ASSERT_TRUE(io::writeCacheEntry(path("e.tex"), key_, grids_));
  const std::vector<uint8_t> good = testing::fileBytes(path("e.tex"));
  ASSERT_GT(good.size(), key_.size() + bytes_.size());
  for (size_t i = 0; i < good.size(); ++i)
    for (uint8_t flip : {uint8_t(0x01), uint8_t(0x80)}) {
      std::vector<uint8_t> bad = good;
      bad[i] ^= flip;
      testing::writeBytes(path("bad.tex"), bad);
      ASSERT_EQ(io::readCacheEntry(path("bad.tex"), key_).status, CacheRead::Rejected)
          << "byte " << i << " of " << good.size() << " flipped by " << int(flip);
    }
}

TEST_F(CacheFile, EveryCutAndAnyTailIsRejected) {
  ASSERT_TRUE(io::writeCacheEntry(path("e.tex"), key_, grids_));
  const std::vector<uint8_t> good = testing::fileBytes(path("e.tex"));
  for (size_t n = 0; n < good.size(); ++n) {
    testing::writeTruncated(path("e.tex"), path("cut.tex"), n);
    ASSERT_EQ(io::readCacheEntry(path("cut.tex"), key_).status, CacheRead::Rejected) << "cut to " << n << " bytes";
  }
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  testing::writeBytes(path("long.tex"), longer);
  EXPECT_EQ(io::readCacheEntry(path("long.tex"), key_).status, CacheRead::Rejected);
}

TEST_F(CacheFile, WritesThatCannotSucceedReturnFalseAndLeaveNothing) {
  EXPECT_FALSE(io::writeCacheEntry(path("no/such/dir/e.tex"), key_, grids_));
  testing::writeBytes(path("file"), {1});
  EXPECT_FALSE(io::writeCacheEntry(path("file") / "e.tex", key_, grids_));
  EXPECT_FALSE(io::writeCacheEntry(path("e.tex"), "", grids_));            // no key
  EXPECT_FALSE(io::writeCacheEntry(path("e.tex"), key_, {}));             // no grid
  EXPECT_FALSE(io::writeCacheEntry(path("e.tex"), key_, {{{0, 1, 1, 1, 1}, bytes_.data()}}));  // empty grid
  EXPECT_FALSE(io::writeCacheEntry(path("e.tex"), key_, {{{1, 1, 1, 1, 3}, bytes_.data()}}));  // 3-byte texels
  EXPECT_EQ(listing(), std::vector<std::string>{"file"});
  if (::geteuid() != 0) {  // (root writes anywhere)
    std::filesystem::create_directory(path("ro"));
    ::chmod(path("ro").c_str(), 0500);
    EXPECT_FALSE(io::writeCacheEntry(path("ro") / "e.tex", key_, grids_));
    ::chmod(path("ro").c_str(), 0700);
    EXPECT_TRUE(std::filesystem::is_empty(path("ro")));
  }
}

TEST_F(CacheFile, ATemporaryOfAKilledWriterIsRemovedOnceStale) {
  const auto stale = path("e.tex.tmp-99999-0-1"), fresh = path("e.tex.tmp-99999-0-2");
  testing::writeBytes(stale, {1, 2, 3});
  testing::writeBytes(fresh, {1, 2, 3});
  std::filesystem::last_write_time(stale, std::filesystem::file_time_type::clock::now() - std::chrono::hours(2));
  ASSERT_TRUE(io::writeCacheEntry(path("e.tex"), key_, grids_));
  EXPECT_EQ(listing(), (std::vector<std::string>{"e.tex", "e.tex.tmp-99999-0-2"}));  // a live writer's is kept
}

// Writers of one key in threads and in processes at once, with a reader beside them: every
// write succeeds, the reader never sees a partial entry, one complete entry remains.
TEST_F(CacheFile, ConcurrentWritersLeaveOneCompleteEntry) {
  // a payload big enough (4 MiB) that the writes overlap
  std::vector<uint8_t> big(1 << 22);
  for (size_t i = 0; i < big.size(); ++i) big[i] = uint8_t((i * 2654435761u) >> 24);
  const std::vector<CacheGridIn> grids = {{{256, 256, 64, 1, 1}, big.data()}};
  const auto target = path("e.tex");

  constexpr int kProcesses = 3, kThreads = 4, kRounds = 5;
  // processes first (forked before this test starts any thread of its own)
  std::vector<pid_t> children;
  for (int p = 0; p < kProcesses; ++p) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      bool ok = true;
      for (int r = 0; r < kRounds; ++r) ok = io::writeCacheEntry(target, key_, grids) && ok;
      ::_exit(ok ? 0 : 1);
    }
    children.push_back(pid);
  }
  std::atomic<int> failed{0}, partial{0}, hits{0};
  std::atomic<bool> writing{true};
  std::thread reader([&] {
    while (writing) {
      const io::CacheEntry e = io::readCacheEntry(target, key_);
      if (e.status == CacheRead::Rejected) ++partial;
      if (e.status == CacheRead::Hit) ++hits;
    }
  });
  std::vector<std::thread> writers;
  for (int t = 0; t < kThreads; ++t)
    writers.emplace_back([&] {
      for (int r = 0; r < kRounds; ++r)
        if (!io::writeCacheEntry(target, key_, grids)) ++failed;
    });
  for (auto& w : writers) w.join();
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a writer process failed";
  }
  writing = false;
  reader.join();
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(partial, 0) << "a reader saw an incomplete entry";
  EXPECT_GT(hits, 0);
  EXPECT_EQ(listing(), std::vector<std::string>{"e.tex"});
  const io::CacheEntry e = io::readCacheEntry(target, key_);
  ASSERT_EQ(e.status, CacheRead::Hit);
  EXPECT_EQ(e.grids[0].bytes, big);
}

}  // namespace
}  // namespace clouds
