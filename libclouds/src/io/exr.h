// OpenEXR plumbing shared by the image, plate and volume writers: scanline files of float,
// half or uint channels, with string metadata, read back as floats.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "clouds/image_io.h"

namespace clouds::io {

/// Channel names of an n-channel image, as viewers expect them: 1 = Y, 2 = Y,A, 3 = R,G,B,
/// 4 = R,G,B,A; beyond 4, R,G,B,A then C04, C05, ... (zero-padded so that name order is
/// channel order). readExrPlanes lists them back in this order.
std::vector<std::string> imageChannelNames(int channels);

/// Orders channel names within a layer: R, G, B, Y, A first, then the rest by name.
bool channelNameLess(const std::string& a, const std::string& b);

/// One channel to write: texel (x, y) of `type` (float, uint16_t bits of a half, uint32_t) at
/// base + x*xStride + y*yStride bytes, y = 0 the TOP row of the file; stored as `type`.
struct ExrSlice {
  std::string name;
  const void* base;
  size_t xStride, yStride;
  ExrPixelType type = ExrPixelType::Float;
};
/// A float as a HALF's bits: to nearest, ties to even (Imath).
uint16_t halfBits(float v);
/// A float as a UINT sample: to the nearest whole number (ties to even), saturated, NaN to 0.
uint32_t uintSample(float v);

/// A scanline EXR written in runs of rows, top to bottom, through an AtomicFile: nothing is at
/// the target until commit(), and an uncommitted file (an exception, a write abandoned) is
/// removed. The header is written when this is made, so values known only once the pixels are
/// (a render's time and sample count) are `numbers`: DOUBLE attributes written with their
/// initial value and set in place by setNumber before commit (8 bytes each, so that the
/// header's size, and every offset after it, does not change).
class ExrWriter {
 public:
  /// `slices` name the channels and their types (their bases are not read here).
  ExrWriter(const std::filesystem::path& target, int width, int height, const std::vector<ExrSlice>& slices,
            const Metadata& metadata, const Metadata& own, const ExrWriteOptions& options,
            const std::map<std::string, double>& numbers = {});
  ~ExrWriter();
  ExrWriter(const ExrWriter&) = delete;
  ExrWriter& operator=(const ExrWriter&) = delete;

  /// Where the pixels come from: the constructor's channels, in its order; may change between
  /// writeRows calls (a buffer allocated while the rows before it are written).
  void setSlices(const std::vector<ExrSlice>& slices);
  /// Writes the next `rows` rows (compressed on OpenEXR's pool, as ExrWriteOptions::threads says).
  void writeRows(int rows);
  int rowsWritten() const { return written_; }
  void setNumber(const std::string& name, double value);
  /// Closes the file (every row must have been written), sets the numbers and renames it.
  void commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
  int height_ = 0, written_ = 0;
};

/// Writes a scanline EXR through atomicWrite, compressed and threaded as `options` say.
/// `metadata` becomes string attributes; `own` too, after it (the writer's own keys win
/// over the user's).
void writeExr(const std::filesystem::path& target, int width, int height, const std::vector<ExrSlice>& slices,
              const Metadata& metadata, const Metadata& own = {}, const ExrWriteOptions& options = {});

/// The channels of an EXR that a selector picked, as float planes (y = 0 the top row).
struct ExrPlanes {
  int width = 0, height = 0;
  std::vector<std::string> names;        ///< full channel names, in file (name) order
  std::vector<ExrPixelType> types;       ///< each channel's type in the file, same order
  std::vector<std::vector<float>> planes;  ///< width*height floats each, same order as names
  Metadata metadata;                     ///< every string attribute of the header
};
/// Reads the header and the channels whose full name `select` accepts (converted to float).
/// `checkHeader`, if given, sees the result before any pixel is read (planes still empty)
/// and may throw, so that a wrong file is refused before its data window is allocated.
/// Throws clouds::Error naming `path` on a missing, truncated or corrupt file.
ExrPlanes readExr(const std::filesystem::path& path, const std::function<bool(const std::string&)>& select,
                  const std::function<void(const ExrPlanes&)>& checkHeader = {});

/// The string attributes of an EXR header.
Metadata readExrMetadata(const std::filesystem::path& path);

}  // namespace clouds::io
