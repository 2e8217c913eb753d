"""Loops on the engine: states at every time point of a system with linear inputs.

A loop (the gearbox alone, or inside an interconnection) is stepped on the augmented
state ``[zeta, w, slope]`` (:func:`~.system.augmented`): between time points the
inputs are linear, as python-control takes them. :func:`propagate` steps a record
chunk by chunk, or, when the schedule repeats with the sample grid (the nominal law at
constant speed), from the maps of one grid period. The mesh-angle laws
(:mod:`.laws`) drive it: the nominal law once, the pinion law pass after pass.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ...mesh import MeshStiffness
from .maps import MapSet
from .recursion import Blocks
from .schedule import Pinion
from .stepper import CHUNK, MAX_PERIOD_MAPS, Stepper
from .system import AffineSystem, Augmented

__all__ = ["CutStates", "propagate", "period_maps", "grid_period", "pinion_schedule",
           "window_states"]


@dataclass(frozen=True)
class CutStates:
    """States at the cuts inside sample intervals: ``owner`` (interval), ``time`` [s],
    ``state`` (n, n_z)."""

    owner: np.ndarray
    time: np.ndarray
    state: np.ndarray

    @classmethod
    def none(cls, n_z: int) -> CutStates:
        return cls(np.empty(0, dtype=int), np.empty(0), np.empty((0, n_z)))


def grid_period(t: np.ndarray, speed: float, revolutions: int) -> tuple[int, int] | None:
    """The nominal schedule at ``speed`` [Hz] of a curve over ``revolutions`` repeats
    after ``q`` sample intervals of ``t`` and ``p`` periods of the curve
    (``dt speed / revolutions = p / q`` exactly); ``(q, p)``, or None if it does not
    within the record."""
    n_int = t.size - 1
    step = (t[-1] - t[0]) / n_int
    cycles = step * speed / revolutions  # curve periods per sample interval
    per = Fraction(cycles).limit_denominator(MAX_PERIOD_MAPS)
    if abs(float(per) - cycles) * n_int > 1e-12:
        return None
    return (per.denominator, per.numerator) if per.denominator < n_int else None


def period_maps(stepper: Stepper, t0: float, schedule: object, period: int,
                 periods: int) -> np.ndarray:
    """Maps of the ``period`` sample intervals after which the schedule repeats.

    With ``dt f / R = p / q`` the ``q`` intervals span ``p`` periods of the curve.
    Intervals ``p`` times shorter repeat after one period already: ``q`` of them hold
    the whole schedule, and each sample map is the product of ``p`` of them, taken
    cyclically: ``p`` times fewer intervals to exponentiate for ``p - 1`` extra
    products per sample map, used when it costs less.
    """
    q, p = period, periods
    fine = stepper.divided(p) if p > 1 else stepper
    # at equal counts the short intervals win: an interval cut at a jump is stepped in
    # pieces of odd lengths, exponentiated one by one, and a short one has fewer
    if p == 1 or fine.cost() + p - 1 > stepper.cost():
        return stepper.maps(t0 + stepper.step * np.arange(q), schedule).base
    sub = fine.maps(t0 + fine.step * np.arange(q), schedule).base
    first = (p * np.arange(q)) % q  # the short interval each sample interval starts with
    out = sub[first]
    for r in range(1, p):
        out = sub[(first + r) % q] @ out
    return out


def propagate(stepper: Stepper, aug: Augmented, t: np.ndarray, w: np.ndarray,
              z0: np.ndarray, schedule: object, period: tuple[int, int] | None = None,
              *, keep_cuts: bool = False) -> tuple[np.ndarray, CutStates]:
    """States (n_t, n_z) at every time point ``t`` from ``z0`` under the inputs ``w``
    (n_in, n_t); ``period``: ``(q, p)`` of :func:`grid_period` when the schedule repeats
    with the sample grid. With ``keep_cuts`` also the states at the cuts inside the
    intervals (not for periodic maps): the pinion law places the next pass's jumps with
    them."""
    n_int = t.size - 1
    n_z = aug.n_z
    dt = stepper.step
    slope = np.diff(w[aug.ramp], axis=1) / dt
    w = w[aug.active]
    v = np.concatenate([w[:, :-1], slope], axis=0).T  # (n_int, n_a + n_r) per interval
    zeta0 = z0 - aug.shift @ w[:, 0]
    owners, times, states = [], [], []

    def forcing(maps: np.ndarray, which: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """``gamma_j``: what the inputs of interval ``j`` add to its end state."""
        return np.einsum("jab,jb->ja", maps[which, :n_z, n_z:], v[idx])

    z = np.empty((t.size, n_z))
    z[0] = zeta0
    if period is not None:
        q, p = period
        periodic = period_maps(stepper, float(t[0]), schedule, q, p)
        idx = np.arange(n_int)
        gamma = np.empty((n_int, n_z))
        for start in range(0, n_int, CHUNK):  # the forcing gathered chunk by chunk
            part = idx[start:start + CHUNK]
            gamma[part] = forcing(periodic, part % q, part)
        phi = MapSet(np.ascontiguousarray(periodic[:, :n_z, :n_z]), [], 1)
        z[:] = Blocks(phi, idx % q).fill(zeta0[None, :, None], gamma)[0, :, :, 0]
    else:
        for start in range(0, n_int, CHUNK):
            stop = min(n_int, start + CHUNK)
            idx = np.arange(start, stop)
            maps = stepper.maps(t[idx], schedule, keep_cuts=keep_cuts)
            local = np.arange(idx.size)
            phi = MapSet(np.ascontiguousarray(maps.base[:, :n_z, :n_z]), [], 1)
            z[start:stop + 1] = Blocks(phi).fill(
                z[start][None, :, None], forcing(maps.base, local, idx))[0, :, :, 0]
            if keep_cuts and maps.cut_maps is not None and maps.cut_maps[0].size:
                cut_owner, cut_time, cut_map = maps.cut_maps
                j = idx[cut_owner]
                aug_state = np.concatenate([z[j], v[j]], axis=1)
                owners.append(j)
                times.append(cut_time)
                # back to z at the cut: the inputs there by the linear interpolation
                frac = (cut_time - t[j]) / dt
                w_cut = w[:, j] + frac * (w[:, j + 1] - w[:, j])
                states.append(np.einsum("cab,cb->ca", cut_map[:, :n_z], aug_state)
                              + (aug.shift @ w_cut).T)
    z += (aug.shift @ w).T
    cuts = (CutStates(np.concatenate(owners), np.concatenate(times), np.concatenate(states))
            if owners else CutStates.none(n_z))
    return z, cuts


def pinion_schedule(system: AffineSystem, mesh: MeshStiffness, t: np.ndarray,
                    u_start: np.ndarray, u_end: np.ndarray, z: np.ndarray,
                    cuts: CutStates | None = None) -> Pinion:
    """The stiffness schedule along the pinion angle of the trajectory ``z`` (n_t, n_z)
    of ``system`` with the inputs ``u_start``, ``u_end`` (n_in, n_int) at the start and
    the end of each interval (a held input keeps its value over the interval).

    The acceleration of the pinion at both ends of every interval takes the stiffness
    on that side of it (it jumps with the stiffness). Intervals where the previous pass
    crossed exactly one jump are split there with that pass's state at the crossing.
    """
    theta, omega = z @ system.theta1, z @ system.theta1_dot
    # the side of a jump each sample lies on: the one the pinion is heading to
    heading = np.where(omega < 0.0, -1.0, 1.0)
    row0, row1 = system.theta1_dot @ system.a0, system.theta1_dot @ system.a1
    b_row = system.theta1_dot @ system.b
    k_start = mesh(theta[:-1] + 1e-12 * heading[:-1])
    k_end = mesh(theta[1:] - 1e-12 * heading[1:])
    alpha0 = z[:-1] @ row0 + k_start * (z[:-1] @ row1) + b_row @ u_start
    alpha1 = z[1:] @ row0 + k_end * (z[1:] @ row1) + b_row @ u_end
    crossing = None
    if cuts is not None and cuts.owner.size:
        owner, count = np.unique(cuts.owner, return_counts=True)
        one = np.isin(cuts.owner, owner[count == 1])
        j, tc, zc = cuts.owner[one], cuts.time[one], cuts.state[one]
        sc = (tc - t[j]) / (t[j + 1] - t[j])
        theta_c, omega_c = zc @ system.theta1, zc @ system.theta1_dot
        # the acceleration just before the jump: the stiffness on the side it leaves
        k_before = mesh(theta_c - 1e-9 * np.where(omega_c < 0.0, -1.0, 1.0))
        u_c = u_start[:, j] * (1 - sc) + u_end[:, j] * sc
        alpha_c = zc @ row0 + k_before * (zc @ row1) + b_row @ u_c
        ok = (sc > 1e-6) & (sc < 1 - 1e-6)
        crossing = (j[ok], sc[ok], theta_c[ok], omega_c[ok], alpha_c[ok])
    return Pinion(mesh, t, theta, omega, alpha0, alpha1, crossing)


def window_states(stepper: Stepper, aug: Augmented, t: np.ndarray, w: np.ndarray,
                  z0: np.ndarray, schedule: object) -> np.ndarray:
    """The step check's window: the states (n_t, n_z) at the time points ``t`` from
    ``z0``, stepped again with substeps half as long as ``stepper``'s under the same
    schedule and inputs ``w`` (n_in, n_t). Every simulator checks its records with it
    (:mod:`gearctrl.simulation.step_check`): the change against the record estimates
    the record's own step error."""
    return propagate(stepper.halved(), aug, t, w, z0, schedule)[0]
