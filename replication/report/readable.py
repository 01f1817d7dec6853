"""Every number readable: the report's labels for identifiers (``labels.yaml``) and its cell formatting.

No raw ``nan``, ``inf`` or overflowed number reaches a reader: a missing value is "—", an infinite one "∞"
(or "unstable" where the row's loop is unstable, which the caller knows), a diverging simulation's number
beyond :data:`DIVERGED` "diverges"; integers print as integers; identifiers print as their label.
"""

import html
import math
from functools import lru_cache
from pathlib import Path

import yaml

from ..config import SAFE_LOADER

LABELS_PATH = Path(__file__).with_name("labels.yaml")
#: A magnitude no physical quantity of this arm reaches: the number of a diverging simulation.
DIVERGED = 1e12
MISSING = "—"


@lru_cache(maxsize=None)
def labels(path=LABELS_PATH):
    """{identifier: {"label", "unit", "description"}} from ``labels.yaml``.

    Raises
    ------
    ValueError
        An entry without the three fields.
    """
    raw = yaml.load(Path(path).read_text(encoding="utf-8"), Loader=SAFE_LOADER)["names"]
    for k, v in raw.items():
        if not isinstance(v, dict) or set(v) != {"label", "unit", "description"}:
            raise ValueError(f"{path}: name {k!r}: expected label, unit and description, got {v!r}")
    return raw


def label(name):
    """The label of ``name`` (the name itself when it is not an identifier of the table)."""
    return labels().get(str(name), {}).get("label", str(name))


def heading(name):
    """A column heading: the label with its unit, e.g. ``"peak torque [N m]"``."""
    rec = labels().get(str(name))
    if rec is None:
        return str(name)
    return rec["label"] + (f" [{rec['unit']}]" if rec["unit"] not in ("", "-") else "")


def readable(value, digits=4):
    """One value as a reader sees it (see the module docstring); text is returned unchanged but for
    ``nan``/``inf`` spelled as text and the booleans."""
    if value is None:
        return MISSING
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, str):
        t = value.strip()
        low = t.lower()
        if low in ("", "nan", "none"):
            return MISSING
        if low in ("inf", "+inf", "infinity"):
            return "∞"
        if low == "-inf":
            return "−∞"
        if low in ("true", "false"):
            return "yes" if low == "true" else "no"
        if low == "unstable loop":                 # replication.claims.compare.UNSTABLE
            return "unstable"
        try:
            return readable(float(t), digits) if _looks_numeric(t) else value
        except ValueError:
            return value
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(v):
        return MISSING
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    if abs(v) >= DIVERGED:
        return "diverges"
    if v.is_integer() and abs(v) < 1e9:
        return str(int(v))
    return f"{v:.{digits}g}"


def _looks_numeric(t):
    try:
        float(t)
    except ValueError:
        return False
    return True


NAME_COLUMNS = ("controller", "design", "quantity")


def html_table(df, unstable=None, name_columns=NAME_COLUMNS, tooltips=True):
    """A DataFrame as an escaped HTML table: column headings labelled with units, cells readable
    (:func:`readable`), identifiers in ``name_columns`` replaced by their labels.

    Parameters
    ----------
    unstable : sequence of bool, optional
        Per row: the row's loop is unstable, so an infinite or missing number there reads "unstable".
    """
    def th(c):
        rec = labels().get(str(c))
        title = f' title="{html.escape(rec["description"])}"' if rec and tooltips else ""
        return f"<th{title}>{html.escape(heading(c))}</th>"

    head = "".join(th(c) for c in df.columns)
    body = []
    for i, row in enumerate(df.itertuples(index=False)):
        cells = []
        for c, v in zip(df.columns, row):
            shown = readable(v)
            if unstable is not None and unstable[i] and shown in ("∞", MISSING, "diverges"):
                shown = "unstable"
            if c in name_columns and isinstance(v, str):
                shown = label(v)
            cells.append(f"<td>{html.escape(shown)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"
