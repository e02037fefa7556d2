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

// A point argument of a fixed dimension (parse_point, then require_dim).
Arg point_arg(py::handle h, int dim, const char* fn, const char* name) {
  Arg a = parse_point(h, fn, name);
  require_dim(a, dim, fn, name);
  return a;
}

int py_orient2d(py::handle a, py::handle b, py::handle c) {
  const char* fn = "orient2d";
  const Arg A = point_arg(a, 2, fn, "a");
  const Arg B = point_arg(b, 2, fn, "b");
  const Arg C = point_arg(c, 2, fn, "c");
  return orient2d(A.def, B.def, C.def);
}

int py_orient3d(py::handle a, py::handle b, py::handle c, py::handle d) {
  const char* fn = "orient3d";
  const Arg A = point_arg(a, 3, fn, "a");
  const Arg B = point_arg(b, 3, fn, "b");
  const Arg C = point_arg(c, 3, fn, "c");
  const Arg D = point_arg(d, 3, fn, "d");
  return orient3d(A.def, B.def, C.def, D.def);
}

int py_incircle(py::handle a, py::handle b, py::handle c, py::handle d) {
  const char* fn = "incircle";
  const Arg A = point_arg(a, 2, fn, "a");
  const Arg B = point_arg(b, 2, fn, "b");
  const Arg C = point_arg(c, 2, fn, "c");
  const Arg D = point_arg(d, 2, fn, "d");
  return incircle(A.def, B.def, C.def, D.def);
}

int py_insphere(py::handle a, py::handle b, py::handle c, py::handle d, py::handle e) {
  const char* fn = "insphere";
  const Arg A = point_arg(a, 3, fn, "a");
  const Arg B = point_arg(b, 3, fn, "b");
  const Arg C = point_arg(c, 3, fn, "c");
  const Arg D = point_arg(d, 3, fn, "d");
  const Arg E = point_arg(e, 3, fn, "e");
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
  const Arg A = point_arg(a, 3, fn, "a");
  const Arg B = point_arg(b, 3, fn, "b");
  const Arg C = point_arg(c, 3, fn, "c");
  const Arg P = point_arg(p, 3, fn, "p");
  return encroaches_triangle(A.def, B.def, C.def, P.def);
}

int py_orient2d_projected(py::handle a, py::handle b, py::handle c, int axis) {
  const char* fn = "orient2d_projected";
  if (axis < 0 || axis > 2)
    throw py::value_error(std::string(fn) + ": argument 'axis' must be 0, 1 or 2 (got " + std::to_string(axis) + ")");
  const Arg A = point_arg(a, 3, fn, "a");
  const Arg B = point_arg(b, 3, fn, "b");
  const Arg C = point_arg(c, 3, fn, "c");
  return orient2d_projected(A.def, B.def, C.def, axis);
}

double check_bound(double bound, const char* fn) {
  if (!std::isfinite(bound) || !(bound > 0))
    throw py::value_error(std::string(fn) + ": argument 'bound' must be a finite number > 0 (got " +
                          std::to_string(bound) + ")");
  return bound;
}

int py_radius_edge_over(py::handle a, py::handle b, py::handle c, py::handle d, double bound) {
  const char* fn = "radius_edge_over";
  const Arg A = point_arg(a, 3, fn, "a");
  const Arg B = point_arg(b, 3, fn, "b");
  const Arg C = point_arg(c, 3, fn, "c");
  const Arg D = point_arg(d, 3, fn, "d");
  return radius_edge_over(A.def, B.def, C.def, D.def, check_bound(bound, fn));
}

int py_volume_over(py::handle a, py::handle b, py::handle c, py::handle d, double bound) {
  const char* fn = "volume_over";
  const Arg A = point_arg(a, 3, fn, "a");
  const Arg B = point_arg(b, 3, fn, "b");
  const Arg C = point_arg(c, 3, fn, "c");
  const Arg D = point_arg(d, 3, fn, "d");
  return volume_over(A.def, B.def, C.def, D.def, check_bound(bound, fn));
}

int py_triangle_radius_edge_over(py::handle a, py::handle b, py::handle c, double bound) {
  const char* fn = "triangle_radius_edge_over";
  Arg A = parse_point(a, fn, "a"), B = parse_point(b, fn, "b"), C = parse_point(c, fn, "c");
  require_dim(B, A.dim, fn, "b");
  require_dim(C, A.dim, fn, "c");
  return triangle_radius_edge_over(A.dim, A.def, B.def, C.def, check_bound(bound, fn));
}

int py_area_over(py::handle a, py::handle b, py::handle c, double bound) {
  const char* fn = "area_over";
  const Arg A = point_arg(a, 2, fn, "a");
  const Arg B = point_arg(b, 2, fn, "b");
  const Arg C = point_arg(c, 2, fn, "c");
  return area_over(A.def, B.def, C.def, check_bound(bound, fn));
}

py::dict py_stats() {
  py::dict d;
  for (int i = 0; i < static_cast<int>(Pred::Count); ++i) {
    const Pred p = static_cast<Pred>(i);
    py::dict e;
    e["calls"] = static_cast<uint64_t>(pred_stats(p).calls);
    e["exact"] = static_cast<uint64_t>(pred_stats(p).exact);
    e["dd"] = static_cast<uint64_t>(pred_stats(p).dd);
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

// Docstrings: the sign convention of each predicate (the table of predicates.hpp, for Python
// users), with examples that tests/test_predicate_docs.py runs as doctests.
#define IM_POINTS_NOTE                                                                        \
  "Points are sequences of floats or exact implicit points (SegmentPoint, FacePoint); the\n" \
  "sign is exact for their exact positions. Coordinates must be finite with |x| <= MAX_ABS\n" \
  "= 2**100, else ValueError names the argument and the coordinate."

const char* const DOC_ORIENT2D =
    "Orientation of three 2D points: the sign of det[b - a; c - a].\n\n"
    "+1 if a, b, c are counterclockwise (c left of the directed line ab), -1 if clockwise,\n"
    "0 if they are collinear (exactly).\n\n" IM_POINTS_NOTE
    "\n\n>>> orient2d((0, 0), (1, 0), (0, 1))\n1\n>>> orient2d((0, 0), (0, 1), (1, 0))\n-1\n"
    ">>> orient2d((0, 0), (1, 1), (3, 3))\n0\n";

const char* const DOC_ORIENT3D =
    "Orientation of four 3D points: the sign of det[b - a; c - a; d - a] (rows).\n\n"
    "+1 if d lies on the side of the plane abc from which a, b, c appear counterclockwise\n"
    "(the tetrahedron abcd is positively oriented), -1 on the other side, 0 if the four\n"
    "points are coplanar (exactly). Note: the opposite of Shewchuk's orient3d sign.\n\n" IM_POINTS_NOTE
    "\n\n>>> orient3d((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1))\n1\n"
    ">>> orient3d((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, -1))\n-1\n"
    ">>> orient3d((0, 0, 0), (1, 0, 0), (0, 1, 0), (5, 7, 0))\n0\n";

const char* const DOC_INCIRCLE =
    "Is d inside the circle through a, b, c (2D)?\n\n"
    "+1 if d is strictly inside the circle, -1 if strictly outside, 0 if on it (the disc is\n"
    "open), for either orientation of a, b, c. 0 also when a, b, c are collinear (no circle).\n\n"
    IM_POINTS_NOTE
    "\n\n>>> incircle((0, 0), (2, 0), (0, 2), (1, 1))\n1\n"
    ">>> incircle((0, 0), (0, 2), (2, 0), (1, 1))\n1\n"
    ">>> incircle((0, 0), (2, 0), (0, 2), (2, 2))\n0\n"
    ">>> incircle((0, 0), (2, 0), (0, 2), (3, 3))\n-1\n";

const char* const DOC_INSPHERE =
    "Is e inside the sphere through a, b, c, d (3D)?\n\n"
    "+1 if e is strictly inside the sphere, -1 if strictly outside, 0 if on it (the ball is\n"
    "open), for either orientation of a, b, c, d. 0 also when a, b, c, d are coplanar.\n\n"
    IM_POINTS_NOTE
    "\n\n>>> insphere((0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 2), (0.5, 0.5, 0.5))\n1\n"
    ">>> insphere((9, 0, 0), (0, 9, 0), (0, 0, 9), (1, 4, 8), (-4, 8, -1))\n0\n"
    ">>> insphere((0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 2), (3, 3, 3))\n-1\n";

const char* const DOC_ENCROACHES_SEGMENT =
    "Does p encroach the segment ab, i.e. lie in its diametral ball (2D or 3D)?\n\n"
    "The sign of -(p - a).(p - b): +1 if p is strictly inside the ball whose diameter is ab,\n"
    "0 on its sphere (a right angle at p: not an encroachment), -1 outside.\n\n" IM_POINTS_NOTE
    "\n\n>>> encroaches_segment((0, 0), (2, 0), (1, 0.5))\n1\n"
    ">>> encroaches_segment((0, 0), (2, 0), (1, 1))\n0\n"
    ">>> encroaches_segment((0, 0, 0), (2, 0, 0), (1, 2, 0))\n-1\n";

const char* const DOC_ENCROACHES_TRIANGLE =
    "Does p encroach the triangle abc (3D), i.e. lie in its diametral ball?\n\n"
    "+1 if p is strictly inside the smallest ball whose sphere passes through a, b, c (centred\n"
    "at their circumcentre, in their plane), 0 on that sphere or when a, b, c are collinear,\n"
    "-1 outside. For p in the plane of abc this is the in-circle test inside the plane.\n\n"
    IM_POINTS_NOTE
    "\n\n>>> encroaches_triangle((0, 0, 0), (2, 0, 0), (0, 2, 0), (1, 1, 0.5))\n1\n"
    ">>> encroaches_triangle((0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0))\n0\n"
    ">>> encroaches_triangle((0, 0, 0), (2, 0, 0), (0, 2, 0), (1, 1, 2))\n-1\n";

const char* const DOC_ORIENT2D_PROJECTED =
    "orient2d of three 3D points with coordinate `axis` dropped (the other two kept in order).\n\n"
    "axis 0 keeps (y, z), 1 keeps (x, z), 2 keeps (x, y). +1 counterclockwise, -1 clockwise,\n"
    "0 collinear in that projection; exact, so exactly coplanar points (e.g. FacePoints of one\n"
    "frame) are oriented consistently inside their face. ValueError if axis is not 0, 1 or 2.\n\n"
    IM_POINTS_NOTE
    "\n\n>>> orient2d_projected((0, 0, 5), (1, 0, 6), (0, 1, 7), 2)\n1\n"
    ">>> orient2d_projected((0, 0, 5), (1, 0, 6), (0, 1, 7), 0)\n-1\n";

const char* const DOC_RADIUS_EDGE_OVER =
    "The mesher's quality bound on a tetrahedron (3D): is its radius-edge ratio over `bound`?\n\n"
    "+1 if the circumradius R exceeds bound times the shortest edge l, -1 if R < bound * l, 0\n"
    "if R = bound * l exactly. A flat tetrahedron (infinite R) is +1. `bound` must be a finite\n"
    "number > 0, else ValueError.\n\n" IM_POINTS_NOTE
    "\n\n>>> radius_edge_over((0, 0, 0), (2, 0, 0), (0, 3, 0), (0, 0, 6), 1.75)\n0\n"
    ">>> radius_edge_over((0, 0, 0), (2, 0, 0), (0, 3, 0), (0, 0, 6), 2.0)\n-1\n"
    ">>> radius_edge_over((0, 0, 0), (2, 0, 0), (0, 3, 0), (1, 1, 0), 100.0)\n1\n";

const char* const DOC_VOLUME_OVER =
    "The mesher's size bound on a tetrahedron (3D): is its volume over `bound`?\n\n"
    "+1 if |volume| > bound, -1 if below, 0 if equal (exactly). `bound` must be a finite number\n"
    "> 0, else ValueError.\n\n" IM_POINTS_NOTE
    "\n\n>>> volume_over((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 3), 0.5)\n0\n"
    ">>> volume_over((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 3), 0.25)\n1\n"
    ">>> volume_over((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 3), 1.0)\n-1\n";

const char* const DOC_TRIANGLE_RADIUS_EDGE_OVER =
    "The meshers' quality bound on a triangle (2D, or 3D: a facet's triangle): is its\n"
    "radius-edge ratio over `bound`?\n\n"
    "+1 if the circumradius R exceeds bound times the shortest edge l, -1 if R < bound * l, 0\n"
    "if equal (exactly). A degenerate triangle (collinear points, infinite R) is +1. The three\n"
    "points have the same dimension, 2 or 3. `bound` must be a finite number > 0, else\n"
    "ValueError.\n\n" IM_POINTS_NOTE
    "\n\n>>> triangle_radius_edge_over((0, 0), (8, 0), (0, 15), 1.0625)\n0\n"
    ">>> triangle_radius_edge_over((0, 0, 1), (8, 0, 1), (0, 15, 1), 1.0)\n1\n"
    ">>> triangle_radius_edge_over((0, 0), (2, 0), (1, 1.5), 1.0)\n-1\n";

const char* const DOC_AREA_OVER =
    "The 2D mesher's size bound on a triangle: is its area over `bound`?\n\n"
    "+1 if |area| > bound, -1 if below, 0 if equal (exactly). `bound` must be a finite number\n"
    "> 0, else ValueError.\n\n" IM_POINTS_NOTE
    "\n\n>>> area_over((0, 0), (2, 0), (0, 3), 3.0)\n0\n"
    ">>> area_over((0, 0), (2, 0), (0, 3), 2.5)\n1\n"
    ">>> area_over((0, 0), (0, 3), (2, 0), 4.0)\n-1\n";

#undef IM_POINTS_NOTE

void register_predicates(py::module_& m) {
  py::module_ p = m.def_submodule("predicates", "Exact geometric predicates (see incremesh.predicates)");
  p.def("orient2d", &py_orient2d, py::arg("a"), py::arg("b"), py::arg("c"), DOC_ORIENT2D);
  p.def("orient3d", &py_orient3d, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"), DOC_ORIENT3D);
  p.def("incircle", &py_incircle, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"), DOC_INCIRCLE);
  p.def("insphere", &py_insphere, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"), py::arg("e"),
        DOC_INSPHERE);
  p.def("encroaches_segment", &py_encroaches_segment, py::arg("a"), py::arg("b"), py::arg("p"),
        DOC_ENCROACHES_SEGMENT);
  p.def("encroaches_triangle", &py_encroaches_triangle, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("p"),
        DOC_ENCROACHES_TRIANGLE);
  p.def("orient2d_projected", &py_orient2d_projected, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("axis"),
        DOC_ORIENT2D_PROJECTED);
  p.def("radius_edge_over", &py_radius_edge_over, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"),
        py::arg("bound"), DOC_RADIUS_EDGE_OVER);
  p.def("volume_over", &py_volume_over, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("d"), py::arg("bound"),
        DOC_VOLUME_OVER);
  p.def("triangle_radius_edge_over", &py_triangle_radius_edge_over, py::arg("a"), py::arg("b"), py::arg("c"),
        py::arg("bound"), DOC_TRIANGLE_RADIUS_EDGE_OVER);
  p.def("area_over", &py_area_over, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("bound"), DOC_AREA_OVER);
  p.def("stats", &py_stats, "Per predicate: {'calls': n, 'exact': m, 'dd': k} since the last reset_stats().");
  p.def("reset_stats", &reset_pred_stats, "Set every predicate's counters to 0.");
  p.attr("MAX_ABS") = kMaxAbs;

  m.def("circumcenter", &py_circumcenter, py::kw_only(), py::arg("return_error") = false);
  m.def("facet_circumcenter", &py_facet_circumcenter, py::arg("a"), py::arg("b"), py::arg("c"), py::arg("o"),
        py::arg("p"), py::arg("q"), py::kw_only(), py::arg("return_error") = false);
  m.def("_segment_midpoint_param", &py_midpoint_param, py::arg("t0"), py::arg("t1"));
}

BindingRegistrar reg("1_predicates", &register_predicates);

}  // namespace
}  // namespace incremesh
