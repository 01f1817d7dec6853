"""hinfsyn, hinfnorm and the LFT helpers against published cases and independent checks."""

import control
import numpy as np
import pytest
import slycot
from scipy.optimize import minimize_scalar

from replication.robust import (HinfError, freqresp, hinfnorm, hinfsyn, lft_lower, lft_upper)

from .conftest import case, rp_plant, ss_from


def _sigma_max(sys, w):
    """Largest singular value of C (jwI - A)^-1 B + D at each w, by numpy alone."""
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    eye = np.eye(A.shape[0])
    return np.array([np.linalg.svd(C @ np.linalg.solve(1j * wk * eye - A, B) + D, compute_uv=False)[0]
                     for wk in np.atleast_1d(w)])


def _swept_peak(sys, w_hi=1e4, n=4000):
    """Peak gain from a dense sweep (w = 0 and a log grid up to w_hi), refined by a bounded 1-D
    search between the neighbours of the best grid point."""
    w = np.concatenate([[0.0], np.logspace(-4, np.log10(w_hi), n)])
    s = _sigma_max(sys, w)
    k = int(np.argmax(s))
    res = minimize_scalar(lambda x: -_sigma_max(sys, x)[0], bounds=(w[max(k - 1, 0)], w[min(k + 1, n)]),
                          method="bounded", options={"xatol": 1e-10 * max(w[k], 1e-6)})
    return max(s[k], -res.fun)


def _independent_norm(sys):
    """||sys||_inf by python-control's Hamiltonian bisection (method="scipy", not SLICOT AB13DD).

    python-control 0.10.2 builds that Hamiltonian with an identity sized by the outputs, so it fails
    for non-square systems; zero rows or columns (which leave the norm unchanged) make it square.
    """
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    p, m = D.shape
    k = max(p, m)
    B, C = np.hstack([B, np.zeros((B.shape[0], k - m))]), np.vstack([C, np.zeros((k - p, C.shape[1]))])
    D = np.pad(D, ((0, k - p), (0, k - m)))
    return control.norm(control.ss(A, B, C, D), p="inf", tol=1e-10, method="scipy")


def _closed_loop(P, K, nmeas, ncon):
    """F_L(P, K) built by python-control's own StateSpace.lft (not the package's lft_lower)."""
    return control.ss(P).lft(control.ss(K), nu=ncon, ny=nmeas)


def test_hinfnorm_published_cases():
    d = case("hinfnorm_slicot_ab13dd_ab13cd")
    g, f = hinfnorm(ss_from(d["inputs"]))
    assert g == pytest.approx(d["expected"]["AB13DD_Linf_norm"], rel=d["tolerance"]["norm_rtol"])
    assert f == pytest.approx(d["expected"]["peak_frequency"], rel=d["tolerance"]["freq_rtol"])
    d = case("hinfnorm_pycontrol_mimo3")
    assert hinfnorm(ss_from(d["inputs"]))[0] == pytest.approx(d["expected"]["hinf"], rel=1e-5)
    assert hinfnorm(control.ss([[1.0]], [[1.0]], [[1.0]], [[0.0]]))[0] == np.inf


def test_sb10fd_example_fixed_gamma_closed_loop_poles():
    """SLICOT SB10FD example at gamma = 15: the closed-loop poles printed in SB10FD.res."""
    d = case("hinf_slicot_sb10fd_example")
    P = ss_from(d["inputs"])
    r = hinfsyn(P, 2, 2, gamma=d["inputs"]["gamma"])
    expected = np.array(d["expected"]["closed_loop_poles_re"]) + 1j * np.array(d["expected"]["closed_loop_poles_im"])
    CL = _closed_loop(P, r.K, 2, 2)
    for got in (np.linalg.eigvals(r.CL.A), np.linalg.eigvals(CL.A)):
        assert len(got) == len(expected)
        for p in expected:
            assert np.min(np.abs(got - p)) <= d["tolerance"]["poles_rel"] * abs(p) * 10
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    # Derived value, NOT published (case notes): ||lft(P, K)||_inf ~= 13.32 for the gamma = 15 controller.
    # Checked with two norms independent of the package's AB13DD call: python-control's Hamiltonian
    # bisection and a refined frequency sweep, both on the closed loop python-control builds from P and K.
    norm = _swept_peak(CL)
    assert round(norm, 2) == 13.32
    assert _independent_norm(CL) == pytest.approx(norm, rel=1e-4)
    assert r.gamma == pytest.approx(norm, rel=1e-8) and norm <= 15


def test_sb10fd_example_optimal_gamma():
    """Optimal gamma of the SB10FD example data.

    Derived value, NOT published (case notes): gamma_opt ~= 10.18. hinfsyn promises the optimum in
    (gamma_lower, gamma_design], gamma_design at most 0.2 % above it, and gamma = the achieved norm.
    """
    d = case("hinf_slicot_sb10fd_example")
    P = ss_from(d["inputs"])
    r = hinfsyn(P, 2, 2)
    # the printed 10.18 stands for [10.175, 10.185): the bracket must overlap that interval
    assert r.gamma_lower < r.gamma <= r.gamma_design <= 1.002 * r.gamma_lower
    assert r.gamma_lower < 10.185 and r.gamma_design >= 10.175
    assert r.gamma <= 1.002 * 10.185                    # within 0.2 % above the optimum
    # SLICOT SB10AD's own gamma iteration (a different routine from hinfsyn's SB10FD bisection)
    gamma_ad = slycot.sb10ad(P.nstates, P.ninputs, P.noutputs, 2, 2, 100.0, P.A, P.B, P.C, P.D,
                             job=1, gtol=1e-6)[0]
    assert round(gamma_ad, 2) == 10.18
    assert r.gamma_lower <= gamma_ad * (1 + 1e-5) and gamma_ad <= r.gamma_design * (1 + 1e-5)
    # the achieved norm, independently: closed loop from python-control, stable by its eigenvalues
    CL = _closed_loop(P, r.K, 2, 2)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    norm = _swept_peak(CL)
    assert r.gamma == pytest.approx(norm, rel=1e-8)
    # This near-optimal loop peaks at omega = 0 and has a pole near -6.7e3: python-control's Hamiltonian
    # bisection (its np.isclose(Re, 0) test on the eigenvalue pair near 0) stops about 5e-4 low, below
    # sigma-bar(CL(0)) itself (a direct solve), so it is checked only to 1e-3 here, and the sweep
    # against that DC gain.
    assert norm >= _sigma_max(CL, 0.0)[0] * (1 - 1e-12)
    assert _independent_norm(CL) == pytest.approx(norm, rel=1e-3)
    assert 10.175 <= norm <= 1.002 * 10.185


def test_pycontrol_first_order_case():
    d = case("hinf_pycontrol_hinfsyn_first_order")
    P = ss_from(d["inputs"])
    r = hinfsyn(P, 1, 1)
    K = d["expected"]["K"]
    w = np.array([0.1, 1.0, 10.0])
    ref = control.ss(K["A"], K["B"], K["C"], K["D"])
    np.testing.assert_allclose(freqresp(r.K, w), freqresp(ref, w), atol=1e-6)


def test_closed_loop_norm_equals_gamma_on_rp_problem():
    P = rp_plant()
    r = hinfsyn(P, 1, 1)
    CL = _closed_loop(P, r.K, 1, 1)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    norm = _swept_peak(CL)
    assert r.gamma == pytest.approx(norm, rel=1e-8)
    assert _independent_norm(CL) == pytest.approx(norm, rel=1e-4)
    assert r.gamma <= r.gamma_design <= 1.002 * r.gamma_lower


def test_imaginary_axis_modes_raise():
    # an integrator that u cannot move: not stabilizable
    A = np.diag([0.0, -1.0])
    B = np.array([[1.0, 0.0], [0.0, 1.0]])               # w drives the integrator, u the other state
    C = np.array([[1.0, 1.0], [1.0, 1.0]])
    D = np.array([[0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(HinfError, match="stabilizable"):
        hinfsyn(control.ss(A, B, C, D), 1, 1)
    # an undamped mode not seen by y: not detectable
    A = np.array([[0.0, 1.0, 0.0], [-4.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    B = np.array([[0.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    C = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    D = np.array([[0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(HinfError, match="detectable"):
        hinfsyn(control.ss(A, B, C, D), 1, 1)


def test_rank_deficient_d12_raises():
    P = control.ss([[-1.0]], [[1.0, 1.0]], [[1.0], [1.0]], [[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(HinfError, match="D12"):
        hinfsyn(P, 1, 1)


def test_lft_formulas_agree():
    P = rp_plant()
    K = control.ss([[-2.0]], [[1.0]], [[1.5]], [[0.3]])
    w = np.logspace(-2, 2, 7)
    CL = lft_lower(P, K, 1, 1)
    np.testing.assert_allclose(freqresp(CL, w), lft_lower(freqresp(P, w), freqresp(K, w), 1, 1), rtol=1e-9)
    # upper LFT of a 2x2 matrix against Eq. 47 written out
    M = np.array([[0.5, 2.0], [1.0, 3.0]])
    delta = np.array([[0.4]])
    assert lft_upper(M, delta)[0, 0] == pytest.approx(3.0 + 1.0 * 0.4 * 2.0 / (1 - 0.5 * 0.4))
