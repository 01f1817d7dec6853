"""A physically consistent assumed-modes model of the hub-driven flexible arm.

The paper's model (Eqs. 1-17, :mod:`replication.model.modal` and
:func:`replication.model.plant.arm_state_space`) is not the Lagrangian model of a
uniform Euler-Bernoulli link clamped to a rotating hub and carrying a tip point
mass: Eq. 1 loads the rotating frame with ``+rho x theta''`` (the inertial load
of the frame's acceleration is ``-rho x theta''``), alpha*_i of Eq. 11 omits the
tip mass's coupling ``m_p l phi_i(l)``, Eq. 2 omits the payload's rigid inertia
``m_p l^2``, and the tip mass enters only through the diagonal Gamma_i of Eq. 12.
With the printed parameters its collocated tau -> theta transfer function has
poles at 7.8 and 109.6 rad/s around zeros at 10.2 and 104.1 rad/s, an ordering a
passive collocated system cannot have.

This module builds the model from the energies instead. With the hub angle
theta and the deflection y(x, t) = sum_i q_i(t) phi_i(x) relative to the
rotating frame (Eq. 3), the absolute transverse velocity of a point of the link
is ``x theta' + y'``, so

    T = 1/2 J_h theta'^2 + 1/2 int_0^l rho (x theta' + y')^2 dx
        + 1/2 m_p (l theta' + y'(l))^2,
    V = 1/2 int_0^l EI (y'')^2 dx,

and Lagrange's equations with the hub torque tau as the generalised force of
theta give ``M x'' + C x' + K x = [1, 0, ..., 0]^T tau``, x = (theta, q_1..q_n).
The shapes phi_i are the clamped-free cantilever modes of Eqs. 4-6 with the exact
roots of cos(lambda) cosh(lambda) = -1, normalised so int_0^l phi_i^2 dx = 1
(Eq. 8). Small deflections and small angular rates are assumed (no centrifugal
stiffening, as in the paper).
"""

from dataclasses import dataclass
from functools import lru_cache
from itertools import product

import control
import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from ..errors import ParameterError, require_nonnegative, require_positive, require_unit_interval
from .modal import cantilever_lambdas, unit_shape

CORNER_NAMES = ("m_p", "EI", "rho", "J_h")
"""Physical parameters of Sec. 4.1 that :func:`corner_arms` may vary ("EI" scales E, I fixed)."""

_CORNER_KEYS = {"m_p": "m_p", "EI": "E", "rho": "rho", "J_h": "J_h"}


def _require_n_modes(n_modes):
    try:
        n = int(n_modes)
    except (TypeError, ValueError):
        raise ParameterError(f"n_modes: expected an integer >= 1, got {n_modes!r}") from None
    if n != n_modes or n < 1:
        raise ParameterError(f"n_modes: expected an integer >= 1, got {n_modes!r}")
    return n


def _frozen(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def hub_inertia_from_ratio(rho, length, motor_ratio=1.0):
    """Hub (motor) inertia J_h = J_m / n^2 from the ratio J_m / (J_b n^2) of Sec. 4.

    Parameters
    ----------
    rho : float
        Mass per unit length of the link [kg/m].
    length : float
        Link length l [m].
    motor_ratio : float, optional
        J_m / (J_b n^2); the paper assumes 1 (Sec. 4).

    Returns
    -------
    float
        ``motor_ratio * rho l^3 / 3`` [kg m^2]. The link's own inertia J_b =
        rho l^3 / 3 is *not* included: :func:`assumed_modes_arm` adds it (and the
        payload's m_p l^2) through the mass matrix. At the paper's ratio 1 this is
        J_h = J_b = 0.195 kg m^2 (the paper's J_tot = 2 J_b of Eq. 2 would count
        the link twice here).

    Raises
    ------
    ParameterError
        If rho or length is not a positive number, or motor_ratio is negative.
    """
    rho = require_positive("rho", rho)
    length = require_positive("length", length)
    motor_ratio = require_nonnegative("motor_ratio", motor_ratio)
    return motor_ratio * rho * length ** 3 / 3.0


@dataclass(frozen=True)
class AssumedModesArm:
    """Lagrangian assumed-modes model ``M x'' + C x' + K x = e_1 tau``, x = (theta, q_1..q_n).

    Attributes
    ----------
    M : numpy.ndarray
        Symmetric positive definite mass matrix, (n + 1) x (n + 1):
        ``[[J_h + rho l^3 / 3 + m_p l^2, c^T], [c, rho I_n + m_p phi(l) phi(l)^T]]``.
        Compare Eq. 2 (no m_p l^2 there) and Eqs. 10-12 (diagonal Gamma_i there).
    K : numpy.ndarray
        Stiffness ``diag(0, rho omega_1^2, ..., rho omega_n^2)``, i.e.
        ``EI int phi_i'' phi_j'' dx`` for the cantilever modes of Eqs. 4-6.
    C : numpy.ndarray
        Damping ``diag(0, 2 zeta rho omega_1, ..., 2 zeta rho omega_n)``: zeta on
        each cantilever coordinate, relative to its beam mass rho (not to the
        payload-loaded modal mass); none on the rigid coordinate.
    c : numpy.ndarray
        Rigid-flexible coupling ``c_i = rho int_0^l x phi_i dx + m_p l phi_i(l)``
        (J_tot gamma_i of Eq. 14).
    phi_tip : numpy.ndarray
        phi_i(l) of the normalised modes (+-2 / sqrt(l)).
    lambdas : numpy.ndarray
        Exact roots of cos(lambda) cosh(lambda) = -1 (Eq. 6).
    omega_cantilever : numpy.ndarray
        Cantilever frequencies ``lambda_i^2 / l^2 sqrt(EI / rho)`` (Eq. 6) [rad/s].
    parameters : dict
        The physical data: E, I, rho, length, J_h, m_p.
    zeta : float
        Modal damping ratio.
    n_modes : int
        Number of flexible coordinates n.
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    c: np.ndarray
    phi_tip: np.ndarray
    lambdas: np.ndarray
    omega_cantilever: np.ndarray
    parameters: dict
    zeta: float
    n_modes: int

    @property
    def total_inertia(self):
        """Rigid-body inertia about the hub, M[0, 0] = J_h + rho l^3 / 3 + m_p l^2 [kg m^2]."""
        return float(self.M[0, 0])

    def state_space(self):
        """State space of tau -> (theta, q_1..q_n, y_tip), states (x, x').

        Returns
        -------
        control.StateSpace
            One input "tau" [N m]; outputs "theta" [rad], "q1".."qn" and "y_tip"
            = sum_i q_i phi_i(l) [m] (the tip deflection relative to the rotating
            frame, Eq. 3), as :func:`replication.model.plant.arm_state_space`.
            Order 2 (n + 1).
        """
        n1 = self.n_modes + 1
        Minv = np.linalg.inv(self.M)
        A = np.block([[np.zeros((n1, n1)), np.eye(n1)], [-Minv @ self.K, -Minv @ self.C]])
        B = np.r_[np.zeros(n1), Minv[:, 0]][:, None]
        Cpos = np.hstack([np.eye(n1), np.zeros((n1, n1))])
        tip = np.r_[0.0, self.phi_tip, np.zeros(n1)][None, :]
        names = ["theta"] + [f"q{i + 1}" for i in range(self.n_modes)] + ["y_tip"]
        return control.ss(A, B, np.vstack([Cpos, tip]), np.zeros((n1 + 1, 1)),
                          inputs=["tau"], outputs=names)

    def modal_state_space(self):
        """State space of tau -> (q_1..q_n, y_tip) with theta eliminated, states (q, q').

        Row 0 of M x'' + C x' + K x = e_1 tau gives theta'' = (tau - c^T q'') / M_00; substituting it,
        (M_qq - c c^T / M_00) q'' + C_qq q' + K_qq q = -(c / M_00) tau. The rigid-body mode (theta with
        q = 0) is unobservable from q, and this is the minimal model of what q sees: the counterpart of
        Eq. 19, which eliminates theta from the printed model the same way.

        Returns
        -------
        control.StateSpace
            One input "tau" [N m]; outputs "q1".."qn" and "y_tip" [m]; order 2 n.
        """
        n = self.n_modes
        m00, c = self.M[0, 0], self.M[0, 1:]
        Mr = self.M[1:, 1:] - np.outer(c, c) / m00
        Mi = np.linalg.inv(Mr)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ self.K[1:, 1:], -Mi @ self.C[1:, 1:]]])
        B = np.r_[np.zeros(n), -Mi @ c / m00][:, None]
        Cq = np.vstack([np.hstack([np.eye(n), np.zeros((n, n))]), np.r_[self.phi_tip, np.zeros(n)][None, :]])
        return control.ss(A, B, Cq, np.zeros((n + 1, 1)), inputs=["tau"],
                          outputs=[f"q{i + 1}" for i in range(n)] + ["y_tip"])

    def clamped_frequencies(self):
        """Natural frequencies with the hub held (theta = 0) [rad/s], ascending.

        The generalised eigenvalues of (K_qq, M_qq): the Rayleigh-Ritz
        approximations (upper bounds) of the clamped-free beam with tip mass,
        :func:`clamped_tip_mass_frequencies`, and the zeros of tau -> theta.
        """
        w2 = scipy.linalg.eigh(self.K[1:, 1:], self.M[1:, 1:], eigvals_only=True)
        return np.sqrt(np.sort(w2))

    def free_frequencies(self):
        """Flexible natural frequencies of the free arm (hub free to rotate) [rad/s], ascending.

        The square roots of the n nonzero generalised eigenvalues of (K, M); the
        rigid mode (eigenvalue 0, mode e_1) is left out.
        """
        w2 = np.sort(scipy.linalg.eigh(self.K, self.M, eigvals_only=True))
        return np.sqrt(np.clip(w2[1:], 0.0, None))

    def collocated_poles_zeros(self):
        """Undamped flexible poles and zeros of the collocated tau -> theta [rad/s].

        tau -> theta = det(M_qq s^2 + K_qq) / det(M s^2 + K): its poles are the
        double pole at 0 and +-j times :meth:`free_frequencies`, its zeros +-j
        times :meth:`clamped_frequencies`.

        Returns
        -------
        poles, zeros : numpy.ndarray
            Positive frequencies, ascending, n each (the rigid pole pair omitted).
        """
        return self.free_frequencies(), self.clamped_frequencies()


@lru_cache(maxsize=8)
def _gauss_legendre(nodes):
    """Gauss-Legendre nodes and weights on [-1, 1] (numpy's ``leggauss``), computed once per node
    count: a Monte Carlo over the box rebuilds the arm thousands of times with the same quadrature."""
    xi, wq = np.polynomial.legendre.leggauss(nodes)
    xi.setflags(write=False)
    wq.setflags(write=False)
    return xi, wq


def assumed_modes_arm(E, I, rho, length, J_h, m_p, n_modes=2, zeta=0.0, quad_nodes=None):
    """Assumed-modes model of a hub-driven uniform link with a tip point mass.

    Parameters
    ----------
    E : float
        Young's modulus [N/m^2] (Sec. 4: 210e9).
    I : float
        Area moment of inertia [m^4] (Sec. 4: 39.1 mm^4).
    rho : float
        Mass per unit length [kg/m] (Sec. 4: 0.585).
    length : float
        Link length l [m] (Sec. 4: 1).
    J_h : float
        Hub inertia J_m / n^2 [kg m^2], without the link (see
        :func:`hub_inertia_from_ratio`); 0 is allowed.
    m_p : float
        Tip payload mass [kg] (Sec. 4: 0.25); 0 is allowed.
    n_modes : int, optional
        Number of cantilever modes n >= 1 (default 2, as in the paper).
    zeta : float, optional
        Modal damping ratio on the flexible coordinates, 0 <= zeta < 1.
    quad_nodes : int, optional
        Gauss-Legendre nodes for int phi_i^2 and int x phi_i (default 80 + 16 n).

    Returns
    -------
    AssumedModesArm

    Raises
    ------
    ParameterError
        If E, I, rho or length is not positive, J_h or m_p is negative, n_modes
        is not an integer >= 1, zeta is outside [0, 1) or quad_nodes < 2.

    Notes
    -----
    The mass matrix follows from the kinetic energy of the module docstring:
    M_tt = J_h + rho l^3 / 3 + m_p l^2, M_tq_i = c_i = rho int x phi_i + m_p l
    phi_i(l) (Eq. 14's bracket), M_qq = rho I + m_p phi(l) phi(l)^T (orthonormal
    modes, Eq. 8). The stiffness uses int phi_i'' phi_j'' = (lambda_i / l)^4
    delta_ij, i.e. K_qq = rho diag(omega_i^2) with omega_i of Eq. 6. The sign of
    c is that of a deflection y measured in the rotating frame in the sense of
    positive theta; Eq. 1's ``+rho x theta''`` corresponds to the opposite sign
    of the frame load and is not used.
    """
    E = require_positive("E", E)
    I = require_positive("I", I)
    rho = require_positive("rho", rho)
    length = require_positive("length", length)
    J_h = require_nonnegative("J_h", J_h)
    m_p = require_nonnegative("m_p", m_p)
    n = _require_n_modes(n_modes)
    zeta = require_unit_interval("zeta", zeta)
    nodes = 80 + 16 * n if quad_nodes is None else int(quad_nodes)
    if nodes < 2:
        raise ParameterError(f"quad_nodes: expected an integer >= 2, got {quad_nodes!r}")

    lam = cantilever_lambdas(n)
    xi, wq = _gauss_legendre(nodes)
    x, w = 0.5 * length * (xi + 1.0), 0.5 * length * wq
    unit = np.array([unit_shape(li, li * x / length) for li in lam])          # (n, nodes)
    scale = 1.0 / np.sqrt(unit ** 2 @ w)                                       # int phi^2 = 1 (Eq. 8)
    phi_tip = scale * np.array([unit_shape(li, li) for li in lam])
    int_x_phi = scale * (unit @ (x * w))

    c = rho * int_x_phi + m_p * length * phi_tip
    omega_c = (lam / length) ** 2 * np.sqrt(E * I / rho)                       # Eq. 6
    M = np.empty((n + 1, n + 1))
    M[0, 0] = J_h + rho * length ** 3 / 3.0 + m_p * length ** 2
    M[0, 1:] = M[1:, 0] = c
    M[1:, 1:] = rho * np.eye(n) + m_p * np.outer(phi_tip, phi_tip)
    K = np.diag(np.r_[0.0, rho * omega_c ** 2])
    C = np.diag(np.r_[0.0, 2.0 * zeta * rho * omega_c])
    return AssumedModesArm(M=_frozen(M), K=_frozen(K), C=_frozen(C), c=_frozen(c),
                           phi_tip=_frozen(phi_tip), lambdas=_frozen(lam),
                           omega_cantilever=_frozen(omega_c),
                           parameters=dict(E=E, I=I, rho=rho, length=length, J_h=J_h, m_p=m_p),
                           zeta=zeta, n_modes=n)


def tip_mass_frequency_equation(lam, mass_ratio, scaled=False):
    """Frequency equation of a clamped-free Euler-Bernoulli beam with a tip point mass.

    ``1 + cos L cosh L + r L (cos L sinh L - sin L cosh L)``, r = m_p / (rho l),
    the natural frequencies being omega = L^2 / l^2 sqrt(EI / rho). This is the
    textbook form for a cantilever with an end mass and no rotary inertia
    (e.g. Blevins, *Formulas for Natural Frequency and Mode Shape*, chapter 8,
    "beam with end mass"). It is the determinant of the boundary conditions
    W(0) = W'(0) = 0, W''(l) = 0 and EI W'''(l) = -omega^2 m_p W(l) for
    W = a cosh + b cos + c sinh + d sin (k x), divided by a constant; at r = 0 it
    is the cantilever equation cos L cosh L = -1 of Eq. 6.

    Parameters
    ----------
    lam : array_like
        Dimensionless frequency parameters L = k l >= 0.
    mass_ratio : float
        r = m_p / (rho l) >= 0.
    scaled : bool, optional
        Divide by cosh L (same roots, finite for large L).

    Returns
    -------
    numpy.ndarray
        The left-hand side at ``lam``.
    """
    r = require_nonnegative("mass_ratio", mass_ratio)
    L = np.asarray(lam, dtype=float)
    if scaled:
        return 1.0 / np.cosh(L) + np.cos(L) + r * L * (np.cos(L) * np.tanh(L) - np.sin(L))
    return 1.0 + np.cos(L) * np.cosh(L) + r * L * (np.cos(L) * np.sinh(L) - np.sin(L) * np.cosh(L))


def tip_mass_roots(mass_ratio, n):
    """The first ``n`` positive roots L_i of :func:`tip_mass_frequency_equation`.

    Bracketed by the sign changes of the scaled equation on a fine grid
    (logarithmic below L = 1 for heavy payloads, step 0.005 above) and refined by
    Brent's method.

    Raises
    ------
    ParameterError
        If n is not an integer >= 1 or mass_ratio is negative.
    """
    r = require_nonnegative("mass_ratio", mass_ratio)
    n = _require_n_modes(n)
    f = lambda L: float(tip_mass_frequency_equation(L, r, scaled=True))
    grid = np.r_[np.geomspace(1e-6, 1.0, 400, endpoint=False),
                 np.arange(1.0, (n + 1) * np.pi + 0.005, 0.005)]
    vals = tip_mass_frequency_equation(grid, r, scaled=True)
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if fa == 0.0:
            roots.append(a)
        elif fa * fb < 0:
            roots.append(brentq(f, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps))
        if len(roots) == n:
            return np.array(roots)
    raise ParameterError(f"mass_ratio: found {len(roots)} of {n} roots below {grid[-1]:.2f} "
                         f"for r = {r!r}")                                  # pragma: no cover


def clamped_tip_mass_frequencies(E, I, rho, length, m_p, n):
    """Exact natural frequencies of a clamped-free beam with a tip point mass [rad/s].

    ``omega_i = L_i^2 / l^2 sqrt(EI / rho)`` with L_i the roots of
    :func:`tip_mass_frequency_equation` at r = m_p / (rho l): the frequencies
    the arm has with its hub held, which :meth:`AssumedModesArm.clamped_frequencies`
    approximates from above.

    Parameters
    ----------
    E, I, rho, length : float
        Young's modulus [N/m^2], area moment [m^4], mass per length [kg/m], l [m].
    m_p : float
        Tip mass [kg], >= 0.
    n : int
        Number of frequencies.

    Returns
    -------
    numpy.ndarray
        The first n frequencies, ascending.
    """
    E = require_positive("E", E)
    I = require_positive("I", I)
    rho = require_positive("rho", rho)
    length = require_positive("length", length)
    m_p = require_nonnegative("m_p", m_p)
    L = tip_mass_roots(m_p / (rho * length), n)
    return (L / length) ** 2 * np.sqrt(E * I / rho)


def _positive_frequencies(values, tol):
    v = np.atleast_1d(np.asarray(values))
    if np.iscomplexobj(v):
        v = np.abs(v[v.imag > tol])
    else:
        v = v.astype(float)
    return np.sort(v[v > tol])


def interlaces(poles, zeros, tol=1e-9):
    """Whether the flexible poles and zeros of a collocated tau -> theta strictly alternate.

    For a hub-driven arm with a free rigid mode the required order is
    ``0 < z_1 < p_1 < z_2 < p_2 < ... < z_n < p_n``: holding the hub adds one
    constraint, so by Rayleigh's separation theorem each clamped frequency
    (zero) lies between consecutive free frequencies (poles), the rigid pole at
    0 being the first of these; the sequence starts with a zero above the rigid
    pole pair.

    Parameters
    ----------
    poles, zeros : array_like
        Either positive frequencies [rad/s] or complex roots; of complex roots
        those with imaginary part > tol are kept and their moduli compared.
        Values <= tol (the rigid pole pair) are ignored.
    tol : float, optional
        Threshold below which a value counts as zero.

    Returns
    -------
    bool
        True if there are as many poles as zeros (at least one) and they
        alternate strictly, a zero first.
    """
    p = _positive_frequencies(poles, tol)
    z = _positive_frequencies(zeros, tol)
    if p.size == 0 or p.size != z.size:
        return False
    return bool(np.all(z < p) and np.all(p[:-1] < z[1:]))


def corner_names(names):
    """``names`` as a tuple, checked: distinct members of :data:`CORNER_NAMES`.

    Raises
    ------
    ParameterError
        If a name is unknown or repeated.
    """
    names = tuple(names)
    for nm in names:
        if nm not in _CORNER_KEYS:
            raise ParameterError(f"names: expected names from {', '.join(CORNER_NAMES)}, got {nm!r}")
    if len(set(names)) != len(names):
        raise ParameterError(f"names: expected distinct names, got {names!r}")
    return names


def corner_arms(nominal, box=0.25, names=CORNER_NAMES):
    """The 2^k corners of the box of Eq. 37 carried to the physical parameters.

    Sec. 4.1 names its sources of uncertainty as the payload mass and the
    properties of the link; here each of ``names`` (payload m_p, flexural
    rigidity EI, mass per length rho, hub inertia J_h) takes the two values
    (1 +- box) times its nominal value, the others held.

    Parameters
    ----------
    nominal : dict
        Keyword arguments of :func:`assumed_modes_arm` (at least E, I, rho,
        length, J_h, m_p).
    box : float, optional
        Relative half-width, 0 <= box < 1 (0.25 in Eq. 37).
    names : sequence of str, optional
        Parameters to vary, from ``CORNER_NAMES``; "EI" scales E (I fixed).

    Returns
    -------
    list of dict
        2^len(names) copies of ``nominal`` with the varied values, in the order
        of :func:`itertools.product` over (-, +) per name.

    Raises
    ------
    ParameterError
        If box is outside [0, 1), a name is unknown or repeated, or a key is
        missing from ``nominal``.
    """
    box = require_unit_interval("box", box)
    names = corner_names(names)
    for key in ("E", "I", "rho", "length", "J_h", "m_p"):
        if key not in nominal:
            raise ParameterError(f"nominal: expected a value for {key!r}, got keys {sorted(nominal)}")
    out = []
    for signs in product((-1.0, 1.0), repeat=len(names)):
        kw = dict(nominal)
        for nm, sg in zip(names, signs):
            key = _CORNER_KEYS[nm]
            kw[key] = float(nominal[key]) * (1.0 + sg * box)
        out.append(kw)
    return out


@dataclass(frozen=True)
class Counterpart:
    """A printed quantity and what corresponds to it in the consistent model.

    Attributes
    ----------
    printed : str
        The paper's symbol, e.g. "omega-bar_1".
    location : str
        Where the paper prints or defines it.
    value : float or None
        The consistent model's counterpart value, None when there is none.
    text : str
        One or two sentences for the report.
    """

    printed: str
    location: str
    value: object
    text: str


def counterparts(arm):
    """Which printed quantities have a counterpart in an :class:`AssumedModesArm`.

    Parameters
    ----------
    arm : AssumedModesArm

    Returns
    -------
    dict of str to Counterpart
        Keys "J_tot", "omega_1", "omega_2" (Eq. 6), "omega_bar_1", "omega_bar_2"
        (Eqs. 35-36), "beta_1", "beta_2", "eta_1", "eta_2" (Eqs. 31-34),
        "Gamma" (Eq. 12), "gamma" (Eq. 14). ``value`` is None where there is no
        counterpart; for eta_i it is c_i, the number Eqs. 14 and 17 define.
    """
    clamped = arm.clamped_frequencies()
    out = {"J_tot": Counterpart(
        "J_tot", "Eq. 2, Sec. 4", arm.total_inertia,
        "The rigid-body inertia about the hub is M[0, 0] = J_h + rho l^3/3 + m_p l^2; the printed "
        "J_tot = J_m/n^2 + J_b = 0.39 kg m^2 leaves out the payload's m_p l^2.")}
    for i in (1, 2):
        has = i <= arm.n_modes
        out[f"omega_{i}"] = Counterpart(
            f"omega_{i}", "Eq. 6", float(arm.omega_cantilever[i - 1]) if has else None,
            "The cantilever frequency without payload: the same in both models (it sets "
            "K = diag(0, rho omega_i^2))." if has else f"The model has only {arm.n_modes} mode(s).")
        out[f"omega_bar_{i}"] = Counterpart(
            f"omega-bar_{i}", f"Eq. {34 + i}, Eq. 10", float(clamped[i - 1]) if has else None,
            "The frequencies with the hub held and the payload on (generalised eigenvalues of "
            "K_qq, M_qq), i.e. the zeros of tau -> theta, which is the role omega-bar_i plays in "
            "the printed model (its tau -> theta zeros are exactly omega-bar_i)."
            if has else f"The model has only {arm.n_modes} mode(s).")
    why = ("Eqs. 15-18 need M_qq diagonal (payload only in a diagonal Gamma_i) and a "
            "scalar coupling per mode; here eliminating theta gives (M_qq - c c^T/M_tt) q'' + K_qq q = "
            "-(c/M_tt) tau with M_qq = rho I + m_p phi(l) phi(l)^T, and the payload term couples every "
            "pair of rows, so there is no split diag(beta) + 1 eta^T. Only for m_p = 0 does the form "
            "hold, with beta_i = -M_tt rho / c_i, eta_j = c_j and the cantilever omega_i.")
    for sym, eq in (("beta_1", 31), ("beta_2", 32)):
        out[sym] = Counterpart(sym, f"Eq. {eq}, Eq. 16", None, "No counterpart: " + why)
    for i, eq in ((1, 33), (2, 34)):
        has = i <= arm.n_modes
        out[f"eta_{i}"] = Counterpart(
            f"eta_{i}", f"Eq. {eq}, Eq. 17", float(arm.c[i - 1]) if has else None,
            "The number eta_i = J_tot gamma_i (Eqs. 14, 17) is the coupling c_i = M[0, i] "
            "(J_tot cancels), so the printed eta_i can be compared with arm.c; its role as an "
            "Eq. 18 coefficient has no counterpart: " + why)
    out["Gamma"] = Counterpart(
        "Gamma_i", "Eq. 12", None,
        "No counterpart: the payload enters through the full matrix m_p phi(l) phi(l)^T in M_qq, "
        "m_p l phi_i(l) in the coupling c_i and m_p l^2 in M[0, 0], not through a diagonal factor.")
    out["gamma"] = Counterpart(
        "gamma_i", "Eq. 14", None,
        "J_tot gamma_i of Eq. 14 is exactly the coupling c_i = rho int x phi_i + m_p l phi_i(l) "
        "(arm.c), but the consistent model has no alpha*_i (Eq. 11) to pair it with: the same c_i "
        "appears in both rows, as symmetry of M requires.")
    return out
