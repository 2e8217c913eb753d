"""Parametric stability of the gearbox: Floquet multipliers, speed sweeps, Campbell diagram.

At constant input speed the gearbox is linear time-periodic; its Floquet multipliers
decide whether a mesh speed pumps energy into a mode (the theory is in
:mod:`~gearctrl.stability.floquet`'s docstring and ``docs/stability.md``).

- :func:`floquet` takes the monodromy matrix from the simulator
  (:func:`gearctrl.simulation.monodromy`, rigid rotation removed: 10 multipliers for the 6-DOF
  model) and returns a :class:`FloquetResult`.
- :func:`monodromy_matrix` is the fourth-order commutator-free Magnus scheme (CF4, the
  engine's scheme for pieces of odd lengths) for any periodic ``x' = A(t) x``: the
  reference the gearbox path is checked against,
  and the tool for small models such as the Mathieu oscillator.
- :func:`speed_sweep` tabulates over input speeds the largest multiplier, the RMS
  dynamic transmission error, the dynamic load factor and the response at the mesh
  harmonics (:class:`SpeedSweepResult`), serially or on any
  ``concurrent.futures.Executor``.
- :func:`campbell_diagram` puts the mesh harmonics ``h * n_pinion * speed`` against the
  natural frequencies and finds where they cross (:class:`CampbellDiagram`).

The package splits them in three modules: :mod:`~gearctrl.stability.floquet`,
:mod:`~gearctrl.stability.sweep` and :mod:`~gearctrl.stability.campbell`. See
``docs/stability.md``.

>>> import gearctrl as gc
>>> box = gc.baseline()
>>> gc.floquet(box, gc.mesh_stiffness(box.pair)).stable  # the printed damping is ample
True
"""

from .campbell import CampbellDiagram, campbell_diagram
from .floquet import FloquetResult, floquet, monodromy_matrix
from .sweep import SWEEP_QUANTITIES, SpeedSweepResult, speed_sweep

__all__ = [
    "FloquetResult",
    "floquet",
    "monodromy_matrix",
    "SpeedSweepResult",
    "speed_sweep",
    "SWEEP_QUANTITIES",
    "CampbellDiagram",
    "campbell_diagram",
]


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
