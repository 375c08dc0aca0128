// The persistent texture cache behind loadTextures (render/texture_cache.h): a second process
// reads what the first baked or decoded, with the same bytes; different parameters or a
// changed file are other entries; a corrupt entry is made again and rewritten; writers at
// once leave one valid entry; the bypass writes nothing; a cache that cannot be written
// changes nothing but the time. Every test works in a scratch cache (CLOUDS_CACHE_DIR) and
// forgets the baked textures kept in memory where it needs the disk to be read.
#include "render/texture_cache.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <latch>
#include <optional>
#include <thread>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "common/scratch.h"
#include "io/cache_file.h"
#include "render/seed_scene.h"

namespace clouds {
namespace {

namespace fs = std::filesystem;

/// Sets an environment variable for the life of the object, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value->c_str(), 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

bool sameVolumes(const std::vector<Volume8>& a, const std::vector<Volume8>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].width != b[i].width || a[i].height != b[i].height || a[i].depth != b[i].depth ||
        a[i].channels != b[i].channels || a[i].texels != b[i].texels)
      return false;
  return true;
}
bool sameImage(const Image8& a, const Image8& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels && a.texels == b.texels;
}
void expectSameSet(const TextureSet& a, const TextureSet& b) {
  EXPECT_TRUE(sameVolumes(a.shape, b.shape)) << "shape";
  EXPECT_TRUE(sameVolumes(a.detail, b.detail)) << "detail";
  EXPECT_TRUE(sameImage(a.weather, b.weather)) << "weather";
  EXPECT_TRUE(sameImage(a.curl, b.curl)) << "curl";
  EXPECT_TRUE(sameImage(a.blueNoise, b.blueNoise)) << "blue noise";
  EXPECT_TRUE(sameImage(a.alto, b.alto)) << "alto";
  EXPECT_EQ(a.provenance, b.provenance);
}

/// The key an entry file names in its header (io/cache_file.h: its length at byte 16, the
/// key from byte 24).
std::string keyOf(const fs::path& entry) {
  const std::vector<uint8_t> b = testing::fileBytes(entry);
  if (b.size() < 24) return {};
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= uint64_t(b[16 + i]) << (8 * i);
  if (24 + n > b.size()) return {};
  return std::string(b.begin() + 24, b.begin() + 24 + long(n));
}

bool intact(const fs::path& entry) {
  return io::readCacheEntry(entry, keyOf(entry)).status == io::CacheRead::Hit;
}

class TextureCacheTest : public testing::ScratchDir {
 protected:
  void SetUp() override {
    ScratchDir::SetUp();
    cacheDir_.emplace("CLOUDS_CACHE_DIR", (dir_ / "cache").string());
    cacheSwitch_.emplace("CLOUDS_CACHE", std::nullopt);
    forgetBakedTextures();
    resetTextureCacheCounters();
  }
  void TearDown() override {
    forgetBakedTextures();
    cacheSwitch_.reset();
    cacheDir_.reset();
    ScratchDir::TearDown();
  }

  /// This build's entry directory in the scratch cache.
  fs::path entries() const { return textureCacheDirectory({}); }
  /// The entry files, by name.
  std::vector<std::string> entryNames() const {
    std::vector<std::string> names;
    std::error_code ec;
    for (fs::directory_iterator it(entries(), ec), end; !ec && it != end; it.increment(ec))
      names.push_back(it->path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path entryOf(const std::string& name) const {
    for (const std::string& n : entryNames())
      if (n.compare(0, name.size() + 1, name + "-") == 0) return entries() / n;
    ADD_FAILURE() << "no entry of " << name;
    return {};
  }
  /// The set as baked afresh, without any cache.
  static std::shared_ptr<const TextureSet> fresh(const Scene& s) {
    forgetBakedTextures();
    TextureCacheOptions off;
    off.persistent = false;
    auto t = loadTextures(s, {}, off);
    forgetBakedTextures();
    return t;
  }

  std::optional<ScopedEnv> cacheDir_, cacheSwitch_;
};

// ---- hit --------------------------------------------------------------------------------------
TEST_F(TextureCacheTest, ASecondProcessReadsTheEntriesAndGetsTheSameBytes) {
  const Scene s = defaultScene();
  const auto first = loadTextures(s);
  TextureCacheCounters c = textureCacheCounters();
  EXPECT_EQ(c.misses, 6);
  EXPECT_EQ(c.written, 6);
  EXPECT_EQ(c.hits, 0);
  const std::vector<std::string> names = entryNames();
  ASSERT_EQ(names.size(), 6u);
  for (const std::string& n : names) EXPECT_TRUE(intact(entries() / n)) << n;

  forgetBakedTextures();  // as a new process would start
  const auto second = loadTextures(s);
  c = textureCacheCounters();
  EXPECT_EQ(c.hits, 6);
  EXPECT_EQ(c.written, 6);  // nothing rewritten
  expectSameSet(*first, *second);
  expectSameSet(*second, *fresh(s));
  EXPECT_EQ(entryNames(), names);
}

TEST_F(TextureCacheTest, WhatLoadsIsTheEntry) {
  // an intact entry of the key with other texels: what loads is what the disk holds
  const Scene s = defaultScene();
  const auto baked = loadTextures(s);
  const fs::path alto = entryOf("alto");
  const std::vector<uint8_t> sevens(size_t(baked->alto.width) * baked->alto.height, 7);
  ASSERT_TRUE(io::writeCacheEntry(alto, keyOf(alto), {{{baked->alto.width, baked->alto.height, 1, 1, 1}, sevens.data()}}));
  forgetBakedTextures();
  const auto read = loadTextures(s);
  EXPECT_EQ(read->alto.texels, sevens);
  EXPECT_TRUE(sameVolumes(read->shape, baked->shape));
}

// ---- miss: the key ------------------------------------------------------------------------------
TEST_F(TextureCacheTest, EveryBakeParameterIsInTheKey) {
  Scene s = defaultScene();
  s.weather.seed = 1;
  const auto seed1 = loadTextures(s);
  EXPECT_EQ(entryNames().size(), 6u);
  const std::string weather1 = keyOf(entryOf("weather"));
  EXPECT_NE(weather1.find("weather size 512 seed 1,"), std::string::npos) << weather1;
  EXPECT_NE(keyOf(entryOf("shape")).find("shape size 128 seed 0 perlin 8x3 worley base 4"), std::string::npos);
  // every key starts with this build's name
  for (const std::string& n : entryNames()) EXPECT_EQ(keyOf(entries() / n).rfind(textureCacheBuild() + "\n", 0), 0u) << n;

  s.weather.seed = 2;  // another weather map: one more entry, the other textures' stay
  resetTextureCacheCounters();
  const auto seed2 = loadTextures(s);
  EXPECT_EQ(textureCacheCounters().written, 1);
  EXPECT_EQ(entryNames().size(), 7u);
  EXPECT_FALSE(sameImage(seed1->weather, seed2->weather));

  // a blend toward seed 3: seed 3's bake is one more entry; the blend factor is none
  s.weather.next_seed = 3;
  s.weather.blend = 0.5f;
  const auto half = loadTextures(s);
  EXPECT_EQ(entryNames().size(), 8u);
  s.weather.blend = 0.25f;
  const auto quarter = loadTextures(s);
  EXPECT_EQ(entryNames().size(), 8u);
  EXPECT_FALSE(sameImage(half->weather, quarter->weather));
  EXPECT_FALSE(sameImage(half->weather, seed2->weather));
  // and they are what a bake without the cache gives
  forgetBakedTextures();
  const auto quarterAgain = loadTextures(s);
  EXPECT_TRUE(sameImage(quarterAgain->weather, quarter->weather));
  EXPECT_TRUE(sameImage(fresh(s)->weather, quarter->weather));
}

TEST_F(TextureCacheTest, TheBuildNamesItsDirectoryAndEveryKey) {
  const std::string& build = textureCacheBuild();
  EXPECT_NE(build.find("texture cache " + std::to_string(kTextureCacheFormat)), std::string::npos) << build;
  EXPECT_NE(build.find(" build "), std::string::npos) << build;
  const std::string dirName = entries().filename().string();
  EXPECT_EQ(dirName.rfind("v" + std::to_string(kTextureCacheFormat) + "-", 0), 0u) << dirName;
  EXPECT_EQ(entries().parent_path(), dir_ / "cache" / "textures");
}

// ---- corrupt entries ---------------------------------------------------------------------------
TEST_F(TextureCacheTest, ACorruptEntryIsIgnoredAndRewritten) {
  const Scene s = defaultScene();
  const auto reference = loadTextures(s);
  // shape cut in half, a payload byte of the weather map flipped, the curl entry replaced by
  // text, the blue noise emptied, the alto's key changed (the same length: a foreign entry)
  {
    std::vector<uint8_t> b = testing::fileBytes(entryOf("shape"));
    b.resize(b.size() / 2);
    testing::writeBytes(entryOf("shape"), b);
  }
  {
    std::vector<uint8_t> b = testing::fileBytes(entryOf("weather"));
    b[b.size() - 1000] ^= 0x10;
    testing::writeBytes(entryOf("weather"), b);
  }
  testing::writeBytes(entryOf("curl"), std::vector<uint8_t>(5000, 'x'));
  testing::writeBytes(entryOf("blue_noise"), {});
  {
    std::vector<uint8_t> b = testing::fileBytes(entryOf("alto"));
    b[30] ^= 0x01;
    testing::writeBytes(entryOf("alto"), b);
  }
  for (const char* n : {"shape", "weather", "curl", "blue_noise", "alto"}) EXPECT_FALSE(intact(entryOf(n))) << n;

  forgetBakedTextures();
  resetTextureCacheCounters();
  const auto again = loadTextures(s);
  TextureCacheCounters c = textureCacheCounters();
  EXPECT_EQ(c.rejected, 5);
  EXPECT_EQ(c.hits, 1);  // detail
  EXPECT_EQ(c.written, 5);
  expectSameSet(*again, *reference);
  EXPECT_EQ(entryNames().size(), 6u);
  for (const std::string& n : entryNames()) EXPECT_TRUE(intact(entries() / n)) << n;

  forgetBakedTextures();
  resetTextureCacheCounters();
  expectSameSet(*loadTextures(s), *reference);
  EXPECT_EQ(textureCacheCounters().hits, 6);
}

// ---- writers at once ----------------------------------------------------------------------------
TEST_F(TextureCacheTest, ConcurrentLoadsIntoAnEmptyCacheAgreeAndLeaveOneEntryEach) {
  const Scene s = defaultScene();
  constexpr int kThreads = 4;
  std::vector<std::shared_ptr<const TextureSet>> sets(kThreads);
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      start.arrive_and_wait();
      sets[i] = loadTextures(s);
    });
  for (auto& t : threads) t.join();
  const auto reference = fresh(s);
  for (int i = 0; i < kThreads; ++i) expectSameSet(*sets[i], *reference);
  const std::vector<std::string> names = entryNames();
  EXPECT_EQ(names.size(), 6u);  // one file per texture: no temporary left, no duplicate
  for (const std::string& n : names) EXPECT_TRUE(intact(entries() / n)) << n;
  EXPECT_EQ(textureCacheCounters().unwritten, 0);
}

#ifdef CLOUDS_CLOUDRENDER
// Processes of a render farm starting at once on an empty cache: each writes the texels it
// loaded (--dump-textures), and all are those of a process without a cache.
TEST_F(TextureCacheTest, ConcurrentProcessesIntoAnEmptyCacheAgreeAndLeaveOneEntryEach) {
  constexpr int kProcesses = 4;
  // one process without a cache, then kProcesses at once in the background; wait for all
  std::string script = "cd '" + dir_.string() + "'\nCLOUDS_CACHE=off '" CLOUDS_CLOUDRENDER "' -q --dump-textures off >/dev/null || exit 1\n";
  for (int i = 0; i < kProcesses; ++i)
    script += "'" CLOUDS_CLOUDRENDER "' -q --dump-textures p" + std::to_string(i) + " >/dev/null & pid" + std::to_string(i) + "=$!\n";
  script += "s=0\n";
  for (int i = 0; i < kProcesses; ++i) script += "wait $pid" + std::to_string(i) + " || s=1\n";
  script += "exit $s\n";
  testing::writeBytes(dir_ / "farm.sh", std::vector<uint8_t>(script.begin(), script.end()));
  ASSERT_EQ(std::system(("bash '" + (dir_ / "farm.sh").string() + "'").c_str()), 0) << script;

  const auto listing = [](const fs::path& d) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> dumped = listing(dir_ / "off");
  ASSERT_FALSE(dumped.empty());
  for (int i = 0; i < kProcesses; ++i) {
    const fs::path p = dir_ / ("p" + std::to_string(i));
    ASSERT_EQ(listing(p), dumped) << p;
    for (const std::string& f : dumped)
      EXPECT_EQ(testing::fileBytes(p / f), testing::fileBytes(dir_ / "off" / f)) << p / f;
  }
  // one valid entry per texture, nothing else
  std::vector<fs::path> builds;
  for (const auto& e : fs::directory_iterator(dir_ / "cache" / "textures")) builds.push_back(e.path());
  ASSERT_EQ(builds.size(), 1u);
  const std::vector<std::string> entriesWritten = listing(builds[0]);
  EXPECT_EQ(entriesWritten.size(), 6u);
  for (const std::string& n : entriesWritten) EXPECT_TRUE(intact(builds[0] / n)) << n;
}
#endif

// ---- file textures ------------------------------------------------------------------------------
TEST_F(TextureCacheTest, AChangedFileIsAMiss) {
  // a TGA weather map (the same size whatever its texels), rewritten in place
  const fs::path file = dir_ / "weather.tga";
  Image8 img(16, 8, 3);
  for (size_t i = 0; i < img.texels.size(); ++i) img.texels[i] = uint8_t(i);
  writeTga(file, img);
  const auto past = fs::file_time_type::clock::now() - std::chrono::hours(24);
  fs::last_write_time(file, past);
  Scene s = defaultScene();
  s.textures.weather = file.string();

  const auto first = loadTextures(s);
  EXPECT_TRUE(sameImage(first->weather, img));
  const int written = textureCacheCounters().written;
  ASSERT_EQ(entryNames().size(), 6u);  // the file's entry beside the five other baked defaults'
  const fs::path entry = entryOf("weather");
  EXPECT_NE(keyOf(entry).find("path " + fs::canonical(file).string() + " size "), std::string::npos) << keyOf(entry);

  resetTextureCacheCounters();
  EXPECT_TRUE(sameImage(loadTextures(s)->weather, img));
  EXPECT_EQ(textureCacheCounters().hits, 1);  // the file's (file textures are not kept in memory)
  EXPECT_EQ(textureCacheCounters().misses, 0);

  // the same bytes with a new modification time: a miss
  fs::last_write_time(file, past + std::chrono::seconds(1));
  resetTextureCacheCounters();
  EXPECT_TRUE(sameImage(loadTextures(s)->weather, img));
  EXPECT_EQ(textureCacheCounters().misses, 1);

  // other texels written in place, the same size and modification time: the change time
  // tells it apart
  Image8 other = img;
  for (auto& t : other.texels) t = uint8_t(255 - t);
  const fs::path tmp = dir_ / "other.tga";
  writeTga(tmp, other);
  {
    const std::vector<uint8_t> bytes = testing::fileBytes(tmp);
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);  // the same inode
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  fs::last_write_time(file, past + std::chrono::seconds(1));
  resetTextureCacheCounters();
  const auto changed = loadTextures(s);
  EXPECT_TRUE(sameImage(changed->weather, other));
  EXPECT_EQ(textureCacheCounters().misses, 1);
  EXPECT_GT(written, 0);
}

TEST_F(TextureCacheTest, FileVolumesAndImagesComeBackAsDecoded) {
  // the original's textures (seed assets: TGA, PNG and JPG through OpenImageIO)
  const Scene s = test::withSeedAssetTextures(defaultScene());
  const auto decoded = loadTextures(s);
  resetTextureCacheCounters();
  const auto read = loadTextures(s);
  EXPECT_EQ(textureCacheCounters().hits, 5);  // the shape is baked and kept in memory
  expectSameSet(*read, *decoded);
  expectSameSet(*read, *fresh(s));
}

TEST_F(TextureCacheTest, AMissingFileIsReportedAsWithoutACache) {
  Scene s = defaultScene();
  s.textures.curl = (dir_ / "missing.tga").string();
  try {
    loadTextures(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.tga"), std::string::npos) << e.what();
  }
}

// ---- bypass --------------------------------------------------------------------------------------
TEST_F(TextureCacheTest, TheBypassWritesNothing) {
  const Scene s = defaultScene();
  TextureCacheOptions off;
  off.persistent = false;
  EXPECT_TRUE(textureCacheDirectory(off).empty());
  const auto a = loadTextures(s, {}, off);
  EXPECT_FALSE(fs::exists(dir_ / "cache"));
  for (const char* value : {"off", "OFF", "0", "false", "no"}) {
    ScopedEnv env("CLOUDS_CACHE", std::string(value));
    EXPECT_TRUE(textureCacheDirectory({}).empty()) << value;
    forgetBakedTextures();
    expectSameSet(*loadTextures(s), *a);
    EXPECT_FALSE(fs::exists(dir_ / "cache")) << value;
  }
  const TextureCacheCounters c = textureCacheCounters();
  EXPECT_EQ(c.hits + c.misses + c.rejected + c.written + c.unwritten, 0);
  // and anything else leaves it on
  ScopedEnv on("CLOUDS_CACHE", std::string("on"));
  EXPECT_FALSE(textureCacheDirectory({}).empty());
}

// ---- unwritable cache -------------------------------------------------------------------------------
TEST_F(TextureCacheTest, AnUnwritableCacheFallsBackToBaking) {
  const Scene s = defaultScene();
  const auto reference = fresh(s);
  testing::writeBytes(dir_ / "file", {1});
  {
    ScopedEnv env("CLOUDS_CACHE_DIR", (dir_ / "file" / "cache").string());  // a file where a directory must be
    expectSameSet(*loadTextures(s), *reference);
    EXPECT_EQ(textureCacheCounters().unwritten, 6);
    EXPECT_EQ(textureCacheCounters().written, 0);
  }
  if (::geteuid() != 0) {  // (root writes anywhere)
    fs::create_directories(dir_ / "ro");
    ::chmod((dir_ / "ro").c_str(), 0500);
    ScopedEnv env("CLOUDS_CACHE_DIR", (dir_ / "ro").string());
    forgetBakedTextures();
    expectSameSet(*loadTextures(s), *reference);
    ::chmod((dir_ / "ro").c_str(), 0700);
    EXPECT_TRUE(fs::is_empty(dir_ / "ro"));
  }
}

// ---- where the cache is -------------------------------------------------------------------------------
TEST_F(TextureCacheTest, TheDirectoryFollowsTheOptionThenTheEnvironment) {
  const fs::path tail = fs::path("textures") / entries().filename();
  ScopedEnv xdg("XDG_CACHE_HOME", std::string("/x/cache"));
  ScopedEnv home("HOME", std::string("/home/someone"));
  TextureCacheOptions at;
  at.directory = "/explicit";
  EXPECT_EQ(textureCacheDirectory(at), "/explicit" / tail);
  EXPECT_EQ(textureCacheDirectory({}), dir_ / "cache" / tail);
  {
    ScopedEnv unset("CLOUDS_CACHE_DIR", std::nullopt);
    EXPECT_EQ(textureCacheDirectory({}), "/x/cache/libclouds" / tail);
    {
      ScopedEnv relative("XDG_CACHE_HOME", std::string("relative"));  // the XDG spec: ignored
      EXPECT_EQ(textureCacheDirectory({}), "/home/someone/.cache/libclouds" / tail);
    }
    ScopedEnv noXdg("XDG_CACHE_HOME", std::nullopt);
    EXPECT_EQ(textureCacheDirectory({}), "/home/someone/.cache/libclouds" / tail);
    ScopedEnv noHome("HOME", std::nullopt);
    EXPECT_TRUE(textureCacheDirectory({}).empty());
  }
}

TEST_F(TextureCacheTest, ANewBuildKeepsOnlyTheMostRecentlyUsedOtherBuilds) {
  const fs::path builds = dir_ / "cache" / "textures";
  const auto now = fs::file_time_type::clock::now();
  for (int i = 0; i < 7; ++i) {
    const fs::path old = builds / ("v1-old" + std::to_string(i));
    fs::create_directories(old);
    testing::writeBytes(old / "e.tex", {1});
    fs::last_write_time(old, now - std::chrono::hours(24 * (i + 1)));  // old0 the most recent
  }
  fs::create_directories(builds / "notes");  // not a build's directory: kept
  loadTextures(defaultScene());
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(builds)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  std::vector<std::string> want = {"notes", "v1-old0", "v1-old1", "v1-old2", "v1-old3", entries().filename().string()};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(left, want);
}

}  // namespace
}  // namespace clouds
