"""The real-input table: every file of the shared corpus is read and validated into a valid
model, or rejected with one specific named error, as ``corpus/MANIFEST.tsv`` says.

Each manifest row is (file, dim, options, expected, reason). ``options`` is a comma list of
reader options (``merge_duplicates``, ``merge_coplanar``), validation options (``volume``,
``split_nonplanar``, ``multi_region``) and ``slow`` (run only with RUN_SLOW=1: multi-MB files
and surfaces whose exact validation takes more than a few seconds). ``expected`` is ``valid`` or
``error:<ExceptionName>``; the raised exception must be exactly that class (a subclass would
not do: the table pins the specific diagnosis). Files come from the repository's corpus/real
(the permissively licensed copies) and, as an optional extra where present, from
``../shared/corpus`` relative to the project root; a row is a test case when its file is
found, and the rows of the repository's own files must all be found (missing inputs fail).
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest

import harness.io as hio
from harness.errors import InputError
from harness.validate import validate

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = ROOT / "corpus" / "MANIFEST.tsv"
SHARED = ROOT.parent / "shared" / "corpus"  # optional extra, not part of the repository
REAL = ROOT / "corpus" / "real"
RUN_SLOW = os.environ.get("RUN_SLOW") == "1"
READ_OPTS = {"merge_duplicates", "merge_coplanar"}
CHECK_OPTS = {"volume", "split_nonplanar", "multi_region"}


def rows() -> list[dict[str, str]]:
    with MANIFEST.open(newline="") as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


def locate(name: str) -> Path | None:
    for base in (REAL, SHARED):
        if (base / name).is_file():
            return base / name
    return None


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
        assert set(r) == {"file", "dim", "options", "expected", "reason"}
        assert r["dim"] in ("2", "3") and r["reason"].strip()
        assert r["expected"] == "valid" or r["expected"].startswith("error:"), r
        opts = {o for o in r["options"].split(",") if o}
        assert opts <= READ_OPTS | CHECK_OPTS | {"slow"}, r
        key = (r["file"], r["options"])
        assert key not in seen, key
        seen.add(key)


def test_every_corpus_file_has_a_row() -> None:
    """Every readable file of corpus/real (and of the shared corpus, where present) has a
    row; with the shared corpus, every row names a file of one of the two."""
    listed = {r["file"] for r in rows()}
    bases = [REAL] + ([SHARED] if SHARED.is_dir() else [])
    files = {p.name for b in bases for p in b.iterdir() if p.suffix.lower() in hio.READ_EXTENSIONS}
    assert files, "no corpus files found"
    assert files - listed == set()
    if SHARED.is_dir():
        assert listed - files == set()


def test_repository_rows_are_all_found() -> None:
    """The rows of files the repository ships are never left out for a missing file."""
    present = {p.name for p in REAL.iterdir()}
    ours = [r for r in rows() if r["file"] in present]
    assert ours, "corpus/real has no rows"
    assert all(locate(r["file"]) is not None for r in ours)
    assert len(_params()) >= len(ours)


def test_every_copied_file_is_attributed() -> None:
    text = (REAL / "ATTRIBUTION.md").read_text()
    listed = {r["file"] for r in rows()}
    for p in REAL.iterdir():
        if p.name == "ATTRIBUTION.md":
            continue
        assert p.name in text, p.name
        assert p.name in listed, p.name


def _params() -> list:
    """One case per row whose file is found (the repository's rows always are: see
    test_repository_rows_are_all_found)."""
    out = []
    for r in rows():
        if locate(r["file"]) is None:
            continue  # a file of the optional shared corpus, absent here
        opts = {o for o in r["options"].split(",") if o}
        marks = [pytest.mark.skipif("slow" in opts and not RUN_SLOW, reason="slow: RUN_SLOW=1")]
        out.append(pytest.param(r, opts, marks=marks, id=f"{r['file']}[{r['options']}]"))
    return out


@pytest.mark.parametrize("row,opts", _params())
def test_corpus_row(row: dict[str, str], opts: set[str]) -> None:
    path = locate(row["file"])
    assert path is not None, row["file"]
    got, dim, message = outcome(path, opts)
    assert got == row["expected"], f"{row['file']}: {got} ({message}); manifest: {row['reason']}"
    if got == "valid":
        assert dim == int(row["dim"])
    else:  # the message names the offending element (an index) or the file and line
        assert any(ch.isdigit() for ch in message), message
