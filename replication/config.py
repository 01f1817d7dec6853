"""Configuration: loading, defaults and validation against ``config.schema.yaml``.

Errors are one line naming the key, the allowed values and the value given.
"""

import copy
import math
import re
from pathlib import Path

import jsonschema
import yaml

from .errors import ConfigError

SCHEMA_PATH = Path(__file__).with_name("config.schema.yaml")


class ConfigLoader(yaml.SafeLoader):
    """YAML loader for configuration: numbers as YAML 1.2 reads them (``3e-1``, ``1e3``
    are floats, not strings, as PyYAML's YAML 1.1 resolver would have them)."""


ConfigLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def parse_yaml(text):
    """Parse configuration YAML text with :class:`ConfigLoader`."""
    return yaml.load(text, Loader=ConfigLoader)  # noqa: S506 - a SafeLoader subclass


#: PyYAML's safe loader in libyaml (C) where PyYAML has it, else the pure-Python one: both build the
#: same data; the C one parses the registry in 20 ms instead of 280 ms, in every job that reads it.
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_schema():
    """The configuration JSON schema as a dict."""
    return yaml.load(SCHEMA_PATH.read_text(encoding="utf-8"), Loader=SAFE_LOADER)  # noqa: S506 - a safe loader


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


def _canonical(value, schema):
    """``value`` with every mapping's keys in the schema's order: equivalent configurations
    (reordered, or defaults written out) are equal, key order included, so the parameters
    Snakemake compares between runs do not change."""
    props = schema.get("properties")
    if isinstance(value, dict) and props:
        return {k: _canonical(value[k], props[k]) for k in props if k in value}
    if schema.get("type") == "integer" and isinstance(value, float) and value.is_integer():
        return int(value)                    # 2.0 and 1e3 are integers (JSON Schema agrees); keep them so
    if isinstance(value, list) and isinstance(schema.get("items"), dict):
        return [_canonical(v, schema["items"]) for v in value]
    return value


def _check_finite(node, path):
    """NaN and infinities are never a valid setting (JSON Schema bounds let NaN through)."""
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(v, f"{path}.{k}" if path else str(k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _check_finite(v, f"{path}[{i}]")
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(f"config key '{path}': expected a finite number, got {node!r}")


def _check_ranges(node, path):
    """Every ``X_min``/``X_max`` pair (``w_min``/``w_max`` of each grid) must satisfy min < max."""
    if not isinstance(node, dict):
        return
    for key, value in node.items():
        if key.endswith("_min") and f"{key[:-4]}_max" in node:
            hi = f"{key[:-4]}_max"
            lo_v, hi_v = value, node[hi]
            if isinstance(lo_v, (int, float)) and isinstance(hi_v, (int, float)) and not lo_v < hi_v:
                where = f"{path}." if path else ""
                raise ConfigError(f"config key '{where}{hi}': expected a value > {where}{key} = {lo_v!r}, "
                                  f"got {hi_v!r}")
        _check_ranges(value, f"{path}.{key}" if path else key)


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
    _check_finite(config or {}, "")
    if errors:
        raise ConfigError(_describe(errors[0]))
    _check_ranges(filled, "")
    filled = _canonical(filled, schema)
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
            config = parse_yaml(Path(path).read_text(encoding="utf-8")) or {}
        except (FileNotFoundError, IsADirectoryError, NotADirectoryError):
            raise ConfigError(f"config file: expected an existing file, got {str(path)!r}") from None
        except UnicodeDecodeError as exc:
            raise ConfigError(f"config file {path}: not UTF-8 text ({exc.reason})") from None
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
