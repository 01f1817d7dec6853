"""Readings: the named interpretation choices where the paper is ambiguous.

Each axis has options; the first option listed in config is the *literal*
(baseline) reading. A stage computes its quantities under every combination of
the axes that affect it, and records the options in its tables; an axis that
does not affect a row is recorded as ``"*"``. A claim is therefore evaluated
under every reading that affects it and only those.
"""

import re
from dataclasses import dataclass
from itertools import product

from .registry import printed

ANY = "*"


@dataclass(frozen=True)
class Axis:
    """One interpretation choice.

    Attributes
    ----------
    name : str
    question : str
        What the paper leaves open.
    options : dict
        Option name -> what it means.
    affects : str
        What it changes downstream.
    """

    name: str
    question: str
    options: dict
    affects: str


AXES = {
    "lambdas": Axis(
        "lambdas", "Are the eigenvalues the exact roots of cos(l) cosh(l) = -1, or the "
        "rounded values printed after Eq. 6?",
        {"printed": "lambda_i = {lambda.1}, {lambda.2}, {lambda.3} as printed",
         "exact": "lambda_i = 1.8751, 4.6941, 7.8548 (roots of the frequency equation)"},
        "every modal coefficient (Eqs. 6-17), hence Eqs. 31-36 when the plant is computed"),
    "normalisation": Axis(
        "normalisation", "Eq. 7 says A_i = 1; with rounded lambdas the printed mode shapes are "
        "not exactly normalised. Keep A_i = 1, or renormalise?",
        {"closed_form": "A_i = 1/sqrt(l) (= 1 for l = 1 m), as printed",
         "renormalised": "A_i = 1/sqrt(int phi_i^2 dx) for the lambdas used"},
        "gamma_i and eta_i (Eq. 14 is not divided by int phi^2); nothing when lambdas are exact"),
    "beam_data": Axis(
        "beam_data", "Sec. 4 prints I, rho, J_b, J_tot and also the section and material they "
        "follow from; they agree only to about 1 %.",
        {"printed": "I = {beam.I}, rho = {beam.rho}, J_b = {beam.J_b}, J_tot = {beam.J_tot}",
         "derived": "I = b h^3/12, rho = density b h, J_b = rho l^3/3, J_tot = 2 J_b"},
        "every modal coefficient"),
    "payload_term": Axis(
        "payload_term", "Eq. 12 is printed as (m_p/rho) phi_i(l) int phi_i dx / int phi_i^2 dx, "
        "which is dimensionally consistent only for l = 1 m; the usual tip-mass term is "
        "(m_p/rho) phi_i(l)^2 / int phi_i^2 dx.",
        {"printed": "Gamma_i as printed in Eq. 12",
         "tip_mass": "Gamma_i = (m_p/rho) phi_i(l)^2 / int phi_i^2 dx"},
        "Gamma_i, hence omega-bar_i (Eq. 10) and beta_i (Eqs. 11, 16)"),
    "plant_parameters": Axis(
        "plant_parameters", "Is the nominal plant built from Eqs. 31-36 as printed (rounded), or "
        "from the modal model?",
        {"printed": "beta, eta, omega-bar of Eqs. 31-36 as printed",
         "computed": "beta, eta, omega-bar from the modal model under the modal readings"},
        "G(s), the corner plants and everything downstream"),
    "damping": Axis(
        "damping", "The model has no damping (zeta = 0), which puts every pole of G on the "
        "imaginary axis; does a small structural damping change the verdicts?",
        {"0.0": "zeta = 0, as printed"},
        "poles of G, relative errors near resonances, every stability verdict"),
    "relative_error": Axis(
        "relative_error", "Fig. 6 plots |(G_p - G)/G| for a 2 x 2 G; is the error taken entry by "
        "entry, or as the input-multiplicative sigma-bar(G^-1 (G_p - G)) of Sec. 4.2?",
        {"elementwise": "l_1 = max over plants and entries of |G_p,ij / G_ij - 1|",
         "sigma": "l_1 = max over plants of sigma-bar(G^-1 G_p - I)"},
        "l_1(omega) and whether W_m of Eq. 38 bounds it"),
    "loop": Axis(
        "loop", "The controllers are 2 x 2 but the arm has one torque (Eq. 19 multiplies by [1, 1]^T), "
        "and the paper never says how theta enters the loop.",
        {"literal": "unity feedback of the 2 x 2 G(s) of Eq. 41 (outputs Q_1, Q_2) with the 2 x 2 controller",
         "physical": "single-torque arm of Eqs. 9 and 13 measuring theta and y(l); tau = u_1 + u_2, "
                     "errors theta_d - theta and 0 - y(l)",
         "modal": "Eq. 19 as printed: tau = u_1 + u_2 drives Q_1, Q_2 through G(s) [1, 1]^T and the controller "
                  "measures Q_1, Q_2 (G_loop = G [1, 1]^T [1, 1], entry (i, j) = G_i1 + G_i2; Eqs. 42-43 print its "
                  "transpose, equal on the diagonal, the off-diagonal entries swapped). "
                  "W_m weights the two controller outputs u_1, u_2 before they add to tau (input-multiplicative, "
                  "Delta on u), W_p the two errors r - Q. The rigid-body mode cancels in Eq. 19, so theta is "
                  "unobservable and no theta_d step can be tracked: the time-response and PID claims are not "
                  "determinable under it"},
        "every closed-loop quantity: stability, mu, time responses, the Monte Carlo (the root loci of "
        "Figs. 8-9 use the G*_ij of Eqs. 42-43 as printed under every reading)"),
    "arm_model": Axis(
        "arm_model", "Eqs. 1-17 are not the Lagrangian model of a hub-driven beam with a tip mass: Eq. 1 loads the "
        "rotating frame with +rho x theta'' (the inertial load is -rho x theta''), alpha*_i (Eq. 11) leaves out the "
        "tip mass's coupling m_p l phi_i(l) that gamma_i (Eq. 14) includes, Eq. 2 leaves out the payload's m_p l^2, "
        "and the payload enters only through the diagonal Gamma_i. With the printed parameters the collocated "
        "tau -> theta has poles 7.8, 109.6 rad/s around zeros 10.2, 104.1 rad/s: not interlaced, which no passive "
        "collocated arm has. Which arm do the physical and modal loops close around?",
        {"printed": "Eqs. 9, 13 with the plant stage's beta, eta, omega-bar (Eqs. 31-36 or computed), J_tot and "
                    "phi_i(l)",
         "consistent": "the assumed-modes Lagrangian model (replication/model/arm.py): coordinates (theta, q_1, "
                       "q_2), M = [[J_h + rho l^3/3 + m_p l^2, c^T], [c, rho I + m_p phi(l) phi(l)^T]], c_i = rho "
                       "int x phi_i dx + m_p l phi_i(l), K = diag(0, rho omega_i^2), exact cantilever shapes, the "
                       "printed E, I, rho, l, m_p and J_h = J_m/n^2 = rho l^3/3 (the paper's ratio of 1). Its "
                       "clamped frequencies (theta held) converge from above to the roots of the exact frequency "
                       "equation of a clamped beam with a tip mass (tests/test_arm_model.py), and tau -> theta "
                       "interlaces for every number of modes and every corner of the +-25 % box of m_p, EI, rho, "
                       "J_h. Counterparts: its clamped frequencies are the omega-bar_i of Eqs. 35-36; beta_i "
                       "and eta_i, as coefficients of Eqs. 15-18, have none in this form (the payload couples "
                       "every pair of modes: no diag(beta) + 1 eta^T split; numerically the printed eta_i happen "
                       "to equal its couplings c_i), so Fig. 7's beta/eta perturbation is not determinable on "
                       "it. Its modal loop sees q only (theta eliminated, as Eq. 19 does for the printed arm)"},
        "the physical- and modal-loop rows of stability, mu, time responses and the PID (the literal loop is "
        "Eq. 41 itself and has no arm model), and the modal stage's omega-bar_i rows (Eqs. 35-36): the printed "
        "model's Eq. 10 under arm_model = printed, the consistent arm's clamped frequencies under consistent"),
    "controller_order": Axis(
        "controller_order", "Eq. 40 is called second order and Eq. 44 third order, but their residue "
        "matrices have rank 2 (nearly rank 1); the printed coefficients are rounded to two decimals.",
        {"exact": "the McMillan degree of the transfer matrices as printed",
         "rounded": "residue singular values below the fraction controllers.rank_tol_rounded of the largest "
                    "count as rounding error"},
        "the order claims of Eqs. 40 and 44"),
    "n12": Axis(
        "n12", "Eq. 28 puts W_u K S in N_12; the standard multiplicative-input-uncertainty N (Skogestad and "
        "Postlethwaite, Eq. 8.32) has W_m K S there.",
        {"eq28": "N_12 = W_u K S, as printed", "standard": "N_12 = W_m K S"},
        "the robust-performance mu of Fig. 10"),
    "delta_structure": Axis(
        "delta_structure", "The paper does not say whether the 2 x 2 input uncertainty Delta is full or one "
        "scalar per input.",
        {"full": "Delta a full complex 2 x 2 block", "diagonal": "Delta = diag(delta_1, delta_2), complex"},
        "RS and RP mu"),
    "uncertainty_model": Axis(
        "uncertainty_model", "Eq. 37 is a box of six real parameters (beta_i, eta_i, omega-bar_i within +-25 %), but "
        "the paper analyses it through the complex disc of W_m (Eq. 38), which does not cover the box (eq38.bounds), and "
        "one point of it (Fig. 7). Does Eq. 44 keep the closed loop stable over the box itself?",
        {"cover": "the disc |Delta| <= 1 weighted by W_m (Eq. 38) for RS and RP, the point beta = 1.2 beta-bar, "
                  "eta = 0.8 eta-bar for Fig. 7, as printed",
         "real_box": "the six parameters as real uncertain parameters on the box of Eq. 37 (replication.robust.ureal, "
                     "G(s) of Eq. 41 as an LFT); RS is 1 / the robust-stability margin of robstab (a mixed-mu upper "
                     "bound certifies the lower end, a destabilising parameter set confirmed by substitution the upper "
                     "end; where they straddle 1, a branch and bound of the box can certify it, and the value shown is then the "
                     "largest sub-box bound, not a mu of the whole box), Fig. 7's claim becomes 'some plant in the box "
                     "is unstable with Eq. 40', RP a mixed mu with the performance block full complex (at least NP); "
                     "undetermined where the bounds straddle 1 and are not resolved. The "
                     "consistent arm has no beta, eta: not determinable there"},
        "RS, RP and the all-achieved claim of Fig. 10, the margin of Sec. 4.3 and Fig. 7's claim. The margin of "
        "Sec. 4.3 ('the uncertainty may increase by a factor of 1/0.2 = 5') has one definition under both: "
        "1 / mu_Delta(N_11), the RS quantity of Eq. 25 (N_11 = W_m T_1 of Eq. 28 under the cover, for each "
        "delta_structure; the parameter box under real_box, robstab's margin as an interval [certified, "
        "confirmed]); the printed ||W_m T||_inf = 0.2 is compared as printed, with T = I - S the output-side "
        "complementary sensitivity of Sec. 3's stacked N"),
    "uncertainty_weight": Axis(
        "uncertainty_weight", "Eq. 38 is said to bound the relative errors of the 64 plants (Fig. 6); it does not "
        "(see eq38.bounds). Does our own synthesis change with a weight that does?",
        {"printed": "W_m of Eq. 38", "ucover": "an order-2 weight fitted by ucover to the 64 corner plants "
                                               "(sigma-bar form, finite grid points only)"},
        "our own mu-synthesis and its reductions"),
}

#: Axes that vary the model beyond anything the paper says (a damping other than its zeta = 0, the consistent
#: arm instead of Eqs. 1-17, the real box instead of the W_m disc, a fitted weight instead of Eq. 38); every other
#: axis reads one of the paper's own ambiguities. A claim reproduced only under a variation is reported as such.
MODEL_VARIATIONS = ("damping", "arm_model", "uncertainty_model", "uncertainty_weight")


def axis_kind(axis):
    """``"variation"`` for an axis of :data:`MODEL_VARIATIONS`, else ``"ambiguity"`` (a reading of the paper)."""
    if axis not in AXES:
        raise ValueError(f"axis: expected one of {list(AXES)}, got {axis!r}")
    return "variation" if axis in MODEL_VARIATIONS else "ambiguity"


MODAL_AXES = ("lambdas", "normalisation", "beam_data", "payload_term")
PLANT_AXES = ("plant_parameters",) + MODAL_AXES + ("damping",)
UNCERTAINTY_AXES = PLANT_AXES + ("relative_error",)
ALL_AXES = tuple(AXES)


_PRINTED_FIELD = re.compile(r"\{([a-z][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)+)\}")


def option_text(axis, option, registry=None):
    """Description of an option (damping values are described generically); ``{entry.id}`` in the
    text is the registry entry's value as printed, with its unit."""
    if axis == "damping":
        return "zeta = 0, as printed" if float(option) == 0 else f"modal damping zeta = {float(option):g}"
    return _PRINTED_FIELD.sub(lambda m: printed(m.group(1), registry), AXES[axis].options[option])


def _product(readings, axes):
    keys = list(axes)
    return [dict(zip(keys, combo)) for combo in product(*(readings[k] for k in keys))]


def modal_readings(readings):
    """Every combination of the modal axes configured in ``readings``."""
    return _product(readings, MODAL_AXES)


def plant_readings(readings):
    """Plant readings: printed parameters (modal axes irrelevant, ``"*"``) and, if
    configured, computed parameters under every modal reading; times damping."""
    out = []
    for pp in readings["plant_parameters"]:
        modal = ([{a: ANY for a in MODAL_AXES}] if pp == "printed" else modal_readings(readings))
        for m in modal:
            for z in readings["damping"]:
                out.append({"plant_parameters": pp, **m, "damping": z})
    return out


def uncertainty_readings(readings):
    """Plant readings times the relative-error forms."""
    return [{**p, "relative_error": r} for p in plant_readings(readings)
            for r in readings["relative_error"]]


def downstream_plant_readings(readings):
    """Plant readings of the controller stages: printed parameters, and computed ones at the
    literal modal reading only (the modal axes' effect is reported by the modal stage), times damping."""
    out = []
    for pp in readings["plant_parameters"]:
        modal = {a: ANY for a in MODAL_AXES} if pp == "printed" else {a: readings[a][0] for a in MODAL_AXES}
        for z in readings["damping"]:
            out.append({"plant_parameters": pp, **modal, "damping": z})
    return out


def literal_plant_reading(readings):
    """The literal plant reading: first configured plant parameters and damping, and the
    first modal options (``"*"`` for printed parameters, which no modal axis affects).

    It is the first of :func:`downstream_plant_readings`, and the reading that
    :func:`is_literal` accepts among them.
    """
    pp = readings["plant_parameters"][0]
    modal = {a: ANY for a in MODAL_AXES} if pp == "printed" else {a: readings[a][0] for a in MODAL_AXES}
    return {"plant_parameters": pp, **modal, "damping": readings["damping"][0]}


def baseline(readings):
    """The literal reading: the first configured option of every axis."""
    return {a: readings[a][0] for a in ALL_AXES}


def _literal_values(base, axis):
    """The one rule of literal-ness: an axis value is literal when it is ``"*"`` (the axis does not
    apply) or the literal (first configured) option, compared as :func:`axis_values` text."""
    return (ANY, base[axis])


def is_literal(reading, readings):
    """Whether ``reading`` is the literal one: each of its axes ``"*"`` or the first configured option."""
    base = axis_values(baseline(readings))
    return all(v in _literal_values(base, a) for a, v in axis_values(reading).items())


def literal_mask(df, base_reading, keep=()):
    """Rows of a table whose axis columns are ``"*"`` or the literal option (axes in ``keep`` unfiltered)."""
    base = axis_values(base_reading)
    mask = None
    for a in ALL_AXES:
        if a in df.columns and a not in keep:
            m = df[a].astype(str).isin(list(_literal_values(base, a)))
            mask = m if mask is None else mask & m
    return mask if mask is not None else df.index == df.index


def label(reading):
    """Human-readable label, e.g. ``"lambdas=exact, damping=0.02"``; ``"—"`` if none apply."""
    parts = [f"{k}={_fmt(v)}" for k, v in reading.items() if k in AXES and str(v) != ANY]
    return ", ".join(parts) if parts else "—"


def _fmt(v):
    return f"{float(v):g}" if isinstance(v, float) else str(v)


def axis_values(reading):
    """The reading's axis options as the text stored in tables (``0.02``, ``exact``, ``*``)."""
    return {a: _fmt(v) for a, v in reading.items() if a in AXES}


def matches(row, reading):
    """Whether a table row's axis columns agree with ``reading`` ("*" matches anything)."""
    return all(str(row[a]) in (ANY, _fmt(reading[a])) for a in reading if a in row)
