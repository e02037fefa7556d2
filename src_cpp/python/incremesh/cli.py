"""The ``incremesh`` console command: quality meshes from the shell, with Triangle's switches.

Owns the command line ``incremesh INPUT [-SWITCHES] [-o BASE] [options]``: reading the input
(:func:`harness.io.read`), naming the output files (Triangle's convention, never the input's
own files), dispatching on the input's dimension to a front end, the 2D front end (Triangle's
switches, :func:`incremesh.mesh2d`, Section 3 of Miller-Pav-Walkington), and the writers of
Triangle's ``.node`` / ``.ele`` / ``.poly`` files and a ``.vtu``.

A front end is a function ``(plc, input_path, options, switch_groups) -> exit code`` in
:data:`FRONT_ENDS`, keyed by the input's dimension; a 3D front end (TetGen's switches) goes
beside the 2D one.
"""

from __future__ import annotations

import argparse
import re
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["FRONT_ENDS", "Switches", "main", "output_base", "parse_switches", "write_vtu"]

EXIT_OK, EXIT_ERROR, EXIT_INCOMPLETE = 0, 1, 2

DESCRIPTION = "Quality conforming Delaunay mesh of a 2D input, with Triangle's switches."

EPILOG = """\
Triangle switches (one or more groups, e.g. -pq30a0.01; the leading '-' may be left out):
  p          use the segments, holes and regions of a .poly (a PSLG); without p only the
             vertices are triangulated (their convex hull is meshed)
  q[ANGLE]   quality: no angle below ANGLE degrees (q alone: 20.7; at most 30)
  a[AREA]    no triangle larger than AREA; a alone: each region's own area bound (the fourth
             number of a regional attribute line of the .poly); both may be given
  A          regional attributes: always assigned (accepted for compatibility)
  c          keep the convex hull: its edges become segments
  D          conforming Delaunay: always so (accepted for compatibility)
  z          number items from zero in the output files (default: from one)
  P          do not write the output .poly
  Q          quiet: print nothing but errors
  V          verbose: statistics and a histogram of minimum angles
Any other switch is an error naming it.

Output: BASE.node (vertices; marker 1 on segments, 0 elsewhere), BASE.ele (triangles; the
region attribute as a column when the input has regions), BASE.poly (with p: the mesh's
segments with the input's markers, the input's holes and regions, so that it can be meshed
again) and BASE.vtu (when meshio is installed; cell data 'region' and 'attribute', point data
'exact_a', 'exact_b', 'exact_s': a segment vertex is exactly P[a] + s (P[b] - P[a])). BASE is
INPUT without its extension plus '.1' ('box.poly' -> 'box.1'), or with its iteration number
increased ('box.1.poly' -> 'box.2'), beside the input; -o BASE names it as given. The
input's own files are never overwritten.

Exit status: 0 a complete mesh was written; 1 an error (unreadable or invalid input, bad
switch or option, a refused output name; the message names the cause); 2 the mesh was
written but is incomplete (a Steiner-point or time budget stopped the refinement).

Examples:
  incremesh box.poly -pq30a0.01       writes box.1.node, box.1.ele, box.1.poly, box.1.vtu
  incremesh box.1.poly -pq30          meshes the previous output again: box.2.*
  incremesh pts.node -Q -o hull       triangulates a point set into hull.node, hull.ele
"""


class CommandError(Exception):
    """A command-line problem (bad switch, refused output name); exit status 1."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # usage errors exit 1 like every other error
        self.print_usage(sys.stderr)
        self.exit(EXIT_ERROR, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(
        prog="incremesh",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("input", help="a Triangle .poly or .node file")
    ap.add_argument(
        "switches", nargs="?", default="", help="Triangle switches without the '-', e.g. pq30a0.01"
    )
    ap.add_argument("-o", "--output", metavar="BASE", help="output base name (default: see below)")
    ap.add_argument("--min-angle", type=float, metavar="DEG", help="as q: minimum angle, degrees")
    ap.add_argument("--max-area", type=float, metavar="AREA", help="as a: maximum triangle area")
    ap.add_argument(
        "--max-steiner",
        type=int,
        metavar="N",
        help="stop after N Steiner points (default 10**7); the mesh is then incomplete",
    )
    ap.add_argument(
        "--time-limit",
        type=float,
        metavar="SECONDS",
        help="stop refining after this long; the mesh is then incomplete",
    )
    ap.add_argument("--convex-hull", action="store_true", help="as c: keep the convex hull")
    ap.add_argument("--quiet", action="store_true", help="as Q: print nothing but errors")
    ap.add_argument("--verbose", action="store_true", help="as V: statistics and histogram")
    return ap


# --------------------------------------------------------------------------- switches


@dataclass
class Switches:
    """Triangle's switches, as the 2D front end understands them."""

    pslg: bool = False  # p
    min_angle: float | None = None  # q[angle]
    max_area: float | None = None  # a<area>
    regional_area: bool = False  # a alone
    convex_hull: bool = False  # c
    zero_based: bool = False  # z
    no_poly: bool = False  # P
    quiet: bool = False  # Q
    verbose: bool = False  # V


_NUM = r"(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"
_ACCEPTED = "AD"  # always so: accepted without effect
_SWITCH_GROUP = re.compile(r"-[A-Za-z][A-Za-z0-9.+-]*")


def parse_switches(s: str, into: Switches | None = None) -> Switches:
    """Parse one group of Triangle switches (``"pq30a0.01"``; a leading ``-`` is optional).

    Raises ValueError naming an unknown switch."""
    out = into if into is not None else Switches()
    s = s.lstrip("-")
    i = 0
    while i < len(s):
        c = s[i]
        i += 1
        m = re.match(_NUM, s[i:]) if c in "qa" else None
        num = float(m.group(1)) if m else None
        if m:
            i += len(m.group(1))
        if c == "p":
            out.pslg = True
        elif c == "q":
            out.min_angle = 20.7 if num is None else num
        elif c == "a":
            if num is None:
                out.regional_area = True
            else:
                out.max_area = num
        elif c == "c":
            out.convex_hull = True
        elif c == "z":
            out.zero_based = True
        elif c == "P":
            out.no_poly = True
        elif c == "Q":
            out.quiet = True
        elif c == "V":
            out.verbose = True
        elif c in _ACCEPTED:
            continue
        else:
            raise ValueError(
                f"unknown or unsupported switch '{c}' in '-{s}' (supported: p q a A c D z P Q V; "
                "see incremesh --help)"
            )
    return out


def _switches_2d(groups: list[str], ns: argparse.Namespace) -> Switches:
    sw = Switches()
    for g in groups:
        parse_switches(g, sw)
    if ns.min_angle is not None:
        sw.min_angle = ns.min_angle
    if ns.max_area is not None:
        sw.max_area = ns.max_area
    sw.convex_hull = sw.convex_hull or ns.convex_hull
    sw.quiet = sw.quiet or ns.quiet
    sw.verbose = sw.verbose or ns.verbose
    return sw


# --------------------------------------------------------------------------- output names

OUTPUT_SUFFIXES = (".node", ".ele", ".poly", ".vtu")


def output_base(input_path: str | Path, output: str | None = None) -> Path:
    """The base name of the output files, by Triangle's convention.

    ``box.poly`` -> ``box.1``; ``box.1.poly`` -> ``box.2`` (the iteration number increased);
    beside the input. ``output`` is used as given (``-o X.1`` -> ``X.1``), without one of the
    output extensions if it ends with one.
    """
    if output:
        p = Path(output)
        return p.with_name(p.stem) if p.suffix in OUTPUT_SUFFIXES else p
    p = Path(input_path)
    stem = p.stem if p.suffix else p.name
    m = re.fullmatch(r"(.*)\.(\d+)", stem)
    name = f"{m.group(1)}.{int(m.group(2)) + 1}" if m else f"{stem}.1"
    return p.with_name(name)


def _path(base: Path, suffix: str) -> Path:
    return base.with_name(base.name + suffix)


def _refuse_overwriting_inputs(input_path: Path, outputs: list[Path]) -> None:
    """Raise CommandError if an output would replace the input or the .node it may read."""
    read = {input_path.resolve()}
    if input_path.suffix == ".poly":  # a .poly with 0 vertices reads the .node beside it
        read.add(input_path.with_suffix(".node").resolve())
    for p in outputs:
        if p.resolve() in read:
            raise CommandError(
                f"the output {p} would overwrite the input {input_path}'s own file; "
                "choose another name with -o"
            )


# --------------------------------------------------------------------------- writers


def _atomic(path: Path, text: str) -> None:
    from harness.io._atomic import atomic_writer

    with atomic_writer(path) as fh:
        fh.write(text)


def _node_text(r: Any, on_segment: np.ndarray, base: int) -> str:
    rows = [f"{len(r.vertices)} 2 0 1"]
    rows += [
        f"{i + base} {float(x)!r} {float(y)!r} {int(on_segment[i])}"
        for i, (x, y) in enumerate(r.vertices)
    ]
    return "\n".join(rows) + "\n"


def _ele_text(r: Any, with_attribute: bool, base: int) -> str:
    rows = [f"{len(r.triangles)} 3 {int(with_attribute)}"]
    for i, (a, b, c) in enumerate(r.triangles):
        row = f"{i + base} {a + base} {b + base} {c + base}"
        rows.append(row + (f" {float(r.triangle_attribute[i])!r}" if with_attribute else ""))
    return "\n".join(rows) + "\n"


def _poly_text(r: Any, plc: Any, holes: np.ndarray | None, base: int) -> str:
    """Triangle .poly of the mesh: vertices in the .node, the mesh's segments (the input
    segment's marker, 1 without markers or for hull segments added by c), holes, regions."""
    markers = plc.segment_markers
    nin = len(plc.segments)
    rows = ["0 2 0 1", f"{len(r.subsegments)} 1"]
    for i, (a, b) in enumerate(r.subsegments):
        s = int(r.subsegment_ids[i])
        mk = int(markers[s]) if markers is not None and s < nin and s < len(markers) else 1
        rows.append(f"{i + base} {a + base} {b + base} {mk}")
    h = np.zeros((0, 2)) if holes is None else np.asarray(holes, dtype=np.float64).reshape(-1, 2)
    rows.append(str(len(h)))
    rows += [f"{i + base} {float(x)!r} {float(y)!r}" for i, (x, y) in enumerate(h)]
    rows.append(str(len(plc.regions)))
    for i, reg in enumerate(plc.regions):
        mx = -1.0 if reg.max_size is None else float(reg.max_size)
        x, y = (float(c) for c in reg.point)
        rows.append(f"{i + base} {x!r} {y!r} {float(reg.attribute)!r} {mx!r}")
    return "\n".join(rows) + "\n"


def write_vtu(path: str | Path, r: Any) -> bool:
    """Write a :class:`incremesh.Mesh2DResult` as ``.vtu`` (False if meshio is missing).

    Besides the rounded coordinates, point data ``exact_a``, ``exact_b`` (vertex ids, -1 for
    a vertex that is exactly its coordinates) and ``exact_s`` (a double) give each segment
    vertex's exact position ``P[a] + s (P[b] - P[a])``, where ``P[a]`` and ``P[b]`` are input
    vertices of the same file: ``harness check`` decides conformity on those exact points.
    """
    try:
        import meshio
    except ImportError:
        return False
    path = Path(path)
    pts = np.column_stack([r.vertices, np.zeros(len(r.vertices))])
    on_seg = np.asarray(r.vertex_kind) == 1
    ab = np.where(on_seg[:, None], np.asarray(r.vertex_segment_ab), -1).astype(np.int64)
    mesh = meshio.Mesh(
        pts,
        [("triangle", np.asarray(r.triangles))],
        point_data={"exact_a": ab[:, 0], "exact_b": ab[:, 1],
                    "exact_s": np.where(on_seg, np.asarray(r.vertex_segment_s), 0.0)},
        cell_data={"region": [np.asarray(r.triangle_region)],
                   "attribute": [np.asarray(r.triangle_attribute)]},
    )  # fmt: skip
    tmp = path.with_name(f".{path.name}.tmp.vtu")
    meshio.write(str(tmp), mesh)
    tmp.replace(path)
    return True


def _write_2d(base: Path, r: Any, plc: Any, holes: np.ndarray | None, sw: Switches) -> list[Path]:
    b = 0 if sw.zero_based else 1
    on_seg = np.asarray(r.vertex_kind) == 1  # a segment vertex, or an end of a subsegment
    on_seg[np.asarray(r.subsegments, dtype=np.int64).ravel()] = True
    paths = [_path(base, ".node"), _path(base, ".ele")]
    _atomic(paths[0], _node_text(r, on_seg, b))
    _atomic(paths[1], _ele_text(r, bool(plc.regions), b))
    if sw.pslg and not sw.no_poly:
        paths.append(_path(base, ".poly"))
        _atomic(paths[-1], _poly_text(r, plc, holes, b))
    vtu = _path(base, ".vtu")
    if write_vtu(vtu, r):
        paths.append(vtu)
    elif not sw.quiet:
        print("incremesh: meshio not installed: no .vtu written", file=sys.stderr)
    return paths


# --------------------------------------------------------------------------- the 2D front end


def _merge_exact_duplicates(v: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    first: dict[tuple[float, float], int] = {}
    remap = np.zeros(len(v), dtype=np.int64)
    keep: list[int] = []
    for i, p in enumerate(map(tuple, v)):
        if p not in first:
            first[p] = len(keep)
            keep.append(i)
        remap[i] = first[p]
    segs, seen = [], set()
    for a, b in remap[s] if len(s) else []:
        e = (min(a, b), max(a, b))
        if a != b and e not in seen:
            seen.add(e)
            segs.append((a, b))
    return v[keep], np.array(segs, dtype=np.int64).reshape(-1, 2), len(v) - len(keep)


def _min_angles(v: np.ndarray, t: np.ndarray) -> np.ndarray:
    p = v[t]
    ang = []
    for i in range(3):
        a, b, c = p[:, i], p[:, (i + 1) % 3], p[:, (i + 2) % 3]
        u, w = b - a, c - a
        cosv = (u * w).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        ang.append(np.degrees(np.arccos(np.clip(cosv, -1, 1))))
    return np.min(np.stack(ang), axis=0)


def _in_thread(work: Callable[[], Any], quiet: bool) -> Any:
    """Run ``work`` in a thread (the mesher releases the GIL), printing progress every 2 s."""
    result: dict[str, Any] = {}

    def run() -> None:
        try:
            result["r"] = work()
        except Exception as exc:  # noqa: BLE001 - re-raised in the main thread
            result["e"] = exc

    t0 = time.perf_counter()
    th = threading.Thread(target=run, daemon=True)
    th.start()
    while th.is_alive():
        th.join(2.0)
        if th.is_alive() and not quiet:
            print(f"  ... meshing, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    if "e" in result:
        raise result["e"]
    return result["r"]


def _print_verbose(r: Any) -> None:
    for k, val in r.stats.items():
        print(f"  {k}: {val}")
    ang = _min_angles(r.vertices, r.triangles)
    hist, edges = np.histogram(ang, bins=[0, 10, 20, 20.7, 25, 30, 35, 40, 45, 50, 55, 60.0001])
    print("  minimum angle histogram (degrees):")
    for k in range(len(hist)):
        print(f"    {edges[k]:6.1f} - {min(edges[k + 1], 60):5.1f}: {hist[k]}")
    print(f"  smallest angle {ang.min():.3f}, unrefined {len(r.unrefined)}")


def mesh_2d_command(plc: Any, input_path: Path, ns: argparse.Namespace, groups: list[str]) -> int:
    """The 2D front end: Triangle's switches, :func:`incremesh.mesh2d`, Triangle's files."""
    import incremesh

    sw = _switches_2d(groups, ns)
    base = output_base(input_path, ns.output)
    _refuse_overwriting_inputs(input_path, [_path(base, s) for s in OUTPUT_SUFFIXES])
    v = np.asarray(plc.vertices, dtype=np.float64)
    s = np.asarray(plc.segments, dtype=np.int64).reshape(-1, 2)
    v, s, ndup = _merge_exact_duplicates(v, s if sw.pslg else s[:0])
    if ndup and not sw.quiet:
        print(f"incremesh: warning: {ndup} duplicate vertices merged", file=sys.stderr)
    holes = np.asarray(plc.holes).reshape(-1, 2) if sw.pslg and len(plc.holes) else None
    regions = None
    if sw.pslg and plc.regions:
        regions = [
            [float(r.point[0]), float(r.point[1]), float(r.attribute),
             float(r.max_size) if (sw.regional_area and r.max_size) else -1.0]
            for r in plc.regions
        ]  # fmt: skip
    t0 = time.perf_counter()
    r = _in_thread(
        lambda: incremesh.mesh2d(
            v, s, holes=holes, regions=regions,
            min_angle=sw.min_angle if sw.min_angle is not None else 20.7,
            max_area=sw.max_area, max_steiner=ns.max_steiner, time_limit=ns.time_limit,
            convex_hull=sw.convex_hull or not sw.pslg,
        ),
        sw.quiet,
    )  # fmt: skip
    paths = _write_2d(base, r, plc, holes, sw)
    if not sw.quiet:
        state = "complete" if r.complete else "INCOMPLETE: " + r.stop_reason
        print(
            f"{len(r.vertices)} vertices, {len(r.triangles)} triangles, {state}, "
            f"{time.perf_counter() - t0:.3f} s; wrote {', '.join(str(p) for p in paths)}"
        )
    if sw.verbose:
        _print_verbose(r)
    return EXIT_OK if r.complete else EXIT_INCOMPLETE


# Front ends by the input's dimension (a 3D front end goes here).
FRONT_ENDS: dict[int, Callable[[Any, Path, argparse.Namespace, list[str]], int]] = {
    2: mesh_2d_command,
}


def _split_groups(argv: list[str]) -> tuple[list[str], list[str]]:
    """(Triangle-style switch groups such as ``-pq30a0.01``, everything else)."""
    groups, rest = [], []
    takes_value = {"-o", "--output", "--min-angle", "--max-area", "--max-steiner", "--time-limit"}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in takes_value and i + 1 < len(argv):
            rest += [a, argv[i + 1]]
            i += 2
            continue
        if _SWITCH_GROUP.fullmatch(a) and a not in ("-h",):
            groups.append(a)
        else:
            rest.append(a)
        i += 1
    return groups, rest


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    groups, rest = _split_groups(argv)
    ns = build_parser().parse_args(rest)
    if ns.switches:
        groups.append(ns.switches)
    try:
        import harness.io as hio

        input_path = Path(ns.input)
        plc = hio.read(input_path)
        front = FRONT_ENDS.get(plc.dim)
        if front is None:
            dims = ", ".join(f"{d}D" for d in sorted(FRONT_ENDS))
            raise CommandError(
                f"{input_path}: a {plc.dim}D input; this command meshes {dims} inputs"
            )
        return front(plc, input_path, ns, groups)
    except KeyboardInterrupt:
        print("incremesh: interrupted; nothing written", file=sys.stderr)
        return 130
    except (CommandError, ValueError, OSError) as exc:
        print(f"incremesh: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except Exception as exc:  # noqa: BLE001 - a malformed file (ParseError) and the like
        print(f"incremesh: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":
    raise SystemExit(main())
