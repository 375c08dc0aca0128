// The persistent cache's entry files (io/cache_file.h has the layout and why).
#include "io/cache_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>
#include <string>
#include <thread>

#include "io/xxhash64.h"

namespace clouds::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'C', 'L', 'D', 'C', 'A', 'C', 'H', 'E'};
constexpr size_t kFixedBytes = 24;  // magic, version, grid count, key length
constexpr size_t kGridRowBytes = 32;
constexpr uint32_t kMaxGrids = 64;
constexpr uint64_t kMaxKeyBytes = 65536;
constexpr int32_t kMaxExtent = 1 << 16;  // texels per axis
constexpr int32_t kMaxChannels = 16;

// ---- little-endian fields --------------------------------------------------------------
void put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
void put64(std::vector<uint8_t>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
uint32_t get32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(p[i]) << (8 * i);
  return v;
}
uint64_t get64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= uint64_t(p[i]) << (8 * i);
  return v;
}

/// A shape an entry can hold. The bounds keep every product within 64 bits.
bool plausible(const CacheGridShape& s) {
  const auto extent = [](int32_t n) { return n >= 1 && n <= kMaxExtent; };
  return extent(s.width) && extent(s.height) && extent(s.depth) && s.channels >= 1 && s.channels <= kMaxChannels &&
         (s.elementBytes == 1 || s.elementBytes == 2 || s.elementBytes == 4 || s.elementBytes == 8);
}

/// The header: everything before the payload, its own checksum last.
std::vector<uint8_t> header(std::string_view key, const std::vector<CacheGridShape>& shapes,
                            const std::vector<uint64_t>& hashes) {
  std::vector<uint8_t> h(kMagic, kMagic + 8);
  put32(h, kCacheFileVersion);
  put32(h, uint32_t(shapes.size()));
  put64(h, key.size());
  h.insert(h.end(), key.begin(), key.end());
  for (size_t i = 0; i < shapes.size(); ++i) {
    const CacheGridShape& s = shapes[i];
    for (int32_t v : {s.width, s.height, s.depth, s.channels, s.elementBytes}) put32(h, uint32_t(v));
    put32(h, 0);
    put64(h, hashes[i]);
  }
  put64(h, xxh64(h.data(), h.size()));
  return h;
}

bool writeAll(int fd, const void* data, size_t n) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= size_t(w);
  }
  return true;
}

bool readAll(int fd, void* data, size_t n) {
  uint8_t* p = static_cast<uint8_t*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= size_t(r);
  }
  return true;
}

/// "<target>.tmp-<pid>-<thread>-<random>": unique to this writer, so that no two writers
/// (processes or threads) ever share a temporary.
fs::path uniqueTemporary(const fs::path& target) {
  static std::atomic<uint64_t> counter{0};
  thread_local std::mt19937_64 rng(std::random_device{}() ^ std::hash<std::thread::id>{}(std::this_thread::get_id()));
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + "-" +
         std::to_string(rng() & 0xffffffffu);
  return tmp;
}

/// Removes temporaries of `target` that a writer killed mid-write left behind: any older
/// than an hour (a live writer renames its own within seconds).
void removeStaleTemporaries(const fs::path& target) {
  std::error_code ec;
  const std::string prefix = target.filename().string() + ".tmp-";
  const auto cutoff = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    std::error_code timeEc;
    const auto written = fs::last_write_time(it->path(), timeEc);
    if (!timeEc && written < cutoff) fs::remove(it->path(), timeEc);
  }
}

}  // namespace

size_t CacheGridShape::bytes() const {
  return size_t(width) * size_t(height) * size_t(depth) * size_t(channels) * size_t(elementBytes);
}

bool writeCacheEntry(const fs::path& path, std::string_view key, const std::vector<CacheGridIn>& grids) {
  if (key.empty() || key.size() > kMaxKeyBytes || grids.empty() || grids.size() > kMaxGrids) return false;
  try {
    std::vector<CacheGridShape> shapes;
    std::vector<uint64_t> hashes;
    for (const CacheGridIn& g : grids) {
      if (!plausible(g.shape) || !g.data) return false;
      shapes.push_back(g.shape);
      hashes.push_back(xxh64(g.data, g.shape.bytes()));
    }
    const std::vector<uint8_t> head = header(key, shapes, hashes);

    removeStaleTemporaries(path);
    const fs::path tmp = uniqueTemporary(path);
    // 0644 less the umask, as any file the user creates (a cache shared by a farm's
    // accounts is the directory's permissions away)
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) return false;
    bool ok = writeAll(fd, head.data(), head.size());
    for (size_t i = 0; ok && i < grids.size(); ++i) ok = writeAll(fd, grids[i].data, shapes[i].bytes());
    ok = (::close(fd) == 0) && ok;  // a full disk may show up only here
    if (ok) ok = ::rename(tmp.c_str(), path.c_str()) == 0;
    if (!ok) ::unlink(tmp.c_str());
    return ok;
  } catch (...) {  // bad_alloc, a filesystem error: a cache that cannot be written is only slower
    return false;
  }
}

namespace {

/// The grids of the entry of `key` open at fd, or false if it is not a complete, intact one.
bool readIntact(int fd, std::string_view key, std::vector<CacheGrid>& grids) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  const uint64_t fileBytes = uint64_t(st.st_size);
  uint8_t fixed[kFixedBytes];
  if (fileBytes < kFixedBytes + 8 || !readAll(fd, fixed, kFixedBytes) || std::memcmp(fixed, kMagic, 8) != 0 ||
      get32(fixed + 8) != kCacheFileVersion)
    return false;
  const uint32_t count = get32(fixed + 12);
  const uint64_t keyBytes = get64(fixed + 16);
  if (count < 1 || count > kMaxGrids || keyBytes != key.size() ||
      kFixedBytes + keyBytes + kGridRowBytes * count + 8 > fileBytes)
    return false;

  // the rest of the header, its checksum and the key
  std::vector<uint8_t> head(fixed, fixed + kFixedBytes);
  head.resize(kFixedBytes + keyBytes + kGridRowBytes * count + 8);
  if (!readAll(fd, head.data() + kFixedBytes, head.size() - kFixedBytes) ||
      xxh64(head.data(), head.size() - 8) != get64(head.data() + head.size() - 8) ||
      std::memcmp(head.data() + kFixedBytes, key.data(), key.size()) != 0)
    return false;

  // the grid table; the payload must fill the rest of the file exactly
  std::vector<uint64_t> hashes(count);
  grids.assign(count, {});
  uint64_t payload = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const uint8_t* row = head.data() + kFixedBytes + keyBytes + kGridRowBytes * i;
    CacheGridShape& s = grids[i].shape;
    s = {int32_t(get32(row)), int32_t(get32(row + 4)), int32_t(get32(row + 8)), int32_t(get32(row + 12)),
         int32_t(get32(row + 16))};
    if (!plausible(s) || get32(row + 20) != 0) return false;
    hashes[i] = get64(row + 24);
    payload += s.bytes();
  }
  if (head.size() + payload != fileBytes) return false;

  for (uint32_t i = 0; i < count; ++i) {
    CacheGrid& g = grids[i];
    g.bytes.resize(g.shape.bytes());
    if (!readAll(fd, g.bytes.data(), g.bytes.size()) || xxh64(g.bytes.data(), g.bytes.size()) != hashes[i])
      return false;
  }
  return true;
}

}  // namespace

CacheEntry readCacheEntry(const fs::path& path, std::string_view key) {
  CacheEntry entry;
  // O_NONBLOCK: a FIFO at the path must not hang the reader (readIntact rejects it)
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    entry.status = errno == ENOENT ? CacheRead::Absent : CacheRead::Rejected;
    return entry;
  }
  bool intact = false;
  try {
    intact = readIntact(fd, key, entry.grids);
  } catch (...) {  // bad_alloc: this entry is not usable, nothing else is wrong
  }
  ::close(fd);
  if (intact) {
    entry.status = CacheRead::Hit;
  } else {
    entry.status = CacheRead::Rejected;
    entry.grids.clear();
  }
  return entry;
}

}  // namespace clouds::io
