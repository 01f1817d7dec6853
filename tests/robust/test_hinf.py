"""hinfsyn, hinfnorm and the LFT helpers against published cases and independent checks."""

import control
import numpy as np
import pytest

from replication.robust import (HinfError, freqresp, hinfnorm, hinfsyn, lft_lower, lft_upper)

from .conftest import case, rp_plant, ss_from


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
    got = np.linalg.eigvals(r.CL.A)
    for p in expected:
        assert np.min(np.abs(got - p)) <= d["tolerance"]["poles_rel"] * abs(p) * 10
    assert r.gamma <= 15 and r.gamma == pytest.approx(hinfnorm(lft_lower(P, r.K))[0], rel=1e-9)


def test_sb10fd_example_optimal_gamma():
    d = case("hinf_slicot_sb10fd_example")
    P = ss_from(d["inputs"])
    r = hinfsyn(P, 2, 2)
    # the optimum lies in (gamma_lower, gamma_design]; design at most 1 % above it
    assert r.gamma_lower < r.gamma <= r.gamma_design <= 1.01 * r.gamma_lower
    assert 10.0 < r.gamma < 10.4                         # case notes: optimum about 10.18
    assert np.max(np.linalg.eigvals(r.CL.A).real) < 0
    # independent norm: a dense frequency sweep of the closed loop never exceeds gamma
    w = np.logspace(-2, 3, 3000)
    sweep = np.linalg.svd(np.moveaxis(freqresp(r.CL, w), -1, 0), compute_uv=False)[:, 0].max()
    assert sweep <= r.gamma * (1 + 1e-9) and sweep >= 0.98 * r.gamma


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
    assert r.gamma == pytest.approx(hinfnorm(lft_lower(P, r.K, 1, 1))[0], rel=1e-9)
    assert r.gamma <= r.gamma_design <= 1.01 * r.gamma_lower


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
