// The banded upscale (render/upscale.h): whatever order the tiles finish in and whenever the
// plate's buffers become ready, every output pixel is the GPU's clamp-to-edge bilinear (or
// nearest) sample of the cloud image, written once, and the sample sum is the same.
#include "render/upscale.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace clouds {
namespace {

/// Pixel (x, y) of a cloud image whose every value says where it is (rgba channel c is
/// x + 1000 y + 0.25 c, the others offsets of it), so a wrong row or column shows.
void fillPixel(CloudImage& img, int x, int y) {
  const size_t i = size_t(y) * img.width + x;
  const float v = float(x) + 1000.f * float(y);
  for (int c = 0; c < 4; ++c) img.rgba.data()[i * 4 + c] = v + 0.25f * float(c);
  img.volumeAlpha.data()[i] = v + 0.5f;
  img.cloudDistance.data()[i] = v + 0.75f;
  img.samples.data()[i] = float((x * 7 + y * 3) % 11);
}
void fillImage(CloudImage& img) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) fillPixel(img, x, y);
}

/// Texel-centre maths of a GPU sampler, written out per pixel.
struct Tap1D {
  int i0, i1;
  float t;
};
Tap1D tap(int o, int s, int d) {
  const float f = (float(o) + 0.5f) / float(d) * float(s) - 0.5f;
  const int i = int(std::floor(f));
  return {std::clamp(i, 0, s - 1), std::clamp(i + 1, 0, s - 1), f - float(i)};
}
float bilinear(const float* img, int sw, int sh, int ch, int c, int x, int y, int dw, int dh) {
  if (sw == dw && sh == dh) return img[(size_t(y) * sw + x) * ch + c];
  const Tap1D tx = tap(x, sw, dw), ty = tap(y, sh, dh);
  auto at = [&](int ix, int iy) { return img[(size_t(iy) * sw + ix) * ch + c]; };
  const float a = at(tx.i0, ty.i0) + (at(tx.i1, ty.i0) - at(tx.i0, ty.i0)) * tx.t;
  const float b = at(tx.i0, ty.i1) + (at(tx.i1, ty.i1) - at(tx.i0, ty.i1)) * tx.t;
  return a + (b - a) * ty.t;
}
float nearest(const float* img, int sw, int sh, int x, int y, int dw, int dh) {
  const int ix = std::min(sw - 1, int(int64_t(x) * sw / dw)), iy = std::min(sh - 1, int(int64_t(y) * sh / dh));
  return img[size_t(iy) * sw + ix];
}

enum class Ready { BeforeTiles, Halfway, AtFinish };

/// Runs the protocol on an image whose tiles are written in a shuffled order, each just
/// before its tileDone (the rest holds NaN, so a band upscaled too soon shows); returns the
/// bands run early and the image, complete.
int upscaleShuffled(CloudImage& img, int tile, Plate& plate, Ready ready, unsigned seed, double* sum) {
  const int tilesX = (img.width + tile - 1) / tile, tilesY = (img.height + tile - 1) / tile;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (HugeFloatBuffer* b : {&img.rgba, &img.volumeAlpha, &img.cloudDistance, &img.samples})
    std::fill(b->data(), b->data() + b->size(), nan);
  plate.rgba.assign(size_t(plate.width) * plate.height * 4, nan);
  for (auto* v : {&plate.volumeAlpha, &plate.cloudDistance, &plate.samples})
    v->assign(size_t(plate.width) * plate.height, nan);
  BandedUpscale up(img, tile, tilesX, plate);
  std::vector<int> order(size_t(tilesX) * tilesY);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  if (ready == Ready::BeforeTiles) up.buffersReady();
  for (size_t k = 0; k < order.size(); ++k) {
    if (ready == Ready::Halfway && k == order.size() / 2) up.buffersReady();
    const int t = order[k], x0 = (t % tilesX) * tile, y0 = (t / tilesX) * tile;
    for (int y = y0; y < std::min(y0 + tile, img.height); ++y)
      for (int x = x0; x < std::min(x0 + tile, img.width); ++x) fillPixel(img, x, y);
    up.tileDone(t / tilesX);
  }
  *sum = up.finish();
  return up.bandsRunEarly();
}

void expectUpscaled(const CloudImage& img, const Plate& p, const char* what) {
  const int sw = img.width, sh = img.height, dw = p.width, dh = p.height;
  int bad = 0;
  for (int y = 0; y < dh && bad < 5; ++y)
    for (int x = 0; x < dw && bad < 5; ++x) {
      const size_t o = size_t(y) * dw + x;
      for (int c = 0; c < 4; ++c) {
        const float want = bilinear(img.rgba.data(), sw, sh, 4, c, x, y, dw, dh);
        if (!(p.rgba[o * 4 + c] == want)) ++bad, ADD_FAILURE() << what << " rgba " << x << "," << y << "," << c;
      }
      if (!(p.volumeAlpha[o] == bilinear(img.volumeAlpha.data(), sw, sh, 1, 0, x, y, dw, dh)))
        ++bad, ADD_FAILURE() << what << " volumeAlpha " << x << "," << y;
      if (!(p.cloudDistance[o] == nearest(img.cloudDistance.data(), sw, sh, x, y, dw, dh)))
        ++bad, ADD_FAILURE() << what << " cloudDistance " << x << "," << y;
      if (!(p.samples[o] == nearest(img.samples.data(), sw, sh, x, y, dw, dh)))
        ++bad, ADD_FAILURE() << what << " samples " << x << "," << y;
    }
}

TEST(BandedUpscale, EveryPixelOnceInAnyTileOrder) {
  struct Size {
    int sw, sh, dw, dh, tile;
  };
  // downsample 2 and 3 with ragged tiles, a tile taller than the image, and the same size
  for (const Size& z : {Size{48, 27, 96, 54, 16}, Size{37, 23, 111, 70, 7}, Size{20, 9, 40, 18, 64},
                        Size{33, 21, 33, 21, 8}, Size{31, 17, 62, 35, 1}}) {
    CloudImage img(z.sw, z.sh);
    fillImage(img);
    double expectedSum = 0;
    for (int r = 0; r < (z.sh + z.tile - 1) / z.tile; ++r) {  // tile row by tile row
      double row = 0;
      for (size_t i = size_t(r) * z.tile * z.sw; i < size_t(std::min((r + 1) * z.tile, z.sh)) * z.sw; ++i)
        row += img.samples[i];
      expectedSum += row;
    }
    for (Ready ready : {Ready::BeforeTiles, Ready::Halfway, Ready::AtFinish})
      for (unsigned seed : {1u, 2u, 3u}) {
        Plate plate;
        plate.width = z.dw, plate.height = z.dh;
        double sum = 0;
        const int early = upscaleShuffled(img, z.tile, plate, ready, seed, &sum);
        const std::string what = std::to_string(z.sw) + "x" + std::to_string(z.sh) + " -> " + std::to_string(z.dw) +
                                 "x" + std::to_string(z.dh) + " tile " + std::to_string(z.tile) + " ready " +
                                 std::to_string(int(ready)) + " seed " + std::to_string(seed);
        expectUpscaled(img, plate, what.c_str());
        EXPECT_EQ(sum, expectedSum) << what;
        // nothing runs before the buffers are ready; once they are, every band runs as soon
        // as its tile rows are complete, so none is left for finish()
        const int tileRows = (z.sh + z.tile - 1) / z.tile;
        EXPECT_EQ(early, ready == Ready::AtFinish ? 0 : tileRows) << what;
      }
  }
}

}  // namespace
}  // namespace clouds
