"""Exceptions of the replication package.

Each error subclasses a builtin so callers can catch it generically, and its
message names the offending key, the allowed values and the value received.
"""


class ConfigError(ValueError):
    """A configuration value is missing, of the wrong type or out of range."""


class RegistryError(ValueError):
    """An entry of the published-values registry is malformed."""


class OutputError(ValueError):
    """A workflow output (a table, a figure, the report) is missing or damaged: its content differs
    from its manifest, or it has none."""


class TableError(OutputError):
    """A results table is missing, damaged (its content differs from its manifest) or malformed."""


class ParameterError(ValueError):
    """A physical or model parameter is out of its admissible range."""


def require_positive(name, value):
    """Raise :class:`ParameterError` unless ``value`` is a finite number > 0.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : float
        Value to check.

    Returns
    -------
    float
        ``value`` as a float.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected a number > 0, got {value!r}") from None
    if not (v > 0 and v < float("inf")):
        raise ParameterError(f"{name}: expected a finite number > 0, got {value!r}")
    return v


def require_nonnegative(name, value):
    """Raise :class:`ParameterError` unless ``value`` is a finite number >= 0; returns it as a float."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected a number >= 0, got {value!r}") from None
    if not (v >= 0 and v < float("inf")):
        raise ParameterError(f"{name}: expected a finite number >= 0, got {value!r}")
    return v


def require_unit_interval(name, value):
    """Raise :class:`ParameterError` unless ``value`` is a number in [0, 1); returns it as a float."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected a number in [0, 1), got {value!r}") from None
    if not 0 <= v < 1:
        raise ParameterError(f"{name}: expected a number in [0, 1), got {value!r}")
    return v
