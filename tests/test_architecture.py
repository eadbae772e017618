"""The package's architecture (docs/architecture.md): an acyclic, layered import graph built
from the source (function-level imports included), module sizes, the deprecated import paths,
and the numpydoc ``Parameters`` sections against the signatures."""
from __future__ import annotations

import ast
import importlib
import inspect
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

import psarc

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "psarc"

#: The layers of docs/architecture.md, lowest first: a module may import its own layer and the
#: ones below, never one above.
LAYERS = (
    ("foundations", ("psarc._version", "psarc.params", "psarc.material", "psarc.geometry",
                     "psarc.annular", "psarc.annular_arcs",
                     "psarc.similarity", "psarc.reduction",
                     "psarc.solvers", "psarc.solvers.chebyshev", "psarc.solvers.dop853",
                     "psarc.solvers.march", "psarc.solvers.piecewise",
                     "psarc.solvers.newton",
                     "psarc.classical*", "psarc._deprecated")),
    ("model", ("psarc.grid", "psarc.scene", "psarc.solvers.spectral", "psarc.solvers.tracing",
               "psarc.solvers.lineflow", "psarc.solvers.pencilflow",
               "psarc.solvers.characteristics", "psarc.solvers.projected", "psarc.azimuthal",
               "psarc.result", "psarc.vessel", "psarc.loads", "psarc.rathole",
               "psarc.admissibility")),
    ("cases and dispatch", ("psarc.cases*", "psarc.solve")),
    ("applications", ("psarc.compare", "psarc.spreadsheets*", "psarc.output*",
                      "psarc.legacy*", "psarc.sweep")),
    ("interface", ("psarc.inputs", "psarc.cli", "psarc.__main__", "psarc")),
    ("deprecated paths", ("psarc.march", "psarc.accurate", "psarc.characteristics",
                          "psarc.export", "psarc.xlsx_diff", "psarc.recalc", "psarc.io",
                          "psarc.plotting", "psarc.insert_loads")),
)

#: The deprecated module paths (docs/architecture.md, "Old import paths") and one name each.
OLD_PATHS = {"psarc.march": "explicit_march", "psarc.accurate": "chebyshev_half_nodes",
             "psarc.characteristics": "solve_characteristics", "psarc.export": "to_workbook",
             "psarc.xlsx_diff": "compare_workbooks", "psarc.recalc": "recalculate",
             "psarc.io": "atomic_write_text", "psarc.plotting": "wall_stress_figure",
             "psarc.insert_loads": "compare_with_projected_area"}

#: Modules allowed above the size limit: the classical methods and the line-for-line ports.
SIZE_EXEMPT = ("classical", "legacy")
MAX_LINES = 700


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def _resolve(importer: str, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    is_pkg = MODULES[importer].name == "__init__.py"
    base = importer.split(".")
    base = base if is_pkg else base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def import_graph() -> dict[str, set[str]]:
    """Module -> the psarc modules it imports explicitly (at any depth of the file)."""
    graph = {}
    for name, path in MODULES.items():
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(name, node)
                targets = []
                for a in node.names:
                    sub = f"{base}.{a.name}"
                    targets.append(sub if sub in MODULES else base)
            else:
                continue
            edges.update(t for t in targets if t in MODULES and t != name)
        graph[name] = edges
    return graph


def find_cycle(graph):
    """One import cycle as a list of modules, or None."""
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def layer_of(module: str) -> int:
    for k, (_, patterns) in enumerate(LAYERS):
        for pat in patterns:
            if module == pat or (pat.endswith("*") and (module == pat[:-1]
                                                       or module.startswith(pat[:-1] + "."))):
                return k
    raise AssertionError(f"{module} is in no layer of docs/architecture.md")


def test_the_graph_builder_sees_function_level_and_relative_imports():
    graph = import_graph()
    assert "psarc.solvers.march" in graph["psarc.scene"] or "psarc.grid" in graph["psarc.scene"]
    assert "psarc.spreadsheets.diff" in graph["psarc.cli"]          # imported inside a function
    assert "psarc.legacy" in graph["psarc.cli"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]


def test_import_graph_has_no_cycle():
    assert find_cycle(import_graph()) is None


def test_every_module_imports_only_its_layer_and_below():
    wrong = [f"{a} ({LAYERS[layer_of(a)][0]}) imports {b} ({LAYERS[layer_of(b)][0]})"
             for a, targets in import_graph().items() for b in targets
             if layer_of(b) > layer_of(a)]
    assert not wrong, "\n".join(wrong)


def test_no_module_outside_classical_and_legacy_is_over_700_lines():
    long = {name: n for name, path in MODULES.items()
            if not any(part in SIZE_EXEMPT for part in path.relative_to(PKG).parts)
            and (n := len(path.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long


@pytest.mark.parametrize("old, name", OLD_PATHS.items())
def test_old_import_paths_warn_and_resolve(old, name):
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=f"{re.escape(old)} is deprecated"):
        mod = importlib.import_module(old)
    assert callable(getattr(mod, name))
    with pytest.raises(AttributeError, match="no attribute"):
        mod.no_such_name  # noqa: B018


def test_package_attributes_load_their_module():
    assert psarc.loads.insert_forces is importlib.import_module("psarc.loads").insert_forces
    assert psarc.spreadsheets.to_workbook.__module__ == "psarc.spreadsheets.workbooks"
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        psarc.nonsense  # noqa: B018


@pytest.mark.slow  # subprocess: a fresh interpreter, so nothing is imported yet
def test_readme_paths_work_after_a_plain_import():
    code = ("import warnings; warnings.simplefilter('ignore'); import psarc; "
            "print(psarc.insert_loads.compare_with_projected_area.__name__, "
            "psarc.export.to_workbook.__name__, psarc.loads.surface_loads.__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, check=True, timeout=120).stdout.split()
    assert out == ["compare_with_projected_area", "to_workbook", "surface_loads"]


# ---- numpydoc Parameters against the signatures -----------------------------------------------
_SECTION = re.compile(r"^\s*Parameters\s*\n\s*-{3,}\s*\n(?P<body>.*?)(?:\n\s*\n\s*[A-Z][A-Za-z ]+\n"
                      r"\s*-{3,}|\Z)", re.S | re.M)


def documented_parameters(doc: str) -> list[str] | None:
    """The names of a numpydoc Parameters section (``a, b : float`` gives two), or None."""
    match = _SECTION.search(doc or "")
    if match is None:
        return None
    indent = None
    names = []
    for line in match.group("body").splitlines():
        if not line.strip():
            continue
        width = len(line) - len(line.lstrip())
        indent = width if indent is None else indent
        if width == indent:
            head = line.split(" : ")[0].strip()
            names += [n.strip().lstrip("*") for n in head.split(",")]
    return names


def public_functions():
    """Every public function and method of the non-legacy modules (not the deprecated paths)."""
    skip = {name for _, patterns in LAYERS[-1:] for name in patterns} | {"psarc.__main__"}
    for name in sorted(MODULES):
        if name in skip or name.startswith("psarc.legacy"):
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            module = importlib.import_module(name)
        for attr, obj in vars(module).items():
            if attr.startswith("_") or getattr(obj, "__module__", None) != name:
                continue
            if inspect.isfunction(obj):
                yield f"{name}.{attr}", obj
            elif inspect.isclass(obj):
                for meth, fn in vars(obj).items():
                    if inspect.isfunction(fn) and not meth.startswith("_"):
                        yield f"{name}.{attr}.{meth}", fn


def test_documented_parameters_match_the_signatures():
    wrong = []
    for qualname, fn in public_functions():
        documented = documented_parameters(inspect.getdoc(fn))
        if documented is None:
            continue
        actual = [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]
        if documented != actual:
            wrong.append(f"{qualname}: documents {documented}, signature {actual}")
    assert not wrong, "\n".join(wrong)


def test_the_docstring_parser():
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Two. [m]
    **params
        The rest.

    Returns
    -------
    float
    """
    assert documented_parameters(inspect.cleandoc(doc)) == ["a", "b", "params"]
    assert documented_parameters("No sections.") is None


#: Modules whose every public function with arguments documents them (numpydoc Parameters, with
#: units); the rest of the core follows (docs/architecture.md).
FULLY_DOCUMENTED = ("psarc.solvers.march", "psarc.solvers.spectral", "psarc.solvers.chebyshev",
                    "psarc.solvers.dop853",
                    "psarc.scene", "psarc.grid", "psarc.solve", "psarc.vessel", "psarc.loads",
                    "psarc.result", "psarc.material", "psarc.params", "psarc.reduction",
                    "psarc.similarity", "psarc.compare", "psarc.azimuthal", "psarc.geometry",
                    "psarc.solvers.projected", "psarc.annular", "psarc.annular_arcs",
                    "psarc.rathole", "psarc.solvers.characteristics", "psarc.solvers.tracing",
                    "psarc.solvers.lineflow", "psarc.solvers.pencilflow",
                    "psarc.solvers.piecewise", "psarc.sweep")


def _overrides_builtin(qualname, fn):
    """Whether a method overrides one of a builtin base (``dict.get``): documented there."""
    owner = getattr(importlib.import_module(fn.__module__),
                    qualname[len(fn.__module__) + 1:].split(".")[0], None)
    name = qualname.rsplit(".", 1)[1]
    return inspect.isclass(owner) and any(
        base.__module__ == "builtins" and name in vars(base) for base in owner.__mro__[1:])


def test_the_core_functions_document_their_parameters():
    # a method's module is its function's (cutting the qualified name would give its class)
    missing = [qualname for qualname, fn in public_functions()
               if fn.__module__ in FULLY_DOCUMENTED and not _overrides_builtin(qualname, fn)
               and [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]
               and documented_parameters(inspect.getdoc(fn)) is None]
    assert not missing
