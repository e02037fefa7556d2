// delaunay3d.cpp — driver of the standalone 3D Delaunay tetrahedralization (delaunay3d.hpp).
#include "delaunay/delaunay3d.hpp"

#include <algorithm>
#include <cmath>

#include "delaunay/spatial_sort.hpp"
#include "predicates/predicates.hpp"

namespace incremesh {

namespace {

bool same_coords(const double* p, const double* q) {
  // Input points are their doubles: equal coordinates are the same point, exactly.
  return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
}

bool collinear(const StaticBounds& sb, const double* a, const double* b, const double* c) {
  // Three points of space are collinear iff their projections on the three coordinate
  // planes all are (orient2d_projected, here through the static filter of the same points).
  for (int axis = 0; axis < 3; ++axis) {
    const int i = axis == 0 ? 1 : 0, j = axis == 2 ? 1 : 2;
    const double pa[2] = {a[i], a[j]}, pb[2] = {b[i], b[j]}, pc[2] = {c[i], c[j]};
    if (orient2d_static(sb, pa, pb, pc) != 0) return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<Delaunay3DRun> delaunay3d_run(const double* xyz, int64_t n, bool given_order,
                                              bool merge_duplicates) {
  auto run = std::make_unique<Delaunay3DRun>();
  if (n < 4) {
    run->status = Delaunay3DStatus::TooFewPoints;
    return run;
  }
  const int ni = static_cast<int>(n);
  std::vector<int32_t> order;
  if (given_order) {
    order.resize(static_cast<size_t>(n));
    for (int i = 0; i < ni; ++i) order[static_cast<size_t>(i)] = i;
  } else {
    order = brio_order(xyz, ni, 3, 0);
  }
  // Store id k = the k-th point of the order.
  run->store_ = std::make_unique<PointStore>(3);
  PointStore& store = *run->store_;
  store.reserve(ni);
  run->original_.resize(static_cast<size_t>(n));
  for (int k = 0; k < ni; ++k) {
    const int32_t i = order[static_cast<size_t>(k)];
    store.add_input(xyz + 3 * static_cast<size_t>(i));
    run->original_[static_cast<size_t>(k)] = i;
  }
  std::vector<int32_t>().swap(order);

  // Every coordinate difference is at most the bounding box's largest side. Points on a
  // lattice (integer or dyadic grids) are decided by plain double evaluations (the lattice
  // rule, predicates.hpp).
  const double extent = coordinate_extent(xyz, n);
  const double quantum = common_power_of_two(xyz, 3 * n);
  const StaticBounds sb = static_bounds_for_extent(extent, quantum);

  // The first tetrahedron: the first four affinely independent points of the order.
  int a = 0, b = -1, c = -1, d = -1;
  for (int k = 1; k < ni && b < 0; ++k) {
    if (!same_coords(store.coords(a), store.coords(k))) b = k;
  }
  for (int k = b + 1; b >= 0 && k < ni && c < 0; ++k) {
    if (!collinear(sb, store.coords(a), store.coords(b), store.coords(k))) c = k;
  }
  for (int k = c + 1; c >= 0 && k < ni && d < 0; ++k) {
    if (orient3d_static(sb, store.coords(a), store.coords(b), store.coords(c), store.coords(k)) != 0) d = k;
  }
  if (d < 0) {
    run->status = Delaunay3DStatus::Degenerate;
    return run;
  }
  run->tri_ = std::make_unique<Triangulation3D>(store);
  Triangulation3D& tri = *run->tri_;
  tri.track_generations(false);  // no slot handles are kept between insertions here
  tri.reserve_vertices(n);
  tri.set_static_filter_extent(extent, quantum);
  tri.init(a, b, c, d);

  std::vector<int32_t> same_as;  // merge: store id of the inserted vertex at the same point
  if (merge_duplicates) {
    same_as.resize(static_cast<size_t>(n));
    for (int k = 0; k < ni; ++k) same_as[static_cast<size_t>(k)] = k;
  }
  for (int k = 0; k < ni; ++k) {
    if (k == a || k == b || k == c || k == d) continue;
    int32_t dup = -1;
    const CavityStatus s = tri.find_cavity(k, Triangulation3D::NO_TET, &dup);
    if (s == CavityStatus::Ready) {
      tri.commit();
      continue;
    }
    if (!merge_duplicates) {
      const int64_t i = run->original_[static_cast<size_t>(dup)];
      const int64_t j = run->original_[static_cast<size_t>(k)];
      run->status = Delaunay3DStatus::Duplicate;
      run->bad_a = std::min(i, j);
      run->bad_b = std::max(i, j);
      run->tri_.reset();
      return run;
    }
    same_as[static_cast<size_t>(k)] = dup;
  }
  if (merge_duplicates) {
    // Each group of equal points is represented by its smallest caller index.
    std::vector<int64_t> smallest(run->original_);
    for (int k = 0; k < ni; ++k) {
      const size_t r = static_cast<size_t>(same_as[static_cast<size_t>(k)]);
      smallest[r] = std::min(smallest[r], run->original_[static_cast<size_t>(k)]);
    }
    run->index_map.resize(static_cast<size_t>(n));
    for (int k = 0; k < ni; ++k) {
      const size_t r = static_cast<size_t>(same_as[static_cast<size_t>(k)]);
      run->index_map[static_cast<size_t>(run->original_[static_cast<size_t>(k)])] = smallest[r];
    }
    for (int k = 0; k < ni; ++k) run->original_[static_cast<size_t>(k)] = smallest[static_cast<size_t>(k)];
  }
  return run;
}

void Delaunay3DRun::release() {
  if (!tri_ || released_) return;
  tri_->release_topology();
  tri_->compact_finite_tets();
  released_ = true;
}

void Delaunay3DRun::write_tets(int64_t* out) {
  if (!tri_) return;
  release();
  const int64_t rows = tri_->num_finite_tets();
  for (int64_t r = 0; r < rows; ++r) {
    const int32_t* v = tri_->compacted_row(r);
    for (int i = 0; i < 4; ++i) out[4 * r + i] = original_[static_cast<size_t>(v[i])];
  }
}

}  // namespace incremesh
