"""The plant of Eq. 41 and the single-torque arm with beta_i, eta_i, omega-bar_i as real
uncertain parameters on the box of Eq. 37 (:mod:`replication.robust.uncertain`).

Eq. 37 bounds every coefficient by 0.75 chi-bar <= chi <= 1.25 chi-bar (``box`` = 0.25); each
becomes a :func:`replication.robust.ureal` with that range, named ``beta1``, ``eta1``,
``omega1``, ... . :meth:`Uncertain.sample` of these objects at a parameter set equals
:func:`replication.model.plant.plant_ss` (resp. :func:`physical_from_parameters`) of that set
(tests/test_uncertain_plant.py).
"""

import numpy as np

from ..errors import ParameterError
from ..robust.uncertain import UncertainError, append, as_uncertain, hstack, inv, ureal, uss, vstack

NAMES = ("beta", "eta", "omega")


def box_parameters(nominal, box):
    """The ``ureal`` of every beta_i, eta_i, omega-bar_i on the box (1 -+ box) chi-bar.

    Returns
    -------
    dict
        ``{"beta": [...], "eta": [...], "omega": [...]}`` of :class:`Uncertain` 1 x 1 objects.

    Raises
    ------
    ParameterError
        If ``box`` is not in (0, 1), or a nominal value is 0 (its relative box has zero width).
    """
    if not 0 < float(box) < 1:
        raise ParameterError(f"uncertainty box: expected 0 < box < 1, got {box!r}")
    out = {}
    for key in NAMES:
        vals = getattr(nominal, key)
        for i, v in enumerate(vals):
            if v == 0:
                raise ParameterError(f"{key}{i + 1} = 0: the box (1 -+ {float(box):g}) x of Eq. 37 around it has zero "
                                     "width (a relative box needs a nonzero nominal)")
        out[key] = [ureal(f"{key}{i + 1}", v, percent=100.0 * float(box)) for i, v in enumerate(vals)]
    return out


def _inverse_mass(M, box, what):
    """inv(M) of an uncertain mass matrix, a singular one inside the box as a ParameterError."""
    try:
        return inv(M)
    except UncertainError as err:
        raise ParameterError(f"{what}: the mass matrix is singular inside the box {float(box):g} of Eq. 37 ({err})") \
            from err


def _mass_stiffness(nominal, p):
    n = nominal.n_modes
    beta, eta, omega = p["beta"], p["eta"], p["omega"]
    M = append(*beta) + np.ones((n, 1)) * hstack(eta)
    K = append(*[b * w ** 2 for b, w in zip(beta, omega)])
    if nominal.zeta:
        C = append(*[(2.0 * nominal.zeta) * b * w for b, w in zip(beta, omega)])
    else:
        C = as_uncertain(np.zeros((n, n)))
    return M, C, K


def uncertain_plant(nominal, box):
    """G(s) = A(s)^-1 of Eq. 41 (n inputs, outputs Q_1..Q_n) on the box of Eq. 37.

    States [q, q'] as in :func:`replication.model.plant.plant_ss`; the zeta of ``nominal``.

    Returns
    -------
    replication.robust.Uncertain

    Raises
    ------
    ParameterError
        For a bad box or zero nominal (:func:`box_parameters`), or a mass matrix
        diag(beta) + 1 eta^T that is singular somewhere in the box.
    """
    n = nominal.n_modes
    p = box_parameters(nominal, box)
    M, C, K = _mass_stiffness(nominal, p)
    Z, I = np.zeros((n, n)), np.eye(n)
    N = vstack([hstack([Z, I, Z]),
                _inverse_mass(M, box, "uncertain_plant") * hstack([-K, -C, as_uncertain(I)]),
                hstack([I, Z, Z])])
    return uss(N, 2 * n)


def uncertain_physical(nominal, box, J_tot, phi_tip):
    """The single-torque arm tau -> (theta, y(l)) of Eqs. 9, 13 (as
    :func:`replication.model.plant.physical_from_parameters`: alpha*_i = J_tot / beta_i,
    gamma_i = eta_i / J_tot) on the box of Eq. 37.

    Returns
    -------
    replication.robust.Uncertain
        One input (tau), outputs theta and y(l); states [theta, q, theta', q'].

    Raises
    ------
    ParameterError
        For a bad box or zero nominal, ``phi_tip`` of the wrong length, or a mass matrix that is
        singular somewhere in the box.
    """
    n = nominal.n_modes
    phi = np.atleast_1d(np.asarray(phi_tip, dtype=float))
    if phi.size != n:
        raise ParameterError(f"phi_tip: expected {n} values, got {phi.size}")
    p = box_parameters(nominal, box)
    alpha = [float(J_tot) / b for b in p["beta"]]
    gamma = [e * (1.0 / float(J_tot)) for e in p["eta"]]
    m = n + 1
    # mass matrix [[1, gamma^T], [-alpha, I]], stiffness diag(0, omega^2), damping diag(0, 2 zeta omega)
    top = hstack([np.ones((1, 1))] + gamma)
    bottom = hstack([vstack([-a for a in alpha]), as_uncertain(np.eye(n))])
    Mm = vstack([top, bottom])
    K = append(as_uncertain(np.zeros((1, 1))), *[w ** 2 for w in p["omega"]])
    if nominal.zeta:
        C = append(as_uncertain(np.zeros((1, 1))), *[(2.0 * nominal.zeta) * w for w in p["omega"]])
    else:
        C = as_uncertain(np.zeros((m, m)))
    f = np.r_[1.0 / float(J_tot), np.zeros(n)][:, None]
    Z, I = np.zeros((m, m)), np.eye(m)
    tip = np.r_[0.0, phi, np.zeros(m)][None, :]
    out = np.vstack([np.eye(1, 2 * m), tip])
    N = vstack([hstack([Z, I, np.zeros((m, 1))]),
                _inverse_mass(Mm, box, "uncertain_physical") * hstack([-K, -C, as_uncertain(f)]),
                hstack([out, np.zeros((2, 1))])])
    return uss(N, 2 * m)
