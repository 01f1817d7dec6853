"""H-infinity synthesis on SLICOT SB10FD with a gamma search this module controls.

The generalised plant P has inputs [w; u] and outputs [z; y]; the last
``ncon`` inputs are the controls u and the last ``nmeas`` outputs the
measurements y; the controller closes u = K y (SLICOT's sign convention).
The reported gamma is within 0.2 % of the optimum, and verified by AB13DD on the
closed loop with P as given, also when near-axis weight modes were shifted for
SB10FD (see :func:`hinfsyn`).
"""

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg
import slycot
from slycot.exceptions import SlycotArithmeticError

from .lti import hinfnorm, invariant_zeros, is_stable, lft_lower, ssdata, stability_class


#: The optimality guarantee of :func:`hinfsyn`: gamma_design <= (1 + OPTIMALITY) gamma_lower.
OPTIMALITY = 2e-3

#: A closed loop verifies at gamma when its AB13DD norm is at most gamma (1 + VERIFY_RTOL).
VERIFY_RTOL = 1e-6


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
        The closed loop F_L(P, K) from w to z, on the plant P as given (never the shifted one).
    gamma : float
        ||CL||_inf actually achieved, computed by AB13DD (``hinfnorm``) on CL (so on the original
        plant), at most ``gamma_design * (1 + 1e-6)``. When ``shifted`` is not empty, AB13DD locates
        the peak and the gain is evaluated there, on a grid through the low-frequency plateau of the
        shifted modes and at omega = 0 by direct LU solves (AB13DD's own gain is off by up to 2e-5
        relative on such loops).
    gamma_design : float
        The gamma at which the verified-norm step accepted the controller (SB10FD designed it
        there or, when ``shifted`` is not empty, at an earlier step of at most this gamma): at most
        0.2 % above ``gamma_lower`` (``gamma_design <= 1.002 * gamma_lower``, checked), so within
        0.2 % of the optimum; with a ``backoff`` b, at most 1.002 (1 + b) ``gamma_lower``.
    gamma_lower : float
        Largest gamma found infeasible (NaN for a fixed-gamma design; 0 when the optimum is below
        1e-8 and no gamma was found infeasible): the optimum lies in (gamma_lower, gamma_design].
        When ``shifted`` is not empty this bracket is that of the shifted plant the search ran on;
        the original plant's optimum differs from it by the effect of the shift (continuous in it,
        of the order of ``axis_tol`` relative to the loop's bandwidth).
    iterations : int
        SB10FD calls of the gamma search and the verified-norm step.
    shifted : tuple of complex
        The eigenvalues of P's A (stable, within ``axis_tol`` of the imaginary axis, invariant
        zeros of the A3 / A4 pencils: weight modes u cannot move or y cannot see) that were moved
        to real part ``-axis_tol * max(1, |lambda|)`` for the design (imaginary parts kept);
        empty when the plant was designed as given.
    """

    K: control.StateSpace
    CL: control.StateSpace
    gamma: float
    gamma_design: float
    gamma_lower: float
    iterations: int
    shifted: tuple = ()


def _decoupling(A, B2, C2):
    """Eigenvalues of A and, per mode, whether u cannot move it and whether y cannot see it.

    PBH in eigenvector form, scale-aware: mode l is uncontrollable from u when its left eigenvector
    w has |w^H B2| <= 1e-9 |B2|, unobservable from y when |C2 v| <= 1e-9 |C2| (unit eigenvectors).
    """
    lam, W, V = scipy.linalg.eig(A, left=True, right=True)
    W = W / np.linalg.norm(W, axis=0)
    V = V / np.linalg.norm(V, axis=0)
    u_blind = np.linalg.norm(np.conj(W).T @ B2, axis=1) <= 1e-9 * max(np.linalg.norm(B2), 1e-300)
    y_blind = np.linalg.norm(C2 @ V, axis=0) <= 1e-9 * max(np.linalg.norm(C2), 1e-300)
    return lam, u_blind, y_blind


def _check_assumptions(A, B1, B2, C1, C2, D12, D21, tol):
    """Assumptions A1-A2 on P as given (rank of D12, D21; stabilizable and detectable).

    A mode with Re >= -tol max(1, |lambda|) (unstable, or on the imaginary axis to within tol) that u
    cannot move or y cannot see makes the problem ill-posed: no shift may hide it.
    """
    n = A.shape[0]
    if D12.shape[1] and np.linalg.matrix_rank(D12, tol * max(1, np.abs(D12).max())) < D12.shape[1]:
        raise HinfError(f"hinfsyn: D12 ({D12.shape[0]}x{D12.shape[1]}) must have full column rank "
                        f"(assumption A2); it has rank {np.linalg.matrix_rank(D12)}")
    if D21.shape[0] and np.linalg.matrix_rank(D21, tol * max(1, np.abs(D21).max())) < D21.shape[0]:
        raise HinfError(f"hinfsyn: D21 ({D21.shape[0]}x{D21.shape[1]}) must have full row rank "
                        f"(assumption A2); it has rank {np.linalg.matrix_rank(D21)}")
    if not n:
        return
    lam, u_blind, y_blind = _decoupling(A, B2, C2)
    for k, l in enumerate(lam):
        cls = stability_class([l], tol)
        if cls == "stable":
            continue
        where = (f"unstable: Re = {l.real:.3g}" if cls == "unstable" else
                 f"on the imaginary axis: |Re| = {abs(l.real):.3g} <= {tol:g} max(1, |lambda|)")
        if u_blind[k]:
            raise HinfError(f"hinfsyn: (A, B2) is not stabilizable (assumption A1): mode {l:.6g} ({where}) "
                            "cannot be moved by u; expected every unstable or imaginary-axis mode "
                            "controllable from u")
        if y_blind[k]:
            raise HinfError(f"hinfsyn: (C2, A) is not detectable (assumption A1): mode {l:.6g} ({where}) "
                            "is not seen by y; expected every unstable or imaginary-axis mode "
                            "observable from y")


def _near_axis_modes(A, B1, B2, C1, C2, tol, axis_tol):
    """Weight modes to shift: stable (Re < -tol max(1, |lambda|)) but with
    |Re| < axis_tol max(1, |lambda|), and invariant zeros of the A3 or A4 pencil (y or z cannot see
    them, u or w cannot move them): they put Hamiltonian eigenvalue pairs next to the axis.

    Such eigenvalues are grouped into clusters (single linkage at distance axis_tol max(1, |lambda|),
    with their conjugates), so that a repeated weight pole (a Jordan block, computed as a pair split
    by rounding) is one cluster. PBH on each cluster's invariant subspaces (orthonormal bases from the
    ordered real Schur forms of A and A^T): blind to an output C when |C Q1| <= 1e-9 |C|, to an input
    B when |Q1l^T B| <= 1e-9 |B|.

    Returns
    -------
    list of (list of complex, str)
        Each cluster's eigenvalues and the invariant subspace its shift keeps (:func:`_move_modes`):
        "right" for modes an output cannot see (so C Q1 = 0 stays), "left" for modes an input cannot
        move, "both" for modes that are both.
    """
    if not A.shape[0]:
        return []
    lam = np.linalg.eigvals(A)
    scale = np.maximum(1.0, np.abs(lam))
    near = [complex(l) for l, sc in zip(lam, scale)
            if stability_class([l], tol) == "stable" and abs(l.real) < axis_tol * sc]
    clusters = []
    for l in near:
        joined = [c for c in clusters if any(abs(l - m) <= axis_tol * max(1.0, abs(m)) or
                                             abs(np.conj(l) - m) <= axis_tol * max(1.0, abs(m)) for m in c)]
        merged = [l] + [m for c in joined for m in c]
        clusters = [c for c in clusters if not any(c is j for j in joined)] + [merged]
    out = []
    for c in clusters:
        def member(x, y, c=c):
            z = complex(x, y)
            return any(abs(z - m) <= axis_tol * max(1.0, abs(m)) or abs(np.conj(z) - m) <= axis_tol * max(1.0, abs(m))
                       for m in c)
        _, Qr, kr = scipy.linalg.schur(A, output="real", sort=member)
        _, Ql, kl = scipy.linalg.schur(A.T, output="real", sort=member)
        Qr, Ql = Qr[:, :kr], Ql[:, :kl]

        def blind(M, left):
            return bool(np.linalg.norm(Ql.T @ M if left else M @ Qr) <= 1e-9 * max(np.linalg.norm(M), 1e-300))
        sees_not = blind(C2, False) or blind(C1, False)
        moves_not = blind(B2, True) or blind(B1, True)
        if sees_not or moves_not:
            out.append((c, "both" if sees_not and moves_not else "right" if sees_not else "left"))
    return out


def _move_modes(A, select, new_real, keep="both"):
    """A + dA whose eigenvalues ``select`` picks get real parts ``new_real(lambda)``, the others unchanged.

    With the ordered real Schur form A = Q [T11 T12; 0 T22] Q^T (the picked modes in T11) and D the
    diagonal shift of each 1x1 or 2x2 block of T11 (a multiple of the identity on each block, so its
    imaginary parts and any Jordan structure stay):

    - ``keep="right"``: dA = Q1 D Q1^T keeps the right invariant subspace span(Q1) and the coupling
      T12: a weight mode keeps its right eigenvectors, so an output that could not see it still
      cannot, and the way its state is driven is unchanged: only its pole moves;
    - ``keep="left"``: the same on A^T: the left invariant subspace and what the mode drives stay;
    - ``keep="both"``: T12 removed by the Sylvester equation T11 X - X T22 = -T12, then
      dA = Q [D, -D X; 0, 0] Q^T keeps both invariant subspaces (the residues of the moved modes stay).

    Parameters
    ----------
    A : numpy.ndarray
    select : callable
        ``select(x, y)`` -> bool for the eigenvalue x + j y (scipy.linalg.schur's ``sort``).
    new_real : callable
        complex eigenvalue -> its new real part.
    keep : {"right", "left", "both"}

    Returns
    -------
    (numpy.ndarray, list of (complex, complex))
        The new A and the (old, new) eigenvalues moved.
    """
    M = A.T if keep == "left" else A
    T, Q, k = scipy.linalg.schur(M, output="real", sort=select)
    if k == 0:
        return A, []
    d = np.zeros(k)
    done = []
    i = 0
    while i < k:
        size = 2 if i + 1 < k and T[i + 1, i] != 0 else 1
        ev = scipy.linalg.eigvals(T[i:i + size, i:i + size])
        d[i:i + size] = new_real(complex(ev[0])) - ev[0].real
        done += [(complex(e), complex(e.real + d[i], e.imag)) for e in ev]
        i += size
    n = A.shape[0]
    Q1 = Q[:, :k]
    if keep in ("right", "left"):
        return A + (Q1 * d) @ Q1.T, done              # D = d I on each block: symmetric, so the same for A^T
    X = scipy.linalg.solve_sylvester(T[:k, :k], -T[k:, k:], -T[:k, k:]) if k < n else np.zeros((k, 0))
    if not np.all(np.isfinite(X)):
        return A, []
    top = np.hstack([np.diag(d), -d[:, None] * X])
    dA = Q @ np.vstack([top, np.zeros((n - k, n))]) @ Q.T
    return A + dA, done


def _shift_plant(A, clusters, axis_tol):
    """A with the clusters of :func:`_near_axis_modes` moved to Re = -axis_tol max(1, |lambda|)."""
    moved = []
    for c, keep in clusters:
        def select(x, y, c=c):
            z = complex(x, y)
            return any(min(abs(z - m), abs(np.conj(z) - m)) <= axis_tol * max(1.0, abs(m)) for m in c)
        A, done = _move_modes(A, select, lambda z: -axis_tol * max(1.0, abs(z)), keep)
        moved += done
    return A, moved


def _unshift(K, moved):
    """K with the eigenvalues that copy a shifted plant mode moved back by the same amount.

    The central controller contains the weight modes y cannot see (its observer copies them), and by
    duality those u cannot move: designed on the shifted plant, it holds them at the shifted place. An
    eigenvalue of K within 10 % of the shift distance of a shifted location moves back by that shift
    (both invariant subspaces kept, so its residue stays). Returns K unchanged when none matches.
    """
    AK = ssdata(K)[0]
    if not AK.size or not moved:
        return K

    def nearest(z):
        old, new = min(moved, key=lambda m: abs(z - m[1]))
        return old, new, abs(z - new) <= 0.1 * abs(new - old)
    AK2, done = _move_modes(AK, lambda x, y: nearest(complex(x, y))[2],
                            lambda z: z.real - (nearest(z)[1].real - nearest(z)[0].real), "both")
    if not done:
        return K
    _, BK, CK, DK = ssdata(K)
    return control.ss(AK2, BK, CK, DK)


def _check_zeros(A, B1, B2, C1, C2, D12, D21, tol, axis_tol):
    """Assumptions A3 / A4 on the plant to be designed (after the weight modes were shifted).

    Raises on an invariant zero of (A, B2, C1, D12) or (A, B1, C2, D21) with
    |Re z| <= tol max(1, |z|): on the imaginary axis to rounding, and not a weight mode (those were
    shifted, or refused by A1), so no shift may hide it. Returns the zeros left within
    axis_tol / 2 of the axis (SB10FD is tried on them; a failed search names them).
    """
    near = []
    for name, zs in (("A3: (A, B2, C1, D12)", invariant_zeros(A, B2, C1, D12)),
                     ("A4: (A, B1, C2, D21)", invariant_zeros(A, B1, C2, D21))):
        dist = np.abs(zs.real) / np.maximum(1.0, np.abs(zs))
        on_axis = zs[dist <= tol]
        if on_axis.size:
            raise HinfError(f"hinfsyn: assumption {name} fails: expected no invariant zero on the imaginary "
                            f"axis, found {', '.join(f'{z:.6g}' for z in on_axis)} (|Re z| <= {tol:g} max(1, |z|), "
                            "i.e. on the axis to rounding); it is not a stable weight mode that a shift "
                            "could move (e.g. an undamped plant zero, or a weight zero at s = 0)")
        near += list(zs[dist < axis_tol / 2])
    return near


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


def _balanced(sys):
    """``sys`` in the coordinates that balance its A (scipy.linalg.matrix_balance: a diagonal similarity
    by powers of 2, so exact in floating point; the transfer function is unchanged)."""
    A, B, C, D = ssdata(sys)
    if not A.size:
        return sys
    _, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    return control.ss(A * scale[None, :] / scale[:, None], B / scale[:, None], C * scale[None, :], D)


def _gains(CL, w):
    """sigma-bar of CL at the frequencies ``w``, one LU solve of (j w I - A) each: next to near-axis poles
    this agreed with exact rational arithmetic to about 1e-7, where AB13DD's own gain and a
    Hessenberg-based response were 1e-5 and 1e-4 off."""
    A, B, C, D = ssdata(CL)
    w = np.atleast_1d(np.asarray(w, dtype=float))
    X = np.linalg.solve(1j * w[:, None, None] * np.eye(A.shape[0]) - A[None], np.broadcast_to(B, (w.size,) + B.shape))
    return np.linalg.svd(C[None] @ X + D[None], compute_uv=False)[:, 0]


def _closed_loop_norm(CL, moved):
    """||CL||_inf: AB13DD's (:func:`replication.robust.lti.hinfnorm`) when no mode was shifted.

    With shifted modes the closed loop on the original plant holds each near-axis weight pole twice
    (the plant's and the controller's copy, nearly cancelling), and AB13DD, called without
    equilibration, is then off by up to about 2e-5 relative in either direction (its gain at omega = 0
    is evaluated with a nearly singular A, and it can stop on a local peak of the low-frequency
    plateau). The norm is then the largest gain by :func:`_gains` over AB13DD's peak frequencies on CL
    and on its balanced realization (:func:`_balanced`), omega = 0 and a log grid through the plateau
    of each shifted mode (from 1e-2 |Re| of the original mode to 1e3 |Re| of the shifted one, around
    its imaginary part), refined by two rounds of a linear grid between the neighbours of the best point.
    """
    norm, f1 = hinfnorm(CL)
    if not moved or not np.isfinite(norm):
        return norm
    f2 = hinfnorm(_balanced(CL))[1]
    w = [np.array([0.0, f1, f2])]
    for old, new in moved:
        d = np.logspace(np.log10(max(abs(old.real), 1e-300) * 1e-2), np.log10(abs(new.real) * 1e3), 40)
        w += [abs(old.imag) + d, np.abs(abs(old.imag) - d)]
    w = np.unique(np.concatenate(w))
    g = _gains(CL, w)
    best = float(g.max())
    for _ in range(2):                      # two rounds of 24 points between the best point's neighbours
        k = int(np.argmax(g))
        lo, hi = w[max(k - 1, 0)], w[min(k + 1, w.size - 1)]
        if not hi > lo:
            break
        w = np.linspace(lo, hi, 24)
        g = _gains(CL, w)
        best = max(best, float(g.max()))
    return best


def _verify(P, K, nmeas, ncon, moved):
    """The controller for ``P`` as given from SB10FD's K designed on the (shifted) plant.

    The candidate is K with its copies of the shifted modes moved back (:func:`_unshift`), or K as
    designed when it holds no such copy (K as designed, with the copies at the shifted places, is off
    on the original plant by about the ratio of the shifts at omega = 0). It counts when F_L(P, K) is
    stable (:func:`replication.robust.lti.is_stable`, strict); its norm is :func:`_closed_loop_norm`.

    Returns
    -------
    (K, CL, norm)
        The candidate with CL = F_L(P, K), or (None, None, inf) when that is not stable.
    """
    Kc = _unshift(K, moved) if moved else K
    CL = lft_lower(P, Kc, nmeas, ncon)
    if not is_stable(CL):
        return None, None, np.inf
    return Kc, CL, _closed_loop_norm(CL, moved)


def hinfsyn(P, nmeas, ncon, gamma=None, gamma_max=1e6, rtol=1e-4, margin=2e-4, assumption_tol=1e-9,
            axis_tol=1e-5, backoff=0.0):
    """H-infinity optimal controller, like MATLAB's ``hinfsyn``, within 0.2 % of the optimum.

    The gamma search is a bisection in log(gamma) on SB10FD to a relative bracket width ``rtol``: a
    gamma counts as feasible only when SB10FD returns a controller, the closed loop is stable, and its
    H-infinity norm (AB13DD) is at most gamma: SB10FD can return without error for an infeasible gamma,
    or a controller far from it. Then the verified-norm step: the controller is designed at the
    smallest feasible gamma found (the search's own controller there), and the design gamma rises by
    factors (1 + ``margin``) (default 1.0002) only until the AB13DD norm of F_L(P, K) on the plant as given
    is at most gamma_design (1 + 1e-6). The result is within 0.2 % of the optimum:
    gamma_design <= 1.002 gamma_lower, gamma_lower the largest gamma found infeasible (checked).

    Back-off. With ``backoff`` > 0 the controller is designed at (1 + ``backoff``) times the smallest
    feasible gamma of the search instead of at it (and the verified-norm step starts there), so that
    gamma_design <= 1.002 (1 + backoff) gamma_lower. At the optimum the central controller's Riccati
    solutions become singular (rho(X Y) -> gamma^2) and its realization is decided by rounding: a
    design a few 1e-5 above the optimum changes with the BLAS kernel by far more than its gamma does.
    One percent above it (MATLAB ``hinfsyn``'s default relative tolerance, 1e-2) the controller is a
    continuous function of the data again. The search's bracket (``gamma_lower``) still locates the
    optimum to ``rtol``.

    Near-axis weight modes. Textbook weights approximate integrators by poles next to the axis (e.g.
    W_p = (s/M + w_B)/(s + w_B A) with w_B A = 1e-8). Such a mode is stable, but u cannot move it or y
    cannot see it (or w cannot move it, z cannot see it): it is an invariant zero of the A3 / A4
    pencil, its Hamiltonian eigenvalue pair +-lambda nearly collides on the axis, and SB10FD's
    Riccati solutions lose it. Every such mode with |Re lambda| < ``axis_tol`` max(1, |lambda|) is
    moved to Re = -``axis_tol`` max(1, |lambda|), its imaginary part kept, and kept a weight mode:
    its right invariant subspace stays when an output cannot see it, its left one when an input cannot
    move it (only the weight's pole moves, not how it is driven or what it drives). The search runs
    on that shifted plant; the controller's copies of the shifted modes (the central controller's
    observer holds the weight's poles) are moved back, and the controller is verified on the ORIGINAL
    plant: closed-loop stability and the AB13DD norm reported as ``gamma`` are those of F_L(P, K) with
    P as given. The shift raises that norm slightly above the shifted design's gamma (about 1e-4
    relative on the textbook designs at ``axis_tol`` = 1e-5), which the verified-norm step absorbs:
    the best controller found so far is checked against each step. ``HinfResult.shifted`` lists the
    eigenvalues moved.

    Refused as ill-posed, since no shift may hide them: an unstable mode, or one on the imaginary
    axis to rounding (``assumption_tol``), that u cannot move or y cannot see; an invariant zero of
    the A3 / A4 pencils on the axis to rounding that is not such a weight mode (e.g. an undamped plant
    zero).

    Limits of the shift. Moving the controller's copies back is what makes the design carry over to
    the original plant; it needs the controller to hold the weight's pole, as in feedback designs
    (S/KS, S/T, disturbance weights). When the optimal closed loop cancels the weight's pole by a zero
    instead (e.g. open-loop model matching, y = w), no controller verifies within 0.2 % and
    RuntimeError is raised rather than an unverified gamma reported. A repeated near-axis weight pole
    whose computed eigenvalues rounding splits by more than ``axis_tol`` (a Jordan block in a badly
    scaled realization) is not recognised as one cluster; SB10FD is then tried on it as it is.

    Parameters
    ----------
    P : control.StateSpace
        Generalised plant, inputs [w; u], outputs [z; y].
    nmeas, ncon : int
        Number of measurements y (P's last outputs) and controls u (P's last inputs).
    gamma : float, optional
        Design at this gamma (a suboptimal controller) instead of searching; with shifted modes,
        at this gamma or at most 0.2 % below it, until the norm on the original plant is at most
        gamma. Raises if it is infeasible or does not verify on the original plant.
    gamma_max : float
        Largest gamma tried; a problem infeasible there raises.
    rtol : float
        Relative width of the final gamma bracket (default 1e-4).
    margin : float
        Relative step of the verified-norm step (default 2e-4): when the controller designed at
        gamma does not verify, the next design is at gamma (1 + margin). (1 + rtol)(1 + margin)
        must stay <= 1.002, so that at least one step fits inside the 0.2 % guarantee.
    backoff : float
        Relative distance above the optimum at which the controller is designed (default 0: at the
        bracket's feasible end); 0 <= backoff <= 1. Ignored with ``gamma``.
    assumption_tol : float
        Relative rank tolerance of D12 and D21, and the distance from the imaginary axis
        (|Re| <= assumption_tol max(1, |.|)) within which a mode or invariant zero is on the axis
        (to rounding): such a mode must be stabilizable and detectable, such a zero of the A3 / A4
        pencils is refused.
    axis_tol : float
        Stable weight modes (invariant zeros of the A3 / A4 pencils) with
        |Re lambda| < axis_tol max(1, |lambda|) are shifted to that distance for the design
        (default 1e-5: at 1e-6 SB10FD already misjudges feasibility by about 1e-3 on a textbook S/T
        design, and the shift moves the verified norm by about 1e-4 relative); must exceed
        ``assumption_tol``. Like the package's stability tolerance it is relative above 1 rad/s and
        absolute below, so a plant whose dynamics lie far below 1 rad/s is best rescaled in time.

    Returns
    -------
    HinfResult

    Raises
    ------
    HinfError
        Rank-deficient D12 or D21; an unstable or imaginary-axis mode that u cannot move or y cannot
        see (assumption A1); an invariant zero of (A, B2, C1, D12) or (A, B1, C2, D21) on the imaginary
        axis (to rounding) that is not a weight mode a shift could move (assumptions A3 / A4); or no
        stabilizing controller up to ``gamma_max``.
    RuntimeError
        If no controller with gamma_design <= 1.002 (1 + backoff) gamma_lower verifies on the original plant.
    ValueError
        If ``rtol``, ``margin`` or ``axis_tol`` are out of range.
    """
    if not (rtol > 0 and margin > 0 and (1 + rtol) * (1 + margin) <= 1 + OPTIMALITY):
        raise ValueError(f"rtol, margin: expected rtol > 0, margin > 0 and (1 + rtol)(1 + margin) <= "
                         f"{1 + OPTIMALITY:g} (a step of the verified-norm step must fit inside the 0.2 % "
                         "guarantee), "
                         f"got rtol={rtol}, margin={margin}")
    if not 0 <= backoff <= 1:
        raise ValueError(f"backoff: expected 0 <= backoff <= 1, got {backoff}")
    if not (assumption_tol < axis_tol < 1):
        raise ValueError(f"axis_tol: expected assumption_tol ({assumption_tol:g}) < axis_tol < 1, got {axis_tol}")
    P = P if isinstance(P, control.StateSpace) else control.ss(P)
    A, B, C, D = ssdata(P)
    n, m, np_ = A.shape[0], B.shape[1], C.shape[0]
    if not (0 < ncon < m and 0 < nmeas < np_):
        raise HinfError(f"hinfsyn: expected 0 < ncon < {m} and 0 < nmeas < {np_}, got ncon={ncon}, nmeas={nmeas}")
    nz, nw = np_ - nmeas, m - ncon
    B1, B2, C1, C2 = B[:, :nw], B[:, nw:], C[:nz], C[nz:]
    D12, D21 = D[:nz, nw:], D[nz:, :nw]
    _check_assumptions(A, B1, B2, C1, C2, D12, D21, assumption_tol)
    near = _near_axis_modes(A, B1, B2, C1, C2, assumption_tol, axis_tol)
    A_s, moved = _shift_plant(A, near, axis_tol) if near else (A, [])
    Ps = control.ss(A_s, B, C, D) if moved else P
    shifted = tuple(old for old, _ in moved)
    near_zeros = _check_zeros(ssdata(Ps)[0], B1, B2, C1, C2, D12, D21, assumption_tol, axis_tol)
    dims = (n, m, np_)

    def failed(what):
        note = ""
        if near_zeros:
            note = (f"; note the invariant zero(s) {', '.join(f'{z:.6g}' for z in near_zeros)} within "
                    f"axis_tol={axis_tol:g} of the imaginary axis that are not weight modes (not shifted)")
        return what + note

    if gamma is not None:
        gamma = float(gamma)
        # With shifted modes the norm on the original plant can exceed the shifted design's gamma by a
        # hair: design at gamma, then at most 0.2 % below it, until the original's norm is <= gamma.
        g, best, calls = gamma, (None, None, np.inf), 0
        while True:
            found = _attempt(Ps, nmeas, ncon, g, dims)
            calls += 1
            if found is None and g == gamma:
                raise HinfError(failed(f"hinfsyn: gamma = {gamma:g} admits no stabilizing controller"))
            if found is not None:
                cand = _verify(P, found[0], nmeas, ncon, moved)
                best = cand if cand[2] < best[2] else best
            if best[2] <= gamma * (1 + VERIFY_RTOL) or not moved or g / (1 + margin) < gamma / (1 + OPTIMALITY):
                break
            g /= 1 + margin
        K, CL, achieved = best
        if not achieved <= gamma * (1 + VERIFY_RTOL):
            raise RuntimeError(f"hinfsyn: closed-loop norm {achieved:.6g} on the original plant exceeds gamma {gamma:g}"
                               + (f" (modes {', '.join(f'{z:.6g}' for z in shifted)} shifted for the design)"
                                  if shifted else ""))
        return HinfResult(K=K, CL=CL, gamma=achieved, gamma_design=gamma, gamma_lower=np.nan,
                          iterations=calls, shifted=shifted)
    calls = 0
    # Bracket: the optimum is at least the norm of D11's compressions; start from there.
    lo = 0.0
    hi = max(1.0, 2 * np.linalg.svd(D[:nz, :nw], compute_uv=False).max(initial=0.0))
    found = _attempt(Ps, nmeas, ncon, hi, dims)
    calls += 1
    while found is None:
        lo = hi
        hi *= 4.0
        if hi > gamma_max:
            raise HinfError(failed(f"hinfsyn: no stabilizing controller with gamma <= {gamma_max:g}"))
        found = _attempt(Ps, nmeas, ncon, hi, dims)
        calls += 1
    at_hi = found
    while lo == 0.0 or hi / lo > 1 + rtol:
        mid = np.sqrt(lo * hi) if lo > 0 else hi / 4.0
        if lo == 0.0 and mid < 1e-8:
            break
        found = _attempt(Ps, nmeas, ncon, mid, dims)
        calls += 1
        if found is not None:
            hi, at_hi = mid, found
        else:
            lo = mid
    # The verified-norm step: design at hi (the search's own controller there), and step up only
    # until the closed loop on the original plant verifies: near the optimum SB10FD's controller can
    # miss its gamma by a hair, and the controller of a shifted design has a norm on the original plant
    # slightly above its design gamma (so the best controller so far verifies against each step, and
    # a step it already verifies at needs no new design).
    ceiling = (1 + OPTIMALITY) * (1 + backoff) * (lo if lo > 0 else hi)
    gamma_design = hi * (1 + backoff)
    found = at_hi if backoff == 0 else None
    best = (None, None, np.inf)
    while True:
        if found is None and not best[2] <= gamma_design * (1 + VERIFY_RTOL):
            found = _attempt(Ps, nmeas, ncon, gamma_design, dims)
            calls += 1
        if found is not None:
            cand = _verify(P, found[0], nmeas, ncon, moved)
            best = cand if cand[2] < best[2] else best
        if best[2] <= gamma_design * (1 + VERIFY_RTOL):
            break
        step = gamma_design * (1 + margin)
        if step > ceiling:
            got = ("no stabilizing controller" if not np.isfinite(best[2])
                   else f"at best a closed-loop norm of {best[2]:.6g} on the original plant")
            raise RuntimeError(f"hinfsyn: SB10FD gave {got} for design gammas {hi * (1 + backoff):.6g} to "
                               f"{gamma_design:.6g}; expected one to verify at most 0.2 % above "
                               f"{1 + backoff:g} x the largest infeasible gamma {lo:.6g} (ceiling {ceiling:.6g})"
                               + (f"; modes {', '.join(f'{z:.6g}' for z in shifted)} were shifted to "
                                  f"axis_tol={axis_tol:g}" if shifted else ""))
        gamma_design = step
        found = None
    K, CL, achieved = best
    if lo > 0 and not gamma_design <= ceiling:
        raise RuntimeError(f"hinfsyn: gamma_design {gamma_design:.6g} exceeds 1.002 (1 + backoff) gamma_lower = "
                           f"{ceiling:.6g}")
    return HinfResult(K=K, CL=CL, gamma=achieved, gamma_design=gamma_design, gamma_lower=lo,
                      iterations=calls, shifted=shifted)
