"""The realbox stage (``uncertainty_model: real_box``): every margin it reports is checked by an
independent construction - the plant of Eq. 41 rebuilt from PlantParameters by plant_ss and closed
with python-control's feedback - and its status rules against closed forms."""

from dataclasses import replace

import control
import numpy as np
import pytest

from replication.claims.compare import UNDEFINED, UNSTABLE
from replication.model.plant import PlantParameters, physical_from_parameters, plant_ss
from replication.robust.lti import stability_class
from replication.robust.robstab import RobstabResult
from replication.stages import EXTENDS, QUANTITIES
from replication.stages.chain import published_controllers
from replication.analysis.uncertain_loops import closed_loop, uncertain_loop
from replication.robust import robstab
from replication.stages.realbox import margin_value, rs_value

PRINTED = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
BOX = 0.25
OMEGA = np.logspace(-2, 4, 60)


def _result(lo, hi):
    return RobstabResult((lo, hi), 1.0, 1.0, {}, 0.0, 1 / lo if lo else np.inf, (), 0, "report")


def _params(nominal, values):
    n = nominal.n_modes
    get = lambda key, i: values.get(f"{key}{i + 1}", getattr(nominal, key)[i])
    return replace(nominal, beta=np.array([get("beta", i) for i in range(n)]),
                   eta=np.array([get("eta", i) for i in range(n)]), omega=np.array([get("omega", i) for i in range(n)]))


def _poles(loop, params, K, J=0.4, phi=(2.0, -2.0)):
    if loop == "literal":
        G = plant_ss(params)
    elif loop == "modal":
        G = plant_ss(params) * control.ss([], [], [], np.ones((2, 2)))
    else:
        G = physical_from_parameters(params, J, np.asarray(phi)) * control.ss([], [], [], [[1.0, 1.0]])
    S = control.feedback(control.ss([], [], [], np.eye(2)), G * K)
    return np.linalg.eigvals(S.A)


def test_rs_status_rules_follow_the_bounds():
    assert rs_value(_result(2.0, 3.0))[0] == pytest.approx(0.5)          # certified stable: mu <= 1/2
    assert rs_value(_result(0.2, 0.5))[0] == pytest.approx(2.0)          # destabilised inside: mu >= 2
    assert rs_value(_result(0.5, 2.0))[0] is UNDEFINED                    # straddles 1
    assert rs_value(_result(0.0, 0.0))[0] == UNSTABLE                    # unstable at the centre
    # the margin is the interval [certified, confirmed]: the claim is decided by it (compare's bracket rule)
    assert margin_value(_result(1.0, 1.005))[2] == (1.0, 1.005)
    assert margin_value(_result(1.0, 1.5))[:1] + margin_value(_result(1.0, 1.5))[2:] == (1.0, (1.0, 1.5))
    assert margin_value(_result(0.0, 0.0))[0] == UNSTABLE and margin_value(_result(0.0, 0.0))[2] is None


def test_realbox_rows_extend_the_mu_and_stability_claims():
    assert set(EXTENDS["realbox"]) == {"mu", "stability"}
    assert QUANTITIES["realbox"] <= QUANTITIES["mu"] | QUANTITIES["stability"]


@pytest.mark.parametrize("loop,zeta,controller", [("literal", 0.02, "eq44"), ("modal", 0.005, "eq40")])
def test_margins_hold_against_independent_substitution(loop, zeta, controller):
    """The destabilising parameters put a pole on the axis of the independently built loop, and
    random plants inside the certified margin are stable."""
    nominal = replace(PRINTED, zeta=zeta)
    K = published_controllers()[controller]
    res = robstab(closed_loop(uncertain_loop(loop, nominal, BOX), K), omega=OMEGA)
    lo, hi = res.margin
    assert 0 < lo <= hi < np.inf
    # the upper end: the parameter set it names, rebuilt by plant_ss, has a pole on or right of the axis
    p = _poles(loop, _params(nominal, res.destabilizing), K)
    assert stability_class(p) != "stable"
    assert abs(p.real.max()) < 1e-6
    # its size, measured independently in units of the box
    size = max(abs(v / getattr(nominal, k[:-1])[int(k[-1]) - 1] - 1) / BOX for k, v in res.destabilizing.items())
    assert size == pytest.approx(hi, rel=1e-6)
    # the lower end: 300 random plants strictly inside it are all stable
    rng = np.random.default_rng(7)
    for _ in range(300):
        f = 1 + BOX * lo * rng.uniform(-1, 1, size=(3, 2)) * (1 - 1e-9)
        params = replace(nominal, beta=nominal.beta * f[0], eta=nominal.eta * f[1], omega=nominal.omega * f[2])
        assert stability_class(_poles(loop, params, K)) == "stable"


def test_eq40_is_destabilised_inside_the_box_on_the_damped_modal_loop():
    """Fig. 7 under real_box: Eq. 40 has a destabilising plant inside the box (margin upper < 1) on the
    modal loop at zeta = 0.005; substitution into plant_ss confirms it (a pole with Re >= 0)."""
    nominal = replace(PRINTED, zeta=0.005)
    K = published_controllers()["eq40"]
    res = robstab(closed_loop(uncertain_loop("modal", nominal, BOX), K), omega=OMEGA)
    assert res.margin[1] < 1
    pushed = {k: nominal_value + 1.001 * (v - nominal_value) for k, v in res.destabilizing.items()
              for nominal_value in [getattr(nominal, k[:-1])[int(k[-1]) - 1]]}
    assert _poles("modal", _params(nominal, pushed), K).real.max() > 0


def test_unstable_centre_gives_zero_margin():
    """Eq. 44 on the physical loop of the printed arm is nominally unstable (stability stage): margin 0."""
    K = published_controllers()["eq44"]
    res = robstab(closed_loop(uncertain_loop("physical", PRINTED, BOX, 0.4, [2.0, -2.0]), K), omega=OMEGA)
    assert res.margin == (0.0, 0.0)
    assert _poles("physical", PRINTED, K).real.max() > 0


def test_monte_carlo_draws_never_contradict_the_certified_margin():
    """The Monte Carlo stage's own draws (analysis.montecarlo.draw_plants) on 1.5 times the box, so that
    they reach past the confirmed upper end (1.32): every unstable draw lies at or beyond the certified
    lower end, none inside it."""
    from replication.analysis.montecarlo import draw_plants
    nominal = replace(PRINTED, zeta=0.005)
    K = published_controllers()["eq40"]
    res = robstab(closed_loop(uncertain_loop("literal", nominal, BOX), K), omega=OMEGA)
    lo = res.margin[0]
    unstable_sizes = []
    assert res.margin[1] < 1.5
    for _, params in draw_plants(nominal, 1.5 * BOX, 1500, 2026, 0, 1):
        size = max(np.abs(params.beta / nominal.beta - 1).max(), np.abs(params.eta / nominal.eta - 1).max(),
                   np.abs(params.omega / nominal.omega - 1).max()) / BOX
        stable = stability_class(_poles("literal", params, K)) == "stable"
        if not stable:
            unstable_sizes.append(size)
    assert all(s >= lo for s in unstable_sizes)
    assert unstable_sizes, "expected unstable draws beyond the confirmed upper end"
