// Exhaustive checks over a float interval, for the kernels' math on a domain small enough to
// enumerate (a few binades: tens of millions of values).
#pragma once
#include <cstdint>
#include <cstring>

namespace clouds::test {

/// fn(x) for every float x in [a, b], in increasing order; a and b positive and finite.
template <class Fn>
void forEveryFloat(float a, float b, Fn&& fn) {
  uint32_t lo, hi;
  std::memcpy(&lo, &a, 4);
  std::memcpy(&hi, &b, 4);
  for (uint32_t bits = lo; bits <= hi; ++bits) {
    float x;
    std::memcpy(&x, &bits, 4);
    fn(x);
  }
}

}  // namespace clouds::test
