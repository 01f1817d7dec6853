"""Stage ``timeresp``: angle step 0 -> theta_d (Fig. 11), tip deflection (Figs. 7, 12)
and torque (Fig. 14) for the nominal and perturbed plants, against the spec of Eq. 39.

Under the ``literal`` loop reading the loop of Eq. 41 has neither theta nor the
torque as a signal, so these quantities are undefined there; the ``physical``
reading simulates the single-torque arm of Eqs. 9 and 13.
"""

import control
import numpy as np
import pandas as pd

from ..claims.compare import UNDEFINED, UNSTABLE, unstable_evidence
from ..robust.lti import stability_class
from ..analysis.loops import closed_loop_poles
from ..model.plant import plant_ss
from ..claims.readings import is_literal
from ..claims.registry import entry
from ..tables import quantities_frame, quantity_row
from ..analysis.timeresp import decays, exact_final_angle, responses, steady_state_note, step_metrics, time_grid
from . import paper
from .chain import NO_PERTURBATION, consistent_loop_plant, loop_cases, published_controllers, replace_modes
from ..settings import settings

QUANTITIES = ("overshoot_nominal", "rise_time_nominal", "ss_error_nominal", "settling_time_nominal",
              "peak_torque_nominal", "spec_met_nominal", "spec_met_perturbed", "tip_vibration_suppressed",
              "tip_perturbed_larger", "torque_perturbed_larger", "higher_modes_negligible")


def higher_modes(config, K, theta_d, t, registry=None, arm=None):
    """Compare the physical loop with 2 and with 3 modes (modal model, literal modal reading; or, given
    ``arm``, the consistent assumed-modes arm with 2 and 3 modes).

    Returns
    -------
    (value, evidence)
        True/False, or :data:`UNDEFINED` when either closed loop is unstable.
    """
    config = settings(config)
    from ..model.beam import beam_data
    from ..model.modal import modal_model
    from ..model.plant import physical_plant
    from ..claims.readings import MODAL_AXES
    rd = config.readings
    lit = {a: rd[a][0] for a in MODAL_AXES}
    b = beam_data(paper.section(config, registry), paper.printed_beam(registry), paper.payload_mass(config, registry),
                  paper.motor_ratio(registry), lit["beam_data"])
    out = []
    for n in (2, 3):
        if arm is None:
            m = modal_model(**b.modal_kwargs(), n_modes=n, lambdas=lit["lambdas"],
                            normalisation=lit["normalisation"], payload_term=lit["payload_term"])
            P = physical_plant(m)
            P2 = control.ss(P.A, P.B, P.C[[0, n + 1]], P.D[[0, n + 1]]) * control.ss([], [], [], [[1.0, 1.0]])
        else:
            P2 = consistent_loop_plant("physical", replace_modes(arm, n))
        out.append(responses(P2, K, theta_d, t))
    (s2, th2, tip2, _), (s3, th3, tip3, _) = out
    if not (s2 and s3):
        return UNDEFINED, (f"the closed loop with 2 modes is {'stable' if s2 else 'unstable'} and with 3 modes "
                           f"{'stable' if s3 else 'unstable'}: the comparison needs both stable")
    d_th = np.max(np.abs(th3 - th2)) / np.max(np.abs(th2))
    d_tip = np.max(np.abs(tip3 - tip2)) / max(np.max(np.abs(tip2)), 1e-300)
    tol = config.time_response.higher_mode_tol
    return bool(max(d_th, d_tip) <= tol), (
        f"adding mode 3 changes theta by {100 * d_th:.2g} % and y(l) by {100 * d_tip:.2g} % of their peaks "
        f"(negligible if <= {100 * tol:g} %)")


def _modal_no_angle(case):
    if case.arm is not None:
        return ("the modal loop of the consistent arm measures q_1, q_2: the rigid-body mode (theta with q = 0, "
                "the null vector of K) is unobservable from them, so no theta_d step is defined or trackable, "
                "and the torque of such a step is undefined with it")
    p = np.linalg.eigvals(plant_ss(case.parameters).A)
    return ("the modal loop (Eq. 19: tau = u_1 + u_2, measured Q_1, Q_2) has no angle: the rigid-body mode "
            f"cancels in Eq. 19 (the smallest pole of G has |p| = {np.abs(p).min():.4g} rad/s, none at s = 0), so "
            "theta is unobservable from Q and Eq. 9 recovers it only through an open double integrator, "
            "theta = (beta_1 / J_tot)(1 + omega-bar_1^2 / s^2) Q_1; no theta_d step is defined or trackable, "
            "and the torque of such a step is undefined with it")


#: Why a loop reading has no theta step response (evidence of its undefined rows).
NO_ANGLE = {"literal": lambda case: ("the literal loop (unity feedback of Eq. 41's G, outputs Q_1, Q_2) has no "
                                  "angle theta and no torque signal"),
            "modal": _modal_no_angle}


def ss_error_evidence(m, theta_d, time_constant, horizon):
    """Evidence of the steady-state error of the metrics ``m`` of a stable loop (from its exact final value)."""
    return (f"steady-state error from the exact final value of the stable loop, theta_d (1 - T(0)) with T(0) "
            f"= C (-A)^-1 B + D of theta_d -> theta: {np.rad2deg(m.ss_error):.3g} deg (1 - T(0) = "
            f"{m.ss_error / theta_d:.3g}); "
            + steady_state_note(time_constant, horizon, m.horizon_error, np.rad2deg(1.0), "deg"))


def grid_accuracy(t, value):
    """Relative accuracy of a time read off the simulation grid ``t`` (a first crossing is located to one
    step): dt / value (NaN for a value that is not positive and finite)."""
    return float((t[1] - t[0]) / value) if np.isfinite(value) and value > 0 else np.nan


def spec_met(m, theta_d, sp):
    return bool(m.bounded and m.overshoot <= sp["overshoot"] and m.rise_time <= sp["rise_time"]
                and abs(m.ss_error) <= sp["ss_error_fraction"] * theta_d)


def compute(config, parameters, coefficients, registry=None):
    """Tables of the timeresp stage: ``quantities`` and ``curves`` (literal plant reading, physical loop)."""
    config = settings(config)
    Ks = published_controllers(registry)
    theta_d = np.deg2rad(float(entry("fig11.step_input", registry).published))
    tr = config.time_response
    t = time_grid(tr["horizon"], tr["n_steps"])
    sp = paper.spec(config, registry)
    rd = config.readings
    rows, curves = [], []
    hm = None
    for case in loop_cases(config, parameters, coefficients, registry):
        r, loop, Gl, Gpl = case.reading, case.loop, case.plant, case.perturbed
        if loop in ("literal", "modal"):
            ev = NO_ANGLE[loop](case)
            for q in QUANTITIES:
                if q != "higher_modes_negligible":
                    rows.append(quantity_row(q, UNDEFINED, r, evidence=ev))
            if not any(rw["quantity"] == "higher_modes_negligible" and rw["loop"] == loop for rw in rows):
                rows.append(quantity_row("higher_modes_negligible", UNDEFINED, {"loop": loop}, evidence=ev))
            continue
        s_n, th_n, tip_n, tau_n = responses(Gl, Ks["eq44"], theta_d, t)
        fv_n, tc_n = exact_final_angle(Gl, Ks["eq44"], theta_d, s_n)
        m_n = step_metrics(t, th_n, theta_d, s_n, final_value=fv_n)
        if Gpl is not None:
            s_p, th_p, tip_p, tau_p = responses(Gpl, Ks["eq44"], theta_d, t)
            fv_p, tc_p = exact_final_angle(Gpl, Ks["eq44"], theta_d, s_p)
            m_p = step_metrics(t, th_p, theta_d, s_p, final_value=fv_p)
        why = (f"closed loop with Eq. 44 is {'stable' if s_n else 'unstable'} (nominal) / "
               + (f"{'stable' if s_p else 'unstable'} (perturbed)" if Gpl is not None else "no perturbed plant")
               + f"; max Re nominal {closed_loop_poles(Gl, Ks['eq44']).real.max():.3g}")
        spec_txt = (f"spec: overshoot <= {sp['overshoot']:g} %, rise <= {sp['rise_time']:g} s, "
                    f"|e_ss| <= {100 * sp['ss_error_fraction']:g} % of theta_d (e_ss from the exact final value of a "
                    "stable loop); ")
        peak_n = float(np.max(np.abs(tau_n))) if s_n else np.inf
        if s_n:
            ess_n = why + "; " + ss_error_evidence(m_n, theta_d, tc_n, tr["horizon"])
            rows.append(quantity_row("overshoot_nominal", m_n.overshoot, r, evidence=why))
            rows.append(quantity_row("rise_time_nominal", m_n.rise_time, r, evidence=why,
                                     accuracy=grid_accuracy(t, m_n.rise_time)))
            rows.append(quantity_row("ss_error_nominal", np.rad2deg(m_n.ss_error), r, evidence=ess_n))
            rows.append(quantity_row("settling_time_nominal", m_n.settling_time, r, evidence=why))
            rows.append(quantity_row("peak_torque_nominal", peak_n, r, evidence=why))
            rows.append(quantity_row("spec_met_nominal", spec_met(m_n, theta_d, sp), r, evidence=spec_txt + ess_n))
            rows.append(quantity_row("tip_vibration_suppressed", bool(decays(t, tip_n)), r, evidence=why))
        else:
            # one rule for an unstable loop: no overshoot, rise time, error, torque or spec; the same evidence
            p_n = closed_loop_poles(Gl, Ks["eq44"])
            ev_u = unstable_evidence(p_n.real.max(), "nominal closed loop with Eq. 44", stability_class(p_n))
            for q in ("overshoot_nominal", "rise_time_nominal", "ss_error_nominal", "settling_time_nominal",
                      "peak_torque_nominal", "spec_met_nominal", "tip_vibration_suppressed"):
                rows.append(quantity_row(q, UNSTABLE, r, evidence=ev_u))
        if Gpl is None:
            for q in ("spec_met_perturbed", "tip_perturbed_larger", "torque_perturbed_larger"):
                rows.append(quantity_row(q, UNDEFINED, r, evidence=NO_PERTURBATION))
        elif s_p:
            ess_p = why + "; perturbed: " + ss_error_evidence(m_p, theta_d, tc_p, tr["horizon"])
            rows.append(quantity_row("spec_met_perturbed", spec_met(m_p, theta_d, sp), r,
                                     evidence=spec_txt + ess_p))
        else:
            p_p = closed_loop_poles(Gpl, Ks["eq44"])
            rows.append(quantity_row("spec_met_perturbed", UNSTABLE, r, evidence=unstable_evidence(
                p_p.real.max(), "perturbed closed loop with Eq. 44", stability_class(p_p))))
        if Gpl is not None and s_n and s_p:
            rms_n, rms_p = np.sqrt(np.mean(tip_n ** 2)), np.sqrt(np.mean(tip_p ** 2))
            rows.append(quantity_row("tip_perturbed_larger", bool(rms_p > rms_n), r,
                                     evidence=f"RMS tip deflection nominal {rms_n:.3g} m, perturbed {rms_p:.3g} m"))
            pk_p = float(np.max(np.abs(tau_p)))
            rows.append(quantity_row("torque_perturbed_larger", bool(pk_p > peak_n), r,
                                     evidence=f"peak torque nominal {peak_n:.3g} N m, perturbed {pk_p:.3g} N m"))
        elif Gpl is not None:
            ev = "a comparison of amplitudes is undefined when a closed loop is unstable: " + why
            rows.append(quantity_row("tip_perturbed_larger", UNDEFINED, r, evidence=ev))
            rows.append(quantity_row("torque_perturbed_larger", UNDEFINED, r, evidence=ev))
        if case.arm is None and hm is None:  # independent of the plant reading: computed once
            hm = higher_modes(config, Ks["eq44"], theta_d, t, registry)
            rows.append(quantity_row("higher_modes_negligible", hm[0], {"loop": loop, "arm_model": "printed"},
                                     evidence=hm[1]))
        if case.arm is not None:
            hc = higher_modes(config, Ks["eq44"], theta_d, t, registry, arm=case.arm)
            rows.append(quantity_row("higher_modes_negligible", hc[0], r, evidence=hc[1]))
        # the curves: literal plant and arm readings on the physical loop (literal/modal loops have no theta)
        is_base = is_literal({**r, "loop": rd["loop"][0]}, rd) and loop == "physical" and Gpl is not None
        if is_base:
            s40, th40, tip40, tau40 = responses(Gpl, Ks["eq40"], theta_d, t)
            curves.append(pd.DataFrame({"t": t, "theta_nominal": th_n, "theta_perturbed": th_p,
                                        "tip_nominal": tip_n, "tip_perturbed": tip_p, "tau_nominal": tau_n,
                                        "tau_perturbed": tau_p, "tip_eq40_perturbed": tip40}))
    curves = pd.concat(curves, ignore_index=True) if curves else pd.DataFrame(columns=[
        "t", "theta_nominal", "theta_perturbed", "tip_nominal", "tip_perturbed", "tau_nominal", "tau_perturbed",
        "tip_eq40_perturbed"])
    return {"quantities": quantities_frame(rows), "curves": curves}
