"""The piece grid: how every sample interval is cut and stepped.

Every simulator steps intervals of one length ``step`` [s] (the sample interval, or a
fraction of it). An interval without a cut takes ``substeps`` equal steps (the linear
step, :mod:`.linear_step`) and ends with the stiff tail. An interval with cuts inside
(stiffness jumps at tooth entries and exits, kinks and steep ramps of a sampled curve;
later controller ticks and switching instants) is cut into pieces there, of at most
``PIECE_SHARE`` of the longest substep, each one step (of the piece's length met once:
a CF4 step, :mod:`.maps`), with these rules:

1. **Every cut is cut at**, jumps and kinks alike: the tail's map is exact only to first
   order in a stiffness slope that stays one across it, and a kink inside it left an
   error that no substep could shorten.
2. **The tail.** Only the piece that ends at the sample instant ends with the tail, and
   only when it is more than two tails long.
3. **Short last piece.** A cut within two tails of the end leaves a last piece too
   short for a tail: that whole piece is one map of the tail's kind (exact for the stiff
   relaxation, to first order in the stiffness slope).
4. **Pre-tail.** The piece before such a short piece ends on the cut with a tail of its
   own, so that the stiff modes reach it on their own equilibrium rather than on a CF4
   step's lagging one, which they could not forget before the sample.

The step check steps its window with the maps of the tail's kind split in two
(``tail_split=2``): their first-order error then shows in the check as the steps'
does.

Why a tail at all: over a step much longer than ``1 / rate`` a stiff mode (the
coupling damping gives rates of 1e8 to 1e9 1/s) ends on the equilibrium that the
step's model of the stiffness gives it: for a CF4 step that of an instant inside the
step, for the linear step that of the step's straight line, without the curvature of
the stiffness at its end. Either way the accelerations tied to the couplings would be
off at the sample (dropping the tail after linear steps left 1.7e-5 of their maximum at
the rule's substeps). A tail of ``10 / rate`` stepped by one map exact to first order in
the stiffness slope (:class:`~.expm.LinearTable`) lets every stiff mode forget that and
settle where the physics puts it, ``1 / rate`` behind its moving equilibrium.

This is the only module that cuts intervals into pieces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["STEP", "TAIL", "PIECE_SHARE", "STIFF_RATIO", "Cuts", "Pieces", "substep_count",
           "stiff_tail", "cut_intervals", "interval_pieces", "period_pieces"]

STEP = 0
"""Piece kind: one step (the linear step at the substep's length, else CF4)."""
TAIL = 1
"""Piece kind: one map exact to first order in the stiffness slope (the stiff tail, or
a short last piece after a jump)."""

PIECE_SHARE = 0.5
"""Pieces of split intervals are at most this share of the longest substep. Their
lengths are mostly met once, so they take CF4 steps (two exponentials each, no table;
:mod:`.maps`), whose error on the modes with ``substep * rate`` near one (the bearings'
overdamped modes) is several times the table steps' at the same length; at half the
length it is below theirs."""

STIFF_RATIO = 5.0
"""A mode with ``rate * substep`` above this is stiff at that substep (its tail is then
at most two substeps long). A higher threshold left the 1.1e8 1/s coupling mode of the
baseline untailed on the short substeps of high speeds."""


@dataclass(frozen=True)
class Cuts:
    """Instants inside sample intervals where the stepping must cut, sorted by interval
    and time: ``owner`` (n,) the interval (an index into the intervals being cut),
    ``time`` (n,) [s], ``jump`` (n,) whether the stiffness jumps there (True) or only
    bends (a kink, or a point inside a steep ramp); ``soft`` (n,) or None: a kink the
    steps cross at full order (their node values are the stiffness's exact mean and
    trend over each step), cut at only where a stiff tail would cross it, within two
    tails of an interval's end."""

    owner: np.ndarray
    time: np.ndarray
    jump: np.ndarray
    soft: np.ndarray | None = None

    @classmethod
    def none(cls) -> Cuts:
        return cls(np.empty(0, dtype=int), np.empty(0), np.empty(0, dtype=bool))


@dataclass(frozen=True)
class Pieces:
    """Intervals ``[starts_i, starts_i + step]`` [s] and how each is stepped.

    An unsplit interval takes ``substeps`` steps of ``h`` and then the tail
    (``tail`` [s], 0 without one, as ``tail_split`` equal maps). Split intervals are cut
    into the pieces listed in time order per interval: ``piece_owner`` (interval), ``piece_start``,
    ``piece_length`` [s], ``piece_kind`` (:data:`STEP` or :data:`TAIL`) and
    ``piece_at_cut`` (the piece ends on a cut: the state there is wanted by the pinion
    law's next pass).
    """

    starts: np.ndarray
    step: float
    substeps: int
    h: float
    tail: float
    tail_split: int
    split: np.ndarray
    piece_owner: np.ndarray
    piece_start: np.ndarray
    piece_length: np.ndarray
    piece_kind: np.ndarray
    piece_at_cut: np.ndarray


def substep_count(seconds: float, longest: float) -> int:
    """The fewest equal substeps of at most ``longest`` in ``seconds`` (any one unit).

    The ``- 1e-9`` keeps an exact multiple of ``longest`` from gaining a substep through
    rounding.
    """
    return max(1, math.ceil(seconds / longest - 1e-9))


def stiff_tail(a: np.ndarray, substep: float, interval: float) -> float:
    """[s] The stiff tail's length: ``10 / rate`` for the slowest stiff rate of the state
    matrix ``a``, or 0 when no mode is stiff at ``substep`` [s].

    A rate counts as stiff when ``rate * substep > STIFF_RATIO`` and its tail fits in half
    the sample ``interval`` [s]. ``a`` is taken at a reference stiffness: the stiff rates
    come from the coupling damping and barely depend on the mesh stiffness, so one value
    serves the whole curve.
    """
    rates = np.sort(-np.linalg.eigvals(a).real)
    stiff = rates[(rates * substep > STIFF_RATIO)
                  & (10.0 / np.maximum(rates, 1e-300) <= 0.5 * interval)]
    return 10.0 / float(stiff[0]) if stiff.size else 0.0


def cut_intervals(starts: np.ndarray, step: float, cuts: Cuts, *, substeps: int,
                  tail: float, piece_step: float, whole_steps: bool = False,
                  tail_split: int = 1) -> Pieces:
    """The pieces of the intervals ``[starts, starts + step]`` [s] cut at ``cuts``.

    ``substeps`` steps serve an unsplit interval (the rest of it after the tail);
    pieces of split intervals are cut into equal steps of at most ``PIECE_SHARE *
    piece_step`` [s], or with ``whole_steps`` into whole substeps of an unsplit
    interval's length and a rest in parts of at most ``PIECE_SHARE`` substeps (the
    tables then serve all but the rest); ``tail_split``: each
    map of the tail's kind stepped as that many equal ones. Cuts within 1e-9 of a step
    of an interval's end count as that end: a piece of round-off length would have an
    exponential of pure round-off.
    """
    starts = np.asarray(starts, dtype=float)
    n = starts.size
    h = (step - tail) / substeps
    tol = 1e-9 * step
    owner, time, jump = cuts.owner, cuts.time, cuts.jump
    inside = (time > starts[owner] + tol) & (time < starts[owner] + step - tol)
    if cuts.soft is not None:
        # the tail's map is exact to first order in a stiffness slope that stays one:
        # a kink inside it would leave the stiff modes' bend to the sample unresolved
        inside &= ~cuts.soft | (time > starts[owner] + step - 2.0 * tail)
    owner, time, jump = owner[inside], time[inside], jump[inside]
    first = np.searchsorted(owner, np.arange(n), side="left")
    count = np.searchsorted(owner, np.arange(n), side="right") - first
    end = starts + step
    split = count > 0
    idx = np.flatnonzero(split)
    out: dict[str, list[np.ndarray]] = {k: [] for k in ("owner", "start", "length", "kind",
                                                      "at_cut")}

    def add(owners: np.ndarray, start: np.ndarray, length: np.ndarray, kind: int,
            at_cut: np.ndarray) -> None:
        at_cut = np.broadcast_to(at_cut, owners.shape)
        parts = tail_split if kind == TAIL else 1
        for q in range(parts):  # a map of the tail's kind as `parts` equal ones
            out["owner"].append(owners)
            out["start"].append(start + q * length / parts)
            out["length"].append(length / parts)
            out["kind"].append(np.full(owners.size, kind))
            out["at_cut"].append(at_cut if q == parts - 1 else np.zeros(owners.size, bool))

    if idx.size:
        cnt = count[idx]
        n_cut = int(cnt.max())
        rows = np.arange(idx.size)
        # each split interval's cut points in a row: its start, the cuts inside it, its
        # end (inf pads the rows of intervals with fewer cuts)
        edges = np.full((idx.size, n_cut + 2), np.inf)
        edges[:, 0] = starts[idx]
        for j in range(n_cut):
            sel = cnt > j
            edges[sel, 1 + j] = time[first[idx][sel] + j]
        edges[rows, cnt + 1] = end[idx]
        has_tail = tail > 0.0
        short_last = (edges[rows, cnt + 1] - edges[rows, cnt] <= 2.0 * tail) & has_tail
        for j in range(n_cut + 1):
            ok = cnt >= j
            a, b = edges[ok, j], edges[ok, j + 1]
            last = cnt[ok] == j
            # rule 2, and rule 4 (the piece before a short last one)
            with_tail = last & (b - a > 2.0 * tail) & has_tail
            with_tail |= (cnt[ok] == j + 1) & short_last[ok] & (b - a > 2.0 * tail)
            short = last & ~with_tail & has_tail  # rule 3
            b_main = np.where(with_tail, b - tail, b)
            own = idx[ok]
            ends_on_cut = ~last  # the segment ends on a cut, not on the interval's end
            add(own[short], a[short], (b - a)[short], TAIL, np.zeros(int(short.sum()), bool))
            span = b_main - a
            if whole_steps:
                n_full = np.floor(span / h + 1e-9).astype(int)
                rest = span - n_full * h
                # the rest in equal parts of at most PIECE_SHARE substeps
                n_rest = np.where(rest > 1e-9 * h,
                                  np.ceil(rest / (PIECE_SHARE * h) - 1e-9), 0).astype(int)
                n_sub = n_full + n_rest
                lone = n_sub == 0  # shorter than the round-off of one substep
                n_sub[lone] = 1
            else:
                n_sub = np.maximum(1, np.ceil(span / (PIECE_SHARE * piece_step)
                                              - 1e-9)).astype(int)
            n_sub[short] = 0
            for q in range(int(n_sub.max(initial=0))):
                sub = n_sub > q
                if whole_steps:
                    part = rest[sub] / np.maximum(n_rest[sub], 1)
                    length = np.where(q < n_full[sub], h, part)
                    length = np.where(lone[sub], span[sub], length)
                    start = a[sub] + np.minimum(q, n_full[sub]) * h + np.maximum(
                        q - n_full[sub], 0) * part
                else:
                    length = span[sub] / n_sub[sub]
                    start = a[sub] + q * length
                at_cut = (q == n_sub[sub] - 1) & ends_on_cut[sub] & ~with_tail[sub]
                add(own[sub], start, length, STEP, at_cut)
            add(own[with_tail], b_main[with_tail], np.full(int(with_tail.sum()), tail), TAIL,
                ends_on_cut[with_tail])
        p_owner = np.concatenate(out["owner"])
        p_start = np.concatenate(out["start"])
        order = np.lexsort((p_start, p_owner))  # pieces compose in time order
        pieces = {k: np.concatenate(v)[order] for k, v in out.items()}
    else:
        pieces = {"owner": np.empty(0, dtype=int), "start": np.empty(0),
                  "length": np.empty(0), "kind": np.empty(0, dtype=int),
                  "at_cut": np.empty(0, dtype=bool)}
    return Pieces(starts=starts, step=step, substeps=substeps, h=h, tail=tail,
                  tail_split=tail_split, split=split,
                  piece_owner=pieces["owner"], piece_start=pieces["start"],
                  piece_length=pieces["length"], piece_kind=pieces["kind"],
                  piece_at_cut=pieces["at_cut"])


def interval_pieces(a_ref: np.ndarray, starts: np.ndarray, step: float, cuts: Cuts,
                    longest: float, *, whole_steps: bool = False) -> Pieces:
    """:func:`cut_intervals` with the substeps of at most ``longest`` [s] and the tail
    that the state matrix ``a_ref`` (at a reference stiffness) gives them."""
    m = substep_count(step, longest)
    tail = stiff_tail(a_ref, step / m, step)
    return cut_intervals(starts, step, cuts, substeps=m, tail=tail, piece_step=longest,
                         whole_steps=whole_steps)


def period_pieces(starts: np.ndarray, step: float, cuts: Cuts, longest: float) -> Pieces:
    """Pieces of a general periodic ``A(t)`` (no stiff tail): every interval cut at its
    cuts into equal CF4 steps of at most ``longest`` [s] (:func:`~.cf4.step_maps`)."""
    return cut_intervals(starts, step, cuts, substeps=substep_count(step, longest),
                         tail=0.0, piece_step=longest)
