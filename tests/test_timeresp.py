"""Step-response metrics against closed forms of a second-order system."""

import control
import numpy as np
import pytest

from replication.analysis.timeresp import decays, simulate, step_metrics


@pytest.mark.parametrize("zeta", [0.2, 0.5, 0.7])
def test_second_order_overshoot_and_final_value(zeta):
    wn = 3.0
    sys = control.tf([wn ** 2], [1, 2 * zeta * wn, wn ** 2])
    t = np.linspace(0, 30, 30001)
    y = simulate(sys, t, np.ones((1, t.size)) * 2.0)[0]
    m = step_metrics(t, y, 2.0, stable=True)
    assert m.overshoot == pytest.approx(100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta ** 2)), rel=1e-3)
    # final value of a step response equals the DC gain times the step
    assert y[-1] == pytest.approx(2.0 * control.dcgain(sys), rel=1e-6)
    assert abs(m.ss_error) < 1e-6


def test_first_order_rise_time_closed_form():
    tau = 0.5
    t = np.linspace(0, 10, 100001)
    y = simulate(control.tf([1], [tau, 1]), t, np.ones((1, t.size)))[0]
    assert step_metrics(t, y, 1.0, True).rise_time == pytest.approx(tau * np.log(9), rel=1e-3)


def test_unstable_and_decay():
    t = np.linspace(0, 5, 501)
    m = step_metrics(t, np.exp(t), 1.0, stable=False)
    assert not m.bounded and m.overshoot == np.inf
    assert decays(t, np.exp(-3 * t) * np.sin(5 * t))
    assert not decays(t, np.sin(5 * t))


@pytest.mark.parametrize("shift", [-1.0, 0.3, 200.0])
def test_step_input_path_is_the_one_step_recursion(shift, monkeypatch):
    """A constant input takes simulate's step path; it must give, bit for bit, the ZOH recursion
    x_{k+1} = Phi x_k + Gamma u_k written out here (stable, unstable, and overflowing to inf and
    NaN alike), and a one-state system's samples must equal the closed form (b / a)(1 - exp(-a t))."""
    from replication.analysis import timeresp
    taken = []
    step_path = timeresp._constant_input_states
    monkeypatch.setattr(timeresp, "_constant_input_states", lambda *a: taken.append(1) or step_path(*a))
    rng = np.random.default_rng(7)
    n = 6
    A = rng.standard_normal((n, n))
    A = A - (np.linalg.eigvals(A).real.max() - shift) * np.eye(n)
    B, C, D = rng.standard_normal((n, 2)), rng.standard_normal((3, n)), rng.standard_normal((3, 2))
    t = np.linspace(0.0, 8.0, 801)
    u = np.vstack([np.full_like(t, 0.7), np.full_like(t, -0.2)])
    expected = _zoh_recursion(control.ss(A, B, C, D), t, u)
    with np.errstate(over="ignore", invalid="ignore"):
        got = simulate(control.ss(A, B, C, D), t, u)
    assert taken == [1]                                # the step path ran
    assert np.array_equal(got, expected, equal_nan=True)
    if shift > 100:
        assert not np.isfinite(got[:, -1]).any()        # e^(200 t) overflows: inf and NaN, as the recursion
    a, b = 2.5, 1.5
    y = simulate(control.ss([[-a]], [[b]], [[1.0]], [[0.0]]), t, np.ones((1, t.size)))[0]
    assert np.allclose(y, b / a * (1 - np.exp(-a * t)), rtol=0, atol=1e-12)


def _zoh_recursion(sys, t, u):
    """The ZOH recursion x_{k+1} = Phi x_k + Gamma u_k written out (one system, one step at a time)."""
    import scipy.linalg
    A, B, C, D = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D))
    n, m = A.shape[0], B.shape[1]
    E = scipy.linalg.expm(np.block([[A, B], [np.zeros((m, n + m))]]) * (t[1] - t[0]))
    Phi, Gam = E[:n, :n], E[:n, n:]
    x, X = np.zeros(n), []
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(t.size):
            X.append(x)
            x = Phi @ x + Gam @ u[:, k]
        return C @ np.array(X).reshape(t.size, n).T + D @ u


@pytest.mark.parametrize("step", [True, False])
def test_many_systems_side_by_side_are_each_the_one_step_recursion(step, monkeypatch):
    """simulate_many over systems of orders 0 to 6 (stable, unstable, overflowing to inf and NaN), in
    chunks of 2 (the groups of orders 1 and 3 span two chunks): every response is, bit for bit, its own
    written-out recursion, and the one-state ones equal the closed form (b / a)(1 - exp(-a t)) of a
    step. A step takes the stacked path once per chunk; another input never does."""
    from replication.analysis import timeresp
    from replication.analysis.timeresp import simulate_many
    chunks = []
    stacked = timeresp._constant_input_states
    monkeypatch.setattr(timeresp, "_constant_input_states", lambda Phi, g, N: chunks.append(len(g)) or stacked(Phi, g, N))
    rng = np.random.default_rng(11)
    t = np.linspace(0.0, 6.0, 401)
    u = (np.vstack([np.full_like(t, 0.7), np.full_like(t, -0.2)]) if step
         else np.vstack([np.sin(t), t]))
    systems, first_order = [], []
    for i, (n, shift) in enumerate([(3, -1.0), (0, 0.0), (1, -2.5), (3, 0.4), (6, -0.3), (1, -0.5), (3, 150.0),
                                    (6, -2.0), (3, -0.1), (1, 0.8)]):
        if n == 0:
            systems.append(control.ss([], [], [], rng.standard_normal((2, 2))))
            continue
        A = rng.standard_normal((n, n))
        A = A - (np.linalg.eigvals(A).real.max() - shift) * np.eye(n)
        systems.append(control.ss(A, rng.standard_normal((n, 2)), rng.standard_normal((2, n)),
                                  rng.standard_normal((2, 2))))
        if n == 1:
            first_order.append(i)
    got = simulate_many(systems, t, u, chunk=2)
    assert sorted(chunks) == ([1, 2, 2, 2, 2] if step else [])        # orders 1: 3 systems, 3: 4, 6: 2
    assert len(got) == len(systems)
    for sys, y in zip(systems, got):
        assert np.array_equal(y, _zoh_recursion(sys, t, u), equal_nan=True)
    assert not np.isfinite(got[6][:, -1]).any()         # e^(150 t): inf and NaN, as the recursion
    if step:
        for i in first_order:
            sys = systems[i]
            a, b = -sys.A[0, 0], sys.B[0] @ u[:, 0]
            x = b / a * (1 - np.exp(-a * t))
            expected = np.outer(sys.C[:, 0], x) + (sys.D @ u[:, :1])
            assert np.allclose(got[i], expected, rtol=1e-10, atol=1e-12)


def test_responses_of_many_plants_are_each_plants_written_out_recursion():
    """responses_many on plants of two orders, one of them unstable, on two grids and in chunks of one
    plant: each (stable, theta, y_tip, tau) is, bit for bit, the written-out ZOH recursion of that
    plant's closed loops T and KS (tau the sum of KS's two outputs), the stability flag is the closed
    loop's, and no warning escapes (an unstable loop overflows)."""
    import warnings
    from replication.analysis.loops import closed_loop_maps, closed_loop_poles
    from replication.analysis.timeresp import responses, responses_many
    plants = []
    for seed, n, shift in ((5, 4, -0.5), (6, 2, -0.8), (1, 4, 25.0), (7, 4, -1.5)):
        rng = np.random.default_rng(seed)
        A = rng.standard_normal((n, n))
        A = A - (np.linalg.eigvals(A).real.max() - shift) * np.eye(n)
        plants.append(control.ss(A, rng.standard_normal((n, 2)), rng.standard_normal((2, n)), np.zeros((2, 2))))
    K = control.ss([[-3.0]], [[1.0, 0.5]], [[0.4], [0.1]], [[0.8, 0.0], [0.0, 0.2]])
    grids = [np.linspace(0.0, 40.0, 401), np.linspace(0.0, 1.0, 301)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        many = responses_many(plants, K, 0.61, grids, chunk=1)
        one = responses(plants[2], K, 0.61, grids[0])
    flags = []
    for G, per_grid in zip(plants, many):
        maps = closed_loop_maps(G, K)
        stable = bool(np.max(closed_loop_poles(G, K).real) < 0)
        flags.append(stable)
        for t, (st, theta, tip, tau) in zip(grids, per_grid):
            u = np.vstack([np.full_like(t, 0.61), np.zeros_like(t)])
            y = _zoh_recursion(maps["T"], t, u)
            with np.errstate(all="ignore"):
                tau_ref = np.sum(_zoh_recursion(maps["KS"], t, u), axis=0)
            assert st == stable
            for a, b in ((theta, y[0]), (tip, y[1]), (tau, tau_ref)):
                assert np.array_equal(a, b, equal_nan=True)
    assert flags == [True, True, False, True] and not np.isfinite(many[2][0][3][-1])   # it overflowed
    # the guard matters: summing the unstable loop's torques unguarded warns (inf - inf)
    with np.errstate(all="ignore"):
        ks = _zoh_recursion(closed_loop_maps(plants[2], K)["KS"], grids[0],
                            np.vstack([np.full_like(grids[0], 0.61), np.zeros_like(grids[0])]))
    with pytest.warns(RuntimeWarning):
        np.sum(ks, axis=0)
    assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(one[1:], many[2][0][1:]))


def test_simulate_many_rejects_a_bad_chunk():
    from replication.analysis.timeresp import simulate_many
    t = np.linspace(0.0, 1.0, 11)
    for bad in (0, -3, 2.5):
        with pytest.raises(ValueError, match=r"chunk: expected an integer >= 1"):
            simulate_many([control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])], t, np.ones((1, t.size)), chunk=bad)
