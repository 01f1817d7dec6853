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

from ..model.plant import physical_from_parameters, plant_ss

LOOP_OPTIONS = ("literal", "physical")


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
