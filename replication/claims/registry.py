"""The published-values registry: loading, validation and printed-number parsing.

The registry (``replication/registry.yaml``) documents its own format at its
top. :func:`load_registry` parses its ``entries`` into frozen :class:`Entry` objects and
:func:`load_figures` its ``figures`` (the paper's captions) into :class:`Figure` objects;
both reject a malformed item with its id and line number.
"""

import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import yaml

from ..config import SAFE_LOADER
from ..errors import RegistryError

REGISTRY_PATH = Path(__file__).resolve().parent.parent / "registry.yaml"

KINDS = ("value", "bound", "inequality", "qualitative", "input")
RULES = ("digits", "category", "holds", "at_most", "below", "input")
NUMERIC_RULES = ("digits", "at_most", "below")
REQUIRED = ("id", "location", "quantity", "published", "unit", "kind", "rule")
OPTIONAL = ("stage", "replicated", "tolerance", "parameters", "missing", "note")
_LOCATION = re.compile(r"^(Eqs?\. \d+(-\d+)?|Figs?\. \d+(-\d+)?|Sec\. \d+(\.\d+)*|App\. [A-C])"
                       r"(, (Eqs?\. \d+(-\d+)?|Figs?\. \d+(-\d+)?|Sec\. \d+(\.\d+)*|App\. [A-C]))*$")
_ID = re.compile(r"^[a-z][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*$")

# Factors from the printed unit to SI.
UNIT_TO_SI = {"mm": 1e-3, "mm^3": 1e-3, "mm^4": 1e-12, "N/m^2": 1.0, "kg": 1.0, "kg/m": 1.0,
              "kg m^2": 1.0, "rad/s": 1.0, "-": 1.0, "%": 0.01, "s": 1.0, "deg": 1.0, "N m": 1.0}

_NUMBER = r"[-−]?\d+(?:\.\d+)?"
_SCI = re.compile(rf"^\s*({_NUMBER})\s*[×x]\s*10\^\(?({_NUMBER})\)?\s*$")
_PLAIN = re.compile(rf"^\s*({_NUMBER})\s*$")


def parse_number(text):
    """Parse a number as printed: ``"39.1"``, ``"-0.45"``, ``"210 × 10^9"``.

    Parameters
    ----------
    text : str

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``text`` is not a printed number.
    """
    t = str(text).replace("−", "-")
    m = _SCI.match(t)
    if m:
        return float(m.group(1)) * 10.0 ** float(m.group(2))
    m = _PLAIN.match(t)
    if m:
        return float(m.group(1))
    raise ValueError(f"expected a printed number like '39.1' or '210 × 10^9', got {text!r}")


def printed_decimals(text):
    """Number of decimals printed in ``text`` (``"104.1"`` -> 1, ``"64"`` -> 0)."""
    t = str(text).replace("−", "-").strip()
    if _SCI.match(t):
        raise ValueError(f"printed decimals are undefined for scientific notation {text!r}")
    if not _PLAIN.match(t):
        raise ValueError(f"expected a printed number, got {text!r}")
    return len(t.split(".")[1]) if "." in t else 0


@dataclass(frozen=True)
class Entry:
    """One published value or claim of the paper.

    Attributes mirror the registry fields documented at the top of
    ``registry.yaml``; ``line`` is the entry's line in that file.
    """

    id: str
    location: str
    quantity: str
    published: str | None
    unit: str
    kind: str
    rule: str
    stage: str | None = None
    replicated: dict = field(default_factory=dict)
    tolerance: float | None = None
    parameters: dict = field(default_factory=dict)
    missing: str | None = None
    note: str | None = None
    line: int = 0

    @property
    def is_input(self):
        return self.rule == "input"

    def si_value(self):
        """The printed value in SI units (a tuple for ``"a × b × c"`` dimensions)."""
        factor = UNIT_TO_SI[self.unit]
        text = str(self.published)
        if "×" in text and not _SCI.match(text.replace("−", "-")):
            per = 1e-3 if self.unit == "mm^3" else factor
            return tuple(parse_number(p) * per for p in text.split("×"))
        return parse_number(text) * factor


def _fail(entry_id, line, message):
    raise RegistryError(f"registry entry {entry_id!r} (line {line}): {message}")


def _check_fields(raw, line, name_field, required, optional, fail):
    """The item's name; a non-mapping, an unknown or a missing field calls ``fail``."""
    name = raw.get(name_field, f"<no {name_field}>") if isinstance(raw, dict) else "<not a mapping>"
    if not isinstance(raw, dict):
        fail(name, line, f"expected a mapping of fields, got {type(raw).__name__}")
    unknown = set(raw) - set(required) - set(optional)
    if unknown:
        fail(name, line, f"unknown field(s) {sorted(unknown)}; allowed: {', '.join(required + optional)}")
    for k in required:
        if k not in raw:
            fail(name, line, f"missing field {k!r}")
    return name


def _validate(raw, line):
    eid = _check_fields(raw, line, "id", REQUIRED, OPTIONAL, _fail)
    if not isinstance(eid, str) or not _ID.match(eid):
        _fail(eid, line, "id: expected dotted words of letters, digits and _ like 'eq31.beta1'")
    if not _LOCATION.match(str(raw["location"])):
        _fail(eid, line, f"location: expected the paper's labels like 'Eq. 32', 'Fig. 10', "
                         f"'Sec. 4.1', 'App. C', got {raw['location']!r}")
    if raw["kind"] not in KINDS:
        _fail(eid, line, f"kind: expected one of {', '.join(KINDS)}, got {raw['kind']!r}")
    if raw["rule"] not in RULES:
        _fail(eid, line, f"rule: expected one of {', '.join(RULES)}, got {raw['rule']!r}")
    if (raw["kind"] == "input") != (raw["rule"] == "input"):
        _fail(eid, line, "kind 'input' goes with rule 'input' and only with it")
    if raw["unit"] not in UNIT_TO_SI:
        _fail(eid, line, f"unit: expected one of {', '.join(UNIT_TO_SI)}, got {raw['unit']!r}")
    pub = raw["published"]
    if pub is None:
        if not raw.get("missing"):
            _fail(eid, line, "published: null needs a 'missing' field saying why")
    elif not isinstance(pub, str):
        _fail(eid, line, f"published: expected the value as printed, as a string, got {pub!r}")
    elif raw["rule"] in ("digits",):
        try:
            printed_decimals(pub)
        except ValueError as exc:
            _fail(eid, line, f"published: {exc}")
    elif raw["rule"] in ("at_most", "below"):
        try:
            parse_number(pub)
        except ValueError as exc:
            _fail(eid, line, f"published: {exc}")
    if raw["rule"] != "input":
        if not raw.get("stage"):
            _fail(eid, line, "stage: a compared entry needs the stage that computes it")
        rep = raw.get("replicated")
        if not isinstance(rep, dict) or "quantity" not in rep:
            _fail(eid, line, "replicated: expected {quantity: NAME[, index: I]}")
    tol = raw.get("tolerance")
    if tol is not None and not (isinstance(tol, (int, float)) and 0 < tol < 1):
        _fail(eid, line, f"tolerance: expected a relative tolerance in (0, 1), got {tol!r}")
    if raw["rule"] == "input" and pub is not None and not raw.get("parameters"):
        # A printed number (or dimensions); printed formulas carry `parameters` instead.
        try:
            Entry(**{k: raw.get(k) for k in REQUIRED}).si_value()
        except (ValueError, KeyError) as exc:
            _fail(eid, line, f"published: {exc}")
    fields = {k: raw[k] for k in raw}
    fields.setdefault("replicated", {})
    fields.setdefault("parameters", {})
    fields["replicated"] = fields["replicated"] or {}
    fields["parameters"] = fields["parameters"] or {}
    return Entry(line=line, **fields)


def parse_registry(text, source="<registry>"):
    """Parse and validate registry YAML text.

    Parameters
    ----------
    text : str
        YAML with a top-level ``entries`` list.
    source : str
        Name used in error messages.

    Returns
    -------
    tuple of Entry

    Raises
    ------
    RegistryError
        On malformed YAML, a malformed entry (with its id and line) or a duplicate id.
    """
    node, data = _yaml_with_lines(text, source)
    if not isinstance(data, dict) or not isinstance(data.get("entries"), list):
        raise RegistryError(f"{source}: expected a mapping with an 'entries' list")
    return _validated_items(node, data, "entries", _validate, lambda e: e.id,
                            lambda key, line, first: _fail(key, line, f"duplicate id (first at line {first})"))


def _yaml_with_lines(text, source):
    """The YAML node tree (for line numbers) and the data of ``text``."""
    try:
        return yaml.compose(text, Loader=SAFE_LOADER), yaml.load(text, Loader=SAFE_LOADER)  # noqa: S506 - a safe loader
    except yaml.YAMLError as exc:
        raise RegistryError(f"{source}: not valid YAML: {exc}".replace("\n", " ")) from None


def _validated_items(node, data, section, validate, key_of, duplicate):
    """Validate each item of list ``section`` with its line; a repeated key calls ``duplicate``."""
    seq = next(v for k, v in node.value if k.value == section)
    out, seen = [], {}
    for raw, item_node in zip(data[section], seq.value):
        line = item_node.start_mark.line + 1
        item = validate(raw, line)
        key = key_of(item)
        if key in seen:
            duplicate(key, line, seen[key])
        seen[key] = line
        out.append(item)
    return tuple(out)


FIGURE_REQUIRED = ("key", "location", "caption")
FIGURE_OPTIONAL = ("supplementary",)
_FIGURE_KEY = re.compile(r"^fig\d\d[a-z0-9_]*$")


@dataclass(frozen=True)
class Figure:
    """A figure the project draws, with the paper's caption (registry ``figures`` section).

    Attributes
    ----------
    key : str
        File stem of the drawn figure (``"fig06"``, ``"fig06_envelope"``).
    location : str
        The paper's label (``"Fig. 6"``).
    caption : str
        The caption as printed; for a supplementary figure, the project's own.
    supplementary : bool
        True for a figure this project adds (no caption in the paper).
    line : int
        Line of the item in the registry file.
    """

    key: str
    location: str
    caption: str
    supplementary: bool = False
    line: int = 0


def _figure_fail(key, line, message):
    raise RegistryError(f"registry figure {key!r} (line {line}): {message}")


def _validate_figure(raw, line):
    key = _check_fields(raw, line, "key", FIGURE_REQUIRED, FIGURE_OPTIONAL, _figure_fail)
    if not isinstance(key, str) or not _FIGURE_KEY.match(key):
        _figure_fail(key, line, "key: expected a figure file stem like 'fig06' or 'fig06_envelope'")
    if not _LOCATION.match(str(raw["location"])):
        _figure_fail(key, line, f"location: expected the paper's labels like 'Fig. 10', got {raw['location']!r}")
    if not isinstance(raw["caption"], str) or not raw["caption"].strip():
        _figure_fail(key, line, f"caption: expected non-empty text, got {raw['caption']!r}")
    sup = raw.get("supplementary", False)
    if not isinstance(sup, bool):
        _figure_fail(key, line, f"supplementary: expected true or false, got {sup!r}")
    return Figure(key=key, location=raw["location"], caption=raw["caption"], supplementary=sup, line=line)


def parse_figures(text, source="<registry>"):
    """Parse and validate the optional ``figures`` list of registry YAML text.

    Returns
    -------
    tuple of Figure
        Empty when the file has no ``figures`` section.

    Raises
    ------
    RegistryError
        On a malformed item (with its key and line) or a duplicate key.
    """
    node, data = _yaml_with_lines(text, source)
    if not isinstance(data, dict) or data.get("figures") is None:
        return ()
    if not isinstance(data["figures"], list):
        raise RegistryError(f"{source}: 'figures': expected a list, got {type(data['figures']).__name__}")
    return _validated_items(node, data, "figures", _validate_figure, lambda f: f.key,
                            lambda key, line, first: _figure_fail(key, line, f"duplicate key (first at line {first})"))


def load_figures(path=None):
    """The ``figures`` section of the registry file (default: the package's ``registry.yaml``)."""
    return _load(path, parse_figures)


def figure(key, figures=None):
    """The :class:`Figure` with file stem ``key``."""
    for f in figures or load_figures():
        if f.key == key:
            return f
    raise KeyError(f"registry: no figure with key {key!r}")


def printed(entry_id, registry=None):
    """An entry's value as printed, with its unit: ``"0.585 kg/m"``, ``"35 deg"``, ``"16"`` (unit ``-``)."""
    e = entry(entry_id, registry)
    return e.published if e.unit == "-" else f"{e.published} {e.unit}"


def load_registry(path=None):
    """Load the registry file (default: the package's ``registry.yaml``).

    The file is read on every call; parsing is cached on its content, so an edited
    file is never served stale.
    """
    return _load(path, parse_registry)


def _load(path, parser):
    """Read the file on every call; parse through a cache keyed on its content."""
    path = (Path(path) if path else REGISTRY_PATH).resolve()
    return _parse_cached(path.read_text(encoding="utf-8"), str(path), parser)


@lru_cache(maxsize=32)
def _parse_cached(text, source, parser):
    return parser(text, source=source)


def entry(entry_id, registry=None):
    """The entry with id ``entry_id``."""
    for e in registry or load_registry():
        if e.id == entry_id:
            return e
    raise KeyError(f"registry: no entry with id {entry_id!r}")


def printed_lambdas(registry=None):
    """The paper's rounded eigenvalues lambda_1..3 as floats (registry ``lambda.*``)."""
    return tuple(parse_number(entry(f"lambda.{i}", registry).published) for i in (1, 2, 3))


def printed_plant_parameters(registry=None):
    """Eqs. 31-36 as printed: dict with ``beta``, ``eta``, ``omega`` (two modes)."""
    ids = {"beta": ("eq31.beta1", "eq32.beta2"), "eta": ("eq33.eta1", "eq34.eta2"),
           "omega": ("eq35.omega1", "eq36.omega2")}
    return {k: tuple(parse_number(entry(i, registry).published) for i in v) for k, v in ids.items()}
