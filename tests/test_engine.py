"""One stepping engine: the scheme, the piece cutting and the exponentials exist once.

Every simulator (``simulate``, ``simulate_batch``, ``monodromy``, ``steady_revolution(s)``,
``input_output_response`` under both mesh-angle laws) and the Floquet analysis
(``monodromy_matrix``) step through ``gearctrl.simulation._engine``. The tests read every
module of the package and fail if anything outside the engine defines CF4 coefficients,
computes a matrix exponential or cuts intervals into pieces; the checker is tested on
synthetic sources, so it is known to fail on a second stepper. Further tests check the
engine's parts against independent references.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import gearctrl as gc
from gearctrl.simulation._engine import cf4, expm, pieces, schedule
from gearctrl.simulation._engine.maps import MapSet
from gearctrl.simulation._engine.recursion import Blocks

PACKAGE = Path(__file__).resolve().parent.parent / "gearctrl"
ENGINE = "gearctrl.simulation._engine"

OWNERS = {
    "cf4": f"{ENGINE}.cf4",
    "exponential": f"{ENGINE}.expm",
    "pieces": f"{ENGINE}.pieces",
}
"""Where each part of the stepping is written, and nowhere else."""


def _module(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def stepping_parts(source: str) -> set[str]:
    """The parts of a stepper that ``source`` writes itself (not imports):

    - ``cf4``: the Gauss-Legendre nodes or weights of CF4, ``sqrt(3) / 6``;
    - ``exponential``: a matrix exponential (a call of ``scipy.linalg.expm``, a Pade
      coefficient table, or a definition named like an exponential or its table);
    - ``pieces``: cutting intervals into substeps (a definition named like the piece
      grid, the stiff tail or the substep count).
    """
    tree = ast.parse(source)
    found = set()

    def is_sqrt3(node: ast.AST) -> bool:
        return (isinstance(node, ast.Call) and ast.unparse(node.func).endswith("sqrt")
                and len(node.args) == 1 and isinstance(node.args[0], ast.Constant)
                and node.args[0].value == 3)

    sqrt3_names = {ast.unparse(t) for node in ast.walk(tree) if isinstance(node, ast.Assign)
                   and is_sqrt3(node.value) for t in node.targets}
    for node in ast.walk(tree):
        if (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div)
                and isinstance(node.right, ast.Constant) and node.right.value == 6
                and (is_sqrt3(node.left) or ast.unparse(node.left) in sqrt3_names)):
            found.add("cf4")  # sqrt(3) / 6: the Gauss-Legendre nodes and CF4 weights
        if isinstance(node, ast.Call):
            name = ast.unparse(node.func)
            if name.endswith(("linalg.expm", "expm_frechet")) or name == "expm":
                found.add("exponential")
        if isinstance(node, ast.FunctionDef | ast.ClassDef):
            lower = node.name.lower()
            if "expm" in lower or lower.endswith("table") and "exp" in lower \
                    or "pade" in lower:
                found.add("exponential")
            if any(key in lower for key in ("cut_intervals", "stiff_tail", "substep_count",
                                            "make_grid", "split_maps")):
                found.add("pieces")
        if isinstance(node, ast.Assign):
            target = ast.unparse(node.targets[0]).lower()
            if "pade" in target:
                found.add("exponential")
    return found


def violations(sources: dict[str, str]) -> list[str]:
    bad = []
    for module, source in sorted(sources.items()):
        for part in sorted(stepping_parts(source)):
            if module != OWNERS[part]:
                bad.append(f"{module} writes {part} stepping of its own (only "
                           f"{OWNERS[part]} may)")
    return bad


def test_one_engine_defines_the_scheme_the_cutting_and_the_exponentials():
    sources = {_module(p): p.read_text() for p in sorted(PACKAGE.rglob("*.py"))}
    bad = violations(sources)
    assert not bad, "\n".join(bad)
    # and each part is really found where it lives (the checker sees it)
    for part, owner in OWNERS.items():
        assert part in stepping_parts(sources[owner]), (part, owner)


def test_checker_catches_a_second_stepper():
    second = {
        "gearctrl.stability.floquet": "import math\nC1 = 0.5 - math.sqrt(3.0) / 6.0\n",
        "gearctrl.simulation.closed_loop": "import scipy.linalg\nE = scipy.linalg.expm(A)\n",
        "gearctrl.simulation.simulator": "def _make_grid(starts):\n    return starts\n",
        "gearctrl.modal": "class _ExpTable:\n    pass\n",
    }
    bad = violations(second)
    assert len(bad) == 4, bad


# -- the parts against references -----------------------------------------------------
def test_cf4_is_fourth_order_on_a_time_varying_system():
    """CF4 on x' = A(t) x with a smooth A(t): the error falls 16-fold per halving
    against an adaptive solver at rtol 1e-12."""
    def a(t):
        return np.array([[0.0, 1.0], [-(4.0 + 2.0 * np.sin(3.0 * t)), -0.1]])

    ref = scipy.integrate.solve_ivp(lambda t, x: a(t) @ x, (0.0, 1.0), [1.0, 0.0],
                                    rtol=1e-12, atol=1e-14).y[:, -1]

    def cf4_run(n):
        h = 1.0 / n
        t0 = h * np.arange(n)
        ac1 = np.stack([a(t) for t in t0 + cf4.C1 * h])
        ac2 = np.stack([a(t) for t in t0 + cf4.C2 * h])
        x = np.array([1.0, 0.0])
        for e in cf4.step_maps(ac1, ac2, np.full(n, h), expm.expm):
            x = e @ x
        return np.abs(x - ref).max()

    e1, e2 = cf4_run(20), cf4_run(40)
    assert 13.0 < e1 / e2 < 19.0


def test_batched_exponential_against_scipy():
    rng = np.random.default_rng(1)
    # stable matrices (eigenvalues about -2 +- 1) at norms from 0.1 to 300: up to seven
    # squarings
    q = rng.normal(size=(7, 9, 9)) / 3.0 - 2.0 * np.eye(9)
    a = q * np.array([0.05, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0])[:, None, None]
    mine = expm.expm(a)
    for m, ref in zip(mine, (scipy.linalg.expm(x) for x in a), strict=True):
        # errors are relative to the squarings' intermediate sizes, not to a result that
        # has decayed far below 1 (the gearbox's own matrices: test_table_...)
        assert np.abs(m - ref).max() <= 1e-12 * max(1.0, np.abs(ref).max())


def test_table_interpolates_to_its_tolerance():
    box = gc.baseline()
    from gearctrl.simulation._engine.system import gearbox_block

    system = gearbox_block(box).vibration()
    table = expm.ExpTable(system.a0, system.a1, 2.5e-6, 2.0e8, 4.2e8)
    k = np.linspace(2.0e8, 4.2e8, 13)
    direct = expm.expm_balanced(2.5e-6 * (system.a0[None] + k[:, None, None] * system.a1[None]))
    scale = np.abs(direct).max(axis=(0, 1))
    assert np.max(np.abs(table(k) - direct).max(axis=(0, 1)) / scale) <= 1e-10


def test_pieces_of_a_recurring_length_come_from_a_table_as_exact_as_the_direct_ones():
    """Steps of the substep are the engine's step from its table: the block
    exponential computed directly, to the tables' tolerance. Twenty ramp parts of one
    other length (to rounding) take CF4 from a table of that length, two pieces of other
    lengths CF4 directly: the same CF4 step on the same mean and trend either way."""
    from gearctrl.simulation._engine import maps
    from gearctrl.simulation._engine.system import gearbox_block

    system = gearbox_block(gc.baseline()).vibration()
    a0, a1 = system.a0, system.a1
    tables = expm.Tables(a0, a1, (2.0e8, 4.2e8))
    rng = np.random.default_rng(2)
    h = 5e-6  # [s] the substep
    # the same length computed as differences of cut times: equal to ~1e-17 s
    ends = 0.0317 + 0.41e-6 * np.arange(21)
    tau = np.r_[np.diff(ends), 0.13e-6, 1.7e-6, h, h]
    assert np.unique(tau[:20]).size > 1  # not equal to the last bit
    kbar = rng.uniform(2.2e8, 4.0e8, tau.size)
    kdot = rng.uniform(-1e13, 1e13, tau.size)  # [N/m per s]: up to 5e7 N/m over a step
    out = maps._step_maps(a0, a1, tables, tau, kbar, kdot, h)
    d0, d1 = expm.dyson_terms(a0, a1, tau[22:], kbar[22:])
    linear = d0 + kdot[22:, None, None] * d1
    scale = np.abs(linear).max(axis=(0, 1))
    assert np.max(np.abs(out[22:] - linear).max(axis=(0, 1)) / scale) <= 1e-9
    # the other lengths: CF4 on the straight line of that mean and trend
    k1, k2 = kbar[:22] + np.outer([-1.0, 1.0], kdot[:22] * tau[:22]) * (cf4.C2 - 0.5)
    a_c1 = a0[None] + k1[:, None, None] * a1[None]
    a_c2 = a0[None] + k2[:, None, None] * a1[None]
    direct = cf4.step_maps(a_c1, a_c2, tau[:22], expm.expm_balanced)
    scale = np.abs(direct).max(axis=(0, 1))
    assert np.max(np.abs(out[:22] - direct).max(axis=(0, 1)) / scale) <= 1e-9
    # the lengths met once: direct, to the rounding of the batched exponential
    assert np.max(np.abs(out[20:22] - direct[20:]).max(axis=(0, 1)) / scale) <= 1e-12


def test_linear_step_is_more_accurate_than_cf4_on_the_stiff_gearbox():
    """One step of the engine (:mod:`.linear_step`) and one CF4 step against 2048 CF4
    substeps, on the baseline's matrices with a stiffness like a mesh curve's fifth
    harmonic (10 % of the mean at 2850 Hz). CF4's exponentials freeze the stiffness, so
    the stiff couplings lag the wrong equilibrium and its error stops falling (1.3e-6 at
    2 us); the step's exact first-order term follows them. Measured: 1.9e-5, 1.7e-6,
    1.1e-7, 8.5e-9 against CF4's 7.6e-5, 9.1e-6, 1.6e-6, 1.3e-6 at 16, 8, 4, 2 us."""
    from gearctrl.simulation._engine import linear_step
    from gearctrl.simulation._engine.system import gearbox_block

    system = gearbox_block(gc.baseline()).vibration()
    a0, a1 = system.a0, system.a1

    def k(s):
        return 3.3e8 * (1.0 + 0.1 * np.sin(2.0 * np.pi * 2850.0 * s + 0.3))

    def cf4_steps(h, n):
        t0 = np.arange(n) * h / n
        a_c1 = a0[None] + k(t0 + cf4.C1 * h / n)[:, None, None] * a1[None]
        a_c2 = a0[None] + k(t0 + cf4.C2 * h / n)[:, None, None] * a1[None]
        out = np.eye(a0.shape[0])
        for m in cf4.step_maps(a_c1, a_c2, np.full(n, h / n), expm.expm_balanced):
            out = m @ out
        return out

    errors, cf4_errors = [], []
    for h in (16e-6, 8e-6, 4e-6, 2e-6):
        ref = cf4_steps(h, 2048)
        scale = np.abs(ref).max(axis=0)
        kbar, kdot = linear_step.moments(k(linear_step.NODES * h), h)
        d0, d1 = expm.dyson_terms(a0, a1, np.array([h]), np.array([kbar]))
        errors.append((np.abs(d0[0] + kdot * d1[0] - ref).max(axis=0) / scale).max())
        cf4_errors.append((np.abs(cf4_steps(h, 1) - ref).max(axis=0) / scale).max())
    errors, cf4_errors = np.array(errors), np.array(cf4_errors)
    assert np.all(errors[:-1] / errors[1:] > 8.0), errors  # local order four or more
    assert np.all(errors < cf4_errors) and errors[-1] < 1e-8, (errors, cf4_errors)


def test_piece_rules():
    """The rules of the piece grid on one interval of 10 us with a 0.1 us tail."""
    cut = pieces.Cuts
    starts, step, tail = np.zeros(1), 10e-6, 0.1e-6

    # pieces of split intervals are at most PIECE_SHARE of the longest substep: 5 us
    longest = 5e-6 / pieces.PIECE_SHARE

    def grid(times, jumps):
        c = cut(np.zeros(len(times), dtype=int), np.array(times), np.array(jumps))
        return pieces.cut_intervals(starts, step, c, substeps=2, tail=tail,
                                    piece_step=longest)

    # a jump in the middle: CF4 pieces, then the tail at the end
    g = grid([4e-6], [True])
    # (4 us before it, 5.9 us after it in two substeps of at most 5 us)
    assert list(g.piece_kind) == [pieces.STEP, pieces.STEP, pieces.STEP, pieces.TAIL]
    assert math.isclose(g.piece_start[-1] + g.piece_length[-1], step)
    assert list(g.piece_at_cut) == [True, False, False, False]
    # rule 1: a kink is cut at like a jump, even within two tails of the end
    kink = grid([step - 0.15e-6], [False])
    assert kink.split[0] and list(kink.piece_kind) == [pieces.STEP, pieces.STEP, pieces.TAIL,
                                                       pieces.TAIL]
    # rules 3 and 4: a jump within two tails of the end: a short last piece of the
    # tail's kind, the piece before it ending on the jump with a tail of its own
    g = grid([step - 0.15e-6], [True])
    assert list(g.piece_kind) == [pieces.STEP, pieces.STEP, pieces.TAIL, pieces.TAIL]
    assert math.isclose(g.piece_length[-1], 0.15e-6)
    assert list(g.piece_at_cut) == [False, False, True, False]
    # lengths add up to the interval
    assert math.isclose(g.piece_length.sum(), step)
    # the step check's grid: every map of the tail's kind as two equal ones
    c = cut(np.zeros(1, dtype=int), np.array([step - 0.15e-6]), np.array([True]))
    two = pieces.cut_intervals(starts, step, c, substeps=2, tail=tail, piece_step=longest,
                               tail_split=2)
    assert list(two.piece_kind).count(pieces.TAIL) == 4
    assert math.isclose(two.piece_length.sum(), step)


def test_block_recursion_equals_a_plain_loop():
    rng = np.random.default_rng(3)
    maps = rng.normal(size=(37, 4, 4)) * 0.3
    gamma = rng.normal(size=(111, 4))
    z = rng.normal(size=4)
    index = np.arange(111) % 37
    out = Blocks(MapSet(maps, [], 1), index).fill(z[None, :, None], gamma)[0, :, :, 0]
    ref = [z]
    for j in range(111):
        ref.append(maps[index[j]] @ ref[-1] + gamma[j])
    assert np.allclose(out, np.array(ref), rtol=1e-12, atol=1e-12)


def test_nominal_schedule_cuts_at_every_jump_of_a_batch():
    box = gc.baseline()
    curves = [gc.mesh_stiffness(box.pair), gc.mesh_stiffness(box.pair, crack=gc.Crack(1e-3))]
    sched = schedule.Nominal(curves, box.input_speed)
    period = 1.0 / box.input_speed
    c = sched.cuts(np.zeros(1), period * (1 - 1e-12))
    angles = 2 * np.pi * box.input_speed * c.time
    expect = np.union1d(curves[0].breakpoints, curves[1].breakpoints)
    assert np.allclose(np.sort(angles[c.jump]), expect[expect > 0], atol=1e-9)


@pytest.mark.parametrize("law", sorted(gc.simulation.MESH_ANGLE_LAWS))
def test_every_law_is_one_table_entry(law):
    """GearboxLTV and the loop read the same table: each law gives the stiffness of a
    system and solves its loops."""
    box = gc.baseline()
    mesh = gc.mesh_stiffness(box.pair)
    sys = box.ltv(mesh, mesh_angle=law)
    entry = gc.simulation.MESH_ANGLE_LAWS[law]
    assert sys.law is entry
    x = np.zeros(12)
    x[2] = 0.3
    t = 0.3 / (2 * np.pi * box.input_speed)
    assert float(sys.stiffness(t, x)) == pytest.approx(float(mesh(0.3)), rel=1e-12)


def _smooth_sampled_curve(box: gc.Gearbox) -> gc.MeshStiffness:
    """The baseline curve's mean and first five mesh harmonics, sampled at 4096 points:
    smooth, but the interpolant bends at every sample."""
    healthy = gc.mesh_stiffness(box.pair)
    a = np.linspace(0.0, 2 * np.pi, 4096, endpoint=False)
    spectrum = np.fft.rfft(healthy(a))
    keep = np.zeros(spectrum.size, bool)
    keep[: 5 * 19 + 1 : 19] = True
    return gc.MeshStiffness.from_samples(a, np.fft.irfft(np.where(keep, spectrum, 0), a.size),
                                         n_pinion=19)


def test_a_curve_of_the_energy_method_is_stepped_by_its_moments(monkeypatch):
    """An energy-method curve bends a little at each of its 4096 samples (2e-5 of its
    mean per sample spacing): its steps take its exact mean and trend too, and their
    error against substeps 16 times shorter is measured 5.8e-8 at 5 us on a steady
    revolution of the through-depth crack (4.7e-7 with the point values of 0.6.0). A
    curve that never bends keeps point values, which are exact for it."""
    from gearctrl.simulation._engine import step_rule

    box = gc.baseline()
    cracked = gc.mesh_stiffness(box.pair, crack=gc.Crack.from_fraction(box.pair, 1.0))
    a = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    flat = gc.MeshStiffness.from_samples(a, np.full(a.size, 3e8), n_pinion=19)
    assert schedule.Nominal([cracked, flat], box.input_speed).by_moments.tolist() == [
        True, False]
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", 5e-6)
    kwargs = dict(revolutions=1, fs=50e3, step_check=False)
    res = gc.simulate(box, cracked, **kwargs)
    ref = gc.simulate(box, cracked, max_substep=5e-6 / 16, **kwargs)
    rows = [i for i, name in enumerate(res.output_labels) if name.endswith("_ddot")]
    error = (np.abs(res.outputs[rows] - ref.outputs[rows]).max(axis=1)
             / np.abs(ref.outputs[rows]).max(axis=1)).max()
    assert float(error) <= 1.5e-7, float(error)


def test_a_curve_from_samples_is_stepped_across_its_kinks_at_fourth_order():
    """At constant speed a CF4 step takes its node values from the curve's exact mean
    and trend over the step (MeshStiffness.interval_moments), so the kinks of a curve
    from samples are not cut at and cost no order: from 2.5 to 1.25 us the error of
    y1_ddot falls 16-fold (measured 7.9e-6 -> 5.0e-7 of its maximum). With point values
    at the nodes and no cuts it fell fourfold, from 2.1e-4; with a cut at every kink
    (up to 0.4.1) each record cost twenty times as much. The kinks within two stiff
    tails of a sample are still cut at (the tail's map would cross them)."""
    box = gc.baseline()
    curve = _smooth_sampled_curve(box)
    sched = schedule.Nominal([curve], box.input_speed)
    assert sched.by_moments.tolist() == [True]
    # no jump, no steep ramp: its sharp kinks (most samples) are soft cuts, cut at only
    # just before a sample
    assert sched.breaks.size > 3000 and np.all(sched.kind == 2)

    def y1_ddot(h):
        res = gc.simulate(box, curve, duration=0.02, outputs="y1_ddot", max_substep=h,
                          step_check=False)
        return res.outputs

    ref = y1_ddot(0.3125e-6)
    scale = np.max(np.abs(ref))
    coarse, fine = (np.max(np.abs(y1_ddot(h) - ref)) / scale for h in (2.5e-6, 1.25e-6))
    assert fine < 1e-6
    assert coarse / fine > 10  # fourth order: 16
