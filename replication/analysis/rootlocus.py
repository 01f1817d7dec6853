"""Root loci of SISO loop gains k L(s), L = K_ij G*_ij (Figs. 8-9)."""

from dataclasses import dataclass

import control
import numpy as np


@dataclass(frozen=True)
class RootLocus:
    """Closed-loop poles of 1 + k L(s) = 0 over gains.

    Attributes
    ----------
    gains : numpy.ndarray
    poles : numpy.ndarray
        (len(gains), n) closed-loop poles per gain, sorted into continuous branches
        (``control.root_locus_map``); NaN where a branch has gone to infinity.
    unit_gain_poles : numpy.ndarray
        Poles at k = 1.
    max_real_unit_gain : float
        Largest real part at k = 1.
    """

    gains: np.ndarray
    poles: np.ndarray
    unit_gain_poles: np.ndarray
    max_real_unit_gain: float


def root_locus(num, den, gains=None):
    """Root locus of den(s) + k num(s) = 0 (negative feedback of k num/den).

    Parameters
    ----------
    num, den : array_like
        Polynomial coefficients of L(s), highest power first.
    gains : array_like, optional
        Default: 400 log-spaced gains over 1e-4 .. 1e4, plus k = 1.
    """
    num, den = np.atleast_1d(np.asarray(num, float)), np.atleast_1d(np.asarray(den, float))
    gains = np.unique(np.r_[np.logspace(-4, 4, 400) if gains is None else gains, 1.0])
    loci = np.asarray(control.root_locus_map(control.tf(num, den), gains).loci, dtype=complex)
    poles = np.where(np.isfinite(loci), loci, np.nan + 0j)
    unit = np.roots(np.trim_zeros(np.polyadd(den, num), "f"))
    return RootLocus(gains, poles, unit, float(np.max(unit.real)))
