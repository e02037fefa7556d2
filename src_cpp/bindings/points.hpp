// points.hpp: Python-facing point arguments (shared by every binding file).
//
// A point argument is a sequence of 2 or 3 floats (an input point) or one of the exact
// implicit point objects SegmentPoint / FacePoint. parse_point checks the door conditions
// of the predicate layer (finite, |x| <= 2^100) and raises ValueError naming the function,
// the argument and the coordinate otherwise.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "predicates/predicates.hpp"

namespace incremesh {
namespace py_points {

struct SegmentPointObj {
  PointDef def;
  int dim;
};
struct FacePointObj {
  PointDef def;
  int dim;
};

struct Arg {
  PointDef def;
  int dim;
};

// Raises pybind11::value_error on bad input.
Arg parse_point(pybind11::handle h, const char* fn, const char* name);
// Parses a sequence of `dim` (2 or 3; -1 = either) floats into out; same checks.
int parse_coords(pybind11::handle h, const char* fn, const char* name, double* out, int dim = -1);
void check_param(double x, const char* fn, const char* name);

// Shared by the array-taking bindings (kernels, meshers):
using PointArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;
// A double with all 17 significant digits, for messages.
std::string format_double(double x);
// Raises ValueError "<fn>: point <i> coordinate <k> is <x>; ..." unless x is accepted.
void check_point_coord(const char* fn, long long i, int k, double x);
// `points` as a contiguous (n, dim) float64 array with every coordinate checked.
PointArray checked_points(const pybind11::object& points, int dim, const char* fn);
// "given" -> true, "brio" -> false, anything else raises ValueError.
bool parse_order(const std::string& order);

}  // namespace py_points
}  // namespace incremesh
