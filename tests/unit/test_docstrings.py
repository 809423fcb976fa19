"""Numpydoc docstrings of the documented packages (issue 10, item 6).

ruff's pydocstyle rules (on for these modules in ``pyproject.toml``) check the form of a
docstring, not its content. These tests read the docstrings themselves, with :mod:`ast` (no
import, so no numba compilation): every public function documents exactly the parameters of
its signature, returns something only with a Returns section, and every number it takes or
gives has its unit in brackets (``[m]``, ``[Pa]``, ``[-]``); every public dataclass lists its
fields; every pump-file section model lists its fields with the units of their descriptions.
"""

from __future__ import annotations

import ast
import inspect
import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src" / "gearpump"

#: the modules held to numpydoc with units (pyproject's pydocstyle list, less the facade,
#: the refusal types and the package __init__ files, which have their own tests)
DOCUMENTED = (
    "geometry/involute.py", "geometry/outline.py", "geometry/undercut.py",
    "kinematics/analysis.py", "kinematics/closed_form.py", "kinematics/mesh_frame.py",
    "fluid/oil.py", "fluid/properties.py",
    "bearings/analytic.py", "bearings/journal.py", "bearings/mobility.py",
    "bearings/reynolds.py",
    "dynamics/excitation.py", "dynamics/linear.py", "dynamics/parameters.py",
    "dynamics/reference.py",
    "numerics/clearance_rk4.py", "numerics/periodic_orbit.py", "numerics/sampling.py",
    "numerics/sensitivity.py", "numerics/optimisation.py", "config/toml_writer.py",
    "config/study.py", "batch/store.py", "batch/runner.py", "plotting/study.py",
    "plotting/__init__.py", "plotting/gear_pair.py",
    "results/bearing.py", "results/drag.py", "results/dynamics.py", "results/geometry.py",
    "results/io.py", "results/kinematics.py", "results/loads.py", "results/lp.py",
    "results/micromotion.py", "results/protocol.py", "results/validation.py",
    "config/diagnostics.py", "config/grooves.py", "config/loader.py", "config/tables.py",
    "config/units.py", "config/validators.py",
    # second round
    "atomic_files.py", "budget.py", "jit_cache.py", "parallel.py",
    "geometry/gear_pair.py", "geometry/generation.py", "kinematics/sweep.py",
    "dynamics/model.py", "dynamics/response.py",
    "bearings/bushing.py", "numerics/anderson.py",
    "loads/analytical.py", "loads/boundary.py", "loads/drag.py", "loads/helical.py",
    "loads/inputs.py", "loads/mesh_force.py", "loads/pressure_methods.py",
    "studies/drag.py", "studies/dynamics.py", "studies/geometry.py", "studies/inputs.py",
    "studies/micromotion.py", "studies/validation.py",
    # third round
    "_version.py", "fluid/density_kernel.py", "numerics/hydraulic_network.py",
    "lp/__init__.py", "lp/cache.py", "lp/mesh_cells.py", "lp/solver.py", "lp/tables.py",
    "results/efficiency_map.py",
    # issue 12
    "fluid/mixture.py", "lp/cavitation.py", "results/cavitation.py", "studies/cavitation.py",
    "config/suction_schema.py",
    # issue 13
    "signals/spectra.py", "signals/bandpass.py", "signals/envelope.py", "signals/kurtogram.py",
    "signals/changepoint.py", "signals/two_phase.py", "campaign/manifest.py",
    "detection/synthetic.py", "detection/synthetic_sources.py", "detection/bands.py",
    "detection/onsets.py", "campaign/readers.py", "campaign/writers.py",
)

SECTION = re.compile(r"^(?P<title>[A-Z][A-Za-z ]+)\n-{3,}\n", re.MULTILINE)
#: an entry's type that is a number (or an array of numbers) needs a unit in its text
NUMERIC = re.compile(r"\b(float|ndarray|array_like|complex)\b")
UNIT = re.compile(r"\[[^\]]+\]|\(units of \w+\)|\(SI\)|SI\b")


def sections(doc: str) -> dict[str, str]:
    """Split a cleaned numpydoc docstring into its titled sections."""
    found = list(SECTION.finditer(doc))
    return {m["title"]: doc[m.end(): found[i + 1].start() if i + 1 < len(found) else len(doc)]
            for i, m in enumerate(found)}


def entries(section: str) -> list[tuple[list[str], str, str]]:
    """Return ``(names, type, description)`` of each entry of a Parameters-like section."""
    out = []
    for block in re.split(r"\n(?=\S)", section.strip("\n")):
        if not block.strip():
            continue
        head, _, text = block.partition("\n")
        if " : " in head:
            names, _, kind = head.partition(" : ")
        else:   # an unnamed Returns entry is its type; a Parameters entry may be "**kw"
            names, kind = (head if "(" in head else head.replace(",", "\0")), head
        out.append(([n.strip() for n in names.split("\0" if "\0" in names else ",")],
                    kind.strip(), text.strip()))
    return out


def public_functions():
    """Yield ``(label, node, class node or None)`` for the public functions and methods."""
    for rel in DOCUMENTED:
        tree = ast.parse((SRC / rel).read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
                yield f"{rel}:{node.name}", node, None
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                for item in node.body:
                    if isinstance(item, ast.FunctionDef) and not item.name.startswith("_"):
                        yield f"{rel}:{node.name}.{item.name}", item, node


def public_classes():
    for rel in DOCUMENTED:
        tree = ast.parse((SRC / rel).read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                yield f"{rel}:{node.name}", node


def signature_names(node: ast.FunctionDef) -> list[str]:
    a = node.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    names = [n for n in names if n not in ("self", "cls")]
    if a.vararg:
        names.append("*" + a.vararg.arg)
    if a.kwarg:
        names.append("**" + a.kwarg.arg)
    return names


def returns_a_value(node: ast.FunctionDef) -> bool:
    """Whether the function itself (not a nested one) has ``return <value>``."""
    def walk(n):
        for child in ast.iter_child_nodes(n):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda,
                                  ast.ClassDef)):
                continue
            if isinstance(child, ast.Return) and child.value is not None:
                return True
            if walk(child):
                return True
        return False
    return walk(node)


def is_property(node: ast.FunctionDef) -> bool:
    return any(isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list)


FUNCTIONS = list(public_functions())
CLASSES = list(public_classes())


def test_the_documented_modules_exist_and_have_public_functions():
    assert all((SRC / rel).is_file() for rel in DOCUMENTED)
    assert len(FUNCTIONS) > 80 and len(CLASSES) > 20


@pytest.mark.parametrize("label,node,owner", FUNCTIONS, ids=[f[0] for f in FUNCTIONS])
def test_function_documents_its_signature_with_units(label, node, owner):
    doc = ast.get_docstring(node)
    assert doc, f"{label}: no docstring"
    parts = sections(doc)
    names = signature_names(node)
    if names and not is_property(node):
        assert "Parameters" in parts, f"{label}: no Parameters section"
        documented = [n for e in entries(parts["Parameters"]) for n in e[0]]
        assert sorted(documented) == sorted(names), f"{label}: documents {documented}, takes {names}"
    if returns_a_value(node) and not is_property(node):
        short = len(doc.splitlines()) == 1 and UNIT.search(doc)   # one-line doc with its unit
        assert "Returns" in parts or short, f"{label}: returns a value, no Returns section"
    for title in ("Parameters", "Returns", "Attributes"):
        for names_, kind, text in entries(parts.get(title, "")):
            if NUMERIC.search(kind) or not kind and NUMERIC.search(names_[0]):
                assert UNIT.search(text), f"{label}: {title} {names_} has no unit in brackets"


def dataclass_fields(node: ast.ClassDef) -> list[str]:
    return [item.target.id for item in node.body
            if isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name)
            and not item.target.id.startswith("_")]


@pytest.mark.parametrize("label,node", CLASSES, ids=[c[0] for c in CLASSES])
def test_class_lists_its_fields_with_units(label, node):
    doc = ast.get_docstring(node)
    assert doc, f"{label}: no docstring"
    fields = dataclass_fields(node)
    if not fields:
        return
    parts = sections(doc)
    listed = [n for title in ("Attributes", "Parameters")
              for e in entries(parts.get(title, "")) for n in e[0]]
    assert sorted(listed) == sorted(fields), f"{label}: lists {listed}, has {fields}"
    for title in ("Attributes", "Parameters"):
        for names, kind, text in entries(parts.get(title, "")):
            if NUMERIC.search(kind):
                assert UNIT.search(text), f"{label}: {names} has no unit in brackets"


def pump_file_models():
    from pydantic import BaseModel

    from gearpump.config import dynamics_schema, lp_schema, schema

    return [obj for module in (schema, lp_schema, dynamics_schema)
            for obj in vars(module).values()
            if inspect.isclass(obj) and issubclass(obj, BaseModel)
            and obj.__module__ == module.__name__ and not obj.__name__.startswith("_")]


def test_pump_file_models_list_their_fields_with_the_units_of_their_descriptions():
    models = pump_file_models()
    assert len(models) >= 14
    for model in models:
        parts = sections(inspect.cleandoc(model.__doc__ or ""))
        assert "Attributes" in parts, model.__name__
        listed = {e[0][0]: e[2] for e in entries(parts["Attributes"])}
        assert sorted(listed) == sorted(model.model_fields), model.__name__
        for name, info in model.model_fields.items():
            for unit in re.findall(r"\[[^\]]*\]", info.description or ""):
                assert unit in " ".join(listed[name].split()), f"{model.__name__}.{name}: {unit}"


def test_the_checks_fail_on_a_bad_docstring():
    """The parsers above see a missing parameter, a missing unit and a missing field."""
    bad = ast.parse('def f(radius, speed):\n'
                    '    """Do it.\n\n    Parameters\n    ----------\n'
                    '    radius : float\n        The radius.\n    """\n    return radius\n').body[0]
    parts = sections(ast.get_docstring(bad))
    assert [n for e in entries(parts["Parameters"]) for n in e[0]] == ["radius"]
    assert signature_names(bad) == ["radius", "speed"]
    assert returns_a_value(bad) and "Returns" not in parts
    (_, kind, text), = entries(parts["Parameters"])
    assert NUMERIC.search(kind) and not UNIT.search(text)
    with pytest.raises(AssertionError):
        test_function_documents_its_signature_with_units("f", bad, None)
    cls = ast.parse('class C:\n    """A thing.\n\n    Attributes\n    ----------\n'
                    '    a : float\n        Length [m].\n    """\n\n    a: float\n    b: int\n'
                    ).body[0]
    with pytest.raises(AssertionError, match="lists"):
        test_class_lists_its_fields_with_units("C", cls)


def control_characters(source: str) -> list[tuple[int, str]]:
    """``(line, char)`` of each control character (other than a newline) in a docstring."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node, clean=False) or ""
            found += [(getattr(node, "lineno", 1), repr(c)) for c in doc
                      if ord(c) < 32 and c not in "\n"]
    return found


def test_docstrings_hold_no_control_characters():
    """A backslash in a non-raw docstring turns ``\\alpha`` into a bell: use ``r\"\"\"``."""
    bad = {rel: found for rel in DOCUMENTED
           if (found := control_characters((SRC / rel).read_text(encoding="utf-8")))}
    assert not bad, bad
    assert control_characters('def f():\n    """:math:`\\varepsilon_\\alpha`."""\n') == [
        (1, "'\\x0b'"), (1, "'\\x07'")]
