"""The feature pipeline of a crack-detection study: :func:`window_features`.

Residual signal, mesh-cycle window of the faulted tooth, the window indicators, the
DWT-RMS of each detail level over the same window, and the revolution indicators, all as
listed in :data:`gearctrl.indicators.INDICATOR_TABLE`.
"""

from __future__ import annotations

import numpy as np
import pywt

from .._validate import check_integer, check_names, check_signal
from ..signals import Orders, as_orders, mesh_cycle_window, residual_signal
from . import registry
from ._common import shared_signals

__all__ = ["window_features"]


def __dir__() -> list[str]:
    return sorted(__all__)


def window_features(
    tsa_signal: object,
    orders: Orders | int,
    *,
    indicators: tuple[str, ...] | list[str] = ("rms", "kurtosis", "dwt_rms"),
    tooth: int = 0,
    cycles: float = 3.0,
    dwt_levels: tuple[int, ...] | list[int] = (1, 2, 3, 4, 5, 6),
    wavelet: str | pywt.Wavelet = "db4",
) -> dict[str, np.ndarray]:
    """The crack-detection features of averaged revolutions, as a study evaluates them.

    The paper's pipeline, in this order:

    1. the residual signal of the TSA (:func:`gearctrl.signals.residual_signal`): the
       healthy meshing removed, what is left is what the crack adds;
    2. for the indicators of scope ``"window"`` (``rms``, ``kurtosis``,
       ``crest_factor``): the window of ``cycles`` mesh periods from the entry of the
       cracked ``tooth`` (:func:`gearctrl.signals.mesh_cycle_window`), where the softer
       tooth changes the response; then the indicator;
    3. for the per-level ones (``dwt_rms``): the level-L wavelet detail of the *whole*
       residual revolution (periodic, no edge effects), then the same window, then the
       RMS (:func:`dwt_rms` with ``window``), for every level in ``dwt_levels``;
    4. for the indicators of scope ``"revolution"`` (``fm0``, ``fm4``, ``m6a``,
       ``m8a``, ``energy_ratio``, ``sideband_index``, ``sideband_level_factor``,
       ``band_energy``, ``na4``, ``nb4``): the whole TSA (NA4 and NB4 with each record as
       its own reference).

    What is computed, and how, is read from
    :data:`gearctrl.indicators.INDICATOR_TABLE` at the call: every indicator in it is a
    feature.

    Parameters
    ----------
    tsa_signal : array_like, shape (..., P)
        Averaged revolution(s), time along the last axis.
    orders : Orders or int
        Order options (an int is the pinion tooth count N1; the gear's N2 for
        revolutions averaged on the gear shaft).
    indicators : str or sequence of str
        Names from :data:`~gearctrl.indicators.INDICATOR_TABLE`
        (:data:`~gearctrl.indicators.FEATURE_INDICATORS`), each at most once.
    tooth : int, default 0
        The cracked tooth (``Crack.tooth``) of that wheel: where the window starts.
    cycles : float, default 3.0
        Mesh periods in the window.
    dwt_levels : sequence of int, default 1..6
        Levels of ``dwt_rms``.
    wavelet : str or pywt.Wavelet, default "db4"
        Wavelet of ``dwt_rms``.

    Returns
    -------
    dict of str to numpy.ndarray
        Values of shape ``tsa_signal.shape[:-1]``, keyed by indicator name, and
        ``"dwt_rms@L"`` for level ``L``.

    Examples
    --------
    A once-per-revolution impulse where tooth 5 enters contact: the window of tooth 5
    sees it, the window of tooth 0 does not:

    >>> import numpy as np
    >>> from gearctrl.indicators import window_features
    >>> angle = 2 * np.pi * np.arange(2052) / 2052
    >>> x = np.cos(19 * angle) + np.exp(-(((angle - 2 * np.pi * 5.5 / 19) / 0.01) ** 2))
    >>> hit = window_features(x, 19, indicators=["rms"], tooth=5)["rms"]
    >>> miss = window_features(x, 19, indicators=["rms"], tooth=0)["rms"]
    >>> bool(hit > 10 * miss)
    True
    """
    table = registry.INDICATOR_TABLE
    # one name is a list of one (as in run_study), not a sequence of letters; the same
    # check (and message) as every other list of names
    wanted = check_names("indicators", indicators, tuple(table), what="indicator")
    opts = as_orders(orders)
    arr = check_signal(tsa_signal, name="tsa_signal")
    levels = [check_integer("dwt_levels", lv, minimum=1) for lv in dwt_levels]
    out: dict[str, np.ndarray] = {}
    # The window statistics work on the residual, not on the TSA: the regular meshing
    # dominates the TSA and would mask the tooth's local signature.
    residual = residual_signal(arr, opts)

    def window(x: np.ndarray) -> np.ndarray:
        # the cracked tooth's own mesh cycles: elsewhere the residual is (nearly) zero
        # and would dilute every statistic
        return mesh_cycle_window(x, n_teeth=opts.n_teeth, tooth=tooth, cycles=cycles)

    res_win = window(residual)
    # the revolution indicators of one average share what they derive from it (FM4,
    # M6A, M8A and the energy ratio one difference signal)
    with shared_signals():
        # in table order, so that the keys come out the same whatever order they were
        # asked in
        for name, spec in table.items():
            if name not in wanted:
                continue
            if spec.per_level:
                # Each level is a separate feature: the crack's signature falls in the
                # octave of its excitation, which depends on the speed and the mesh
                # natural frequency.
                for level in levels:
                    out[f"{name}@{level}"] = spec.function(
                        residual, wavelet=wavelet, level=level, window=window
                    )
            elif spec.scope == "window":
                out[name] = spec.function(res_win)
            else:
                out[name] = spec.function(arr, opts)
    return out
