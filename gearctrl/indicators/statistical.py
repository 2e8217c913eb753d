"""Statistical indicators, on any signal: RMS, kurtosis, crest factor, DWT-RMS.

The paper applies them to the residual signal in the first three mesh cycles of the
cracked tooth (compose with :func:`gearctrl.signals.residual_signal` and
:func:`gearctrl.signals.mesh_cycle_window`, or call :func:`gearctrl.window_features`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pywt

from .._validate import safe_rms
from ..signals.wavelets import checked_level, checked_wavelet, detail_of
from ._common import derived, nonzero, normalised_moment, signal

__all__ = ["rms", "kurtosis", "crest_factor", "dwt_rms"]


def __dir__() -> list[str]:
    return sorted(__all__)


# -- statistical indicators --------------------------------------------------------------
def rms(x: object, *, axis: int = -1) -> np.ndarray:
    """Root mean square ``sqrt(mean(x**2))`` along ``axis``.

    Parameters
    ----------
    x : array_like
        Real signal(s).
    axis : int, default -1
        Axis reduced.

    Returns
    -------
    numpy.ndarray
        RMS value(s), the shape of ``x`` without ``axis`` (a 0-d array for 1-D ``x``).

    Examples
    --------
    A sine of amplitude 2 over whole periods has RMS ``2 / sqrt(2)``:

    >>> import numpy as np
    >>> from gearctrl.indicators import rms
    >>> t = np.arange(1000) / 1000.0
    >>> round(float(rms(2.0 * np.sin(2 * np.pi * 5 * t))), 6)
    1.414214
    """
    arr, ax = signal(x, axis)
    return safe_rms(arr, ax)


def kurtosis(x: object, *, axis: int = -1) -> np.ndarray:
    """Pearson kurtosis ``m4 / m2**2`` (3 for a Gaussian signal) along ``axis``.

    ``m_k`` are the population central moments of ``x`` (biased estimator, as
    ``scipy.stats.kurtosis(x, fisher=False, bias=True)``). The sampling standard error
    for Gaussian data of ``n`` samples is about ``sqrt(24 / n)``.

    Parameters
    ----------
    x : array_like
        Real signal(s), at least 2 samples along ``axis``.
    axis : int, default -1
        Axis reduced.

    Returns
    -------
    numpy.ndarray
        Kurtosis value(s), the shape of ``x`` without ``axis``.

    Raises
    ------
    ValueError
        For NaN/inf samples or a constant signal.

    Examples
    --------
    A sine has kurtosis 1.5; an impulse train (a fraction ``p = 0.01`` of ones) is
    peaky, kurtosis ``(1 - 3 p (1 - p)) / (p (1 - p)) = 98.01``:

    >>> import numpy as np
    >>> from gearctrl.indicators import kurtosis
    >>> t = np.arange(1000) / 1000.0
    >>> round(float(kurtosis(np.sin(2 * np.pi * 5 * t))), 6)
    1.5
    >>> impulses = np.zeros(1000)
    >>> impulses[::100] = 1.0
    >>> round(float(kurtosis(impulses)), 3)
    98.01
    """
    arr, ax = signal(x, axis, min_length=2)
    return normalised_moment(arr, ax, 4)


def crest_factor(x: object, *, axis: int = -1) -> np.ndarray:
    """Crest factor ``max|x| / rms(x)`` along ``axis``.

    Parameters
    ----------
    x : array_like
        Real signal(s).
    axis : int, default -1
        Axis reduced.

    Returns
    -------
    numpy.ndarray
        Crest factor(s) (>= 1), the shape of ``x`` without ``axis``.

    Raises
    ------
    ValueError
        For NaN/inf samples or an all-zero signal.

    Examples
    --------
    ``sqrt(2)`` for a sine, 1 for a square wave:

    >>> import numpy as np
    >>> from gearctrl.indicators import crest_factor
    >>> t = np.arange(1000) / 1000.0
    >>> round(float(crest_factor(np.sin(2 * np.pi * 5 * t + 0.5 * np.pi))), 6)
    1.414214
    >>> float(crest_factor(np.sign(np.sin(2 * np.pi * 5 * t + 0.1))))
    1.0
    """
    arr, ax = signal(x, axis)
    value = safe_rms(arr, ax)
    nonzero("crest_factor", value, "x is zero along axis")
    return np.max(np.abs(arr), axis=ax) / value


def dwt_rms(
    x: object,
    *,
    wavelet: str | pywt.Wavelet = "db4",
    level: int = 4,
    mode: str = "periodization",
    axis: int = -1,
    window: Callable[[np.ndarray], np.ndarray] | None = None,
) -> np.ndarray:
    """RMS of the level-``level`` wavelet detail of ``x``, reconstructed in time.

    ``rms(dwt_detail(x, wavelet=wavelet, level=level, mode=mode))``: the detail
    coefficients ``cD_L`` of ``pywt.wavedec`` are mapped back to time by ``pywt.waverec``
    with every other coefficient array zeroed (see
    :func:`gearctrl.signals.dwt_detail`). For the paper's DWT-RMS on the first mesh
    cycles, take the detail of the whole residual revolution first and window it after
    (``docs/indicators.md``): pass the window as ``window``, so the wavelet sees the
    periodic revolution and not the edges of a short window.

    Parameters
    ----------
    x : array_like
        Real signal(s), time along ``axis``.
    wavelet : str or pywt.Wavelet, default "db4"
        A discrete wavelet (``pywt.wavelist(kind='discrete')``).
    level : int, default 4
        Decomposition level, ``1 .. pywt.dwt_max_level(len, wavelet)``.
    mode : str, default "periodization"
        Signal extension (periodic, for one averaged revolution).
    axis : int, default -1
        Time axis, reduced.
    window : callable, optional
        ``window(detail)`` -> the part of the reconstructed detail the RMS is taken
        over, along ``axis`` (e.g. :func:`gearctrl.signals.mesh_cycle_window`); default
        all of it.

    Returns
    -------
    numpy.ndarray
        The RMS value(s), the shape of ``x`` without ``axis``.

    Raises
    ------
    ValueError
        On an unknown wavelet, or a signal shorter than ``level`` needs (the message
        gives ``pywt.dwt_max_level`` and the length needed).

    Examples
    --------
    An orthogonal wavelet splits white noise power in octaves: the level-1 detail
    carries half of it, the level-2 detail a quarter:

    >>> import numpy as np
    >>> from gearctrl.indicators import dwt_rms
    >>> noise = np.random.default_rng(0).standard_normal(2**16)
    >>> [round(float(dwt_rms(noise, level=k)) ** 2, 2) for k in (1, 2)]
    [0.5, 0.25]
    """
    w = checked_wavelet(wavelet, mode)
    # One decomposition to pywt's deepest level serves every level of one signal (the
    # levels of a study's features, inside shared_signals).
    arr, ax, coeffs = derived(x, axis, ("wavedec", w.name, tuple(w.dec_lo), mode),
                              lambda a, ax: pywt.wavedec(a, w, mode=mode, axis=ax),
                              min_length=1)
    level = checked_level(level, w, arr.shape[ax])
    # The detail is computed on the whole record and windowed afterwards: windowing first
    # would put the window's edges, not the signal, into the wavelet band.
    detail = detail_of(coeffs, level, w, mode=mode, axis=ax, n_samples=arr.shape[ax])
    if window is not None:
        detail = window(detail)
    return safe_rms(detail, ax)


