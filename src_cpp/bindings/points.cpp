// points.cpp: SegmentPoint / FacePoint Python types and point-argument parsing (points.hpp).
#include "bindings/points.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "bindings/registry.hpp"
#include "core/point_store.hpp"

namespace py = pybind11;

namespace incremesh {
namespace py_points {

std::string format_double(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

void check_point_coord(const char* fn, long long i, int k, double x) {
  const StoreStatus s = PointStore::check_value(x);
  if (s == StoreStatus::NonFinite)
    throw py::value_error(std::string(fn) + ": point " + std::to_string(i) + " coordinate " + std::to_string(k) +
                          " is " + format_double(x) + "; coordinates must be finite");
  if (s == StoreStatus::OutOfRange)
    throw py::value_error(std::string(fn) + ": point " + std::to_string(i) + " coordinate " + std::to_string(k) +
                          " is " + format_double(x) + ", outside the accepted range |x| <= 2**100");
}

PointArray checked_points(const py::object& points, int dim, const char* fn) {
  PointArray a = PointArray::ensure(points);
  if (!a || a.ndim() != 2 || a.shape(1) != dim) {
    PyErr_Clear();
    throw py::value_error(std::string(fn) + ": points must be an (n, " + std::to_string(dim) + ") array of floats");
  }
  const double* x = a.data();
  const py::ssize_t n = a.shape(0);
  for (py::ssize_t i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) check_point_coord(fn, static_cast<long long>(i), k, x[i * dim + k]);
  return a;
}

bool parse_order(const std::string& order) {
  if (order == "given") return true;
  if (order == "brio") return false;
  throw py::value_error("order must be 'brio' or 'given', got '" + order + "'");
}

namespace {
const auto fmt = format_double;

py::tuple tuple_of(const double* x, int dim) {
  py::tuple t(dim);
  for (int i = 0; i < dim; ++i) t[static_cast<size_t>(i)] = py::float_(x[i]);
  return t;
}
}  // namespace

void check_param(double x, const char* fn, const char* name) {
  const StoreStatus s = PointStore::check_value(x);
  if (s == StoreStatus::NonFinite)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' is " + fmt(x) + "; it must be finite");
  if (s == StoreStatus::OutOfRange)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' is " + fmt(x) +
                          ", outside the accepted range |x| <= 2**100");
}

int parse_coords(py::handle h, const char* fn, const char* name, double* out, int dim) {
  py::array_t<double, py::array::c_style | py::array::forcecast> arr;
  try {
    arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
    arr = py::array_t<double, py::array::c_style | py::array::forcecast>();
  }
  if (!arr || arr.ndim() != 1 || (arr.shape(0) != 2 && arr.shape(0) != 3)) {
    PyErr_Clear();
    throw py::value_error(std::string(fn) + ": argument '" + name +
                          "' must be a point: a sequence of 2 or 3 floats, a SegmentPoint or a FacePoint (got " +
                          std::string(py::str(py::repr(h))) + ")");
  }
  const int n = static_cast<int>(arr.shape(0));
  if (dim != -1 && n != dim)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' has " + std::to_string(n) +
                          " coordinates, expected " + std::to_string(dim));
  const double* d = arr.data();
  for (int i = 0; i < n; ++i) {
    const StoreStatus s = PointStore::check_value(d[i]);
    if (s == StoreStatus::NonFinite)
      throw py::value_error(std::string(fn) + ": argument '" + name + "' coordinate " + std::to_string(i) +
                            " is " + fmt(d[i]) + "; coordinates must be finite");
    if (s == StoreStatus::OutOfRange)
      throw py::value_error(std::string(fn) + ": argument '" + name + "' coordinate " + std::to_string(i) +
                            " is " + fmt(d[i]) + ", outside the accepted range |x| <= 2**100");
    out[i] = d[i];
  }
  return n;
}

Arg parse_point(py::handle h, const char* fn, const char* name) {
  if (py::isinstance<SegmentPointObj>(h)) {
    const auto& s = h.cast<const SegmentPointObj&>();
    return {s.def, s.dim};
  }
  if (py::isinstance<FacePointObj>(h)) {
    const auto& f = h.cast<const FacePointObj&>();
    return {f.def, f.dim};
  }
  double x[3] = {0, 0, 0};
  const int n = parse_coords(h, fn, name, x);
  return {PointDef::input(x, n), n};
}

namespace {

SegmentPointObj make_segment(py::handle a, py::handle b, double t) {
  double A[3], B[3];
  const int na = parse_coords(a, "SegmentPoint", "a", A);
  parse_coords(b, "SegmentPoint", "b", B, na);
  check_param(t, "SegmentPoint", "t");
  return {PointDef::segment(A, B, t, na), na};
}

FacePointObj make_face(py::handle o, py::handle p, py::handle q, double u, double v) {
  double O[3], P[3], Q[3];
  const int n = parse_coords(o, "FacePoint", "o", O);
  parse_coords(p, "FacePoint", "p", P, n);
  parse_coords(q, "FacePoint", "q", Q, n);
  check_param(u, "FacePoint", "u");
  check_param(v, "FacePoint", "v");
  return {PointDef::face(O, P, Q, u, v, n), n};
}

bool same(const double* x, const double* y, int n) {
  for (int i = 0; i < n; ++i)
    if (!(x[i] == y[i])) return false;
  return true;
}

void register_types(py::module_& m) {
  py::class_<SegmentPointObj>(m, "SegmentPoint", R"doc(
The exact point a + t (b - a) on the segment from a to b (2D or 3D).

a and b are input points (sequences of floats), t a float. The position is exact: predicates
evaluate it from (a, b, t) without rounding; `approx` is a rounding for display and output.
)doc")
      .def(py::init(&make_segment), py::arg("a"), py::arg("b"), py::arg("t"))
      .def_property_readonly("a", [](const SegmentPointObj& s) { return tuple_of(s.def.a, s.dim); })
      .def_property_readonly("b", [](const SegmentPointObj& s) { return tuple_of(s.def.b, s.dim); })
      .def_property_readonly("t", [](const SegmentPointObj& s) { return s.def.t; })
      .def_property_readonly("dim", [](const SegmentPointObj& s) { return s.dim; })
      .def_property_readonly("approx", [](const SegmentPointObj& s) { return tuple_of(s.def.x, s.dim); })
      .def("__eq__",
           [](const SegmentPointObj& s, py::object other) {
             if (!py::isinstance<SegmentPointObj>(other)) return false;
             const auto& o = other.cast<const SegmentPointObj&>();
             return s.dim == o.dim && same(s.def.a, o.def.a, s.dim) && same(s.def.b, o.def.b, s.dim) &&
                    s.def.t == o.def.t;
           })
      .def("__hash__",
           [](const SegmentPointObj& s) {
             return py::hash(py::make_tuple(tuple_of(s.def.a, s.dim), tuple_of(s.def.b, s.dim), s.def.t));
           })
      .def("__repr__",
           [](const SegmentPointObj& s) {
             return "SegmentPoint(" + std::string(py::str(tuple_of(s.def.a, s.dim))) + ", " +
                    std::string(py::str(tuple_of(s.def.b, s.dim))) + ", " + std::string(py::str(py::float_(s.def.t))) +
                    ")";
           })
      .def(py::pickle(
          [](const SegmentPointObj& s) {
            return py::make_tuple(tuple_of(s.def.a, s.dim), tuple_of(s.def.b, s.dim), s.def.t);
          },
          [](py::tuple st) { return make_segment(st[0], st[1], st[2].cast<double>()); }));

  py::class_<FacePointObj>(m, "FacePoint", R"doc(
The exact point o + u (p - o) + v (q - o) on the plane of o, p, q.

o, p, q are input points (sequences of floats), u and v floats. Four FacePoints of one frame
are exactly coplanar; `approx` is a rounding for display and output.
)doc")
      .def(py::init(&make_face), py::arg("o"), py::arg("p"), py::arg("q"), py::arg("u"), py::arg("v"))
      .def_property_readonly("o", [](const FacePointObj& f) { return tuple_of(f.def.o, f.dim); })
      .def_property_readonly("p", [](const FacePointObj& f) { return tuple_of(f.def.p, f.dim); })
      .def_property_readonly("q", [](const FacePointObj& f) { return tuple_of(f.def.q, f.dim); })
      .def_property_readonly("u", [](const FacePointObj& f) { return f.def.u; })
      .def_property_readonly("v", [](const FacePointObj& f) { return f.def.v; })
      .def_property_readonly("dim", [](const FacePointObj& f) { return f.dim; })
      .def_property_readonly("approx", [](const FacePointObj& f) { return tuple_of(f.def.x, f.dim); })
      .def("__eq__",
           [](const FacePointObj& f, py::object other) {
             if (!py::isinstance<FacePointObj>(other)) return false;
             const auto& g = other.cast<const FacePointObj&>();
             return f.dim == g.dim && same(f.def.o, g.def.o, f.dim) && same(f.def.p, g.def.p, f.dim) &&
                    same(f.def.q, g.def.q, f.dim) && f.def.u == g.def.u && f.def.v == g.def.v;
           })
      .def("__hash__",
           [](const FacePointObj& f) {
             return py::hash(py::make_tuple(tuple_of(f.def.o, f.dim), tuple_of(f.def.p, f.dim),
                                            tuple_of(f.def.q, f.dim), f.def.u, f.def.v));
           })
      .def("__repr__",
           [](const FacePointObj& f) {
             return "FacePoint(" + std::string(py::str(tuple_of(f.def.o, f.dim))) + ", " +
                    std::string(py::str(tuple_of(f.def.p, f.dim))) + ", " +
                    std::string(py::str(tuple_of(f.def.q, f.dim))) + ", " + std::string(py::str(py::float_(f.def.u))) +
                    ", " + std::string(py::str(py::float_(f.def.v))) + ")";
           })
      .def(py::pickle(
          [](const FacePointObj& f) {
            return py::make_tuple(tuple_of(f.def.o, f.dim), tuple_of(f.def.p, f.dim), tuple_of(f.def.q, f.dim),
                                  f.def.u, f.def.v);
          },
          [](py::tuple st) {
            return make_face(st[0], st[1], st[2], st[3].cast<double>(), st[4].cast<double>());
          }));
}

BindingRegistrar reg("0_points", &register_types);

}  // namespace


}  // namespace py_points
}  // namespace incremesh
