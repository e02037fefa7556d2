"""Tests of the comparators (harness.compare): isolation statuses, clean skips when a tool is
missing, switch formatting, the PLC surface triangulation and orientation, the adapters on
tiny inputs (each skipped when its tool is not installed), and the Hausdorff measure."""

from __future__ import annotations

import importlib.util
import math
import sys
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from harness.compare import ENGINES, Bounds, get_engine, run_isolated
from harness.compare.base import fixed, run_child
from harness.compare.surface import boundary_triangles, ear_clip, orient_outward, plc_surface
from harness.mesh import Mesh
from harness.report.cases import cube, l_prism, slab_annulus, square, square_hole


def _has(mod: str) -> bool:
    try:
        return importlib.util.find_spec(mod) is not None
    except (ImportError, ValueError):
        return False


# --- isolation --------------------------------------------------------------------------


def test_child_return_is_ok():
    status, result, msg, _ = run_child({"kind": "probe", "action": "return", "value": 7}, 30)
    assert status == "ok", msg
    assert result == {"echo": 7}


def test_child_exception_is_error_naming_it():
    status, _, msg, _ = run_child({"kind": "probe", "action": "raise"}, 30)
    assert status == "error"
    assert "ArithmeticError" in msg


def test_child_abort_is_crash():
    status, _, msg, _ = run_child({"kind": "probe", "action": "abort"}, 30)
    assert status == "crash"
    assert "signal" in msg


def test_child_over_budget_is_timeout():
    status, _, _msg, wall = run_child({"kind": "probe", "action": "sleep", "seconds": 30}, 1.0)
    assert status == "timeout"
    assert wall < 15


# --- missing tools skip cleanly ---------------------------------------------------------

MISSING = {
    "triangle": ["triangle"],
    "cgal-mesh2": ["CGAL", "CGAL.CGAL_Mesh_2"],
    "cgal-conform2": ["CGAL", "CGAL.CGAL_Mesh_2"],
    "cgal-mesh3": ["CGAL", "CGAL.CGAL_Mesh_3", "CGAL.CGAL_Polyhedron_3"],
    "tetgen": ["meshpy", "meshpy.tet", "tetgen"],
    "incremesh": ["incremesh"],
    "incremesh3d": ["incremesh"],
}


@pytest.mark.parametrize("name", sorted(ENGINES))
def test_engine_skips_with_reason_when_tool_missing(name, monkeypatch):
    for mod in MISSING[name]:
        monkeypatch.setitem(sys.modules, mod, None)  # import of it raises ImportError
    eng = get_engine(name)
    ok, why = eng.available()
    assert not ok
    assert why
    plc = square() if 2 in eng.dims else cube()
    run = run_isolated(eng, plc, Bounds(), 10)
    assert run.status == "skipped"
    assert run.message == why
    assert run.mesh is None


def test_engine_skips_other_dimension():
    run = run_isolated(get_engine("triangle"), cube(), Bounds(), 10)
    assert run.status == "skipped"
    assert "3D" in run.message


def test_ours_3d_is_available_iff_the_library_has_mesh3d():
    ok, why = get_engine("incremesh3d").available()
    im = sys.modules.get("incremesh")
    if ok:
        assert im is not None and hasattr(im, "mesh3d")
    else:
        assert "not" in why


def test_unknown_engine_named():
    with pytest.raises(KeyError, match="nosuch"):
        get_engine("nosuch")


# --- switches ---------------------------------------------------------------------------


def test_fixed_has_no_exponent():
    assert fixed(1e-5) == "0.00001"
    assert fixed(2.0) == "2"
    assert fixed(0.125) == "0.125"


@given(st.floats(min_value=1e-9, max_value=1e6, allow_nan=False))
def test_fixed_round_trips_without_exponent(x):
    s = fixed(x)
    assert "e" not in s.lower()
    assert math.isclose(float(s), x, rel_tol=1e-6, abs_tol=1e-12)


def test_fixed_rejects_nonpositive():
    with pytest.raises(ValueError):
        fixed(0.0)


def test_bounds_min_angle():
    assert math.isclose(Bounds(radius_edge=math.sqrt(2)).min_angle_deg, 20.7048, abs_tol=1e-3)
    assert math.isclose(Bounds(radius_edge=1.0).min_angle_deg, 30.0)
    assert Bounds(radius_edge=None).min_angle_deg is None


# --- surfaces ---------------------------------------------------------------------------


def _area2(tris, pts):
    tot = Fraction(0)
    for a, b, c in tris:
        (ax, ay), (bx, by), (cx, cy) = pts[a], pts[b], pts[c]
        tot += (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return tot


def test_ear_clip_l_shape_exact_area_and_orientation():
    xy = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    pts = {i: (Fraction(x), Fraction(y)) for i, (x, y) in enumerate(xy)}
    for loop in (list(range(6)), list(range(6))[::-1]):
        tris = ear_clip(loop, pts)
        assert len(tris) == 4
        assert _area2(tris, pts) == 6  # twice the area 3, every triangle counterclockwise


def test_ear_clip_rejects_zero_area():
    pts = {
        0: (Fraction(0), Fraction(0)),
        1: (Fraction(1), Fraction(0)),
        2: (Fraction(2), Fraction(0)),
    }
    with pytest.raises(ValueError, match="vertex 0"):
        ear_clip([0, 1, 2], pts)


def _signed_volume(V, F):
    return sum(float(np.dot(V[a], np.cross(V[b], V[c]))) for a, b, c in F) / 6.0


def test_plc_surface_cube_is_closed_and_outward():
    V, F = plc_surface(cube(), oriented=True)
    assert len(F) == 12
    assert math.isclose(_signed_volume(V, F), 1.0)
    # every edge shared by exactly two triangles, in opposite directions
    directed = {(int(t[k]), int(t[(k + 1) % 3])) for t in F for k in range(3)}
    assert len(directed) == 36
    assert all((b, a) in directed for a, b in directed)


def test_orient_outward_repairs_flipped_triangle():
    V, F = plc_surface(cube(), oriented=True)
    G = F.copy()
    G[3] = G[3][[0, 2, 1]]
    assert not math.isclose(_signed_volume(V, G), 1.0)
    H = orient_outward(V, G)
    assert math.isclose(_signed_volume(V, H), 1.0)


def test_orient_outward_rejects_nonmanifold_edge():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, -1, 0]], float)
    F = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4]])
    with pytest.raises(ValueError, match="3 triangles"):
        orient_outward(V, F)


@pytest.mark.skipif(not _has("triangle"), reason="triangle not installed (facets with holes)")
def test_plc_surface_annulus_facets_cover_exact_area():
    V, F = plc_surface(slab_annulus(), oriented=True)
    vol = _signed_volume(V, F)
    assert math.isclose(vol, (1.0 - 0.25) * 0.25)


def test_boundary_triangles_of_two_tets():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, -1]], float)
    m = Mesh(V, np.array([[0, 1, 2, 3], [0, 2, 1, 4]]), dim=3)
    assert len(boundary_triangles(m)) == 6


# --- adapters on tiny inputs (skipped when the tool is missing) ---------------------------


def _mesh_or_skip(name, plc, bounds):
    eng = get_engine(name)
    ok, why = eng.available()
    if not ok:
        pytest.skip(why)
    run = run_isolated(eng, plc, bounds, 60)
    assert run.status == "ok", run.message
    m = run.mesh
    assert m.engine == name and m.info["time_s"] >= 0 and m.info["switches"]
    assert len(m.cells) > 0
    assert m.cells.min() >= 0 and m.cells.max() < len(m.vertices)
    return m


def _signed_measure(m):
    p = m.vertices[m.cells]
    if m.dim == 2:
        u, v = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    return np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))


@pytest.mark.parametrize("name", ["triangle", "cgal-mesh2", "cgal-conform2", "incremesh"])
def test_2d_adapter_meshes_square_hole(name):
    m = _mesh_or_skip(name, square_hole(), Bounds(radius_edge=math.sqrt(2), max_size=0.01))
    s = _signed_measure(m)
    assert np.all(s > 0), "triangles must come back counterclockwise"
    assert math.isclose(float(s.sum()) / 2, 0.75, rel_tol=1e-9)  # the hole is carved out


@pytest.mark.parametrize("name", ["tetgen", "cgal-mesh3"])
def test_3d_adapter_meshes_l_prism(name):
    m = _mesh_or_skip(name, l_prism(), Bounds(radius_edge=2.0, max_size=0.01))
    s = _signed_measure(m)
    assert np.all(s > 0), "tets must come back positively oriented"
    vol = float(s.sum()) / 6
    if name == "tetgen":  # conforming: exactly the domain's volume (up to rounding)
        assert math.isclose(vol, 0.375, rel_tol=1e-9)
    else:  # approximating: close, not equal
        assert abs(vol - 0.375) < 0.05


@pytest.mark.skipif(
    not (_has("pymeshlab") and _has("meshpy")), reason="pymeshlab or meshpy missing"
)
def test_hausdorff_zero_for_conforming_and_positive_when_moved():
    from harness.compare.surface import hausdorff

    plc = cube()
    m = get_engine("tetgen").mesh(plc, Bounds(radius_edge=2.0, max_size=0.02), 30)
    h = hausdorff(m, plc)
    assert h["relative"] < 1e-6
    moved = Mesh(m.vertices * 1.05, m.cells, dim=3)
    h2 = hausdorff(moved, plc)
    assert h2["max"] > 0.04


def test_ours_2d_adapter_rebuilds_exact_segment_points(monkeypatch):
    """The adapter turns (a, b, s) into the exact point a + s (b - a), and keeps 'unrefined'."""
    import types

    from harness.compare.ours import Ours2DEngine
    from harness.plc import PLC

    third = 1.0 / 3.0  # not dyadic-exact as a coordinate of the rounded point
    plc = PLC(dim=2, vertices=[(0, 0), (3, 1), (0, 1)], segments=[(0, 1), (1, 2), (2, 0)])
    res = {
        "vertices": np.array([[0, 0], [3, 1], [0, 1], [3 * third, third]]),
        "triangles": np.array([[0, 3, 2], [3, 1, 2]]),
        "vertex_segment": np.array([-1, -1, -1, 0]),
        "vertex_segment_ab": np.array([[-1, -1], [-1, -1], [-1, -1], [0, 1]]),
        "vertex_segment_s": np.array([0, 0, 0, third]),
        "subsegments": np.array([[0, 3], [3, 1], [1, 2], [2, 0]]),
        "subsegment_ids": np.array([0, 0, 1, 2]),
        "unrefined": np.array([1]),
        "unrefined_reason": np.array([1]),
        "complete": True,
        "stop_reason": "complete",
        "stats": {"segment_vertices": 1},
    }
    fake = types.SimpleNamespace(
        mesh2d=lambda *a, **k: res, UNREFINED_REASONS={1: "small_input_angle"}, __version__="t"
    )
    monkeypatch.setitem(sys.modules, "incremesh", fake)
    m = Ours2DEngine().mesh(plc, Bounds(radius_edge=math.sqrt(2)), 10)
    s = Fraction(third)
    assert m.exact_vertices[3] == (3 * s, s)  # exactly on the segment from (0,0) to (3,1)
    assert m.exact_vertices[1] == (Fraction(3), Fraction(1))
    assert m.edge_markers.tolist() == [0, 0, 1, 2]
    assert m.info["unrefined"] == [1] and m.info["unrefined_reason"] == ["small_input_angle"]
    assert m.info["complete"] is True and m.info["stats"]["segment_vertices"] == 1


def test_ours_small_angle_triangles_are_excused_not_failed() -> None:
    # Regression (harness run): the adapter reported excused triangles under a key the quality
    # check does not read, so small-angle inputs failed quality although the mesher's promise
    # excuses them. A 5-degree wedge: its apex triangle is kept and must be excused.
    pytest.importorskip("incremesh")
    from harness.checks import run_all
    from harness.compare.ours import Ours2DEngine
    from harness.plc import PLC

    t = math.radians(5.0)
    V = np.array([[0.0, 0.0], [1.0, 0.0], [math.cos(t), math.sin(t)]])
    plc = PLC(dim=2, vertices=V, segments=[[0, 1], [1, 2], [2, 0]])
    mesh = Ours2DEngine().mesh(plc, Bounds(radius_edge=math.sqrt(2.0)), 20.0)
    assert mesh.info["small_angle_cells"], mesh.info
    quality = next(r for r in run_all(mesh, plc, bounds=Bounds(radius_edge=math.sqrt(2.0))) if r.name == "quality")
    assert quality.passed, quality.message
