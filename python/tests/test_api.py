"""The API explains itself: every class, function and method has a docstring beyond its signature,
help() tells how to use them, and the type stubs beside the module name all of it."""

import ast
import inspect
import pathlib
import pydoc

import irk
import irk._irk as compiled


def public_names():
    return [n for n in dir(compiled) if not n.startswith("_")]


def body(doc, name):
    lines = (doc or "").strip().split("\n")
    while lines and (lines[0].startswith(name + "(") or lines[0].startswith("Overloaded function") or not lines[0].strip()):
        lines = lines[1:]
    return "\n".join(l for l in lines if not __import__("re").match(r"^\d+\. " + name + r"\(", l)).strip()


def methods(cls):
    for name, value in cls.__dict__.items():
        if name.startswith("_") and name != "__init__":
            continue
        if isinstance(value, property) or "__members__" in cls.__dict__:
            continue
        if callable(value) or isinstance(value, staticmethod):
            yield name, getattr(cls, name)


def test_every_class_function_and_method_has_a_docstring():
    missing = []
    for name in public_names():
        obj = getattr(compiled, name)
        if inspect.isclass(obj):
            if not (obj.__doc__ or "").strip():
                missing.append(name)
            if issubclass(obj, BaseException) or name == "WitnessList":
                continue
            for method, fn in methods(obj):
                if not body(fn.__doc__, method):
                    missing.append(f"{name}.{method}")
        elif callable(obj) and not body(obj.__doc__, name):
            missing.append(name)
    assert missing == []


def test_help_explains_the_controller():
    text = pydoc.render_doc(irk.Controller, renderer=pydoc.plaintext)
    for words in ("fallback ladder", "step(", "witnesses", "Releases the GIL", "InputError"):
        assert words in text, words


def test_the_stubs_name_every_class_function_and_member():
    stub = pathlib.Path(compiled.__file__).with_name("_irk.pyi")
    tree = ast.parse(stub.read_text())
    top = {node.name: node for node in tree.body if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
    assigned = {t.target.id for t in tree.body if isinstance(t, ast.AnnAssign)}
    for name in public_names():
        assert name in top or name in assigned, name
        obj = getattr(compiled, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException) and "__members__" not in obj.__dict__:
            members = {n.name for n in top[name].body if isinstance(n, ast.FunctionDef)}
            wanted = {n for n in obj.__dict__ if not n.startswith("_")}
            assert wanted <= members, (name, wanted - members)
    assert (pathlib.Path(irk.__file__).parent / "py.typed").is_file()


def test_the_package_layer():
    assert irk.InputError is compiled.InputError and issubclass(irk.InputError, ValueError)
    assert set(public_names()) <= set(irk.__all__)
    assert irk.__version__
    o = irk.VpcmOptions(sigma1=0.1, sigma2=0.3)
    assert "sigma1=0.1" in repr(o)
