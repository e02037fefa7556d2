// arrays.hpp: std::vector -> numpy copies for the bindings' results (one and two dimensional),
// shared by the mesh2d and mesh3d bindings.
#pragma once

#include <pybind11/numpy.h>

#include <algorithm>
#include <vector>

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

}  // namespace arrays
}  // namespace incremesh
