"""musyn: reduces to hinfsyn for one full block; on a multi-block problem the peak
never rises, .peak_mu equals an independent mu sweep, and K stabilises."""

import control
import numpy as np
import pytest
import slycot

from replication.robust import freqresp, lft_lower, musyn, mussv

from ..independent_norm import NORM_RTOL, hinf_bracket
from .conftest import case, rp_plant, ss_from

W = np.logspace(-3, 3, 160)


def test_single_full_block_is_hinf_synthesis():
    """One full block: mu = sigma-bar, so musyn is one hinfsyn K-step at its 1 % back-off. On the SLICOT
    SB10FD example, whose optimum SB10AD (another SLICOT routine than the SB10FD bisection the K-step
    runs) finds, and against the closed loop's norm computed without SLICOT (not against hinfsyn run
    again, whose gamma the K-step's is by construction)."""
    d = case("hinf_slicot_sb10fd_example")
    P = ss_from(d["inputs"])
    r = musyn(P, 2, 2, [[3, 3]], W, verbose=False)
    assert len(r.history) == 1
    gamma = r.history["gamma"].iloc[0]
    # ||F_L(P, K)||_inf in [lo, hi]: python-control's lft, numpy's sweep (lo) and a Hamiltonian
    # certificate (hi, tests/independent_norm.py), narrow enough to tell 1e-6
    lo, hi = hinf_bracket(control.ss(P).lft(control.ss(r.K), nu=2, ny=2))
    assert hi <= lo * (1 + 1e-6)
    # peak_mu (mu_peak) and the K-step's gamma (AB13DD) are that norm, to the 1e-6 the package states
    # its norms with (NORM_RTOL; the package's closed loop is its own lft_lower, equal to
    # python-control's only to rounding)
    for value in (r.peak_mu, gamma):
        assert lo * (1 - NORM_RTOL) <= value <= hi * (1 + NORM_RTOL)
    # no controller does better than the optimum; the K-step designs within (1 + 0.01) 1.002 of it
    # (musyn's gamma_backoff on hinfsyn's 0.2 % guarantee); SB10AD's gamma to its gtol 1e-6
    gamma_ad = slycot.sb10ad(P.nstates, P.ninputs, P.noutputs, 2, 2, 100.0, P.A, P.B, P.C, P.D,
                             job=1, gtol=1e-6)[0]
    assert round(gamma_ad, 2) == 10.18                 # the case notes' derived gamma_opt ~= 10.18
    assert gamma_ad * (1 - 1e-5) <= lo and hi <= gamma_ad * 1.01 * 1.002 * (1 + 1e-5)


def test_multi_block_dk_iteration(capsys):
    P = rp_plant()
    r = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=5)
    out = capsys.readouterr().out
    assert out.count("\n") == len(r.history) + 1                     # header + one line each
    h = r.history
    assert list(h.columns)[:6] == ["iteration", "gamma", "peak_mu", "peak_omega", "d_order", "k_order"]
    assert r.peak_mu <= h["peak_mu"].iloc[0] * (1 + 1e-12)
    # the kept iterate is the best one but for musyn's documented tie rule: a later iterate replaces
    # it only when below (1 - tol_perf) times its peak (not "the minimum": which of two iterates within
    # 1 % of each other is lower is decided by rounding, and differs between BLAS kernels)
    assert r.peak_mu == h.loc[h["iteration"] == r.best_iteration, "peak_mu"].item()
    assert h["peak_mu"].min() >= r.peak_mu * (1 - r.tol_perf)
    assert r.peak_mu < 0.7 * h["peak_mu"].iloc[0]                   # D-scaling pays on this problem
    CL = lft_lower(P, r.K, 1, 1)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    # the peak is a refined supremum: at least the sweep's maximum, and the bound at the reported
    # frequency by another upper-bound method
    sweep = mussv(freqresp(CL, W), [[1, 1], [1, 2]], method="dg", lower=False).upper.max()
    assert r.peak_mu >= sweep * (1 - 1e-3)
    at = mussv(freqresp(CL, [r.peak_omega])[..., 0], [[1, 1], [1, 2]], method="dg", lower=False).upper
    assert r.peak_mu == pytest.approx(at, rel=1e-3)


def test_bad_structure():
    P = rp_plant()
    with pytest.raises(ValueError, match="blk"):
        musyn(P, 1, 1, [[1, 1], [1, 1]], W, verbose=False)
    with pytest.raises(ValueError, match="repeated"):
        musyn(P, 1, 1, [[2, 0], [1, 1]], W, verbose=False)
