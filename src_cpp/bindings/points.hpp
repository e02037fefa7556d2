// points.hpp: Python-facing point arguments (shared by every binding file).
//
// A point argument is a sequence of 2 or 3 floats (an input point) or one of the exact
// implicit point objects SegmentPoint / FacePoint. parse_point checks the door conditions
// of the predicate layer (finite, |x| <= 2^100) and raises ValueError naming the function,
// the argument and the coordinate otherwise.
#pragma once

#include <pybind11/pybind11.h>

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

}  // namespace py_points
}  // namespace incremesh
