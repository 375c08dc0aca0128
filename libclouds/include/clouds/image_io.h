// libclouds: reading and writing textures, volumes and plates.
//
// Every reader throws clouds::Error naming the file on a missing, truncated or corrupt
// file; every writer writes to a temporary file beside the target and renames it, so a
// failure never leaves a half-written output.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "clouds/image.h"

namespace clouds {

/// Free-form string metadata stored in file headers (EXR attributes, PNG text).
using Metadata = std::map<std::string, std::string>;

/// Read any 2D image OpenImageIO reads (PNG, JPG, TGA, EXR, ...) as 8-bit, row 0 = bottom.
/// Float images are quantised to nearest. All channels of the file are kept.
Image8 readImage8(const std::filesystem::path& path);
/// Read any 2D image as float, row 0 = bottom (8-bit files give byte/255).
ImageF readImageF(const std::filesystem::path& path);
/// The string metadata of an image file: EXR string attributes, PNG text, ...; none for TGA.
Metadata readImageMetadata(const std::filesystem::path& path);

struct VolumeReadOptions {
  /// Reproduce the original Unity loader's bug (ID field not skipped: texels shifted by
  /// id-length bytes / 4 along x, SHADER.md §2), byte for byte what that loader (TGALoader.cs)
  /// put in the texture, channels included. TGA only. Off: read correctly.
  bool unityLoaderShift = false;
};
/// Read a cubic volume: the original's TGA-slice layout (N slices side by side, N*N x N)
/// or an EXR volume written by writeVolumeExr. Returns 8-bit texels (EXR quantised with
/// quantizeFloor); one channel per colour channel of the file (TGA: r,g,b,a order).
Volume8 readVolume8(const std::filesystem::path& path, const VolumeReadOptions& opt = {});
/// Read an EXR volume written by writeVolumeExr exactly (float). `metadata` receives every
/// string attribute: the writer's metadata plus the libclouds:* layout keys (kind, depth, ...).
VolumeF readVolumeExr(const std::filesystem::path& path, Metadata* metadata = nullptr);

/// Write the original's TGA-slice layout (uncompressed 32-bit BGRA, slices side by side,
/// bottom row first). 1-channel volumes are replicated into r, g, b with alpha 255 (3: alpha
/// 255; 2: grey, grey, grey, alpha). No image-ID field (so the original's loader would read it
/// unshifted, yet byte-reversed: see volume_io.cpp); cubic volumes with N <= 255 only.
void writeVolumeTga(const std::filesystem::path& path, const Volume8& v);
/// Write a float volume losslessly (32-bit float EXR, slices as an atlas that viewers show as
/// a contact sheet; layout in src/io/volume_io.cpp), with metadata.
void writeVolumeExr(const std::filesystem::path& path, const VolumeF& v, const Metadata& metadata = {});
/// Write a float 2D image losslessly (32-bit float EXR) with metadata.
void writeImageExr(const std::filesystem::path& path, const ImageF& img, const Metadata& metadata = {});
/// Write an 8-bit image as PNG (row 0 = bottom is written as the bottom row), each metadata
/// entry as a text chunk. libclouds encodes PNG itself: writing needs no OpenImageIO.
void writePng(const std::filesystem::path& path, const Image8& img, const Metadata& metadata = {});
/// Throws clouds::Error if the formats read through OpenImageIO (PNG, JPEG, ... input)
/// cannot be used: libclouds loads OpenImageIO as a plugin on first use. A tool that will
/// read such an image after long work calls this first, so that a missing plugin fails
/// before the work (it checks the plugin's file; it does not load it).
void requirePngSupport();
/// Write an 8-bit image as uncompressed TGA (bottom row first; 2 channels become grey,grey,grey,alpha).
void writeTga(const std::filesystem::path& path, const Image8& img);

/// How an EXR file's pixel blocks are compressed (OpenEXR's methods of the same names).
/// None, Rle, Zips (zlib per line), Zip (zlib per 16 lines) and Piz (wavelet + Huffman) are
/// lossless. B44 is lossy on HALF channels (FLOAT and UINT ones it stores uncompressed);
/// Dwaa is lossy (DCT) on the colour and luminance channels R, G, B and Y of every layer,
/// HALF and FLOAT alike (a FLOAT one is rounded to half first), and lossless on the others.
enum class ExrCompression { None, Rle, Zips, Zip, Piz, B44, Dwaa };
/// "none", "rle", "zips", "zip", "piz", "b44", "dwaa".
const char* exrCompressionName(ExrCompression compression);
/// Parse a compression name; throws clouds::Error naming the valid ones on any other.
ExrCompression parseExrCompression(const std::string& name);
/// Whether every channel reads back with the bits it was written with.
bool exrCompressionIsLossless(ExrCompression compression);

/// How a layer's channels are stored. The pixels are floats in memory either way: Half
/// rounds them to the nearest binary16, Uint to the nearest whole number clamped to
/// [0, 2^32 - 1] (ties to even both; NaN: 0).
enum class ExrPixelType { Float, Half, Uint };

/// One named layer of a multi-layer EXR plate: channels interleaved, row 0 = TOP row.
struct ExrLayer {
  std::string name;                   ///< "" for the main RGBA layer
  std::vector<std::string> channels;  ///< e.g. {"R","G","B","A"} or {"Z"}
  std::vector<float> pixels;          ///< width*height*channels.size()
  ExrPixelType type = ExrPixelType::Float;  ///< as stored in the file
};

/// How writeLayeredExr encodes a file; the pixels do not depend on `threads`.
struct ExrWriteOptions {
  ExrCompression compression = ExrCompression::Zip;
  /// Threads that compress the file's line blocks (OpenEXR's process-wide pool, which a
  /// write grows to this and never shrinks); 0: one per core.
  int threads = 0;
  /// A part of a larger frame: the pixels are the data window [originX, originX + width) x
  /// [originY, originY + height) of a displayWidth x displayHeight display window (row 0 =
  /// top). displayWidth 0: the whole frame, data window = display window.
  int originX = 0, originY = 0;
  int displayWidth = 0, displayHeight = 0;
  /// The header's `envmap` attribute (OpenEXR's Envmap): -1 none, 0 latitude-longitude, 1 cube.
  int envmap = -1;
};

/// writeVolumeExr with a compression and thread count of its own.
void writeVolumeExr(const std::filesystem::path& path, const VolumeF& v, const Metadata& metadata,
                    const ExrWriteOptions& options);

/// Where an EXR's pixels lie in its frame (its data window in its display window).
struct ExrWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;  ///< the data window
  int displayWidth = 0, displayHeight = 0;    ///< the display window, from (0, 0)
};
/// The windows of an EXR (header only). Throws clouds::Error naming the file.
ExrWindow readExrWindow(const std::filesystem::path& path);
/// Every layer of an EXR (channels grouped by the name before their last '.'; "" the main
/// one), each as readExrLayer gives it, in name order; `window` and `metadata` if asked.
std::vector<ExrLayer> readExrLayers(const std::filesystem::path& path, ExrWindow* window = nullptr,
                                    Metadata* metadata = nullptr);

/// Write a multi-layer scanline EXR (each layer in its type; ZIP unless `options` say
/// otherwise), layer.channel naming, with metadata.
void writeLayeredExr(const std::filesystem::path& path, int width, int height,
                     const std::vector<ExrLayer>& layers, const Metadata& metadata = {},
                     const ExrWriteOptions& options = {});
/// Read one layer of a multi-layer EXR ("" = the R,G,B,A layer); row 0 = TOP row. Channels
/// come back in the order R, G, B, Y, A, then the others by name (EXR keeps no order), as
/// floats whatever their type in the file; `type` is that type (Float where they differ).
ExrLayer readExrLayer(const std::filesystem::path& path, const std::string& layer,
                      int* width, int* height, Metadata* metadata = nullptr);

/// PNG contact sheet of a volume: for each channel, a row of `slices` evenly spaced z-slices
/// (z = floor(i*depth/slices)), grey round(255*saturate(v)), 2-pixel gaps between tiles.
void writeVolumeContactSheet(const std::filesystem::path& path, const VolumeF& v, int slices = 8);

}  // namespace clouds
