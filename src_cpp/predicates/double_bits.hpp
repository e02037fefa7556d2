// double_bits.hpp: a finite double taken apart exactly, for the exact stages (BigFloat, the
// lattice stage) and the static filters' lattice quantum.
#pragma once

#include <cstdint>
#include <cstring>

namespace incremesh {

// x = (-1)^neg * sig * 2^scale exactly, with sig < 2^53 (2^52 <= sig for a normal double,
// scale = -1074 for a subnormal one). false for +0 and -0 (nothing written). x finite.
inline bool double_parts(double x, uint64_t* sig, int* scale, bool* neg) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7FF);
  uint64_t s = bits & ((uint64_t{1} << 52) - 1);
  if (biased == 0 && s == 0) return false;
  int e = -1074;
  if (biased != 0) {
    s |= uint64_t{1} << 52;
    e = biased - 1075;
  }
  *sig = s;
  *scale = e;
  *neg = (bits >> 63) != 0;
  return true;
}

}  // namespace incremesh
