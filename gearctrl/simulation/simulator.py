"""Simulate the gearbox at constant speed: records, batches, monodromy, one revolution.

:func:`simulate` and :func:`simulate_batch` compute the vibration under a time-varying
mesh stiffness with the exact transition maps of the private engine
(:mod:`gearctrl.simulation._engine`), without a general ODE solver; :func:`monodromy`
returns the map over one period of the mesh curve (a revolution, or the hunting period
of a gear-tooth fault), and :func:`steady_revolution` one such period of the
periodic steady state through an ideal anti-aliasing filter, the measurement that
studies and datasets start from. The method is described in
:mod:`gearctrl.simulation.ltv` and ``docs/simulation.md``.
"""

from __future__ import annotations

import math
import warnings
import weakref
from collections.abc import Sequence
from fractions import Fraction

import control as ct
import numpy as np

from .._validate import (
    check_finite_array,
    check_integer,
    check_names,
    check_positive,
    check_size,
)
from .._warnings import GearctrlWarning
from ..gearbox import INPUT_NAMES, OUTPUT_NAMES, STATE_NAMES, Gearbox
from ..mesh import MeshStiffness
from ._engine.loop import propagate, window_states
from ._engine.periodic import GROWTH_TOL, periodic_state, spectral_radius
from ._engine.pieces import substep_count
from ._engine.recursion import Blocks
from ._engine.schedule import Nominal
from ._engine.step_rule import coarse_intervals, rule_substep
from ._engine.stepper import CHUNK, MAX_PERIOD_MAPS, Stepper
from ._engine.system import AffineSystem, augmented, check_gearbox_mesh, gearbox_block
from .step_check import (
    CHECK_MESH_PERIODS,
    acceleration_floor,
    check_max_substep,
    refined,
    report,
    step_error,
)

_TWO_PI = 2.0 * math.pi

__all__ = [
    "ParametricInstabilityWarning",
    "simulate",
    "simulate_batch",
    "monodromy",
    "steady_revolution",
    "steady_revolutions",
    "MIN_SAMPLES_PER_MESH_PERIOD",
]

MIN_SAMPLES_PER_MESH_PERIOD = 10
"""Fewest samples per mesh period :func:`simulate` accepts (``fs >= 10 f_mesh``)."""

_ACCELERATIONS = tuple(name for name in OUTPUT_NAMES if name.endswith("_ddot"))
"""The outputs the step check compares (the accuracy target is stated on them)."""


# =====================================================================================
# simulate
# =====================================================================================
def _check_outputs(outputs: object) -> list[str]:
    """The output names (default all), checked against :data:`gearctrl.OUTPUT_NAMES`."""
    if outputs is None:
        return list(OUTPUT_NAMES)
    return list(check_names("outputs", outputs, OUTPUT_NAMES, what="output"))


def _check_rate(system: AffineSystem, gearbox: Gearbox, meshes: Sequence[MeshStiffness],
                fs: float) -> None:
    """Raise unless fs resolves the oscillatory modes and the mesh period.

    A mode is oscillatory where its damped eigenvalues form a complex pair ``s``; its
    natural frequency is ``|s| / 2 pi`` (as in :func:`gearctrl.modal_analysis`), taken at
    the lowest and the highest mesh stiffness of the curves.
    """
    # The natural frequencies rise with the mesh stiffness (a rank-one stiffening), so
    # the extremes over all curves bound the highest one over the cycle.
    k_lo = min(float(np.min(m.stiffness)) for m in meshes)
    k_hi = max(float(np.max(m.stiffness)) for m in meshes)
    f_osc = 0.0
    for k in (k_lo, k_hi):
        poles = np.linalg.eigvals(system.a0 + k * system.a1)
        # Real poles (overdamped modes) carry no frequency to resolve; the relative tolerance
        # drops complex pairs that are real up to rounding.
        osc = poles[np.abs(poles.imag) > 1e-9 * np.abs(poles)]
        if osc.size:
            f_osc = max(f_osc, float(np.abs(osc).max()) / _TWO_PI)
    f_mesh = gearbox.mesh_frequency
    # Nyquist for the fastest mode, and at least ten samples per mesh period so that the
    # mesh harmonics that carry the diagnostics are resolved.
    need = max(2.0 * f_osc, MIN_SAMPLES_PER_MESH_PERIOD * f_mesh)
    if fs < need:
        raise ValueError(
            f"fs={fs:g} Hz is too low to resolve the response: it needs fs >= {need:.6g} Hz "
            f"(twice the highest oscillatory natural frequency, {f_osc:.6g} Hz, and "
            f"{MIN_SAMPLES_PER_MESH_PERIOD} samples per mesh period at {f_mesh:g} Hz)"
        )


def _n_samples(gearbox: Gearbox, duration: object, revolutions: object, fs: float) -> int:
    if (duration is None) == (revolutions is None):
        raise ValueError(
            "give exactly one of duration [s] and revolutions, got "
            f"duration={duration!r}, revolutions={revolutions!r}"
        )
    if duration is not None:
        seconds = check_positive("duration", duration)
    else:
        seconds = check_positive("revolutions", revolutions) / gearbox.input_speed
    samples = seconds * fs
    if not math.isfinite(samples) or samples > 2**62:
        check_size("the record", samples, change="shorten duration or revolutions, or lower fs")
    n = round(samples)
    if n < 1:
        raise ValueError(
            f"the record must hold at least one sample: {seconds:.6g} s at fs={fs:g} Hz"
        )
    return n


def _check_balanced(gearbox: Gearbox) -> None:
    if not gearbox.is_balanced:
        raise ValueError(
            "a constant-speed steady state needs balanced torques: motor torque "
            f"{gearbox.motor_torque:g} N m needs the load torque "
            f"{gearbox.balanced_load_torque:.6g} N m (M1 R_b2 / R_b1), got "
            f"{gearbox.resolved_load_torque:g} N m; use gearbox.replace(load_torque=None)"
        )


def _initial_vibration(system: AffineSystem, gearbox: Gearbox, x0: object) -> np.ndarray:
    x0 = check_finite_array("initial_state", x0)
    if x0.shape != (12,):
        raise ValueError(
            f"initial_state must have 12 entries (states {', '.join(STATE_NAMES)}), "
            f"got shape {x0.shape}"
        )
    # p = basis^T M q is the M-orthogonal projection onto the vibration coordinates; the
    # rigid rotation has no equilibrium to converge to and is dropped (the records
    # report the vibration about the mean rotation).
    basis = system.to_state[:6, :5]
    proj = basis.T @ gearbox.mass_matrix()
    return np.concatenate([proj @ x0[:6], proj @ x0[6:]])


_CHOSEN: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""The substeps the step check chose for a record after a rerun, kept with its first
curve: a later record of the same gearbox, curves, rate and kind starts from them
instead of the rule's (and is still checked: the choice only saves the rerun)."""


def _chosen_key(gearbox: object, meshes: Sequence[MeshStiffness], kwargs: dict) -> tuple:
    return (gearbox, tuple(id(m) for m in meshes), float(kwargs["fs"]),
            bool(kwargs["steady_state"]), kwargs["initial_state"] is None,
            kwargs.get("max_substep"))


def _refined(gearbox: object, meshes: Sequence[MeshStiffness], **kwargs: object) -> tuple:
    """:func:`_record` with its step check, rerun with shorter substeps while the check
    misses the tolerance, without numpy's overflow warnings of a diverging transient.

    A parametrically unstable transient overflows in the map products; the growth check
    at the end names the cause (and the multiplier) instead of a page of RuntimeWarnings.
    The last element is the step check's report: its estimate (None without the
    check), the longest substep used [s], and the first run's estimate and substep
    when the record was rerun (else None). A record like one the check had to rerun
    before starts from the substeps it chose then (and says so).
    """
    limits = []  # the limit of each run: the last one is what a like record reuses

    def checked(limit: float | None) -> tuple[tuple, float | None, float]:
        limits.append(limit)
        *out, (error, substep) = _record(gearbox, meshes, **{**kwargs, "max_substep": limit})
        return out, error, substep

    start = kwargs.get("max_substep")
    chosen = None
    try:
        key = _chosen_key(gearbox, meshes, kwargs)
        chosen = _CHOSEN.get(meshes[0], {}).get(key) if kwargs.get("step_check") else None
    except (TypeError, KeyError):  # unhashable or malformed arguments: _record refuses them
        key = None
    if chosen is not None:
        start = chosen
    with np.errstate(over="ignore", invalid="ignore"):
        out, check = refined(checked, start)
    error, substep, first = check
    if key is not None and first is not None and error is not None:
        # the limit the accepted run was given, not the longest substep it used: a like
        # record from it is then the same record, bit for bit
        _CHOSEN.setdefault(meshes[0], {})[key] = limits[-1]
    if chosen is not None and first is None:
        first = "chosen"
    return (*out, (error, substep, first))


def _record(
    gearbox: Gearbox,
    meshes: Sequence[MeshStiffness],
    *,
    duration: object,
    revolutions: object,
    fs: object,
    outputs: object,
    steady_state: object,
    initial_state: object,
    return_states: object,
    max_substep: object = None,
    step_check: object = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, list[str], tuple]:
    """One record and its step check: time (n,), outputs (C, n_out, n), states
    (C, 12, n) or None, and the check's estimate (``step_check.step_error``; None
    without the check) with the longest substep [s]."""
    if not isinstance(gearbox, Gearbox):
        raise TypeError(f"gearbox must be a Gearbox, got {type(gearbox).__name__}")
    for mesh in meshes:
        check_gearbox_mesh(gearbox, mesh)
    fs = check_positive("fs", fs)
    n = _n_samples(gearbox, duration, revolutions, fs)
    names = _check_outputs(outputs)
    # the record (outputs, states) counted before it is made
    check_size("the record", float(n) * len(meshes) * (len(names) + (12 if return_states
                                                                    is True else 0)),
               change="shorten duration or revolutions, lower fs, or simulate fewer outputs")
    if not isinstance(steady_state, bool | np.bool_):
        raise TypeError(f"steady_state must be True or False, got {steady_state!r}")
    if not isinstance(return_states, bool | np.bool_):
        raise TypeError(f"return_states must be True or False, got {return_states!r}")
    if not isinstance(step_check, bool | np.bool_):
        raise TypeError(f"step_check must be True or False, got {step_check!r}")
    if steady_state and initial_state is not None:
        raise ValueError(
            "initial_state applies to transients only; pass steady_state=False with it"
        )
    _check_balanced(gearbox)
    # the vibration rows of the gearbox: the speed is fixed, so the rigid rotation is
    # not stepped; the operating inputs enter as one constant forcing column
    system = gearbox_block(gearbox).vibration()
    _check_rate(system, gearbox, meshes, fs)
    u0 = _operating_inputs(gearbox)
    # the maps step the deviation from the static deflection at the first curve's mean
    # stiffness: the periodic state then carries only the vibration's round-off, not
    # the static twist's
    aug = augmented(system, [0], [], meshes[0].mean, columns=(system.b @ u0)[:, None])
    z_static = aug.shift[:, 0]
    speed = gearbox.input_speed
    schedule = Nominal(meshes, speed)
    # The grid runs over the common period of the curves: one pinion revolution, or the
    # hunting period of a gear-tooth fault (R revolutions). Sample phases are counted in
    # that period (u in [0, 1)) and become times u / cycle [s] within it.
    n_rev_period = schedule.revolutions
    cycle = schedule.cycle
    repeats = n_rev_period > 1
    n_case = len(meshes)
    z_init = (
        _initial_vibration(system, gearbox, initial_state)
        if initial_state is not None
        else np.zeros(system.n_z)  # at rest about the mean rotation
    ) - z_static
    z_init = np.r_[z_init, 1.0]  # the augmented forcing state
    substep = rule_substep(gearbox, meshes, speed)
    if max_substep is not None:
        substep = min(substep, check_max_substep(max_substep))
    # The stiff rates barely depend on k: the first curve's mean sets the tail of all.
    k_ref = float(np.mean(meshes[0].stiffness))
    root = Stepper.build(aug.a0, aug.a1, aug.n_z, 1.0 / fs, substep, k_ref,
                         schedule.k_range)

    def stepper(step: float, longest: float = substep) -> Stepper:
        """Intervals of ``step`` [periods] in substeps of at most ``longest`` [s]."""
        return root.resized(step / cycle, longest)

    def blocks(st: Stepper, phases: np.ndarray, sched: Nominal = schedule) -> Blocks:
        return Blocks(st.maps(phases / cycle, sched, repeats=repeats))

    rows = np.array([OUTPUT_NAMES.index(name) for name in names])

    def evaluate(z: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Outputs (C, n_out, m) and states (C, 12, m) from the deviations z (C, m, 11)
        at u (m,) [periods]."""
        k = schedule.stiffness(u / cycle)  # (C, m): it jumps at tooth entries
        zz = z[..., :-1] + z_static
        y = system.outputs(zz, k, u0, rows)
        x = (zz @ system.to_state.T).transpose(0, 2, 1) if return_states else None
        return y.transpose(0, 2, 1), x

    def accelerations(z: np.ndarray, u: np.ndarray, sched: Nominal = schedule) -> np.ndarray:
        """The six accelerations (C, 6, m) from the deviations z (C, m, 11) at u (m,)."""
        k = sched.stiffness(u / cycle)
        return system.accelerations(z[..., :-1] + z_static, k, u0).transpose(0, 2, 1)

    def window(z0s: np.ndarray, u0_: float, n_int: int, step: float, longest: float,
               c: int, halve: bool = True) -> np.ndarray:
        """The step check's window of case ``c``: accelerations (1, 6, n_int) at the
        starts of ``n_int`` intervals of ``step`` [periods] from the states ``z0s`` (1, 11)
        at ``u0_``, stepped with substeps of at most ``longest`` [s], halved with
        ``halve`` (:func:`~._engine.loop.window_states`)."""
        sched = Nominal([meshes[c]], speed)
        u = u0_ + np.arange(n_int + 1) * step  # unwrapped: the schedule is periodic
        st = stepper(step, longest)
        z0 = z0s[0, :-1] + z_static
        ones = np.ones((1, n_int + 1))  # the constant forcing
        z = (window_states(st, aug, u / cycle, ones, z0, sched) if halve
             else propagate(st, aug, u / cycle, ones, z0, sched)[0])[:-1]
        k = sched.stiffness(u[:-1] / cycle)
        return system.accelerations(z[None], k, u0).transpose(0, 2, 1)

    # intervals of the check's window: CHECK_MESH_PERIODS mesh periods
    mesh_periods = gearbox.pair.n_pinion * n_rev_period  # per period of the curves
    floor = acceleration_floor(gearbox)  # accelerations below it count as at rest
    error = None
    used = substep

    # Exact rational arithmetic: fs R / speed = P / Q in lowest terms means the sample
    # phases within a period (R revolutions) repeat after P samples, i.e. Q periods.
    # Floats would hide that period and make the samples drift against the mesh cycle.
    ratio = Fraction(fs) / Fraction(speed) * n_rev_period  # samples per period, exactly
    period, revs = ratio.numerator, ratio.denominator
    step = 1.0 / float(ratio)  # [periods] per sample
    y_all = np.empty((n_case, len(names), n))
    x_all = np.empty((n_case, 12, n)) if return_states else None

    def store(y: np.ndarray, x: np.ndarray | None) -> None:
        """Fill the record with a response that repeats every y.shape[-1] samples."""
        m = y.shape[-1]
        for lo in range(0, n, m):
            hi = min(n, lo + m)
            y_all[..., lo:hi] = y[..., : hi - lo]
            if x_all is not None:
                x_all[..., lo:hi] = x[..., : hi - lo]

    if steady_state and period <= min(MAX_PERIOD_MAPS, n + math.ceil(float(ratio))):
        # the steady state repeats every period: maps between the `period` sorted
        # sample phases of one period, then each sample picks its phase
        st = stepper(1.0 / period)
        blk = blocks(st, np.arange(period) / period)
        zs = blk.fill(periodic_state(blk.total())[..., None])[:, :-1, :, 0]  # (C, P, 11)
        del blk
        if step_check:
            # the window: from half a mesh period before the largest acceleration (the
            # cracked tooth's entry), against the period's acceleration maxima; of a
            # batch, the case with the largest accelerations (the deepest crack)
            phases = np.arange(period) / period
            acc = accelerations(zs, phases)  # (C, 6, P)
            peaks = np.maximum(np.abs(acc).max(axis=-1), floor)  # (C, 6)
            c = int(np.argmax((peaks / peaks.max(axis=0)).sum(axis=1)))
            peak = int(np.argmax((np.abs(acc[c]) / peaks[c][:, None]).max(axis=0)))
            n_int = math.ceil(CHECK_MESH_PERIODS * period / mesh_periods)
            i0 = (peak - math.ceil(0.5 * period / mesh_periods)) % period
            in_window = (i0 + np.arange(n_int)) % period
            used = st.substep
            fine = window(zs[c:c + 1, i0], i0 / period, n_int, 1.0 / period, used, c)
            error = step_error(acc[c:c + 1][..., in_window], fine, peaks[c:c + 1])
        n_eval = min(n, period)
        # Sample k sits at phase (k Q mod P) / P of a period; the steady state repeats
        # every period, so every sample reads the state at its phase.
        pick = np.arange(n_eval, dtype=np.int64) * revs % period
        y, x = evaluate(zs[:, pick], pick / period)
        del zs
        store(y, x)
    elif not steady_state and period <= min(MAX_PERIOD_MAPS, n):
        # the sample grid repeats every `period` samples (`revs` curve periods): one
        # grid period of maps serves the whole record
        phase = (np.arange(period, dtype=np.int64) * revs % period) / period  # [periods]
        blk = blocks(stepper(step), phase)
        monodromy = blk.total()
        # the grid period spans `revs` curve periods: the multiplier per revolution
        growth = spectral_radius(monodromy) ** (1.0 / (revs * n_rev_period))
        n_rep = -(-n // period)
        z0s = np.empty((n_case, system.n_z + 1, n_rep))
        z0s[:, :, 0] = z_init
        # the state at the start of each grid period by the monodromy map; fill() then
        # computes all states inside the periods in one blockwise pass
        for j in range(1, n_rep):
            z0s[:, :, j] = (monodromy @ z0s[:, :, j - 1, None])[..., 0]
        del monodromy
        # fill a few periods at a time (bounded memory: about CHUNK samples at once)
        per_fill = max(1, CHUNK // period)
        for j0 in range(0, n_rep, per_fill):
            j1 = min(n_rep, j0 + per_fill)
            zs = blk.fill(z0s[:, :, j0:j1])[:, :-1]
            lo, hi = j0 * period, min(n, j1 * period)
            # (C, period, 11, reps) -> (C, reps * period, 11): samples in time order
            z = zs.transpose(0, 3, 1, 2).reshape(n_case, -1, system.n_z + 1)[:, : hi - lo]
            y, x = evaluate(z, np.tile(phase, j1 - j0)[: hi - lo])
            y_all[..., lo:hi] = y
            if return_states:
                x_all[..., lo:hi] = x
        del blk
    else:
        # the grid does not repeat within the record (or too slowly): chunks in sequence;
        # about one interval per sample over the period, a whole number per revolution:
        # over the hunting period the intervals of every revolution then repeat those of
        # the others, and all but the faulted gear tooth's share their maps
        per_rev = math.ceil(float(ratio) / n_rev_period)
        if repeats:
            # the period's map is all that is needed here, and it is as accurate from
            # long intervals of several steps: fewer maps
            per_rev = min(per_rev, coarse_intervals(gearbox, meshes))
        n_rev = n_rev_period * per_rev
        total = blocks(stepper(1.0 / n_rev), np.arange(n_rev) / n_rev).total()
        if steady_state:
            # the periodic start is the fixed point of the period's map
            z_start = periodic_state(total)
            z_first = z_start.copy()  # the check's window starts there (below)
        else:
            z_start = np.broadcast_to(z_init, (n_case, system.n_z + 1)).copy()
            growth = spectral_radius(total) ** (1.0 / n_rev_period)
        st = stepper(step)
        for lo in range(0, n, CHUNK):
            hi = min(n, lo + CHUNK)
            # each chunk starts at its exact rational phase: no rounding accumulates
            u0_ = float((Fraction(lo) / ratio) % 1)  # [periods] exact phase of sample lo
            u = np.mod(u0_ + np.arange(hi - lo) * step, 1.0)
            blk = blocks(st, u)
            zs = blk.fill(z_start[..., None])
            y, x = evaluate(zs[:, :-1, :, 0], u)
            y_all[..., lo:hi] = y
            if return_states:
                x_all[..., lo:hi] = x
            z_start = zs[:, -1, :, 0]  # the state at the start of the next chunk
    if step_check and error is None:
        # a transient, or a steady state too long a period to keep: the window is the
        # record's start, against its own acceleration maxima; of a batch, the case
        # whose curve varies most (the deepest crack)
        c = int(np.argmax([np.ptp(m.stiffness) for m in meshes]))
        start = (z_first if steady_state else np.broadcast_to(z_init, (n_case, system.n_z + 1)))
        start = start[c:c + 1]
        n_int = math.ceil(CHECK_MESH_PERIODS * float(ratio) / mesh_periods)
        coarse = window(start, 0.0, n_int, step, substep, c, halve=False)
        used = step / cycle / substep_count(step / cycle, substep)
        scale = np.maximum(np.abs(coarse).max(axis=-1), floor)
        error = step_error(coarse, window(start, 0.0, n_int, step, substep, c), scale)
    # A steady state needs no growth check: periodic_state() refuses unstable speeds itself.
    if not steady_state:
        _check_growth(growth, finite=bool(np.all(np.isfinite(y_all))), speed=speed)
    if not np.all(np.isfinite(y_all)):
        raise ValueError("the simulated response is not finite")
    return np.arange(n) / fs, y_all, x_all, names, (error, used if step_check else substep)


class ParametricInstabilityWarning(GearctrlWarning):
    """A transient grows without bound: the speed lies in a parametric instability.

    Issued by :func:`gearctrl.simulate` with ``steady_state=False`` while the growing response
    is still finite (once it overflows, a ValueError names the same cause); the message
    gives the largest Floquet multiplier per revolution.

    Examples
    --------
    >>> import warnings
    >>> import gearctrl as gc
    >>> from gearctrl.simulation import ParametricInstabilityWarning
    >>> box = gc.baseline().replace(  # damping ratios of 0.1-0.6 %, in the main tongue
    ...     bearing_damping_pinion=100.0, bearing_damping_gear=100.0,
    ...     coupling_damping_input=0.05, coupling_damping_output=0.05,
    ...     mesh_damping_factor=5e-8, input_speed=600.0)
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     res = gc.simulate(box, gc.mesh_stiffness(box.pair), revolutions=5, fs=2e5,
    ...                       outputs="delta", steady_state=False)
    >>> caught[0].category is ParametricInstabilityWarning
    True
    >>> "largest Floquet multiplier has modulus 36.46" in str(caught[0].message)
    True
    """


def _check_growth(growth: np.ndarray, *, finite: bool, speed: float) -> None:
    """Raise (overflowed) or warn (still finite) when a transient grows without bound."""
    rho = float(np.max(growth))
    if rho <= 1.0 + GROWTH_TOL:
        return
    what = (
        f"parametric instability at this speed ({speed:g} Hz): the largest Floquet "
        f"multiplier has modulus {rho:.6g} > 1, so the free vibration grows by that "
        "factor every revolution"
    )
    if not finite:
        raise ValueError(f"the simulated transient overflows: {what}")
    warnings.warn(
        f"the transient grows without bound: {what}; the record shows the onset only",
        ParametricInstabilityWarning,
        # Points at the user's call of simulate / simulate_batch through the private layers.
        stacklevel=5,
    )


def simulate(
    gearbox: Gearbox,
    mesh: MeshStiffness,
    *,
    duration: float | None = None,
    revolutions: float | None = None,
    fs: float = 50e3,
    outputs: str | Sequence[str] | None = None,
    steady_state: bool = True,
    initial_state: object = None,
    return_states: bool = True,
    squeeze: bool | None = None,
    max_substep: float | None = None,
    step_check: bool = True,
) -> ct.TimeResponseData:
    """Vibration of the gearbox at constant input speed under a time-varying mesh stiffness.

    The inputs are held at the operating point: motor torque ``gearbox.motor_torque``,
    the balancing load torque, no external forces. The mesh stiffness is
    ``mesh(2 pi input_speed t)``. The free rotation of the drive train is removed:
    displacement, velocity and acceleration outputs of ``theta1 .. theta_b`` are the
    vibration about the rigid rotation at constant speed (``y1``, ``y2`` and ``delta``
    have no rigid part). The method is exact to the accuracy of a fourth-order
    commutator-free Magnus scheme on substeps of at most 7.5 us (on the baseline at up
    to 30 Hz, shorter beyond: ``max_substep``); see the module docstring
    and ``docs/simulation.md``.

    Parameters
    ----------
    gearbox : Gearbox
        With balanced torques (``gearbox.is_balanced``).
    mesh : MeshStiffness
        Mesh stiffness curve of this gear pair: over one revolution, or over the
        hunting period of a gear-tooth fault (``mesh.revolutions`` pinion revolutions;
        the steady state is then periodic over that period).
    duration : float, optional
        [s] Record length; ``round(duration * fs)`` samples at ``t = k / fs``.
    revolutions : float, optional
        Record length in pinion revolutions (instead of ``duration``).
    fs : float, default 50e3
        [Hz] Sampling rate. Must be at least twice the highest oscillatory natural
        frequency and ``MIN_SAMPLES_PER_MESH_PERIOD`` (10) samples per mesh period.
    outputs : str or sequence of str, optional
        Output names from :data:`gearctrl.OUTPUT_NAMES` (default all 19).
    steady_state : bool, default True
        Start on the periodic steady state (from the monodromy matrix). With False the
        record starts from ``initial_state`` and shows the transient.
    initial_state : array_like, shape (12,), optional
        ``[q, q']`` in the order of :data:`gearctrl.STATE_NAMES` at ``t = 0``, only with
        ``steady_state=False``; its rigid-body rotation is removed (the speed is fixed by
        ``gearbox.input_speed``). Default: no elastic deflection or velocity.
    return_states : bool, default True
        Also return the 12 vibration states.
    squeeze : bool, optional
        python-control's rule: None (default) drops the output axis of ``outputs`` when
        exactly one output is simulated, so ``outputs="y1"`` gives shape (n,), as
        python-control's single-output responses do; True removes every axis of
        length 1 (of outputs and states), False none (``outputs`` is (n_outputs, n)).
    max_substep : float, optional
        [s] A tighter bound on the substep than the default rule (7.5 us on the
        baseline, shorter at speeds above 30 Hz and for a mesh mode above 6.6 kHz; see
        docs/simulation.md). Only ever shortens the substeps.
    step_check : bool, default True
        Check the step length: a window of 1.5 mesh periods (from half a mesh period
        before the largest acceleration of a steady state, else from the record's
        start) is simulated again with substeps half as long. If the six
        accelerations change by more than ``STEP_TOLERANCE`` (1e-6) of their maximum,
        the record is simulated again with shorter substeps, at most twice, and a
        ``StepAccuracyWarning`` says if the target is still missed
        (:mod:`gearctrl.simulation.step_check`). It makes a steady-state record 1.2
        to 1.3 times as long to compute (``benchmarks/bench_simulate.py``); False
        skips it (and any rerun).

    Returns
    -------
    control.TimeResponseData
        ``time`` [s], ``outputs`` (n_outputs, n) with ``output_labels`` ((n,) for one
        output, see ``squeeze``), ``states``
        (12, n) labelled :data:`gearctrl.STATE_NAMES` (vibration states, if
        ``return_states``, else (0, n)), ``inputs`` (4, n) the constant inputs
        ``M1, M2, F1, F2``.
        SI units: m, rad, m/s, rad/s, m/s^2, rad/s^2. ``step_error`` is the step
        check's estimate (a share of the acceleration maximum; None with
        ``step_check=False``), and ``message`` says what the check found and did.

    Raises
    ------
    ValueError
        If the torques are unbalanced (the message gives the balancing load torque), fs
        is too low (the message gives the fs needed), neither or both of ``duration`` and
        ``revolutions`` are given or they are not positive, the initial state is not
        finite or has the wrong size, or the mesh is for another pinion.

    See Also
    --------
    simulate_batch : the same for several meshes at once (a crack sweep).
    GearboxLTV : the same system for ``ct.input_output_response`` and interconnections.

    Examples
    --------
    One revolution of the baseline gearbox with a cracked pinion tooth, at 50 kHz:

    >>> import numpy as np, gearctrl as gc
    >>> from gearctrl.simulation import simulate
    >>> from gearctrl.mesh import Crack, mesh_stiffness
    >>> box = gc.baseline()
    >>> mesh = mesh_stiffness(box.pair, crack=Crack.from_fraction(box.pair, 0.5))
    >>> res = simulate(box, mesh, revolutions=1, outputs=["y1", "y1_ddot", "delta"])
    >>> res.outputs.shape, res.output_labels
    ((3, 1667), ['y1', 'y1_ddot', 'delta'])
    >>> delta = res.outputs[2]  # [m] mesh deflection
    >>> force = mesh.at_time(res.time, box.input_speed) * delta  # [N] elastic mesh force
    >>> round(float(force.mean())), round(box.static_mesh_force)  # carries M1 / R_b1
    (420, 420)
    >>> print(res.message)  # doctest: +NORMALIZE_WHITESPACE
    step check: half the substeps change the accelerations by 1.4e-07 of their maximum
    (target 1e-06)

    A transient from rest (the torques applied to the undeflected gearbox: every mode
    starts at once) is harder on the steps than the steady state (a record that misses
    the target is rerun with shorter substeps, and the message says so):

    >>> res = simulate(box, mesh, duration=0.004, outputs="y1_ddot", steady_state=False)
    >>> print(res.message)  # doctest: +NORMALIZE_WHITESPACE
    step check: half the substeps change the accelerations by 3.7e-07 of their maximum
    (target 1e-06)
    """
    _, y, x, names, check = _refined(
        gearbox,
        [mesh],
        duration=duration,
        revolutions=revolutions,
        fs=fs,
        outputs=outputs,
        steady_state=steady_state,
        initial_state=initial_state,
        return_states=return_states,
        max_substep=max_substep,
        step_check=step_check,
    )
    message = report(*check)
    n = y.shape[-1]
    time = np.arange(n) / float(fs)
    inputs = np.repeat(_operating_inputs(gearbox)[:, None], n, axis=1)
    res = ct.TimeResponseData(
        time,
        y[0],
        np.empty((0, n)) if x is None else x[0],
        inputs,
        output_labels=names,
        state_labels=list(STATE_NAMES) if x is not None else None,
        input_labels=list(INPUT_NAMES),
        title="gearctrl.simulate",
        sysname="gearbox",
        squeeze=_squeeze(squeeze, names),
        message=message,
    )
    res.step_error = check[0]
    return res


def _as_meshes(meshes: object) -> list[MeshStiffness]:
    """``meshes`` as a non-empty list of curves (one curve alone is taken as a list)."""
    if isinstance(meshes, MeshStiffness):
        return [meshes]
    if isinstance(meshes, str | bytes) or not hasattr(meshes, "__iter__"):
        raise TypeError(f"meshes must be a sequence of MeshStiffness, got "
                        f"{type(meshes).__name__}")
    meshes = list(meshes)
    if not meshes:
        raise ValueError("meshes must hold at least one MeshStiffness")
    for i, mesh in enumerate(meshes):
        if not isinstance(mesh, MeshStiffness):
            raise TypeError(f"meshes[{i}] must be a MeshStiffness, got {type(mesh).__name__}")
    return meshes


def _squeeze(squeeze: object, names: Sequence[str]) -> bool | None:
    """python-control's ``squeeze`` for a response with fixed, not user-given, inputs.

    python-control squeezes by default when the response is SISO; the inputs of
    :func:`simulate` are the operating point, not a choice of the caller, so one output
    is what makes a response "single". ``True`` on the TimeResponseData then removes the
    output axis (the states and inputs keep theirs: they have 12 and 4 rows).
    """
    if squeeze is not None and not isinstance(squeeze, bool):
        raise ValueError(f"squeeze must be None, True or False, got {squeeze!r}")
    if squeeze is None:
        return True if len(names) == 1 else None
    return squeeze


def _operating_inputs(gearbox: Gearbox) -> np.ndarray:
    return np.array([gearbox.motor_torque, gearbox.resolved_load_torque, 0.0, 0.0])


def _trace_label(i: int, mesh: MeshStiffness) -> str:
    crack = mesh.crack
    if crack is None:
        return f"mesh {i}"
    return f"mesh {i}: crack {crack.depth * 1e3:.4g} mm"


def simulate_batch(
    gearbox: Gearbox,
    meshes: Sequence[MeshStiffness],
    *,
    duration: float | None = None,
    revolutions: float | None = None,
    fs: float = 50e3,
    outputs: str | Sequence[str] | None = None,
    steady_state: bool = True,
    initial_state: object = None,
    return_states: bool = False,
    squeeze: bool | None = None,
    max_substep: float | None = None,
    step_check: bool = True,
) -> ct.TimeResponseData:
    """:func:`simulate` for several mesh stiffness curves at once (e.g. a crack sweep).

    All meshes share the gearbox, the time grid and the options; the work is vectorised
    over them, and transition maps where a mesh agrees with the first one (a
    cracked tooth out of contact) are computed once.

    Parameters
    ----------
    gearbox : Gearbox
    meshes : sequence of MeshStiffness
        One curve per case (at least one), all for this gear pair; curves of different
        periods (``revolutions``) share the least common multiple as their period.
    duration : float, optional
        [s] Record length; ``round(duration * fs)`` samples at ``t = k / fs``.
    revolutions : float, optional
        Record length in pinion revolutions (instead of ``duration``).
    fs : float, default 50e3
        [Hz] Sampling rate. Must be at least twice the highest oscillatory natural
        frequency and ``MIN_SAMPLES_PER_MESH_PERIOD`` (10) samples per mesh period.
    outputs : str or sequence of str, optional
        Output names from :data:`gearctrl.OUTPUT_NAMES` (default all 19).
    steady_state : bool, default True
        Start on the periodic steady state (from the monodromy matrix). With False the
        record starts from ``initial_state`` and shows the transient.
    initial_state : array_like, shape (12,), optional
        ``[q, q']`` in the order of :data:`gearctrl.STATE_NAMES` at ``t = 0``, only with
        ``steady_state=False``; its rigid-body rotation is removed (the speed is fixed by
        ``gearbox.input_speed``). Default: no elastic deflection or velocity.
    return_states : bool, default False
        Also return the 12 vibration states (off by default: a sweep's states take
        12 / n_outputs times the memory of its outputs).
    squeeze : bool, optional
        As in :func:`simulate`: None (default) drops the output axis when exactly one
        output is simulated (``outputs`` (n_meshes, n)), True every axis of length 1,
        False none (``outputs`` (n_outputs, n_meshes, n)).
    max_substep : float, optional
        [s] A tighter bound on the substep than the default rule (7.5 us on the
        baseline, shorter at speeds above 30 Hz and for a mesh mode above 6.6 kHz; see
        docs/simulation.md). Only ever shortens the substeps.
    step_check : bool, default True
        As in :func:`simulate`, on one case: of a steady state the one with the
        largest accelerations, else the one whose curve varies most (the deepest
        crack). Its decision to shorten the substeps applies to the whole batch.

    Returns
    -------
    control.TimeResponseData
        A multi-trace response, one trace per mesh in order: ``outputs`` (n_outputs,
        n_meshes, n) (without the first axis for one output, see ``squeeze``),
        ``states`` (12, n_meshes, n) if ``return_states`` (else empty,
        (0, n_meshes, n)), ``inputs`` (4, n_meshes, n); ``trace_labels`` name each
        mesh and its crack depth; ``step_error`` and ``message`` as in
        :func:`simulate`. Each trace equals :func:`simulate` of that mesh with the
        same substeps: exactly when neither step check shortened them (the messages
        say), else to within the step tolerance.

    See Also
    --------
    simulate : one mesh.

    Examples
    --------
    >>> import numpy as np, gearctrl as gc
    >>> from gearctrl.simulation import simulate_batch
    >>> from gearctrl.mesh import Crack, mesh_stiffness
    >>> box = gc.baseline()
    >>> meshes = [mesh_stiffness(box.pair, crack=Crack.from_fraction(box.pair, f))
    ...           for f in (0.25, 0.5, 1.0)]
    >>> res = simulate_batch(box, meshes, revolutions=1, outputs="y1")
    >>> res.outputs.shape, res.trace_labels[0]  # one output: (n_meshes, n)
    ((3, 1667), 'mesh 0: crack 0.9764 mm')
    >>> ptp = np.ptp(res.outputs, axis=-1)  # [m] deeper crack, larger y1 vibration
    >>> bool(ptp[0] < ptp[1] < ptp[2])
    True
    """
    meshes = _as_meshes(meshes)
    _, y, x, names, check = _refined(
        gearbox,
        meshes,
        duration=duration,
        revolutions=revolutions,
        fs=fs,
        outputs=outputs,
        steady_state=steady_state,
        initial_state=initial_state,
        return_states=return_states,
        max_substep=max_substep,
        step_check=step_check,
    )
    message = report(*check)
    n = y.shape[-1]
    time = np.arange(n) / float(fs)
    inputs = np.broadcast_to(_operating_inputs(gearbox)[:, None, None], (4, len(meshes), n))
    res = ct.TimeResponseData(
        time,
        y.transpose(1, 0, 2),
        np.empty((0, len(meshes), n)) if x is None else x.transpose(1, 0, 2),
        inputs,
        output_labels=names,
        state_labels=list(STATE_NAMES) if x is not None else None,
        input_labels=list(INPUT_NAMES),
        title="gearctrl.simulate_batch",
        sysname="gearbox",
        multi_trace=True,
        trace_labels=[_trace_label(i, m) for i, m in enumerate(meshes)],
        squeeze=_squeeze(squeeze, names),
        message=message,
    )
    res.step_error = check[0]
    return res


def monodromy(gearbox: Gearbox, mesh: MeshStiffness, *, fs: float | None = None) -> np.ndarray:
    """Monodromy matrix of the free vibration over the period of the mesh curve.

    The transition matrix ``Phi`` (10, 10) of the homogeneous vibration equations (no
    torques, no forces) over the period ``T = mesh.revolutions / input_speed`` at
    constant speed: one pinion revolution, or the hunting period of a curve with a
    gear-tooth fault (``mesh.revolutions = n_gear / gcd(n_pinion, n_gear)``);
    ``z(t + T) = Phi z(t)`` for ``t`` a whole number of periods. It is the matrix
    whose spectral radius decides whether :func:`simulate` has a periodic steady state,
    computed by the same maps (steps of at most 7.5 us, cut at the stiffness
    jumps, see the module docstring). Its eigenvalues are the Floquet multipliers
    (see :func:`gearctrl.floquet`).

    The coordinates are those of the reduced model, with the free rotation removed:
    ``z = [p, p']`` [sqrt(kg) m and sqrt(kg) m/s], where ``q = B p + r rho``, ``r`` is
    :attr:`Gearbox.rigid_body_mode` and ``B = T L^-T`` is the mass-normalised elastic
    basis: ``T = gearbox.vibration_basis()``, ``L`` the Cholesky factor of ``T^T M T``,
    so that ``B^T M B = I`` and ``p = B^T M q``. The rigid rotation (two multipliers
    equal to 1: constant speed, growing angle) is not part of ``Phi``.

    Parameters
    ----------
    gearbox : Gearbox
        Any torques (the homogeneous equations do not depend on them).
    mesh : MeshStiffness
        Mesh stiffness curve of this gear pair, over one revolution or a hunting period.
    fs : float, optional
        [Hz] Build the period from the intervals between the sample instants of
        ``fs`` (the maps :func:`simulate` composes for its steady state at this rate).
        Default: equal intervals of a few steps of at most 7.5 us. The result agrees
        to the accuracy of the scheme either way.

    Returns
    -------
    numpy.ndarray, shape (10, 10)
        ``Phi`` in the coordinates ``z = [p, p']`` described above.

    Raises
    ------
    ValueError
        If ``fs`` is not positive and finite, the mesh is for another pinion, or the
        result is not finite.

    See Also
    --------
    gearctrl.floquet : multipliers, exponents and stability from this matrix.
    simulate : the periodic steady state this matrix decides.

    Examples
    --------
    The slowest free vibration of the baseline gearbox, the coupling twist (poles at
    -0.088 1/s), gives the largest multiplier over one revolution at 30 Hz,
    ``exp(-0.088 / 30) = 0.99707``:

    >>> import numpy as np, gearctrl as gc
    >>> from gearctrl.simulation import monodromy
    >>> from gearctrl.mesh import mesh_stiffness
    >>> box = gc.baseline()
    >>> phi = monodromy(box, mesh_stiffness(box.pair))
    >>> phi.shape
    (10, 10)
    >>> round(float(np.abs(np.linalg.eigvals(phi)).max()), 5)
    0.99707
    """
    check_gearbox_mesh(gearbox, mesh)
    speed = gearbox.input_speed
    # the period of the curve: one revolution, or the hunting period of a gear fault
    n_rev = int(mesh.revolutions)
    longest = rule_substep(gearbox, [mesh], speed)
    if fs is None:
        # The monodromy does not depend on how the period is cut, only on the accuracy
        # of each step: the substep alone sets the grid (a whole number of intervals per
        # revolution, so that revolutions of a hunting period share maps).
        n = (max(1, math.ceil(1.0 / (speed * longest) - 1e-9))
             if n_rev == 1 else n_rev * coarse_intervals(gearbox, [mesh]))
    else:
        fs = check_positive("fs", fs)
        ratio = Fraction(fs) / Fraction(speed) * n_rev  # samples per period, exactly
        # Same intervals as simulate's at this fs (when they repeat per period), so the
        # multipliers agree with those that simulate checks.
        n = (ratio.numerator if ratio.numerator <= MAX_PERIOD_MAPS
             else n_rev * math.ceil(float(ratio) / n_rev))
    system = gearbox_block(gearbox).vibration()
    schedule = Nominal([mesh], speed)
    # the homogeneous maps: the forcing plays no part in the free vibration
    aug = augmented(system, [], [], mesh.mean)
    cycle = schedule.cycle  # [Hz] of the period
    st = Stepper.build(aug.a0, aug.a1, aug.n_z, 1.0 / (n * cycle), longest,
                       float(np.mean(mesh.stiffness)), schedule.k_range)
    maps = st.maps(np.arange(n) / (n * cycle), schedule, repeats=n_rev > 1)
    phi = np.ascontiguousarray(Blocks(maps).total()[0])
    if not np.all(np.isfinite(phi)):
        raise ValueError("the monodromy matrix is not finite")
    return phi


def steady_revolution(
    box: Gearbox, mesh: MeshStiffness, outputs: Sequence[str], points: int, oversample: int
) -> np.ndarray:
    """One period of the steady state (n_outputs, points * R), ideally band-limited.

    The period is that of the mesh curve, ``R = mesh.revolutions`` pinion revolutions:
    one revolution, or the hunting period ``n_gear / gcd(n_pinion, n_gear)`` of a curve
    with a gear-tooth fault. The response is simulated at ``oversample`` times the
    sampling rate ``points * input_speed``; since the steady state is periodic in R
    revolutions, keeping the orders below the new Nyquist frequency and resampling is an
    exact ideal low-pass (anti-aliasing) filter.

    Parameters
    ----------
    box : Gearbox
        Balanced gearbox at its operating speed.
    mesh : MeshStiffness
        Mesh stiffness curve of ``box.pair``.
    outputs : sequence of str
        Output names from :data:`gearctrl.OUTPUT_NAMES`.
    points : int
        Samples per revolution (see :func:`gearctrl.simulation.points_per_revolution`).
    oversample : int
        Factor of the simulation rate over the sampling rate.

    Returns
    -------
    numpy.ndarray, shape (len(outputs), points * mesh.revolutions)
        Starting at pinion angle 0 (and gear angle 0).

    Examples
    --------
    A healthy mesh repeats every mesh period, so one revolution of the filtered mesh
    deflection holds only mesh harmonics (orders that are multiples of 19), up to the
    round-off of the transition maps (below 1e-6 of the mesh tone):

    >>> import numpy as np, gearctrl as gc
    >>> from gearctrl.simulation import steady_revolution
    >>> box = gc.baseline()
    >>> x = steady_revolution(box, gc.mesh_stiffness(box.pair), ["delta"], 2052, 2)
    >>> spectrum = np.abs(np.fft.rfft(x[0] - x[0].mean()))
    >>> orders = np.flatnonzero(spectrum > 1e-5 * spectrum.max())
    >>> bool(np.all(orders % 19 == 0))
    True
    """
    return steady_revolutions(box, [mesh], outputs, points, oversample)[0]


def steady_revolutions(
    box: Gearbox, meshes: Sequence[MeshStiffness], outputs: Sequence[str], points: int,
    oversample: int,
) -> np.ndarray:
    """:func:`steady_revolution` of several curves at once, (n_meshes, n_outputs, size).

    The curves go through :func:`simulate_batch`, which shares the transition maps
    where they agree (away from a faulted tooth); they must span the same number of
    revolutions. ``size = points * mesh.revolutions``.

    Examples
    --------
    >>> import gearctrl as gc
    >>> from gearctrl.simulation import steady_revolution, steady_revolutions
    >>> box = gc.baseline()
    >>> meshes = [gc.mesh_stiffness(box.pair, crack=gc.Crack(d)) for d in (1e-3, 2e-3)]
    >>> both = steady_revolutions(box, meshes, ["y1_ddot"], 1026, 2)
    >>> one = steady_revolution(box, meshes[1], ["y1_ddot"], 1026, 2)
    >>> both.shape, bool(np.allclose(both[1], one, rtol=0, atol=1e-9 * abs(one).max()))
    ((2, 1, 1026), True)
    """
    meshes = _as_meshes(meshes)
    for mesh in meshes:
        check_gearbox_mesh(box, mesh)
    points = check_integer("points", points, minimum=1)
    oversample = check_integer("oversample", oversample, minimum=1)
    n_rev = int(meshes[0].revolutions)
    if any(int(m.revolutions) != n_rev for m in meshes):
        raise ValueError(
            "steady_revolutions takes curves over the same number of revolutions, got "
            f"{sorted({int(m.revolutions) for m in meshes})}"
        )
    # Simulating at oversample times the target rate and truncating the spectrum avoids
    # aliasing the high mesh harmonics into the averaged revolution. But the samples of
    # a signal that jumps (an acceleration, at every tooth entry and fault edge) alias
    # at any rate: their spectrum falls off only as 1/f, and 4 x left a tip breakage's
    # window RMS 20 % off. Velocities and accelerations are therefore taken from the
    # displacement, continuous with a continuous slope (spectrum ~1/f^3): for a periodic
    # signal the in-band Fourier coefficients of x' and x'' are exactly i w and -w^2
    # times those of x.
    fs = points * box.input_speed
    names = _check_outputs(outputs)
    check_size("the oversampled revolution", float(points) * oversample * n_rev * len(meshes)
               * len(names), change="lower points or oversample")
    bases, powers = [], []
    for name in names:
        power = 2 if name.endswith("_ddot") else 1 if name.endswith("_dot") else 0
        bases.append(name.removesuffix("_ddot").removesuffix("_dot"))
        powers.append(power)
    unique = list(dict.fromkeys(bases))
    if len(meshes) == 1:
        res = simulate(box, meshes[0], revolutions=n_rev, fs=oversample * fs,
                       outputs=unique, return_states=False)
        raw = np.asarray(res.outputs).reshape(1, len(unique), -1)
    else:
        res = simulate_batch(box, meshes, revolutions=n_rev, fs=oversample * fs,
                             outputs=unique, squeeze=False)
        raw = np.moveaxis(np.asarray(res.outputs), 1, 0)  # (meshes, outputs, n)
    size = points * n_rev  # samples of the period
    fine = raw[..., : oversample * size]
    # an ideal low-pass at the new Nyquist frequency, exact for a periodic signal: keep
    # the first size // 2 + 1 bins; the 1 / oversample undoes the longer FFT's scaling
    spectrum = np.fft.rfft(fine, axis=-1)[..., : size // 2 + 1] / oversample
    # [rad/s] of each bin: bin n is n cycles per period of n_rev revolutions
    omega = 2.0 * np.pi * np.arange(size // 2 + 1) * box.input_speed / n_rev
    rows = [unique.index(b) for b in bases]
    spectrum = spectrum[:, rows] * (1j * omega[None, :]) ** np.asarray(powers)[:, None]
    if size % 2 == 0:
        spectrum[..., -1] = spectrum[..., -1].real  # the Nyquist bin of a real signal
    return np.fft.irfft(spectrum, size, axis=-1)


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, ...)
    return list(__all__)
