"""Tests of the 2D mesher: exact checks of conforming Delaunay, conformity, quality.

The checker here is independent of the library: exact Fraction arithmetic (harness.checks.exact
when present) on the exact output positions (segment vertices rebuilt from their exact
definition vertex_segment_ab / vertex_segment_s). Properties, each a named function:

* ``delaunay_violations``: no output vertex strictly inside any triangle's open circumcircle
  (candidates in a box around the exact circumcentre, provably complete, decisions exact);
* ``conformity_violations``: each input segment is the union of consecutive output edges
  through the vertices on it, every boundary edge of the triangle set lies on an input segment,
  every triangle is strictly counterclockwise;
* ``quality_violations``: every triangle not listed in ``unrefined`` has radius-edge ratio at
  most the bound (exactly, on the output coordinates, with B^2 rational).

Every checker is fed a broken mesh and must fail.
"""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import incremesh
import numpy as np
import pytest
from _corpus import corpus_files, require

Q = Fraction


def _orient(a, b, c) -> int:
    d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (d > 0) - (d < 0)


def _incircle(a, b, c, d) -> int:
    """+1 iff d strictly inside the circle through a, b, c (any orientation)."""
    m = [[p[0] - d[0], p[1] - d[1]] for p in (a, b, c)]
    det = sum(
        (m[i][0] ** 2 + m[i][1] ** 2) * (m[(i + 1) % 3][0] * m[(i + 2) % 3][1] - m[(i + 2) % 3][0] * m[(i + 1) % 3][1])
        for i in range(3)
    )
    s = (det > 0) - (det < 0)
    return s * _orient(a, b, c)


def exact_positions(r: incremesh.Mesh2DResult, inp: np.ndarray) -> list[tuple[Fraction, Fraction]]:
    out = []
    for i, p in enumerate(r.vertices):
        if r.vertex_kind[i] == 1:
            a, b = r.vertex_segment_ab[i]
            s = Q(float(r.vertex_segment_s[i]))
            A, B = inp[a], inp[b]
            out.append((Q(A[0]) + s * (Q(B[0]) - Q(A[0])), Q(A[1]) + s * (Q(B[1]) - Q(A[1]))))
        else:
            out.append((Q(float(p[0])), Q(float(p[1]))))
    return out


def _upper_sqrt(x: Fraction) -> Fraction:
    """A rational r >= sqrt(x) (x >= 0), by an integer square root: checked exactly."""
    k = 128
    r = Fraction(math.isqrt((x.numerator << (2 * k)) // x.denominator + 1) + 1, 1 << k)
    assert r * r >= x
    return r


def delaunay_violations(pos: list, vf: np.ndarray, tris: np.ndarray) -> list[str]:
    """Exact: for each triangle, the exact circumcentre c and a rational radius bound
    R' >= R (checked exactly); a vertex strictly inside the circle lies in the box c -+ R', so
    its correctly rounded coordinates lie in the correctly rounded box (rounding is monotone):
    the float box test loses no candidate. ``vf`` (the engine's rounding) is not used for
    the decision: the floats are those of the exact positions."""
    del vf
    fx = np.array([float(p[0]) for p in pos])
    fy = np.array([float(p[1]) for p in pos])
    errs = []
    for k, (a, b, c) in enumerate(tris):
        pa, pb, pc = pos[a], pos[b], pos[c]
        d = 2 * ((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]))
        if d == 0:
            errs.append(f"triangle {k} is degenerate")
            continue
        bb = (pb[0] - pa[0]) ** 2 + (pb[1] - pa[1]) ** 2
        cc = (pc[0] - pa[0]) ** 2 + (pc[1] - pa[1]) ** 2
        ux = ((pc[1] - pa[1]) * bb - (pb[1] - pa[1]) * cc) / d
        uy = ((pb[0] - pa[0]) * cc - (pc[0] - pa[0]) * bb) / d
        r = _upper_sqrt(ux * ux + uy * uy)
        cx, cy = pa[0] + ux, pa[1] + uy
        box = ((fx >= float(cx - r)) & (fx <= float(cx + r))
               & (fy >= float(cy - r)) & (fy <= float(cy + r)))
        for i in np.nonzero(box)[0]:
            if i in (a, b, c):
                continue
            if _incircle(pos[a], pos[b], pos[c], pos[i]) > 0:
                errs.append(f"vertex {i} strictly inside circumcircle of triangle {k}")
    return errs


def conformity_violations(r: incremesh.Mesh2DResult, pos: list, segments: np.ndarray) -> list[str]:
    errs = []
    edges: dict[tuple[int, int], int] = {}
    for k, (a, b, c) in enumerate(r.triangles):
        if _orient(pos[a], pos[b], pos[c]) != 1:
            errs.append(f"triangle {k} not strictly counterclockwise")
        for u, w in ((a, b), (b, c), (c, a)):
            e = (min(u, w), max(u, w))
            edges[e] = edges.get(e, 0) + 1
    # vertices on each input segment, ordered by exact parameter
    on_seg: dict[int, list[tuple[Fraction, int]]] = {s: [] for s in range(len(segments))}
    used = {int(x) for x in np.ravel(r.triangles)}
    for i in range(len(r.vertices)):
        if r.vertex_kind[i] == 1:
            s = int(r.vertex_segment[i])
            a, b = r.vertex_segment_ab[i]
            sv = Q(float(r.vertex_segment_s[i]))
            t = sv if a == segments[s][0] else 1 - sv
            on_seg[s].append((t, i))
    seg_edges = set()
    for s, (a, b) in enumerate(segments):
        chain = [(Q(0), int(a))] + sorted(on_seg[s]) + [(Q(1), int(b))]
        for (t0, u), (t1, w) in zip(chain, chain[1:]):
            if not t0 < t1:
                errs.append(f"segment {s}: vertices {u}, {w} not strictly ordered")
            e = (min(u, w), max(u, w))
            seg_edges.add(e)
            # a piece inside a removed region (both ends off the mesh) has no triangle
            if e not in edges and (u in used or w in used):
                errs.append(f"segment {s}: piece {u}-{w} is not an output edge")
    for e, n in edges.items():
        if n > 2:
            errs.append(f"edge {e} in {n} triangles")
        elif n == 1 and e not in seg_edges:
            errs.append(f"boundary edge {e} is not on an input segment")
    return errs


def quality_violations(r: incremesh.Mesh2DResult, b2: Fraction) -> list[str]:
    errs = []
    excused = {int(k) for k in r.unrefined}
    for k, (a, b, c) in enumerate(r.triangles):
        if k in excused:
            continue
        A, B, C = ([Q(float(x)) for x in r.vertices[v]] for v in (a, b, c))
        l2 = sorted(((B[0] - A[0]) ** 2 + (B[1] - A[1]) ** 2, (C[0] - B[0]) ** 2 + (C[1] - B[1]) ** 2,
                     (A[0] - C[0]) ** 2 + (A[1] - C[1]) ** 2))
        cross = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0])
        if l2[1] * l2[2] > b2 * 4 * cross * cross:  # ratio^2 = l2*l3 / (4 cross^2)
            errs.append(f"triangle {k} above the radius-edge bound")
    return errs


def read_poly(path: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertices (duplicates merged exactly), segments, holes of a 2D .poly file."""
    try:
        import harness.io as hio

        plc = hio.read(path)
        v = np.asarray(plc.vertices, dtype=np.float64)
        s = np.asarray(plc.segments, dtype=np.int64).reshape(-1, 2)
        h = np.asarray(plc.holes, dtype=np.float64).reshape(-1, 2) if plc.holes is not None else np.zeros((0, 2))
    except ImportError:  # pragma: no cover - tiny local reader
        with open(path) as fh:
            lines = [ln.split("#")[0].split() for ln in fh]
        lines = [ln for ln in lines if ln]
        n, _dim, _na, _nm = map(int, lines[0][:4])
        base = int(lines[1][0])
        v = np.array([[float(x) for x in ln[1:3]] for ln in lines[1:1 + n]])
        ns = int(lines[1 + n][0])
        s = np.array([[int(ln[1]) - base, int(ln[2]) - base] for ln in lines[2 + n:2 + n + ns]]).reshape(-1, 2)
        nh = int(lines[2 + n + ns][0])
        h = np.array([[float(x) for x in ln[1:3]] for ln in lines[3 + n + ns:3 + n + ns + nh]]).reshape(-1, 2)
    first: dict[tuple[float, float], int] = {}
    remap = np.zeros(len(v), dtype=np.int64)
    keep = []
    for i, p in enumerate(map(tuple, v)):
        if p not in first:
            first[p] = len(keep)
            keep.append(i)
        remap[i] = first[p]
    v = v[keep]
    s = remap[s]
    seen, segs = set(), []
    for a, b in s:
        e = (min(a, b), max(a, b))
        if a != b and e not in seen:
            seen.add(e)
            segs.append((a, b))
    return v, np.array(segs, dtype=np.int64).reshape(-1, 2), h


def tri_areas(r: incremesh.Mesh2DResult) -> np.ndarray:
    p = r.vertices[r.triangles]
    u, w = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    return 0.5 * np.abs(u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0])


def check_all(r: incremesh.Mesh2DResult, v: np.ndarray, s: np.ndarray, b2: Fraction) -> list[str]:
    pos = exact_positions(r, v)
    vf = np.asarray(r.vertices)
    return delaunay_violations(pos, vf, r.triangles) + conformity_violations(r, pos, s) + quality_violations(r, b2)


# Real 2D inputs (ours in corpus/real; Triangle's, fem2d's, Burkardt's in the shared corpus, when
# present) at two
# angles, and the repository's 2D families at the switch of their manifest row (-pq20.7).
REAL_POLYS = corpus_files(["ours__*.poly", "triangle__*.poly", "fem2d__*.poly", "jburkardt__*.poly"])
FAMILY_POLYS = corpus_files(["fam2d_*.poly"], shared=False)
CASES = require(
    [(p, a) for p in REAL_POLYS for a in ("20.7deg", "30deg")] + [(p, "20.7deg") for p in FAMILY_POLYS],
    "the 2D corpus meshes",
)
ANGLES = {"20.7deg": (None, Q(2)), "30deg": (30.0, Q(1))}


@pytest.mark.parametrize("path,angle_id", CASES, ids=[f"{p.name}-{a}" for p, a in CASES])
def test_corpus_mesh_is_exact_conforming_delaunay_with_quality(path: Path, angle_id: str) -> None:
    angle, b2 = ANGLES[angle_id]
    v, s, h = read_poly(str(path))
    hull = path.name == "triangle__box.poly" or not len(s)  # Triangle's -c for these
    r = incremesh.mesh2d(v, s, holes=h if len(h) else None, min_angle=angle, max_steiner=200000, time_limit=30,
                         convex_hull=hull, self_check=True)
    assert r.complete, r.stop_reason
    assert r.stats["self_check"] == "ok"
    assert len(r.triangles) > 0
    assert check_all(r, v, r.segments, b2) == []
    # unrefined triangles are only those excused by a small input angle
    assert {int(x) for x in r.unrefined_reason} <= {1}


@pytest.mark.parametrize("angle", [20.7, 30.0])
def test_unit_square_with_area_bound(angle: float) -> None:
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    s = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    r = incremesh.mesh2d(v, s, min_angle=angle, max_area=0.002)
    assert r.complete
    b2 = Q(1) / (4 * Q(math.sin(math.radians(angle))) ** 2)
    assert check_all(r, v, s, b2 * Q(1 + 2**-40)) == []
    area = tri_areas(r)
    assert max(area) <= 0.002 and abs(sum(area) - 1.0) < 1e-12


def test_checkers_fail_on_broken_meshes() -> None:
    v = np.array([[0, 0], [1, 0.125], [1.25, 0.875], [0.375, 1.0625], [-0.25, 0.5]])  # irregular
    s = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 0]])
    r = incremesh.mesh2d(v, s, min_angle=30, max_area=0.05)
    assert check_all(r, v, s, Q(1)) == []
    pos = exact_positions(r, v)
    vf = np.asarray(r.vertices)
    # 1. flip a Delaunay edge -> Delaunay violation
    tris = r.triangles.copy()
    done = False
    for i in range(len(tris)):
        for j in range(i + 1, len(tris)):
            sh = set(tris[i]) & set(tris[j])
            if len(sh) == 2:
                a, b = sh
                c = (set(tris[i]) - sh).pop()
                d = (set(tris[j]) - sh).pop()
                if _orient(pos[c], pos[a], pos[d]) * _orient(pos[c], pos[b], pos[d]) < 0 and \
                        _incircle(pos[a], pos[b], pos[c], pos[d]) < 0:
                    t1, t2 = [c, d, a], [d, c, b]
                    if _orient(*[pos[x] for x in t1]) < 0:
                        t1 = t1[::-1]
                    if _orient(*[pos[x] for x in t2]) < 0:
                        t2 = t2[::-1]
                    tris[i], tris[j] = t1, t2
                    done = True
                    break
        if done:
            break
    assert done and delaunay_violations(pos, vf, tris) != []
    # 2. drop a triangle -> boundary edge not on a segment
    r2 = incremesh.mesh2d(v, s, min_angle=30, max_area=0.05)
    r2.triangles = r2.triangles[1:]
    assert conformity_violations(r2, exact_positions(r2, v), s) != []
    # 3. quality: a stricter bound than the one meshed for
    assert quality_violations(r, Q(1, 2)) != []


def test_delaunay_checker_catches_a_near_miss_of_the_float_circle() -> None:
    """Exact points at x ~ 2^52, where the doubles are one unit apart: the rounding of
    c = (X + 1/2, 1/4) to (X, 1/4) moves the float circumcircle of abc off the exact one, and
    the old prefilter (distance to the float centre within 1.1 float radii, on the rounded
    points) dropped q, which is strictly inside the exact circle. The exact box finds it."""
    X = Q(2**52)
    pos = [(X, Q(0)), (X + 1, Q(0)), (X + Q(1, 2), Q(1, 4)), (X + Q(1, 2), Q(-9, 10))]
    vf = np.array([[float(x) for x in p] for p in pos])
    tris = np.array([[0, 1, 2]])
    assert _incircle(*pos[:3], pos[3]) > 0  # inside, exactly
    # the old prefilter, for the record
    pa, pb, pc = vf[0], vf[1], vf[2]
    d = 2 * ((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]))
    bb, cc = np.dot(pb - pa, pb - pa), np.dot(pc - pa, pc - pa)
    ux = ((pc[1] - pa[1]) * bb - (pb[1] - pa[1]) * cc) / d
    uy = ((pb[0] - pa[0]) * cc - (pc[0] - pa[0]) * bb) / d
    dist = math.hypot(vf[3, 0] - pa[0] - ux, vf[3, 1] - pa[1] - uy)
    assert dist > 1.1 * math.hypot(ux, uy)
    assert delaunay_violations(pos, vf, tris) == ["vertex 3 strictly inside circumcircle of triangle 0"]


def test_holes_and_regions() -> None:
    # square with a square hole and two regions split by a vertical segment
    v = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [2, 1], [2, 2], [1, 2], [3, 0], [3, 4.0]])
    s = np.array([[0, 8], [8, 1], [1, 2], [2, 9], [9, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [8, 9]])
    r = incremesh.mesh2d(v, s, holes=[[1.5, 1.5]], regions=[[0.5, 0.5, 7.0, 0.05], [3.5, 0.5, 9.0, -1]],
                         min_angle=25)
    assert r.complete
    assert check_all(r, v, s, Q(1) / (4 * Q(math.sin(math.radians(25))) ** 2)) == []
    cent = r.vertices[r.triangles].mean(axis=1)
    inhole = (cent[:, 0] > 1) & (cent[:, 0] < 2) & (cent[:, 1] > 1) & (cent[:, 1] < 2)
    assert not inhole.any()
    left = cent[:, 0] < 3
    assert set(r.triangle_attribute[left]) == {7.0} and set(r.triangle_attribute[~left]) == {9.0}
    area = tri_areas(r)
    assert area[left].max() <= 0.05
    assert abs(area.sum() - 15.0) < 1e-9


@pytest.mark.parametrize("deg", [1.0, 4.0, 10.0])
def test_small_input_angle_terminates_and_reports(deg: float) -> None:
    th = math.radians(deg)
    v = np.array([[0, 0], [1, 0], [math.cos(th), math.sin(th)], [-0.5, 0.5]])
    s = np.array([[0, 1], [0, 2], [1, 2], [2, 3], [3, 0]])
    for angle in (20.7, 30.0):
        r = incremesh.mesh2d(v, s, min_angle=angle, max_steiner=50000, time_limit=20)
        assert r.complete, r.stop_reason
        b2 = Q(1) / (4 * Q(math.sin(math.radians(angle))) ** 2)
        assert check_all(r, v, s, b2 * Q(1 + 2**-40)) == []
        assert {int(x) for x in r.unrefined_reason} <= {1}


def test_budget_stops_honestly() -> None:
    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    s = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    r = incremesh.mesh2d(v, s, min_angle=30, max_area=1e-4, max_steiner=100)
    assert not r.complete and r.stop_reason == "max_steiner"
    assert r.stats["segment_vertices"] + r.stats["interior_vertices"] <= 100
    assert {int(x) for x in r.unrefined_reason} <= {1, 3}


def test_collinear_and_cocircular_degenerate_inputs() -> None:
    # grid of squares (many collinear segments, cocircular quadruples)
    k = 4
    idx = {(i, j): n for n, (i, j) in enumerate((i, j) for i in range(k + 1) for j in range(k + 1))}
    v = np.array(list(idx), dtype=np.float64)
    segs = [(idx[i, j], idx[i + 1, j]) for i in range(k) for j in range(k + 1)]
    segs += [(idx[i, j], idx[i, j + 1]) for i in range(k + 1) for j in range(k)]
    s = np.array(segs)
    for angle in (None, 30.0):
        r = incremesh.mesh2d(v, s, min_angle=angle)
        assert r.complete
        assert check_all(r, v, s, Q(2) if angle is None else Q(1)) == []


@pytest.mark.parametrize(
    "verts,segs,msg",
    [
        ([[0, 0], [1, 0], [0, float("nan")]], [], "vertex 2 coordinate 1"),
        ([[0, 0], [1, 0], [0, 1], [1, 0]], [], "vertex 3 duplicates vertex 1"),
        ([[0, 0], [1, 0], [0, 1]], [[0, 5]], "segment 0 .* does not exist"),
        ([[0, 0], [1, 0], [0, 1]], [[1, 1]], "same vertex at both ends"),
        ([[0, 0], [1, 0], [0, 1]], [[0, 1], [1, 0]], "segment 1 .* duplicates segment 0"),
        ([[0, 0], [2, 0], [1, 0], [0, 1]], [[0, 1]], "segment 0 .* passes through vertex 2"),
        ([[0, 0], [1, 1], [1, 0], [0, 1]], [[0, 1], [2, 3]], "segment 0 .* crosses segment 1"),
        ([[0, 0], [1, 1], [2, 2]], [], "collinear"),
    ],
)
def test_bad_input_named(verts: list, segs: list, msg: str) -> None:
    with pytest.raises(ValueError, match=msg):
        incremesh.mesh2d(np.array(verts, dtype=np.float64), np.array(segs, dtype=np.int64).reshape(-1, 2))


def _ring(n: int, r: float, start: int) -> tuple[list, list]:
    pts = [[r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n)] for k in range(n)]
    return pts, [[start + k, start + (k + 1) % n] for k in range(n)]


@pytest.mark.parametrize("angle,b2", [(None, Q(2)), (30.0, Q(1))], ids=["20.7deg", "30deg"])
def test_degenerate_families(angle: float | None, b2: Fraction) -> None:
    cases = []
    # square annulus (Figure 8's face)
    v = [[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [3, 1], [3, 3], [1, 3]]
    s = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]
    cases.append((v, s, [[2, 2]]))
    # circular annulus: cocircular vertices on two rings (Pythagorean integer points, exact)
    outer = [(x, y) for x in range(-25, 26) for y in range(-25, 26) if x * x + y * y == 625]
    inner = [(x, y) for x in range(-5, 6) for y in range(-5, 6) if x * x + y * y == 25]
    outer.sort(key=lambda p: math.atan2(p[1], p[0]))
    inner.sort(key=lambda p: math.atan2(p[1], p[0]))
    v = [list(p) for p in outer] + [list(p) for p in inner]
    no, ni = len(outer), len(inner)
    s = [[k, (k + 1) % no] for k in range(no)] + [[no + k, no + (k + 1) % ni] for k in range(ni)]
    cases.append((v, s, [[0, 0]]))
    # many collinear segments: a comb of parallel segments inside a box
    v = [[0, 0], [8, 0], [8, 8], [0, 8]]
    s = [[0, 1], [1, 2], [2, 3], [3, 0]]
    for k in range(1, 8):
        v += [[1, k], [7, k]]
        s.append([len(v) - 2, len(v) - 1])
    cases.append((v, s, None))
    # cocircular points alone (convex hull kept)
    v = [list(p) for p in outer]
    cases.append((v, [], None))
    for v, s, h in cases:
        va = np.array(v, dtype=np.float64)
        sa = np.array(s, dtype=np.int64).reshape(-1, 2)
        r = incremesh.mesh2d(va, sa, holes=h, min_angle=angle, max_steiner=100000, time_limit=20)
        assert r.complete, r.stop_reason
        assert len(r.triangles) > 0
        assert check_all(r, va, r.segments, b2) == []


OFFCENTER_POLYS = require(
    [p for p in REAL_POLYS if p.name.endswith(("A.poly", "face.poly", "ring.poly", "ours__map.poly", "ours__letter_R.poly"))]
    + corpus_files(["fam2d_square_annulus.poly", "fam2d_ngon_annulus_16.poly"], shared=False),
    "the off-centre meshes",
)


@pytest.mark.parametrize("path", OFFCENTER_POLYS, ids=[p.name for p in OFFCENTER_POLYS])
def test_offcenters_pass_the_same_exact_checks(path: Path) -> None:
    v, s, h = read_poly(str(path))
    r = incremesh.mesh2d(v, s, holes=h if len(h) else None, min_angle=30, offcenters=True, max_steiner=100000)
    assert r.complete
    assert check_all(r, v, r.segments, Q(1)) == []


def test_time_limit_stops_honestly_and_gil_is_released() -> None:
    import threading

    v = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    s = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    ticks = []
    stop = threading.Event()

    def ticker() -> None:
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.01)

    th = threading.Thread(target=ticker)
    th.start()
    r = incremesh.mesh2d(v, s, min_angle=30, max_area=1e-7, time_limit=0.3)
    stop.set()
    th.join()
    assert not r.complete and r.stop_reason == "time_limit"
    assert len(ticks) >= 5  # the other thread ran while the mesher worked
