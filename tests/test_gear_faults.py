"""Gear-tooth faults in simulations, the gear-shaft TSA and studies.

A fault on a gear tooth repeats once per gear revolution, and the mesh stiffness curve
repeats over the hunting period, ``R = n_gear / gcd(n_pinion, n_gear)`` pinion
revolutions (48 for the 19/48 baseline). Known answers: a curve of one revolution copied
R times (and a gear fault of size 0) gives the one-revolution response; a stiff Radau
reference of the full 12-state model (slow); the steady state repeats over R
revolutions and not over one; the monodromy over R revolutions is the R-th power of the
one-revolution one; the gear-shaft TSA of a synthetic gear-periodic record recovers the
waveform.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np
import pytest
import scipy.integrate

import gearctrl as gc
from gearctrl.gearbox import OUTPUT_NAMES
from gearctrl.indicators import window_features
from gearctrl.mesh import Crack, MeshStiffness, mesh_stiffness
from gearctrl.signals import mesh_cycle_window, residual_signal, tsa
from gearctrl.simulation import GearboxLTV, monodromy, steady_revolution
from gearctrl.stability import floquet, speed_sweep

BOX = gc.baseline()
PAIR = BOX.pair
N1, N2 = PAIR.n_pinion, PAIR.n_gear
HUNT = N2 // math.gcd(N1, N2)  # 48 pinion revolutions
FS = 60e3  # [Hz] 2000 samples per revolution at 30 Hz: the grids of 1 and R revolutions agree


@pytest.fixture(scope="module")
def healthy():
    return mesh_stiffness(PAIR)


@pytest.fixture(scope="module")
def gear_crack():
    # gear tooth 0 is in contact during the first mesh periods (and every 48 after)
    return mesh_stiffness(PAIR, faults=[Crack(2e-3, wheel="gear", tooth=0)])


def tiled(mesh: MeshStiffness, reps: int) -> MeshStiffness:
    """The one-revolution ``mesh`` as a curve over ``reps`` revolutions."""
    shift = 2.0 * np.pi * np.arange(reps)[:, None]
    return MeshStiffness(
        angle=(mesh.angle[None, :] + shift).ravel(),
        stiffness=np.tile(mesh.stiffness, reps),
        pair_stiffness=np.tile(mesh.pair_stiffness, (1, reps)),
        n_pinion=mesh.n_pinion,
        contact_ratio=mesh.contact_ratio,
        breakpoints=(mesh.breakpoints[None, :] + shift).ravel(),
        pair=mesh.pair,
        revolutions=reps,
    )


def rel(a, b):
    """Largest error of ``a`` per output, relative to the largest ``|b|``."""
    a, b = np.asarray(a), np.asarray(b)
    return float((np.abs(a - b).max(axis=-1) / np.abs(b).max(axis=-1)).max())


# -- the hunting period in the simulator ----------------------------------------------
def test_a_curve_copied_over_three_revolutions_gives_the_same_response(healthy):
    k3 = tiled(healthy, 3)
    outputs = ["y1_ddot", "delta", "theta1_ddot"]
    for steady in (False, True):
        one = gc.simulate(BOX, healthy, revolutions=4, fs=FS, outputs=outputs,
                          steady_state=steady, return_states=False)
        three = gc.simulate(BOX, k3, revolutions=4, fs=FS, outputs=outputs,
                            steady_state=steady, return_states=False)
        # the same maps composed over another period: round-off. theta1_ddot is the
        # difference of large coupling torques (1e-10, any quantum of the map sharing);
        # the steady state solves (I - Phi) z0 = gamma, whose state is dominated by the
        # static twist of the couplings (multiplier 0.997 per revolution): its round-off
        # of 1e-11 is 4e-9 of the small vibration outputs, for one revolution's Phi as
        # for three (measured: 3.7e-9).
        if steady:
            assert rel(three.outputs, one.outputs) < 2e-8
        else:
            assert rel(three.outputs[:2], one.outputs[:2]) < 1e-11
            assert rel(three.outputs[2], one.outputs[2]) < 5e-10


def test_a_gear_fault_of_size_zero_is_healthy(healthy):
    null = mesh_stiffness(PAIR, faults=[Crack(0.0, wheel="gear", tooth=7)])
    assert null.revolutions == HUNT
    one = gc.simulate(BOX, healthy, revolutions=2, fs=FS, outputs=["y1_ddot", "delta"],
                      steady_state=False, return_states=False)
    hunt = gc.simulate(BOX, null, revolutions=2, fs=FS, outputs=["y1_ddot", "delta"],
                       steady_state=False, return_states=False)
    assert rel(hunt.outputs, one.outputs) < 1e-10


def test_batch_of_one_revolution_and_hunting_period_curves(healthy, gear_crack):
    kp = mesh_stiffness(PAIR, crack=Crack(2e-3))
    # the batch's machinery at the same substeps: without the step check, which may
    # shorten the batch's substeps for its deepest crack and not those of a curve alone
    batch = gc.simulate_batch(BOX, [kp, gear_crack], revolutions=3, outputs="delta",
                              steady_state=False, step_check=False)
    for i, mesh in enumerate([kp, gear_crack]):
        alone = gc.simulate(BOX, mesh, revolutions=3, outputs="delta", steady_state=False,
                            step_check=False)
        assert rel(batch.outputs[i], alone.outputs) < 1e-10


def test_steady_state_repeats_over_the_hunting_period_only(gear_crack):
    fs = 20e3  # 2000 / 3 samples per revolution: 32000 samples per hunting period
    per_hunt = round(fs * HUNT / BOX.input_speed)
    res = gc.simulate(BOX, gear_crack, duration=(per_hunt + 700) / fs, fs=fs,
                      outputs="delta", return_states=False)
    x = res.outputs
    # x is tiled from one period by construction, so check the period against a
    # transient started on the periodic state at t = 0 and run for a whole period
    moved = gc.simulate(BOX, gear_crack, duration=(per_hunt + 700) / fs, fs=fs,
                        outputs="delta", steady_state=False,
                        initial_state=gc.simulate(BOX, gear_crack, duration=1 / fs,
                                                  fs=fs).states[:, 0])
    assert rel(moved.outputs[per_hunt:], x[:700]) < 1e-7
    assert rel(moved.outputs, x) < 1e-7
    # a gear fault is not periodic in one pinion revolution (2000/3 samples do not
    # even fall on the same phases): the revolution after the fault's differs
    per_rev3 = round(3 * fs / BOX.input_speed)  # 3 revolutions = 2000 samples
    healthy_part = x[per_rev3: per_rev3 + 700]
    assert rel(healthy_part, x[:700]) > 1e-3


def test_monodromy_and_floquet_over_the_period(healthy):
    k3 = tiled(healthy, 3)
    # on the intervals of fs (the same for both): the same maps, round-off; relative to
    # the largest entry (the fast modes' entries are round-off, ~1e-16)
    p1, p3 = monodromy(BOX, healthy, fs=FS), monodromy(BOX, k3, fs=FS)
    assert np.abs(p3 - p1 @ p1 @ p1).max() < 1e-10 * np.abs(p3).max()
    # the default grids differ (intervals of 8 CF4 steps over several revolutions):
    # the accuracy of the scheme (measured 5e-9)
    p1, p3 = monodromy(BOX, healthy), monodromy(BOX, k3)
    assert np.abs(p3 - p1 @ p1 @ p1).max() < 3e-8 * np.abs(p3).max()
    f1, f3 = floquet(BOX, healthy, fs=FS), floquet(BOX, k3, fs=FS)
    assert f3.period == pytest.approx(3.0 / BOX.input_speed, rel=1e-15)
    # the resolved exponents (the slow coupling twist) are the same
    np.testing.assert_allclose(f3.exponents[:2].real, f1.exponents[:2].real, rtol=1e-8)
    assert f3.max_multiplier == pytest.approx(f1.max_multiplier**3, rel=1e-9)


def test_steady_revolution_spans_the_period(healthy):
    k3 = tiled(healthy, 3)
    one = steady_revolution(BOX, healthy, ["y1_ddot"], 2052, 2)
    three = steady_revolution(BOX, k3, ["y1_ddot"], 2052, 2)
    assert three.shape == (1, 3 * 2052)
    assert rel(three, np.tile(one, 3)) < 2e-8


def test_what_still_takes_one_revolution_says_so(gear_crack):
    with pytest.raises(ValueError, match=r"speed_sweep takes curves of one pinion"):
        speed_sweep(BOX, gear_crack, [30.0])
    assert GearboxLTV(BOX, gear_crack, mesh_angle="pinion").mesh is gear_crack


def test_closed_loop_over_the_hunting_period(healthy, gear_crack):
    """gc.input_output_response with the nominal law follows the curve's own period:
    a curve copied over three revolutions gives the one-revolution response, and a gear
    crack over its 48 revolutions gives gc.simulate's (before, maps reused per
    revolution were 8 % off in delta)."""
    u = [BOX.motor_torque, BOX.resolved_load_torque, 0.0, 0.0]
    w1 = 2 * np.pi * BOX.input_speed
    for curve, other in ((tiled(healthy, 3), healthy), (gear_crack, None)):
        steady = gc.simulate(BOX, curve, revolutions=7, fs=FS)
        x0 = steady.states[:, 0].copy()
        x0[6:] += w1 * BOX.rigid_body_mode
        res = gc.input_output_response(GearboxLTV(BOX, curve), steady.time, u, x0)
        # the vibration outputs (simulate's angles leave out the rigid rotation)
        rows = [steady.output_labels.index(name) for name in
                ("y1", "y2_dot", "delta", "y1_ddot", "theta1_ddot", "theta_m_ddot")]
        # two exact discretisations on grids of other lengths: measured 2e-8 and 4e-8
        assert rel(res.outputs[rows], steady.outputs[rows]) < 2e-7
        if other is not None:
            again = gc.input_output_response(GearboxLTV(BOX, other), steady.time, u, x0)
            assert rel(res.outputs[rows], again.outputs[rows]) < 1e-9


@pytest.mark.slow
def test_gear_fault_matches_a_stiff_radau_reference(healthy, gear_crack):
    """60 samples at 50 kHz from the steady state, while gear tooth 0 is in contact.

    Measured: y1 7e-10 of its maximum, delta 7e-9, y1_ddot 6.8e-7 (Radau, rtol 1e-10,
    restarted at every sample angle of the curve; about two minutes).
    """
    fs, n = 50e3, 60
    x0 = gc.simulate(BOX, gear_crack, duration=n / fs, fs=fs).states[:, 0]
    res = gc.simulate(BOX, gear_crack, duration=n / fs, fs=fs, steady_state=False,
                      initial_state=x0)
    m = GearboxLTV(BOX, healthy).affine_matrices()  # matrices affine in k, any curve
    u = np.array([BOX.motor_torque, BOX.resolved_load_torque, 0.0, 0.0])
    f, t = BOX.input_speed, res.time

    def a(s):
        return m.a0 + float(gear_crack.at_time(s, f)) * m.a1

    cuts = np.union1d(gear_crack.breakpoints, gear_crack.angle) / (2 * np.pi * f)
    edges = np.concatenate([[0.0], cuts[(cuts > 0) & (cuts < t[-1])], [t[-1]]])
    states, x = np.empty((12, t.size)), x0.copy()
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        sel = (t >= lo) & (t < hi)
        sol = scipy.integrate.solve_ivp(lambda s, z: a(s) @ z + m.b @ u, (lo, hi), x,
                                        method="Radau", jac=lambda s, z: a(s), rtol=1e-10,
                                        atol=1e-15, t_eval=np.append(t[sel], hi))
        assert sol.success, sol.message
        states[:, sel], x = sol.y[:, :-1], sol.y[:, -1]
    states[:, -1] = x
    k = gear_crack.at_time(t, f)
    ref = m.c0 @ states + k * (m.c1 @ states) + (m.d @ u)[:, None]
    for name in ("y1", "delta", "y1_ddot"):
        got = res.outputs[res.output_labels.index(name)]
        assert rel(got, ref[OUTPUT_NAMES.index(name)]) < 1e-6, name


# -- the TSA on the gear shaft ----------------------------------------------------------
def gear_waveform(theta):
    """[m/s^2] A gear-periodic signal: gear mesh orders 48 and 96 and a bump where gear
    tooth 7 meshes (half-way through its mesh period)."""
    bump = np.angle(np.exp(1j * (theta - 2 * np.pi * 7.5 / N2)))
    return (np.cos(N2 * theta) + 0.3 * np.cos(2 * N2 * theta + 0.4)
            + 0.5 * np.exp(-((bump / 0.05) ** 2)))


def test_tsa_on_the_gear_shaft_with_non_integer_samples_per_revolution():
    f_in, fs = 30.0, 20e3
    f_gear = f_in * N1 / N2  # [Hz] 11.875: 1684.2 samples per gear revolution
    n = math.ceil(fs * 2 * HUNT / f_in) + 2  # two hunting periods (38 gear revolutions)
    t = np.arange(n) / fs
    theta = 2 * np.pi * f_gear * t
    # a pinion order (3, i.e. gear order 7.58) cancels over whole hunting periods
    x = gear_waveform(theta) + 0.7 * np.cos(3 * 2 * np.pi * f_in * t)
    res = tsa(x, fs, f_gear, points_per_revolution=4096)
    assert res.n_revolutions == 2 * N1
    assert np.abs(res.signal - gear_waveform(res.angle)).max() < 3e-5  # spline error
    # the angle path (computed order tracking on the gear angle) gives the same average
    by_angle = tsa(x, fs, angle=theta, points_per_revolution=4096)
    assert np.abs(by_angle.signal - res.signal).max() < 1e-10
    # not a whole hunting period: the pinion order leaves 1/37 of its amplitude
    short = tsa(x, fs, f_gear, points_per_revolution=4096, n_revolutions=2 * N1 - 1)
    assert np.abs(short.signal - gear_waveform(short.angle)).max() > 5e-3
    # noise falls as 1 / sqrt(revolutions) (white noise on 2052 x 48 / 19 = 5184 points
    # per gear revolution: averaged as it is, no resampling)
    fs = 2052 * f_in
    t = np.arange(round(fs * 2 * HUNT / f_in)) / fs
    noise = np.random.default_rng(7).normal(0.0, 1.0, t.size)
    avg = tsa(gear_waveform(2 * np.pi * f_gear * t) + noise, fs, f_gear)
    assert avg.points_per_revolution == 5184 and avg.n_revolutions == 38
    err = avg.signal - gear_waveform(avg.angle)
    assert err.std() == pytest.approx(1 / math.sqrt(38), rel=0.05)


# -- studies over gear faults -----------------------------------------------------------
SMALL = gc.configuration(20, 30)  # hunting period: 3 pinion = 2 gear revolutions
COMMON = dict(snr_db=[10.0], indicators=["rms", "kurtosis", "fm4"], realizations=3,
              revolutions=3, rng=2, progress=False)


def gear_sweep():
    q = Crack.centre_line_depth(SMALL.pair, wheel="gear")
    return {"gear crack": [Crack(d, wheel="gear", tooth=3) for d in (0.0, 0.5 * q, q)]}


def test_gear_study_windows_the_faulted_gear_tooth():
    res = gc.run_study([SMALL], faults=gear_sweep(), **COMMON)
    assert res.options["faults"]["gear crack"]["wheel"] == "gear"
    # the case itself, by hand: one hunting period, the gear average, the window
    crack = gear_sweep()["gear crack"][2]
    mesh = mesh_stiffness(SMALL.pair, faults=[crack])
    assert mesh.revolutions == 3
    period = steady_revolution(SMALL, mesh, ["y1_ddot"], 2060, 4)[0]  # 2060 = 20 x 103
    gear_avg = period.reshape(2, 2060 * 30 // 20).mean(axis=0)
    by_hand = window_features(gear_avg, 30, indicators=["rms"], tooth=3)["rms"]
    rows = [r for r in res.clean if r[2] == "gear crack" and r[3] == crack.depth
            and r[4] == "rms"]
    assert len(rows) == 1 and rows[0][-1] == pytest.approx(float(by_hand), rel=1e-12)
    # the fault shows where gear tooth 3 meshes: the residual's peak is in its window
    resid = residual_signal(gear_avg, 30)
    window = mesh_cycle_window(resid, n_teeth=30, tooth=3, cycles=3)
    assert np.abs(window).max() == pytest.approx(np.abs(resid).max())
    # the healthy gear average leaves no more in the residual than the pinion average
    # (1.7e-5 of the maximum: the curve's 4096 samples per revolution are not a whole
    # number per mesh period of 20 teeth)
    one_rev = steady_revolution(SMALL, mesh_stiffness(SMALL.pair), ["y1_ddot"], 2060, 4)[0]
    healthy_avg = np.tile(one_rev, 3).reshape(2, -1).mean(axis=0)
    on_pinion = np.abs(residual_signal(one_rev, 20)).max() / np.abs(one_rev).max()
    on_gear = np.abs(residual_signal(healthy_avg, 30)).max() / np.abs(healthy_avg).max()
    assert on_gear < 1.01 * on_pinion < 3e-5
    assert np.abs(resid).max() > 100 * on_gear * np.abs(healthy_avg).max()
    # rms rises with the crack, realisations and noise-free alike
    _, rms = res.values(configuration="20/30", input_speed=30.0, snr_db=10.0,
                        indicator="rms", fault_type="gear crack")
    assert rms.shape == (3, 3)
    assert rms[:, 2].mean() > rms[:, 0].mean()


def test_gear_study_seeds_store_and_executors(tmp_path):
    import concurrent.futures as cf

    faults = {**gear_sweep(), "pinion crack": [Crack(0.0, tooth=3), Crack(1e-3, tooth=3)]}
    db = tmp_path / "gear.sqlite"
    first = gc.run_study([SMALL], faults=faults, store=db, **COMMON)
    again = gc.run_study([SMALL], faults=faults, store=db, **COMMON)
    assert again.n_computed == 0 and again.n_reused == first.n_computed == 5
    assert again.to_csv() == first.to_csv()
    with cf.ThreadPoolExecutor(2) as pool:
        pooled = gc.run_study([SMALL], faults=faults, executor=pool, **COMMON)
    assert pooled.to_csv() == first.to_csv()
    # the gear type's healthy reference is its own case (gear-shaft TSA), the pinion
    # type's is the crack study's healthy case
    crack_study = gc.run_study([SMALL], crack_depths=[0.0], crack_tooth=3, **COMMON)
    _, h_pin = first.values(configuration="20/30", input_speed=30.0, snr_db=10.0,
                            indicator="rms", fault_type="pinion crack")
    _, h_gear = first.values(configuration="20/30", input_speed=30.0, snr_db=10.0,
                             indicator="rms", fault_type="gear crack")
    _, h_crack = crack_study.values(configuration="20/30", input_speed=30.0, snr_db=10.0,
                                    indicator="rms")
    assert np.array_equal(h_pin[:, 0], h_crack[:, 0])
    assert not np.array_equal(h_gear[:, 0], h_crack[:, 0])


def test_steady_revolutions_of_curves_over_other_periods_are_refused(healthy, gear_crack):
    from gearctrl.simulation import steady_revolutions

    with pytest.raises(ValueError, match=r"same number of revolutions, got \[1, 48\]"):
        steady_revolutions(BOX, [healthy, gear_crack], ["y1_ddot"], 2052, 2)
    with pytest.raises(ValueError, match="at least one"):
        steady_revolutions(BOX, [], ["y1_ddot"], 2052, 2)


@pytest.mark.slow  # Radau on the pinion law takes about 2 minutes
def test_pinion_law_over_the_hunting_period_matches_radau(gear_crack):
    """The pinion law reads a gear-fault curve over its 48 revolutions (its tooth
    entries and exits per period of the curve): 100 samples at 50 kHz while gear tooth
    0 is in contact, against python-control's Radau at rtol 1e-10 with the analytic
    Jacobian. Measured 1.3e-7 of the acceleration maximum."""
    fs = 50e3
    steady = gc.simulate(BOX, gear_crack, revolutions=1, fs=fs)
    x0 = steady.states[:, 0].copy()
    x0[6:] += 2 * np.pi * BOX.input_speed * BOX.rigid_body_mode
    ltv = GearboxLTV(BOX, gear_crack, mesh_angle="pinion")
    t = steady.time[:100]
    u = [BOX.motor_torque, BOX.resolved_load_torque, 0.0, 0.0]
    ref = ct.input_output_response(ltv, t, u, x0, solve_ivp_method="Radau",
                                   solve_ivp_kwargs={"jac": ltv.state_matrix, "rtol": 1e-10,
                                                     "atol": 1e-14}).outputs
    res = gc.input_output_response(ltv, t, u, x0)
    i = res.output_labels.index("y1_ddot")
    scale = np.max(np.abs(steady.outputs[steady.output_labels.index("y1_ddot")]))
    assert np.max(np.abs(res.outputs[i] - ref[i])) <= 1e-6 * scale
