"""Invariants of the controller chain, each computed two independent ways."""

import control
import numpy as np

from replication.analysis.controllers import eq40, eq44, g_star, order_analysis, siso_entry
from replication.analysis.loops import closed_loop_maps, closed_loop_poles, loop_plant, physical_from_parameters
from replication.model.modal import modal_model
from replication.model.plant import PlantParameters, physical_plant, plant_tf
from replication.claims.registry import entry
from replication.robust import freqresp, mussv
from replication.analysis.rootlocus import root_locus
from replication.analysis.frequency import closed_loop_frequency_data, n_matrix, weight_limit
from replication.model.weights import multiplicative_weight, performance_weight_coefficients

from .conftest import PAPER

PRINTED = PlantParameters([1.15, 2.68], [0.83, -0.45], [10.2, 104.1])
K40 = eq40(entry("eq40.K").parameters)
K44 = eq44(entry("eq44.K_hat").parameters)
W = np.logspace(-2, 3, 300)


def test_controllers_as_printed():
    s = np.array([0.3j, 2.0, 50j])
    den = (s + 0.005) * (s + 0.14)
    np.testing.assert_allclose(K40(s)[1, 0], (s + 0.51) / den)
    np.testing.assert_allclose(K44(s)[0, 1], (s + 0.25) * (s ** 2 + 1200) / (den * (s + 10)))


def test_mcmillan_degree_two_ways():
    for K in (K40, K44):
        by_residues = order_analysis(K).mcmillan_degree
        minimal = control.minreal(control.ss(K), verbose=False).nstates
        assert by_residues == minimal
    assert order_analysis(K40).common_denominator_degree == 2
    assert order_analysis(K44).common_denominator_degree == 3


def test_g_star_is_eqs_42_43():
    G = plant_tf(PRINTED)
    gs = g_star(PRINTED)
    s = 1j * np.array([1.0, 30.0])
    np.testing.assert_allclose(gs[(1, 1)](s), G(s)[0, 0] + G(s)[0, 1])
    np.testing.assert_allclose(gs[(2, 1)](s), gs[(1, 1)](s))
    np.testing.assert_allclose(gs[(2, 2)](s), G(s)[1, 0] + G(s)[1, 1])


def test_unit_gain_root_locus_equals_state_space_closed_loop():
    for K in (K40, K44):
        for ij in ((1, 1), (2, 2)):
            L = siso_entry(K, *ij) * g_star(PRINTED)[ij]
            rl = root_locus(np.squeeze(L.num[0][0]), np.squeeze(L.den[0][0]))
            ss_poles = closed_loop_poles(g_star(PRINTED)[ij], siso_entry(K, *ij))
            for p in rl.unit_gain_poles:
                assert np.min(np.abs(ss_poles - p)) < 1e-6 * max(1, abs(p))


def _loop_by_interconnect(G, K):
    """The loop u = K (r - y), y = G (u + di), built by python-control's interconnect from named blocks.

    Signals: r (reference), di (disturbance at the plant input), e = r - y, u = K e,
    y = G (u + di). Returns the closed loop from [r, di] to [e, y, u].
    """
    G, K = control.ss(G), control.ss(K)
    n = G.noutputs
    names = lambda base, k: [f"{base}[{i}]" for i in range(k)]
    Gn = control.ss(G.A, G.B, G.C, G.D, inputs=names("ug", n), outputs=names("y", n), name="G")
    Kn = control.ss(K.A, K.B, K.C, K.D, inputs=names("e", n), outputs=names("u", n), name="K")
    err = control.summing_junction(inputs=["r", "-y"], output="e", dimension=n, name="err")
    inp = control.summing_junction(inputs=["u", "di"], output="ug", dimension=n, name="inp")
    return control.interconnect([Gn, Kn, err, inp], inputs=names("r", n) + names("di", n),
                                outputs=names("e", n) + names("y", n) + names("u", n))


def test_sensitivities_match_an_independent_interconnection():
    """S, T, K S, S G, T_1 (Eqs. 24-29) as computed by the package, against the same maps read off
    a python-control interconnect of G and K: S = r -> e, T = r -> y, K S = r -> u, S G = di -> y,
    T_1 = -(di -> u)."""
    Wm = multiplicative_weight(0.25, 1000, 50, 2)
    Wp = performance_weight_coefficients(1 / 1.1, 1.82, 2e-4)
    w = np.array([0.01, 0.3, 1.0, 7.5, 10.2, 42.0, 104.1, 900.0])
    G = loop_plant("literal", PlantParameters(PRINTED.beta, PRINTED.eta, PRINTED.omega, zeta=0.01))
    for K in (K44, K40):
        loop = _loop_by_interconnect(G, K)
        assert loop.ninputs == 4 and loop.noutputs == 6
        ref = np.stack([loop(1j * wk) for wk in w])                               # (F, 6, 4)
        S, T, KS = ref[:, 0:2, 0:2], ref[:, 2:4, 0:2], ref[:, 4:6, 0:2]
        SG, T1 = ref[:, 2:4, 2:4], -ref[:, 4:6, 2:4]
        d = closed_loop_frequency_data(G, K, Wm, Wp, 1.0, w)
        for name, want in (("S", S), ("T", T), ("KS", KS), ("SG", SG), ("T1", T1)):
            np.testing.assert_allclose(d[name], want, rtol=1e-7, atol=1e-10, err_msg=name)
        maps = closed_loop_maps(G, K)
        for name, want in (("S", S), ("T", T), ("KS", KS), ("SG", SG), ("T1", T1)):
            got = np.stack([control.ss(maps[name])(1j * wk) for wk in w])
            np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-10, err_msg=name)
        # side check: S + T = I on the independent construction
        np.testing.assert_allclose(S + T, np.broadcast_to(np.eye(2), S.shape), atol=1e-9)
        # the closed loop's poles: the package's closed_loop_poles against the interconnect's
        want = np.sort_complex(np.linalg.eigvals(loop.A))
        got = np.sort_complex(closed_loop_poles(G, K))
        assert len(got) == len(want)
        for p in want:
            assert np.min(np.abs(got - p)) < 1e-6 * max(1, abs(p))


def test_single_full_block_mu_is_sigma_max():
    """NP of Eq. 24: with one full complex block mu equals sigma-bar of N_22 = W_p S."""
    Wm = multiplicative_weight(0.25, 1000, 50, 2)
    Wp = performance_weight_coefficients(1 / 1.1, 1.82, 2e-4)
    G = loop_plant("literal", PlantParameters(PRINTED.beta, PRINTED.eta, PRINTED.omega, zeta=0.01))
    d = closed_loop_frequency_data(G, K44, Wm, Wp, 1.0, W)
    N = n_matrix(d, "eq28")
    np.testing.assert_allclose(mussv(N[2:, 2:], [[2, 2]], lower=False).upper,
                               np.linalg.svd(np.moveaxis(N[2:, 2:], -1, 0), compute_uv=False)[:, 0], rtol=1e-10)


def test_weight_limit_bounds_any_controller():
    """max(|W_p S|, |W_m T|) >= |W_p||W_m| / (|W_p| + |W_m|) for SISO loops with random controllers."""
    Wm = multiplicative_weight(0.25, 1000, 50, 2)
    Wp = performance_weight_coefficients(1 / 1.1, 1.82, 2e-4)
    G = control.tf([1.0], [1.0, 0.4, 4.0])
    rng = np.random.default_rng(0)
    lim = weight_limit(Wm, Wp, W)
    for _ in range(5):
        K = control.tf(rng.uniform(0.1, 5, 2), [1.0, rng.uniform(0.1, 5)])
        L = freqresp(G * K, W)[0, 0]
        S, T = 1 / (1 + L), L / (1 + L)
        worst = np.maximum(np.abs(freqresp(Wp, W)[0, 0] * S), np.abs(freqresp(Wm, W)[0, 0] * T))
        assert np.all(worst >= lim * (1 - 1e-12))


def test_physical_plant_from_parameters_matches_modal_derivation():
    """Eqs. 16-17 inverted (alpha = J/beta, gamma = eta/J) rebuild the Eqs. 9/13 plant."""
    m = modal_model(**PAPER)
    params = PlantParameters.from_modal(m)
    a = physical_from_parameters(params, m.J_tot, m.phi_tip)
    b = physical_plant(m)
    s = np.array([0.5, 7.0, 90.0])
    np.testing.assert_allclose(freqresp(a, s)[:, 0], freqresp(b, s)[[0, 3], 0], rtol=1e-9)


def test_reduced_controller_error_within_balanced_truncation_bound():
    """||K - K_r||_inf <= 2 (sum of truncated HSVs) for Eq. 44 reduced to every lower order."""
    from replication.robust import hinfnorm, reduce
    K = control.minreal(control.ss(K44), verbose=False)
    for order in range(1, K.nstates):
        r = reduce(K, order)
        assert hinfnorm(K - r.sys)[0] <= r.error_bound * (1 + 1e-6) + 1e-12, order


def test_state_space_table_round_trip(tmp_path):
    """state_space_table -> write_table -> read_table -> state_space_from_table (the stages' own path
    through a CSV) returns A, B, C, D bit for bit and the same frequency response, for the Eq. 44
    controller, a non-square system and a static gain."""
    from replication.tables import read_table, state_space_from_table, state_space_table, write_table
    rng = np.random.default_rng(11)
    cases = {"eq44": control.ss(K44),
             "3x2": control.ss(rng.standard_normal((4, 4)) - 3 * np.eye(4), rng.standard_normal((4, 2)),
                               rng.standard_normal((3, 4)), rng.standard_normal((3, 2))),
             "static": control.ss([], [], [], [[1.0 / 3.0, -2.0]])}
    s = 1j * np.array([0.0, 0.5, 10.2, 104.1, 1e4])
    for name, K in cases.items():
        path = tmp_path / f"{name}.csv"
        write_table(state_space_table(K), path)
        back = state_space_from_table(read_table(path))
        for m in "ABCD":
            want = np.atleast_2d(np.asarray(getattr(K, m), dtype=float))
            got = np.atleast_2d(np.asarray(getattr(back, m), dtype=float))
            assert got.shape == want.shape, (name, m)
            np.testing.assert_array_equal(got, want, err_msg=f"{name}.{m}")
        np.testing.assert_array_equal(np.stack([back(x) for x in s]), np.stack([K(x) for x in s]))
