// The --crop box (crop_box.h).
#include "crop_box.h"

#include <charconv>

#include "clouds/error.h"

namespace cloudrender {

clouds::RenderOptions::PixelBox parseCropBox(const std::string& text, int width, int height) {
  // Four decimal ints and nothing else: from_chars refuses a number past int (sscanf's %d
  // wrapped it, so 4294967306 read as 10) and reads to the end of the string, not to a NUL.
  int v[4];
  const char* p = text.data();
  const char* const end = p + text.size();
  bool ok = true;
  for (int i = 0; i < 4 && ok; ++i) {
    if (i > 0) ok = p != end && *p++ == ',';
    if (!ok) break;
    const std::from_chars_result r = std::from_chars(p, end, v[i]);
    ok = r.ec == std::errc();
    p = r.ptr;
  }
  if (!ok || p != end)
    throw clouds::Error("--crop: expected X0,Y0,X1,Y1 (pixels, row 0 = top), got \"" + text + "\"");
  const clouds::RenderOptions::PixelBox crop{v[0], v[1], v[2], v[3]};
  if (crop.empty() || crop.x0 < 0 || crop.y0 < 0 || crop.x1 > width || crop.y1 > height)
    throw clouds::Error("--crop: " + text + " is not a box inside the " + std::to_string(width) + "x" +
                        std::to_string(height) + " frame");
  return crop;
}

}  // namespace cloudrender
