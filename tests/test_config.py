"""Configuration validation: defaults, one-line errors naming the key."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from replication.config import load_config, validate_config
from replication.errors import ConfigError


def test_defaults_fill_every_key():
    c = validate_config({})
    assert c["readings"]["lambdas"] == ["printed", "exact"]
    assert c["model"]["payload_mass"] is None
    assert c["comparison"]["rel_tol"] == 0.02


@pytest.mark.parametrize("config, key", [
    ({"model": {"payload_mass": -1}}, "model.payload_mass"),
    ({"model": {"uncertainty_box": 1.0}}, "model.uncertainty_box"),
    ({"model": {"uncertainty_box": 1.5}}, "model.uncertainty_box"),
    ({"readings": {"lambdas": ["rounded"]}}, "readings.lambdas"),
    ({"readings": {"damping": [1.2]}}, "readings.damping"),
    ({"grid": {"n_points": 3}}, "grid.n_points"),
    ({"grid": {"w_min": 10, "w_max": 1}}, "grid.w_max"),
    ({"colour": "red"}, "colour"),
    ({"model": {"mass": 1}}, "mass"),
])
def test_bad_values_give_one_line_naming_the_key(config, key):
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    msg = str(info.value)
    assert key in msg and "\n" not in msg


def test_enum_error_lists_allowed_values_and_given():
    with pytest.raises(ConfigError, match=r"expected one of printed, exact, got 'rounded'"):
        validate_config({"readings": {"lambdas": ["rounded"]}})


def test_load_config_file_and_overrides(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("model:\n  payload_mass: 0.3\n")
    c = load_config(f, {"grid.n_points": 400})
    assert c["model"]["payload_mass"] == 0.3 and c["grid"]["n_points"] == 400
    with pytest.raises(ConfigError, match="existing file"):
        load_config(tmp_path / "missing.yaml")
    f.write_text("model: [")
    with pytest.raises(ConfigError, match="YAML"):
        load_config(f)


@given(m=st.floats(allow_nan=False, allow_infinity=False), box=st.floats(allow_nan=False, allow_infinity=False))
def test_ranges_property(m, box):
    cfg = {"model": {"payload_mass": m, "uncertainty_box": box}}
    if m > 0 and 0 <= box < 1:
        assert validate_config(cfg)["model"]["payload_mass"] == m
    else:
        with pytest.raises(ConfigError):
            validate_config(cfg)
