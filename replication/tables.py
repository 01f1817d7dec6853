"""Table conventions shared by the stages: the long ``quantities`` format.

One row per (quantity, index, reading): ``value`` holds numbers (NaN for
text), ``text`` holds categories and truth values, ``evidence`` says what the
number rests on (a pole, a band, a bound). Reading axes that do not affect a
row are ``"*"``.
"""

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from .claims.readings import ALL_AXES, ANY, _fmt
from .errors import TableError
from .manifests import table_problem, write_with_manifest

QUANTITY_COLUMNS = ("quantity", "index") + ALL_AXES + ("value", "text", "evidence")

#: Optional columns of a quantities table (NaN when a stage does not state them; a table without them reads
#: with NaN): ``margin``, for a truth value, the relative distance of the number it is decided from to its
#: threshold (e.g. |e / tol - 1| for "e <= tol"); ``accuracy``, the relative numerical accuracy of the method
#: that produced the value (a refined peak's location, a bisection's or an iteration's tolerance). A claim
#: row whose margin to a status boundary is within its accuracy is fragile (:mod:`replication.claims.evaluate`).
#: ``lower``, ``upper``: the value is known only to lie in this interval (a robstab margin, a mu bracket); the
#: claim is decided by the interval (:func:`replication.claims.compare.compare`, ``bracket``).
ACCURACY_COLUMNS = ("margin", "accuracy", "lower", "upper")


def quantity_row(quantity, value, reading=None, index=0, evidence="", margin=math.nan, accuracy=math.nan,
                 bracket=None):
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
    margin : float, optional
        For a truth value: the relative distance of the number it is decided from to its threshold.
    accuracy : float, optional
        Relative numerical accuracy of the method that produced the value (or the number behind it).
    bracket : (float, float), optional
        The value is known only to lie in [lower, upper] (``upper`` may be inf); ``value`` is then a
        representative point (e.g. the certified end) and the claim is decided by the interval.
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
    row["margin"], row["accuracy"] = float(margin), float(accuracy)
    lo, hi = (math.nan, math.nan) if bracket is None else (float(bracket[0]), float(bracket[1]))
    if bracket is not None and not lo <= hi:
        raise ValueError(f"quantity {quantity!r}: bracket: expected lower <= upper, got [{lo!r}, {hi!r}]")
    row["lower"], row["upper"] = lo, hi
    return row


def quantities_frame(rows):
    """A quantities DataFrame with the standard columns, in order."""
    return pd.DataFrame(list(rows), columns=list(QUANTITY_COLUMNS + ACCURACY_COLUMNS))


def read_quantities(path):
    """Read a quantities table (verified, :func:`read_table`), keeping the axis columns as text.

    Raises
    ------
    TableError
        If the table is damaged, lacks a column of :data:`QUANTITY_COLUMNS`, or holds a
        non-numeric ``value`` or ``index``.
    """
    df = read_table(path, columns=QUANTITY_COLUMNS,
                    dtype={a: str for a in ALL_AXES} | {"text": str, "evidence": str},
                    keep_default_na=False, na_values={c: ["", "nan", "NaN"] for c in ("value",) + ACCURACY_COLUMNS})
    for col in ACCURACY_COLUMNS:
        if col not in df.columns:
            df[col] = np.nan
    for col in ("value", "index") + ACCURACY_COLUMNS:
        if not pd.api.types.is_numeric_dtype(df[col]):
            raise TableError(f"table {path}: column {col!r}: expected numbers, got {df[col].dtype} "
                             f"(e.g. {df[col].iloc[0]!r})")
    return df


def select(df, reading, axes):
    """Rows of a stage table recorded under ``reading`` on ``axes`` (axis columns compared as text)."""
    from .claims.readings import axis_values
    want = axis_values({a: reading[a] for a in axes})
    mask = df.index == df.index
    for a in axes:
        mask &= (df[a].astype(str) == want[a]).to_numpy()
    return df[mask]


def read_table(path, columns=None, require_manifest=True, **read_csv):
    """Read a results table after verifying it against its manifest.

    Reading-axis columns stay text (``"0"``, ``"*"``, ``"exact"``).

    Parameters
    ----------
    path : str or Path
    columns : sequence of str, optional
        Columns the table must have.
    require_manifest : bool
        See :func:`table_problem`.
    **read_csv
        Passed to :func:`pandas.read_csv` (``dtype`` is merged with the axis columns).

    Raises
    ------
    TableError
        One line naming the table: missing, damaged, or without an expected column.
    """
    problem = table_problem(path, require_manifest)
    if problem:
        raise TableError(f"table {path}: {problem}; rerun `replicate` to rebuild it")
    head = pd.read_csv(path, nrows=0).columns
    dtype = {a: str for a in ALL_AXES if a in head} | dict(read_csv.pop("dtype", {}))
    df = pd.read_csv(path, dtype=dtype, **read_csv)
    missing = [c for c in (columns or ()) if c not in df.columns]
    if missing:
        raise TableError(f"table {path}: expected columns {list(columns)}, missing {missing}")
    return df


def write_tables(tables, output):
    """Write every named output of a rule from the stage's ``tables`` dict."""
    for name in output.keys():
        write_table(tables[name], output[name])


def write_table(df, path):
    """Write a CSV atomically and its manifest (:func:`replication.manifests.write_with_manifest`).

    A crash mid-write leaves no partial table at ``path``; the manifest
    (``.<name>.manifest.json`` beside it: rows, columns, bytes, SHA-256) is written after the
    table, so a table damaged later, or left without its manifest, is detected on read
    (:func:`read_table`) and rebuilt by ``replicate``.
    """
    with write_with_manifest(path, rows=int(len(df)), columns=[str(c) for c in df.columns]) as tmp:
        with open(tmp, "w", newline="") as fh:
            df.to_csv(fh, index=False, float_format="%.12g")


def write_json(record, path):
    """Write a JSON record atomically with a manifest, like :func:`write_table` (rows = top-level keys)."""
    with write_with_manifest(path, rows=len(record), columns=sorted(record)) as tmp:
        Path(tmp).write_text(json.dumps(record, indent=1, allow_nan=False) + "\n")


def read_json(path, keys=()):
    """Read a JSON record written by :func:`write_json`, verified against its manifest.

    Raises
    ------
    TableError
        If the file is damaged or lacks one of ``keys``.
    """
    problem = table_problem(path)
    if problem:
        raise TableError(f"record {path}: {problem}")
    record = json.loads(Path(path).read_text())
    missing = [k for k in keys if k not in record]
    if missing:
        raise TableError(f"record {path}: expected keys {list(keys)}, missing {missing}")
    return record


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
    import control                                  # lazy: the runner's table checks need none of it
    return control.ss(mats["A"], mats["B"], mats["C"], mats["D"])
