"""The vectorised D-scaling for complex structures of many blocks (mussv method "dscale" beyond two
blocks), AB13MD on non-square full blocks, the D-scale band of fit_magnitude and musyn's K0."""

import numpy as np
import pytest

from replication.robust import freqresp, lft_lower, musyn, mussv
from replication.robust.fitmag import fit_magnitude
from replication.robust.structure import BlockStructure

from .conftest import rp_plant

BLK = [[2, 2], [1, 1], [3, 3], [1, 1], [2, 1], [4, 2]]


def _random(seed, F=60, blk=BLK):
    rng = np.random.default_rng(seed)
    rows, cols = sum(c for _, c in blk), sum(r for r, _ in blk)
    M = rng.standard_normal((rows, cols, F)) + 1j * rng.standard_normal((rows, cols, F))
    # badly scaled rows and columns: the D-scales must do real work
    return M * np.exp(2 * rng.standard_normal((rows, 1, 1))) * np.exp(2 * rng.standard_normal((1, cols, 1)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_many_block_dscale_is_a_certified_bound_close_to_ab13md(seed):
    M = _random(seed)
    d = mussv(M, BLK, method="dscale")
    a = mussv(M, BLK, method="ab13md", lower=False)
    # certificate: sigma-bar(X M X^-1) with the returned X, recomputed here on the padded matrix
    Ms = BlockStructure.from_blk(BLK).pad(np.moveaxis(M, -1, 0))
    X = np.moveaxis(d.D, -1, 0)
    s = np.linalg.svd(X @ Ms @ np.linalg.inv(X), compute_uv=False)[:, 0]
    assert np.allclose(s, d.upper, rtol=1e-10)
    # a valid upper bound is never below a lower bound, and it is as tight as AB13MD's to 1 %
    assert np.all(d.upper >= d.lower * (1 - 1e-9))
    assert np.all(d.upper <= 1.01 * a.upper) and np.all(d.upper >= 0.99 * a.upper)


def test_many_block_dscale_is_exact_where_mu_is_known():
    # block-diagonal M: mu is the largest sigma-bar of the diagonal blocks (D-scales decouple them)
    rng = np.random.default_rng(5)
    blocks = [rng.standard_normal((k, k)) + 1j * rng.standard_normal((k, k)) for k in (2, 1, 3)]
    n = 6
    M = np.zeros((n, n), complex)
    o = 0
    for b in blocks:
        M[o:o + len(b), o:o + len(b)] = b
        o += len(b)
    M[0, 5] = 1e3                       # one huge off-diagonal entry: removed by the scalings
    r = mussv(M, [[2, 2], [1, 1], [3, 3]], method="dscale")
    assert r.upper == pytest.approx(max(np.linalg.svd(b, compute_uv=False)[0] for b in blocks), rel=1e-5)


def test_ab13md_takes_non_square_full_blocks_with_the_dg_bound():
    M = _random(3, F=6, blk=[[2, 1], [1, 1], [4, 2]])
    a = mussv(M, [[2, 1], [1, 1], [4, 2]], method="ab13md", lower=False)
    g = mussv(M, [[2, 1], [1, 1], [4, 2]], method="dg", lower=False)
    assert np.allclose(a.upper, g.upper, rtol=2e-3)


def test_fit_band_keeps_poles_and_zeros_inside():
    w = np.logspace(-2, 3, 120)
    target = 1e3 / (1 + (w / 1e-4) ** 2) ** 0.5 + 1.0          # wants a pole at 1e-4 rad/s
    free = fit_magnitude(w, target, 2)
    banded = fit_magnitude(w, target, 2, band=(1e-2, 1e3))
    assert np.min(free.poles) < 1e-2                              # below the grid without the band
    assert np.all(banded.poles >= 1e-2 * (1 - 1e-9)) and np.all(banded.zeros >= 1e-2 * (1 - 1e-9))


def test_musyn_warm_start_from_a_controller():
    P = rp_plant()
    W = np.logspace(-3, 3, 120)
    cold = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=4, verbose=False)
    warm = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=3, verbose=False, K0=cold.K)
    h = warm.history
    assert h["iteration"].iloc[0] == 0 and np.isnan(h["gamma"].iloc[0])
    # iteration 0 is K0's own peak, evaluated independently by a sweep here (the peak is >= the sweep)
    sweep = mussv(freqresp(lft_lower(P, cold.K, 1, 1), W), [[1, 1], [1, 2]], lower=False).upper
    assert h["peak_mu"].iloc[0] >= np.max(sweep) * (1 - 1e-9)
    assert h["peak_mu"].iloc[0] == pytest.approx(cold.peak_mu, rel=1e-6)
    assert warm.peak_mu <= h["peak_mu"].iloc[0] * (1 + 1e-12)
