"""Root causes of the failing claims: the report's findings summary (first screen).

The causes are data (``causes.yaml`` beside this module: its header documents the format). Each cause's
sentence is filled with numbers read from the run's tables, its condition is checked against them, and
the claims it explains are declared there once. :func:`summarize_causes` returns the causes that hold,
the failing claims each explains, and the failing claims no cause explains.
"""

import math
import operator
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import yaml

from ..claims.readings import ALL_AXES, ANY, axis_values
from ..claims.registry import entry
from ..config import SAFE_LOADER

CAUSES_PATH = Path(__file__).with_name("causes.yaml")

#: Tables a fact may read besides the stages' ``quantities`` tables (``results/<stage>/<name>.csv``).
FACT_TABLES = ("mu/controllers", "plants/poles", "plants/parameters")
#: The stages whose ``quantities`` tables facts may read (the report rule's inputs).
FACT_STAGES = ("modal", "plants", "uncertainty", "controllers", "stability", "rootlocus", "mu", "timeresp",
               "pid", "synthesis", "realbox")
FAILING = ("discrepant", "contradicted")
_OPS = {"==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le, ">": operator.gt,
        ">=": operator.ge}
_REDUCE = ("min", "max", "min_positive")


class CauseError(ValueError):
    """A malformed cause, or a fact the run's tables cannot give."""


class NoFact(CauseError):
    """A fact with no row in this run (e.g. a reading the configuration does not evaluate): the cause cannot
    be stated, so it is not shown and its claims count as unexplained."""


@dataclass(frozen=True)
class Cause:
    """One root cause as declared (``causes.yaml``)."""

    id: str
    title: str
    sentence: str
    facts: dict
    holds: tuple
    explains: tuple
    evidence: dict


@dataclass(frozen=True)
class CauseFinding:
    """A cause evaluated on one run.

    Attributes
    ----------
    cause : Cause
    text : str
        The sentence with the run's numbers.
    holds : bool
        Whether every condition holds (a cause that does not hold is not shown as a finding).
    failing : tuple of str
        The explained claims that fail (literal or best status discrepant or contradicted).
    others : tuple of str
        The explained claims that do not fail (the cause bears on them).
    """

    cause: Cause
    text: str
    holds: bool
    failing: tuple
    others: tuple


def table_name(spec):
    """The results path of a fact's ``table`` (``"mu"`` -> ``results/mu/quantities.csv``)."""
    t = spec["table"]
    return f"results/{t}/quantities.csv" if "/" not in t else f"results/{t}.csv"


def fact_table_paths():
    """Every results table a fact may read (the report rule lists them as inputs)."""
    return [f"results/{s}/quantities.csv" for s in FACT_STAGES] + [f"results/{t}.csv" for t in FACT_TABLES]


def load_causes(path=CAUSES_PATH, registry=None):
    """Parse and check ``causes.yaml``.

    Raises
    ------
    CauseError
        One line naming the cause and the field: unknown fields, a placeholder without a fact, a table that
        is not allowed, a claim id the registry does not have, an unknown operator.
    """
    raw = yaml.load(Path(path).read_text(encoding="utf-8"), Loader=SAFE_LOADER)
    if not isinstance(raw, dict) or not isinstance(raw.get("causes"), list):
        raise CauseError(f"{path}: expected a mapping with a list 'causes'")
    from ..claims.registry import load_registry
    ids = {e.id for e in (registry if registry is not None else load_registry())}
    out, seen = [], set()
    fields = {"id", "title", "sentence", "facts", "holds", "explains", "evidence"}
    for c in raw["causes"]:
        cid = c.get("id", "<no id>") if isinstance(c, dict) else "<not a mapping>"
        if not isinstance(c, dict) or set(c) != fields:
            raise CauseError(f"cause {cid!r}: expected the fields {sorted(fields)}, got "
                             f"{sorted(c) if isinstance(c, dict) else type(c).__name__}")
        if cid in seen:
            raise CauseError(f"cause {cid!r}: duplicate id")
        seen.add(cid)
        facts = c["facts"]
        for name, spec in facts.items():
            if "registry" in spec:
                if spec["registry"] not in ids:
                    raise CauseError(f"cause {cid!r}: fact {name!r}: expected a registry claim id, got "
                                     f"{spec['registry']!r}")
                continue
            t = spec.get("table")
            if t not in FACT_STAGES and t not in FACT_TABLES:
                raise CauseError(f"cause {cid!r}: fact {name!r}: table: expected one of "
                                 f"{list(FACT_STAGES) + list(FACT_TABLES)}, got {t!r}")
            if spec.get("reduce") not in (None,) + _REDUCE:
                raise CauseError(f"cause {cid!r}: fact {name!r}: reduce: expected one of {_REDUCE}, got "
                                 f"{spec.get('reduce')!r}")
        for h in c["holds"]:
            if h.get("fact") not in facts or h.get("op") not in _OPS:
                raise CauseError(f"cause {cid!r}: holds: expected a fact of {sorted(facts)} and an op of "
                                 f"{sorted(_OPS)}, got {h!r}")
        bad = [x for x in c["explains"] if x not in ids]
        if bad:
            raise CauseError(f"cause {cid!r}: explains: not registry claims: {bad}")
        try:
            c["sentence"].format(**{k: "" for k in facts})
        except (KeyError, IndexError) as err:
            raise CauseError(f"cause {cid!r}: sentence: placeholder {err} has no fact") from None
        out.append(Cause(cid, c["title"], c["sentence"], dict(facts), tuple(c["holds"]), tuple(c["explains"]),
                         dict(c["evidence"])))
    return out


def _literal_rows(df, readings, where):
    """Rows of ``df`` matching ``where``; reading axes not in ``where`` at "*" or their first option."""
    mask = pd.Series(True, index=df.index)
    for col, want in where.items():
        if col not in df.columns:
            raise CauseError(f"column {col!r} is not in the table (columns {list(df.columns)})")
        if want == "any":
            continue
        vals = df[col]
        mask &= (vals.astype(str) == str(want)) if col != "index" else (pd.to_numeric(vals) == int(want))
    for a in ALL_AXES:
        if a in where or a not in df.columns:
            continue
        first = axis_values({a: readings[a][0]})[a] if a in readings else ANY
        mask &= df[a].astype(str).isin([ANY, first])
    return df[mask]


def fact_value(spec, tables, readings, registry=None):
    """The value of one fact (a number or a text) from ``tables`` (results path -> DataFrame)."""
    if "registry" in spec:
        return str(entry(spec["registry"], registry).published)     # as printed, without its unit
    path = table_name(spec)
    if path not in tables:
        raise CauseError(f"fact: table {path} was not given to the report")
    rows = _literal_rows(tables[path], readings, spec.get("where", {}))
    col = spec.get("column")
    if col is None:
        col = "value"
        if len(rows) and "text" in rows and rows["value"].isna().all() and rows["text"].fillna("").ne("").any():
            col = "text"
    if col not in rows.columns:
        raise CauseError(f"fact: {path} has no column {col!r}")
    vals = rows[col]
    red = spec.get("reduce")
    if len(vals) == 0:
        raise NoFact(f"fact: {path} where {spec.get('where', {})}: no row at the literal reading in this run")
    if red is None:
        if len(vals) != 1:
            raise CauseError(f"fact: {path} where {spec.get('where', {})}: expected one row at the literal "
                             f"reading, got {len(vals)}")
        v = vals.iloc[0]
    else:
        num = pd.to_numeric(vals, errors="coerce")
        num = num[num > 0] if red == "min_positive" else num
        if num.dropna().empty:
            raise CauseError(f"fact: {path} where {spec.get('where', {})}: no number to reduce")
        v = float(num.min() if red in ("min", "min_positive") else num.max())
    if isinstance(v, (bool,)) or type(v).__name__ == "bool_":
        return "true" if bool(v) else "false"          # a truth value read back from CSV as a bool
    try:
        return float(v)
    except (TypeError, ValueError):
        return str(v)


def _as_number(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def _holds(cond, values):
    a = values[cond["fact"]]
    b = cond["than"]
    b = values[b] if isinstance(b, str) and b in values else b
    na, nb = _as_number(a), _as_number(b)
    if na is not None and nb is not None:
        return bool(_OPS[cond["op"]](na, nb))
    return bool(_OPS[cond["op"]](str(a).strip().lower(), str(b).strip().lower()))


def _shown(v, spec):
    fmt = spec.get("format")
    if fmt and isinstance(v, float) and math.isfinite(v):
        return format(v, fmt)
    return str(v)


def failing_claims(verdicts):
    """Ids of the claims whose literal or best status is discrepant or contradicted, in verdict order."""
    v = verdicts
    mask = v["literal_status"].isin(FAILING) | v["best_status"].isin(FAILING)
    return list(v.loc[mask, "id"])


def summarize_causes(causes, tables, readings, verdicts, registry=None):
    """Evaluate every cause on a run.

    Parameters
    ----------
    causes : sequence of Cause
    tables : dict
        Results path (``results/mu/quantities.csv``) -> DataFrame, every table a fact names.
    readings : dict
        The configured readings (the first option of each axis is the literal reading).
    verdicts : pandas.DataFrame
        ``results/verdicts.csv``.

    Returns
    -------
    (list of CauseFinding, list of str)
        The findings (those whose condition holds first, in file order) and the failing claims that no
        holding cause explains. A cause with a fact that has no row in this run (:class:`NoFact`) does not
        hold; its text says which fact.

    Raises
    ------
    CauseError
        A fact whose table was not given, or with several rows where one is expected (a malformed cause).
    """
    failing = failing_claims(verdicts)
    out = []
    for c in causes:
        values, absent = {}, None
        for name, spec in c.facts.items():
            try:
                values[name] = fact_value(spec, tables, readings, registry)
            except NoFact as err:
                absent = f"cause {c.id!r} cannot be stated in this run: fact {name!r}: {err}"
                break
            except CauseError as err:
                raise CauseError(f"cause {c.id!r}: fact {name!r}: {err}") from None
        if absent:
            out.append(CauseFinding(c, absent, False, (), tuple(c.explains)))
            continue
        ok = all(_holds(h, values) for h in c.holds)
        text = c.sentence.format(**{k: _shown(v, c.facts[k]) for k, v in values.items()})
        out.append(CauseFinding(c, text, ok, tuple(x for x in c.explains if x in failing),
                                tuple(x for x in c.explains if x not in failing)))
    explained = {x for f in out if f.holds for x in f.failing}
    return [f for f in out if f.holds] + [f for f in out if not f.holds], [x for x in failing if x not in explained]
