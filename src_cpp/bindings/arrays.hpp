// arrays.hpp: std::vector -> numpy arrays for the bindings' results (one and two dimensional),
// shared by the mesh2d and mesh3d bindings: copies (with a type conversion), or a hand-over of
// the vector's own storage when the element type is already numpy's.
#pragma once

#include <pybind11/numpy.h>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "core/shared_array.hpp"

namespace incremesh {
namespace arrays {

// A 1D array of v's values (element type S, converted from T).
template <class T, class S = T>
pybind11::array_t<S> arr1(const std::vector<T>& v) {
  pybind11::array_t<S> a(static_cast<pybind11::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A (v.size() / cols, cols) array of v's values, row-major.
template <class T, class S = T>
pybind11::array_t<S> arr2(const std::vector<T>& v, int cols) {
  pybind11::array_t<S> a({static_cast<pybind11::ssize_t>(v.size() / cols), static_cast<pybind11::ssize_t>(cols)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The same without a copy: the array takes over v's storage (v is left empty).
template <class T>
pybind11::array_t<T> take(std::vector<T>&& v, int cols = 0) {
  auto* held = new std::vector<T>(std::move(v));
  pybind11::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  const auto n = static_cast<pybind11::ssize_t>(held->size());
  if (cols == 0) return pybind11::array_t<T>({n}, held->data(), owner);
  return pybind11::array_t<T>({n / cols, static_cast<pybind11::ssize_t>(cols)}, held->data(), owner);
}

// A (a.size() / cols, cols) array over a's storage, which it keeps alive (no copy).
template <class T>
pybind11::array_t<T> shared(const SharedArray<T>& a, int cols) {
  const pybind11::ssize_t rows = static_cast<pybind11::ssize_t>(a.size() / cols);
  if (a.data() == nullptr) return pybind11::array_t<T>({rows, static_cast<pybind11::ssize_t>(cols)});
  auto* held = new std::shared_ptr<void>(a.owner());
  pybind11::capsule owner(held, [](void* p) { delete static_cast<std::shared_ptr<void>*>(p); });
  return pybind11::array_t<T>({rows, static_cast<pybind11::ssize_t>(cols)}, a.data(), owner);
}

}  // namespace arrays
}  // namespace incremesh
