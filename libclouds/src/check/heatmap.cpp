// Error pictures of a plate comparison (clouds/check.h): the per-pixel error through a colour
// ramp whose luminance rises monotonically (black, blue, magenta, yellow, white: readable in
// grey too), with a legend strip under the image: the ramp, a tick per decade or tenth, small
// 3x5-pixel labels, and markers at the warn (yellow) and fail (red) thresholds.
#include <algorithm>
#include <cmath>
#include <string>

#include "clouds/check.h"
#include "clouds/error.h"
#include "clouds/image_io.h"

namespace clouds {

namespace {

struct Rgb8 {
  uint8_t r, g, b;
};

/// The ramp at t in [0, 1].
Rgb8 ramp(double t) {
  static const double stops[5][3] = {
      {0.00, 0.00, 0.00}, {0.10, 0.20, 0.90}, {0.80, 0.20, 0.65}, {1.00, 0.85, 0.15}, {1.00, 1.00, 1.00}};
  t = std::clamp(std::isnan(t) ? 1.0 : t, 0.0, 1.0) * 4.0;
  const int k = std::min(3, int(t));
  const double f = t - k;
  auto mix = [&](int c) { return uint8_t(std::lround(255.0 * (stops[k][c] + (stops[k + 1][c] - stops[k][c]) * f))); };
  return {mix(0), mix(1), mix(2)};
}

/// log10 scale from 1e-5 (0) to 1 (1); zero error is black.
double logPosition(double e) { return e <= 0 ? 0.0 : std::clamp((std::log10(e) + 5.0) / 5.0, 0.0, 1.0); }

/// 3x5 glyphs, one row per 3 bits (msb = left).
const uint8_t* glyph(char ch) {
  static const uint8_t digits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                        {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                        {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  static const uint8_t E[5] = {7, 4, 6, 4, 7}, minus[5] = {0, 0, 7, 0, 0}, dot[5] = {0, 0, 0, 0, 2};
  if (ch >= '0' && ch <= '9') return digits[ch - '0'];
  if (ch == 'E') return E;
  if (ch == '-') return minus;
  return dot;
}

/// The picture being drawn: row 0 = top here, flipped into an Image8 (row 0 = bottom) at the end.
struct Canvas {
  int width, height;
  std::vector<Rgb8> px;
  Canvas(int w, int h) : width(w), height(h), px(size_t(w) * h, Rgb8{24, 24, 24}) {}
  void set(int x, int y, Rgb8 c) {
    if (x >= 0 && y >= 0 && x < width && y < height) px[size_t(y) * width + x] = c;
  }
  int text(int x, int y, const std::string& s, int scale, Rgb8 c) {
    for (char ch : s) {
      const uint8_t* g = glyph(ch);
      for (int r = 0; r < 5; ++r)
        for (int b = 0; b < 3; ++b)
          if (g[r] & (4 >> b))
            for (int sy = 0; sy < scale; ++sy)
              for (int sx = 0; sx < scale; ++sx) set(x + b * scale + sx, y + r * scale + sy, c);
      x += 4 * scale;
    }
    return x;
  }
  Image8 toImage() const {
    Image8 img(width, height, 3);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const Rgb8 c = px[size_t(y) * width + x];
        uint8_t* d = &img.texels[img.index(x, height - 1 - y)];
        d[0] = c.r, d[1] = c.g, d[2] = c.b;
      }
    return img;
  }
};

struct Tick {
  double position;
  std::string label;
};
struct Marker {
  double position;
  Rgb8 colour;
};

/// The map through the ramp with a legend strip below it.
void writeMap(const std::filesystem::path& path, int w, int h, const std::vector<float>& map, double (*position)(double),
              const std::vector<Tick>& ticks, const std::vector<Marker>& markers) {
  if (map.size() != size_t(w) * h || map.empty()) throw Error("cannot write heat map '" + path.string() + "': no map");
  const int scale = w >= 640 ? 2 : 1;
  const int margin = 2 * scale + 2, barH = 6 * scale, tickH = 2 * scale, textH = 5 * scale;
  const int stripH = margin + barH + tickH + 1 + textH + margin;
  Canvas cv(w, h + stripH);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) cv.set(x, y, ramp(position(map[size_t(y) * w + x])));
  // the bar: ramp from left to right over the strip's width less the margins
  const int x0 = margin, x1 = std::max(x0 + 1, w - 1 - margin), barTop = h + margin;
  auto xOf = [&](double t) { return x0 + int(std::lround(t * (x1 - x0))); };
  for (int x = x0; x <= x1; ++x)
    for (int y = 0; y < barH; ++y) cv.set(x, barTop + y, ramp(double(x - x0) / (x1 - x0)));
  for (const Marker& m : markers) {  // a notch through the bar and a stem above it
    const int x = xOf(m.position);
    for (int y = -margin + 1; y < barH; ++y)
      for (int s = 0; s < scale; ++s) cv.set(x + s, barTop + y, m.colour);
  }
  // ticks and, where they fit without overlapping, labels
  int lastEnd = -1000;
  for (const Tick& t : ticks) {
    const int x = xOf(t.position);
    for (int y = 0; y < tickH; ++y)
      for (int s = 0; s < scale; ++s) cv.set(x + s, barTop + barH + y, Rgb8{220, 220, 220});
    const int tw = int(t.label.size()) * 4 * scale - scale;
    int lx = std::clamp(x - tw / 2, 0, std::max(0, w - tw));
    if (lx > lastEnd + 2 * scale && lx + tw <= w) {
      cv.text(lx, barTop + barH + tickH + 1, t.label, scale, Rgb8{220, 220, 220});
      lastEnd = lx + tw;
    }
  }
  writePng(path, cv.toImage(), {{"Software", "libclouds cloudcheck"}});
}

}  // namespace

void writeErrorHeatmap(const std::filesystem::path& path, const CheckReport& report) {
  std::vector<Tick> ticks;
  for (int d = -5; d <= 0; ++d) ticks.push_back({(d + 5) / 5.0, d == 0 ? "1" : "1E" + std::to_string(d)});
  const std::vector<Marker> markers = {{logPosition(report.thresholds.warn), Rgb8{255, 230, 0}},
                                       {logPosition(report.thresholds.fail), Rgb8{255, 40, 40}}};
  writeMap(path, report.width, report.height, report.errorMap, logPosition, ticks, markers);
}

void writeFlipHeatmap(const std::filesystem::path& path, const CheckReport& report) {
  if (!report.flipComputed) throw Error("cannot write FLIP map '" + path.string() + "': FLIP was not computed");
  std::vector<Tick> ticks;
  // (".1" .. ".9" built from characters: GCC 12 misreports "." + std::to_string(k) as an
  // overlapping memcpy, a known -Wrestrict false positive)
  for (int k = 0; k <= 10; ++k)
    ticks.push_back({k / 10.0, k == 0 ? "0" : k == 10 ? "1" : std::string{'.', char('0' + k)}});
  writeMap(path, report.width, report.height, report.flipMap, [](double v) { return std::clamp(v, 0.0, 1.0); }, ticks,
           {});
}

}  // namespace clouds
