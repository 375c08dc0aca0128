// The box of `--crop X0,Y0,X1,Y1`: a part of the frame in pixels, [X0, X1) x [Y0, Y1), row 0
// the top one (clouds::RenderOptions::crop).
#pragma once
#include <string>

#include "clouds/renderer.h"

namespace cloudrender {

/// Parse "X0,Y0,X1,Y1" and check that it is a non-empty box inside a width x height frame.
/// Throws clouds::Error naming --crop and the text on anything else.
clouds::RenderOptions::PixelBox parseCropBox(const std::string& text, int width, int height);

}  // namespace cloudrender
