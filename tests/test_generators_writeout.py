"""The written-out families: up to date, exact on reading back, valid as their manifest says.

Owns: tests of :mod:`harness.generators.writeout` and of the committed ``corpus/families/``.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from harness.generators import families3d, writeout
from harness.plc import PLC

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "corpus" / "families"


@pytest.fixture(scope="module")
def fresh(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("families")
    writeout.write_families(out)
    return out


def test_regeneration_is_byte_identical(tmp_path: Path, fresh: Path) -> None:
    writeout.write_families(tmp_path)
    for p in fresh.iterdir():
        assert (tmp_path / p.name).read_bytes() == p.read_bytes(), p.name


def test_committed_families_are_up_to_date(fresh: Path) -> None:
    """The committed corpus holds the current families: the same files, each byte-identical
    or (if only the writer's formatting changed) the same PLC when read back."""
    new = sorted(p.name for p in fresh.iterdir())
    old = sorted(p.name for p in COMMITTED.iterdir())
    assert new == old
    for name in new:
        a, b = (fresh / name).read_bytes(), (COMMITTED / name).read_bytes()
        if a == b:
            continue
        assert name != "MANIFEST.tsv", "the committed manifest is stale"
        io = pytest.importorskip("harness.io")
        _same(io.read(fresh / name), io.read(COMMITTED / name))


def test_manifest_lists_every_poly_once(fresh: Path) -> None:
    with open(fresh / "MANIFEST.tsv", newline="") as fh:
        rows = list(csv.DictReader((r for r in fh if not r.startswith("#")), delimiter="\t"))
    assert [k for k in rows[0]] == list(writeout.MANIFEST_COLUMNS)
    files = [r["file"] for r in rows]
    assert sorted(files) == sorted(p.name for p in fresh.glob("*.poly"))
    assert len(set(files)) == len(files)
    for r in rows:
        assert r["dim"] in ("2", "3") and r["expected"] and r["reason"]
        assert r["expected"] == "mesh" or r["expected"].startswith("error:")


def _same(a: PLC, b: PLC) -> None:
    assert a.dim == b.dim
    assert a.vertices.tobytes() == b.vertices.astype(np.float64).tobytes()
    if a.dim == 2:
        assert a.segments.tolist() == b.segments.tolist()
    else:
        assert len(a.facets) == len(b.facets)
        for fa, fb in zip(a.facets, b.facets):
            assert [p.tolist() for p in fa.polygons] == [list(map(int, p)) for p in fb.polygons]
            assert np.asarray(fa.holes).tolist() == np.asarray(fb.holes).tolist()
    assert np.asarray(a.holes).tolist() == np.asarray(b.holes).tolist()
    assert [tuple(r.point) for r in a.regions] == [tuple(r.point) for r in b.regions]


def _parse_minimal(text: str, dim: int) -> PLC:
    """A reader for exactly what the minimal writer writes (independent of harness.io)."""
    from harness.plc import Facet, Region

    lines = [ln.split() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    it = iter(lines)
    n = int(next(it)[0])
    verts = [[float(x) for x in next(it)[1:1 + dim]] for _ in range(n)]
    segs, facets = [], []
    if dim == 2:
        k = int(next(it)[0])
        segs = [[int(x) for x in next(it)[1:3]] for _ in range(k)]
    else:
        nf = int(next(it)[0])
        for _ in range(nf):
            npoly, nh, mark = (int(x) for x in next(it)[:3])
            polys = [np.array([int(x) for x in next(it)[1:]]) for _ in range(npoly)]
            holes = np.array([[float(x) for x in next(it)[1:4]] for _ in range(nh)]).reshape(-1, 3)
            facets.append(Facet(polygons=polys, holes=holes, marker=mark))
    nh = int(next(it)[0])
    holes = [[float(x) for x in next(it)[1:1 + dim]] for _ in range(nh)]
    nr = int(next(it)[0])
    regions = []
    for _ in range(nr):
        row = next(it)
        regions.append(Region(point=np.array([float(x) for x in row[1:1 + dim]]),
                              attribute=float(row[1 + dim])))
    return PLC(dim=dim, vertices=verts, segments=segs, facets=facets, holes=holes,
               regions=regions)


@pytest.mark.parametrize("case", writeout.all_cases(), ids=lambda c: c.name)
def test_minimal_writer_round_trip_is_exact(case) -> None:  # type: ignore[no-untyped-def]
    plc = case.build()
    _same(plc, _parse_minimal(writeout.minimal_poly_text(plc), plc.dim))


@pytest.mark.parametrize("case", writeout.all_cases(), ids=lambda c: c.name)
def test_io_reader_reads_back_exactly(case, fresh: Path) -> None:  # type: ignore[no-untyped-def]
    io = pytest.importorskip("harness.io")
    if not hasattr(io, "read"):
        pytest.skip("harness.io.read not available")
    plc = case.build()
    stem = writeout.file_stem(case)
    _same(plc, io.read(fresh / f"{stem}.poly"))
    if writeout.smesh_compatible(plc):
        back = io.read(fresh / f"{stem}.smesh")
        assert back.vertices.tobytes() == plc.vertices.tobytes()
        assert len(back.facets) == len(plc.facets)


@pytest.mark.parametrize("case", writeout.all_cases(), ids=lambda c: c.name)
def test_validator_agrees_with_expected_outcome(case) -> None:  # type: ignore[no-untyped-def]
    """The independent exact validator (harness.validate, another engineer's) accepts every
    family expected to mesh and raises the named error of the others."""
    validate = pytest.importorskip("harness.validate").validate
    plc = case.build()
    if case.expected == "mesh":
        validate(plc)
    else:
        name = case.expected.split(":", 1)[1]
        with pytest.raises(Exception) as info:
            validate(plc)
        assert type(info.value).__name__ == name


def test_smesh_refuses_facets_with_holes() -> None:
    plc = families3d.cube_minus_pyramid()
    assert not writeout.smesh_compatible(plc)
    with pytest.raises(ValueError, match="one polygon per facet"):
        writeout.minimal_smesh_text(plc)
