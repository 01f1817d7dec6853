"""Relative errors and the W_m cover check against closed forms."""

import numpy as np
import pytest

from replication.model.plant import PlantParameters, corner_plants, plant_ss, poles, scaled_plant
from replication.model.uncertainty import (binned_max, cover_check, distinct_curves, frequency_grid,
                                     relative_errors, sigma_max_stack, unbounded_frequencies)
from replication.robust.lti import refined_grid, relative_cluster
from replication.robust.ucover import relative_error
from replication.model.weights import magnitude, multiplicative_weight, performance_weight, template_parameters

NOM = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
W = np.logspace(-2, 4, 500)


@pytest.mark.parametrize("form", ["elementwise", "sigma"])
def test_uniform_scaling_gives_constant_error(form):
    """beta and eta scaled by c scale A(s) by c, so G_p = G / c and |G_p/G - 1| = |1/c - 1|."""
    p = scaled_plant(NOM, beta=1.25, eta=1.25)
    e = relative_errors(NOM, [p], W, form)
    np.testing.assert_allclose(e, abs(1 / 1.25 - 1), rtol=1e-9)
    np.testing.assert_allclose(relative_errors(NOM, [NOM], W, form), 0.0, atol=1e-12)


def test_high_frequency_limit_exceeds_W_m():
    """G ~ M^-1 / s^2 at high frequency, so the elementwise error tends to
    |(M_p^-1)_ij / (M^-1)_ij - 1| — and for the +-25 % box that exceeds |W_m(j inf)| = 0.25."""
    corners = corner_plants(NOM, 0.25)
    e = relative_errors(NOM, corners, [1e7], "elementwise")[..., 0]
    Minv = np.linalg.inv(NOM.matrices()[0])
    expected = np.array([np.abs(np.linalg.inv(c.matrices()[0]) / Minv - 1) for c in corners])
    np.testing.assert_allclose(e, expected, rtol=1e-6)
    Wm = multiplicative_weight(0.25, 1000, 50, 2)
    assert expected.max() > magnitude(Wm, [1e7])[0] * 5


def test_unbounded_only_without_damping():
    corners = corner_plants(NOM, 0.25)
    assert len(unbounded_frequencies(NOM, corners)) > 0
    damped = PlantParameters(NOM.beta, NOM.eta, NOM.omega, zeta=0.02)
    assert len(unbounded_frequencies(damped, corner_plants(damped, 0.25))) == 0


def test_cover_check_bands_and_bound():
    omega = np.logspace(0, 2, 201)
    errors = np.where((omega > 5) & (omega < 8), 3.0, 0.5)[None, None, None, :]
    c = cover_check(omega, errors, np.ones_like(omega))
    assert not c.bounded
    assert len(c.bands) == 1
    lo, hi = c.bands[0]
    assert 5 < lo < 5.2 and 7.8 < hi < 8
    assert c.max_ratio == pytest.approx(3.0)
    ok = cover_check(omega, errors, 4 * np.ones_like(omega))
    assert ok.bounded and ok.bands == () and ok.fraction_violated == 0
    assert not cover_check(omega, errors, 4 * np.ones_like(omega), unbounded_at=[6.0]).bounded


def test_two_relative_errors_agree_on_the_corner_plants():
    """model.uncertainty.relative_errors (polynomial matrices, (A - A_p) G_p) and robust.ucover.relative_error
    (state space, G^-1 (G_p - G) by a linear solve) are two computations of one quantity: the sigma form's
    maximum over the plants equals ucover's, and the elementwise (1, 1) entry equals ucover's on the SISO
    G_11. Damped, so that no pole lies on the grid."""
    nom = PlantParameters(NOM.beta, NOM.eta, NOM.omega, zeta=0.02)
    corners = corner_plants(nom, 0.25)[::7]
    w = np.logspace(-2, 3, 300)
    sigma = relative_errors(nom, corners, w, "sigma")[:, 0, 0].max(axis=0)
    np.testing.assert_allclose(relative_error([plant_ss(c) for c in corners], plant_ss(nom), w), sigma, rtol=1e-7)
    elem = relative_errors(nom, corners, w, "elementwise")[:, 0, 0].max(axis=0)
    siso = relative_error([plant_ss(c)[0, 0] for c in corners], plant_ss(nom)[0, 0], w)
    np.testing.assert_allclose(siso, elem, rtol=1e-7)


def test_sigma_closed_form_equals_svd():
    rng = np.random.default_rng(1)
    E = rng.normal(size=(40, 2, 2)) + 1j * rng.normal(size=(40, 2, 2))
    np.testing.assert_allclose(sigma_max_stack(E), np.linalg.svd(E, compute_uv=False)[:, 0], rtol=1e-10)
    # Equal singular values (a scaled unitary): the naive closed form loses half the digits here.
    U = np.array([[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]]) * np.exp(0.7j)
    np.testing.assert_allclose(sigma_max_stack(0.2 * U[None]), 0.2, rtol=1e-14)


def test_grid_is_refined_at_resonances():
    g = frequency_grid([NOM], 1e-2, 1e4, 100, n_dense=20)
    assert len(g) >= 100 + 2 * 20
    assert np.all(np.diff(g) > 0)
    for p in np.abs(poles(NOM)):
        assert np.min(np.abs(g - p)) / p < 0.01


def test_one_refined_grid_builder():
    """refined_grid = log grid union clusters (non-positive dropped), sorted and unique; frequency_grid
    is that builder with a relative cluster of n_dense points around each in-range pole magnitude."""
    base = np.logspace(-1, 2, 7)
    g = refined_grid(0.1, 100.0, 7, [np.array([-1.0, 0.0, 5.0, 5.0]), relative_cluster(10.0, 0.9, 1.1, 3)])
    np.testing.assert_array_equal(g, np.unique(np.r_[base, 5.0, 9.0, 10.0, 11.0]))
    centres = [c for c in np.abs(poles(NOM)) if 1e-2 < c < 1e4]
    got = frequency_grid([NOM], 1e-2, 1e4, 50, n_dense=5)
    assert np.all(np.isin(np.logspace(-2, 4, 50), got)) and np.all(np.diff(got) > 0)
    for c in centres:
        assert np.sum(np.abs(got / c - 1) <= 0.03 + 1e-12) >= 5


def test_binned_max_keeps_peaks_and_distinct_curves():
    w = np.logspace(0, 3, 5000)
    v = np.exp(-((np.log(w) - np.log(40)) ** 2) * 400)
    wb, vb = binned_max(w, v, 50)
    assert vb.max() == v.max()
    assert len(wb) <= 50
    e = np.stack([v, v, 2 * v])[:, None, None, :]
    assert distinct_curves(e) == (2, 3)


def test_performance_weight_template():
    Wp = performance_weight(1.1, 1.82, 2e-4 / 1.82)
    M, wb, A = template_parameters(Wp)
    assert M == pytest.approx(1.1) and wb == pytest.approx(1.82) and A == pytest.approx(2e-4 / 1.82)
    assert magnitude(Wp, [1e8])[0] == pytest.approx(1 / 1.1, rel=1e-6)
