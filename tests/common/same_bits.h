// Bit-for-bit equality of float arrays (NaN payloads and signed zeros included), for the
// tests that promise the same bits: across ISAs, threads, tiles, reused plates, file round trips.
#pragma once
#include <cstring>
#include <vector>

namespace clouds::test {

/// a and b have the same length and the same bytes (empty arrays are equal; memcmp is never
/// handed their null data pointers).
inline bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

}  // namespace clouds::test
