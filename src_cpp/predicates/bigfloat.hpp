// bigfloat.hpp: exact binary floating-point numbers of unbounded precision and range.
//
// The exact stage of the predicate layer (predicates.hpp) evaluates each predicate's
// polynomial in this type. A BigFloat is  (-1)^neg * M * 2^exp  with M an unsigned integer
// of any length (64-bit limbs, little endian) and exp a 64-bit exponent. Every finite double
// converts exactly, and +, -, * are exact, so any polynomial in doubles is evaluated
// without rounding, whatever the magnitudes (no underflow, no overflow). Only the sign of
// the final value is ever read.
//
// This is deliberately simple (schoolbook multiplication, no division): the exact stage
// runs only when the floating-point filters cannot decide, on polynomials of degree <= 12.
// Small values live in an inline buffer, so typical evaluations do not allocate.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>

namespace incremesh {

class BigFloat {
 public:
  BigFloat() = default;
  explicit BigFloat(double x);
  BigFloat(const BigFloat& o);
  BigFloat(BigFloat&& o) noexcept;
  BigFloat& operator=(const BigFloat& o);
  BigFloat& operator=(BigFloat&& o) noexcept;
  ~BigFloat() = default;

  friend BigFloat operator+(const BigFloat& a, const BigFloat& b) { return add(a, b, false); }
  friend BigFloat operator-(const BigFloat& a, const BigFloat& b) { return add(a, b, true); }
  friend BigFloat operator*(const BigFloat& a, const BigFloat& b);
  BigFloat operator-() const {
    BigFloat r(*this);
    if (r.size_ > 0) r.neg_ = !r.neg_;
    return r;
  }

  int sign() const { return size_ == 0 ? 0 : (neg_ ? -1 : 1); }
  bool is_zero() const { return size_ == 0; }
  // Nearest double is not needed by the predicates; to_double() is an approximation (the
  // sum, in doubles, of the value's three highest 32-bit pieces, see piece_exp()) for the
  // constructions' final rounding, diagnostics and tests.
  double to_double() const;

 private:
  static constexpr int kInline = 10;  // 640 bits without allocating
  static BigFloat add(const BigFloat& a, const BigFloat& b, bool negate_b);
  void reserve(int n);  // capacity for n limbs, contents preserved
  void normalize();     // strip zero limbs at both ends; zero has size 0, exp 0, neg false, phase 0
  uint64_t* data() { return heap_ ? heap_.get() : inline_; }
  const uint64_t* data() const { return heap_ ? heap_.get() : inline_; }
  // to_double's pieces: the value in 32-bit pieces at the bit positions piece_exp() + 32 k,
  // piece_exp() the largest such position <= the lowest set bit with piece_exp() = phase_
  // (mod 32). The phase follows the expression (a double's own exponent, sums take the phase
  // of the operand with the lower piece_exp(), products add phases), so to_double is a
  // function of how a value was computed as well as of the value.
  int64_t piece_exp() const {
    if (size_ == 0) return 0;
    const int64_t low = exp_ + __builtin_ctzll(data()[0]);  // limb 0 is nonzero (normalized)
    const int64_t d = low - phase_;
    return phase_ + 32 * (d >= 0 ? d / 32 : -((-d + 31) / 32));
  }
  uint32_t bits32(int64_t pos) const;  // bits [pos, pos + 32) of the magnitude, pos absolute

  uint64_t inline_[kInline];
  std::unique_ptr<uint64_t[]> heap_;
  int32_t size_ = 0;
  int32_t cap_ = kInline;
  int64_t exp_ = 0;  // value = +-(sum limb[i] 2^(64 i)) * 2^exp_
  uint8_t phase_ = 0;  // 0..31, see piece_exp()
  bool neg_ = false;
};

}  // namespace incremesh
