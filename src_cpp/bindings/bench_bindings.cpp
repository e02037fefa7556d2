// bench_bindings.cpp: incremesh._core._bench, timing loops for bench/bench_predicates.py.
//
// Predicate overhead must be measured in C++ (a Python call costs more than a predicate).
// Each loop runs our staged predicate and a plain double determinant -- the same polynomial
// from formulas.hpp evaluated in double, compiled with the same flags in the same unit --
// over the same tuples, and returns both times. Not part of the public API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>

#include "bindings/registry.hpp"
#include "predicates/formulas.hpp"
#include "predicates/predicates.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

using Clock = std::chrono::steady_clock;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline int sgn(double x) { return (x > 0) - (x < 0); }

template <int N, class Ours, class Plain>
py::dict run(const Array& pts, int repeat, Ours ours, Plain plain) {
  if (pts.ndim() != 3 || pts.shape(1) != N || pts.shape(2) != 3)
    throw py::value_error("expected an (n, " + std::to_string(N) + ", 3) array");
  const auto n = static_cast<size_t>(pts.shape(0));
  const double* p = pts.data();
  long long sum_ours = 0, sum_plain = 0, agree = 0;
  double t_ours = 1e300, t_plain = 1e300;
  for (int r = 0; r < repeat; ++r) {
    // Alternate which runs first to cancel cache warm-up effects.
    auto t0 = Clock::now();
    long long s = 0;
    for (size_t i = 0; i < n; ++i) s += plain(p + i * N * 3);
    auto t1 = Clock::now();
    long long s2 = 0;
    for (size_t i = 0; i < n; ++i) s2 += ours(p + i * N * 3);
    auto t2 = Clock::now();
    t_plain = std::min(t_plain, std::chrono::duration<double>(t1 - t0).count());
    t_ours = std::min(t_ours, std::chrono::duration<double>(t2 - t1).count());
    sum_plain = s;
    sum_ours = s2;
  }
  for (size_t i = 0; i < n; ++i) agree += (ours(p + i * N * 3) == plain(p + i * N * 3));
  py::dict d;
  d["n"] = n;
  d["t_ours"] = t_ours;
  d["t_plain"] = t_plain;
  d["sum_ours"] = sum_ours;
  d["sum_plain"] = sum_plain;
  d["agree_with_plain"] = agree;
  return d;
}

void register_bench(py::module_& m) {
  py::module_ b = m.def_submodule("_bench", "timing loops for bench/ (not public API)");
  b.def(
      "orient3d",
      [](const Array& pts, int repeat) {
        return run<4>(
            pts, repeat, [](const double* q) { return orient3d(q, q + 3, q + 6, q + 9); },
            [](const double* q) { return sgn(formulas::orient3d_expr(q, q + 3, q + 6, q + 9)); });
      },
      py::arg("points"), py::arg("repeat") = 3);
  b.def(
      "insphere",
      [](const Array& pts, int repeat) {
        return run<5>(
            pts, repeat, [](const double* q) { return insphere_pos(q, q + 3, q + 6, q + 9, q + 12); },
            [](const double* q) { return -sgn(formulas::insphere_expr(q, q + 3, q + 6, q + 9, q + 12)); });
      },
      py::arg("points"), py::arg("repeat") = 3);
  b.def(
      "orient3d_static",
      [](const Array& pts, int repeat, double extent) {
        const StaticBounds sb = static_bounds_for_extent(extent);
        return run<4>(
            pts, repeat, [&sb](const double* q) { return orient3d_static(sb, q, q + 3, q + 6, q + 9); },
            [](const double* q) { return sgn(formulas::orient3d_expr(q, q + 3, q + 6, q + 9)); });
      },
      py::arg("points"), py::arg("repeat") = 3, py::arg("extent") = 1.0);
  b.def(
      "insphere_static",
      [](const Array& pts, int repeat, double extent) {
        const StaticBounds sb = static_bounds_for_extent(extent);
        return run<5>(
            pts, repeat, [&sb](const double* q) { return insphere_pos_static(sb, q, q + 3, q + 6, q + 9, q + 12); },
            [](const double* q) { return -sgn(formulas::insphere_expr(q, q + 3, q + 6, q + 9, q + 12)); });
      },
      py::arg("points"), py::arg("repeat") = 3, py::arg("extent") = 1.0);
  b.def(
      "insphere_general",
      [](const Array& pts, int repeat) {
        return run<5>(
            pts, repeat, [](const double* q) { return insphere(q, q + 3, q + 6, q + 9, q + 12); },
            [](const double* q) {
              return -sgn(formulas::insphere_expr(q, q + 3, q + 6, q + 9, q + 12)) *
                     sgn(formulas::orient3d_expr(q, q + 3, q + 6, q + 9));
            });
      },
      py::arg("points"), py::arg("repeat") = 3);
}

BindingRegistrar reg("9_bench", &register_bench);

}  // namespace
}  // namespace incremesh
