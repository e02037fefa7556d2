"""Write the deterministic families to ``corpus/families/`` with their manifest.

Owns: the files under ``corpus/families/`` and ``corpus/families/MANIFEST.tsv`` (columns
``file``, ``dim``, ``options``, ``expected``, ``reason``; read by ``harness run`` through
:func:`harness.report.cases.read_manifest`), and :func:`write_plc_file`, which the fuzzer also
uses to write findings.

Every family is written as a ``.poly`` (TetGen's for 3D, Triangle's for 2D); 3D families whose
facets are all single polygons without holes also get a ``.smesh`` twin (the same PLC in
TetGen's surface format), which the manifest does not list so that each case runs once.
Files are written by :func:`harness.io.write_plc` when that exists, else by the small writer
below; both print each coordinate with ``repr`` (shortest round-trip decimal), so the files
hold exactly the dyadic coordinates the generators made. Output is deterministic: the same
catalogue gives byte-identical files.

Run ``python -m harness.generators.writeout [--out corpus/families]`` to regenerate.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.generators import families2d, families3d
from harness.generators.families2d import FamilyCase
from harness.plc import PLC

DEFAULT_OUT = Path("corpus") / "families"
MANIFEST_COLUMNS = ("file", "dim", "options", "expected", "reason")


@dataclass
class ManifestRow:
    file: str
    dim: int
    options: str
    expected: str
    reason: str

    def line(self) -> str:
        cells = [self.file, str(self.dim), self.options, self.expected, self.reason]
        return "\t".join(c.replace("\t", " ").replace("\n", " ") for c in cells)


# --------------------------------------------------------------------------- minimal writer


def _num(x: float) -> str:
    return repr(float(x))


def _nodes(plc: PLC) -> list[str]:
    out = [f"{plc.n_vertices} {plc.dim} 0 0"]
    out += [" ".join([str(i)] + [_num(c) for c in v]) for i, v in enumerate(plc.vertices)]
    return out


def _tail(plc: PLC) -> list[str]:
    holes = np.asarray(plc.holes).reshape(-1, plc.dim)
    out = [str(len(holes))] + [" ".join([str(i)] + [_num(c) for c in h])
                               for i, h in enumerate(holes)]
    out.append(str(len(plc.regions)))
    for i, r in enumerate(plc.regions):
        mx = -1.0 if r.max_size is None else r.max_size
        out.append(" ".join([str(i)] + [_num(c) for c in r.point] + [_num(r.attribute), _num(mx)]))
    return out


def minimal_poly_text(plc: PLC) -> str:
    """Triangle .poly (2D) or TetGen .poly (3D) text, 0-based."""
    out = [f"# {plc.name or 'PLC'}"] + _nodes(plc)
    if plc.dim == 2:
        out.append(f"{len(plc.segments)} 0")
        out += [f"{i} {int(a)} {int(b)}" for i, (a, b) in enumerate(plc.segments)]
    else:
        out.append(f"{len(plc.facets)} 1")
        for f in plc.facets:
            fh = np.asarray(f.holes).reshape(-1, 3)
            out.append(f"{len(f.polygons)} {len(fh)} {int(f.marker)}")
            out += [" ".join([str(len(p))] + [str(int(v)) for v in p]) for p in f.polygons]
            out += [" ".join([str(i)] + [_num(c) for c in h]) for i, h in enumerate(fh)]
    return "\n".join(out + _tail(plc)) + "\n"


def minimal_smesh_text(plc: PLC) -> str:
    """TetGen .smesh text (3D, one polygon per facet, no facet holes)."""
    if plc.dim != 3 or not smesh_compatible(plc):
        raise ValueError(f"{plc.name}: .smesh needs a 3D PLC with one polygon per facet")
    out = _nodes(plc) + [f"{len(plc.facets)} 1"]
    for f in plc.facets:
        p = f.polygons[0]
        out.append(" ".join([str(len(p))] + [str(int(v)) for v in p] + [str(int(f.marker))]))
    return "\n".join(out + _tail(plc)) + "\n"


def minimal_node_text(plc: PLC) -> str:
    return "\n".join(_nodes(plc)) + "\n"


def smesh_compatible(plc: PLC) -> bool:
    return plc.dim == 3 and all(
        len(f.polygons) == 1 and len(np.asarray(f.holes).reshape(-1, 3)) == 0 for f in plc.facets)


def write_plc_file(plc: PLC, path: str | Path) -> Path:
    """Write ``plc`` by extension (.poly, .smesh, .node): :func:`harness.io.write_plc` if the
    IO package provides it, else the minimal writer of this module."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer: Callable[[PLC, Path], object] | None
    try:
        from harness.io import write_plc as writer
    except ImportError:
        writer = None
    if writer is not None:
        writer(plc, path)
        return path
    ext = path.suffix.lower()
    text = {".poly": minimal_poly_text, ".smesh": minimal_smesh_text,
            ".node": minimal_node_text}[ext](plc)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path


# --------------------------------------------------------------------------- families


def all_cases() -> list[FamilyCase]:
    return families2d.catalogue() + families3d.catalogue()


def file_stem(case: FamilyCase) -> str:
    """``fam2d_<name>`` / ``fam3d_<name>``: distinct from the embedded and real cases."""
    return f"fam{case.dim}d_{case.name}"


def write_families(out: str | Path = DEFAULT_OUT) -> list[ManifestRow]:
    """Write every family and ``MANIFEST.tsv`` into ``out``; returns the manifest rows."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for case in all_cases():
        plc = case.build()
        stem = file_stem(case)
        write_plc_file(plc, out / f"{stem}.poly")
        if smesh_compatible(plc):
            write_plc_file(plc, out / f"{stem}.smesh")
        rows.append(ManifestRow(f"{stem}.poly", case.dim, case.options, case.expected,
                                case.reason))
    text = [
        "# Deterministic input families (harness.generators), written by",
        "# python -m harness.generators.writeout. Coordinates are dyadic and exact.",
        "# 3D files with single-polygon facets also have a .smesh twin (not listed).",
        "\t".join(MANIFEST_COLUMNS),
    ] + [r.line() for r in rows]
    (out / "MANIFEST.tsv").write_text("\n".join(text) + "\n")
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m harness.generators.writeout",
                                 description="write the deterministic families and manifest")
    ap.add_argument("--out", default=str(DEFAULT_OUT), help="output folder (corpus/families)")
    ns = ap.parse_args(argv)
    rows = write_families(ns.out)
    print(f"wrote {len(rows)} families to {ns.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
