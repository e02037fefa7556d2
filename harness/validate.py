"""Exact validation of an input PLC/PLS (Definition 2.1 of the paper), independent of incremesh.

Owns: :func:`validate` (named errors for every way an input can be bad), the containment
relations the 3D algorithm needs (edges of facets, facets and edges at each vertex, the
containing dimension of Definition 2.2, each facet's exact frame of three input vertices), and
the input angles of Theorem 5.2 with the flag ``satisfies_theorem_5_2``.

Exactness. Every sign is exact. Input coordinates are doubles, i.e. dyadic rationals, so we
multiply all of them by one common power of two and work on Python integers: this *is*
Fraction arithmetic with a common denominator, only faster. Constructed points (an edge's
crossing with a facet plane, an edge midpoint) are kept in homogeneous integer form. Tests
cross-check the integer kernel against :mod:`harness.checks.exact` (Fractions). Angles (a
measurement, not a decision about validity) are computed with numpy in floating point.

Checks, in order (with ``raise_errors=True`` the first failure is raised; otherwise each stage
collects all of its errors and later stages run only when earlier stages found none, since e.g.
intersections are meaningless between duplicated vertices):

1. coordinates finite and ``|x| <= 2**100`` (:class:`CoordinateError`); indices valid;
2. duplicate vertices (:class:`DuplicateVertexError`, both indices), zero-length edges
   (:class:`ZeroLengthEdgeError`), duplicated segments/facets (:class:`DuplicateFacetError`);
3. facets: at least 3 distinct, not all collinear vertices (:class:`DegenerateFacetError`);
   exactly planar (:class:`NonPlanarFacetError` names the facet, the first vertex off the plane
   of its frame and the exact ``orient3d`` sign); ``split_nonplanar=True`` replaces a
   non-planar single-polygon facet by triangles (exact ear clipping in a projection);
4. improper intersections (:class:`IntersectionError`): a vertex in the relative interior of an
   edge; two edges crossing or overlapping; a vertex in a facet that is not one of its
   vertices; an edge crossing a facet, or running through its interior between two of its
   vertices, without being one of its edges. Facet-facet intersections reduce to these (the
   boundary of the intersection of two polygons is made of edge/facet contacts), except
   identical facets, caught in stage 2, and coplanar facets sharing all of the intersection's
   boundary (a facet repeating another's uncarved inner loop): two coplanar facets listing a
   common edge must lie on opposite sides of it;
5. with ``volume=True``: every facet-boundary edge is shared by an even number >= 2 of facets
   (:class:`OpenBoundaryError` names the edge and its facet: a dangling facet). Domains cut
   into several regions by internal facets (TetGen's example.poly) have edges with 3 facets;
   ``multi_region=True`` then requires only >= 2 (no free edge). In 2D, every vertex must end
   an even number of segments.

Complexity. Stages 1-3 and 5 are O(n log n + total polygon size). Stage 4 first finds
candidate pairs with a uniform-grid bounding-box prefilter (numpy; a box covering more than 512
cells is tested against all boxes directly), O(N + K) expected for N features and K pairs of
overlapping boxes, then runs O(1) exact tests per candidate (O(m) for a polygon of m sides).
Candidates are then thinned with a certified floating-point filter (below) before the exact
tests. Measured wall clock, ``validate(plc, volume=True)`` without / with angles, on the 2-core
machine at load average ~1 (``python -c`` loop over the files, 13 Dec 2026):
attene-cdt__bracket.off 2,936 triangles 0.9 s / 2.1 s; cgal__fandisk.off 12,946 triangles
2.7 s / 6.6 s; cgal__u_arch.off 24,726 triangles 6.9 s / 14.1 s; manifold__112932.stl 7,880
triangles 10.5 s / 16.6 s (1.6 M candidate pairs: long triangles over large exactly flat
regions, which the filter cannot decide, so the exact path runs). Under heavy load from other
jobs we saw 3-10 times these figures.

Facet regions follow TetGen: a facet is the union of the areas enclosed by its polygons (loops
of >= 3 vertices; two-vertex polygons are segments inside it, one-vertex polygons vertices
inside it), minus the areas of the loops its hole points lie in (the innermost loop around a
hole point is carved out, not loops nested inside that).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np

from harness.errors import (
    CoordinateError,
    DegenerateFacetError,
    DuplicateFacetError,
    DuplicateVertexError,
    InputError,
    IntersectionError,
    InvalidIndexError,
    NonPlanarFacetError,
    OpenBoundaryError,
    ZeroLengthEdgeError,
)
from harness.plc import PLC, Facet

MAX_ABS = 2.0**100

# Theorem 5.2 thresholds (degrees). The paper: "the angles between any two non-disjoint input
# segments is bounded below by theta > pi/3; the angle between a non-disjoint face and segment
# is bounded below by phi > cos^-1(1/2 sqrt 2); if two faces meet at a point x, then the angle
# between any pair of rays emanating from x into each plane is bounded below by phi >
# cos^-1(1/2 sqrt 2); the dihedral angle between non-disjoint faces is bounded below by pi/2."
THETA_SEGMENT_SEGMENT = 60.0
PHI_SEGMENT_FACET = math.degrees(math.acos(1.0 / (2.0 * math.sqrt(2.0))))  # 69.295...
PHI_FACET_FACET_RAYS = PHI_SEGMENT_FACET
DIHEDRAL_MIN = 90.0

IPoint = tuple[int, ...]


# ============================================================================ exact kernel


def _to_ints(values: np.ndarray) -> tuple[list[IPoint], int]:
    """Scale all (finite) doubles by one power of two 2**k so they become integers.

    Returns the integer points and k. ``Fraction(x) * 2**k`` is an integer for every x.
    """
    flat = values.reshape(-1)
    k = 0
    for x in np.unique(np.abs(flat)):
        if x != 0.0:
            _, den = float(x).as_integer_ratio()
            k = max(k, den.bit_length() - 1)
    out: list[IPoint] = []
    for row in values:
        pt = []
        for x in row:
            num, den = float(x).as_integer_ratio()
            pt.append(num * ((1 << k) // den))
        out.append(tuple(pt))
    return out, k


def _sgn(x: int | Fraction) -> int:
    return (x > 0) - (x < 0)


def _sub(a: IPoint, b: IPoint) -> IPoint:
    return tuple(x - y for x, y in zip(a, b))


def _cross(u: IPoint, v: IPoint) -> IPoint:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _dot(u: IPoint, v: IPoint) -> int:
    return sum(x * y for x, y in zip(u, v))


def det3(a: IPoint, b: IPoint, c: IPoint, d: IPoint) -> int:
    """det[b-a; c-a; d-a] (6 x signed volume), exact on integers or Fractions."""
    ax, ay, az = a
    bx, by, bz = b[0] - ax, b[1] - ay, b[2] - az
    cx, cy, cz = c[0] - ax, c[1] - ay, c[2] - az
    dx, dy, dz = d[0] - ax, d[1] - ay, d[2] - az
    return bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx)


def orient3d(a: IPoint, b: IPoint, c: IPoint, d: IPoint) -> int:
    """Sign of det[b-a; c-a; d-a]; same convention as harness.checks.exact.orient3d."""
    return _sgn(det3(a, b, c, d))


# Floating-point filter (a certificate, not a tolerance): for doubles, the rounded evaluation
# of det[b-a; c-a; d-a] differs from the exact value by at most (7 + 56 eps) eps * permanent,
# eps = 2**-53, with the permanent the same expression on absolute values (Shewchuk 1997, the
# bound "errboundA" of orient3d; it assumes no underflow, so tiny permanents are not trusted).
# Where |det| exceeds the bound its sign is the exact sign; elsewhere we compute exactly.
_EPS = 2.0**-53
_O3_BOUND = (7.0 + 56.0 * _EPS) * _EPS
_TINY = 2.0**-900


def orient3d_filtered(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Vectorised orient3d signs of rows of doubles: +1/-1 where certified, 0 = undecided."""
    ux, uy, uz = (b - a).T
    vx, vy, vz = (c - a).T
    wx, wy, wz = (d - a).T
    m1, m2, m3 = vy * wz - vz * wy, vz * wx - vx * wz, vx * wy - vy * wx
    det = ux * m1 + uy * m2 + uz * m3
    perm = (np.abs(ux) * (np.abs(vy * wz) + np.abs(vz * wy))
            + np.abs(uy) * (np.abs(vz * wx) + np.abs(vx * wz))
            + np.abs(uz) * (np.abs(vx * wy) + np.abs(vy * wx)))
    bound = _O3_BOUND * perm
    sure = (np.abs(det) > bound) & (perm > _TINY)
    return np.where(sure, np.sign(det), 0).astype(np.int64)


_O2_BOUND = (3.0 + 16.0 * _EPS) * _EPS  # Shewchuk's "ccwerrboundA" for orient2d


def orient2d_filtered(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Vectorised orient2d signs of rows of 2D doubles: +1/-1 where certified, 0 = undecided."""
    left = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
    right = (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    det = left - right
    perm = np.abs(left) + np.abs(right)
    sure = (np.abs(det) > _O2_BOUND * perm) & (perm > _TINY)
    return np.where(sure, np.sign(det), 0).astype(np.int64)


def certified_not_collinear(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """True where rows a, b, c (2D or 3D doubles) are certainly not collinear."""
    if a.shape[1] == 2:
        return orient2d_filtered(a, b, c) != 0
    out = np.zeros(len(a), dtype=bool)
    for ax in range(3):
        keep = [k for k in range(3) if k != ax]
        out |= orient2d_filtered(a[:, keep], b[:, keep], c[:, keep]) != 0
    return out


def orient2d(a: IPoint, b: IPoint, c: IPoint) -> int:
    return _sgn((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def _collinear(a: IPoint, b: IPoint, c: IPoint) -> bool:
    if len(a) == 2:
        return orient2d(a, b, c) == 0
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    vx, vy, vz = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    return uy * vz == uz * vy and uz * vx == ux * vz and ux * vy == uy * vx


def _on_open_segment(p: IPoint, a: IPoint, b: IPoint) -> bool:
    """p strictly between a and b on segment ab (exact)."""
    if not _collinear(a, b, p):
        return False
    return _dot(_sub(p, a), _sub(b, a)) > 0 and _dot(_sub(p, b), _sub(a, b)) > 0


def _drop(p: IPoint, axis: int) -> IPoint:
    return tuple(x for k, x in enumerate(p) if k != axis)


def _segments_meet_2d(a: IPoint, b: IPoint, c: IPoint, d: IPoint) -> bool:
    """Closed 2D segments ab and cd intersect (exact)."""
    o1, o2 = orient2d(a, b, c), orient2d(a, b, d)
    o3, o4 = orient2d(c, d, a), orient2d(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True

    def on(p: IPoint, q: IPoint, r: IPoint) -> bool:  # r on closed pq, given collinear
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and \
            min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    return (o1 == 0 and on(a, b, c)) or (o2 == 0 and on(a, b, d)) or \
        (o3 == 0 and on(c, d, a)) or (o4 == 0 and on(c, d, b))


def _best_axis(normal: IPoint) -> int:
    """The coordinate to drop so the plane with this normal projects injectively (|n_k| max)."""
    mags = [abs(x) for x in normal]
    return mags.index(max(mags))


# ---- homogeneous points (x, y[, z]) / w with integer w > 0, for constructed points


def _h_orient2d(a: IPoint, b: IPoint, p: IPoint, w: int) -> int:
    """orient2d(a, b, p/w) for integer a, b and homogeneous p (w > 0)."""
    return _sgn((b[0] - a[0]) * (p[1] - a[1] * w) - (b[1] - a[1]) * (p[0] - a[0] * w))


def _h_on_closed_segment(p: IPoint, w: int, a: IPoint, b: IPoint) -> bool:
    if _h_orient2d(a, b, p, w) != 0:
        return False
    for k in range(2):
        lo, hi = min(a[k], b[k]) * w, max(a[k], b[k]) * w
        if not lo <= p[k] <= hi:
            return False
    return True


def _h_in_loop(p: IPoint, w: int, loop: list[IPoint]) -> bool:
    """Crossing-number test, p/w strictly inside or outside (boundary handled by caller)."""
    inside = False
    m = len(loop)
    for i in range(m):
        a, b = loop[i], loop[(i + 1) % m]
        ay, by, py = a[1] * w, b[1] * w, p[1]
        if (ay > py) != (by > py):
            o = _h_orient2d(a, b, p, w)
            # crossing strictly right of p iff p is left of the upward-directed edge
            if (o > 0) == (by > ay):
                inside = not inside
    return inside


# ============================================================================ results


@dataclass
class AngleReport:
    """Input angles of Theorem 5.2, in degrees (nan when no such pair exists)."""

    min_segment_segment: float = math.nan
    min_segment_facet: float = math.nan
    min_facet_facet_ray: float = math.nan
    min_dihedral: float = math.nan
    # witnesses of the minima: (vertex, edge a, edge b) / (vertex, edge, facet) /
    # (vertex, facet, facet) / (edge, facet, facet); -1 when none
    witness_segment_segment: tuple[int, int, int] = (-1, -1, -1)
    witness_segment_facet: tuple[int, int, int] = (-1, -1, -1)
    witness_facet_facet_ray: tuple[int, int, int] = (-1, -1, -1)
    witness_dihedral: tuple[int, int, int] = (-1, -1, -1)
    satisfies_theorem_5_2: bool = False
    thresholds: dict[str, float] = field(default_factory=lambda: {
        "segment_segment_gt": THETA_SEGMENT_SEGMENT,
        "segment_facet_gt": PHI_SEGMENT_FACET,
        "facet_facet_ray_gt": PHI_FACET_FACET_RAYS,
        "dihedral_ge": DIHEDRAL_MIN,
    })
    violations: list[str] = field(default_factory=list)


@dataclass
class ValidationReport:
    ok: bool
    plc: PLC  # the validated model (after split_nonplanar, if it split anything)
    errors: list[InputError] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    edges: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))
    edge_is_segment: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    edge_facets: list[np.ndarray] = field(default_factory=list)  # facets having edge e
    facet_edges: list[np.ndarray] = field(default_factory=list)  # edge ids of facet f
    vertex_edges: list[np.ndarray] = field(default_factory=list)  # edges ending at vertex v
    vertex_facets: list[np.ndarray] = field(default_factory=list)  # facets with vertex v
    # Definition 2.2 for the input vertices: each is itself a 0-dimensional polytope of the
    # PLS, so CD = 0; the highest dimension of a feature through it is vertex_feature_dim.
    containing_dimension: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    vertex_feature_dim: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    facet_frames: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))
    facet_axes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    split_facets: dict[int, list[int]] = field(default_factory=dict)  # old facet -> new ids
    n_candidate_pairs: int = 0
    angles: AngleReport | None = None

    @property
    def satisfies_theorem_5_2(self) -> bool:
        return bool(self.ok and self.angles is not None and self.angles.satisfies_theorem_5_2)


class _Collector:
    def __init__(self, raise_errors: bool) -> None:
        self.raise_errors = raise_errors
        self.errors: list[InputError] = []

    def add(self, err: InputError) -> None:
        if self.raise_errors:
            raise err
        self.errors.append(err)


# ============================================================================ facet geometry


class _FacetGeom:
    """A facet's exact frame, projection and loops, for point-in-facet queries."""

    def __init__(self, fid: int, facet: Facet, pts: list[IPoint], scale: int) -> None:
        self.fid = fid
        self.polys = [np.asarray(p, dtype=np.int64).tolist() for p in facet.polygons]
        self.verts = sorted({v for p in self.polys for v in p})
        self.vset = set(self.verts)
        self.frame: tuple[int, int, int] | None = None
        self.axis = 2
        self.normal: IPoint = (0, 0, 0)
        self.offset = 0
        self.loops: list[list[IPoint]] = []
        self.loop_ids: list[list[int]] = []
        self.chords: list[tuple[IPoint, IPoint]] = []
        self.points2: set[IPoint] = set()
        self.carved: set[int] = set()
        self.edges: set[tuple[int, int]] = set()
        for p in self.polys:
            if len(p) == 2:
                self.edges.add((min(p), max(p)))
            elif len(p) >= 3:
                for i in range(len(p)):
                    a, b = p[i], p[(i + 1) % len(p)]
                    self.edges.add((min(a, b), max(a, b)))
        self._holes = np.asarray(facet.holes, dtype=np.float64).reshape(-1, 3)
        self._scale = scale

    def choose_frame(self, pts: list[IPoint], fpts: list[list[float]]) -> bool:
        """Pick O, P, Q deterministically; False if all vertices are collinear (exact).

        O is the facet's first vertex, P the vertex farthest from O, Q the vertex maximising
        the float area |(P-O) x (Q-O)| (candidates ordered by that area, checked exactly).
        """
        o = self.polys[0][0]
        rest = [v for v in self.verts if v != o]
        if not rest:
            return False
        fo = fpts[o]
        rel = [[x - y for x, y in zip(fpts[r], fo)] for r in rest]
        d2 = [x * x + y * y + z * z for x, y, z in rel]
        kp = d2.index(max(d2))
        p = rest[kp]
        u = rel[kp]
        cand: list[tuple[float, int, int]] = []
        for k, (r, w) in enumerate(zip(rest, rel)):
            if k == kp:
                continue
            cx, cy, cz = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                          u[0] * w[1] - u[1] * w[0])
            cand.append((-(cx * cx + cy * cy + cz * cz), k, r))
        cand.sort()  # largest float area first, ties by position: deterministic
        for _, _, q in cand:
            n = _cross(_sub(pts[p], pts[o]), _sub(pts[q], pts[o]))
            if n != (0, 0, 0):
                self.frame = (o, p, q)
                self.normal = n
                self.offset = _dot(n, pts[o])  # det3(O, P, Q, X) == n . X - offset
                self.axis = _best_axis(n)
                break
        if self.frame is None:
            return False
        for poly in self.polys:
            if len(poly) >= 3:
                self.loops.append([_drop(pts[v], self.axis) for v in poly])
                self.loop_ids.append(poly)
            elif len(poly) == 2:
                self.chords.append((_drop(pts[poly[0]], self.axis), _drop(pts[poly[1]], self.axis)))
            else:
                self.points2.add(_drop(pts[poly[0]], self.axis))
        # holes: carve the innermost loop around each hole point (exact, on the scaled point)
        for h in self._holes:
            if not np.all(np.isfinite(h)):
                continue
            hp = tuple(Fraction(float(x)) * (1 << self._scale) for x in h)
            num, w = _homog(hp)
            inner = self._innermost(_drop(num, self.axis), w)
            if inner is not None:
                self.carved.add(inner)
        return True

    def _loop_area2(self, k: int) -> int:
        lp = self.loops[k]
        return abs(sum(lp[i][0] * lp[(i + 1) % len(lp)][1] - lp[(i + 1) % len(lp)][0] * lp[i][1]
                       for i in range(len(lp))))

    def _innermost(self, p2: IPoint, w: int) -> int | None:
        best = None
        for k, lp in enumerate(self.loops):
            if _h_in_loop(p2, w, lp):
                a = self._loop_area2(k)
                if best is None or a < best[0]:
                    best = (a, k)
        return None if best is None else best[1]

    def locate(self, p3: IPoint, w: int = 1) -> str:
        """'boundary', 'inside' or 'outside' for a point p3/w exactly on the facet's plane."""
        p2 = _drop(p3, self.axis)
        if len(self.polys) == 1 and len(self.loops) == 1 and len(self.loops[0]) == 3:
            a, b, c = self.loops[0]  # a plain triangle: three exact orientations decide
            s1, s2, s3 = _h_orient2d(a, b, p2, w), _h_orient2d(b, c, p2, w), \
                _h_orient2d(c, a, p2, w)
            if (s1 >= 0 and s2 >= 0 and s3 >= 0) or (s1 <= 0 and s2 <= 0 and s3 <= 0):
                return "inside" if s1 and s2 and s3 else "boundary"
            return "outside"
        for lp in self.loops:
            for i in range(len(lp)):
                if _h_on_closed_segment(p2, w, lp[i], lp[(i + 1) % len(lp)]):
                    return "boundary"
        for a, b in self.chords:
            if _h_on_closed_segment(p2, w, a, b):
                return "boundary"
        if w == 1 and p2 in self.points2:
            return "boundary"
        inner = self._innermost(p2, w)
        if inner is None or inner in self.carved:
            return "outside"
        return "inside"


def _homog(p: tuple[Fraction, ...]) -> tuple[IPoint, int]:
    w = 1
    for x in p:
        w = w * x.denominator // math.gcd(w, x.denominator)
    return tuple(int(x * w) for x in p), w


# ============================================================================ prefilter

_BIG_BOX_CELLS = 512


def box_pairs(lo_a: np.ndarray, hi_a: np.ndarray, lo_b: np.ndarray, hi_b: np.ndarray,
              same: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """All (i, j) with closed boxes A_i and B_j overlapping (i < j when ``same``).

    Uniform grid: cell size a quarter of the median box extent (measured best on the corpus); boxes are hashed into the cells they
    cover (monotone float arithmetic, so overlapping boxes always share a cell), candidate
    pairs de-duplicated and filtered by exact float box comparison. Boxes covering more than
    64 cells are compared with every box directly. Never drops an overlapping pair.
    """
    na, nb = len(lo_a), len(lo_b)
    empty = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
    if na == 0 or nb == 0:
        return empty
    dim = lo_a.shape[1]
    allo = np.minimum(lo_a.min(axis=0), lo_b.min(axis=0))
    allhi = np.maximum(hi_a.max(axis=0), hi_b.max(axis=0))
    ext = np.concatenate([hi_a - lo_a, hi_b - lo_b]).max(axis=1)
    ext = ext[ext > 0]  # points (vertex boxes) say nothing about a good cell size
    h = 0.25 * float(np.median(ext)) if len(ext) else 0.0
    span = float((allhi - allo).max())
    if not h > 0:
        h = span / max(1.0, (na + nb) ** (1.0 / dim)) if span > 0 else 1.0
    h = max(h, span / 2.0**20) if span > 0 else h

    def cells(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        i0 = np.floor((lo - allo) / h).astype(np.int64)
        i1 = np.floor((hi - allo) / h).astype(np.int64)
        return i0, i1

    a0, a1 = cells(lo_a, hi_a)
    b0, b1 = cells(lo_b, hi_b)
    dims = np.maximum(a1.max(axis=0), b1.max(axis=0)) + 1

    def expand(i0: np.ndarray, i1: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        size = i1 - i0 + 1  # cells per axis, per box
        cnt = np.prod(size, axis=1)
        small = np.nonzero(cnt <= _BIG_BOX_CELLS)[0]
        big = np.nonzero(cnt > _BIG_BOX_CELLS)[0]
        c = cnt[small]
        owner = np.repeat(small, c)
        local = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
        key = np.zeros(len(owner), dtype=np.int64)
        for k in range(dim):  # unravel the local id in the box's own cell block, C order
            stride = np.prod(size[owner, k + 1:], axis=1) if k + 1 < dim else 1
            off = (local // stride) % size[owner, k]
            key = key * int(dims[k]) + i0[owner, k] + off
        return key, owner, big

    ka, ia, big_a = expand(a0, a1)
    kb, ib, big_b = expand(b0, b1)
    order = np.argsort(kb, kind="stable")
    kb, ib = kb[order], ib[order]
    left = np.searchsorted(kb, ka, "left")
    right = np.searchsorted(kb, ka, "right")
    cnt = right - left
    pa = np.repeat(ia, cnt)
    starts = np.repeat(left - np.cumsum(np.concatenate([[0], cnt[:-1]])), cnt)
    pb = ib[starts + np.arange(int(cnt.sum()))] if cnt.sum() else np.zeros(0, dtype=np.int64)
    extra_a, extra_b = [pa], [pb]
    for i in big_a:  # a big box against every B box, filtered right away
        js = np.nonzero(np.all((lo_a[i] <= hi_b) & (lo_b <= hi_a[i]), axis=1))[0]
        extra_a.append(np.full(len(js), i, dtype=np.int64))
        extra_b.append(js)
    for j in big_b:
        is_ = np.nonzero(np.all((lo_a <= hi_b[j]) & (lo_b[j] <= hi_a), axis=1))[0]
        extra_a.append(is_)
        extra_b.append(np.full(len(is_), j, dtype=np.int64))
    pa = np.concatenate(extra_a)
    pb = np.concatenate(extra_b)
    if same:
        keep = pa < pb
        pa, pb = pa[keep], pb[keep]
    if len(pa) == 0:
        return empty
    code = np.sort(pa * nb + pb)  # (np.unique hashes, and is slow on numpy 2.4)
    code = code[np.concatenate([[True], code[1:] != code[:-1]])]
    pa, pb = code // nb, code % nb
    ov = np.all((lo_a[pa] <= hi_b[pb]) & (lo_b[pb] <= hi_a[pa]), axis=1)
    return pa[ov], pb[ov]


# ============================================================================ validation


def validate(plc: PLC, *, volume: bool = False, split_nonplanar: bool = False,
             raise_errors: bool = True, angles: bool = True,
             multi_region: bool = False) -> ValidationReport:
    """Validate ``plc`` exactly; see the module docstring for the checks and their order."""
    col = _Collector(raise_errors)
    rep = ValidationReport(ok=False, plc=plc)
    if plc.dim not in (2, 3):
        col.add(InputError(f"dimension {plc.dim} is not 2 or 3"))
        rep.errors = col.errors
        return rep
    v = np.asarray(plc.vertices, dtype=np.float64)
    n = len(v)
    # ---- stage 1: coordinates and indices
    bad = ~np.isfinite(v) | (np.abs(np.nan_to_num(v, nan=0.0, posinf=np.inf)) > MAX_ABS)
    for i, k in zip(*np.nonzero(bad)):
        col.add(CoordinateError(f"vertex {int(i)} coordinate {int(k)} = {float(v[i, k])!r} is not "
                                f"finite or exceeds 2**100 in magnitude"))
    segs = np.asarray(plc.segments, dtype=np.int64).reshape(-1, 2)
    for s, (a, b) in enumerate(segs):
        for x in (a, b):
            if not 0 <= x < n:
                col.add(InvalidIndexError(f"segment {s} refers to vertex {int(x)}, "
                                          f"but there are {n} vertices"))
    if plc.dim == 3:
        for f, fac in enumerate(plc.facets):
            if not fac.polygons:
                col.add(DegenerateFacetError(f"facet {f} has no polygons"))
            for p, poly in enumerate(fac.polygons):
                arr = np.asarray(poly, dtype=np.int64).reshape(-1)
                if len(arr) == 0:
                    col.add(DegenerateFacetError(f"facet {f} polygon {p} is empty"))
                badi = arr[(arr < 0) | (arr >= n)]
                if len(badi):
                    col.add(InvalidIndexError(f"facet {f} polygon {p} refers to vertex "
                                              f"{int(badi[0])}, but there are {n} vertices"))
    elif plc.facets:
        col.add(InputError(f"a 2D PLC has no facets (found {len(plc.facets)})"))
    if col.errors:
        rep.errors = col.errors
        return rep
    pts, scale = _to_ints(v)
    # ---- stage 2: duplicates, zero-length edges
    _check_duplicate_vertices(v, col)
    for s, (a, b) in enumerate(segs):
        if a == b:
            col.add(ZeroLengthEdgeError(f"segment {s} has both ends at vertex {int(a)}"))
    seen: dict[tuple[int, int], int] = {}
    for s, (a, b) in enumerate(segs):
        key = (int(min(a, b)), int(max(a, b)))
        if key in seen and a != b:
            col.add(DuplicateFacetError(f"segments {seen[key]} and {s} are the same edge "
                                        f"({key[0]}, {key[1]})"))
        seen.setdefault(key, s)
    if plc.dim == 3:
        fseen: dict[tuple[int, ...], int] = {}
        for f, fac in enumerate(plc.facets):
            for p, poly in enumerate(fac.polygons):
                arr = np.asarray(poly, dtype=np.int64).tolist()
                m = len(arr)
                if m >= 2:
                    for i in range(m if m >= 3 else 1):
                        if arr[i] == arr[(i + 1) % m]:
                            col.add(ZeroLengthEdgeError(
                                f"facet {f} polygon {p} has a zero-length side at position {i} "
                                f"(vertex {arr[i]} repeated)"))
            key = tuple(sorted({int(x) for poly in fac.polygons for x in np.asarray(poly)}))
            if key in fseen:
                col.add(DuplicateFacetError(f"facets {fseen[key]} and {f} have the same "
                                            f"vertices {list(key)[:8]}"))
            fseen.setdefault(key, f)
    if col.errors:
        rep.errors = col.errors
        return rep
    # ---- stage 3: facets planar and non-degenerate (3D)
    geoms: list[_FacetGeom] = []
    if plc.dim == 3:
        plc, geoms = _check_facets(plc, pts, scale, v, col, split_nonplanar, rep)
        rep.plc = plc
        if col.errors:
            rep.errors = col.errors
            return rep
    # ---- containment relations
    _relations(plc, rep, geoms)
    # ---- stage 4: intersections
    if plc.dim == 3:
        _intersections_3d(pts, scale, v, rep, geoms, col)
        _coplanar_overlaps(pts, rep, geoms, col)
    else:
        _intersections_2d(pts, v, rep, col)
    if col.errors:
        rep.errors = col.errors
        return rep
    # ---- stage 5: closed boundary
    if volume and plc.dim == 3:
        _check_closed(plc, col, multi_region)
    elif volume and plc.dim == 2:
        _check_closed_2d(plc, col)
    rep.errors = col.errors
    rep.ok = not col.errors
    if angles and rep.ok:
        rep.angles = input_angles(plc, rep, geoms, pts)
    return rep


def _check_duplicate_vertices(v: np.ndarray, col: _Collector) -> None:
    if len(v) < 2:
        return
    key = v + 0.0
    order = np.lexsort(key.T[::-1])
    sk = key[order]
    same = np.all(sk[1:] == sk[:-1], axis=1)
    for k in np.nonzero(same)[0]:
        i, j = sorted((int(order[k]), int(order[k + 1])))
        col.add(DuplicateVertexError(f"vertices {i} and {j} have the same coordinates "
                                     f"{tuple(float(x) for x in v[i])}"))


def _check_facets(plc: PLC, pts: list[IPoint], scale: int, v: np.ndarray, col: _Collector,
                  split_nonplanar: bool, rep: ValidationReport) -> tuple[PLC, list[_FacetGeom]]:
    new_facets: list[Facet] = []
    geoms: list[_FacetGeom] = []
    split_any = False
    vl = v.tolist()
    for f, fac in enumerate(plc.facets):
        g = _FacetGeom(f, fac, pts, scale)
        if len(g.verts) < 3:
            col.add(DegenerateFacetError(f"facet {f} has {len(g.verts)} distinct vertices "
                                         f"{g.verts} (needs at least 3)"))
            continue
        if not g.choose_frame(pts, vl):
            col.add(DegenerateFacetError(f"facet {f}: all {len(g.verts)} vertices are "
                                         f"collinear (exact)"))
            continue
        assert g.frame is not None
        o, p, q = g.frame
        off = [(x, orient3d(pts[o], pts[p], pts[q], pts[x])) for x in g.verts
               if x not in g.frame]
        off = [(x, s) for x, s in off if s != 0]
        if not off:
            new_facets.append(fac)
            geoms.append(g)
            continue
        loops = [poly for poly in g.polys if len(poly) >= 3]
        if split_nonplanar and len(g.polys) == 1 and len(loops) == 1 and \
                len(np.asarray(fac.holes).reshape(-1, 3)) == 0:
            tris = _ear_clip_3d(loops[0], pts, v)
            ids = []
            for t in tris:
                ids.append(len(new_facets))
                nf = Facet(polygons=[np.asarray(t, dtype=np.int64)], marker=fac.marker)
                gt = _FacetGeom(len(new_facets), nf, pts, scale)
                if not gt.choose_frame(pts, vl):
                    col.add(DegenerateFacetError(f"facet {f}: split triangle {t} is collinear"))
                    continue
                new_facets.append(nf)
                geoms.append(gt)
            rep.split_facets[f] = ids
            rep.notes.append(f"facet {f} was not planar; split into {len(ids)} triangles")
            split_any = True
            continue
        x, s = off[0]
        col.add(NonPlanarFacetError(
            f"facet {f} is not planar: vertex {x} has orient3d = {s:+d} against the plane of "
            f"its frame vertices ({o}, {p}, {q}); {len(off)} vertex(es) off the plane"))
    if split_any:
        # renumber geoms to the new facet list
        for k, g in enumerate(geoms):
            g.fid = k
        plc = PLC(dim=3, vertices=plc.vertices, segments=plc.segments, facets=new_facets,
                  holes=plc.holes, regions=plc.regions, vertex_markers=plc.vertex_markers,
                  segment_markers=plc.segment_markers, name=plc.name,
                  vertex_attributes=plc.vertex_attributes, info=dict(plc.info))
    return plc, geoms


def _ear_clip_3d(loop: list[int], pts: list[IPoint], v: np.ndarray) -> list[list[int]]:
    """Triangulate a (non-planar) polygon by exact ear clipping in its best projection.

    The projection axis is the largest component of the Newell normal (float; any axis with a
    non-zero exact projected area works). Falls back to a fan from the first vertex if no ear
    exists in the projection (the triangles are then checked by the intersection stage).
    """
    lp = np.asarray(loop)
    pv = v[lp]
    nrm = np.sum(np.cross(pv, np.roll(pv, -1, axis=0)), axis=0)
    axis = int(np.argmax(np.abs(nrm)))
    p2 = {i: _drop(pts[i], axis) for i in loop}

    def area2(ids: list[int]) -> int:
        return sum(p2[ids[k]][0] * p2[ids[(k + 1) % len(ids)]][1]
                   - p2[ids[(k + 1) % len(ids)]][0] * p2[ids[k]][1] for k in range(len(ids)))

    ids = list(loop)
    orient = _sgn(area2(ids))
    tris: list[list[int]] = []
    while len(ids) > 3 and orient != 0:
        m = len(ids)
        for k in range(m):
            a, b, c = ids[k - 1], ids[k], ids[(k + 1) % m]
            if orient2d(p2[a], p2[b], p2[c]) != orient:
                continue
            if any(orient2d(p2[a], p2[b], p2[x]) * orient >= 0
                   and orient2d(p2[b], p2[c], p2[x]) * orient >= 0
                   and orient2d(p2[c], p2[a], p2[x]) * orient >= 0
                   for x in ids if x not in (a, b, c)):
                continue
            tris.append([a, b, c])
            ids.pop(k)
            break
        else:
            break
    if len(ids) == 3:
        tris.append(ids)
        return tris
    rest = ids
    return tris + [[rest[0], rest[k], rest[k + 1]] for k in range(1, len(rest) - 1)]


def _relations(plc: PLC, rep: ValidationReport, geoms: list[_FacetGeom]) -> None:
    n = plc.n_vertices
    edges = plc.all_edges()
    rep.edges = edges
    eid = {(int(a), int(b)): k for k, (a, b) in enumerate(edges)}
    segset = {(int(min(a, b)), int(max(a, b))) for a, b in plc.segments}
    rep.edge_is_segment = np.asarray([(int(a), int(b)) in segset for a, b in edges], dtype=bool)
    ef: list[list[int]] = [[] for _ in range(len(edges))]
    fe: list[list[int]] = []
    vf: list[list[int]] = [[] for _ in range(n)]
    for g in geoms:
        ids = sorted(eid[e] for e in g.edges)
        fe.append(ids)
        for k in ids:
            ef[k].append(g.fid)
        for x in g.verts:
            vf[x].append(g.fid)
    ve: list[list[int]] = [[] for _ in range(n)]
    for k, (a, b) in enumerate(edges):
        ve[int(a)].append(k)
        ve[int(b)].append(k)
    rep.edge_facets = [np.asarray(x, dtype=np.int64) for x in ef]
    rep.facet_edges = [np.asarray(x, dtype=np.int64) for x in fe]
    rep.vertex_edges = [np.asarray(x, dtype=np.int64) for x in ve]
    rep.vertex_facets = [np.asarray(x, dtype=np.int64) for x in vf]
    rep.containing_dimension = np.zeros(n, dtype=np.int64)
    fd = np.zeros(n, dtype=np.int64)
    for x in range(n):
        fd[x] = 2 if vf[x] else (1 if ve[x] else 0)
    rep.vertex_feature_dim = fd
    rep.facet_frames = np.asarray([g.frame for g in geoms], dtype=np.int64).reshape(-1, 3)
    rep.facet_axes = np.asarray([g.axis for g in geoms], dtype=np.int64)


def _boxes_of(v: np.ndarray, groups: list[list[int]]) -> tuple[np.ndarray, np.ndarray]:
    lo = np.asarray([v[g].min(axis=0) for g in groups]).reshape(-1, v.shape[1])
    hi = np.asarray([v[g].max(axis=0) for g in groups]).reshape(-1, v.shape[1])
    return lo, hi


def _edge_checks(pts: list[IPoint], v: np.ndarray, edges: np.ndarray, rep: ValidationReport,
                 col: _Collector, dim: int) -> None:
    """Vertex in an edge's interior; edges crossing or overlapping (2D and 3D)."""
    if len(edges) == 0:
        return
    elo = np.minimum(v[edges[:, 0]], v[edges[:, 1]])
    ehi = np.maximum(v[edges[:, 0]], v[edges[:, 1]])
    vi, ei = box_pairs(v, v, elo, ehi)
    rep.n_candidate_pairs += len(vi)
    keep = (vi != edges[ei, 0]) & (vi != edges[ei, 1])
    vi, ei = vi[keep], ei[keep]
    keep = ~certified_not_collinear(v[edges[ei, 0]], v[edges[ei, 1]], v[vi])
    vi, ei = vi[keep], ei[keep]
    for x, e in zip(vi.tolist(), ei.tolist()):
        a, b = int(edges[e, 0]), int(edges[e, 1])
        if x in (a, b):
            continue
        if _on_open_segment(pts[x], pts[a], pts[b]):
            col.add(IntersectionError(f"vertex {x} lies in the interior of edge ({a}, {b})"))
    e1, e2 = box_pairs(elo, ehi, elo, ehi, same=True)
    rep.n_candidate_pairs += len(e1)
    if dim == 3 and len(e1):  # certified non-coplanar pairs cannot meet
        skew = orient3d_filtered(v[edges[e1, 0]], v[edges[e1, 1]], v[edges[e2, 0]],
                                 v[edges[e2, 1]]) != 0
        e1, e2 = e1[~skew], e2[~skew]
    if len(e1):  # one shared end: they overlap only if collinear
        a_, b_, c_, d_ = edges[e1, 0], edges[e1, 1], edges[e2, 0], edges[e2, 1]
        nshared = (a_ == c_).astype(int) + (a_ == d_) + (b_ == c_) + (b_ == d_)
        s_ = np.where((a_ == c_) | (a_ == d_), a_, b_)
        p_ = np.where(s_ == a_, b_, a_)
        q_ = np.where(s_ == c_, d_, c_)
        drop = (nshared == 1) & certified_not_collinear(v[s_], v[p_], v[q_])
        e1, e2 = e1[~drop], e2[~drop]
    for i, j in zip(e1.tolist(), e2.tolist()):
        a, b = int(edges[i, 0]), int(edges[i, 1])
        c, d = int(edges[j, 0]), int(edges[j, 1])
        shared = {a, b} & {c, d}
        if len(shared) == 1:
            s = shared.pop()
            p = b if a == s else a
            q = d if c == s else c
            if _collinear(pts[s], pts[p], pts[q]) and \
                    _dot(_sub(pts[p], pts[s]), _sub(pts[q], pts[s])) > 0:
                col.add(IntersectionError(f"edges ({a}, {b}) and ({c}, {d}) overlap along a "
                                          f"common line from vertex {s}"))
            continue
        A, B, C, D = pts[a], pts[b], pts[c], pts[d]
        if dim == 3:
            if orient3d(A, B, C, D) != 0:
                continue
            nrm = _cross(_sub(B, A), _sub(C, A))
            if nrm == (0, 0, 0):
                nrm = _cross(_sub(B, A), _sub(D, A))
            if nrm == (0, 0, 0):
                # all four collinear, no shared end: any contact puts an end inside the other
                # edge, which the vertex-in-edge test reports
                continue
            ax = _best_axis(nrm)
            A2, B2, C2, D2 = (_drop(p, ax) for p in (A, B, C, D))
        else:
            A2, B2, C2, D2 = A, B, C, D
        if not _segments_meet_2d(A2, B2, C2, D2):
            continue
        # an end of one on the other is reported as vertex-in-edge already
        if any(_on_open_segment(pts[x], pts[y], pts[z]) for x, y, z in
               ((c, a, b), (d, a, b), (a, c, d), (b, c, d))):
            continue
        col.add(IntersectionError(f"edges ({a}, {b}) and ({c}, {d}) cross"))


def _intersections_2d(pts: list[IPoint], v: np.ndarray, rep: ValidationReport,
                      col: _Collector) -> None:
    _edge_checks(pts, v, rep.edges, rep, col, 2)


def _intersections_3d(pts: list[IPoint], scale: int, v: np.ndarray, rep: ValidationReport,
                      geoms: list[_FacetGeom], col: _Collector) -> None:
    edges = rep.edges
    _edge_checks(pts, v, edges, rep, col, 3)
    if not geoms:
        return
    flo, fhi = _boxes_of(v, [g.verts for g in geoms])
    # vertices in facets
    frames = np.asarray([g.frame for g in geoms], dtype=np.int64)
    vi, fi = box_pairs(v, v, flo, fhi)
    rep.n_candidate_pairs += len(vi)
    fr = frames[fi]
    off_plane = orient3d_filtered(v[fr[:, 0]], v[fr[:, 1]], v[fr[:, 2]], v[vi]) != 0
    vi, fi = vi[~off_plane], fi[~off_plane]
    for x, f in zip(vi.tolist(), fi.tolist()):
        g = geoms[f]
        if x in g.vset:
            continue
        X = pts[x]
        nx, ny, nz = g.normal
        if nx * X[0] + ny * X[1] + nz * X[2] != g.offset:
            continue
        if g.locate(pts[x]) == "inside":
            col.add(IntersectionError(f"vertex {x} lies inside facet {g.fid} but is not one of "
                                      f"its vertices"))
    if len(edges) == 0:
        return
    elo = np.minimum(v[edges[:, 0]], v[edges[:, 1]])
    ehi = np.maximum(v[edges[:, 0]], v[edges[:, 1]])
    ei, fi = box_pairs(elo, ehi, flo, fhi)
    rep.n_candidate_pairs += len(ei)
    fr = frames[fi]
    fo, fp, fq = v[fr[:, 0]], v[fr[:, 1]], v[fr[:, 2]]
    sa = orient3d_filtered(fo, fp, fq, v[edges[ei, 0]])
    sb = orient3d_filtered(fo, fp, fq, v[edges[ei, 1]])
    same_side = sa * sb > 0  # both ends certified strictly on one side: no contact
    ei, fi, sa, sb = ei[~same_side], fi[~same_side], sa[~same_side], sb[~same_side]
    for e, f, fa, fb in zip(ei.tolist(), fi.tolist(), sa.tolist(), sb.tolist()):
        a, b = int(edges[e, 0]), int(edges[e, 1])
        g = geoms[f]
        if (a, b) in g.edges:
            continue
        assert g.frame is not None
        ina, inb = a in g.vset, b in g.vset
        if ina != inb:
            # one shared vertex: off the plane, the edge meets it only there; in the plane, its
            # far end is inside (vertex check) or it leaves across a facet edge (edge check)
            continue
        nx, ny, nz = g.normal
        A, B = pts[a], pts[b]
        # no shared vertex: only a strict crossing matters; use certified signs when the filter
        # gave them, the exact plane test otherwise
        if not (ina and inb) and (
                fa or _sgn(nx * A[0] + ny * A[1] + nz * A[2] - g.offset)) * (
                fb or _sgn(nx * B[0] + ny * B[1] + nz * B[2] - g.offset)) >= 0:
            continue
        da = nx * A[0] + ny * A[1] + nz * A[2] - g.offset  # = det3(O, P, Q, A)
        db = nx * B[0] + ny * B[1] + nz * B[2] - g.offset
        if da == 0 and db == 0:
            if ina and inb:  # a chord between two facet vertices: is its midpoint inside?
                mid = tuple(x + y for x, y in zip(pts[a], pts[b]))
                if g.locate(mid, 2) == "inside":
                    col.add(IntersectionError(f"edge ({a}, {b}) runs through the interior of "
                                              f"facet {g.fid} but is not one of its edges"))
            continue
        if _sgn(da) * _sgn(db) >= 0:
            continue  # same side, or one end on the plane (vertex checks cover it)
        w = db - da
        num = tuple(db * x - da * y for x, y in zip(pts[a], pts[b]))
        if w < 0:
            w, num = -w, tuple(-x for x in num)
        if g.locate(num, w) == "inside":
            approx = tuple(float(Fraction(x, w << scale)) for x in num)
            col.add(IntersectionError(f"edge ({a}, {b}) crosses facet {g.fid} at about "
                                      f"{tuple(round(c, 9) for c in approx)}"))


def _beside_edge(m2: IPoint, n3: IPoint, geoms: list[_FacetGeom], pts: list[IPoint],
                 axis: int) -> Fraction:
    """A step t > 0 such that no side or point of the given facets meets the open segment from
    the edge midpoint m (doubled coordinates m2 = A + B) to m + t n, n = n3 in the plane:
    half the smallest positive ray parameter at which the ray meets one (exact Fractions, in
    the projection dropping ``axis``)."""
    mx, my = (Fraction(c, 2) for c in _drop(m2, axis))
    nx, ny = _drop(n3, axis)
    hits: list[Fraction] = []
    for g in geoms:
        for x in g.verts:  # points of the ray line
            px, py = _drop(pts[x], axis)
            if (px - mx) * ny - (py - my) * nx == 0:
                t = ((px - mx) * nx + (py - my) * ny) / Fraction(nx * nx + ny * ny)
                if t > 0:
                    hits.append(t)
        for poly in g.polys:
            k = len(poly)
            for i in range(k if k >= 3 else (1 if k == 2 else 0)):
                px, py = _drop(pts[poly[i]], axis)
                qx, qy = _drop(pts[poly[(i + 1) % k]], axis)
                dx, dy = qx - px, qy - py
                den = nx * dy - ny * dx  # cross(n, d)
                if den == 0:
                    continue  # parallel: only its end points can be on the ray (above)
                t = ((px - mx) * dy - (py - my) * dx) / den
                u = ((px - mx) * ny - (py - my) * nx) / den
                if t > 0 and 0 <= u <= 1:
                    hits.append(t)
    return min(hits) / 2 if hits else Fraction(1)


def _coplanar_overlaps(pts: list[IPoint], rep: ValidationReport, geoms: list[_FacetGeom],
                       col: _Collector) -> None:
    """Two coplanar facets that both list an edge overlap when their regions lie on the same
    side of it (e.g. one facet repeating an inner loop of another that no hole point carves:
    no edge crosses anything, so the other checks cannot see it). Exact: each side of the
    edge is sampled at m +- t n (m its midpoint, n the in-plane perpendicular, t from
    :func:`_beside_edge`, so nothing of either facet lies in between) and located in both."""
    for e, fs_arr in enumerate(rep.edge_facets):
        fs = fs_arr.tolist()
        if len(fs) < 2:
            continue
        a, b = (int(x) for x in rep.edges[e])
        A, B = pts[a], pts[b]
        for i in range(len(fs)):
            for j in range(i + 1, len(fs)):
                g, h = geoms[fs[i]], geoms[fs[j]]
                assert h.frame is not None
                if any(_dot(g.normal, pts[x]) != g.offset for x in h.frame):
                    continue  # not coplanar
                m2 = tuple(x + y for x, y in zip(A, B))
                n3 = _cross(g.normal, _sub(B, A))
                t = _beside_edge(m2, n3, [g, h], pts, g.axis)
                for sgn in (1, -1):
                    num, w = _homog(tuple(Fraction(c, 2) + sgn * t * d for c, d in zip(m2, n3)))
                    if g.locate(num, w) == "inside" and h.locate(num, w) == "inside":
                        col.add(IntersectionError(
                            f"facets {g.fid} and {h.fid} overlap: they are coplanar and lie on "
                            f"the same side of their common edge ({a}, {b})"))
                        break


def _check_closed(plc: PLC, col: _Collector, multi_region: bool) -> None:
    count: dict[tuple[int, int], list[int]] = {}
    for f, fac in enumerate(plc.facets):
        for poly in fac.polygons:
            arr = np.asarray(poly, dtype=np.int64).tolist()
            if len(arr) < 3:
                continue
            for i in range(len(arr)):
                a, b = arr[i], arr[(i + 1) % len(arr)]
                count.setdefault((min(a, b), max(a, b)), []).append(f)
    for e in sorted(count):
        fs = count[e]
        if len(fs) < 2 or (len(fs) % 2 and not multi_region):
            need = ">= 2" if multi_region else "an even number >= 2 of"
            col.add(OpenBoundaryError(f"edge {e} bounds {len(fs)} facet(s) {fs[:6]}: the "
                                      f"boundary is not closed (a volume needs {need} facets "
                                      f"at every edge)"))


def _check_closed_2d(plc: PLC, col: _Collector) -> None:
    deg = np.bincount(plc.segments.reshape(-1), minlength=plc.n_vertices) \
        if len(plc.segments) else np.zeros(plc.n_vertices, dtype=np.int64)
    for x in np.nonzero(deg % 2)[0]:
        col.add(OpenBoundaryError(f"vertex {int(x)} ends {int(deg[x])} segment(s): the "
                                  f"boundary is not closed"))


def containing_dimension(rep: ValidationReport, point: tuple[Fraction | float, ...]) -> int:
    """Definition 2.2 for any point (exact): 0 on an input vertex, 1 on an edge, 2 on a facet
    (3D), else the space dimension. ``rep`` must come from a successful :func:`validate`."""
    plc = rep.plc
    v = np.asarray(plc.vertices, dtype=np.float64)
    pts, k0 = _to_ints(v)
    vl = v.tolist()
    num, w = _homog(tuple(Fraction(x) * (1 << k0) for x in point))
    for i, p in enumerate(pts):
        if tuple(c * w for c in p) == num:
            return 0
    for a, b in rep.edges:
        A, B = pts[int(a)], pts[int(b)]
        Aw, Bw = tuple(c * w for c in A), tuple(c * w for c in B)
        if _collinear(Aw, Bw, num) and _dot(_sub(num, Aw), _sub(Bw, Aw)) >= 0 and \
                _dot(_sub(num, Bw), _sub(Aw, Bw)) >= 0:
            return 1
    if plc.dim == 3:
        for f, fac in enumerate(plc.facets):
            g = _FacetGeom(f, fac, pts, k0)
            if not g.choose_frame(pts, vl):
                continue
            assert g.frame is not None
            O, P, Q = (tuple(c * w for c in pts[x]) for x in g.frame)
            if orient3d(O, P, Q, num) == 0 and g.locate(num, w) != "outside":
                return 2
    return plc.dim


# ============================================================================ angles (numpy)


Vec = tuple[float, float, float]


def _vsub(a: list[float] | Vec, b: list[float] | Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _vdot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _vcross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _vunit(a: Vec) -> Vec:
    n = math.sqrt(_vdot(a, a))
    return a if n == 0 else (a[0] / n, a[1] / n, a[2] / n)


def _ang(a: Vec, b: Vec) -> float:
    return math.degrees(math.acos(max(-1.0, min(1.0, _vdot(a, b)))))


class _Wedges:
    """Per facet: float frame (u, w, n) and, per vertex, its corner wedges (3D unit rays)."""

    def __init__(self, g: _FacetGeom, fv: list[list[float]], pts: list[IPoint]) -> None:
        assert g.frame is not None
        o, p, q = (fv[k] for k in g.frame)
        self.n = _vunit(_vcross(_vsub(p, o), _vsub(q, o)))
        self.u = _vunit(_vsub(p, o))
        self.w = _vcross(self.n, self.u)
        # the same normal exactly (integer points), for the exact material directions
        io, ip, iq = (pts[k] for k in g.frame)
        N = _vcross(_vsub(ip, io), _vsub(iq, io))
        self.corners: dict[int, list[tuple[Vec, Vec, float, float]]] = {}
        self.full: set[int] = set()
        self.inward: dict[tuple[int, int], list[Vec]] = {}
        # exact twins of `inward` (integer vectors, same directions): dihedral >= 90 decided on them
        self.inward_exact: dict[tuple[int, int], list[IPoint]] = {}
        for k, loop in enumerate(g.loop_ids):
            depth = sum(1 for j, other in enumerate(g.loops)
                        if j != k and _h_in_loop(g.loops[k][0], 1, other))
            m = len(loop)
            # orientation about N, exactly: sign of sum of (P_i x P_i+1) . N
            area = sum(_vdot(_vcross(pts[loop[i]], pts[loop[(i + 1) % m]]), N) for i in range(m))
            s = (1 if area > 0 else -1) * (-1) ** depth
            for i, x in enumerate(loop):
                prev, nxt = loop[i - 1], loop[(i + 1) % m]
                r_prev, r_next = _vunit(_vsub(fv[prev], fv[x])), _vunit(_vsub(fv[nxt], fv[x]))
                start, end = (r_next, r_prev) if s > 0 else (r_prev, r_next)
                a0 = math.atan2(_vdot(start, self.w), _vdot(start, self.u))
                a1 = math.atan2(_vdot(end, self.w), _vdot(end, self.u))
                span = (a1 - a0) % (2 * math.pi)
                self.corners.setdefault(x, []).append((start, end, a0, span))
                inward = tuple(s * c for c in _vcross(self.n, r_next))
                self.inward.setdefault((min(x, nxt), max(x, nxt)), []).append(inward)
                exact = tuple(s * c for c in _vcross(N, _vsub(pts[nxt], pts[x])))
                self.inward_exact.setdefault((min(x, nxt), max(x, nxt)), []).append(exact)
        for poly in g.polys:
            if len(poly) <= 2:
                for x in poly:
                    if x not in self.corners:
                        self.full.add(x)
            if len(poly) == 2:
                d = _vcross(self.n, _vunit(_vsub(fv[poly[1]], fv[poly[0]])))
                self.inward.setdefault((min(poly), max(poly)), []).extend(
                    [d, (-d[0], -d[1], -d[2])])
                de = _vcross(N, _vsub(pts[poly[1]], pts[poly[0]]))
                self.inward_exact.setdefault((min(poly), max(poly)), []).extend(
                    [de, (-de[0], -de[1], -de[2])])

    def ray_angle(self, x: int, d: Vec) -> float:
        """Smallest angle (degrees) between unit ray d from vertex x and the facet near x."""
        du, dw, dn = _vdot(d, self.u), _vdot(d, self.w), _vdot(d, self.n)
        planar = math.hypot(du, dw)
        to_plane = math.degrees(math.atan2(abs(dn), planar))
        if x in self.full:
            return to_plane
        best = 180.0
        th = math.atan2(dw, du)
        for start, end, a0, span in self.corners.get(x, []):
            if planar > 0 and (th - a0) % (2 * math.pi) <= span:
                return to_plane
            best = min(best, _ang(d, start), _ang(d, end))
        return best

    def boundary_rays(self, x: int) -> list[Vec]:
        return [r for c in self.corners.get(x, []) for r in (c[0], c[1])]


def input_angles(plc: PLC, rep: ValidationReport, geoms: list[_FacetGeom],
                 pts: list[IPoint]) -> AngleReport:
    """The input angles of Theorem 5.2 (numpy, degrees) and whether its hypotheses hold.

    segment-segment: at every vertex, between every two edges (input segments and facet
    edges) ending there. segment-facet: between an edge at vertex x and a facet through x not
    containing the edge (the smallest angle between the edge and a ray from x into the facet).
    facet-facet rays: for two facets sharing vertex x but no edge at x, the smallest angle
    between rays from x into each. dihedral: between two facets sharing an edge, the angle
    between their half-planes. Thresholds: module constants (strict for the first three,
    >= 90 degrees for dihedrals, as in the paper's "bounded below by"). The angles are
    measured in floats; segment-segment <= 60 and dihedral < 90 are decided exactly (integer
    coordinates), so exactly 60-degree and exactly right angles are classified right; the
    arccos(1 / (2 sqrt 2)) comparisons use the measures.
    """
    fv = np.asarray(plc.vertices, dtype=np.float64)
    fl = fv.tolist()
    ar = AngleReport()
    edges = rep.edges
    el = edges.tolist()
    ss = (math.inf, (-1, -1, -1))
    # theta <= 60 degrees decided exactly: the cosines in floats (normalised directions) are
    # within 1e-14 of the exact ones, so a pair with cos < 0.5 - 1e-9 is above 60 degrees; the
    # others are decided on the exact coordinates (angle <= 60 iff c > 0 and 4 c^2 >= |a|^2 |b|^2).
    ss_exact: tuple[int, int, int] | None = None
    for x, inc in enumerate(rep.vertex_edges):
        if len(inc) < 2:
            continue
        other = np.where(edges[inc, 0] == x, edges[inc, 1], edges[inc, 0])
        d = fv[other] - fv[x]
        d = d / np.linalg.norm(d, axis=1, keepdims=True)
        c = np.clip(d @ d.T, -1.0, 1.0)
        iu = np.triu_indices(len(inc), 1)
        k = int(np.argmax(c[iu]))
        a = math.degrees(math.acos(c[iu][k]))
        if a < ss[0]:
            ss = (a, (x, int(inc[iu[0][k]]), int(inc[iu[1][k]])))
        if ss_exact is None:
            near = c[iu] >= 0.5 - 1e-9
            for i, j in zip(iu[0][near].tolist(), iu[1][near].tolist()):
                px = [Fraction(float(v)) for v in fv[x]]
                va = [Fraction(float(v)) - w for v, w in zip(fv[other[i]], px)]
                vb = [Fraction(float(v)) - w for v, w in zip(fv[other[j]], px)]
                ce = sum(p * q for p, q in zip(va, vb))
                if ce > 0 and 4 * ce * ce >= sum(p * p for p in va) * sum(q * q for q in vb):
                    ss_exact = (x, int(inc[i]), int(inc[j]))
                    break
    if ss[0] < math.inf:
        ar.min_segment_segment, ar.witness_segment_segment = ss
    dh_exact: tuple[int, int, int] | None = None
    if plc.dim == 3 and geoms:
        wedges = [_Wedges(g, fl, pts) for g in geoms]
        sf = (math.inf, (-1, -1, -1))
        ff = (math.inf, (-1, -1, -1))
        for x in range(plc.n_vertices):
            fs = rep.vertex_facets[x].tolist()
            es = rep.vertex_edges[x].tolist()
            for f in fs:
                for e in es:
                    a_, b_ = el[e]
                    if (a_, b_) in geoms[f].edges:
                        continue
                    d = _vunit(_vsub(fl[b_ if a_ == x else a_], fl[x]))
                    ang = wedges[f].ray_angle(x, d)
                    if ang < sf[0]:
                        sf = (ang, (x, e, f))
            for i in range(len(fs)):
                for j in range(i + 1, len(fs)):
                    f, g = fs[i], fs[j]
                    if any(e_ in geoms[g].edges and x in e_ for e_ in geoms[f].edges):
                        continue
                    cands = [wedges[g].ray_angle(x, r) for r in wedges[f].boundary_rays(x)]
                    cands += [wedges[f].ray_angle(x, r) for r in wedges[g].boundary_rays(x)]
                    if cands and min(cands) < ff[0]:
                        ff = (min(cands), (x, f, g))
        if sf[0] < math.inf:
            ar.min_segment_facet, ar.witness_segment_facet = sf
        if ff[0] < math.inf:
            ar.min_facet_facet_ray, ar.witness_facet_facet_ray = ff
        dh = (math.inf, (-1, -1, -1))
        for e, fs_arr in enumerate(rep.edge_facets):
            fs = fs_arr.tolist()
            if len(fs) < 2:
                continue
            key = (el[e][0], el[e][1])
            for i in range(len(fs)):
                for j in range(i + 1, len(fs)):
                    ui = wedges[fs[i]].inward.get(key, [])
                    uj = wedges[fs[j]].inward.get(key, [])
                    for p in ui:
                        for q in uj:
                            ang = _ang(p, q)
                            if ang < dh[0]:
                                dh = (ang, (e, fs[i], fs[j]))
                    if dh_exact is None:  # below 90 degrees iff the dot product is > 0
                        for pe in wedges[fs[i]].inward_exact.get(key, []):
                            for qe in wedges[fs[j]].inward_exact.get(key, []):
                                if _vdot(pe, qe) > 0:
                                    dh_exact = (e, fs[i], fs[j])
        if dh[0] < math.inf:
            ar.min_dihedral, ar.witness_dihedral = dh
    viol = []
    if ss_exact is not None:
        viol.append(f"segment-segment angle {ar.min_segment_segment:.3f} <= "
                    f"{THETA_SEGMENT_SEGMENT} at {ss_exact} (exact)")
    if ar.min_segment_facet <= PHI_SEGMENT_FACET:
        viol.append(f"segment-facet angle {ar.min_segment_facet:.3f} <= "
                    f"{PHI_SEGMENT_FACET:.3f} at {ar.witness_segment_facet}")
    if ar.min_facet_facet_ray <= PHI_FACET_FACET_RAYS:
        viol.append(f"facet-facet ray angle {ar.min_facet_facet_ray:.3f} <= "
                    f"{PHI_FACET_FACET_RAYS:.3f} at {ar.witness_facet_facet_ray}")
    if dh_exact is not None:
        viol.append(f"dihedral angle {ar.min_dihedral:.3f} < {DIHEDRAL_MIN} at "
                    f"{dh_exact} (exact)")
    ar.violations = viol
    ar.satisfies_theorem_5_2 = not viol  # nan (no such pair) compares False: not a violation
    return ar
