// delaunay2d_bindings.cpp: incremesh._core.delaunay2d and triangulate_in_plane_raw.
//
// Thin: check the arrays (each bad coordinate named by point and axis), build a PointStore,
// run delaunay2d_ids with the GIL released, map statuses to ValueError naming the points.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

#include "bindings/points.hpp"
#include "bindings/registry.hpp"
#include "core/point_store.hpp"
#include "delaunay/delaunay2d.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::object finish(const char* fn, const Delaunay2DResult& r, bool merge, int n) {
  switch (r.status) {
    case Delaunay2DStatus::Ok:
      break;
    case Delaunay2DStatus::TooFewPoints:
      throw py::value_error(std::string(fn) + ": need at least 3 points, got " + std::to_string(n));
    case Delaunay2DStatus::AllCollinear:
      throw py::value_error(std::string(fn) + ": all " + std::to_string(n) +
                            " points are collinear (need 3 non-collinear points)");
    case Delaunay2DStatus::Duplicate:
      throw py::value_error(std::string(fn) + ": point " + std::to_string(r.bad_b) + " duplicates point " +
                            std::to_string(r.bad_a) + " (pass merge_duplicates=True to merge them)");
    case Delaunay2DStatus::NotCoplanar:
      throw py::value_error(std::string(fn) + ": point " + std::to_string(r.bad_a) +
                            " is not exactly coplanar with the first non-collinear triple");
  }
  const py::ssize_t m = static_cast<py::ssize_t>(r.triangles.size() / 3);
  py::array_t<int64_t> tris({m, static_cast<py::ssize_t>(3)});
  auto t = tris.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < m; ++i)
    for (int k = 0; k < 3; ++k) t(i, k) = r.triangles[static_cast<size_t>(3 * i + k)];
  if (!merge) return std::move(tris);
  py::array_t<int64_t> map(static_cast<py::ssize_t>(r.index_map.size()));
  auto mm = map.mutable_unchecked<1>();
  for (size_t i = 0; i < r.index_map.size(); ++i) mm(static_cast<py::ssize_t>(i)) = r.index_map[i];
  return py::make_tuple(tris, map);
}

py::object py_delaunay2d(const py::object& points, const std::string& order, bool merge_duplicates) {
  const char* fn = "delaunay2d";
  const bool given = py_points::parse_order(order);
  Arr a = Arr::ensure(points);
  if (!a || a.ndim() != 2 || a.shape(1) != 2) {
    PyErr_Clear();
    throw py::value_error("delaunay2d: points must be an (n, 2) array of floats");
  }
  const int n = static_cast<int>(a.shape(0));
  auto v = a.unchecked<2>();
  PointStore store(2);
  store.reserve(n);
  std::vector<int32_t> ids(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x[2] = {v(i, 0), v(i, 1)};
    py_points::check_point_coord(fn, i, 0, x[0]);
    py_points::check_point_coord(fn, i, 1, x[1]);
    ids[i] = store.add_input(x);
  }
  Delaunay2DResult r;
  {
    py::gil_scoped_release nogil;
    r = delaunay2d_ids(store, ids, given, merge_duplicates);
  }
  return finish(fn, r, merge_duplicates, n);
}

// kinds[i]: 0 input (defs row = x), 1 segment (a, b, t), 2 face (o, p, q, u, v).
// defs: (n, 11) rows: [x0..x2 | a/o 0..2, b/p 0..2, q 0..2 ... ] laid out as
//   input:   defs[i, 0:3]
//   segment: defs[i, 0:3] = a, defs[i, 3:6] = b, params[i, 0] = t
//   face:    defs[i, 0:3] = o, defs[i, 3:6] = p, defs[i, 6:9] = q, params[i, 0:2] = (u, v)
py::object py_triangulate_in_plane(const py::array_t<int64_t>& kinds, const py::object& defs_o,
                                   const py::object& params_o, const std::string& order, bool merge_duplicates) {
  const char* fn = "triangulate_in_plane";
  const bool given = py_points::parse_order(order);
  Arr defs = Arr::ensure(defs_o), params = Arr::ensure(params_o);
  const int n = static_cast<int>(kinds.shape(0));
  if (!defs || defs.ndim() != 2 || defs.shape(0) != n || defs.shape(1) != 9 || !params || params.ndim() != 2 ||
      params.shape(0) != n || params.shape(1) != 2)
    throw py::value_error("triangulate_in_plane: internal argument shapes are wrong");
  auto k = kinds.unchecked<1>();
  auto d = defs.unchecked<2>();
  auto q = params.unchecked<2>();
  PointStore store(3);
  std::vector<int32_t> ids(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int nd = k(i) == 0 ? 3 : (k(i) == 1 ? 6 : 9);
    for (int c = 0; c < nd; ++c) py_points::check_point_coord(fn, i, c % 3, d(i, c));
    double P[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) P[r][c] = d(i, 3 * r + c);
    if (k(i) == 0) {
      ids[i] = store.add_input(P[0]);
    } else if (k(i) == 1) {
      const int ia = store.add_input(P[0]), ib = store.add_input(P[1]);
      ids[i] = store.add_segment_point(ia, ib, q(i, 0));
    } else {
      const int io = store.add_input(P[0]), ip = store.add_input(P[1]), iq = store.add_input(P[2]);
      ids[i] = store.add_face_point(io, ip, iq, q(i, 0), q(i, 1));
    }
  }
  Delaunay2DResult r;
  {
    py::gil_scoped_release nogil;
    r = delaunay2d_ids(store, ids, given, merge_duplicates);
  }
  return finish(fn, r, merge_duplicates, n);
}

// Test hook: run Triangulation2D::is_valid(level) after building; returns its message.
std::string py_delaunay2d_is_valid(const py::object& points, const std::string& order, int level, int corrupt) {
  Arr a = Arr::ensure(points);
  if (!a || a.ndim() != 2 || a.shape(1) != 2) throw py::value_error("points must be (n, 2)");
  const int n = static_cast<int>(a.shape(0));
  auto v = a.unchecked<2>();
  PointStore store(2);
  std::vector<int32_t> ids(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x[2] = {v(i, 0), v(i, 1)};
    py_points::check_point_coord("delaunay2d", i, 0, x[0]);
    py_points::check_point_coord("delaunay2d", i, 1, x[1]);
    ids[i] = store.add_input(x);
  }
  Delaunay2DResult r = delaunay2d_ids(store, ids, py_points::parse_order(order), true, 0, level, corrupt);
  if (r.status != Delaunay2DStatus::Ok) finish("delaunay2d", r, true, n);
  return r.invalid;
}

void register_delaunay2d(py::module_& m) {
  m.def("_delaunay2d_is_valid", &py_delaunay2d_is_valid, py::arg("points"), py::arg("order"), py::arg("level"), py::arg("corrupt") = 0);
  m.def("delaunay2d", &py_delaunay2d, py::arg("points"), py::kw_only(), py::arg("order") = "brio",
        py::arg("merge_duplicates") = false,
        "Exact Delaunay triangulation (open circumcircles) of (n, 2) points: (m, 3) ccw int64 triangles.");
  m.def("triangulate_in_plane_raw", &py_triangulate_in_plane, py::arg("kinds"), py::arg("defs"),
        py::arg("params"), py::kw_only(), py::arg("order") = "brio", py::arg("merge_duplicates") = false,
        "Internal: in-plane Delaunay triangulation of exactly coplanar 3D point definitions.");
}

incremesh::BindingRegistrar reg_delaunay2d("delaunay2d", &register_delaunay2d);

}  // namespace
}  // namespace incremesh
