"""Real controllers on the exact path: what a digital, saturating, load-stepped loop costs
against the plain continuous PI loop, measured in the same run; and a run-up from rest
against python-control's LSODA with the analytic Jacobian on the same loop.

Cases, 0.5 s at 50 kHz around the cracked baseline (PI crossover 50 rad/s):

1. the continuous PI loop, constant inputs (the baseline of the ratios);
2. a 10 % load-torque step at 0.25 s (target <= 1.5x case 1);
3. a load torque that changes at every time point (1 % random, target <= 3x);
4. the digital PI at 5 kHz (``ct.c2d``; target <= 2x case 1);
5. the digital PI with back-calculation anti-windup on a motor limited to 13 N m, the
   limit active a fifth of the record or more (target <= 3x case 4);
6. the continuous PI with the same limit, switching inside the intervals (against 1);
7. a run-up from rest to 30 Hz under ``mesh_angle="pinion"`` (ramped reference), against
   LSODA (rtol 1e-7, analytic Jacobian) timed over a short window in the middle of each
   fifth of the record and scaled to that fifth (its cost per simulated second varies
   along the run-up, most on the ramp where the torque limit switches, so one window
   prices the record only by chance; target >= 300x).

gearctrl's times are the shortest of ``--repeat`` runs (CPU time of this process, which
the machine's other load disturbs least); LSODA once.

Run: ``python benchmarks/bench_controllers.py [--repeat 3] [--window 0.002]``.
"""

import argparse
import os
import platform
import time
import warnings

import control as ct
import numpy as np
import scipy

import gearctrl as gc

FS = 50e3  # [Hz]
DURATION = 0.5  # [s]
TS = 2e-4  # [s] the digital controller's sampling time
LIMIT = 13.0  # [N m] the motor's torque limit
SEGMENTS = 5  # parts of the run-up record, each priced by one LSODA window


def timed(fn, repeat):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return out, best


def parts(box):
    r = box.rigid_body_mode
    inertia = r @ box.mass_matrix() @ r
    kp = inertia * 50.0
    ki = kp * 50.0 / 5
    error = ct.summing_junction(inputs=["w_ref", "-theta_m_dot"], output="e", name="error")
    return kp, ki, error


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--window", type=float, default=0.01, help="[s] LSODA windows")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore", UserWarning)  # python-control's unused signals
    print("gearctrl controller benchmark")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"numpy {np.__version__}, scipy {scipy.__version__}, control {ct.__version__}")
    box = gc.baseline()
    pair = box.pair
    mesh = gc.mesh_stiffness(pair, crack=gc.Crack.from_fraction(pair, 1.0))
    ltv = box.ltv(mesh)
    kp, ki, error = parts(box)
    t = np.arange(round(DURATION * FS)) / FS
    w1 = 2 * np.pi * box.input_speed
    steady = gc.simulate(box, mesh, revolutions=1, fs=FS)
    x_box = steady.states[:, 0] + np.r_[np.zeros(6), w1 * box.rigid_body_mode]
    load = np.full(t.size, box.resolved_load_torque)
    u = np.vstack([np.full(t.size, w1), load])
    pi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1", states="xi", name="pi")
    loop = ct.interconnect([ltv, pi, error], inputs=["w_ref", "M2"], outputs="theta_m_dot",
                           check_unused=False)
    x0 = np.r_[x_box, box.motor_torque / ki]
    rows = []

    def case(name, sys, inputs, x_start, base=None, target=None):
        res, sec = timed(lambda: gc.input_output_response(sys, t, inputs, x_start), args.repeat)
        ratio = "" if base is None else f"{sec / base:6.2f}x" + (
            f" (target <= {target:g}x)" if target else "")
        print(f"  {name:58s} {sec:7.3f} s  {ratio}")
        rows.append((name, sec))
        return res, sec

    print(f"\n0.5 s at 50 kHz, cracked baseline; CPU seconds, best of {args.repeat}:")
    _, base = case("1. continuous PI, constant inputs", loop, u, x0)
    step = u.copy()
    step[1, t >= 0.25] *= 1.1
    case("2. 10 % load step at 0.25 s", loop, step, x0, base, 1.5)
    rand = u.copy()
    rand[1] *= 1 + 0.01 * np.random.default_rng(0).standard_normal(t.size)
    case("3. load changing at every time point", loop, rand, x0, base, 3.0)
    dpi = ct.c2d(ct.ss(0, 1, ki, kp), TS)
    dpi = ct.ss(dpi.A, dpi.B, dpi.C, dpi.D, TS, inputs="e", outputs="M1", states="xi",
                name="pi")
    digital = gc.interconnect([ltv, dpi, error], inputs=["w_ref", "M2"],
                              outputs="theta_m_dot", check_unused=False)
    _, dig = case("4. digital PI at 5 kHz", digital, u, x0, base, 2.0)
    kb = ki / kp
    aw = ct.ss([[1.0 - TS * kb]], [[TS * (ki - kb * kp), TS * kb]], [[1.0]], [[kp, 0.0]], TS,
               inputs=["e", "M1"], outputs="M1_demand", states="xi", name="pi")
    limit = gc.saturation(0.0, LIMIT, inputs="M1_demand", outputs="M1", name="limit")
    windup = gc.interconnect([ltv, aw, limit, error], inputs=["w_ref", "M2"],
                             outputs=["theta_m_dot", "M1"], check_unused=False)
    ref_step = np.vstack([w1 * (1 + 0.2 * (t >= 0.05)), load])
    res, sec = timed(lambda: gc.input_output_response(windup, t, ref_step,
                                                      np.r_[x_box, box.motor_torque]),
                     args.repeat)
    active = float(np.mean(res.outputs[1] >= LIMIT - 1e-9))
    print(f"  {'5. digital anti-windup PI, limit active ' + f'{100 * active:.0f} %':58s} "
          f"{sec:7.3f} s  {sec / dig:6.2f}x of case 4 (target <= 3x)")
    cpi = ct.ss(0, 1, ki, kp, inputs="e", outputs="M1_demand", states="xi", name="pi")
    climit = ct.interconnect([ltv, cpi, limit, error], inputs=["w_ref", "M2"],
                             outputs=["theta_m_dot", "M1"], check_unused=False)
    res, sec = timed(lambda: gc.input_output_response(climit, t, ref_step, x0), args.repeat)
    active = float(np.mean(res.outputs[1] >= LIMIT - 1e-9))
    print(f"  {'6. continuous PI with the limit, active ' + f'{100 * active:.0f} %':58s} "
          f"{sec:7.3f} s  {sec / base:6.2f}x of case 1; {res.message.split('; ')[-1]}")

    # 7. a run-up from rest under the pinion law
    pin = box.ltv(mesh, mesh_angle="pinion")
    run_loop = ct.interconnect([pin, cpi, limit, error], inputs=["w_ref", "M2"],
                               outputs=["theta1_dot", "M1"], check_unused=False)
    ramp = np.vstack([w1 * np.minimum(1.0, t / 0.3), np.zeros(t.size)])
    res, sec = timed(lambda: gc.input_output_response(run_loop, t, ramp,
                                                      np.zeros(13), return_states=True),
                     args.repeat)
    top = res.outputs[0].max() / (2 * np.pi)
    print(f"  {'7. run-up from rest to 30 Hz, pinion law, limited PI':58s} {sec:7.3f} s "
          f"(top {top:.1f} Hz; {res.message.split(';')[0]})")
    b_m1 = box.first_order_matrices()[1][:, 0]
    i_w = gc.STATE_NAMES.index("theta_m_dot")

    def lsoda_window(j0):
        """CPU seconds of LSODA over ``--window`` from time point ``j0``, started from
        gearctrl's state there."""
        j1 = j0 + round(args.window * FS) + 1
        tw, uw, xw = t[j0:j1] - t[j0], ramp[:, j0:j1], res.states[:, j0].copy()
        turns = np.floor(xw[2] / (2 * np.pi))
        xw[:6] -= 2 * np.pi * turns * box.rigid_body_mode  # angles in the first turn

        def jac(tt, x):
            out = np.zeros((13, 13))
            out[:12, :12] = pin.state_matrix(tt, x[:12])
            demand = kp * (np.interp(tt, tw, uw[0]) - x[i_w]) + ki * x[12]
            if 0.0 < demand < LIMIT:
                out[:12, i_w] -= kp * b_m1
                out[:12, 12] = ki * b_m1
            out[12, i_w] = -1.0
            return out

        t0 = time.process_time()
        ct.input_output_response(run_loop, tw, uw, xw, solve_ivp_method="LSODA",
                                 solve_ivp_kwargs={"jac": jac, "rtol": 1e-7, "atol": 1e-14})
        return time.process_time() - t0

    # LSODA's cost per simulated second varies along the run-up (the ramp with the limit
    # switching costs it most, the top speed least): one window at the middle of each of
    # SEGMENTS equal parts of the record, each scaled to its part
    n_win = round(args.window * FS)
    edges = np.linspace(0, t.size - 1, SEGMENTS + 1).round().astype(int)
    costs = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        j0 = min((a + b) // 2, t.size - 1 - n_win)
        costs.append(lsoda_window(j0) * (b - a) / n_win)
    t_lsoda = float(np.sum(costs))
    parts_s = ", ".join(f"{c:.0f}" for c in costs)
    print(f"  LSODA rtol 1e-7 with the analytic Jacobian, {args.window * 1e3:g} ms windows in "
          f"{SEGMENTS} parts scaled to them ({parts_s} s): {t_lsoda:8.1f} s = "
          f"{t_lsoda / sec:6.0f}x gc (target >= 300x)")


if __name__ == "__main__":
    main()
