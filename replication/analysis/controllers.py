"""The published controllers: K of Eq. 40, K-hat of Eq. 44, and G* of Eqs. 42-43.

The coefficients come from the registry (``eq40.K`` and ``eq44.K_hat``
parameters). Controllers are 2 x 2 transfer matrices with a common denominator.
"""

from dataclasses import dataclass

import control
import numpy as np

from ..model.plant import plant_tf


def _controller(poles, zeros, notch=None):
    den = np.poly(poles)
    num = []
    for i in range(2):
        row = []
        for j in range(2):
            n = np.poly([zeros[i][j]])
            if notch is not None:
                n = np.polymul(n, [1.0, 0.0, notch[j]])
            row.append(n)
        num.append(row)
    return control.tf(num, [[den, den], [den, den]])


def eq40(parameters):
    """K(s) of Eq. 40: [[s + 0.24, s + 0.25], [s + 0.51, s + 0.59]] / ((s + 0.005)(s + 0.14))."""
    return _controller(parameters["poles"], parameters["zeros"])


def eq44(parameters):
    """K-hat(s) of Eq. 44: column j multiplied by (s^2 + 16) or (s^2 + 1200), over (s + 10) more."""
    return _controller(parameters["poles"], parameters["zeros"], parameters["notch"])


@dataclass(frozen=True)
class OrderAnalysis:
    """Minimal order of a transfer matrix with simple poles.

    Attributes
    ----------
    mcmillan_degree : int
        Sum over the poles of the rank of the residue matrix (rank tolerance ``tol``).
    common_denominator_degree : int
        Degree of the common denominator (the order a reader of Eq. 40 may count).
    residue_singular_values : dict
        Pole -> singular values of its residue matrix.
    """

    mcmillan_degree: int
    common_denominator_degree: int
    residue_singular_values: dict


def order_analysis(K, rank_tol=1e-8):
    """McMillan degree of a transfer matrix with distinct simple poles from its residues.

    The residue of K at a simple pole p is R = lim (s - p) K(s); the McMillan degree is
    sum rank(R). ``rank_tol`` is relative to the largest singular value of each R.
    """
    den = np.atleast_1d(np.squeeze(K.den[0][0]))
    poles = np.roots(den)
    if len(np.unique(np.round(poles, 10))) != len(poles):
        raise ValueError("order_analysis: expected distinct simple poles")
    degree, svs = 0, {}
    p_out, p_in = K.noutputs, K.ninputs
    for p in poles:
        others = np.poly([q for q in poles if q != p])
        R = np.array([[np.polyval(np.atleast_1d(np.squeeze(K.num[i][j])), p) / np.polyval(others, p)
                       for j in range(p_in)] for i in range(p_out)])
        s = np.linalg.svd(R, compute_uv=False)
        svs[complex(p) if np.iscomplex(p) else float(np.real(p))] = s
        degree += int(np.sum(s > rank_tol * s[0])) if s[0] > 0 else 0
    return OrderAnalysis(degree, len(poles), svs)


def g_star(params):
    """G* of Eqs. 42-43: G*11 = G*21 = G11 + G12, G*12 = G*22 = G21 + G22.

    Returns
    -------
    dict
        ``{(1, 1): G*11, (1, 2): G*12, (2, 1): G*21, (2, 2): G*22}`` SISO transfer functions.
    """
    G = plant_tf(params)
    a = control.tf(np.polyadd(G.num[0][0], G.num[0][1]), G.den[0][0])
    b = control.tf(np.polyadd(G.num[1][0], G.num[1][1]), G.den[1][0])
    return {(1, 1): a, (2, 1): a, (1, 2): b, (2, 2): b}


def siso_entry(K, i, j):
    """SISO entry K_ij (1-based) of a transfer matrix."""
    return control.tf(K.num[i - 1][j - 1], K.den[i - 1][j - 1])
