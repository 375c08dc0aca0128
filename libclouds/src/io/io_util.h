// Shared helpers of the file readers and writers: error messages that name the file,
// whole-file reads and format sniffing.
#pragma once
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "clouds/image.h"

namespace clouds::io {

/// Throws clouds::Error "<action> '<path>': <detail>", e.g. "cannot read TGA 'a.tga': truncated".
[[noreturn]] void fail(std::string_view action, const std::filesystem::path& path, std::string_view detail);

/// The whole file as bytes; a missing or unreadable file throws "cannot open '<path>': <errno text>".
std::vector<uint8_t> readFileBytes(const std::filesystem::path& path);

/// The file's first `n` bytes (fewer if it is shorter); throws like readFileBytes.
std::vector<uint8_t> readFileHead(const std::filesystem::path& path, size_t n);

/// Container formats the readers tell apart.
enum class FileFormat { Tga, Exr, Other };
/// Picks the decoder: EXR by its magic number, TGA (which has none) by the extension
/// .tga/.bytes (the original's volumes are TGA files renamed .bytes for Unity) or, for an
/// unknown extension without a known magic number, by a plausible TGA header.
FileFormat sniffFormat(const std::filesystem::path& path);

/// Lower-case extension with its dot (".png"), "" if none.
std::string lowerExtension(const std::filesystem::path& path);

/// Reverses the row order of an interleaved image in place (readers whose files list the
/// top row first: OpenImageIO, the EXR planes; image.h's row 0 is the bottom).
template <class T>
void flipRows(Image2D<T>& img) {
  const size_t row = size_t(img.width) * img.channels;
  for (int y = 0; y < img.height / 2; ++y)
    std::swap_ranges(img.texels.begin() + y * row, img.texels.begin() + (y + 1) * row,
                     img.texels.begin() + (img.height - 1 - y) * row);
}

/// Little-endian integers from a byte buffer (TGA and EXR are little-endian).
inline uint16_t le16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }

}  // namespace clouds::io
