// The kernels' layout of a texture set, made once when loadTextures makes the set.
//
// Every render used to copy its texture set into the kernels' layouts (padded 2D textures,
// the volumes' rows of y-neighbour pairs: about 8 MiB of fresh pages) and scan the weather
// map for the coarse coverage grid: 1.7 ms on two threads, and at 16 threads 0.5-1.3 ms of
// serial-ish set-up in a 33 ms plate. A set from loadTextures is immutable (it is handed out
// as shared_ptr<const TextureSet>), so its layouts are made there, kept beside it and found
// by its address; any other set (one a caller built or copied, which may change between
// renders) is laid out per render as before. The bits are the same either way.
#pragma once
#include <memory>
#include <vector>

#include "clouds/textures.h"
#include "kernel/types.h"
#include "render/texture_views.h"

namespace clouds {

struct PreparedTextures {
  PaddedTextures storage;
  kernel::ShaderTextures views;       ///< makeShaderTextures(set), pointing into storage
  std::vector<uint8_t> coverageCells;
  kernel::CoverageGridView coverageMax;  ///< buildCoverageGrid(set.weather, kCoverageGridShift)
};

/// The coverage grid's cells are 2^3 = 8 texels of the weather map on a side.
inline constexpr int kCoverageGridShift = 3;

/// `set` with its layouts made now (in the caller's TBB arena) and kept for its lifetime.
/// Throws Error where makeShaderTextures does.
std::shared_ptr<const TextureSet> withPreparedTextures(TextureSet&& set);

/// The layouts kept for t, if t is a set that withPreparedTextures returned; else null.
const PreparedTextures* preparedTextures(const TextureSet& t);

/// How many sets have their layouts kept now (for tests: a freed set must leave).
size_t preparedTextureSets();

}  // namespace clouds
