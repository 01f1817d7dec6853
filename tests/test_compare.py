"""The status rule: edge cases and properties."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from replication.claims.compare import STATUSES, compare, round_printed


@pytest.mark.parametrize("published, value, status", [
    ("104.1", 104.078, "reproduced"),
    ("104.1", 104.15, "close"),                 # half up: 104.15 rounds to 104.2
    ("0.83", 0.8359, "close"),
    ("2.68", 2.703, "close"),
    ("2.68", 3.0, "discrepant"),
    ("-0.45", -0.4437, "close"),
    ("-0.45", -0.4469, "reproduced"),
    ("6", 6.27, "reproduced"),
    ("17", 17.55, "discrepant"),
    ("17", 17.44, "reproduced"),
    ("0", 0.004, "reproduced"),
    ("0", 0.6, "discrepant"),
    ("1", math.inf, "discrepant"),
])
def test_digits_rule(published, value, status):
    assert compare(published, value, "digits").status == status


def test_rounding_is_half_up_on_the_printed_decimal():
    assert round_printed(0.835, 2) == 0.84
    assert round_printed(-0.445, 2) == -0.45
    assert round_printed(2.5, 0) == 3


def test_other_rules():
    assert compare("stable", "stable", "category").status == "reproduced"
    assert compare("stable", "marginal", "category").status == "contradicted"
    assert compare("holds", "true", "holds").status == "reproduced"
    assert compare("holds", False, "holds").status == "contradicted"
    assert compare("1", 1.0, "at_most").status == "reproduced"
    assert compare("1", 1.0, "below").status == "contradicted"
    assert compare("1", 0.99, "below").status == "reproduced"
    assert compare("10", 12.0, "at_most").status == "contradicted"


def test_missing_and_pending():
    assert compare(None, 1.0, "digits").status == "not-determinable"
    assert compare("1.0", None, "digits").status == "pending"
    assert compare("1.0", math.nan, "digits").status == "pending"
    assert compare("1.0", 1.0, "digits", available=False).status == "pending"


def test_bad_arguments():
    with pytest.raises(ValueError, match="rule"):
        compare("1", 1, "approximately")
    with pytest.raises(ValueError, match="truth value"):
        compare("holds", "maybe", "holds")
    with pytest.raises(ValueError, match="rel_tol"):
        compare("1", 1, "digits", rel_tol=2)


@given(pub=st.decimals(min_value=-1000, max_value=1000, places=3, allow_nan=False, allow_infinity=False),
       rel=st.floats(min_value=-0.5, max_value=0.5), tol=st.floats(min_value=1e-4, max_value=0.5))
def test_digits_properties(pub, rel, tol):
    published = f"{pub:.3f}"
    p = float(published)
    value = p * (1 + rel)
    c = compare(published, value, "digits", rel_tol=tol)
    assert c.status in STATUSES
    if round_printed(value, 3) == round_printed(p, 3):
        assert c.status == "reproduced"
    elif p != 0 and abs(value - p) <= tol * abs(p) * (1 - 1e-12):
        assert c.status == "close"
    elif p != 0 and abs(value - p) > tol * abs(p) * (1 + 1e-12):
        assert c.status == "discrepant"


def test_undefined_under_a_reading_is_not_determinable():
    from replication.claims.compare import UNDEFINED
    for rule, pub in (("digits", "1.5"), ("holds", "holds"), ("at_most", "10")):
        assert compare(pub, UNDEFINED, rule).status == "not-determinable"


def test_tiny_values_keep_significant_digits():
    c = compare("5", 2.6e-4, "digits")
    assert c.status == "discrepant" and c.replicated == "0.00026"
