"""gc.input_output_response: exact closed loops and changing speed, against references of
another kind (the constant-speed simulator, a stiff implicit ODE solver, python-control's
own interconnection algebra)."""

import warnings

import control as ct
import numpy as np
import pytest

import gearctrl as gc

FS = 50e3  # [Hz]


def _pi_parts(box):
    r = box.rigid_body_mode
    inertia = r @ box.mass_matrix() @ r  # [kg m^2] reflected to the pinion shaft
    wc = 50.0  # [rad/s] crossover
    kp = inertia * wc
    ki = kp * wc / 5
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    error = ct.summing_junction(inputs=["w_ref", "-theta_m_dot"], output="e", name="error")
    return pi, error, kp, ki


def _operating_state(box, mesh):
    """The constant-speed periodic state at t = 0, rigid rotation included."""
    steady = gc.simulate(box, mesh, revolutions=1, fs=FS)
    w1 = 2 * np.pi * box.input_speed
    x0 = steady.states[:, 0].copy()
    x0[6:] += w1 * box.rigid_body_mode
    return steady, x0


def _reference(sys, t, u, x0, jac):
    """python-control's own simulation: Radau at rtol 1e-10 with the analytic Jacobian."""
    res = ct.input_output_response(sys, t, u, x0, solve_ivp_method="Radau",
                                   solve_ivp_kwargs={"jac": jac, "rtol": 1e-10,
                                                     "atol": 1e-14})
    assert res.success
    return np.atleast_2d(res.outputs)


@pytest.mark.parametrize("revolutions", [1, 6])
def test_open_loop_equals_simulate(box, cracked, revolutions):
    """Two exact discretisations of one system agree: measured 3.1e-13 (y1) to 3.6e-10
    (theta_m_ddot) of each maximum over one revolution, 4.9e-13 to 1.4e-9
    (theta_m_ddot; all but the two shaft accelerations below 2e-11) over six, where
    both reuse the maps of one revolution of intervals a third of a sample long
    (50 kHz at 30 Hz: 3 revolutions every 5000 samples). Before the exponentials
    squared their increment (test_free_rotation_keeps_its_speed) it was 1.6e-11 to
    2.2e-9 (y2_dot). Both step the
    deviation from the static deflection; before they did, the slow twist mode
    (-0.088 1/s) integrated the rounding of the static twist in their forcing, and they
    agreed to 1.2e-9 to 8.5e-9. What is left is the rounding of the double-precision
    exponentials of the stiff matrices: with 32-digit ones (mpmath, 125 s) in both,
    the two agree to 1.6e-13 (y1) to 6.6e-12 (y2_dot)."""
    steady = gc.simulate(box, cracked, revolutions=revolutions, fs=FS)
    w1 = 2 * np.pi * box.input_speed
    x0 = steady.states[:, 0].copy()
    x0[6:] += w1 * box.rigid_body_mode
    sys = box.ltv(cracked)
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    res = gc.input_output_response(sys, steady.time, u, x0)
    for name in ("y1", "y2_dot", "delta", "y1_ddot", "theta1_ddot", "theta_m_ddot"):
        a = steady.outputs[steady.output_labels.index(name)]
        b = res.outputs[res.output_labels.index(name)]
        # the shaft accelerations are a 1.4e9 1/s damping rate times a tiny relative
        # velocity, which amplifies the rounding; the rest is 100 times closer
        bound = 5e-9 if name in ("theta1_ddot", "theta_m_ddot") else 1e-10
        assert np.max(np.abs(a - b)) <= bound * np.max(np.abs(a)), name


@pytest.mark.slow
def test_pi_loop_matches_stiff_solver(box, cracked):
    pi, error, kp, ki = _pi_parts(box)
    ltv = box.ltv(cracked)
    loop = ct.interconnect([ltv, pi, error], inputs=["w_ref", "M2"],
                           outputs=["theta_m_dot", "y1_ddot", "M1", "delta"],
                           check_unused=False, name="loop")
    _, x_box = _operating_state(box, cracked)
    x0 = np.concatenate([x_box, [box.motor_torque / ki]])
    t = np.arange(60) / FS  # 1.2 ms: the cracked tooth's entry and a jump inside
    w1 = 2 * np.pi * box.input_speed
    # a speed reference that ramps, so the linear input interpolation is exercised
    u = np.vstack([w1 * (1 + 0.05 * t / t[-1]), np.full(t.size, box.resolved_load_torque)])
    res = gc.input_output_response(loop, t, u, x0)
    b_m1 = box.first_order_matrices()[1][:, gc.INPUT_NAMES.index("M1")]
    i_w = gc.STATE_NAMES.index("theta_m_dot")

    def jac(tt, x):
        out = np.zeros((13, 13))
        out[:12, :12] = ltv.state_matrix(tt)
        out[:12, i_w] -= kp * b_m1
        out[:12, 12] = ki * b_m1
        out[12, i_w] = -1.0
        return out

    ref = _reference(loop, t, u, x0, jac)
    i = res.output_labels.index("y1_ddot")
    assert np.max(np.abs(res.outputs[i] - ref[i])) <= 1e-6 * np.max(np.abs(ref[i]))
    for j in range(len(res.output_labels)):
        assert np.max(np.abs(res.outputs[j] - ref[j])) <= 1e-6 * np.max(np.abs(ref[j]))


@pytest.mark.slow
def test_pinion_run_up_matches_stiff_solver(box, cracked):
    """A hard torque ramp: 20 % more speed within 3 ms, meshing at the true angle."""
    ltv = box.ltv(cracked, mesh_angle="pinion")
    _, x0 = _operating_state(box, cracked)
    t = np.arange(151) / FS  # 3 ms
    w1 = 2 * np.pi * box.input_speed
    r = box.rigid_body_mode
    inertia = r @ box.mass_matrix() @ r
    extra = inertia * 0.2 * w1 / t[-1]  # [N m] accelerates the train by 20 % in 3 ms
    u = np.vstack([box.motor_torque + extra * np.minimum(1.0, 2 * t / t[-1]),
                   np.full(t.size, box.resolved_load_torque), 0 * t, 0 * t])
    res = gc.input_output_response(ltv, t, u, x0, return_states=True)
    assert "converged" in res.message
    speed = res.outputs[res.output_labels.index("theta1_dot")]
    assert speed[-1] / w1 > 1.15  # the speed really changes
    ref = _reference(ltv, t, u, x0, lambda tt, x: ltv.state_matrix(tt, x))
    # the step rule's 4 us (a fixed angle at the 36 Hz reached): the check's estimate
    # 5.4e-7 (up to 0.4.2, CF4 left 1.2e-6 there and the check reran at 2.9 us)
    estimate = float(res.message.split("change the accelerations by ")[1].split()[0])
    assert estimate <= 1e-6
    for name in ("y1_ddot", "delta", "theta1_dot", "y1"):
        i = res.output_labels.index(name)
        assert np.max(np.abs(res.outputs[i] - ref[i])) <= 1e-6 * np.max(np.abs(ref[i])), name
    # at the nominal angle the same run is measurably wrong (the mesh lags the pinion),
    # and says so
    with pytest.warns(gc.MeshAngleWarning, match="15.3 % off"):
        nominal = gc.input_output_response(box.ltv(cracked), t, u, x0)
    i = res.output_labels.index("y1_ddot")
    assert np.max(np.abs(nominal.outputs[i] - ref[i])) > 1e-2 * np.max(np.abs(ref[i]))


def test_closed_matrices_match_python_control(box, cracked):
    """The loop's affine form, frozen at one k, equals ct.interconnect of the frozen plant."""
    pi, error, _, _ = _pi_parts(box)
    ltv = box.ltv(cracked)
    k = 3.2e8  # [N/m]
    frozen = box.statespace(k)
    names = dict(inputs=["w_ref", "M2"], outputs=["theta_m_dot", "y1_ddot"],
                 check_unused=False)
    loop = ct.interconnect([ltv, pi, error], name="loop", **names)
    ref = ct.interconnect([frozen, pi, error], name="ref", **names)
    # the same response of a constant-stiffness mesh: k for every angle
    const = gc.MeshStiffness.from_samples(np.linspace(0, 2 * np.pi, 64, endpoint=False),
                                          np.full(64, k), n_pinion=box.pair.n_pinion)
    t = np.arange(400) / FS
    u = np.vstack([np.full(t.size, 10.0), np.zeros(t.size)])
    res = gc.input_output_response(ct.interconnect(
        [box.ltv(const), pi, error], name="c", **names), t, u)
    lin = ct.forced_response(ref, t, u)
    for i in range(2):
        scale = np.max(np.abs(lin.outputs[i]))
        assert np.max(np.abs(res.outputs[i] - lin.outputs[i])) <= 1e-8 * scale
    assert loop.nstates == ref.nstates


def test_feedback_through_an_array_gain(box):
    """ct.feedback(gearbox, K) with a numpy gain: python-control wraps K as a memoryless
    NonlinearIOSystem, which is read back as the gain it is. At constant stiffness the
    loop equals python-control's own ct.feedback of the frozen plant, simulated by
    ct.forced_response."""
    k = 3.2e8  # [N/m]
    const = gc.MeshStiffness.from_samples(np.linspace(0, 2 * np.pi, 64, endpoint=False),
                                          np.full(64, k), n_pinion=box.pair.n_pinion)
    gain = np.zeros((4, 19))  # [N m s] motor torque against motor speed: a damper
    gain[0, gc.OUTPUT_NAMES.index("theta_m_dot")] = 0.5
    loop = ct.feedback(box.ltv(const), gain)
    assert any(type(s).__name__ == "NonlinearIOSystem" for s in loop.syslist)
    t = np.arange(300) / FS
    u = np.vstack([np.full(t.size, 10.0), np.zeros((3, t.size))])  # [N m] a motor step
    res = gc.input_output_response(loop, t, u)
    lin = ct.forced_response(ct.feedback(box.statespace(k), gain), t, u)
    for name in ("theta_m_dot", "y1_ddot", "delta"):
        i = gc.OUTPUT_NAMES.index(name)
        scale = np.max(np.abs(lin.outputs[i]))
        assert np.max(np.abs(res.outputs[i] - lin.outputs[i])) <= 1e-8 * scale, name


def test_signal_names_shapes_and_squeeze_follow_python_control(box, cracked):
    ltv = box.ltv(cracked)
    t = np.arange(50) / FS
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    _, x0 = _operating_state(box, cracked)
    res = gc.input_output_response(ltv, t, u, x0)
    assert isinstance(res, ct.TimeResponseData)
    assert res.output_labels == list(gc.OUTPUT_NAMES)
    assert res.state_labels == list(gc.STATE_NAMES)
    assert res.outputs.shape == (19, t.size) and res.inputs.shape == (4, t.size)
    pick = ct.ss([], [], [], [[1.0]], inputs="y1_ddot", outputs="a", name="pick")
    one = ct.interconnect([ltv, pick], inputs="M1", outputs="a", check_unused=False)
    # (the motor torque alone, without the load, speeds the train up: the nominal law
    # says so, which is not what this test looks at)
    warnings.simplefilter("ignore", gc.MeshAngleWarning)
    r1 = gc.input_output_response(one, t, box.motor_torque, x0)
    assert r1.outputs.shape == (t.size,)  # SISO: squeezed, as python-control does
    assert gc.input_output_response(one, t, 1.0, x0,
                                    squeeze=False).outputs.shape == (1, t.size)
    tt, yy = gc.input_output_response(one, t, 1.0, x0)
    assert yy.shape == (t.size,)
    tt, yy, xx = gc.input_output_response(one, t, 1.0, x0, return_states=True)
    assert xx.shape == (12, t.size)


def test_refuses_nonlinear_subsystems_by_name(box, cracked):
    ltv = box.ltv(cracked)
    sat = ct.nlsys(None, lambda t, x, u, p: np.clip(u, -20, 20), inputs="e", outputs="M1",
                   name="saturation")
    error = ct.summing_junction(inputs=["w_ref", "-theta_m_dot"], output="e", name="error")
    loop = ct.interconnect([ltv, sat, error], inputs=["w_ref", "M2"], outputs="y1_ddot",
                           check_unused=False)
    with pytest.raises(TypeError, match="'saturation'.*gc.saturation"):
        gc.input_output_response(loop, np.arange(10) / FS, 0.0)
    with pytest.raises(TypeError, match="no GearboxLTV"):
        gc.input_output_response(ct.ss(-1, 1, 1, 0), np.arange(10) / FS, 0.0)
    # a memoryless function of python-control's own kind that is not its gain wrapper
    static = ct.nlsys(None, lambda t, x, u, p: 2.0 * u, inputs="e", outputs="M1",
                      name="doubler")
    loop = ct.interconnect([ltv, static, error], inputs=["w_ref", "M2"], outputs="y1_ddot",
                           check_unused=False)
    with pytest.raises(TypeError, match="'doubler'.*cannot be proven linear"):
        gc.input_output_response(loop, np.arange(10) / FS, 0.0)


def test_bad_time_points_and_inputs(box, cracked):
    ltv = box.ltv(cracked)
    with pytest.raises(ValueError, match="uniformly spaced"):
        gc.input_output_response(ltv, [0.0, 1e-5, 3e-5, 4e-5], 0.0)
    with pytest.raises(ValueError, match="increase"):
        gc.input_output_response(ltv, [0.0, -1e-5], 0.0)
    with pytest.raises(ValueError, match=r"shape \(4, 10\)"):
        gc.input_output_response(ltv, np.arange(10) / FS, np.zeros((3, 10)))
    with pytest.raises(ValueError, match="12 states"):
        gc.input_output_response(ltv, np.arange(10) / FS, 0.0, [1.0, 2.0])
    with pytest.raises(ValueError, match="mesh_angle"):
        box.ltv(cracked, mesh_angle="gear")


@pytest.mark.slow
@pytest.mark.parametrize("n_points", [256, 4096])
def test_smooth_user_curve_is_stepped_where_it_changes_fast(box, n_points):
    """A curve from samples without breakpoints (its jumps smoothed over one sample):
    the steppers cut at its kinks and inside its steep ramps, and step 2.5 us instead
    of 5 us. Measured 7.9e-7 (256 points) and 3.7e-7 (4096) of the acceleration
    maximum on the two constant-speed paths, 5.2e-7 / 6.7e-7 on the pinion law;
    2e-3 without the cuts."""
    healthy = gc.mesh_stiffness(box.pair)
    a = np.linspace(0, 2 * np.pi, n_points, endpoint=False)
    curve = gc.MeshStiffness.from_samples(a, healthy(a), n_pinion=box.pair.n_pinion)
    steady, x0 = _operating_state(box, curve)
    ltv = box.ltv(curve)
    t = steady.time[:100]
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    ref = _reference(ltv, t, u, x0, lambda tt, x: ltv.state_matrix(tt))
    i = steady.output_labels.index("y1_ddot")
    scale = np.max(np.abs(ref[i]))
    assert np.max(np.abs(steady.outputs[i][:100] - ref[i])) <= 1e-6 * scale
    res = gc.input_output_response(ltv, t, u, x0)
    assert np.max(np.abs(res.outputs[i] - ref[i])) <= 1e-6 * scale
    # the pinion law on the same curve, against its own stiff reference
    ltv_p = box.ltv(curve, mesh_angle="pinion")
    ref_p = _reference(ltv_p, t, u, x0, ltv_p.state_matrix)
    pinion = gc.input_output_response(ltv_p, t, u, x0)
    assert np.max(np.abs(pinion.outputs[i] - ref_p[i])) <= 1e-6 * scale


def test_free_rotation_keeps_its_speed(box):
    """At constant stiffness, on the static deflection, the gearbox turns as one body:
    the pinion angle is ``theta0 + w t`` and the speed stays. Measured 7e-14 rad and
    3e-14 rad/s over 0.1 s. When the exponentials squared ``I + E`` instead of ``E``,
    the free rotation's eigenvalue 1 came out 1 - 2e-12 per sample interval: the speed
    drifted by 8.6e-7 rad/s and the angle by 8.6e-8 rad, which moves the tooth entries
    of the pinion law by 5e-10 s."""
    theta = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    const = gc.MeshStiffness.from_samples(theta, np.full(64, 3.5e8),
                                          n_pinion=box.pair.n_pinion)
    _, x0 = _operating_state(box, const)
    w1 = 2 * np.pi * box.input_speed
    t = np.arange(5000) / FS  # [s] 0.1 s
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    res = gc.input_output_response(box.ltv(const), t, u, x0)
    angle = res.outputs[res.output_labels.index("theta1")]
    speed = res.outputs[res.output_labels.index("theta1_dot")]
    assert np.max(np.abs(angle - (angle[0] + w1 * t))) <= 1e-11
    assert np.max(np.abs(speed - w1)) <= 1e-12 * w1


def test_exponential_keeps_an_eigenvalue_one_exact():
    """A free rotation beside a stiff mode: twelve squarings of ``I + E`` left its
    diagonal 2.3e-10 short of 1; squaring ``E`` leaves it exact, and the stiff block
    agrees with scipy's expm."""
    import scipy.linalg

    from gearctrl.simulation._engine.expm import expm

    a = np.zeros((4, 4))
    a[0, 1] = 1.0  # angle' = speed, speed' = 0
    a[2, 3], a[3, 2], a[3, 3] = 1.0, -1e12, -1e5  # a stiff, damped mode
    e = expm(1e-5 * a[None])[0]
    assert e[0, 0] == 1.0 and e[1, 1] == 1.0
    assert abs(e[0, 1] - 1e-5) <= 1e-20
    ref = scipy.linalg.expm(1e-5 * a)
    assert np.allclose(e[2:, 2:], ref[2:, 2:], rtol=1e-10, atol=1e-12 * np.abs(ref).max())


def test_static_state_stays_put_at_constant_stiffness(box):
    """The loop steps the deviation from the gearbox's static deflection under the
    inputs that act on it alone: started there at constant stiffness it stays (it
    drifted 1.4e-10 of y1 in a revolution when the maps carried the whole static
    twist). A speed reference that reaches the gearbox through a controller is not
    shifted: the feedback cancels it, and its shift would be an artefact."""
    theta = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    const = gc.MeshStiffness.from_samples(theta, np.full(64, 3.5e8),
                                          n_pinion=box.pair.n_pinion)
    steady, x0 = _operating_state(box, const)
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    res = gc.input_output_response(box.ltv(const), steady.time, u, x0)
    for name in ("y1", "delta"):
        y = res.outputs[res.output_labels.index(name)]
        assert np.ptp(y) <= 1e-12 * np.max(np.abs(y)), name
    from gearctrl.simulation._engine.system import static_shift
    from gearctrl.simulation.reading import read_loop
    pi, error, _, _ = _pi_parts(box)
    loop = ct.interconnect([box.ltv(const), pi, error], inputs=["w_ref", "M2"],
                           outputs=["y1"], check_unused=False)
    system, _, _, _ = read_loop(loop)
    shift = static_shift(system, system.b, const.mean)
    assert np.all(shift[:, 0] == 0.0)  # w_ref drives the controller too
    assert np.any(shift[:, 1] != 0.0)  # the load torque acts on the gearbox alone
