"""Evaluate every registry claim against the stage tables: ``results/claims.csv``.

One row per claim and reading. A claim is evaluated under every reading its
stage recorded for its quantity (see :mod:`replication.readings`); the status
of each row comes from :func:`replication.compare.compare`.
"""

import math

import numpy as np
import pandas as pd

from .compare import DEFAULT_REL_TOL, UNDEFINED, UNSTABLE, compare, decision_margin
from .readings import ALL_AXES, ANY, label, literal_mask

CLAIM_COLUMNS = ("id", "location", "quantity", "reading", "published", "replicated", "unit",
                 "status", "rule", "kind", "stage", "abs_error", "rel_error", "reason",
                 "evidence", "note", "margin", "accuracy", "fragile") + ALL_AXES


#: Relative accuracy assumed for a value whose stage states none: a direct computation in double precision
#: (a closed form, a root, the eigenvalues or a linear solve of well-conditioned data). Stages that iterate,
#: optimise, search or sample state their own (``accuracy`` of :func:`replication.tables.quantity_row`).
DEFAULT_ACCURACY = 1e-9


def fragility(entry, value, status, quantity_row, rel_tol, bracket=None):
    """(margin, accuracy, fragile) of one claim row.

    ``margin`` is the relative distance from the status boundary: computed from the value for the numeric
    rules (:func:`replication.claims.compare.decision_margin`), the stage's own ``margin`` for truth values
    and categories; ``accuracy`` is the stage's stated relative accuracy of the method. The row is fragile
    when both are known and margin <= accuracy: rounding within the method's accuracy could change its
    status (:data:`DEFAULT_ACCURACY` when the stage states none but the margin is known). Rows that are not
    determinable or pending have no margin; a row decided by an interval ``bracket`` has the margin of its
    nearer end."""
    if status in ("not-determinable", "pending"):
        return math.nan, math.nan, False
    if bracket is not None:
        m = min(decision_margin(entry.published, float(b), entry.rule, rel_tol) for b in bracket)
    else:
        m = decision_margin(entry.published, value, entry.rule, rel_tol)
    if math.isnan(m):
        m = _num(quantity_row.get("margin", math.nan))
    acc = _num(quantity_row.get("accuracy", math.nan))
    if math.isnan(acc) and math.isfinite(m):
        acc = DEFAULT_ACCURACY
    return m, acc, bool(math.isfinite(m) and math.isfinite(acc) and m <= acc)


def n_fragile(rows):
    """How many of the claim rows ``rows`` are fragile (the ``fragile`` column as written or read back from
    CSV: a bool or its text; 0 without the column)."""
    if "fragile" not in rows:
        return 0
    return int(rows["fragile"].map(lambda x: str(x).lower() == "true").sum())


def _num(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return math.nan
    return x


def _bracket(row):
    """(lower, upper) of a quantity row known only as an interval, else None."""
    lo, hi = _num(row.get("lower", math.nan)), _num(row.get("upper", math.nan))
    return None if math.isnan(lo) or math.isnan(hi) else (lo, hi)


def _replicated_value(row, rule):
    if row["text"] in (UNDEFINED, UNSTABLE):
        return row["text"]
    if rule in ("digits", "at_most", "below"):
        v = row["value"]
        if isinstance(v, float) and math.isnan(v):
            raise ValueError(f"quantity {row['quantity']!r}: expected a number, got text {row['text']!r}")
        return float(v)
    return row["text"]


def _row(entry, reading_axes, comparison, evidence, fragile=(math.nan, math.nan, False)):
    axes = {a: reading_axes.get(a, ANY) for a in ALL_AXES}
    return {"id": entry.id, "location": entry.location, "quantity": entry.quantity,
            "reading": label(axes), "published": "" if entry.published is None else entry.published,
            "replicated": comparison.replicated, "unit": entry.unit, "status": comparison.status,
            "rule": entry.rule, "kind": entry.kind, "stage": entry.stage or "",
            "abs_error": comparison.abs_error, "rel_error": comparison.rel_error,
            "reason": comparison.reason, "evidence": evidence,
            "note": entry.missing or entry.note or "", "margin": fragile[0], "accuracy": fragile[1],
            "fragile": bool(fragile[2]), **axes}


def merge_extensions(quantities, extends):
    """Add the rows of extension stages to the stages whose claims they evaluate.

    Parameters
    ----------
    quantities : dict
        Stage name -> quantities DataFrame.
    extends : dict
        Extension stage -> the stages it adds rows to (:data:`replication.stages.EXTENDS`): a row
        goes to a target when the target's table has its quantity.

    Returns
    -------
    dict
        A new mapping; the input tables are not modified.
    """
    out = dict(quantities)
    for src, targets in extends.items():
        if src not in quantities:
            continue
        extra = quantities[src]
        for t in targets:
            if t in out:
                add = extra[extra["quantity"].isin(set(out[t]["quantity"]))]
                out[t] = pd.concat([out[t], add], ignore_index=True)
    return out


def evaluate_claims(registry, quantities, rel_tol=DEFAULT_REL_TOL):
    """Compare every non-input registry entry with the replicated quantities.

    Parameters
    ----------
    registry : sequence of replication.registry.Entry
    quantities : dict
        Stage name -> that stage's quantities DataFrame; a stage absent here
        does not exist yet and its claims are ``pending``.
    rel_tol : float
        Default relative tolerance of the ``close`` status.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`CLAIM_COLUMNS`.

    Raises
    ------
    ValueError
        If an existing stage has no row for a claim's quantity (a registry or
        stage error, never silently pending).
    """
    rows = []
    for e in registry:
        if e.is_input:
            continue
        tol = e.tolerance or rel_tol
        table = quantities.get(e.stage)
        if table is None:
            rows.append(_row(e, {}, compare(e.published, None, e.rule, tol, available=False, stage=e.stage), ""))
            continue
        index = int(e.replicated.get("index", 0))
        sel = table[(table["quantity"] == e.replicated["quantity"]) & (table["index"] == index)]
        if sel.empty:
            raise ValueError(f"claim {e.id!r}: stage {e.stage!r} has no quantity "
                             f"{e.replicated['quantity']!r} with index {index}")
        for _, q in sel.iterrows():
            reading = {a: str(q[a]) for a in ALL_AXES}
            br = _bracket(q) if e.published is not None and e.rule in ("digits", "at_most", "below") else None
            value = _replicated_value(q, e.rule) if e.published is not None else (
                q["value"] if q["text"] == "" else q["text"])
            br = None if isinstance(value, str) else br
            if e.published is None:
                c = compare(None, value, e.rule, tol)
                c = type(c)(c.status, f"{value:g}" if isinstance(value, float) else str(value),
                            reason="the paper does not give this value; shown is the project's choice")
            else:
                c = compare(e.published, value, e.rule, tol, bracket=br)
            rows.append(_row(e, reading, c, q["evidence"], fragility(e, value, c.status, q, tol, br)))
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))


def literal_rows(claims, baseline_reading):
    """The row of each claim under the literal reading (first option of every axis).

    A row matches when each of its axes is ``"*"`` or the baseline option.
    """
    return claims[literal_mask(claims, baseline_reading)].drop_duplicates("id")


def status_counts(claims):
    """Counts of each status (all six, zeros included) in ``claims``."""
    from .compare import STATUSES
    counts = claims["status"].value_counts()
    return {s: int(counts.get(s, 0)) for s in STATUSES}


#: Columns of ``results/verdicts.csv``: one row per claim across its readings.
VERDICT_COLUMNS = ("id", "location", "literal_status", "best_status", "best_reading", "worst_status",
                   "worst_reading", "n_readings", "n_determined", "flipped_by", "n_fragile")


def _flipping_axes(rows):
    """Axes a such that two rows with different statuses differ in a alone: in no other axis where both
    rows have an option ("*", an axis that does not apply to a row, matches any option)."""
    vals = rows[list(ALL_AXES)].astype(str).to_numpy()
    status = rows["status"].to_numpy()
    flips = np.zeros(len(ALL_AXES), dtype=bool)
    for i in range(len(rows) - 1):
        other = vals[i + 1:]
        differ = (other != vals[i]) & (other != ANY) & (vals[i] != ANY)
        single = (differ.sum(axis=1) == 1) & (status[i + 1:] != status[i])
        flips |= differ[single].any(axis=0)
    return [a for a, f in zip(ALL_AXES, flips) if f]


def verdicts(claims, baseline_reading):
    """One verdict per claim across every reading it was evaluated under (``results/verdicts.csv``).

    ``best_status`` is the most favourable status of the claim's rows in the order of
    :data:`replication.claims.compare.STATUSES` (reproduced > close > discrepant > contradicted >
    not-determinable > pending), ``worst_status`` the least; ``best_reading`` and ``worst_reading``
    name the first row (in claims order) that has it. ``literal_status`` is the status under the
    literal reading (:func:`literal_rows`). ``n_determined`` counts the rows whose status is neither
    not-determinable nor pending. ``flipped_by`` lists the axes that alone change the status: two rows
    with different statuses that differ in that axis and in no other axis both rows have ("*", an axis
    that does not apply, matches any option), "; "-separated. ``n_fragile`` counts the rows whose status is
    within the method's accuracy of changing (:func:`fragility`).

    Parameters
    ----------
    claims : pandas.DataFrame
        Rows of :func:`evaluate_claims` (with the axis columns).
    baseline_reading : dict
        The literal reading (:func:`replication.claims.readings.baseline`).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`VERDICT_COLUMNS`, claims in registry order.

    Raises
    ------
    ValueError
        If a claim has no row under the literal reading.
    """
    from .compare import STATUSES, status_rank
    rank = {s: status_rank(s) for s in STATUSES}
    literal = literal_rows(claims, baseline_reading).set_index("id")["status"]
    out = []
    for cid, rows in claims.groupby("id", sort=False):
        if cid not in literal.index:
            raise ValueError(f"verdicts: claim {cid!r} has no row under the literal reading")
        r = rows["status"].map(rank)
        if r.isna().any():
            bad = rows.loc[r.isna(), "status"].iloc[0]
            raise ValueError(f"verdicts: claim {cid!r}: expected a status in {STATUSES}, got {bad!r}")
        best, worst = rows.loc[r.idxmin()], rows.loc[r.idxmax()]
        out.append({"id": cid, "location": rows["location"].iloc[0], "literal_status": literal[cid],
                    "best_status": best["status"], "best_reading": best["reading"],
                    "worst_status": worst["status"], "worst_reading": worst["reading"],
                    "n_readings": len(rows),
                    "n_determined": int((~rows["status"].isin(["not-determinable", "pending"])).sum()),
                    "flipped_by": "; ".join(_flipping_axes(rows)),
                    "n_fragile": n_fragile(rows)})
    return pd.DataFrame(out, columns=list(VERDICT_COLUMNS))
