"""The loops of the loop readings with the plant's beta_i, eta_i, omega-bar_i as real uncertain
parameters (the uncertain counterparts of :func:`replication.analysis.loops.loop_plant` and of the
S realisation :func:`replication.analysis.loops.closed_loop_poles` takes the poles of)."""

import numpy as np

from ..model.uncertain_plant import uncertain_physical, uncertain_plant
from ..robust.uncertain import as_uncertain, feedback
from .loops import LOOP_OPTIONS, SUM


def uncertain_loop(loop, nominal, box, J_tot=None, phi_tip=None):
    """The 2 x 2 uncertain plant a controller sees under a loop reading (printed arm).

    Returns
    -------
    replication.robust.Uncertain
    """
    if loop == "literal":
        return uncertain_plant(nominal, box)
    if loop == "modal":
        return uncertain_plant(nominal, box) * SUM
    if loop == "physical":
        return uncertain_physical(nominal, box, J_tot, phi_tip) * np.ones((1, 2))
    raise ValueError(f"loop: expected one of {', '.join(LOOP_OPTIONS)}, got {loop!r}")


def closed_loop(Gu, K):
    """S = (I + G K)^-1 as an uncertain system: its poles are the loop's."""
    return feedback(as_uncertain(np.eye(Gu.noutputs)), Gu * K)
