"""H-infinity synthesis on SLICOT SB10FD with a gamma search this module controls.

The generalised plant P has inputs [w; u] and outputs [z; y]; the last
``ncon`` inputs are the controls u and the last ``nmeas`` outputs the
measurements y; the controller closes u = K y (SLICOT's sign convention).
"""

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg
import slycot
from slycot.exceptions import SlycotArithmeticError

from .lti import hinfnorm, invariant_zeros, is_stable, lft_lower, ssdata, stability_class


class HinfError(ValueError):
    """The H-infinity problem is ill-posed or has no solution in the search range."""


@dataclass(frozen=True)
class HinfResult:
    """Result of :func:`hinfsyn`.

    Attributes
    ----------
    K : control.StateSpace
        The controller (u = K y).
    CL : control.StateSpace
        The closed loop F_L(P, K) from w to z.
    gamma : float
        ||CL||_inf actually achieved, computed by AB13DD on CL.
    gamma_design : float
        The gamma the controller was designed for (<= 1 % above gamma_opt_bound).
    gamma_lower : float
        Largest gamma found infeasible: the optimum lies in (gamma_lower, gamma_design].
    iterations : int
        SB10FD calls of the gamma search.
    """

    K: control.StateSpace
    CL: control.StateSpace
    gamma: float
    gamma_design: float
    gamma_lower: float
    iterations: int


def _check_assumptions(A, B1, B2, C1, C2, D12, D21, tol):
    n = A.shape[0]
    if D12.shape[1] and np.linalg.matrix_rank(D12, tol * max(1, np.abs(D12).max())) < D12.shape[1]:
        raise HinfError(f"hinfsyn: D12 ({D12.shape[0]}x{D12.shape[1]}) must have full column rank "
                        f"(assumption A2); it has rank {np.linalg.matrix_rank(D12)}")
    if D21.shape[0] and np.linalg.matrix_rank(D21, tol * max(1, np.abs(D21).max())) < D21.shape[0]:
        raise HinfError(f"hinfsyn: D21 ({D21.shape[0]}x{D21.shape[1]}) must have full row rank "
                        f"(assumption A2); it has rank {np.linalg.matrix_rank(D21)}")
    if n:
        # PBH in eigenvector form, scale-aware: mode l is uncontrollable from u when its left
        # eigenvector w has w^H B2 = 0, unobservable from y when C2 v = 0 (relative to the norms).
        lam, W, V = scipy.linalg.eig(A, left=True, right=True)
        nb, nc = max(np.linalg.norm(B2), 1e-300), max(np.linalg.norm(C2), 1e-300)
        for k, l in enumerate(lam):
            if stability_class([l], tol) == "stable":
                continue
            w, v = W[:, k] / np.linalg.norm(W[:, k]), V[:, k] / np.linalg.norm(V[:, k])
            if np.linalg.norm(np.conj(w) @ B2) <= 1e-9 * nb:
                raise HinfError(f"hinfsyn: (A, B2) is not stabilizable: mode {l:.6g} cannot be moved by u "
                                "(assumption A1)")
            if np.linalg.norm(C2 @ v) <= 1e-9 * nc:
                raise HinfError(f"hinfsyn: (C2, A) is not detectable: mode {l:.6g} is not seen by y "
                                "(assumption A1)")
    for name, zs in (("A3: (A, B2, C1, D12)", invariant_zeros(A, B2, C1, D12)),
                     ("A4: (A, B1, C2, D21)", invariant_zeros(A, B1, C2, D21))):
        on_axis = zs[np.abs(zs.real) <= 1e-7 * np.maximum(1, np.abs(zs))]
        if on_axis.size:
            raise HinfError(f"hinfsyn: assumption {name} fails: invariant zero(s) on the imaginary axis at "
                            f"{', '.join(f'{z:.6g}' for z in on_axis)} (e.g. an undamped mode or an "
                            "integrator in a weight); shift it slightly into the left half-plane")


def _attempt(P, nmeas, ncon, gamma, dims):
    """SB10FD at ``gamma``: (K, CL), or None when gamma is infeasible.

    Infeasible means SB10FD's own arithmetic failure (a Riccati equation without a
    stabilising solution, gamma too small, rank loss at a frequency: its INFO 1-9,
    raised as :class:`slycot.exceptions.SlycotArithmeticError`), a closed loop that is
    not stable, or a verified norm above gamma. Anything else (a parameter error, a
    bug) propagates.
    """
    n, m, np_ = dims
    A, B, C, D = ssdata(P)
    try:
        AK, BK, CK, DK, _ = slycot.sb10fd(n, m, np_, ncon, nmeas, gamma, A, B, C, D)
    except SlycotArithmeticError:
        return None
    K = control.ss(AK, BK, CK, DK)
    CL = lft_lower(P, K, nmeas, ncon)
    if not is_stable(CL):
        return None
    # SB10FD can return a stabilising controller that misses gamma by orders of magnitude
    # when the problem is ill-conditioned: feasibility is a verified norm, not the error flag.
    if not hinfnorm(CL)[0] <= gamma * (1 + 1e-6):
        return None
    return K, CL


def hinfsyn(P, nmeas, ncon, gamma=None, gamma_max=1e6, rtol=1e-3, margin=0.005, assumption_tol=1e-9):
    """H-infinity optimal controller, like MATLAB's ``hinfsyn``.

    The gamma search is a bisection in log(gamma) on SB10FD: a gamma counts as
    feasible only when SB10FD returns a controller, the closed loop is stable,
    and its H-infinity norm (AB13DD) is at most gamma: SB10FD can return
    without error for an infeasible gamma, or a controller far from it. The
    controller is then designed at (1 + margin) times the smallest feasible
    gamma found, at most 1 % above the optimum, and its achieved closed-loop
    norm is computed by AB13DD.

    Parameters
    ----------
    P : control.StateSpace
    nmeas, ncon : int
    gamma : float, optional
        Design at this gamma (a suboptimal controller) instead of searching;
        raises if it is infeasible.
    gamma_max : float
        Largest gamma tried; a problem infeasible there raises.
    rtol : float
        Relative width of the final gamma bracket.
    margin : float
        Design at (1 + margin) gamma_feasible; rtol + margin must stay <= 1 %.

    Returns
    -------
    HinfResult

    Raises
    ------
    HinfError
        Rank-deficient D12 or D21, a non-stabilizable / non-detectable mode,
        invariant zeros on the imaginary axis, or no stabilizing controller up
        to ``gamma_max``; RuntimeError if no controller within 1 % of the
        optimum has a verified closed-loop norm at or below its design gamma.
    """
    if (1 + rtol) * (1 + margin) > 1.0101:
        raise ValueError(f"rtol, margin: expected (1 + rtol)(1 + margin) <= 1.01, got {rtol}, {margin}")
    P = P if isinstance(P, control.StateSpace) else control.ss(P)
    A, B, C, D = ssdata(P)
    n, m, np_ = A.shape[0], B.shape[1], C.shape[0]
    if not (0 < ncon < m and 0 < nmeas < np_):
        raise HinfError(f"hinfsyn: expected 0 < ncon < {m} and 0 < nmeas < {np_}, got ncon={ncon}, nmeas={nmeas}")
    nz, nw = np_ - nmeas, m - ncon
    _check_assumptions(A, B[:, :nw], B[:, nw:], C[:nz], C[nz:], D[:nz, nw:], D[nz:, :nw], assumption_tol)
    dims = (n, m, np_)
    if gamma is not None:
        found = _attempt(P, nmeas, ncon, float(gamma), dims)
        if found is None:
            raise HinfError(f"hinfsyn: gamma = {gamma:g} admits no stabilizing controller")
        K, CL = found
        achieved, _ = hinfnorm(CL)
        if not achieved <= gamma * (1 + 1e-6):
            raise RuntimeError(f"hinfsyn: closed-loop norm {achieved:.6g} exceeds gamma {gamma:g}")
        return HinfResult(K=K, CL=CL, gamma=achieved, gamma_design=float(gamma), gamma_lower=np.nan,
                          iterations=1)
    calls = 0
    # Bracket: the optimum is at least the norm of D11's compressions; start from there.
    lo = 0.0
    hi = max(1.0, 2 * np.linalg.svd(D[:nz, :nw], compute_uv=False).max(initial=0.0))
    found = _attempt(P, nmeas, ncon, hi, dims)
    calls += 1
    while found is None:
        lo = hi
        hi *= 4.0
        if hi > gamma_max:
            raise HinfError(f"hinfsyn: no stabilizing controller with gamma <= {gamma_max:g}")
        found = _attempt(P, nmeas, ncon, hi, dims)
        calls += 1
    while lo == 0.0 or hi / lo > 1 + rtol:
        mid = np.sqrt(lo * hi) if lo > 0 else hi / 4.0
        if lo == 0.0 and mid < 1e-8:
            break
        if _attempt(P, nmeas, ncon, mid, dims) is not None:
            hi = mid
        else:
            lo = mid
        calls += 1
    # Design slightly above the smallest feasible gamma; near the optimum SB10FD's
    # controller can miss its gamma by a hair, so step up until the norm verifies,
    # never beyond 1 % above the bracket's infeasible end.
    ceiling = 1.01 * lo if lo > 0 else 1.01 * hi
    gamma_design = hi * (1 + margin)
    while True:
        found = _attempt(P, nmeas, ncon, gamma_design, dims)
        calls += 1
        if found is not None:
            K, CL = found
            achieved, _ = hinfnorm(CL)
            if achieved <= gamma_design * (1 + 1e-6):
                break
        step = gamma_design * (1 + max(margin, 1e-3))
        if step > ceiling:
            got = "no stabilizing controller" if found is None else f"closed-loop norm {achieved:.6g}"
            raise RuntimeError(f"hinfsyn: SB10FD gave {got} at gamma {gamma_design:.6g}, and no gamma "
                               f"up to {ceiling:.6g} (1 % above the optimum) verified")
        gamma_design = step
    return HinfResult(K=K, CL=CL, gamma=achieved, gamma_design=gamma_design, gamma_lower=lo,
                      iterations=calls)
