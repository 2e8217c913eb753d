"""Stiffness schedules: the mesh stiffness along the time axis, and where it must be cut.

A schedule answers the two questions the engine asks while it builds maps:

- ``stiffness(t, interval)``: [N/m] the stiffness of each case at times ``t`` [s] (shape
  ``(n_cases, *t.shape)``), with ``interval`` the sample interval each time lies in
  (the pinion law reads its angle trajectory there);
- ``cuts(starts, step)``: the :class:`~.pieces.Cuts` inside the intervals
  ``[starts, starts + step]``: the instants where the stiffness jumps or bends.

Three schedules serve every simulator: :class:`Nominal` (the pinion at constant speed,
``k = mesh(2 pi f t)``, several curves at once for a batch), :class:`Pinion` (``k =
mesh(theta1(t))`` along an angle trajectory, the pinion-angle law) and :class:`Constant`
(one stiffness, the first pass of the pinion-angle iteration).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ...mesh import MeshStiffness, stiffness_of_many
from ...mesh.curve import moments_of_many
from .pieces import Cuts

__all__ = ["Nominal", "Pinion", "Constant", "repeated_breaks", "quartic"]

_TWO_PI = 2.0 * math.pi

_SHARP_KINK = 0.03
"""A kink of a curve stepped by moments stays a cut when its slope change over a
sample spacing exceeds this share of the mean stiffness (``MeshStiffness.step_angles``'
``rtol``), the ``max_change`` of its steep ramps' parts: such a kink ends a smoothed
jump, and a step across it, even with the curve's exact mean and trend, makes an
error of the jump's size (the resampled baseline curve then needed 0.6 us substeps).
Milder kinks (2e-3 for 4096 samples of five mesh harmonics) are soft cuts."""

_BEND = 1e-12
"""A curve whose slope changes anywhere inside its pieces by more than this share of
its mean per sample spacing (``MeshStiffness.step_angles``' ``rtol``; round-off on a
straight curve stays far below it) bends at its samples, and is stepped by moments."""


def repeated_breaks(breaks: np.ndarray, jump: np.ndarray, lo: float, hi: float,
                    span: float) -> tuple[np.ndarray, np.ndarray]:
    """``breaks`` (in ``[0, span)``) repeated over every period ``span`` that meets
    ``[lo, hi]`` (and one more on each side), sorted, with the flag ``jump`` of each."""
    periods = np.arange(math.floor(lo / span) - 1, math.ceil(hi / span) + 2)
    every = (breaks[None, :] + span * periods[:, None]).ravel()
    order = np.argsort(every, kind="stable")
    return every[order], np.tile(jump, periods.size)[order]


def _search_cuts(allb: np.ndarray, jump: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                 tol: float, scale: float) -> Cuts:
    """The breaks of the sorted ``allb`` strictly inside each ``(lo_i, hi_i)`` (beyond
    ``tol`` of either end), as cuts at ``allb / scale``."""
    first = np.searchsorted(allb, lo + tol, side="right")
    count = np.searchsorted(allb, hi - tol, side="left") - first
    count = np.maximum(count, 0)
    owner = np.repeat(np.arange(lo.size), count)
    slot = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    pick = first[owner] + slot
    return Cuts(owner, allb[pick] / scale, jump[pick])


class Nominal:
    """``k(t) = mesh(2 pi f t)`` for each of ``meshes`` at the pinion speed ``speed``
    [Hz]: cuts at fixed instants, periodic in time.

    The curves repeat after ``revolutions`` (the least common multiple of theirs: one
    revolution, or the hunting period of a gear-tooth fault); their jumps and steep
    ramps (``MeshStiffness.step_angles``) are cut at, for all curves of a batch at once.

    A curve from samples bends at every sample. Its mild kinks are soft cuts
    (:class:`~.pieces.Cuts`), cut at only within two stiff tails of a sample: a step
    takes its node values from the curve's exact mean and trend over the step
    (:meth:`line_values`), which is what the step's fourth order rests on, so a kink
    inside a step costs no order and the steps keep their tabulated length; only the
    tail's map before a sample, whose stiff modes follow a bend within nanoseconds,
    must not cross one. A curve of the energy method bends at its samples too, a
    little: it is stepped by moments as well, and its steps' error falls about twenty
    times at the same substep. Only a curve that never bends (constant, or straight
    between its jumps) keeps point values, which are then exact.
    """

    def __init__(self, meshes: Sequence[MeshStiffness], speed: float):
        self.meshes = list(meshes)
        self.speed = float(speed)
        self.revolutions = math.lcm(*(int(m.revolutions) for m in self.meshes))
        self.cycle = self.speed / self.revolutions  # [Hz] of the curves' common period
        parts, jumps = [], []
        # a curve that bends at its samples is stepped by moments: its mild kinks are
        # soft cuts (pieces.Cuts), kept only near the samples
        self.by_moments = np.array([m.step_angles(rtol=_BEND).size > m.breakpoints.size
                                    for m in self.meshes], dtype=bool)
        hard = []
        for m, moments in zip(self.meshes, self.by_moments, strict=True):
            reps = self.revolutions // int(m.revolutions)
            shift = m.period * np.arange(reps)[:, None]
            parts.append((m.step_angles()[None, :] + shift).ravel())
            jumps.append((m.breakpoints[None, :] + shift).ravel())
            kept = m.step_angles(rtol=_SHARP_KINK) if moments else m.step_angles()
            hard.append((kept[None, :] + shift).ravel())
        breaks = np.unique(np.concatenate(parts)) if parts else np.empty(0)
        self.breaks = breaks / (_TWO_PI * self.revolutions)  # [periods] in [0, 1)
        # each break's kind: 1 a jump, 0 a bend, 2 a soft kink
        jump = np.isin(breaks, np.concatenate(jumps)) if parts else np.empty(0, bool)
        soft = ~np.isin(breaks, np.concatenate(hard)) if parts else np.empty(0, bool)
        self.kind = np.where(jump, 1, np.where(soft, 2, 0))
        self.k_range = (min(float(np.min(m.stiffness)) for m in self.meshes),
                        max(float(np.max(m.stiffness)) for m in self.meshes))

    @property
    def n_cases(self) -> int:
        return len(self.meshes)

    def stiffness(self, t: np.ndarray, interval: np.ndarray | None = None) -> np.ndarray:
        # sorting the angles once lets the piecewise-linear look-up run on sorted queries
        theta = (_TWO_PI * self.speed) * np.asarray(t, dtype=float).ravel()
        order = np.argsort(theta, kind="stable")
        out = np.empty((len(self.meshes), theta.size))
        out[:, order] = stiffness_of_many(self.meshes, theta[order])
        return out.reshape(len(self.meshes), *np.shape(t))

    def line_values(self, k: np.ndarray, a: np.ndarray, b: np.ndarray,
                    shares: np.ndarray) -> None:
        """Set, in ``k`` (n_cases, *a.shape, len(shares)), the values at ``shares`` of
        the steps ``[a, b]`` [s] of the cases stepped by moments: those of the straight
        line with the curve's exact mean and first Legendre moment over the step
        (``MeshStiffness.interval_moments``), ``mean + 3 first u`` at ``u = 2 share -
        1``. A step (its Gauss nodes) and a tail's map (a quarter and three
        quarters) need no more of the stiffness than that line's mean and slope; on a
        straight stretch its values are the point values (to rounding)."""
        if not self.by_moments.any():
            return
        w = _TWO_PI * self.speed
        u = 2.0 * np.asarray(shares, dtype=float) - 1.0
        cases = np.flatnonzero(self.by_moments)
        mean, first = moments_of_many([self.meshes[c] for c in cases], w * a, w * b)
        k[cases] = mean[..., None] + 3.0 * first[..., None] * u

    def cuts(self, starts: np.ndarray, step: float) -> Cuts:
        if not self.breaks.size:
            return Cuts.none()
        r0 = np.asarray(starts, dtype=float) * self.cycle
        r1 = r0 + step * self.cycle
        allb, kind = repeated_breaks(self.breaks, self.kind, float(r0.min()),
                                     float(r1.max()), 1.0)
        # the search carries each cut's kind in its flag: split it into jump and soft
        found = _search_cuts(allb, kind, r0, r1, 1e-9 * step * self.cycle, self.cycle)
        return Cuts(found.owner, found.time, found.jump == 1, found.jump == 2)


class Constant:
    """One stiffness ``k`` [N/m] throughout: no cuts."""

    def __init__(self, k: float):
        self.value = float(k)
        self.k_range = (self.value, self.value)
        self.n_cases = 1

    def stiffness(self, t: np.ndarray, interval: np.ndarray | None = None) -> np.ndarray:
        return np.full((1, *np.shape(t)), self.value)

    def cuts(self, starts: np.ndarray, step: float) -> Cuts:
        return Cuts.none()


def quartic(u: np.ndarray, h: np.ndarray, p0: np.ndarray, v0: np.ndarray, p1: np.ndarray,
            v1: np.ndarray, a1: np.ndarray, deriv: bool) -> np.ndarray:
    """Quartic through ``p0, v0`` at ``u = 0`` and ``p1, v1, a1`` at ``u = 1`` (time ``h``).

    ``p(u) = p0 + h v0 u + c2 u^2 + c3 u^3 + c4 u^4``; returns ``p`` or ``dp/dt``.
    """
    big_a = p1 - p0 - h * v0
    big_b = h * (v1 - v0)
    big_c = h * h * a1
    c4 = 0.5 * (big_c - 4.0 * big_b + 6.0 * big_a)
    c3 = 5.0 * big_b - 8.0 * big_a - big_c
    c2 = big_a - c3 - c4
    if deriv:
        return (h * v0 + u * (2.0 * c2 + u * (3.0 * c3 + 4.0 * c4 * u))) / h
    return p0 + u * (h * v0 + u * (c2 + u * (c3 + c4 * u)))


class Pinion:
    """``k(t) = mesh(theta1(t))`` along a given pinion-angle trajectory, any one: at rest,
    turning slowly, turning back.

    ``t`` (n,) [s] the sample instants, ``theta``, ``omega``, ``alpha0``, ``alpha1``:
    the pinion angle [rad] and speed [rad/s] at the samples, and its acceleration
    [rad/s^2] at the start and the end of every interval (one-sided: the acceleration
    jumps with the stiffness). Between samples ``theta1`` is the quintic Hermite
    interpolant of angle, speed and acceleration. Where the previous pass crossed a
    tooth entry or exit inside an interval (``crossing``: interval, time and the
    pinion's angle, speed and acceleration just before the jump), the interval is split
    there: a quintic up to it, and after it a quartic that leaves out the acceleration
    just after the jump, which belongs to the nanosecond boundary layer of the stiff
    coupling, not to the smooth motion the interpolant follows.
    """

    def __init__(self, mesh: MeshStiffness, t: np.ndarray, theta: np.ndarray,
                 omega: np.ndarray, alpha0: np.ndarray, alpha1: np.ndarray,
                 crossing: tuple[np.ndarray, ...] | None = None):
        self.mesh = mesh
        self.meshes = [mesh]
        self.n_cases = 1
        self.k_range = (float(np.min(mesh.stiffness)), float(np.max(mesh.stiffness)))
        self.t, self.theta, self.omega = t, theta, omega
        self.alpha0, self.alpha1 = alpha0, alpha1
        breaks = mesh.step_angles()
        self.breaks, self.jump = breaks, np.isin(breaks, mesh.breakpoints)
        n = t.size - 1
        self.split = np.zeros(n, dtype=bool)
        self.sc = np.full(n, 0.5)
        self.theta_c = np.zeros(n)
        self.omega_c = np.zeros(n)
        self.alpha_c = np.zeros(n)
        if crossing is not None:
            j, sc, theta_c, omega_c, alpha_c = crossing
            self.split[j] = True
            self.sc[j], self.theta_c[j] = sc, theta_c
            self.omega_c[j], self.alpha_c[j] = omega_c, alpha_c
        self._crossings()

    # -- the interpolant -------------------------------------------------------------
    @staticmethod
    def _basis(s: np.ndarray, dt: np.ndarray) -> tuple[np.ndarray, ...]:
        s2, s3 = s * s, s * s * s
        s4, s5 = s3 * s, s3 * s2
        return ((1 - 10 * s3 + 15 * s4 - 6 * s5), (s - 6 * s3 + 8 * s4 - 3 * s5) * dt,
                0.5 * (s2 - 3 * s3 + 3 * s4 - s5) * dt**2, (10 * s3 - 15 * s4 + 6 * s5),
                (-4 * s3 + 7 * s4 - 3 * s5) * dt, 0.5 * (s3 - 2 * s4 + s5) * dt**2)

    @staticmethod
    def _dbasis(s: np.ndarray, dt: np.ndarray) -> tuple[np.ndarray, ...]:
        s2, s3, s4 = s * s, s * s * s, s**4
        return ((-30 * s2 + 60 * s3 - 30 * s4) / dt, (1 - 18 * s2 + 32 * s3 - 15 * s4),
                0.5 * (2 * s - 9 * s2 + 12 * s3 - 5 * s4) * dt, (30 * s2 - 60 * s3 + 30 * s4) / dt,
                (-12 * s2 + 28 * s3 - 15 * s4), 0.5 * (3 * s2 - 8 * s3 + 5 * s4) * dt)

    def _smooth(self, j: np.ndarray, s: np.ndarray, basis=None) -> np.ndarray:
        dt = self.t[j + 1] - self.t[j]
        b = (basis or self._basis)(s, dt)
        return (b[0] * self.theta[j] + b[1] * self.omega[j] + b[2] * self.alpha0[j]
                + b[3] * self.theta[j + 1] + b[4] * self.omega[j + 1] + b[5] * self.alpha1[j])

    def angle(self, j: np.ndarray, s: np.ndarray, deriv: bool = False) -> np.ndarray:
        """[rad] ``theta1`` (or its rate with ``deriv``) at the share ``s`` of interval ``j``."""
        out = self._smooth(j, s, self._dbasis if deriv else None)
        split = self.split[j]
        if not np.any(split):
            return out
        dt = self.t[j + 1] - self.t[j]
        sc = self.sc[j]
        before = s < sc
        # up to the crossing: quintic from the sample's (theta, omega, alpha) to the
        # crossing's (theta, omega, alpha before the jump)
        h1 = sc * dt
        u1 = np.where(before, s / sc, 0.0)
        b = (self._dbasis if deriv else self._basis)(u1, h1)
        left = (b[0] * self.theta[j] + b[1] * self.omega[j] + b[2] * self.alpha0[j]
                + b[3] * self.theta_c[j] + b[4] * self.omega_c[j] + b[5] * self.alpha_c[j])
        # after it: quartic from the crossing's (theta, omega) to the next sample's
        h2 = (1.0 - sc) * dt
        u2 = np.where(before, 0.0, (s - sc) / (1.0 - sc))
        right = quartic(u2, h2, self.theta_c[j], self.omega_c[j], self.theta[j + 1],
                        self.omega[j + 1], self.alpha1[j], deriv)
        return np.where(split, np.where(before, left, right), out)

    _PROBES = 16
    """Sub-intervals on which an interval whose pinion turns back is searched for
    crossings (a turn back and forth across a tooth entry within 1/16 of a sample
    interval is stepped as if it had stayed on one side)."""

    def _find_turns(self) -> None:
        """Intervals where the interpolated pinion turns back (``self.turns``), and the
        heading of every other one (``self.direction``: +1, -1, or +1 at rest)."""
        n = self.t.size - 1
        s = np.linspace(0.0, 1.0, 9)
        slope = self.angle(np.arange(n)[:, None], s[None, :], deriv=True)
        sign = np.sign(slope)
        positive, negative = (sign > 0).any(axis=1), (sign < 0).any(axis=1)
        self.turns = positive & negative
        self.direction = np.where(negative & ~positive, -1.0, 1.0)

    def _crossings(self) -> None:
        """The instants the interpolant crosses the breaks (tooth entries, exits, kinks),
        with the heading of the pinion there."""
        self.cut_times = np.empty(0)
        self.cut_owner = np.empty(0, dtype=int)
        self.cut_jump = np.empty(0, dtype=bool)
        self._find_turns()
        if not self.breaks.size:
            return
        # probe points per interval: its ends for a monotone interval, finer where it
        # turns back; each sub-interval between probes is then monotone
        probes = np.linspace(0.0, 1.0, self._PROBES + 1)
        owners, starts, ends = [np.flatnonzero(~self.turns)], [np.zeros((~self.turns).sum())], \
            [np.ones((~self.turns).sum())]
        back = np.flatnonzero(self.turns)
        if back.size:
            owners.append(np.repeat(back, self._PROBES))
            starts.append(np.tile(probes[:-1], back.size))
            ends.append(np.tile(probes[1:], back.size))
        idx0, s_lo, s_hi = (np.concatenate(a) for a in (owners, starts, ends))
        th_lo, th_hi = self.angle(idx0, s_lo), self.angle(idx0, s_hi)
        lo, hi = np.minimum(th_lo, th_hi), np.maximum(th_lo, th_hi)
        # over every period of the curve the angles meet: 2 pi, or the hunting period
        allb, jump = repeated_breaks(self.breaks, self.jump, float(lo.min()), float(hi.max()),
                                     self.mesh.period)
        first = np.searchsorted(allb, lo, side="right")
        # (a pinion at rest on a break, lo == hi, crosses nothing)
        count = np.maximum(np.searchsorted(allb, hi, side="left") - first, 0)
        seg = np.repeat(np.arange(idx0.size), count)
        if not seg.size:
            return
        slot = np.arange(seg.size) - np.searchsorted(seg, seg)
        target = allb[first[seg] + slot]
        idx, a, b = idx0[seg], s_lo[seg], s_hi[seg]
        f_a = th_lo[seg] - target
        # Newton on the monotone sub-interval from the linear guess, kept inside it
        s = a + (b - a) * f_a / (th_lo[seg] - th_hi[seg])
        for _ in range(40):
            f = self.angle(idx, s) - target
            ds = f / (self.angle(idx, s, deriv=True) * (self.t[idx + 1] - self.t[idx]))
            s_new = np.clip(s - np.where(np.isfinite(ds), ds, 0.0), a, b)
            if np.max(np.abs(s_new - s)) < 1e-14:
                s = s_new
                break
            s = s_new
        times = self.t[idx] + s * (self.t[idx + 1] - self.t[idx])
        order = np.lexsort((times, idx))  # a pinion turning back meets them in reverse
        self.cut_times, self.cut_owner = times[order], idx[order]
        self.cut_jump = jump[first[seg] + slot][order]

    def interval_of(self, t: np.ndarray) -> np.ndarray:
        """The sample interval of each time ``t`` [s] (inside it, not at its end)."""
        return np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.t.size - 2)

    def stiffness(self, t: np.ndarray, interval: np.ndarray) -> np.ndarray:
        interval = np.broadcast_to(interval, np.shape(t))
        s = (t - self.t[interval]) / (self.t[interval + 1] - self.t[interval])
        angle = self.angle(interval, s)
        # at a jump instant the angle is a rounding error short of the breakpoint: take
        # the side the pinion is heading to (right-hand limit in time); where it turns
        # back within the interval, the heading at that instant
        heading = self.direction[interval]
        turns = self.turns[interval]
        if turns.any():
            rate = self.angle(interval[turns], s[turns], deriv=True)
            heading = heading.copy()
            heading[turns] = np.where(rate < 0.0, -1.0, 1.0)
        return self.mesh(angle + 1e-12 * heading)[None]

    def cuts(self, starts: np.ndarray, step: float) -> Cuts:
        if not self.cut_owner.size:
            return Cuts.none()
        starts = np.asarray(starts, dtype=float)
        j = self.interval_of(starts + 0.5 * step)
        first = np.searchsorted(self.cut_owner, j, side="left")
        count = np.searchsorted(self.cut_owner, j, side="right") - first
        owner = np.repeat(np.arange(starts.size), count)
        slot = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
        pick = first[owner] + slot
        return Cuts(owner, self.cut_times[pick], self.cut_jump[pick])
