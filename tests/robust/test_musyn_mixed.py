"""musyn(mixed=True), D,G-K iteration, against independent mathematics.

* The K-step's J-spectral factor: Psi~ J Psi = Pi = [[I, -H], [-H~, -I]] on the axis (H = f(s) - f(-s)
  on the real channels, evaluated from f's closed form), Psi and Psi^-1 stable; and the scattering form:
  sigma-bar(S * N) = 1 at exactly the scale t of N where the D,G condition
  lambda_max([tN; I]^H Pi [tN; I]) = 0, and where sigma-bar((tN - H)(I + H^H H)^-1/2) = 1 (three
  formulas, each bisected on its own).
* The K-step plant is the scaled condition: F_L(S * P_hat, K)(j omega) equals S(j omega) * Nh(j omega)
  with Nh built from python-control's closed loop and the rational D-scales' own responses.
* A SISO loop with a real input-gain uncertainty of +-80 % and a performance block: the exact robust
  performance of a controller, by brute force over the real gain with python-control closed loops and
  numpy frequency sweeps: beta_lo = max over x of min(||T_x||, 1 / |x|) is a lower bound of the exact
  level (robust performance fails for every beta below it). The mixed design's peak mixed mu is
  certified by its returned scalings, above that lower bound, below the complex-cover design's exact
  level (its own beta_lo), and robstab on the uncertain closed loop (ureal gain) certifies the
  stability margin mu implies.
"""

import control
import numpy as np
import pytest
import slycot
from scipy.optimize import minimize_scalar

from replication.robust import feedback, freqresp, lft_lower, musyn, mussv, robstab, ureal
from replication.robust.dgk import (GFit, dg_plant, fit_g, j_spectral_factor, multiplier_q, optimal_g,
                                    scattering, split_structure, Scalings)
from replication.robust.structure import BlockStructure

from .conftest import seeded_rss


def _resp(A, B, C, D, w):
    n = A.shape[0]
    return np.stack([D + C @ np.linalg.solve(1j * wk * np.eye(n) - A, B) for wk in w], axis=-1)


def _f_closed_form(f, s):
    """f(s) = sum_k c_k / (s + p_k) evaluated directly."""
    return np.sum(f.residues / (s + f.poles))


def _bisect(pred, lo=1e-3, hi=1e3, iters=80):
    """Smallest t in [lo, hi] with pred(t) True (pred monotone), geometric bisection."""
    assert not pred(lo) and pred(hi)
    for _ in range(iters):
        mid = np.sqrt(lo * hi)
        lo, hi = (lo, mid) if pred(mid) else (mid, hi)
    return hi


NZ, NW = 3, 2
REAL = [(0, 0), (2, 1)]
FITS = [GFit(np.array([0.5, 3.0]), np.array([1.0, -4.0]), 0.0), GFit(np.array([1.0]), np.array([2.0]), 0.0)]


def _pi(w):
    H = np.zeros((NZ, NW), dtype=complex)
    for f, (r, c) in zip(FITS, REAL):
        H[r, c] = _f_closed_form(f, 1j * w) - _f_closed_form(f, -1j * w)
    return H, np.block([[np.eye(NZ), -H], [-H.conj().T, -np.eye(NW)]])


def test_j_spectral_factor_and_scattering_identity():
    A, B, C = multiplier_q(FITS, REAL, NZ, NW)
    Ap, Bp, Cp = j_spectral_factor(A, B, C, NZ, NW)
    J = np.diag(np.r_[np.ones(NZ), -np.ones(NW)])
    w = np.r_[0.0, np.logspace(-3, 3, 61)]
    Psi = _resp(Ap, Bp, Cp, np.eye(NZ + NW), w)
    for k, wk in enumerate(w):
        H, Pi = _pi(wk)
        # H = f(s) - f(-s) is purely imaginary on the axis: H(j w) = 2 j Im f(j w)
        assert np.allclose(H.real, 0, atol=1e-14)
        assert np.allclose(Psi[..., k].conj().T @ J @ Psi[..., k], Pi, rtol=0, atol=1e-10 * np.abs(Pi).max())
    assert np.all(np.linalg.eigvals(Ap).real < 0)                       # Psi stable
    assert np.all(np.linalg.eigvals(Ap - Bp @ Cp).real < 0)             # Psi^-1 stable (D = I)
    AS, BS, CS, DS = scattering(Ap, Bp, Cp, NZ, NW)
    assert np.all(np.linalg.eigvals(AS).real < 0)
    rng = np.random.default_rng(1)
    for wk in (0.0, 0.2, 1.0, 4.0):
        H, Pi = _pi(wk)
        Sw = _resp(AS, BS, CS, DS, [wk])[..., 0]
        S11, S12, S21, S22 = Sw[:NZ, :NZ], Sw[:NZ, NZ:], Sw[NZ:, :NZ], Sw[NZ:, NZ:]
        ev, V = np.linalg.eigh(np.eye(NW) + H.conj().T @ H)
        Wi = V @ np.diag(ev ** -0.5) @ V.conj().T
        for _ in range(3):
            N = rng.standard_normal((NZ, NW)) + 1j * rng.standard_normal((NZ, NW))

            def scat(t, N=N):
                T = S11 @ (t * N) @ np.linalg.solve(np.eye(NW) - S21 @ (t * N), S22) + S12
                return np.linalg.svd(T, compute_uv=False)[0] >= 1

            def quad(t, N=N):
                G = np.vstack([t * N, np.eye(NW)])
                return np.linalg.eigvalsh(G.conj().T @ Pi @ G)[-1] >= 0

            def square(t, N=N):
                return np.linalg.svd((t * N - H) @ Wi, compute_uv=False)[0] >= 1

            # sigma-bar(S * N) >= 1 is not monotone in t beyond the first crossing in general, but the
            # three conditions are the same set: compare their first crossings and a scan
            ts = np.logspace(-2, 2, 200)
            flags = np.array([[f(t) for t in ts] for f in (scat, quad, square)])
            assert (flags == flags[1]).all()
            t_quad = _bisect(quad, 1e-2, ts[np.argmax(flags[1])])
            t_scat = _bisect(scat, 1e-2, ts[np.argmax(flags[1])])
            t_sq = _bisect(square, 1e-2, ts[np.argmax(flags[1])])
            assert t_scat == pytest.approx(t_quad, rel=1e-9) and t_sq == pytest.approx(t_quad, rel=1e-9)


def test_fit_g_recovers_a_known_imaginary_part():
    """Im f(j w) of a known f with two separated poles: the fit of that order reproduces it (its
    poles on a log-spaced grid need not be f's, so only the values are compared)."""
    true = GFit(np.array([0.3, 5.0]), np.array([2.0, -7.0]), 0.0)
    w = np.logspace(-3, 3, 200)
    target = np.array([_f_closed_form(true, 1j * wk).imag for wk in w])
    fit = fit_g(w, target, 4)
    assert fit.rms_error < 1e-4                     # measured 7.5e-6 (helper-11); without the pole refinement 0.166
    assert np.all(fit.poles > 0)
    got = fit.imag(w)
    assert np.max(np.abs(got - target)) < 1e-3 * np.max(np.abs(target))
    # a grid point at omega = 0 (where H = f(s) - f(-s) is 0 for every f) changes nothing
    at0 = fit_g(np.concatenate([[0.0], w]), np.concatenate([[0.0], target]), 4)
    assert np.allclose(at0.poles, fit.poles) and np.allclose(at0.residues, fit.residues)
    with pytest.raises(ValueError, match="at least one frequency > 0"):
        fit_g(np.zeros(3), np.ones(3), 2)


def test_optimal_g_scalar_closed_form():
    """For a scalar Nh = m, phi(g)^2 = |m - j g|^2 / (1 + g^2); with m = x + j y the minimiser solves
    d/dg = 0: y g^2 + (1 - |m|^2) g - y = 0 (the root of smaller phi)."""
    ms = np.array([0.5 + 2j, -0.3 + 0.8j, 2.0 - 1.5j, 0.2 + 0.0j])
    g, phi = optimal_g(ms[None, None, :], [(0, 0)], reg=0.0)
    for m, gk, pk in zip(ms, g[0], phi):
        y, a = m.imag, abs(m) ** 2
        roots = np.roots([y, 1 - a, -y]) if y != 0 else np.array([0.0])
        vals = [np.sqrt(abs(m - 1j * r) ** 2 / (1 + r ** 2)) for r in roots.real]
        assert pk == pytest.approx(min(vals), rel=1e-6)
        assert gk == pytest.approx(roots.real[int(np.argmin(vals))], rel=1e-4, abs=1e-6)


def test_kstep_plant_is_the_scaled_condition():
    """F_L(S * P_hat, K) on the axis equals S * Nh with Nh = D_L F_L(P, K) D_R^-1 / beta built from
    python-control's lft and the rational D's own frequency responses (not dg_plant's realisation)."""
    blk = [[-1, 0], [1, 2]]
    P = rp_plant_real()
    K = control.ss(control.tf([2.0, 1.0], [1.0, 0.5]))
    split = BlockStructure.from_blk(blk)
    d0 = control.tf([1.0, 2.0], [1.0, 0.5])
    one = control.tf([1.0], [1.0])
    f = GFit(np.array([0.4, 2.0]), np.array([0.3, -0.5]), 0.0)
    beta = 1.3
    sc = Scalings((d0, one), (f, None), beta)
    Pk = dg_plant(P, sc, split, 1, 1)
    CLk = lft_lower(Pk, control.ss(K), 1, 1)
    CL = control.ss(P).lft(control.ss(K), nu=1, ny=1)     # python-control's lft, u = K y
    nz, nw = 3, 2
    A, B, C = multiplier_q([f], [(0, 0)], nz, nw)
    S = scattering(*j_spectral_factor(A, B, C, nz, nw), nz, nw)
    for wk in (0.05, 0.5, 2.0, 20.0):
        s = 1j * wk
        N = np.asarray(CL(s)).reshape(nz, nw)
        dl = np.array([d0(s), 1, 1]).astype(complex)
        dr = np.array([d0(s), 1]).astype(complex)
        Nh = (dl[:, None] * N / dr[None, :]) / beta
        Sw = _resp(*S, [wk])[..., 0]
        S11, S12, S21, S22 = Sw[:nz, :nz], Sw[:nz, nz:], Sw[nz:, :nz], Sw[nz:, nz:]
        T = S11 @ Nh @ np.linalg.solve(np.eye(nw) - S21 @ Nh, S22) + S12
        assert np.allclose(freqresp(CLk, [wk])[..., 0], T, rtol=1e-8, atol=1e-10)


# ------------------------------------------------------------------------------------------------
# the real-gain problem

R_GAIN = 0.8
G0 = control.tf([4.0], [1.0, 3.0, 2.0])
WP = control.tf([0.5, 1.0], [1.0, 1e-3])
WU = control.tf([0.1], [1.0])
BLK = [[-1, 0], [1, 2]]
OMEGA = np.logspace(-3, 3, 120)


def rp_plant_real(r=R_GAIN):
    """Inputs [w_delta, d, u], outputs [z_delta, z_p, z_u, y]: u_g = u + w_delta, z_delta = r u (so
    u_g = (1 + r delta) u: the input gain k in [1 - r, 1 + r]), y_p = G0 u_g + d, z_p = W_P y_p,
    z_u = W_U u, y = -y_p."""
    G, Wp, Wu = control.ss(G0), control.ss(WP), control.ss(WU)
    parts = [control.ss(G.A, G.B, G.C, G.D, inputs=["ug"], outputs=["yg"]),
             control.summing_junction(["u", "wd"], "ug"),
             control.summing_junction(["yg", "d"], "yp"),
             control.ss([], [], [], [[r]], inputs=["u"], outputs=["zd"]),
             control.ss(Wp.A, Wp.B, Wp.C, Wp.D, inputs=["yp"], outputs=["zp"]),
             control.ss(Wu.A, Wu.B, Wu.C, Wu.D, inputs=["u"], outputs=["zu"]),
             control.ss([], [], [], [[-1.0]], inputs=["yp"], outputs=["y"])]
    P = control.interconnect(parts, inputs=["wd", "d", "u"], outputs=["zd", "zp", "zu", "y"])
    return control.ss(P.A, P.B, P.C, P.D)


BRUTE_W = np.r_[0.0, np.logspace(-6, 5, 20000)]


def _tf_resp(sys, w):
    """Frequency response of a SISO system from its transfer-function polynomials (numpy polyval)."""
    t = control.tf(sys)
    num, den = np.squeeze(t.num[0][0]), np.squeeze(t.den[0][0])
    return np.polyval(np.atleast_1d(num), 1j * w) / np.polyval(np.atleast_1d(den), 1j * w)


def _perf_norm(K, x):
    """A lower bound of ||T_x||_inf (numpy sweep incl. omega = 0 and the D limit) of
    T_x = [W_P S; -W_U K S], S = 1 / (1 + k G0 K), k = 1 + r x; inf when the loop is unstable (roots
    of the characteristic polynomial den_G den_K + k num_G num_K). Polynomials of python-control's
    transfer functions and numpy, no code of the package."""
    k = 1 + R_GAIN * x
    Kt = control.tf(K)
    nk, dk = np.atleast_1d(np.squeeze(Kt.num[0][0])), np.atleast_1d(np.squeeze(Kt.den[0][0]))
    ng, dg = np.atleast_1d(np.squeeze(G0.num[0][0])), np.atleast_1d(np.squeeze(G0.den[0][0]))
    char = np.polyadd(np.polymul(dg, dk), k * np.polymul(ng, nk))
    if np.max(np.roots(char).real) >= 0:
        return np.inf
    g, kk, wp, wu = (_tf_resp(s, BRUTE_W) for s in (G0, K, WP, WU))
    S = 1.0 / (1.0 + k * g * kk)
    sig = np.abs(S) * np.sqrt(np.abs(wp) ** 2 + np.abs(wu * kk) ** 2)
    return float(np.max(sig))


def exact_rp_lower(K, n=41):
    """beta_lo = max over x of min(||T_x||, 1 / |x|): for beta < beta_lo some |x| < 1 / beta has
    ||T_x|| > beta (or an unstable loop), so robust performance at level beta fails: a lower bound of
    the exact robust-performance level (the peak of exact mixed mu). Grid over x in [-1.5, 1.5], then a
    bounded search around the best point."""
    def value(x):
        return min(_perf_norm(K, x), 1 / abs(x) if x != 0 else np.inf)
    xs = np.linspace(-1.5, 1.5, n)
    vals = np.array([value(x) for x in xs])
    k = int(np.argmax(vals))
    r = minimize_scalar(lambda x: -value(x), bounds=(xs[max(k - 1, 0)], xs[min(k + 1, n - 1)]), method="bounded",
                        options={"xatol": 1e-6})
    return max(float(vals[k]), float(-r.fun))


def _fixed_gain_plant(k):
    """The performance problem at one input gain k (no uncertainty channel): inputs [d, u], outputs
    [z_p, z_u, y]."""
    G, Wp, Wu = control.ss(k * G0), control.ss(WP), control.ss(WU)
    parts = [control.ss(G.A, G.B, G.C, G.D, inputs=["u"], outputs=["yg"]),
             control.summing_junction(["yg", "d"], "yp"),
             control.ss(Wp.A, Wp.B, Wp.C, Wp.D, inputs=["yp"], outputs=["zp"]),
             control.ss(Wu.A, Wu.B, Wu.C, Wu.D, inputs=["u"], outputs=["zu"]),
             control.ss([], [], [], [[-1.0]], inputs=["yp"], outputs=["y"])]
    P = control.interconnect(parts, inputs=["d", "u"], outputs=["zp", "zu", "y"])
    return control.ss(P.A, P.B, P.C, P.D)


def optimum_lower_bound():
    """A lower bound of min over K of the exact robust-performance level: for every K and x,
    beta(K) >= min(||T_x(K)||, 1 / |x|) >= min(gamma_opt(x), 1 / |x|), gamma_opt(x) the H-infinity
    optimum of the fixed-gain plant (SLICOT SB10AD, not the package's hinfsyn; its gamma lies within
    gtol = 1e-6 above the optimum, hence the factor 1 - 1e-5). gamma_opt rises as the gain k = 1 + r x
    falls, so the best x < 0 is where gamma_opt(x) = 1 / |x|: bisected."""
    def gopt(x):
        P = _fixed_gain_plant(1 + R_GAIN * x)
        return slycot.sb10ad(P.nstates, P.ninputs, P.noutputs, 1, 1, 100.0, P.A, P.B, P.C, P.D, job=1,
                             gtol=1e-6)[0] * (1 - 1e-5)
    lo, hi = -1.0 / R_GAIN * 0.999, -0.5            # gamma_opt(lo) > 1 / |lo| (k near 0), < at hi
    assert gopt(lo) > 1 / abs(lo) and gopt(hi) < 1 / abs(hi)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gopt(mid) > 1 / abs(mid) else (lo, mid)
    return max(min(gopt(x), 1 / abs(x)) for x in (lo, hi))


@pytest.fixture(scope="module")
def designs():
    P = rp_plant_real()
    cover = musyn(P, 1, 1, BLK, OMEGA, mixed=False, max_iter=6, verbose=False)
    mixed = musyn(P, 1, 1, BLK, OMEGA, mixed=True, max_iter=6, verbose=False)
    return P, cover, mixed


@pytest.fixture(scope="module")
def all_complex(designs):
    """The textbook complex cover: DK with the real scalar replaced by a complex one (analysis too)."""
    return musyn(designs[0], 1, 1, [[1, 1], [1, 2]], OMEGA, max_iter=6, verbose=False)


def test_mixed_design_history_and_table(capsys):
    P = rp_plant_real()
    r = musyn(P, 1, 1, BLK, OMEGA, mixed=True, max_iter=2, verbose=True)
    out = capsys.readouterr().out
    assert out.splitlines()[0] == "DG-K ITERATION SUMMARY"
    assert out.count("\n") == len(r.history) + 2
    assert list(r.history.columns) == ["iteration", "gamma", "peak_mu", "peak_omega", "d_order", "g_order",
                                       "k_order", "beta", "seconds"]
    # the first K-step has no scalings yet: the plain H-infinity design, no G
    assert r.history["g_order"].iloc[0] == 0 and r.history["d_order"].iloc[0] == 0


def test_mixed_peak_is_certified_by_its_scalings(designs):
    P, _, r = designs
    CL = lft_lower(P, r.K, 1, 1)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    M = freqresp(CL, r.omega)
    # recompute the certificate M^H D M + j (G M - M^H G) - upper^2 D <= 0 from the returned X, G
    st = BlockStructure.from_blk(BLK)
    Ms = st.pad(np.moveaxis(M, -1, 0))
    for k in range(r.omega.size):
        X, G, up = r.mu.D[..., k], r.mu.G[..., k], r.mu.upper[k]
        D = X.conj().T @ X
        L = Ms[k].conj().T @ D @ Ms[k] + 1j * (G @ Ms[k] - Ms[k].conj().T @ G) - up ** 2 * D
        L = 0.5 * (L + L.conj().T)
        scale = np.linalg.norm(Ms[k], 2) ** 2 * np.linalg.norm(D, 2) + 2 * np.linalg.norm(G, 2) * np.linalg.norm(Ms[k], 2)
        assert np.linalg.eigvalsh(L)[-1] <= 1e-9 * scale
    assert r.peak_mu >= np.max(r.mu.upper) * (1 - 1e-12)
    # a different upper-bound method (general D/G) at the peak frequency agrees
    at = mussv(freqresp(CL, [r.peak_omega])[..., 0] if np.isfinite(r.peak_omega) and r.peak_omega > 0
               else freqresp(CL, [0.0])[..., 0], BLK, method="dg", lower=False).upper
    assert at <= r.peak_mu * (1 + 1e-3)


def test_mixed_beats_the_complex_cover_in_exact_robust_performance(designs):
    P, cover, mixed = designs
    lo_mixed = exact_rp_lower(mixed.K)
    lo_cover = exact_rp_lower(cover.K)
    # the mu upper bound is an upper bound of the exact level (validity)
    assert mixed.peak_mu >= lo_mixed * (1 - 1e-6)
    assert cover.peak_mu >= lo_cover * (1 - 1e-6)
    # the D,G-K design is better by the analysed mixed mu, and by the exact level: its certified
    # upper bound lies below the complex-cover controller's brute-force lower bound
    assert mixed.peak_mu < 0.9 * cover.peak_mu
    assert mixed.peak_mu < lo_cover
    # measured: the bound is tight on this one-real, one-complex structure
    assert mixed.peak_mu <= lo_mixed * 1.02


def test_mixed_beats_the_all_complex_dk_design(designs, all_complex):
    """Against DK with the real gain replaced by a complex one in analysis and K-step (better than
    mixed=False on this loop, which fits complex D-scales to the mixed analysis' scalings): the D,G-K
    design's certified peak is below that controller's exact robust-performance level (its brute-force
    lower bound), which its own complex-mu peak bounds from above."""
    _, _, mixed = designs
    lo = exact_rp_lower(all_complex.K)
    assert all_complex.peak_mu >= lo * (1 - 1e-6)
    assert mixed.peak_mu < 0.95 * lo


def test_mixed_design_is_within_a_bracket_of_the_optimum(designs):
    """optimum_lower_bound <= min_K beta(K) <= beta(K_mixed) <= peak mu (K_mixed): the design's
    distance from the optimum is at most the measured ratio (6 iterations; see the benchmark for
    longer runs); the complex-cover design lies far outside it."""
    _, cover, mixed = designs
    lb = optimum_lower_bound()
    assert lb <= exact_rp_lower(mixed.K) * (1 + 1e-9)
    assert mixed.peak_mu <= 1.2 * lb             # measured 1.10 (6 iterations)
    assert cover.peak_mu >= 1.25 * lb            # measured 1.42


def test_robstab_confirms_the_margin_mu_implies(designs):
    """Robust performance at level beta implies robust stability for |delta| <= 1 / beta: robstab on
    the uncertain closed loop (ureal gain k in [1 - r, 1 + r]) certifies at least that margin."""
    _, _, r = designs
    k = ureal("k", 1.0, plusminus=R_GAIN)
    L = k * control.ss(G0) * control.ss(r.K)
    res = robstab(feedback(L, 1.0))
    assert res.margin[0] >= (1 / r.peak_mu) * (1 - 1e-3)
    # and by substitution at the ends of that margin the loop is stable (python-control)
    for x in (-1 / r.peak_mu, 1 / r.peak_mu):
        assert _perf_norm(r.K, x) < np.inf


def test_bad_inputs():
    P = rp_plant_real()
    with pytest.raises(ValueError, match=r"block 0 is a complex scalar repeated 2 times"):
        musyn(seeded_rss(3, 2, 4, 4), 1, 1, [[2, 0], [1, 1]], OMEGA, mixed=True, verbose=False)
    with pytest.raises(ValueError, match="blk describes N of shape"):
        musyn(P, 1, 1, [[-1, 0], [1, 1]], OMEGA, mixed=True, verbose=False)
    with pytest.raises(ValueError, match="g_order_max"):
        musyn(P, 1, 1, BLK, OMEGA, mixed=True, g_order_max=-1, verbose=False)
    with pytest.raises(ValueError, match="tol_perf"):
        musyn(P, 1, 1, BLK, OMEGA, mixed=True, tol_perf=0, verbose=False)
    from replication.robust.dgk import musyn_mixed          # called directly: the same checks
    for kw, key in ((dict(tol_perf=1.5), "tol_perf"), (dict(patience=0), "patience"),
                    (dict(max_iter=0), "max_iter: expected an integer >= 1")):
        with pytest.raises(ValueError, match=key):
            musyn_mixed(P, 1, 1, BLK, OMEGA, verbose=False, **kw)


def test_split_structure():
    st, split, owner = split_structure([[-2, 0], [1, 1], [2, 3]])
    assert split.tolist() == [[-1, 0], [-1, 0], [1, 0], [2, 3]] and owner == [0, 0, 1, 2]
    assert BlockStructure.from_blk(split).m_shape == st.m_shape


# ------------------------------------------------------------------------------------------------
# a repeated real scalar: one gain k in [1 - r, 1 + r] at the actuator and at the sensor

R_REP = 0.6
OMEGA_REP = np.logspace(-3, 3, 40)


def rp_plant_repeated(r=R_REP):
    """Inputs [w_1, w_2, d, u], outputs [z_1, z_2, z_p, z_u, y]: u_g = u + w_1, z_1 = r u; y_m = y_p + w_2,
    z_2 = r y_p (so u_g = k u and y_m = k y_p with k = 1 + r delta, delta repeated twice)."""
    G, Wp, Wu = control.ss(G0), control.ss(WP), control.ss(WU)
    parts = [control.ss(G.A, G.B, G.C, G.D, inputs=["ug"], outputs=["yg"]),
             control.summing_junction(["u", "w1"], "ug"),
             control.summing_junction(["yg", "d"], "yp"),
             control.summing_junction(["yp", "w2"], "ym"),
             control.ss([], [], [], [[r]], inputs=["u"], outputs=["z1"]),
             control.ss([], [], [], [[r]], inputs=["yp"], outputs=["z2"]),
             control.ss(Wp.A, Wp.B, Wp.C, Wp.D, inputs=["yp"], outputs=["zp"]),
             control.ss(Wu.A, Wu.B, Wu.C, Wu.D, inputs=["u"], outputs=["zu"]),
             control.ss([], [], [], [[-1.0]], inputs=["ym"], outputs=["y"])]
    P = control.interconnect(parts, inputs=["w1", "w2", "d", "u"], outputs=["z1", "z2", "zp", "zu", "y"])
    return control.ss(P.A, P.B, P.C, P.D)


def _perf_norm_repeated(K, x):
    """As :func:`_perf_norm` with the gain k = 1 + R_REP x at both places: S = 1 / (1 + k^2 G0 K),
    T = [W_P S; -k W_U K S]."""
    k = 1 + R_REP * x
    Kt = control.tf(K)
    nk, dk = np.atleast_1d(np.squeeze(Kt.num[0][0])), np.atleast_1d(np.squeeze(Kt.den[0][0]))
    ng, dg = np.atleast_1d(np.squeeze(G0.num[0][0])), np.atleast_1d(np.squeeze(G0.den[0][0]))
    if np.max(np.roots(np.polyadd(np.polymul(dg, dk), k * k * np.polymul(ng, nk))).real) >= 0:
        return np.inf
    g, kk, wp, wu = (_tf_resp(s, BRUTE_W) for s in (G0, K, WP, WU))
    S = 1.0 / (1.0 + k * k * g * kk)
    return float(np.max(np.abs(S) * np.sqrt(np.abs(wp) ** 2 + np.abs(k * wu * kk) ** 2)))


@pytest.mark.slow            # about 11 s alone (the repeated structure's D,G analysis): CI's pytest -m slow
def test_repeated_real_scalar():
    """[-2, 0]: the K-step scales the two repetitions independently (a cover), the analysis keeps the
    repeated structure. The returned peak is an upper bound of the exact robust-performance level
    (brute force over the one real gain), below the first (unscaled H-infinity) iterate's, and robstab
    certifies the stability margin it implies."""
    P = rp_plant_repeated()
    blk = [[-2, 0], [1, 2]]
    r = musyn(P, 1, 1, blk, OMEGA_REP, mixed=True, max_iter=2, verbose=False)
    assert len(r.history) == 2 and r.history["g_order"].iloc[1] > 0
    assert r.peak_mu < r.history["peak_mu"].iloc[0] * (1 - r.tol_perf)
    xs = np.linspace(-1 / R_REP * 0.99, 1 / R_REP * 0.99, 61)
    lo = max(min(_perf_norm_repeated(r.K, x), 1 / abs(x) if x else np.inf) for x in xs)
    assert r.peak_mu >= lo * (1 - 1e-6)
    k = ureal("k", 1.0, plusminus=R_REP)
    L = k * k * control.ss(G0) * control.ss(r.K)
    res = robstab(feedback(L, 1.0))
    assert res.margin[0] >= (1 / r.peak_mu) * (1 - 1e-3)


def test_k0_warm_start_and_failed_kstep_keep_the_best(designs, monkeypatch):
    """K0 is iteration 0 (analysed like any iterate: the same peak as when it was returned); a K-step
    that fails after it (here: the J-spectral factor refused) stops the loop and keeps K0."""
    from replication.robust import dgk
    P, _, mixed = designs
    calls = []

    def refuse(*args, **kwargs):
        calls.append(1)
        raise dgk.DGKError("refused for the test")
    monkeypatch.setattr(dgk, "j_spectral_factor", refuse)
    r = musyn(P, 1, 1, BLK, OMEGA, mixed=True, K0=mixed.K, max_iter=3, verbose=False)
    assert calls == [1]
    assert list(r.history["iteration"]) == [0]
    assert r.history["peak_mu"].iloc[0] == pytest.approx(mixed.peak_mu, rel=1e-9)
    assert r.best_iteration == 0 and np.allclose(r.K.A, mixed.K.A) and r.peak_mu == r.history["peak_mu"].iloc[0]
    assert r.stopped.startswith("iteration 1: K-step failed (refused for the test)")
    assert not r.converged


def test_an_unstable_iterate_from_the_best_scalings_stops_instead_of_repeating(designs, monkeypatch):
    """helper-11's review: an iterate whose closed loop is unstable, made from the best iterate's own
    scalings, would be made again by the next K-step (nothing in it is random). The loop stops there,
    keeps the best iterate, and does not call that converged. The second K-step is replaced by a
    controller of the opposite sign and 100 times the gain, whose loop is unstable (checked by numpy)."""
    from types import SimpleNamespace
    from replication.robust import dgk
    P, _, _ = designs
    real_kstep, calls = dgk._kstep, []

    def kstep(PD, nmeas, ncon, opts):
        out = real_kstep(PD, nmeas, ncon, opts)
        calls.append(out)
        if len(calls) == 2:
            return SimpleNamespace(K=-100.0 * out.K, gamma=out.gamma)
        return out
    monkeypatch.setattr(dgk, "_kstep", kstep)
    r = musyn(P, 1, 1, BLK, OMEGA, mixed=True, max_iter=6, verbose=False)
    bad = -100.0 * calls[1].K
    Acl = lft_lower(P, bad, 1, 1).A
    assert np.max(np.linalg.eigvals(np.asarray(Acl)).real) > 0                # the replacement is unstable
    assert len(calls) == 2 and list(r.history["iteration"]) == [1, 2]
    assert np.isinf(r.history["peak_mu"].iloc[1]) and np.isfinite(r.history["peak_mu"].iloc[0])
    assert r.best_iteration == 1 and r.peak_mu == r.history["peak_mu"].iloc[0]
    assert r.stopped.startswith("iteration 2: F_L(P, K) is unstable") and "best iterate (1)" in r.stopped
    assert not r.converged


def test_without_real_blocks_dgk_is_dk():
    """No real block: G = 0, the K-step plant is the D-scaled plant divided by beta (the same H-infinity
    problem, gamma scaled by 1 / beta), so the first two iterates are complex DK's to rounding."""
    from .conftest import rp_plant
    P = rp_plant()
    W = np.logspace(-3, 3, 160)
    dk = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=2, verbose=False)
    dg = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=2, mixed=True, verbose=False)
    assert np.allclose(dg.history["peak_mu"], dk.history["peak_mu"], rtol=1e-4)
    assert (dg.history["g_order"] == 0).all()
    # the second K-step's gamma is DK's divided by the level beta = the first iterate's peak
    assert dg.history["gamma"].iloc[1] == pytest.approx(dk.history["gamma"].iloc[1] / dk.history["peak_mu"].iloc[0],
                                                        rel=1e-3)


def test_kstep_plant_reproduces_the_analysis_it_was_fitted_to():
    """The D,G step at beta = the analysed peak of a controller K: on the resulting K-step plant, K itself
    has norm ~ 1 = max mu / beta (the fitted D, G reproduce the mixed bound: the peak is at omega = 0,
    where G = 0 and the bound is the D-scaled sigma-bar, so the norm cannot be much below 1; measured
    1.006), while the same D-scales without G give the complex bound's scaled value (measured 2.27). The
    norm by a numpy sweep (lower bound) and a Hamiltonian certificate (upper), not the package's AB13DD."""
    from replication.robust import dgk, hinfsyn
    from replication.robust.dk import _analyse
    from ..independent_norm import hinf_bracket
    P = rp_plant_real()
    split = BlockStructure.from_blk(BLK)
    K = hinfsyn(P, 1, 1, backoff=0.01).K
    CL, mu, pk = _analyse(P, K, 1, 1, BLK, OMEGA)
    sc, phi = dgk.dg_step(P, K, mu, split, OMEGA, pk.upper, 1, 1, 4, 4, 0.02, 0.05)
    assert sc.g_order > 0 and sc.beta == pk.upper
    lo, hi = hinf_bracket(lft_lower(dgk.dg_plant(P, sc, split, 1, 1), K, 1, 1))
    assert 1 - 1e-3 <= lo and hi <= 1.02
    # the frequency-wise optimum the fit approximates: at most the fitted value, about 1
    assert np.max(phi) <= hi * (1 + 1e-9) and np.max(phi) >= 1 - 1e-3
    plain = dgk.Scalings(sc.dscales, (None,) * len(sc.gfits), sc.beta)
    lo0, _ = hinf_bracket(lft_lower(dgk.dg_plant(P, plain, split, 1, 1), K, 1, 1))
    assert lo0 > 1.5
