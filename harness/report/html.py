"""Rendering a run's summary (schema ``incremesh-report/1``) as ``index.html`` with plots.

Owns :func:`write_html`: an overview matrix (case x engine, coloured by verdict), the engines
and what each promises, plots made with matplotlib's Agg backend and written beside the HTML
(time against size, radius-edge and angle distributions per engine, lfs ratio distributions),
and one section per case with its numbers, failed checks and mesh pictures. Everything is
drawn from ``summary.json``'s content alone, so a report can be re-rendered from the JSON.
"""

from __future__ import annotations

import html
import os
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

COLORS = {
    "incremesh": "#d62728",
    "incremesh3d": "#d62728",
    "triangle": "#1f77b4",
    "cgal-mesh2": "#2ca02c",
    "tetgen": "#9467bd",
    "cgal-mesh3": "#ff7f0e",
    "cgal-conform2": "#17becf",
}
VERDICT_BG = {
    "pass": "#d8f3dc",
    "fail": "#ffccd5",
    "incomplete": "#fff3bf",
    "error": "#ffd6a5",
    "unchecked": "#e9ecef",
    "skipped": "#f8f9fa",
}

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:24px;color:#222;max-width:1400px}
h1{margin-bottom:4px} h2{border-bottom:2px solid #ddd;padding-bottom:4px;margin-top:36px}
table{border-collapse:collapse;margin:8px 0 16px 0;font-size:13px}
th,td{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}
th{background:#f1f3f5} td.num{text-align:right;font-variant-numeric:tabular-nums}
.muted{color:#777;font-size:12px} .pics{display:flex;flex-wrap:wrap;gap:10px}
.pics figure{margin:0;border:1px solid #ddd;padding:4px;background:#fff}
.pics figcaption{font-size:12px;text-align:center}
.plots img{width:48%;border:1px solid #eee;margin:4px;vertical-align:top}
code{background:#f1f3f5;padding:1px 4px;border-radius:3px;font-size:12px}
details{margin:4px 0} summary{cursor:pointer}
table.wit{font-size:11px;margin:0} table.wit th,table.wit td{padding:1px 4px}
"""


def _e(x: Any) -> str:
    return html.escape(str(x))


def _fmt(x: Any, nd: int = 3) -> str:
    if x is None:
        return "&ndash;"
    if isinstance(x, float):
        if not np.isfinite(x):
            return "&infin;" if x > 0 else "&minus;&infin;"
        if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
            return f"{x:.{nd}e}"
        return f"{x:.{nd}f}".rstrip("0").rstrip(".") if "." in f"{x:.{nd}f}" else f"{x:.{nd}f}"
    return _e(x)


def _secs(x: Any) -> str:
    """A duration for people: microseconds, milliseconds or seconds."""
    if x is None:
        return "&ndash;"
    x = float(x)
    if x < 1e-3:
        return f"{x * 1e6:.0f} &micro;s"
    if x < 1.0:
        return f"{x * 1e3:.1f} ms"
    return f"{x:.2f} s"


def _q(rec: dict[str, Any], key: str, stat: str) -> Any:
    q = rec.get("quality") or {}
    return (q.get(key) or {}).get(stat)


def _color(engine: str) -> str:
    return COLORS.get(engine, "#555555")


# --- plots ------------------------------------------------------------------------------


def _plot_time_vs_size(records: list[dict[str, Any]], path: str) -> bool:
    pts = [
        (r["engine"], r["counts"]["cells"], r["time_s"])
        for r in records
        if r["status"] == "ok" and r["time_s"] and r["counts"] and r["counts"]["cells"]
    ]
    if not pts:
        return False
    fig, ax = plt.subplots(figsize=(6, 4.2), dpi=100)
    for eng in sorted({p[0] for p in pts}):
        xs = [p[1] for p in pts if p[0] == eng]
        ys = [p[2] for p in pts if p[0] == eng]
        ax.scatter(xs, ys, label=eng, color=_color(eng), s=28, alpha=0.85)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cells in output")
    ax.set_ylabel("engine time (s)")
    ax.set_title("Time against size (each point: one case)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def _sum_hist(records: list[dict[str, Any]], key: str) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for r in records:
        h = (r.get("histograms") or {}).get(key)
        if r["status"] != "ok" or not h or not h["n"]:
            continue
        bins, counts = np.asarray(h["bins"]), np.asarray(h["counts"], dtype=float)
        if r["engine"] in out:
            out[r["engine"]] = (bins, out[r["engine"]][1] + counts)
        else:
            out[r["engine"]] = (bins, counts)
    return out


def _plot_hist(
    ax: Any,
    hists: dict[str, tuple[np.ndarray, np.ndarray]],
    xlabel: str,
    bound: float | None = None,
) -> None:
    for eng, (bins, counts) in sorted(hists.items()):
        tot = counts.sum()
        if tot == 0:
            continue
        ax.stairs(
            counts / tot, bins, label=f"{eng} ({int(tot)} cells)", color=_color(eng), linewidth=1.6
        )
    if bound is not None:
        ax.axvline(bound, color="k", linestyle="--", linewidth=1, label=f"bound {bound:.3g}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("fraction of cells")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)


def _plot_quality(records: list[dict[str, Any]], dim: int, path: str, bound: float | None) -> bool:
    rs = [r for r in records if r["dim"] == dim]
    re = _sum_hist(rs, "radius_edge")
    if not re:
        return False
    akey, alabel = (
        ("min_angle_deg", "minimum angle of triangle (deg)")
        if dim == 2
        else ("min_dihedral_deg", "minimum dihedral angle of tet (deg)")
    )
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), dpi=100)
    _plot_hist(axes[0], re, "radius-edge ratio (last bin: >= 4)", bound)
    _plot_hist(axes[1], _sum_hist(rs, akey), alabel)
    axes[1].set_xlim(0, 90 if dim == 3 else 70)
    fig.suptitle(f"{dim}D quality distributions, all cases pooled")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def _plot_lfs(records: list[dict[str, Any]], path: str) -> bool:
    """The distribution of lfs/lfs_0 over output vertices, per engine, all cases pooled."""
    rs = [r for r in records if r.get("lfs_ratio")]
    hists: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for r in rs:
        h = r["lfs_ratio"].get("histogram")
        if not h:
            continue
        b, c = np.asarray(h["bins"]), np.asarray(h["counts"], dtype=float)
        hists[r["engine"]] = (b, hists[r["engine"]][1] + c) if r["engine"] in hists else (b, c)
    if not hists:
        return False
    fig, ax = plt.subplots(figsize=(6.4, 3.8), dpi=100)
    _plot_hist(ax, hists, "lfs(p) / lfs_0(p) per output vertex (log scale)")
    ax.set_xscale("log")
    ax.set_ylabel("fraction of vertices")
    ax.set_title("Local feature size ratio (Corollary 5.3), all cases", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def _plot_lfs_cases(records: list[dict[str, Any]], path: str) -> bool:
    """max lfs/lfs_0 per case and engine: one row per case (readable at any number of cases),
    sorted by the largest ratio, the figure as tall as the rows need."""
    pts = [
        (r["case"], r["engine"], float(r["lfs_ratio"]["max"]))
        for r in records
        if r.get("lfs_ratio") and r["lfs_ratio"].get("max") is not None
        and np.isfinite(r["lfs_ratio"]["max"]) and r["lfs_ratio"]["max"] > 0
    ]  # fmt: skip
    if not pts:
        return False
    worst: dict[str, float] = {}
    for c, _, y in pts:
        worst[c] = max(worst.get(c, 0.0), y)
    cases = sorted(worst, key=lambda c: (worst[c], c))
    row = {c: i for i, c in enumerate(cases)}
    height = 1.4 + 0.2 * len(cases)
    fig, ax = plt.subplots(figsize=(7.5, height), dpi=100)
    engines = sorted({e for _, e, _ in pts})
    for k, eng in enumerate(engines):
        off = (k - (len(engines) - 1) / 2) * 0.12  # engines side by side within a row
        xs = [y for _, e, y in pts if e == eng]
        ys = [row[c] + off for c, e, _ in pts if e == eng]
        ax.scatter(xs, ys, label=eng, color=_color(eng), s=18, zorder=3)
    ax.set_yticks(range(len(cases)))
    ax.set_yticklabels(cases, fontsize=7)
    ax.set_ylim(-0.7, len(cases) - 0.3)
    ax.set_xscale("log")
    ax.set_xlabel("max over output vertices of lfs / lfs_0  (the empirical 1 + C1)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.grid(True, axis="y", alpha=0.12)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("Largest lfs ratio per case (Corollary 5.3)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


def _plot_case_quality(
    case: str, records: list[dict[str, Any]], path: str, bound: float | None
) -> bool:
    rs = [r for r in records if r["case"] == case and r["status"] == "ok" and r.get("histograms")]
    if not rs:
        return False
    fig, ax = plt.subplots(figsize=(5.2, 3.2), dpi=100)
    _plot_hist(ax, _sum_hist(rs, "radius_edge"), "radius-edge ratio", bound)
    ax.set_title(f"{case}: radius-edge distribution", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


# --- html -------------------------------------------------------------------------------


def _cell(rec: dict[str, Any] | None) -> str:
    if rec is None:
        return '<td class="muted">&ndash;</td>'
    v = rec["verdict"]
    s = rec["checks"].get("summary") or {}
    if v in ("pass", "fail", "incomplete"):
        txt = f"{v} ({s.get('pass', 0)} pass"
        if s.get("fail"):
            txt += f", {s['fail']} fail"
        if s.get("incomplete"):
            txt += f", {s['incomplete']} incomplete"
        if s.get("not_promised"):
            txt += f", {s['not_promised']} not promised"
        if s.get("error"):
            txt += f", {s['error']} check errors"
        txt += ")"
    elif v == "unchecked" and s.get("error"):
        txt = f"{s.get('pass', 0)} pass, {s['error']} check errors"
    elif v == "unchecked":
        txt = "meshed, unchecked"
    elif v == "skipped":
        txt = "skipped"
    else:
        txt = rec["status"]
    title = _e(rec["message"] or rec["checks"].get("message") or "")
    return f'<td style="background:{VERDICT_BG.get(v, "#fff")}" title="{title}">{_e(txt)}</td>'


WITNESS_ROWS = 5  # rows of a witness table shown (the rest counted)


def _wval(x: Any) -> str:
    """A witness value, compactly: numbers to 6 digits, points as (x, y), short lists joined."""
    if isinstance(x, bool) or x is None:
        return _e(x)
    if isinstance(x, float):
        return _e(f"{x:.6g}")
    if isinstance(x, int):
        return _e(x)
    if isinstance(x, (list, tuple)):
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in x):
            inner = ", ".join(_wval(v) for v in x[:8]) + (", ..." if len(x) > 8 else "")
            return f"({inner})" if len(x) in (2, 3) and any(isinstance(v, float) for v in x) \
                else f"[{inner}]"  # fmt: skip
        if all(isinstance(v, (list, tuple)) for v in x):
            return " ".join(_wval(v) for v in x[:4]) + (" ..." if len(x) > 4 else "")
    if isinstance(x, dict):
        return ", ".join(f"{_e(k)}={_wval(v)}" for k, v in list(x.items())[:6])
    return _e(str(x)[:80])


def witness_html(w: Any) -> str:
    """A check's witness as small tables: a list of records becomes a table with one row per
    record (the first WITNESS_ROWS shown), a dict of scalars a two-column table, a dict of
    such parts one captioned table per key."""
    if isinstance(w, list) and w and all(isinstance(r, dict) for r in w):
        keys: list[str] = []
        for r in w:
            keys += [k for k in r if k not in keys]
        head = "".join(f"<th>{_e(k)}</th>" for k in keys)
        body = "".join(
            "<tr>" + "".join(f"<td>{_wval(r.get(k))}</td>" for k in keys) + "</tr>"
            for r in w[:WITNESS_ROWS]
        )
        more = f"<tr><td colspan={len(keys)} class=muted>{len(w) - WITNESS_ROWS} more</td></tr>" \
            if len(w) > WITNESS_ROWS else ""  # fmt: skip
        return f"<table class=wit><tr>{head}</tr>{body}{more}</table>"
    if isinstance(w, dict):
        if all(not isinstance(v, (dict, list)) or _flat(v) for v in w.values()):
            return "<table class=wit>" + "".join(
                f"<tr><th>{_e(k)}</th><td>{_wval(v)}</td></tr>" for k, v in w.items()
            ) + "</table>"  # fmt: skip
        return "".join(
            f"<div class=muted>{_e(k)}</div>{witness_html(v)}" for k, v in w.items()
        )
    return _wval(w)


def _flat(v: Any) -> bool:
    """A list of numbers or of number lists (a point, a few points): shown in one cell."""
    return isinstance(v, list) and all(
        isinstance(x, (int, float)) or (isinstance(x, list) and all(
            isinstance(y, (int, float)) for y in x)) for x in v
    )  # fmt: skip


def _check_details(rec: dict[str, Any]) -> str:
    chk = rec["checks"]
    if chk["status"] != "ok":
        return f'<span class="muted">checks {chk["status"]}: {_e(chk.get("message", ""))}</span>'
    rows = []
    for c in chk["results"]:
        bg = {
            "pass": "#d8f3dc",
            "fail": "#ffccd5",
            "incomplete": "#fff3bf",
            "not-promised": "#e9ecef",
            "error": "#ffd6a5",
        }.get(c["outcome"], "#fff")
        wit = c.get("witness")
        wit_s = witness_html(wit) if wit not in (None, [], {}) else ""
        rows.append(
            f'<tr><td>{_e(c["name"])}</td><td style="background:{bg}">{_e(c["outcome"])}</td>'
            f"<td>{_e(c.get('message', ''))[:400]}</td><td>{wit_s}</td></tr>"
        )
    return (
        f"<details><summary>{rec['engine']}: {len(chk['results'])} checks</summary>"
        "<table><tr><th>check</th><th>outcome</th><th>message</th><th>witness</th></tr>"
        + "".join(rows)
        + "</table></details>"
    )


def _min_angle_text(b: dict[str, Any], dim: int) -> str:
    """The minimum angle a 2D radius-edge bound implies (1 / (2 sin theta)); a 3D bound implies
    no dihedral angle (slivers meet any radius-edge bound), so nothing is said in 3D."""
    if dim != 2 or b.get("min_angle_deg") is None:
        return ""
    return f" (min angle {_fmt(b['min_angle_deg'], 1)}&deg;)"


def _case_table(recs: list[dict[str, Any]], dim: int) -> str:
    ang = ("min angle", "min_angle_deg") if dim == 2 else ("min dihedral", "min_dihedral_deg")
    cells = "triangles" if dim == 2 else "tetrahedra"
    head = ["engine", "status", "verdict", "vertices", cells, "max radius-edge", f"{ang[0]} (deg)",
            "max lfs/lfs_0", "Hausdorff (rel.)", "engine time", "process wall", "switches / message"]  # fmt: skip
    rows = ["<tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for r in recs:
        cnt = r.get("counts") or {}
        hd = r.get("hausdorff") or {}
        hds = (
            _fmt(hd.get("relative"), 2)
            if hd.get("status") == "ok"
            else f'<span class="muted">{_e(hd.get("status", ""))}</span>'
        )
        lfs = (r.get("lfs_ratio") or {}).get("max")
        note = r["switches"] or ""
        if r["message"]:
            note = (note + " &mdash; " if note else "") + _e(r["message"][:300])
        rows.append(
            f"<tr><td><b style='color:{_color(r['engine'])}'>{_e(r['engine'])}</b></td><td>{_e(r['status'])}</td>"
            f'<td style="background:{VERDICT_BG.get(r["verdict"], "#fff")}">{_e(r["verdict"])}</td>'
            f"<td class=num>{_fmt(cnt.get('vertices'))}</td><td class=num>{_fmt(cnt.get('cells'))}</td>"
            f"<td class=num>{_fmt(_q(r, 'radius_edge', 'max'))}</td><td class=num>{_fmt(_q(r, ang[1], 'min'), 2)}</td>"
            f"<td class=num>{_fmt(lfs)}</td><td class=num>{hds}</td><td class=num>{_secs(r['time_s'])}</td>"
            f"<td class=num>{_secs(r['wall_s'])}</td><td class=muted>{note}</td></tr>"
        )
    return "<table>" + "".join(rows) + "</table>"


def _theorem_5_2(recs: list[dict[str, Any]]) -> str:
    """Whether the input meets the hypotheses of Theorem 5.2, as the termination check says."""
    for r in recs:
        for c in r["checks"].get("results", []):
            t = (c.get("metrics") or {}).get("theorem_5_2")
            if isinstance(t, dict) and t.get("computed"):
                if t.get("satisfied"):
                    return "input meets the hypotheses of Theorem 5.2 (termination with the paper's bounds)"
                v = t.get("violations") or []
                why = "; ".join(str(x) for x in v[:3]) if v else "see the termination check"
                return f"input is outside the hypotheses of Theorem 5.2: {_e(why)[:300]}"
    return ""


def _engine_tally(recs: list[dict[str, Any]], engines: list[str]) -> str:
    """One row per engine: verdict counts, cells meshed, median and total engine time."""
    head = "".join(
        f"<th>{h}</th>"
        for h in ("engine", *VERDICT_BG, "cells (total)", "median time", "total time")
    )
    rows = [f"<h2>Engines at a glance</h2><table><tr>{head}</tr>"]
    for e in engines:
        rs = [r for r in recs if r["engine"] == e]
        if not rs:
            continue
        times = [r["time_s"] for r in rs if r["time_s"] is not None]
        cells = sum((r.get("counts") or {}).get("cells", 0) for r in rs)
        counts = "".join(
            f'<td class=num style="background:{VERDICT_BG[v] if n else "#fff"}">{n}</td>'
            for v in VERDICT_BG
            for n in [sum(1 for r in rs if r["verdict"] == v)]
        )
        med = _secs(float(np.median(times))) if times else "&ndash;"
        tot = _secs(float(np.sum(times))) if times else "&ndash;"
        rows.append(
            f"<tr><td><b style='color:{_color(e)}'>{_e(e)}</b></td>{counts}"
            f"<td class=num>{cells}</td><td class=num>{med}</td><td class=num>{tot}</td></tr>"
        )
    rows.append("</table>")
    return "".join(rows)


def _budgets(run: dict[str, Any]) -> str:
    """The engine budgets of a run, in words (one value when every engine had the same)."""
    per = run.get("engine_budgets_s") or {}
    if not per or len(set(per.values())) == 1:
        b = next(iter(per.values())) if per else run["budget_s"]
        return f"budget {b:g} s per engine run"
    return "budgets per engine run: " + ", ".join(f"{_e(k)} {v:g} s" for k, v in per.items())


def write_html(summary: dict[str, Any], out_dir: str) -> str:
    """Write ``out_dir/index.html`` (and its plot PNGs under ``out_dir/plots``); return its path."""
    plots = os.path.join(out_dir, "plots")
    os.makedirs(plots, exist_ok=True)
    recs = summary["records"]
    cases = summary["cases"]
    engines = [e["name"] for e in summary["run"]["engines"]]
    by = {(r["case"], r["engine"]): r for r in recs}
    parts: list[str] = [
        f"<!doctype html><html><head><meta charset='utf-8'><title>incremesh conformance report</title><style>{CSS}</style></head><body>"
    ]
    run = summary["run"]
    tot = summary["totals"]
    parts.append("<h1>incremesh conformance report</h1>")
    parts.append(
        f"<p class=muted>schema <code>{_e(summary['schema'])}</code> &middot; created {_e(summary['created'])} "
        f"&middot; {len(cases)} cases, {tot['records']} records &middot; {_budgets(run)} "
        f"&middot; run wall time {run['wall_s']:.1f} s &middot; Python {_e(run['host']['python'])}, {run['host']['cpus']} CPUs</p>"
    )
    verdicts = " &middot; ".join(
        f'<span style="background:{VERDICT_BG[k]};padding:2px 6px">{k}: {v}</span>'
        for k, v in tot["by_verdict"].items()
    )
    parts.append(f"<p>{verdicts}</p>")
    if tot["unexpected"]:
        parts.append(f"<p><b>Not as expected:</b> {_e(', '.join(tot['unexpected']))}</p>")
    chk = run["checks"]
    if not chk["available"]:
        parts.append(
            f"<p style='background:#fff3bf;padding:6px'><b>Checks not run:</b> {_e(chk['detail'])}. Meshes below are measured but not certified.</p>"
        )
    # engines
    parts.append(
        "<h2>Engines and what they promise</h2><table><tr><th>engine</th><th>available</th><th>promises</th><th>promised properties</th></tr>"
    )
    for e in run["engines"]:
        parts.append(
            f"<tr><td><b style='color:{_color(e['name'])}'>{_e(e['name'])}</b></td>"
            f"<td>{'yes' if e['available'] else 'no'}<br><span class=muted>{_e(e['detail'])}</span></td>"
            f"<td>{_e(e['promises'])}</td><td>{_e(', '.join(e['promised']))}</td></tr>"
        )
    parts.append(
        "</table><p class=muted>A failed check of a property an engine does not promise is shown as <i>not promised</i>, not as a failure.</p>"
    )
    left = run.get("left_out") or []
    if left:
        parts.append(
            f"<details><summary class=muted>{len(left)} manifest rows left out</summary><ul class=muted>"
            + "".join(f"<li>{_e(x)}</li>" for x in left)
            + "</ul></details>"
        )
    # per-engine tally
    parts.append(_engine_tally(recs, engines))
    # overview
    parts.append(
        "<h2>Overview</h2><table><tr><th>case</th><th>dim</th>"
        + "".join(f"<th>{_e(e)}</th>" for e in engines)
        + "</tr>"
    )
    for c in cases:
        parts.append(
            f"<tr><td><a href='#case-{_e(c['name'])}'>{_e(c['name'])}</a></td><td>{c['dim']}</td>"
            + "".join(_cell(by.get((c["name"], e))) for e in engines)
            + "</tr>"
        )
    parts.append("</table>")
    # plots
    parts.append("<h2>Plots</h2><div class=plots>")
    b2 = next((c["bounds"]["radius_edge"] for c in cases if c["dim"] == 2), None)
    b3 = next((c["bounds"]["radius_edge"] for c in cases if c["dim"] == 3), None)
    made = []
    if _plot_time_vs_size(recs, os.path.join(plots, "time_vs_size.png")):
        made.append(("time_vs_size.png", "time against size"))
    if _plot_quality(recs, 2, os.path.join(plots, "quality_2d.png"), b2):
        made.append(("quality_2d.png", "2D quality"))
    if _plot_quality(recs, 3, os.path.join(plots, "quality_3d.png"), b3):
        made.append(("quality_3d.png", "3D quality"))
    if _plot_lfs(recs, os.path.join(plots, "lfs_ratio.png")):
        made.append(("lfs_ratio.png", "lfs ratio"))
    for f, alt in made:
        parts.append(f"<img src='plots/{f}' alt='{alt}'>")
    parts.append("</div>")
    if _plot_lfs_cases(recs, os.path.join(plots, "lfs_ratio_cases.png")):
        parts.append(
            "<p><img src='plots/lfs_ratio_cases.png' alt='lfs ratio per case' "
            "style='max-width:760px;width:100%'></p>"
        )
    elif not any(f == "lfs_ratio.png" for f, _ in made):
        parts.append("<p class=muted>No lfs ratio reported by the checks in this run.</p>")
    # per case
    for c in cases:
        name = c["name"]
        crs = [by[(name, e)] for e in engines if (name, e) in by]
        inp = c.get("input") or {}
        b = c["bounds"]
        parts.append(
            f"<h2 id='case-{_e(name)}'>{_e(name)} <span class=muted>({c['dim']}D, {_e(c['source'])})</span></h2>"
        )
        desc = ", ".join(f"{v} {k}" for k, v in inp.items() if v)
        parts.append(
            f"<p class=muted>input: {_e(desc) or _e(c.get('load_error') or '-')} &middot; bounds: radius-edge "
            f"{_fmt(b['radius_edge'])}{_min_angle_text(b, c['dim'])}, max {'area' if c['dim'] == 2 else 'volume'} "
            f"{_fmt(b['max_size'])} &middot; exact validation: {_e(c.get('validation') or '-')[:200]} &middot; expected: {_e(c['expected'])}{(' &mdash; ' + _e(c['reason'])) if c.get('reason') else ''}</p>"
        )
        thm = _theorem_5_2(crs)
        if thm:
            parts.append(f"<p class=muted>{thm}</p>")
        parts.append(_case_table(crs, c["dim"]))
        for r in crs:
            if r["checks"]["status"] != "not-run":
                parts.append(_check_details(r))
        pics = [r for r in crs if r.get("picture")]
        qpng = f"case_{name}.png".replace("/", "_")
        has_q = _plot_case_quality(name, recs, os.path.join(plots, qpng), b["radius_edge"])
        if pics or has_q:
            parts.append("<div class=pics>")
            for r in pics:
                parts.append(
                    f"<figure><img src='{_e(r['picture'])}' width=460><figcaption>{_e(r['engine'])}</figcaption></figure>"
                )
            if has_q:
                parts.append(
                    f"<figure><img src='plots/{_e(qpng)}' width=460><figcaption>quality</figcaption></figure>"
                )
            parts.append("</div>")
    parts.append(
        "<p class=muted>Generated by <code>harness run</code>; machine-readable data in <a href='summary.json'>summary.json</a> (schema documented in harness/report/SCHEMA.md).</p></body></html>"
    )
    path = os.path.join(out_dir, "index.html")
    with open(path, "w") as fh:
        fh.write("\n".join(parts))
    return path
