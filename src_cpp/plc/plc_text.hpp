// plc_text.hpp: how the input checks (plc.cpp, intersections.cpp) build a failure and name
// the features in its message. Internal to src_cpp/plc/.
#pragma once

#include <sstream>
#include <string>

#include "plc/plc.hpp"

namespace incremesh {
namespace plc_text {

template <class T>
std::string str(T x) {
  return std::to_string(x);
}

// A double with all 17 significant digits.
inline std::string fmt(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

inline PlcResult fail(PlcStatus s, const std::string& msg, int32_t e = -1, int32_t o = -1, int32_t x = -1) {
  PlcResult r;
  r.status = s;
  r.message = msg;
  r.element = e;
  r.other = o;
  r.extra = x;
  return r;
}

// The feature an edge of the relations stands for: its input segment if it is one, else the
// first facet listing it.
inline PlcFeature edge_feature(const PlcEdge& e) {
  if (e.segment >= 0) return {PlcFeatureKind::Segment, e.segment};
  return {PlcFeatureKind::Facet, e.facets.empty() ? -1 : e.facets.front()};
}

// "segment 3 (vertices 4, 9)" or "edge (4, 9) of facet 17" (or "of facets 17, 20").
inline std::string edge_name(const PlcEdge& e) {
  if (e.segment >= 0) return "segment " + str(e.segment) + " (vertices " + str(e.a) + ", " + str(e.b) + ")";
  std::string s = "edge (" + str(e.a) + ", " + str(e.b) + ") of facet";
  if (e.facets.size() > 1) s += "s";
  for (size_t i = 0; i < e.facets.size() && i < 4; ++i) s += (i ? ", " : " ") + str(e.facets[i]);
  if (e.facets.size() > 4) s += ", ...";
  return s;
}

}  // namespace plc_text
}  // namespace incremesh
