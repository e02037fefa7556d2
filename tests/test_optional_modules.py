"""No harness command ends in a traceback for a missing optional module.

Each command is run in a child Python in which one optional module cannot be imported
(``sys.modules[name] = None``); it must end with a one-line message naming the install command,
never a traceback. And the README's quick-start install (``pip install ".[harness,compare]"``)
must bring what ``harness selfcert`` and ``harness fuzz`` need.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

ROOT = Path(__file__).resolve().parent.parent
SQUARE_POLY = "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n"


def _harness_without(module: str, args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    code = (
        f"import sys; sys.modules[{module!r}] = None\n"
        "from harness.cli import main\n"
        f"sys.exit(main({args!r}))\n"
    )
    return subprocess.run(
        [sys.executable, "-c", code],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


@pytest.mark.parametrize(
    "module,args",
    [
        ("hypothesis", ["selfcert"]),
        ("hypothesis", ["fuzz", "--examples", "2", "--out", "findings"]),
        ("meshio", ["check", "--input", "sq.poly", "--mesh", "sq.vtu"]),
        ("numpy", ["check", "--input", "sq.poly", "--mesh", "sq.vtu"]),
    ],
    ids=["selfcert-hypothesis", "fuzz-hypothesis", "check-meshio", "check-numpy"],
)
def test_missing_module_is_one_line_with_the_install_command(
    module: str, args: list[str], tmp_path: Path
) -> None:
    (tmp_path / "sq.poly").write_text(SQUARE_POLY)
    (tmp_path / "sq.vtu").write_text("")
    p = _harness_without(module, args, tmp_path)
    assert p.returncode == 2, p.stdout + p.stderr
    assert "Traceback" not in p.stderr, p.stderr
    assert module in p.stderr
    if module != "numpy":  # numpy is a dependency, not an extra: the message still names it
        assert 'pip install "incremesh[harness]"' in p.stderr, p.stderr


def test_run_without_matplotlib_writes_the_summary_and_says_why_no_html(tmp_path: Path) -> None:
    args = ["run", "--quick", "--workers", "0", "--engines", "incremesh", "--cases", "square",
            "--out", "out"]  # fmt: skip
    p = _harness_without("matplotlib", args, tmp_path)
    assert "Traceback" not in p.stderr, p.stderr
    assert p.returncode == 0, p.stdout + p.stderr
    assert (tmp_path / "out" / "summary.json").is_file()
    assert not (tmp_path / "out" / "index.html").exists()
    assert (
        "no index.html (the module 'matplotlib' is not installed; install it with: pip install \"incremesh[harness]\")"
        in p.stdout
    )


def test_quick_start_extras_bring_what_selfcert_and_fuzz_need() -> None:
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]
    readme = (ROOT / "README.md").read_text()
    m = re.search(r'pip install "\.\[([a-z,]+)\]"', readme)
    assert m, "the README's quick start install line"
    installed = {
        re.split(r"[<>=\[ ]", req)[0].lower() for e in m.group(1).split(",") for req in extras[e]
    }
    for module in ("hypothesis", "numpy", "meshio", "matplotlib", "dask", "scipy"):
        assert module in installed | {"numpy"}, module  # numpy: a core dependency
    from harness.cli import OPTIONAL_MODULES

    for module, extra in OPTIONAL_MODULES.items():  # every hint names an existing extra
        assert extra in extras, (module, extra)
