"""The manipulator plant: Eqs. 18-20 and 41, the corner plants of Eq. 37, and
the single-torque physical plant of Eqs. 9 and 13.

Eq. 18 for n modes reads ``A(s) Q(s) = 1 tau(s)`` with the polynomial matrix

    A(s) = diag(beta_i (s^2 + 2 zeta omega_i s + omega_i^2)) + 1 eta^T s^2,

(zeta = 0 in the paper). The paper's 2 x 2 "plant" G(s) of Eq. 41 is
``A(s)^-1``; Eq. 19 then multiplies it by [1, 1]^T, so Q_i = (G_i1 + G_i2) tau.
Frequency data are shaped (outputs, inputs, frequency).
"""

from dataclasses import dataclass, replace
from itertools import product

import control
import numpy as np

from ..errors import ParameterError


@dataclass(frozen=True)
class PlantParameters:
    """Parameters beta_i, eta_i, omega_i of Eq. 18 and a modal damping ratio.

    Attributes
    ----------
    beta, eta, omega : numpy.ndarray
        Eqs. 16, 17 and 10 (omega is the paper's omega-bar) [-, -, rad/s].
    zeta : float
        Modal damping ratio (0 in the paper).
    label : str
        Free text identifying the plant (e.g. a corner of the box).
    """

    beta: np.ndarray
    eta: np.ndarray
    omega: np.ndarray
    zeta: float = 0.0
    label: str = "nominal"

    def __post_init__(self):
        b, e, w = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (self.beta, self.eta, self.omega))
        if not (b.shape == e.shape == w.shape and b.ndim == 1):
            raise ParameterError(
                f"beta, eta, omega: expected equal-length vectors, got shapes {b.shape}, {e.shape}, {w.shape}")
        if np.any(w <= 0) or not np.all(np.isfinite(np.r_[b, e, w])):
            raise ParameterError(f"omega: expected finite frequencies > 0, got {w}")
        if not 0 <= self.zeta < 1:
            raise ParameterError(f"zeta: expected 0 <= zeta < 1, got {self.zeta!r}")
        object.__setattr__(self, "beta", b)
        object.__setattr__(self, "eta", e)
        object.__setattr__(self, "omega", w)

    @property
    def n_modes(self):
        return len(self.beta)

    def matrices(self):
        """Mass, damping and stiffness matrices of ``M q'' + C q' + K q = 1 tau``."""
        M = np.diag(self.beta) + np.outer(np.ones(self.n_modes), self.eta)
        C = np.diag(2.0 * self.zeta * self.beta * self.omega)
        K = np.diag(self.beta * self.omega ** 2)
        return M, C, K

    @classmethod
    def from_modal(cls, model, zeta=0.0, label="nominal"):
        """Parameters of a :class:`replication.modal.ModalModel`."""
        return cls(model.beta, model.eta, model.omega, zeta=zeta, label=label)


def polynomial_matrix(params, s):
    """``A(s)`` of Eq. 18 at complex points ``s``, shaped (n, n, len(s))."""
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    M, C, K = params.matrices()
    return M[:, :, None] * s ** 2 + C[:, :, None] * s + K[:, :, None]


def freqresp(params, omega):
    """G(j omega) = A(j omega)^-1 (Eq. 41 for two modes), shaped (n, n, len(omega))."""
    A = polynomial_matrix(params, 1j * np.asarray(omega, dtype=float))
    return np.moveaxis(inv_stack(np.moveaxis(A, -1, 0)), 0, -1)


def inv_stack(A):
    """Inverse of a stack of square matrices (last two axes); 2 x 2 in closed form."""
    if A.shape[-1] == 2:
        a, b, c, d = A[..., 0, 0], A[..., 0, 1], A[..., 1, 0], A[..., 1, 1]
        det = a * d - b * c
        out = np.empty_like(A)
        out[..., 0, 0], out[..., 0, 1] = d / det, -b / det
        out[..., 1, 0], out[..., 1, 1] = -c / det, a / det
        return out
    return np.linalg.inv(A)


def freqresp_many(plants, omega):
    """G(j omega) of many plants at once, shaped (n_plants, n, n, len(omega))."""
    s = 1j * np.asarray(omega, dtype=float)
    mats = [p.matrices() for p in plants]
    M, C, K = (np.array([m[k] for m in mats]) for k in range(3))          # (P, n, n)
    A = (M[:, None] * (s ** 2)[None, :, None, None] + C[:, None] * s[None, :, None, None]
         + K[:, None])                                                    # (P, F, n, n)
    return np.moveaxis(inv_stack(A), 1, -1)


def plant_ss(params):
    """Minimal state space of G(s) = A(s)^-1, states [q, q'] (order 2n).

    Returns
    -------
    control.StateSpace
        n inputs (the right-hand sides of Eq. 18), n outputs Q_i.
    """
    M, C, K = params.matrices()
    n = params.n_modes
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((n, n)), Minv])
    Cm = np.hstack([np.eye(n), np.zeros((n, n))])
    return control.ss(A, B, Cm, np.zeros((n, n)))


def _polynomial_entries(params):
    """A(s) of Eq. 18 as nested lists of coefficient arrays [s^2, s, 1]."""
    M, C, K = params.matrices()
    n = params.n_modes
    return [[np.array([M[i, j], C[i, j], K[i, j]]) for j in range(n)] for i in range(n)]


def _poly_det(P):
    """Determinant of a square matrix of numpy polynomial coefficient arrays (high first)."""
    n = len(P)
    if n == 1:
        return np.asarray(P[0][0], dtype=float)
    total = np.zeros(1)
    for j in range(n):
        minor = [row[:j] + row[j + 1:] for row in P[1:]]
        term = np.polymul(P[0][j], _poly_det(minor))
        total = np.polyadd(total, term if j % 2 == 0 else -term)
    return total


def plant_tf(params):
    """G(s) of Eq. 41 as a transfer function: adj(A(s)) / D(s) (D of Eq. 20).

    For n modes the entries are cofactors of the polynomial matrix A(s) over its
    determinant; for n = 2 this is exactly Eqs. 19-20 and 41.

    Returns
    -------
    control.TransferFunction
    """
    P = _polynomial_entries(params)
    n = params.n_modes
    D = np.trim_zeros(_poly_det(P), "f")
    num = [[None] * n for _ in range(n)]
    for i in range(n):
        for j in range(n):
            # (A^-1)_{ij} = (-1)^{i+j} det(A without row j, column i) / det(A)
            minor = [row[:i] + row[i + 1:] for k, row in enumerate(P) if k != j]
            cof = _poly_det(minor) if minor else np.array([1.0])
            num[i][j] = np.trim_zeros((-1) ** (i + j) * np.atleast_1d(cof), "f") if np.any(cof) else np.array([0.0])
    den = [[D for _ in range(n)] for _ in range(n)]
    return control.tf(num, den)


def characteristic_polynomial(params):
    """D(s) = det A(s) of Eq. 20 (coefficients, highest power first)."""
    return np.trim_zeros(_poly_det(_polynomial_entries(params)), "f")


def poles(params):
    """Poles of G(s): the eigenvalues of the state matrix of :func:`plant_ss`."""
    return np.linalg.eigvals(plant_ss(params).A)


CORNER_NAMES = ("beta", "eta", "omega")


def corner_plants(nominal, box):
    """The 2^(3n) corner plants of the box 0.75 chi < chi < 1.25 chi (Eq. 37).

    Parameters
    ----------
    nominal : PlantParameters
        Nominal beta, eta, omega.
    box : float
        Relative half-width (0.25 in the paper), 0 <= box < 1.

    Returns
    -------
    list of PlantParameters
        One plant per sign pattern, labelled e.g. ``"beta1+ beta2- eta1+ ..."``;
        for two modes there are 2^6 = 64.
    """
    if not 0 <= box < 1:
        raise ParameterError(f"uncertainty box: expected 0 <= box < 1, got {box!r}")
    n = nominal.n_modes
    names = [f"{p}{i + 1}" for p in CORNER_NAMES for i in range(n)]
    out = []
    for signs in product((-1, 1), repeat=3 * n):
        f = 1.0 + box * np.array(signs, dtype=float)
        label = " ".join(f"{nm}{'+' if sg > 0 else '-'}" for nm, sg in zip(names, signs))
        out.append(replace(nominal, beta=nominal.beta * f[:n], eta=nominal.eta * f[n:2 * n],
                           omega=nominal.omega * f[2 * n:], label=label))
    return out


def scaled_plant(nominal, beta=1.0, eta=1.0, omega=1.0, label="perturbed"):
    """A plant with every beta_i, eta_i, omega_i scaled by one factor each
    (e.g. the paper's beta = 1.2 beta-bar, eta = 0.8 eta-bar of Fig. 7)."""
    return replace(nominal, beta=nominal.beta * beta, eta=nominal.eta * eta,
                   omega=nominal.omega * omega, label=label)


def arm_state_space(alpha, gamma, omega, J_tot, phi_tip, zeta=0.0):
    """Single-torque arm tau -> (theta, q_1..q_n, y(l, t)) from Eqs. 9, 13 and 3: the one builder.

    Eq. 9: q_i'' + 2 zeta omega_i q_i' + omega_i^2 q_i = alpha*_i theta'';
    Eq. 13: theta'' + sum gamma_i q_i'' = tau / J_tot; tip deflection
    y(l, t) = sum_i q_i(t) phi_i(l) (Eq. 3).

    Parameters
    ----------
    alpha, gamma : array_like
        Coupling coefficients alpha*_i (Eq. 11) and gamma_i (Eq. 14), one per mode.
    omega : array_like
        Modal frequencies [rad/s].
    J_tot : float
        Total inertia [kg m^2].
    phi_tip : array_like
        Mode values at the tip phi_i(l).
    zeta : float
        Modal damping ratio, 0 <= zeta < 1.

    Returns
    -------
    control.StateSpace
        One input (tau [N m]); outputs theta [rad], q_1..q_n, y(l) [m]. Its order
        is 2 (n + 1): the rigid-body double integrator and n flexible modes.

    Raises
    ------
    ParameterError
        If zeta is outside [0, 1).
    """
    if not 0 <= zeta < 1:
        raise ParameterError(f"zeta: expected 0 <= zeta < 1, got {zeta!r}")
    alpha, gamma, omega, phi_tip = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (alpha, gamma, omega, phi_tip))
    n = omega.size
    Mm = np.eye(n + 1)
    Mm[0, 1:] = gamma
    Mm[1:, 0] = -alpha
    K = np.diag(np.r_[0.0, omega ** 2])
    C = np.diag(np.r_[0.0, 2.0 * zeta * omega])
    f = np.r_[1.0 / J_tot, np.zeros(n)]
    Minv = np.linalg.inv(Mm)
    A = np.block([[np.zeros((n + 1, n + 1)), np.eye(n + 1)], [-Minv @ K, -Minv @ C]])
    B = np.r_[np.zeros(n + 1), Minv @ f][:, None]
    Cpos = np.hstack([np.eye(n + 1), np.zeros((n + 1, n + 1))])
    tip = np.r_[0.0, phi_tip, np.zeros(n + 1)][None, :]
    Cm = np.vstack([Cpos, tip])
    names = ["theta"] + [f"q{i + 1}" for i in range(n)] + ["y_tip"]
    return control.ss(A, B, Cm, np.zeros((n + 2, 1)), inputs=["tau"], outputs=names)


def physical_plant(model, zeta=0.0):
    """:func:`arm_state_space` of a modal model (its alpha*_i, gamma_i, omega_i, J_tot, phi_i(l)).

    Parameters
    ----------
    model : replication.model.modal.ModalModel
    zeta : float
        Modal damping ratio.

    Returns
    -------
    control.StateSpace
        One input (tau [N m]); outputs theta [rad], q_1..q_n, y(l) [m].
    """
    return arm_state_space(model.alpha, model.gamma, model.omega, model.J_tot, model.phi_tip, zeta)


def physical_from_parameters(params, J_tot, phi_tip):
    """:func:`arm_state_space` of plant parameters: alpha_i = J_tot / beta_i, gamma_i = eta_i / J_tot
    (Eqs. 16-17 inverted), the plant's omega-bar and zeta, and the tip mode values phi_i(l).

    Returns
    -------
    control.StateSpace
        One input (tau [N m]), outputs theta [rad] and y(l) [m]; order 2 (n + 1).
    """
    P = arm_state_space(J_tot / params.beta, params.eta / J_tot, params.omega, J_tot, phi_tip, params.zeta)
    rows = [0, params.n_modes + 1]
    return control.ss(P.A, P.B, P.C[rows], P.D[rows])
