// OpenEXR files of libclouds (exr.h): float images, layered plates (float, half and uint
// channels, any of OpenEXR's lossless compressions or the lossy B44 and DWAA) and their metadata.
#include "io/exr.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfEnvmapAttribute.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cerrno>
#include <mutex>
#include <set>
#include <thread>

#include "clouds/error.h"
#include "io/atomic_write.h"
#include "io/exr_header.h"
#include "io/io_util.h"

namespace clouds::io {

namespace fs = std::filesystem;

// ---- channel naming ----

std::vector<std::string> imageChannelNames(int channels) {
  switch (channels) {
    case 1: return {"Y"};
    case 2: return {"Y", "A"};
    case 3: return {"R", "G", "B"};
    default: break;
  }
  std::vector<std::string> names{"R", "G", "B", "A"};
  const int digits = int(std::to_string(channels - 1).size());
  for (int c = 4; c < channels; ++c) {
    const std::string number = std::to_string(c);
    std::string name = "C";
    name.append(size_t(std::max(0, std::max(2, digits) - int(number.size()))), '0');
    name.append(number);
    names.push_back(name);
  }
  return names;
}

bool channelNameLess(const std::string& a, const std::string& b) {
  static const std::string kFirst[] = {"R", "G", "B", "Y", "A"};
  auto rank = [](const std::string& n) {
    for (int i = 0; i < 5; ++i)
      if (n == kFirst[i]) return i;
    return 5;
  };
  const int ra = rank(a), rb = rank(b);
  return ra != rb ? ra < rb : a < b;
}

// ---- writing ----

namespace {

// Attributes a scanline file's header defines or a multi-part reader interprets: a string
// of the same name would break the file.
bool reservedAttribute(const Imf::Header& header, const std::string& key) {
  static const std::set<std::string> kMultiPart = {"name", "type", "version", "chunkCount", "tiles"};
  return key.empty() || kMultiPart.count(key) || header.find(key) != header.end();
}

/// The `numThreads` of an OutputFile that compresses on `threads` threads (0: one per core).
/// OpenEXR compresses a file's 16-line blocks as tasks on one process-wide pool, and keeps
/// 2 * numThreads blocks in flight. The pool only ever grows here: shrinking it drops the
/// tasks queued on it (IlmThread's finish() clears its queue), which would hang a write in
/// flight on another thread. So a write that should use fewer threads than the pool has
/// keeps fewer blocks in flight instead (half its thread count: at most that many compress
/// at once; 0, one block at a time, for one thread).
int exrFileThreads(int threads) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const int want = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  if (Imf::globalThreadCount() < want) Imf::setGlobalThreadCount(want);
  return Imf::globalThreadCount() == want ? want : want / 2;
}

Imf::Compression imfCompression(ExrCompression c) {
  switch (c) {
    case ExrCompression::None: return Imf::NO_COMPRESSION;
    case ExrCompression::Rle: return Imf::RLE_COMPRESSION;
    case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::B44: return Imf::B44_COMPRESSION;
    case ExrCompression::Dwaa: return Imf::DWAA_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

Imf::PixelType imfType(ExrPixelType t) {
  switch (t) {
    case ExrPixelType::Float: return Imf::FLOAT;
    case ExrPixelType::Half: return Imf::HALF;
    case ExrPixelType::Uint: return Imf::UINT;
  }
  return Imf::FLOAT;
}

ExrPixelType pixelTypeOf(Imf::PixelType t) {
  return t == Imf::HALF ? ExrPixelType::Half : t == Imf::UINT ? ExrPixelType::Uint : ExrPixelType::Float;
}

}  // namespace

namespace {

Imf::Header exrHeader(const fs::path& target, int width, int height, const std::vector<ExrSlice>& slices,
                      const Metadata& metadata, const Metadata& own, const ExrWriteOptions& options,
                      const std::map<std::string, double>& numbers) {
  if (width <= 0 || height <= 0)
    fail("cannot write EXR", target, "image size " + std::to_string(width) + "x" + std::to_string(height));
  if (slices.empty()) fail("cannot write EXR", target, "no channels");
  if (options.threads < 0) fail("cannot write EXR", target, "thread count " + std::to_string(options.threads));
  // a part of a frame: its data window inside the frame's display window
  const int dispW = options.displayWidth > 0 ? options.displayWidth : width;
  const int dispH = options.displayWidth > 0 ? options.displayHeight : height;
  const int ox = options.displayWidth > 0 ? options.originX : 0, oy = options.displayWidth > 0 ? options.originY : 0;
  if (ox < 0 || oy < 0 || ox + width > dispW || oy + height > dispH)
    fail("cannot write EXR", target,
         "data window " + std::to_string(width) + "x" + std::to_string(height) + " at (" + std::to_string(ox) + ", " +
             std::to_string(oy) + ") is not inside the " + std::to_string(dispW) + "x" + std::to_string(dispH) +
             " display window");
  const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(dispW - 1, dispH - 1));
  const Imath::Box2i data(Imath::V2i(ox, oy), Imath::V2i(ox + width - 1, oy + height - 1));
  Imf::Header header(display, data);
  header.compression() = imfCompression(options.compression);
  for (const ExrSlice& s : slices) {
    if (s.name.empty() || header.channels().findChannel(s.name))
      fail("cannot write EXR", target, "empty or duplicate channel name '" + s.name + "'");
    header.channels().insert(s.name, Imf::Channel(imfType(s.type)));
  }
  const Imf::Header plain = header;  // before any metadata: what is reserved
  for (const Metadata* md : {&metadata, &own})  // (the writer's own keys win over the user's)
    for (const auto& [key, value] : *md) {
      if (reservedAttribute(plain, key))
        fail("cannot write EXR", target, "metadata key '" + key + "' is a reserved EXR attribute");
      header.insert(key, Imf::StringAttribute(value));
    }
  if (options.envmap == 0 || options.envmap == 1)
    header.insert("envmap", Imf::EnvmapAttribute(options.envmap == 0 ? Imf::ENVMAP_LATLONG : Imf::ENVMAP_CUBE));
  for (const auto& [key, value] : numbers) {
    if (reservedAttribute(plain, key) || header.find(key) != header.end())
      fail("cannot write EXR", target, "number key '" + key + "' is a reserved EXR attribute or metadata key");
    header.insert(key, Imf::DoubleAttribute(value));
  }
  return header;
}

/// The file offset of DOUBLE attribute `name`'s value in the header of the EXR at `path`,
/// found by walking the header's attributes as the file format lays them out (after the
/// magic number and version: name, type name, 32-bit size, value; an empty name ends it).
uint64_t doubleAttributeOffset(std::FILE* f, const std::string& name) {
  if (std::fseek(f, 8, SEEK_SET) != 0) throw Error("cannot seek in the header");
  auto readString = [&] {
    std::string s;
    for (int c; (c = std::fgetc(f)) != 0;) {
      if (c == EOF || s.size() > 1024) throw Error("header ends inside an attribute name");
      s.push_back(char(c));
    }
    return s;
  };
  while (true) {
    const std::string attr = readString();
    if (attr.empty()) throw Error("no attribute '" + name + "' in the header");
    const std::string type = readString();
    unsigned char b[4];
    if (std::fread(b, 1, 4, f) != 4) throw Error("header ends inside attribute '" + attr + "'");
    const uint32_t size = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    if (attr == name) {
      if (type != "double" || size != 8) throw Error("attribute '" + name + "' is not a double");
      return uint64_t(std::ftell(f));
    }
    if (std::fseek(f, long(size), SEEK_CUR) != 0) throw Error("cannot seek in the header");
  }
}

}  // namespace

struct ExrWriter::State {
  AtomicFile file;
  Imf::Header header;
  int fileThreads = 0;
  std::unique_ptr<Imf::OutputFile> out;
  std::map<std::string, double> numbers;
  State(const fs::path& target, Imf::Header h, int threads) : file(target), header(std::move(h)), fileThreads(threads) {}
};

ExrWriter::ExrWriter(const fs::path& target, int width, int height, const std::vector<ExrSlice>& slices,
                     const Metadata& metadata, const Metadata& own, const ExrWriteOptions& options,
                     const std::map<std::string, double>& numbers)
    : height_(height) {
  Imf::Header header = exrHeader(target, width, height, slices, metadata, own, options, numbers);
  state_ = std::make_unique<State>(target, std::move(header), exrFileThreads(options.threads));
  state_->numbers = numbers;
  try {
    // ZIP compression of a 1080p plate's layers takes longer than rendering it on one
    // thread; OpenEXR compresses its blocks in parallel on its pool (the bytes do not
    // depend on the thread count), and a run of many rows goes in one writePixels call so
    // that every block of it can be in flight.
    state_->out = std::make_unique<Imf::OutputFile>(state_->file.temporary().c_str(), state_->header, state_->fileThreads);
  } catch (const std::exception& e) {
    fail("cannot write", target, e.what());
  }
}

ExrWriter::~ExrWriter() = default;

void ExrWriter::setSlices(const std::vector<ExrSlice>& slices) {
  const Imath::Box2i data = state_->header.dataWindow();
  Imf::FrameBuffer frame;
  // (Slice::Make offsets the base so that the data window's first pixel is at s.base)
  for (const ExrSlice& s : slices)
    frame.insert(s.name, Imf::Slice::Make(imfType(s.type), s.base, data, s.xStride, s.yStride));
  state_->out->setFrameBuffer(frame);
}

void ExrWriter::writeRows(int rows) {
  if (rows <= 0) return;
  if (written_ + rows > height_)
    fail("cannot write", state_->file.target(), std::to_string(written_ + rows) + " rows of " + std::to_string(height_));
  try {
    state_->out->writePixels(rows);
  } catch (const std::exception& e) {
    fail("cannot write", state_->file.target(), e.what());
  }
  written_ += rows;
}

void ExrWriter::setNumber(const std::string& name, double value) {
  const auto it = state_->numbers.find(name);
  if (it == state_->numbers.end()) throw Error("EXR number '" + name + "' was not declared");
  it->second = value;
}

void ExrWriter::commit() {
  const fs::path& target = state_->file.target();
  if (written_ != height_)
    fail("cannot write", target, "only " + std::to_string(written_) + " of " + std::to_string(height_) + " rows written");
  try {
    state_->out.reset();  // writes the chunk offsets and closes the file
    if (!state_->numbers.empty()) {
      std::FILE* f = std::fopen(state_->file.temporary().c_str(), "r+b");
      if (!f) throw Error(std::strerror(errno));
      bool ok = true;
      try {
        for (const auto& [name, value] : state_->numbers) {
          const uint64_t at = doubleAttributeOffset(f, name);
          uint64_t bits;
          std::memcpy(&bits, &value, 8);
          unsigned char b[8];
          for (int i = 0; i < 8; ++i) b[i] = uint8_t(bits >> (8 * i));  // little-endian, as the format is
          ok = ok && std::fseek(f, long(at), SEEK_SET) == 0 && std::fwrite(b, 1, 8, f) == 8;
        }
      } catch (...) {
        std::fclose(f);
        throw;
      }
      const int writeErrno = errno;
      const bool closed = std::fclose(f) == 0;
      if (!ok || !closed) throw Error(std::strerror(ok ? errno : writeErrno));
    }
  } catch (const std::exception& e) {
    fail("cannot write", target, e.what());
  }
  state_->file.commit();
}

void writeExr(const fs::path& target, int width, int height, const std::vector<ExrSlice>& slices,
              const Metadata& metadata, const Metadata& own, const ExrWriteOptions& options) {
  ExrWriter writer(target, width, height, slices, metadata, own, options);
  writer.setSlices(slices);
  writer.writeRows(height);
  writer.commit();
}

uint16_t halfBits(float v) { return half(v).bits(); }

uint32_t uintSample(float x) {
  return !(x > 0.f) ? 0u : x >= 4294967296.f ? 4294967295u : uint32_t(std::nearbyint(x));
}

// ---- reading ----

namespace {

Metadata stringAttributes(const Imf::Header& header) {
  Metadata md;
  for (auto it = header.begin(); it != header.end(); ++it)
    if (std::strcmp(it.attribute().typeName(), "string") == 0)
      md[it.name()] = static_cast<const Imf::StringAttribute&>(it.attribute()).value();
  return md;
}

// OpenEXR reports a missing file as an errno text inside its own wording; give ours. And
// OpenEXR allocates what a header claims before checking it: look at the headers first.
void checkReadable(const fs::path& path) { checkExrHeaders(path); }

}  // namespace

ExrPlanes readExr(const fs::path& path, const std::function<bool(const std::string&)>& select,
                  const std::function<void(const ExrPlanes&)>& checkHeader) {
  checkReadable(path);
  ExrPlanes out;
  try {
    Imf::InputFile file(path.c_str(), exrFileThreads(0));  // decompressed on every core, as written
    // A file cut short has chunks missing from its offset table: refuse it outright rather
    // than return the rows that happen to be there.
    if (!file.isComplete()) fail("cannot read EXR", path, "truncated or incomplete file");
    const Imath::Box2i dw = file.header().dataWindow();
    out.width = dw.max.x - dw.min.x + 1;
    out.height = dw.max.y - dw.min.y + 1;
    if (out.width <= 0 || out.height <= 0) fail("cannot read EXR", path, "empty data window");
    out.metadata = stringAttributes(file.header());
    const Imf::ChannelList& channels = file.header().channels();
    for (auto it = channels.begin(); it != channels.end(); ++it)
      if (select(it.name())) {
        out.names.push_back(it.name());
        out.types.push_back(pixelTypeOf(it.channel().type));
      }
    // (a data window promising more than the file can hold is refused before it is allocated)
    checkDecodedSize("cannot read EXR", path, double(out.width) * out.height * double(out.names.size()),
                     "data window " + std::to_string(out.width) + "x" + std::to_string(out.height));
    if (checkHeader) checkHeader(out);
    out.planes.resize(out.names.size());
    Imf::FrameBuffer frame;
    for (size_t i = 0; i < out.names.size(); ++i) {
      out.planes[i].assign(size_t(out.width) * out.height, 0.f);
      frame.insert(out.names[i], Imf::Slice::Make(Imf::FLOAT, out.planes[i].data(), dw, sizeof(float),
                                                  sizeof(float) * size_t(out.width)));
    }
    if (!out.names.empty()) {
      file.setFrameBuffer(frame);
      file.readPixels(dw.min.y, dw.max.y);
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail("cannot read EXR", path, e.what());
  }
  return out;
}

Metadata readExrMetadata(const fs::path& path) {
  checkReadable(path);
  try {
    Imf::InputFile file(path.c_str());
    return stringAttributes(file.header());
  } catch (const std::exception& e) {
    fail("cannot read EXR", path, e.what());
  }
}

}  // namespace clouds::io

// ---- public API: float images and layered plates ----

namespace clouds {

namespace fs = std::filesystem;

void writeImageExr(const fs::path& path, const ImageF& img, const Metadata& metadata) {
  if (img.channels < 1) io::fail("cannot write EXR", path, "image has no channels");
  // EXR stores the top row first; our row 0 is the bottom one: write a flipped copy.
  ImageF flipped(img.width, img.height, img.channels);
  const size_t row = size_t(img.width) * img.channels;
  for (int y = 0; y < img.height; ++y)
    std::copy_n(&img.texels[size_t(img.height - 1 - y) * row], row, &flipped.texels[size_t(y) * row]);
  const std::vector<std::string> names = io::imageChannelNames(img.channels);
  std::vector<io::ExrSlice> slices;
  for (int c = 0; c < img.channels; ++c)
    slices.push_back({names[c], flipped.texels.data() + c, sizeof(float) * img.channels, sizeof(float) * row});
  io::writeExr(path, img.width, img.height, slices, metadata);
}

namespace {

struct CompressionInfo {
  ExrCompression compression;
  const char* name;
  bool lossless;
};
constexpr CompressionInfo kCompressions[] = {
    {ExrCompression::None, "none", true}, {ExrCompression::Rle, "rle", true},
    {ExrCompression::Zips, "zips", true}, {ExrCompression::Zip, "zip", true},
    {ExrCompression::Piz, "piz", true},   {ExrCompression::B44, "b44", false},
    {ExrCompression::Dwaa, "dwaa", false}};

const CompressionInfo& infoOf(ExrCompression c) {
  for (const CompressionInfo& i : kCompressions)
    if (i.compression == c) return i;
  throw Error("unknown EXR compression " + std::to_string(int(c)));
}

}  // namespace

const char* exrCompressionName(ExrCompression compression) { return infoOf(compression).name; }

bool exrCompressionIsLossless(ExrCompression compression) { return infoOf(compression).lossless; }

ExrCompression parseExrCompression(const std::string& name) {
  std::string valid;
  for (const CompressionInfo& i : kCompressions) {
    if (name == i.name) return i.compression;
    valid += std::string(valid.empty() ? "" : ", ") + i.name;
  }
  throw Error("unknown EXR compression '" + name + "' (expected one of " + valid + ")");
}

namespace {

// Layer of a full channel name: everything before the last dot ("" for plain names).
std::string layerOf(const std::string& name) {
  const size_t dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(0, dot);
}
std::string fullName(const std::string& layer, const std::string& channel) {
  return layer.empty() ? channel : layer + "." + channel;
}

// A layer's floats in a narrower stored type, interleaved as they were (OpenEXR takes a
// frame buffer in the file's own type). Half: to nearest, ties to even (Imath); Uint: to
// the nearest whole number (ties to even), saturated, NaN to 0.
std::vector<uint16_t> toHalfBits(const std::vector<float>& v) {
  std::vector<uint16_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = io::halfBits(v[i]);
  return out;
}
std::vector<uint32_t> toUint(const std::vector<float>& v) {
  std::vector<uint32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = io::uintSample(v[i]);
  return out;
}

}  // namespace

void writeLayeredExr(const fs::path& path, int width, int height, const std::vector<ExrLayer>& layers,
                     const Metadata& metadata, const ExrWriteOptions& options) {
  if (width <= 0 || height <= 0)
    io::fail("cannot write EXR", path, "image size " + std::to_string(width) + "x" + std::to_string(height));
  std::vector<std::vector<uint16_t>> halves;  // converted copies, alive until the write is done
  std::vector<std::vector<uint32_t>> uints;
  halves.reserve(layers.size());
  uints.reserve(layers.size());
  std::vector<io::ExrSlice> slices;
  for (const ExrLayer& layer : layers) {
    const size_t nc = layer.channels.size();
    if (nc == 0) io::fail("cannot write EXR", path, "layer '" + layer.name + "' has no channels");
    if (layer.pixels.size() != size_t(width) * height * nc)
      io::fail("cannot write EXR", path,
               "layer '" + layer.name + "' has " + std::to_string(layer.pixels.size()) + " floats, expected " +
                   std::to_string(size_t(width) * height * nc));
    const char* base = reinterpret_cast<const char*>(layer.pixels.data());
    size_t bytes = sizeof(float);
    if (layer.type == ExrPixelType::Half) {
      base = reinterpret_cast<const char*>(halves.emplace_back(toHalfBits(layer.pixels)).data());
      bytes = sizeof(uint16_t);
    } else if (layer.type == ExrPixelType::Uint) {
      base = reinterpret_cast<const char*>(uints.emplace_back(toUint(layer.pixels)).data());
      bytes = sizeof(uint32_t);
    }
    for (size_t c = 0; c < nc; ++c) {
      if (layer.channels[c].empty() || layer.channels[c].find('.') != std::string::npos)
        io::fail("cannot write EXR", path, "bad channel name '" + layer.channels[c] + "' in layer '" + layer.name + "'");
      slices.push_back({fullName(layer.name, layer.channels[c]), base + c * bytes, bytes * nc,
                        bytes * nc * width, layer.type});
    }
  }
  io::writeExr(path, width, height, slices, metadata, {}, options);
}

ExrWindow readExrWindow(const fs::path& path) {
  io::checkExrHeaders(path);
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow(), disp = file.header().displayWindow();
    ExrWindow w;
    w.x0 = dw.min.x - disp.min.x, w.y0 = dw.min.y - disp.min.y;
    w.width = dw.max.x - dw.min.x + 1, w.height = dw.max.y - dw.min.y + 1;
    w.displayWidth = disp.max.x - disp.min.x + 1, w.displayHeight = disp.max.y - disp.min.y + 1;
    return w;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    io::fail("cannot read EXR", path, e.what());
  }
}

namespace {

/// Layer `layer` of what readExr read: its channels in readExrLayer's order, interleaved.
ExrLayer layerOfPlanes(const io::ExrPlanes& exr, const std::string& layer) {
  ExrLayer out;
  out.name = layer;
  std::vector<size_t> order;
  for (size_t i = 0; i < exr.names.size(); ++i)
    if (layerOf(exr.names[i]) == layer) order.push_back(i);
  const size_t skip = layer.empty() ? 0 : layer.size() + 1;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return io::channelNameLess(exr.names[a].substr(skip), exr.names[b].substr(skip));
  });
  const size_t nc = order.size(), n = size_t(exr.width) * exr.height;
  out.type = exr.types[order[0]];
  for (size_t i : order)
    if (exr.types[i] != out.type) out.type = ExrPixelType::Float;
  out.pixels.resize(n * nc);
  for (size_t c = 0; c < nc; ++c) {
    out.channels.push_back(exr.names[order[c]].substr(skip));
    const std::vector<float>& plane = exr.planes[order[c]];
    for (size_t i = 0; i < n; ++i) out.pixels[i * nc + c] = plane[i];
  }
  return out;
}

}  // namespace

std::vector<ExrLayer> readExrLayers(const fs::path& path, ExrWindow* window, Metadata* metadata) {
  if (window) *window = readExrWindow(path);
  io::ExrPlanes exr = io::readExr(path, [](const std::string&) { return true; });
  std::vector<std::string> layers;
  for (const std::string& n : exr.names) layers.push_back(layerOf(n));
  std::sort(layers.begin(), layers.end());
  layers.erase(std::unique(layers.begin(), layers.end()), layers.end());
  std::vector<ExrLayer> out;
  for (const std::string& l : layers) out.push_back(layerOfPlanes(exr, l));
  if (metadata) *metadata = std::move(exr.metadata);
  return out;
}

ExrLayer readExrLayer(const fs::path& path, const std::string& layer, int* width, int* height, Metadata* metadata) {
  io::ExrPlanes exr = io::readExr(path, [&](const std::string& n) { return layerOf(n) == layer; });
  if (exr.names.empty()) io::fail("cannot read EXR", path, "no layer '" + layer + "'");
  ExrLayer out = layerOfPlanes(exr, layer);
  if (width) *width = exr.width;
  if (height) *height = exr.height;
  if (metadata) *metadata = std::move(exr.metadata);
  return out;
}

}  // namespace clouds
