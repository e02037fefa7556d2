"""Tests of the 3D Delaunay kernel: ``incremesh.delaunay3d`` and its parts.

Owns: agreement with scipy (Qhull) and CGAL on random points; exact checks on degenerate
families (integer grids, cube plus centre, integer points on a sphere, two parallel planes,
Hypothesis-drawn small integer sets); the two-step insertion API (find_cavity / commit);
the C++ self-check ``is_valid`` on triangulations broken on purpose; the BRIO / Hilbert
order; bad input.

The exact oracle here is local and independent of the library: points with integer
coordinates, signs computed with exact integer arithmetic (numpy ``object`` arrays of Python
ints), its sign conventions cross-checked against :mod:`harness.checks.exact`.
"""

from __future__ import annotations

import itertools
import threading
import time
from fractions import Fraction

import incremesh
import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from incremesh import _core
from incremesh import predicates as P
from scipy.spatial import ConvexHull, Delaunay

from harness.checks import exact

IntArray = npt.NDArray[np.int64]

# ---- the local exact oracle (integer coordinates) --------------------------------------


def _det3(r0: list[np.ndarray], r1: list[np.ndarray], r2: list[np.ndarray]) -> np.ndarray:
    return (
        r0[0] * (r1[1] * r2[2] - r1[2] * r2[1])
        - r0[1] * (r1[0] * r2[2] - r1[2] * r2[0])
        + r0[2] * (r1[0] * r2[1] - r1[1] * r2[0])
    )


def orient_dets(pts: np.ndarray, tets: np.ndarray) -> np.ndarray:
    """det[b-a; c-a; d-a] of every tet, exactly (pts: integer object array)."""
    a, b, c, d = (pts[tets[:, i]] for i in range(4))
    u = [b[:, k] - a[:, k] for k in range(3)]
    v = [c[:, k] - a[:, k] for k in range(3)]
    w = [d[:, k] - a[:, k] for k in range(3)]
    return _det3(u, v, w)


def _det4(rows: list[list[np.ndarray]]) -> np.ndarray:
    """Determinant of 4x4 matrices given as rows[i][k] (arrays over matrices), exactly."""
    total = None
    for i in range(4):
        others = [[rows[r][k] for k in (1, 2, 3)] for r in range(4) if r != i]
        term = rows[i][0] * _det3(*others)
        total = term if total is None else (total - term if i % 2 else total + term)
    assert total is not None
    return total


def strictly_inside_counts(pts: np.ndarray, tets: np.ndarray, chunk: int = 512) -> np.ndarray:
    """For each (positively oriented) tet, how many points are strictly inside its open ball.

    With rows (1, p, |p|^2) for a, b, c, d and q, the 5x5 determinant D(q) equals the lifted
    determinant det[[a-q, |a-q|^2]; ..; [d-q, ..]] (subtract row q, then a column operation),
    which is negative exactly when q is strictly inside the sphere of a positive tet. D is
    linear in (1, qx, qy, qz, |q|^2) with the tet's cofactors as coefficients, so all points
    are tested by one exact integer matrix product.
    """
    lifted = (pts * pts).sum(axis=1)
    cols = [np.ones(len(pts), dtype=pts.dtype), pts[:, 0], pts[:, 1], pts[:, 2], lifted]
    q = np.stack(cols, axis=0)  # (5, n)
    out = np.zeros(len(tets), dtype=np.int64)
    for s in range(0, len(tets), chunk):
        t = tets[s : s + chunk]
        rows = [[c[t[:, i]] for c in cols] for i in range(4)]
        cof = []
        for j in range(5):
            minor = [[r[k] for k in range(5) if k != j] for r in rows]
            cof.append(_det4(minor) if j % 2 == 0 else -_det4(minor))
        d = np.dot(np.stack(cof, axis=1), q)  # (chunk, n)
        out[s : s + chunk] = (d < 0).sum(axis=1)
    return out


def face_counts(tets: np.ndarray) -> np.ndarray:
    faces = np.concatenate(
        [tets[:, [1, 2, 3]], tets[:, [0, 2, 3]], tets[:, [0, 1, 3]], tets[:, [0, 1, 2]]]
    )
    _, counts = np.unique(np.sort(faces, axis=1), axis=0, return_counts=True)
    return counts


def exact_ints(ipts: np.ndarray) -> np.ndarray:
    """The integer coordinates in a dtype whose arithmetic is exact for the oracle: int64 when
    |x| <= B = 100 (a cofactor of the 5x5 lifted matrix is below 4! 3B^2 B^3, a term of D(q)
    below 72 B^5 3 B^2, D(q) and every partial sum below 1100 B^7 < 2^63), Python ints
    otherwise."""
    arr = np.asarray(ipts, dtype=np.int64)
    return arr if np.abs(arr).max(initial=0) <= 100 else arr.astype(object)


def check_delaunay_exact(
    ipts: np.ndarray, tets: np.ndarray, hull_volume6: Fraction | None = None
) -> None:
    """Every tet positive (no flat one), no point strictly inside an open circumball, each
    face in at most two tets, and the tets' volumes add up to the convex hull's."""
    pts = exact_ints(ipts)
    assert tets.dtype == np.int64 and tets.ndim == 2 and tets.shape[1] == 4
    dets = orient_dets(pts, tets)
    assert all(d > 0 for d in dets), "a tetrahedron is flat or negatively oriented"
    inside = strictly_inside_counts(pts, tets)
    assert inside.max(initial=0) == 0, f"tet {int(np.argmax(inside))} has a point in its open ball"
    assert face_counts(tets).max() <= 2
    volume6 = sum(dets)
    if hull_volume6 is None:
        hull = ConvexHull(np.asarray(ipts, dtype=np.float64))
        assert float(volume6) / 6 == pytest.approx(hull.volume, rel=1e-12)
    else:
        assert volume6 == hull_volume6


def test_oracle_sign_conventions_match_harness_exact() -> None:
    rng = np.random.default_rng(5)
    ipts = rng.integers(-8, 9, size=(24, 3))
    pts = exact_ints(ipts)
    tets = rng.integers(0, 24, size=(25, 4))
    tets = tets[[len(set(t)) == 4 for t in tets]]
    dets = orient_dets(pts, tets)
    for t, d in zip(tets, dets):
        assert np.sign(d) == exact.orient3d(*[tuple(int(x) for x in ipts[i]) for i in t])
    # Make them positive, then compare the in-ball test point by point.
    tets = np.array([t if d > 0 else t[[1, 0, 2, 3]] for t, d in zip(tets, dets) if d != 0])
    counts = strictly_inside_counts(pts, tets)
    for t, c in zip(tets, counts):
        abcd = [tuple(int(x) for x in ipts[i]) for i in t]
        expected = sum(exact.insphere(*abcd, tuple(int(x) for x in q)) == 1 for q in ipts)
        assert c == expected


def test_oracle_rejects_broken_tetrahedralizations() -> None:
    ipts = np.array([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 3), (1, 1, -3)], dtype=np.int64)
    good = incremesh.delaunay3d(ipts.astype(np.float64))
    check_delaunay_exact(ipts, good)
    with pytest.raises(AssertionError):  # orientation flipped
        check_delaunay_exact(ipts, good[:, [1, 0, 2, 3]])
    with pytest.raises(AssertionError):  # a tet missing: the volume is short
        check_delaunay_exact(ipts, good[1:])
    moved = ipts.copy()
    moved[4] = (1, 1, -1)  # now inside the ball of the upper tet, same combinatorics
    with pytest.raises(AssertionError):
        check_delaunay_exact(moved, good)


# ---- local numbering ------------------------------------------------------------------


def test_face_vertex_table_puts_each_vertex_on_the_positive_side() -> None:
    fv = _core.TET_FACE_VERTEX
    tet = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    assert exact.orient3d(*tet) == 1
    for f in range(4):
        assert sorted(fv[f]) == sorted(set(range(4)) - {f})
        assert exact.orient3d(*(tet[i] for i in fv[f]), tet[f]) == 1
        # Replacing vertex f by a point p gives the side of face f on which p is.
        p = (0.25, 0.25, 0.25)
        replaced = [p if i == f else tet[i] for i in range(4)]
        assert exact.orient3d(*replaced) == exact.orient3d(*(tet[i] for i in fv[f]), p)


# ---- agreement with other engines -------------------------------------------------------


def _tet_set(tets: np.ndarray) -> set[tuple[int, ...]]:
    return {tuple(int(x) for x in t) for t in np.sort(tets, axis=1)}


@pytest.mark.parametrize("n,seed", [(50, 1), (500, 2), (3000, 3)])
def test_same_tets_as_scipy_on_random_points(n: int, seed: int) -> None:
    pts = np.random.default_rng(seed).random((n, 3))
    ours = incremesh.delaunay3d(pts)
    assert _tet_set(ours) == _tet_set(Delaunay(pts).simplices)
    assert _tet_set(incremesh.delaunay3d(pts, order="given")) == _tet_set(ours)


def test_random_dyadic_points_are_positive_exactly() -> None:
    rng = np.random.default_rng(7)
    ipts = rng.integers(0, 2**20, size=(2000, 3))
    tets = incremesh.delaunay3d(ipts / 2.0**20)
    assert all(d > 0 for d in orient_dets(ipts.astype(object), tets))
    assert face_counts(tets).max() <= 2


def test_same_tets_as_cgal_on_random_points() -> None:
    cgal_t3 = pytest.importorskip("CGAL.CGAL_Triangulation_3")
    kernel = pytest.importorskip("CGAL.CGAL_Kernel")
    pts = np.random.default_rng(11).random((1500, 3))
    dt = cgal_t3.Delaunay_triangulation_3()
    dt.insert([kernel.Point_3(*map(float, p)) for p in pts])
    index = {tuple(p): i for i, p in enumerate(pts.tolist())}
    cgal = set()
    for c in dt.finite_cells():
        vs = []
        for k in range(4):
            q = c.vertex(k).point()
            vs.append(index[(q.x(), q.y(), q.z())])
        cgal.add(tuple(sorted(vs)))
    assert _tet_set(incremesh.delaunay3d(pts)) == cgal


# ---- degenerate families, exact oracle ------------------------------------------------


def grid(s: int) -> IntArray:
    return np.array(list(itertools.product(range(s), repeat=3)), dtype=np.int64)


def sphere_points(r2: int) -> IntArray:
    r = int(np.sqrt(r2))
    return np.array(
        [p for p in itertools.product(range(-r, r + 1), repeat=3) if sum(x * x for x in p) == r2],
        dtype=np.int64,
    )


def two_planes() -> IntArray:
    low = [(2 * i, 2 * j, 0) for i in range(5) for j in range(5)]
    high = [(2 * i + 1, 2 * j + 1, 4) for i in range(4) for j in range(4)]
    return np.array(low + high, dtype=np.int64)


def cube_and_centre() -> IntArray:
    return np.array(list(itertools.product((0, 2), repeat=3)) + [(1, 1, 1)], dtype=np.int64)


FAMILIES = {
    "grid5": (lambda: grid(5), Fraction(6 * 4**3)),
    "cube_and_centre": (cube_and_centre, Fraction(6 * 8)),
    "sphere81": (lambda: sphere_points(81), None),
    "sphere81_and_centre": (lambda: np.vstack([sphere_points(81), [(0, 0, 0)]]), None),
    "sphere50": (lambda: sphere_points(50), None),
    "two_planes": (two_planes, None),
}


@pytest.mark.parametrize("order", ["brio", "given"])
@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_degenerate_family_is_delaunay_with_open_balls(family: str, order: str) -> None:
    make, volume6 = FAMILIES[family]
    ipts = make()
    tets = incremesh.delaunay3d(ipts.astype(np.float64), order=order)
    check_delaunay_exact(ipts, tets, volume6)
    again = incremesh.delaunay3d(ipts.astype(np.float64), order=order)
    assert np.array_equal(tets, again), "not deterministic"


def test_grid10_is_delaunay_with_open_balls() -> None:
    ipts = grid(10)
    tets = incremesh.delaunay3d(ipts.astype(np.float64))
    check_delaunay_exact(ipts, tets, Fraction(6 * 9**3))


def test_lattice_points_are_decided_by_plain_doubles() -> None:
    """Integer and dyadic grids fit the lattice rule of the static filters (predicates.hpp):
    every orient3d and insphere sign is the plain double evaluation, proven exact, so no exact
    stage runs; scaling by a power of two and shifting along the lattice change nothing."""
    ipts = grid(8)
    reference = incremesh.delaunay3d(ipts.astype(np.float64))
    check_delaunay_exact(ipts, reference, Fraction(6 * 7**3))
    for scale, shift in ((1.0, 0.0), (2.0**-20, 3.0), (2.0**30, -(2.0**35))):
        P.reset_stats()
        tets = incremesh.delaunay3d(ipts * scale + shift)
        stats = P.stats()
        assert stats["insphere"]["exact"] == 0 and stats["orient3d"]["exact"] == 0
        assert stats["insphere"]["calls"] > 0
        assert np.array_equal(tets, reference)


@pytest.mark.parametrize("far", [1000, 2**20])
def test_coarse_lattices_fall_back_to_the_exact_stage(far: int) -> None:
    """A grid with one far point spans more lattice steps than the rule allows: the degenerate
    signs then come from the exact stage, and the result is still exactly Delaunay."""
    ipts = np.vstack([grid(6), [(far, 2, 3)]])
    P.reset_stats()
    tets = incremesh.delaunay3d(ipts.astype(np.float64))
    assert P.stats()["insphere"]["exact"] > 0
    check_delaunay_exact(ipts, tets)


def test_shuffled_grid_in_given_order() -> None:
    ipts = grid(6)[np.random.default_rng(3).permutation(216)]
    tets = incremesh.delaunay3d(ipts.astype(np.float64), order="given")
    check_delaunay_exact(ipts, tets, Fraction(6 * 5**3))


@given(
    st.lists(
        st.tuples(*[st.integers(0, 3)] * 3),
        min_size=4,
        max_size=16,
        unique=True,
    )
)
def test_small_integer_sets_are_delaunay(points: list[tuple[int, int, int]]) -> None:
    ipts = np.array(points, dtype=np.int64)
    assume(np.linalg.matrix_rank(ipts[1:] - ipts[0]) == 3)
    for order in ("brio", "given"):
        check_delaunay_exact(ipts, incremesh.delaunay3d(ipts.astype(np.float64), order=order))


# ---- the kernel's API: two-step insertion, self-check -------------------------------


def test_find_cavity_changes_nothing_and_commit_reports_the_change() -> None:
    pts = np.random.default_rng(4).random((30, 3))
    tri = _core._Triangulation3D(pts)
    assert tri.init(0, 1, 2, 3)
    for v in range(4, 20):
        assert tri.insert(v)[0] == "inserted"
    before = tri.slots()
    status, dup, cavity, boundary = tri.find_cavity(20)
    assert status == "ready" and dup == -1 and cavity
    assert tri.slots() == before, "find_cavity modified the triangulation"
    # Abandon it: insert another vertex instead.
    assert tri.insert(21)[0] == "inserted"
    assert tri.is_valid(1) == (True, "")
    before = {s[0]: s for s in tri.slots()}
    status, _, cavity, boundary = tri.find_cavity(20)
    removed, created = tri.commit()
    assert sorted(removed) == sorted(cavity)
    assert len(created) == len(boundary)
    assert not set(removed) & set(created)
    after = {s[0]: s for s in tri.slots()}
    for t in removed:
        assert t not in after
    for t in created:
        assert 20 in after[t][2]
        if t in before:  # a reused slot has a new generation
            assert after[t][1] != before[t][1]
    assert tri.is_valid(1) == (True, "")
    stats = tri.stats()
    assert stats["inserted"] == 18 and stats["walk_fallbacks"] == 0


@given(st.lists(st.booleans(), min_size=10, max_size=40), st.integers(0, 2**32 - 1))
def test_abandoned_cavities_leave_no_trace(abandon: list[bool], seed: int) -> None:
    ipts = np.random.default_rng(seed).integers(0, 4, size=(len(abandon) + 4, 3))
    ipts[:4] = [(0, 0, 0), (5, 0, 0), (0, 5, 0), (0, 0, 5)]
    tri = _core._Triangulation3D(ipts.astype(np.float64))
    assert tri.init(0, 1, 2, 3)
    pending = list(range(4, len(ipts)))
    for drop in abandon:
        v = pending[0]
        status = tri.find_cavity(v)[0]
        if status == "duplicate":
            pending.pop(0)
            continue
        if drop:  # abandon: try the vertices in another order
            pending.append(pending.pop(0))
            continue
        tri.commit()
        pending.pop(0)
    assert tri.is_valid(1) == (True, "")
    tets = tri.tets()
    used = np.unique(tets)  # the inserted vertices: check against them only
    check_delaunay_exact(ipts[used], np.searchsorted(used, tets))


def test_inserting_a_duplicate_reports_the_existing_vertex() -> None:
    pts = np.array(
        [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.25, 0.25, 0.25), (0.25, 0.25, 0.25)]
    )
    tri = _core._Triangulation3D(pts)
    assert tri.init(0, 1, 2, 3)
    assert tri.insert(4)[0] == "inserted"
    before = tri.slots()
    status, dup, removed, created = tri.insert(5)
    assert (status, dup, removed, created) == ("duplicate", 4, [], [])
    assert tri.slots() == before
    assert tri.insert(2)[:2] == ("duplicate", 2)


def test_init_rejects_coplanar_points() -> None:
    tri = _core._Triangulation3D(np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0.0)]))
    assert not tri.init(0, 1, 2, 3)
    assert tri.insert(3)[0] == "not_initialized"


def test_is_valid_fails_on_broken_geometry() -> None:
    pts = np.array([(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 3), (1, 1, -3)], dtype=np.float64)
    tri = _core._Triangulation3D(pts)
    assert tri.init(0, 1, 2, 3)
    assert tri.insert(4)[0] == "inserted"
    assert tri.is_valid(1) == (True, "")
    moved = pts.copy()
    moved[4] = (1, 1, -0.5)  # inside the ball of (0, 1, 2, 3), same side of the shared face
    tri._replace_points(moved)
    assert tri.is_valid(0) == (True, "")
    ok, why = tri.is_valid(1)
    assert not ok and "not Delaunay" in why
    moved[4] = (1, 1, 0.5)  # across the shared face: the lower tet is inverted
    tri._replace_points(moved)
    ok, why = tri.is_valid(0)
    assert not ok and ("not positively oriented" in why or "face outwards" in why)


def test_is_valid_level1_on_degenerate_builds() -> None:
    for ipts in (grid(4), sphere_points(81), two_planes()):
        tri = _core._Triangulation3D(ipts.astype(np.float64))
        order = list(_core.brio_order(ipts.astype(np.float64)))
        first = [int(order[0])]
        # the first four affinely independent points of the order
        for k in order[1:]:
            cand = first + [int(k)]
            if np.linalg.matrix_rank(ipts[cand[1:]] - ipts[cand[0]]) == len(cand) - 1:
                first = cand
            if len(first) == 4:
                break
        assert tri.init(*first)
        for k in range(len(ipts)):
            if k not in first:
                assert tri.insert(k)[0] == "inserted"
        assert tri.is_valid(1) == (True, "")
        check_delaunay_exact(ipts, tri.tets())


# ---- spatial sort -------------------------------------------------------------------


@pytest.mark.parametrize("dim,bits", [(2, 1), (2, 3), (2, 5), (3, 1), (3, 2), (3, 4)])
def test_hilbert_index_visits_neighbouring_cells(dim: int, bits: int) -> None:
    cells = list(itertools.product(range(2**bits), repeat=dim))
    keys = {_core.hilbert_index(list(c), bits): c for c in cells}
    assert sorted(keys) == list(range(2 ** (dim * bits)))
    for k in range(1, len(cells)):
        a, b = keys[k - 1], keys[k]
        assert sum(abs(x - y) for x, y in zip(a, b)) == 1


def test_brio_order_is_a_deterministic_permutation() -> None:
    pts = np.random.default_rng(9).random((5000, 3))
    o = _core.brio_order(pts)
    assert sorted(o.tolist()) == list(range(5000))
    assert np.array_equal(o, _core.brio_order(pts))
    assert not np.array_equal(o, _core.brio_order(pts, seed=1))
    # The last round is the larger half, sorted along the curve: consecutive points close.
    last = pts[o[2500:]]
    step = np.linalg.norm(np.diff(last, axis=0), axis=1).mean()
    assert step < 0.2 * np.linalg.norm(np.diff(pts, axis=0), axis=1).mean()
    o2 = _core.brio_order(pts[:, :2])
    assert sorted(o2.tolist()) == list(range(5000))


def test_the_gil_is_released_during_the_computation() -> None:
    pts = np.random.default_rng(8).random((60_000, 3))
    done = threading.Event()
    span: list[float] = []

    def work() -> None:
        t0 = time.perf_counter()
        incremesh.delaunay3d(pts)
        span.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    stamps = [time.perf_counter()]
    worker.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
    worker.join()
    # Holding the GIL would stall this loop for the whole call.
    assert max(np.diff(stamps)) < 0.5 * span[0]


# ---- bad input ----------------------------------------------------------------------


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, 2.0**101])
def test_bad_coordinate_is_named(bad: float) -> None:
    pts = np.random.default_rng(0).random((10, 3))
    pts[7, 2] = bad
    with pytest.raises(ValueError, match="point 7 coordinate 2"):
        incremesh.delaunay3d(pts)


def test_largest_accepted_coordinate() -> None:
    pts = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2.0**100, 0, 0)])
    tets = incremesh.delaunay3d(pts)
    assert len(tets) >= 2


def test_duplicates_are_named_or_merged() -> None:
    pts = np.random.default_rng(1).random((200, 3))
    pts[150] = pts[37]
    with pytest.raises(ValueError, match="point 150 duplicates point 37"):
        incremesh.delaunay3d(pts)
    pts[180] = pts[37]
    tets, index_map = incremesh.delaunay3d(pts, merge_duplicates=True)
    expected_map = np.arange(200)
    expected_map[[150, 180]] = 37
    assert np.array_equal(index_map, expected_map)
    unique = np.delete(np.arange(200), [150, 180])
    reference = incremesh.delaunay3d(pts[unique])
    assert _tet_set(tets) == _tet_set(unique[reference])


def test_duplicate_of_a_first_point() -> None:
    pts = np.array([(0, 0, 0), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1.0)])
    with pytest.raises(ValueError, match="point 1 duplicates point 0"):
        incremesh.delaunay3d(pts, order="given")
    tets, index_map = incremesh.delaunay3d(pts, order="given", merge_duplicates=True)
    assert index_map.tolist() == [0, 0, 2, 3, 4]
    assert _tet_set(tets) == {(0, 2, 3, 4)}


@pytest.mark.parametrize(
    "pts",
    [
        [(0, 0, 0), (1, 0, 0), (0, 1, 0)],
        [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (3, 5, 0)],
        [(0, 0, 0), (1, 1, 1), (2, 2, 2), (3, 3, 3)],
        [(1, 2, 3)] * 5,
    ],
)
def test_fewer_than_four_affinely_independent_points(pts: list[tuple[float, float, float]]) -> None:
    with pytest.raises(ValueError, match="affinely independent"):
        incremesh.delaunay3d(np.array(pts, dtype=np.float64), merge_duplicates=True)


def test_bad_shape_and_order() -> None:
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        incremesh.delaunay3d(np.zeros((5, 2)))
    with pytest.raises(ValueError, match="order"):
        incremesh.delaunay3d(np.random.default_rng(0).random((5, 3)), order="random")
