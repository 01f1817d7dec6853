"""hinfsyn, hinfnorm and the LFT helpers against published cases and independent checks."""

import control
import numpy as np
import pytest
import slycot
from scipy.optimize import brentq, minimize_scalar

from replication.robust import (HinfError, freqresp, hinfnorm, hinfsyn, lft_lower, lft_upper)

from ..independent_norm import eigenvalues_with_bounds, hamiltonian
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
    return control.norm(control.ss(A, B, C, D), p="inf", tol=_PC_TOL, method="scipy")


# python-control 0.10.2's method="scipy" (control/sysnorm.py, read in the venv): gaml = sigma-bar(D),
# gamu = max(1, 2 sigma-bar(D)) doubled while H(gamu) "has" an imaginary-axis eigenvalue; then
# gam = (gaml + gamu) / 2 replaces gaml if any(np.isclose(la.eigvals(H(gam)).real, 0.0)), else gamu,
# until (gamu - gaml) / gamu <= tol; it returns the last gam. np.isclose(x, 0) is |x| <= 1e-8, an
# ABSOLUTE threshold, applied to eigenvalues from LAPACK dgeev, which ignores the Hamiltonian structure.
_PC_ATOL = 1e-8
_PC_TOL = 1e-10


def _pycontrol_bisection_bracket(sys, peak):
    """(lo, hi, e_lo, e_hi): where python-control's Hamiltonian bisection of ``sys`` must land, from
    LAPACK's error bound on every eigenvalue it decides by (``eigenvalues_with_bounds``), not from any
    machine's result. ``peak`` is the swept peak (a value of sigma-bar, so at most the norm N).

    Its answer can only be off through a wrong decision, of two kinds:

    * LOW: at a level gamma < N there is an eigenvalue exactly on the axis at every crossing
      frequency w_c (sigma-bar(j w_c) = gamma). It is read as "no crossing" (gamu = gamma < N) only if
      each is computed more than 1e-8 off the axis, impossible when LAPACK's bound for one of them is
      <= 1e-8. That bound grows as the crossing flattens (the pair near the peak coalesces), so near
      the peak python-control cannot see crossings: on a flat (H-infinity optimal) loop with a large
      Hamiltonian (4e9 for the RP loop: EPS ||H|| ~ 1e-6, a hundred times 1e-8) it stops low by how
      far sigma-bar falls over the band where its test is blind. That is e_lo.
    * HIGH: at a level gamma > N no eigenvalue is on the axis; one is read as on it only if computed
      within 1e-8, impossible when every eigenvalue is more than 1e-8 + 2 bounds off the axis (ours
      and python-control's computed values are each within a bound of the true one). Above N the pair
      at the peak leaves the axis like sqrt(gamma - N), so e_hi is tiny.

    Levels it can try before a first wrong decision: the doubling levels g0 2^k, g0 = max(1,
    2 sigma-bar(D)), and bisection midpoints of a bracket that still holds N, so in
    [(sigma-bar(D) + N) / 2, max(g0, 2 N)]. They are checked at quarter-decade distances from
    ``peak`` (and at the doubling levels and the range's ends); the bounds vary smoothly between. With
    every decision right from e on, the exit test (gamu - gaml) / gamu <= tol gives
    peak (1 - e_lo) (1 - tol) <= answer <= peak (1 + e_hi) / (1 - tol).
    """
    w = np.concatenate([[0.0], np.logspace(-4, 7, 4000)])
    s = _sigma_max(sys, w)
    dn = float(np.linalg.norm(np.asarray(sys.D, dtype=float), 2))
    g0 = max(1.0, 2.0 * dn)
    doubling = g0 * 2.0 ** np.arange(60)

    def seen(gamma):
        """A crossing at gamma whose eigenvalue python-control must read as imaginary."""
        lam, bound = eigenvalues_with_bounds(hamiltonian(sys, gamma))
        for k in np.flatnonzero((s[:-1] - gamma) * (s[1:] - gamma) < 0):
            wc = brentq(lambda x: _sigma_max(sys, x)[0] - gamma, w[k], w[k + 1], xtol=1e-14, rtol=1e-14)
            i = int(np.argmin(np.abs(lam - 1j * wc)))
            # the computed eigenvalue at j w_c (w_c from brentq on the numpy sweep, to ~1e-10 |w_c|)
            if abs(lam[i] - 1j * wc) <= bound[i] + 1e-10 * wc and bound[i] <= _PC_ATOL:
                return True
        return False

    def clear(gamma):
        """No eigenvalue python-control can read as imaginary at gamma."""
        lam, bound = eigenvalues_with_bounds(hamiltonian(sys, gamma))
        return bool(np.all(np.abs(lam.real) > _PC_ATOL + 2 * bound))

    def first_right(levels, must, right):
        """Smallest e of the descending quarter-decade ``levels`` from which every decision is right."""
        if not all(right(g) for g in must):
            return np.inf
        e_ok = np.inf
        for e in levels:
            if not right(e[1]):
                break
            e_ok = e[0]
        return e_ok

    e_max = (1 - dn / peak) / 2
    quarter = lambda top, bottom: 10.0 ** (np.arange(np.floor(4 * np.log10(top)), 4 * bottom - 1, -1) / 4)
    below = [(e, peak * (1 - e)) for e in quarter(e_max, -6)]
    e_lo = first_right(below, [g for g in doubling if g < peak] + [peak * (1 - e_max)], seen)
    e_top = max(g0 / peak, 2.0) - 1
    above = [(e, peak * (1 + e)) for e in quarter(e_top, -12)]
    e_hi = first_right(above, [g for g in doubling if peak < g <= peak * (1 + e_top)] + [peak * (1 + e_top)],
                       clear)
    if not np.isfinite(e_lo):
        e_lo = 1.0
    return peak * (1 - e_lo) * (1 - _PC_TOL), peak * (1 + e_hi) / (1 - _PC_TOL), e_lo, e_hi


def _assert_pycontrol_bisection_agrees(CL, norm):
    """python-control's bisection lands inside the bracket its decisions allow (one-sided, both ends),
    and the bracket is narrow enough to test it: within 5 % below, 1e-5 above the swept peak."""
    lo, hi, e_lo, e_hi = _pycontrol_bisection_bracket(CL, norm)
    assert e_lo <= 0.05 and e_hi <= 1e-5, (e_lo, e_hi)
    got = _independent_norm(CL)
    assert lo <= got <= hi, (got, norm, e_lo, e_hi)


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
    _assert_pycontrol_bisection_agrees(CL, norm)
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
    # This near-optimal loop is flat from omega = 0 to some 50 rad/s and has a pole near -6.7e3:
    # python-control's bisection cannot see the crossings in that flat band (its absolute 1e-8 test
    # against dgeev's eigenvalue errors) and stops low, below sigma-bar(CL(0)) itself (a direct
    # solve); it is checked against the one-sided bracket its decisions allow, and the sweep against
    # that DC gain.
    assert norm >= _sigma_max(CL, 0.0)[0] * (1 - 1e-12)
    _assert_pycontrol_bisection_agrees(CL, norm)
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
    # python-control's bisection errs only low here (about 1e-4 on the kernels tried: issue 22), by
    # its blind band on this flat optimal loop; the bracket it must land in is computed, not measured
    _assert_pycontrol_bisection_agrees(CL, norm)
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
