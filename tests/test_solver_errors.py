"""Numerical code catches the solvers' own errors, and only those: bugs surface."""

import control
import numpy as np
import pytest
from slycot.exceptions import SlycotArithmeticError

import replication.robust.hinf as hinf
import replication.robust.mu_upper as mu_upper
from replication.robust import hinfsyn
from replication.robust.structure import BlockStructure


def _plant():
    """A first-order H-infinity problem: x' = -x + w + u, z = [x; u], y = x + w."""
    A, B = [[-1.0]], [[1.0, 0.0, 1.0]]
    C = [[1.0], [0.0], [1.0]]
    D = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]
    return control.ss(A, B, C, D)


def test_sb10fd_arithmetic_failure_is_an_infeasible_gamma_other_errors_propagate(monkeypatch):
    P = _plant()
    dims = (1, 3, 3)
    assert hinf._attempt(P, 1, 1, 0.01, dims) is None                      # SB10FD: gamma too small
    assert hinf._attempt(P, 1, 1, 100.0, dims) is not None

    def bug(*args, **kwargs):
        raise TypeError("a bug, not an infeasible gamma")
    monkeypatch.setattr(hinf.slycot, "sb10fd", bug)
    with pytest.raises(TypeError, match="a bug"):
        hinfsyn(P, 1, 1)


def test_ab13md_retries_cold_only_after_its_own_arithmetic_failure(monkeypatch):
    structure = BlockStructure.from_blk([[1, 1], [1, 1]])
    Ms = np.stack([np.array([[1.0, 0.5j], [0.2, 2.0]]), np.array([[0.3, 1.0], [0.1j, 0.4]])])
    want = mu_upper.ab13md(Ms, structure)[0]
    real = mu_upper.slycot.ab13md
    calls = []

    def warm_fails(Z, nblock, itype, x=None):
        calls.append(x is None)
        if x is not None:
            raise SlycotArithmeticError("warm start failed", 5)
        return real(Z, nblock, itype)
    monkeypatch.setattr(mu_upper.slycot, "ab13md", warm_fails)
    np.testing.assert_allclose(mu_upper.ab13md(Ms, structure)[0], want, rtol=1e-9)
    assert calls == [True, False, True]                                   # cold, warm (fails), cold

    def bug(Z, nblock, itype, x=None):
        raise TypeError("a bug")
    monkeypatch.setattr(mu_upper.slycot, "ab13md", bug)
    with pytest.raises(TypeError, match="a bug"):
        mu_upper.ab13md(Ms, structure)
