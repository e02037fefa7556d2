// incremesh: the standalone 2D Delaunay drivers over Triangulation2D.
//
// Owns: building the Delaunay triangulation of a list of vertex ids of a PointStore, planar
// (`incremesh.delaunay2d`) or inside one face plane in 3D (`incremesh.triangulate_in_plane`),
// with the insertion order (BRIO or given), duplicate detection and the named errors for
// degenerate input (too few points, duplicates, all points collinear, off the face plane).
// The statuses are mapped to Python exceptions by the bindings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/point_store.hpp"

namespace incremesh {

enum class Delaunay2DStatus { Ok, TooFewPoints, AllCollinear, Duplicate, NotCoplanar };

struct Delaunay2DResult {
  Delaunay2DStatus status = Delaunay2DStatus::Ok;
  std::vector<int32_t> triangles;  // 3 per triangle, positions in the input list, ccw
  std::vector<int64_t> index_map;  // input position -> representative position (merge mode)
  int bad_a = -1, bad_b = -1;      // offending input positions (duplicate pair, off-plane point)
  int axis = -1, sign = 1;         // the projection used in face mode
  std::string invalid;             // check_level >= 0: is_valid's message (empty if valid)
};

// Triangulate the vertices `ids` (positions 0..n-1 of the result refer to this list).
// order_given: insert in list order; otherwise BRIO order. dim-2 store: planar. dim-3 store:
// the points must be exactly coplanar (checked); triangles are oriented so that the first
// non-collinear triple of the list (in list order) is counterclockwise.
Delaunay2DResult delaunay2d_ids(const PointStore& store, const std::vector<int32_t>& ids,
                                bool order_given, bool merge_duplicates, uint64_t seed = 0, int check_level = -1, int corrupt = 0);

}  // namespace incremesh
