// plc_dicts.hpp: the Python dicts of the input model's results (plc.hpp, angles.hpp), shared by
// the bindings that report them (analyze_plc, mesh3d), so that both speak the same keys.
#pragma once

#include <pybind11/pybind11.h>

#include "plc/angles.hpp"
#include "plc/plc.hpp"

namespace incremesh {
namespace plc_dicts {

inline pybind11::dict angle(const PlcAngle& a) {
  pybind11::dict d;
  d["degrees"] = a.degrees;
  d["at"] = a.at;
  d["a"] = a.a;
  d["b"] = a.b;
  return d;
}

inline pybind11::dict feature(const PlcFeature& f) {
  pybind11::dict d;
  d["kind"] = plc_feature_kind_name(f.kind);
  d["id"] = f.id;
  return d;
}

// The Theorem 5.2 classification: the four minima with their features, and the verdicts.
inline pybind11::dict angles(const PlcAngles& ang) {
  pybind11::dict a;
  a["segment_segment"] = angle(ang.segment_segment);
  a["segment_facet"] = angle(ang.segment_facet);
  a["facet_facet"] = angle(ang.facet_facet);
  a["dihedral"] = angle(ang.dihedral);
  a["segment_segment_ok"] = ang.segment_segment_ok;
  a["segment_facet_ok"] = ang.segment_facet_ok;
  a["facet_facet_ok"] = ang.facet_facet_ok;
  a["dihedral_ok"] = ang.dihedral_ok;
  a["meets_hypotheses"] = ang.meets_hypotheses;
  return a;
}

// A failed check: its status name, message, element ids and the two features involved.
inline pybind11::dict status(const PlcResult& r) {
  pybind11::dict d;
  d["status"] = plc_status_name(r.status);
  d["message"] = r.message;
  d["element"] = r.element;
  d["other"] = r.other;
  d["feature_a"] = feature(r.a);
  d["feature_b"] = feature(r.b);
  return d;
}

}  // namespace plc_dicts
}  // namespace incremesh
