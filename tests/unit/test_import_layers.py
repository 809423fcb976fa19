"""The package's import structure: no import cycle among modules, no import from a lower layer
into a higher one, numerics free of pump physics, no CLI flag in a core module's errors, and a
core (numerics .. physics) that imports no config and names no pump-file key in its errors.

Every module's syntax tree is read (no import is executed): module-level and function-level
imports count alike, since a function-level import is still a dependency; only imports under
``if TYPE_CHECKING:`` are left out (they never run). Importing ``a.b.c`` also runs the
``__init__`` of ``a`` and ``a.b``, so those count as imported too.

The layers, lowest first, are documented in docs/architecture.md and the README's "Layout"
section; keep the three in step.
"""

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "gearpump"

#: lowest first; a module may import modules of its own layer or of a lower one
LAYERS = (
    ("foundation", ("_version", "errors", "budget", "atomic_files", "jit_cache", "parallel",
                    "batch")),
    ("numerics", ("numerics", "signals")),
    ("config", ("config", "campaign")),
    ("geometry", ("geometry",)),
    ("kinematics", ("kinematics",)),
    ("physics", ("fluid", "bearings", "loads", "dynamics", "lp", "detection")),
    ("plotting", ("plotting",)),
    ("results", ("results",)),
    ("studies", ("studies", "report")),
    ("facade", ("", "api", "api_study", "api_report")),  # __init__.py, api*.py: the API
    ("cli", ("cli", "explorer")),
)

#: known upward imports: each one a debt for the next round, with its reason. Keep it short.
ALLOWED_UPWARD = {
    # kinematics returns a result object instead of data (issue 10 item 3, facade round)
    ("gearpump.kinematics.analysis", "gearpump.results.kinematics"),
    ("gearpump.kinematics.analysis", "gearpump.results"),
    # save_figure writes through results.io.write_atomic; next: use gearpump.atomic_files
    ("gearpump.plotting", "gearpump.results.io"),
    ("gearpump.plotting", "gearpump.results"),
}

#: core modules that raise with a CLI flag in the text: debts, with their reason
ALLOWED_FLAGS: set[tuple[str, str]] = set()

#: core modules that raise with a pump-file key in the text: debts, with their reason
ALLOWED_KEYS: set[tuple[str, str]] = set()

#: layers whose modules are the edge (they may name CLI flags)
EDGE = ("config", "facade", "cli")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
TREES = {name: ast.parse(path.read_text(encoding="utf-8"), str(path))
         for name, path in MODULES.items()}


def _runtime_nodes(tree: ast.AST):
    """Every node, less the bodies of ``if TYPE_CHECKING:`` blocks."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                todo.extend(child.orelse)
                continue
            todo.append(child)


def _imports(name: str) -> set[str]:
    """The gearpump modules that module ``name`` imports (and the packages above them)."""
    found = set()
    for node in _runtime_nodes(TREES[name]):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{name}: relative import (write gearpump.x.y in full)"
            targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        for target in targets:
            if target == "gearpump":                # the facade itself, by name
                found.add(target)
            parts = target.split(".")
            # the root __init__ runs before any import of the package: not an edge
            for k in range(2, len(parts) + 1):
                prefix = ".".join(parts[:k])
                if prefix in MODULES and not name.startswith(prefix + ".") and prefix != name:
                    found.add(prefix)
    return found


GRAPH = {name: _imports(name) for name in MODULES}


def layer_of(name: str) -> int:
    sub = name.split(".")[1] if "." in name else ""
    for level, (_, packages) in enumerate(LAYERS):
        if sub in packages:
            return level
    raise AssertionError(f"{name} is in no layer: add its package to LAYERS, "
                         "docs/architecture.md and the README")


def test_every_module_has_a_layer():
    for name in MODULES:
        layer_of(name)


def find_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Tarjan's strongly connected components of more than one module."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return cycles


def test_no_import_cycle_among_modules():
    assert find_cycles(GRAPH) == []


def test_no_import_from_a_lower_layer_into_a_higher_one():
    upward = {(a, b) for a, deps in GRAPH.items() for b in deps if layer_of(b) > layer_of(a)}
    assert upward - ALLOWED_UPWARD == set(), "upward imports (see docs/architecture.md)"
    assert ALLOWED_UPWARD - upward == set(), "paid debts: remove them from ALLOWED_UPWARD"


def test_numerics_imports_no_pump_physics():
    """numerics/ is physics-free: only the foundation (and the allow-listed debts above)."""
    foundation = LAYERS[0][1]
    for name, deps in GRAPH.items():
        if name.startswith("gearpump.numerics"):
            for dep in deps - {b for a, b in ALLOWED_UPWARD if a == name}:
                assert dep.startswith("gearpump.numerics") or dep.split(".")[1] in foundation, \
                    f"{name} imports {dep}"


def _cli_flags() -> set[str]:
    flags = set()
    for name, tree in TREES.items():
        if name.startswith("gearpump.cli"):
            for node in ast.walk(tree):
                if isinstance(node, ast.Call) and getattr(node.func, "attr", "") == "add_argument":
                    flags.update(a.value for a in node.args if isinstance(a, ast.Constant)
                                 and isinstance(a.value, str) and a.value.startswith("--"))
    return flags


def _raised_texts(tree: ast.AST):
    """The string constants inside every ``raise`` statement (f-string parts included)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and node.exc is not None:
            for part in ast.walk(node.exc):
                if isinstance(part, ast.Constant) and isinstance(part.value, str):
                    yield part.value


def test_no_core_module_raises_with_a_cli_flag():
    flags = _cli_flags()
    assert {"--speeds", "--max-time", "--set", "--trap"} <= flags     # the scan finds them
    found = set()
    for name, tree in TREES.items():
        if LAYERS[layer_of(name)][0] in EDGE:
            continue
        for text in _raised_texts(tree):
            for flag in flags:
                if re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", text):
                    found.add((name, flag))
    assert found - ALLOWED_FLAGS == set()
    assert ALLOWED_FLAGS - found == set(), "paid debts: remove them from ALLOWED_FLAGS"


@pytest.mark.parametrize("cycle", [("a", "b"), ("a", "b", "c")])
def test_the_cycle_check_finds_a_planted_cycle(cycle):
    """The check itself: a cycle added to the real graph is reported, and only it."""
    names = [f"gearpump.fake_{c}" for c in cycle]
    graph = {**GRAPH, **{n: {names[(i + 1) % len(names)], "gearpump.errors"}
                         for i, n in enumerate(names)}}
    assert find_cycles(graph) == [sorted(names)]


def test_function_level_and_package_imports_are_seen():
    """The scan's own reach: lp.tables imports the pool helpers inside a function, and an
    import of gearpump.geometry.gear_pair also runs gearpump.geometry's __init__."""
    assert "gearpump.parallel" in GRAPH["gearpump.lp.tables"]
    assert "gearpump.geometry" in GRAPH["gearpump.lp.tables"]


#: how each layer shows in the README's "Layout" block (first mention)
README_TOKENS = {"foundation": "errors.py", "numerics": "numerics/", "config": "config/",
                 "geometry": "geometry/", "kinematics": "kinematics/", "physics": "fluid/",
                 "plotting": "plotting/", "results": "results/", "studies": "studies/",
                 "facade": "__init__.py", "cli": "cli/"}


def _readme_layout() -> str:
    text = (PACKAGE.parents[1] / "README.md").read_text(encoding="utf-8")
    section = text.split("## Layout", 1)[1].split("\n## ", 1)[0]
    return section.split("```", 2)[1]


def test_the_readme_layout_lists_the_layers_in_the_code_order():
    block = _readme_layout()
    positions = [block.index(README_TOKENS[layer]) for layer, _ in LAYERS]
    assert positions == sorted(positions)
    for _, packages in LAYERS:                      # every package and module is named
        for package in packages:
            if package:
                assert f"{package}/" in block or f"{package}.py" in block, package
    on_disk = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    assert on_disk == {p for _, ps in LAYERS for p in ps if p and (PACKAGE / p).is_dir()}


# --- the core takes SI inputs and raises domain errors ---------------------------------------

#: the core: foundation and numerics .. physics, less config (the edge)
CORE = ("foundation", "numerics", "geometry", "kinematics", "physics")


def _schema_keys() -> set[str]:
    """Every dotted pump-file key of the pydantic schema (``gears.backlash``,
    ``casing.relief_grooves.offset``), by walking the models' fields."""
    import typing

    from pydantic import BaseModel

    from gearpump.config.schema import PumpInput

    def models(annotation):
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            yield annotation
        for arg in typing.get_args(annotation):
            yield from models(arg)

    keys = set()

    def walk(model, prefix):
        for name, info in model.model_fields.items():
            key = f"{prefix}.{name}" if prefix else name
            if prefix:
                keys.add(key)
            for sub in models(info.annotation):
                walk(sub, key)

    walk(PumpInput, "")
    return keys


def test_no_core_module_imports_config():
    bad = {(a, b) for a, deps in GRAPH.items() for b in deps
           if LAYERS[layer_of(a)][0] in CORE and b.startswith("gearpump.config")}
    assert bad == set(), "the core takes SI inputs: build them in gearpump.studies.inputs"


def test_no_core_module_raises_with_a_pump_file_key():
    keys = _schema_keys()
    assert {"gears.backlash", "lp.max_cycles", "kinematics.angular_step",
            "dynamics.mesh_stiffness", "casing.relief_grooves.offset"} <= keys  # the walk finds them
    found = set()
    for name, tree in TREES.items():
        if LAYERS[layer_of(name)][0] not in CORE:
            continue
        for text in _raised_texts(tree):
            for key in keys:
                if re.search(rf"(?<![\w.]){re.escape(key)}(?![\w])", text):
                    found.add((name, key))
    assert found - ALLOWED_KEYS == set(), "raise a DomainError with a field; the edge names the key"
    assert ALLOWED_KEYS - found == set(), "paid debts: remove them from ALLOWED_KEYS"


def test_the_key_scan_sees_a_planted_key():
    """The scan itself: a raise naming a key in an f-string part is found."""
    tree = ast.parse('raise ValueError(f"x = {x}: raise lp.max_cycles")')
    assert any("lp.max_cycles" in t for t in _raised_texts(tree))
