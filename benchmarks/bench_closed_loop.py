"""Closed loops and changing speed: gc.input_output_response against python-control's
own simulation (LSODA with the analytic Jacobian) and against open-loop gc.simulate.

Two cases, each printed with its ratios measured in this run:

1. the PI speed loop of ``examples/plot_speed_control.py`` around the cracked gearbox
   (``mesh_angle="nominal"``), 0.5 s at 50 kHz;
2. a run-up by 20 % under the same PI loop with ``mesh_angle="pinion"``.

LSODA is far too slow to run 0.5 s here (minutes per millisecond of stiff loop at
tight tolerances), so it runs a window of ``--window`` seconds from the same state and
its time is scaled to the record length (cost per simulated second is constant for a
loop at steady speed). Both are checked against Radau at rtol 1e-10 on that window, so
the accuracy of each is printed beside its time.

gc.input_output_response and gc.simulate are timed as the shortest of ``--repeat`` runs
(3), LSODA once; both gearctrl calls include their step check (a window rerun with
substeps half as long), and the loop is also timed without it. Errors are shares of
the record's acceleration maximum, as the accuracy targets are stated.

Run: ``python benchmarks/bench_closed_loop.py [--window 0.004] [--rtol 1e-7] [--repeat 3]``;
``--case controllers`` runs the real-controller cases instead (digital PI, load steps,
anti-windup on a limited motor, a run-up from rest against LSODA), which
``benchmarks/bench_controllers.py`` holds.
"""

import argparse
import time

import control as ct
import numpy as np

import gearctrl as gc

FS = 50e3  # [Hz]


def setup(mesh_angle):
    box = gc.baseline()
    pair = box.pair
    cracked = gc.mesh_stiffness(pair, crack=gc.Crack.from_fraction(pair, 1.0))
    r = box.rigid_body_mode
    inertia = r @ box.mass_matrix() @ r  # [kg m^2] the train reflected to the pinion
    kp = inertia * 50.0  # crossover 50 rad/s, as in the example
    ki = kp * 50.0 / 5
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    error = ct.summing_junction(inputs=["w_ref", "-theta_m_dot"], output="e", name="error")
    ltv = box.ltv(cracked, mesh_angle=mesh_angle)
    loop = ct.interconnect([ltv, pi, error], inputs=["w_ref", "M2"],
                           outputs=["theta_m_dot", "theta1_dot", "y1_ddot", "M1"],
                           check_unused=False, name="loop")
    steady = gc.simulate(box, cracked, revolutions=1, fs=FS)
    w1 = 2 * np.pi * box.input_speed
    x0 = np.concatenate([steady.states[:, 0] + np.concatenate([np.zeros(6), w1 * r]),
                         [box.motor_torque / ki]])
    b_m1 = box.first_order_matrices()[1][:, gc.INPUT_NAMES.index("M1")]
    i_w = gc.STATE_NAMES.index("theta_m_dot")

    def jac(t, x):
        out = np.zeros((13, 13))
        out[:12, :12] = ltv.state_matrix(t, x[:12])
        out[:12, i_w] -= kp * b_m1
        out[:12, 12] = ki * b_m1
        out[12, i_w] = -1.0
        return out

    return box, cracked, loop, x0, jac, w1


def setup_rigid(box):
    """The free rotation of the drive train per radian of the pinion (a shift along it
    changes no deflection)."""
    return box.rigid_body_mode


def inputs(box, t, w1, ramp):
    ref = w1 * (1 + 0.2 * np.minimum(1.0, t / 0.25)) if ramp else np.full(t.size, w1)
    return np.vstack([ref, np.full(t.size, box.resolved_load_torque)])


def timed(fn, repeat=1):
    """The result and the shortest wall time of ``repeat`` runs [s] (the machine's other
    load only ever adds time)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def case(name, mesh_angle, ramp, window, rtol, repeat):
    box, cracked, loop, x0, jac, w1 = setup(mesh_angle)
    t = np.arange(round(0.5 * FS)) / FS
    u = inputs(box, t, w1, ramp)
    res, t_gc = timed(lambda: gc.input_output_response(loop, t, u, x0, return_states=True),
                      repeat)
    _, t_off = timed(lambda: gc.input_output_response(loop, t, u, x0, step_check=False),
                     repeat)
    _, t_open = timed(lambda: gc.simulate(box, cracked, duration=0.5, fs=FS), repeat)
    # the window: late in the record (the run-up is then at speed), from gc's state
    j0 = t.size - round(window * FS) - 1
    tw, uw, xw = t[j0:], u[:, j0:], res.states[:, j0]
    # neither law depends on whole turns of the drive train (K r = C r = 0): start the
    # window with the angles within the first turn. Else the stiff solver's tolerance,
    # relative to a 100 rad angle, is 1e-8 rad, coarser than the vibration it should
    # resolve
    turns = np.floor(xw[gc.STATE_NAMES.index("theta1")] / (2 * np.pi))
    xw = xw.copy()
    xw[:6] -= 2 * np.pi * turns * setup_rigid(box)
    # and at 0.5 s the spacing of doubles stops the stiff solver short at a tooth entry:
    # the pinion law does not depend on absolute time, so its window starts at t = 0;
    # the nominal law repeats every revolution, so its window starts in the first one
    if mesh_angle == "pinion":
        tw = tw - tw[0]
    else:
        tw = tw - np.floor(tw[0] * box.input_speed) / box.input_speed
    kwargs = {"jac": jac, "atol": 1e-14}
    ref, _ = timed(lambda: ct.input_output_response(
        loop, tw, uw, xw, solve_ivp_method="Radau", solve_ivp_kwargs={**kwargs, "rtol": 1e-10}))
    lso, t_lsoda = timed(lambda: ct.input_output_response(
        loop, tw, uw, xw, solve_ivp_method="LSODA", solve_ivp_kwargs={**kwargs, "rtol": rtol}))
    gcw = gc.input_output_response(loop, tw, uw, xw)
    i = list(res.output_labels).index("y1_ddot")
    # errors as shares of the acceleration maximum of the record (the window may fall
    # where the acceleration is a tenth of it; its own maximum is printed too)
    scale = np.max(np.abs(res.outputs[i]))
    window_max = np.max(np.abs(ref.outputs[i]))
    err_gc = np.max(np.abs(gcw.outputs[i] - ref.outputs[i])) / scale
    err_ls = np.max(np.abs(lso.outputs[i] - ref.outputs[i])) / scale
    lsoda_per_record = t_lsoda * (t.size - 1) / (tw.size - 1)
    print(f"\n{name} ({mesh_angle}), 0.5 s at 50 kHz, {res.message}")
    print(f"  errors: shares of the record's y1_ddot maximum (the window's is "
          f"{window_max / scale:.2f} of it)")
    print(f"  gc.input_output_response      {t_gc:8.3f} s   y1_ddot error {err_gc:.1e}")
    print(f"  LSODA rtol {rtol:g}, analytic jac {lsoda_per_record:8.1f} s   y1_ddot error "
          f"{err_ls:.1e}  (measured {t_lsoda:.2f} s over {window * 1e3:g} ms, scaled)")
    print(f"  without its step check        {t_off:8.3f} s   (the check costs "
          f"{t_gc / t_off:.2f}x)")
    print(f"  open-loop gc.simulate         {t_open:8.3f} s   (with its step check)")
    print(f"  ratio LSODA / gc              {lsoda_per_record / t_gc:8.0f}x  (target >= 300x)")
    print(f"  ratio gc / open-loop simulate {t_gc / t_open:8.1f}x  (target <= 3x)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--window", type=float, default=0.004, help="[s] LSODA window")
    parser.add_argument("--rtol", type=float, default=1e-7, help="LSODA rtol")
    parser.add_argument("--case", choices=["both", "nominal", "pinion", "controllers"],
                        default="both",
                        help="controllers: the real-controller cases (bench_controllers.py)")
    parser.add_argument("--repeat", type=int, default=3,
                        help="runs of gc and of simulate; the shortest time is printed")
    args = parser.parse_args()
    if args.case == "controllers":
        import bench_controllers  # beside this file

        bench_controllers.main(["--repeat", str(args.repeat)])
        return
    if args.case in ("both", "nominal"):
        case("PI speed loop", "nominal", False, args.window, args.rtol, args.repeat)
    if args.case in ("both", "pinion"):
        case("PI run-up by 20 %", "pinion", True, args.window, args.rtol, args.repeat)


if __name__ == "__main__":
    main()
