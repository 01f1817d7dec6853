"""Shared inputs of the controller stages: published controllers, downstream
plants, arm geometry and weights (all from the registry and the upstream tables)."""

import numpy as np

from ..analysis import controllers
from ..model.plant import scaled_plant
from ..claims.readings import MODAL_AXES
from ..claims.registry import entry
from ..tables import select
from ..model.weights import multiplicative_weight, performance_weight_coefficients
from . import paper
from .plants import plants_from_table
from ..settings import settings


def published_controllers(registry=None):
    """{"eq40": K, "eq44": K-hat} as printed."""
    return {"eq40": controllers.eq40(entry("eq40.K", registry).parameters),
            "eq44": controllers.eq44(entry("eq44.K_hat", registry).parameters)}


def nominal(parameters, reading):
    """Nominal plant of a downstream plant reading, from the plants stage's table."""
    return plants_from_table(parameters, reading)[0]


def perturbed(plant, registry=None):
    """The perturbed plant of Figs. 7, 11, 12, 14 (beta = 1.2 beta-bar, eta = 0.8 eta-bar)."""
    f = entry("fig7.perturbed_plant", registry).parameters
    return scaled_plant(plant, beta=f["beta"], eta=f["eta"], omega=f["omega"], label="perturbed")


def arm_geometry(reading, coefficients, registry=None):
    """(J_tot, phi_i(l)) for the physical loop: printed J_tot and the closed form
    phi_i(l) = (-1)^(i+1) 2 / sqrt(l) for printed parameters; the modal model's values otherwise."""
    if reading["plant_parameters"] == "printed":
        length = entry("beam.section", registry).si_value()[0]
        n = paper.n_modes(registry)
        return paper.printed_beam(registry)["J_tot"], 2 / np.sqrt(length) * (-1.0) ** np.arange(n)
    sel = select(coefficients, reading, MODAL_AXES).sort_values("mode")
    return float(sel["J_tot"].iloc[0]), sel["phi_tip"].to_numpy()


def weights(config, registry=None):
    """(W_m, W_p, W_u) of Eqs. 38, 39 and the configured constant W_u."""
    config = settings(config)
    Wm = multiplicative_weight(**paper.weight_parameters("eq38.W_m", registry))
    p = paper.weight_parameters("eq39.W_p", registry)
    Wp = performance_weight_coefficients(p["num_s"], p["num_0"], p["den_0"])
    return Wm, Wp, float(config.weights.W_u)
