"""Stage ``pid``: the PID of App. C (Figs. 16-18), tuned by a stated reproducible method,
against the robust controller of Eq. 44."""

import numpy as np
import pandas as pd

from ..claims.compare import UNDEFINED
from ..analysis.loops import loop_plant
from ..model.plant import physical_from_parameters
from ..analysis.pid import pid_loop, total_variation_excess, tune_pid
from ..claims.readings import axis_values, downstream_plant_readings, is_literal
from ..claims.registry import entry
from ..tables import quantities_frame, quantity_row
from ..analysis.timeresp import responses, simulate, time_grid
from .chain import arm_geometry, nominal, published_controllers
from . import paper
from ..settings import settings


CURVE_COLUMNS = ["t", "theta_pid", "tip_pid", "tau_pid", "theta_robust", "tip_robust", "tau_robust"]


def torque_budget(J_tot, theta_d, rise_time):
    """Peak torque of the minimum-time (bang-bang) rigid-arm move to theta_d in ``rise_time``:
    4 J theta_d / t^2."""
    return 4.0 * J_tot * theta_d / rise_time ** 2


def compute(config, parameters, coefficients, registry=None):
    """Tables of the pid stage: ``quantities``, ``gains`` and ``curves`` (literal plant reading)."""
    config = settings(config)
    Kh = published_controllers(registry)["eq44"]
    theta_d = np.deg2rad(float(entry("fig11.step_input", registry).published))
    tr, pc = config.time_response, config.pid
    horizon = tr["horizon"]
    t = time_grid(horizon, tr["n_steps"])
    sp = paper.spec(config, registry)
    rd = config.readings
    rows, gains, curves = [], [], []
    for pr in downstream_plant_readings(rd):
        G = nominal(parameters, pr)
        J, phi = arm_geometry(pr, coefficients, registry)
        arm = physical_from_parameters(G, J, phi)                      # tau -> [theta, y(l)]
        s_r, th_r, tip_r, tau_r = responses(loop_plant("physical", G, J, phi), Kh, theta_d, t)
        if s_r:
            budget, source = float(np.max(np.abs(tau_r))), "the robust controller's peak torque"
        else:
            budget = torque_budget(J, theta_d, sp["rise_time_printed"])
            source = (f"4 J theta_d / t_r^2 with t_r = {sp['rise_time_printed']:g} s (the robust loop is unstable, so its peak "
                      "torque is no budget)")
        tun = tune_pid(arm, theta_d, t, budget, pc["derivative_filter"], pc["tuning_samples"])
        gains.append({**axis_values(pr), "kp": tun.kp, "ki": tun.ki, "kd": tun.kd, "itae": tun.itae,
                      "peak_torque": tun.peak_torque, "budget": budget, "stable": tun.stable})
        method = (f"minimum ITAE over {horizon:g} s, peak |tau| <= {budget:.3g} N m ({source}); "
                  f"Kp = {tun.kp:.4g}, Ki = {tun.ki:.4g}, Kd = {tun.kd:.4g}")
        is_base = is_literal(pr, rd)
        if not tun.stable:
            if is_base:
                nan = np.full_like(t, np.nan)
                curves.append(pd.DataFrame({"t": t, "theta_pid": nan, "tip_pid": nan, "tau_pid": nan,
                                            "theta_robust": th_r, "tip_robust": tip_r, "tau_robust": tau_r}))
            ev = "no PID on the search grid stabilises the arm under this reading; " + method
            for q in ("pid_kp", "pid_has_ss_error", "pid_angle_more_oscillatory", "pid_tip_more_oscillatory",
                      "pid_more_torque"):
                rows.append(quantity_row(q, UNDEFINED, pr, evidence=ev))
            continue
        rows.append(quantity_row("pid_kp", tun.kp, pr, evidence=method))
        y = simulate(pid_loop(arm, tun.kp, tun.ki, tun.kd, pc["derivative_filter"]), t, np.full((1, t.size), theta_d))
        th_p, tip_p, tau_p = y[0], y[1], y[2]
        e_ss = theta_d - th_p[-1]
        rows.append(quantity_row("pid_has_ss_error", bool(abs(e_ss) > sp["ss_error_fraction"] * theta_d), pr,
                                 evidence=f"PID steady-state error {np.rad2deg(e_ss):.3g} deg after {horizon:g} s "
                                          f"(error if > {100 * sp['ss_error_fraction']:g} % of theta_d); {method}"))
        if s_r:
            osc_a = total_variation_excess(th_p) > total_variation_excess(th_r)
            osc_t = total_variation_excess(tip_p) > total_variation_excess(tip_r)
            more_t = float(np.max(np.abs(tau_p))) > float(np.max(np.abs(tau_r)))
            rows.append(quantity_row("pid_angle_more_oscillatory", bool(osc_a), pr, evidence=method))
            rows.append(quantity_row("pid_tip_more_oscillatory", bool(osc_t), pr, evidence=method))
            rows.append(quantity_row("pid_more_torque", bool(more_t), pr, evidence=method))
        else:
            ev = ("the robust controller (Eq. 44) does not stabilise the single-torque arm, so the comparison "
                  f"is undefined; {method}")
            for q in ("pid_angle_more_oscillatory", "pid_tip_more_oscillatory", "pid_more_torque"):
                rows.append(quantity_row(q, UNDEFINED, pr, evidence=ev))
        if is_base:
            curves.append(pd.DataFrame({"t": t, "theta_pid": th_p, "tip_pid": tip_p, "tau_pid": tau_p,
                                        "theta_robust": th_r, "tip_robust": tip_r, "tau_robust": tau_r}))
    return {"quantities": quantities_frame(rows), "gains": pd.DataFrame(gains),
            "curves": pd.concat(curves, ignore_index=True) if curves else pd.DataFrame(columns=CURVE_COLUMNS)}
