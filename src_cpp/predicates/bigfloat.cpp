// bigfloat.cpp: exact arithmetic for the predicates' exact stage (see bigfloat.hpp).
#include "predicates/bigfloat.hpp"

#include <algorithm>
#include <cmath>

namespace incremesh {

BigFloat::BigFloat(double x) {
  if (x == 0.0) return;
  int e = 0;
  double f = std::frexp(std::fabs(x), &e);  // |x| = f 2^e, f in [0.5, 1)
  // f * 2^53 is an integer below 2^53 (exact: scaling by a power of two).
  uint64_t m = static_cast<uint64_t>(std::ldexp(f, 53));
  inline_[0] = static_cast<uint32_t>(m & 0xffffffffu);
  inline_[1] = static_cast<uint32_t>(m >> 32);
  size_ = 2;
  exp_ = static_cast<int64_t>(e) - 53;
  neg_ = x < 0;
  normalize();
}

BigFloat::BigFloat(const BigFloat& o) : size_(0), cap_(kInline), exp_(o.exp_), neg_(o.neg_) {
  reserve(o.size_);
  std::memcpy(data(), o.data(), sizeof(uint32_t) * static_cast<size_t>(o.size_));
  size_ = o.size_;
}

BigFloat::BigFloat(BigFloat&& o) noexcept : size_(o.size_), cap_(o.cap_), exp_(o.exp_), neg_(o.neg_) {
  if (o.heap_) {
    heap_ = std::move(o.heap_);
  } else {
    std::memcpy(inline_, o.inline_, sizeof(uint32_t) * static_cast<size_t>(o.size_));
    cap_ = kInline;
  }
  o.size_ = 0;
  o.cap_ = kInline;
}

BigFloat& BigFloat::operator=(const BigFloat& o) {
  if (this == &o) return *this;
  size_ = 0;
  reserve(o.size_);
  std::memcpy(data(), o.data(), sizeof(uint32_t) * static_cast<size_t>(o.size_));
  size_ = o.size_;
  exp_ = o.exp_;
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
    std::memcpy(inline_, o.inline_, sizeof(uint32_t) * static_cast<size_t>(o.size_));
  }
  size_ = o.size_;
  exp_ = o.exp_;
  neg_ = o.neg_;
  o.size_ = 0;
  o.cap_ = kInline;
  return *this;
}

void BigFloat::reserve(int n) {
  if (n <= cap_) return;
  int cap = std::max(n, 2 * cap_);
  std::unique_ptr<uint32_t[]> fresh(new uint32_t[static_cast<size_t>(cap)]);
  std::memcpy(fresh.get(), data(), sizeof(uint32_t) * static_cast<size_t>(size_));
  heap_ = std::move(fresh);
  cap_ = cap;
}

void BigFloat::normalize() {
  uint32_t* d = data();
  while (size_ > 0 && d[size_ - 1] == 0) --size_;
  int low = 0;
  while (low < size_ && d[low] == 0) ++low;
  if (low > 0) {
    std::memmove(d, d + low, sizeof(uint32_t) * static_cast<size_t>(size_ - low));
    size_ -= low;
    exp_ += 32 * static_cast<int64_t>(low);
  }
  if (size_ == 0) {
    exp_ = 0;
    neg_ = false;
  }
}

namespace {

// out[0..n) = in[0..n_in) << shift bits; returns limbs written. out must hold n_in + shift/32 + 1.
int shift_left(const uint32_t* in, int n_in, int64_t shift, uint32_t* out) {
  const int limb_shift = static_cast<int>(shift / 32);
  const int bit_shift = static_cast<int>(shift % 32);
  for (int i = 0; i < limb_shift; ++i) out[i] = 0;
  if (bit_shift == 0) {
    for (int i = 0; i < n_in; ++i) out[limb_shift + i] = in[i];
    return limb_shift + n_in;
  }
  uint32_t carry = 0;
  for (int i = 0; i < n_in; ++i) {
    out[limb_shift + i] = (in[i] << bit_shift) | carry;
    carry = in[i] >> (32 - bit_shift);
  }
  out[limb_shift + n_in] = carry;
  return limb_shift + n_in + 1;
}

int compare_mag(const uint32_t* a, int na, const uint32_t* b, int nb) {
  while (na > 0 && a[na - 1] == 0) --na;
  while (nb > 0 && b[nb - 1] == 0) --nb;
  if (na != nb) return na < nb ? -1 : 1;
  for (int i = na - 1; i >= 0; --i) {
    if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
  }
  return 0;
}

}  // namespace

BigFloat BigFloat::add(const BigFloat& a, const BigFloat& b, bool negate_b) {
  const bool bneg = negate_b ? !b.neg_ : b.neg_;
  if (b.size_ == 0) return a;
  if (a.size_ == 0) {
    BigFloat r(b);
    r.neg_ = bneg;
    return r;
  }
  // Align both magnitudes to the smaller exponent.
  const int64_t e = std::min(a.exp_, b.exp_);
  const int64_t sa = a.exp_ - e, sb = b.exp_ - e;
  const int na = a.size_ + static_cast<int>(sa / 32) + 1;
  const int nb = b.size_ + static_cast<int>(sb / 32) + 1;
  BigFloat A, B;
  A.reserve(na);
  B.reserve(nb);
  A.size_ = shift_left(a.data(), a.size_, sa, A.data());
  B.size_ = shift_left(b.data(), b.size_, sb, B.data());
  BigFloat r;
  r.exp_ = e;
  const int n = std::max(A.size_, B.size_);
  r.reserve(n + 1);
  uint32_t* rd = r.data();
  const uint32_t* ad = A.data();
  const uint32_t* bd = B.data();
  if (a.neg_ == bneg) {
    uint64_t carry = 0;
    for (int i = 0; i < n; ++i) {
      uint64_t s = carry;
      if (i < A.size_) s += ad[i];
      if (i < B.size_) s += bd[i];
      rd[i] = static_cast<uint32_t>(s);
      carry = s >> 32;
    }
    rd[n] = static_cast<uint32_t>(carry);
    r.size_ = n + 1;
    r.neg_ = a.neg_;
  } else {
    const int c = compare_mag(ad, A.size_, bd, B.size_);
    if (c == 0) return BigFloat();
    const uint32_t* big = c > 0 ? ad : bd;
    const uint32_t* small = c > 0 ? bd : ad;
    const int nbig = c > 0 ? A.size_ : B.size_;
    const int nsmall = c > 0 ? B.size_ : A.size_;
    int64_t borrow = 0;
    for (int i = 0; i < nbig; ++i) {
      int64_t d = static_cast<int64_t>(big[i]) - borrow - (i < nsmall ? static_cast<int64_t>(small[i]) : 0);
      borrow = d < 0 ? 1 : 0;
      if (d < 0) d += (int64_t(1) << 32);
      rd[i] = static_cast<uint32_t>(d);
    }
    r.size_ = nbig;
    r.neg_ = c > 0 ? a.neg_ : bneg;
  }
  r.normalize();
  return r;
}

BigFloat operator*(const BigFloat& a, const BigFloat& b) {
  BigFloat r;
  if (a.size_ == 0 || b.size_ == 0) return r;
  const int n = a.size_ + b.size_;
  r.reserve(n);
  uint32_t* rd = r.data();
  for (int i = 0; i < n; ++i) rd[i] = 0;
  const uint32_t* ad = a.data();
  const uint32_t* bd = b.data();
  for (int i = 0; i < a.size_; ++i) {
    uint64_t carry = 0;
    const uint64_t ai = ad[i];
    for (int j = 0; j < b.size_; ++j) {
      uint64_t t = ai * bd[j] + rd[i + j] + carry;
      rd[i + j] = static_cast<uint32_t>(t);
      carry = t >> 32;
    }
    rd[i + b.size_] = static_cast<uint32_t>(carry);
  }
  r.size_ = n;
  r.exp_ = a.exp_ + b.exp_;
  r.neg_ = a.neg_ != b.neg_;
  r.normalize();
  return r;
}

double BigFloat::to_double() const {
  double v = 0.0;
  const uint32_t* d = data();
  for (int i = size_ - 1; i >= 0 && i >= size_ - 3; --i) {
    v += std::ldexp(static_cast<double>(d[i]), static_cast<int>(32 * i + exp_));
  }
  return neg_ ? -v : v;
}

}  // namespace incremesh
