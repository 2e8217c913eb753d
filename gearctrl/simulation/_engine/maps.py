"""Transition maps of the piece grid: one builder for every simulator.

The map of an interval is the product, in time order, of the maps of its pieces. A
step of the substep is the linear step (:mod:`.linear_step`: exact at the step's mean
stiffness and to first order in its trend, one interpolation of its table); a step of
another length (a piece cut at a jump or inside a steep ramp) is a CF4 step on the same
mean and trend, two exponentials of the affine matrix at one scalar stiffness each
(:func:`~.cf4.kappas`), from a table of that length when it recurs, else from the
batched Pade exponential; a piece of the tail's kind is one map exact to first order in
the stiffness slope, from the tail's table.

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

from . import cf4
from .expm import Tables, expm_balanced
from .linear_step import NODES, line_nodes, moments
from .pieces import STEP, Pieces

__all__ = ["MapSet", "build_maps", "TAIL_POINTS"]

TAIL_POINTS = np.array([0.25, 0.75])
"""Where the stiffness is read in a piece of the tail's kind (shares of its length):
the mean of these two values is the mean of a linear stiffness (the line's slope then
comes from its value at the end, :data:`_END_SHARE`)."""

_END_SHARE = 1.0 - 1e-6
"""Where a tail piece's end value is read (a share of its length): just inside it, on
the piece's side of a jump at the sample instant (cuts within 1e-9 of a step of the
end count as the end)."""

_TAIL_SHARES = np.r_[TAIL_POINTS, _END_SHARE]
"""A tail piece's points in the piece grid's one array of values: its quarter, three
quarters and end."""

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

    # unsplit intervals: stiffness at 3 m Gauss nodes, then at a quarter and three
    # quarters of each tail part, then at each part's end
    regular = np.flatnonzero(~pieces.split)
    parts = pieces.tail_split
    n_nodes = NODES.size
    tail_mid = (pieces.step - tail + tail * ((np.arange(parts)[:, None] + TAIL_POINTS[None, :])
                                             / parts).ravel()) if tail else np.empty(0)
    tail_end = (pieces.step - tail + tail * (np.arange(parts) + _END_SHARE) / parts
                if tail else np.empty(0))
    offsets = np.concatenate([(np.arange(m)[:, None] + NODES[None, :]).ravel() * h, tail_mid,
                              tail_end])
    # a curve that bends at its samples: its exact mean and trend over each step and
    # tail part (the schedule's line_values), which a kink inside them leaves at full
    # order; when every case is stepped so, only the tails' end values are point values
    line = getattr(schedule, "line_values", None)
    all_lines = line is not None and bool(np.all(schedule.by_moments))
    starts_reg = pieces.starts[regular][:, None]
    if all_lines:
        k_reg = np.empty((n_case, regular.size, offsets.size))
        if tail:
            k_reg[:, :, offsets.size - tail_end.size:] = schedule.stiffness(
                starts_reg + tail_end[None, :], intervals[regular][:, None])
    else:
        k_reg = schedule.stiffness(starts_reg + offsets[None, :], intervals[regular][:, None])
    if line is not None:
        n_c, n_r = k_reg.shape[:2]
        lo = pieces.starts[regular][:, None] + np.arange(m)[None, :] * h  # (n_reg, m)
        nodes = k_reg[:, :, :n_nodes * m].reshape(n_c, n_r, m, n_nodes)
        line(nodes, lo, lo + h, NODES)
        k_reg[:, :, :n_nodes * m] = nodes.reshape(n_c, n_r, n_nodes * m)
        if tail:
            lo = (pieces.starts[regular][:, None] + (pieces.step - tail)
                  + np.arange(parts)[None, :] * (tail / parts))  # (n_reg, parts)
            ends = k_reg[:, :, n_nodes * m:n_nodes * m + 2 * parts].reshape(n_c, n_r, parts, 2)
            line(ends, lo, lo + tail / parts, TAIL_POINTS)
            k_reg[:, :, n_nodes * m:n_nodes * m + 2 * parts] = ends.reshape(n_c, n_r, 2 * parts)
    work_reg = _work_list(k_reg)
    rc, ri = np.nonzero(work_reg)
    kr = k_reg[rc, ri]  # (n_work, 3 m (+ 3 per tail part: two inside, its end))
    del k_reg
    repeat = None
    if repeats and kr.shape[0] > 1:
        first_u, repeat = _unique_rows(kr, float(np.abs(kr).max()) * _REPEAT_QUANTUM)
        kr = kr[first_u]
    if ri.size:
        kbar, kdot = moments(kr[:, :n_nodes * m].reshape(-1, m, n_nodes), h)  # (n_work, m)
        prod = None
        for j in range(m):  # later maps multiply from the left
            step_map = _step_maps(a0, a1, tables, np.full(kbar.shape[0], h), kbar[:, j],
                                  kdot[:, j], h)
            prod = step_map if prod is None else step_map @ prod
        for q in range(parts if tail else 0):  # the tail, as `parts` equal maps
            k_in = kr[:, n_nodes * m + 2 * q:n_nodes * m + 2 * q + 2]
            k_end = kr[:, n_nodes * m + 2 * parts + q]
            tail_map = _tail_maps(tables, tail / parts, tail / parts, k_in, k_end)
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
        steps = kind == STEP
        # a step's value at its three Gauss nodes, a tail's at a quarter and three
        # quarters of it and at its end (one array for both kinds)
        shares = np.where(steps[:, None], NODES[None, :], _TAIL_SHARES[None, :])
        if all_lines:  # only the tails' end values are point values
            k_pc = np.empty((n_case, owner.size, shares.shape[1]))
            tails = np.flatnonzero(~steps)
            if tails.size:
                k_pc[:, tails, -1] = schedule.stiffness(
                    ps[tails] + _END_SHARE * pl[tails], intervals[owner][tails])
        else:
            k_pc = schedule.stiffness(ps[:, None] + shares * pl[:, None],
                                      intervals[owner][:, None])  # (C, n_pieces, 3)
        if line is not None:
            for sel, at in ((steps, NODES), (~steps, TAIL_POINTS)):
                if sel.any():
                    values = k_pc[:, sel, :at.size]
                    line(values, ps[sel], ps[sel] + pl[sel], at)
                    k_pc[:, sel, :at.size] = values
        # pieces are sorted by interval: `first` marks where each interval's run
        # begins, `group` numbers the intervals, `rank` is a piece's place in its run
        first = np.r_[True, owner[1:] != owner[:-1]]
        group = np.cumsum(first) - 1
        n_group = int(group[-1]) + 1
        rank = np.arange(owner.size) - np.flatnonzero(first)[group]
        # whole intervals compare in the work list: pad their pieces to one length
        padded = np.zeros((n_case, n_group, int(rank.max()) + 1, n_nodes))
        padded[:, group, rank] = k_pc
        work_grp = _work_list(padded)  # (C, n_group)
        pc, pi = np.nonzero(work_grp[:, group])
        e_pc = np.empty((pc.size, size, size))
        sel = steps[pi]
        if sel.any():
            values = k_pc[pc[sel], pi[sel]]
            length = pl[pi[sel]]
            same = None
            if repeats:
                # a piece that repeats one of another revolution (same length and
                # stiffness to round-off) shares its map; lengths compare relative to
                # themselves (steps of 2**-32 in log2), so a short piece only meets
                # its own length
                key = np.column_stack([np.log2(length) * 2.0**32, values / (
                    float(np.abs(values).max()) * _REPEAT_QUANTUM)])
                first_u, same = _unique_rows(key, 1.0)
                values, length = values[first_u], length[first_u]
            kbar, kdot = moments(values, length)
            e = _step_maps(a0, a1, tables, length, kbar, kdot, h)
            e_pc[sel] = e if same is None else e[same]
        sel = ~steps[pi]
        if sel.any():
            e_pc[sel] = _tail_maps(tables, tail / parts, pl[pi[sel]],
                                   k_pc[pc[sel], pi[sel], :2], k_pc[pc[sel], pi[sel], 2])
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


def _tail_maps(tables: Tables, tail: float, length: np.ndarray | float,
               k_in: np.ndarray, k_end: np.ndarray) -> np.ndarray:
    """Maps (n, N, N) of pieces of the tail's kind, ``length`` [s] long, from the
    stiffness ``k_in`` (n, 2) at a quarter and three quarters of each (their mean is
    the piece's mean stiffness) and ``k_end`` (n,) at its end; ``tail`` [s]: the
    tabulated length.

    The map's straight line keeps the piece's mean and passes through its end value:
    the slow modes take the mean over the piece, the stiff ones settle on the
    equilibrium of the stiffness at the sample. On a straight stretch that is the
    stiffness itself. A sampled curve bends at its samples; a bend inside the tail
    would otherwise move the line's end by a share of the bend (a finely sampled smooth
    curve kept 6e-6 of the pinion's acceleration maximum whatever the substep)."""
    length = np.broadcast_to(np.asarray(length, dtype=float), k_in.shape[:1])
    kbar = 0.5 * (k_in[:, 0] + k_in[:, 1])
    kdot = 2.0 * (k_end - kbar) / length  # [N/m per s]: the line's end is k_end
    return tables.get(tail, kbar, linear=True).maps(length, kbar, kdot)


def _step_maps(a0: np.ndarray, a1: np.ndarray, tables: Tables, length: np.ndarray,
               kbar: np.ndarray, kdot: np.ndarray, h: float) -> np.ndarray:
    """The maps (n, N, N) of steps ``length`` [s] (n,) long with the mean stiffness
    ``kbar`` [N/m] and trend ``kdot`` [N/m per s] over each.

    Steps of the substep ``h`` [s], the length of nearly every step, are the engine's
    step (:mod:`.linear_step`) from its table. The other lengths (the pieces before
    and after a jump, a steep ramp's parts, every length of an interval met once) take
    a CF4 step on the same mean and trend, two exponentials of the state matrix (the
    step's 3N x 3N block exponential takes about five times as long for a batch of such
    pieces, and a table of it pays only for a length met many times): from a table of
    that length when at least
    :data:`_TABLE_MIN` pieces share it (a sampled curve's steep ramps are cut into
    equal parts, one ramp per tooth entry at a constant speed), else directly. Either
    way the same CF4 step, to the tables' 1e-10, so a piece's map does not depend on
    how many others share its length.
    """
    substep = np.abs(length - h) <= 1e-12 * h
    if tables.direct:
        substep[:] = False  # an interval met once: no table of its substep either
    if substep.size and substep.all():  # the usual case: no copy through a mask
        return tables.get(h, kbar, linear=True).linear(kbar, kdot)
    out = np.empty((length.size, *a0.shape))
    if substep.any():
        table = tables.get(h, kbar[substep], linear=True)
        out[substep] = table.linear(kbar[substep], kdot[substep])
    rest = np.flatnonzero(~substep)
    if not rest.size:
        return out
    tau = 0.5 * length[rest]  # each CF4 exponential covers half the step
    ka, kb = cf4.kappas(*np.moveaxis(line_nodes(kbar[rest], kdot[rest], length[rest],
                                                cf4.NODES), -1, 0))
    _, group = np.unique(_length_key(tau), return_inverse=True)
    group = group.ravel()
    counts = np.bincount(group)
    for g in np.flatnonzero(counts >= _TABLE_MIN):
        sel = np.flatnonzero(group == g)
        table = tables.get(float(tau[sel[0]]), ka[sel], kb[sel])
        # ka is applied first (the right factor), as kappas orders them
        out[rest[sel]] = table(kb[sel]) @ table(ka[sel])
    direct = np.flatnonzero(counts[group] < _TABLE_MIN)
    if direct.size:
        t, a, b = tau[direct], ka[direct], kb[direct]
        out[rest[direct]] = _exp(a0, a1, t, b) @ _exp(a0, a1, t, a)
    return out


def _length_key(length: np.ndarray) -> np.ndarray:
    """Lengths equal to 1e-9 of themselves share a table of the first one's length: the
    cut times they are differences of round at ~1e-17 s early in a record and ~1e-16 s
    after a second (1e-10 of a piece of 1 us), and a map moves by at most the relative
    change of its length (``x exp(-x) <= 1/e`` on the decaying modes), far below the
    step's own error."""
    return np.round(np.log2(length) * 2.0**30)


def _exp(a0: np.ndarray, a1: np.ndarray, tau: np.ndarray, kappa: np.ndarray) -> np.ndarray:
    """``exp(tau (a0 + kappa a1))`` (n, N, N) for lengths ``tau`` [s] and stiffnesses
    ``kappa`` [N/m] (n,), directly."""
    return expm_balanced(tau[:, None, None] * (a0[None] + kappa[:, None, None] * a1[None]))
