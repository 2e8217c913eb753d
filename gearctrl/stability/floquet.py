"""Floquet multipliers of the gearbox and of any periodic linear system.

At constant input speed the mesh stiffness makes the gearbox a linear time-periodic
system with the period of one pinion revolution ``T = 1 / input_speed`` (the period of
a cracked mesh; a healthy mesh repeats every mesh period ``T / n_pinion``). Floquet
theory: the free vibration over one period is ``z(T) = Phi z(0)`` with the monodromy
matrix ``Phi``; its eigenvalues ``mu`` (the Floquet multipliers) decide stability. The
free vibration decays if every ``|mu| < 1``; a multiplier outside the unit circle marks a
parametric instability, where the stiffness variation pumps energy into a mode (the
first tongue of a mode at ``w_n`` lies near mesh frequencies ``2 w_n / j``).

- :func:`floquet` takes the monodromy matrix from the simulator
  (:func:`gearctrl.simulation.monodromy`, rigid rotation removed: 10 multipliers for the
  6-DOF model) and returns a :class:`FloquetResult`.
- :func:`monodromy_matrix` is the fourth-order commutator-free Magnus scheme (CF4, the
  coefficients of the shared engine) for any periodic ``x' = A(t) x``: the reference
  the gearbox path is checked against, and the tool for small models such as the
  Mathieu oscillator.

See ``docs/stability.md``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .._validate import check_finite_array, check_in_range, check_positive
from ..gearbox import Gearbox
from ..mesh import MeshStiffness
from ..simulation._engine.cf4 import NODES, step_maps
from ..simulation._engine.expm import expm
from ..simulation._engine.pieces import Cuts, period_pieces
from ..simulation._engine.system import check_gearbox_mesh

__all__ = ["FloquetResult", "floquet", "monodromy_matrix"]

_RESOLUTION = 1e-10
"""Multipliers below this fraction of ``||Phi||_2`` are round-off (not resolved)."""


# =====================================================================================
# Floquet multipliers
# =====================================================================================
@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers and exponents of a linear time-periodic system.

    Attributes
    ----------
    monodromy : ndarray, shape (n, n)
        The monodromy matrix ``Phi``: the free response over one period,
        ``z(t + T) = Phi z(t)``. For a gearbox, (10, 10) in the mass-normalised elastic
        coordinates of :func:`gearctrl.simulation.monodromy`.
    multipliers : ndarray, shape (n,), complex
        Eigenvalues of ``Phi``, by decreasing modulus (a conjugate pair: positive
        imaginary part first).
    exponents : ndarray, shape (n,), complex
        [1/s] Floquet exponents ``log(mu) / T`` on the principal branch of the
        logarithm: imaginary parts in ``(-pi / T, pi / T]``, i.e. defined modulo the
        period's angular frequency ``2 pi / T``. The real part is the mean decay (< 0)
        or growth rate of the Floquet mode. Where ``resolved`` is False the real part
        is only an upper bound (see there); a multiplier that is exactly 0 is taken at
        the smallest positive double, 2.2e-308, for its logarithm.
    resolved : ndarray, shape (n,), bool
        Multipliers above ``1e-10 * ||Phi||_2``. Below it a multiplier is round-off
        of modes that decay by more than ten decades per period (the stiff coupling
        modes of the gearbox decay by e^-40000 per revolution); its exponent is not
        meaningful.
    max_multiplier : float
        Largest modulus ``max |mu|`` (the spectral radius of ``Phi``).
    stable : bool
        ``max_multiplier < 1 - tol``: every free vibration decays (asymptotic
        stability). An undamped oscillator sits on the unit circle and is not stable
        in this sense.
    period : float
        [s] The period ``T``; for a gearbox one pinion revolution ``1 / input_speed``.
    tol : float
        Margin below 1 that ``stable`` demands (for round-off).

    Examples
    --------
    An LTI system is periodic with any period; its multipliers are ``exp(lambda T)``:

    >>> import numpy as np, scipy.linalg
    >>> from gearctrl.stability import FloquetResult
    >>> a = np.array([[0.0, 1.0], [-4.0, -0.4]])  # w_n = 2 rad/s, zeta = 0.1
    >>> res = FloquetResult.from_monodromy(scipy.linalg.expm(a * 0.5), period=0.5)
    >>> res.stable, round(res.max_multiplier, 4), round(float(np.exp(-0.2 * 0.5)), 4)
    (True, 0.9048, 0.9048)
    >>> res.exponents.round(4)  # [1/s] the eigenvalues -0.2 +- 1.99j of a
    array([-0.2+1.99j, -0.2-1.99j])
    >>> res
    FloquetResult(max_multiplier=0.904837, stable=True, period=0.5 s, 2 multipliers)
    """

    monodromy: np.ndarray
    multipliers: np.ndarray
    exponents: np.ndarray
    resolved: np.ndarray
    max_multiplier: float
    stable: bool
    period: float
    tol: float

    def __repr__(self) -> str:
        return (f"FloquetResult(max_multiplier={self.max_multiplier:.6g}, "
                f"stable={self.stable}, period={self.period:.6g} s, "
                f"{self.multipliers.size} multipliers)")

    @classmethod
    def from_monodromy(
        cls, monodromy: object, period: float, *, tol: float = 1e-9
    ) -> FloquetResult:
        """Multipliers, exponents and stability from a monodromy matrix.

        Parameters
        ----------
        monodromy : array_like, shape (n, n)
            Real monodromy matrix over one period.
        period : float
            [s] The period.
        tol : float, default 1e-9
            ``stable`` demands ``max |mu| < 1 - tol``; in [0, 0.5].

        Returns
        -------
        FloquetResult

        Examples
        --------
        >>> import numpy as np
        >>> from gearctrl.stability import FloquetResult
        >>> res = FloquetResult.from_monodromy(np.diag([1.5, 0.5]), period=0.1)
        >>> res.stable, res.max_multiplier, res.exponents.real.round(3)  # ln(1.5)/0.1
        (False, 1.5, array([ 4.055, -6.931]))
        """
        phi = check_finite_array("monodromy", monodromy, ndim=2)
        if phi.shape[0] != phi.shape[1] or phi.shape[0] == 0:
            raise ValueError(f"monodromy must be a square matrix, got shape {phi.shape}")
        if phi.dtype.kind == "c":
            raise TypeError("monodromy must be real (the state matrix is real)")
        period = check_positive("period", period)
        tol = check_in_range("tol", tol, 0.0, 0.5)
        mu = scipy.linalg.eigvals(phi)
        # Largest modulus first; a conjugate pair puts its positive-imaginary member first.
        order = np.lexsort((-mu.imag, -np.abs(mu)))
        mu = mu[order]
        modulus = np.abs(mu)
        # Multipliers of strongly damped modes are exp(-rate T), far below round-off of the
        # largest ones: eig returns noise for them, so they are flagged as unresolved.
        resolved = modulus > _RESOLUTION * np.linalg.norm(phi, 2)
        # A zero multiplier has no logarithm: the smallest normal double stands in, giving a
        # very negative (finite) exponent.
        floor = np.finfo(float).tiny
        safe = np.where(modulus > 0.0, mu, floor)
        # Floquet exponents lambda = log(mu) / T, defined modulo 2 pi i / T (principal branch).
        exponents = np.log(safe.astype(complex)) / period
        max_mu = float(modulus.max())
        phi = phi.copy()
        for arr in (phi, mu, exponents, resolved):
            arr.setflags(write=False)
        return cls(
            monodromy=phi,
            multipliers=mu,
            exponents=exponents,
            resolved=resolved,
            max_multiplier=max_mu,
            # Strictly inside the unit circle by tol: a multiplier of 1 to round-off (an undamped
            # mode) is not counted as stable.
            stable=bool(max_mu < 1.0 - tol),
            period=period,
            tol=tol,
        )

    @property
    def growth_rate(self) -> float:
        """[1/s] Largest real part of the exponents, ``log(max_multiplier) / period``.

        Negative for a stable system: the slowest free vibration decays like
        ``exp(growth_rate t)``. Unlike ``max_multiplier`` it does not depend on the
        length of the period for an LTI system.

        Examples
        --------
        >>> import numpy as np
        >>> from gearctrl.stability import FloquetResult
        >>> FloquetResult.from_monodromy(np.diag([np.exp(-0.3), 0.1]), period=2.0).growth_rate
        -0.15
        """
        return math.log(max(self.max_multiplier, np.finfo(float).tiny)) / self.period


def monodromy_matrix(
    state_matrix: Callable[[float], object],
    period: float,
    *,
    breakpoints: object = None,
    max_step: float | None = None,
) -> np.ndarray:
    """Monodromy matrix of any periodic linear system ``x' = A(t) x``, by CF4 Magnus.

    The fourth-order commutator-free Magnus scheme of :mod:`gearctrl.simulation` (Blanes &
    Moan 2006): each step of length ``h`` from ``t`` is
    ``exp(h (a1 A1 + a2 A2)) exp(h (a2 A1 + a1 A2))`` with ``A1, A2`` the state
    matrix at the Gauss-Legendre nodes ``t + (1/2 -+ sqrt(3)/6) h`` and
    ``a1,2 = 1/4 -+ sqrt(3)/6``; exact for a constant ``A`` and stable for any. Steps
    never straddle a breakpoint (a jump of ``A``), where the order would drop.

    Parameters
    ----------
    state_matrix : callable
        ``state_matrix(t)`` -> (n, n) real array, ``t`` [s] in ``[0, period)``; it is
        never evaluated at a breakpoint.
    period : float
        [s] Period of ``A(t)``.
    breakpoints : array_like, optional
        [s] Times in ``[0, period)`` where ``A(t)`` jumps.
    max_step : float, optional
        [s] Longest step; default ``period / 256``.

    Returns
    -------
    numpy.ndarray, shape (n, n)
        ``Phi`` with ``x(period) = Phi x(0)``.

    Raises
    ------
    ValueError
        If ``period`` or ``max_step`` is not positive, a breakpoint lies outside
        ``[0, period)``, or ``state_matrix`` returns a non-square, non-finite or
        inconsistently sized matrix.

    See Also
    --------
    gearctrl.simulation.monodromy : the gearbox's monodromy matrix (same scheme, fast path).
    FloquetResult.from_monodromy : multipliers and stability from the result.

    Examples
    --------
    The Mathieu oscillator ``x'' + w_n^2 (1 + eps cos(w_p t)) x = 0`` is unstable
    (a multiplier outside the unit circle) at the centre of its first tongue,
    ``w_p = 2 w_n``, and stable well away from it:

    >>> import numpy as np
    >>> from gearctrl.stability import FloquetResult, monodromy_matrix
    >>> w_n, eps = 1.0, 0.2
    >>> def mathieu(w_p):
    ...     def a(t):
    ...         return np.array([[0.0, 1.0], [-w_n**2 * (1 + eps * np.cos(w_p * t)), 0.0]])
    ...     period = 2 * np.pi / w_p
    ...     return FloquetResult.from_monodromy(monodromy_matrix(a, period), period)
    >>> round(mathieu(2.0).max_multiplier, 3)  # |mu| > 1: parametric resonance
    1.17
    >>> round(mathieu(2.6).max_multiplier, 6)  # on the unit circle (undamped, stable)
    1.0
    """
    if not callable(state_matrix):
        raise TypeError(f"state_matrix must be callable t -> A(t), got {state_matrix!r}")
    period = check_positive("period", period)
    step = period / 256.0 if max_step is None else check_positive("max_step", max_step)
    if breakpoints is None:
        bps = np.empty(0)
    else:
        bps = check_finite_array("breakpoints", breakpoints).ravel()
        if bps.size and (bps.min() < 0.0 or bps.max() >= period):
            raise ValueError(
                f"breakpoints must lie in [0, period) = [0, {period:g}) s, got values from "
                f"{bps.min():g} to {bps.max():g}"
            )
    # Steps never cross a breakpoint: a CF4 step assumes A(t) smooth within it, and a
    # jump inside would spoil the fourth order. The period is one interval of the
    # engine's piece grid, cut at the breakpoints, without a stiff tail.
    cuts = Cuts(np.zeros(bps.size, dtype=int), np.sort(bps), np.ones(bps.size, dtype=bool))
    pieces = period_pieces(np.zeros(1), period, cuts, step)
    if pieces.split[0]:
        t0, h = pieces.piece_start, pieces.piece_length
    else:
        t0, h = pieces.h * np.arange(pieces.substeps), np.full(pieces.substeps, pieces.h)
    # The two Gauss-Legendre nodes of every step, where A(t) is sampled once.
    a1 = _evaluate(state_matrix, t0 + NODES[0] * h)
    a2 = _evaluate(state_matrix, t0 + NODES[1] * h, shape=a1.shape[1:])
    steps = step_maps(a1, a2, h, expm)
    phi = np.eye(a1.shape[-1])
    # The monodromy is the ordered product of the step maps, later steps on the left.
    for e in steps:
        phi = e @ phi
    if not np.all(np.isfinite(phi)):
        raise ValueError("the monodromy matrix is not finite")
    return phi


def _evaluate(
    state_matrix: Callable[[float], object], times: np.ndarray, shape: tuple | None = None
) -> np.ndarray:
    out = []
    for t in times:
        a = np.asarray(state_matrix(float(t)))
        if a.dtype.kind not in "biuf":
            raise TypeError(f"state_matrix({t:g}) must be a real array, got dtype {a.dtype}")
        if a.ndim != 2 or a.shape[0] != a.shape[1]:
            raise ValueError(f"state_matrix({t:g}) must be a square matrix, got shape {a.shape}")
        if shape is None:
            shape = a.shape
        if a.shape != shape:
            raise ValueError(
                f"state_matrix({t:g}) has shape {a.shape}, earlier calls gave {shape}"
            )
        if not np.all(np.isfinite(a)):
            raise ValueError(f"state_matrix({t:g}) contains NaN or inf values")
        out.append(a.astype(float))
    return np.stack(out)


def _check_pair(gearbox: object, mesh: object) -> None:
    # the one gearbox/mesh check of the package: types, tooth count and the pair itself
    check_gearbox_mesh(gearbox, mesh)


def floquet(
    gearbox: Gearbox, mesh: MeshStiffness, *, fs: float | None = None, tol: float = 1e-9
) -> FloquetResult:
    """Floquet multipliers and stability of the gearbox at its input speed.

    The monodromy matrix over the period of the mesh curve, ``T = mesh.revolutions /
    gearbox.input_speed`` (one pinion revolution; the hunting period
    ``n_gear / gcd(n_pinion, n_gear)`` revolutions for a curve with a gear-tooth fault),
    comes from :func:`gearctrl.simulation.monodromy`, the maps of the exact simulator, with
    the free rotation removed: 10 multipliers for the 6-DOF model (the free rotation
    would add two equal to 1). A healthy mesh repeats every mesh period; its
    multipliers over a revolution are the mesh-period ones to the power ``n_pinion``.

    Parameters
    ----------
    gearbox : Gearbox
        The operating speed is ``gearbox.input_speed`` [Hz].
    mesh : MeshStiffness
        Mesh stiffness curve of this gear pair (one revolution or a hunting period).
    fs : float, optional
        [Hz] Build the period from the sample intervals at this rate (as
        :func:`gearctrl.simulation.simulate` does); default steps of at most 10 us.
    tol : float, default 1e-9
        ``stable`` demands ``max |mu| < 1 - tol``.

    Returns
    -------
    FloquetResult
        ``period`` is ``mesh.revolutions / input_speed`` [s]; ``exponents`` [1/s] on
        the principal branch (the same exponents for a curve and its copy over R
        revolutions: the multipliers are raised to the power R, the period R times
        longer).

    Raises
    ------
    ValueError
        If the mesh is for another pinion or ``fs``/``tol`` are out of range.

    See Also
    --------
    speed_sweep : the largest multiplier and the response over a range of speeds.
    gearctrl.simulation.monodromy : the matrix and its coordinates.

    Examples
    --------
    The printed damping makes the baseline gearbox strongly stable. The largest
    multipliers belong to the slow coupling twist (poles at -0.088 1/s), the next two
    to the overdamped modes with poles at -365.7 and -368.6 1/s; the exponents give
    those rates back:

    >>> import numpy as np, gearctrl as gc
    >>> from gearctrl.stability import floquet
    >>> box = gc.baseline()
    >>> res = floquet(box, gc.mesh_stiffness(box.pair))
    >>> res.monodromy.shape, res.stable, round(res.max_multiplier, 5)
    ((10, 10), True, 0.99707)
    >>> [round(float(e), 1) for e in res.exponents.real[:4]]  # [1/s]
    [-0.1, -0.1, -365.7, -368.6]
    """
    _check_pair(gearbox, mesh)
    from ..simulation import monodromy

    phi = monodromy(gearbox, mesh, fs=fs)
    # The period of the parametric excitation is taken as the curve's period: one pinion
    # revolution, which also covers a curve that is not periodic per mesh period (a
    # cracked pinion tooth), or the hunting period of a gear-tooth fault.
    return FloquetResult.from_monodromy(phi, mesh.revolutions / gearbox.input_speed,
                                        tol=tol)


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, ...)
    return list(__all__)
