"""One level of the discrete wavelet detail, reconstructed in time: :func:`dwt_detail`."""

from __future__ import annotations

import numpy as np
import pywt

from .._validate import check_axis, check_integer
from ._common import real_signal

__all__ = ["dwt_detail"]


def __dir__() -> list[str]:
    return sorted(__all__)


def _check_wavelet(wavelet: object) -> pywt.Wavelet:
    if isinstance(wavelet, pywt.Wavelet):
        return wavelet
    if not isinstance(wavelet, str) or wavelet not in pywt.wavelist(kind="discrete"):
        raise ValueError(
            f"wavelet={wavelet!r} is not a recognized discrete wavelet; the supported names "
            "are listed by pywt.wavelist(kind='discrete')"
        )
    return pywt.Wavelet(wavelet)



def dwt_detail(
    x: object,
    *,
    wavelet: str | pywt.Wavelet = "db4",
    level: int = 4,
    mode: str = "periodization",
    axis: int = -1,
) -> np.ndarray:
    """Level-``level`` detail of the discrete wavelet transform, reconstructed in time.

    ``pywt.wavedec(x, wavelet, mode, level)`` gives ``[cA_L, cD_L, ..., cD_1]``; every
    coefficient array except ``cD_L`` is zeroed and ``pywt.waverec`` maps the result
    back to time, trimmed to the length of ``x``. The detail at level ``L`` holds
    roughly the band ``fs / 2**(L+1) .. fs / 2**L``.

    Parameters
    ----------
    x : array_like
        Real signal(s), time along ``axis``.
    wavelet : str or pywt.Wavelet, default "db4"
        A discrete wavelet, see ``pywt.wavelist(kind='discrete')``.
    level : int, default 4
        Decomposition level ``L >= 1``, at most ``pywt.dwt_max_level(len, wavelet)``,
        i.e. ``x`` needs ``(filter_length - 1) * 2**L`` samples (7 * 2**L for db4).
    mode : str, default "periodization"
        Signal extension mode (``pywt.Modes.modes``). The default treats ``x`` as
        periodic, right for one averaged revolution: no edge effect at the entry of
        tooth 0, which is the first point. Use a length divisible by ``2**L`` to avoid
        padding.
    axis : int, default -1
        Time axis.

    Returns
    -------
    numpy.ndarray
        The reconstructed detail, same shape as ``x``.

    Raises
    ------
    ValueError
        On an unknown wavelet or mode, or a signal too short for ``level``.

    Examples
    --------
    Level 1 of a 256-point record holds the upper half band: a tone at 0.4 fs is in it,
    a tone at 0.05 fs is not:

    >>> import numpy as np
    >>> from gearctrl.signals import dwt_detail
    >>> n = np.arange(256)
    >>> high, low = np.cos(2 * np.pi * 0.4 * n), np.cos(2 * np.pi * 0.05 * n)
    >>> d1 = dwt_detail(high + low, wavelet="db4", level=1)
    >>> bool(np.std(d1 - high) < 0.1 * np.std(high))
    True
    """
    arr = real_signal("x", x)
    ax = check_axis("axis", axis, arr.ndim)
    w = checked_wavelet(wavelet, mode)
    level = checked_level(level, w, arr.shape[ax])
    return detail_of(pywt.wavedec(arr, w, mode=mode, level=level, axis=ax), level, w,
                     mode=mode, axis=ax, n_samples=arr.shape[ax])


def checked_wavelet(wavelet: object, mode: str) -> pywt.Wavelet:
    """The wavelet, its extension mode checked (private to gearctrl)."""
    w = _check_wavelet(wavelet)
    if mode not in pywt.Modes.modes:
        raise ValueError(f"mode must be one of {pywt.Modes.modes}, got {mode!r}")
    return w


def checked_level(level: object, wavelet: pywt.Wavelet, n_samples: int) -> int:
    """The decomposition level, checked against ``n_samples`` (private to gearctrl)."""
    level = check_integer("level", level, minimum=1)
    # pywt's own limit: beyond it the filter is longer than the coefficients of the
    # level, and the detail band is dominated by boundary effects.
    max_level = pywt.dwt_max_level(n_samples, wavelet.dec_len)
    if level > max_level:
        raise ValueError(
            f"level={level} is too deep for {n_samples} samples: "
            f"pywt.dwt_max_level({n_samples}, {wavelet.name!r}) = {max_level}; level "
            f"{level} needs at least {(wavelet.dec_len - 1) * 2**level} samples"
        )
    return level


def detail_of(coeffs: list[np.ndarray], level: int, wavelet: pywt.Wavelet, *, mode: str,
              axis: int, n_samples: int) -> np.ndarray:
    """The level-``level`` detail in time from ``pywt.wavedec``'s output of any depth
    ``D >= level``, ``[cA_D, cD_D, ..., cD_1]`` (private to gearctrl).

    The details of levels up to ``level`` do not depend on how much deeper the
    decomposition went (each level transforms the approximation above it), so one
    decomposition serves every level, bit for bit what a decomposition to ``level``
    gives."""
    depth = len(coeffs) - 1
    # cD_L, with every other coefficient of a level-L decomposition zeroed: the octave
    # band fs / 2**(L + 1) .. fs / 2**L; cA_L has the shape of cD_L
    d_level = coeffs[depth - level + 1]
    kept = [np.zeros_like(d_level), d_level]
    kept += [np.zeros_like(c) for c in coeffs[depth - level + 2:]]
    rec = pywt.waverec(kept, wavelet, mode=mode, axis=axis)
    # waverec may return one extra sample for odd lengths; trim to the input length.
    return np.take(rec, np.arange(n_samples), axis=axis)
