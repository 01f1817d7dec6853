"""mu_peak: suprema over omega in [0, inf), against closed forms and dense sweeps by numpy alone."""

import control
import numpy as np
import pytest

from replication.robust import freqresp, hinfnorm
from replication.robust.peak import mu_peak

from ..independent_norm import sigma_max, swept_peak
from .conftest import seeded_rss


def second_order(zeta, w0):
    return control.ss(control.tf([w0 ** 2], [1, 2 * zeta * w0, w0 ** 2]))


def resonance_peak(zeta, w0):
    """Closed form: |H| peaks at w0 sqrt(1 - 2 zeta^2) with value 1 / (2 zeta sqrt(1 - zeta^2))."""
    return 1 / (2 * zeta * np.sqrt(1 - zeta ** 2)), w0 * np.sqrt(1 - 2 * zeta ** 2)


@pytest.mark.parametrize("seed", range(6))
def test_single_full_block_is_the_supremum_of_sigma_bar(seed):
    """One full block: mu = sigma-bar, so the peak is ||sys||_inf. Not against AB13DD (mu_peak takes
    AB13DD's peak frequency as a candidate): against sigma-bar by numpy's SVD alone."""
    rng = np.random.default_rng(seed)
    sys = seeded_rss(seed, int(rng.integers(2, 8)), 2, 3, strictly_proper=bool(seed % 2))
    sys = control.ss(sys.A - (max(0, np.linalg.eigvals(sys.A).real.max()) + 0.05) * np.eye(sys.nstates),
                     sys.B, sys.C, sys.D)
    got = mu_peak(sys, [[3, 2]])                 # Delta 3 x 2 full: M is 2 x 3
    # the bounds are sigma-bar at the reported frequency (a value of the function: at most its supremum)
    at = (np.linalg.svd(np.asarray(sys.D, dtype=float), compute_uv=False)[0] if np.isinf(got.frequency)
          else sigma_max(sys, got.frequency)[0])
    assert got.upper == pytest.approx(at, rel=1e-12)
    # the lower bound is |lambda| of an explicit perturbation (never above mu = sigma-bar); its power
    # iteration stops at a relative step of 1e-10, within 1e-10 r / (1 - r) of sigma-bar, r =
    # (sigma_2 / sigma_1)^2: 1e-6 holds unless the two largest singular values are within 5e-5
    assert at * (1 - 1e-6) <= got.lower <= at * (1 + 1e-12)
    # ... and at least the best value of a dense refined sweep (itself at most the supremum), less what
    # mu_peak's stated precision allows: the peak frequency to rtol = 1e-6, which costs a resonance of
    # the pole p a relative 0.5 (rtol |p| / |Re p|)^2 of its height (|1 / (jw - p)| near w = Im p)
    p = np.linalg.eigvals(sys.A)
    tol = 10 * 0.5 * (1e-6 * np.max(np.abs(p) / np.abs(p.real))) ** 2 + 1e-12
    assert got.upper >= swept_peak(sys)[0] * (1 - tol)


def test_a_lightly_damped_peak_that_a_1000_point_grid_misses():
    zeta, w0 = 1e-5, 7.3
    peak, wpk = resonance_peak(zeta, w0)
    G = control.append(second_order(zeta, w0), control.ss(control.tf([2.0], [1, 1])))
    grid = np.logspace(-2, 3, 1000)
    grid_max = np.abs(freqresp(G, grid)[0, 0]).max()
    assert grid_max < 0.05 * peak                                   # the grid misses it
    # from the system (candidates: poles, AB13DD peaks)
    got = mu_peak(G, [[1, 1], [1, 1]], omega=grid)
    assert got.upper == pytest.approx(peak, rel=1e-6)
    assert got.frequency == pytest.approx(wpk, rel=1e-6)
    # from frequency data alone, told only the poles: the zoom locates it
    got = mu_peak(lambda w: freqresp(G, w), [[1, 1], [1, 1]], omega=grid, poles=G.poles())
    assert got.upper == pytest.approx(peak, rel=1e-6)
    assert abs(got.frequency / wpk - 1) <= 1e-6


def test_diagonal_structure_of_a_diagonal_system_is_the_largest_channel_norm():
    """For diagonal M and Delta = diag(delta_1, delta_2), mu = max_i |M_ii| (closed form per channel)."""
    a, b = second_order(0.05, 3.0), second_order(0.2, 40.0)
    G = control.append(a, 3 * b)
    want = max(resonance_peak(0.05, 3.0)[0], 3 * resonance_peak(0.2, 40.0)[0])
    got = mu_peak(G, [[1, 1], [1, 1]])
    assert got.upper == pytest.approx(want, rel=1e-6)


def test_supremum_at_omega_zero_is_found():
    """W_p-like 1 / (s + 2e-4): sup |.| = 5000 at omega = 0, below any log grid."""
    W = control.ss(control.tf([1.0], [1.0, 2e-4]))
    got = mu_peak(lambda w: freqresp(W, w), [[1, 1]], omega=np.logspace(-3, 3, 100))
    assert got.upper == pytest.approx(5000.0, rel=1e-12)
    assert got.frequency == 0.0


def test_real_scalar_mu_is_discontinuous_at_zero():
    """A real scalar delta: mu(M) = |M| if M is real, else 0. For 1 / (s + 1) the only real value
    is at omega = 0, so the real-mu peak is 1, at omega = 0 exactly (a log grid alone gives 0)."""
    sys = control.ss(control.tf([1.0], [1.0, 1.0]))
    got = mu_peak(sys, [[-1, 0]])
    assert got.upper == pytest.approx(1.0, rel=1e-9)
    assert got.frequency == 0.0


def test_supremum_at_infinity_is_the_d_matrix():
    sys = control.ss(control.tf([3.0, 1.0], [1.0, 2.0]))          # |H| rises to 3 as omega -> inf
    got = mu_peak(sys, [[1, 1]])
    assert got.upper == pytest.approx(3.0, rel=1e-9)
    assert np.isinf(got.frequency)


def test_bad_input():
    with pytest.raises(ValueError, match="strictly stable"):
        mu_peak(control.ss(control.tf([1.0], [1.0, -1.0])), [[1, 1]])
    with pytest.raises(ValueError, match="rtol"):
        mu_peak(control.ss(control.tf([1.0], [1.0, 1.0])), [[1, 1]], rtol=0)
    with pytest.raises(ValueError, match="blk"):
        mu_peak(control.ss(control.tf([1.0], [1.0, 1.0])), [[1, 2, 3]])


def test_linfnorm_of_an_unstable_system_is_the_sup_of_its_frequency_response():
    """G = (s + 3) / (s^2 - s + 4): |G(jw)|^2 = (w^2 + 9) / ((4 - w^2)^2 + w^2), maximised in closed form
    by a bounded scalar search; H-infinity is inf (unstable), L-infinity is finite."""
    from scipy.optimize import minimize_scalar
    from replication.robust.lti import linfnorm
    G = control.ss(control.tf([1.0, 3.0], [1.0, -1.0, 4.0]))
    g2 = lambda w: (w ** 2 + 9) / ((4 - w ** 2) ** 2 + w ** 2)
    r = minimize_scalar(lambda w: -g2(w), bounds=(0, 10), method="bounded", options={"xatol": 1e-12})
    value, freq = linfnorm(G)
    assert value == pytest.approx(np.sqrt(-r.fun), rel=1e-9)
    assert freq == pytest.approx(r.x, rel=1e-5)
    assert np.isinf(hinfnorm(G)[0])
    assert np.isinf(linfnorm(control.ss(control.tf([1.0], [1.0, 0.0, 4.0])))[0])    # poles on the axis


def test_a_coupled_structured_peak_off_every_candidate_is_located():
    """A coupled 2 x 2 system, Delta = diag(delta_1, delta_2) complex: mu (two complex scalars: the
    D-scaling bound is exact) has its peak where no unstructured bound or pole frequency is; from
    frequency data alone on a 40-point grid, mu_peak finds the maximum of a 200000-point sweep around it."""
    from replication.robust import mussv
    G = control.ss(control.tf([[[1.0, 0.3], [0.8]], [[2.0], [1.0, 0.1]]],
                              [[[1.0, 0.05, 4.0], [1.0, 1.0]], [[1.0, 2.0], [1.0, 0.04, 1.0]]]))
    f = lambda w: freqresp(G, w)
    got = mu_peak(f, [[1, 1], [1, 1]], omega=np.logspace(-2, 2, 40), lower=True)
    dense = np.linspace(got.frequency * 0.98, got.frequency * 1.02, 200001)
    ref = mussv(f(dense), [[1, 1], [1, 1]], lower=False).upper
    assert got.upper >= ref.max() * (1 - 1e-9)
    assert got.upper <= ref.max() * (1 + 1e-7)
    assert abs(got.frequency / dense[np.argmax(ref)] - 1) <= 1e-5
    assert got.bracket[0] <= got.frequency <= got.bracket[1] and got.bracket[1] / got.bracket[0] - 1 <= 1e-6
    assert got.lower == pytest.approx(got.upper, rel=1e-6)
    # global: no higher peak anywhere on a wide dense sweep
    wide = mussv(f(np.logspace(-3, 3, 20001)), [[1, 1], [1, 1]], lower=False).upper
    assert got.upper >= wide.max() * (1 - 1e-9)


def test_a_supremum_at_zero_of_a_system_is_reported_at_zero():
    W = control.ss(control.tf([1.0, 3.0], [1.0, 2e-4]))          # |W| decreases from 15000 at omega = 0
    got = mu_peak(control.append(W, control.ss(control.tf([1.0], [1.0, 1.0]))), [[1, 1], [1, 1]])
    assert got.frequency == 0.0 and got.upper == pytest.approx(15000.0, rel=1e-12)


@pytest.mark.parametrize("points", [2, 3, 4, 6, 4.5])
def test_zoom_points_must_be_an_odd_integer_of_at_least_five(points):
    with pytest.raises(ValueError, match="zoom_points"):
        mu_peak(control.ss(control.tf([1.0], [1.0, 1.0])), [[1, 1]], zoom_points=points)


def test_a_one_point_grid_from_frequency_data():
    W = control.ss(control.tf([1.0], [1.0, 0.5]))
    got = mu_peak(lambda w: freqresp(W, w), [[1, 1]], omega=[])
    assert got.upper == pytest.approx(2.0, rel=1e-9) and got.frequency == 0.0
