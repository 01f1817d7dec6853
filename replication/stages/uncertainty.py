"""Stage ``uncertainty``: relative errors of the corner plants (Fig. 6) and
whether W_m of Eq. 38 bounds them, under every uncertainty reading."""

import pandas as pd

from ..model.plant import freqresp_many
from ..claims.readings import (PLANT_AXES, UNCERTAINTY_AXES, axis_values, literal_plant_reading,
                               uncertainty_readings)
from ..tables import quantities_frame, quantity_row
from ..model.uncertainty import (binned_max, cover_check, distinct_curves, frequency_grid,
                           relative_errors, unbounded_frequencies)
from ..model.weights import magnitude, multiplicative_weight
from . import paper
from .plants import plants_from_table
from ..settings import settings



def W_m(registry=None):
    """W_m of Eq. 38 from its printed parameters."""
    return multiplicative_weight(**paper.weight_parameters("eq38.W_m", registry))


def compute(config, parameters, registry=None):
    """Tables of the uncertainty stage.

    Parameters
    ----------
    config : dict
    parameters : pandas.DataFrame
        The plants stage's ``parameters`` table.

    Returns
    -------
    dict of pandas.DataFrame
        ``quantities``; ``envelope`` (l_1 and |W_m| per reading, the maximum of
        l_1 in each of ``grid.envelope_bins`` log-spaced bins);
        ``violations`` (bands where l_1 > |W_m|); ``figure`` (every corner's
        elementwise relative error under the literal plant reading, for Fig. 6).
    """
    config = settings(config)
    g = config.grid
    Wm = W_m(registry)
    rows, env, viol = [], [], []
    cache = {}
    for r in uncertainty_readings(config.readings):
        pkey = tuple(axis_values(r)[a] for a in PLANT_AXES)
        if pkey not in cache:
            nominal, corners = plants_from_table(parameters, {a: r[a] for a in PLANT_AXES})
            omega = frequency_grid([nominal] + corners, g["w_min"], g["w_max"], g["n_points"], g["n_dense"])
            cache = {pkey: (nominal, corners, omega, unbounded_frequencies(nominal, corners),
                            freqresp_many(corners, omega))}
        nominal, corners, omega, unb, responses = cache[pkey]
        errors = relative_errors(nominal, corners, omega, r["relative_error"], responses)
        check = cover_check(omega, errors, magnitude(Wm, omega), unb)
        nd, total = distinct_curves(errors)
        unb_text = (f"; l_1 is unbounded at {len(unb)} undamped perturbed-pole frequencies "
                    f"({unb.min():.3g}-{unb.max():.3g} rad/s)") if len(unb) else ""
        ev = (f"max l_1/|W_m| = {check.max_ratio:.3g} at {check.worst_omega:.4g} rad/s; "
              f"l_1 > |W_m| on {100 * check.fraction_violated:.1f} % of {len(omega)} grid points: "
              f"{check.bands_text()}{unb_text}")
        rows.append(quantity_row("W_m_bounds_all", check.bounded, r, evidence=ev))
        rows.append(quantity_row("max_ratio_l1_W_m", check.max_ratio, r, evidence=ev))
        rows.append(quantity_row("some_curves_coincide", nd < total, r, evidence=(
            f"{nd} distinct curves among {total} ({len(corners)} plants x "
            f"{errors.shape[1] * errors.shape[2]} entries)")))
        for lo, hi in check.bands:
            viol.append({**axis_values(r), "omega_lo": lo, "omega_hi": hi})
        w_env, l1_env = binned_max(omega, check.l1, g["envelope_bins"])
        env.append(pd.DataFrame({**axis_values(r), "omega": w_env, "l1": l1_env,
                                 "W_m": magnitude(Wm, w_env)}))
    rows.append(quantity_row("W_u_gain", config.weights.W_u,
                             evidence="config weights.W_u (the paper gives none)"))
    return {"quantities": quantities_frame(rows),
            "envelope": pd.concat(env, ignore_index=True),
            "violations": pd.DataFrame(viol, columns=list(UNCERTAINTY_AXES) + ["omega_lo", "omega_hi"]),
            "figure": figure_curves(config, parameters, registry)}


def figure_curves(config, parameters, registry=None):
    """Elementwise relative errors of every corner plant for Fig. 6.

    Uses the literal plant reading (first configured options), on a
    log grid of ``grid.figure_points`` points (refined by ``grid.figure_dense``); one column per plant and entry.
    """
    config = settings(config)
    nominal, corners = plants_from_table(parameters, literal_plant_reading(config.readings))
    g = config.grid
    omega = frequency_grid([nominal] + corners, g["w_min"], g["w_max"], g["figure_points"], g["figure_dense"])
    errors = relative_errors(nominal, corners, omega, "elementwise")
    data = {"omega": omega, "W_m": magnitude(W_m(registry), omega)}
    n = errors.shape[1]
    for k in range(errors.shape[0]):
        for i in range(n):
            for j in range(n):
                data[f"p{k + 1:02d}_G{i + 1}{j + 1}"] = errors[k, i, j]
    return pd.DataFrame(data)
