"""Exact, fast time responses of the gearbox inside any linear python-control loop.

:func:`gearctrl.input_output_response` takes the same call as ``control.input_output_response``
and returns the same ``control.TimeResponseData``, for a
:class:`~gearctrl.simulation.GearboxLTV` alone or
interconnected (``ct.interconnect``, ``ct.feedback``, series) with linear systems:
``StateSpace``, ``TransferFunction``, static gains (also a number or array in
``ct.feedback(sys, K)``), summing junctions. It never calls a general ODE solver.

How it works
------------
1. **One affine system.** Every block is linear in its state and input, and only the
   gearbox depends on the mesh stiffness ``k``, affinely: ``A(k) = A0 + k A1`` and
   ``C(k) = C0 + k C1`` (accelerations), with a feedthrough ``D`` that does not depend on
   ``k``. Closing the loops through the interconnection's own connection maps (solving
   the algebraic loop ``(I - D M)^-1`` once) keeps the whole loop affine in ``k``:
   ``z' = (A0 + k A1) z + B w``, ``y = (C0 + k C1) z + D w``.
2. **Rigid rotation apart.** The gearbox states are taken in the coordinates
   ``q = r rho + T p`` (``r`` the rigid rotation, ``T`` the mass-normalised vibration
   basis). ``K r = C r = 0``, so the large, growing angle ``rho`` never multiplies into
   the vibration equations: its columns are exactly zero, and the rounding of a 100 rad
   angle cannot leak into micro-radian vibrations. States are mapped back to the
   python-control order (``sys.state_labels``) on output.
3. **Inputs.** Between time points the inputs are linear, as in
   ``control.input_output_response``: the state is augmented with ``w_j`` and the slope
   ``(w_{j+1} - w_j) / dt``, so the input enters every exponential exactly (inputs zero
   throughout are left out, and constant ones get no slope).
4. **Exact steps.** Each sample interval is cut at the stiffness jumps (tooth entries and
   exits), stepped by the fourth-order commutator-free Magnus scheme CF4 (two
   exponentials per substep of at most 5 us, 2.5 us with the pinion law, at the
   Gauss-Legendre nodes), and ended by a short tail (93 ns here) whose map is exact to
   first order in the stiffness slope: the stiff coupling modes settle there on the
   equilibrium they physically lag. Exponentials of one length are interpolated in ``k``
   on Chebyshev points (an entire function of one scalar, checked to 1e-10); the cut
   pieces use a batched Pade exponential.
5. **Recursion.** ``z_{j+1} = Phi_j z_j + gamma_j`` is evaluated blockwise (products
   inside blocks vectorised over blocks, then one short pass over blocks). At constant
   nominal speed the maps repeat with the sample grid and are computed for one grid
   period only.

Mesh angle
----------
``mesh_angle="nominal"`` (``k = mesh(2 pi f_in t)``) makes the loop linear
time-periodic; the steps above are then the whole solution. ``mesh_angle="pinion"``
(``k = mesh(theta1)``, the pinion angle state) makes it nonlinear. It is solved by
**iterating on the angle trajectory**: a first pass with the mean stiffness gives
``theta1(t)``; each further pass is the linear time-varying problem with
``k(t) = mesh(theta1(t))`` of the previous pass (``theta1`` between samples from the
quintic Hermite interpolant of ``theta1`` and its two derivatives; tooth entries and exits at
the instants that interpolant crosses them), until the angle changes by less than
``1e-9`` rad. The rigid rotation does not depend on ``k`` at all and the vibration
angle only weakly, so this converges in a few passes; the count and the last change are
reported in the result's ``message``. The last pass's angle is then far closer to the
fixed point than its change (each pass moves it about 500 to 2500 times less than the
one before), but its stiffness came from the pass before: the change, not that
estimate, bounds the outputs' error (stopping one pass early on the predicted error
left 2.7e-6 of y1_ddot on the steep ramps of a 256-point curve).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from fractions import Fraction

import control as ct
import numpy as np
import scipy.linalg

from ..gearbox import OUTPUT_NAMES
from ..mesh import MeshStiffness
from ._engine import (
    _A1,
    _A2,
    _C1,
    _C2,
    _TAILS,
    _ExpTable,
    _kappas,
    _max_substep,
    _repeated_breaks,
    _stiff_tail,
    _substep_count,
    _TailTable,
)
from ._engine import _expm_balanced as _expm
from .ltv import GearboxLTV
from .step_check import (
    CHECK_MESH_PERIODS,
    acceleration_floor,
    check_max_substep,
    refined,
    report,
    step_error,
)

__all__ = ["input_output_response"]

_UNIFORM_RTOL = 1e-9
"""Time points whose spacing varies by more than this (relative) are refused."""
_ANGLE_TOL = 1e-9
"""[rad] The pinion-angle iteration stops once no sample moves by more than this: the
stiffness then moves by < 1e-8 of itself, while rounding alone leaves ~1e-12 of the
angle (1e-10 rad after 100 rad). Passes beyond this cannot do better: on the cracked
baseline's run-up (0.5 s, about 110 rad) thirty passes wandered at that floor, the angle by
1e-11 to 3e-11 rad and the accelerations by 4e-8 to 2e-7 of their maximum from pass to
pass, and the third pass was within that spread of all later ones."""
_MAX_ITER = 30
_MAX_PERIOD_MAPS = 2**15
_CHUNK = 2**14
"""Sample intervals whose maps are held at once (bounds the memory, not the record)."""


# =====================================================================================
# The loop as one system, affine in the mesh stiffness
# =====================================================================================
@dataclass(frozen=True)
class _Affine:
    """``z' = (a0 + k a1) z + b w``, ``y = (c0 + k c1) z + d w``.

    ``to_state`` maps ``z`` to the python-control state of the system (its
    ``state_labels`` order); ``theta1`` and ``theta1_dot`` are the rows of ``z`` that
    give the pinion angle and speed.
    """

    a0: np.ndarray
    a1: np.ndarray
    b: np.ndarray
    c0: np.ndarray
    c1: np.ndarray
    d: np.ndarray
    to_state: np.ndarray
    theta1: np.ndarray
    theta1_dot: np.ndarray
    ltv: GearboxLTV
    vib: tuple[np.ndarray, np.ndarray]  # rows of z: the gearbox's p and p'


def _gearbox_block(ltv: GearboxLTV) -> _Affine:
    """The gearbox in coordinates ``z = [rho, p, rho', p']`` (rigid rotation apart)."""
    box = ltv.gearbox
    mass = box.mass_matrix()
    parts = box.mesh_affine_parts()
    r = box.rigid_body_mode
    m_r = float(r @ mass @ r)
    t = box.vibration_basis()
    # mass-normalised vibration basis: T^T M T = I, T^T M r = 0
    chol = np.linalg.cholesky(t.T @ mass @ t)
    basis = np.linalg.solve(chol, t.T).T
    kr, cr = basis.T @ parts.k0 @ basis, basis.T @ parts.c0 @ basis
    dv = basis.T @ parts.g  # mesh deflection per vibration coordinate
    mu = box.mesh_damping_factor
    bq = box.input_matrix()
    n = 6
    a0 = np.zeros((12, 12))
    a1 = np.zeros((12, 12))
    a0[0, n] = 1.0  # rho' ; the rho column stays exactly zero (K r = C r = 0)
    a0[1:n, n + 1 :] = np.eye(5)
    a0[n + 1 :, 1:n] = -kr
    a0[n + 1 :, n + 1 :] = -cr
    a1[n + 1 :, 1:n] = -np.outer(dv, dv)
    a1[n + 1 :, n + 1 :] = -mu * np.outer(dv, dv)
    b = np.zeros((12, bq.shape[1]))
    b[n] = r @ bq / m_r
    b[n + 1 :] = basis.T @ bq
    # outputs: displacements, velocities, accelerations, delta (OUTPUT_NAMES order)
    shape = np.column_stack([r, basis])  # q = shape @ [rho, p]
    c0 = np.zeros((len(OUTPUT_NAMES), 12))
    c1 = np.zeros_like(c0)
    c0[0:6, 0:n] = shape
    c0[6:12, n:] = shape
    c0[12:18, 1:n] = -basis @ kr
    c0[12:18, n + 1 :] = -basis @ cr
    c1[12:18, 1:n] = -basis @ np.outer(dv, dv)
    c1[12:18, n + 1 :] = -mu * basis @ np.outer(dv, dv)
    c0[18, 1:n] = dv  # delta = g . q, and g . r = 0 exactly
    d = ltv.affine_matrices().d
    to_state = np.zeros((12, 12))
    to_state[:6, :6] = shape
    to_state[6:, 6:] = shape
    vib = (np.arange(1, n), np.arange(n + 1, 2 * n))
    return _Affine(a0, a1, b, c0, c1, d, to_state, to_state[2], to_state[8], ltv, vib)


def _linear_block(sys: ct.StateSpace) -> tuple[np.ndarray, ...]:
    a, b, c, d = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (sys.A, sys.B, sys.C, sys.D))
    n, m, p = sys.nstates, sys.ninputs, sys.noutputs
    return a.reshape(n, n), b.reshape(n, m), c.reshape(p, n), d.reshape(p, m)


def _refuse(sys: object, why: str) -> TypeError:
    name = getattr(sys, "name", None)
    return TypeError(
        f"gearctrl.input_output_response: subsystem {name!r} ({type(sys).__name__}) {why}. "
        "It simulates one GearboxLTV interconnected with linear, continuous-time, "
        "time-invariant systems (StateSpace, TransferFunction, static gains, summing "
        "junctions); use control.input_output_response for anything else"
    )


def _wrapped_gain(sys: object) -> np.ndarray | None:
    """The matrix of a static gain that python-control wrapped as a memoryless
    ``NonlinearIOSystem``, or None.

    ``ct.feedback(gearbox, K)`` and ``K * gearbox`` with a number or an array ``K`` turn
    it into a system whose output function is ``K @ u`` (``K * u``), because the
    gearbox is not a ``StateSpace``. Only that conversion's own function is read back
    (by its name and the gain it holds): any other memoryless function, a saturation
    say, could look linear on trial inputs and is refused instead.
    """
    if not isinstance(sys, ct.NonlinearIOSystem) or isinstance(sys, ct.InterconnectedSystem):
        return None
    fn = getattr(sys, "outfcn", None)
    code = getattr(fn, "__code__", None)
    if (sys.nstates != 0 or code is None or code.co_freevars != ("sys",)
            or not fn.__qualname__.startswith("_convert_to_iosystem.")):
        return None
    gain = fn.__closure__[0].cell_contents
    if not isinstance(gain, int | float | np.number | np.ndarray):
        return None
    gain = np.atleast_2d(np.asarray(gain, dtype=float))
    if gain.shape != (sys.noutputs, sys.ninputs):
        return None
    return gain


def _affine_of(sys: object) -> _Affine | tuple[np.ndarray, ...]:
    """The affine form of ``sys``, or its (A, B, C, D) if it holds no GearboxLTV."""
    if isinstance(sys, GearboxLTV):
        return _gearbox_block(sys)
    gain = _wrapped_gain(sys)
    if gain is not None:
        return (np.zeros((0, 0)), np.zeros((0, gain.shape[1])), np.zeros((gain.shape[0], 0)),
                gain)
    if isinstance(sys, ct.TransferFunction):
        sys = ct.tf2ss(sys)
    if isinstance(sys, ct.StateSpace):
        if not ct.isctime(sys, strict=False) or (sys.dt not in (0, None)):
            raise _refuse(sys, f"is discrete-time (dt={sys.dt})")
        return _linear_block(sys)
    if isinstance(sys, ct.InterconnectedSystem):
        return _interconnection(sys)
    if isinstance(sys, ct.NonlinearIOSystem) and sys.nstates == 0:
        raise _refuse(sys, "is a memoryless function that cannot be proven linear (for a "
                      "gain K, pass ct.ss([], [], [], K) or ct.tf(K, 1))")
    raise _refuse(sys, "is neither linear nor a GearboxLTV")


def _interconnection(sys: ct.InterconnectedSystem) -> _Affine | tuple[np.ndarray, ...]:
    """Close the loops of an interconnection through its connection maps.

    Stacked subsystem outputs ``y = C x + D u`` and inputs ``u = M y + N w`` give
    ``y = E (C x + D N w)`` with ``E = (I - D M)^-1``, constant because no ``D`` depends
    on ``k``; so the loop stays affine in ``k``.
    """
    parts = [_affine_of(s) for s in sys.syslist]
    gear = [i for i, p in enumerate(parts) if isinstance(p, _Affine)]
    if len(gear) > 1:
        raise _refuse(sys.syslist[gear[1]], "is a second GearboxLTV in the loop")
    blocks = []
    for p in parts:
        if isinstance(p, _Affine):
            blocks.append((p.a0, p.a1, p.b, p.c0, p.c1, p.d))
        else:
            a, b, c, d = p
            blocks.append((a, np.zeros_like(a), b, c, np.zeros_like(c), d))
    a0, a1, b, c0, c1, d = (scipy.linalg.block_diag(*[blk[i] for blk in blocks])
                            for i in range(6))
    ns = [blk[0].shape[0] for blk in blocks]
    ny = c0.shape[0]
    conn, inp, out = sys.connect_map, sys.input_map, sys.output_map
    loop = np.eye(ny) - d @ conn
    if np.linalg.cond(loop) > 1e12:
        raise ValueError(
            f"the interconnection {sys.name!r} has an algebraic loop with no unique "
            "solution (I - D M is singular)"
        )
    e = np.linalg.inv(loop)
    out_y, out_u = out[:, :ny], out[:, ny:]

    def closed(cx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """State matrix, output matrix rows for ``C = cx`` (c0 or c1)."""
        y_x = e @ cx
        u_x = conn @ y_x
        return b @ u_x, out_y @ y_x + out_u @ u_x

    bu0, cy0 = closed(c0)
    bu1, cy1 = closed(c1)
    y_w = e @ d @ inp
    u_w = conn @ y_w + inp
    new = dict(
        a0=a0 + bu0, a1=a1 + bu1, b=b @ u_w, c0=cy0, c1=cy1, d=out_y @ y_w + out_u @ u_w
    )
    if not gear:
        return new["a0"], new["b"], new["c0"], new["d"]
    g = parts[gear[0]]
    offset = sum(ns[: gear[0]])
    to_state = np.eye(sum(ns))
    sl = slice(offset, offset + g.a0.shape[0])
    to_state[sl, sl] = g.to_state
    theta1 = np.zeros(sum(ns))
    theta1_dot = np.zeros(sum(ns))
    theta1[sl], theta1_dot[sl] = g.theta1, g.theta1_dot
    vib = (g.vib[0] + offset, g.vib[1] + offset)
    return _Affine(to_state=to_state, theta1=theta1, theta1_dot=theta1_dot, ltv=g.ltv,
                   vib=vib, **new)


# =====================================================================================
# Matrix exponentials
# =====================================================================================
# =====================================================================================
# The stiffness schedule: jumps and values along the time axis
# =====================================================================================
class _Nominal:
    """``k(t) = mesh(2 pi f_in t)``: jumps at fixed instants, periodic in time."""

    def __init__(self, ltv: GearboxLTV):
        self.mesh, self.speed = ltv.mesh, ltv.gearbox.input_speed
        # the curve repeats after mesh.revolutions (the hunting period of a gear
        # fault): breaks and times are counted in those periods
        self.cycle = self.speed / self.mesh.revolutions  # [Hz]
        # jumps and sharp kinks: no step crosses them
        breaks, self.jump = _step_breaks(self.mesh)
        self.breaks = breaks / self.mesh.period  # [periods]

    def k(self, t: np.ndarray, owner: np.ndarray) -> np.ndarray:
        return self.mesh.at_time(t, self.speed)

    def cuts(self, t0: np.ndarray, t1: np.ndarray) -> _Cuts:
        """Jump and kink instants strictly inside each interval [t0, t1]."""
        if not self.breaks.size:
            return _no_cuts(t0.size)
        r0, r1 = t0 * self.cycle, t1 * self.cycle
        tol = 1e-9 * float(np.max(r1 - r0))
        allb, jump = _repeated_breaks(self.breaks, self.jump, r0.min(), r1.max())
        lo = np.searchsorted(allb, r0 + tol, side="right")
        hi = np.searchsorted(allb, r1 - tol, side="left")
        spans = list(zip(lo, hi, strict=True))
        return [allb[a:b] / self.cycle for a, b in spans], [jump[a:b] for a, b in spans]


_Cuts = tuple[list[np.ndarray], list[np.ndarray]]
"""Per interval: the instants [s] where it is cut, and whether the stiffness jumps
there (True) or only bends (a kink, a steep ramp's part)."""


def _no_cuts(n: int) -> _Cuts:
    return [np.empty(0)] * n, [np.empty(0, dtype=bool)] * n


def _step_breaks(mesh: MeshStiffness) -> tuple[np.ndarray, np.ndarray]:
    """[rad] The angles no step may cross (``mesh.step_angles()``) and whether the
    stiffness jumps at each (a breakpoint) or only bends."""
    breaks = mesh.step_angles()
    return breaks, np.isin(breaks, mesh.breakpoints)


def _quartic(u: np.ndarray, h: np.ndarray, p0: np.ndarray, v0: np.ndarray, p1: np.ndarray,
             v1: np.ndarray, a1: np.ndarray, deriv: bool) -> np.ndarray:
    """Quartic through ``p0, v0`` at ``u = 0`` and ``p1, v1, a1`` at ``u = 1`` (time ``h``).

    ``p(u) = p0 + h v0 u + c2 u^2 + c3 u^3 + c4 u^4``; returns ``p`` or ``dp/dt``.
    """
    big_a = p1 - p0 - h * v0
    big_b = h * (v1 - v0)
    big_c = h * h * a1
    c4 = 0.5 * (big_c - 4.0 * big_b + 6.0 * big_a)
    c3 = 5.0 * big_b - 8.0 * big_a - big_c
    c2 = big_a - c3 - c4
    if deriv:
        return (h * v0 + u * (2.0 * c2 + u * (3.0 * c3 + 4.0 * c4 * u))) / h
    return p0 + u * (h * v0 + u * (c2 + u * (c3 + c4 * u)))


class _Pinion:
    """``k(t) = mesh(theta1(t))`` along a given pinion-angle trajectory.

    Between samples ``theta1`` is the quintic Hermite interpolant of the samples of
    ``theta1``, ``theta1_dot`` and ``theta1_ddot`` (one-sided at the interval ends, as
    the acceleration jumps with the stiffness). Where the previous pass crossed a tooth
    entry or exit inside an interval, the interval is split there with that pass's state
    at the crossing: a quintic up to it, and after it a quartic that leaves out the
    acceleration just after the jump. That one belongs to the nanosecond boundary layer
    of the stiff coupling, not to the smooth motion the interpolant follows. Without the
    split, the acceleration step inside the interval put the crossing ~3e-11 s off and
    left 1e-5 of the acceleration maximum at the next sample of a hard run-up.
    """

    def __init__(self, aff: _Affine, t: np.ndarray, w: np.ndarray, z: np.ndarray,
                 cuts: _CutStates | None = None):
        ltv = aff.ltv
        self.mesh = ltv.mesh
        self.t = t
        self.theta, self.omega = z @ aff.theta1, z @ aff.theta1_dot
        heading = np.sign(np.diff(self.theta))
        self.direction = np.where(heading == 0, 1.0, heading)
        # theta1'' at both ends of every interval, with the stiffness on that side
        row0, row1 = aff.theta1_dot @ aff.a0, aff.theta1_dot @ aff.a1
        forced = (aff.theta1_dot @ aff.b) @ w
        k_start = self.mesh(self.theta[:-1] + 1e-12 * self.direction)
        k_end = self.mesh(self.theta[1:] - 1e-12 * self.direction)
        self.alpha0 = z[:-1] @ row0 + k_start * (z[:-1] @ row1) + forced[:-1]
        self.alpha1 = z[1:] @ row0 + k_end * (z[1:] @ row1) + forced[1:]
        self.breaks, self.jump = _step_breaks(self.mesh)  # jumps and sharp kinks
        self._split_at(aff, w, row0, row1, cuts)
        self._check_monotone()
        self._crossings()

    def _split_at(self, aff: _Affine, w: np.ndarray, row0: np.ndarray, row1: np.ndarray,
                  cuts: _CutStates | None) -> None:
        """Intervals with exactly one crossing of the previous pass: split there."""
        n = self.t.size - 1
        self.split = np.zeros(n, dtype=bool)
        self.sc = np.full(n, 0.5)
        self.theta_c = np.zeros(n)
        self.omega_c = np.zeros(n)
        self.alpha_c = np.zeros(n)
        if cuts is None or not cuts.owner.size:
            return
        owner, count = np.unique(cuts.owner, return_counts=True)
        one = np.isin(cuts.owner, owner[count == 1])
        j, tc, zc = cuts.owner[one], cuts.time[one], cuts.state[one]
        sc = (tc - self.t[j]) / (self.t[j + 1] - self.t[j])
        theta_c, omega_c = zc @ aff.theta1, zc @ aff.theta1_dot
        # the acceleration just before the jump: the stiffness on the side it leaves
        k_before = self.mesh(theta_c - 1e-9 * self.direction[j])
        w_c = w[:, j] * (1 - sc) + w[:, j + 1] * sc
        alpha_c = zc @ row0 + k_before * (zc @ row1) + (aff.theta1_dot @ aff.b) @ w_c
        ok = (sc > 1e-6) & (sc < 1 - 1e-6)
        j = j[ok]
        self.split[j] = True
        self.sc[j], self.theta_c[j] = sc[ok], theta_c[ok]
        self.omega_c[j], self.alpha_c[j] = omega_c[ok], alpha_c[ok]

    # -- the interpolant -------------------------------------------------------------
    @staticmethod
    def _basis(s: np.ndarray, dt: np.ndarray) -> tuple[np.ndarray, ...]:
        s2, s3 = s * s, s * s * s
        s4, s5 = s3 * s, s3 * s2
        return ((1 - 10 * s3 + 15 * s4 - 6 * s5), (s - 6 * s3 + 8 * s4 - 3 * s5) * dt,
                0.5 * (s2 - 3 * s3 + 3 * s4 - s5) * dt**2, (10 * s3 - 15 * s4 + 6 * s5),
                (-4 * s3 + 7 * s4 - 3 * s5) * dt, 0.5 * (s3 - 2 * s4 + s5) * dt**2)

    @staticmethod
    def _dbasis(s: np.ndarray, dt: np.ndarray) -> tuple[np.ndarray, ...]:
        s2, s3, s4 = s * s, s * s * s, s**4
        return ((-30 * s2 + 60 * s3 - 30 * s4) / dt, (1 - 18 * s2 + 32 * s3 - 15 * s4),
                0.5 * (2 * s - 9 * s2 + 12 * s3 - 5 * s4) * dt, (30 * s2 - 60 * s3 + 30 * s4) / dt,
                (-12 * s2 + 28 * s3 - 15 * s4), 0.5 * (3 * s2 - 8 * s3 + 5 * s4) * dt)

    def _smooth(self, j: np.ndarray, s: np.ndarray, basis=None) -> np.ndarray:
        dt = self.t[j + 1] - self.t[j]
        b = (basis or self._basis)(s, dt)
        return (b[0] * self.theta[j] + b[1] * self.omega[j] + b[2] * self.alpha0[j]
                + b[3] * self.theta[j + 1] + b[4] * self.omega[j + 1] + b[5] * self.alpha1[j])

    def _theta(self, j: np.ndarray, s: np.ndarray, deriv: bool = False) -> np.ndarray:
        out = self._smooth(j, s, self._dbasis if deriv else None)
        split = self.split[j]
        if not np.any(split):
            return out
        dt = self.t[j + 1] - self.t[j]
        sc = self.sc[j]
        before = s < sc
        # up to the crossing: quintic from the sample's (theta, omega, alpha) to the
        # crossing's (theta, omega, alpha before the jump)
        h1 = sc * dt
        u1 = np.where(before, s / sc, 0.0)
        b = (self._dbasis if deriv else self._basis)(u1, h1)
        left = (b[0] * self.theta[j] + b[1] * self.omega[j] + b[2] * self.alpha0[j]
                + b[3] * self.theta_c[j] + b[4] * self.omega_c[j] + b[5] * self.alpha_c[j])
        # after it: quartic from the crossing's (theta, omega) to the next sample's
        h2 = (1.0 - sc) * dt
        u2 = np.where(before, 0.0, (s - sc) / (1.0 - sc))
        right = _quartic(u2, h2, self.theta_c[j], self.omega_c[j], self.theta[j + 1],
                         self.omega[j + 1], self.alpha1[j], deriv)
        return np.where(split, np.where(before, left, right), out)

    def _check_monotone(self) -> None:
        n = self.t.size - 1
        s = np.linspace(0.0, 1.0, 9)
        slope = self._theta(np.arange(n)[:, None], s[None, :], deriv=True)
        sign = np.sign(slope)
        bad = np.flatnonzero(np.any(sign != sign[:, :1], axis=1) | (sign[:, 0] == 0))
        if bad.size:
            j = int(bad[0])
            raise ValueError(
                "mesh_angle='pinion' needs a pinion that keeps turning one way within "
                f"each sample interval; it stops or turns back near t={self.t[j]:.6g} s. "
                "Use finer timepts there, or mesh_angle='nominal'"
            )

    def _crossings(self) -> None:
        """The instants the interpolant crosses the breakpoints (tooth entries, exits)."""
        n = self.t.size - 1
        lo = np.minimum(self.theta[:-1], self.theta[1:])
        hi = np.maximum(self.theta[:-1], self.theta[1:])
        if not self.breaks.size:
            return
        # over every period of the curve the angles meet: 2 pi, or the hunting period
        allb, jump = _repeated_breaks(self.breaks, self.jump, lo.min(), hi.max(),
                                      self.mesh.period)
        first = np.searchsorted(allb, lo, side="right")
        count = np.searchsorted(allb, hi, side="left") - first
        idx = np.repeat(np.arange(n), count)
        if not idx.size:
            return
        slot = np.arange(idx.size) - np.searchsorted(idx, idx)
        target = allb[first[idx] + slot]
        s = (target - self.theta[idx]) / (self.theta[idx + 1] - self.theta[idx])
        for _ in range(30):  # Newton on the monotone interpolant, from the linear guess
            f = self._theta(idx, s) - target
            ds = f / (self._theta(idx, s, deriv=True) * (self.t[idx + 1] - self.t[idx]))
            s = np.clip(s - ds, 0.0, 1.0)
            if np.max(np.abs(ds)) < 1e-14:
                break
        self.cut_times = self.t[idx] + s * (self.t[idx + 1] - self.t[idx])
        self.cut_owner = idx
        self.cut_jump = jump[first[idx] + slot]

    def k(self, t: np.ndarray, owner: np.ndarray) -> np.ndarray:
        owner = np.broadcast_to(owner, np.shape(t))
        s = (t - self.t[owner]) / (self.t[owner + 1] - self.t[owner])
        angle = self._theta(owner, s)
        # at a jump instant the angle is a rounding error short of the breakpoint: take
        # the side the pinion is heading to (right-hand limit in time)
        return self.mesh(angle + 1e-12 * self.direction[owner])

    def cuts(self, t0: np.ndarray, t1: np.ndarray) -> _Cuts:
        j = np.searchsorted(self.t, t0 + 0.5 * (t1 - t0)) - 1
        times, jumps = _no_cuts(t0.size)
        if not hasattr(self, "cut_times"):
            return times, jumps
        tol = 1e-9 * (t1 - t0)
        first = np.searchsorted(self.cut_owner, j, side="left")
        last = np.searchsorted(self.cut_owner, j, side="right")
        for i in np.flatnonzero(last > first):
            order = np.argsort(self.cut_times[first[i]:last[i]])
            c = self.cut_times[first[i]:last[i]][order]
            inside = (c > t0[i] + tol[i]) & (c < t1[i] - tol[i])
            times[i], jumps[i] = c[inside], self.cut_jump[first[i]:last[i]][order][inside]
        return times, jumps


class _Constant:
    """A constant stiffness (the first pass of the pinion-angle iteration)."""

    def __init__(self, k: float):
        self.value = k

    def k(self, t: np.ndarray, owner: np.ndarray) -> np.ndarray:
        return np.full(np.shape(t), self.value)

    def cuts(self, t0: np.ndarray, t1: np.ndarray) -> _Cuts:
        return _no_cuts(t0.size)


# =====================================================================================
# Transition maps of sample intervals
# =====================================================================================
def _substeps(a: np.ndarray, dt: float, max_substep: float) -> tuple[int, float, float]:
    """CF4 substeps of an interval ``dt`` [s]: their count, length and the stiff tail's
    length (0 without one)."""
    m = _substep_count(dt, max_substep)
    tail = _stiff_tail(a, dt / m, dt)
    return m, (dt - tail) / m, tail


def _static_shift(aff: _Affine, active: np.ndarray) -> np.ndarray:
    """``S`` (n_z, n_active): the gearbox's static deflection ``p = S w`` under the loop
    inputs that act on the gearbox alone, at the mesh's mean stiffness.

    The maps then step the deviation from it. Any ``S`` is exact; this one keeps the
    large static twist of the couplings out of the maps' forcing, whose rounding the
    couplings' slow twist mode (-0.088 1/s) would integrate: from the exact static state
    at constant stiffness the open-loop gearbox drifted 1.4e-10 of y1 per revolution
    (now 1e-14). Only inputs that drive no other state are shifted (the gearbox's own
    torques, a load torque from outside): an input that also drives a controller (a
    speed reference) is cancelled by the feedback, and its "static deflection" would be
    an artefact, large and stiffness-dependent, that the exponential tables could not
    follow. A loop whose static stiffness block is singular keeps ``S = 0``.
    """
    p, pdd = aff.vib
    own = np.zeros(aff.a0.shape[0], dtype=bool)
    own[np.arange(12) + p[0] - 1] = True  # the gearbox's states [rho, p, rho', p']
    direct = ~np.any(aff.b[~own][:, active] != 0.0, axis=0)
    shift = np.zeros((aff.a0.shape[0], active.size))
    stiff = (aff.a0 + aff.ltv.mesh.mean * aff.a1)[np.ix_(pdd, p)]  # p'' per p, reduced
    if direct.any() and np.linalg.cond(stiff) < 1e12:
        shift[np.ix_(p, np.flatnonzero(direct))] = -np.linalg.solve(
            stiff, aff.b[np.ix_(pdd, active[direct])])
    return shift


@dataclass
class _Stepper:
    """Everything that stays fixed for one loop and one sample spacing."""

    a0: np.ndarray  # (N, N) augmented: [z, w, slope] with w' = slope, slope' = 0
    a1: np.ndarray
    n_z: int
    active: np.ndarray  # inputs that are not zero throughout: only they are augmented
    ramp: np.ndarray  # inputs that change: only they get a slope state
    dt: float
    substeps: int
    h: float
    tail: float  # [s] the stiff tail's length, 0 without one
    k_range: tuple[float, float]
    max_substep: float
    k_ref: float  # [N/m] the stiffness that sets the stiff rates of the tail
    # z = zeta + shift @ w: the maps step zeta, the deviation from the gearbox's static
    # deflection under the inputs (see build)
    shift: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    tables: dict = field(default_factory=dict)  # exponential tables by length
    # cut pieces in whole substeps of the table's length plus a rest (the pinion law,
    # whose every pass cuts hundreds of intervals), or in equal substeps (the nominal
    # law's few, as the open-loop simulator does, so that the two agree to round-off)
    whole_steps: bool = False

    @classmethod
    def build(
        cls, aff: _Affine, dt: float, k_range: tuple[float, float], k_ref: float,
        max_substep: float, w: np.ndarray, whole_steps: bool = False,
    ) -> _Stepper:
        # every exponential carries the augmented inputs, and its cost grows with the
        # cube of the size: inputs that stay zero need no state, constant ones no slope
        active = np.flatnonzero(np.any(w != 0.0, axis=1))
        ramp = np.flatnonzero(np.any(np.diff(w, axis=1) != 0.0, axis=1))
        n_z, n_a, n_r = aff.a0.shape[0], active.size, ramp.size
        size = n_z + n_a + n_r
        a0 = np.zeros((size, size))
        a0[:n_z, :n_z] = aff.a0
        a0[:n_z, n_z : n_z + n_a] = aff.b[:, active]
        # w_i' = slope_i for the changing inputs (ramp is a subset of active)
        a0[n_z + np.searchsorted(active, ramp), n_z + n_a + np.arange(n_r)] = 1.0
        a1 = np.zeros((size, size))
        a1[:n_z, :n_z] = aff.a1
        shift = _static_shift(aff, active)
        # zeta = z - shift w: zeta' = A(k) zeta + (A(k) shift + B) w - shift w', where
        # A(k) shift + B = (A(k_mean) shift + B) + (k - k_mean) A1 shift is small (the
        # static balance) and affine in k like the rest
        a0[:n_z, n_z : n_z + n_a] += aff.a0 @ shift
        a1[:n_z, n_z : n_z + n_a] = aff.a1 @ shift
        a0[:n_z, n_z + n_a :] = -shift[:, np.searchsorted(active, ramp)]
        m, h, tail = _substeps(aff.a0 + k_ref * aff.a1, dt, max_substep)
        return cls(a0, a1, n_z, active, ramp, dt, m, h, tail, k_range, max_substep, k_ref,
                   shift=shift, whole_steps=whole_steps)

    def _resized(self, dt: float, longest: float) -> _Stepper:
        """The same loop over intervals of ``dt`` [s] in substeps of at most
        ``longest`` [s]."""
        n_z = self.n_z
        m, h, tail = _substeps(self.a0[:n_z, :n_z] + self.k_ref * self.a1[:n_z, :n_z], dt,
                               longest)
        return replace(self, dt=dt, substeps=m, h=h, tail=tail, max_substep=longest,
                       tables={})

    def divided(self, parts: int) -> _Stepper:
        """The same loop stepped over intervals ``parts`` times shorter."""
        return self._resized(self.dt / parts, self.max_substep)

    @property
    def substep(self) -> float:
        """[s] The CF4 substep of an uncut interval (its tail included)."""
        return self.dt / self.substeps

    def halved(self) -> _Stepper:
        """The same loop and intervals with substeps half as long (the step check)."""
        return self._resized(self.dt, 0.5 * self.substep)

    def cost(self) -> int:
        """Exponentials of one unsplit interval (each also one product; the tail is one
        interpolated map)."""
        return 2 * self.substeps + (1 if self.tail else 0)

    def maps(self, t0: np.ndarray, schedule: object) -> np.ndarray:
        """Augmented maps (n, N, N) of the intervals ``[t0, t0 + dt]``."""
        n, size = t0.size, self.a0.shape[0]
        out = np.empty((n, size, size))
        owner = np.searchsorted(getattr(schedule, "t", t0), t0 + 0.5 * self.dt) - 1
        cuts, jumps = schedule.cuts(t0, t0 + self.dt)
        split = np.array([c.size > 0 for c in cuts], dtype=bool)
        regular = np.flatnonzero(~split)
        m, h, tail = self.substeps, self.h, self.tail
        if regular.size:
            nodes = (np.arange(m)[:, None] + np.array([_C1, _C2])[None, :]).ravel() * h
            # the tail's map takes the mean and the slope of the stiffness at a quarter
            # and three quarters of it (_TailTable)
            tail_points = self.dt - tail + tail * np.array([0.25, 0.75]) if tail \
                else np.empty(0)
            points = np.concatenate([nodes, tail_points])
            times = t0[regular][:, None] + points[None, :]
            k = schedule.k(times, owner[regular][:, None])
            ka, kb = _kappas(k[:, 0 : 2 * m : 2], k[:, 1 : 2 * m : 2])
            table = self._table(0.5 * h, ka, kb)
            prod = None
            for j in range(m):
                for kap in (ka[:, j], kb[:, j]):
                    e = table(kap)
                    prod = e if prod is None else e @ prod
            if tail:
                k_in = k[:, 2 * m : 2 * m + 2]
                table = self._table(tail, k_in, tail=True)
                prod = table.maps(tail, k_in[:, 0], k_in[:, 1]) @ prod
            out[regular] = prod
        self.cut_maps = (np.empty(0, dtype=int), np.empty(0), np.empty((0, size, size)))
        if split.any():
            idx = np.flatnonzero(split)
            out[idx] = self._split_maps(t0[idx], [cuts[j] for j in idx],
                                        [jumps[j] for j in idx], schedule, owner[idx])
            o, times, partial = self.cut_maps
            self.cut_maps = (idx[o], times, partial)
        return out

    def _table(self, tau: float, *kappas: np.ndarray, tail: bool = False) -> _ExpTable:
        """The exponentials of length ``tau`` for the stiffness values ``kappas``, or
        with ``tail`` the tail's maps (:class:`_TailTable`).

        One table per length spans every value a CF4 exponential or the tail's centre
        can take for the curve's stiffness range, so it serves every chunk and every
        pass.
        """
        kind = _TailTable if tail else _ExpTable
        lo = min(float(np.min(k)) for k in kappas)
        hi = max(float(np.max(k)) for k in kappas)
        key = (tail, round(tau * 1e15))  # [fs]: lengths equal to round-off share a table
        table = self.tables.get(key)
        if table is None:
            k_min, k_max = self.k_range
            if tail:  # a stiffness along the curve
                lo_all, hi_all = k_min, k_max
            else:
                # the CF4 weights a1 < 0 < a2 stretch the range of a1 k1 + a2 k2 beyond it
                lo_all = min(2 * (_A2 * k_min + _A1 * k_max), k_min)
                hi_all = max(2 * (_A2 * k_max + _A1 * k_min), k_max)
            table = self.tables[key] = kind(self.a0, self.a1, tau, lo_all, hi_all)
        if lo >= table.lo - 1e-9 * abs(table.lo) and hi <= table.hi + 1e-9 * abs(table.hi):
            return table
        return kind(self.a0, self.a1, tau, lo, hi)  # outside the range: never seen

    def _split_maps(
        self, t0: np.ndarray, cuts: list[np.ndarray], jumps: list[np.ndarray],
        schedule: object, owner: np.ndarray,
    ) -> np.ndarray:
        """Intervals cut at stiffness jumps (``jumps`` True) and kinks: CF4 on each
        piece, then the tail.

        All pieces of all intervals are exponentiated in one batch and composed in time
        order, rank by rank (the i-th factor of every interval at once).
        """
        tail = self.tail
        own, start, length, kind = [], [], [], []  # kind -1: CF4 substep, or _TAILS
        at_cut = []  # the piece ends on a cut: the state there is kept
        for j, (a0, c, jump) in enumerate(zip(t0, cuts, jumps, strict=True)):
            # kinks within two tails of the sample are not cut at: the tail's map
            # steps across them, as in the open-loop grid (_make_grid)
            keep = c.size
            while keep and not jump[keep - 1] and c[keep - 1] > a0 + self.dt - 2.0 * tail:
                keep -= 1
            c, jump = c[:keep], jump[:keep]
            edges = np.concatenate([[a0], c, [a0 + self.dt]])
            with_tail = tail > 0.0 and edges[-1] - edges[-2] > 2.0 * tail
            # a jump within two tails of the sample (kinks there are not cut at): the
            # stiff modes are still relaxing from it at the sample instant, and a CF4
            # step over the short last piece would place them on the equilibrium of its
            # averaged matrix (2e-5 of theta_m_ddot's maximum 350 ns after a tooth
            # entry). The whole piece is one map of the tail's kind instead: exact for
            # the relaxation, to first order in the stiffness slope.
            short_end = tail > 0.0 and not with_tail and c.size > 0
            # the piece before that short one ends at the jump with a tail of its own,
            # so that the stiff modes reach the jump on their equilibrium, not on a CF4
            # step's lagging one, which they could not forget before the sample (as in
            # the open-loop grid, _make_grid)
            pre_tail = short_end and c[-1] - (c[-2] if c.size > 1 else a0) > 2.0 * tail
            if short_end:
                short_piece = edges[-1] - edges[-2]
                edges = edges[:-1]
                jump_at = edges[-1]
            if with_tail or pre_tail:
                edges[-1] -= tail
            for a, b in zip(edges[:-1], edges[1:], strict=True):
                if self.whole_steps:
                    # whole substeps of the tabulated length h, and the rest: only the
                    # rest needs exponentials of its own
                    n_full = int((b - a) / self.h + 1e-9)
                    rest = (b - a) - n_full * self.h
                    steps = [self.h] * n_full + ([rest] if rest > 1e-9 * self.h else [])
                    steps = steps or [b - a]  # a piece shorter than round-off of h
                else:
                    # equal substeps, as the open-loop simulator cuts its pieces
                    n_eq = _substep_count(b - a, self.max_substep)
                    steps = [(b - a) / n_eq] * n_eq
                n_sub = len(steps)
                own += [j] * n_sub
                start += list(a + np.concatenate([[0.0], np.cumsum(steps[:-1])]))
                length += steps
                kind += [-1] * n_sub
                at_cut += [False] * (n_sub - 1) + [b < edges[-1]
                                                   or (short_end and not pre_tail)]
            if pre_tail:  # the tail before the jump, which ends on the cut
                own.append(j)
                start.append(jump_at - tail)
                length.append(tail)
                kind.append(_TAILS)
                at_cut.append(True)
            # the short last piece after a jump, or the tail: one piece of the tail's
            # kind, whose map comes from _TailTable
            if short_end or with_tail:
                own.append(j)
                start.append(jump_at if short_end else edges[-1])
                length.append(short_piece if short_end else tail)
                kind.append(_TAILS)
                at_cut.append(False)
        own, kind = np.asarray(own), np.asarray(kind)
        start, length = np.asarray(start), np.asarray(length)
        cf4 = kind == -1
        block = kind == _TAILS
        # the Gauss nodes of a CF4 piece; a quarter and three quarters of a piece of the
        # tail's kind (the stiffness there gives its centre value and slope)
        nodes = np.where(cf4[:, None], np.array([_C1, _C2])[None, :],
                         np.array([0.25, 0.75])[None, :])
        k = schedule.k(start[:, None] + nodes * length[:, None], owner[own][:, None])
        ka, kb = _kappas(k[:, 0], k[:, 1])  # of the CF4 pieces (unused for the tail's kind)
        tau = 0.5 * length
        # CF4 exponentials of the tabulated length (whole substeps) from the table, the
        # others (rests) directly
        e = np.empty((own.size, *self.a0.shape))
        done = block.copy()
        if block.any():
            k_in = k[block]
            e[block] = self._table(tail, k_in, tail=True).maps(
                length[block], k_in[:, 0], k_in[:, 1])
        tau_t = 0.5 * self.h
        sel = cf4 & (np.abs(tau - tau_t) <= 1e-12 * tau_t)
        if sel.any():
            table = self._table(tau_t, kb[sel], ka[sel])
            e[sel] = table(kb[sel]) @ table(ka[sel])
            done |= sel
        rest = ~done
        if rest.any():
            e[rest] = (_expm(tau[rest][:, None, None]
                             * (self.a0[None] + kb[rest][:, None, None] * self.a1[None]))
                       @ _expm(tau[rest][:, None, None]
                               * (self.a0[None] + ka[rest][:, None, None] * self.a1[None])))
        # compose in time order: factor r of every interval at once
        first = np.r_[True, own[1:] != own[:-1]]
        rank = np.arange(own.size) - np.flatnonzero(first)[np.cumsum(first) - 1]
        out = np.empty((t0.size, *self.a0.shape))
        at_cut = np.asarray(at_cut)
        partial = np.empty((int(at_cut.sum()), *self.a0.shape))
        slot = np.cumsum(at_cut) - 1
        for r in range(int(rank.max()) + 1):
            sel = np.flatnonzero(rank == r)
            out[own[sel]] = e[sel] if r == 0 else e[sel] @ out[own[sel]]
            keep = sel[at_cut[sel]]
            partial[slot[keep]] = out[own[keep]]
        # the maps from each interval's start to each of its cuts, for the cut states
        self.cut_maps = (own[at_cut], start[at_cut] + length[at_cut], partial)
        return out


def _recursion(phi: np.ndarray, index: np.ndarray, gamma: np.ndarray,
               z0: np.ndarray) -> np.ndarray:
    """States ``z_0 .. z_n`` of ``z_{j+1} = phi[index[j]] z_j + gamma_j``, blockwise.

    The steps fall into blocks of about sqrt(n). The product of each block and its
    particular solution from a zero start are accumulated for all blocks at once, one
    short sequential pass links the blocks, and a last pass over the blocks at once
    fills in their states (matrix-vector products only). When the maps repeat
    (``index = j mod q``) and a block length divides ``q``, the blocks repeat too and
    only ``q / length`` block products are formed.
    """
    n, size = gamma.shape
    q = phi.shape[0]
    root = max(1, int(math.sqrt(n)))
    length = root
    distinct = None
    if q < n:
        divisors = [d for d in range(1, q + 1) if q % d == 0]
        best = min(divisors, key=lambda d: abs(math.log(d / root)))
        if root / 4 <= best <= 4 * root:
            length, distinct = best, q // best
    n_block = -(-n // length)
    pad = n_block * length - n
    index = np.concatenate([index, (index[-1] + 1 + np.arange(pad)) % q]) if pad else index
    gamma = np.concatenate([gamma, np.zeros((pad, size))]) if pad else gamma
    index = index.reshape(n_block, length)
    gamma = gamma.reshape(n_block, length, size)
    # block products: of the distinct blocks only when they repeat
    rows = index[:distinct] if distinct is not None else index
    prod = np.broadcast_to(np.eye(size), (rows.shape[0], size, size))
    for i in range(length):
        prod = phi[rows[:, i]] @ prod
    part = np.zeros((n_block, size))
    for i in range(length):
        part = np.einsum("bij,bj->bi", phi[index[:, i]], part) + gamma[:, i]
    starts = np.empty((n_block, size))
    z = z0
    for b in range(n_block):
        starts[b] = z
        z = prod[b % prod.shape[0]] @ z + part[b]
    out = np.empty((n_block, length, size))
    z = starts
    for i in range(length):
        z = np.einsum("bij,bj->bi", phi[index[:, i]], z) + gamma[:, i]
        out[:, i] = z
    return np.concatenate([z0[None], out.reshape(-1, size)[:n]])


def _propagate(
    stepper: _Stepper, t: np.ndarray, w: np.ndarray, z0: np.ndarray, schedule: object,
    period: int | None,
) -> tuple[np.ndarray, _CutStates]:
    """States at every time point, chunk by chunk (maps of one grid period if periodic).

    Also the states at the stiffness jumps inside intervals (not for periodic maps):
    the pinion-angle iteration places the next pass's jumps with them.
    """
    n_int = t.size - 1
    n_z, n_a = stepper.n_z, stepper.active.size
    slope = np.diff(w[stepper.ramp], axis=1) / stepper.dt
    w = w[stepper.active]
    # the maps step zeta = z - shift w (the deviation from the static deflection)
    z = np.empty((t.size, n_z))
    z[0] = z0 - stepper.shift @ w[:, 0]
    periodic = None
    if period is not None:
        period, periods = period
        periodic = _period_maps(stepper, t[0], schedule, period, periods)
    owners, times, states = [], [], []

    def forcing(maps: np.ndarray, which: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """``gamma_j``: what the inputs of interval ``j`` add to its end state."""
        return (np.einsum("jab,bj->ja", maps[which, :n_z, n_z : n_z + n_a], w[:, idx])
                + np.einsum("jab,bj->ja", maps[which, :n_z, n_z + n_a :], slope[:, idx]))

    if periodic is not None:
        # the maps repeat: the whole record at once, every map used in place (the
        # forcing gathered chunk by chunk, so memory grows with the states only)
        idx = np.arange(n_int)
        gamma = np.empty((n_int, n_z))
        for start in range(0, n_int, _CHUNK):
            part = idx[start : start + _CHUNK]
            gamma[part] = forcing(periodic, part % period, part)
        phi = np.ascontiguousarray(periodic[:, :n_z, :n_z])
        z[:] = _recursion(phi, idx % period, gamma, z[0].copy())
    else:
        for start in range(0, n_int, _CHUNK):
            stop = min(n_int, start + _CHUNK)
            idx = np.arange(start, stop)
            maps = stepper.maps(t[idx], schedule)
            cut_owner, cut_time, cut_map = stepper.cut_maps
            local = np.arange(idx.size)
            phi = np.ascontiguousarray(maps[:, :n_z, :n_z])
            z[start : stop + 1] = _recursion(phi, local, forcing(maps, local, idx), z[start])
            if cut_owner.size:
                j = idx[cut_owner]
                aug = np.concatenate([z[j], w[:, j].T, slope[:, j].T], axis=1)
                owners.append(j)
                times.append(cut_time)
                # back to z at the cut: the inputs there by the linear interpolation
                frac = (cut_time - t[j]) / stepper.dt
                w_cut = w[:, j] + frac * (w[:, j + 1] - w[:, j])
                states.append(np.einsum("cab,cb->ca", cut_map[:, :n_z], aug)
                              + (stepper.shift @ w_cut).T)
    z += (stepper.shift @ w).T
    if owners:
        cuts = _CutStates(np.concatenate(owners), np.concatenate(times),
                          np.concatenate(states))
    else:
        cuts = _CutStates(np.empty(0, dtype=int), np.empty(0), np.empty((0, n_z)))
    return z, cuts


@dataclass(frozen=True)
class _CutStates:
    """States at the stiffness jumps inside sample intervals (interval, time, state)."""

    owner: np.ndarray
    time: np.ndarray
    state: np.ndarray


# =====================================================================================
# The public function
# =====================================================================================
def _as_inputs(inputs: object, n_in: int, n_t: int) -> np.ndarray:
    """The input array (n_in, n_t), with python-control's broadcasting rules."""
    if isinstance(inputs, (list, tuple)) and len(inputs) != n_t:
        rows = []
        for i, u in enumerate(inputs):
            u = np.asarray(u, dtype=float)
            if u.ndim == 0 or (u.ndim == 1 and u.shape[0] != n_t):
                u = np.outer(u, np.ones(n_t))
            elif not ((u.ndim == 1 and u.shape[0] == n_t) or (u.ndim == 2 and u.shape[1] == n_t)):
                raise ValueError(f"inputs element {i} has shape {u.shape}; expected a scalar "
                                 f"or {n_t} time points")
            rows.append(np.atleast_2d(u))
        inputs = np.vstack(rows)
    arr = np.asarray(inputs)
    if np.iscomplexobj(arr):
        raise TypeError("inputs must be real, got complex values")
    arr = arr.astype(float)
    if arr.ndim == 0:
        arr = np.full((n_in, n_t), float(arr))
    elif n_in == 1 and arr.shape == (n_t,):
        arr = arr[None, :]
    if arr.shape != (n_in, n_t):
        raise ValueError(
            f"inputs must have shape ({n_in}, {n_t}) (inputs x time points), got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError("inputs must be finite")
    return arr


def _as_state(initial_state: object, n: int) -> np.ndarray:
    if isinstance(initial_state, (list, tuple)):
        flat = np.concatenate([np.asarray(v, dtype=float).reshape(-1) for v in initial_state])
    else:
        flat = np.asarray(initial_state, dtype=float).reshape(-1)
        if flat.size == 1:
            flat = np.full(n, flat[0])
    if flat.size < n and (flat.size == 0 or flat[-1] == 0.0):
        flat = np.concatenate([flat, np.zeros(n - flat.size)])  # as python-control pads
    if flat.size != n:
        raise ValueError(f"initial_state must hold {n} states, got {flat.size}")
    if not np.all(np.isfinite(flat)):
        raise ValueError("initial_state must be finite")
    return flat


def _check_timepts(timepts: object) -> np.ndarray:
    t = np.asarray(timepts, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"timepts must be a 1-D array of at least 2 instants [s], got "
                         f"shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("timepts must be finite [s]")
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ValueError("timepts must increase strictly [s]")
    step = (t[-1] - t[0]) / (t.size - 1)
    if np.max(np.abs(dt - step)) > _UNIFORM_RTOL * step * max(1.0, abs(t[-1]) / (step * t.size)):
        raise ValueError(
            "timepts must be uniformly spaced (e.g. np.linspace or np.arange); spacing "
            f"varies from {dt.min():.6g} to {dt.max():.6g} s"
        )
    return t


def _grid_period(ltv: GearboxLTV, t: np.ndarray, n_int: int) -> tuple[int, int] | None:
    """The nominal stiffness schedule repeats after ``q`` intervals and ``p`` periods of
    the curve (``dt f_in / revolutions = p / q`` exactly); ``(q, p)``, or None if it
    does not within the record.
    """
    step = (t[-1] - t[0]) / (t.size - 1)
    cycles = step * ltv.gearbox.input_speed / ltv.mesh.revolutions  # curve periods
    per_rev = Fraction(cycles).limit_denominator(_MAX_PERIOD_MAPS)
    if abs(float(per_rev) - cycles) * n_int > 1e-12:
        return None
    period = per_rev.denominator
    return (period, per_rev.numerator) if period < n_int else None


def _period_maps(stepper: _Stepper, t0: float, schedule: object, period: int,
                 periods: int) -> np.ndarray:
    """Maps of the ``period`` sample intervals after which the schedule repeats.

    With ``dt f_in / R = p / q`` (``R`` the revolutions of the curve) the ``q`` intervals
    span ``p`` periods of the curve. Intervals ``p`` times shorter repeat after one
    period already: ``q`` of them hold the
    whole schedule, and each sample map is the product of ``p`` of them, taken
    cyclically. That is ``p`` times fewer intervals to exponentiate (and ``p`` times
    fewer cut at tooth entries) for ``p - 1`` extra products per sample map; it is used
    when it costs less.
    """
    q, p = period, periods
    fine = stepper.divided(p) if p > 1 else stepper
    if p == 1 or fine.cost() + p - 1 >= stepper.cost():
        return stepper.maps(t0 + stepper.dt * np.arange(q), schedule)
    sub = fine.maps(t0 + fine.dt * np.arange(q), schedule)
    first = (p * np.arange(q)) % q  # the short interval each sample interval starts with
    out = sub[first]
    for r in range(1, p):
        out = sub[(first + r) % q] @ out
    return out


def _pinion_schedule(aff: _Affine, t: np.ndarray, w: np.ndarray, z: np.ndarray,
                     cuts: _CutStates | None = None) -> _Pinion:
    """The stiffness schedule along the pinion angle of the trajectory ``z``."""
    return _Pinion(aff, t, w, z, cuts)


def _accelerations(aff: _Affine, z: np.ndarray, w: np.ndarray, k: np.ndarray) -> np.ndarray:
    """The gearbox's six accelerations (6, n) [m/s^2, rad/s^2] from the loop's states
    ``z`` (n, n_z), inputs ``w`` (n_in, n) and stiffness ``k`` (n,) [N/m].

    The rows of ``z' = (a0 + k a1) z + b w`` for the gearbox's ``[rho', p']`` give
    ``[rho'', p'']``, and ``q'' = [r T] [rho'', p'']``, whatever drives the gearbox.
    """
    rows = np.r_[aff.vib[1][0] - 1, aff.vib[1]]  # rho' and p'
    dot = z @ aff.a0[rows].T + k[:, None] * (z @ aff.a1[rows].T) + w.T @ aff.b[rows].T
    offset = rows[0] - 6  # the gearbox's first state [rho, p, rho', p'] in z
    shape = aff.to_state[offset : offset + 6, offset : offset + 6]
    return shape @ dot.T


def _window_error(aff: _Affine, stepper: _Stepper, t: np.ndarray, w: np.ndarray,
                  z: np.ndarray, k: np.ndarray, schedule: object) -> float:
    """The step check's estimate for a loop's record (:mod:`.step_check`).

    The window spans ``CHECK_MESH_PERIODS`` mesh periods at the pinion's speed there,
    from half a mesh period before the sample of the largest acceleration (each as a
    share of its maximum), and is stepped again from the record's state with
    substeps half as long under the same stiffness schedule (the last pass's angle).
    """
    acc = _accelerations(aff, z, w, k)
    box = aff.ltv.gearbox
    scale = np.maximum(np.abs(acc).max(axis=1), acceleration_floor(box))
    peak = int(np.argmax((np.abs(acc) / scale[:, None]).max(axis=0)))
    turns = abs(float(z[peak] @ aff.theta1_dot)) / (2 * math.pi)  # [Hz] the pinion's speed
    speed = turns if turns > 0.0 else box.input_speed
    per_mesh = 1.0 / (speed * box.pair.n_pinion * stepper.dt)  # samples per mesh period
    j0 = max(0, peak - math.ceil(0.5 * per_mesh))
    j1 = min(t.size - 1, j0 + math.ceil(CHECK_MESH_PERIODS * per_mesh))
    if j1 == j0:
        return 0.0
    part = slice(j0, j1 + 1)
    fine = stepper.halved()
    z_fine, _ = _propagate(fine, t[part], w[:, part], z[j0], schedule, None)
    k_fine = k[part] if isinstance(schedule, _Nominal) else aff.ltv.mesh(z_fine @ aff.theta1)
    return step_error(acc[:, part], _accelerations(aff, z_fine, w[:, part], k_fine), scale)


def input_output_response(
    sys: object,
    timepts: object,
    inputs: object = 0.0,
    initial_state: object = 0.0,
    *,
    return_states: bool = False,
    squeeze: bool | None = None,
    max_substep: float | None = None,
    step_check: bool = True,
) -> ct.TimeResponseData:
    """Time response of a gearbox loop, exact and without an ODE solver.

    The same call and result as ``control.input_output_response``, for a
    :class:`~gearctrl.simulation.GearboxLTV` alone or interconnected (``ct.interconnect``,
    ``ct.feedback``, ``*``) with linear continuous-time systems. See the module
    docstring for the method.

    Parameters
    ----------
    sys : GearboxLTV or control.InterconnectedSystem
        The loop. Any subsystem that is not linear time-invariant (a second nonlinear
        block, a time-varying controller) is refused with a ``TypeError`` naming it: there
        is no silent fallback to a slow solver.
    timepts : array_like
        [s] Uniformly spaced, increasing time points (``np.linspace``, ``np.arange``);
        outputs are returned at these instants. Irregular spacing raises ``ValueError``.
    inputs : array_like or float, default 0
        Inputs at the time points, shape (ninputs, len(timepts)) (a scalar or a list of
        per-input rows broadcasts, as in python-control); linear between time points.
    initial_state : array_like or float, default 0
        State at ``timepts[0]`` in ``sys.state_labels`` order (a list is concatenated
        and zero-padded, as in python-control).
    return_states : bool, default False
        Whether ``response.states`` is returned when the result is unpacked.
    squeeze : bool, optional
        python-control's squeeze rule for the outputs.
    max_substep : float, optional
        [s] A tighter bound on the CF4 substep than the default rule (as in
        :func:`gearctrl.simulate`). Only ever shortens the substeps.
    step_check : bool, default True
        Check the step length as :func:`gearctrl.simulate` does
        (:mod:`gearctrl.simulation.step_check`): 1.5 mesh periods from half a mesh
        period before the gearbox's largest acceleration are simulated again with
        substeps half as long, from the record's state there; if the six
        accelerations change by more than 1e-6 of their maximum, the record is
        simulated again with shorter substeps (at most twice), and a
        ``StepAccuracyWarning`` says if the target is still missed.

    Returns
    -------
    control.TimeResponseData
        Time, outputs, states and inputs with the system's signal names. ``message``
        says what the step check found and, with ``mesh_angle="pinion"``, how many
        angle passes were made.

    Raises
    ------
    TypeError
        For a subsystem that is not linear time-invariant, or no GearboxLTV in ``sys``.
    ValueError
        For irregular ``timepts``, inputs or states of the wrong size, or a pinion that
        turns back within a sample interval with ``mesh_angle="pinion"``.

    Examples
    --------
    A balanced gearbox at its operating torques, started at rest in the periodic
    vibration of the constant-speed simulator, stays on it:

    >>> import numpy as np, gearctrl as gc
    >>> box = gc.baseline()
    >>> sys = box.ltv(gc.mesh_stiffness(box.pair))
    >>> t = np.arange(0, 200) / 50e3  # [s] 4 ms at 50 kHz
    >>> u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]  # [N m, N m, N, N]
    >>> res = gc.input_output_response(sys, t, u)
    >>> res.outputs.shape, res.output_labels[-1]
    ((19, 200), 'delta')
    """
    aff = _affine_of(sys)
    if not isinstance(aff, _Affine):
        raise TypeError(
            f"sys {getattr(sys, 'name', sys)!r} holds no GearboxLTV; use "
            "control.input_output_response or control.forced_response for linear systems"
        )
    t = _check_timepts(timepts)
    w = _as_inputs(inputs, sys.ninputs, t.size)
    x0 = _as_state(initial_state, sys.nstates)
    z0 = np.linalg.solve(aff.to_state, x0)
    ltv = aff.ltv
    mesh = ltv.mesh
    k_range = (float(np.min(mesh.stiffness)), float(np.max(mesh.stiffness)))
    box = ltv.gearbox

    def stepper_at(speed: float, limit: float) -> _Stepper:
        """The stepper whose substeps suit a pinion turning at up to ``speed`` [Hz],
        and are at most ``limit`` [s]."""
        # The pinion law steps as the simulator does. A hard run-up excites the train
        # harder (+20 % speed in 3 ms left 1.2e-6 of the acceleration maximum at the
        # 4 us of 36 Hz); the step check sees that in its window and reruns (2.9 us,
        # 4.4e-7), where a fixed half-length substep made every run-up pay for it.
        substep = _max_substep(box, [mesh], speed)
        # the stiff rates that set the tail: at the mean of the samples, as the simulator
        return _Stepper.build(aff, float(t[1] - t[0]), k_range, float(np.mean(mesh.stiffness)),
                              min(substep, limit), w, whole_steps=ltv.mesh_angle == "pinion")

    def run(limit: float) -> tuple[np.ndarray, np.ndarray, _Stepper, object, str]:
        """States, stiffness at the samples, the stepper, the stiffness schedule and
        the message, with substeps of at most ``limit`` [s]."""
        stepper = stepper_at(box.input_speed, limit)
        if ltv.mesh_angle == "nominal":
            schedule = _Nominal(ltv)
            z, _ = _propagate(stepper, t, w, z0, schedule, _grid_period(ltv, t, t.size - 1))
            return z, schedule.k(t, None), stepper, schedule, "exact CF4 discretisation"
        # the mean-stiffness pass: one map serves every interval (period 1)
        z, cuts = _propagate(stepper, t, w, z0, _Constant(mesh.mean), (1, 1))
        # the substeps suit the fastest the pinion turns in the record (the later passes
        # change the speed by the vibration only)
        top = float(np.max(np.abs(z @ aff.theta1_dot))) / (2 * math.pi)  # [Hz]
        if top > box.input_speed:
            stepper = stepper_at(top, limit)
        changes = [math.inf]  # of the pinion angle [rad], pass by pass
        while changes[-1] > _ANGLE_TOL:
            if len(changes) > _MAX_ITER:
                raise RuntimeError(
                    f"the pinion-angle iteration did not converge in {_MAX_ITER} passes "
                    f"(last change {changes[-1]:.3g} rad)"
                )
            schedule = _pinion_schedule(aff, t, w, z, cuts)
            z_new, cuts = _propagate(stepper, t, w, z0, schedule, None)
            changes.append(float(np.max(np.abs((z_new - z) @ aff.theta1))))
            z = z_new
        changes = changes[1:]
        message = (f"pinion angle converged in {len(changes)} passes after the mean-stiffness "
                   f"pass (changes {', '.join(f'{c:.2g}' for c in changes)} rad)")
        return z, mesh(z @ aff.theta1), stepper, schedule, message

    def checked(limit: float | None) -> tuple[tuple, float | None, float]:
        """:func:`run` (at most ``limit`` [s], None for the rule) with its step check."""
        z, k_out, stepper, schedule, message = out = run(math.inf if limit is None else limit)
        error = _window_error(aff, stepper, t, w, z, k_out, schedule) if step_check else None
        return out, error, stepper.substep

    if not isinstance(step_check, bool | np.bool_):
        raise TypeError(f"step_check must be True or False, got {step_check!r}")
    limit = None if max_substep is None else check_max_substep(max_substep)
    (z, k_out, stepper, schedule, message), check = refined(checked, limit)
    message = f"{message}; {report(*check)}"
    y = z @ aff.c0.T + (k_out[:, None] * (z @ aff.c1.T)) + w.T @ aff.d.T
    x = z @ aff.to_state.T
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(x))):
        raise FloatingPointError(
            "the response overflowed: the loop is unstable for these gains or this speed"
        )
    return ct.TimeResponseData(
        t, y.T, x.T, w, issiso=sys.issiso(), output_labels=sys.output_labels,
        input_labels=sys.input_labels, state_labels=sys.state_labels, sysname=sys.name,
        title="Input/output response for " + sys.name, return_x=return_states,
        squeeze=squeeze, success=True, message=message,
    )

