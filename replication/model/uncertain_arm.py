"""The consistent assumed-modes arm (:mod:`replication.model.arm`) with its physical parameters as
real uncertain parameters: the box of Eq. 37 carried to the sources Sec. 4.1 names.

Sec. 4.1 attributes the +-25 % of Eq. 37 to the payload and the link's properties. Here the payload
mass m_p, the flexural rigidity EI (E scaled, I fixed), the mass per length rho and the hub inertia
J_h each become a :func:`replication.robust.ureal` on (1 -+ box) times its nominal value. The mass
matrix of :func:`replication.model.arm.assumed_modes_arm` is affine in them,

    M = J_h e_1 e_1^T + rho M_rho + m_p v v^T,   v = (l, phi_1(l), ..., phi_n(l)),
    M_rho = [[l^3 / 3, (int x phi)^T], [int x phi, I_n]],

and the stiffness K = EI diag(0, (lambda_i / l)^4) is linear in EI, so the arm is an exact LFT in
the four parameters. The damping matrix C is held at its nominal value (fixed dashpot constants
2 zeta rho omega_i at the nominal rho, EI): Sec. 4.1 does not name damping as uncertain, and a
C that followed sqrt(EI rho) would not be rational in the parameters.
"""

import dataclasses

import numpy as np

from ..errors import ParameterError, require_unit_interval
from ..robust.uncertain import as_uncertain, hstack, inv, ureal, uss, vstack
from .arm import CORNER_NAMES, assumed_modes_arm, corner_names

OUTPUTS = ("theta", "y_tip")
_KEYS = {"m_p": "m_p", "EI": "E", "rho": "rho", "J_h": "J_h"}


def physical_parameters(arm, box, deltas, names=CORNER_NAMES):
    """The physical data of the arm at normalised deviations ``deltas`` (each in [-1, 1]).

    Parameters
    ----------
    arm : replication.model.arm.AssumedModesArm
        Nominal arm.
    box : float
        Relative half-width of the box (0.25 in Eq. 37).
    deltas : dict
        ``{name: delta}``; a parameter ``p`` takes ``p_nominal (1 + box delta)``; missing names are 0.
    names : sequence of str
        The uncertain parameters (default all four of :data:`replication.model.arm.CORNER_NAMES`).

    Returns
    -------
    dict
        Keyword arguments of :func:`replication.model.arm.assumed_modes_arm` (E, I, rho, length, J_h, m_p).

    Raises
    ------
    ParameterError
        For an unknown name, or a |delta| > 1.
    """
    names = corner_names(names)
    p = dict(arm.parameters)
    for nm, d in deltas.items():
        if nm not in names:
            raise ParameterError(f"deltas: expected names from {', '.join(names)}, got {nm!r}")
        if not -1.0 - 1e-12 <= float(d) <= 1.0 + 1e-12:
            raise ParameterError(f"deltas[{nm!r}]: expected a value in [-1, 1], got {d!r}")
        p[_KEYS[nm]] = arm.parameters[_KEYS[nm]] * (1.0 + float(box) * float(d))
    return p


def arm_at(arm, box, deltas, n_modes=None, names=CORNER_NAMES):
    """The assumed-modes arm at ``deltas``, built from scratch by
    :func:`replication.model.arm.assumed_modes_arm`, with the nominal arm's damping matrix (see the
    module docstring). Independent of the LFT of :func:`uncertain_arm`: it is what that LFT must
    equal when its parameters are substituted.

    Parameters
    ----------
    n_modes : int, optional
        Number of assumed modes (default that of ``arm``); with a different count the damping is the
        nominal 2 zeta rho omega_i of that count's modes.
    """
    n = arm.n_modes if n_modes is None else int(n_modes)
    p = physical_parameters(arm, box, deltas, names)
    out = assumed_modes_arm(**p, n_modes=n, zeta=arm.zeta)
    nominal = arm if n == arm.n_modes else assumed_modes_arm(**arm.parameters, n_modes=n, zeta=arm.zeta)
    return dataclasses.replace(out, C=nominal.C)


def arm_outputs(arm, outputs=OUTPUTS):
    """tau -> the named outputs of an arm's state space (default the hub angle and the tip deflection)."""
    import control
    P = arm.state_space()
    labels = list(P.output_labels)
    r = [labels.index(o) for o in outputs]
    return control.ss(P.A, P.B, P.C[r], P.D[r], inputs=["tau"], outputs=list(outputs))


def uncertain_arm(arm, box, names=CORNER_NAMES, outputs=OUTPUTS):
    """tau -> (theta, y(l)) of the consistent arm with ``names`` as real parameters on the box.

    Parameters
    ----------
    arm : replication.model.arm.AssumedModesArm
        Nominal arm (its n_modes, zeta and physical data).
    box : float
        Relative half-width, 0 < box < 1 (Eq. 37: 0.25).
    names : sequence of str
        Uncertain parameters among m_p, EI, rho, J_h.
    outputs : sequence of str
        Outputs among "theta", "q1".., "y_tip" (default theta and y_tip).

    Returns
    -------
    replication.robust.Uncertain
        One input tau [N m], the named outputs; states (theta, q, theta', q'). Its ``sample`` at a
        parameter point equals :func:`arm_outputs` of :func:`arm_at` at that point.

    Raises
    ------
    ParameterError
        For a box outside (0, 1) or an unknown name or output.
    """
    box = require_unit_interval("box", box)
    if box == 0:
        raise ParameterError("box: expected 0 < box < 1, got 0 (a zero-width box has no uncertain parameter)")
    names = corner_names(names)
    n, p = arm.n_modes, arm.parameters
    L = p["length"]
    labels = ["theta"] + [f"q{i + 1}" for i in range(n)] + ["y_tip"]
    for o in outputs:
        if o not in labels:
            raise ParameterError(f"outputs: expected names from {', '.join(labels)}, got {o!r}")
    int_x_phi = (np.asarray(arm.c) - p["m_p"] * L * np.asarray(arm.phi_tip)) / p["rho"]
    m = n + 1
    M_rho = np.zeros((m, m))
    M_rho[0, 0] = L ** 3 / 3.0
    M_rho[0, 1:] = M_rho[1:, 0] = int_x_phi
    M_rho[1:, 1:] = np.eye(n)
    v = np.r_[L, arm.phi_tip]
    e1 = np.zeros((m, m))
    e1[0, 0] = 1.0
    K_EI = np.diag(np.r_[0.0, (np.asarray(arm.lambdas) / L) ** 4])
    value = {"J_h": p["J_h"], "rho": p["rho"], "m_p": p["m_p"], "EI": p["E"] * p["I"]}
    par = {nm: (ureal(nm, value[nm], percent=100.0 * box) if nm in names else value[nm])
           for nm in ("J_h", "rho", "m_p", "EI")}
    M = par["J_h"] * e1 + par["rho"] * M_rho + par["m_p"] * np.outer(v, v)
    K = par["EI"] * K_EI
    M, K = as_uncertain(M), as_uncertain(K)
    f = np.zeros((m, 1))
    f[0, 0] = 1.0
    Cpos = np.vstack([np.eye(m, 2 * m), np.r_[0.0, arm.phi_tip, np.zeros(m)][None, :]])
    rows = [labels.index(o) for o in outputs]
    Z, I = np.zeros((m, m)), np.eye(m)
    N = vstack([hstack([as_uncertain(Z), as_uncertain(I), as_uncertain(np.zeros((m, 1)))]),
                inv(M) * hstack([-K, as_uncertain(-np.asarray(arm.C)), as_uncertain(f)]),
                as_uncertain(np.hstack([Cpos[rows], np.zeros((len(rows), 1))]))])
    return uss(N, 2 * m)
