"""Loops with ports: digital (sampled-data) blocks and piecewise-linear blocks.

A loop may hold blocks whose outputs the continuous closure cannot absorb: discrete-time
linear blocks (a digital controller samples its inputs at its ticks and holds its
outputs between them) and memoryless piecewise-linear blocks (a saturation, a dead
zone). The continuous closure treats their outputs as inputs ``p`` and their inputs as
outputs ``s`` of one open affine system (:class:`Ports` says which is which); this
module steps that system with the ports closed.

- **Continuous loops with piecewise-linear blocks.** In each *mode* (the segment every
  channel's input lies in) a block is a static affine feedback ``p = S s + o``: the
  loop is an ordinary affine loop per mode (:func:`close_switching`). A record is
  computed by the block recursion on the assumption that the mode persists, checked
  against the modes its own states give, and continued from the first interval where
  they do not: the switching instant is found inside that interval (the state there is
  a step end, not an interpolation), the interval is cut there, as at a tooth entry, and
  the rest is stepped in the new mode (:func:`run_switching`).
- **Sampled-data loops.** A discrete block updates at its ticks (whole multiples of the
  sample spacing): ``x_d <- Ad x_d + Bd u``, ``h = Cd x_d + Dd u`` with ``u`` the
  sampled signals; ``h`` is held until its next tick. A piecewise-linear block in such a
  loop acts at the ticks too (input sampled, output held). Given the modes, one time
  point to the next is one affine map of the whole state ``S = [z, x_d, h]``: the tick
  update, then the engine's interval map of the continuous part with ``h`` an input
  held over the interval. With the nominal law these maps repeat with the sample grid
  and the ticks, and the block recursion takes them from one period
  (:class:`SampledLoop`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.optimize
import scipy.sparse
import scipy.sparse.csgraph

from .loop import period_maps
from .maps import MapSet
from .recursion import Blocks
from .stepper import CHUNK
from .system import AffineSystem

__all__ = ["DiscretePort", "SwitchPort", "Ports", "Modes", "close_switching", "check_no_loop",
           "run_switching", "SampledLoop"]


@dataclass(frozen=True)
class DiscretePort:
    """A discrete-time linear block: ``x_d[k+1] = ad x_d + bd u``, ``h = cd x_d + dd u``,
    updating every ``every`` sample intervals (at time points ``0, every, ...``);
    ``p``: its outputs among the ports' outputs, ``s``: its inputs among the ports'
    inputs, ``xd``: its states in ``x_d``."""

    name: str
    ad: np.ndarray
    bd: np.ndarray
    cd: np.ndarray
    dd: np.ndarray
    dt: float
    p: np.ndarray
    s: np.ndarray
    xd: np.ndarray
    every: int = 0


@dataclass(frozen=True)
class SwitchPort:
    """A piecewise-linear block: output ``i = channels[i](input i)``; ``p``, ``s`` as for
    :class:`DiscretePort`; ``every``: its tick in sample intervals when it acts at ticks
    (in a sampled-data loop), 0 in a continuous loop."""

    name: str
    channels: tuple
    p: np.ndarray
    s: np.ndarray
    every: int = 0


@dataclass(frozen=True)
class Ports:
    """The ports of an open system with ``n_w`` external inputs and ``n_y`` external
    outputs: its further inputs are the ports' outputs ``p``, its further outputs the
    ports' inputs ``s``."""

    n_w: int
    n_y: int
    discrete: tuple[DiscretePort, ...] = ()
    switching: tuple[SwitchPort, ...] = ()

    @property
    def n_p(self) -> int:
        return sum(p.p.size for p in (*self.discrete, *self.switching))

    @property
    def n_xd(self) -> int:
        return sum(p.xd.size for p in self.discrete)

    @property
    def sampled(self) -> bool:
        return bool(self.discrete)

    def with_ticks(self, spacing: float) -> Ports:
        """The ports with their ticks counted in sample intervals of ``spacing`` [s]; the
        piecewise-linear blocks of a sampled loop tick with the fastest discrete block.

        A sampling time that is not a whole multiple of ``spacing`` is refused, naming
        the block and the nearest spacings that would do.
        """
        discrete = []
        for p in self.discrete:
            ratio = p.dt / spacing
            every = int(round(ratio))
            if every < 1 or abs(ratio - every) > 1e-9 * max(ratio, 1.0):
                near = sorted({max(1, math.floor(ratio)), math.ceil(ratio)})
                options = ", ".join(f"{p.dt / n:.6g} s ({n} per tick)" for n in near)
                raise ValueError(
                    f"the discrete block {p.name!r} samples every dt={p.dt:.6g} s, which is "
                    f"not a whole multiple of the time-point spacing {spacing:.6g} s: its "
                    f"ticks must fall on time points. Nearest spacings: {options}")
            discrete.append(replace(p, every=every))
        fastest = min(p.every for p in discrete) if discrete else 0
        switching = tuple(replace(p, every=fastest) for p in self.switching)
        return replace(self, discrete=tuple(discrete), switching=switching)


def segments(port: SwitchPort, u: np.ndarray) -> np.ndarray:
    """The segment of each channel, (..., n_channels), at its inputs ``u`` (..., n_ch)."""
    return np.stack([c.segment(u[..., i]) for i, c in enumerate(port.channels)], axis=-1)


def _slopes(port: SwitchPort, seg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pairs = [c.affine(int(s)) for c, s in zip(port.channels, seg, strict=True)]
    return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


def check_no_loop(d: np.ndarray, names: list[str], what: str) -> None:
    """Refuse an algebraic loop through nonlinear blocks: ``d`` (n, n), an input of the
    set per output of the set within one instant; a cycle in its structure is a path
    from an output back to an input of the same set without a state between."""
    if not d.size:
        return
    graph = scipy.sparse.csr_matrix(d != 0.0)
    n_comp, label = scipy.sparse.csgraph.connected_components(graph, connection="strong")
    sizes = np.bincount(label, minlength=n_comp)
    cyclic = (sizes[label] > 1) | (np.diag(d) != 0.0)
    if cyclic.any():
        blocks = sorted({names[i] for i in np.flatnonzero(cyclic)})
        raise ValueError(
            f"the loop has an algebraic loop through {what} {', '.join(blocks)}: an output "
            "reaches an input of the same set without a state in between; put a state "
            "(a filter, a delay) in the path")


def close_switching(system: AffineSystem, ports: Ports, modes: tuple) -> AffineSystem:
    """The continuous part with its piecewise-linear blocks closed in the given modes.

    ``modes``: for every switching port, the segment of each channel. The result has
    the inputs ``[w, p, 1]`` (the last a constant input carrying the segments' offsets;
    the switching ports' own columns read zero) and the outputs ``[y, s]``.
    """
    n_w, n_y = ports.n_w, ports.n_y
    b = np.column_stack([system.b, np.zeros(system.n_z)])
    d = np.column_stack([system.d, np.zeros(system.d.shape[0])])
    if not ports.switching:
        return replace(system, b=b, d=d)
    rows = np.concatenate([p.s for p in ports.switching]) + n_y
    cols = np.concatenate([p.p for p in ports.switching]) + n_w
    pieces = [_slopes(p, np.asarray(m)) for p, m in zip(ports.switching, modes, strict=True)]
    slope = np.concatenate([q[0] for q in pieces])
    offset = np.concatenate([q[1] for q in pieces])
    # p = S s + o, s = C x + D u + D_pp p: p = M S (C x + D u) + M o, M = (I - S D_pp)^-1,
    # a finite sum once a cycle through the blocks is refused (whatever the segment: the
    # structure of D_pp, not a slope that happens to be zero, decides)
    names = [p.name for p in ports.switching for _ in p.p]
    check_no_loop(d[np.ix_(rows, cols)], names, "the piecewise-linear block")
    m = np.linalg.inv(np.eye(rows.size) - slope[:, None] * d[np.ix_(rows, cols)])
    gain = m * slope[None, :]
    other = d[rows].copy()
    other[:, cols] = 0.0
    p_x0, p_x1, p_u = gain @ system.c0[rows], gain @ system.c1[rows], gain @ other
    p_u[:, -1] += m @ offset
    bc, dc = b[:, cols], d[:, cols]
    b_new, d_new = b + bc @ p_u, d + dc @ p_u
    b_new[:, cols] = 0.0
    d_new[:, cols] = 0.0
    return replace(system, a0=system.a0 + bc @ p_x0, a1=system.a1 + bc @ p_x1, b=b_new,
                   c0=system.c0 + dc @ p_x0, c1=system.c1 + dc @ p_x1, d=d_new)


class Modes:
    """The closed systems, steppers and interval maps of the modes of a loop, built when
    a mode is first met and kept for the record, its passes and its reruns.

    A closed mode's inputs are ``[w, p, 1]`` (external, the ports' outputs, the constant
    one of the segments' offsets), and its maps are returned on that full layout,
    followed by the slopes of ``w``: rows ``z``, columns ``[z, w, p, 1, slope]``. Only
    the inputs that reach the state (a nonzero column of ``b``) and, of the external
    ones, those that ``present`` marks (not zero throughout) are stepped, and only the
    external ones that ``changing`` marks get a slope: the others cost every
    exponential its size for nothing. ``stepper_of(system, active, ramp)``: the stepper
    of a closed mode on its augmented state ``[z, u[active], slope[ramp]]``.
    """

    def __init__(self, system: AffineSystem, ports: Ports, stepper_of, t: np.ndarray,
                 schedule: object, period: tuple[int, int] | None,
                 changing: np.ndarray | None = None, present: np.ndarray | None = None):
        self.system, self.ports, self.stepper_of = system, ports, stepper_of
        self.t, self.schedule, self.period = t, schedule, period
        self.n_w, self.n_in = ports.n_w, system.b.shape[1] + 1
        self.changing = np.ones(self.n_w, bool) if changing is None else np.asarray(changing)
        self.present = np.ones(self.n_w, bool) if present is None else np.asarray(present)
        self._entries: dict = {}

    def closed(self, key: tuple) -> AffineSystem:
        entry = self._entries.get(key)
        if entry is None:
            entry = self._entries[key] = {"system": close_switching(self.system, self.ports, key),
                                          "maps": {}}
        return entry["system"]

    def _entry(self, key: tuple) -> dict:
        self.closed(key)
        entry = self._entries[key]
        if "stepper" not in entry and self.stepper_of is not None:
            b = entry["system"].b
            reach = np.any(b != 0.0, axis=0)
            reach[:self.n_w] &= self.present  # an input zero throughout adds nothing
            active = np.flatnonzero(reach)
            ramp = active[(active < self.n_w) & self.changing[np.minimum(active, self.n_w - 1)]]
            entry["active"], entry["ramp"] = active, ramp
            entry["stepper"] = self.stepper_of(entry["system"], active, ramp)
        return entry

    def _full(self, entry: dict, maps: np.ndarray) -> np.ndarray:
        """Maps (n, N, N) of a mode's stepper on the full layout (n, n_z, n_z + n_in + n_w)."""
        n_z = self.system.n_z
        active, ramp = entry["active"], entry["ramp"]
        out = np.zeros((maps.shape[0], n_z, n_z + self.n_in + self.n_w))
        out[:, :, :n_z] = maps[:, :n_z, :n_z]
        out[:, :, n_z + active] = maps[:, :n_z, n_z:n_z + active.size]
        out[:, :, n_z + self.n_in + ramp] = maps[:, :n_z, n_z + active.size:]
        return out

    def maps(self, key: tuple, idx: np.ndarray) -> np.ndarray:
        """Maps (len(idx), n_z, n_z + n_in + n_w) of the sample intervals ``idx``
        (consecutive) in mode ``key``: from one grid period when the schedule repeats,
        else per chunk."""
        entry = self._entry(key)
        stepper = entry["stepper"]
        if self.period is not None:
            q, p = self.period
            if "period" not in entry["maps"]:
                entry["maps"]["period"] = self._full(entry, period_maps(
                    stepper, float(self.t[0]), self.schedule, q, p))
            return entry["maps"]["period"][idx % q]
        cached = entry["maps"].get("chunk")
        if cached is not None and cached[0] <= idx[0] and idx[-1] < cached[0] + len(cached[1]):
            return cached[1][idx - cached[0]]
        maps = self._full(entry, stepper.maps(self.t[idx], self.schedule).base)
        entry["maps"]["chunk"] = (int(idx[0]), maps)
        return maps

    def partial(self, key: tuple, t0: float, length: float) -> np.ndarray:
        """The map of mode ``key`` from ``t0`` [s] over ``length`` [s] (a piece of an
        interval cut at a switching instant), without tables: its length is one of a
        kind. On the full layout, (n_z, n_z + n_in + n_w)."""
        entry = self._entry(key)
        stepper = entry["stepper"]
        base = stepper.resized(length, stepper.longest).maps(
            np.array([t0]), self.schedule, direct=True).base
        return self._full(entry, base)[0]


def _interval_of(schedule: object, times: np.ndarray, intervals: np.ndarray) -> np.ndarray:
    finder = getattr(schedule, "interval_of", None)
    return intervals if finder is not None else np.zeros_like(intervals)


class SwitchingLoop:
    """A continuous loop with piecewise-linear blocks over the time points ``t`` with
    inputs ``w`` (n_w, n_t): see :func:`run_switching`."""

    def __init__(self, modes: Modes, t: np.ndarray, w: np.ndarray):
        self.modes, self.t, self.w = modes, t, w
        ports = modes.ports
        self.n_p = ports.n_p
        self.w0, self.slope = w[:, :-1].T, (np.diff(w, axis=1) / np.diff(t)).T
        self.rows = [p.s + ports.n_y for p in ports.switching]
        self.start = tuple(tuple(0 for _ in p.channels) for p in ports.switching)

    # -- the switching inputs and the mode they give --------------------------------
    def _u(self, wt: np.ndarray) -> np.ndarray:
        """The closed system's inputs ``[w, p, 1]`` (the ports' columns read zero)."""
        n = wt.shape[:-1]
        return np.concatenate([wt, np.zeros((*n, self.n_p)), np.ones((*n, 1))], axis=-1)

    def inputs(self, key: tuple, z: np.ndarray, times: np.ndarray, intervals: np.ndarray,
               wt: np.ndarray) -> np.ndarray:
        """The switching blocks' inputs (..., n_s_rows) in mode ``key`` at states ``z``
        (..., n_z), times [s] in the sample ``intervals``, inputs ``wt`` (..., n_w)."""
        closed = self.modes.closed(key)
        sched = self.modes.schedule
        k = sched.stiffness(times, _interval_of(sched, times, intervals))[0]
        return (z @ closed.c0.T + np.asarray(k)[..., None] * (z @ closed.c1.T)
                + self._u(wt) @ closed.d.T)

    def key_of(self, s: np.ndarray) -> tuple:
        return tuple(tuple(int(v) for v in segments(p, s[r]))
                     for p, r in zip(self.modes.ports.switching, self.rows, strict=True))

    def key_at(self, z: np.ndarray, time: float, interval: int, wt: np.ndarray,
               key: tuple | None = None) -> tuple:
        """The mode at one instant: the segments the switching inputs lie in. An input
        may depend on another block's output (a chain, never a loop: check_no_loop),
        so the segments are settled block by block."""
        key = self.start if key is None else key
        for _ in range(len(self.rows) + 1):
            new = self.key_of(self.inputs(key, z, np.array(time), np.array(interval), wt))
            if new == key:
                break
            key = new
        return key

    # -- stepping inside one interval -------------------------------------------------
    def advance(self, key: tuple, z: np.ndarray, ts: float, te: float, j: int) -> np.ndarray:
        """The state at ``te`` from ``z`` at ``ts``, both in interval ``j``, in mode ``key``."""
        if te <= ts:
            return z
        m = self.modes.partial(key, ts, te - ts)
        n_z = z.size
        v = np.r_[self.w0[j] + self.slope[j] * (ts - self.t[j]), np.zeros(self.n_p), 1.0,
                  self.slope[j]]
        return m[:, :n_z] @ z + m[:, n_z:] @ v

    def _w(self, tau: float, j: int) -> np.ndarray:
        return self.w0[j] + self.slope[j] * (tau - self.t[j])

    def first_switch(self, key: tuple, z: np.ndarray, ts: float, te: float, j: int
                     ) -> tuple[float, np.ndarray, tuple] | None:
        """The first instant in ``(ts, te]`` where a switching input of mode ``key``
        leaves its segment, the state there and the mode after it; None if none does.
        Illinois regula falsi on the exact state (each trial a map from ``ts``), to
        1e-13 of the interval."""
        z_end = self.advance(key, z, ts, te, j)
        s0 = self.inputs(key, z, np.array(ts), np.array(j), self._w(ts, j))
        s1 = self.inputs(key, z_end, np.array(te), np.array(j), self._w(te, j))
        best = None
        for port, rows, seg, b in zip(self.modes.ports.switching, self.rows, key,
                                      range(len(key)), strict=True):
            for i, (c, sg) in enumerate(zip(port.channels, seg, strict=True)):
                x = c.x_points
                lo = -np.inf if sg == 0 else x[sg - 1]  # the segment [lo, hi)
                hi = np.inf if sg == x.size else x[sg]
                a_val, b_val = s0[rows[i]], s1[rows[i]]
                if b_val >= hi:
                    edge, step = hi, 1
                elif b_val < lo:
                    edge, step = lo, -1
                else:
                    continue
                tau, z_tau = self._root(key, z, ts, te, j, rows[i], edge, a_val - edge,
                                        b_val - edge, z_end)
                if best is None or tau < best[0]:
                    new = [list(s) for s in key]
                    new[b][i] = sg + step
                    best = (tau, z_tau, tuple(tuple(s) for s in new))
        return best

    def _root(self, key: tuple, z: np.ndarray, ts: float, te: float, j: int, row: int,
              edge: float, fa: float, fb: float, zb: np.ndarray) -> tuple[float, np.ndarray]:
        """The instant in ``(ts, te]`` where switching input ``row`` reaches ``edge``
        (Brent's method on the exact state, to 1e-13 of the sample interval), and the
        state there."""
        def f(tau: float) -> float:
            zt = self.advance(key, z, ts, tau, j)
            return float(self.inputs(key, zt, np.array(tau), np.array(j),
                                     self._w(tau, j))[row] - edge)

        if fa == 0.0:
            return ts, z
        if fb == 0.0:
            return te, zb
        tol = 1e-13 * (self.t[j + 1] - self.t[j])
        tau = scipy.optimize.brentq(f, ts, te, xtol=tol, rtol=4 * np.finfo(float).eps)
        # the switch is taken just past the root, on the side of the new segment
        tau = min(te, tau + tol)
        return tau, self.advance(key, z, ts, tau, j)


def run_switching(modes: Modes, t: np.ndarray, w: np.ndarray, z0: np.ndarray
                  ) -> tuple[np.ndarray, list[tuple], np.ndarray, np.ndarray]:
    """A continuous loop with piecewise-linear blocks: the states (n_t, n_z), the modes
    met, the mode at every time point (an index into them; at a switching time point the
    mode after it) and the switching instants [s].

    The record is computed by the block recursion in the current mode, over the rest of
    the chunk; the first time point whose own inputs lie in another mode ends that run:
    the interval before it is cut at its switching instants and stepped piece by piece,
    and the next run starts after it in the new mode.
    """
    loop = SwitchingLoop(modes, t, w)
    n_t, n_z = t.size, z0.size
    n_int = n_t - 1
    z = np.empty((n_t, n_z))
    z[0] = z0
    keys: list[tuple] = []
    mode_at = np.empty(n_t, dtype=int)
    switches: list[float] = []

    def index(key: tuple) -> int:
        if key not in keys:
            keys.append(key)
        return keys.index(key)

    key = loop.key_at(z0, float(t[0]), 0, w[:, 0])
    mode_at[0] = index(key)
    j = 0
    while j < n_int:
        end = min(n_int, j + CHUNK)
        idx = np.arange(j, end)
        maps = modes.maps(key, idx)
        v = np.column_stack([loop.w0[idx], np.zeros((idx.size, loop.n_p)),
                             np.ones(idx.size), loop.slope[idx]])
        gamma = np.einsum("jab,jb->ja", maps[:, :n_z, n_z:], v)
        run = Blocks(MapSet(np.ascontiguousarray(maps[:, :n_z, :n_z]), [], 1)).fill(
            z[j][None, :, None], gamma)[0, :, :, 0]  # z_j .. z_end
        points = np.arange(j + 1, end + 1)
        s = loop.inputs(key, run[1:], t[points], np.minimum(points, n_int - 1),
                        w[:, points].T)
        same = np.ones(points.size, dtype=bool)
        for p, r, kp in zip(modes.ports.switching, loop.rows, key, strict=True):
            same &= np.all(segments(p, s[:, r]) == np.asarray(kp), axis=-1)
        bad = np.flatnonzero(~same)
        stop = end if not bad.size else j + int(bad[0])  # last time point in this mode
        z[j + 1:stop + 1] = run[1:stop - j + 1]
        mode_at[j + 1:stop + 1] = index(key)
        if not bad.size:
            j = end
            continue
        # interval `stop` ends in another mode: cut it at its switching instants
        ts, zs = float(t[stop]), z[stop]
        te = float(t[stop + 1])
        for _ in range(64):
            hit = loop.first_switch(key, zs, ts, te, stop)
            if hit is None:
                zs, ts = loop.advance(key, zs, ts, te, stop), te
                break
            ts, zs, key = hit
            switches.append(ts)
            index(key)
        else:  # pragma: no cover - chattering faster than the sample interval
            raise RuntimeError(f"more than 64 switching instants between t={t[stop]:.9g} "
                               f"and {te:.9g} s: the loop chatters; use finer timepts")
        z[stop + 1] = zs
        key = loop.key_at(zs, te, min(stop + 1, n_int - 1), w[:, stop + 1], key)
        mode_at[stop + 1] = index(key)
        j = stop + 1
    return z, keys, mode_at, np.asarray(switches)


class SampledLoop:
    """A sampled-data loop over the time points ``t`` with inputs ``w`` (n_w, n_t): the
    continuous part ``modes`` (built without switching: the piecewise-linear blocks of
    a sampled loop act at the ticks) and the tick algebra of its ``ports``.

    The whole state is ``S = [z, x_d, h]``: the continuous states, the discrete states
    (before their update at a tick, as python-control counts them) and the held outputs
    of every port (after the tick at that time point). ``offset``: the index of ``t[0]``
    in the record (ticks fall on the record's time points ``0, every, 2 every, ...``).
    """

    def __init__(self, modes: Modes, ports: Ports, t: np.ndarray, w: np.ndarray,
                 offset: int = 0):
        self.modes, self.ports, self.t, self.w, self.offset = modes, ports, t, w, offset
        self.system = modes.closed(())  # the continuous part, inputs [w, p, 1]
        self.n_z, self.n_xd, self.n_p, self.n_w = (self.system.n_z, ports.n_xd, ports.n_p,
                                                   ports.n_w)
        self.n_s = self.n_z + self.n_xd + self.n_p
        self.blocks = (*ports.discrete, *ports.switching)
        self.names = [b.name for b in self.blocks]
        self.start = tuple(tuple(0 for _ in p.channels) for p in ports.switching)

    def due(self, j: int) -> tuple[bool, ...]:
        """Which ports update at time point ``j`` of the window."""
        g = j + self.offset
        return tuple(b.every > 0 and g % b.every == 0 for b in self.blocks)

    def _patterns(self, idx: np.ndarray) -> np.ndarray:
        """(len(idx), n_blocks) bool: which ports update at each time point ``idx``."""
        every = np.array([b.every for b in self.blocks])
        return (every[None, :] > 0) & ((idx[:, None] + self.offset) % np.maximum(every, 1) == 0)

    def _k(self, times: np.ndarray) -> np.ndarray:
        sched = self.modes.schedule
        finder = getattr(sched, "interval_of", None)
        intervals = finder(times) if finder is not None else np.zeros(times.size, dtype=int)
        return sched.stiffness(times, intervals)[0]

    def tick(self, pattern: tuple[bool, ...], mode: tuple, k: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The tick update ``S' = T S + W w + c`` of the ports due in ``pattern``, in the
        switching ``mode``, at the stiffness values ``k`` (m,): T (m, n_S, n_S), W
        (n_S, n_w), c (n_S,). Without a port due, the identity."""
        n_z, n_xd, n_p, n_w = self.n_z, self.n_xd, self.n_p, self.n_w
        m = k.size
        T = np.broadcast_to(np.eye(self.n_s), (m, self.n_s, self.n_s)).copy()
        W = np.zeros((self.n_s, n_w))
        c = np.zeros(self.n_s)
        up = [b for b, due in zip(self.blocks, pattern, strict=True) if due]
        if not up:
            return T, W, c
        sysm, n_y = self.system, self.ports.n_y
        p_u = np.concatenate([b.p for b in up])  # updated port outputs (in p)
        s_u = np.concatenate([b.s for b in up]) + n_y  # their inputs (rows of [y, s])
        keep = np.setdiff1d(np.arange(n_p), p_u)
        # h'_U = Kx x_d + Ks s_U + o, s_U = C(k) z + Dw w + D_UU h'_U + D_UN h_N
        ks = np.zeros((p_u.size, s_u.size))
        kx = np.zeros((p_u.size, n_xd))
        o = np.zeros(p_u.size)
        r = cpos = 0
        switch_modes = {id(p): m for p, m in zip(self.ports.switching, mode, strict=True)}
        for b in up:
            nr, nc = b.p.size, b.s.size
            if isinstance(b, DiscretePort):
                ks[r:r + nr, cpos:cpos + nc] = b.dd
                kx[r:r + nr, b.xd] = b.cd
            else:
                sl, of = _slopes(b, np.asarray(switch_modes[id(b)]))
                ks[r:r + nr, cpos:cpos + nc] = np.diag(sl)
                o[r:r + nr] = of
            r, cpos = r + nr, cpos + nc
        d_uu = sysm.d[np.ix_(s_u, p_u + n_w)]
        check_no_loop(ks @ d_uu, [self.names[i] for i, b in enumerate(self.blocks)
                                  if pattern[i] for _ in range(b.p.size)], "the blocks")
        inv = np.linalg.inv(np.eye(p_u.size) - ks @ d_uu)
        g = inv @ ks
        # h'_U per z (affine in k), per x_d, per h_N, per w, constant
        hz = g[None] @ (sysm.c0[s_u][None] + k[:, None, None] * sysm.c1[s_u][None])
        hx = inv @ kx
        hn = g @ sysm.d[np.ix_(s_u, keep + n_w)]
        hw = g @ sysm.d[s_u, :n_w]
        h1 = inv @ o + g @ sysm.d[s_u, -1]
        rows_h = n_z + n_xd + p_u
        T[:, rows_h, :] = 0.0
        T[:, rows_h, :n_z] = hz
        T[:, rows_h, n_z:n_z + n_xd] = hx
        T[:, rows_h[:, None], (n_z + n_xd + keep)[None, :]] = hn
        W[rows_h] = hw
        c[rows_h] = h1
        # s_U itself, for the discrete states' update: s_U = C z + Dw w + D_UU h' + D_UN h_N
        sz = sysm.c0[s_u][None] + k[:, None, None] * sysm.c1[s_u][None] + d_uu @ hz
        sx = d_uu @ hx
        sn = sysm.d[np.ix_(s_u, keep + n_w)] + d_uu @ hn
        sw = sysm.d[s_u, :n_w] + d_uu @ hw
        s1 = sysm.d[s_u, -1] + d_uu @ h1
        cpos = 0
        for b in up:
            nc = b.s.size
            if isinstance(b, DiscretePort):
                rows_x = n_z + b.xd
                sel = slice(cpos, cpos + nc)
                T[:, rows_x, :] = 0.0
                T[:, rows_x, :n_z] = b.bd @ sz[:, sel]
                T[:, rows_x[:, None], (n_z + np.arange(n_xd))[None, :]] = (
                    b.bd @ sx[sel])[None]
                T[:, rows_x[:, None], rows_x[None, :]] += b.ad[None]
                T[:, rows_x[:, None], (n_z + n_xd + keep)[None, :]] = (b.bd @ sn[sel])[None]
                W[rows_x] = b.bd @ sw[sel]
                c[rows_x] = b.bd @ s1[sel]
            cpos += nc
        return T, W, c

    def switch_inputs(self, S: np.ndarray, S_next_h: np.ndarray, j: int, mode: tuple
                      ) -> np.ndarray:
        """The switching blocks' sampled inputs at tick ``j`` (all their rows of ``s``)
        from the state ``S`` before the tick and the held values after it."""
        sysm, n_y = self.system, self.ports.n_y
        rows = np.concatenate([p.s for p in self.ports.switching]) + n_y
        k = self._k(self.t[j:j + 1])[0]
        z = S[:self.n_z]
        u = np.r_[self.w[:, j], S_next_h, 1.0]
        return (sysm.c0[rows] + k * sysm.c1[rows]) @ z + sysm.d[rows] @ u

    def mode_of(self, s: np.ndarray) -> tuple:
        out, at = [], 0
        for p in self.ports.switching:
            out.append(tuple(int(v) for v in segments(p, s[at:at + p.s.size])))
            at += p.s.size
        return tuple(out)

    def run(self, S0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States ``S`` (n_t, n_S) at every time point (before its tick) and the held
        outputs after the tick (n_t, n_p)."""
        t, w = self.t, self.w
        n_t = t.size
        n_int = n_t - 1
        S = np.empty((n_t, self.n_s))
        S[0] = S0
        mode = self.start
        if self.ports.switching:
            mode = self._settle(S0, 0, mode)
        j = 0
        slopes = (np.diff(w, axis=1) / np.diff(t)).T
        while j < n_int:
            end = min(n_int, j + CHUNK)
            idx = np.arange(j, end)
            T, F = self._step_maps(idx, mode, slopes)
            run = Blocks(MapSet(T, [], 1)).fill(S[j][None, :, None], F)[0, :, :, 0]
            stop = end
            if self.ports.switching:
                stop = self._first_inconsistent(run, j, end, mode)
            S[j + 1:stop + 1] = run[1:stop - j + 1]
            if stop == end:
                j = end
                continue
            # tick `stop` needs another mode: settle it there and go on from it
            mode = self._settle(S[stop], stop, mode)
            j = stop
        held = self._held_after_ticks(S, mode)
        return S, held

    def _step_maps(self, idx: np.ndarray, mode: tuple, slopes: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
        """The per-time-point maps ``T_j`` (n, n_S, n_S) and forcing ``F_j`` (n, n_S) of
        the time points ``idx``: the tick update, then the continuous step."""
        n_z, n_xd, n_p, n_w = self.n_z, self.n_xd, self.n_p, self.n_w
        maps = self.modes.maps((), idx)
        phi = maps[:, :n_z, :n_z]
        # the augmented state [z, w, p, 1, slope]
        g_w = np.concatenate([maps[:, :n_z, n_z:n_z + n_w],
                              maps[:, :n_z, n_z + n_w + n_p + 1:]], axis=2)  # [w, slope]
        g_p = maps[:, :n_z, n_z + n_w:n_z + n_w + n_p]
        g_1 = maps[:, :n_z, n_z + n_w + n_p]
        n = idx.size
        step = np.zeros((n, self.n_s, self.n_s))
        step[:, :n_z, :n_z] = phi
        step[:, :n_z, n_z + n_xd:] = g_p
        step[:, n_z:, n_z:] = np.eye(self.n_s - n_z)[None]
        force = np.einsum("jab,jb->ja", g_w, np.column_stack([self.w[:, idx].T, slopes[idx]]))
        force += g_1
        force = np.concatenate([force, np.zeros((n, self.n_s - n_z))], axis=1)
        k = self._k(self.t[idx])
        T = np.empty_like(step)
        F = np.empty_like(force)
        patterns = self._patterns(idx)
        kinds, which = np.unique(patterns, axis=0, return_inverse=True)
        for n_kind, pat in enumerate(kinds):
            sel = np.flatnonzero(which.ravel() == n_kind)
            if not pat.any():
                # no port due (most time points of a slower controller): the tick is the
                # identity, and the step alone is the map, exactly
                T[sel], F[sel] = step[sel], force[sel]
                continue
            tk, tw, tc = self.tick(tuple(bool(v) for v in pat), mode, k[sel])
            T[sel] = step[sel] @ tk
            F[sel] = np.einsum("jab,jb->ja", step[sel],
                               (self.w[:, idx[sel]].T @ tw.T) + tc[None]) + force[sel]
        return np.ascontiguousarray(T), F

    def _settle(self, S: np.ndarray, j: int, mode: tuple) -> tuple:
        """The switching mode at tick ``j`` consistent with its own sampled inputs."""
        pat = self.due(j)
        if not any(pat[len(self.ports.discrete):]):
            return mode
        for _ in range(len(self.ports.switching) + 1):
            tk, tw, tc = self.tick(pat, mode, self._k(self.t[j:j + 1]))
            after = tk[0] @ S + tw @ self.w[:, j] + tc
            new = self.mode_of(self.switch_inputs(S, after[self.n_z + self.n_xd:], j, mode))
            if new == mode:
                break
            mode = new
        return mode

    def _first_inconsistent(self, run: np.ndarray, j: int, end: int, mode: tuple) -> int:
        """The first tick in ``[j, end)`` whose sampled switching inputs leave ``mode``
        (their time point), or ``end``: all ticks of the run at once."""
        n_h0 = self.n_z + self.n_xd
        every = self.ports.switching[0].every
        ticks = np.arange(j, end)
        ticks = ticks[(ticks + self.offset) % every == 0]
        if not ticks.size:
            return end
        sysm, n_y = self.system, self.ports.n_y
        rows = np.concatenate([p.s for p in self.ports.switching]) + n_y
        k = self._k(self.t[ticks])
        z = run[ticks - j, :self.n_z]
        u = np.column_stack([self.w[:, ticks].T, run[ticks - j + 1, n_h0:],
                             np.ones(ticks.size)])
        s = z @ sysm.c0[rows].T + k[:, None] * (z @ sysm.c1[rows].T) + u @ sysm.d[rows].T
        same = np.ones(ticks.size, dtype=bool)
        at = 0
        for p, m in zip(self.ports.switching, mode, strict=True):
            same &= np.all(segments(p, s[:, at:at + p.s.size]) == np.asarray(m), axis=-1)
            at += p.s.size
        bad = np.flatnonzero(~same)
        return int(ticks[bad[0]]) if bad.size else end

    def _held_after_ticks(self, S: np.ndarray, mode: tuple) -> np.ndarray:
        """Held outputs after the tick at every time point: the next state's (a step
        keeps them), and at the last time point its own tick."""
        n_h0 = self.n_z + self.n_xd
        held = np.empty((S.shape[0], self.n_p))
        held[:-1] = S[1:, n_h0:]
        j = S.shape[0] - 1
        tk, tw, tc = self.tick(self.due(j), mode, self._k(self.t[j:j + 1]))
        held[-1] = (tk[0] @ S[-1] + tw @ self.w[:, j] + tc)[n_h0:]
        return held


