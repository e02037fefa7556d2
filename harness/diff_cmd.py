"""``harness diff OLD NEW``: regressions and improvements between two runs.

Owns the subcommand. OLD and NEW are ``summary.json`` files written by ``harness run`` (or the
report folders holding them); what counts as a regression, and the thresholds, are those of
:mod:`harness.report.diff`. Prints the regressions, then the improvements, then what could
not be compared; ``--json OUT`` also writes the diff as JSON (schema ``incremesh-diff/1``).
Exit status: see ``harness diff --help`` (the table of :data:`harness.cli.EXIT_CODES`).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from harness.report.diff import (
    SummaryError,
    add_threshold_arguments,
    diff_summaries,
    load_summary,
    thresholds_from,
)

EXIT_SAME, EXIT_REGRESSED, EXIT_UNREADABLE = 0, 1, 2


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "diff",
        help="regressions and improvements between two runs' summary.json",
        description="Compare two harness run summaries record by record (case, engine): "
        "regressions (a worse verdict, a new error, timeout or crash, an outcome newly not as "
        "the case expects, a vertex count, engine time or measured constant grown past its "
        "threshold), then improvements.",
    )
    p.add_argument("old", help="the baseline: OLD/summary.json (or the folder OLD)")
    p.add_argument("new", help="the run to judge: NEW/summary.json (or the folder NEW)")
    p.add_argument("--engines", nargs="+", default=None, help="compare only these engines")
    p.add_argument("--json", default=None, metavar="OUT", help="also write the diff as JSON")
    add_threshold_arguments(p)
    p.set_defaults(func=run)


def run(ns: argparse.Namespace) -> int:
    try:
        th = thresholds_from(ns)
    except ValueError as exc:
        print(f"harness diff: {exc}", file=sys.stderr)
        return EXIT_UNREADABLE
    try:
        old, new = load_summary(ns.old), load_summary(ns.new)
    except SummaryError as exc:
        print(f"harness diff: {exc}", file=sys.stderr)
        return EXIT_UNREADABLE
    d = diff_summaries(old, new, th, engines=ns.engines, labels=(ns.old, ns.new))
    print(d.text())
    if ns.json:
        with open(ns.json, "w") as fh:
            json.dump(d.to_json(), fh, indent=1, default=str)
    return EXIT_REGRESSED if d.regressions else EXIT_SAME
