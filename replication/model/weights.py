"""Weights of Sec. 4.2: W_m (Eq. 38), W_p (Eq. 39) and the unspecified W_u.

The numbers come from the registry (where the paper's printed values live);
this module only builds the transfer functions.
"""

import control
import numpy as np

from ..errors import ParameterError, require_positive


def multiplicative_weight(gain, zero, pole, power):
    """W_m(s) = gain ((s + zero) / (s + pole))^power (Eq. 38: 0.25, 1000, 50, 2)."""
    gain = require_positive("W_m gain", gain)
    zero, pole = require_positive("W_m zero", zero), require_positive("W_m pole", pole)
    power = int(power)
    if power < 0:
        raise ParameterError(f"W_m power: expected an integer >= 0, got {power}")
    W = control.tf([gain], [1.0])
    for _ in range(power):
        W = W * control.tf([1.0, zero], [1.0, pole])
    return W


def performance_weight(M, omega_b, A):
    """W_p(s) = (s / M + omega_b) / (s + omega_b A), the template of Sec. 4.2.

    Parameters
    ----------
    M : float
        Peak of 1/|W_p| at high frequency (bound on ||S||_inf), M >= 1.
    omega_b : float
        Bandwidth omega_B* [rad/s].
    A : float
        Low-frequency bound on |S| (steady-state error), 0 <= A < 1.
    """
    M = require_positive("M", M)
    omega_b = require_positive("omega_B", omega_b)
    if not 0 <= A < 1:
        raise ParameterError(f"A: expected 0 <= A < 1, got {A!r}")
    return control.tf([1.0 / M, omega_b], [1.0, omega_b * A])


def performance_weight_coefficients(num_s, num_0, den_0):
    """W_p(s) = (num_s s + num_0) / (s + den_0), Eq. 39 as printed (1/1.1, 1.82, 2e-4)."""
    return control.tf([num_s, num_0], [1.0, den_0])


def template_parameters(W):
    """Recover (M, omega_B*, A) of the Sec. 4.2 template from a first-order W_p.

    Returns
    -------
    tuple of float
        ``M = 1 / |W_p(j inf)|``, ``omega_B* = W_p numerator constant / leading
        denominator coefficient``, ``A = 1 / |W_p(0)|``.
    """
    num = np.atleast_1d(np.squeeze(W.num[0][0]))
    den = np.atleast_1d(np.squeeze(W.den[0][0]))
    if len(num) != 2 or len(den) != 2:
        raise ParameterError(f"W_p: expected first order over first order, got num {num}, den {den}")
    num, den = num / den[0], den / den[0]
    M = 1.0 / num[0]
    omega_b = num[1]
    A = den[1] / num[1]
    return M, omega_b, A


def magnitude(W, omega):
    """|W(j omega)| of a SISO transfer function on ``omega`` [rad/s]."""
    return np.abs(np.asarray(W(1j * np.asarray(omega, dtype=float))))
