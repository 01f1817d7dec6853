"""Typed, frozen configuration objects for the stages.

:func:`settings` turns a validated configuration (:func:`replication.config.validate_config`)
into nested frozen dataclasses generated from ``config.schema.yaml`` — one class per
schema object, one field per key, annotated with the key's type — so there is one place
that names the settings (the schema) and a stage reads ``config.mu_grid.w_min`` instead
of passing dictionaries and copies of their values around. Lists become tuples; values
are otherwise exactly those validated (no numeric conversion), so results do not change.

Each object is also a read-only mapping (``config["readings"]["loop"]``), so helpers that
take the reading options as a mapping accept it unchanged.

A stage's object holds only the sections its workflow rule passes: reading any other
raises, naming the section, instead of silently using its default — a value the rule
does not pass would not rerun the rule when changed.
"""

from collections.abc import Mapping
from dataclasses import fields, make_dataclass
from functools import lru_cache

from .config import load_schema, validate_config
from .errors import ConfigError

_TYPES = {"number": float, "integer": int, "string": str, "boolean": bool, "array": tuple, "object": dict}


class Node(Mapping):
    """Base of the generated configuration classes: attributes and read-only mapping access."""

    __slots__ = ()

    def __getitem__(self, key):
        if key not in self._names():
            raise KeyError(key)
        return getattr(self, key)

    def __iter__(self):
        return iter(self._present())

    def __len__(self):
        return len(self._present())

    def __contains__(self, key):
        return key in self._present()

    @classmethod
    def _names(cls):
        return [f.name for f in fields(cls)]

    def _present(self):
        """Names of the fields this object holds (sections not given to a stage left out)."""
        return [n for n in self._names() if not isinstance(getattr(self, n), Absent)]

    def to_dict(self):
        """A plain nested dict (tuples back to lists), e.g. to validate or serialise."""
        return {k: _plain(v) for k, v in self.items() if not isinstance(v, Absent)}


class Absent:
    """A section the stage was not given: any use raises :class:`ConfigError` naming it."""

    __slots__ = ("_name",)

    def __init__(self, name):
        object.__setattr__(self, "_name", name)

    def _fail(self, *args, **kwargs):
        raise ConfigError(f"config section {self._name!r}: not given to this stage (its rule does not pass it); "
                          "add it to the rule's params and the script's sections")

    __getitem__ = __iter__ = __len__ = __contains__ = _fail

    def __getattr__(self, name):
        if name.startswith("__"):                      # copy, pickle and friends probe dunders
            raise AttributeError(name)
        self._fail()

    def __repr__(self):
        return f"Absent({self._name!r})"

    def __reduce__(self):
        return (Absent, (self._name,))

    def __eq__(self, other):
        return isinstance(other, Absent) and other._name == self._name

    def __hash__(self):
        return hash(("Absent", self._name))


def _plain(v):
    if isinstance(v, Node):
        return v.to_dict()
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    return v


def _annotation(schema):
    t = schema.get("type")
    types = t if isinstance(t, list) else [t]
    py = [(_TYPES.get(x, object) if x != "null" else type(None)) for x in types if x]
    if not py:
        return object
    ann = py[0]
    for extra in py[1:]:
        ann = ann | extra
    return ann


@lru_cache(maxsize=None)
def _classes():
    """Settings class and one class per section, generated from the schema."""
    schema = load_schema()

    def build(name, node):
        spec, nested = [], {}
        for key, sub in node.get("properties", {}).items():
            if sub.get("properties"):
                nested[key] = build(_class_name(key), sub)
                spec.append((key, nested[key]))
            else:
                spec.append((key, _annotation(sub)))
        cls = make_dataclass(name, spec, bases=(Node,), frozen=True, slots=True)
        cls.__module__ = __name__
        cls.__doc__ = node.get("description", f"Configuration section {name}.")
        cls._nested = nested
        globals()[name] = cls                          # importable by name: objects pickle
        return cls

    return build("Settings", schema)


def _class_name(key):
    return "".join(part.capitalize() for part in key.split("_")) + "Settings"


def _freeze(cls, value):
    kwargs = {}
    for f in fields(cls):
        v = value[f.name]
        sub = cls._nested.get(f.name)
        if sub is not None:
            kwargs[f.name] = _freeze(sub, v)
        elif isinstance(v, list):
            kwargs[f.name] = tuple(tuple(x) if isinstance(x, list) else x for x in v)
        else:
            kwargs[f.name] = v
    return cls(**kwargs)


def settings(config, sections=None):
    """The typed, frozen configuration of a stage.

    Parameters
    ----------
    config : dict or Node
        A configuration (validated here, defaults filled), or a :class:`Node` already
        (returned unchanged when ``sections`` is None).
    sections : sequence of str, optional
        The sections the stage is given; the others become :class:`Absent`. Default: all.

    Returns
    -------
    Node
        Instance of the generated ``Settings`` class (``.readings``, ``.model``,
        ``.mu_grid`` ...).

    Raises
    ------
    ConfigError
        On an invalid configuration, or an unknown section name in ``sections``.
    """
    if isinstance(config, Node) and sections is None:
        return config
    raw = config.to_dict() if isinstance(config, Node) else dict(config or {})
    cls = _classes()
    names = [f.name for f in fields(cls)]
    if sections is not None:
        unknown = sorted(set(sections) - set(names))
        if unknown:
            raise ConfigError(f"config sections {unknown}: expected some of {', '.join(names)}")
    full = _freeze(cls, validate_config(raw))
    if sections is None:
        return full
    return cls(**{n: (getattr(full, n) if n in sections else Absent(n)) for n in names})


def stage_settings(params):
    """The settings of a workflow job from its rule's ``params`` (a mapping or Snakemake's
    params object): exactly the config sections the rule passes, each validated."""
    keys = list(params.keys())
    names = [f.name for f in fields(_classes())]
    given = {k: dict(params[k]) for k in keys if k in names}
    return settings(given, sections=tuple(given))
