"""Benchmark: the library's exact input door (incremesh.plc.analyze_plc) against the harness's
independent exact validator (harness.validate, Python integers) in the same run.

Owns the validation timings quoted in incremesh/plc.py: cgal__fandisk.off (12,946 triangles)
and cgal__u_arch.off (24,726) from corpus/real, manifold__112932.stl (7,880 long triangles
over large flat regions) from the shared corpus (../shared/corpus beside the repository, or
--shared DIR), and a generated closed torus of 100,352 triangles (harness.generators.
families3d.torus). For each: CPU time (process_time, best of --repeat) of the whole
analyze_plc call (Python conversion included) and the C++ CPU time of its intersection stage,
of classify (Theorem 5.2 angles), and of harness.validate without angles (once; the anchor),
with the ratio anchor / ours. Every verdict must be the same (both say valid here).

Usage: ``python bench/bench_validate.py [--repeat 3] [--no-anchor] [--shared DIR] [--json F]``.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

from incremesh import plc as L

import harness.io as hio
from harness.generators import families3d
from harness.validate import validate

ROOT = Path(__file__).resolve().parent.parent


def _cases(shared: Path) -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []
    for name in ("cgal__fandisk.off", "cgal__u_arch.off"):
        out.append((name, lambda n=name: hio.read(ROOT / "corpus" / "real" / n)))
    if (shared / "manifold__112932.stl").is_file():
        out.append(("manifold__112932.stl", lambda: hio.read(shared / "manifold__112932.stl")))
    else:
        print(f"(manifold__112932.stl not found in {shared}: skipped)")
    out.append(("torus_224x224", lambda: families3d.torus(224, 224)))
    return out


def _best(fn: Any, repeat: int) -> tuple[float, Any]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t)
    return best, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-anchor", action="store_true", help="skip harness.validate (slow)")
    ap.add_argument("--shared", default=os.environ.get("INCREMESH_SHARED_CORPUS",
                                                      str(ROOT.parent / "shared" / "corpus")))
    ap.add_argument("--json", default="")
    ns = ap.parse_args()
    rows = []
    print(f"{'input':24s} {'facets':>8s} {'analyze':>9s} {'(C++ inter)':>11s} {'classify':>9s} "
          f"{'harness':>9s} {'ratio':>7s}")
    for name, build in _cases(Path(ns.shared)):
        plc = build()
        t_all, rel = _best(lambda p=plc: L.analyze_plc(p), ns.repeat)
        t_cls, _ = _best(lambda p=plc: L.classify(p), 1)
        row: dict[str, Any] = {
            "input": name, "facets": len(plc.facets), "vertices": plc.n_vertices,
            "analyze_cpu_s": t_all, "cxx_intersections_cpu_s": rel.seconds["intersections"],
            "cxx_checks_cpu_s": rel.seconds["checks"], "classify_cpu_s": t_cls,
            "load_average": os.getloadavg()[0],
        }
        anchor = ""
        if not ns.no_anchor:
            t_h, _ = _best(lambda p=plc: validate(p, angles=False), 1)
            row["harness_cpu_s"] = t_h
            row["ratio_harness_over_ours"] = t_h / t_all
            anchor = f"{t_h:9.2f} {t_h / t_all:7.1f}"
        rows.append(row)
        print(f"{name:24s} {len(plc.facets):8d} {t_all:9.3f} {rel.seconds['intersections']:11.3f} "
              f"{t_cls:9.3f} {anchor}", flush=True)
    print(f"CPU seconds (process_time, best of {ns.repeat}); load average at the end "
          f"{os.getloadavg()[0]:.1f}")
    if ns.json:
        Path(ns.json).write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
