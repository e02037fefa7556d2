"""Property tests of incremesh.predicates against the exact Fraction oracle.

Each test names one property: agreement with harness.checks.exact on every family of
harness.generators.predicate_families (random, exactly degenerate dyadic sets, their
near-degenerate twins, segment and face points), the symmetry laws of each predicate, the
documented results on degenerate first arguments, the exact-zero promise of face points, and
the stats() counters. The last section tests ``harness selfcert`` itself, including that it
fails on a deliberately broken predicate.
"""

from __future__ import annotations

import itertools
import random
from fractions import Fraction
from types import SimpleNamespace
from typing import Any

import incremesh
import incremesh.predicates as P
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness import selfcert
from harness.checks import exact as E
from harness.generators import predicate_families as G

lib_case = G.case_to_library


def lib(pred: str, case: G.Case) -> int:
    return getattr(P, pred)(*lib_case(case))


def oracle(pred: str, case: G.Case) -> int:
    return getattr(E, pred)(*case)


# --------------------------------------------------------------------------- agreement


@pytest.mark.parametrize("fam", G.FAMILIES, ids=lambda f: f"{f.predicate}-{f.name}")
def test_agrees_with_oracle_on_family(fam: G.Family) -> None:
    # one test per family (100+ of them): half the profile's examples each
    @settings(max_examples=max(10, settings.default.max_examples // 2))
    @given(G.case_strategy(fam.predicate, fam.name))
    def check(case: G.Case) -> None:
        got = lib(fam.predicate, case)
        assert isinstance(got, int) and got in (-1, 0, 1)
        assert got == oracle(fam.predicate, case), case

    check()


@pytest.mark.sanitizer_subset
@pytest.mark.parametrize("pred", G.PREDICATES)
def test_agrees_with_oracle_deterministic_sweep(pred: str) -> None:
    for name, case in G.deterministic_cases(pred, 150, seed=1):
        assert lib(pred, case) == oracle(pred, case), (name, case)


# Hand-picked regression and sanity cases, each with the oracle's answer checked by hand.
HAND_CASES: list[tuple[str, tuple[Any, ...], int]] = [
    ("orient2d", ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0)), 1),
    # det = 0.3 - 3 * 0.1 in exact binary: double(0.3) = 0.29999999999999998889...,
    # 3 * double(0.1) = 0.30000000000000001665...: negative, so not collinear
    ("orient2d", ((0.0, 0.0), (1.0, 3.0), (0.1, 0.3)), -1),
    ("orient2d", ((0.5, 0.5), (12.0, 12.0), (24.0, 24.0)), 0),
    ("orient3d", ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), 1),
    ("incircle", ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)), 0),
    ("incircle", ((0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (0.5, 0.5)), 1),  # clockwise abc
    (
        "insphere",
        ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0, 1.0)),
        0,
    ),
    (
        "insphere",
        ((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.5, 0.5, 0.5)),
        1,
    ),
    ("encroaches_segment", ((0.0, 0.0), (2.0, 0.0), (1.0, 1.0)), 0),
    ("encroaches_segment", ((0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 0.6, 0.8)), -1),
    (
        "encroaches_triangle",
        ((0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (0.0, 2.0, 0.0), (2.0, 2.0, 0.0)),
        0,
    ),
    (
        "encroaches_triangle",
        ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)),
        1,
    ),
    ("orient2d_projected", ((0.0, 0.0, 5.0), (1.0, 0.0, 7.0), (0.0, 1.0, 9.0), 0), -1),
    ("orient2d_projected", ((0.0, 0.0, 5.0), (1.0, 0.0, 7.0), (0.0, 1.0, 9.0), 1), 1),
    ("orient2d_projected", ((0.0, 0.0, 5.0), (1.0, 0.0, 7.0), (0.0, 1.0, 9.0), 2), 1),
]


@pytest.mark.sanitizer_subset
@pytest.mark.parametrize("pred,case,want", HAND_CASES)
def test_hand_cases(pred: str, case: tuple[Any, ...], want: int) -> None:
    assert oracle(pred, case) == want
    assert lib(pred, case) == want


# --------------------------------------------------------------------------- symmetry laws


def _swap(case: G.Case, i: int, j: int) -> G.Case:
    c = list(case)
    c[i], c[j] = c[j], c[i]
    return tuple(c)


ORIENT_ARITY = {"orient2d": 3, "orient3d": 4, "orient2d_projected": 3}


@pytest.mark.parametrize("pred", list(ORIENT_ARITY))
def test_orient_swapping_two_arguments_flips_the_sign(pred: str) -> None:
    n = ORIENT_ARITY[pred]

    @given(G.case_strategy(pred), st.sampled_from(list(itertools.combinations(range(n), 2))))
    def check(case: G.Case, ij: tuple[int, int]) -> None:
        assert lib(pred, _swap(case, *ij)) == -lib(pred, case)

    check()


BALL_FIRST = {"incircle": 3, "insphere": 4, "encroaches_triangle": 3, "encroaches_segment": 2}


@pytest.mark.parametrize("pred", list(BALL_FIRST))
def test_ball_tests_are_invariant_under_permutations_of_the_first_arguments(pred: str) -> None:
    n = BALL_FIRST[pred]
    perms = list(itertools.permutations(range(n)))

    @given(G.case_strategy(pred), st.sampled_from(perms))
    def check(case: G.Case, perm: tuple[int, ...]) -> None:
        permuted = tuple(case[i] for i in perm) + case[n:]
        assert lib(pred, permuted) == lib(pred, case)

    check()


@given(G.case_strategy("orient2d"))
def test_orient2d_is_invariant_under_rotation(case: G.Case) -> None:
    a, b, c = case
    assert lib("orient2d", (b, c, a)) == lib("orient2d", case)


# --------------------------------------------------------------------------- degenerate first args


@given(G.point_set_strategy(lambda s, n: G.collinear_points(s, n, 2), 4))
def test_incircle_of_collinear_first_points_is_zero(pts: list) -> None:
    assert P.incircle(*pts) == 0
    assert P.incircle(pts[0], pts[1], pts[2], (0.5, 0.25)) == 0


@given(
    G.point_set_strategy(G.coplanar_slanted_points, 4),
    st.tuples(st.floats(-4, 4), st.floats(-4, 4), st.floats(-4, 4)),
)
def test_insphere_of_coplanar_first_points_is_zero(pts: list, e: tuple) -> None:
    assert P.insphere(*pts, e) == 0


@given(
    G.point_set_strategy(lambda s, n: G.collinear_points(s, n, 3), 3),
    st.tuples(st.floats(-4, 4), st.floats(-4, 4), st.floats(-4, 4)),
)
def test_encroaches_triangle_of_collinear_triangle_is_zero(pts: list, p: tuple) -> None:
    assert P.encroaches_triangle(*pts, p) == 0


@pytest.mark.sanitizer_subset
def test_degenerate_first_arguments_with_repeated_points() -> None:
    a, b = (0.25, 0.5), (1.0, -3.0)
    assert P.incircle(a, a, b, (0.0, 0.0)) == 0
    x, y, z = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    assert P.insphere(x, x, y, z, (0.1, 0.1, 0.1)) == 0
    assert P.encroaches_triangle(x, y, y, (0.5, 0.0, 0.0)) == 0
    # a == b: the diametral ball is empty; -(p-a).(p-a) is negative off a, zero at a
    assert P.encroaches_segment(a, a, b) == E.encroaches_segment(a, a, b) == -1
    assert P.encroaches_segment(a, a, a) == E.encroaches_segment(a, a, a) == 0


# --------------------------------------------------------------------------- implicit points


@given(G.point_set_strategy(lambda s, n: G.face_points(s, n), 4))
def test_four_face_points_of_one_plane_are_exactly_coplanar(fps: list) -> None:
    lfps = [G.to_library(f) for f in fps]
    assert P.orient3d(*lfps) == 0
    f = fps[0]
    assert P.orient3d(f.o, f.p, f.q, lfps[1]) == 0


@given(G.point_set_strategy(lambda s, n: G.face_points(s, n), 3))
def test_orient3d_of_three_face_points_and_an_apex_agrees_with_oracle(fps: list) -> None:
    f = fps[0]
    normal = E.cross(E.sub(f.p, f.o), E.sub(f.q, f.o))
    apex = tuple(float(o + n) for o, n in zip(f.o, normal))
    lfps = [G.to_library(x) for x in fps]
    assert P.orient3d(*lfps, apex) == E.orient3d(*fps, apex)


@pytest.mark.sanitizer_subset
def test_implicit_point_objects_expose_their_definition() -> None:
    s = incremesh.SegmentPoint((0.0, 0.0, 0.0), (1.0, 2.0, 3.0), 0.1)
    assert tuple(s.a) == (0.0, 0.0, 0.0) and tuple(s.b) == (1.0, 2.0, 3.0) and s.t == 0.1
    assert s.dim == 3 and len(s.approx) == 3
    f = incremesh.FacePoint((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 0.1, 0.2)
    assert (f.u, f.v, f.dim) == (0.1, 0.2, 3)
    # approx is a rounding of the exact position: compare against the oracle, relative 2^-50
    for obj in (s, f):
        ex = E.to_exact(obj)
        for x, y in zip(obj.approx, ex):
            assert abs(Fraction(x) - y) <= abs(y) * Fraction(1, 2**50) + Fraction(1, 2**1000)


def test_segment_points_of_one_segment_are_collinear_with_it() -> None:
    rng = G.RandomSource(random.Random(3))
    for _ in range(100):
        a, b = G.random_point(rng, 2), G.random_point(rng, 2)
        s1 = incremesh.SegmentPoint(a, b, G.nondyadic_t(rng))
        s2 = incremesh.SegmentPoint(a, b, G.nondyadic_t(rng))
        assert P.orient2d(a, s1, s2) == 0
        assert P.orient2d(s1, s2, b) == 0


# --------------------------------------------------------------------------- stats


@pytest.mark.sanitizer_subset
def test_stats_count_calls_per_predicate() -> None:
    P.reset_stats()
    st0 = P.stats()
    assert set(G.PREDICATES) <= set(st0)
    assert all(st0[p]["calls"] == 0 and st0[p]["exact"] == 0 for p in G.PREDICATES)
    for k, pred in enumerate(G.PREDICATES):
        for _, case in G.deterministic_cases(pred, k + 3, seed=2):
            lib(pred, case)
    st1 = P.stats()
    for k, pred in enumerate(G.PREDICATES):
        assert st1[pred]["calls"] == k + 3
        assert 0 <= st1[pred]["exact"] <= st1[pred]["calls"]
    P.reset_stats()
    assert all(P.stats()[p]["calls"] == 0 for p in G.PREDICATES)


DEGENERATE_FAMILY = {
    "orient2d": "collinear",
    "orient3d": "coplanar_slanted",
    "incircle": "cocircular",
    "insphere": "cospherical",
    "encroaches_segment": "thales3d",
    "encroaches_triangle": "great_circle",
    "orient2d_projected": "collinear",
    "radius_edge_over": "corner_tie",
    "volume_over": "volume_tie",
    "triangle_radius_edge_over": "ratio_tie",
    "area_over": "area_tie",
}


@pytest.mark.parametrize("pred", G.PREDICATES)
def test_exactly_degenerate_inputs_reach_the_exact_stage(pred: str) -> None:
    fam = G.family(pred, DEGENERATE_FAMILY[pred])
    src = G.RandomSource(random.Random(9))
    cases = [fam.generate(src) for _ in range(40)]
    P.reset_stats()
    for c in cases:
        assert lib(pred, c) == 0
    s = P.stats()[pred]
    assert s["calls"] == 40
    # a filter may certify a zero only when its error bound is zero, so most of these need
    # the exact stage (measured: 40 of 40 for every predicate with this seed)
    assert s["exact"] >= 20


@pytest.mark.parametrize("pred", G.PREDICATES)
def test_random_inputs_mostly_stay_in_the_filter(pred: str) -> None:
    fam = G.family(pred, "random" if pred != "encroaches_segment" else "random3d")
    src = G.RandomSource(random.Random(10))
    cases = [fam.generate(src) for _ in range(200)]
    P.reset_stats()
    for c in cases:
        lib(pred, c)
    s = P.stats()[pred]
    assert s["calls"] == 200
    assert s["exact"] <= 10  # measured 0 on this seed; at most 5% allowed


@pytest.mark.parametrize(
    "pred,name",
    [
        ("insphere", "near_cospherical_face_points"),
        ("encroaches_triangle", "near_cocircular_face_points"),
    ],
)
def test_nearly_degenerate_face_points_are_decided_by_the_double_double_filter(
    pred: str, name: str
) -> None:
    # face points of a slanted facet that would be cocircular on an axis-aligned one: beyond the
    # double filter, within the double-double one (DdF), so BigFloat is rarely needed
    fam = G.family(pred, name)
    src = G.RandomSource(random.Random(11))
    cases = [fam.generate(src) for _ in range(100)]
    P.reset_stats()
    for c in cases:
        assert lib(pred, c) == oracle(pred, c), c
    s = P.stats()[pred]
    assert s["calls"] == 100
    assert s["dd"] >= 80  # measured on this seed: see the test's output on failure
    assert s["exact"] <= 10


# --------------------------------------------------------------------------- selfcert


def _oracle_lib(broken: str | None = None) -> SimpleNamespace:
    """A stand-in for incremesh.predicates built from the oracle; ``broken`` names one
    predicate that answers +1 where the oracle answers 0 (a filter that never says zero)."""
    counts: dict[str, dict[str, int]] = {p: {"calls": 0, "exact": 0} for p in G.PREDICATES}

    def wrap(name: str):  # type: ignore[no-untyped-def]
        def fn(*args: Any) -> int:
            counts[name]["calls"] += 1
            s = getattr(E, name)(*args)
            if s == 0:
                counts[name]["exact"] += 1
                if name == broken:
                    return 1
            return s

        return fn

    ns = SimpleNamespace(**{p: wrap(p) for p in G.PREDICATES})
    ns.stats = lambda: {p: dict(v) for p, v in counts.items()}
    ns.reset_stats = lambda: [v.update(calls=0, exact=0) for v in counts.values()]
    return ns


def test_selfcert_passes_a_correct_library() -> None:
    for pred in G.PREDICATES:
        r = selfcert.certify_predicate(pred, 60, 0, _oracle_lib(), convert=tuple)
        assert r.cases == r.agree == 60 and not r.disagreements
        assert r.calls == 60 and r.exact == r.degenerate > 0


def test_selfcert_fails_a_broken_predicate() -> None:
    r = selfcert.certify_predicate("insphere", 60, 0, _oracle_lib("insphere"), convert=tuple)
    assert r.agree < r.cases
    assert r.disagreements and r.disagreements[0].library == 1 and r.disagreements[0].oracle == 0
    res = selfcert.SelfcertResult(0, 60, [r], 0.0)
    assert not res.ok and "FAILED" in selfcert.format_table(res)
    assert res.to_json()["ok"] is False


def test_selfcert_fails_when_stats_miscount() -> None:
    lib_ = _oracle_lib()
    real_stats = lib_.stats
    lib_.stats = lambda: {
        p: {"calls": v["calls"] + (p == "orient3d"), "exact": v["exact"]}
        for p, v in real_stats().items()
    }
    r = selfcert.certify_predicate("orient3d", 40, 0, lib_, convert=tuple)
    assert r.agree == r.cases and r.stats_problems
    assert not selfcert.SelfcertResult(0, 40, [r], 0.0).ok


def test_selfcert_cli_exit_codes(monkeypatch: Any, capsys: Any) -> None:
    from harness.cli import main

    broken = selfcert.certify_predicate("incircle", 30, 0, _oracle_lib("incircle"), convert=tuple)
    monkeypatch.setattr(
        selfcert,
        "run_selfcert",
        lambda cases, seed: selfcert.SelfcertResult(seed, cases, [broken], 0.0),
    )
    assert main(["selfcert", "--cases", "30"]) == 1
    assert "DISAGREEMENT incircle" in capsys.readouterr().out
    assert main(["selfcert", "--cases", "0"]) == 2


def test_selfcert_cli_on_the_real_library(tmp_path: Any, capsys: Any) -> None:
    from harness.cli import main

    out = tmp_path / "selfcert.json"
    rc = main(["selfcert", "--cases", "40", "--seed", "5", "--json", str(out)])
    text = capsys.readouterr().out
    assert rc == 0, text
    assert "OK" in text and all(p in text for p in G.PREDICATES)
    import json

    data = json.loads(out.read_text())
    assert data["ok"] is True and data["schema"] == selfcert.SCHEMA
    assert [p["predicate"] for p in data["predicates"]] == list(G.PREDICATES)
    assert all(p["cases"] == 40 == p["calls"] for p in data["predicates"])
