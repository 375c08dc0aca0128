// Volume files: the original's TGA-slice layout and lossless float EXR volumes.
//
// TGA-slice layout (the original's noise volumes, seed-assets/README.md): an N*N x N image,
// the N z-slices side by side, texel (x, y, z) at column z*N + x, row y, y = 0 the bottom
// row of the picture.
//
// EXR volume layout (ours): one 32-bit float scanline image holding the depth slices as
// tiles of an atlas, so that any EXR viewer shows the volume as a contact sheet:
//  - atlasColumns = the smallest power of two whose square is at least depth (32^3: 8x4
//    tiles, 128^3: 16x8), atlasRows = ceil(depth / atlasColumns);
//  - slice z is tile (z % atlasColumns, z / atlasColumns) counted from the top-left, in
//    reading order; within a tile y = 0 is the tile's bottom row, as in a TGA slice;
//  - tiles past the last slice are 0;
//  - channels named as imageChannelNames (Y / Y,A / R,G,B / R,G,B,A / ...);
//  - string attributes libclouds:kind = "volume", libclouds:width, :height, :depth,
//    :channels and :atlasColumns (decimal), which the reader relies on, beside the user's.
#include <algorithm>
#include <string>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "io/atomic_write.h"
#include "io/exr.h"
#include "io/io_util.h"
#include "io/tga.h"

namespace clouds {

namespace fs = std::filesystem;

namespace {

int atlasColumnsFor(int depth) {
  int cols = 1;
  while (cols * cols < depth) cols *= 2;
  return cols;
}

// The N*N x N slice image as a volume; N = the image height.
Volume8 volumeFromSlices(const Image8& img, const fs::path& path) {
  const int n = img.height;
  if (int64_t(img.width) != int64_t(n) * n)
    io::fail("cannot read volume", path,
             "a TGA-slice volume is N*N x N pixels (N slices of N x N side by side); this image is " +
                 std::to_string(img.width) + "x" + std::to_string(img.height));
  Volume8 v(n, n, n, img.channels);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      std::copy_n(&img.at(z * n, y), size_t(n) * img.channels, &v.at(0, y, z));
  return v;
}

int intAttribute(const Metadata& md, const std::string& key, const fs::path& path) {
  const auto it = md.find(key);
  if (it == md.end()) io::fail("cannot read EXR volume", path, "attribute '" + key + "' missing");
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || value <= 0)
    io::fail("cannot read EXR volume", path, "attribute '" + key + "' = '" + it->second + "' is not a positive integer");
  return value;
}

}  // namespace

Volume8 readVolume8(const fs::path& path, const VolumeReadOptions& opt) {
  const io::FileFormat format = io::sniffFormat(path);
  if (opt.unityLoaderShift) {
    if (format != io::FileFormat::Tga)
      io::fail("cannot read volume", path, "unityLoaderShift reproduces the original's TGA loader; not a TGA file");
    return volumeFromSlices(io::decodeTgaAsUnityLoader(io::readFileBytes(path), path), path);
  }
  if (format == io::FileFormat::Exr) return quantizeFloor(readVolumeExr(path));
  return volumeFromSlices(readImage8(path), path);
}

VolumeF readVolumeExr(const fs::path& path, Metadata* metadata) {
  int w = 0, h = 0, d = 0, nc = 0, cols = 0;
  std::vector<std::string> names;
  // The layout attributes are checked against the header before any pixel is read.
  auto checkLayout = [&](const io::ExrPlanes& exr) {
    const Metadata& md = exr.metadata;
    const auto kind = md.find("libclouds:kind");
    if (kind == md.end() || kind->second != "volume")
      io::fail("cannot read EXR volume", path, "not a libclouds volume (attribute libclouds:kind is not \"volume\")");
    w = intAttribute(md, "libclouds:width", path);
    h = intAttribute(md, "libclouds:height", path);
    d = intAttribute(md, "libclouds:depth", path);
    nc = intAttribute(md, "libclouds:channels", path);
    cols = intAttribute(md, "libclouds:atlasColumns", path);
    const int64_t rows = (int64_t(d) + cols - 1) / cols;
    if (int64_t(exr.width) != int64_t(cols) * w || int64_t(exr.height) != rows * h)
      io::fail("cannot read EXR volume", path,
               "image is " + std::to_string(exr.width) + "x" + std::to_string(exr.height) + ", the attributes say " +
                   std::to_string(int64_t(cols) * w) + "x" + std::to_string(rows * h));
    names = io::imageChannelNames(nc);
    for (const std::string& n : names)
      if (std::find(exr.names.begin(), exr.names.end(), n) == exr.names.end())
        io::fail("cannot read EXR volume", path, "channel '" + n + "' missing");
  };
  io::ExrPlanes exr =
      io::readExr(path, [](const std::string& n) { return n.find('.') == std::string::npos; }, checkLayout);
  VolumeF v(w, h, d, nc);
  for (int c = 0; c < nc; ++c) {
    const auto it = std::find(exr.names.begin(), exr.names.end(), names[c]);
    const std::vector<float>& plane = exr.planes[it - exr.names.begin()];
    for (int z = 0; z < d; ++z)
      for (int y = 0; y < h; ++y) {
        const size_t atlasRow = size_t(z / cols) * h + (h - 1 - y);
        const float* src = &plane[atlasRow * exr.width + size_t(z % cols) * w];
        for (int x = 0; x < w; ++x) v.at(x, y, z, c) = src[x];
      }
  }
  if (metadata) *metadata = std::move(exr.metadata);
  return v;
}

void writeVolumeTga(const fs::path& path, const Volume8& v) {
  if (v.empty() || v.width != v.height || v.depth != v.height)
    io::fail("cannot write TGA volume", path,
             "the TGA-slice layout holds cubic volumes, not " + std::to_string(v.width) + "x" +
                 std::to_string(v.height) + "x" + std::to_string(v.depth));
  if (v.channels < 1 || v.channels > 4)
    io::fail("cannot write TGA volume", path, std::to_string(v.channels) + " channels (1 to 4 supported)");
  const int n = v.width;
  Image8 img(n * n, n, 4);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const uint8_t* t = &v.at(x, y, z);
        uint8_t* p = &img.at(z * n + x, y);
        switch (v.channels) {
          case 1: p[0] = p[1] = p[2] = t[0]; p[3] = 255; break;
          case 2: p[0] = p[1] = p[2] = t[0]; p[3] = t[1]; break;
          case 3: std::copy_n(t, 3, p); p[3] = 255; break;
          default: std::copy_n(t, 4, p); break;
        }
      }
  // encodeTga writes what the original's files are minus their image-ID field: 18-byte
  // header, 32-bit BGRA, bottom row first. The ID length is 0 so that every reader that
  // honours the header reads it exactly. The original's own loader (TGALoader.cs) then reads
  // texels unshifted, but it reverses each 4-byte texel (Color32(b3, b2, b1, b0)), which
  // yields r, g, b = R, G, B only with its files' 21-byte ID field (21 = 5*4 + 1): on our
  // files it would see r = alpha. Files for the Unity build need that ID quirk, not ours.
  io::atomicWriteBytes(path, io::encodeTga(img, path));
}

void writeVolumeExr(const fs::path& path, const VolumeF& v, const Metadata& metadata) {
  writeVolumeExr(path, v, metadata, ExrWriteOptions{});
}

void writeVolumeExr(const fs::path& path, const VolumeF& v, const Metadata& metadata, const ExrWriteOptions& options) {
  if (v.empty() || v.channels < 1)
    io::fail("cannot write EXR volume", path,
             "empty volume " + std::to_string(v.width) + "x" + std::to_string(v.height) + "x" + std::to_string(v.depth));
  const int cols = atlasColumnsFor(v.depth), rows = (v.depth + cols - 1) / cols;
  const int aw = cols * v.width, ah = rows * v.height, nc = v.channels;
  std::vector<float> atlas(size_t(aw) * ah * nc, 0.f);
  for (int z = 0; z < v.depth; ++z)
    for (int y = 0; y < v.height; ++y) {
      const size_t atlasRow = size_t(z / cols) * v.height + (v.height - 1 - y);
      std::copy_n(&v.at(0, y, z), size_t(v.width) * nc, &atlas[(atlasRow * aw + size_t(z % cols) * v.width) * nc]);
    }
  const std::vector<std::string> names = io::imageChannelNames(nc);
  std::vector<io::ExrSlice> slices;
  for (int c = 0; c < nc; ++c)
    slices.push_back({names[c], atlas.data() + c, sizeof(float) * nc, sizeof(float) * nc * aw});
  const Metadata own = {{"libclouds:kind", "volume"},
                        {"libclouds:width", std::to_string(v.width)},
                        {"libclouds:height", std::to_string(v.height)},
                        {"libclouds:depth", std::to_string(v.depth)},
                        {"libclouds:channels", std::to_string(nc)},
                        {"libclouds:atlasColumns", std::to_string(cols)}};
  io::writeExr(path, aw, ah, slices, metadata, own, options);
}

}  // namespace clouds
