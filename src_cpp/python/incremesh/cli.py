"""The ``incremesh`` console command: quality meshes from the shell, with Triangle's switches for
2D inputs and TetGen's for 3D inputs.

Owns the command line ``incremesh INPUT [-SWITCHES] [-o BASE] [options]``: reading the input
(:func:`harness.io.read`), naming the output files (Triangle's and TetGen's convention, never
the input's own files), dispatching on the input's dimension to a front end -- the 2D front
end (Triangle's switches, :func:`incremesh.mesh2d`, Section 3 of Miller-Pav-Walkington) and
the 3D front end (TetGen's switches, :func:`incremesh.mesh3d`, Section 4) -- and the summary,
progress and exit status. The files are written by :mod:`incremesh.io3d`, one implementation
of ``.node``, ``.ele`` and ``.vtu`` for both dimensions (plus Triangle's ``.poly`` here and
TetGen's ``.face`` there).

A front end is a function ``(plc, input_path, options, switch_groups) -> exit code`` in
:data:`FRONT_ENDS`, keyed by the input's dimension.
"""

from __future__ import annotations

import argparse
import re
import sys
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "FRONT_ENDS",
    "Switches",
    "TetGenSwitches",
    "main",
    "output_base",
    "parse_switches",
    "parse_tetgen_switches",
    "write_vtu",
]

EXIT_OK, EXIT_ERROR = 0, 1
EXIT_INCOMPLETE_2D, EXIT_INCOMPLETE_3D = 2, 3  # the mesh was written, a budget stopped it
EXIT_INCOMPLETE = EXIT_INCOMPLETE_2D

DESCRIPTION = (
    "Quality conforming Delaunay mesh of a 2D input (Triangle's switches) or a 3D input "
    "(TetGen's switches)."
)

EPILOG = """\
Switches come in one or more groups, e.g. -pq30a0.01 (2D) or -pq2a1e-4 (3D); the leading '-'
may be left out; numbers may have exponents (a1e-6). Any other switch is an error naming it.

2D inputs (.poly, .node with 2 coordinates): Triangle's switches
  p          use the segments, holes and regions of a .poly (a PSLG); without p only the
             vertices are triangulated (their convex hull is meshed)
  q[ANGLE]   quality: no angle below ANGLE degrees (q alone: 20.7; at most 30)  --min-angle
  a[AREA]    no triangle larger than AREA; a alone: each region's own area bound (the fourth
             number of a regional attribute line of the .poly); both may be given  --max-area
  A          regional attributes: always assigned (accepted for compatibility)
  c          keep the convex hull: its edges become segments            --convex-hull
  D          conforming Delaunay: always so (accepted for compatibility)
  C          check the final mesh (the mesher's exact self-checks)      --self-check
  z          number items from zero in the output files (default: one) --zero-based
  P          do not write the output .poly                              --no-poly
  Q          quiet: print nothing but errors                            --quiet
  V          verbose: statistics and a histogram of minimum angles      --verbose

3D inputs (.poly, .smesh, .off, .stl, .obj, .ply, .mesh, .node with 3 coordinates): TetGen's
  p          use the facets (with their holes, edges and vertices), free segments, volume
             holes and regions of the input (a PLC); without p only the vertices are
             tetrahedralized (their convex hull is meshed)                      --plc
  q[RATIO]   quality: no tetrahedron with circumradius / shortest edge above RATIO (q alone:
             2.0; at least 1; without q none is refined for quality)  --max-radius-edge
             TetGen's second bound q<RATIO>/<ANGLE> (a minimum dihedral angle) is refused:
             the refinement bounds the radius-edge ratio only (Section 4 of the paper)
  a[VOLUME]  no tetrahedron larger than VOLUME (--max-volume); a alone: each region's own
             volume bound (the fifth number of a region line), inside it  --region-volumes
  A          regional attributes: an attribute column in OUT.ele      --region-attributes
  S<N>       stop after N Steiner points; the mesh is then incomplete     --max-steiner
  C          check the final mesh (the mesher's exact self-checks)       --self-check
  D          conforming Delaunay: always so (accepted for compatibility)
  M          keep a surface's coplanar triangles apart: by default (as TetGen's) edge-adjacent
             triangles of a surface (.off, .stl, .obj, .ply, .mesh) that are exactly coplanar
             become one facet before meshing                        --no-merge-coplanar
  z          number items from zero in the output files (default: one) --zero-based
  Q          quiet: print nothing but errors and the incomplete flag      --quiet
  V          verbose: progress lines on stderr while meshing, statistics after  --verbose
  Long options only: --time-limit SECONDS, --small-angle DEGREES (input angles below it are
  protected; default 60), --max-facet-radius-edge RATIO (the facets' own 2D meshes; default
  1.5; 'none': facets are refined only as conformity and the tetrahedra require), --threads N
  (default 1; with 2 the input's checks, the set-up and the input points' insertion use two
  threads; the output is the same).

Reading (any input): --merge-duplicates welds vertices with exactly equal coordinates.
A 3D surface's exactly coplanar adjacent triangles are merged into polygonal facets
(incremesh.plc.merge_coplanar; TetGen merges too, within a tolerance) unless M or
--no-merge-coplanar is given; --merge-coplanar, the default, is accepted. STL corners are
always identified by exact coordinates.

Output, 2D: BASE.node (vertices; marker 1 on segments, 0 elsewhere), BASE.ele (triangles; the
region attribute as a column when the input has regions), BASE.poly (with p: the mesh's
segments with the input's markers, the input's holes and regions, so that it can be meshed
again). Output, 3D: BASE.node, BASE.ele (tetrahedra, positively oriented: orient3d of the four
corners is +1, the opposite of TetGen's order; the region attribute as a column with A),
BASE.face (the triangles on input facets with their facets' markers). Both: BASE.vtu (VTK; cell
data 'region' and 'attribute', 3D also 'facet' and 'marker' on the triangles; point data
'exact_a', 'exact_b', 'exact_s': a segment vertex is exactly P[a] + s (P[b] - P[a]), and in 3D
'exact_o', 'exact_p', 'exact_q', 'exact_u', 'exact_v': a facet vertex is exactly
P[o] + u (P[p] - P[o]) + v (P[q] - P[o]); harness check reads them). BASE is INPUT without its
extension plus '.1' ('box.poly' -> 'box.1'), or with its iteration number increased
('box.1.poly' -> 'box.2'), beside the input; -o BASE names it as given. The input's own files
are never overwritten.

Exit status: 0 a complete mesh was written; 1 an error (unreadable or invalid input -- the
named error and its message --, bad switch or option, a refused output name, a failed
self-check); 2 (2D) or 3 (3D) the mesh was written but is incomplete (a Steiner-point or time
budget stopped the refinement; in 3D the stop reason and the elements left over a bound are
printed on stderr).

Examples:
  incremesh box.poly -pq30a0.01       2D: writes box.1.node, box.1.ele, box.1.poly, box.1.vtu
  incremesh box.1.poly -pq30          meshes the previous output again: box.2.*
  incremesh pts.node -Q -o hull       triangulates a point set into hull.node, hull.ele
  incremesh part.poly -pq2.0a0.001    3D: writes part.1.node, part.1.ele, part.1.face, .vtu
  incremesh part.stl -pq1.5a1e-6 --merge-coplanar -o part_fine
  incremesh layers.poly -pqaA         3D: each region's volume bound and attribute
"""


class CommandError(ValueError):
    """A command-line problem (bad switch or option, refused output name); exit status 1."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # usage errors exit 1 like every other error
        self.print_usage(sys.stderr)
        self.exit(EXIT_ERROR, f"{self.prog}: error: {message}\n")


_UNSET: Any = object()  # an option not given (None is a value of --max-facet-radius-edge)


def _ratio_or_none(text: str) -> float | None:
    if text.strip().lower() == "none":
        return None
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number or 'none': {text!r}") from None


# Long options that apply to one dimension only (dest -> dimension); the others apply to both.
_DIMENSION_OF: dict[str, int] = {
    "min_angle": 2, "max_area": 2, "convex_hull": 2, "no_poly": 2,
    "plc": 3, "max_radius_edge": 3, "max_volume": 3, "region_volumes": 3,
    "region_attributes": 3, "small_angle": 3, "max_facet_radius_edge": 3, "threads": 3,
}  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(
        prog="incremesh",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("input", help="the input file: 2D .poly/.node, or 3D (see below)")
    ap.add_argument(
        "switches", nargs="?", default="", help="switches without the '-', e.g. pq30a0.01"
    )
    ap.add_argument("-o", "--output", metavar="BASE", help="output base name (default: see below)")
    both = ap.add_argument_group("both dimensions")
    both.add_argument(
        "--max-steiner",
        type=int,
        metavar="N",
        help="as S: stop after N Steiner points (default 10**7); the mesh is then incomplete",
    )
    both.add_argument(
        "--time-limit",
        type=float,
        metavar="SECONDS",
        help="stop refining after this long; the mesh is then incomplete",
    )
    both.add_argument("--self-check", action="store_true", help="as C: check the final mesh")
    both.add_argument("--zero-based", action="store_true", help="as z: number items from zero")
    both.add_argument("--quiet", action="store_true", help="as Q: print nothing but errors")
    both.add_argument("--verbose", action="store_true", help="as V: progress and statistics")
    both.add_argument(
        "--merge-duplicates",
        action="store_true",
        help="reading: weld vertices with exactly equal coordinates",
    )
    both.add_argument(
        "--merge-coplanar",
        action="store_true",
        help="reading a 3D surface: merge exactly coplanar adjacent triangles into facets "
        "(the default)",
    )
    two = ap.add_argument_group("2D inputs (Triangle's switches)")
    two.add_argument("--min-angle", type=float, metavar="DEG", help="as q: minimum angle, degrees")
    two.add_argument("--max-area", type=float, metavar="AREA", help="as a: maximum triangle area")
    two.add_argument("--convex-hull", action="store_true", help="as c: keep the convex hull")
    two.add_argument("--no-poly", action="store_true", help="as P: do not write BASE.poly")
    three = ap.add_argument_group("3D inputs (TetGen's switches)")
    three.add_argument("--plc", action="store_true", help="as p: mesh the input's facets")
    three.add_argument(
        "--no-merge-coplanar",
        action="store_true",
        help="as M: keep a surface's exactly coplanar triangles as separate facets",
    )
    three.add_argument(
        "--max-radius-edge",
        type=float,
        metavar="RATIO",
        help="as q: bound on circumradius / shortest edge of every tetrahedron",
    )
    three.add_argument(
        "--max-volume", type=float, metavar="VOLUME", help="as a: maximum tetrahedron volume"
    )
    three.add_argument(
        "--region-volumes",
        action="store_true",
        help="as a alone: each region's own volume bound applies inside it",
    )
    three.add_argument(
        "--region-attributes",
        action="store_true",
        help="as A: write each tetrahedron's region attribute in BASE.ele",
    )
    three.add_argument(
        "--small-angle",
        type=float,
        metavar="DEG",
        help="protect input angles below DEG degrees (default 60)",
    )
    three.add_argument(
        "--max-facet-radius-edge",
        type=_ratio_or_none,
        default=_UNSET,
        metavar="RATIO",
        help="bound of the facets' own 2D meshes (default 1.5; 'none': conformity only)",
    )
    three.add_argument(
        "--threads",
        type=int,
        metavar="N",
        help="threads (default 1; 2: the input checks, set-up and input points on two; same output)",
    )
    return ap


def _refuse_other_dimension(ap: argparse.ArgumentParser, ns: argparse.Namespace, dim: int) -> None:
    """Raise CommandError naming a long option given for an input of the other dimension."""
    for act in ap._actions:
        want = _DIMENSION_OF.get(act.dest)
        given = getattr(ns, act.dest, None)
        if want is not None and want != dim and given not in (None, False, _UNSET):
            raise CommandError(
                f"{act.option_strings[-1]} applies to {want}D inputs; this is a {dim}D input "
                "(see incremesh --help for its options)"
            )


# --------------------------------------------------------------------------- switches

_NUM = r"(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"
_SWITCH_GROUP = re.compile(r"-[A-Za-z][A-Za-z0-9.+/-]*")


def _switch_tokens(s: str, numeric: str, slash: str = "") -> Iterator[tuple[str, Any, Any]]:
    """(letter, number or None, second number after '/' or None) of each switch of a group;
    a letter in ``numeric`` may be followed by a number, one in ``slash`` also by
    ``/number``. Raises CommandError for a '/' that has no number."""
    s = s.lstrip("-")
    i = 0
    while i < len(s):
        c = s[i]
        i += 1
        num = second = None
        if c in numeric:
            m = re.match(_NUM, s[i:])
            if m:
                num = float(m.group(1))
                i += len(m.group(1))
            if c in slash and s[i : i + 1] == "/":
                m = re.match(_NUM, s[i + 1 :])
                if not m:
                    raise CommandError(f"switch '{c}' in '-{s}': a number must follow '/'")
                second = float(m.group(1))
                i += 1 + len(m.group(1))
        yield c, num, second


def _unknown(c: str, s: str, supported: str, what: str) -> CommandError:
    return CommandError(
        f"unknown or unsupported switch '{c}' in '-{s.lstrip('-')}' for {what} (supported: "
        f"{' '.join(supported)}; see incremesh --help)"
    )


@dataclass
class Switches:
    """Triangle's switches, as the 2D front end understands them."""

    pslg: bool = False  # p
    min_angle: float | None = None  # q[angle]
    max_area: float | None = None  # a<area>
    regional_area: bool = False  # a alone
    convex_hull: bool = False  # c
    self_check: bool = False  # C
    zero_based: bool = False  # z
    no_poly: bool = False  # P
    quiet: bool = False  # Q
    verbose: bool = False  # V


_FLAGS_2D = {"p": "pslg", "c": "convex_hull", "C": "self_check", "z": "zero_based",
             "P": "no_poly", "Q": "quiet", "V": "verbose"}  # fmt: skip


def parse_switches(s: str, into: Switches | None = None) -> Switches:
    """Parse one group of Triangle switches (``"pq30a0.01"``; a leading ``-`` is optional).

    Raises CommandError (a ValueError) naming an unknown switch."""
    out = into if into is not None else Switches()
    for c, num, _ in _switch_tokens(s, "qa"):
        if c in _FLAGS_2D:
            setattr(out, _FLAGS_2D[c], True)
        elif c == "q":
            out.min_angle = 20.7 if num is None else num
        elif c == "a":
            if num is None:
                out.regional_area = True
            else:
                out.max_area = num
        elif c not in "AD":  # always so: accepted without effect
            raise _unknown(c, s, "pqaAcDCzPQV", "2D inputs")
    return out


@dataclass
class TetGenSwitches:
    """TetGen's switches, as the 3D front end understands them."""

    plc: bool = False  # p
    max_radius_edge: float | None = None  # q[ratio]
    max_volume: float | None = None  # a<volume>
    region_volumes: bool = False  # a alone
    region_attributes: bool = False  # A
    max_steiner: int | None = None  # S<n>
    self_check: bool = False  # C
    zero_based: bool = False  # z
    quiet: bool = False  # Q
    verbose: bool = False  # V
    no_merge: bool = False  # M


_FLAGS_3D = {"p": "plc", "A": "region_attributes", "C": "self_check", "z": "zero_based",
             "Q": "quiet", "V": "verbose", "M": "no_merge"}  # fmt: skip
DEFAULT_RADIUS_EDGE_3D = 2.0  # TetGen's -q default


def parse_tetgen_switches(s: str, into: TetGenSwitches | None = None) -> TetGenSwitches:
    """Parse one group of TetGen switches (``"pq2.0a1e-3"``; a leading ``-`` is optional).

    Raises CommandError (a ValueError) naming an unknown switch, a ``q.../ANGLE`` dihedral
    bound (not supported) or an ``S`` without a whole number."""
    out = into if into is not None else TetGenSwitches()
    for c, num, second in _switch_tokens(s, "qaS", slash="q"):
        if c in _FLAGS_3D:
            setattr(out, _FLAGS_3D[c], True)
        elif c == "q":
            if second is not None:
                raise CommandError(
                    f"switch 'q' in '-{s.lstrip('-')}': a minimum dihedral angle (q<RATIO>/"
                    "<ANGLE>) is not supported: the refinement bounds the radius-edge ratio "
                    "only; give q<RATIO> (or --max-radius-edge)"
                )
            out.max_radius_edge = DEFAULT_RADIUS_EDGE_3D if num is None else num
        elif c == "a":
            if num is None:
                out.region_volumes = True
            else:
                out.max_volume = num
        elif c == "S":
            if num is None or not float(num).is_integer():
                raise CommandError(
                    f"switch 'S' in '-{s.lstrip('-')}' needs a whole number of Steiner points"
                )
            out.max_steiner = int(num)
        elif c != "D":  # conforming Delaunay: always so
            raise _unknown(c, s, "pqaASCDMzQV", "3D inputs")
    return out


def _switches_2d(groups: list[str], ns: argparse.Namespace) -> Switches:
    sw = Switches()
    for g in groups:
        parse_switches(g, sw)
    if ns.min_angle is not None:
        sw.min_angle = ns.min_angle
    if ns.max_area is not None:
        sw.max_area = ns.max_area
    for flag in ("convex_hull", "self_check", "zero_based", "no_poly", "quiet", "verbose"):
        setattr(sw, flag, getattr(sw, flag) or getattr(ns, flag))
    return sw


def _switches_3d(groups: list[str], ns: argparse.Namespace) -> TetGenSwitches:
    sw = TetGenSwitches()
    for g in groups:
        parse_tetgen_switches(g, sw)
    for name in ("max_radius_edge", "max_volume", "max_steiner"):
        if getattr(ns, name) is not None:
            setattr(sw, name, getattr(ns, name))
    for flag in ("plc", "region_volumes", "region_attributes", "self_check", "zero_based",
                 "quiet", "verbose"):  # fmt: skip
        setattr(sw, flag, getattr(sw, flag) or getattr(ns, flag))
    return sw


# --------------------------------------------------------------------------- output names

OUTPUT_SUFFIXES = (".node", ".ele", ".poly", ".face", ".vtu")
OUTPUT_SUFFIXES_2D = (".node", ".ele", ".poly", ".vtu")
OUTPUT_SUFFIXES_3D = (".node", ".ele", ".face", ".vtu")


def output_base(input_path: str | Path, output: str | None = None) -> Path:
    """The base name of the output files, by Triangle's (and TetGen's) convention.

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
    if input_path.suffix in (".poly", ".smesh"):  # with 0 vertices, it reads the .node beside it
        read.add(input_path.with_suffix(".node").resolve())
    for p in outputs:
        if p.resolve() in read:
            raise CommandError(
                f"the output {p} would overwrite the input {input_path}'s own file; "
                "choose another name with -o"
            )


# --------------------------------------------------------------------------- writers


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
    """Write a :class:`incremesh.Mesh2DResult` or :class:`incremesh.Mesh3DResult` as ``.vtu``.

    Besides the rounded coordinates, the point data of :func:`incremesh.io3d.exact_point_data`
    give each Steiner point's exact position (a segment vertex is exactly
    ``P[a] + s (P[b] - P[a])``, in 3D a facet vertex ``P[o] + u (P[p] - P[o]) + v (P[q] -
    P[o])``, ``P`` the input vertices of the same file): ``harness check`` decides conformity
    on those exact points. Returns True (the writer needs no optional module).
    """
    from incremesh import io3d

    path = Path(path)
    if hasattr(r, "tetrahedra"):
        stem = path.with_suffix("") if path.suffix == ".vtu" else path
        tmp = io3d.write_mesh3d(r, str(stem), formats=["vtu"])[0]
        if tmp != path:
            tmp.replace(path)
        return True
    io3d.write_vtu(
        path, r.vertices, r.triangles,
        cell_data={"region": (np.asarray(r.triangle_region), None),
                   "attribute": (np.asarray(r.triangle_attribute), None)},
        point_data=io3d.exact_point_data(r),
    )  # fmt: skip
    return True


def _write_2d(base: Path, r: Any, plc: Any, holes: np.ndarray | None, sw: Switches) -> list[Path]:
    from incremesh import io3d

    b = 0 if sw.zero_based else 1
    on_seg = np.asarray(r.vertex_kind) == 1  # a segment vertex, or an end of a subsegment
    on_seg[np.asarray(r.subsegments, dtype=np.int64).ravel()] = True
    paths = [
        io3d.write_node(_path(base, ".node"), r.vertices, markers=on_seg, index_base=b),
        io3d.write_ele(
            _path(base, ".ele"),
            r.triangles,
            attributes=r.triangle_attribute if plc.regions else None,
            index_base=b,
        ),
    ]
    if sw.pslg and not sw.no_poly:
        paths.append(io3d.write_text(_path(base, ".poly"), _poly_text(r, plc, holes, b)))
    vtu = _path(base, ".vtu")
    write_vtu(vtu, r)
    return [*paths, vtu]


# --------------------------------------------------------------------------- shared by both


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
    """Run ``work`` in a thread (the meshers release the GIL), printing a progress line after
    2 s, then at intervals doubling up to a minute."""
    result: dict[str, Any] = {}

    def run() -> None:
        try:
            result["r"] = work()
        except Exception as exc:  # noqa: BLE001 - re-raised in the main thread
            result["e"] = exc

    t0 = time.perf_counter()
    th = threading.Thread(target=run, daemon=True)
    th.start()
    wait = 2.0
    while th.is_alive():
        th.join(wait)
        wait = min(2 * wait, 60.0)
        if th.is_alive() and not quiet:
            print(f"  ... meshing, {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    if "e" in result:
        raise result["e"]
    return result["r"]


def _print_stats(r: Any) -> None:
    for k, val in r.stats.items():
        print(f"  {k}: {val}")


def _self_check_failed(r: Any, sw: Any) -> bool:
    """Report the self-check (C); True if it found a problem (then printed on stderr)."""
    if not sw.self_check:
        return False
    verdict = str(r.stats.get("self_check", "not run"))
    if verdict == "ok":
        if not sw.quiet:
            print("self-check: ok")
        return False
    print(f"incremesh: error: self-check failed: {verdict}", file=sys.stderr)
    return True


def _wrote(paths: list[Path]) -> str:
    return ", ".join(str(p) for p in paths)


# --------------------------------------------------------------------------- the 2D front end


def _print_verbose_2d(r: Any) -> None:
    _print_stats(r)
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
    _refuse_overwriting_inputs(input_path, [_path(base, s) for s in OUTPUT_SUFFIXES_2D])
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
            convex_hull=sw.convex_hull or not sw.pslg, self_check=sw.self_check,
        ),
        sw.quiet,
    )  # fmt: skip
    paths = _write_2d(base, r, plc, holes, sw)
    if not sw.quiet:
        state = "complete" if r.complete else "INCOMPLETE: " + r.stop_reason
        print(
            f"{len(r.vertices)} vertices, {len(r.triangles)} triangles, {state}, "
            f"{time.perf_counter() - t0:.3f} s; wrote {_wrote(paths)}"
        )
    if sw.verbose:
        _print_verbose_2d(r)
    if _self_check_failed(r, sw):
        return EXIT_ERROR
    return EXIT_OK if r.complete else EXIT_INCOMPLETE_2D


# --------------------------------------------------------------------------- the 3D front end


def radius_edge_ratios(vertices: np.ndarray, tetrahedra: np.ndarray) -> np.ndarray:
    """Circumradius / shortest edge of each tetrahedron, in floating point, from the rounded
    vertices: a measure for the summary, never a geometric decision (the checks of
    ``harness.checks`` decide the bound exactly)."""
    p = np.asarray(vertices, dtype=np.float64)[np.asarray(tetrahedra, dtype=np.int64)]
    if len(p) == 0:
        return np.zeros(0)
    e = p[:, 1:] - p[:, :1]  # (m, 3, 3): edges from the first corner
    sq = (e * e).sum(axis=2)
    det = np.linalg.det(e)
    # circumcentre - p0 = (|e1|^2 (e2 x e3) + |e2|^2 (e3 x e1) + |e3|^2 (e1 x e2)) / (2 det)
    num = (sq[:, 0, None] * np.cross(e[:, 1], e[:, 2]) + sq[:, 1, None] * np.cross(e[:, 2], e[:, 0])
           + sq[:, 2, None] * np.cross(e[:, 0], e[:, 1]))  # fmt: skip
    with np.errstate(divide="ignore", invalid="ignore"):
        radius = np.linalg.norm(num, axis=1) / np.abs(2 * det)
    pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    shortest = np.min([np.linalg.norm(p[:, a] - p[:, b], axis=1) for a, b in pairs], axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(det != 0, radius / shortest, np.inf)


def _unrefined_counts(r: Any) -> str:
    from incremesh.mesh3d import UNREFINED_REASONS

    counts = Counter(UNREFINED_REASONS.get(int(k), str(k)) for k in r.unrefined_reason)
    return ", ".join(f"{n} {why}" for why, n in sorted(counts.items())) or "none"


def _print_verbose_3d(r: Any, ratios: np.ndarray) -> None:
    _print_stats(r)
    if r.hypotheses is not None:
        print(f"  input meets the hypotheses of Theorem 5.2: {r.hypotheses.meets_hypotheses}")
    finite = ratios[np.isfinite(ratios)]
    top = max(10.0, float(finite.max(initial=0))) + 1
    bins = [0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 3.0, 5.0, 10.0, top]
    hist, edges = np.histogram(finite, bins=bins)
    print("  radius-edge ratio histogram:")
    for k in range(len(hist)):
        print(f"    {edges[k]:6.2f} - {edges[k + 1]:6.2f}: {hist[k]}")
    print(f"  unrefined tetrahedra: {len(r.unrefined)} ({_unrefined_counts(r)})")


def _region_rows(plc: Any, with_volumes: bool) -> list[list[float]] | None:
    if not plc.regions:
        return None
    return [
        [*(float(c) for c in reg.point), float(reg.attribute),
         float(reg.max_size) if (with_volumes and reg.max_size) else -1.0]
        for reg in plc.regions
    ]  # fmt: skip


def mesh_3d_command(plc: Any, input_path: Path, ns: argparse.Namespace, groups: list[str]) -> int:
    """The 3D front end: TetGen's switches, :func:`incremesh.mesh3d`, TetGen's files."""
    import incremesh
    from incremesh import io3d

    sw = _switches_3d(groups, ns)
    base = output_base(input_path, ns.output)
    _refuse_overwriting_inputs(input_path, [_path(base, s) for s in OUTPUT_SUFFIXES_3D])
    options: dict[str, Any] = {
        "max_radius_edge": sw.max_radius_edge,
        "max_volume": sw.max_volume,
        "max_steiner": sw.max_steiner,
        "time_limit": ns.time_limit,
        "self_check": sw.self_check,
        "verbose": int(sw.verbose),
    }
    if ns.small_angle is not None:
        options["small_angle"] = ns.small_angle
    if ns.max_facet_radius_edge is not _UNSET:
        options["max_facet_radius_edge"] = ns.max_facet_radius_edge
    if ns.threads is not None:
        options["threads"] = ns.threads
    from harness.io import SURFACE_EXTENSIONS

    if input_path.suffix.lower() in SURFACE_EXTENSIONS and not (sw.no_merge or ns.no_merge_coplanar):
        import incremesh.plc

        n_in = len(plc.facets)
        plc = incremesh.plc.merge_coplanar(plc)  # the library's exact merge (C++), as TetGen's
        if not sw.quiet and len(plc.facets) < n_in:
            print(f"merged {n_in:,} surface triangles into {len(plc.facets):,} facets "
                  "(exactly coplanar neighbours; M keeps them apart)")
    vertices = np.asarray(plc.vertices, dtype=np.float64)
    if sw.plc:
        given: dict[str, Any] = {
            "segments": plc.segments,
            "holes": plc.holes,
            "regions": _region_rows(plc, sw.region_volumes),
        }
    else:  # the vertices only: their convex hull is meshed
        given = {}
    facets = plc.facets if sw.plc else None
    t0 = time.perf_counter()
    # with V, mesh3d prints its own progress lines
    r = _in_thread(
        lambda: incremesh.mesh3d(vertices, facets, **given, **options), sw.quiet or sw.verbose
    )
    seconds = time.perf_counter() - t0
    paths = io3d.write_mesh3d(
        r, str(base), index_base=0 if sw.zero_based else 1, attributes=sw.region_attributes
    )
    ratios = radius_edge_ratios(r.vertices, r.tetrahedra)
    if not sw.quiet:
        worst = float(ratios.max()) if len(ratios) else float("nan")
        left = f", {len(r.unrefined)} left over a bound" if r.complete and len(r.unrefined) else ""
        print(
            f"{len(r.vertices)} vertices, {len(r.tetrahedra)} tetrahedra, worst radius-edge "
            f"{worst:.4g}{left}, {'complete' if r.complete else 'INCOMPLETE'}, {seconds:.3f} s; "
            f"wrote {_wrote(paths)}"
        )
    if len(r.exterior_facets):
        ext = ", ".join(str(int(f) + (0 if sw.zero_based else 1)) for f in r.exterior_facets[:10])
        more = ", ..." if len(r.exterior_facets) > 10 else ""
        print(
            f"incremesh: warning: {len(r.exterior_facets)} facets lie outside the domain (the "
            f"exterior or a hole on both sides) and were removed with it: {ext}{more}",
            file=sys.stderr,
        )
    if sw.verbose:
        _print_verbose_3d(r, ratios)
    if _self_check_failed(r, sw):
        return EXIT_ERROR
    if r.complete:
        return EXIT_OK
    print(
        f"incremesh: INCOMPLETE: stopped by {r.stop_reason}; the mesh was written with "
        f"{len(r.unrefined)} tetrahedra left over a bound ({_unrefined_counts(r)})",
        file=sys.stderr,
    )
    return EXIT_INCOMPLETE_3D


# Front ends by the input's dimension.
FRONT_ENDS: dict[int, Callable[[Any, Path, argparse.Namespace, list[str]], int]] = {
    2: mesh_2d_command,
    3: mesh_3d_command,
}


def _split_groups(argv: list[str], ap: argparse.ArgumentParser) -> tuple[list[str], list[str]]:
    """(switch groups such as ``-pq30a0.01``, everything else)."""
    takes_value = {s for a in ap._actions if a.nargs != 0 for s in a.option_strings}
    groups, rest = [], []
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


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text if isinstance(exc, CommandError) else f"{type(exc).__name__}: {text}"


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = build_parser()
    groups, rest = _split_groups(argv, ap)
    ns = ap.parse_args(rest)
    if ns.switches:
        groups.append(ns.switches)
    try:
        import harness.io as hio

        input_path = Path(ns.input)
        plc = hio.read(input_path, merge_duplicates=ns.merge_duplicates)
        front = FRONT_ENDS.get(plc.dim)
        if front is None:
            dims = ", ".join(f"{d}D" for d in sorted(FRONT_ENDS))
            raise CommandError(
                f"{input_path}: a {plc.dim}D input; this command meshes {dims} inputs"
            )
        _refuse_other_dimension(ap, ns, plc.dim)
        return front(plc, input_path, ns, groups)
    except KeyboardInterrupt:
        print("incremesh: interrupted; nothing written", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - named input errors, malformed files, bad options
        print(f"incremesh: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":
    raise SystemExit(main())
