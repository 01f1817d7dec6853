"""Loop readings: how the paper's 2 x 2 controllers close the loop around the arm.

The paper's controller is 2 x 2 while the arm has one torque (Eq. 19 multiplies by
[1, 1]^T), and it never states how theta enters the loop. Two readings:

``literal``
    Unity negative feedback of the 2 x 2 G(s) of Eq. 41 (inputs: the two
    right-hand sides of Eq. 18, outputs Q_1, Q_2) with the 2 x 2 controller.
``physical``
    The single-torque arm of Eqs. 9 and 13, measured outputs theta and the tip
    deflection y(l) of Eq. 3; the controller's two outputs add to the torque,
    tau = u_1 + u_2 (the [1, 1]^T of Eq. 19), and its two inputs are the errors
    theta_d - theta and 0 - y(l).

Both give a square 2 x 2 loop u = K e, e = r - y, y = G_loop u.
"""

import control
import numpy as np

from ..model.plant import plant_ss

LOOP_OPTIONS = ("literal", "physical")


def physical_from_parameters(params, J_tot, phi_tip):
    """tau -> (theta, y(l)) from Eqs. 9, 13 with alpha_i = J_tot / beta_i, gamma_i = eta_i / J_tot
    (Eqs. 16-17 inverted), omega_i the plant's omega-bar, and the tip mode values phi_i(l).

    Returns
    -------
    control.StateSpace
        One input (tau [N m]), outputs theta [rad] and y(l) [m]; order 2 (n + 1).
    """
    n = params.n_modes
    alpha = J_tot / params.beta
    gamma = params.eta / J_tot
    M = np.eye(n + 1)
    M[0, 1:] = gamma
    M[1:, 0] = -alpha
    K = np.diag(np.r_[0.0, params.omega ** 2])
    C = np.diag(np.r_[0.0, 2.0 * params.zeta * params.omega])
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n + 1, n + 1)), np.eye(n + 1)], [-Minv @ K, -Minv @ C]])
    B = np.r_[np.zeros(n + 1), Minv @ np.r_[1.0 / J_tot, np.zeros(n)]][:, None]
    Cm = np.vstack([np.r_[1.0, np.zeros(2 * n + 1)], np.r_[0.0, phi_tip, np.zeros(n + 1)]])
    return control.ss(A, B, Cm, np.zeros((2, 1)))


def loop_plant(reading, params, J_tot=None, phi_tip=None):
    """The 2 x 2 plant the controller sees under a loop reading."""
    if reading == "literal":
        return plant_ss(params)
    if reading == "physical":
        P = physical_from_parameters(params, J_tot, np.asarray(phi_tip, dtype=float))
        return P * control.ss([], [], [], [[1.0, 1.0]])
    raise ValueError(f"loop: expected one of {', '.join(LOOP_OPTIONS)}, got {reading!r}")


def closed_loop_maps(G, K):
    """Closed-loop maps of u = K (r - y), y = G u, as state-space systems.

    Returns
    -------
    dict
        ``S`` = (I + G K)^-1, ``T`` = G K S, ``KS``, ``SG``, ``KG``, ``GK``,
        ``T1`` = K G (I + K G)^-1 (input side, Eq. 29).
    """
    G, K = control.ss(G), control.ss(K)
    I = control.ss([], [], [], np.eye(G.noutputs))
    Iu = control.ss([], [], [], np.eye(G.ninputs))
    GK, KG = G * K, K * G
    S = control.feedback(I, GK, sign=-1)
    T = control.feedback(GK, I, sign=-1)
    KS = control.feedback(K, G, sign=-1)
    SG = control.feedback(G, K, sign=-1)
    T1 = control.feedback(KG, Iu, sign=-1)
    return {"S": S, "T": T, "KS": KS, "SG": SG, "KG": KG, "GK": GK, "T1": T1}


def closed_loop_poles(G, K):
    """Poles of the feedback interconnection: eigenvalues of the (I + GK)^-1 realisation."""
    G, K = control.ss(G), control.ss(K)
    S = control.feedback(control.ss([], [], [], np.eye(G.noutputs)), G * K, sign=-1)
    return np.linalg.eigvals(S.A)
