// The cloud image's banded upscale to the plate (render/upscale.h).
#include "render/upscale.h"

#include <tbb/parallel_for.h>
#include <xmmintrin.h>
#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "kernel/gpu_math.h"

namespace clouds {

namespace {

/// out[x] = value(x) for x in [0, n), the 16-byte-aligned middle by streaming stores: the
/// plate's layers are written once and not read back by the render, so fetching each line
/// before writing it (read-for-ownership) is wasted bandwidth. Ends with a fence, so the row
/// is in memory for whoever reads it next.
template <class Fn>
void streamRow(float* out, int n, Fn&& value) {
  int x = 0;
  for (; x < n && (reinterpret_cast<uintptr_t>(out + x) & 15) != 0; ++x) out[x] = value(x);
  for (; x + 4 <= n; x += 4) _mm_stream_ps(out + x, _mm_setr_ps(value(x), value(x + 1), value(x + 2), value(x + 3)));
  for (; x < n; ++x) out[x] = value(x);
  _mm_sfence();
}

/// The bilinear taps of output texel o of d along an axis of s source texels (a row or a
/// column): the GPU's texel-centre maths in float, clamp-to-edge.
BandedUpscale::Tap texelTaps(int o, int s, int d) {
  const float f = (float(o) + 0.5f) / float(d) * float(s) - 0.5f;
  const int i = int(std::floor(f));
  return {std::clamp(i, 0, s - 1), std::clamp(i + 1, 0, s - 1), f - float(i)};
}

int nearestIndex(int x, int s, int d) { return std::min(s - 1, int(int64_t(x) * s / d)); }

}  // namespace

void upscaleSourceSpan(int o0, int o1, int s, int d, int& i0, int& i1) {
  i0 = s, i1 = 0;
  for (int o = o0; o < o1; ++o) {
    const BandedUpscale::Tap t = s == d ? BandedUpscale::Tap{o, o, 0.f} : texelTaps(o, s, d);
    const int n = s == d ? o : nearestIndex(o, s, d);
    i0 = std::min({i0, t.i0, t.i1, n});
    i1 = std::max({i1, t.i0 + 1, t.i1 + 1, n + 1});
  }
}

BandedUpscale::BandedUpscale(const CloudImage& image, int tile, int tilesX, Plate& plate,
                             std::function<void(int, int)> bandDone)
    : image_(image), plate_(plate), tile_(tile), tilesX_(tilesX), bandDone_(std::move(bandDone)) {
  const int sw = image.width, sh = image.height, dw = plate.width, dh = plate.height;
  const bool same = sw == dw && sh == dh;
  const int tileRows = (sh + tile - 1) / tile;
  bands_.resize(size_t(tileRows));
  for (int b = 0; b < tileRows; ++b) bands_[size_t(b)] = {0, 0, b, b};
  // Band of output row y: the tile row of its nearest source row (a monotonic map, so each
  // band is a run of rows); it reads the tile rows of its bilinear rows too.
  int previous = -1;
  for (int y = 0; y < dh; ++y) {
    const int b = nearestIndex(y, sh, dh) / tile;
    Band& band = bands_[size_t(b)];
    if (b != previous) band.y0 = y;
    band.y1 = y + 1;
    previous = b;
    if (!same) {
      const Tap r = texelTaps(y, sh, dh);
      band.needFirst = std::min(band.needFirst, r.i0 / tile);
      band.needLast = std::max(band.needLast, r.i1 / tile);
    }
  }
  // The columns' taps and weights are the same for every row: computed once (the same
  // float operations as per pixel, so the same bits).
  taps_.resize(size_t(dw));
  nearestX_.resize(size_t(dw));
  for (int x = 0; x < dw; ++x) {
    taps_[size_t(x)] = texelTaps(x, sw, dw);
    nearestX_[size_t(x)] = nearestIndex(x, sw, dw);
  }
  rowTiles_ = std::make_unique<std::atomic<int>[]>(size_t(tileRows));
  claimed_ = std::make_unique<std::atomic<bool>[]>(size_t(tileRows));
  for (int r = 0; r < tileRows; ++r) rowTiles_[size_t(r)] = 0, claimed_[size_t(r)] = false;
  rowSums_.assign(size_t(tileRows), 0.0);
}

BandedUpscale::~BandedUpscale() = default;

void BandedUpscale::tileDone(int tileRow) {
  if (rowTiles_[size_t(tileRow)].fetch_add(1) + 1 != tilesX_) return;
  // the tile row is complete: its samples' sum, then the bands that may have waited for it
  const size_t begin = size_t(tileRow) * tile_ * image_.width;
  const size_t end = size_t(std::min((tileRow + 1) * tile_, image_.height)) * image_.width;
  double sum = 0;
  for (size_t i = begin; i < end; ++i) sum += image_.samples[i];
  rowSums_[size_t(tileRow)] = sum;
  for (int b = std::max(0, tileRow - 1); b <= std::min(bands() - 1, tileRow + 1); ++b) tryRun(b);
}

void BandedUpscale::buffersReady() {
  // (sequentially consistent with tileDone's count: of a tile completing a row and this
  // store, at least one sees the other, so no ready band is missed)
  buffersReady_.store(true);
  for (int b = 0; b < bands(); ++b) tryRun(b);
}

double BandedUpscale::finish() {
  buffersReady_.store(true);  // (every tile is done and the buffers sized: no run is in flight)
  early_ = 0;
  for (int b = 0; b < bands(); ++b) early_ += claimed_[size_t(b)].load() ? 1 : 0;
  tbb::parallel_for(0, bands(), [&](int b) { tryRun(b); });
  double total = 0;
  for (double s : rowSums_) total += s;
  return total;
}

void BandedUpscale::tryRun(int band) {
  if (!buffersReady_.load()) return;
  const Band& b = bands_[size_t(band)];
  for (int r = b.needFirst; r <= b.needLast; ++r)
    if (rowTiles_[size_t(r)].load() != tilesX_) return;
  if (claimed_[size_t(band)].exchange(true)) return;
  run(b);
  if (bandDone_ && b.y1 > b.y0) bandDone_(b.y0, b.y1);
}

void BandedUpscale::run(const Band& b) {
  const int sw = image_.width, sh = image_.height, dw = plate_.width, dh = plate_.height;
  if (sw == dw && sh == dh) {  // same size: an exact copy (the float texel-centre maths need not round back)
    auto copy = [&](const HugeFloatBuffer& src, std::vector<float>& dst, int ch) {
      const size_t row = size_t(sw) * ch;
      std::copy(&src[b.y0 * row], &src[b.y0 * row] + (b.y1 - b.y0) * row, dst.data() + b.y0 * row);
    };
    copy(image_.rgba, plate_.rgba, 4);
    copy(image_.volumeAlpha, plate_.volumeAlpha, 1);
    copy(image_.cloudDistance, plate_.cloudDistance, 1);
    copy(image_.samples, plate_.samples, 1);
    return;
  }
  const Tap* __restrict tap = taps_.data();
  const int* __restrict column = nearestX_.data();
  for (int y = b.y0; y < b.y1; ++y) {
    const Tap r = texelTaps(y, sh, dh);
    const size_t o = size_t(y) * dw;
    {
      // RGBA: a pixel is one SSE2 vector (every x86-64 CPU has it; the rows are 16-byte
      // aligned), lerp's operations lane by lane, stored streaming as in streamRow.
      // (__restrict: the output row never overlaps the source.)
      using V = xsimd::batch<float, xsimd::sse2>;
      const float* __restrict r0 = &image_.rgba[size_t(r.i0) * sw * 4];
      const float* __restrict r1 = &image_.rgba[size_t(r.i1) * sw * 4];
      float* __restrict out = plate_.rgba.data() + o * 4;
      const V ty(r.t);
      for (int x = 0; x < dw; ++x) {
        const Tap& k = tap[x];
        const V t(k.t);
        const V a0 = V::load_unaligned(r0 + k.i0 * 4), a1 = V::load_unaligned(r0 + k.i1 * 4);
        const V b0 = V::load_unaligned(r1 + k.i0 * 4), b1 = V::load_unaligned(r1 + k.i1 * 4);
        const V a = a0 + (a1 - a0) * t, c = b0 + (b1 - b0) * t;
        _mm_stream_ps(out + x * 4, (a + (c - a) * ty));
      }
      _mm_sfence();
    }
    {
      const float* __restrict r0 = &image_.volumeAlpha[size_t(r.i0) * sw];
      const float* __restrict r1 = &image_.volumeAlpha[size_t(r.i1) * sw];
      streamRow(plate_.volumeAlpha.data() + o, dw, [&](int x) {
        const Tap& k = tap[x];
        const float a = kernel::lerp(r0[k.i0], r0[k.i1], k.t), c = kernel::lerp(r1[k.i0], r1[k.i1], k.t);
        return kernel::lerp(a, c, r.t);
      });
    }
    const size_t n = size_t(nearestIndex(y, sh, dh)) * sw;
    streamRow(plate_.cloudDistance.data() + o, dw, [&](int x) { return image_.cloudDistance[n + column[x]]; });
    streamRow(plate_.samples.data() + o, dw, [&](int x) { return image_.samples[n + column[x]]; });
  }
}

}  // namespace clouds
