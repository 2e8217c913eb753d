"""The mesh-angle laws: where the mesh stiffness is read, and how a loop is solved.

One table, :data:`MESH_ANGLE_LAWS`, read by :class:`gearctrl.simulation.GearboxLTV`
(which law a system follows, its stiffness for python-control's own solvers) and by
:func:`gearctrl.input_output_response` (how a loop under that law is stepped). A new
law is a new entry: a stiffness for a state, and a solve on the engine.

- ``"nominal"``: ``k(t) = mesh(2 pi f_in t)``, the pinion at its nominal constant
  speed. Linear time-periodic: one pass of the engine, with the maps of one grid
  period when the sample grid repeats.
- ``"pinion"``: ``k = mesh(theta1)``, the pinion angle state. Nonlinear in the state;
  solved by iterating on the angle trajectory: a first pass at the mean stiffness
  gives ``theta1(t)``, each further pass is the linear time-varying problem with
  ``k(t) = mesh(theta1(t))`` of the previous pass, until the angle changes by less
  than :data:`ANGLE_TOL`. The rigid rotation does not depend on ``k`` and the
  vibration angle only weakly, so this converges in a few passes. The last change,
  not a prediction from the convergence rate, bounds the error: the last pass's
  stiffness came from the pass before. The passes far from the end take coarse
  substeps (:data:`COARSE_FACTOR`): they only build the next pass's schedule, and the
  test that ends the iteration compares an exact pass with the pass that built its
  schedule, however that one was stepped.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...mesh import MeshStiffness
from .loop import CutStates, grid_period, pinion_schedule, propagate
from .schedule import Constant, Nominal
from .stepper import Stepper
from .system import AffineSystem, Augmented

__all__ = ["ANGLE_TOL", "MAX_PASSES", "COARSE_FACTOR", "COARSE_UNTIL", "LoopProblem",
           "LoopSolution", "MeshAngleLaw", "MESH_ANGLE_LAWS", "mesh_angle_law"]

ANGLE_TOL = 1e-9
"""[rad] The pinion-angle iteration stops once no sample moves by more than this: the
stiffness then moves by < 1e-8 of itself, while rounding alone leaves ~1e-12 of the
angle. Further passes only wander at that rounding floor."""

MAX_PASSES = 30

COARSE_FACTOR = 8
"""Substeps of the early pinion-angle passes, as a multiple of the record's (at most one
per interval). The angle integrates the accelerations twice, so a coarse step that moves
the accelerations by 1e-3 of their maximum moves the angle by ~1e-10 rad (0.8e-10 on
the baseline run-up at 50 kHz), below :data:`ANGLE_TOL`: the exact pass that follows
the coarse ones usually ends the iteration. A coarse pass that falls short costs one
exact pass more, never accuracy."""

COARSE_UNTIL = 1e-7
"""[rad] Passes stay coarse while the angle changes by more than this. After a smaller
change the angles lie off the iteration's end by about 1e-3 of it (the contraction per
pass) plus the coarse error, both below :data:`ANGLE_TOL`: one exact pass then usually
ends the iteration."""


@dataclass(frozen=True)
class LoopProblem:
    """A loop to solve: the ``system`` holding the gearbox with the curve ``mesh``, time
    points ``t`` (n,) [s], inputs ``w`` (n_in, n) and the start ``z0`` (n_z,).

    ``propagate``: how the loop is stepped under a schedule (:func:`~.loop.propagate`,
    or a loop with ports' own, which also closes its ports); ``open_system`` and
    ``interval_inputs(z)``: the system and the inputs at the start and the end of each
    interval whose pinion row gives the angle's acceleration (for a loop with ports, its
    open system with the ports' outputs of the last pass).
    """

    system: AffineSystem
    mesh: MeshStiffness
    t: np.ndarray
    w: np.ndarray
    z0: np.ndarray
    propagate: Callable = propagate
    open_system: AffineSystem | None = None
    interval_inputs: Callable | None = None

    def __post_init__(self) -> None:
        if self.open_system is None:
            object.__setattr__(self, "open_system", self.system)
        if self.interval_inputs is None:
            object.__setattr__(self, "interval_inputs",
                               lambda z: (self.w[:, :-1], self.w[:, 1:]))


@dataclass(frozen=True)
class LoopSolution:
    """States ``z`` (n, n_z), the stiffness at the samples ``k`` (n,) [N/m], what
    stepped them, the last schedule, and a sentence for the result's message."""

    z: np.ndarray
    k: np.ndarray
    stepper: Stepper
    aug: Augmented
    schedule: object
    message: str


StepperAt = Callable[[float], tuple[Stepper, Augmented]]
"""``stepper_at(speed)``: the stepper for a pinion turning at up to ``speed`` [Hz]."""


@dataclass(frozen=True)
class MeshAngleLaw:
    """A mesh-angle law: its ``name``, a one-line ``summary``, the stiffness of a
    :class:`~gearctrl.simulation.GearboxLTV` at a time and state, and the loop solve."""

    name: str
    summary: str
    stiffness: Callable[[MeshStiffness, float, np.ndarray, np.ndarray | None], np.ndarray]
    solve: Callable[[LoopProblem, StepperAt], LoopSolution]
    gradient: Callable[[MeshStiffness, np.ndarray | None], np.ndarray | None]
    """``dk/dx`` (12,) [N/m per state unit] of the gearbox's stiffness at its state ``x``,
    or None where the stiffness does not read the state (for the Jacobian of a stiff
    reference solver)."""
    whole_steps: bool
    """Cut pieces in whole substeps and a rest: a law whose every pass cuts hundreds of
    intervals then takes their exponentials from the tables."""
    speed_fixed: bool
    """The law meshes at ``input_speed`` whatever the pinion does: a record whose pinion
    leaves it is warned of (``MeshAngleWarning``)."""
    point_values: bool
    """Its steps read the stiffness at points along the angle trajectory, and take the
    step rule's shorter share (``step_rule.POINT_VALUE_SHARE``); at the nominal speed
    they take a curve's exact mean and trend over each step instead."""


def _nominal_stiffness(mesh: MeshStiffness, speed: float, t: np.ndarray,
                       x: np.ndarray | None) -> np.ndarray:
    return mesh.at_time(t, speed)


def _pinion_stiffness(mesh: MeshStiffness, speed: float, t: np.ndarray,
                      x: np.ndarray | None) -> np.ndarray:
    if x is None:
        raise ValueError("mesh_angle='pinion' reads the stiffness at the state's theta1: "
                         "pass the state x")
    return mesh(np.asarray(x, dtype=float)[2])


def _no_gradient(mesh: MeshStiffness, x: np.ndarray | None) -> None:
    return None


def _pinion_gradient(mesh: MeshStiffness, x: np.ndarray | None) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    h = 1e-7  # [rad] well below a mesh period, well above rounding: one-sided difference
    grad = np.zeros(x.shape[0])
    grad[2] = (float(mesh(x[2] + h)) - float(mesh(x[2]))) / h
    return grad


def _solve_nominal(problem: LoopProblem, stepper_at: StepperAt) -> LoopSolution:
    box = problem.system.gearbox
    stepper, aug = stepper_at(box.input_speed)
    schedule = Nominal([problem.mesh], box.input_speed)
    period = grid_period(problem.t, box.input_speed, int(problem.mesh.revolutions))
    z, _ = problem.propagate(stepper, aug, problem.t, problem.w, problem.z0, schedule, period)
    return LoopSolution(z, schedule.stiffness(problem.t)[0], stepper, aug, schedule,
                        "exact discretisation")


def _solve_pinion(problem: LoopProblem, stepper_at: StepperAt) -> LoopSolution:
    system, mesh, t, w, z0 = (problem.system, problem.mesh, problem.t, problem.w,
                              problem.z0)
    box = system.gearbox
    stepper, aug = stepper_at(box.input_speed)
    # the mean-stiffness pass: one map serves every interval (period 1)
    z, cuts = problem.propagate(stepper, aug, t, w, z0, Constant(mesh.mean), (1, 1))
    cuts = CutStates.none(system.n_z)
    # the substeps suit the fastest the pinion turns in the record (the later passes
    # change the speed by the vibration only)
    top = float(np.max(np.abs(z @ system.theta1_dot))) / (2 * math.pi)  # [Hz]
    if top > box.input_speed:
        stepper, aug = stepper_at(top)
    coarse = stepper.with_substep(COARSE_FACTOR * stepper.substep)
    if coarse.substeps == stepper.substeps:  # already one substep per interval
        coarse = stepper
    changes = [math.inf]  # of the pinion angle [rad], pass by pass
    n_coarse = 0
    exact = False  # whether the last pass took the record's substeps
    while not (exact and changes[-1] <= ANGLE_TOL):
        if len(changes) > MAX_PASSES:
            raise RuntimeError(
                f"the pinion-angle iteration did not converge in {MAX_PASSES} passes "
                f"(last change {changes[-1]:.3g} rad)")
        exact = exact or coarse is stepper or changes[-1] <= COARSE_UNTIL
        n_coarse += not exact
        u_start, u_end = problem.interval_inputs(z)
        schedule = pinion_schedule(problem.open_system, mesh, t, u_start, u_end, z, cuts)
        z_new, cuts = problem.propagate(stepper if exact else coarse, aug, t, w, z0,
                                        schedule, None, keep_cuts=True)
        changes.append(float(np.max(np.abs((z_new - z) @ system.theta1))))
        z = z_new
    changes = changes[1:]
    early = f", the first {n_coarse} on coarse substeps" if n_coarse else ""
    message = (f"pinion angle converged in {len(changes)} passes after the mean-stiffness "
               f"pass{early} (changes {', '.join(f'{c:.2g}' for c in changes)} rad)")
    return LoopSolution(z, mesh(z @ system.theta1), stepper, aug, schedule, message)


MESH_ANGLE_LAWS: dict[str, MeshAngleLaw] = {
    law.name: law for law in (
        MeshAngleLaw("nominal", "k(t) = mesh(2 pi input_speed t): the pinion at its "
                     "nominal constant speed", _nominal_stiffness, _solve_nominal, _no_gradient,
                     False, True, False),
        MeshAngleLaw("pinion", "k = mesh(theta1): the pinion angle state, for any speed "
                     "trajectory", _pinion_stiffness, _solve_pinion, _pinion_gradient, True,
                     False, True),
    )
}
"""The mesh-angle laws by name."""


def mesh_angle_law(name: object) -> MeshAngleLaw:
    """The law called ``name``, or a ValueError listing the laws."""
    law = MESH_ANGLE_LAWS.get(name) if isinstance(name, str) else None
    if law is None:
        raise ValueError(f"mesh_angle must be one of {tuple(MESH_ANGLE_LAWS)}, got {name!r}")
    return law
