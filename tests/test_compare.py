"""The status rule: edge cases and properties."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from replication.claims.compare import STATUSES, UNSTABLE, compare, round_printed, unstable_evidence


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


# --- one rule per kind of evidence (issue 23) -------------------------------------------------------------

@pytest.mark.parametrize("published, rule", [("5", "digits"), ("10", "at_most"), ("1", "below"),
                                             ("holds", "holds"), ("stable", "category")])
def test_an_unstable_loop_contradicts_every_rule(published, rule):
    """A quantity of an unstable loop has no value: whatever the claim's rule, it is contradicted, shown as
    "unstable" (never an inf that the digits rule would call discrepant and at_most contradicted)."""
    c = compare(published, UNSTABLE, rule)
    assert (c.status, c.replicated) == ("contradicted", "unstable")


def test_unstable_evidence_names_the_pole():
    assert unstable_evidence(1.518, "closed loop with Eq. 44") == "unstable, max Re p = 1.52 (closed loop with Eq. 44)"
    assert unstable_evidence(0.0, cls="marginal").startswith("not stable (poles on the imaginary axis)")


@pytest.mark.parametrize("published, bracket, status", [
    ("5", (0.0028, 1.336), "discrepant"),       # Sec. 4.3's margin against robstab's interval: 5 lies outside
    ("5", (0.0028, math.inf), "not-determinable"),   # no destabilising point found: 5 may lie inside
    ("5", (6.0, math.inf), "discrepant"),       # certified above the close band: every value exceeds it
    ("5", (4.6, 5.4), "reproduced"),            # every value rounds to 5
    ("5", (4.6, 5.6), "not-determinable"),      # 5.6 rounds to 6
    ("5", (4.0, 6.0), "not-determinable"),      # discrepant at both ends, on either side of 5
    ("104.1", (104.11, 104.14), "reproduced"),
    ("104.1", (104.16, 104.2), "close"),        # one side of the printed value, within 2 %
    ("104.1", (103.0, 104.5), "not-determinable"),
    ("1", (0.4, 0.9), "reproduced"),            # below: the whole interval below the threshold
    ("1", (1.4, 1.9), "contradicted"),
    ("1", (0.4, 1.9), "not-determinable"),
])
def test_a_bracket_decides_what_it_can(published, bracket, status):
    rule = "below" if published == "1" else "digits"
    c = compare(published, bracket[0], rule, bracket=bracket)
    assert c.status == status, c.reason
    assert c.replicated.startswith("[")


@given(st.floats(-1e3, 1e3), st.floats(0, 1e3), st.sampled_from(["5", "104.1", "0.83", "-0.45"]))
def test_a_decided_bracket_agrees_with_every_point_in_it(lo, width, published):
    """The bracket's status, when decided, is the status of each of its points (checked at 9 of them)."""
    hi = lo + width
    c = compare(published, lo, "digits", bracket=(lo, hi))
    if c.status != "not-determinable":
        for k in range(9):
            assert compare(published, lo + width * k / 8, "digits").status == c.status


def test_a_point_bracket_is_the_point():
    for v in (0.2, 4.9, 5.0, 5.2, 3838.6):
        assert compare("5", v, "digits", bracket=(v, v)).status == compare("5", v, "digits").status


def test_a_reversed_bracket_is_refused():
    with pytest.raises(ValueError, match="lower <= upper"):
        compare("5", 1.0, "digits", bracket=(2.0, 1.0))


def test_the_unstable_marker_is_not_the_stability_class():
    """A category claim whose printed value is the stability class "unstable" (Fig. 7) compares it as a value:
    the marker of an unstable loop's quantity is a different string."""
    assert UNSTABLE != "unstable"
    assert compare("unstable", "unstable", "category").status == "reproduced"
    assert compare("stable", "unstable", "category").status == "contradicted"


@given(st.floats(-50, 50), st.floats(0, 50), st.sampled_from(["1", "0", "-2.5", "10"]),
       st.sampled_from(["at_most", "below"]), st.booleans())
def test_a_decided_threshold_bracket_agrees_with_every_point(lo, width, published, rule, unbounded):
    hi = math.inf if unbounded else lo + width
    c = compare(published, lo, rule, bracket=(lo, hi))
    if c.status != "not-determinable":
        for x in [lo + (min(width, 1e3) * k / 8) for k in range(9)] + ([1e300] if unbounded else [hi]):
            assert compare(published, x, rule).status == c.status


@pytest.mark.parametrize("published, bracket, status", [
    ("0", (-0.004, 0.004), "reproduced"), ("0", (0.01, 0.02), "reproduced"), ("0", (0.6, math.inf), "discrepant"),
    ("-0.45", (-0.4469, -0.4451), "reproduced"), ("-0.45", (-0.5, -0.47), "discrepant")])
def test_brackets_at_zero_and_negative_values(published, bracket, status):
    assert compare(published, bracket[0], "digits", bracket=bracket).status == status


def test_a_diverging_value_is_discrepant_not_an_error():
    """A diverging simulation's 7.5e33 is compared (Decimal needs the precision), shown in 4 digits."""
    c = compare("5", 7.476e33, "digits")
    assert (c.status, c.replicated) == ("discrepant", "7.476e+33") and "e+35 %" in c.reason
    assert compare("5", 1e300, "digits", bracket=(6.0, 1e300)).status == "discrepant"


def test_an_integer_claim_shows_an_integer():
    assert compare("2", 4.0, "digits").replicated == "4"
    assert compare("1", 0.9961, "digits").replicated == "1.00"     # rounded, not an integer


def test_unstable_evidence_refuses_a_stable_class():
    with pytest.raises(ValueError, match="expected 'unstable' or 'marginal'"):
        unstable_evidence(-1.0, cls="stable")
