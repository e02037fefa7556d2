"""``harness certify``: the constants of Theorem 5.2 and Corollary 5.3, measured per engine.

Owns: the certification inputs (every member k = 1..10 of the eps families of
:mod:`harness.generators.families3d` and the catalogue's 3D families), the engine
configurations (radius-edge bounds), the run loop (each engine through its
:mod:`harness.compare` adapter, the one ``harness run`` uses, in a warm spawned worker with a
wall-clock budget per run, :class:`harness.fuzz.IsolatedCaller`; each measurement in another
such worker with its own budget: a crash, an error or an overrun is a recorded status), the
Theorem 5.2 classification of each input and run, the verdicts
and findings, and the versioned JSON ``OUT/certification.json`` (schema below). The pages and
plots are :mod:`harness.certify_report`; the measurements :mod:`harness.certify_measure`.

What is measured, per input and engine configuration (the same inputs and bounds for every
engine):

* the empirical ``1 + C_1`` of Corollary 5.3: ``max over output vertices p of lfs(p) /
  lfs_0(p)`` (lfs of Definition 5.1, of the input; lfs_0(p) the distance from p to its nearest
  other mesh vertex), from :func:`harness.checks.lfs.check_lfs`;
* the size constant: output vertices / ``I``, ``I = integral over the domain of lfs^-3``
  (:func:`harness.certify_measure.lfs_integral`, computed once per input on a tetrahedralization
  of its domain: TetGen ``-pq2`` through :mod:`harness.compare` when available, else the
  first engine output of that input);
* against the radius-edge bounds: ``rho_3`` in {2, 2 sqrt 2, 3} for every engine and, for our
  mesher, ``rho_2`` (the facet bound) in {sqrt 2, 2}.

Theorem 5.2 classification. An input satisfies the theorem's angle hypotheses when
:func:`harness.validate.validate` reports ``satisfies_theorem_5_2`` (segment-segment angles
> 60 degrees, segment-facet and facet-facet ray angles > arccos(1 / (2 sqrt 2)), dihedral
angles >= 90 degrees). A *run* is inside the hypotheses when, in addition, ``rho_3 > 2 sqrt 2``
and ``rho_2 > sqrt 2`` (strict, as the theorem states them) and the engine is the paper's
algorithm (ours). Inside, Corollary 5.3 promises a constant independent of the input, so:
a run that does not return a complete valid mesh is a finding, a ratio above ``--bound``
(when given) is a finding, and an eps family whose constant grows as eps shrinks is a finding.
The paper proves the constants exist without printing their values (they are in its
technical report), so without ``--bound`` no fixed number is imposed; the falsifiable claim
checked is boundedness. Outside the hypotheses (and for TetGen and CGAL, other algorithms)
the same quantities are measured and shown, never counted as findings.

Growth across an eps family (per engine configuration): the least-squares slope ``s`` of
``log2(constant)`` against ``k = log2(1/eps)`` over the members with k >= ``GROWTH_FROM``
(``constant ~ eps^-s``) with its standard error; the verdict is ``growing`` when
``s > GROWTH_SLOPE`` and ``s > 2 * stderr`` (significantly positive), ``shrinking`` when
significantly negative the same way (for the size constant: the mesh does not follow the
small feature, it has fewer vertices than lfs asks for), ``bounded`` otherwise, and
``insufficient`` with fewer than 4 measured members.

Schema ``incremesh-certification/1`` (``certification.json``: ``schema``, ``created``,
``command``, ``run``, ``inputs`` with their classification and integral, ``runs`` per input
and configuration, ``families`` with the series and growth verdicts, ``table``, ``findings``),
documented field by field in ``reports/certification/SCHEMA.md`` and validated by
:func:`validate_certification` before it is written.

Exit code: 0 without findings, 1 with findings (or an invalid document), 2 on bad arguments.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import re
import sys
import threading
import time
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from harness.compare import ENGINES, get_engine
from harness.compare.base import Bounds, EngineRun
from harness.plc import PLC

SCHEMA_ID = "incremesh-certification/1"
DEFAULT_OUT = os.path.join("reports", "certification")
OURS = "incremesh3d"
THIRD_PARTY = ("tetgen", "cgal-mesh3")
SQRT2 = math.sqrt(2.0)
RHO3 = (2.0, 2.0 * SQRT2, 3.0)
RHO2 = (SQRT2, 2.0)
RHO3_THRESHOLD = 2.0 * SQRT2  # Theorem 5.2: rho_3 > 2 sqrt 2
RHO2_THRESHOLD = SQRT2  # Theorem 5.2: rho_2 > sqrt 2
GROWTH_FROM = 5  # the growth fit uses the members with k >= GROWTH_FROM
GROWTH_SLOPE = 0.1  # constant ~ eps^-s with s above this (and significant): growing
RUN_STATUSES = ("ok", "error", "crash", "timeout", "skipped")
MEASURE_STATUSES = ("ok", "error", "crash", "timeout", "not-run")
VERDICTS = ("bounded", "growing", "shrinking", "insufficient")
DOMAIN_RADIUS_EDGE = 2.0  # the TetGen tetrahedralization the size integral subdivides


@dataclass(frozen=True)
class CertBounds(Bounds):
    """:class:`~harness.compare.base.Bounds` plus the facet radius-edge bound ``rho_2``, which
    only our mesher takes (``max_facet_radius_edge``); the other adapters ignore it."""

    facet_radius_edge: float | None = None


# --------------------------------------------------------------------------- inputs


@dataclass(frozen=True)
class CertInput:
    name: str
    family: str
    k: int | None  # eps = 2**-k for the eps families; None for the catalogue's
    build: Callable[[], PLC]
    volume: Fraction | None
    reason: str
    claimed_theorem_5_2: bool | None = None  # what an eps family says of itself

    @property
    def eps(self) -> Fraction | None:
        return None if self.k is None else Fraction(1, 1 << self.k)


def _catalogue_family(name: str) -> str:
    """thin_wedge_5 -> thin_wedge, cube_grid_3 -> cube_grid, box_4x1x1_4 -> box."""
    return re.sub(r"(_[0-9x]+)+$", "", name) or name


def certification_inputs(ks: Iterable[int] | None = None, families: Iterable[str] | None = None,
                         catalogue: bool = True) -> list[CertInput]:
    """The eps families' members (``ks``, default k = 1..10; ``families``, default all) and,
    with ``catalogue``, every 3D catalogue member expected to mesh."""
    from harness.generators import families3d as f3

    ks = tuple(f3.EPS_KS if ks is None else ks)
    names = list(f3.EPS_FAMILIES) if families is None else list(families)
    unknown = [n for n in names if n not in f3.EPS_FAMILIES]
    if unknown:
        raise KeyError(f"unknown eps families {unknown}; known: {', '.join(f3.EPS_FAMILIES)}")
    out: list[CertInput] = []
    for n in names:
        fam = f3.EPS_FAMILIES[n]
        for k in ks:
            out.append(CertInput(f"{n}_{k}", n, int(k), _bind(fam.build, int(k)), fam.volume(k),
                                 f"{fam.feature}, eps = 2^-{k}", fam.theorem_5_2))
    if catalogue:
        member = re.compile("^({})_\\d+$".format("|".join(map(re.escape, f3.EPS_FAMILIES))))
        for c in f3.catalogue():  # eps members come from the families above, with their k
            if c.expected == "mesh" and not member.match(c.name):
                out.append(CertInput(c.name, _catalogue_family(c.name), None, c.build,
                                     c.measure, c.reason))
    return out


def _bind(fn: Callable[[int], PLC], k: int) -> Callable[[], PLC]:
    return lambda: fn(k)


# --------------------------------------------------------------------------- configurations


@dataclass(frozen=True)
class Config:
    engine: str
    rho3: float
    rho2: float | None  # ours only

    @property
    def label(self) -> str:
        s = f"{self.engine} rho3={_rho_text(self.rho3)}"
        return s + (f" rho2={_rho_text(self.rho2)}" if self.rho2 is not None else "")

    def bounds(self) -> CertBounds:
        return CertBounds(radius_edge=self.rho3, max_size=None, facet_radius_edge=self.rho2)


def _rho_text(x: float) -> str:
    for v, t in ((SQRT2, "sqrt2"), (2 * SQRT2, "2sqrt2")):
        if abs(x - v) < 1e-12:
            return t
    return f"{x:g}"


def configurations(engines: Iterable[str], rho3: Iterable[float] = RHO3,
                   rho2: Iterable[float] = RHO2) -> list[Config]:
    out = []
    for e in engines:
        for r3 in rho3:
            if e == OURS:
                out += [Config(e, float(r3), float(r2)) for r2 in rho2]
            else:
                out.append(Config(e, float(r3), None))
    return out


# --------------------------------------------------------------------------- classification


def _num(x: Any) -> float | None:
    return None if x is None or not math.isfinite(float(x)) else float(x)


def classify_input(plc: PLC) -> dict[str, Any]:
    """Theorem 5.2's angle hypotheses for ``plc`` (:func:`harness.validate.validate`)."""
    from harness.validate import validate

    try:
        rep = validate(plc, volume=True, multi_region=True, raise_errors=False)
    except Exception as exc:  # noqa: BLE001 - a validator bug must not end the run
        return {"valid": False, "error": f"validate raised {type(exc).__name__}: {exc}",
                "satisfies_theorem_5_2": False, "angles": None, "violations": []}
    a = rep.angles
    return {
        "valid": bool(rep.ok),
        "error": "; ".join(f"{type(e).__name__}: {e}" for e in rep.errors[:3]),
        "satisfies_theorem_5_2": bool(rep.satisfies_theorem_5_2),
        "angles": None if a is None else {
            "min_segment_segment": _num(a.min_segment_segment),
            "min_segment_facet": _num(a.min_segment_facet),
            "min_facet_facet_ray": _num(a.min_facet_facet_ray),
            "min_dihedral": _num(a.min_dihedral),
        },
        "violations": [] if a is None else list(a.violations),
    }


def hypotheses(cfg: Config, classification: dict[str, Any]) -> dict[str, Any]:
    """Which of Theorem 5.2's hypotheses a run meets; ``inside`` when all of them do."""
    h: dict[str, Any] = {
        "input_angles": bool(classification.get("satisfies_theorem_5_2")),
        "rho3": cfg.rho3 > RHO3_THRESHOLD,
        "rho2": None if cfg.rho2 is None else cfg.rho2 > RHO2_THRESHOLD,
        "algorithm": cfg.engine == OURS,
    }
    h["inside"] = bool(h["input_angles"] and h["rho3"] and h["rho2"] and h["algorithm"])
    return h


# --------------------------------------------------------------------------- running


class _Callers:
    """Per thread, one warm isolated worker per role (``engine``, ``measure``): spawned
    processes (:class:`harness.fuzz.IsolatedCaller`) that serve many calls, each call with the
    role's time budget; a worker that crashes or overruns is killed and replaced. A warm
    worker saves the interpreter start and imports (about a second) per engine run."""

    def __init__(self, timeouts: dict[str, float]) -> None:
        self.timeouts = timeouts
        self._local = threading.local()
        self._all: list[Any] = []
        self._lock = threading.Lock()

    def get(self, role: str) -> Any:
        from harness.fuzz import IsolatedCaller

        mine = getattr(self._local, "callers", None)
        if mine is None:
            mine = self._local.callers = {}
        if role not in mine:
            mine[role] = IsolatedCaller(timeout=self.timeouts[role])
            with self._lock:
                self._all.append(mine[role])
        return mine[role]

    def close(self) -> None:
        for c in self._all:
            c.close()


def isolated_mesh(callers: _Callers, engine: str, plc: PLC, bounds: Bounds,
                  budget: float) -> EngineRun:
    """``engine`` (a :mod:`harness.compare` adapter) on ``plc`` in the warm engine worker,
    as an :class:`~harness.compare.base.EngineRun` (ok, error, crash, timeout)."""
    out = callers.get("engine").call("harness.fuzz:call_engine", engine, plc, bounds, budget)
    if out.status != "ok":
        return EngineRun(engine, out.status, out.error, wall_s=out.seconds)
    return EngineRun(engine, "ok", mesh=out.value, wall_s=out.seconds)


def _measure_status(outcome: Any) -> str:
    return outcome.status if outcome.status in MEASURE_STATUSES else "error"


def domain_integral(inp: CertInput, plc: PLC, callers: _Callers, budget: float,
                    measure_budget: float) -> tuple[dict[str, Any], Any]:
    """``I`` for one input, on TetGen's tetrahedralization of its domain with radius-edge bound
    2 (well-shaped root cells keep the adaptive subdivision cheap; the integral does not
    depend on the root cells beyond its quadrature error). If TetGen cannot run or fails,
    the record says why and the caller falls back to an engine output. Returns (integral
    record, the domain mesh or None)."""
    tg = get_engine("tetgen")
    ok, why = tg.available()
    if not ok:
        return {"status": "not-run", "message": f"tetgen unavailable: {why}", "domain": None}, None
    run = isolated_mesh(callers, "tetgen", plc, Bounds(radius_edge=DOMAIN_RADIUS_EDGE), budget)
    what = f"tetgen -pq{DOMAIN_RADIUS_EDGE:g}"
    if run.status != "ok" or run.mesh is None:
        return {"status": "not-run", "message": f"{what} {run.status}: {run.message}",
                "domain": what}, None
    return _integral_on(plc, run.mesh, what, callers, measure_budget), run.mesh


def _integral_on(plc: PLC, domain: Any, what: str, callers: _Callers,
                 measure_budget: float) -> dict[str, Any]:
    out = callers.get("measure").call("harness.certify_measure:integral_task", plc, domain)
    if out.status != "ok":
        return {"status": _measure_status(out), "message": out.error, "domain": what}
    return {"status": "ok", "message": "", "domain": what, **out.value}


def run_one(inp: CertInput, plc: PLC, cfg: Config, callers: _Callers, budget: float
            ) -> dict[str, Any]:
    """One engine configuration on one input: the isolated run and its measurement."""
    run = isolated_mesh(callers, cfg.engine, plc, cfg.bounds(), budget)
    rec: dict[str, Any] = {
        "input": inp.name, "family": inp.family, "k": inp.k,
        "eps": None if inp.eps is None else float(inp.eps),
        "engine": cfg.engine, "config": cfg.label, "rho3": cfg.rho3, "rho2": cfg.rho2,
        "status": run.status, "message": run.message, "wall_s": round(run.wall_s, 3),
        "time_s": None, "complete": None, "measure_status": "not-run", "measure": None,
        "constant": None,
    }
    if run.status != "ok" or run.mesh is None:
        return rec
    info = run.mesh.info or {}
    rec["time_s"] = info.get("time_s")
    rec["complete"] = info.get("complete")
    rec["stop_reason"] = info.get("stop_reason")
    approximates = get_engine(cfg.engine).approximates_boundary
    out = callers.get("measure").call("harness.certify_measure:measure_run", run.mesh, plc,
                                      not approximates)
    rec["measure_status"] = _measure_status(out)
    rec["_mesh"] = run.mesh
    if out.status != "ok":
        rec["message"] = f"measurement {out.status}: {out.error}"
        return rec
    rec["measure"] = out.value
    rec["constant"] = out.value["lfs"]["ratio_max"]
    if inp.volume is not None and inp.volume > 0:
        # an engine that approximates the boundary may lose part of the domain: say how much
        rec["volume_ratio"] = out.value["measure"] / float(inp.volume)
    return rec


def _findings(rec: dict[str, Any], bound: float | None) -> list[str]:
    """What is wrong with a run inside the hypotheses (empty outside them)."""
    if not rec["hypotheses"]["inside"] or rec["status"] == "skipped":
        return []  # outside: measured and shown; skipped: the engine is not installed
    out = []
    if rec["status"] != "ok":
        out.append(f"did not mesh: {rec['status']} {rec['message']}".strip())
    elif rec.get("complete") is False:
        out.append(f"incomplete: stopped on {rec.get('stop_reason') or 'its budget'}")
    elif rec["measure_status"] != "ok":
        out.append(f"not measured: {rec['message']}")
    else:
        v = (rec["measure"] or {}).get("validity") or {}
        if v.get("applicable") and not v.get("passed"):
            out.append(f"invalid mesh: {v.get('message')}")
        c = rec["constant"]
        if bound is not None and c is not None and c > bound:
            out.append(f"max lfs/lfs_0 = {c:.4g} > bound {bound:g} (Corollary 5.3)")
    return out


def growth(ks: list[int], values: list[float | None]) -> dict[str, Any]:
    """Least-squares slope of log2(value) against k over k >= GROWTH_FROM (see module doc)."""
    pts = [(k, math.log2(v)) for k, v in zip(ks, values)
           if v is not None and v > 0 and math.isfinite(v) and k >= GROWTH_FROM]
    if len(pts) < 4:
        return {"slope": None, "stderr": None, "verdict": "insufficient", "points": len(pts)}
    x = np.array([p[0] for p in pts], float)
    y = np.array([p[1] for p in pts], float)
    xm = x - x.mean()
    slope = float((xm * (y - y.mean())).sum() / (xm * xm).sum())
    resid = y - (y.mean() + slope * xm)
    stderr = float(math.sqrt(float((resid * resid).sum()) / (len(x) - 2) / float((xm * xm).sum())))
    significant = abs(slope) > GROWTH_SLOPE and abs(slope) > 2 * stderr
    verdict = ("growing" if slope > 0 else "shrinking") if significant else "bounded"
    return {"slope": slope, "stderr": stderr, "verdict": verdict, "points": len(pts)}


def family_series(runs: list[dict[str, Any]], inputs: list[dict[str, Any]]
                  ) -> list[dict[str, Any]]:
    """Per eps family and configuration: the constants against k, and their growth."""
    by_input = {i["name"]: i for i in inputs}
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in runs:
        if r["k"] is None:
            continue
        groups.setdefault((r["family"], r["config"]), []).append(r)
    out = []
    for (fam, cfg), rs in groups.items():
        rs = sorted(rs, key=lambda r: r["k"])
        ks = [r["k"] for r in rs]
        const = [r["constant"] for r in rs]
        size = [(r.get("size") or {}).get("vertices_per_integral") for r in rs]
        inside = all(r["hypotheses"]["inside"] for r in rs)
        g = growth(ks, const)
        rec = {
            "family": fam, "config": cfg, "engine": rs[0]["engine"], "rho3": rs[0]["rho3"],
            "rho2": rs[0]["rho2"], "ks": ks, "eps": [r["eps"] for r in rs],
            "constant": const, "size_constant": size,
            "status": [r["status"] for r in rs],
            "input_angles": all(by_input[r["input"]]["classification"]["satisfies_theorem_5_2"]
                                for r in rs),
            "inside": inside, "growth": g, "size_growth": growth(ks, size), "findings": [],
        }
        if inside and g["verdict"] == "growing":
            rec["findings"].append(
                f"max lfs/lfs_0 grows as eps shrinks: ~eps^-{g['slope']:.3f} "
                f"(stderr {g['stderr']:.3f}) over k >= {GROWTH_FROM}")
        out.append(rec)
    out.sort(key=lambda r: (r["family"], r["engine"], r["rho3"], r["rho2"] or 0.0))
    return out


def summary_table(runs: list[dict[str, Any]], configs: list[Config]) -> list[dict[str, Any]]:
    """Per configuration: the largest constants (inside the angle hypotheses, and over all
    inputs), the size constant's range, and run counts by status."""
    out = []
    for cfg in configs:
        rs = [r for r in runs if r["config"] == cfg.label]
        ok = [r for r in rs if r["constant"] is not None]
        ins = [r for r in ok if r["hypotheses"]["input_angles"]]
        size = [r["size"]["vertices_per_integral"] for r in ok
                if (r.get("size") or {}).get("vertices_per_integral") is not None]
        worst = max(ins, key=lambda r: r["constant"]) if ins else None
        out.append({
            "config": cfg.label, "engine": cfg.engine, "rho3": cfg.rho3, "rho2": cfg.rho2,
            "rho_inside": bool(cfg.rho3 > RHO3_THRESHOLD
                               and (cfg.rho2 is None or cfg.rho2 > RHO2_THRESHOLD)),
            "runs": len(rs),
            "by_status": {s: sum(r["status"] == s for r in rs) for s in RUN_STATUSES
                          if any(r["status"] == s for r in rs)},
            "measured": len(ok),
            "max_constant_inside_angles": None if worst is None else worst["constant"],
            "argmax_inside_angles": None if worst is None else worst["input"],
            "max_constant_all": max((r["constant"] for r in ok), default=None),
            "median_constant_all": float(np.median([r["constant"] for r in ok])) if ok else None,
            "size_constant_min": min(size, default=None),
            "size_constant_max": max(size, default=None),
            "findings": sum(len(r["findings"]) for r in rs),
        })
    return out


def _jsonable(o: Any) -> Any:
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items() if not str(k).startswith("_")}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, Fraction):
        return str(o)
    if isinstance(o, np.generic):
        return _jsonable(o.item())
    if isinstance(o, np.ndarray):
        return _jsonable(o.tolist())
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return o


def _same_input(old: dict[str, Any], new: dict[str, Any]) -> bool:
    """An earlier document's input record describes the same input as ``new``: same name,
    family, k, volume, counts and Theorem 5.2 classification."""
    return all(old.get(k) == new.get(k) for k in ("name", "family", "k", "volume", "counts")) \
        and _jsonable(old.get("classification")) == _jsonable(new.get("classification"))


def _reusable_integrals(previous: dict[str, Any] | None, in_recs: dict[str, dict[str, Any]]
                        ) -> dict[str, dict[str, Any]]:
    """The integrals of ``previous`` (deterministic: TetGen's domain and a fixed subdivision)
    for the inputs it describes exactly as now, when they were computed (status ok)."""
    if previous is None:
        return {}
    out = {}
    for old in previous.get("inputs") or []:
        new = in_recs.get(old.get("name"))
        integral = old.get("integral") or {}
        if new is not None and integral.get("status") == "ok" and _same_input(old, new):
            out[new["name"]] = integral
    return out


def merge_previous(previous: dict[str, Any], inputs: list[dict[str, Any]],
                   runs: list[dict[str, Any]], configs: list[Config],
                   engine_info: list[dict[str, Any]], bound: float | None
                   ) -> tuple[list[dict[str, Any]], list[dict[str, Any]], list[Config],
                              list[dict[str, Any]]]:
    """Merge this run into an earlier certification document: the runs of this run replace
    those of the same (input, configuration); the earlier runs of other configurations are
    kept (their findings re-judged under ``bound``) for the inputs whose description is
    unchanged (an input that changed keeps only the new runs, and is reported in the log of
    the caller through its missing rows); inputs only in the earlier document are kept with
    their runs. Returns (inputs, runs, configurations, engine descriptions), in the earlier
    document's order with new entries after."""
    new_inputs = {i["name"]: i for i in inputs}
    new_keys = {(r["input"], r["config"]) for r in runs}
    new_labels = {c.label for c in configs}
    kept_inputs = [i for i in previous.get("inputs") or []
                   if i["name"] not in new_inputs or _same_input(i, new_inputs[i["name"]])]
    kept_names = {i["name"] for i in kept_inputs}
    merged_inputs = [new_inputs.get(i["name"], i) for i in kept_inputs]
    merged_inputs += [i for i in inputs if i["name"] not in kept_names]
    old_runs = [dict(r) for r in previous.get("runs") or []
                if r["input"] in kept_names and (r["input"], r["config"]) not in new_keys]
    for r in old_runs:
        r["findings"] = _findings(r, bound)
    order = {i["name"]: n for n, i in enumerate(merged_inputs)}
    old_cfgs = [Config(t["engine"], float(t["rho3"]),
                       None if t.get("rho2") is None else float(t["rho2"]))
                for t in previous.get("table") or []]
    merged_cfgs = [next((c for c in configs if c.label == o.label), o) for o in old_cfgs]
    merged_cfgs += [c for c in configs if c.label not in {o.label for o in old_cfgs}]
    cfg_order = {c.label: n for n, c in enumerate(merged_cfgs)}
    merged_runs = sorted(old_runs + runs, key=lambda r: (order.get(r["input"], len(order)),
                                                         cfg_order.get(r["config"], 0)))
    # a configuration none of whose runs survived (all its inputs changed) is dropped
    present = {r["config"] for r in merged_runs}
    merged_cfgs = [c for c in merged_cfgs if c.label in present or c.label in new_labels]
    engines = {e["name"]: e for e in (previous.get("run") or {}).get("engines") or []}
    engines.update({e["name"]: e for e in engine_info})
    return merged_inputs, merged_runs, merged_cfgs, [engines[k] for k in sorted(engines)]


def certify(inputs: list[CertInput], configs: list[Config], *, budget: float = 30.0,
            measure_budget: float = 300.0, workers: int = 2, bound: float | None = None,
            log: Callable[[str], None] = print, command: str = "",
            previous: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run every configuration on every input; the certification document (JSON-ready).

    With ``previous`` (an earlier certification document), the result is merged into it
    (:func:`merge_previous`): the integrals of inputs it holds are reused, not recomputed,
    and its runs of configurations not run now are kept."""
    t0 = time.perf_counter()
    engines = sorted({c.engine for c in configs})
    engine_info = [get_engine(e).describe() for e in engines]
    available = {d["name"]: d["available"] for d in engine_info}
    callers = _Callers({"engine": budget, "measure": measure_budget})
    plcs = {i.name: i.build() for i in inputs}
    in_recs: dict[str, dict[str, Any]] = {}
    for inp in inputs:
        plc = plcs[inp.name]
        in_recs[inp.name] = {
            "name": inp.name, "family": inp.family, "k": inp.k,
            "eps": None if inp.eps is None else float(inp.eps),
            "volume": None if inp.volume is None else str(inp.volume), "reason": inp.reason,
            "counts": {"vertices": plc.n_vertices, "facets": len(plc.facets)},
            "classification": classify_input(plc),
            "claimed_theorem_5_2": inp.claimed_theorem_5_2,
        }
    results: dict[tuple[str, str], Any] = {}
    reused = _reusable_integrals(previous, in_recs)
    tasks: list[tuple[str, CertInput, Config | None]] = []
    for inp in inputs:
        if inp.name in reused:
            results[(inp.name, "")] = reused[inp.name]
        else:
            tasks.append(("integral", inp, None))
        tasks += [("run", inp, c) for c in configs]
    lock = threading.Lock()
    done = [0]
    interrupted = False

    def work(task: tuple[str, CertInput, Config | None]) -> None:
        kind, inp, cfg = task
        plc = plcs[inp.name]
        if kind == "integral":
            rec, _dom = domain_integral(inp, plc, callers, budget, measure_budget)
            key = (inp.name, "")
            line = f"integral {rec['status']}" + (
                f" I={rec['estimate']:.4g} ({rec['evaluations']} evaluations)"
                if rec["status"] == "ok" else f" ({rec['message'][:80]})")
        else:
            assert cfg is not None
            if not available.get(cfg.engine):
                rec = {"input": inp.name, "family": inp.family, "k": inp.k,
                       "eps": None if inp.eps is None else float(inp.eps),
                       "engine": cfg.engine, "config": cfg.label, "rho3": cfg.rho3,
                       "rho2": cfg.rho2, "status": "skipped",
                       "message": next(d["detail"] for d in engine_info
                                       if d["name"] == cfg.engine),
                       "wall_s": 0.0, "time_s": None, "complete": None,
                       "measure_status": "not-run", "measure": None, "constant": None}
            else:
                rec = run_one(inp, plc, cfg, callers, budget)
            key = (inp.name, cfg.label)
            c = rec["constant"]
            line = f"{cfg.label}: {rec['status']}" + (
                f" lfs/lfs0 {c:.3g}" if c is not None else f" {rec['message'][:80]}")
        with lock:
            results[key] = rec
            done[0] += 1
            log(f"[{done[0]}/{len(tasks)}] {inp.name}: {line}")

    try:
        with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
            for f in [pool.submit(work, t) for t in tasks]:
                f.result()
    except KeyboardInterrupt:
        interrupted = True
    finally:
        callers.close()
    # the size integral of inputs TetGen could not tetrahedralize: on an engine output
    fallback = _Callers({"engine": budget, "measure": measure_budget})
    try:
        for inp in inputs:
            ir = results.get((inp.name, ""))
            if ir is None or ir["status"] == "ok":
                continue
            mesh = next((results[(inp.name, c.label)].get("_mesh") for c in configs
                         if results.get((inp.name, c.label), {}).get("_mesh") is not None), None)
            if mesh is not None and not interrupted:
                results[(inp.name, "")] = _integral_on(plcs[inp.name], mesh,
                                                       f"{mesh.engine} output", fallback,
                                                       measure_budget)
    finally:
        fallback.close()
    runs = []
    for inp in inputs:
        in_recs[inp.name]["integral"] = results.get(
            (inp.name, ""), {"status": "not-run", "message": "interrupted", "domain": None})
        integral = in_recs[inp.name]["integral"]
        for cfg in configs:
            r = results.get((inp.name, cfg.label))
            if r is None:
                continue
            r.pop("_mesh", None)
            r["hypotheses"] = hypotheses(cfg, in_recs[inp.name]["classification"])
            nv = ((r.get("measure") or {}).get("counts") or {}).get("vertices")
            est = integral.get("estimate") if integral.get("status") == "ok" else None
            r["size"] = {"vertices": nv, "integral": est,
                         "vertices_per_integral": nv / est if nv and est else None}
            r["findings"] = _findings(r, bound)
            runs.append(r)
    inputs_json = [in_recs[i.name] for i in inputs]
    engine_list = engine_info
    new_configs = list(configs)
    if previous is not None:
        inputs_json, runs, configs, engine_list = merge_previous(
            previous, inputs_json, runs, configs, engine_info, bound)
    fams = family_series(runs, inputs_json)
    findings = [{"where": f"{r['input']} / {r['config']}", "finding": f}
                for r in runs for f in r["findings"]]
    findings += [{"where": f"family {f['family']} / {f['config']}", "finding": x}
                 for f in fams for x in f["findings"]]
    from harness.generators.families3d import EPS_KS

    doc = {
        "schema": SCHEMA_ID,
        "created": _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat(),
        "command": command,
        "run": {
            "engines": engine_list, "budget_s": budget, "measure_budget_s": measure_budget,
            "workers": workers, "bound": bound,
            "ks": sorted({i.k for i in inputs if i.k is not None}) or list(EPS_KS),
            "rho3": sorted({c.rho3 for c in configs}),
            "rho2": sorted({c.rho2 for c in configs if c.rho2 is not None}),
            "thresholds": {"rho3_gt": RHO3_THRESHOLD, "rho2_gt": RHO2_THRESHOLD,
                           "growth_from_k": GROWTH_FROM, "growth_slope": GROWTH_SLOPE},
            "host": {"python": platform.python_version(), "machine": platform.machine(),
                     "cpus": os.cpu_count()},
            "wall_s": round(time.perf_counter() - t0, 1), "interrupted": interrupted,
            "merged_from": [] if previous is None else [
                *((previous.get("run") or {}).get("merged_from") or []),
                {"created": previous.get("created"), "command": previous.get("command"),
                 "wall_s": (previous.get("run") or {}).get("wall_s"),
                 "budget_s": (previous.get("run") or {}).get("budget_s"),
                 "configs_kept": sorted({r["config"] for r in runs
                                         if r["config"] not in {c.label for c in new_configs}})}],
        },
        "inputs": inputs_json,
        "runs": runs,
        "families": fams,
        "table": summary_table(runs, configs),
        "findings": findings,
    }
    return _jsonable(doc)


# --------------------------------------------------------------------------- schema


def validate_certification(doc: Any) -> list[str]:
    """Problems with ``doc`` as a certification of schema :data:`SCHEMA_ID`; empty if valid."""
    if not isinstance(doc, dict):
        return ["certification is not a JSON object"]
    errs = []
    if doc.get("schema") != SCHEMA_ID:
        errs.append(f"schema is {doc.get('schema')!r}, expected {SCHEMA_ID!r}")
    for key, typ in (("run", dict), ("inputs", list), ("runs", list), ("families", list),
                     ("table", list), ("findings", list)):
        if not isinstance(doc.get(key), typ):
            errs.append(f"missing or mistyped top-level field {key!r}")
    if errs:
        return errs
    names = {i.get("name") for i in doc["inputs"]}
    for i, inp in enumerate(doc["inputs"]):
        for k in ("name", "family", "k", "classification", "integral"):
            if k not in inp:
                errs.append(f"inputs[{i}] lacks {k!r}")
    for i, r in enumerate(doc["runs"]):
        where = f"runs[{i}] ({r.get('input')}/{r.get('config')})"
        for k in ("input", "engine", "config", "rho3", "status", "measure_status", "constant",
                  "size", "hypotheses", "findings"):
            if k not in r:
                errs.append(f"{where} lacks {k!r}")
        if r.get("input") not in names:
            errs.append(f"{where}: input not listed in 'inputs'")
        if r.get("status") not in RUN_STATUSES:
            errs.append(f"{where}: status {r.get('status')!r} not in {RUN_STATUSES}")
        if r.get("measure_status") not in MEASURE_STATUSES:
            errs.append(f"{where}: measure_status {r.get('measure_status')!r}")
        c = r.get("constant")
        if c is not None and not isinstance(c, (int, float)):
            errs.append(f"{where}: constant has type {type(c).__name__}")
        if r.get("status") != "ok" and c is not None:
            errs.append(f"{where}: a constant without a mesh")
    for i, f in enumerate(doc["families"]):
        g = f.get("growth") or {}
        if g.get("verdict") not in VERDICTS:
            errs.append(f"families[{i}]: growth verdict {g.get('verdict')!r}")
    return errs


# --------------------------------------------------------------------------- CLI


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "certify", help="measure the constants of Theorem 5.2 / Corollary 5.3 per engine",
        description="Mesh the eps families (k = 1..10) and the 3D catalogue with every engine "
                    "and radius-edge bound; measure max lfs/lfs_0 and vertices / integral of "
                    "lfs^-3; write OUT/certification.json, OUT/index.html, OUT/README.md.")
    p.add_argument("--out", default=DEFAULT_OUT, help=f"output folder ({DEFAULT_OUT})")
    p.add_argument("--engines", nargs="+", default=None,
                   help=f"engines (default {OURS} {' '.join(THIRD_PARTY)}; an unavailable one "
                        "is recorded as skipped)")
    p.add_argument("--families", nargs="+", default=None, help="eps families (default all)")
    p.add_argument("--ks", nargs="+", type=int, default=None, help="k values (default 1..10)")
    p.add_argument("--no-catalogue", action="store_true", help="only the eps families")
    p.add_argument("--inputs", nargs="+", default=None, help="only inputs with these names")
    p.add_argument("--rho3", nargs="+", type=float, default=None,
                   help="tetrahedron radius-edge bounds (default 2 2.828427... 3)")
    p.add_argument("--rho2", nargs="+", type=float, default=None,
                   help="facet radius-edge bounds, ours only (default 1.414213... 2)")
    p.add_argument("--budget", type=float, default=30.0, help="seconds per engine run (30)")
    p.add_argument("--measure-budget", type=float, default=300.0,
                   help="seconds per measurement (300)")
    p.add_argument("--workers", type=int, default=2, help="runs in parallel (2)")
    p.add_argument("--bound", type=float, default=None,
                   help="an explicit 1 + C_1: inside the hypotheses a larger ratio is a finding")
    p.add_argument("--merge", action="store_true",
                   help="merge into OUT/certification.json: reuse its integrals, replace its runs "
                        "of the configurations run now, keep the others (e.g. --engines "
                        "incremesh3d --merge re-runs ours only)")
    p.add_argument("--rerender", action="store_true",
                   help="only re-render the pages from OUT/certification.json")
    p.set_defaults(func=run)


def _read_snapshot(path: str, who: str) -> dict | None:
    """The snapshot at ``path``, or None after one line on stderr saying why it is unreadable."""
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, json.JSONDecodeError) as exc:
        print(f"harness certify: {who}cannot read {path}: {exc}", file=sys.stderr)
        return None


def run(ns: argparse.Namespace) -> int:
    from harness.certify_report import render

    path = os.path.join(ns.out, "certification.json")
    if ns.rerender:
        doc = _read_snapshot(path, "")
        if doc is None:
            return 2
        render(doc, ns.out)
        print(f"harness certify: re-rendered {ns.out}")
        return 0
    engines = ns.engines or [OURS, *THIRD_PARTY]
    unknown = [e for e in engines if e not in ENGINES or 3 not in ENGINES[e].dims]
    if unknown:
        print(f"harness certify: unknown or non-3D engines {unknown}", file=sys.stderr)
        return 2
    try:
        inputs = certification_inputs(ns.ks, ns.families, catalogue=not ns.no_catalogue)
    except (KeyError, ValueError) as exc:
        print(f"harness certify: {exc}", file=sys.stderr)
        return 2
    if ns.inputs:
        inputs = [i for i in inputs if i.name in set(ns.inputs)]
    if not inputs:
        print("harness certify: no inputs selected", file=sys.stderr)
        return 2
    previous = None
    if ns.merge:
        previous = _read_snapshot(path, "--merge ")
        if previous is None:
            return 2
        bad = validate_certification(previous)
        if bad:
            print(f"harness certify: --merge: {path} is not a valid certification: {bad[0]}",
                  file=sys.stderr)
            return 2
    configs = configurations(engines, ns.rho3 or RHO3, ns.rho2 or RHO2)
    command = "harness certify " + " ".join(sys.argv[2:]) if len(sys.argv) > 1 else ""
    doc = certify(inputs, configs, budget=ns.budget, measure_budget=ns.measure_budget,
                  workers=ns.workers, bound=ns.bound, command=command.strip(),
                  previous=previous)
    problems = validate_certification(doc)
    os.makedirs(ns.out, exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(doc, fh, indent=1, sort_keys=False)
        fh.write("\n")
    os.replace(tmp, path)
    render(doc, ns.out)
    n = len(doc["findings"])
    print(f"harness certify: {len(doc['runs'])} runs on {len(doc['inputs'])} inputs in "
          f"{doc['run']['wall_s']:.0f} s, {n} finding(s); wrote {ns.out}")
    for f in doc["findings"][:20]:
        print(f"  {f['where']}: {f['finding']}")
    for p in problems:
        print(f"harness certify: schema problem: {p}", file=sys.stderr)
    return 1 if n or problems else 0
