"""The type stubs (vsa_stiffness/__init__.pyi) name every public function and method with its arguments."""

import ast
import inspect
import pathlib

import pytest

import vsa_stiffness as vsa

STUBS = pathlib.Path(vsa.__file__).with_name("__init__.pyi")


def stub_defs():
    """(owner, name, parameter names) of every function and method in the stubs (self left out)."""
    tree = ast.parse(STUBS.read_text())
    out = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out.append((None, node.name, node))
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not any(
                    isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list
                ):
                    out.append((node.name, item.name, item))
    return out


def names(fn):
    a = fn.args
    return [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg != "self"]


DEFS = stub_defs()


def test_every_public_name_has_a_stub():
    declared = {name for owner, name, _ in DEFS if owner is None}
    declared |= {n.name for n in ast.parse(STUBS.read_text()).body if isinstance(n, ast.ClassDef)}
    assert set(vsa.__all__) - {"__version__"} <= declared


@pytest.mark.parametrize("owner, name, node", DEFS, ids=[f"{o or 'vsa'}.{n}" for o, n, _ in DEFS])
def test_stub_arguments_are_the_real_ones(owner, name, node):
    target = getattr(vsa, owner) if owner else vsa
    runtime = getattr(target, name, None)
    if runtime is None and name.startswith("__"):
        pytest.skip(f"{name} is a type slot (no Python-level attribute)")
    if name == "__init__":
        runtime = target  # the constructor's signature is the class's
    try:
        sig = inspect.signature(runtime)
    except (TypeError, ValueError):
        pytest.skip(f"{name} has no runtime signature")
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    real = [p.name for p in params if p.kind is not inspect.Parameter.VAR_KEYWORD]
    stub = names(node)
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        # Keyword options read by the function itself: the stub spells them out after the real ones.
        assert stub[: len(real)] == real
    else:
        assert stub == real
