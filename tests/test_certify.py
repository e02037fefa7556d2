"""``harness certify``: classification, growth verdicts, findings, the size integral, the report.

Owns: tests of :mod:`harness.certify`, :mod:`harness.certify_measure` and
:mod:`harness.certify_report`. The verdict logic is fed synthetic series and records that
must be judged bounded / growing and inside / outside the hypotheses; the size integral is
checked against properties it must have whatever its quadrature (exact invariance under
scaling by a power of two, agreement between two different root tetrahedralizations and
with an unbiased Monte Carlo estimate); and a small real run through TetGen and CGAL Mesh_3
(ours skipped until it exists) produces a document that validates and renders.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from harness import certify as C
from harness.certify_measure import bisect, lfs_integral, measure_run
from harness.cli import main as cli_main
from harness.compare import get_engine
from harness.compare.base import Bounds
from harness.generators import families3d as f3
from harness.mesh import Mesh

# --------------------------------------------------------------------------- classification


def test_hypotheses_are_strict_in_rho_and_only_for_our_algorithm() -> None:
    inside = {"satisfies_theorem_5_2": True}
    h = C.hypotheses(C.Config(C.OURS, 3.0, 2.0), inside)
    assert h == {"input_angles": True, "rho3": True, "rho2": True, "algorithm": True,
                 "inside": True}
    # rho_3 = 2 sqrt 2 and rho_2 = sqrt 2 are the theorem's thresholds, not inside them
    assert not C.hypotheses(C.Config(C.OURS, 2 * math.sqrt(2), 2.0), inside)["inside"]
    assert not C.hypotheses(C.Config(C.OURS, 3.0, math.sqrt(2)), inside)["inside"]
    assert not C.hypotheses(C.Config(C.OURS, 3.0, 2.0), {"satisfies_theorem_5_2": False})[
        "inside"]
    tg = C.hypotheses(C.Config("tetgen", 3.0, None), inside)
    assert tg["rho3"] and tg["rho2"] is None and not tg["algorithm"] and not tg["inside"]


def test_input_classification_uses_the_validator() -> None:
    gap = C.classify_input(f3.gap_boxes(10))
    assert gap["valid"] and gap["satisfies_theorem_5_2"] and gap["violations"] == []
    assert gap["angles"]["min_dihedral"] == pytest.approx(90.0)
    needle = C.classify_input(f3.needle(4))
    assert needle["valid"] and not needle["satisfies_theorem_5_2"]
    assert needle["violations"] and needle["angles"]["min_segment_segment"] < 60
    bad = f3.unit_cube()
    bad.vertices[0, 0] = 0.25  # the facet x = 0 is no longer planar
    assert not C.classify_input(bad)["valid"]


def test_configurations_give_ours_both_facet_bounds() -> None:
    cfgs = C.configurations([C.OURS, "tetgen"])
    ours = [c for c in cfgs if c.engine == C.OURS]
    assert len(ours) == 6 and {c.rho2 for c in ours} == set(C.RHO2)
    assert [c.rho3 for c in cfgs if c.engine == "tetgen"] == list(C.RHO3)
    b = ours[0].bounds()
    assert isinstance(b, Bounds) and b.radius_edge == 2.0 and b.facet_radius_edge == C.SQRT2
    assert ours[0].label == "incremesh3d rho3=2 rho2=sqrt2"


def test_inputs_cover_every_eps_member_and_the_catalogue() -> None:
    inputs = C.certification_inputs()
    eps = [i for i in inputs if i.k is not None]
    assert len(eps) == len(f3.EPS_FAMILIES) * 10
    assert {i.eps for i in eps} == {Fraction(1, 2**k) for k in range(1, 11)}
    cat = [i for i in inputs if i.k is None]
    assert len({i.family for i in cat}) >= 15 and "gap_boxes_3" not in {i.name for i in cat}
    assert len({i.family for i in inputs}) >= 20
    with pytest.raises(KeyError, match="unknown eps families"):
        C.certification_inputs(families=["nope"])


# --------------------------------------------------------------------------- verdicts


def test_growth_verdicts() -> None:
    ks = list(range(1, 11))
    flat = C.growth(ks, [3.0 + 0.1 * (k % 2) for k in ks])
    assert flat["verdict"] == "bounded" and abs(flat["slope"]) < 0.05
    grows = C.growth(ks, [2.0 ** (0.5 * k) for k in ks])
    assert grows["verdict"] == "growing" and grows["slope"] == pytest.approx(0.5)
    assert C.growth(ks, [None] * 7 + [1.0, 2.0, 3.0])["verdict"] == "insufficient"
    assert C.growth(ks, [2.0 ** -k for k in ks])["verdict"] == "shrinking"
    # noisy but not significantly growing
    noisy = C.growth(ks, [4.0, 4.0, 4.0, 4.0, 3.0, 5.0, 3.0, 5.0, 3.0, 5.0])
    assert noisy["verdict"] == "bounded"


def _rec(k: int, constant: float | None, inside: bool = True, **kw: object) -> dict:
    r = {"input": f"fam_{k}", "family": "fam", "k": k, "eps": 2.0**-k, "engine": C.OURS,
         "config": "cfg", "rho3": 3.0, "rho2": 2.0, "status": "ok", "message": "",
         "complete": True, "measure_status": "ok",
         "measure": {"validity": {"applicable": True, "passed": True, "message": ""}},
         "constant": constant, "size": {"vertices_per_integral": 1.0},
         "hypotheses": {"inside": inside}}
    r.update(kw)
    return r


def test_findings_only_inside_the_hypotheses() -> None:
    assert C._findings(_rec(1, 5.0), None) == []
    assert C._findings(_rec(1, 5.0), 4.0) == ["max lfs/lfs_0 = 5 > bound 4 (Corollary 5.3)"]
    assert C._findings(_rec(1, 5.0, inside=False), 4.0) == []
    assert "did not mesh: timeout" in C._findings(_rec(1, None, status="timeout"), None)[0]
    assert C._findings(_rec(1, None, status="skipped"), None) == []
    assert "incomplete" in C._findings(_rec(1, 2.0, complete=False), None)[0]
    bad = _rec(1, 2.0, measure={"validity": {"applicable": True, "passed": False,
                                             "message": "inverted tet 3"}})
    assert C._findings(bad, None) == ["invalid mesh: inverted tet 3"]


def test_family_growth_inside_the_hypotheses_is_a_finding() -> None:
    inputs = [{"name": f"fam_{k}", "classification": {"satisfies_theorem_5_2": True}}
              for k in range(1, 11)]
    growing = [_rec(k, 2.0 ** (0.3 * k)) for k in range(1, 11)]
    fam = C.family_series(growing, inputs)[0]
    assert fam["growth"]["verdict"] == "growing" and fam["inside"]
    assert fam["findings"] and "grows" in fam["findings"][0]
    outside = [_rec(k, 2.0 ** (0.3 * k), inside=False) for k in range(1, 11)]
    assert C.family_series(outside, inputs)[0]["findings"] == []
    bounded = [_rec(k, 3.0) for k in range(1, 11)]
    assert C.family_series(bounded, inputs)[0]["findings"] == []


def test_validate_certification_names_the_problems() -> None:
    assert C.validate_certification([]) == ["certification is not a JSON object"]
    doc = {"schema": C.SCHEMA_ID, "run": {}, "inputs": [{"name": "a", "family": "a", "k": None,
                                                          "classification": {}, "integral": {}}],
           "runs": [_rec(1, 2.0, input="a", findings=[])], "families": [], "table": [],
           "findings": []}
    assert C.validate_certification(doc) == []
    doc["runs"][0].update(status="timeout")
    assert any("constant without a mesh" in p for p in C.validate_certification(doc))
    doc["runs"][0].update(status="weird", constant=None)
    assert any("status 'weird'" in p for p in C.validate_certification(doc))


# --------------------------------------------------------------------------- measurements


def _tetgen_domain(plc, radius_edge=2.0) -> Mesh:  # type: ignore[no-untyped-def]
    tg = get_engine("tetgen")
    assert tg.available()[0], tg.available()[1]
    return tg.mesh(plc, Bounds(radius_edge=radius_edge), 60)


def test_bisection_halves_volumes_exactly() -> None:
    rng = np.random.default_rng(1)
    tets = np.round(rng.random((5, 4, 3)) * 64) / 64
    kids = bisect(tets)
    assert kids.shape == (10, 4, 3)

    def vol(t: np.ndarray) -> list[Fraction]:
        out = []
        for a, b, c, d in t:
            m = [[Fraction(float(x)) - Fraction(float(y)) for x, y in zip(p, a)] for p in (b, c, d)]
            out.append(abs(m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                           - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                           + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / 6)
        return out

    v, w = vol(tets), vol(kids)
    assert all(w[2 * i] == w[2 * i + 1] == v[i] / 2 for i in range(5))


def test_lfs_integral_is_exactly_scale_invariant() -> None:
    """lfs scales like length, so the integral of lfs^-3 does not change under scaling; by a
    power of two every float operation scales exactly, so neither does the estimate."""
    plc = f3.corner_notch(3)
    dom = _tetgen_domain(plc)
    a = lfs_integral(plc, dom)
    small = f3.affine_image(plc, ((1, 0, 0), (0, 1, 0), (0, 0, 1)), Fraction(1, 8))
    dom_small = Mesh(vertices=dom.vertices / 8, cells=dom.cells, dim=3)
    b = lfs_integral(small, dom_small)
    assert a["complete"] and b["complete"]
    assert b["estimate"] == pytest.approx(a["estimate"], rel=1e-12)
    assert b["evaluations"] == a["evaluations"]


def test_lfs_integral_agrees_across_root_meshes_and_with_monte_carlo() -> None:
    from harness.checks.lfs import check_lfs

    plc = f3.unit_cube()
    coarse = _tetgen_domain(plc, None)
    fine = _tetgen_domain(plc, 1.2)
    a, b = lfs_integral(plc, coarse), lfs_integral(plc, fine)
    assert a["estimate"] == pytest.approx(b["estimate"], rel=0.05)
    mc = check_lfs(fine, plc, samples=4096, seed=3).metrics["lfs_integral"]
    assert abs(mc["estimate"] - a["estimate"]) < 4 * mc["stderr"] + 0.05 * a["estimate"]
    # a budget too small to finish is reported, not hidden
    c = lfs_integral(plc, coarse, max_evaluations=20)
    assert not c["complete"] and c["evaluations"] <= 20 + len(coarse.cells)


def test_lfs_integral_grows_like_one_over_eps_along_a_segment_feature() -> None:
    """small_step's feature is a segment: I ~ 1/eps, so halving eps nearly doubles I."""
    i5, i7 = (lfs_integral(f3.small_step(k), _tetgen_domain(f3.small_step(k)))["estimate"]
              for k in (5, 7))
    assert 3.0 < i7 / i5 < 5.0


def test_measure_run_reports_the_lfs_check_ratio() -> None:
    from harness.checks.lfs import check_lfs

    plc = f3.corner_notch(4)
    mesh = _tetgen_domain(plc)
    m = measure_run(mesh, plc)
    assert m["validity"]["passed"] and m["counts"]["vertices"] == len(mesh.vertices)
    assert m["lfs"]["ratio_max"] == check_lfs(mesh, plc, samples=16).metrics["lfs_ratio_max"]
    broken = Mesh(vertices=mesh.vertices, cells=mesh.cells[:, [1, 0, 2, 3]], dim=3)
    assert not measure_run(broken, plc)["validity"]["passed"]


# --------------------------------------------------------------------------- end to end


def test_small_certification_runs_validates_and_renders(tmp_path: Path) -> None:
    inputs = C.certification_inputs(ks=[1, 2], families=["corner_notch"], catalogue=False)
    configs = C.configurations([C.OURS, "tetgen", "cgal-mesh3"], rho3=[3.0], rho2=[2.0])
    logs: list[str] = []
    doc = C.certify(inputs, configs, budget=60, measure_budget=120, workers=2,
                    log=logs.append)
    assert C.validate_certification(doc) == []
    assert len(doc["runs"]) == 6 and len(logs) == 8  # 6 runs and 2 integrals
    by = {(r["input"], r["engine"]): r for r in doc["runs"]}
    ours_ok, _ = get_engine(C.OURS).available()
    for name in ("corner_notch_1", "corner_notch_2"):
        t = by[(name, "tetgen")]
        assert t["status"] == "ok" and t["constant"] is not None and t["constant"] >= 1
        assert t["size"]["vertices_per_integral"] > 0
        assert not t["hypotheses"]["inside"] and t["hypotheses"]["input_angles"]
        assert by[(name, "cgal-mesh3")]["status"] == "ok"
        if not ours_ok:
            assert by[(name, C.OURS)]["status"] == "skipped"
    assert all(i["integral"]["status"] == "ok" for i in doc["inputs"])
    C_render = __import__("harness.certify_report", fromlist=["render"]).render
    C_render(doc, str(tmp_path))
    assert (tmp_path / "index.html").read_text().count("<table>") == 3
    md = (tmp_path / "README.md").read_text()
    assert "| tetgen rho3=3 |" in md and "corner_notch" in md
    assert (tmp_path / "plots" / "eps_corner_notch.png").stat().st_size > 1000


def test_engine_overrun_is_a_recorded_timeout() -> None:
    inputs = C.certification_inputs(ks=[1], families=["short_edge"], catalogue=False)
    doc = C.certify(inputs, C.configurations(["tetgen"], rho3=[3.0]), budget=1e-4,
                    measure_budget=60, workers=1, log=lambda _m: None)
    assert [r["status"] for r in doc["runs"]] == ["timeout"]
    assert doc["runs"][0]["constant"] is None and doc["findings"] == []
    assert C.validate_certification(doc) == []


def test_cli_rerender_and_bad_arguments(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert cli_main(["certify", "--out", str(tmp_path), "--engines", "triangle"]) == 2
    assert cli_main(["certify", "--out", str(tmp_path), "--rerender"]) == 2  # nothing yet
    inputs = C.certification_inputs(ks=[1], families=["vertex_near_facet"], catalogue=False)
    doc = C.certify(inputs, C.configurations(["tetgen"], rho3=[2.0]), budget=60,
                    measure_budget=60, workers=1, log=lambda _m: None)
    (tmp_path / "certification.json").write_text(json.dumps(doc))
    assert cli_main(["certify", "--out", str(tmp_path), "--rerender"]) == 0
    assert (tmp_path / "index.html").is_file() and (tmp_path / "README.md").is_file()


def test_merge_reuses_integrals_and_keeps_other_configurations(tmp_path: Path) -> None:
    inputs = C.certification_inputs(ks=[1], families=["vertex_near_facet"], catalogue=False)
    first = C.certify(inputs, C.configurations(["tetgen"], rho3=[2.0]), budget=60,
                      measure_budget=60, workers=1, log=lambda _m: None, command="first")
    logs: list[str] = []
    doc = C.certify(inputs, C.configurations(["tetgen"], rho3=[3.0]), budget=60,
                    measure_budget=60, workers=1, log=logs.append, command="second",
                    previous=first)
    assert C.validate_certification(doc) == []
    assert len(logs) == 1 and "integral" not in logs[0]  # the integral is reused
    assert doc["inputs"][0]["integral"] == first["inputs"][0]["integral"]
    assert [r["config"] for r in doc["runs"]] == ["tetgen rho3=2", "tetgen rho3=3"]
    assert doc["runs"][0] == first["runs"][0]
    assert [t["config"] for t in doc["table"]] == ["tetgen rho3=2", "tetgen rho3=3"]
    assert doc["run"]["merged_from"][0]["command"] == "first"
    assert doc["run"]["merged_from"][0]["configs_kept"] == ["tetgen rho3=2"]
    # the same configuration again replaces its runs instead of doubling them
    again = C.certify(inputs, C.configurations(["tetgen"], rho3=[3.0]), budget=60,
                      measure_budget=60, workers=1, log=lambda _m: None, command="third",
                      previous=doc)
    assert [r["config"] for r in again["runs"]] == ["tetgen rho3=2", "tetgen rho3=3"]
    assert [m["command"] for m in again["run"]["merged_from"]] == ["first", "second"]
    # an input whose description changed keeps only the new runs and gets a new integral
    changed = json.loads(json.dumps(doc))
    changed["inputs"][0]["counts"]["vertices"] += 1
    logs.clear()
    fresh = C.certify(inputs, C.configurations(["tetgen"], rho3=[3.0]), budget=60,
                      measure_budget=60, workers=1, log=logs.append, previous=changed)
    assert [r["config"] for r in fresh["runs"]] == ["tetgen rho3=3"] and len(logs) == 2
    from harness.certify_report import render

    render(again, str(tmp_path))
    assert "`first`, then `second`, then `third`" in (tmp_path / "README.md").read_text()


def test_cli_merge_needs_a_valid_snapshot(tmp_path: Path) -> None:
    assert cli_main(["certify", "--out", str(tmp_path), "--engines", "tetgen", "--merge"]) == 2
    (tmp_path / "certification.json").write_text(json.dumps({"schema": "other"}))
    assert cli_main(["certify", "--out", str(tmp_path), "--engines", "tetgen", "--merge"]) == 2
