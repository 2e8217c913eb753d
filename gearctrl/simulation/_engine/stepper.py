"""The stepper: one system, one interval length, its substeps, tail and tables.

A :class:`Stepper` is what every simulator holds while it steps: the stepped matrix
``A(k) = a0 + k a1`` (the reduced gearbox with its forcing column, or a loop with its
augmented inputs), the interval length, the substeps and stiff tail that length
takes, and the exponential tables, shared by every chunk, pass and rerun of one
simulation (a stepper made from another by :meth:`with_substep` or :meth:`divided`
keeps them: a table is keyed by its length).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .expm import DirectTables, Tables
from .maps import MapSet, build_maps
from .pieces import Pieces, cut_intervals, stiff_tail, substep_count

__all__ = ["Stepper", "MAX_PERIOD_MAPS", "CHUNK", "MAX_SUBSTEPS"]

MAX_PERIOD_MAPS = 2**15
"""Most maps kept for one period of a sample grid (32768 maps of 11 x 11 doubles are
32 MB): beyond it a record is stepped in chunks instead."""

CHUNK = 2**14
"""Sample intervals whose maps are held at once when the grid does not repeat (bounds
the memory, not the record)."""

MAX_SUBSTEPS = 20000
"""Most substeps in one interval (0.1 s at 5 us)."""


@dataclass(frozen=True)
class Stepper:
    """Intervals of ``step`` [s] of ``A(k) = a0 + k a1``, in substeps of at most
    ``longest`` [s]; ``n_z`` rows of the state are stepped (the rest is the augmented
    forcing); ``k_ref`` [N/m] sets the stiff rates of the tail (they barely depend on
    ``k``); ``whole_steps``: pieces of cut intervals in whole substeps and a rest (see
    :func:`~.pieces.cut_intervals`)."""

    a0: np.ndarray
    a1: np.ndarray
    n_z: int
    step: float
    longest: float
    k_ref: float
    tables: Tables
    substeps: int
    tail: float
    whole_steps: bool = False
    tail_split: int = 1

    @classmethod
    def build(cls, a0: np.ndarray, a1: np.ndarray, n_z: int, step: float, longest: float,
              k_ref: float, k_range: tuple[float, float], *, whole_steps: bool = False,
              tables: Tables | None = None) -> Stepper:
        tables = Tables(a0, a1, k_range) if tables is None else tables
        m, tail = cls._substeps(a0, a1, n_z, k_ref, step, longest)
        return cls(a0, a1, n_z, step, longest, k_ref, tables, m, tail, whole_steps)

    @staticmethod
    def _substeps(a0: np.ndarray, a1: np.ndarray, n_z: int, k_ref: float, step: float,
                  longest: float) -> tuple[int, float]:
        if step / longest > MAX_SUBSTEPS:
            # the products of one interval are a Python loop over its substeps: refuse
            # before it runs for days
            raise ValueError(
                f"intervals of {step:.6g} s in substeps of at most {longest:.6g} s need "
                f"{step / longest:.3g} substeps each, more than {MAX_SUBSTEPS}: use time "
                f"points at most {MAX_SUBSTEPS * longest:.3g} s apart, or a longer "
                "max_substep")
        m = substep_count(step, longest)
        a = a0[:n_z, :n_z] + k_ref * a1[:n_z, :n_z]  # without the forcing columns
        return m, stiff_tail(a, step / m, step)

    @property
    def substep(self) -> float:
        """[s] The substep of an uncut interval, its tail included."""
        return self.step / self.substeps

    @property
    def h(self) -> float:
        """[s] The step of an uncut interval (its tail excluded)."""
        return (self.step - self.tail) / self.substeps

    def cost(self) -> int:
        """Maps of one unsplit interval from the tables (each also one product): a
        step per substep and the tail."""
        return self.substeps + (1 if self.tail else 0)

    def resized(self, step: float, longest: float) -> Stepper:
        """The same system over intervals of ``step`` [s] in substeps of at most
        ``longest`` [s], with the same tables."""
        m, tail = self._substeps(self.a0, self.a1, self.n_z, self.k_ref, step, longest)
        return replace(self, step=step, longest=longest, substeps=m, tail=tail)

    def with_substep(self, longest: float) -> Stepper:
        """The same intervals in substeps of at most ``longest`` [s]."""
        return self.resized(self.step, longest)

    def halved(self) -> Stepper:
        """The same intervals with substeps half as long, and the maps of the tail's kind
        split in two (the step check: both errors then show)."""
        return replace(self.with_substep(0.5 * self.substep), tail_split=2)

    def divided(self, parts: int) -> Stepper:
        """The same system over intervals ``parts`` times shorter."""
        return self.resized(self.step / parts, self.longest)

    def pieces(self, starts: np.ndarray, schedule: object) -> Pieces:
        """The intervals ``[starts, starts + step]`` [s] cut where ``schedule`` says."""
        return cut_intervals(starts, self.step, schedule.cuts(starts, self.step),
                             substeps=self.substeps, tail=self.tail, piece_step=self.longest,
                             whole_steps=self.whole_steps, tail_split=self.tail_split)

    def maps(self, starts: np.ndarray, schedule: object, *, intervals: np.ndarray | None = None,
             repeats: bool = False, keep_cuts: bool = False, direct: bool = False) -> MapSet:
        """The maps of the intervals ``[starts, starts + step]`` [s] for every case of
        ``schedule`` (see :func:`~.maps.build_maps`); ``direct``: without tables (an
        interval length met once)."""
        tables = DirectTables(self.a0, self.a1, self.tables) if direct else self.tables
        return build_maps(self.a0, self.a1, self.pieces(starts, schedule), schedule,
                          tables, intervals=intervals, repeats=repeats,
                          keep_cuts=keep_cuts)
