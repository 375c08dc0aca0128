// libclouds_oiio.so: reading the image formats libclouds does not decode itself (PNG, JPEG,
// ...), through OpenImageIO. Loaded by libclouds on first use (src/io/oiio_plugin.h says why).
#include <OpenImageIO/imageio.h>

#include <memory>
#include <string>
#include <vector>

#include "clouds/error.h"
#include "io/exr.h"
#include "io/io_util.h"
#include "io/oiio_plugin.h"

namespace clouds::io {

namespace {

namespace fs = std::filesystem;

// Opens with the alpha left as stored: by default OpenImageIO premultiplies RGB by A on
// reading a PNG, which would change the colour channels of the RGBA textures.
std::unique_ptr<OIIO::ImageInput> open(const fs::path& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) fail("cannot read image", path, OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.depth > 1) fail("cannot read image", path, "is a 3D image");
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) fail("cannot read image", path, "empty image");
  checkDecodedSize("cannot read image", path, double(spec.width) * spec.height * spec.nchannels,
                   "image " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                       std::to_string(spec.nchannels));
  return in;
}

// Reads the first subimage as `type`; a decoder that reported any error (libjpeg only
// warns about a file cut short and fills the rest grey) makes it fail.
template <class T>
Image2D<T> readAs(OIIO::ImageInput& in, const fs::path& path, OIIO::TypeDesc type) {
  const OIIO::ImageSpec spec = in.spec();
  Image2D<T> img(spec.width, spec.height, spec.nchannels);
  const bool ok = in.read_image(0, 0, 0, spec.nchannels, type, img.texels.data());
  if (!ok || in.has_error()) {
    std::string why = in.geterror();
    fail("cannot read image", path, why.empty() ? "decoding failed" : why);
  }
  in.close();
  flipRows(img);  // OpenImageIO lists the top row first
  return img;
}

bool isFloatFormat(OIIO::TypeDesc t) { return t.basetype == OIIO::TypeDesc::HALF || t.is_floating_point(); }

Image8 readImage8(const fs::path& path) {
  auto in = open(path);
  if (isFloatFormat(in->spec().format)) return quantizeNearest(readAs<float>(*in, path, OIIO::TypeDesc::FLOAT));
  return readAs<uint8_t>(*in, path, OIIO::TypeDesc::UINT8);
}

ImageF readImageF(const fs::path& path) {
  auto in = open(path);
  if (in->spec().format != OIIO::TypeDesc::UINT8) return readAs<float>(*in, path, OIIO::TypeDesc::FLOAT);
  // 8-bit files: byte/255 computed here, exactly (a reader's own conversion may multiply
  // by a rounded 1/255)
  Image8 b = readAs<uint8_t>(*in, path, OIIO::TypeDesc::UINT8);
  ImageF img(b.width, b.height, b.channels);
  for (size_t i = 0; i < b.texels.size(); ++i) img.texels[i] = float(b.texels[i]) / 255.f;
  return img;
}

Metadata readMetadata(const fs::path& path) {
  auto in = open(path);
  Metadata md;
  for (const OIIO::ParamValue& p : in->spec().extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING) md[p.name().string()] = p.get_string();
  return md;
}

}  // namespace

}  // namespace clouds::io

extern "C" __attribute__((visibility("default"))) const clouds::io::OiioPlugin* clouds_oiio_plugin() {
  static const clouds::io::OiioPlugin plugin{clouds::io::OiioPlugin::kVersion, clouds::io::readImage8,
                                             clouds::io::readImageF, clouds::io::readMetadata};
  return &plugin;
}
