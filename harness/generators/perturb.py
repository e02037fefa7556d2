"""Near-degenerate perturbations: move input vertices by a few units in the last place.

Owns: :func:`nudge` (one vertex, one coordinate, ``ulps`` steps of ``numpy.nextafter``) and
:func:`jitter` (a seeded choice of vertices and coordinates, each moved by at most
``max_ulps``). A perturbed input is *near*-degenerate: the exact degeneracy of the family it
came from (four cocircular points, a vertex on a segment, a planar facet) is broken by the
smallest amount a double allows, which is where floating-point predicates without an exact
stage go wrong. Moving a vertex of a facet with four or more vertices makes that facet
non-planar; the families say so in their expected outcome.
"""

from __future__ import annotations

import copy
import random

import numpy as np

from harness.plc import PLC


def step_ulps(x: float, ulps: int) -> float:
    """``x`` moved by ``ulps`` units in the last place (towards +inf if ulps > 0)."""
    target = np.inf if ulps > 0 else -np.inf
    y = np.float64(x)
    for _ in range(abs(ulps)):
        y = np.nextafter(y, target)
    return float(y)


def nudge(plc: PLC, vertex: int, axis: int, ulps: int = 1) -> PLC:
    """A copy of ``plc`` with coordinate ``axis`` of ``vertex`` moved by ``ulps`` ulps."""
    if not 0 <= vertex < plc.n_vertices:
        raise IndexError(f"nudge: vertex {vertex} out of range (PLC has {plc.n_vertices})")
    if not 0 <= axis < plc.dim:
        raise IndexError(f"nudge: axis {axis} out of range for a {plc.dim}D PLC")
    out = copy.deepcopy(plc)
    out.vertices[vertex, axis] = step_ulps(float(out.vertices[vertex, axis]), ulps)
    sign = "+" if ulps > 0 else "-"
    out.name = f"{plc.name}_v{vertex}{'xyz'[axis]}{sign}{abs(ulps)}ulp"
    return out


def vertex_at(plc: PLC, point: tuple[float, ...]) -> int:
    """The index of the vertex with exactly these coordinates (KeyError if none)."""
    hits = np.flatnonzero((plc.vertices == np.asarray(point, dtype=np.float64)).all(axis=1))
    if len(hits) == 0:
        raise KeyError(f"no vertex at {point} in {plc.name or 'the PLC'}")
    return int(hits[0])


def nudge_at(plc: PLC, point: tuple[float, ...], axis: int, ulps: int = 1) -> PLC:
    """:func:`nudge` the vertex found at ``point``."""
    return nudge(plc, vertex_at(plc, point), axis, ulps)


def jitter(plc: PLC, seed: int, n_moves: int = 1, max_ulps: int = 1,
           vertices: list[int] | None = None) -> PLC:
    """A copy of ``plc`` with ``n_moves`` seeded single-coordinate moves of 1..max_ulps ulps,
    drawn among ``vertices`` (all vertices by default)."""
    rng = random.Random(seed)
    pool = list(range(plc.n_vertices)) if vertices is None else list(vertices)
    out = copy.deepcopy(plc)
    for _ in range(n_moves):
        v = rng.choice(pool)
        axis = rng.randrange(plc.dim)
        ulps = rng.choice([-1, 1]) * rng.randint(1, max_ulps)
        out.vertices[v, axis] = step_ulps(float(out.vertices[v, axis]), ulps)
    out.name = f"{plc.name}_jitter{seed}"
    return out
