"""Hypothesis-generated PLCs for the 3D mesher, checked exactly (tests/mesh3d_oracle.py).

Families, all with dyadic coordinates (every degeneracy exact in binary): boxes (8 cospherical
corners, square facets), orthogonal polyhedra from grids of cubes (``harness.generators``:
reflex edges, coplanar facets with holes), and slanted prisms (holed polygons extruded, then
sheared so that every side facet is a slanted parallelogram: facet points off the coordinate
planes). Each must mesh completely and meet every promise. A failing example is to be shrunk
by Hypothesis and saved under ``corpus/regressions/`` as a named input.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.compare.base import Bounds
from harness.generators.families3d import box
from harness.generators.strategies import orthogonal_polyhedra, prisms
from harness.plc import PLC, Facet, Region
from tests import mesh3d_oracle as O

F = Fraction


@st.composite
def dyadic_boxes(draw: st.DrawFn) -> tuple[PLC, Fraction]:
    k = draw(st.integers(0, 4))
    side = st.integers(1, 8).map(lambda i: F(i, 1 << k))
    lx, ly, lz = draw(side), draw(side), draw(side)
    origin = tuple(F(draw(st.integers(-8, 8)), 1 << k) for _ in range(3))
    return box(lx, ly, lz, origin=origin, name="dyadic_box"), lx * ly * lz


def _shear(plc: PLC, a: Fraction, b: Fraction) -> PLC:
    """(x, y, z) -> (x + a z, y + b z, z), exactly (refused if a coordinate would round), on
    the vertices and on every hole point (facet holes, volume holes) and region point."""

    def move(pts: np.ndarray) -> np.ndarray:
        out = []
        for x, y, z in np.asarray(pts, dtype=np.float64).reshape(-1, 3):
            X, Y, Z = F(float(x)), F(float(y)), F(float(z))
            p = (X + a * Z, Y + b * Z, Z)
            assert all(F(float(c)) == c for c in p), p
            out.append([float(c) for c in p])
        return np.array(out, dtype=np.float64).reshape(-1, 3)

    facets = [Facet(f.polygons, move(f.holes), f.marker) for f in plc.facets]
    regions = [Region(move(r.point)[0], r.attribute, r.max_size) for r in plc.regions]
    return PLC(
        dim=3,
        vertices=move(plc.vertices),
        facets=facets,
        holes=move(plc.holes),
        regions=regions,
        name="slanted_prism",
    )


@st.composite
def slanted_prisms(draw: st.DrawFn) -> PLC:
    shears = st.sampled_from([F(0), F(1, 2), F(-1, 4), F(3, 8), F(1)])
    plc = draw(prisms())
    a, b = draw(shears), draw(shears)
    if a == b == 0:
        a = F(1, 2)
    return _shear(plc, a, b)


Q = Bounds(radius_edge=2.0)


@settings(max_examples=10)
@given(dyadic_boxes())
def test_dyadic_boxes_mesh_exactly(case: tuple[PLC, Fraction]) -> None:
    plc, vol = case
    bounds = Bounds(radius_edge=2.0, max_size=float(vol) / 64)
    assert O.mesh_problems(plc, bounds, vol) == []


@settings(max_examples=10)
@given(orthogonal_polyhedra(n=3, max_cells=8))
def test_grids_of_cubes_mesh_exactly(plc: PLC) -> None:
    assert O.mesh_problems(plc, Q, None) == []


@settings(max_examples=10)
@given(slanted_prisms())
def test_slanted_prisms_mesh_exactly(plc: PLC) -> None:
    assert O.mesh_problems(plc, Q, None) == []


@settings(max_examples=30)
@given(
    st.one_of(
        dyadic_boxes().map(lambda c: c[0]), orthogonal_polyhedra(n=3, max_cells=8), slanted_prisms()
    )
)
def test_generated_inputs_are_valid_closed_plcs(plc: PLC) -> None:
    # the strategies' promise, by the harness's independent validator
    from harness.validate import validate

    validate(plc, volume=True, angles=False)
