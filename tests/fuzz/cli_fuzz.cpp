// Fuzz target: the apps' parsers of free-text options. The first byte picks one:
//   0 cloudrender --range / --blend-range (parseFrameRange)
//   1 '#' frame patterns of -o / --preview (expandFramePattern; 4 bytes of frame number first)
//   2 cloudrender --crop (parseCropBox; 2 + 2 bytes of frame size first)
//   3 cloudrender --aovs (parsePlateLayers)
//   4 --compression of cloudrender, cloudstitch, noisebake (parseExrCompression)
//   5 cloudrender --isa (parseIsa)
//   6 noisebake --alto-size (parseTextureSize)
// the rest is the option's text.
//
// Beyond "no crash": whatever a parser accepts means what the text says (the numbers
// written, read here independently; the names listed) and prints back to text that parses
// to the same value; refusals are clouds::Error.
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "clouds/error.h"
#include "clouds/image_io.h"
#include "clouds/renderer.h"
#include "crop_box.h"
#include "frame_range.h"
#include "fuzz_util.h"
#include "texture_size.h"

namespace {

using namespace clouds;
using clouds::fuzz::require;

// The text's comma-separated fields, each read as a whole decimal number (strtoll: leading
// blanks and a sign allowed); false if any field is anything else or out of long long.
bool numbersOf(const std::string& text, char separator, std::vector<long long>& out) {
  size_t begin = 0;
  while (true) {
    const size_t end = std::min(text.find(separator, begin), text.size());
    const std::string field = text.substr(begin, end - begin);
    char* stop = nullptr;
    errno = 0;
    const long long v = std::strtoll(field.c_str(), &stop, 10);
    if (field.empty() || errno == ERANGE || *stop != '\0' || std::strlen(field.c_str()) != field.size()) return false;
    out.push_back(v);
    if (end == text.size()) return true;
    begin = end + 1;
  }
}

template <class F>
bool accepted(F&& parse) {
  try {
    parse();
    return true;
  } catch (const Error&) {
    return false;
  }
}

void frameRange(const std::string& text) {
  cloudrender::FrameRange r;
  if (!accepted([&] { r = cloudrender::parseFrameRange(text); })) return;
  require(r.first <= r.last && r.step >= 1, "first <= last, step >= 1");
  const std::vector<int> frames = r.frames();
  require(frames.size() == size_t((int64_t(r.last) - r.first) / r.step + 1) && frames.size() <= 1000000,
          "(last - first) / step + 1 frames, at most a million");
  require(frames.front() == r.first && frames.back() <= r.last && frames.back() + int64_t(r.step) > r.last,
          "the frames run from first to last");
  const std::string printed = std::to_string(r.first) + "-" + std::to_string(r.last) + "x" + std::to_string(r.step);
  const cloudrender::FrameRange again = cloudrender::parseFrameRange(printed);
  require(again.first == r.first && again.last == r.last && again.step == r.step, "printed, the same range");
}

void framePattern(const uint8_t* data, size_t size) {
  if (size < 4) return;
  int frame = 0;
  std::memcpy(&frame, data, 4);
  const std::string pattern(reinterpret_cast<const char*>(data + 4), size - 4);
  std::string out;
  if (!accepted([&] { out = cloudrender::expandFramePattern(pattern, frame); })) return;
  const size_t start = pattern.find('#');
  if (start == std::string::npos) {
    require(out == pattern, "a pattern without '#' is the name itself");
    return;
  }
  const size_t end = pattern.find_first_not_of('#', start);
  const std::string prefix = pattern.substr(0, start), suffix = end == std::string::npos ? "" : pattern.substr(end);
  require(out.size() >= prefix.size() + suffix.size() && out.compare(0, prefix.size(), prefix) == 0 &&
              out.compare(out.size() - suffix.size(), suffix.size(), suffix) == 0,
          "the name around the '#' run is kept");
  const std::string number = out.substr(prefix.size(), out.size() - prefix.size() - suffix.size());
  std::vector<long long> n;
  require(numbersOf(number, ',', n) && n.size() == 1 && n[0] == frame, "the run is the frame number");
  const size_t digits = number.size() - (frame < 0 ? 1 : 0), run = (end == std::string::npos ? pattern.size() : end) - start;
  require(digits >= run, "the number is padded to the run's length");
}

void cropBox(const uint8_t* data, size_t size) {
  if (size < 4) return;
  const int width = 1 + (data[0] | (data[1] << 8)) % 16384, height = 1 + (data[2] | (data[3] << 8)) % 16384;
  const std::string text(reinterpret_cast<const char*>(data + 4), size - 4);
  RenderOptions::PixelBox b;
  if (!accepted([&] { b = cloudrender::parseCropBox(text, width, height); })) return;
  std::vector<long long> n;
  require(numbersOf(text, ',', n) && n.size() == 4 && n[0] == b.x0 && n[1] == b.y0 && n[2] == b.x1 && n[3] == b.y1,
          "the box is the four numbers written");
  require(0 <= b.x0 && b.x0 < b.x1 && b.x1 <= width && 0 <= b.y0 && b.y0 < b.y1 && b.y1 <= height,
          "a non-empty box inside the frame");
}

void plateLayers(const std::string& text) {
  PlateLayers l;
  if (!accepted([&] { l = parsePlateLayers(text); })) return;
  const std::pair<const char*, bool> flags[] = {{"rgba", l.rgba},       {"transmittance", l.transmittance},
                                                {"cloud_distance", l.cloudDistance}, {"samples", l.samples},
                                                {"beauty", l.beauty},   {"depth", l.depth},
                                                {"cloud_shadow", l.cloudShadow}};
  std::string printed;
  for (const auto& [name, on] : flags)
    if (on) printed += (printed.empty() ? "" : ",") + std::string(name);
  require(!printed.empty(), "an accepted list names a layer");
  const PlateLayers again = parsePlateLayers(printed);
  require(again.rgba == l.rgba && again.transmittance == l.transmittance && again.cloudDistance == l.cloudDistance &&
              again.samples == l.samples && again.beauty == l.beauty && again.depth == l.depth &&
              again.cloudShadow == l.cloudShadow,
          "printed, the same layers");
}

void textureSize(const std::string& text) {
  noisebake::TextureSize s;
  if (!accepted([&] { s = noisebake::parseTextureSize(text); })) return;
  std::vector<long long> n;
  require(numbersOf(text, 'x', n) && n.size() == 2 && n[0] == s.width && n[1] == s.height, "W and H as written");
  require(s.width >= 1 && s.width <= 16384 && s.height >= 1 && s.height <= 16384, "W and H in [1, 16384]");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t* rest = data + 1;
  const size_t n = size - 1;
  const std::string text(reinterpret_cast<const char*>(rest), n);
  switch (data[0] % 7) {
    case 0: frameRange(text); break;
    case 1: framePattern(rest, n); break;
    case 2: cropBox(rest, n); break;
    case 3: plateLayers(text); break;
    case 4: {
      ExrCompression c{};
      if (accepted([&] { c = parseExrCompression(text); }))
        require(text == exrCompressionName(c), "a compression is the name written");
      break;
    }
    case 5: {
      Isa isa{};
      if (accepted([&] { isa = parseIsa(text); })) require(text == isaName(isa), "an ISA is the name written");
      break;
    }
    case 6: textureSize(text); break;
  }
  return 0;
}
