// Frame ranges and numbered output names (frame_range.h).
#include "frame_range.h"

#include <cctype>
#include <cstdint>
#include <limits>

#include "clouds/error.h"

namespace cloudrender {

namespace {

/// A (possibly negative) decimal integer at s[i], advancing i; false if there is none.
bool readInt(const std::string& s, size_t& i, long long& out) {
  const size_t start = i;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  const size_t digits = i;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
  if (i == digits || i - digits > 9) return false;  // no digits, or absurdly many
  out = std::stoll(s.substr(start, i - start));
  return true;
}

}  // namespace

std::vector<int> FrameRange::frames() const {
  std::vector<int> f;
  for (long long n = first; n <= last; n += step) f.push_back(int(n));
  return f;
}

FrameRange parseFrameRange(const std::string& text, const std::string& what) {
  auto bad = [&](const std::string& why) {
    return clouds::Error(what + ": expected FIRST, FIRST-LAST or FIRST-LASTxSTEP (e.g. 1-240x2), got \"" + text + "\"" +
                         (why.empty() ? "" : ": " + why));
  };
  size_t i = 0;
  long long a = 0, b = 0, step = 1;
  if (!readInt(text, i, a)) throw bad("");
  b = a;
  if (i < text.size()) {
    if (text[i] != '-') throw bad("");
    ++i;
    if (!readInt(text, i, b)) throw bad("");
    if (i < text.size()) {
      if (text[i] != 'x' && text[i] != 'X') throw bad("");
      ++i;
      if (!readInt(text, i, step)) throw bad("");
      if (i != text.size()) throw bad("");
    }
  }
  if (b < a) throw bad("the last frame is before the first");
  if (step < 1) throw bad("the step must be at least 1");
  if ((b - a) / step + 1 > 1000000) throw bad("more than a million frames");
  return {int(a), int(b), int(step)};
}

bool hasFramePlaceholder(const std::string& pattern) { return pattern.find('#') != std::string::npos; }

std::string expandFramePattern(const std::string& pattern, int frame, const std::string& what) {
  const size_t start = pattern.find('#');
  if (start == std::string::npos) return pattern;
  size_t end = start;
  while (end < pattern.size() && pattern[end] == '#') ++end;
  if (pattern.find('#', end) != std::string::npos)
    throw clouds::Error(what + ": \"" + pattern + "\" has more than one run of '#' (one marks the frame number)");
  // zero-padded to the run's length, however long (a fixed buffer cut long runs short, and
  // with them the frame number); the magnitude in 64 bits, where -INT_MIN fits
  std::string digits = std::to_string(frame < 0 ? -int64_t(frame) : int64_t(frame));
  if (digits.size() < end - start) digits.insert(0, end - start - digits.size(), '0');
  return pattern.substr(0, start) + (frame < 0 ? "-" : "") + digits + pattern.substr(end);
}

}  // namespace cloudrender
