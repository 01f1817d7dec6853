"""Step responses and their metrics (Figs. 11, 12, 14 and the spec of Eq. 39)."""

from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

from ..robust.lti import stability_class
from .loops import closed_loop_maps, closed_loop_poles



@dataclass(frozen=True)
class StepMetrics:
    """Metrics of a step response y(t) toward ``target``.

    Attributes
    ----------
    overshoot : float
        100 (max y - target) / target [%] (inf when unbounded).
    rise_time : float
        10 % to 90 % of the target [s] (inf if never reached).
    settling_time : float
        Last time |y - target| > 2 % of the target [s].
    ss_error : float
        Steady-state error, in the units of y: target - the exact final value when one was given
        (``final_value`` of :func:`step_metrics`), else target - y(t_end); inf when unbounded.
    bounded : bool
        False when the response grows without bound (closed loop unstable).
    horizon_error : float
        target - y(t_end), the error at the end of the horizon (inf when unbounded).
    final_value : float
        The exact final value ``ss_error`` rests on; NaN when none was given (or unbounded).
    """

    overshoot: float
    rise_time: float
    settling_time: float
    ss_error: float
    bounded: bool
    horizon_error: float = np.inf
    final_value: float = np.nan


def step_metrics(t, y, target, stable, final_value=None):
    """Metrics of ``y`` on ``t`` for a step to ``target``; ``stable`` from the closed-loop poles.

    Parameters
    ----------
    t, y : array_like
        Time grid [s] and the response on it.
    target : float
        The step.
    stable : bool
        Whether the closed loop is stable (by its poles).
    final_value : float, optional
        The exact final value lim y(t) of the stable loop (:func:`final_value`, the DC gain times
        the step); ``ss_error`` is target - final_value. Without it, ``ss_error`` is the error at the
        end of the horizon, which is a steady-state error only if the loop has settled by then.

    Returns
    -------
    StepMetrics

    Raises
    ------
    ValueError
        If ``final_value`` is given for a stable loop and is not a finite number.
    """
    y = np.asarray(y, dtype=float)
    if not stable or not np.all(np.isfinite(y)):
        return StepMetrics(np.inf, np.inf, np.inf, np.inf, False)
    if final_value is not None and not np.isfinite(final_value):
        raise ValueError(f"step_metrics: final_value: expected a finite number, got {final_value!r}")
    over = 100.0 * (np.max(y) - target) / target
    def first(level):
        k = np.flatnonzero(y >= level * target)
        return t[k[0]] if k.size else np.inf
    rise = first(0.9) - first(0.1)
    outside = np.flatnonzero(np.abs(y - target) > 0.02 * abs(target))
    settle = t[outside[-1]] if outside.size else 0.0
    e_h = float(target - y[-1])
    if final_value is None:
        return StepMetrics(float(over), float(rise), float(settle), e_h, True, e_h)
    return StepMetrics(float(over), float(rise), float(settle), float(target - final_value), True, e_h,
                       float(final_value))


def dc_gain(sys):
    """DC gain C (-A)^{-1} B + D of ``sys`` (outputs, inputs), by one linear solve (no simulation).

    Raises
    ------
    ValueError
        If A is singular (a pole at s = 0: no DC gain).
    """
    sys = control.ss(sys)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    if A.shape[0] == 0:
        return D.copy()
    try:
        return C @ np.linalg.solve(-A, B) + D
    except np.linalg.LinAlgError:
        raise ValueError(f"dc_gain: expected a system without a pole at s = 0, got a singular A "
                         f"({A.shape[0]} states)") from None


def final_value(sys, u):
    """Exact final value lim_{t -> inf} y(t) of a stable ``sys`` from rest for the constant input ``u``:
    (C (-A)^{-1} B + D) u by the final-value theorem (:func:`dc_gain`).

    Parameters
    ----------
    sys : control.LTI
        Stable (every pole in the open left half-plane, :func:`~replication.robust.lti.stability_class`).
    u : array_like
        Constant input (inputs,).

    Returns
    -------
    numpy.ndarray
        (outputs,).

    Raises
    ------
    ValueError
        If ``sys`` is not stable (no final value), or ``u`` has the wrong length.
    """
    sys = control.ss(sys)
    u = np.atleast_1d(np.asarray(u, dtype=float))
    if u.shape != (sys.ninputs,):
        raise ValueError(f"final_value: expected an input of {sys.ninputs} values, got shape {u.shape}")
    poles = np.linalg.eigvals(np.asarray(sys.A, dtype=float))
    cls = stability_class(poles)
    if cls != "stable":
        raise ValueError(f"final_value: expected a stable system (the final-value theorem), got one that is {cls} "
                         f"(max Re p = {np.max(poles.real):.3g} 1/s)")
    return dc_gain(sys) @ u


def slowest_time_constant(poles):
    """Time constant -1 / max Re p [s] of the slowest pole of a stable loop (0 without poles).

    Raises
    ------
    ValueError
        If some pole is not in the open left half-plane.
    """
    p = np.asarray(poles, dtype=complex)
    if p.size == 0:
        return 0.0
    if stability_class(p) != "stable":
        raise ValueError(f"slowest_time_constant: expected stable poles, got max Re p = {np.max(p.real):.3g} 1/s")
    return float(-1.0 / np.max(p.real))


def steady_state_note(time_constant, horizon, horizon_error, unit_scale=1.0, unit=""):
    """Evidence on the error at the end of the horizon of a stable loop whose exact final value is known.

    Returns ``"after the H s horizon the error is still E"`` and, when the slowest pole's time constant
    exceeds the horizon, that the loop is too slow for the horizon to show a steady state.
    """
    e = f"{unit_scale * horizon_error:.3g}{(' ' + unit) if unit else ''}"
    if time_constant > horizon:
        return (f"after the {horizon:g} s horizon the error is {e}, but the loop's slowest pole has time constant "
                f"{time_constant:.3g} s, longer than the horizon: within it the response is not in a steady state, "
                "so the steady-state error is the exact final value's")
    return (f"after the {horizon:g} s horizon the error is {e} (slowest pole's time constant {time_constant:.3g} s, "
            "within the horizon)")


def time_grid(horizon, n_steps):
    """Uniform time grid 0..``horizon`` [s] of ``n_steps`` samples (config ``time_response``)."""
    return np.linspace(0.0, horizon, n_steps)


def simulate(sys, t, u):
    """Response of ``sys`` from rest to inputs ``u`` (inputs, time) on a uniform grid ``t``.

    Zero-order-hold discretisation (Phi = e^{A dt}, Gamma = int_0^dt e^{A s} ds B, from
    one matrix exponential), exact for inputs constant between samples such as steps.

    Returns
    -------
    numpy.ndarray
        Outputs (outputs, time).
    """
    return simulate_many([sys], t, u)[0]


def simulate_many(systems, t, u, chunk=64):
    """:func:`simulate` of each of ``systems`` for the same inputs ``u`` (inputs, time) on ``t``.

    For a constant input (a step) the state recursions of systems of one order run side by side,
    ``chunk`` at a time: one stacked matrix-vector product per time step instead of one per system
    and step (the per-step call overhead was the whole cost of a Monte Carlo of small loops). The
    stacked product computes each system's product as one system alone does (one-state systems
    aside, where a scalar product can leave states of -0.0 that the output map turns into +0.0), so
    each system's outputs are bit for bit those of the one-step recursion of that system alone.

    Parameters
    ----------
    systems : sequence of control.LTI
        Systems with the same number of inputs.
    t : array_like
        Uniform time grid [s].
    u : array_like
        Inputs (inputs, time), the same for every system.
    chunk : int
        Systems of one order simulated together at most (memory: chunk x len(t) x order floats).

    Returns
    -------
    list of numpy.ndarray
        Outputs (outputs, time) of each system, in order.

    Raises
    ------
    ValueError
        If the inputs' shape does not match ``t``, ``t`` is not uniform, or ``chunk`` < 1.
    """
    if int(chunk) != chunk or chunk < 1:
        raise ValueError(f"simulate_many: chunk: expected an integer >= 1, got {chunk!r}")
    t = np.asarray(t, dtype=float)
    u = np.atleast_2d(np.asarray(u, dtype=float))
    if u.shape[1] != t.size:
        raise ValueError(f"simulate: expected inputs shaped (inputs, {t.size}), got {u.shape}")
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-9, atol=0):
        raise ValueError("simulate: expected a uniform time grid")
    mats = []
    for sys in systems:
        sys = control.ss(sys)
        A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
        n, m = A.shape[0], B.shape[1]
        E = scipy.linalg.expm(np.block([[A, B], [np.zeros((m, n + m))]]) * dt[0])
        mats.append((E[:n, :n], E[:n, n:], C, D))
    out = [None] * len(mats)
    constant = t.size > 1 and bool(np.all(u == u[:, :1]))
    with np.errstate(over="ignore", invalid="ignore"):
        if constant:
            by_order = {}
            for i, (Phi, _, _, _) in enumerate(mats):
                if Phi.shape[0]:
                    by_order.setdefault(Phi.shape[0], []).append(i)
            for idx in by_order.values():
                for j in range(0, len(idx), chunk):
                    part = idx[j:j + chunk]
                    X = _constant_input_states(np.stack([mats[i][0] for i in part]),
                                               np.stack([mats[i][1] @ u[:, 0] for i in part]), t.size)
                    for i, Xi in zip(part, X):
                        out[i] = mats[i][2] @ Xi.T + mats[i][3] @ u
        for i, (Phi, Gam, C, D) in enumerate(mats):
            if out[i] is not None:
                continue
            n = Phi.shape[0]
            x = np.zeros(n)
            X = np.empty((t.size, n))
            for k in range(t.size):
                X[k] = x
                x = Phi @ x + Gam @ u[:, k]
            out[i] = C @ X.T + D @ u
    return out


def _constant_input_states(Phi, g, N):
    """States x_0 = 0, x_{k+1} = Phi x_k + g for k < N of a stack of systems: Phi (m, n, n), g (m, n);
    returns (m, N, n). The recursion of :func:`simulate` for a constant input, with Gamma u formed once
    (it is the same product at every step) and each step written in place; the stacked product is,
    system by system, the matrix-vector product of one system alone."""
    m, n = g.shape
    X = np.empty((m, N, n))
    X[:, 0] = 0.0
    for k in range(N - 1):
        np.matmul(Phi, X[:, k, :, None], out=X[:, k + 1, :, None])
        X[:, k + 1] += g
    return X


def decays(t, y, tail=0.2, ratio=0.02):
    """True when max |y| over the last ``tail`` of the horizon is below ``ratio`` of max |y|."""
    y = np.abs(np.asarray(y, dtype=float))
    if not np.all(np.isfinite(y)) or y.max() == 0:
        return bool(np.all(np.isfinite(y)))
    k = int(len(t) * (1 - tail))
    return bool(y[k:].max() <= ratio * y.max())


def responses(G_loop, K, theta_d, t):
    """Step r = [theta_d, 0] of the physical loop u = K (r - y), y = G_loop u (Figs. 11, 12, 14).

    Parameters
    ----------
    G_loop : control.LTI
        The physical loop plant (outputs theta [rad], y(l) [m]; two inputs summed to tau).
    K : control.LTI
        2 x 2 controller.
    theta_d : float
        Angle step [rad].
    t : numpy.ndarray
        Uniform time grid [s].

    Returns
    -------
    (stable, theta, y_tip, tau)
        ``stable`` from the closed-loop poles; theta [rad], y(l) [m] and tau = u_1 + u_2 [N m]
        on ``t``.
    """
    return responses_many([G_loop], K, theta_d, [t])[0][0]


def responses_many(G_loops, K, theta_d, grids, chunk=64):
    """:func:`responses` of each loop plant with one controller, on each of several time grids.

    The closed loops are built once per plant and simulated side by side (:func:`simulate_many`).

    Parameters
    ----------
    G_loops : sequence of control.LTI
        Physical loop plants (as in :func:`responses`).
    K : control.LTI
        2 x 2 controller.
    theta_d : float
        Angle step [rad].
    grids : sequence of numpy.ndarray
        Uniform time grids [s].
    chunk : int
        Passed to :func:`simulate_many`.

    Returns
    -------
    list of list of tuple
        ``out[i][j]`` is ``responses(G_loops[i], K, theta_d, grids[j])``, bit for bit.
    """
    maps = [closed_loop_maps(G, K) for G in G_loops]
    stable = [stability_class(closed_loop_poles(G, K)) == "stable" for G in G_loops]
    out = [[None] * len(grids) for _ in G_loops]
    for j, t in enumerate(grids):
        u = np.vstack([np.full_like(t, theta_d), np.zeros_like(t)])
        with np.errstate(all="ignore"):
            ys = simulate_many([m["T"] for m in maps], t, u, chunk=chunk)
            us = simulate_many([m["KS"] for m in maps], t, u, chunk=chunk)
            for i, (y, uu) in enumerate(zip(ys, us)):
                out[i][j] = (stable[i], y[0], y[1], np.sum(uu, axis=0))
    return out


def exact_final_angle(G_loop, K, theta_d, stable):
    """Exact final value of theta for the step r = [theta_d, 0] of a stable physical loop, theta_d T(0)[0, 0]
    (T = G K (I + G K)^-1, T(0) by a linear solve: :func:`dc_gain`; the
    final-value theorem holds since the loop is stable, as ``stable`` says by the rule of
    :func:`responses`), and the slowest closed-loop pole's time constant
    [s]; (None, None) when the loop is not stable."""
    if not stable:
        return None, None
    fv = float(theta_d * dc_gain(closed_loop_maps(G_loop, K)["T"])[0, 0])
    return fv, slowest_time_constant(closed_loop_poles(G_loop, K))
