// The plate's OpenEXR file: its layers, and its writing, either after a render or band by band
// while the plate renders (renderPlateExr).
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "io/atomic_write.h"
#include "io/exr.h"

namespace clouds {

PlateLayers PlateLayers::all() {
  PlateLayers l;
  l.samples = true;
  return l;
}

PlateLayers PlateLayers::none() { return {false, false, false, false, false, false, false}; }

namespace {

// Each layer's name (its layer name in the file, "rgba" for the main one), flag and buffer.
struct LayerName {
  const char* name;
  bool PlateLayers::*flag;
  std::vector<float> Plate::*buffer;
};
constexpr LayerName kLayerNames[] = {{"rgba", &PlateLayers::rgba, &Plate::rgba},
                                     {"transmittance", &PlateLayers::transmittance, &Plate::volumeAlpha},
                                     {"cloud_distance", &PlateLayers::cloudDistance, &Plate::cloudDistance},
                                     {"samples", &PlateLayers::samples, &Plate::samples},
                                     {"beauty", &PlateLayers::beauty, &Plate::beauty},
                                     {"depth", &PlateLayers::depth, &Plate::depth},
                                     {"cloud_shadow", &PlateLayers::cloudShadow, &Plate::cloudShadow}};

}  // namespace

PlateLayers parsePlateLayers(const std::string& list) {
  auto bad = [&](const std::string& why) {
    std::string valid = "all, default, none";
    for (const LayerName& l : kLayerNames) valid += std::string(", ") + l.name;
    throw Error("layer list '" + list + "': " + why + " (expected comma-separated names of " + valid + ")");
  };
  if (list == "none") {
    PlateLayers rgbaOnly = PlateLayers::none();
    rgbaOnly.rgba = true;
    return rgbaOnly;
  }
  PlateLayers out = PlateLayers::none();
  size_t begin = 0;
  while (true) {
    const size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    if (name.empty()) bad("empty name");
    if (name == "none") bad("'none' stands alone");
    if (name == "all") {
      out = PlateLayers::all();
    } else if (name == "default") {
      const PlateLayers d;
      for (const LayerName& l : kLayerNames) out.*l.flag = out.*l.flag || d.*l.flag;
    } else {
      const LayerName* found = nullptr;
      for (const LayerName& l : kLayerNames)
        if (name == l.name) found = &l;
      if (!found) bad("unknown layer '" + name + "'");
      out.*found->flag = true;
    }
    if (end == list.size()) return out;
    begin = end + 1;
  }
}

namespace {

/// One layer of the file: its name and channels, the plate buffer it is made of, the type it
/// is stored in, and whether it is stored as 1 - value (the transmittance, from the alpha).
struct FileLayer {
  const char* name;
  std::vector<std::string> channels;
  std::vector<float> Plate::*buffer;
  ExrPixelType type;
  bool oneMinus = false;
};

/// The file's layers of a plate of `scene` (`terrain`: the plate has the terrain's layers).
std::vector<FileLayer> fileLayers(const std::filesystem::path& path, const Scene& scene, bool terrain,
                                  const PlateLayers& l) {
  std::vector<FileLayer> out;
  if (l.rgba) out.push_back({"", {"R", "G", "B", "A"}, &Plate::rgba, ExrPixelType::Float});
  // HALF: a matte in [0, 1] needs no more than half's 11 bits (steps of 2^-11 near 1, finer
  // below), far finer than any display or keyer resolves, at half the bytes.
  if (l.transmittance) out.push_back({"transmittance", {"Y"}, &Plate::volumeAlpha, ExrPixelType::Half, true});
  if (l.cloudDistance) out.push_back({"cloud_distance", {"Z"}, &Plate::cloudDistance, ExrPixelType::Float});
  if (l.samples) {
    // One frame's counts are whole numbers: UINT says so and stores them exactly. Over
    // several frames the plate holds their mean, a multiple of 1/frames that rounding
    // would coarsen where the heat map matters (a few samples per pixel): FLOAT keeps it.
    const int frames = scene.clouds.temporal ? scene.clouds.frames : 1;
    out.push_back({"samples", {"Y"}, &Plate::samples, frames == 1 ? ExrPixelType::Uint : ExrPixelType::Float});
  }
  if (terrain) {
    if (l.beauty) out.push_back({"beauty", {"R", "G", "B", "A"}, &Plate::beauty, ExrPixelType::Float});
    if (l.depth) out.push_back({"depth", {"Z"}, &Plate::depth, ExrPixelType::Float});
    if (l.cloudShadow) out.push_back({"cloud_shadow", {"Y"}, &Plate::cloudShadow, ExrPixelType::Half});
  }
  if (out.empty())
    throw Error("cannot write '" + path.string() + "': no layer selected that the plate has" +
                (terrain ? "" : " (beauty, depth and cloud_shadow need a terrain)"));
  return out;
}

Metadata fileMetadata(const Scene& scene) {
  return {{"libclouds:scene", sceneToJson(scene)}, {"libclouds:premultiplied", "true"}, {"software", "libclouds 0.1"}};
}

/// The header's numbers, known once the plate is: DOUBLE attributes (a sample count of a 4K
/// plate at 1024 steps passes 2^32; a double holds it exactly up to 2^53).
std::map<std::string, double> fileNumbers(const Plate& plate) {
  return {{"libclouds:render_seconds", plate.renderSeconds}, {"libclouds:density_samples", plate.densitySamples}};
}

ExrWriteOptions fileWriteOptions(const Plate& plate, const PlateExrOptions& options) {
  ExrWriteOptions w;
  w.compression = options.compression;
  w.threads = options.threads;
  w.envmap = plate.projection == Projection::LatLong ? 0 : plate.projection == Projection::CubeMap ? 1 : -1;
  if (plate.displayWidth > 0 && (plate.displayWidth != plate.width || plate.displayHeight != plate.height)) {
    // a crop: its box as the data window of the whole frame's display window
    w.originX = plate.x0, w.originY = plate.y0;
    w.displayWidth = plate.displayWidth, w.displayHeight = plate.displayHeight;
  }
  return w;
}

/// The plate's EXR, written as its rows become final: float layers straight from the plate's
/// buffers, HALF and UINT layers converted band by band into buffers of their own. Rows are
/// written top first by a thread of its own (OpenEXR's files take their rows in order and from
/// one caller), which hands the compression to OpenEXR's pool; the render's threads only
/// convert their band and say it is done.
class PlateExrStream {
 public:
  /// `plate`: its size and frame are set (its buffers may be empty until a row is done);
  /// `terrain`: it has the terrain's layers.
  PlateExrStream(const std::filesystem::path& path, const Scene& scene, const Plate& plate, bool terrain,
                 const PlateExrOptions& options)
      : plate_(plate), layers_(fileLayers(path, scene, terrain, options.layers)), width_(plate.width),
        height_(plate.height), halves_(layers_.size()), uints_(layers_.size()), rowDone_(size_t(plate.height), 0) {
    for (size_t i = 0; i < layers_.size(); ++i) {
      const size_t n = size_t(width_) * height_ * layers_[i].channels.size();
      if (layers_[i].type == ExrPixelType::Half) halves_[i].resize(n);
      if (layers_[i].type == ExrPixelType::Uint) uints_[i].resize(n);
    }
    writer_.emplace(path, width_, height_, slices(), fileMetadata(scene), Metadata{}, fileWriteOptions(plate, options),
                    fileNumbers(plate));
    thread_ = std::thread([this] { writeLoop(); });
  }

  ~PlateExrStream() {  // (an abandoned stream: the writer's destructor removes its temporary)
    stop();
  }

  /// Rows [y0, y1) are final in every layer of the plate (any thread).
  void rowsDone(int y0, int y1) {
    for (size_t k = 0; k < layers_.size(); ++k) {
      const FileLayer& l = layers_[k];
      const float* src = (plate_.*l.buffer).data();
      const size_t nc = l.channels.size(), b = size_t(y0) * width_ * nc, e = size_t(y1) * width_ * nc;
      if (l.type == ExrPixelType::Half) {
        uint16_t* out = halves_[k].data();
        for (size_t i = b; i < e; ++i) out[i] = io::halfBits(l.oneMinus ? 1.f - src[i] : src[i]);
      } else if (l.type == ExrPixelType::Uint) {
        uint32_t* out = uints_[k].data();
        for (size_t i = b; i < e; ++i) out[i] = io::uintSample(src[i]);
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (int y = y0; y < y1; ++y) rowDone_[size_t(y)] = 1;
    const int before = ready_;
    while (ready_ < height_ && rowDone_[size_t(ready_)]) ++ready_;
    if (ready_ != before) wake_.notify_one();
  }

  /// Waits for the last rows, sets the render's numbers and renames the file into place.
  void commit(const Plate& plate) {
    stop();
    if (error_) std::rethrow_exception(error_);
    for (const auto& [name, value] : fileNumbers(plate)) writer_->setNumber(name, value);
    writer_->commit();
  }

 private:
  std::vector<io::ExrSlice> slices() const {
    std::vector<io::ExrSlice> out;
    for (size_t k = 0; k < layers_.size(); ++k) {
      const FileLayer& l = layers_[k];
      const size_t nc = l.channels.size();
      const char* base = reinterpret_cast<const char*>((plate_.*l.buffer).data());
      size_t bytes = sizeof(float);
      if (l.type == ExrPixelType::Half) base = reinterpret_cast<const char*>(halves_[k].data()), bytes = 2;
      if (l.type == ExrPixelType::Uint) base = reinterpret_cast<const char*>(uints_[k].data()), bytes = 4;
      for (size_t c = 0; c < nc; ++c)
        out.push_back({l.name[0] ? std::string(l.name) + "." + l.channels[c] : l.channels[c], base + c * bytes,
                       bytes * nc, bytes * nc * width_, l.type});
    }
    return out;
  }

  void writeLoop() {
    try {
      bool sliced = false;
      std::unique_lock<std::mutex> lock(mutex_);
      while (writer_->rowsWritten() < height_) {
        wake_.wait(lock, [&] { return stopping_ || ready_ > writer_->rowsWritten(); });
        const int rows = ready_ - writer_->rowsWritten();
        if (rows == 0) return;  // stopped before the rows were done (the render failed)
        lock.unlock();
        if (!sliced) writer_->setSlices(slices());  // (the plate's buffers exist once a row is done)
        sliced = true;
        writer_->writeRows(rows);
        lock.lock();
      }
    } catch (...) {
      error_ = std::current_exception();
    }
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

  const Plate& plate_;
  const std::vector<FileLayer> layers_;
  const int width_, height_;
  std::vector<std::vector<uint16_t>> halves_;  ///< per layer, for a HALF one
  std::vector<std::vector<uint32_t>> uints_;   ///< per layer, for a UINT one
  std::optional<io::ExrWriter> writer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<char> rowDone_;
  int ready_ = 0;  ///< rows [0, ready_) are done
  bool stopping_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace

void writePlateExr(const std::filesystem::path& path, const Scene& scene, const Plate& plate,
                   const PlateExrOptions& options) {
  const bool terrain = !plate.beauty.empty();
  for (const FileLayer& l : fileLayers(path, scene, terrain, options.layers)) {
    const size_t have = (plate.*l.buffer).size(), want = size_t(plate.width) * plate.height * l.channels.size();
    if (have != want)
      throw Error("cannot write '" + path.string() + "': layer '" + (l.name[0] ? l.name : "rgba") + "' has " +
                  std::to_string(have) + " floats, expected " + std::to_string(want));
  }
  PlateExrStream stream(path, scene, plate, terrain, options);
  stream.rowsDone(0, plate.height);
  stream.commit(plate);
}

void writePlateExr(const std::filesystem::path& path, const Scene& scene, Plate&& plate,
                   const PlateExrOptions& options) {
  writePlateExr(path, scene, static_cast<const Plate&>(plate), options);
  plate = Plate();
}

void renderPlateExr(const std::filesystem::path& path, const Scene& scene, const TextureSet& textures, Plate& plate,
                    const RenderOptions& options, const PlateExrOptions& exrOptions) {
  validateScene(scene);
  const bool streamed = !scene.terrain && options.crop.empty();
  if (!streamed) {  // rows final only at the end: the path and layers checked first, then written after
    (void)io::AtomicFile(path);
    (void)fileLayers(path, scene, bool(scene.terrain), exrOptions.layers);
    renderPlate(scene, textures, plate, options);
    writePlateExr(path, scene, plate, exrOptions);
    return;
  }
  // the header is of the plate's size and frame, before a row of it exists
  plate.width = scene.width, plate.height = scene.height;
  plate.x0 = plate.y0 = 0, plate.displayWidth = scene.width, plate.displayHeight = scene.height;
  plate.projection = options.rays.empty() ? options.projection : Projection::Pinhole;  // (the envmap attribute)
  PlateExrStream stream(path, scene, plate, false, exrOptions);
  RenderOptions o = options;
  o.rowsDone = [&](int y0, int y1) {
    stream.rowsDone(y0, y1);
    if (options.rowsDone) options.rowsDone(y0, y1);
  };
  renderPlate(scene, textures, plate, o);
  stream.commit(plate);
}

}  // namespace clouds
