"""``replicate diff``: claims of a run against the paper, another run or a baseline.

A side is ``"paper"`` (the published values), a results directory (holding
``claims.csv``), a ``claims.csv`` file, a JSON baseline, or — resolved by the
command line — a git revision built in a temporary worktree. Rows are matched on
(id, reading).

The rule (what counts as *moved*, the exit status 1 of ``replicate diff``):

- a row's status changed, in either direction, or the row is new or absent;
- a replicated value moved beyond its printed digits: for a ``digits`` claim
  whose published value prints ``d`` decimals, by half a unit of the last
  printed digit or more (``|b - a| >= 0.5 * 10**-d``, the precision the status
  rule compares at); for any other numeric value (bounds, scientific notation,
  values the paper does not give), by more than ``rtol`` relative
  (``|b - a| > rtol * max(|a|, |b|)``; equal infinities do not move); a
  non-numeric value moved when its text changed.

A change is *worse* when the status moves up :data:`SEVERITY`, or a row of A is
missing from B; ``--fail-on worse`` exits 1 only then. Against the paper nothing
moves: the diff lists each row beside its published value.
"""

import json
import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .registry import load_registry, printed_decimals

#: Order of statuses from best to worst; not-determinable and pending rank together.
SEVERITY = {"reproduced": 0, "close": 1, "not-determinable": 2, "pending": 2, "discrepant": 3, "contradicted": 4}
BASELINE_COLUMNS = ["id", "location", "reading", "published", "replicated", "status"]
DIFF_COLUMNS = ["id", "location", "reading", "A", "B", "change", "status"]
#: Relative tolerance for values without printed digits (bounds are shown to 4 significant digits).
DEFAULT_RTOL = 1e-3


def read_claims(source, require_manifest=False):
    """Claims of one side as a DataFrame with :data:`BASELINE_COLUMNS`.

    Parameters
    ----------
    source : str or Path
        A results directory, a ``claims.csv`` file or a JSON baseline.
    require_manifest : bool
        A ``claims.csv`` must match the manifest its writer left (``./results``); when False
        a table without one (a run of an older revision) is accepted, a damaged one never.

    Raises
    ------
    FileNotFoundError
        If no claims are found at ``source``.
    ValueError
        If the file is damaged, not a claims table, empty, or repeats an (id, reading) row.
    """
    path = Path(source)
    if path.is_dir():
        path = path / "claims.csv"
    if not path.is_file():
        raise FileNotFoundError(f"diff: expected a results directory, claims.csv or JSON baseline, got {str(source)!r}")
    from ..errors import TableError
    from ..tables import read_table
    try:
        if path.suffix == ".json":
            df = pd.DataFrame(json.loads(path.read_text()))
        else:
            df = read_table(path, require_manifest=require_manifest, dtype={"published": str, "replicated": str},
                            keep_default_na=False)
    except TableError as exc:
        raise ValueError(f"diff: {exc}") from None
    except (ValueError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        raise ValueError(f"diff: {path} is not a claims table or JSON baseline ({str(exc).splitlines()[0]})") from None
    missing = set(BASELINE_COLUMNS) - set(df.columns)
    if missing:
        raise ValueError(f"diff: {path} lacks columns {sorted(missing)}")
    if df.empty:
        raise ValueError(f"diff: {path} has no claims")
    dup = df[df.duplicated(["id", "reading"], keep=False)]
    if not dup.empty:
        first = dup.iloc[0]
        raise ValueError(f"diff: {path} repeats {dup[['id', 'reading']].drop_duplicates().shape[0]} (id, reading) "
                         f"rows, e.g. {first['id']!r} under {first['reading']!r}")
    return df[BASELINE_COLUMNS].astype(str)


def paper_side(registry=None):
    """The paper as a side: one row per compared claim, its printed value, status ``published``."""
    rows = [{"id": e.id, "location": e.location, "reading": "—", "published": e.published or "not given",
             "replicated": e.published or "not given", "status": "published"}
            for e in (registry or load_registry()) if not e.is_input]
    return pd.DataFrame(rows, columns=BASELINE_COLUMNS)


@dataclass(frozen=True)
class DiffResult:
    """Rows of a diff and their counts.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per (id, reading) with :data:`DIFF_COLUMNS`.
    worse : int
        Rows whose status got worse, or that B lacks.
    changed : int
        Rows whose status changed (either direction, new or absent rows included).
    moved : int
        Rows whose status is unchanged but whose value moved (see the module rule).
    """

    table: pd.DataFrame
    worse: int
    changed: int
    moved: int = 0

    def exit_code(self, fail_on="any"):
        """1 when anything moved (``"any"``) or when a claim got worse (``"worse"``), else 0."""
        if fail_on not in ("any", "worse"):
            raise ValueError(f"fail_on: expected 'any' or 'worse', got {fail_on!r}")
        if fail_on == "worse":
            return 1 if self.worse else 0
        return 1 if (self.changed or self.moved) else 0


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _interval(text):
    """(lower, upper) of an interval as ``compare`` shows it (``"[0.0028, 1.336]"``, ``"[0.75, unbounded)"``),
    else None."""
    t = str(text).strip()
    if not t.startswith("["):
        return None
    body = t[1:].rstrip("])")
    parts = [x.strip() for x in body.split(",")]
    if len(parts) != 2:
        return None
    lo, hi = _number(parts[0]), (math.inf if parts[1] == "unbounded" else _number(parts[1]))
    return None if lo is None or hi is None else (lo, hi)


def value_moved(a, b, published, rule, rtol=DEFAULT_RTOL):
    """Whether replicated value ``b`` moved from ``a`` beyond its printed digits (module rule).

    Parameters
    ----------
    a, b : str
        The two replicated values as shown in ``claims.csv``.
    published : str
        The published value of the row (sets the digits of a ``digits`` claim).
    rule : str or None
        The registry rule of the claim (None when unknown).
    rtol : float
        Relative tolerance for numeric values without printed digits.
    """
    ia, ib = _interval(a), _interval(b)
    if ia is not None and ib is not None:        # an interval moved when either end moved (the same rule)
        return any(value_moved(repr(x), repr(y), published, rule, rtol) for x, y in zip(ia, ib))
    fa, fb = _number(a), _number(b)
    if fa is None or fb is None:
        return a != b
    if math.isnan(fa) or math.isnan(fb):
        return math.isnan(fa) != math.isnan(fb)
    if math.isinf(fa) or math.isinf(fb):
        return fa != fb
    if rule == "digits":
        try:
            decimals = printed_decimals(published)
        except ValueError:
            decimals = None
        if decimals is not None:
            return abs(fb - fa) >= 0.5 * 10.0 ** (-decimals) * (1 - 1e-12)
    return abs(fb - fa) > rtol * max(abs(fa), abs(fb))


def diff_claims(a, b, rtol=DEFAULT_RTOL, registry=None, a_is_paper=None):
    """Compare side ``a`` with side ``b`` (DataFrames of :data:`BASELINE_COLUMNS`).

    When ``a`` is the paper, every row of ``b`` is listed against its published value
    and nothing moves. Otherwise rows are matched on (id, reading) and judged by the
    module's rule.

    Parameters
    ----------
    a, b : pandas.DataFrame
    rtol : float
        Relative tolerance for values without printed digits.
    registry : list of Entry, optional
        Gives each claim's rule (default: the package registry).
    a_is_paper : bool, optional
        Whether ``a`` is :func:`paper_side` (default: every row of ``a`` has status
        ``published`` and ``a`` is not empty).

    Returns
    -------
    DiffResult
    """
    rows, worse, changed, moved = [], 0, 0, 0
    if a_is_paper is None:
        a_is_paper = len(a) > 0 and bool((a["status"] == "published").all())
    if a_is_paper:
        pub = a.set_index("id")["published"].to_dict()
        for _, r in b.iterrows():
            rows.append({"id": r["id"], "location": r["location"], "reading": r["reading"],
                         "A": pub.get(r["id"], ""), "B": r["replicated"], "change": "",
                         "status": f"published -> {r['status']}"})
        return DiffResult(pd.DataFrame(rows, columns=DIFF_COLUMNS), 0, 0, 0)
    rules = {e.id: e.rule for e in (registry if registry is not None else load_registry())}
    ia = a.drop_duplicates(["id", "reading"]).set_index(["id", "reading"])
    ib = b.drop_duplicates(["id", "reading"]).set_index(["id", "reading"])
    for key in list(ia.index) + [k for k in ib.index if k not in ia.index]:
        ra = ia.loc[key] if key in ia.index else None
        rb = ib.loc[key] if key in ib.index else None
        sa = ra["status"] if ra is not None else "absent"
        sb = rb["status"] if rb is not None else "absent"
        va = ra["replicated"] if ra is not None else ""
        vb = rb["replicated"] if rb is not None else ""
        if rb is None or (ra is not None and SEVERITY.get(sb, 5) > SEVERITY.get(sa, 5)):
            worse += 1
            mark = "worse"
        elif sa != sb:
            mark = "better" if ra is not None and SEVERITY.get(sb, 5) < SEVERITY.get(sa, 5) else "new"
        else:
            published = (ra if ra is not None else rb)["published"]
            mark = "moved" if value_moved(va, vb, published, rules.get(key[0]), rtol) else ""
        changed += int(sa != sb)
        moved += int(mark == "moved")
        loc = (ra if ra is not None else rb)["location"]
        rows.append({"id": key[0], "location": loc, "reading": key[1], "A": va, "B": vb,
                     "change": _change(va, vb),
                     "status": f"{sa} -> {sb}" + (f" ({mark})" if mark else "")})
    return DiffResult(pd.DataFrame(rows, columns=DIFF_COLUMNS), worse, changed, moved)


def _change(a, b):
    fa, fb = _number(a), _number(b)
    if fa is None or fb is None:
        return "" if a == b else f"{a} -> {b}"
    if fa == fb or (math.isnan(fa) and math.isnan(fb)):
        return ""
    if not (math.isfinite(fa) and math.isfinite(fb)):
        return f"{a} -> {b}"
    return f"{fb - fa:+.3g}" + (f" ({100 * (fb - fa) / abs(fa):+.2g} %)" if fa != 0 else "")


def render(result, fmt="text", only_changed=False):
    """The diff as ``text`` (aligned columns), ``md`` (Markdown table) or ``json``."""
    t = result.table
    if only_changed:
        t = t[(t["change"] != "") | t["status"].str.contains(r"\(")]
    if fmt == "json":
        return json.dumps({"worse": result.worse, "changed": result.changed, "moved": result.moved,
                           "rows": t.to_dict("records")}, indent=1)
    if fmt == "md":
        head = "| " + " | ".join(DIFF_COLUMNS) + " |\n|" + " --- |" * len(DIFF_COLUMNS) + "\n"
        body = "".join("| " + " | ".join(str(v).replace("|", "\\|") for v in r) + " |\n"
                       for r in t.itertuples(index=False))
        return head + body + f"\n{_summary(result)}\n"
    if fmt != "text":
        raise ValueError(f"--format: expected text, md or json, got {fmt!r}")
    widths = {c: min(40, max(len(c), *(len(str(v)) for v in t[c]))) if len(t) else len(c) for c in DIFF_COLUMNS}
    line = lambda vals: "  ".join(str(v)[:widths[c]].ljust(widths[c]) for c, v in zip(DIFF_COLUMNS, vals))
    return "\n".join([line(DIFF_COLUMNS)] + [line(r) for r in t.itertuples(index=False)]
                     + [_summary(result)]) + "\n"


def _summary(result):
    return f"{result.worse} worse, {result.changed} changed status, {result.moved} moved value"


def write_baseline(claims, path):
    """Write the rows of a run as a JSON baseline (sorted, stable)."""
    df = claims[BASELINE_COLUMNS].astype(str).sort_values(["id", "reading"])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(df.to_dict("records"), indent=0, ensure_ascii=False) + "\n")


VERDICT_FIELDS = ("literal_status", "best_status", "worst_status")


def _verdict_rank(status):
    """Rank of a status in the verdicts' order (:func:`replication.claims.compare.status_rank`)."""
    from .compare import status_rank
    return status_rank(status)


def read_verdicts(source):
    """The verdicts of one side (``verdicts.csv`` beside its ``claims.csv``, or ``verdicts.json`` beside a
    JSON baseline), or None when the side has none (the paper, or a run older than verdicts).

    Raises
    ------
    ValueError
        If the table exists but is damaged or lacks the verdict columns.
    """
    path = Path(source)
    if path.is_dir():
        path = path / "verdicts.csv"
    elif path.suffix == ".json":
        if path.name != "claims.json":
            return None                       # only a baseline pair claims.json + verdicts.json
        path = path.with_name("verdicts.json")
    else:
        path = path.with_name("verdicts.csv")
    if not path.is_file():
        return None
    from ..errors import TableError
    from ..tables import read_table
    try:
        df = (pd.DataFrame(json.loads(path.read_text())) if path.suffix == ".json"
              else read_table(path, keep_default_na=False))
    except (TableError, ValueError) as exc:
        raise ValueError(f"diff: {path}: {exc}") from None
    missing = {"id", *VERDICT_FIELDS} - set(df.columns)
    if missing:
        raise ValueError(f"diff: {path} lacks columns {sorted(missing)}")
    return df[["id", *VERDICT_FIELDS]].astype(str)


@dataclass(frozen=True)
class VerdictDiff:
    """Verdicts (one per claim) whose literal, best or worst status changed between two sides.

    Attributes
    ----------
    table : pandas.DataFrame
        Columns ``id, field, A, B, mark`` (``mark``: worse, better, new, absent).
    changed, worse : int
        Claims with any change; claims whose literal or best status got worse (or vanished).
    """

    table: pd.DataFrame
    changed: int
    worse: int


def diff_verdicts(a, b):
    """Compare two verdict tables (:func:`read_verdicts`) claim by claim, in the verdicts' own status
    order (:func:`_verdict_rank`, the order that defines best and worst)."""
    ia, ib = a.set_index("id"), b.set_index("id")
    rows, changed, worse = [], set(), set()
    for cid in list(ia.index) + [c for c in ib.index if c not in ia.index]:
        if cid not in ib.index or cid not in ia.index:
            mark = "absent" if cid not in ib.index else "new"
            rows.append({"id": cid, "field": "*", "A": "" if mark == "new" else "present",
                         "B": "" if mark == "absent" else "present", "mark": mark})
            changed.add(cid)
            if mark == "absent":
                worse.add(cid)
            continue
        for f in VERDICT_FIELDS:
            sa, sb = ia.loc[cid, f], ib.loc[cid, f]
            if sa == sb:
                continue
            mark = "worse" if _verdict_rank(sb) > _verdict_rank(sa) else "better"
            rows.append({"id": cid, "field": f, "A": sa, "B": sb, "mark": mark})
            changed.add(cid)
            if mark == "worse" and f != "worst_status":
                worse.add(cid)
    return VerdictDiff(pd.DataFrame(rows, columns=["id", "field", "A", "B", "mark"]), len(changed), len(worse))


def render_verdicts(vd, fmt="text"):
    """The verdict diff as a short text or Markdown section (JSON: a dict)."""
    if fmt == "json":
        return {"changed": vd.changed, "worse": vd.worse, "rows": vd.table.to_dict("records")}
    head = f"verdicts: {vd.changed} claims changed, {vd.worse} worse"
    if vd.table.empty:
        return head + "\n"
    lines = [f"  {r.id}: {r.field} {r.A} -> {r.B} ({r.mark})" for r in vd.table.itertuples(index=False)]
    if fmt == "md":
        return f"\n**{head}**\n\n" + "\n".join("- " + ln.strip() for ln in lines) + "\n"
    return head + "\n" + "\n".join(lines) + "\n"


def write_verdict_baseline(verdicts, path):
    """Write the verdicts of a run as a JSON baseline beside the claims baseline."""
    df = verdicts[["id", *VERDICT_FIELDS]].astype(str).sort_values("id")
    Path(path).write_text(json.dumps(df.to_dict("records"), indent=0, ensure_ascii=False) + "\n")
