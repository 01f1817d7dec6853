"""Stage ``plants``: nominal plant, poles, Eq. 41 consistency and the corner
plants of Eq. 37 under every plant reading."""

import numpy as np
import pandas as pd

from ..model.plant import PlantParameters, corner_plants, freqresp, plant_ss, plant_tf, poles
from ..robust.lti import on_imaginary_axis, stability_class
from ..claims.readings import MODAL_AXES, PLANT_AXES, axis_values, plant_readings
from ..tables import quantities_frame, quantity_row, select
from . import paper
from ..settings import settings

#: Frequencies [rad/s] at which Eq. 41 is compared with Eq. 18 and the state space.
CHECK_FREQUENCIES = np.array([0.1, 1.0, 5.0, 20.0, 60.0, 200.0, 1000.0])


def nominal_plant(reading, coefficients, registry=None):
    """The nominal plant of a plant reading.

    Parameters
    ----------
    reading : dict
        A plant reading (see :func:`replication.readings.plant_readings`).
    coefficients : pandas.DataFrame
        The modal stage's ``coefficients`` table (for ``plant_parameters=computed``).
    """
    zeta = float(reading["damping"])
    if reading["plant_parameters"] == "printed":
        return paper.printed_plant(zeta, registry)
    sel = select(coefficients, reading, MODAL_AXES).sort_values("mode")
    if sel.empty:
        raise ValueError(f"modal coefficients: no row for reading {reading}")
    return PlantParameters(sel["beta"].to_numpy(), sel["eta"].to_numpy(), sel["omega"].to_numpy(),
                           zeta=zeta, label="nominal")


def _distinct_plants(plants, omega, rtol=1e-9):
    responses = np.array([freqresp(p, omega).ravel() for p in plants])
    scale = np.max(np.abs(responses), axis=0)
    keys = np.round(responses / scale / rtol)
    return len(np.unique(np.c_[keys.real, keys.imag], axis=0))


def compute(config, coefficients, registry=None):
    """Tables of the plants stage.

    Returns
    -------
    dict of pandas.DataFrame
        ``quantities``; ``parameters`` (nominal and corner plants per reading);
        ``poles`` (poles of every nominal plant).
    """
    config = settings(config)
    box = paper.uncertainty_box(config, registry)
    rows, params, pole_rows = [], [], []
    for r in plant_readings(config.readings):
        G = nominal_plant(r, coefficients, registry)
        p = poles(G)
        cls = stability_class(p)
        on_axis = p[on_imaginary_axis(p)]
        ev = (f"poles {', '.join(f'{q.real:.3g}{q.imag:+.4g}j' for q in sorted(p, key=lambda q: q.imag) if q.imag >= 0)}"
              f"; max Re = {p.real.max():.3g}; {len(on_axis)} on the imaginary axis")
        rows.append(quantity_row("G_stability", cls, r, evidence=ev))
        for q in p:
            pole_rows.append({**axis_values(r), "real": q.real, "imag": q.imag})
        tf = plant_tf(G)(1j * CHECK_FREQUENCIES)
        inv = freqresp(G, CHECK_FREQUENCIES)
        ss = plant_ss(G)(1j * CHECK_FREQUENCIES)
        dev = max(np.max(np.abs(tf - inv) / np.abs(inv).max()), np.max(np.abs(ss - inv) / np.abs(inv).max()))
        rows.append(quantity_row("eq41_equals_eq18", bool(dev < 1e-9), r, evidence=(
            f"max relative deviation of adj(A)/D (Eq. 41) and the 2n-state realisation from "
            f"A(j omega)^-1 (Eq. 18) at {len(CHECK_FREQUENCIES)} frequencies: {dev:.2g}")))
        corners = corner_plants(G, box)
        nd = _distinct_plants(corners, CHECK_FREQUENCIES)
        rows.append(quantity_row("n_distinct_corner_plants", nd, r, evidence=(
            f"{len(corners)} sign patterns of +-{100 * box:g} % on beta_i, eta_i, omega_i; "
            f"{nd} distinct frequency responses")))
        for k, c in enumerate([G] + corners):
            rec = {**axis_values(r), "plant": k, "label": c.label, "zeta": c.zeta}
            for i in range(c.n_modes):
                rec[f"beta{i + 1}"], rec[f"eta{i + 1}"], rec[f"omega{i + 1}"] = c.beta[i], c.eta[i], c.omega[i]
            params.append(rec)
    return {"quantities": quantities_frame(rows), "parameters": pd.DataFrame(params),
            "poles": pd.DataFrame(pole_rows)}


def plants_from_table(parameters, reading):
    """Rebuild (nominal, corners) of one plant reading from the ``parameters`` table."""
    sel = select(parameters, reading, PLANT_AXES).sort_values("plant")
    if sel.empty:
        raise ValueError(f"plant parameters: no rows for reading {reading}")
    n = sum(1 for c in sel.columns if c.startswith("beta"))
    out = [PlantParameters([row[f"beta{i}"] for i in range(1, n + 1)],
                           [row[f"eta{i}"] for i in range(1, n + 1)],
                           [row[f"omega{i}"] for i in range(1, n + 1)],
                           zeta=float(row["zeta"]), label=row["label"])
           for _, row in sel.iterrows()]
    return out[0], out[1:]

