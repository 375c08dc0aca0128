// Kernel views of a TextureSet: the wrap modes of SHADER.md section 2's table.
#include "render/texture_views.h"

#include <emmintrin.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <functional>
#include <string>

#include "clouds/error.h"
#include "render/prepared_textures.h"

namespace clouds {

namespace {

using Fills = std::vector<std::function<void()>>;

/// A kernel buffer of `bytes` in storage, filled later by fill(buffer) (one of `fills`, run
/// in parallel): only its capacity is set here, and fill assigns within it, so the pointer
/// returned, which the views keep, stays valid.
template <class Fill>
const uint8_t* deferredBuffer(size_t bytes, PaddedTextures& storage, Fills& fills, Fill fill) {
  storage.emplace_back();
  std::vector<uint8_t>& buffer = storage.back();
  buffer.reserve(bytes);
  fills.push_back([&buffer, fill] { fill(buffer); });
  return buffer.data();
}

/// A copy of texels with 4 zero bytes after them (a 32-bit gather at the last texel stays in
/// bounds), made later.
const uint8_t* padded(const std::vector<uint8_t>& texels, PaddedTextures& storage, Fills& fills) {
  return deferredBuffer(texels.size() + 4, storage, fills, [&texels](std::vector<uint8_t>& copy) {
    copy.assign(texels.size() + 4, uint8_t(0));
    std::copy(texels.begin(), texels.end(), copy.begin());
  });
}

kernel::VolumeView volumeView(const std::vector<Volume8>& chain, const char* name, PaddedTextures& storage,
                              Fills& fills) {
  if (chain.empty() || int(chain.size()) > kernel::VolumeView::kMaxLevels)
    throw Error(std::string("texture set: ") + name + " has no usable mip chain");
  kernel::VolumeView v;
  v.levelCount = int(chain.size());
  for (int l = 0; l < v.levelCount; ++l) {
    const Volume8& level = chain[l];
    const int n = level.width;
    if (n < 1 || (n & (n - 1)) != 0 || level.height != n || level.depth != n || level.channels != 1)
      throw Error(std::string("texture set: ") + name + " level " + std::to_string(l) +
                  " is not a cubic power-of-two single-channel volume");
    int shift = 0;
    while ((1 << shift) < n) ++shift;
    const uint8_t* rows = deferredBuffer(volumeRowsSize(n), storage, fills,
                                         [&level](std::vector<uint8_t>& buffer) { fillVolumeRows(level, buffer); });
    v.levels[l] = {rows, n, shift};
  }
  return v;
}

kernel::Texture2DView view2D(const Image8& img, kernel::Wrap wrap, int channels, const char* name,
                             PaddedTextures& storage, Fills& fills) {
  if (img.empty() || img.channels < channels || img.channels > 4)
    throw Error(std::string("texture set: ") + name + " is empty or lacks channels");
  int shift = 0;
  while ((1 << shift) < img.width) ++shift;
  const int32_t rowShift = (1 << shift) == img.width ? shift : -1;
  if (img.channels == 1) return {padded(img.texels, storage, fills), img.width, img.height, 1, wrap, rowShift};
  // several channels: 4-byte texels, so that a texel's offset is a shift and no 32-bit
  // gather of a texel straddles a cache line
  const size_t texels = size_t(img.width) * img.height;
  const uint8_t* texels4 = deferredBuffer(texels * 4 + 4, storage, fills, [&img, texels](std::vector<uint8_t>& copy) {
    copy.assign(texels * 4 + 4, uint8_t(0));
    const int ch = img.channels;
    // rows in parallel: at 16 threads this copy was a visible part of the serial setup
    tbb::parallel_for(0, img.height, [&](int y) {
      const uint8_t* src = img.texels.data() + size_t(y) * img.width * ch;
      uint8_t* dst = copy.data() + size_t(y) * img.width * 4;
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < ch; ++c) dst[x * 4 + c] = src[x * ch + c];
    });
  });
  return {texels4, img.width, img.height, 4, wrap, rowShift};
}

}  // namespace

size_t volumeRowsSize(int n) { return 2 * size_t(n) * n * (size_t(n) + 1) + 4; }

void fillVolumeRows(const Volume8& v, std::vector<uint8_t>& rows) {
  const int n = v.width;
  rows.assign(volumeRowsSize(n), uint8_t(0));
  tbb::parallel_for(0, n, [&](int z) {  // slices in parallel (see view2D)
    for (int y = 0; y < n; ++y) {
      uint8_t* row = rows.data() + (size_t(z) * n + y) * 2 * (n + 1);
      const uint8_t* a = &v.at(0, y, z);
      const uint8_t* b = &v.at(0, (y + 1) & (n - 1), z);
      int x = 0;
      // 16 pairs per step: this runs for every render, and the byte loop was a millisecond
      // of a one-thread plate's set-up
      for (; x + 16 <= n; x += 16) {
        const __m128i ra = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + x));
        const __m128i rb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + x));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(row + 2 * x), _mm_unpacklo_epi8(ra, rb));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(row + 2 * x + 16), _mm_unpackhi_epi8(ra, rb));
      }
      for (; x <= n; ++x) {  // (x = n is the wrapped pair, x = 0 again)
        row[2 * x] = a[x & (n - 1)];
        row[2 * x + 1] = b[x & (n - 1)];
      }
    }
  });
}

kernel::ShaderTextures makeShaderTextures(const TextureSet& t, PaddedTextures& storage) {
  if (const PreparedTextures* p = preparedTextures(t)) return p->views;  // laid out when loaded
  storage.clear();
  storage.reserve(2 * kernel::VolumeView::kMaxLevels + 4);  // the views point into it: no reallocation
  Fills fills;
  kernel::ShaderTextures s;
  s.shape = volumeView(t.shape, "shape", storage, fills);
  s.detail = volumeView(t.detail, "detail", storage, fills);
  s.weather = view2D(t.weather, kernel::Wrap::Mirror, 3, "weather", storage, fills);
  s.curl = view2D(t.curl, kernel::Wrap::Repeat, 3, "curl", storage, fills);
  s.blueNoise = view2D(t.blueNoise, kernel::Wrap::Repeat, 1, "blue_noise", storage, fills);
  s.alto = view2D(t.alto, kernel::Wrap::Repeat, 1, "alto", storage, fills);
  // the copies in parallel (a few MiB: about a millisecond on one thread, which is 2-3% of
  // a 16-thread plate); filling within the reserved capacity keeps the views' pointers
  tbb::parallel_for(size_t(0), fills.size(), [&](size_t k) { fills[k](); });
  return s;
}

}  // namespace clouds
