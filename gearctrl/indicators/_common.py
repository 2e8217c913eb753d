"""Moments, spectra and reference variances shared by the indicators (private to
:mod:`gearctrl.indicators`).

Moments are population (biased) moments of the mean-removed signal, as in the
literature; a signal whose variance is at rounding level is an error, not NaN.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable, Iterator

import numpy as np

from .._validate import check_axis, check_finite_array, check_signal, power_of_two_scale
from ..signals import Orders, difference_signal

__all__ = [
    "shared_signals",
    "derived",
    "signal",
    "nonzero",
    "central_moments",
    "normalised_moment",
    "difference_moment",
    "order_amplitudes",
    "reference_variance",
]

# Machine epsilon of float64, the unit of the rounding floors below.
_EPS = np.finfo(float).eps


_SCOPE = threading.local()


@contextlib.contextmanager
def shared_signals() -> Iterator[None]:
    """Within the block, indicators of one array object share what they derive from it
    (:func:`derived`): the checked copy, its difference and regular signals.
    :func:`~gearctrl.indicators.window_features` evaluates a dozen indicators of one
    average, four of them (FM4, M6A, M8A, the energy ratio) on its difference signal.
    The array must not change inside the block."""
    outer = getattr(_SCOPE, "memo", None)
    if outer is None:
        _SCOPE.memo = {}
    try:
        yield
    finally:
        if outer is None:
            _SCOPE.memo = None


def derived(x: object, axis: int, kind: tuple, make: Callable[[np.ndarray, int], object],
            *, min_length: int = 4) -> tuple[np.ndarray, int, object]:
    """``(arr, ax, make(arr, ax))``: ``x`` checked (:func:`signal`) and what ``make``
    derives from it, called once per ``x`` object, axis and ``kind`` (hashable: what
    is derived and from which options) inside :func:`shared_signals`, at every call
    outside it."""
    memo = getattr(_SCOPE, "memo", None)
    key = (id(x), axis, kind, min_length)
    if memo is not None:
        hit = memo.get(key)
        if hit is not None and hit[0] is x:  # the memo holds x: its id stays its own
            return hit[1], hit[2], hit[3]
    arr, ax = signal(x, axis, min_length=min_length)
    out = make(arr, ax)
    if memo is not None:
        memo[key] = (x, arr, ax, out)
    return arr, ax, out


def difference_moment(x: object, order: int, orders: Orders | int, axis: int) -> np.ndarray:
    """Normalised moment of the difference signal of a TSA (FM4, M6A, M8A)."""
    # FM4, M6A and M8A (Stewart 1977; Martin 1989) share one recipe: the normalised
    # moment of the difference signal, where a local tooth fault stands out as an
    # impulse once the regular meshing and its first sidebands are removed.
    arr, ax, d = derived(x, axis, ("difference", orders),
                         lambda a, ax: difference_signal(a, orders, axis=ax))
    return normalised_moment(d, ax, order, source=arr, what="the difference signal")


def signal(x: object, axis: int, *, min_length: int = 1) -> tuple[np.ndarray, int]:
    """The shared signal check (:func:`gearctrl._validate.check_signal`) with its axis."""
    return check_signal(x, axis, min_length=min_length)


def nonzero(name: str, value: np.ndarray, what: str, *, scale: object = 0.0) -> None:
    """Raise unless ``value`` is above rounding noise, ``1e-12 * scale``."""
    # 1e-12 of the reference scale: far above the rounding of sums of O(1) terms,
    # far below any physically meaningful content.
    if np.any(value <= 1e-12 * np.asarray(scale)):
        raise ValueError(f"{name} is undefined: {what}")


def central_moments(
    x: np.ndarray, axis: int, order: int, *, source: np.ndarray | None = None, what: str = "x"
) -> tuple[np.ndarray, np.ndarray]:
    """(m2, m_order) of ``x`` along ``axis``; raises if ``x`` is constant.

    ``x`` counts as constant when its variance is at rounding level: below
    ``(16 eps)**2`` times its mean square or, for a signal derived from ``source`` (a
    difference or residual signal), ``1e-24`` times the mean square of ``source``.
    """
    # Two-pass moments (mean first, then the centred powers): the one-pass
    # E[x**2] - E[x]**2 cancels catastrophically for signals with a large mean.
    centred = x - np.mean(x, axis=axis, keepdims=True)
    m2 = np.mean(centred**2, axis=axis)
    # A variance below (16 eps)**2 of the mean square is rounding of a constant signal,
    # not a signal. The source floor (1e-24 = (1e-12)**2 in power) catches a filtered
    # signal that is zero up to the FFT's rounding of a much larger input.
    floor = (16.0 * _EPS) ** 2 * np.mean(x**2, axis=axis)
    if source is not None:
        floor = np.maximum(floor, 1e-24 * np.mean(source**2, axis=axis))
    if np.any(m2 <= floor):
        raise ValueError(
            f"{what} has zero variance along axis, so its normalised moments are undefined"
        )
    return m2, np.mean(_integer_power(centred, order), axis=axis)


def _integer_power(x: np.ndarray, order: int) -> np.ndarray:
    """``x**order`` for an integer ``order >= 1`` by repeated squaring: a few
    multiplications per sample instead of numpy's general ``pow`` (which it calls for
    every exponent but 2), within a few rounding errors of it."""
    result = None
    square = x
    while True:
        if order & 1:
            result = square if result is None else result * square
        order >>= 1
        if not order:
            return result
        square = square * square


def normalised_moment(
    x: np.ndarray, axis: int, order: int, *, source: np.ndarray | None = None, what: str = "x"
) -> np.ndarray:
    """The normalised central moment ``m_order / m2**(order / 2)`` of ``x``."""
    # normalised moments do not depend on the scale: divide by a power of two near
    # max |x| first, so that x**order cannot overflow (kurtosis of 1e100 was NaN)
    scale = power_of_two_scale(x, axis)
    x = x / scale
    source = None if source is None else source / scale
    m2, mk = central_moments(x, axis, order, source=source, what=what)
    # Normalised central moment m_k / m2**(k/2): 3, 15 and 105 for a Gaussian at
    # k = 4, 6 and 8 (the double factorials (k - 1)!!).
    return mk / m2 ** (order / 2)


def order_amplitudes(arr: np.ndarray, axis: int) -> np.ndarray:
    """Single-sided amplitude of every order of one revolution along ``axis`` (moved last).

    ``2 |X_k| / N``, except order 0 and the Nyquist bin of an even ``N``, which have no
    mirror image and take ``|X_k| / N``: a cosine ``A cos(k angle)`` has amplitude ``A``.
    """
    n_points = arr.shape[axis]
    spectrum = np.abs(np.fft.rfft(np.moveaxis(arr, axis, -1), axis=-1))
    weight = np.full(spectrum.shape[-1], 2.0 / n_points)
    weight[0] = 1.0 / n_points
    if n_points % 2 == 0:
        weight[-1] = 1.0 / n_points
    return spectrum * weight


def reference_variance(
    m2: np.ndarray, ndim: int, axis: int, *, baseline_variance: object,
    history_axis: int | None, user_axis: int,
) -> np.ndarray:
    """The reference variance of NA4 and NB4: the record's own, a healthy baseline, or
    the running mean over a run's records so far (``history_axis`` of the input)."""
    if baseline_variance is not None and history_axis is not None:
        raise ValueError(
            "give either baseline_variance (fixed healthy reference) or history_axis "
            "(running mean of the run so far), not both"
        )
    if baseline_variance is not None:
        reference = check_finite_array("baseline_variance", baseline_variance)
        if np.any(reference <= 0.0):
            raise ValueError(f"baseline_variance must be > 0, got {baseline_variance!r}")
        return reference
    if history_axis is None:
        # Without a reference the variance is the record's own: NA4 / NB4 reduce to a
        # kurtosis (Zakrajsek's first reading of a run, M = 1).
        return m2
    hist = check_axis("history_axis", history_axis, ndim)
    if hist == axis:
        raise ValueError(
            f"history_axis={history_axis} is the revolution axis ({user_axis}); it must "
            "be another axis of x"
        )
    hist = hist if hist < axis else hist - 1  # its index once `axis` is reduced
    # Running mean of the variance over the records so far (the "run ensemble" of
    # Zakrajsek's NA4): cumsum / (1, 2, ...), the count shaped to broadcast along hist.
    count = np.arange(1, m2.shape[hist] + 1).reshape(
        [-1 if i == hist else 1 for i in range(m2.ndim)]
    )
    return np.cumsum(m2, axis=hist) / count


def __dir__() -> list[str]:
    return sorted(__all__)
