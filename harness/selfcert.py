"""``harness selfcert``: certify incremesh's exact predicates against the rational oracle.

Owns the self-certification job (``harness selfcert``). For every predicate of
``incremesh.predicates`` it draws a deterministic set of cases from
:mod:`harness.generators.predicate_families` (random points, exactly degenerate dyadic
families, their near-degenerate twins, segment and face points), evaluates each case with the
library and with :mod:`harness.checks.exact` (``fractions.Fraction``, independent code), and
prints one row per predicate: cases, how many were exactly degenerate (oracle 0), the share of
calls the library sent to its exact stage (from ``stats()``), and the agreement with the
oracle. Any disagreement (or exception) makes the exit code 1.

This module certifies the library, so it is the one place in the harness besides tests that
imports :mod:`incremesh`; the oracle it compares with never does.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Callable

from harness.checks import exact
from harness.generators import predicate_families as fams

SCHEMA = "incremesh.selfcert/1"
DEFAULT_CASES = 3000
MAX_REPORTED_DISAGREEMENTS = 20


def _rate(exact: int | None, calls: int | None) -> float | None:
    return None if exact is None or not calls else exact / calls


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100.0 * x:.1f}%"


@dataclass
class Disagreement:
    """One case on which the library and the oracle differ (or the library raised)."""

    predicate: str
    family: str
    case: str  # repr of the argument tuple: floats repr round-trip exactly
    library: int | str
    oracle: int


@dataclass
class FamilyResult:
    family: str
    cases: int = 0
    agree: int = 0
    degenerate: int = 0  # oracle returned 0
    calls: int | None = None  # from stats(), counted for this family alone
    exact: int | None = None

    @property
    def exact_rate(self) -> float | None:
        return _rate(self.exact, self.calls)


@dataclass
class PredicateResult:
    predicate: str
    cases: int = 0
    agree: int = 0
    degenerate: int = 0
    calls: int | None = None  # from incremesh.predicates.stats()
    exact: int | None = None
    seconds: float = 0.0
    families: list[FamilyResult] = field(default_factory=list)
    disagreements: list[Disagreement] = field(default_factory=list)
    stats_problems: list[str] = field(default_factory=list)  # stats() miscounting calls

    @property
    def exact_rate(self) -> float | None:
        return _rate(self.exact, self.calls)

    @property
    def agree_pct(self) -> float:
        return 100.0 * self.agree / self.cases if self.cases else 100.0


@dataclass
class SelfcertResult:
    seed: int
    cases_per_predicate: int
    predicates: list[PredicateResult]
    seconds: float
    library_version: str = "unknown"

    @property
    def ok(self) -> bool:
        """Every case agrees with the oracle and stats() counted every call exactly once."""
        return all(p.agree == p.cases and not p.stats_problems for p in self.predicates)

    def to_json(self) -> dict[str, Any]:
        preds = []
        for p in self.predicates:
            d = asdict(p)
            d["exact_rate"] = p.exact_rate
            d["agree_pct"] = p.agree_pct
            for fd, f in zip(d["families"], p.families):
                fd["exact_rate"] = f.exact_rate
            preds.append(d)
        return {
            "schema": SCHEMA,
            "ok": self.ok,
            "library_version": self.library_version,
            "seed": self.seed,
            "cases_per_predicate": self.cases_per_predicate,
            "seconds": self.seconds,
            "predicates": preds,
        }


def certify_predicate(
    predicate: str,
    cases: int,
    seed: int,
    lib: Any,
    convert: Callable[[fams.Case], tuple[Any, ...]] = fams.case_to_library,
) -> PredicateResult:
    """Run ``cases`` deterministic cases of one predicate through ``lib`` and the oracle.

    ``lib`` is ``incremesh.predicates`` (or a stand-in with the same functions, ``stats`` and
    ``reset_stats``); ``convert`` turns a generated case into the library's argument types.
    """
    lib_fn = getattr(lib, predicate)
    oracle_fn = getattr(exact, predicate)
    res = PredicateResult(predicate)
    groups: dict[str, list[fams.Case]] = {}
    for name, case in fams.deterministic_cases(predicate, cases, seed):
        groups.setdefault(name, []).append(case)
    t0 = time.perf_counter()
    for name, group in groups.items():
        fr = FamilyResult(name)
        lib_args = [convert(case) for case in group]
        lib.reset_stats()  # one family at a time, so that each gets its own exact-stage rate
        lib_signs: list[int | str] = []
        for lib_case in lib_args:
            try:
                lib_signs.append(int(lib_fn(*lib_case)))
            except Exception as exc:  # noqa: BLE001 - a raise on valid input is a disagreement
                lib_signs.append(f"{type(exc).__name__}: {exc}")
        stats = lib.stats().get(predicate)
        if stats is None:
            res.stats_problems.append(f"stats() has no entry {predicate!r}")
        else:
            fr.calls, fr.exact = int(stats["calls"]), int(stats["exact"])
            res.calls = (res.calls or 0) + fr.calls
            res.exact = (res.exact or 0) + fr.exact
            if fr.calls != len(group) or not 0 <= fr.exact <= fr.calls:
                res.stats_problems.append(
                    f"family {name}: {len(group)} calls made, stats() says calls={fr.calls}"
                    f" exact={fr.exact}"
                )
        for case, got in zip(group, lib_signs):
            want = oracle_fn(*case)
            fr.cases += 1
            if want == 0:
                fr.degenerate += 1
            if got == want:
                fr.agree += 1
            elif len(res.disagreements) < MAX_REPORTED_DISAGREEMENTS:
                res.disagreements.append(Disagreement(predicate, name, repr(case), got, want))
        res.cases += fr.cases
        res.agree += fr.agree
        res.degenerate += fr.degenerate
        res.families.append(fr)
    res.seconds = time.perf_counter() - t0
    return res


def run_selfcert(cases: int = DEFAULT_CASES, seed: int = 0) -> SelfcertResult:
    import incremesh
    import incremesh.predicates as lib

    t0 = time.perf_counter()
    preds = [certify_predicate(p, cases, seed, lib) for p in fams.PREDICATES]
    version = str(getattr(incremesh, "__version__", "unknown"))
    return SelfcertResult(seed, cases, preds, time.perf_counter() - t0, version)


def format_table(result: SelfcertResult, by_family: bool = False) -> str:
    w = max([32 if by_family else 22] + [len(p.predicate) + 2 for p in result.predicates])
    head = f"{'predicate':<{w}}{'cases':>7}{'degen':>7}{'exact-stage':>13}{'agree':>8}{'agree%':>9}"
    lines = [head, "-" * len(head)]
    for p in result.predicates:
        lines.append(
            f"{p.predicate:<{w}}{p.cases:>7}{p.degenerate:>7}{_pct(p.exact_rate):>13}"
            f"{p.agree:>8}{p.agree_pct:>8.2f}%"
        )
        if by_family:
            for f in p.families:
                lines.append(
                    f"  {f.family:<{w - 2}}{f.cases:>7}{f.degenerate:>7}{_pct(f.exact_rate):>13}"
                    f"{f.agree:>8}{100.0 * f.agree / f.cases:>8.2f}%"
                )
    total = sum(p.cases for p in result.predicates)
    agree = sum(p.agree for p in result.predicates)
    lines.append("-" * len(head))
    lines.append(
        f"{'all':<{w}}{total:>7}{sum(p.degenerate for p in result.predicates):>7}{'':>13}"
        f"{agree:>8}{100.0 * agree / max(total, 1):>8.2f}%"
    )
    lines.append(
        f"seed {result.seed}, {result.seconds:.1f} s. exact-stage: share of library calls that"
        " reached the exact stage (stats()); degen: cases on which the oracle returned 0"
    )
    for p in result.predicates:
        for d in p.disagreements:
            lines.append(
                f"DISAGREEMENT {d.predicate} [{d.family}] library={d.library} oracle={d.oracle}"
                f" case={d.case}"
            )
        for msg in p.stats_problems:
            lines.append(f"STATS {p.predicate}: {msg}")
    lines.append("OK: library agrees with the exact oracle" if result.ok else "FAILED")
    return "\n".join(lines)


def _main(ns: argparse.Namespace) -> int:
    if ns.cases < 1:
        print("harness selfcert: --cases must be at least 1", file=sys.stderr)
        return 2
    try:
        import incremesh.predicates  # noqa: F401
    except ImportError as exc:
        print(f"harness selfcert: cannot import incremesh.predicates: {exc}", file=sys.stderr)
        return 2
    result = run_selfcert(ns.cases, ns.seed)
    print(format_table(result, ns.by_family))
    if ns.json:
        with open(ns.json, "w", encoding="utf-8") as fh:
            json.dump(result.to_json(), fh, indent=2)
            fh.write("\n")
    return 0 if result.ok else 1


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "selfcert",
        help="certify the exact predicates against the Fraction oracle on degenerate families",
    )
    p.add_argument(
        "--cases", type=int, default=DEFAULT_CASES, help="cases per predicate (default 3000)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the case families (default 0)")
    p.add_argument("--json", metavar="OUT", help="also write the result as JSON to OUT")
    p.add_argument("--by-family", action="store_true", help="one table row per family too")
    p.set_defaults(func=_main)
