"""Result containers shared by the areas of capsule: a read-only mapping of names to numpy arrays."""
from collections.abc import Mapping

import numpy as np


class Results(Mapping):
    """A mapping from the command line's JSON keys to numpy arrays, one value per case.

    ``r["CA"]`` is an array over the cases; ``r.parts["heat_shield"]["CA"]`` the same for a part
    (where the result has parts). ``r.to_dataframe()`` gives a pandas DataFrame when pandas is
    installed. Arrays are the result's own; they are not copied on access.
    """

    __slots__ = ("_values", "_parts", "_title", "_shape")

    def __init__(self, values, parts=None, title="results", shape=None):
        self._values = dict(values)
        self._title = title
        self._shape = tuple(shape) if shape is not None else ()
        self._parts = {k: Results(v, title=f"{title}, {k}", shape=shape) for k, v in (parts or {}).items()}

    def __getitem__(self, key):
        try:
            return self._values[key]
        except KeyError:
            raise KeyError(f"{key!r}: no such result (these are: {', '.join(self._values)})") from None

    def __iter__(self):
        return iter(self._values)

    def __len__(self):
        return len(self._values)

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"{name!r}: no such result (these are: {', '.join(self._values)})") from None

    def __dir__(self):
        return list(self._values) + ["parts", "to_dataframe", "keys", "items", "values", "get"]

    @property
    def parts(self):
        """Part name -> Results of that part (the parts present in the mesh)."""
        return self._parts

    @property
    def shape(self):
        """The shape of the case axes (the per-case arrays' shape; vectors add a last axis of 3)."""
        return self._shape

    def to_dataframe(self):
        """A pandas DataFrame, one row per case and a column per scalar key (needs pandas)."""
        import pandas as pd  # optional dependence: only this method needs it

        columns = {}
        for k, v in self._values.items():
            a = np.asarray(v)
            if a.dtype.kind not in "fiub":
                continue
            if a.ndim >= 1 and a.shape[-1] == 3 and k.endswith("_B"):
                flat = a.reshape(-1, 3)
                for i, axis in enumerate("xyz"):
                    columns[f"{k}_{axis}"] = flat[:, i]
            else:
                columns[k] = a.reshape(-1)
        n = {len(c) for c in columns.values()}
        if len(n) > 1:
            longest = max(n)
            columns = {k: c for k, c in columns.items() if len(c) == longest}
        return pd.DataFrame(columns)

    def __repr__(self):
        lines = [f"<capsule {self._title}:"]
        for k, v in self._values.items():
            a = np.asarray(v)
            if a.ndim == 0:
                lines.append(f"  {k} = {a.item()!r}")
            else:
                with np.printoptions(precision=6, threshold=6, edgeitems=2, linewidth=100):
                    text = np.array2string(a, separator=", ").replace("\n", " ")
                lines.append(f"  {k} {a.shape} = {text}")
        if self._parts:
            lines.append(f"  parts: {', '.join(self._parts)}")
        return "\n".join(lines) + ">"
