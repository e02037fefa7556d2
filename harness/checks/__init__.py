"""Independent checks of a mesh against its input, exact where they decide anything.

Owns the public API other parts of the harness code against: one function per check,
``check_<name>(mesh, plc=None, **options) -> CheckResult``, and :func:`run_all`. The checks
never call :mod:`incremesh`; signs are decided with exact rationals (:mod:`.exact` for single
decisions, :mod:`.bulk` for vectorised integer numerators over a common denominator).

=====================  ==========================================================
check                  what it certifies
=====================  ==========================================================
validity               orientation, adjacency, manifold closed boundary, exact measure
conformity             input edges = unions of mesh edges, facets = unions of triangles
delaunay               no vertex strictly inside any open circumball (conforming)
constrained_delaunay   every non-constraint interior facet locally Delaunay
agreement              each facet's own mesh = the 3D mesh's triangles on it, and those are
                       an exact Delaunay triangulation of the vertices on the facet
quality                radius-edge, angles / dihedral angles, histograms, bounds; the
                       engine's claimed exemptions verified (rule in quality.py)
lfs                    lfs (Definition 5.1) / lfs_0 per vertex, integral of lfs^-d
termination            completed within budget; Theorem 5.2's hypotheses on the input
=====================  ==========================================================
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from ._context import CheckContext, MeshFormatError
from ._domain import DomainError
from .agreement import check_agreement
from .conformity import check_conformity
from .delaunay import check_constrained_delaunay, check_delaunay
from .lfs import check_lfs
from .quality import Bounds, check_quality
from .result import CheckResult
from .termination import check_termination
from .validity import check_validity

__all__ = [
    "CHECKS",
    "Bounds",
    "CheckContext",
    "CheckResult",
    "DomainError",
    "MeshFormatError",
    "check_agreement",
    "check_conformity",
    "check_constrained_delaunay",
    "check_delaunay",
    "check_lfs",
    "check_quality",
    "check_termination",
    "check_validity",
    "run_all",
]

CHECKS: dict[str, Callable[..., CheckResult]] = {
    "validity": check_validity,
    "conformity": check_conformity,
    "delaunay": check_delaunay,
    "constrained_delaunay": check_constrained_delaunay,
    "agreement": check_agreement,
    "quality": check_quality,
    "lfs": check_lfs,
    "termination": check_termination,
}


def run_all(
    mesh: Any, plc: Any = None, *, bounds: Bounds | dict | None = None,
    skip: Iterable[str] = (), options: dict[str, dict[str, Any]] | None = None,
) -> list[CheckResult]:
    """Run every check (in the order of :data:`CHECKS`) sharing one exact context.

    ``bounds``: requested quality bounds (:class:`Bounds` or a dict with its field names).
    ``skip``: check names not to run. ``options``: per-check keyword options, e.g.
    ``{"validity": {"strict_manifold": False}, "lfs": {"samples": 1000}}``.
    A malformed mesh fails ``validity`` and makes the other geometric checks not applicable.
    """
    skip = set(skip)
    unknown = skip - set(CHECKS)
    if unknown:
        raise ValueError(f"unknown check name(s) in skip: {sorted(unknown)}")
    options = options or {}
    b = Bounds.coerce(bounds)
    try:
        ctx: CheckContext | None = CheckContext(mesh, plc)
        malformed = ""
    except MeshFormatError as exc:
        ctx, malformed = None, str(exc)
    out: list[CheckResult] = []
    for name, fn in CHECKS.items():
        if name in skip:
            continue
        opts = dict(options.get(name, {}))
        if name in ("quality", "termination"):
            opts.setdefault("bounds", b)
        if ctx is None and name not in ("termination",):
            if name == "validity":
                out.append(CheckResult(name, False, message=f"malformed mesh: {malformed}"))
            else:
                out.append(CheckResult(name, True, applicable=False,
                                       message=f"not run: malformed mesh ({malformed})"))
            continue
        out.append(fn(mesh, plc, ctx=ctx, **opts))
    return out
