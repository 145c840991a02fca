"""The public surface: docstrings everywhere, type stubs that match the runtime, versions."""

import ast
import importlib.metadata
import inspect
import pathlib
import re

import cloudcurve

PACKAGE = pathlib.Path(cloudcurve.__file__).parent
EXCEPTIONS = [getattr(cloudcurve, n) for n in cloudcurve.__all__ if n.endswith("Error")]
CLASSES = [cloudcurve.Curve, cloudcurve.Reconstruction, cloudcurve.Pipe, cloudcurve.Synthetic, *EXCEPTIONS]
FUNCTIONS = [cloudcurve.reconstruct, cloudcurve.pipe, cloudcurve.generate]


def public_members(cls):
    return {k: v for k, v in vars(cls).items() if not k.startswith("_")}


def test_everything_public_has_a_docstring():
    assert cloudcurve.__doc__ and cloudcurve._native.__doc__
    for f in FUNCTIONS:
        assert f.__doc__ and len(f.__doc__) > 200, f
    for cls in CLASSES:
        assert cls.__doc__, cls
        for name, member in public_members(cls).items():
            if issubclass(cls, BaseException):
                continue  # their attributes are documented in the class docstring
            assert getattr(member, "__doc__", None), f"{cls.__name__}.{name}"
    assert "§5" in cloudcurve.reconstruct.__doc__ and "§6" in cloudcurve.pipe.__doc__


def test_classes_live_in_the_package_and_are_immutable():
    for cls in CLASSES:
        assert cls.__module__ == "cloudcurve", cls
    rec = cloudcurve.reconstruct(cloudcurve.generate("arc", 400).points)
    try:
        rec.closed = True
    except AttributeError:
        pass
    else:
        raise AssertionError("Reconstruction properties are read-only")


def test_the_package_ships_type_stubs():
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "__init__.pyi").is_file()


def documented_attributes(cls):
    """The names in the ``Attributes`` section of an exception's docstring."""
    head, sep, section = cls.__doc__.partition("Attributes\n----------\n")
    assert sep, f"{cls.__name__} documents no attributes"
    return set(re.findall(r"^(\w+) : ", section, re.M))


def test_every_exception_is_documented_and_exported():
    assert len(EXCEPTIONS) == 14 and cloudcurve.CloudcurveError in EXCEPTIONS
    for cls in EXCEPTIONS:
        assert issubclass(cls, cloudcurve.CloudcurveError), cls
        assert cls.__name__ in cloudcurve.__doc__, cls  # the hierarchy in the package docstring
        if cls is not cloudcurve.CloudcurveError:
            assert f":class:`{cls.__name__}`" in cloudcurve.CloudcurveError.__doc__, cls


def stub_tree():
    return ast.parse((PACKAGE / "__init__.pyi").read_text())


def stub_signature(fn: ast.FunctionDef):
    """Parameter names, kinds and (literal) defaults of a stub function, `self` dropped."""
    a = fn.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + a.defaults
    for arg, default in zip(positional, defaults):
        if arg.arg not in ("self", "cls"):
            out.append((arg.arg, "positional", None if default is None else ast.literal_eval(default)))
    for arg, default in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "keyword", None if default is None else ast.literal_eval(default)))
    return out


def runtime_signature(obj):
    out = []
    for p in inspect.signature(obj).parameters.values():
        if p.name == "self":
            continue
        kind = "keyword" if p.kind is inspect.Parameter.KEYWORD_ONLY else "positional"
        default = None if p.default is inspect.Parameter.empty else p.default
        out.append((p.name, kind, default))
    return out


def test_stubs_match_the_runtime():
    tree = stub_tree()
    names = set()
    # Annotated attributes of each stub class, for the exceptions' inherited ones.
    stub_attributes = {
        node.name: {i.target.id for i in node.body if isinstance(i, ast.AnnAssign)}
        for node in tree.body
        if isinstance(node, ast.ClassDef)
    }
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            names.add(node.name)
            assert stub_signature(node) == runtime_signature(getattr(cloudcurve, node.name)), node.name
        elif isinstance(node, ast.ClassDef):
            names.add(node.name)
            cls = getattr(cloudcurve, node.name)
            stub_members = {}
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    stub_members[item.name] = item
                elif isinstance(item, ast.AnnAssign):
                    stub_members[item.target.id] = item
            runtime = set(public_members(cls))
            if issubclass(cls, BaseException):
                # Exceptions: the bases as at run time, and the stub's attributes (its own and
                # inherited) those the docstring documents.
                assert [b.id for b in node.bases] == [b.__name__ for b in cls.__bases__], node.name
                inherited = set().union(*(stub_attributes.get(b.__name__, set()) for b in cls.__mro__[1:]))
                own = set(stub_members)
                assert own <= documented_attributes(cls) <= own | inherited, node.name
                continue
            assert {k for k in stub_members if not k.startswith("_")} == runtime, node.name
            for name, item in stub_members.items():
                if not isinstance(item, ast.FunctionDef):
                    continue
                is_property = any(isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list)
                member = inspect.getattr_static(cls, name)
                if is_property:
                    assert inspect.isdatadescriptor(member), f"{node.name}.{name}"
                elif name == "__new__":
                    assert stub_signature(item) == runtime_signature(cls), node.name
                elif name == "__call__":
                    assert callable(cls.__call__)  # a slot wrapper: no signature to compare
                else:
                    assert stub_signature(item) == runtime_signature(getattr(cls, name)), f"{node.name}.{name}"
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign) and node.targets[0].id == "__all__":
            assert ast.literal_eval(node.value) == cloudcurve.__all__
    assert names - {"_Float"} == set(cloudcurve.__all__)


def test_versions():
    assert cloudcurve.__version__ == importlib.metadata.version("cloudcurve")
    assert cloudcurve.RESULT_VERSION == 1
