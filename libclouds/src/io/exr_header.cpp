// The pre-check of EXR headers (exr_header.h). Layout after OpenEXR's "File Layout": the
// magic number 76 2f 31 01, a version word (bit 9 single-part tiled, 10 long names, 11 deep,
// 12 multi-part), then headers of attributes (name\0 type\0 int32 size, value), each header
// ended by an empty name; a multi-part file ends its list of headers with one more.
#include "io/exr_header.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "io/io_util.h"

namespace clouds::io {

namespace fs = std::filesystem;

namespace {

constexpr uint32_t kTiledFlag = 0x200, kMultiPartFlag = 0x1000;

[[noreturn]] void corrupt(const fs::path& path, const std::string& why) { fail("cannot read EXR", path, why); }

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

/// Sequential reads of the header bytes, never past the end of the file.
class Cursor {
 public:
  Cursor(const fs::path& path, uint64_t size) : path_(path), size_(size) {
    (void)readFileHead(path, 1);  // a missing file or a folder: readFileHead's messages
    file_.reset(std::fopen(path.c_str(), "rb"));
    if (!file_) fail("cannot open", path, std::strerror(errno));
  }
  uint64_t left() const { return size_ - pos_; }
  void read(void* out, uint64_t n, const char* what) {
    if (n > left() || std::fread(out, 1, size_t(n), file_.get()) != n)
      corrupt(path_, std::string("truncated header (") + what + ")");
    pos_ += n;
  }
  void skip(uint64_t n) {
    if (n > left() || std::fseek(file_.get(), long(n), SEEK_CUR) != 0) corrupt(path_, "truncated header");
    pos_ += n;
  }
  uint32_t u32(const char* what) {
    uint8_t b[4];
    read(b, 4, what);
    return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  }
  int32_t i32(const char* what) { return int32_t(u32(what)); }
  /// A NUL-terminated name of at most maxLength characters.
  std::string name(size_t maxLength) {
    std::string s;
    for (char c = 0;;) {
      read(&c, 1, "attribute name");
      if (c == '\0') return s;
      if (s.size() == maxLength) corrupt(path_, "attribute name longer than " + std::to_string(maxLength) + " characters");
      s.push_back(c);
    }
  }

 private:
  const fs::path& path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  uint64_t size_, pos_ = 0;
};

/// Lines per chunk of a scanline file, by compression (OpenEXR's ImfCompression.h order).
int64_t linesPerChunk(int compression) {
  switch (compression) {
    case 3: case 5: return 16;             // ZIP, PXR24
    case 4: case 6: case 7: case 8: return 32;  // PIZ, B44, B44A, DWAA
    case 9: return 256;                    // DWAB
    default: return 1;                     // NONE, RLE, ZIPS (and unknown: the most chunks)
  }
}

struct Part {
  bool hasWindow = false, hasDisplay = false, hasTiles = false, hasChunkCount = false;
  int64_t data[4] = {}, display[4] = {};
  int compression = 3;  // a header without one gets OpenEXR's default, ZIP
  uint32_t tileWidth = 0, tileHeight = 0;
  int64_t chunkCount = 0;
  int64_t channels = 0;
};

/// The bytes of a value of a type OpenEXR reads as a fixed number of bytes whatever the
/// attribute's size says; 0 for the others.
uint32_t fixedSize(const std::string& type) {
  static const std::pair<const char*, uint32_t> kSizes[] = {
      {"box2i", 16}, {"box2f", 16},   {"chromaticities", 32}, {"compression", 1}, {"double", 8},
      {"envmap", 1}, {"float", 4},    {"int", 4},             {"keycode", 28},    {"lineOrder", 1},
      {"m33f", 36},  {"m33d", 72},    {"m44f", 64},           {"m44d", 128},      {"rational", 8},
      {"tiledesc", 9}, {"timecode", 8}, {"v2i", 8},           {"v2f", 8},         {"v2d", 16},
      {"v3i", 12},   {"v3f", 12},     {"v3d", 24},            {"deepImageState", 1}};
  for (const auto& [t, n] : kSizes)
    if (type == t) return n;
  return 0;
}

// One attribute's value. OpenEXR reads most types by their content, not by the size the
// attribute gives (a channel list up to its empty name, a box as 16 bytes), so a size that
// differs from the content would put the two readers at different places in the file:
// such a value is refused. The values whose claims OpenEXR allocates are checked against
// the bytes there are; the rest are skipped.
void readValue(Cursor& in, const std::string& name, const std::string& type, uint32_t size, Part& part,
               size_t maxName, const fs::path& path) {
  auto mismatch = [&](const std::string& expected) {
    corrupt(path, "attribute '" + name + "' of type " + type + " has " + std::to_string(size) + " bytes, its value " +
                      expected);
  };
  if (const uint32_t n = fixedSize(type); n > 0 && size != n) mismatch(std::to_string(n));
  auto value = [&](void* out, uint32_t n) { in.read(out, n, name.c_str()); };
  if ((name == "dataWindow" || name == "displayWindow") && type == "box2i") {
    int32_t box[4];  // min x, min y, max x, max y (a little-endian host reads the file's order)
    value(box, 16);
    std::copy_n(box, 4, name == "dataWindow" ? part.data : part.display);
    (name == "dataWindow" ? part.hasWindow : part.hasDisplay) = true;
  } else if (name == "compression" && type == "compression") {
    uint8_t c = 0;
    value(&c, 1);
    part.compression = c;
  } else if (name == "tiles" && type == "tiledesc") {
    uint8_t t[9];
    value(t, 9);
    std::memcpy(&part.tileWidth, t, 4);
    std::memcpy(&part.tileHeight, t + 4, 4);
    part.hasTiles = true;
  } else if (name == "chunkCount" && type == "int") {
    int32_t n = 0;
    value(&n, 4);
    part.hasChunkCount = true;
    part.chunkCount = n;
  } else if (type == "preview") {  // width, height, then width * height RGBA bytes
    if (size < 8) mismatch("8 or more");
    const uint64_t w = in.u32("preview width"), h = in.u32("preview height"), pixels = w * h;  // < 2^64
    if (pixels > (uint64_t(size) - 8) / 4 || pixels * 4 != size - 8)
      mismatch(std::to_string(8 + pixels * 4) + " (" + std::to_string(w) + "x" + std::to_string(h) + " pixels)");
    in.skip(size - 8);
  } else if (type == "chlist") {  // channels: name, then 16 bytes; an empty name ends the list
    uint64_t used = 0;
    while (true) {
      const std::string channel = in.name(maxName);
      used += channel.size() + 1;
      if (channel.empty()) break;
      if (used + 16 > size) mismatch("longer");
      in.skip(16);
      used += 16;
      ++part.channels;
    }
    if (used != size) mismatch(std::to_string(used));
  } else if (type == "stringvector") {  // strings, each after its int32 length
    for (uint64_t done = 0; done < size;) {
      if (size - done < 4) corrupt(path, "string vector '" + name + "' cut short");
      const uint64_t n = in.u32("string length");
      if (n > size - done - 4) corrupt(path, "string vector '" + name + "' claims more than its bytes");
      in.skip(n);
      done += 4 + n;
    }
  } else {
    in.skip(size);
  }
}

void checkPart(const Part& part, int64_t fileBytes, bool tiled, const fs::path& path) {
  if (!part.hasWindow) return;  // OpenEXR refuses a header without one
  // sides and the data window's place in the display window as ints (what readers compute;
  // a header without a display window gets OpenEXR's default, 64x64 at the origin: that fits)
  const int64_t width = part.data[2] - part.data[0] + 1, height = part.data[3] - part.data[1] + 1;
  const int64_t* display = part.hasDisplay ? part.display : part.data;
  const int64_t sides[] = {width, height, display[2] - display[0] + 1, display[3] - display[1] + 1};
  for (int64_t side : sides)
    if (side < 1 || side > INT_MAX)
      corrupt(path, "data or display window of " + std::to_string(side) + " pixels a side");
  for (int k = 0; k < 2; ++k)
    if (part.data[k] - display[k] < INT_MIN || part.data[k] - display[k] > INT_MAX)
      corrupt(path, "data window too far from the display window");
  const double channels = double(std::max<int64_t>(part.channels, 1));
  checkDecodedSize("cannot read EXR", path, double(width) * double(height) * channels,
                   "data window " + std::to_string(width) + "x" + std::to_string(height));
  // A chunk (a block of lines or a tile) is decoded in buffers of its whole size, even where it
  // is larger than the image (16 lines of a 1-line image, a 65536^2 tile over 4 pixels): it too
  // is bound as the image is. And the chunk table: one 8-byte offset per chunk, all in the file.
  const bool isTiled = tiled || part.hasTiles;
  if (isTiled && (part.tileWidth < 1 || part.tileHeight < 1)) corrupt(path, "tiles of 0 pixels");
  const int64_t lines = linesPerChunk(part.compression);
  const int64_t chunkWidth = isTiled ? part.tileWidth : width, chunkHeight = isTiled ? part.tileHeight : lines;
  checkDecodedSize("cannot read EXR", path, double(chunkWidth) * double(chunkHeight) * channels,
                   (isTiled ? "a tile of " : "a block of ") + std::to_string(chunkWidth) + "x" +
                       std::to_string(chunkHeight) + " pixels");
  int64_t chunks = 0;
  if (part.hasChunkCount) {
    chunks = part.chunkCount;
  } else if (isTiled) {
    chunks = ((width + part.tileWidth - 1) / part.tileWidth) * ((height + part.tileHeight - 1) / part.tileHeight);
  } else {
    chunks = (height + lines - 1) / lines;
  }
  if (chunks < 0 || chunks > fileBytes / 8)
    corrupt(path, std::to_string(chunks) + " chunks do not fit in the file's " + std::to_string(fileBytes) + " bytes");
}

}  // namespace

void checkExrHeaders(const fs::path& path) {
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  Cursor in(path, ec ? 0 : uint64_t(size));
  const int64_t fileBytes = ec ? 0 : int64_t(size);
  uint8_t magic[4];
  in.read(magic, 4, "magic number");
  if (magic[0] != 0x76 || magic[1] != 0x2f || magic[2] != 0x31 || magic[3] != 0x01) corrupt(path, "not an EXR file");
  const uint32_t version = in.u32("version");
  const bool multiPart = version & kMultiPartFlag, tiled = version & kTiledFlag;
  // (OpenEXR reads names of up to 255 characters whether or not the long-names bit is set)
  const size_t maxName = 255;
  for (int header = 0;; ++header) {
    Part part;
    int attributes = 0;
    for (std::string name; !(name = in.name(maxName)).empty(); ++attributes) {
      const std::string type = in.name(maxName);
      const int32_t bytes = in.i32("attribute size");
      if (bytes < 0 || uint64_t(bytes) > in.left())
        corrupt(path, "attribute '" + name + "' claims " + std::to_string(bytes) + " bytes, more than the file holds");
      readValue(in, name, type, uint32_t(bytes), part, maxName, path);
    }
    if (multiPart && attributes == 0 && header > 0) return;  // the empty header that ends the list
    checkPart(part, fileBytes, tiled, path);
    if (!multiPart) return;
  }
}

}  // namespace clouds::io
