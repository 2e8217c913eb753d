"""The step check: is a record as accurate as the step rule promises?

The substeps follow an empirical rule (7.5 us on the baseline, shorter at higher
speeds and for a faster mesh mode; ``docs/simulation.md``), fitted to a family of
designs. :func:`gearctrl.simulate`, :func:`gearctrl.simulate_batch` and
:func:`gearctrl.input_output_response` therefore check every record: a window of
``CHECK_MESH_PERIODS`` mesh periods is simulated again with substeps half as long,
and the change of the gearbox's six accelerations, as a share of each one's maximum,
estimates the record's own step error. For a fourth-order scheme the change is 15/16 of
that error when the substeps halve exactly (at least 0.9 of it where a piece between
two stiffness jumps rounds its count up). Above ``STEP_TOLERANCE`` the record is
simulated again with shorter substeps, at most ``MAX_REFINEMENTS`` times, and a
:class:`~gearctrl.simulation.StepAccuracyWarning` says if the target is still missed.

>>> from gearctrl.simulation.step_check import report, shorter_substep
>>> print(report(3.1e-7, 5e-6, None))  # doctest: +NORMALIZE_WHITESPACE
step check: half the substeps change the accelerations by 3.1e-07 of their maximum
(target 1e-06)
>>> round(shorter_substep(5e-6, 8e-6) * 1e6, 3)  # [us] for an estimate of 8e-6
2.5
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np

from .._validate import check_positive
from .._warnings import GearctrlWarning
from ..gearbox import Gearbox

__all__ = [
    "STEP_TOLERANCE",
    "CHECK_MESH_PERIODS",
    "MAX_REFINEMENTS",
    "StepAccuracyWarning",
    "acceleration_floor",
    "check_max_substep",
    "refined",
    "step_error",
    "shorter_substep",
    "report",
]

STEP_TOLERANCE = 1e-6
"""Largest step error accepted without a rerun, as a share of each acceleration's
maximum (the accuracy target of the simulators)."""

CHECK_MESH_PERIODS = 1.5
"""Mesh periods in the check's window. Against steps 16 times shorter over the whole
record, the change on a window of one mesh period was 0.8 to 1.3 times the record's
own step error (the cracked baseline at 30 Hz with 5 and 20 us substeps, and at 100 Hz
with 5 us): the mesh mode forgets an error within about a mesh period, so a short
window sees what the record carries. Half a mesh period saw only 0.7 of it."""

MAX_REFINEMENTS = 2
"""Reruns with shorter substeps when the check misses ``STEP_TOLERANCE``."""

AT_REST = 1e-6
"""An acceleration whose maximum is below this share of what the static loads give
its coordinate (:func:`acceleration_floor`) counts as at rest: its changes are then
measured against that floor, not against its own round-off."""


class StepAccuracyWarning(GearctrlWarning):
    """The step check still finds the record less accurate than ``STEP_TOLERANCE``.

    :func:`gearctrl.simulate`, :func:`gearctrl.simulate_batch` and
    :func:`gearctrl.input_output_response` run a window of the record (1.5 mesh
    periods) again with substeps half as long. When the six accelerations change
    by more than ``STEP_TOLERANCE`` (1e-6) of their maximum, the record is simulated
    again with shorter substeps (fourth order: the error falls with the fourth power
    of the substep), at most twice; this warning says that even then the target was
    missed, by how much, and that a shorter ``max_substep`` is needed. The result's
    ``message`` (and for the simulators ``step_error``) always says what the check
    found.

    Examples
    --------
    Substeps of 100 us requested through the rule's private constant (20 times the
    rule: one step per sample interval), with no rerun allowed, miss the target:

    >>> import warnings
    >>> import gearctrl as gc
    >>> from gearctrl.simulation import step_check
    >>> from gearctrl.simulation._engine import step_rule
    >>> box = gc.baseline()
    >>> mesh = gc.mesh_stiffness(box.pair)
    >>> saved = step_rule.MAX_SUBSTEP, step_check.MAX_REFINEMENTS
    >>> step_rule.MAX_SUBSTEP, step_check.MAX_REFINEMENTS = 100e-6, 0
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     res = gc.simulate(box, mesh, revolutions=1, outputs="y1")
    >>> step_rule.MAX_SUBSTEP, step_check.MAX_REFINEMENTS = saved
    >>> caught[0].category.__name__, res.step_error > 1e-6
    ('StepAccuracyWarning', True)
    """


def check_max_substep(value: object) -> float:
    """[s] A user's bound on the substep: positive, and in seconds.

    >>> check_max_substep(2.5e-6)  # [s]
    2.5e-06
    >>> check_max_substep(2.5)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: max_substep is in seconds ... Did you mean 2.5 us, i.e. max_substep=2.5e-06?
    """
    value = check_positive("max_substep", value)
    if value > 1e-3:
        raise ValueError(
            f"max_substep is in seconds and bounds the substep (7.5 us by default); got "
            f"{value:g} s. Did you mean {value:g} us, i.e. max_substep={value * 1e-6:g}?"
        )
    return value


def acceleration_floor(gearbox: Gearbox) -> np.ndarray:
    """The scale (6,) [m/s^2, rad/s^2] below which an acceleration counts as at rest.

    ``AT_REST`` of what the static loads alone give each coordinate: the static
    mesh force on the pinion's and gear's translations and rotations (``M^-1 g F``),
    the motor and load torques on their inertias. A record at its static deflection
    (a constant stiffness) has accelerations of round-off only, and their changes
    would otherwise read as large shares of them.

    >>> import gearctrl as gc
    >>> acceleration_floor(gc.baseline()).round(6)  # doctest: +NORMALIZE_WHITESPACE
    array([0.000437, 0.000146, 0.027257, 0.003596, 0.005667, 0.002863])
    """
    mass = np.diag(gearbox.mass_matrix())
    scale = np.abs(gearbox.mesh_affine_parts().g / mass) * gearbox.static_mesh_force
    scale[4] = abs(gearbox.motor_torque) / mass[4]
    scale[5] = abs(gearbox.resolved_load_torque) / mass[5]
    return AT_REST * scale


def step_error(coarse: np.ndarray, fine: np.ndarray, scale: np.ndarray) -> float:
    """The check's estimate: the largest change of any acceleration between the
    record's substeps (``coarse``) and half as long ones (``fine``), both (..., 6, m),
    as a share of its maximum ``scale`` (..., 6)."""
    return float((np.abs(coarse - fine).max(axis=-1) / scale).max())


def shorter_substep(substep: float, error: float, order: float = 4.0) -> float:
    """[s] The substep for a rerun after an estimate ``error`` at ``substep`` [s].

    The error scales as ``substep**order``, fourth order by default (the scheme's). The
    rerun aims at half the tolerance, a margin for the window's estimate (0.8 to 1.3 of
    the record's error).
    """
    return substep * (0.5 * STEP_TOLERANCE / error) ** (1.0 / order)


def refined(run: Callable[[float | None], tuple[object, float | None, float]],
            limit: float | None) -> tuple[object, tuple]:
    """A record from ``run(limit)``, rerun with shorter substeps while its check misses
    ``STEP_TOLERANCE`` (at most ``MAX_REFINEMENTS`` times).

    ``run(limit)`` simulates with substeps of at most ``limit`` [s] (None: the step
    rule) and returns the record, the check's estimate (None without a check) and the
    longest substep it used [s]. Returns the last record and the arguments of
    :func:`report`: the estimate, the substep, and the first run's estimate and
    substep if the record was rerun (else None).
    """
    record, error, substep = run(limit)
    first = None
    for _ in range(MAX_REFINEMENTS):
        if error is None or error <= STEP_TOLERANCE:
            break
        first = first or (error, substep)
        record = None  # the rejected record goes before its rerun is built
        record, error, substep = run(shorter_substep(substep, error))
    return record, (error, substep, first)


def report(error: float | None, substep: float, first: tuple[float, float] | str | None,
           stacklevel: int = 3) -> str:
    """The result's message on the check (``error`` at the longest ``substep`` [s];
    ``first``: the first run's estimate and substep if the record was rerun, or
    ``"chosen"`` when it started from substeps an earlier rerun chose), and its warning
    when the target is still missed."""
    if error is None:
        return "step check off"
    change = (f"half the substeps change the accelerations by {error:.1e} of their "
              f"maximum (target {STEP_TOLERANCE:g})")
    if first is None:
        rerun = ""
    elif first == "chosen":
        rerun = (f" at substeps of {substep * 1e6:.3g} us, which the check chose for this "
                 "record before")
    else:
        rerun = (f" after shortening the substeps to {substep * 1e6:.3g} us (the step "
                 f"rule's {first[1] * 1e6:.3g} us left {first[0]:.1e})")
    if error <= STEP_TOLERANCE:
        return f"step check: {change}{rerun}"
    message = f"step check: {change}{rerun}; {_advice(error, substep, first)}"
    warnings.warn(message, StepAccuracyWarning, stacklevel=stacklevel)
    return message


def _advice(error: float, substep: float, first: tuple[float, float] | str | None) -> str:
    """What to do about a record that misses the target: a shorter ``max_substep``,
    sized by the order at which a rerun's estimate fell, or, where it did not fall,
    not that (an error the substeps do not reach would survive any of them)."""
    see = "(docs/simulation.md, 'Step length and the step check')"
    if not isinstance(first, tuple) or not first[1] > substep or not first[0] > 0.0:
        return f"pass a shorter max_substep {see}"
    order = float(np.log(first[0] / error) / np.log(first[1] / substep))
    if order < 0.5:
        return (f"the estimate barely fell with the substeps ({first[0]:.1e} at "
                f"{first[1] * 1e6:.3g} us), so shorter ones will not meet the target: an "
                f"error they do not reach {see}")
    needed = shorter_substep(substep, error, order)
    return (f"pass a shorter max_substep: at the order {order:.1f} the estimate fell "
            f"with, about max_substep={needed:.2g} {see}")


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, ...)
    return list(__all__)
