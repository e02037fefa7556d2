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
            # takes any arguments (no option prefix), so that the reason is what gets printed
            p = sub.add_parser(
                name, help=f"(unavailable: {exc})", prefix_chars="\0", add_help=False
            )
            p.add_argument("args", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
            p.set_defaults(func=lambda ns, _e=exc: _unavailable(ns, _e))
            continue
        mod.add_parser(sub)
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
