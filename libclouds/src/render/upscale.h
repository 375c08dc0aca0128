// The cloud image and its upscale to the plate, band by band while the tiles still render.
//
// The upscale is memory-bound (a 1080p plate writes 58 MiB) and used to run after the last
// tile: at 16 threads it and the sample count's reduction were about 2 ms of a 33 ms plate
// that no core could overlap. Every output row is a pure function of at most three source
// rows, so the rows are cut into bands, one per tile row of the cloud image, and a band is
// upscaled by whichever thread completes the last tile row it reads. Only the bands of the
// last tile rows are left for the end. Each output pixel is computed by the same float
// operations as before, so the bits do not depend on when or where a band runs.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "clouds/renderer.h"
#include "render/huge_pages.h"

namespace clouds {

/// The cloud image at (floor(w/ds), floor(h/ds)) before upscaling, uninitialised: the tile
/// kernel writes every element, and zero-filling (and first-touching) tens of MiB on one
/// thread was a third of a 16-thread render.
struct CloudImage {
  int width = 0, height = 0;
  HugeFloatBuffer rgba, volumeAlpha, cloudDistance, samples;
  CloudImage(int w, int h)
      : width(w), height(h), rgba(size_t(w) * h * 4), volumeAlpha(size_t(w) * h), cloudDistance(size_t(w) * h),
        samples(size_t(w) * h) {}
};

/// The source texels [i0, i1) along an axis of s source texels that the outputs [o0, o1) of d
/// read, bilinear taps and nearest ones together (what a crop of the plate needs rendered).
void upscaleSourceSpan(int o0, int o1, int s, int d, int& i0, int& i1);

/// Upscales `image` into `plate` (rgba and volumeAlpha bilinear with clamp-to-edge, as the GPU
/// samples the low-resolution target; cloudDistance and samples nearest; an exact copy at the
/// same size) in bands of the image's tile rows, and sums the image's samples per tile row.
///
/// Protocol: tileDone(row) after every tile of the image (any thread); buffersReady() once
/// the plate's four layers have their full size (any thread, once); then, after every tile,
/// finish() on the rendering thread. A call may run bands on the calling thread.
class BandedUpscale {
 public:
  /// `tile`: the tile side (tile row r holds image rows [r*tile, (r+1)*tile)); `tilesX` tiles
  /// per tile row; the plate's size is plate.width x plate.height.
  /// `bandDone(y0, y1)`, if set, is called after each band's rows are upscaled.
  BandedUpscale(const CloudImage& image, int tile, int tilesX, Plate& plate,
                std::function<void(int y0, int y1)> bandDone = {});
  ~BandedUpscale();

  void tileDone(int tileRow);
  void buffersReady();
  /// Runs every band not yet run, in parallel, and returns the sum of the image's samples:
  /// tile row by tile row in order, each in row-major order, in double (the same bits for any
  /// thread count).
  double finish();

  /// A bilinear tap along one axis: the two source texels and the weight of the second.
  struct Tap {
    int i0, i1;
    float t;
  };

  int bands() const { return int(bands_.size()); }
  /// The bands that ran before finish() (for tests and timings).
  int bandsRunEarly() const { return early_; }

 private:
  struct Band {
    int y0 = 0, y1 = 0;          ///< output rows [y0, y1)
    int needFirst = 0, needLast = 0;  ///< tile rows it reads
  };
  void tryRun(int band);
  void run(const Band& b);

  const CloudImage& image_;
  Plate& plate_;
  int tile_, tilesX_;
  std::function<void(int, int)> bandDone_;
  std::vector<Band> bands_;
  std::vector<Tap> taps_;       ///< per output column: the bilinear source columns and weight
  std::vector<int> nearestX_;  ///< per output column: the nearest source column
  std::unique_ptr<std::atomic<int>[]> rowTiles_;   ///< tiles done per tile row
  std::unique_ptr<std::atomic<bool>[]> claimed_;   ///< per band
  std::vector<double> rowSums_;                    ///< samples per tile row, set by its last tile
  std::atomic<bool> buffersReady_{false};
  std::atomic<int> early_{0};
};

}  // namespace clouds
