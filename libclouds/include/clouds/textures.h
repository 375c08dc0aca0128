// libclouds: the set of textures a render reads, loaded from files or baked defaults.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "clouds/image.h"
#include "clouds/noise.h"
#include "clouds/scene.h"

namespace clouds {

/// The shader's six textures in the form the kernels sample: 8-bit texels, volumes as
/// cubic power-of-two single-channel mip chains (level 0 finest).
struct TextureSet {
  std::vector<Volume8> shape;   ///< mip chain of the packed shape (channel r of the file)
  std::vector<Volume8> detail;  ///< mip chain of the packed detail
  Image8 weather;               ///< 3 channels: coverage, type, precipitation
  Image8 curl;                  ///< 3 channels
  Image8 blueNoise;             ///< 1 channel
  Image8 alto;                  ///< 1 channel
  /// Where each came from ("baked default ..." or the file path), for headers and logs.
  std::vector<std::pair<std::string, std::string>> provenance;
};

/// Where loadTextures keeps textures between processes. Each texture (a baked default, or a
/// file decoded into the form above) is an entry keyed by everything that changes its bytes:
/// the bake's parameters, or the file's canonical path, size, modification and change times
/// and inode; and this build of libclouds. A missing, corrupt or mismatching entry is made
/// again and rewritten; a cache that cannot be written leaves loading as it was without one.
struct TextureCacheOptions {
  /// false: the persistent cache is neither read nor written (nothing is created on disk).
  /// The environment's CLOUDS_CACHE=off (or 0, false, no) does the same for every load.
  bool persistent = true;
  /// The cache's directory. Empty: $CLOUDS_CACHE_DIR, else $XDG_CACHE_HOME/libclouds, else
  /// $HOME/.cache/libclouds.
  std::filesystem::path directory;
};

/// Load the scene's textures; a texture with no path is the built-in default, baked once
/// per process and kept for its life. Both defaults and file textures come from the
/// persistent cache when it holds them (`cache`). Throws clouds::Error naming the file or
/// the scene key on bad input (never for the cache). The set is immutable: the kernels'
/// copies of it are made here and kept with it, so a render of it copies nothing (a copy of
/// the set may be changed; it is then laid out per render).
std::shared_ptr<const TextureSet> loadTextures(const Scene& scene, const ProgressFn& progress = {},
                                               const TextureCacheOptions& cache = {});

/// Build the GPU mip chain of a cubic power-of-two volume from channel `channel`:
/// each level is the 2x2x2 box average, (sum of 8 bytes + 4) / 8.
std::vector<Volume8> buildMipChain(const Volume8& v, int channel = 0, const std::string& what = "volume");

}  // namespace clouds
