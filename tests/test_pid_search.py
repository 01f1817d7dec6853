"""The PID search of App. C (replication.analysis.pid.tune_pid) against closed-form mathematics.

Plants whose stabilising PIDs are known by hand:

* the double integrator 1 / (J s^2): with C(s) = Kp + Ki / s + Kd N s / (s + N) the closed-loop
  characteristic polynomial is J s^3 (s + N) + (Kp s + Ki)(s + N) + Kd N s^2
  = J s^4 + J N s^3 + (Kp + Kd N) s^2 + (Kp N + Ki) s + Ki N, and (all coefficients positive) Routh-Hurwitz
  for a quartic a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0 asks a3 a2 > a4 a1 and a1 (a3 a2 - a4 a1) > a3^2 a0, i.e.
  Kd N^2 > Ki and (Kp N + Ki)(Kd N^2 - Ki) > J N^3 Ki;
* (s - 1) / ((s - 2)(s + 1)): the characteristic polynomial chi(s) = (s - 2)(s + 1) s (s + N)
  + (s - 1)[(Kp s + Ki)(s + N) + Kd N s^2] has chi(1) = -2 * 1 * (1 + N) < 0 and a positive leading
  coefficient, so a real root lies in (1, inf) for every gain and every N > 0: no PID stabilises it
  (nor a PD, PI or P: their chi(1) = -2 (1 + N), -2 and -2);
* a plant with a pole at s = 0 (the double integrator): integral action forces int_0^inf e dt = 0 (the
  steady state needs tau = 0 and e = 0, so x_i = int e = 0), i.e. an overshoot that pays back the error of
  the rise, so a PD (Ki = 0) beats every PID of small Ki: the search must find Ki = 0 exactly;
* a first-order plant 1 / (s + 1) under a budget: the budget binds Kp theta_d (the torque at t = 0+, no
  derivative kick), and derivative action on the measurement only slows the rise, so a PI (Kd = 0) is best;
* a plant with an oscillator at 2 rad/s that tau does not reach: every loop keeps poles at +-2j.

Closed loops are rebuilt as transfer functions from the polynomials above and simulated with
control.forced_response, not with the module's own realisation and simulation.
"""

import control
import numpy as np
import pytest

from replication.analysis import pid
from replication.config import load_config
from replication.errors import ConfigError
from replication.robust.lti import stability_class

J = 0.39
THETA_D = np.deg2rad(35.0)
T = np.linspace(0.0, 20.0, 401)
BOX = pid.SearchBox(kp=(1e-3, 1e4), ki=(1e-4, 1e4), kd=(1e-3, 1e4), N=(1.0, 1e4))
SMALL = dict(samples=1024, starts=8, seed=7, population=20, generations=40, local_evaluations=200,
             tuning_samples=201)


def double_integrator(j=J):
    return control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0 / j]], [[1.0, 0.0]], [[0.0]])


def routh_double_integrator(kp, ki, kd, n, j=J):
    """Strict Routh-Hurwitz margins (both > 0 iff the loop around 1/(j s^2) is stable; the coefficients
    J, J N, Kp + Kd N, Kp N + Ki, Ki N are positive for positive gains)."""
    return kd * n ** 2 - ki, (kp * n + ki) * (kd * n ** 2 - ki) - j * n ** 3 * ki


def independent_loop(num_p, den_p, kp, ki, kd, n):
    """theta_d -> theta and theta_d -> tau of tau = C_e (theta_d - theta) - C_y theta around P = num_p / den_p,
    C_e = (Kp s + Ki) / s = n_e / d_e, C_y = Kd N s / (s + N) = n_y / d_y, as transfer functions written out
    by hand: chi = den_p d_e d_y + num_p (n_e d_y + n_y d_e), theta / theta_d = num_p n_e d_y / chi,
    tau / theta_d = den_p n_e d_y / chi. A term that is absent has no dynamics: Ki = 0 gives C_e = Kp / 1
    (a PD), Kd = 0 gives C_y = 0 / 1 (a PI); with both present
    chi = den_p s (s + N) + num_p [(Kp s + Ki)(s + N) + Kd N s^2]."""
    n_e, d_e = ([kp, ki], [1.0, 0.0]) if ki != 0 else ([kp], [1.0])
    n_y, d_y = ([kd * n, 0.0], [1.0, n]) if kd != 0 else ([0.0], [1.0])
    chi = np.polyadd(np.polymul(den_p, np.polymul(d_e, d_y)),
                     np.polymul(num_p, np.polyadd(np.polymul(n_e, d_y), np.polymul(n_y, d_e))))
    num_e = np.polymul(n_e, d_y)
    return control.tf(np.polymul(num_p, num_e), chi), control.tf(np.polymul(den_p, num_e), chi)


DI = ([1.0 / J], [1.0, 0.0, 0.0])                            # 1 / (J s^2) as polynomials


def independent_step(gains, t=T, plant=DI):
    theta, tau = independent_loop(*plant, *gains)
    y = control.forced_response(theta, t, np.full_like(t, THETA_D)).outputs
    u = control.forced_response(tau, t, np.full_like(t, THETA_D)).outputs
    return np.trapezoid(t * np.abs(THETA_D - y), t), np.max(np.abs(u))


def reported(search):
    return [d for d in (search.budget_design, search.unconstrained, search.least_torque, search.closest)
            if d is not None]


# ---------------------------------------------------------------------------------------------
# (a) the double integrator: stabilising set in closed form
# ---------------------------------------------------------------------------------------------
def test_stability_test_agrees_with_routh_hurwitz_on_the_double_integrator():
    """The search's stability test (normalised spectral abscissa below -1e-9) against the hand-derived
    Routh-Hurwitz conditions at 4000 gain vectors spread over the box (those within 1e-6 of the
    boundary left out)."""
    P = double_integrator()
    rng = np.random.default_rng(0)
    u = rng.uniform(size=(4000, 4))
    g = BOX.gains(u)
    a = pid.spectral_abscissa(P, g)
    m1, m2 = routh_double_integrator(*g.T)
    scale1 = g[:, 2] * g[:, 3] ** 2 + g[:, 1]
    scale2 = (g[:, 0] * g[:, 3] + g[:, 1]) * scale1 + J * g[:, 3] ** 3 * g[:, 1]
    clear = (np.abs(m1) > 1e-6 * scale1) & (np.abs(m2) > 1e-6 * scale2)
    routh = (m1 > 0) & (m2 > 0)
    assert 0.05 < routh.mean() < 0.95                          # both outcomes are exercised
    np.testing.assert_array_equal((a < -1e-9)[clear], routh[clear])


def test_search_finds_stabilising_pids_of_the_double_integrator_that_satisfy_routh_hurwitz():
    P = double_integrator()
    s = pid.tune_pid(P, THETA_D, T, 1.0, BOX, **SMALL)
    assert s.n_stabilising > 0 and s.budget_design is not None and s.unconstrained is not None
    for d in reported(s):
        assert d.stability == "stable"
        # the poles of the module's loop are the roots of the hand-derived polynomial (of the PD's, Ki = 0,
        # J s^3 + J N s^2 + (Kp + Kd N) s + Kp N: no integrator state)
        chi = ([J, J * d.N, d.kp + d.kd * d.N, d.kp * d.N + d.ki, d.ki * d.N] if d.ki else
               [J, J * d.N, d.kp + d.kd * d.N, d.kp * d.N])
        assert d.max_re_pole == pytest.approx(np.max(np.roots(chi).real), rel=1e-6, abs=1e-10)
        if d.ki:
            m1, m2 = routh_double_integrator(*d.gains)
            assert m1 > 0 and m2 > 0, d
        else:                                    # Routh-Hurwitz of the cubic: a2 a1 > a3 a0, i.e. Kd N^2 J > 0
            assert (J * d.N) * (d.kp + d.kd * d.N) > J * d.kp * d.N
        # each gain is in the box or exactly 0 (a limit searched as a family of its own)
        assert np.all(np.asarray([lo <= x <= hi or x == 0 for x, (lo, hi) in
                                  zip(d.gains, (BOX.kp, BOX.ki, BOX.kd, BOX.N))]))


# ---------------------------------------------------------------------------------------------
# (b) no PID stabilises (s - 1) / ((s - 2)(s + 1))
# ---------------------------------------------------------------------------------------------
def test_no_pid_stabilises_a_plant_with_a_rhp_zero_below_its_rhp_pole():
    P = control.ss(control.tf([1.0, -1.0], np.polymul([1.0, -2.0], [1.0, 1.0])))
    s = pid.tune_pid(P, THETA_D, T, 1.0, BOX, **SMALL)
    assert s.n_stabilising == 0 and s.n_stabilising_samples == 0 and s.n_stabilising_starts == 0
    assert s.budget_design is None and s.unconstrained is None and s.least_torque is None
    assert np.isinf(s.least_peak_torque)
    # the least unstable PID found still has the real root in (1, inf) the closed form promises
    assert s.closest.stability == "unstable" and s.closest.max_re_pole > 1.0
    assert np.isinf(s.closest.itae) and np.isinf(s.closest.peak_torque)
    # the record states the ranges and the effort
    assert s.box == BOX and s.samples == SMALL["samples"] and s.starts == SMALL["starts"]
    rec = s.record()
    assert "Kp in [0.001, 10000] N m/rad" in rec and "N in [1, 10000] rad/s" in rec
    assert "Ki in [0.0001, 10000]" in rec and "Kd in [0.001, 10000]" in rec
    assert f"{SMALL['samples']} Sobol points" in rec and "no stabilising PID found" in rec


# ---------------------------------------------------------------------------------------------
# (c) marginal loops are rejected
# ---------------------------------------------------------------------------------------------
def test_a_loop_with_poles_on_the_axis_is_marginal_not_stable():
    """J = 1, N = 1, Kp = Ki = 1, Kd = 1.5: chi = s^4 + s^3 + 2.5 s^2 + 2 s + 1 = (s^2 + 2)(s^2 + s + 0.5),
    poles +-j sqrt(2) and -0.5 +- 0.5j."""
    P = double_integrator(1.0)
    g = (1.0, 1.0, 1.5, 1.0)
    np.testing.assert_allclose(np.polymul([1, 0, 2], [1, 1, 0.5]), [1, 1, 2.5, 2, 1])
    poles = np.linalg.eigvals(pid.pid_loop(P, *g).A)
    assert stability_class(poles) == "marginal"
    assert np.min(np.abs(poles - 1j * np.sqrt(2))) < 1e-9
    assert pid.spectral_abscissa(P, g)[0] >= -1e-9
    itae, peak, stable, y = pid.itae_and_torque(P, g, THETA_D, T)
    assert not stable and y is None and np.isinf(itae)
    d = pid.evaluate_design(P, g, THETA_D, T)
    assert d.stability == "marginal" and not d.stable
    assert pid.tiered_cost(1.0, 0.1, pid.spectral_abscissa(P, g), 1.0)[0] >= pid.TIER_UNSTABLE
    m1, m2 = routh_double_integrator(*g, j=1.0)
    assert m1 > 0 and m2 == pytest.approx(0.0, abs=1e-12)     # on the Routh boundary


def test_search_rejects_loops_that_are_marginal_for_every_gain():
    """An oscillator at 2 rad/s that tau does not reach stays in every loop: every PID is marginal, so
    none is reported stabilising."""
    A = np.zeros((4, 4))
    A[0, 1] = 1.0
    A[2, 3], A[3, 2] = 1.0, -4.0
    P = control.ss(A, [[0.0], [1.0 / J], [0.0], [0.0]], [[1.0, 0.0, 1.0, 0.0]], [[0.0]])
    s = pid.tune_pid(P, THETA_D, T, 1.0, BOX, **SMALL)
    assert s.n_stabilising == 0 and s.budget_design is None and s.unconstrained is None
    assert s.closest.stability == "marginal"


# ---------------------------------------------------------------------------------------------
# (d) the budget is honoured; the reported responses are the loop's
# ---------------------------------------------------------------------------------------------
def test_budget_design_is_within_the_budget_by_an_independent_simulation():
    P = double_integrator()
    budget = 0.05
    s = pid.tune_pid(P, THETA_D, T, budget, BOX, **SMALL)
    d, free = s.budget_design, s.unconstrained
    assert d is not None and free is not None
    itae, peak = independent_step(d.gains)
    assert peak <= budget * (1 + 1e-6)
    assert d.peak_torque == pytest.approx(peak, rel=1e-6) and d.itae == pytest.approx(itae, rel=1e-6)
    itae_f, peak_f = independent_step(free.gains)
    # (its ITAE, about 1e-11 rad s^2 against THETA_D T^2 / 2 = 122 rad s^2 of no control, is rounding of e ~ 0)
    assert free.itae == pytest.approx(itae_f, rel=1e-6, abs=1e-9)
    assert free.peak_torque == pytest.approx(peak_f, rel=1e-6)
    assert free.itae <= d.itae and free.peak_torque > budget          # the budget binds
    assert s.least_peak_torque <= d.peak_torque
    assert s.budget == budget


@pytest.mark.parametrize("path", ["modal", "zoh"])
def test_step_batch_matches_an_independent_simulation(path, monkeypatch):
    """The search's batched step responses (the modal sum, and the zero-order-hold recursion it falls
    back to) equal python-control's of the transfer functions; an unstable loop gets inf."""
    if path == "zoh":
        monkeypatch.setattr(pid, "MODAL_CANCELLATION", 0.0)   # every response by the recursion
    P = double_integrator()
    gains = np.array([[2.0, 0.5, 1.0, 50.0], [0.3, 0.01, 0.4, 3.0], [10.0, 5.0, 3.0, 200.0], [1.0, 10.0, 0.01, 1.0]])
    theta, tau, absc = pid.step_batch(P, gains, THETA_D, T)
    assert np.all(absc[:3] < -1e-9) and absc[3] > 0 and np.all(np.isinf(theta[3])) and np.all(np.isinf(tau[3]))
    assert min(routh_double_integrator(*gains[3])) < 0      # Kd N^2 = 0.01 < Ki = 10
    for k, g in enumerate(gains[:3]):
        th_tf, tau_tf = independent_loop(*DI, *g)
        y = control.forced_response(th_tf, T, np.full_like(T, THETA_D)).outputs
        u = control.forced_response(tau_tf, T, np.full_like(T, THETA_D)).outputs
        np.testing.assert_allclose(theta[k], y, rtol=0, atol=1e-7 * THETA_D)
        np.testing.assert_allclose(tau[k], u, rtol=0, atol=1e-7 * np.max(np.abs(u)))


# ---------------------------------------------------------------------------------------------
# (e) determinism
# ---------------------------------------------------------------------------------------------
def test_same_seed_same_result():
    P = double_integrator()
    a = pid.tune_pid(P, THETA_D, T, 0.05, BOX, **SMALL)
    b = pid.tune_pid(P, THETA_D, T, 0.05, BOX, **SMALL)
    assert a == b
    assert np.array_equal(pid.sobol_starts(64, 3), pid.sobol_starts(64, 3))
    assert not np.array_equal(pid.sobol_starts(64, 3), pid.sobol_starts(64, 4))


# ---------------------------------------------------------------------------------------------
# (f) configuration
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("overrides, message", [
    ({"pid.kp_min": 10.0, "pid.kp_max": 1.0}, "config key 'pid.kp_max': expected a value > pid.kp_min = 10.0, got 1.0"),
    ({"pid.filter_min": 5.0, "pid.filter_max": 5.0},
     "config key 'pid.filter_max': expected a value > pid.filter_min = 5.0, got 5.0"),
    ({"pid.ki_min": -1.0}, "config key 'pid.ki_min': expected a value > 0, got -1.0"),
    ({"pid.kd_max": 0.0}, "config key 'pid.kd_max': expected a value > 0, got 0.0"),
    ({"pid.starts": 0}, "config key 'pid.starts': expected a value >= 1 and <= 10000, got 0"),
])
def test_bad_search_settings_get_one_line_errors(overrides, message):
    with pytest.raises(ConfigError) as err:
        load_config(None, overrides)
    assert str(err.value) == message and "\n" not in str(err.value)


def test_default_box_and_settings_reach_the_search():
    c = load_config(None)["pid"]
    box = pid.SearchBox.from_settings(c)
    assert box == pid.SearchBox(kp=(1e-3, 1e4), ki=(1e-4, 1e4), kd=(1e-3, 1e4), N=(1.0, 1e4))
    assert box.edges((1e4, 1.0, 1e-3, 50.0)) == (("kp", "max"), ("kd", "min"))
    with pytest.raises(ValueError, match="SearchBox.kp"):
        pid.SearchBox(kp=(1.0, 1.0), ki=(1e-4, 1e4), kd=(1e-3, 1e4), N=(1.0, 1e4))


# ---------------------------------------------------------------------------------------------
# (g) the limits the box approaches (Ki = 0, Kd = 0) are candidates; optima on the box's edge are flagged
# ---------------------------------------------------------------------------------------------
def test_loop_without_a_term_has_no_state_for_it():
    """A PD's loop (Ki = 0) has the poles of the hand-derived cubic J s^3 + J N s^2 + (Kp + Kd N) s + Kp N
    (no integrator pole at s = 0, which would make it marginal); a PI's (Kd = 0, N = 0) those of
    J s^3 + Kp s + Ki (here unstable: no s^2 term). The batched loop of a mixed batch has the same normalised
    spectral abscissae as the reduced loops, the decoupled states' -1 never being the maximum."""
    P = double_integrator()
    kp, kd, n, ki = 2.0, 1.5, 30.0, 0.7
    pd = pid.pid_loop(P, kp, 0.0, kd, n)
    assert pd.nstates == 3
    assert_same(np.linalg.eigvals(pd.A), np.roots([J, J * n, kp + kd * n, kp * n]))
    assert stability_class(np.linalg.eigvals(pd.A)) == "stable"
    pi_loop = pid.pid_loop(P, kp, ki, 0.0, 0.0)
    assert pi_loop.nstates == 3
    assert_same(np.linalg.eigvals(pi_loop.A), np.roots([J, 0.0, kp, ki]))
    p_loop = pid.pid_loop(P, kp, 0.0, 0.0, 0.0)
    assert p_loop.nstates == 2
    assert_same(np.linalg.eigvals(p_loop.A), np.roots([J, 0.0, kp]))
    gains = np.array([[kp, 0.0, kd, n], [kp, ki, 0.0, 0.0], [kp, ki, kd, n], [kp, 0.0, 0.0, 0.0]])
    a = pid.spectral_abscissa(P, gains)
    for k, g in enumerate(gains):
        p = np.linalg.eigvals(pid.pid_loop(P, *g).A)
        assert a[k] == pytest.approx(np.max(p.real / np.maximum(1.0, np.abs(p))), rel=1e-9, abs=1e-12)
    # the PD's step response of the batched search equals python-control's of the hand-built loop
    theta, tau, _ = pid.step_batch(P, gains[:1], THETA_D, T)
    th_tf, tau_tf = independent_loop(*DI, kp, 0.0, kd, n)
    np.testing.assert_allclose(theta[0], control.forced_response(th_tf, T, np.full_like(T, THETA_D)).outputs,
                               rtol=0, atol=1e-7 * THETA_D)


def assert_same(got, want, rtol=1e-8):
    got, want = np.sort_complex(np.asarray(got, dtype=complex)), np.sort_complex(np.asarray(want, dtype=complex))
    assert got.size == want.size
    for p in want:
        assert np.min(np.abs(got - p)) <= rtol * max(1.0, abs(p)), (p, got)


def test_best_controller_of_the_double_integrator_is_a_pd_with_ki_exactly_zero():
    """Around 1 / (J s^2) with a budget of 1 N m the minimum-ITAE controller is a PD: the search reports
    Ki = 0 exactly (not the box's floor 1e-4), its ITAE and peak torque are those of the hand-built PD loop,
    and the PID family's own optimum sits on the floor of Ki and is flagged there (it approaches the PD)."""
    P = double_integrator()
    s = pid.tune_pid(P, THETA_D, T, 1.0, BOX, **SMALL)
    d = s.budget_design
    assert d is not None and d.ki == 0.0 and d.family == "PD" and d.kd > 0 and d.N > 0
    itae, peak = independent_step(d.gains)
    assert d.itae == pytest.approx(itae, rel=1e-6) and d.peak_torque == pytest.approx(peak, rel=1e-6)
    assert peak <= 1.0 * (1 + 1e-6)
    assert [f.family for f in s.families] == ["PID", "PD", "PI", "P"]
    in_pid = s.family("PID").budget_design
    assert in_pid is not None and in_pid.ki > 0
    assert ("ki", "min") in BOX.edges(in_pid.gains)               # the PID's optimum: on the floor of Ki
    assert d.itae < in_pid.itae and d is s.family("PD").budget_design
    assert not s.edges_of("budget")                                # the PD's optimum is inside the box
    # PI and P do not stabilise 1 / (J s^2): chi = J s^3 + Kp s + Ki and J s^2 + Kp lack terms
    assert s.family("PI").n_stabilising == 0 and s.family("P").n_stabilising == 0
    assert s.n_stabilising == sum(f.n_stabilising for f in s.families)
    assert "PD (Ki = 0: " in s.record() and "P (Ki = Kd = 0: " in s.record()


def test_best_controller_of_a_first_order_plant_under_a_budget_is_a_pi():
    """Around 1 / (s + 1) with a budget of 0.5 N m: Kd = 0 and N = 0 exactly, the loop that of the
    hand-built PI (ITAE, peak torque, poles of s^2 + (1 + Kp) s + Ki)."""
    P = control.ss(control.tf([1.0], [1.0, 1.0]))
    s = pid.tune_pid(P, THETA_D, T, 0.5, BOX, **SMALL)
    d = s.budget_design
    assert d is not None and d.family == "PI" and d.kd == 0.0 and d.N == 0.0 and d.ki > 0
    itae, peak = independent_step(d.gains, plant=([1.0], [1.0, 1.0]))
    assert d.itae == pytest.approx(itae, rel=1e-6) and d.peak_torque == pytest.approx(peak, rel=1e-6)
    assert d.max_re_pole == pytest.approx(np.max(np.roots([1.0, 1.0 + d.kp, d.ki]).real), rel=1e-9)
    assert d.itae <= s.family("PID").budget_design.itae
    assert "N" not in [g for g, _ in s.edges_of("budget")]          # N of a PI is no edge: there is no filter


def test_optimum_on_the_edge_of_the_box_is_flagged():
    """Without a budget the ITAE of the double integrator keeps falling as Kp grows (the step's initial
    torque Kp theta_d is free): the optimum sits at the ceiling of Kp, which the result lists in
    ``at_edge`` and describes as the edge of the searched box."""
    P = double_integrator()
    s = pid.tune_pid(P, THETA_D, T, 1.0, BOX, **SMALL)
    free = s.unconstrained
    assert free is not None and ("unconstrained", "kp", "max") in s.at_edge
    assert ("kp", "max") in s.edges_of("unconstrained")
    assert np.log(BOX.kp[1] / free.kp) <= pid.EDGE_RTOL * np.log(BOX.kp[1] / BOX.kp[0])
    text = BOX.describe_edges(free.gains)
    assert f"Kp = {free.kp:.4g} at the edge of the searched box [0.001, 10000] N m/rad" in text
    assert all(d in ("budget", "unconstrained", "least_torque") and g in pid.GAIN_NAMES and side in ("min", "max")
               for d, g, side in s.at_edge)


def test_box_edges_rule():
    """Within EDGE_RTOL of the log range of an edge is on it; exactly 0 (a family's limit) is not, nor is N
    without a derivative; a malformed gain vector is an error that says what was expected."""
    r = pid.EDGE_RTOL * np.log(1e7)                            # Kp: log range ln(1e4 / 1e-3)
    assert BOX.edges((1e4 * np.exp(-0.99 * r), 1.0, 1.0, 50.0)) == (("kp", "max"),)
    assert BOX.edges((1e4 * np.exp(-1.01 * r), 1.0, 1.0, 50.0)) == ()
    assert BOX.edges((1e-3 * np.exp(0.99 * r), 1.0, 1.0, 50.0)) == (("kp", "min"),)
    assert BOX.edges((1.0, 0.0, 1.0, 1e4)) == (("N", "max"),)  # Ki = 0: a PD, no edge
    assert BOX.edges((1.0, 1.0, 0.0, 0.0)) == ()               # a PI: Kd = 0 and its N are no edges
    assert BOX.edges((1.0, 1.0, 0.0, 1e4)) == ()
    assert BOX.describe_edges((1.0, 1e-4, 1.0, 50.0)) == [
        "Ki = 0.0001 at the edge of the searched box [0.0001, 10000] N m/(rad s)"]
    with pytest.raises(ValueError, match=r"expected 4 gains \(kp, ki, kd, N\), got shape \(3,\)"):
        BOX.edges((1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match=r"expected points with 3 coordinates, got shape \(2, 4\)"):
        BOX.gains(np.zeros((2, 4)), (0, 2, 3))
    g = BOX.gains(np.array([[0.0, 1.0, 0.5]]), (0, 2, 3))
    assert g.shape == (1, 4) and g[0, 1] == 0.0 and g[0, 0] == pytest.approx(1e-3) and g[0, 2] == pytest.approx(1e4)
    assert pid.family_samples(1024, 4) == 1024 and pid.family_samples(1024, 2) == 32
    assert pid.family_samples(16384, 3) == 1449 and pid.family_samples(16384, 1) == 12
