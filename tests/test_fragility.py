"""Fragility (issue 22): each claim row's distance from the boundary at which its status would change,
against the accuracy of the method that produced it. Expected margins are written out from the printed
value's rounding interval and the close band, not taken from a run."""

import math

import pytest

from replication.claims.compare import decision_margin
from replication.claims.evaluate import DEFAULT_ACCURACY, evaluate_claims, verdicts
from replication.claims.readings import ALL_AXES
from replication.claims.registry import Entry
from replication.tables import quantities_frame, quantity_row


@pytest.mark.parametrize("published, value, boundary", [
    ("1.88", 1.8751, 1.875),            # reproduced: 1.8751 sits 1e-4 above the rounding edge 1.875
    ("1.88", 1.8849, 1.885),
    ("104.1", 104.078, 104.05),
    ("16", 26.0, 16.5),                # discrepant: the close band [15.68, 16.32] lies inside [15.5, 16.5)
    ("2.68", 2.75, 2.7336),            # discrepant, nearest to the close band's edge 2.68 * 1.02
    ("16", 16.4, 16.5),                # reproduced: 16.32 is no boundary (both sides reproduced)
    ("2.68", 2.703, 2.685),            # close: 0.018 above the rounding edge, 0.031 below the band's
])
def test_digits_margin_is_the_distance_to_the_nearest_status_boundary(published, value, boundary):
    assert decision_margin(published, value, "digits") == pytest.approx(abs(value - boundary) / abs(value), rel=1e-9)


def test_relation_margin_is_the_distance_to_the_published_bound():
    assert decision_margin("1", 0.99, "below") == pytest.approx(0.01 / 0.99)
    assert decision_margin("5", 1.99, "at_most") == pytest.approx(3.01 / 1.99)


@pytest.mark.parametrize("published, value, rule", [(None, 1.0, "digits"), ("1", "undefined", "digits"),
                                                    ("1", math.inf, "below"), ("holds", "true", "holds"),
                                                    ("stable", "stable", "category")])
def test_no_numeric_margin(published, value, rule):
    assert math.isnan(decision_margin(published, value, rule))


REG = [Entry(id="x.value", location="-", quantity="a value", published="1.88", unit="-", kind="value",
             rule="digits", stage="s", replicated={"quantity": "v"}),
       Entry(id="x.holds", location="-", quantity="a statement", published="holds", unit="-", kind="qualitative",
             rule="holds", stage="s", replicated={"quantity": "h"})]


def test_rows_within_their_accuracy_of_a_boundary_are_fragile():
    q = quantities_frame([
        quantity_row("v", 1.8751, {"damping": 0.0}),                      # 5.3e-5 from 1.875, default accuracy
        quantity_row("v", 1.8751, {"damping": 0.005}, accuracy=1e-3),     # the method is good to 1e-3 only
        quantity_row("h", True, {"damping": 0.0}, margin=0.004, accuracy=0.01),
        quantity_row("h", True, {"damping": 0.005}, margin=0.2, accuracy=0.01),
        quantity_row("h", "undefined", {"damping": 0.02}, margin=0.0, accuracy=0.01),
    ])
    c = evaluate_claims(REG, {"s": q})
    v = c[c["id"] == "x.value"]
    assert list(v["status"]) == ["reproduced", "reproduced"]
    assert list(v["fragile"]) == [False, True]
    assert v["accuracy"].iloc[0] == DEFAULT_ACCURACY and v["margin"].iloc[0] == pytest.approx(1e-4 / 1.8751)
    h = c[c["id"] == "x.holds"]
    assert list(h["fragile"]) == [True, False, False]          # the undefined row has no margin
    assert math.isnan(h["margin"].iloc[2])
    literal = {a: "-" for a in ALL_AXES} | {"damping": "0"}
    vd = verdicts(c, literal).set_index("id")
    assert vd.loc["x.value", "n_fragile"] == 1 and vd.loc["x.holds", "n_fragile"] == 1
