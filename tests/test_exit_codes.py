"""The exit statuses of every ``harness`` command: one table (:data:`harness.cli.EXIT_CODES`),
the same in the README and at the end of each command's ``--help``, and each documented status
of each command produced here by a real call that earns it."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from _summaries import record, summary
from test_check_cmd import CROSS_POLY, SQ_GOOD, SQUARE_POLY, _write

from harness import selfcert
from harness.cli import EXIT_CODES, SUBCOMMANDS, build_parser, exit_code_table, main

ROOT = Path(__file__).resolve().parent.parent


def test_every_command_has_documented_exit_statuses():
    assert set(EXIT_CODES) == set(SUBCOMMANDS)
    for command, rows in EXIT_CODES.items():
        codes = [c for c, _ in rows]
        assert codes[:3] == [0, 1, 2] and codes == sorted(set(codes)), command


def test_the_readme_holds_the_table():
    readme = (ROOT / "README.md").read_text()
    assert exit_code_table() in readme


def _help(command: str) -> str:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return sub.choices[command].format_help()


@pytest.mark.parametrize("command", list(SUBCOMMANDS))
def test_each_help_ends_with_its_exit_statuses(command):
    text = " ".join(_help(command).split())  # as printed, without the line breaks
    assert "exit status:" in text
    for code, meaning in EXIT_CODES[command]:
        assert f"{code} {meaning}" in text, (command, code)


# --- each status of each command, earned -----------------------------------------------


def _square(tmp_path: Path) -> str:
    p = tmp_path / "sq.poly"
    p.write_text(SQUARE_POLY)
    return str(p)


def _corpus(tmp_path: Path, expected: str) -> str:
    """A corpus of one real input (the unit square) with the given expected outcome."""
    c = tmp_path / "corpus"
    c.mkdir(exist_ok=True)
    shutil.copy(ROOT / "corpus" / "families" / "fam2d_square.poly", c / "sq.poly")
    (c / "MANIFEST.tsv").write_text("file\tdim\toptions\texpected\treason\n"
                                    f"sq.poly\t2\t-pq20.7\t{expected}\ttest\n")  # fmt: skip
    return str(c)


def _run(tmp_path: Path, *args: str) -> list[str]:
    return ["run", "--workers", "0", "--no-embedded", "--out", str(tmp_path / "rep"), *args]


def _summaries(tmp_path: Path, regress: bool) -> list[str]:
    old = summary([record("c", "incremesh", vertices=100)])
    new = summary([record("c", "incremesh", vertices=200 if regress else 100)])
    paths = []
    for name, doc in (("old.json", old), ("new.json", new)):
        (tmp_path / name).write_text(json.dumps(doc))
        paths.append(str(tmp_path / name))
    return paths


def _broken_selfcert(monkeypatch):
    bad = selfcert.PredicateResult("orient2d", cases=10, agree=9)
    monkeypatch.setattr(selfcert, "run_selfcert",
                        lambda cases, seed: selfcert.SelfcertResult(seed, cases, [bad], 0.0))  # fmt: skip


_CERT = ("--engines", "incremesh3d", "--inputs", "cube", "--ks", "1", "--rho3", "3", "--rho2", "2",
         "--workers", "1")

CALLS = {
    ("run", 0): lambda t, m: _run(t, "--corpus", _corpus(t, "mesh"), "--engines", "incremesh"),
    # the manifest says the square must be refused; ours meshes it: not as expected
    ("run", 1): lambda t, m: _run(t, "--corpus", _corpus(t, "error:DuplicateVertexError"),
                                  "--engines", "incremesh"),
    ("run", 2): lambda t, m: _run(t, "--engines", "no-such-engine"),
    ("diff", 0): lambda t, m: ["diff", *_summaries(t, regress=False)],
    ("diff", 1): lambda t, m: ["diff", *_summaries(t, regress=True)],
    ("diff", 2): lambda t, m: ["diff", str(t / "none.json"), str(t / "none.json")],
    ("check", 0): lambda t, m: ["check", "--input", _square(t), "--mesh", _write(t, SQ_GOOD)],
    ("check", 1): lambda t, m: ["check", "--input", _square(t), "--mesh",
                                _write(t, SQ_GOOD[[0, 1, 2]])],
    ("check", 2): lambda t, m: ["check", "--input", _square(t), "--mesh", str(t / "none.vtu")],
    ("check", 3): lambda t, m: ["check", "--input", str(_write_text(t / "x.poly", CROSS_POLY)),
                                "--mesh", _write(t, SQ_GOOD)],
    ("selfcert", 0): lambda t, m: ["selfcert", "--cases", "20"],
    ("selfcert", 1): lambda t, m: (_broken_selfcert(m), ["selfcert", "--cases", "10"])[1],
    ("selfcert", 2): lambda t, m: ["selfcert", "--cases", "0"],
    ("fuzz", 0): lambda t, m: ["fuzz", "--list"],
    ("fuzz", 1): lambda t, m: ["fuzz", "--target", "probe-raise", "--examples", "5",
                               "--no-shrink", "--out", str(t / "findings")],
    ("fuzz", 2): lambda t, m: ["fuzz", "--target", "no-such-target"],
    # the cube meets Theorem 5.2's hypotheses (rho3 = 3 > 2 sqrt 2, rho2 = 2 > sqrt 2): a bound
    # of 0.1 on lfs/lfs_0, which is at least about 1 there, is broken -> a finding
    ("certify", 0): lambda t, m: ["certify", *_CERT, "--out", str(t / "cert")],
    ("certify", 1): lambda t, m: ["certify", *_CERT, "--bound", "0.1", "--out", str(t / "cert")],
    ("certify", 2): lambda t, m: ["certify", "--engines", "no-such-engine"],
}  # fmt: skip


def _write_text(p: Path, text: str) -> Path:
    p.write_text(text)
    return p


def test_every_documented_status_has_a_call_here():
    documented = {(c, code) for c, rows in EXIT_CODES.items() for code, _ in rows}
    assert documented == set(CALLS)


@pytest.mark.parametrize("command,code", sorted(CALLS), ids=lambda x: str(x))
def test_each_status_is_earned(command, code, tmp_path, monkeypatch, capsys):
    args = CALLS[(command, code)](tmp_path, monkeypatch)
    rc = main(args)
    out = capsys.readouterr()
    assert rc == code, out.out[-3000:] + out.err[-3000:]
    if code == 2:
        assert out.err.strip(), "an exit status 2 always says why on stderr"
