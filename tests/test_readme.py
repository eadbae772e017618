"""The README works as written: its Python snippets run after a plain ``import psarc``, and
``.ci/run`` calls exactly its install and test commands."""
from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def quick_start_commands() -> list[str]:
    section = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return [line.strip() for line in section.splitlines() if line.startswith("    ")]


def test_quick_start_is_two_commands_in_a_virtual_environment():
    install_and_example, tests = quick_start_commands()
    steps = install_and_example.split(" && ")
    assert steps[0] == "python3 -m venv .venv"                 # no `python`, no root
    assert steps[1] == '.venv/bin/python -m pip install -e ".[test]"'
    assert shlex.split(steps[2])[:2] == [".venv/bin/psarc", "example"]
    assert tests == '.venv/bin/python -m pytest -m "slow or not slow"'
    assert "sudo" not in install_and_example + tests


def test_ci_runs_exactly_the_readme_commands():
    install_and_example, tests = quick_start_commands()
    install = " && ".join(install_and_example.split(" && ")[:2])
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()
          if line.strip() and not line.lstrip().startswith("#")]
    assert install in ci and tests in ci
    assert ci.index(install) < ci.index(tests) == len(ci) - 1
    # apt-get only when soffice is missing and we are root
    text = (ROOT / ".ci" / "run").read_text()
    guard = text.index('if [ "$(id -u)" -eq 0 ]')
    assert text.index("command -v soffice") < guard < text.index("apt-get install")


def snippets() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README, flags=re.S)


def run_snippets() -> dict:
    """Run the README's Python snippets (but the design study) in one namespace."""
    code = [c for c in snippets() if "psarc.sweep(" not in c]
    assert len(code) >= 2 and all(c.lstrip().startswith("import psarc") for c in code)
    namespace: dict = {}
    for c in code:
        exec(compile(c, "README.md", "exec"), namespace)   # noqa: S102
    assert namespace["acc"].meta["error_estimate"] < 1e-6
    assert namespace["ins"].tables["insert"].shape[0] > 0
    return namespace


def test_readme_python_snippets_run_to_the_workbook_call(tmp_path, monkeypatch):
    """The snippets as written, the workbook of the default wedge2d grid (about 230,000 cells,
    seconds to write) taken as its call: the result it is given and the path."""
    import psarc

    monkeypatch.chdir(tmp_path)
    calls = []
    monkeypatch.setattr(psarc.spreadsheets, "to_workbook", lambda *a, **k: calls.append((a, k)))
    namespace = run_snippets()
    assert calls == [((namespace["res"], "wedge2d_result.xlsx"), {})]


@pytest.mark.slow  # writes the workbook of the default wedge2d grid
def test_readme_python_snippets_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run_snippets()
    assert (tmp_path / "wedge2d_result.xlsx").stat().st_size > 0


@pytest.mark.slow  # the design study of the README (15 accurate cone3d designs, 2 processes)
def test_readme_design_study_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (study,) = [c for c in snippets() if "psarc.sweep(" in c]
    namespace: dict = {}
    exec(compile("import psarc\n" + study, "README.md", "exec"), namespace)   # noqa: S102
    assert len(namespace["study"]) == 15


@pytest.mark.slow  # subprocess: a fresh interpreter, so nothing is imported yet
def test_old_paths_of_the_readme_after_a_plain_import(tmp_path):
    import subprocess
    import sys

    code = ("import warnings; warnings.simplefilter('ignore'); import psarc; "
            "print(callable(psarc.export.to_workbook), hasattr(psarc.insert_loads, "
            "'surface_loads') or hasattr(psarc.insert_loads, 'compare_with_projected_area'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert out.returncode == 0 and out.stdout.split() == ["True", "True"], out.stderr
