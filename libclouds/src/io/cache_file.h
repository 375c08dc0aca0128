// One entry of a persistent cache: a file that names its own key and carries checksums of
// everything in it, so that a reader can tell a complete entry of the key it asked for
// from a truncated, corrupt, foreign or older one, and treat all of those as absent.
//
// Layout (integers little-endian):
//   0        8 bytes   magic "CLDCACHE"
//   8        u32       kCacheFileVersion
//   12       u32       grid count n (1..64)
//   16       u64       key length k (1..65536)
//   24       k bytes   the key
//   24+k     n x 32    grid table: width, height, depth, channels, element bytes (i32 each),
//                      0 (u32), xxh64 of the grid's bytes (u64)
//   H=24+k+32n  u64    xxh64 of bytes [0, H)
//   H+8      payload   the grids' bytes in order, host byte order (the key names the build)
// The file's size is exactly H + 8 + the payload.
//
// Writes go to a temporary with a name unique to the writer (process, thread and a random
// part: io/atomic_write.h's "<target>.tmp-<pid>" would be shared by two threads of one
// process) in the target's directory and are renamed over the target: two writers of one
// key both succeed and one complete file remains, and a reader sees an old complete file,
// a new complete one, or none. There is no fsync: after a crash an entry renamed before its
// blocks reached the disk fails its checksum and is written again.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace clouds::io {

/// Bumped whenever the layout above changes: an entry of another version is rejected.
inline constexpr uint32_t kCacheFileVersion = 1;

/// The shape of one texel grid of an entry (a mip level, an image).
struct CacheGridShape {
  int32_t width = 0, height = 0, depth = 0, channels = 0, elementBytes = 0;
  /// width * height * depth * channels * elementBytes.
  size_t bytes() const;
  bool operator==(const CacheGridShape&) const = default;
};

/// A grid to write: its shape and shape.bytes() bytes at data.
struct CacheGridIn {
  CacheGridShape shape;
  const void* data = nullptr;
};

/// A grid read back.
struct CacheGrid {
  CacheGridShape shape;
  std::vector<uint8_t> bytes;
};

enum class CacheRead {
  Hit,       ///< a complete entry of the key
  Absent,    ///< no file at the path
  Rejected,  ///< a file that is not a complete, intact entry of the key (or could not be read)
};

struct CacheEntry {
  CacheRead status = CacheRead::Absent;
  std::vector<CacheGrid> grids;  ///< the grids of a hit
};

/// Writes the entry of `key` at `path` through a temporary and a rename. Returns false on
/// any failure (no directory, no permission, a full disk, grids no entry can hold), leaving
/// no temporary behind; never throws.
bool writeCacheEntry(const std::filesystem::path& path, std::string_view key, const std::vector<CacheGridIn>& grids);

/// Reads the entry at `path` if it is a complete, intact entry of exactly `key`. Reads at
/// most what the file holds (no size in a header can make it allocate more); never throws
/// and never blocks on a path that is not a regular file.
CacheEntry readCacheEntry(const std::filesystem::path& path, std::string_view key);

}  // namespace clouds::io
