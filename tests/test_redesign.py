"""The redesign (replication.analysis.redesign, stage redesign): the generalised plant against an
independent python-control interconnection and against the arm rebuilt at a parameter point; the
neglected-mode cover against the three-mode arm; and, on the fast workflow's outputs, every verified
property of the saved controller re-checked from results/redesign/controller.json alone (python-control
simulation, substitution into the rebuilt arm)."""

import json
import re

import control
import numpy as np
import pandas as pd
import pytest

from replication.analysis.redesign import SIGNS, design_problem, loop_controller, mode_residue, neglected_mode_cover
from replication.model.arm import assumed_modes_arm, hub_inertia_from_ratio
from replication.model.uncertain_arm import arm_at, arm_outputs
from replication.model.weights import performance_weight
from replication.robust.lti import freqresp, lft_upper

from .independent_norm import eigenvalues_with_bounds

DATA = dict(E=210e9, I=39.1e-12, rho=0.585, length=1.0, J_h=hub_inertia_from_ratio(0.585, 1.0), m_p=0.25)
W = np.array([0.03, 0.7, 3.0, 9.0, 14.1, 40.0, 66.3, 150.0, 900.0])
WP = performance_weight(1.1, 1.82, 2e-4 / 1.82)
WU, WA, WN = 0.01, 2e-3, (1e-5, 3e-5)


@pytest.fixture(scope="module")
def arm():
    return assumed_modes_arm(**DATA, n_modes=2, zeta=0.005)


def _nominal_interconnection(G):
    """[r; n_theta; n_y; tau] -> [z_e; z_u; e; y] built by control.interconnect from the arm and weights."""
    plant = control.ss(G.A, G.B, G.C, G.D, inputs=["tau"], outputs=["th", "yt"], name="G")
    wp = control.ss(WP)
    parts = [plant,
             control.ss(wp.A, wp.B, wp.C, wp.D, inputs=["err"], outputs=["ze"], name="Wp"),
             control.ss([], [], [], [[WU]], inputs=["tau"], outputs=["zu"], name="Wu"),
             control.summing_junction(inputs=["r", "-th"], output="err", name="s1"),
             control.ss([], [], [], [[1.0, -WN[0]]], inputs=["err", "nt"], outputs=["em"], name="s2"),
             control.ss([], [], [], [[1.0, WN[1]]], inputs=["yt", "ny"], outputs=["ym"], name="s3")]
    return control.interconnect(parts, inplist=["r", "nt", "ny", "tau"], outlist=["ze", "zu", "em", "ym"])


def test_nominal_channels_equal_an_independent_interconnection(arm):
    prob = design_problem(arm, 0.05, WP, WU, WA, 0.0, WN)
    n = prob.n_par
    F = freqresp(prob.P, W)
    ref = freqresp(_nominal_interconnection(arm_outputs(arm)), W)
    rows = [n + 1, n + 2, n + 3, n + 4]                   # z_e, z_u, e, y
    cols = [n + 2, n + 4, n + 5, n + 6]                   # r, n_theta, n_y, tau (d_i, weight 0, skipped)
    assert np.allclose(F[np.ix_(rows, cols)], ref, rtol=1e-8, atol=1e-12)
    # the neglected-mode channels: z_a = tau, and w_a adds W_a to theta (so -W_a to e) and to y
    assert np.allclose(F[n, n + 6], 1.0) and np.allclose(F[n + 3, n], -WA) and np.allclose(F[n + 4, n + 1], WA)


def test_closing_the_parameter_channels_gives_the_arm_at_that_point(arm):
    box = 0.25
    prob = design_problem(arm, box, WP, WU, WA, 0.0, WN)
    d = {"m_p": 0.7, "EI": -0.4, "rho": 0.9, "J_h": -1.0}
    delta = np.concatenate([np.full(k, d[name]) for name, k in prob.blocks])   # one real delta per repetition
    n = prob.n_par
    F = freqresp(prob.P, W)
    closed = lft_upper(F, np.diag(delta), n_out=n, n_in=n)        # the remaining inputs/outputs, (.., .., F)
    tau_to = closed[[n + 3 - n, n + 4 - n], n + 6 - n]             # e, y from tau
    G = freqresp(arm_outputs(arm_at(arm, box, d)), W)[:, 0]
    assert np.allclose(tau_to[0], -G[0], rtol=1e-7) and np.allclose(tau_to[1], G[1], rtol=1e-7)


def test_the_neglected_mode_term_is_the_third_resonance(arm):
    a3 = arm_outputs(arm_at(arm, 0.25, {}, n_modes=3))
    lam, r = mode_residue(a3)
    w = abs(lam.imag)
    term = lambda om: r[:, None] / (1j * om - lam) + r.conj()[:, None] / (1j * om - lam.conj())
    om = w * np.array([1.0, 1.003])
    R, G = term(om), freqresp(a3, om)[:, 0, :]
    # the three-mode arm minus its third-mode term has no resonance there: across 0.3 % of the mode's
    # frequency (its half-power width is 0.5 %) the rest barely moves while the term swings
    rest = G - R
    assert np.linalg.norm(rest[:, 1] - rest[:, 0]) < 1e-2 * np.linalg.norm(R[:, 1] - R[:, 0])
    R = R[:, 0]
    cover = neglected_mode_cover(arm, 0.25, [{}, {"EI": 1.0}, {"m_p": -1.0, "rho": -1.0}], margin=1.0)
    assert cover.peak == pytest.approx(max(cover.peak, np.linalg.norm(R)), rel=1e-12)
    assert cover.frequencies[0] < w < cover.frequencies[1] or np.isclose(cover.frequencies[0], w)


def test_loop_controller_signs():
    K = control.ss([], [], [], [[2.0, 5.0]])
    Kl = loop_controller(K)
    # u = K_loop (r - y), r = (theta_d, 0), y = (theta, y_tip): u = 2 (theta_d - theta) + 5 y_tip
    assert np.allclose(Kl.D, [[2.0, -5.0]]) and np.allclose(SIGNS @ SIGNS, np.eye(2))
    assert np.allclose(loop_controller(Kl).D, K.D)


# ---------------------------------------------------------------- the fast workflow's outputs

def _record(fast_run):
    tmp = fast_run[0]
    assert fast_run[4].returncode == 0, fast_run[4].stderr[-2000:]
    rec = json.loads((tmp / "results" / "redesign" / "controller.json").read_text())
    summary = pd.read_csv(tmp / "results" / "redesign" / "summary.csv")
    return rec, summary


def _value(summary, design, quantity):
    """The row's number, or its text when it has one."""
    sel = summary[(summary["design"] == design) & (summary["quantity"] == quantity)]
    assert len(sel) == 1, (design, quantity)
    text = sel["text"].iloc[0]
    return text if isinstance(text, str) and text else float(sel["value"].iloc[0])


def _plant(rec, deltas=None, n_modes=3):
    """tau -> (theta, y_tip) of the arm the record describes, rebuilt from its parameters alone."""
    p = dict(rec["plant"]["parameters"])
    box = rec["plant"]["uncertain"]["relative_half_width"]
    nominal = assumed_modes_arm(**p, n_modes=n_modes, zeta=rec["plant"]["zeta"])
    keys = {"m_p": "m_p", "EI": "E", "rho": "rho", "J_h": "J_h"}
    for nm, d in (deltas or {}).items():
        p[keys[nm]] *= 1 + box * d
    arm = assumed_modes_arm(**p, n_modes=n_modes, zeta=rec["plant"]["zeta"])
    n1 = n_modes + 1
    Minv = np.linalg.inv(arm.M)
    A = np.block([[np.zeros((n1, n1)), np.eye(n1)], [-Minv @ arm.K, -Minv @ nominal.C]])   # nominal damping
    B = np.r_[np.zeros(n1), Minv[:, 0]][:, None]
    C = np.vstack([np.eye(1, 2 * n1), np.r_[0.0, arm.phi_tip, np.zeros(n1)][None, :]])
    return control.ss(A, B, C, np.zeros((2, 1)), inputs=["tau"], outputs=["th", "yt"], name="arm")


def _assert_printed_max_re(summary, design, poles):
    """The summary's nominal_stability evidence "max Re p = X 1/s" (printed %.4g) is max Re of ``poles``,
    the loop rebuilt here from the record and the arm's parameters, to the half unit of X's last digit."""
    ev = summary[(summary["design"] == design) & (summary["quantity"] == "nominal_stability")]["evidence"].item()
    m = re.search(r"max Re p = (\S+) 1/s", ev)
    assert m, ev
    printed, got = float(m.group(1)), float(np.max(poles.real))
    half_unit = 0.5 * 10.0 ** (np.floor(np.log10(abs(printed))) - 3)
    assert abs(got - printed) <= half_unit * (1 + 1e-9), (design, got, ev)


def _is_minimal(A, B, C):
    """PBH: at each eigenvalue l of A, [A - l I, B] has full row rank and [A - l I; C] full column rank,
    by a margin over what rounding can hide: the smallest singular value must exceed the computed
    eigenvalue's LAPACK error bound (sigma_min moves by at most |l - l_computed|) plus a few EPS of the
    matrix (the SVD's own error)."""
    n = A.shape[0]
    eps = np.finfo(float).eps
    lam, bound = eigenvalues_with_bounds(A)
    for l, b in zip(lam, bound):
        for M in (np.hstack([A - l * np.eye(n), B]), np.vstack([A - l * np.eye(n), C])):
            if np.linalg.svd(M, compute_uv=False)[-1] <= b + 10 * n * eps * np.linalg.norm(M, 2):
                return False
    return True


def _closed(rec, design, G):
    """theta_d -> (theta, y_tip, tau) by control.interconnect, the controller from the record."""
    c = rec["controllers"][design]
    K = control.ss(np.array(c["A"]), np.array(c["B"]), np.array(c["C"]), np.array(c["D"]),
                   inputs=["e", "yt"], outputs=["tau"], name="K")
    err = control.summing_junction(inputs=["r", "-th"], output="e", name="err")
    return control.interconnect([G, K, err], inplist=["r"], outlist=["th", "yt", "tau"])


def test_saved_controller_is_what_the_summary_reports(fast_run):
    rec, summary = _record(fast_run)
    assert rec["plant"]["design_modes"] == 2 and rec["plant"]["validation_modes"] == 3
    assert [i["name"] for i in rec["controllers"]["dk_box"]["inputs"]] == ["e", "y_tip"]
    for design in rec["controllers"]:
        cl = _closed(rec, design, _plant(rec))
        poles = np.linalg.eigvals(cl.A)
        stable = np.max(poles.real) < 0
        assert stable == (_value(summary, design, "nominal_stability") == "stable")
        _assert_printed_max_re(summary, design, poles)
        # the summary's order is the controller's McMillan degree: the record's realization is minimal
        # (comparing the record's size with the summary alone would be one number written twice)
        c = rec["controllers"][design]
        A, B, C = (np.atleast_2d(np.array(c[k], dtype=float)) for k in "ABC")
        assert _is_minimal(A, B, C), design
        assert A.shape[0] == _value(summary, design, "order")
        if not stable:
            continue
        theta_d = np.deg2rad(35.0)
        t = np.linspace(0.0, 20.0, 4001)
        out = control.forced_response(cl, t, np.full_like(t, theta_d)).outputs
        th = out[0]
        tf = np.linspace(0.0, 3.0, 30001)                          # the torque peaks early and fast
        tau = np.r_[out[2], control.forced_response(cl, tf, np.full_like(tf, theta_d)).outputs[2]]
        assert 100 * (th.max() - theta_d) / theta_d == pytest.approx(_value(summary, design, "overshoot"),
                                                                     abs=0.5)
        assert np.abs(tau).max() == pytest.approx(_value(summary, design, "peak_torque"), rel=0.02)
        # the summary's steady-state error is the exact final value of the stable loop, theta_d (1 - T(0)):
        # here T(0) is python-control's DC gain of the loop rebuilt from the record (not the horizon's end)
        T0 = float(np.asarray(control.dcgain(cl)).reshape(-1)[0])
        assert np.rad2deg(theta_d * (1 - T0)) == pytest.approx(_value(summary, design, "ss_error"),
                                                               abs=1e-9 * 35.0)      # in deg, as the paper


def test_certified_margin_holds_by_substitution_and_mu_orders_hold(fast_run):
    rec, summary = _record(fast_run)
    rng = np.random.default_rng(11)
    for design in rec["controllers"]:
        lo = _value(summary, design, "rs_margin_lower")
        hi = _value(summary, design, "rs_margin_upper")
        assert 0 <= lo <= hi
        for _ in range(25):
            d = dict(zip(("m_p", "EI", "rho", "J_h"), lo * rng.uniform(-1, 1, 4)))
            cl = _closed(rec, design, _plant(rec, d))
            assert np.max(np.linalg.eigvals(cl.A).real) < 0, (design, d)
        # mu of the whole structure bounds mu of each sub-structure (NP: the performance block alone)
        rp, npk = _value(summary, design, "rp_mu"), _value(summary, design, "np_mu")
        assert rp >= npk * (1 - 1e-6)
        # (the record's designed_for.rp_mu is not compared with the summary's rp_mu: both are the same
        # number written by the same code; nothing independent of the stage recomputes a mu peak here)


def test_published_controllers_on_the_consistent_arm(fast_run):
    rec, summary = _record(fast_run)
    from replication.stages.chain import published_controllers
    for name, K in published_controllers().items():
        Ks = control.ss(K)
        Kl = control.ss(Ks.A, Ks.B, np.ones((1, 2)) @ Ks.C, np.ones((1, 2)) @ Ks.D, inputs=["e1", "e2"],
                        outputs=["tau"], name="K")
        # the physical loop reading: errors theta_d - theta and 0 - y_tip, tau = u_1 + u_2
        parts = [_plant(rec), Kl, control.summing_junction(inputs=["r", "-th"], output="e1", name="a"),
                 control.ss([], [], [], [[-1.0]], inputs=["yt"], outputs=["e2"], name="b")]
        cl = control.interconnect(parts, inplist=["r"], outlist=["th"])
        poles = np.linalg.eigvals(cl.A)
        stable = np.max(poles.real) < 0
        assert stable == (_value(summary, name, "nominal_stability") == "stable"), name
        _assert_printed_max_re(summary, name, poles)


def test_bad_redesign_input_names_the_key(arm):
    from replication.config import load_config
    from replication.errors import ConfigError
    from replication.robust.fitmag import fit_magnitude
    from replication.stages import redesign
    from pathlib import Path
    cfg = load_config(Path(__file__).resolve().parent.parent / "config" / "fast.yaml",
                      overrides={"redesign.box_min": 0.3})
    with pytest.raises(ConfigError, match=r"redesign\.box_min: expected a value below the uncertainty box 0\.25"):
        redesign.compute(cfg)
    with pytest.raises(ValueError, match="deltas: expected at least one"):
        neglected_mode_cover(arm, 0.25, [])
    with pytest.raises(ValueError, match="margin: expected a factor >= 1"):
        neglected_mode_cover(arm, 0.25, [{}], margin=0.5)
    with pytest.raises(ValueError, match=r"band: expected \(lo, hi\) with 0 < lo < hi"):
        fit_magnitude(np.logspace(-1, 1, 10), np.ones(10), 1, band=(1.0, 0.1))
