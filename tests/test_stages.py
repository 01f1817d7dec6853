"""Each stage's ``compute`` on the fast configuration, against closed forms and independent constructions.

Every expected value here is rebuilt from the paper's printed equations and numbers (typed in below
from the paper, not read from the registry), with numpy, scipy and python-control. The modal and plant
stages are checked against the printed numbers directly; the downstream stages (stability, root loci,
mu, time responses, PID, Monte Carlo) are checked as compositions: their expected values are rebuilt
independently from the plant parameters and modal geometry of the upstream tables (which the first
tests verify), not taken from the stage under test. Stages are computed once per module; the
upstream tables go through the stages' own CSV path (``write_table``/``read_table``), as in the
workflow.

Independent constructions used throughout:

* the plant of Eq. 41 as polynomials (Eq. 20 for D(s)), and its minimal 4-state realisation from
  Eq. 18 written as M Q'' + C Q' + K Q = u;
* the controllers of Eqs. 40 and 44 as printed, realised minimally by Gilbert's method (one state
  per rank of each pole's residue matrix);
* the single-torque arm of Eqs. 9 and 13 (tau -> theta, y(l)) from its mass matrix;
* closed loops by python-control's ``feedback``; stability from their eigenvalues.
"""

import itertools
import re

import control
import numpy as np
import pandas as pd
import pytest

from replication.claims.compare import UNSTABLE
from scipy.integrate import quad

from replication.config import load_config
from replication.tables import read_table, write_table

from .conftest import REPO
from .independent_norm import assert_hinf_norm

# ---------------------------------------------------------------------------------------------
# The paper's printed data (Sec. 2, Sec. 4, Eqs. 31-40, 44), typed in from the paper.
# ---------------------------------------------------------------------------------------------
LAMBDA_PRINTED = (1.88, 4.69, 7.85)                      # Sec. 2, after Eq. 6
SECTION_M = (1.0, 0.030, 0.0025)                         # 1000 x 30 x 2.5 mm^3
E, I_PRINTED, RHO, J_B, J_TOT, M_P = 210e9, 39.1e-12, 0.585, 0.195, 0.39, 0.25
BETA, ETA, OMEGA = (1.15, 2.68), (0.83, -0.45), (10.2, 104.1)     # Eqs. 31-36
BOX = 0.25                                                # Eq. 37
PERTURBED = dict(beta=1.2, eta=0.8, omega=1.0)            # Sec. 4.2 (Fig. 7) and Sec. 4.3 (Fig. 11)
THETA_D = np.deg2rad(35.0)                                # Sec. 4.3
RISE_TIME = 1.5                                           # Sec. 4.2, "rise time of about 1.5 s"
K40_DEN = (-0.005, -0.14)                                 # Eq. 40
K40_NUM = ((0.24, 0.25), (0.51, 0.59))                    # entries s + a_ij
K44_DEN = (-0.005, -0.14, -10.0)                          # Eq. 44
K44_EXTRA = (16.0, 1200.0)                                # column j multiplied by s^2 + c_j
#: Textbook roots of 1 + cos(l) cosh(l) = 0 (e.g. Blevins, Formulas for natural frequency, Table 8-1).
LAMBDA_TEXTBOOK = (1.87510407, 4.69409113, 7.85475744)
STABILITY_TOL = 1e-9      # the tables' stated classification: |Re p| <= 1e-9 max(1, |p|) is on the axis


# ---------------------------------------------------------------------------------------------
# Independent constructions
# ---------------------------------------------------------------------------------------------
def classify(poles):
    p = np.asarray(poles, dtype=complex)
    scale = STABILITY_TOL * np.maximum(1.0, np.abs(p))
    if np.any(p.real > scale):
        return "unstable"
    return "marginal" if np.any(np.abs(p.real) <= scale) else "stable"


def eq41_polynomials(beta, eta, omega, zeta=0.0):
    """Numerator polynomials N_ij and D(s) of Eqs. 41 and 20 (damping as beta_i (s^2 + 2 zeta w_i s + w_i^2))."""
    b1, b2 = beta
    e1, e2 = eta
    w1, w2 = omega
    a1 = np.array([b1 + e1, 2 * zeta * b1 * w1, b1 * w1 ** 2])
    a2 = np.array([b2 + e2, 2 * zeta * b2 * w2, b2 * w2 ** 2])
    num = [[a2, np.array([-e2, 0.0, 0.0])], [np.array([-e1, 0.0, 0.0]), a1]]
    den = np.polysub(np.polymul(a1, a2), np.array([e1 * e2, 0, 0, 0, 0]))
    return num, den


def eq41_at(beta, eta, omega, zeta, s):
    num, den = eq41_polynomials(beta, eta, omega, zeta)
    d = np.polyval(den, s)
    return np.array([[np.polyval(num[i][j], s) / d for j in range(2)] for i in range(2)])


def plant_state_space(beta, eta, omega, zeta=0.0):
    """Eq. 18 as M Q'' + C Q' + K Q = u (u: the two right-hand sides), outputs Q: 4 states."""
    beta, eta, omega = (np.asarray(v, dtype=float) for v in (beta, eta, omega))
    M = np.diag(beta) + np.outer(np.ones(2), eta)
    C = np.diag(2 * zeta * beta * omega)
    K = np.diag(beta * omega ** 2)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]])
    return control.ss(A, np.vstack([np.zeros((2, 2)), Mi]), np.hstack([np.eye(2), np.zeros((2, 2))]),
                      np.zeros((2, 2)))


def arm_state_space(beta, eta, omega, zeta, J, phi_tip):
    """Eqs. 9 and 13 with alpha*_i = J / beta_i, gamma_i = eta_i / J (Eqs. 16-17): tau -> [theta, y(l)]."""
    beta, eta, omega, phi_tip = (np.asarray(v, dtype=float) for v in (beta, eta, omega, phi_tip))
    alpha, gamma = J / beta, eta / J
    # [theta, q1, q2]'' rows: theta'' + sum gamma_i q_i'' = tau / J; q_i'' - alpha_i theta'' + ... = 0
    M = np.array([[1.0, gamma[0], gamma[1]], [-alpha[0], 1.0, 0.0], [-alpha[1], 0.0, 1.0]])
    Kq = np.diag([0.0, omega[0] ** 2, omega[1] ** 2])
    Cq = np.diag([0.0, 2 * zeta * omega[0], 2 * zeta * omega[1]])
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-Mi @ Kq, -Mi @ Cq]])
    B = np.vstack([np.zeros((3, 1)), Mi @ np.array([[1.0 / J], [0.0], [0.0]])])
    Cout = np.array([[1.0, 0, 0, 0, 0, 0], [0.0, phi_tip[0], phi_tip[1], 0, 0, 0]])
    return control.ss(A, B, Cout, np.zeros((2, 1)))


def arm_transfer_at(beta, eta, omega, zeta, J, phi_tip, s):
    """theta/tau and y(l)/tau of Eqs. 9 and 13 solved by hand:
    theta/tau = prod d_i / (J s^2 Delta), y/tau = sum phi_i alpha_i prod_{j!=i} d_j / (J Delta),
    d_i = s^2 + 2 zeta w_i s + w_i^2, Delta = prod d_i + sum (eta_i/beta_i) s^2 prod_{j!=i} d_j."""
    d = [s ** 2 + 2 * zeta * w * s + w ** 2 for w in omega]
    delta = d[0] * d[1] + (eta[0] / beta[0]) * s ** 2 * d[1] + (eta[1] / beta[1]) * s ** 2 * d[0]
    alpha = [J / b for b in beta]
    th = d[0] * d[1] / (J * s ** 2 * delta)
    y = (phi_tip[0] * alpha[0] * d[1] + phi_tip[1] * alpha[1] * d[0]) / (J * delta)
    return np.array([th, y])


def eq40_at(s):
    den = (s - K40_DEN[0]) * (s - K40_DEN[1])
    return np.array([[(s + a) / den for a in row] for row in K40_NUM])


def eq44_at(s):
    den = (s - K44_DEN[0]) * (s - K44_DEN[1]) * (s - K44_DEN[2])
    return np.array([[(s + K40_NUM[i][j]) * (s ** 2 + K44_EXTRA[j]) / den for j in range(2)] for i in range(2)])


def gilbert(numerator, poles, D):
    """Minimal realisation of K(s) = D + sum_p R_p / (s - p) (distinct real poles) by Gilbert's method:
    R_p = N(p) / prod_{q != p} (p - q) with N the numerator over the common denominator;
    R_p = U S V^T gives one state per nonzero singular value."""
    As, Bs, Cs = [], [], []
    for p in poles:
        R = numerator(p) / np.prod([p - q for q in poles if q != p])
        U, S, Vt = np.linalg.svd(R)
        r = int(np.sum(S > 1e-10 * S[0]))
        As += [p] * r
        Bs.append(np.diag(S[:r]) @ Vt[:r])
        Cs.append(U[:, :r])
    return control.ss(np.diag(As), np.vstack(Bs), np.hstack(Cs), np.asarray(D, dtype=float))


def k40_numerator(s):
    """Eq. 40 times its common denominator."""
    return np.array([[s + a for a in row] for row in K40_NUM], dtype=float)


def k44_numerator(s):
    """Eq. 44 times its common denominator."""
    return np.array([[(s + K40_NUM[i][j]) * (s ** 2 + K44_EXTRA[j]) for j in range(2)] for i in range(2)],
                    dtype=float)


def k40_ss():
    return gilbert(k40_numerator, K40_DEN, np.zeros((2, 2)))


def k44_ss():
    return gilbert(k44_numerator, K44_DEN, np.ones((2, 2)))


def closed_loop(G, K):
    """u = K (r - y), y = G u: python-control feedback of G K with unity negative feedback (r -> y)."""
    return control.feedback(control.ss(G) * control.ss(K), np.eye(G.noutputs), sign=-1)


def loop_for(loop, beta, eta, omega, zeta, J, phi_tip):
    if loop == "literal":
        return plant_state_space(beta, eta, omega, zeta)
    if loop == "modal":                        # Eq. 19: tau = u_1 + u_2 on both right-hand sides, outputs Q
        return plant_state_space(beta, eta, omega, zeta) * control.ss([], [], [], np.ones((2, 2)))
    assert loop == "physical", loop
    return arm_state_space(beta, eta, omega, zeta, J, phi_tip) * control.ss([], [], [], [[1.0, 1.0]])


def assert_same_poles(got, want, rtol=1e-6):
    got, want = np.asarray(got, dtype=complex), np.asarray(want, dtype=complex)
    assert got.size == want.size, (got.size, want.size)
    for p in want:
        assert np.min(np.abs(got - p)) <= rtol * max(1.0, abs(p)), (p, got)


# ---------------------------------------------------------------------------------------------
# The stages, once per module
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def cfg():
    return load_config(REPO / "config" / "fast.yaml")


@pytest.fixture(scope="module")
def csv_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("stage_tables")


def _through_csv(df, folder, name):
    write_table(df, folder / f"{name}.csv")
    return read_table(folder / f"{name}.csv")


@pytest.fixture(scope="module")
def modal(cfg):
    from replication.stages import modal as stage
    return stage.compute(cfg)


@pytest.fixture(scope="module")
def coefficients(modal, csv_dir):
    return _through_csv(modal["coefficients"], csv_dir, "coefficients")


@pytest.fixture(scope="module")
def plants(cfg, coefficients):
    from replication.stages import plants as stage
    return stage.compute(cfg, coefficients)


@pytest.fixture(scope="module")
def parameters(plants, csv_dir):
    return _through_csv(plants["parameters"], csv_dir, "parameters")


def _q(df, quantity, **axes):
    sel = df[df["quantity"] == quantity]
    for a, v in axes.items():
        sel = sel[sel[a].astype(str) == str(v)]
    return sel


def _groups(df, axes):
    axes = [a for a in axes if a in df.columns]
    return df.groupby(axes, sort=False, dropna=False)


PLANT_AXES = ("plant_parameters", "lambdas", "normalisation", "beam_data", "payload_term", "damping")
MODAL_AXES = ("lambdas", "normalisation", "beam_data", "payload_term")


def nominal_of(parameters, key):
    """(beta, eta, omega, zeta) of plant 0 of a plant reading ``key`` (dict of axis text)."""
    sel = parameters
    for a, v in key.items():
        sel = sel[sel[a].astype(str) == str(v)]
    row = sel[sel["plant"] == 0].iloc[0]
    return ((row["beta1"], row["beta2"]), (row["eta1"], row["eta2"]), (row["omega1"], row["omega2"]),
            float(row["zeta"]))


def geometry(key, coefficients):
    """(J_tot, phi_i(l)) of a plant reading: printed J_tot and the closed form phi_i(1) = 2 (-1)^(i+1)
    for printed parameters, the modal coefficients otherwise."""
    if key["plant_parameters"] == "printed":
        return J_TOT, (2.0, -2.0)
    sel = coefficients
    for a in MODAL_AXES:
        sel = sel[sel[a].astype(str) == str(key[a])]
    sel = sel.sort_values("mode")
    return float(sel["J_tot"].iloc[0]), tuple(sel["phi_tip"])


# ---------------------------------------------------------------------------------------------
# modal
# ---------------------------------------------------------------------------------------------
def naive_shape(lam, x, length=1.0, A=1.0):
    """Eq. 4 with Eq. 5 as printed (argument lambda x / l)."""
    mu = (np.cosh(lam) + np.cos(lam)) / (np.sinh(lam) + np.sin(lam))
    z = lam * x / length
    return A * (np.cosh(z) - np.cos(z) - mu * (np.sinh(z) - np.sin(z)))


def test_modal_lambda_roots_solve_the_frequency_equation(modal):
    q = modal["quantities"]
    roots = _q(q, "lambda_root").sort_values("index")["value"].to_numpy()
    assert len(roots) == 3
    for lam in roots:
        assert abs(1 + np.cos(lam) * np.cosh(lam)) <= 1e-12 * np.cosh(lam)
    np.testing.assert_allclose(roots, LAMBDA_TEXTBOOK, atol=5e-8)
    # and they are the first three: exactly three sign changes of cos + 1/cosh on (0, 3 pi)
    x = np.linspace(1e-3, 3 * np.pi - 1e-3, 200001)
    f = np.cos(x) + 1 / np.cosh(x)
    assert np.count_nonzero(np.diff(np.sign(f)) != 0) == 3


def test_modal_coefficients_follow_eqs_4_to_17(modal):
    """Every coefficient row recomputed by quadrature of Eq. 4 and the printed Eqs. 6, 10-12, 14, 16, 17."""
    co = modal["coefficients"]
    assert len(co) == 4                                     # lambdas {printed, exact} x 2 modes
    for _, r in co.iterrows():
        lam = LAMBDA_PRINTED[r["mode"] - 1] if r["lambdas"] == "printed" else LAMBDA_TEXTBOOK[r["mode"] - 1]
        if r["lambdas"] == "printed":
            assert r["lambda"] == lam
        else:
            assert r["lambda"] == pytest.approx(lam, abs=5e-8)
            lam = r["lambda"]
        l, rho, J, m_p = r["length"], r["rho"], r["J_tot"], r["m_p"]
        assert (l, rho, J, m_p, r["E"]) == (1.0, RHO, J_TOT, M_P, E)
        assert r["I"] == pytest.approx(I_PRINTED, rel=1e-12)
        A = 1 / np.sqrt(l)                                  # closed_form: A_i = 1 for l = 1 m (Sec. 2)
        assert r["A"] == pytest.approx(A, rel=1e-14)
        phi = lambda x: naive_shape(lam, x, l, A)
        i2 = quad(lambda x: phi(x) ** 2, 0, l, epsabs=1e-13)[0]
        i1 = quad(phi, 0, l, epsabs=1e-13)[0]
        ix = quad(lambda x: x * phi(x), 0, l, epsabs=1e-13)[0]
        tip = phi(l)
        Gamma = (m_p / rho) * tip * i1 / i2                 # Eq. 12 as printed
        w_c = (lam / l) ** 2 * np.sqrt(r["E"] * r["I"] / rho)   # Eq. 6
        alpha = ix / ((1 + Gamma) * i2)                     # Eq. 11
        gamma = (rho * ix + m_p * l * tip) / J              # Eq. 14
        want = {"int_phi2": i2, "int_phi": i1, "int_x_phi": ix, "phi_tip": tip, "Gamma": Gamma,
                "omega_cantilever": w_c, "omega": w_c / np.sqrt(1 + Gamma),     # Eq. 10
                "alpha": alpha, "gamma": gamma, "beta": J / alpha, "eta": J * gamma,   # Eqs. 16, 17
                "A_eq7": 1 / np.sqrt(quad(lambda x: naive_shape(lam, x, l) ** 2, 0, l, epsabs=1e-13)[0])}
        for k, v in want.items():
            assert r[k] == pytest.approx(v, rel=1e-8), (r["lambdas"], r["mode"], k)
        if r["lambdas"] == "exact":
            # closed forms of the exact cantilever modes (l = 1): int phi^2 = 1, phi(1) = 2 (-1)^(i+1),
            # int x phi = 2 / lambda^2, int phi = 2 mu / lambda
            mu = (np.cosh(lam) + np.cos(lam)) / (np.sinh(lam) + np.sin(lam))
            assert r["int_phi2"] == pytest.approx(1.0, abs=1e-10)
            assert r["phi_tip"] == pytest.approx(2.0 * (-1) ** (r["mode"] + 1), abs=1e-10)
            assert r["int_x_phi"] == pytest.approx(2 / lam ** 2, rel=1e-9)
            assert r["int_phi"] == pytest.approx(2 * mu / lam, rel=1e-9)


def test_modal_quantities(modal, cfg):
    q = modal["quantities"]
    co = modal["coefficients"]
    L, b, h = SECTION_M
    assert _q(q, "I_section")["value"].item() == pytest.approx(b * 1e3 * (h * 1e3) ** 3 / 12, rel=1e-12)  # 39.0625
    assert _q(q, "rho_section")["value"].item() == pytest.approx(cfg["model"]["steel_density"] * b * h, rel=1e-12)
    assert _q(q, "J_b_from_rho")["value"].item() == pytest.approx(RHO * L ** 3 / 3, rel=1e-12)   # 0.195
    assert _q(q, "J_tot_from_J_b")["value"].item() == pytest.approx(2 * J_B, rel=1e-12)        # 0.39
    for opt, lams in (("printed", LAMBDA_PRINTED), ("exact", LAMBDA_TEXTBOOK)):
        for i in (2, 3):
            got = _q(q, "omega_ratio", lambdas=opt, index=i)["value"].item()
            assert got == pytest.approx((lams[i - 1] / lams[0]) ** 2, rel=1e-7)
        for i in (1, 2, 3):
            i2 = quad(lambda x: naive_shape(lams[i - 1], x) ** 2, 0, 1, epsabs=1e-13)[0]
            assert _q(q, "A_eq7", lambdas=opt, index=i)["value"].item() == pytest.approx(1 / np.sqrt(i2), rel=1e-7)
    # the long table's beta, eta, omega are the coefficient rows'
    for _, r in co.iterrows():
        for name in ("beta", "eta", "omega"):
            got = _q(q, name, lambdas=r["lambdas"], index=r["mode"])["value"].item()
            assert got == r[name]


def tip_mass_roots_own(r, n):
    """First n roots of the clamped-free beam with a tip point mass m_p, r = m_p / (rho l):
    1 + cos L cosh L + r L (cos L sinh L - sin L cosh L) = 0 (e.g. Blevins, Formulas for natural
    frequency, beam with end mass), divided by cosh L; one root in each ((i - 1) pi, i pi) for the
    first few (the cantilever's lie near (i - 1/2) pi, the tip mass lowers them)."""
    from scipy.optimize import brentq
    f = lambda L: 1 / np.cosh(L) + np.cos(L) + r * L * (np.cos(L) * np.tanh(L) - np.sin(L))
    return np.array([brentq(f, (i - 1) * np.pi + 1e-9, i * np.pi, xtol=1e-15) for i in range(1, n + 1)])


def test_modal_consistent_arm_omega_rows(modal, cfg):
    """arm_model = consistent: two omega rows, the hub-held frequencies of the two-mode assumed-modes arm
    (beam data as printed, the fast config's first beam_data option; the other modal axes "*"), rebuilt
    from the closed forms of the normalised cantilever modes (phi_i(l) = 2 (-1)^(i+1), K_qq = EI
    diag(lambda_i^4), M_qq = rho I + m_p phi(l) phi(l)^T for l = 1 m); Rayleigh-Ritz upper bounds of the
    exact tip-mass roots, within 0.1 % (mode 1, measured 0.095 %) and 1.5 % (mode 2, measured 1.47 %).
    The printed model's rows carry arm_model = printed, and the literal rows are still the printed model's
    Eq. 10 at the literal modal reading."""
    from replication.claims.readings import baseline, literal_mask
    assert list(cfg["readings"]["arm_model"]) == ["printed", "consistent"]
    q, co = modal["quantities"], modal["coefficients"]
    om = q[q["quantity"] == "omega"]
    cons = om[om["arm_model"] == "consistent"].sort_values("index")
    assert list(cons["index"]) == [1, 2]
    assert set(cons["lambdas"]) == set(cons["normalisation"]) == set(cons["payload_term"]) == {"*"}
    assert set(cons["beam_data"]) == {"printed"}
    assert set(om["arm_model"]) == {"printed", "consistent"}
    assert len(om[om["arm_model"] == "printed"]) == len(co)
    # Rayleigh-Ritz with the two exact cantilever modes, by hand
    lam = np.array(LAMBDA_TEXTBOOK[:2])
    tip = np.array([2.0, -2.0])
    Mqq = RHO * np.eye(2) + M_P * np.outer(tip, tip)
    Kqq = E * I_PRINTED * np.diag(lam ** 4)
    ritz = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(Mqq, Kqq)).real))
    got = cons["value"].to_numpy()
    np.testing.assert_allclose(got, ritz, rtol=1e-7)          # LAMBDA_TEXTBOOK has 9 digits
    # the exact clamped beam with tip mass, from its frequency equation
    exact = tip_mass_roots_own(M_P / (RHO * 1.0), 2) ** 2 * np.sqrt(E * I_PRINTED / RHO)
    np.testing.assert_allclose(exact, [7.954, 64.03], atol=5e-3)
    err = got / exact - 1
    assert np.all(err > 0), err                                # upper bounds
    assert err[0] < 1e-3 and err[1] < 1.5e-2, err
    for (_, row), w in zip(cons.iterrows(), exact):
        ev = row["evidence"]
        assert "clamped frequency (hub held" in ev and "assumed-modes Lagrangian arm with 2 modes" in ev, ev
        assert "tip-mass frequency equation" in ev and f"{w:.4f} rad/s" in ev, ev
    # the literal reading: exactly one omega row per mode, the printed model's (Eq. 10 at the literal modal
    # reading, as before this reading had rows here)
    lit = om[literal_mask(om, baseline(cfg["readings"]))].sort_values("index")
    assert list(lit["index"]) == [1, 2] and set(lit["arm_model"]) == {"printed"}
    base = co[(co["lambdas"] == "printed") & (co["normalisation"] == "closed_form") & (co["beam_data"] == "printed")
              & (co["payload_term"] == "printed")].sort_values("mode")
    np.testing.assert_array_equal(lit["value"].to_numpy(), base["omega"].to_numpy())


def test_modal_omega_claims_under_both_arm_models(modal, cfg, registry):
    """Eqs. 35-36 evaluated from the stage's table: each has a row under arm_model = consistent (discrepant:
    7.96 and 64.97 rad/s against the printed 10.2 and 104.1, far outside the 2 % close band), while the
    literal row stays the printed model's; arm_model alone flips the claim."""
    from replication.claims.evaluate import evaluate_claims, literal_rows, verdicts
    from replication.claims.readings import baseline
    claims = evaluate_claims([e for e in registry if e.stage == "modal"], {"modal": modal["quantities"]})
    base = baseline(cfg["readings"])
    lit = literal_rows(claims, base).set_index("id")
    ver = verdicts(claims, base).set_index("id")
    for cid, published in (("eq35.omega1", OMEGA[0]), ("eq36.omega2", OMEGA[1])):
        rows = claims[claims["id"] == cid]
        cons = rows[rows["reading"].str.contains("arm_model=consistent", regex=False)]
        assert len(cons) == 1, rows["reading"].tolist()
        assert cons["reading"].item() == "beam_data=printed, arm_model=consistent"
        assert cons["status"].item() == "discrepant"
        assert abs(float(cons["rel_error"].item())) > 0.2
        assert float(cons["published"].item()) == published
        assert "arm_model=printed" in lit.loc[cid, "reading"]
        assert lit.loc[cid, "status"] in ("reproduced", "close")
        assert "arm_model" in ver.loc[cid, "flipped_by"].split("; ")


@pytest.mark.parametrize("arms", [["printed"], ["consistent"], ["consistent", "printed"]])
def test_modal_omega_rows_follow_the_configured_arm_models(cfg, registry, arms):
    """Consistent rows only when arm_model includes consistent, the printed model's only when it includes
    printed; the literal reading (first option) has exactly one row per claim, of the first arm model."""
    from replication.claims.evaluate import evaluate_claims
    from replication.claims.readings import baseline, literal_mask
    from replication.stages import modal as stage
    c = {**cfg, "readings": {**cfg["readings"], "arm_model": arms}}
    q = stage.compute(c)["quantities"]
    om = q[q["quantity"] == "omega"]
    assert set(om["arm_model"]) == set(arms)
    assert (om["arm_model"] == "consistent").sum() == (2 if "consistent" in arms else 0)
    claims = evaluate_claims([e for e in registry if e.id in ("eq35.omega1", "eq36.omega2")], {"modal": q})
    lit = claims[literal_mask(claims, baseline(c["readings"]))]
    assert sorted(lit["id"]) == ["eq35.omega1", "eq36.omega2"]          # one literal row per claim, not more
    assert set(lit["arm_model"]) == {arms[0]}


# ---------------------------------------------------------------------------------------------
# plants
# ---------------------------------------------------------------------------------------------
def _plant_keys(parameters):
    keys = []
    for vals, _ in _groups(parameters, PLANT_AXES):
        keys.append(dict(zip(PLANT_AXES, map(str, vals))))
    return keys


def test_plants_nominal_and_corners(plants, parameters, coefficients, cfg):
    keys = _plant_keys(parameters)
    assert len(keys) == 6                                   # printed + 2 computed modal readings, x 2 dampings
    names = ["beta1", "beta2", "eta1", "eta2", "omega1", "omega2"]
    for key in keys:
        sel = parameters
        for a, v in key.items():
            sel = sel[sel[a].astype(str) == v]
        nom = sel[sel["plant"] == 0].iloc[0]
        assert float(nom["zeta"]) == float(key["damping"])
        if key["plant_parameters"] == "printed":
            np.testing.assert_array_equal(nom[names].to_numpy(float), np.r_[BETA, ETA, OMEGA])
        else:
            c = coefficients
            for a in MODAL_AXES:
                c = c[c[a].astype(str) == key[a]]
            c = c.sort_values("mode")
            want = np.r_[c["beta"], c["eta"], c["omega"]]
            np.testing.assert_allclose(nom[names].to_numpy(float), want, rtol=1e-11)
        corners = sel[sel["plant"] > 0]
        assert len(corners) == 64
        ratios = corners[names].to_numpy(float) / nom[names].to_numpy(float)
        # (the tables pass a CSV written with 12 significant digits, as in the workflow)
        np.testing.assert_allclose(np.abs(ratios - 1), BOX, rtol=1e-9)           # every value on a face
        patterns = {tuple(np.sign(row - 1).astype(int)) for row in ratios}
        assert patterns == set(itertools.product((-1, 1), repeat=6))          # every corner, once


def test_plants_poles_are_the_roots_of_eq20(plants, parameters):
    poles = plants["poles"]
    q = plants["quantities"]
    for key in _plant_keys(parameters):
        beta, eta, omega, zeta = nominal_of(parameters, key)
        if key["plant_parameters"] == "printed":
            assert (beta, eta, omega) == (BETA, ETA, OMEGA)
        _, den = eq41_polynomials(beta, eta, omega, zeta)
        want = np.roots(den)
        sel = poles
        for a, v in key.items():
            sel = sel[sel[a].astype(str) == v]
        got = sel["real"].to_numpy() + 1j * sel["imag"].to_numpy()
        assert_same_poles(got, want, rtol=1e-9)
        expected_class = "marginal" if zeta == 0 else "stable"
        assert classify(want) == expected_class
        axes = {a: v for a, v in key.items()}
        assert _q(q, "G_stability", **axes)["text"].item() == expected_class
        assert _q(q, "eq41_equals_eq18", **axes)["text"].item() == "true"
        # distinct corner plants by Eq. 41 at a few frequencies
        sel = parameters
        for a, v in key.items():
            sel = sel[sel[a].astype(str) == v]
        s = 1j * np.array([0.3, 5.0, 40.0, 300.0])
        resp = [eq41_at((r.beta1, r.beta2), (r.eta1, r.eta2), (r.omega1, r.omega2), zeta, s).ravel()
                for r in sel[sel["plant"] > 0].itertuples()]
        distinct = []
        for v in resp:
            if not any(np.allclose(v, u, rtol=1e-9, atol=0) for u in distinct):
                distinct.append(v)
        assert len(distinct) == 64                  # A(s) of Eq. 18 fixes beta, eta, omega: no two coincide
        assert _q(q, "n_distinct_corner_plants", **axes)["value"].item() == len(distinct)


def test_plant_state_space_is_eq41():
    """The test's own 4-state realisation of Eq. 18 equals the printed Eq. 41 (guards the other tests)."""
    s = 1j * np.array([0.1, 7.0, 50.0, 104.0, 500.0])
    for zeta in (0.0, 0.02):
        G = plant_state_space(BETA, ETA, OMEGA, zeta)
        got = np.stack([G(x) for x in s])
        want = np.moveaxis(eq41_at(BETA, ETA, OMEGA, zeta, s), -1, 0)
        np.testing.assert_allclose(got, want, rtol=1e-8)
        arm = arm_state_space(BETA, ETA, OMEGA, zeta, J_TOT, (2.0, -2.0))
        np.testing.assert_allclose(np.stack([arm(x)[:, 0] for x in s]),
                                   arm_transfer_at(BETA, ETA, OMEGA, zeta, J_TOT, (2.0, -2.0), s).T, rtol=1e-10)
    for K, at in ((k40_ss(), eq40_at), (k44_ss(), eq44_at)):
        np.testing.assert_allclose(np.stack([K(x) for x in s]), np.moveaxis(at(s), -1, 0), rtol=1e-10)
    assert k40_ss().nstates == 4 and k44_ss().nstates == 6


# ---------------------------------------------------------------------------------------------
# uncertainty
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def uncertainty(cfg, parameters):
    from replication.stages import uncertainty as stage
    return stage.compute(cfg, parameters)


def wm_abs(w):
    """|W_m(j w)| of Eq. 38: 0.25 ((s + 1000) / (s + 50))^2."""
    s = 1j * np.asarray(w)
    return np.abs(0.25 * ((s + 1000) / (s + 50)) ** 2)


def _corner_errors(parameters, key, w):
    """|G_p,ij / G_ij - 1| (elementwise) of the 64 corners from Eq. 41: shape (64, 2, 2, F)."""
    sel = parameters
    for a, v in key.items():
        sel = sel[sel[a].astype(str) == v]
    beta, eta, omega, zeta = nominal_of(parameters, key)
    s = 1j * np.asarray(w)
    G = eq41_at(beta, eta, omega, zeta, s)
    out = [np.abs(eq41_at((r.beta1, r.beta2), (r.eta1, r.eta2), (r.omega1, r.omega2), zeta, s) / G - 1)
           for r in sel[sel["plant"] > 0].sort_values("plant").itertuples()]
    return np.array(out)


def test_uncertainty_envelope_and_verdicts(uncertainty, parameters):
    env = uncertainty["envelope"]
    q = uncertainty["quantities"]
    for key in _plant_keys(parameters):
        sel = env
        for a, v in key.items():
            sel = sel[sel[a].astype(str) == v]
        sel = sel[sel["relative_error"] == "elementwise"]
        assert len(sel) > 100
        w = sel["omega"].to_numpy()
        np.testing.assert_allclose(sel["W_m"], wm_abs(w), rtol=1e-12)
        l1 = _corner_errors(parameters, key, w).reshape(-1, w.size).max(axis=0)
        finite = np.isfinite(l1) & (l1 < 1e8)                # away from undamped perturbed poles
        np.testing.assert_allclose(sel["l1"].to_numpy()[finite], l1[finite], rtol=1e-7)
        ratio = (l1 / wm_abs(w))[finite].max()
        axes = dict(key, relative_error="elementwise")
        got_ratio = _q(q, "max_ratio_l1_W_m", **axes)["value"].item()
        assert got_ratio >= ratio * (1 - 1e-9)
        assert _q(q, "W_m_bounds_all", **axes)["text"].item() == ("true" if got_ratio <= 1 else "false")
        assert ratio > 1 and _q(q, "W_m_bounds_all", **axes)["text"].item() == "false"


def test_uncertainty_figure_curves(uncertainty, parameters, cfg):
    """Fig. 6 data (literal reading: printed parameters, first damping) at a few rows, from Eq. 41."""
    fig = uncertainty["figure"]
    rows = fig.iloc[np.linspace(0, len(fig) - 1, 25).astype(int)]
    w = rows["omega"].to_numpy()
    key = next(k for k in _plant_keys(parameters)
               if k["plant_parameters"] == "printed" and float(k["damping"]) == cfg["readings"]["damping"][0])
    err = _corner_errors(parameters, key, w)
    np.testing.assert_allclose(rows["W_m"], wm_abs(w), rtol=1e-12)
    for k in range(64):
        for i in range(2):
            for j in range(2):
                got = rows[f"p{k + 1:02d}_G{i + 1}{j + 1}"].to_numpy()
                ok = np.isfinite(err[k, i, j]) & (err[k, i, j] < 1e8)
                np.testing.assert_allclose(got[ok], err[k, i, j][ok], rtol=1e-7, err_msg=f"p{k + 1} G{i + 1}{j + 1}")


# ---------------------------------------------------------------------------------------------
# controllers
# ---------------------------------------------------------------------------------------------
def test_controllers_orders_and_residues(cfg):
    """McMillan degrees by Gilbert's residues of the printed Eqs. 40 and 44; the stage's residue
    singular values against the residues computed here."""
    from replication.stages import controllers as stage
    out = stage.compute(cfg)
    q, res = out["quantities"], out["residues"]
    for name, numerator, poles in (("eq40", k40_numerator, K40_DEN), ("eq44", k44_numerator, K44_DEN)):
        sv = {}
        for p in poles:
            R = numerator(p) / np.prod([p - r for r in poles if r != p])
            sv[p] = np.linalg.svd(R, compute_uv=False)
            row = res[(res["controller"] == name) & np.isclose(res["pole"], p)]
            assert len(row) == 1
            np.testing.assert_allclose(row[["sigma_1", "sigma_2"]].to_numpy()[0], sv[p], rtol=1e-9)
        exact = sum(int(np.sum(s > 1e-8 * s[0])) for s in sv.values())
        assert exact == 2 * len(poles)                    # every residue has rank 2 (no rounding)
        assert _q(q, f"{name}_mcmillan_degree", controller_order="exact")["value"].item() == exact
        # the same degree from python-control's minimal realisation of the transfer matrix
        K = k40_ss() if name == "eq40" else k44_ss()
        assert control.minreal(K, verbose=False).nstates == exact
        rounded = sum(int(np.sum(s >= cfg["controllers"]["rank_tol_rounded"] * s[0])) for s in sv.values())
        assert rounded == len(poles)                      # rank-1 residues at the stated 5 % tolerance
        assert _q(q, f"{name}_mcmillan_degree", controller_order="rounded")["value"].item() == rounded
        assert _q(q, f"{name}_stability")["text"].item() == classify(poles) == "stable"


# ---------------------------------------------------------------------------------------------
# stability
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def stability(cfg, parameters, coefficients):
    from replication.stages import stability as stage
    return stage.compute(cfg, parameters, coefficients)


def _downstream_keys(parameters, cfg):
    """Plant readings of the controller stages: printed, and computed at the first modal options."""
    first = {a: str(cfg["readings"][a][0]) for a in MODAL_AXES}
    return [k for k in _plant_keys(parameters)
            if k["plant_parameters"] == "printed" or all(k[a] == first[a] for a in MODAL_AXES)]


def independent_poles(key, parameters, coefficients, loop, controller, which):
    beta, eta, omega, zeta = nominal_of(parameters, key)
    if which == "perturbed":
        beta = tuple(PERTURBED["beta"] * np.asarray(beta))
        eta = tuple(PERTURBED["eta"] * np.asarray(eta))
        omega = tuple(PERTURBED["omega"] * np.asarray(omega))
    J, phi = geometry(key, coefficients)
    G = loop_for(loop, beta, eta, omega, zeta, J, phi)
    K = k40_ss() if controller == "eq40" else k44_ss()
    return np.linalg.eigvals(closed_loop(G, K).A)


def test_stability_poles_and_verdicts(stability, parameters, coefficients, cfg):
    poles, q = stability["poles"], stability["quantities"]
    keys = _downstream_keys(parameters, cfg)
    assert len(keys) == 4
    assert _q(q, "K_hat_stability")["text"].item() == classify(K44_DEN) == "stable"
    checked = 0
    for key in keys:
        for loop in cfg["readings"]["loop"]:
            axes = dict(key, loop=loop)
            for controller in ("eq40", "eq44"):
                for which in ("nominal", "perturbed"):
                    want = independent_poles(key, parameters, coefficients, loop, controller, which)
                    sel = poles
                    for a, v in axes.items():
                        sel = sel[sel[a].astype(str) == v]
                    sel = sel[(sel["controller"] == controller) & (sel["plant"] == which)]
                    assert_same_poles(sel["real"].to_numpy() + 1j * sel["imag"].to_numpy(), want, rtol=1e-6)
                    if controller == "eq40":
                        got = _q(q, f"eq40_{which}_stability", **axes)["text"].item()
                        assert got == classify(want), (axes, which)
                    checked += 1
            want = classify(independent_poles(key, parameters, coefficients, loop, "eq44", "nominal"))
            for name in ("S", "SG", "T", "K_hat_S"):
                assert _q(q, f"{name}_stability", **axes)["text"].item() == want
    assert checked == 4 * 3 * 2 * 2 == 48           # readings x loops (literal, physical, modal) x K x plant


# ---------------------------------------------------------------------------------------------
# rootlocus
# ---------------------------------------------------------------------------------------------
def test_rootlocus_unit_gain_poles_are_roots_of_den_plus_num(cfg, parameters):
    """K_ij G*_ij with G*_11 = G*_21 = G_11 + G_12, G*_12 = G*_22 = G_21 + G_22 (Eqs. 42-43):
    closed-loop poles at unit gain are the roots of den + num."""
    from replication.stages import rootlocus as stage
    out = stage.compute(cfg, parameters)
    unit, q = out["unit_gain"], out["quantities"]
    for key in _downstream_keys(parameters, cfg):
        beta, eta, omega, zeta = nominal_of(parameters, key)
        num, den = eq41_polynomials(beta, eta, omega, zeta)
        gstar = {1: np.polyadd(num[0][0], num[0][1]), 2: np.polyadd(num[1][0], num[1][1])}   # over D(s)
        for controller in ("eq40", "eq44"):
            classes = {}
            for i, j in ((1, 1), (2, 2), (2, 1), (1, 2)):
                kn = np.poly1d([1.0, K40_NUM[i - 1][j - 1]])
                kd = np.poly1d(np.poly(K40_DEN))
                if controller == "eq44":
                    kn = kn * np.poly1d([1.0, 0.0, K44_EXTRA[j - 1]])
                    kd = np.poly1d(np.poly(K44_DEN))
                g = gstar[1] if j == 1 else gstar[2]
                L_num, L_den = np.polymul(kn.coeffs, g), np.polymul(kd.coeffs, den)
                roots = np.roots(np.polyadd(L_den, L_num))
                sel = unit
                for a, v in key.items():
                    sel = sel[sel[a].astype(str) == v]
                row = sel[(sel["controller"] == controller) & (sel["pair"].astype(str) == f"{i}{j}")]
                assert len(row) == 1
                assert row["max_real"].item() == pytest.approx(roots.real.max(), abs=1e-7 * np.abs(roots).max())
                classes[(i, j)] = classify(roots)
                if abs(roots.real.max()) > 1e-6 * np.abs(roots).max():
                    assert row["class"].item() == classes[(i, j)]
            diag = {classes[(1, 1)], classes[(2, 2)]}
            want = "unstable" if "unstable" in diag else ("marginal" if "marginal" in diag else "stable")
            assert _q(q, f"{controller}_rootlocus_stability", **key)["text"].item() == want


# ---------------------------------------------------------------------------------------------
# mu
# ---------------------------------------------------------------------------------------------
def wp_at(s):
    """W_p of Eq. 39: (s/1.1 + 1.82) / (s + 2e-4)."""
    return (s / 1.1 + 1.82) / (s + 2e-4)


def loop_maps_at(G, K):
    """S, T, T_1, K S, S G from frequency data (F, 2, 2), by the definitions of Eqs. 24-29."""
    I = np.eye(2)
    S = np.linalg.inv(I + G @ K)
    T1 = K @ G @ np.linalg.inv(I + K @ G)
    return {"S": S, "T": G @ K @ S, "T1": T1, "KS": K @ S, "SG": S @ G}


def wp_sensitivity(G_loop, K):
    """diag(W_p, W_p) (I + G K)^-1 by python-control (Eq. 39's W_p: (s/1.1 + 1.82) / (s + 2e-4))."""
    wp = control.ss(control.tf([1 / 1.1, 1.82], [1, 2e-4]))
    I2 = control.ss([], [], [], np.eye(2))
    return control.append(wp, wp) * control.feedback(I2, control.ss(G_loop) * control.ss(K))


def sigma_max(X):
    return np.linalg.svd(X, compute_uv=False)[..., 0]


def two_block_mu(N):
    """mu of a 4 x 4 N for two full 2 x 2 complex blocks: inf_d sigma-bar(D N D^-1), D = diag(d I, I)
    (exact for two full blocks, Doyle 1982), by a bounded search on log d."""
    from scipy.optimize import minimize_scalar
    def f(x):
        d = np.diag([np.exp(x)] * 2 + [1.0] * 2)
        return sigma_max(d @ N @ np.linalg.inv(d))
    res = minimize_scalar(f, bounds=(-30, 30), method="bounded", options={"xatol": 1e-10})
    return min(res.fun, f(-30), f(30))


@pytest.fixture(scope="module")
def mu_tables(cfg, parameters, coefficients):
    from replication.stages import mu as stage
    return stage.compute(cfg, parameters, coefficients)


def test_mu_curves_against_singular_values(mu_tables, cfg):
    """Literal reading (printed plant, zeta = 0, literal loop, Eq. 44): NP, W_m T, K S, the limit, and
    RS for one full complex block (mu = sigma-bar); RP against an independent two-block D-scaling."""
    assert cfg["readings"]["delta_structure"][0] == "full" and cfg["readings"]["n12"][0] == "eq28"
    c = mu_tables["curves"]
    w = c["omega"].to_numpy()
    s = 1j * w
    G = np.moveaxis(eq41_at(BETA, ETA, OMEGA, 0.0, s), -1, 0)
    K = np.moveaxis(eq44_at(s), -1, 0)
    m = loop_maps_at(G, K)
    wp, wm = wp_at(s)[:, None, None], (0.25 * ((s + 1000) / (s + 50)) ** 2)[:, None, None]
    wu = cfg["weights"]["W_u"]
    np.testing.assert_allclose(c["np"], sigma_max(wp * m["S"]), rtol=1e-7)
    np.testing.assert_allclose(c["wmt"], sigma_max(wm * m["T"]), rtol=1e-7)
    np.testing.assert_allclose(c["ks"], sigma_max(m["KS"]), rtol=1e-7)
    rs = sigma_max(wm * m["T1"])
    np.testing.assert_allclose(c["rs_upper"], rs, rtol=1e-7)
    np.testing.assert_allclose(c["rs_lower"], rs, rtol=1e-5)
    np.testing.assert_allclose(c["limit"], np.abs(wp[:, 0, 0]) * np.abs(wm[:, 0, 0])
                               / (np.abs(wp[:, 0, 0]) + np.abs(wm[:, 0, 0])), rtol=1e-10)
    N = np.concatenate([np.concatenate([wm * m["T1"], wu * m["KS"]], axis=2),
                        np.concatenate([wp * m["SG"], wp * m["S"]], axis=2)], axis=1)      # Eq. 28
    assert np.all(c["rp_lower"] <= c["rp_upper"] * (1 + 1e-9))
    assert np.all(c["rp_upper"] <= sigma_max(N) * (1 + 1e-9))
    assert np.all(c["rp_upper"] >= np.maximum(rs, sigma_max(wp * m["S"])) * (1 - 1e-7))
    for k in np.linspace(0, len(w) - 1, 12).astype(int):
        assert c["rp_upper"].iloc[k] == pytest.approx(two_block_mu(N[k]), rel=1e-4), w[k]
    # the peaks of the literal reading are suprema over omega >= 0 (AB13DD, refined mu), never below
    # the curves' maxima; the H-infinity norms of python-control's own closed loops bracketed without
    # SLICOT (control.norm calls AB13DD too): a numpy sweep below, a Hamiltonian certificate above
    q = mu_tables["quantities"]
    lit = dict(plant_parameters="printed", damping="0", loop="literal")
    Gs, Ks = plant_state_space(BETA, ETA, OMEGA), k44_ss()
    I2 = control.ss([], [], [], np.eye(2))
    S = control.feedback(I2, Gs * Ks)
    T = control.feedback(Gs * Ks, I2)
    KS = control.feedback(Ks, Gs)
    Wp2 = control.append(control.ss(control.tf([1 / 1.1, 1.82], [1, 2e-4])), control.ss(control.tf([1 / 1.1, 1.82], [1, 2e-4])))
    wm_tf = 0.25 * control.tf([1, 1000], [1, 50]) ** 2
    Wm2 = control.append(control.ss(wm_tf), control.ss(wm_tf))
    for quantity, sys, grid_max in (("np_peak", Wp2 * S, sigma_max(wp * m["S"]).max()),
                                    ("wmt_peak", Wm2 * T, sigma_max(wm * m["T"]).max()),
                                    ("ks_peak", KS, sigma_max(m["KS"]).max())):
        row = _q(q, quantity, **lit)
        assert_hinf_norm(row["value"].item(), sys, what=quantity)
        assert row["value"].item() >= grid_max * (1 - 1e-9)
        assert "(AB13DD)" in row["evidence"].item()
    # NP is attained at omega = 0 (W_p has its pole at 2e-4 rad/s), below the mu grid: |W_p(0)| sigma-bar(S(0))
    S0 = np.asarray(control.evalfr(S, 0))
    assert _q(q, "np_peak", **lit)["value"].item() == pytest.approx(1.82 / 2e-4 * sigma_max(S0), rel=1e-6)
    assert _q(q, "np_peak", **lit)["value"].item() > 4 * sigma_max(wp * m["S"]).max()
    T1 = control.feedback(Ks * Gs, I2)
    # one full complex block: mu = sigma-bar, the RS peak is ||W_m T_1||_inf
    rs = _q(q, "rs_peak", delta_structure="full", **lit)["value"].item()
    assert_hinf_norm(rs, Wm2 * T1, what="rs_peak")
    # the margin of Sec. 4.3 is 1 / mu_Delta(N_11): one definition with RS (Eq. 25), not the output-side W_m T;
    # for a full block mu = sigma-bar, so 1 / margin is ||W_m T_1||_inf (checked independently of the stage)
    assert_hinf_norm(1 / _q(q, "rs_margin", delta_structure="full", **lit)["value"].item(), Wm2 * T1,
                     what="1 / rs_margin")
    assert _q(q, "all_achieved", delta_structure="full", n12="eq28", **lit)["text"].item() == "false"


def test_mu_rp_at_least_np_and_rs_on_every_row(mu_tables):
    """RP >= max(NP, RS): N_22 = W_p S and N_11 are sub-blocks of N (every reading, every row)."""
    q = mu_tables["quantities"]
    axes = ["plant_parameters", "damping", "loop"]
    rp = q[q["quantity"] == "rp_peak"]
    assert len(rp)
    for _, row in rp.iterrows():
        key = {a: row[a] for a in axes}
        npk = _q(q, "np_peak", **key)["value"].item()
        rs = _q(q, "rs_peak", delta_structure=row["delta_structure"], **key)["value"].item()
        if row["text"] == UNSTABLE:
            assert _q(q, "np_peak", **key)["text"].item() == UNSTABLE
            continue
        assert row["value"] >= max(npk, rs) * (1 - 1e-6), key


def test_mu_limit_and_per_controller_verdicts(mu_tables, parameters, coefficients, cfg):
    q = mu_tables["quantities"]
    # S + T = I: NP and RS are jointly impossible where 1/|W_p| + 1/|W_m| < 1 (e.g. at 0.01 rad/s)
    w = np.logspace(-3, 4, 2000)
    joint = not np.any(1 / np.abs(wp_at(1j * w)) + 1 / wm_abs(w) < 1)
    assert _q(q, "np_rs_jointly_possible")["text"].item() == str(joint).lower() == "false"
    lim = mu_tables["limit"]
    np.testing.assert_allclose(lim["lower_bound"], np.abs(wp_at(1j * lim["omega"])) * wm_abs(lim["omega"])
                               / (np.abs(wp_at(1j * lim["omega"])) + wm_abs(lim["omega"])), rtol=1e-10)
    ctl = mu_tables["controllers"]
    for key in _downstream_keys(parameters, cfg):
        for loop in cfg["readings"]["loop"]:
            axes = dict(key, loop=loop)
            for controller in ("eq40", "eq44"):
                p = independent_poles(key, parameters, coefficients, loop, controller, "nominal")
                sel = ctl
                for a, v in axes.items():
                    sel = sel[sel[a].astype(str) == v]
                row = sel[sel["controller"] == controller]
                assert row["closed_loop"].item() == classify(p)
                assert row["max_real_pole"].item() == pytest.approx(p.real.max(), abs=1e-7 * np.abs(p).max())
                if classify(p) != "stable":
                    assert np.isinf(row[["np", "rs", "rp", "wmt", "ks"]].to_numpy(float)).all()
            if classify(independent_poles(key, parameters, coefficients, loop, "eq44", "nominal")) != "stable":
                assert _q(q, "np_peak", **axes)["text"].item() == UNSTABLE
                assert set(_q(q, "rs_margin", **axes)["text"]) == {UNSTABLE}     # one row per delta_structure


# ---------------------------------------------------------------------------------------------
# timeresp
# ---------------------------------------------------------------------------------------------
def step_responses(G_loop, K, t):
    """Step r = [theta_d, 0] of u = K (r - y), y = G_loop u by python-control's forced_response:
    (theta, y(l), tau = u_1 + u_2)."""
    T = closed_loop(G_loop, K)
    KS = control.feedback(control.ss(K), control.ss(G_loop), sign=-1)
    U = np.vstack([np.full_like(t, THETA_D), np.zeros_like(t)])
    with np.errstate(all="ignore"):
        y = control.forced_response(T, t, U).outputs
        u = control.forced_response(KS, t, U).outputs
    return y[0], y[1], u[0] + u[1]


def assert_close_to_running_peak(got, want, rtol=1e-6):
    """|got - want| within rtol of the largest |want| so far (responses that grow without bound)."""
    scale = np.maximum.accumulate(np.abs(want)) + 1e-300
    assert np.all(np.abs(np.asarray(got) - want) <= rtol * scale + 1e-12), np.max(np.abs(got - want) / scale)


@pytest.fixture(scope="module")
def timeresp(cfg, parameters, coefficients):
    from replication.stages import timeresp as stage
    return stage.compute(cfg, parameters, coefficients)


def test_timeresp_curves_by_python_control(timeresp):
    """Literal plant reading (printed Eqs. 31-36, zeta = 0), physical loop: Eq. 44 on the nominal and
    perturbed arms and Eq. 40 on the perturbed arm, recomputed with python-control."""
    c = timeresp["curves"]
    t = c["t"].to_numpy()
    np.testing.assert_allclose(t, np.linspace(0, 20, t.size), rtol=0, atol=1e-12)
    pert = (tuple(1.2 * np.array(BETA)), tuple(0.8 * np.array(ETA)), OMEGA)
    nominal = loop_for("physical", BETA, ETA, OMEGA, 0.0, J_TOT, (2.0, -2.0))
    perturbed = loop_for("physical", *pert, 0.0, J_TOT, (2.0, -2.0))
    for suffix, G in (("nominal", nominal), ("perturbed", perturbed)):
        th, tip, tau = step_responses(G, k44_ss(), t)
        assert_close_to_running_peak(c[f"theta_{suffix}"], th)
        assert_close_to_running_peak(c[f"tip_{suffix}"], tip)
        assert_close_to_running_peak(c[f"tau_{suffix}"], tau)
    assert c["tau_nominal"].iloc[0] == pytest.approx(THETA_D * 2, rel=1e-12)   # tau(0+) = [1 1] K(inf) r = 2 theta_d
    _, tip40, _ = step_responses(perturbed, k40_ss(), t)
    assert_close_to_running_peak(c["tip_eq40_perturbed"], tip40)


def test_timeresp_verdicts_follow_the_closed_loop_poles(timeresp, parameters, coefficients, cfg):
    q = timeresp["quantities"]
    for key in _downstream_keys(parameters, cfg):
        axes = dict(key, loop="physical")
        s_n = classify(independent_poles(key, parameters, coefficients, "physical", "eq44", "nominal")) == "stable"
        s_p = classify(independent_poles(key, parameters, coefficients, "physical", "eq44", "perturbed")) == "stable"
        if not s_n:
            # one rule for an unstable loop: every step quantity is the marker, with one evidence text
            names = ("overshoot_nominal", "rise_time_nominal", "ss_error_nominal", "peak_torque_nominal",
                     "settling_time_nominal", "spec_met_nominal", "tip_vibration_suppressed")
            rows = [_q(q, name, **axes) for name in names]
            assert all(r["text"].item() == UNSTABLE for r in rows), names
            assert len({r["evidence"].item() for r in rows}) == 1 and rows[0]["evidence"].item().startswith(
                ("unstable, max Re p = ", "not stable (poles on the imaginary axis), max Re p = "))
        if not (s_n and s_p):
            assert _q(q, "tip_perturbed_larger", **axes)["text"].item() == "undefined"
            assert _q(q, "torque_perturbed_larger", **axes)["text"].item() == "undefined"
        for name in ("overshoot_nominal", "spec_met_nominal"):
            assert _q(q, name, **dict(key, loop="literal"))["text"].item() == "undefined"


# ---------------------------------------------------------------------------------------------
# pid
# ---------------------------------------------------------------------------------------------
def pid_closed_loop(arm, kp, ki, kd, n_filter):
    """tau = (kp + ki/s)(theta_d - theta) - kd s / (1 + s/N) theta around the arm (tau -> theta, y),
    by python-control's interconnect: outputs theta, y(l), tau. A term of gain 0 is left out (a PD,
    Ki = 0, has no integrator; a PI, Kd = 0, no derivative filter)."""
    P = control.ss(arm.A, arm.B, arm.C, arm.D, inputs=["tau"], outputs=["theta", "y"])
    Ce = control.ss(control.tf([kp, ki], [1, 0]) if ki else control.tf([kp], [1]), inputs=["e"], outputs=["ue"])
    Cy = control.ss(control.tf([kd, 0], [1 / n_filter, 1]) if kd else control.tf([0.0], [1]),
                    inputs=["theta"], outputs=["uy"])
    err = control.summing_junction(inputs=["thd", "-theta"], output="e")
    tau = control.summing_junction(inputs=["ue", "-uy"], output="tau")
    return control.interconnect([P, Ce, Cy, err, tau], inputs=["thd"], outputs=["theta", "y", "tau"])


@pytest.fixture(scope="module")
def pid_tables(cfg, parameters, coefficients):
    from replication.stages import pid as stage
    return stage.compute(cfg, parameters, coefficients)


def _pid_rows(gains, key):
    sel = gains
    for a, v in key.items():
        sel = sel[sel[a].astype(str) == v]
    assert sorted(sel["design"]) == ["budget", "unconstrained"], key
    return {r["design"]: r for _, r in sel.iterrows()}


def test_pid_reported_loops(pid_tables, parameters, coefficients, cfg):
    """For every reading and design (``budget``: within the torque budget; ``unconstrained``): a found
    PID's closed loop rebuilt with python-control (its own N) is stable, and its ITAE, peak torque and
    steady-state error are those reported (the error theta_d (1 - T(0)) of the exact final value, T(0) by
    python-control's dcgain of the rebuilt loop; the error after the horizon is in the evidence); the
    budget design is within the budget, which is the bang-bang 4 J theta_d / t_r^2 (t_r = 1.5 s) because
    Eq. 44 does not stabilise the arm there; dropping the budget does not worsen the ITAE; the least peak
    torque found is at most that of either design."""
    gains, q = pid_tables["gains"], pid_tables["quantities"]
    t = np.linspace(0, 20, 2001)
    n_tuned = 0
    for key in _downstream_keys(parameters, cfg):
        rows = _pid_rows(gains, key)
        robust = classify(independent_poles(key, parameters, coefficients, "physical", "eq44", "nominal"))
        J, phi = geometry(key, coefficients)
        beta, eta, omega, zeta = nominal_of(parameters, key)
        arm = arm_state_space(beta, eta, omega, zeta, J, phi)
        for design, row in rows.items():
            if robust != "stable":
                assert row["budget"] == pytest.approx(4 * J * THETA_D / RISE_TIME ** 2, rel=1e-12)
            if not bool(row["stable"]):
                assert row["stability"] == "none found" and np.isnan(row["kp"]) and np.isinf(row["itae"])
                continue
            assert (row["N"] > 0 or row["kd"] == 0) and row["n_stabilising"] > 0
            assert row["family"] == {(False, False): "PID", (True, False): "PD", (False, True): "PI",
                                     (True, True): "P"}[(row["ki"] == 0, row["kd"] == 0)]
            cl = pid_closed_loop(arm, row["kp"], row["ki"], row["kd"], row["N"])
            poles = np.linalg.eigvals(cl.A)
            assert classify(poles) == "stable", (key, design)
            assert row["max_re_pole"] == pytest.approx(np.max(poles.real), rel=1e-4, abs=1e-9)
            y = control.forced_response(cl, t, np.full_like(t, THETA_D)).outputs
            e = THETA_D - y[0]
            assert row["itae"] == pytest.approx(np.trapezoid(t * np.abs(e), t), rel=1e-6)
            assert row["peak_torque"] == pytest.approx(np.max(np.abs(y[2])), rel=1e-6)
            assert row["least_peak_torque"] <= row["peak_torque"] * (1 + 1e-9)
            if design == "budget":
                n_tuned += 1
                assert row["peak_torque"] <= row["budget"] * (1 + 1e-6)
                assert _q(q, "pid_kp", **key)["value"].item() == row["kp"]
                e_ss = THETA_D * (1.0 - np.asarray(control.dcgain(cl)).reshape(-1)[0])   # theta_d -> theta
                has_err = abs(e_ss) > 0.01 * THETA_D                 # "zero" error: within 1 % of theta_d
                row_ss = _q(q, "pid_has_ss_error", **key)
                assert row_ss["text"].item() == str(has_err).lower()
                ev = row_ss["evidence"].item()
                assert f"PID steady-state error {np.rad2deg(e_ss):.3g} deg, the exact final value" in ev or (
                    abs(e_ss) < 1e-12 and "the exact final value" in ev)
                got = re.search(r"after the 20 s horizon the error is (\S+) deg", ev)
                assert got and float(got.group(1)) == pytest.approx(np.rad2deg(e[-1]), rel=1e-2, abs=1e-6)
        budget, free = rows["budget"], rows["unconstrained"]
        if bool(budget["stable"]):
            assert bool(free["stable"]) and free["itae"] <= budget["itae"] * (1 + 1e-9)
        else:
            assert _q(q, "pid_kp", **key)["text"].item() == "undefined"
    assert n_tuned == 2                                       # the two damped readings


def test_pid_undamped_arm_has_stabilising_pids_outside_the_budget(pid_tables, parameters, cfg):
    """The undamped arm (zeta = 0): the search finds stabilising PIDs (the unconstrained design, rebuilt
    above, is one), but none within the budget: the least peak torque found exceeds the budget, the
    claims are undefined and their evidence says so with both numbers."""
    gains, q = pid_tables["gains"], pid_tables["quantities"]
    keys = [k for k in _downstream_keys(parameters, cfg) if float(k["damping"]) == 0.0]
    assert keys
    for key in keys:
        rows = _pid_rows(gains, key)
        assert not bool(rows["budget"]["stable"]) and bool(rows["unconstrained"]["stable"])
        least, budget = rows["budget"]["least_peak_torque"], rows["budget"]["budget"]
        assert rows["budget"]["n_stabilising"] > 0 and least > budget
        for name in ("pid_kp", "pid_has_ss_error", "pid_more_torque"):
            row = _q(q, name, **key)
            assert row["text"].item() == "undefined"
            ev = row["evidence"].item()
            assert "stabilising PIDs exist" in ev and "none found within the torque budget" in ev
            assert f"{least:.3g} N m against a budget of {budget:.3g} N m" in ev


def test_pid_evidence_when_no_stabilising_pid_is_in_the_ranges(parameters, coefficients, cfg):
    """With a box of small gains (Ki <= 1e-3, N <= 2 rad/s) no PID stabilises the undamped arm: the
    evidence says none was found and states the ranges and the effort; the damped arms still get one."""
    from replication.stages import pid as stage
    small = {"pid.kp_min": 1e-3, "pid.kp_max": 1e-2, "pid.ki_min": 1e-4, "pid.ki_max": 1e-3, "pid.kd_min": 1e-3,
             "pid.kd_max": 1e-2, "pid.filter_min": 1.0, "pid.filter_max": 2.0, "pid.samples": 256, "pid.starts": 4,
             "pid.population": 10, "pid.generations": 10, "pid.local_evaluations": 80}
    out = stage.compute(load_config(REPO / "config" / "fast.yaml", small), parameters, coefficients)
    gains, q = out["gains"], out["quantities"]
    for key in _downstream_keys(parameters, cfg):
        rows = _pid_rows(gains, key)
        if float(key["damping"]) == 0.0:
            assert rows["budget"]["n_stabilising"] == 0 and np.isinf(rows["budget"]["least_peak_torque"])
            assert not rows["budget"]["stable"] and not rows["unconstrained"]["stable"]
            ev = _q(q, "pid_kp", **key)["evidence"].item()
            assert _q(q, "pid_kp", **key)["text"].item() == "undefined"
            assert ev.startswith("no stabilising PID found in the stated ranges")
            assert "Kp in [0.001, 0.01] N m/rad, Ki in [0.0001, 0.001] N m/(rad s)" in ev
            assert "Kd in [0.001, 0.01] N m s/rad, N in [1, 2] rad/s" in ev and "256 Sobol points" in ev
            assert "4 spectral-abscissa searches" in ev
        else:
            assert bool(rows["budget"]["stable"]) and rows["budget"]["n_stabilising"] > 0


def test_pid_kp_on_the_edge_of_the_box_is_undefined(parameters, coefficients, cfg):
    """With Kp <= 0.1 N m/rad (the optimum within the budget is about 0.5 to 1.1 on the damped and consistent
    arms) the budget design's Kp sits on the ceiling: pid_kp is then undefined, its evidence says the value
    is the box's bound, and the gains table lists the edge; the steady-state claim is still evaluated."""
    from replication.stages import pid as stage
    small = {"pid.kp_max": 0.1, "pid.samples": 256, "pid.starts": 4, "pid.population": 10, "pid.generations": 10,
             "pid.local_evaluations": 80}
    out = stage.compute(load_config(REPO / "config" / "fast.yaml", small), parameters, coefficients)
    gains, q = out["gains"], out["quantities"]
    on_edge = 0
    for key in _downstream_keys(parameters, cfg):
        row = _pid_rows(gains, key)["budget"]
        if not bool(row["stable"]):
            continue
        assert row["kp"] <= 0.1
        if np.log(0.1 / row["kp"]) <= 1e-3 * np.log(0.1 / 1e-3):
            on_edge += 1
            kp = _q(q, "pid_kp", **key)
            assert kp["text"].item() == "undefined"
            assert (f"Kp = {row['kp']:.4g} is at the edge of the searched box [0.001, 0.1] N m/rad: its value is the "
                    "box's bound") in kp["evidence"].item()
            assert "kp:max" in str(row["at_edge"])
            assert _q(q, "pid_has_ss_error", **key)["text"].item() in ("true", "false")
        else:
            assert _q(q, "pid_kp", **key)["value"].item() == row["kp"]
    assert on_edge >= 1


def test_pid_tuned_loops_are_stable_by_the_tables_rule(pid_tables, parameters, coefficients, cfg):
    """Every design reported stable is stable by the tables' rule |Re p| <= 1e-9 max(1, |p|) = on the axis
    (the former grid search's damped designs left poles on the axis to rounding)."""
    gains = pid_tables["gains"]
    checked = 0
    for key in _downstream_keys(parameters, cfg):
        J, phi = geometry(key, coefficients)
        beta, eta, omega, zeta = nominal_of(parameters, key)
        for design, row in _pid_rows(gains, key).items():
            if not bool(row["stable"]):
                continue
            cl = pid_closed_loop(arm_state_space(beta, eta, omega, zeta, J, phi),
                                 row["kp"], row["ki"], row["kd"], row["N"])
            assert classify(np.linalg.eigvals(cl.A)) == "stable", (key, design)
            checked += 1
    assert checked == 6                                       # 2 damped x 2 designs, 2 undamped unconstrained


# ---------------------------------------------------------------------------------------------
# montecarlo
# ---------------------------------------------------------------------------------------------
def test_montecarlo_draws_and_verdicts(cfg, parameters, coefficients):
    from replication.analysis.montecarlo import draw_plants
    from replication.stages import montecarlo as stage
    mc = cfg["montecarlo"]
    zeta = cfg["readings"]["damping"][0]
    assert cfg["readings"]["plant_parameters"][0] == "printed"
    nominal = stage.nominal(parameters, {"plant_parameters": "printed", "damping": zeta,
                                         **{a: "*" for a in MODAL_AXES}})
    # the documented scheme: one generator, uniform factors in [1 - box, 1 + box], split in chunks
    f = np.random.default_rng(mc["seed"]).uniform(1 - BOX, 1 + BOX, size=(mc["n"], 3, 2))
    draws = [d for c in range(mc["chunks"]) for d in draw_plants(nominal, BOX, mc["n"], mc["seed"], c, mc["chunks"])]
    assert [k for k, _ in draws] == list(range(mc["n"]))
    assert [k for k, _ in draw_plants(nominal, BOX, mc["n"], mc["seed"], 0, 1)] == list(range(mc["n"]))
    w = np.logspace(-3, 4, 400)
    for k, G in draws:
        for name, nom in (("beta", BETA), ("eta", ETA), ("omega", OMEGA)):
            ratio = np.asarray(getattr(G, name)) / np.asarray(nom)
            assert np.all((ratio >= 1 - BOX) & (ratio <= 1 + BOX)), (k, name, ratio)
        np.testing.assert_allclose([G.beta, G.eta, G.omega], np.asarray([BETA, ETA, OMEGA]) * f[k], rtol=1e-14)
        assert G.zeta == zeta
    rows = pd.concat([stage.compute_chunk(cfg, parameters, coefficients, None, c) for c in range(mc["chunks"])])
    assert len(rows) == mc["n"] * 2 * len(cfg["readings"]["loop"])
    plants = dict(draws)
    for r in rows.itertuples():
        G = plants[r.index]
        Gl = loop_for(r.loop, G.beta, G.eta, G.omega, zeta, J_TOT, (2.0, -2.0))
        K = k40_ss() if r.controller == "eq40" else k44_ss()
        p = np.linalg.eigvals(closed_loop(Gl, K).A)
        assert bool(r.stable) == (classify(p) == "stable"), (r.index, r.controller, r.loop)
        assert r.max_real_pole == pytest.approx(p.real.max(), abs=1e-7 * np.abs(p).max())
        if r.stable and r.loop == "literal":
            s = 1j * w
            m = loop_maps_at(np.moveaxis(eq41_at(G.beta, G.eta, G.omega, zeta, s), -1, 0),
                             np.moveaxis((eq40_at if r.controller == "eq40" else eq44_at)(s), -1, 0))
            # ||W_p S||_inf over omega >= 0 of python-control's own closed loop, bracketed without SLICOT
            # (a numpy sweep, a Hamiltonian certificate); above the grid
            assert_hinf_norm(r.peak_WpS, wp_sensitivity(Gl, K), what=(r.index, r.controller))
            assert r.peak_WpS >= sigma_max(wp_at(s)[:, None, None] * m["S"]).max() * (1 - 1e-9)
