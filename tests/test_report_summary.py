"""The report's first screen (issue 23): root causes as data, counts per part, what rescues a claim, and
every number readable. Synthetic tables: each expectation follows from the data written here."""

import math
import re
from pathlib import Path

import pandas as pd
import pytest
import yaml

from replication.claims.readings import ALL_AXES, ANY, MODEL_VARIATIONS, axis_kind
from replication.claims.registry import load_registry
from replication.report import causes as C
from replication.report.page import PARTS, part_counts, part_of, rescues
from replication.report.readable import heading, html_table, label, labels, readable

REPO = Path(__file__).resolve().parent.parent
READINGS = {"damping": [0.0, 0.005], "loop": ["literal", "physical"], "arm_model": ["printed", "consistent"]}


def _q(rows):
    """A quantities-like table: every axis "*" unless given."""
    out = []
    for r in rows:
        out.append({"quantity": r["quantity"], "index": r.get("index", 0),
                    **{a: r.get(a, ANY) for a in ALL_AXES}, "value": r.get("value", math.nan),
                    "text": r.get("text", ""), "evidence": ""})
    return pd.DataFrame(out)


def _verdicts(statuses):
    return pd.DataFrame([{"id": k, "literal_status": v[0], "best_status": v[1]} for k, v in statuses.items()],
                        columns=["id", "literal_status", "best_status"])


def _cause_file(tmp_path, cause):
    p = tmp_path / "causes.yaml"
    p.write_text(yaml.safe_dump({"causes": [cause]}, allow_unicode=True))
    return p


BASE = {"id": "c1", "title": "T", "sentence": "bound {x} at 0", "evidence": {"anchor": "#a", "table": "t"},
        "facts": {"x": {"table": "mu", "where": {"quantity": "q"}, "format": ".3g"}},
        "holds": [{"fact": "x", "op": ">", "than": 1}], "explains": ["fig10.NP", "fig10.RS"]}


def test_the_shipped_causes_load_and_name_registry_claims():
    causes = C.load_causes()
    assert len(causes) >= 5
    ids = {e.id for e in load_registry()}
    for c in causes:
        assert set(c.explains) <= ids and c.sentence and c.title


def test_a_cause_fills_its_numbers_and_explains_only_failing_claims(tmp_path):
    reg = load_registry()
    cause = C.load_causes(_cause_file(tmp_path, BASE), reg)
    tables = {"results/mu/quantities.csv": _q([{"quantity": "q", "value": 98.8765}])}
    v = _verdicts({"fig10.NP": ("contradicted", "contradicted"), "fig10.RS": ("reproduced", "reproduced"),
                   "fig13.KS": ("not-determinable", "discrepant")})
    found, unexplained = C.summarize_causes(cause, tables, READINGS, v, reg)
    assert found[0].holds and found[0].text == "bound 98.9 at 0"
    assert found[0].failing == ("fig10.NP",) and found[0].others == ("fig10.RS",)
    assert unexplained == ["fig13.KS"]          # fails (best discrepant) and no cause names it


def test_a_cause_whose_condition_fails_explains_nothing(tmp_path):
    reg = load_registry()
    cause = C.load_causes(_cause_file(tmp_path, BASE), reg)
    tables = {"results/mu/quantities.csv": _q([{"quantity": "q", "value": 0.5}])}
    v = _verdicts({"fig10.NP": ("contradicted", "contradicted")})
    found, unexplained = C.summarize_causes(cause, tables, READINGS, v, reg)
    assert not found[0].holds and unexplained == ["fig10.NP"]


def test_facts_are_read_at_the_literal_reading_unless_named(tmp_path):
    reg = load_registry()
    cause = dict(BASE, facts={"x": {"table": "mu", "where": {"quantity": "q"}},
                              "y": {"table": "mu", "where": {"quantity": "q", "damping": "0.005"}}},
                 sentence="{x} {y}")
    cs = C.load_causes(_cause_file(tmp_path, cause), reg)
    tables = {"results/mu/quantities.csv": _q([{"quantity": "q", "damping": "0", "value": 2.0},
                                               {"quantity": "q", "damping": "0.005", "value": 3.0}])}
    found, _ = C.summarize_causes(cs, tables, READINGS, _verdicts({}), reg)
    assert found[0].text == "2.0 3.0"


def test_a_fact_with_two_literal_rows_is_an_error(tmp_path):
    reg = load_registry()
    cs = C.load_causes(_cause_file(tmp_path, BASE), reg)
    tables = {"results/mu/quantities.csv": _q([{"quantity": "q", "value": 2.0}, {"quantity": "q", "value": 3.0}])}
    with pytest.raises(C.CauseError, match="expected one row at the literal reading, got 2"):
        C.summarize_causes(cs, tables, READINGS, _verdicts({}), reg)


def test_registry_facts_are_the_printed_values(tmp_path):
    reg = load_registry()
    cause = dict(BASE, facts={"x": {"registry": "fig10.margin"}}, sentence="{x}",
                 holds=[{"fact": "x", "op": "==", "than": 5}])
    cs = C.load_causes(_cause_file(tmp_path, cause), reg)
    found, _ = C.summarize_causes(cs, {}, READINGS, _verdicts({}), reg)
    assert found[0].holds and found[0].text == "5"


@pytest.mark.parametrize("change, message", [
    ({"explains": ["no.such"]}, "not registry claims"),
    ({"sentence": "{nofact}"}, "placeholder"),
    ({"facts": {"x": {"table": "nowhere"}}}, "table: expected one of"),
    ({"holds": [{"fact": "x", "op": "~", "than": 1}]}, "holds: expected"),
    ({"colour": "red"}, "expected the fields"),
])
def test_a_malformed_cause_is_refused_naming_it(tmp_path, change, message):
    with pytest.raises(C.CauseError, match=message):
        C.load_causes(_cause_file(tmp_path, {**BASE, **change}), load_registry())


def test_the_report_rule_reads_every_table_a_fact_may_name():
    text = (REPO / "workflow" / "rules" / "report.smk").read_text()
    block = text[text.index("facts="):text.index("code=")]
    listed = set(re.findall(r'"(results/[^"{}]+\.csv)"', block))
    stages = re.search(r'for s in \(([^)]*)\)', block).group(1)
    listed |= {f"results/{s}/quantities.csv" for s in re.findall(r'"([a-z]+)"', stages)}
    assert listed == set(C.fact_table_paths())


# --- counts per part, rescues ---------------------------------------------------------------------------

def test_every_stage_of_the_registry_has_a_part():
    for e in load_registry():
        if not e.is_input and e.stage:
            assert part_of(e.stage) in PARTS


def test_part_counts_add_up_and_name_shared_computations():
    reg = load_registry()
    claims = [e for e in reg if not e.is_input]
    v = pd.DataFrame({"id": [e.id for e in claims], "literal_status": ["reproduced"] * len(claims),
                      "best_status": ["reproduced"] * len(claims)})
    same = ["spec.overshoot", "spec.rise_time", "spec.ss_error"]        # one part: design and performance
    lit = pd.DataFrame({"id": [e.id for e in claims],
                        "evidence": ["one loop, unstable" if e.id in same else f"own {e.id}" for e in claims]})
    parts = part_counts(reg, v, lit)
    assert sum(p["n"] for p in parts) == len([e for e in claims if e.stage])
    assert all(sum(p["counts"].values()) == p["n"] == sum(p["best"].values()) for p in parts)
    shared = [(ids, text) for p in parts for ids, text in p["shared_groups"]]
    assert shared == [(same, "one loop, unstable")]


def _claim_rows(cid, rows):
    out = []
    for axes, status in rows:
        r = {a: axes.get(a, ANY) for a in ALL_AXES}
        out.append({"id": cid, "status": status, "reading": ", ".join(f"{k}={v}" for k, v in axes.items()), **r})
    return pd.DataFrame(out)


def test_a_rescue_by_damping_is_a_model_variation_and_by_lambdas_a_reading():
    base = {a: ["x"] for a in ALL_AXES} | {"damping": ["0"], "lambdas": ["printed", "exact"]}
    base = {a: v[0] for a, v in base.items()}
    claims = pd.concat([
        _claim_rows("a", [({"damping": "0"}, "contradicted"), ({"damping": "0.005"}, "reproduced")]),
        _claim_rows("b", [({"lambdas": "printed"}, "close"), ({"lambdas": "exact"}, "reproduced"),
                          ({"lambdas": "exact", "damping": "0.005"}, "reproduced")]),
        _claim_rows("c", [({"lambdas": "printed"}, "reproduced")])], ignore_index=True)
    v = pd.DataFrame({"id": ["a", "b", "c"], "literal_status": ["contradicted", "close", "reproduced"]})
    got = {r["id"]: (r["kind"], r["axes"]) for r in rescues(claims, v, base)}
    assert got == {"a": ("variation", ["damping"]), "b": ("ambiguity", ["lambdas"])}


def test_the_model_variations_are_axes():
    assert {axis_kind(a) for a in MODEL_VARIATIONS} == {"variation"}
    assert axis_kind("lambdas") == "ambiguity"
    with pytest.raises(ValueError, match="expected one of"):
        axis_kind("colour")


# --- readable -------------------------------------------------------------------------------------------

@pytest.mark.parametrize("value, shown", [
    (math.nan, "—"), ("nan", "—"), (math.inf, "∞"), ("inf", "∞"), (-math.inf, "−∞"), (7.476e33, "diverges"),
    (4.0, "4"), (26.0, "26"), (0.000261, "0.000261"), (3838.591, "3839"), (True, "yes"), ("false", "no"),
    ("undefined", "undefined"), ("unstable", "unstable"), (None, "—")])
def test_readable(value, shown):
    assert readable(value) == shown


def test_tables_show_labels_units_and_unstable_rows():
    df = pd.DataFrame({"design": ["dk_box", "eq44"], "peak_torque": [1.047, 7.476e33], "rise_time": [0.93, math.inf]})
    out = html_table(df, unstable=[False, True])
    assert "peak torque [N m]" in out and "DK design (redesign)" in out and "Eq. 44" in out
    assert "unstable" in out and not re.search(r"\b(nan|inf)\b|e\+33|dk_box", out)


def test_every_label_has_its_fields_and_headings_carry_units():
    for name, rec in labels().items():
        assert rec["label"] and rec["description"]
    assert heading("mc_spec_fraction") == "Monte Carlo: spec fraction"
    assert heading("peak_torque") == "peak torque [N m]" and label("W_a") == "third-mode cover W_a"


def test_a_cause_whose_fact_this_run_lacks_is_not_stated(tmp_path):
    """A configuration that does not evaluate the fact's reading (no row): the cause is not shown and the
    claims it would explain are unexplained; the report does not fail."""
    reg = load_registry()
    cs = C.load_causes(_cause_file(tmp_path, BASE), reg)
    tables = {"results/mu/quantities.csv": _q([{"quantity": "other", "value": 2.0}])}
    v = _verdicts({"fig10.NP": ("contradicted", "contradicted")})
    found, unexplained = C.summarize_causes(cs, tables, READINGS, v, reg)
    assert not found[0].holds and "cannot be stated" in found[0].text and unexplained == ["fig10.NP"]


def test_a_fact_from_a_table_not_given_is_an_error(tmp_path):
    reg = load_registry()
    cs = C.load_causes(_cause_file(tmp_path, BASE), reg)
    with pytest.raises(C.CauseError, match="was not given to the report"):
        C.summarize_causes(cs, {}, READINGS, _verdicts({}), reg)


# --- the page's own formatting -----------------------------------------------------------------------------

from replication.report.page import montecarlo_rows, redesign_context, with_unit  # noqa: E402


@pytest.mark.parametrize("text, unit, shown", [
    ("10.249", "rad/s", "10.249 rad/s"), ("0.000261", "-", "0.000261"), ("1.00", "-", "1.00"),
    ("4", "states", "4 states"), ("[0.0028, 1.336]", "-", "[0.0028, 1.336]"), ("[0.1, 0.2]", "s", "[0.1, 0.2] s"),
    ("undefined", "s", "undefined"), ("unstable", "%", "unstable"), ("inf", "N m", "∞"), ("nan", "s", "—"),
    ("holds", "-", "holds")])
def test_with_unit_keeps_the_digits_and_units_only_numbers(text, unit, shown):
    assert with_unit(text, unit) == shown


def test_the_monte_carlo_table_says_why_a_peak_is_missing():
    mc = pd.DataFrame([
        {"controller": "eq44", "loop": "literal", "n": 200, "fraction_stable": 1.0, "peak_WpS_median": 3.05e5,
         "peak_WpS_p95": 4.2e5, "peak_torque_median": math.nan, "peak_torque_p95": math.nan},
        {"controller": "eq44", "loop": "physical", "n": 200, "fraction_stable": 0.0, "peak_WpS_median": math.nan,
         "peak_WpS_p95": math.nan, "peak_torque_median": math.nan, "peak_torque_p95": math.nan},
        {"controller": "ours", "loop": "physical", "n": 200, "fraction_stable": 0.5, "peak_WpS_median": 2.0,
         "peak_WpS_p95": 3.0, "peak_torque_median": 1.25, "peak_torque_p95": 2.5}])
    rows = montecarlo_rows(mc, {})
    assert rows[0]["controller"] == "Eq. 44" and rows[0]["wps_median"] == "305000"
    assert rows[0]["tau_median"].startswith("undefined (the literal loop has no torque step")
    assert rows[1]["wps_median"] == rows[1]["tau_median"] == "— (no stable draw)"
    assert (rows[2]["tau_median"], rows[2]["tau_p95"]) == ("1.25", "2.5")


def test_the_redesign_section_shows_every_row_and_no_diverging_number():
    rows = []
    for d, stab, peak in (("dk_box", "stable", 1.047), ("eq44", "unstable", 7.476e33)):
        rows += [{"design": d, "quantity": "nominal_stability", "value": math.nan, "text": stab, "unit": "",
                  "evidence": ""},
                 {"design": d, "quantity": "peak_torque", "value": peak, "text": "", "unit": "N m", "evidence": ""},
                 {"design": d, "quantity": "worst_corner_overshoot", "value": math.inf, "text": "", "unit": "%",
                  "evidence": ""}]
    rows.append({"design": "weights", "quantity": "np_achievable", "value": 0.9936, "text": "", "unit": "",
                 "evidence": "NP of an H-infinity design"})
    summary = pd.DataFrame(rows)
    bis = pd.DataFrame({"step": [0], "box": [0.25], "rp_mu": [10.8], "np_mu": [2.1], "rs_mu": [math.nan],
                        "k_order": [41], "converged": [True], "reached": ["no"]})
    ctrl = {"plant": {}, "controllers": {"dk_box": {"A": [[-1.0]], "designed_for": {"box": 0.25, "rp_mu": 10.8}}}}
    ctx = redesign_context(summary, bis, ctrl)
    html = ctx["comparison"] + ctx["evidence"] + ctx["bisection"]
    assert "best achievable NP" in html and "0.9936" in html               # a row outside the comparison list
    assert "unstable" in html and "unstable (a corner)" in html
    assert not re.search(r"\b(nan|inf)\b|e\+33|∞|dk_box|np_achievable", html)
    assert ctx["controllers"][0]["name"] == "DK design (redesign)"


def test_the_shipped_causes_hold_on_a_run(fast_run):
    """On the fast configuration's run every shipped cause can be evaluated from the tables the report reads,
    and the printed weights' incompatibility holds (its bound at omega = 0 is a closed form: 98.9)."""
    tmp = fast_run[0]
    from replication.claims.readings import ALL_AXES as AX
    tables = {}
    for f in C.fact_table_paths():
        path = tmp / f
        if path.exists():
            tables[f] = pd.read_csv(path, dtype={a: str for a in AX} | {"text": str}, keep_default_na=False,
                                    na_values={"value": ["", "nan"]})
    cfg = yaml.safe_load((REPO / "config" / "fast.yaml").read_text())
    full = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    readings = {**full["readings"], **cfg["readings"]}
    v = pd.read_csv(tmp / "results" / "verdicts.csv")
    found, _ = C.summarize_causes(C.load_causes(), tables, readings, v)
    by = {f.cause.id: f for f in found}
    wp0, wm0 = 1.82 / 2e-4, 0.25 * (1000 / 50) ** 2            # |W_p(0)|, |W_m(0)| of Eqs. 39, 38
    assert by["weights_incompatible"].holds and f"{wp0 * wm0 / (wp0 + wm0):.3g}" in by["weights_incompatible"].text
    assert by["wm_low_frequency"].holds and f"{wm0:.4g}" in by["wm_low_frequency"].text
