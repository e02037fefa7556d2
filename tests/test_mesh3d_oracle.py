"""The 3D property tests' own checks (tests/mesh3d_oracle.py) pass on a correct mesh and fail
on meshes broken on purpose: a missing tetrahedron, a moved input vertex, a missing or
mislabelled boundary triangle or subsegment, a wrong region attribute or volume bound, a facet
without its own triangulation, an incomplete run."""

from __future__ import annotations

import copy
from fractions import Fraction

import numpy as np
import pytest

from harness.checks import CheckContext
from harness.checks.samples import cube_grid, cube_plc
from harness.compare.base import Bounds
from harness.mesh import Mesh
from tests import mesh3d_oracle as O


def correct() -> tuple[Mesh, CheckContext]:
    """The unit cube's six Kuhn tetrahedra (vertex ids = the PLC's), reported as mesh3d would."""
    plc = cube_plc()
    m = cube_grid(1)
    ctx = CheckContext(m, plc)
    tris = ctx.topology.facets
    on = ctx.facet_triangles()
    m.faces = np.concatenate([tris[on[f]["triangles"]] for f in sorted(on)])
    m.face_markers = np.concatenate([np.full(len(on[f]["triangles"]), f) for f in sorted(on)])
    chains = ctx.segment_covers()
    m.edges = np.array(
        [[u, v] for k in sorted(chains) for u, v in zip(chains[k][2][:-1], chains[k][2][1:])]
    )
    m.edge_markers = np.array([k for k in sorted(chains) for _ in range(len(chains[k][2]) - 1)])
    m.facet_triangulations = {f: tris[on[f]["triangles"]] for f in sorted(on)}
    m.cell_attributes = np.zeros(len(m.cells))
    m.info = {"complete": True, "stop_reason": "complete"}
    return m, CheckContext(m, plc)


def test_a_correct_mesh_has_no_problems() -> None:
    m, ctx = correct()
    plc = cube_plc()
    assert O.volume_problems(ctx, Fraction(1)) == []
    assert O.vertex_problems(m, plc) == []
    assert O.boundary_problems(m, ctx) == []
    assert O.region_problems(m, ctx, lambda c: (0.0, Fraction(1, 6))) == []
    assert O.mesh_problems(plc, Bounds(radius_edge=2.0, max_size=0.25), Fraction(1), mesh=m) == []


def test_missing_tetrahedron_fails_the_volume() -> None:
    m, _ = correct()
    m2 = copy.copy(m)
    m2.cells = m.cells[1:]
    assert O.volume_problems(CheckContext(m2, cube_plc()), Fraction(1))


def test_moved_or_renumbered_input_vertex_fails() -> None:
    m, _ = correct()
    m.vertices = m.vertices.copy()
    m.vertices[7] = np.nextafter(m.vertices[7], 2)
    assert O.vertex_problems(m, cube_plc())
    m2, _ = correct()
    perm = np.array([1, 0, 2, 3, 4, 5, 6, 7])
    m2.vertices = m2.vertices[perm]
    assert O.vertex_problems(m2, cube_plc())


@pytest.mark.parametrize(
    "how", ["drop face", "wrong facet", "repeat face", "drop subsegment", "wrong edge"]
)
def test_misreported_boundary_fails(how: str) -> None:
    m, _ = correct()
    if how == "drop face":
        m.faces, m.face_markers = m.faces[1:], m.face_markers[1:]
    elif how == "wrong facet":
        m.face_markers = m.face_markers.copy()
        m.face_markers[0] = (m.face_markers[0] + 1) % 6
    elif how == "repeat face":
        m.faces, m.face_markers = (
            np.vstack([m.faces, m.faces[:1]]),
            np.append(m.face_markers, m.face_markers[0]),
        )
    elif how == "drop subsegment":
        m.edges, m.edge_markers = m.edges[1:], m.edge_markers[1:]
    else:
        m.edge_markers = m.edge_markers.copy()
        m.edge_markers[0] += 1
    assert O.boundary_problems(m, CheckContext(m, cube_plc()))


def test_wrong_region_attribute_or_volume_fails() -> None:
    m, ctx = correct()
    assert O.region_problems(m, ctx, lambda c: (1.0 if c[0] > c[1] else 0.0, None))
    assert O.region_problems(m, ctx, lambda c: (0.0, Fraction(1, 7)))
    m.cell_attributes = None
    assert O.region_problems(m, ctx, lambda c: (0.0, None))


def test_incomplete_run_or_missing_facet_mesh_fails() -> None:
    m, _ = correct()
    plc = cube_plc()
    m.facet_triangulations = {f: t for f, t in m.facet_triangulations.items() if f != 2}
    assert any("agreement" in p for p in O.mesh_problems(plc, Bounds(), Fraction(1), mesh=m))
    m2, _ = correct()
    m2.info = {"complete": False, "stop_reason": "max_steiner"}
    assert O.mesh_problems(plc, Bounds(), Fraction(1), mesh=m2)[0].startswith("incomplete")
    m3, _ = correct()  # the harness checks are part of the oracle: a quality bound it misses
    assert any(
        p.startswith("quality")
        for p in O.mesh_problems(plc, Bounds(radius_edge=0.8), Fraction(1), mesh=m3)
    )
