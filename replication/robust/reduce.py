"""Controller reduction by balanced truncation (SLICOT AB09AD / AB09MD)."""

from dataclasses import dataclass

import control
import numpy as np
import slycot

from .lti import ssdata


@dataclass(frozen=True)
class ReductionResult:
    """Result of :func:`reduce`.

    Attributes
    ----------
    sys : control.StateSpace
        The reduced system (D unchanged).
    hsv : numpy.ndarray
        Hankel singular values of the stable part, decreasing.
    error_bound : float
        A-priori bound 2 * (sum of the truncated HSVs) on ||K - K_r||_inf.
    n_unstable : int
        Unstable (Re >= alpha) states kept unreduced.
    order : int
        Order of the reduced system.
    """

    sys: control.StateSpace
    hsv: np.ndarray
    error_bound: float
    n_unstable: int
    order: int


def reduce(K, order, alpha=0.0):
    """Balanced truncation of ``K`` to ``order`` states, like MATLAB's ``balred``.

    Stable systems use AB09AD (square-root balance and truncate); systems with
    poles at Re >= ``alpha`` use AB09MD, which reduces only the alpha-stable part
    and keeps the rest, so ``order`` must be at least the number of those states.

    Parameters
    ----------
    K : control.StateSpace or control.TransferFunction
    order : int
        Desired order (0 <= order <= K's order).
    alpha : float
        Stability boundary (<= 0) separating the reduced part.

    Returns
    -------
    ReductionResult

    Raises
    ------
    ValueError
        If ``order`` is out of range or below the number of unstable states.
    """
    A, B, C, D = ssdata(K)
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    order = int(order)
    if not 0 <= order <= n:
        raise ValueError(f"order: expected 0 <= order <= {n}, got {order}")
    if alpha > 0:
        raise ValueError(f"alpha: expected alpha <= 0, got {alpha}")
    lam = np.linalg.eigvals(A) if n else np.array([])
    n_unst = int(np.sum(lam.real >= alpha))
    if n == 0 or order == n:
        return ReductionResult(control.ss(A, B, C, D), np.array([]), 0.0, n_unst, n)
    if n_unst == 0 and alpha == 0.0:
        nr, Ar, Br, Cr, hsv = slycot.ab09ad("C", "B", "N", n, m, p, A, B, C, nr=order)
        hsv = np.asarray(hsv)[:n]
        tail = hsv[nr:]
    else:
        if order < n_unst:
            raise ValueError(f"order: the system has {n_unst} states at Re >= {alpha}, which are kept; "
                             f"expected order >= {n_unst}, got {order}")
        nr, Ar, Br, Cr, ns, hsv = slycot.ab09md("C", "B", "N", n, m, p, A, B, C, alpha=alpha, nr=order)
        hsv = np.asarray(hsv)[:ns]
        tail = hsv[nr - (n - ns):]
    Kr = control.ss(Ar[:nr, :nr], Br[:nr], Cr[:, :nr], D)
    return ReductionResult(Kr, hsv, float(2 * np.sum(tail)), n_unst, int(nr))
