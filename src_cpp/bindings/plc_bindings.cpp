// plc_bindings.cpp: incremesh._core.analyze_plc, the library's exact input checks (plc.hpp).
// The Python wrapper (incremesh/plc.py) turns a failure into a named exception.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings/registry.hpp"
#include "plc/plc.hpp"

namespace py = pybind11;

namespace incremesh {
namespace {

py::dict py_analyze_plc(py::array_t<double, py::array::c_style | py::array::forcecast> vertices,
                        py::array_t<int64_t, py::array::c_style | py::array::forcecast> segments,
                        const std::vector<std::vector<std::vector<int64_t>>>& facets) {
  if (vertices.ndim() != 2 || (vertices.shape(1) != 2 && vertices.shape(1) != 3))
    throw py::value_error("analyze_plc: vertices must be an (n, 2) or (n, 3) array");
  Plc plc;
  plc.dim = static_cast<int>(vertices.shape(1));
  plc.xyz.assign(vertices.data(), vertices.data() + vertices.size());
  if (segments.size() % 2) throw py::value_error("analyze_plc: segments must be a (k, 2) array");
  for (py::ssize_t i = 0; i < segments.size(); ++i) plc.segments.push_back(static_cast<int32_t>(segments.data()[i]));
  for (const auto& f : facets) {
    PlcFacet F;
    for (const auto& poly : f) F.polygons.emplace_back(poly.begin(), poly.end());
    if (F.polygons.empty()) F.polygons.emplace_back();
    plc.facets.push_back(std::move(F));
  }
  PlcRelations rel;
  PlcResult r;
  {
    py::gil_scoped_release release;
    r = analyze_plc(plc, &rel);
  }
  py::dict d;
  d["status"] = plc_status_name(r.status);
  d["message"] = r.message;
  d["element"] = r.element;
  d["other"] = r.other;
  if (r.status != PlcStatus::Ok) return d;
  py::array_t<int64_t> frames({static_cast<py::ssize_t>(plc.facets.size()), static_cast<py::ssize_t>(3)});
  for (size_t f = 0; f < plc.facets.size(); ++f)
    for (int k = 0; k < 3; ++k) frames.mutable_at(f, k) = plc.facets[f].frame[k];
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
  d["edges"] = edges;
  d["edge_segment"] = edge_segment;
  d["edge_facets"] = edge_facets;
  d["vertex_edges"] = py::cast(rel.vertex_edges);
  d["vertex_facets"] = py::cast(rel.vertex_facets);
  d["containing_dim"] = py::cast(rel.containing_dim);
  return d;
}

void register_plc(py::module_& m) {
  m.def("analyze_plc", &py_analyze_plc, py::arg("vertices"), py::arg("segments"), py::arg("facets"));
}

BindingRegistrar reg("2_plc", &register_plc);

}  // namespace
}  // namespace incremesh
