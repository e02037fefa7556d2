"""The default manifests list only repository files; the extra manifest is optional.

``corpus/MANIFEST.tsv``, ``corpus/families/MANIFEST.tsv`` and ``corpus/regressions/MANIFEST.tsv``
name files that are in the repository, so a fresh clone runs every row. Rows whose files are
kept outside (``../shared/corpus`` relative to the project root) are in
``corpus/MANIFEST.extra.tsv``: ``harness run`` uses them when their folder exists and says in
one line which of them it could not find -- they never appear as skipped records.
"""

from __future__ import annotations

import argparse
import csv
import os
from pathlib import Path

import pytest

from harness.report.cases import EXTRA_ENV, default_extras_dir, extra_cases, read_manifest
from harness.runner import collect_cases

ROOT = Path(__file__).resolve().parent.parent
SQUARE = "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"
HEAD = "file\tdim\toptions\texpected\treason\n"


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    return list(csv.DictReader(lines, delimiter="\t"))


@pytest.mark.parametrize(
    "manifest", ["MANIFEST.tsv", "families/MANIFEST.tsv", "regressions/MANIFEST.tsv"]
)
def test_default_manifests_name_only_repository_files(manifest: str) -> None:
    path = ROOT / "corpus" / manifest
    rows = _rows(path)
    assert rows
    for r in rows:
        here = [path.parent / sub / r["file"] for sub in ("", "real", "families", "regressions")]
        assert any(p.is_file() for p in here), f"{manifest}: {r['file']} is not in the repository"


def test_the_extra_manifest_names_no_repository_file() -> None:
    for r in _rows(ROOT / "corpus" / "MANIFEST.extra.tsv"):
        assert not (ROOT / "corpus" / "real" / r["file"]).exists(), r["file"]


def _corpus(tmp_path: Path) -> tuple[Path, Path]:
    corpus = tmp_path / "proj" / "corpus"
    (corpus / "real").mkdir(parents=True)
    (corpus / "real" / "sq.poly").write_text(SQUARE)
    (corpus / "MANIFEST.tsv").write_text(HEAD + "sq.poly\t2\t\tvalid\tin the repository\n")
    (corpus / "MANIFEST.extra.tsv").write_text(
        "# files kept outside the repository\n" + HEAD
        + "out.poly\t2\t\tvalid\tpresent outside\n"
        + "gone.poly\t2\t\tvalid\tnot present anywhere\n"
        + "gone2.poly\t2\tslow\tvalid\tslow and not present\n"
    )  # fmt: skip
    shared = tmp_path / "shared" / "corpus"
    return corpus, shared


def test_extras_default_folder_is_beside_the_project(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(EXTRA_ENV, raising=False)
    corpus, shared = _corpus(tmp_path)
    assert Path(default_extras_dir(str(corpus))) == shared
    monkeypatch.setenv(EXTRA_ENV, str(tmp_path / "elsewhere"))
    assert default_extras_dir(str(corpus)) == str(tmp_path / "elsewhere")


def test_missing_extras_folder_is_one_line_and_no_case(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(EXTRA_ENV, raising=False)
    corpus, _ = _corpus(tmp_path)
    cases, ex, notes = extra_cases(str(corpus))
    assert cases == [] and notes == [] and not ex.present and ex.rows == 3
    assert "not found" in ex.line() and "3 rows" in ex.line() and "\n" not in ex.line()


def test_extras_present_run_and_missing_files_are_named_not_skipped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(EXTRA_ENV, raising=False)
    corpus, shared = _corpus(tmp_path)
    shared.mkdir(parents=True)
    (shared / "out.poly").write_text(SQUARE)
    cases, ex, notes = extra_cases(str(corpus))
    assert [c.name for c in cases] == ["out"] and cases[0].plc is not None
    assert cases[0].source.endswith(os.path.join("shared", "corpus", "out.poly"))
    assert ex.missing == ["gone.poly"] and "gone.poly" in ex.line()
    assert len(notes) == 1 and "slow" in notes[0]  # a slow row is left out before lookup
    ns = argparse.Namespace(
        corpus=str(corpus), quick=False, slow=False, no_embedded=True, cases=None, extras=None
    )
    all_cases, manifests, _ = collect_cases(ns)
    assert [c.name for c in all_cases] == ["sq", "out"]
    assert all(c.load_error == "" for c in all_cases)
    assert str(corpus / "MANIFEST.extra.tsv") in manifests
    assert ns.extras_status.missing == ["gone.poly"]


def test_a_repository_row_without_its_file_is_an_error_record(tmp_path: Path) -> None:
    (tmp_path / "MANIFEST.tsv").write_text(HEAD + "nothere.poly\t2\t\tvalid\t\n")
    (case,), _ = read_manifest(str(tmp_path / "MANIFEST.tsv"))
    from harness.report.record import make_record

    rec = make_record(case, "incremesh", 10.0, 10.0)
    assert rec["status"] == "error" and "not present" in rec["message"]
    assert rec["as_expected"] is False
