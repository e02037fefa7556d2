"""Where the tests find their input files: the repository's ``corpus/`` and, as an optional
extra where present, ``../shared/corpus`` relative to the project root. No test uses an
absolute path; a test whose inputs are all missing fails (see :func:`require`)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "corpus"
SHARED = ROOT.parent / "shared" / "corpus"  # optional extra, not part of the repository
SUBDIRS = ("real", "families", "regressions")


def corpus_files(patterns: Iterable[str], *, shared: bool = True) -> list[Path]:
    """Files of the repository's corpus (its subfolders) matching any glob pattern, then
    those of the shared corpus (when present) whose names the repository does not hold."""
    pats = list(patterns)
    out: list[Path] = []
    for sub in SUBDIRS:
        for pat in pats:
            out += sorted((CORPUS / sub).glob(pat))
    if shared and SHARED.is_dir():
        have = {p.name for p in out}
        for pat in pats:
            out += [p for p in sorted(SHARED.glob(pat)) if p.name not in have]
    seen: set[Path] = set()
    return [p for p in out if not (p in seen or seen.add(p))]


def locate(name: str) -> Path | None:
    """A corpus file by name: the repository's first, else the shared extra."""
    for sub in SUBDIRS:
        if (CORPUS / sub / name).is_file():
            return CORPUS / sub / name
    if (SHARED / name).is_file():
        return SHARED / name
    return None


def require(paths: list[Path], what: str) -> list[Path]:
    """``paths`` if not empty; else an assertion error: missing inputs fail, never skip."""
    assert paths, f"no input files found for {what} (looked in {CORPUS} and {SHARED})"
    return paths
