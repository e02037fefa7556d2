"""incremesh conformance harness: independent exact checks, degenerate generators,
comparators (TetGen, CGAL, Triangle) and reports.

The checks in :mod:`harness.checks` never call :mod:`incremesh` predicates: they decide
every sign with exact rationals (:class:`fractions.Fraction`).
"""

__version__ = "0.1.0"
