"""The classic mesh-aware indicators of the averaged revolution.

FM0, FM4, M6A, M8A, NA4, NB4 and the energy ratio: the set of Zakrajsek (1993), Decker
(1998) and Lebold et al. (2000), also offered by MATLAB's ``gearConditionMetrics`` (NB4
aside). Every one takes the time-synchronous average (one averaged revolution, FFT bin
``k`` = shaft order ``k``) and the order options ``orders`` (a
:class:`gearctrl.signals.Orders`, or just the pinion tooth count), and derives the
regular, residual or difference signal it needs with :mod:`gearctrl.signals`, with the
same options and defaults.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import check_integer, power_of_two_scale, safe_rms
from ..signals import (
    Orders,
    as_orders,
    decomposition_orders,
    difference_signal,
    regular_signal,
    residual_signal,
)
from ._common import (
    central_moments,
    derived,
    difference_moment,
    nonzero,
    order_amplitudes,
    reference_variance,
    signal,
)

__all__ = ["fm0", "fm4", "m6a", "m8a", "na4", "nb4", "energy_ratio"]


def __dir__() -> list[str]:
    return sorted(__all__)


def fm0(x: object, orders: Orders | int, *, axis: int = -1) -> np.ndarray:
    """FM0: peak-to-peak of the TSA over the sum of its mesh-harmonic amplitudes.

    ``FM0 = (max x - min x) / sum_m A(m n_teeth)``, with ``A(k)`` the single-sided
    amplitude of order ``k`` (``2 |X_k| / P``, ``|X_k| / P`` at Nyquist) and ``m = 1 ..
    mesh_harmonics`` (default every mesh harmonic up to Nyquist) [1]_. Heavy tooth
    damage raises the peak-to-peak without changing the mesh amplitudes much.

    Parameters
    ----------
    x : array_like
        Time-synchronous average: one revolution of ``P`` points along ``axis``.
    orders : Orders or int
        The pinion tooth count N1 (int) or :class:`gearctrl.signals.Orders`, whose
        ``mesh_harmonics`` sets the harmonics summed (default all up to Nyquist).
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        FM0 value(s).

    Raises
    ------
    ValueError
        If there is no mesh-harmonic content (sum of amplitudes zero).

    References
    ----------
    .. [1] Zakrajsek et al., NASA TM-105950, 1993; Lebold et al., MFPT 2000.

    Examples
    --------
    A pure mesh tone has FM0 = 2 (peak-to-peak 2 A over amplitude A):

    >>> import numpy as np
    >>> from gearctrl.indicators import fm0
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> round(float(fm0(3.0 * np.cos(19 * angle), 19)), 6)
    2.0
    """
    arr, ax = signal(x, axis, min_length=4)
    n_points = arr.shape[ax]
    opts = as_orders(orders)
    # only the mesh harmonics matter here: no shaft orders, no sidebands
    mesh = decomposition_orders(
        n_points, Orders(opts.n_teeth, shaft_orders=0, mesh_harmonics=opts.mesh_harmonics,
                         sidebands=0)
    ).mesh
    amplitudes = order_amplitudes(arr, ax)
    amplitude = np.sum(amplitudes[..., mesh], axis=-1)
    # The sum of all non-DC amplitudes only serves as the scale of the zero test.
    total = np.sum(amplitudes[..., 1:], axis=-1)
    # Zero relative to the rest of the spectrum, not in absolute terms: FM0 is scale-free.
    nonzero("fm0", amplitude, "x has no content at the mesh harmonics", scale=total)
    # FM0 (Stewart 1977): peak-to-peak over the sum of the mesh-harmonic amplitudes; a
    # heavy fault raises the peak-to-peak without raising the meshing harmonics.
    return np.ptp(arr, axis=ax) / amplitude


def fm4(x: object, orders: Orders | int, *, axis: int = -1) -> np.ndarray:
    """FM4: kurtosis of the difference signal of the TSA.

    ``FM4 = N sum (d - mean d)**4 / (sum (d - mean d)**2)**2`` with ``d`` the difference
    signal (:func:`gearctrl.signals.difference_signal` with the options given) [1]_.
    About 3 for a healthy gear (Gaussian-like difference signal), larger when one tooth
    produces a local peak.

    Parameters
    ----------
    x : array_like
        Time-synchronous average: one revolution along ``axis``.
    orders : Orders or int
        Orders removed to form the difference signal (:class:`gearctrl.signals.Orders`;
        an int is the pinion tooth count N1 with the defaults 2 shaft orders, all mesh
        harmonics, 1 sideband).
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        FM4 value(s).

    References
    ----------
    .. [1] Zakrajsek et al., NASA TM-105950, 1993; Lebold et al., MFPT 2000.

    Examples
    --------
    With the mesh tone removed, what is left of ``cos(19 a) + 0.1 cos(7 a)`` is a sine,
    kurtosis 1.5:

    >>> import numpy as np
    >>> from gearctrl.indicators import fm4
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> round(float(fm4(np.cos(19 * angle) + 0.1 * np.cos(7 * angle), 19)), 6)
    1.5
    """
    return difference_moment(x, 4, orders, axis)


def m6a(x: object, orders: Orders | int, *, axis: int = -1) -> np.ndarray:
    """M6A: normalised sixth moment of the difference signal (15 for Gaussian).

    ``M6A = N**2 sum (d - mean d)**6 / (sum (d - mean d)**2)**3`` [1]_; more sensitive
    to peaks than FM4. Options as :func:`fm4`.

    Parameters
    ----------
    x : array_like
        Time-synchronous average: one revolution along ``axis``.
    orders : Orders or int
        Orders removed to form the difference signal, as in :func:`fm4`.
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        M6A value(s).

    References
    ----------
    .. [1] Martin (1989), in Lebold et al., MFPT 2000.

    Examples
    --------
    For a sine ``E[sin**6] / E[sin**2]**3 = (5/16) / (1/8) = 2.5``:

    >>> import numpy as np
    >>> from gearctrl.indicators import m6a
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> round(float(m6a(np.cos(19 * angle) + 0.1 * np.cos(7 * angle), 19)), 6)
    2.5
    """
    return difference_moment(x, 6, orders, axis)


def m8a(x: object, orders: Orders | int, *, axis: int = -1) -> np.ndarray:
    """M8A: normalised eighth moment of the difference signal (105 for Gaussian).

    ``M8A = N**3 sum (d - mean d)**8 / (sum (d - mean d)**2)**4`` [1]_. Options as
    :func:`fm4`.

    Parameters
    ----------
    x : array_like
        Time-synchronous average: one revolution along ``axis``.
    orders : Orders or int
        Orders removed to form the difference signal, as in :func:`fm4`.
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        M8A value(s).

    References
    ----------
    .. [1] Martin (1989), in Lebold et al., MFPT 2000.

    Examples
    --------
    For a sine ``E[sin**8] / E[sin**2]**4 = (35/128) / (1/16) = 4.375``:

    >>> import numpy as np
    >>> from gearctrl.indicators import m8a
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> round(float(m8a(np.cos(19 * angle) + 0.1 * np.cos(7 * angle), 19)), 6)
    4.375
    """
    return difference_moment(x, 8, orders, axis)


def na4(
    x: object,
    orders: Orders | int,
    *,
    baseline_variance: object = None,
    history_axis: int | None = None,
    axis: int = -1,
) -> np.ndarray:
    """NA4: fourth moment of the residual signal over a reference variance squared.

    With ``r`` the residual signal (:func:`gearctrl.signals.residual_signal`),
    ``m4 = mean((r - mean r)**4)`` and ``m2`` its variance, ``NA4 = m4 / V**2`` where the
    reference variance ``V`` is, exactly one of:

    - ``history_axis`` given (Zakrajsek et al. [1]_): the records along that axis of
      ``x`` are consecutive readings of one run, in time order, and record ``M``
      (1-based) uses the mean residual variance of records ``1 .. M``,
      ``V_M = (1/M) sum_{j<=M} m2_j``. The first record's NA4 is its residual kurtosis;
      as damage grows the reference lags behind the growing variance and NA4 rises.
    - ``baseline_variance`` given (the NA4* idea of Decker et al. [2]_): ``V`` is the
      residual variance of the healthy gear, computed with the same residual options
      and held fixed.
    - neither: ``V = m2`` of the record itself (``M = 1``), i.e. the kurtosis of the
      residual signal.

    Parameters
    ----------
    x : array_like
        Time-synchronous average(s): one revolution along ``axis``.
    orders : Orders or int
        Orders removed to form the residual signal, see
        :func:`gearctrl.signals.residual_signal` (an int is the pinion tooth count).
    baseline_variance : float or array_like, optional
        Healthy-gear residual variance (``> 0``, broadcast against the result).
    history_axis : int, optional
        Axis of ``x`` (not ``axis``) along which records are ordered in time.
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        NA4 value(s), the shape of ``x`` without ``axis``.

    References
    ----------
    .. [1] Zakrajsek et al., NASA TM-105950, 1993.
    .. [2] Decker, Handschuh, Zakrajsek, NASA TM-106553, 1994.

    Examples
    --------
    A run whose residual (a sine of kurtosis 1.5) grows in amplitude 1, 2, 4, so its
    variance is 0.5, 2, 8 and ``m4 = 3 a**4 / 8``; record 3 against the mean variance
    so far, 3.5, gives ``96 / 3.5**2``:

    >>> import numpy as np
    >>> from gearctrl.indicators import na4
    >>> angle = 2 * np.pi * np.arange(256) / 256
    >>> run = np.cos(19 * angle) + np.array([[1.0], [2.0], [4.0]]) * np.cos(7 * angle)
    >>> na4(run, 19, history_axis=0).round(4).tolist()
    [1.5, 3.84, 7.8367]
    >>> na4(run, 19, baseline_variance=0.5).round(4).tolist()
    [1.5, 24.0, 384.0]
    """
    arr, ax = signal(x, axis, min_length=4)
    r = residual_signal(arr, orders, axis=ax)
    # NA4 (Zakrajsek 1993): the residual's fourth moment normalised not by its own
    # variance but by a reference one, so that the indicator keeps growing as the damage
    # spreads over many teeth instead of settling back to 3.
    m2, m4 = central_moments(r, ax, 4, source=arr, what="the residual signal")
    reference = reference_variance(m2, arr.ndim, ax, baseline_variance=baseline_variance,
                                   history_axis=history_axis, user_axis=axis)
    return m4 / reference**2


def nb4(
    x: object,
    orders: Orders | int,
    *,
    half_bandwidth: int | None = None,
    baseline_variance: object = None,
    history_axis: int | None = None,
    axis: int = -1,
) -> np.ndarray:
    """NB4: fourth moment of the mesh band's envelope over a reference variance squared.

    NA4's counterpart on the envelope (Zakrajsek, Handschuh, Decker [1]_; Lebold et
    al. [2]_): the TSA is band-passed about the mesh fundamental ``n_teeth`` (orders
    ``n_teeth - h .. n_teeth + h``, every other order zeroed), ``E`` is the envelope of
    that band (the magnitude of its analytic signal), and
    ``NB4 = mean((E - mean E)**4) / V**2``, with the reference variance ``V`` chosen as
    in :func:`na4`: the running mean of the envelope variance over a run's records so
    far (``history_axis``), a healthy baseline (``baseline_variance``), or the record's
    own (the kurtosis of the envelope). A damaged tooth modulates the mesh tone locally:
    a burst in the envelope, which the fourth moment picks up.

    Parameters
    ----------
    x : array_like
        Time-synchronous average(s): one revolution along ``axis``.
    orders : Orders or int
        The mesh order options (:class:`gearctrl.signals.Orders`; an int is the pinion
        tooth count ``n_teeth``); only the tooth count is used.
    half_bandwidth : int, optional
        [orders] Half-width ``h`` of the band about the mesh fundamental. Default every
        order nearer to it than to the mean or the second harmonic,
        ``h = ceil(n_teeth / 2) - 1`` (9 for 19 teeth: orders 10-28).
    baseline_variance : float or array_like, optional
        Healthy-gear envelope variance (``> 0``, same band), broadcast against the result.
    history_axis : int, optional
        Axis of ``x`` (not ``axis``) along which records are ordered in time.
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        NB4 value(s), the shape of ``x`` without ``axis``.

    Raises
    ------
    ValueError
        If the band reaches order 0 or Nyquist, the envelope is constant (no
        modulation), or the reference options are invalid (as in :func:`na4`).

    References
    ----------
    .. [1] J. J. Zakrajsek, R. F. Handschuh, H. J. Decker, "Application of fault
       detection techniques to spiral bevel gear fatigue data", NASA TM-106467, 1994.
    .. [2] Lebold et al., MFPT 2000.

    Examples
    --------
    A mesh tone amplitude-modulated once per revolution, ``(1 + 0.3 cos a) cos 19 a``:
    its envelope is ``1 + 0.3 cos a``, a sine about its mean, kurtosis 1.5:

    >>> import numpy as np
    >>> from gearctrl.indicators import nb4
    >>> angle = 2 * np.pi * np.arange(512) / 512
    >>> x = (1 + 0.3 * np.cos(angle)) * np.cos(19 * angle)
    >>> round(float(nb4(x, 19)), 6)
    1.5
    """
    arr, ax = signal(x, axis, min_length=4)
    n_teeth = as_orders(orders).n_teeth
    n_points = arr.shape[ax]
    half = (math.ceil(n_teeth / 2) - 1 if half_bandwidth is None
            else check_integer("half_bandwidth", half_bandwidth, minimum=0))
    low, high = n_teeth - half, n_teeth + half
    if low < 1 or 2 * high >= n_points:
        raise ValueError(
            f"the band of orders {low} .. {high} about the mesh order {n_teeth} must lie "
            f"within 1 .. {(n_points - 1) // 2} (below Nyquist of {n_points} points per "
            "revolution); use a smaller half_bandwidth or more points"
        )
    # The envelope of the band-passed TSA is the magnitude of its analytic signal,
    # x_band + i H(x_band); the Hilbert transform H turns every cosine into a sine,
    # i.e. multiplies each positive-order bin by -i. Two real inverse transforms: the
    # revolution's length is rarely a fast one for a complex transform.
    spectrum = np.fft.rfft(np.moveaxis(arr, ax, -1), axis=-1)
    band = np.zeros_like(spectrum)
    band[..., low:high + 1] = spectrum[..., low:high + 1]
    envelope = np.hypot(np.fft.irfft(band, n=n_points, axis=-1),
                        np.fft.irfft(-1j * band, n=n_points, axis=-1))
    scale = power_of_two_scale(envelope, -1)
    m2, m4 = central_moments(envelope / scale, -1, 4,
                             source=np.moveaxis(arr, ax, -1) / scale,
                             what="the envelope of the mesh band")
    m2, m4 = m2 * np.squeeze(scale, -1) ** 2, m4 * np.squeeze(scale, -1) ** 4
    reference = reference_variance(m2, arr.ndim, ax, baseline_variance=baseline_variance,
                                   history_axis=history_axis, user_axis=axis)
    return m4 / reference**2


def energy_ratio(x: object, orders: Orders | int, *, axis: int = -1) -> np.ndarray:
    """Energy ratio: RMS of the difference signal over RMS of the regular signal.

    ``ER = rms(d) / rms(y)`` with ``d`` from :func:`gearctrl.signals.difference_signal`
    and ``y`` from :func:`gearctrl.signals.regular_signal` (mesh harmonics and the first
    shaft orders), both with the options given [1]_. Grows when damage moves energy out
    of the mesh harmonics.

    Parameters
    ----------
    x : array_like
        Time-synchronous average: one revolution along ``axis``.
    orders : Orders or int
        Orders of the regular signal and orders removed from the difference signal
        (:class:`gearctrl.signals.Orders`; an int is the pinion tooth count).
    axis : int, default -1
        Axis of the revolution, reduced.

    Returns
    -------
    numpy.ndarray
        Energy ratio value(s).

    Raises
    ------
    ValueError
        If the regular signal is zero.

    References
    ----------
    .. [1] Swansson (1980), in Lebold et al., MFPT 2000.

    Examples
    --------
    A mesh tone of amplitude 1 with an order-7 component of amplitude 0.1:

    >>> import numpy as np
    >>> from gearctrl.indicators import energy_ratio
    >>> angle = 2 * np.pi * np.arange(1024) / 1024
    >>> x = np.cos(19 * angle) + 0.1 * np.cos(7 * angle)
    >>> round(float(energy_ratio(x, 19)), 6)
    0.1
    """
    arr, ax, d = derived(x, axis, ("difference", orders),
                         lambda a, ax: difference_signal(a, orders, axis=ax))
    y = derived(x, axis, ("regular", orders),
                lambda a, ax: regular_signal(a, orders, axis=ax))[2]
    regular = safe_rms(y, ax)
    nonzero(
        "energy_ratio",
        regular,
        "x has no regular (mesh or shaft order) content",
        scale=np.std(arr, axis=ax),
    )
    # Energy ratio (Swansson 1980): the share of vibration energy outside the regular
    # meshing; it rises with heavy, distributed wear, unlike the impulsive FM4.
    return safe_rms(d, ax) / regular
