#!/usr/bin/env python3
"""Writes the type stubs (.pyi) of the compiled module irk._irk from its own signatures and
docstrings (pybind11 puts each signature on the first line of the docstring), so that editors
complete the API and type checkers see it:

    python3 python/stubgen.py BUILD/python/irk/_irk.pyi     (with BUILD/python on PYTHONPATH)
"""

import inspect
import re
import sys

sys.path.pop(0)  # this script's folder holds the package's sources, not the built module
import irk._irk as module  # noqa: E402

ARRAY_ARGS = {"q", "qdot_prev", "twist", "offset", "point", "p", "center", "normal", "x_axis", "size", "velocity",
              "angular_velocity", "scale", "initial_q", "points", "vertices", "triangles", "pose", "orientation",
              "cloud"}
PATH_ARGS = {"path", "output", "params", "mesh_base_dir", "joint_limits"}
NAMED_ARGS = {
    "base": "typing.Optional[str]",
    "tip": "typing.Optional[str]",
    "acceleration_limits": "typing.Optional[typing.Dict[str, float]]",
    "jerk_limits": "typing.Optional[typing.Dict[str, float]]",
    "velocity_limits": "typing.Optional[typing.Dict[str, float]]",
    "package_paths": "typing.Optional[typing.Sequence[typing.Union[str, os.PathLike[str]]]]",
    "link": "typing.Union[int, str]",
    "motion": "typing.Union[Motion, numpy.typing.ArrayLike, None]",
    "mesh": "typing.Union[Mesh, str, os.PathLike[str]]",
    "duration": "typing.Optional[float]",
}


def balanced_end(text, start):
    """Index after the bracket group that opens at text[start] == '['."""
    depth = 0
    for i in range(start, len(text)):
        depth += {"[": 1, "]": -1}.get(text[i], 0)
        if depth == 0:
            return i + 1
    return len(text)


def clean_type(text):
    text = text.replace("irk._irk.", "")
    out, i = "", 0
    while i < len(text):
        if text.startswith("numpy.ndarray[", i):
            out += "numpy.ndarray"
            i = balanced_end(text, i + len("numpy.ndarray"))
        else:
            out += text[i]
            i += 1
    return re.sub(r"\b(handle|object)\b", "typing.Any", out).replace("kwargs", "typing.Any")


def split_top(text):
    parts, depth, current = [], 0, ""
    for ch in text:
        depth += {"[": 1, "(": 1, "]": -1, ")": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            parts.append(current.strip())
            current = ""
        else:
            current += ch
    if current.strip():
        parts.append(current.strip())
    return parts


def signature(line, name):
    """'name(a: T = v, *, b: U) -> R' as a stub's parameter list and return type."""
    m = re.match(r"^\s*" + re.escape(name) + r"\((.*)\)(?: -> (.*))?$", line)
    if not m:
        return "*args: typing.Any, **kwargs: typing.Any", "typing.Any"
    params = []
    for part in split_top(m.group(1)):
        if part in ("*", "/"):
            params.append(part)
            continue
        star = "**" if part.startswith("**") else "*" if part.startswith("*") else ""
        part = part.lstrip("*")
        default = "=" in part
        head = part.split("=", 1)[0].strip()
        arg, _, kind = head.partition(":")
        arg, kind = arg.strip(), clean_type(kind.strip()) if kind else "typing.Any"
        if kind == "typing.Any" and arg in NAMED_ARGS:
            kind = NAMED_ARGS[arg]
        if kind == "typing.Any" and arg in ARRAY_ARGS:
            kind = "numpy.typing.ArrayLike"
        if kind == "typing.Any" and arg in PATH_ARGS:
            kind = "typing.Union[str, os.PathLike[str], None]"
        params.append(f"{star}{arg}: {kind}" + (" = ..." if default else "") if arg != "self" else "self")
    return ", ".join(params), clean_type(m.group(2) or "None")


def doc_body(doc, name):
    lines = (doc or "").strip().split("\n")
    if lines and lines[0].startswith(name + "("):
        lines = lines[1:]
    return "\n".join(lines).strip()


def overloads(doc, name):
    """The signature lines of a (possibly overloaded) pybind11 function."""
    lines = (doc or "").split("\n")
    if lines and "Overloaded function." in doc:
        return [l.split(". ", 1)[1] for l in lines if re.match(r"^\d+\. " + re.escape(name) + r"\(", l)]
    return [lines[0]] if lines else []


def function_stub(name, obj, indent, static=False):
    out = []
    sigs = overloads(obj.__doc__, name)
    body = doc_body(obj.__doc__, name).replace('"""', "'''")
    for sig in sigs or [f"{name}()"]:
        params, ret = signature(sig, name)
        if len(sigs) > 1:
            out.append(f"{indent}@typing.overload")
        if static:
            out.append(f"{indent}@staticmethod")
        out.append(f"{indent}def {name}({params}) -> {ret}:")
        if body and sig is sigs[-1]:
            out.append(f'{indent}    """{body}"""')
        out.append(f"{indent}    ...")
    return out


def class_stub(name, cls):
    bases = [b.__name__ for b in cls.__bases__ if b.__module__.startswith("irk")]
    out = [f"class {name}({', '.join(bases)}):" if bases else f"class {name}:"]
    if cls.__doc__:
        out.append('    """' + cls.__doc__.strip().replace('"""', "'''") + '"""')
    members = cls.__dict__
    if "__members__" in members:  # an enum
        for member in cls.__members__:
            out.append(f"    {member}: typing.ClassVar[{name}]")
        out += ["    def __init__(self, value: int) -> None: ...", "    def __int__(self) -> int: ...",
                "    @property", "    def name(self) -> str: ...", "    @property", "    def value(self) -> int: ..."]
        return out
    for attr, value in members.items():
        if attr.startswith("__") and attr not in ("__init__", "__len__", "__getitem__", "__setitem__", "__iter__"):
            continue
        if attr.startswith("_") and not attr.startswith("__"):
            continue
        if isinstance(value, property):
            fget = value.fget
            ret = re.sub(r"^.*-> ", "", (fget.__doc__ or "").split("\n")[0]) if fget and "->" in (fget.__doc__ or "") else "typing.Any"
            out.append("    @property")
            out.append(f"    def {attr}(self) -> {clean_type(ret)}:")
            body = doc_body(fget.__doc__, "") if fget else ""
            body = "\n".join(l for l in body.split("\n") if not l.startswith("(")).strip()
            if body:
                out.append('        """' + body.replace('"""', "'''") + '"""')
            out.append("        ...")
            if value.fset:
                out.append(f"    @{attr}.setter")
                out.append(f"    def {attr}(self, value: typing.Any) -> None: ...")
        elif isinstance(value, staticmethod) or type(value).__name__ == "builtin_function_or_method":
            out += function_stub(attr, getattr(cls, attr), "    ", static=True)
        elif callable(value):
            out += function_stub(attr, value, "    ")
    return out


def main(path):
    lines = ['"""Type stubs of irk._irk, generated by python/stubgen.py from the module\'s signatures."""',
             "import os", "import typing", "", "import numpy", "import numpy.typing", ""]
    for name, obj in sorted(vars(module).items(), key=lambda kv: (not inspect.isclass(kv[1]), kv[0])):
        if name.startswith("__"):
            continue
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            lines.append(f"class {name}(ValueError): ...")
        elif inspect.isclass(obj):
            lines += class_stub(name, obj)
        elif callable(obj):
            lines += function_stub(name, obj, "")
        else:
            lines.append(f"{name}: {type(obj).__name__}")
        lines.append("")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
