"""The library's exact coplanar merge, ``incremesh.plc.merge_coplanar``.

It is a second implementation of ``harness.io``'s merge (``merge_coplanar=True`` when reading,
exact on integers): the two must agree facet for facet (polygons, hole points, markers, input
groups) on every surface of ``corpus/real``; then its own rules on small cases (exact
coplanarity, folds, markers, a pinched boundary, a ring's hole point), its error, and a mesh of
a merged input that keeps the input surface.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import incremesh
import incremesh.plc as ip
import numpy as np
import pytest
from _surfaces import CUBE_QUADS, CUBE_TRIS, CUBE_V, square_ring

import harness.io as hio
from harness.io.surface import _merge_coplanar

ROOT = Path(__file__).resolve().parents[1]
SURFACES = sorted(p.name for p in (ROOT / "corpus" / "real").iterdir()
                  if p.suffix.lower() in hio.SURFACE_EXTENSIONS)



def test_the_corpus_has_surfaces() -> None:
    assert len(SURFACES) >= 20, SURFACES  # the comparison below runs on the shipped files


@pytest.mark.parametrize("name", SURFACES)
def test_library_merge_equals_the_harness_merge(name: str) -> None:
    plc = hio.read(ROOT / "corpus" / "real" / name, merge_duplicates=True)
    v = np.asarray(plc.vertices, dtype=np.float64)
    assert np.all(np.isfinite(v)) and np.all(np.abs(v) <= 2.0**100)  # what both merge
    faces = [np.asarray(f.polygons[0]) for f in plc.facets]
    markers = np.asarray([f.marker for f in plc.facets])
    want, want_groups = _merge_coplanar(v, faces, markers)
    got = ip.merge_coplanar(plc)
    assert [g.tolist() for g in got.groups] == [list(g) for g in want_groups]
    assert len(got.facets) == len(want)
    for k, (a, b) in enumerate(zip(got.facets, want)):
        assert [p.tolist() for p in a.polygons] == [np.asarray(p).tolist() for p in b.polygons], k
        assert np.array_equal(np.asarray(a.holes).reshape(-1, 3),
                              np.asarray(b.holes, dtype=np.float64).reshape(-1, 3)), k
        assert a.marker == b.marker, k


def test_cube_merges_into_six_squares_and_meshes() -> None:
    m = ip.merge_coplanar(np.asarray(CUBE_V, dtype=np.float64), CUBE_TRIS)
    assert [g.tolist() for g in m.groups] == [[0, 1], [2, 3], [4, 5], [6, 7], [8, 9], [10, 11]]
    for f, q in zip(m.facets, CUBE_QUADS):
        assert len(f.polygons) == 1 and sorted(f.polygons[0].tolist()) == sorted(q)
        assert f.holes.shape == (0, 3)
    res = incremesh.mesh3d(m, max_radius_edge=2.0)
    assert res.complete
    # The merged squares' diagonals are no constraint any more: the mesh needs no segment
    # point on them, and the boundary still covers the six faces (total area 6, exactly
    # computed from the output triangles with rationals).
    V = [[Fraction(x) for x in p] for p in np.asarray(res.vertices).tolist()]
    area2 = Fraction(0)
    for a, b, c in np.asarray(res.triangles).tolist():
        u = [V[b][i] - V[a][i] for i in range(3)]
        w = [V[c][i] - V[a][i] for i in range(3)]
        n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        area2 += max(abs(x) for x in n)  # each triangle lies in an axis plane
    assert area2 == 12


def test_exact_coplanarity_markers_and_folds() -> None:
    v = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 2.0**-50)]
    assert len(ip.merge_coplanar(np.asarray(v), [(0, 1, 2), (1, 3, 2)]).facets) == 2
    v[3] = (1.0, 1.0, 0.0)
    m = ip.merge_coplanar(np.asarray(v), [(0, 1, 2), (1, 3, 2)])
    assert len(m.facets) == 1 and sorted(m.facets[0].polygons[0].tolist()) == [0, 1, 2, 3]
    assert len(ip.merge_coplanar(np.asarray(v), [(0, 1, 2), (1, 3, 2)],
                                 facet_markers=[1, 2]).facets) == 2
    # coplanar but on the same side of their common edge: a fold, kept
    f = [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 1.0, 0.0), (1.0, 2.0, 0.0)]
    assert len(ip.merge_coplanar(np.asarray(f), [(0, 1, 2), (0, 1, 3)]).facets) == 2
    # an edge of three triangles is never merged across
    f.append((1.0, -1.0, 0.0))
    assert len(ip.merge_coplanar(np.asarray(f), [(0, 1, 2), (0, 1, 3), (0, 1, 4)]).facets) == 3


def test_ring_gets_a_hole_point_inside_its_inner_loop() -> None:
    v, tris = square_ring()
    m = ip.merge_coplanar(np.asarray(v), tris)
    assert len(m.facets) == 1
    f = m.facets[0]
    assert [sorted(p.tolist()) for p in f.polygons] == [[0, 1, 2, 3], [4, 5, 6, 7]]
    (hx, hy, hz), = f.holes.tolist()
    assert 1 < hx < 3 and 1 < hy < 3 and hz == 0.0


def test_pinched_boundary_keeps_its_triangles() -> None:
    # Unit squares (cells) of one plane, each two triangles, edge-connected through a path of
    # cells, with two of them meeting at the vertex (2, 2) only: merged, the boundary would
    # pass that vertex twice (degree 4), so the loops are not unique and nothing merges.
    cells = [(1, 1), (0, 1), (0, 2), (0, 3), (1, 3), (2, 3), (2, 2)]
    v = [(float(x), float(y), 0.0) for x in range(4) for y in range(5)]
    vid = {(x, y): 5 * x + y for x in range(4) for y in range(5)}
    tris = []
    for x, y in cells:
        a, b, c, d = vid[x, y], vid[x + 1, y], vid[x + 1, y + 1], vid[x, y + 1]
        tris += [(a, b, c), (a, c, d)]
    m = ip.merge_coplanar(np.asarray(v), tris)
    assert [g.tolist() for g in m.groups] == [[k] for k in range(len(tris))]
    faces = [np.asarray(t) for t in tris]
    assert len(_merge_coplanar(np.asarray(v), faces, np.zeros(len(tris), dtype=np.int64))[0]) == 14
    # without the cell (2, 2) the rest is one facet (a simple polygon)
    m2 = ip.merge_coplanar(np.asarray(v), tris[:-2])
    assert len(m2.facets) == 1 and len(m2.facets[0].polygons[0]) == 14


def test_bad_index_names_the_facet() -> None:
    with pytest.raises(ip.BadIndexError, match=r"facet 1, polygon 0: vertex index 9"):
        ip.merge_coplanar(np.asarray(CUBE_V, dtype=np.float64), [(0, 1, 2), (0, 2, 9)])


def test_bad_shapes_are_refused_by_name() -> None:
    with pytest.raises(ValueError, match=r"vertices must be an \(n, 3\) array"):
        ip.merge_coplanar(np.zeros((4, 2)), [(0, 1, 2)])
    with pytest.raises(ValueError, match="1 facet markers for 2 facets"):
        ip.merge_coplanar(np.asarray(CUBE_V, dtype=np.float64), CUBE_TRIS[:2], facet_markers=[0])
    with pytest.raises(ValueError, match="facet 1 has marker 4294967296"):
        ip.merge_coplanar(np.asarray(CUBE_V, dtype=np.float64), CUBE_TRIS[:2], facet_markers=[0, 2**32])
    plc2d = hio.read(ROOT / "corpus" / "real" / "ours__gear.poly")
    assert plc2d.dim == 2
    with pytest.raises(ValueError, match="the PLC is 2D"):
        ip.merge_coplanar(plc2d)


def _hole_in_square(tri: list[tuple[float, float, float]]) -> tuple[np.ndarray, list]:
    """The plane z = 0 between the square [-10, 10]^2 and the triangle ``tri`` (a hole),
    triangulated in seven triangles (which side of A-C the chain A-B-C bends to decides how)."""
    v = np.asarray(tri + [(-10.0, -10.0, 0.0), (10.0, -10.0, 0.0), (10.0, 10.0, 0.0),
                          (-10.0, 10.0, 0.0)])
    a, b, c, q0, q1, q2, q3 = range(7)
    (ax, ay), (bx, by), (cx, cy) = ((Fraction(p[0]), Fraction(p[1])) for p in tri)
    if (cx - ax) * (by - ay) - (cy - ay) * (bx - ax) > 0:  # B left of A -> C: the chain is above
        tris = [(a, b, q3), (b, c, q2), (b, q2, q3), (a, c, q0), (c, q1, q0), (a, q3, q0), (c, q1, q2)]
    else:
        tris = [(a, c, q3), (c, q2, q3), (a, b, q0), (b, c, q1), (b, q1, q0), (a, q3, q0), (c, q1, q2)]
    return v, tris


def test_a_rounded_hole_point_outside_its_ear_merges_nothing() -> None:
    """The hole of a merged facet needs a point strictly inside it; for a sliver hole the
    rounded centroid of its only ear falls outside the sliver (checked exactly here), so both
    merges keep the seven triangles; a fat hole merges into one facet with its centroid."""
    from harness.plc import PLC, Facet
    from harness.validate import validate

    sliver = [(0.0, 0.0, 0.0), (0.7015463661686019, 0.49881328342874187, 0.0),
              (3.6948674738744653, 2.6271235450094905, 0.0)]
    h = [Fraction(sum(x) / 3.0) for x in zip(*[np.asarray(p) for p in sliver])]
    P = [(Fraction(p[0]), Fraction(p[1])) for p in sliver]

    def side(p: tuple, q: tuple) -> int:
        d = (q[0] - p[0]) * (h[1] - p[1]) - (q[1] - p[1]) * (h[0] - p[0])
        return (d > 0) - (d < 0)

    assert len({side(P[k], P[(k + 1) % 3]) for k in range(3)}) > 1  # not strictly inside
    for tri, n_facets in ((sliver, 7), ([(0.0, 0.0, 0.0), (1.0, 0.6, 0.0), (3.0, 1.0, 0.0)], 1)):
        v, tris = _hole_in_square(tri)
        assert validate(PLC(dim=3, vertices=v, facets=[Facet(polygons=[np.asarray(t)]) for t in tris]),
                        angles=False).ok
        got = ip.merge_coplanar(v, tris)
        want = _merge_coplanar(v, [np.asarray(t) for t in tris], np.zeros(7, dtype=np.int64))[0]
        assert len(got.facets) == len(want) == n_facets
    assert got.facets[0].holes.tolist() == [[4.0 / 3.0, 1.6 / 3.0, 0.0]]


def _mesh_arrays(res: incremesh.Mesh3DResult) -> list[np.ndarray]:
    return [np.asarray(getattr(res, k)) for k in ("vertices", "tetrahedra", "triangles",
                                                   "triangle_facet", "triangle_marker")]


def test_mesh3d_reads_the_merge_rows_as_it_would_read_the_facets() -> None:
    # mesh3d takes a MergedPLC's compressed rows without building its facet list; the mesh is
    # the one the list gives, and the one of the same facets passed as plain lists.
    markers = [10 + k // 2 for k in range(len(CUBE_TRIS))]  # one marker per square
    v = np.asarray(CUBE_V, dtype=np.float64)
    m = ip.merge_coplanar(v, CUBE_TRIS, facet_markers=markers)
    by_rows = incremesh.mesh3d(m, max_radius_edge=2.0, max_volume=0.05)
    assert m._facets is None  # the rows were read, the list was never built
    plain = incremesh.mesh3d(v, [[p.tolist() for p in f.polygons] for f in m.facets],
                             facet_markers=[f.marker for f in m.facets], max_radius_edge=2.0,
                             max_volume=0.05)
    by_list = incremesh.mesh3d(m, max_radius_edge=2.0, max_volume=0.05)  # m.facets built now
    assert sorted(set(np.asarray(by_rows.triangle_marker).tolist())) == list(range(10, 16))
    for a, b, c in zip(_mesh_arrays(by_rows), _mesh_arrays(by_list), _mesh_arrays(plain)):
        assert np.array_equal(a, b) and np.array_equal(a, c)
    # Once built, the list is what mesh3d reads: a change to it shows in the mesh.
    m.facets[0].marker = 99
    changed = incremesh.mesh3d(m, max_radius_edge=2.0, max_volume=0.05)
    got = np.asarray(changed.triangle_marker)
    want = np.where(np.asarray(by_rows.triangle_facet) == 0, 99, np.asarray(by_rows.triangle_marker))
    assert np.array_equal(got, want) and 99 in got.tolist()
