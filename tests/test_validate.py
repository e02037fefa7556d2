"""harness.validate: each check fed an input broken on purpose, the exact kernel against the
Fraction oracle of harness.checks.exact, the prefilter against brute force, the containment
relations, and the Theorem 5.2 angles on inputs whose angles are known."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from harness.checks import exact
from harness.errors import (
    CoordinateError,
    DegenerateFacetError,
    DuplicateFacetError,
    DuplicateVertexError,
    IntersectionError,
    InvalidIndexError,
    NonPlanarFacetError,
    OpenBoundaryError,
    ZeroLengthEdgeError,
)
from harness.plc import PLC, Facet
from harness.validate import (
    PHI_SEGMENT_FACET,
    _to_ints,
    box_pairs,
    containing_dimension,
    orient3d,
    orient3d_filtered,
    validate,
)

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def cube(extra_v: list | None = None, extra_f: list | None = None, drop: int | None = None,
         segments: list | None = None) -> PLC:
    v = list(CUBE_V) + (extra_v or [])
    quads = [q for i, q in enumerate(QUADS) if i != drop]
    facets = [Facet(polygons=[np.array(q)]) for q in quads]
    facets += [Facet(polygons=[np.array(p) for p in f]) for f in (extra_f or [])]
    return PLC(dim=3, vertices=np.array(v, dtype=np.float64), facets=facets,
               segments=np.array(segments or [], dtype=np.int64).reshape(-1, 2))


def tri_plc(v: list, tris: list) -> PLC:
    return PLC(dim=3, vertices=np.array(v, dtype=np.float64),
               facets=[Facet(polygons=[np.array(t)]) for t in tris])


# ----------------------------------------------------------------------------- valid inputs


def test_cube_is_valid_closed_and_satisfies_theorem_5_2() -> None:
    rep = validate(cube(), volume=True)
    assert rep.ok and rep.errors == []
    assert rep.angles is not None
    assert rep.angles.min_segment_segment == pytest.approx(90.0)
    assert rep.angles.min_segment_facet == pytest.approx(90.0)
    assert rep.angles.min_dihedral == pytest.approx(90.0)
    assert rep.satisfies_theorem_5_2


def test_relations_of_the_cube() -> None:
    rep = validate(cube(), angles=False)
    assert len(rep.edges) == 12
    assert all(len(f) == 2 for f in rep.edge_facets)  # each cube edge bounds 2 facets
    assert all(len(f) == 3 for f in rep.vertex_facets) and all(len(e) == 3 for e in rep.vertex_edges)
    assert rep.containing_dimension.tolist() == [0] * 8
    assert rep.vertex_feature_dim.tolist() == [2] * 8
    for f, (o, p, q) in enumerate(rep.facet_frames.tolist()):
        assert {o, p, q} <= set(QUADS[f])
        pts = [CUBE_V[k] for k in (o, p, q)]
        assert exact.cross(exact.sub(pts[1], pts[0]), exact.sub(pts[2], pts[0])) != (0, 0, 0)


def test_containing_dimension_of_arbitrary_points() -> None:
    rep = validate(cube(), angles=False)
    F = Fraction
    assert containing_dimension(rep, (F(1), F(1), F(1))) == 0
    assert containing_dimension(rep, (F(1, 3), F(0), F(0))) == 1
    assert containing_dimension(rep, (F(1, 3), F(2, 7), F(1))) == 2
    assert containing_dimension(rep, (F(1, 3), F(2, 7), F(1, 2))) == 3
    assert containing_dimension(rep, (F(2), F(0), F(0))) == 3


# ----------------------------------------------------------------------------- stage 1-2


@pytest.mark.parametrize("bad", [math.nan, math.inf, 2.0**101])
def test_bad_coordinate_names_vertex_and_axis(bad: float) -> None:
    plc = cube()
    plc.vertices[5, 2] = bad
    with pytest.raises(CoordinateError, match=r"vertex 5 coordinate 2"):
        validate(plc)


def test_coordinate_at_the_limit_is_accepted() -> None:
    plc = cube()
    plc.vertices *= 2.0**99
    assert validate(plc, volume=True, angles=False).ok


def test_invalid_index() -> None:
    with pytest.raises(InvalidIndexError, match=r"facet 6 polygon 0 refers to vertex 9"):
        validate(cube(extra_f=[[(0, 1, 9)]]))


def test_duplicate_vertices_named() -> None:
    with pytest.raises(DuplicateVertexError, match=r"vertices 2 and 8 have the same"):
        validate(cube(extra_v=[(1, 1, 0)]))


def test_negative_zero_is_a_duplicate() -> None:
    with pytest.raises(DuplicateVertexError, match=r"vertices 0 and 8"):
        validate(cube(extra_v=[(-0.0, 0.0, -0.0)]))


def test_zero_length_segment_and_side() -> None:
    with pytest.raises(ZeroLengthEdgeError, match=r"segment 0 has both ends at vertex 3"):
        validate(cube(segments=[(3, 3)]))
    with pytest.raises(ZeroLengthEdgeError, match=r"facet 6 polygon 0 .* position 1"):
        validate(cube(extra_f=[[(0, 2, 2, 6)]]))


def test_duplicated_facet_and_segment() -> None:
    with pytest.raises(DuplicateFacetError, match=r"facets 1 and 6"):
        validate(cube(extra_f=[[(5, 6, 7, 4)]]))
    with pytest.raises(DuplicateFacetError, match=r"segments 0 and 1"):
        validate(cube(segments=[(0, 6), (6, 0)]))


def test_collect_mode_gathers_all_errors_of_a_stage() -> None:
    plc = cube(extra_v=[(1, 1, 0), (0, 0, 1)])
    rep = validate(plc, raise_errors=False)
    assert not rep.ok and [type(e) for e in rep.errors] == [DuplicateVertexError] * 2


# ----------------------------------------------------------------------------- stage 3


def test_non_planar_facet_names_vertex_and_sign() -> None:
    plc = cube()
    plc.vertices[6, 2] = 1.0 + 2.0**-30  # lifts one corner of the top face
    with pytest.raises(NonPlanarFacetError, match=r"facet [134] is not planar: vertex \d "
                                                  r"has orient3d = [+-]1"):
        validate(plc)


def test_split_nonplanar_gives_planar_triangles() -> None:
    plc = cube()
    plc.vertices[6, 2] = 1.0 + 2.0**-30
    rep = validate(plc, split_nonplanar=True, volume=True)
    assert rep.ok and set(rep.split_facets) == {1}  # only the top face leaves its plane
    assert all(len(v) == 2 for v in rep.split_facets.values())
    assert len(rep.plc.facets) == 7
    for f in rep.plc.facets:  # every facet of the result is exactly planar
        assert len(f.polygons[0]) <= 4
    assert validate(rep.plc, volume=True, angles=False).ok


def test_split_nonplanar_nonconvex_polygon_by_ear_clipping() -> None:
    # an L-shaped hexagon with one vertex lifted: a fan from vertex 0 would leave the polygon
    v = [(0, 0, 0), (2, 0, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0.5), (0, 2, 0)]
    plc = PLC(dim=3, vertices=np.array(v, dtype=np.float64),
              facets=[Facet(polygons=[np.arange(6)])])
    rep = validate(plc, split_nonplanar=True, angles=False)
    assert rep.ok and len(rep.split_facets[0]) == 4


def test_degenerate_facets() -> None:
    with pytest.raises(DegenerateFacetError, match=r"facet 6 has 2 distinct vertices"):
        validate(cube(extra_f=[[(0, 6)]]))
    with pytest.raises(DegenerateFacetError, match=r"facet 0: all 3 vertices are collinear"):
        validate(tri_plc([(0, 0, 0), (1, 1, 1), (3, 3, 3)], [(0, 1, 2)]))


# ----------------------------------------------------------------------------- stage 4


def test_piercing_triangles() -> None:
    v = [(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, -1), (1, 1, 1), (3, 3, 0.5)]
    with pytest.raises(IntersectionError, match=r"edge \((3, 4|1, 2)\) crosses facet [01]"):
        validate(tri_plc(v, [(0, 1, 2), (3, 4, 5)]))
    rep = validate(tri_plc(v, [(0, 1, 2), (3, 4, 5)]), raise_errors=False)
    assert {str(e).split(" at ")[0] for e in rep.errors} == {
        "edge (3, 4) crosses facet 0", "edge (1, 2) crosses facet 1"}


def test_triangles_touching_in_a_shared_vertex_are_fine() -> None:
    v = [(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 1), (2, 1, 1)]
    assert validate(tri_plc(v, [(0, 1, 2), (0, 3, 4)]), angles=False).ok


def test_vertex_inside_facet_not_part_of_it() -> None:
    v = [(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 0), (1, 1, 3), (2, 1, 3)]
    with pytest.raises(IntersectionError, match=r"vertex 3 lies inside facet 0"):
        validate(tri_plc(v, [(0, 1, 2), (3, 4, 5)]))


def test_vertex_inside_facet_as_its_one_vertex_polygon_is_fine() -> None:
    v = [(0, 0, 0), (4, 0, 0), (0, 4, 0), (1, 1, 0), (1, 1, 3), (2, 1, 3)]
    plc = tri_plc(v, [(0, 1, 2), (3, 4, 5)])
    plc.facets[0].polygons.append(np.array([3]))
    assert validate(plc, angles=False).ok


def test_t_junction_vertex_on_edge() -> None:
    v = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (1, 0, 0), (1, -1, 1), (2, -1, 1)]
    with pytest.raises(IntersectionError, match=r"vertex 3 lies in the interior of edge \(0, 1\)"):
        validate(tri_plc(v, [(0, 1, 2), (3, 4, 5)]))


def test_segment_through_vertex_2d() -> None:
    plc = PLC(dim=2, vertices=np.array([[0, 0], [2, 2], [1, 1], [3, 0]], dtype=np.float64),
              segments=np.array([[0, 1], [2, 3]]))
    with pytest.raises(IntersectionError, match=r"vertex 2 lies in the interior of edge \(0, 1\)"):
        validate(plc)


def test_crossing_segments_2d_and_touching_ones() -> None:
    v = np.array([[0, 0], [2, 2], [0, 2], [2, 0], [3, 3]], dtype=np.float64)
    with pytest.raises(IntersectionError, match=r"edges \(0, 1\) and \(2, 3\) cross"):
        validate(PLC(dim=2, vertices=v, segments=np.array([[0, 1], [2, 3]])))
    assert validate(PLC(dim=2, vertices=v, segments=np.array([[0, 1], [1, 4]])), angles=False).ok


def test_overlapping_collinear_edges_sharing_a_vertex() -> None:
    v = np.array([[0, 0], [2, 0], [1, 0.0]], dtype=np.float64)
    with pytest.raises(IntersectionError):  # vertex 2 inside (0, 1), and an overlap
        validate(PLC(dim=2, vertices=v, segments=np.array([[0, 1], [0, 2]])))


def test_chord_through_facet_interior() -> None:
    plc = cube(segments=[(4, 6)])  # the top face's diagonal, not an edge of that facet
    with pytest.raises(IntersectionError, match=r"edge \(4, 6\) runs through the interior "
                                                r"of facet 1"):
        validate(plc)
    plc.facets[1].polygons.append(np.array([4, 6]))  # made part of the facet: fine
    assert validate(plc, volume=True, angles=False).ok


def test_facet_with_hole_vertex_in_hole_is_outside() -> None:
    """A square annulus (Figure 8's face): the hole point carves the inner square, so a
    feature crossing the hole does not meet the facet; crossing the ring does."""
    v = [(0, 0, 0), (4, 0, 0), (4, 4, 0), (0, 4, 0), (1, 1, 0), (3, 1, 0), (3, 3, 0), (1, 3, 0),
         (2, 2, -1), (2, 2, 1), (0.5, 0.5, -1), (0.5, 0.5, 1)]
    ring = Facet(polygons=[np.array([0, 1, 2, 3]), np.array([4, 5, 6, 7])],
                 holes=np.array([[2.0, 2.0, 0.0]]))
    through_hole = PLC(dim=3, vertices=np.array(v, dtype=np.float64), facets=[ring],
                       segments=np.array([[8, 9]]))
    assert validate(through_hole, angles=False).ok
    no_hole = PLC(dim=3, vertices=np.array(v, dtype=np.float64),
                  facets=[Facet(polygons=ring.polygons)], segments=np.array([[8, 9]]))
    with pytest.raises(IntersectionError, match=r"edge \(8, 9\) crosses facet 0"):
        validate(no_hole)
    through_ring = PLC(dim=3, vertices=np.array(v, dtype=np.float64), facets=[ring],
                       segments=np.array([[10, 11]]))
    with pytest.raises(IntersectionError, match=r"edge \(10, 11\) crosses facet 0"):
        validate(through_ring)


# ----------------------------------------------------------------------------- stage 5


def test_open_boundary_only_for_volumes() -> None:
    plc = cube(drop=1)
    assert validate(plc, angles=False).ok
    with pytest.raises(OpenBoundaryError, match=r"edge \(4, 5\) bounds 1 facet"):
        validate(plc, volume=True)


def test_internal_facet_needs_multi_region() -> None:
    v = list(CUBE_V) + [(0, 0, 0.5), (1, 0, 0.5), (1, 1, 0.5), (0, 1, 0.5)]
    bottom, top = (0, 3, 2, 1), (4, 5, 6, 7)
    sides = []
    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0)):
        sides += [(a, b, b + 8, a + 8), (a + 8, b + 8, b + 4, a + 4)]
    plc = PLC(dim=3, vertices=np.array(v, dtype=np.float64),
              facets=[Facet(polygons=[np.array(q)]) for q in [bottom, top, *sides,
                                                                 (8, 9, 10, 11)]])
    with pytest.raises(OpenBoundaryError, match="3 facet"):
        validate(plc, volume=True)
    assert validate(plc, volume=True, multi_region=True, angles=False).ok


# ----------------------------------------------------------------------------- exact kernel


dyadic = st.integers(-8, 8).map(lambda k: k / 4.0)
tiny = st.floats(-1.0, 1.0, allow_nan=False, width=64)
pt = st.tuples(st.one_of(dyadic, tiny), st.one_of(dyadic, tiny), st.one_of(dyadic, tiny))


@given(st.lists(pt, min_size=4, max_size=4))
def test_integer_kernel_matches_fraction_oracle(ps: list) -> None:
    arr = np.array(ps, dtype=np.float64)
    ints, _ = _to_ints(arr)
    assert orient3d(*ints) == exact.orient3d(*ps)


@given(st.lists(pt, min_size=3, max_size=3), st.floats(-1, 1), st.floats(-1, 1))
def test_filtered_orient3d_never_wrong(ps: list, s: float, t: float) -> None:
    a, b, c = (np.array(p) for p in ps)
    d = a + s * (b - a) + t * (c - a)  # nearly (or exactly) coplanar: the hard cases
    rows = [np.array([x]) for x in (a, b, c, d)]
    got = int(orient3d_filtered(*rows)[0])
    assert got == 0 or got == exact.orient3d(tuple(a), tuple(b), tuple(c), tuple(d))


def test_filtered_orient3d_certifies_clear_cases() -> None:
    a, b, c, d = (np.array([x]) for x in ([0.0, 0, 0], [1.0, 0, 0], [0.0, 1, 0], [0.0, 0, 1]))
    assert orient3d_filtered(a, b, c, d).tolist() == [1]


boxes = st.lists(st.tuples(pt, st.tuples(st.floats(0, 0.5), st.floats(0, 0.5), st.floats(0, 0.5))),
                 min_size=1, max_size=25)


@given(boxes, boxes)
def test_box_pairs_is_exactly_brute_force(a: list, b: list) -> None:
    lo_a = np.array([p for p, _ in a])
    hi_a = lo_a + np.array([e for _, e in a])
    lo_b = np.array([p for p, _ in b])
    hi_b = lo_b + np.array([e for _, e in b])
    pa, pb = box_pairs(lo_a, hi_a, lo_b, hi_b)
    want = {(i, j) for i in range(len(a)) for j in range(len(b))
            if np.all(lo_a[i] <= hi_b[j]) and np.all(lo_b[j] <= hi_a[i])}
    assert set(zip(pa.tolist(), pb.tolist())) == want and len(pa) == len(want)


# ----------------------------------------------------------------------------- angles


def test_wedge_angle_violates_theorem_5_2() -> None:
    """A triangular prism whose two long quads meet at a 10-degree dihedral angle."""
    t = math.tan(math.radians(10.0))
    v = [(0, 0, 0), (1, 0, 0), (1, t, 1), (0, t, 1), (1, 0, 1), (0, 0, 1)]
    facets = [(0, 1, 2, 3), (0, 1, 4, 5), (2, 3, 5, 4), (0, 3, 5), (1, 4, 2)]
    plc = PLC(dim=3, vertices=np.array(v, dtype=np.float64),
              facets=[Facet(polygons=[np.array(f)]) for f in facets])
    rep = validate(plc, volume=True)
    assert rep.ok and rep.angles is not None
    assert rep.angles.min_dihedral == pytest.approx(10.0, abs=1e-9)
    assert not rep.satisfies_theorem_5_2
    assert any("dihedral" in s for s in rep.angles.violations)


def test_segment_facet_angle_threshold() -> None:
    """A segment leaving a square at a known angle phi to its plane, at a corner."""
    def plc_for(deg: float) -> PLC:
        r = math.radians(deg)  # leaves the corner over the square's diagonal
        c = math.cos(r) / math.sqrt(2.0)
        v = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (c, c, math.sin(r))]
        return PLC(dim=3, vertices=np.array(v, dtype=np.float64),
                   facets=[Facet(polygons=[np.array([0, 1, 2, 3])])], segments=[[0, 4]])

    low = validate(plc_for(PHI_SEGMENT_FACET - 1))
    high = validate(plc_for(PHI_SEGMENT_FACET + 1))
    assert low.angles.min_segment_facet == pytest.approx(PHI_SEGMENT_FACET - 1, abs=1e-6)
    assert high.angles.min_segment_facet == pytest.approx(PHI_SEGMENT_FACET + 1, abs=1e-6)
    assert not low.satisfies_theorem_5_2 and high.satisfies_theorem_5_2
