"""The stepping engine (package-private): every simulator of gearctrl is a client of it.

One grid of pieces per sample interval, one map builder, one block recursion:

- :mod:`.linear_step`: the step (exact at the step's mean stiffness, to first order in
  its trend; its nodes and moments);
- :mod:`.cf4`: the fourth-order commutator-free Magnus scheme (pieces of other lengths);
- :mod:`.expm`: the batched Pade exponential and the tables in the stiffness;
- :mod:`.system`: the affine systems stepped (the gearbox block with its rigid rotation
  apart, a loop, their inputs), the one static-deflection shift;
- :mod:`.step_rule`: the longest substep a simulation starts from;
- :mod:`.pieces`: how sample intervals are cut (jumps, kinks, tails);
- :mod:`.schedule`: the stiffness along the time axis (nominal, pinion, constant);
- :mod:`.maps`: the transition maps of the pieces, for several cases at once;
- :mod:`.recursion`: the block recursion over the maps;
- :mod:`.stepper`: one system and interval length with its substeps and tables;
- :mod:`.loop`: loops with linear inputs stepped over time points;
- :mod:`.laws`: the mesh-angle laws, one table.

Only :mod:`gearctrl.simulation` and :mod:`gearctrl.stability` use it (the architecture
test enforces it). The method is described in ``docs/simulation.md`` and its measured
numerics in ``docs/numerical_notes.md``.
"""

__all__: list[str] = []
