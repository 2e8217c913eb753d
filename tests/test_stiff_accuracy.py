"""Every acceleration to 1e-6 of its maximum, against a stiff reference that can resolve
the shaft accelerations.

The shaft accelerations are the hard outputs: the couplings' damping ties
``theta1 - theta_m`` (1.4e9 1/s) and ``theta2 - theta_b`` (1.1e8 1/s), so an acceleration
is a large damping rate times a tiny relative velocity. A reference on the full state
cannot resolve them: its velocities carry the 188 rad/s rotation, and rtol 1e-12 of
that, times 1.4e9 1/s, is 1e-5 of ``theta1_ddot``'s maximum. This reference integrates
in the coordinates ``q = r rho + T p`` (rigid rotation apart, built here from the
gearbox's public matrices), where the rotation never meets the coupling forces.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

import gearctrl as gc

# references of Radau at rtol 1e-10 (seconds to a minute each): the slow step of CI runs
# them; the default suite keeps test_ltv's cheaper stiff reference
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("stiff_window")]

FS = 50e3  # [Hz]
ACCELERATIONS = [n for n in gc.OUTPUT_NAMES if n.endswith("_ddot")]


def _reference(box, mesh, x0, t, *, rtol=1e-10, torque=None, pinion=False, pi=None):
    """Accelerations (6, n) from Radau in ``[rho, p]`` coordinates.

    The inputs are the operating torques, or the motor torque ``torque`` (n,) at the
    samples, linear in between as python-control takes inputs. With
    ``pi = (kp, ki, w_ref, xi0)`` a PI speed loop sets the motor torque instead:
    ``M1 = kp e + ki xi``, ``xi' = e = w_ref - theta_m_dot``, ``w_ref`` (n,) [rad/s]
    at the samples, linear in between, and ``xi0`` the integrator's initial state. The stiffness is
    ``mesh(2 pi f t)``, or with ``pinion`` ``mesh(theta1)`` of the pinion angle state.
    The integration restarts at every sample where the torque bends, and at every
    jump and kink of the curve (``mesh.step_angles()``): at fixed instants, or with
    ``pinion`` where the angle crosses them (a terminal event)."""
    mass = box.mass_matrix()
    parts = box.mesh_affine_parts()
    r = box.rigid_body_mode
    t_basis = box.vibration_basis()
    # mass-normalised vibration basis: basis^T M basis = I, basis^T M r = 0
    chol = np.linalg.cholesky(t_basis.T @ mass @ t_basis)
    basis = np.linalg.solve(chol, t_basis.T).T
    shape = np.column_stack([r, basis])  # q = shape @ [rho, p]
    # the rigid rotation deflects nothing: its columns are exactly zero (K r = C r = 0
    # to round-off, which would otherwise carry the 188 rad/s into the couplings)
    k0, c0, gg = (shape.T @ m @ shape for m in (parts.k0, parts.c0, np.outer(parts.g, parts.g)))
    for m in (k0, c0, gg):
        m[:, 0] = m[0, :] = 0.0
    m_inv = np.linalg.inv(shape.T @ mass @ shape)
    b_w = shape.T @ box.input_matrix()
    m1 = np.full(t.size, box.motor_torque) if torque is None else np.asarray(torque)
    f = box.input_speed
    mu = box.mesh_damping_factor
    theta1 = shape[gc.STATE_NAMES.index("theta1")]  # theta1 = theta1 . [rho, p]
    steps = mesh.step_angles()

    theta_m_dot = shape[gc.STATE_NAMES.index("theta_m")]  # . [rho', p']

    def force(tt, v=None, xi=None):
        if pi is None:
            m = np.interp(tt, t, m1)
        else:
            kp, ki, w_ref, _ = pi
            m = kp * (np.interp(tt, t, w_ref) - theta_m_dot @ v) + ki * xi
        return b_w @ np.array([m, box.resolved_load_torque, 0.0, 0.0])

    def stiffness(tt, w, side):
        if not pinion:
            return mesh(2 * np.pi * f * tt)
        # within a segment the angle stays between two breaks: keep to that branch
        lo, hi = side
        return mesh(min(max(theta1 @ w, lo + 1e-12), hi - 1e-12))

    def accel(tt, w, v, side, xi=None):
        k = stiffness(tt, w, side)
        return m_inv @ (force(tt, v, xi) - (c0 + mu * k * gg) @ v - (k0 + k * gg) @ w)

    proj = np.linalg.solve(shape, np.eye(6))
    z = np.concatenate([proj @ x0[:6], proj @ x0[6:]])
    z[6] += 2 * np.pi * f  # the rotation at the input speed
    if pi is not None:
        z = np.append(z, pi[3])  # the integrator's state
    # absolute tolerances per state from its size, floored at 1e-6 of the largest of its
    # kind (displacements, velocities): a state that starts at zero (the rigid angle)
    # would otherwise get an atol of 1e-25 that no step can meet
    scale = np.abs(z)
    for part in (slice(0, 6), slice(6, 12)):
        scale[part] = np.maximum(scale[part], 1e-6 * scale[part].max())
    scale = np.maximum(scale, 1e-12)
    revs = np.arange(int(np.floor(t[0] * f)) - 1, int(np.ceil(t[-1] * f * 1.5)) + 2)
    every = np.sort((steps[None, :] / (2 * np.pi) + revs[:, None]).ravel())  # [rev]
    edges = list(t) if torque is not None or pi is not None else [t[0], t[-1]]
    if not pinion:
        cuts = every / f
        edges = np.union1d(edges, cuts[(cuts > t[0]) & (cuts < t[-1])])
    acc = np.full((6, t.size), np.nan)
    now, e = t[0], 1
    while now < t[-1]:
        end = edges[e]
        turns = (theta1 @ z[:6]) / (2 * np.pi)
        j = np.searchsorted(every, turns + 1e-12)
        side = (2 * np.pi * every[j - 1], 2 * np.pi * every[j])
        def rhs(tt, zz, side=side):
            xi = zz[12] if pi is not None else None
            out = [zz[6:12], accel(tt, zz[:6], zz[6:12], side, xi)]
            if pi is not None:
                out.append([np.interp(tt, t, pi[2]) - theta_m_dot @ zz[6:12]])
            return np.concatenate(out)

        def crossing(tt, zz, side=side):
            return theta1 @ zz[:6] - side[1]

        def jac(tt, zz, side=side):
            # the analytic Jacobian (of the frozen stiffness: Radau only needs it for its
            # Newton steps). Finite differences of the stiff right-hand side overflowed
            # on the lightest gears under one BLAS threading and not another.
            k = stiffness(tt, zz[:6], side)
            out = np.zeros((zz.size, zz.size))
            out[:6, 6:12] = np.eye(6)
            out[6:12, :6] = -m_inv @ (k0 + k * gg)
            out[6:12, 6:12] = -m_inv @ (c0 + mu * k * gg)
            if pi is not None:
                kp, ki, _, _ = pi
                b_m1 = m_inv @ b_w[:, 0]  # the motor torque's acceleration per N m
                out[6:12, 6:12] -= kp * np.outer(b_m1, theta_m_dot)
                out[6:12, 12] = ki * b_m1
                out[12, 6:12] = -theta_m_dot
            return out

        crossing.terminal, crossing.direction = True, 1.0
        sol = scipy.integrate.solve_ivp(
            rhs, (now, end), z, method="Radau", rtol=rtol, atol=1e-3 * rtol * scale,
            jac=jac, dense_output=True, events=crossing if pinion else None)
        assert sol.success, sol.message
        stop = sol.t[-1]
        for i in np.flatnonzero((t >= now) & (t <= stop)):
            zz = sol.sol(t[i])
            # at a sample on a jump the stiffness is the one after it, as simulate takes
            xi = zz[12] if pi is not None else None
            acc[:, i] = shape @ accel(t[i], zz[:6], zz[6:12], side, xi)
        z, now = sol.y[:, -1], stop
        if stop >= end:
            e += 1
    return acc


def _errors(res, ref, n):
    rows = [res.output_labels.index(name) for name in ACCELERATIONS]
    return {name: float(np.abs(res.outputs[i][:n] - ref[j]).max() / np.abs(ref[j]).max())
            for j, (name, i) in enumerate(zip(ACCELERATIONS, rows, strict=True))}


def _transient(box, mesh, n):
    """The periodic state at t = 0, simulate's transient from it over ``n`` samples at
    50 kHz, and the reference's accelerations at those samples."""
    x0 = gc.simulate(box, mesh, revolutions=1, fs=FS).states[:, 0]
    res = gc.simulate(box, mesh, duration=n / FS, fs=FS, steady_state=False,
                      initial_state=x0)
    return x0, res, _reference(box, mesh, x0, res.time)


def _assert_within(res, ref, n, bound=1e-6):
    for name, err in _errors(res, ref, n).items():
        assert err <= bound, (name, err)


N = 60  # samples: 1.2 ms, the cracked tooth's entry at t = 0 and a tooth exit


@pytest.fixture(scope="module")
def window(box, cracked):
    """The 2-revolution steady state and the reference from its state at t = 0."""
    steady = gc.simulate(box, cracked, revolutions=2, fs=FS)
    return steady, _reference(box, cracked, steady.states[:, 0], steady.time[:N])


def test_every_acceleration_of_simulate(box, cracked, window):
    """Both grids of simulate: a third of a sample (the steady state over 2
    revolutions steps the 5000 phases of the 3-revolution grid, 2 substeps of 3.3 us)
    and one interval per sample (a transient: 4 substeps of 5 us). Measured 9.1e-10
    (theta1_ddot) to 1.2e-7 (y1_ddot), and 5.6e-9 to 2.5e-7 (y1_ddot); with the CF4
    steps of 0.4.2 1.9e-9 to 1.8e-7 and 2.6e-9 to 7.3e-7; the reference at rtol 1e-11
    gives the same. The former tails (one frozen exponential per stiff
    rate) left 2.0e-6 to 8.0e-6 on the transient, and 4.9e-5 of theta_b_ddot on the
    steady state, whose 3.3 us substeps gave the 1.1e8 1/s mode no tail at all."""
    steady, ref = window
    transient = gc.simulate(box, cracked, duration=N / FS, fs=FS, steady_state=False,
                            initial_state=steady.states[:, 0])
    for res in (steady, transient):
        for name, err in _errors(res, ref, N).items():
            assert err <= 1e-6, (name, err)


def test_every_acceleration_on_a_coarse_curve(box):
    """A 256-point curve from samples, its jumps smoothed into steep ramps that the
    steppers cut every 0.8 us: the stiff modes lag a fast-moving stiffness there.
    Measured 2.3e-10 (theta_m_ddot) to 7.6e-7 (y1_ddot) over the first 100 samples (two
    ramps), after the check's rerun at 2.5 us (the rule's 5 us left 6.7e-6; the CF4
    steps of 0.4.2 9.8e-5, rerun at 1.33 us to 7.9e-7); the former tails left up to
    4.3e-4 of the shaft accelerations."""
    healthy = gc.mesh_stiffness(box.pair)
    a = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    curve = gc.MeshStiffness.from_samples(a, healthy(a), n_pinion=box.pair.n_pinion)
    _, res, ref = _transient(box, curve, 100)
    _assert_within(res, ref, 100)


def test_every_acceleration_on_a_finely_sampled_smooth_curve(box, fine_smooth_curve):
    """16384 samples of a smooth curve: a bend at every 2 us, one inside a stiff tail
    every few intervals. The tail's line keeps the tail's mean and ends on the
    stiffness at the sample; with the line through its quarter and three-quarter values
    a bend inside it moved the end by a share of the bend, which left 5.9e-6 of
    theta1_ddot's maximum at any substep (the step check warned at 0.74 us). Measured
    after the check's rerun at 1.33 us: at most 6e-7 (theta2_ddot)."""
    steady = gc.simulate(box, fine_smooth_curve, revolutions=1, fs=FS)
    ref = _reference(box, fine_smooth_curve, steady.states[:, 0], steady.time[:N])
    _assert_within(steady, ref, N)


def test_every_acceleration_of_the_loop(box, cracked, window):
    """gc.input_output_response steps its own grid (the loop's stepper and tail):
    measured 5.6e-9 to 2.5e-7 (CF4 in 0.4.2: 2.7e-9 to 7.3e-7), against 2.0e-6 to
    8.0e-6 with the former tails."""
    steady, ref = window
    x0 = steady.states[:, 0].copy()
    x0[6:] += 2 * np.pi * box.input_speed * box.rigid_body_mode
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    res = gc.input_output_response(box.ltv(cracked), steady.time[:N], u, x0)
    for name, err in _errors(res, ref, N).items():
        assert err <= 1e-6, (name, err)


def test_sample_just_after_a_tooth_entry(box, cracked):
    """A tooth entry 305 ns before a sample (sample 1197 of the 50 kHz record): the stiff
    couplings are still relaxing from the jump at the sample. Both steppers step that
    short last piece as one map of the tail's kind (exact for the relaxation). Measured
    over the 20 samples with the CF4 steps of 0.4.x: 4.1e-7 (y1_ddot), the shaft
    accelerations 1.1e-8 to 6.7e-8.
    The former frozen steps left 1.5e-6 to 5.7e-6 of the shaft accelerations, and a
    CF4 step over the 305 ns piece 6.5e-6 of theta_m_ddot's maximum at that sample."""
    j0 = 1187
    steady = gc.simulate(box, cracked, revolutions=1, fs=FS)
    t = steady.time[j0 : j0 + 20]
    ref = _reference(box, cracked, steady.states[:, j0], t)
    state = steady.states[:, j0].copy()
    w1 = 2 * np.pi * box.input_speed
    state[6:] += w1 * box.rigid_body_mode
    state[:6] += w1 * t[0] * box.rigid_body_mode
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    loop = gc.input_output_response(box.ltv(cracked), t, u, state)
    rows = [steady.output_labels.index(name) for name in ACCELERATIONS]
    for j, i in enumerate(rows):
        scale = np.max(np.abs(steady.outputs[i]))
        assert np.max(np.abs(steady.outputs[i][j0 : j0 + 20] - ref[j])) <= 1e-6 * scale
        assert np.max(np.abs(loop.outputs[i] - ref[j])) <= 1e-6 * scale


def test_every_acceleration_of_a_pinion_run_up(box, cracked):
    """The pinion law on a hard run-up (20 % more speed within 3 ms), against the same
    reference meshing at its own pinion angle (restarted where the angle crosses a
    tooth entry or exit). At the step rule's 4 us (a fixed angle at the 36 Hz reached):
    measured 6.0e-8 (theta2_ddot, theta_b_ddot) to 5.3e-7 (y1_ddot), and 1.2e-7 for
    theta1_ddot, which the full-state reference cannot resolve below 1e-5. The CF4
    steps of 0.4.2 left 1.2e-6 of y1_ddot at 4 us, and the step check reran at 2.9 us
    (4.4e-7); the former tails left 2.0e-6 to 2.5e-5 of the shaft accelerations."""
    steady = gc.simulate(box, cracked, revolutions=1, fs=FS)
    x0 = steady.states[:, 0].copy()
    t = np.arange(151) / FS
    w1 = 2 * np.pi * box.input_speed
    r = box.rigid_body_mode
    extra = (r @ box.mass_matrix() @ r) * 0.2 * w1 / t[-1]  # [N m]
    m1 = box.motor_torque + extra * np.minimum(1.0, 2 * t / t[-1])
    ref = _reference(box, cracked, x0, t, torque=m1, pinion=True)
    state = x0.copy()
    state[6:] += w1 * r
    u = np.vstack([m1, np.full(t.size, box.resolved_load_torque), 0 * t, 0 * t])
    res = gc.input_output_response(box.ltv(cracked, mesh_angle="pinion"), t, u, state)
    for name, err in _errors(res, ref, t.size).items():
        assert err <= 1e-6, (name, err)


@pytest.mark.parametrize("mesh_angle", ["nominal", "pinion"])
def test_every_acceleration_of_a_pi_speed_loop(box, cracked, mesh_angle):
    """The PI speed loop of the examples, its reference ramping by 5 % in 1.2 ms: the
    motor torque now follows the motor's speed, and the integrator is a state of the
    loop. Every acceleration, including the motor shaft's, which the feedback drives
    directly. Measured at the nominal angle 6.0e-9 (theta1_ddot) to 2.6e-7 (y1_ddot),
    at the pinion angle 8.1e-9 to 1.8e-7 (both laws step as the simulator; CF4 in
    0.4.2: 2.8e-9 to 8.0e-7 and 1.7e-8 to 4.5e-7)."""
    import control as ct

    r = box.rigid_body_mode
    inertia = r @ box.mass_matrix() @ r  # [kg m^2] reflected to the pinion shaft
    kp = inertia * 50.0  # crossover 50 rad/s
    ki = kp * 50.0 / 5
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    error = ct.summing_junction(inputs=["w_ref", "-theta_m_dot"], output="e", name="error")
    loop = ct.interconnect([box.ltv(cracked, mesh_angle=mesh_angle), pi, error],
                           inputs=["w_ref", "M2"], outputs=list(gc.OUTPUT_NAMES),
                           check_unused=False, name="loop")
    steady = gc.simulate(box, cracked, revolutions=1, fs=FS)
    t = steady.time[:N]
    w1 = 2 * np.pi * box.input_speed
    w_ref = w1 * (1 + 0.05 * t / t[-1])
    xi0 = box.motor_torque / ki  # the integrator holds the operating torque
    ref = _reference(box, cracked, steady.states[:, 0], t, pinion=mesh_angle == "pinion",
                     pi=(kp, ki, w_ref, xi0))
    x0 = steady.states[:, 0].copy()
    x0[6:] += w1 * r
    u = np.vstack([w_ref, np.full(t.size, box.resolved_load_torque)])
    res = gc.input_output_response(loop, t, u, np.append(x0, xi0))
    for name, err in _errors(res, ref, N).items():
        assert err <= 1e-6, (name, err)


@pytest.mark.parametrize("lag", [30e-9, 60e-9])
def test_every_acceleration_just_after_a_tooth_entry(box, cracked, lag):
    """A tooth enters ``lag`` before a sample: the sample sits in the boundary layer of
    the ``theta2 - theta_b`` coupling (1.1e8 1/s, 9 ns), where the shaft accelerations
    still carry how the stiff mode met the jump. The CF4 step ending at the entry left
    it on a lagging equilibrium: at 30 ns theta_b_ddot came out 1.3e-5 of its maximum
    off (6.7e-6 at half the substep), at 60 ns 5.2e-7. That piece now ends with the
    stiff tail: theta_b_ddot over the record measured 1.8e-8 and 7.3e-8 (simulate and
    the loop alike, 30 and 60 ns), every acceleration of either record within 3.1e-7
    (CF4 in 0.4.2: 6.5e-7)."""
    brk = cracked.breakpoints[1]  # [rad] the first tooth exit or entry after 0
    fast = box.replace(input_speed=brk / (2 * np.pi * (57 / FS - lag)))  # [Hz]
    x0, res, ref = _transient(fast, cracked, 70)
    state = x0.copy()
    state[6:] += 2 * np.pi * fast.input_speed * fast.rigid_body_mode
    u = [fast.motor_torque, fast.resolved_load_torque, 0.0, 0.0]
    loop = gc.input_output_response(fast.ltv(cracked), res.time, u, state)
    for out in (res, loop):
        _assert_within(out, ref, 70)


def test_every_acceleration_at_a_high_speed(box):
    """At 100 Hz the stiffness varies 3.3 times faster in time than at 30 Hz: the
    substeps shrink with the speed (a fixed angle of the pinion above 30 Hz). Measured
    6.7e-8 (theta1_ddot) at most for simulate and the loop alike (CF4 in 0.4.2: 1.4e-7
    of y1_ddot); with the 5 us of 30 Hz CF4 left 3.6e-6 of y1_ddot's maximum."""
    fast = box.replace(input_speed=100.0)
    cracked = gc.mesh_stiffness(fast.pair, crack=gc.Crack.from_fraction(fast.pair, 1.0))
    x0, res, ref = _transient(fast, cracked, N)
    state = x0.copy()
    state[6:] += 2 * np.pi * fast.input_speed * fast.rigid_body_mode
    u = [fast.motor_torque, fast.resolved_load_torque, 0.0, 0.0]
    loop = gc.input_output_response(fast.ltv(cracked), res.time, u, state)
    # substeps of 0.225 us (rate x substep = 24 for the 1.1e8 1/s coupling mode) still
    # end on the stiff tail: with the former threshold of 40 this left 7.9e-6
    short = gc.simulate(fast, cracked, duration=N / FS, fs=FS, steady_state=False,
                        initial_state=x0, max_substep=0.225e-6)
    for out in (res, loop, short):
        _assert_within(out, ref, N)


@pytest.mark.parametrize("lighter", [2.0, 5.0])
def test_every_acceleration_with_lighter_gears(box, lighter):
    """Gears 2 and 5 times lighter raise the mesh mode from 5.9 to 8.3 and 13.1 kHz: the
    substeps shrink with its square above 6.6 kHz (to 3.2 and 1.27 us). Measured
    1.3e-7 and 2.5e-8 (y1_ddot; CF4 in 0.4.2: 4.2e-7 and 2.3e-7); with the baseline's
    5 us CF4 left 3.8e-6 and 3.7e-5."""
    light = box.replace(pinion_mass=box.pinion_mass / lighter,
                        gear_mass=box.gear_mass / lighter,
                        pinion_inertia=box.pinion_inertia / lighter,
                        gear_inertia=box.gear_inertia / lighter)
    cracked = gc.mesh_stiffness(light.pair, crack=gc.Crack.from_fraction(light.pair, 1.0))
    _, res, ref = _transient(light, cracked, N)
    _assert_within(res, ref, N)


def test_max_substep_only_shortens_the_steps(box, cracked, window):
    """``max_substep`` is a tighter bound: at 2.5 us the transient comes closer to the
    reference (measured 6.9e-8 of the worst output against 2.5e-7 at the default 5 us),
    and a looser bound than the rule's changes nothing."""
    steady, ref = window
    x0 = steady.states[:, 0]

    def worst(**kw):
        res = gc.simulate(box, cracked, duration=N / FS, fs=FS, steady_state=False,
                          initial_state=x0, **kw)
        return max(_errors(res, ref, N).values()), res.outputs

    default, y_default = worst()
    fine, _ = worst(max_substep=2.5e-6)
    assert fine < default / 2
    assert np.array_equal(worst(max_substep=20e-6)[1], y_default)
    with pytest.raises(ValueError, match="Did you mean"):
        gc.simulate(box, cracked, revolutions=1, max_substep=5.0)


@pytest.mark.parametrize("lag", [50e-9, 100e-9])
def test_step_check_bounds_the_error_just_after_a_kink(box, lag):
    """A curve from 512 samples at 120 Hz, a sample ``lag`` after one of its kinks.

    The tail's map is exact to first order in a stiffness slope that stays one across
    it; a kink inside it left an error of about 1e-6 of the shaft accelerations that
    no substep shortened, while the step check, whose window kept the same tail, saw
    8e-8. Now every kink is cut at (the piece after it is one map of the tail's kind)
    and the check steps its window with the tail's maps split in two: the record is
    within its reported estimate (measured 0.86 and 1.04 of it with the CF4 steps of
    0.4.x; 1.1e-8 of y1_ddot at most with the step of 0.5.0), and far within the
    1e-6 target. The reference at rtol 1e-12: at 1e-10 its own error, 1.4e-7 and
    2.8e-7 of theta2_ddot here, would hide the record's."""
    healthy = gc.mesh_stiffness(box.pair)
    a = np.linspace(0, 2 * np.pi, 512, endpoint=False)
    curve = gc.MeshStiffness.from_samples(a, healthy(a), n_pinion=box.pair.n_pinion)
    fs = 200e3
    kink = curve.step_angles()[3]  # [rad] a kink of the first smoothed jump's ramp
    t_kink = kink / (2 * np.pi * 120.0)
    t_sample = np.ceil(t_kink * fs) / fs
    speed = kink / (2 * np.pi * (t_sample - lag))  # [Hz] about 120: the kink `lag` early
    fast = box.replace(input_speed=speed)
    x0 = gc.simulate(fast, curve, revolutions=1, fs=fs).states[:, 0]
    n = round(t_sample * fs) + 5
    res = gc.simulate(fast, curve, duration=n / fs, fs=fs, steady_state=False,
                      initial_state=x0)
    ref = _reference(fast, curve, x0, res.time, rtol=1e-12)
    errors = _errors(res, ref, n)
    assert max(errors.values()) <= 1e-6, errors
    assert max(errors.values()) <= 1.25 * res.step_error, (errors, res.step_error)
