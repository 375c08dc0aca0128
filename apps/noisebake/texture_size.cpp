// `--alto-size WxH` (texture_size.h).
#include "texture_size.h"

#include <regex>

#include "clouds/error.h"

namespace noisebake {

TextureSize parseTextureSize(const std::string& text) {
  static const std::regex re("([0-9]{1,5})x([0-9]{1,5})");
  std::smatch m;
  if (!std::regex_match(text, m, re)) throw clouds::Error("expected WxH, e.g. 1024x512, got '" + text + "'");
  const TextureSize s{std::stoi(m[1]), std::stoi(m[2])};
  if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
    throw clouds::Error("W and H must be in [1, 16384], got '" + text + "'");
  return s;
}

}  // namespace noisebake
