"""Uncertain objects (replication.robust.uncertain) against independent constructions.

Every expected value here is built from the numbers alone: numpy arithmetic for matrices and
python-control arithmetic (tf, ss, feedback, append, ...) for systems, evaluated by
python-control's own frequency response. The object's two evaluations, closing its LFT
(``evaluate_lft``) and substituting into the original expression (``sample``), must both equal
that construction at random points of the parameter box.
"""

import control
import numpy as np
import pytest

from replication.robust import (RealParameter, Uncertain, UncertainError, append, feedback, hstack, inv, parallel,
                                series, ureal, uss, utf, vstack)
from replication.robust.uncertain import as_uncertain, block

#: Declared ranges of the three test parameters (set below with all three ureal styles).
RANGES = {"a": (1.0, 3.5), "b": (-2.1, -0.9), "c": (0.5, 1.2)}
NOMINALS = {"a": 2.0, "b": -1.5, "c": 0.7}
#: Frequencies of the comparisons [rad/s].
W = np.array([0.0, 0.37, 1.3, 4.1, 23.0])


def params():
    a = ureal("a", 2.0, range=(1.0, 3.5))            # nominal off the centre 2.25
    b = ureal("b", -1.5, percent=40)                  # -1.5 -+ 0.6
    c = ureal("c", 0.7, plusminus=(0.2, 0.5))         # asymmetric
    return a, b, c


def to_value(name, delta):
    lo, hi = RANGES[name]
    return lo + (np.asarray(delta) + 1.0) * (hi - lo) / 2.0


def response(x, w=W):
    """(outputs, inputs, len(w)) by python-control's own evaluation (numpy for matrices)."""
    if isinstance(x, np.ndarray):
        return np.repeat(np.atleast_2d(x).astype(complex)[:, :, None], len(w), axis=2)
    return np.asarray(x(1j * np.asarray(w), squeeze=False))


def relerr(x, y):
    return float(np.abs(x - y).max() / max(1.0, np.abs(y).max()))


def const(x):
    """A python-control static gain (for hand-built interconnections)."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    return control.ss(np.zeros((0, 0)), np.zeros((0, x.shape[1])), np.zeros((x.shape[0], 0)), x)


def hand_S(v):
    a, b, c = v["a"], v["b"], v["c"]
    return control.ss([[0.0, 1.0], [b, -a]], [[0.0], [c]], [[1.0, a]], [[0.5 * c]])


def hand_G(v):
    return control.tf([1.0], [1.0, v["a"], v["c"], 1.0])


def uS(a, b, c):
    return uss(block([[0.0, 1.0], [b, -a]]), vstack([0.0, c]), hstack([1.0, a]), 0.5 * c)


def uG(a, b, c):
    return utf([1.0], [1.0, a, c, 1.0])


def X_(a, b, c):
    return block([[a, b], [c, 1.0]])


def hX(v):
    return np.array([[v["a"], v["b"]], [v["c"], 1.0]])


# name -> (uncertain builder, independent builder)
STATIC = {
    "a*b + a": (lambda a, b, c: a * b + a, lambda v: v["a"] * v["b"] + v["a"]),
    "a*a": (lambda a, b, c: a * a, lambda v: v["a"] ** 2),
    "a**3 - 2b": (lambda a, b, c: a ** 3 - 2 * b, lambda v: v["a"] ** 3 - 2 * v["b"]),
    "a / b": (lambda a, b, c: a / b, lambda v: v["a"] / v["b"]),
    "b**-2": (lambda a, b, c: b ** -2, lambda v: v["b"] ** -2),
    "(a + b) / (b c)": (lambda a, b, c: (a + b) / (b * c), lambda v: (v["a"] + v["b"]) / (v["b"] * v["c"])),
    "3 - a c / (1 + a)": (lambda a, b, c: 3 - a * c / (1 + a), lambda v: 3 - v["a"] * v["c"] / (1 + v["a"])),
    "1 / (1 / a + 1 / c)": (lambda a, b, c: 1 / (1 / a + 1 / c), lambda v: 1 / (1 / v["a"] + 1 / v["c"])),
    "X": (X_, hX),
    "X @ X": (lambda a, b, c: X_(a, b, c) @ X_(a, b, c), lambda v: hX(v) @ hX(v)),
    "X * X": (lambda a, b, c: X_(a, b, c) * X_(a, b, c), lambda v: hX(v) @ hX(v)),
    "X ** 3": (lambda a, b, c: X_(a, b, c) ** 3, lambda v: np.linalg.matrix_power(hX(v), 3)),
    "X ** -1": (lambda a, b, c: X_(a, b, c) ** -1, lambda v: np.linalg.inv(hX(v))),
    "inv(X) * b": (lambda a, b, c: inv(X_(a, b, c)) * b, lambda v: np.linalg.inv(hX(v)) * v["b"]),
    "X / a": (lambda a, b, c: X_(a, b, c) / a, lambda v: hX(v) / v["a"]),
    "2 X": (lambda a, b, c: 2 * X_(a, b, c), lambda v: 2 * hX(v)),
    "a X": (lambda a, b, c: a * X_(a, b, c), lambda v: v["a"] * hX(v)),
    "X c": (lambda a, b, c: X_(a, b, c) * c, lambda v: hX(v) * v["c"]),
    "ones(3,2) X": (lambda a, b, c: np.ones((3, 2)) * X_(a, b, c), lambda v: np.ones((3, 2)) @ hX(v)),
    "X ones(2,3) b": (lambda a, b, c: X_(a, b, c) * np.ones((2, 3)) * b, lambda v: hX(v) @ np.ones((2, 3)) * v["b"]),
    "a ones(2,3)": (lambda a, b, c: a * np.ones((2, 3)), lambda v: v["a"] * np.ones((2, 3))),
    # documented (uncertain.parallel): a number added to a square object is a multiple of the identity
    # (numpy and python-control add it to every entry instead)
    "X - 1 (identity)": (lambda a, b, c: X_(a, b, c) - 1, lambda v: hX(v) - np.eye(2)),
    "1 - X (identity)": (lambda a, b, c: 1 - X_(a, b, c), lambda v: np.eye(2) - hX(v)),
    "-X + X X": (lambda a, b, c: -X_(a, b, c) + X_(a, b, c) * X_(a, b, c),
                 lambda v: -hX(v) + hX(v) @ hX(v)),
    "X[0, :]": (lambda a, b, c: X_(a, b, c)[0, :], lambda v: hX(v)[[0], :]),
    "X[:, 1]": (lambda a, b, c: X_(a, b, c)[:, 1], lambda v: hX(v)[:, [1]]),
    "X[1, 0]": (lambda a, b, c: X_(a, b, c)[1, 0], lambda v: hX(v)[[1]][:, [0]]),
    "X[-1, ::-1]": (lambda a, b, c: X_(a, b, c)[-1, ::-1], lambda v: hX(v)[[-1]][:, ::-1]),
    "append(a, X)": (lambda a, b, c: append(a, X_(a, b, c)),
                     lambda v: np.block([[v["a"], np.zeros((1, 2))], [np.zeros((2, 1)), hX(v)]])),
    "hstack": (lambda a, b, c: hstack([X_(a, b, c), a * np.ones((2, 1))]),
               lambda v: np.hstack([hX(v), v["a"] * np.ones((2, 1))])),
    "vstack": (lambda a, b, c: vstack([X_(a, b, c), hstack([c, c * c])]),
               lambda v: np.vstack([hX(v), [[v["c"], v["c"] ** 2]]])),
    "series(X, ones(1,2))": (lambda a, b, c: series(X_(a, b, c), np.ones((1, 2))), lambda v: np.ones((1, 2)) @ hX(v)),
    "feedback(X, I) static": (lambda a, b, c: inv(np.eye(2) + X_(a, b, c)) * X_(a, b, c),
                              lambda v: np.linalg.solve(np.eye(2) + hX(v), hX(v))),
}

DYNAMIC = {
    "utf([1], [1, a, c, 1])": (uG, hand_G),
    "utf uncertain num and den": (lambda a, b, c: utf([a, b], [1.0, c * a, -b]),
                                  lambda v: control.tf([v["a"], v["b"]], [1.0, v["c"] * v["a"], -v["b"]])),
    "utf uncertain leading coefficient": (lambda a, b, c: utf([c, 1.0], [c, a, 1.0]),
                                          lambda v: control.tf([v["c"], 1.0], [v["c"], v["a"], 1.0])),
    "utf biproper": (lambda a, b, c: utf([a, b * c, 1.0], [1.0, c, a * a]),
                     lambda v: control.tf([v["a"], v["b"] * v["c"], 1.0], [1.0, v["c"], v["a"] ** 2])),
    "uss(A, B, C, D)": (uS, hand_S),
    "uss(N, 2)": (lambda a, b, c: uss(block([[0.0, 1.0, 0.0], [b, -a, c], [1.0, a, 0.5 * c]]), 2), hand_S),
    "feedback(S, 2)": (lambda a, b, c: feedback(uS(a, b, c), 2.0), lambda v: control.feedback(hand_S(v), 2.0)),
    "feedback(S, a)": (lambda a, b, c: feedback(uS(a, b, c), a), lambda v: control.feedback(hand_S(v), v["a"])),
    "feedback(S, c, +1)": (lambda a, b, c: feedback(uS(a, b, c), 0.3 * c, sign=1),
                           lambda v: control.feedback(hand_S(v), 0.3 * v["c"], sign=1)),
    "feedback(b S, tf)": (lambda a, b, c: feedback(uS(a, b, c) * b, control.tf([1.0], [1.0, 1.0])),
                          lambda v: control.feedback(hand_S(v) * v["b"], control.tf([1.0], [1.0, 1.0]))),
    "S - G": (lambda a, b, c: uS(a, b, c) - uG(a, b, c), lambda v: hand_S(v) - hand_G(v)),
    "parallel(S, G)": (lambda a, b, c: parallel(uS(a, b, c), uG(a, b, c)), lambda v: hand_S(v) + hand_G(v)),
    "S * G": (lambda a, b, c: uS(a, b, c) * uG(a, b, c), lambda v: hand_S(v) * hand_G(v)),
    "S / (G + 2)": (lambda a, b, c: uS(a, b, c) / (uG(a, b, c) + 2),
                    lambda v: hand_S(v) * (1 / (hand_G(v) + 2))),
    "G ** 2 - a G": (lambda a, b, c: uG(a, b, c) ** 2 - a * uG(a, b, c),
                     lambda v: hand_G(v) * hand_G(v) - v["a"] * hand_G(v)),
    "tf * a + ss": (lambda a, b, c: control.tf([1.0, 2.0], [1.0, 3.0]) * a + control.ss(-1.0, 1.0, 1.0, 0.0),
                    lambda v: control.tf([1.0, 2.0], [1.0, 3.0]) * v["a"] + control.ss(-1.0, 1.0, 1.0, 0.0)),
    "hstack([S, G])": (lambda a, b, c: hstack([uS(a, b, c), uG(a, b, c)]),
                       lambda v: _hstack_hand(hand_S(v), hand_G(v))),
    "vstack([S, a G])": (lambda a, b, c: vstack([uS(a, b, c), uG(a, b, c) * a]),
                         lambda v: _vstack_hand(hand_S(v), hand_G(v) * v["a"])),
    "append(S, G, a)": (lambda a, b, c: append(uS(a, b, c), uG(a, b, c), a),
                        lambda v: control.append(hand_S(v), control.ss(hand_G(v)), const(v["a"]))),
    "append(S, G)[0, 0]": (lambda a, b, c: append(uS(a, b, c), uG(a, b, c))[0, 0], hand_S),
    "append(S, G, a)[1:, :2]": (lambda a, b, c: append(uS(a, b, c), uG(a, b, c), a)[1:, :2],
                                lambda v: control.append(hand_S(v), control.ss(hand_G(v)),
                                                         const(v["a"]))[1:, :2]),
    "MIMO feedback, constant": (lambda a, b, c: feedback(append(uS(a, b, c), uG(a, b, c)),
                                                         np.array([[0.0, 1.0], [1.0, 0.0]])),
                                lambda v: control.feedback(control.append(hand_S(v), control.ss(hand_G(v))),
                                                           np.array([[0.0, 1.0], [1.0, 0.0]]))),
    "MIMO feedback, uncertain": (lambda a, b, c: feedback(append(uS(a, b, c), uG(a, b, c)),
                                                          block([[0.0, a], [c, 0.0]])),
                                 lambda v: control.feedback(control.append(hand_S(v), control.ss(hand_G(v))),
                                                            const([[0.0, v["a"]], [v["c"], 0.0]]))),
    "sensitivity (I + P X)^-1": (lambda a, b, c: feedback(as_uncertain(np.eye(2)),
                                                          append(uS(a, b, c), uG(a, b, c)) * X_(a, b, c)),
                                 lambda v: control.feedback(const(np.eye(2)), control.append(
                                     hand_S(v), control.ss(hand_G(v))) * const(hX(v)))),
}


def _hstack_hand(P, Q):
    P, Q = control.ss(P), control.ss(Q)
    return control.ss(np.block([[P.A, np.zeros((P.nstates, Q.nstates))], [np.zeros((Q.nstates, P.nstates)), Q.A]]),
                      np.block([[P.B, np.zeros((P.nstates, Q.ninputs))], [np.zeros((Q.nstates, P.ninputs)), Q.B]]),
                      np.hstack([P.C, Q.C]), np.hstack([P.D, Q.D]))


def _vstack_hand(P, Q):
    P, Q = control.ss(P), control.ss(Q)
    return control.ss(np.block([[P.A, np.zeros((P.nstates, Q.nstates))], [np.zeros((Q.nstates, P.nstates)), Q.A]]),
                      np.vstack([P.B, Q.B]),
                      np.block([[P.C, np.zeros((P.noutputs, Q.nstates))], [np.zeros((Q.noutputs, P.nstates)), Q.C]]),
                      np.vstack([P.D, Q.D]))


def _check(U, hand, seed, n_points=4, tol=1e-9):
    rng = np.random.default_rng(seed)
    names = sorted(U.parameters)
    # corners of the box and random interior points (normalised deltas)
    pts = [dict(zip(names, rng.uniform(-1, 1, len(names)))) for _ in range(n_points)]
    pts.append({n: 1.0 for n in names})
    pts.append({n: -1.0 for n in names})
    for d in pts:
        v = {n: float(to_value(n, d[n])) for n in names}
        full = {**NOMINALS, **v}
        ref = response(hand(full))
        lft = U.evaluate_lft(d)
        sub = U.sample(v)
        assert isinstance(lft, np.ndarray) == isinstance(sub, np.ndarray) == U.is_static
        assert relerr(response(lft), ref) < tol, (d, response(lft), ref)
        assert relerr(response(sub), ref) < tol, (v, response(sub), ref)


@pytest.mark.parametrize("name", list(STATIC))
def test_static_expressions_lft_and_substitution_equal_numpy(name):
    build, hand = STATIC[name]
    U = build(*params())
    assert U.is_static
    assert U.shape == np.atleast_2d(hand(NOMINALS)).shape
    _check(U, lambda v: np.atleast_2d(np.asarray(hand(v), dtype=float)), seed=len(name))
    # the nominal substitutes the declared nominal values
    assert np.allclose(U.nominal, np.atleast_2d(hand(NOMINALS)), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", list(DYNAMIC))
def test_systems_lft_and_substitution_equal_python_control(name):
    build, hand = DYNAMIC[name]
    U = build(*params())
    assert not U.is_static
    ref = hand(NOMINALS)
    assert U.shape == (ref.noutputs, ref.ninputs)
    _check(U, hand, seed=len(name))
    assert relerr(response(U.nominal), response(ref)) < 1e-9


def test_lft_export_closes_to_the_independent_system():
    """.lft() is (M, blk) with blk in mussv's convention; closing M's upper LFT by hand (numpy
    formula, not the module's) at a delta gives the python-control construction."""
    a, b, c = params()
    U = feedback(append(uS(a, b, c), uG(a, b, c)), block([[0.0, a], [c, 0.0]]))
    M, blk = U.lft()
    assert isinstance(M, control.StateSpace)
    assert blk == [[-k, 0] for _, k in U.blocks]
    k = sum(kk for _, kk in U.blocks)
    assert M.ninputs == k + U.ninputs and M.noutputs == k + U.noutputs
    rng = np.random.default_rng(5)
    for _ in range(3):
        d = {n: rng.uniform(-1, 1) for n in "abc"}
        Dl = np.diag(np.concatenate([np.full(kk, d[n]) for n, kk in U.blocks]))
        ref = response(control.feedback(control.append(hand_S({n: to_value(n, d[n]) for n in "abc"}),
                                                       control.ss(hand_G({n: to_value(n, d[n]) for n in "abc"}))),
                                        const([[0.0, to_value("a", d["a"])], [to_value("c", d["c"]), 0.0]])))
        Mw = response(M)
        out = np.empty_like(ref)
        for i in range(len(W)):
            M11, M12, M21, M22 = Mw[:k, :k, i], Mw[:k, k:, i], Mw[k:, :k, i], Mw[k:, k:, i]
            out[:, :, i] = M22 + M21 @ Dl @ np.linalg.solve(np.eye(k) - M11 @ Dl, M12)
        assert relerr(out, ref) < 1e-9


def test_random_expressions_lft_equals_substitution():
    """Random trees of + - * / ** over the three parameters and numbers (scalars), evaluated at
    random points: LFT, substitution and plain float arithmetic agree."""
    rng = np.random.default_rng(11)

    def build(depth):
        if depth == 0 or rng.random() < 0.2:
            if rng.random() < 0.7:
                n = "abc"[rng.integers(3)]
                return n, lambda v, n=n: v[n]
            x = float(np.round(rng.uniform(0.5, 2.0), 3))
            return repr(x), lambda v, x=x: x
        op = rng.choice(["+", "-", "*", "/", "**"])
        (sl, fl), (sr, fr) = build(depth - 1), build(depth - 1)
        if op == "/":
            # divide by something that never vanishes on the box: 2 + x^2
            return f"({sl}) / (2 + ({sr})**2)", lambda v: fl(v) / (2 + fr(v) ** 2)
        if op == "**":
            k = int(rng.integers(-1, 3))
            if k < 0:
                return f"(3 + ({sl})**2)**{k}", lambda v: (3 + fl(v) ** 2) ** k
            return f"({sl})**{k}", lambda v: fl(v) ** k
        return f"({sl}) {op} ({sr})", {"+": lambda v: fl(v) + fr(v), "-": lambda v: fl(v) - fr(v),
                                       "*": lambda v: fl(v) * fr(v)}[op]

    a, b, c = params()
    env = {"a": a, "b": b, "c": c}
    for _ in range(25):
        text, f = build(3)
        U = eval(text, {}, dict(env))                                 # noqa: S307 (our own expression)
        U = as_uncertain(U)
        names = sorted(U.parameters)
        for _ in range(3):
            d = {n: float(rng.uniform(-1, 1)) for n in names}
            v = {**NOMINALS, **{n: float(to_value(n, d[n])) for n in names}}
            ref = f(v)
            lft = float(U.evaluate_lft(d)[0, 0])
            sub = float(U.sample({n: v[n] for n in names})[0, 0])
            assert abs(lft - ref) <= 1e-9 * max(1.0, abs(ref)), text
            assert abs(sub - ref) <= 1e-9 * max(1.0, abs(ref)), text


# ---------------------------------------------------------------------------------------------
# parameters

def test_ureal_ranges_and_normalisation():
    a, b, c = params()
    pa, pb, pc = a.parameters["a"], b.parameters["b"], c.parameters["c"]
    assert isinstance(pa, RealParameter)
    assert (pa.lower, pa.upper, pa.nominal) == (1.0, 3.5, 2.0)
    assert pb.lower == pytest.approx(-2.1, rel=1e-15) and pb.upper == pytest.approx(-0.9, rel=1e-15)
    assert pc.lower == pytest.approx(0.5) and pc.upper == pytest.approx(1.2)
    assert pa.center == 2.25 and pa.half_width == 1.25
    # delta = -1, 0, 1 are the range's ends and centre; the 1 x 1 LFT is affine in delta
    for U, n in ((a, "a"), (b, "b"), (c, "c")):
        lo, hi = RANGES[n]
        for d, x in ((-1.0, lo), (0.0, (lo + hi) / 2), (1.0, hi), (0.3, lo + 1.3 * (hi - lo) / 2)):
            assert U.evaluate_lft({n: d})[0, 0] == pytest.approx(x, rel=1e-14)
            assert U.sample({n: x})[0, 0] == x
        assert U.nominal[0, 0] == NOMINALS[n]
        assert U.repetitions == {n: 1}
        assert U.shape == (1, 1) and U.is_static
    # missing names: the nominal in sample, the centre in evaluate_lft
    X = a * b
    assert X.sample({"a": 3.0})[0, 0] == pytest.approx(3.0 * -1.5)
    assert X.evaluate_lft({"a": 1.0})[0, 0] == pytest.approx(3.5 * -1.5)


def test_sample_draws_are_reproducible_and_inside_the_ranges():
    a, b, c = params()
    U = a * b + c
    samples, draws = U.sample(200, seed=3)
    samples2, draws2 = U.sample(n=200, seed=3)
    assert draws == draws2 and len(samples) == 200
    for s, v in zip(samples, draws):
        assert set(v) == {"a", "b", "c"}
        for n, x in v.items():
            assert RANGES[n][0] <= x <= RANGES[n][1]
        assert s[0, 0] == pytest.approx(v["a"] * v["b"] + v["c"], rel=1e-14)
    vals = np.array([v["a"] for v in draws])
    assert vals.min() < 1.2 and vals.max() > 3.3          # spread over the range, not the nominal
    assert U.sample(5, seed=4)[1] != draws[:5]


# ---------------------------------------------------------------------------------------------
# repetitions

@pytest.mark.parametrize("build, expected", [
    (lambda a, b, c: a * b + a, {"a": 1, "b": 1}),
    (lambda a, b, c: a * a, {"a": 2}),
    (lambda a, b, c: a ** 3, {"a": 3}),
    (lambda a, b, c: a + a + 2 * a, {"a": 1}),
    (lambda a, b, c: a * b * c, {"a": 1, "b": 1, "c": 1}),
    (lambda a, b, c: 1 / a, {"a": 1}),
    (lambda a, b, c: a / (1 + a), {"a": 1}),
    (lambda a, b, c: a * np.ones((3, 3)), {"a": 1}),
    (lambda a, b, c: utf([1.0], [1.0, a, a, 1.0]), {"a": 1}),
    (lambda a, b, c: utf([1.0], [1.0, a, b, 1.0]), {"a": 1, "b": 1}),
    (lambda a, b, c: utf([1.0], [1.0, a, a * a, 1.0]), {"a": 2}),
    (lambda a, b, c: utf([a, 1.0], [1.0, a, c]), {"a": 1, "c": 1}),
])
def test_repetition_counts(build, expected):
    """Minimal counts: an LFT with delta repeated k times is rational of degree <= k in delta, so
    a^2 needs 2 and a^3 needs 3; expressions affine in each parameter need 1."""
    U = build(*params())
    assert U.repetitions == expected
    assert sorted(n for n, _ in U.blocks) == sorted(expected)
    assert U.nw == sum(expected.values())


# ---------------------------------------------------------------------------------------------
# bad input

@pytest.mark.parametrize("kwargs, match", [
    (dict(plusminus=0.0), r"'x'.*zero-width or inverted"),
    (dict(plusminus=(0.0, 0.0)), r"'x'.*zero-width or inverted"),
    (dict(range=(2.0, 2.0)), r"'x'.*lo < hi.*\(2, 2\).*zero-width"),
    (dict(range=(3.0, 1.0)), r"'x'.*lo < hi.*\(3, 1\).*inverted"),
    (dict(range=(2.5, 3.0)), r"'x'.*lo <= nominal <= hi.*\(2\.5, 3\).*nominal 2"),
    (dict(range=(0.0, 1.5)), r"'x'.*lo <= nominal <= hi.*nominal 2"),
    (dict(percent=0.0), r"'x' percent: expected > 0, got 0"),
    (dict(percent=-5), r"'x' percent: expected > 0, got -5"),
    (dict(plusminus=-1.0), r"'x' plusminus: expected d >= 0"),
    (dict(plusminus=(0.5, -0.1)), r"'x' plusminus: expected d >= 0"),
    (dict(range=(0.0, 1.0, 2.0)), r"'x' range: expected \(lo, hi\)"),
    (dict(), r"'x': expected exactly one of percent, plusminus, range; got none"),
    (dict(percent=10, range=(1.0, 3.0)), r"'x': expected exactly one of .*got percent, range"),
])
def test_ureal_bad_ranges(kwargs, match):
    with pytest.raises(UncertainError, match=match):
        ureal("x", 2.0, **kwargs)


def test_ureal_bad_name_and_zero_nominal_percent():
    with pytest.raises(UncertainError, match=r"ureal name: expected an identifier, got '1a'"):
        ureal("1a", 1.0, percent=10)
    with pytest.raises(UncertainError, match=r"'z'.*\(0, 0\).*zero-width"):
        ureal("z", 0.0, percent=10)               # a percentage of 0 is a zero-width range


def test_unknown_name_in_sample_and_evaluate_lft():
    a, b, c = params()
    U = a * b
    with pytest.raises(UncertainError, match=r"unknown parameter\(s\) 'd'; expected names among \['a', 'b'\]"):
        U.sample({"a": 1.0, "d": 2.0})
    with pytest.raises(UncertainError, match=r"unknown parameter\(s\) 'c'"):
        U.sample({"c": 1.0})
    with pytest.raises(UncertainError, match=r"unknown parameter\(s\) 'q'"):
        U.evaluate_lft({"q": 0.0})


def test_same_name_with_different_ranges_is_refused():
    with pytest.raises(UncertainError, match=r"parameter 'a' is declared twice with different ranges"):
        ureal("a", 1.0, percent=3) + ureal("a", 1.0, percent=5)
    # the same declaration twice is one parameter
    assert (ureal("a", 1.0, percent=3) * ureal("a", 1.0, percent=3)).repetitions == {"a": 2}


def test_division_by_a_parameter_whose_range_contains_zero():
    z = ureal("z", 1.0, range=(-1.0, 3.0))          # centre 1, zero inside
    with pytest.raises(UncertainError, match=r"singular LFT.*z = 0\b.*range contains 0"):
        1 / z
    with pytest.raises(UncertainError, match=r"singular LFT"):
        z ** -2
    with pytest.raises(UncertainError, match=r"inverse: the feedthrough is singular at the centre"):
        1 / ureal("y", 0.0, range=(-1.0, 1.0))
    # zero only at the boundary of the range is still singular
    with pytest.raises(UncertainError, match=r"singular LFT"):
        1 / ureal("e", 1.0, range=(0.0, 2.0))
    # a range that excludes 0 is fine
    assert (1 / ureal("p", 1.0, range=(0.01, 2.0))).sample({"p": 0.5})[0, 0] == 2.0


def test_singular_matrix_inverse_and_leading_coefficient():
    a = ureal("a", 2.0, range=(1.0, 3.0))
    b = ureal("b", 1.0, range=(0.0, 2.0))
    with pytest.raises(UncertainError, match=r"singular LFT.*a = .*b = "):
        inv(block([[a, b], [b, a]]))                # det a^2 - b^2 = 0 at a = b
    with pytest.raises(UncertainError, match=r"singular LFT"):
        utf([1.0], [b, 1.0, 1.0])                   # leading coefficient b in [0, 2]
    with pytest.raises(UncertainError, match=r"utf: the leading denominator coefficient is zero"):
        utf([1.0], [0.0, 1.0, 1.0])


def test_algebraic_loop_singular_inside_the_box():
    """feedback(c, 1, +1) = c / (1 - c) with c in [0.5, 3] is undefined at c = 1."""
    c = ureal("c", 1.5, range=(0.5, 3.0))
    with pytest.raises(UncertainError, match=r"singular LFT.*c = 1\b"):
        feedback(c, 1.0, sign=1)
    S = control.ss(-1.0, 1.0, 1.0, 0.0)
    with pytest.raises(UncertainError, match=r"singular LFT"):
        feedback(S + c, 1.0, sign=1)                 # the feedthrough c closes the same loop
    with pytest.raises(UncertainError, match=r"not well posed"):
        feedback(2.0, 0.5, sign=1)                   # 1 - 2 * 0.5 = 0: singular everywhere
    a, b, cc = params()
    with pytest.raises(UncertainError, match=r"singular LFT"):
        feedback(uS(a, b, cc), a, sign=1)            # 1 - 0.5 c a = 0 inside the box
    # outside the box the loop is fine
    assert feedback(c, 0.2, sign=1).sample({"c": 2.0}).D[0, 0] == pytest.approx(2.0 / (1 - 0.4))


def test_evaluate_lft_at_a_singular_point_is_refused():
    """Closing the LFT of c / (2 - c) (well posed on its box) outside the box where 2 - c = 0
    must raise, not return a huge number."""
    c = ureal("c", 1.0, range=(0.5, 1.5))
    U = c / (2 - c)
    d = (2.0 - 1.0) / 0.5                            # normalised delta of c = 2
    with pytest.raises(UncertainError, match=r"singular"):
        U.evaluate_lft({"c": d})
    with pytest.raises(UncertainError, match=r"singular"):
        U.sample({"c": 2.0})


def test_batched_closing_equals_the_substituted_systems_row_by_row():
    """Closing the LFT for a stack of deltas at once (the robust-stability search's path) gives, at
    every row, the python-control construction with the values substituted (and ``sample``), and
    bit for bit the one-at-a-time closing: a row does not depend on its neighbours in the stack."""
    from replication.robust.uncertain import _close_delta, _close_delta_batch
    a, b, c = params()
    U = feedback(append(uS(a, b, c), uG(a, b, c)), block([[0.0, a], [c, 0.0]]))
    names = [n for n, _ in U.blocks]
    counts = [k for _, k in U.blocks]
    rng = np.random.default_rng(7)
    D = rng.uniform(-1, 1, (12, len(names)))
    ok, A, B, C, DD = _close_delta_batch(U.M, np.repeat(D, counts, axis=1), U.nw)
    assert ok.all() and A.shape[0] == B.shape[0] == C.shape[0] == DD.shape[0] == len(D)
    ok2, A2, B2, C2, D2 = _close_delta_batch(U.M, np.repeat(D, counts, axis=1), U.nw, states_only=True)
    assert np.array_equal(A2, A) and B2 is C2 is D2 is None
    for i, d in enumerate(D):
        v = {**NOMINALS, **{n: float(to_value(n, x)) for n, x in zip(names, d)}}
        ref = response(control.feedback(control.append(hand_S(v), control.ss(hand_G(v))),
                                        const([[0.0, v["a"]], [v["c"], 0.0]])))
        got = response(control.ss(A[i], B[i], C[i], DD[i]))
        assert relerr(got, ref) < 1e-9, (d, relerr(got, ref))
        assert relerr(response(U.sample({n: v[n] for n in names})), ref) < 1e-9
        one = _close_delta(U.M, np.repeat(d, counts), U.nw)
        assert all(np.array_equal(x, y) for x, y in zip(one, (A[i], B[i], C[i], DD[i])))


def _close_2d(M, delta, k):
    """F_u(M, diag(delta)) written out with 2-D products, one delta at a time (the closing the batched
    one replaced)."""
    Dl = np.diag(delta)
    Dzw, Dzu, Dyw, Dyu = M.d[:k, :k], M.d[:k, k:], M.d[k:, :k], M.d[k:, k:]
    Q = np.linalg.solve(np.eye(k) - Dzw @ Dl, np.hstack([M.c[:k], Dzu]))
    n = M.a.shape[0]
    Bw, Cy = M.b[:, :k], M.c[k:]
    return (M.a + Bw @ Dl @ Q[:, :n], M.b[:, k:] + Bw @ Dl @ Q[:, n:], Cy + Dyw @ Dl @ Q[:, :n],
            Dyu + Dyw @ Dl @ Q[:, n:])


def test_batched_closing_is_bit_for_bit_the_written_out_closing():
    """On random LFTs (0 to 5 states, 1 to 6 channels, zeros among the entries and the deltas) every
    row of the stacked closing equals, bit for bit, the 2-D products written out for that delta."""
    from replication.robust.uncertain import _SS, _close_delta_batch
    rng = np.random.default_rng(21)
    for _ in range(300):
        n, k, m, p = (int(x) for x in rng.integers([0, 1, 1, 1], [6, 7, 4, 4]))
        sparse = lambda *shape: rng.standard_normal(shape) * (rng.random(shape) < 0.7)
        M = _SS(sparse(n, n), sparse(n, k + m), sparse(k + p, n), 0.3 * sparse(k + p, k + m))
        V = rng.uniform(-1.5, 1.5, (5, k)) * (rng.random((5, k)) < 0.8)
        ok, A, B, C, D = _close_delta_batch(M, V, k)
        assert ok.all()
        for i, v in enumerate(V):
            ref = _close_2d(M, v, k)
            assert all(np.array_equal(x, y) for x, y in zip((A[i], B[i], C[i], D[i]), ref))


def test_batched_closing_edge_cases():
    """No Delta channels: every row is M itself; no rows: empty stacks; every row ill-posed: empty
    stacks and no error."""
    from replication.robust.uncertain import _SS, _close_delta_batch
    M = _SS(np.array([[-1.0]]), np.array([[1.0, 2.0]]), np.array([[1.0], [3.0]]), np.array([[0.5, 0.0], [0.0, 1.0]]))
    ok, A, B, C, D = _close_delta_batch(M, np.zeros((3, 0)), 0)
    assert ok.tolist() == [True] * 3 and all(np.array_equal(X[i], Y) for X, Y in zip((A, B, C, D), (M.a, M.b, M.c, M.d))
                                             for i in range(3))
    ok, A, B, C, D = _close_delta_batch(M, np.zeros((0, 1)), 1)
    assert ok.shape == (0,) and A.shape == (0, 1, 1) and D.shape == (0, 1, 1)
    ok, A, B, C, D = _close_delta_batch(M, np.full((2, 1), 2.0), 1)     # D_zw delta = 0.5 * 2 = 1: singular
    assert ok.tolist() == [False, False] and A.shape[0] == B.shape[0] == 0


def test_batched_closing_flags_exactly_the_ill_posed_rows():
    """c / (2 - c) with c in [0.5, 1.5]: its LFT is singular at c = 2 (delta = 2) only; the stack keeps
    the well-posed rows, and closing that row alone raises."""
    from replication.robust.uncertain import _close_delta, _close_delta_batch
    c = ureal("c", 1.0, range=(0.5, 1.5))
    U = as_uncertain(c / (2 - c))
    k = U.nw
    deltas = np.array([0.0, 2.0, -1.0, 1.0])
    V = np.repeat(deltas[:, None], k, axis=1)
    ok, A, B, C, D = _close_delta_batch(U.M, V, k)
    assert ok.tolist() == [True, False, True, True] and D.shape[0] == 3
    for d, got in zip(deltas[ok], D):
        value = 1.0 + 0.5 * d
        assert got[0, 0] == pytest.approx(value / (2 - value), rel=1e-12)
    with pytest.raises(UncertainError, match="singular"):
        _close_delta(U.M, V[1], k)


def test_improper_utf_and_bad_coefficients():
    a, b, c = params()
    with pytest.raises(UncertainError, match=r"utf: improper: numerator degree 2 > denominator degree 1"):
        utf([1.0, a, 1.0], [1.0, b])
    with pytest.raises(UncertainError, match=r"utf: expected scalar \(uncertain\) coefficients"):
        utf([np.ones((2, 2))], [1.0, 1.0])
    with pytest.raises(UncertainError, match=r"utf: expected scalar"):
        utf([1.0], [1.0, control.tf([1.0], [1.0, 1.0])])


def test_utf_accepts_arrays_and_leading_zero_numerators():
    a, b, c = params()
    G = utf(np.array([1.0, 2.0]), np.array([1.0, 3.0, 2.0]))
    assert relerr(response(G.nominal), response(control.tf([1.0, 2.0], [1.0, 3.0, 2.0]))) < 1e-12
    H = utf([0.0, a, 1.0], [1.0, c])                 # the leading zero makes it proper
    v = {"a": 1.7, "c": 0.9}
    assert relerr(response(H.sample(v)), response(control.tf([1.7, 1.0], [1.0, 0.9]))) < 1e-12
    d = {n: (v[n] - sum(RANGES[n]) / 2) / ((RANGES[n][1] - RANGES[n][0]) / 2) for n in v}
    assert relerr(response(H.evaluate_lft(d)), response(control.tf([1.7, 1.0], [1.0, 0.9]))) < 1e-12


@pytest.mark.parametrize("op, match", [
    (lambda X, S: X + np.ones((3, 3)), r"addition: shapes \(2, 2\) and \(3, 3\) differ"),
    (lambda X, S: X - np.ones((2, 3)), r"addition: shapes \(2, 2\) and \(2, 3\) differ"),
    (lambda X, S: S + X, r"addition: shapes \(1, 1\) and \(2, 2\) differ"),
    (lambda X, S: X * np.ones((3, 1)), r"series: 3 outputs of the first cannot drive 2 inputs"),
    (lambda X, S: series(np.ones((3, 2)), X), r"series: 3 outputs of the first cannot drive 2 inputs"),
    (lambda X, S: feedback(S, X), r"feedback: sys2 must be 1x1, got \(2, 2\)"),
    (lambda X, S: feedback(X, np.ones((3, 2))), r"feedback: sys2 must be 2x2, got \(3, 2\)"),
    (lambda X, S: hstack([X, np.ones((3, 1))]), r"hstack: expected equal output counts, got \[2, 3\]"),
    (lambda X, S: vstack([X, np.ones((1, 3))]), r"vstack: expected equal input counts, got \[2, 3\]"),
    (lambda X, S: X[:, :1] ** 2, r"power: expected a square object, got \(2, 1\)"),
    (lambda X, S: X ** 1.5, r"power: expected an integer exponent, got 1.5"),
    (lambda X, S: X[0], r"indexing: expected U\[rows, cols\]"),
    (lambda X, S: X + "text", r"expected a number, array, LTI system or uncertain object, got str"),
    (lambda X, S: S + control.tf([1.0], [1.0, 1.0], 0.1), r"expected a continuous-time system"),
])
def test_shape_and_type_errors(op, match):
    a, b, c = params()
    with pytest.raises(UncertainError, match=match):
        op(X_(a, b, c), uS(a, b, c))


def test_inverse_of_a_non_square_object():
    with pytest.raises(UncertainError, match=r"inverse: expected a square object, got \(2, 3\)"):
        inv(ureal("a", 1.0, percent=10) * np.ones((2, 3)))


def test_inverse_of_a_strictly_proper_system():
    with pytest.raises(UncertainError, match=r"inverse: the feedthrough is singular at the centre.*strictly proper"):
        inv(utf([1.0], [1.0, ureal("a", 1.0, percent=10)]))


def test_uss_checks_the_shapes_of_A_B_C_D():
    a, b, c = params()
    with pytest.raises(UncertainError, match=r"uss: A must be square, got \(2, 3\)"):
        uss(np.ones((2, 3)), np.ones((2, 1)), np.ones((1, 3)), 0.0)
    with pytest.raises(UncertainError, match=r"uss: A must be square, got \(1, 2\)"):
        uss(hstack([a, 1.0]), np.ones((1, 1)), np.ones((1, 2)), 0.0)
    with pytest.raises(UncertainError, match=r"uss: B must have 2 rows"):
        uss(X_(a, b, c), np.ones((3, 1)), np.ones((1, 2)), 0.0)
    with pytest.raises(UncertainError, match=r"uss: C must have 2 columns"):
        uss(X_(a, b, c), np.ones((2, 1)), np.ones((1, 3)), 0.0)
    with pytest.raises(UncertainError, match=r"uss: D must be 1x1"):
        uss(X_(a, b, c), np.ones((2, 1)), np.ones((1, 2)), np.zeros((2, 2)))
    with pytest.raises(UncertainError, match=r"uss: expected static"):
        uss(control.tf([1.0], [1.0, 1.0]), 1.0, 1.0, 0.0)
    with pytest.raises(UncertainError, match=r"uss: N is \(2, 2\), too small for 3 states"):
        uss(X_(a, b, c), 3)


def test_uss_without_D_is_strictly_proper():
    a, b, c = params()
    U = uss(X_(a, b, c) - 5, vstack([c, 0.0]), np.array([[1.0, 0.0]]))
    v = {"a": 1.5, "b": -1.0, "c": 0.8}
    ref = control.ss(hX(v) - 5 * np.eye(2), [[0.8], [0.0]], [[1.0, 0.0]], [[0.0]])
    assert relerr(response(U.sample(v)), response(ref)) < 1e-12


def test_repr_and_shape():
    a, b, c = params()
    U = append(uS(a, b, c), uG(a, b, c))
    assert isinstance(U, Uncertain)
    assert U.shape == (2, 2) and U.nstates == 5 and not U.is_static
    assert repr(U).startswith("<Uncertain system, 5 states 2x2; parameters: ")
    assert repr(a * b) == "<Uncertain matrix 1x1; parameters: " + ", ".join(
        f"{n} x{k}" for n, k in (a * b).blocks) + ">"


# ---------------------------------------------------------------------------------------------
# badly scaled systems

@pytest.mark.parametrize("e", [2, 6, 9])
def test_badly_scaled_mass_spring(e):
    """x'' = -(k / m) x - (c / m) x' + u / m with m = 1e-e, k = 1e+e: entries 1e(2e) beside 1. The
    LFT must keep both states (its reduction decides ranks relative to the largest entry)."""
    m = ureal("m", 10.0 ** -e, percent=10)
    k = ureal("k", 10.0 ** e, percent=10)
    U = uss(block([[0.0, 1.0], [-k / m, -0.01 / m]]), vstack([0.0, 1 / m]), np.array([[1.0, 0.0]]), 0.0)
    assert U.nstates == 2
    w = 10.0 ** e * np.array([0.1, 0.5, 2.0, 10.0])
    rng = np.random.default_rng(e)
    for _ in range(4):
        d = {"m": rng.uniform(-1, 1), "k": rng.uniform(-1, 1)}
        v = {"m": 10.0 ** -e * (1 + 0.1 * d["m"]), "k": 10.0 ** e * (1 + 0.1 * d["k"])}
        ref = response(control.tf([1.0], [v["m"], 0.01, v["k"]]), w)
        assert relerr(response(U.sample(v), w), ref) < 1e-9
        assert relerr(response(U.evaluate_lft(d), w), ref) < 1e-9


@pytest.mark.parametrize("e", [3, 6, 9])
def test_badly_scaled_parameters(e):
    """Parameters of size 1e+-e multiplied by 1e-+e: the Delta channels carry gains 1e+-e."""
    a = ureal("a", 10.0 ** e, percent=10)
    b = ureal("b", 10.0 ** -e, percent=10)
    c = ureal("c", 2.0, percent=10)
    systems = [
        (utf([1.0], [1.0, a * 10.0 ** -e, b * 10.0 ** e, 1.0]),
         lambda v: control.tf([1.0], [1.0, v["a"] * 10.0 ** -e, v["b"] * 10.0 ** e, 1.0])),
        (utf([c], [1.0, a * b, c, a * b]), lambda v: control.tf([v["c"]], [1.0, v["a"] * v["b"], v["c"],
                                                                            v["a"] * v["b"]])),
        (feedback(utf([a * 10.0 ** -e], [1.0, 1.0]), b * 10.0 ** e * c),
         lambda v: control.feedback(control.tf([v["a"] * 10.0 ** -e], [1.0, 1.0]), v["b"] * 10.0 ** e * v["c"])),
    ]
    w = np.logspace(-2, 2, 7)
    rng = np.random.default_rng(e)
    for U, hand in systems:
        assert set(U.repetitions) == set(U.parameters)          # no parameter lost by the reduction
        for _ in range(4):
            d = {n: rng.uniform(-1, 1) for n in U.parameters}
            v = {n: {"a": 10.0 ** e, "b": 10.0 ** -e, "c": 2.0}[n] * (1 + 0.1 * d[n]) for n in d}
            ref = response(hand(v), w)
            assert relerr(response(U.sample(v), w), ref) < 1e-9
            assert relerr(response(U.evaluate_lft(d), w), ref) < 1e-9


def test_series_of_large_gains_is_not_an_algebraic_loop():
    """A series connection has no loop, whatever its gains (1e8 * 1e8)."""
    g = ureal("g", 1e8, percent=10)
    U = (g * np.ones((2, 1))) * (g * 1.0)
    assert U.sample({"g": 1.05e8}) == pytest.approx(np.full((2, 1), 1.05e8 ** 2), rel=1e-14)
    assert U.evaluate_lft({"g": 0.5}) == pytest.approx(np.full((2, 1), 1.05e8 ** 2), rel=1e-12)
    m = ureal("m", 1e-8, percent=10)
    k = ureal("k", 1e8, percent=10)
    assert (k / m).sample({"m": 1e-8, "k": 1e8})[0, 0] == pytest.approx(1e16, rel=1e-14)


def test_inverse_of_a_mimo_system_is_the_inverse_response():
    """inv of a 2 x 2 uncertain system with an invertible feedthrough: its frequency response is
    the matrix inverse of the hand-built system's response at every frequency."""
    a, b, c = params()
    P = append(uS(a, b, c), uG(a, b, c)) + block([[2.0, a], [0.5, c + 1.0]])
    Pi = inv(P)
    rng = np.random.default_rng(21)
    for _ in range(4):
        d = {n: rng.uniform(-1, 1) for n in "abc"}
        v = {n: float(to_value(n, d[n])) for n in "abc"}
        hand = control.append(hand_S(v), control.ss(hand_G(v))) + const([[2.0, v["a"]], [0.5, v["c"] + 1.0]])
        ref = np.moveaxis(np.linalg.inv(np.moveaxis(response(hand), -1, 0)), 0, -1)
        assert relerr(response(Pi.evaluate_lft(d)), ref) < 1e-9
        assert relerr(response(Pi.sample(v)), ref) < 1e-9


def test_singular_lft_message_names_a_singular_point():
    """The values in a 'singular LFT' message are a certificate: the expression's denominator
    vanishes there (closed forms: a / (1 + a b) at a b = -1; S fed back by a with D = c / 2 at
    c a = 2; 1 / (a^2 - b^2 c) at a^2 = b^2 c)."""
    import re
    a, b, c = params()
    cases = [
        (lambda: feedback(a, b), lambda v: 1 + v["a"] * v["b"]),
        (lambda: feedback(uS(a, b, c), a, sign=1), lambda v: 1 - 0.5 * v["c"] * v["a"]),
        (lambda: 1 / (a * a - b * b * c), lambda v: v["a"] ** 2 - v["b"] ** 2 * v["c"]),
    ]
    for build, den in cases:
        with pytest.raises(UncertainError, match=r"singular LFT") as info:
            build()
        vals = {k: float(x) for k, x in re.findall(r"\b([abc]) = ([-+0-9.e]+)", str(info.value))}
        v = {**NOMINALS, **vals}
        for n, x in vals.items():
            assert RANGES[n][0] - 1e-6 <= x <= RANGES[n][1] + 1e-6          # inside the box
        # (the message prints 6 significant digits)
        assert abs(den(v)) <= 1e-4 * max(1.0, abs(den(NOMINALS))), (str(info.value), den(v))


def test_random_system_expressions():
    """Random trees of +, -, *, feedback (both signs) and inverses over S, G, the parameters and
    numbers, against the same tree built with python-control from the numbers. A tree the module
    refuses must be refused as a singular LFT (a loop or division that vanishes in the box)."""
    rng = np.random.default_rng(5)
    a, b, c = params()
    env = {"a": a, "b": b, "c": c}

    def leaf():
        ch = rng.integers(4)
        if ch == 0:
            return uS(a, b, c), hand_S
        if ch == 1:
            return uG(a, b, c), lambda v: control.ss(hand_G(v))
        if ch == 2:
            n = "abc"[rng.integers(3)]
            return env[n], lambda v, n=n: const(v[n])
        x = float(rng.uniform(0.5, 2.0))
        return x, lambda v, x=x: const(x)

    def build(depth):
        if depth == 0 or rng.random() < 0.25:
            return leaf()
        op = rng.choice(["+", "-", "*", "fb", "fb+", "inv"])
        (L, hl), (R, hr) = build(depth - 1), build(depth - 1)
        if op == "+":
            return as_uncertain(L) + R, lambda v: hl(v) + hr(v)
        if op == "-":
            return as_uncertain(L) - R, lambda v: hl(v) - hr(v)
        if op == "*":
            return as_uncertain(L) * R, lambda v: hl(v) * hr(v)
        if op == "fb":
            return feedback(L, R), lambda v: control.feedback(hl(v), hr(v))
        if op == "fb+":
            return feedback(L, 0.1 * as_uncertain(R), sign=1), lambda v: control.feedback(hl(v), 0.1 * hr(v), sign=1)
        return inv(3.0 + as_uncertain(L) * L), lambda v: control.ss(1 / control.tf(3.0 + hl(v) * hl(v)))

    done = 0
    for _ in range(60):
        try:
            U, hand = build(3)
        except UncertainError as err:
            assert "singular LFT" in str(err)
            continue
        U = as_uncertain(U)
        for _ in range(2):
            d = {n: float(rng.uniform(-1, 1)) for n in "abc"}
            v = {n: float(to_value(n, d[n])) for n in "abc"}
            ref = response(hand({**NOMINALS, **v}))
            assert relerr(response(U.evaluate_lft({n: d[n] for n in U.parameters})), ref) < 1e-8
            assert relerr(response(U.sample({n: v[n] for n in U.parameters})), ref) < 1e-8
        done += 1
    assert done >= 45
