"""Step-response metrics against closed forms of first- and second-order systems; the exact final value
(the DC gain by the final-value theorem) against closed forms, including loops far slower than the horizon."""

import control
import numpy as np
import pytest

from replication.analysis.timeresp import (dc_gain, decays, final_value, simulate, slowest_time_constant,
                                           steady_state_note, step_metrics)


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


# ---------------------------------------------------------------------------------------------
# The exact final value (issue 22: the error at the end of a horizon is not a steady state)
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("k, tau", [(1.0, 0.5), (0.37, 2.79e3), (-4.0, 1e-3)])
def test_final_value_of_a_first_order_system_is_its_gain(k, tau):
    """k / (tau s + 1) from rest: y(t) = k u (1 - e^{-t / tau}), final value k u, time constant tau; at the
    end of a 20 s horizon y = k u (1 - e^{-20 / tau}), which for tau = 2.79e3 s is 0.7 % of the final value."""
    sys = control.ss(control.tf([k], [tau, 1.0]))
    u = 0.61
    assert final_value(sys, [u])[0] == pytest.approx(k * u, rel=1e-12)
    assert slowest_time_constant(np.linalg.eigvals(sys.A)) == pytest.approx(tau, rel=1e-12)
    t = np.linspace(0.0, 20.0, 2001)
    y = simulate(sys, t, np.full((1, t.size), u))[0]
    assert y[-1] == pytest.approx(k * u * (1 - np.exp(-20.0 / tau)), rel=1e-9)
    m = step_metrics(t, y, k * u, True, final_value=final_value(sys, [u])[0])
    assert m.ss_error == pytest.approx(0.0, abs=1e-12 * abs(k * u))
    assert m.horizon_error == pytest.approx(k * u * np.exp(-20.0 / tau), rel=1e-9)
    assert m.final_value == pytest.approx(k * u, rel=1e-12)


@pytest.mark.parametrize("zeta, gain", [(0.2, 1.0), (0.7, 0.8), (1e-3, 1.25)])
def test_final_value_of_a_second_order_loop_is_its_dc_gain(zeta, gain):
    """g wn^2 / (s^2 + 2 zeta wn s + wn^2): DC gain g. With zeta = 1e-3 and wn = 3 rad/s the decay time
    constant 1 / (zeta wn) = 333 s exceeds the 20 s horizon: the response still rings there, by
    g u e^{-zeta wn t} at most, while the final value is exact; step_metrics' error uses it."""
    wn, u = 3.0, 2.0
    sys = control.ss(control.tf([gain * wn ** 2], [1.0, 2 * zeta * wn, wn ** 2]))
    fv = final_value(sys, [u])[0]
    assert fv == pytest.approx(gain * u, rel=1e-12)
    assert dc_gain(sys)[0, 0] == pytest.approx(gain, rel=1e-12)
    tc = slowest_time_constant(np.linalg.eigvals(sys.A))
    assert tc == pytest.approx(1.0 / (zeta * wn), rel=1e-9)
    t = np.linspace(0.0, 20.0, 4001)
    y = simulate(sys, t, np.full((1, t.size), u))[0]
    m = step_metrics(t, y, u, True, final_value=fv)
    assert m.ss_error == pytest.approx(u * (1 - gain), abs=1e-12)
    assert m.horizon_error == pytest.approx(u - y[-1], abs=0)
    assert abs(y[-1] - fv) <= abs(gain * u) * np.exp(-zeta * wn * 20.0) / np.sqrt(1 - zeta ** 2) + 1e-9
    note = steady_state_note(tc, 20.0, m.horizon_error)
    assert ("longer than the horizon" in note) == (tc > 20.0)
    assert f"time constant {tc:.3g} s" in note


def test_type_1_loop_has_zero_final_error_although_the_horizon_error_is_not():
    """Unity feedback around L = k / (s (s + 1)), k = 0.01: T = k / (s^2 + s + k), T(0) = 1 exactly (an
    integrator in the loop), so the steady-state error of a step is 0; but the slow closed-loop pole
    (-1 + sqrt(1 - 4k)) / 2 = -0.0101 rad/s (time constant 99 s) leaves most of the step undone after 20 s."""
    k, u = 0.01, np.deg2rad(35.0)
    L = control.ss(control.tf([k], [1.0, 1.0, 0.0]))
    loop = control.feedback(L, 1.0)                      # a state-space loop, not the closed-form tf
    p_slow = (-1.0 + np.sqrt(1.0 - 4.0 * k)) / 2.0
    tc = slowest_time_constant(np.linalg.eigvals(loop.A))
    assert tc == pytest.approx(-1.0 / p_slow, rel=1e-9) and tc > 20.0
    fv = final_value(loop, [u])[0]
    assert fv == pytest.approx(u, rel=1e-14, abs=0)      # theta_d T(0) with T(0) = 1
    t = np.linspace(0.0, 20.0, 2001)
    y = simulate(loop, t, np.full((1, t.size), u))[0]
    m = step_metrics(t, y, u, True, final_value=fv)
    assert abs(m.ss_error) <= 1e-14 * u
    # the error at the horizon, from the closed form of the two real poles p1, p2:
    # e(t) / u = (p1 e^{p2 t} - p2 e^{p1 t}) / (p1 - p2)
    p1, p2 = p_slow, (-1.0 - np.sqrt(1.0 - 4.0 * k)) / 2.0
    e20 = u * (p1 * np.exp(p2 * 20.0) - p2 * np.exp(p1 * 20.0)) / (p1 - p2)
    assert m.horizon_error == pytest.approx(e20, rel=1e-7) and m.horizon_error > 0.8 * u
    assert abs(m.horizon_error) > 0.01 * u               # the old rule would have called this an error
    assert "longer than the horizon" in steady_state_note(tc, 20.0, m.horizon_error)


def test_final_value_refuses_what_has_none():
    """No final value for an unstable or marginal system (the final-value theorem needs stability); a DC
    gain needs a nonsingular A; step_metrics refuses a non-finite final value; the messages say what was
    expected and what was got."""
    with pytest.raises(ValueError, match=r"final_value: expected a stable system .*got one that is unstable"):
        final_value(control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]]), [1.0])
    with pytest.raises(ValueError, match=r"final_value: expected a stable system .*got one that is marginal"):
        final_value(control.ss(control.tf([1.0], [1.0, 0.0])), [1.0])
    with pytest.raises(ValueError, match=r"final_value: expected an input of 2 values, got shape \(1,\)"):
        final_value(control.ss([[-1.0]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]]), [1.0])
    with pytest.raises(ValueError, match=r"dc_gain: expected a system without a pole at s = 0"):
        dc_gain(control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]]))
    with pytest.raises(ValueError, match=r"slowest_time_constant: expected stable poles"):
        slowest_time_constant([-1.0, 0.0])
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match=r"final_value: expected a finite number, got nan"):
        step_metrics(t, np.ones_like(t), 1.0, True, final_value=np.nan)
    # an unstable loop keeps its handling: unbounded, everything inf, with or without a final value
    m = step_metrics(t, np.exp(t), 1.0, False, final_value=None)
    assert not m.bounded and np.isinf(m.ss_error) and np.isinf(m.horizon_error) and np.isnan(m.final_value)
    # no final value given: the error at the horizon, as before
    m = step_metrics(t, 0.9 * np.ones_like(t), 1.0, True)
    assert m.ss_error == pytest.approx(0.1) and m.horizon_error == pytest.approx(0.1) and np.isnan(m.final_value)
    # a static system's DC gain is D
    assert np.array_equal(dc_gain(control.ss([], [], [], [[2.0, -1.0]])), np.array([[2.0, -1.0]]))
