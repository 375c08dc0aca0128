// What loadTextures keeps: baked defaults in memory for the life of the process, and every
// texture (baked, or decoded from a file) in a persistent cache on disk between processes.
//
// Every process used to bake the defaults again (about 0.9 s of CPU, most of a default
// plate's start) and to load OpenImageIO to decode file textures again (0.4 s for the
// plugin's first use, then 5-25 ms a file). A texture is cached in the form the set holds
// (8-bit mip chains and images; the weather map as the float bake of one seed, so that a
// blend of two seeds is two entries, not one per blend factor); the kernels' layouts are
// not, since they take a few milliseconds to make and twice the bytes to read.
//
// Layout: <root>/textures/v<format>-<build>/<name>-<xxh64 of the key>.tex, one file per
// texture in io/cache_file.h's format, whose header holds the whole key. <root> is
// TextureCacheOptions::directory, $CLOUDS_CACHE_DIR, $XDG_CACHE_HOME/libclouds or
// $HOME/.cache/libclouds. <build> is the GNU build id of the file libclouds was loaded
// from: a rebuilt library that bakes other bytes (a changed baker, a version bump) never
// reads the entries of the old one. The most recently used other builds' directories are
// kept (an install and a few development builds side by side), older ones removed when a
// new build's directory is made.
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "clouds/textures.h"

namespace clouds {

/// Bumped whenever what an entry holds for a texture changes (its grids, the keys' words).
inline constexpr int kTextureCacheFormat = 1;

/// The directory of this build's entries, or empty when the persistent cache is off (the
/// option, CLOUDS_CACHE=off, or no directory to be found). Nothing is created here.
std::filesystem::path textureCacheDirectory(const TextureCacheOptions& options);

/// What names this build in every key: libclouds' version where the build defines it, the
/// cache format and the library file's GNU build id (its size and modification time where
/// it has none).
const std::string& textureCacheBuild();

/// The key of a texture decoded from `file` by `decoder` (the decoder's name and every
/// option that changes its bytes): the canonical path, size, modification and change times
/// in nanoseconds and the inode. Empty when the file cannot be found (then it is not cached
/// and the decoder reports the error).
std::string fileTextureKey(const std::filesystem::path& file, const std::string& decoder);

/// The cache as one loadTextures sees it. `T` is std::vector<Volume8> (a mip chain),
/// Image8 or ImageF.
class TextureCache {
 public:
  explicit TextureCache(const TextureCacheOptions& options);

  /// A baked texture: from memory, else from disk, else bake() (kept in both). `name` is
  /// a short label for the entry's file name; `key` every parameter of the bake.
  template <class T>
  std::shared_ptr<const T> baked(const std::string& name, const std::string& key, const std::function<T()>& bake);

  /// A texture decoded from `file`: from disk, else decode() (written to disk when the
  /// file did not change while it was read). `decoder` as for fileTextureKey.
  template <class T>
  T decoded(const std::string& name, const std::filesystem::path& file, const std::string& decoder,
            const std::function<T()>& decode);

 private:
  template <class T>
  std::shared_ptr<T> load(const std::string& name, const std::string& key);
  template <class T>
  void store(const std::string& name, const std::string& key, const T& value);
  std::filesystem::path entryPath(const std::string& name, const std::string& key) const;

  std::filesystem::path dir_;  ///< empty: no persistent cache
  bool touched_ = false;       ///< dir_'s time marked as used by this load
};

/// What the persistent cache did in this process (for tests and diagnostics).
struct TextureCacheCounters {
  int hits = 0;        ///< entries read
  int misses = 0;      ///< entries absent
  int rejected = 0;    ///< entries present but corrupt, truncated or of another key
  int written = 0;     ///< entries written
  int unwritten = 0;   ///< entries that could not be written
};
TextureCacheCounters textureCacheCounters();
void resetTextureCacheCounters();

/// Forgets the baked textures kept in memory, so that the next load reads the disk (tests).
void forgetBakedTextures();

}  // namespace clouds
