"""Tests of the verified exemptions (harness.checks.excuses, through check_quality): a cell
the engine claims exempt passes only when the stated rule holds, decided exactly from the
input and the mesh; an unjustified exemption fails with the cell and the reason as witness.
Also the exact angle comparison (harness.checks._angles) against its oracle at ties."""

from __future__ import annotations

import math
from fractions import Fraction
from itertools import combinations
from pathlib import Path

import numpy as np
import pytest

import harness.io as hio
from harness.checks import check_quality
from harness.checks._angles import AngleThreshold
from harness.checks._context import CheckContext
from harness.checks.excuses import InputFeatures
from harness.checks.samples import orient_cells
from harness.mesh import Mesh
from harness.plc import PLC, Facet

FAMILIES = Path(__file__).resolve().parent.parent / "corpus" / "families"
RHO = {"max_radius_edge": 2.0}


# --- exact angle comparison -------------------------------------------------------------


@pytest.mark.parametrize("deg", [0.5, 10.0, 20.7, 30.0, 45.0, 59.999, 60.0, 90.0, 120.0, 150.0])
def test_angle_threshold_matches_floats_away_from_ties(deg: float) -> None:
    th = AngleThreshold(deg)
    for phi in np.linspace(0.0, 180.0, 181 * 3):
        if abs(phi - deg) < 1e-9:
            continue
        c = Fraction(math.cos(math.radians(phi)))
        assert th.compare(c, 1) == (1 if phi > deg else -1), (deg, phi)


@pytest.mark.parametrize("deg,c,D", [(30, 3, 12), (45, 1, 2), (60, 1, 4), (90, 0, 1),
                                     (120, -1, 4), (135, -1, 2), (150, -3, 12), (180, -1, 1)])
def test_angle_threshold_ties_are_exact(deg: int, c: int, D: int) -> None:
    # cos^2 of these angles is rational: an angle exactly at the threshold is not below it
    th = AngleThreshold(deg)
    assert th.compare(c, D) == 0 and not th.below(c, D)


def test_angle_threshold_separates_an_irrational_threshold_from_a_near_tie() -> None:
    # cos of float(20.7) degrees (20.69999999999999928945726423989981412887573...) to 60
    # digits (mpmath, 70 digits), one unit of the 60th digit either side
    th = AngleThreshold(20.7)
    c = Fraction("0.935444030829867329565548540265172857068945918579941275080995")
    eps = Fraction(1, 10**60)
    assert th.below(c + eps, 1) and not th.below(c - eps, 1)


# --- 2D ---------------------------------------------------------------------------------


def _wedge2d(deg: float = 10.0) -> tuple[PLC, Mesh]:
    """A wedge z=(0,0), a=(1,0), b=(cos, sin) (rounded to 2^-20) and its mesh with the
    points u = a/4, w = b/4 (exactly on the two wedge segments): the triangle (z, u, w) has
    the wedge's angle and a radius-edge ratio 1 / (2 sin 10deg) ~ 2.9."""
    s = 2.0**-20
    b = (round(math.cos(math.radians(deg)) / s) * s, round(math.sin(math.radians(deg)) / s) * s)
    V = np.array([[0.0, 0], [1, 0], b, [0.25, 0], [b[0] / 4, b[1] / 4]])
    plc = PLC(dim=2, vertices=V[:3], segments=np.array([[0, 1], [1, 2], [2, 0]]))
    cells = orient_cells(V, [[0, 3, 4], [3, 1, 2], [3, 2, 4]])
    return plc, Mesh(V, cells)


def test_unclaimed_skinny_cells_fail() -> None:
    plc, m = _wedge2d()
    r = check_quality(m, plc, bounds=RHO)
    assert not r.passed and r.metrics["radius_edge_violations"] >= 1


def test_justified_small_angle_exemption_passes() -> None:
    plc, m = _wedge2d()
    bad = [w["cell"] for w in check_quality(m, plc, bounds=RHO).witness["radius_edge"]]
    m.info["small_angle_cells"] = bad
    r = check_quality(m, plc, bounds=RHO)
    assert r.passed, r.message
    assert r.metrics["exemptions"]["justified"] == len(bad)


def test_exemption_without_input_or_off_the_segment_fails() -> None:
    plc, m = _wedge2d()
    m.info["small_angle_cells"] = [0]
    # no input: nothing to verify the excuse against
    r = check_quality(m, None, bounds=RHO)
    assert not r.passed
    (w,) = r.witness["unjustified_exemptions"]
    assert w["cell"] == 0 and "no input" in w["why"]
    # u moved one ulp off its segment: not on the feature, so no excuse (exact membership)
    V = m.vertices.copy()
    V[3, 1] = 2.0**-60
    r = check_quality(Mesh(V, m.cells, info=dict(m.info)), plc, bounds=RHO)
    assert not r.passed and [w["cell"] for w in r.witness["unjustified_exemptions"]] == [0]


def test_exemption_needs_an_angle_below_the_threshold() -> None:
    plc, m = _wedge2d(10.0)
    m.info["small_angle_cells"] = [w["cell"] for w in
                                   check_quality(m, plc, bounds=RHO).witness["radius_edge"]]
    assert check_quality(m, plc, bounds=RHO).passed
    assert not check_quality(m, plc, bounds=RHO, small_angle=5.0).passed
    m.info["small_angle"] = 5.0  # the engine's own option, as the adapter records it
    assert not check_quality(m, plc, bounds=RHO).passed


def test_exemption_at_a_right_angle_is_unjustified() -> None:
    # the unit square and a skinny triangle at its corner: the corner is 90 degrees
    V = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1], [2.0**-6, 0], [0, 2.0**-1]])
    plc = PLC(dim=2, vertices=V[:4], segments=np.array([[0, 1], [1, 2], [2, 3], [3, 0]]))
    m = Mesh(V, orient_cells(V, [[0, 4, 5]]), info={"unimproved_cells": [0]})
    r = check_quality(m, plc, bounds=RHO)
    assert not r.passed
    (w,) = r.witness["unjustified_exemptions"]
    assert w["reason"] == "unspecified" and "below 60" in w["why"]
    assert sorted(w["vertex_features"]) == [0, 4, 5]


def _needle_on_wedge() -> tuple[PLC, Mesh]:
    """The 10-degree wedge with the needle (p, q, r): p, q on the side za, 0.01 apart, r inside
    (a fan from r). Its shortest edge pq is a subsegment of za, which meets zb at 10 degrees."""
    s = 2.0**-20
    b = (round(math.cos(math.radians(10)) / s) * s, round(math.sin(math.radians(10)) / s) * s)
    V = np.array([[0.0, 0], [1, 0], b, [0.5, 0], [0.51, 0], [0.55, 0.05]])
    plc = PLC(dim=2, vertices=V[:3], segments=np.array([[0, 1], [1, 2], [2, 0]]))
    cells = orient_cells(V, [[0, 3, 5], [3, 4, 5], [4, 1, 5], [5, 1, 2], [0, 5, 2]])
    return plc, Mesh(V, cells)


def test_terminator_excuse_needs_a_short_protected_piece_the_centre_reaches() -> None:
    # (p, q, r) has no vertex on zb, so the two-feature rule fails; its circumcentre reaches
    # the subsegment pq (pq's only cell is the needle itself) and 3|pq|/4 < |pq|: excused.
    # (q, a, r) is over the bound too, but the only protected piece short against it (pq)
    # is out of its circumcentre's reach: not excused.
    plc, m = _needle_on_wedge()
    over = {w["cell"] for w in check_quality(m, plc, bounds=RHO,
                                             max_witnesses=10).witness["radius_edge"]}
    assert {1, 2} <= over
    m.info["small_angle_cells"] = [1, 2]
    r = check_quality(m, plc, bounds=RHO)
    assert not r.passed
    (w,) = r.witness["unjustified_exemptions"]
    assert w["cell"] == 2
    assert r.metrics["exemptions"]["justified"] == 1
    # without the small angle there is nothing protected: neither is excused
    r = check_quality(m, plc, bounds=RHO, small_angle=5.0)
    assert sorted(w["cell"] for w in r.witness["unjustified_exemptions"]) == [1, 2]
    # r moved next to p: the needle's shortest edge is now pr, and 3 |pq| / 4 > |pr|: pq is
    # not short against it, and nothing else protected is: not excused
    V = m.vertices.copy()
    V[5] = [0.5005, 0.0002]
    m2 = Mesh(V, m.cells, info={"small_angle_cells": [1]})
    r = check_quality(m2, plc, bounds=RHO)
    assert [w["cell"] for w in r.witness["unjustified_exemptions"]] == [1]


def test_ours_terminator_excuses_verified_on_the_mesh3d_regression() -> None:
    # The fuzz finding that left 101 unjustified small-angle cells: every excuse now holds
    # on the final mesh (the engine re-tries the terminator's cells at the end), some of them
    # through the terminator rule.
    pytest.importorskip("incremesh")
    from harness.compare.base import Bounds
    from harness.compare.ours import Ours3DEngine

    path = FAMILIES.parent / "regressions" / "fuzz_mesh3d_wrong_fbdb8a6e5e.poly"
    plc = hio.read(path)
    m = Ours3DEngine().mesh(plc, Bounds(radius_edge=2.0), 120)
    assert m.info["complete"]
    r = check_quality(m, plc, bounds={"max_radius_edge": 2.0}, max_witnesses=10**6)
    assert r.passed, r.message
    ctx = CheckContext(m, plc)
    feats = InputFeatures(ctx, 60.0)
    claimed = [int(k) for k in m.info["unrefined"]]
    members = feats.features_of(ctx.cells[claimed].ravel())
    by_terminator = [k for k in claimed
                     if feats.justify([int(v) for v in ctx.cells[k]], members) is None]
    assert by_terminator
    assert all(feats.terminator(k) is not None for k in by_terminator)


def test_size_bounds_are_never_excused() -> None:
    plc, m = _wedge2d()
    m.info["small_angle_cells"] = [0, 1, 2]
    r = check_quality(m, plc, bounds={"max_radius_edge": 2.0, "max_size": 0.01})
    assert not r.passed and r.metrics["size_violations"] >= 1
    assert any(w["why"] == "size bounds are never excused"
               for w in r.witness["unjustified_exemptions"])


def test_budget_exemption_is_incomplete_only_when_the_run_says_so() -> None:
    plc, m = _wedge2d()
    bad = [w["cell"] for w in check_quality(m, plc, bounds=RHO).witness["radius_edge"]]
    m.info.update({"unrefined": bad, "unrefined_reason": ["budget"] * len(bad),
                   "complete": False})
    r = check_quality(m, plc, bounds=RHO)
    assert not r.passed and r.incomplete and r.status == "incomplete"
    assert r.to_json()["status"] == "incomplete" and r.metrics["incomplete"] is True
    m.info["complete"] = True
    r = check_quality(m, plc, bounds=RHO)
    assert r.status == "fail" and "complete=True" in r.witness["unjustified_exemptions"][0]["why"]


def test_precision_exemption_needs_a_cell_a_few_ulps_wide() -> None:
    x0 = 2.0**20
    ulp = 2.0**-32  # ulp of 2^20
    V = np.array([[x0, x0], [x0 + 8 * ulp, x0], [x0 + 4 * ulp, x0 + ulp]])
    tiny = Mesh(V, orient_cells(V, [[0, 1, 2]]),
                info={"unrefined": [0], "unrefined_reason": ["precision"]})
    r = check_quality(tiny, None, bounds=RHO)
    assert r.passed, r.message
    V2 = V.copy()
    V2[:, 0] = (V2[:, 0] - x0) * 2**20 + x0  # the same shape, 2^20 times wider
    wide = Mesh(V2, orient_cells(V2, [[0, 1, 2]]), info=dict(tiny.info))
    r = check_quality(wide, None, bounds=RHO)
    assert not r.passed and r.witness["unjustified_exemptions"][0]["reason"] == "precision"


def test_unknown_reason_is_unjustified() -> None:
    plc, m = _wedge2d()
    m.info.update({"unrefined": [0], "unrefined_reason": ["felt_like_it"]})
    r = check_quality(m, plc, bounds=RHO)
    assert "unknown reason" in r.witness["unjustified_exemptions"][0]["why"]


def test_ours_small_angle_fan_exemptions_are_all_verified() -> None:
    incremesh = pytest.importorskip("incremesh")
    plc = hio.read(FAMILIES / "fam2d_small_angle_fan.poly")
    res = incremesh.mesh2d(plc.vertices, plc.segments, min_angle=30)
    names = {1: "small_input_angle", 2: "precision", 3: "budget"}
    m = Mesh(res.vertices, res.triangles,
             info={"unrefined": res.unrefined.tolist(),
                   "unrefined_reason": [names[int(x)] for x in res.unrefined_reason],
                   "complete": res.complete})
    assert len(res.unrefined) > 0
    r = check_quality(m, plc, bounds={"max_radius_edge": 1.0})
    assert r.passed, r.message
    assert r.metrics["exemptions"]["justified"] == len(res.unrefined)


# --- 3D ---------------------------------------------------------------------------------


def _wedge3d() -> PLC:
    plc = hio.read(FAMILIES / "fam3d_thin_wedge_10.poly")  # two facets at 10 degrees along z
    return plc


def test_3d_feature_pairs_of_a_thin_wedge() -> None:
    plc = _wedge3d()
    V = plc.vertices
    ctx = CheckContext(Mesh(V, np.zeros((0, 4), np.int64)), plc)
    feats = InputFeatures(ctx, 60.0)
    kinds = {}
    for ev in feats.small.values():
        kinds.setdefault(ev["kind"], []).append(ev)
    # the two 10-degree wedge faces (triangles 0 and 1) at vertices 2 and 3
    assert len(kinds["edge-edge"]) == 2
    assert all(ev["angle_deg"] == pytest.approx(10, abs=1e-4) for ev in kinds["edge-edge"])
    # the two side quads along the sharp edge (2, 3)
    ff = kinds["facet-facet"]
    assert len(ff) == 1 and ff[0]["edge"] == [2, 3]
    assert ff[0]["angle_deg"] == pytest.approx(10, abs=1e-4)
    # edges of one quad at 10 degrees to the plane of the other (at the sharp edge's ends)
    assert len(kinds["edge-facet"]) == 4
    assert not any(ev["angle_deg"] >= 60 for ev in feats.small.values())


def _tet_on_the_wedge(eps: float = 0.0) -> tuple[PLC, Mesh]:
    plc = _wedge3d()
    V = plc.vertices
    a, b = V[1], V[0]  # (1, 0, 0) on quad 2; b on quad 4
    u = a / 4 + np.array([0, 0, 0.125])  # exactly on quad (2, 1, 4, 3), not on the other quad
    w = b / 4 + np.array([0, 0, 0.125])  # exactly on quad (0, 2, 3, 5)
    u = u + np.array([0, eps, 0])
    pts = np.vstack([V, u, w, [0.25, 0.0125, 0.0625], [0.25, 0.0125, 0.1875]])
    cells = orient_cells(pts, [[6, 7, 8, 9]])
    return plc, Mesh(pts, cells, info={"small_angle_cells": [0]})


def test_3d_tet_on_two_facets_at_a_small_dihedral_angle_is_excused() -> None:
    plc, m = _tet_on_the_wedge()
    base = check_quality(Mesh(m.vertices, m.cells), plc, bounds=RHO)
    assert not base.passed  # the tet is over the bound
    r = check_quality(m, plc, bounds=RHO)
    assert r.passed, r.witness
    # one ulp-sized step off the facet: no excuse
    plc, m = _tet_on_the_wedge(2.0**-56)
    r = check_quality(m, plc, bounds=RHO)
    assert not r.passed and r.witness["unjustified_exemptions"][0]["cell"] == 0


def _on_facet_exactly(plc: PLC, facet: int, p: np.ndarray) -> bool:
    """Independent oracle: p (floats) exactly in the plane of the facet's first polygon and
    inside it (convex polygons only), with Fractions."""
    poly = [tuple(Fraction(float(x)) for x in plc.vertices[i]) for i in plc.facets[facet].polygons[0]]
    q = tuple(Fraction(float(x)) for x in p)

    def sub(a, b):  # type: ignore[no-untyped-def]
        return [x - y for x, y in zip(a, b)]

    def cross(a, b):  # type: ignore[no-untyped-def]
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    n = cross(sub(poly[1], poly[0]), sub(poly[2], poly[0]))
    if sum(x * y for x, y in zip(n, sub(q, poly[0]))) != 0:
        return False
    signs = set()
    for i in range(len(poly)):
        c = cross(sub(poly[(i + 1) % len(poly)], poly[i]), sub(q, poly[i]))
        s = sum(x * y for x, y in zip(c, n))
        signs.add((s > 0) - (s < 0))
    return not ({1, -1} <= signs)


def _on_edge_exactly(plc: PLC, a: int, b: int, p: np.ndarray) -> bool:
    A, B = (tuple(Fraction(float(x)) for x in plc.vertices[i]) for i in (a, b))
    q = tuple(Fraction(float(x)) for x in p)
    d = [y - x for x, y in zip(A, B)]
    w = [y - x for x, y in zip(A, q)]
    if any(d[i] * w[j] != d[j] * w[i] for i in range(3) for j in range(i + 1, 3)):
        return False
    t = sum(x * y for x, y in zip(w, d))
    return 0 <= t <= sum(x * x for x in d)


def _on_feature(plc: PLC, name: str, p: np.ndarray) -> bool:
    if name.startswith("facet "):
        return _on_facet_exactly(plc, int(name.split()[1]), p)
    a, b = (int(x) for x in name[len("input edge ("):-1].split(","))
    return _on_edge_exactly(plc, a, b, p)


def test_3d_tetgen_mesh_exemptions_are_verified_against_an_independent_oracle() -> None:
    """TetGen meshes a wedge whose two long faces meet at atan(1/8) ~ 7.1 degrees (the slanted
    face y = x / 8, so some of TetGen's Steiner points on it are exact and some rounded off
    it). Every cell is claimed exempt; the oracle (Fractions, written here) confirms each
    justification's memberships, and that no unjustified cell has a vertex only on one long
    face and another only on the other (which the facet-facet rule would excuse)."""
    tet = pytest.importorskip("meshpy.tet")
    V = np.array([[1, 0.125, 0], [1, 0, 0], [0, 0, 0], [0, 0, 0.25], [1, 0, 0.25],
                  [1, 0.125, 0.25]])
    polys = [[0, 1, 2], [3, 4, 5], [2, 1, 4, 3], [1, 0, 5, 4], [0, 2, 3, 5]]
    plc = PLC(dim=3, vertices=V, facets=[Facet(polygons=[np.array(p)]) for p in polys])
    mi = tet.MeshInfo()
    mi.set_points([tuple(map(float, p)) for p in V])
    mi.set_facets(polys)
    out = tet.tetrahedralize(mi, tet.Options("pq1.2a0.0002Q"))
    P = np.asarray(out.points, dtype=np.float64)
    C = orient_cells(P, np.asarray(out.elements, dtype=np.int64))
    m = Mesh(P, C, info={"small_angle_cells": list(range(len(C)))})  # claim every cell
    r = check_quality(m, plc, bounds={"max_radius_edge": 1.1}, max_witnesses=10**6)
    ex = r.metrics["exemptions"]
    assert ex["justified"] > 0 and ex["unjustified"] > 0, ex
    for w in r.witness["unjustified_exemptions"]:
        vs = C[w["cell"]]
        on2 = {int(v) for v in vs if _on_facet_exactly(plc, 2, P[v])}
        on4 = {int(v) for v in vs if _on_facet_exactly(plc, 4, P[v])}
        assert not (on2 - on4 and on4 - on2), w
    # the justified ones (within bounds or excused) carry no witness: re-derive a few
    from harness.checks.excuses import InputFeatures as IF

    ctx = CheckContext(m, plc)
    feats = IF(ctx, 60.0)
    bad = {w["cell"] for w in r.witness["unjustified_exemptions"]}
    radius_bad = check_quality(Mesh(P, C), plc, bounds={"max_radius_edge": 1.1},
                               max_witnesses=10**6).witness["radius_edge"]
    justified = [w["cell"] for w in radius_bad if w["cell"] not in bad]
    assert len(justified) == ex["justified"]
    members = feats.features_of(C[justified].ravel())
    for k in justified:
        ev = feats.justify([int(v) for v in C[k]], members)
        if ev is None:  # excused by the terminator: a short piece on a long face or edge
            t = feats.terminator(k)
            assert t is not None
            piece = P[t["piece"]]
            short = min(np.linalg.norm(P[u] - P[w]) for u, w in combinations(C[k], 2))
            assert max(np.linalg.norm(x - y) for x, y in combinations(piece, 2)) < 2 * short
            continue
        assert _on_feature(plc, ev["feature_u"], P[ev["u"]])
        assert not _on_feature(plc, ev["feature_w"], P[ev["u"]])
        assert _on_feature(plc, ev["feature_w"], P[ev["w"]])
        assert not _on_feature(plc, ev["feature_u"], P[ev["w"]])
