"""Comparison of a replicated value with a published one: the status rule.

Statuses, in the order they are decided:

``not-determinable``
    The paper does not give the value (``published: null``), or the stage found
    the quantity undefined under the reading (it reports :data:`UNDEFINED`, e.g.
    the angle of a loop reading that has no angle), or the value is known only as
    an interval that straddles a status boundary (below).
``pending``
    The stage that computes the value does not exist yet, or produced no value.
``reproduced``
    ``digits``: equal after rounding to the printed decimals; ``category``:
    equal text; ``holds``/``at_most``/``below``: the stated relation is true.
``close``
    ``digits`` only: not equal at the printed digits, but
    |replicated - published| <= tol * |published| (tol default 2 %).
``discrepant``
    ``digits`` only: outside the tolerance.
``contradicted``
    ``category``, ``holds``, ``at_most``, ``below``: computed false. Also, under
    every rule, a quantity of a closed loop that is not stable (the stage reports
    :data:`UNSTABLE`): an unstable loop has no overshoot, rise time, steady-state
    error, H-infinity norm, mu peak or stability margin, and the claim presupposes
    one. Every such claim of that loop gets this status with the same evidence
    (:func:`unstable_evidence`). Not so a claim that compares two loops (a perturbed response larger than
    the nominal one, more torque than another controller): with one of them unstable the comparison is
    undefined, and the stage reports :data:`UNDEFINED` (``not-determinable``).

One rule per kind of evidence:

*a number*
    the rules above.
*an interval* ``[lower, upper]`` (a robstab margin: certified lower end,
    substitution-confirmed upper end; a mu bracket)
    the status every value of the interval would get, when it is the same for all of
    them (the published value lies outside it, or the whole interval lies on one
    side of the rule's threshold, or inside the printed rounding); otherwise
    ``not-determinable`` with both ends (:func:`compare` with ``bracket``).
*an unstable loop*
    ``contradicted``, as above.
*undefined*
    ``not-determinable``.

The rule lives in this module (``replication/claims/compare.py``); the claims
table applies it to every row (:mod:`replication.claims.evaluate`).
"""

import math
from dataclasses import dataclass
from decimal import ROUND_HALF_UP, Decimal, localcontext

from .registry import parse_number, printed_decimals

STATUSES = ("reproduced", "close", "discrepant", "contradicted", "not-determinable", "pending")


def status_rank(status):
    """Position of ``status`` in :data:`STATUSES` (0 = reproduced, the most favourable); unknown statuses
    rank last. The order that defines a claim's best and worst verdict."""
    return STATUSES.index(status) if status in STATUSES else len(STATUSES)
#: Value a stage reports for a quantity that its reading leaves undefined.
UNDEFINED = "undefined"
#: Value a stage reports for a quantity of a closed loop that is not stable (a step-response metric, a norm,
#: a mu peak, a margin): no finite value exists, and the claim that presupposes one is contradicted.
#: (Distinct from the stability class "unstable" that category claims compare as a value.)
UNSTABLE = "unstable loop"


def unstable_evidence(max_real_pole, loop="the closed loop", cls="unstable"):
    """The one evidence text of every quantity of a loop that is not stable: ``"unstable, max Re p = 1.52
    (...)"``; ``cls="marginal"`` for poles on the imaginary axis (no step response settles either)."""
    if cls not in ("unstable", "marginal"):
        raise ValueError(f"cls: expected 'unstable' or 'marginal', got {cls!r}")
    what = "unstable" if cls == "unstable" else "not stable (poles on the imaginary axis)"
    return f"{what}, max Re p = {max_real_pole:.3g} ({loop})"
DEFAULT_REL_TOL = 0.02
_TRUE = {"true", "holds", "yes", "1"}
_FALSE = {"false", "fails", "no", "0"}


@dataclass(frozen=True)
class Comparison:
    """Outcome of comparing one replicated value with its published value.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.
    replicated : str
        The replicated value as shown (rounded to the printed digits plus two
        more for numbers).
    abs_error, rel_error : float
        ``replicated - published`` and its ratio to |published| (NaN when not numeric).
    reason : str
        One sentence saying why the status follows.
    """

    status: str
    replicated: str
    abs_error: float = math.nan
    rel_error: float = math.nan
    reason: str = ""


def round_printed(value, decimals):
    """Round half away from zero to ``decimals`` places, as a printed number would be."""
    q = Decimal(1).scaleb(-decimals)
    with localcontext() as ctx:            # enough digits for any finite double (quantize needs them all)
        ctx.prec = 420
        return float(Decimal(repr(float(value))).quantize(q, rounding=ROUND_HALF_UP))


def _as_bool(value):
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value in (0, 1):
        return bool(value)
    t = str(value).strip().lower()
    if t in _TRUE:
        return True
    if t in _FALSE:
        return False
    raise ValueError(f"expected a truth value (true/false), got {value!r}")


def _fmt(value, decimals):
    """The printed decimals plus two, or three significant digits when that would show 0; an integer value of
    an integer claim (no printed decimals, e.g. an order) as an integer."""
    if not math.isfinite(value):
        return str(value)
    if abs(value) >= 1e9:
        return f"{value:.4g}"
    if decimals == 0 and value == round(value):
        return str(int(value))
    if value != 0 and abs(value) < 10.0 ** (-(decimals + 2)):
        return f"{value:.3g}"
    return f"{value:.{decimals + 2}f}"


def _pct(rel):
    """A relative error as shown in a reason: ``+0.64 %``, ``+1.5e+35 %`` for a diverging value."""
    return f"{100 * rel:+.2f} %" if abs(rel) < 1e6 else f"{100 * rel:+.3g} %"


def compare(published, replicated, rule, rel_tol=DEFAULT_REL_TOL, available=True, stage=None, bracket=None):
    """Status of a replicated value against a published one.

    Parameters
    ----------
    published : str or None
        The value as printed; None when the paper does not give it.
    replicated : float, bool, str or None
        The value computed by the pipeline; None when it has not been computed.
    rule : {"digits", "category", "holds", "at_most", "below"}
        The comparison rule of the registry entry.
    rel_tol : float
        Relative tolerance of ``close`` for the ``digits`` rule.
    available : bool
        Whether the stage that computes the value exists.
    stage : str, optional
        Name of that stage, for the reason of a ``pending`` status.
    bracket : (float, float), optional
        The value is known only to lie in [lower, upper] (``upper`` may be inf): the status is the one
        every value of the interval gets, or ``not-determinable`` when they differ (numeric rules only;
        ``replicated`` is then ignored but for the ``pending`` check).

    Returns
    -------
    Comparison

    Raises
    ------
    ValueError
        For an unknown rule, or a replicated value of the wrong type for the rule.
    """
    if rule not in ("digits", "category", "holds", "at_most", "below"):
        raise ValueError(f"rule: expected digits, category, holds, at_most or below, got {rule!r}")
    if not 0 < rel_tol < 1:
        raise ValueError(f"rel_tol: expected a number in (0, 1), got {rel_tol!r}")
    shown = "" if replicated is None else str(replicated)
    if published is None:
        return Comparison("not-determinable", shown, reason="the paper does not give this value")
    if isinstance(replicated, str) and replicated == UNDEFINED:
        return Comparison("not-determinable", UNDEFINED, reason="undefined under this reading (see evidence)")
    if isinstance(replicated, str) and replicated == UNSTABLE:
        return Comparison("contradicted", "unstable", reason="the closed loop is not stable: the quantity has no "
                          "finite value, and the claim presupposes one (see evidence)")
    if not available or replicated is None or (isinstance(replicated, float) and math.isnan(replicated)):
        where = f"stage {stage!r}" if stage else "its stage"
        return Comparison("pending", shown, reason=f"{where} has not computed it yet")

    if rule == "category":
        ok = str(replicated).strip().lower() == str(published).strip().lower()
        return Comparison("reproduced" if ok else "contradicted", str(replicated),
                          reason=f"computed {replicated!r}, published {published!r}")
    if rule == "holds":
        ok = _as_bool(replicated)
        return Comparison("reproduced" if ok else "contradicted", "holds" if ok else "fails",
                          reason="the statement is computed " + ("true" if ok else "false"))

    if bracket is not None and rule in NUMERIC:
        return _compare_bracket(published, bracket, rule, rel_tol)
    pub = parse_number(published)
    rep = float(replicated)
    abs_err = rep - pub
    rel_err = abs_err / abs(pub) if pub != 0 else (0.0 if rep == 0 else math.inf)
    if rule in ("at_most", "below"):
        ok = rep <= pub if rule == "at_most" else rep < pub
        sign = "<=" if rule == "at_most" else "<"
        return Comparison("reproduced" if ok else "contradicted", f"{rep:.4g}", abs_err, rel_err,
                          f"computed {rep:.4g} {sign} {published} is {'true' if ok else 'false'}")
    decimals = printed_decimals(published)
    shown = _fmt(rep, decimals)
    if math.isfinite(rep) and round_printed(rep, decimals) == round_printed(pub, decimals):
        return Comparison("reproduced", shown, abs_err, rel_err,
                          f"rounds to the printed {published}")
    if pub == 0:
        # No relative scale: "close" means within tol in the printed unit's last digit.
        ok = abs(abs_err) <= rel_tol * 10.0 ** (-decimals)
    else:
        ok = abs(rel_err) <= rel_tol
    if ok:
        return Comparison("close", shown, abs_err, rel_err,
                          f"differs by {_pct(rel_err)}, within {100 * rel_tol:g} %")
    return Comparison("discrepant", shown, abs_err, rel_err,
                      f"differs by {_pct(rel_err)}, outside {100 * rel_tol:g} %")


NUMERIC = ("digits", "at_most", "below")


def fmt_bracket(lower, upper):
    """An interval as shown: ``"[0.0028, 1.336]"``."""
    return f"[{lower:.4g}, {upper:.4g}]" if math.isfinite(upper) else f"[{lower:.4g}, unbounded)"


def _compare_bracket(published, bracket, rule, rel_tol):
    """Status of a value known only to lie in ``bracket`` (see :func:`compare`)."""
    lo, hi = (float(b) for b in bracket)
    if not (lo <= hi) or math.isnan(lo):
        raise ValueError(f"bracket: expected lower <= upper, got [{lo!r}, {hi!r}]")
    shown = fmt_bracket(lo, hi)
    pub = parse_number(published)
    if rule in ("at_most", "below"):
        sign = "<=" if rule == "at_most" else "<"
        holds = (lambda x: x <= pub) if rule == "at_most" else (lambda x: x < pub)
        if holds(hi):
            return Comparison("reproduced", shown, reason=f"every value in {shown} is {sign} {published}")
        if not holds(lo):
            return Comparison("contradicted", shown, reason=f"no value in {shown} is {sign} {published}")
        return Comparison("not-determinable", shown, reason=f"the interval {shown} straddles {published}: "
                          f"some of its values are {sign} {published}, others not")
    ends = [compare(published, x, rule, rel_tol) for x in (lo, hi)]
    same_side = (lo - pub) * (hi - pub) > 0 or lo == hi
    if ends[0].status == ends[1].status and (ends[0].status == "reproduced" or same_side) and math.isfinite(hi):
        st = ends[0].status
        if st == "reproduced":
            why = f"every value in {shown} rounds to the printed {published}"
        elif st == "close":
            why = f"every value in {shown} is within {100 * rel_tol:g} % of {published}"
        else:
            why = (f"every value in {shown} differs from {published} by more than {100 * rel_tol:g} % "
                   f"(by {100 * (ends[0].rel_error if abs(ends[0].rel_error) < abs(ends[1].rel_error) else ends[1].rel_error):+.2f} % at the nearest end)")
        return Comparison(st, shown, reason=why)
    if not math.isfinite(hi) and ends[0].status == "discrepant" and lo > pub:
        return Comparison("discrepant", shown, reason=f"every value in {shown} exceeds {published} by more "
                          f"than {100 * rel_tol:g} %")
    return Comparison("not-determinable", shown, reason=f"the interval {shown} straddles a status boundary "
                      f"(its ends are {ends[0].status} and {ends[1].status} against {published})")


def decision_margin(published, replicated, rule, rel_tol=DEFAULT_REL_TOL):
    """Relative distance of a numeric replicated value from the nearest boundary at which its status would
    change (the fragility of the status, against the method's accuracy).

    ``digits``: those edges of the printed value's rounding interval (reproduced) and of the ``close``
    band published (1 +- rel_tol) at which the status changes; ``at_most`` / ``below``: the published
    value itself. The distance is
    |replicated - boundary| / |replicated| (the boundary's magnitude when the value is 0).

    Returns
    -------
    float
        NaN for a rule without a numeric boundary (``holds``, ``category``: their stages state the margin
        of the number they are decided from), for an undefined or non-finite value, or when the paper
        gives no value.
    """
    if published is None or rule not in ("digits", "at_most", "below"):
        return math.nan
    if isinstance(replicated, str) or replicated is None:
        return math.nan
    rep = float(replicated)
    if not math.isfinite(rep):
        return math.nan
    pub = parse_number(published)
    if rule in ("at_most", "below"):
        bounds = [pub]
    else:
        half = 0.5 * 10.0 ** (-printed_decimals(published))
        centre = round_printed(pub, printed_decimals(published))
        bounds = [centre - half, centre + half]
        bounds += [pub * (1 - rel_tol), pub * (1 + rel_tol)] if pub != 0 else [-rel_tol * 2 * half, rel_tol * 2 * half]
        # keep the points where the status does change (the close band can lie inside the rounding interval)
        eps = 1e-9 * max(abs(pub), half)
        bounds = [b for b in bounds if compare(published, b - eps, rule, rel_tol).status
                  != compare(published, b + eps, rule, rel_tol).status]
    if not bounds:
        return math.nan
    scale = abs(rep) if rep != 0 else max(abs(b) for b in bounds) or 1.0
    return float(min(abs(rep - b) for b in bounds) / scale)
