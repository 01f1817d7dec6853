"""Branch and bound over the parameter box: certify robust stability where the mixed-mu bound of
the whole box is too conservative.

The mixed-mu upper bound of a real parametric LFT can lie far above real mu (next to lightly
damped poles, by orders of magnitude). Splitting the box tightens it: on a sub-box with centre c
and half-widths r (normalised units), delta = c + r delta' and the LFT re-centred at c,

    M_c = F_u(M, diag(c)) with its Delta channels scaled by r,

is analysed with delta' in the unit box. The box is stable when every leaf is: its centre is
stable and sup_omega mu_upper(M_c,11(j omega)) < 1. A child's perturbations are a subset of its
parent's, so at a frequency where the parent is certified the child is too: children are
swept only where their parent was not.
"""

from dataclasses import dataclass

import numpy as np

from .lti import stability_class
from .mu import mussv


@dataclass(frozen=True)
class BoxCertificate:
    """Result of :func:`certify_box`.

    Attributes
    ----------
    certified : bool
        Every parameter set within ``k`` times the declared half-ranges gives a stable system.
    k : float
        Size of the box analysed (normalised units).
    boxes : int
        Sub-boxes analysed.
    leaves : int
        Sub-boxes certified (when ``certified``, they tile the box).
    worst : float
        Largest mu upper bound among the sub-boxes left uncertified (0 when certified).
    unstable_centre : numpy.ndarray or None
        Normalised deltas of a sub-box centre found unstable (a destabilising point inside the box).
    evaluations : int
        mu upper bounds evaluated (frequencies times sub-boxes).
    leaf_max : float
        Largest mu upper bound of a certified sub-box (< 1).
    """

    certified: bool
    k: float
    boxes: int
    leaves: int
    worst: float
    unstable_centre: object
    evaluations: int
    leaf_max: float = 0.0


def _recentre(M, k, counts, c, r):
    """(A, B, C, D) of the Delta part of F_u(M, diag(c)) with the channels scaled by r."""
    cc, rr = np.repeat(c, counts), np.repeat(r, counts)
    A, Bw, Cz, Dzw = M.a, M.b[:, :k], M.c[:k], M.d[:k, :k]
    Dc = np.diag(cc)
    E = np.eye(k) - Dzw @ Dc
    if np.linalg.cond(E) > 1e12:
        return None
    Ei = np.linalg.inv(E)
    A2 = A + Bw @ Dc @ Ei @ Cz
    B2 = Bw @ (Dc @ Ei @ Dzw + np.eye(k))
    C2 = rr[:, None] * (Ei @ Cz)
    D2 = rr[:, None] * (Ei @ Dzw)
    return A2, B2, C2, D2


def _response(sys, omega):
    """(k, k, F) frequency response; omega = inf gives D."""
    A, B, C, D = sys
    n = A.shape[0]
    out = np.empty((C.shape[0], B.shape[1], len(omega)), dtype=complex)
    for i, w in enumerate(omega):
        if np.isinf(w):
            out[:, :, i] = D
        else:
            out[:, :, i] = C @ np.linalg.solve(1j * w * np.eye(n) - A, B) + D if n else D
    return out


def _sweep(sys, omega, blk):
    return np.asarray(mussv(_response(sys, omega), blk, method="ab13md", lower=False).upper, dtype=float)


def _refine(sys, omega, ub, blk, rounds=3, m=7):
    """Zoom around the largest value: more frequencies and their bounds."""
    ws, us = list(omega), list(ub)
    finite = np.isfinite(omega)
    if not np.any(finite):
        return np.asarray(ws), np.asarray(us)
    order = np.argsort(omega)
    w_sorted, u_sorted = omega[order], ub[order]
    j = int(np.argmax(np.where(np.isfinite(w_sorted), u_sorted, -np.inf)))
    lo = w_sorted[j - 1] if j > 0 else w_sorted[j] * 0.5
    hi = w_sorted[j + 1] if j + 1 < len(w_sorted) and np.isfinite(w_sorted[j + 1]) else w_sorted[j] * 2
    lo = max(lo, w_sorted[j] * 1e-3) if w_sorted[j] > 0 else 0.0
    for _ in range(rounds):
        if hi <= lo:
            break
        pts = np.linspace(lo, hi, m)
        vals = _sweep(sys, pts, blk)
        ws += list(pts)
        us += list(vals)
        b = int(np.argmax(vals))
        lo, hi = pts[max(b - 1, 0)], pts[min(b + 1, m - 1)]
    return np.asarray(ws), np.asarray(us)


def _band(omega, ub, densify_below=24):
    """Every frequency where the bound is not below 1, with its grid neighbours (never fewer: a
    child is swept wherever its parent is uncertified), and the midpoints between them while
    there are fewer than ``densify_below``."""
    order = np.argsort(omega)
    w, u = omega[order], ub[order]
    bad = u >= 1.0
    keep = bad.copy()
    keep[1:] |= bad[:-1]
    keep[:-1] |= bad[1:]
    sel = w[keep]
    # densify each run of kept points
    out = [x for x in sel if not np.isfinite(x)]
    fin = np.sort(sel[np.isfinite(sel)])
    if fin.size:
        out += list(fin)
        for a, b in zip(fin[:-1], fin[1:]) if fin.size < densify_below else ():
            if b > a:
                out.append(0.5 * (a + b))
    return np.unique(np.asarray(out, dtype=float))


def certify_box(U, k=1.0, omega=None, max_boxes=64):
    """Certify that every parameter set within ``k`` times the declared half-ranges is stable.

    Parameters
    ----------
    U : replication.robust.Uncertain
        A dynamic uncertain system.
    k : float
        Box size (normalised; 1 = the declared ranges).
    omega : array_like, optional
        Starting frequencies [rad/s] (default 200 log points around the poles); omega = 0, inf and
        the poles' frequencies are always added.
    max_boxes : int
        Sub-boxes analysed at most.

    Returns
    -------
    BoxCertificate

    Notes
    -----
    The split parameter of a sub-box is the one whose halving lowers the bound most at the
    sub-box's worst frequency. Like every mu peak here, the supremum over omega rests on a
    grid refined around its maxima (:func:`replication.robust.mu_peak` does the same).
    """
    counts = [kk for _, kk in U.blocks]
    p, nw = len(counts), U.nw
    blk = [[-1, 0]] * nw
    M = U.M
    A = M.a
    poles = np.linalg.eigvals(A) if A.size else np.zeros(0)
    if omega is None:
        mag = np.abs(poles[np.abs(poles) > 0])
        lo, hi = (mag.min() / 100, mag.max() * 100) if mag.size else (1e-3, 1e3)
        omega = np.logspace(np.log10(lo), np.log10(hi), 200)
    base = np.unique(np.r_[0.0, np.asarray(omega, dtype=float), np.abs(poles.imag[poles.imag > 0]), np.inf])
    queue = [(np.zeros(p), np.full(p, float(k)), base)]
    boxes = leaves = evaluations = 0
    worst = leaf_max = 0.0
    while queue:
        if boxes >= max_boxes:
            return BoxCertificate(False, float(k), boxes, leaves, float(max(worst, 1.0)), None, evaluations, leaf_max)
        c, r, band = queue.pop(0)
        boxes += 1
        sysc = _recentre(M, nw, counts, c, r)
        if sysc is None:
            return BoxCertificate(False, float(k), boxes, leaves, np.inf, c, evaluations, leaf_max)
        pc = np.linalg.eigvals(sysc[0]) if sysc[0].size else np.zeros(0)
        if stability_class(pc) != "stable":
            return BoxCertificate(False, float(k), boxes, leaves, np.inf, c, evaluations, leaf_max)
        w = np.unique(np.r_[band, np.abs(pc.imag[(pc.imag > 0) & (np.abs(pc.imag) >= np.min(band[np.isfinite(band)],
                                                                                               initial=0) * 0.9)
                                                 & (np.abs(pc.imag) <= np.max(band[np.isfinite(band)],
                                                                               initial=0) * 1.1)])])
        ub = _sweep(sysc, w, blk)
        w, ub = _refine(sysc, w, ub, blk)
        evaluations += w.size
        top = float(ub.max())
        if top < 1.0:
            leaves += 1
            leaf_max = max(leaf_max, top)
            continue
        # split where halving helps most at the worst frequency
        wk = w[int(np.argmax(ub))]
        trial = []
        for i in range(p):
            r2 = r.copy()
            r2[i] *= 0.5
            s2 = _recentre(M, nw, counts, c, r2)
            trial.append(_sweep(s2, np.array([wk]), blk)[0] if s2 is not None else np.inf)
        evaluations += p
        i = int(np.argmin(trial))
        child_band = _band(w, ub)
        for sgn in (-1.0, 1.0):
            c2, r2 = c.copy(), r.copy()
            r2[i] *= 0.5
            c2[i] += sgn * r2[i]
            queue.append((c2, r2, child_band))
        worst = max(worst, top)
    return BoxCertificate(True, float(k), boxes, leaves, 0.0, None, evaluations, leaf_max)
