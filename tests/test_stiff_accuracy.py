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

FS = 50e3  # [Hz]
ACCELERATIONS = [n for n in gc.OUTPUT_NAMES if n.endswith("_ddot")]


@pytest.fixture(scope="module")
def box():
    return gc.baseline()


@pytest.fixture(scope="module")
def cracked(box):
    return gc.mesh_stiffness(box.pair, crack=gc.Crack.from_fraction(box.pair, 1.0))


def _reference(box, mesh, x0, t, *, rtol=1e-10):
    """Accelerations (6, n) from Radau in ``[rho, p]`` coordinates, at the operating
    inputs, restarted at every jump and kink of the curve (``mesh.step_angles()``)."""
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
    m_w = shape.T @ mass @ shape
    u = np.array([box.motor_torque, box.resolved_load_torque, 0.0, 0.0])
    f_w = shape.T @ box.input_matrix() @ u
    m_inv = np.linalg.inv(m_w)
    f = box.input_speed
    mu = box.mesh_damping_factor

    def accel(tt, w, v):
        k = mesh(2 * np.pi * f * tt)
        return m_inv @ (f_w - (c0 + mu * k * gg) @ v - (k0 + k * gg) @ w)

    def rhs(tt, z):
        return np.concatenate([z[6:], accel(tt, z[:6], z[6:])])

    def jac(tt, z):
        k = mesh(2 * np.pi * f * tt)
        out = np.zeros((12, 12))
        out[:6, 6:] = np.eye(6)
        out[6:, :6] = -m_inv @ (k0 + k * gg)
        out[6:, 6:] = -m_inv @ (c0 + mu * k * gg)
        return out

    proj = np.linalg.solve(shape, np.eye(6))
    z = np.concatenate([proj @ x0[:6], proj @ x0[6:]])
    z[6] += 2 * np.pi * f  # the rotation at the input speed
    scale = np.maximum(np.abs(z), 1e-12)
    revs = np.arange(int(np.ceil(t[-1] * f)) + 1)
    cuts = (mesh.step_angles()[None, :] / (2 * np.pi) + revs[:, None]).ravel() / f
    edges = np.concatenate([[t[0]], np.sort(cuts[(cuts > t[0]) & (cuts < t[-1])]), [t[-1]]])
    acc = np.empty((6, t.size))
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        sol = scipy.integrate.solve_ivp(rhs, (a, b), z, method="Radau", jac=jac, rtol=rtol,
                                        atol=1e-3 * rtol * scale, dense_output=True)
        assert sol.success, sol.message
        sel = (t >= a) & (t <= b)
        for i in np.flatnonzero(sel):
            zz = sol.sol(t[i])
            # at a sample on a jump the stiffness is the one after it, as simulate takes
            acc[:, i] = shape @ accel(t[i], zz[:6], zz[6:])
        z = sol.y[:, -1]
    return acc


def _errors(res, ref, n):
    rows = [res.output_labels.index(name) for name in ACCELERATIONS]
    return {name: float(np.abs(res.outputs[i][:n] - ref[j]).max() / np.abs(ref[j]).max())
            for j, (name, i) in enumerate(zip(ACCELERATIONS, rows, strict=True))}


N = 60  # samples: 1.2 ms, the cracked tooth's entry at t = 0 and a tooth exit


@pytest.fixture(scope="module")
def window(box, cracked):
    """The 2-revolution steady state and the reference from its state at t = 0."""
    steady = gc.simulate(box, cracked, revolutions=2, fs=FS)
    return steady, _reference(box, cracked, steady.states[:, 0], steady.time[:N])


def test_every_acceleration_of_simulate(box, cracked, window):
    """Both grids of simulate: a third of a sample (the steady state over 2
    revolutions steps the 5000 phases of the 3-revolution grid, 2 substeps of 3.3 us)
    and one interval per sample (a transient: 4 substeps of 5 us). Measured 1.8e-9
    (theta1_ddot) to 1.8e-7 (y1_ddot), and 2.7e-9 to 7.3e-7 (y1_ddot); the reference
    at rtol 1e-11 gives the same. The former tails (one frozen exponential per stiff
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
    Measured 4e-10 (theta1_ddot) to 2.9e-7 (y1_ddot) over the first 100 samples (two
    ramps); the former tails left up to 4.3e-4 of the shaft accelerations."""
    healthy = gc.mesh_stiffness(box.pair)
    a = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    curve = gc.MeshStiffness.from_samples(a, healthy(a), n_pinion=box.pair.n_pinion)
    n = 100
    x0 = gc.simulate(box, curve, revolutions=1, fs=FS).states[:, 0]
    res = gc.simulate(box, curve, duration=n / FS, fs=FS, steady_state=False,
                      initial_state=x0)
    ref = _reference(box, curve, x0, res.time)
    for name, err in _errors(res, ref, n).items():
        assert err <= 1e-6, (name, err)


def test_every_acceleration_of_the_loop(box, cracked, window):
    """gc.input_output_response steps its own grid (the loop's stepper and tail):
    measured 2.7e-9 to 7.3e-7, against 2.0e-6 to 8.0e-6 with the former tails."""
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
    over the 20 samples: 4.1e-7 (y1_ddot), the shaft accelerations 1.1e-8 to 6.7e-8.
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
