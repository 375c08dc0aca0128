// Fuzz target: terrain heightmaps (makeHeightfield over readImageF: TGA, EXR, and PNG and
// JPEG through the OpenImageIO plugin), the file named by its first bytes (fuzz_util.h).
//
// Beyond "no crash": a heightfield has a vertex per pixel of the image readImageF gives
// (makeHeightfield reads exactly what readImageF reads, or refuses it), every height is
// finite and within [minY, maxY], and each is position.y + value * height_scale_m.
#include <cmath>
#include <cstdint>
#include <string>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "fuzz_util.h"
#include "oiio_target.h"
#include "terrain/heightfield.h"

using namespace clouds;
using clouds::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = clouds::fuzz::writeScratch(clouds::fuzz::nameByMagic("heightmap", data, size), data, size);
  TerrainParams params;
  params.heightmap = path.string();
  Heightfield hf;
  try {
    hf = makeHeightfield(params, {});
  } catch (const Error&) {
    return 0;  // (readImageF may read what makeHeightfield refuses: a 1-pixel row, NaN heights)
  }
  ImageF image;
  try {
    image = readImageF(path);
  } catch (const Error& e) {
    require(false, std::string("makeHeightfield reads only what readImageF reads: ") + e.what());
  }
  require(hf.nx == image.width && hf.nz == image.height, "a vertex per pixel");
  require(hf.y.size() == size_t(hf.nx) * hf.nz, "nx x nz heights");
  require(std::isfinite(hf.minY) && std::isfinite(hf.maxY) && hf.minY <= hf.maxY, "finite bounds");
  for (int j = 0; j < hf.nz; ++j)
    for (int i = 0; i < hf.nx; ++i) {
      const float y = hf.at(i, j);
      require(std::isfinite(y) && y >= hf.minY && y <= hf.maxY, "every height finite, within the bounds");
      require(y == params.position[1] + image.at(i, j, 0) * params.height_scale_m, "the height of the pixel's value");
    }
  return 0;
}
