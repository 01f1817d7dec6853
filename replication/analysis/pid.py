"""PID for the single-torque arm (App. C), tuned by minimum ITAE under a torque budget.

tau = Kp e + Ki int e dt - Kd s / (1 + s / N) theta, e = theta_d - theta
(derivative on the measurement, so a step in theta_d causes no derivative kick).
"""

from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import minimize

from ..robust.lti import is_stable
from .timeresp import simulate

@dataclass(frozen=True)
class PIDTuning:
    """A tuned PID and its step response on the tuning plant.

    Attributes
    ----------
    kp, ki, kd : float
    itae : float
        Integral of t |e(t)| over the horizon [rad s^2].
    peak_torque : float
        max |tau| [N m].
    budget : float
        The peak-torque budget it was tuned under [N m].
    stable : bool
    """

    kp: float
    ki: float
    kd: float
    itae: float
    peak_torque: float
    budget: float
    stable: bool


def pid_loop(P_theta, kp, ki, kd, derivative_filter):
    """Closed loop theta_d -> [theta, tau] of the PID around the SISO plant tau -> theta.

    Parameters
    ----------
    P_theta : control.StateSpace
        One input (tau), first output theta (other outputs, e.g. y(l), are carried along).
    kp, ki, kd : float
        Gains of tau = Kp e + Ki int e dt - Kd s / (1 + s / N) theta.
    derivative_filter : float
        N [rad/s] (config ``pid.derivative_filter``).
    """
    P = control.ss(P_theta)
    C_e = control.tf([kp, ki], [1, 0])                                   # on the error
    C_y = control.tf([kd, 0], [1 / derivative_filter, 1])                # on the measurement
    Ce, Cy = control.ss(C_e), control.ss(C_y)
    ny = P.noutputs
    # states: plant, Ce, Cy; inputs: theta_d; outputs: plant outputs + tau
    A_p, B_p, C_p = P.A, P.B, P.C
    c_th = C_p[0:1]
    n_e, n_y = Ce.nstates, Cy.nstates
    # tau = Ce(theta_d - theta) - Cy(theta); theta = c_th x_p (strictly proper plant)
    A = np.block([
        [A_p - B_p @ (Ce.D + Cy.D) @ c_th, B_p @ Ce.C, -B_p @ Cy.C],
        [-Ce.B @ c_th, Ce.A, np.zeros((n_e, n_y))],
        [Cy.B @ c_th, np.zeros((n_y, n_e)), Cy.A]])
    B = np.vstack([B_p @ Ce.D, Ce.B, np.zeros((n_y, 1))])
    C_tau = np.hstack([-(Ce.D + Cy.D) @ c_th, Ce.C, -Cy.C])
    C = np.vstack([np.hstack([C_p, np.zeros((ny, n_e + n_y))]), C_tau])
    D = np.vstack([np.zeros((ny, 1)), Ce.D])
    return control.ss(A, B, C, D)


def itae_and_torque(P_theta, gains, theta_d, t, derivative_filter):
    """ITAE of the angle, peak |tau|, stability and outputs of :func:`pid_loop` for a step to ``theta_d``."""
    sys = pid_loop(P_theta, *gains, derivative_filter)
    stable = is_stable(sys)
    if not stable:
        return np.inf, np.inf, False, None
    y = simulate(sys, t, np.full((1, t.size), theta_d))
    e = theta_d - y[0]
    return float(np.trapezoid(t * np.abs(e), t)), float(np.max(np.abs(y[-1]))), True, y


def tune_pid(P_theta, theta_d, t, budget, derivative_filter, tuning_samples, grid=7):
    """Minimum-ITAE PID with max |tau| <= ``budget``.

    Deterministic: a log grid of ``grid``^3 gain triples (Kp in 1e-2..1e2,
    Ki in 1e-3..1e1, Kd in 1e-2..1e2) seeds Nelder-Mead on log gains from the three
    best stable points; the budget is a quadratic penalty.

    Parameters
    ----------
    P_theta : control.StateSpace
        tau -> [theta, ...] (see :func:`pid_loop`).
    theta_d : float
        Step [rad].
    t : numpy.ndarray
        Uniform time grid of the final evaluation [s].
    budget : float
        Peak torque allowed [N m].
    derivative_filter : float
        N of :func:`pid_loop` [rad/s] (config ``pid.derivative_filter``).
    tuning_samples : int
        Samples of each simulation of the search over ``t``'s span (the ZOH discretisation is
        exact at any step; the final design is evaluated on ``t``; config ``pid.tuning_samples``).
    grid : int
        Gain-grid points per axis.

    Returns
    -------
    PIDTuning
        ``stable`` is False when no grid point stabilises the loop.
    """
    t_tune = np.linspace(t[0], t[-1], tuning_samples)

    def cost(lg):
        itae, peak, stable, _ = itae_and_torque(P_theta, np.exp(lg), theta_d, t_tune, derivative_filter)
        if not stable:
            return np.inf
        return itae * (1 + 1e3 * max(0.0, peak / budget - 1) ** 2)

    axes = (np.linspace(np.log(1e-2), np.log(1e2), grid), np.linspace(np.log(1e-3), np.log(1e1), grid),
            np.linspace(np.log(1e-2), np.log(1e2), grid))
    scored = []
    for a in axes[0]:
        for b in axes[1]:
            for c in axes[2]:
                v = cost(np.array([a, b, c]))
                if np.isfinite(v):
                    scored.append((v, np.array([a, b, c])))
    if not scored:
        return PIDTuning(np.nan, np.nan, np.nan, np.inf, np.inf, float(budget), False)
    scored.sort(key=lambda x: x[0])
    best = None
    for _, start in scored[:3]:
        r = minimize(cost, start, method="Nelder-Mead", options={"maxiter": 400, "xatol": 1e-4, "fatol": 1e-9})
        if np.isfinite(r.fun) and (best is None or r.fun < best.fun):
            best = r
    kp, ki, kd = np.exp(best.x)
    itae, peak, stable, _ = itae_and_torque(P_theta, (kp, ki, kd), theta_d, t, derivative_filter)
    return PIDTuning(float(kp), float(ki), float(kd), itae, peak, float(budget), stable)


def total_variation_excess(y):
    """Oscillation measure: total variation beyond the net change, sum |dy| - |y_end - y_0|."""
    y = np.asarray(y, dtype=float)
    return float(np.sum(np.abs(np.diff(y))) - abs(y[-1] - y[0]))
