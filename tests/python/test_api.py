"""The package's shape: the stubs name what the module has, help() reads, the contract's names exist."""
import ast
import inspect
import pydoc
from pathlib import Path

import pytest

import capsule

PACKAGE = Path(capsule.__file__).parent
AREAS = ["geometry", "aero", "stability", "flight", "studies"]


def stub_names(area):
    """Top-level names of capsule/<area>.pyi, and each class's public members."""
    tree = ast.parse((PACKAGE / f"{area}.pyi").read_text())
    names, members = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets)
        if isinstance(node, ast.ClassDef):
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)
                                  and not (n.name.startswith("__") and n.name != "__init__")}
            members[node.name] |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
    return {n for n in names if not n.startswith("_")}, members


def public(obj):
    """A module's __all__ (what `from capsule.X import *` gives), else the names without a leading _."""
    if inspect.ismodule(obj) and hasattr(obj, "__all__"):
        return set(obj.__all__)
    return {n for n in dir(obj) if not n.startswith("_")}


@pytest.mark.parametrize("area", AREAS)
def test_stubs_name_exactly_what_the_module_has(area):
    module = getattr(capsule, area)
    names, members = stub_names(area)
    assert names == public(module), f"capsule/{area}.pyi against capsule.{area}"
    for cls, stubbed in members.items():
        real = public(getattr(module, cls))
        assert stubbed - {"__init__"} == real, f"{area}.{cls}: stubs {sorted(stubbed)} against {sorted(real)}"


@pytest.mark.parametrize("area", AREAS)
def test_every_public_name_has_a_docstring_and_reports_the_public_package(area):
    module = getattr(capsule, area)
    assert module.__doc__ and len(module.__doc__) > 40
    for name in public(module):
        obj = getattr(module, name)
        if inspect.isclass(obj) or callable(obj):
            assert obj.__doc__ and obj.__doc__.strip(), f"capsule.{area}.{name} has no docstring"
        if inspect.isclass(obj):
            assert obj.__module__ == f"capsule.{area}", f"{name}.__module__ is {obj.__module__}"
            for member in public(obj):
                attr = getattr(obj, member)
                assert attr.__doc__ and attr.__doc__.strip(), f"capsule.{area}.{name}.{member} has no docstring"


def test_help_renders_the_contract():
    text = pydoc.render_doc(capsule.Solver, renderer=pydoc.plaintext)
    for words in ["coefficients(", "alpha_deg", "cg_m", "ref_area_m2", "trim(", "capsule aero --json"]:
        assert words in text
    assert "load_mesh(" in pydoc.render_doc(capsule.geometry, renderer=pydoc.plaintext)


def test_the_contracts_names():
    assert callable(capsule.shape) and callable(capsule.load_mesh) and inspect.isclass(capsule.Solver)
    assert issubclass(capsule.InputError, ValueError)
    sig = capsule.Solver.coefficients.__doc__.splitlines()[0]
    for kw in ["alpha_deg", "beta_deg", "mach", "cg_m", "ref_area_m2", "ref_length_m"]:
        assert kw in sig


@pytest.mark.parametrize("area", AREAS)
def test_every_class_prints_itself(area):
    # Results print readably: every class of the module has a repr of its own, not object's.
    module = getattr(capsule, area)
    for name in public(module):
        obj = getattr(module, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            assert "__repr__" in obj.__dict__, f"capsule.{area}.{name} has no __repr__"
