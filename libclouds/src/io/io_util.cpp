// Shared helpers of the file readers and writers (io_util.h).
#include "io/io_util.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "clouds/error.h"

namespace clouds::io {

namespace fs = std::filesystem;

void fail(std::string_view action, const fs::path& path, std::string_view detail) {
  std::string msg;
  msg.append(action).append(" '").append(path.string()).append("': ").append(detail);
  throw Error(msg);
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File openForReading(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail("cannot open", path, "is a directory");
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) fail("cannot open", path, std::strerror(errno));
  return f;
}

std::vector<uint8_t> readUpTo(std::FILE* f, const fs::path& path, size_t limit) {
  std::vector<uint8_t> bytes;
  uint8_t chunk[1 << 16];
  while (bytes.size() < limit) {
    const size_t want = std::min(sizeof chunk, limit - bytes.size());
    const size_t got = std::fread(chunk, 1, want, f);
    bytes.insert(bytes.end(), chunk, chunk + got);
    if (got < want) {
      if (std::ferror(f)) fail("cannot read", path, std::strerror(errno));
      break;
    }
  }
  return bytes;
}

bool startsWith(const std::vector<uint8_t>& head, std::initializer_list<uint8_t> magic) {
  return head.size() >= magic.size() && std::equal(magic.begin(), magic.end(), head.begin());
}

// A TGA header that a real TGA file could have: no magic number exists, so check that the
// type, colour-map and depth fields hold values the format defines.
bool plausibleTgaHeader(const std::vector<uint8_t>& h) {
  if (h.size() < 18) return false;
  const int colorMapType = h[1], type = h[2], depth = h[16];
  const bool typeOk = type == 2 || type == 3 || type == 10 || type == 11 ||
                      ((type == 1 || type == 9) && colorMapType == 1);
  const bool depthOk = depth == 8 || depth == 15 || depth == 16 || depth == 24 || depth == 32;
  return colorMapType <= 1 && typeOk && depthOk && le16(&h[12]) > 0 && le16(&h[14]) > 0;
}

}  // namespace

std::vector<uint8_t> readFileBytes(const fs::path& path) {
  File f = openForReading(path);
  return readUpTo(f.get(), path, SIZE_MAX);
}

std::vector<uint8_t> readFileHead(const fs::path& path, size_t n) {
  File f = openForReading(path);
  return readUpTo(f.get(), path, n);
}

void checkDecodedSize(std::string_view action, const fs::path& path, double values, std::string_view what) {
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  const double fileBytes = ec ? 0.0 : double(size);
  if (values > kReadAllowanceValues + kValuesPerFileByte * fileBytes)
    fail(action, path,
         std::string(what) + " is too large for the file's " + std::to_string(ec ? 0 : size) + " bytes (damaged header)");
}

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

FileFormat sniffFormat(const fs::path& path) {
  const std::vector<uint8_t> head = readFileHead(path, 18);
  if (startsWith(head, {0x76, 0x2f, 0x31, 0x01})) return FileFormat::Exr;
  const std::string ext = lowerExtension(path);
  if (ext == ".tga" || ext == ".bytes") return FileFormat::Tga;
  // Magic numbers of the other formats OpenImageIO reads, so that a PNG or JPEG with an
  // odd extension is never taken for a TGA.
  const bool knownMagic = startsWith(head, {0x89, 'P', 'N', 'G'}) || startsWith(head, {0xff, 0xd8, 0xff}) ||
                          startsWith(head, {'G', 'I', 'F', '8'}) || startsWith(head, {'B', 'M'}) ||
                          startsWith(head, {'I', 'I', 0x2a, 0}) || startsWith(head, {'M', 'M', 0, 0x2a}) ||
                          startsWith(head, {'#', '?'}) || startsWith(head, {'R', 'I', 'F', 'F'});
  if (!knownMagic && plausibleTgaHeader(head)) return FileFormat::Tga;
  return FileFormat::Other;
}

}  // namespace clouds::io
