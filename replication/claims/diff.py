"""``replicate diff``: claims of a run against the paper, another run or a baseline.

A side is ``"paper"`` (the published values), a results directory (holding
``claims.csv``), a ``claims.csv`` file, a JSON baseline, or — resolved by the
command line — a git revision built in a temporary worktree. Rows are matched on
(id, reading). A change is *worse* when the status moves up :data:`SEVERITY`, or a
row of A is missing from B.
"""

import json
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .readings import ALL_AXES
from .registry import load_registry

#: Order of statuses from best to worst; not-determinable and pending rank together.
SEVERITY = {"reproduced": 0, "close": 1, "not-determinable": 2, "pending": 2, "discrepant": 3, "contradicted": 4}
BASELINE_COLUMNS = ["id", "location", "reading", "published", "replicated", "status"]
DIFF_COLUMNS = ["id", "location", "reading", "A", "B", "change", "status"]


def read_claims(source):
    """Claims of one side as a DataFrame with :data:`BASELINE_COLUMNS`.

    Parameters
    ----------
    source : str or Path
        A results directory, a ``claims.csv`` file or a JSON baseline.

    Raises
    ------
    FileNotFoundError
        If no claims are found at ``source``.
    """
    path = Path(source)
    if path.is_dir():
        path = path / "claims.csv"
    if not path.is_file():
        raise FileNotFoundError(f"diff: expected a results directory, claims.csv or JSON baseline, got {str(source)!r}")
    if path.suffix == ".json":
        df = pd.DataFrame(json.loads(path.read_text()))
    else:
        df = pd.read_csv(path, dtype={a: str for a in ALL_AXES} | {"published": str, "replicated": str},
                         keep_default_na=False)
    missing = set(BASELINE_COLUMNS) - set(df.columns)
    if missing:
        raise ValueError(f"diff: {path} lacks columns {sorted(missing)}")
    return df[BASELINE_COLUMNS].astype(str)


def paper_side(registry=None):
    """The paper as a side: one row per compared claim, its printed value, status ``published``."""
    rows = [{"id": e.id, "location": e.location, "reading": "—", "published": e.published or "not given",
             "replicated": e.published or "not given", "status": "published"}
            for e in (registry or load_registry()) if not e.is_input]
    return pd.DataFrame(rows, columns=BASELINE_COLUMNS)


@dataclass(frozen=True)
class DiffResult:
    """Rows of a diff and whether any claim got worse."""

    table: pd.DataFrame
    worse: int
    changed: int

    @property
    def exit_code(self):
        return 1 if self.worse else 0


def diff_claims(a, b):
    """Compare side ``a`` with side ``b`` (DataFrames of :data:`BASELINE_COLUMNS`).

    When ``a`` is the paper, every row of ``b`` is listed against its published value
    and nothing counts as worse. Otherwise rows are matched on (id, reading).
    """
    rows, worse, changed = [], 0, 0
    if (a["status"] == "published").all():
        pub = a.set_index("id")["published"].to_dict()
        for _, r in b.iterrows():
            rows.append({"id": r["id"], "location": r["location"], "reading": r["reading"],
                         "A": pub.get(r["id"], ""), "B": r["replicated"], "change": "",
                         "status": f"published -> {r['status']}"})
        return DiffResult(pd.DataFrame(rows, columns=DIFF_COLUMNS), 0, 0)
    ia = a.set_index(["id", "reading"])
    ib = b.set_index(["id", "reading"])
    for key in list(ia.index) + [k for k in ib.index if k not in ia.index]:
        ra = ia.loc[key] if key in ia.index else None
        rb = ib.loc[key] if key in ib.index else None
        sa = ra["status"] if ra is not None else "absent"
        sb = rb["status"] if rb is not None else "absent"
        va = ra["replicated"] if ra is not None else ""
        vb = rb["replicated"] if rb is not None else ""
        change = _change(va, vb)
        if rb is None or (ra is not None and SEVERITY.get(sb, 5) > SEVERITY.get(sa, 5)):
            worse += 1
            mark = "worse"
        elif sa != sb:
            mark = "better" if ra is not None and SEVERITY.get(sb, 5) < SEVERITY.get(sa, 5) else "new"
        else:
            mark = ""
        changed += int(sa != sb or va != vb)
        loc = (ra if ra is not None else rb)["location"]
        rows.append({"id": key[0], "location": loc, "reading": key[1], "A": va, "B": vb, "change": change,
                     "status": f"{sa} -> {sb}" + (f" ({mark})" if mark else "")})
    return DiffResult(pd.DataFrame(rows, columns=DIFF_COLUMNS), worse, changed)


def _change(a, b):
    try:
        fa, fb = float(a), float(b)
    except ValueError:
        return "" if a == b else f"{a} -> {b}"
    if fa == fb:
        return ""
    return f"{fb - fa:+.3g}" + (f" ({100 * (fb - fa) / abs(fa):+.2g} %)" if fa not in (0.0,) and abs(fa) != float("inf") else "")


def render(result, fmt="text", only_changed=False):
    """The diff as ``text`` (aligned columns), ``md`` (Markdown table) or ``json``."""
    t = result.table
    if only_changed:
        t = t[(t["change"] != "") | t["status"].str.contains(r"\(")]
    if fmt == "json":
        return json.dumps({"worse": result.worse, "changed": result.changed, "rows": t.to_dict("records")}, indent=1)
    if fmt == "md":
        head = "| " + " | ".join(DIFF_COLUMNS) + " |\n|" + " --- |" * len(DIFF_COLUMNS) + "\n"
        body = "".join("| " + " | ".join(str(v).replace("|", "\\|") for v in r) + " |\n"
                       for r in t.itertuples(index=False))
        return head + body + f"\n{result.worse} worse, {result.changed} changed\n"
    if fmt != "text":
        raise ValueError(f"--format: expected text, md or json, got {fmt!r}")
    widths = {c: min(40, max(len(c), *(len(str(v)) for v in t[c]))) if len(t) else len(c) for c in DIFF_COLUMNS}
    line = lambda vals: "  ".join(str(v)[:widths[c]].ljust(widths[c]) for c, v in zip(DIFF_COLUMNS, vals))
    return "\n".join([line(DIFF_COLUMNS)] + [line(r) for r in t.itertuples(index=False)]
                     + [f"{result.worse} worse, {result.changed} changed"]) + "\n"


def write_baseline(claims, path):
    """Write the rows of a run as a JSON baseline (sorted, stable)."""
    df = claims[BASELINE_COLUMNS].astype(str).sort_values(["id", "reading"])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(df.to_dict("records"), indent=0, ensure_ascii=False) + "\n")
