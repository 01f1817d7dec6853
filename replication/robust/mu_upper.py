"""Upper bounds of the structured singular value (App. B of the paper).

All functions take a stack of padded square matrices ``Ms`` shaped (F, n, n)
and a :class:`~replication.robust.structure.BlockStructure` whose full blocks
are square, and return ``(upper, X, G)``: the bounds (F,), the scalings X
(F, n, n) and G (F, n, n) of the certificate

    M^H X^H X M + j (G M - M^H G) - upper^2 X^H X  <=  0      (Fan, Tits, Doyle 1991),

which for G = 0 reads sigma-bar(X M X^-1) <= upper. X commutes with Delta
(a positive scalar times I on a full block, any invertible matrix on a repeated
scalar block); G is Hermitian and non-zero only on real blocks.
"""

import numpy as np
import slycot
from slycot.exceptions import SlycotArithmeticError
from scipy.optimize import minimize

_T_RANGE = 30.0  # |log scaling| searched by the two-block D-scaling


def _block_index(structure):
    return [np.arange(s.start, s.stop) for s in structure.slices()]


def _top_singular(A):
    """sigma-bar and its unit singular vectors u, v of a stack (F, n, n) via eigh of A^H A."""
    H = np.conj(np.swapaxes(A, -1, -2)) @ A
    w, V = np.linalg.eigh(H)
    v = V[..., -1]
    s = np.sqrt(np.maximum(w[..., -1], 0.0))
    Av = np.einsum("fij,fj->fi", A, v)
    u = Av / np.where(s > 0, s, 1.0)[:, None]
    return s, u, v


def dscale_complex(Ms, structure, max_iter=60, tol=1e-10):
    """D-scaling upper bound for complex structures with at most two scaling blocks.

    With one block the bound is sigma-bar(M). With two, X = diag(e^t I, I) and
    log sigma-bar(X M X^-1) is convex in t (Sezginer and Overton 1990); its
    subgradient ||u_1||^2 - ||v_1||^2 (top singular vectors restricted to block 1)
    changes sign at the minimum, which a safeguarded regula falsi (Illinois)
    finds for every frequency at once.

    Returns
    -------
    upper : numpy.ndarray (F,)
    X, G : numpy.ndarray (F, n, n)
    """
    F, n, _ = Ms.shape
    idx = _block_index(structure)
    if len(idx) > 2 or structure.has_real or not structure.diagonal_scalings:
        raise ValueError("dscale_complex: expected at most two complex blocks with scalar D-scalings")
    if len(idx) == 1:
        s = np.linalg.svd(Ms, compute_uv=False)[:, 0]
        return s, np.broadcast_to(np.eye(n), Ms.shape).copy(), np.zeros_like(Ms)
    i1, i2 = idx
    mask = np.zeros(n)
    mask[i1] = 1.0

    def evaluate(t, sel):
        """sigma-bar and subgradient at scalings t for the frequencies ``sel``."""
        e = np.exp(t)[:, None, None]
        A = Ms[sel]
        A[:, i1[:, None], i2] *= e
        A[:, i2[:, None], i1] /= e
        s, u, v = _top_singular(A)
        g = np.sum(mask * np.abs(u) ** 2, axis=1) - np.sum(mask * np.abs(v) ** 2, axis=1)
        return s, g

    # Start from the balance of the off-diagonal block norms.
    n12 = np.linalg.norm(Ms[:, i1[:, None], i2], axis=(1, 2))
    n21 = np.linalg.norm(Ms[:, i2[:, None], i1], axis=(1, 2))
    tiny = 1e-300
    t0 = np.clip(0.5 * np.log((n21 + tiny) / (n12 + tiny)), -_T_RANGE, _T_RANGE)
    everything = np.arange(F)
    s0, g0 = evaluate(t0, everything)
    best_s, best_t = s0.copy(), t0.copy()
    # Bracket: g is non-decreasing in t; find lo with g <= 0 and hi with g >= 0.
    lo, hi = t0.copy(), t0.copy()
    glo, ghi = g0.copy(), g0.copy()
    step = np.ones(F)

    def record(sel, s_new, t_new):
        better = s_new < best_s[sel]
        best_s[sel[better]] = s_new[better]
        best_t[sel[better]] = t_new[better]

    for _ in range(8):
        need_lo = np.flatnonzero(glo > 0)
        need_hi = np.flatnonzero(ghi < 0)
        if not (need_lo.size or need_hi.size):
            break
        if need_lo.size:
            lo[need_lo] = np.clip(lo[need_lo] - step[need_lo], -_T_RANGE, _T_RANGE)
            s_new, glo[need_lo] = evaluate(lo[need_lo], need_lo)
            record(need_lo, s_new, lo[need_lo])
        if need_hi.size:
            hi[need_hi] = np.clip(hi[need_hi] + step[need_hi], -_T_RANGE, _T_RANGE)
            s_new, ghi[need_hi] = evaluate(hi[need_hi], need_hi)
            record(need_hi, s_new, hi[need_hi])
        step *= 3.0
    side = np.zeros(F)
    for _ in range(max_iter):
        act = np.flatnonzero((hi - lo > tol * (1 + np.abs(lo))) & (glo < 0) & (ghi > 0))
        if not act.size:
            break
        l, h, gl, gh = lo[act], hi[act], glo[act], ghi[act]
        t = l - gl * (h - l) / (gh - gl)
        t = np.where((t <= l) | (t >= h) | ~np.isfinite(t), 0.5 * (l + h), t)
        s, g = evaluate(t, act)
        record(act, s, t)
        left, right = g <= 0, g > 0
        sd = side[act]
        # Illinois: halve the retained end's value when the same side moves twice.
        glo[act] = np.where(right & (sd == 1), 0.5 * gl, gl)
        ghi[act] = np.where(left & (sd == -1), 0.5 * gh, gh)
        lo[act[left]], glo[act[left]] = t[left], g[left]
        hi[act[right]], ghi[act[right]] = t[right], g[right]
        side[act] = np.where(left, -1, 1)
    X = np.broadcast_to(np.eye(n), Ms.shape).copy()
    X[:, i1, i1] = np.exp(best_t)[:, None]
    return best_s, X, np.zeros_like(Ms)


def ab13md(Ms, structure):
    """Upper bound by SLICOT AB13MD (Fan-Tits-Doyle), warm-started frequency to frequency.

    Applies to square full complex blocks and unrepeated real or complex scalars.
    """
    if not structure.ab13md_compatible:
        raise ValueError("ab13md: expected square full blocks and unrepeated scalars")
    nblock = np.array([b.size for b in structure.blocks])
    itype = np.array([1 if b.kind == "real" else 2 for b in structure.blocks])
    F, n, _ = Ms.shape
    upper = np.empty(F)
    X = np.zeros((F, n, n), dtype=complex)
    G = np.zeros((F, n, n), dtype=complex)
    x = None
    for k in range(F):
        if n == 1 and itype[0] == 1:
            m = Ms[k, 0, 0]
            real = abs(m.imag) <= 1e-12 * max(abs(m), 1e-300)
            upper[k] = abs(m) if real else 0.0
            X[k] = 1.0
            continue
        try:
            bound, d, g, x = slycot.ab13md(Ms[k], nblock, itype, x)
        except SlycotArithmeticError:  # a warm start from a distant frequency can fail; retry cold
            bound, d, g, x = slycot.ab13md(Ms[k], nblock, itype)
        upper[k] = bound
        X[k] = np.diag(d)
        G[k] = np.diag(g)
    return upper, X, G


def _dg_layout(structure):
    """Parameter layout of (X, G) for :func:`dg_scaling`."""
    layout = []
    for i, (b, s) in enumerate(zip(structure.blocks, structure.slices())):
        k = b.size
        fixed = i == len(structure.blocks) - 1  # the bound is invariant to scaling X
        if b.kind == "full" or k == 1:
            layout.append(("xs", s, 0 if fixed else 1))
        else:
            # lower-triangular X_i: k log-diagonal entries, k(k-1)/2 complex below
            layout.append(("xm", s, k + k * (k - 1)))
        if b.kind == "real":
            layout.append(("g", s, k * k))
    return layout


_LOG_LIMIT = 25.0   # |log| of the X entries
_G_LIMIT = 1e6      # |G| entries


def _build(params, layout, n):
    X = np.eye(n, dtype=complex)
    G = np.zeros((n, n), dtype=complex)
    p = 0
    for kind, s, count in layout:
        k = s.stop - s.start
        chunk = params[p:p + count]
        chunk = np.clip(chunk, -_LOG_LIMIT, _LOG_LIMIT) if kind != "g" else np.clip(chunk, -_G_LIMIT, _G_LIMIT)
        p += count
        if kind == "xs":
            X[s, s] = np.exp(chunk[0]) * np.eye(k) if count else np.eye(k)
        elif kind == "xm":
            L = np.diag(np.exp(chunk[:k])).astype(complex)
            off = chunk[k:]
            il = np.tril_indices(k, -1)
            L[il] = off[: len(il[0])] + 1j * off[len(il[0]):]
            X[s, s] = L
        else:
            Gi = np.diag(chunk[:k]).astype(complex)
            off = chunk[k:]
            iu = np.triu_indices(k, 1)
            Gi[iu] = off[: len(iu[0])] + 1j * off[len(iu[0]):]
            Gi = Gi + np.conj(np.triu(Gi, 1)).T
            G[s, s] = Gi
    return X, G


def dg_bound(M, X, G):
    """The bound certified by (X, G) for one matrix: sqrt(max(0, lambda_max(H)))
    with H = X^-H (M^H X^H X M + j (G M - M^H G)) X^-1."""
    Xi = np.linalg.inv(X)
    D = np.conj(X.T) @ X
    H = np.conj(Xi.T) @ (np.conj(M.T) @ D @ M + 1j * (G @ M - np.conj(M.T) @ G)) @ Xi
    lam = np.linalg.eigvalsh(0.5 * (H + np.conj(H.T)))[-1]
    return float(np.sqrt(max(lam, 0.0)))


def dg_scaling(Ms, structure, max_iter=200):
    """General D/G-scaling upper bound (Fan-Tits-Doyle) by direct optimisation.

    Handles any structure: repeated complex or real scalars (a full invertible
    X_i per block, parameterised as lower triangular with positive diagonal),
    real blocks (Hermitian G_i), full blocks (x_i I). Minimises
    lambda_max(H(X, G)) with BFGS then Nelder-Mead, warm-started from the
    previous frequency. Every (X, G) certifies its bound, so the result is an
    upper bound whatever the optimiser reaches.
    """
    F, n, _ = Ms.shape
    layout = _dg_layout(structure)
    n_par = sum(c for _, _, c in layout)
    upper = np.empty(F)
    Xs = np.zeros((F, n, n), dtype=complex)
    Gs = np.zeros((F, n, n), dtype=complex)
    p0 = np.zeros(n_par)
    for k in range(F):
        M = Ms[k]

        def f(p):
            X, G = _build(p, layout, n)
            try:
                Xi = np.linalg.inv(X)
            except np.linalg.LinAlgError:
                return np.inf
            with np.errstate(over="ignore", invalid="ignore"):
                D = np.conj(X.T) @ X
                H = np.conj(Xi.T) @ (np.conj(M.T) @ D @ M + 1j * (G @ M - np.conj(M.T) @ G)) @ Xi
                H = 0.5 * (H + np.conj(H.T))
            if not np.all(np.isfinite(H)):
                return np.inf
            return np.linalg.eigvalsh(H)[-1]

        best = None
        for start in ([p0, np.zeros(n_par)] if k else [np.zeros(n_par)]):
            if n_par == 0:
                res_x = start
            else:
                r = minimize(f, start, method="BFGS", options={"maxiter": max_iter, "gtol": 1e-9})
                r2 = minimize(f, r.x, method="Nelder-Mead",
                              options={"maxiter": 100 * n_par, "xatol": 1e-10, "fatol": 1e-12})
                res_x = r2.x if r2.fun <= r.fun else r.x
            val = f(res_x)
            if best is None or val < best[0]:
                best = (val, res_x)
        p0 = best[1]
        X, G = _build(p0, layout, n)
        upper[k] = dg_bound(M, X, G)
        Xs[k], Gs[k] = X, G
    return upper, Xs, Gs
