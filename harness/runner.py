"""``harness run``: mesh every case with every available engine, check, compare, report.

Owns the subcommand: collecting cases (corpus manifests plus the embedded default set),
mapping (case, engine) records over workers -- a Dask ``LocalCluster`` by default, an
existing Dask cluster given ``--scheduler``, or serially in this process with
``--workers 0`` -- printing progress per record, and writing ``OUT/summary.json``
(schema ``incremesh-report/1``, see ``harness/report/SCHEMA.md``) and ``OUT/index.html``.

With ``--junit FILE`` it also writes the records as JUnit XML (:mod:`harness.report.junit`);
with ``--baseline OLD`` it compares the new summary with ``OLD/summary.json`` (read before the
run starts, so ``OLD`` may be ``OUT`` itself) and lists regressions and improvements
(:mod:`harness.report.diff`), written to ``OUT/diff.json``; a regression of our engines makes
the run exit 1 (those of third-party engines are listed, as their check failures are).

Budgets. Every engine run gets ``--budget`` seconds (default :data:`DEFAULT_BUDGET`), unless
``--engine-budget ENGINE=SECONDS`` or :data:`ENGINE_BUDGETS` gives that engine its own; the
checks of one mesh get ``--check-budget`` seconds (default :data:`CHECK_BUDGET_FACTOR` times
the engine's budget), and the 3D Hausdorff measure as much again. A record therefore ends
within its engine budget plus twice its check budget, plus process start-up. Manifest rows
tagged ``slow`` (the heavy rows) run only with ``--slow``.

Exit status: :data:`harness.cli.EXIT_CODES` (``harness run --help``); which records count is
:func:`harness.report.verdicts.is_fatal`.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import platform
import signal
import sys
import threading
import time
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import numpy as np

from harness.compare import ENGINES, get_engine
from harness.report.cases import Case, corpus_cases, default_cases, extra_cases
from harness.report.checking import checks_available
from harness.report.diff import (
    SummaryError,
    add_threshold_arguments,
    diff_summaries,
    load_summary,
    thresholds_from,
)
from harness.report.record import make_record, save_picture
from harness.report.schema import SCHEMA_ID, validate_summary
from harness.report.verdicts import VERDICTS, is_fatal, is_ours

DEFAULT_OUT = os.path.join("reports", "latest")
DEFAULT_BUDGET = 60.0  # seconds per engine run
QUICK_BUDGET = 20.0  # the most an engine run gets with --quick
CHECK_BUDGET_FACTOR = 4.0  # default check budget: this many times the engine's budget
# Engines whose runs get their own default budget (seconds), overridden by --engine-budget.
ENGINE_BUDGETS: dict[str, float] = {}
CONNECT_TIMEOUT = 30.0  # seconds to reach --scheduler and see a worker there


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "run", help="mesh every case with every engine; write summary.json + index.html"
    )
    p.add_argument(
        "--corpus",
        default=None,
        help="corpus folder with MANIFEST.tsv (default: ./corpus if present)",
    )
    p.add_argument("--out", default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument(
        "--budget",
        type=float,
        default=None,
        help="seconds per engine run, for every engine without --engine-budget (default: the "
        f"engine's own default listed under --engine-budget, else {DEFAULT_BUDGET:g}; with "
        f"--quick at most {QUICK_BUDGET:g})",
    )
    p.add_argument(
        "--engine-budget",
        action="append",
        default=[],
        metavar="ENGINE=SECONDS",
        help="one engine's own budget per run (repeatable); defaults: "
        + (", ".join(f"{k}={v:g}" for k, v in ENGINE_BUDGETS.items()) or "none"),
    )
    p.add_argument(
        "--check-budget",
        type=float,
        default=None,
        help=f"seconds for the checks of one mesh (default {CHECK_BUDGET_FACTOR:g}x the "
        "engine's budget)",
    )
    p.add_argument("--junit", default=None, metavar="FILE", help="also write JUnit XML to FILE")
    p.add_argument(
        "--baseline",
        default=None,
        metavar="OLD",
        help="compare with OLD/summary.json (or that file): list regressions and improvements, "
        "exit 1 on a regression of our engines (thresholds below; as harness diff)",
    )
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--workers",
        type=int,
        default=None,
        help="Dask LocalCluster workers (0 = serial in-process)",
    )
    g.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    p.add_argument(
        "--connect-timeout",
        type=float,
        default=CONNECT_TIMEOUT,
        metavar="S",
        help=f"seconds to reach --scheduler and see a worker there (default {CONNECT_TIMEOUT:g})",
    )
    p.add_argument("--engines", nargs="+", default=None, help=f"subset of: {' '.join(ENGINES)}")
    p.add_argument(
        "--quick", action="store_true", help="a small CI set (embedded quick cases, short budgets)"
    )
    p.add_argument("--no-embedded", action="store_true", help="only the corpus manifests' cases")
    p.add_argument("--slow", action="store_true", help="include manifest rows tagged slow")
    p.add_argument(
        "--extras",
        default=None,
        metavar="DIR",
        help="folder holding the files of CORPUS/MANIFEST.extra.tsv (default: "
        "$INCREMESH_EXTRA_CORPUS, else ../shared/corpus beside the project); used when it exists",
    )
    p.add_argument(
        "--rerender",
        action="store_true",
        help="only re-render OUT/index.html from an existing OUT/summary.json",
    )
    p.add_argument("--cases", nargs="+", default=None, help="only cases with these names")
    add_threshold_arguments(p)
    p.set_defaults(func=run)


def engine_budgets(ns: argparse.Namespace, engines: list[str]) -> dict[str, float]:
    """Seconds per run of each engine: ``--engine-budget``, else ``--budget`` when given, else
    :data:`ENGINE_BUDGETS`, else :data:`DEFAULT_BUDGET`; at most :data:`QUICK_BUDGET` with
    ``--quick``. ValueError names a malformed or unknown ``--engine-budget``."""
    own: dict[str, float] = {}
    for item in ns.engine_budget:
        name, sep, value = item.partition("=")
        if not sep or name not in ENGINES:
            raise ValueError(f"--engine-budget {item!r}: expected ENGINE=SECONDS with ENGINE "
                             f"among {', '.join(ENGINES)}")  # fmt: skip
        try:
            own[name] = float(value)
        except ValueError:
            raise ValueError(f"--engine-budget {item!r}: {value!r} is not a number") from None
    out = {}
    for e in engines:
        if e in own:
            b = own[e]
        elif ns.budget is not None:
            b = ns.budget
        else:
            b = ENGINE_BUDGETS.get(e, DEFAULT_BUDGET)
        if ns.quick:
            b = min(b, QUICK_BUDGET)
        if not b > 0:
            raise ValueError(f"the budget of {e} must be positive, got {b!r}")
        out[e] = b
    return out


def _jsonify(o: Any) -> Any:
    if isinstance(o, Fraction):
        return str(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, (set, frozenset, tuple)):
        return list(o)
    return repr(o)


def collect_cases(ns: argparse.Namespace) -> tuple[list[Case], list[str], list[str]]:
    """(cases, manifests read, notes on manifest rows left out).

    The extra manifest's cases are included when its folder exists; what of it could not be
    found is stored in ``ns.extras_status`` (an :class:`~harness.report.cases.Extras`).
    """
    cases: list[Case] = []
    manifests: list[str] = []
    notes: list[str] = []
    ns.extras_status = None
    corpus = ns.corpus if ns.corpus is not None else ("corpus" if os.path.isdir("corpus") else None)
    if corpus is not None and not ns.quick:
        cases, manifests, notes = corpus_cases(corpus, slow=ns.slow)
        extra, ns.extras_status, extra_notes = extra_cases(
            corpus, slow=ns.slow, folder=getattr(ns, "extras", None)
        )
        if ns.extras_status.present:
            manifests.append(ns.extras_status.manifest)
        cases += extra
        notes += extra_notes
    if not ns.no_embedded:
        names = {c.name for c in cases}
        cases += [c for c in default_cases(quick=ns.quick) if c.name not in names]
    if ns.cases:
        cases = [c for c in cases if c.name in set(ns.cases)]
    return cases, manifests, notes


def _iter_records(
    tasks: list[tuple[Case, str]],
    ns: argparse.Namespace,
    budgets: dict[str, float],
    check_budgets: dict[str, float],
) -> Iterator[dict[str, Any]]:
    def args(case: Case, eng: str) -> tuple[Case, str, float, float]:
        return case, eng, budgets[eng], check_budgets[eng]

    if ns.scheduler is None and ns.workers == 0:
        for case, eng in tasks:
            yield make_record(*args(case, eng))
        return
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError as exc:
        if ns.scheduler is not None:
            raise SystemExit(f"harness run: --scheduler needs dask.distributed ({exc})") from exc
        print(f"dask.distributed unavailable ({exc}); running serially in this process")
        for case, eng in tasks:
            yield make_record(*args(case, eng))
        return

    cluster = None
    if ns.scheduler is not None:
        client = _connect(Client, ns.scheduler, ns.connect_timeout)
    else:
        n = ns.workers if ns.workers is not None else max(1, min(2, os.cpu_count() or 1))
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            # CRITICAL only: a task's failure comes back through its future (recorded below);
            # what the workers would log besides is the cluster's own teardown (a heartbeat to
            # a scheduler that already closed, printed as a traceback after the report).
            silence_logs=50,
        )
        client = Client(cluster)
    try:
        futs = [client.submit(record_on_worker, *args(c, e), pure=False) for c, e in tasks]
        for fut in as_completed(futs):
            try:
                yield fut.result()
            except Exception as exc:  # noqa: BLE001 - a lost worker is recorded, not fatal
                i = futs.index(fut)
                c, e = tasks[i]
                yield _lost_record(c, e, f"{type(exc).__name__}: {exc}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


class SchedulerUnavailable(RuntimeError):
    """``--scheduler`` could not be reached, or no worker joined it in time; the message says
    which address and how long the run waited."""


def _connect(client_cls: Any, address: str, timeout: float) -> Any:
    """A Dask client of the scheduler at ``address`` that has at least one worker."""
    try:
        client = client_cls(address, timeout=timeout)
    except (OSError, TimeoutError) as exc:
        raise SchedulerUnavailable(
            f"cannot reach the Dask scheduler at {address} within {timeout:g} s ({exc})"
        ) from exc
    try:
        client.wait_for_workers(1, timeout=timeout)
    except (OSError, TimeoutError) as exc:
        client.close()
        raise SchedulerUnavailable(
            f"no worker joined the Dask scheduler at {address} within {timeout:g} s"
        ) from exc
    return client


def record_on_worker(case: Case, eng: str, budget: float, check_budget: float) -> dict[str, Any]:
    """:func:`make_record` as a Dask task: the record also names the worker that made it."""
    from distributed import get_worker

    rec = make_record(case, eng, budget, check_budget)
    try:
        rec["worker"] = get_worker().address
    except ValueError:  # not on a worker (a client running tasks in process)
        rec["worker"] = None
    return rec


def _lost_record(case: Case, eng: str, msg: str) -> dict[str, Any]:
    return {
        "case": case.name, "engine": eng, "dim": case.dim, "status": "crash",
        "message": f"task lost: {msg}", "wall_s": 0.0, "time_s": None, "switches": None,
        "promise": get_engine(eng).promises, "counts": None, "quality": None, "histograms": None,
        "measure": None, "checks": {"status": "not-run", "message": "", "results": [], "summary": {}},
        "lfs_ratio": None, "hausdorff": {"status": "not-run"}, "picture": None, "info": {},
        "verdict": "error", "as_expected": False, "expected": case.expected,
    }  # fmt: skip


def _stop_on_sigterm() -> Any:
    """Turn SIGTERM into KeyboardInterrupt (main thread only) so a killed run still reports."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def handler(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    return signal.signal(signal.SIGTERM, handler)


def totals(records: list[dict[str, Any]]) -> dict[str, Any]:
    by: dict[str, dict[str, int]] = {}
    for r in records:
        d = by.setdefault(r["engine"], {})
        d[r["verdict"]] = d.get(r["verdict"], 0) + 1
    return {
        "records": len(records),
        "by_verdict": {v: sum(1 for r in records if r["verdict"] == v) for v in VERDICTS},
        "by_engine": by,
        "unexpected": [
            f"{r['case']}/{r['engine']}" for r in records if r.get("as_expected") is False
        ],
    }


def rerender(out: str) -> int:
    """Re-render ``out/index.html`` from ``out/summary.json`` (validated first)."""
    from harness.report.html import write_html

    path = os.path.join(out, "summary.json")
    try:
        with open(path) as fh:
            summary = json.load(fh)
    except (OSError, ValueError) as exc:
        print(f"harness run --rerender: cannot read {path}: {exc}", file=sys.stderr)
        return 2
    problems = validate_summary(summary)
    if problems:
        print(
            f"harness run --rerender: {path} is not valid:\n  " + "\n  ".join(problems[:20]),
            file=sys.stderr,
        )
        return 2
    print(f"wrote {write_html(summary, out)}")
    return 0


def run(ns: argparse.Namespace) -> int:
    if ns.rerender:
        return rerender(ns.out)
    engines = ns.engines or list(ENGINES)
    for e in engines:
        if e not in ENGINES:
            print(
                f"harness run: unknown engine {e!r}; known: {', '.join(ENGINES)}", file=sys.stderr
            )
            return 2
    try:
        budgets = engine_budgets(ns, engines)
        thresholds = thresholds_from(ns)
        baseline = load_summary(ns.baseline) if ns.baseline else None
    except (ValueError, SummaryError) as exc:
        print(f"harness run: {exc}", file=sys.stderr)
        return 2
    check_budgets = {
        e: ns.check_budget if ns.check_budget is not None else CHECK_BUDGET_FACTOR * b
        for e, b in budgets.items()
    }
    out = ns.out
    os.makedirs(out, exist_ok=True)
    cases, manifests, notes = collect_cases(ns)
    if notes:
        print(f"{len(notes)} manifest rows left out (tagged slow or heavy: run them with "
              f"--slow; or surfaces rather than domains)")
    extras = getattr(ns, "extras_status", None)
    if extras is not None and extras.line():
        print(extras.line())
    described = [get_engine(e).describe() for e in engines]
    for d in described:
        print(
            f"engine {d['name']:12s} {'available' if d['available'] else 'SKIPPED':9s} "
            f"budget {budgets[d['name']]:g} s, checks {check_budgets[d['name']]:g} s; {d['detail']}"
        )
    chk_ok, chk_why = checks_available()
    print(f"checks: {chk_why}")
    tasks = [(c, e) for c in cases for e in engines if c.dim in get_engine(e).dims]
    print(f"{len(cases)} cases x engines = {len(tasks)} records; out {out}")
    t0 = time.perf_counter()
    records: list[dict[str, Any]] = []
    interrupted = False
    previous = _stop_on_sigterm()
    try:
        for rec in _iter_records(tasks, ns, budgets, check_budgets):
            save_picture(rec, out)
            records.append(rec)
            cnt = rec["counts"] or {}
            t = f"{rec['time_s']:.3f}s" if rec["time_s"] is not None else "-"
            print(
                f"[{len(records)}/{len(tasks)}] {rec['case']:18s} {rec['engine']:12s} "
                f"{rec['status']:8s} {rec['verdict']:10s} cells={cnt.get('cells', '-'):<8} t={t} "
                f"{rec['message'][:70]}",
                flush=True,
            )
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: write the report of what has finished
        interrupted = True
        print(f"interrupted after {len(records)} of {len(tasks)} records; writing a partial report")
    except SchedulerUnavailable as exc:  # before any record: nothing to report
        print(f"harness run: {exc}", file=sys.stderr)
        return 2
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    done = {(r["case"], r["engine"]) for r in records}
    cases = (
        [c for c in cases if any((c.name, e) in done for e in engines)] if interrupted else cases
    )
    order = {(c.name, e): i for i, (c, e) in enumerate(tasks)}
    records.sort(key=lambda r: order.get((r["case"], r["engine"]), 1 << 30))
    summary = {
        "schema": SCHEMA_ID,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "run": {
            "budget_s": ns.budget if ns.budget is not None else DEFAULT_BUDGET,
            "check_budget_s": ns.check_budget,
            "engine_budgets_s": budgets,
            "check_budgets_s": check_budgets,
            "quick": bool(ns.quick),
            "slow": bool(ns.slow),
            "workers": ns.workers,
            "scheduler": ns.scheduler,
            "manifests": manifests,
            "left_out": notes,
            "extras": extras.to_json() if extras is not None else None,
            "engines": described,
            "checks": {"available": chk_ok, "detail": chk_why},
            "host": {
                "python": platform.python_version(),
                "machine": platform.machine(),
                "cpus": os.cpu_count(),
                "load_average": _load_average(),
            },
            "wall_s": time.perf_counter() - t0,
            "interrupted": interrupted,
            "baseline": ns.baseline,
        },
        "cases": [c.to_json() for c in cases],
        "records": records,
        "totals": totals(records),
    }
    doc = json.loads(json.dumps(summary, default=_jsonify))
    problems = validate_summary(doc)
    if problems:  # our own bug: say so loudly, but still write what we have
        print("summary.json does not validate:\n  " + "\n  ".join(problems[:20]), file=sys.stderr)
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(doc, fh, indent=1)
    try:
        from harness.report.html import write_html

        index = write_html(doc, out)
    except ModuleNotFoundError as exc:  # matplotlib: the report needs it, the verdicts do not
        from harness.cli import install_hint

        index = f"no index.html (the module {exc.name!r} is not installed{install_hint(exc)})"
    tot = doc["totals"]
    print(f"wrote {os.path.join(out, 'summary.json')} and {index}")
    diff = None
    if baseline is not None:
        diff = diff_summaries(baseline, doc, thresholds, labels=(ns.baseline, out))
        with open(os.path.join(out, "diff.json"), "w") as fh:
            json.dump(diff.to_json(), fh, indent=1, default=str)
        print(diff.text())
        print(f"wrote {os.path.join(out, 'diff.json')}")
    if ns.junit:
        from harness.report.junit import write_junit

        print(f"wrote {write_junit(doc, ns.junit, diff)}")
    print("verdicts: " + ", ".join(f"{k} {v}" for k, v in tot["by_verdict"].items()))
    if tot["unexpected"]:
        print("not as expected: " + ", ".join(tot["unexpected"]))
    fatal = [f"{r['case']}/{r['engine']} ({r['verdict']})" for r in doc["records"] if is_fatal(r)]
    if fatal:
        print(f"{len(fatal)} records of ours fail the run: " + ", ".join(fatal[:20]))
    # As for the records themselves, only regressions of our engines fail the run; those of
    # third-party engines are listed (and in the JUnit file), not fatal: CGAL Mesh_3, for one,
    # does not give the same mesh twice.
    regressed = [] if diff is None else [c for c in diff.regressions if is_ours(c.engine)]
    if regressed:
        print(f"{len(regressed)} regressions of ours fail the run: "
              + ", ".join(f"{c.case}/{c.engine} ({c.kind})" for c in regressed[:20]))  # fmt: skip
    return 1 if fatal or problems or interrupted or regressed else 0


def _load_average() -> list[float] | None:
    """The 1-, 5- and 15-minute load averages when the run ended (None where unsupported)."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except (AttributeError, OSError):
        return None
