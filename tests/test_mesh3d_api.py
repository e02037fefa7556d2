"""The 3D mesher's interface: binding, result dataclass, input forms, option checking, named
errors, writers and the harness adapter's plumbing (incremesh.mesh3d, incremesh.io3d,
harness.compare.ours.Ours3DEngine).

These tests do not depend on what the engine computes (they hold for any engine behind
src_cpp/mesh3d/mesh3d.hpp); the properties of the meshes are tested in test_mesh3d_*.py.
"""

from __future__ import annotations

import dataclasses
import gc
import inspect
import math
import sys
import threading
import types
from fractions import Fraction
from pathlib import Path

import incremesh
import numpy as np
import pytest
from incremesh import _core
from incremesh.plc import (
    BadIndexError,
    DegenerateFacetError,
    DuplicateVertexError,
    NonFiniteError,
    NonPlanarFacetError,
    OutOfRangeError,
    PLCError,
    ZeroLengthEdgeError,
)

from harness.compare.base import Bounds
from harness.compare.ours import Ours3DEngine
from harness.generators.families3d import annulus_slab, cube_minus_pyramid, unit_cube
from harness.plc import PLC, Facet, Region

# The output fields of Mesh3DResult, plus edge_segment (which input
# segment each input edge is), in the dataclass's order.
FIELDS = [
    "vertices",
    "tetrahedra",
    "tet_region",
    "tet_attribute",
    "vertex_kind",
    "vertex_segment",
    "vertex_segment_ab",
    "vertex_segment_s",
    "vertex_face",
    "vertex_face_frame",
    "vertex_face_uv",
    "triangles",
    "triangle_facet",
    "triangle_marker",
    "facet_triangles",
    "facet_triangle_facet",
    "edges",
    "edge_segment",
    "subsegments",
    "subsegment_edge",
    "complete",
    "stop_reason",
    "unrefined",
    "unrefined_reason",
    "exterior_facets",
    "stats",
    "hypotheses",
]
INT_FIELDS = {
    "tetrahedra": 4,
    "tet_region": 0,
    "vertex_segment": 0,
    "vertex_segment_ab": 2,
    "vertex_face": 0,
    "vertex_face_frame": 3,
    "triangles": 3,
    "triangle_facet": 0,
    "triangle_marker": 0,
    "facet_triangles": 3,
    "facet_triangle_facet": 0,
    "exterior_facets": 0,
    "edges": 2,
    "edge_segment": 0,
    "subsegments": 2,
    "subsegment_edge": 0,
    "unrefined": 0,
}
FLOAT_FIELDS = {"vertices": 3, "tet_attribute": 0, "vertex_segment_s": 0, "vertex_face_uv": 2}


def cube_arrays() -> tuple[np.ndarray, list[list[int]]]:
    p = unit_cube()
    return p.vertices, [[int(v) for v in f.polygons[0]] for f in p.facets]


# --------------------------------------------------------------------------- result and binding


@pytest.mark.sanitizer_subset
def test_result_fields_dtypes_and_shapes() -> None:
    assert [f.name for f in dataclasses.fields(incremesh.Mesh3DResult)] == FIELDS
    r = incremesh.mesh3d(cube_minus_pyramid())
    n, m = len(r.vertices), len(r.tetrahedra)
    for name, cols in INT_FIELDS.items():
        a = getattr(r, name)
        assert a.dtype == np.int64, name
        assert a.ndim == (2 if cols else 1) and (not cols or a.shape[1] == cols), (name, a.shape)
    for name, cols in FLOAT_FIELDS.items():
        a = getattr(r, name)
        assert a.dtype == np.float64 and a.ndim == (2 if cols else 1), name
    assert r.vertex_kind.dtype == np.int8 and r.unrefined_reason.dtype == np.int8
    per_vertex = [
        "vertex_kind",
        "vertex_segment",
        "vertex_segment_ab",
        "vertex_segment_s",
        "vertex_face",
        "vertex_face_frame",
        "vertex_face_uv",
    ]
    assert all(len(getattr(r, k)) == n for k in per_vertex)
    assert len(r.tet_region) == len(r.tet_attribute) == m
    assert len(r.triangles) == len(r.triangle_facet) == len(r.triangle_marker)
    assert len(r.facet_triangles) == len(r.facet_triangle_facet)
    assert len(r.subsegments) == len(r.subsegment_edge) and len(r.edges) == len(r.edge_segment)
    assert len(r.unrefined) == len(r.unrefined_reason) and len(r.exterior_facets) == 0
    assert isinstance(r.complete, bool) and isinstance(r.stop_reason, str) and r.stop_reason
    assert isinstance(r.stats, dict) and "seconds" in r.stats and "self_check" in r.stats
    # input vertices keep their ids and exact coordinates, as the documented provenance says
    plc = cube_minus_pyramid()
    k = plc.n_vertices
    assert np.array_equal(r.vertices[:k], plc.vertices) and np.all(r.vertex_kind[:k] == 0)
    # the input edges: every facet polygon edge once, sorted (a < b)
    assert sorted(map(tuple, r.edges.tolist())) == sorted(map(tuple, plc.all_edges().tolist()))


def test_a_facet_outside_the_domain_is_listed_and_not_meshed() -> None:
    # A cube with a flap hinged on one edge (corpus/regressions/dangling_flap_*.poly): pointing
    # outwards it has the exterior on both sides, is carved away with it and is listed in
    # exterior_facets, with no triangle, no face mesh and no piece of its free edges reported;
    # pointing inwards it is an internal facet and is meshed on both sides.
    def flap(apex: list) -> PLC:
        p = unit_cube()
        return PLC(dim=3, vertices=np.vstack([p.vertices, [apex]]),
                   facets=p.facets + [Facet([np.array([0, 1, 8])])])

    for apex, outside in (([-0.75, 0.5, -0.75], True), ([0.25, 0.5, 0.5], False)):
        plc = flap(apex)
        assert np.array_equal(plc.vertices[[0, 1]], [[0, 0, 0], [0, 1, 0]])  # the hinge
        r = incremesh.mesh3d(plc, max_radius_edge=2.0)
        assert r.complete
        assert r.exterior_facets.tolist() == ([6] if outside else [])
        assert (6 in r.triangle_facet) != outside and (6 in r.facet_triangle_facet) != outside
        free = [k for k, (a, b) in enumerate(r.edges.tolist()) if 8 in (a, b)]
        assert len(free) == 2
        assert bool(np.isin(r.subsegment_edge, free).any()) != outside
        assert len(r.tetrahedra) > 0


def test_result_arrays_keep_their_storage_alive() -> None:
    """The mesher hands its large arrays over without a copy (the tetrahedra stay where the 3D
    kernel kept its slots, src_cpp/mesh3d/mesh3d.hpp): each array, and a view of one, keeps its
    storage alive alone, after the result is gone and another run has reused the memory, and is
    an ordinary C-contiguous, writable array."""
    r = incremesh.mesh3d(cube_minus_pyramid(), max_volume=1 / 512)
    names = [k for k, v in vars(r).items() if isinstance(v, np.ndarray)]
    assert "tetrahedra" in names and "tet_region" in names and "vertices" in names
    copies = {k: getattr(r, k).copy() for k in names}
    kept = {k: getattr(r, k) for k in names}
    tail = r.tetrahedra[-7:]
    tail_copy = tail.copy()
    del r
    kept_tets = kept.pop("tetrahedra")
    gc.collect()
    other = incremesh.mesh3d(unit_cube(), max_volume=1 / 512)
    assert len(other.tetrahedra) > 0
    for k, a in kept.items():
        assert a.flags.c_contiguous and a.flags.writeable, k
        assert np.array_equal(a, copies[k]) and a.dtype == copies[k].dtype, k
    del kept_tets
    gc.collect()
    incremesh.mesh3d(unit_cube(), max_volume=1 / 512)
    assert np.array_equal(tail, tail_copy)
    tail[0, 0] = tail[0, 1]  # writable
    assert tail[0, 0] == tail_copy[0, 1]


def test_binding_returns_every_field_but_the_python_ones() -> None:
    V, F = cube_arrays()
    pv = np.concatenate([np.asarray(f) for f in F])
    d = _core.mesh3d_raw(
        V,
        np.zeros((0, 2), np.int64),
        pv,
        np.arange(0, 25, 4),
        np.arange(7),
        np.zeros((0, 3)),
        np.zeros(7, np.int64),
        np.zeros(6, np.int64),
        np.zeros((0, 3)),
        np.zeros((0, 5)),
        max_radius_edge=2.0,
        max_facet_radius_edge=1.5,
        max_volume=-1.0,
        max_steiner=100,
        time_limit=-1.0,
        small_angle=60.0,
        self_check=False,
        verbose=0,
    )
    assert d["status"] == "ok"
    # "angles", "feature_a", "feature_b": the raw Theorem 5.2 classification the wrapper turns
    # into ``hypotheses``
    assert set(d) == set(FIELDS) - {"hypotheses"} | {"status", "message", "element", "other",
                                                      "angles", "feature_a", "feature_b"}


def test_binding_rejects_malformed_arrays() -> None:
    V, _ = cube_arrays()
    z = np.zeros((0, 3))
    args = {
        "max_radius_edge": 2.0,
        "max_facet_radius_edge": 1.5,
        "max_volume": -1.0,
        "max_steiner": 1,
        "time_limit": -1.0,
        "small_angle": 60.0,
        "self_check": False,
        "verbose": 0,
    }
    with pytest.raises(ValueError, match="poly_ptr"):  # offsets past the end of poly_vertices
        _core.mesh3d_raw(
            V,
            np.zeros((0, 2), np.int64),
            np.arange(3),
            np.array([0, 4]),
            np.array([0, 1]),
            z,
            np.zeros(2, np.int64),
            np.zeros(1, np.int64),
            z,
            np.zeros((0, 5)),
            **args,
        )
    with pytest.raises(ValueError, match="vertices"):
        _core.mesh3d_raw(
            V[:, :2],
            np.zeros((0, 2), np.int64),
            np.arange(3),
            np.array([0, 3]),
            np.array([0, 1]),
            z,
            np.zeros(2, np.int64),
            np.zeros(1, np.int64),
            z,
            np.zeros((0, 5)),
            **args,
        )


def test_defaults_are_the_engines() -> None:
    sig = inspect.signature(incremesh.mesh3d)
    d = _core.mesh3d_defaults()
    assert sig.parameters["max_radius_edge"].default == d["max_radius_edge"] == 2.0
    assert sig.parameters["max_facet_radius_edge"].default == d["max_facet_radius_edge"]
    assert d["max_facet_radius_edge"] >= math.sqrt(2)
    assert sig.parameters["small_angle"].default == d["small_angle"]
    keyword_only = [p for p in sig.parameters.values() if p.kind is p.KEYWORD_ONLY]
    assert {p.name for p in keyword_only} >= {
        "segments",
        "holes",
        "regions",
        "facet_markers",
        "max_radius_edge",
        "max_facet_radius_edge",
        "max_volume",
        "max_steiner",
        "time_limit",
        "small_angle",
        "self_check",
        "verbose",
        "threads",
    }
    assert sig.parameters["threads"].default == d["threads"] == 1
    doc = incremesh.mesh3d.__doc__ or ""
    for switch in ("``-q``", "``-a<volume>``", "``-A``", "``-S<n>``", "``-C``", "``-V``"):
        assert switch in doc, switch


# --------------------------------------------------------------------------- input forms


def _rich_plc() -> PLC:
    """The square-annulus slab plus a free segment, an edge and an isolated vertex inside the
    bottom facet, facet markers, a facet hole point, a volume hole and two regions: every part
    of TetGen's PLC."""
    p = annulus_slab()
    v = np.vstack(
        [
            p.vertices,
            [
                [0.25, 0.25, 0.0],
                [0.75, 0.5, 0.0],
                [0.5, 0.25, 0.0],
                [0.1, 0.1, 0.1],
                [0.2, 0.1, 0.1],
            ],
        ]
    )
    n = p.n_vertices
    facets = [
        Facet([np.asarray(q) for q in f.polygons], f.holes, marker=10 + i)
        for i, f in enumerate(p.facets)
    ]
    facets[0].polygons += [np.array([n, n + 1]), np.array([n + 2])]
    return PLC(
        dim=3,
        vertices=v,
        segments=[[n + 3, n + 4]],
        facets=facets,
        # (the slab is one closed part: a hole seed inside it would empty the domain, which
        # raises EmptyDomain; this one lies outside and must travel without effect)
        holes=[[0.5, 0.5, 0.5]],
        regions=[
            Region(np.array([0.5, 0.5, 0.1]), 3.0, 0.01),
            Region(np.array([0.1, 0.5, 0.1]), 4.0),
        ],
    )


def _same(a: incremesh.Mesh3DResult, b: incremesh.Mesh3DResult) -> None:
    for f in FIELDS:
        x, y = getattr(a, f), getattr(b, f)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes(), f
        elif f == "stats":
            assert set(x) == set(y)
        else:
            assert x == y, f


def test_plc_object_and_arrays_are_the_same_input() -> None:
    p = _rich_plc()
    a = incremesh.mesh3d(p, max_volume=0.05)
    b = incremesh.mesh3d(
        p.vertices,
        [[q.tolist() for q in f.polygons] for f in p.facets],
        segments=p.segments,
        holes=p.holes,
        regions=[[*r.point, r.attribute, r.max_size] for r in p.regions],
        facet_markers=[f.marker for f in p.facets],
        facet_holes=[f.holes for f in p.facets],
        max_volume=0.05,
    )
    _same(a, b)
    assert len(a.tetrahedra) > 0
    # the free segment and the edge inside facet 0 are input edges, the segment marked as such
    e = {tuple(x): s for x, s in zip(a.edges.tolist(), a.edge_segment.tolist())}
    n = annulus_slab().n_vertices
    assert e[(n + 3, n + 4)] == 0 and e[(n, n + 1)] == -1


def test_facet_forms_agree() -> None:
    V, F = cube_arrays()
    ref = incremesh.mesh3d(V, [[f] for f in F])
    _same(ref, incremesh.mesh3d(V, F))  # each facet a single flat polygon
    _same(ref, incremesh.mesh3d(V, np.asarray(F)))  # an (f, k) array of single-polygon facets
    _same(ref, incremesh.mesh3d(V, [Facet([np.asarray(f)]) for f in F]))
    _same(ref, incremesh.mesh3d(unit_cube()))


# --------------------------------------------------------------------------- named errors

C, Fc = cube_arrays()


def _with(v: np.ndarray | None = None, **kw: object) -> dict:
    return {"vertices": C.copy() if v is None else v, "facets": Fc, **kw}


def _nudged() -> np.ndarray:
    v = C.copy()
    v[6, 0] = np.nextafter(1.0, 2.0)  # corner (1, 1, 1) off the plane x = 1
    return v


def _at(x: float, y: float, z: float) -> int:
    return int(np.nonzero((C == (x, y, z)).all(axis=1))[0][0])


def _dup() -> np.ndarray:
    return np.vstack([C, C[3:4]])


BAD = [
    (
        "nan vertex",
        _with(np.where(np.arange(24).reshape(8, 3) == 7, np.nan, C)),
        NonFiniteError,
        "vertex 2",
    ),
    (
        "huge vertex",
        _with(np.where(np.arange(24).reshape(8, 3) == 4, 2.0**101, C)),
        OutOfRangeError,
        "vertex 1",
    ),
    ("segment index", _with(segments=[[0, 9]]), BadIndexError, "segment 0"),
    ("facet index", {"vertices": C, "facets": Fc[:5] + [[3, 0, 4, 12]]}, BadIndexError, "facet 5"),
    (
        "index beyond 32 bits",
        {"vertices": C, "facets": Fc[:2] + [[0, 1, 2**40]]},
        BadIndexError,
        "facet 2",
    ),
    ("duplicate vertex", {"vertices": _dup(), "facets": Fc}, DuplicateVertexError, "8"),
    ("zero-length segment", _with(segments=[[2, 2]]), ZeroLengthEdgeError, "segment 0"),
    (
        "collinear facet",
        {
            "vertices": np.vstack([C, [[0.5, 0, 0]]]),
            "facets": Fc + [[_at(0, 0, 0), 8, _at(1, 0, 0)]],
        },
        DegenerateFacetError,
        "facet 6",
    ),
    ("non-planar facet", {"vertices": _nudged(), "facets": Fc}, NonPlanarFacetError, "facet"),
    (
        "nan volume hole",
        _with(holes=[[0.5, 0.5, 0.5], [0.5, np.nan, 0.5]]),
        NonFiniteError,
        "volume hole 1",
    ),
    ("nan region point", _with(regions=[[0.5, 0.5, np.nan, 1.0]]), NonFiniteError, "region 0"),
    ("huge region point", _with(regions=[[0.5, 0.5, 2.0**120, 1.0]]), OutOfRangeError, "region 0"),
    (
        "nan region attribute",
        _with(regions=[[0.5, 0.5, 0.5, np.inf, 1.0]]),
        NonFiniteError,
        "region 0 attribute",
    ),
    (
        "nan facet hole",
        _with(facet_holes=[[]] * 5 + [[[0.0, np.nan, 0.5]]]),
        NonFiniteError,
        "facet 5 hole 0",
    ),
]


@pytest.mark.sanitizer_subset
@pytest.mark.parametrize("kw,err,names", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input_raises_its_named_error(kw: dict, err: type, names: str) -> None:
    kw = dict(kw)
    with pytest.raises(err) as info:
        incremesh.mesh3d(kw.pop("vertices"), kw.pop("facets"), **kw)
    assert type(info.value) is err and isinstance(info.value, PLCError)
    assert isinstance(info.value, ValueError)
    msg = str(info.value)
    assert msg.startswith("mesh3d: ") and names in msg, msg


def test_named_error_through_a_plc_object() -> None:
    p = unit_cube()
    p.regions = [Region(np.array([0.5, np.nan, 0.5]), 1.0)]
    with pytest.raises(NonFiniteError, match="region 0"):
        incremesh.mesh3d(p)


BAD_OPTIONS = [
    ("max_radius_edge", 0.5),
    ("max_radius_edge", float("nan")),
    ("max_radius_edge", "2"),
    ("max_radius_edge", True),
    ("max_facet_radius_edge", 0.9),
    ("max_volume", 0.0),
    ("max_volume", -1e-3),
    ("max_volume", float("inf")),
    ("max_steiner", -1),
    ("max_steiner", 1.5),
    ("max_steiner", True),
    ("time_limit", 0.0),
    ("time_limit", float("nan")),
    ("small_angle", -1.0),
    ("small_angle", 91.0),
    ("small_angle", None),
    ("verbose", -1),
    ("verbose", "yes"),
    ("threads", 0),
    ("threads", -2),
    ("threads", 1.5),
    ("threads", True),
    ("threads", None),
]


@pytest.mark.parametrize("name,value", BAD_OPTIONS, ids=[f"{n}={v!r}" for n, v in BAD_OPTIONS])
def test_bad_option_is_a_value_error_naming_it(name: str, value: object) -> None:
    with pytest.raises(ValueError, match=name) as info:
        incremesh.mesh3d(C, Fc, **{name: value})
    assert not isinstance(info.value, PLCError)


def test_options_are_keyword_only() -> None:
    with pytest.raises(TypeError):
        incremesh.mesh3d(C, Fc, None, None)  # type: ignore[misc]


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: incremesh.mesh3d(C[:, :2], Fc), r"\(n, 3\)"),
        (
            lambda: incremesh.mesh3d(
                PLC(dim=2, vertices=[[0, 0], [1, 0], [0, 1]], segments=[[0, 1]])
            ),
            "mesh2d",
        ),
        (lambda: incremesh.mesh3d(unit_cube(), holes=[[0.5, 0.5, 0.5]]), "holes"),
        (lambda: incremesh.mesh3d(C, Fc, facet_markers=[1, 2]), "facet_markers"),
        (lambda: incremesh.mesh3d(C, [[0.0, 1.0, 2.0]]), "facet 0"),
        (lambda: incremesh.mesh3d(C, Fc, segments=[[0.0, 1.0]]), "segments"),
        (lambda: incremesh.mesh3d(C, Fc, regions=[[0.5, 0.5]]), "region 0"),
        (lambda: incremesh.mesh3d(C, Fc, facet_markers=[0.5] * 6), "facet 0 marker"),
    ],
    ids=[
        "2d vertices",
        "2d plc",
        "plc and arrays",
        "markers",
        "float polygon",
        "float segment",
        "short region",
        "float marker",
    ],
)
def test_malformed_input_is_a_value_error(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()


# --------------------------------------------------------------------------- GIL


def test_gil_is_released_while_meshing() -> None:
    rng = np.random.default_rng(7)
    pts = rng.integers(1, 2**20, size=(60_000, 3)) / 2.0**20  # free vertices inside the cube
    v = np.unique(np.vstack([C, pts]), axis=0)
    order = [int(np.nonzero((v == c).all(1))[0][0]) for c in C]
    facets = [[order[i] for i in f] for f in Fc]
    ticks: list[int] = []
    stop = threading.Event()

    def ticker() -> None:
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.002)

    th = threading.Thread(target=ticker)
    th.start()
    r = incremesh.mesh3d(v, facets, time_limit=0.5)
    stop.set()
    th.join()
    assert len(r.vertices) >= len(v)
    assert len(ticks) >= 5, len(ticks)  # the other thread ran while the engine worked


# --------------------------------------------------------------------------- writers


def _synthetic() -> incremesh.Mesh3DResult:
    """A hand-made result (two tets of the unit cube's corner, two boundary triangles, regions),
    independent of the engine, for the writers."""
    third = 1.0 / 3.0
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [third, third, 1 - 2 * third]])
    t = np.array([[0, 1, 2, 3], [1, 2, 3, 4]])
    z = np.zeros(5, np.int64)
    return incremesh.Mesh3DResult(
        vertices=v,
        tetrahedra=t,
        tet_region=np.array([1, 2]),
        tet_attribute=np.array([0.5, 1e-300]),
        vertex_kind=np.array([0, 0, 0, 0, 2], np.int8),
        vertex_segment=z - 1,
        vertex_segment_ab=np.full((5, 2), -1),
        vertex_segment_s=np.zeros(5),
        vertex_face=z - 1,
        vertex_face_frame=np.full((5, 3), -1),
        vertex_face_uv=np.zeros((5, 2)),
        triangles=np.array([[0, 2, 1], [1, 2, 4]]),
        triangle_facet=np.array([0, 3]),
        triangle_marker=np.array([7, -2]),
        facet_triangles=np.zeros((0, 3), np.int64),
        facet_triangle_facet=np.zeros(0, np.int64),
        edges=np.zeros((0, 2), np.int64),
        edge_segment=np.zeros(0, np.int64),
        subsegments=np.zeros((0, 2), np.int64),
        subsegment_edge=np.zeros(0, np.int64),
        complete=True,
        stop_reason="complete",
        unrefined=np.zeros(0, np.int64),
        unrefined_reason=np.zeros(0, np.int8),
    )


@pytest.mark.parametrize("base", [0, 1])
def test_tetgen_files_read_back_with_harness_io(tmp_path: Path, base: int) -> None:
    from harness.io import read
    from harness.io.tetgen import read_tetgen_mesh

    r = _synthetic()
    paths = r.write(tmp_path / "out", index_base=base)
    assert sorted(p.name for p in paths) == ["out.ele", "out.face", "out.node", "out.vtu"]
    m = read_tetgen_mesh(tmp_path / "out")
    assert m.vertices.tobytes() == r.vertices.tobytes()  # bit for bit
    assert np.array_equal(m.cells, r.tetrahedra)
    assert np.array_equal(m.faces, r.triangles) and np.array_equal(
        m.face_markers, r.triangle_marker
    )
    assert m.cell_attributes.tobytes() == r.tet_attribute.tobytes()
    assert read(tmp_path / "out.node").vertices.tobytes() == r.vertices.tobytes()
    first = (tmp_path / "out.ele").read_text().splitlines()[1].split()
    assert int(first[0]) == base and [int(x) for x in first[1:5]] == [
        x + base for x in r.tetrahedra[0]
    ]


def test_vtu_reads_back(tmp_path: Path) -> None:
    import meshio

    from harness.check_cmd import read_mesh

    r = _synthetic()
    (p,) = r.write(tmp_path / "m", formats=["vtu"])
    m = read_mesh(str(p), 3)
    assert m.vertices.tobytes() == r.vertices.tobytes()
    assert np.array_equal(m.cells, r.tetrahedra) and np.array_equal(m.faces, r.triangles)
    mm = meshio.read(p)
    assert np.array_equal(np.concatenate(mm.cell_data["region"]), [1, 2, -1, -1])
    assert np.array_equal(np.concatenate(mm.cell_data["facet"]), [-1, -1, 0, 3])
    assert np.array_equal(mm.point_data["vertex_kind"], r.vertex_kind)


def test_ele_without_regions_has_no_attribute_column(tmp_path: Path) -> None:
    from harness.io.tetgen import read_tetgen_mesh

    r = dataclasses.replace(_synthetic(), tet_region=np.zeros(2, np.int64))
    r.write(tmp_path / "x", formats=["node", "ele"])
    assert (tmp_path / "x.ele").read_text().splitlines()[0] == "2 4 0"
    assert not (tmp_path / "x.face").exists()
    m = read_tetgen_mesh(tmp_path / "x")
    assert m.cell_attributes is None and m.faces is None


def test_writer_errors(tmp_path: Path) -> None:
    r = _synthetic()
    with pytest.raises(ValueError, match="unknown format"):
        r.write(tmp_path / "x", formats=["stl"])
    with pytest.raises(FileNotFoundError):
        r.write(tmp_path / "missing" / "x")
    assert list(tmp_path.iterdir()) == []  # nothing half-written


def test_tetgen_mesh_reader_rejects_a_bad_index(tmp_path: Path) -> None:
    from harness.errors import ParseError
    from harness.io.tetgen import read_tetgen_mesh

    _synthetic().write(tmp_path / "x", formats=["node", "ele"])
    ele = tmp_path / "x.ele"
    ele.write_text(ele.read_text().replace("1 1 2 3 4", "1 1 2 3 9"))
    with pytest.raises(ParseError, match="x.ele"):
        read_tetgen_mesh(tmp_path / "x")


# --------------------------------------------------------------------------- harness adapter


def _fake_tetrahedron_result() -> dict:
    """The corner tetrahedron split at a facet point of its slanted facet x + y + z = 1 (u = v =
    the double nearest 1/3 on the frame (1,0,0), (0,1,0), (0,0,1)) and at a segment point of its
    edge (1,0,0)-(0,1,0) (s = the same double); a correct mesh only on the exact positions."""
    third = 1.0 / 3.0
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [third] * 3, [1 - third, third, 0]])
    # facet point 4 on facet 3 (frame 1, 2, 3): 1 + u (2 - 1) + v (3 - 1) with u = v = 1/3
    tets = np.array([[0, 1, 5, 4], [0, 5, 2, 4], [0, 1, 4, 3], [0, 4, 2, 3]])  # cones from 0
    vol = [np.linalg.det(np.array([v[b] - v[a], v[c] - v[a], v[d] - v[a]])) for a, b, c, d in tets]
    tets = np.array([t if s > 0 else t[[1, 0, 2, 3]] for t, s in zip(tets, vol)])
    return {
        "vertices": v,
        "tetrahedra": tets,
        "tet_region": np.zeros(4, np.int64),
        "tet_attribute": np.zeros(4),
        "vertex_kind": np.array([0, 0, 0, 0, 2, 1], np.int8),
        "vertex_segment": np.array([-1, -1, -1, -1, -1, 4]),
        "vertex_segment_ab": np.array([[-1, -1]] * 5 + [[1, 2]]),
        "vertex_segment_s": np.array([0, 0, 0, 0, 0, third]),
        "vertex_face": np.array([-1, -1, -1, -1, 3, -1]),
        "vertex_face_frame": np.array([[-1, -1, -1]] * 4 + [[1, 2, 3]] + [[-1, -1, -1]]),
        "vertex_face_uv": np.array([[0, 0]] * 4 + [[third, third]] + [[0, 0]]),
        "triangles": np.array([[1, 5, 4], [5, 2, 4], [1, 4, 3], [4, 2, 3]]),
        "triangle_facet": np.array([3, 3, 3, 3]),
        "triangle_marker": np.array([9, 9, 9, 9]),
        "facet_triangles": np.array([[1, 5, 4], [5, 2, 4], [1, 4, 3], [4, 2, 3]]),
        "facet_triangle_facet": np.array([3, 3, 3, 3]),
        # the library's own order of input edges: its edge 4 is (2, 1), plc.all_edges()'s 3
        "edges": np.array([[0, 1], [1, 3], [0, 2], [2, 3], [2, 1], [0, 3]], np.int64),
        "edge_segment": np.zeros(0, np.int64),
        "subsegments": np.array([[1, 5], [5, 2]]),
        "subsegment_edge": np.array([4, 4]),
        "unrefined": np.array([2, 3]),
        "unrefined_reason": np.array([1, 3], np.int8),
        "complete": True,
        "stop_reason": "complete",
        "stats": {"face_vertices": 1},
        "hypotheses": {"satisfied": False},
    }


def _fake_incremesh(monkeypatch: pytest.MonkeyPatch, res: dict, calls: list) -> None:
    def mesh3d(plc, **kw):
        calls.append((plc, kw))
        return res

    monkeypatch.setitem(
        sys.modules, "incremesh", types.SimpleNamespace(mesh3d=mesh3d, __version__="t")
    )


def test_adapter_rebuilds_exact_positions_and_reports_everything(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from harness.checks import check_agreement, check_conformity, check_validity

    plc = PLC(
        dim=3,
        vertices=[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
        facets=[Facet([np.array(f)]) for f in ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3))],
    )
    plc.facets[3].marker = 9
    calls: list = []
    _fake_incremesh(monkeypatch, _fake_tetrahedron_result(), calls)
    m = Ours3DEngine().mesh(plc, Bounds(radius_edge=None, max_size=0.125), 10)
    ((got_plc, kw),) = calls
    assert got_plc is plc  # holes, regions, facet holes and markers travel with the PLC
    assert kw["max_radius_edge"] is None and kw["max_volume"] == 0.125 and kw["time_limit"] == 6.0
    u = Fraction(1.0 / 3.0)  # the doubles u = v = s, exactly
    assert m.exact_vertices[4] == (1 - 2 * u, u, u) and sum(m.exact_vertices[4]) == 1
    assert sum(Fraction(float(x)) for x in m.vertices[4]) != 1  # its rounding is off the plane
    assert m.exact_vertices[5] == (1 - u, u, Fraction(0))  # vertex 1 + s (vertex 2 - vertex 1)
    assert m.exact_vertices[0] == (0, 0, 0)
    assert m.faces.tolist() == [[1, 5, 4], [5, 2, 4], [1, 4, 3], [4, 2, 3]]
    assert m.face_markers.tolist() == [3, 3, 3, 3] and m.edge_markers.tolist() == [3, 3]
    assert sorted(m.facet_triangulations) == [0, 1, 2, 3]
    assert len(m.facet_triangulations[3]) == 4 and len(m.facet_triangulations[0]) == 0
    assert (
        m.info["facet_triangles"].shape == (4, 3)
        and m.info["facet_triangle_facet"].tolist() == [3] * 4
    )
    assert m.info["unrefined"] == [2, 3] and m.info["unrefined_reason"] == [
        "small_input_angle",
        "budget",
    ]
    assert m.info["small_angle_cells"] == [2]  # excused by the quality check; the budget one is not
    assert m.info["complete"] is True and m.info["stop_reason"] == "complete"
    assert m.info["stats"] == {"face_vertices": 1} and m.info["hypotheses"] == {"satisfied": False}
    # exact positions make this mesh valid and conforming; the rounded ones do not
    assert check_validity(m, plc).passed and check_conformity(m, plc).passed
    rounded = dataclasses.replace(m, exact_vertices=None)
    assert not check_conformity(rounded, plc).passed
    # facet 3's own triangles equal the 3D mesh's, but facets 0-2 report none: disagreement
    assert not check_agreement(m, plc).passed
    # ... and only those three: facet 3's own mesh is the 3D mesh's
    bad = check_agreement(m, plc)
    assert bad.metrics["facets_disagreeing"] == 3
    assert sorted(w["facet"] for w in bad.witness["facets"]) == [0, 1, 2]


def test_adapter_on_the_installed_engine() -> None:
    ok, why = Ours3DEngine().available()
    assert ok, why
    plc = cube_minus_pyramid()
    m = Ours3DEngine().mesh(plc, Bounds(radius_edge=2.0, max_size=0.05), 20)
    assert m.dim == 3 and m.cells.shape[1] == 4 and m.engine == "incremesh3d"
    assert isinstance(m.info["complete"], bool) and m.info["stop_reason"]
    assert len(m.exact_vertices) == len(m.vertices)
    assert sorted(m.facet_triangulations) == list(range(len(plc.facets)))
    assert "max_volume=0.05" in m.info["switches"]


def test_adapter_reports_a_named_input_error_in_isolation() -> None:
    from harness.compare.base import run_isolated

    plc = unit_cube()
    plc.holes = np.array([[0.5, np.inf, 0.5]])
    run = run_isolated(Ours3DEngine(), plc, Bounds(), 30)
    assert (
        run.status == "error" and "NonFiniteCoordinate" in run.message and "volume hole 0" in run.message
    )


def test_an_input_enclosing_nothing_raises_empty_domain() -> None:
    p = _rich_plc()
    p.holes = np.array([[0.9, 0.9, 0.05]])  # inside the slab's only part
    with pytest.raises(incremesh.EmptyDomain, match="volume hole seeds remove every part"):
        incremesh.mesh3d(p)
    V, F = cube_arrays()
    with pytest.raises(incremesh.EmptyDomain, match=r"edge \(\d+, \d+\) of facet \d+ lies on no other"):
        incremesh.mesh3d(V, [[f] for f in F[:-1]])  # the cube without its last facet: open
    with pytest.raises(incremesh.EmptyDomain, match="points are flat"):
        incremesh.mesh3d(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]]), [])


def test_a_point_set_is_meshed_in_its_convex_hull() -> None:
    pts = np.random.default_rng(7).random((40, 3))
    r = incremesh.mesh3d(pts, [], max_volume=0.01)
    assert r.complete and len(r.tetrahedra) > 0 and len(r.triangles) == 0
    hull = incremesh.delaunay3d(pts)
    a, b, c, d = (pts[hull[:, k]] for k in range(4))
    hull_volume = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)).sum() / 6
    V, T = r.vertices, r.tetrahedra
    a, b, c, d = (V[T[:, k]] for k in range(4))
    vol = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6
    assert (vol > 0).all() and vol.max() <= 0.01 * (1 + 1e-9)
    assert abs(vol.sum() - hull_volume) <= 1e-12 * hull_volume


def test_a_run_stopped_before_its_domain_is_marked_lists_no_exterior_facet() -> None:
    # Schonhardt's twisted prism (corpus/real/cgal__schonhardt.off) needs Steiner points before
    # its facets are in the 3D mesh: stopped at 0 to 2, the volume is never marked, no cell is
    # in the domain, and no facet may be called exterior; every facet keeps its own mesh and
    # every input edge its pieces.
    from harness.io import read

    plc = read(Path(__file__).resolve().parent.parent / "corpus" / "real" / "cgal__schonhardt.off")
    for budget in (0, 1, 2):
        r = incremesh.mesh3d(plc, max_steiner=budget)
        assert not r.complete and len(r.tetrahedra) == 0
        assert r.exterior_facets.tolist() == []
        assert sorted(set(r.facet_triangle_facet.tolist())) == list(range(len(plc.facets)))
        assert sorted(set(r.subsegment_edge.tolist())) == list(range(len(r.edges)))


# --------------------------------------------------------------------------- hypotheses


def _hypotheses_cases() -> list[tuple[str, object]]:
    import incremesh.plc as ip

    import harness.io as hio

    root = Path(__file__).resolve().parents[1] / "corpus"
    rng = np.random.default_rng(7)
    return [
        ("cube_minus_pyramid", cube_minus_pyramid()),
        ("annulus_slab", annulus_slab()),
        ("plate_hole (facet holes)", hio.read(root / "families" / "fam3d_plate_hole_16.poly")),
        ("fandisk merged", ip.merge_coplanar(hio.read(root / "real" / "cgal__fandisk.off"))),
        ("point set (its hull)", rng.random((40, 3))),
    ]


@pytest.mark.parametrize("case", range(5))
def test_hypotheses_read_later_are_the_meshing_calls_own(monkeypatch: pytest.MonkeyPatch,
                                                         case: int) -> None:
    # mesh3d leaves Theorem 5.2's classification to the first reading of ``hypotheses``; it
    # must be what the meshing call classifies when asked (classify_angles=True), for the same
    # mesh, on inputs with facet holes, a merged surface and a point set's hull.
    from incremesh.plc import _angles

    name, plc = _hypotheses_cases()[case]
    raw = _core.mesh3d_raw
    seen: list = []

    def classifying(**kw):
        d = raw(**{**kw, "classify_angles": True})
        seen.append(d.pop("angles"))
        return {**d, "angles": None}

    ref = incremesh.mesh3d(plc, max_radius_edge=2.0)
    assert isinstance(ref.__dict__["hypotheses"], sys.modules["incremesh.mesh3d"]._DeferredAngles)
    monkeypatch.setattr(_core, "mesh3d_raw", classifying)
    r = incremesh.mesh3d(plc, max_radius_edge=2.0)
    monkeypatch.undo()
    want = _angles(seen[0])
    assert np.array_equal(r.tetrahedra, ref.tetrahedra), name  # classifying changes no mesh
    assert ref.hypotheses == want, name
    assert ref.__dict__["hypotheses"] is ref.hypotheses  # computed once, then kept


def test_hypotheses_keep_the_input_as_it_was_meshed() -> None:
    # The deferred classification reads copies: changing the caller's arrays after the call
    # changes nothing (the unit cube's vertices, all moved to one point).
    V, facets = cube_arrays()
    v = np.array(V, dtype=np.float64)
    want = incremesh.mesh3d(v, facets).hypotheses
    r = incremesh.mesh3d(v, facets)
    v[:] = 0.0
    assert want is not None and want.meets_hypotheses and r.hypotheses == want


def test_welded_merged_boeing_meshes_with_every_face_labelled_late() -> None:
    # cgal__boeing.off welded and merged: 906 planar polygonal facets, some of whose boundary
    # edges are not edges of the Delaunay triangulation of their vertices. A face mesh may be
    # labelled ("in"/"out", Section 6) only once its subsegments are all present; a build that
    # labelled them right after the input points flooded across a missing edge and found no
    # interior (EmptyDomain). Its full exact checks are a slow corpus row; this is the quick
    # guard: the engine's own exact self-checks on a complete mesh.
    import harness.io as hio

    root = Path(__file__).resolve().parent.parent / "corpus" / "real"
    plc = hio.read(root / "cgal__boeing.off", merge_duplicates=True, merge_coplanar=True)
    r = incremesh.mesh3d(plc, max_radius_edge=2.0, self_check=True, time_limit=60)
    assert r.complete and r.stop_reason == "complete"
    assert r.stats["self_check"] == "ok"
    assert len(r.tetrahedra) > 10_000
