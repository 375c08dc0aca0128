// Fuzz target: EXR volumes (readVolumeExr, and readVolume8 that quantises them).
//
// Beyond "no crash": a volume has the width, height, depth and channels its libclouds:*
// attributes claim, and readVolume8 gives the same volume quantised (quantizeFloor).
#include <cstdint>
#include <string>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "fuzz_util.h"

using namespace clouds;
using clouds::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = clouds::fuzz::writeScratch("volume.exr", data, size);
  VolumeF v;
  Metadata md;
  try {
    v = readVolumeExr(path, &md);
  } catch (const Error&) {
    return 0;
  }
  auto claims = [&](const char* key, int value) { return std::stoi(md.at(std::string("libclouds:") + key)) == value; };
  require(claims("width", v.width) && claims("height", v.height) && claims("depth", v.depth) &&
              claims("channels", v.channels),
          "the volume has the size its attributes claim");
  require(v.texels.size() == size_t(v.width) * v.height * v.depth * v.channels, "w x h x d x channels texels");
  const Volume8 q = readVolume8(path);
  require(q.width == v.width && q.height == v.height && q.depth == v.depth && q.channels == v.channels &&
              q.texels == quantizeFloor(v).texels,
          "readVolume8 reads the volume quantised");
  return 0;
}
