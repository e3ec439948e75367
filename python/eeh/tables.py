"""Loaders for the tables eeh writes: trace.csv (``eeh simulate``),
history.csv (``eeh optimize``), scan.csv / pareto.csv and the study journal
(journal-COMMAND.tsv).

Each returns a Table: a dict {column name: values} in file order, numeric
columns as numpy float arrays when numpy is installed (lists of floats
otherwise), text columns as lists of str. Missing numbers ("", "nan",
"null") are NaN. Table.units holds the unit of each column where the file
names it (trace.csv headers are "name [unit]"; the journal's figures take
theirs from eeh.figures()). A Table is what pandas.DataFrame() takes:

    import pandas as pd
    df = pd.DataFrame(eeh.load_trace("out/trace.csv"))
    df.plot(x="t", y="F_w1")

Only the standard library is required.
"""

import csv
import math
import os
from typing import Any, List, Union

try:  # optional
    import numpy as _np
except ImportError:  # pragma: no cover - depends on the machine
    _np = None


class Table(dict):
    """{column: values} with .units {column: unit} and .meta (file-level
    information such as the journal's command, problem and hash)."""

    def __init__(self, columns=(), units=None, meta=None):
        super().__init__(columns)
        self.units = dict(units or {})
        self.meta = dict(meta or {})

    @property
    def columns(self) -> List[str]:
        return list(self.keys())

    def __len__(self):  # rows, like a DataFrame's len()
        for v in self.values():
            return len(v)
        return 0

    def to_pandas(self) -> Any:
        """A pandas.DataFrame of the table (needs pandas)."""
        import pandas as pd

        df = pd.DataFrame(dict(self))
        df.attrs["units"] = dict(self.units)
        df.attrs.update(self.meta)
        return df


_MISSING = {"", "nan", "NaN", "NAN", "null", "-nan"}


def _number(s):
    s = s.strip()
    if s in _MISSING:
        return math.nan
    return float(s)


# Counters written as integers: int columns (everything else numeric is float).
_INT_COLUMNS = {"eval", "seq"}


def _columns(header, rows):
    """Column-wise values; a column is numeric if every non-missing cell parses."""
    cols = {}
    for j, name in enumerate(header):
        cells = [r[j] if j < len(r) else "" for r in rows]
        try:
            vals = [_number(c) for c in cells]
        except ValueError:
            cols[name] = cells
            continue
        if name in _INT_COLUMNS and all(v == v and v == int(v) for v in vals):
            vals = [int(v) for v in vals]
            cols[name] = _np.array(vals, dtype=_np.int64) if _np is not None else vals
        else:
            cols[name] = _np.array(vals, dtype=float) if _np is not None else vals
    return cols


def _split_unit(h):
    """'F_w1 [N]' -> ('F_w1', 'N'); 'paf' -> ('paf', None)."""
    h = h.strip()
    if h.endswith("]") and " [" in h:
        name, unit = h[:-1].rsplit(" [", 1)
        return name, unit
    return h, None


def load_csv(path: "Union[str, os.PathLike[str]]") -> "Table":
    """Any CSV eeh writes (a header row, then values): header cells
    'name [unit]' give the column 'name' with its unit."""
    with open(os.fspath(path), newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    if not rows:
        raise ValueError("%s: empty" % os.fspath(path))
    header, units = [], {}
    for h in rows[0]:
        name, unit = _split_unit(h)
        header.append(name)
        if unit is not None:
            units[name] = unit
    return Table(_columns(header, rows[1:]), units, {"path": os.fspath(path)})


def load_trace(path: "Union[str, os.PathLike[str]]") -> "Table":
    """trace.csv of ``eeh simulate``: time 't' [s] and every recorded
    channel (rail velocity v_rail [m/s], wheel-rail forces F_w1.. [N], ...),
    one row per time step."""
    return load_csv(path)


def load_history(path: "Union[str, os.PathLike[str]]") -> "Table":
    """history.csv of ``eeh optimize``: one row per evaluation (eval,
    status, the design variables, the objective, best_so_far, reason)."""
    t = load_csv(path)
    _figure_units(t)
    return t


def load_journal(path: "Union[str, os.PathLike[str]]") -> "Table":
    """journal-COMMAND.tsv of a study: the first line '# eeh journal v3
    command=... problem=... hash=...' (in .meta; v2 journals of older eeh
    read alike), then one row per simulation: seq, status, 'x:KEY' per
    design variable (renamed KEY), every summary figure (v3: all but
    wall_time), reason, fnv1a64 (the record's checksum,
    docs/study-format.md). Lines cut short by an interruption are skipped
    (``--resume`` also checks each record's checksum)."""
    meta = {"path": os.fspath(path)}
    with open(os.fspath(path), newline="") as f:
        lines = f.read().split("\n")
    body = []
    for ln in lines:
        if ln.startswith("#"):
            for tok in ln.lstrip("#").split():
                if "=" in tok:
                    k, v = tok.split("=", 1)
                    meta[k] = v
                elif tok not in ("eeh", "journal"):
                    meta.setdefault("format", tok)
        elif ln:
            body.append(ln.split("\t"))
    if not body:
        raise ValueError("%s: no header line" % os.fspath(path))
    header = body[0]
    rows = [r for r in body[1:] if len(r) == len(header)]
    names = [h[2:] if h.startswith("x:") else h for h in header]
    meta["variables"] = [h[2:] for h in header if h.startswith("x:")]
    t = Table(_columns(names, rows), {}, meta)
    _figure_units(t)
    return t


def _figure_units(t):
    """Units of the columns that are summary figures or registry keys."""
    try:
        from . import figures, keys
    except ImportError:  # the library is not loadable: no units
        return
    known = {f["name"]: f["unit"] for f in figures()}
    known.update({k["key"]: k["unit"] for k in keys()})
    for c in t:
        if c in known and c not in t.units:
            t.units[c] = known[c]
