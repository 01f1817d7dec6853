"""Table conventions shared by the stages: the long ``quantities`` format.

One row per (quantity, index, reading): ``value`` holds numbers (NaN for
text), ``text`` holds categories and truth values, ``evidence`` says what the
number rests on (a pole, a band, a bound). Reading axes that do not affect a
row are ``"*"``.
"""

import math
from pathlib import Path

import control
import numpy as np
import pandas as pd

from .claims.readings import ALL_AXES, ANY, _fmt
from .files import atomic_write

QUANTITY_COLUMNS = ("quantity", "index") + ALL_AXES + ("value", "text", "evidence")


def quantity_row(quantity, value, reading=None, index=0, evidence=""):
    """One row of a quantities table.

    Parameters
    ----------
    quantity : str
        Name referenced by registry entries (``replicated.quantity``).
    value : float, bool or str
        Numbers go to ``value``; booleans and text to ``text``.
    reading : dict, optional
        Axis options this value was computed under; missing axes are ``"*"``.
    index : int
        E.g. the mode number; 0 when not indexed.
    evidence : str
        What the value rests on.
    """
    reading = reading or {}
    row = {"quantity": quantity, "index": int(index)}
    for a in ALL_AXES:
        row[a] = _fmt(reading[a]) if a in reading and str(reading[a]) != ANY else ANY
    if isinstance(value, bool):
        row["value"], row["text"] = math.nan, "true" if value else "false"
    elif isinstance(value, str):
        row["value"], row["text"] = math.nan, value
    else:
        row["value"], row["text"] = float(value), ""
    row["evidence"] = evidence
    return row


def quantities_frame(rows):
    """A quantities DataFrame with the standard columns, in order."""
    return pd.DataFrame(list(rows), columns=list(QUANTITY_COLUMNS))


def read_quantities(path):
    """Read a quantities table, keeping the axis columns as text."""
    df = pd.read_csv(path, dtype={a: str for a in ALL_AXES} | {"text": str, "evidence": str},
                     keep_default_na=False, na_values={"value": ["", "nan", "NaN"]})
    return df


def select(df, reading, axes):
    """Rows of a stage table recorded under ``reading`` on ``axes`` (axis columns compared as text)."""
    from .claims.readings import axis_values
    want = axis_values({a: reading[a] for a in axes})
    mask = df.index == df.index
    for a in axes:
        mask &= (df[a].astype(str) == want[a]).to_numpy()
    return df[mask]


def read_table(path):
    """Read a stage table, keeping reading-axis columns as text (``"0"``, ``"*"``, ``"exact"``)."""
    head = pd.read_csv(path, nrows=0).columns
    return pd.read_csv(path, dtype={a: str for a in ALL_AXES if a in head})


def write_tables(tables, output):
    """Write every named output of a rule from the stage's ``tables`` dict."""
    for name in output.keys():
        write_table(tables[name], output[name])


def write_table(df, path):
    """Write a CSV atomically (:func:`replication.files.atomic_write`): a crash mid-write
    leaves no partial table at ``path``."""
    with atomic_write(path) as tmp, open(tmp, "w", newline="") as fh:
        df.to_csv(fh, index=False, float_format="%.12g")


def state_space_table(sys):
    """A state-space system as a long table (matrix, row, col, value), exact to 17 digits."""
    rows = []
    for name in "ABCD":
        M = np.atleast_2d(np.asarray(getattr(sys, name), dtype=float))
        for (i, j), v in np.ndenumerate(M):
            rows.append({"matrix": name, "row": i, "col": j, "value": repr(float(v))})
    shape = {"A": (sys.nstates, sys.nstates), "B": (sys.nstates, sys.ninputs), "C": (sys.noutputs, sys.nstates),
             "D": (sys.noutputs, sys.ninputs)}
    rows += [{"matrix": f"shape_{k}", "row": v[0], "col": v[1], "value": "0"} for k, v in shape.items()]
    return pd.DataFrame(rows)


def state_space_from_table(df):
    """Inverse of :func:`state_space_table`."""
    mats = {}
    for k in "ABCD":
        sh = df[df["matrix"] == f"shape_{k}"].iloc[0]
        M = np.zeros((int(sh["row"]), int(sh["col"])))
        for _, r in df[df["matrix"] == k].iterrows():
            M[int(r["row"]), int(r["col"])] = float(r["value"])
        mats[k] = M
    return control.ss(mats["A"], mats["B"], mats["C"], mats["D"])
