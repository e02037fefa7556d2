"""Each predicate documents its own sign convention, and the examples in its docstring hold.

``help(incremesh.predicates.orient3d)`` used to show a bare signature. Every predicate's
docstring now states what +1, -1 and 0 mean; its examples are run here as doctests (so a
documented sign that disagrees with the library fails).
"""

from __future__ import annotations

import doctest

import pytest
from incremesh import predicates as P

PREDICATES = [
    "orient2d", "orient3d", "incircle", "insphere", "encroaches_segment", "encroaches_triangle",
    "orient2d_projected", "radius_edge_over", "volume_over", "triangle_radius_edge_over",
    "area_over",
]  # fmt: skip


@pytest.mark.parametrize("name", PREDICATES)
def test_docstring_states_the_sign_convention(name: str) -> None:
    doc = getattr(P, name).__doc__ or ""
    for word in ("+1", "-1", "0", "exact", "ValueError"):
        assert word in doc, (name, word)
    assert len([ln for ln in doc.splitlines() if ln.startswith(">>> ")]) >= 2


@pytest.mark.parametrize("name", PREDICATES)
def test_docstring_examples_hold(name: str) -> None:
    f = getattr(P, name)
    finder = doctest.DocTestFinder()
    tests = finder.find(f, name, globs={n: getattr(P, n) for n in PREDICATES})
    assert tests and tests[0].examples
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for t in tests:
        runner.run(t)
    res = runner.summarize(verbose=False)
    assert res.failed == 0 and res.attempted >= 2
