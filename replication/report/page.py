"""The HTML report (``report/index.html``): scoreboard, claims, figures,
readings and provenance, rendered with jinja2 from the claims table."""

import base64
import hashlib
import re
import datetime as _dt
import html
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


def html_table(df, float_format="{:.4g}"):
    """A DataFrame as an escaped HTML table (numbers shortened)."""
    def fmt(v):
        if isinstance(v, float):
            return float_format.format(v)
        return html.escape(str(v))
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    body = "".join("<tr>" + "".join(f"<td>{fmt(v)}</td>" for v in row) + "</tr>"
                   for row in df.itertuples(index=False))
    return f"<table><tr>{head}</tr>{body}</table>"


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
               "replicated": best["replicated"], "figures": figure_keys.get(v["id"], []),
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
    cmp["shown"] = [t if t else f"{v:.4g}" for t, v in zip(text, cmp["value"])]
    wide = cmp.pivot_table(index="quantity", columns="design", values="shown", aggfunc="first")
    wide = wide.reindex([q for q in REDESIGN_QUANTITIES if q in wide.index])
    wide = wide[[d for d in designs if d in wide.columns]].reset_index()
    notes = summary[summary["quantity"].isin(("order", "rp_mu", "rs_margin_lower", "mc_stable_fraction",
                                               "compatibility_limit", "W_a", "W_p", "W_u", "largest_box"))]
    ctrl = []
    for name, rec in controller["controllers"].items():
        A = np.asarray(rec["A"], dtype=float).reshape(len(rec["A"]), -1) if rec["A"] else np.zeros((0, 0))
        poles = np.linalg.eigvals(A) if A.size else np.array([])
        ctrl.append({"name": name, "order": int(A.shape[0]), "box": rec["designed_for"]["box"],
                     "rp_mu": rec["designed_for"]["rp_mu"],
                     "poles": ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" if abs(p.imag) > 0 else f"{p.real:.4g}"
                                         for p in sorted(poles, key=lambda z: (z.real, z.imag)))})
    return {"comparison": html_table(wide), "bisection": html_table(bisection),
            "evidence": html_table(notes[["design", "quantity", "value", "text", "unit", "evidence"]]),
            "controllers": ctrl, "plant": controller["plant"]}


def build_context(claims, registry, config, figures, commit="unknown", generated=None, montecarlo=None,
                  tables=None, timings=None, captions=None, verdicts=None, redesign=None):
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
            "published": lit["published"] if e.published is not None else "not given",
            "replicated": lit["replicated"], "status": lit["status"], "reason": lit["reason"],
            "evidence": lit["evidence"], "note": lit["note"], "stage": e.stage,
            "table": f"results/{e.stage}/quantities.csv", "source_quantity": e.replicated.get("quantity", ""),
            "across": [(s, int(across[s])) for s in STATUSES if s in across],
            "n_readings": len(rows),
            "n_fragile": n_fragile(rows),
            "rows": rows.to_dict("records"),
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
        "montecarlo": [] if montecarlo is None else montecarlo.to_dict("records"),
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
        shown = tr.assign(value=tr["value"].where(tr["text"].fillna("") == "", other=np.nan))
        out.append(("Step-response metrics (Figs. 11, 14; spec of Eq. 39)",
                    f"{printed('fig11.step_input')} step with Eq. 44, nominal plant; inf = unstable closed loop, "
                    "NaN = undefined under "
                    "the loop reading. The spec is that of the spec.* claims (Eq. 39).",
                    shown[["quantity", "loop", "value"]]))
    mc = _literal(t["mu_controllers"], config, keep=("loop",))
    if len(mc):
        out.append(("mu analysis of every controller (Fig. 10)", "Peaks over frequency of NP = sigma-bar(W_p S), "
                    "RS and RP (mu upper bounds, first n12 and Delta readings), ||W_m T|| and ||K S||, literal plant "
                    "reading; inf = the closed loop is not stable.",
                    mc[["controller", "loop", "closed_loop", "max_real_pole", "np", "rs", "rp", "wmt", "ks"]]))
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
                    rb[["controller", "loop", "plant_parameters", "damping", "margin_lower", "margin_upper",
                        "peak_frequency", "crossing_frequency", "destabilizing", "box_split"]]))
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
                    "least_peak_torque = the least peak torque among them (the paper gives no gains).", pg[cols]))
    return out
