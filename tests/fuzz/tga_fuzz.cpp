// Fuzz target: TGA images and TGA-slice volumes (io::decodeTga, the Unity loader's quirk
// decodeTgaAsUnityLoader, and readVolume8 over a file of the input).
//
// Beyond "no crash":
//  - a decoded image has the width, height and channels its header claims;
//  - re-encoded (encodeTga) and decoded again it has the same texels;
//  - a header of N*N x N pixels reads as an N^3 volume whose texel (x, y, z) is pixel
//    (z*N + x, y) of the image, with either loader.
#include <cstdint>
#include <vector>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "fuzz_util.h"
#include "io/io_util.h"
#include "io/tga.h"

namespace {

using namespace clouds;
using clouds::fuzz::require;

// (x, y, z) of the volume is (z*n + x, y) of the slice image, every channel.
void requireSlices(const Volume8& v, const Image8& img, const char* what) {
  const int n = img.height;
  require(v.width == n && v.height == n && v.depth == n && v.channels == img.channels, what);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (int c = 0; c < v.channels; ++c) require(v.at(x, y, z, c) == img.at(z * n + x, y, c), what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  const int width = size >= 18 ? io::le16(&data[12]) : 0, height = size >= 18 ? io::le16(&data[14]) : 0;
  const int bpp = size >= 18 ? data[16] / 8 : 0;
  const bool exrMagic = size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
  const bool slices = height > 0 && int64_t(width) == int64_t(height) * height && !exrMagic;

  Image8 img;
  bool decoded = false;
  try {
    img = io::decodeTga(bytes, "fuzz.tga");
    decoded = true;
  } catch (const Error&) {
  }
  if (decoded) {
    require(img.width == width && img.height == height && img.channels == bpp, "the size the header claims");
    require(img.texels.size() == size_t(width) * height * bpp, "width x height x channels texels");
    const Image8 again = io::decodeTga(io::encodeTga(img, "again.tga"), "again.tga");
    require(again.width == img.width && again.height == img.height && again.channels == img.channels &&
                again.texels == img.texels,
            "encodeTga then decodeTga gives the same image");
  }

  Image8 unity;
  bool unityDecoded = false;
  try {
    unity = io::decodeTgaAsUnityLoader(bytes, "fuzz.tga");
    unityDecoded = true;
  } catch (const Error&) {
  }
  if (unityDecoded)
    require(unity.width == width && unity.height == height && unity.channels == bpp,
            "the Unity loader's image has the size the header claims");

  // the volume readers, through a file as a scene names one
  if (!slices) return 0;
  const auto path = clouds::fuzz::writeScratch("volume.tga", data, size);
  try {
    const Volume8 v = readVolume8(path);
    require(decoded, "readVolume8 reads only what decodeTga reads");
    requireSlices(v, img, "readVolume8's volume is the slice image");
  } catch (const Error&) {
    require(!decoded, "readVolume8 reads the N*N x N images decodeTga reads");
  }
  try {
    const Volume8 v = readVolume8(path, {.unityLoaderShift = true});
    require(unityDecoded, "readVolume8 with the Unity shift reads only what that loader reads");
    requireSlices(v, unity, "the Unity loader's volume is its slice image");
  } catch (const Error&) {
    require(!unityDecoded, "readVolume8 with the Unity shift reads the N*N x N images that loader reads");
  }
  return 0;
}
