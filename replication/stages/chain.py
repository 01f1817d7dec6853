"""Shared inputs of the controller stages: published controllers, downstream
plants, arm geometry and weights (all from the registry and the upstream tables)."""

from dataclasses import dataclass

import numpy as np

from ..analysis import controllers
from ..analysis.loops import loop_plant
from ..model.plant import scaled_plant
from ..claims.readings import ANY, MODAL_AXES, downstream_plant_readings
from ..claims.registry import entry
from ..tables import select
from ..model.weights import multiplicative_weight, performance_weight_coefficients
from . import paper
from .consistent import consistent_arm, replace_modes  # noqa: F401 (re-exported: redesign)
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


def printed_weights(registry=None):
    """(W_m, W_p) of Eqs. 38 and 39 as printed (no configuration: a stage that needs only these does
    not depend on ``weights.W_u``)."""
    Wm = multiplicative_weight(**paper.weight_parameters("eq38.W_m", registry))
    p = paper.weight_parameters("eq39.W_p", registry)
    Wp = performance_weight_coefficients(p["num_s"], p["num_0"], p["den_0"])
    return Wm, Wp


def weights(config, registry=None):
    """(W_m, W_p, W_u) of Eqs. 38, 39 and the configured constant W_u."""
    config = settings(config)
    Wm, Wp = printed_weights(registry)
    return Wm, Wp, float(config.weights.W_u)


def consistent_arm_outputs(arm, outputs=("theta", "y_tip")):
    """tau -> the named outputs of the consistent arm's state space (default theta and y(l))."""
    import control
    P = arm.state_space()
    names = list(P.output_labels)
    r = [names.index(o) for o in outputs]
    return control.ss(P.A, P.B, P.C[r], P.D[r])


def consistent_loop_plant(loop, arm):
    """The 2 x 2 loop plant of a loop reading on the consistent arm: ``physical`` measures theta and y(l),
    ``modal`` the modal coordinates q_1, q_2 (the arm with theta eliminated, :meth:`modal_state_space`:
    like Eq. 19 for the printed arm, the loop plant is what q sees, without the unobservable rigid mode);
    both apply tau = u_1 + u_2."""
    import control
    if loop == "physical":
        P = consistent_arm_outputs(arm, ("theta", "y_tip"))
    elif loop == "modal":
        M = arm.modal_state_space()      # theta eliminated, as Eq. 19 does: the rigid mode is unobservable from q
        P = control.ss(M.A, M.B, M.C[:2], M.D[:2])
    else:
        raise ValueError(f"loop: the consistent arm has the loops physical, modal, got {loop!r}")
    return P * control.ss([], [], [], [[1.0, 1.0]])


@dataclass(frozen=True)
class LoopCase:
    """One closed-loop case of the stability, mu and timeresp stages.

    Attributes
    ----------
    reading : dict
        Axis options of its rows (plant reading, ``loop``, ``arm_model``; ``"*"`` where an axis
        does not apply).
    plant : control.StateSpace
        The 2 x 2 plant the controller sees.
    perturbed : control.StateSpace or None
        The same loop with the perturbed plant of Fig. 7 (beta = 1.2 beta-bar, eta = 0.8 eta-bar), or None
        when the arm model has no beta, eta (``arm_model: consistent``).
    parameters : PlantParameters or None
        Eq. 41's parameters behind the case (None on the consistent arm).
    arm : AssumedModesArm or None
    """

    reading: dict
    plant: object
    perturbed: object
    parameters: object
    arm: object = None

    @property
    def loop(self):
        return self.reading["loop"]


#: Evidence of the rows a consistent-arm case cannot determine (Fig. 7's perturbation is of beta, eta).
NO_PERTURBATION = ("the perturbed plant of Fig. 7 scales beta and eta (Eqs. 31-34), which the consistent "
                   "arm model does not have (no diagonal-plus-rank-one form, see the readings text)")


def loop_cases(config, parameters, coefficients, registry=None, loops=None):
    """Every closed-loop case under the configured ``plant_parameters``, damping, ``loop`` and
    ``arm_model`` readings.

    The printed arm: each downstream plant reading times each loop (``arm_model`` = ``printed`` on the
    physical and modal loops, ``"*"`` on the literal loop, which is Eq. 41 itself). The consistent arm:
    once per damping (it does not use the plant parameters: ``plant_parameters``, ``lambdas``,
    ``normalisation`` and ``payload_term`` are ``"*"``; ``beam_data`` is its first option, the data it is
    built from), on the physical and modal loops configured.
    """
    config = settings(config)
    rd = config.readings
    loops = list(rd["loop"]) if loops is None else list(loops)
    arms = list(rd["arm_model"])
    out = []
    for pr in downstream_plant_readings(rd):
        G = nominal(parameters, pr)
        Gp = perturbed(G, registry)
        J, phi = arm_geometry(pr, coefficients, registry)
        for loop in loops:
            if loop != "literal" and "printed" not in arms:
                continue
            r = {**pr, "loop": loop, "arm_model": ANY if loop == "literal" else "printed"}
            out.append(LoopCase(r, loop_plant(loop, G, J, phi), loop_plant(loop, Gp, J, phi), G))
    if "consistent" in arms:
        for z in rd["damping"]:
            arm = consistent_arm(config, z, registry)
            for loop in loops:
                if loop == "literal":
                    continue
                r = {"plant_parameters": ANY, **{a: ANY for a in MODAL_AXES}, "beam_data": rd["beam_data"][0],
                     "damping": z, "loop": loop, "arm_model": "consistent"}
                out.append(LoopCase(r, consistent_loop_plant(loop, arm), None, None, arm))
    return out
