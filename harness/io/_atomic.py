"""Atomic file writing: write a temporary file in the target's directory, then ``os.replace``.

A failed write (exception while writing, disk full, bad data) removes the temporary file and
leaves the destination exactly as it was, so no half-written file is ever observed.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO

from harness.errors import WriteError


def _temp_in(dest: Path, binary: bool) -> tuple[IO, Path]:
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp" + dest.suffix,
                               dir=str(dest.parent))
    fh = os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"}))
    return fh, Path(tmp)


@contextlib.contextmanager
def atomic_writer(path: str | Path, binary: bool = False) -> Iterator[IO]:
    """Context manager yielding an open temporary file; on success it replaces ``path``."""
    dest = Path(path)
    if not dest.parent.exists():
        raise WriteError(f"{dest}: directory {dest.parent} does not exist")
    fh, tmp = _temp_in(dest, binary)
    try:
        with fh:
            yield fh
        os.replace(tmp, dest)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def atomic_via(path: str | Path, write_to: Callable[[Path], None]) -> None:
    """Call ``write_to(tmp_path)`` (e.g. a meshio writer) and move the result to ``path``.

    The temporary name keeps the destination's extension, so writers that dispatch on the
    extension (meshio) still choose the right format.
    """
    dest = Path(path)
    if not dest.parent.exists():
        raise WriteError(f"{dest}: directory {dest.parent} does not exist")
    fd, tmp_s = tempfile.mkstemp(prefix=f".{dest.stem}.tmp.", suffix=dest.suffix,
                                 dir=str(dest.parent))
    os.close(fd)
    tmp = Path(tmp_s)
    try:
        write_to(tmp)
        os.replace(tmp, dest)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
