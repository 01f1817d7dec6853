"""The plant against Eq. 41 transcribed from the paper, its state space, and Eqs. 9 / 13."""

import control
import numpy as np
import pytest

from replication.errors import ParameterError
from replication.model.modal import modal_model
from replication.model.plant import (PlantParameters, characteristic_polynomial, corner_plants, freqresp,
                               freqresp_many, inv_stack, physical_from_parameters, physical_plant, plant_ss, plant_tf, poles,
                               scaled_plant)
from replication.robust.lti import STABILITY_TOL, is_stable, on_imaginary_axis, stability_class

from .conftest import PAPER

PRINTED = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
W = np.array([0.05, 1.0, 7.0, 33.0, 150.0, 2000.0])


def eq41(b1, b2, e1, e2, w1, w2, s):
    """Eq. 41 with D(s) of Eq. 20, exactly as printed."""
    D = ((b1 + e1) * s ** 2 + b1 * w1 ** 2) * ((b2 + e2) * s ** 2 + b2 * w2 ** 2) - e1 * e2 * s ** 4
    return np.array([[(b2 + e2) * s ** 2 + b2 * w2 ** 2, -e2 * s ** 2],
                     [-e1 * s ** 2, (b1 + e1) * s ** 2 + b1 * w1 ** 2]]) / D


def test_tf_ss_and_inverse_equal_eq41():
    ref = eq41(1.15, 2.68, 0.83, -0.45, 10.2, 104.1, 1j * W)
    # Polynomial evaluation of entries as small as 3e-10 carries ~1e-9 relative rounding.
    np.testing.assert_allclose(plant_tf(PRINTED)(1j * W), ref, rtol=1e-8)
    np.testing.assert_allclose(plant_ss(PRINTED)(1j * W), ref, rtol=1e-8)
    np.testing.assert_allclose(freqresp(PRINTED, W), ref, rtol=1e-12)
    np.testing.assert_allclose(freqresp_many([PRINTED], W)[0], ref, rtol=1e-12)


def test_state_space_is_minimal_and_poles_are_roots_of_eq20():
    sys = plant_ss(PRINTED)
    assert sys.nstates == 4
    assert np.linalg.matrix_rank(control.ctrb(sys.A, sys.B)) == 4
    assert np.linalg.matrix_rank(control.obsv(sys.A, sys.C)) == 4
    b1, b2, e1, e2, w1, w2 = 1.15, 2.68, 0.83, -0.45, 10.2, 104.1
    D = np.polymul([b1 + e1, 0, b1 * w1 ** 2], [b2 + e2, 0, b2 * w2 ** 2])
    D = np.polysub(D, [e1 * e2, 0, 0, 0, 0])
    np.testing.assert_allclose(characteristic_polynomial(PRINTED), D, rtol=1e-12)
    by_imag = lambda p: p[np.argsort(p.imag)]
    np.testing.assert_allclose(by_imag(poles(PRINTED)), by_imag(np.roots(D)), rtol=1e-9)


def test_undamped_plant_is_marginal_damped_is_stable():
    assert stability_class(poles(PRINTED)) == "marginal"
    damped = PlantParameters(PRINTED.beta, PRINTED.eta, PRINTED.omega, zeta=0.01)
    assert stability_class(poles(damped)) == "stable"
    assert stability_class([1e-3 + 1j, -1]) == "unstable"


def test_one_stability_predicate_is_scale_aware():
    """|Re p| <= STABILITY_TOL max(1, |p|) is on the axis: relative above 1 rad/s, absolute below."""
    tol = STABILITY_TOL
    assert stability_class([-0.5 * tol * 1e4 + 1e4j]) == "marginal"     # within tol |p| of the axis
    assert stability_class([-2 * tol * 1e4 + 1e4j]) == "stable"
    assert stability_class([-0.5 * tol]) == "marginal"                 # |p| < 1: absolute band
    assert stability_class([-2 * tol]) == "stable"
    assert stability_class([2 * tol * 1e4 + 1e4j, -1]) == "unstable"
    assert stability_class([]) == "stable"
    p = np.array([-0.5 * tol * 1e4 + 1e4j, -1.0, 1j, -2 * tol])
    np.testing.assert_array_equal(on_imaginary_axis(p), [True, False, True, False])
    # is_stable: the same predicate; strict Re p < 0 by default (the H-infinity layer's test)
    near = control.ss([[-0.5 * tol]], [[1.0]], [[1.0]], [[0.0]])
    assert is_stable(near) and not is_stable(near, tol=tol)
    assert not is_stable(control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]]))


def test_three_mode_tf_matches_inverse():
    m = modal_model(**PAPER, n_modes=3)
    p = PlantParameters.from_modal(m, zeta=0.01)
    np.testing.assert_allclose(plant_tf(p)(1j * W), freqresp(p, W), rtol=1e-9)
    assert plant_ss(p).nstates == 6


def test_corner_plants():
    corners = corner_plants(PRINTED, 0.25)
    assert len(corners) == 64
    assert len({c.label for c in corners}) == 64
    factors = {tuple(np.round(np.r_[c.beta / PRINTED.beta, c.eta / PRINTED.eta, c.omega / PRINTED.omega], 12))
               for c in corners}
    assert len(factors) == 64
    assert all(set(f) <= {0.75, 1.25} for f in factors)
    with pytest.raises(ParameterError, match="box"):
        corner_plants(PRINTED, 1.0)


def test_physical_plant_agrees_with_eq18():
    """Eqs. 9 and 13 (tau -> theta, q) against Eq. 18 (Q = A(s)^-1 [1, 1]^T tau)."""
    m = modal_model(**PAPER)
    sys = physical_plant(m)
    assert sys.nstates == 6
    H = sys(1j * W)                                           # (outputs, 1, freq)
    G = freqresp(PlantParameters.from_modal(m), W)
    np.testing.assert_allclose(H[1:3, 0], G.sum(axis=1), rtol=1e-9)
    s = 1j * W
    theta = 1 / (m.J_tot * s ** 2 * (1 + np.sum(m.gamma[:, None] * m.alpha[:, None] * s ** 2
                                               / (s ** 2 + m.omega[:, None] ** 2), axis=0)))
    np.testing.assert_allclose(H[0, 0], theta, rtol=1e-9)
    np.testing.assert_allclose(H[3, 0], m.phi_tip @ H[1:3, 0], rtol=1e-12)


def test_one_physical_builder_from_model_and_from_parameters():
    """physical_plant (modal alpha, gamma) and physical_from_parameters (beta, eta via Eqs. 16-17)
    are one builder: with damping both equal the Eq. 18 response Q = A(s)^-1 [1, 1]^T tau, tip
    y(l) = phi^T Q (Eq. 3) and theta = (tau / J - sum gamma_i s^2 Q_i) / s^2 (Eq. 13)."""
    m = modal_model(**PAPER)
    zeta = 0.02
    params = PlantParameters.from_modal(m, zeta=zeta)
    a = physical_from_parameters(params, m.J_tot, m.phi_tip)(1j * W)          # (2, 1, F)
    b = physical_plant(m, zeta=zeta)(1j * W)                                   # (4, 1, F)
    Q = freqresp(params, W).sum(axis=1)                                        # Eq. 18 with damping
    s = 1j * W
    theta = (1 / m.J_tot - np.sum(m.gamma[:, None] * s ** 2 * Q, axis=0)) / s ** 2
    for H, tip_row in ((a, 1), (b, 3)):
        np.testing.assert_allclose(H[0, 0], theta, rtol=1e-9)
        np.testing.assert_allclose(H[tip_row, 0], m.phi_tip @ Q, rtol=1e-9)
    np.testing.assert_allclose(b[1:3, 0], Q, rtol=1e-9)
    with pytest.raises(ParameterError, match="zeta"):
        physical_plant(m, zeta=1.0)


def test_scaled_plant_and_inverse_stack():
    p = scaled_plant(PRINTED, beta=1.2, eta=0.8)
    np.testing.assert_allclose(p.beta, 1.2 * PRINTED.beta)
    np.testing.assert_allclose(p.eta, 0.8 * PRINTED.eta)
    rng = np.random.default_rng(0)
    A = rng.normal(size=(5, 3, 2, 2)) + 1j * rng.normal(size=(5, 3, 2, 2))
    np.testing.assert_allclose(inv_stack(A), np.linalg.inv(A), rtol=1e-10)


@pytest.mark.parametrize("kwargs", [{"omega": [10.2, -1]}, {"zeta": 1.5}, {"beta": [1.0]}])
def test_bad_plant_parameters(kwargs):
    base = dict(beta=[1.15, 2.68], eta=[0.83, -0.45], omega=[10.2, 104.1])
    with pytest.raises(ParameterError):
        PlantParameters(**{**base, **kwargs})
