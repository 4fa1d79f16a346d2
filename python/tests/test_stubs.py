"""The type stubs (flatflight/__init__.pyi) describe the package as it is: every public name,
and for each function and method the parameters it takes, in order."""

import ast
import inspect
import os
import re

import flatflight

STUB = os.path.join(os.path.dirname(flatflight.__file__), "__init__.pyi")
ALIASES = {"Array", "ArrayLike", "ConfigLike", "FlatOutputDict"}


def stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def stub_params(fn):
    a = fn.args
    names = [p.arg for p in a.posonlyargs + a.args]
    if a.vararg:
        names.append("*" + a.vararg.arg)
    names += [p.arg for p in a.kwonlyargs]
    if a.kwarg:
        names.append("**" + a.kwarg.arg)
    return [n for n in names if n != "self"]


def real_params(obj):
    """Parameter names of a Python callable, or of a pybind11 one from its signature line."""
    try:
        sig = inspect.signature(obj)
        names = []
        for p in sig.parameters.values():
            prefix = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
            names.append(prefix + p.name)
        if names != ["*args", "**kwargs"]:
            return [n for n in names if n != "self"]
    except (TypeError, ValueError):
        pass
    first = (obj.__doc__ or "").strip().splitlines()
    line = next((ln for ln in first if "(" in ln and "->" in ln), "")
    inside = line[line.index("(") + 1:line.rindex(")")] if line else ""
    names = re.findall(r"(?:^|,\s*)(\w+):", inside)
    return [n for n in names if n != "self"]


def test_every_public_name_is_in_the_stubs_and_nothing_else():
    stub = set()
    for node in stub_tree().body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            stub.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            stub.add(node.target.id)
        elif isinstance(node, ast.Assign):
            stub.update(t.id for t in node.targets)
    public = set(flatflight.__all__) | {"__version__"}
    assert stub - ALIASES == public


def test_each_function_and_method_takes_the_stubbed_parameters():
    checked = 0
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            assert stub_params(node) == real_params(getattr(flatflight, node.name)), node.name
            checked += 1
        elif isinstance(node, ast.ClassDef):
            cls = getattr(flatflight, node.name)
            for m in node.body:
                if not isinstance(m, ast.FunctionDef):
                    continue
                overloads = [d for d in m.decorator_list if getattr(d, "id", "") == "overload"]
                if overloads:
                    continue  # Trajectory.sample: two signatures, checked by the bindings' tests
                real = getattr(cls, m.name)
                if m.name == "__init__" and not real_params(real):
                    continue  # an abstract base without a constructor
                assert stub_params(m) == real_params(real), f"{node.name}.{m.name}"
                checked += 1
    assert checked >= 30
