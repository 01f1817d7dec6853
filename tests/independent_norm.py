"""H-infinity norms for the tests, computed without SLICOT (which both the package's hinfnorm and
``control.norm`` call, AB13DD): a bracket [lo, hi] of sup_omega sigma-bar(G(j omega)) whose ends each
carry their own guarantee, independent of any one machine's rounding.

* ``lo``: sigma-bar of the frequency response at some frequency (numpy's SVD of C (jwI - A)^-1 B + D)
  is a LOWER bound of the supremum, whatever the grid; a dense sweep refined by bounded 1-D searches
  only makes it tighter.
* ``hi``: for a stable A and gamma > sigma-bar(D), gamma > ||G||_inf exactly when the Hamiltonian
  H(gamma) (Boyd, Balakrishnan & Kabamba 1989; the matrix python-control's method="scipy" bisects on)
  has no eigenvalue on the imaginary axis. A level counts as above the norm only when every eigenvalue
  is further from the axis than LAPACK's error bound for it (LAPACK Users' Guide, sec. 4.8:
  EPS * ||balanced H||_1 / RCONDE, RCONDE = |y^H x| / (||x|| ||y||) from the left and right
  eigenvectors), so rounding cannot have moved an eigenvalue off the axis. That bound is LAPACK's
  stated accuracy of the eigenvalues, the same on every BLAS kernel.
"""

import numpy as np
import scipy.linalg as la
from scipy.optimize import minimize_scalar

EPS = np.finfo(float).eps


def ssmats(sys):
    return tuple(np.atleast_2d(np.asarray(M, dtype=float)) for M in (sys.A, sys.B, sys.C, sys.D))


def sigma_max(sys, w):
    """Largest singular value of C (jwI - A)^-1 B + D at each w, by numpy alone."""
    A, B, C, D = ssmats(sys)
    eye = np.eye(A.shape[0])
    return np.array([np.linalg.svd(C @ np.linalg.solve(1j * wk * eye - A, B) + D, compute_uv=False)[0]
                     for wk in np.atleast_1d(w)])


def swept_peak(sys, n=4000, n_refine=4):
    """A lower bound of sup_omega sigma-bar: the largest of sigma-bar(D) (omega -> inf), omega = 0, a log
    grid of ``n`` points from min |pole| / 1e3 to max |pole| * 1e3 (and the pole magnitudes and imaginary
    parts), the ``n_refine`` best local maxima refined by a bounded search between their neighbours.
    Returns (value, frequency)."""
    A, _, _, D = ssmats(sys)
    p = np.abs(np.linalg.eigvals(A)) if A.size else np.array([1.0])
    p = p[p > 0] if np.any(p > 0) else np.array([1.0])
    poles = np.linalg.eigvals(A) if A.size else np.array([])
    w = np.unique(np.r_[0.0, np.logspace(np.log10(p.min()) - 3, np.log10(p.max()) + 3, n),
                        np.abs(poles), np.abs(poles.imag)])
    s = sigma_max(sys, w)
    best = (float(np.linalg.svd(D, compute_uv=False)[0]) if D.size else 0.0, np.inf)
    k0 = int(np.argmax(s))
    if s[k0] >= best[0]:
        best = (float(s[k0]), float(w[k0]))
    interior = np.flatnonzero((s[1:-1] >= s[:-2]) & (s[1:-1] >= s[2:])) + 1
    for k in interior[np.argsort(s[interior])[::-1][:n_refine]]:
        res = minimize_scalar(lambda x: -sigma_max(sys, x)[0], bounds=(w[k - 1], w[k + 1]), method="bounded",
                              options={"xatol": 1e-12 * w[k]})
        if -res.fun > best[0]:
            best = (float(-res.fun), float(res.x))
    return best


def square(sys):
    """(A, B, C, D) padded by zero rows or columns to a square D (the norm is unchanged)."""
    A, B, C, D = ssmats(sys)
    p, m = D.shape
    k = max(p, m)
    return (A, np.hstack([B, np.zeros((B.shape[0], k - m))]), np.vstack([C, np.zeros((k - p, C.shape[1]))]),
            np.pad(D, ((0, k - p), (0, k - m))))


def hamiltonian(sys, gamma):
    """python-control 0.10.2's ``_Hamilton_matrix(gamma)`` (control/sysnorm.py), on the square padding."""
    A, B, C, D = square(sys)
    I = np.eye(D.shape[0])
    iR = np.linalg.inv(gamma ** 2 * I - D.T @ D)
    F = A + B @ iR @ D.T @ C
    return np.block([[F, B @ iR @ B.T], [-C.T @ (I + D @ iR @ D.T) @ C, -F.T]])


def eigenvalues_with_bounds(H):
    """Eigenvalues of H and LAPACK's error bound for each: EPS ||Hb||_1 / RCONDE on the balanced Hb
    (dgebal 'B', the balancing dgeev applies)."""
    Hb, _ = la.matrix_balance(H)
    lam, vl, vr = la.eig(Hb, left=True, right=True)
    rconde = np.abs(np.sum(vl.conj() * vr, axis=0)) / (np.linalg.norm(vl, axis=0) * np.linalg.norm(vr, axis=0))
    return lam, EPS * np.linalg.norm(Hb, 1) / rconde


def certified_above(sys, gamma):
    """True when gamma > ||sys||_inf is certified: A stable, gamma > sigma-bar(D), and no eigenvalue of
    H(gamma) within its error bound of the imaginary axis."""
    A, _, _, D = ssmats(sys)
    if A.size and np.linalg.eigvals(A).real.max() >= 0:
        return False
    if D.size and gamma <= np.linalg.svd(D, compute_uv=False)[0]:
        return False
    if not A.size:
        return True
    lam, bound = eigenvalues_with_bounds(hamiltonian(sys, gamma))
    return bool(np.all(np.abs(lam.real) > bound))


def hinf_bracket(sys):
    """(lo, hi): lo = :func:`swept_peak`'s value <= ||sys||_inf < hi, hi the smallest level
    lo (1 + 10^(k/4)), k = -48 ... -8 (1e-12 ... 1e-2 above lo), that :func:`certified_above` certifies
    (inf if none is)."""
    lo = swept_peak(sys)[0]
    for e in 10.0 ** (np.arange(-48, -7) / 4):
        if certified_above(sys, lo * (1 + e)):
            return lo, lo * (1 + e)
    return lo, np.inf


#: Relative accuracy claimed for the package's H-infinity norms: the tables state them to six
#: significant digits (their evidence prints "%.6g"). AB13DD at the package's tol = 1e-10 meets that with
#: four orders of magnitude to spare in exact arithmetic, room for its floating-point imaginary-axis test,
#: which can stop low like any Hamiltonian method (tests/robust/test_hinf.py shows python-control's).
NORM_RTOL = 1e-6


def assert_hinf_norm(value, sys, rtol=NORM_RTOL, what=""):
    """``value``, a package H-infinity norm, against the bracket of :func:`hinf_bracket` of the test's own
    construction ``sys`` of that system: lo (1 - rtol) <= value <= hi (1 + rtol). Both ends need the
    allowance: the package builds its loop its own way (e.g. the plant from the registry's parameters),
    equal to ``sys`` only to rounding, which moves a resonant peak by far more than EPS (1e-9 relative
    on the K S peak of the literal loop, 14396.7). The bracket must be certified and narrow
    (hi <= lo (1 + 1e-4)) for the check to test anything."""
    lo, hi = hinf_bracket(sys)
    assert hi <= lo * (1 + 1e-4), (what, lo, hi)
    assert lo * (1 - rtol) <= value <= hi * (1 + rtol), (what, value, lo, hi)
