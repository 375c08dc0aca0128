// Small hand-made plates for the comparison tests.
#pragma once
#include <cstddef>

#include "clouds/check.h"

namespace clouds::testing {

/// A w x h plate whose every channel is v.
inline CheckPlate constantPlate(int w, int h, float v) {
  CheckPlate p;
  p.width = w, p.height = h;
  p.rgba.assign(size_t(w) * h * 4, v);
  return p;
}

/// Channel c of pixel (x, y), row 0 = top.
inline float& at(CheckPlate& p, int x, int y, int c) { return p.rgba[(size_t(y) * p.width + x) * 4 + c]; }
inline float at(const CheckPlate& p, int x, int y, int c) { return p.rgba[(size_t(y) * p.width + x) * 4 + c]; }

}  // namespace clouds::testing
