"""The mesher's small-angle classification (src_cpp/refine/features.hpp: which input features
meet at an angle below ``small_angle``, decided exactly by src_cpp/predicates/
angle_threshold.hpp) against the harness's independent exact classification
(harness.checks.excuses.InputFeatures, rationals): the number of feature pairs must agree on
every input of the corpus and at thresholds of rational and of irrational cosine, and exactly at
ties (angles of exactly 60 degrees at a 60-degree threshold are not below it)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import harness.io as hio
from harness.checks._context import CheckContext
from harness.checks.excuses import InputFeatures
from harness.mesh import Mesh
from harness.plc import PLC, Facet

incremesh = pytest.importorskip("incremesh")

CORPUS = Path(__file__).resolve().parent.parent / "corpus"
FILES = sorted((CORPUS / "families").glob("*.poly")) + sorted(
    (CORPUS / "regressions").glob("*.poly"))
TETRA = CORPUS / "regressions" / "angles_regular_tetrahedron_60.poly"


def _harness_pairs(plc: PLC, theta: float) -> int:
    dim = plc.vertices.shape[1]
    ctx = CheckContext(Mesh(plc.vertices, np.zeros((0, dim + 1), np.int64)), plc)
    feats = InputFeatures(ctx, theta)
    assert feats.undecided == 0
    return len(feats.small)


def _ours_pairs(plc: PLC, theta: float) -> int:
    if plc.vertices.shape[1] == 3:
        r = incremesh.mesh3d(plc, max_steiner=0, small_angle=theta, max_radius_edge=None,
                             max_facet_radius_edge=None)
    else:
        kw = {"holes": plc.holes} if plc.holes is not None and len(plc.holes) else {}
        r = incremesh.mesh2d(plc.vertices, plc.segments, max_steiner=0, small_angle=theta,
                             convex_hull=not len(plc.segments), **kw)
    return int(r.stats["small_angle_pairs"])


def _valid_inputs() -> list[Path]:
    out = []
    for p in FILES:
        plc = hio.read(p)
        if plc.vertices.shape[1] == 3:
            try:
                incremesh.mesh3d(plc, max_steiner=0)
            except incremesh.PLCError:
                continue  # inputs the mesher refuses (their manifest rows say so)
        out.append(p)
    return out


def test_corpus_inputs_are_there() -> None:
    assert len(FILES) > 40 and TETRA in FILES


@pytest.mark.parametrize("theta", [60.0, 45.0, 37.5, 70.0, 90.0])
def test_small_pairs_agree_with_the_harness_on_the_corpus(theta: float) -> None:
    mismatches = []
    checked = 0
    for p in _valid_inputs():
        plc = hio.read(p)
        try:
            h = _harness_pairs(plc, theta)
        except ValueError:
            continue  # the harness refuses a nudged (non-planar) facet the mesher accepts
        o = _ours_pairs(plc, theta)
        checked += 1
        if o != h:
            mismatches.append((p.name, o, h))
    assert checked > 40
    assert not mismatches, mismatches


def test_exact_sixty_degree_face_angles_are_not_small_at_sixty() -> None:
    plc = hio.read(TETRA)
    # the 12 edge-face pairs at arccos(1/sqrt 3) = 54.7 degrees only
    assert _ours_pairs(plc, 60.0) == _harness_pairs(plc, 60.0) == 12
    # one ulp above 60 degrees the 12 face angles (exactly 60) are below: an irrational
    # threshold decided against an angle of rational cosine squared
    above = float(np.nextafter(60.0, 90.0))
    assert _ours_pairs(plc, above) == _harness_pairs(plc, above) == 24
    below = float(np.nextafter(60.0, 0.0))
    assert _ours_pairs(plc, below) == _harness_pairs(plc, below) == 12
    # the six dihedral angles arccos(1/3) = 70.53 degrees join them above it
    assert _ours_pairs(plc, 70.6) == _harness_pairs(plc, 70.6) == 30


def test_right_dihedral_angles_at_a_ninety_degree_threshold() -> None:
    # a box: every dihedral angle is exactly 90 degrees, every face angle too
    V = np.array([[x, y, z] for z in (0, 1) for y in (0, 3) for x in (0, 2)], float)
    quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4],
             [1, 3, 7, 5]]
    plc = PLC(3, V, facets=[Facet([np.array(q)]) for q in quads])
    # at 90 degrees: right angles are not below it (face angles, dihedral angles, and each
    # corner edge against the face it is normal to); just under 90 neither
    assert _ours_pairs(plc, 90.0) == _harness_pairs(plc, 90.0) == 0
    assert _ours_pairs(plc, 89.999) == _harness_pairs(plc, 89.999) == 0
    # a slanted top: two dihedral angles of 45 degrees along its low edge and of 135 along
    # its high edge; at 45 the 45-degree ones are not below, at 45.5 they are
    W = V.copy()
    W[[6, 7], 2] = 4.0  # (0, 3, 1), (2, 3, 1) raised to z = 4: the top rises 3 over 3
    plc = PLC(3, W, facets=[Facet([np.array(q)]) for q in quads])
    at45 = _ours_pairs(plc, 45.0)
    assert at45 == _harness_pairs(plc, 45.0)
    assert _ours_pairs(plc, 45.5) == _harness_pairs(plc, 45.5) > at45


@pytest.mark.parametrize("name", ["regressions/angles_regular_tetrahedron_offset.poly",
                                  "regressions/angles_regular_tetrahedron_60.poly",
                                  "families/fam3d_tetrahedron.poly"])
def test_exactly_sixty_degrees_is_outside_theorem_5_2(name: str) -> None:
    # theta > 60 is required: a face angle of exactly 60 degrees (an equilateral face) breaks
    # it, whatever the floats of acos say (60.00000000000001 on the offset tetrahedron)
    import harness.validate as hv

    plc = hio.read(CORPUS / name)
    h = incremesh.mesh3d(plc, max_steiner=0).hypotheses
    assert not h.segment_segment_ok and not h.meets_hypotheses
    rep = hv.validate(plc)
    assert any(v.startswith("segment-segment") for v in rep.angles.violations)


def test_right_angles_of_slanted_boxes_meet_theorem_5_2() -> None:
    import harness.validate as hv

    # a box rotated by the exact rotation (3/5, 4/5) about z and (5/13, 12/13) about x, scaled
    # by 2^-3: right face and dihedral angles, in doubles exactly
    rz = np.array([[3, -4, 0], [4, 3, 0], [0, 0, 5]])
    rx = np.array([[13, 0, 0], [0, 5, -12], [0, 12, 5]])
    V0 = np.array([[x, y, z] for z in (0, 2) for y in (0, 3) for x in (0, 5)], float)
    V = V0 @ (rx @ rz).T / 8.0
    quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4],
             [1, 3, 7, 5]]
    plc = PLC(3, V, facets=[Facet([np.array(q)]) for q in quads])
    h = incremesh.mesh3d(plc, max_steiner=0).hypotheses
    assert h.segment_segment_ok and h.dihedral_ok and h.meets_hypotheses
    assert hv.validate(plc).satisfies_theorem_5_2


def test_exactly_right_dihedral_angles_of_a_slanted_box_are_inside() -> None:
    # the float measure of the smallest dihedral angle is 89.99999999999999 here
    import harness.validate as hv

    plc = hio.read(CORPUS / "regressions" / "angles_slanted_box_right_dihedrals.poly")
    rep = hv.validate(plc)
    assert rep.angles.min_dihedral == pytest.approx(90.0, abs=1e-9)
    assert rep.satisfies_theorem_5_2, rep.angles.violations
    h = incremesh.mesh3d(plc, max_steiner=0).hypotheses
    assert h.dihedral_ok and h.meets_hypotheses
