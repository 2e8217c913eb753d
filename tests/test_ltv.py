"""Tests of gearctrl.simulation: the LTV system and the exact constant-speed simulator.

Known answers: constant stiffness equals ``control.forced_response`` of the frozen
StateSpace; a cracked mesh equals a tight stiff ``solve_ivp`` reference on the full
12-state model; ``ct.input_output_response`` on the LTV system equals ``simulate``; the
steady state repeats revolution after revolution.
"""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
import scipy.integrate
from hypothesis import given, settings
from hypothesis import strategies as st

import gearctrl.simulation.simulator as ltv
from gearctrl.gearbox import OUTPUT_NAMES, STATE_NAMES
from gearctrl.mesh import Crack, MeshStiffness, mesh_stiffness
from gearctrl.presets import baseline
from gearctrl.simulation import GearboxLTV, simulate, simulate_batch

FS = 50e3


@pytest.fixture(scope="module")
def cracked(box):
    # half the centre-line depth here (the shared fixture has the full depth)
    return mesh_stiffness(box.pair, crack=Crack.from_fraction(box.pair, 0.5))


@pytest.fixture(scope="module")
def healthy(box):
    return mesh_stiffness(box.pair)


def constant_mesh(k: float, n_pinion: int = 19) -> MeshStiffness:
    theta = np.linspace(0.0, 2.0 * np.pi, 64, endpoint=False)
    return MeshStiffness.from_samples(theta, np.full(theta.size, k), n_pinion=n_pinion)


def operating_inputs(box, n):
    u = np.array([box.motor_torque, box.resolved_load_torque, 0.0, 0.0])
    return np.repeat(u[:, None], n, axis=1)


def out(res, name, trace=None):
    i = res.output_labels.index(name)
    return res.outputs[i] if trace is None else res.outputs[i, trace]


def reference(box, mesh, x0, t_eval, *, rtol=1e-10, atol=1e-14):
    """Full 12-state stiff reference (LSODA, analytic Jacobian), outputs (19, n).

    Restarted at every stiffness jump (breakpoint) and kink (sample angle of the
    piecewise-linear curve), so the integrator never steps across a non-smooth point.
    """
    sys = GearboxLTV(box, mesh)
    f = box.input_speed
    end = t_eval[-1]
    angles = np.union1d(mesh.breakpoints, mesh.angle) / (2.0 * np.pi)
    revs = np.arange(int(np.ceil(end * f)) + 1)
    cuts = ((angles[None, :] + revs[:, None]).ravel()) / f
    cuts = np.sort(cuts[(cuts > 0.0) & (cuts < end)])
    edges = np.concatenate([[0.0], cuts, [end]])
    bu = sys.affine_matrices().b @ operating_inputs(box, 1)[:, 0]

    def fun(t, x):
        return sys.state_matrix(t) @ x + bu

    def jac(t, x):
        return sys.state_matrix(t)

    states = np.empty((12, t_eval.size))
    x = np.asarray(x0, float)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        sel = (t_eval >= a) & (t_eval < b)
        sol = scipy.integrate.solve_ivp(
            fun,
            (a, b),
            x,
            method="LSODA",
            jac=jac,
            rtol=rtol,
            atol=atol,
            t_eval=np.append(t_eval[sel], b),
        )
        assert sol.success, sol.message
        states[:, sel] = sol.y[:, :-1]
        x = sol.y[:, -1]
    states[:, -1] = x
    k = np.asarray(sys.stiffness(t_eval))
    u = operating_inputs(box, t_eval.size)
    m = sys.affine_matrices()
    return m.c0 @ states + k * (m.c1 @ states) + m.d @ u


def check_against_reference(box, mesh, n):
    """Errors of y1 (/ its peak-to-peak) and y1_ddot (/ its max) over n samples."""
    start = simulate(box, mesh, duration=n / FS)  # steady state: a realistic window
    x0 = start.states[:, 0]
    res = simulate(box, mesh, duration=n / FS, steady_state=False, initial_state=x0)
    ref = reference(box, mesh, x0, res.time)
    y1, a1 = ref[OUTPUT_NAMES.index("y1")], ref[OUTPUT_NAMES.index("y1_ddot")]
    err_y = np.abs(out(res, "y1") - y1).max() / np.ptp(y1)
    err_a = np.abs(out(res, "y1_ddot") - a1).max() / np.abs(a1).max()
    return err_y, err_a


# -- the LTV system -------------------------------------------------------------------
def test_ltv_signals_match_statespace(box, cracked):
    sys = box.ltv(cracked, name="gb")
    frozen = box.statespace(3e8)
    assert isinstance(sys, ct.NonlinearIOSystem)
    assert isinstance(sys, GearboxLTV)
    assert sys.name == "gb"
    assert sys.state_labels == frozen.state_labels == list(STATE_NAMES)
    assert sys.input_labels == frozen.input_labels
    assert sys.output_labels == frozen.output_labels


def test_ltv_at_is_frozen_statespace(box, cracked):
    sys = box.ltv(cracked)
    t = 0.3 / box.mesh_frequency
    k = float(cracked(2.0 * np.pi * box.input_speed * t))
    frozen, expect = sys.at(t), box.statespace(k)
    assert isinstance(frozen, ct.StateSpace)
    for a, b in zip(
        (frozen.A, frozen.B, frozen.C, frozen.D),
        (expect.A, expect.B, expect.C, expect.D),
        strict=True,
    ):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)
    # update and output functions are the frozen system at every instant
    rng = np.random.default_rng(1)
    x, u = rng.standard_normal(12), rng.standard_normal(4)
    np.testing.assert_allclose(sys._rhs(t, x, u), expect.A @ x + expect.B @ u, rtol=1e-12)
    np.testing.assert_allclose(
        sys._out(t, x, u), expect.C @ x + expect.D @ u, rtol=1e-12, atol=1e-9
    )


def test_ltv_interconnects(box, cracked):
    # a bearing force proportional to y1 (a stiffer bearing), closed through interconnect
    sys = box.ltv(cracked, name="gearbox")
    spring = ct.ss([], [], [], [[-1e6]], inputs="y1", outputs="F1", name="spring")
    loop = ct.interconnect(
        [sys, spring],
        inplist=["gearbox.M1", "gearbox.M2", "gearbox.F2"],
        inputs=["M1", "M2", "F2"],
        outlist=["gearbox.y1"],
        outputs=["y1"],
        check_unused=False,
    )
    assert loop.nstates == 12 and loop.ninputs == 3


def test_input_output_response_agrees_with_simulate(box, cracked):
    n = 40  # 0.8 ms: python-control's solvers are slow on this stiff system
    res = simulate(box, cracked, duration=n / FS)
    sys = box.ltv(cracked)
    # the LTV states are the full coordinates: add the rigid rotation at constant speed
    x0 = res.states[:, 0].copy()
    x0[6:] += 2.0 * np.pi * box.input_speed * box.rigid_body_mode
    ref = ct.input_output_response(
        sys,
        res.time,
        operating_inputs(box, n),
        x0,
        solve_ivp_method="LSODA",
        solve_ivp_kwargs={"jac": lambda t, x: sys.state_matrix(t), "rtol": 1e-9, "atol": 1e-14},
    )
    # to the accuracy of the two solvers (python-control's at rtol 1e-9)
    for name, tol in (("y1", 1e-5), ("y2", 1e-5), ("delta", 1e-5), ("y1_ddot", 1e-4)):
        expect = out(ref, name)
        scale = np.ptp(expect) if tol == 1e-5 else np.abs(expect).max()
        assert np.abs(out(res, name) - expect).max() < tol * scale, name


# -- simulate: known answers ----------------------------------------------------------
def test_constant_stiffness_equals_forced_response(box):
    k = 3.1e8
    mesh = constant_mesh(k)
    n = 300
    rng = np.random.default_rng(0)
    # a deflected, moving start including a rigid rotation (which simulate removes)
    x0 = np.concatenate([1e-6 * rng.standard_normal(6), 1e-3 * rng.standard_normal(6)])
    x0[:6] += 0.2 * box.rigid_body_mode
    x0[6:] += 2.0 * np.pi * box.input_speed * box.rigid_body_mode
    res = simulate(box, mesh, duration=n / FS, steady_state=False, initial_state=x0)
    ref = ct.forced_response(box.statespace(k), res.time, operating_inputs(box, n), x0)
    # rigid part of the reference, rho = r^T M q / r^T M r, removed from the angles
    r, mass = box.rigid_body_mode, box.mass_matrix()
    rho = (r @ mass @ ref.states[:6]) / (r @ mass @ r)
    rho_dot = (r @ mass @ ref.states[6:]) / (r @ mass @ r)
    for i, name in enumerate(OUTPUT_NAMES):
        expect = ref.outputs[i].copy()
        if i < 6:
            expect -= r[i] * rho
        elif i < 12:
            expect -= r[i - 6] * rho_dot
        # both are exact for constant stiffness; the reference's angles lose digits
        # to the removed rotation (~1 rad against ~1e-6 rad of vibration)
        tol = 1e-6 if name.startswith("theta") else 1e-8
        scale = np.abs(expect).max()
        np.testing.assert_allclose(out(res, name), expect, rtol=0, atol=tol * scale, err_msg=name)


def test_cracked_window_matches_stiff_reference_fast(box, cracked):
    # 60 samples = 0.7 mesh period from the cracked tooth's entry at t = 0
    err_y, err_a = check_against_reference(box, cracked, 60)
    assert err_y < 1e-5
    assert err_a < 1e-3


@pytest.mark.slow
def test_cracked_window_matches_stiff_reference(box, cracked):
    # 400 samples = 4.6 mesh periods: the cracked tooth's whole engagement and beyond
    err_y, err_a = check_against_reference(box, cracked, 400)
    assert err_y < 1e-5
    assert err_a < 1e-3


def test_steady_state_repeats_every_revolution(box, cracked):
    fs = 60e3  # 2000 samples per revolution
    res = simulate(box, cracked, revolutions=3, fs=fs)
    y = res.outputs.reshape(res.outputs.shape[0], 3, 2000)
    scale = np.ptp(res.outputs, axis=1)[:, None]
    assert np.all(np.abs(y[:, 1] - y[:, 0]) <= 1e-12 * scale)
    # and it is the fixed point of the transient simulation (nothing to discard)
    again = simulate(
        box, cracked, revolutions=3, fs=fs, steady_state=False, initial_state=res.states[:, 0]
    )
    for name in ("y1", "y2", "delta", "y1_ddot", "theta1_ddot"):
        ptp = np.ptp(out(res, name))
        assert np.abs(out(again, name) - out(res, name)).max() < 1e-6 * ptp, name


def test_steady_state_at_fractional_samples_per_revolution(box, cracked):
    # 50 kHz / 30 Hz = 5000/3 samples per revolution: the grid repeats every 3 revolutions
    res = simulate(box, cracked, duration=0.2, outputs=["y1", "y1_ddot"])
    assert res.outputs.shape == (2, 10000)
    np.testing.assert_array_equal(res.outputs[:, 5000:], res.outputs[:, :5000])
    # the revolution-periodic response sampled at another phase: compare with 60 kHz
    other = simulate(box, cracked, revolutions=1, fs=150e3, outputs=["y1"])
    # 150 kHz samples every third one coincide with the 50 kHz grid
    np.testing.assert_allclose(
        res.outputs[0, :1667],
        other.outputs[::3][:1667],  # one output: squeezed to (n,)
        rtol=0,
        atol=1e-5 * np.ptp(res.outputs[0]),
    )


def test_chunked_path_matches_periodic_path(box, cracked, monkeypatch):
    res = simulate(box, cracked, duration=0.05, outputs=["y1", "y1_ddot", "delta"])
    trans = simulate(
        box, cracked, duration=0.05, outputs=["y1", "y1_ddot", "delta"], steady_state=False
    )
    monkeypatch.setattr(ltv, "MAX_PERIOD_MAPS", 0)  # as if the grid never repeated
    monkeypatch.setattr(ltv, "CHUNK", 700)  # several chunks
    res2 = simulate(box, cracked, duration=0.05, outputs=["y1", "y1_ddot", "delta"])
    trans2 = simulate(
        box, cracked, duration=0.05, outputs=["y1", "y1_ddot", "delta"], steady_state=False
    )
    scale = np.ptp(res.outputs, axis=1)[:, None]
    # steady states from different monodromy grids agree to the discretisation error
    assert np.all(np.abs(res2.outputs - res.outputs) < 1e-5 * scale)
    # the same transient, sample maps in chunks: equal to round-off
    size = np.abs(trans.outputs).max(axis=1)[:, None]
    assert np.all(np.abs(trans2.outputs - trans.outputs) < 1e-9 * size)


def test_irrational_speed_runs(box, cracked):
    slow = box.replace(input_speed=29.97)  # fs / input_speed has a huge denominator
    res = simulate(slow, cracked, revolutions=2, outputs=["y1"])
    assert res.outputs.shape == (round(2 / 29.97 * FS),)
    assert np.all(np.isfinite(res.outputs))


def test_outputs_selection_and_labels(box, cracked):
    res = simulate(box, cracked, revolutions=0.1, outputs=["delta", "y1_ddot"])
    assert res.output_labels == ["delta", "y1_ddot"]
    assert res.input_labels == ["M1", "M2", "F1", "F2"]
    assert res.state_labels == list(STATE_NAMES)
    full = simulate(box, cracked, revolutions=0.1)
    np.testing.assert_array_equal(res.outputs[0], out(full, "delta"))
    bare = simulate(box, cracked, revolutions=0.1, outputs="y1", return_states=False)
    assert bare.states.shape == (0, bare.time.size)
    np.testing.assert_allclose(res.inputs[:2, 0], [box.motor_torque, box.balanced_load_torque])


def test_no_drift_and_static_deflection(box, healthy):
    res = simulate(box, healthy, revolutions=2, outputs=["theta1", "theta1_dot", "delta"])
    # vibration angles exclude the rigid rotation: bounded, zero-mean velocity
    assert np.abs(out(res, "theta1")).max() < 1e-2
    assert abs(out(res, "theta1_dot").mean()) < 1e-3 * np.abs(out(res, "theta1_dot")).max()
    # the teeth carry the static mesh force M1 / R_b1 on average
    force = healthy.at_time(res.time, box.input_speed) * out(res, "delta")
    assert force.mean() == pytest.approx(box.static_mesh_force, rel=2e-3)


def test_deeper_crack_larger_vibration(box, healthy):
    meshes = [healthy] + [
        mesh_stiffness(box.pair, crack=Crack.from_fraction(box.pair, f)) for f in (0.5, 1.0)
    ]
    res = simulate_batch(box, meshes, revolutions=1, outputs="y1")
    ptp = np.ptp(res.outputs, axis=-1)  # [m] softer tooth, larger deflection swing
    assert ptp[0] < ptp[1] < ptp[2]
    assert res.states.shape == (0, 3, res.time.size)


# -- batch ------------------------------------------------------------------------------
def test_batch_equals_single_runs(box, healthy, cracked):
    deep = mesh_stiffness(box.pair, crack=Crack.from_fraction(box.pair, 1.0))
    meshes = [healthy, cracked, deep]
    kwargs = dict(duration=0.04, outputs=["y1", "y1_ddot", "theta2", "delta"])
    batch = simulate_batch(box, meshes, return_states=True, **kwargs)
    assert batch.outputs.shape == (4, 3, 2000)
    assert batch.states.shape == (12, 3, 2000)
    assert batch.ntraces == 3
    assert batch.trace_labels[0] == "mesh 0" and "crack" in batch.trace_labels[2]
    tol = np.array([1e-9, 1e-9, 1e-5, 1e-9])[:, None]  # y1, y1_ddot, theta2, delta
    for i, mesh in enumerate(meshes):
        single = simulate(box, mesh, **kwargs)
        # equal to round-off (the exponential tables span the batch's stiffness range);
        # the static twist theta2 hangs on two modes of rate 0.088 1/s, whose steady
        # state amplifies round-off by about 1e4
        scale = np.abs(single.outputs).max(axis=1)[:, None] * tol
        assert np.all(np.abs(batch.outputs[:, i] - single.outputs) <= scale)
    trans = simulate_batch(box, meshes, steady_state=False, **kwargs)
    single = simulate(box, deep, steady_state=False, **kwargs)
    scale = np.abs(single.outputs).max(axis=1)[:, None] * tol
    assert np.all(np.abs(trans.outputs[:, 2] - single.outputs) <= scale)


def test_batch_of_curves_from_samples_equals_single_runs(box, healthy, cracked):
    """Curves from samples are stepped by their moments, each case its own mean and
    trend over each step. Two smooth curves on one grid (one 5 % stiffer: the same
    cuts) batch to their single runs within the exponential tables' rounding (measured
    3.6e-10 and 1.2e-9 of y1_ddot's maximum); a smooth curve batched with an
    energy-method one, which adds its tooth entries as cuts, stays within the records'
    step error of its single run (at 0.5 us substeps)."""
    a = np.linspace(0.0, 2 * np.pi, 1024, endpoint=False)
    values = healthy.mean * (1 + 0.1 * np.cos(19 * a) + 0.02 * np.cos(38 * a + 0.4))
    smooth = MeshStiffness.from_samples(a, values, n_pinion=19)
    stiffer = MeshStiffness.from_samples(a, 1.05 * values, n_pinion=19)
    for group, tol, substep in (([smooth, stiffer], 1e-8, None), ([smooth, cracked], 1e-6,
                                                                    0.5e-6)):
        kwargs = dict(duration=0.02, outputs=["y1", "y1_ddot"], step_check=False,
                      max_substep=substep)
        batch = simulate_batch(box, group, **kwargs)
        for i, mesh in enumerate(group):
            single = simulate(box, mesh, **kwargs)
            scale = np.abs(single.outputs).max(axis=1)[:, None]
            assert np.all(np.abs(batch.outputs[:, i] - single.outputs) <= tol * scale), i


# -- bad input ------------------------------------------------------------------------------
def test_fs_too_low_for_mesh_period(box, cracked):
    with pytest.raises(ValueError, match=r"fs=3000 Hz is too low.*fs >= 5700 Hz"):
        simulate(box, cracked, revolutions=1, fs=3000.0)


def test_fs_too_low_for_natural_frequency(box):
    slow = box.replace(input_speed=1.0)  # mesh period no longer the limit
    mesh = mesh_stiffness(slow.pair)
    match = r"too low.*oscillatory natural frequency, 2\d{3}\.\d+ Hz"
    with pytest.raises(ValueError, match=match):
        simulate(slow, mesh, revolutions=0.1, fs=500.0)


@pytest.mark.parametrize("duration", [0.0, -0.1])
def test_non_positive_duration(box, cracked, duration):
    with pytest.raises(ValueError, match="duration must be > 0"):
        simulate(box, cracked, duration=duration)


def test_non_positive_revolutions(box, cracked):
    with pytest.raises(ValueError, match="revolutions must be > 0"):
        simulate(box, cracked, revolutions=0)


@pytest.mark.parametrize("kwargs", [{}, {"duration": 0.1, "revolutions": 1}])
def test_duration_xor_revolutions(box, cracked, kwargs):
    with pytest.raises(ValueError, match="exactly one of duration"):
        simulate(box, cracked, **kwargs)


def test_non_finite_initial_state(box, cracked):
    x0 = np.zeros(12)
    x0[3] = np.nan
    with pytest.raises(ValueError, match="initial_state contains NaN"):
        simulate(box, cracked, duration=0.01, steady_state=False, initial_state=x0)


def test_initial_state_shape_and_steady_state(box, cracked):
    with pytest.raises(ValueError, match="initial_state must have 12 entries"):
        simulate(box, cracked, duration=0.01, steady_state=False, initial_state=np.zeros(6))
    with pytest.raises(ValueError, match="initial_state applies to transients only"):
        simulate(box, cracked, duration=0.01, initial_state=np.zeros(12))


def test_mesh_for_another_pinion(box):
    with pytest.raises(ValueError, match="n_pinion=20 .* pinion has 19 teeth"):
        simulate(box, constant_mesh(3e8, n_pinion=20), duration=0.01)
    with pytest.raises(ValueError, match="n_pinion=20"):
        GearboxLTV(box, constant_mesh(3e8, n_pinion=20))


def test_unbalanced_torques(box, cracked):
    unbalanced = box.replace(load_torque=48.8)
    with pytest.raises(ValueError, match=r"balanced torques.*load torque 30\.06\d* N m"):
        simulate(unbalanced, cracked, duration=0.01)


def test_bad_types_and_names(box, cracked):
    with pytest.raises(TypeError, match="mesh must be a gearctrl.mesh.MeshStiffness"):
        simulate(box, lambda theta: 3e8, duration=0.01)
    with pytest.raises(TypeError, match="gearbox must be a Gearbox"):
        simulate("box", cracked, duration=0.01)
    with pytest.raises(ValueError, match="unknown output 'y3'"):
        simulate(box, cracked, duration=0.01, outputs=["y1", "y3"])
    with pytest.raises(ValueError, match="at least one MeshStiffness"):
        simulate_batch(box, [], duration=0.01)


# -- properties (hypothesis) ---------------------------------------------------------------
_BOX = baseline()
_CRACKED = mesh_stiffness(_BOX.pair, crack=Crack.from_fraction(_BOX.pair, 0.5), n_points=608)
_FS = 40 * _BOX.mesh_frequency  # [Hz] 40 samples per mesh period


@settings(max_examples=8, deadline=None)
@given(scale=st.floats(0.05, 20.0))
def test_steady_response_is_linear_in_the_torque(scale):
    # the gearbox is linear in its state for a given k(t): the periodic response to the
    # torque a M1 (with its balancing load torque) is a times the response to M1
    outputs = ["y1", "delta", "y1_ddot"]
    ref = simulate(_BOX, _CRACKED, revolutions=1, fs=_FS, outputs=outputs).outputs
    box = _BOX.replace(motor_torque=scale * _BOX.motor_torque, load_torque=None)
    res = simulate(box, _CRACKED, revolutions=1, fs=_FS, outputs=outputs).outputs
    np.testing.assert_allclose(res, scale * ref, rtol=1e-8, atol=1e-12 * np.abs(ref).max())


@settings(max_examples=3, deadline=None)
@given(
    a=st.lists(st.floats(-1e-6, 1e-6), min_size=6, max_size=6),
    b=st.lists(st.floats(-1e-6, 1e-6), min_size=6, max_size=6),
)
def test_transients_superpose(a, b):
    # y(x_a + x_b) = y(x_a) + y(x_b) - y(0): the forced part enters once
    def run(x0):
        x = np.concatenate([x0, np.zeros(6)])
        return simulate(_BOX, _CRACKED, duration=2e-3, fs=_FS, outputs=["y1", "delta"],
                        steady_state=False, initial_state=x).outputs
    xa, xb = np.array(a), np.array(b)
    lhs = run(xa + xb)
    rhs = run(xa) + run(xb) - run(np.zeros(6))
    np.testing.assert_allclose(lhs, rhs, rtol=1e-7, atol=1e-9 * max(np.abs(lhs).max(), 1e-12))


def test_static_deflection_does_not_move_at_constant_stiffness(box):
    """At constant stiffness the periodic state is the static deflection itself. The
    fixed point of the revolution map amplifies the error of its forcing about 340-fold
    along the couplings' slow twist mode (multiplier 0.997 per revolution); stepping the
    deviation from the static state keeps that error off it (it moved by 1.1e-9 of y1
    over a revolution when the maps carried the whole static twist)."""
    res = simulate(box, constant_mesh(3.5e8), revolutions=1, outputs=["y1", "delta"])
    for row in res.outputs:
        assert np.ptp(row) <= 1e-12 * np.max(np.abs(row))
