"""Comparators: one adapter per meshing engine behind a common interface.

Owns the registry of engines. Every engine is run on the same input with matching bounds
(:class:`~harness.compare.base.Bounds`), isolated in a child process with a time budget
(:func:`~harness.compare.base.run_isolated`), and its output goes through the same checks and
metrics as ours. What each engine promises is stated on the adapter (``Engine.promises``) and
carried into the report, so that CGAL Mesh_3's approximated boundary is judged by its
Hausdorff distance (:func:`~harness.compare.surface.hausdorff`) and not as a conformity bug.
"""

from __future__ import annotations

from harness.compare.base import Bounds, Engine, EngineRun, EngineUnavailable, run_isolated
from harness.compare.engines2d import CgalConform2Engine, CgalMesh2Engine, TriangleEngine
from harness.compare.engines3d import CgalMesh3Engine, TetGenEngine
from harness.compare.ours import Ours2DEngine, Ours3DEngine

ENGINES: dict[str, type[Engine]] = {
    e.name: e
    for e in (
        Ours2DEngine,
        Ours3DEngine,
        TriangleEngine,
        CgalMesh2Engine,
        CgalConform2Engine,
        TetGenEngine,
        CgalMesh3Engine,
    )
}


def get_engine(name: str) -> Engine:
    """The engine adapter called ``name``; KeyError names the unknown engine and the known ones."""
    try:
        return ENGINES[name]()
    except KeyError:
        raise KeyError(f"unknown engine {name!r}; known: {', '.join(ENGINES)}") from None


def all_engines() -> list[Engine]:
    return [cls() for cls in ENGINES.values()]


__all__ = [
    "ENGINES",
    "Bounds",
    "Engine",
    "EngineRun",
    "EngineUnavailable",
    "all_engines",
    "get_engine",
    "run_isolated",
]
