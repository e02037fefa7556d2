"""The ``harness`` command line.

Each subcommand lives in its own module, which exposes ``add_parser(subparsers)``; the
parser it adds sets ``func`` to a callable taking the parsed namespace and returning the
process exit code. Modules are imported lazily by name so that a missing optional
dependency of one subcommand never breaks the others.

Owns the table of exit statuses of every subcommand (:data:`EXIT_CODES`): it is printed at the
end of each subcommand's ``--help`` and, as :func:`exit_code_table`, is the table in the
README (a test keeps the two identical).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import textwrap

# subcommand name -> module implementing it
SUBCOMMANDS: dict[str, str] = {
    "selfcert": "harness.selfcert",
    "check": "harness.check_cmd",
    "run": "harness.runner",
    "diff": "harness.diff_cmd",
    "fuzz": "harness.fuzz",
    "certify": "harness.certify",
}

_USAGE = "bad arguments, or a module it needs is not installed (one line names the install)"

# subcommand -> ((exit status, meaning), ...): the one table of exit statuses.
EXIT_CODES: dict[str, tuple[tuple[int, str], ...]] = {
    "run": (
        (
            0,
            (
                "every record of our engines passed, or is as its case expects (third-party "
                "engines' findings are reported, not fatal); with --baseline, no regression of ours"
            ),
        ),
        (
            1,
            (
                "a record of ours failed a promised check, is incomplete (stopped on its budget) "
                "where its case does not expect that, or is not as its case expects; the run was "
                "interrupted; the summary did not validate; with --baseline, a regression of ours "
                "(those of third-party engines are listed, not fatal)"
            ),
        ),
        (
            2,
            (
                f"{_USAGE}; an unknown engine; --baseline or --rerender found no valid summary; "
                "--scheduler unreachable or without a worker"
            ),
        ),
    ),
    "diff": (
        (0, "no regression (improvements may be listed)"),
        (1, "at least one regression (of any engine compared: --engines restricts them)"),
        (2, f"{_USAGE}; a summary could not be read or is not valid"),
    ),
    "check": (
        (0, "every applicable check passed"),
        (1, "a check failed"),
        (
            2,
            (
                f"{_USAGE}; a file could not be read, the checks are unavailable, a check raised, "
                "or no check applies"
            ),
        ),
        (3, "the input is invalid (the validator's named error is printed)"),
    ),
    "selfcert": (
        (0, "the library agrees with the exact oracle on every case"),
        (1, "a disagreement with the oracle, or a predicate raised"),
        (2, f"{_USAGE}; incremesh.predicates cannot be imported"),
    ),
    "fuzz": (
        (0, "no finding (or --list)"),
        (1, "at least one finding, written to --out with its shrunk input"),
        (2, f"{_USAGE}; an unknown target"),
    ),
    "certify": (
        (0, "certification written, no finding, and it validates against its schema"),
        (1, "at least one finding (a bound broken inside the hypotheses), or a schema problem"),
        (2, (f"{_USAGE}; an unknown engine or family, no input selected, or --rerender or "
             "--merge found no readable (--merge: valid) certification.json")),
    ),
}


def exit_code_epilog(command: str) -> str:
    """The ``exit status`` block at the end of ``harness COMMAND --help``."""
    lines = ["exit status:"]
    for code, meaning in EXIT_CODES[command]:
        lines += textwrap.wrap(
            meaning, width=76, initial_indent=f"  {code}  ", subsequent_indent="     ",
            break_on_hyphens=False,
        )  # fmt: skip
    return "\n".join(lines)


def exit_code_table() -> str:
    """The README's table of exit statuses (Markdown), one row per command and status."""
    rows = ["| command | exit | meaning |", "|---|---|---|"]
    for command in SUBCOMMANDS:
        for i, (code, meaning) in enumerate(EXIT_CODES.get(command, ())):
            rows.append(f"| {f'`harness {command}`' if i == 0 else ''} | {code} | {meaning} |")
    return "\n".join(rows)


class _HelpFormatter(argparse.HelpFormatter):
    """Fills paragraphs as usual, but keeps text that has its own line breaks (the epilog)."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if "\n" in text:
            return "".join(indent + line for line in text.splitlines(keepends=True))
        return super()._fill_text(text, width, indent)


def _document_exit_codes(parser: argparse.ArgumentParser, command: str) -> None:
    if command in EXIT_CODES:
        parser.epilog = exit_code_epilog(command)
        parser.formatter_class = _HelpFormatter


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="harness",
        description=__doc__.splitlines()[0],
        epilog="exit status: see harness COMMAND --help (0 success, 1 a finding, 2 could not "
        "judge: bad arguments, unreadable files, missing modules; harness check: 3 invalid "
        "input)",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for name, modname in SUBCOMMANDS.items():
        try:
            mod = importlib.import_module(modname)
        except ImportError as exc:  # subcommand not built yet, or optional dependency missing
            # takes any arguments (no option prefix), so that the reason is what gets printed
            p = sub.add_parser(
                name, help=f"(unavailable: {exc})", prefix_chars="\0", add_help=False
            )
            p.add_argument("args", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
            p.set_defaults(func=lambda ns, _e=exc: _unavailable(ns, _e))
            continue
        mod.add_parser(sub)
        _document_exit_codes(sub.choices[name], name)
    return parser


# Optional modules and the extra of pyproject.toml that installs each.
OPTIONAL_MODULES: dict[str, str] = {
    "hypothesis": "harness",
    "meshio": "harness",
    "matplotlib": "harness",
    "dask": "harness",
    "distributed": "harness",
    "scipy": "harness",
    "tetgen": "compare",
    "meshpy": "compare",
    "triangle": "compare",
    "CGAL": "compare",
    "pymeshlab": "compare",
}


def install_hint(exc: BaseException) -> str:
    """``'; install it with: pip install "incremesh[EXTRA]"'`` for a missing optional module."""
    name = (getattr(exc, "name", None) or "").split(".")[0]
    extra = OPTIONAL_MODULES.get(name)
    return f'; install it with: pip install "incremesh[{extra}]"' if extra else ""


def _unavailable(ns: argparse.Namespace, exc: Exception) -> int:
    print(f"harness {ns.command}: unavailable: {exc}{install_hint(exc)}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    ns = parser.parse_args(argv)
    try:
        return int(ns.func(ns) or 0)
    except ModuleNotFoundError as exc:  # an optional module a subcommand imports lazily
        name = exc.name or str(exc)
        print(f"harness {ns.command}: needs the module {name!r}, which is not installed"
              f"{install_hint(exc)}", file=sys.stderr)  # fmt: skip
        return 2


if __name__ == "__main__":
    sys.exit(main())
