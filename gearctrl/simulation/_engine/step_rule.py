"""The step rule: the longest substep a simulation starts from.

An empirical rule fitted against a stiff reference on a family of designs (the
measurements are in ``docs/numerical_notes.md``); every record then checks it
(:mod:`gearctrl.simulation.step_check`) and shortens the substeps where it falls short.
The rule only has to be close: a substep too long costs a rerun, one too short costs
time on every record.

- ``MAX_SUBSTEP`` (7.5 us) up to ``SUBSTEP_SPEED`` (30 Hz): the stiff couplings set a
  time scale of their own at low speeds;
- above it a fixed angle of the pinion: the stiffness varies along the angle, so at a
  higher speed it varies faster in time;
- shorter as ``(SUBSTEP_MESH_MODE / f)**2`` for a mesh mode above 6.6 kHz: the step
  error grows with the mode that the stiffness variation drives;
- ``POINT_VALUE_SHARE`` (2/3) of all that for the pinion-angle law, whose steps read the
  stiffness at points along the angle trajectory: at constant speed the steps take a
  curve's exact mean and trend over each step instead, across the bends at its
  samples, and are as accurate at the longer step.

A curve from samples (kinks at every sample, steep ramps where jumps are smoothed) is
cut at its steep ramps and sharpest kinks (``MeshStiffness.step_angles``; at constant
speed its milder kinks only just before a sample, each step taking the curve's exact
mean and trend) and otherwise starts from the same rule: its smoothness decides,
through the step check, whether it needs shorter substeps.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import scipy.linalg

from ...gearbox import Gearbox
from ...mesh import MeshStiffness

__all__ = ["MAX_SUBSTEP", "SUBSTEP_SPEED", "SUBSTEP_MESH_MODE", "POINT_VALUE_SHARE",
           "COARSE_SUBSTEPS",
           "mesh_mode_frequency", "rule_substep", "coarse_intervals"]

MAX_SUBSTEP = 7.5e-6
"""[s] Longest step at input speeds up to ``SUBSTEP_SPEED``."""

SUBSTEP_SPEED = 30.0
"""[Hz] Above this input speed the longest step is a fixed pinion angle,
``2 pi SUBSTEP_SPEED MAX_SUBSTEP`` (1.4 mrad), shrinking as ``1 / speed``."""

SUBSTEP_MESH_MODE = 6600.0
"""[Hz] Above this frequency of the mesh mode the longest step shrinks as
``(SUBSTEP_MESH_MODE / f)**2``."""

POINT_VALUE_SHARE = 2.0 / 3.0
"""The share of the rule's step for steps that read the stiffness at points (the
pinion-angle law): the step the rule had before steps at constant speed took the
curve's exact mean and trend (5 us on the baseline)."""

COARSE_SUBSTEPS = 8
"""Steps per interval of a period map over several revolutions (a hunting period):
as accurate as one interval per step, with that many times fewer maps to compose."""


def mesh_mode_frequency(gearbox: Gearbox, k: float) -> float:
    """[Hz] The undamped natural frequency of the mode that holds the largest share of
    the mesh's strain energy at the stiffness ``k`` [N/m] (5.9 kHz on the baseline):
    the mode that the stiffness variation drives."""
    parts = gearbox.mesh_affine_parts()
    w2, shapes = scipy.linalg.eigh(parts.k0 + k * np.outer(parts.g, parts.g),
                                   gearbox.mass_matrix())
    strain = k * (parts.g @ shapes) ** 2  # mesh strain energy per unit modal energy
    share = np.where(w2 > 1e-9 * w2.max(), strain / np.maximum(w2, 1e-300), 0.0)
    return math.sqrt(max(float(w2[np.argmax(share)]), 0.0)) / (2.0 * math.pi)


def rule_substep(gearbox: Gearbox, meshes: Sequence[MeshStiffness], speed: float, *,
                 point_values: bool = False) -> float:
    """[s] The rule's longest substep for ``gearbox`` with the curves ``meshes`` at
    the pinion speed ``speed`` [Hz]; ``point_values``: for steps that read the
    stiffness at points (the pinion-angle law)."""
    mode = max(mesh_mode_frequency(gearbox, m.mean) for m in meshes)
    return (MAX_SUBSTEP * min(1.0, SUBSTEP_SPEED / speed)
            * min(1.0, (SUBSTEP_MESH_MODE / mode) ** 2)
            * (POINT_VALUE_SHARE if point_values else 1.0))


def coarse_intervals(gearbox: Gearbox, meshes: Sequence[MeshStiffness]) -> int:
    """Intervals per revolution for the map of a period of several revolutions, each of
    ``COARSE_SUBSTEPS`` steps of at most the rule's substep."""
    speed = gearbox.input_speed
    substep = rule_substep(gearbox, meshes, speed)
    return max(1, math.ceil(1.0 / (speed * COARSE_SUBSTEPS * substep) - 1e-9))
