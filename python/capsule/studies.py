"""capsule.studies: see help(capsule.studies) and docs/python.md."""
import math
import os
import re

from . import _capsule

_ext = _capsule.studies
__doc__ = _ext.__doc__
__all__ = [n for n in dir(_ext) if not n.startswith("_")]
globals().update({n: getattr(_ext, n) for n in __all__})

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k):
    if not isinstance(k, str):
        raise _capsule.InputError(f"to_toml: a key must be a string, got {k!r}")
    if _BARE_KEY.match(k):
        return k
    return _string(k)


def _string(s):
    out = ['"']
    for ch in s:
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _value(v, where):
    # bool before int: True is an int in Python.
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # the shortest text that reads back as the same double
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x, f'{where}.{k}')}" for k, x in v.items()) + " }"
    if hasattr(v, "tolist") and not isinstance(v, (list, tuple)):  # numpy arrays and scalars
        return _value(v.tolist(), where)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, where) for x in v) + "]"
    raise _capsule.InputError(f"to_toml: {where}: {type(v).__name__} is not a TOML value (strings, numbers, bools, "
                              "lists and tables only)")


def to_toml(case):
    """The TOML text of a case given as a dict with the case file's keys (nested dicts are tables).

    Values: strings, numbers (int, float, numpy scalars), bools, lists (and numpy arrays) of
    those, and dicts (inside a list, an inline table such as {start = 0, stop = 40, step = 1}).
    capsule.studies.read_case and the runs call it for a dict; its output reads back as the dict.
    """
    if not isinstance(case, dict):
        raise _capsule.InputError(f"to_toml: a case is a dict, got {type(case).__name__}")
    lines = []

    def table(d, path):
        scalars = [(k, v) for k, v in d.items() if not isinstance(v, dict)]
        tables = [(k, v) for k, v in d.items() if isinstance(v, dict)]
        if path and (scalars or not tables):
            lines.append("[" + ".".join(_key(p) for p in path) + "]")
        for k, v in scalars:
            lines.append(f"{_key(k)} = {_value(v, '.'.join([*path, str(k)]))}")
        for k, v in tables:
            table(v, [*path, k])

    table(case, [])
    return "\n".join(lines) + "\n"


def _case_file_text(text, folder):
    """The text of a case given as TOML text, for a job to read from another folder: a relative
    body.mesh is made absolute against `folder` (the text itself otherwise)."""
    import tomllib

    try:
        d = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return text  # already read by the library's reader; cannot happen
    body = d.get("body")
    mesh = body.get("mesh") if isinstance(body, dict) else None
    if not isinstance(mesh, str) or os.path.isabs(mesh):
        return text
    body["mesh"] = os.path.abspath(os.path.join(folder or ".", mesh))
    return to_toml(d)


__all__ += ["to_toml"]
