"""Claim evaluation and the report on small hand-made tables."""

import pandas as pd
import pytest

from replication.claims import evaluate_claims, literal_rows, status_counts
from replication.config import validate_config
from replication.readings import baseline
from replication.registry import parse_registry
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
