"""Uncertain real parameters, matrices and systems as linear fractional transformations
(MATLAB's ``ureal``, ``umat``, ``uss``, ``tf`` with uncertain coefficients).

An uncertain object is the upper LFT ``F_u(M, Delta)``: M is a state space with inputs
[w; u] and outputs [z; y], closed by w = Delta z with

    Delta = diag(delta_1 I_k1, ..., delta_p I_kp),   delta_i in [-1, 1],

one repeated real scalar per named parameter. A parameter ``a`` with range [lo, hi] is
``a = c + h delta`` (c = (lo + hi) / 2, h = (hi - lo) / 2), so delta = 0 is the centre of
the range and |delta| <= 1 the declared range: margins of :func:`replication.robust.robstab`
are in these units. The object's ``blocks`` list (name, repeat count) in the order of the
Delta channels; :meth:`Uncertain.lft` returns (M, blk) in :func:`replication.robust.mussv`'s
convention (``[-k, 0]`` per parameter).

Every object also keeps how it was built, so :meth:`Uncertain.sample` substitutes numbers
into the original expression (python-control and numpy arithmetic), independently of the
LFT: tests use it to verify the LFT.

Arithmetic: ``+ - *`` (``*`` is matrix/series product), ``/`` by an invertible uncertain
object (``a / b = a b^-1``), ``**`` with integer exponents, ``@``; :func:`utf`,
:func:`uss`, :func:`feedback`, :func:`series`, :func:`parallel`, :func:`append`,
:func:`hstack`, :func:`vstack`, indexing ``U[i, j]``. After each operation the LFT is
reduced block by block (1-D Kalman decompositions of each Delta block and of the states),
which removes repetitions a parameter does not need; :attr:`Uncertain.repetitions` reports
what is left.
"""

from dataclasses import dataclass, field
from numbers import Number

import control
import numpy as np
import scipy.linalg

from .lti import ssdata

#: Relative tolerance of the rank decisions of the LFT reduction.
REDUCTION_TOL = 1e-11
#: The LFT reduction balances states and Delta channels first when their balancing scalings
#: spread by this factor or more (see ``_balance``).
BALANCE_RATIO = 2.0 ** 10


class UncertainError(ValueError):
    """A malformed uncertain object or operation (bad range, unknown name, ill-posed LFT)."""


@dataclass(frozen=True)
class RealParameter:
    """One real uncertain parameter.

    Attributes
    ----------
    name : str
    nominal : float
        Nominal value (what :attr:`Uncertain.nominal` substitutes).
    lower, upper : float
        The declared range, lower < upper.
    """

    name: str
    nominal: float
    lower: float
    upper: float

    @property
    def center(self):
        """Value at delta = 0."""
        return 0.5 * (self.lower + self.upper)

    @property
    def half_width(self):
        """Value change per unit of delta."""
        return 0.5 * (self.upper - self.lower)

    def value(self, delta):
        """Parameter value at normalised ``delta`` (delta in [-1, 1] spans the range)."""
        return self.center + self.half_width * np.asarray(delta, dtype=float)

    def delta(self, value):
        """Normalised delta of a parameter value."""
        return (np.asarray(value, dtype=float) - self.center) / self.half_width


def ureal(name, nominal, *, percent=None, plusminus=None, range=None):
    """A real uncertain parameter, like MATLAB's ``ureal``.

    Parameters
    ----------
    name : str
        Identifier (used by ``sample`` and in the block structure).
    nominal : float
    percent : float, optional
        Range nominal * (1 -+ percent / 100) (percent > 0; nominal != 0).
    plusminus : float or (float, float), optional
        Range nominal - d, nominal + d (or nominal - d1, nominal + d2); d > 0.
    range : (float, float), optional
        Range (lo, hi) with lo <= nominal <= hi and lo < hi.

    Exactly one of ``percent``, ``plusminus``, ``range`` is given.

    Returns
    -------
    Uncertain
        The 1 x 1 static uncertain object ``c + h delta``.

    Raises
    ------
    UncertainError
        If the range is zero-width or inverted, the nominal is outside it, or not exactly one
        range keyword is given.
    """
    if not isinstance(name, str) or not name.isidentifier():
        raise UncertainError(f"ureal name: expected an identifier, got {name!r}")
    nominal = float(nominal)
    given = [k for k, v in (("percent", percent), ("plusminus", plusminus), ("range", range)) if v is not None]
    if len(given) != 1:
        raise UncertainError(f"ureal {name!r}: expected exactly one of percent, plusminus, range; got "
                             f"{', '.join(given) or 'none'}")
    if percent is not None:
        if not float(percent) > 0:
            raise UncertainError(f"ureal {name!r} percent: expected > 0, got {percent!r}")
        d = abs(nominal) * float(percent) / 100.0
        lo, hi = nominal - d, nominal + d
    elif plusminus is not None:
        d = np.atleast_1d(np.asarray(plusminus, dtype=float))
        if d.size == 1:
            d = np.r_[d, d]
        if d.size != 2 or np.any(d < 0):
            raise UncertainError(f"ureal {name!r} plusminus: expected d >= 0 or (d1, d2) >= 0, got {plusminus!r}")
        lo, hi = nominal - d[0], nominal + d[1]
    else:
        r = np.asarray(range, dtype=float).ravel()
        if r.size != 2:
            raise UncertainError(f"ureal {name!r} range: expected (lo, hi), got {range!r}")
        lo, hi = float(r[0]), float(r[1])
        if not hi > lo:
            raise UncertainError(f"ureal {name!r}: expected a range lo < hi, got ({lo:g}, {hi:g}) (zero-width or "
                                 "inverted)")
        if not lo <= nominal <= hi:
            raise UncertainError(f"ureal {name!r}: expected lo <= nominal <= hi, got range ({lo:g}, {hi:g}) "
                                 f"and nominal {nominal:g}")
    if not (np.isfinite(lo) and np.isfinite(hi)) or not hi > lo:
        raise UncertainError(f"ureal {name!r}: expected a range lo < hi, got ({lo:g}, {hi:g}) (zero-width or "
                             "inverted)")
    p = RealParameter(name, nominal, float(lo), float(hi))
    c, h = p.center, p.half_width
    # y = c u + h w, z = u, w = delta z
    M = _SS(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((2, 0)), np.array([[0.0, 1.0], [h, c]]))
    return Uncertain(M, ((name, 1),), {name: p}, lambda v, _n=name: np.array([[float(v[_n])]]))


# ---------------------------------------------------------------------------------------------
# plain state-space arrays (inputs [w; u], outputs [z; y])

@dataclass(frozen=True)
class _SS:
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray

    @property
    def n(self):
        return self.a.shape[0]


def _blockdiag(*mats):
    rows = sum(m.shape[0] for m in mats)
    cols = sum(m.shape[1] for m in mats)
    out = np.zeros((rows, cols))
    r = c = 0
    for m in mats:
        out[r:r + m.shape[0], c:c + m.shape[1]] = m
        r += m.shape[0]
        c += m.shape[1]
    return out


def _static(x):
    """A numeric constant as a 2-D float array."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    if arr.ndim == 1:
        arr = arr.reshape(1, -1)
    if arr.ndim != 2:
        raise UncertainError(f"expected a scalar, vector or matrix, got shape {arr.shape}")
    return arr


@dataclass(frozen=True, eq=False)
class Uncertain:
    """An uncertain matrix or system ``F_u(M, Delta)`` (see the module docstring).

    Attributes
    ----------
    M : _SS
        Realisation with inputs [w; u], outputs [z; y] (w, z the Delta channels).
    blocks : tuple of (str, int)
        Parameter name and repeat count of each Delta block, in channel order.
    parameters : dict
        Name -> :class:`RealParameter`.
    """

    M: _SS
    blocks: tuple
    parameters: dict
    _direct: object = field(repr=False)

    __array_ufunc__ = None          # numpy arrays defer to our reflected operators (ndarray * U)

    # -- shape ------------------------------------------------------------------------------
    @property
    def nw(self):
        """Number of Delta channels (sum of repeat counts)."""
        return sum(k for _, k in self.blocks)

    @property
    def ninputs(self):
        return self.M.d.shape[1] - self.nw

    @property
    def noutputs(self):
        return self.M.d.shape[0] - self.nw

    @property
    def shape(self):
        return (self.noutputs, self.ninputs)

    @property
    def nstates(self):
        return self.M.n

    @property
    def is_static(self):
        """True for an uncertain matrix (no states)."""
        return self.M.n == 0 and not getattr(self._direct, "dynamic", False)

    @property
    def repetitions(self):
        """Repeat count of each parameter in the LFT (dict name -> count)."""
        return dict(self.blocks)

    def __repr__(self):
        reps = ", ".join(f"{n} x{k}" for n, k in self.blocks) or "none"
        kind = "matrix" if self.is_static else f"system, {self.nstates} states"
        return f"<Uncertain {kind} {self.noutputs}x{self.ninputs}; parameters: {reps}>"

    # -- evaluation ---------------------------------------------------------------------------
    def lft(self):
        """(M, blk): M as a python-control StateSpace (inputs [w; u], outputs [z; y]) and the
        block structure in :func:`replication.robust.mussv`'s convention (``[-k, 0]`` per
        parameter, in :attr:`blocks` order)."""
        blk = [[-k, 0] for _, k in self.blocks]
        return control.ss(self.M.a, self.M.b, self.M.c, self.M.d), blk

    def _deltas(self, values, normalised):
        unknown = sorted(set(values) - set(self.parameters))
        if unknown:
            raise UncertainError(f"sample: unknown parameter(s) {', '.join(map(repr, unknown))}; expected "
                                 f"names among {sorted(self.parameters)}")
        out = {}
        for name, p in self.parameters.items():
            v = values.get(name, 0.0 if normalised else p.nominal)
            out[name] = float(v) if normalised else float(p.delta(v))
        return out

    def evaluate_lft(self, deltas):
        """The LFT closed at normalised ``deltas`` (dict name -> delta; missing = 0, the centre).

        This is the LFT arithmetic (used by the robust-stability search); :meth:`sample`
        substitutes into the original expression instead.

        Returns
        -------
        control.StateSpace or numpy.ndarray
        """
        d = self._deltas(deltas, normalised=True)
        a, b, c, dd = _close_delta(self.M, self._delta_vector(d), self.nw)
        if self.is_static:
            return dd
        return control.ss(a, b, c, dd)

    def _delta_vector(self, deltas):
        return np.concatenate([np.full(k, deltas[name]) for name, k in self.blocks]) if self.blocks else np.zeros(0)

    def sample(self, values=None, n=None, *, seed=None):
        """Substitute parameter values into the original expression.

        Parameters
        ----------
        values : dict, optional
            Name -> value in the parameter's units; missing parameters take their nominal value.
        n : int, optional
            Instead of ``values``: ``n`` draws, each parameter uniform on its range.
        seed : int, optional
            Seed of the draws.

        Returns
        -------
        control.StateSpace or numpy.ndarray, or (list, list of dict) when ``n`` is given
            The system (or matrix) at the values; with ``n``, the samples and their values.

        Raises
        ------
        UncertainError
            For a name that is not a parameter of this object.
        """
        if isinstance(values, (int, np.integer)) and n is None:
            values, n = None, int(values)
        if n is not None:
            rng = np.random.default_rng(seed)
            draws = [{k: float(rng.uniform(p.lower, p.upper)) for k, p in self.parameters.items()}
                     for _ in range(int(n))]
            return [self.sample(v) for v in draws], draws
        values = dict(values or {})
        unknown = sorted(set(values) - set(self.parameters))
        if unknown:
            raise UncertainError(f"sample: unknown parameter(s) {', '.join(map(repr, unknown))}; expected "
                                 f"names among {sorted(self.parameters)}")
        full = {k: float(values.get(k, p.nominal)) for k, p in self.parameters.items()}
        return self._direct(full)

    @property
    def nominal(self):
        """The object at every parameter's nominal value (by substitution)."""
        return self.sample({})

    # -- arithmetic -------------------------------------------------------------------------
    def __add__(self, other):
        return parallel(self, other)

    def __radd__(self, other):
        return parallel(other, self)

    def __neg__(self):
        return _scale_out(self, -1.0)

    def __sub__(self, other):
        return parallel(self, -as_uncertain(other))

    def __rsub__(self, other):
        return parallel(other, -self)

    def __mul__(self, other):
        return _times(self, other)

    def __rmul__(self, other):
        return _times(other, self)

    def __matmul__(self, other):
        return series(other, self)

    def __rmatmul__(self, other):
        return series(self, other)

    def __truediv__(self, other):
        return _times(self, inv(other))

    def __rtruediv__(self, other):
        return _times(other, inv(self))

    def __pow__(self, k):
        if int(k) != k:
            raise UncertainError(f"power: expected an integer exponent, got {k!r}")
        k = int(k)
        if self.shape[0] != self.shape[1]:
            raise UncertainError(f"power: expected a square object, got {self.shape}")
        if k == 0:
            return as_uncertain(np.eye(self.shape[0]))
        base = self if k > 0 else inv(self)
        out = base
        for _ in range(abs(k) - 1):
            out = _times(out, base)
        return out

    def __getitem__(self, key):
        if not isinstance(key, tuple) or len(key) != 2:
            raise UncertainError("indexing: expected U[rows, cols]")
        rows = np.arange(self.noutputs)[key[0]]
        cols = np.arange(self.ninputs)[key[1]]
        rows, cols = np.atleast_1d(rows), np.atleast_1d(cols)
        L = np.eye(self.noutputs)[rows]
        R = np.eye(self.ninputs)[:, cols]
        return _transform(self, L, R, lambda x, r=rows, c=cols: _index_direct(x, r, c))


def _index_direct(x, rows, cols):
    if isinstance(x, np.ndarray):
        return x[np.ix_(rows, cols)]
    return control.ss(x.A, x.B[:, cols], x.C[rows], x.D[np.ix_(rows, cols)])


# ---------------------------------------------------------------------------------------------
# conversion

def _direct_const(value):
    def f(_v, _x=value):
        return _x
    return f


def as_uncertain(x):
    """A number, array, python-control LTI system or :class:`Uncertain` as an :class:`Uncertain`."""
    if isinstance(x, Uncertain):
        return x
    if isinstance(x, control.LTI):
        if not x.isctime():
            raise UncertainError("expected a continuous-time system")
        A, B, C, D = ssdata(x)
        sys = control.ss(A, B, C, D)
        f = _direct_const(sys)
        f.dynamic = True
        return Uncertain(_SS(A, B, C, D), (), {}, f)
    if isinstance(x, (Number, np.ndarray, list, tuple)):
        arr = _static(x)
        return Uncertain(_SS(np.zeros((0, 0)), np.zeros((0, arr.shape[1])), np.zeros((arr.shape[0], 0)), arr),
                         (), {}, _direct_const(arr))
    raise UncertainError(f"expected a number, array, LTI system or uncertain object, got {type(x).__name__}")


def _merge_parameters(*objs):
    out = {}
    for o in objs:
        for k, p in o.parameters.items():
            if k in out and out[k] != p:
                raise UncertainError(f"parameter {k!r} is declared twice with different ranges or nominals: "
                                     f"{out[k]} and {p}")
            out[k] = p
    return out


def _is_dynamic(*objs):
    return any(not o.is_static for o in objs)


# direct (substitution) arithmetic on numpy arrays and python-control systems
def _dss(x):
    return x if isinstance(x, control.StateSpace) else control.ss(np.zeros((0, 0)), np.zeros((0, x.shape[1])),
                                                                   np.zeros((x.shape[0], 0)), x)


def _d_add(x, y):
    if isinstance(x, np.ndarray) and isinstance(y, np.ndarray):
        return x + y
    return _dss(x) + _dss(y)


def _d_mul(x, y):
    """x times y (series: y first)."""
    if isinstance(x, np.ndarray) and isinstance(y, np.ndarray):
        return x @ y
    return _dss(x) * _dss(y)


def _d_inv(x):
    if isinstance(x, np.ndarray):
        if x.shape[0] != x.shape[1] or np.linalg.matrix_rank(x) < x.shape[0]:
            raise UncertainError(f"inverse: singular matrix at the sampled values:\n{x}")
        return np.linalg.inv(x)
    if x.ninputs == 1 and x.noutputs == 1:
        t = control.tf(x)
        return control.ss(1 / t)
    A, B, C, D = ssdata(x)
    Di = np.linalg.inv(D)
    return control.ss(A - B @ Di @ C, B @ Di, -Di @ C, Di)


# ---------------------------------------------------------------------------------------------
# the one interconnection primitive

def _connect(parts, G, F, H, direct, loop=False):
    """Interconnect ``parts``: their inputs are ``in = F out + G ext``, the new outputs ``H out``.

    ``in`` and ``out`` stack the parts' external inputs and outputs (Delta channels excluded),
    ``ext`` the new external inputs. The Delta channels of all parts are kept (then merged by
    name and reduced). ``loop``: ``F`` closes a loop (feedback), whose I - D_zw Delta may be
    singular in the box although the parts' are not (series, parallel and stacking keep the
    parts' D_zw block triangular, so their well-posedness is the parts').
    """
    Ms = [p.M for p in parts]
    nws = [p.nw for p in parts]
    nus = [p.ninputs for p in parts]
    nys = [p.noutputs for p in parts]
    A = _blockdiag(*[m.a for m in Ms])
    Bw = _blockdiag(*[m.b[:, :k] for m, k in zip(Ms, nws)])
    Bu = _blockdiag(*[m.b[:, k:] for m, k in zip(Ms, nws)])
    Cz = _blockdiag(*[m.c[:k] for m, k in zip(Ms, nws)])
    Cy = _blockdiag(*[m.c[k:] for m, k in zip(Ms, nws)])
    Dzw = _blockdiag(*[m.d[:k, :k] for m, k in zip(Ms, nws)])
    Dzu = _blockdiag(*[m.d[:k, k:] for m, k in zip(Ms, nws)])
    Dyw = _blockdiag(*[m.d[k:, :k] for m, k in zip(Ms, nws)])
    Dyu = _blockdiag(*[m.d[k:, k:] for m, k in zip(Ms, nws)])
    nu, ny = sum(nus), sum(nys)
    F = np.zeros((nu, ny)) if F is None else np.asarray(F, dtype=float)
    G = np.asarray(G, dtype=float)
    H = np.asarray(H, dtype=float)
    N = Dyu @ F
    if not loop:
        # series and stacking: D F is nilpotent (no signal returns to a part), so (I - D F)^-1 is the
        # finite sum I + N + N^2 + ..., exact; cond(I - N) says nothing here (it is 1e16 for a series
        # of gains 1e8, which the old cond test refused as 'an algebraic loop')
        Ei, P = np.eye(ny), np.eye(ny)
        for _ in range(len(parts)):
            P = P @ N
            if not np.any(P):
                break
            Ei = Ei + P
        else:
            raise UncertainError("interconnection: expected a connection without loops")   # not reached
    else:
        # a loop is singular when D F has an eigenvalue 1 (scale-free, unlike cond(I - D F))
        lam = np.linalg.eigvals(N) if N.size else np.zeros(0)
        if lam.size and np.min(np.abs(1.0 - lam)) <= 1e-12 * max(1.0, np.abs(lam).max()):
            raise UncertainError("interconnection is not well posed: I - D F is singular (an algebraic loop "
                                 "with unit gain)")
        Ei = np.linalg.inv(np.eye(ny) - N)
    # out = Ei (Cy x + Dyw w + Dyu G v);  in = F out + G v
    Cy2, Dyw2, Dyv2 = Ei @ Cy, Ei @ Dyw, Ei @ Dyu @ G
    Cin, Dinw, Dinv = F @ Cy2, F @ Dyw2, F @ Dyv2 + G
    a = A + Bu @ Cin
    bw = Bw + Bu @ Dinw
    bv = Bu @ Dinv
    cz = Cz + Dzu @ Cin
    dzw = Dzw + Dzu @ Dinw
    dzv = Dzu @ Dinv
    cy, dyw, dyv = H @ Cy2, H @ Dyw2, H @ Dyv2
    M = _SS(a, np.hstack([bw, bv]), np.vstack([cz, cy]), np.block([[dzw, dzv], [dyw, dyv]]))
    blocks = tuple(b for p in parts for b in p.blocks)
    if getattr(direct, "dynamic", None) is None:
        direct.dynamic = _is_dynamic(*parts)
    U = _merge_blocks(Uncertain(M, blocks, _merge_parameters(*parts), direct))
    if loop:
        _check_well_posed(U)                # a loop through uncertain feedthroughs may be singular in the box
    return _reduce(U)


def _dyn(f, dynamic):
    f.dynamic = dynamic
    return f


def _transform(U, L, R, direct_fn):
    """L U R for constant L, R (selection, scaling)."""
    d = _dyn(lambda v: direct_fn(U._direct(v)), not U.is_static)
    return _connect([U], R, None, L, d)


def _scale_out(U, k):
    L = k * np.eye(U.noutputs)
    return _transform(U, L, np.eye(U.ninputs), lambda x: _d_mul(np.asarray(L), x) if isinstance(x, np.ndarray)
                      else _dss(x) * k)


def _broadcast_scalar(s, X):
    """The 1 x 1 ``s`` times matrix-valued ``X``: s I_r (r = min of X's sides) in series."""
    r = min(X.shape)
    S = append(*([s] * r)) if r > 1 else s
    if X.shape[0] <= X.shape[1]:
        return series(X, S)        # S X: S after X
    return series(S, X)            # X S


def _times(x, y):
    """x * y: matrix product, y applied first (series); a 1 x 1 factor broadcasts."""
    X, Y = as_uncertain(x), as_uncertain(y)
    if X.shape == (1, 1) and Y.shape != (1, 1) and Y.shape[0] != 1:
        return _broadcast_scalar(X, Y)
    if Y.shape == (1, 1) and X.shape != (1, 1) and X.shape[1] != 1:
        return _broadcast_scalar(Y, X)
    return series(Y, X)


def series(first, second):
    """``second * first``: the output of ``first`` drives ``second`` (python-control's
    ``series(sys1, sys2)``)."""
    U1, U2 = as_uncertain(first), as_uncertain(second)
    if U1.noutputs != U2.ninputs:
        raise UncertainError(f"series: {U1.noutputs} outputs of the first cannot drive {U2.ninputs} inputs of "
                             "the second")
    n1u, n1y, n2y = U1.ninputs, U1.noutputs, U2.noutputs
    nu, ny = n1u + U2.ninputs, n1y + n2y
    G = np.zeros((nu, n1u))
    G[:n1u] = np.eye(n1u)
    F = np.zeros((nu, ny))
    F[n1u:, :n1y] = np.eye(n1y)
    H = np.zeros((n2y, ny))
    H[:, n1y:] = np.eye(n2y)
    d = _dyn(lambda v: _d_mul(U2._direct(v), U1._direct(v)), _is_dynamic(U1, U2))
    return _connect([U1, U2], G, F, H, d)


def parallel(x, y):
    """x + y (same shape; a 1 x 1 static number broadcasts as a multiple of the identity)."""
    X, Y = as_uncertain(x), as_uncertain(y)
    if X.shape != Y.shape:
        if X.shape == (1, 1) and not X.parameters and X.is_static and Y.shape[0] == Y.shape[1]:
            X = as_uncertain(float(X.M.d[0, 0]) * np.eye(Y.shape[0]))
        elif Y.shape == (1, 1) and not Y.parameters and Y.is_static and X.shape[0] == X.shape[1]:
            Y = as_uncertain(float(Y.M.d[0, 0]) * np.eye(X.shape[0]))
        else:
            raise UncertainError(f"addition: shapes {X.shape} and {Y.shape} differ")
    nu, ny = X.ninputs, X.noutputs
    G = np.vstack([np.eye(nu), np.eye(nu)])
    H = np.hstack([np.eye(ny), np.eye(ny)])
    d = _dyn(lambda v: _d_add(X._direct(v), Y._direct(v)), _is_dynamic(X, Y))
    return _connect([X, Y], G, None, H, d)


def append(*objs):
    """Block-diagonal append (inputs and outputs stacked), like ``control.append``."""
    Us = [as_uncertain(o) for o in objs]
    nu, ny = sum(U.ninputs for U in Us), sum(U.noutputs for U in Us)

    def direct(v):
        xs = [U._direct(v) for U in Us]
        if all(isinstance(x, np.ndarray) for x in xs):
            return _blockdiag(*xs)
        return control.append(*[_dss(x) for x in xs])
    return _connect(Us, np.eye(nu), None, np.eye(ny), _dyn(direct, _is_dynamic(*Us)))


def _stack(objs, horizontal):
    """[U1, U2, ...] (``horizontal``: outputs summed, inputs stacked) or [U1; U2; ...] (inputs shared,
    outputs stacked)."""
    Us = [as_uncertain(o) for o in objs]
    name, side = ("hstack", "output") if horizontal else ("vstack", "input")
    shared = {U.noutputs if horizontal else U.ninputs for U in Us}
    if len(shared) != 1:
        raise UncertainError(f"{name}: expected equal {side} counts, got "
                             f"{[U.noutputs if horizontal else U.ninputs for U in Us]}")
    m = shared.pop()
    if horizontal:
        G, H = np.eye(sum(U.ninputs for U in Us)), np.hstack([np.eye(m)] * len(Us))
    else:
        G, H = np.vstack([np.eye(m)] * len(Us)), np.eye(sum(U.noutputs for U in Us))
    cat = np.hstack if horizontal else np.vstack

    def direct(v):
        xs = [U._direct(v) for U in Us]
        if all(isinstance(x, np.ndarray) for x in xs):
            return cat(xs)
        ss = [_dss(x) for x in xs]
        B = _blockdiag(*[s.B for s in ss]) if horizontal else np.vstack([s.B for s in ss])
        C = np.hstack([s.C for s in ss]) if horizontal else _blockdiag(*[s.C for s in ss])
        return control.ss(_blockdiag(*[s.A for s in ss]), B, C, cat([s.D for s in ss]))
    return _connect(Us, G, None, H, _dyn(direct, _is_dynamic(*Us)))


def hstack(objs):
    """[U1, U2, ...]: outputs summed, inputs stacked."""
    return _stack(objs, True)


def vstack(objs):
    """[U1; U2; ...]: inputs shared, outputs stacked."""
    return _stack(objs, False)


def block(rows):
    """Block matrix from nested lists of numbers, arrays and uncertain objects, like ``np.block``."""
    return vstack([hstack(r) for r in rows])


def feedback(sys1, sys2=1.0, sign=-1):
    """Closed loop y = sys1 e, e = u + sign * sys2 y (python-control's ``feedback``)."""
    U1, U2 = as_uncertain(sys1), as_uncertain(sys2)
    if U2.shape == (1, 1) and U1.shape[0] == U1.shape[1] and U1.shape != (1, 1) and not U2.parameters \
            and U2.is_static:
        U2 = as_uncertain(float(U2.M.d[0, 0]) * np.eye(U1.shape[0]))
    if (U2.ninputs, U2.noutputs) != (U1.noutputs, U1.ninputs):
        raise UncertainError(f"feedback: sys2 must be {U1.ninputs}x{U1.noutputs}, got {U2.shape}")
    n1u, n1y = U1.ninputs, U1.noutputs
    nu, ny = n1u + U2.ninputs, n1y + U2.noutputs
    G = np.zeros((nu, n1u))
    G[:n1u] = np.eye(n1u)
    F = np.zeros((nu, ny))
    F[:n1u, n1y:] = sign * np.eye(n1u)
    F[n1u:, :n1y] = np.eye(n1y)
    H = np.zeros((n1y, ny))
    H[:, :n1y] = np.eye(n1y)

    def direct(v):
        return control.feedback(_dss(U1._direct(v)), _dss(U2._direct(v)), sign=sign)
    return _connect([U1, U2], G, F, H, _dyn(direct, True), loop=True)


def inv(x):
    """Inverse of a square uncertain object with an invertible feedthrough.

    Raises
    ------
    UncertainError
        If the object is not square, or its feedthrough at the centre (delta = 0) is singular
        (the inverse would be improper or undefined).
    """
    U = as_uncertain(x)
    if U.noutputs != U.ninputs:
        raise UncertainError(f"inverse: expected a square object, got {U.shape}")
    M, k = U.M, U.nw
    Dyu = M.d[k:, k:]
    if np.linalg.cond(Dyu) > 1e12:
        raise UncertainError("inverse: the feedthrough is singular at the centre of the ranges (a division by an "
                             "uncertain quantity that is zero there, or a strictly proper system)")
    Di = np.linalg.inv(Dyu)
    Bw, Bu, Cz, Cy = M.b[:, :k], M.b[:, k:], M.c[:k], M.c[k:]
    Dzw, Dzu, Dyw = M.d[:k, :k], M.d[:k, k:], M.d[k:, :k]
    a = M.a - Bu @ Di @ Cy
    b = np.hstack([Bw - Bu @ Di @ Dyw, Bu @ Di])
    c = np.vstack([Cz - Dzu @ Di @ Cy, -Di @ Cy])
    d = np.block([[Dzw - Dzu @ Di @ Dyw, Dzu @ Di], [-Di @ Dyw, Di]])
    out = Uncertain(_SS(a, b, c, d), U.blocks, U.parameters,
                    _dyn(lambda v: _d_inv(U._direct(v)), not U.is_static))
    _check_well_posed(out)
    return _reduce(out)


def _check_well_posed(U):
    """An LFT whose I - D_zw Delta is singular somewhere in the unit box is refused (e.g. 1 / a
    with a range containing 0, or an algebraic loop c / (1 - c) with c = 1 in the range).

    Singularity is decided by an explicit perturbation (a certificate): the real mu lower bound
    of D_zw (power iteration and the real-scalar search of :func:`mussv`'s lower bound, without
    its upper bound, which is not needed here and costs seconds on repeated scalars) and the
    box's vertex directions (the largest real eigenvalue of D_zw diag(s), s in {-1, 1}^p).
    A lower bound >= 1 is a Delta in the box with I - D_zw Delta singular."""
    k = U.nw
    if not k:
        return
    Dzw = U.M.d[:k, :k]
    if not np.any(Dzw):
        return
    from . import mu_lower                      # local: mu imports nothing from here
    from .structure import BlockStructure
    blk = [[-kk, 0] for _, kk in U.blocks]
    structure = BlockStructure.from_blk(blk)
    Ms = structure.pad(Dzw.astype(complex)[None])
    a_, b_ = mu_lower.power_iteration(Ms, structure)
    D0 = mu_lower.delta_from_vectors(a_, b_, structure)
    best, best_delta = mu_lower.mixed_lower(Ms[0], D0[0], structure)
    best_delta = np.real(np.diag(best_delta))
    p = len(U.blocks)
    if p <= 12:
        reps = np.array([kk for _, kk in U.blocks])
        for signs in np.array(np.meshgrid(*[[-1.0, 1.0]] * p, indexing="ij")).reshape(p, -1).T:
            d = np.repeat(signs, reps)
            lam = np.linalg.eigvals(Dzw * d[None, :])
            lam = lam[(np.abs(lam.imag) <= 1e-12 * max(1.0, np.abs(lam).max())) & (lam.real > 0)].real
            if lam.size and lam.max() > best:
                best, best_delta = float(lam.max()), d / lam.max()
    if best >= 1 - 1e-12:
        starts = np.cumsum([0] + [kk for _, kk in U.blocks])[:-1]
        names = ", ".join(f"{n} = {U.parameters[n].value(best_delta[i]):.6g}" for (n, _), i in zip(U.blocks, starts))
        raise UncertainError(f"singular LFT: the expression is undefined inside the parameter ranges (e.g. at "
                             f"{names}): a division by a quantity whose range contains 0, or an algebraic loop "
                             f"that is singular there")


def uss(A, B=None, C=None, D=None):
    """An uncertain state space x' = A x + B u, y = C x + D u from uncertain matrices.

    ``uss(N, nstates=n)`` style: pass one uncertain matrix ``N = [[A, B], [C, D]]`` as ``A`` with
    ``B`` the number of states (an int), so that a parameter shared by A and B is realised once.
    ``D`` defaults to zeros (a strictly proper system).

    Returns
    -------
    Uncertain

    Raises
    ------
    UncertainError
        If a matrix is a system, A is not square, or B, C, D do not fit A and each other.
    """
    if isinstance(B, (int, np.integer)) and C is None and D is None:
        N, n = as_uncertain(A), int(B)
    else:
        if B is None or C is None:
            raise UncertainError("uss: expected uss(A, B, C[, D]) or uss(N, nstates)")
        A_, B_, C_ = (as_uncertain(x) for x in (A, B, C))
        for name, X in (("A", A_), ("B", B_), ("C", C_)):
            if not X.is_static:
                raise UncertainError(f"uss: expected static (uncertain) matrices A, B, C, D; {name} is a system")
        if A_.noutputs != A_.ninputs:
            raise UncertainError(f"uss: A must be square, got {A_.shape}")
        n = A_.noutputs
        if B_.noutputs != n:
            raise UncertainError(f"uss: B must have {n} rows (the states of A), got {B_.shape}")
        if C_.ninputs != n:
            raise UncertainError(f"uss: C must have {n} columns (the states of A), got {C_.shape}")
        D_ = as_uncertain(np.zeros((C_.noutputs, B_.ninputs)) if D is None else D)
        if D_.shape != (C_.noutputs, B_.ninputs):
            raise UncertainError(f"uss: D must be {C_.noutputs}x{B_.ninputs} (outputs of C x inputs of B), "
                                 f"got {D_.shape}")
        N = block([[A_, B_], [C_, D_]])
    if not N.is_static:
        raise UncertainError("uss: expected static (uncertain) matrices A, B, C, D")
    if N.noutputs < n or N.ninputs < n:
        raise UncertainError(f"uss: N is {N.shape}, too small for {n} states")
    k = N.nw
    d = N.M.d
    # inputs of N: [w; x; u]; outputs [z; x'; y]
    rz, rx, ry = slice(0, k), slice(k, k + n), slice(k + n, None)
    cw, cx, cu = slice(0, k), slice(k, k + n), slice(k + n, None)
    M = _SS(d[rx, cx], np.hstack([d[rx, cw], d[rx, cu]]), np.vstack([d[rz, cx], d[ry, cx]]),
            np.block([[d[rz, cw], d[rz, cu]], [d[ry, cw], d[ry, cu]]]))

    def direct(v):
        x = N._direct(v)
        return control.ss(x[:n, :n], x[:n, n:], x[n:, :n], x[n:, n:])
    return _reduce(Uncertain(M, N.blocks, N.parameters, _dyn(direct, True)))


def _coefficient_list(x):
    """Coefficients as a list: a list or tuple, a 1-D (or 1 x n) array, or one scalar."""
    if isinstance(x, (list, tuple)):
        return list(x)
    if isinstance(x, np.ndarray) and (x.ndim == 1 or (x.ndim == 2 and x.shape[0] == 1)):
        return list(x.ravel())
    return [x]


def utf(num, den):
    """A SISO transfer function whose coefficients (highest power first) may be uncertain,
    e.g. ``utf([1.0], [1.0, a, b, 1.0])``.

    ``num`` and ``den`` are lists, tuples or 1-D arrays of numbers and 1 x 1 uncertain objects
    (a single coefficient may be given alone); leading zeros of the numerator are dropped.
    Realised in observer canonical form with the coefficients divided by the leading
    denominator coefficient, then reduced. :meth:`Uncertain.sample` evaluates the coefficients
    and builds ``control.tf(num, den)``.

    Raises
    ------
    UncertainError
        If the system is improper, a coefficient is not a scalar, or the leading denominator
        coefficient is zero (at the centre of the ranges).
    """
    num0 = [as_uncertain(c) for c in _coefficient_list(num)]
    den0 = [as_uncertain(c) for c in _coefficient_list(den)]
    for c in num0 + den0:
        if c.shape != (1, 1) or not c.is_static:
            raise UncertainError("utf: expected scalar (uncertain) coefficients")
    # leading zeros of the numerator do not raise its degree (control.tf([0, 1, 1], [1, 1]) is proper)
    while len(num0) > 1 and not num0[0].parameters and float(num0[0].M.d[0, 0]) == 0:
        num0 = num0[1:]
    n = len(den0) - 1
    if len(num0) > len(den0):
        raise UncertainError(f"utf: improper: numerator degree {len(num0) - 1} > denominator degree {n}")
    num = [as_uncertain(0.0)] * (len(den0) - len(num0)) + num0
    lead = den0[0]
    if not lead.parameters and float(lead.M.d[0, 0]) == 0:
        raise UncertainError("utf: the leading denominator coefficient is zero")
    a = [c / lead for c in den0[1:]]
    b = [c / lead for c in num]
    b0 = b[0]
    if n == 0:
        out = b0
    else:
        # observer canonical form: x_k' = -a_k x_1 + x_{k+1} + (b_k - a_k b0) u, y = x_1 + b0 u
        b0_zero = not b0.parameters and float(b0.M.d[0, 0]) == 0
        rows = []
        for k in range(n):
            shift = np.zeros((1, n - 1))
            if k + 1 < n:
                shift[0, k] = 1.0
            bk = b[k + 1] if b0_zero else b[k + 1] - a[k] * b0
            rows.append(hstack([-a[k]] + ([shift] if n > 1 else []) + [bk]))
        rows.append(hstack([np.eye(1, n), b0]))
        out = uss(vstack(rows), n)

    def direct(v):
        nn = [float(np.asarray(c._direct(v)).ravel()[0]) for c in num0]
        dd = [float(np.asarray(c._direct(v)).ravel()[0]) for c in den0]
        return control.ss(control.tf(nn, dd))
    return Uncertain(out.M, out.blocks, _merge_parameters(*num0, *den0), _dyn(direct, True))


# ---------------------------------------------------------------------------------------------
# closing Delta numerically; block bookkeeping; reduction

def _close_delta(M, delta, k):
    """(A, B, C, D) of F_u(M, diag(delta)) (delta a vector of the k Delta-channel values).

    Raises
    ------
    UncertainError
        If the LFT is ill-posed there (see :func:`_close_delta_batch`).
    numpy.linalg.LinAlgError
        If ``delta`` is not finite.
    """
    if k == 0:
        return M.a, M.b, M.c, M.d
    ok, a, b, c, d = _close_delta_batch(M, np.asarray(delta, dtype=float)[None, :], k)
    if not ok[0]:
        raise UncertainError("the LFT is singular at these parameter values (I - D_zw Delta is not invertible)")
    return a[0], b[0], c[0], d[0]


def _close_delta_batch(M, deltas, k, states_only=False):
    """F_u(M, diag(delta)) for each row ``delta`` of ``deltas`` (m, k), by stacked LAPACK calls.

    Each well-posed row's A, B, C, D are bit for bit those of closing that row alone with the 2-D
    products ``B_w @ diag(delta) @ Q`` (a product with a diagonal matrix is exact, and the stacked
    products are the same BLAS products row by row). D_zw Delta is formed as ``D_zw * delta``, which
    can hold -0.0 where ``D_zw @ diag(delta)`` holds +0.0: its eigenvalues, used only by the
    well-posedness test, can then differ in the last bits.

    Parameters
    ----------
    M : _SS
        The LFT's realisation, Delta channels first (``k`` inputs w and ``k`` outputs z).
    deltas : array_like, shape (m, k)
        One value per Delta channel in each row (repeated parameters repeated).
    k : int
        Number of Delta channels.
    states_only : bool
        Close A only (B, C and D are not formed).

    Returns
    -------
    ok : numpy.ndarray of bool, shape (m,)
        Rows where the LFT is well-posed: D_zw Delta has no eigenvalue within 1e-13 (relative) of
        1. This test is invariant to the scaling of the Delta channels, unlike cond(I - D_zw Delta)
        (1 for any nonzero 1 x 1 matrix, however small; 1e16 for a well-posed LFT whose channels
        carry gains 1e9 and 1e-9).
    A, B, C, D : numpy.ndarray
        Stacks of the closed realisation at the well-posed rows only (``ok.sum()`` of them); B, C
        and D are None when ``states_only``. With k = 0 they are read-only views of M's matrices.

    Raises
    ------
    numpy.linalg.LinAlgError
        If a delta is not finite (the eigenvalues of D_zw Delta are undefined).
    """
    V = np.asarray(deltas, dtype=float)
    m = V.shape[0]
    if k == 0:
        stack = lambda X: np.broadcast_to(X, (m,) + X.shape)
        return (np.ones(m, dtype=bool), stack(M.a)) + ((None,) * 3 if states_only else
                                                      (stack(M.b), stack(M.c), stack(M.d)))
    n = M.a.shape[0]
    Dzw, Dzu, Dyw, Dyu = M.d[:k, :k], M.d[:k, k:], M.d[k:, :k], M.d[k:, k:]
    DD = Dzw[None, :, :] * V[:, None, :]                       # D_zw Delta, exactly D_zw @ diag(delta)
    lam = np.linalg.eigvals(DD)
    ok = np.all(np.isfinite(lam), axis=1)
    ok[ok] = ~(np.min(np.abs(1.0 - lam[ok]), axis=1) <= 1e-13 * np.maximum(1.0, np.abs(lam[ok]).max(axis=1)))
    V, DD = V[ok], DD[ok]
    rhs = np.hstack([M.c[:k], Dzu])
    Q = np.linalg.solve(np.eye(k)[None] - DD, np.broadcast_to(rhs, (V.shape[0],) + rhs.shape))  # z = Q [x; u]
    BwD = M.b[:, :k][None, :, :] * V[:, None, :]               # B_w Delta, exactly B_w @ diag(delta)
    a = M.a[None] + BwD @ Q[:, :, :n]
    if states_only:
        return ok, a, None, None, None
    DywD = Dyw[None, :, :] * V[:, None, :]
    b = M.b[:, k:][None] + BwD @ Q[:, :, n:]
    c = M.c[k:][None] + DywD @ Q[:, :, :n]
    d = Dyu[None] + DywD @ Q[:, :, n:]
    return ok, a, b, c, d


def _permute_channels(M, perm, k):
    """Reorder the k Delta channels (inputs w and outputs z alike) by ``perm``."""
    pin = np.r_[perm, np.arange(k, M.b.shape[1] if M.n else M.d.shape[1])]
    pout = np.r_[perm, np.arange(k, M.d.shape[0])]
    return _SS(M.a, M.b[:, pin], M.c[pout], M.d[np.ix_(pout, pin)])


def _merge_blocks(U):
    """Gather the channels of each parameter into one block (order of first appearance)."""
    names = []
    for n, _ in U.blocks:
        if n not in names:
            names.append(n)
    if len(names) == len(U.blocks):
        return U
    starts = np.cumsum([0] + [k for _, k in U.blocks])
    perm, blocks = [], []
    for name in names:
        idx = [i for i, (n, _) in enumerate(U.blocks) if n == name]
        ch = np.concatenate([np.arange(starts[i], starts[i + 1]) for i in idx])
        perm.extend(ch.tolist())
        blocks.append((name, len(ch)))
    M = _permute_channels(U.M, np.asarray(perm, dtype=int), U.nw)
    return Uncertain(M, tuple(blocks), U.parameters, U._direct)


def _kalman_keep(Aii, Bi, tol):
    """Orthonormal basis of the controllable subspace of (Aii, Bi)."""
    m = Aii.shape[0]
    if m == 0:
        return np.zeros((0, 0))
    scale = max(1.0, np.abs(Aii).max(initial=0.0), np.abs(Bi).max(initial=0.0))
    if Bi.size == 0 or np.abs(Bi).max() <= tol * scale:
        return np.zeros((m, 0))
    # the controllable subspace does not depend on how the inputs are scaled: unit columns, so that a
    # small input (output, in the dual test) is not lost beside a large one
    norms = np.linalg.norm(Bi, axis=0)
    Bi = Bi[:, norms > tol * scale] / norms[norms > tol * scale]
    scale = max(1.0, np.abs(Aii).max(initial=0.0))
    Q = np.zeros((m, 0))
    K = Bi
    for _ in range(m):
        # add the new directions of K orthogonal to Q
        R = K - Q @ (Q.T @ K)
        U_, s, _ = np.linalg.svd(R, full_matrices=False)
        r = int(np.sum(s > tol * scale))
        if r == 0:
            break
        Q = np.hstack([Q, U_[:, :r]])
        Q, _ = np.linalg.qr(Q)
        if Q.shape[1] >= m:
            return np.eye(m)
        K = Aii @ Q[:, -r:]
    return Q


def _balance(U):
    """Diagonal scaling of the states and Delta channels by powers of 2 (exact), balancing the
    system matrix (SciPy's matrix_balance, the external inputs and outputs summed into one row and
    column that are not scaled). An exact change of the LFT's coordinates (a diagonal scaling
    commutes with delta I and with 1/s I), so that the rank decisions of the reduction, relative
    to the largest entry, do not drop a state of a badly scaled system: a mass-spring with
    m = 1e-6, k = 1e6 has entries 1e12 and 1 and lost its position state without it.

    Applied only when the scalings spread by :data:`BALANCE_RATIO` or more: a well-scaled
    realisation is left as it is (robstab's bound splits a repeated parameter into independent
    scalars in the basis the LFT has, so a rescaled reduction moves that bound, e.g. 1.5 -> 1.11
    on s^3 + a s^2 + a^2 s + 1, and doubled SLICOT AB13MD's time on the paper's closed loop)."""
    M, n, k = U.M, U.M.n, U.nw
    g = n + k
    if g == 0:
        return U
    N = np.block([[M.a, M.b], [M.c, M.d]]) if n else M.d
    Z = np.zeros((g + 1, g + 1))
    Z[:g, :g] = np.abs(N[:g, :g])
    Z[:g, g] = np.abs(N[:g, g:]).sum(axis=1)
    Z[g, :g] = np.abs(N[g:, :g]).sum(axis=0)
    if not np.any(Z):
        return U
    _, (sc, _) = scipy.linalg.matrix_balance(Z, permute=False, separate=True)
    sc = sc[:g] / sc[g]
    if sc.max() / sc.min() < BALANCE_RATIO:
        return U            # well scaled: keep the realisation (and the bases of its Delta blocks)
    N = N.copy()
    N[:g, :] /= sc[:, None]
    N[:, :g] *= sc[None, :]
    return Uncertain(_SS(N[:n, :n], N[:n, n:], N[n:, :n], N[n:, n:]), U.blocks, U.parameters, U._direct)


def _reduce(U, tol=REDUCTION_TOL):
    """Remove the uncontrollable and unobservable parts of each Delta block and of the states
    (1-D Kalman decompositions with everything else as inputs and outputs). Exact: the removed
    coordinates never carry a signal (for a well-posed LFT)."""
    U = _balance(U)
    changed = True
    while changed:
        changed = False
        M, n = U.M, U.M.n
        N = np.block([[M.a, M.b], [M.c, M.d]]) if (n or M.b.size) else M.d
        # groups: ("states", indices 0..n-1), then each Delta block at n + offset
        groups = [("states", np.arange(n))] if n else []
        off = n
        for name, kk in U.blocks:
            groups.append((name, np.arange(off, off + kk)))
            off += kk
        for gi, (name, idx) in enumerate(groups):
            if idx.size == 0:
                continue
            rest = np.setdiff1d(np.arange(N.shape[0]), idx)
            rest_c = np.setdiff1d(np.arange(N.shape[1]), idx)
            Aii = N[np.ix_(idx, idx)]
            Qc = _kalman_keep(Aii, N[np.ix_(idx, rest_c)], tol)
            Qo = _kalman_keep(Aii.T, N[np.ix_(rest, idx)].T, tol)
            for Q, kind in ((Qc, "c"), (Qo, "o")):
                if Q.shape[1] < idx.size:
                    # project: channels idx -> Q^T (rows), columns -> Q
                    Nn = _project(N, idx, Q)
                    U = _from_system_matrix(U, Nn, gi, Q.shape[1], groups)
                    changed = True
                    break
            if changed:
                break
    return U


def _project(N, idx, Q):
    keep_r = np.setdiff1d(np.arange(N.shape[0]), idx)
    keep_c = np.setdiff1d(np.arange(N.shape[1]), idx)
    first = idx[0]
    # new block rows: Q^T N[idx, :], new block cols: N[:, idx] Q
    rows_before, rows_after = keep_r[keep_r < first], keep_r[keep_r > first]
    cols_before, cols_after = keep_c[keep_c < first], keep_c[keep_c > first]
    Nr = np.vstack([N[rows_before], Q.T @ N[idx], N[rows_after]])
    cb = np.r_[cols_before]
    ca = np.r_[cols_after]
    out = np.hstack([Nr[:, cb], Nr[:, idx] @ Q, Nr[:, ca]])
    return out


def _from_system_matrix(U, N, gi, new_size, groups):
    n = U.M.n
    sizes = [g[1].size for g in groups]
    sizes[gi] = new_size
    has_states = bool(n)
    n_new = sizes[0] if has_states else 0
    blocks = []
    j = 1 if has_states else 0
    for (name, _), s in zip(U.blocks, sizes[j:]):
        if s:
            blocks.append((name, s))
    params = dict(U.parameters)          # every declared parameter, also one the reduction removed
    A = N[:n_new, :n_new]
    B = N[:n_new, n_new:]
    C = N[n_new:, :n_new]
    D = N[n_new:, n_new:]
    return Uncertain(_SS(A, B, C, D), tuple(blocks), params, U._direct)
