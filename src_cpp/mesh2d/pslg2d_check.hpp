// incremesh: validation of a planar straight-line graph before meshing (bad input).
//
// Owns: the exact checks that a 2D PSLG is one the mesher accepts: finite, in-range
// coordinates; no duplicate vertices; segments with valid, distinct end points, no duplicate
// segment; no segment passing through a vertex; no two segments crossing. Every sign comes
// from the predicate layer; candidates are found by a sweep over x.
#pragma once

#include "mesh2d/mesh2d.hpp"

namespace incremesh {

// Ok or the first problem found (out->bad_a / bad_b name the elements).
Mesh2DStatus check_pslg2d(const Mesh2DInput& in, Mesh2DOutput* out);

}  // namespace incremesh
