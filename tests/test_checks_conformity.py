"""Tests of harness.checks.conformity: conforming meshes pass; a missing subsegment, an input
vertex absent from the mesh, a hole in a face and a boundary vertex one ulp off its face fail,
with the input edge or facet named in the witness."""

from __future__ import annotations

import numpy as np

from harness.checks import check_conformity
from harness.checks.samples import cube_grid, cube_plc, square_grid, square_plc
from harness.mesh import Mesh
from harness.plc import PLC, Facet


def test_square_and_cube_grids_conform() -> None:
    for mesh, plc in [(square_grid(3), square_plc()), (square_grid(2), square_plc(k=2)),
                      (cube_grid(1), cube_plc()), (cube_grid(3), cube_plc())]:
        r = check_conformity(mesh, plc)
        assert r.passed, r.message


def test_no_plc_is_not_applicable() -> None:
    r = check_conformity(square_grid(1))
    assert not r.applicable


def _square_with_diagonal() -> PLC:
    p = square_plc()
    p.segments = np.vstack([p.segments, [[0, 2]]])  # (0,0)-(1,1)
    return p


def test_missing_subsegment_fails_with_the_segment() -> None:
    V = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    along = Mesh(V, np.array([[0, 1, 2], [0, 2, 3]]))
    across = Mesh(V, np.array([[0, 1, 3], [1, 2, 3]]))
    assert check_conformity(along, _square_with_diagonal()).passed
    r = check_conformity(across, _square_with_diagonal())
    assert not r.passed
    (w,) = r.witness["edges"]
    assert w["input_vertices"] == [0, 2] and w["covered_chain"] == [0]


def test_segment_split_by_mesh_vertices_conforms() -> None:
    # the diagonal of a 2x2 grid is covered by two mesh edges through the centre
    r = check_conformity(square_grid(2), _square_with_diagonal())
    assert r.passed, r.message
    assert r.metrics["subsegments"] == 4 * 2 + 2


def test_input_vertex_missing_from_the_mesh() -> None:
    p = square_plc()
    p.vertices = np.vstack([p.vertices, [[0.25, 0.5], [0.75, 0.5]]])
    p.segments = np.vstack([p.segments, [[4, 5]]])
    r = check_conformity(square_grid(2), p)
    assert not r.passed
    assert "input vertex 4" in r.witness["edges"][0]["reason"]


def test_hole_in_a_face_fails() -> None:
    m = cube_grid(2)
    m.cells = m.cells[1:]  # the first tet has a triangle on the cube's boundary
    r = check_conformity(m, cube_plc())
    assert not r.passed
    (w,) = r.witness["facets"]
    assert 0 < w["covered_fraction"] < 1
    assert w["free_edges_inside_facet"]


def test_vertex_one_ulp_off_its_face_fails() -> None:
    m = cube_grid(2)
    # the centre of the face x = 1 moved outwards by one ulp
    k = int(np.nonzero((m.vertices == [1.0, 0.5, 0.5]).all(axis=1))[0][0])
    m.vertices[k, 0] = np.nextafter(1.0, 2.0)
    r = check_conformity(m, cube_plc())
    assert not r.passed
    assert [w["facet"] for w in r.witness["facets"]] == [1]  # facet 1 is x = 1
    assert r.witness["facets"][0]["vertices_off_plane_by_rounding"] == 1
    assert "by rounding" in r.message


def test_vertex_one_ulp_off_a_segment_fails() -> None:
    m = square_grid(2)
    k = int(np.nonzero((m.vertices == [0.5, 0.0]).all(axis=1))[0][0])
    m.vertices[k, 1] = -(2.0**-1074)
    r = check_conformity(m, square_plc())
    assert not r.passed
    assert r.witness["edges"][0]["input_vertices"] == [0, 1]


def test_exact_vertices_take_precedence_over_rounded_ones() -> None:
    from fractions import Fraction

    m = square_grid(2)
    exact = [tuple(Fraction(float(x)) for x in v) for v in m.vertices]
    k = int(np.nonzero((m.vertices == [0.5, 0.0]).all(axis=1))[0][0])
    exact[k] = (Fraction(1, 2), Fraction(1, 3**40))  # rounds to (0.5, tiny) but is off
    m.exact_vertices = exact
    assert not check_conformity(m, square_plc()).passed


def test_facet_with_a_hole_is_covered_only_outside_the_hole() -> None:
    # the face z = 0 of a 4x4x4 box with a square window [1,3]^2 in it (hole point inside)
    m = cube_grid(4, size=4.0)
    p = cube_plc(size=4.0)
    win = np.array([[1, 1, 0], [3, 1, 0], [3, 3, 0], [1, 3, 0]], float)
    p.vertices = np.vstack([p.vertices, win])
    bottom = [0, 2, 6, 4]  # x = 4a, y = 2b, z = c: the z = 0 face
    p.facets[4] = Facet([np.asarray(bottom), np.arange(8, 12)], holes=np.array([[2.0, 2.0, 0.0]]))
    r = check_conformity(m, p)
    # the mesh triangulates the whole face; the triangles in the window are not on the facet
    # (their centroids are in the hole), the others cover exactly its area 12, and the
    # window's edges are unions of mesh edges
    assert r.passed, r.message
    tri = r.metrics["facet_triangles"]
    assert tri == 6 * 32 - 8  # 32 triangles per face, 8 of them in the window


def test_facet_window_not_respected_by_the_mesh_fails() -> None:
    # the same window, but off the grid lines: its edges are not mesh edges
    m = cube_grid(4, size=4.0)
    p = cube_plc(size=4.0)
    win = np.array([[1.5, 1, 0], [3, 1, 0], [3, 3, 0], [1.5, 3, 0]], float)
    p.vertices = np.vstack([p.vertices, win])
    p.facets[4] = Facet([np.asarray([0, 2, 6, 4]), np.arange(8, 12)],
                        holes=np.array([[2.0, 2.0, 0.0]]))
    r = check_conformity(m, p)
    assert not r.passed
    assert r.metrics["input_edges_not_covered"] >= 1


def test_rounded_steiner_point_is_a_near_miss_not_a_gap() -> None:
    # a slanted segment (0,0)-(1,3) split at its rounded midpoint-like point t = 1/3
    V = np.array([[0.0, 0], [1, 0], [1, 3], [0, 3], [1 / 3, 1.0]])
    p = PLC(dim=2, vertices=V[:4], segments=np.array([[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]]))
    from harness.checks.samples import orient_cells

    m = Mesh(V, orient_cells(V, [[0, 1, 4], [1, 2, 4], [0, 4, 3], [4, 2, 3]]))
    r = check_conformity(m, p)
    assert not r.passed  # (1/3, 1) rounded is not exactly on the segment
    (w,) = r.witness["edges"]
    assert w["input_vertices"] == [0, 2]
    assert w["covered_up_to_rounding"]["max_relative_deviation"] < 1e-15
    assert r.metrics["input_edges_covered_only_up_to_rounding"] == 1


def test_engine_labels_are_verified_not_trusted() -> None:
    # 2D: subsegments with the input segment ids; the square's boundary (segments 0..3)
    m, p = square_grid(2), square_plc()
    # mesh vertices: (i, j) -> 3 i + j; boundary pieces of the bottom side, segment 0
    m.edges = np.array([[0, 3], [3, 6]])
    m.edge_markers = np.array([0, 0])
    r = check_conformity(m, p)
    assert r.passed and r.metrics["labels_checked"] == 2
    m.edge_markers = np.array([0, 2])  # (3, 6) is not on segment 2 (the top side)
    r = check_conformity(m, p)
    assert not r.passed and r.witness["wrong_labels"]["edges"] == [
        {"edge": [3, 6], "segment": 2, "why": "not on the segment"}]
    m.edges, m.edge_markers = np.array([[0, 6]]), np.array([0])  # on the segment, not an edge
    assert check_conformity(m, p).witness["wrong_labels"]["edges"][0]["why"] == "not a mesh edge"
    # per-vertex labels: vertex 4 = (0.5, 0.5) is on no segment
    m.edges = m.edge_markers = None
    m.info["vertex_segment"] = [-1, -1, -1, 0, 1, -1, -1, -1, -1]
    r = check_conformity(m, p)
    assert [w["vertex"] for w in r.witness["wrong_labels"]["vertex_segment"]] == [4]


def test_engine_face_labels_are_verified() -> None:
    from harness.checks._context import CheckContext

    m, p = cube_grid(1), cube_plc()
    ctx = CheckContext(m, p)
    ft = ctx.facet_triangles()
    tris = np.concatenate([ctx.topology.facets[ft[k]["triangles"]] for k in sorted(ft)])
    marks = np.concatenate([[k] * len(ft[k]["triangles"]) for k in sorted(ft)])
    m.faces, m.face_markers = tris, marks
    assert check_conformity(m, p).passed
    m.face_markers = np.roll(marks, 2)  # every triangle named with another facet
    r = check_conformity(m, p)
    assert not r.passed and all(w["why"] == "not on the facet"
                                for w in r.witness["wrong_labels"]["faces"])
    m.face_markers = marks
    m.info["vertex_facet"] = [0] * 8  # the cube's corners are not all on facet 0
    r = check_conformity(m, p)
    assert len(r.witness["wrong_labels"]["vertex_facet"]) == 4


def _flapped_cube(apex: list) -> tuple[Mesh, PLC]:
    """The unit cube with a flap hinged on its edge x = y = 0 (vertices 0 and 1: the ids are
    4x + 2y + z), and the cube's six-tetrahedron mesh with the flap's apex as an unused vertex
    (the library keeps every input vertex, TetGen too)."""
    p = cube_plc()
    p.vertices = np.vstack([p.vertices, [apex]])
    p.facets.append(Facet([np.array([0, 1, 8])]))
    m = cube_grid(1)
    return Mesh(np.vstack([m.vertices, [apex]]), m.cells, dim=3), p


def test_a_flap_outside_the_domain_must_not_be_meshed() -> None:
    m, p = _flapped_cube([0.5, -0.75, -0.75])
    r = check_conformity(m, p)
    assert r.passed, r.message
    assert r.metrics["exterior_facets"] == 1 and r.metrics["exterior_edges"] == 2
    # a tetrahedron on the flap (outside the cube): the flap is not a facet of the domain
    bad = Mesh(np.vstack([m.vertices, [[-0.5, -1.0, 0.5]]]),
               np.vstack([m.cells, [[0, 1, 8, 9]]]), dim=3)
    r = check_conformity(bad, p)
    assert not r.passed and r.witness["facets"][0]["facet"] == 6


def test_a_flap_inside_the_domain_must_be_meshed() -> None:
    m, p = _flapped_cube([0.5, 0.25, 0.5])
    r = check_conformity(m, p)
    assert not r.passed and r.metrics["exterior_facets"] == 0
    assert [w["facet"] for w in r.witness["facets"]] == [6]
    assert len(r.witness["edges"]) == 2  # the flap's two free edges are not covered either
