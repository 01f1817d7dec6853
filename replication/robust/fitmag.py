"""Stable, minimum-phase, biproper fits of magnitude data (D-scales, weights).

W(s) = k prod_i (s + z_i) / (s + p_i) with z_i, p_i > 0 (real poles and zeros),
fitted by least squares on log|W(j omega)| - log(target), from several starts.
"""

from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import least_squares


@dataclass(frozen=True)
class MagnitudeFit:
    """A fitted weight.

    Attributes
    ----------
    W : control.TransferFunction
    order : int
    max_log_error, rms_log_error : float
        Max and RMS of |log10 |W| - log10 target| on the grid (decades).
    """

    W: control.TransferFunction
    order: int
    max_log_error: float
    rms_log_error: float

    @property
    def zeros(self):
        return -np.real(np.roots(np.atleast_1d(np.squeeze(self.W.num[0][0]))))

    @property
    def poles(self):
        return -np.real(np.roots(np.atleast_1d(np.squeeze(self.W.den[0][0]))))


def _logmag(params, omega, order):
    logk, lz, lp = params[0], params[1:1 + order], params[1 + order:]
    s = 1j * omega[:, None]
    return logk + np.sum(np.log(np.abs(s + np.exp(lz))) - np.log(np.abs(s + np.exp(lp))), axis=1)


def _jac(params, omega, order):
    """d log|W| / d(log k, log z_i, log p_i): 1, z^2/(w^2+z^2), -p^2/(w^2+p^2)."""
    z2 = np.exp(2 * params[1:1 + order])[None, :]
    p2 = np.exp(2 * params[1 + order:])[None, :]
    w2 = (omega ** 2)[:, None]
    return np.hstack([np.ones((omega.size, 1)), z2 / (w2 + z2), -p2 / (w2 + p2)])


def _tf(params, order):
    k = np.exp(params[0])
    num, den = np.array([k]), np.array([1.0])
    for z, p in zip(np.exp(params[1:1 + order]), np.exp(params[1 + order:])):
        num, den = np.polymul(num, [1.0, z]), np.polymul(den, [1.0, p])
    return control.tf(num, den)


def fit_magnitude(omega, target, order, weight=None, band=None):
    """Fit |W(j omega)| to ``target`` with a stable minimum-phase biproper W of ``order``.

    Parameters
    ----------
    omega : array_like
        Frequencies [rad/s], positive.
    target : array_like
        Positive magnitudes on ``omega``.
    order : int
        Number of poles (= number of zeros).
    weight : array_like, optional
        Least-squares weights per frequency.
    band : tuple of float, optional
        (lo, hi) [rad/s]: the poles and zeros are kept in this band (default: five e-folds beyond the
        data's range on either side). A D-scale with a pole far below the grid acts as an integrator
        on it and leaves a near-axis mode in the scaled plant.

    Returns
    -------
    MagnitudeFit
    """
    omega = np.asarray(omega, dtype=float)
    target = np.asarray(target, dtype=float)
    if band is not None and not (len(band) == 2 and 0 < band[0] < band[1] < np.inf):
        raise ValueError(f"band: expected (lo, hi) with 0 < lo < hi, got {band!r}")
    ok = np.isfinite(target) & (target > 0) & (omega > 0)
    if ok.sum() < 2:
        raise ValueError("fit_magnitude: expected at least two positive finite target values")
    w, lt = omega[ok], np.log(target[ok])
    wt = np.ones_like(w) if weight is None else np.asarray(weight, dtype=float)[ok]
    order = int(order)
    if order == 0:
        logk = np.sum(wt * lt) / np.sum(wt)
        params = np.array([logk])
    else:
        lo, hi = np.log(w.min()), np.log(w.max())
        starts = []
        grid = np.linspace(lo, hi, 2 * order + 2)[1:-1]
        starts.append(np.r_[0.0, grid[0::2], grid[1::2]])
        starts.append(np.r_[0.0, grid[1::2], grid[0::2]])
        starts.append(np.r_[0.0, np.full(order, 0.5 * (lo + hi)), np.full(order, 0.5 * (lo + hi) + 0.1)])
        best = None
        blo, bhi = (lo - 5, hi + 5) if band is None else (np.log(band[0]), np.log(band[1]))
        bounds = (np.r_[-np.inf, np.full(2 * order, blo)], np.r_[np.inf, np.full(2 * order, bhi)])
        starts = [np.r_[x[0], np.clip(x[1:], blo + 1e-9, bhi - 1e-9)] for x in starts]
        for x0 in starts:
            x0 = x0.copy()
            x0[0] = np.mean(lt - _logmag(x0, w, order) + x0[0])
            sw = np.sqrt(wt)
            r = least_squares(lambda p: sw * (_logmag(p, w, order) - lt), x0,
                              jac=lambda p: sw[:, None] * _jac(p, w, order),
                              bounds=bounds, method="trf", max_nfev=60 * (order + 1),
                              ftol=1e-10, xtol=1e-10, gtol=1e-10)
            if best is None or r.cost < best.cost:
                best = r
        params = best.x
    err = (_logmag(params, omega[ok], order) - np.log(target[ok])) / np.log(10)
    return MagnitudeFit(_tf(params, order), order, float(np.max(np.abs(err))),
                        float(np.sqrt(np.mean(err ** 2))))
