// 2D image readers: TGA with our own decoder, EXR with OpenEXR, everything else through
// the OpenImageIO plugin. All of them return row 0 = the bottom row of the picture (image.h).
#include <utility>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "io/exr.h"
#include "io/io_util.h"
#include "io/oiio_plugin.h"
#include "io/tga.h"

namespace clouds {

namespace fs = std::filesystem;

namespace {

// (the EXR planes list the top row first)
ImageF readExrImage(const fs::path& path) {
  int w = 0, h = 0;
  ExrLayer main = readExrLayer(path, "", &w, &h);
  ImageF img(w, h, int(main.channels.size()));
  img.texels = std::move(main.pixels);
  io::flipRows(img);
  return img;
}

}  // namespace

Image8 readImage8(const fs::path& path) {
  switch (io::sniffFormat(path)) {
    case io::FileFormat::Tga: return io::decodeTga(io::readFileBytes(path), path);
    case io::FileFormat::Exr: return quantizeNearest(readExrImage(path));
    case io::FileFormat::Other: break;
  }
  return io::oiioPlugin().readImage8(path);
}

ImageF readImageF(const fs::path& path) {
  // 8-bit TGA: byte/255 computed here, exactly (as the plugin does for 8-bit files)
  auto fromBytes = [](const Image8& b) {
    ImageF img(b.width, b.height, b.channels);
    for (size_t i = 0; i < b.texels.size(); ++i) img.texels[i] = float(b.texels[i]) / 255.f;
    return img;
  };
  switch (io::sniffFormat(path)) {
    case io::FileFormat::Tga: return fromBytes(io::decodeTga(io::readFileBytes(path), path));
    case io::FileFormat::Exr: return readExrImage(path);
    case io::FileFormat::Other: break;
  }
  return io::oiioPlugin().readImageF(path);
}

Metadata readImageMetadata(const fs::path& path) {
  switch (io::sniffFormat(path)) {
    case io::FileFormat::Tga: (void)io::decodeTga(io::readFileBytes(path), path); return {};
    case io::FileFormat::Exr: return io::readExrMetadata(path);
    case io::FileFormat::Other: break;
  }
  return io::oiioPlugin().readMetadata(path);
}

}  // namespace clouds
