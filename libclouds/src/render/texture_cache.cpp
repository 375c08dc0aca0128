// The in-memory and persistent texture caches of loadTextures (render/texture_cache.h).
#include "render/texture_cache.h"

#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/cache_file.h"
#include "io/xxhash64.h"

namespace clouds {

namespace fs = std::filesystem;

namespace {

// How many other builds' directories survive when a new build's directory is made: an
// installed library and a few development builds used in turn keep their entries, and a
// developer's hundredth rebuild does not leave a hundred directories.
constexpr int kKeptOtherBuilds = 4;

std::string hex64(uint64_t v) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(v));
  return s;
}

// ---- this build's name ----------------------------------------------------------------------
int anchor;  // an address inside libclouds' own image, whatever binary it is linked into

struct BuildSearch {
  uintptr_t address = 0;
  std::string buildId;  ///< hex of the NT_GNU_BUILD_ID note
  std::string file;     ///< the object's path ("" for the main program)
};

/// dl_iterate_phdr callback: the object whose loaded segments hold search->address, and the
/// GNU build id in its note segments.
int findBuild(dl_phdr_info* info, size_t, void* data) {
  auto* search = static_cast<BuildSearch*>(data);
  bool holds = false;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    const uintptr_t start = info->dlpi_addr + ph.p_vaddr;
    if (ph.p_type == PT_LOAD && search->address >= start && search->address - start < ph.p_memsz) holds = true;
  }
  if (!holds) return 0;
  search->file = info->dlpi_name ? info->dlpi_name : "";
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const size_t align = ph.p_align == 8 ? 8 : 4;
    const auto pad = [align](size_t n) { return (n + align - 1) / align * align; };
    const uint8_t* p = reinterpret_cast<const uint8_t*>(info->dlpi_addr + ph.p_vaddr);
    const uint8_t* const end = p + ph.p_memsz;
    while (size_t(end - p) >= sizeof(ElfW(Nhdr))) {
      ElfW(Nhdr) note;
      std::memcpy(&note, p, sizeof note);
      const uint8_t* name = p + sizeof note;
      const uint8_t* desc = name + pad(note.n_namesz);
      if (desc > end || size_t(end - desc) < note.n_descsz) break;
      if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
        for (size_t k = 0; k < note.n_descsz; ++k) {
          char byte[3];
          std::snprintf(byte, sizeof byte, "%02x", desc[k]);
          search->buildId += byte;
        }
        return 1;
      }
      p = desc + pad(note.n_descsz);
    }
  }
  return 1;
}

#ifdef CLOUDS_VERSION
constexpr const char* kVersion = CLOUDS_VERSION;
#else
constexpr const char* kVersion = "unversioned";
#endif

struct Build {
  std::string key;  ///< the first line of every key
  std::string tag;  ///< the directory's name
};

const Build& build() {
  static const Build b = [] {
    BuildSearch search;
    search.address = reinterpret_cast<uintptr_t>(&anchor);
    dl_iterate_phdr(findBuild, &search);
    std::string id = search.buildId;
    if (id.empty()) {
      // no build id (a linker without --build-id): the file's size and modification time
      const std::string file = search.file.empty() ? "/proc/self/exe" : search.file;
      struct stat st {};
      if (::stat(file.c_str(), &st) == 0)
        id = "file " + file + " size " + std::to_string(st.st_size) + " mtime " + std::to_string(st.st_mtim.tv_sec) +
             "." + std::to_string(st.st_mtim.tv_nsec);
      else
        id = "file " + file;
    }
    Build out;
    out.key = std::string("libclouds ") + kVersion + " texture cache " + std::to_string(kTextureCacheFormat) +
              " entry file " + std::to_string(io::kCacheFileVersion) + " build " + id;
    const std::string shortId = search.buildId.empty() ? hex64(io::xxh64(id)) : search.buildId.substr(0, 16);
    out.tag = "v" + std::to_string(kTextureCacheFormat) + "-" + shortId;
    return out;
  }();
  return b;
}

// ---- where the cache is ---------------------------------------------------------------------
std::string environment(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

bool offInEnvironment() {
  std::string v = environment("CLOUDS_CACHE");
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return v == "off" || v == "0" || v == "false" || v == "no";
}

/// Removes all but the kKeptOtherBuilds most recently used sibling build directories of dir
/// (a directory's time is that of its last write, or of its last hit: TextureCache marks it).
void pruneOtherBuilds(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> others;
  for (fs::directory_iterator it(dir.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code statEc;
    if (it->path() == dir || name.size() < 3 || name[0] != 'v' || !std::isdigit(static_cast<unsigned char>(name[1])) ||
        !it->is_directory(statEc))
      continue;
    const auto used = fs::last_write_time(it->path(), statEc);
    if (!statEc) others.emplace_back(used, it->path());
  }
  std::sort(others.begin(), others.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t i = kKeptOtherBuilds; i < others.size(); ++i) fs::remove_all(others[i].second, ec);
}

// ---- what the cache did -----------------------------------------------------------------
struct Counters {
  std::atomic<int> hits{0}, misses{0}, rejected{0}, written{0}, unwritten{0};
};
Counters& counters() {
  static Counters* c = new Counters;  // never destroyed: a load may run in another static's destructor
  return *c;
}

// ---- baked textures kept in memory --------------------------------------------------------
struct Memo {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const void>> values;
};
Memo& memo() {
  static Memo* m = new Memo;  // never destroyed, as counters()
  return *m;
}

// ---- a texture as an entry's grids ------------------------------------------------------
/// The word in the key that says what the entry holds.
template <class T>
constexpr const char* holds() {
  if constexpr (std::is_same_v<T, std::vector<Volume8>>) return "mip chain of 8-bit volumes";
  else if constexpr (std::is_same_v<T, Image8>) return "8-bit image";
  else return "float image";
}

template <class Texel>
io::CacheGridIn gridOf(const Image2D<Texel>& img) {
  return {{img.width, img.height, 1, img.channels, int32_t(sizeof(Texel))}, img.texels.data()};
}
io::CacheGridIn gridOf(const Volume8& v) { return {{v.width, v.height, v.depth, v.channels, 1}, v.texels.data()}; }

std::vector<io::CacheGridIn> gridsOf(const std::vector<Volume8>& chain) {
  std::vector<io::CacheGridIn> grids;
  for (const Volume8& level : chain) grids.push_back(gridOf(level));
  return grids;
}
template <class Texel>
std::vector<io::CacheGridIn> gridsOf(const Image2D<Texel>& img) {
  return {gridOf(img)};
}

bool fromGrids(std::vector<io::CacheGrid>& grids, std::vector<Volume8>& chain) {
  chain.clear();
  for (io::CacheGrid& g : grids) {
    if (g.shape.elementBytes != 1) return false;
    Volume8& level = chain.emplace_back();
    level.width = g.shape.width, level.height = g.shape.height, level.depth = g.shape.depth;
    level.channels = g.shape.channels;
    level.texels = std::move(g.bytes);
  }
  return !chain.empty();
}
template <class Texel>
bool fromGrids(std::vector<io::CacheGrid>& grids, Image2D<Texel>& img) {
  if (grids.size() != 1 || grids[0].shape.depth != 1 || grids[0].shape.elementBytes != int32_t(sizeof(Texel)))
    return false;
  const io::CacheGrid& g = grids[0];
  img = Image2D<Texel>(g.shape.width, g.shape.height, g.shape.channels);
  std::memcpy(img.texels.data(), g.bytes.data(), g.bytes.size());
  return true;
}

template <class T>
std::string fullKey(const std::string& key) {
  return build().key + "\n" + holds<T>() + ": " + key;
}

}  // namespace

// ---- the public face of the file --------------------------------------------------------------
fs::path textureCacheDirectory(const TextureCacheOptions& options) {
  if (!options.persistent || offInEnvironment()) return {};
  fs::path root = options.directory;
  if (root.empty()) root = environment("CLOUDS_CACHE_DIR");
  if (root.empty()) {
    const fs::path xdg = environment("XDG_CACHE_HOME");
    if (xdg.is_absolute()) root = xdg / "libclouds";  // (the XDG spec: a relative path is ignored)
  }
  if (root.empty()) {
    const std::string home = environment("HOME");
    if (!home.empty()) root = fs::path(home) / ".cache" / "libclouds";
  }
  if (root.empty()) return {};
  return root / "textures" / build().tag;
}

const std::string& textureCacheBuild() { return build().key; }

std::string fileTextureKey(const fs::path& file, const std::string& decoder) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(file, ec);
  struct stat st {};
  if (ec || ::stat(canonical.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};
  const auto time = [](const timespec& t) {
    char s[40];
    std::snprintf(s, sizeof s, "%lld.%09ld", static_cast<long long>(t.tv_sec), static_cast<long>(t.tv_nsec));
    return std::string(s);
  };
  return "file " + decoder + " path " + canonical.string() + " size " + std::to_string(st.st_size) + " mtime " +
         time(st.st_mtim) + " ctime " + time(st.st_ctim) + " inode " + std::to_string(st.st_ino);
}

TextureCache::TextureCache(const TextureCacheOptions& options) : dir_(textureCacheDirectory(options)) {}

fs::path TextureCache::entryPath(const std::string& name, const std::string& key) const {
  return dir_ / (name + "-" + hex64(io::xxh64(key)) + ".tex");
}

template <class T>
std::shared_ptr<T> TextureCache::load(const std::string& name, const std::string& key) {
  if (dir_.empty()) return nullptr;
  const std::string full = fullKey<T>(key);
  io::CacheEntry entry = io::readCacheEntry(entryPath(name, full), full);
  if (entry.status == io::CacheRead::Absent) {
    ++counters().misses;
    return nullptr;
  }
  auto value = std::make_shared<T>();
  if (entry.status != io::CacheRead::Hit || !fromGrids(entry.grids, *value)) {
    ++counters().rejected;
    return nullptr;
  }
  ++counters().hits;
  if (!touched_) {
    // mark this build's directory as used (pruneOtherBuilds keeps the recently used ones);
    // a read-only cache is still read
    ::utimensat(AT_FDCWD, dir_.c_str(), nullptr, 0);
    touched_ = true;
  }
  return value;
}

template <class T>
void TextureCache::store(const std::string& name, const std::string& key, const T& value) {
  if (dir_.empty()) return;
  std::error_code ec;
  const bool created = fs::create_directories(dir_, ec);
  const std::string full = fullKey<T>(key);
  if (ec || !io::writeCacheEntry(entryPath(name, full), full, gridsOf(value))) {
    ++counters().unwritten;
    return;
  }
  ++counters().written;
  if (created) pruneOtherBuilds(dir_);
}

template <class T>
std::shared_ptr<const T> TextureCache::baked(const std::string& name, const std::string& key,
                                             const std::function<T()>& bake) {
  const std::string memoKey = std::string(holds<T>()) + ": " + key;
  Memo& m = memo();
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    const auto it = m.values.find(memoKey);
    if (it != m.values.end()) return std::static_pointer_cast<const T>(it->second);
  }
  std::shared_ptr<const T> value = load<T>(name, key);
  if (!value) {
    auto made = std::make_shared<const T>(bake());
    store(name, key, *made);
    value = std::move(made);
  }
  std::lock_guard<std::mutex> lock(m.mutex);
  m.values.emplace(memoKey, value);
  return value;
}

template <class T>
T TextureCache::decoded(const std::string& name, const fs::path& file, const std::string& decoder,
                        const std::function<T()>& decode) {
  if (dir_.empty()) return decode();
  const std::string key = fileTextureKey(file, decoder);
  if (key.empty()) return decode();
  if (std::shared_ptr<T> hit = load<T>(name, key)) return std::move(*hit);
  T value = decode();
  // a file rewritten while it was read may have given a mix of both versions
  if (fileTextureKey(file, decoder) == key) store(name, key, value);
  return value;
}

#define CLOUDS_TEXTURE_CACHE_TYPE(T)                                                                         \
  template std::shared_ptr<const T> TextureCache::baked<T>(const std::string&, const std::string&,          \
                                                           const std::function<T()>&);                      \
  template T TextureCache::decoded<T>(const std::string&, const fs::path&, const std::string&,              \
                                      const std::function<T()>&);
CLOUDS_TEXTURE_CACHE_TYPE(std::vector<Volume8>)
CLOUDS_TEXTURE_CACHE_TYPE(Image8)
CLOUDS_TEXTURE_CACHE_TYPE(ImageF)
#undef CLOUDS_TEXTURE_CACHE_TYPE

TextureCacheCounters textureCacheCounters() {
  const Counters& c = counters();
  return {c.hits.load(), c.misses.load(), c.rejected.load(), c.written.load(), c.unwritten.load()};
}

void resetTextureCacheCounters() {
  Counters& c = counters();
  c.hits = c.misses = c.rejected = c.written = c.unwritten = 0;
}

void forgetBakedTextures() {
  Memo& m = memo();
  std::lock_guard<std::mutex> lock(m.mutex);
  m.values.clear();
}

}  // namespace clouds
