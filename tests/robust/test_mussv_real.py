"""mussv with repeated and mixed real scalar blocks, against independent mathematics (issue 11 §2).

* One repeated real scalar delta I_k: det(I - delta M) = 0 iff 1 / delta is an eigenvalue of M,
  so mu = max |lambda| over the real eigenvalues of M (0 if there is none).
* Real scalar blocks and one complex block c: with R = blockdiag(x_i I) the real part,
  det(I - M Delta) = det(I - M_rr R) det(I - F(R) Delta_c), F(R) = M_cc + M_cr R (I - M_rr R)^-1 M_rc,
  and the smallest complex block making the second factor singular has norm 1 / mu_c(F(R))
  (sigma-bar for a full block, |F| for a scalar), so mu = 1 / min over real x of
  max(|x|_inf, 1 / mu_c(F(x))): a search over the real deltas only (a grid, with dense windows at
  x = 1 / lambda(M_rr) where F peaks sharply for a nearly real eigenvalue, then local refinement).
* Two real scalar blocks [[-k, 0], [-1, 0]]: det(I - M diag(x I_k, y)) = 0 iff y = 1 / S(x),
  S(x) = M_22 + M_21 x (I - x M_11)^-1 M_12, with S(x) real: the roots of Im S(x) on a fine grid,
  refined by bisection (for real M, S is real everywhere: a 1-D minimisation as above).

The brute-force values are lower bounds of mu from explicit perturbations (up to the search's
resolution), so ``upper >= brute`` is a check of the upper bound's validity; ``lower <= brute``
checks the lower bound against an exhaustive search.
"""

import numpy as np
import pytest
import slycot
from scipy.optimize import minimize, minimize_scalar

from replication.robust import freqresp, mussv

from .conftest import seeded_rss

RTOL = 1e-6


def rand(rng, n, real=False):
    M = rng.standard_normal((n, n))
    return M if real else M + 1j * rng.standard_normal((n, n))


def sizes(blk):
    return [abs(r) if c == 0 else c for r, c in blk]


def real_mu_closed_form(lam):
    """max |lambda| over the real entries of a list of (exactly known) eigenvalues."""
    real = [abs(complex(v).real) for v in lam if complex(v).imag == 0]
    return max(real, default=0.0)


def certificate_residual(M, r):
    """lambda_max of M^H D M + j (G M - M^H G) - upper^2 D, D = X^H X, relative to its scale."""
    D = np.conj(r.D.T) @ r.D
    L = np.conj(M.T) @ D @ M + 1j * (r.G @ M - np.conj(M.T) @ r.G) - r.upper ** 2 * D
    L = 0.5 * (L + np.conj(L.T))
    scale = np.linalg.norm(M, 2) ** 2 * np.linalg.norm(D, 2) + 2 * np.linalg.norm(r.G, 2) * np.linalg.norm(M, 2)
    return np.linalg.eigvalsh(L)[-1] / scale


# --- brute force -----------------------------------------------------------------------------

def _split(blk):
    out, o = [], 0
    for (r, c), k in zip(blk, sizes(blk)):
        out.append((r, c, list(range(o, o + k))))
        o += k
    return [i for r, c, i in out if r < 0], [(r, c, i) for r, c, i in out if r > 0]


def _solve(K, B):
    """K^-1 B for a stack K (P, r, r); inf where K is singular (on det(I - M_rr R) = 0)."""
    B = np.broadcast_to(B, K.shape[:1] + B.shape)
    try:
        return np.linalg.solve(K, B)
    except np.linalg.LinAlgError:
        out = np.full(B.shape, np.inf, dtype=complex)
        for i, (Ki, Bi) in enumerate(zip(K, B)):
            try:
                out[i] = np.linalg.solve(Ki, Bi)
            except np.linalg.LinAlgError:
                pass
        return out


def mixed_brute(M, blk, n_grid=40401):
    """mu for real scalar blocks plus one complex block, by a search over the real deltas."""
    real, ((rc, cc, cidx),) = _split(blk)
    r = [j for b in real for j in b]
    Mrr, Mrc, Mcr, Mcc = M[np.ix_(r, r)], M[np.ix_(r, cidx)], M[np.ix_(cidx, r)], M[np.ix_(cidx, cidx)]
    expand = np.zeros((len(real), len(r)))
    for i, b in enumerate(real):
        expand[i, [r.index(j) for j in b]] = 1

    def phi(X):
        """max(|x|_inf, 1 / mu_c(F(x))) for points X (P, n_real)."""
        X = np.atleast_2d(X)
        Rd = X @ expand                                          # (P, len(r))
        K = np.eye(len(r))[None] - Mrr[None] * Rd[:, None, :]
        with np.errstate(all="ignore"):
            F = Mcc[None] + (Mcr[None] * Rd[:, None, :]) @ _solve(K, Mrc)
            muc = np.abs(F[:, 0, 0]) if F.shape[1] == 1 else np.linalg.norm(F, 2, axis=(1, 2))
            val = np.maximum(np.max(np.abs(X), axis=1), np.where(muc > 0, 1 / muc, np.inf))
        return np.where(np.isfinite(val), val, np.max(np.abs(X), axis=1))

    best = float(phi(np.zeros(len(real)))[0])                    # real part zero
    nr = len(real)
    # the first factor: det(I - M_rr R) = 0 with Delta_c = 0 (reached by the search through
    # F -> inf unless M_rc or M_cr vanish)
    if nr == 1:
        pure = real_mu_closed_form(np.linalg.eigvals(Mrr.real if np.all(np.imag(Mrr) == 0) else Mrr))
    else:
        (ka, kb) = [len(b) for b in real]
        order = (real[1] + real[0]) if kb > 1 else r        # the unrepeated block last
        pos = [r.index(j) for j in order]
        pure = two_real_brute(Mrr[np.ix_(pos, pos)], [[-max(ka, kb), 0], [-1, 0]])
    if pure > 0:
        best = min(best, 1 / pure)
    g = int(round(n_grid ** (1 / nr))) | 1
    axes = np.linspace(-best, best, g)
    pts = np.stack(np.meshgrid(*[axes] * nr, indexing="ij"), -1).reshape(-1, nr)
    if nr == 1:
        # I - x M_rr is nearly singular at x = 1 / lambda for a nearly real eigenvalue lambda of
        # M_rr: F peaks there, in a window of width ~ |Im(1 / lambda)| that a grid can miss
        for lam in np.linalg.eigvals(Mrr):
            if lam != 0 and abs((1 / lam).real) < best:
                c, h = (1 / lam).real, 50 * abs((1 / lam).imag) + 1e-12 * best
                pts = np.r_[pts, np.linspace(c - h, c + h, 4001)[:, None]]
        pts = np.unique(pts[:, 0])[:, None]
    vals = phi(pts)
    for i in np.argsort(vals)[:12]:
        if nr == 1:
            lo, hi = pts[max(i - 1, 0), 0], pts[min(i + 1, len(pts) - 1), 0]   # the neighbours
            res = minimize_scalar(lambda x: phi([x])[0], bounds=(lo, hi), method="bounded",
                                  options={"xatol": 1e-15 * best})
        else:
            res = minimize(lambda x: phi(x)[0], pts[i], method="Nelder-Mead",
                           options={"xatol": 1e-13 * best, "fatol": 1e-15 * best, "maxiter": 4000})
        best = min(best, float(res.fun), float(vals[i]))
    return 1 / best


def two_real_brute(M, blk, n_grid=200001):
    """mu for [[-k, 0], [-1, 0]] from the zeros of det(I - M diag(x I_k, y))."""
    k = abs(blk[0][0])
    assert blk[1] == [-1, 0]
    M11, M12, M21, M22 = M[:k, :k], M[:k, k:], M[k:, :k], M[k, k]

    def S(x):
        x = np.atleast_1d(x)
        K = np.eye(k)[None] - x[:, None, None] * M11[None]
        with np.errstate(all="ignore"):
            return M22 + (x[:, None, None] * M21[None] @ _solve(K, M12))[:, 0, 0]

    cands = []
    lam = np.linalg.eigvals(M11)                                  # y = 0
    if np.all(np.imag(M11) == 0):
        lam = np.linalg.eigvals(M11.real)
    cands += [1 / abs(v.real) for v in lam if v.imag == 0 and v != 0]
    if np.imag(M22) == 0 and M22 != 0:                            # x = 0
        cands.append(1 / abs(M22.real))
    if np.all(np.imag(M) == 0):                                   # S(x) real for all x
        def phi(x):
            s = S(x)
            ok = (s != 0) & np.isfinite(s)
            return np.where(ok, np.maximum(np.abs(x), 1 / np.abs(np.where(ok, s, 1))), np.abs(x))
        best = min(cands + [float(phi(0.0)[0])])
        xs = np.linspace(-best, best, 20001)
        vals = phi(xs)
        for i in np.argsort(vals)[:8]:
            res = minimize_scalar(lambda x: float(phi(x)[0]), bounds=(xs[max(i - 1, 0)], xs[min(i + 1, 20000)]),
                                  method="bounded", options={"xatol": 1e-14 * best})
            best = min(best, float(res.fun), float(vals[i]))
        return 1 / best
    R = 1e3 / np.linalg.norm(M, 2)
    xs = np.sinh(np.linspace(-np.arcsinh(100 * R), np.arcsinh(100 * R), n_grid)) / 100
    im = S(xs).imag
    for i in np.flatnonzero(np.sign(im[:-1]) * np.sign(im[1:]) < 0):
        a, b, fa = xs[i], xs[i + 1], im[i]
        for _ in range(100):
            c = 0.5 * (a + b)
            fc = S(c)[0].imag
            a, fa, b = (c, fc, b) if np.sign(fc) == np.sign(fa) else (a, fa, c)
        s = S(0.5 * (a + b))[0]
        if abs(s) > 0 and abs(s.imag) <= 1e-6 * abs(s):           # a root, not a pole
            cands.append(max(abs(0.5 * (a + b)), 1 / abs(s.real)))
    return 1 / min(cands) if cands else 0.0


def test_brute_force_helpers_on_known_cases():
    """The brute force itself: a diagonal M (mu = max |m_ii| over the blocks that can be
    destabilised) and a rank-one complex-scalar case."""
    M = np.diag([0.5, 0.5, 2 + 1j])                    # [[-2, 0], [1, 1]]: the complex block, |2 + j|
    assert mixed_brute(M, [[-2, 0], [1, 1]]) == pytest.approx(abs(2 + 1j), rel=1e-9)
    M = np.diag([3.0, 3.0, 1j])                         # real block: 3
    assert mixed_brute(M, [[-2, 0], [1, 1]]) == pytest.approx(3.0, rel=1e-9)
    M = np.diag([0.25, 0.25, -4.0])                    # [[-2, 0], [-1, 0]]: 4
    assert two_real_brute(M, [[-2, 0], [-1, 0]]) == pytest.approx(4.0, rel=1e-9)
    M = np.diag([1j, 1j, 2j])                           # no real destabilisation at all
    assert two_real_brute(M, [[-2, 0], [-1, 0]]) == 0.0


# --- one repeated real scalar: the closed form -----------------------------------------------

def _repeated_cases():
    rng = np.random.default_rng(2024)
    cases = []
    for k in (2, 3):
        for i in range(6):
            M = rand(rng, k, real=True)                 # real: eigenvalues real or conjugate pairs
            lam = np.linalg.eigvals(M)
            cases.append((f"real-k{k}-{i}", M, real_mu_closed_form(lam)))
        for i in range(6):
            M = rand(rng, k)                            # complex: generically no real eigenvalue
            lam = np.linalg.eigvals(M)
            assert np.min(np.abs(lam.imag) / np.abs(lam)) > 1e-3
            cases.append((f"complex-k{k}-{i}", M, 0.0))
        for i in range(4):
            V = rand(rng, k)
            d = rand(rng, k, real=False)[0]
            d[0] = 1.0                                  # a real eigenvalue exactly at 1
            cases.append((f"eig1-k{k}-{i}", V @ np.diag(d) @ np.linalg.inv(V), 1.0))
            d = rand(rng, k, real=False)[0]
            d[0] = 0.0                                  # and one at 0 (plus -0.7 when k = 3)
            if k == 3:
                d[1] = -0.7
            cases.append((f"eig0-k{k}-{i}", V @ np.diag(d) @ np.linalg.inv(V), 0.7 if k == 3 else 0.0))
    # defective: a Jordan block at the real eigenvalue 1 (the issue's closed loop at one frequency)
    cases.append(("jordan", np.array([[1.0, 2.8 - 0.75j], [0.0, 1.0]]), 1.0))
    cases.append(("triangular", np.array([[1.0, 2.8 - 0.75j], [0.0, 2.1 - 0.3j]]), 1.0))
    return cases


@pytest.mark.parametrize("name, M, exact", _repeated_cases(), ids=lambda v: v if isinstance(v, str) else "")
def test_repeated_real_scalar_closed_form(name, M, exact):
    """mu(delta I_k) = max |lambda| over real eigenvalues. The D/G bound is exact here: for
    M = T Lambda T^-1, D = T^-H T^-1 and G = T^-H diag(g) T^-1 with g_i = |l_i|^2 / (2 Im l_i)
    on the non-real eigenvalues make the certificate diagonal, d_i (|l_i|^2 - beta^2) - 2 g_i Im l_i,
    so beta = max |real l_i| is certified (a Jordan block: the limit). Tightness is asserted."""
    k = M.shape[0]
    r = mussv(M, [[-k, 0]])
    sig = np.linalg.norm(M, 2)
    assert r.method == "dg"
    assert r.upper >= exact * (1 - RTOL)
    assert r.upper <= exact * (1 + 1e-5) + 1e-5 * sig
    assert r.lower <= exact * (1 + RTOL)
    if exact > 0 and name != "jordan":
        assert r.lower == pytest.approx(exact, rel=RTOL)
    if r.lower > 0:
        assert abs(np.linalg.det(np.eye(k) - M @ r.Delta)) <= 1e-9 * max(1, sig) ** k
        assert np.linalg.norm(r.Delta, 2) == pytest.approx(1 / r.lower, rel=1e-9)
    assert certificate_residual(M, r) <= 1e-12


def _closed_loop(w, h):
    s = 1j * np.asarray(w)
    return np.array([[np.ones_like(s), 3 / (s + 1)], [0 * s, h(s)]])


def test_issue_11_closed_loops_do_not_break_the_bracket():
    """The reproduction: M(jw) = [[1, 3/(s+1)], [0, h(s)]] with blk [[-2, 0]] has the real eigenvalue 1
    at every frequency (mu = max(1, |h| if h is real)). The previous D/G optimiser returned 0.9968 at
    w = 0.27 (h second order) and 0 at w = 13.9 (h = 1): its (X, G) drifted to |G| / |X^H X| ~ 1e9,
    where lambda_max of the scaled matrix (norm ~1e15) is rounding noise, and mussv raised."""
    w = np.r_[0, np.logspace(-2, 2, 15)]
    for h, at0 in ((lambda s: 2 / (s ** 2 + 0.5 * s + 1), 2.0), (lambda s: np.ones_like(s), 1.0)):
        M = _closed_loop(w, h)
        r = mussv(M, [[-2, 0]])
        exact = np.r_[at0, np.ones(len(w) - 1)]
        np.testing.assert_allclose(r.lower, exact, rtol=1e-9)
        assert np.all(r.upper >= exact * (1 - 1e-9))
        assert np.all(r.upper <= exact * (1 + 1e-5))


@pytest.mark.parametrize("seed", range(6))
def test_rss_sweep_repeated_real(seed):
    """A small stable 2 x 2 system swept over frequency (omega = 0 included, where M is real):
    mussv never raises, lower <= upper everywhere, and both match the closed form."""
    sys = seeded_rss(seed, 4, 2, 2)
    w = np.r_[0.0, np.logspace(-2, 2, 40)]
    Ms = freqresp(sys, w)
    r = mussv(Ms, [[-2, 0]])
    assert np.all(r.lower <= r.upper)
    for i in range(len(w)):
        M = Ms[:, :, i]
        lam = np.linalg.eigvals(M.real) if i == 0 else np.linalg.eigvals(M)
        exact = real_mu_closed_form(lam) if i == 0 else 0.0         # complex M(jw): no real eigenvalue
        sig = np.linalg.norm(M, 2)
        if i:
            # the closed form 0 holds robustly only away from the frequencies where an eigenvalue
            # crosses the real axis (real mu is discontinuous there)
            if np.min(np.abs(lam.imag) / np.abs(lam)) < 1e-3:
                continue
        assert r.upper[i] >= exact * (1 - RTOL)
        assert r.upper[i] <= exact * (1 + 1e-5) + 1e-5 * sig
        assert r.lower[i] == pytest.approx(exact, rel=RTOL, abs=1e-12)


def test_near_real_eigenvalue_keeps_bounds_ordered():
    """An eigenvalue a relative 1e-16 ... 1e-2 away from the real axis: real mu jumps from |lambda| to 0.
    The lower bound takes lambda as real only to working precision; the bounds stay ordered (the
    previous 1e-9 acceptance certified non-real eigenvalues above a correct upper bound)."""
    rng = np.random.default_rng(0)
    for trial in range(6):
        V = rand(rng, 3)
        if trial % 2:
            V[:, 1] = V[:, 0] + 1e-3 * V[:, 1]          # ill-conditioned eigenvectors
        for eta in (0, 1e-16, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-6, 1e-4, 1e-2):
            d = rand(rng, 3)[0]
            lam0 = rng.uniform(0.5, 2) * rng.choice([-1, 1])
            d[0] = lam0 * (1 + 1j * eta)
            M = V @ np.diag(d) @ np.linalg.inv(V)
            r = mussv(M, [[-3, 0]])                     # raises if lower > upper
            assert r.lower <= r.upper
            if eta == 0:
                assert r.upper >= abs(lam0) * (1 - RTOL)


# --- mixed structures: brute force -----------------------------------------------------------

MIXED = [[[-2, 0], [1, 1]], [[-3, 0], [1, 1]], [[-2, 0], [2, 2]], [[-1, 0], [-1, 0], [1, 1]],
         [[-1, 0], [-2, 0], [1, 1]]]


@pytest.mark.parametrize("blk", MIXED, ids=str)
def test_mixed_real_complex_against_brute_force(blk):
    rng = np.random.default_rng(sum(sizes(blk)) * 7 + len(blk))
    n = sum(sizes(blk))
    for t in range(6):
        M = rand(rng, n, real=(t % 2 == 0))
        brute = mixed_brute(M, blk)
        r = mussv(M, blk)
        assert r.lower <= brute * (1 + RTOL) + 1e-12
        assert r.upper >= brute * (1 - RTOL)
        assert r.upper <= np.linalg.norm(M, 2) * (1 + 1e-9)
        assert certificate_residual(M, r) <= (1e-12 if r.method == "dg" else 1e-8)


@pytest.mark.parametrize("seed", range(8))
def test_two_real_blocks_against_brute_force(seed):
    rng = np.random.default_rng(100 + seed)
    blk = [[-2, 0], [-1, 0]]
    M = rand(rng, 3, real=(seed % 2 == 0))
    brute = two_real_brute(M, blk)
    r = mussv(M, blk)
    assert r.method == "dg"
    assert r.lower <= brute * (1 + RTOL) + 1e-12
    assert r.upper >= brute * (1 - RTOL)
    assert certificate_residual(M, r) <= 1e-12


@pytest.mark.parametrize("blk", [[[-2, 0]], [[-3, 0]], [[-2, 0], [1, 1]], [[-2, 0], [-1, 0], [2, 2]]], ids=str)
def test_full_scalings_no_worse_than_diagonal_ones(blk):
    """Treating a repeated real scalar as independent scalars enlarges Delta; the diagonal D/G of that
    relaxation (SLICOT AB13MD) are admissible full scalings, so the full D/G bound is at most AB13MD's."""
    rng = np.random.default_rng(len(blk) * 10 + sum(sizes(blk)))
    relaxed = [[-1, 0]] * abs(blk[0][0]) + blk[1:]
    nblock = np.array([1 if r < 0 or c == 0 else c for r, c in relaxed])
    itype = np.array([1 if r < 0 else 2 for r, c in relaxed])
    n = sum(sizes(blk))
    for t in range(5):
        M = rand(rng, n, real=(t % 2 == 0))
        full = mussv(M, blk, lower=False).upper
        diag = slycot.ab13md(M.astype(complex), nblock, itype)[0]
        assert full <= diag * (1 + RTOL) + 1e-12


def test_mixed_sweep_against_brute_force():
    """[[-2, 0], [1, 1]] along the frequency response of a stable 3 x 3 system (omega = 0 included).
    At high frequency the real block's matrix has an eigenvalue within 0.2 % of the real axis:
    the worst perturbation is a small real delta at that resonance (mu = 0.0576 at 91 rad/s
    where a plain grid over delta finds 0.0153). The bracket must hold everywhere; the upper
    bound's excess over the brute force is a measured regression threshold (at most 0.23 % here;
    the D/G infimum needs |G| -> inf at these points, and G is bounded for a verifiable certificate)."""
    sys = seeded_rss(3, 6, 3, 3)
    w = np.r_[0, np.logspace(-2, 2, 100)]
    w = np.unique(np.r_[w[::4], w[97:100]])
    Ms = freqresp(sys, w)
    r = mussv(Ms, [[-2, 0], [1, 1]])
    brute = np.array([mixed_brute(Ms[:, :, i], [[-2, 0], [1, 1]]) for i in range(len(w))])
    assert np.all(r.lower <= brute * (1 + RTOL))
    assert np.all(r.upper >= brute * (1 - RTOL))
    assert np.all(r.upper <= brute * 1.01)
    at91 = Ms[:, :, np.argmin(np.abs(w - 91.116))]
    assert mixed_brute(at91, [[-2, 0], [1, 1]]) == pytest.approx(0.0575698, rel=1e-5)
