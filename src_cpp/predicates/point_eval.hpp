// point_eval.hpp (internal): a point definition's coordinates in a filter or exact number
// type. Used by the predicates and the constructions; not part of the public API.
#pragma once

#include "predicates/bigfloat.hpp"
#include "predicates/filters.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {
namespace detail {

// ---- number-type plumbing -------------------------------------------------------------
inline ErrF num(double x, const ErrF*) { return ef_input(x); }
inline ExactCheckF num(double x, const ExactCheckF*) { return xf_input(x); }
inline DdF num(double x, const DdF*) { return dd_input(x); }
inline BigFloat num(double x, const BigFloat*) { return BigFloat(x); }

inline int filter_sign(const ErrF& r) { return certified_sign(r); }

template <class T>
void load_def(const PointDef& P, int dim, T* out) {
  const T* tag = nullptr;
  for (int i = 0; i < dim; ++i) {
    switch (P.kind) {
      case PointKind::Input:
      case PointKind::Volume: out[i] = num(P.x[i], tag); break;
      case PointKind::Segment: {
        const T A = num(P.a[i], tag);
        out[i] = A + num(P.t, tag) * (num(P.b[i], tag) - A);
        break;
      }
      case PointKind::Face: {
        const T O = num(P.o[i], tag);
        out[i] = O + (num(P.u, tag) * (num(P.p[i], tag) - O) + num(P.v, tag) * (num(P.q[i], tag) - O));
        break;
      }
    }
  }
}

}  // namespace detail
}  // namespace incremesh
