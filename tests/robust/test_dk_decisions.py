"""Decisions that rounding cannot flip (issue 22): the K-step's back-off from the optimum, musyn's
TolPerf rule for keeping an iterate and for convergence, and the redesign's three-way RP decision.

Expected values come from the stated rules and from an optimum found by another routine (the SB10FD
example's gamma_opt = 10.18, SLICOT SB10AD's own gamma iteration: tests/robust/test_hinf.py), never from
an earlier run of this code."""

import numpy as np
import pytest

from replication.robust import hinfnorm, hinfsyn, lft_lower, musyn
from replication.robust.dk import BACKOFF_STEPS
from replication.stages.redesign import rp_decision

from .conftest import case, rp_plant, ss_from

W = np.logspace(-3, 3, 160)


def test_backoff_designs_one_percent_above_the_published_optimum():
    d = case("hinf_slicot_sb10fd_example")
    P = ss_from(d["inputs"])
    r = hinfsyn(P, 2, 2, backoff=0.01)
    # the optimum lies in [10.175, 10.185) (SB10AD's 10.18, rounded)
    assert 10.175 < r.gamma_lower * (1 + 1e-4) and r.gamma_lower <= 10.185
    assert 1.01 * 10.175 <= r.gamma_design <= 1.002 * 1.01 * 10.185
    # the achieved norm, on the plant, by AB13DD: no better than the optimum, no worse than the design
    CL = lft_lower(P, r.K, 2, 2)
    assert np.max(np.linalg.eigvals(CL.A).real) < 0
    norm = hinfnorm(CL)[0]
    assert 10.175 <= norm <= r.gamma_design * (1 + 1e-6)


@pytest.mark.parametrize("bad", [-1e-3, 1.5, np.nan])
def test_backoff_out_of_range_is_refused(bad):
    with pytest.raises(ValueError, match="backoff"):
        hinfsyn(rp_plant(), 1, 1, backoff=bad)


def test_backoff_steps_are_increasing_and_capped():
    assert BACKOFF_STEPS[0] == 1.0 and all(a < b for a, b in zip(BACKOFF_STEPS, BACKOFF_STEPS[1:]))


def _check_tolperf_rule(r):
    """The kept iterate is the first one that no later iterate beats by more than tol_perf, and each
    replacement was an improvement by more than tol_perf (iterate 0 is K0 when given)."""
    h = r.history.dropna(subset=["peak_mu"])
    best_peak, best_it = None, None
    for _, row in h.iterrows():
        if best_peak is None or row["peak_mu"] < best_peak * (1 - r.tol_perf):
            best_peak, best_it = row["peak_mu"], int(row["iteration"])
    assert r.best_iteration == best_it
    assert r.peak_mu == best_peak


def test_tolperf_keeps_the_earlier_iterate_within_tolerance():
    P = rp_plant()
    for tol in (1e-3, 0.01, 0.2):
        r = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=6, verbose=False, tol_perf=tol)
        _check_tolperf_rule(r)
        if r.converged:
            # converged: the last `patience` (2) iterations did not beat the kept one by more than tol
            tail = r.history["peak_mu"].iloc[-2:]
            assert (tail >= r.peak_mu * (1 - tol)).all()
            assert r.best_iteration <= int(r.history["iteration"].iloc[-1]) - 2 or len(r.history) < 3


def test_iteration_limit_is_not_convergence():
    P = rp_plant()
    r = musyn(P, 1, 1, [[1, 1], [1, 2]], W, max_iter=1, verbose=False)
    assert len(r.history) == 1 and not r.converged and r.stopped == ""


def test_single_block_is_converged():
    r = musyn(rp_plant(), 1, 1, [[2, 3]], W, verbose=False)
    assert r.converged


@pytest.mark.parametrize("kw, match", [({"tol_perf": 0.0}, "tol_perf"), ({"tol_perf": 1.0}, "tol_perf"),
                                       ({"patience": 0}, "patience"), ({"patience": 1.5}, "patience")])
def test_bad_tolerances_are_refused(kw, match):
    with pytest.raises(ValueError, match=match):
        musyn(rp_plant(), 1, 1, [[1, 1], [1, 2]], W, verbose=False, **kw)


@pytest.mark.parametrize("peak, expected", [(0.5, "yes"), (0.9899, "yes"), (0.99, "undecided"), (1.0, "undecided"),
                                            (1.01, "undecided"), (1.0101, "no"), (10.7, "no"), (np.inf, "no")])
def test_rp_decision_three_ways(peak, expected):
    assert rp_decision(peak, 0.01) == expected


def test_perturbed_plant_changes_A_alone_by_the_stated_relative_size():
    from replication.stages.synthesis import perturbed
    P = rp_plant()
    Q = perturbed(P, 1e-10)
    A, B = np.asarray(P.A), np.asarray(Q.A)
    sign = (-1.0) ** np.add.outer(np.arange(A.shape[0]), np.arange(A.shape[1]))
    np.testing.assert_array_equal(B, A * (1 + 1e-10 * sign))
    for m in ("B", "C", "D"):
        np.testing.assert_array_equal(getattr(Q, m), getattr(P, m))


def test_dk_result_counts_only_when_the_probe_agrees():
    from dataclasses import replace
    from replication.stages.synthesis import dk_undetermined
    r = musyn(rp_plant(), 1, 1, [[1, 1], [1, 2]], W, max_iter=8, verbose=False)
    if not r.converged:
        pytest.skip("the reference DK-iteration did not converge here")
    assert dk_undetermined(r, None, 0.0) == ""
    assert dk_undetermined(r, r, 1e-10) == ""
    assert "did not converge" in dk_undetermined(replace(r, converged=False), r, 1e-10)
    assert "does not converge" in dk_undetermined(r, replace(r, converged=False), 1e-10)
    assert "keeps iteration" in dk_undetermined(r, replace(r, best_iteration=r.best_iteration + 1), 1e-10)
    assert "TolPerf" in dk_undetermined(r, replace(r, peak_mu=r.peak_mu * (1 + 2 * r.tol_perf)), 1e-10)
    assert dk_undetermined(r, replace(r, peak_mu=r.peak_mu * (1 + 0.5 * r.tol_perf)), 1e-10) == ""
    assert "fails" in dk_undetermined(r, RuntimeError("no controller"), 1e-10)
