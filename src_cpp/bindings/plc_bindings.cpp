// plc_bindings.cpp: incremesh._core.analyze_plc, the library's exact input checks (plc.hpp,
// intersections.hpp) and the Theorem 5.2 classification (angles.hpp). The Python wrapper
// (incremesh/plc.py) turns a failure into a named exception (incremesh/errors.py).
//
// Facets arrive flattened (compressed rows, so 10^5-facet surfaces cross the boundary as a
// few arrays): facet f has polygons facet_ptr[f] .. facet_ptr[f+1]-1, polygon p has vertices
// poly_verts[poly_ptr[p] .. poly_ptr[p+1]-1], and hole points holes[hole_ptr[f] ..
// hole_ptr[f+1]-1] (rows of 3).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>

#include "bindings/plc_dicts.hpp"
#include "bindings/registry.hpp"
#include "plc/angles.hpp"
#include "plc/merge_coplanar.hpp"
#include "plc/plc.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

using IntArray = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;
using RealArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// CPU time of the calling thread where POSIX has it (robust on a loaded machine), else wall time.
double thread_cpu_seconds() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
#else
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
#endif
}

int32_t to_id(int64_t x) {
  // Out-of-range ids stay out of range (negative), so analyze_plc names them as bad indices.
  if (x < std::numeric_limits<int32_t>::min() || x > std::numeric_limits<int32_t>::max()) return -1;
  return static_cast<int32_t>(x);
}

// The facets of the flattened arrays (see the top of this file) into plc->facets; fn names the
// caller in errors. With strict_ids an index outside [0, n_vertices) raises IndexError naming
// the facet, polygon and index; without, it is kept out of range (to_id) for analyze_plc to name.
void read_facets(const char* fn, Plc* plc, const IntArray& facet_ptr, const IntArray& poly_ptr,
                 const IntArray& poly_verts, const IntArray& hole_ptr, const RealArray& holes, bool strict_ids) {
  const std::string name = fn;
  const py::ssize_t nf = facet_ptr.size() > 0 ? facet_ptr.size() - 1 : 0;
  if (hole_ptr.size() != facet_ptr.size()) throw py::value_error(name + ": hole_ptr must have one entry per facet_ptr");
  if (holes.size() % 3) throw py::value_error(name + ": hole points must be rows of 3");
  const int64_t nv = plc->n_vertices();
  const int64_t* fp = facet_ptr.data();
  const int64_t* pp = poly_ptr.data();
  const int64_t* pv = poly_verts.data();
  const int64_t* hp = hole_ptr.data();
  const py::ssize_t np_ = poly_ptr.size() > 0 ? poly_ptr.size() - 1 : 0;
  plc->facets.resize(static_cast<size_t>(nf));
  for (py::ssize_t f = 0; f < nf; ++f) {
    PlcFacet& F = plc->facets[static_cast<size_t>(f)];
    if (fp[f] < 0 || fp[f] > fp[f + 1] || fp[f + 1] > np_ || hp[f] < 0 || hp[f] > hp[f + 1] || 3 * hp[f + 1] > holes.size())
      throw py::value_error(name + ": inconsistent facet arrays at facet " + std::to_string(f));
    F.polygons.reserve(static_cast<size_t>(fp[f + 1] - fp[f]));
    for (int64_t p = fp[f]; p < fp[f + 1]; ++p) {
      if (pp[p] < 0 || pp[p] > pp[p + 1] || pp[p + 1] > poly_verts.size())
        throw py::value_error(name + ": inconsistent polygon arrays at polygon " + std::to_string(p));
      F.polygons.emplace_back();
      F.polygons.back().reserve(static_cast<size_t>(pp[p + 1] - pp[p]));
      for (int64_t k = pp[p]; k < pp[p + 1]; ++k) {
        if (strict_ids && (pv[k] < 0 || pv[k] >= nv))
          throw py::index_error("facet " + std::to_string(f) + ", polygon " + std::to_string(p - fp[f]) +
                                ": vertex index " + std::to_string(pv[k]) + " out of range (" + std::to_string(nv) +
                                " vertices)");
        F.polygons.back().push_back(to_id(pv[k]));
      }
    }
    F.holes.assign(holes.data() + 3 * hp[f], holes.data() + 3 * hp[f + 1]);
  }
}


py::dict py_analyze_plc(RealArray vertices, IntArray segments, IntArray facet_ptr, IntArray poly_ptr,
                        IntArray poly_verts, IntArray hole_ptr, RealArray holes, bool intersections, bool angles,
                        double time_limit) {
  if (vertices.ndim() != 2 || (vertices.shape(1) != 2 && vertices.shape(1) != 3))
    throw py::value_error("analyze_plc: vertices must be an (n, 2) or (n, 3) array");
  if (segments.size() % 2) throw py::value_error("analyze_plc: segments must be a (k, 2) array");
  Plc plc;
  plc.dim = static_cast<int>(vertices.shape(1));
  plc.xyz.assign(vertices.data(), vertices.data() + vertices.size());
  for (py::ssize_t i = 0; i < segments.size(); ++i) plc.segments.push_back(to_id(segments.data()[i]));
  read_facets("analyze_plc", &plc, facet_ptr, poly_ptr, poly_verts, hole_ptr, holes, false);
  PlcRelations rel;
  PlcResult r;
  PlcAngles ang;
  double t_checks = 0, t_inter = 0, t_angles = 0;  // CPU seconds of this thread
  {
    py::gil_scoped_release release;
    const double t0 = thread_cpu_seconds();
    PlcCheckOptions opt;
    opt.intersections = false;
    r = analyze_plc(plc, &rel, opt);
    const double t1 = thread_cpu_seconds();
    t_checks = t1 - t0;
    if (r.status == PlcStatus::Ok && intersections) {
      r = check_intersections(plc, rel, time_limit);
      t_inter = thread_cpu_seconds() - t1;
    }
    if (r.status == PlcStatus::Ok && angles) {
      const double t2 = thread_cpu_seconds();
      ang = classify_angles(plc, rel);
      t_angles = thread_cpu_seconds() - t2;
    }
  }
  py::dict d = plc_dicts::status(r);
  d["extra"] = r.extra;
  d["edge_a"] = r.edge_a;
  d["edge_b"] = r.edge_b;
  d["complete"] = r.complete;
  py::dict secs;
  secs["checks"] = t_checks;
  secs["intersections"] = t_inter;
  secs["angles"] = t_angles;
  d["seconds"] = secs;
  if (r.status != PlcStatus::Ok) return d;
  py::array_t<int64_t> frames({static_cast<py::ssize_t>(plc.facets.size()), static_cast<py::ssize_t>(3)});
  py::array_t<int64_t> axes(static_cast<py::ssize_t>(plc.facets.size()));
  for (size_t f = 0; f < plc.facets.size(); ++f) {
    for (int k = 0; k < 3; ++k) frames.mutable_at(f, k) = plc.facets[f].frame[k];
    axes.mutable_at(f) = plc.facets[f].axis;
  }
  py::array_t<int64_t> edges({static_cast<py::ssize_t>(rel.edges.size()), static_cast<py::ssize_t>(2)});
  py::array_t<int64_t> edge_segment(static_cast<py::ssize_t>(rel.edges.size()));
  py::list edge_facets;
  for (size_t e = 0; e < rel.edges.size(); ++e) {
    edges.mutable_at(e, 0) = rel.edges[e].a;
    edges.mutable_at(e, 1) = rel.edges[e].b;
    edge_segment.mutable_at(e) = rel.edges[e].segment;
    edge_facets.append(py::cast(rel.edges[e].facets));
  }
  d["frames"] = frames;
  d["axes"] = axes;
  d["edges"] = edges;
  d["edge_segment"] = edge_segment;
  d["edge_facets"] = edge_facets;
  d["vertex_edges"] = py::cast(rel.vertex_edges);
  d["vertex_facets"] = py::cast(rel.vertex_facets);
  d["containing_dim"] = py::cast(rel.containing_dim);
  if (angles) d["angles"] = plc_dicts::angles(ang);
  return d;
}

// A facet marker, which must fit in 32 bits.
int32_t facet_marker(int64_t m, py::ssize_t f) {
  if (m < std::numeric_limits<int32_t>::min() || m > std::numeric_limits<int32_t>::max())
    throw py::value_error("merge_coplanar: facet " + std::to_string(f) + " has marker " + std::to_string(m) +
                          ", outside the 32-bit range of facet markers");
  return static_cast<int32_t>(m);
}

// merge_coplanar's result, as the Python wrapper reads it.
py::dict rows_dict(const CoplanarRows& r) {
  auto arr = [](const std::vector<int64_t>& v) {
    py::array_t<int64_t> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::array_t<double> ha({static_cast<py::ssize_t>(r.holes.size() / 3), static_cast<py::ssize_t>(3)});
  std::copy(r.holes.begin(), r.holes.end(), ha.mutable_data());
  py::dict d;
  d["facet_ptr"] = arr(r.facet_ptr);
  d["poly_ptr"] = arr(r.poly_ptr);
  d["poly_verts"] = arr(r.poly_verts);
  d["hole_ptr"] = arr(r.hole_ptr);
  d["holes"] = ha;
  d["markers"] = arr(r.markers);
  d["group_ptr"] = arr(r.group_ptr);
  d["group_facets"] = arr(r.group_facets);
  return d;
}

// Whether the flattened facets are a triangulated surface: facet f is polygon f, polygon p is
// poly_verts[3p .. 3p + 3), no hole points.
bool triangles_only(const IntArray& facet_ptr, const IntArray& poly_ptr, const IntArray& poly_verts,
                    const IntArray& hole_ptr, const RealArray& holes) {
  const py::ssize_t nf = facet_ptr.size() - 1;
  if (nf < 1 || poly_ptr.size() != nf + 1 || poly_verts.size() != 3 * nf || hole_ptr.size() != nf + 1 || holes.size() != 0)
    return false;
  const int64_t *fp = facet_ptr.data(), *pp = poly_ptr.data(), *hp = hole_ptr.data();
  for (py::ssize_t f = 0; f <= nf; ++f)
    if (fp[f] != f || pp[f] != 3 * f || hp[f] != 0) return false;
  return true;
}

// merge_coplanar's triangulated surface (triangles_only), merged from the arrays themselves
// (merge_coplanar_triangles): the same rows, errors and checks as through the Plc below.
py::dict merge_triangle_rows(const RealArray& vertices, const IntArray& poly_verts, const IntArray& markers) {
  const py::ssize_t nf = poly_verts.size() / 3;
  const int64_t nv = vertices.shape(0);
  const int64_t* pv = poly_verts.data();
  std::vector<int32_t> tri(static_cast<size_t>(3 * nf)), mk(static_cast<size_t>(nf));
  for (py::ssize_t k = 0; k < 3 * nf; ++k) {
    if (pv[k] < 0 || pv[k] >= nv)
      throw py::index_error("facet " + std::to_string(k / 3) + ", polygon 0: vertex index " + std::to_string(pv[k]) +
                            " out of range (" + std::to_string(nv) + " vertices)");
    tri[static_cast<size_t>(k)] = static_cast<int32_t>(pv[k]);
  }
  if (markers.size() != nf) throw py::value_error("merge_coplanar: one marker per facet");
  for (py::ssize_t f = 0; f < nf; ++f) mk[static_cast<size_t>(f)] = facet_marker(markers.data()[f], f);
  CoplanarRows r;
  {
    py::gil_scoped_release release;
    r = merge_coplanar_triangles(vertices.data(), static_cast<int>(nv), tri.data(), mk.data(), static_cast<int>(nf));
  }
  return rows_dict(r);
}

// merge_coplanar (plc/merge_coplanar.hpp) on flattened facets (as analyze_plc's, plus one
// marker per facet); the merged facets come back flattened the same way, with their markers
// and the input facets of each (group_ptr, group_facets). An index out of range raises
// IndexError naming the facet, polygon and index (the Python wrapper turns it into BadIndex).
py::dict py_merge_coplanar(RealArray vertices, IntArray facet_ptr, IntArray poly_ptr, IntArray poly_verts,
                           IntArray hole_ptr, RealArray holes, IntArray markers) {
  if (vertices.ndim() != 2 || vertices.shape(1) != 3) throw py::value_error("merge_coplanar: vertices must be an (n, 3) array");
  if (triangles_only(facet_ptr, poly_ptr, poly_verts, hole_ptr, holes))
    return merge_triangle_rows(vertices, poly_verts, markers);
  Plc plc;
  plc.dim = 3;
  plc.xyz.assign(vertices.data(), vertices.data() + vertices.size());
  read_facets("merge_coplanar", &plc, facet_ptr, poly_ptr, poly_verts, hole_ptr, holes, true);
  if (markers.size() != static_cast<py::ssize_t>(plc.facets.size()))
    throw py::value_error("merge_coplanar: one marker per facet");
  for (size_t f = 0; f < plc.facets.size(); ++f)
    plc.facets[f].marker = facet_marker(markers.data()[f], static_cast<py::ssize_t>(f));
  CoplanarMerge r;
  {
    py::gil_scoped_release release;
    r = merge_coplanar(std::move(plc));
  }
  return rows_dict(coplanar_rows(r));
}

void register_plc(py::module_& m) {
  m.def("merge_coplanar", &py_merge_coplanar, py::arg("vertices"), py::arg("facet_ptr"), py::arg("poly_ptr"),
        py::arg("poly_verts"), py::arg("hole_ptr"), py::arg("holes"), py::arg("markers"));
  m.def("analyze_plc", &py_analyze_plc, py::arg("vertices"), py::arg("segments"), py::arg("facet_ptr"),
        py::arg("poly_ptr"), py::arg("poly_verts"), py::arg("hole_ptr"), py::arg("holes"),
        py::arg("intersections") = true, py::arg("angles") = false, py::arg("time_limit") = -1.0);
  py::dict t;
  t["segment_segment"] = kTheorem52SegmentSegmentDeg;
  t["segment_facet"] = kTheorem52SegmentFacetDeg;
  t["facet_facet"] = kTheorem52FacetFacetDeg;
  t["dihedral"] = kTheorem52DihedralDeg;
  m.attr("THEOREM_5_2_THRESHOLDS") = t;
}

BindingRegistrar reg("2_plc", &register_plc);

}  // namespace
}  // namespace incremesh
