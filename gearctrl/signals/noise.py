"""White Gaussian noise at an exact signal-to-noise ratio: :func:`add_noise`, and the
time-synchronous average of that noise drawn directly: :func:`averaged_noise`."""

from __future__ import annotations

import numpy as np

from .._validate import (
    as_generator,
    as_numeric_array,
    check_axis,
    check_integer,
    distinct_view,
    power_of_two_scale,
)
from ._common import real_signal, response_record

__all__ = ["SNR_RANGE_DB", "add_noise", "averaged_noise"]


def __dir__() -> list[str]:
    return sorted(__all__)


SNR_RANGE_DB = (-100.0, 300.0)
"""[dB] The SNRs :func:`add_noise` accepts: beyond 300 dB the noise is below the double
precision of the signal (about 313 dB), below -100 dB the signal is 1e-10 of the noise
and the noise power 1e10 times the signal's (-4000 dB overflowed to inf)."""


def add_noise(x: object, snr_db: object, *, rng: object, axis: int = -1) -> np.ndarray:
    """Add white Gaussian noise at an exact signal-to-noise ratio.

    The signal power is the mean square of ``x`` along ``axis``. The noise is drawn from
    ``rng`` and then scaled so that *its sample power* along ``axis`` is exactly
    ``P_signal / 10**(snr_db / 10)``: the SNR of the result is the requested one by
    construction, not only in expectation.

    Parameters
    ----------
    x : array_like, control.TimeResponseData or control.NamedSignal
        Real signal(s), time along ``axis``; other axes are independent records. A
        python-control response or named signal with exactly one output is taken as
        that output (``TypeError`` naming ``res.outputs[i]`` otherwise).
    snr_db : float or array_like
        [dB] Signal-to-noise ratio ``10 log10(P_signal / P_noise)``, in
        ``gearctrl.signals.SNR_RANGE_DB`` = [-100, 300] dB. An array must broadcast against ``x``
        with ``axis`` removed (one SNR per record).
    rng : numpy.random.Generator or int
        Source of the noise (a seed makes a new ``numpy.random.default_rng(seed)``).
        The same seed and the same shape of ``x`` give the same noise.
    axis : int, default -1
        Time axis.

    Returns
    -------
    numpy.ndarray
        ``x`` plus the noise, same shape as ``x``.

    Raises
    ------
    ValueError
        If ``x`` holds NaN/inf, ``snr_db`` is not finite or outside
        [-100, 300] dB, a record has zero power (its SNR is undefined), or the
        noisy signal would overflow the float range.
    TypeError
        If ``snr_db`` is complex or not numeric.

    Examples
    --------
    A 1 V amplitude sine (power 0.5 V^2) at 20 dB gets noise of power exactly 0.005 V^2:

    >>> import numpy as np
    >>> from gearctrl.signals import add_noise
    >>> t = np.arange(1000) / 1000.0
    >>> x = np.sin(2 * np.pi * 50 * t)
    >>> y = add_noise(x, 20.0, rng=1)
    >>> float(np.mean((y - x) ** 2))
    0.005
    >>> bool(np.array_equal(y, add_noise(x, 20.0, rng=1)))
    True
    """
    arr, distinct, ax, noise_power, peak = _noise_power(x, snr_db, axis)
    out = as_generator(rng).standard_normal(arr.shape)
    # The noise is rescaled by its own sample power, not its expected power 1: the SNR of
    # each realisation is then exact rather than correct only on average. The sum of
    # squares without a squared copy, and the scaling and the sum in place: the noise
    # array is the largest one of a study, drawn once and touched as little as possible.
    along = np.moveaxis(out, ax, -1)
    noise_mean_square = np.einsum("...i,...i->...", along, along) / arr.shape[ax]
    scale = np.sqrt(noise_power / noise_mean_square) * np.squeeze(peak, ax)
    out *= np.expand_dims(scale, ax)
    out += arr
    if not np.all(np.isfinite(out)):
        raise ValueError(
            f"x plus noise at snr_db={snr_db!r} overflows the float range (max |x| = "
            f"{float(np.max(np.abs(distinct))):.3g}); rescale x"
        )
    return out


def _noise_power(x: object, snr_db: object, axis: int
                 ) -> tuple[np.ndarray, np.ndarray, int, np.ndarray, np.ndarray]:
    """The checked signal ``arr`` (a broadcast of ``distinct``, its distinct records),
    the time axis, the noise power of each record at ``snr_db`` in units of
    ``(x / peak)**2``, and ``peak`` (a power of two per record, keepdims)."""
    raw = response_record("x", x)[0]
    # a record broadcast to many realisations (as a study passes it) is checked, and its
    # power measured, on one copy of each distinct record (the check's float copy of the
    # whole broadcast would cost as much as the noise), then broadcast back
    if isinstance(raw, np.ndarray):
        distinct = real_signal("x", distinct_view(raw))
        arr = np.broadcast_to(distinct, raw.shape)
    else:
        distinct = arr = real_signal("x", raw)
    ax = check_axis("axis", axis, arr.ndim)
    snr = as_numeric_array("snr_db", snr_db)  # refuses complex and ragged values
    if not np.all(np.isfinite(snr)):
        raise ValueError(f"snr_db must be finite, got {snr_db!r}")
    if np.any((snr < SNR_RANGE_DB[0]) | (snr > SNR_RANGE_DB[1])):
        bad = snr[(snr < SNR_RANGE_DB[0]) | (snr > SNR_RANGE_DB[1])].ravel()[0]
        raise ValueError(
            f"snr_db must lie in [{SNR_RANGE_DB[0]:g}, {SNR_RANGE_DB[1]:g}] dB, got "
            f"{float(bad):g}: beyond it the noise (or the signal) is below double "
            "precision of the other, or overflows"
        )
    # the power computed on x divided by a power of two near its peak: exact, and
    # x**2 cannot overflow (1e200 * x gave inf)
    peak = power_of_two_scale(distinct, ax)
    records = arr.shape[:ax] + arr.shape[ax + 1:]
    power = np.broadcast_to(np.mean((distinct / peak) ** 2, axis=ax), records)
    if np.any(power == 0.0):
        raise ValueError("x has a record of zero power along axis: its SNR is undefined")
    try:
        # SNR_dB = 10 log10(P_signal / P_noise), per record along axis; snr_db may be one value
        # or one per record.
        noise_power = np.broadcast_to(power / 10.0 ** (snr / 10.0), records)
    except ValueError as err:
        raise ValueError(
            f"snr_db of shape {snr.shape} does not broadcast against the records of x "
            f"(shape {records})"
        ) from err
    return arr, distinct, ax, noise_power, peak


def averaged_noise(x: object, snr_db: object, n_revolutions: int, *, rng: object,
                   realizations: int = 1) -> np.ndarray:
    """The time-synchronous average of the noise :func:`add_noise` adds to ``x``, drawn
    directly.

    ``tsa(add_noise(x, snr_db, rng=...))`` of a record of ``n_revolutions`` whole
    revolutions, sampled a whole number of times per revolution, is the average of ``x``
    plus the average of the noise. That average has the same distribution as what this
    returns, at ``n_revolutions`` times fewer random numbers. With the noise ``g`` of
    the whole record scaled to its exact power (``c g / |g|``), its average is
    ``c z / sqrt(W + |z|**2)`` over ``sqrt(n_revolutions)``, where ``z`` (one revolution
    of standard normals, ``sqrt(n_revolutions)`` times the mean of ``g`` over the
    revolutions) is independent of ``W``, the sum of squares of ``g`` about that mean,
    chi-square with ``(n_revolutions - 1) points`` degrees of freedom (Cochran's
    theorem). Noise averaged this way is what a study adds to the average of each case.

    Parameters
    ----------
    x : array_like
        Real record(s), time along the last axis, of ``n_revolutions`` equal
        revolutions (its length a multiple of ``n_revolutions``).
    snr_db : float or array_like
        [dB] Signal-to-noise ratio of the record, as in :func:`add_noise`.
    n_revolutions : int
        Whole revolutions in the record, >= 1.
    rng : numpy.random.Generator or int
        Source of the noise.
    realizations : int, default 1
        Independent draws, >= 1.

    Returns
    -------
    numpy.ndarray
        Shape ``(realizations, *x.shape[:-1], x.shape[-1] // n_revolutions)``: the
        average noise per revolution sample, to add to the average of ``x``.

    Raises
    ------
    ValueError
        As :func:`add_noise`; also if the record's length is not a multiple of
        ``n_revolutions``.

    Examples
    --------
    Twenty revolutions of 100 samples at 0 dB: the averaged noise has a twentieth of
    the record's noise power (to the sampling error of one draw of 10,000 numbers):

    >>> import numpy as np
    >>> from gearctrl.signals import averaged_noise
    >>> x = np.tile(np.sin(2 * np.pi * np.arange(100) / 100), 20)
    >>> e = averaged_noise(x, 0.0, 20, rng=0, realizations=100)
    >>> e.shape
    (100, 100)
    >>> round(float(np.mean(e**2) / np.mean(x**2) * 20), 1)
    1.0
    """
    arr, _, ax, noise_power, peak = _noise_power(x, snr_db, -1)
    n_rev = check_integer("n_revolutions", n_revolutions, minimum=1)
    n_real = check_integer("realizations", realizations, minimum=1)
    length = arr.shape[ax]
    if length % n_rev:
        raise ValueError(
            f"x has {length} samples, not a whole number of n_revolutions={n_rev} "
            f"revolutions; pass the record of whole revolutions")
    points = length // n_rev
    records = arr.shape[:-1]
    gen = as_generator(rng)
    z = gen.standard_normal((n_real, *records, points))
    # the spread about the mean revolution (none for a record of one revolution)
    dof = (n_rev - 1) * points
    within = gen.chisquare(dof, size=(n_real, *records)) if dof else 0.0
    total = within + np.einsum("...i,...i->...", z, z)
    scale = np.sqrt(points * noise_power / total) * peak[..., 0]
    return z * scale[..., None]
