"""Transition maps of the piece grid: one builder for every simulator.

The map of an interval is the product, in time order, of the maps of its pieces: a CF4
step is two exponentials of the affine matrix at one scalar stiffness each
(:func:`~.cf4.kappas`), a piece of the tail's kind one map exact to first order in the
stiffness slope. Exponentials of a length that recurs (the substep of unsplit
intervals, the tail) come from :class:`~.expm.Tables`; the others (pieces cut at jumps)
from the batched Pade exponential.

Several cases (a batch of curves) share the grid: where a case's stiffness values
agree with the first case's (a cracked tooth out of contact), its maps are not
computed again (:class:`MapSet` keeps the first case's maps and the others'
differences). Over a period of several revolutions (the hunting period of a gear-tooth
fault) intervals whose stiffness values repeat those of another revolution share one
map.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cf4 import NODES, kappas
from .expm import Tables, expm_balanced
from .pieces import CF4, TAIL, Pieces

__all__ = ["MapSet", "build_maps", "TAIL_POINTS"]

TAIL_POINTS = np.array([0.25, 0.75])
"""Where the stiffness is read in a piece of the tail's kind (shares of its length):
the mean and the slope of these two values are the centre value and slope of a linear
stiffness, which is all the first-order map needs."""

_SAME_RTOL = 1e-13
"""Stiffness values this close (relative) to the first case's reuse its maps: the maps
then agree to round-off, far below the tables' 1e-10."""

_TABLE_MIN = 16
"""Pieces of one length from which a table of that length pays: a table costs 17 to 33
exponentials to build, a piece two."""

_REPEAT_QUANTUM = 2.0**-36
"""Stiffness values of two intervals this close (relative to the largest) make the same
map over a period of several revolutions (the round-off of the stiffness at times a
revolution apart is ~1e-13; the effect on a map below 1e-11)."""


@dataclass(frozen=True)
class MapSet:
    """Maps of several cases that mostly agree with the first one's.

    ``base`` (n, N, N) are the first case's maps. Each part ``(cases, index, values)`` of
    ``overrides`` says: case ``cases[j]`` has the map ``values[j]`` at interval
    ``index[j]``; everywhere else a case has the base map. ``cut_maps`` (single case
    only): ``(interval, time, map)``, the maps from the start of an interval to each of
    its cuts, or None.
    """

    base: np.ndarray
    overrides: list[tuple[np.ndarray, np.ndarray, np.ndarray]]
    n_case: int
    cut_maps: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None


def _work_list(values: np.ndarray) -> np.ndarray:
    """(n_cases, n) bool: maps to compute; the others equal the first case's maps.

    ``values`` (n_cases, n, ...) are the stiffness values an interval's map depends on.
    """
    work = np.ones(values.shape[:2], dtype=bool)
    if values.shape[0] > 1:
        close = np.abs(values[1:] - values[:1]) <= _SAME_RTOL * np.abs(values[:1])
        work[1:] = ~close.reshape(values.shape[0] - 1, values.shape[1], -1).all(axis=-1)
    return work


def _compose_by_rank(e: np.ndarray, group: np.ndarray, rank: np.ndarray,
                     n_group: int) -> np.ndarray:
    """Products (n_group, N, N) of the factors ``e`` of each group, in order of rank
    (later factors on the left): one batched product per rank."""
    out = np.empty((n_group, *e.shape[1:]))
    for r in range(int(rank.max(initial=-1)) + 1):
        sel = np.flatnonzero(rank == r)
        out[group[sel]] = e[sel] if r == 0 else e[sel] @ out[group[sel]]
    return out


def _unique_rows(values: np.ndarray, quantum: float) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the first of each class of rows equal to within ``quantum``, and the
    class of every row."""
    _, first, same = np.unique(np.round(values / quantum).astype(np.int64), axis=0,
                               return_index=True, return_inverse=True)
    return first, same.ravel()


def build_maps(a0: np.ndarray, a1: np.ndarray, pieces: Pieces, schedule: object,
               tables: Tables, *, intervals: np.ndarray | None = None,
               repeats: bool = False, keep_cuts: bool = False) -> MapSet:
    """The maps of every interval of ``pieces`` for every case of ``schedule``.

    ``a0``, ``a1`` (N, N): the stepped matrix ``A(k) = a0 + k a1``; ``intervals``: the
    schedule's sample interval of each grid interval (the pinion law reads its angle
    trajectory there; default: the schedule finds it); ``repeats``: share the maps of
    unsplit intervals whose values repeat (a period of several revolutions);
    ``keep_cuts``: also return the maps from each interval's start to its cuts.
    """
    n_case, n = schedule.n_cases, pieces.starts.size
    size = a0.shape[0]
    m, h, tail = pieces.substeps, pieces.h, pieces.tail
    if intervals is None:
        finder = getattr(schedule, "interval_of", None)
        intervals = (finder(pieces.starts + 0.5 * pieces.step) if finder is not None
                     else np.zeros(n, dtype=int))
    base = np.empty((n, size, size))
    overrides = []

    # unsplit intervals: stiffness at 2 m Gauss nodes, then at a quarter and three
    # quarters of the tail
    regular = np.flatnonzero(~pieces.split)
    parts = pieces.tail_split
    tail_mid = (pieces.step - tail + tail * ((np.arange(parts)[:, None] + TAIL_POINTS[None, :])
                                             / parts).ravel()) if tail else np.empty(0)
    offsets = np.concatenate([(np.arange(m)[:, None] + NODES[None, :]).ravel() * h, tail_mid])
    k_reg = schedule.stiffness(pieces.starts[regular][:, None] + offsets[None, :],
                               intervals[regular][:, None])
    # a curve from samples: its exact mean and trend over each step and tail part
    # (the schedule's line_values), which a kink inside them leaves at full order
    line = getattr(schedule, "line_values", None)
    if line is not None:
        n_c, n_r = k_reg.shape[:2]
        lo = pieces.starts[regular][:, None] + np.arange(m)[None, :] * h  # (n_reg, m)
        nodes = k_reg[:, :, :2 * m].reshape(n_c, n_r, m, 2)
        line(nodes, lo, lo + h, NODES)
        k_reg[:, :, :2 * m] = nodes.reshape(n_c, n_r, 2 * m)
        if tail:
            lo = (pieces.starts[regular][:, None] + (pieces.step - tail)
                  + np.arange(parts)[None, :] * (tail / parts))  # (n_reg, parts)
            ends = k_reg[:, :, 2 * m:].reshape(n_c, n_r, parts, 2)
            line(ends, lo, lo + tail / parts, TAIL_POINTS)
            k_reg[:, :, 2 * m:] = ends.reshape(n_c, n_r, 2 * parts)
    work_reg = _work_list(k_reg)
    rc, ri = np.nonzero(work_reg)
    kr = k_reg[rc, ri]  # (n_work, 2 m (+ 2 with a tail))
    del k_reg
    repeat = None
    if repeats and kr.shape[0] > 1:
        first_u, repeat = _unique_rows(kr, float(np.abs(kr).max()) * _REPEAT_QUANTUM)
        kr = kr[first_u]
    # Gauss nodes alternate C1, C2 along the offsets: even columns are C1, odd ones C2
    kap_cf4 = kappas(kr[:, 0:2 * m:2], kr[:, 1:2 * m:2])  # 2 x (n_work, m)
    if ri.size:
        table = tables.get(0.5 * h, *kap_cf4)
        prod = None
        for j in range(m):
            # both exponentials of a substep from one interpolation
            pair = table(np.stack([kap_cf4[0][:, j], kap_cf4[1][:, j]]))
            # later exponentials multiply from the left
            prod = pair[0] if prod is None else pair[0] @ prod
            prod = pair[1] @ prod
        for q in range(parts if tail else 0):  # the tail, as `parts` equal maps
            k_in = kr[:, 2 * m + 2 * q:2 * m + 2 * q + 2]
            tail_map = tables.get(tail / parts, 0.5 * (k_in[:, 0] + k_in[:, 1]),
                                  tail=True).maps(tail / parts, k_in[:, 0], k_in[:, 1])
            prod = tail_map if prod is None else tail_map @ prod
        if repeat is not None:
            prod = prod[repeat]
        n0 = int(np.count_nonzero(rc == 0))  # the work list is ordered by case
        base[regular[ri[:n0]]] = prod[:n0]
        overrides.append((rc[n0:], regular[ri[n0:]], prod[n0:]))
        del prod

    # split intervals: the maps of every piece, composed in time order
    owner = pieces.piece_owner
    cut_maps = None
    if owner.size:
        kind = pieces.piece_kind
        ps, pl = pieces.piece_start, pieces.piece_length
        cf4 = kind == CF4
        points = ps[:, None] + np.where(cf4[:, None], NODES[None, :],
                                        TAIL_POINTS[None, :]) * pl[:, None]
        k_pc = schedule.stiffness(points, intervals[owner][:, None])  # (C, n_pieces, 2)
        if line is not None:
            for sel, shares in ((cf4, NODES), (~cf4, TAIL_POINTS)):
                if sel.any():
                    values = k_pc[:, sel]
                    line(values, ps[sel], ps[sel] + pl[sel], shares)
                    k_pc[:, sel] = values
        # pieces are sorted by interval: `first` marks where each interval's run
        # begins, `group` numbers the intervals, `rank` is a piece's place in its run
        first = np.r_[True, owner[1:] != owner[:-1]]
        group = np.cumsum(first) - 1
        n_group = int(group[-1]) + 1
        rank = np.arange(owner.size) - np.flatnonzero(first)[group]
        # whole intervals compare in the work list: pad their pieces to one length
        padded = np.zeros((n_case, n_group, int(rank.max()) + 1, 2))
        padded[:, group, rank] = k_pc
        work_grp = _work_list(padded)  # (C, n_group)
        pc, pi = np.nonzero(work_grp[:, group])
        e_pc = np.empty((pc.size, size, size))
        sel = cf4[pi]
        if sel.any():
            c, i = pc[sel], pi[sel]
            ka, kb = kappas(k_pc[c, i, 0], k_pc[c, i, 1])
            tau = 0.5 * pl[i]
            whole = np.abs(tau - 0.5 * h) <= 1e-12 * h
            e = np.empty((c.size, size, size))
            if whole.any():  # pieces of the tabulated substep
                table = tables.get(0.5 * h, ka[whole], kb[whole])
                e[whole] = table(kb[whole]) @ table(ka[whole])
            rest = ~whole
            if rest.any():
                tau_r, ka_r, kb_r = tau[rest], ka[rest], kb[rest]
                same = None
                if repeats:
                    # a piece that repeats one of another revolution (same length and
                    # stiffness to round-off) shares its map; lengths compare relative to
                    # themselves (steps of 2**-32 in log2), so a short piece only meets
                    # its own length
                    key = np.column_stack([np.log2(tau_r) * 2.0**32, np.column_stack(
                        [ka_r, kb_r]) / (float(np.abs([ka_r, kb_r]).max()) * _REPEAT_QUANTUM)])
                    first_u, same = _unique_rows(key, 1.0)
                    tau_r, ka_r, kb_r = tau_r[first_u], ka_r[first_u], kb_r[first_u]
                e_r = _rest_exponentials(a0, a1, tables, tau_r, ka_r, kb_r)
                e[rest] = e_r if same is None else e_r[same]
            e_pc[sel] = e
        sel = kind[pi] == TAIL
        if sel.any():
            k_in = k_pc[pc[sel], pi[sel]]
            e_pc[sel] = tables.get(tail / parts, k_in.mean(axis=-1), tail=True).maps(
                pl[pi[sel]], k_in[:, 0], k_in[:, 1])
        # one product per (case, interval) pair of the work list
        pair_c, pair_g = np.nonzero(work_grp)
        pair_id = np.full((n_case, n_group), -1)
        pair_id[pair_c, pair_g] = np.arange(pair_c.size)
        slot = pair_id[pc, group[pi]]
        if keep_cuts:
            prods, cut_maps = _compose_keeping_cuts(e_pc, slot, rank[pi], pair_c.size,
                                                    pieces, pi)
        else:
            prods = _compose_by_rank(e_pc, slot, rank[pi], pair_c.size)
        interval = owner[first][pair_g]
        n0 = int(np.count_nonzero(pair_c == 0))
        base[interval[:n0]] = prods[:n0]
        overrides.append((pair_c[n0:], interval[n0:], prods[n0:]))
    return MapSet(base=base, overrides=overrides, n_case=n_case, cut_maps=cut_maps)


def _compose_keeping_cuts(e: np.ndarray, group: np.ndarray, rank: np.ndarray,
                          n_group: int, pieces: Pieces, pi: np.ndarray
                          ) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """:func:`_compose_by_rank`, also keeping the partial products that end on a cut:
    ``(interval, time, map)`` from the interval's start to that cut."""
    out = np.empty((n_group, *e.shape[1:]))
    at_cut = pieces.piece_at_cut[pi]
    partial = np.empty((int(at_cut.sum()), *e.shape[1:]))
    slot = np.cumsum(at_cut) - 1
    for r in range(int(rank.max(initial=-1)) + 1):
        sel = np.flatnonzero(rank == r)
        out[group[sel]] = e[sel] if r == 0 else e[sel] @ out[group[sel]]
        keep = sel[at_cut[sel]]
        partial[slot[keep]] = out[group[keep]]
    ends = pieces.piece_start[pi] + pieces.piece_length[pi]
    return out, (pieces.piece_owner[pi][at_cut], ends[at_cut], partial)


def _rest_exponentials(a0: np.ndarray, a1: np.ndarray, tables: Tables, tau: np.ndarray,
                       ka: np.ndarray, kb: np.ndarray) -> np.ndarray:
    """The CF4 step maps (n, N, N) of pieces of other lengths than the substep.

    A length met by at least :data:`_TABLE_MIN` pieces (the equal parts a sampled
    curve's steep ramps are cut into, one ramp per tooth entry at a constant speed) is
    interpolated from a table of that length: its build (a few dozen exponentials, kept
    for later passes and simulations) costs less than the pieces' own. Other lengths
    (the pieces before and after a jump) are exponentiated directly.
    """
    out = np.empty((tau.size, *a0.shape))
    # lengths equal to 1e-12 of themselves share a table of the first one's length:
    # differences of cut times round at ~1e-17 s, and the map moves by at most the
    # relative change of its length (x exp(-x) <= 1/e on the decaying modes)
    _, group = np.unique(np.round(np.log2(tau) * 2.0**40), return_inverse=True)
    group = group.ravel()
    counts = np.bincount(group)
    for g in np.flatnonzero(counts >= _TABLE_MIN):
        sel = np.flatnonzero(group == g)
        table = tables.get(float(tau[sel[0]]), ka[sel], kb[sel])
        # ka is applied first (the right factor), as kappas orders them
        out[sel] = table(kb[sel]) @ table(ka[sel])
    direct = np.flatnonzero(counts[group] < _TABLE_MIN)
    if direct.size:
        t, a, b = tau[direct], ka[direct], kb[direct]
        out[direct] = _exp(a0, a1, t, b) @ _exp(a0, a1, t, a)
    return out


def _exp(a0: np.ndarray, a1: np.ndarray, tau: np.ndarray, kappa: np.ndarray) -> np.ndarray:
    """``exp(tau (a0 + kappa a1))`` (n, N, N) for lengths ``tau`` [s] and stiffnesses
    ``kappa`` [N/m] (n,), directly."""
    return expm_balanced(tau[:, None, None] * (a0[None] + kappa[:, None, None] * a1[None]))
