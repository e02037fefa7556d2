"""The cases a run meshes: the embedded default set and the corpus manifests.

Owns: :class:`Case` (an input with its bounds, expected outcome and provenance), the embedded
default cases (small dyadic inputs built here, so ``harness run`` works with nothing else
present), the ``--quick`` subset, and the parser of ``MANIFEST.tsv`` files (columns ``file``,
``dim``, ``options``, ``expected``, ``reason``; the file is read by ``harness.io.read``).

Options column: whitespace/comma/semicolon separated ``key=value`` tokens (``radius_edge``,
``min_angle`` in degrees, ``max_area``, ``max_volume``, ``max_size``), or Triangle/TetGen-style
switches ``q<number>`` (2D: minimum angle in degrees; 3D: radius-edge ratio) and ``a<number>``;
switches without ``q`` (e.g. ``-p``) ask for no quality refinement.
"""

from __future__ import annotations

import csv
import math
import os
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from harness.compare.base import Bounds
from harness.plc import PLC, Facet


@dataclass
class Case:
    name: str
    dim: int
    bounds: Bounds
    source: str  # "embedded" or the manifest path + file
    expected: str = "meshes"
    reason: str = ""
    plc: PLC | None = None
    load_error: str = ""  # why the input could not be loaded (then plc is None)
    load_status: str = ""  # "skipped" (reader unavailable) or "error" (reader raised)
    tags: list[str] = field(default_factory=list)
    validation: str = ""  # "ok", the validator's named error, or why it did not run

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "name": self.name,
            "dim": self.dim,
            "source": self.source,
            "bounds": self.bounds.to_json(),
            "expected": self.expected,
            "reason": self.reason,
            "load_error": self.load_error,
            "validation": self.validation,
            "tags": list(self.tags),
        }
        if self.plc is not None:
            d["input"] = {
                "vertices": self.plc.n_vertices,
                "segments": len(self.plc.segments),
                "facets": len(self.plc.facets),
                "holes": len(self.plc.holes) if self.plc.holes is not None else 0,
            }
        return d


# --- embedded inputs (dyadic coordinates: every degeneracy is exact in binary) -------------


def _loop(n0: int, n: int) -> list[tuple[int, int]]:
    return [(n0 + i, n0 + (i + 1) % n) for i in range(n)]


def square() -> PLC:
    return PLC(
        dim=2, vertices=[(0, 0), (1, 0), (1, 1), (0, 1)], segments=_loop(0, 4), name="square"
    )


def square_hole() -> PLC:
    v = [(0, 0), (1, 0), (1, 1), (0, 1), (0.25, 0.25), (0.75, 0.25), (0.75, 0.75), (0.25, 0.75)]
    return PLC(
        dim=2,
        vertices=v,
        segments=_loop(0, 4) + _loop(4, 4),
        holes=[(0.5, 0.5)],
        name="square_hole",
    )


def l_shape() -> PLC:
    v = [(0, 0), (1, 0), (1, 0.5), (0.5, 0.5), (0.5, 1), (0, 1)]
    return PLC(dim=2, vertices=v, segments=_loop(0, 6), name="l_shape")


def wedge_2d(angle_deg: float = 15.0) -> PLC:
    """A triangle with a small apex angle (rounded apex direction; the input is what it is)."""
    t = math.radians(angle_deg)
    v = [(0, 0), (1, 0), (math.cos(t), math.sin(t))]
    return PLC(dim=2, vertices=v, segments=_loop(0, 3), name=f"wedge_{angle_deg:g}deg")


def _box_facets(
    lo: tuple[float, float, float], hi: tuple[float, float, float]
) -> tuple[list, list]:
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [
        (x0, y0, z0),
        (x1, y0, z0),
        (x1, y1, z0),
        (x0, y1, z0),
        (x0, y0, z1),
        (x1, y0, z1),
        (x1, y1, z1),
        (x0, y1, z1),
    ]
    f = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
    return v, f


def cube() -> PLC:
    v, f = _box_facets((0, 0, 0), (1, 1, 1))
    return PLC(dim=3, vertices=v, facets=[Facet([np.array(p)]) for p in f], name="cube")


def l_prism() -> PLC:
    """The 2D L-shape extruded to height 1/2: a non-convex polyhedron with a reflex edge."""
    base = [(0, 0), (1, 0), (1, 0.5), (0.5, 0.5), (0.5, 1), (0, 1)]
    v = [(x, y, 0.0) for x, y in base] + [(x, y, 0.5) for x, y in base]
    n = len(base)
    facets = [Facet([np.arange(n)[::-1].copy()]), Facet([np.arange(n, 2 * n)])]
    for i in range(n):
        j = (i + 1) % n
        facets.append(Facet([np.array([i, j, n + j, n + i])]))
    return PLC(dim=3, vertices=v, facets=facets, name="l_prism")


def slab_annulus() -> PLC:
    """A slab with a square through-hole: its top and bottom faces are square annuli."""
    outer = [(0, 0), (1, 0), (1, 1), (0, 1)]
    inner = [(0.25, 0.25), (0.75, 0.25), (0.75, 0.75), (0.25, 0.75)]
    h = 0.25
    v = [(x, y, 0.0) for x, y in outer + inner] + [(x, y, h) for x, y in outer + inner]
    facets = [
        Facet([np.array([0, 1, 2, 3]), np.array([4, 5, 6, 7])], holes=np.array([[0.5, 0.5, 0.0]])),
        Facet(
            [np.array([8, 9, 10, 11]), np.array([12, 13, 14, 15])], holes=np.array([[0.5, 0.5, h]])
        ),
    ]
    for ring in (0, 4):
        for i in range(4):
            a, b = ring + i, ring + (i + 1) % 4
            facets.append(Facet([np.array([a, b, b + 8, a + 8])]))
    return PLC(dim=3, vertices=v, facets=facets, name="slab_annulus")


def default_cases(quick: bool = False) -> list[Case]:
    """The embedded cases; ``quick`` keeps a CI-sized subset."""
    b2 = Bounds(radius_edge=math.sqrt(2.0), max_size=0.01)
    b3 = Bounds(radius_edge=2.0, max_size=0.005)
    items: list[tuple[PLC, Bounds, bool]] = [
        (square(), b2, True),
        (square_hole(), b2, True),
        (l_shape(), b2, False),
        (wedge_2d(15.0), Bounds(radius_edge=math.sqrt(2.0), max_size=0.005), False),
        (cube(), Bounds(radius_edge=2.0, max_size=0.01), True),
        (l_prism(), b3, False),
        (slab_annulus(), b3, False),
    ]
    return [
        Case(name=p.name, dim=p.dim, bounds=b, source="embedded", plc=p)
        for p, b, in_quick in items
        if in_quick or not quick
    ]


# --- manifests ---------------------------------------------------------------------------

_NUM = r"([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)"


def parse_options(text: str, dim: int) -> Bounds:
    """Bounds from a manifest's options column (see the module docstring)."""
    radius_edge: float | None = math.sqrt(2.0) if dim == 2 else 2.0
    max_size: float | None = None
    for tok in re.split(r"[\s,;]+", (text or "").strip()):
        if not tok or tok == "-":
            continue
        if "=" in tok:
            k, v = tok.split("=", 1)
            k = k.strip().lower()
            if k in ("radius_edge", "max_radius_edge", "q3"):
                radius_edge = float(v)
            elif k == "min_angle":
                radius_edge = 1.0 / (2.0 * math.sin(math.radians(float(v))))
            elif k in ("max_area", "max_volume", "max_size", "a"):
                max_size = float(v)
            elif k in ("quality",) and v.lower() in ("none", "off", "0"):
                radius_edge = None
            continue
        if tok.startswith("-") and "q" not in tok:
            radius_edge = None  # switches without q: no quality refinement (as TetGen/Triangle)
        for sw, num in re.findall(r"([qa])" + _NUM, tok.lstrip("-")):
            if sw == "q":
                val = float(num)
                radius_edge = 1.0 / (2.0 * math.sin(math.radians(val))) if dim == 2 else val
            else:
                max_size = float(num)
    return Bounds(radius_edge=radius_edge, max_size=max_size)


# Manifest option words (the io/validation manifests use them instead of switches).
READ_FLAGS = ("merge_duplicates", "merge_coplanar")  # passed to harness.io.read
VALIDATE_FLAGS = ("volume", "split_nonplanar", "multi_region")  # passed to harness.validate
# Excluded from harness run unless --slow: "slow" (reading or validating takes long, so the
# test suite skips the row too) and "heavy" (quick to validate, but meshing and checking it
# with every engine takes minutes: left out of the default run to keep it within 25 minutes).
TAG_FLAGS = ("slow", "heavy")


def _is_flag(tok: str) -> bool:
    """A bare option word (``merge_duplicates``, ``volume``), as opposed to a switch or key=value."""
    return bool(re.fullmatch(r"[a-z][a-z_]{3,}", tok))


def option_flags(text: str) -> list[str]:
    """The bare words of an options column (``merge_duplicates,volume``); switches excluded."""
    return [t for t in re.split(r"[\s,;]+", (text or "").strip()) if t and _is_flag(t)]


def _read_input(path: str, flags: list[str]) -> tuple[PLC | None, str, str]:
    try:
        from harness.io import read
    except ImportError as exc:
        return None, "skipped", f"harness.io.read unavailable ({exc})"
    try:
        return read(path, **{f: True for f in flags if f in READ_FLAGS}), "", ""
    except Exception as exc:  # noqa: BLE001 - a named reader error is the case's outcome
        return None, "error", f"{type(exc).__name__}: {exc}"


def _validate(plc: PLC, flags: list[str]) -> tuple[str, PLC]:
    """ "ok", or the named error the exact validator raises on ``plc``, or why it did not run;
    and the input the engines mesh: with ``split_nonplanar``, the validator's model (its
    non-planar facets split into planar triangles, as the row describes), else ``plc``."""
    try:
        from harness.validate import validate
    except ImportError as exc:
        return f"unavailable: harness.validate ({exc})", plc
    try:
        rep = validate(plc, **{f: True for f in flags if f in VALIDATE_FLAGS})
    except Exception as exc:  # noqa: BLE001 - the named error is the outcome
        return f"{type(exc).__name__}: {exc}", plc
    return "ok", (rep.plc if "split_nonplanar" in flags else plc)


def _resolve(base: str, fname: str) -> str:
    """The manifest's file, beside the manifest or in one of the corpus's sub-folders."""
    for sub in ("", "real", "families", "regressions"):
        p = os.path.join(base, sub, fname)
        if os.path.isfile(p):
            return p
    return os.path.join(base, fname)


def read_manifest(
    path: str,
    *,
    slow: bool = False,
    files_dir: str | None = None,
    missing: list[str] | None = None,
) -> tuple[list[Case], list[str]]:
    """The meshing cases listed in one ``MANIFEST.tsv``, and notes on the rows left out.

    Paths are relative to ``files_dir`` (default: the manifest's folder), or its ``real/``,
    ``families/``, ``regressions/`` sub-folders. Rows tagged ``slow`` are left out unless
    ``slow``; 3D surface rows of a validation manifest (options without ``volume``) are left
    out, since they describe surfaces, not domains to mesh. A row's expected outcome ``valid``
    or ``mesh`` means it must mesh, ``error:Name`` that it must be refused with that error,
    ``TBD`` that nothing is expected yet. Every input is checked by ``harness.validate``.

    A listed file that is not there is a case with a load error (a repository manifest must
    list only files it ships), unless ``missing`` is given: then its name is appended there
    and the row is left out (an extra manifest, whose files are optional).
    """
    base = os.path.abspath(files_dir) if files_dir else os.path.dirname(os.path.abspath(path))
    cases: list[Case] = []
    notes: list[str] = []
    names: dict[str, int] = {}
    with open(path, newline="") as fh:
        rows = [r for r in fh if r.strip() and not r.lstrip().startswith("#")]
    for row in csv.DictReader(rows, delimiter="\t"):
        fname = (row.get("file") or "").strip()
        if not fname:
            continue
        try:
            dim = int((row.get("dim") or "0").strip() or 0)
        except ValueError:
            dim = 0
        opts = (row.get("options") or "").strip()
        flags = option_flags(opts)
        tag = next((t for t in TAG_FLAGS if t in flags), "")
        if tag and not slow:
            notes.append(f"{fname} [{opts}]: {tag} (use --slow)")
            continue
        is_switches = any(t and not _is_flag(t) for t in re.split(r"[\s,;]+", opts))
        if dim == 3 and not is_switches and "volume" not in flags:
            notes.append(f"{fname} [{opts}]: a surface-validation row, not a domain to mesh")
            continue
        full = _resolve(base, fname)
        if os.path.isfile(full):
            plc, status, err = _read_input(full, flags)
        elif missing is not None:  # an optional extra that is not here
            if fname not in missing:
                missing.append(fname)
            continue
        else:  # a repository manifest lists a file the repository does not have
            plc, status, err = None, "error", f"file not present: {os.path.relpath(full)}"
        if plc is not None:
            dim = plc.dim
        stem = os.path.splitext(os.path.basename(fname))[0]
        extra = [f for f in flags if f not in ("volume",) + TAG_FLAGS]
        name = stem + (f"[{','.join(extra)}]" if extra else "")
        names[name] = names.get(name, 0) + 1
        if names[name] > 1:
            name += f"#{names[name]}"
        case = Case(
            name=name,
            dim=dim,
            bounds=parse_options(opts if is_switches else "", dim or 2),
            source=os.path.relpath(full),
            expected=(row.get("expected") or "meshes").strip() or "meshes",
            reason=(row.get("reason") or "").strip(),
            plc=plc,
            load_error=err,
            load_status=status,
            tags=flags,
        )
        if plc is not None:
            case.validation, case.plc = _validate(plc, flags)
        cases.append(case)
    return cases, notes


EXTRA_MANIFEST = "MANIFEST.extra.tsv"
EXTRA_ENV = "INCREMESH_EXTRA_CORPUS"


def default_extras_dir(corpus: str) -> str:
    """Where the extra manifest's files are looked for: ``$INCREMESH_EXTRA_CORPUS`` if set,
    else ``../shared/corpus`` relative to the project root (the folder holding ``corpus``)."""
    env = os.environ.get(EXTRA_ENV)
    if env:
        return env
    root = os.path.dirname(os.path.abspath(corpus))
    return os.path.join(os.path.dirname(root), "shared", "corpus")


@dataclass
class Extras:
    """What became of ``corpus/MANIFEST.extra.tsv``: its rows' files live outside the repository."""

    manifest: str  # the extra manifest's path ("" when the corpus has none)
    folder: str  # where its files were looked for
    present: bool  # the folder exists
    rows: int = 0  # rows in the manifest
    missing: list[str] = field(default_factory=list)  # listed files not found in the folder

    def line(self) -> str:
        """One line for a run's output: what of the extras could not be found."""
        if not self.manifest:
            return ""
        if not self.present:
            return (f"extras: {os.path.relpath(self.folder)} not found; the {self.rows} rows of "
                    f"{os.path.relpath(self.manifest)} were not run")  # fmt: skip
        if self.missing:
            shown = ", ".join(self.missing[:5]) + (", ..." if len(self.missing) > 5 else "")
            return (f"extras: {len(self.missing)} files of {os.path.relpath(self.manifest)} not "
                    f"found in {os.path.relpath(self.folder)}: {shown}")  # fmt: skip
        return ""

    def to_json(self) -> dict[str, Any]:
        return {"manifest": self.manifest, "folder": self.folder, "present": self.present,
                "rows": self.rows, "missing": list(self.missing)}  # fmt: skip


def extra_cases(
    corpus: str, *, slow: bool = False, folder: str | None = None
) -> tuple[list[Case], Extras, list[str]]:
    """Cases of ``corpus/MANIFEST.extra.tsv`` whose files are in ``folder`` (default
    :func:`default_extras_dir`); returns (cases, what could not be found, notes on rows left
    out). Nothing happens when the folder does not exist: the extras are optional."""
    path = os.path.join(corpus, EXTRA_MANIFEST)
    if not os.path.isfile(path):
        return [], Extras("", "", False), []
    folder = folder or default_extras_dir(corpus)
    with open(path) as fh:
        nrows = sum(1 for r in fh if r.strip() and not r.lstrip().startswith("#")) - 1
    ex = Extras(path, folder, os.path.isdir(folder), max(0, nrows))
    if not ex.present:
        return [], ex, []
    cases, notes = read_manifest(path, slow=slow, files_dir=folder, missing=ex.missing)
    return cases, ex, notes


def corpus_cases(corpus: str, *, slow: bool = False) -> tuple[list[Case], list[str], list[str]]:
    """Cases of the manifests under ``corpus`` (MANIFEST.tsv, families/, regressions/).

    Returns (cases, manifest paths read, notes on rows left out). The extra manifest is read
    by :func:`extra_cases`.
    """
    found = []
    cases: list[Case] = []
    notes: list[str] = []
    for rel in (
        "MANIFEST.tsv",
        os.path.join("families", "MANIFEST.tsv"),
        os.path.join("regressions", "MANIFEST.tsv"),
    ):
        p = os.path.join(corpus, rel)
        if os.path.isfile(p):
            found.append(p)
            cs, ns = read_manifest(p, slow=slow)
            cases += cs
            notes += ns
    return cases, found, notes
