// predicates_bindings.cpp: incremesh._core.predicates and the constructions.
//
// Thin: parse and check arguments (points.hpp), call the predicate layer, return an int.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "bindings/points.hpp"
#include "bindings/registry.hpp"
#include "predicates/constructions.hpp"
#include "predicates/predicates.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

using py_points::Arg;
using py_points::parse_point;

void require_dim(const Arg& a, int dim, const char* fn, const char* name) {
  if (a.dim != dim)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' is a " + std::to_string(a.dim) +
                          "D point, expected " + std::to_string(dim) + "D");
}

int py_orient2d(py::handle a, py::handle b, py::handle c) {
  const char* fn = "orient2d";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c");
  require_dim(A, 2, fn, "a");
  require_dim(B, 2, fn, "b");
  require_dim(C, 2, fn, "c");
  return orient2d(A.def, B.def, C.def);
}

int py_orient3d(py::handle a, py::handle b, py::handle c, py::handle d) {
  const char* fn = "orient3d";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c"),
      D = parse_point(d, fn, "d");
  require_dim(A, 3, fn, "a");
  require_dim(B, 3, fn, "b");
  require_dim(C, 3, fn, "c");
  require_dim(D, 3, fn, "d");
  return orient3d(A.def, B.def, C.def, D.def);
}

int py_incircle(py::handle a, py::handle b, py::handle c, py::handle d) {
  const char* fn = "incircle";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c"),
      D = parse_point(d, fn, "d");
  require_dim(A, 2, fn, "a");
  require_dim(B, 2, fn, "b");
  require_dim(C, 2, fn, "c");
  require_dim(D, 2, fn, "d");
  return incircle(A.def, B.def, C.def, D.def);
}

int py_insphere(py::handle a, py::handle b, py::handle c, py::handle d, py::handle e) {
  const char* fn = "insphere";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c"),
      D = parse_point(d, fn, "d"), E = parse_point(e, fn, "e");
  require_dim(A, 3, fn, "a");
  require_dim(B, 3, fn, "b");
  require_dim(C, 3, fn, "c");
  require_dim(D, 3, fn, "d");
  require_dim(E, 3, fn, "e");
  return insphere(A.def, B.def, C.def, D.def, E.def);
}

int py_encroaches_segment(py::handle a, py::handle b, py::handle p) {
  const char* fn = "encroaches_segment";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), P = parse_point(p, fn, "p");
  require_dim(B, A.dim, fn, "b");
  require_dim(P, A.dim, fn, "p");
  return encroaches_segment(A.dim, A.def, B.def, P.def);
}

int py_encroaches_triangle(py::handle a, py::handle b, py::handle c, py::handle p) {
  const char* fn = "encroaches_triangle";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c"),
      P = parse_point(p, fn, "p");
  require_dim(A, 3, fn, "a");
  require_dim(B, 3, fn, "b");
  require_dim(C, 3, fn, "c");
  require_dim(P, 3, fn, "p");
  return encroaches_triangle(A.def, B.def, C.def, P.def);
}

int py_orient2d_projected(py::handle a, py::handle b, py::handle c, int axis) {
  const char* fn = "orient2d_projected";
  if (axis < 0 || axis > 2)
    throw py::value_error(std::string(fn) + ": argument 'axis' must be 0, 1 or 2 (got " + std::to_string(axis) + ")");
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c");
  require_dim(A, 3, fn, "a");
  require_dim(B, 3, fn, "b");
  require_dim(C, 3, fn, "c");
  return orient2d_projected(A.def, B.def, C.def, axis);
}

py::dict py_stats() {
  py::dict d;
  for (int i = 0; i < static_cast<int>(Pred::Count); ++i) {
    const Pred p = static_cast<Pred>(i);
    py::dict e;
    e["calls"] = static_cast<uint64_t>(pred_stats(p).calls);
    e["exact"] = static_cast<uint64_t>(pred_stats(p).exact);
    d[pred_name(p)] = e;
  }
  return d;
}

py::tuple tuple_of(const double* x, int dim) {
  py::tuple t(dim);
  for (int i = 0; i < dim; ++i) t[static_cast<size_t>(i)] = py::float_(x[i]);
  return t;
}

py::object py_circumcenter(py::args pts, bool return_error) {
  const char* fn = "circumcenter";
  if (pts.size() != 3 && pts.size() != 4)
    throw py::value_error("circumcenter: give 3 points of a triangle (2D) or 4 points of a tetrahedron (3D)");
  const char* names[4] = {"a", "b", "c", "d"};
  Arg P[4];
  for (size_t i = 0; i < pts.size(); ++i) P[i] = parse_point(pts[i], fn, names[i]);
  const int dim = pts.size() == 3 ? 2 : 3;
  for (size_t i = 0; i < pts.size(); ++i) require_dim(P[i], dim, fn, names[i]);
  double out[3], err = 0;
  const bool ok = dim == 2 ? circumcenter_2d(P[0].def, P[1].def, P[2].def, out, &err)
                           : circumcenter_3d(P[0].def, P[1].def, P[2].def, P[3].def, out, &err);
  if (!ok)
    throw py::value_error(std::string("circumcenter: the ") + (dim == 2 ? "triangle is collinear" : "tetrahedron is flat") +
                          " (or too close to it for a bounded double result)");
  py::tuple c = tuple_of(out, dim);
  if (return_error) return py::make_tuple(c, err);
  return std::move(c);
}

py::object py_facet_circumcenter(py::handle a, py::handle b, py::handle c, py::handle o, py::handle p, py::handle q,
                                 bool return_error) {
  const char* fn = "facet_circumcenter";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c");
  require_dim(A, 3, fn, "a");
  require_dim(B, 3, fn, "b");
  require_dim(C, 3, fn, "c");
  double O[3], P[3], Q[3];
  py_points::parse_coords(o, fn, "o", O, 3);
  py_points::parse_coords(p, fn, "p", P, 3);
  py_points::parse_coords(q, fn, "q", Q, 3);
  double u = 0, v = 0, err = 0;
  if (!facet_circumcenter(A.def, B.def, C.def, O, P, Q, &u, &v, &err))
    throw py::value_error("facet_circumcenter: triangle abc is collinear or the frame o, p, q is degenerate");
  py_points::check_param(u, fn, "u (result)");
  py_points::check_param(v, fn, "v (result)");
  py::object fp = py::module_::import("incremesh._core").attr("FacePoint")(tuple_of(O, 3), tuple_of(P, 3),
                                                                          tuple_of(Q, 3), u, v);
  if (return_error) return py::make_tuple(fp, err);
  return fp;
}

py::tuple py_midpoint_param(double t0, double t1) {
  py_points::check_param(t0, "segment_midpoint", "t0");
  py_points::check_param(t1, "segment_midpoint", "t1");
  double err = 0;
  const double t = segment_midpoint_param(t0, t1, &err);
  return py::make_tuple(t, err);
}

void register_predicates(py::module_& m) {
  py::module_ p = m.def_submodule("predicates", "Exact geometric predicates (see incremesh.predicates)");
  p.def("orient2d", &py_orient2d, py::arg("a"), py::arg("b"), py::arg("c"));
  p.def("orient3d", &py_orient3d, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"));
  p.def("incircle", &py_incircle, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"));
  p.def("insphere", &py_insphere, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"), py::arg("e"));
  p.def("encroaches_segment", &py_encroaches_segment, py::arg("a"), py::arg("b"), py::arg("p"));
  p.def("encroaches_triangle", &py_encroaches_triangle, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("p"));
  p.def("orient2d_projected", &py_orient2d_projected, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("axis"));
  p.def("stats", &py_stats);
  p.def("reset_stats", &reset_pred_stats);
  p.attr("MAX_ABS") = kMaxAbs;

  m.def("circumcenter", &py_circumcenter, py::kw_only(), py::arg("return_error") = false);
  m.def("facet_circumcenter", &py_facet_circumcenter, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("o"),
        py::arg("p"), py::arg("q"), py::kw_only(), py::arg("return_error") = false);
  m.def("_segment_midpoint_param", &py_midpoint_param, py::arg("t0"), py::arg("t1"));
}

BindingRegistrar reg("1_predicates", &register_predicates);

}  // namespace
}  // namespace incremesh
