"""D,G-K iteration: mu-synthesis for mixed real / complex structures (``musyn(..., mixed=True)``).

Young ("Controller design for mixed uncertainty", 1995/96), MATLAB ``musyn``'s MixedMU. Each
iteration: K-step (H-infinity synthesis on a plant that turns the D,G condition into an H-infinity
condition), mixed-mu analysis of the TRUE closed loop N = F_L(P, K) (real blocks real, ``mu_peak``;
an iterate counts only by that analysed peak, and only when N is stable), fit of the scalings by
rational functions at the level beta = that peak, new K-step plant. The iterate selection is
:func:`replication.robust.musyn`'s (``tol_perf``, ``patience``, best iterate kept, ``K0``, a failed K-step
keeps the best so far).

The K-step condition
--------------------
With X the scalings of the analysis (D = X^H X) and G Hermitian, beta is certified at omega iff

    N^H D N + j (G N - N^H G) - beta^2 D <= 0.

With Nh = X N X^-1 / beta and Gh = X^-H G X^-1 / beta (real diagonal on the real channels) this is
Nh^H Nh + j (Gh Nh - Nh^H Gh) <= I, i.e. (completing the square)

    (Nh - H)^H (Nh - H) <= I + H^H H,    H = j Gh  (an nz x nw matrix, non-zero on the real channels),

i.e. [Nh; I]^H Pi [Nh; I] <= 0 with Pi = [[I, -H], [-H^H, -I]]. For the K-step, D is fitted per block
by a stable minimum-phase scalar d_i(s) (:func:`~replication.robust.fitmag.fit_magnitude`, to the
magnitudes |x_i| of the analysis' scalings, as in complex DK; a repeated real scalar is split into
independent scalars for the scalings, a cover, so its D and G are diagonal: conservative but valid,
the analysis keeps the repeated structure). Then, with the rational D fixed, Gh(omega) is re-optimised
per frequency for the scaled closed loop Nh of the current controller (:func:`optimal_g`: min over real
diagonal Gh of sigma-bar((Nh - j Gh)(I + Gh^2)^-1/2)), so that D and G match each other, and per real
channel j Gh(omega) is fitted by the para-skew H(s) = f(s) - f(-s), f strictly proper and stable with
real poles: H(j omega) = 2 j Im f(j omega), so Im f(j omega) ~ Gh(omega) / 2, a linear least-squares
problem in f's residues for fixed poles (poles refined by variable projection, kept apart).

Then Pi = J + Q + Q~ with J = diag(I_nz, -I_nw) and Q = [[0, -F], [F^T, 0]] stable (F the nz x nw
embedding of the f_i). With Q = C (sI - A)^-1 B, the stabilising solution X of the indefinite Riccati
equation A^T X + X A - (X B + C^T) J (B^T X + C) = 0 gives the J-spectral factor

    Psi(s) = I + J (B^T X + C) (sI - A)^-1 B,      Psi~ J Psi = Pi,

Psi and Psi^-1 stable (the KYP identity; Green 1992, Kimura's chain-scattering). With [a; b] =
Psi [Nh v; v] the condition reads a~a <= b~b: ||S * Nh||_inf <= 1 for the chain-to-scattering
conversion S of Psi (inputs [z; b], outputs [a; v], closed by z = Nh v), which is stable when
Psi_22^-1 is (checked). S * Nh is an LFT of K: the K-step runs :func:`hinfsyn` on S * P_hat,
P_hat = diag(D_L / beta, I) P diag(D_R^-1, I).
"""

import time
from dataclasses import dataclass

import control
import numpy as np
import pandas as pd
import scipy.linalg
from scipy.optimize import least_squares

from .dk import MusynResult, _analyse, _dstep, _kstep, _scaled_plant
from .hinf import HinfError
from .lti import freqresp, is_stable, ssdata
from .mu import mussv
from .structure import BlockStructure

HISTORY_COLUMNS = ("iteration", "gamma", "peak_mu", "peak_omega", "d_order", "g_order", "k_order", "beta",
                   "seconds")


class DGKError(ValueError):
    """A D,G-K plant cannot be built (no stabilising J-spectral factor, unstable scattering)."""


# ---------------------------------------------------------------------------------------------
# structure

def split_structure(blk):
    """(structure, split blk, block index of each split block): every repeated real scalar
    [-k, 0] split into k unrepeated real scalars (a cover of the repeated structure: its D,G
    scalings, diagonal on the repetitions, certify the repeated one too).

    Raises
    ------
    ValueError
        For a repeated complex scalar [k, 0], k > 1 (its D-scales would have to be full k x k).
    """
    structure = BlockStructure.from_blk(blk)
    out, owner = [], []
    for i, b in enumerate(structure.blocks):
        if b.kind == "complex" and b.rows > 1:
            raise ValueError(f"musyn(mixed=True): block {i} is a complex scalar repeated {b.rows} times "
                             f"([{b.rows}, 0]); expected full blocks [r, c], complex scalars [1, 1] or "
                             f"[1, 0], and real scalars [-k, 0] (repeated reals are scaled per repetition)")
        if b.kind == "real":
            out.extend([[-1, 0]] * b.rows)
            owner.extend([i] * b.rows)
        elif b.kind == "complex":
            out.append([1, 0])
            owner.append(i)
        else:
            out.append([b.rows, b.cols])
            owner.append(i)
    return structure, np.array(out, dtype=int), owner


def channels(structure):
    """Per block: (z rows, w columns) of N (unpadded) it occupies."""
    out, r, c = [], 0, 0
    for b in structure.blocks:
        out.append((np.arange(r, r + b.cols), np.arange(c, c + b.rows)))
        r += b.cols
        c += b.rows
    return out


# ---------------------------------------------------------------------------------------------
# G fit: Im f(j omega) ~ target, f = sum_k c_k / (s + p_k)

@dataclass(frozen=True)
class GFit:
    """f(s) = sum_k residues_k / (s + poles_k), poles > 0 (H = f(s) - f(-s) = 2 j Im f on the axis).

    Attributes
    ----------
    poles, residues : numpy.ndarray
    rms_error : float
        Weighted RMS of Im f(j omega) - target, relative to the weighted RMS of the target.
    """

    poles: np.ndarray
    residues: np.ndarray
    rms_error: float

    @property
    def order(self):
        return self.poles.size

    def imag(self, omega):
        """Im f(j omega)."""
        w = np.asarray(omega, dtype=float)[:, None]
        return -(w / (w ** 2 + self.poles[None, :] ** 2)) @ self.residues

    def ss(self):
        """(A, B, C) of f."""
        n = self.order
        return -np.diag(self.poles), np.ones((n, 1)), self.residues[None, :].copy()


def _g_basis(omega, p):
    w = omega[:, None]
    return -w / (w ** 2 + p[None, :] ** 2)


def fit_g(omega, target, order, weight=None, band=None, ridge=1e-8):
    """Fit Im f(j omega) to ``target`` (real, on omega > 0) with a stable f of ``order`` real poles.

    The poles are log-spaced over an interval and the residues solve a weighted linear least-squares
    problem (with a relative ridge ``ridge`` against the near-collinear columns of close poles); the
    interval is the best of a few candidates around where the weighted target is large, within
    ``band`` (default five e-folds beyond the grid). Separated poles keep the realisation of f
    well conditioned (a free pole placement collapses poles into pairs of huge opposite residues).

    Returns
    -------
    GFit
    """
    omega = np.asarray(omega, dtype=float)
    target = np.asarray(target, dtype=float)
    wt = np.ones_like(omega) if weight is None else np.asarray(weight, dtype=float)
    # H = f(s) - f(-s) vanishes at omega = 0 whatever f is: a grid point there carries nothing to fit and
    # would put the poles' band at log(0) (helper-11's review)
    keep = omega > 0
    omega, target, wt = omega[keep], target[keep], wt[keep]
    if omega.size == 0:
        raise ValueError("fit_g: omega: expected at least one frequency > 0, got none")
    sw = np.sqrt(wt)
    scale = np.sqrt(np.sum(wt * target ** 2) / np.sum(wt))
    order = int(order)
    if order == 0 or scale == 0:
        return GFit(np.zeros(0), np.zeros(0), 0.0 if scale == 0 else 1.0)
    lo, hi = np.log(omega.min()), np.log(omega.max())
    blo, bhi = (lo - 5, hi + 5) if band is None else (np.log(band[0]), np.log(band[1]))
    mass = wt * np.abs(target)
    cdf = np.cumsum(mass) / np.sum(mass)
    a = np.log(omega[min(np.searchsorted(cdf, 0.02), omega.size - 1)])
    b = np.log(omega[min(np.searchsorted(cdf, 0.98), omega.size - 1)])
    best = None
    for widen in (0.0, 1.0, 2.0, 3.0):
        for shift in (-0.5, 0.0, 0.5):
            ends = np.clip([a - widen + shift, b + widen + shift], blo, bhi)
            lp = np.linspace(ends[0], ends[1], order) if order > 1 else np.array([0.5 * (a + b) + shift])
            p = np.exp(lp)
            A = sw[:, None] * _g_basis(omega, p)
            lam = ridge * np.linalg.norm(A, 2) ** 2
            c = np.linalg.solve(A.T @ A + lam * np.eye(order), A.T @ (sw * target))
            err = float(np.sqrt(np.sum((A @ c - sw * target) ** 2) / np.sum(wt)) / scale)
            if best is None or err < best.rms_error:
                best = GFit(p, c, err)
    if order == 1 or best.rms_error == 0:
        return best
    # refine the poles by variable projection, keeping consecutive poles at least a factor e^SEP apart:
    # log p_1 = q_0, log p_{k+1} = log p_k + SEP + exp(q_k)
    sep = 0.3

    def poles(q):
        return np.exp(q[0] + np.r_[0.0, np.cumsum(sep + np.exp(q[1:]))])

    def solve(q):
        A = sw[:, None] * _g_basis(omega, poles(q))
        lam = ridge * np.linalg.norm(A, 2) ** 2
        c = np.linalg.solve(A.T @ A + lam * np.eye(order), A.T @ (sw * target))
        return c, A @ c - sw * target

    lp = np.log(best.poles)
    gaps = np.maximum(np.diff(lp) - sep, 1e-3)
    q0 = np.r_[lp[0], np.log(gaps)]
    try:
        r = least_squares(lambda q: solve(q)[1], q0, method="trf", max_nfev=200 * order,
                          bounds=(np.r_[blo, np.full(order - 1, -10.0)], np.r_[bhi, np.full(order - 1, 3.0)]))
    except ValueError:
        return best
    p = poles(r.x)
    if p[-1] > np.exp(bhi):
        return best
    c, res = solve(r.x)
    err = float(np.sqrt(np.sum(res ** 2) / np.sum(wt)) / scale)
    return GFit(p, c, err) if err < best.rms_error else best


def optimal_g(Nh, real_channels, g_max=1e3, reg=1e-6):
    """Per frequency, the real Gh on the real channels minimising
    phi(Gh) = sigma-bar((Nh - j Gh) (I + Gh^2)^-1/2) (+ ``reg`` |Gh|^2, which picks the small Gh
    where phi is flat), for a stack Nh (nz, nw, F) of scaled closed-loop responses.
    1-D bounded search per frequency for one real channel (Gh = tan(theta)), Nelder-Mead from the
    previous frequency's solution for several. Returns (Gh (R, F), phi (F,))."""
    from scipy.optimize import minimize, minimize_scalar
    nz, nw, F = Nh.shape
    R = len(real_channels)
    rr = np.array([r for r, _ in real_channels], dtype=int)
    cc = np.array([c for _, c in real_channels], dtype=int)

    def phi(g, M):
        Hm = np.zeros((nz, nw), dtype=complex)
        Hm[rr, cc] = 1j * g
        col = np.ones(nw)
        col[cc] = 1.0 / np.sqrt(1.0 + g ** 2)
        return np.linalg.svd((M - Hm) * col[None, :], compute_uv=False)[0]

    out, val = np.zeros((R, F)), np.zeros(F)
    if R == 0:
        for k in range(F):
            val[k] = np.linalg.svd(Nh[:, :, k], compute_uv=False)[0]
        return out, val
    th_max = np.arctan(g_max)
    prev = np.zeros(R)
    for k in range(F):
        M = Nh[:, :, k]
        if R == 1:
            r = minimize_scalar(lambda t: phi(np.array([np.tan(t)]), M) + reg * np.tan(t) ** 2,
                                bounds=(-th_max, th_max), method="bounded", options={"xatol": 1e-7})
            # the bounded search is local: compare with a coarse scan
            ts = np.linspace(-th_max, th_max, 41)
            vs = [phi(np.array([np.tan(t)]), M) + reg * np.tan(t) ** 2 for t in ts]
            j = int(np.argmin(vs))
            if vs[j] < r.fun - 1e-12:
                r = minimize_scalar(lambda t: phi(np.array([np.tan(t)]), M) + reg * np.tan(t) ** 2,
                                    bounds=(ts[max(j - 1, 0)], ts[min(j + 1, 40)]), method="bounded",
                                    options={"xatol": 1e-7})
            g = np.array([np.tan(r.x)])
        else:
            starts = [np.arctan(prev), np.zeros(R)]
            best = None
            for t0 in starts:
                r = minimize(lambda t: phi(np.tan(np.clip(t, -th_max, th_max)), M)
                             + reg * np.sum(np.tan(np.clip(t, -th_max, th_max)) ** 2),
                             t0, method="Nelder-Mead", options={"xatol": 1e-7, "fatol": 1e-10, "maxiter": 2000})
                if best is None or r.fun < best.fun:
                    best = r
            g = np.tan(np.clip(best.x, -th_max, th_max))
        out[:, k], val[k] = g, phi(g, M)
        prev = g
    return out, val


# ---------------------------------------------------------------------------------------------
# the J-spectral factor and the scattering form

def multiplier_q(gfits, real_channels, nz, nw):
    """(A, B, C) of Q = [[0, -F], [F^T, 0]] ((nz + nw) square), F the nz x nw matrix with f_k at
    (row, col) of the k-th real channel, so that Pi = J + Q + Q~ (J = diag(I_nz, -I_nw))."""
    As, Bs, Cs = [], [], []
    for f, (r, c) in zip(gfits, real_channels):
        if f.order == 0:
            continue
        a, b, cc = f.ss()
        # (1, 2) block: input w-channel c (second group), output z-row r, -f
        B1 = np.zeros((f.order, nz + nw))
        B1[:, nz + c] = b[:, 0]
        C1 = np.zeros((nz + nw, f.order))
        C1[r, :] = -cc[0]
        # (2, 1) block: input z-row r (first group), output w-channel c, +f
        B2 = np.zeros((f.order, nz + nw))
        B2[:, r] = b[:, 0]
        C2 = np.zeros((nz + nw, f.order))
        C2[nz + c, :] = cc[0]
        As += [a, a]
        Bs += [B1, B2]
        Cs += [C1, C2]
    if not As:
        return np.zeros((0, 0)), np.zeros((0, nz + nw)), np.zeros((nz + nw, 0))
    return scipy.linalg.block_diag(*As), np.vstack(Bs), np.hstack(Cs)


def stabilising_riccati(A, B, C, J):
    """Stabilising solution X of A^T X + X A - (X B + C^T) J (B^T X + C) = 0 (J = J^-1 indefinite)
    from the stable invariant subspace [U1; U2] of its Hamiltonian (ordered real Schur form),
    X = U2 U1^-1, symmetrised.

    Raises
    ------
    DGKError
        If the Hamiltonian has eigenvalues on the imaginary axis (to 1e-9 relative), U1 is
        singular (to a condition number of 1e12), or the residual exceeds 1e-6 relative (a K-step plant
        is only a candidate: its controller counts by the analysis of the true closed loop).
    """
    n = A.shape[0]
    Ah = A - B @ J @ C
    Hm = np.block([[Ah, -B @ J @ B.T], [C.T @ J @ C, -Ah.T]])
    T, U, sdim = scipy.linalg.schur(Hm, output="real", sort="lhp")
    scale = max(1.0, np.linalg.norm(Hm, 1))
    ev = np.linalg.eigvals(T)
    if sdim != n or np.min(np.abs(ev.real)) <= 1e-9 * scale:
        raise DGKError(f"J-spectral factor: the Hamiltonian has {2 * n - 2 * sdim if sdim < n else 0} "
                       f"eigenvalues on the imaginary axis (min |Re| = {np.min(np.abs(ev.real)):.3g})")
    U1, U2 = U[:n, :n], U[n:, :n]
    if np.linalg.cond(U1) > 1e12:
        raise DGKError(f"J-spectral factor: no stabilising Riccati solution (cond U1 = {np.linalg.cond(U1):.3g})")
    X = np.linalg.solve(U1.T, U2.T).T
    X = 0.5 * (X + X.T)
    res = A.T @ X + X @ A - (X @ B + C.T) @ J @ (B.T @ X + C)
    size = max(1.0, np.linalg.norm(A, 1) * np.linalg.norm(X, 1) + np.linalg.norm(X @ B + C.T, 1) ** 2)
    if np.linalg.norm(res, 1) > 1e-6 * size:
        raise DGKError(f"J-spectral factor: Riccati residual {np.linalg.norm(res, 1) / size:.3g} (relative)")
    return X


def j_spectral_factor(A, B, C, nz, nw):
    """Psi = I + J (B^T X + C) (sI - A)^-1 B with Psi~ J Psi = J + Q + Q~, Q = C (sI - A)^-1 B
    (A stable), from the stabilising solution X of A^T X + X A - (X B + C^T) J (B^T X + C) = 0.

    Returns
    -------
    (A, B, Cpsi) : Psi's realisation (D = I).

    Raises
    ------
    DGKError
        If the Riccati equation has no stabilising solution (Pi not J-factorable) or Psi^-1 is
        not stable.
    """
    J = np.diag(np.r_[np.ones(nz), -np.ones(nw)])
    n = A.shape[0]
    if n == 0:
        return A, B, np.zeros((nz + nw, 0))
    X = stabilising_riccati(A, B, C, J)
    L = J @ (B.T @ X + C)
    ev = np.linalg.eigvals(A - B @ L)
    if not np.all(ev.real < 0):
        raise DGKError(f"J-spectral factor: Psi^-1 not stable (max Re = {ev.real.max():.3g})")
    return A, B, L


def scattering(Apsi, Bpsi, Cpsi, nz, nw):
    """Chain-to-scattering conversion of Psi (D = I): S with inputs [z; b], outputs [a; v] such
    that [a; b] = Psi [z; v]: A_S = A - B_2 C_2, B_S = B, C_S = [C_1; -C_2], D_S = I.

    Raises
    ------
    DGKError
        If A_S is not stable (Psi_22^-1 unstable: the scattering form is not a stable plant).
    """
    B2 = Bpsi[:, nz:]
    C1, C2 = Cpsi[:nz], Cpsi[nz:]
    AS = Apsi - B2 @ C2
    if AS.size and not np.all(np.linalg.eigvals(AS).real < 0):
        raise DGKError("scattering form: Psi_22^-1 is not stable")
    return AS, Bpsi.copy(), np.vstack([C1, -C2]), np.eye(nz + nw)


def star(S, P, nz, nw):
    """S * P: S (inputs [z; b], outputs [a; v], D = I, A_S, B_S, C_S) closed with P (inputs [v; u],
    outputs [z; y]): inputs [b; u], outputs [a; y]."""
    AS, BS, CS, _ = S
    Ap, Bp, Cp, Dp = ssdata(P)
    B1, B2 = BS[:, :nz], BS[:, nz:]
    C1, C2 = CS[:nz], CS[nz:]                     # a = C1 x_S + z,  v = C2 x_S + b
    Bw, Bu = Bp[:, :nw], Bp[:, nw:]
    Cz, Cy = Cp[:nz], Cp[nz:]
    Dzw, Dzu, Dyw, Dyu = Dp[:nz, :nw], Dp[:nz, nw:], Dp[nz:, :nw], Dp[nz:, nw:]
    ns, npl = AS.shape[0], Ap.shape[0]
    # z = Cz x_P + Dzw (C2 x_S + b) + Dzu u
    zx = np.hstack([Dzw @ C2, Cz])
    zb, zu = Dzw, Dzu
    A = np.block([[AS + B1 @ Dzw @ C2, B1 @ Cz], [Bw @ C2, Ap]]) if ns else Ap
    if ns:
        B = np.block([[B1 @ zb + B2, B1 @ zu], [Bw, Bu]])
        C = np.vstack([np.hstack([C1, np.zeros((nz, npl))]) + zx, np.hstack([Dyw @ C2, Cy])])
    else:
        B, C = Bp, Cp
    D = np.block([[zb, zu], [Dyw, Dyu]])
    return control.ss(A, B, C, D)


# ---------------------------------------------------------------------------------------------
# the K-step plant

@dataclass(frozen=True)
class Scalings:
    """Rational D,G scalings of one K-step.

    Attributes
    ----------
    dscales : tuple of control.TransferFunction
        One per block of the split structure (last = 1).
    gfits : tuple of GFit or None
        One per block of the split structure (None for complex blocks).
    beta : float
        The level the G scalings were normalised at (Gh = G / (beta |x|^2)).
    """

    dscales: tuple
    gfits: tuple
    beta: float

    @property
    def d_order(self):
        return int(sum(len(np.atleast_1d(np.squeeze(d.den[0][0]))) - 1 for d in self.dscales))

    @property
    def g_order(self):
        return int(sum(f.order for f in self.gfits if f is not None))


def identity_scalings(split):
    one = control.tf([1.0], [1.0])
    return Scalings(tuple(one for _ in split.blocks), tuple(None for _ in split.blocks), 1.0)


def dg_plant(P, scalings, split, nmeas, ncon):
    """The K-step plant S * P_hat of the module docstring (inputs [b; u], outputs [a; y]).

    On the axis F_L(S * P_hat, K) = S * Nh, Nh = D_L F_L(P, K) D_R^-1 / beta with the rational D's, and
    sigma-bar(S * Nh) <= 1 exactly where [Nh; I]^H Pi [Nh; I] <= 0 with the rational H (where that holds,
    Psi_21 Nh + Psi_22 is invertible: b = 0 forces a = 0 and so v = 0). With S, D and D^-1 stable, a
    K-step norm gamma < 1 (internally stable) implies F_L(P, K) stable: along S * (t Nh), t in [0, 1], no
    pole can cross the axis, since that needs b = 0 with v != 0, which the strict Pi condition at t = 0 and
    t = 1 (convex in t) excludes (helper-11's review). With gamma >= 1 nothing is implied; either way
    :func:`musyn_mixed` decides stability on the analysed closed loop itself.

    Raises
    ------
    DGKError
        Where the J-spectral factor or a stable scattering form does not exist.
    """
    PD = _scaled_plant(P, list(scalings.dscales), split, nmeas, ncon)
    A, B, C, D = ssdata(PD)
    nz, nw = split.m_shape
    C, D = C.copy(), D.copy()
    C[:nz] /= scalings.beta
    D[:nz] /= scalings.beta
    PD = control.ss(A, B, C, D)
    chans = channels(split)
    real = [(int(r[0]), int(c[0])) for (r, c), b in zip(chans, split.blocks) if b.kind == "real"]
    fits = [f for f, b in zip(scalings.gfits, split.blocks) if b.kind == "real"]
    fits = [GFit(np.zeros(0), np.zeros(0), 0.0) if f is None else f for f in fits]
    Aq, Bq, Cq = multiplier_q(fits, real, nz, nw)
    if Aq.shape[0] == 0:
        return PD
    S = scattering(*j_spectral_factor(Aq, Bq, Cq, nz, nw), nz, nw)
    return star(S, PD, nz, nw)


def dg_step(P, K, mu, split, omega, beta, nmeas, ncon, d_order_max, g_order_max, fit_tol, g_fit_tol,
            band=None):
    """The D,G step: D per block fitted to the scalings of the mixed-mu sweep ``mu`` of F_L(P, K) as in
    :func:`replication.robust.dk._dstep`; then, with those rational D-scales, the scaled closed loop
    Nh = D_L F_L(P, K) D_R^-1 / beta on ``omega`` and per frequency the Gh minimising
    sigma-bar((Nh - j Gh) (I + Gh^2)^-1/2) (:func:`optimal_g`: G re-optimised for the fitted D, so
    that D and G fit each other); per real block f with Im f ~ Gh / 2 (:func:`fit_g`), weighted to
    where mu is large, the smallest order within ``g_fit_tol`` (relative RMS) or the best tried.

    Returns
    -------
    (Scalings, phi) : phi (F,) the frequency-wise value of the fitted-D, optimal-G condition.
    """
    from .lti import lft_lower
    dscales = _dstep(mu, split, omega, d_order_max, fit_tol, band)
    plain = Scalings(tuple(dscales), tuple(None for _ in split.blocks), float(beta))
    Nh = freqresp(lft_lower(dg_plant(P, plain, split, nmeas, ncon), K, nmeas, ncon), omega)
    chans = channels(split)
    real_idx = [i for i, b in enumerate(split.blocks) if b.kind == "real"]
    real = [(int(chans[i][0][0]), int(chans[i][1][0])) for i in real_idx]
    gh, phi = optimal_g(Nh, real)
    weight = (mu.upper / np.max(mu.upper)) ** 4 + 1e-3
    gfits = [None] * len(split.blocks)
    for j, i in enumerate(real_idx):
        best = None
        for order in range(g_order_max + 1):
            f = fit_g(omega, gh[j] / 2, order, weight=weight, band=band)
            if best is None or f.rms_error < best.rms_error:
                best = f
            if f.rms_error <= g_fit_tol:
                break
        gfits[i] = best
    return Scalings(tuple(dscales), tuple(gfits), float(beta)), phi


def musyn_mixed(P, nmeas, ncon, blk, omega, max_iter=12, d_order_max=4, g_order_max=4, fit_tol=0.02,
                g_fit_tol=0.05, tol_perf=0.01, verbose=True, hinf_options=None, K0=None, d_band=None,
                mu_method="auto", gamma_backoff=0.01, patience=2):
    """D,G-K iteration: :func:`replication.robust.musyn` with ``mixed=True`` (same parameters; see the
    module docstring for the K-step).

    Per iteration: K-step on :func:`dg_plant` (the first with D = 1, G = 0, beta = 1: plain H-infinity
    synthesis on P), analysis of F_L(P, K) with ``blk`` as given (:func:`replication.robust.dk._analyse`),
    iterate selection as in DK (an unstable F_L(P, K) never counts), then :func:`dg_step` on that iterate
    (or on the best one when it was unstable) at beta = its analysed peak. When an unstable iterate's
    scalings came from the best iterate itself, the next K-step would repeat it exactly (nothing in the
    step is random): the loop stops there with ``stopped`` saying so, not converged.

    Returns
    -------
    MusynResult
        With history columns :data:`HISTORY_COLUMNS` (``gamma`` is the K-step's norm of S * Nh at the level
        ``beta`` of that K-step's scalings: gamma < 1 says the K-step condition holds at beta, and then
        F_L(P, K) is stable; with G != 0 it is not a ratio of levels, since the condition at another level t
        needs Nh and H both scaled by beta / t), ``dscales`` / ``gscales`` per block of the split structure,
        ``beta``.

    Raises
    ------
    ValueError
        For a repeated complex scalar (naming the block), a ``blk`` that does not match P, a bad
        ``g_order_max``.
    HinfError, RuntimeError, DGKError
        If the first K-step fails (later failures keep the best iterate and set ``stopped``);
        RuntimeError also when no iterate stabilises F_L(P, K).
    """
    # the checks of musyn's, for a direct call (helper-11's review)
    if not 0 < tol_perf < 1:
        raise ValueError(f"musyn: tol_perf: expected 0 < tol_perf < 1, got {tol_perf}")
    if not (isinstance(patience, (int, np.integer)) and patience >= 1):
        raise ValueError(f"musyn: patience: expected an integer >= 1, got {patience!r}")
    if not (isinstance(max_iter, (int, np.integer)) and max_iter >= 1):
        raise ValueError(f"musyn: max_iter: expected an integer >= 1 (mixed=True), got {max_iter!r}")
    structure, split_blk, _ = split_structure(blk)
    split = BlockStructure.from_blk(split_blk)
    repeated = len(split.blocks) != len(structure.blocks)
    omega = np.asarray(omega, dtype=float)
    P = control.ss(*ssdata(P))
    nz, nw = P.noutputs - nmeas, P.ninputs - ncon
    if structure.m_shape != (nz, nw):
        raise ValueError(f"musyn: blk describes N of shape {structure.m_shape}, but P has {nz} "
                         f"outputs z and {nw} inputs w")
    if not (isinstance(g_order_max, (int, np.integer)) and g_order_max >= 0):
        raise ValueError(f"musyn: g_order_max: expected an integer >= 0, got {g_order_max!r}")
    scal = identity_scalings(split)
    scal_from = None                          # the iteration whose analysis gave ``scal`` (None: D = 1, G = 0)
    rows, best, t_fit, stopped, converged, idle = [], None, 0.0, "", False, 0
    hinf_opts = {"rtol": 1e-4, "margin": 5e-4, "backoff": gamma_backoff, **(hinf_options or {})}

    def sweep_for_fit(CL, mu):
        # the fit's data: the split structure's (diagonal) scalings; the analysis' own sweep when
        # nothing is repeated
        if not repeated:
            return mu
        return mussv(freqresp(CL, omega), split_blk, lower=False, method=mu_method)

    if verbose:
        print("DG-K ITERATION SUMMARY")
        print(f"{'Iter':>4} {'K-step gamma':>13} {'Peak mu':>10} {'at rad/s':>10} {'D order':>8} "
              f"{'G order':>8} {'K order':>8} {'seconds':>8}", flush=True)
    single = len(structure.blocks) == 1 and not structure.has_real
    if K0 is not None:
        t0 = time.perf_counter()
        K0 = control.ss(*ssdata(K0))
        CL, mu, pk = _analyse(P, K0, nmeas, ncon, blk, omega, mu_method)
        row = dict(iteration=0, gamma=np.nan, peak_mu=pk.upper, peak_omega=pk.frequency, d_order=0,
                   g_order=0, k_order=K0.nstates, beta=np.nan, seconds=time.perf_counter() - t0)
        rows.append(row)
        if verbose:
            print(f"{0:>4d} {'(K0)':>13} {pk.upper:>10.4f} {pk.frequency:>10.4g} {0:>8d} {0:>8d} "
                  f"{K0.nstates:>8d} {row['seconds']:>8.2f}", flush=True)
        if is_stable(CL):
            best = (pk.upper, pk.frequency, K0, CL, mu, scal, 0)
            if not single:
                t1 = time.perf_counter()
                scal, _ = dg_step(P, K0, sweep_for_fit(CL, mu), split, omega, pk.upper, nmeas, ncon,
                                  d_order_max, g_order_max, fit_tol, g_fit_tol, d_band)
                scal_from = 0
                t_fit = time.perf_counter() - t1
    for it in range(1, max_iter + 1):
        t0 = time.perf_counter()
        try:
            PD = dg_plant(P, scal, split, nmeas, ncon)
            hinf = _kstep(PD, nmeas, ncon, hinf_opts)
        except (HinfError, RuntimeError, DGKError) as exc:
            if best is None:
                raise
            stopped = f"iteration {it}: K-step failed ({exc})"
            if verbose:
                print(f"{it:>4d}  stopped, {stopped}", flush=True)
            break
        K = hinf.K
        CL, mu, pk = _analyse(P, K, nmeas, ncon, blk, omega, mu_method)
        stable = is_stable(CL)
        peak, peak_w = (pk.upper, pk.frequency) if stable else (np.inf, np.nan)
        row = dict(iteration=it, gamma=hinf.gamma, peak_mu=peak, peak_omega=peak_w, d_order=scal.d_order,
                   g_order=scal.g_order, k_order=K.nstates, beta=scal.beta,
                   seconds=t_fit + time.perf_counter() - t0)
        rows.append(row)
        if verbose:
            print(f"{it:>4d} {hinf.gamma:>13.4f} {peak:>10.4f} {peak_w:>10.4g} {scal.d_order:>8d} "
                  f"{scal.g_order:>8d} {K.nstates:>8d} {row['seconds']:>8.2f}", flush=True)
        improved = stable and (best is None or peak < best[0] * (1 - tol_perf))
        if improved:
            best = (peak, peak_w, K, CL, mu, scal, it)
        idle = 0 if improved else idle + 1
        if not stable and best is not None and scal_from == best[6]:
            stopped = (f"iteration {it}: F_L(P, K) is unstable, and its scalings came from the best iterate "
                       f"({best[6]}): the next K-step would repeat it")
            if verbose:
                print(f"{it:>4d}  stopped, {stopped}", flush=True)
            break
        if idle >= patience or single:
            converged = best is not None
            break
        if it == max_iter:
            break
        # next scalings from the best iterate's analysis when this one was unstable
        src_K, src_CL, src_mu, src_peak = (K, CL, mu, peak) if stable else (
            (best[2], best[3], best[4], best[0]) if best else (None, None, None, None))

        if src_CL is None:
            stopped = f"iteration {it}: the K-step controller does not stabilise F_L(P, K)"
            break
        t1 = time.perf_counter()
        scal, _ = dg_step(P, src_K, sweep_for_fit(src_CL, src_mu), split, omega, src_peak, nmeas, ncon,
                          d_order_max, g_order_max, fit_tol, g_fit_tol, d_band)
        scal_from = it if stable else best[6]
        t_fit = time.perf_counter() - t1
    if best is None:
        raise RuntimeError("musyn(mixed=True): no iterate stabilises the closed loop")
    peak, peak_w, K, CL, mu, sc, it_best = best
    history = pd.DataFrame(rows, columns=list(HISTORY_COLUMNS))
    return MusynResult(K=K, CL=CL, peak_mu=peak, peak_omega=peak_w, mu=mu, history=history,
                       dscales=sc.dscales, omega=omega, best_iteration=it_best, stopped=stopped,
                       converged=converged, tol_perf=tol_perf, gscales=sc.gfits, beta=sc.beta)
