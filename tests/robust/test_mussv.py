"""mussv against closed forms, invariants and published cases."""

import numpy as np
import pytest
import slycot
from hypothesis import given, settings
from hypothesis import strategies as st

from replication.robust import mussv

from .conftest import case


def rand(rng, n, m=None):
    m = m or n
    return rng.standard_normal((n, m)) + 1j * rng.standard_normal((n, m))


def test_full_block_is_sigma_max():
    rng = np.random.default_rng(1)
    M = rand(rng, 4, 3)                                  # Delta is 3 x 4
    r = mussv(M, [[3, 4]])
    s = np.linalg.svd(M, compute_uv=False)[0]
    assert r.upper == pytest.approx(s, rel=1e-12) and r.lower == pytest.approx(s, rel=1e-9)


def test_scalars():
    assert mussv(np.array([[3 - 4j]]), [[1, 0]]).upper == pytest.approx(5.0)
    assert mussv(np.array([[3 - 4j]]), [[1, 0]]).lower == pytest.approx(5.0)
    r = mussv(np.array([[-2.5]]), [[-1, 0]])
    assert r.upper == pytest.approx(2.5) and r.lower == pytest.approx(2.5)
    r = mussv(np.array([[1 + 1j]]), [[-1, 0]])               # no real delta makes 1 - m delta = 0
    assert r.upper == pytest.approx(0.0, abs=1e-9) and r.lower == 0.0


def test_sp_example_8_5():
    """Skogestad and Postlethwaite, Example 8.5: sqrt(10) full, 3 diagonal."""
    d = case("mu_sp_ex8_5")
    M = np.array(d["inputs"]["M"]["re"]) + 1j * np.array(d["inputs"]["M"]["im"])
    np.testing.assert_array_equal(M, [[2, 2], [-1, -1]])
    full, diag = mussv(M, [[2, 2]]), mussv(M, [[1, 1], [1, 1]])
    assert full.upper == pytest.approx(np.sqrt(10), rel=1e-12)
    assert diag.upper == pytest.approx(3.0, rel=1e-10) and diag.lower == pytest.approx(3.0, rel=1e-8)
    # the book's printed 4 digits
    assert full.upper == pytest.approx(d["expected"]["full_block"]["mu"], rel=d["tolerance"]["rtol"])
    assert diag.upper == pytest.approx(d["expected"]["diagonal"]["mu"], rel=d["tolerance"]["rtol"])


def test_slicot_ab13md_example():
    d = case("mu_slicot_ab13md_example")
    Z = np.array(d["inputs"]["Z"]["re"]) + 1j * np.array(d["inputs"]["Z"]["im"])
    blk = [[-1, 0], [-1, 0], [2, 2], [1, 1], [1, 1]]          # nblock 1 1 2 1 1, itype 1 1 2 2 2
    expected = d["expected"]["bound"]
    for method, rtol in (("ab13md", d["tolerance"]["bound_rtol_same_algorithm"]),
                         ("dg", d["tolerance"]["bound_rtol_independent_impl"])):
        r = mussv(Z, blk, method=method)
        assert r.upper == pytest.approx(expected, rel=rtol), method
        # the certificate: Z^H D Z + j(G Z - Z^H G) - bound^2 D <= 0 with D = X^H X
        D = np.conj(r.D.T) @ r.D
        L = np.conj(Z.T) @ D @ Z + 1j * (r.G @ Z - np.conj(Z.T) @ r.G) - r.upper ** 2 * D
        L = 0.5 * (L + np.conj(L.T))
        assert np.linalg.eigvalsh(L)[-1] <= d["tolerance"]["certificate_max_eig_atol"] * np.abs(L).max() * 10
    # the lower bound's perturbation is a real certificate too
    assert 0 < r.lower <= r.upper
    assert abs(np.linalg.det(np.eye(6) - Z @ r.Delta)) < 1e-9 * np.linalg.norm(Z) ** 6
    assert np.linalg.norm(r.Delta, 2) == pytest.approx(1 / r.lower, rel=1e-9)


def test_repeated_complex_scalar_between_rho_and_sigma():
    rng = np.random.default_rng(3)
    for _ in range(5):
        M = rand(rng, 3)
        r = mussv(M, [[3, 0]])
        rho, sig = np.max(np.abs(np.linalg.eigvals(M))), np.linalg.svd(M, compute_uv=False)[0]
        assert rho * (1 - 1e-9) <= r.lower <= r.upper <= sig * (1 + 1e-9)
        assert r.lower == pytest.approx(rho, rel=1e-6)       # mu = rho for delta I
    Q, _ = np.linalg.qr(rand(rng, 3))
    N = Q @ np.diag([2.0, 1 + 1j, -0.5]) @ np.conj(Q.T)      # normal: rho = sigma-bar
    r = mussv(N, [[3, 0]])
    assert r.upper == pytest.approx(2.0, rel=1e-6) and r.lower == pytest.approx(2.0, rel=1e-6)


def test_rank_one_closed_form():
    """M = a b^H with complex scalar blocks: mu = sum |a_i| |b_i| (Doyle 1982)."""
    rng = np.random.default_rng(4)
    a, b = rand(rng, 4, 1), rand(rng, 4, 1)
    M = a @ np.conj(b.T)
    exact = float(np.sum(np.abs(a) * np.abs(b)))
    r = mussv(M, [[1, 1]] * 4)
    assert r.lower == pytest.approx(exact, rel=1e-6)
    assert r.upper == pytest.approx(exact, rel=1e-4)


def test_upper_bound_invariant_under_commuting_scalings():
    rng = np.random.default_rng(5)
    M = rand(rng, 5)
    blk = [[2, 2], [3, 3]]
    D = np.diag([3.0, 3.0, 0.2, 0.2, 0.2])
    r1, r2 = mussv(M, blk), mussv(D @ M @ np.linalg.inv(D), blk)
    assert r1.upper == pytest.approx(r2.upper, rel=1e-9)


def test_sweep_shapes_and_agreement_with_ab13md():
    rng = np.random.default_rng(6)
    Ms = rng.standard_normal((6, 6, 50)) + 1j * rng.standard_normal((6, 6, 50))
    r = mussv(Ms, [[3, 3], [3, 3]])
    assert r.upper.shape == (50,) and r.D.shape == (6, 6, 50) and r.Delta.shape == (6, 6, 50)
    ab = [slycot.ab13md(Ms[:, :, k], np.array([3, 3]), np.array([2, 2]))[0] for k in range(50)]
    np.testing.assert_allclose(r.upper, ab, rtol=1e-8)
    assert r.method == "dscale"


def test_non_square_blocks_are_padded():
    rng = np.random.default_rng(7)
    M = rand(rng, 3, 5)                                        # Delta: [2 x 1] and [3 x 2]
    r = mussv(M, [[2, 1], [3, 2]])
    assert r.lower <= r.upper <= np.linalg.svd(M, compute_uv=False)[0] * (1 + 1e-12)
    assert r.Delta.shape == (5, 3)
    assert abs(np.linalg.det(np.eye(3) - M @ r.Delta)) < 1e-8


def test_bad_structures():
    with pytest.raises(ValueError, match="expected shape"):
        mussv(np.eye(3), [[2, 2]])
    with pytest.raises(ValueError, match="blk row 0"):
        mussv(np.eye(2), [[0, 2]])
    with pytest.raises(ValueError, match="method"):
        mussv(np.eye(2), [[2, 2]], method="lmi")


blocks = st.lists(st.sampled_from([[1, 1], [2, 2], [1, 0], [2, 0], [-1, 0], [-2, 0]]), min_size=1, max_size=3)


@settings(max_examples=25, deadline=None)
@given(blk=blocks, seed=st.integers(0, 10 ** 6))
def test_lower_le_upper_le_sigma_on_random_mixed_structures(blk, seed):
    n = sum(abs(r) if c == 0 else c for r, c in blk)
    rng = np.random.default_rng(seed)
    M = rand(rng, n)
    r = mussv(M, blk)
    sig = np.linalg.svd(M, compute_uv=False)[0]
    assert 0 <= r.lower <= r.upper <= sig * (1 + 1e-8)
    if r.lower > 0:
        assert abs(np.linalg.det(np.eye(n) - M @ r.Delta)) <= 1e-7 * max(1, sig) ** n
