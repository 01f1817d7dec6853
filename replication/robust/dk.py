"""``musyn``: mu-synthesis by DK-iteration.

Each iteration: K-step (H-infinity synthesis on the D-scaled plant), mu
analysis of the unscaled closed loop N = F_L(P, K) on a frequency grid,
D-scale fit (stable, minimum-phase, biproper, order chosen by fit quality),
new scaled plant. The loop stops when the peak of the mu upper bound stops
improving by more than a relative tolerance (MATLAB's ``TolPerf``) and returns the best
iterate; an iterate counts as better only when its peak is lower by more than that tolerance,
so a difference that rounding could reverse never decides which controller is kept, and the
loop has converged when ``patience`` iterations in a row bring no such improvement.
"""

import time
from dataclasses import dataclass

import control
import numpy as np
import pandas as pd

from .fitmag import fit_magnitude
from .hinf import HinfError, hinfsyn
from .lti import is_stable, freqresp, lft_lower, ssdata
from .mu import mussv
from .peak import mu_peak
from .structure import BlockStructure

HISTORY_COLUMNS = ("iteration", "gamma", "peak_mu", "peak_omega", "d_order", "k_order", "seconds")


@dataclass(frozen=True)
class MusynResult:
    """Result of :func:`musyn`.

    Attributes
    ----------
    K : control.StateSpace
        Best controller found (u = K y).
    CL : control.StateSpace
        F_L(P, K).
    peak_mu : float
        Peak over omega in [0, inf) of the mu upper bound of CL (:func:`replication.robust.peak.mu_peak`,
        refined from ``omega``; never below the sweep's maximum).
    peak_omega : float
        Where ``peak_mu`` is attained [rad/s].
    mu : replication.robust.MuResult
        The mu sweep of CL on ``omega``.
    history : pandas.DataFrame
        One row per iteration: ``iteration, gamma, peak_mu, peak_omega,
        d_order, k_order, seconds``.
    dscales : tuple of control.TransferFunction
        The D-scales used for the best controller (one per block, last = 1).
    omega : numpy.ndarray
    best_iteration : int
    stopped : str
        Why the loop ended early (a failed K-step on a D-scaled plant), or "".
    converged : bool
        Whether the iteration stopped at a stationary point: ``patience`` iterations in a row lowered
        the best peak by at most ``tol_perf`` (or the structure has one block, where the K-step is the
        answer). False when it stopped at ``max_iter`` or on a failed K-step before that.
    tol_perf : float
        The relative tolerance of the iterate comparison.
    gscales : tuple or None
        ``mixed=True`` only: the G fits used for the best controller (one
        :class:`replication.robust.dgk.GFit` per block of the split structure, None on complex
        blocks, and all None for the first K-step, where G = 0); None with ``mixed=False``.
    beta : float
        ``mixed=True`` only: the level the G scalings of the best controller's K-step were normalised
        at (NaN otherwise).
    """

    K: control.StateSpace
    CL: control.StateSpace
    peak_mu: float
    peak_omega: float
    mu: object
    history: pd.DataFrame
    dscales: tuple
    omega: np.ndarray
    best_iteration: int
    stopped: str = ""
    converged: bool = False
    tol_perf: float = 0.01
    gscales: tuple = None
    beta: float = float("nan")


def _diag(systems):
    """Block-diagonal state space of SISO systems."""
    out = None
    for s in systems:
        s = control.ss(s)
        out = s if out is None else control.append(out, s)
    return out


def _scaled_plant(P, dscales, structure, nmeas, ncon):
    """diag(D_L, I) P diag(D_R^-1, I): D_L repeats d_i on block i's z rows (cols of
    Delta_i), D_R on its w columns (rows of Delta_i)."""
    left = [d for d, b in zip(dscales, structure.blocks) for _ in range(b.cols)]
    right = [1 / d for d, b in zip(dscales, structure.blocks) for _ in range(b.rows)]
    one = control.tf([1.0], [1.0])
    L = _diag(left + [one] * nmeas)
    R = _diag(right + [one] * ncon)
    PD = L * P * R
    return control.ss(*ssdata(PD))


def _block_scalings(mu, structure):
    """d_i(omega) / d_last(omega) from the certificate scalings of a mu sweep."""
    X = mu.D                                    # (n, n, F) padded square
    d = np.array([np.abs(X[s.start, s.start, :]) for s in structure.slices()])
    return d / d[-1]


def _dstep(mu, structure, omega, d_order_max, fit_tol, band=None):
    """D-step: fit the scalings of a closed loop's mu sweep, weighted to where mu is large; the
    smallest order within ``fit_tol`` decades (or the best tried). Returns one TF per block, last 1."""
    one = control.tf([1.0], [1.0])
    d = _block_scalings(mu, structure)
    # (normalised to the sweep's own maximum: the refined peak may lie off the D-fit grid, e.g. at 0)
    weight = (mu.upper / np.max(mu.upper)) ** 4 + 1e-3
    new = []
    for i in range(len(structure.blocks) - 1):
        fit = None
        for order in range(d_order_max + 1):
            f = fit_magnitude(omega, d[i], order, weight=weight, band=band)
            err = np.log10(np.abs(freqresp(f.W, omega)[0, 0])) - np.log10(d[i])
            f_err = float(np.sqrt(np.average(err ** 2, weights=weight)))
            if fit is None or f_err < fit[1]:
                fit = (f, f_err)
            if f_err <= fit_tol:
                break
        new.append(fit[0].W)
    return new + [one]


def _analyse(P, K, nmeas, ncon, blk, omega, method="auto"):
    """(CL, mu sweep, MuPeak) of F_L(P, K)."""
    CL = lft_lower(P, K, nmeas, ncon)
    mu = mussv(freqresp(CL, omega), blk, lower=False, method=method)
    if is_stable(CL):
        pk = mu_peak(CL, blk, omega=omega, lower=False, method=method)
    else:
        # poles on the axis to rounding (a mode of P that K can neither move nor see): the peak of the
        # frequency response, zoomed around every pole frequency too
        pk = mu_peak(lambda w, CL=CL: freqresp(CL, w), blk, omega=omega, poles=np.linalg.eigvals(CL.A),
                     lower=False, method=method)
    return CL, mu, pk


#: Back-offs (multiples of ``gamma_backoff``) a K-step tries in turn when SB10FD's controller does not
#: verify next to the optimum (capped at 1: twice the optimum).
BACKOFF_STEPS = (1.0, 5.0, 25.0)


def _kstep(PD, nmeas, ncon, opts):
    """:func:`hinfsyn` at the back-off of ``opts``; if no controller verifies within 0.2 % of it
    (RuntimeError: SB10FD's near-optimal controllers are ill-conditioned), at 5 and 25 times that
    back-off. An infeasible or ill-posed problem (HinfError) is not retried."""
    base = opts.get("backoff", 0.0)
    steps = [min(1.0, base * f) for f in BACKOFF_STEPS] if base > 0 else [0.0]
    for k, b in enumerate(dict.fromkeys(steps)):
        try:
            return hinfsyn(PD, nmeas, ncon, **{**opts, "backoff": b})
        except RuntimeError:
            if k == len(dict.fromkeys(steps)) - 1:
                raise


def musyn(P, nmeas, ncon, blk, omega, max_iter=12, d_order_max=4, fit_tol=0.02, tol_perf=0.01,
          verbose=True, hinf_options=None, K0=None, d_band=None, mu_method="auto", gamma_backoff=0.01,
          patience=2, mixed=False, g_order_max=4, g_fit_tol=0.05):
    """Mu-synthesis by DK-iteration, like MATLAB's ``musyn``.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant, inputs [w; u], outputs [z; y]; the closed loop
        N = F_L(P, K) maps w -> z with w = Delta z.
    nmeas, ncon : int
    blk : array_like
        MATLAB BlockStructure of Delta (uncertainty and performance blocks, in
        the order of N's inputs and outputs). Full blocks and unrepeated scalars;
        real scalars are scaled like complex ones in the K-step (``mixed=False``; with ``mixed=True``
        real scalars may be repeated and get G scalings, see ``mixed``).
    omega : array_like
        Grid [rad/s] for mu analysis and D-fits; resolve the resonances.
    max_iter : int
    d_order_max : int
        Highest D-scale order tried; the smallest order whose fit is within
        ``fit_tol`` decades (max over omega, weighted to the mu peak) is used.
    tol_perf : float
        Relative tolerance of the iterate comparison (MATLAB ``musyn``'s TolPerf, default 0.01): an
        iterate replaces the best one only when its peak mu is below (1 - tol_perf) times the best's;
        otherwise the earlier iterate is kept (a tie goes to the earlier, and so usually lower-order,
        controller). 0 < tol_perf < 1.
    patience : int
        Converged when this many iterations in a row do not improve on the best (default 2: one
        iteration's D-scales can be poor and the next recover); at least 1.
    gamma_backoff : float
        Each K-step designs at (1 + gamma_backoff) times the optimal gamma of the D-scaled plant
        (:func:`replication.robust.hinfsyn`'s ``backoff``; default 0.01, MATLAB ``hinfsyn``'s default
        relative tolerance): the near-optimal central controller is decided by rounding, one percent
        above the optimum it is a continuous function of the data. When no controller verifies there,
        the K-step tries 5 and 25 times that back-off (:data:`BACKOFF_STEPS`) before it fails.
    verbose : bool
        Print one line per iteration.
    hinf_options : dict, optional
        Passed to :func:`replication.robust.hinfsyn` (default: gamma bracket
        rtol 1e-4 and verified-norm step 5e-4: each K-step designs at the bracket's
        feasible end times (1 + ``gamma_backoff``) and steps up by 0.05 % only until its AB13DD
        norm verifies).
    d_band : tuple of float, optional
        (lo, hi) [rad/s] band for the D-scales' poles and zeros (default: that of
        :func:`replication.robust.fitmag.fit_magnitude`, five e-folds beyond the grid).
    mu_method : str, optional
        The ``mussv`` upper-bound method of the mu analysis (default "auto"; "dscale" is the
        vectorised D-scaling for complex structures of any number of blocks).
    K0 : control.StateSpace, optional
        Initial controller (like MATLAB's ``musyn(P, K0)``): the first D-scales are fitted to
        F_L(P, K0) instead of starting at 1, and K0 is iteration 0 of the history (kept as the
        result if no iteration improves on it; it must stabilise P's closed loop to count).
    mixed : bool
        False (default): real scalars are scaled like complex ones in the K-step (a complex cover;
        the analysis still treats them as real). True: D,G-K iteration
        (:func:`replication.robust.dgk.musyn_mixed`): the K-step plant carries G scalings of the
        real blocks too (re-optimised per frequency for the fitted D-scales at the level beta = the
        analysed peak, fitted by para-skew rational functions, turned into an H-infinity condition by
        a J-spectral factorisation); repeated real scalars [-k, 0] are allowed (scaled per repetition
        in the K-step, analysed with the repeated structure); repeated complex scalars are not. An
        iterate counts only when F_L(P, K) is stable (a K-step norm below 1 implies it, one at or above 1
        does not; an unstable one is recorded with peak_mu = inf, and stops the loop when the next
        K-step would repeat it). The history gains ``g_order`` and ``beta`` columns, the
        printed table is the "DG-K ITERATION SUMMARY", and ``dscales`` / ``gscales`` are per block of
        the split structure (each repetition of a real scalar its own block).
    g_order_max : int
        ``mixed=True``: highest number of poles of each real block's G fit (default 4).
    g_fit_tol : float
        ``mixed=True``: the smallest G fit order whose weighted relative RMS error is at most this
        is used (default 0.05).

    Returns
    -------
    MusynResult
    """
    if not 0 < tol_perf < 1:
        raise ValueError(f"musyn: tol_perf: expected 0 < tol_perf < 1, got {tol_perf}")
    if not (isinstance(patience, (int, np.integer)) and patience >= 1):
        raise ValueError(f"musyn: patience: expected an integer >= 1, got {patience!r}")
    if mixed:
        from .dgk import musyn_mixed
        return musyn_mixed(P, nmeas, ncon, blk, omega, max_iter=max_iter, d_order_max=d_order_max,
                           g_order_max=g_order_max, fit_tol=fit_tol, g_fit_tol=g_fit_tol, tol_perf=tol_perf,
                           verbose=verbose, hinf_options=hinf_options, K0=K0, d_band=d_band,
                           mu_method=mu_method, gamma_backoff=gamma_backoff, patience=patience)
    structure = BlockStructure.from_blk(blk)
    if any(b.is_scalar and b.rows > 1 for b in structure.blocks):
        raise ValueError("musyn: repeated scalar blocks need full D-scales; expected full blocks "
                         "and unrepeated scalars")
    omega = np.asarray(omega, dtype=float)
    P = control.ss(*ssdata(P))
    nz, nw = P.noutputs - nmeas, P.ninputs - ncon
    if structure.m_shape != (nz, nw):
        raise ValueError(f"musyn: blk describes N of shape {structure.m_shape}, but P has {nz} "
                         f"outputs z and {nw} inputs w")
    one = control.tf([1.0], [1.0])
    dscales = [one] * len(structure.blocks)
    rows, best, t_fit, stopped, converged, idle = [], None, 0.0, "", False, 0
    hinf_opts = {"rtol": 1e-4, "margin": 5e-4, "backoff": gamma_backoff, **(hinf_options or {})}
    if verbose:
        print(f"{'Iter':>4} {'K-step gamma':>13} {'Peak mu':>10} {'at rad/s':>10} {'D order':>8} "
              f"{'K order':>8} {'seconds':>8}", flush=True)
    if K0 is not None:
        t0 = time.perf_counter()
        K0 = control.ss(*ssdata(K0))
        CL, mu, pk = _analyse(P, K0, nmeas, ncon, blk, omega, mu_method)
        row = dict(iteration=0, gamma=np.nan, peak_mu=pk.upper, peak_omega=pk.frequency, d_order=0,
                   k_order=K0.nstates, seconds=time.perf_counter() - t0)
        rows.append(row)
        if verbose:
            print(f"{0:>4d} {'(K0)':>13} {pk.upper:>10.4f} {pk.frequency:>10.4g} {0:>8d} {K0.nstates:>8d} "
                  f"{row['seconds']:>8.2f}", flush=True)
        if is_stable(CL):
            best = (pk.upper, pk.frequency, K0, CL, mu, tuple(dscales), 0)
        if len(structure.blocks) > 1:
            t1 = time.perf_counter()
            dscales = _dstep(mu, structure, omega, d_order_max, fit_tol, d_band)
            t_fit = time.perf_counter() - t1
    for it in range(1, max_iter + 1):
        t0 = time.perf_counter()
        PD = _scaled_plant(P, dscales, structure, nmeas, ncon)
        try:
            hinf = _kstep(PD, nmeas, ncon, hinf_opts)
        except (HinfError, RuntimeError) as exc:
            if best is None:
                raise
            # a K-step on the D-scaled plant failed: keep the best iterate so far
            stopped = f"iteration {it}: K-step failed ({exc})"
            if verbose:
                print(f"{it:>4d}  stopped, {stopped}", flush=True)
            break
        K = hinf.K
        CL, mu, pk = _analyse(P, K, nmeas, ncon, blk, omega, mu_method)
        peak, peak_w = pk.upper, pk.frequency
        d_order = sum(len(np.atleast_1d(np.squeeze(d.den[0][0]))) - 1 for d in dscales)
        row = dict(iteration=it, gamma=hinf.gamma, peak_mu=peak, peak_omega=peak_w,
                   d_order=d_order, k_order=K.nstates, seconds=t_fit + time.perf_counter() - t0)
        rows.append(row)
        if verbose:
            print(f"{it:>4d} {hinf.gamma:>13.4f} {peak:>10.4f} {peak_w:>10.4g} {d_order:>8d} "
                  f"{K.nstates:>8d} {row['seconds']:>8.2f}", flush=True)
        improved = best is None or peak < best[0] * (1 - tol_perf)
        if improved:
            best = (peak, peak_w, K, CL, mu, tuple(dscales), it)
        idle = 0 if improved else idle + 1
        if idle >= patience or len(structure.blocks) == 1:
            converged = True
            break
        if it == max_iter:
            break
        t1 = time.perf_counter()
        dscales = _dstep(mu, structure, omega, d_order_max, fit_tol, d_band)
        t_fit = time.perf_counter() - t1
    peak, peak_w, K, CL, mu, ds, it_best = best
    history = pd.DataFrame(rows, columns=list(HISTORY_COLUMNS))
    return MusynResult(K=K, CL=CL, peak_mu=peak, peak_omega=peak_w, mu=mu, history=history, dscales=ds, omega=omega,
                       best_iteration=it_best, stopped=stopped, converged=converged, tol_perf=tol_perf)
