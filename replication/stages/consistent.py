"""The consistent arm as the stages build it (``arm_model: consistent``, :mod:`replication.model.arm`).

One construction for every stage that uses it: the modal stage (its clamped frequencies, the
counterparts of the omega-bar_i of Eqs. 35-36) and the controller stages (through
:mod:`replication.stages.chain`, which re-exports these functions). A module of its own so that the
modal stage, which builds no loop, does not depend on the controller stages' code.
"""

from ..model.arm import assumed_modes_arm, hub_inertia_from_ratio
from ..model.beam import beam_data
from . import paper
from ..settings import settings


def consistent_arm(config, zeta, registry=None):
    """The assumed-modes arm of ``arm_model: consistent`` (:mod:`replication.model.arm`): the beam data of
    Sec. 4 under the first configured ``beam_data`` option (E, I, rho, l), the configured payload,
    J_h = J_m / n^2 = motor_ratio rho l^3 / 3 (the paper's J_m / (J_b n^2) = 1), the paper's two modes
    and modal damping ``zeta``. Its rows carry that ``beam_data`` option."""
    config = settings(config)
    sec, m_p = paper.section(config, registry), paper.payload_mass(config, registry)
    b = beam_data(sec, paper.printed_beam(registry), m_p, paper.motor_ratio(registry),
                  config.readings["beam_data"][0])
    return assumed_modes_arm(E=b.E, I=b.I, rho=b.rho, length=b.length,
                             J_h=hub_inertia_from_ratio(b.rho, b.length, paper.motor_ratio(registry)),
                             m_p=m_p, n_modes=paper.n_modes(registry), zeta=float(zeta))


def replace_modes(arm, n_modes):
    """The same consistent arm with ``n_modes`` assumed modes (e.g. 3 to check the neglected mode)."""
    return assumed_modes_arm(**arm.parameters, n_modes=n_modes, zeta=arm.zeta)
