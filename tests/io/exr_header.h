// The header of an EXR file as OpenEXR itself reads it: each channel's stored type and the
// compression, independent of libclouds' reader.
#pragma once
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <filesystem>
#include <map>
#include <string>

#include "clouds/image_io.h"

namespace clouds::testing {

/// OpenEXR's value of a libclouds compression (written out here, not taken from libclouds).
inline Imf::Compression imfCompressionOf(ExrCompression c) {
  switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Rle: return Imf::RLE_COMPRESSION;
    case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::B44: return Imf::B44_COMPRESSION;
    case ExrCompression::Dwaa: return Imf::DWAA_COMPRESSION;
  }
  return Imf::NUM_COMPRESSION_METHODS;
}

struct ExrHeader {
  std::map<std::string, Imf::PixelType> channels;  ///< full channel name -> stored type
  Imf::Compression compression = Imf::NO_COMPRESSION;
  std::map<std::string, double> numbers;  ///< every DOUBLE attribute
};

inline ExrHeader readExrHeader(const std::filesystem::path& p) {
  Imf::InputFile file(p.c_str());
  ExrHeader h;
  h.compression = file.header().compression();
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
    h.channels[it.name()] = it.channel().type;
  for (auto it = file.header().begin(); it != file.header().end(); ++it)
    if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute())) h.numbers[it.name()] = d->value();
  return h;
}

}  // namespace clouds::testing
