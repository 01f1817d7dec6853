"""The HTML report (``report/index.html``): scoreboard, claims, figures,
readings and provenance, rendered with jinja2 from the claims table."""

import base64
import hashlib
import re
import datetime as _dt
import importlib.metadata as _md
import platform
import subprocess
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd
import yaml

from ..claims.evaluate import VERDICT_COLUMNS, literal_rows, n_fragile, status_counts, verdicts as claim_verdicts
from ..claims.compare import STATUSES
from ..claims.readings import AXES, ALL_AXES, ANY, baseline, literal_mask, option_text
from ..claims.registry import load_figures, printed
from ..manifests import read_verified
from .causes import load_causes, summarize_causes
from .readable import heading, html_table, label, labels, readable

TEMPLATE_DIR = Path(__file__).with_name("templates")
PACKAGES = ("numpy", "scipy", "control", "slycot", "matplotlib", "pandas", "jinja2", "snakemake")

def versions():
    """Installed versions of the packages the replication depends on."""
    out = {"python": platform.python_version()}
    for p in PACKAGES:
        try:
            out[p] = _md.version(p)
        except _md.PackageNotFoundError:
            out[p] = "not installed"
    return out


def git_commit(path="."):
    """The commit of the working tree at ``path`` (with ``-dirty``), or ``"unknown"``."""
    try:
        rev = subprocess.run(["git", "-C", str(path), "rev-parse", "HEAD"], capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(path), "status", "--porcelain", "--", "replication",
                                "workflow", "Snakefile", "config"], capture_output=True, text=True).stdout
        return rev + ("-dirty" if dirty.strip() else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def figure_data_uri(path):
    """The PNG at ``path`` as a ``data:`` URI for the report, after verifying it against its manifest.

    Raises
    ------
    replication.errors.OutputError
        One line naming the figure when it is missing, has no manifest or does not match it
        (:func:`replication.manifests.read_verified`): a damaged figure is never embedded.
    """
    data = read_verified(path, kind="figure")
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def axis_effects(claims, config):
    """For each axis, the claims whose status differs between its options.

    Returns
    -------
    dict
        axis -> list of (claim id, {option: sorted statuses}).
    """
    out = {}
    for a in ALL_AXES:
        effects = []
        rows = claims[claims[a].astype(str) != ANY]
        for cid, grp in rows.groupby("id", sort=False):
            by_opt = {o: sorted(set(g["status"])) for o, g in grp.groupby(a)}
            if len(by_opt) > 1 and len({tuple(v) for v in by_opt.values()}) > 1:
                effects.append((cid, by_opt))
        out[a] = effects
    return out


def figure_claims(key, registry):
    """Ids of the registry claims whose location names the figure of ``key`` ("fig10" -> "Fig. 10")."""
    m = re.match(r"fig(\d+)", key)
    if not m:
        return []
    n = int(m.group(1))
    pat = re.compile(r"Figs?\. (\d+)(?:-(\d+))?")
    out = []
    for e in registry:
        if e.is_input:
            continue
        for a, b in pat.findall(e.location):
            lo, hi = int(a), int(b or a)
            if lo <= n <= hi:
                out.append(e.id)
                break
    return out


#: Which part of the paper a claim belongs to, by the stage that computes it (the headline counts).
PARTS = {"model arithmetic": ("modal", "plants"),
         "analysis": ("uncertainty", "controllers", "stability", "rootlocus", "mu", "realbox"),
         "design and performance": ("synthesis", "timeresp", "pid", "montecarlo", "redesign")}


def part_of(stage):
    """The part of the paper (a key of :data:`PARTS`) of a claim computed by ``stage``."""
    for part, stages in PARTS.items():
        if stage in stages:
            return part
    raise ValueError(f"stage: expected one of {[s for v in PARTS.values() for s in v]}, got {stage!r}")


def part_counts(registry, verdicts, literal=None):
    """Status counts per part of the paper, under the literal reading and at each claim's best reading, with
    the claims that share one computation.

    Parameters
    ----------
    literal : pandas.DataFrame, optional
        The claims' literal rows (:func:`replication.claims.evaluate.literal_rows`): claims of one part whose
        literal evidence is the same text rest on one computation (or one reason, e.g. a loop without an
        angle), and are listed as shared.

    Returns
    -------
    list of dict
        ``part``, ``counts`` and ``best`` (status -> n), ``n``, ``shared_groups`` (list of (claim ids, evidence)).
    """
    lit = dict(zip(verdicts["id"], verdicts["literal_status"]))
    best = dict(zip(verdicts["id"], verdicts["best_status"])) if "best_status" in verdicts else lit
    ev = {} if literal is None else dict(zip(literal["id"], literal["evidence"].astype(str)))
    out = []
    for part in PARTS:
        entries = [e for e in registry if not e.is_input and e.stage and part_of(e.stage) == part]
        counts, bests = {s: 0 for s in STATUSES}, {s: 0 for s in STATUSES}
        for e in entries:
            counts[lit.get(e.id, "pending")] += 1
            bests[best.get(e.id, "pending")] += 1
        by_ev = {}
        for e in entries:
            if ev.get(e.id, "").strip():
                by_ev.setdefault(ev[e.id], []).append(e.id)
        out.append({"part": part, "counts": counts, "best": bests, "n": len(entries),
                    "shared_groups": [(ids, text) for text, ids in by_ev.items() if len(ids) > 1]})
    return out


def rescues(claims, verdicts, base):
    """For each claim that is not reproduced under the literal reading but is under some reading: which kind
    of reading rescues it.

    ``ambiguity``: some reproduced row differs from the literal reading only in axes that read the paper's own
    ambiguities; ``variation``: every reproduced row needs a model variation the paper does not make
    (:data:`replication.claims.readings.MODEL_VARIATIONS`: damping, the consistent arm, the real box, a
    fitted weight).

    Returns
    -------
    list of dict
        ``id``, ``kind`` (ambiguity or variation), ``reading`` (the first rescuing row's reading), ``axes``
        (the axes it changes from the literal reading).
    """
    from ..claims.readings import axis_kind, axis_values
    lit_opt = axis_values(base)
    out = []
    lit = dict(zip(verdicts["id"], verdicts["literal_status"]))
    for cid, rows in claims[claims["status"] == "reproduced"].groupby("id", sort=False):
        if lit.get(cid) == "reproduced":
            continue
        best = None
        for _, r in rows.iterrows():
            changed = [a for a in ALL_AXES if str(r[a]) not in (ANY, lit_opt[a])]
            kind = "variation" if any(axis_kind(a) == "variation" for a in changed) else "ambiguity"
            if best is None or (kind == "ambiguity" and best["kind"] == "variation"):
                best = {"id": cid, "kind": kind, "reading": r["reading"], "axes": changed}
        out.append(best)
    order = {c: i for i, c in enumerate(verdicts["id"])}
    return sorted(out, key=lambda d: order.get(d["id"], 0))


def verdict(counts):
    """Verdict of the literal reading from its status counts.

    ``full`` when no claim is discrepant, contradicted or pending; ``not reproduced``
    when discrepant + contradicted claims are at least as many as reproduced + close
    ones; ``partial`` otherwise. Not-determinable claims count for neither side.
    """
    bad = counts["discrepant"] + counts["contradicted"]
    good = counts["reproduced"] + counts["close"]
    if bad == 0 and counts["pending"] == 0:
        return "full"
    return "not reproduced" if bad >= good else "partial"


def rule_times(benchmark_dir):
    """Wall time [s] per rule from Snakemake's ``benchmark:`` files (``*.tsv``)."""
    out = {}
    for f in sorted(Path(benchmark_dir).glob("*.tsv")):
        try:
            out[f.stem] = float(pd.read_csv(f, sep="\t")["s"].iloc[-1])
        except (KeyError, IndexError, ValueError):
            continue
    return out


def _box(config, registry):
    from ..stages.paper import uncertainty_box
    return uncertainty_box(config, registry)


FAILING = ("discrepant", "contradicted")


def findings(verdict_table, summary, figure_keys, claims=None):
    """The report's Findings: claims that fail under every reading that determines them, claims whose
    status depends on the reading (with the axes that flip them), and claims no reading determines.

    Parameters
    ----------
    verdict_table : pandas.DataFrame
        ``results/verdicts.csv`` (:data:`replication.claims.evaluate.VERDICT_COLUMNS`).
    summary : list of dict
        The claims of the report (id, location, evidence of the literal row ...).
    figure_keys : dict
        Claim id -> figure keys whose caption lists the claim.
    claims : pandas.DataFrame, optional
        ``results/claims.csv``: the evidence shown is that of the best row (a reading that determines
        the claim); without it, the literal row's.

    Returns
    -------
    dict
        ``fail_everywhere`` (best status discrepant or contradicted: every reading that determines the
        claim fails it), ``depends`` (reproduced or close under some reading, not under others),
        ``undetermined``: lists of dicts; ``reproduced_somewhere``, ``reproduced_nowhere``: counts.
    """
    by_id = {c["id"]: c for c in summary}
    best_rows = {}
    if claims is not None:
        best_rows = {(r["id"], r["reading"]): r for r in claims[["id", "reading", "replicated", "evidence"]]
                     .to_dict("records")}
    out = {"fail_everywhere": [], "depends": [], "undetermined": []}
    for v in verdict_table.to_dict("records"):
        c = by_id.get(v["id"])
        if c is None:
            continue
        best = best_rows.get((v["id"], v["best_reading"]), c)
        row = {**v, "quantity": c["quantity"], "published": c["published"], "evidence": best["evidence"],
               "replicated": with_unit(best["replicated"], c.get("unit", "-")), "figures": figure_keys.get(v["id"], []),
               "flipped_by": v["flipped_by"] if isinstance(v["flipped_by"], str) else ""}
        if v["best_status"] in FAILING:
            out["fail_everywhere"].append(row)
        elif v["best_status"] != v["worst_status"]:
            out["depends"].append(row)
        elif v["best_status"] == "not-determinable":
            out["undetermined"].append(row)
    n = int((verdict_table["best_status"] == "reproduced").sum())
    out["reproduced_somewhere"], out["reproduced_nowhere"] = n, len(verdict_table) - n
    return out


def accuracy_levels(claims):
    """(accuracy, number of rows) of every stated accuracy in ``claims``, smallest first (the report's
    fragility paragraph: the numbers come from the run, not the template)."""
    if "accuracy" not in claims:
        return []
    acc = pd.to_numeric(claims["accuracy"], errors="coerce").dropna()
    return [(float(a), int(n)) for a, n in acc.value_counts().sort_index().items()]


REDESIGN_QUANTITIES = ("design_box", "order", "nominal_stability", "rp_mu", "np_mu", "rs_mu_complex", "rs_margin_lower",
                       "rs_margin_upper", "mc_stable_fraction", "mc_spec_fraction", "overshoot", "rise_time",
                       "ss_error", "peak_torque", "peak_tip", "spec_met", "within_budget", "worst_corner_overshoot",
                       "worst_corner_peak_torque", "worst_stable_corner_overshoot", "worst_stable_corner_peak_torque")


def redesign_context(summary, bisection, controller):
    """The report's section on the redesign stage: HTML tables and the controllers' orders and poles.

    Every row of ``summary`` is shown: the designs side by side (a design whose nominal closed loop is not
    stable reads "unstable" for its step metrics, never a diverging number), and every row with its value,
    unit and evidence below.

    Parameters
    ----------
    summary, bisection : pandas.DataFrame
        ``results/redesign/summary.csv`` and ``bisection.csv``.
    controller : dict
        ``results/redesign/controller.json``.
    """
    designs = list(dict.fromkeys(summary["design"]))
    cmp = summary[summary["quantity"].isin(REDESIGN_QUANTITIES)].copy()
    text = cmp["text"].fillna("").astype(str)
    stab = {d: str(t) for d, q, t in zip(summary["design"], summary["quantity"], summary["text"].fillna(""))
            if q == "nominal_stability"}
    step_metrics = ("overshoot", "rise_time", "ss_error", "peak_torque", "peak_tip")

    def shown(d, q, t, v):
        if t:
            return readable(t)
        if q in step_metrics and stab.get(d, "stable") != "stable":
            return "unstable"
        if q.startswith("worst") and isinstance(v, float) and np.isinf(v):
            return "unstable (a corner)"          # the stage's inf: the worst corner's loop is unstable
        return readable(v)
    cmp["shown"] = [shown(d, q, t, v) for d, q, t, v in zip(cmp["design"], cmp["quantity"], text, cmp["value"])]
    wide = cmp.pivot_table(index="quantity", columns="design", values="shown", aggfunc="first")
    wide = wide.reindex([q for q in REDESIGN_QUANTITIES if q in wide.index])
    wide = wide[[d for d in designs if d in wide.columns]]
    wide.index = [heading(q) for q in wide.index]
    wide = wide.reset_index().rename(columns={"index": "quantity"}).fillna("—")
    ctrl = []
    for name, rec in controller["controllers"].items():
        A = np.asarray(rec["A"], dtype=float).reshape(len(rec["A"]), -1) if rec["A"] else np.zeros((0, 0))
        poles = np.linalg.eigvals(A) if A.size else np.array([])
        ctrl.append({"name": label(name), "order": int(A.shape[0]), "box": rec["designed_for"]["box"],
                     "rp_mu": rec["designed_for"]["rp_mu"],
                     "poles": ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" if abs(p.imag) > 0 else f"{p.real:.4g}"
                                         for p in sorted(poles, key=lambda z: (z.real, z.imag)))})
    rows = summary[["design", "quantity", "value", "text", "unit", "evidence"]].copy()
    unstable = [(q in step_metrics and stab.get(d, "stable") != "stable") or q.startswith("worst")
                for d, q in zip(rows["design"], rows["quantity"])]
    rows["value"] = [shown(d, q, t, v) for d, q, t, v in zip(rows["design"], rows["quantity"],
                                                              rows["text"].fillna("").astype(str), rows["value"])]
    rows = rows.drop(columns=["text"])
    rows["unit"] = [u if _numeric_text(v) else "" for u, v in zip(rows["unit"].fillna(""), rows["value"])]
    rows["quantity"] = [label(q) for q in rows["quantity"]]
    return {"comparison": html_table(wide, name_columns=("design",)), "bisection": html_table(bisection),
            "evidence": html_table(rows, unstable=unstable), "controllers": ctrl, "plant": controller["plant"]}


def with_unit(text, unit):
    """A claim's shown value with its unit (``"10.249"`` -> ``"10.249 rad/s"``; unit ``-``, text and
    "undefined" get none). The digits the claims table shows are kept as written (the printed decimals plus
    two, an integer claim's integer: :func:`replication.claims.compare.compare`); nan/inf read as words
    (:func:`readable`)."""
    t = str(text).strip()
    if t.lower() in ("", "nan", "inf", "-inf", "+inf", "none", "true", "false"):
        t = readable(t)
    if unit in ("", "-", None) or not _numeric_text(t):
        return t
    return f"{t} {unit}"


def _numeric_text(t):
    t = str(t).strip()
    if t.startswith("[") and t.endswith("]"):          # an interval
        return True
    try:
        float(t)
    except ValueError:
        return False
    return True


def montecarlo_rows(mc, config):
    """The Monte Carlo table as a reader sees it: a peak over no stable draw says so, a loop without a
    torque signal says that (never a ``nan``)."""
    rows = []
    for r in ([] if mc is None else mc.to_dict("records")):
        none_stable = float(r["fraction_stable"]) == 0
        no_torque = r["loop"] in ("literal", "modal")

        def peak(key, torque=False):
            if none_stable:
                return "— (no stable draw)"
            if torque and no_torque:
                return f"undefined (the {r['loop']} loop has no torque step)"
            return readable(r[key])
        rows.append({"controller": label(r["controller"]), "loop": r["loop"], "n": int(r["n"]),
                     "fraction_stable": f"{float(r['fraction_stable']):.3f}",
                     "wps_median": peak("peak_WpS_median"), "wps_p95": peak("peak_WpS_p95"),
                     "tau_median": peak("peak_torque_median", True), "tau_p95": peak("peak_torque_p95", True)})
    return rows


def first_screen(registry, claims, verdicts, config, fact_tables):
    """The findings summary: the causes that hold (sentence, claims explained with their statuses, evidence),
    the failing claims no cause explains, the counts per part of the paper, and what rescues each claim that
    only another reading reproduces."""
    base = baseline(config["readings"])
    causes, unexplained = ([], []) if fact_tables is None else summarize_causes(
        load_causes(registry=registry), fact_tables, config["readings"], verdicts, registry)
    status = dict(zip(verdicts["id"], verdicts["literal_status"]))
    best = dict(zip(verdicts["id"], verdicts["best_status"]))
    def failing_status(c):          # the status that makes the claim fail: the literal one, else the best
        return status[c] if status[c] in ("discrepant", "contradicted") else best[c]
    shown = [{"id": f.cause.id, "title": f.cause.title, "text": f.text, "evidence": f.cause.evidence,
              "failing": [(c, status[c], failing_status(c)) for c in f.failing],
              "others": [(c, status.get(c, "pending"), best.get(c, "pending")) for c in f.others]}
             for f in causes if f.holds]
    return {"causes": shown, "unexplained": [(c, status[c], failing_status(c)) for c in unexplained],
            "parts": part_counts(registry, verdicts, literal_rows(claims, base)),
            "rescues": rescues(claims, verdicts, base),
            "n_failing": len({c for f in causes if f.holds for c in f.failing} | set(unexplained))}


def build_context(claims, registry, config, figures, commit="unknown", generated=None, montecarlo=None,
                  tables=None, timings=None, captions=None, verdicts=None, redesign=None, fact_tables=None):
    """Everything the template shows.

    Parameters
    ----------
    claims : pandas.DataFrame
        ``results/claims.csv``.
    registry : sequence of Entry
    config : dict
        Validated configuration.
    figures : dict
        Figure key -> PNG path; each is verified against its manifest before it is embedded
        (:func:`figure_data_uri`, an :class:`~replication.errors.OutputError` naming a damaged one).
    captions : sequence of Figure, optional
        The registry's ``figures`` section (default: :func:`replication.claims.registry.load_figures`).
    verdicts : pandas.DataFrame, optional
        ``results/verdicts.csv``; default: derived from ``claims``. It must hold exactly the
        claims of ``claims`` (a stale table is refused).
    fact_tables : dict, optional
        Results path -> DataFrame of every table the causes read (:func:`replication.report.causes.
        fact_table_paths`); without them the findings summary lists no causes.
    """
    captions = {f.key: f for f in (captions if captions is not None else load_figures())}
    claims = claims.fillna("")
    base = baseline(config["readings"])
    literal = literal_rows(claims, base)
    summary = []
    for e in registry:
        if e.is_input:
            continue
        rows = claims[claims["id"] == e.id]
        lit = literal[literal["id"] == e.id].iloc[0]
        across = rows["status"].value_counts()
        summary.append({
            "id": e.id, "location": e.location, "quantity": e.quantity, "unit": e.unit,
            "published": with_unit(lit["published"], e.unit) if e.published is not None else "not given",
            "replicated": with_unit(lit["replicated"], e.unit), "status": lit["status"], "reason": lit["reason"],
            "evidence": lit["evidence"], "note": lit["note"], "stage": e.stage,
            "table": f"results/{e.stage}/quantities.csv", "source_quantity": e.replicated.get("quantity", ""),
            "across": [(s, int(across[s])) for s in STATUSES if s in across],
            "n_readings": len(rows),
            "n_fragile": n_fragile(rows),
            "rows": [{**r, "replicated": with_unit(r["replicated"], e.unit)} for r in rows.to_dict("records")],
            "part": part_of(e.stage) if e.stage else "",
        })
    readings = []
    effects = axis_effects(claims, config)
    for a in ALL_AXES:
        ax = AXES[a]
        readings.append({"name": a, "question": ax.question, "affects": ax.affects,
                         "options": [(str(o), option_text(a, o), i == 0)
                                     for i, o in enumerate(config["readings"][a])],
                         "effects": effects[a]})
    inputs = [e for e in registry if e.is_input]
    derived = claim_verdicts(claims, base)
    if verdicts is None:
        verdicts = derived
    else:
        cols = list(VERDICT_COLUMNS)
        a = verdicts[cols].astype(str).reset_index(drop=True)
        b = derived[cols].astype(str).reset_index(drop=True)
        if a.shape != b.shape or not (a.fillna("") == b.fillna("")).all().all():
            raise ValueError("report: results/verdicts.csv does not match results/claims.csv "
                             "(expected the verdicts derived from these claims; rerun the claims rule)")
    fig_keys = {}
    for k in figures:
        for cid in figure_claims(k, registry):
            fig_keys.setdefault(cid, []).append(k)
    return {
        "first_screen": first_screen(registry, claims, verdicts, config, fact_tables),
        "findings": findings(verdicts, summary, fig_keys, claims),
        "title": "Replication report",
        "paper": ("Design and Development of a μ-Synthesis Controller for a Flexible Robotic "
                  "Manipulator, Modelled as a Rotating Euler-Bernoulli Beam"),
        "literal_counts": status_counts(literal),
        "verdict": verdict(status_counts(literal)),
        "config_hash": hashlib.sha256(yaml.safe_dump(config, sort_keys=True).encode()).hexdigest()[:16],
        "timings": timings or {},
        "all_counts": status_counts(claims),
        "n_claims": len(summary), "n_rows": len(claims), "statuses": STATUSES,
        "n_fragile": sum(c["n_fragile"] for c in summary),
        "accuracy_levels": accuracy_levels(claims),
        "summary": summary, "inputs": inputs, "readings": readings,
        "rel_tol": config["comparison"]["rel_tol"],
        "figures": [{"key": k, "caption": captions[k].caption if k in captions else k, "src": figure_data_uri(p),
                     "supplementary": k in captions and captions[k].supplementary,
                     "claims": figure_claims(k, registry)} for k, p in figures.items()],
        "montecarlo": montecarlo_rows(montecarlo, config),
        "redesign": redesign,
        "tables": [(title, text, html_table(df)) for title, text, df in (tables or [])],
        "montecarlo_config": config.get("montecarlo", {}),
        "box_percent": f"{100 * _box(config, registry):g}",
        "versions": versions(), "commit": commit,
        "config": yaml.safe_dump(config, sort_keys=False),
        "generated": generated or _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
    }


def render_report(context):
    """Render ``report.html.j2`` with ``context``; returns the HTML text."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATE_DIR),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    return env.get_template("report.html.j2").render(**context)


def _literal(df, config, keep=()):
    """Rows of a stage table at the literal reading (axes "*" or the first configured option);
    the axes in ``keep`` are not filtered."""
    return df[literal_mask(df, baseline(config["readings"]), keep)]


def _none_found(pg):
    """The PID table with the numbers of a search that found no controller (inf ITAE and torque) said as such."""
    pg = pg.copy()
    for c in ("itae", "peak_torque", "least_peak_torque"):
        if c in pg:
            pg[c] = [("— (none found)" if isinstance(v, float) and np.isinf(v) else v) for v in pg[c]]
    return pg


def _unstable_cells(df, mask, columns):
    """``df`` with the cells of ``columns`` reading "unstable" on the rows of ``mask``."""
    df = df.copy()
    for c in columns:
        df[c] = [("unstable" if m else v) for m, v in zip(mask, df[c])]
    return df


def stage_tables(t, config):
    """The tables the report shows beside the claims: (title, explanation, DataFrame)."""
    out = []
    h = _literal(t["history"], config)
    if len(h):
        out.append(("Our DK-iteration (Sec. 4.3)", "musyn on the paper's interconnection with the printed weights, "
                    "literal plant reading: one row per iteration (the paper's controller has order "
                    f"{printed('dk.order')}).",
                    h[["iteration", "gamma", "peak_mu", "peak_omega", "d_order", "k_order", "seconds"]]))
    hs = _literal(t["hsv"], config)
    if len(hs):
        wide = hs[hs["order"] == hs["order"].min()][["index", "hsv"]].head(12)
        out.append(("Hankel singular values of our controller", "Balanced truncation (SLICOT AB09AD); the 2nd- "
                    "and 3rd-order reductions keep the largest two and three.", wide))
    ug = _literal(t["unit_gain"], config)
    if len(ug):
        out.append(("Root loci at unit gain (Figs. 8-9)", "Largest real part of the closed-loop poles of "
                    "1 + K_ij G*_ij = 0, literal plant reading.", ug[["controller", "pair", "max_real", "class"]]))
    tr = t["timeresp"]
    metrics = ["overshoot_nominal", "rise_time_nominal", "settling_time_nominal", "ss_error_nominal",
               "peak_torque_nominal"]
    tr = _literal(tr[tr["quantity"].isin(metrics)], config, keep=("loop",))
    if len(tr):
        txt = tr["text"].fillna("").astype(str)
        vals = [readable(t) if t else readable(v) for t, v in zip(txt, tr["value"])]
        unit = {q: labels()[q]["unit"] for q in metrics}
        shown = tr.assign(value=vals, unit=[unit[q] if _numeric_text(v) else "" for q, v in zip(tr["quantity"], vals)])
        out.append(("Step-response metrics (Figs. 11, 14; spec of Eq. 39)",
                    f"{printed('fig11.step_input')} step with Eq. 44, nominal plant; unstable = the closed loop is "
                    "unstable (no step response), undefined = the loop reading has no angle θ to step. The spec is "
                    "that of the spec.* claims (Eq. 39).",
                    shown[["quantity", "loop", "value", "unit"]]))
    mc = _literal(t["mu_controllers"], config, keep=("loop",))
    if len(mc):
        out.append(("mu analysis of every controller (Fig. 10)", "Peaks over frequency of NP = sigma-bar(W_p S), "
                    "RS and RP (mu upper bounds, first n12 and Delta readings), ||W_m T|| and ||K S||, literal plant "
                    "reading; unstable = the closed loop is not stable (no norm or mu exists).",
                    _unstable_cells(mc[["controller", "loop", "closed_loop", "max_real_pole", "np", "rs", "rp", "wmt",
                                        "ks"]], mc["closed_loop"] != "stable", ("np", "rs", "rp", "wmt", "ks"))))
    sq = t["synthesis"]
    sq = _literal(sq, config, keep=("uncertainty_weight",))
    if len(sq):
        shown = sq.assign(value=sq["value"].where(sq["text"].fillna("") == "", other=np.nan))
        out.append(("Our synthesis and its reductions (Sec. 4.3, Fig. 15)", "Full order, peak mu, the relative "
                    "difference of our 2nd-order reduction from Eq. 40, and how much the ucover weight exceeds "
                    "Eq. 38; the evidence column says what each rests on.",
                    shown[["quantity", "uncertainty_weight", "value", "text", "evidence"]]))
    rb = t.get("realbox_margins")
    if rb is not None and len(rb):
        out.append(("Robust stability over the real box of Eq. 37 (uncertainty_model: real_box)",
                    "robstab of Eqs. 40 and 44 per loop and plant reading: the margin in units of the +-25 % box "
                    "(lower end certified by the mixed-mu bound, upper end a destabilising parameter set confirmed "
                    "by substitution; 0 = unstable at the centre), where the mu bound peaks, where the "
                    "destabilising pole crosses, and for Eq. 44 what the branch and bound of the box concluded.",
                    _unstable_cells(rb.assign(margin_upper=[("none found within the search limit" if
                                                              isinstance(v, float) and np.isinf(v) else v)
                                                             for v in rb["margin_upper"]])[["controller", "loop", "plant_parameters", "damping", "margin_lower",
                                        "margin_upper", "peak_frequency", "crossing_frequency", "destabilizing",
                                        "box_split"]], rb["margin_upper"] == 0, ("margin_lower", "margin_upper")),
                    ))
    pg = t["pid_gains"]
    if len(pg):
        cols = [c for c in ("plant_parameters", "damping", "design", "family", "kp", "ki", "kd", "N", "itae",
                            "peak_torque", "budget", "stability", "at_edge", "n_stabilising", "least_peak_torque")
                if c in pg.columns]
        out.append(("PID gains (App. C)", "Minimum-ITAE PIDs found by the search over log(Kp, Ki, Kd, N) (config "
                    "pid: ranges, Sobol samples, starts) and over its limits Ki = 0 (PD), Kd = 0 (PI) and both (P), "
                    "per plant reading: design = budget (peak torque within the stated budget; the claims use it) "
                    "and unconstrained; family = which of them won; at_edge = gains on a finite edge of the box (a "
                    "finding about the box, not a result); n_stabilising = stabilising controllers found, "
                    "least_peak_torque = the least peak torque among them (the paper gives no gains).",
                    _none_found(pg[cols])))
    return out
