"""Relative errors of the corner plants and the W_m cover check (Sec. 4.2, Fig. 6).

For a perturbed plant G_p and the nominal G, Sec. 4.2 defines
l_1(omega) = max over G_p of |G_p / G - 1| and asks |W_m(j omega)| >= l_1(omega)
for all omega. For the 2 x 2 G of Eq. 41 the quotient is read either entry by
entry (``"elementwise"``) or as the input-multiplicative error
sigma-bar(G^-1 (G_p - G)) (``"sigma"``). Frequency data are shaped
(outputs, inputs, frequency); per-plant stacks add a leading plant axis.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..robust.lti import STABILITY_TOL, on_imaginary_axis, refined_grid, relative_cluster
from .plant import freqresp, freqresp_many, polynomial_matrix, poles

RELATIVE_ERROR_FORMS = ("elementwise", "sigma")


def frequency_grid(plants, w_min, w_max, n_points, n_dense=24, spread=0.03):
    """Log-spaced grid refined around every pole and zero frequency of ``plants``.

    Parameters
    ----------
    plants : sequence of PlantParameters
        Typically the nominal plant and its corners.
    w_min, w_max : float
        Range [rad/s].
    n_points : int
        Log-spaced points over the range.
    n_dense : int
        Extra points in +-``spread`` around each pole magnitude and each zero of
        the G_ij (the resonances and anti-resonances, where the relative error peaks).

    Returns
    -------
    numpy.ndarray
        Sorted unique frequencies [rad/s].
    """
    if not 0 < w_min < w_max:
        raise ParameterError(f"grid: expected 0 < w_min < w_max, got {w_min}, {w_max}")
    centres = set()
    if n_dense:
        for p in plants:
            centres.update(np.round(np.abs(poles(p)), 12))
            centres.update(np.round(_entry_zero_frequencies(p), 12))
    clusters = [relative_cluster(c, 1 - spread, 1 + spread, n_dense) for c in sorted(centres) if w_min < c < w_max]
    return refined_grid(w_min, w_max, n_points, clusters)


def _entry_zero_frequencies(p):
    """Frequencies of the zeros of the entries of G = A^-1 (zeros of the cofactors)."""
    if p.n_modes != 2:
        return np.array([])
    M, C, K = p.matrices()
    out = []
    for k in range(2):  # diagonal cofactors A_kk(s) of the other mode
        o = 1 - k
        roots = np.roots([M[o, o], C[o, o], K[o, o]])
        out.extend(np.abs(roots))
    return np.array(out)


def sigma_max_stack(E):
    """Largest singular value of a stack of matrices (last two axes); 2 x 2 in closed form.

    For 2 x 2, sigma-bar^2 is the largest eigenvalue of E E^H = [[p, q], [q*, r]],
    (p + r)/2 + sqrt(((p - r)/2)^2 + |q|^2): a sum of squares under the root, so
    no cancellation when the two singular values are nearly equal.
    """
    if E.shape[-2:] == (2, 2):
        a, b, c, d = E[..., 0, 0], E[..., 0, 1], E[..., 1, 0], E[..., 1, 1]
        p = np.abs(a) ** 2 + np.abs(b) ** 2
        r = np.abs(c) ** 2 + np.abs(d) ** 2
        q = a * np.conj(c) + b * np.conj(d)
        return np.sqrt(0.5 * (p + r) + np.hypot(0.5 * (p - r), np.abs(q)))
    return np.linalg.svd(E, compute_uv=False)[..., 0]


def relative_errors(nominal, perturbed, omega, form="elementwise", responses=None):
    """Relative errors of each perturbed plant against the nominal.

    Parameters
    ----------
    nominal : PlantParameters
    perturbed : sequence of PlantParameters
    omega : array_like
        Frequencies [rad/s].
    form : {"elementwise", "sigma"}
        ``"elementwise"``: |G_p,ij / G_ij - 1| for every entry;
        ``"sigma"``: sigma-bar(G^-1 G_p - I) = sigma-bar((A(s) - A_p(s)) G_p(s)).

    responses : numpy.ndarray, optional
        G_p(j omega) of ``perturbed`` from :func:`replication.plant.freqresp_many`,
        to avoid recomputing them for each form.

    Returns
    -------
    numpy.ndarray
        Shape (n_plants, n, n, n_freq) for ``"elementwise"`` and
        (n_plants, 1, 1, n_freq) for ``"sigma"``. Entries where G_ij = 0 are inf.
    """
    if form not in RELATIVE_ERROR_FORMS:
        raise ParameterError(f"relative_error: expected one of {', '.join(RELATIVE_ERROR_FORMS)}, got {form!r}")
    omega = np.asarray(omega, dtype=float)
    Gp = freqresp_many(perturbed, omega) if responses is None else responses  # (P, n, n, F)
    if form == "elementwise":
        G = freqresp(nominal, omega)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.abs(Gp / G[None] - 1.0)
        return np.nan_to_num(out, nan=np.inf)
    # G^-1 G_p - I = (A - A_p) G_p, which avoids the cancellation of A A_p^-1 - I.
    s = 1j * omega
    A = np.moveaxis(polynomial_matrix(nominal, s), -1, 0)                    # (F, n, n)
    Ap = np.array([np.moveaxis(polynomial_matrix(p, s), -1, 0) for p in perturbed])
    E = (A[None] - Ap) @ np.moveaxis(Gp, -1, 1)                              # (P, F, n, n)
    return sigma_max_stack(E)[:, None, None, :]


def unbounded_frequencies(nominal, perturbed, tol=STABILITY_TOL):
    """Frequencies where some relative error is infinite for an undamped model.

    A perturbed plant with a pole on the imaginary axis that the nominal plant
    does not share has |G_p| -> inf there while G stays finite, so l_1 is
    unbounded and no finite W_m can cover it.

    Returns
    -------
    numpy.ndarray
        Sorted pole frequencies [rad/s] of that kind (empty when damped).
    """
    nom = poles(nominal)
    out = set()
    for p in perturbed:
        for q in poles(p):
            on_axis = bool(on_imaginary_axis(q, tol))
            shared = np.any(np.abs(nom - q) <= 1e-9 * max(1.0, abs(q)))
            if on_axis and not shared and q.imag > 0:
                out.add(round(float(q.imag), 9))
    return np.array(sorted(out))


@dataclass(frozen=True)
class CoverCheck:
    """Whether a weight bounds the relative errors on a grid.

    Attributes
    ----------
    omega : numpy.ndarray
        Grid [rad/s].
    l1 : numpy.ndarray
        max over plants (and entries) of the relative error, per frequency.
    weight : numpy.ndarray
        |W(j omega)|.
    bounded : bool
        True when l_1 <= |W| at every grid point and l_1 is nowhere unbounded.
    max_ratio : float
        max over the grid of l_1 / |W|.
    worst_omega : float
        Frequency of ``max_ratio`` [rad/s].
    bands : tuple of (float, float)
        Maximal runs of grid points where l_1 > |W| [rad/s].
    fraction_violated : float
        Fraction of grid points with l_1 > |W|.
    unbounded_at : numpy.ndarray
        Frequencies where l_1 is infinite (undamped perturbed poles) [rad/s].
    """

    omega: np.ndarray
    l1: np.ndarray
    weight: np.ndarray
    bounded: bool
    max_ratio: float
    worst_omega: float
    bands: tuple
    fraction_violated: float
    unbounded_at: np.ndarray

    def bands_text(self, digits=3):
        """The violation bands as ``"7.4-12.1, 83.2-131 rad/s"`` (or ``"none"``)."""
        if not self.bands:
            return "none"
        return ", ".join(f"{lo:.{digits}g}-{hi:.{digits}g}" for lo, hi in self.bands) + " rad/s"


def cover_check(omega, errors, weight_magnitude, unbounded_at=()):
    """Check |W| >= l_1 on a grid.

    Parameters
    ----------
    omega : array_like
        Grid [rad/s].
    errors : numpy.ndarray
        Relative errors from :func:`relative_errors`, frequency last.
    weight_magnitude : array_like
        |W(j omega)| on ``omega``.
    unbounded_at : array_like
        Frequencies where l_1 is known to be infinite.

    Returns
    -------
    CoverCheck
    """
    omega = np.asarray(omega, dtype=float)
    W = np.asarray(weight_magnitude, dtype=float)
    l1 = np.max(errors.reshape(-1, errors.shape[-1]), axis=0)
    ratio = l1 / W
    over = ratio > 1.0
    bands, start = [], None
    for k, flag in enumerate(over):
        if flag and start is None:
            start = k
        if start is not None and (not flag or k == len(over) - 1):
            stop = k if flag else k - 1
            bands.append((float(omega[start]), float(omega[stop])))
            start = None
    k = int(np.argmax(ratio))
    unbounded_at = np.asarray(unbounded_at, dtype=float)
    return CoverCheck(omega=omega, l1=l1, weight=W,
                      bounded=bool(not over.any() and unbounded_at.size == 0),
                      max_ratio=float(ratio[k]), worst_omega=float(omega[k]), bands=tuple(bands),
                      fraction_violated=float(over.mean()), unbounded_at=unbounded_at)


def binned_max(omega, values, n_bins):
    """Maximum of ``values`` in each of ``n_bins`` log-spaced frequency bins.

    Keeps every peak of a finely sampled curve on a coarse grid (for tables and
    plots). Empty bins are dropped.

    Returns
    -------
    tuple of numpy.ndarray
        Bin frequencies (the location of each bin's maximum) and the maxima.
    """
    omega = np.asarray(omega, dtype=float)
    values = np.asarray(values, dtype=float)
    edges = np.logspace(np.log10(omega[0]), np.log10(omega[-1]), int(n_bins) + 1)
    idx = np.clip(np.searchsorted(edges, omega, side="right") - 1, 0, int(n_bins) - 1)
    w_out, v_out = [], []
    for b in np.unique(idx):
        sel = np.flatnonzero(idx == b)
        k = sel[np.argmax(values[sel])]
        w_out.append(omega[k])
        v_out.append(values[k])
    return np.array(w_out), np.array(v_out)


def distinct_curves(errors, rtol=1e-9):
    """Number of distinct relative-error curves among all plants and entries.

    Two curves count as one when they agree to ``rtol`` (relative, after
    clipping infinities) at every grid point.
    """
    curves = errors.reshape(-1, errors.shape[-1])
    finite = np.where(np.isfinite(curves), curves, 1e300)
    key = np.round(np.log10(np.maximum(finite, 1e-300)) / rtol).astype(np.int64)
    return int(len(np.unique(key, axis=0))), int(curves.shape[0])
