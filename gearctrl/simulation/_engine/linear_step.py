"""The engine's step: exact at the step's mean stiffness, exact to first order in its trend.

Over a step of length ``h`` the stiffness is ``k(s) = kbar + kdot (s - h/2) + r(s)``,
``kbar`` its mean and ``kdot`` its trend (``12 / h**3`` times its first moment about
the centre), so that ``r`` has neither mean nor trend. The step's map is the
time-ordered exponential of ``A(k(s)) = a0 + k(s) a1``; expanded about ``A(kbar)``
(the Dyson series) it is

    Phi = T0 + kdot T1 + (second order in k - kbar) + (first order in r),
    T0 = exp(h A(kbar)),   T1 = int_0^h exp((h - s) A) a1 exp(s A) (s - h/2) ds,

``A = A(kbar)``. ``T0`` and ``T1`` come from one block exponential
(:func:`~.expm.dyson_terms`) and are tabulated in ``kbar`` (:class:`~.expm.LinearTable`),
so a step costs one interpolation and no product (a CF4 step: two interpolations and a
product). For the well-resolved modes both neglected terms are of fifth order in ``h``
per step, as for a fourth-order Magnus scheme: ``r`` is orthogonal to ``1`` and ``s``,
so its first-order term starts at ``h**5``, and the second-order term vanishes for
commuting matrices (the deviation has zero mean), leaving a commutator that adds a
power of ``h``; that term goes with the square of ``|a1| |k - kbar| h**2`` (the mesh
mode's squared frequency times the relative deviation times ``h**2``: 1e-5 to 1e-4 over
a 5 us step of a mesh curve). Unlike CF4's frozen exponentials, the first-order
term follows every mode however stiff: a stiff coupling lags its moving equilibrium by
``1 / rate``, as it physically does, where CF4 leaves it on the equilibrium of an
instant inside the step. What such a mode keeps at the step's end is its response to
the curvature ``r``, which the stiff tail at the sample instant removes
(:mod:`.pieces`). On the baseline's matrices one step errs 1.9e-5, 1.7e-6, 1.1e-7 and
8.5e-9 at 16, 8, 4 and 2 us, where CF4's error stops falling at 1.3e-6
(``tests/test_engine.py``).

The mean and trend come from three Gauss-Legendre nodes, exact for a stiffness
polynomial of degree five over the step (two nodes, exact to degree three, left twice
the step error on the energy-method curves).

This is the only place the step is written; :mod:`.maps` steps every substep with it,
and CF4 (:mod:`.cf4`) the pieces of other lengths (no table of their block exponential
pays) and a general ``A(t)``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["NODES", "moments", "line_nodes"]

_X = np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
_W = np.array([5.0, 8.0, 5.0]) / 18.0

NODES = 0.5 + 0.5 * _X
"""The three Gauss-Legendre nodes of one step, as shares of its length."""


def moments(values: np.ndarray, h: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """The mean [N/m] and trend [N/m per s] of the stiffness over steps of length ``h``
    [s] (scalar, or broadcasting with ``values[..., 0]``), from its ``values`` (..., 3)
    at :data:`NODES`."""
    return values @ _W, (6.0 / np.asarray(h, dtype=float)) * (values @ (_W * _X))


def line_nodes(kbar: np.ndarray, kdot: np.ndarray, h: np.ndarray | float,
               shares: np.ndarray) -> np.ndarray:
    """[N/m] The straight line of mean ``kbar`` and trend ``kdot`` at ``shares`` of steps
    of length ``h`` [s]: (..., len(shares))."""
    h = np.asarray(h, dtype=float)[..., None]
    return kbar[..., None] + kdot[..., None] * (np.asarray(shares) - 0.5) * h
