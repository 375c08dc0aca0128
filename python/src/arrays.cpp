// Checking the arrays Python hands in: float32, C order, the expected shape; a message that
// names the argument otherwise (numpy would silently convert, which hides a float64 batch
// costing a copy, or a (3, N) array read as (N, 3)).
#include <algorithm>
#include <climits>
#include <cstdint>
#include <string>

#include "bindings.h"

namespace clouds::python {

namespace {
std::string shapeText(const AnyArrayStrided& a) {
  std::string s = "(";
  for (size_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void requireFloat32(const AnyArrayStrided& a, const char* what) {
  if (a.dtype() != nb::dtype<float>())
    throw nb::type_error((std::string(what) + " must be a float32 array (numpy.float32), got another dtype; "
                          "convert it with .astype(numpy.float32)").c_str());
}

bool cContiguous(const AnyArrayStrided& a) {
  int64_t expected = 1;
  for (size_t i = a.ndim(); i-- > 0;) {
    if (a.shape(i) != 1 && a.stride(i) != expected) return false;
    expected *= int64_t(a.shape(i));
  }
  return true;
}
}  // namespace

Columns columnsOf(const AnyArrayStrided& a, const char* what) {
  requireFloat32(a, what);
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw nb::value_error((std::string(what) + " must have shape (N, 3), got " + shapeText(a)).c_str());
  if (!cContiguous(a))
    throw nb::value_error((std::string(what) + " must be C-contiguous (numpy.ascontiguousarray)").c_str());
  const size_t n = a.shape(0);
  const float* v = static_cast<const float*>(a.data());
  Columns c{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
  for (size_t i = 0; i < n; ++i) c.x[i] = v[3 * i], c.y[i] = v[3 * i + 1], c.z[i] = v[3 * i + 2];
  return c;
}

const float* floatsOf(const AnyArrayStrided& a, size_t count, const char* what) {
  requireFloat32(a, what);
  if (a.size() != count)
    throw nb::value_error((std::string(what) + " has " + std::to_string(a.size()) + " values, expected " +
                           std::to_string(count)).c_str());
  if (!cContiguous(a))
    throw nb::value_error((std::string(what) + " must be C-contiguous (numpy.ascontiguousarray)").c_str());
  return static_cast<const float*>(a.data());
}

std::vector<int> intsOf(const AnyArrayStrided& a, const char* what) {
  const bool i32 = a.dtype() == nb::dtype<int32_t>(), i64 = a.dtype() == nb::dtype<int64_t>();
  if (!i32 && !i64) throw nb::type_error((std::string(what) + " must be an int32 or int64 array").c_str());
  if (a.ndim() != 1) throw nb::value_error((std::string(what) + " must have shape (N,), got " + shapeText(a)).c_str());
  std::vector<int> out(a.shape(0));
  for (size_t i = 0; i < out.size(); ++i) {
    const int64_t at = a.stride(0) * int64_t(i);
    const int64_t v = i32 ? static_cast<const int32_t*>(a.data())[at] : static_cast<const int64_t*>(a.data())[at];
    // beyond int's range: a value the library then refuses as outside the cloud image
    out[i] = int(std::clamp<int64_t>(v, INT32_MIN, INT32_MAX));
  }
  return out;
}

}  // namespace clouds::python
