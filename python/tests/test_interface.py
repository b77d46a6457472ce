"""The shipped interface: the stubs name every function with the parameters
and defaults of the compiled module, the defaults are the library's, and
every public function has a docstring."""

import ast
import pathlib
import re

import hquad

STUBS = pathlib.Path(hquad.__file__).with_name("__init__.pyi")


def compiled_signature(fn):
    """{name: default text or None} from the signature line pybind11 writes."""
    first = fn.__doc__.splitlines()[0]
    inner = first[first.index("(") + 1 : first.rindex(")")]
    params = {}
    for part in re.split(r", (?![^\[]*\])", inner):
        if part == "*":
            continue
        name = part.split(":")[0].strip()
        params[name] = part.split(" = ")[1] if " = " in part else None
    return params


def stub_functions():
    tree = ast.parse(STUBS.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            args = node.args.args + node.args.kwonlyargs
            defaults = [None] * (len(node.args.args) - len(node.args.defaults)) + node.args.defaults
            defaults += node.args.kw_defaults
            out[node.name] = {a.arg: d for a, d in zip(args, defaults)}
    return out


def test_stubs_match_the_module():
    assert STUBS.exists() and STUBS.with_name("py.typed").exists()
    stubs = stub_functions()
    public = {n for n in hquad.__all__ if callable(getattr(hquad, n)) and not isinstance(getattr(hquad, n), type)}
    assert set(stubs) == public
    for name, params in stubs.items():
        compiled = compiled_signature(getattr(hquad, name))
        assert list(params) == list(compiled), name
        for p, default in params.items():
            if default is None or isinstance(default, ast.Constant) and default.value is Ellipsis:
                continue
            value = ast.literal_eval(default)
            assert compiled[p] is not None, (name, p)
            got = compiled[p].strip("'")
            if isinstance(value, bool) or value is None or isinstance(value, str):
                assert got == str(value), (name, p, got, value)
            else:
                assert float(got) == float(value), (name, p, got, value)


def test_defaults_are_the_cli_defaults():
    params = compiled_signature(hquad.remesh)
    assert params["target_vertices"] == "5000" and float(params["alpha"]) == 1 and float(params["tau"]) == 0.5
    assert float(params["feature_angle"]) == 40 and params["weights"] == "'cotan'" and float(params["weld"]) == 1e-7


def test_every_function_and_class_has_a_docstring():
    for name in hquad.__all__:
        obj = getattr(hquad, name)
        assert obj.__doc__ and len(obj.__doc__) > 30, name
    for cls in (hquad.Field, hquad.RemeshResult):
        for attr in [a for a in dir(cls) if not a.startswith("_")]:
            assert getattr(cls, attr).__doc__, (cls.__name__, attr)
