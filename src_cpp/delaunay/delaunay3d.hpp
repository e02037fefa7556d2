// delaunay3d.hpp — the standalone Delaunay tetrahedralization of a point array.
//
// Owns: the driver behind incremesh.delaunay3d: insertion order (BRIO + Hilbert,
// or as given), the choice of the first tetrahedron, duplicate handling, and the output in
// the caller's point indices. The triangulation itself is Triangulation3D.
//
// The points are stored in insertion order (store id k is the k-th point inserted), so that
// consecutive insertions touch neighbouring memory; the output maps ids back.
//
// Insertion order and degeneracy: with open balls the tetrahedralization of a degenerate
// set depends on the order. The driver inserts the first four affinely independent points
// of the order first (the first point; the next one distinct from it; the next one not
// collinear with those; the next one not coplanar with those), then every other point in
// the order, skipped ones included.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/point_store.hpp"
#include "delaunay/triangulation3d.hpp"

namespace incremesh {

enum class Delaunay3DStatus : int8_t {
  Ok = 0,
  TooFewPoints,  // fewer than 4 points
  Degenerate,    // fewer than 4 affinely independent points
  Duplicate,     // point bad_b equals point bad_a (merge_duplicates off)
};

class Delaunay3DRun {
 public:
  Delaunay3DStatus status = Delaunay3DStatus::Ok;
  int64_t bad_a = -1, bad_b = -1;  // Duplicate: bad_a < bad_b, the same point
  // With merge_duplicates: index_map[i] = the smallest index of a point equal to point i.
  std::vector<int64_t> index_map;

  int64_t num_tets() const { return tri_ ? tri_->num_finite_tets() : 0; }
  // Frees all but the tetrahedra's vertices (and the index map): call before allocating
  // the output so that the peak memory holds only the vertices and the output.
  void release();
  // Writes num_tets() rows of 4 indices into the caller's points (positively oriented),
  // in slot order (deterministic). Calls release() first if needed.
  void write_tets(int64_t* out);
  const Triangulation3D* triangulation() const { return tri_.get(); }

 private:
  friend std::unique_ptr<Delaunay3DRun> delaunay3d_run(const double*, int64_t, bool, bool);
  std::unique_ptr<PointStore> store_;
  std::unique_ptr<Triangulation3D> tri_;
  std::vector<int64_t> original_;  // store id -> index of the caller's point
  bool released_ = false;
};

// xyz: n points, 3 coordinates each (row-major), every coordinate finite with |x| <= 2^100
// (the caller checks). given_order: insert in index order instead of BRIO.
std::unique_ptr<Delaunay3DRun> delaunay3d_run(const double* xyz, int64_t n, bool given_order,
                                              bool merge_duplicates);

}  // namespace incremesh
