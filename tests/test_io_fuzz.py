"""Fuzzing the readers: truncated and garbage-mutated versions of small real files (and of
small hand-written files in every format) never crash: ``harness.io.read`` returns a PLC or
raises a named :class:`harness.errors.InputError`, and ``validate(..., raise_errors=False)`` on
whatever was read returns a report without raising. No other exception type is allowed."""

from __future__ import annotations

import struct
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import harness.io as hio
from harness.errors import InputError
from harness.validate import validate

REAL = Path(__file__).resolve().parent.parent / "corpus" / "real"


def _binary_stl() -> bytes:
    tris = [((0, 0, 0), (1, 0, 0), (0, 1, 0)), ((0, 0, 0), (0, 1, 0), (0, 0, 1)),
            ((0, 0, 0), (0, 0, 1), (1, 0, 0)), ((1, 0, 0), (0, 0, 1), (0, 1, 0))]
    out = b"solid but binary".ljust(80, b" ") + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<12fH", 0, 0, 0, *[c for p in t for c in p], 0)
    return out


def _binary_ply(endian: str) -> bytes:
    e = "<" if endian == "little" else ">"
    head = (f"ply\nformat binary_{endian}_endian 1.0\nelement vertex 4\nproperty float x\n"
            "property float y\nproperty float z\nelement face 4\n"
            "property list uchar int vertex_indices\nend_header\n").encode()
    v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    f = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    return head + b"".join(struct.pack(e + "3f", *p) for p in v) + b"".join(
        struct.pack(e + "B3i", 3, *t) for t in f)


SYNTHETIC: dict[str, bytes] = {
    "tet.off": b"OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    "tet.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1/1 2/2 4/3\nf -4 -1 -2\nf 2 3 \\\n4\n",
    "tet.stl": _binary_stl(),
    "tet_ascii.stl": (b"solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                      b"vertex 0 1 0\nendloop\nendfacet\nendsolid t\n"),
    "tet_le.ply": _binary_ply("little"),
    "tet_be.ply": _binary_ply("big"),
    "tet.mesh": (b"MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                 b"0 0 1 0\nTriangles\n4\n1 3 2 1\n1 2 4 1\n1 4 3 1\n2 3 4 1\nEnd\n"),
    "sq.poly": (b"4 2 1 1\n1 0 0 5 1\n2 1 0 5 1\n3 1 1 5 1\n4 0 1 5 1\n4 1\n1 1 2 1\n2 2 3 1\n"
                b"3 3 4 1\n4 4 1 1\n1\n1 0.5 0.5\n1\n1 0.2 0.2 1 0.1\n"),
    "tet.poly": (b"4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1\n1 0 1\n3 0 2 1\n1 0 2\n"
                 b"3 0 1 3\n1 0 3\n3 0 3 2\n1 1 4\n3 1 2 3\n0\n1\n0 0.1 0.1 0.1 1 0.5\n"),
    "tet.smesh": b"4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 0\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
}


def _seeds() -> list[tuple[str, bytes]]:
    out = list(SYNTHETIC.items())
    if REAL.is_dir():
        for p in sorted(REAL.iterdir()):
            # (the triangle soup is left out: its thousands of crossings make each run slow)
            if p.suffix.lower() in hio.READ_EXTENSIONS and p.stat().st_size <= 8_000 \
                    and "soup" not in p.name:
                out.append((p.name, p.read_bytes()))
    return out


SEEDS = _seeds()


@st.composite
def mutated(draw: st.DrawFn) -> tuple[str, bytes]:
    name, data = draw(st.sampled_from(SEEDS))
    kind = draw(st.sampled_from(["truncate", "bytes", "insert", "lines", "token"]))
    if kind == "truncate":
        return name, data[: draw(st.integers(0, len(data)))]
    if kind == "bytes":
        buf = bytearray(data)
        for _ in range(draw(st.integers(1, 8))):
            if buf:
                buf[draw(st.integers(0, len(buf) - 1))] = draw(st.integers(0, 255))
        return name, bytes(buf)
    if kind == "insert":
        k = draw(st.integers(0, len(data)))
        junk = draw(st.sampled_from([b"nan", b"-1", b"1e400", b"999999999", b"#", b"\\",
                                     b" ", b"\n", b"0", b"//", b"endsolid", b"\x00"]))
        return name, data[:k] + junk + data[k:]
    lines = data.split(b"\n")
    if kind == "lines" and lines:
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["drop", "dup", "swap"]))
        if op == "drop":
            del lines[i]
        elif op == "dup":
            lines.insert(i, lines[i])
        elif i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        return name, b"\n".join(lines)
    toks = data.split(b" ")
    if toks:
        i = draw(st.integers(0, len(toks) - 1))
        toks[i] = draw(st.sampled_from([b"0", b"-0", b"3", b"-7", b"1.5", b"x", b"inf", b""]))
    return name, b" ".join(toks)


def _read_and_validate(name: str, data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / name
        path.write_bytes(data)
        try:
            plc = hio.read(path)
        except InputError:
            return
        validate(plc, raise_errors=False, volume=plc.dim == 3)


@pytest.mark.parametrize("name,data", SEEDS, ids=[s[0] for s in SEEDS])
def test_seeds_read(name: str, data: bytes) -> None:
    _read_and_validate(name, data)


@settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated())
def test_mutated_files_never_crash(sample: tuple[str, bytes]) -> None:
    _read_and_validate(*sample)


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(SEEDS), st.data())
def test_every_truncation_point_is_safe(seed: tuple[str, bytes], data: st.DataObject) -> None:
    name, raw = seed
    k = data.draw(st.integers(0, len(raw)))
    _read_and_validate(name, raw[:k])


@pytest.mark.parametrize("name", ["tet.obj", "tet.off", "tet.smesh"])
def test_mutation_yields_named_error(name: str) -> None:
    """The harness itself can fail: a corrupted index is reported, not ignored."""
    data = SYNTHETIC[name].replace(b"3 0 1 3", b"3 0 1 9").replace(b"f 1 3 2", b"f 1 3 9")
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / name
        p.write_bytes(data)
        with pytest.raises(InputError, match=r"9"):
            hio.read(p)
