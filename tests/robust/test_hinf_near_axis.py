"""hinfsyn on textbook designs whose weights approximate integrators by poles next to the axis
(issue 11 section 4), its 0.2 % optimality on a problem with a closed-form optimum, and what it
still refuses.

Every expected value comes from mathematics independent of ``replication.robust.hinf``:

- the generalised plants are built by python-control's ``interconnect`` from the transfer
  functions, and each closed loop by python-control's ``StateSpace.lft`` from that plant and the
  returned K (never the package's ``lft_lower`` or its shifted plant);
- closed-loop stability is read from numpy's eigenvalues of that closed loop, its norm from a numpy
  frequency sweep down to 1e-12 rad/s (refined by a bounded scalar search), checked once against
  exact rational arithmetic on these loops (agreement to 1e-7), and from AB13DD on it (which, on loops
  holding each near-axis weight pole twice, is off by up to 2e-5 in either direction);
- the optimum of the model-matching problem is the Nevanlinna-Pick value |W_p(z0)| (see
  :func:`test_gamma_within_0p2_percent_of_closed_form_optimum`);
- the optima of different weights are compared through a pointwise ordering of the weights
  (a larger weight at every frequency cannot have a smaller optimum) and transposition
  (||F_L(P, K)|| = ||F_L(P^T, K^T)||, so P and P^T have the same optimum).
"""

import control
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from replication.robust import HinfError, HinfResult, hinfnorm, hinfsyn

#: Skogestad & Postlethwaite's plant of Example 2.11 / Sec. 3.x: G = 200 / ((10 s + 1)(0.05 s + 1)^2).
G_SP = control.tf([200.0], np.polymul([10.0, 1.0], np.polymul([0.05, 1.0], [0.05, 1.0])))
M, WB = 1.5, 10.0


def w_p(pole):
    """The textbook performance weight W_p = (s/M + w_B)/(s + w_B A), written with its pole -pole = -w_B A."""
    return control.tf([1.0 / M, WB], [1.0, pole])


def mixed_sensitivity(G, Wp, Wu=None, Wt=None):
    """Generalised plant of the S / KS / T design: inputs [w, u], outputs [W_p e, W_u u, W_t G u, e]
    with e = w - G u (python-control's interconnect)."""
    def block(sys, inp, out):
        s = control.ss(sys)
        return control.ss(s.A, s.B, s.C, s.D, inputs=[inp], outputs=[out])
    parts = [block(G, "u", "yg"), control.summing_junction(["w", "-yg"], "e"), block(Wp, "e", "z1")]
    outs = ["z1"]
    if Wu is not None:
        parts.append(block(Wu, "u", "z2"))
        outs.append("z2")
    if Wt is not None:
        parts.append(block(Wt, "yg", "z3"))
        outs.append("z3")
    P = control.interconnect(parts, inputs=["w", "u"], outputs=outs + ["e"])
    return control.ss(P.A, P.B, P.C, P.D)


def s_ks(pole):
    """S/KS design: W_p with its pole at -pole, W_u = 1."""
    return mixed_sensitivity(G_SP, w_p(pole), Wu=control.tf([1.0], [1.0]))


def s_t(pole):
    """S/T design: W_p with its pole at -pole, a small W_u and W_t = (s + 10)/(0.01 s + 100)."""
    return mixed_sensitivity(G_SP, w_p(pole), Wu=control.tf([0.1], [1.0]), Wt=control.tf([1.0, 10.0], [0.01, 100.0]))


def transpose(P):
    return control.ss(P.A.T, P.C.T, P.B.T, P.D.T)


def closed_loop(P, K, nmeas=1, ncon=1):
    """F_L(P, K) by python-control's own StateSpace.lft."""
    return control.ss(P).lft(control.ss(K), nu=ncon, ny=nmeas)


def sigma_max(sys, w):
    """Largest singular value of C (jwI - A)^-1 B + D at each w, by numpy alone."""
    A, B, C, D = (np.asarray(X, dtype=float) for X in (sys.A, sys.B, sys.C, sys.D))
    eye = np.eye(A.shape[0])
    return np.array([np.linalg.svd(C @ np.linalg.solve(1j * wk * eye - A, B) + D, compute_uv=False)[0]
                     for wk in np.atleast_1d(w)])


def swept_peak(sys, w_lo=1e-12, w_hi=1e5, n=3000):
    """Peak gain of a dense sweep (w = 0 and a log grid from w_lo to w_hi: the near-axis poles sit at
    1e-8), refined by a bounded 1-D search between the neighbours of the best grid point."""
    w = np.concatenate([[0.0], np.logspace(np.log10(w_lo), np.log10(w_hi), n)])
    s = sigma_max(sys, w)
    k = int(np.argmax(s))
    lo, hi = w[max(k - 1, 0)], w[min(k + 1, n)]
    res = minimize_scalar(lambda x: -sigma_max(sys, x)[0], bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-10 * max(w[k], 1e-12)})
    return max(s[k], -res.fun)


def check_on_original(P, r):
    """r's controller on the plant as given: stable by numpy's eigenvalues of python-control's closed
    loop, and r.gamma that loop's norm (AB13DD on its balanced realization, and a refined sweep)."""
    CL = closed_loop(P, r.K)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    assert r.gamma == pytest.approx(swept_peak(CL), rel=1e-6)
    if not r.shifted:
        assert r.gamma == pytest.approx(hinfnorm(CL)[0], rel=1e-8)
    # With a shifted mode the loop keeps a pole 1e-8 or 1e-6 from the axis, and AB13DD's gain at omega = 0
    # is evaluated with a nearly singular A: under OpenBLAS's Prescott kernel it reported 0.93256 where the
    # direct solve at omega = 0 gives 0.93062 (S/T, 1e-8), so it is no reference there; the refined sweep
    # above (numpy solves, omega = 0 included) is the independent one.
    assert r.gamma <= r.gamma_design * (1 + 1e-6) and r.gamma_design <= 1.002 * r.gamma_lower
    return CL


@pytest.fixture(scope="module")
def reference():
    """The same S/KS and S/T designs with the weight pole at -1e-4 and -1e-3, no shift needed."""
    return {(kind, pole): hinfsyn(mk(pole), 1, 1) for kind, mk in (("S/KS", s_ks), ("S/T", s_t))
            for pole in (1e-4, 1e-3)}


@pytest.mark.parametrize("kind, make", [("S/KS", s_ks), ("S/T", s_t)])
@pytest.mark.parametrize("pole", [1e-8, 1e-6])
def test_near_integrator_weight_designs(kind, make, pole, reference):
    P = make(pole)
    r = hinfsyn(P, 1, 1)
    # the weight's near-axis pole (y cannot see it) was shifted for the design, and only it
    assert len(r.shifted) == 1 and r.shifted[0] == pytest.approx(-pole, rel=1e-6, abs=1e-12)
    check_on_original(P, r)
    # |W_p| with the pole at -1e-8 or -1e-6 is at least |W_p| with it at -1e-4 at every frequency
    # (|W_p(jw)|^2 = (w^2/M^2 + w_B^2)/(w^2 + pole^2)), so the optimum cannot be lower; the optimum is
    # continuous in the pole, and |W_p| differs only below about 1e-3 rad/s, where the loop gain is
    # high: within 0.3 % (the 0.2 % of each design plus 0.1 % for the pole).
    r4, r3 = reference[(kind, 1e-4)], reference[(kind, 1e-3)]
    assert r.gamma >= r4.gamma_lower
    assert r.gamma <= 1.003 * r4.gamma_lower
    assert r.gamma <= 1.003 * r3.gamma_lower * (1 + 1e-3)
    assert r4.shifted == () and r3.shifted == ()


@pytest.mark.parametrize("make", [s_ks, s_t])
def test_near_integrator_weight_dual(make, reference):
    """The transposed plant: the weight mode is now one u cannot move (assumption A3's pencil).
    ||F_L(P, K)|| = ||F_L(P^T, K^T)||, so P and P^T have the same optimum: both designs lie within
    0.2 % above it, hence within 0.2 % of each other."""
    P = make(1e-8)
    Pt = transpose(P)
    r, rt = hinfsyn(P, 1, 1), hinfsyn(Pt, 1, 1)
    assert len(rt.shifted) == 1 and rt.shifted[0] == pytest.approx(-1e-8, rel=1e-6)
    check_on_original(Pt, rt)
    assert rt.gamma == pytest.approx(r.gamma, rel=2e-3)


def test_plain_integrator_weight():
    """W = 1/(s + 1e-8) on e (S/KS): designs, stable and verified on the plant as given; its
    optimum is at least that with the pole at -1e-4 (a pointwise larger weight)."""
    W = control.tf([1.0], [1.0, 1e-8])
    P = mixed_sensitivity(G_SP, W, Wu=control.tf([1.0], [1.0]))
    r = hinfsyn(P, 1, 1)
    assert r.shifted and r.shifted[0] == pytest.approx(-1e-8, rel=1e-6)
    check_on_original(P, r)
    r4 = hinfsyn(mixed_sensitivity(G_SP, control.tf([1.0], [1.0, 1e-4]), Wu=control.tf([1.0], [1.0])), 1, 1)
    assert r4.gamma_lower <= r.gamma <= 1.003 * r4.gamma_lower


# The model-matching problem min over stable Q of ||W_p (1 - G Q)||_inf: z = W_p (w - G u), y = w
# (so P22 = 0 and u = Q y: a controller stabilises exactly when it is stable), with G = (1 - s)/(s + 2)
# (biproper, one RHP zero z0 = 1) and W_p = (s/M1 + w_B1)/(s + a) (stable, minimum phase, biproper).
# (The feedback form y = w - G u has D22 = -G(inf) and a central controller with I + D_K D22 = 0.)
M1, WB1, Z0 = 2.0, 2.0, 1.0


def model_matching(G, Wp):
    """Inputs [w, u], outputs [W_p (w - G u), w] (python-control's interconnect)."""
    g, wp = control.ss(G), control.ss(Wp)
    parts = [control.ss(g.A, g.B, g.C, g.D, inputs=["u"], outputs=["yg"]),
             control.summing_junction(["w", "-yg"], "e"),
             control.ss(wp.A, wp.B, wp.C, wp.D, inputs=["e"], outputs=["z"]),
             control.ss([], [], [], [[1.0]], inputs=["w"], outputs=["y"])]
    P = control.interconnect(parts, inputs=["w", "u"], outputs=["z", "y"])
    return control.ss(P.A, P.B, P.C, P.D)


@pytest.mark.parametrize("a", [0.5, 1e-3])
def test_gamma_within_0p2_percent_of_closed_form_optimum(a):
    """gamma_opt = |W_p(z0)| = (z0/M1 + w_B1)/(z0 + a).

    For every stable Q, S = 1 - G Q has S(z0) = 1 since G(z0) = 0; W_p S is stable, so by the maximum
    modulus principle ||W_p S||_inf >= |W_p(z0) S(z0)| = |W_p(z0)|. The bound is attained:
    Q = (W_p - c)/(W_p G) with c = W_p(z0) gives W_p S = c, and Q is stable (the zero of G at z0 is
    cancelled by that of W_p - c; the other poles are the zeros of W_p, at -M1 w_B1) and proper (G
    and W_p biproper).

    (Not with a near-axis pole: here the optimal closed loop cancels the weight's pole by a zero of
    S = 1 - G Q, not by a pole of the controller, so the design on the shifted plant does not carry
    over, and hinfsyn raises rather than report an unverified gamma; see
    :func:`test_near_axis_model_matching_raises_rather_than_report_unverified`.)
    """
    G = control.tf([-1.0, 1.0], [1.0, 2.0])
    Wp = control.tf([1.0 / M1, WB1], [1.0, a])
    P = model_matching(G, Wp)
    gamma_opt = (Z0 / M1 + WB1) / (Z0 + a)
    r = hinfsyn(P, 1, 1)
    assert r.shifted == ()
    check_on_original(P, r)
    assert gamma_opt * (1 - 1e-9) <= r.gamma <= 1.002 * gamma_opt
    assert r.gamma_design <= 1.002 * gamma_opt
    # the bracket holds the optimum (its infeasible end is a numerical verdict: allow rounding)
    assert r.gamma_lower <= gamma_opt * (1 + 1e-6)


def test_near_axis_model_matching_raises_rather_than_report_unverified():
    """The same problem with a = 1e-8: every controller found verifies far above gamma_opt on the plant
    as given, so hinfsyn raises (naming the shifted mode) instead of reporting a gamma it cannot
    verify within 0.2 % of the optimum."""
    P = model_matching(control.tf([-1.0, 1.0], [1.0, 2.0]), control.tf([1.0 / M1, WB1], [1.0, 1e-8]))
    with pytest.raises(RuntimeError, match=r"expected one to verify at most 0.2 % above .*modes -1e-08\+0j "
                                           r"were shifted"):
        hinfsyn(P, 1, 1)


def test_exact_axis_plant_zero_is_refused():
    """G = (s^2 + 1)/((s + 1)(s + 2)) puts invariant zeros at +-j in (A, B2, C1, D12): a plant zero,
    not a weight mode, so no shift may hide it."""
    G = control.tf([1.0, 0.0, 1.0], [1.0, 3.0, 2.0])
    P = mixed_sensitivity(G, w_p(1e-2))
    with pytest.raises(HinfError, match=r"A3: \(A, B2, C1, D12\) fails: expected no invariant zero on the "
                                        r"imaginary axis, found .*1j"):
        hinfsyn(P, 1, 1)


def test_non_stabilizable_and_marginal_weight_modes_are_refused():
    # an unstable weight pole y cannot see: not detectable, and u cannot move it in P^T
    P = s_ks(-0.1)                                     # W_p = (s/M + w_B)/(s - 0.1)
    with pytest.raises(HinfError, match=r"not detectable .*mode 0\.1\+0j \(unstable: Re = 0\.1\).*expected"):
        hinfsyn(P, 1, 1)
    with pytest.raises(HinfError, match=r"not stabilizable .*mode 0\.1\+0j \(unstable: Re = 0\.1\).*expected"):
        hinfsyn(transpose(P), 1, 1)
    # a weight pole on the axis to rounding (|Re| <= assumption_tol = 1e-9): marginal, not a shift
    P = s_ks(1e-12)
    with pytest.raises(HinfError, match=r"not detectable .*mode -1e-12\+0j \(on the imaginary axis"):
        hinfsyn(P, 1, 1)


def test_options_are_validated_and_result_is_frozen():
    P = s_ks(1e-3)
    with pytest.raises(ValueError, match=r"\(1 \+ rtol\)\(1 \+ margin\) <= 1.002"):
        hinfsyn(P, 1, 1, rtol=1e-3, margin=5e-3)
    with pytest.raises(ValueError, match="axis_tol"):
        hinfsyn(P, 1, 1, axis_tol=1e-10)
    r = hinfsyn(P, 1, 1)
    assert isinstance(r, HinfResult) and r.shifted == ()
    with pytest.raises(AttributeError):
        r.shifted = (1.0,)


def test_fixed_gamma_design_with_a_shift_verifies_on_the_original_plant(reference):
    """A fixed gamma 1 % above the S/KS optimum: designed on the shifted plant, its norm on the plant
    as given is at most that gamma."""
    gamma = 1.01 * reference[("S/KS", 1e-4)].gamma
    P = s_ks(1e-8)
    r = hinfsyn(P, 1, 1, gamma=gamma)
    assert r.shifted and r.gamma_design == gamma
    CL = closed_loop(P, r.K)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    assert r.gamma == pytest.approx(swept_peak(CL), rel=1e-6) and r.gamma <= gamma * (1 + 1e-6)
    assert r.gamma == pytest.approx(hinfnorm(CL)[0], rel=1e-4)
