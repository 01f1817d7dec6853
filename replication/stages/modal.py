"""Stage ``modal``: beam-data consistency, eigenvalues and modal coefficients
(Sec. 2 and 4, Eqs. 4-17, 31-36) under every modal reading; and, under ``arm_model: consistent``,
the consistent arm's clamped frequencies, the counterparts of omega-bar_i (Eqs. 35-36)."""

import pandas as pd

from ..model.beam import beam_data, hub_inertia, total_inertia
from ..model.arm import clamped_tip_mass_frequencies
from ..model.modal import cantilever_lambdas, modal_model
from ..claims.readings import ANY, MODAL_AXES, modal_readings
from ..claims.registry import printed as as_printed
from ..tables import quantities_frame, quantity_row
from . import paper
from .consistent import consistent_arm
from ..settings import settings

COEFFICIENTS = ("lambda", "A", "A_eq7", "omega_cantilever", "Gamma", "omega", "alpha",
                "gamma", "beta", "eta", "phi_tip", "int_phi", "int_x_phi", "int_phi2")


def compute(config, registry=None):
    """Tables of the modal stage.

    Returns
    -------
    dict of pandas.DataFrame
        ``quantities`` (long format), ``coefficients`` (one row per modal
        reading and mode, with the beam data used), ``beam`` (beam data per
        ``beam_data`` reading).
    """
    config = settings(config)
    readings = config.readings
    sec = paper.section(config, registry)
    printed = paper.printed_beam(registry)
    m_p = paper.payload_mass(config, registry)
    ratio = paper.motor_ratio(registry)
    n = paper.n_modes(registry)
    rows, beams = [], []

    rows.append(quantity_row("I_section", sec.I * 1e12, evidence=(
        f"b h^3/12 = {sec.width * 1e3:g} x {sec.thickness * 1e3:g}^3 / 12 mm^4")))
    rows.append(quantity_row("rho_section", sec.rho, evidence=(
        f"density {sec.density:g} kg/m^3 x {sec.width:g} m x {sec.thickness:g} m "
        f"(the printed {as_printed('beam.rho', registry)} implies {printed['rho'] / (sec.width * sec.thickness):.0f} kg/m^3)")))
    for bd in readings["beam_data"]:
        b = beam_data(sec, printed, m_p, ratio, bd)
        rho = b.rho
        J_b = hub_inertia(rho, sec.length)
        rows.append(quantity_row("J_b_from_rho", J_b, {"beam_data": bd},
                                 evidence=f"rho l^3 / 3 with rho = {rho:.5g} kg/m"))
        rows.append(quantity_row("J_tot_from_J_b", total_inertia(b.J_b, ratio), {"beam_data": bd},
                                 evidence=f"(1 + {ratio:g}) J_b with J_b = {b.J_b:.5g} kg m^2"))
        beams.append({"beam_data": bd, "E": b.E, "I": b.I, "rho": b.rho, "length": b.length,
                      "J_b": b.J_b, "J_tot": b.J_tot, "m_p": b.m_p})

    roots = cantilever_lambdas(3)
    for i, lam in enumerate(roots, start=1):
        rows.append(quantity_row("lambda_root", lam, index=i,
                                 evidence="root of cos(l) cosh(l) = -1 (Brent, xtol 1e-15)"))
    # Quantities that depend on the eigenvalues only: three modes, l = 1 m per Eq. 7.
    for lam_opt in readings["lambdas"]:
        m3 = modal_model(sec.E, printed["I"], printed["rho"], sec.length, printed["J_tot"], m_p,
                         n_modes=3, lambdas=lam_opt, normalisation="renormalised")
        for i in (1, 2, 3):
            rows.append(quantity_row("A_eq7", m3.A_eq7[i - 1], {"lambdas": lam_opt}, index=i,
                                     evidence=f"1/sqrt(int_0^l phi^2 dx) with lambda = {m3.lambdas[i - 1]:.6g}"))
        for i in (2, 3):
            rows.append(quantity_row("omega_ratio", (m3.lambdas[i - 1] / m3.lambdas[0]) ** 2,
                                     {"lambdas": lam_opt}, index=i,
                                     evidence=f"(lambda_{i}/lambda_1)^2 = ({m3.lambdas[i - 1]:.6g}/{m3.lambdas[0]:.6g})^2"))

    # omega-bar_i is the one modal quantity with a counterpart on the consistent arm (the readings text of
    # arm_model): the printed model's omega rows carry arm_model = printed, the consistent arm's "consistent";
    # each only when its option is configured, as the controller stages' loop cases do.
    arms = list(readings["arm_model"])
    coeff_rows = []
    beam_by_reading = {b["beam_data"]: b for b in beams}
    for r in modal_readings(readings):
        b = beam_by_reading[r["beam_data"]]
        m = modal_model(b["E"], b["I"], b["rho"], b["length"], b["J_tot"], b["m_p"], n_modes=n,
                        lambdas=r["lambdas"], normalisation=r["normalisation"],
                        payload_term=r["payload_term"])
        for i in range(n):
            rec = {**r, "mode": i + 1, **{k: float(getattr(m, "lambdas" if k == "lambda" else k)[i]) for k in COEFFICIENTS},
                   **{k: b[k] for k in ("E", "I", "rho", "length", "J_tot", "m_p")}}
            coeff_rows.append(rec)
            ev = f"Gamma = {m.Gamma[i]:.4g}, alpha* = {m.alpha[i]:.4g}, gamma = {m.gamma[i]:.4g}"
            for q in ("beta", "eta"):
                rows.append(quantity_row(q, getattr(m, q)[i], r, index=i + 1, evidence=ev))
            if "printed" in arms:
                rows.append(quantity_row("omega", m.omega[i], {**r, "arm_model": "printed"}, index=i + 1,
                                         evidence=ev))
    if "consistent" in arms:
        rows += consistent_omega_rows(config, registry)
    coefficients = pd.DataFrame(coeff_rows, columns=list(MODAL_AXES) + ["mode"] + list(COEFFICIENTS)
                                + ["E", "I", "rho", "length", "J_tot", "m_p"])
    return {"quantities": quantities_frame(rows), "coefficients": coefficients,
            "beam": pd.DataFrame(beams)}


def consistent_omega_rows(config, registry=None):
    """Rows ``omega`` (index i) under ``arm_model: consistent``: the clamped frequencies (hub held,
    theta = 0) of the consistent arm of the controller stages (:func:`.consistent.consistent_arm`: the
    paper's two modes, the first configured ``beam_data`` option, which the rows carry; the other
    modal axes do not apply), the counterparts of omega-bar_i of Eqs. 35-36 (the zeros of tau -> theta).
    The evidence gives the exact root of the clamped beam-with-tip-mass frequency equation, which the
    Rayleigh-Ritz value approximates from above."""
    config = settings(config)
    arm = consistent_arm(config, 0.0, registry)       # damping does not enter the undamped frequencies
    p = arm.parameters
    clamped = arm.clamped_frequencies()
    exact = clamped_tip_mass_frequencies(p["E"], p["I"], p["rho"], p["length"], p["m_p"], arm.n_modes)
    reading = {**{a: ANY for a in MODAL_AXES}, "beam_data": config.readings["beam_data"][0],
               "arm_model": "consistent"}
    rows = []
    for i, (w, w_exact) in enumerate(zip(clamped, exact), start=1):
        rows.append(quantity_row("omega", w, reading, index=i, evidence=(
            f"clamped frequency (hub held, theta = 0) of the assumed-modes Lagrangian arm with {arm.n_modes} "
            f"modes (generalised eigenvalue of K_qq, M_qq; E = {p['E']:.4g} N/m^2, I = {p['I']:.4g} m^4, "
            f"rho = {p['rho']:.4g} kg/m, l = {p['length']:g} m, m_p = {p['m_p']:g} kg; J_h = {p['J_h']:.4g} "
            f"kg m^2 does not enter with the hub held); the exact root of the clamped beam-with-tip-mass "
            f"frequency equation (r = m_p/(rho l) = {p['m_p'] / (p['rho'] * p['length']):.4g}) is "
            f"{w_exact:.4f} rad/s, which it approaches from above ({(w / w_exact - 1) * 100:+.2f} %)")))
    return rows
