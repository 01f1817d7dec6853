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


def dscale_blocks(Ms, structure, sweeps=12, max_iter=60, tol=1e-9):
    """D-scaling upper bound for complex structures with scalar D-scalings and any number of blocks,
    vectorised over the frequencies.

    log sigma-bar(X M X^-1) is convex in the log-scalings t (X = diag(e^t_i I) per block, the last
    block's fixed at 1); its gradient is ``||u_i||^2 - ||v_i||^2`` (the top singular vectors restricted
    to block i). The search starts from Osborne's balancing of the block norms of M and descends
    with a backtracking step per frequency. Any X gives a valid bound, so the result is certified
    whatever the convergence: it is sigma-bar(X M X^-1), recomputed by an SVD, for the X returned.

    Returns
    -------
    upper : numpy.ndarray (F,)
    X, G : numpy.ndarray (F, n, n)
        G = 0.
    """
    F, n, _ = Ms.shape
    idx = _block_index(structure)
    if structure.has_real or not structure.diagonal_scalings:
        raise ValueError("dscale_blocks: expected complex blocks with scalar D-scalings")
    k = len(idx)
    if k == 1:
        s = np.linalg.svd(Ms, compute_uv=False)[:, 0]
        return s, np.broadcast_to(np.eye(n), Ms.shape).copy(), np.zeros_like(Ms)
    owner = np.concatenate([np.full(len(ix), i) for i, ix in enumerate(idx)])
    onehot = (owner[None, :] == np.arange(k)[:, None]).astype(float)        # (k, n)
    B2 = np.einsum("ia,fab,jb->fij", onehot, np.abs(Ms) ** 2, onehot)        # block Frobenius norms^2
    off = 1.0 - np.eye(k)
    t = np.zeros((F, k))
    for _ in range(int(sweeps)):                                             # Osborne balancing
        for i in range(k - 1):
            E = np.exp(2.0 * (t[:, :, None] - t[:, None, :])) * B2 * off
            r, c = E[:, i, :].sum(axis=1), E[:, :, i].sum(axis=1)
            ok = (r > 1e-300) & (c > 1e-300)
            t[ok, i] += 0.25 * np.log(c[ok] / r[ok])
        t = np.clip(t - t[:, -1:], -_T_RANGE, _T_RANGE)

    def scaled(tt, sel):
        e = np.exp(tt @ onehot)                                              # (f, n)
        return e[:, :, None] * Ms[sel] / e[:, None, :]

    sel = np.arange(F)
    s, u, v = _top_singular(scaled(t, sel))
    step = np.ones(F)
    for _ in range(int(max_iter)):
        g = (np.abs(u) ** 2 - np.abs(v) ** 2) @ onehot.T                    # (F, k)
        g[:, -1] = 0.0
        act = np.flatnonzero((np.linalg.norm(g, axis=1) > tol) & (step > 1e-8))
        if not act.size:
            break
        trial = np.clip(t[act] - step[act, None] * g[act], -_T_RANGE, _T_RANGE)
        s_new, u_new, v_new = _top_singular(scaled(trial, act))
        better = s_new < s[act] * (1 - 1e-12)
        good, bad = act[better], act[~better]
        t[good], s[good], u[good], v[good] = trial[better], s_new[better], u_new[better], v_new[better]
        step[good] *= 1.5
        step[bad] *= 0.3
    X = np.zeros((F, n, n), dtype=complex)
    X[:, np.arange(n), np.arange(n)] = np.exp(t @ onehot)
    upper = np.linalg.svd(scaled(t, sel), compute_uv=False)[:, 0]
    return upper, X, np.zeros_like(Ms)


def ab13md(Ms, structure):
    """Upper bound by SLICOT AB13MD (Fan-Tits-Doyle), warm-started frequency to frequency.

    Applies to full complex blocks (padded to square) and unrepeated real or complex scalars. With real
    blocks every frequency starts cold: a warm start from another frequency can send AB13MD's
    iteration into a loop that never returns (seen on a 2 x 2 pure-real problem near omega = 0).
    """
    if not structure.ab13md_compatible:
        raise ValueError("ab13md: expected full blocks and unrepeated scalars")
    nblock = np.array([b.size for b in structure.blocks])
    itype = np.array([1 if b.kind == "real" else 2 for b in structure.blocks])
    F, n, _ = Ms.shape
    upper = np.empty(F)
    X = np.zeros((F, n, n), dtype=complex)
    G = np.zeros((F, n, n), dtype=complex)
    x = None
    warm = not structure.has_real
    for k in range(F):
        if n == 1 and itype[0] == 1:
            m = Ms[k, 0, 0]
            real = abs(m.imag) <= 1e-12 * max(abs(m), 1e-300)
            upper[k] = abs(m) if real else 0.0
            X[k] = 1.0
            continue
        try:
            if warm and x is not None:
                bound, d, g, x = slycot.ab13md(Ms[k], nblock, itype, x)
            else:
                bound, d, g, x = slycot.ab13md(Ms[k], nblock, itype)
        except SlycotArithmeticError:  # a warm start from a distant frequency can fail; retry cold
            bound, d, g, x = slycot.ab13md(Ms[k], nblock, itype)
        upper[k] = bound
        X[k] = np.diag(d)
        G[k] = np.diag(g)
    return upper, X, G


def dg_bound(M, X, G):
    """The bound certified by (X, G) for one matrix: sqrt(max(0, lambda_max(H)))
    with H = X^-H (M^H X^H X M + j (G M - M^H G)) X^-1."""
    Xi = np.linalg.inv(X)
    D = np.conj(X.T) @ X
    H = np.conj(Xi.T) @ (np.conj(M.T) @ D @ M + 1j * (G @ M - np.conj(M.T) @ G)) @ Xi
    lam = np.linalg.eigvalsh(0.5 * (H + np.conj(H.T)))[-1]
    return float(np.sqrt(max(lam, 0.0)))




# --- General D/G scaling: the Fan-Tits-Doyle certificate as a generalised eigenvalue problem ---
#
# For M normalised to sigma-bar(M) = 1 (after a block-diagonal balancing), with
# A(D, G) = M^H D M + j (G M - M^H G), the bound is
#
#     upper^2 = min over (D, G) of lambda_max(A(D, G), D)        (largest generalised eigenvalue),
#
# a quasi-convex problem: {(D, G) : b D - A(D, G) > 0} is convex for every b. It is solved by the
# method of centres for generalised eigenvalue problems (Boyd, El Ghaoui, Feron and
# Balakrishnan, Linear Matrix Inequalities in System and Control Theory, 1994, ch. 2): at a feasible
# (D, G) with bound b', aim at b = b' + theta (b_prev - b') and move to the analytic centre of
#
#     b D - A(D, G) > 0,   eps I < D < I,   -gamma D < G < gamma D   (each real block),
#
# by damped Newton steps on the log-det barrier. The last two keep cond(D) <= 1/eps and
# |X^-1 G X^-1| <= gamma (X = D^1/2), so the bound is evaluated to a known accuracy.

_DG_EPS = 1e-8       # lower bound of D (normalised D <= I): cond(D) <= 1e8
_DG_GAMMA = 1e5      # |X^-1 G X^-1| <= gamma for M normalised to sigma-bar(M) = 1
_DG_THETA = 0.3      # method of centres: new target b' + theta (b - b')


def _herm_basis(k):
    """A real basis of the k x k Hermitian matrices (diagonal, then real and imaginary pairs)."""
    out = []
    for a in range(k):
        E = np.zeros((k, k), complex)
        E[a, a] = 1
        out.append(E)
    for a in range(k):
        for b in range(a + 1, k):
            E = np.zeros((k, k), complex)
            E[a, b] = E[b, a] = 1
            out.append(E)
            E = np.zeros((k, k), complex)
            E[a, b], E[b, a] = 1j, -1j
            out.append(E)
    return out


class _DGProblem:
    """Parameterisation y -> (D(y), G(y)) of the scalings that commute with Delta, and the
    log-det barrier of the constraints of the method of centres.

    D: d_i I on full blocks and unrepeated scalars, a full Hermitian D_i on repeated scalars;
    G: gamma times a full Hermitian G_i on real blocks (zero elsewhere).
    """

    def __init__(self, structure):
        n = self.n = structure.n_square
        Ds, Gs, self.local = [], [], []
        for b, s in zip(structure.blocks, structure.slices()):
            k = b.size
            basis = [np.eye(k, dtype=complex)] if (b.kind == "full" or k == 1) else _herm_basis(k)
            gbasis = _herm_basis(k) if b.kind == "real" else []
            first = len(Ds)
            for i, B in enumerate(basis + gbasis):
                E = np.zeros((n, n), complex)
                E[s, s] = B
                is_d = i < len(basis)
                Ds.append(E if is_d else 0 * E)
                Gs.append(0 * E if is_d else _DG_GAMMA * E)
            idx = np.arange(first, len(Ds))
            # local constraints of this block, stacked block-diagonally:
            # D_j - eps I > 0, I - D_j > 0 and, on real blocks, D_j -+ G_j / gamma > 0
            Dl = np.array(basis + [0 * basis[0]] * len(gbasis))
            parts0 = [-_DG_EPS * np.eye(k), np.eye(k)]
            parts = [Dl, -Dl]
            if gbasis:
                Gl = np.array([0 * basis[0]] * len(basis) + gbasis)
                parts0 += [np.zeros((k, k)), np.zeros((k, k))]
                parts += [Dl - Gl, Dl + Gl]
            q = k * len(parts)
            C0 = np.zeros((q, q), complex)
            Ci = np.zeros((len(idx), q, q), complex)
            for r, (P0, P) in enumerate(zip(parts0, parts)):
                C0[r * k:(r + 1) * k, r * k:(r + 1) * k] = P0
                Ci[:, r * k:(r + 1) * k, r * k:(r + 1) * k] = P
            self.local.append((s, idx, len(basis), C0, Ci))
        self.Db, self.Gb = np.array(Ds), np.array(Gs)
        self.m = len(Ds)
        self.g_index = np.flatnonzero(np.any(self.Gb != 0, axis=(1, 2)))
        # the start D = I / 2, G = 0: strictly inside the local constraints
        self.y_start = np.zeros(self.m)
        for s, idx, nd, _, _ in self.local:
            self.y_start[idx[:s.stop - s.start if nd > 1 else 1]] = 0.5

    def DG(self, y):
        return np.tensordot(y, self.Db, 1), np.tensordot(y, self.Gb, 1)

    def prepare(self, M):
        """The basis of A(y) = M^H D(y) M + j (G(y) M - M^H G(y)) for one matrix M."""
        MH = np.conj(M.T)
        return MH @ self.Db @ M + 1j * (self.Gb @ M - MH @ self.Gb)

    def pencil(self, y, Ab):
        """lambda_max(A(y), D(y)), or inf when D(y) is not positive definite."""
        D = np.tensordot(y, self.Db, 1)
        w, U = np.linalg.eigh(D)
        if not w[0] > 0:
            return np.inf
        W = U / np.sqrt(w)
        A = np.tensordot(y, Ab, 1)
        return np.linalg.eigvalsh(np.conj(W.T) @ A @ W)[-1]

    @staticmethod
    def _logdet_terms(C, Ci):
        """-log det C, its gradient -tr(C^-1 C_i) and Hessian tr(C^-1 C_i C^-1 C_j), or None."""
        w, U = np.linalg.eigh(C)
        if not w[0] > 0:
            return None
        W = U / np.sqrt(w)
        S = np.conj(W.T) @ Ci @ W
        Sv = S.reshape(S.shape[0], -1)
        return -np.sum(np.log(w)), -np.einsum("mii->m", S).real, (Sv @ np.conj(Sv.T)).real

    def barrier(self, y, Cb):
        """Barrier of b D(y) - A(y) > 0 (basis Cb = b D_i - A_i) and the local constraints:
        value, gradient, Hessian, or None outside the constraints."""
        C = np.tensordot(y, Cb, 1)
        t = self._logdet_terms(0.5 * (C + np.conj(C.T)), Cb)
        if t is None:
            return None
        val, g, H = t
        for _, idx, _, C0, Ci in self.local:
            t = self._logdet_terms(C0 + np.tensordot(y[idx], Ci, 1), Ci)
            if t is None:
                return None
            val += t[0]
            g[idx] += t[1]
            H[idx[:, None], idx[None, :]] += t[2]
        return val, g, H

    def centre(self, y, b, Ab, max_steps=30, done=0.2):
        """Damped Newton steps towards the analytic centre at target b (y strictly feasible)."""
        Cb = b * self.Db - Ab
        cur = self.barrier(y, Cb)
        for _ in range(max_steps):
            if cur is None:
                break
            val, g, H = cur
            w, V = np.linalg.eigh(H)
            w = np.maximum(w, w[-1] * 1e-14)
            dy = -V @ ((V.T @ g) / w)
            lam = np.sqrt(max(-g @ dy, 0.0))
            t = 1.0 if lam < 0.25 else 1.0 / (1.0 + lam)
            for _ in range(30):          # the damped step is feasible in exact arithmetic; guard rounding
                new = self.barrier(y + t * dy, Cb)
                if new is not None:
                    break
                t *= 0.5
            else:
                break
            y, cur = y + t * dy, new
            if lam < done:
                break
        return y

    def solve(self, M, tol=1e-7, max_outer=200):
        """Method of centres from D = I / 2, G = 0; returns the best y found."""
        Ab = self.prepare(M)
        y = self.y_start
        bp = self.pencil(y, Ab)
        b = bp + 0.5 * max(abs(bp), 1e-12)   # start well inside: a central first target
        best = (bp, y)
        hist = [bp]
        for _ in range(max_outer):
            # stop at b <= 0 (mu = 0 certified), when the target meets the bound, or when eight
            # iterations (of a linearly converging method) gained less than tol
            if bp <= 0 or b - bp <= tol * bp or (len(hist) > 8 and hist[-9] - bp <= tol * bp):
                break
            b = bp + _DG_THETA * (b - bp)
            y = self.centre(y, b, Ab)
            bp = self.pencil(y, Ab)
            if bp < best[0]:
                best = (bp, y)
            elif bp >= b:                # no progress (rounding): stop
                break
            hist.append(best[0])
        return best[1]

    def certificate(self, y, M):
        """(beta^2, X, G): the bound certified by y for the normalised M, with a rounding margin.

        X = D^1/2 blockwise and Gh = X^-1 G X^-1 are computed first; the bound is then
        lambda_max(A^H A + j (Gh A - A^H Gh)), A = X M X^-1, plus a bound on the rounding error of
        that evaluation, so that the returned X and G = X Gh X certify the returned beta.
        """
        n = self.n
        D, G = self.DG(y)
        X = np.zeros((n, n), complex)
        Xi = np.zeros((n, n), complex)
        for s, _, _, _, _ in self.local:
            w, U = np.linalg.eigh(0.5 * (D[s, s] + np.conj(D[s, s].T)))
            w = np.maximum(w, np.finfo(float).tiny)
            X[s, s] = (U * np.sqrt(w)) @ np.conj(U.T)
            Xi[s, s] = (U / np.sqrt(w)) @ np.conj(U.T)
        Gh = Xi @ G @ Xi
        Gh = 0.5 * (Gh + np.conj(Gh.T))
        A = X @ M @ Xi
        AH = np.conj(A.T)
        H = AH @ A + 1j * (Gh @ A - AH @ Gh)
        H = 0.5 * (H + np.conj(H.T))
        lam = np.linalg.eigvalsh(H)[-1]
        eps = np.finfo(float).eps
        # rounding: A = X M X^-1 (and X^-1 not being exactly the inverse of X), then H, then eigvalsh
        errA = 4 * n * eps * np.linalg.norm(np.abs(X) @ np.abs(M) @ np.abs(Xi), 2)
        nA, nG = np.linalg.norm(A, 2), np.linalg.norm(Gh, 2)
        errH = (2 * nA + errA + 2 * nG) * errA + 4 * n * eps * (nA ** 2 + 2 * nG * nA)
        return lam + 2 * errH, X, X @ Gh @ X


def _balance(M, structure, sweeps=8):
    """Block scalars t (per index) with diag(t) M diag(t)^-1 Osborne-balanced in block norms."""
    sl = structure.slices()
    nb = len(sl)
    N = np.array([[np.linalg.norm(M[a, b]) if i != j else 0.0 for j, b in enumerate(sl)]
                  for i, a in enumerate(sl)]) ** 2
    d = np.ones(nb)
    for _ in range(sweeps):
        for i in range(nb):
            row = np.sum(N[i] / d ** 2)
            col = np.sum(N[:, i] * d ** 2)
            if row > 0 and col > 0:
                d[i] = (col / row) ** 0.25
    d = np.clip(d / d[-1], 1e-30, 1e30)
    t = np.ones(structure.n_square)
    for di, s in zip(d, sl):
        t[s] = di
    return t


def dg_scaling(Ms, structure, tol=1e-7, max_outer=200):
    """General D/G-scaling upper bound (Fan-Tits-Doyle), any structure.

    Scalings: D_i = d_i I on full blocks and unrepeated scalars, a full Hermitian positive
    definite D_i on repeated scalars (real or complex), a full Hermitian G_i on real blocks.
    At each frequency M is balanced by block scalars and normalised to sigma-bar = 1, and the
    generalised eigenvalue problem min lambda_max(M^H D M + j (G M - M^H G), D) is solved by
    the method of centres (quasi-convex: no local minima) to a relative precision of about
    ``tol`` in upper^2. The bound returned is the one certified by the returned (X, G),
    including a bound on the rounding error of its evaluation: an upper bound of mu whatever
    the iteration reached.
    """
    F, n, _ = Ms.shape
    prob = _DGProblem(structure)
    upper = np.empty(F)
    Xs = np.zeros((F, n, n), dtype=complex)
    Gs = np.zeros((F, n, n), dtype=complex)
    for k in range(F):
        t = _balance(Ms[k], structure)
        Mb = Ms[k] * t[:, None] / t[None, :]
        scale = np.linalg.norm(Mb, 2)
        if not (scale > 0 and np.isfinite(scale)):
            upper[k] = 0.0 if scale == 0 else np.inf
            Xs[k], Gs[k] = np.eye(n), 0
            continue
        Mn = Mb / scale
        y = prob.solve(Mn, tol=tol, max_outer=max_outer)
        b2, X, G = prob.certificate(y, Mn)
        if b2 < 1e-6:
            # near mu = 0 the rounding margin (proportional to |G|) dominates; a smaller G
            # may certify less
            for c in (0.3, 0.1, 0.03, 0.01):
                yc = y.copy()
                yc[prob.g_index] *= c
                cand = prob.certificate(yc, Mn)
                if cand[0] < b2:
                    b2, X, G = cand
        upper[k] = scale * np.sqrt(max(b2, 0.0))
        # back to the unbalanced M: X -> X diag(t), G -> scale diag(t) G diag(t)
        Xs[k] = X * t[None, :]
        Gs[k] = scale * G * t[:, None] * t[None, :]
    return upper, Xs, Gs
