"""Stage ``redesign``: the paper's method (weights of Sec. 4.2, DK-iteration, reduction) applied to the
physically consistent arm, and checked as hard as the paper's claims.

The design model is the consistent two-mode arm (:mod:`replication.model.arm`) with the box of
Eq. 37 on m_p, EI, rho and J_h (:mod:`replication.model.uncertain_arm`), the third mode covered by
a constant additive weight, W_p of Eq. 39 and a constant W_u (:mod:`replication.analysis.redesign`).
The real parameters are covered by complex full blocks in the K-step (our ``musyn`` has no
G-scales). If the robust-performance mu at the configured box is not below 1, the largest box for
which DK-iteration reaches it is found by bisection.

Every design is checked: the RP, NP and RS mu peaks of the two-mode design problem (parameters
covered by complex blocks; refined peak search over omega >= 0); on the three-mode arm with the
parameters real, nominal stability, ``robstab`` over the box (certified lower end,
substitution-confirmed upper end), a seeded Monte Carlo (stability, the spec of Eq. 39 and the
torque budget), the step responses of the nominal, the worst and the worst stable corner plant, and
the peak torque (on a fine grid of the first seconds) against the configured budget. The published controllers of Eqs. 40 and 44, closed around the same
arm as the ``physical`` loop reading does (tau = u_1 + u_2), get the same checks.
"""

from itertools import product

import control
import numpy as np
import pandas as pd

from ..analysis.frequency import weight_limit
from ..analysis.loops import closed_loop_poles
from ..analysis.redesign import (MU_METHOD, closed_loop_mu, design_problem, loop_controller, neglected_mode_cover,
                                 np_design)
from ..analysis.timeresp import exact_final_angle, responses_many, step_metrics, time_grid
from ..analysis.uncertain_loops import closed_loop
from ..claims.registry import entry
from ..model.arm import CORNER_NAMES
from ..model.uncertain_arm import arm_at, arm_outputs, uncertain_arm
from ..model.weights import performance_weight_coefficients, template_parameters
from ..robust import musyn
from ..robust.lti import freqresp, refined_grid, stability_class
from ..robust.mu import mussv
from ..robust.reduce import reduce
from ..robust.robstab import robstab
from ..robust.ucover import ucover
from ..errors import ConfigError
from ..settings import settings
from . import paper
from .chain import consistent_arm, published_controllers, replace_modes

SUMMARY_COLUMNS = ["design", "quantity", "value", "text", "unit", "evidence"]
BISECTION_COLUMNS = ["step", "box", "rp_mu", "np_mu", "rs_mu", "k_order", "converged", "reached"]
RESPONSE_COLUMNS = ["design", "plant", "stable", "t", "theta", "y_tip", "tau"]
MU_COLUMNS = ["design", "omega", "rp_mu", "np_mu", "rs_mu"]
WEIGHT_COLUMNS = ["omega", "W_p", "W_m", "relative_error", "limit"]


def _corners():
    return [dict(zip(CORNER_NAMES, s)) for s in product((-1.0, 1.0), repeat=len(CORNER_NAMES))]


def _draws(n, seed):
    rng = np.random.default_rng(seed)
    return [dict(zip(CORNER_NAMES, rng.uniform(-1.0, 1.0, len(CORNER_NAMES)))) for _ in range(int(n))]


def _grid(problem, rd):
    poles = np.linalg.eigvals(problem.P.A)
    clusters = [p.imag * np.array([0.97, 0.99, 0.997, 1.0, 1.003, 1.01, 1.03]) for p in poles if p.imag > 0]
    return refined_grid(rd["w_min"], rd["w_max"], rd["n_points"], clusters)


class _Problem:
    """The inputs every design shares (arms, weights, grids)."""

    def __init__(self, config, registry):
        config = settings(config)
        rd = config.redesign
        self.rd = rd
        self.box = paper.uncertainty_box(config, registry)
        self.arm2 = consistent_arm(config, rd["damping"], registry)
        self.arm3 = replace_modes(self.arm2, 3)
        p = paper.weight_parameters("eq39.W_p", registry)
        self.Wp = performance_weight_coefficients(p["num_s"], p["num_0"], p["den_0"])
        self.theta_d = np.deg2rad(float(entry("fig11.step_input", registry).published))
        self.spec = paper.spec(config, registry)
        self.t = time_grid(rd["horizon"], rd["n_steps"])
        self.t_fine = time_grid(rd["torque_window"], rd["torque_steps"])
        self.cover_points = _corners() + _draws(rd["cover_draws"], rd["seed"])

    def problem(self, box):
        cover = neglected_mode_cover(self.arm2, box, self.cover_points, margin=self.rd["cover_margin"])
        return design_problem(self.arm2, box, self.Wp, self.rd["W_u"], cover.value, 0.0,
                              tuple(self.rd["noise"])), cover


def _synthesise(pr, box):
    """DK-iteration at ``box``, warm-started from an H-infinity design for NP alone (its D-scales are the
    first D-step's; the NP design is iteration 0 and is kept if no iteration improves on it)."""
    prob, cover = pr.problem(box)
    omega = _grid(prob, pr.rd)
    _, K0 = np_design(prob)
    res = musyn(prob.P, prob.nmeas, prob.ncon, prob.design_blk(), omega, max_iter=pr.rd["max_iter"],
                d_order_max=pr.rd["d_order_max"], verbose=False, K0=K0,
                d_band=(pr.rd["w_min"], pr.rd["w_max"]), mu_method=MU_METHOD)
    return prob, cover, omega, res


def rp_decision(peak, tol):
    """Whether a DK design reached RP mu < 1, decided only where ``tol`` (musyn's TolPerf: iterates
    closer than that are not told apart) cannot reverse it: "yes" when peak < 1 - tol, "no" when
    peak > 1 + tol, else "undecided"."""
    return "yes" if peak < 1 - tol else "no" if peak > 1 + tol else "undecided"


def _bisect(pr, first):
    """Largest box in [box_min, box] at which DK-iteration reaches RP mu < 1 (geometric bisection).

    A design whose RP mu lies within musyn's TolPerf of 1 (:func:`rp_decision`) decides neither side:
    the bisection stops there, and the box is reported as undecided rather than taken as one side."""
    rows = [first]
    lo, hi = pr.rd["box_min"], pr.box
    best = None
    for step in range(1, int(pr.rd["n_bisect"]) + 1):
        b = float(np.sqrt(lo * hi)) if step > 1 or best is not None else lo
        prob, _, omega, res = _synthesise(pr, b)
        npk = closed_loop_mu(prob, res.K, omega, "np")
        reached = rp_decision(res.peak_mu, res.tol_perf)
        rows.append({"step": step, "box": b, "rp_mu": res.peak_mu, "np_mu": npk.upper if npk else np.inf,
                     "rs_mu": np.nan, "k_order": res.K.nstates, "converged": res.converged, "reached": reached})
        if reached == "yes":
            best = (b, prob, omega, res)
            lo = b
        elif reached == "no":
            hi = b
            if best is None and step == 1:
                break                       # not even the smallest box: stop
        else:
            break                           # within TolPerf of 1: neither side is decided
    return rows, best


def _reduce(pr, prob, omega, K, mu_full):
    """Lowest balanced-truncation order (every order from 1 up is tried) whose controller keeps the
    nominal three-mode loop stable and the RP mu of the design problem within ``reduce_tol`` of the
    full order's (below 1 when the full order's is). The other verified properties (robstab, Monte
    Carlo, steps) are then computed for that controller, not imposed on the search.

    Returns
    -------
    (ReductionResult, MuPeak or None)
        None when even the full order's design loop is not stable (no mu peak is defined)."""
    tol = pr.rd["reduce_tol"]
    G3 = arm_outputs(pr.arm3)
    for order in range(1, K.nstates + 1):
        try:
            r = reduce(K, order)
        except ValueError:
            continue
        Kl = loop_controller(r.sys)
        if stability_class(closed_loop_poles(G3, Kl)) != "stable":
            continue
        limit = mu_full * (1 + tol) if mu_full >= 1 else min(mu_full * (1 + tol), 1.0)
        from ..robust.lti import lft_lower
        CL = lft_lower(prob.P, r.sys, prob.nmeas, prob.ncon)
        if np.max(mussv(freqresp(CL, omega), prob.design_blk(), lower=False, method=MU_METHOD).upper) > limit:
            continue                    # the grid's maximum is a lower bound of the peak: it fails
        pk = closed_loop_mu(prob, r.sys, omega, "design")
        if pk is not None and (pk.upper <= limit if mu_full >= 1 else pk.upper < limit):
            return r, pk
    return reduce(K, K.nstates), closed_loop_mu(prob, K, omega, "design")


def _spec_met(m, pr):
    sp = pr.spec
    return bool(m.bounded and m.overshoot <= sp["overshoot"] and m.rise_time <= sp["rise_time"]
                and abs(m.ss_error) <= sp["ss_error_fraction"] * pr.theta_d)


def _step(pr, G, K_loop):
    """The 35 deg step on the horizon grid (metrics, curves) and the peak |tau| over it and over a fine
    grid of the first ``torque_window`` seconds (the ZOH simulation is exact at the samples, and a
    controller's fast modes make the torque peak between the horizon grid's samples)."""
    return _steps(pr, [G], K_loop)[0]


def _steps(pr, Gs, K_loop):
    """:func:`_step` of each plant of ``Gs`` (simulated side by side: :func:`responses_many`)."""
    out = []
    for G, ((stable, theta, tip, tau), (_, _, _, fine)) in zip(Gs, responses_many(Gs, K_loop, pr.theta_d,
                                                                               [pr.t, pr.t_fine])):
        # the steady-state error from the exact final value of a stable loop, not the horizon's end
        m = step_metrics(pr.t, theta, pr.theta_d, stable,
                         final_value=exact_final_angle(G, K_loop, pr.theta_d, stable)[0])
        peak = float(max(np.max(np.abs(tau)), np.max(np.abs(fine))))
        out.append((stable, theta, tip, tau, m, peak))
    return out


def _montecarlo(pr, K_loop):
    """Seeded uniform draws of the physical box on the three-mode arm: (n, stable, spec met, worst max Re p)."""
    draws = _draws(pr.rd["montecarlo"], pr.rd["seed"] + 1)
    worst = -np.inf
    stable = []
    for d in draws:
        G = arm_outputs(arm_at(pr.arm3, pr.box, d))
        p = closed_loop_poles(G, K_loop)
        worst = max(worst, float(np.max(p.real)))
        if stability_class(p) == "stable":
            stable.append(G)
    n_spec = 0
    for i in range(0, len(stable), 64):        # 64 plants at a time: their responses are dropped at once
        n_spec += sum(_spec_met(m, pr) and peak <= pr.rd["torque_budget"]
                      for *_, m, peak in _steps(pr, stable[i:i + 64], K_loop))
    return len(draws), len(stable), n_spec, worst


def _row(design, quantity, value, unit="", evidence=""):
    """One summary row: numbers in ``value``, categories and truth values in ``text``."""
    if isinstance(value, (str, bool, np.bool_)):
        text = value if isinstance(value, str) else str(bool(value)).lower()
        return {"design": design, "quantity": quantity, "value": np.nan, "text": text, "unit": unit,
                "evidence": evidence}
    return {"design": design, "quantity": quantity, "value": float(value), "text": "", "unit": unit,
            "evidence": evidence}


def verify(pr, design, K_loop, prob=None, omega=None, order_note=""):
    """Summary rows, responses and mu curves of one controller (loop convention u = K (r - y))."""
    rows, resp, curves = [], [], []
    G3 = arm_outputs(pr.arm3)
    poles = closed_loop_poles(G3, K_loop)
    ns = stability_class(poles)
    rows.append(_row(design, "order", float(K_loop.nstates), "states", order_note))
    rows.append(_row(design, "nominal_stability", ns, "", f"max Re p = {np.max(poles.real):.4g} 1/s on the "
                     "three-mode arm"))
    if prob is not None and ns == "stable":
        Kd = loop_controller(K_loop)
        peaks = {}
        for what in ("design", "np", "rs"):
            pk = peaks[what] = closed_loop_mu(prob, Kd, omega, what)
            name = {"design": "rp_mu", "np": "np_mu", "rs": "rs_mu_complex"}[what]
            rows.append(_row(design, name, pk.upper if pk else np.inf, "",
                             (pk.describe() + " of the two-mode design problem, parameters covered by complex "
                              "blocks") if pk else "the two-mode design loop is not stable: no mu peak"))
    if prob is not None and ns == "stable" and peaks["design"] is not None:
        from ..robust.lti import lft_lower
        CL = lft_lower(prob.P, Kd, prob.nmeas, prob.ncon)
        F = freqresp(CL, omega)
        # (the curves keep their grid; the peaks above are refined)
        n = prob.n_par
        rp = mussv(F, prob.design_blk(), lower=False, method=MU_METHOD).upper
        npm = mussv(F[n + 1:, n + 2:], [[4, 2]], lower=False).upper
        rs = mussv(F[:n + 1, :n + 2], prob.rs_blk(), lower=False, method=MU_METHOD).upper
        curves += [{"design": design, "omega": w, "rp_mu": a, "np_mu": b, "rs_mu": c}
                   for w, a, b, c in zip(omega, rp, npm, rs)]
    if ns == "stable":
        rb = pr.rd["robstab"]
        res = robstab(closed_loop(uncertain_arm(pr.arm3, pr.box), K_loop),
                      omega=np.logspace(np.log10(pr.rd["w_min"]), np.log10(pr.rd["w_max"]), rb["n_points"]),
                      search_limit=rb["search_limit"], n_starts=rb["n_starts"], n_vertices=rb["n_vertices"],
                      n_refine=rb["n_refine"])
        lo, hi = res.margin
    else:
        lo, hi = 0.0, 0.0
        res = None
    rows.append(_row(design, "rs_margin_lower", lo, "box", res.report if res else "unstable at the centre"))
    rows.append(_row(design, "rs_margin_upper", hi, "box", res.report if res else "unstable at the centre"))
    n, n_stable, n_spec, worst = _montecarlo(pr, K_loop)
    rows.append(_row(design, "mc_stable_fraction", n_stable / n, "", f"{n_stable} of {n} draws of the three-mode "
                     f"box stable (largest Re p {worst:.4g} 1/s)"))
    rows.append(_row(design, "mc_spec_fraction", n_spec / n, "", f"{n_spec} of {n} draws meet the spec of Eq. 39 "
                     "and the torque budget"))
    stable, theta, tip, tau, m, peak = _step(pr, G3, K_loop)
    resp += [{"design": design, "plant": "nominal", "stable": bool(stable), "t": a, "theta": b, "y_tip": c, "tau": d}
             for a, b, c, d in zip(pr.t, theta, tip, tau)]
    for q, v, u in (("overshoot", m.overshoot, "%"), ("rise_time", m.rise_time, "s"),
                    ("ss_error", np.rad2deg(m.ss_error), "deg"), ("peak_torque", peak, "N m"),
                    ("peak_tip", float(np.max(np.abs(tip))), "m")):
        rows.append(_row(design, q, v, u, "nominal three-mode arm, 35 deg step"))
    rows.append(_row(design, "spec_met", _spec_met(m, pr), "",
                     f"overshoot <= {pr.spec['overshoot']:g} %, rise time <= {pr.spec['rise_time']:g} s, "
                     f"|e_ss| <= {pr.spec['ss_error_fraction']:g} theta_d"))
    rows.append(_row(design, "within_budget", bool(peak <= pr.rd["torque_budget"]), "",
                     (f"peak |tau| {peak:.4g} N m (fine grid) against {pr.rd['torque_budget']:g} N m" if stable else
                      f"the nominal closed loop is unstable: the torque diverges (budget {pr.rd['torque_budget']:g} N m)")))
    worst = stable_worst = None
    n_unstable = 0
    corners = list(_corners())
    steps = _steps(pr, [arm_outputs(arm_at(pr.arm3, pr.box, d)) for d in corners], K_loop)
    for d, (st, th, tp, ta, mm, pk) in zip(corners, steps):
        n_unstable += not st
        key = (not st, mm.overshoot if st else np.inf, pk if st else np.inf)
        if worst is None or key > worst[0]:
            worst = (key, d, th, tp, ta, mm, st, pk)
        if st and (stable_worst is None or key > stable_worst[0]):
            stable_worst = (key, d, th, tp, ta, mm, st, pk)
    for label, w in (("worst corner", worst), ("worst stable corner", stable_worst)):
        if w is None or (label == "worst stable corner" and w is worst):
            continue
        _, d, th, tp, ta, mm, st, pk = w
        corner = ", ".join(f"{k} {'+' if v > 0 else '-'}" for k, v in d.items())
        resp += [{"design": design, "plant": label, "stable": bool(st), "t": a, "theta": b, "y_tip": c, "tau": e}
                 for a, b, c, e in zip(pr.t, th, tp, ta)]
        tag = label.replace(" ", "_")
        note = f"corner ({corner}); {n_unstable} of {2 ** len(CORNER_NAMES)} corners unstable"
        rows.append(_row(design, f"{tag}_overshoot", mm.overshoot, "%", note + ("" if st else ": unstable")))
        rows.append(_row(design, f"{tag}_peak_torque", pk if st else np.inf, "N m", note))
    return rows, resp, curves


def controller_record(K, pr, design, box, mu):
    """The JSON-ready description of a design controller (inputs e, y(l); output tau)."""
    K = control.ss(K)
    return {"design": design,
            "A": K.A.tolist(), "B": K.B.tolist(), "C": K.C.tolist(), "D": K.D.tolist(),
            "inputs": [{"name": "e", "unit": "rad", "meaning": "theta_d - theta, hub-angle error"},
                       {"name": "y_tip", "unit": "m", "meaning": "tip deflection y(l) in the rotating frame"}],
            "outputs": [{"name": "tau", "unit": "N m", "meaning": "hub torque"}],
            "convention": "x' = A x + B [e; y_tip], tau = C x + D [e; y_tip] (continuous time, seconds)",
            "designed_for": {"box": box, "rp_mu": mu}}


def plant_record(pr):
    return {"model": "consistent assumed-modes arm (replication.model.arm.assumed_modes_arm)",
            "parameters": {k: float(v) for k, v in pr.arm2.parameters.items()},
            "units": {"E": "N/m^2", "I": "m^4", "rho": "kg/m", "length": "m", "J_h": "kg m^2", "m_p": "kg"},
            "design_modes": 2, "validation_modes": 3, "zeta": float(pr.arm2.zeta),
            "damping": "C = diag(0, 2 zeta rho omega_i) at the nominal rho, EI (held fixed over the box)",
            "uncertain": {"names": list(CORNER_NAMES), "relative_half_width": pr.box,
                          "EI": "E scaled, I fixed"},
            "outputs": ["theta [rad]", "y_tip [m]"], "input": "tau [N m]"}


def compute(config, registry=None):
    """Tables of the redesign stage: ``summary``, ``bisection``, ``weights``, ``mu``, ``responses`` and
    the ``controller`` record (a dict, written as JSON).

    Raises
    ------
    ConfigError
        If ``redesign.box_min`` is not below the uncertainty box (``model.uncertainty_box``, the
        paper's 25 % when null).
    """
    pr = _Problem(config, registry)
    if not pr.rd["box_min"] < pr.box:
        raise ConfigError(f"redesign.box_min: expected a value below the uncertainty box {pr.box:g} "
                          f"(model.uncertainty_box), got {pr.rd['box_min']:g}")
    rows, resp, curves = [], [], []
    w2, w3 = pr.arm2.free_frequencies(), pr.arm3.free_frequencies()
    rows.append(_row("weights", "mode_shift", float(np.max(np.abs(w3[:2] / w2 - 1))), "",
                     f"the three-mode arm's first two frequencies {w3[0]:.6g}, {w3[1]:.6g} rad/s against the "
                     f"two-mode arm's {w2[0]:.6g}, {w2[1]:.6g}: this Rayleigh-Ritz shift is not in W_a (which "
                     "covers the third mode's term only); a design box smaller than it does not contain the "
                     "three-mode arm, which only the verification on the three-mode arm (robstab, Monte Carlo, "
                     "steps) covers"))
    # weights and their compatibility (Sec. 4.2's S + T = I limit, tau -> theta)
    wgrid = np.logspace(np.log10(pr.rd["w_min"]), np.log10(pr.rd["w_max"]), 400)
    th = lambda a: control.ss(a.A, a.B, a.C[:1], a.D[:1])
    cov = ucover([th(arm_outputs(arm_at(pr.arm3, pr.box, d))) for d in pr.cover_points],
                 th(arm_outputs(pr.arm2)), int(pr.rd["ucover_order"]), omega=wgrid)
    a = np.abs(freqresp(pr.Wp, wgrid)[0, 0])
    l = cov.relative_error
    with np.errstate(invalid="ignore", divide="ignore"):
        lim = np.where(np.isfinite(l), a * l / (a + l), a)     # the tightest cover |W_m| = l(omega)
    lim_fit = weight_limit(cov.W, pr.Wp, wgrid)
    weights = pd.DataFrame({"omega": wgrid, "W_p": a, "W_m": cov.magnitude(wgrid), "relative_error": l,
                            "limit": lim}, columns=WEIGHT_COLUMNS)
    k, kf = int(np.argmax(lim)), int(np.argmax(lim_fit))
    M, wb, A = template_parameters(pr.Wp)
    rows.append(_row("weights", "W_p", float(wb), "rad/s", f"Eq. 39: M = {M:.4g}, omega_B = {wb:.4g} rad/s, "
                     f"A = {A:.3g}; |W_p(j infinity)| = 1/M = {1 / M:.4g} bounds NP from below for every proper "
                     "controller (S -> 1)"))
    rows.append(_row("weights", "W_u", float(pr.rd["W_u"]), "1/(N m)", "configured (redesign.W_u)"))
    rows.append(_row("weights", "compatibility_limit", float(lim[k]), "",
                     f"max over omega of |W_p| l / (|W_p| + l) = {lim[k]:.4g} at {wgrid[k]:.4g} rad/s, l = the "
                     "relative error of tau -> theta (three-mode box against the two-mode nominal, the tightest "
                     "input-multiplicative cover); above 1 no controller has |W_p S| and |W_m T| both <= 1 there "
                     f"(S + T = 1); with the order-{pr.rd['ucover_order']} ucover W_m instead: {lim_fit[kf]:.4g} at "
                     f"{wgrid[kf]:.4g} rad/s"))
    # DK at the configured box
    prob, cover, omega, res = _synthesise(pr, pr.box)
    rows.append(_row("weights", "W_a", cover.value, "rad or m per N m",
                     f"peak {cover.peak:.4g} of the third mode's term over {cover.n_points} points of the box "
                     f"(third mode {cover.frequencies[0]:.4g}-{cover.frequencies[1]:.4g} rad/s) times "
                     f"{cover.margin:g}"))
    gam, K_np = np_design(prob)
    pk_np = closed_loop_mu(prob, K_np, omega, "np")
    rows.append(_row("weights", "np_achievable", pk_np.upper if pk_np else np.inf, "",
                     f"NP of an H-infinity design for NP alone (K-step gamma {gam:.4g}, uncertainty channels "
                     f"scaled by 1e-3): the NP optimum of these weights is at most this and at least 1/M = "
                     f"{1 / M:.4g}; RP mu >= NP, so RP < 1 needs NP < 1"))
    npk = closed_loop_mu(prob, res.K, omega, "np")
    first = {"step": 0, "box": pr.box, "rp_mu": res.peak_mu, "np_mu": npk.upper if npk else np.inf,
             "rs_mu": np.nan, "k_order": res.K.nstates, "converged": res.converged,
             "reached": rp_decision(res.peak_mu, res.tol_perf)}
    designs = [("dk_box", prob, omega, res, pr.box)]
    if first["reached"] != "no":
        brows = [first]
    else:
        brows, best = _bisect(pr, first)
        if best is not None:
            b, p2, o2, r2 = best
            designs.append(("dk_largest", p2, o2, r2, b))
    largest = max([r["box"] for r in brows if r["reached"] == "yes"], default=np.nan)
    undecided = [r for r in brows if r["reached"] == "undecided"]
    not_reached = min([r["box"] for r in brows if r["reached"] == "no"], default=np.nan)
    searched = (f"searched from {pr.rd['box_min']:g} to {pr.box:g} by {len(brows) - 1} designs"
                if len(brows) > 1 else "no bisection (RP mu < 1 at the configured box, or redesign.n_bisect = 0)")
    tol = res.tol_perf
    rows.append(_row("bisection", "largest_box", largest, "box",
                     f"largest box (relative half-width) at which DK-iteration reached RP mu < 1 - {tol:g} (empty "
                     f"when none); the smallest box not reached (RP mu > 1 + {tol:g}): "
                     f"{f'{not_reached:.4g}' if np.isfinite(not_reached) else 'none'}; "
                     + (f"undecided (RP mu {undecided[0]['rp_mu']:.4g}, within musyn's TolPerf {tol:g} of 1) at "
                        f"the box {undecided[0]['box']:.4g}, where the bisection stopped; " if undecided else "")
                     + searched))
    rows.append(_row("bisection", "undecided_box", undecided[0]["box"] if undecided else np.nan, "box",
                     f"box at which the RP mu of the DK design lies within musyn's TolPerf ({tol:g}) of 1, so that "
                     "rounding could decide whether RP mu < 1 is reached (empty when none)"))
    controllers = {}
    for name, p_, o_, r_, b in designs:
        red, pk = _reduce(pr, p_, o_, r_.K, r_.peak_mu)
        rp_r = pk.upper if pk is not None else np.inf
        note = (f"balanced truncation of the order-{r_.K.nstates} DK controller (RP mu {r_.peak_mu:.4g}) to "
                f"{red.order}, the lowest order (all tried from 1) keeping the nominal three-mode loop stable "
                f"and the RP mu within {100 * pr.rd['reduce_tol']:g} %: a-priori bound {red.error_bound:.3g} on "
                f"||K - K_r||, RP mu {rp_r:.4g}" + ("" if pk is not None else " (design loop not stable)"))
        rr, rs_, cc = verify(pr, name, loop_controller(red.sys), p_, o_, note)
        rows += rr + [_row(name, "design_box", b, "box", f"DK-iteration at the box {b:.4g}")]
        resp += rs_
        curves += cc
        controllers[name] = controller_record(red.sys, pr, name, b, rp_r)
    ref = designs[0][1]
    for name, K in published_controllers(registry).items():
        K_loop = control.ss([], [], [], np.ones((1, 2))) * control.ss(K)
        rr, rs_, cc = verify(pr, name, control.ss(K_loop), ref, designs[0][2],
                             f"Eq. {name[2:]} as printed, tau = u_1 + u_2")
        rows += rr
        resp += rs_
        curves += cc
    return {"summary": pd.DataFrame(rows, columns=SUMMARY_COLUMNS),
            "bisection": pd.DataFrame(brows, columns=BISECTION_COLUMNS),
            "weights": weights,
            "mu": pd.DataFrame(curves, columns=MU_COLUMNS),
            "responses": pd.DataFrame(resp, columns=RESPONSE_COLUMNS),
            "controller": {"plant": plant_record(pr), "controllers": controllers}}
