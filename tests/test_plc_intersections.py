"""The library's exact input door (incremesh.plc.analyze_plc, src_cpp/plc/) against the harness.

Two oracles that share no code: the library decides with its predicate layer (C++), the
harness (harness.validate) with exact integers and Fractions. Properties:

- every category of bad input raises its own named ValueError subclass, whose message and
  ``features`` name the offending features;
- the library and the harness agree on valid/invalid and on the category of the error, on
  every 3D input of the repository's corpus (live, harness.validate run beside it; rows
  tagged ``slow`` against the verdict recorded in the manifest unless RUN_SLOW=1), on the
  optional shared corpus (../shared/corpus, or INCREMESH_SHARED_CORPUS; against the
  manifest's verdicts, live with RUN_SLOW=1), on every family of
  harness.generators, and on Hypothesis perturbations of valid inputs by dyadic amounts
  (which stay valid or raise a named error, never crash);
- a time limit ends the check with ``complete=False``, never with an exception;
- the result is deterministic.
"""

from __future__ import annotations

import copy
import csv
import math
import os
from pathlib import Path
from typing import Any

import incremesh
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from incremesh import errors as E
from incremesh import plc as L

import harness.io as hio
from harness.errors import InputError
from harness.generators import families2d, families3d
from harness.plc import PLC, Facet
from harness.validate import validate

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "corpus"
SHARED = Path(os.environ.get("INCREMESH_SHARED_CORPUS", str(ROOT.parent / "shared" / "corpus")))
RUN_SLOW = os.environ.get("RUN_SLOW") == "1"

# One category per kind of bad input, as each validator names it.
HARNESS_CATEGORY = {
    "CoordinateError": "coordinate", "InvalidIndexError": "index",
    "DuplicateVertexError": "duplicate_vertex", "ZeroLengthEdgeError": "zero_length",
    "DuplicateFacetError": "duplicate", "DegenerateFacetError": "degenerate",
    "NonPlanarFacetError": "non_planar", "IntersectionError": "intersection",
    "OpenBoundaryError": "valid",  # closedness is not the library door's business
}
LIBRARY_CATEGORY: list[tuple[type[E.PLCError], str]] = [
    (E.NonFiniteCoordinate, "coordinate"), (E.CoordinateOutOfRange, "coordinate"),
    (E.BadIndex, "index"), (E.DuplicateVertex, "duplicate_vertex"),
    (E.ZeroLengthEdge, "zero_length"), (E.DuplicateFeature, "duplicate"),
    (E.DegenerateFacet, "degenerate"), (E.NonPlanarFacet, "non_planar"),
    (E.ImproperIntersection, "intersection"),
]


def library_verdict(plc: PLC) -> tuple[str, str]:
    try:
        L.analyze_plc(plc)
    except E.PLCError as exc:
        cat = next(c for cls, c in LIBRARY_CATEGORY if isinstance(exc, cls))
        return cat, str(exc)
    return "valid", ""


def harness_verdict(plc: PLC, **kw: Any) -> tuple[str, str]:
    try:
        validate(plc, angles=False, **kw)
    except InputError as exc:
        return HARNESS_CATEGORY[type(exc).__name__], str(exc)
    return "valid", ""


# ============================================================================ named errors


def _cube() -> tuple[list[list[float]], list[list[list[int]]]]:
    V = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
    F = [[[0, 1, 2, 3]], [[4, 5, 6, 7]], [[0, 1, 5, 4]], [[1, 2, 6, 5]], [[2, 3, 7, 6]],
         [[3, 0, 4, 7]]]
    return [list(map(float, v)) for v in V], F


def _annulus(hole: bool) -> tuple[list[list[float]], list[Any], list[Any]]:
    V = [[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0], [1, 1, 0], [1, 3, 0], [3, 3, 0], [3, 1, 0]]
    F = [[[0, 1, 2, 3], [4, 5, 6, 7]], [[4, 5, 6, 7]]]
    H = [[[2.0, 2.0, 0.0]] if hole else [], []]
    return [list(map(float, v)) for v in V], F, H


def _case(edit: Any) -> dict[str, Any]:
    V, F = _cube()
    S: list[list[int]] = []
    H = None
    out = edit(V, F, S)
    if out is not None:
        V, F, H = out
    return {"vertices": np.array(V), "segments": S or None, "facets": F, "holes": H}


def _add(V: list[list[float]], *pts: tuple[float, float, float]) -> list[int]:
    V.extend([list(p) for p in pts])
    return list(range(len(V) - len(pts), len(V)))


BAD_INPUTS = [
    ("non_finite", lambda V, F, S: V[3].__setitem__(1, math.nan), E.NonFiniteCoordinate,
     r"vertex 3 coordinate 1 is nan", ()),
    ("out_of_range", lambda V, F, S: V[2].__setitem__(0, 2.0**101), E.CoordinateOutOfRange,
     r"vertex 2 coordinate 0 .* 2\*\*100", ()),
    ("bad_index", lambda V, F, S: F.append([[0, 1, 9]]), E.BadIndex,
     r"facet 6 polygon 0 refers to vertex 9", ()),
    ("duplicate_vertex", lambda V, F, S: V.__setitem__(7, list(V[0])), E.DuplicateVertex,
     r"vertices 0 and 7 coincide", ()),
    ("zero_length", lambda V, F, S: S.append([2, 2]), E.ZeroLengthEdge,
     r"segment 0 joins vertex 2 to itself", ()),
    ("duplicate_segment", lambda V, F, S: S.extend([[0, 6], [6, 0]]), E.DuplicateSegment,
     r"segments 0 and 1 are the same edge \(vertices 0, 6\)", ()),
    ("duplicate_facet", lambda V, F, S: F.append([[3, 2, 1, 0]]), E.DuplicateFacet,
     r"facets 0 and 6 have the same vertices \(0, 1, 2, 3\)", ()),
    ("degenerate_facet", lambda V, F, S: F.append([[0, 1]]), E.DegenerateFacet,
     r"facet 6 has 2 distinct vertices", ()),
    ("non_planar", lambda V, F, S: V[6].__setitem__(2, float(np.nextafter(1.0, 2.0))),
     E.NonPlanarFacet, r"facet [1-4] is not planar: vertex [4-7] is off the plane", ()),
    ("vertex_in_edge", lambda V, F, S: S.append(_add(V, (0.5, 0, 0), (0.5, -1, -1))),
     E.VertexInEdge, r"vertex 8 lies inside edge \(0, 1\) of facets 0, 2",
     (("vertex", 8), ("facet", 0))),
    ("vertex_in_facet", lambda V, F, S: S.append(_add(V, (0.5, 0.5, -1), (0.5, 0.5, 0))),
     E.VertexInFacet, r"vertex 9 lies inside facet 0, which does not list it",
     (("vertex", 9), ("facet", 0))),
    ("segments_cross", lambda V, F, S: S.extend(
        [_add(V, (2, 0, 0), (3, 1, 0)), _add(V, (2, 1, 0), (3, 0, 0))]), E.SegmentsIntersect,
     r"segment 0 \(vertices 8, 9\) and segment 1 \(vertices 10, 11\) cross",
     (("segment", 0), ("segment", 1))),
    ("segments_overlap", lambda V, F, S: S.extend(
        [_add(V, (2, 0, 0), (4, 0, 0)), [8, _add(V, (3, 0, 0))[0]]]), E.VertexInEdge,
     r"vertex 10 lies inside segment 0", (("vertex", 10), ("segment", 0))),
    ("segment_through_facet", lambda V, F, S: S.append(_add(V, (0.5, 0.25, -1), (0.5, 0.25, 0.5))),
     E.SegmentFacetIntersect, r"segment 0 \(vertices 8, 9\) crosses facet 0",
     (("segment", 0), ("facet", 0))),
    ("segment_inside_facet", lambda V, F, S: S.append([0, 2]), E.SegmentFacetIntersect,
     r"segment 0 \(vertices 0, 2\) runs through the interior of facet 0",
     (("segment", 0), ("facet", 0))),
    ("segment_across_facet_edge", lambda V, F, S: S.append(_add(V, (0.5, -0.5, 0), (0.5, 0.5, 0))),
     E.SegmentFacetIntersect, r"segment 0 \(vertices 8, 9\) and edge \(0, 1\) of facets 0, 2 cross",
     (("segment", 0), ("facet", 0))),
    ("facets_cross", lambda V, F, S: F.append([_add(V, (0.25, 0.25, 0.5), (0.75, 0.25, 0.5),
                                                    (0.5, 0.5, 2))]), E.FacetsIntersect,
     r"facets 6 and 1 intersect: edge \(8, 10\) of facet 6 crosses facet 1",
     (("facet", 6), ("facet", 1))),
    ("facets_overlap", lambda V, F, S: _annulus(False), E.FacetsIntersect,
     (r"facets 0 and 1 overlap: they are coplanar and lie on the same side of their common "
      r"edge \(4, 5\)"), (("facet", 0), ("facet", 1))),
    ("facet_crosses_itself", lambda V, F, S: (
        [[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0], [2, 2, 0], [6, 2, 0]],
        [[[0, 1, 2, 3], [4, 5]]], None), E.FacetsIntersect, r"facet 0 intersects itself",
     (("facet", 0), ("facet", 0))),
]


@pytest.mark.sanitizer_subset
@pytest.mark.parametrize(("name", "edit", "error", "text", "features"), BAD_INPUTS,
                         ids=[b[0] for b in BAD_INPUTS])
def test_each_bad_input_raises_its_named_error_naming_the_features(
        name: str, edit: Any, error: type[E.PLCError], text: str, features: tuple) -> None:
    case = _case(edit)
    with pytest.raises(error, match=text) as info:
        L.analyze_plc(case["vertices"], case["segments"], case["facets"], holes=case["holes"])
    assert type(info.value) is error  # the specific class, not only a base
    assert isinstance(info.value, ValueError) and info.value.status
    if features:
        assert info.value.features == features


@pytest.mark.sanitizer_subset
def test_each_bad_input_is_also_rejected_by_the_harness_in_the_same_category() -> None:
    for name, edit, *_ in BAD_INPUTS:
        case = _case(edit)
        holes = case["holes"] or [[] for _ in case["facets"]]
        plc = PLC(dim=3, vertices=case["vertices"],
                  segments=np.array(case["segments"] or [], dtype=np.int64).reshape(-1, 2),
                  facets=[Facet(polygons=[np.array(p) for p in f],
                                holes=np.array(h, dtype=float).reshape(-1, 3))
                          for f, h in zip(case["facets"], holes)])
        assert library_verdict(plc)[0] == harness_verdict(plc)[0] != "valid", name


def test_a_carved_inner_loop_may_be_filled_by_another_facet() -> None:
    V, F, H = _annulus(True)
    rel = L.analyze_plc(np.array(V), None, F, holes=H)
    assert rel.complete and len(rel.frames) == 2


def test_error_classes_are_value_errors_exported_from_incremesh_with_the_old_names() -> None:
    for status, cls in E.ERROR_BY_STATUS.items():
        assert issubclass(cls, E.PLCError) and issubclass(cls, ValueError) and cls.status == status
        assert getattr(incremesh, cls.__name__) is cls
    for old, new in [("NonFiniteError", E.NonFiniteCoordinate),
                     ("OutOfRangeError", E.CoordinateOutOfRange), ("BadIndexError", E.BadIndex),
                     ("DuplicateVertexError", E.DuplicateVertex),
                     ("ZeroLengthEdgeError", E.ZeroLengthEdge),
                     ("DegenerateFacetError", E.DegenerateFacet),
                     ("NonPlanarFacetError", E.NonPlanarFacet)]:
        assert getattr(L, old) is new and getattr(E, old) is new


def test_non_planar_error_says_how_to_split_and_the_recipe_works() -> None:
    assert "split_nonplanar" in (E.NonPlanarFacet.__doc__ or "")
    plc = hio.read(CORPUS / "real" / "cgal__mpi.off")
    with pytest.raises(E.NonPlanarFacet, match="split it into planar facets") as info:
        L.analyze_plc(plc)
    assert "facet 0 is not planar" in str(info.value)
    report = validate(plc, split_nonplanar=True)
    rel = L.analyze_plc(report.plc)
    assert len(rel.frames) == len(report.plc.facets) > len(plc.facets)


# ============================================================================ agreement


def _manifest_rows(manifest: Path) -> list[dict[str, str]]:
    with manifest.open(newline="") as fh:
        lines = [r for r in fh if r.strip() and not r.lstrip().startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def _options(row: dict[str, str]) -> set[str]:
    return {o for o in (row.get("options") or "").replace(" ", ",").split(",") if o}


def _expected_category(row: dict[str, str]) -> str:
    exp = row["expected"].strip()
    if not exp.startswith("error:"):
        return "valid"  # valid, mesh, incomplete
    return HARNESS_CATEGORY[exp.split(":", 1)[1]]


READ_AND_SPLIT = {"merge_duplicates", "merge_coplanar", "split_nonplanar"}


def _rows(manifest: Path, base: Path) -> list[Any]:
    out, seen = [], set()
    for r in _manifest_rows(manifest):
        if r["dim"].strip() != "3" or not (base / r["file"]).is_file():
            continue
        if r["expected"].strip() == "error:ParseError":  # a malformed file, not a model
            continue
        opts = _options(r)
        key = (r["file"], tuple(sorted(opts & READ_AND_SPLIT)))
        if key in seen:
            continue
        seen.add(key)
        name = r["file"] + "[" + ",".join(key[1]) + "]"
        out.append(pytest.param(base / r["file"], opts, r, id=name))
    return out


REPO_ROWS = (_rows(CORPUS / "MANIFEST.tsv", CORPUS / "real")
             + _rows(CORPUS / "families" / "MANIFEST.tsv", CORPUS / "families")
             + _rows(CORPUS / "regressions" / "MANIFEST.tsv", CORPUS / "regressions"))
SHARED_ROWS = ([r for r in _rows(CORPUS / "MANIFEST.tsv", SHARED)
                if not (CORPUS / "real" / r.values[0].name).is_file()] if SHARED.is_dir() else [])


def _compare(path: Path, opts: set[str], row: dict[str, str], live: bool) -> None:
    plc = hio.read(path, **{k: True for k in opts & {"merge_duplicates", "merge_coplanar"}})
    split = "split_nonplanar" in opts
    if not live:  # the harness's verdict as recorded in the manifest (tests/test_corpus_table.py)
        expected = _expected_category(row)
        if split:  # the manifest's verdict is on the split model
            plc = validate(plc, split_nonplanar=True, angles=False).plc
    else:
        expected, _ = harness_verdict(plc, split_nonplanar=split)
        if split and expected == "valid":
            plc = validate(plc, split_nonplanar=True, angles=False).plc
    got, msg = library_verdict(plc)
    assert got == expected, f"{path.name}: library {got} ({msg}), harness {expected}"


def test_the_repository_corpus_has_3d_rows() -> None:
    assert len(REPO_ROWS) > 30  # the inputs are missing: fail, do not skip


@pytest.mark.parametrize(("path", "opts", "row"), REPO_ROWS)
def test_library_agrees_with_harness_on_the_repository_corpus(path: Path, opts: set[str],
                                                              row: dict[str, str]) -> None:
    _compare(path, opts, row, live=RUN_SLOW or "slow" not in opts)


@pytest.mark.parametrize(("path", "opts", "row"), SHARED_ROWS)
def test_library_agrees_with_harness_on_the_shared_corpus(path: Path, opts: set[str],
                                                          row: dict[str, str]) -> None:
    _compare(path, opts, row, live=RUN_SLOW)


FAMILIES = families3d.catalogue() + families2d.catalogue()


@pytest.mark.parametrize("case", FAMILIES, ids=[c.name for c in FAMILIES])
def test_library_agrees_with_harness_on_every_family(case: Any) -> None:
    plc = case.build()
    assert library_verdict(plc)[0] == harness_verdict(plc)[0]


# ---- Hypothesis: dyadic perturbations of valid inputs

BASES = [c for c in families3d.catalogue() if c.expected == "mesh" and c.name in {
    "cube", "tetrahedron", "octahedron", "l_shape", "annulus_slab", "cube_minus_pyramid", "ramp",
    "sheared_box", "cube_grid_2", "spike", "thin_wedge_5", "plate_hole_16"}]
BASE_PLCS = {c.name: c.build() for c in BASES}
DYADIC = st.builds(lambda k, j: k / 2.0**j, st.integers(-8, 8), st.integers(0, 6))


@st.composite
def perturbed_plcs(draw: st.DrawFn) -> PLC:
    """A valid family member changed by one dyadic edit: a vertex moved by k 2^-j along an
    axis, snapped onto an edge midpoint or a facet's vertex average, or a new segment or
    triangle with end points on a 2^-2 grid over the input's box (often exactly touching,
    crossing or lying in its features)."""
    plc = copy.deepcopy(BASE_PLCS[draw(st.sampled_from(sorted(BASE_PLCS)))])
    V = plc.vertices
    n = len(V)
    kind = draw(st.sampled_from(["move", "snap_edge", "snap_facet", "segment", "triangle"]))
    if kind == "move":
        v, ax = draw(st.integers(0, n - 1)), draw(st.integers(0, 2))
        V[v, ax] += draw(DYADIC)
    elif kind == "snap_edge":
        edges = plc.all_edges()
        a, b = edges[draw(st.integers(0, len(edges) - 1))]
        V[draw(st.integers(0, n - 1))] = (V[a] + V[b]) / 2
    elif kind == "snap_facet":
        f = plc.facets[draw(st.integers(0, len(plc.facets) - 1))]
        ids = np.unique(np.concatenate([np.asarray(p) for p in f.polygons]))
        V[draw(st.integers(0, n - 1))] = V[ids].mean(axis=0) if len(ids) in (2, 4, 8) else V[ids[0]]
    else:
        lo, hi = V.min(axis=0), V.max(axis=0)
        k = 3 if kind == "triangle" else 2
        pts = [[lo[i] + (hi[i] - lo[i]) * draw(st.integers(-1, 5)) / 4 for i in range(3)]
               for _ in range(k)]
        plc.vertices = np.vstack([V, np.array(pts)])
        ids = np.arange(n, n + k, dtype=np.int64)
        if kind == "segment":
            plc.segments = np.vstack([plc.segments.reshape(-1, 2), ids[None, :]])
        else:
            plc.facets.append(Facet(polygons=[ids]))
    return plc


@pytest.mark.sanitizer_subset
@given(perturbed_plcs())
def test_dyadic_perturbations_stay_valid_or_raise_the_harness_category(plc: PLC) -> None:
    lib = library_verdict(plc)  # a named PLCError or valid: anything else propagates and fails
    har = harness_verdict(plc)
    assert lib[0] == har[0], f"library {lib}, harness {har}"


# ============================================================================ budget, determinism


def test_time_limit_ends_incomplete_without_an_exception() -> None:
    plc = families3d.torus(96, 64)
    rel = L.analyze_plc(plc, time_limit=1e-9)
    assert not rel.complete and "time limit" in rel.stop_reason
    full = L.analyze_plc(plc)
    assert full.complete and full.stop_reason == "complete"


def test_same_input_gives_the_same_answer() -> None:
    plc = hio.read(CORPUS / "real" / "trimesh__soup.stl")
    msgs = set()
    for _ in range(3):
        with pytest.raises(E.ImproperIntersection) as info:
            L.analyze_plc(plc)
        msgs.add((str(info.value), info.value.features))
    assert len(msgs) == 1
    a, b = L.analyze_plc(families3d.torus(24, 16)), L.analyze_plc(families3d.torus(24, 16))
    assert np.array_equal(a.frames, b.frames) and np.array_equal(a.edges, b.edges)


def test_torus_generator_is_a_closed_valid_surface() -> None:
    plc = families3d.torus(12, 8)
    assert len(plc.facets) == 2 * 12 * 8
    validate(plc, volume=True)  # closed: every edge in two triangles; no improper intersection
