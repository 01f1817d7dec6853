"""robstab against closed forms (Routh-Hurwitz) and brute force.

Margins are in units of the declared half-ranges about each range's centre: a parameter with
range [lo, hi] is c + k h delta with |delta| <= 1, c = (lo + hi) / 2, h = (hi - lo) / 2.
Expected margins come from the Routh-Hurwitz conditions solved by hand, or from dense grids of
the closed-loop spectral abscissa built from the numbers with numpy; the mu brute force solves
det(I - M Delta) = 0 for real Delta directly.
"""

import control
import numpy as np
import pytest

from replication.robust import RobstabResult, UncertainError, mussv, robstab, ureal, uss, utf
from replication.robust.lti import STABILITY_TOL
from replication.robust.uncertain import as_uncertain, block


def on_axis(roots, tol=10 * STABILITY_TOL):
    return np.abs(np.real(roots)) <= tol * np.maximum(1.0, np.abs(roots))


def smallest_root(a2, a1, a0):
    """Smallest positive root of a2 k^2 + a1 k + a0 = 0."""
    r = np.roots([a2, a1, a0])
    r = np.real(r[np.isreal(r) & (np.real(r) > 0)])
    return float(r.min())


# Each case: parameters (name -> (nominal, lo, hi)), the characteristic polynomial from values,
# the closed-form margin k*, the crossing frequency (from the destabilising values, or fixed),
# repetitions, and the least lower / k* ratio the certificate must reach (its conservatism).
def _cubic_ab():
    (a0, ha), (b0, hb) = (2.2, 1.1), (3.1, 1.7)
    # Routh: a b > 1; the box of size k first touches a b = 1 at its corner (a0 - k ha, b0 - k hb)
    k = smallest_root(ha * hb, -(a0 * hb + b0 * ha), a0 * b0 - 1)
    return dict(params={"a": (2.2, 1.1, 3.3), "b": (3.1, 1.4, 4.8)},
                build=lambda p: utf([1.0], [1.0, p["a"], p["b"], 1.0]),
                poly=lambda v: [1.0, v["a"], v["b"], 1.0],
                margin=k, frequency=np.sqrt(b0 - k * hb), reps={"a": 1, "b": 1},
                destab={"a": a0 - k * ha, "b": b0 - k * hb}, tight=0.99, peak=np.sqrt(b0 - k * hb))


CASES = {
    "s3 + a s2 + b s + 1": _cubic_ab(),
    # a^2 > 1; a = 2 -+ 1.5 k reaches 1 at k = 2/3, poles +-j (s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1))
    "s3 + a s2 + a s + 1 (repeated a)": dict(
        params={"a": (2.0, 0.5, 3.5)}, build=lambda p: utf([1.0], [1.0, p["a"], p["a"], 1.0]),
        poly=lambda v: [1.0, v["a"], v["a"], 1.0], margin=2.0 / 3.0, frequency=1.0, reps={"a": 1},
        destab={"a": 1.0}, tight=0.99, peak=1.0),
    # constant coefficient c in [-0.5, 2.5] crosses 0 at k = 1 / 1.5 (a pole at s = 0); a b > c holds to c = 9
    "s3 + 3 s2 + 3 s + c (static crossing)": dict(
        params={"c": (1.0, -0.5, 2.5)}, build=lambda p: utf([1.0], [1.0, 3.0, 3.0, p["c"]]),
        poly=lambda v: [1.0, 3.0, 3.0, v["c"]], margin=2.0 / 3.0, frequency=0.0, reps={"c": 1},
        destab={"c": 0.0}, tight=0.99, peak=0.0),
    # a, b in [2, 4]: a b >= 4 > 1 on the whole box; (3 - k)^2 = 1 at k = 2, poles +-j
    "s3 + a s2 + b s + 1 (robustly stable)": dict(
        params={"a": (3.0, 2.0, 4.0), "b": (3.0, 2.0, 4.0)}, build=lambda p: utf([1.0], [1.0, p["a"], p["b"], 1.0]),
        poly=lambda v: [1.0, v["a"], v["b"], 1.0], margin=2.0, frequency=1.0, reps={"a": 1, "b": 1},
        destab={"a": 1.0, "b": 1.0}, tight=0.99, peak=1.0),
    # a > 0 and b > 0: a in [0.5, 2.5] reaches 0 at k = 1.5 (b reaches 0 only at k = 5/3); poles +-j sqrt(b)
    "s2 + a s + b": dict(
        params={"a": (1.5, 0.5, 2.5), "b": (2.5, 1.0, 4.0)}, build=lambda p: utf([1.0], [1.0, p["a"], p["b"]]),
        poly=lambda v: [1.0, v["a"], v["b"]], margin=1.5, frequency=None, reps={"a": 1, "b": 1},
        destab={"a": 0.0}, tight=0.99, peak=None),
    # a * a^2 > 1: a in [1.5, 3.5] reaches 1 at k = 1.5; a^2 = 1 there, poles +-j
    "s3 + a s2 + a^2 s + 1 (a squared)": dict(
        params={"a": (2.5, 1.5, 3.5)}, build=lambda p: utf([1.0], [1.0, p["a"], p["a"] ** 2, 1.0]),
        poly=lambda v: [1.0, v["a"], v["a"] ** 2, 1.0], margin=1.5, frequency=1.0, reps={"a": 2},
        destab={"a": 1.0}, tight=0.99, peak=1.0),
    # s^2 + 2 z w s + w^2: z in [-0.005, 0.025] reaches 0 at k = 2/3, poles +-j w (w repeated: w^2)
    "s2 + 2 z w s + w2 (w repeated)": dict(
        params={"w": (100.0, 75.0, 125.0), "z": (0.01, -0.005, 0.025)},
        build=lambda p: utf([1.0], [1.0, 2.0 * p["z"] * p["w"], p["w"] ** 2]),
        poly=lambda v: [1.0, 2 * v["z"] * v["w"], v["w"] ** 2], margin=2.0 / 3.0, frequency="w",
        reps={"w": 2, "z": 1}, destab={"z": 0.0}, tight=0.85, peak=None),
    # a lightly damped mode: 2 z in [1e-5, 5e-5] reaches 0 at k = 1.5, poles +-j. Real mu of the one
    # channel is nonzero only at omega = 1 (where M11 is real), which no frequency grid hits
    "s2 + 2 z s + 1 (light damping, one channel)": dict(
        params={"z": (1.5e-5, 0.5e-5, 2.5e-5)}, build=lambda p: utf([1.0], [1.0, 2.0 * p["z"], 1.0]),
        poly=lambda v: [1.0, 2 * v["z"], 1.0], margin=1.5, frequency=1.0, reps={"z": 1},
        destab={"z": 0.0}, tight=0.99, peak=1.0),
    # a nominal off the centre of its range: the margin is measured from the centre 1.9 (h = 1.1), so
    # a^2 > 1 fails at a = 1, k = 0.9 / 1.1 (from the nominal 1.2 it would be 0.2 / 1.1)
    "s3 + a s2 + a s + 1 (nominal off centre)": dict(
        params={"a": (1.2, 0.8, 3.0)}, build=lambda p: utf([1.0], [1.0, p["a"], p["a"], 1.0]),
        poly=lambda v: [1.0, v["a"], v["a"], 1.0], margin=0.9 / 1.1, frequency=1.0, reps={"a": 1},
        destab={"a": 1.0}, tight=0.99, peak=1.0),
    # a sum of two parameters in one coefficient (M11 = m(s) 1 1^T, rank one, on which SLICOT AB13MD
    # fails): c = 1.4 + a + b reaches 0 at a = b = 1 - 3.4 * 0.5, k = 3.4, poles +-j
    "s2 + (1.4 + a + b) s + 1 (rank-one M11)": dict(
        params={"a": (1.0, 0.5, 1.5), "b": (1.0, 0.5, 1.5)},
        build=lambda p: utf([1.0], [1.0, 1.4 + p["a"] + p["b"], 1.0]),
        poly=lambda v: [1.0, 1.4 + v["a"] + v["b"], 1.0], margin=3.4, frequency=1.0, reps={"a": 1, "b": 1},
        destab={"a": -0.7, "b": -0.7}, tight=0.99, peak=1.0),
}


def build_case(case):
    p = {n: ureal(n, nom, range=(lo, hi)) for n, (nom, lo, hi) in case["params"].items()}
    return case["build"](p)


@pytest.fixture(scope="module")
def results():
    return {name: robstab(build_case(case)) for name, case in CASES.items()}


@pytest.mark.parametrize("name", list(CASES))
def test_closed_form_margin(name, results):
    case, r = CASES[name], results[name]
    U = build_case(case)
    k = case["margin"]
    lo, hi = r.margin
    assert isinstance(r, RobstabResult)
    # the certificate is a lower bound, the confirmed perturbation an upper bound (to rounding: the
    # search's crossing is moved out to where the LFT's abscissa is >= 0)
    assert lo <= k * (1 + 1e-12), (lo, k)
    assert hi >= k * (1 - 1e-10), (hi, k)
    assert hi <= k * (1 + 1e-6), (hi, k)          # the search finds the closed form
    assert lo >= case["tight"] * k, (lo, k)      # and the certificate is not far below it
    assert U.repetitions == case["reps"] and dict(r.structure) == case["reps"]
    assert r.mu_upper >= 1 / k * (1 - 1e-12)
    if lo < hi:
        assert lo == pytest.approx(1 / r.mu_upper, rel=1e-12)


@pytest.mark.parametrize("name", list(CASES))
def test_destabilizing_values_put_a_root_on_the_axis(name, results):
    case, r = CASES[name], results[name]
    v = r.destabilizing
    assert set(v) == set(case["params"])
    # inside the box scaled by the upper margin, at the closed-form critical values
    for n, x in v.items():
        nom, lo, hi = case["params"][n]
        c, h = (lo + hi) / 2, (hi - lo) / 2
        assert abs(x - c) <= h * r.margin[1] * (1 + 1e-9)
        if n in case["destab"]:
            assert x == pytest.approx(case["destab"][n], abs=1e-6 * max(1.0, h))
    full = {n: v.get(n, case["params"][n][0]) for n in case["params"]}
    roots = np.roots(case["poly"](full))
    axis = roots[on_axis(roots)]
    assert axis.size, roots                                   # a root on the imaginary axis
    assert np.all(np.real(roots[~on_axis(roots)]) < 0)        # and none to its right
    f = case["frequency"]
    expected = (np.sqrt(full["b"]) if f is None else full[f] if isinstance(f, str) else f)
    assert np.min(np.abs(np.abs(axis.imag) - expected)) <= 1e-6 * max(1.0, expected)
    assert r.frequency == pytest.approx(expected, rel=1e-6, abs=1e-6)
    assert abs(r.max_real_pole) <= 10 * STABILITY_TOL * max(1.0, expected)
    if case["peak"] is not None:
        assert r.peak_frequency == pytest.approx(case["peak"], rel=1e-4, abs=1e-6)


def test_robustly_stable_case_is_certified(results):
    """lower > 1 and, independently, Routh-Hurwitz holds on the box: a b >= 2 * 2 > 1 with a, b > 0
    (checked on a grid too)."""
    r = results["s3 + a s2 + b s + 1 (robustly stable)"]
    assert r.margin[0] > 1 and r.stable is True
    a, b = np.meshgrid(np.linspace(2, 4, 201), np.linspace(2, 4, 201))
    assert np.all(a * b > 1) and np.all(a > 0) and np.all(b > 0)
    assert "robustly stable over the declared ranges" in r.report
    for name in ("s3 + a s2 + a s + 1 (repeated a)", "s3 + 3 s2 + 3 s + c (static crossing)"):
        assert results[name].stable is False
        assert "not robustly stable" in results[name].report


def test_report_states_the_bounds(results):
    r = results["s3 + a s2 + b s + 1"]
    lo, hi = r.margin
    assert f"[{lo:.4g}, {hi:.4g}]" in r.report
    assert "a = " in r.report and "b = " in r.report and "confirmed by substitution" in r.report
    assert r.evaluations > 10


def test_leading_coefficient_crossing_zero_loses_stability_through_infinity():
    """b s^2 + s + 1 is Hurwitz iff b > 0: b in [0.5, 1.5] reaches 0 at k = 2, where a pole leaves
    through infinity (the LFT becomes ill-posed): no root on the axis, frequency inf."""
    b = ureal("b", 1.0, range=(0.5, 1.5))
    r = robstab(utf([1.0], [b, 1.0, 1.0]))
    lo, hi = r.margin
    assert lo <= 2.0 * (1 + 1e-12) and hi == pytest.approx(2.0, rel=1e-6)
    assert lo >= 0.99 * 2
    assert r.destabilizing["b"] == pytest.approx(0.0, abs=1e-6)
    assert r.destabilizing["b"] <= 0                       # the substitution is unstable: b <= 0
    assert np.isinf(r.frequency)
    assert r.max_real_pole > 0


def test_every_reported_upper_bound_is_confirmed_by_substitution():
    """(s + a) / ((s + 1)(s + a)) with a in [-1.5, -0.5]: the LFT keeps the mode s = -a (unstable),
    the substituted transfer function (control.tf, realised minimally) cancels it and is 1 / (s + 1)
    for every a. A margin of 0 at the centre is not confirmed by substitution, and no perturbation
    destabilises the substitution, so the upper bound is inf."""
    a = ureal("a", -1.0, range=(-1.5, -0.5))
    U = utf([1.0, a], [1.0, a + 1.0, a])
    for x in (-1.5, -1.0, -0.5, 3.0):
        assert np.allclose(np.linalg.eigvals(control.ss(U.sample({"a": x})).A), [-1.0])
    r = robstab(U)
    assert r.margin == (0.0, np.inf)
    assert r.destabilizing == {} and r.stable is None and np.isnan(r.frequency)
    assert "cancels" in r.report


def test_input_errors():
    a = ureal("a", 1.0, percent=10)
    with pytest.raises(UncertainError, match=r"robstab: expected an uncertain system with states, got a static"):
        robstab(a * a)
    with pytest.raises(UncertainError, match=r"robstab: the system has no uncertain parameters"):
        robstab(control.ss(-1.0, 1.0, 1.0, 0.0))
    with pytest.raises(UncertainError, match=r"robstab: the system has no uncertain parameters"):
        robstab(utf([a, 1.0], [1.0, 1.0]) * 0.0)


def test_parameter_that_cannot_destabilise():
    """a in the numerator only: stable for every a; lower bound inf, no destabilising set."""
    a = ureal("a", 1.0, range=(0.5, 1.5))
    r = robstab(utf([a, 1.0], [1.0, 2.0, 1.0]))
    assert r.margin == (np.inf, np.inf) and r.destabilizing == {} and r.stable is True


def test_unstable_at_the_centre():
    a = ureal("a", -1.0, range=(-2.0, 0.5))              # s^2 + a s + 1 unstable at the centre a = -0.75
    r = robstab(utf([1.0], [1.0, a, 1.0]))
    assert r.margin == (0.0, 0.0) and r.stable is False
    assert r.max_real_pole > 0 and r.destabilizing == {"a": pytest.approx(-0.75)}


# ---------------------------------------------------------------------------------------------
# brute force: random real-parametric systems, the margin by a dense grid of the abscissa

def _random_system(seed, n_params):
    """x' = A(p) x + B u, y = C x with A(p) = A0 + sum_i p_i u_i v_i^T + a^2 u_3 v_3^T (so the first
    parameter is repeated), built twice: as an uncertain object and as a numpy function of the values."""
    rng = np.random.default_rng(seed)
    n = 3
    A0 = rng.standard_normal((n, n))
    A0 -= (np.linalg.eigvals(A0).real.max() + rng.uniform(0.3, 1.5)) * np.eye(n)
    U = [rng.standard_normal(n) for _ in range(n_params + 1)]
    V = [rng.standard_normal(n) for _ in range(n_params + 1)]
    names = "abc"[:n_params]
    ranges = {}
    for i, nm in enumerate(names):
        lo = rng.uniform(-1.0, 0.0)
        ranges[nm] = (lo, lo + rng.uniform(0.5, 1.5))
    ps = [ureal(nm, (lo + hi) / 2, range=(lo, hi)) for nm, (lo, hi) in ranges.items()]
    Au = as_uncertain(A0)
    for i, p in enumerate(ps):
        Au = Au + U[i][:, None] * p * V[i][None, :]
    Au = Au + U[-1][:, None] * (ps[0] * ps[0]) * V[-1][None, :]
    B = rng.standard_normal((n, 1))
    C = rng.standard_normal((1, n))
    sysu = uss(Au, B, C, 0.0)

    def A_of(vals):                     # vals: (..., n_params) parameter values
        out = A0 + sum(vals[..., i, None, None] * np.outer(U[i], V[i]) for i in range(n_params))
        return out + (vals[..., 0] ** 2)[..., None, None] * np.outer(U[-1], V[-1])
    return sysu, A_of, ranges, names


def _grid_margin(A_of, ranges, names, K, m):
    """min max|delta| over grid points (|delta_i| <= K, m per axis) with an eigenvalue on or right of
    the axis, or inf; and the grid spacing."""
    t = np.linspace(-K, K, m)
    D = np.stack(np.meshgrid(*[t] * len(names), indexing="ij"), axis=-1)
    vals = np.empty_like(D)
    for i, nm in enumerate(names):
        lo, hi = ranges[nm]
        vals[..., i] = (lo + hi) / 2 + D[..., i] * (hi - lo) / 2
    absc = np.linalg.eigvals(A_of(vals)).real.max(axis=-1)
    bad = absc >= 0
    if not bad.any():
        return np.inf, t[1] - t[0]
    return float(np.abs(D[bad]).max(axis=-1).min()), t[1] - t[0]


@pytest.mark.parametrize("seed, n_params, m", [(s, 2, 400) for s in range(6)] + [(s, 3, 60) for s in range(100, 103)])
def test_margin_against_a_dense_grid(seed, n_params, m):
    sysu, A_of, ranges, names = _random_system(seed, n_params)
    # a u v^T + a^2 u3 v3^T needs a x3: the McMillan degree in a, rank [[h1, h2], [h2, 0]] with the
    # rank-one Markov parameters h1 = u v^T, h2 = u3 v3^T, is 3
    assert sysu.repetitions["a"] == 3 and all(sysu.repetitions[nm] == 1 for nm in names[1:])
    r = robstab(sysu)
    lo, hi = r.margin
    K = 3.0
    bf, h = _grid_margin(A_of, ranges, names, K, m)
    # an unstable grid point bounds the true margin from above, so the certificate lies below it
    assert lo <= bf, (lo, bf)
    if np.isfinite(bf):
        # the grid resolves the margin to about one spacing (the unstable region is not a sliver)
        assert hi <= bf + 1e-9 and hi >= bf - 2 * h * np.sqrt(n_params), (hi, bf, h)
    else:
        assert hi > K - 2 * h
    if np.isfinite(hi):
        # the destabilising values, put into A(p) built from the numbers, have an eigenvalue on the axis
        v = np.array([r.destabilizing[nm] for nm in names])
        ev = np.linalg.eigvals(A_of(v))
        assert np.max(ev.real) >= -10 * STABILITY_TOL * max(1.0, np.abs(ev).max()), ev
        assert np.max(np.abs(ev.real)) >= 0
        k = np.argmax(ev.real)
        assert abs(ev[k].imag) == pytest.approx(r.frequency, rel=1e-6, abs=1e-6)


def _lightly_damped_system(seed, zeta=1e-3):
    """Two modes with damping ratio zeta (1-5 and 8-30 rad/s) in random coordinates, and two
    parameters in [-1, 1] entering A through rank-one terms: margins of 1e-3 to 1e-1."""
    rng = np.random.default_rng(seed)
    A0 = np.zeros((4, 4))
    for i, w in enumerate((rng.uniform(1, 5), rng.uniform(8, 30))):
        A0[2 * i:2 * i + 2, 2 * i:2 * i + 2] = [[0.0, 1.0], [-w * w, -2 * zeta * w]]
    T = rng.standard_normal((4, 4))
    A0 = T @ A0 @ np.linalg.inv(T)
    U = [0.3 * rng.standard_normal(4) for _ in range(2)]
    V = [0.3 * rng.standard_normal(4) for _ in range(2)]
    ranges = {"a": (-1.0, 1.0), "b": (-1.0, 1.0)}
    Au = as_uncertain(A0)
    for i, nm in enumerate("ab"):
        Au = Au + U[i][:, None] * ureal(nm, 0.0, range=ranges[nm]) * V[i][None, :]

    def A_of(vals):
        return A0 + sum(vals[..., i, None, None] * np.outer(U[i], V[i]) for i in range(2))
    return uss(Au, np.ones((4, 1)), np.ones((1, 4)), 0.0), A_of, ranges, "ab"


@pytest.mark.parametrize("seed", range(4))
def test_lightly_damped_margin_against_a_dense_grid(seed):
    """Margins far below 1 set by modes with zeta = 1e-3 (the abscissa moves slowly with the
    parameters, so the axis tolerance of the search matters): lower <= grid margin, and the upper
    bound on (not inside) the margin."""
    sysu, A_of, ranges, names = _lightly_damped_system(seed)
    r = robstab(sysu)
    lo, hi = r.margin
    assert np.isfinite(hi)
    bf, h = _grid_margin(A_of, ranges, names, 3 * hi, 400)
    assert lo <= bf
    assert hi <= bf + 1e-12 and hi >= bf - 2 * h * np.sqrt(2), (hi, bf, h)
    v = np.array([r.destabilizing[nm] for nm in names])
    assert np.linalg.eigvals(A_of(v)).real.max() >= -1e-12


def test_search_limit():
    """a, b in [2, 4] have the margin 2 (s^3 + a s^2 + b s + 1): a search limited to 1.5 finds no
    destabilising set; the certificate is unchanged."""
    a, b = ureal("a", 3.0, range=(2.0, 4.0)), ureal("b", 3.0, range=(2.0, 4.0))
    r = robstab(utf([1.0], [1.0, a, b, 1.0]), search_limit=1.5)
    assert r.margin[1] == np.inf and r.destabilizing == {} and np.isnan(r.frequency)
    assert 1.99 * (1 - 1e-9) <= r.margin[0] <= 2.0
    assert "no destabilising perturbation was found up to 1.5 times the ranges" in r.report
    assert r.stable is True
    r2 = robstab(utf([1.0], [1.0, a, b, 1.0]), omega=np.logspace(-2, 2, 40))
    assert r2.margin[1] == pytest.approx(2.0, rel=1e-6) and r2.margin[0] <= 2.0


# ---------------------------------------------------------------------------------------------
# brute force: real mu of complex matrices, det(I - M Delta) = 0 solved for real Delta

def _real_zeros_2(M, k1, k2, span=4.0, n=8001):
    """Real (d1, d2) with det(I - M diag(d1 I_k1, d2 I_k2)) = 0 and |d1| <= span: for each d1 on a
    grid, the roots d2 of the polynomial in d2 (degree <= k2 <= 2, its coefficients interpolated
    from k2 + 1 determinants); real roots are kept (real M: real zeros fill curves), and a root
    whose imaginary part changes sign between neighbouring grid points is bisected to a real zero
    (complex M: the zeros are isolated points). Every zero returned is checked by the determinant,
    so 1 / min max|d| over them is a lower bound of real mu for this structure."""
    k = k1 + k2
    xs = np.arange(k2 + 1, dtype=float)
    Vinv = np.linalg.inv(np.vander(xs, k2 + 1))

    def det(d1, d2):
        d1, d2 = np.broadcast_arrays(np.asarray(d1, float), np.asarray(d2))
        diag = np.concatenate([np.repeat(d1[..., None], k1, -1), np.repeat(d2[..., None], k2, -1)], -1)
        return np.linalg.det(np.eye(k) - M * diag[..., None, :])

    def roots(d1):
        """(len(d1), k2) roots in d2, highest-degree coefficient assumed nonzero (generic M)."""
        d1 = np.atleast_1d(d1)
        c = det(d1[:, None], xs[None, :]) @ Vinv.T                      # (N, k2 + 1), highest first
        if k2 == 1:
            return (-c[:, 1] / c[:, 0])[:, None]
        disc = np.sqrt(c[:, 1] ** 2 - 4 * c[:, 0] * c[:, 2] + 0j)
        return np.stack([(-c[:, 1] + disc) / (2 * c[:, 0]), (-c[:, 1] - disc) / (2 * c[:, 0])], -1)

    d1s = np.linspace(-span, span, n)
    R = roots(d1s)
    out = []
    real = np.abs(R.imag) <= 1e-12 * np.maximum(1.0, np.abs(R))
    for i, j in zip(*np.nonzero(real)):
        out.append((d1s[i], R[i, j].real))
    # match the roots of neighbouring grid points (nearest neighbour; k2 <= 2)
    if k2 == 2:
        swap = (np.abs(R[1:, 0] - R[:-1, 1]) + np.abs(R[1:, 1] - R[:-1, 0])
                < np.abs(R[1:, 0] - R[:-1, 0]) + np.abs(R[1:, 1] - R[:-1, 1]))
        for i in np.nonzero(swap)[0]:
            R[i + 1:] = R[i + 1:, ::-1]
    for i, j in zip(*np.nonzero(np.sign(R[:-1].imag) * np.sign(R[1:].imag) < 0)):
        lo, hi, ref = d1s[i], d1s[i + 1], R[i, j]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            r = roots(mid)[0]
            r = r[int(np.argmin(np.abs(r - ref)))]
            if np.sign(r.imag) == np.sign(ref.imag):
                lo, ref = mid, r
            else:
                hi = mid
        r = roots(0.5 * (lo + hi))[0]
        d2 = r[int(np.argmin(np.abs(r - ref)))]
        if abs(d2.imag) <= 1e-6 * max(1.0, abs(d2)):
            out.append((0.5 * (lo + hi), d2.real))
    return [(a, b) for a, b in out if abs(det(a, b)) <= 1e-6]


@pytest.mark.parametrize("seed", range(8))
def test_mixed_mu_upper_bound_above_brute_force_real_mu(seed):
    """The bound robstab uses (every repetition an independent real scalar, mussv / AB13MD) must be
    >= 1 / min max(|d1|, |d2|) over the real zeros of det(I - M Delta) with the repeated
    structure diag(d1 I_k1, d2 I_k2) (a subset of the independent one)."""
    rng = np.random.default_rng(seed)
    k1, k2 = [(1, 1), (2, 1), (1, 2), (2, 2)][seed % 4]
    k = k1 + k2
    A = rng.standard_normal((4, 4))
    A -= (np.linalg.eigvals(A).real.max() + 0.2) * np.eye(4)
    sys = control.ss(A, rng.standard_normal((4, k)), rng.standard_normal((k, 4)), 0.3 * rng.standard_normal((k, k)))
    found = 0
    for w in np.r_[0.0, rng.uniform(0.05, 5.0, 3)]:
        M = np.asarray(sys(np.array([1j * w]), squeeze=False))[:, :, 0]
        if w == 0:
            M = M.real
        zeros = _real_zeros_2(M, k1, k2)
        if not zeros:
            continue
        found += 1
        brute = 1.0 / min(max(abs(d1), abs(d2)) for d1, d2 in zeros)
        up = mussv(M.astype(complex), [[-1, 0]] * k, lower=False).upper
        assert up >= brute * (1 - 1e-9), (w, up, brute, zeros)
        # and the repeated structure's own bound (D/G scalings) too
        up_rep = mussv(M.astype(complex), [[-k1, 0], [-k2, 0]], lower=False).upper
        assert up_rep >= brute * (1 - 1e-7), (w, up_rep, brute)
        assert up >= up_rep * (1 - 1e-6)          # independent scalars: a larger set, a larger bound
    assert found >= 1


# ---------------------------------------------------------------- the search's batched abscissa

def _random_uncertain(seed):
    """A stable closed loop with three real parameters (one repeated), random coefficients."""
    rng = np.random.default_rng(seed)
    a = ureal("a", 2.0 + rng.uniform(0, 1), range=(1.0, 4.0))
    b = ureal("b", 3.0 + rng.uniform(0, 1), range=(2.0, 5.0))
    c = ureal("c", 1.0, range=(0.5, 1.5))
    # s^4 + a s^3 + b s^2 + a c s + 1 (a repeated, a c a product): a polynomial with known roots per point
    return utf([1.0], [1.0, a, b, a * c, 1.0]), (lambda v: [1.0, v["a"], v["b"], v["a"] * v["c"], 1.0])


def _written_out_a(M, delta, k):
    """A of F_u(M, diag(delta)) by 2-D products, one delta at a time (the closing the batch replaced)."""
    Dl = np.diag(delta)
    n = M.a.shape[0]
    Q = np.linalg.solve(np.eye(k) - M.d[:k, :k] @ Dl, np.hstack([M.c[:k], M.d[:k, k:]]))
    return M.a + M.b[:, :k] @ Dl @ Q[:, :n]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_batched_abscissa_is_the_substituted_systems_abscissa(seed):
    """The search's stacked abscissa at each delta equals the largest real part of the roots of the
    characteristic polynomial with the values substituted (numpy's roots: independent of the LFT),
    and equals, bit for bit, the abscissa of the LFT closed at that delta alone (a row does not
    depend on its neighbours in the stack) and of the closing written out with 2-D products."""
    from replication.robust.robstab import _Abscissa, _abscissa
    from replication.robust.uncertain import _close_delta
    usys, poly = _random_uncertain(seed)
    U = as_uncertain(usys)
    names = [n for n, _ in U.blocks]
    counts = [k for _, k in U.blocks]
    absc = _Abscissa(U.M, U.nw, U.blocks)
    D = np.random.default_rng(seed).uniform(-1.5, 1.5, (40, len(names)))
    got = absc.batch(D)
    one = np.array([np.linalg.eigvals(_close_delta(U.M, np.repeat(d, counts), U.nw)[0]).real.max() for d in D])
    assert np.array_equal(got, one)
    written = np.array([np.linalg.eigvals(_written_out_a(U.M, np.repeat(d, counts), U.nw)).real.max() for d in D])
    assert np.array_equal(got, written)
    assert np.array_equal(got, [_abscissa(U.M, U.nw, U.blocks, d) for d in D])
    assert np.array_equal(got, [absc(d) for d in D])
    for d, g in zip(D, got):
        v = {n: float(U.parameters[n].value(x)) for n, x in zip(names, d)}
        expected = np.roots(poly(v)).real.max()
        assert abs(g - expected) <= 1e-8 * max(1.0, abs(expected)), (d, g, expected)


def test_batched_abscissa_marks_an_ill_posed_delta_unstable():
    """Where I - D_zw Delta is singular (here the leading coefficient b s^2 + s + 1 reaches b = 0)
    the abscissa is inf, as one at a time."""
    from replication.robust.robstab import _Abscissa, _abscissa
    b = ureal("b", 1.0, range=(0.5, 1.5))
    U = as_uncertain(utf([1.0], [b, 1.0, 1.0]))
    absc = _Abscissa(U.M, U.nw, U.blocks)
    D = np.array([[-2.0], [0.0], [0.5]])                  # b = 1 - 0.5 * 2 = 0 at delta = -2
    got = absc.batch(D)
    assert got[0] == np.inf and np.isfinite(got[1:]).all()
    for d, g in zip(D[1:, 0], got[1:]):                   # b s^2 + s + 1 at b = 1 + 0.5 d
        assert g == pytest.approx(np.roots([1.0 + 0.5 * d, 1.0, 1.0]).real.max(), rel=1e-9)
    assert _abscissa(U.M, U.nw, U.blocks, D[0]) == np.inf


@pytest.mark.parametrize("root", [1e-3, 0.0371, 0.5, 2.999, 3.0])
def test_first_crossing_batched_scan_finds_the_same_crossing(root):
    """f(t d) = t - root crosses at t = root: the chunked scan and the one-by-one scan bisect the same
    bracket to the same t; beyond t_max neither finds one."""
    from replication.robust.robstab import _first_crossing
    d = np.array([1.0, -0.5])

    def f(x):
        return x[0] - root

    def fb(X):
        return X[:, 0] - root
    a = _first_crossing(f, d, 3.0)
    b = _first_crossing(f, d, 3.0, batch=fb, chunk=5)
    assert a == b and abs(a - root) <= 1e-9 * root
    assert _first_crossing(f, d, root * 0.9, batch=fb) == np.inf == _first_crossing(f, d, root * 0.9)


@pytest.mark.parametrize("root", [0.123456789, 0.5, 0.999])
@pytest.mark.parametrize("iters", [1, 2, 7, 50])
def test_two_step_bisection_takes_the_sequential_steps(root, iters):
    """The bisection that evaluates two steps at once ends where the step-by-step one ends, for an odd
    and an even step budget and for the 1e-10 stop; the bracket (0, 1] halves per step."""
    from replication.robust.robstab import _bisect
    d = np.array([1.0])
    calls = []

    def f(x):
        calls.append(1)
        return x[0] - root

    def fb(X):
        return X[:, 0] - root
    seq = _bisect(f, d, 0.0, 1.0, iters)
    n = len(calls)                                   # steps taken: the budget, or fewer at the 1e-10 stop
    assert n == iters or (n < iters and 2.0 ** -n <= 1e-10 * seq < 2.0 ** -(n - 1))
    assert _bisect(f, d, 0.0, 1.0, iters, fb) == seq
    assert root <= seq <= root + 2.0 ** -n
