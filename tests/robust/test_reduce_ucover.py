"""reduce and ucover against SLICOT examples and their defining inequalities."""

import control
import numpy as np
import pytest

from replication.robust import fit_magnitude, freqresp, hinfnorm, reduce, relative_error, ucover

from .conftest import case, ss_from


def test_ab09ad_example():
    d = case("bt_slicot_ab09ad_example")
    G = ss_from(d["inputs"])
    r = reduce(G, d["expected"]["NR"])
    np.testing.assert_allclose(r.hsv, d["expected"]["HSV"], atol=d["tolerance"]["HSV_abs"])
    err = hinfnorm(G - r.sys)[0]
    assert err <= r.error_bound
    assert r.error_bound == pytest.approx(2 * sum(d["expected"]["HSV"][5:]), abs=2e-4)


def test_ab09md_keeps_the_unstable_part():
    d = case("bt_slicot_ab09md_alpha_stable_part")
    G = ss_from(d["inputs"])
    r = reduce(G, d["expected"]["NR"], alpha=d["inputs"]["ALPHA"])
    np.testing.assert_allclose(r.hsv, d["expected"]["HSV"], atol=d["tolerance"]["HSV_abs"])
    assert r.n_unstable == 2
    assert hinfnorm(G - r.sys)[0] <= r.error_bound


def test_hsvd_two_state():
    d = case("bt_pycontrol_hsvd_2state")
    r = reduce(ss_from(d["inputs"]), 1)
    np.testing.assert_allclose(r.hsv, d["expected"]["HSV"], atol=10 ** -d["tolerance"]["decimal"])


def test_unstable_system_needs_room():
    G = control.ss(control.tf([1, 3], [1, -1]) * control.tf([1], [1, 3, 2]))
    with pytest.raises(ValueError, match="order"):
        reduce(G, 0)
    r = reduce(G, 2)
    assert r.n_unstable == 1 and r.order == 2
    assert np.sum(np.linalg.eigvals(r.sys.A).real > 0) == 1


def test_fit_recovers_eq38_weight():
    W = control.tf([0.25], [1]) * control.tf([1, 1000], [1, 50]) ** 2
    w = np.logspace(-2, 4, 200)
    f = fit_magnitude(w, np.abs(freqresp(W, w)[0, 0]), 2)
    np.testing.assert_allclose(np.sort(f.zeros), [1000, 1000], rtol=1e-5)
    np.testing.assert_allclose(np.sort(f.poles), [50, 50], rtol=1e-5)
    assert f.max_log_error < 1e-8


def test_ucover_bounds_on_a_denser_grid():
    G = control.tf([1], [1, 1])
    plants = [G * control.tf([1], [t, 1]) * k for t in (0.01, 0.05, 0.1) for k in (0.8, 1.0, 1.2)]
    r = ucover(plants, G, 2, omega=np.logspace(-2, 4, 120))
    dense = np.logspace(-2, 4, 5000)
    l = relative_error(plants, G, dense)
    assert np.all(r.magnitude(dense) >= l * (1 - 1e-9))
    W = control.ss(r.W)
    assert np.all(np.linalg.eigvals(W.A).real < 0)                           # stable
    assert np.all(np.roots(np.squeeze(r.W.num[0][0])).real < 0)              # minimum phase
    assert r.uncovered.size == 0


def test_ucover_reports_unbounded_frequencies():
    G = control.tf([1], [1, 0, 4])                            # undamped resonance at 2 rad/s
    Gp = control.tf([1], [1, 0, 4.84])                        # moved to 2.2 rad/s
    w = np.r_[np.logspace(-1, 1, 50), 2.2]
    r = ucover([Gp], G, 1, omega=np.sort(w))
    assert 2.2 in r.uncovered
