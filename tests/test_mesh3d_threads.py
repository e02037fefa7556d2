"""``incremesh.mesh3d(..., threads=2)``: a second thread builds the facet regions and
classifies the small angles while the first sets the refinement up, inserts the input points
into the facets' 2D meshes while the first inserts them into the volume mesh, shares their
checks, and then runs the input's intersection check beside the refinement, which stops if the
check fails (src_cpp/mesh3d/mesh3d.cpp, Engine::insert_inputs_beside). The promise is that the
number of threads changes nothing: the same result, every array and statistic bit for bit, and
on a bad input the same named error with the same message."""

from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path

import incremesh
import numpy as np
import pytest
from incremesh.plc import PLCError

import harness.io as hio

CORPUS = Path(__file__).resolve().parent.parent / "corpus"

# (file under corpus/, mesh3d options): a real surface (the largest that runs fast), a cube
# with a size bound, a facet with a hole and a flap outside the domain.
MESHED = [
    ("real/cgal__fandisk.off", {}),
    ("families/fam3d_cube.poly", {"max_volume": 1e-3}),
    ("regressions/dangling_flap_exterior.poly", {}),
    ("regressions/dangling_flap_in_hole.poly", {}),
    ("regressions/plcval_inner_loop_filled.poly", {}),
]
# Inputs refused by the intersection check (the second thread's) and by an earlier stage (the
# first thread's).
REFUSED = [
    "real/trimesh__soup.stl",
    "regressions/plcval_inner_loop_repeated.poly",
    "real/cgal__mpi.off",
    # (large surfaces refused by the intersection check: the second thread finds it while the
    # first refines)
    "real/trimesh__featuretype.STL",
    "real/trimesh__octagonal_pocket.stl",
]


def _digest(res: incremesh.Mesh3DResult) -> str:
    """Every field of the result; the statistics without their timings."""
    h = hashlib.sha256()
    for f in dataclasses.fields(res):
        x = getattr(res, f.name)
        h.update(f.name.encode())
        if isinstance(x, np.ndarray):
            h.update(str(x.dtype).encode() + repr(x.shape).encode())
            h.update(np.ascontiguousarray(x).tobytes())
        elif isinstance(x, dict):
            h.update(repr(sorted((k, v) for k, v in x.items() if not k.startswith("seconds"))).encode())
        else:
            h.update(repr(x).encode())
    return h.hexdigest()


@pytest.mark.parametrize("name,opts", MESHED, ids=[m[0] for m in MESHED])
def test_two_threads_give_the_same_result(name: str, opts: dict) -> None:
    plc = hio.read(CORPUS / name)
    one = incremesh.mesh3d(plc, **opts)
    assert one.complete and len(one.tetrahedra) > 0
    d1 = _digest(one)
    for threads in (2, 3):
        assert _digest(incremesh.mesh3d(plc, threads=threads, **opts)) == d1, threads


def test_the_digest_sees_a_changed_result() -> None:
    """The comparison above can fail: one changed entry changes the digest."""
    res = incremesh.mesh3d(hio.read(CORPUS / "families/fam3d_cube.poly"), max_volume=1e-3)
    d = _digest(res)
    res.tetrahedra[0, [0, 1]] = res.tetrahedra[0, [1, 0]]
    assert _digest(res) != d
    res.tetrahedra[0, [0, 1]] = res.tetrahedra[0, [1, 0]]
    res.stats["predicate_calls"] += 1
    assert _digest(res) != d


@pytest.mark.parametrize("name", REFUSED)
def test_two_threads_raise_the_same_named_error(name: str) -> None:
    plc = hio.read(CORPUS / name)
    errors = []
    for threads in (1, 2):
        with pytest.raises(PLCError) as info:
            incremesh.mesh3d(plc, threads=threads)
        errors.append((type(info.value), str(info.value)))
    assert errors[0] == errors[1]


def test_process_counters_resume_after_two_threads() -> None:
    """The process-wide predicate counters pause while the two threads run (they would pass
    their cache lines back and forth) and count again afterwards, on a good input and after a
    refused one; the result's own count of the meshing is the same as with one thread."""
    from incremesh import predicates as P

    cube = hio.read(CORPUS / "families/fam3d_cube.poly")
    soup = hio.read(CORPUS / "real/trimesh__soup.stl")
    one = incremesh.mesh3d(cube, max_volume=1e-3)
    for plc in (cube, soup):
        try:
            two = incremesh.mesh3d(plc, max_volume=1e-3, threads=2)
            assert two.stats["predicate_calls"] == one.stats["predicate_calls"] > 0
        except PLCError:
            assert plc is soup
        P.reset_stats()
        P.orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1.0])
        assert P.stats()["orient2d"]["calls"] == 1


def test_concurrent_calls_with_two_threads_each() -> None:
    """Two Python threads, each meshing with threads=2 at the same time (the GIL is released):
    both get the one-thread result (but for the predicate counts, read off the process-wide
    counters, to which the other call adds its own)."""
    import threading

    def digest(res: incremesh.Mesh3DResult) -> str:
        for k in ("predicate_calls", "predicate_exact"):
            res.stats.pop(k)
        return _digest(res)

    plc = hio.read(CORPUS / "real/cgal__fandisk.off")
    want = digest(incremesh.mesh3d(plc))
    got: list[str] = []

    def work() -> None:
        got.append(digest(incremesh.mesh3d(plc, threads=2)))

    ts = [threading.Thread(target=work) for _ in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert got == [want, want]


def test_a_time_limit_while_the_input_points_go_in() -> None:
    """A budget that runs out while the input points go in (on two threads: the volume mesh on
    the first, the facet meshes on the second, which stops where the first did) gives what it
    gives with one thread: an incomplete result with every input vertex and, the volume not
    being marked, no tetrahedra or boundary triangles."""
    plc = hio.read(CORPUS / "real/cgal__fandisk.off")
    got = []
    for threads in (1, 2):
        res = incremesh.mesh3d(plc, time_limit=1e-9, threads=threads)
        assert not res.complete and res.stop_reason == "time_limit", threads
        assert len(res.vertices) == len(plc.vertices) and len(res.tetrahedra) == 0, threads
        got.append([np.asarray(getattr(res, k)).tobytes() for k in ("vertices", "tetrahedra", "triangles")])
    assert got[0] == got[1]
