"""The readings ``loop: modal`` and ``arm_model: consistent``, against independent constructions.

* ``loop: modal`` is Eq. 19 as printed: tau = u_1 + u_2 drives Q_1, Q_2 through G(s) [1, 1]^T and the
  controller measures Q_1, Q_2, so G_loop = G(s) [1, 1]^T [1, 1]. It is checked against Eq. 19 solved by
  hand (the 2 x 2 system of Eq. 18) and the roots of D(s) of Eq. 20.
* ``arm_model: consistent`` is the assumed-modes Lagrangian arm, rebuilt here from its energies: coordinates
  (theta, q_1, q_2), M = [[J_h + rho l^3/3 + m_p l^2, c^T], [c, rho I + m_p phi(l) phi(l)^T]],
  c_i = rho int_0^l x phi_i dx + m_p l phi_i(l), K = diag(0, rho omega_i^2), C = diag(0, 2 zeta rho omega_i),
  with our own clamped-free mode shapes (roots of 1 + cos cosh = 0 by Brent's method, normalised by
  quadrature), the printed E, I, rho, l, m_p of Sec. 4 (typed in) and J_h = rho l^3 / 3 (ratio 1).

Closed loops, norms and responses are python-control's (``feedback``, ``norm``, ``forced_response``) on
these hand-built models with the printed Eqs. 40 and 44 realised by Gilbert's method (tests/test_stages.py).
The consistent arm is not stabilised by Eq. 44 on either loop, so the stable branches of the mu and
time-response stages are exercised with a collocated PD controller of our own: as ``ours`` of the mu stage,
and in place of Eq. 44 in the time-response stage.
"""

import re

import control
import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import quad
from scipy.optimize import brentq

from replication.claims.compare import UNSTABLE
from replication.config import ConfigError, validate_config

from .independent_norm import assert_hinf_norm
from .test_stages import (  # noqa: F401  (cfg, csv_dir, modal, coefficients, plants, parameters: fixtures)
    BETA, E, ETA, I_PRINTED, K44_DEN, LAMBDA_TEXTBOOK, M_P, OMEGA, RHO, SECTION_M, THETA_D, J_TOT,
    _q, arm_state_space, assert_same_poles, cfg, classify, closed_loop, coefficients, csv_dir, k40_ss, k44_ss,
    modal, parameters, plants, step_responses)

LENGTH = SECTION_M[0]                          # l = 1 m (Sec. 4)
J_H = RHO * LENGTH ** 3 / 3                    # J_m / n^2 = J_b (the paper's ratio J_m / (J_b n^2) = 1)
ANY = "*"
MODAL_AXES = ("lambdas", "normalisation", "beam_data", "payload_term")


# ---------------------------------------------------------------------------------------------
# Independent constructions
# ---------------------------------------------------------------------------------------------
def eq19_q_over_tau(beta, eta, omega, zeta, s):
    """Q / tau by solving Eq. 18 for two modes by hand (Cramer's rule), with the damping of the package's
    damped readings, beta_i (s^2 + 2 zeta w_i s + w_i^2); at zeta = 0 this is Eq. 19 with D(s) of Eq. 20."""
    (b1, b2), (e1, e2), (w1, w2) = beta, eta, omega
    a1 = b1 * (s ** 2 + 2 * zeta * w1 * s + w1 ** 2) + e1 * s ** 2
    a2 = b2 * (s ** 2 + 2 * zeta * w2 * s + w2 ** 2) + e2 * s ** 2
    # [[a1, e2 s^2], [e1 s^2, a2]] Q = tau [1, 1]^T
    D = a1 * a2 - e1 * e2 * s ** 4
    return np.array([(a2 - e2 * s ** 2) / D, (a1 - e1 * s ** 2) / D])


def eq20_polynomial(beta, eta, omega, zeta=0.0):
    """D(s) of Eq. 20 (damped as above) as polynomial coefficients."""
    (b1, b2), (e1, e2), (w1, w2) = beta, eta, omega
    a1 = np.array([b1 + e1, 2 * zeta * b1 * w1, b1 * w1 ** 2])
    a2 = np.array([b2 + e2, 2 * zeta * b2 * w2, b2 * w2 ** 2])
    return np.polysub(np.polymul(a1, a2), [e1 * e2, 0, 0, 0, 0])


def cantilever_roots(n):
    """The first n roots of 1 + cos(L) cosh(L) = 0, each bracketed within 1.2 of (k + 1/2) pi."""
    f = lambda x: 1.0 + np.cos(x) * np.cosh(x)
    return np.array([brentq(f, (k + 0.5) * np.pi - 1.2, (k + 0.5) * np.pi + 1.2, xtol=1e-15, rtol=1e-15)
                     for k in range(n)])


def mode_shape(lam, length=LENGTH):
    """phi(x) = A (cosh - cos - sigma (sinh - sin))(lam x / l), sigma = (cosh lam + cos lam)/(sinh lam + sin lam),
    A from int_0^l phi^2 dx = 1 by quadrature."""
    sigma = (np.cosh(lam) + np.cos(lam)) / (np.sinh(lam) + np.sin(lam))
    def unit(x):
        z = lam * x / length
        return np.cosh(z) - np.cos(z) - sigma * (np.sinh(z) - np.sin(z))
    A = 1.0 / np.sqrt(quad(lambda x: unit(x) ** 2, 0, length, epsabs=1e-14, epsrel=1e-13)[0])
    return lambda x: A * unit(x)


def consistent_matrices(zeta, n=2, m_p=M_P, J_h=J_H):
    """(M, K, C, phi_i(l)) of the assumed-modes arm, coordinates (theta, q_1..q_n)."""
    lam = cantilever_roots(n)
    phis = [mode_shape(li) for li in lam]
    tip = np.array([p(LENGTH) for p in phis])
    c = np.array([RHO * quad(lambda x: x * p(x), 0, LENGTH, epsabs=1e-14, epsrel=1e-13)[0] for p in phis])
    c = c + m_p * LENGTH * tip
    w = (lam / LENGTH) ** 2 * np.sqrt(E * I_PRINTED / RHO)                   # Eq. 6
    M = np.zeros((n + 1, n + 1))
    M[0, 0] = J_h + RHO * LENGTH ** 3 / 3 + m_p * LENGTH ** 2
    M[0, 1:] = M[1:, 0] = c
    M[1:, 1:] = RHO * np.eye(n) + m_p * np.outer(tip, tip)
    K = np.diag(np.r_[0.0, RHO * w ** 2])
    C = np.diag(np.r_[0.0, 2 * zeta * RHO * w])
    return M, K, C, tip


def consistent_state_space(zeta, n=2):
    """tau -> all of (theta, q, y(l)), states (theta, q, theta', q')."""
    M, K, C, tip = consistent_matrices(zeta, n)
    Mi = np.linalg.inv(M)
    n1 = n + 1
    A = np.block([[np.zeros((n1, n1)), np.eye(n1)], [-Mi @ K, -Mi @ C]])
    B = np.r_[np.zeros(n1), Mi[:, 0]][:, None]
    Cout = np.vstack([np.hstack([np.eye(n1), np.zeros((n1, n1))]), np.r_[0.0, tip, np.zeros(n1)][None, :]])
    return control.ss(A, B, Cout, np.zeros((n1 + 1, 1)))


def consistent_loop(zeta, loop, n=2):
    """The 2 x 2 loop plant on the consistent arm: outputs (theta, y(l)) or (q_1, q_2), tau = u_1 + u_2."""
    P = consistent_state_space(zeta, n)
    if loop == "physical":
        return control.ss(P.A, P.B @ np.ones((1, 2)), P.C[[0, n + 1]], np.zeros((2, 2)))
    # the modal loop sees q only: the rigid mode (theta, q = 0) is unobservable from it; python-control's
    # minimal realisation (SLICOT TB01PD) removes it, as Eq. 19 removes theta from the printed model
    Pq = control.minreal(control.ss(P.A, P.B, P.C[[1, 2]], np.zeros((2, 1))), tol=1e-9, verbose=False)
    assert Pq.nstates == 2 * n
    return control.ss(Pq.A, Pq.B @ np.ones((1, 2)), Pq.C, np.zeros((2, 2)))


KP, KD, N_FILTER, KY = 2.5, 1.8, 50.0, 5.0


def pd_controller():
    """A collocated PD of our own: u_1 = (kp + kd s / (1 + s/N)) e_1, u_2 = ky e_2, as a one-state system
    (kd s / (1 + s/N) = kd N - kd N^2 / (s + N))."""
    return control.ss([[-N_FILTER]], [[1.0, 0.0]], [[-KD * N_FILTER ** 2], [0.0]],
                      [[KP + KD * N_FILTER, 0.0], [0.0, KY]])


def _weight(num, den):
    w = control.ss(control.tf(num, den))
    return control.append(w, w)


def wp_s(G, K):
    """diag(W_p, W_p) (I + G K)^-1, W_p = (s/1.1 + 1.82) / (s + 2e-4) (Eq. 39)."""
    return _weight([1 / 1.1, 1.82], [1, 2e-4]) * control.feedback(control.ss([], [], [], np.eye(2)), G * K)


def wm_t(G, K):
    """diag(W_m, W_m) G K (I + G K)^-1, W_m = 0.25 ((s + 1000)/(s + 50))^2 (Eq. 38)."""
    wm = 0.25 * control.tf([1, 1000], [1, 50]) ** 2
    wm = control.ss(wm)
    return control.append(wm, wm) * control.feedback(G * K, control.ss([], [], [], np.eye(2)))


def k_s(G, K):
    return control.feedback(K, G)


def cl_poles(G, K):
    return np.linalg.eigvals(closed_loop(G, K).A)


def finite_zeros(sys):
    """Invariant zeros of a square system: finite generalised eigenvalues of the Rosenbrock pencil."""
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    n, m = A.shape[0], B.shape[1]
    P = np.block([[A, B], [C, D]])
    Q = np.block([[np.eye(n), np.zeros((n, m))], [np.zeros((C.shape[0], n + m))]])
    z = scipy.linalg.eig(P, Q, right=False)
    return z[np.isfinite(z)]


def positive_frequencies(roots, tol=1e-6):
    """|p| of the roots with Im p > 0 (one per conjugate pair; the rigid pair at 0 dropped), ascending."""
    r = np.asarray(roots, dtype=complex)
    return np.sort(np.abs(r[(r.imag > tol) & (np.abs(r) > tol)]))


def dampings(cfg):
    return [float(z) for z in cfg["readings"]["damping"]]


def consistent_rows(df, damping=None, loop=None):
    sel = df[df["arm_model"].astype(str) == "consistent"]
    if damping is not None:
        sel = sel[sel["damping"].astype(float) == float(damping)]
    if loop is not None:
        sel = sel[sel["loop"].astype(str) == loop]
    return sel


def _one(df, quantity):
    sel = df[df["quantity"] == quantity]
    assert len(sel) == 1, (quantity, len(sel))
    return sel.iloc[0]


# ---------------------------------------------------------------------------------------------
# Stages, once per module
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def stability(cfg, parameters, coefficients):
    from replication.stages import stability as stage
    return stage.compute(cfg, parameters, coefficients)


@pytest.fixture(scope="module")
def mu_tables(cfg, parameters, coefficients):
    from replication.stages import mu as stage
    return stage.compute(cfg, parameters, coefficients, ours=pd_controller())


@pytest.fixture(scope="module")
def timeresp(cfg, parameters, coefficients):
    from replication.stages import timeresp as stage
    return stage.compute(cfg, parameters, coefficients)


@pytest.fixture(scope="module")
def timeresp_pd(cfg, parameters, coefficients):
    """The time-response stage with our PD in place of Eq. 44 (Eq. 44 does not stabilise the consistent arm)."""
    from replication.stages import timeresp as stage
    original = stage.published_controllers
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(stage, "published_controllers", lambda registry=None: {**original(registry), "eq44": pd_controller()})
        return stage.compute(cfg, parameters, coefficients)


# ---------------------------------------------------------------------------------------------
# 0. guards of the hand-built model
# ---------------------------------------------------------------------------------------------
def test_hand_model_guards(registry):
    """Our constants are the registry's printed Sec. 4 data; our roots are the textbook ones; our shapes are
    normalised with phi_i(l) = 2 (-1)^(i+1); M is symmetric positive definite and K >= 0 with one rigid mode."""
    assert registry is not None
    from replication.claims.registry import entry
    assert entry("beam.E").si_value() == E
    assert entry("beam.I").si_value() == pytest.approx(I_PRINTED, rel=1e-12)
    assert entry("beam.rho").si_value() == RHO
    assert entry("beam.section").si_value()[0] == LENGTH
    assert entry("beam.m_p").si_value() == M_P
    assert entry("beam.motor_ratio").si_value() == 1.0
    np.testing.assert_allclose(cantilever_roots(3), LAMBDA_TEXTBOOK, atol=5e-8)
    M, K, C, tip = consistent_matrices(0.02)
    np.testing.assert_allclose(tip, [2.0, -2.0], atol=1e-10)
    assert np.allclose(M, M.T) and np.all(np.linalg.eigvalsh(M) > 0)
    w2 = np.sort(scipy.linalg.eigh(K, M, eigvals_only=True))
    assert abs(w2[0]) < 1e-9 and np.all(w2[1:] > 1.0)
    assert M[0, 0] == pytest.approx(2 * RHO / 3 + M_P, rel=1e-14)          # 0.64 kg m^2 (printed J_tot: 0.39)


# ---------------------------------------------------------------------------------------------
# 1. the modal loop plant
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_modal_loop_plant_is_eq19_times_sum(zeta):
    """loop_plant("modal") = (Q / tau of Eq. 19) [1, 1]: entry (i, j) = Q_i / tau for both j, at several
    s = j w; its poles are the roots of D(s) of Eq. 20 (4 of them, none at s = 0)."""
    from replication.analysis.loops import loop_plant
    from replication.model.plant import PlantParameters
    G = loop_plant("modal", PlantParameters(BETA, ETA, OMEGA, zeta))
    assert (G.ninputs, G.noutputs) == (2, 2)
    for w in (0.05, 0.7, 3.0, 9.9, 10.5, 40.0, 103.0, 250.0, 2e3):
        s = 1j * w
        q = eq19_q_over_tau(BETA, ETA, OMEGA, zeta, s)
        want = np.outer(q, np.ones(2))
        np.testing.assert_allclose(np.asarray(G(s)), want, rtol=1e-9, err_msg=f"w = {w}")
        # the printed matrix of Eq. 41 summed along its rows is the same Q / tau
        if zeta == 0:
            (b1, b2), (e1, e2), (w1, w2) = BETA, ETA, OMEGA
            D = ((b1 + e1) * s ** 2 + b1 * w1 ** 2) * ((b2 + e2) * s ** 2 + b2 * w2 ** 2) - e1 * e2 * s ** 4
            G41 = np.array([[(b2 + e2) * s ** 2 + b2 * w2 ** 2, -e2 * s ** 2],
                            [-e1 * s ** 2, (b1 + e1) * s ** 2 + b1 * w1 ** 2]]) / D
            np.testing.assert_allclose(q, G41.sum(axis=1), rtol=1e-12)
            # Eqs. 42-43 print G*_21 = G_11 + G_12 and G*_12 = G_21 + G_22: the transpose of Eq. 19's loop,
            # whose (2, 1) entry is Q_2 / tau = G_21 + G_22 (eta_1 != eta_2, so the two differ)
            assert not np.isclose(np.asarray(G(s))[1, 0], G41[0, 0] + G41[0, 1], rtol=1e-6)
    poles = np.linalg.eigvals(G.A)
    want = np.roots(eq20_polynomial(BETA, ETA, OMEGA, zeta))
    assert want.size == 4
    assert_same_poles(poles, want, rtol=1e-9)
    assert np.min(np.abs(poles)) > 7.0                      # no rigid-body pole: |p| >= 7.775 rad/s
    if zeta == 0:
        np.testing.assert_allclose(np.sort(np.abs(want)), [7.775, 7.775, 109.56, 109.56], rtol=1e-3)


# ---------------------------------------------------------------------------------------------
# 2. the stability stage under arm_model: consistent
# ---------------------------------------------------------------------------------------------
def test_stability_consistent_poles_and_verdicts(stability, cfg):
    poles, q = stability["poles"], stability["quantities"]
    cons = consistent_rows(poles)
    assert set(cons["plant"]) == {"nominal"}               # no perturbed plant of Fig. 7 on this arm
    for a in ("plant_parameters",) + MODAL_AXES:
        want = {cfg["readings"]["beam_data"][0]} if a == "beam_data" else {ANY}   # the data it is built from
        assert set(cons[a].astype(str)) == want, a
        assert set(consistent_rows(q)[a].astype(str)) == want, a
    assert {(float(z), lp) for z, lp in zip(cons["damping"], cons["loop"])} == \
        {(z, lp) for z in dampings(cfg) for lp in ("physical", "modal")}
    Kp = np.linalg.eigvals(k44_ss().A)
    np.testing.assert_allclose(np.sort(Kp.real), np.sort(np.repeat(K44_DEN, 2)), rtol=1e-12)
    for z in dampings(cfg):
        for loop in ("physical", "modal"):
            G = consistent_loop(z, loop)
            rows = consistent_rows(q, z, loop)
            want = {}
            for name, K in (("eq40", k40_ss()), ("eq44", k44_ss())):
                want[name] = cl_poles(G, K)
                assert want[name].size == (6 if loop == "physical" else 4) + K.nstates
                sel = cons[(cons["damping"].astype(float) == z) & (cons["loop"] == loop) & (cons["controller"] == name)]
                assert_same_poles(sel["real"].to_numpy() + 1j * sel["imag"].to_numpy(), want[name], rtol=1e-6)
            assert _one(rows, "eq40_nominal_stability")["text"] == classify(want["eq40"]), (z, loop)
            for name in ("S", "SG", "T", "K_hat_S"):
                assert _one(rows, f"{name}_stability")["text"] == classify(want["eq44"]), (z, loop, name)
            plant_poles = np.linalg.eigvals(G.A)
            assert _one(rows, "K_hat_G_stability")["text"] == classify(np.r_[Kp, plant_poles])
            fig7 = _one(rows, "eq40_perturbed_stability")
            assert fig7["text"] == "undefined"
            assert "beta" in fig7["evidence"] and "eta" in fig7["evidence"]
    # what the tables say, recomputed: Eq. 44 destabilises the physical loop (real poles near 0.99 and 3.9),
    # and the modal loop has no rigid-body pole: it sees q only (theta eliminated, as Eq. 19 does)
    p = cl_poles(consistent_loop(0.0, "physical"), k44_ss())
    assert classify(p) == "unstable" and p.real.max() > 3.0
    p = cl_poles(consistent_loop(0.02, "modal"), k44_ss())
    assert np.sum(np.abs(p) < 1e-6) == 0


# ---------------------------------------------------------------------------------------------
# 3. collocated tau -> theta: interlacing
# ---------------------------------------------------------------------------------------------
def test_tau_to_theta_interlacing():
    """Consistent arm: 0 < z1 < p1 < z2 < p2 (zeros = clamped frequencies, poles = free frequencies);
    the printed arm of Eqs. 9 and 13: poles 7.8, 109.6 rad/s around zeros 10.2, 104.1 rad/s (p1 < z1: not
    interlaced), the numbers the arm_model reading states."""
    from replication.claims.readings import AXES
    P = consistent_state_space(0.0)
    th = control.ss(P.A, P.B, P.C[:1], P.D[:1])
    p, z = positive_frequencies(np.linalg.eigvals(th.A)), positive_frequencies(finite_zeros(th))
    assert p.size == z.size == 2
    assert np.sum(np.abs(np.linalg.eigvals(th.A)) < 1e-6) == 2         # the rigid pair
    assert 0 < z[0] < p[0] < z[1] < p[1], (z, p)
    # cross-check: zeros are the hub-held frequencies, poles the free ones (generalised eigenproblems)
    M, K, _, _ = consistent_matrices(0.0)
    np.testing.assert_allclose(z, np.sqrt(scipy.linalg.eigh(K[1:, 1:], M[1:, 1:], eigvals_only=True)), rtol=1e-8)
    np.testing.assert_allclose(p, np.sqrt(np.sort(scipy.linalg.eigh(K, M, eigvals_only=True))[1:]), rtol=1e-8)
    # printed arm
    A = arm_state_space(BETA, ETA, OMEGA, 0.0, J_TOT, (2.0, -2.0))
    tp = control.ss(A.A, A.B, A.C[:1], A.D[:1])
    pp, zp = positive_frequencies(np.linalg.eigvals(tp.A)), positive_frequencies(finite_zeros(tp))
    np.testing.assert_allclose(zp, OMEGA, rtol=1e-8)
    assert pp[0] < zp[0] and zp[1] < pp[1]                          # not interlaced (p1 < z1, z2 < p2)
    text = AXES["arm_model"].question
    m = re.search(r"poles ([\d.]+), ([\d.]+) rad/s around zeros ([\d.]+), ([\d.]+) rad/s", text)
    assert m, text
    np.testing.assert_allclose([float(v) for v in m.groups()], np.r_[pp, zp], atol=0.05)
    assert "interlaces" in AXES["arm_model"].options["consistent"]


# ---------------------------------------------------------------------------------------------
# 4. mu stage
# ---------------------------------------------------------------------------------------------
def test_mu_consistent_peaks(mu_tables, cfg):
    """np_peak (Eq. 44) of every consistent row: ||W_p S||_inf of our loop where it is stable, inf where not;
    the per-controller table (Eq. 40, Eq. 44, our PD as ``ours``): closed-loop class, max Re, and NP, K S,
    W_m T norms where stable, of python-control's closed loops, bracketed without SLICOT (control.norm
    calls the package's AB13DD too): a numpy sweep below, a Hamiltonian certificate above."""
    q, ctl = mu_tables["quantities"], mu_tables["controllers"]
    n_stable = 0
    for z in dampings(cfg):
        for loop in ("physical", "modal"):
            G = consistent_loop(z, loop)
            rows = consistent_rows(q, z, loop)
            p44 = cl_poles(G, k44_ss())
            npk = _one(rows, "np_peak")["value"]
            if classify(p44) == "stable":
                assert_hinf_norm(npk, wp_s(G, k44_ss()), what=(z, loop, "np_peak"))
            else:
                assert _one(rows, "np_peak")["text"] == UNSTABLE
                for name in ("wmt_peak", "ks_peak"):
                    assert _one(rows, name)["text"] == UNSTABLE, name
                assert set(rows[rows["quantity"] == "rs_margin"]["text"]) == {UNSTABLE}
            sel = consistent_rows(ctl, z, loop)
            assert sorted(sel["controller"]) == ["eq40", "eq44", "ours"]
            for name, K in (("eq40", k40_ss()), ("eq44", k44_ss()), ("ours", pd_controller())):
                row = sel[sel["controller"] == name].iloc[0]
                p = cl_poles(G, K)
                assert row["closed_loop"] == classify(p), (z, loop, name)
                assert row["max_real_pole"] == pytest.approx(p.real.max(), abs=1e-7 * np.abs(p).max())
                if classify(p) == "stable":
                    n_stable += 1
                    for col, sys in (("np", wp_s(G, K)), ("ks", k_s(G, K)), ("wmt", wm_t(G, K))):
                        assert_hinf_norm(row[col], sys, what=(z, loop, name, col))
                else:
                    assert np.isinf(row[["np", "rs", "rp", "wmt", "ks"]].to_numpy(float)).all()
    assert n_stable >= len(dampings(cfg))            # our PD on the physical loop at least, each damping


# ---------------------------------------------------------------------------------------------
# 5. timeresp stage
# ---------------------------------------------------------------------------------------------
def _rise(t, y):
    def first(level):
        k = np.flatnonzero(y >= level * THETA_D)
        return t[k[0]] if k.size else np.inf
    return first(0.9) - first(0.1)


def _check_physical_rows(rows, G, K, t):
    """Physical-loop rows against our simulation; returns whether the loop is stable."""
    stable = classify(cl_poles(G, K)) == "stable"
    th, tip, tau = step_responses(G, K, t)
    if not stable:
        assert np.nanmax(np.abs(th)) > 1e6 * THETA_D or not np.all(np.isfinite(th))      # it diverges
        for name in ("overshoot_nominal", "rise_time_nominal", "ss_error_nominal", "peak_torque_nominal",
                     "spec_met_nominal", "tip_vibration_suppressed"):
            assert _one(rows, name)["text"] == UNSTABLE, name
        return False
    overshoot = 100 * (th.max() - THETA_D) / THETA_D
    assert _one(rows, "overshoot_nominal")["value"] == pytest.approx(overshoot, rel=1e-6, abs=1e-6)
    assert _one(rows, "rise_time_nominal")["value"] == pytest.approx(_rise(t, th), abs=t[1] - t[0] + 1e-12)
    # the steady-state error is the exact final value's, theta_d (1 - T(0)), T(0) by python-control's dcgain
    # of the loop r_1 -> theta (the error after the horizon is in the evidence)
    t0 = np.asarray(control.dcgain(closed_loop(G, K)))[0, 0]
    row = _one(rows, "ss_error_nominal")
    assert row["value"] == pytest.approx(np.rad2deg(THETA_D * (1 - t0)), abs=1e-9)
    got = re.search(rf"after the {t[-1]:g} s horizon the error is (\S+) deg", row["evidence"])
    assert got and float(got.group(1)) == pytest.approx(np.rad2deg(THETA_D - th[-1]), rel=1e-3, abs=1e-6)
    assert _one(rows, "peak_torque_nominal")["value"] == pytest.approx(np.max(np.abs(tau)), rel=1e-6)
    if overshoot > 10.0:                               # Sec. 4.2: at most 10 % overshoot
        assert _one(rows, "spec_met_nominal")["text"] == "false"
    return True


def _check_modal_rows(rows):
    for name in ("overshoot_nominal", "rise_time_nominal", "ss_error_nominal", "peak_torque_nominal",
                 "spec_met_nominal"):
        row = _one(rows, name)
        assert row["text"] == "undefined", name
        assert "theta" in row["evidence"] and "unobservable" in row["evidence"], name


def test_timeresp_consistent_rows(timeresp, timeresp_pd, cfg):
    """Eq. 44 on the consistent physical loop (unstable: the rows are inf / false, our simulation diverges);
    our PD in its place (stable: overshoot, rise time, steady-state error and peak torque of the stage equal
    those of our own forced_response of r = [theta_d, 0], theta_d = 35 deg). Modal-loop rows: undefined, the
    evidence saying theta is unobservable, which our model confirms (rank of the observability matrix of
    (A, [q_1, q_2]) is 4 of 6, its null space the rigid-body directions theta, theta')."""
    tr = cfg["time_response"]
    t = np.linspace(0.0, tr["horizon"], tr["n_steps"])
    n_stable = 0
    for z in dampings(cfg):
        G = consistent_loop(z, "physical")
        assert not _check_physical_rows(consistent_rows(timeresp["quantities"], z, "physical"), G, k44_ss(), t)
        n_stable += _check_physical_rows(consistent_rows(timeresp_pd["quantities"], z, "physical"), G,
                                         pd_controller(), t)
        for out in (timeresp, timeresp_pd):
            _check_modal_rows(consistent_rows(out["quantities"], z, "modal"))
        P = consistent_state_space(z, 2)                   # the full arm, outputs q_1, q_2
        O = control.obsv(P.A, P.C[[1, 2]])
        assert np.linalg.matrix_rank(O) == 4
        for k in (0, 3):                                   # theta and theta' directions
            e = np.zeros(6)
            e[k] = 1.0
            assert np.linalg.norm(O @ e) == 0.0
    assert n_stable == len(dampings(cfg))


# ---------------------------------------------------------------------------------------------
# 6. coverage
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def stage_quantities(stability, mu_tables, timeresp):
    return {"stability": stability["quantities"], "mu": mu_tables["quantities"],
            "timeresp": timeresp["quantities"]}


def _names(q, column, value):
    return set(q.loc[q[column].astype(str) == value, "quantity"])


def test_modal_and_consistent_coverage(stage_quantities):
    """Every quantity with physical-loop rows also has modal-loop rows and arm_model = consistent rows
    (higher_modes_negligible: the consistent arm has it on the physical loop, where the neglected mode acts)."""
    for stage, q in stage_quantities.items():
        phys = _names(q, "loop", "physical")
        assert phys, stage
        assert phys <= _names(q, "loop", "modal"), (stage, phys - _names(q, "loop", "modal"))
        missing = phys - _names(q, "arm_model", "consistent")
        assert not missing, (stage, missing)
        for loop in ("physical", "modal"):
            assert phys <= _names(q[q["arm_model"].astype(str) == "consistent"], "loop", loop) | \
                {"higher_modes_negligible"}, (stage, loop)


def test_higher_modes_negligible_has_a_consistent_row(stage_quantities):
    """On the consistent arm the 2- vs 3-mode comparison is its own row; Eq. 44 leaves both loops unstable
    there (hand-built arm), so it is undefined."""
    q = stage_quantities["timeresp"]
    rows = q[(q["quantity"] == "higher_modes_negligible") & (q["arm_model"].astype(str) == "consistent")]
    assert len(rows) >= 1
    s2, s3 = (classify(cl_poles(consistent_loop(0.0, "physical", n), k44_ss())) == "stable" for n in (2, 3))
    assert not (s2 and s3)
    assert set(rows["text"]) == {"undefined"}


# ---------------------------------------------------------------------------------------------
# 7. config errors
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("axis, given, allowed", [("loop", "banana", "literal, physical, modal"),
                                                  ("arm_model", "exact", "printed, consistent")])
def test_reading_enum_errors(axis, given, allowed):
    with pytest.raises(ConfigError) as err:
        validate_config({"readings": {axis: [given]}})
    msg = str(err.value)
    assert "\n" not in msg
    assert re.search(rf"expected one of {allowed}, got '{given}'", msg), msg
    assert f"readings.{axis}" in msg
