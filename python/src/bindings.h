// The Python module's shared pieces: one bind function per concept of the public API, and
// how arrays cross between numpy and libclouds (without a copy where the API allows it).
#pragma once
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include <clouds/textures.h>

namespace clouds::python {

namespace nb = nanobind;

/// A numpy array that owns a moved-in vector: the capsule deletes it with the last view, so a
/// plate's or a bake's buffer reaches Python without a copy.
template <class T>
nb::ndarray<nb::numpy, T> ownedArray(std::vector<T>&& values, std::initializer_list<size_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(owned->data(), shape, owner);
}

/// A read-only view of any array, never converted: dtype and shape are checked by hand so
/// that a wrong one gets a message naming the argument rather than nanobind's overload list.
using AnyArrayStrided = nb::ndarray<nb::ro>;

/// Columns x, y, z of a float32 C-contiguous (N, 3) array (the API takes structure of arrays).
/// Throws TypeError on another dtype, ValueError on another shape or layout, naming `what`.
struct Columns {
  std::vector<float> x, y, z;
  size_t size() const { return x.size(); }
};
Columns columnsOf(const AnyArrayStrided& a, const char* what);
/// A float32 C-contiguous array of `count` values (any shape), or a TypeError/ValueError naming `what`.
const float* floatsOf(const AnyArrayStrided& a, size_t count, const char* what);
/// An integer array (any integer dtype) of `count` values as ints, or an error naming `what`.
std::vector<int> intsOf(const AnyArrayStrided& a, const char* what);

/// The Python object of a texture set: a share of the immutable set, so that a render or a
/// query made from it keeps it alive on its own.
struct Textures {
  std::shared_ptr<const TextureSet> set;
};

/// The textures a scene's render or query reads: the given set, or the scene's own loaded.
std::shared_ptr<const TextureSet> texturesOr(const nb::object& textures, const Scene& scene);

void bindScene(nb::module_& m);
void bindTextures(nb::module_& m);
void bindRender(nb::module_& m);
void bindQuery(nb::module_& m);
void bindNoise(nb::module_& m);
void bindCheck(nb::module_& m);

}  // namespace clouds::python
