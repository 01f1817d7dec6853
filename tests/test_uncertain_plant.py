"""The plant of Eq. 41 and the single-torque arm on the box of Eq. 37 as uncertain systems
(replication.model.uncertain_plant), against the numeric builders of replication.model.plant, and
a Monte Carlo check of robstab's certified margin on the closed loop with the Eq. 44 controller.
"""

import dataclasses
from itertools import product

import control
import numpy as np
import pytest

from replication.errors import ParameterError
from replication.model.plant import PlantParameters, corner_plants, physical_from_parameters, plant_ss
from replication.model.uncertain_plant import box_parameters, uncertain_physical, uncertain_plant
from replication.robust import robstab, stability_class
from replication.robust.lti import STABILITY_TOL, ssdata
from replication.robust.uncertain import as_uncertain, feedback

#: Printed parameters (Sec. 4) and the box of Eq. 37.
PAPER = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
BOX = 0.25
J_TOT, PHI_TIP = 0.39, np.array([2.0, -2.0])
NAMES = ("beta1", "beta2", "eta1", "eta2", "omega1", "omega2")
#: Documented upper bound of the repetitions (a lower bound too: G depends on omega_i through
#: omega_i^2, rational of degree 2, and on beta_i, eta_i with degree 1; an LFT with a parameter
#: repeated k times is rational of degree <= k in it).
REPETITIONS = {"beta1": 1, "beta2": 1, "eta1": 1, "eta2": 1, "omega1": 2, "omega2": 2}
W = np.array([0.05, 1.0, 7.3, 30.0, 250.0])


def response(sys, w=W):
    return np.asarray(sys(1j * w, squeeze=False))


def relerr(x, y):
    return float(np.abs(x - y).max() / np.abs(y).max())


def same_spectrum(x, y, rtol=1e-8):
    """Equal multisets of eigenvalues (greedy nearest matching, relative to the largest modulus)."""
    x, y = list(np.asarray(x)), list(np.asarray(y))
    if len(x) != len(y):
        return False
    scale = max(1.0, np.abs(y).max(initial=0.0))
    for z in x:
        j = int(np.argmin(np.abs(np.asarray(y) - z)))
        if abs(y[j] - z) > rtol * scale:
            return False
        y.pop(j)
    return True


def nominal_vector(p):
    return np.r_[p.beta, p.eta, p.omega]


def values_at(p, delta):
    """Parameter values at normalised deltas: chi = chi-bar (1 + box delta) (|chi-bar| for the range
    of a negative eta, which is centred on it too)."""
    x = nominal_vector(p)
    v = x + np.abs(x) * BOX * np.asarray(delta)
    return dict(zip(NAMES, v))


def params_of(v, zeta):
    return PlantParameters([v["beta1"], v["beta2"]], [v["eta1"], v["eta2"]], [v["omega1"], v["omega2"]], zeta=zeta)


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_ranges_are_the_box_of_eq37(zeta):
    Gu = uncertain_plant(dataclasses.replace(PAPER, zeta=zeta), BOX)
    assert sorted(Gu.parameters) == sorted(NAMES)
    for name, x in zip(NAMES, nominal_vector(PAPER)):
        p = Gu.parameters[name]
        assert p.nominal == x
        assert (p.lower, p.upper) == pytest.approx(tuple(sorted((0.75 * x, 1.25 * x))), rel=1e-15)
    ps = box_parameters(PAPER, BOX)
    assert [U.parameters[f"omega{i + 1}"].upper for i, U in enumerate(ps["omega"])] == pytest.approx([12.75, 130.125])


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_plant_sample_and_lft_equal_plant_ss(zeta):
    nominal = dataclasses.replace(PAPER, zeta=zeta)
    Gu = uncertain_plant(nominal, BOX)
    assert Gu.shape == (2, 2) and Gu.nstates == 4
    assert relerr(response(Gu.nominal), response(plant_ss(nominal))) < 1e-12
    rng = np.random.default_rng(int(zeta * 100))
    deltas = [rng.uniform(-1, 1, 6) for _ in range(8)] + [np.ones(6), -np.ones(6)]
    for d in deltas:
        v = values_at(PAPER, d)
        ref = response(plant_ss(params_of(v, zeta)))
        assert relerr(response(Gu.sample(v)), ref) < 1e-10
        assert relerr(response(Gu.evaluate_lft(dict(zip(NAMES, d)))), ref) < 1e-9
        # poles too (a frequency response can hide a pole-zero pair)
        ev = np.linalg.eigvals(ssdata(Gu.evaluate_lft(dict(zip(NAMES, d))))[0])
        assert same_spectrum(ev, np.linalg.eigvals(plant_ss(params_of(v, zeta)).A))


def test_three_modes():
    """n = 3 (uncertain_plant is written for any n): nine parameters, against plant_ss."""
    p3 = PlantParameters([1.15, 2.68, 4.1], [0.83, -0.45, 0.21], [10.2, 104.1, 290.0], zeta=0.01)
    Gu = uncertain_plant(p3, 0.2)
    names = [f"{k}{i + 1}" for k in ("beta", "eta", "omega") for i in range(3)]
    assert sorted(Gu.parameters) == sorted(names) and Gu.shape == (3, 3) and Gu.nstates == 6
    x = np.r_[p3.beta, p3.eta, p3.omega]
    rng = np.random.default_rng(3)
    for _ in range(5):
        d = rng.uniform(-1, 1, 9)
        v = dict(zip(names, x + np.abs(x) * 0.2 * d))
        ref = response(plant_ss(PlantParameters([v[f"beta{i}"] for i in (1, 2, 3)], [v[f"eta{i}"] for i in (1, 2, 3)],
                                                [v[f"omega{i}"] for i in (1, 2, 3)], zeta=0.01)))
        assert relerr(response(Gu.sample(v)), ref) < 1e-10
        assert relerr(response(Gu.evaluate_lft(dict(zip(names, d)))), ref) < 1e-9


def test_corner_plants_of_the_box():
    """All 64 corners, labelled by replication.model.plant.corner_plants (its own sign order)."""
    Gu = uncertain_plant(PAPER, BOX)
    for corner in corner_plants(PAPER, BOX):
        v = dict(zip(NAMES, nominal_vector(corner)))
        d = {n: Gu.parameters[n].delta(x) for n, x in v.items()}
        assert all(abs(abs(x) - 1) < 1e-12 for x in d.values())
        ref = response(plant_ss(corner))
        assert relerr(response(Gu.sample(v)), ref) < 1e-10
        assert relerr(response(Gu.evaluate_lft(d)), ref) < 1e-9


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_physical_sample_and_lft_equal_physical_from_parameters(zeta):
    nominal = dataclasses.replace(PAPER, zeta=zeta)
    Pu = uncertain_physical(nominal, BOX, J_TOT, PHI_TIP)
    assert Pu.shape == (2, 1) and Pu.nstates == 6
    w = np.array([0.3, 4.0, 60.0, 400.0])                 # the rigid-body double integrator: no omega = 0
    G = physical_from_parameters(nominal, J_TOT, PHI_TIP)
    # two realizations of one system, each evaluated by a backward-stable solve of (j w I - A): they agree to
    # the first-order bound n eps cond(j w I - A) (6.2e-10 here; 1.55e-12 measured under Prescott, 1e-12 was
    # one machine's margin, not a bound)
    A = np.asarray(G.A)
    bound = A.shape[0] * np.finfo(float).eps * max(np.linalg.cond(1j * x * np.eye(A.shape[0]) - A) for x in w)
    assert relerr(response(Pu.nominal, w), response(G, w)) < bound
    rng = np.random.default_rng(7)
    for d in [rng.uniform(-1, 1, 6) for _ in range(8)] + [np.ones(6), -np.ones(6)]:
        v = values_at(PAPER, d)
        ref = response(physical_from_parameters(params_of(v, zeta), J_TOT, PHI_TIP), w)
        assert relerr(response(Pu.sample(v), w), ref) < 1e-10
        assert relerr(response(Pu.evaluate_lft(dict(zip(NAMES, d))), w), ref) < 1e-9


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_repetition_counts_of_the_paper_plant(zeta, capsys):
    nominal = dataclasses.replace(PAPER, zeta=zeta)
    Gu = uncertain_plant(nominal, BOX)
    Pu = uncertain_physical(nominal, BOX, J_TOT, PHI_TIP)
    with capsys.disabled():
        print(f"\nzeta = {zeta}: G(s) {Gu.repetitions} ({Gu.nw} channels); arm {Pu.repetitions} ({Pu.nw} channels)")
    for U in (Gu, Pu):
        assert set(U.repetitions) == set(REPETITIONS)
        for n, k in U.repetitions.items():
            assert k <= REPETITIONS[n], (n, k)
        assert U.repetitions == REPETITIONS          # the bound is also the minimum (degree argument)
        _, blk = U.lft()
        assert sum(-b[0] for b in blk) == U.nw == 8


def test_bad_box_and_phi_tip():
    for box in (0.0, 1.0, -0.1, 1.5):
        with pytest.raises(ParameterError, match=rf"uncertainty box: expected 0 < box < 1, got {box!r}"):
            uncertain_plant(PAPER, box)
        with pytest.raises(ParameterError, match=r"uncertainty box: expected 0 < box < 1"):
            uncertain_physical(PAPER, box, J_TOT, PHI_TIP)
    with pytest.raises(ParameterError, match=r"phi_tip: expected 2 values, got 3"):
        uncertain_physical(PAPER, BOX, J_TOT, [1.0, 2.0, 3.0])


def test_zero_nominal_and_singular_mass_matrix():
    zero_eta = dataclasses.replace(PAPER, eta=np.array([0.83, 0.0]))
    with pytest.raises(ParameterError, match=r"eta2 = 0: the box \(1 -\+ 0.25\) x of Eq. 37 around it has zero width"):
        uncertain_plant(zero_eta, BOX)
    with pytest.raises(ParameterError, match=r"eta2 = 0"):
        uncertain_physical(zero_eta, BOX, J_TOT, PHI_TIP)
    # det(diag(beta) + 1 eta^T) = beta1 beta2 + eta1 beta2 + eta2 beta1 = 1 - 0.9 at the nominal,
    # 0.75^2 - 2 * 0.5625 * 0.75 < 0 at a corner: singular inside the box
    bad = PlantParameters([1.0, 1.0], [-0.45, -0.45], [10.0, 100.0])
    assert np.linalg.det(bad.matrices()[0]) == pytest.approx(0.1)
    with pytest.raises(ParameterError, match=r"uncertain_plant: the mass matrix is singular inside the box 0.25.*"
                                             r"singular LFT"):
        uncertain_plant(bad, BOX)
    assert uncertain_plant(bad, 0.02).sample({}).A.shape == (4, 4)          # a small box is fine


# ---------------------------------------------------------------------------------------------
# Monte Carlo against the certified margin: the closed loop with the Eq. 44 controller

@pytest.fixture(scope="module")
def loop():
    from replication.stages.chain import published_controllers
    K = published_controllers()["eq44"]
    nominal = dataclasses.replace(PAPER, zeta=0.02)
    Gu = uncertain_plant(nominal, BOX)
    CL = feedback(as_uncertain(np.eye(2)), Gu * K)
    return K, CL, robstab(CL)


def hand_closed_loop_poles(v, K):
    """Poles of G with u = -K y, G = plant_ss of the values, K realised by python-control (numpy
    closed loop: independent of the uncertain module)."""
    A, B, C, D = ssdata(plant_ss(params_of(v, 0.02)))
    Ka, Kb, Kc, Kd = ssdata(control.ss(K))
    assert not np.any(D)
    Acl = np.block([[A - B @ Kd @ C, -B @ Kc], [Kb @ C, Ka]])
    return np.linalg.eigvals(Acl)


def test_robstab_of_the_paper_loop(loop, capsys):
    K, CL, r = loop
    lo, hi = r.margin
    with capsys.disabled():
        print(f"\nEq. 44 loop, zeta = 0.02, box {BOX}: margin [{lo:.6g}, {hi:.6g}], crossing {r.frequency:.6g} rad/s, "
              f"mu peak {r.mu_upper:.6g} at {r.peak_frequency:.6g} rad/s, {r.evaluations} frequencies")
    assert 0 < lo <= hi < np.inf
    assert dict(r.structure) == CL.repetitions
    # the destabilising set, put into a closed loop built by hand, has a pole on (or right of) the axis
    poles = hand_closed_loop_poles(r.destabilizing, K)
    i = int(np.argmax(poles.real))
    assert stability_class(poles) != "stable"
    assert abs(poles[i].real) <= 10 * STABILITY_TOL * max(1.0, abs(poles[i]))
    assert abs(poles[i].imag) == pytest.approx(r.frequency, rel=1e-6)
    deltas = [CL.parameters[n].delta(x) for n, x in r.destabilizing.items()]
    assert max(abs(float(d)) for d in deltas) == pytest.approx(hi, rel=1e-9)


def test_monte_carlo_never_unstable_inside_the_certified_margin(loop):
    K, CL, r = loop
    lo = r.margin[0]
    rng = np.random.default_rng(2024)
    names = list(CL.parameters)
    P = CL.parameters
    worst = -np.inf
    for i in range(2000):
        d = rng.uniform(-lo, lo, len(names))
        if i < 64:
            d = lo * np.array(list(product((-1.0, 1.0), repeat=6))[i])        # the certified box's corners
        v = {n: float(P[n].center + P[n].half_width * di) for n, di in zip(names, d)}
        poles = np.linalg.eigvals(ssdata(CL.sample(v))[0])
        assert stability_class(poles) == "stable", (v, poles.real.max())
        if i % 10 == 0:                                                      # and by the hand-built loop
            assert same_spectrum(poles, hand_closed_loop_poles(v, K), rtol=1e-7)
        worst = max(worst, poles.real.max())
    assert worst < 0


def test_monte_carlo_unstable_draws_lie_outside_the_certified_margin(loop, capsys):
    """Draws over the full box and over three times its size (where some are unstable: the check is
    not vacuous): an unstable draw must have max |delta| >= lower."""
    K, CL, r = loop
    lo, hi = r.margin
    rng = np.random.default_rng(99)
    names = list(CL.parameters)
    P = CL.parameters
    n_unstable, least = 0, np.inf
    worst = (-np.inf, None)
    counts = {}
    for scale in (1.0, 3.0):
        counts[scale] = 0
        for _ in range(1000):
            d = rng.uniform(-scale, scale, len(names))
            v = {n: float(P[n].center + P[n].half_width * di) for n, di in zip(names, d)}
            poles = np.linalg.eigvals(ssdata(CL.sample(v))[0])
            if poles.real.max() > worst[0]:
                worst = (poles.real.max(), np.abs(d).max())
            if stability_class(poles) != "stable":
                n_unstable += 1
                counts[scale] += 1
                least = min(least, np.abs(d).max())
                assert np.abs(d).max() >= lo, (d, lo)
    with capsys.disabled():
        print(f"\nMonte Carlo, 1000 draws on the box and 1000 on three times the box: {counts[1.0]} and "
              f"{counts[3.0]} unstable (least max|delta| {least:.4g}); least stable draw max Re p = {worst[0]:.4g} at "
              f"max|delta| {worst[1]:.3g}; certified {lo:.4g}, confirmed destabilising {hi:.4g}")
    assert counts[3.0] > 0
