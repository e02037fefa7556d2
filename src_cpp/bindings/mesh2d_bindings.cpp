// mesh2d_bindings.cpp: incremesh._core.mesh2d_raw, the binding of the 2D mesher.
//
// Thin: numpy arrays in, a dict of numpy arrays out; the mesher runs with the GIL released;
// each bad-input status becomes a ValueError naming the offending vertex / segment / seed.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "bindings/arrays.hpp"
#include "bindings/points.hpp"
#include "bindings/registry.hpp"
#include "mesh2d/mesh2d.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IArr = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;

const auto fmt = py_points::format_double;

[[noreturn]] void raise(const Mesh2DInput& in, const Mesh2DOutput& o) {
  const int a = o.bad_a, b = o.bad_b;
  auto seg = [&](int s) {
    return "segment " + std::to_string(s) + " (" + std::to_string(in.segments[2 * s]) + ", " +
           std::to_string(in.segments[2 * s + 1]) + ")";
  };
  switch (o.status) {
    case Mesh2DStatus::NonFinite:
      throw py::value_error("mesh2d: vertex " + std::to_string(a) + " coordinate " + std::to_string(b) + " is " +
                            fmt(in.xy[2 * a + b]) + "; coordinates must be finite");
    case Mesh2DStatus::OutOfRange:
      throw py::value_error("mesh2d: vertex " + std::to_string(a) + " coordinate " + std::to_string(b) + " is " +
                            fmt(in.xy[2 * a + b]) + ", outside the accepted range |x| <= 2**100");
    case Mesh2DStatus::TooFewPoints:
      throw py::value_error("mesh2d: need at least 3 vertices, got " + std::to_string(a));
    case Mesh2DStatus::AllCollinear:
      throw py::value_error("mesh2d: all vertices are collinear; there is no 2D domain");
    case Mesh2DStatus::DuplicateVertex:
      throw py::value_error("mesh2d: vertex " + std::to_string(b) + " duplicates vertex " + std::to_string(a));
    case Mesh2DStatus::BadSegmentIndex:
      throw py::value_error("mesh2d: " + seg(a) + " refers to a vertex that does not exist");
    case Mesh2DStatus::DegenerateSegment:
      throw py::value_error("mesh2d: " + seg(a) + " has the same vertex at both ends");
    case Mesh2DStatus::DuplicateSegment:
      throw py::value_error("mesh2d: " + seg(b) + " duplicates " + seg(a));
    case Mesh2DStatus::SegmentThroughVertex:
      throw py::value_error("mesh2d: " + seg(a) + " passes through vertex " + std::to_string(b));
    case Mesh2DStatus::SegmentsCross:
      throw py::value_error("mesh2d: " + seg(a) + " crosses " + seg(b));
    case Mesh2DStatus::BadSeed:
      throw py::value_error("mesh2d: hole/region seed " + std::to_string(a) + " has a non-finite or out-of-range coordinate");
    default:
      throw py::value_error("mesh2d: invalid input");
  }
}

using arrays::arr1;
using arrays::arr2;

py::dict py_mesh2d(const py::object& vertices, const py::object& segments, const py::object& holes,
                   const py::object& regions, double max_radius_edge, double max_area, int64_t max_steiner,
                   double time_limit, double small_angle, bool convex_hull, bool offcenters, bool self_check,
                   bool rounded_points) {
  Arr V = Arr::ensure(vertices);
  if (!V || V.ndim() != 2 || V.shape(1) != 2) {
    PyErr_Clear();
    throw py::value_error("mesh2d: vertices must be an (n, 2) array of floats");
  }
  IArr S = IArr::ensure(segments);
  if (!S || S.ndim() != 2 || S.shape(1) != 2) {
    PyErr_Clear();
    throw py::value_error("mesh2d: segments must be an (m, 2) array of vertex indices");
  }
  Arr H = Arr::ensure(holes), R = Arr::ensure(regions);
  if (!H || H.ndim() != 2 || H.shape(1) != 2) throw py::value_error("mesh2d: holes must be an (h, 2) array");
  if (!R || R.ndim() != 2 || R.shape(1) != 4)
    throw py::value_error("mesh2d: regions must be an (r, 4) array of (x, y, attribute, max_area)");
  Mesh2DInput in;
  in.xy.assign(V.data(), V.data() + V.size());
  in.segments.resize(static_cast<size_t>(S.size()));
  for (py::ssize_t i = 0; i < S.size(); ++i) {
    const int64_t x = S.data()[i];
    in.segments[static_cast<size_t>(i)] = (x < 0 || x > 0x7fffffff) ? -1 : static_cast<int32_t>(x);
  }
  in.holes.assign(H.data(), H.data() + H.size());
  for (py::ssize_t r = 0; r < R.shape(0); ++r) {
    const double* q = R.data() + 4 * r;
    in.regions.push_back({q[0], q[1], q[2], q[3]});
  }
  Mesh2DOptions opt;
  opt.max_radius_edge = max_radius_edge;
  opt.max_area = max_area;
  opt.max_steiner = max_steiner;
  opt.time_limit = time_limit;
  opt.small_angle_deg = small_angle;
  opt.convex_hull = convex_hull;
  opt.offcenters = offcenters;
  opt.self_check = self_check;
  opt.rounded_points = rounded_points;
  Mesh2DOutput out;
  {
    py::gil_scoped_release nogil;
    mesh2d(in, opt, &out);
  }
  if (out.status != Mesh2DStatus::Ok) raise(in, out);
  py::dict d;
  d["vertices"] = arr2<double>(out.xy, 2);
  d["triangles"] = arr2<int32_t, int64_t>(out.triangles, 3);
  d["vertex_kind"] = arr1(out.kind);
  d["vertex_segment"] = arr1<int32_t, int64_t>(out.vseg);
  d["vertex_segment_ab"] = arr2<int32_t, int64_t>(out.vseg_ab, 2);
  d["vertex_segment_s"] = arr1(out.vseg_s);
  d["vertex_segment_t"] = arr1(out.vseg_t);
  d["segments"] = arr2<int32_t, int64_t>(out.segments, 2);
  d["subsegments"] = arr2<int32_t, int64_t>(out.subsegments, 2);
  d["subsegment_ids"] = arr1<int32_t, int64_t>(out.subsegment_ids);
  d["triangle_region"] = arr1<int32_t, int64_t>(out.tri_region);
  d["triangle_attribute"] = arr1(out.tri_attribute);
  d["unrefined"] = arr1<int32_t, int64_t>(out.unrefined);
  d["unrefined_reason"] = arr1(out.unrefined_reason);
  d["complete"] = out.complete;
  d["stop_reason"] = out.stop_reason;
  py::dict s;
  const Mesh2DStats& t = out.stats;
  s["input_vertices"] = t.input_vertices;
  s["segment_vertices"] = t.segment_vertices;
  s["interior_vertices"] = t.interior_vertices;
  s["provisional_attempts"] = t.provisional_attempts;
  s["provisional_aborts"] = t.provisional_aborts;
  s["queue_pushes"] = t.queue_pushes;
  s["queue_stale"] = t.queue_stale;
  s["remarks"] = t.remarks;
  s["unsplittable_segments"] = t.unsplittable_segments;
  s["small_angle_pairs"] = t.small_angle_pairs;
  s["acute_vertices"] = t.acute_vertices;
  s["predicate_calls"] = t.predicate_calls;
  s["predicate_exact"] = t.predicate_exact;
  s["inexact_steiner"] = t.inexact_steiner;
  s["rounded_points"] = rounded_points;
  s["seconds"] = t.seconds;
  s["self_check"] = t.self_check;
  d["stats"] = s;
  return d;
}

void register_mesh2d(py::module_& m) {
  m.def("mesh2d_raw", &py_mesh2d, py::arg("vertices"), py::arg("segments"), py::arg("holes"), py::arg("regions"),
        py::arg("max_radius_edge"), py::arg("max_area"), py::arg("max_steiner"), py::arg("time_limit"),
        py::arg("small_angle"), py::arg("convex_hull"), py::arg("offcenters"), py::arg("self_check") = false,
        py::arg("rounded_points") = false,
        "Internal: the 2D mesher; use incremesh.mesh2d. rounded_points is benchmark only: every Steiner point "
        "rounded to doubles and taken as exact; the mesh is not exactly conforming.");
}

incremesh::BindingRegistrar reg_mesh2d("mesh2d", &register_mesh2d);

}  // namespace
}  // namespace incremesh
