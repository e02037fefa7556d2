"""The pages of ``harness certify``: ``OUT/index.html``, ``OUT/README.md`` and ``OUT/plots/``.

Owns :func:`render`, which draws everything from the certification document alone
(``certification.json``, schema in :mod:`harness.certify`), so ``harness certify --rerender``
can redraw a committed snapshot without meshing anything. Plots: per eps family, the measured
``max lfs/lfs_0`` (the empirical 1 + C_1 of Corollary 5.3) and the size constant
``vertices / integral of lfs^-3`` against eps, one line per engine configuration (bounded as
eps shrinks is the empirical evidence of pointwise optimality, growing is the opposite); and
the constants against the radius-edge bound rho_3. Tables: per configuration, per eps family
(growth verdicts) and per input (Theorem 5.2 classification next to each outcome).
"""

from __future__ import annotations

import html
import os
from typing import Any

ENGINE_COLOURS = {"incremesh3d": "#1f77b4", "tetgen": "#d62728", "cgal-mesh3": "#2ca02c"}
RHO_STYLES = ["-", "--", ":", "-.", (0, (5, 1)), (0, (1, 1))]


def _fmt(x: Any, digits: int = 3) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def _plots(doc: dict[str, Any], out: str) -> dict[str, str]:
    """Draw the plots; returns {family or '_rho': relative PNG path}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pdir = os.path.join(out, "plots")
    os.makedirs(pdir, exist_ok=True)
    paths: dict[str, str] = {}
    fams: dict[str, list[dict[str, Any]]] = {}
    for f in _measured_families(doc):
        fams.setdefault(f["family"], []).append(f)
    for fam, series in sorted(fams.items()):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        styles: dict[str, int] = {}
        for s in series:
            eng = s["engine"]
            key = f"{s['rho3']}/{s['rho2']}"
            style = RHO_STYLES[styles.setdefault(f"{eng}:{key}", sum(
                1 for k in styles if k.startswith(eng + ":"))) % len(RHO_STYLES)]
            lab = s["config"]
            for ax, vals in zip(axes, (s["constant"], s["size_constant"])):
                xy = [(e, v) for e, v in zip(s["eps"], vals) if v is not None]
                if not xy:
                    continue
                ax.plot([p[0] for p in xy], [p[1] for p in xy], marker="o", ms=3,
                        color=ENGINE_COLOURS.get(eng, "black"), linestyle=style, label=lab)
        for ax, title in zip(axes, ("max lfs / lfs_0 (empirical 1 + C_1)",
                                    "vertices / integral of lfs^-3")):
            ax.set_xscale("log", base=2)
            ax.set_yscale("log")
            ax.invert_xaxis()
            ax.set_xlabel("eps (shrinking to the right)")
            ax.set_title(title, fontsize=10)
            ax.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=7, loc="best")
        fig.suptitle(f"{fam}", fontsize=11)
        fig.tight_layout()
        rel = os.path.join("plots", f"eps_{fam}.png")
        fig.savefig(os.path.join(out, rel), dpi=90)
        plt.close(fig)
        paths[fam] = rel
    # constants against rho_3
    fig, ax = plt.subplots(figsize=(6, 4))
    groups: dict[str, list[tuple[float, float]]] = {}
    for t in doc["table"]:
        if t["max_constant_inside_angles"] is None:
            continue
        key = t["engine"] + (f" rho2={t['rho2']:.3g}" if t["rho2"] is not None else "")
        groups.setdefault(key, []).append((t["rho3"], t["max_constant_inside_angles"]))
    for i, (key, pts) in enumerate(sorted(groups.items())):
        pts.sort()
        eng = key.split()[0]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="s",
                color=ENGINE_COLOURS.get(eng, "black"), linestyle=RHO_STYLES[i % 6], label=key)
    ax.axvline(doc["run"]["thresholds"]["rho3_gt"], color="grey", lw=0.8)
    ax.set_xlabel("rho_3 (tetrahedron radius-edge bound); grey: 2 sqrt 2")
    ax.set_ylabel("max lfs/lfs_0 over inputs inside the angle hypotheses")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    if groups:
        ax.legend(fontsize=7)
    fig.tight_layout()
    rel = os.path.join("plots", "constant_vs_rho3.png")
    fig.savefig(os.path.join(out, rel), dpi=90)
    plt.close(fig)
    paths["_rho"] = rel
    return paths


def _config_rows(doc: dict[str, Any]) -> list[list[str]]:
    rows = []
    for t in doc["table"]:
        rows.append([
            t["config"], _fmt(t["rho_inside"]), str(t["runs"]),
            ", ".join(f"{k} {v}" for k, v in t["by_status"].items()),
            _fmt(t["max_constant_inside_angles"]), t["argmax_inside_angles"] or "-",
            _fmt(t["max_constant_all"]), _fmt(t["median_constant_all"]),
            f"{_fmt(t['size_constant_min'])} .. {_fmt(t['size_constant_max'])}",
            str(t["findings"]),
        ])
    return rows


CONFIG_HEAD = ["configuration", "rho above Thm 5.2 thresholds", "runs", "status",
               "max lfs/lfs0 (inputs inside angles)", "at", "max lfs/lfs0 (all)",
               "median (all)", "vertices / I", "findings"]
FAMILY_HEAD = ["eps family", "configuration", "inside Thm 5.2", "max lfs/lfs0 by k",
               "slope s (~eps^-s)", "verdict", "vertices / I by k", "size verdict"]


def _series_text(ks: list[int], vals: list[Any]) -> str:
    return " ".join(f"{k}:{_fmt(v, 2)}" for k, v in zip(ks, vals))


def _measured_families(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """The eps-family series with at least one run that was not skipped (an engine that is
    not installed has nothing to plot or tabulate; the configuration table lists it)."""
    return [f for f in doc["families"] if any(s != "skipped" for s in f["status"])]


def _family_rows(doc: dict[str, Any]) -> list[list[str]]:
    rows = []
    for f in _measured_families(doc):
        g, sg = f["growth"], f["size_growth"]
        rows.append([
            f["family"], f["config"], _fmt(f["inside"]), _series_text(f["ks"], f["constant"]),
            "-" if g["slope"] is None else f"{g['slope']:.3f} +- {g['stderr']:.3f}",
            g["verdict"], _series_text(f["ks"], f["size_constant"]), sg["verdict"],
        ])
    return rows


def _md_table(head: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(c.replace("|", "/") for c in r) + " |" for r in rows]
    return "\n".join(out)


def _html_table(head: list[str], rows: list[list[str]]) -> str:
    h = "".join(f"<th>{html.escape(c)}</th>" for c in head)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
                   for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>"


def _input_rows(doc: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    # configurations of an engine that is not installed (every run skipped) have no column
    configs = [t["config"] for t in doc["table"] if set(t["by_status"]) - {"skipped"}]
    by = {(r["input"], r["config"]): r for r in doc["runs"]}
    head = ["input", "Thm 5.2 angles", "min angles ss/sf/ff/dihedral", "I"] + configs
    rows = []
    for i in doc["inputs"]:
        c = i["classification"]
        a = c.get("angles") or {}
        ang = "/".join(_fmt(a.get(k), 3) for k in ("min_segment_segment", "min_segment_facet",
                                                   "min_facet_facet_ray", "min_dihedral"))
        ir = i.get("integral") or {}
        row = [i["name"], "inside" if c["satisfies_theorem_5_2"] else "outside", ang,
               _fmt(ir.get("estimate")) if ir.get("status") == "ok" else ir.get("status", "-")]
        for cfg in configs:
            r = by.get((i["name"], cfg))
            if r is None:
                row.append("")
            elif r["constant"] is not None:
                nv = (r.get("size") or {}).get("vertices")
                cell = f"{r['constant']:.3g} ({nv} v)"
                val = (r.get("measure") or {}).get("validity") or {}
                if val.get("applicable") and not val.get("passed"):
                    cell += " invalid"
                vr = r.get("volume_ratio")
                if vr is not None and abs(vr - 1) > 0.05:
                    cell += f" vol x{vr:.2g}"
                row.append(cell + (" !" if r["findings"] else ""))
            else:
                row.append(r["status"] if r["status"] != "ok" else f"measure {r['measure_status']}")
        rows.append(row)
    return head, rows


CELL_LEGEND = (
    "Angles: the smallest segment-segment, segment-facet, facet-facet ray and dihedral input "
    "angles (degrees; - where no such pair exists). I: the integral of lfs^-3 over the domain. "
    "Cells: max lfs/lfs_0 over the output vertices (vertex count); 'invalid': the exact "
    "validity check failed (of the mesh alone for CGAL Mesh_3, which approximates the "
    "boundary); 'vol xR': the mesh's volume is R times the domain's; '!': a finding.")


def _regen(doc: dict[str, Any]) -> str:
    """The commands that made ``doc``: earlier ones first when runs were merged into it."""
    cmds = [m.get("command") or "harness certify"
            for m in (doc["run"].get("merged_from") or [])]
    return "`, then `".join([*cmds, doc.get("command") or "harness certify"])


def _took(doc: dict[str, Any]) -> str:
    run = doc["run"]
    parts = [f"{m['wall_s']:.0f} s" for m in run.get("merged_from") or []
             if m.get("wall_s") is not None]
    return " + ".join([*parts, f"{run['wall_s']:.0f} s"])


def render(doc: dict[str, Any], out: str) -> None:
    """Write ``index.html``, ``README.md`` and ``plots/`` into ``out`` from ``doc``."""
    os.makedirs(out, exist_ok=True)
    plots = _plots(doc, out)
    run = doc["run"]
    engines = ", ".join(
        f"{e['name']} ({'available' if e['available'] else 'unavailable'}: {e['detail']})"
        for e in run["engines"])
    intro = (
        "Corollary 5.3 of Miller, Pav and Walkington: for input satisfying Theorem 5.2's "
        "hypotheses, every output vertex p has lfs(p) <= (1 + C_1) lfs_0(p). Measured here: "
        "max over output vertices of lfs/lfs_0 (the empirical 1 + C_1), and the size constant "
        "vertices / I with I the integral of lfs^-3 over the domain, for each engine on the "
        "same inputs with the same radius-edge bounds. Inside the hypotheses (input angles, "
        "rho_3 > 2 sqrt 2, rho_2 > sqrt 2, the paper's algorithm) a failure or a constant "
        "growing as eps shrinks is a finding; outside them the constant is measured and shown."
    )
    if any(e["name"] == "cgal-mesh3" and e["available"] for e in run["engines"]):
        intro += (" CGAL Mesh_3, as packaged on PyPI, seeds its random generator itself and "
                  "exposes no seed, so its rows vary somewhat from run to run; the other "
                  "engines' rows and the integrals are deterministic.")
    fam_head, fam_rows = FAMILY_HEAD, _family_rows(doc)
    in_head, in_rows = _input_rows(doc)
    findings = doc["findings"]
    md = [
        "# Certification of the constants (Theorem 5.2, Corollary 5.3)", "",
        intro, "",
        (f"Regenerate: `{_regen(doc)}` (this snapshot: {_took(doc)} on "
         f"{run['host']['cpus']} cores, created {doc['created']}). "
         "Redraw the pages only: `harness certify --rerender`."), "",
        f"Engines: {engines}.", "",
        (f"Budgets: {run['budget_s']:g} s per engine run, {run['measure_budget_s']:g} s per "
         f"measurement. Growth verdict: least-squares slope s of log2(constant) against k over "
         f"k >= {run['thresholds']['growth_from_k']}, growing when s > "
         f"{run['thresholds']['growth_slope']:g} and s > 2 stderr."), "",
        "## Per configuration", "", _md_table(CONFIG_HEAD, _config_rows(doc)), "",
        f"![constant against rho_3]({plots['_rho']})", "",
        "## eps families (eps = 2^-k)", "", _md_table(fam_head, fam_rows), "",
    ]
    for fam, rel in sorted(plots.items()):
        if fam != "_rho":
            md += [f"![{fam}]({rel})", ""]
    md += ["## Findings", ""]
    md += [f"- {f['where']}: {f['finding']}" for f in findings] or ["none"]
    md += ["", "## Per input", "", CELL_LEGEND, "", _md_table(in_head, in_rows), ""]
    with open(os.path.join(out, "README.md"), "w") as fh:
        fh.write("\n".join(md))
    imgs = "".join(f'<figure><img src="{html.escape(rel)}" alt="{html.escape(fam)}"></figure>'
                   for fam, rel in sorted(plots.items()) if fam != "_rho")
    fl = "".join(f"<li>{html.escape(f['where'])}: {html.escape(f['finding'])}</li>"
                 for f in findings) or "<li>none</li>"
    page = f"""<!DOCTYPE html><html><head><meta charset="utf-8">
<title>incremesh certification</title>
<style>body{{font-family:sans-serif;margin:1.5em;max-width:1400px}}
table{{border-collapse:collapse;font-size:12px;margin:0.5em 0}}
td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left}}th{{background:#eee}}
figure{{display:inline-block;margin:0.3em}}img{{max-width:100%}}</style></head><body>
<h1>Certification of the constants (Theorem 5.2, Corollary 5.3)</h1>
<p>{html.escape(intro)}</p>
<p>Regenerate: <code>{html.escape(_regen(doc))}</code> ({html.escape(_took(doc))} on
{run['host']['cpus']} cores, {html.escape(doc['created'])}). Engines: {html.escape(engines)}.
Budgets: {run['budget_s']:g} s per engine run, {run['measure_budget_s']:g} s per measurement.</p>
<h2>Per configuration</h2>{_html_table(CONFIG_HEAD, _config_rows(doc))}
<figure><img src="{html.escape(plots['_rho'])}" alt="constant against rho_3"></figure>
<h2>eps families (eps = 2^-k)</h2>{_html_table(fam_head, fam_rows)}{imgs}
<h2>Findings</h2><ul>{fl}</ul>
<h2>Per input</h2><p>{html.escape(CELL_LEGEND)}</p>
{_html_table(in_head, in_rows)}
</body></html>
"""
    with open(os.path.join(out, "index.html"), "w") as fh:
        fh.write(page)
