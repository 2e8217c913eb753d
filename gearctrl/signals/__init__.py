"""Vibration signal processing for gear diagnostics.

From a raw vibration record (at constant or varying shaft speed) to the signals the health
indicators are computed on, one concept per module:

- ``gearctrl.signals.noise``: :func:`add_noise`, white Gaussian noise at an exact
  signal-to-noise ratio;
- ``gearctrl.signals.averaging``: :func:`tsa`, the time-synchronous average (TSA)
  over whole pinion revolutions, at constant speed or, given the shaft angle, at any
  speed (computed order tracking);
- ``gearctrl.signals.tacho``: :func:`tacho_pulses`, the pulse times of a raw
  tach signal, and :func:`angle_from_tacho`, the shaft angle at the sample instants
  from them;
- ``gearctrl.signals.orders`` and ``gearctrl.signals.decomposition``:
  :class:`Orders`, :func:`regular_signal`, :func:`residual_signal`,
  :func:`difference_signal`, the classic order-domain decomposition of one averaged
  revolution;
- ``gearctrl.signals.windows``: :func:`mesh_cycle_window`, the samples of the first
  mesh cycles of one tooth;
- ``gearctrl.signals.wavelets``: :func:`dwt_detail`, one level of the discrete
  wavelet detail, reconstructed in time;
- ``gearctrl.signals.fault_bands``: :func:`mesh_fault_bands`, the mesh harmonics and
  their sidebands as a table of bands;
- ``gearctrl.signals.order_analysis``: :func:`order_spectrum`,
  :func:`rpm_order_map`, :func:`order_track`, order analysis at any speed;
- ``gearctrl.signals.envelope``, ``gearctrl.signals.impulsiveness``,
  ``gearctrl.signals.cepstral``: the impulsive-fault tools
  :func:`envelope_spectrum`, :func:`spectral_kurtosis`, :func:`kurtogram`,
  :func:`cepstrum`;
- ``gearctrl.signals.records``: :func:`read_record`, :func:`write_record`, measured
  and simulated records in CSV, NPZ and WAV files.

Every name is importable from ``gearctrl.signals`` itself
(``from gearctrl.signals import Orders, tsa``).

>>> import gearctrl as gc
>>> gc.signals.tsa is gc.tsa
True
"""

from .averaging import TSAResult, tsa
from .cepstral import cepstrum
from .decomposition import (
    DecompositionOrders,
    decomposition_orders,
    difference_signal,
    regular_signal,
    residual_signal,
)
from .envelope import envelope_spectrum
from .fault_bands import FaultBands, mesh_fault_bands
from .impulsiveness import KurtogramResult, kurtogram, spectral_kurtosis
from .noise import SNR_RANGE_DB, add_noise, averaged_noise
from .order_analysis import OrderTrack, RpmOrderMap, order_spectrum, order_track, rpm_order_map
from .orders import Orders, as_orders
from .records import RECORD_FORMATS, read_record, write_record
from .tacho import angle_from_tacho, tacho_pulses
from .wavelets import dwt_detail
from .windows import mesh_cycle_window

__all__ = [
    "Orders",
    "as_orders",
    "SNR_RANGE_DB",
    "TSAResult",
    "DecompositionOrders",
    "decomposition_orders",
    "add_noise",
    "averaged_noise",
    "tsa",
    "tacho_pulses",
    "angle_from_tacho",
    "regular_signal",
    "residual_signal",
    "difference_signal",
    "mesh_cycle_window",
    "dwt_detail",
    "FaultBands",
    "mesh_fault_bands",
    "order_spectrum",
    "RpmOrderMap",
    "rpm_order_map",
    "OrderTrack",
    "order_track",
    "envelope_spectrum",
    "spectral_kurtosis",
    "KurtogramResult",
    "kurtogram",
    "cepstrum",
    "RECORD_FORMATS",
    "read_record",
    "write_record",
]


def __dir__() -> list[str]:
    return sorted(__all__)
