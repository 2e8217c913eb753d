"""Exact, fast time responses of the gearbox inside any python-control loop.

:func:`gearctrl.input_output_response` takes the same call as ``control.input_output_response``
and returns the same ``control.TimeResponseData``, for a
:class:`~gearctrl.simulation.GearboxLTV` alone or interconnected (``ct.interconnect``,
``ct.feedback``, series, :func:`gearctrl.interconnect`) with linear systems, continuous
or discrete-time (sampled-data loops: a digital controller holds its outputs between its
ticks), and gearctrl's piecewise-linear blocks (saturation, dead zone). It never calls
a general ODE solver.

:mod:`gearctrl.simulation.reading` turns the interconnection into one open affine
system; the stepping engine does the rest:

1. **Inputs** are linear between time points, as in ``control.input_output_response``:
   the state is augmented with them and their slopes, so they enter every exponential
   exactly.
2. **The engine** steps every sample interval exactly (substeps cut at the
   stiffness jumps, a stiff tail, tabulated exponentials, a block recursion), under the
   gearbox's mesh-angle law: ``"nominal"`` in one pass (with the maps of one grid
   period when the sample grid repeats), ``"pinion"`` by iterating on the angle
   trajectory until it changes by less than 1e-9 rad (the count and the last change are
   reported in the result's ``message``).
3. **Ports** (digital and piecewise-linear blocks) are closed by the engine's hybrid
   stepping: ticks at time points, switching instants found inside the intervals
   (:mod:`gearctrl.simulation._engine.hybrid`).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import control as ct
import numpy as np

from .._validate import as_numeric_array, check_bool, check_size
from .._warnings import GearctrlWarning
from ._engine.hybrid import Modes, Ports, SampledLoop, SwitchingLoop, run_switching
from ._engine.laws import LoopProblem, LoopSolution
from ._engine.loop import CutStates
from ._engine.step_rule import rule_substep
from ._engine.stepper import Stepper
from ._engine.system import AffineSystem, Augmented, augmented
from .ltv import GearboxLTV
from .reading import read_loop
from .step_check import (
    CHECK_MESH_PERIODS,
    acceleration_floor,
    check_max_substep,
    refined,
    report,
    step_error,
)

__all__ = ["input_output_response", "MeshAngleWarning", "SPEED_TOLERANCE"]

_UNIFORM_RTOL = 1e-9
"""Time points whose spacing varies by more than this (relative) are refused."""

SPEED_TOLERANCE = 0.01
"""Share of ``input_speed`` by which the pinion of a record under the nominal law may
depart from it before :class:`MeshAngleWarning` says so."""


class MeshAngleWarning(GearctrlWarning):
    """A record under ``mesh_angle="nominal"`` turns at another speed than it meshes at.

    The nominal law reads the stiffness at the angle ``2 pi input_speed t``: right while
    a loop holds the pinion at ``input_speed``. When the record's pinion speed departs
    from it by more than ``SPEED_TOLERANCE`` (1 %), the teeth mesh at the wrong rate;
    ``mesh_angle="pinion"`` reads the stiffness at the pinion's own angle.

    Examples
    --------
    A loop that starts the gearbox from rest under the nominal law:

    >>> import warnings, numpy as np, control as ct, gearctrl as gc
    >>> box = gc.baseline()
    >>> sys = box.ltv(gc.mesh_stiffness(box.pair))
    >>> t = np.arange(200) / 20e3  # [s]
    >>> u = [box.motor_torque, 0.0, 0.0, 0.0]  # the motor torque alone, from rest
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     res = gc.input_output_response(sys, t, u)
    >>> caught[0].category.__name__
    'MeshAngleWarning'
    """


def _as_inputs(inputs: object, n_in: int, n_t: int) -> np.ndarray:
    """The input array (n_in, n_t), with python-control's broadcasting rules."""
    if isinstance(inputs, (list, tuple)) and len(inputs) != n_t:
        rows = []
        for i, u in enumerate(inputs):
            u = as_numeric_array(f"inputs[{i}]", u)
            if u.ndim == 0 or (u.ndim == 1 and u.shape[0] != n_t):
                u = np.outer(u, np.ones(n_t))
            elif not ((u.ndim == 1 and u.shape[0] == n_t) or (u.ndim == 2 and u.shape[1] == n_t)):
                raise ValueError(f"inputs element {i} has shape {u.shape}; expected a scalar "
                                 f"or {n_t} time points")
            rows.append(np.atleast_2d(u))
        inputs = np.vstack(rows)
    arr = as_numeric_array("inputs", inputs)
    if arr.ndim == 0:
        arr = np.full((n_in, n_t), float(arr))
    elif n_in == 1 and arr.shape == (n_t,):
        arr = arr[None, :]
    if arr.shape != (n_in, n_t):
        raise ValueError(
            f"inputs must have shape ({n_in}, {n_t}) (inputs x time points), got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError("inputs must be finite")
    return arr


def _as_state(initial_state: object, n: int) -> np.ndarray:
    if isinstance(initial_state, (list, tuple)):
        flat = np.concatenate([as_numeric_array("initial_state", v).reshape(-1)
                               for v in initial_state])
    else:
        flat = as_numeric_array("initial_state", initial_state).reshape(-1)
        if flat.size == 1:
            flat = np.full(n, flat[0])
    if flat.size < n and (flat.size == 0 or flat[-1] == 0.0):
        flat = np.concatenate([flat, np.zeros(n - flat.size)])  # as python-control pads
    if flat.size != n:
        raise ValueError(f"initial_state must hold {n} states, got {flat.size}")
    if not np.all(np.isfinite(flat)):
        raise ValueError("initial_state must be finite")
    return flat


def _check_timepts(timepts: object) -> np.ndarray:
    t = as_numeric_array("timepts", timepts)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"timepts must be a 1-D array of at least 2 instants [s], got "
                         f"shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("timepts must be finite [s]")
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ValueError("timepts must increase strictly [s]")
    step = (t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(dt - step)) > _UNIFORM_RTOL * step * max(1.0, abs(t[-1]) / (step * t.size)):
        raise ValueError(
            "timepts must be uniformly spaced (e.g. np.linspace or np.arange); spacing "
            f"varies from {dt.min():.6g} to {dt.max():.6g} s"
        )
    return t


def _check_t_eval(t_eval: object, t: np.ndarray) -> np.ndarray | None:
    """Output instants among the time points (python-control's ``t_eval``), as indices."""
    if t_eval is None:
        return None
    te = as_numeric_array("t_eval", t_eval)
    if te.ndim != 1 or te.size == 0:
        raise ValueError(f"t_eval must be a 1-D array of instants [s], got {t_eval!r:.80}")
    step = (t[-1] - t[0]) / (t.size - 1)
    j = np.rint((te - t[0]) / step).astype(int)
    off = np.abs(te - (t[0] + j * step)) > 1e-9 * step
    if np.any((j < 0) | (j >= t.size)) or np.any(off):
        bad = te[(j < 0) | (j >= t.size) | off][0]
        raise ValueError(
            f"t_eval must hold instants of timepts (the record's own time points); "
            f"{bad:.9g} s is not one. Pass timepts that include it")
    return j


class _PortedLoop:
    """The stepping of a loop with ports (:mod:`._engine.hybrid`), as the mesh-angle
    laws call it: :meth:`propagate` steps the continuous part under a schedule with the
    ports closed, and keeps the ports' outputs and the discrete states of its last
    record (``p``, ``xd``: at every time point)."""

    def __init__(self, system: AffineSystem, ports: Ports, w: np.ndarray,
                 xd0: np.ndarray, k_range: tuple[float, float]):
        self.system, self.ports, self.w = system, ports, w
        self.xd0, self.k_range = xd0, k_range
        self.n_w, self.n_p = ports.n_w, ports.n_p
        self.p = np.zeros((w.shape[1], self.n_p))
        self.xd = np.zeros((w.shape[1], ports.n_xd))
        self.start = 0  # index of the first time point of the next propagate
        self.changing = np.any(np.diff(w, axis=1) != 0.0, axis=1)
        self.present = np.any(w != 0.0, axis=1)
        self.switches = np.empty(0)

    def stepper_of(self, template: Stepper):
        """The steppers of the closed modes, with the template's substeps."""
        def build(closed: AffineSystem, active: np.ndarray, ramp: np.ndarray) -> Stepper:
            aug = augmented(closed, active, ramp, template.k_ref, shift=False)
            return Stepper.build(aug.a0, aug.a1, aug.n_z, template.step, template.longest,
                                 template.k_ref, self.k_range,
                                 whole_steps=template.whole_steps)
        return build

    def propagate(self, stepper: Stepper, aug: Augmented, t: np.ndarray, w: np.ndarray,
                  z0: np.ndarray, schedule: object, period: tuple[int, int] | None = None,
                  *, keep_cuts: bool = False) -> tuple[np.ndarray, CutStates]:
        n_z = z0.size
        j0 = self.start
        if self.ports.sampled:
            modes = Modes(self.system, replace(self.ports, switching=()),
                          self.stepper_of(stepper), t, schedule, period, self.changing,
                          self.present)
            loop = SampledLoop(modes, self.ports, t, w, offset=j0)
            held0 = self.p[j0 - 1] if j0 > 0 else np.zeros(self.n_p)
            xd0 = self.xd[j0] if j0 > 0 else self.xd0
            S, held = loop.run(np.r_[z0, xd0, held0])
            self.last = (held, S[:, n_z:n_z + self.ports.n_xd], np.empty(0))
            return S[:, :n_z], CutStates.none(n_z)
        modes = Modes(self.system, self.ports, self.stepper_of(stepper), t, schedule, period,
                      self.changing, self.present)
        z, keys, mode_at, switches = run_switching(modes, t, w, z0)
        loop = SwitchingLoop(modes, t, w)
        p = np.zeros((t.size, self.n_p))
        idx = np.arange(t.size)
        for m, key in enumerate(keys):
            sel = np.flatnonzero(mode_at == m)
            if not sel.size:
                continue
            s = loop.inputs(key, z[sel], t[sel], np.minimum(idx[sel], t.size - 2),
                            w[:, sel].T)
            for port, rows in zip(self.ports.switching, loop.rows, strict=True):
                vals = np.stack([c(s[:, r]) for c, r in zip(port.channels, rows, strict=True)],
                                axis=-1)
                p[np.ix_(sel, port.p)] = vals
        self.last = (p, np.zeros((t.size, 0)), switches)
        return z, CutStates.none(n_z)

    def keep(self) -> None:
        """Keep the last record as the loop's (before the step check steps a window)."""
        self.p, self.xd, self.switches = self.last

    def inputs(self) -> np.ndarray:
        """The open system's inputs ``[w, p]`` at every time point (n_t, n_w + n_p)."""
        return np.column_stack([self.w.T, self.p])

    def interval_inputs(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The open system's inputs at the start and the end of each interval: a held
        output keeps its value over the interval."""
        self.keep()
        p_end = self.p[:-1] if self.ports.sampled else self.p[1:]
        return (np.vstack([self.w[:, :-1], self.p[:-1].T]),
                np.vstack([self.w[:, 1:], p_end.T]))


# =====================================================================================
# The step check
# =====================================================================================
def _window_error(problem: LoopProblem, ltv: GearboxLTV, solution: LoopSolution,
                  ported: _PortedLoop | None) -> float:
    """The step check's estimate for a loop's record (:mod:`.step_check`).

    The window spans ``CHECK_MESH_PERIODS`` mesh periods at the pinion's speed there,
    from half a mesh period before the sample of the largest acceleration (each as a
    share of its maximum), and is stepped again from the record's state with substeps
    half as long under the same stiffness schedule (the last pass's angle) and, in a
    loop with ports, from the same ports' states.
    """
    system, t, w = problem.open_system, problem.t, problem.w
    u = ported.inputs() if ported is not None else w.T
    z, k = solution.z, solution.k
    acc = system.accelerations(z, k, u).T  # (6, n)
    box = system.gearbox
    scale = np.maximum(np.abs(acc).max(axis=1), acceleration_floor(box))
    peak = int(np.argmax((np.abs(acc) / scale[:, None]).max(axis=0)))
    turns = abs(float(z[peak] @ system.theta1_dot)) / (2 * math.pi)  # [Hz] pinion speed
    speed = turns if turns > 0.0 else box.input_speed
    per_mesh = 1.0 / (speed * box.pair.n_pinion * solution.stepper.step)
    j0 = max(0, peak - math.ceil(0.5 * per_mesh))
    j1 = min(t.size - 1, j0 + math.ceil(CHECK_MESH_PERIODS * per_mesh))
    if j1 == j0:
        return 0.0
    part = slice(j0, j1 + 1)
    if ported is not None:
        ported.start = j0
    z_fine, _ = problem.propagate(solution.stepper.halved(), solution.aug, t[part],
                                  w[:, part], z[j0], solution.schedule, None)
    u_fine = u[part]
    if ported is not None:
        ported.start = 0
        u_fine = np.column_stack([w[:, part].T, ported.last[0]])
    states = z_fine @ system.to_state[system.gearbox_rows].T  # the gearbox's, (n, 12)
    k_fine = ltv.law.stiffness(ltv.mesh, box.input_speed, t[part], states.T)
    fine = system.accelerations(z_fine, k_fine, u_fine).T
    return step_error(acc[:, part], fine, scale)


def _check_speed(system: AffineSystem, z: np.ndarray, box: object, stacklevel: int) -> None:
    """:class:`MeshAngleWarning` when the record's pinion leaves ``input_speed``."""
    nominal = 2.0 * math.pi * box.input_speed
    speed = z @ system.theta1_dot
    worst = float(np.max(np.abs(speed - nominal))) / nominal
    if worst > SPEED_TOLERANCE:
        warnings.warn(
            f"mesh_angle='nominal' meshes at input_speed={box.input_speed:g} Hz, but the "
            f"record's pinion turns at {speed.min() / (2 * math.pi):.4g} to "
            f"{speed.max() / (2 * math.pi):.4g} Hz (up to {100 * worst:.3g} % off): the "
            "teeth mesh at the wrong rate. Use mesh_angle='pinion' for a speed that "
            "changes", MeshAngleWarning, stacklevel=stacklevel)


# =====================================================================================
# The public function
# =====================================================================================
def input_output_response(
    sys: object,
    timepts: object,
    inputs: object = 0.0,
    initial_state: object = 0.0,
    params: object = None,
    *,
    t_eval: object = None,
    return_states: bool = False,
    squeeze: bool | None = None,
    max_substep: float | None = None,
    step_check: bool = True,
    solve_ivp_method: object = None,
    solve_ivp_kwargs: object = None,
) -> ct.TimeResponseData:
    """Time response of a gearbox loop, exact and without an ODE solver.

    The same call and result as ``control.input_output_response``, for a
    :class:`~gearctrl.simulation.GearboxLTV` alone or interconnected (``ct.interconnect``,
    ``ct.feedback``, ``*``, :func:`gearctrl.interconnect`) with linear systems, continuous
    or discrete-time, and gearctrl's piecewise-linear blocks. See the module docstring
    for the method.

    Parameters
    ----------
    sys : GearboxLTV, control.InterconnectedSystem or SampledDataSystem
        The loop. A subsystem that is neither linear time-invariant nor one of
        gearctrl's piecewise-linear blocks (:func:`gearctrl.saturation`,
        :func:`gearctrl.dead_zone`, :func:`gearctrl.piecewise_linear`) is refused with
        a ``TypeError`` naming it: there is no silent fallback to a slow solver.
    timepts : array_like
        [s] Uniformly spaced, increasing time points (``np.linspace``, ``np.arange``);
        outputs are returned at these instants. Irregular spacing raises ``ValueError``.
        A digital block's sampling time must be a whole multiple of their spacing.
    inputs : array_like or float, default 0
        Inputs at the time points, shape (ninputs, len(timepts)) (a scalar or a list of
        per-input rows broadcasts, as in python-control); linear between time points.
    initial_state : array_like or float, default 0
        State at ``timepts[0]`` in ``sys.state_labels`` order (a list is concatenated
        and zero-padded, as in python-control).
    params : dict, optional
        python-control's parameters: none of these systems has any, so only None or an
        empty dict is accepted.
    t_eval : array_like, optional
        [s] The instants of ``timepts`` at which to return the response (default all).
    return_states : bool, default False
        Whether ``response.states`` is returned when the result is unpacked.
    squeeze : bool, optional
        python-control's squeeze rule for the outputs.
    max_substep : float, optional
        [s] A tighter bound on the substep than the default rule (as in
        :func:`gearctrl.simulate`). Only ever shortens the substeps.
    step_check : bool, default True
        Check the step length as :func:`gearctrl.simulate` does
        (:mod:`gearctrl.simulation.step_check`): 1.5 mesh periods from half a mesh
        period before the gearbox's largest acceleration are simulated again with
        substeps half as long, from the record's state there; if the six
        accelerations change by more than 1e-6 of their maximum, the record is
        simulated again with shorter substeps (at most twice), and a
        ``StepAccuracyWarning`` says if the target is still missed.
    solve_ivp_method, solve_ivp_kwargs
        Refused with a ``TypeError``: there is no ODE solver to configure (the steps are
        exact; ``max_substep`` bounds their length).

    Returns
    -------
    control.TimeResponseData
        Time, outputs, states and inputs with the system's signal names. ``message``
        says what the step check found and, with ``mesh_angle="pinion"``, how many
        angle passes were made; for a loop with piecewise-linear blocks, how many
        switching instants were found.

    Raises
    ------
    TypeError
        For a subsystem that cannot be simulated exactly, no GearboxLTV in ``sys``, or
        an ODE-solver option.
    ValueError
        For irregular ``timepts``, inputs or states of the wrong size, a digital block
        whose sampling time is not a whole multiple of the time-point spacing, or an
        algebraic loop through a piecewise-linear block.

    Warns
    -----
    MeshAngleWarning
        Under ``mesh_angle="nominal"``, when the record's pinion speed departs from
        ``input_speed`` by more than 1 %.

    Examples
    --------
    A balanced gearbox at its operating torques, started at rest in the periodic
    vibration of the constant-speed simulator, stays on it:

    >>> import numpy as np, gearctrl as gc
    >>> box = gc.baseline()
    >>> sys = box.ltv(gc.mesh_stiffness(box.pair))
    >>> t = np.arange(0, 200) / 50e3  # [s] 4 ms at 50 kHz
    >>> u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]  # [N m, N m, N, N]
    >>> x0 = np.zeros(12)
    >>> x0[6:] = 2 * np.pi * box.input_speed * box.rigid_body_mode  # turning at 30 Hz
    >>> res = gc.input_output_response(sys, t, u, x0)
    >>> res.outputs.shape, res.output_labels[-1]
    ((19, 200), 'delta')
    """
    if solve_ivp_method is not None or solve_ivp_kwargs is not None:
        raise TypeError(
            "gearctrl.input_output_response has no ODE solver: it steps the loop exactly "
            "(solve_ivp_method and solve_ivp_kwargs do not apply). To bound the step "
            "length pass max_substep=[s]; for python-control's solvers call "
            "control.input_output_response")
    if params not in (None, {}) and not (isinstance(params, dict) and not params):
        raise ValueError(f"params must be None or empty: these systems have no parameters, "
                         f"got {params!r}")
    from .sampled import SampledDataSystem

    sampled = isinstance(sys, SampledDataSystem)
    loop = read_loop(sys.continuous if sampled else sys)
    if loop is None:
        raise TypeError(
            f"sys {getattr(sys, 'name', sys)!r} holds no GearboxLTV; use "
            "control.input_output_response or control.forced_response for linear systems"
        )
    system, ltv, ports, _ = loop
    t = _check_timepts(timepts)
    out_index = _check_t_eval(t_eval, t)
    w = _as_inputs(inputs, sys.ninputs, t.size)
    x0 = _as_state(initial_state, sys.nstates)
    step_check = check_bool("step_check", step_check)
    return_states = check_bool("return_states", return_states)
    if squeeze is not None:
        squeeze = check_bool("squeeze", squeeze)
    limit = None if max_substep is None else check_max_substep(max_substep)
    mesh, box = ltv.mesh, ltv.gearbox
    # the record's states and outputs, counted before any is made
    check_size("the loop's record",
               float(t.size) * (sys.nstates + sys.noutputs + 2 * w.shape[0]),
               change="pass fewer timepts")
    spacing = float(t[1] - t[0])
    if ports.sampled:
        if not sampled:
            raise _mixed(sys)
        ports = ports.with_ticks(spacing)
    n_c = system.n_z
    z0 = np.linalg.solve(system.to_state, x0[:n_c])
    xd0 = x0[n_c:]
    k_range = (float(np.min(mesh.stiffness)), float(np.max(mesh.stiffness)))
    k_ref = float(np.mean(mesh.stiffness))
    ported = None
    if ports.discrete or ports.switching:
        ported = _PortedLoop(system, ports, w, xd0, k_range)
        n_in = system.b.shape[1]
        aug = augmented(system, np.arange(n_in), np.arange(ports.n_w), k_ref, shift=False)
        problem = LoopProblem(system, mesh, t, w, z0, propagate=ported.propagate,
                              interval_inputs=ported.interval_inputs)
    else:
        # every exponential carries the augmented inputs, and its cost grows with the
        # cube of the size: inputs that stay zero need no state, constant ones no slope
        active = np.flatnonzero(np.any(w != 0.0, axis=1))
        ramp = np.flatnonzero(np.any(np.diff(w, axis=1) != 0.0, axis=1))
        aug = augmented(system, active, ramp, mesh.mean)
        problem = LoopProblem(system, mesh, t, w, z0)
    # the stiff rates that set the tail: at the mean of the samples, as the simulator
    root = Stepper.build(aug.a0, aug.a1, aug.n_z, spacing, math.inf, k_ref, k_range,
                         whole_steps=ltv.law.whole_steps)

    def checked(limit: float | None) -> tuple[LoopSolution, float | None, float]:
        """The law's solve, with substeps of at most ``limit`` [s] (None: the rule),
        and its step check."""
        def stepper_at(speed: float) -> tuple[Stepper, Augmented]:
            # substeps that suit a pinion turning at up to `speed` [Hz]; a hard run-up
            # that needs shorter ones is caught by the step check
            longest = rule_substep(box, [mesh], max(speed, 1e-3 * box.input_speed),
                                   point_values=ltv.law.point_values)
            return root.with_substep(longest if limit is None else min(longest, limit)), aug

        solution = ltv.law.solve(problem, stepper_at)
        if ported is not None:
            ported.keep()
        error = _window_error(problem, ltv, solution, ported) if step_check else None
        return solution, error, solution.stepper.substep

    solution, check = refined(checked, limit)
    message = f"{solution.message}; {report(*check)}"
    if ported is not None and ports.switching and not ports.sampled:
        message += f"; {len(ported.switches)} switching instants found"
    z, k_out = solution.z, solution.k
    if ltv.law.speed_fixed and np.ptp(mesh.stiffness) > 0.0:  # a constant one meshes anyhow
        _check_speed(system, z, box, stacklevel=2)
    if ported is not None:
        u_full = ported.inputs()  # the record's own (kept before the step check)
        y = system.outputs(z, k_out, u_full, rows=np.arange(ports.n_y))
        x = np.column_stack([z @ system.to_state.T, ported.xd])
    else:
        y = system.outputs(z, k_out, w.T)
        x = z @ system.to_state.T
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(x))):
        raise FloatingPointError(
            "the response overflowed: the loop is unstable for these gains or this speed"
        )
    t_out, w_out = t, w
    if out_index is not None:
        t_out, y, x, w_out = t[out_index], y[out_index], x[out_index], w[:, out_index]
    return ct.TimeResponseData(
        t_out, y.T, x.T, w_out, issiso=sys.issiso(), output_labels=sys.output_labels,
        input_labels=sys.input_labels, state_labels=sys.state_labels, sysname=sys.name,
        title="Input/output response for " + sys.name, return_x=return_states,
        squeeze=squeeze, success=True, message=message,
    )


def _mixed(sys: object) -> TypeError:
    return TypeError(
        f"{getattr(sys, 'name', sys)!r} holds discrete-time blocks in a continuous "
        "interconnection; build it with gearctrl.interconnect, which makes a "
        "SampledDataSystem (python-control refuses mixed timebases)")


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, ...)
    return list(__all__)
