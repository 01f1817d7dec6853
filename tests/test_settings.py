"""Typed, frozen stage settings: generated from the schema, immutable, only the sections given."""

import dataclasses
from pathlib import Path

import pytest
import yaml

from replication.config import load_config
from replication.errors import ConfigError
from replication.settings import Node, settings, stage_settings

REPO = Path(__file__).resolve().parent.parent
SCHEMA = yaml.safe_load((REPO / "replication" / "config.schema.yaml").read_text())


def _keys(node):
    return list(node.get("properties", {}))


def test_fields_are_the_schema_keys_in_order():
    s = settings({})
    assert list(s) == _keys(SCHEMA)
    for section in _keys(SCHEMA):
        sub = SCHEMA["properties"][section]
        if sub.get("properties"):
            assert list(s[section]) == _keys(sub), section


def test_values_are_the_validated_configuration_with_lists_as_tuples():
    raw = load_config(REPO / "config" / "fast.yaml")
    s = settings(raw)
    assert s.mu_grid.n_points == raw["mu_grid"]["n_points"] == 200
    assert s.readings.loop == tuple(raw["readings"]["loop"])
    assert s.to_dict() == raw                                    # nothing converted, nothing lost
    assert s["readings"]["damping"] == s.readings.damping        # read-only mapping access too
    assert {**s.model} == raw["model"]


def test_settings_are_frozen_and_hashable():
    s = settings({})
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.mu_grid.w_min = 1.0
    with pytest.raises(TypeError):
        s["mu_grid"] = None                                      # no item assignment either
    assert hash(s.mu_grid) == hash(settings({}).mu_grid)


def test_a_stage_holds_only_the_sections_its_rule_passes():
    s = stage_settings({"readings": {"loop": ["physical"]}, "mu_grid": {"n_points": 50}, "stages": ["mu"]})
    assert s.mu_grid.n_points == 50 and s.readings.loop == ("physical",)
    with pytest.raises(ConfigError, match="'model'.*not given"):
        s.model.payload_mass
    with pytest.raises(ConfigError, match="'weights'"):
        s["weights"]["W_u"]


def test_invalid_input_is_a_one_line_error():
    with pytest.raises(ConfigError, match="mu_grid.w_max"):
        settings({"mu_grid": {"w_min": 10.0, "w_max": 1.0}})
    with pytest.raises(ConfigError, match="bogus"):
        settings({}, sections=("readings", "bogus"))


def test_idempotent_and_a_node():
    s = settings({})
    assert isinstance(s, Node) and settings(s) is s
    assert settings(s, sections=("readings",)).readings == s.readings


def test_settings_pickle_copy_and_list_only_what_they_hold():
    import copy
    import pickle
    s = stage_settings({"readings": {}, "mu_grid": {"n_points": 60}})
    assert pickle.loads(pickle.dumps(s)) == s and copy.deepcopy(s) == s
    assert list(s) == ["readings", "mu_grid"] and "model" not in s and len(s) == 2
    full = settings({})
    assert pickle.loads(pickle.dumps(full)) == full
