"""Stage ``pid``: the PID of App. C (Figs. 16-18), tuned by a stated reproducible search
(:func:`~replication.analysis.pid.tune_pid`), against the robust controller of Eq. 44."""

import numpy as np
import pandas as pd

from ..claims.compare import UNDEFINED
from ..model.plant import physical_from_parameters
from ..analysis.pid import SearchBox, pid_loop, total_variation_excess, tune_pid
from ..claims.readings import axis_values, is_literal
from ..claims.registry import entry
from ..tables import quantities_frame, quantity_row
from ..analysis.timeresp import (final_value, responses, simulate, slowest_time_constant, steady_state_note,
                                 time_grid)
from .chain import arm_geometry, consistent_arm_outputs, loop_cases, published_controllers
from . import paper
from ..settings import settings


CURVE_COLUMNS = ["t", "theta_pid", "tip_pid", "tau_pid", "theta_robust", "tip_robust", "tau_robust"]


def torque_budget(J_tot, theta_d, rise_time):
    """Peak torque of the minimum-time (bang-bang) rigid-arm move to theta_d in ``rise_time``:
    4 J theta_d / t^2."""
    return 4.0 * J_tot * theta_d / rise_time ** 2


PID_QUANTITIES = ("pid_kp", "pid_has_ss_error", "pid_angle_more_oscillatory", "pid_tip_more_oscillatory",
                  "pid_more_torque")


def _gains_row(reading, design, d, search):
    """One row of the ``gains`` table: a design of :func:`tune_pid` (None: not found) and the search record;
    ``family`` PID, PD (Ki = 0), PI (Kd = 0, N = 0) or P, ``at_edge`` its gains on an edge of the box
    (e.g. ``kp:max``, :attr:`~replication.analysis.pid.PIDSearch.at_edge`)."""
    if d is None:
        vals = {"family": "none", "kp": np.nan, "ki": np.nan, "kd": np.nan, "N": np.nan, "itae": np.inf,
                "peak_torque": np.inf, "stable": False, "stability": "none found", "max_re_pole": np.nan,
                "at_edge": ""}
    else:
        vals = {"family": d.family, "kp": d.kp, "ki": d.ki, "kd": d.kd, "N": d.N, "itae": d.itae,
                "peak_torque": d.peak_torque, "stable": d.stable, "stability": d.stability,
                "max_re_pole": d.max_re_pole,
                "at_edge": " ".join(f"{g}:{side}" for g, side in search.edges_of(design))}
    return {**axis_values(reading), "design": design, **vals, "budget": search.budget,
            "n_stabilising": search.n_stabilising, "least_peak_torque": search.least_peak_torque}


def _describe(d, box):
    """Gains and step metrics of a design, with the gains that sit on an edge of the search box."""
    edges = box.describe_edges(d.gains)
    gains = (f"Kp = {d.kp:.4g}, Ki = {d.ki:.4g}, Kd = {d.kd:.4g}, N = {d.N:.4g} rad/s" if d.kd != 0 else
             f"Kp = {d.kp:.4g}, Ki = {d.ki:.4g}, Kd = 0 (no derivative, so no filter)")
    return (f"{d.family}: {gains} "
            f"(ITAE {d.itae:.4g} rad s^2, peak |tau| {d.peak_torque:.3g} N m, max Re p = {d.max_re_pole:.3g} 1/s"
            + (f", barely stable: decay time constant {-1 / d.max_re_pole:.3g} s" if -1e-3 < d.max_re_pole < 0 else "")
            + (f"; {', '.join(edges)}: an optimum on the edge of its search box is a finding about the box, "
               "not a result" if edges else "") + ")")


def _by_family(search, attr):
    """Evidence: each family's best design ``attr`` (``budget_design`` or ``unconstrained``) by its ITAE."""
    out = []
    for f in search.families:
        d = getattr(f, attr)
        if d is None:
            out.append(f"{f.family} {'none stabilising' if not f.n_stabilising else 'none within the budget'}")
        else:
            edges = search.box.describe_edges(d.gains)
            out.append(f"{f.family} ITAE {d.itae:.4g} rad s^2" + (f" ({', '.join(edges)})" if edges else ""))
    return "; ".join(out)


def compute(config, parameters, coefficients, registry=None):
    """Tables of the pid stage: ``quantities``, ``gains`` (per reading, the designs ``budget`` and
    ``unconstrained`` of :func:`~replication.analysis.pid.tune_pid` and its search record) and
    ``curves`` (literal plant reading, the budget design).

    The claims use the budget design: the minimum-ITAE stabilising PID with peak |tau| within the
    torque budget, over the PID and the limits its box approaches (PD, PI, P: see
    :func:`~replication.analysis.pid.tune_pid`). Its steady-state error is the exact final value of the
    stable loop (theta_d (1 - T(0)), the final-value theorem), the error at the end of the horizon
    being evidence; a gain on a finite edge of the box is stated in the evidence, and ``pid_kp`` is
    undefined when Kp is (its value would be the bound). When the search finds stabilising PIDs but
    none within the budget, they are undefined and the evidence gives the least peak torque found
    against the budget and the best PID without the budget (one needing more than the budget is not
    the practical PID of App. C).
    """
    config = settings(config)
    Kh = published_controllers(registry)["eq44"]
    theta_d = np.deg2rad(float(entry("fig11.step_input", registry).published))
    tr, pc = config.time_response, config.pid
    box = SearchBox.from_settings(pc)
    horizon = tr["horizon"]
    t = time_grid(horizon, tr["n_steps"])
    sp = paper.spec(config, registry)
    rd = config.readings
    rows, gains, curves = [], [], []
    for case in loop_cases(config, parameters, coefficients, registry, loops=["physical"]):
        pr = {a: v for a, v in case.reading.items() if a != "loop"}   # the PID closes its own loop
        if case.arm is None:
            J, phi = arm_geometry(pr, coefficients, registry)
            arm = physical_from_parameters(case.parameters, J, phi)    # tau -> [theta, y(l)]
        else:
            J, arm = case.arm.total_inertia, consistent_arm_outputs(case.arm)
        s_r, th_r, tip_r, tau_r = responses(case.plant, Kh, theta_d, t)
        # The budget never depends on the robust controller: bounded by its peak torque, the PID could not
        # "use more torque" (App. C's claim) by construction.
        budget = torque_budget(J, theta_d, sp["rise_time_printed"])
        source = (f"4 J theta_d / t_r^2 with J = {J:.4g} kg m^2, t_r = {sp['rise_time_printed']:g} s, the minimum-time "
                  "rigid move" + (f"; the robust loop's peak torque is {float(np.max(np.abs(tau_r))):.3g} N m"
                                  if s_r else "; the robust loop is unstable"))
        search = tune_pid(arm, theta_d, t, budget, box, samples=pc.samples, starts=pc.starts, seed=pc.seed,
                          population=pc.population, generations=pc.generations,
                          local_evaluations=pc.local_evaluations, tuning_samples=pc.tuning_samples)
        tun, free = search.budget_design, search.unconstrained
        gains.append(_gains_row(pr, "budget", tun, search))
        gains.append(_gains_row(pr, "unconstrained", free, search))
        objective = f"minimum ITAE over {horizon:g} s of the {np.rad2deg(theta_d):g} deg step"
        limit = f"peak |tau| <= {budget:.3g} N m ({source})"
        is_base = is_literal(pr, rd)                                   # arm_model "*" or printed, literal plant
        if tun is None:
            if is_base:
                nan = np.full_like(t, np.nan)
                curves.append(pd.DataFrame({"t": t, "theta_pid": nan, "tip_pid": nan, "tau_pid": nan,
                                            "theta_robust": th_r, "tip_robust": tip_r, "tau_robust": tau_r}))
            if free is None:
                ev = (f"no stabilising PID found in the stated ranges under this reading, so no PID to compare "
                      f"({objective} with {limit}); {search.record()}")
            else:
                X = search.least_peak_torque
                ev = (f"stabilising PIDs exist under this reading, but none found within the torque budget: the least "
                      f"peak torque found is {X:.3g} N m against a budget of {budget:.3g} N m ({X / budget:.3g} times "
                      f"it; {source}), by {_describe(search.least_torque, box)}; the best PID found without the "
                      f"budget, {objective}: {_describe(free, box)}. "
                      "A PID needing more torque than the budget is not the practical PID of App. C, so the comparison "
                      "is not determinable (the claims use only a stabilising PID within the budget); "
                      f"{search.record()}")
            for q in PID_QUANTITIES:
                rows.append(quantity_row(q, UNDEFINED, pr, evidence=ev))
            continue
        method = (f"{objective} with {limit}: {_describe(tun, box)} (best of each family within the budget: "
                  f"{_by_family(search, 'budget_design')}); without the budget: "
                  + (_describe(free, box) if free is not None else "none found") + f"; {search.record()}")
        if "kp" in dict(box.edges(tun.gains)):   # the value would be the box's bound, not a result
            rows.append(quantity_row("pid_kp", UNDEFINED, pr, evidence=(
                f"the budget design's Kp = {tun.kp:.4g} is at the edge of the searched box [{box.kp[0]:g}, "
                f"{box.kp[1]:g}] N m/rad: its value is the box's bound, a finding about the box, not a result; "
                f"{method}")))
        else:
            rows.append(quantity_row("pid_kp", tun.kp, pr, evidence=method))
        loop = pid_loop(arm, *tun.gains)
        y = simulate(loop, t, np.full((1, t.size), theta_d))
        th_p, tip_p, tau_p = y[0], y[1], y[2]
        # the steady-state error of the stable loop is exact, by the final-value theorem: theta_d (1 - T(0)),
        # T(0) = C (-A)^-1 B + D; the error at the end of the horizon is evidence only (the loop may be far slower)
        e_ss = theta_d - float(final_value(loop, [theta_d])[0])
        note = steady_state_note(slowest_time_constant(np.linalg.eigvals(loop.A)), horizon, theta_d - th_p[-1],
                                 np.rad2deg(1.0), "deg")
        rows.append(quantity_row("pid_has_ss_error", bool(abs(e_ss) > sp["ss_error_fraction"] * theta_d), pr,
                                 evidence=f"PID steady-state error {np.rad2deg(e_ss):.3g} deg, the exact final value "
                                          f"of the stable loop (the design is a {tun.family}), theta_d (1 - T(0)) "
                                          f"with T(0) = C (-A)^-1 B + D of theta_d -> theta (error if > "
                                          f"{100 * sp['ss_error_fraction']:g} % of theta_d); {note}; {method}"))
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
