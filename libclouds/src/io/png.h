// PNG, the 8-bit previews, baked 2D textures and heat maps libclouds writes: our own encoder
// (zlib for the deflate stream), so that writing a PNG does not load OpenImageIO, whose
// Debian build brings ~260 libraries and ~80 MiB of resident memory into the process.
// Reading PNG (any colour type, bit depth, interlace) stays with OpenImageIO.
//
// Format: PNG (Third Edition, W3C), chunks IHDR, iTXt (one per metadata entry: UTF-8 text,
// uncompressed), IDAT, IEND; 8 bits per sample, no interlace, each row filtered with the
// filter of least absolute sum (libpng's heuristic), deflated at zlib's default level.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "clouds/image.h"
#include "clouds/image_io.h"

namespace clouds::io {

/// The PNG file of img (row 0 = bottom is stored as the bottom row): grey, grey + alpha, RGB
/// or RGBA for 1 to 4 channels, alpha stored as given. Each metadata entry becomes an iTXt
/// chunk; a key that is not a PNG keyword (1 to 79 printable Latin-1 characters, no leading,
/// trailing or double spaces) is an Error naming `path`.
std::vector<uint8_t> encodePng(const Image8& img, const Metadata& metadata, const std::filesystem::path& path);

}  // namespace clouds::io
