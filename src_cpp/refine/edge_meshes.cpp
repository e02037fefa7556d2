// edge_meshes.cpp: the 1D meshes of the input edges (edge_meshes.hpp).
#include "refine/edge_meshes.hpp"

#include <algorithm>
#include <cmath>

namespace incremesh {

void EdgeMeshes::init(const Features& feat, int nverts) {
  feat_ = &feat;
  subs_.clear();
  unsplittable_.clear();
  by_ends_.clear();
  list_of_.assign(static_cast<size_t>(nverts), -1);
  lists_.clear();
  count_.assign(static_cast<size_t>(nverts), 0);
  stars_.clear();
  by_ends_.reserve(feat.edges().size() * 4);
  for (size_t e = 0; e < feat.edges().size(); ++e)
    add(feat.edges()[e].v0, feat.edges()[e].v1, static_cast<int>(e));
}

void EdgeMeshes::add(int a, int b, int edge) {
  const int id = static_cast<int>(subs_.size());
  subs_.push_back({a, b, edge, true});
  unsplittable_.push_back(0);
  by_ends_.put(a, b, id);
  grow(std::max(a, b) + 1);
  list_at(a).push_back(id);
  list_at(b).push_back(id);
  count_[static_cast<size_t>(a)] = count_[static_cast<size_t>(b)] = 1;
  star_add(a, b, id);
  star_add(b, a, id);
}

void EdgeMeshes::star_add(int v, int other, int id) {
  Star& s = stars_[static_cast<size_t>(list_of_[static_cast<size_t>(v)])];
  if (s.n < Star::K) {
    s.other[s.n] = other;
    s.id[s.n] = id;
  }
  ++s.n;
}

// Called after id left v's list: when the count drops back to K, the inline arrays are
// rebuilt from the list (they held only the first K while it was larger).
void EdgeMeshes::star_remove(int v, int id) {
  const int32_t k = list_of_[static_cast<size_t>(v)];
  Star& s = stars_[static_cast<size_t>(k)];
  if (s.n > Star::K) {
    if (--s.n > Star::K) return;
    const auto& l = lists_[static_cast<size_t>(k)];
    for (int i = 0; i < s.n; ++i) {
      const SubSeg& t = subs_[static_cast<size_t>(l[static_cast<size_t>(i)])];
      s.id[i] = l[static_cast<size_t>(i)];
      s.other[i] = t.a == v ? t.b : t.a;
    }
    return;
  }
  for (int i = 0; i < s.n; ++i)
    if (s.id[i] == id) {
      s.other[i] = s.other[s.n - 1];
      s.id[i] = s.id[s.n - 1];
      --s.n;
      return;
    }
}

void EdgeMeshes::kill(int id) {
  SubSeg& s = subs_[static_cast<size_t>(id)];
  s.alive = false;
  by_ends_.erase(s.a, s.b);
  for (const int v : {s.a, s.b}) {
    auto& l = list_at(v);
    l.erase(std::remove(l.begin(), l.end(), id), l.end());
    count_[static_cast<size_t>(v)] = l.empty() ? 0 : 1;
    star_remove(v, id);
  }
}

SegParam EdgeMeshes::param(const VertexTable& vt, int v, int edge) const {
  if (vt.role(v) == VertexRole::Input)
    return SegParam{static_cast<int8_t>(v == feat_->edges()[static_cast<size_t>(edge)].v0 ? 0 : 1), 0.0};
  return vt.param(v);
}

int EdgeMeshes::split(int id, PointStore& ps, VertexTable& vt) {
  const SubSeg s = subs_[static_cast<size_t>(id)];
  if (!s.alive || unsplittable_[static_cast<size_t>(id)]) return -1;
  const InputEdge& E = feat_->edges()[static_cast<size_t>(s.edge)];
  const int v0 = E.v0, v1 = E.v1;
  const SegParam pa = param(vt, s.a, s.edge), pb = param(vt, s.b, s.edge);
  // Parameters from V0 (rounded; they only guide the choice of the split point).
  const double ta = pa.e == 0 ? pa.s : 1.0 - pa.s, tb = pb.e == 0 ? pb.s : 1.0 - pb.s;
  const bool acute0 = feat_->acute(v0), acute1 = feat_->acute(v1);
  int z = -1;  // the acute end the split is measured from, if any
  if (acute0 && (!acute1 || ta + tb <= 1.0)) z = v0;
  else if (acute1) z = v1;
  auto strictly_inside = [&](SegParam q) { return (before(pa, q) && before(q, pb)) || (before(pb, q) && before(q, pa)); };
  SegParam m;
  bool have = false;
  if (z >= 0) {
    // Concentric shells (Ruppert), on every piece of an edge ending at an acute vertex z: the
    // split point's distance from z is the dyadic number nearest the middle of the piece on
    // the coarsest grid 2^k <= half its length. Pieces of different edges around z are then
    // cut at the same distances from z (up to the rounding of the parameter, relatively
    // ~1e-16, far below the ~1 - cos(angle) margin by which aligned points miss each other's
    // diametral balls), so they stop encroaching each other, whatever the edges' lengths.
    const int dim = ps.dim();
    const double* A = ps.coords(v0);
    const double* B = ps.coords(v1);
    double Lin2 = 0;
    for (int k = 0; k < dim; ++k) Lin2 += (B[k] - A[k]) * (B[k] - A[k]);
    const double Lin = std::sqrt(Lin2);
    // Distances from z: the canonical parameters are measured from the nearer end, so a
    // parameter counted from z is exact when the point is in z's half.
    auto from_z = [&](SegParam q) { return (q.e == (z == v0 ? 0 : 1) ? q.s : 1.0 - q.s) * Lin; };
    double ra = from_z(pa), rb = from_z(pb);
    if (ra > rb) std::swap(ra, rb);
    const double len = rb - ra;
    const double g = std::ldexp(1.0, std::ilogb(0.5 * len));  // the largest power of 2 <= len / 2
    const double lo = std::ceil((ra + 0.25 * len) / g), hi = std::floor((rb - 0.25 * len) / g);
    const double mid = std::nearbyint(0.5 * (ra + rb) / g);
    const double r = std::min(hi, std::max(lo, mid)) * g;
    if (g > 0 && std::isfinite(r)) {
      m = canon(SegParam{static_cast<int8_t>(z == v0 ? 0 : 1), r / Lin});
      have = strictly_inside(m);
    }
  }
  if (!have) {  // the midpoint: the mean of the parameters, exact in binary
    m = pa.e == pb.e ? canon(SegParam{pa.e, 0.5 * (pa.s + pb.s)}) : canon(SegParam{0, 0.5 * (ta + tb)});
    have = strictly_inside(m);
  }
  if (!have) {
    unsplittable_[static_cast<size_t>(id)] = 1;
    ++unsplittable_count_;
    return -1;
  }
  const int p = m.e == 0 ? ps.add_segment_point(v0, v1, m.s) : ps.add_segment_point(v1, v0, m.s);
  vt.add(p, VertexRole::Segment, E.facets.data(), static_cast<int>(E.facets.size()));
  vt.set_segment(p, s.edge, m, s.a, s.b);
  kill(id);
  add(s.a, p, s.edge);
  add(p, s.b, s.edge);
  return p;
}

}  // namespace incremesh
