"""The ``harness`` command line.

Each subcommand lives in its own module, which exposes ``add_parser(subparsers)``; the
parser it adds sets ``func`` to a callable taking the parsed namespace and returning the
process exit code. Modules are imported lazily by name so that a missing optional
dependency of one subcommand never breaks the others.
"""

from __future__ import annotations

import argparse
import importlib
import sys

# subcommand name -> module implementing it
SUBCOMMANDS: dict[str, str] = {
    "selfcert": "harness.selfcert",
    "check": "harness.check_cmd",
    "run": "harness.runner",
    "fuzz": "harness.fuzz",
    "certify": "harness.certify",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="harness", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for name, modname in SUBCOMMANDS.items():
        try:
            mod = importlib.import_module(modname)
        except ImportError as exc:  # subcommand not built yet, or optional dependency missing
            p = sub.add_parser(name, help=f"(unavailable: {exc})")
            p.set_defaults(func=lambda ns, _e=exc: _unavailable(ns, _e))
            continue
        mod.add_parser(sub)
    return parser


def _unavailable(ns: argparse.Namespace, exc: Exception) -> int:
    print(f"harness {ns.command}: unavailable: {exc}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    ns = parser.parse_args(argv)
    return int(ns.func(ns) or 0)


if __name__ == "__main__":
    sys.exit(main())
