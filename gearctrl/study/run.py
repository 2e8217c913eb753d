"""Crack-detection studies: crack sweep x SNR x configuration x speed x realisations.

A *case* is one (configuration, input speed, crack depth). Each case is simulated once
(the periodic steady state over one pinion revolution, repeated for the record
length); the noise realisations are added afterwards, which is cheap. For every SNR and
realisation the noisy record is time-synchronously averaged, and the indicators are
evaluated:

- ``rms``, ``kurtosis``, ``crest_factor``: on the residual signal in the window of
  ``cycles`` mesh periods from the entry of the cracked tooth;
- ``dwt_rms``: the level-L detail of the residual (db4 by default), reconstructed in
  time, windowed the same way, then RMS, for every level in ``dwt_levels``;
- ``fm0``, ``fm4``, ``m6a``, ``m8a``, ``energy_ratio``, ``sideband_index``,
  ``sideband_level_factor``, ``band_energy``, ``na4``, ``nb4``: on the whole averaged
  revolution (each record its own NA4/NB4 reference).

What a study can evaluate, and where, is the indicator table
(:data:`gearctrl.indicators.INDICATOR_TABLE`).

Seeds come from ``numpy.random.SeedSequence`` of the study seed and a hash of the
case's parameters, so serial, process-pool and cluster runs give identical numbers and
adding a case to a sweep does not change the others.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import functools
import math
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .._executor import check_executor
from .._validate import (
    check_bool,
    check_choice,
    check_integer,
    check_names,
    check_positive,
    check_size,
    check_value_list,
)
from ..gearbox import OUTPUT_NAMES, Gearbox
from ..indicators import (
    FEATURE_INDICATORS,
    INDICATOR_TABLE,
    REVOLUTION_INDICATORS,
    WINDOW_INDICATORS,
    window_features,
)
from ..mesh import Crack
from ..mesh.crack import check_crack_angle
from ..mesh.faults import check_faults
from ..mesh.tooth_fault import describe_kinds, is_tooth_fault
from ..signals import averaged_noise, tsa
from ..simulation import check_points_per_revolution, points_per_revolution, steady_revolution
from .case import Case, as_gearboxes, case_seed_sequence, seed_int
from .result import FAULT_COLUMNS, StudyResult
from .store import ResultStore, open_store, run_cases

__all__ = [
    "run_study",
    "STUDY_INDICATORS",
    "WINDOW_INDICATORS",
    "REVOLUTION_INDICATORS",
]

STUDY_INDICATORS = FEATURE_INDICATORS
"""Every indicator a study can evaluate (:data:`gearctrl.indicators.FEATURE_INDICATORS`,
from the indicator table)."""

# -- specification --------------------------------------------------------------------
@dataclass(frozen=True)
class _Spec:
    boxes: tuple[Gearbox, ...]
    speeds: tuple[tuple[float, ...], ...]
    crack_depths: tuple[float, ...]
    snr_db: tuple[float, ...]
    indicators: tuple[str, ...]
    dwt_levels: tuple[int, ...]
    realizations: int
    revolutions: int
    points_per_revolution: int | None
    output: str
    oversample: int
    cycles: float
    wavelet: str
    crack_angle: float
    crack_tooth: int
    seed: int
    # a fault study: (fault type, wheel, window tooth, ((size, fault or None), ...)) per
    # type;
    # None for a crack-only study, whose cases, keys and table stay as they were
    fault_sweeps: tuple | None = None

    def crack(self, depth: float) -> Crack | None:
        """The crack of one depth of the sweep (None: healthy)."""
        if depth <= 0:
            return None
        return Crack(depth, angle=self.crack_angle, tooth=self.crack_tooth)

    def cases(self) -> list[Case]:
        return [case for _, _, case in self.entries()]

    def entries(self) -> list[tuple[str | None, float, Case]]:
        """(fault type, size, case) of every point of the sweep, in table order.

        The fault type is None in a crack-only study. In a fault study the healthy
        reference of each type is the healthy case with that type's window tooth: the
        same case (key, seed, noise) as the healthy case of a crack study windowed at
        that tooth, and one case for every type that shares the tooth.
        """
        out = []
        for box, speeds in zip(self.boxes, self.speeds, strict=True):
            for speed in speeds:
                b = box.replace(input_speed=speed)
                if self.fault_sweeps is None:
                    for depth in self.crack_depths:
                        out.append((None, depth, Case(b, self.crack(depth),
                                                      self.case_options(b))))
                    continue
                for label, wheel, tooth, sweep in self.fault_sweeps:
                    options = self.case_options(b, window_tooth=tooth, wheel=wheel)
                    for size, fault in sweep:
                        if fault is None:
                            case = Case(b, None, options)
                        elif isinstance(fault, Crack):
                            # as the crack of a crack study: the same key and seed
                            case = Case(b, fault, options)
                        else:
                            case = Case(b, None, options, faults=(fault,))
                        out.append((label, size, case))
        return out

    def case_options(self, box: Gearbox, *, window_tooth: int | None = None,
                     wheel: str = "pinion") -> dict[str, object]:
        """What is computed for a case besides its gearbox and crack (JSON-able)."""
        options = {
            "kind": "study",
            "snr_db": list(self.snr_db),
            "realizations": self.realizations,
            "indicators": list(self.indicators),
            "dwt_levels": list(self.dwt_levels),
            "revolutions": self.revolutions,
            "points_per_revolution": _points(self.points_per_revolution, box),
            "output": self.output,
            "oversample": self.oversample,
            "cycles": self.cycles,
            "wavelet": self.wavelet,
            # the window of a healthy case starts at the same tooth as the faulted ones
            "window_tooth": self.crack_tooth if window_tooth is None else window_tooth,
            "seed": self.seed,
        }
        if wheel != "pinion":
            # a gear-side type: TSA on the gear shaft, the window on a gear tooth. Only
            # then in the options, so that the pinion cases keep their keys and seeds
            options["window_wheel"] = wheel
        return options


def _at_least(points: float, n_pinion: int) -> int:
    """The first multiple of ``n_pinion`` >= ``points`` (a valid sampling rate)."""
    return n_pinion * math.ceil(points / n_pinion)


def _points(requested: int | None, box: Gearbox) -> int:
    """Samples per revolution: as requested, or the one default rule of the package."""
    return points_per_revolution(box.pair.n_pinion) if requested is None else requested


# -- fault sweeps -----------------------------------------------------------------------
def _check_fault_sweeps(
    faults: object, crack_depths: tuple[float, ...] | None, crack: Callable, crack_tooth: int,
    boxes: Sequence[Gearbox],
) -> tuple:
    """The ``faults=`` mapping as ``(type, wheel, window tooth, ((size, fault or None),
    ...))``.

    ``crack_depths`` given as well become the type ``"crack"`` (first). Every fault is
    checked against every pair here, before any work.
    """
    if not isinstance(faults, Mapping) or not faults:
        raise TypeError(
            "faults must be a non-empty mapping of fault type to a list of faults, e.g. "
            f"faults={{'spall': [Spall(0, 4e-3), Spall(1e-3, 4e-3)]}}, got {faults!r}"
        )
    sweeps = []
    if crack_depths is not None:
        if "crack" in faults:
            raise ValueError(
                "faults['crack'] and crack_depths both sweep the type 'crack'; give one"
            )
        sweeps.append(("crack", "pinion", crack_tooth,
                       tuple((d, crack(d)) for d in crack_depths)))
    for label, items in faults.items():
        if not isinstance(label, str) or not label:
            raise TypeError(f"fault types must be non-empty strings, got {label!r}")
        name = f"faults[{label!r}]"
        if is_tooth_fault(items) or isinstance(items, str | bytes) or not items:
            raise TypeError(f"{name} must be a non-empty list of faults, got {items!r}")
        sweep, kinds, teeth, wheels = [], set(), set(), set()
        for i, item in enumerate(items):
            size, fault = (item if isinstance(item, tuple) and len(item) == 2
                           else (None, item))
            if not is_tooth_fault(fault):
                raise TypeError(
                    f"{name}[{i}] must be a {describe_kinds()}, or a "
                    f"(size, fault) pair, got {type(fault).__name__}"
                )
            # the wheel decides the shaft of the TSA and the teeth of the window, so a
            # size-0 fault names it too (its healthy reference is windowed on that wheel)
            wheels.add(fault.wheel)
            size = fault.size if size is None else float(size)
            if not math.isfinite(size) or size < 0:
                raise ValueError(f"{name}[{i}] size must be finite and >= 0 m, got {size!r}")
            if (size == 0.0) != fault.is_null:
                what = "removes nothing" if fault.is_null else "removes material"
                raise ValueError(
                    f"{name}[{i}] has size {size:g} m but {what}: size 0 must be the "
                    "healthy reference (a fault of size 0) and only that"
                )
            kinds.add(type(fault).__name__)
            if not fault.is_null:
                teeth.add(fault.tooth)
                for box in boxes:
                    check_faults(box.pair, None, [fault])
            sweep.append((size, None if fault.is_null else fault))
        if len(kinds) > 1:
            raise ValueError(
                f"{name} mixes {', '.join(sorted(kinds))}; one fault type sweeps one kind "
                "of fault (give each kind its own type)"
            )
        if len(wheels) > 1:
            raise ValueError(
                f"{name} puts faults on both wheels; one fault type sweeps sizes on one "
                "tooth of one wheel (give the pinion and the gear faults their own types)"
            )
        wheel = wheels.pop()
        if len(teeth) > 1:
            raise ValueError(
                f"{name} puts faults on {wheel} teeth {sorted(teeth)}; one fault type "
                "sweeps sizes on one tooth (the window and the healthy reference follow it)"
            )
        sizes = [size for size, _ in sweep]
        if len(set(sizes)) != len(sizes):
            raise ValueError(f"{name} has repeated sizes: {sizes}")
        # an all-healthy sweep takes the tooth of its (null) faults for its window
        tooth = teeth.pop() if teeth else _item_fault(items[0]).tooth
        sweeps.append((label, wheel, tooth, tuple(sweep)))
    return tuple(sweeps)


def _item_fault(item: object) -> object:
    return item[1] if isinstance(item, tuple) else item


# -- one case ---------------------------------------------------------------------------
def _features(tsa_signal: np.ndarray, case: Case) -> dict[str, np.ndarray]:
    """Indicator values of averaged revolutions of the faulted wheel's shaft, shape
    (..., points) -> (...)."""
    o = case.options
    pair = case.gearbox.pair
    wheel = _window_wheel(case)
    return window_features(
        tsa_signal,
        # the tooth count of the averaged shaft's wheel: its mesh harmonics are removed
        # and its teeth cut the window
        pair.n_gear if wheel == "gear" else pair.n_pinion,
        indicators=o["indicators"],
        # the window follows the faulted tooth (healthy cases: the sweep's tooth)
        tooth=_window_tooth(case),
        cycles=float(o["cycles"]),
        dwt_levels=o["dwt_levels"],
        wavelet=o["wavelet"],
    )


def _window_wheel(case: Case) -> str:
    """The wheel whose shaft the TSA follows: the faulted one (``"pinion"`` or ``"gear"``).

    A crack-study case, or a fault type on the pinion, is averaged on the pinion shaft;
    a gear-side fault type (``window_wheel`` in its options, faulted cases and their
    healthy reference alike) on the gear shaft.
    """
    return str(case.options.get("window_wheel", "pinion"))


def _window_tooth(case: Case) -> int:
    """The tooth the mesh-cycle window starts at, on the wheel of
    :func:`_window_wheel`: the crack's, else the first faulted tooth's of that wheel,
    else the sweep's ``window_tooth``."""
    wheel = _window_wheel(case)
    if case.crack is not None and case.crack.wheel == wheel:
        return case.crack.tooth
    teeth = [f.tooth for f in case.faults if f.wheel == wheel]
    return teeth[0] if teeth else int(case.options["window_tooth"])


def _hunting_revolutions(box: Gearbox) -> tuple[int, int]:
    """(pinion, gear) revolutions of the hunting period of the pair."""
    n1, n2 = box.pair.n_pinion, box.pair.n_gear
    g = math.gcd(n1, n2)
    return n2 // g, n1 // g


def _record_periods(box: Gearbox, revolutions: int) -> int:
    """Hunting periods in the record of a gear-side case: the fewest whole periods that
    hold ``revolutions`` gear revolutions (20 -> 2 periods, 38 gear revolutions, for
    the 19/48 baseline)."""
    return math.ceil(revolutions / _hunting_revolutions(box)[1])


def _run_case(case: Case) -> dict[str, object]:
    """Simulate one case and evaluate every indicator for every SNR and realisation."""
    if _window_wheel(case) == "gear":
        return _run_gear_case(case)
    o = case.options
    box = case.gearbox
    n = int(o["points_per_revolution"])
    # the steady state is periodic in one revolution: simulate it once, band-limited as
    # a measurement chain would, and repeat it for the record; noise is what differs
    one_rev = steady_revolution(box, case.mesh_stiffness(), (o["output"],), n,
                                int(o["oversample"]))[0]
    fs = n * box.input_speed
    record = np.tile(one_rev, int(o["revolutions"]))
    return _noisy_features(case, one_rev, record, fs, box.input_speed)


def _noisy_features(case: Case, clean_avg: np.ndarray, record: np.ndarray, fs: float,
                    shaft: float) -> dict[str, object]:
    """The indicators of the noise-free average and of every SNR and realisation: the
    record with noise (:func:`~gearctrl.signals.add_noise`), averaged on the shaft
    turning at ``shaft`` [Hz] with ``clean_avg.size`` samples per revolution; the
    average's noise drawn as such (:func:`~gearctrl.signals.averaged_noise`)."""
    o = case.options
    # the case's own stream: independent of the order cases run in and where
    rng = np.random.default_rng(case_seed_sequence(case.to_json(), int(o["seed"])))
    n_real = int(o["realizations"])
    clean = _features(clean_avg[None, :], case)
    values: dict[str, list[list[float]]] = {k: [] for k in clean}
    # the average of a noisy record is the record's average plus the average of its
    # noise; the latter is drawn directly, exactly in distribution (averaged_noise), at
    # a revolution of random numbers per realisation instead of the record's
    points = clean_avg.size
    record_avg = tsa(record, fs, shaft, points_per_revolution=points).signal
    for snr in o["snr_db"]:
        avg = record_avg + averaged_noise(record, snr, record.size // points, rng=rng,
                                          realizations=n_real)
        feats = _features(avg, case)
        for key in values:
            values[key].append([float(v) for v in np.asarray(feats[key]).reshape(-1)])
    return {
        "clean": {k: float(np.asarray(v).reshape(-1)[0]) for k, v in clean.items()},
        "values": values,
    }


def _run_gear_case(case: Case) -> dict[str, object]:
    """:func:`_run_case` of a gear-side fault type: the record spans whole hunting
    periods and is averaged on the gear shaft.

    The steady state of a gear-tooth fault repeats over the hunting period
    (``n_gear / gcd`` pinion revolutions, ``n_pinion / gcd`` gear revolutions); it is
    simulated once over that period and repeated for :func:`_record_periods` periods.
    The TSA is synchronous with the gear, ``f_gear = f_in n_pinion / n_gear``, at
    ``points_per_revolution n_gear / n_pinion`` samples per gear revolution, a whole
    number because the points per pinion revolution are a multiple of ``n_pinion``:
    the samples are averaged as they are, no resampling. Over whole hunting periods
    the gear revolutions start at each of ``n_pinion / gcd`` pinion phases equally
    often, so every pinion order that is not a multiple of ``n_pinion / gcd`` cancels
    exactly in the gear average (for coprime tooth counts: all but the mesh
    harmonics, which the residual removes anyway).
    """
    o = case.options
    box = case.gearbox
    n = int(o["points_per_revolution"])
    pinion_revs, gear_revs = _hunting_revolutions(box)
    period = steady_revolution(box, case.mesh_stiffness(), (o["output"],), n,
                               int(o["oversample"]))[0]
    # a healthy reference repeats every pinion revolution: its period is the same
    period = np.tile(period, pinion_revs * n // period.size)
    fs = n * box.input_speed
    f_gear = box.input_speed * box.pair.n_pinion / box.pair.n_gear  # [Hz]
    per_gear = n * box.pair.n_gear // box.pair.n_pinion  # samples per gear revolution
    record = np.tile(period, _record_periods(box, int(o["revolutions"])))
    # the noise-free indicators: the average of one hunting period (gear_revs revolutions)
    clean_avg = period.reshape(gear_revs, per_gear).mean(axis=0)
    return _noisy_features(case, clean_avg, record, fs, f_gear)


def _on_json(run_case: Callable[[Case], object], params: dict[str, object]) -> object:
    """``run_case`` of a case in its JSON form (what crosses to a pool worker)."""
    return run_case(Case.from_json(params))


# -- running --------------------------------------------------------------------------------
class _Progress:
    def __init__(self, total: int, enabled: bool | str) -> None:
        self._bar = None
        # a bar only on a terminal: in logs and captured output tqdm's redraws are noise
        if enabled and total > 0 and sys.stderr.isatty():
            from tqdm.auto import tqdm

            label = enabled if isinstance(enabled, str) else "gearctrl study"
            self._bar = tqdm(total=total, unit="case", desc=label)

    def update(self) -> None:
        if self._bar is not None:
            self._bar.update()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _check_indicators(indicators: object) -> tuple[str, ...]:
    return check_names("indicators", indicators, STUDY_INDICATORS, what="indicator")


def run_study(
    configurations: Iterable[object],
    *,
    crack_depths: Sequence[float] | None = None,
    snr_db: Sequence[float],
    indicators: Sequence[str] = ("rms", "kurtosis", "dwt_rms"),
    realizations: int = 20,
    input_speeds: Sequence[float] | None = None,
    dwt_levels: Sequence[int] | None = None,
    revolutions: int = 20,
    points_per_revolution: int | None = None,
    output: str = "y1_ddot",
    oversample: int = 4,
    cycles: float = 3,
    wavelet: str = "db4",
    crack_angle: float = 45.0,
    crack_tooth: int = 0,
    mesh_model: str | None = None,
    rng: int | np.random.Generator = 0,
    executor: cf.Executor | None = None,
    store: str | os.PathLike[str] | ResultStore | None = None,
    progress: bool | str = True,
    faults: Mapping[str, Sequence[object]] | None = None,
) -> StudyResult:
    """Run a crack- or fault-detection study and return its tidy table.

    Parameters
    ----------
    configurations : iterable of Gearbox or (n_pinion, n_gear)
        Gearboxes to study; pairs are built with :func:`gearctrl.configuration`.
    crack_depths : sequence of float, optional
        [m] Crack depths of the sweep (0 = healthy; include it for detection AUC).
        Required unless ``faults`` is given; with ``faults`` it is the fault type
        ``"crack"``.
    snr_db : sequence of float
        [dB] Signal-to-noise ratios of the added Gaussian noise.
    indicators : sequence of str
        Names from :data:`STUDY_INDICATORS`.
    realizations : int
        Noise realisations per case and SNR.
    input_speeds : sequence of float, optional
        [Hz] Pinion speeds; default each gearbox's own ``input_speed``.
    dwt_levels : sequence of int, optional
        Levels of ``dwt_rms``; default 1..6.
    revolutions : int
        Revolutions in each record (averaged by the TSA): of the pinion, or of the gear
        for a gear-side fault type (rounded up to whole hunting periods).
    points_per_revolution : int, optional
        Samples per pinion revolution; the sampling rate is this times the speed.
        Default: the first multiple of the pinion tooth count >= 2048
        (:func:`gearctrl.simulation.points_per_revolution`), so that every mesh period
        spans a whole number of samples and a healthy pair, whose response repeats
        every mesh period, leaves exactly nothing in the residual signal.
    output : str
        Output of the gearbox that is measured (default the pinion bearing
        acceleration ``y1_ddot``); :func:`gearctrl.datasets.simulate_dataset` takes
        several, as ``outputs``.
    oversample : int
        The response is simulated at ``oversample`` times the sampling rate and
        band-limited to the sampling rate's Nyquist frequency by an ideal
        anti-aliasing filter before it is sampled, as a measurement chain does. Without
        it the jumps of the mesh force at tooth entry and exit alias onto every order,
        and the healthy residual signal is not zero.
    cycles : float
        Mesh periods in the window from the entry of the cracked tooth.
    wavelet : str
        Wavelet of ``dwt_rms``.
    crack_angle : float
        [deg] Crack angle to the tooth centre line.
    crack_tooth : int
        The cracked pinion tooth; the mesh-cycle window starts where it enters contact.
    mesh_model : {"improved", "tian"}, optional
        Tooth model of every case's mesh stiffness (:func:`gearctrl.mesh_stiffness`);
        default: each gearbox's own ``Gearbox.mesh_model`` (``"improved"``
        unless set). It is part of the gearbox, so of the case key and seed.
    rng : int or numpy.random.Generator
        Study seed.
    executor : concurrent.futures.Executor, optional
        Where cases run, e.g. a ``ProcessPoolExecutor`` or
        ``dask.distributed.Client(...).get_executor()``; default serial. The caller
        owns the executor and its workers; the workers of a local process pool that
        run a case exit by themselves if this process is killed (see
        :func:`gearctrl.study.store.exit_with_parent`, also usable as the pool's
        ``initializer`` to cover workers that get no case).
    store : path or ResultStore, optional
        SQLite file of finished cases (see ``gearctrl.study.store``): a rerun skips them,
        results of other gearctrl versions are recomputed, every row is verified by
        its checksum (a changed row raises :class:`gearctrl.study.store.StoreIntegrityError`),
        and processes running the same study on one store compute each case once.
    progress : bool or str, default True
        Show a progress bar (tqdm) of the cases when stderr is a terminal; a string is
        the bar's label (e.g. what the study computes), True labels it "gearctrl study".
    faults : mapping of str to list, optional
        A sweep of fault types and sizes: ``{"spall": [Spall(0, 4e-3), Spall(1e-3,
        4e-3)], "breakage": [ToothBreakage(0), ToothBreakage(1e-3)]}``. Each entry is
        a fault, swept by its depth (:class:`~gearctrl.Crack`), length
        (:class:`~gearctrl.mesh.Spall`) or height
        (:class:`~gearctrl.mesh.ToothBreakage`), or a ``(size, fault)`` pair [m] to
        sweep another measure (e.g. a spall's width). A fault of size 0 is the type's
        healthy reference (include it for detection AUC): the healthy case windowed at
        the type's tooth, the same case, seed and noise as in a crack study at that
        tooth (a pinion type). One type sweeps one kind of fault on one tooth of one
        wheel, the faults' own ``wheel=`` (``Crack(d, wheel="gear", tooth=7)``,
        ``Spall(..., wheel="gear")``, ``ToothBreakage(h, wheel="gear")``; the size-0
        fault names the wheel and tooth of the healthy reference too). A gear-side
        type is simulated over the hunting period (``n_gear / gcd(n_pinion, n_gear)``
        pinion revolutions), its records hold the fewest whole hunting periods with at
        least ``revolutions`` gear revolutions, its TSA follows the gear shaft and its
        window starts at the faulted gear tooth (``docs/studies.md``, gear faults). The
        table then has the columns
        :data:`~gearctrl.study.FAULT_COLUMNS` (``fault_type``, ``fault_size_m``);
        see :meth:`StudyResult.detection_table`.

    Returns
    -------
    StudyResult

    Examples
    --------
    A healthy and a cracked 20/30 pair at 10 dB, 4 realisations of 5 revolutions:

    >>> import gearctrl as gc
    >>> box = gc.configuration(20, 30)
    >>> q1 = gc.Crack.centre_line_depth(box.pair)  # [m]
    >>> res = gc.run_study([box], crack_depths=[0.0, 0.5 * q1, q1], snr_db=[10.0],
    ...                    indicators=["rms"], realizations=4, revolutions=5, rng=1,
    ...                    progress=False)
    >>> len(res.rows), res.n_computed, res.columns[-2:]
    (12, 3, ('level', 'value'))
    >>> depths, values = res.values(configuration="20/30", input_speed=30.0, snr_db=10.0,
    ...                             indicator="rms")
    >>> values.shape  # (realizations, crack depths)
    (4, 3)

    A tip-breakage sweep of the same pair; its healthy reference is the crack study's:

    >>> import numpy as np
    >>> from gearctrl.mesh import ToothBreakage
    >>> brk = gc.run_study([box], faults={"breakage": [ToothBreakage(h) for h in
    ...                                               (0.0, 0.5e-3, 1.5e-3)]},
    ...                    snr_db=[10.0], indicators=["rms"], realizations=4,
    ...                    revolutions=5, rng=1, progress=False)
    >>> brk.columns[2:4]
    ('fault_type', 'fault_size_m')
    >>> sizes, rms = brk.values(configuration="20/30", input_speed=30.0, snr_db=10.0,
    ...                         indicator="rms", fault_type="breakage")
    >>> bool(np.all(rms[:, 0] == values[:, 0]))  # the same healthy records
    True
    >>> bool(min(rms[:, 1].mean(), rms[:, 2].mean()) > rms[:, 0].mean())  # above healthy
    True
    """
    boxes = as_gearboxes(configurations)
    if not isinstance(progress, str):  # a label, or a flag
        check_bool("progress", progress)
    if mesh_model is not None:
        # the model travels with the gearbox (its key, its reference stiffness)
        boxes = tuple(b.replace(mesh_model=mesh_model) for b in boxes)
    if not boxes:
        raise ValueError("configurations must hold at least one gearbox")
    if crack_depths is None and faults is None:
        raise TypeError("run_study needs crack_depths= or faults= (or both)")
    depths = None if crack_depths is None else tuple(
        check_value_list("crack_depths", crack_depths, minimum=0.0))
    snrs = check_value_list("snr_db", snr_db)
    names = _check_indicators(indicators)
    levels = tuple(range(1, 7)) if dwt_levels is None else tuple(
        check_integer("dwt_levels", lv, minimum=1) for lv in dwt_levels
    )
    per_level = any(INDICATOR_TABLE[n].per_level for n in names)
    if per_level and not levels:
        raise ValueError("dwt_levels must hold at least one level for dwt_rms")
    # without input_speeds every gearbox runs at its own speed; with them every gearbox
    # runs at every speed (a configuration x speed grid)
    if input_speeds is None:
        speeds = tuple((b.input_speed,) for b in boxes)
    else:
        sp = check_value_list("input_speeds", input_speeds)
        for s in sp:
            check_positive("input_speeds", s)
        speeds = tuple(sp for _ in boxes)
    spec = _Spec(
        boxes=boxes,
        speeds=speeds,
        crack_depths=() if depths is None else depths,
        snr_db=snrs,
        indicators=names,
        dwt_levels=levels if per_level else (),
        realizations=check_integer("realizations", realizations, minimum=1),
        revolutions=check_integer("revolutions", revolutions, minimum=1),
        # a given rate must be a multiple of every pinion's tooth count (the rule)
        points_per_revolution=None if points_per_revolution is None else
        check_points_per_revolution(points_per_revolution, *(b.pair.n_pinion for b in boxes)),
        output=check_choice("output", output, OUTPUT_NAMES),
        oversample=check_integer("oversample", oversample, minimum=1),
        cycles=check_positive("cycles", cycles),
        wavelet=str(wavelet),
        # checked here too: a sweep of healthy cases builds no Crack that would check it
        crack_angle=check_crack_angle(crack_angle, "crack_angle"),
        crack_tooth=check_integer("crack_tooth", crack_tooth, minimum=0),
        seed=seed_int(rng),
    )
    if faults is not None:
        spec = dataclasses.replace(spec, fault_sweeps=_check_fault_sweeps(
            faults, depths, spec.crack, spec.crack_tooth, boxes))
    # fail before any work: a bad executor or a case that cannot run would otherwise
    # surface only after the cases before it have been computed
    check_executor(executor)
    _validate_cases(spec)
    entries = spec.entries()
    cases = [case for _, _, case in entries]
    # the store key hashes the case's JSON form (gearbox, crack, options): a rerun of the
    # same spec finds every finished case, a changed option makes new cases
    keys = [case.key for case in cases]

    # -- the store and the executor (the store claims, verifies and shares the cases) --
    executor = check_executor(executor)
    db, own_store = open_store(store)
    try:
        # the Case becomes JSON here, at the store and worker boundary, and back in
        # the worker (_on_json): what is stored is exactly what was computed
        results, n_computed, n_reused = run_cases(
            [case.to_json() for case in cases], keys, functools.partial(_on_json, _run_case),
            store=db,
            executor=executor, progress=lambda total: _Progress(total, progress),
        )
    finally:
        if own_store:
            db.close()
    return _assemble(spec, entries, keys, results, n_computed=n_computed, n_reused=n_reused)


def _validate_cases(spec: _Spec) -> None:
    """Reject specs that cannot run, before any work: bad crack depths, short records."""
    for box in spec.boxes:
        for depth in spec.crack_depths:
            crack = spec.crack(depth)
            if crack is not None:
                crack.check_fits(box.pair)
        points = _points(spec.points_per_revolution, box)
        # the noisy records of one case and SNR are held at once: refuse before any work
        # what cannot fit (a gear-side record spans whole hunting periods)
        revs = spec.revolutions
        if spec.fault_sweeps is not None:
            revs = max(revs, _record_periods(box, revs) * _hunting_revolutions(box)[0])
        check_size("the noisy records of one case", spec.realizations * revs * points,
                   change="fewer realizations or revolutions, or fewer points_per_revolution")
        # the steady revolution is simulated at oversample x points, for the 12 states
        check_size("one simulated revolution", 12 * points * spec.oversample,
                   change="lower oversample or points_per_revolution")
        n_mesh = points / box.pair.n_pinion
        if spec.cycles * n_mesh < 8:
            raise ValueError(
                f"points_per_revolution={points} leaves "
                f"{spec.cycles * n_mesh:.1f} points in the {spec.cycles:g}-cycle window of "
                f"{box.pair.n_pinion}/{box.pair.n_gear}; use at least points_per_revolution="
                f"{_at_least(8 * box.pair.n_pinion / spec.cycles, box.pair.n_pinion)} "
                "(a multiple of the pinion tooth count) or more cycles"
            )


def _feature_names(spec: _Spec) -> list[str]:
    """Feature keys in table order: the indicators as given, DWT levels ascending."""
    names = []
    for ind in spec.indicators:
        if INDICATOR_TABLE[ind].per_level:
            names += [f"{ind}@{lv}" for lv in spec.dwt_levels]
        else:
            names.append(ind)
    return names


def _assemble(spec, entries, keys, results, *, n_computed, n_reused) -> StudyResult:
    # results from the store come back with sorted keys: order them by the spec
    order = _feature_names(spec)
    fault_study = spec.fault_sweeps is not None
    rows: list[tuple[object, ...]] = []
    clean: list[tuple[object, ...]] = []
    for (label, size, case), key in zip(entries, keys, strict=True):
        res = results[key]
        # a crack-only row names the depth; a fault-study row the fault type and size
        where = (case.label, float(case.gearbox.input_speed))
        where += (label, size) if fault_study else (case.crack_depth,)
        for name in order:
            ind, level = _split(name)
            clean.append((*where, ind, level, res["clean"][name]))
        for name in order:
            per_snr = res["values"][name]
            ind, level = _split(name)
            for snr, vals in zip(spec.snr_db, per_snr, strict=True):
                for r, v in enumerate(vals):
                    rows.append((*where, snr, r, ind, level, v))
    options = {
        "revolutions": spec.revolutions,
        "points_per_revolution": (
            "first multiple of the pinion tooth count >= 2048"
            if spec.points_per_revolution is None else spec.points_per_revolution
        ),
        "sampling": "fs = points_per_revolution x input speed",
        "anti_aliasing": f"ideal low-pass at fs/2, simulated at {spec.oversample} x fs",
        "crack_depths_m": list(spec.crack_depths),
        "crack_angle_deg": spec.crack_angle,
        "crack_tooth": spec.crack_tooth,
        "realizations": spec.realizations,
        "snr_db": list(spec.snr_db),
        "output": spec.output,
        "window": (f"{spec.cycles:g} mesh periods from the entry of the cracked tooth "
                   f"(tooth {spec.crack_tooth})"),
        "residual": "shaft orders 1-2 and every mesh harmonic up to Nyquist removed",
        "wavelet": spec.wavelet,
        "dwt_levels": list(spec.dwt_levels),
        "seed": spec.seed,
    }
    if not fault_study:
        return StudyResult(tuple(rows), tuple(clean), options, n_computed, n_reused)
    options["faults"] = {
        label: {
            "kind": next((type(f).__name__ for _, f in sweep if f is not None), "healthy"),
            "sizes_m": [size for size, _ in sweep],
            "tooth": tooth,
            # named for gear-side types only: pinion studies keep their options
            **({"wheel": wheel} if wheel != "pinion" else {}),
        }
        for label, wheel, tooth, sweep in spec.fault_sweeps
    }
    options["window"] = (f"{spec.cycles:g} mesh periods from the entry of the faulted "
                         "pinion tooth of each fault type")
    if any(wheel == "gear" for _, wheel, _, _ in spec.fault_sweeps):
        options["window"] = (f"{spec.cycles:g} mesh periods from the entry of the "
                             "faulted tooth of each fault type, on its wheel")
        options["gear_faults"] = (
            "records of whole hunting periods (n_gear / gcd(n_pinion, n_gear) pinion "
            "revolutions), the fewest holding `revolutions` gear revolutions; TSA on the "
            "gear shaft (f_in n_pinion / n_gear) at points_per_revolution n_gear / "
            "n_pinion points per gear revolution; window on the faulted gear tooth")
    return StudyResult(tuple(rows), tuple(clean), options, n_computed, n_reused,
                       columns=FAULT_COLUMNS)


def _split(name: str) -> tuple[str, int]:
    if "@" in name:
        ind, level = name.split("@")
        return ind, int(level)
    return name, 0


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
