// incremesh: Triangulation2D implementation (see triangulation2d.hpp for the numbering).
//
// Bowyer-Watson (Section 2.2 of Miller-Pav-Walkington 2002) with open circumcircles: locate by
// a remembering visibility walk, grow the cavity by a depth-first search over triangles whose
// open circumcircle holds p (ghost rule for the hull), and fill it with the fan from p.
#include "delaunay/triangulation2d.hpp"

#include <algorithm>
#include <sstream>


namespace incremesh {

namespace {
inline int nxt(int e) { return e == 2 ? 0 : e + 1; }
inline int prv(int e) { return e == 0 ? 2 : e - 1; }
}  // namespace

// ---------------------------------------------------------------------------------------
// PlaneGeometry

PlaneGeometry PlaneGeometry::planar(const PointStore& store, bool inputs_only) {
  PlaneGeometry g;
  g.store_ = &store;
  g.inputs_only_ = inputs_only;
  g.axis_ = -1;
  g.sign_ = 1;
  return g;
}

PlaneGeometry PlaneGeometry::in_face(const PointStore& store, int axis, int sign) {
  PlaneGeometry g;
  g.store_ = &store;
  g.axis_ = axis;
  g.sign_ = sign >= 0 ? 1 : -1;
  return g;
}

int PlaneGeometry::orient(int a, int b, int c) const {
  if (local_) {
    a = store_id(a);
    b = store_id(b);
    c = store_id(c);
  }
  if (inputs_only_) return orient2d(store_->coords(a), store_->coords(b), store_->coords(c));
  if (axis_ < 0) return orient2d(*store_, a, b, c);
  return sign_ * orient2d_projected(*store_, a, b, c, axis_);
}

int PlaneGeometry::in_circle(int a, int b, int c, int p) const {
  if (local_) {
    a = store_id(a);
    b = store_id(b);
    c = store_id(c);
    p = store_id(p);
  }
  if (inputs_only_)  // real triangles are ccw
    return incircle_ccw(store_->coords(a), store_->coords(b), store_->coords(c), store_->coords(p));
  if (axis_ < 0) return incircle_ccw(*store_, a, b, c, p);
  if (aligned_) return incircle_projected(*store_, a, b, c, p, axis_);
  return encroaches_triangle(*store_, a, b, c, p);
}

int PlaneGeometry::in_diametral(int a, int b, int p) const {
  if (local_) return encroaches_segment(*store_, store_id(a), store_id(b), store_id(p));
  return encroaches_segment(*store_, a, b, p);
}

// ---------------------------------------------------------------------------------------
// storage

Triangulation2D::Triangulation2D(PlaneGeometry geometry) : geom_(geometry) {}

void Triangulation2D::ensure_vertex(int v) {
  if (v >= static_cast<int>(vert_tri_.size())) {
    size_t n = std::max<size_t>(static_cast<size_t>(v) + 1, vert_tri_.size() * 2);
    vert_tri_.resize(n, -1);
  }
}

void Triangulation2D::Slots::point(uint32_t* base, size_t n) {
  v = reinterpret_cast<int32_t*>(base);
  adj = v + 3 * n;
  gen = base + 6 * n;
  stamp = gen + n;
  cons = reinterpret_cast<uint8_t*>(stamp + n);
}

void Triangulation2D::Slots::resize(size_t n) {
  if (n <= n_) return;
  std::unique_ptr<uint32_t[]> nb(new uint32_t[words(n)]);
  Slots old;
  old.point(buf_.get(), n_);
  point(nb.get(), n);
  const size_t m = n_;
  if (m) {
    std::copy(old.v, old.v + 3 * m, v);
    std::copy(old.adj, old.adj + 3 * m, adj);
    std::copy(old.gen, old.gen + m, gen);
    std::copy(old.stamp, old.stamp + m, stamp);
    std::copy(old.cons, old.cons + m, cons);
  }
  std::fill(v + 3 * m, v + 3 * n, DEAD);
  std::fill(adj + 3 * m, adj + 3 * n, -1);
  std::fill(gen + m, gen + n, 0u);
  std::fill(stamp + m, stamp + n, 0u);
  std::fill(cons + m, cons + n, uint8_t{0});
  buf_ = std::move(nb);
  n_ = n;
}

Triangulation2D::Slots& Triangulation2D::Slots::operator=(const Slots& o) {
  if (this == &o) return *this;
  // The same size, hence the same layout: the block word for word.
  std::unique_ptr<uint32_t[]> nb(o.n_ ? new uint32_t[words(o.n_)] : nullptr);
  if (o.n_) std::copy(o.buf_.get(), o.buf_.get() + words(o.n_), nb.get());
  buf_ = std::move(nb);
  n_ = o.n_;
  point(buf_.get(), n_);
  return *this;
}

Triangulation2D::Slots& Triangulation2D::Slots::operator=(Slots&& o) noexcept {
  buf_ = std::move(o.buf_);
  n_ = o.n_;
  v = o.v, adj = o.adj, gen = o.gen, stamp = o.stamp, cons = o.cons;
  o.n_ = 0;
  o.v = o.adj = nullptr;
  o.gen = o.stamp = nullptr;
  o.cons = nullptr;
  return *this;
}

void Triangulation2D::reserve_vertices(int n) {
  slots_.resize(2 * static_cast<size_t>(std::max(n, 0)) + 16);
  ensure_vertex(std::max(n, 1) - 1);
}

int Triangulation2D::new_triangle(int a, int b, int c) {
  int t;
  if (!free_.empty()) {
    t = free_.back();
    free_.pop_back();
  } else {
    t = num_slots_++;
    if (num_slots_ > static_cast<int>(slots_.size()))  // every per-slot array, geometrically
      slots_.resize(std::max<size_t>(4, 2 * slots_.size()));  // 4: a first triangle and its ghosts
  }
  slots_.v[3 * t] = a;
  slots_.v[3 * t + 1] = b;
  slots_.v[3 * t + 2] = c;
  slots_.cons[t] = 0;
  return t;
}

void Triangulation2D::free_triangle(int t) {
  slots_.v[3 * t] = DEAD;
  ++slots_.gen[t];
  free_.push_back(t);
}

bool Triangulation2D::init(int a, int b, int c) {
  int o = geom_.orient(a, b, c);
  if (o == 0) return false;
  if (o < 0) std::swap(b, c);
  ensure_vertex(std::max(a, std::max(b, c)));
  const int I = INFINITE_VERTEX;
  int r = new_triangle(a, b, c);
  int g0 = new_triangle(c, b, I);  // across edge 0 (b, c)
  int g1 = new_triangle(a, c, I);  // across edge 1 (c, a)
  int g2 = new_triangle(b, a, I);  // across edge 2 (a, b)
  auto link = [&](int t, int e, int u, int f) {
    slots_.adj[3 * t + e] = 3 * u + f;
    slots_.adj[3 * u + f] = 3 * t + e;
  };
  link(r, 0, g0, 2);
  link(r, 1, g1, 2);
  link(r, 2, g2, 2);
  // ghost (x, y, I): e0 = (y, I), e1 = (I, x)
  link(g0, 0, g2, 1);  // (b, I) ~ (I, b)
  link(g0, 1, g1, 0);  // (I, c) ~ (c, I)
  link(g1, 1, g2, 0);  // (I, a) ~ (a, I)
  vert_tri_[a] = vert_tri_[b] = vert_tri_[c] = r;
  last_ = r;
  num_vertices_ = 3;
  return true;
}

int Triangulation2D::num_finite() const {
  int n = 0;
  for (int t = 0; t < num_slots(); ++t)
    if (is_alive(t) && !is_ghost(t)) ++n;
  return n;
}

std::vector<int32_t> Triangulation2D::finite_simplices() const {
  std::vector<int32_t> out;
  for (int t = 0; t < num_slots(); ++t) {
    if (!is_alive(t) || is_ghost(t)) continue;
    out.push_back(slots_.v[3 * t]);
    out.push_back(slots_.v[3 * t + 1]);
    out.push_back(slots_.v[3 * t + 2]);
  }
  return out;
}

int Triangulation2D::vertex_simplex(int v) const {
  if (v < 0 || v >= static_cast<int>(vert_tri_.size())) return -1;
  return vert_tri_[v];
}

int Triangulation2D::find_edge(int a, int b) const {
  int t0 = vertex_simplex(a);
  if (t0 < 0) return -1;
  // rotate around a: in t, a = v[i]; the edge a -> v[i+1] is edge i+2 (prv(i)).
  int t = t0;
  for (int guard = 0; guard < 1 << 20; ++guard) {
    int i = slots_.v[3 * t] == a ? 0 : (slots_.v[3 * t + 1] == a ? 1 : 2);
    if (slots_.v[3 * t + nxt(i)] == b) return 3 * t + prv(i);
    // next triangle around a (clockwise): across edge a -> v[i+1] (edge prv(i))
    t = slots_.adj[3 * t + prv(i)] / 3;
    if (t == t0) break;
  }
  return -1;
}

bool Triangulation2D::set_constraint(int a, int b, bool on) {
  int s = find_edge(a, b);
  if (s < 0) return false;
  set_constraint_slot(s, on);
  return true;
}

void Triangulation2D::set_constraint_slot(int s, bool on) {
  int o = slots_.adj[s];
  uint8_t m1 = static_cast<uint8_t>(1u << (s % 3)), m2 = static_cast<uint8_t>(1u << (o % 3));
  if (on) {
    slots_.cons[s / 3] |= m1;
    slots_.cons[o / 3] |= m2;
  } else {
    slots_.cons[s / 3] &= static_cast<uint8_t>(~m1);
    slots_.cons[o / 3] &= static_cast<uint8_t>(~m2);
  }
}

// ---------------------------------------------------------------------------------------
// geometry of conflicts

bool Triangulation2D::conflict(int t, int p) const {
  const int32_t* v = &slots_.v[3 * t];
  for (int i = 0; i < 3; ++i) {
    if (v[i] == INFINITE_VERTEX) {
      int a = v[nxt(i)], b = v[prv(i)];
      int o = geom_.orient(a, b, p);
      if (o != 0) return o > 0;
      return geom_.in_diametral(a, b, p) > 0;
    }
  }
  return geom_.in_circle(v[0], v[1], v[2], p) > 0;
}

int Triangulation2D::locate(int p, int hint) {
  int t = hint;
  if (t < 0 || t >= num_slots() || !is_alive(t)) t = last_;
  if (t < 0 || !is_alive(t)) {
    for (t = 0; t < num_slots(); ++t)
      if (is_alive(t)) break;
  }
  if (is_ghost(t)) {
    int i = slots_.v[3 * t] == INFINITE_VERTEX ? 0 : (slots_.v[3 * t + 1] == INFINITE_VERTEX ? 1 : 2);
    t = slots_.adj[3 * t + i] / 3;
  }
  int from = -1;
  // Visibility walk. Each step crosses an edge whose line separates t from p; in a Delaunay
  // triangulation this terminates. The starting edge rotates to avoid systematic bias. A walk
  // longer than the number of slots has met a cycle (a triangulation that is not Delaunay in
  // the plane of its orientations: it cannot happen with exact points, but points rounded off
  // their plane can make one): it ends in a scan of every triangle, so no caller hangs here.
  for (int64_t step = 0;; ++step) {
    if (step > static_cast<int64_t>(num_slots()) + 16) return locate_by_scan(p);
    const int32_t* v = &slots_.v[3 * t];
    int start = walk_rot_;
    walk_rot_ = walk_rot_ == 2 ? 0 : walk_rot_ + 1;
    int next = -1;
    for (int k = 0; k < 3; ++k) {
      int e = (start + k) % 3;
      int n = slots_.adj[3 * t + e] / 3;
      if (n == from) continue;
      if (geom_.orient(v[nxt(e)], v[prv(e)], p) < 0) {
        next = n;
        break;
      }
    }
    if (next < 0) {
      // Also the edge we came through (skipped above) cannot separate: p was on its far side.
      return t;
    }
    if (is_ghost(next)) return next;
    from = t;
    t = next;
  }
}

int Triangulation2D::locate_by_scan(int p) const {
  int outside = -1;
  for (int t = 0; t < num_slots(); ++t) {
    if (!is_alive(t) || is_ghost(t)) continue;
    const int32_t* v = &slots_.v[3 * t];
    bool inside = true;
    for (int e = 0; e < 3; ++e) {
      if (geom_.orient(v[nxt(e)], v[prv(e)], p) >= 0) continue;
      inside = false;
      const int n = slots_.adj[3 * t + e] / 3;
      if (outside < 0 && is_ghost(n)) outside = n;  // p beyond this hull edge
    }
    if (inside) return t;
  }
  return outside >= 0 ? outside : last_;
}

// ---------------------------------------------------------------------------------------
// insertion

CavityStatus Triangulation2D::find_cavity(int p, int hint, bool stop_at_constraints) {
  cav_ok_ = false;
  cav_p_ = p;
  dup_of_ = -1;
  cavity_.clear();
  boundary_.clear();
  crossed_.clear();
  bconstr_.clear();
  if (last_ < 0) return CavityStatus::NotInitialized;
  int t = locate(p, hint);
  if (!conflict(t, p)) {
    // p is in the closure of real triangle t and not strictly inside its circumcircle: it is
    // one of t's vertices (every other point of a closed triangle is inside the open disk).
    const int32_t* v = &slots_.v[3 * t];
    for (int i = 0; i < 3; ++i) {
      if (geom_.orient(v[i], v[nxt(i)], p) == 0 && geom_.orient(v[prv(i)], v[i], p) == 0) {
        dup_of_ = v[i];
        break;
      }
    }
    return CavityStatus::Duplicate;
  }
  if (++epoch_ >= 0x7fffffffu) {
    std::fill(slots_.stamp, slots_.stamp + slots_.size(), 0u);
    epoch_ = 1;
  }
  const uint32_t IN = 2 * epoch_, OUT = 2 * epoch_ + 1;
  slots_.stamp[t] = IN;
  cavity_.push_back(t);
  stack_.clear();
  stack_.push_back(t);
  while (!stack_.empty()) {
    int c = stack_.back();
    stack_.pop_back();
    for (int e = 0; e < 3; ++e) {
      int n = slots_.adj[3 * c + e] / 3;
      uint32_t s = slots_.stamp[n];
      if (s == IN || s == OUT) continue;
      if (stop_at_constraints && is_constraint(c, e)) continue;
      if (conflict(n, p)) {
        slots_.stamp[n] = IN;
        cavity_.push_back(n);
        stack_.push_back(n);
      } else {
        slots_.stamp[n] = OUT;
      }
    }
  }
  for (int c : cavity_) {
    for (int e = 0; e < 3; ++e) {
      int slot = 3 * c + e;
      int o = slots_.adj[slot];
      if (slots_.stamp[o / 3] == IN) {
        if (is_constraint(c, e) && slot < o) crossed_.push_back(slot);
      } else {
        boundary_.push_back(slot);
        if (is_constraint(c, e)) bconstr_.push_back(slot);
      }
    }
  }
  cav_ok_ = true;
  return CavityStatus::Ready;
}

void Triangulation2D::commit() {
  if (!cav_ok_) return;
  cav_ok_ = false;
  const int p = cav_p_;
  ensure_vertex(p);
  bedges_.clear();
  for (int slot : boundary_) {
    int c = slot / 3, e = slot % 3;
    bedges_.push_back({slots_.v[3 * c + nxt(e)], slots_.v[3 * c + prv(e)], slots_.adj[slot],
                       static_cast<uint8_t>(is_constraint(c, e) ? 1 : 0)});
  }
  for (int c : cavity_) free_triangle(c);
  created_.clear();
  // (sized here, not with the vertices: most face meshes of a surface never get a commit)
  if (link_.size() != vert_tri_.size() + 1) link_.resize(vert_tri_.size() + 1, -1);
  auto lk = [&](int v) -> int32_t& { return link_[v == INFINITE_VERTEX ? link_.size() - 1 : v]; };
  // link_ holds stale values from earlier calls; it is written for every boundary start vertex
  // before being read, since the boundary is one closed cycle.
  for (const BEdge& be : bedges_) {
    int n = new_triangle(p, be.a, be.b);
    created_.push_back(n);
    slots_.adj[3 * n] = be.outside;
    slots_.adj[be.outside] = 3 * n;
    if (be.cons) {
      slots_.cons[n] |= 1u;
      slots_.cons[be.outside / 3] |= static_cast<uint8_t>(1u << (be.outside % 3));
    }
    lk(be.a) = n;
  }
  for (size_t i = 0; i < created_.size(); ++i) {
    int n = created_[i];
    int b = bedges_[i].b;
    int m = lk(b);  // the new triangle (p, b, .)
    // edge 1 of n is (b, p); edge 2 of m is (p, b)
    slots_.adj[3 * n + 1] = 3 * m + 2;
    slots_.adj[3 * m + 2] = 3 * n + 1;
    if (bedges_[i].a != INFINITE_VERTEX && b != INFINITE_VERTEX) {
      vert_tri_[p] = n;
      vert_tri_[bedges_[i].a] = n;
      vert_tri_[b] = n;
      last_ = n;
    }
  }
  ++num_vertices_;
}

InsertStatus Triangulation2D::insert(int p, int hint) {
  const CavityStatus s = find_cavity(p, hint, false);
  if (s == CavityStatus::Ready) commit();
  return insert_status(s);
}

// ---------------------------------------------------------------------------------------
// self-check

bool Triangulation2D::is_valid(int level, std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  int ghosts = 0, reals = 0;
  for (int t = 0; t < num_slots(); ++t) {
    if (!is_alive(t)) continue;
    const int32_t* v = &slots_.v[3 * t];
    int inf = 0;
    for (int i = 0; i < 3; ++i) inf += v[i] == INFINITE_VERTEX;
    if (inf > 1) return fail("triangle " + std::to_string(t) + " has two infinite vertices");
    if (inf) ++ghosts; else ++reals;
    for (int e = 0; e < 3; ++e) {
      int o = slots_.adj[3 * t + e];
      if (o < 0 || o / 3 >= num_slots() || !is_alive(o / 3))
        return fail("triangle " + std::to_string(t) + " edge " + std::to_string(e) +
                    " has a dead or missing neighbour");
      if (slots_.adj[o] != 3 * t + e)
        return fail("adjacency not symmetric at triangle " + std::to_string(t));
      int u = o / 3, f = o % 3;
      if (slots_.v[3 * u + nxt(f)] != v[prv(e)] || slots_.v[3 * u + prv(f)] != v[nxt(e)])
        return fail("neighbours " + std::to_string(t) + ", " + std::to_string(u) +
                    " disagree on their shared edge");
      if (is_constraint(t, e) != is_constraint(u, f))
        return fail("constraint flag differs across an edge of triangle " + std::to_string(t));
    }
    if (!inf && geom_.orient(v[0], v[1], v[2]) <= 0)
      return fail("triangle " + std::to_string(t) + " is not counterclockwise (or flat)");
  }
  if (reals == 0) return fail("no real triangle");
  if (level >= 1) {
    for (int t = 0; t < num_slots(); ++t) {
      if (!is_alive(t)) continue;
      for (int e = 0; e < 3; ++e) {
        int o = slots_.adj[3 * t + e];
        int q = slots_.v[o];  // apex of the neighbour, opposite the shared edge
        if (q == INFINITE_VERTEX) continue;
        if (conflict(t, q))
          return fail("vertex " + std::to_string(q) + " is strictly inside the open circle of "
                      "triangle " + std::to_string(t) + " (not locally Delaunay)");
      }
    }
  }
  return true;
}

bool Triangulation2D::debug_corrupt(int mode) {
  for (int t = 0; t < num_slots(); ++t) {
    if (!is_alive(t) || is_ghost(t)) continue;
    if (mode == 1) {
      std::swap(slots_.v[3 * t + 1], slots_.v[3 * t + 2]);
      return true;
    }
    for (int e = 0; e < 3; ++e) {
      const int o = slots_.adj[3 * t + e], u = o / 3, f = o % 3;
      if (is_ghost(u)) continue;
      const int a = slots_.v[3 * t + e], b = slots_.v[3 * t + nxt(e)], c = slots_.v[3 * t + prv(e)];
      const int d = slots_.v[3 * u + f];
      if (geom_.orient(a, b, d) <= 0 || geom_.orient(d, c, a) <= 0) continue;
      const int n_ca = slots_.adj[3 * t + nxt(e)], n_ab = slots_.adj[3 * t + prv(e)];
      const int n_bd = slots_.adj[3 * u + nxt(f)], n_dc = slots_.adj[3 * u + prv(f)];
      auto set = [&](int x, int i, int v, int nb) {
        slots_.v[3 * x + i] = v;
        slots_.adj[3 * x + i] = nb;
        if (nb >= 0) slots_.adj[nb] = 3 * x + i;
      };
      slots_.cons[t] = slots_.cons[u] = 0;
      set(t, 0, a, n_bd);
      set(t, 1, b, -1);
      set(t, 2, d, n_ab);
      set(u, 0, d, n_ca);
      set(u, 1, c, -1);
      set(u, 2, a, n_dc);
      slots_.adj[3 * t + 1] = 3 * u + 1;
      slots_.adj[3 * u + 1] = 3 * t + 1;
      vert_tri_[a] = vert_tri_[b] = vert_tri_[d] = t;
      vert_tri_[c] = u;
      return true;
    }
  }
  return false;
}

}  // namespace incremesh
