"""Every 3D input of the corpus meshes, or is refused with its named error, as its manifest row
says.

Rows come from ``corpus/MANIFEST.tsv`` (real inputs), ``corpus/families/MANIFEST.tsv`` and
``corpus/regressions/MANIFEST.tsv``; the options column is read as ``harness run`` reads it
(``harness.report.cases``: TetGen switches give the bounds, words are reader and validation
options, ``split_nonplanar`` splits non-planar facets with ``harness.validate`` first, as
``incremesh.mesh3d``'s documentation says to). A row meshes when it describes a domain (TetGen
switches, or the ``volume`` word); a surface-validation row (neither) is meshed only to see its
named error, when that error is not about closing a volume.

Expected outcomes: ``mesh``/``valid`` -> the run completes and meets every promise
(tests/mesh3d_oracle.py, exact); ``error:Name`` -> ``incremesh.mesh3d`` raises an exception of
that class (by name, or its library counterpart:
``harness.report.verdicts.LIBRARY_NAMES``) whose message names an element (or of another
class that the independent validator, ``harness.validate``, also finds in the input: the
library may meet a different true problem first); ``incomplete`` -> the run stops on its own
budget with ``complete=False``. Rows tagged ``slow`` run with RUN_SLOW=1.

Where the library's outcome differs from the validator's verdict in a manifest row, or a row
is too costly for the default run (the exact oracle takes about 3 ms per tetrahedron),
``corpus/MESH3D.tsv`` says so: a row there (file, options as in the manifest, expected outcome
for ``incremesh.mesh3d`` or ``-`` to keep the manifest's, tags, reason) overrides the matching
manifest row. There, ``terminates`` means: the run completes on its own and every check but the
quality check's verification of small-angle excuses passes (an open finding, stated in its
reason).

Files: those of ``corpus/`` (its sub-folders ``real``, ``families``, ``regressions``); rows of
the real-input manifest whose file is not shipped are the extra corpus's, looked up in
``../shared/corpus`` beside the repository (or ``$INCREMESH_EXTRA_CORPUS``) and tested when it
is there. A shipped 3D file without a row fails the suite, and so does a family or regression
row whose file is missing.
"""

from __future__ import annotations

import csv
import os
import re
from pathlib import Path

import pytest

import harness.io as hio
from harness.compare.base import run_isolated
from harness.compare.ours import Ours3DEngine
from harness.report.cases import option_flags, parse_options
from harness.report.verdicts import is_named_error
from tests import mesh3d_oracle as O

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "corpus"
EXTRA = Path(os.environ.get("INCREMESH_EXTRA_CORPUS", ROOT.parent / "shared" / "corpus"))
MANIFESTS = ("MANIFEST.tsv", "families/MANIFEST.tsv", "regressions/MANIFEST.tsv")
RUN_SLOW = os.environ.get("RUN_SLOW") == "1"
READ = ("merge_duplicates", "merge_coplanar")
BUDGET = 120.0  # seconds per row; the mesher gets 60% of it as its own time limit
VOLUME_ERRORS = ("OpenBoundaryError",)  # about closing a volume: not asked of surface rows
OVERRIDES = CORPUS / "MESH3D.tsv"


def _is_named(leaf: str, name: str) -> bool:
    """The raised class ``leaf`` is the expected ``name`` (the rule ``harness run`` uses)."""
    return is_named_error(leaf, name)


def _read_tsv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        lines = [r for r in fh if r.strip() and not r.lstrip().startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def _overrides() -> dict[tuple[str, str], dict[str, str]]:
    return {(r["file"], r["options"]): r for r in _read_tsv(OVERRIDES)}


def _rows() -> list[tuple[str, dict[str, str]]]:
    out = []
    for rel in MANIFESTS:
        out += [(rel, r) for r in _read_tsv(CORPUS / rel) if r["dim"].strip() == "3"]
    return out


def _expected(row: dict[str, str]) -> tuple[str, set[str], str]:
    """The outcome expected of incremesh.mesh3d on this row, its tags, and why."""
    o = _overrides().get((row["file"], row["options"]))
    if o is None:
        return row["expected"].strip(), set(), row["reason"]
    exp = o["expected"].strip()
    tags = {t for t in o["tags"].split(",") if t.strip()}
    return (row["expected"].strip() if exp == "-" else exp), tags, o["reason"]


def _is_switches(opts: str) -> bool:
    return any(t and t.startswith("-") for t in re.split(r"[\s,;]+", opts))


def _meshed(row: dict[str, str]) -> bool:
    opts = row["options"]
    if _is_switches(opts) or "volume" in option_flags(opts):
        return True
    exp = row["expected"]
    return exp.startswith("error:") and exp[6:] not in VOLUME_ERRORS


def _locate(rel: str, name: str) -> Path | None:
    here = [CORPUS / sub / name for sub in ("", "real", "families", "regressions")]
    for p in here + ([EXTRA / name] if rel == "MANIFEST.tsv" else []):
        if p.is_file():
            return p
    return None


def _params() -> list:
    out = []
    for rel, row in _rows():
        if not _meshed(row):
            continue
        path = _locate(rel, row["file"])
        shipped = path is not None and CORPUS in path.parents
        if rel == "MANIFEST.tsv" and path is None:
            continue  # a row of the extra corpus, which is not here
        marks = []
        _, tags, _ = _expected(row)
        if ("slow" in option_flags(row["options"]) or "slow" in tags) and not RUN_SLOW:
            marks.append(pytest.mark.skip(reason="slow: RUN_SLOW=1"))
        tag = "" if shipped or path is None else "extra:"
        out.append(pytest.param(rel, row, marks=marks, id=f"{tag}{row['file']}[{row['options']}]"))
    return out


@pytest.mark.parametrize("rel,row", _params())
def test_corpus_row(rel: str, row: dict[str, str]) -> None:
    path = _locate(rel, row["file"])
    assert path is not None, f"{row['file']} ({rel}) is missing"
    flags = option_flags(row["options"])
    plc = hio.read(path, **{f: True for f in flags if f in READ})
    if "split_nonplanar" in flags:
        from harness.validate import validate

        plc = validate(plc, split_nonplanar=True).plc
    bounds = parse_options(row["options"] if _is_switches(row["options"]) else "", 3)
    expected, _, reason = _expected(row)
    # In a child process (harness.compare.base.run_isolated): a crash of the engine is this
    # row's failure, not the end of the test session.
    run = run_isolated(Ours3DEngine(), plc, bounds, BUDGET)
    if expected.startswith("error:") and expected[6:] in VOLUME_ERRORS and run.status == "ok":
        # The facets do not close by the divergence theorem (an edge on one facet, or on three),
        # yet they enclose a volume: a PLC may have dangling facets, which are meshed as
        # internal facets. The library raises EmptyDomain only when nothing is enclosed; the
        # mesh it returns instead must meet every promise.
        assert run.mesh is not None and len(run.mesh.cells) > 0, run.message
        assert O.mesh_problems(plc, bounds, None, mesh=run.mesh) == [], reason
        return
    if expected.startswith("error:"):
        assert run.status == "error", f"{run.status}: {run.message}; manifest: {reason}"
        leaf = run.message.split(":", 1)[0]
        if not _is_named(leaf, expected[6:]):
            # a different true problem found first: the independent validator must see it too
            from harness.validate import validate

            errors = validate(plc, raise_errors=False, angles=False).errors
            seen = {type(e).__name__ for e in errors}
            assert any(_is_named(leaf, n) for n in seen), (
                f"{run.message}; manifest: {reason}; the validator finds {seen}"
            )
        assert any(ch.isdigit() for ch in run.message), run.message
        return
    assert run.status == "ok" and run.mesh is not None, f"{run.status}: {run.message}"
    if expected == "terminates":
        # mesh3d's own expectation (corpus/MESH3D.tsv) where the mesher ends on its own and the
        # mesh is exact (validity, conformity, Delaunay, agreement), but some cells it leaves for
        # small input angles are beyond the harness's rule for excuses: an open finding, kept
        # visible by the quality check's report, not by this row.
        assert run.mesh.info["complete"] is True, run.mesh.info["stop_reason"]
        problems = O.mesh_problems(plc, bounds, None, mesh=run.mesh)
        assert [p for p in problems if not p.startswith("quality:")] == [], reason
        return
    if expected == "incomplete":
        assert run.mesh.info["complete"] is False
        assert run.mesh.info["stop_reason"] in ("max_steiner", "time_limit")
    else:
        assert expected in ("mesh", "valid"), expected
        assert O.mesh_problems(plc, bounds, None, mesh=run.mesh) == [], reason


def test_every_shipped_3d_input_has_a_meshing_row() -> None:
    rows = {(rel, r["file"]) for rel, r in _rows() if _meshed(r)}
    named = {name for _, name in rows}
    missing = []
    for sub in ("real", "families", "regressions"):
        for p in sorted((CORPUS / sub).iterdir()):
            if p.suffix.lower() not in hio.READ_EXTENSIONS:
                continue
            twin = p.with_suffix(".poly").name  # .smesh twins of listed .poly families
            if p.name in named or (p.suffix == ".smesh" and twin in named):
                continue
            try:
                dim = hio.read(p).dim
            except Exception:  # noqa: BLE001 - unreadable files have their own error rows
                dim = 0
            if dim == 3:
                missing.append(str(p.relative_to(ROOT)))
    assert missing == []
    for rel, name in rows:  # family and regression rows name shipped files
        if rel != "MANIFEST.tsv":
            assert _locate(rel, name) is not None, f"{rel}: {name} is missing"


def test_every_override_names_a_manifest_row() -> None:
    rows = {(r["file"], r["options"]) for _, r in _rows()}
    stray = [k for k in _overrides() if k not in rows]
    assert stray == [], f"corpus/MESH3D.tsv rows without a manifest row: {stray}"
    for o in _overrides().values():
        exp = o["expected"].strip()
        assert exp == "-" or exp in ("mesh", "valid", "incomplete", "terminates") \
            or exp.startswith("error:"), o
        assert o["reason"].strip(), o
