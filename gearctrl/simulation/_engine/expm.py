"""Matrix exponentials of the engine: a batched Pade exponential and tables in the stiffness.

- :func:`expm`, :func:`expm_balanced`: scaling and squaring with Pade [13/13] (Higham
  2005), vectorised over a batch (``scipy.linalg.expm`` loops over one).
- :class:`ExpTable`: ``exp(tau (A0 + kappa A1))`` for many scalars ``kappa``,
  interpolated on Chebyshev points (an entire function of one scalar), checked to
  :data:`INTERP_TOL`.
- :class:`LinearTable`: the map of a step or a stiff tail, exact in the mean
  stiffness and to first order in its slope (a Van Loan block exponential, tabulated
  as :class:`ExpTable` tabulates one exponential).
- :class:`Tables`: one table per length over the stiffness range of a schedule, kept
  for every chunk, pass and rerun of one simulation.

This is the only module of the package that computes matrix exponentials.
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict

import numpy as np
import scipy.linalg

from .cf4 import A1, A2

__all__ = ["INTERP_TOL", "cheb_weights", "ExpTable", "LinearTable", "Tables", "DirectTables",
           "dyson_terms",
           "expm", "expm_balanced"]

INTERP_TOL = 1e-10
"""Relative accuracy demanded of the interpolated exponentials (checked at build time;
the batched exponential of these stiff matrices reproduces itself to about 1e-12)."""

_FIRST_NODES = 5
"""Chebyshev points a table starts from, doubling to 9, 17, ... until it meets
:data:`INTERP_TOL`. Over a mesh's stiffness range a substep's exponential is so nearly
polynomial that five points already reach round-off (4e-13 on the baseline's tables);
every interpolated exponential costs a product with as many rows of the table."""


def cheb_weights(x: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Barycentric Lagrange basis (len(x), len(nodes)) on Chebyshev points of the 2nd kind."""
    n = nodes.size
    # Barycentric weights of Chebyshev points of the second kind: (-1)**j, halved at the
    # two ends (Berrut & Trefethen 2004); the formula is then stable for any degree.
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    diff = x[:, None] - nodes[None, :]
    # At a node the barycentric quotient is 0/0: the basis there is the Kronecker delta.
    exact = diff == 0.0
    hit = exact.any(axis=1)
    if hit.any():
        diff[exact] = 1.0
    terms = w / diff
    basis = terms / terms.sum(axis=1, keepdims=True)
    if hit.any():
        basis[hit] = exact[hit].astype(float)
    return basis


class ExpTable:
    """``exp(tau (A0 + kappa A1))`` for one ``tau`` and many ``kappa`` [N/m].

    The exponential is an entire function of the scalar ``kappa``; over a bounded range
    it is interpolated on Chebyshev points, with the node count doubled until the
    interpolation error at the interleaved points is below ``INTERP_TOL`` (relative,
    column by column). Exact to round-off, at a few dozen ``expm`` calls in all.
    """

    def __init__(self, a0: np.ndarray, a1: np.ndarray, tau: float, lo: float, hi: float):
        # any A(k) = a0 + k a1: the reduced open-loop model, or a closed loop's
        self.a0, self.a1, self.tau = a0, a1, tau
        self.lo, self.hi = lo, hi
        if hi - lo <= 1e-14 * max(abs(hi), 1.0):
            # one stiffness value (a healthy curve's flat piece, a frozen tail): no
            # interpolation, one exponential serves every call
            self.nodes = None
            self.table = self._exp(np.array([0.5 * (lo + hi)]))
            return
        # start small and double: n -> 2n - 1 keeps the old nodes (Chebyshev points of the
        # second kind nest), and the interleaved midpoints are an independent check of
        # the interpolant, so the error is measured, not assumed
        n = _FIRST_NODES
        while True:
            j = np.arange(n)
            # Ascending order of the nodes on [-1, 1]; they map linearly onto [lo, hi].
            nodes = np.cos(np.pi * j / (n - 1))[::-1]
            table = self._exp(self._kappa(nodes))
            mid = np.cos(np.pi * (j[:-1] + 0.5) / (n - 1))
            check = self._exp(self._kappa(mid))
            approx = np.tensordot(cheb_weights(mid, nodes), table, axes=1)
            # relative per column: the columns of the augmented map (states and the
            # inputs) differ by orders of magnitude in size. A column thirty decades below
            # the largest is zero to the map (the slope of an input in the tail's
            # first-order part, say): its digits are rounding, judged by nothing
            scale = self._scale(np.abs(table).max(axis=(0, 1)))
            scale = np.maximum(scale, 1e-30 * scale.max())
            scale[scale == 0.0] = 1.0
            err = (np.abs(approx - check).max(axis=(0, 1)) / scale).max()
            # 129 nodes is a cap: the exponential is entire in kappa, so its Chebyshev
            # interpolant converges geometrically.
            if err <= INTERP_TOL or n >= 129:
                break
            n = 2 * n - 1
        if err > INTERP_TOL:  # pragma: no cover - never seen; fall back to direct expm
            self.nodes, self.table = None, None
        else:
            self.nodes, self.table = nodes, table

    def _kappa(self, x: np.ndarray) -> np.ndarray:
        return 0.5 * (self.lo + self.hi) + 0.5 * (self.hi - self.lo) * x

    def _scale(self, size: np.ndarray) -> np.ndarray:
        """What the interpolation error of each column is measured against: its size."""
        return size

    def _exp(self, kappa: np.ndarray) -> np.ndarray:
        return expm_balanced(self.tau * (self.a0[None] + kappa[:, None, None] * self.a1[None]))

    def __call__(self, kappa: np.ndarray) -> np.ndarray:
        kappa = np.asarray(kappa, dtype=float)
        shape = kappa.shape
        kappa = kappa.ravel()
        if self.table is not None and self.nodes is None:
            out = np.broadcast_to(self.table[0], (kappa.size, *self.table.shape[1:])).copy()
        elif self.table is None:  # pragma: no cover
            out = self._exp(kappa)
        else:
            # Map kappa onto [-1, 1], the interval of the nodes.
            x = (2.0 * kappa - (self.lo + self.hi)) / (self.hi - self.lo)
            # the table spans the stiffness range it was built for; the clip only
            # removes round-off outside [-1, 1], never a real extrapolation
            weights = cheb_weights(np.clip(x, -1.0, 1.0), self.nodes)
            out = (weights @ self.table.reshape(self.nodes.size, -1)).reshape(
                -1, *self.table.shape[1:])
        return out.reshape(*shape, *out.shape[1:])


def dyson_terms(a0: np.ndarray, a1: np.ndarray, tau: float | np.ndarray,
                 kappa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``T0, T1`` (n, N, N) of the map over ``tau`` [s] with the stiffness
    ``kappa + (s - tau / 2) kdot``: ``T0 + kdot T1`` to first order (see
    :class:`LinearTable`). ``tau`` is one length or one per ``kappa``."""
    size = a0.shape[0]
    tau = np.broadcast_to(np.asarray(tau, dtype=float), kappa.shape)
    a = a0[None] + kappa[:, None, None] * a1[None]
    block = np.zeros((kappa.size, 3 * size, 3 * size))
    for i in range(3):
        block[:, i * size : (i + 1) * size, i * size : (i + 1) * size] = a
    block[:, :size, size : 2 * size] = a1[None]
    block[:, size : 2 * size, 2 * size :] = np.eye(size)[None]
    full = expm_balanced(tau[:, None, None] * block)
    # block (1, 2): int exp((L - s) A) A1 exp(s A) ds; block (1, 3): the same with s
    t1 = full[:, :size, 2 * size :] - 0.5 * tau[:, None, None] * full[:, :size, size : 2 * size]
    return full[:, :size, :size], t1


class LinearTable(ExpTable):
    """The map over ``tau`` [s] of a stiffness ``k(s) = kbar + (s - tau / 2) kdot``,
    exact to first order in the slope ``kdot`` [N/m per s]: the engine's step
    (:mod:`~.linear_step`) and the stiff tail that ends a sample interval.

    The map is the time-ordered exponential, to first order in ``kdot`` (the Dyson
    series): ``T0 + kdot T1`` with ``T0 = exp(tau A(kbar))`` and
    ``T1 = int_0^tau exp((tau - s) A) A1 exp(s A) (s - tau / 2) ds``. Both come from
    one exponential of the block-triangular ``[[A, A1, 0], [0, A, I], [0, 0, A]]``
    (Van Loan 1978): its blocks (1, 2) and (1, 3) are that integral without and with
    the weight ``s``. The first order is what places each stiff mode on its
    equilibrium as it lags the moving stiffness, physically by ``1 / rate``; frozen
    exponentials would put it on the equilibrium of the stiffness they hold. ``T0`` and
    ``T1`` are entire in ``kbar`` and tabulated together on Chebyshev points, as
    :class:`ExpTable` does for one exponential.
    """

    def _scale(self, size: np.ndarray) -> np.ndarray:
        """``T0``'s columns against their size; ``T1``'s against what they add to the
        map at the steepest slope a step can have, the whole stiffness range within
        ``tau`` (``T0``'s size ``* tau / (hi - lo)``), if that is larger: ``T1`` is the
        small difference of two Van Loan blocks (about ``tau * rate / 6`` of them for a
        slow mode), so over a short step its own digits are rounding."""
        n = self.a0.shape[0]
        t1 = np.maximum(size[n:], size[:n] * self.tau / (self.hi - self.lo))
        return np.concatenate([size[:n], t1])

    def _exp(self, kappa: np.ndarray) -> np.ndarray:
        """``[T0 | T1]`` (n, N, 2N) at stiffness values ``kappa`` (n,)."""
        return np.concatenate(dyson_terms(self.a0, self.a1, self.tau, kappa), axis=2)

    def maps(self, length: np.ndarray, kbar: np.ndarray, kdot: np.ndarray) -> np.ndarray:
        """Maps (n, N, N) of pieces ``length`` [s] long with the mean stiffness ``kbar``
        [N/m] and slope ``kdot`` [N/m per s] over each: pieces of the table's length
        from the table, others (a short last piece after a jump) from
        :func:`dyson_terms` directly."""
        kbar, kdot = np.asarray(kbar, dtype=float), np.asarray(kdot, dtype=float)
        length = np.broadcast_to(np.asarray(length, dtype=float), kbar.shape)
        whole = np.abs(length - self.tau) <= 1e-9 * self.tau
        if whole.size and whole.all():  # the usual case: no copy through a mask
            return self.linear(kbar, kdot)
        out = np.empty((kbar.size, *self.a0.shape))
        if whole.any():
            out[whole] = self.linear(kbar[whole], kdot[whole])
        if not whole.all():
            d0, d1 = dyson_terms(self.a0, self.a1, length[~whole], kbar[~whole])
            out[~whole] = d0 + kdot[~whole, None, None] * d1
        return out

    def linear(self, kbar: np.ndarray, kdot: np.ndarray) -> np.ndarray:
        """``T0 + kdot T1`` (n, N, N) from the table, at mean stiffnesses ``kbar``
        [N/m] and slopes ``kdot`` [N/m per s] (n,)."""
        size = self.a0.shape[0]
        if self.nodes is None:  # one stiffness value, or the direct fall-back
            both = self(kbar)
            return both[..., :size] + kdot[..., None, None] * both[..., size:]
        # T0 and T1 interpolated with the same weights in one product: rows of the
        # stacked table are the nodes' T0, then their T1 (stacked once per table)
        stacked = self.__dict__.get("_stacked")
        if stacked is None:
            stacked = self._stacked = np.concatenate(
                [self.table[..., :size].reshape(self.nodes.size, -1),
                 self.table[..., size:].reshape(self.nodes.size, -1)])
        x = (2.0 * kbar - (self.lo + self.hi)) / (self.hi - self.lo)
        w = cheb_weights(np.clip(x, -1.0, 1.0), self.nodes)
        return (np.concatenate([w, w * kdot[:, None]], axis=1) @ stacked).reshape(
            -1, size, size)


# Pade [13/13] numerator coefficients and the scaling threshold theta_13 (Higham 2005)
_PADE13 = (
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
)
# Largest 1-norm for which Pade [13/13] meets double precision without squaring.
_THETA13 = 5.371920351148152


def expm(a: np.ndarray) -> np.ndarray:
    """Batched matrix exponential (..., n, n): scaling and squaring with Pade [13/13].

    Each matrix is scaled by its own power of two (1-norm below theta_13) and squared
    back as often; vectorised over the batch (``scipy.linalg.expm`` loops over it, and
    takes milliseconds per matrix for these stiff ones).
    """
    shape = a.shape
    a = a.reshape(-1, shape[-2], shape[-1])
    # 1-norm of each matrix: the largest column sum (sum over rows, max over columns).
    norm = np.abs(a).sum(axis=-2).max(axis=-1)
    with np.errstate(divide="ignore"):
        # Per-matrix squaring count: exp(A) = exp(A / 2**s)**(2**s) with |A / 2**s| <= theta13.
        # ldexp scales by exact powers of two, so the scaling itself adds no rounding.
        s = np.maximum(0, np.ceil(np.log2(norm / _THETA13))).astype(int)
    # A non-finite matrix is passed through unscaled: the callers check the results.
    s[~np.isfinite(norm)] = 0
    a = a * np.ldexp(1.0, -s)[:, None, None]
    b = _PADE13
    eye = np.eye(shape[-1])
    a2 = a @ a
    a4 = a2 @ a2
    a6 = a4 @ a2
    # Higham (2005): U is the odd and V the even part of the Pade numerator, evaluated
    # with the powers A2, A4, A6 only (6 products); the approximant is (V - U)^-1 (V + U).
    u = a @ (
        a6 @ (b[13] * a6 + b[11] * a4 + b[9] * a2) + b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * eye
    )
    v = a6 @ (b[12] * a6 + b[10] * a4 + b[8] * a2) + b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * eye
    # The approximant is I + E with E = (V - U)^-1 (2 U), and the squarings act on E:
    # (I + E)^2 = I + (2 E + E E). Squaring I + E itself rounds every diagonal entry
    # to 1 + ulp, and s squarings raise that to 2**s ulp: a map's eigenvalue 1 (the
    # free rotation, exactly 1) came out 1 - 2e-12 after twelve squarings, so a loop
    # stepped through such maps lost 2e-12 of its speed per sample interval, 2.4e-7
    # rad/s of 63 rad/s over 0.1 s (the pinion angle 1.4e-8 rad off, which moves the
    # tooth entries by 2e-10 s). E keeps the increments to their own precision.
    e = np.linalg.solve(v - u, 2.0 * u)
    # Square each matrix only as often as its own s: matrices of different norms share
    # the batch without over-squaring the small ones.
    for j in range(int(s.max(initial=0))):
        sel = s > j
        if sel.all():
            e = 2.0 * e + e @ e
        else:
            e[sel] = 2.0 * e[sel] + e[sel] @ e[sel]
    return (e + eye).reshape(shape)


def expm_balanced(a: np.ndarray) -> np.ndarray:
    """``expm`` after one diagonal similarity (powers of two) that balances the batch.

    The reduced matrices mix position and velocity scales; without balancing, twelve
    squarings amplify their non-normality to errors of 1e-9, with it they stay ~1e-12.
    """
    # The states mix metres, radians and their rates, so A is badly scaled; balancing by a
    # diagonal of powers of two (exact) lowers its norm, hence the squarings and the
    # rounding. One balancing, from the batch's middle matrix, serves the whole batch.
    _, (scale, _) = scipy.linalg.matrix_balance(a[a.shape[0] // 2], permute=False, separate=True)
    e = expm(a / scale[:, None] * scale[None, :])
    return e * scale[:, None] / scale[None, :]


_CACHE_SIZE = 64
"""Tables kept across simulations (about 30 kB each): a study or a session that simulates
one gearbox again and again builds each table once."""

_CACHE: OrderedDict[tuple, ExpTable] = OrderedDict()
_CACHE_LOCK = threading.Lock()


def _outward(lo: float, hi: float) -> tuple[float, float]:
    """``[lo, hi]`` widened to a grid of 1/32 of its magnitude: curves of a crack sweep
    then share their tables, and values a rounding or an extrapolated piece end beyond
    a curve's samples still lie inside. A wider range only adds nodes where needed (the
    interpolation error is measured at build time)."""
    size = max(abs(lo), abs(hi), 1.0)
    q = 2.0 ** (math.floor(math.log2(size)) - 5)
    return math.floor(lo / q) * q, math.ceil(hi / q) * q


class Tables:
    """The exponential tables of one system, one per length, over a stiffness range.

    ``a0``, ``a1`` (N, N): the affine state matrix ``A(k) = a0 + k a1`` of whatever is
    stepped (the reduced gearbox, or a loop with its augmented inputs); ``k_range``
    [N/m]: the smallest and largest stiffness a schedule can give. A CF4 exponential
    takes ``kappa = 2 (A2 k1 + A1 k2)``, whose weights ``A1 < 0 < A2`` stretch its range
    beyond ``k_range``; a linear table takes the step's mean, which lies within it. A
    table spans its whole range at once, so it serves every chunk of a record, every pass of
    an iteration, every case of a batch, and, through a cache of the process keyed by
    the matrices, every later simulation of the same system.
    """

    direct = False
    """Every length may take a table (:class:`DirectTables`: none)."""

    def __init__(self, a0: np.ndarray, a1: np.ndarray, k_range: tuple[float, float]):
        self.a0, self.a1 = a0, a1
        self.k_range = (float(k_range[0]), float(k_range[1]))
        self._key = hash((a0.shape, a0.tobytes(), a1.tobytes()))

    def _table(self, kind: type, tau: float, lo: float, hi: float) -> ExpTable:
        if hi - lo > 1e-14 * max(abs(hi), 1.0):
            # (one stiffness value keeps its one exponential: exact, no interpolation)
            lo, hi = _outward(lo, hi)
        # lengths equal to round-off share a table: keyed in attoseconds
        key = (self._key, kind.__name__, round(tau * 1e18), lo, hi)
        with _CACHE_LOCK:
            table = _CACHE.get(key)
            if table is not None:
                _CACHE.move_to_end(key)
                return table
        table = kind(self.a0, self.a1, tau, lo, hi)
        with _CACHE_LOCK:
            _CACHE[key] = table
            while len(_CACHE) > _CACHE_SIZE:
                _CACHE.popitem(last=False)
        return table

    def get(self, tau: float, *values: np.ndarray, linear: bool = False) -> ExpTable:
        """The table of length ``tau`` [s] that holds every value of ``values`` [N/m]:
        a CF4 exponential's, or with ``linear`` a :class:`LinearTable`."""
        kind = LinearTable if linear else ExpTable
        k_min, k_max = self.k_range
        if linear:
            lo, hi = k_min, k_max
        else:
            lo = min(2 * (A2 * k_min + A1 * k_max), k_min)
            hi = max(2 * (A2 * k_max + A1 * k_min), k_max)
        table = self._table(kind, tau, lo, hi)
        present = [v for v in values if np.size(v)]
        if not present:
            return table
        v_lo = min(float(np.min(v)) for v in present)
        v_hi = max(float(np.max(v)) for v in present)
        if v_lo >= table.lo and v_hi <= table.hi:
            return table
        # a value outside the schedule's range: a table of its own rather than an
        # extrapolation of the interpolant
        return self._table(kind, tau, min(v_lo, lo), max(v_hi, hi))


class _DirectExp:
    """``exp(tau (A0 + kappa A1))`` computed for each ``kappa``: a table's interface for
    a length met once (a piece cut at a switching instant)."""

    def __init__(self, a0: np.ndarray, a1: np.ndarray, tau: float):
        self.a0, self.a1, self.tau = a0, a1, tau

    def __call__(self, kappa: np.ndarray) -> np.ndarray:
        kappa = np.asarray(kappa, dtype=float)
        a = self.tau * (self.a0[None] + kappa.ravel()[:, None, None] * self.a1[None])
        return expm_balanced(a).reshape(*kappa.shape, *self.a0.shape)


class DirectTables:
    """:class:`Tables`' interface for intervals of a length met once: their steps are
    CF4 steps exponentiated directly (``direct``: no table of their length pays), the
    tail's maps (whose length the stiff rates fix, not the interval) come from
    ``tables``."""

    direct = True

    def __init__(self, a0: np.ndarray, a1: np.ndarray, tables: Tables):
        self.a0, self.a1, self.tables = a0, a1, tables

    def get(self, tau: float, *values: np.ndarray, linear: bool = False) -> object:
        if linear:
            return self.tables.get(tau, *values, linear=True)
        return _DirectExp(self.a0, self.a1, tau)
