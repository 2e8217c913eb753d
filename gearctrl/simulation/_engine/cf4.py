"""CF4, the fourth-order commutator-free Magnus scheme: its nodes, weights and substeps.

A CF4 step of length ``h`` from ``t`` (Blanes & Moan 2006; Alvermann & Fehske 2011) is

    Psi(h) = exp(h (A1 A(t + C1 h) + A2 A(t + C2 h))) exp(h (A2 A(t + C1 h) + A1 A(t + C2 h)))

(right factor first), with the two-point Gauss-Legendre nodes ``C1 < C2`` on [0, 1] and
the weights ``A1 + A2 = 1/2``: each exponential covers half a step of the averaged
matrix, and the pair reproduces the Magnus expansion to O(h**5) per step without
commutators. Exact for a constant ``A``, stable for any.

This is the only place the scheme is written. The engine steps its substeps with the
linear step (:mod:`.linear_step`) and takes CF4 for the pieces of other lengths (cut at
jumps, at a sampled curve's steep ramps, at controller ticks), whose block exponential
would take about five times as long as CF4's two; the general monodromy of
:func:`gearctrl.stability.monodromy_matrix` steps any ``A(t)`` with it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["C1", "C2", "A1", "A2", "NODES", "kappas", "step_maps"]

_SQRT3 = math.sqrt(3.0)
C1, C2 = 0.5 - _SQRT3 / 6.0, 0.5 + _SQRT3 / 6.0
A1, A2 = 0.25 - _SQRT3 / 6.0, 0.25 + _SQRT3 / 6.0
NODES = np.array([C1, C2])
"""The Gauss-Legendre nodes of one step, as shares of its length."""


def kappas(k_c1: np.ndarray, k_c2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """[N/m] Effective stiffness of the two CF4 exponentials of an affine ``A(k)``, in
    the order they are applied.

    For ``A(k) = A0 + k A1``: ``h (A2 A(k_c1) + A1 A(k_c2)) = (h / 2) A(kappa)`` with
    ``kappa = 2 (A2 k_c1 + A1 k_c2)``, because ``A1 + A2 = 1/2``; the first exponential
    weights the earlier node more. So each exponential is that of the affine matrix at one
    scalar stiffness over half the step, which is what lets a table in ``kappa`` serve
    every step.
    """
    return 2.0 * (A2 * k_c1 + A1 * k_c2), 2.0 * (A1 * k_c1 + A2 * k_c2)


def step_maps(a_c1: np.ndarray, a_c2: np.ndarray, h: np.ndarray,
              exponential: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """CF4 maps (n, N, N) of steps of lengths ``h`` (n,) of a general ``A(t)``, from the
    matrices at their two nodes ``a_c1``, ``a_c2`` (n, N, N), with the batched matrix
    exponential ``exponential`` (:func:`~.expm.expm`)."""
    hh = np.asarray(h, dtype=float)[:, None, None]
    first = exponential(hh * (A2 * a_c1 + A1 * a_c2))
    second = exponential(hh * (A1 * a_c1 + A2 * a_c2))
    return second @ first
