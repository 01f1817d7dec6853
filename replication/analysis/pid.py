"""PID for the single-torque arm (App. C): whether a stabilising PID exists in a stated box of gains,
and the minimum-ITAE PID with and without a peak-torque budget.

tau = Kp e + Ki int e dt - Kd s / (1 + s / N) theta, e = theta_d - theta
(derivative on the measurement, so a step in theta_d causes no derivative kick; N is the pole of the
derivative filter).

The search (:func:`tune_pid`) runs on x = log(Kp, Ki, Kd, N) over a box (:class:`SearchBox`, config
``pid.kp_min`` ... ``pid.filter_max``), scaled to the unit cube:

* stage A, existence: the closed loops of ``samples`` points of a scrambled Sobol sequence (seeded) are
  classified (eigenvalues of the plant-order + 2 loop matrix, batched), and a compass (coordinate
  pattern) search from the ``starts`` distinct samples of least normalised spectral abscissa
  max_i Re p_i / max(1, |p_i|) minimises it (all starts advance together, one batched eigenvalue
  call per step). A PID is *stabilising* when :func:`~replication.robust.lti.stability_class` of its
  closed-loop poles is ``"stable"``, i.e. the abscissa is below -1e-9: a loop with a pole on the axis
  to rounding (|Re p| <= 1e-9 max(1, |p|)) is marginal and rejected.
* stage B, performance: the ITAE of the step to ``theta_d`` is minimised twice, with peak |tau| <=
  budget and without a budget, by differential evolution (seeded, batched simulations) whose
  population is the best distinct stabilising points of stage A (stabilising samples, compass
  minimisers and the first stabilising point of each compass path), then Nelder-Mead on the final
  grid ``t`` from its best member. The cost (:func:`tiered_cost`) is tiered so that every stabilising
  PID within the budget beats every one outside it, which beats every PID that does not stabilise:
  outside the budget it is the peak torque, outside the stabilising set the spectral abscissa, so a
  search that finds no PID within the budget ends at the least peak torque it can reach. Differential
  evolution simulates on ``tuning_samples`` points; the polish and the reported values use ``t`` (so
  the budget holds on ``t``).

The box's lower edges of Ki and Kd stand for limits it only approaches: Ki -> 0 is a PD, Kd -> 0 a PI
(whose filter N then does nothing; it is reported as 0), both a P. These limits are searched as
families of their own (:data:`FAMILIES`), with the gain held at exactly 0 and the others in log space
over the same box (``ceil(samples ** (d / 4))`` Sobol points in d dimensions: the PID's points per
axis; the same stage A and stage B, each sub-family's stage-B population also seeded with the designs
of the families it is a limit of, projected on it), and the reported designs are the best over the
families. A gain of a reported design that sits on a finite edge of the box (within
:data:`EDGE_RTOL` of its log range, e.g. Kp at its maximum) is listed in :attr:`PIDSearch.at_edge`:
an optimum on the edge of its search box is a finding about the box, not a result.

Everything is deterministic for a given seed (no other randomness).
"""

from dataclasses import dataclass
from typing import NamedTuple
import warnings

import control
import numpy as np
import scipy.linalg
from scipy.optimize import differential_evolution, minimize
from scipy.stats import qmc

from ..robust.lti import STABILITY_TOL, stability_class
from .timeresp import simulate

#: Names of the searched parameters, in the order of the search vector.
GAIN_NAMES = ("kp", "ki", "kd", "N")
#: Their labels and units in evidence.
GAIN_LABELS = {"kp": "Kp", "ki": "Ki", "kd": "Kd", "N": "N"}
GAIN_UNITS = {"kp": "N m/rad", "ki": "N m/(rad s)", "kd": "N m s/rad", "N": "rad/s"}
#: A gain within this fraction of its log range of an edge of the box sits on that edge.
EDGE_RTOL = 1e-3


class Family(NamedTuple):
    """A family of controllers searched: ``free`` indexes the gains (of :data:`GAIN_NAMES`) searched in
    log space over the box; the others are held at exactly 0."""

    name: str
    free: tuple


#: The families searched, in this order: the PID over the whole box, then the limits its lower edges
#: of Ki and Kd approach (Ki = 0: a PD; Kd = 0: a PI, with N = 0 since the filter then does nothing;
#: Ki = Kd = 0: a P).
FAMILIES = (Family("PID", (0, 1, 2, 3)), Family("PD", (0, 2, 3)), Family("PI", (0, 1)), Family("P", (0,)))
#: The families each family is a limit of: their designs, projected, seed its stage B.
PARENTS = {"PID": (), "PD": ("PID",), "PI": ("PID",), "P": ("PID", "PD", "PI")}
#: Tiers of the stage-B cost: ITAE (< TIER_TORQUE) for a stabilising PID within the budget,
#: TIER_TORQUE (1 + log(peak / budget)) outside it, TIER_UNSTABLE (2 + abscissa) when not stabilising.
TIER_TORQUE, TIER_UNSTABLE = 1e6, 1e12
#: Compass search of stage A: first and last step, as fractions of each log range.
STEP_FIRST, STEP_LAST = 1 / 8, 1 / 1024
#: Nelder-Mead: initial simplex edge (fraction of each log range) and end tolerance on it.
SIMPLEX_EDGE, SIMPLEX_TOL = 0.05, 1e-4
#: Stabilising points simulated per batch when ranking the seeds of stage B.
POOL_CHUNK = 256
#: Seeds closer than this (max over the unit-cube coordinates) count as one.
DISTINCT = 0.02
#: Relative rounding between two exact simulations of one loop (modal sum of the search, ZOH of
#: the final evaluation): the budget test of the final design allows it.
BUDGET_RTOL = 1e-9
#: A modal step response whose terms cancel by more than this (sum |terms| / theta_d) is
#: recomputed by the zero-order-hold recursion.
MODAL_CANCELLATION = 1e6


@dataclass(frozen=True)
class SearchBox:
    """Ranges of the search, [min, max] each (config ``pid.kp_min`` ... ``pid.filter_max``).

    Attributes
    ----------
    kp : (float, float)
        Kp [N m / rad].
    ki : (float, float)
        Ki [N m / (rad s)].
    kd : (float, float)
        Kd [N m s / rad].
    N : (float, float)
        Pole of the derivative filter [rad/s].
    """

    kp: tuple
    ki: tuple
    kd: tuple
    N: tuple

    def __post_init__(self):
        for name in GAIN_NAMES:
            lo, hi = getattr(self, name)
            if not (0 < lo < hi and np.isfinite(hi)):
                raise ValueError(f"SearchBox.{name}: expected 0 < min < max, got {(lo, hi)!r}")

    @classmethod
    def from_settings(cls, pid):
        """The box of the ``pid`` config section."""
        return cls(kp=(float(pid["kp_min"]), float(pid["kp_max"])), ki=(float(pid["ki_min"]), float(pid["ki_max"])),
                   kd=(float(pid["kd_min"]), float(pid["kd_max"])),
                   N=(float(pid["filter_min"]), float(pid["filter_max"])))

    @property
    def log_lower(self):
        return np.log([getattr(self, n)[0] for n in GAIN_NAMES])

    @property
    def log_upper(self):
        return np.log([getattr(self, n)[1] for n in GAIN_NAMES])

    def gains(self, u, free=FAMILIES[0].free):
        """Gains (..., 4) of unit-cube points ``u`` (..., len(free)) (clipped to the cube): the gains
        indexed by ``free`` (see :class:`Family`) from log space over the box, the others exactly 0."""
        u = np.asarray(u, dtype=float)
        free = list(free)
        if u.shape[-1] != len(free):
            raise ValueError(f"SearchBox.gains: expected points with {len(free)} coordinates, got shape {u.shape}")
        lo, hi = self.log_lower[free], self.log_upper[free]
        g = np.zeros(u.shape[:-1] + (len(GAIN_NAMES),))
        bounds = np.array([getattr(self, GAIN_NAMES[i]) for i in free])     # exp(log(x)) may round past x
        g[..., free] = np.clip(np.exp(lo + np.clip(u, 0.0, 1.0) * (hi - lo)), bounds[:, 0], bounds[:, 1])
        return g

    def edges(self, gains, rtol=EDGE_RTOL):
        """Which of ``gains`` (kp, ki, kd, N) sit on a finite edge of the box, within ``rtol`` of the log
        range: a tuple of (name, side), name in :data:`GAIN_NAMES`, side ``"min"`` or ``"max"``, e.g.
        ``(("kp", "max"),)``. A gain of exactly 0 is a limit searched in its own right (:data:`FAMILIES`),
        not an edge, and so is N when Kd = 0 (no derivative, no filter)."""
        g = np.asarray(gains, dtype=float)
        if g.shape != (len(GAIN_NAMES),):
            raise ValueError(f"SearchBox.edges: expected {len(GAIN_NAMES)} gains (kp, ki, kd, N), got shape {g.shape}")
        out = []
        for i, name in enumerate(GAIN_NAMES):
            if g[i] == 0 or (name == "N" and g[2] == 0):
                continue
            x, a, b = np.log(g[i]), self.log_lower[i], self.log_upper[i]
            if x - a <= rtol * (b - a):
                out.append((name, "min"))
            elif b - x <= rtol * (b - a):
                out.append((name, "max"))
        return tuple(out)

    def describe_edges(self, gains, rtol=EDGE_RTOL):
        """Evidence of :meth:`edges`, e.g.
        ``["Kp = 1e+04 at the edge of the searched box [0.001, 10000] N m/rad"]``."""
        g = dict(zip(GAIN_NAMES, np.asarray(gains, dtype=float)))
        return [f"{GAIN_LABELS[n]} = {g[n]:.4g} at the edge of the searched box "
                f"[{getattr(self, n)[0]:g}, {getattr(self, n)[1]:g}] {GAIN_UNITS[n]}"
                for n, _ in self.edges(gains, rtol)]

    def describe(self):
        """One-line statement of the ranges, e.g. for evidence."""
        return ", ".join(f"{GAIN_LABELS[n]} in [{getattr(self, n)[0]:g}, {getattr(self, n)[1]:g}] {GAIN_UNITS[n]}"
                         for n in GAIN_NAMES)


@dataclass(frozen=True)
class PIDDesign:
    """One PID and its step response on the tuning plant (evaluated on the final time grid).

    Attributes
    ----------
    kp, ki, kd, N : float
        Gains and derivative-filter pole of :func:`pid_loop`; exactly 0 for a gain its :attr:`family`
        holds at 0 (Ki of a PD; Kd and N of a PI).
    itae : float
        Integral of t |e(t)| over the horizon [rad s^2] (inf when the loop is not stable).
    peak_torque : float
        max |tau| over the grid [N m] (inf when the loop is not stable).
    stability : str
        :func:`~replication.robust.lti.stability_class` of the closed-loop poles.
    max_re_pole : float
        Largest real part of the closed-loop poles [1/s].
    """

    kp: float
    ki: float
    kd: float
    N: float
    itae: float
    peak_torque: float
    stability: str
    max_re_pole: float

    @property
    def gains(self):
        return (self.kp, self.ki, self.kd, self.N)

    @property
    def stable(self):
        return self.stability == "stable"

    @property
    def family(self):
        """Name of its :class:`Family`: ``"PID"``, ``"PD"`` (Ki = 0), ``"PI"`` (Kd = 0) or ``"P"``."""
        return {(False, False): "PID", (True, False): "PD", (False, True): "PI", (True, True): "P"}[
            (self.ki == 0, self.kd == 0)]


@dataclass(frozen=True)
class FamilySearch:
    """Record of the search of one :class:`Family` (see :func:`tune_pid`).

    Attributes
    ----------
    family : str
        :attr:`Family.name`.
    samples : int
        Sobol points classified in its log space.
    starts : int
        Its stage-A compass searches.
    n_stabilising_samples, n_stabilising_starts : int
        Sobol points and stage-A ends that stabilise.
    budget_design, unconstrained, least_torque : PIDDesign or None
        As in :class:`PIDSearch`, within the family.
    closest : PIDDesign
        Its least normalised spectral abscissa found.
    closest_abscissa : float
        That abscissa.
    """

    family: str
    samples: int
    starts: int
    n_stabilising_samples: int
    n_stabilising_starts: int
    budget_design: "PIDDesign | None"
    unconstrained: "PIDDesign | None"
    least_torque: "PIDDesign | None"
    closest: PIDDesign
    closest_abscissa: float

    @property
    def n_stabilising(self):
        return self.n_stabilising_samples + self.n_stabilising_starts


@dataclass(frozen=True)
class PIDSearch:
    """Result and record of :func:`tune_pid`.

    Attributes
    ----------
    budget_design : PIDDesign or None
        Minimum ITAE among the stabilising controllers found (every family) with peak |tau| <=
        ``budget``; None when no stabilising controller within the budget was found.
    unconstrained : PIDDesign or None
        Minimum ITAE among the stabilising controllers found, no budget; None when none was found.
    least_torque : PIDDesign or None
        The stabilising controller of least peak torque found (over every one simulated).
    closest : PIDDesign
        The least normalised spectral abscissa found (stage A, every family): the most stable
        controller found, or, when none stabilises, the least unstable one.
    budget : float
        Peak-torque budget [N m].
    box : SearchBox
        Ranges searched.
    samples : int
        Sobol points classified for the PID (the sub-families: see ``families``).
    starts : int
        Stage-A compass searches of the PID.
    seed : int
        Seed of the Sobol sequences.
    n_stabilising_samples : int
        Sobol points that stabilise, summed over the families.
    n_stabilising_starts : int
        Stage-A searches that end at a stabilising controller, summed over the families.
    families : tuple of FamilySearch
        The search of each of :data:`FAMILIES`, in that order.
    at_edge : tuple of (str, str, str)
        (design, gain, side) for each gain of ``budget_design`` (design ``"budget"``), ``unconstrained``
        and ``least_torque`` that sits on a finite edge of the box (:meth:`SearchBox.edges`), e.g.
        ``("unconstrained", "kp", "max")``: there the optimum is a finding about the box, not a result.
    """

    budget_design: "PIDDesign | None"
    unconstrained: "PIDDesign | None"
    least_torque: "PIDDesign | None"
    closest: PIDDesign
    budget: float
    box: SearchBox
    samples: int
    starts: int
    seed: int
    n_stabilising_samples: int
    n_stabilising_starts: int
    families: tuple
    at_edge: tuple

    @property
    def n_stabilising(self):
        """Stabilising controllers found: Sobol points and stage-A end points, every family."""
        return self.n_stabilising_samples + self.n_stabilising_starts

    @property
    def least_peak_torque(self):
        """Least peak torque among the stabilising controllers found [N m] (inf when none was found)."""
        return self.least_torque.peak_torque if self.least_torque is not None else np.inf

    def edges_of(self, design):
        """Gains of ``design`` (``"budget"``, ``"unconstrained"`` or ``"least_torque"``) on the box's edge,
        as in :attr:`at_edge`: a tuple of (gain, side)."""
        return tuple((g, side) for d, g, side in self.at_edge if d == design)

    def family(self, name):
        """The :class:`FamilySearch` of family ``name``."""
        for f in self.families:
            if f.family == name:
                return f
        raise KeyError(f"PIDSearch.family: expected one of {[f.family for f in self.families]}, got {name!r}")

    def record(self):
        """One-line statement of what was searched and found (for evidence)."""
        subs = [f for f in self.families if f.family != "PID"]
        held = {"PD": "Ki = 0", "PI": "Kd = 0 (so no filter, N = 0)", "P": "Ki = Kd = 0"}
        space = {"PD": "log(Kp, Kd, N)", "PI": "log(Kp, Ki)", "P": "log Kp"}
        limits = ("; and the limits its lower edges approach, searched with the gain at exactly 0: "
                  + ", ".join(f"{f.family} ({held.get(f.family, f.family)}: {f.samples} Sobol points in "
                              f"{space.get(f.family, 'log space')}, {f.starts} searches)" for f in subs)
                  if subs else "")
        by_family = (" (" + ", ".join(f"{f.family} {f.n_stabilising}" for f in self.families) + ")"
                     if self.families else "")
        found = (f"{self.n_stabilising} stabilising controllers found{by_family}, "
                 f"{self.n_stabilising_samples} of them Sobol points and {self.n_stabilising_starts} local-search "
                 f"ends; least peak torque among them {self.least_peak_torque:.3g} N m" if self.n_stabilising else
                 f"no stabilising PID found (nor PD, PI or P; the least unstable: {self.closest.family}, "
                 f"max Re p = {self.closest.max_re_pole:.3g} 1/s, {self.closest.stability})")
        return (f"search over {self.box.describe()}: {self.samples} Sobol points (seed {self.seed}) and "
                f"{self.starts} spectral-abscissa searches from the best of them{limits}; a loop counted stable "
                f"only if every pole has Re p < -{STABILITY_TOL:g} max(1, |p|); {found}")


# ------------------------------------------------------------------------------------------------
# The closed loop, batched over gain vectors
# ------------------------------------------------------------------------------------------------
class PlantData(NamedTuple):
    """Arrays of a strictly proper SISO-input plant tau -> [theta, ...] (``A``, input column ``b``,
    theta row ``c``, all output rows ``C``), extracted once for the many evaluations of a search."""

    A: np.ndarray
    b: np.ndarray
    c: np.ndarray
    C: np.ndarray


def plant_data(P_theta):
    """:class:`PlantData` of ``P_theta`` (returned as is when it already is one)."""
    if isinstance(P_theta, PlantData):
        return P_theta
    P = control.ss(P_theta)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (P.A, P.B, P.C, P.D))
    if B.shape[1] != 1:
        raise ValueError(f"pid: expected a plant with one input (tau), got {B.shape[1]}")
    if np.any(D != 0):
        raise ValueError("pid: expected a strictly proper plant (D = 0)")
    return PlantData(A, B[:, 0], C[0], C)


def loop_matrices(P_theta, gains):
    """State-space data of the closed loop theta_d -> [theta, tau] for each gain vector.

    States: the plant's, x_i = int e dt and x_f (theta low-passed by N / (s + N)), so that
    Kd s / (1 + s / N) theta = Kd N (theta - x_f). A term held at exactly 0 leaves its state with
    nothing to do (x_i when Ki = 0; x_f when Kd = 0 or N = 0, where Kd N s / (s + N) = 0): that state
    is decoupled here, with no input and the eigenvalue -1, so it stays 0 (the loop is the reduced
    one's plus an unreachable, unobservable pole at -1, which never raises the normalised spectral
    abscissa: that is >= -1 for every loop) and a batch may mix families. :func:`pid_loop` drops it.

    Parameters
    ----------
    P_theta : control.StateSpace or PlantData
        tau -> [theta, ...], strictly proper.
    gains : array_like
        (K, 4) or (4,): Kp, Ki, Kd, N.

    Returns
    -------
    (A, b, c_theta, c_tau, d_tau)
        Shapes (K, n, n), (K, n), (K, n), (K, n), (K,); n = plant order + 2.
    """
    Ap, bp, cp, _ = plant_data(P_theta)
    g = np.atleast_2d(np.asarray(gains, dtype=float))
    kp, ki, kd, N = g.T
    n, K = Ap.shape[0], g.shape[0]
    no_i, no_d = ki == 0, (kd == 0) | (N == 0)
    kdN = np.where(no_d, 0.0, kd * N)
    A = np.zeros((K, n + 2, n + 2))
    A[:, :n, :n] = Ap - (kp + kdN)[:, None, None] * np.outer(bp, cp)
    A[:, :n, n] = ki[:, None] * bp
    A[:, :n, n + 1] = kdN[:, None] * bp
    A[:, n, :n] = np.where(no_i[:, None], 0.0, -cp)
    A[:, n, n] = np.where(no_i, -1.0, 0.0)
    A[:, n + 1, :n] = np.where(no_d[:, None], 0.0, N[:, None] * cp)
    A[:, n + 1, n + 1] = np.where(no_d, -1.0, -N)
    b = np.zeros((K, n + 2))
    b[:, :n] = kp[:, None] * bp
    b[:, n] = np.where(no_i, 0.0, 1.0)
    c_th = np.zeros((K, n + 2))
    c_th[:, :n] = cp
    c_tau = np.zeros((K, n + 2))
    c_tau[:, :n] = -(kp + kdN)[:, None] * cp
    c_tau[:, n] = ki
    c_tau[:, n + 1] = kdN
    return A, b, c_th, c_tau, kp.copy()


def pid_loop(P_theta, kp, ki, kd, derivative_filter):
    """Closed loop theta_d -> [theta, ..., tau] of the PID around the SISO plant tau -> theta.

    Parameters
    ----------
    P_theta : control.StateSpace
        One input (tau), first output theta (other outputs, e.g. y(l), are carried along);
        strictly proper.
    kp, ki, kd : float
        Gains of tau = Kp e + Ki int e dt - Kd s / (1 + s / N) theta.
    derivative_filter : float
        N [rad/s].

    Notes
    -----
    A term held at exactly 0 has no state: Ki = 0 (a PD) drops x_i, Kd = 0 or N = 0 (no derivative)
    drops x_f, so the loop's poles are those of the controller that is actually there.
    """
    _, _, _, Cp = plant_data(P_theta)
    A, b, _, c_tau, d_tau = loop_matrices(P_theta, (kp, ki, kd, derivative_filter))
    n = Cp.shape[1]
    C = np.vstack([np.hstack([Cp, np.zeros((Cp.shape[0], 2))]), c_tau[0]])
    D = np.zeros((C.shape[0], 1))
    D[-1, 0] = d_tau[0]
    keep = list(range(n)) + ([n] if ki != 0 else []) + ([n + 1] if kd != 0 and derivative_filter != 0 else [])
    return control.ss(A[0][np.ix_(keep, keep)], b[0][keep, None], C[:, keep], D)


def spectral_abscissa(P_theta, gains):
    """Normalised spectral abscissa max_i Re p_i / max(1, |p_i|) of each closed loop (K,).

    It is < -STABILITY_TOL exactly when :func:`~replication.robust.lti.stability_class` of the poles
    is ``"stable"``.
    """
    p = np.linalg.eigvals(loop_matrices(P_theta, gains)[0])
    return np.max(p.real / np.maximum(1.0, np.abs(p)), axis=-1)


def _zoh_steps(A, b, C, d, theta_d, t):
    """Outputs (K, q, nt) of the steps by the exact zero-order-hold recursion, by doubling."""
    K, n = b.shape
    E = np.zeros((K, n + 1, n + 1))
    E[:, :n, :n], E[:, :n, n] = A, b
    E = scipy.linalg.expm(E * (t[1] - t[0]))
    P, S = E[:, :n, :n], E[:, :n, n] * theta_d
    X = np.zeros((K, 1, n))                                  # x(t_0) = 0
    with np.errstate(over="ignore", invalid="ignore"):
        while X.shape[1] < t.size:                           # x_{k+m} = P^m x_k + S_m
            X = np.concatenate([X, np.matmul(X, np.swapaxes(P, 1, 2)) + S[:, None, :]], axis=1)
            S = np.einsum("kij,kj->ki", P, S) + S
            P = np.matmul(P, P)
    return np.swapaxes(np.matmul(X[:, :t.size], np.swapaxes(C, 1, 2)), 1, 2) + (d * theta_d)[:, :, None]


def _exp_grid(lam, t):
    """e^{lambda t_k} (K, n, nt) on the uniform grid t, as powers of e^{lambda dt} (a running product:
    relative rounding about k eps at sample k, against the cost of nt complex exponentials)."""
    z = np.empty(lam.shape + (t.size,), dtype=complex)
    z[..., 0] = np.exp(lam * t[0])
    if t.size > 1:
        z[..., 1:] = np.exp(lam * (t[1] - t[0]))[..., None]
        np.cumprod(z, axis=-1, out=z)
    return z


def step_batch(P_theta, gains, theta_d, t):
    """theta(t) and tau(t) of the step to ``theta_d`` for each gain vector, and the stability test.

    The response of a stable loop is the exact modal sum x(t) = V diag((e^{lambda t} - 1) / lambda)
    V^-1 b theta_d (the loop is never defective to working precision where that sum cancels
    less than :data:`MODAL_CANCELLATION`; elsewhere the zero-order-hold recursion, also exact for a
    step, is used). Loops that are not stable get inf.

    Returns
    -------
    (theta, tau, abscissa)
        (K, nt), (K, nt) and the normalised spectral abscissa (K,).
    """
    t = np.asarray(t, dtype=float)
    if t.size > 1 and not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-9, atol=0):
        raise ValueError("step_batch: expected a uniform time grid")
    A, b, c_th, c_tau, d_tau = loop_matrices(P_theta, gains)
    K = b.shape[0]
    lam, V = np.linalg.eig(A)
    absc = np.max(lam.real / np.maximum(1.0, np.abs(lam)), axis=-1)
    theta = np.full((K, t.size), np.inf)
    tau = np.full((K, t.size), np.inf)
    ok = absc < -STABILITY_TOL
    if not np.any(ok):
        return theta, tau, absc
    C = np.stack([c_th[ok], c_tau[ok]], axis=1)             # (k, 2, n)
    d = np.stack([np.zeros(int(ok.sum())), d_tau[ok]], axis=1)
    with np.errstate(all="ignore"):
        try:
            z = np.linalg.solve(V[ok], b[ok][:, :, None].astype(complex))[:, :, 0] * theta_d
        except np.linalg.LinAlgError:
            z = np.full(V[ok].shape[:2], np.nan, dtype=complex)
        W = np.matmul(C.astype(complex), V[ok]) * (z / lam[ok])[:, None, :]
        Y = np.matmul(W, _exp_grid(lam[ok], t) - 1.0).real + (d * theta_d)[:, :, None]
        cancel = np.abs(W).sum(axis=-1).max(axis=-1) / abs(theta_d)
    redo = ~np.isfinite(cancel) | (cancel > MODAL_CANCELLATION) | ~np.all(np.isfinite(Y), axis=(1, 2))
    if np.any(redo):
        Ar, br = A[ok][redo], b[ok][redo]
        Y[redo] = _zoh_steps(Ar, br, C[redo], d[redo], theta_d, t)
    theta[ok], tau[ok] = Y[:, 0], Y[:, 1]
    return theta, tau, absc


def itae_and_torque(P_theta, gains, theta_d, t):
    """ITAE of the angle, peak |tau|, stability and outputs of :func:`pid_loop` for a step to ``theta_d``.

    Parameters
    ----------
    gains : (kp, ki, kd, N)

    Returns
    -------
    (itae, peak, stable, y)
        ``stable``: :func:`~replication.robust.lti.stability_class` of the poles is ``"stable"``;
        otherwise inf, inf, False, None. ``y``: outputs of :func:`pid_loop` on ``t`` (ZOH, exact).
    """
    sys = pid_loop(P_theta, *gains)
    if stability_class(np.linalg.eigvals(sys.A)) != "stable":
        return np.inf, np.inf, False, None
    y = simulate(sys, t, np.full((1, t.size), theta_d))
    e = theta_d - y[0]
    return float(np.trapezoid(t * np.abs(e), t)), float(np.max(np.abs(y[-1]))), True, y


def evaluate_design(P_theta, gains, theta_d, t):
    """:class:`PIDDesign` of ``gains`` = (kp, ki, kd, N) on the grid ``t``."""
    g = tuple(float(x) for x in gains)
    poles = np.linalg.eigvals(pid_loop(P_theta, *g).A)
    itae, peak, _, _ = itae_and_torque(P_theta, g, theta_d, t)
    return PIDDesign(*g, itae=itae, peak_torque=peak, stability=stability_class(poles),
                     max_re_pole=float(np.max(poles.real)))


# ------------------------------------------------------------------------------------------------
# The search
# ------------------------------------------------------------------------------------------------
def sobol_starts(n, seed, dim=len(GAIN_NAMES)):
    """``n`` points of the scrambled Sobol sequence in [0, 1]^dim (seeded, deterministic)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)          # balance warning when n is no power of 2
        return qmc.Sobol(dim, scramble=True, seed=seed).random(n)


def compass_search(f, u0, iterations, below=-np.inf, step_first=STEP_FIRST, step_last=STEP_LAST):
    """Minimise ``f`` over [0, 1]^d from every row of ``u0`` at once (coordinate pattern search).

    Each iteration tries u +- h e_i for every start still active (one batched call of ``f``), moves
    to the best trial point if it improves, else halves h; a start stops when h < ``step_last``.

    Parameters
    ----------
    f : callable
        (m, d) -> (m,), batched.
    u0 : numpy.ndarray
        (S, d) starts.
    iterations : int
        Iterations at most.
    below : float
        Also return each path's first point with f < ``below``.

    Returns
    -------
    (u, fu, first, n_evaluations)
        End points and values; ``first``: (S, d), the first point of each path below ``below``
        (NaN where the path never got there).
    """
    u = np.array(u0, dtype=float)
    S, d = u.shape
    fu = f(u)
    first = np.where((fu < below)[:, None], u, np.nan)
    h = np.full(S, step_first)
    dirs = np.vstack([np.eye(d), -np.eye(d)])
    n_eval = S
    for _ in range(iterations):
        act = np.flatnonzero(h >= step_last)
        if act.size == 0:
            break
        trial = np.clip(u[act, None, :] + h[act, None, None] * dirs[None], 0.0, 1.0)
        ft = f(trial.reshape(-1, d)).reshape(act.size, 2 * d)
        n_eval += trial.shape[0] * trial.shape[1]
        j = np.argmin(ft, axis=1)
        best = ft[np.arange(act.size), j]
        better = best < fu[act]
        u[act[better]] = trial[better, j[better]]
        fu[act[better]] = best[better]
        h[act[~better]] /= 2.0
        new = np.isnan(first[:, 0]) & (fu < below)
        first[new] = u[new]
    return u, fu, first, n_eval


def tiered_cost(itae, peak, abscissa, budget):
    """Stage-B cost: ITAE within the budget, TIER_TORQUE (1 + log(peak / budget)) outside it, and
    TIER_UNSTABLE (2 + abscissa) when the loop is not stable (``budget`` = inf: no budget)."""
    itae, peak, abscissa = (np.asarray(x, dtype=float) for x in (itae, peak, abscissa))
    with np.errstate(all="ignore"):
        within = np.minimum(itae, TIER_TORQUE / 2)
        outside = TIER_TORQUE * (1.0 + np.log(peak / budget))
        stable = abscissa < -STABILITY_TOL
        return np.where(stable, np.where(peak <= budget, within, outside),
                        TIER_UNSTABLE * (2.0 + np.minimum(abscissa, 1.0)))


class _Objective:
    """Batched ITAE / peak-torque evaluation on one grid, remembering the least peak torque seen
    among stabilising PIDs."""

    def __init__(self, P_theta, box, theta_d, t, free=FAMILIES[0].free):
        self.P, self.box, self.theta_d, self.t = P_theta, box, theta_d, np.asarray(t, dtype=float)
        self.free = tuple(free)
        self.least_peak, self.least_u = np.inf, None

    def __call__(self, u):
        u = np.atleast_2d(u)
        theta, tau, absc = step_batch(self.P, self.box.gains(u, self.free), self.theta_d, self.t)
        with np.errstate(invalid="ignore"):
            itae = np.trapezoid(self.t * np.abs(self.theta_d - theta), self.t, axis=1)
            peak = np.max(np.abs(tau), axis=1)
        ok = np.isfinite(peak) & (absc < -STABILITY_TOL)
        if np.any(ok):
            k = np.flatnonzero(ok)[np.argmin(peak[ok])]
            if peak[k] < self.least_peak:
                self.least_peak, self.least_u = float(peak[k]), u[k].copy()
        return itae, peak, absc

    def cost(self, budget):
        """Scalar tiered cost of one point (for Nelder-Mead)."""
        def c(u):
            return float(tiered_cost(*self(u), budget)[0])
        return c


def _distinct_best(u, cost, k):
    """Up to ``k`` rows of ``u`` of least ``cost`` (finite), no two within :data:`DISTINCT`."""
    chosen = []
    for i in np.argsort(cost, kind="stable"):
        if not np.isfinite(cost[i]):
            break
        if all(np.max(np.abs(u[i] - u[j])) > DISTINCT for j in chosen):
            chosen.append(i)
        if len(chosen) == k:
            break
    return [u[i] for i in chosen]


def _nelder_mead(cost, u0, max_evaluations):
    d = u0.size
    simplex = [u0]
    for i in range(d):
        v = u0.copy()
        v[i] = v[i] + SIMPLEX_EDGE if v[i] + SIMPLEX_EDGE <= 1.0 else v[i] - SIMPLEX_EDGE
        simplex.append(v)
    r = minimize(cost, u0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * d,
                 options={"maxfev": int(max_evaluations), "xatol": SIMPLEX_TOL, "fatol": 1e-9,
                          "initial_simplex": np.array(simplex)})
    return np.clip(r.x, 0.0, 1.0), float(r.fun)


def family_samples(samples, dim):
    """Sobol points for a family searched in ``dim`` of the 4 log dimensions: ceil(samples ** (dim / 4)),
    the PID's points per axis."""
    return max(1, int(np.ceil(int(samples) ** (dim / len(GAIN_NAMES)) - 1e-9)))


class _FamilyRun(NamedTuple):
    """A family's :class:`FamilySearch` and the unit-cube points of its designs (to seed its limits)."""

    record: FamilySearch
    points: list


def _search_family(plant, box, family, theta_d, t, t_tune, budget, seeds, *, samples, starts, seed, population,
                   generations, local_evaluations):
    """Stages A and B of :func:`tune_pid` for one :class:`Family`; ``seeds``: (k, d) extra stage-B
    candidates in its unit cube (kept if they stabilise)."""
    free, d = family.free, len(family.free)

    def gains(u):
        return box.gains(u, free)

    def abscissa(u):
        return spectral_abscissa(plant, gains(u))

    # stage A: existence
    n_samples = family_samples(samples, d)
    u_s = sobol_starts(n_samples, seed, dim=d)
    a_s = abscissa(u_s)
    u0 = np.array(_distinct_best(u_s, a_s, int(starts)))
    n_iter = max(1, int(local_evaluations) // (2 * len(GAIN_NAMES)))
    uA, aA, entry, _ = compass_search(abscissa, u0, n_iter, below=-STABILITY_TOL)
    stab_s, stab_A = a_s < -STABILITY_TOL, aA < -STABILITY_TOL
    k_best = int(np.argmin(aA))
    closest = evaluate_design(plant, gains(uA[k_best]), theta_d, t)
    record = dict(family=family.name, samples=n_samples, starts=int(u0.shape[0]),
                  n_stabilising_samples=int(stab_s.sum()), n_stabilising_starts=int(stab_A.sum()),
                  closest=closest, closest_abscissa=float(aA[k_best]))
    seeds = np.asarray(seeds, dtype=float).reshape(-1, d)
    if len(seeds):
        seeds = seeds[abscissa(seeds) < -STABILITY_TOL]
    pool = np.vstack([u_s[stab_s], uA[stab_A], entry[stab_A], seeds])
    if not len(pool):
        return _FamilyRun(FamilySearch(budget_design=None, unconstrained=None, least_torque=None, **record), [])

    # stage B: performance, from the stabilising points found
    coarse = _Objective(plant, box, theta_d, t_tune, free)
    fine = _Objective(plant, box, theta_d, t, free)
    pool_eval = [np.concatenate(x) for x in zip(*(coarse(pool[k:k + POOL_CHUNK])
                                                   for k in range(0, len(pool), POOL_CHUNK)))]
    designs, points = {}, []
    for name, b in (("budget", float(budget)), ("unconstrained", np.inf)):
        init = _distinct_best(pool, tiered_cost(*pool_eval, b), max(5, int(population)))
        if len(init) < 5:                        # differential evolution needs 5 members: the next most stable
            spare = np.vstack([uA[np.argsort(aA, kind="stable")], u_s[np.argsort(a_s, kind="stable")]])
            init += list(spare[:5 - len(init)])
        if len(init) < 5:                        # fewer than 5 samples in all: more of a Sobol sequence
            init += list(sobol_starts(8, seed, dim=d)[:5 - len(init)])
        init = np.array(init)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            r = differential_evolution(lambda U: tiered_cost(*coarse(U.T), b), [(0.0, 1.0)] * d,
                                       init=init, maxiter=int(generations), rng=np.random.default_rng(seed),
                                       vectorized=True, updating="deferred", polish=False)
        start = np.clip(np.atleast_1d(r.x), 0.0, 1.0)
        if len(seeds):                           # the polish starts from the best of DE's and the seeds, on t:
            cand = np.vstack([start, seeds])     # a limit is never reported worse than its parents' projections
            start = cand[int(np.argmin(tiered_cost(*fine(cand), b)))]
        u_pol, c_pol = _nelder_mead(fine.cost(b), start, int(local_evaluations))
        dsg = evaluate_design(plant, gains(u_pol), theta_d, t)
        designs[name] = dsg if dsg.stable and dsg.peak_torque <= b * (1 + BUDGET_RTOL) else None
        points.append(u_pol)
    # least peak torque among the stabilising controllers simulated (on either grid), evaluated on t
    candidates = [x for x in designs.values() if x is not None]
    for obj in (coarse, fine):
        if obj.least_u is not None:
            dsg = evaluate_design(plant, gains(obj.least_u), theta_d, t)
            if dsg.stable:
                candidates.append(dsg)
                points.append(obj.least_u)
    least = min(candidates, key=lambda x: x.peak_torque) if candidates else None
    return _FamilyRun(FamilySearch(budget_design=designs["budget"], unconstrained=designs["unconstrained"],
                                   least_torque=least, **record), points)


def _project(points, parent, child):
    """Unit-cube points of family ``parent`` on the sub-family ``child`` (its free gains a subset)."""
    cols = [parent.free.index(i) for i in child.free]
    return [np.asarray(u, dtype=float)[cols] for u in points]


def _best(designs, key, order):
    """The design of least ``key`` among ``designs`` (None skipped); on a tie the simpler family
    (fewer free gains, then ``order``)."""
    found = [(key(x), len(f.free), k, x) for k, (f, x) in enumerate(zip(order, designs)) if x is not None]
    return min(found, key=lambda e: e[:3])[3] if found else None


def tune_pid(P_theta, theta_d, t, budget, box, *, samples=16384, starts=32, seed=2026, population=40,
             generations=150, local_evaluations=400, tuning_samples=401):
    """Whether a stabilising PID exists in ``box``, and the minimum-ITAE PIDs with and without the budget.

    Every family of :data:`FAMILIES` is searched (the PID over the box; the PD, PI and P with the
    missing gains exactly 0), and the reported designs are the best over them.

    Parameters
    ----------
    P_theta : control.StateSpace
        tau -> [theta, ...] (see :func:`pid_loop`).
    theta_d : float
        Step [rad].
    t : numpy.ndarray
        Uniform time grid of the final polish and evaluation [s].
    budget : float
        Peak torque allowed [N m] for the budget design.
    box : SearchBox
        Ranges of Kp, Ki, Kd, N.
    samples : int
        Points of the scrambled Sobol sequence over the box whose closed loops are classified
        (config ``pid.samples``); a sub-family of d free gains classifies :func:`family_samples` points.
    starts : int
        Stage-A compass searches of the least spectral abscissa, from the distinct samples of least
        abscissa (config ``pid.starts``), per family.
    seed : int
        Seed of the Sobol sequences and of the differential evolution (config ``pid.seed``).
    population : int
        Stage-B differential-evolution population: the best distinct stabilising points found in
        stage A (config ``pid.population``).
    generations : int
        Its generations at most (config ``pid.generations``).
    local_evaluations : int
        Objective evaluations of each local search: the Nelder-Mead polish on ``t`` of each design;
        stage A's compass search makes at most local_evaluations / 8 iterations
        (config ``pid.local_evaluations``).
    tuning_samples : int
        Samples of each differential-evolution simulation over ``t``'s span
        (config ``pid.tuning_samples``).

    Returns
    -------
    PIDSearch
    """
    t = np.asarray(t, dtype=float)
    t_tune = np.linspace(t[0], t[-1], int(tuning_samples))
    plant = plant_data(P_theta)
    rng_seed = int(seed)
    settings = dict(samples=int(samples), starts=int(starts), seed=rng_seed, population=int(population),
                    generations=int(generations), local_evaluations=int(local_evaluations))
    runs = {}
    for fam in FAMILIES:
        parents = {f.name: f for f in FAMILIES}
        seeds = [u for p in PARENTS[fam.name] for u in _project(runs[p].points, parents[p], fam)]
        runs[fam.name] = _search_family(plant, box, fam, theta_d, t, t_tune, float(budget), seeds, **settings)
    fams = tuple(runs[f.name].record for f in FAMILIES)
    budget_design = _best([f.budget_design for f in fams], lambda x: x.itae, FAMILIES)
    unconstrained = _best([f.unconstrained for f in fams], lambda x: x.itae, FAMILIES)
    least = _best([f.least_torque for f in fams], lambda x: x.peak_torque, FAMILIES)
    closest = min(fams, key=lambda f: f.closest_abscissa).closest
    at_edge = tuple((name, g, side) for name, x in (("budget", budget_design), ("unconstrained", unconstrained),
                                                    ("least_torque", least)) if x is not None
                    for g, side in box.edges(x.gains))
    pid_run = runs[FAMILIES[0].name].record
    return PIDSearch(budget_design, unconstrained, least, closest, budget=float(budget), box=box,
                     samples=pid_run.samples, starts=pid_run.starts, seed=rng_seed,
                     n_stabilising_samples=sum(f.n_stabilising_samples for f in fams),
                     n_stabilising_starts=sum(f.n_stabilising_starts for f in fams), families=fams, at_edge=at_edge)


def total_variation_excess(y):
    """Oscillation measure: total variation beyond the net change, sum |dy| - |y_end - y_0|."""
    y = np.asarray(y, dtype=float)
    return float(np.sum(np.abs(np.diff(y))) - abs(y[-1] - y[0]))
