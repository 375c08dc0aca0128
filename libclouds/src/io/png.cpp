// Our PNG encoder (io/png.h).
#include "io/png.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "io/io_util.h"

namespace clouds::io {

namespace {

void put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

/// Appends the chunk `type` with `data`: length, type, data, CRC of type and data.
void chunk(std::vector<uint8_t>& out, const char (&type)[5], const std::vector<uint8_t>& data) {
  put32(out, uint32_t(data.size()));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32(out, uint32_t(crc32(0L, out.data() + start, uInt(out.size() - start))));
}

bool isKeyword(const std::string& k) {
  if (k.empty() || k.size() > 79 || k.front() == ' ' || k.back() == ' ' || k.find("  ") != std::string::npos)
    return false;
  for (unsigned char c : k)
    if (!((c >= 32 && c <= 126) || c >= 161)) return false;
  return true;
}

/// A zlib stream of `raw` (RFC 1950), deflated in pieces of a fixed size in parallel: each
/// piece is raw deflate ended by a sync flush (a byte-aligned empty stored block), the last
/// by the final block, so that the pieces concatenate into one valid stream; the checksum is
/// the whole input's. Each piece starts with an empty dictionary, which costs a few bytes per
/// MiB. The pieces' bounds depend on the size alone: the bytes are the same on any thread count.
std::vector<uint8_t> deflateParallel(const std::vector<uint8_t>& raw, const std::filesystem::path& path) {
  constexpr size_t kPiece = size_t(1) << 20;
  const size_t pieces = std::max<size_t>(1, (raw.size() + kPiece - 1) / kPiece);
  std::vector<std::vector<uint8_t>> packed(pieces);
  std::vector<int> ok(pieces, 0);
  tbb::parallel_for(size_t(0), pieces, [&](size_t p) {
    const size_t begin = p * kPiece, size = std::min(kPiece, raw.size() - std::min(raw.size(), begin));
    z_stream z{};
    if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return;
    std::vector<uint8_t>& out = packed[p];
    out.resize(deflateBound(&z, uLong(size)) + 16);
    z.next_in = const_cast<Bytef*>(raw.data() + begin);
    z.avail_in = uInt(size);
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    const int flush = p + 1 == pieces ? Z_FINISH : Z_SYNC_FLUSH;
    const int rc = deflate(&z, flush);
    ok[p] = (flush == Z_FINISH ? rc == Z_STREAM_END : rc == Z_OK && z.avail_in == 0) ? 1 : 0;
    out.resize(z.total_out);
    deflateEnd(&z);
  });
  if (std::find(ok.begin(), ok.end(), 0) != ok.end()) fail("cannot write PNG", path, "zlib could not compress the image");
  std::vector<uint8_t> stream = {0x78, 0x9c};  // deflate, 32 KiB window, default level
  for (const auto& piece : packed) stream.insert(stream.end(), piece.begin(), piece.end());
  put32(stream, uint32_t(adler32(adler32(0L, Z_NULL, 0), raw.data(), uInt(raw.size()))));
  return stream;
}

/// The Paeth predictor of PNG filter type 4.
uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return uint8_t(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

}  // namespace

std::vector<uint8_t> encodePng(const Image8& img, const Metadata& metadata, const std::filesystem::path& path) {
  static const uint8_t colourType[5] = {0, 0, 4, 2, 6};  // by channel count: grey, grey+alpha, RGB, RGBA
  const int w = img.width, h = img.height, ch = img.channels;
  const size_t rowBytes = size_t(w) * size_t(ch);
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  put32(ihdr, uint32_t(w));
  put32(ihdr, uint32_t(h));
  ihdr.insert(ihdr.end(), {8, colourType[ch], 0, 0, 0});  // 8 bits, deflate, adaptive filters, no interlace
  chunk(out, "IHDR", ihdr);
  for (const auto& [key, value] : metadata) {
    if (!isKeyword(key)) fail("cannot write PNG", path, "metadata key '" + key + "' is not a PNG keyword");
    std::vector<uint8_t> text(key.begin(), key.end());
    text.insert(text.end(), {0, 0, 0, 0, 0});  // end of keyword, uncompressed, method, no language, no translation
    text.insert(text.end(), value.begin(), value.end());
    chunk(out, "iTXt", text);
  }
  // Rows top first, each behind the filter byte of least absolute sum (filters 0..4 of the
  // spec, the previous row being the one above). Each row's choice reads the image alone, so
  // rows are filtered in parallel (a 1080p preview's filtering is as long as its deflate).
  std::vector<uint8_t> raw((rowBytes + 1) * size_t(h));
  const std::vector<uint8_t> zeros(rowBytes, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& rows) {
    std::vector<uint8_t> candidate[5];
    for (auto& c : candidate) c.resize(rowBytes);
    for (int r = rows.begin(); r < rows.end(); ++r) {
      const uint8_t* row = img.texels.data() + size_t(h - 1 - r) * rowBytes;
      const uint8_t* above = r == 0 ? zeros.data() : img.texels.data() + size_t(h - r) * rowBytes;
      int best = 0;
      long bestSum = -1;
      for (int f = 0; f < 5; ++f) {
        long sum = 0;
        for (size_t i = 0; i < rowBytes; ++i) {
          const int a = i >= size_t(ch) ? row[i - ch] : 0, b = above[i], c = i >= size_t(ch) ? above[i - ch] : 0;
          const int pred = f == 0 ? 0 : f == 1 ? a : f == 2 ? b : f == 3 ? (a + b) / 2 : paeth(a, b, c);
          const uint8_t v = uint8_t(row[i] - pred);
          candidate[f][i] = v;
          sum += v < 128 ? v : 256 - v;  // the byte as a signed difference
        }
        if (bestSum < 0 || sum < bestSum) best = f, bestSum = sum;
      }
      uint8_t* dst = raw.data() + size_t(r) * (rowBytes + 1);
      dst[0] = uint8_t(best);
      std::copy(candidate[best].begin(), candidate[best].end(), dst + 1);
    }
  });
  chunk(out, "IDAT", deflateParallel(raw, path));
  chunk(out, "IEND", {});
  return out;
}

}  // namespace clouds::io
