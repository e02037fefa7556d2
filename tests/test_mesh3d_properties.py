"""The 3D mesher's promises on named inputs, decided exactly (tests/mesh3d_oracle.py).

Each input is meshed by ``incremesh.mesh3d`` through the harness adapter and must be, exactly:
complete, valid, conforming, Delaunay (open balls, exact positions), within the quality and
volume bounds on every tetrahedron not excused by a small input angle, of the domain's exact
volume, with each facet's own 2D mesh equal to the 3D mesh's triangles on it. The inputs:
the paper's Figure 8 (the cube with a pyramid removed: a square-annulus facet), the cube,
grids of cubes (cospherical vertices, internal facets, one region per cube), the
square-annulus slab, two boxes sharing a face (an internal facet, two regions with their own
attribute and volume bound), slanted facets (facet points off every coordinate plane), a cube
with a holed facet, free segments and isolated vertices, and the square face of Figure 5
(cocircular points that a 2D and a 3D mesh could triangulate differently).
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

import incremesh
import numpy as np
import pytest

from harness.compare.base import Bounds
from harness.generators.families3d import (
    PLCBuilder,
    annulus_slab,
    cube_grid,
    cube_minus_pyramid,
    octahedron,
    ramp,
    sheared_box,
    tetrahedron,
    unit_cube,
)
from harness.plc import PLC
from tests import mesh3d_oracle as O

F = Fraction


def _cube_facets(b: PLCBuilder, lo: tuple, hi: tuple, skip: tuple = ()) -> None:
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    c = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    for k, quad in enumerate(
        ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5))
    ):
        if k not in skip:
            b.facet([[c[i] for i in quad]], marker=k + 1)


def two_boxes() -> PLC:
    """[0,1]^3 and [1,2]x[0,1]^2 sharing the facet x = 1; region 1 (attribute 1, volume bound
    1/128) and region 2 (attribute 2, no bound of its own)."""
    b = PLCBuilder()
    _cube_facets(b, (0, 0, 0), (1, 1, 1))
    _cube_facets(b, (1, 0, 0), (2, 1, 1), skip=(4,))  # its x = 1 side is the first box's
    b.region((F(1, 2), F(1, 2), F(1, 2)), 1.0, 1 / 128)
    b.region((F(3, 2), F(1, 2), F(1, 2)), 2.0)
    return b.build("two_boxes")


def two_boxes_region(c: tuple) -> tuple[float, Fraction | None]:
    return (1.0, F(1, 128)) if c[0] < 1 else (2.0, None)


def _square(z: Fraction, lo: Fraction, hi: Fraction) -> list:
    return [(lo, lo, z), (hi, lo, z), (hi, hi, z), (lo, hi, z)]


def cube_with_holed_facet() -> PLC:
    """The unit cube with a floating internal facet [1/4, 3/4]^2 at z = 1/2 that has a square
    hole [3/8, 5/8]^2 (inner loop and hole point): the hole must stay unconstrained."""
    b = PLCBuilder()
    _cube_facets(b, (0, 0, 0), (1, 1, 1))
    h = F(1, 2)
    b.facet(
        [_square(h, F(1, 4), F(3, 4)), _square(h, F(3, 8), F(5, 8))[::-1]],
        holes=[(h, h, h)],
        marker=9,
    )
    return b.build("cube_holed_facet")


def cube_with_free_features() -> PLC:
    """The unit cube with a free segment through its volume, a free vertex, an isolated vertex
    in the top facet and an edge inside the bottom facet (TetGen's 1- and 2-vertex polygons)."""
    b = PLCBuilder()
    _cube_facets(b, (0, 0, 0), (1, 1, 1))
    b.facets[1].polygons.append(_ids(b, [(F(1, 2), F(5, 8), 1)]))  # top: an isolated vertex
    b.facets[0].polygons.append(_ids(b, [(F(1, 4), F(1, 2), 0), (F(3, 4), F(3, 8), 0)]))  # an edge
    p, q = b.vertex((F(1, 4), F(1, 4), F(1, 4))), b.vertex((F(5, 8), F(3, 4), F(3, 4)))
    b.vertex((F(3, 4), F(1, 4), F(5, 8)))  # a free vertex, in no facet and no segment
    plc = b.build("cube_free_features")
    plc.segments = np.array([[p, q]], dtype=np.int64)
    return plc


def _ids(b: PLCBuilder, pts: list) -> np.ndarray:
    return np.array([b.vertex(p) for p in pts], dtype=np.int64)


def figure5_square_face() -> PLC:
    """Figure 5: a square facet whose points are cocircular in groups of four. The unit cube with
    an internal square facet [1/4, 3/4]^2 at z = 1/2 carrying a 3 x 3 grid of isolated vertices:
    each small square's corners are cocircular, so the facet's 2D mesh and the 3D mesh could
    triangulate them differently unless points enter both in the same order (Section 4.2)."""
    b = PLCBuilder()
    _cube_facets(b, (0, 0, 0), (1, 1, 1))
    h = F(1, 2)
    b.facet([_square(h, F(1, 4), F(3, 4))], marker=9)
    grid = [F(3, 8), F(1, 2), F(5, 8)]
    b.facets[-1].polygons += [_ids(b, [(x, y, h)]) for x in grid for y in grid]
    return b.build("figure5_square_face")


def cube_grid_region(k: int, size: int = 1) -> Callable[[tuple], tuple[float, Fraction | None]]:
    h = F(size, k)

    def region_of(c: tuple) -> tuple[float, Fraction | None]:
        i, j, m = (int(x // h) for x in c)
        return float((i * k + j) * k + m), None

    return region_of


Q = 2.0  # TetGen's default radius-edge bound
CASES = [
    # name, builder, bounds, exact volume, region check
    ("figure8_cube_minus_pyramid", cube_minus_pyramid, Bounds(Q, 1 / 64), F(23, 24), None),
    ("figure8_conforming_only", cube_minus_pyramid, Bounds(None), F(23, 24), None),
    ("cube", unit_cube, Bounds(Q, 1 / 64), F(1), None),
    ("cube_grid_2", lambda: cube_grid(2), Bounds(Q, 1 / 128), F(1), cube_grid_region(2)),
    ("cube_grid_4", lambda: cube_grid(4), Bounds(Q), F(1), cube_grid_region(4)),
    ("annulus_slab", annulus_slab, Bounds(Q, 1 / 256), F(1, 4), None),
    ("two_boxes_sharing_a_face", two_boxes, Bounds(Q, 1 / 32), F(2), two_boxes_region),
    ("slanted_tetrahedron", tetrahedron, Bounds(Q, 1 / 600), F(1, 6), None),
    ("slanted_octahedron", octahedron, Bounds(Q, 1 / 150), F(4, 3), None),
    ("slanted_sheared_box", sheared_box, Bounds(Q, 1 / 100), F(1), None),
    ("slanted_ramp", ramp, Bounds(Q, 1 / 100), F(3, 4), None),
    ("cube_with_holed_facet", cube_with_holed_facet, Bounds(Q, 1 / 64), F(1), None),
    ("free_segment_and_isolated_vertices", cube_with_free_features, Bounds(Q, 1 / 64), F(1), None),
    ("figure5_square_face", figure5_square_face, Bounds(Q, 1 / 64), F(1), None),
]
SLANTED = {"slanted_tetrahedron", "slanted_octahedron", "slanted_sheared_box", "slanted_ramp"}


@pytest.mark.parametrize("name,build,bounds,volume,region_of", CASES, ids=[c[0] for c in CASES])
def test_named_input_meets_every_promise(
    name: str, build: Callable[[], PLC], bounds: Bounds, volume: Fraction, region_of: object
) -> None:
    plc = build()
    mesh = O.mesh3d(plc, bounds)
    assert O.mesh_problems(plc, bounds, volume, region_of=region_of, mesh=mesh) == []  # type: ignore[arg-type]
    if name in SLANTED:  # facets off the coordinate planes were refined with exact facet points
        assert mesh.info["stats"]["face_vertices"] > 0


@pytest.mark.sanitizer_subset
def test_cube_meets_every_promise_small() -> None:
    plc = unit_cube()
    assert O.mesh_problems(plc, Bounds(Q, 1 / 8), F(1)) == []


def test_named_inputs_are_valid_plcs() -> None:
    # the inputs themselves, by the harness's independent validator (closed where they should be)
    from harness.validate import validate

    for name, build, *_ in CASES:
        plc = build()
        closed = name not in (
            "cube_with_holed_facet",
            "figure5_square_face",
            "two_boxes_sharing_a_face",
            "free_segment_and_isolated_vertices",
        ) and not name.startswith("cube_grid")
        validate(plc, volume=closed)


def test_the_domain_boundary_is_the_input_facets_on_a_real_part() -> None:
    """The tetrahedra returned are those of the domain: on cgal__anchor.off (2-degree fans),
    the labels kept cavity by cavity once left 15 tetrahedra on the wrong side (26 boundary
    faces off the facets, found by harness run's exact volume check); the final marking must
    leave every boundary face of the tetrahedra on an input facet, and every facet triangle on
    the boundary. (The exact volume check of this mesh is in the slow corpus row.)"""
    import harness.io as hio

    path = Path(__file__).resolve().parent.parent / "corpus" / "real" / "cgal__anchor.off"
    r = incremesh.mesh3d(hio.read(path), max_radius_edge=2.0)
    assert r.complete
    T = r.tetrahedra
    faces = np.sort(np.concatenate([T[:, [1, 2, 3]], T[:, [0, 2, 3]], T[:, [0, 1, 3]],
                                    T[:, [0, 1, 2]]]), axis=1)
    u, c = np.unique(faces, axis=0, return_counts=True)
    boundary = {tuple(x) for x in u[c == 1].tolist()}
    on_facets = {tuple(x) for x in np.sort(r.triangles, axis=1).tolist()}
    assert boundary == on_facets, (len(boundary - on_facets), len(on_facets - boundary))
