"""Claim evaluation and the report on small hand-made tables."""

import numpy as np
import pytest

from replication.claims.evaluate import evaluate_claims, literal_rows, status_counts
from replication.config import validate_config
from replication.claims.readings import baseline
from replication.claims.registry import parse_registry
from replication.tables import quantities_frame, quantity_row

REG = parse_registry("""entries:
- id: x.beta
  location: Eq. 31
  quantity: beta
  published: "1.15"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: beta, index: 1}
- id: x.later
  location: Fig. 10
  quantity: later
  published: "1"
  unit: "-"
  kind: inequality
  rule: below
  stage: mu
  replicated: {quantity: rp_peak}
- id: x.missing
  location: App. C
  quantity: gains
  published: null
  missing: not printed
  unit: "-"
  kind: value
  rule: digits
  stage: pid
  replicated: {quantity: kp}
""")


def test_one_row_per_reading_and_pending_for_missing_stages():
    q = quantities_frame([quantity_row("beta", 1.1488, {"lambdas": "printed"}, index=1),
                          quantity_row("beta", 1.1445, {"lambdas": "exact"}, index=1)])
    claims = evaluate_claims(REG, {"modal": q})
    beta = claims[claims["id"] == "x.beta"]
    assert list(beta["status"]) == ["reproduced", "close"]
    assert list(beta["reading"]) == ["lambdas=printed", "lambdas=exact"]
    assert claims.set_index("id").loc["x.later", "status"] == "pending"
    assert claims.set_index("id").loc["x.missing", "status"] == "not-determinable"
    lit = literal_rows(claims, baseline(validate_config({})["readings"]))
    assert lit.set_index("id").loc["x.beta", "reading"] == "lambdas=printed"
    assert status_counts(lit) == {"reproduced": 1, "close": 0, "discrepant": 0, "contradicted": 0,
                                  "not-determinable": 1, "pending": 1}


def test_existing_stage_without_the_quantity_is_an_error():
    with pytest.raises(ValueError, match="x.beta"):
        evaluate_claims(REG, {"modal": quantities_frame([quantity_row("eta", 0.83, index=1)])})


def test_figure_claims_follow_locations():
    from replication.claims.registry import load_registry
    from replication.report.page import figure_claims
    reg = load_registry()
    assert "fig10.NP" in figure_claims("fig10", reg)
    assert "appc.angle_oscillatory" in figure_claims("fig16", reg)
    assert "appc.ss_error" in figure_claims("fig17", reg)          # "Figs. 16-17"
    assert figure_claims("fig06_envelope", reg) == figure_claims("fig06", reg)


def test_montecarlo_chunks_partition_the_draws():
    from replication.analysis.montecarlo import draw_plants
    from replication.model.plant import PlantParameters
    nom = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
    whole = draw_plants(nom, 0.25, 10, 7, 0, 1)
    parts = [p for c in range(3) for p in draw_plants(nom, 0.25, 10, 7, c, 3)]
    assert [k for k, _ in parts] == list(range(10))
    for (_, a), (_, b) in zip(whole, parts):
        assert np.allclose(a.beta, b.beta) and np.allclose(a.omega, b.omega)
    for _, p in whole:
        assert np.all(np.abs(p.beta / nom.beta - 1) <= 0.25)


def test_verdict_rule():
    from replication.report.page import verdict
    base = {"reproduced": 5, "close": 1, "discrepant": 0, "contradicted": 0, "not-determinable": 3, "pending": 0}
    assert verdict(base) == "full"
    assert verdict({**base, "contradicted": 2}) == "partial"
    assert verdict({**base, "contradicted": 4, "discrepant": 2}) == "not reproduced"
    assert verdict({**base, "pending": 1}) == "partial"
