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

/// How many texel values (width x height x channels, whatever their type) a reader allocates
/// for a file of `fileBytes` at most: kReadAllowanceValues + kValuesPerFileByte x fileBytes.
/// No format the readers take stores a value in less than 1/1032 of a byte (deflate's
/// most, 1032:1; TGA's RLE 1/102, EXR's half or float channels compress less), so a header
/// promising more texels than that is damaged or hostile: refused before it is allocated.
/// A read holds at most 8 bytes per value on top of the file (a float plane and an
/// interleaved copy), so it takes at most 128 MiB + 8800 x the file's size (docs/FUZZING.md).
inline constexpr double kValuesPerFileByte = 1100;
inline constexpr double kReadAllowanceValues = 16 << 20;
/// Throws "<action> '<path>': <what> is too large for the file's N bytes (damaged header)"
/// when `values` exceeds that bound for the file at `path` (size 0 if it has none).
void checkDecodedSize(std::string_view action, const std::filesystem::path& path, double values,
                      std::string_view what);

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
