// A 2D texture's size on noisebake's command line: `--alto-size WxH`.
#pragma once
#include <string>

namespace noisebake {

struct TextureSize {
  int width = 0, height = 0;
};

/// Parse "WxH", W and H decimal in [1, 16384]. Throws clouds::Error saying what is expected.
TextureSize parseTextureSize(const std::string& text);

}  // namespace noisebake
