"""The consistent arm with m_p, EI, rho, J_h as real uncertain parameters
(replication.model.uncertain_arm): substitution into the LFT against the arm rebuilt from scratch,
and closed-form scalings of the natural frequencies."""

from itertools import product

import numpy as np
import pytest

from replication.errors import ParameterError
from replication.model.arm import assumed_modes_arm, hub_inertia_from_ratio
from replication.model.uncertain_arm import arm_at, arm_outputs, physical_parameters, uncertain_arm
from replication.robust.lti import freqresp

#: Sec. 4's steel link: E, I, rho, l, the hub at the paper's J_m / (J_b n^2) = 1, payload 0.25 kg.
DATA = dict(E=210e9, I=39.1e-12, rho=0.585, length=1.0, J_h=hub_inertia_from_ratio(0.585, 1.0), m_p=0.25)
BOX = 0.25
KEYS = {"m_p": "m_p", "EI": "E", "rho": "rho", "J_h": "J_h"}
W = np.array([0.07, 1.3, 9.0, 14.0, 40.0, 66.0, 150.0, 600.0])


def _values(arm, deltas):
    """{name: physical value} of ``deltas`` (EI as the product E I)."""
    out = {}
    for nm, d in deltas.items():
        v = arm.parameters[KEYS[nm]] * (1 + BOX * d)
        out[nm] = v * arm.parameters["I"] if nm == "EI" else v
    return out


def _rel(a, b):
    A, B = freqresp(a, W), freqresp(b, W)
    return float(np.max(np.abs(A - B) / np.maximum(np.abs(B), 1e-300)))


@pytest.mark.parametrize("n_modes, zeta", [(2, 0.005), (3, 0.02), (2, 0.0)])
def test_substitution_equals_the_arm_rebuilt_at_random_points_and_corners(n_modes, zeta):
    arm = assumed_modes_arm(**DATA, n_modes=n_modes, zeta=zeta)
    U = uncertain_arm(arm, BOX)
    rng = np.random.default_rng(7)
    points = [dict(zip(KEYS, s)) for s in product((-1.0, 1.0), repeat=4)]
    points += [dict(zip(KEYS, rng.uniform(-1, 1, 4))) for _ in range(6)]
    for d in points:
        assert _rel(U.sample(_values(arm, d)), arm_outputs(arm_at(arm, BOX, d))) < 1e-8, d


def test_repetitions_match_the_ranks_of_the_parameter_matrices():
    # M = J_h e1 e1' + rho M_rho + m_p v v': ranks 1, n + 1, 1; K = EI diag(0, ...): rank n
    for n in (2, 3):
        U = uncertain_arm(assumed_modes_arm(**DATA, n_modes=n), BOX)
        assert U.repetitions == {"J_h": 1, "rho": n + 1, "m_p": 1, "EI": n}


def test_stiffness_and_mass_scalings_move_the_frequencies_as_closed_forms_say():
    # undamped: EI -> (1 + b) EI scales every omega by sqrt(1 + b); rho, J_h, m_p all by (1 + b) scale M,
    # hence omega by 1 / sqrt(1 + b)
    arm = assumed_modes_arm(**DATA, n_modes=2)
    w0 = arm.free_frequencies()
    stiff = arm_at(arm, BOX, {"EI": 1.0})
    assert np.allclose(stiff.free_frequencies(), w0 * np.sqrt(1 + BOX), rtol=1e-10)
    heavy = arm_at(arm, BOX, {"rho": 1.0, "J_h": 1.0, "m_p": 1.0})
    assert np.allclose(heavy.free_frequencies(), w0 / np.sqrt(1 + BOX), rtol=1e-10)
    U = uncertain_arm(arm, BOX)
    poles = np.linalg.eigvals(U.sample(_values(arm, {"EI": 1.0})).A)
    assert np.allclose(np.sort(poles.imag[poles.imag > 1]), w0 * np.sqrt(1 + BOX), rtol=1e-9)


def test_the_damping_matrix_is_the_nominal_one():
    arm = assumed_modes_arm(**DATA, n_modes=2, zeta=0.02)
    assert np.array_equal(arm_at(arm, BOX, {"rho": -1.0, "EI": 1.0}).C, arm.C)


def test_bad_input_names_the_key():
    arm = assumed_modes_arm(**DATA, n_modes=2)
    with pytest.raises(ParameterError, match="names"):
        uncertain_arm(arm, BOX, names=("m_p", "E"))
    with pytest.raises(ParameterError, match="box"):
        uncertain_arm(arm, 0.0)
    with pytest.raises(ParameterError, match="box"):
        uncertain_arm(arm, 1.2)
    with pytest.raises(ParameterError, match="outputs"):
        uncertain_arm(arm, BOX, outputs=("theta", "tip"))
    with pytest.raises(ParameterError, match=r"deltas\['rho'\]"):
        physical_parameters(arm, BOX, {"rho": 1.5})
