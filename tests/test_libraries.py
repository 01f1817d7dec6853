"""Where python-control does the same as this package, the results agree (and the package uses it)."""

import control
import numpy as np
import pytest
import scipy.linalg as la

from replication.analysis.controllers import eq44
from replication.analysis.interconnection import diagonal_weight, generalized_plant
from replication.analysis.rootlocus import root_locus
from replication.claims.registry import entry
from replication.model.plant import PlantParameters, plant_ss
from replication.model.weights import multiplicative_weight, performance_weight_coefficients
from replication.robust import reduce
from replication.robust.lti import freqresp, lft_lower, ssdata

from .independent_norm import swept_peak

G = plant_ss(PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1], zeta=0.02))
WM = multiplicative_weight(**entry("eq38.W_m").parameters)
_p = entry("eq39.W_p").parameters
WP = performance_weight_coefficients(_p["num_s"], _p["num_0"], _p["den_0"])
K44 = control.ss(eq44(entry("eq44.K_hat").parameters))
W = np.array([0.03, 0.7, 9.0, 60.0, 400.0])


def _interconnected(G, Wm, Wp):
    """Figs. 3-4 by control.interconnect from named signals."""
    n = G.ninputs
    sig = lambda name: [f"{name}[{i}]" for i in range(n)]
    blocks = [control.ss(*ssdata(G), inputs=sig("ug"), outputs=sig("yg"), name="G"),
              control.ss(*ssdata(diagonal_weight(Wm, n)), inputs=sig("u"), outputs=sig("zD"), name="W_m"),
              control.ss(*ssdata(diagonal_weight(Wp, n)), inputs=sig("e"), outputs=sig("zp"), name="W_p"),
              control.summing_junction(inputs=["u", "wD"], output="ug", dimension=n, name="plant_input"),
              control.summing_junction(inputs=["w", "-yg"], output="e", dimension=n, name="error")]
    return control.interconnect(blocks, inputs=sig("wD") + sig("w") + sig("u"),
                                outputs=sig("zD") + sig("zp") + sig("e"))


@pytest.mark.parametrize("Wm", [WM, control.tf([0.7, 3.1, 0.9], [1, 2.3, 0.4])], ids=["eq38", "order2"])
def test_generalized_plant_equals_control_interconnect(Wm):
    """The written-out Figs. 3-4 equal python-control's interconnect of the same diagram (to rounding)."""
    P = generalized_plant(G, Wm, WP)
    for got, want in zip(ssdata(P), ssdata(_interconnected(G, Wm, WP))):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)


def test_lft_of_the_generalized_plant_has_the_documented_signs():
    """F_L(P, K) with u = K y is [[-W_m T_1, W_m K S], [-W_p S G, W_p S]] (module docstring)."""
    N = freqresp(lft_lower(generalized_plant(G, WM, WP), K44, 2, 2), W)
    Gf, Kf = freqresp(G, W), freqresp(K44, W)
    wm, wp = freqresp(WM, W)[0, 0], freqresp(WP, W)[0, 0]
    I = np.eye(2)
    for k in range(W.size):
        g, kk = Gf[..., k], Kf[..., k]
        S = np.linalg.inv(I + g @ kk)
        T1 = kk @ g @ np.linalg.inv(I + kk @ g)
        want = np.block([[-wm[k] * T1, wm[k] * kk @ S], [-wp[k] * S @ g, wp[k] * S]])
        np.testing.assert_allclose(N[..., k], want, rtol=1e-8, atol=1e-12)


def test_root_locus_poles_are_the_roots_of_den_plus_k_num_in_branches():
    num, den = [1.0, 0.5], [1.0, 3.0, 2.0, 0.1]
    rl = root_locus(num, den)
    for k, row in zip(rl.gains, rl.poles):
        want = np.sort_complex(np.roots(np.polyadd(den, k * np.array(num))))
        np.testing.assert_allclose(np.sort_complex(row), want, rtol=1e-9, atol=1e-12)
    assert np.isclose(rl.max_real_unit_gain, np.roots(np.polyadd(den, num)).real.max())
    # branches: between successive gains (a factor 1.05 apart) each branch moves little
    step = np.abs(np.diff(rl.poles, axis=0))
    assert np.all(step <= 0.1 * np.maximum(1.0, np.abs(rl.poles[1:])))


def _psd_power(M, power):
    e, V = np.linalg.eigh((M + M.T) / 2)
    return (V * np.clip(e, 0, None) ** power) @ V.T if power > 0 else (V * e ** power) @ V.T


def _hsv_interval(sys):
    """Hankel singular values from the Gramians solved by scipy (Bartels-Stewart, not SLICOT), and a
    relative error bound for each, from the computation's residuals.

    A computed Gramian W is exact for the right-hand side moved by its residual R = A W + W A' + B B'
    (evaluated in long double, with that rounding added), and -||R|| I <= R <= ||R|| I, the Lyapunov
    operator's inverse being monotone: W_true lies between W -+ ||R|| X1, X1 solving A X1 + X1 A' + I = 0,
    hence between (1 -+ eta) W, eta = ||R|| lambda_max(W^-1/2 X1 W^-1/2). The squared HSVs, the
    eigenvalues of Wo^1/2 Wc Wo^1/2, scale by at most (1 +- eta_c)(1 +- eta_o); they are computed as the
    singular values of Wo^1/2 Wc^1/2 (an absolute error of a few EPS sigma_1 each).
    Returns (hsv, rel): every true HSV within hsv (1 +- rel).
    """
    A, B, C, _ = (np.asarray(M, dtype=float) for M in ssdata(sys))
    n = A.shape[0]
    eps, eps_l = np.finfo(float).eps, np.finfo(np.longdouble).eps
    eta, halves = [], []
    for M, Q in ((A, B @ B.T), (A.T, C.T @ C)):
        X = la.solve_continuous_lyapunov(M, -Q)
        X = (X + X.T) / 2
        Ml, Xl = M.astype(np.longdouble), X.astype(np.longdouble)
        R = np.asarray(Ml @ Xl + Xl @ Ml.T + Q.astype(np.longdouble), dtype=float)
        r = np.linalg.norm(R, 2) + 4 * n * eps_l * (2 * np.linalg.norm(M, 2) * np.linalg.norm(X, 2)
                                                    + np.linalg.norm(Q, 2))
        X1 = la.solve_continuous_lyapunov(M, -np.eye(n))
        Xi = _psd_power(X, -0.5)
        eta.append(2 * r * np.linalg.eigvalsh(Xi @ X1 @ Xi).max())         # twice: X1, X^-1/2 computed too
        halves.append(_psd_power(X, 0.5))
    hsv = np.linalg.svd(halves[1] @ halves[0], compute_uv=False)
    rel = (1 + eta[0]) * (1 + eta[1]) - 1 + 10 * n * eps * hsv[0] / hsv
    return hsv, rel


@pytest.mark.parametrize("order", [2, 3, 5])
def test_reduce_is_balanced_truncation_by_its_defining_properties(order):
    """reduce (SLICOT AB09AD) against balanced truncation's theory, computed without SLICOT (control.balred
    and control.hsvd call AB09AD and SB03MD, so agreeing with them would be the same routines twice):
    Hankel singular values from scipy's Gramians with a certified error; the truncated system's own HSVs
    are the first ``order`` of them (it is balanced); and on the frequency response the error is at most
    2 sum(tail) (Enns, Glover), at least sigma_{order+1} (the Hankel norm bound for any order-``order``
    system), and exactly 2 sigma_n when one state is removed."""
    sys = control.ss(K44.A - 0.2 * np.eye(K44.nstates), K44.B, K44.C, K44.D)     # shifted: stable
    r = reduce(sys, order)
    hsv, rel = _hsv_interval(sys)
    assert np.all(rel < 1e-3)                                   # the bounds say something
    # AB09AD's HSVs within our certified error and as much again (its own error, of a square-root
    # method on the same Lyapunov equations, being of the same order as ours)
    np.testing.assert_array_less(np.abs(r.hsv / hsv - 1), 2 * rel)
    hsv_r, rel_r = _hsv_interval(r.sys)
    np.testing.assert_array_less(np.abs(hsv_r / hsv[:order] - 1), rel[:order] + rel_r)
    tail = 2 * np.sum(hsv[order:])
    tail_rel = np.max(rel[order:])
    assert abs(r.error_bound / tail - 1) <= 2 * tail_rel
    # the error's peak: a swept value of sigma-bar(G - G_r) is at most the supremum, so at most the bound
    err = swept_peak(sys - r.sys)[0]
    assert err <= tail * (1 + tail_rel)
    assert err >= hsv[order] * (1 - rel[order])
    if sys.nstates - order == 1:
        # the bound 2 sigma_n is attained; the sweep refines the peak to 1e-9
        assert err >= tail * (1 - tail_rel - 1e-9)


@pytest.mark.parametrize("n12", ["eq28", "standard"])
def test_n_of_eq28_built_twice_agrees(n12):
    """N of Eq. 28 as a state space (n_system: the LFT of generalized_plant, first inputs negated)
    equals n_matrix's frequency data entry by entry, and the LFT itself differs from it only by
    diag(-I, I) on the inputs, which leaves mu unchanged (checked on mu too)."""
    from replication.analysis.frequency import closed_loop_frequency_data, n_matrix, n_system
    from replication.robust import mussv
    Wu = 0.7
    d = closed_loop_frequency_data(G, K44, WM, WP, Wu, W)
    want = n_matrix(d, n12)
    got = freqresp(n_system(G, K44, WM, WP, Wu, n12), W)
    np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-10 * np.abs(want).max())
    if n12 == "standard":
        lft = freqresp(lft_lower(generalized_plant(G, WM, WP), K44, 2, 2), W)
        flip = np.diag([-1.0, -1.0, 1.0, 1.0])
        np.testing.assert_allclose(np.einsum("ijf,jk->ikf", lft, flip), want, rtol=1e-8,
                                   atol=1e-10 * np.abs(want).max())
        blk = [[2, 2], [2, 2]]
        np.testing.assert_allclose(mussv(lft, blk, lower=False).upper, mussv(want, blk, lower=False).upper,
                                   rtol=1e-6)
