"""The published-values registry: coverage, validation, printed-number parsing."""

import re

import pytest
import yaml
from hypothesis import assume, given
from hypothesis import strategies as st

from replication.errors import RegistryError
from replication.claims.registry import (REGISTRY_PATH, entry, load_registry, parse_number, parse_registry,
                                         printed_decimals, printed_lambdas, printed_plant_parameters)
from replication.stages import AVAILABLE

GOOD = """entries:
- id: a.one
  location: Eq. 31
  quantity: something
  published: "1.15"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: beta, index: 1}
"""


def test_registry_covers_the_paper(registry):
    ids = {e.id for e in registry}
    assert len(registry) >= 40
    required = {"beam.I", "beam.rho", "beam.J_b", "beam.J_tot", "lambda.1", "lambda.2", "lambda.3",
                "ratio.omega2", "ratio.omega3", "eq7.A1", "eq31.beta1", "eq32.beta2", "eq33.eta1",
                "eq34.eta2", "eq35.omega1", "eq36.omega2", "eq37.box", "eq37.n_plants", "eq38.bounds",
                "eq39.W_p", "spec.overshoot", "spec.rise_time", "spec.ss_error", "dk.order", "eq40.K",
                "fig7.unstable", "fig8.KG_unstable", "eq44.K_hat", "fig9.stable", "ns.G", "ns.K_hat",
                "ns.K_hat_G", "ns.S", "ns.SG", "ns.K_hat_S", "ns.T", "fig10.NP", "fig10.RS", "fig10.RP",
                "fig10.WmT", "fig10.margin", "fig11.nominal_spec", "fig11.perturbed_spec",
                "fig12.suppressed", "fig12.perturbed_larger", "fig13.KS", "fig14.more_torque",
                "fig15.reduction", "appc.angle_oscillatory", "appc.tip_oscillatory", "appc.ss_error",
                "appc.more_torque", "w_u.weight", "pid.gains"}
    assert required <= ids, sorted(required - ids)


def test_published_values_are_strings_as_printed(registry):
    for e in registry:
        assert e.published is None or isinstance(e.published, str)
        assert e.published is not None or e.missing
    assert printed_lambdas(registry) == (1.88, 4.69, 7.85)
    assert printed_plant_parameters(registry) == {"beta": (1.15, 2.68), "eta": (0.83, -0.45),
                                                  "omega": (10.2, 104.1)}


def test_claims_name_known_stages(registry):
    later = {"controllers", "synthesis", "reduction", "rootlocus", "stability", "mu", "timeresp", "pid"}
    for e in registry:
        if not e.is_input:
            assert e.stage in set(AVAILABLE) | later, e.id


def test_si_values(registry):
    by = {e.id: e for e in registry}
    assert by["beam.I"].si_value() == pytest.approx(39.1e-12)
    assert by["beam.E"].si_value() == pytest.approx(210e9)
    assert by["beam.section"].si_value() == pytest.approx((1.0, 0.03, 0.0025))
    assert by["eq37.box"].si_value() == pytest.approx(0.25)


@pytest.mark.parametrize("text, value", [("39.1", 39.1), ("-0.45", -0.45), ("−0.45", -0.45),
                                         ("210 × 10^9", 210e9), ("2 × 10^-4", 2e-4), ("64", 64.0)])
def test_parse_number(text, value):
    assert parse_number(text) == pytest.approx(value)


def test_printed_decimals():
    assert printed_decimals("104.1") == 1
    assert printed_decimals("0.585") == 3
    assert printed_decimals("17") == 0
    with pytest.raises(ValueError):
        printed_decimals("stable")


def test_good_text_parses():
    (e,) = parse_registry(GOOD)
    assert e.id == "a.one" and e.line == 2


@pytest.mark.parametrize("old, new, match", [
    ("kind: value", "kind: guess", "kind"),
    ('published: "1.15"', "published: 1.15", "published"),
    ("location: Eq. 31", "location: equation thirty-one", "location"),
    ("rule: digits", "rule: vibes", "rule"),
    ("  stage: modal\n", "", "stage"),
    ('published: "1.15"', "published: null", "missing"),
    ("unit: \"-\"", "unit: furlongs", "unit"),
])
def test_malformed_entry_is_rejected_with_id_and_line(old, new, match):
    text = "entries:\n- id: fine.one\n  location: Eq. 7\n  quantity: q\n  published: \"1\"\n  unit: \"-\"\n" \
           "  kind: input\n  rule: input\n" + GOOD.split("\n", 1)[1].replace(old, new)
    with pytest.raises(RegistryError, match=rf"'a\.one' \(line 9\).*{match}"):
        parse_registry(text)


def test_duplicate_id_and_bad_yaml():
    with pytest.raises(RegistryError, match="duplicate"):
        parse_registry(GOOD + GOOD.split("\n", 1)[1])
    with pytest.raises(RegistryError, match="YAML"):
        parse_registry("entries: [")
    with pytest.raises(RegistryError, match="entries"):
        parse_registry("- 1")


def _edited_copy(tmp_path, name, old, new):
    """A copy of the package registry with the first ``old`` replaced by ``new``."""
    text = REGISTRY_PATH.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def test_a_load_reflects_the_file_it_reads(tmp_path):
    """Loading an edited copy returns the edit; the package registry and an untouched copy do not."""
    pristine = _edited_copy(tmp_path, "same.yaml", 'published: "1.88"', 'published: "1.88"')
    edited = _edited_copy(tmp_path, "edited.yaml", 'published: "1.88"', 'published: "1.87"')
    assert printed_lambdas(load_registry()) == (1.88, 4.69, 7.85)        # Sec. 2 as printed
    assert printed_lambdas(load_registry(pristine)) == (1.88, 4.69, 7.85)
    assert printed_lambdas(load_registry(edited)) == (1.87, 4.69, 7.85)
    assert entry("lambda.1", load_registry(edited)).published == "1.87"
    # an entry removed from a copy is gone from that copy's registry only
    text = REGISTRY_PATH.read_text(encoding="utf-8")
    start = text.index("- id: lambda.3")
    end = text.index("\n- id:", start + 1)
    short = tmp_path / "short.yaml"
    short.write_text(text[:start] + text[end + 1:], encoding="utf-8")
    assert len(load_registry(short)) == len(load_registry()) - 1
    with pytest.raises(KeyError, match="lambda.3"):
        entry("lambda.3", load_registry(short))
    assert entry("lambda.3", load_registry()).published == "7.85"


def test_a_second_load_of_an_edited_file_sees_the_edit(tmp_path):
    path = _edited_copy(tmp_path, "registry.yaml", 'published: "1.88"', 'published: "1.88"')
    assert printed_lambdas(load_registry(path))[0] == 1.88
    path.write_text(path.read_text(encoding="utf-8").replace('published: "1.88"', 'published: "1.87"', 1),
                    encoding="utf-8")
    assert printed_lambdas(load_registry(path))[0] == 1.87


@given(tol=st.one_of(st.floats(), st.integers(-3, 3), st.text(max_size=4)))
def test_tolerance_is_accepted_exactly_in_the_open_unit_interval(tol):
    """Any value, NaN, infinities, integers and text included: only 0 < tolerance < 1 parses."""
    text = GOOD.rstrip("\n") + f"\n  tolerance: {yaml.safe_dump(tol, default_flow_style=True).splitlines()[0]}\n"
    try:
        value = yaml.safe_load(text)["entries"][0]["tolerance"]
    except yaml.YAMLError:
        assume(False)    # a text the one-line dump cannot carry (e.g. "\n" dumps over two lines): not a case

    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value < 1
    if ok:
        assert parse_registry(text)[0].tolerance == value
    else:
        with pytest.raises(RegistryError, match=r"'a\.one' \(line \d+\).*tolerance"):
            parse_registry(text)


@given(number=st.floats(allow_nan=True, allow_infinity=True))
def test_a_digits_claim_needs_a_printed_number(number):
    """A `digits` claim's published value must be a printed decimal; nan, inf and exponents are not."""
    shown = repr(number)
    text = GOOD.replace('published: "1.15"', f'published: "{shown}"')
    printed = re.fullmatch(r"-?\d+(\.\d+)?", shown) is not None
    if printed:
        assert parse_registry(text)[0].published == shown
    else:
        with pytest.raises(RegistryError, match="published"):
            parse_registry(text)
