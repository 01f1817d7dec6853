"""The redesign problem: mu-synthesis for the consistent arm (:mod:`replication.model.arm`) with the
box of Eq. 37 on its physical parameters (:mod:`replication.model.uncertain_arm`).

The loop has one torque tau and two measurements, the hub-angle error e = theta_d - theta and the tip
deflection y(l) (the sensors a real arm has: a hub encoder and a tip sensor or strain gauge). The
generalised plant (inputs [w_par; w_a; r; d_i; n_theta; n_y; tau], outputs [z_par; z_a; z_e; z_u; e; y]):

- ``w_par -> z_par``: the real parameters m_p, EI, rho, J_h of the two-mode arm, one channel per
  repetition of the LFT (:func:`replication.model.uncertain_arm.uncertain_arm`);
- ``w_a -> z_a``: an additive output cover of the neglected third mode,
  (theta, y) += W_a Delta_a (tau + W_d d_i), Delta_a 2 x 1 (:func:`neglected_mode_cover`);
- performance, as in Eqs. 23-28: z_e = W_p (r - theta) (W_p of Sec. 4.2), z_u = W_u tau, from the
  reference r, a torque disturbance d_i (a source of uncertainty Sec. 2 names) of weight W_d and
  sensor noise of weights W_n on the two measurements (e = r - theta - W_n1 n_theta,
  y = y(l) + W_n2 n_y).

For the K-step the real parameters are covered by complex full blocks (a repeated real delta I_k is
a member of the k x k complex full block): :meth:`DesignProblem.design_blk`. The real parameters
themselves are checked afterwards, by ``robstab`` over the box on the three-mode arm (the redesign
stage). The redesign stage sets W_d = 0: with W_p(0) = 1/A = 9100, rejecting a torque disturbance
at low frequency dominates the design; the channel is kept for other weights.
"""

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

from ..robust.lti import freqresp, ssdata
from ..model.uncertain_arm import arm_at, arm_outputs, uncertain_arm


@dataclass(frozen=True)
class DesignProblem:
    """A generalised plant of the redesign (see the module docstring).

    Attributes
    ----------
    P : control.StateSpace
        Inputs [w_par; w_a (2); r; d_i; n_theta; n_y; tau], outputs [z_par; z_a; z_e; z_u; e; y].
    blocks : tuple of (str, int)
        The real parameters and their repetitions, in the order of w_par.
    box : float
    n_par : int
        Number of w_par channels (the sum of the repetitions).
    scale : tuple of float
        The constant D-scale each w_par channel was balanced by (see :func:`design_problem`).
    nmeas, ncon : int
        2 and 1.
    """

    P: control.StateSpace
    blocks: tuple
    box: float
    n_par: int
    scale: tuple = ()
    nmeas: int = 2
    ncon: int = 1

    def design_blk(self):
        """Delta of the K-step: a k x k complex full block per real parameter repeated k times,
        the 2 x 1 neglected-mode block, the 4 x 2 performance block ([r; d_i; n] from [z_e; z_u])."""
        return [[k, k] for _, k in self.blocks] + [[2, 1], [4, 2]]

    def rs_blk(self):
        """Delta of robust stability alone (the closed loop's w_par, w_a -> z_par, z_a part), the
        parameters covered by complex blocks as in :meth:`design_blk`."""
        return [[k, k] for _, k in self.blocks] + [[2, 1]]


def design_problem(arm, box, Wp, Wu, Wa, Wd, Wn, omega=None):
    """The generalised plant of the module docstring.

    Parameters
    ----------
    arm : replication.model.arm.AssumedModesArm
        The two-mode design arm.
    box : float
        Relative half-width of the physical box, 0 < box < 1.
    Wp : control.TransferFunction
        Performance weight on e.
    Wu, Wa, Wd : float
        Weight on tau [1/(N m)], the additive cover of the neglected mode (rad and m per N m), the
        torque-disturbance weight [N m].
    Wn : tuple of float
        Sensor-noise weights of the hub angle [rad] and the tip deflection [m].
    omega : array_like, optional
        Grid on which each parameter's channels are balanced (default 1e-2 .. 1e3 rad/s).

    Returns
    -------
    DesignProblem

    Notes
    -----
    Each parameter's channels are scaled by a constant d (z by 1 / d, w by d) that makes the peak
    gains tau -> z_par and w_par -> (theta, y) equal: a constant D-scale that commutes with the
    complex full block (and with the real scalars), so mu is unchanged; the first K-step, with the
    D-scales at 1, then starts from a balanced problem instead of the LFT's arbitrary split.
    """
    G = uncertain_arm(arm, box)
    Mg, _ = G.lft()
    blocks = tuple(G.blocks)
    npar = sum(k for _, k in blocks)
    A, B, C, D = ssdata(Mg)
    w = np.logspace(-2, 3, 200) if omega is None else np.asarray(omega, dtype=float)
    F = freqresp(Mg, w)                                  # (npar + 2, npar + 1, F)
    rows = np.abs(F[:npar, npar, :]).max(axis=1)         # tau -> z_j
    cols = np.linalg.norm(F[npar:, :npar, :], axis=0).max(axis=1)  # w_j -> (theta, y)
    scale, j = np.ones(npar), 0
    for _, k in blocks:
        scale[j:j + k] = np.sqrt(max(rows[j:j + k].max(), 1e-300) / max(cols[j:j + k].max(), 1e-300))
        j += k
    B = B.copy()
    C = C.copy()
    D = D.copy()
    B[:, :npar] *= scale
    C[:npar] /= scale[:, None]
    D[:, :npar] *= scale
    D[:npar] /= scale[:, None]
    # inputs: w_par (npar), w_a (2), r, d_i, n_theta, n_y, tau
    i_wa, i_r, i_d, i_n, i_t = npar, npar + 2, npar + 3, npar + 4, npar + 6
    nin = npar + 7
    Bsel = np.zeros((npar + 1, nin))              # Mg's inputs [w_par; tau_plant]
    Bsel[:npar, :npar] = np.eye(npar)
    Bsel[npar, i_d], Bsel[npar, i_t] = Wd, 1.0
    # outputs before W_p: z_par, z_a, e_true, z_u, e_measured, y_measured
    nout = npar + 5
    o_za, o_e, o_zu, o_em, o_y = npar, npar + 1, npar + 2, npar + 3, npar + 4
    Cout = np.zeros((nout, npar + 2))            # from Mg's outputs [z_par; theta; y]
    Cout[:npar, :npar] = np.eye(npar)
    Cout[o_e, npar] = Cout[o_em, npar] = -1.0
    Cout[o_y, npar + 1] = 1.0
    Dst = np.zeros((nout, nin))
    Dst[o_za, i_d], Dst[o_za, i_t] = Wd, 1.0
    for o in (o_e, o_em):
        Dst[o, i_r], Dst[o, i_wa] = 1.0, -Wa
    Dst[o_em, i_n] = -float(Wn[0])
    Dst[o_y, i_wa + 1], Dst[o_y, i_n + 1] = Wa, float(Wn[1])
    Dst[o_zu, i_t] = Wu
    S = control.ss(A, B @ Bsel, Cout @ C, Cout @ D @ Bsel + Dst)
    Wdiag = control.append(control.ss([], [], [], np.eye(npar + 1)), control.ss(Wp),
                           control.ss([], [], [], np.eye(3)))
    P = control.ss(*ssdata(Wdiag * S))
    return DesignProblem(P=P, blocks=blocks, box=float(box), n_par=npar, scale=tuple(scale))


def mode_residue(sys, k=-1):
    """(lambda, r) of the k-th highest oscillatory mode of ``sys`` (upper half plane): the term
    r / (s - lambda) + conj of its partial-fraction expansion (a simple eigenvalue)."""
    lam, W, V = scipy.linalg.eig(sys.A, left=True, right=True)
    upper = np.flatnonzero(lam.imag > 1e-9 * np.abs(lam))
    idx = upper[np.argsort(lam.imag[upper])][k]
    v, w = V[:, idx], W[:, idx]
    r = (sys.C @ v) * (w.conj() @ sys.B[:, 0]) / (w.conj() @ v)
    return lam[idx], r


@dataclass(frozen=True)
class ModeCover:
    """An additive constant cover of the neglected mode.

    Attributes
    ----------
    value : float
        max over the points of max over omega of ||R_3(j omega)||_2 (rad and m per N m), times ``margin``.
    peak : float
        The maximum found (without the margin).
    frequencies : tuple of float
        Range of the third mode's frequency over the points [rad/s].
    n_points : int
    margin : float
    """

    value: float
    peak: float
    frequencies: tuple
    n_points: int
    margin: float


def neglected_mode_cover(arm, box, deltas, margin=2.0, n_freq=2001):
    """Constant additive weight W_a covering the third mode of the three-mode arm over ``deltas``.

    The third mode's term R_3(s) = r / (s - lambda_3) + conj (the residue of the three-mode arm of
    :func:`replication.model.uncertain_arm.arm_at` at each point, outputs theta and y(l)) is what the
    two-mode design model leaves out; its peak norm is taken on ``n_freq`` points within +-20 % of
    Im lambda_3 and multiplied by ``margin`` for the points between the samples.

    Returns
    -------
    ModeCover
    """
    if not deltas:
        raise ValueError("deltas: expected at least one parameter point, got none")
    if not margin >= 1:
        raise ValueError(f"margin: expected a factor >= 1, got {margin!r}")
    peak, freqs = 0.0, []
    for d in deltas:
        sys = arm_outputs(arm_at(arm, box, d, n_modes=3))
        lam, r = mode_residue(sys)
        w = abs(lam.imag) * np.linspace(0.8, 1.2, int(n_freq))
        R = r[:, None] / (1j * w - lam) + r.conj()[:, None] / (1j * w - lam.conj())
        peak = max(peak, float(np.linalg.norm(R, axis=0).max()))
        freqs.append(abs(lam.imag))
    return ModeCover(value=margin * peak, peak=peak, frequencies=(float(min(freqs)), float(max(freqs))),
                     n_points=len(deltas), margin=float(margin))


#: u = K_loop (r - y) with y = (theta, y(l)) and r = (theta_d, 0), the convention of
#: :func:`replication.analysis.loops.closed_loop_maps`, against the design controller's inputs
#: (e, y(l)) = (theta_d - theta, y(l)): K_loop = K diag(1, -1) (an involution: the same map back).
SIGNS = np.diag([1.0, -1.0])


def loop_controller(K):
    """The 1 x 2 controller ``K`` (inputs e, y(l)) in the loop convention u = K_loop (r - y)."""
    K = control.ss(K)
    return control.ss(K.A, K.B @ SIGNS, K.C, K.D @ SIGNS)


#: The mu upper-bound method of the redesign: every structure is complex with scalar D-scalings, for
#: which the vectorised D-scaling is a certified bound within 1 % of AB13MD's (tests; 0.3 % at worst
#: on 200 random 6-block problems) and many times faster.
MU_METHOD = "dscale"


def closed_loop_mu(problem, K, omega, blk="design"):
    """Peak mu of F_L(P, K) for a design controller ``K`` (inputs e, y(l)).

    Parameters
    ----------
    blk : {"design", "np", "rs"}
        The K-step's structure (RP, real parameters covered by complex blocks), the performance
        block alone (NP) or the uncertainty blocks alone (RS, complex cover).

    Returns
    -------
    replication.robust.peak.MuPeak or None
        None when the nominal closed loop is not stable (no peak is defined).
    """
    from ..robust.lti import is_stable, lft_lower
    from ..robust.peak import mu_peak
    CL = lft_lower(problem.P, control.ss(K), problem.nmeas, problem.ncon)
    if not is_stable(CL):
        return None
    npar = problem.n_par
    if blk == "design":
        sys, structure = CL, problem.design_blk()
    elif blk == "np":
        sys, structure = CL[npar + 1:, npar + 2:], [[4, 2]]
    elif blk == "rs":
        sys, structure = CL[:npar + 1, :npar + 2], problem.rs_blk()
    else:
        raise ValueError(f"blk: expected design, np or rs, got {blk!r}")
    return mu_peak(sys, structure, omega=omega, lower=False, method=MU_METHOD)


def np_design(problem, eps=1e-3):
    """An H-infinity design for nominal performance alone: ``hinfsyn`` on the design problem with the
    uncertainty channels scaled by ``eps`` (they stay, so that the rigid-body modes remain reachable
    from w, assumption A4 of the synthesis).

    Returns
    -------
    (float, control.StateSpace)
        The K-step's gamma (>= the NP it achieves) and the controller (inputs e, y(l)); the NP of this
        controller, :func:`closed_loop_mu` with ``"np"``, is an achievable NP: an upper bound of the NP
        optimum of the weights.
    """
    from ..robust.hinf import hinfsyn
    A, B, C, D = ssdata(problem.P)
    nz, nw = problem.n_par + 1, problem.n_par + 2
    B, C, D = B.copy(), C.copy(), D.copy()
    B[:, :nw] *= eps
    D[:, :nw] *= eps
    C[:nz] *= eps
    D[:nz] *= eps
    h = hinfsyn(control.ss(A, B, C, D), problem.nmeas, problem.ncon)
    return h.gamma, h.K
