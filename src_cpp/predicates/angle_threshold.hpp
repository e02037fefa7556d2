// angle_threshold.hpp: input angles compared exactly with a threshold given in degrees (the
// small-angle classification of refine/features.hpp: which input features meet at an angle
// below the threshold, the hypothesis Section 6 of the paper relaxes).
//
// An angle phi in [0, 180] degrees is known exactly through its cosine c / sqrt(D), c and
// D > 0 polynomials in the input's doubles (a dot product; the product of two squared
// lengths). The threshold theta is a double number of degrees, a rational T. phi < theta is
// decided by comparing c^2 / D with cos^2 theta (and the signs of c and cos theta):
//   - for T a multiple of 30 or 45 degrees cos^2 theta is rational (1, 3/4, 1/2, 1/4, 0) and
//     the comparison is one exact sign (filter, then BigFloat);
//   - for every other rational T, cos^2 theta is irrational (Niven: cos 2 theta is rational at
//     a rational number of degrees only at multiples of 60 and 90 degrees), so it never equals
//     c^2 / D. An enclosure [lo, hi] of it (interval Taylor series in doubles, every operation
//     widened by one ulp outwards: rigorous under round-to-nearest) decides the comparison
//     when c^2 / D lies outside it, exactly (two signs). When c^2 / D lies inside (within about
//     1e-15 of cos^2 theta) the answer is "undecided" (kAngleUndecided); the caller treats the
//     angle as not small, the conservative side (the pair is then refined like any other).
// harness/checks/_angles.py decides the same comparisons with rationals, independently.
#pragma once

namespace incremesh {

constexpr int kAngleUndecided = 2;

class AngleThreshold {
 public:
  explicit AngleThreshold(double degrees);
  double degrees() const { return deg_; }
  // cos^2 theta = p / q exactly (small integers) when rational(); else within [lo, hi].
  bool rational() const { return rational_; }

  // sign(phi - theta) for the angle phi between the vectors x - z and y - z (dim 2 or 3
  // coordinates; both nonzero): -1 below, 0 equal, +1 above, kAngleUndecided.
  int compare_at(int dim, const double* z, const double* x, const double* y) const;
  // A vector and its squared length as the filter computed them (each value with its rounding
  // bound): the part of a comparison that Ray and Plane compute once.
  struct FilterVector {
    double v[3], err[3], len2, len2_err;
  };
  // The same for many pairs of rays from one point z: each ray's filter vector x - z and its
  // squared length, computed once. compare_at(ray(dim, z, x), ray(dim, z, y)) is
  // compare_at(dim, z, x, y) (the same filter operations on the same values; an uncertain
  // filter falls back to it).
  struct Ray {
    int dim;
    const double *z, *x;
    FilterVector a;  // x - z
  };
  static Ray ray(int dim, const double* z, const double* x);
  int compare_at(const Ray& r, const Ray& s) const;
  // sign(psi - theta) for the angle psi in [0, 90] between the segment z x and the plane of
  // o, p, q (3D, o p q not collinear, x != z).
  int compare_to_plane(const double* o, const double* p, const double* q, const double* z,
                       const double* x) const;
  // The same for many segments and one plane: the filter's normal (p - o) x (q - o) and its
  // squared length, computed once (each value with its rounding bound, as the filter has them).
  // compare_to_plane(plane(o, p, q), z, x) is compare_to_plane(o, p, q, z, x): the filter
  // performs the same operations on the same values, and an uncertain filter falls back to it.
  struct Plane {
    const double *o, *p, *q;
    FilterVector n;  // (p - o) x (q - o)
  };
  static Plane plane(const double* o, const double* p, const double* q);
  int compare_to_plane(const Plane& pl, const double* z, const double* x) const;
  // sign(phi - theta) for the angle between s1 (n1 x d) and s2 (n2 x d), d = b - a and n_i the
  // normal (p_i - o_i) x (q_i - o_i) of plane i (both containing a and b), s_i = +-1: the
  // dihedral angle between two half-planes bounded by the line ab, each given by the side of
  // ab it lies on in its plane (s_i = +1: the side n_i x d points to, the left of a -> b
  // about n_i).
  int compare_dihedral(const double* o1, const double* p1, const double* q1, int s1, const double* o2,
                       const double* p2, const double* q2, int s2, const double* a, const double* b) const;

 private:
  double deg_;
  bool rational_ = false;
  double p_ = 0, q_ = 1;    // cos^2 = p / q (rational)
  double lo_ = 0, hi_ = 1;  // cos^2 in [lo, hi] (otherwise)
};

}  // namespace incremesh
