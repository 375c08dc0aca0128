// 8-bit 2D image writers: PNG and TGA with our own encoders.
#include "clouds/error.h"
#include "clouds/image_io.h"
#include "io/atomic_write.h"
#include "io/io_util.h"
#include "io/oiio_plugin.h"
#include "io/png.h"
#include "io/tga.h"

namespace clouds {

namespace fs = std::filesystem;

void writePng(const fs::path& path, const Image8& img, const Metadata& metadata) {
  if (img.empty()) io::fail("cannot write PNG", path, "empty image");
  if (img.channels < 1 || img.channels > 4)
    io::fail("cannot write PNG", path, std::to_string(img.channels) + " channels (1 to 4 supported)");
  io::atomicWriteBytes(path, io::encodePng(img, metadata, path));
}

void requirePngSupport() { io::checkOiioPlugin(); }

void writeTga(const fs::path& path, const Image8& img) { io::atomicWriteBytes(path, io::encodeTga(img, path)); }

}  // namespace clouds
