// spatial_sort.hpp — insertion orders for the incremental Delaunay kernels (2D and 3D).
//
// Owns: the biased randomized insertion order (BRIO, Amenta, Choi and Rote 2003) with
// each round sorted along a Hilbert curve. Bowyer–Watson insertion (paper Section 2.2)
// is fast when consecutive points are close (the point-location walk from the previous
// insertion is short, and the triangulation's memory is touched locally), and its
// expected work stays near-linear when the order is randomized at coarse scales. BRIO
// gives both: the points are split at random into rounds of doubling size (round k holds
// about half of the points not in rounds 0..k-1, counted from the end), rounds are
// inserted in order, and inside a round the points follow a Hilbert curve.
//
// Determinism: the result depends only on the coordinates (bit for bit), n, dim and the
// seed. The random split uses splitmix64; the Hilbert keys come from coordinates
// quantised on the bounding box (a pure ordering heuristic: no geometric decision is
// taken from them, so rounding here cannot affect the correctness of a triangulation).
// Ties between equal keys are broken by point index.
#pragma once

#include <cstdint>
#include <vector>

namespace incremesh {

// Hilbert curve index of a point with integer coordinates q[0..dim-1], each < 2^bits,
// dim in {2, 3}, dim*bits <= 64. Consecutive indices are neighbouring grid cells.
uint64_t hilbert_index(const uint32_t* q, int dim, int bits);

// The 21 low bits of x moved apart: bit b goes to bit 3 b.
inline uint64_t spread_bits3(uint32_t x32) {
  uint64_t x = x32 & 0x1FFFFFu;
  x = (x | (x << 32)) & 0x001F00000000FFFFULL;
  x = (x | (x << 16)) & 0x001F0000FF0000FFULL;
  x = (x | (x << 8)) & 0x100F00F00F00F00FULL;
  x = (x | (x << 4)) & 0x10C30C30C30C30C3ULL;
  x = (x | (x << 2)) & 0x1249249249249249ULL;
  return x;
}
// Morton (Z-order) index of a point with integer coordinates q[0..2], each < 2^21.
inline uint64_t morton_index3(const uint32_t* q) {
  return spread_bits3(q[0]) | spread_bits3(q[1]) << 1 | spread_bits3(q[2]) << 2;
}

// Indices 0..n-1 sorted along a Hilbert curve over a grid on the bounding box of the points
// (about 512 cells per point; xyz holds n points of dim coordinates, row-major). Ties (points
// in one cell) are broken by index.
std::vector<int32_t> hilbert_order(const double* xyz, int n, int dim);

// The BRIO insertion order: a permutation of 0..n-1. dim in {2, 3}.
std::vector<int32_t> brio_order(const double* xyz, int n, int dim, uint64_t seed = 0);

}  // namespace incremesh
