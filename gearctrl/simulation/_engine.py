"""The simulation engine (package-private): CF4 transition maps of the gearbox.

Shared by :mod:`gearctrl.simulation` (the simulator) and :mod:`gearctrl.stability`
(Floquet multipliers): both need the exact affine maps ``z_{k+1} = Phi_k z_k + gamma_k``
of the reduced gearbox between sample instants, and the steady state they imply. The
method is described in :mod:`gearctrl.simulation.ltv` and ``docs/simulation.md``:

- :func:`_reduced_model`: the free rotation removed, ``A(k) = a0 + k a1`` (affine in
  the mesh stiffness, from :meth:`gearctrl.Gearbox.mesh_affine_parts`);
- the CF4 coefficients ``_C1, _C2`` (Gauss-Legendre nodes) and ``_A1, _A2`` (weights);
- :class:`_ExpTable`: exponentials ``exp(tau A(k))`` interpolated in ``k`` on Chebyshev
  points, checked to ``_INTERP_TOL``;
- :func:`_make_grid` / :func:`_interval_grid`: the CF4 substeps of each interval, cut at
  the stiffness jumps, with the stiff tail of :func:`_stiff_tail`;
- :func:`_grid_maps`, :class:`_Blocks`: maps composed blockwise, then filled in;
- :func:`_steady_state`: the periodic state from the monodromy matrix;
  :func:`_spectral_radius`: its largest multiplier modulus.

Names keep their leading underscore: nothing here is public API. Only modules inside
``gearctrl.simulation`` and ``gearctrl.stability`` may import them (the architecture
test enforces it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg

from ..gearbox import Gearbox
from ..mesh import MeshStiffness, stiffness_of_many

# private by design: nothing is exported with *, the users import names explicitly
__all__: list[str] = []


_TWO_PI = 2.0 * math.pi
_SQRT3 = math.sqrt(3.0)
# CF4, the fourth-order commutator-free Magnus scheme (Blanes & Moan 2006; Alvermann &
# Fehske 2011): Gauss-Legendre nodes c1 < c2 and
# Psi(h) = exp(h (a1 A(c1) + a2 A(c2))) exp(h (a2 A(c1) + a1 A(c2))), right factor first.
# c1, c2 = 1/2 -+ sqrt(3)/6 are the two-point Gauss-Legendre nodes on [0, 1]; the
# weights a1 + a2 = 1/2 make each exponential cover half a step of the averaged A, and
# the pair reproduces the Magnus expansion to O(h**5) per step without commutators.
_C1, _C2 = 0.5 - _SQRT3 / 6.0, 0.5 + _SQRT3 / 6.0
_A1, _A2 = 0.25 - _SQRT3 / 6.0, 0.25 + _SQRT3 / 6.0

_MAX_SUBSTEP = 1.0 / 200e3
"""[s] Longest CF4 step at input speeds up to ``_SUBSTEP_SPEED`` (accuracy measured in
docs/simulation.md)."""

_SUBSTEP_SPEED = 30.0
"""[Hz] Above this input speed the longest CF4 step is a fixed angle of the pinion,
``2 pi _SUBSTEP_SPEED _MAX_SUBSTEP`` (0.94 mrad, 1/6667 of a revolution), and shrinks
as ``1 / speed``: the stiffness varies along the angle, so at a higher speed it varies
faster in time. Against a stiff reference on the cracked baseline (60 samples at
50 kHz, every acceleration as a share of its maximum), 5 us at every speed left 7.3e-7
at 30 Hz but 2.3e-6 at 50 Hz, 3.6e-6 at 100 Hz, 5.3e-6 at 200 Hz and 8.0e-6 at
250 Hz; the fixed angle leaves 4.2e-7 (40 Hz), 3.7e-7 (50), 1.7e-7 (70), 1.4e-7 (100),
5.1e-7 (150), 2.0e-7 (200) and 8.5e-7 (250 Hz). Below 30 Hz 5 us stays (1.6e-7 at
10 Hz): the stiff couplings set a time scale of their own."""

_SUBSTEP_MESH_MODE = 6600.0
"""[Hz] Above this frequency of the mesh mode (:func:`_mesh_mode_frequency`) the longest
CF4 step shrinks as ``(_SUBSTEP_MESH_MODE / f)**2``. The step's error grows with the
mode that the stiffness drives: against the stiff reference at 30 Hz and 5 us, the
baseline (mesh mode 5.9 kHz) left 7.3e-7 of the acceleration maximum and the paper's
20/30 design (6.6 kHz) 8.5e-7, but the baseline with its gears 2 and 5 times lighter
(8.3 and 13.1 kHz) 3.8e-6 and 3.7e-5; at 2.5 us these left 3.0e-7 and 3.3e-6, so the
error grows faster than the fourth power of the mode's frequency at a fixed step, and
the rule takes the square for the step: 3.2 and 1.27 us for those two, which left
4.2e-7 and 2.3e-7 against the stiff reference. Empirical:
a design far from these may need its own check (``simulate(..., max_substep=)``,
docs/simulation.md)."""


def _mesh_mode_frequency(gearbox: Gearbox, k: float) -> float:
    """[Hz] The undamped natural frequency of the mode that holds the largest share of
    the mesh's strain energy at the stiffness ``k`` [N/m] (95 % of it on the baseline,
    5.9 kHz): the mode that the stiffness variation drives."""
    parts = gearbox.mesh_affine_parts()
    w2, shapes = scipy.linalg.eigh(parts.k0 + k * np.outer(parts.g, parts.g),
                                   gearbox.mass_matrix())
    strain = k * (parts.g @ shapes) ** 2  # mesh strain energy per unit modal energy
    share = np.where(w2 > 1e-9 * w2.max(), strain / np.maximum(w2, 1e-300), 0.0)
    return math.sqrt(max(float(w2[np.argmax(share)]), 0.0)) / _TWO_PI


def _base_substep(gearbox: Gearbox, meshes: Sequence[MeshStiffness], speed: float) -> float:
    """[s] Longest CF4 step of a potential-energy curve for ``gearbox`` with ``meshes``
    at the pinion speed ``speed`` [Hz]: 5 us, shorter above 30 Hz
    (``_SUBSTEP_SPEED``) and for a mesh mode above 6.6 kHz (``_SUBSTEP_MESH_MODE``)."""
    mode = max(_mesh_mode_frequency(gearbox, m.mean) for m in meshes)
    return (_MAX_SUBSTEP * min(1.0, _SUBSTEP_SPEED / speed)
            * min(1.0, (_SUBSTEP_MESH_MODE / mode) ** 2))


_INTERP_TOL = 1e-10
"""Relative accuracy demanded of the interpolated exponentials (checked at run time;
scipy's expm of these stiff matrices reproduces itself to about 1e-12)."""

_SAME_RTOL = 1e-13
"""Stiffness values this close (relative) to the first mesh's reuse its maps in a batch."""

_N_AUG = 11  # 10 reduced states + 1 for the constant forcing

_TAILS = -3
"""Piece kind of a cut interval: the tail of the sample instant, or a short last piece
after a jump, as one map to first order in the stiffness slope (-1: a CF4 piece)."""

_REPEAT_QUANTUM = 2.0**-36
"""Stiffness values of two intervals this close (relative to the largest) make the same
map over a period of several revolutions (1.5e-11: the round-off of the stiffness at
times a revolution apart is ~1e-13, the effect on a map below 1e-11)."""


# =====================================================================================
# The reduced (rigid-rotation-free) model
# =====================================================================================
@dataclass(frozen=True)
class _Reduced:
    """``z = [p, p']`` with ``q = basis p + r rho`` and ``basis^T M basis = I``."""

    basis: np.ndarray  # (6, 5)
    a0: np.ndarray  # (11, 11) augmented state matrix at k = 0 (forcing column included)
    a1: np.ndarray  # (11, 11) d(augmented A)/dk, rank one
    out_z: np.ndarray  # (19, 10) outputs per state
    out_kv: np.ndarray  # (19,) outputs per k * (v . z)
    out_const: np.ndarray  # (19,) constant outputs (input feedthrough)
    v: np.ndarray  # (10,) v . z = delta + mu delta'
    state_map: np.ndarray  # (12, 10) z -> [q_vib, q_vib']


def _reduced_model(gearbox: Gearbox) -> _Reduced:
    """The reduced model of ``gearbox``: the free rotation removed, mass-normalised.

    The mesh stiffness enters only through the rank-one term ``k g g^T`` (and
    ``mu k g g^T`` in the damping), so the augmented state matrix is affine in ``k``:
    ``A(k) = a0 + k a1``. That is what lets one table of exponentials in the scalar
    ``k`` (:class:`_ExpTable`) serve every interval of every mesh curve.
    """
    mass = gearbox.mass_matrix()
    parts = gearbox.mesh_affine_parts()
    g, mu, k0, c0 = parts.g, parts.mu, parts.k0, parts.c0
    t = gearbox.vibration_basis()
    # With L L^T = T^T M T, basis = T L^-T gives basis^T M basis = L^-1 (T^T M T) L^-T = I:
    # unit modal masses, so the reduced equations need no mass inverse.
    chol = np.linalg.cholesky(t.T @ mass @ t)
    basis = np.linalg.solve(chol, t.T).T  # mass-normalised: basis^T M basis = I
    kr, cr = basis.T @ k0 @ basis, basis.T @ c0 @ basis
    d = basis.T @ g  # delta = d . p
    u0 = np.array(
        [gearbox.motor_torque, gearbox.resolved_load_torque, 0.0, 0.0]
    )  # constant inputs M1, M2, F1, F2
    force = basis.T @ gearbox.input_matrix() @ u0
    n = 5
    # Augmented state [p, p', 1]: the constant torques become a column of a0 and the
    # forced system z' = A z + f becomes homogeneous, so one exponential (and one matrix
    # product per step) carries both the free response and the forcing.
    a0 = np.zeros((_N_AUG, _N_AUG))
    a0[:n, n : 2 * n] = np.eye(n)
    a0[n : 2 * n, :n] = -kr
    a0[n : 2 * n, n : 2 * n] = -cr
    a0[n : 2 * n, 2 * n] = force
    # The mesh force k (delta + mu delta') acts along d: -k d (v . z) in p'', which is
    # rank one and linear in k, hence A(k) = a0 + k a1.
    v = np.concatenate([d, mu * d])
    a1 = np.zeros((_N_AUG, _N_AUG))
    a1[n : 2 * n, : 2 * n] = -np.outer(d, v)
    zero = np.zeros((6, n))
    state_map = np.block([[basis, zero], [zero, basis]])
    # Outputs: q and q' from the states, q'' = basis p'' with p'' split into its part
    # at k = 0 (accel_z), its part proportional to k (out_kv) and the forcing (out_const).
    accel_z = basis @ np.hstack([-kr, -cr])  # (6, 10)
    out_z = np.vstack([state_map, accel_z, np.concatenate([d, np.zeros(n)])[None, :]])
    out_kv = np.concatenate([np.zeros(12), -basis @ d, [0.0]])
    out_const = np.concatenate([np.zeros(12), basis @ force, [0.0]])
    return _Reduced(
        basis=basis,
        a0=a0,
        a1=a1,
        out_z=out_z,
        out_kv=out_kv,
        out_const=out_const,
        v=v,
        state_map=state_map,
    )


def _about_static(model: _Reduced, k_ref: float) -> tuple[_Reduced, np.ndarray]:
    """The same model in deviations ``zeta = z - z_s`` from its static deflection.

    ``z_s`` (10,) is the static equilibrium at the stiffness ``k_ref`` [N/m]: the
    torques twist the couplings and deflect the mesh by far more than the vibration
    moves them. With ``z = z_s + zeta`` the forcing column becomes
    ``r_s + (k - k_ref) a1 z_s`` (``r_s`` the static solve's residual): affine in ``k``
    like the rest, exact for any ``z_s``, and small. That matters to the periodic state:
    ``(I - Phi) z0 = gamma`` amplifies the error of ``gamma`` by about 340 along the
    couplings' slow twist mode (multiplier 0.997 per revolution), and with the whole
    static twist in ``gamma`` that left 1e-9 of y1's maximum as a spurious drift over a
    revolution at constant stiffness (the static deflection should not move at all).
    """
    n = _N_AUG - 1
    a = model.a0[:n, :n] + k_ref * model.a1[:n, :n]
    force = model.a0[:n, n]
    z_s = np.linalg.solve(a, -force)
    residual = a @ z_s + force
    a0, a1 = model.a0.copy(), model.a1.copy()
    a1[:n, n] = model.a1[:n, :n] @ z_s
    a0[:n, n] = residual - k_ref * a1[:n, n]
    return replace(model, a0=a0, a1=a1), z_s


# =====================================================================================
# GearboxLTV
# =====================================================================================
def _check_gearbox_mesh(gearbox: object, mesh: object) -> None:
    if not isinstance(gearbox, Gearbox):
        raise TypeError(f"gearbox must be a Gearbox, got {type(gearbox).__name__}")
    if not isinstance(mesh, MeshStiffness):
        raise TypeError(
            f"mesh must be a gearctrl.mesh.MeshStiffness (from mesh_stiffness or "
            f"MeshStiffness.from_samples), got {type(mesh).__name__}"
        )
    if mesh.n_pinion != gearbox.pair.n_pinion:
        raise ValueError(
            f"mesh has n_pinion={mesh.n_pinion} mesh periods per revolution but the "
            f"gearbox pinion has {gearbox.pair.n_pinion} teeth; build the mesh stiffness "
            "for this gear pair"
        )
    # same tooth count is not the same pair (19/30 vs 19/48: other radii, contact ratio
    # and stiffness); a curve without a pair (from_samples) is the caller's word
    if mesh.pair is not None and mesh.pair != gearbox.pair:
        raise ValueError(
            f"mesh was computed for the pair {_pair_label(mesh.pair)} but the gearbox has "
            f"the pair {_pair_label(gearbox.pair)}; build the mesh with "
            "mesh_stiffness(gearbox.pair, ...)"
        )
    # a curve with a gear-tooth fault spans the hunting period (mesh.revolutions
    # pinion revolutions): the engine then runs over that period, see _period_revolutions


def _period_revolutions(meshes: Sequence[MeshStiffness]) -> int:
    """Pinion revolutions after which every curve of ``meshes`` repeats (their lcm).

    1 for pinion-side faults; the hunting period ``n_gear / gcd(n_pinion, n_gear)``
    when a gear tooth is faulted. The engine measures its grid in units of this
    period (``u`` in [0, 1) is ``u * revolutions`` pinion revolutions), so the maps of
    one grid period cover the whole excitation.
    """
    return math.lcm(*(int(m.revolutions) for m in meshes)) if meshes else 1


def _period_breaks(meshes: Sequence[MeshStiffness], revolutions: int,
                   jumps: bool = False) -> np.ndarray:
    """Sorted step angles of every curve in units of the period, in [0, 1).

    A curve spanning fewer revolutions than the period has its jumps repeated over it.
    ``jumps=True``: only the breakpoints, where a curve jumps (not its kinks and ramps).
    """
    parts = []
    for m in meshes:
        angles = m.breakpoints if jumps else m.step_angles()  # [rad] in [0, m.period)
        reps = revolutions // int(m.revolutions)
        parts.append((angles[None, :] + m.period * np.arange(reps)[:, None]).ravel())
    return np.unique(np.concatenate(parts)) / (_TWO_PI * revolutions)


def _pair_label(pair: object) -> str:
    """``19/48 (module 3.175 mm, face width 16 mm)``: enough to tell two pairs apart."""
    n1, n2 = pair.n_pinion, pair.n_gear
    try:
        return f"{n1}/{n2} (module {pair.module * 1e3:.4g} mm, face width " \
            f"{pair.face_width * 1e3:.4g} mm)"
    except AttributeError:  # pragma: no cover - every GearPair has both
        return f"{n1}/{n2}"


# =====================================================================================
# Transition maps
# =====================================================================================
def _cheb_weights(x: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """Barycentric Lagrange basis (len(x), len(nodes)) on Chebyshev points of the 2nd kind."""
    n = nodes.size
    # Barycentric weights of Chebyshev points of the second kind: (-1)**j, halved at the
    # two ends (Berrut & Trefethen 2004); the formula is then stable for any degree.
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    diff = x[:, None] - nodes[None, :]
    # At a node the barycentric quotient is 0/0: the basis there is the Kronecker delta.
    exact = diff == 0.0
    diff[exact] = 1.0
    terms = w / diff
    basis = terms / terms.sum(axis=1, keepdims=True)
    hit = exact.any(axis=1)
    if hit.any():
        basis[hit] = exact[hit].astype(float)
    return basis


class _ExpTable:
    """``exp(tau (A0 + kappa A1))`` for one ``tau`` and many ``kappa`` [N/m].

    The exponential is an entire function of the scalar ``kappa``; over a bounded range
    it is interpolated on Chebyshev points, with the node count doubled until the
    interpolation error at the interleaved points is below ``_INTERP_TOL`` (relative,
    column by column). Exact to round-off, at a few dozen ``expm`` calls in all.
    """

    def __init__(self, a0: np.ndarray, a1: np.ndarray, tau: float, lo: float, hi: float):
        # any A(k) = a0 + k a1: the reduced open-loop model, or a closed loop's
        self.a0, self.a1, self.tau = a0, a1, tau
        self.lo, self.hi = lo, hi
        if hi - lo <= 1e-14 * max(abs(hi), 1.0):
            # one stiffness value (a healthy curve's flat piece, a frozen tail): no
            # interpolation, one exponential serves every call
            self.nodes = None
            self.table = self._expm(np.array([0.5 * (lo + hi)]))
            return
        # start small and double: n -> 2n - 1 keeps the old nodes (Chebyshev points of the
        # second kind nest), and the interleaved midpoints are an independent check of
        # the interpolant, so the error is measured, not assumed
        n = 9
        while True:
            j = np.arange(n)
            # Ascending order of the nodes on [-1, 1]; they map linearly onto [lo, hi].
            nodes = np.cos(np.pi * j / (n - 1))[::-1]
            table = self._expm(self._kappa(nodes))
            mid = np.cos(np.pi * (j[:-1] + 0.5) / (n - 1))
            check = self._expm(self._kappa(mid))
            approx = np.tensordot(_cheb_weights(mid, nodes), table, axes=1)
            # relative per column: the columns of the augmented map (states and the
            # constant forcing) differ by orders of magnitude in size
            scale = np.abs(table).max(axis=(0, 1))
            scale[scale == 0.0] = 1.0
            err = (np.abs(approx - check).max(axis=(0, 1)) / scale).max()
            # 129 nodes is a cap that is never reached in practice: the exponential is entire in
            # kappa, so its Chebyshev interpolant converges geometrically.
            if err <= _INTERP_TOL or n >= 129:
                break
            n = 2 * n - 1
        if err > _INTERP_TOL:  # pragma: no cover - never seen; fall back to direct expm
            self.nodes, self.table = None, None
        else:
            self.nodes, self.table = nodes, table

    def _kappa(self, x: np.ndarray) -> np.ndarray:
        return 0.5 * (self.lo + self.hi) + 0.5 * (self.hi - self.lo) * x

    def _expm(self, kappa: np.ndarray) -> np.ndarray:
        return _expm_balanced(self.tau * (self.a0[None] + kappa[:, None, None] * self.a1[None]))

    def __call__(self, kappa: np.ndarray) -> np.ndarray:
        kappa = np.asarray(kappa, dtype=float)
        shape = kappa.shape
        kappa = kappa.ravel()
        if self.table is not None and self.nodes is None:
            out = np.broadcast_to(self.table[0], (kappa.size, *self.table.shape[1:])).copy()
        elif self.table is None:  # pragma: no cover
            out = self._expm(kappa)
        else:
            # Map kappa onto [-1, 1], the interval of the nodes.
            x = (2.0 * kappa - (self.lo + self.hi)) / (self.hi - self.lo)
            # the table spans the stiffness range it was built for; the clip only
            # removes round-off outside [-1, 1], never a real extrapolation
            weights = _cheb_weights(np.clip(x, -1.0, 1.0), self.nodes)
            out = (weights @ self.table.reshape(self.nodes.size, -1)).reshape(
                -1, *self.table.shape[1:])
        return out.reshape(*shape, *out.shape[1:])


def _dyson_terms(a0: np.ndarray, a1: np.ndarray, tau: float | np.ndarray,
                 kappa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``T0, T1`` (n, N, N) of the map over ``tau`` [s] with the stiffness
    ``kappa + (s - tau / 2) kdot``: ``T0 + kdot T1`` to first order (see
    :class:`_TailTable`). ``tau`` is one length or one per ``kappa``."""
    size = a0.shape[0]
    tau = np.broadcast_to(np.asarray(tau, dtype=float), kappa.shape)
    a = a0[None] + kappa[:, None, None] * a1[None]
    block = np.zeros((kappa.size, 3 * size, 3 * size))
    for i in range(3):
        block[:, i * size : (i + 1) * size, i * size : (i + 1) * size] = a
    block[:, :size, size : 2 * size] = a1[None]
    block[:, size : 2 * size, 2 * size :] = np.eye(size)[None]
    full = _expm_balanced(tau[:, None, None] * block)
    # block (1, 2): int exp((L - s) A) A1 exp(s A) ds; block (1, 3): the same with s
    t1 = full[:, :size, 2 * size :] - 0.5 * tau[:, None, None] * full[:, :size, size : 2 * size]
    return full[:, :size, :size], t1


class _TailTable(_ExpTable):
    """The map over the tail that ends a sample interval, exact to first order in the
    stiffness slope across it.

    Over the ``length`` [s] of the tail (:func:`_stiff_tail`, 93 ns here) the
    stiffness is ``k(s) = kbar + (s - length / 2) kdot``. The map is the time-ordered
    exponential, to first order in ``kdot`` (the Dyson series):
    ``T0 + kdot T1`` with ``T0 = exp(length A(kbar))`` and
    ``T1 = int_0^length exp((length - s) A) A1 exp(s A) (s - length / 2) ds``. Both come
    from one exponential of the block-triangular ``[[A, A1, 0], [0, A, I], [0, 0, A]]``
    (Van Loan 1978): its blocks (1, 2) and (1, 3) are that integral without and with the
    weight ``s``. The first order is what places each stiff mode on its equilibrium as
    it lags the moving stiffness, physically by ``1 / rate``; frozen steps would put it
    on the equilibrium of the stiffness they hold. Over 0.1 us the stiffness moves by
    < 1e-4 of itself even on a steep ramp, so the neglected second order is < 1e-8 of the
    map. ``T0`` and ``T1`` are entire in ``kbar`` and tabulated together on Chebyshev
    points, as :class:`_ExpTable` does for one exponential.
    """

    def _expm(self, kappa: np.ndarray) -> np.ndarray:
        """``[T0 | T1]`` (n, N, 2N) at stiffness values ``kappa`` (n,)."""
        return np.concatenate(_dyson_terms(self.a0, self.a1, self.tau, kappa), axis=2)

    def maps(self, length: np.ndarray, k_first: np.ndarray, k_last: np.ndarray) -> np.ndarray:
        """Maps (n, N, N) of pieces of the tail's kind: ``length`` [s] each, and the
        stiffness at a quarter (``k_first``) and three quarters (``k_last``) of each,
        whose mean and slope are the centre value and slope of a linear stiffness.

        Pieces as long as the tail come from the table; others (a short last piece
        after a jump) from :func:`_dyson_terms` directly.
        """
        k_first, k_last = np.asarray(k_first, dtype=float), np.asarray(k_last, dtype=float)
        length = np.broadcast_to(np.asarray(length, dtype=float), k_first.shape)
        kbar = 0.5 * (k_first + k_last)
        kdot = (k_last - k_first) / (0.5 * length)  # [N/m per s]
        whole = np.abs(length - self.tau) <= 1e-9 * self.tau
        out = np.empty((kbar.size, *self.a0.shape))
        if whole.any():
            out[whole] = self._product(kbar[whole], kdot[whole])
        if not whole.all():
            d0, d1 = _dyson_terms(self.a0, self.a1, length[~whole], kbar[~whole])
            out[~whole] = d0 + kdot[~whole, None, None] * d1
        return out

    def _product(self, kbar: np.ndarray, kdot: np.ndarray) -> np.ndarray:
        """``T0 + kdot T1`` (n, N, N) from the table, at centre stiffnesses ``kbar``
        and slopes ``kdot`` [N/m per s]."""
        size = self.a0.shape[0]
        if self.nodes is None:  # one stiffness value, or the direct fall-back
            both = self(kbar)
            return both[..., :size] + kdot[..., None, None] * both[..., size:]
        # T0 and T1 interpolated with the same weights in one product: rows of the
        # stacked table are the nodes' T0, then their T1
        stacked = np.concatenate([self.table[..., :size].reshape(self.nodes.size, -1),
                                  self.table[..., size:].reshape(self.nodes.size, -1)])
        x = (2.0 * kbar - (self.lo + self.hi)) / (self.hi - self.lo)
        w = _cheb_weights(np.clip(x, -1.0, 1.0), self.nodes)
        return (np.concatenate([w, w * kdot[:, None]], axis=1) @ stacked).reshape(
            -1, size, size)


# Pade [13/13] numerator coefficients and the scaling threshold theta_13 (Higham 2005)
_PADE13 = (
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
)
# Largest 1-norm for which Pade [13/13] meets double precision without squaring.
_THETA13 = 5.371920351148152


def _expm(a: np.ndarray) -> np.ndarray:
    """Batched matrix exponential (..., n, n): scaling and squaring with Pade [13/13].

    Each matrix is scaled by its own power of two (1-norm below theta_13) and squared
    back as often; vectorised over the batch (``scipy.linalg.expm`` loops over it, and
    takes milliseconds per matrix for these stiff ones).
    """
    shape = a.shape
    a = a.reshape(-1, shape[-2], shape[-1])
    # 1-norm of each matrix: the largest column sum (sum over rows, max over columns).
    norm = np.abs(a).sum(axis=-2).max(axis=-1)
    with np.errstate(divide="ignore"):
        # Per-matrix squaring count: exp(A) = exp(A / 2**s)**(2**s) with |A / 2**s| <= theta13.
        # ldexp scales by exact powers of two, so the scaling itself adds no rounding.
        s = np.maximum(0, np.ceil(np.log2(norm / _THETA13))).astype(int)
    # A non-finite matrix is passed through unscaled: the callers check the results.
    s[~np.isfinite(norm)] = 0
    a = a * np.ldexp(1.0, -s)[:, None, None]
    b = _PADE13
    eye = np.eye(shape[-1])
    a2 = a @ a
    a4 = a2 @ a2
    a6 = a4 @ a2
    # Higham (2005): U is the odd and V the even part of the Pade numerator, evaluated
    # with the powers A2, A4, A6 only (6 products); the approximant is (V - U)^-1 (V + U).
    u = a @ (
        a6 @ (b[13] * a6 + b[11] * a4 + b[9] * a2) + b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * eye
    )
    v = a6 @ (b[12] * a6 + b[10] * a4 + b[8] * a2) + b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * eye
    # The approximant is I + E with E = (V - U)^-1 (2 U), and the squarings act on E:
    # (I + E)^2 = I + (2 E + E E). Squaring I + E itself rounds every diagonal entry
    # to 1 + ulp, and s squarings raise that to 2**s ulp: a map's eigenvalue 1 (the
    # free rotation, exactly 1) came out 1 - 2e-12 after twelve squarings, so a loop
    # stepped through such maps lost 2e-12 of its speed per sample interval, 2.4e-7
    # rad/s of 63 rad/s over 0.1 s (the pinion angle 1.4e-8 rad off, which moves the
    # tooth entries by 2e-10 s). E keeps the increments to their own precision.
    e = np.linalg.solve(v - u, 2.0 * u)
    # Square each matrix only as often as its own s: matrices of different norms share
    # the batch without over-squaring the small ones.
    for j in range(int(s.max(initial=0))):
        sel = s > j
        if sel.all():
            e = 2.0 * e + e @ e
        else:
            e[sel] = 2.0 * e[sel] + e[sel] @ e[sel]
    return (e + eye).reshape(shape)


def _expm_balanced(a: np.ndarray) -> np.ndarray:
    """``_expm`` after one diagonal similarity (powers of two) that balances the batch.

    The reduced matrices mix position and velocity scales; without balancing, twelve
    squarings amplify their non-normality to errors of 1e-9, with it they stay ~1e-12.
    """
    # The states mix metres, radians and their rates, so A is badly scaled; balancing by a
    # diagonal of powers of two (exact) lowers its norm, hence the squarings and the
    # rounding. One balancing, from the batch's middle matrix, serves the whole batch.
    _, (scale, _) = scipy.linalg.matrix_balance(a[a.shape[0] // 2], permute=False, separate=True)
    e = _expm(a / scale[:, None] * scale[None, :])
    return e * scale[:, None] / scale[None, :]


def _direct_expm(model: _Reduced, tau: np.ndarray, kappa: np.ndarray) -> np.ndarray:
    a = tau[:, None, None] * (model.a0[None] + kappa[:, None, None] * model.a1[None])
    return _expm_balanced(a)


_STIFF_RATIO = 5.0
"""A mode with ``rate * substep`` above this is stiff at that substep (see
:func:`_stiff_tail`)."""


def _stiff_tail(a: np.ndarray, substep: float, interval: float) -> float:
    """[s] The length of the tail that ends every sample interval: ``10 / rate`` for the
    slowest stiff rate, or 0 when no mode is stiff at this substep.

    Within a CF4 substep much longer than ``1 / rate`` a stiff mode relaxes to the
    equilibrium of the averaged matrix, which belongs to the instant ``5/6`` of the way
    through the substep, not to its end: the state at the sample is right in its slow
    part but its stiff part lags by ``substep / 6``, and the accelerations of the
    coordinates tied by the stiff coupling damping (``theta1 - theta_m`` relaxes at
    1.4e9 1/s, ``theta2 - theta_b`` at 1.1e8 1/s) come out wrong at 1e-3 of their size.
    So every interval ends with a tail of ``10 / rate`` stepped by one map exact to first
    order in the stiffness slope (:class:`_TailTable`): within it every stiff mode
    forgets CF4's lag (``exp(-10)`` of it, for the slowest) and settles where the
    physics puts it, ``1 / rate`` behind its moving equilibrium.

    Rates with ``rate * substep > 5`` count as stiff (the tail is then at most two
    substeps long), if their tail fits in half the sample ``interval`` [s]. With a
    threshold of 40 the 1.1e8 1/s mode went untailed below 0.36 us substeps (speeds
    above 400 Hz, or 200 Hz on rough curves): at 100 Hz with 0.225 us substeps
    ``theta_b_ddot`` came out 1.1e-5 of its maximum wrong (at 0.45 us 2.9e-8), and with
    a threshold of 10 at 0.09 us 2.5e-6; now 5.5e-8 at both. Left untailed is a mode
    of ``2 < rate * substep < 5``, whose CF4 relaxation is partial: for the 1.1e8 1/s
    mode that takes substeps below 50 ns (pinion speeds above 3 kHz).
    ``a`` is the state matrix at a reference stiffness (the stiff
    rates, from the coupling damping, barely depend on the mesh stiffness, so one value
    serves the whole revolution).

    Measured on the cracked baseline against a stiff reference that resolves the shaft
    accelerations (``tests/test_stiff_accuracy.py``): 2e-9 to 2e-8 of their maxima.
    The former tails, one frozen exponential of ``20 / rate`` per stiff rate, settled
    each mode on the equilibrium of their midpoint, ``10 / rate`` back: 2e-6 to 8e-6,
    and with a threshold of 400 the 1.1e8 1/s mode got none below 3.7 us substeps
    (``theta_b_ddot`` 4.9e-5 wrong on the steady state's 3.3 us substeps).
    """
    rates = np.sort(-np.linalg.eigvals(a).real)
    stiff = rates[(rates * substep > _STIFF_RATIO) & (10.0 / np.maximum(rates, 1e-300)
                                                     <= 0.5 * interval)]
    return 10.0 / float(stiff[0]) if stiff.size else 0.0


@dataclass(frozen=True)
class _Grid:
    """Equal intervals ``[start_i, start_i + step]`` [rev] and how each is stepped.

    An unsplit interval takes ``substeps`` CF4 steps over ``step - tail``, then the
    tail. An interval holding a breakpoint is cut into pieces there, one CF4 step
    each; its last piece ends with the tail when it is long enough (twice as long as
    the tail), and is one map of the tail's kind (``_TAILS``) otherwise.
    """

    starts: np.ndarray  # (n,) [rev]
    step: float  # [rev]
    substeps: int
    tail: float  # [rev] the stiff tail's length, 0 without one
    split: np.ndarray  # (n,) bool
    piece_owner: np.ndarray  # (n_pieces,) interval of each piece, pieces in time order
    piece_start: np.ndarray  # (n_pieces,) [rev]
    piece_length: np.ndarray  # (n_pieces,) [rev]
    piece_tail: np.ndarray  # (n_pieces,) -1 for a CF4 piece, _TAILS (see there)


def _repeated_breaks(breaks: np.ndarray, jump: np.ndarray, lo: float, hi: float,
                     span: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """``breaks`` (in ``[0, span)``) repeated over every period ``span`` that meets
    ``[lo, hi]`` (and one more on each side), sorted, with the flag ``jump`` of each:
    True where the stiffness jumps, False at a kink or inside a steep ramp."""
    periods = np.arange(math.floor(lo / span) - 1, math.ceil(hi / span) + 2)
    every = (breaks[None, :] + span * periods[:, None]).ravel()
    order = np.argsort(every, kind="stable")
    return every[order], np.tile(jump, periods.size)[order]


def _make_grid(
    starts: np.ndarray,
    step: float,
    substeps: int,
    breaks: np.ndarray,
    tail: float,
    piece_step: float,
    jumps: np.ndarray | None = None,
) -> _Grid:
    """Cut the intervals at ``breaks`` [rev, in [0, 1)], repeated over revolutions.

    Breakpoints closer than 1e-9 of a step to an interval end count as that end. Pieces
    longer than ``piece_step`` [rev] are cut into equal CF4 steps. ``jumps`` are the
    breaks where the stiffness jumps (default: all of them; the others are kinks).
    """
    # a breakpoint within round-off of an interval end is that end: cutting there would
    # make a piece of length ~1e-16 whose exponential is pure round-off
    tol = 1e-9 * step
    n = starts.size
    if breaks.size:
        # the jumps of every revolution the intervals touch (plus one on each side), so
        # intervals that wrap past 2 pi find theirs with one sorted search
        jump = np.ones(breaks.size, dtype=bool) if jumps is None else np.isin(breaks, jumps)
        allb, alljump = _repeated_breaks(breaks, jump, starts.min(), starts.max() + step)
        first = np.searchsorted(allb, starts + tol, side="right")
        count = np.searchsorted(allb, starts + step - tol, side="left") - first
        # A kink within two tails of the interval end is not cut at: the tail's map
        # steps across it (a linear stiffness through the kink errs by far less than
        # the cut would). Cut there, the last piece would be too short for the tail,
        # and the stiff modes would reach the sample on the lagging equilibrium of a
        # CF4 step (on the steep ramps of a coarsely sampled curve, cut every 0.8 us:
        # 2e-4 of theta_b_ddot's maximum).
        for _ in range(int(count.max(initial=0))):
            last = first + count - 1
            drop = (count > 0) & (allb[np.maximum(last, 0)] > starts + step - 2.0 * tail)
            drop &= ~alljump[np.maximum(last, 0)]
            if not drop.any():
                break
            count = count - drop
    else:
        allb = np.empty(0)
        alljump = np.empty(0, dtype=bool)
        first = count = np.zeros(n, dtype=int)
    # only intervals with a jump inside are cut into pieces; the others keep the cheap
    # uniform substeps (and share the tabulated exponentials)
    split = count > 0
    idx = np.flatnonzero(split)
    owner_l, start_l, length_l, tail_l = [], [], [], []
    if idx.size:
        cnt = count[idx]
        n_cut = int(cnt.max())
        # Each split interval's cut points in a row: its start, the breaks inside it (sorted),
        # its end; inf pads the rows of intervals with fewer breaks.
        cuts = np.full((idx.size, n_cut + 2), np.inf)
        cuts[:, 0] = starts[idx]
        for j in range(n_cut):
            sel = cnt > j
            cuts[sel, 1 + j] = allb[first[idx][sel] + j]
        cuts[np.arange(idx.size), cnt + 1] = starts[idx] + step
        # the last piece after a jump is too short for the tail (see `short` below)
        short_last = (cuts[np.arange(idx.size), cnt + 1] - cuts[np.arange(idx.size), cnt]
                      <= 2.0 * tail) & (tail > 0.0)
        for j in range(n_cut + 1):
            ok = cnt >= j
            a, b = cuts[ok, j], cuts[ok, j + 1]
            last = cnt[ok] == j
            # only the last piece ends at the sample instant, so only it gets the stiff
            # tail (and only when it is long enough to hold it twice over)
            with_tail = last & (b - a > 2.0 * tail) & (tail > 0.0)
            # ... and the piece before a short last one: it ends at the jump, and the
            # stiff modes must reach the jump on their own equilibrium, not on the
            # lagging one of a CF4 step, because they have less than two tails to forget
            # that lag before the sample. Without this tail, an entry 30 ns before the
            # sample left theta_b_ddot 1.3e-5 of its maximum off, falling only with
            # the substep (6.7e-6 at half of it), and a pinion-law loop, whose entry
            # instants move with the substep, did not converge there at all.
            pre_tail = (cnt[ok] == j + 1) & short_last[ok] & (b - a > 2.0 * tail)
            with_tail |= pre_tail
            # A jump within two tails of the interval end (kinks there are not cut at):
            # the stiff modes are still relaxing from it at the sample, and a CF4 step
            # over the short last piece would put them on the equilibrium of its
            # averaged matrix (5e-6 of theta_m_ddot's maximum 300 ns after a tooth
            # entry). The whole piece is one map of the tail's kind instead: exact for
            # the relaxation, to first order in the stiffness slope.
            short = last & ~with_tail & (tail > 0.0)
            b_main = np.where(with_tail, b - tail, b)
            # The -1e-9 keeps a piece that is an exact multiple of piece_step from gaining an
            # extra substep through rounding.
            n_sub = np.maximum(1, np.ceil((b_main - a) / piece_step - 1e-9)).astype(int)
            n_sub[short] = 0
            owner_l.append(idx[ok][short])
            start_l.append(a[short])
            length_l.append((b - a)[short])
            tail_l.append(np.full(int(short.sum()), _TAILS))
            for q in range(int(n_sub.max(initial=0))):
                sub = n_sub > q
                length = (b_main - a)[sub] / n_sub[sub]
                owner_l.append(idx[ok][sub])
                start_l.append(a[sub] + q * length)
                length_l.append(length)
                tail_l.append(np.full(length.size, -1))
            # the tail as one piece: its map comes from _TailTable
            owner_l.append(idx[ok][with_tail])
            start_l.append(b_main[with_tail])
            length_l.append(np.full(int(with_tail.sum()), tail))
            tail_l.append(np.full(int(with_tail.sum()), _TAILS))
        owner = np.concatenate(owner_l)
        pstart = np.concatenate(start_l)
        # the pieces must compose in time order within each interval
        order = np.lexsort((pstart, owner))
        owner, pstart = owner[order], pstart[order]
        plength = np.concatenate(length_l)[order]
        ptail = np.concatenate(tail_l)[order]
    else:
        owner = ptail = np.empty(0, dtype=int)
        pstart = plength = np.empty(0)
    return _Grid(
        starts=starts,
        step=step,
        substeps=substeps,
        tail=tail,
        split=split,
        piece_owner=owner,
        piece_start=pstart,
        piece_length=plength,
        piece_tail=ptail,
    )


def _max_substep(gearbox: Gearbox, meshes: Sequence[MeshStiffness], speed: float) -> float:
    """[s] Longest CF4 substep for these curves at the pinion speed ``speed`` [Hz] (also
    for the pieces of cut intervals).

    A potential-energy curve is cut only at its jumps and steps ``_base_substep`` (5 us
    on the baseline up to 30 Hz). A
    curve with kinks or steep ramps to cut at (``MeshStiffness.step_angles`` beyond its
    breakpoints: a coarsely sampled or measured curve, jumps smoothed over a sample)
    varies at the scale of its samples, and the stiff coupling follows it less
    smoothly: against a stiff reference, 5 us left 4.2e-6 / 1.7e-6 / 1.2e-6 of the
    acceleration maximum at 256 / 1024 / 4096 samples per revolution, 2.5 us
    3.0e-7 / 1.4e-7 / 1.8e-7. Such curves step half as long.
    """
    rough = any(m.step_angles().size > m.breakpoints.size for m in meshes)
    return _base_substep(gearbox, meshes, speed) * (0.5 if rough else 1.0)


def _substep_count(seconds: float, longest: float) -> int:
    """The fewest equal CF4 substeps of at most ``longest`` in ``seconds`` (any one
    unit): the -1e-9 keeps an exact multiple of ``longest`` from gaining a substep
    through rounding."""
    return max(1, math.ceil(seconds / longest - 1e-9))


def _interval_grid(
    model: _Reduced,
    speed: float,
    breaks: np.ndarray,
    k_ref: float,
    starts: np.ndarray,
    step: float,
    jumps: np.ndarray | None = None,
    max_substep: float = _MAX_SUBSTEP,
) -> _Grid:
    """Intervals [starts, starts + step] [rev] with their CF4 substeps and stiff tail.

    ``speed`` [Hz], ``breaks`` [rev] the stiffness jumps within a revolution, ``k_ref``
    [N/m] the stiffness that sets the stiff rates of the tail, ``jumps`` [rev] the breaks
    where the stiffness jumps (default all; the others are kinks), ``max_substep`` [s]
    the longest CF4 step (see :func:`_max_substep`).
    """
    seconds = step / speed
    # the fewest equal CF4 substeps of at most max_substep: fourth order makes the
    # error fall 16-fold per halving, and 10 us is accurate to 1e-8 (docs/simulation.md)
    m = _substep_count(seconds, max_substep)
    # the state matrix at the mean stiffness, without the forcing column
    a = model.a0[:-1, :-1] + k_ref * model.a1[:-1, :-1]
    tail = _stiff_tail(a, seconds / m, seconds) * speed
    return _make_grid(starts, step, m, breaks, tail, max_substep * speed, jumps)


def _stiffness_at(
    meshes: Sequence[MeshStiffness], u: np.ndarray, revolutions: int = 1
) -> np.ndarray:
    """[N/m] Stiffness of every mesh at times ``u`` [periods of ``revolutions`` pinion
    revolutions]: shape (n_meshes, *u.shape).

    The angles are sorted once for all meshes (sorted look-ups are a third faster).
    """
    # Sorting the angles once lets the piecewise-linear lookup run on sorted queries; the
    # results are scattered back to the caller's order.
    theta = (_TWO_PI * revolutions) * np.mod(np.asarray(u, dtype=float).ravel(), 1.0)
    order = np.argsort(theta, kind="stable")
    out = np.empty((len(meshes), theta.size))
    out[:, order] = stiffness_of_many(meshes, theta[order])
    return out.reshape(len(meshes), *np.shape(u))


def _kappas(k_c1: np.ndarray, k_c2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """[N/m] Effective stiffness of the two CF4 exponentials, in the order applied.

    ``h (a2 A(c1) + a1 A(c2)) = (h / 2) (A0 + kappa A1)`` because ``a1 + a2 = 1/2``;
    the first exponential weights the earlier node more.
    """
    return 2.0 * (_A2 * k_c1 + _A1 * k_c2), 2.0 * (_A1 * k_c1 + _A2 * k_c2)


def _work_list(values: np.ndarray) -> np.ndarray:
    """(n_meshes, n) bool: maps to compute; the others equal the first mesh's maps.

    ``values`` (n_meshes, n, ...) are the stiffness values an interval's map depends on;
    values within 1e-13 (relative) of the first mesh's count as equal: the maps then
    agree to round-off, far below the 1e-10 of the exponential tables.
    """
    work = np.ones(values.shape[:2], dtype=bool)
    if values.shape[0] > 1:
        close = np.abs(values[1:] - values[:1]) <= _SAME_RTOL * np.abs(values[:1])
        work[1:] = ~close.reshape(values.shape[0] - 1, values.shape[1], -1).all(axis=-1)
    return work


@dataclass(frozen=True)
class _Maps:
    """Transition maps of several meshes that mostly agree with the first one's.

    ``base`` (n, 11, 11) are the first mesh's maps. Each part ``(cases, index, values)``
    of ``overrides`` says: mesh ``cases[j]`` has the map ``values[j]`` at interval
    ``index[j]``; everywhere else a mesh has the base map.
    """

    base: np.ndarray
    overrides: list[tuple[np.ndarray, np.ndarray, np.ndarray]]
    n_case: int


def _compose_by_rank(
    e: np.ndarray, group: np.ndarray, rank: np.ndarray, n_group: int
) -> np.ndarray:
    """Products (n_group, 11, 11) of the factors ``e`` of each group, in order of rank."""
    out = np.empty((n_group, _N_AUG, _N_AUG))
    # Rank r is the position of a factor within its product: one batched matmul per rank
    # multiplies every group by its next factor from the left (later factors on the left).
    for r in range(int(rank.max(initial=-1)) + 1):
        sel = np.flatnonzero(rank == r)
        out[group[sel]] = e[sel] if r == 0 else e[sel] @ out[group[sel]]
    return out


def _grid_maps(
    model: _Reduced, meshes: Sequence[MeshStiffness], grid: _Grid, speed: float,
    revolutions: int = 1,
) -> _Maps:
    """Affine transition maps of the grid intervals for every mesh.

    The grid is measured in periods of ``revolutions`` pinion revolutions and ``speed``
    [Hz] is the frequency of that period (``input_speed / revolutions``).

    Maps of an interval whose stiffness values agree with the first mesh's (to
    round-off) are not computed again (a cracked tooth changes the stiffness only while
    it is engaged).
    Exponentials of a fixed length come from :class:`_ExpTable`, the others (CF4 steps
    of pieces cut at breakpoints) from the batched Pade exponential.
    """
    n_case, n = len(meshes), grid.starts.size
    m, tail = grid.substeps, grid.tail
    main = (grid.step - tail) / m  # [rev] CF4 substep of an unsplit interval
    base = np.empty((n, _N_AUG, _N_AUG))
    overrides = []

    # stiffness values: unsplit intervals at 2 m Gauss nodes, then at a quarter and
    # three quarters of the tail (their mean and slope give its map, _TailTable)
    regular = np.flatnonzero(~grid.split)
    tail_mid = grid.step - tail + tail * np.array([0.25, 0.75]) if tail else np.empty(0)
    offsets = np.concatenate(
        [(np.arange(m)[:, None] + np.array([_C1, _C2])[None, :]).ravel() * main, tail_mid]
    )
    k_reg = _stiffness_at(meshes, grid.starts[regular][:, None] + offsets[None, :],
                          revolutions)
    work_reg = _work_list(k_reg)
    rc, ri = np.nonzero(work_reg)
    kr = k_reg[rc, ri]  # (n_work, 2 m, and 2 more with a tail)
    del k_reg
    # Over a period of several revolutions (a gear-tooth fault, the hunting period) most
    # intervals repeat one of another revolution: the same phase within the revolution,
    # the faulted gear tooth out of contact. The map of an unsplit interval depends on
    # nothing but its stiffness values, so intervals whose values agree to within
    # _REPEAT_QUANTUM of the largest stiffness (round-off; the maps then agree far below
    # the 1e-10 of the exponential tables) share one map: computed for one, copied to all.
    # A one-revolution grid keeps its maps exactly as computed (no interval repeats).
    repeat = None
    if revolutions > 1 and kr.shape[0] > 1:
        quantum = float(np.abs(kr).max()) * _REPEAT_QUANTUM
        _, first_u, repeat = np.unique(np.round(kr / quantum).astype(np.int64), axis=0,
                                       return_index=True, return_inverse=True)
        kr = kr[first_u]
        repeat = repeat.ravel()
    # Gauss nodes alternate c1, c2 along the offsets: even columns are c1, odd ones c2.
    kap_cf4 = _kappas(kr[:, 0 : 2 * m : 2], kr[:, 1 : 2 * m : 2])  # 2 x (n_work, m)

    # pieces of split intervals, grouped by interval
    owner = grid.piece_owner
    cf4 = grid.piece_tail == -1
    ps, pl = grid.piece_start, grid.piece_length
    # stiffness at the Gauss nodes of a CF4 piece, and at a quarter and three quarters
    # of a piece of the tail's kind (their mean and slope give its map)
    piece_pts = ps[:, None] + np.where(cf4[:, None], np.array([_C1, _C2])[None, :],
                                       np.array([0.25, 0.75])[None, :]) * pl[:, None]
    k_pc = _stiffness_at(meshes, piece_pts, revolutions)  # (C, n_pieces, 2)
    if owner.size:
        # Pieces are sorted by interval: `first` marks where each interval's run begins,
        # `group` numbers the intervals, and `rank` is each piece's position within its run.
        first = np.r_[True, owner[1:] != owner[:-1]]
        group = np.cumsum(first) - 1
        n_group = int(group[-1]) + 1
        rank = np.arange(owner.size) - np.flatnonzero(first)[group]
        # Pad the pieces of each interval to one length so that whole intervals compare in
        # _work_list; padding zeros agree between meshes and never mark work.
        padded = np.zeros((n_case, n_group, int(rank.max()) + 1, 2))
        padded[:, group, rank] = k_pc
        work_grp = _work_list(padded)  # (C, n_group)
        work_pc = work_grp[:, group]
    else:
        work_pc = np.zeros((n_case, 0), dtype=bool)
    pc, pi = np.nonzero(work_pc)

    # tables of the fixed-length exponentials
    # One table spans every stiffness value that its step length meets, so each fixed
    # step length costs one set of exponentials for all intervals and meshes.
    def table(tau: float, *values: np.ndarray) -> _ExpTable:
        lo = min((float(v.min()) for v in values if v.size), default=0.0)
        hi = max((float(v.max()) for v in values if v.size), default=0.0)
        return _ExpTable(model.a0, model.a1, tau / speed, lo, hi)

    # the tail of every sample instant: one table, over the centre stiffnesses of the
    # unsplit intervals' tails and the cut intervals' tail pieces
    if tail:
        centres = [0.5 * (kr[:, 2 * m] + kr[:, 2 * m + 1])]
        sel = (grid.piece_tail[pi] == _TAILS) & (np.abs(pl[pi] - tail) <= 1e-9 * tail)
        centres.append(k_pc[pc[sel], pi[sel]].mean(axis=-1))
        lo = min((float(c.min()) for c in centres if c.size), default=0.0)
        hi = max((float(c.max()) for c in centres if c.size), default=0.0)
        tail_table = _TailTable(model.a0, model.a1, tail / speed, lo, hi)

    # unsplit intervals: product of the exponentials in time order
    if ri.size:
        # The CF4 exponentials are of length h/2 (see _kappas); all unsplit intervals share
        # the same substep h, hence one table.
        cf4_table = table(0.5 * main, *kap_cf4)
        prod = None
        for j in range(m):
            for kap in kap_cf4:
                e = cf4_table(kap[:, j])
                # Later exponentials multiply from the left (applied after the earlier ones).
                prod = e if prod is None else e @ prod
        if tail:
            prod = tail_table.maps(tail / speed, kr[:, 2 * m], kr[:, 2 * m + 1]) @ prod
        if repeat is not None:
            prod = prod[repeat]  # every interval of the work list gets its class's map
        n0 = int(np.count_nonzero(rc == 0))  # the work list is ordered by mesh
        base[regular[ri[:n0]]] = prod[:n0]
        overrides.append((rc[n0:], regular[ri[n0:]], prod[n0:]))
        del prod

    # split intervals: exponentials of every piece, composed in time order
    if owner.size:
        e_pc = np.empty((pc.size, _N_AUG, _N_AUG))
        sel_cf4 = cf4[pi]
        if sel_cf4.any():
            c, i = pc[sel_cf4], pi[sel_cf4]
            ka, kb = _kappas(k_pc[c, i, 0], k_pc[c, i, 1])
            # Pieces of split intervals have their own lengths, so no table applies: their
            # exponentials are computed directly (there are few of them, one per jump).
            tau = 0.5 * pl[i] / speed
            if revolutions > 1:
                # as for the unsplit intervals: a piece that repeats one of another
                # revolution (same length and stiffness to round-off) shares its map
                # the piece ends carry the round-off of the period's times (2e-16 of
                # the period, ~4e-16 s): lengths are compared relative to themselves,
                # in steps of 2**-32 of log2 (1.6e-10), so a short piece only meets its
                # own length
                key = np.column_stack([np.log2(tau) * 2.0**32,
                                       np.column_stack([ka, kb])
                                       / (float(np.abs([ka, kb]).max()) * _REPEAT_QUANTUM)])
                _, first_u, same = np.unique(np.round(key).astype(np.int64), axis=0,
                                             return_index=True, return_inverse=True)
                tau_u, ka_u, kb_u = tau[first_u], ka[first_u], kb[first_u]
                e_u = _direct_expm(model, tau_u, kb_u) @ _direct_expm(model, tau_u, ka_u)
                e_pc[sel_cf4] = e_u[same.ravel()]
            else:
                # ka is applied first (the right factor), as _kappas orders them.
                e_pc[sel_cf4] = _direct_expm(model, tau, kb) @ _direct_expm(model, tau, ka)
        # the tails, and the short last pieces after a jump: maps to first order in the
        # stiffness slope
        sel = grid.piece_tail[pi] == _TAILS
        if sel.any():
            k_in = k_pc[pc[sel], pi[sel]]
            e_pc[sel] = tail_table.maps(pl[pi[sel]] / speed, k_in[:, 0], k_in[:, 1])
        # one product per (case, interval) pair of the work list
        pair_c, pair_g = np.nonzero(work_grp)
        pair_id = np.full((n_case, n_group), -1)
        pair_id[pair_c, pair_g] = np.arange(pair_c.size)
        prods = _compose_by_rank(e_pc, pair_id[pc, group[pi]], rank[pi], pair_c.size)
        interval = owner[first][pair_g]
        n0 = int(np.count_nonzero(pair_c == 0))
        base[interval[:n0]] = prods[:n0]
        overrides.append((pair_c[n0:], interval[n0:], prods[n0:]))
    return _Maps(base=base, overrides=overrides, n_case=n_case)


# =====================================================================================
# Blockwise evaluation of the affine recursion
# =====================================================================================
def _tree_product(maps: np.ndarray, axis: int) -> np.ndarray:
    """Ordered product ``maps[n-1] @ ... @ maps[0]`` along ``axis`` (a batched reduction)."""
    x = np.moveaxis(maps, axis, 0)
    # Pairwise reduction: log2(n) batched products instead of n sequential ones; an odd
    # count is padded with the identity. x[1::2] @ x[0::2] keeps the later map on the left.
    while x.shape[0] > 1:
        if x.shape[0] % 2:
            x = np.concatenate([x, np.broadcast_to(np.eye(_N_AUG), (1, *x.shape[1:]))])
        x = x[1::2] @ x[0::2]
    return x[0]


class _Blocks:
    """The maps of one period cut into blocks of about sqrt(n), composed per block.

    Blocks where a mesh agrees with the first mesh share its maps and block product.
    ``total`` is the period's map (the monodromy matrix, augmented) of every mesh;
    ``fill`` evaluates the recursion ``w[i + 1] = maps[i] @ w[i]`` from start columns:
    one short sequential pass over blocks, then all blocks filled in at once.
    """

    def __init__(self, maps: _Maps):
        n = maps.base.shape[0]
        self.n, self.n_case = n, maps.n_case
        # Blocks of sqrt(n) maps balance the two sequential passes of fill(): one over the
        # blocks and one within a block, each of about sqrt(n) steps.
        self.length = length = max(1, math.isqrt(n))
        self.n_blocks = n_blocks = -(-n // length)
        base = maps.base
        pad = n_blocks * length - n
        # Identity maps pad the last block; fill() trims the padded states again.
        if pad:
            base = np.concatenate([base, np.broadcast_to(np.eye(_N_AUG), (pad, _N_AUG, _N_AUG))])
        self.base = base.reshape(n_blocks, length, _N_AUG, _N_AUG)
        # blocks of other meshes that differ from the first mesh's
        # Each (mesh, block) pair is encoded as one integer key, c * n_blocks + block.
        keys = [c * n_blocks + i // length for c, i, _ in maps.overrides]
        pairs = np.unique(np.concatenate(keys)) if keys else np.empty(0, dtype=int)
        self.pair_case, self.pair_block = pairs // n_blocks, pairs % n_blocks
        own = self.base[self.pair_block]  # a copy (fancy indexing)
        for key, (_, index, values) in zip(keys, maps.overrides, strict=True):
            own[np.searchsorted(pairs, key), index % length] = values
        self.own = own  # (n_pairs, length, 11, 11)
        products = _tree_product(np.concatenate([self.base, own]), axis=1)
        # Every mesh starts with the first mesh's block products; only its differing blocks
        # are replaced by their own.
        self.block_maps = np.broadcast_to(
            products[None, :n_blocks], (self.n_case, n_blocks, _N_AUG, _N_AUG)
        ).copy()
        self.block_maps[self.pair_case, self.pair_block] = products[n_blocks:]

    def total(self) -> np.ndarray:
        """(C, 11, 11) product of all maps of the period."""
        return _tree_product(self.block_maps, axis=1)

    def fill(self, w0: np.ndarray) -> np.ndarray:
        """States (C, n, 11, r) before each map, from start columns ``w0`` (C, 11, r)."""
        c, nb, length = self.n_case, self.n_blocks, self.length
        r = w0.shape[-1]
        starts = np.empty((c, nb, _N_AUG, r))
        starts[:, 0] = w0
        # Sequential over the blocks (about sqrt(n) steps); then every block advances at once.
        for b in range(nb - 1):
            starts[:, b + 1] = self.block_maps[:, b] @ starts[:, b]
        fill = np.empty((c, nb, length, _N_AUG, r))
        fill[:, :, 0] = starts
        for j in range(length - 1):
            fill[:, :, j + 1] = self.base[None, :, j] @ fill[:, :, j]
        if self.pair_case.size:
            own = np.empty((self.pair_case.size, length, _N_AUG, r))
            own[:, 0] = starts[self.pair_case, self.pair_block]
            for j in range(length - 1):
                own[:, j + 1] = self.own[:, j] @ own[:, j]
            fill[self.pair_case, self.pair_block] = own
        return fill.reshape(c, nb * length, _N_AUG, r)[:, : self.n]


_GROWTH_TOL = 1e-9
"""A multiplier modulus above ``1 + _GROWTH_TOL`` is growth, not round-off of 1."""


def _spectral_radius(monodromy: np.ndarray) -> np.ndarray:
    """(C,) largest Floquet multiplier modulus of augmented maps (C, 11, 11).

    The simulation's own measure of stability (it does not import
    :mod:`gearctrl.stability`): the homogeneous block ``Phi`` of ``[[Phi, gamma], [0, 1]]``.
    """
    # The homogeneous part: the forcing column does not affect the multipliers.
    phi = monodromy[:, :-1, :-1]
    if not np.all(np.isfinite(phi)):
        return np.full(phi.shape[0], np.inf)
    return np.abs(np.linalg.eigvals(phi)).max(axis=-1)


def _steady_state(monodromy: np.ndarray) -> np.ndarray:
    """Augmented periodic initial states (C, 11) from the grid-period maps (C, 11, 11)."""
    # the augmented map is [[Phi, gamma], [0, 1]]: the periodic state is the fixed point
    # z0 = Phi z0 + gamma, which exists (and is unique) iff every multiplier |mu| < 1
    phi = monodromy[:, :-1, :-1]
    gamma = monodromy[:, :-1, -1]
    radius = _spectral_radius(monodromy)
    # 1 - 1e-12: a multiplier this close to the unit circle leaves I - Phi conditioned
    # worse than 1e12, and the steady state below would be meaningless.
    if np.any(radius >= 1.0 - 1e-12):
        rho = float(radius.max())
        if rho > 1.0 + _GROWTH_TOL:
            # a multiplier outside the unit circle: the stiffness variation pumps energy
            # into a mode faster than the damping removes it
            raise ValueError(
                "no periodic steady state: parametric instability at this speed, the "
                f"largest Floquet multiplier has modulus {rho:.6g} > 1 (the free "
                "vibration grows by that factor per period of the mesh curve); change the "
                "speed or add damping (gearctrl.simulate(..., steady_state=False) shows the "
                "growing transient)"
            )
        raise ValueError(
            "no periodic steady state: a Floquet multiplier lies on the unit circle "
            f"(modulus {rho:.12g}): a mode has no damping, so free vibrations never "
            "decay; add damping (gearctrl.simulate(..., steady_state=False) shows the "
            "free vibration)"
        )
    eye = np.eye(_N_AUG - 1)
    # (I - Phi) z0 = gamma: the fixed point of the period map, i.e. the periodic response.
    z0 = np.linalg.solve(eye[None] - phi, gamma[..., None])[..., 0]
    return np.concatenate([z0, np.ones((z0.shape[0], 1))], axis=1)
