"""Modal coefficients against closed forms of the clamped-free beam and the printed values."""

import numpy as np
import pytest
from scipy.integrate import quad

from replication.claims.compare import compare
from replication.errors import ParameterError
from replication.model.modal import cantilever_lambdas, modal_model, mode_mu, unit_shape

from .conftest import PAPER


def test_lambdas_solve_the_frequency_equation():
    lam = cantilever_lambdas(10)
    assert np.all(np.abs(np.cos(lam) * np.cosh(lam) + 1) / np.cosh(lam) < 1e-14)
    # Known roots (Blevins, Formulas for natural frequency, Table 8-1) and the asymptote (2i-1) pi/2.
    np.testing.assert_allclose(lam[:3], [1.87510407, 4.69409113, 7.85475744], atol=1e-8)
    np.testing.assert_allclose(lam[5:], (2 * np.arange(6, 11) - 1) * np.pi / 2, atol=1e-6)


@pytest.mark.parametrize("length", [1.0, 0.35, 2.7])
def test_closed_forms_of_normalised_modes(length):
    """Exact lambdas: int phi^2 = 1, phi(l) = +-2/sqrt(l), int x phi = 2 l^1.5 / lambda^2,
    int phi = 2 mu sqrt(l) / lambda."""
    m = modal_model(**{**PAPER, "length": length}, n_modes=8)
    lam = m.lambdas
    np.testing.assert_allclose(m.int_phi2, 1.0, rtol=1e-10)
    np.testing.assert_allclose(m.phi_tip, 2 / np.sqrt(length) * (-1.0) ** np.arange(8), rtol=1e-9)
    np.testing.assert_allclose(m.int_x_phi, 2 * length ** 1.5 / lam ** 2, rtol=1e-9)
    np.testing.assert_allclose(m.int_phi, 2 * mode_mu(lam) * np.sqrt(length) / lam, rtol=1e-9)
    np.testing.assert_allclose(m.A_eq7, 1 / np.sqrt(length), rtol=1e-10)


def test_orthonormality_by_independent_quadrature():
    m = modal_model(**PAPER, n_modes=4)
    gram = np.array([[quad(lambda x: m.shape(i, x) * m.shape(j, x), 0, 1, limit=200)[0]
                      for j in range(1, 5)] for i in range(1, 5)])
    np.testing.assert_allclose(gram, np.eye(4), atol=1e-9)


def test_high_modes_are_accurate():
    """Mode 20 (lambda ~ 61): the naive cosh - mu sinh form loses every digit here."""
    m = modal_model(**PAPER, n_modes=20)
    np.testing.assert_allclose(m.int_phi2[-1], 1.0, rtol=1e-9)
    np.testing.assert_allclose(abs(m.phi_tip[-1]), 2.0, rtol=1e-9)
    assert abs(unit_shape(m.lambdas[-1], 0.0)) < 1e-12        # clamped end


def test_payload_terms_closed_forms_for_another_beam():
    """Aluminium link, l = 0.5 m. Tip-mass term: Gamma_i = 4 m_p / (rho l) for every mode.
    Eq. 12 as printed: Gamma_i = +-4 mu_i m_p / (rho lambda_i), independent of l
    (it is dimensionally consistent only for l = 1 m)."""
    beam = dict(E=70e9, I=2e-11, rho=0.4, length=0.5, J_tot=0.05, m_p=0.1)
    tip = modal_model(**beam, n_modes=3, payload_term="tip_mass")
    np.testing.assert_allclose(tip.Gamma, 4 * 0.1 / (0.4 * 0.5), rtol=1e-9)
    printed = modal_model(**beam, n_modes=3, payload_term="printed")
    lam = printed.lambdas
    np.testing.assert_allclose(printed.Gamma, (-1.0) ** np.arange(3) * 4 * mode_mu(lam) * 0.1 / (0.4 * lam),
                               rtol=1e-9)
    # Eqs. 6, 10, 11, 14, 16, 17 from the closed forms above.
    w = (lam / 0.5) ** 2 * np.sqrt(70e9 * 2e-11 / 0.4)
    np.testing.assert_allclose(tip.omega_cantilever, w, rtol=1e-12)
    np.testing.assert_allclose(tip.omega, w / np.sqrt(1 + tip.Gamma), rtol=1e-12)
    alpha = 2 * 0.5 ** 1.5 / lam ** 2 / (1 + tip.Gamma)
    np.testing.assert_allclose(tip.alpha, alpha, rtol=1e-9)
    gamma = (0.4 * 2 * 0.5 ** 1.5 / lam ** 2 + 0.1 * 0.5 * 2 / np.sqrt(0.5) * (-1.0) ** np.arange(3)) / 0.05
    np.testing.assert_allclose(tip.gamma, gamma, rtol=1e-9)
    np.testing.assert_allclose(tip.beta, 0.05 / alpha, rtol=1e-9)
    np.testing.assert_allclose(tip.eta, 0.05 * gamma, rtol=1e-9)


def test_no_payload_leaves_cantilever_frequencies():
    m = modal_model(**{**PAPER, "m_p": 0.0}, n_modes=3)
    np.testing.assert_allclose(m.Gamma, 0.0, atol=1e-15)
    np.testing.assert_allclose(m.omega, m.omega_cantilever)


@pytest.mark.parametrize("value, published", [("omega", ("10.2", "104.1")), ("eta", ("0.83", "-0.45"))])
def test_printed_values_reproduced_with_exact_lambdas(value, published):
    """Eqs. 33-36 under the exact-lambda reading, with the printed-digits rule."""
    m = modal_model(**PAPER, lambdas="exact")
    for v, pub in zip(getattr(m, value), published):
        assert compare(pub, v, "digits").status == "reproduced", (value, v, pub)


def test_printed_beta_only_close():
    """Eqs. 31-32: beta_2 = 2.68 is not reproduced at the printed digits by either lambda reading."""
    for lam in ("exact", "printed"):
        m = modal_model(**PAPER, lambdas=lam)
        assert compare("2.68", m.beta[1], "digits").status == "close", (lam, m.beta[1])


def test_printed_lambdas_and_normalisation():
    m = modal_model(**PAPER, n_modes=3, lambdas="printed", normalisation="renormalised")
    np.testing.assert_allclose(m.lambdas, [1.88, 4.69, 7.85])
    np.testing.assert_allclose(m.int_phi2, 1.0, rtol=1e-12)
    assert abs(m.A_eq7[0] - 1) > 1e-3                          # rounding lambda breaks A_i = 1
    closed = modal_model(**PAPER, n_modes=3, lambdas="printed")
    np.testing.assert_allclose(closed.A, 1.0)
    assert not np.allclose(closed.int_phi2, 1.0, rtol=1e-4)


@pytest.mark.parametrize("kwargs, key", [({"m_p": -0.1}, "m_p"), ({"E": -1}, "E"), ({"length": 0}, "length"),
                                         ({"lambdas": "rounded"}, "lambdas"),
                                         ({"payload_term": "x"}, "payload_term"),
                                         ({"n_modes": 4, "lambdas": "printed"}, "n_modes")])
def test_bad_parameters_name_the_key(kwargs, key):
    with pytest.raises(ParameterError, match=key):
        modal_model(**{**PAPER, **{k: v for k, v in kwargs.items() if k in PAPER}},
                    **{k: v for k, v in kwargs.items() if k not in PAPER})
