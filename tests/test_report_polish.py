"""Report wording and pictures a user reads: each item of the report polish list is pinned here.

- witnesses are small HTML tables, not truncated raw JSON;
- the per-case lfs-ratio plot stays readable with 100 cases (one row per case, as tall as needed);
- a mesh measure that differs from the domain's only by rounding says so and by how much;
- the quality message says "angles in", not "angle angles";
- bulk metrics of degenerate or huge meshes raise no floating-point warnings.
"""

from __future__ import annotations

import struct
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from harness.checks.quality import check_quality
from harness.checks.validity import _measure_mismatch, check_validity
from harness.mesh import Mesh
from harness.plc import PLC
from harness.report.html import _plot_lfs_cases, witness_html
from harness.report.metrics import (
    dihedral_angles,
    measure,
    mesh_metrics,
    radius_edge,
    triangle_angles,
)


def test_witness_is_a_table_with_one_row_per_offending_cell() -> None:
    w = {"violations": [{"cell": k, "cell_vertices": [k, k + 1, k + 2], "vertex": 20,
                         "cell_points": [[0.42259254900146737, 0.1132], [0.4375, 0.0]]}
                        for k in range(8)]}  # fmt: skip
    h = witness_html(w)
    assert h.count("<table") == 1 and "<th>cell_vertices</th>" in h
    assert h.count("<tr>") == 1 + 5 + 1  # header, WITNESS_ROWS rows, "3 more"
    assert "3 more" in h and "(0.422593, 0.1132)" in h and "{" not in h
    m = witness_html({"measure": {"mesh": "2787/1024", "domain": "2787/1024", "difference": 1e-18}})
    assert "<th>difference</th><td>1e-18</td>" in m


def _png_height(path: Path) -> int:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">I", data[20:24])[0]


def test_lfs_plot_per_case_grows_with_the_number_of_cases(tmp_path: Path) -> None:
    def recs(n: int) -> list[dict]:
        return [{"case": f"case_{i:03d}_a_long_input_name", "engine": e,
                 "lfs_ratio": {"max": 1.0 + i + (3 if e == "triangle" else 0)}}
                for i in range(n) for e in ("incremesh", "triangle")]  # fmt: skip

    small, big = tmp_path / "small.png", tmp_path / "big.png"
    assert _plot_lfs_cases(recs(5), str(small)) and _plot_lfs_cases(recs(100), str(big))
    # 100 rows of 7-point labels need about 0.2 in each: the figure is at least that tall
    assert _png_height(big) >= 100 * 0.2 * 100
    assert _png_height(big) > 5 * _png_height(small) // 2
    assert not _plot_lfs_cases([{"case": "a", "engine": "x", "lfs_ratio": None}], str(small))


def test_measure_differing_by_rounding_says_so() -> None:
    dom = Fraction(2787, 1024)
    msg = _measure_mismatch("volume", dom + Fraction(1, 2**57), dom)
    assert "differs from the domain volume 2.7216796875 by 6.94e-18" in msg
    assert "rounding" in msg and "!=" not in msg
    gross = _measure_mismatch("area", Fraction(1), Fraction(2))
    assert gross.startswith("mesh area 1 != domain area 2") and "rounding" not in gross


def test_validity_reports_the_rounding_wording_on_a_mesh() -> None:
    V = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, np.nextafter(1.0, 2.0)]])
    m = Mesh(V, np.array([[0, 1, 2], [0, 2, 3]]))
    plc = PLC(dim=2, vertices=[[0, 0], [1, 0], [1, 1], [0, 1]],
              segments=[[0, 1], [1, 2], [2, 3], [3, 0]])  # fmt: skip
    r = check_validity(m, plc)
    assert not r.passed and "differs from the domain area 1 by" in r.message


def test_quality_message_names_angles_once() -> None:
    V = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    r = check_quality(Mesh(V, np.array([[0, 1, 2]])), bounds={"max_radius_edge": 2.0})
    assert r.passed and "angles in [45, 90] degrees" in r.message
    assert "angle angles" not in r.message


@pytest.mark.parametrize(
    "V,C",
    [
        (np.array([[0, 0], [0, 0], [1, 1.0]]), np.array([[0, 1, 2]])),  # a zero edge
        (np.array([[0, 0], [1e200, 0], [0, 1e200]]), np.array([[0, 1, 2]])),  # huge
        (
            np.array([[0, 0, 0], [1e120, 0, 0], [0, 1e120, 0], [0, 0, 1e120]]),
            np.array([[0, 1, 2, 3]]),
        ),
        (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]]), np.array([[0, 1, 2, 3]])),
    ],
    ids=["zero-edge", "huge-2d", "huge-3d", "flat-tet"],
)
def test_metrics_raise_no_floating_point_warnings(V: np.ndarray, C: np.ndarray) -> None:
    mesh = Mesh(V, C)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = mesh_metrics(mesh)
        # the pictures colour cells by radius-edge: the measures alone are quiet too
        re = radius_edge(mesh)
        angles = triangle_angles(mesh) if mesh.dim == 2 else dihedral_angles(mesh)
        measure(mesh)
    assert m["quality"]["radius_edge"]["max"] == float("inf") and np.isinf(re).any()
    assert angles.shape[0] == len(C)
