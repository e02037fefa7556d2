"""The real-input table: every file of the shared corpus is read and validated into a valid
model, or rejected with one specific named error, as ``corpus/MANIFEST.tsv`` says.

Each manifest row is (file, dim, options, expected, reason). ``options`` is a comma list of
reader options (``merge_duplicates``, ``merge_coplanar``), validation options (``volume``,
``split_nonplanar``, ``multi_region``), ``slow`` (run only with RUN_SLOW=1: multi-MB files
and surfaces whose exact validation takes more than a few seconds) and ``heavy`` (validated
here as any row; only ``harness run`` leaves it out unless --slow, for its meshing time). ``expected`` is ``valid`` or
``error:<ExceptionName>``; the raised exception must be exactly that class (a subclass would
not do: the table pins the specific diagnosis). Rows of ``corpus/MANIFEST.tsv`` name files of
the repository (``corpus/real``: permissively licensed copies and our own inputs) and must all
be there; rows of ``corpus/MANIFEST.extra.tsv`` name files kept outside it, in
``../shared/corpus`` relative to the project root (or ``$INCREMESH_EXTRA_CORPUS``), and run
when that folder exists.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest

import harness.io as hio
from harness.errors import InputError
from harness.report.cases import EXTRA_MANIFEST, default_extras_dir
from harness.validate import validate

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = ROOT / "corpus" / "MANIFEST.tsv"
EXTRA = ROOT / "corpus" / EXTRA_MANIFEST
SHARED = Path(default_extras_dir(str(ROOT / "corpus")))
REAL = ROOT / "corpus" / "real"
RUN_SLOW = os.environ.get("RUN_SLOW") == "1"
READ_OPTS = {"merge_duplicates", "merge_coplanar"}
CHECK_OPTS = {"volume", "split_nonplanar", "multi_region"}


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


def rows() -> list[dict[str, str]]:
    """The repository's rows, then the extra rows (each marked with ``_extra``)."""
    return [{**r, "_extra": ""} for r in _read(MANIFEST)] + [
        {**r, "_extra": "1"} for r in _read(EXTRA)
    ]


def locate(row: dict[str, str]) -> Path | None:
    path = (SHARED if row["_extra"] else REAL) / row["file"]
    return path if path.is_file() else None


def outcome(path: Path, options: set[str]) -> tuple[str, int, str]:
    read_kw = {k: True for k in options & READ_OPTS}
    check_kw = {k: True for k in options & CHECK_OPTS}
    try:
        plc = hio.read(path, **read_kw)
        validate(plc, angles=False, **check_kw)
    except InputError as exc:
        return f"error:{type(exc).__name__}", -1, str(exc)
    return "valid", plc.dim, ""


def test_manifest_is_well_formed() -> None:
    seen = set()
    for r in rows():
        assert set(r) == {"file", "dim", "options", "expected", "reason", "_extra"}
        assert r["dim"] in ("2", "3") and r["reason"].strip()
        assert r["expected"] == "valid" or r["expected"].startswith("error:"), r
        opts = {o for o in r["options"].split(",") if o}
        assert opts <= READ_OPTS | CHECK_OPTS | {"slow", "heavy"}, r
        key = (r["file"], r["options"])
        assert key not in seen, key
        seen.add(key)


def test_repository_rows_name_repository_files_and_extra_rows_do_not() -> None:
    for r in rows():
        assert (REAL / r["file"]).is_file() != bool(r["_extra"]), r["file"]


@pytest.mark.skipif(not SHARED.is_dir(), reason="the optional extra corpus is not present")
def test_every_shared_file_has_a_row() -> None:
    listed = {r["file"] for r in rows()}
    files = {p.name for p in SHARED.iterdir() if p.suffix.lower() in hio.READ_EXTENSIONS}
    assert files - listed == set()
    assert {r["file"] for r in rows() if r["_extra"]} - files == set()


def test_every_copied_file_is_attributed() -> None:
    text = (REAL / "ATTRIBUTION.md").read_text()
    listed = {r["file"] for r in rows() if not r["_extra"]}
    for p in REAL.iterdir():
        if p.name == "ATTRIBUTION.md":
            continue
        assert p.name in text, p.name
        assert p.name in listed, p.name


def _params() -> list:
    out = []
    for r in rows():
        opts = {o for o in r["options"].split(",") if o}
        marks = [pytest.mark.skipif("slow" in opts and not RUN_SLOW, reason="slow: RUN_SLOW=1")]
        if r["_extra"]:
            marks.append(pytest.mark.skipif(not SHARED.is_dir(), reason="optional extra corpus"))
        out.append(pytest.param(r, opts, marks=marks, id=f"{r['file']}[{r['options']}]"))
    return out


@pytest.mark.parametrize("row,opts", _params())
def test_corpus_row(row: dict[str, str], opts: set[str]) -> None:
    path = locate(row)
    assert path is not None, f"{row['file']} is listed but not present"
    got, dim, message = outcome(path, opts)
    assert got == row["expected"], f"{row['file']}: {got} ({message}); manifest: {row['reason']}"
    if got == "valid":
        assert dim == int(row["dim"])
    else:  # the message names the offending element (an index) or the file and line
        assert any(ch.isdigit() for ch in message), message
