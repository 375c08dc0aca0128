// Frame ranges and numbered output names in the conventions of render command lines:
// `--range 1-240`, `--range 1-240x2` (every second frame), `--range 7`, and `#` padding in
// the output name (`plate.####.exr` is plate.0007.exr for frame 7).
#pragma once
#include <string>
#include <vector>

namespace cloudrender {

struct FrameRange {
  int first = 0, last = 0, step = 1;
  /// The frames in order: first, first + step, ... up to last.
  std::vector<int> frames() const;
};

/// Parse "A", "A-B" or "A-BxS" (A <= B, S >= 1; A and B may be negative: "-5-5"). Throws
/// clouds::Error naming `what` and the text on anything else.
FrameRange parseFrameRange(const std::string& text, const std::string& what = "--range");

/// Whether `pattern` has a run of '#' (the frame number's place).
bool hasFramePlaceholder(const std::string& pattern);
/// The pattern with its (single) run of '#' replaced by the frame number, zero-padded to the
/// run's length (a negative number keeps its sign in front: -007). Throws clouds::Error naming
/// `what` if the pattern has more than one run.
std::string expandFramePattern(const std::string& pattern, int frame, const std::string& what = "--output");

}  // namespace cloudrender
