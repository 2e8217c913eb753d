"""The result of a study: its tidy table and the sensitivity tables derived from it."""

from __future__ import annotations

import csv
import functools
import io
import math
import os
from dataclasses import dataclass

import numpy as np

from .._validate import check_in_range, check_path

__all__ = ["StudyResult", "COLUMNS", "FAULT_COLUMNS"]

_BATCH = 32
"""Indicator selections per call of :func:`~gearctrl.metrics.sensitivity` in a
sensitivity table: its bootstrap holds 2000 resamples of every realisation of every
entry at once (32 entries of 50 realisations: 26 MB)."""

COLUMNS = (
    "configuration",
    "input_speed_hz",
    "crack_depth_m",
    "snr_db",
    "realization",
    "indicator",
    "level",
    "value",
)
"""Columns of the tidy table of a crack study (``run_study(crack_depths=...)``)."""

FAULT_COLUMNS = (
    "configuration",
    "input_speed_hz",
    "fault_type",
    "fault_size_m",
    "snr_db",
    "realization",
    "indicator",
    "level",
    "value",
)
"""Columns of the tidy table of a fault study (``run_study(faults=...)``): the fault
type (the key of ``faults``, ``"crack"`` for ``crack_depths``) and its size [m] take the
place of ``crack_depth_m``."""


def _rank_key(entry: dict[str, object]) -> tuple[float, float]:
    """Sort key of a detection entry: higher AUC first, then smaller detected size."""
    auc = entry["auc_smallest"]
    det = entry["smallest_detected_m"]
    return (-(auc if auc is not None else -1.0), det if det is not None else math.inf)


@dataclass(frozen=True)
class StudyResult:
    """The tidy table of a study and the options behind it.

    Attributes
    ----------
    rows : tuple of tuple
        One row per configuration, speed, crack depth (fault type and size), SNR,
        realisation, indicator and level (0 where an indicator has no level), in the
        order of :attr:`columns`.
    clean : tuple of tuple
        Noise-free indicator values, one row per configuration, speed, depth (fault type
        and size), indicator and level: ``(configuration, input_speed_hz, crack_depth_m,
        indicator, level, value)``, or ``(configuration, input_speed_hz, fault_type,
        fault_size_m, indicator, level, value)``.
    options : dict
        Record length, sampling, crack grid, realisations, residual orders, seed.
    n_computed, n_reused : int
        Cases simulated in this run, and taken from the store.
    columns : tuple of str
        Names of the fields of each row: :data:`gearctrl.study.COLUMNS` for a crack study,
        :data:`gearctrl.study.FAULT_COLUMNS` for a fault study.

    Examples
    --------
    >>> import gearctrl as gc
    >>> res = gc.run_study([gc.configuration(20, 30)], crack_depths=[0.0, 1e-3, 2e-3],
    ...                    snr_db=[20.0], indicators=["rms"], realizations=3,
    ...                    revolutions=5, rng=0, progress=False)
    >>> res.to_csv().splitlines()[0]
    'configuration,input_speed_hz,crack_depth_m,snr_db,realization,indicator,level,value'
    >>> row = res.sensitivity_table(snr_db=20.0)[0]
    >>> row["indicator"], row["n_realizations"]
    ('rms', 3)
    """

    rows: tuple[tuple[object, ...], ...]
    clean: tuple[tuple[object, ...], ...]
    options: dict[str, object]
    n_computed: int
    n_reused: int
    columns: tuple[str, ...] = COLUMNS

    def __post_init__(self) -> None:
        if self.columns not in (COLUMNS, FAULT_COLUMNS):
            raise ValueError(f"columns must be COLUMNS or FAULT_COLUMNS, got {self.columns!r}")

    @property
    def is_fault_study(self) -> bool:
        """True for a table of fault types and sizes (:data:`gearctrl.study.FAULT_COLUMNS`)."""
        return self.columns == FAULT_COLUMNS

    @functools.cached_property
    def fault_types(self) -> tuple[str, ...]:
        """The fault types in table order; ``("crack",)`` for a crack study."""
        if not self.is_fault_study:
            return ("crack",)
        return tuple(dict.fromkeys(r[2] for r in self.rows))

    @functools.cached_property
    def _selections(self) -> dict[tuple, list[tuple]]:
        """The rows grouped by what :meth:`values` selects: (configuration, speed, fault
        type or None, SNR, indicator, level). Built once: a sensitivity table selects once
        per indicator, level and SNR, and a scan of every row each time made the tables
        of a large study quadratic in its size."""
        c_snr, c_ind, c_lev = self._col("snr_db"), self._col("indicator"), self._col("level")
        fault = self.is_fault_study
        groups: dict[tuple, list[tuple]] = {}
        for r in self.rows:
            key = (r[0], r[1], r[2] if fault else None, r[c_snr], r[c_ind], r[c_lev])
            groups.setdefault(key, []).append(r)
        return groups

    def _col(self, name: str) -> int:
        return self.columns.index(name)

    @functools.cached_property
    def _distinct(self) -> dict[str, list[object]]:
        """The distinct values of every column, in table order (computed once)."""
        return {name: list(dict.fromkeys(r[i] for r in self.rows))
                for i, name in enumerate(self.columns)}

    def _check_filter(self, name: str, value: object, column: str) -> object:
        """``value`` if the table has it in ``column`` (None passes: no filter).

        Every table method refuses a filter the study does not hold, rather than
        returning an empty table that reads as "nothing detected".
        """
        if value is None:
            return None
        present = self._distinct[column]
        text = isinstance(present[0], str) if present else False
        if text and not isinstance(value, str) or not text and (
                isinstance(value, bool | np.bool_ | str)
                or not isinstance(value, int | float | np.integer | np.floating)):
            kind = "a string" if text else "a number"
            raise TypeError(f"{name} must be {kind}, one of {present}; got {value!r:.80} "
                            f"({type(value).__name__})")
        if value not in present:
            raise ValueError(f"{name}={value!r} is not in this study; it has {present}")
        return value

    def __repr__(self) -> str:
        """One line: rows, cases computed and reused, and the swept values (no table)."""
        swept = []
        sweep = ((("fault_type", "fault types"), ("fault_size_m", "sizes"))
                 if self.is_fault_study else (("crack_depth_m", "depths"),))
        for name, label in (("configuration", "configurations"), *sweep,
                            ("snr_db", "SNRs"), ("indicator", "indicators"),
                            ("realization", "realizations")):
            values = {row[self._col(name)] for row in self.rows}
            swept.append(f"{len(values)} {label}")
        return (
            f"StudyResult({len(self.rows)} rows: {', '.join(swept)}; "
            f"{self.n_computed} cases computed, {self.n_reused} reused)"
        )

    def to_csv(self, path: str | os.PathLike[str] | None = None) -> str:
        """The tidy table as CSV text (floats in full precision); written if path given."""
        if path is not None:
            check_path("path", path)
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(self.columns)
        writer.writerows(self.rows)
        text = buf.getvalue()
        if path is not None:
            with open(path, "w", encoding="utf-8", newline="") as fh:
                fh.write(text)
        return text

    def to_pandas(self):
        """The tidy table as a ``pandas.DataFrame`` (needs the optional pandas)."""
        try:
            import pandas as pd
        except ImportError as err:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_pandas() needs pandas: pip install 'gearctrl[tables]'"
            ) from err
        return pd.DataFrame(list(self.rows), columns=list(self.columns))

    def values(self, *, configuration: str, input_speed: float, snr_db: float,
               indicator: str, level: int = 0, fault_type: str | None = None,
               ) -> tuple[np.ndarray, np.ndarray]:
        """Sizes and values, shape (realizations, n_sizes), of one indicator.

        The sizes are the crack depths [m] of a crack study, or the sizes [m] of one
        ``fault_type`` of a fault study (needed when the study has several; a crack
        study takes None or ``"crack"``).
        """
        sel_type = self._check_fault_type(fault_type)
        for name, value, column in (("configuration", configuration, "configuration"),
                                    ("input_speed", input_speed, "input_speed_hz"),
                                    ("snr_db", snr_db, "snr_db"),
                                    ("indicator", indicator, "indicator"),
                                    ("level", level, "level")):
            if value is None:
                raise TypeError(f"{name} is required, got None")
            self._check_filter(name, value, column)
        return self._select(configuration, input_speed, snr_db, indicator, level, sel_type)

    def _select(self, configuration: str, input_speed: float, snr_db: float, indicator: str,
                level: int, sel_type: str | None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`values` of filters already checked (``sel_type`` resolved)."""
        size_col = self._col("fault_size_m" if self.is_fault_study else "crack_depth_m")
        c_real, c_val = self._col("realization"), self._col("value")
        sel = self._selections.get(
            (configuration, input_speed, sel_type, snr_db, indicator, level), [])
        if not sel:
            raise ValueError(
                f"no rows for configuration={configuration!r}, input_speed={input_speed}, "
                f"snr_db={snr_db}, indicator={indicator!r}, level={level}"
                + (f", fault_type={sel_type!r}" if sel_type is not None else "")
            )
        sizes = np.fromiter((r[size_col] for r in sel), float, len(sel))
        real = np.fromiter((r[c_real] for r in sel), np.int64, len(sel))
        depths = np.unique(sizes)
        out = np.full((int(real.max()) + 1, depths.size), np.nan)
        out[real, np.searchsorted(depths, sizes)] = np.fromiter(
            (r[c_val] for r in sel), float, len(sel))
        return depths, out

    def _check_fault_type(self, fault_type: str | None) -> str | None:
        """The fault type to select rows by (None: every row, a crack study's only)."""
        types = self.fault_types
        if fault_type is None:
            if len(types) > 1:
                raise ValueError(
                    f"fault_type must be one of {list(types)} for a study of several fault "
                    "types, got None"
                )
            return types[0] if self.is_fault_study else None
        if not isinstance(fault_type, str) or fault_type not in types:
            raise ValueError(f"fault_type must be one of {list(types)}, got {fault_type!r}")
        return fault_type if self.is_fault_study else None

    def sensitivity_table(
        self, *, snr_db: float | None = None, configuration: str | None = None,
        input_speed: float | None = None, false_alarm: float = 0.05,
    ) -> list[dict[str, object]]:
        """Per indicator: Spearman sensitivity, trend sign, AUC and smallest detected size.

        One dict per (configuration, speed, SNR, indicator, level) matching the
        filters (and per fault type, ``fault_type``, in a fault study), with ``mean``,
        ``sd``, ``interval`` (2.5-97.5 % of single realisations), ``bootstrap_interval``
        (of the mean), ``trend`` (+1 rising, -1 falling, 0 flat), ``auc_smallest``
        (detection AUC of the smallest non-zero crack or fault size against healthy,
        oriented as the alarm, towards the side on which the largest size leaves
        healthy: 0.5 = no separation, 1 = full; ``alarm_direction`` +1 or -1 is that
        side), ``auc`` (the same for
        every non-zero size, a dict size -> AUC), ``smallest_detected_m`` (smallest size
        detected at ``false_alarm`` with probability >= 0.5, None if not even the
        largest), ``n_realizations`` and ``per_realization`` (rho of each realisation,
        realisation r of every indicator coming from the same noisy records, so
        indicators can be compared pairwise).
        """
        from ..metrics import detection_auc, sensitivity, smallest_detected

        snr_db = self._check_filter("snr_db", snr_db, "snr_db")
        configuration = self._check_filter("configuration", configuration, "configuration")
        input_speed = self._check_filter("input_speed", input_speed, "input_speed_hz")
        false_alarm = check_in_range("false_alarm", false_alarm, 0.0, 1.0, inclusive=False)
        out = []
        types = self.fault_types if self.is_fault_study else (None,)
        chosen = []
        for cfg, speed, snr, ind, level in self.groups():
            if snr_db is not None and snr != snr_db:
                continue
            if configuration is not None and cfg != configuration:
                continue
            if input_speed is not None and speed != input_speed:
                continue
            for ftype in types:
                chosen.append(((cfg, speed, snr, ind, level, ftype),
                               *self._select(cfg, speed, snr, ind, level, ftype)))
        # one sensitivity (its bootstrap above all) per set of selections on the same
        # sizes and realisations, each a batch entry: the bootstrap draws the same
        # resamples for every entry, so each row is what its own call gives (to the
        # rounding of a mean over another memory layout). At most _BATCH entries a
        # call: the bootstrap holds every resample of every entry at once.
        batches: dict[tuple, list[int]] = {}
        for i, (_, depths, vals) in enumerate(chosen):
            batches.setdefault((vals.shape, depths.tobytes()), []).append(i)
        groups = [members[k:k + _BATCH] for members in batches.values()
                  for k in range(0, len(members), _BATCH)]
        entry = [None] * len(chosen)  # each selection's (sensitivity, batch index)
        for members in groups:
            depths = chosen[members[0]][1]
            stacked = np.stack([chosen[i][2] for i in members], axis=1)  # (real, n, size)
            sens = sensitivity(depths, stacked, constant="zero")
            for j, i in enumerate(members):
                entry[i] = (sens, j)
        for ((cfg, speed, snr, ind, level, ftype), depths, vals), (sens, j) in zip(
                chosen, entry, strict=True):
            mean = float(sens.mean[j])
            row = {
                "configuration": cfg, "input_speed_hz": speed, "snr_db": snr,
                **({} if ftype is None else {"fault_type": ftype}),
                "indicator": ind, "level": level,
                "mean": mean, "sd": float(sens.sd[j]),
                "interval": tuple(float(v) for v in sens.interval[j]),
                "bootstrap_interval": tuple(float(v) for v in sens.bootstrap_interval[j]),
                "trend": int(np.sign(np.round(mean, 12))),
                "alarm_direction": None, "auc_smallest": None,
                "auc": {},
                "smallest_detected_m": None,
                "n_realizations": int(sens.n_realizations),
                "per_realization": tuple(float(v) for v in sens.per_realization[:, j]),
            }
            if depths[0] == 0.0 and depths.size >= 2:
                healthy, damaged = vals[:, 0], vals[:, 1:]
                auc = detection_auc(healthy, damaged)
                # one orientation for the AUC and the alarm: the side on which the
                # largest size leaves healthy. The Spearman trend can disagree for an
                # indicator that is not monotone in the size (it rose, then fell
                # below healthy: a residual RMS detected at the smallest spall read
                # an AUC of 0 there)
                rising = bool(auc[-1] >= 0.5)
                # the falling side counted as such (not 1 - AUC, whose rounding
                # would part two equal counts and so their ranks)
                auc = auc if rising else detection_auc(-healthy, -damaged)
                row["alarm_direction"] = 1 if rising else -1
                row["auc"] = {float(d): float(a)
                              for d, a in zip(depths[1:], auc, strict=True)}
                row["auc_smallest"] = float(auc[0])
                det = smallest_detected(depths[1:], healthy, damaged,
                                        false_alarm=false_alarm,
                                        direction="increasing" if rising
                                        else "decreasing")
                row["smallest_detected_m"] = det.smallest_level
            out.append(row)
        return out

    def detection_table(
        self, *, false_alarm: float = 0.05, snr_db: float | None = None,
        configuration: str | None = None, input_speed: float | None = None,
    ) -> list[dict[str, object]]:
        """The indicators ranked per fault type by how early they detect it.

        One dict per (configuration, speed, SNR, fault type, indicator, level) matching
        the filters, grouped by (configuration, speed, SNR, fault type) in table order
        and best first within each group, with

        - ``smallest_size_m``: the smallest non-zero size of the sweep [m];
        - ``auc_smallest``: the detection AUC at that size against the healthy
          reference (:func:`gearctrl.metrics.detection_auc`, oriented as the alarm, by
          the largest size: 0.5 = no separation, 1 = full);
        - ``smallest_detected_m``: the smallest size detected at ``false_alarm`` in at
          least half the realisations (:func:`gearctrl.metrics.smallest_detected`),
          None if not even the largest;
        - ``trend`` (+1 rising, -1 falling, 0 flat) and ``rank`` (1 = best).

        The rank orders by ``auc_smallest`` (higher first), then by
        ``smallest_detected_m`` (smaller first, undetected last); entries equal in both
        share a rank (competition ranking: 1, 1, 3), listed in the order of the
        indicators in the study, since nothing in the data tells them apart. A sweep
        without a size 0 has no reference: its AUC and detected size are None and it
        ranks last. A crack study has one fault type, ``"crack"``.

        Parameters
        ----------
        false_alarm : float, default 0.05
            False-alarm rate of the detection threshold, in (0, 1).
        snr_db, configuration, input_speed : optional
            Keep only these [dB], this ``"n_pinion/n_gear"`` and this [Hz].

        Returns
        -------
        list of dict

        Examples
        --------
        A tip-breakage sweep on the 20/30 pair at 10 dB, RMS against kurtosis:

        >>> import gearctrl as gc
        >>> from gearctrl.mesh import ToothBreakage
        >>> res = gc.run_study([gc.configuration(20, 30)], faults={"breakage": [
        ...     ToothBreakage(h) for h in (0.0, 0.5e-3, 1.5e-3)]}, snr_db=[10.0],
        ...     indicators=["rms", "kurtosis"], realizations=8, revolutions=5, rng=1,
        ...     progress=False)
        >>> best = res.detection_table()[0]
        >>> best["fault_type"], best["indicator"], best["rank"], best["smallest_size_m"]
        ('breakage', 'rms', 1, 0.0005)
        >>> 0.5 <= best["auc_smallest"] <= 1.0
        True
        """
        order: dict[tuple, list[dict[str, object]]] = {}
        false_alarm = check_in_range("false_alarm", false_alarm, 0.0, 1.0, inclusive=False)
        for row in self.sensitivity_table(snr_db=snr_db, configuration=configuration,
                                          input_speed=input_speed,
                                          false_alarm=false_alarm):
            ftype = row.get("fault_type", "crack")
            sizes = sorted(row["auc"])
            entry = {
                "configuration": row["configuration"], "input_speed_hz": row["input_speed_hz"],
                "snr_db": row["snr_db"], "fault_type": ftype,
                "indicator": row["indicator"], "level": row["level"],
                "smallest_size_m": sizes[0] if sizes else None,
                "auc_smallest": row["auc_smallest"],
                "smallest_detected_m": row["smallest_detected_m"],
                "trend": row["trend"],
            }
            group = (row["configuration"], row["input_speed_hz"], row["snr_db"], ftype)
            order.setdefault(group, []).append(entry)
        out = []
        for entries in order.values():
            keys = [_rank_key(e) for e in entries]
            ranked = sorted(range(len(entries)), key=lambda i: (keys[i], i))
            for i in ranked:
                # competition rank: one more than the entries strictly better
                rank = 1 + sum(k < keys[i] for k in keys)
                out.append({**entries[i], "rank": rank})
        return out

    def groups(self) -> list[tuple[str, float, float, str, int]]:
        """Distinct (configuration, speed, snr, indicator, level) in table order."""
        return list(self._groups)

    @functools.cached_property
    def _groups(self) -> tuple[tuple[str, float, float, str, int], ...]:
        """:meth:`groups`, computed once from the selections (which keep the table's
        order of first appearance)."""
        return tuple(dict.fromkeys((cfg, speed, snr, ind, level)
                                   for cfg, speed, _, snr, ind, level in self._selections))


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
