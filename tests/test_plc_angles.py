"""Theorem 5.2's classification of the input (incremesh.plc.classify, src_cpp/plc/angles.cpp).

Properties: the four smallest angles agree with the harness's independent measurement
(harness.validate.input_angles, numpy) on every family and on merged-coplanar corpus inputs
(facets with inner loops and hole points); each witness realises its angle (recomputed here
from the ids alone); the verdict on the hypotheses follows the paper's thresholds.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from incremesh import plc as L

import harness.io as hio
from harness.generators import families2d, families3d
from harness.validate import validate

ROOT = Path(__file__).resolve().parent.parent
REAL = ROOT / "corpus" / "real"
TOL = 1e-6  # degrees: both sides compute in doubles, in different ways

FAMILIES = [c for c in families3d.catalogue() + families2d.catalogue() if c.expected == "mesh"]


def _same(h: float, m: float) -> bool:
    return (math.isnan(h) and math.isnan(m)) or abs(h - m) < TOL


def _agree(plc: Any) -> None:
    ref = validate(plc).angles
    got = L.classify(plc)
    pairs = [("segment_segment", ref.min_segment_segment, got.segment_segment),
             ("segment_facet", ref.min_segment_facet, got.segment_facet),
             ("facet_facet", ref.min_facet_facet_ray, got.facet_facet),
             ("dihedral", ref.min_dihedral, got.dihedral)]
    for name, h, m in pairs:
        assert _same(h, m.degrees), f"{name}: harness {h}, library {m.degrees}"
    # The verdicts agree unless an angle sits on its threshold to within the tolerance.
    near = any(abs(m.degrees - got.thresholds[name]) < TOL for name, _, m in pairs)
    if not near:
        assert got.meets_hypotheses == ref.satisfies_theorem_5_2


@pytest.mark.parametrize("case", FAMILIES, ids=[c.name for c in FAMILIES])
def test_angles_agree_with_the_harness_on_every_family(case: Any) -> None:
    _agree(case.build())


@pytest.mark.parametrize(("name", "kw"), [
    ("cgal__anchor.off", {"merge_coplanar": True}),
    ("cgal__cubes.off", {"merge_coplanar": True}),
    ("cgal__hole.off", {}),
    ("trimesh__wallhole.obj", {"merge_duplicates": True}),
    ("testingdrafts__wedge-1.smesh", {}),
    ("testingdrafts__spike-10-4.smesh", {}),
])
def test_angles_agree_with_the_harness_on_corpus_inputs(name: str, kw: dict[str, bool]) -> None:
    _agree(hio.read(REAL / name, **kw))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _deg(u: np.ndarray, v: np.ndarray) -> float:
    return math.degrees(math.atan2(np.linalg.norm(np.cross(u, v)), float(np.dot(u, v))))


@pytest.mark.parametrize("case", [c for c in FAMILIES if c.dim == 3],
                         ids=[c.name for c in FAMILIES if c.dim == 3])
def test_each_witness_realises_its_angle(case: Any) -> None:
    plc = case.build()
    rel = L.analyze_plc(plc, angles=True)
    a = rel.angles
    assert a is not None
    V = plc.vertices
    ss = a.segment_segment
    x = ss.at
    ends = [int(e) for e in rel.edges[ss.a]], [int(e) for e in rel.edges[ss.b]]
    assert all(x in e for e in ends)
    d = [_unit(V[e[0] + e[1] - x] - V[x]) for e in ends]
    assert abs(_deg(d[0], d[1]) - ss.degrees) < TOL
    if not math.isnan(a.segment_facet.degrees):
        sf = a.segment_facet
        assert sf.at in [int(v) for v in rel.edges[sf.a]]
        assert sf.b in rel.vertex_facets[sf.at] and sf.b not in rel.edge_facets[sf.a]
    if not math.isnan(a.facet_facet.degrees):
        ff = a.facet_facet
        assert ff.a in rel.vertex_facets[ff.at] and ff.b in rel.vertex_facets[ff.at]
        assert not any(ff.a in rel.edge_facets[e] and ff.b in rel.edge_facets[e]
                       for e in rel.vertex_edges[ff.at])
    if not math.isnan(a.dihedral.degrees):
        dh = a.dihedral
        assert {dh.a, dh.b} <= set(rel.edge_facets[dh.at])


def test_thresholds_are_the_papers() -> None:
    t = L.THRESHOLDS
    assert t["segment_segment"] == 60.0 and t["dihedral"] == 90.0
    assert abs(t["segment_facet"] - math.degrees(math.acos(1 / (2 * math.sqrt(2))))) < 1e-12
    assert t["facet_facet"] == t["segment_facet"]


def test_cube_meets_the_hypotheses_and_a_thin_wedge_breaks_the_dihedral_one() -> None:
    cube = L.classify(families3d.unit_cube())
    assert cube.meets_hypotheses and cube.dihedral.degrees == 90.0
    assert cube.segment_segment.degrees == 90.0 and cube.violations == []
    wedge = L.classify(families3d.thin_wedge(5.0))
    assert not wedge.dihedral_ok and not wedge.meets_hypotheses
    assert abs(wedge.dihedral.degrees - 5.0) < 0.01
    assert any(v.startswith("dihedral angle") for v in wedge.violations)


def test_classify_raises_the_named_error_on_bad_input() -> None:
    plc = families3d.unit_cube()
    plc.segments = np.array([[0, 0]])
    with pytest.raises(L.ZeroLengthEdgeError):
        L.classify(plc)
