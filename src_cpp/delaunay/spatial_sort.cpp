// spatial_sort.cpp — BRIO rounds sorted along a Hilbert curve (see spatial_sort.hpp).
//
// The Hilbert index is computed with Skilling's transpose formulation ("Programming the
// Hilbert curve", AIP Conf. Proc. 707, 2004): the axes are turned, bit plane by bit
// plane from the most significant, into the "transposed" Hilbert index, whose bits are
// then interleaved into one integer.
#include "delaunay/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace incremesh {

namespace {

// The bits of x (x < 2^21 for dim 3) moved apart: bit b goes to bit dim * b.
template <int dim>
uint64_t spread_bits(uint32_t x32);
template <>
inline uint64_t spread_bits<3>(uint32_t x32) {
  return spread_bits3(x32);
}
template <>
inline uint64_t spread_bits<2>(uint32_t x32) {
  uint64_t x = x32;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFULL;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFULL;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0FULL;
  x = (x | (x << 2)) & 0x3333333333333333ULL;
  x = (x | (x << 1)) & 0x5555555555555555ULL;
  return x;
}

// hilbert_index for a dimension fixed at compile time (its loops unrolled); the same bits.
template <int dim>
uint64_t hilbert_index_of(const uint32_t* q, int bits) {
  uint32_t x[3] = {0, 0, 0};
  for (int k = 0; k < dim; ++k) x[k] = q[k];
  // Undo the excess work: for each bit plane from the top, invert or exchange the
  // low bits so that every sub-cube is visited in the curve's orientation.
  // Branch-free: `set` is all ones when bit b of axis k is set.
  for (int b = bits - 1; b > 0; --b) {
    const uint32_t low = (uint32_t{1} << b) - 1;
    for (int k = 0; k < dim; ++k) {
      const uint32_t set = 0u - ((x[k] >> b) & 1u);
      const uint32_t swap = (x[0] ^ x[k]) & low & ~set;  // exchange when clear
      x[0] ^= (low & set) | swap;                        // invert when set
      x[k] ^= swap;
    }
  }
  // Only the low `bits` bits of each axis count (the steps above never move higher bits down).
  const uint32_t all = bits >= 32 ? ~uint32_t{0} : (uint32_t{1} << bits) - 1;
  for (int k = 0; k < dim; ++k) x[k] &= all;
  // Gray encoding of the transposed index.
  for (int k = 1; k < dim; ++k) x[k] ^= x[k - 1];
  // flip = the XOR over the set bits b >= 1 of x[dim - 1] of the mask of the b bits below b:
  // bit i of flip is the parity of the bits above i, a suffix XOR of x[dim - 1] >> 1.
  uint32_t flip = x[dim - 1] >> 1;
  flip ^= flip >> 1;
  flip ^= flip >> 2;
  flip ^= flip >> 4;
  flip ^= flip >> 8;
  flip ^= flip >> 16;
  for (int k = 0; k < dim; ++k) x[k] ^= flip;
  // Interleave: bit b of axis k becomes bit dim * b + (dim - 1 - k) of the index (the most
  // significant bit of the index is the top bit of axis 0).
  uint64_t h = 0;
  for (int k = 0; k < dim; ++k) h |= spread_bits<dim>(x[k]) << (dim - 1 - k);
  return h;
}

// splitmix64 (Steele, Lea and Flood 2014): a tiny, well-mixed, fully specified generator,
// so the order is the same on every platform and standard library.
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform integer in [0, bound), bound >= 1 (multiply-shift; the tiny bias of the
  // plain product is irrelevant for an insertion-order heuristic, and it is exact and
  // deterministic).
  uint64_t below(uint64_t bound) {
    return static_cast<uint64_t>((static_cast<unsigned __int128>(next()) * bound) >> 64);
  }
};

// Bits per coordinate of the quantisation grid: enough for about 512 cells per point (finer
// grids only slow the key computation down), at most 3 * 21 = 63 and 2 * 31 = 62 bits.
int grid_bits(int n, int dim) {
  int log2n = 0;
  while (log2n < 62 && (int64_t{1} << log2n) < n) ++log2n;
  const int bits = (log2n + 9 + dim - 1) / dim;
  return std::min(std::max(bits, 1), dim == 3 ? 21 : 31);
}

// Hilbert keys of all points, on a grid over their bounding box (one scale for all axes
// so that the curve's locality follows the geometry of anisotropic point sets).
std::vector<uint64_t> hilbert_keys(const double* xyz, int n, int dim) {
  std::vector<uint64_t> keys(static_cast<size_t>(n), 0);
  if (n == 0) return keys;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int k = 0; k < dim; ++k) lo[k] = hi[k] = xyz[k];
  for (int i = 1; i < n; ++i) {
    for (int k = 0; k < dim; ++k) {
      const double v = xyz[static_cast<size_t>(i) * dim + k];
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  }
  double extent = 0;
  for (int k = 0; k < dim; ++k) extent = std::max(extent, hi[k] - lo[k]);
  const int bits = grid_bits(n, dim);
  const double cells = std::ldexp(1.0, bits);  // 2^bits
  const double scale = (extent > 0 && std::isfinite(extent)) ? cells / extent : 0.0;
  const uint32_t top = static_cast<uint32_t>((uint64_t{1} << bits) - 1);
  for (int i = 0; i < n; ++i) {
    uint32_t q[3] = {0, 0, 0};
    for (int k = 0; k < dim; ++k) {
      const double v = (xyz[static_cast<size_t>(i) * dim + k] - lo[k]) * scale;
      // NaN and out-of-range values are clamped: the order is only a heuristic.
      q[k] = (v >= 0) ? (v < cells ? static_cast<uint32_t>(v) : top) : 0;
      if (q[k] > top) q[k] = top;
    }
    keys[static_cast<size_t>(i)] = dim == 3 ? hilbert_index_of<3>(q, bits) : hilbert_index_of<2>(q, bits);
  }
  return keys;
}

// Sorts idx[begin, end) by (key, index). When a key and an index fit in one 64-bit word
// together (key_bits + index_bits <= 64, every point set up to about 2^26 points), the pairs
// are packed as key << index_bits | index, whose integer order is the same lexicographic
// order, so the result is identical and the sort moves half the bytes with one comparison.
void sort_by_key(std::vector<int32_t>& idx, size_t begin, size_t end,
                 const std::vector<uint64_t>& keys, int key_bits) {
  int index_bits = 0;
  while (index_bits < 32 && (uint64_t{1} << index_bits) < keys.size()) ++index_bits;
  if (key_bits + index_bits <= 64) {
    std::vector<uint64_t> packed;
    packed.reserve(end - begin);
    for (size_t i = begin; i < end; ++i) {
      packed.push_back((keys[static_cast<size_t>(idx[i])] << index_bits) | static_cast<uint32_t>(idx[i]));
    }
    std::sort(packed.begin(), packed.end());
    const uint64_t index_mask = (uint64_t{1} << index_bits) - 1;
    for (size_t i = begin; i < end; ++i) idx[i] = static_cast<int32_t>(packed[i - begin] & index_mask);
    return;
  }
  std::vector<std::pair<uint64_t, int32_t>> tmp;
  tmp.reserve(end - begin);
  for (size_t i = begin; i < end; ++i) tmp.emplace_back(keys[static_cast<size_t>(idx[i])], idx[i]);
  std::sort(tmp.begin(), tmp.end());
  for (size_t i = begin; i < end; ++i) idx[i] = tmp[i - begin].second;
}

}  // namespace

uint64_t hilbert_index(const uint32_t* q, int dim, int bits) {
  return dim == 3 ? hilbert_index_of<3>(q, bits) : hilbert_index_of<2>(q, bits);
}

std::vector<int32_t> hilbert_order(const double* xyz, int n, int dim) {
  std::vector<int32_t> idx(static_cast<size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) idx[static_cast<size_t>(i)] = i;
  if (n <= 1) return idx;
  const std::vector<uint64_t> keys = hilbert_keys(xyz, n, dim);
  sort_by_key(idx, 0, idx.size(), keys, dim * grid_bits(n, dim));
  return idx;
}

std::vector<int32_t> brio_order(const double* xyz, int n, int dim, uint64_t seed) {
  std::vector<int32_t> idx(static_cast<size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) idx[static_cast<size_t>(i)] = i;
  if (n <= 1) return idx;
  // A uniformly random permutation (Fisher–Yates); its suffixes of sizes n/2, n/4, ...
  // are then random subsets, which is the BRIO round structure.
  SplitMix64 rng{seed ^ 0x6A09E667F3BCC909ULL};
  for (size_t i = idx.size() - 1; i > 0; --i) {
    const size_t j = static_cast<size_t>(rng.below(i + 1));
    std::swap(idx[i], idx[j]);
  }
  const std::vector<uint64_t> keys = hilbert_keys(xyz, n, dim);
  // Rounds, from the last (the larger half) to the first; rounds below MIN_ROUND points
  // are merged into the first one.
  constexpr size_t MIN_ROUND = 64;
  size_t end = idx.size();
  while (end > MIN_ROUND) {
    const size_t begin = end / 2;
    sort_by_key(idx, begin, end, keys, dim * grid_bits(n, dim));
    end = begin;
  }
  sort_by_key(idx, 0, end, keys, dim * grid_bits(n, dim));
  return idx;
}

}  // namespace incremesh
