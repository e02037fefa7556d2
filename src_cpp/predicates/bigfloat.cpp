// bigfloat.cpp: exact arithmetic for the predicates' exact stage (see bigfloat.hpp).
#include "predicates/bigfloat.hpp"

#include "predicates/double_bits.hpp"

#include <algorithm>
#include <cmath>

namespace incremesh {

namespace {
using u128 = unsigned __int128;

int phase_of(int64_t e) { return static_cast<int>(((e % 32) + 32) % 32); }
}  // namespace

BigFloat::BigFloat(double x) {
  uint64_t m;
  int e;
  bool neg;
  if (!double_parts(x, &m, &e, &neg)) return;
  // The phase is that of x's leading 53 bits (x = m' 2^piece, m' in [2^52, 2^53)): for a
  // subnormal, m's leading bit at position p gives piece = p - 1126.
  const int64_t piece = e == -1074 && m < (uint64_t(1) << 52) ? (63 - __builtin_clzll(m)) - 1126 : e;
  inline_[0] = m;
  size_ = 1;
  exp_ = e;
  phase_ = static_cast<uint8_t>(phase_of(piece));
  neg_ = neg;
}

BigFloat::BigFloat(const BigFloat& o) : size_(0), cap_(kInline), exp_(o.exp_), phase_(o.phase_), neg_(o.neg_) {
  reserve(o.size_);
  std::memcpy(data(), o.data(), sizeof(uint64_t) * static_cast<size_t>(o.size_));
  size_ = o.size_;
}

BigFloat::BigFloat(BigFloat&& o) noexcept : size_(o.size_), cap_(o.cap_), exp_(o.exp_), phase_(o.phase_), neg_(o.neg_) {
  if (o.heap_) {
    heap_ = std::move(o.heap_);
  } else {
    std::memcpy(inline_, o.inline_, sizeof(uint64_t) * static_cast<size_t>(o.size_));
    cap_ = kInline;
  }
  o.size_ = 0;
  o.cap_ = kInline;
}

BigFloat& BigFloat::operator=(const BigFloat& o) {
  if (this == &o) return *this;
  size_ = 0;
  reserve(o.size_);
  std::memcpy(data(), o.data(), sizeof(uint64_t) * static_cast<size_t>(o.size_));
  size_ = o.size_;
  exp_ = o.exp_;
  phase_ = o.phase_;
  neg_ = o.neg_;
  return *this;
}

BigFloat& BigFloat::operator=(BigFloat&& o) noexcept {
  if (this == &o) return *this;
  if (o.heap_) {
    heap_ = std::move(o.heap_);
    cap_ = o.cap_;
  } else {
    heap_.reset();
    cap_ = kInline;
    std::memcpy(inline_, o.inline_, sizeof(uint64_t) * static_cast<size_t>(o.size_));
  }
  size_ = o.size_;
  exp_ = o.exp_;
  phase_ = o.phase_;
  neg_ = o.neg_;
  o.size_ = 0;
  o.cap_ = kInline;
  return *this;
}

void BigFloat::reserve(int n) {
  if (n <= cap_) return;
  int cap = std::max(n, 2 * cap_);
  std::unique_ptr<uint64_t[]> fresh(new uint64_t[static_cast<size_t>(cap)]);
  std::memcpy(fresh.get(), data(), sizeof(uint64_t) * static_cast<size_t>(size_));
  heap_ = std::move(fresh);
  cap_ = cap;
}

void BigFloat::normalize() {
  uint64_t* d = data();
  while (size_ > 0 && d[size_ - 1] == 0) --size_;
  int low = 0;
  while (low < size_ && d[low] == 0) ++low;
  if (low > 0) {
    std::memmove(d, d + low, sizeof(uint64_t) * static_cast<size_t>(size_ - low));
    size_ -= low;
    exp_ += 64 * static_cast<int64_t>(low);
  }
  if (size_ == 0) {
    exp_ = 0;
    phase_ = 0;
    neg_ = false;
  }
}

uint32_t BigFloat::bits32(int64_t pos) const {
  const uint64_t* d = data();
  const int64_t r = pos - exp_;
  auto limb = [&](int64_t i) -> uint64_t { return i >= 0 && i < size_ ? d[i] : 0; };
  const int64_t i = r >= 0 ? r / 64 : -((-r + 63) / 64);
  const int off = static_cast<int>(r - 64 * i);
  uint64_t v = limb(i) >> off;
  if (off > 0) v |= limb(i + 1) << (64 - off);
  return static_cast<uint32_t>(v);
}

BigFloat BigFloat::add(const BigFloat& a, const BigFloat& b, bool negate_b) {
  const bool bneg = negate_b ? !b.neg_ : b.neg_;
  if (b.size_ == 0) return a;
  if (a.size_ == 0) {
    BigFloat r(b);
    r.neg_ = bneg;
    return r;
  }
  const uint8_t phase = a.phase_ == b.phase_ || a.piece_exp() <= b.piece_exp() ? a.phase_ : b.phase_;
  // X: the operand with the larger exponent, shifted left by s bits onto Y's exponent; the
  // result is formed in place from X << s, then Y is added to it or subtracted.
  const bool a_is_x = a.exp_ >= b.exp_;
  const BigFloat& X = a_is_x ? a : b;
  const BigFloat& Y = a_is_x ? b : a;
  const bool xneg = a_is_x ? a.neg_ : bneg, yneg = a_is_x ? bneg : a.neg_;
  const int64_t s = X.exp_ - Y.exp_;
  const int ls = static_cast<int>(s / 64), bs = static_cast<int>(s % 64);
  const int xs = X.size_, ys = Y.size_;
  const int nx = xs + ls + (bs != 0 ? 1 : 0);
  const int n = std::max(nx, ys);
  BigFloat r;
  r.reserve(n + 1);
  uint64_t* rd = r.data();
  const uint64_t* xd = X.data();
  const uint64_t* yd = Y.data();
  for (int i = 0; i < ls; ++i) rd[i] = 0;
  if (bs == 0) {
    for (int j = 0; j < xs; ++j) rd[ls + j] = xd[j];
  } else {
    uint64_t carry = 0;
    for (int j = 0; j < xs; ++j) {
      rd[ls + j] = (xd[j] << bs) | carry;
      carry = xd[j] >> (64 - bs);
    }
    rd[ls + xs] = carry;
  }
  for (int i = nx; i < n; ++i) rd[i] = 0;
  if (xneg == yneg) {
    uint64_t carry = 0;
    int i = 0;
    for (; i < ys; ++i) {
      const u128 t = static_cast<u128>(rd[i]) + yd[i] + carry;
      rd[i] = static_cast<uint64_t>(t);
      carry = static_cast<uint64_t>(t >> 64);
    }
    for (; i < n && carry != 0; ++i) {
      rd[i] += 1;
      carry = rd[i] == 0 ? 1 : 0;
    }
    rd[n] = carry;
    r.size_ = n + 1;
    r.neg_ = xneg;
  } else {
    int c = 0;  // |X << s| against |Y|
    for (int i = n - 1; i >= 0 && c == 0; --i) {
      const uint64_t u = rd[i], v = i < ys ? yd[i] : 0;
      if (u != v) c = u > v ? 1 : -1;
    }
    if (c == 0) return BigFloat();
    uint64_t borrow = 0;
    for (int i = 0; i < n; ++i) {
      const uint64_t v = i < ys ? yd[i] : 0;
      const uint64_t u = c > 0 ? rd[i] : v, w = c > 0 ? v : rd[i];
      const uint64_t d1 = u - w;
      const uint64_t b1 = u < w ? 1 : 0;
      rd[i] = d1 - borrow;
      borrow = b1 | (d1 < borrow ? 1 : 0);
    }
    r.size_ = n;
    r.neg_ = c > 0 ? xneg : yneg;
  }
  r.exp_ = Y.exp_;
  r.phase_ = phase;
  r.normalize();
  return r;
}

BigFloat operator*(const BigFloat& a, const BigFloat& b) {
  BigFloat r;
  if (a.size_ == 0 || b.size_ == 0) return r;
  r.exp_ = a.exp_ + b.exp_;
  r.phase_ = static_cast<uint8_t>((a.phase_ + b.phase_) & 31);
  r.neg_ = a.neg_ != b.neg_;
  if (a.size_ == 1 && b.size_ == 1) {  // the common case: two doubles' significands
    const u128 t = static_cast<u128>(a.data()[0]) * b.data()[0];
    r.inline_[0] = static_cast<uint64_t>(t);
    r.inline_[1] = static_cast<uint64_t>(t >> 64);
    r.size_ = 2;
    r.normalize();
    return r;
  }
  const int n = a.size_ + b.size_;
  r.reserve(n);
  uint64_t* rd = r.data();
  for (int i = 0; i < n; ++i) rd[i] = 0;
  const uint64_t* ad = a.data();
  const uint64_t* bd = b.data();
  for (int i = 0; i < a.size_; ++i) {
    uint64_t carry = 0;
    const u128 ai = ad[i];
    for (int j = 0; j < b.size_; ++j) {
      const u128 t = ai * bd[j] + rd[i + j] + carry;
      rd[i + j] = static_cast<uint64_t>(t);
      carry = static_cast<uint64_t>(t >> 64);
    }
    rd[i + b.size_] = carry;
  }
  r.size_ = n;
  r.normalize();
  return r;
}

double BigFloat::to_double() const {
  if (size_ == 0) return 0.0;
  const int64_t pe = piece_exp();
  const uint64_t top = data()[size_ - 1];
  const int64_t high = exp_ + 64 * static_cast<int64_t>(size_ - 1) + (63 - __builtin_clzll(top));
  const int64_t ktop = (high - pe) / 32;  // high >= pe
  double v = 0.0;
  for (int64_t k = ktop; k >= 0 && k >= ktop - 2; --k)
    v += std::ldexp(static_cast<double>(bits32(pe + 32 * k)), static_cast<int>(32 * k + pe));
  return neg_ ? -v : v;
}

}  // namespace incremesh
