"""Configuration: loading, defaults and validation against ``config.schema.yaml``.

Errors are one line naming the key, the allowed values and the value given.
"""

import copy
from pathlib import Path

import jsonschema
import yaml

from .errors import ConfigError

SCHEMA_PATH = Path(__file__).with_name("config.schema.yaml")


def load_schema():
    """The configuration JSON schema as a dict."""
    return yaml.safe_load(SCHEMA_PATH.read_text(encoding="utf-8"))


def _fill_defaults(value, schema):
    if schema.get("type") == "object" or "properties" in schema:
        value = {} if value is None else value
        if isinstance(value, dict):
            for key, sub in schema.get("properties", {}).items():
                if key not in value and "default" in sub:
                    value[key] = copy.deepcopy(sub["default"])
                if key in value:
                    value[key] = _fill_defaults(value[key], sub)
    return value


def _describe(error):
    path = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    v, s, inst = error.validator, error.schema, error.instance
    if v == "enum":
        return f"config key '{path}': expected one of {', '.join(map(str, s['enum']))}, got {inst!r}"
    if v == "additionalProperties":
        allowed = ", ".join(s.get("properties", {}))
        extra = sorted(set(inst) - set(s.get("properties", {})))
        where = f"'{path}'" if path != "<top level>" else "at top level"
        return f"config key {where}: unknown key(s) {', '.join(map(repr, extra))}; allowed: {allowed}"
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        bounds = []
        for key, sym in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                         ("exclusiveMaximum", "<")):
            if key in s:
                bounds.append(f"{sym} {s[key]}")
        return f"config key '{path}': expected a value {' and '.join(bounds)}, got {inst!r}"
    if v == "type":
        return f"config key '{path}': expected {s['type']}, got {inst!r}"
    if v in ("minItems", "uniqueItems"):
        return f"config key '{path}': expected a non-empty list without repeats, got {inst!r}"
    return f"config key '{path}': {error.message}"


def validate_config(config):
    """Fill defaults into a copy of ``config`` and validate it.

    Parameters
    ----------
    config : dict or None

    Returns
    -------
    dict
        The validated configuration with every default filled in.

    Raises
    ------
    ConfigError
        One line naming the key, what was expected and what was given.
    """
    if config is not None and not isinstance(config, dict):
        raise ConfigError(f"config: expected a mapping of keys, got {type(config).__name__}")
    schema = load_schema()
    filled = _fill_defaults(copy.deepcopy(config or {}), schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(filled), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        raise ConfigError(_describe(errors[0]))
    g = filled["grid"]
    if not g["w_min"] < g["w_max"]:
        raise ConfigError(f"config key 'grid.w_max': expected a value > grid.w_min = {g['w_min']}, "
                          f"got {g['w_max']!r}")
    filled["readings"]["damping"] = [float(z) for z in filled["readings"]["damping"]]
    return filled


def load_config(path=None, overrides=None):
    """Read a YAML config file, apply dotted-key ``overrides`` and validate.

    Parameters
    ----------
    path : str or Path, optional
        Config file; None for an empty config (all defaults).
    overrides : dict, optional
        ``{"model.payload_mass": 0.3}`` style overrides.

    Returns
    -------
    dict
    """
    config = {}
    if path is not None:
        try:
            config = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
        except FileNotFoundError:
            raise ConfigError(f"config file: expected an existing file, got {str(path)!r}") from None
        except yaml.YAMLError as exc:
            raise ConfigError(f"config file {path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    for dotted, value in (overrides or {}).items():
        node = config
        keys = dotted.split(".")
        for k in keys[:-1]:
            node = node.setdefault(k, {})
            if not isinstance(node, dict):
                raise ConfigError(f"config key '{dotted}': '{k}' is not a mapping")
        node[keys[-1]] = value
    return validate_config(config)
