"""Line-oriented tokenizing shared by the text readers (TetGen/Triangle, OFF, OBJ).

A reader asks a :class:`Lines` cursor for the next non-empty, non-comment line as a list of
tokens and converts tokens with :meth:`Lines.int`/:meth:`Lines.float`, which raise
:class:`harness.errors.ParseError` naming the file and 1-based line number.
"""

from __future__ import annotations

import math
from pathlib import Path

from harness.errors import ParseError

# Counts larger than this are treated as corrupt rather than allocated (a 2**31 vertex file
# would not fit the model anyway; a mutated header must not make us allocate gigabytes).
MAX_COUNT = 50_000_000


def read_text(path: str | Path) -> str:
    """The file as text; undecodable bytes and NUL bytes are a ParseError."""
    data = Path(path).read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        try:
            text = data.decode("latin-1")
        except UnicodeDecodeError as exc:  # pragma: no cover - latin-1 decodes every byte
            raise ParseError(f"not a text file ({exc})", str(path)) from exc
    if "\x00" in text:
        raise ParseError("not a text file (contains NUL bytes)", str(path))
    return text


class Lines:
    """Cursor over the significant lines of a text file (comments start with ``comment``)."""

    def __init__(self, text: str, path: str, comment: str = "#") -> None:
        self.path = path
        self.rows: list[tuple[int, list[str]]] = []
        for no, raw in enumerate(text.splitlines(), start=1):
            if comment:
                k = raw.find(comment)
                if k >= 0:
                    raw = raw[:k]
            toks = raw.split()
            if toks:
                self.rows.append((no, toks))
        self.pos = 0
        self.line = 0  # line number of the row last returned

    def at_end(self) -> bool:
        return self.pos >= len(self.rows)

    def next(self, what: str) -> list[str]:
        """The tokens of the next significant line; ParseError if the file ends first."""
        if self.pos >= len(self.rows):
            last = self.rows[-1][0] if self.rows else 0
            raise ParseError(f"unexpected end of file while reading {what}", self.path, last)
        self.line, toks = self.rows[self.pos]
        self.pos += 1
        return toks

    def error(self, message: str) -> ParseError:
        return ParseError(message, self.path, self.line)

    def need(self, toks: list[str], n: int, what: str) -> None:
        if len(toks) < n:
            raise self.error(f"{what}: expected at least {n} values, found {len(toks)}")

    def int(self, tok: str, what: str) -> int:
        try:
            if "_" in tok:
                raise ValueError(tok)
            return int(tok)
        except ValueError:
            pass
        try:  # some writers print indices as 3.0
            x = float(tok)
        except ValueError:
            raise self.error(f"{what}: {tok!r} is not an integer") from None
        if not math.isfinite(x) or x != int(x):
            raise self.error(f"{what}: {tok!r} is not an integer")
        return int(x)

    def count(self, tok: str, what: str) -> int:
        n = self.int(tok, what)
        if n < 0 or n > MAX_COUNT:
            raise self.error(f"{what}: count {n} out of range [0, {MAX_COUNT}]")
        return n

    def float(self, tok: str, what: str) -> float:
        if "_" in tok:
            raise self.error(f"{what}: {tok!r} is not a number")
        try:
            return float(tok)
        except ValueError:
            raise self.error(f"{what}: {tok!r} is not a number") from None
