// File I/O stubs for scaling_probe: the probe renders built-in textures only, so every
// file entry point reports that this build has no file I/O.
#include "clouds/error.h"
#include "clouds/image_io.h"

namespace clouds {
namespace {
[[noreturn]] void noIo(const std::filesystem::path& p) {
  throw Error("scaling_probe has no file I/O ('" + p.string() + "')");
}
}  // namespace
Image8 readImage8(const std::filesystem::path& p) { noIo(p); }
ImageF readImageF(const std::filesystem::path& p) { noIo(p); }
Volume8 readVolume8(const std::filesystem::path& p, const VolumeReadOptions&) { noIo(p); }
void writeLayeredExr(const std::filesystem::path& p, int, int, const std::vector<ExrLayer>&, const Metadata&,
                     const ExrWriteOptions&) {
  noIo(p);
}
void writeImageExr(const std::filesystem::path& p, const ImageF&, const Metadata&) { noIo(p); }
void writePng(const std::filesystem::path& p, const Image8&, const Metadata&) { noIo(p); }
}  // namespace clouds
