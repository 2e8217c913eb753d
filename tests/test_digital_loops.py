"""Real controllers on the exact path: digital (sampled-data) loops, actuator limits and
anti-windup, inputs that change, a start from rest, and python-control's keywords.

References of another kind: a stiff implicit solver (Radau at rtol 1e-10 with the
analytic Jacobian) restarted at every tick, tooth jump and switching instant;
python-control's own discretisation (``ct.c2d`` and ``ct.forced_response``) of the loop
at a constant stiffness; closed forms.
"""

import warnings

import control as ct
import numpy as np
import pytest
import scipy.integrate

import gearctrl as gc

FS = 50e3  # [Hz]
TS = 2e-4  # [s] the digital controller's sampling time (5 kHz)


def _gains(box):
    r = box.rigid_body_mode
    inertia = r @ box.mass_matrix() @ r  # [kg m^2] reflected to the pinion shaft
    kp = inertia * 50.0  # crossover 50 rad/s
    return kp, kp * 50.0 / 5


def _start(box, mesh):
    """The constant-speed periodic state at t = 0, rigid rotation included."""
    steady = gc.simulate(box, mesh, revolutions=1, fs=FS)
    x0 = steady.states[:, 0].copy()
    x0[6:] += 2 * np.pi * box.input_speed * box.rigid_body_mode
    return x0


def _error():
    return ct.summing_junction(inputs=["w_ref", "-theta_m_dot"], output="e", name="error")


def _discrete_pi(box, anti_windup=False):
    """A PI at 5 kHz by ct.c2d; with ``anti_windup`` back-calculation from the limited
    torque (inputs e and the limited M1, output the demand)."""
    kp, ki = _gains(box)
    if not anti_windup:
        pi = ct.c2d(ct.ss(0, 1, ki, kp), TS)
        return ct.ss(pi.A, pi.B, pi.C, pi.D, TS, inputs="e", outputs="M1", states="xi",
                     name="pi")
    kb = ki / kp  # [1/s] the back-calculation gain
    a = np.array([[1.0 - TS * kb]])
    b = np.array([[TS * (ki - kb * kp), TS * kb]])
    return ct.ss(a, b, [[1.0]], [[kp, 0.0]], TS, inputs=["e", "M1"], outputs="M1_demand",
                 states="xi", name="pi")


def _stiff(box, mesh, t, x0, torque, *, tick=None, every=0, event=None, law="nominal"):
    """The stiff reference: Radau restarted at every time point, tooth jump (at the
    nominal angle, or where theta1 crosses a jump with the pinion law) and switching
    instant (``event``: a function whose zero is one).

    ``torque(tt, x, held)`` -> (M1, M2); ``x`` holds the gearbox's 12 states and any
    continuous controller states after them (``torque`` also returns their rates as a
    third item); ``tick(x, held)`` -> the new held values at a tick every ``every`` time
    points. Returns the states at the time points."""
    ltv = box.ltv(mesh, mesh_angle=law)
    m = ltv.affine_matrices()
    b_m = m.b[:, :2]
    n_g = 12

    def f(tt, xx, held):
        k = float(ltv.stiffness(tt, xx[:n_g]))
        out = torque(tt, xx, held)
        dx = m.a0 @ xx[:n_g] + k * (m.a1 @ xx[:n_g]) + b_m @ np.array(out[:2])
        return np.r_[dx, out[2]] if len(out) > 2 else dx

    i_w = gc.STATE_NAMES.index("theta_m_dot")

    def jac(tt, xx, held):
        """The plant's analytic Jacobian; the columns the controller reads by
        differences."""
        n = xx.size
        out = np.zeros((n, n))
        out[:n_g, :n_g] = ltv.state_matrix(tt, xx[:n_g])
        base = f(tt, xx, held)
        for i in (i_w, *range(n_g, n)):
            step = np.zeros(n)
            step[i] = 1e-6 * max(1.0, abs(xx[i]))
            out[:, i] = (f(tt, xx + step, held) - base) / step[i]
        return out

    speed = 2 * np.pi * box.input_speed
    jumps = mesh.breakpoints
    x, held, states = np.asarray(x0, float).copy(), None, [np.asarray(x0, float).copy()]
    for j in range(t.size - 1):
        if tick is not None and j % every == 0:
            x, held = tick(x, held)
        def events_at(x):
            """The switching event and the tooth jumps theta1 may cross, leaving out one
            it sits on (a restart there would stop at once)."""
            found = [] if event is None else [event]
            if law == "pinion":
                for b in jumps:
                    if abs(np.sin(0.5 * (x[2] - b))) < 1e-12:
                        continue

                    def crossing(tt, xx, held, b=b):
                        return np.sin(0.5 * (xx[2] - b))
                    found.append(crossing)
            for ev in found:
                ev.terminal = True
            return found or None

        edges = [t[j], t[j + 1]]
        if law == "nominal":
            th0, th1 = speed * t[j], speed * t[j + 1]
            turns = np.arange(np.floor(th0 / (2 * np.pi)) - 1, np.ceil(th1 / (2 * np.pi)) + 1)
            cuts = (jumps[None, :] + 2 * np.pi * turns[:, None]).ravel() / speed
            edges = [t[j], *sorted(c for c in cuts if t[j] < c < t[j + 1]), t[j + 1]]
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            ta = a
            while ta < b:
                sol = scipy.integrate.solve_ivp(
                    f, (ta, b), x, method="Radau", jac=jac, rtol=1e-10, atol=1e-14,
                    args=(held,), events=events_at(x))
                x = sol.y[:, -1]
                ta = b if sol.status == 0 else sol.t[-1] + 1e-13 * (t[1] - t[0])
        states.append(x.copy())
    return np.array(states)


def _relative(ours, ref):
    """The largest error of each state as a share of its swing."""
    swing = np.ptp(ref, axis=0)
    swing[swing == 0] = 1.0
    return np.abs(ours - ref).max(axis=0) / swing


# -- gc.interconnect -------------------------------------------------------------------
def test_interconnect_of_continuous_blocks_is_python_controls(box, cracked):
    kp, ki = _gains(box)
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    args = ([box.ltv(cracked), pi, _error()],)
    kwargs = dict(inputs=["w_ref", "M2"], outputs="theta_m_dot", check_unused=False)
    ours, theirs = gc.interconnect(*args, **kwargs), ct.interconnect(*args, **kwargs)
    assert type(ours) is type(theirs)
    assert ours.state_labels == theirs.state_labels
    assert np.array_equal(ours.connect_map, theirs.connect_map)


def test_digital_pi_against_a_stiff_reference_restarted_at_every_tick(box, cracked):
    """A PI at 5 kHz (10 time points per tick) around the cracked gearbox at 50 kHz."""
    pi = _discrete_pi(box)
    loop = gc.interconnect([box.ltv(cracked), pi, _error()], inputs=["w_ref", "M2"],
                           outputs=["theta_m_dot", "M1"], check_unused=False)
    assert isinstance(loop, gc.SampledDataSystem) and loop.rates == {"pi": TS}
    t = np.arange(31) / FS
    w1 = 2 * np.pi * box.input_speed
    x0 = np.r_[_start(box, cracked), 0.0]
    u = np.vstack([np.full(t.size, 1.02 * w1), np.full(t.size, box.resolved_load_torque)])
    res = gc.input_output_response(loop, t, u, x0, return_states=True)
    # the held torque: constant between ticks, updated at them
    m1 = res.outputs[1]
    assert np.allclose(m1[1:10], m1[0], rtol=1e-12, atol=0.0) and m1[10] != m1[9]
    a, b, c, d = (np.asarray(v, float) for v in (pi.A, pi.B, pi.C, pi.D))
    i_w = gc.STATE_NAMES.index("theta_m_dot")

    def tick(x, held):
        e = 1.02 * w1 - x[i_w]
        m1 = (c @ x[12:] + d[:, 0] * e).item()
        return np.r_[x[:12], a @ x[12:] + b[:, 0] * e], m1

    ref = _stiff(box, cracked, t, x0, lambda tt, x, held: (held, box.resolved_load_torque,
                                                          [0.0]), tick=tick, every=10)
    err = _relative(res.states.T[:, :12], ref[:, :12])
    assert err.max() <= 1e-6, err


def test_frozen_digital_loop_is_python_controls_discretisation(box):
    """At a constant mesh stiffness the loop is LTI: the exact record at the ticks equals
    ct.forced_response of frozen(), which python-control builds by ct.c2d."""
    theta = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    const = gc.MeshStiffness.from_samples(theta, np.full(64, 3.5e8), n_pinion=19)
    loop = gc.interconnect([box.ltv(const), _discrete_pi(box), _error()],
                           inputs=["w_ref", "M2"], outputs=["theta_m_dot", "M1"],
                           check_unused=False)
    digital = loop.frozen(3.5e8)
    assert digital.dt == TS and digital.nstates == 13
    t = np.arange(201) / FS
    w1 = 2 * np.pi * box.input_speed
    x0 = np.r_[_start(box, const), box.motor_torque / _gains(box)[1]]
    u = np.vstack([np.full(t.size, 1.01 * w1), np.full(t.size, box.resolved_load_torque)])
    ours = gc.input_output_response(loop, t, u, x0).outputs[:, ::10]
    ticks = t[::10]
    theirs = ct.forced_response(digital, ticks, u[:, ::10], x0).outputs
    scale = np.abs(theirs).max(axis=1)
    assert np.all(np.abs(ours - theirs).max(axis=1) <= 1e-9 * scale)
    # and python-control reads margins and poles off it
    assert np.all(np.abs(ct.poles(digital)) <= 1.0 + 1e-9)


def test_two_rates_and_a_filter_between_ticks(box, cracked):
    """A PI at 5 kHz behind a discrete low-pass at 10 kHz: each block holds at its own
    rate."""
    lowpass = ct.ss(ct.c2d(ct.tf([1.0], [1e-3, 1.0]), 1e-4), inputs="theta_m_dot",
                    outputs="w_meas", name="filter")
    pi = _discrete_pi(box)
    error = ct.summing_junction(inputs=["w_ref", "-w_meas"], output="e", name="error")
    loop = gc.interconnect([box.ltv(cracked), pi, lowpass, error],
                           inputs=["w_ref", "M2"], outputs=["w_meas", "M1"],
                           check_unused=False)
    assert loop.rates == {"pi": TS, "filter": 1e-4}
    t = np.arange(41) / FS
    w1 = 2 * np.pi * box.input_speed
    x0 = np.r_[_start(box, cracked), box.motor_torque / float(pi.C[0, 0]),
               w1 / float(lowpass.C[0, 0])]
    u = np.vstack([np.full(t.size, w1), np.full(t.size, box.resolved_load_torque)])
    res = gc.input_output_response(loop, t, u, x0)
    w_meas, m1 = res.outputs
    assert np.allclose(w_meas[1:5], w_meas[0], rtol=1e-12, atol=0.0)
    assert w_meas[5] != w_meas[4]
    assert np.allclose(m1[1:10], m1[0], rtol=1e-12, atol=0.0)


def test_a_sampling_time_off_the_time_points_is_refused(box, cracked):
    loop = gc.interconnect([box.ltv(cracked), _discrete_pi(box), _error()],
                           inputs=["w_ref", "M2"], outputs="M1", check_unused=False)
    with pytest.raises(ValueError, match=r"'pi'.*not a whole multiple.*Nearest spacings"):
        gc.input_output_response(loop, np.arange(10) / 33e3, 0.0)


# -- piecewise-linear blocks -------------------------------------------------------------
def test_saturated_pi_finds_its_switching_instants(box, cracked):
    """A continuous PI whose torque is limited to 12 N m: the limit switches in and out
    inside sample intervals; the state at a switching instant is a step end."""
    kp, ki = _gains(box)
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1_demand", states="xi", name="pi")
    limit = gc.saturation(0.0, 12.0, inputs="M1_demand", outputs="M1", name="limit")
    loop = ct.interconnect([box.ltv(cracked), pi, limit, _error()], inputs=["w_ref", "M2"],
                           outputs=["M1", "M1_demand"], check_unused=False)
    t = np.arange(26) / FS
    w1 = 2 * np.pi * box.input_speed
    x0 = np.r_[_start(box, cracked), box.motor_torque / ki]
    ref_speed = w1 * (1 + 0.004 * np.sin(2 * np.pi * t / 5e-4))
    u = np.vstack([ref_speed, np.full(t.size, box.resolved_load_torque)])
    res = gc.input_output_response(loop, t, u, x0, return_states=True)
    m1, demand = res.outputs
    assert np.all(m1 <= 12.0 + 1e-12) and np.any(demand > 12.0) and np.any(demand < 12.0)
    assert "switching" in res.message
    i_w = gc.STATE_NAMES.index("theta_m_dot")

    def torque(tt, x, held):
        e = np.interp(tt, t, ref_speed) - x[i_w]
        return min(kp * e + ki * x[12], 12.0), box.resolved_load_torque, [e]

    def event(tt, x, held):
        return kp * (np.interp(tt, t, ref_speed) - x[i_w]) + ki * x[12] - 12.0

    ref = _stiff(box, cracked, t, x0, torque, event=event)
    err = _relative(res.states.T[:, :12], ref[:, :12])
    assert err.max() <= 1e-6, err


def test_anti_windup_pi_at_ticks(box, cracked):
    """A digital PI with back-calculation from a saturated torque: the limit acts at the
    ticks (the demand sampled, the limited torque held), and the integrator stops
    winding up while it holds."""
    pi = _discrete_pi(box, anti_windup=True)
    limit = gc.saturation(0.0, 13.0, inputs="M1_demand", outputs="M1", name="limit")
    # a speed step: the pinion law meshes where the pinion turns
    loop = gc.interconnect([box.ltv(cracked, mesh_angle="pinion"), pi, limit, _error()],
                           inputs=["w_ref", "M2"],
                           outputs=["M1", "M1_demand"], check_unused=False)
    t = np.arange(2001) / FS
    w1 = 2 * np.pi * box.input_speed
    x0 = np.r_[_start(box, cracked), box.motor_torque]
    u = np.vstack([w1 * (1 + 0.05 * (t > 0.002)), np.full(t.size, box.resolved_load_torque)])
    res = gc.input_output_response(loop, t, u, x0, return_states=True)
    m1, demand = res.outputs
    assert np.all(m1 <= 13.0 + 1e-12)
    assert np.mean(m1 >= 13.0 - 1e-9) >= 0.2  # saturated a fifth of the record or more
    # while saturated, the demand settles near the limit instead of winding up: the
    # back-calculation drives the integrator to the limit (no wind-up)
    sat = m1 >= 13.0 - 1e-9
    assert demand[sat].max() < 13.0 + 0.5 * (demand.max() - 13.0) + 1.0
    # the held torque is constant between ticks
    held = m1[:2000].reshape(-1, 10)
    assert np.allclose(held, held[:, :1], rtol=1e-12, atol=0.0)


def test_algebraic_loop_through_a_saturation_is_refused_naming_it(box, cracked):
    limit = gc.saturation(-20.0, 20.0, inputs="d", outputs="M1", name="limit")
    feed = ct.summing_junction(inputs=["w_ref", "M1"], output="d", name="feed")
    loop = ct.interconnect([box.ltv(cracked), limit, feed], inputs=["w_ref", "M2"],
                           outputs="y1", check_unused=False)
    with pytest.raises(ValueError, match="algebraic loop.*limit"):
        gc.input_output_response(loop, np.arange(5) / FS, 0.0)


# -- the loops a control engineer builds -----------------------------------------------
def test_state_feedback_of_any_size_is_no_algebraic_loop(box, cracked):
    """1 N m per micrometre of y1: the gain reads displacements and velocities only, so
    no feedthrough path closes on itself whatever its size."""
    gain = ct.ss([], [], [], [[1e6, 0.0]], inputs=["y1", "y1_dot"], outputs="u",
                 name="lqr")
    to_force = ct.summing_junction(inputs=["f_ext", "-u"], output="F1", name="sum")
    loop = ct.interconnect([box.ltv(cracked), gain, to_force],
                           inputs=["M1", "M2", "f_ext"], outputs=["y1", "F1"],
                           check_unused=False)
    t = np.arange(20) / FS
    u = [box.motor_torque, box.resolved_load_torque, 0.0]
    x0 = _start(box, cracked)
    res = gc.input_output_response(loop, t, u, x0)
    assert np.all(np.isfinite(res.outputs))


def test_load_step_costs_no_more_than_constant_inputs(box, cracked):
    """A 10 % load step: the exponential tables serve the changing input too (the slope
    column of the tail's first-order part is zero to the map), none falls back to
    exponentials at every interval."""
    from gearctrl.simulation._engine import expm

    kp, ki = _gains(box)
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    loop = ct.interconnect([box.ltv(cracked), pi, _error()], inputs=["w_ref", "M2"],
                           outputs="theta_m_dot", check_unused=False)
    t = np.arange(500) / FS
    u = np.vstack([np.full(t.size, 2 * np.pi * box.input_speed),
                   box.resolved_load_torque * (1 + 0.1 * (t >= 0.005))])
    expm._CACHE.clear()
    gc.input_output_response(loop, t, u, np.r_[_start(box, cracked), box.motor_torque / ki])
    assert expm._CACHE and all(table.table is not None for table in expm._CACHE.values())


def test_run_up_from_rest_and_back_under_the_pinion_law(box, cracked):
    """From rest: the motor torque turns the train up, then a reverse torque turns it
    back through zero speed; the pinion law meshes wherever the pinion is."""
    sys = box.ltv(cracked, mesh_angle="pinion")
    t = np.arange(401) / FS
    torque = np.where(t < 0.004, 10.0, -10.0)  # [N m]
    u = np.vstack([torque, np.zeros(t.size), np.zeros(t.size), np.zeros(t.size)])
    res = gc.input_output_response(sys, t, u, np.zeros(12), return_states=True)
    speed = res.states[gc.STATE_NAMES.index("theta1_dot")]
    assert speed.max() > 0.0 and speed[-1] < 0.0  # it turned back
    ref = _stiff(box, cracked, t[:41], np.zeros(12),
                 lambda tt, x, held: (10.0, 0.0), law="pinion")
    err = _relative(res.states.T[:41], ref)
    assert err.max() <= 1e-6, err


def test_coarse_early_passes_leave_the_pinion_law_unchanged(box, cracked, monkeypatch):
    """The pinion-angle passes far from the end take coarse substeps. The pass that ends
    the iteration is exact, and its schedule comes from angles ~1e-10 rad from the
    all-exact iteration's: the accelerations agree to 2.3e-8 of their maximum (an angle
    off by the whole ANGLE_TOL, 1e-9 rad, moves them by ~3e-7). Every pass coarse
    misses by 6.5e-7."""
    from gearctrl.simulation._engine import laws

    kp, ki = _gains(box)
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    loop = ct.interconnect([box.ltv(cracked, mesh_angle="pinion"), pi, _error()],
                           inputs=["w_ref", "M2"], outputs=["y1_ddot", "delta", "M1"],
                           check_unused=False)
    t = np.arange(2000) / FS
    w_ref = 2 * np.pi * box.input_speed * np.minimum(1.0, t / 0.03)  # a ramp from rest
    u = np.vstack([w_ref, np.zeros(t.size)])
    res = gc.input_output_response(loop, t, u, np.zeros(13))
    assert "on coarse substeps" in res.message
    monkeypatch.setattr(laws, "COARSE_FACTOR", 1)  # every pass at the record's substeps
    ref = gc.input_output_response(loop, t, u, np.zeros(13))
    assert "coarse" not in ref.message
    err = np.abs(res.outputs - ref.outputs).max(axis=1) / np.abs(ref.outputs).max(axis=1)
    assert err.max() <= 1e-7, err


def test_nominal_law_warns_when_the_pinion_leaves_its_speed(box, cracked):
    t = np.arange(100) / FS
    with pytest.warns(gc.MeshAngleWarning, match="mesh_angle='pinion'"):
        gc.input_output_response(box.ltv(cracked), t, [box.motor_torque, 0.0, 0.0, 0.0])


def test_python_control_keywords(box, cracked):
    sys = box.ltv(cracked)
    t = np.arange(50) / FS
    x0 = _start(box, cracked)
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    full = gc.input_output_response(sys, t, u, x0)
    part = gc.input_output_response(sys, t, u, x0, {}, t_eval=t[::7])
    assert np.array_equal(part.time, t[::7])
    assert np.array_equal(part.outputs, full.outputs[:, ::7])
    with pytest.raises(TypeError, match="no ODE solver.*max_substep"):
        gc.input_output_response(sys, t, u, x0, solve_ivp_method="Radau")
    with pytest.raises(TypeError, match="no ODE solver"):
        gc.input_output_response(sys, t, u, x0, solve_ivp_kwargs={"rtol": 1e-8})
    with pytest.raises(ValueError, match="params must be None or empty"):
        gc.input_output_response(sys, t, u, x0, params={"k": 1.0})
    with pytest.raises(ValueError, match="t_eval must hold instants of timepts"):
        gc.input_output_response(sys, t, u, x0, t_eval=[0.5 / FS])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gc.input_output_response(sys, t, u, x0, None)
