// Fuzz target: entries of the persistent texture cache (io::readCacheEntry), which a farm's
// processes share and any of them may have left cut short or damaged.
//
// Beyond "no crash": a hit holds grids of exactly their shapes' bytes, and the entry written
// again from them (writeCacheEntry) is the input byte for byte (the layout has one encoding);
// anything else is rejected, never thrown.
#include <cstdint>
#include <vector>

#include "fuzz_util.h"
#include "io/cache_file.h"

using namespace clouds;
using clouds::fuzz::require;

/// The key of the seed entries (tests/fuzz/make_seeds.cpp).
constexpr std::string_view kKey = "fuzz key";

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = clouds::fuzz::writeScratch("entry.tex", data, size);
  const io::CacheEntry entry = io::readCacheEntry(path, kKey);
  require(entry.status != io::CacheRead::Absent, "a file is there");
  if (entry.status != io::CacheRead::Hit) {
    require(entry.grids.empty(), "a rejected entry has no grids");
    return 0;
  }
  std::vector<io::CacheGridIn> grids;
  for (const io::CacheGrid& g : entry.grids) {
    require(g.bytes.size() == g.shape.bytes(), "a grid has its shape's bytes");
    grids.push_back({g.shape, g.bytes.data()});
  }
  const auto again = clouds::fuzz::scratchDir() / "again.tex";
  require(io::writeCacheEntry(again, kKey, grids), "a hit's grids can be written");
  require(clouds::fuzz::readScratch(again) == std::vector<uint8_t>(data, data + size),
          "written again, the entry is the input byte for byte");
  return 0;
}
