// mesh3d_bindings.cpp: incremesh._core.mesh3d_raw and mesh3d_defaults, the binding of the 3D
// mesher (mesh3d/mesh3d.hpp: Section 4 of Miller-Pav-Walkington, Figures 6 and 7).
//
// Thin: numpy arrays in, a dict of numpy arrays out; the mesher runs with the GIL released.
// Facets come flattened (CSR): polygon p of the input is poly_vertices[poly_ptr[p]:poly_ptr[p+1]],
// facet f is polygons facet_ptr[f]:facet_ptr[f+1] and its hole points are rows
// facet_hole_ptr[f]:facet_hole_ptr[f+1] of facet_holes. A bad input is not raised here: the
// dict then holds only the PlcStatus name (plc_status_name, the same names the plc binding
// returns), the message and the element ids, and the Python layer raises the named exception
// from the one table of incremesh.plc. Hole and region seeds are checked here (finite, within
// the predicates' range), under the same status names.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bindings/arrays.hpp"
#include "bindings/points.hpp"
#include "bindings/plc_dicts.hpp"
#include "bindings/registry.hpp"
#include "core/point_store.hpp"
#include "mesh3d/mesh3d.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IArr = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;

Arr float_rows(const py::object& x, int cols, const char* what) {
  Arr a = Arr::ensure(x);
  if (!a || a.ndim() != 2 || a.shape(1) != cols) {
    PyErr_Clear();
    throw py::value_error(std::string("mesh3d_raw: ") + what + " must be an (k, " + std::to_string(cols) +
                          ") array of floats");
  }
  return a;
}

IArr int_vector(const py::object& x, const char* what) {
  IArr a = IArr::ensure(x);
  if (!a || a.ndim() != 1) {
    PyErr_Clear();
    throw py::value_error(std::string("mesh3d_raw: ") + what + " must be a 1-D array of integers");
  }
  return a;
}

// A CSR offset array: starts at 0, non-decreasing, ends at `total`.
void check_ptr(const IArr& ptr, int64_t total, const char* what) {
  const int64_t* p = ptr.data();
  const py::ssize_t n = ptr.size();
  bool ok = n >= 1 && p[0] == 0 && p[n - 1] == total;
  for (py::ssize_t i = 1; ok && i < n; ++i) ok = p[i] >= p[i - 1];
  if (!ok) throw py::value_error(std::string("mesh3d_raw: ") + what + " is not a valid offset array");
}

int32_t to_index(int64_t x) { return (x < INT32_MIN || x > INT32_MAX) ? INT32_MIN : static_cast<int32_t>(x); }

// A seed coordinate or region value the predicates cannot take, as the plc binding's statuses.
bool bad_value(double x, const std::string& what, PlcResult* r) {
  const StoreStatus s = PointStore::check_value(x);
  if (s == StoreStatus::Ok) return false;
  r->status = s == StoreStatus::NonFinite ? PlcStatus::NonFinite : PlcStatus::OutOfRange;
  r->message = what + " is " + py_points::format_double(x) +
               (s == StoreStatus::NonFinite ? "; it must be finite" : ", outside the accepted range |x| <= 2**100");
  return true;
}

PlcResult check_seeds(const Mesh3DInput& in) {
  PlcResult r;
  const char* axis[3] = {"x", "y", "z"};
  for (size_t h = 0; h < in.holes.size(); ++h)
    if (bad_value(in.holes[h], "volume hole " + std::to_string(h / 3) + " coordinate " + axis[h % 3], &r)) {
      r.element = static_cast<int32_t>(h / 3);
      return r;
    }
  for (size_t k = 0; k < in.regions.size(); ++k) {
    const Region3D& g = in.regions[k];
    const double v[5] = {g.x, g.y, g.z, g.attribute, g.max_volume};
    const char* name[5] = {"x", "y", "z", "attribute", "max volume"};
    for (int i = 0; i < 5; ++i)
      if ((i < 3 || !std::isfinite(v[i])) &&
          bad_value(v[i], "region " + std::to_string(k) + " " + (i < 3 ? "coordinate " : "") + name[i], &r)) {
        r.element = static_cast<int32_t>(k);
        return r;
      }
  }
  for (size_t f = 0; f < in.plc.facets.size(); ++f) {
    const std::vector<double>& fh = in.plc.facets[f].holes;
    for (size_t h = 0; h < fh.size(); ++h)
      if (bad_value(fh[h], "facet " + std::to_string(f) + " hole " + std::to_string(h / 3) + " coordinate " +
                               axis[h % 3],
                    &r)) {
        r.element = static_cast<int32_t>(f);
        r.other = static_cast<int32_t>(h / 3);
        return r;
      }
  }
  return r;
}

using arrays::arr1;
using arrays::arr2;


py::dict stats_dict(const Mesh3DStats& t) {
  py::dict s;
  s["input_vertices"] = t.input_vertices;
  s["segment_vertices"] = t.segment_vertices;
  s["face_vertices"] = t.face_vertices;
  s["volume_vertices"] = t.volume_vertices;
  s["provisional_attempts"] = py::cast(std::vector<int64_t>(t.provisional_attempts, t.provisional_attempts + 4));
  s["provisional_rejections"] =
      py::cast(std::vector<int64_t>(t.provisional_rejections, t.provisional_rejections + 4));
  s["queue_pushes"] = t.queue_pushes;
  s["queue_stale"] = t.queue_stale;
  s["unsplittable_segments"] = t.unsplittable_segments;
  s["small_angle_pairs"] = t.small_angle_pairs;
  s["acute_vertices"] = t.acute_vertices;
  s["final_relabels"] = t.final_relabels;
  s["terminator_rechecks"] = t.terminator_rechecks;
  s["misplaced_centres"] = t.misplaced_centres;
  s["predicate_calls"] = t.predicate_calls;
  s["predicate_exact"] = t.predicate_exact;
  s["inexact_steiner"] = t.inexact_steiner;
  s["seconds_conforming"] = t.seconds_conforming;
  s["seconds_refining"] = t.seconds_refining;
  s["seconds"] = t.seconds;
  s["self_check"] = t.self_check;
  return s;
}

py::dict py_mesh3d(const py::object& vertices, const py::object& segments, const py::object& poly_vertices,
                   const py::object& poly_ptr, const py::object& facet_ptr, const py::object& facet_holes,
                   const py::object& facet_hole_ptr, const py::object& facet_markers, const py::object& holes,
                   const py::object& regions, double max_radius_edge, double max_facet_radius_edge,
                   double max_volume, int64_t max_steiner, double time_limit, double small_angle, bool self_check,
                   int verbose, int threads, bool rounded_points, bool classify_angles) {
  Arr V = float_rows(vertices, 3, "vertices");
  IArr S = IArr::ensure(segments);
  if (!S || S.ndim() != 2 || S.shape(1) != 2) {
    PyErr_Clear();
    throw py::value_error("mesh3d_raw: segments must be an (k, 2) array of vertex indices");
  }
  IArr PV = int_vector(poly_vertices, "poly_vertices"), PP = int_vector(poly_ptr, "poly_ptr"),
       FP = int_vector(facet_ptr, "facet_ptr"), FHP = int_vector(facet_hole_ptr, "facet_hole_ptr"),
       FM = int_vector(facet_markers, "facet_markers");
  Arr FH = float_rows(facet_holes, 3, "facet_holes"), H = float_rows(holes, 3, "holes"),
      R = float_rows(regions, 5, "regions (x, y, z, attribute, max_volume)");
  check_ptr(PP, PV.size(), "poly_ptr");
  check_ptr(FP, PP.size() - 1, "facet_ptr");
  check_ptr(FHP, FH.shape(0), "facet_hole_ptr");
  const py::ssize_t nf = FP.size() - 1;
  if (FHP.size() != nf + 1 || FM.size() != nf)
    throw py::value_error("mesh3d_raw: facet_hole_ptr and facet_markers must have one entry per facet");

  Mesh3DInput in;
  in.plc.dim = 3;
  in.plc.xyz.assign(V.data(), V.data() + V.size());
  in.plc.segments.resize(static_cast<size_t>(S.size()));
  for (py::ssize_t i = 0; i < S.size(); ++i) in.plc.segments[static_cast<size_t>(i)] = to_index(S.data()[i]);
  in.plc.facets.resize(static_cast<size_t>(nf));
  for (py::ssize_t f = 0; f < nf; ++f) {
    PlcFacet& F = in.plc.facets[static_cast<size_t>(f)];
    F.polygons.reserve(static_cast<size_t>(FP.data()[f + 1] - FP.data()[f]));
    for (int64_t p = FP.data()[f]; p < FP.data()[f + 1]; ++p) {
      std::vector<int32_t> poly;
      poly.reserve(static_cast<size_t>(PP.data()[p + 1] - PP.data()[p]));
      for (int64_t k = PP.data()[p]; k < PP.data()[p + 1]; ++k) poly.push_back(to_index(PV.data()[k]));
      F.polygons.push_back(std::move(poly));
    }
    F.holes.assign(FH.data() + 3 * FHP.data()[f], FH.data() + 3 * FHP.data()[f + 1]);
    const int64_t m = FM.data()[f];
    if (m < INT32_MIN || m > INT32_MAX)
      throw py::value_error("mesh3d_raw: facet " + std::to_string(f) + " marker " + std::to_string(m) +
                            " does not fit in 32 bits");
    F.marker = static_cast<int32_t>(m);
  }
  in.holes.assign(H.data(), H.data() + H.size());
  for (py::ssize_t r = 0; r < R.shape(0); ++r) {
    const double* q = R.data() + 5 * r;
    in.regions.push_back({q[0], q[1], q[2], q[3], q[4]});
  }
  Mesh3DOptions opt;
  opt.max_radius_edge = max_radius_edge;
  opt.max_facet_radius_edge = max_facet_radius_edge;
  opt.max_volume = max_volume;
  opt.max_steiner = max_steiner;
  opt.time_limit = time_limit;
  opt.small_angle_deg = small_angle;
  opt.self_check = self_check;
  opt.verbose = verbose;
  opt.threads = threads;
  opt.rounded_points = rounded_points;
  opt.classify_angles = classify_angles;

  const PlcResult seeds = check_seeds(in);
  if (seeds.status != PlcStatus::Ok) return plc_dicts::status(seeds);
  Mesh3DOutput out;
  {
    py::gil_scoped_release nogil;
    mesh3d(std::move(in), opt, &out);
  }
  if (out.error.status != PlcStatus::Ok) return plc_dicts::status(out.error);
  py::dict d = plc_dicts::status(out.error);
  // The large arrays are handed over, not copied (the tetrahedra stay where the mesher wrote
  // them); the boundary's small int32 arrays are converted.
  d["vertices"] = arrays::take(std::move(out.xyz), 3);
  d["tetrahedra"] = arrays::shared(out.tets, 4);
  out.tets = SharedArray<int64_t>();
  d["tet_region"] = arrays::take(std::move(out.tet_region));
  d["tet_attribute"] = arrays::take(std::move(out.tet_attribute));
  d["vertex_kind"] = arrays::take(std::move(out.vkind));
  d["vertex_segment"] = arrays::take(std::move(out.vedge));
  d["vertex_segment_ab"] = arrays::take(std::move(out.vedge_ab), 2);
  d["vertex_segment_s"] = arrays::take(std::move(out.vedge_s));
  d["vertex_face"] = arrays::take(std::move(out.vface));
  d["vertex_face_frame"] = arrays::take(std::move(out.vface_frame), 3);
  d["vertex_face_uv"] = arrays::take(std::move(out.vface_uv), 2);
  d["triangles"] = arr2<int32_t, int64_t>(out.triangles, 3);
  d["triangle_facet"] = arr1<int32_t, int64_t>(out.triangle_facet);
  d["triangle_marker"] = arr1<int32_t, int64_t>(out.triangle_marker);
  d["facet_triangles"] = arr2<int32_t, int64_t>(out.facet_triangles, 3);
  d["facet_triangle_facet"] = arr1<int32_t, int64_t>(out.facet_triangle_facet);
  d["exterior_facets"] = arr1<int32_t, int64_t>(out.exterior_facets);
  d["edges"] = arr2<int32_t, int64_t>(out.edges, 2);
  d["edge_segment"] = arr1<int32_t, int64_t>(out.edge_segment);
  d["subsegments"] = arr2<int32_t, int64_t>(out.subsegments, 2);
  d["subsegment_edge"] = arr1<int32_t, int64_t>(out.subsegment_edge);
  d["unrefined"] = arrays::take(std::move(out.unrefined));
  d["unrefined_reason"] = arrays::take(std::move(out.unrefined_reason));
  d["complete"] = out.complete;
  d["stop_reason"] = out.stop_reason;
  py::dict stats = stats_dict(out.stats);
  stats["rounded_points"] = rounded_points;
  d["stats"] = stats;
  d["angles"] = classify_angles ? py::object(plc_dicts::angles(out.angles)) : py::object(py::none());
  return d;
}

// The C++ defaults of Mesh3DOptions, so that the Python signature states them from one source.
py::dict py_mesh3d_defaults() {
  const Mesh3DOptions o;
  py::dict d;
  d["max_radius_edge"] = o.max_radius_edge;
  d["max_facet_radius_edge"] = o.max_facet_radius_edge;
  d["max_volume"] = o.max_volume;
  d["max_steiner"] = o.max_steiner;
  d["time_limit"] = o.time_limit;
  d["small_angle"] = o.small_angle_deg;
  d["self_check"] = o.self_check;
  d["verbose"] = o.verbose;
  d["threads"] = o.threads;
  return d;
}

void register_mesh3d(py::module_& m) {
  m.def("mesh3d_raw", &py_mesh3d, py::arg("vertices"), py::arg("segments"), py::arg("poly_vertices"),
        py::arg("poly_ptr"), py::arg("facet_ptr"), py::arg("facet_holes"), py::arg("facet_hole_ptr"),
        py::arg("facet_markers"), py::arg("holes"), py::arg("regions"), py::arg("max_radius_edge"),
        py::arg("max_facet_radius_edge"), py::arg("max_volume"), py::arg("max_steiner"), py::arg("time_limit"),
        py::arg("small_angle"), py::arg("self_check"), py::arg("verbose"), py::arg("threads") = 1,
        py::arg("rounded_points") = false, py::arg("classify_angles") = true,
        "Internal: the 3D mesher; use incremesh.mesh3d. rounded_points is benchmark only: every Steiner point "
        "rounded to doubles and taken as exact; the mesh is not exactly conforming. classify_angles=False: "
        "angles is None (incremesh.mesh3d classifies on first reading).");
  m.def("mesh3d_defaults", &py_mesh3d_defaults, "Internal: the C++ defaults of the 3D mesher's options.");
}

BindingRegistrar reg_mesh3d("mesh3d", &register_mesh3d);

}  // namespace
}  // namespace incremesh
