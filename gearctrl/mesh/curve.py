"""The mesh stiffness curve over one pinion revolution: :class:`MeshStiffness`.

The container is independent of how the curve was obtained: the potential-energy model
(:func:`gearctrl.mesh.mesh_stiffness`) and measured or FE curves
(:meth:`MeshStiffness.from_samples`) give the same object. Between breakpoints (tooth
entries and exits, where the number of engaged pairs changes and the stiffness jumps)
the curve is interpolated linearly *within* each smooth piece, never across a jump, so
the simulator sees the jumps exactly where the geometry puts them.

Drawing lives in :func:`gearctrl.plot.mesh_stiffness_plot`; this module never imports
matplotlib.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import as_numeric_array, check_finite_array, check_integer, check_positive
from ..gear import GearPair
from .crack import Crack

__all__ = ["MeshStiffness", "stiffness_of_many"]

_TWO_PI = 2.0 * math.pi


# =====================================================================================
# MeshStiffness
# =====================================================================================
def _readonly(a: np.ndarray) -> np.ndarray:
    # A private read-only copy: the frozen curve must not change under its callers.
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class MeshStiffness:
    """Total mesh stiffness over one pinion revolution.

    Build it with :func:`mesh_stiffness` (potential-energy model) or
    :meth:`from_samples` (a curve from FE or measurements).

    Attributes
    ----------
    angle : ndarray, shape (n_points,)
        [rad] Pinion angle samples in [0, 2 pi), increasing (uniform from
        :func:`mesh_stiffness`). See the module docstring for the angle convention.
    stiffness : ndarray, shape (n_points,)
        [N/m] Total mesh stiffness at ``angle`` (right-hand limit at a jump).
    pair_stiffness : ndarray, shape (n_pinion, n_points)
        [N/m] Stiffness of the tooth pair formed by pinion tooth ``j``, 0 where that tooth
        is not engaged; NaN if unknown (:meth:`from_samples` without it).
    n_pinion : int
        Pinion tooth count = mesh periods per revolution.
    contact_ratio : float
        Transverse contact ratio (NaN if unknown).
    breakpoints : ndarray
        [rad] Sorted angles in [0, 2 pi) where the curve jumps (tooth entries and exits);
        empty if unknown.
    crack : Crack or None
        The crack the curve was computed with.
    model : str or None
        The tooth model that made the curve (``"tian"`` or ``"improved"``, see
        :func:`mesh_stiffness`), or a label given to :meth:`from_samples`; None if unknown.
    pair : GearPair or None
        The gear pair the curve was computed for (always set by :func:`mesh_stiffness`).
        The simulator, the Floquet analysis and the LTV system refuse a curve of another
        pair. None for a :meth:`from_samples` curve given without ``pair=``: then the
        caller vouches that it belongs to the gearbox (only the tooth count is checked).
    faults : tuple
        Every tooth fault the curve was computed with (:class:`Crack`,
        :class:`~gearctrl.mesh.Spall`, :class:`~gearctrl.mesh.ToothBreakage`), the
        ``crack=`` argument first; empty if healthy.
    crack_model : str or None
        The crack model of a curve with a root crack (``"section"`` or ``"fracture"``, see
        :func:`mesh_stiffness`); None without a crack or if unknown.
    revolutions : int, default 1
        Pinion revolutions the curve spans before it repeats: 1, or the hunting period
        ``n_gear / gcd(n_pinion, n_gear)`` when a gear tooth is faulted (a gear fault
        meets every pinion tooth in turn). ``angle`` and ``breakpoints`` then lie in
        ``[0, 2 pi revolutions)`` and evaluation is periodic over that span; the
        simulator, :func:`~gearctrl.simulation.monodromy` and
        :func:`~gearctrl.floquet` then work over that whole period (see
        ``docs/simulation.md``, the hunting period).

    Examples
    --------
    >>> import gearctrl as gc
    >>> from gearctrl.mesh import mesh_stiffness
    >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
    >>> k = mesh_stiffness(pair, foundation=False)
    >>> round(k.mean / 1e8, 2), k.n_pinion, k.breakpoints.size, k.model
    (6.95, 19, 38, 'improved')
    """

    angle: np.ndarray
    stiffness: np.ndarray
    pair_stiffness: np.ndarray
    n_pinion: int
    contact_ratio: float
    breakpoints: np.ndarray
    crack: Crack | None = None
    model: str | None = None
    pair: GearPair | None = None
    # the faults of the curve and the revolutions it spans (gear faults)
    faults: tuple = ()
    revolutions: int = 1
    crack_model: str | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        # a curve with gear faults spans the hunting period
        revolutions = check_integer("revolutions", self.revolutions, minimum=1)
        span = _TWO_PI * revolutions
        set_(self, "revolutions", revolutions)
        set_(self, "faults", tuple(self.faults))
        angle = check_finite_array("angle", self.angle, ndim=1)
        stiffness = check_finite_array("stiffness", self.stiffness, ndim=1)
        n_pinion = check_integer("n_pinion", self.n_pinion, minimum=1)
        if angle.size < 2:
            raise ValueError(f"angle needs at least 2 samples, got {angle.size}")
        if stiffness.shape != angle.shape:
            raise ValueError(
                f"stiffness must have the shape of angle {angle.shape}, got {stiffness.shape}"
            )
        if angle[0] < 0.0 or angle[-1] >= span or np.any(np.diff(angle) <= 0.0):
            raise ValueError(
                f"angle must increase strictly within {revolutions} revolution(s) "
                f"[0, {2 * revolutions} pi) rad, got "
                f"values from {angle.min():.6g} to {angle.max():.6g}"
                + ("" if np.all(np.diff(angle) > 0.0) else " (not strictly increasing)")
            )
        if np.any(stiffness <= 0.0):
            raise ValueError(
                f"stiffness must be > 0 N/m everywhere, got minimum {stiffness.min():.6g}"
            )
        pair_k = as_numeric_array("pair_stiffness", self.pair_stiffness)  # NaN: unknown
        if pair_k.shape != (n_pinion, angle.size):
            raise ValueError(
                f"pair_stiffness must have shape (n_pinion, n_points) = "
                f"({n_pinion}, {angle.size}), got {pair_k.shape}"
            )
        bps = as_numeric_array("breakpoints", self.breakpoints).ravel()
        if bps.size:
            if not np.all(np.isfinite(bps)) or bps.min() < 0.0 or bps.max() >= span:
                raise ValueError(
                    f"breakpoints must be finite angles in [0, {2 * revolutions} pi) rad"
                )
            bps = np.unique(bps)
            # Evaluation interpolates only within a piece, so a piece without samples would have
            # no value at all.
            piece = _piece_index(angle, bps)
            missing = np.setdiff1d(np.arange(bps.size), piece)
            if missing.size:
                b = bps[missing[0]]
                raise ValueError(
                    "every smooth piece between breakpoints needs at least one sample; "
                    f"none in the piece starting at {b:.6g} rad"
                )
        contact_ratio = float(self.contact_ratio)
        if self.crack is not None and not isinstance(self.crack, Crack):
            raise TypeError(f"crack must be a Crack or None, got {type(self.crack).__name__}")
        if self.model is not None and not isinstance(self.model, str):
            raise TypeError(f"model must be a str or None, got {type(self.model).__name__}")
        if self.pair is not None:
            if not isinstance(self.pair, GearPair):
                raise TypeError(
                    f"pair must be a GearPair or None, got {self.pair!r} "
                    f"({type(self.pair).__name__})"
                )
            if self.pair.n_pinion != n_pinion:
                raise ValueError(
                    f"pair has a {self.pair.n_pinion}-tooth pinion but the curve has "
                    f"n_pinion={n_pinion} mesh periods per revolution"
                )
        set_(self, "angle", _readonly(angle))
        set_(self, "stiffness", _readonly(stiffness))
        set_(self, "pair_stiffness", _readonly(pair_k))
        set_(self, "n_pinion", n_pinion)
        set_(self, "contact_ratio", contact_ratio)
        set_(self, "breakpoints", _readonly(bps))

    # -- construction -------------------------------------------------------------
    @classmethod
    def from_samples(
        cls,
        angle: Any,
        stiffness: Any,
        *,
        n_pinion: int,
        breakpoints: Any = None,
        pair_stiffness: Any = None,
        contact_ratio: float | None = None,
        crack: Crack | None = None,
        model: str | None = None,
        pair: GearPair | None = None,
    ) -> MeshStiffness:
        """A mesh stiffness curve from samples over one revolution (FE, measurements).

        Parameters
        ----------
        angle : array_like, shape (n,)
            [rad] Pinion angles, strictly increasing within [0, 2 pi), same convention as
            :func:`mesh_stiffness` (tooth ``j`` enters at ``2 pi j / n_pinion``).
        stiffness : array_like, shape (n,)
            [N/m] Total mesh stiffness, finite and > 0.
        n_pinion : int
            Pinion tooth count (mesh periods per revolution).
        breakpoints : array_like, optional
            [rad] Angles in [0, 2 pi) where the curve jumps; interpolation never crosses
            them. Default: none (the curve is interpolated as one smooth periodic piece).
        pair_stiffness : array_like, shape (n_pinion, n), optional
            [N/m] Per-tooth-pair stiffness; default NaN (unknown).
        contact_ratio : float, optional
            Default: estimated from ``pair_stiffness`` if given, else NaN.
        crack : Crack, optional
            The crack the curve belongs to, if any.
        model : str, optional
            What made the curve (e.g. ``"fe"``); default None (unknown).
        pair : GearPair, optional
            The pair the curve belongs to; the simulator then refuses it for a gearbox
            of another pair. Default None: the caller vouches for the curve, and only
            its tooth count ``n_pinion`` is checked against a gearbox.

        Raises
        ------
        ValueError
            If the angles do not increase strictly within one revolution, the stiffness
            is not finite and positive, shapes disagree, or a piece between breakpoints
            holds no sample.

        Examples
        --------
        A square wave over 19 mesh periods, 1.6e9 N/m in double contact for 0.6 of each
        period and 1.0e9 N/m in single contact, with its jumps as breakpoints:

        >>> import numpy as np
        >>> from gearctrl.mesh import MeshStiffness
        >>> theta = np.linspace(0, 2 * np.pi, 19 * 20, endpoint=False)
        >>> phase = (theta * 19 / (2 * np.pi)) % 1.0
        >>> jumps = 2 * np.pi * np.concatenate([np.arange(19), np.arange(19) + 0.6]) / 19
        >>> k = MeshStiffness.from_samples(theta, np.where(phase < 0.6, 1.6e9, 1.0e9),
        ...                                n_pinion=19, breakpoints=jumps)
        >>> round(k.mean / 1e9, 3), round(float(k(2 * np.pi * 0.7 / 19)) / 1e9, 3)
        (1.36, 1.0)
        """
        angle = check_finite_array("angle", angle, ndim=1)
        n_pinion = check_integer("n_pinion", n_pinion, minimum=1)
        if pair_stiffness is None:
            pair_k = np.full((n_pinion, angle.size), np.nan)
        else:
            pair_k = check_finite_array("pair_stiffness", pair_stiffness, ndim=2)
            if np.any(pair_k < 0.0):
                raise ValueError("pair_stiffness must be >= 0 N/m (0 where not engaged)")
        if contact_ratio is None:
            if pair_stiffness is None:
                contact_ratio = math.nan
            elif pair_k.shape[1] == angle.size and angle.size:
                # engaged samples per tooth over samples per mesh period
                # Each tooth is engaged for contact_ratio mesh periods: summed over the
                # n_pinion rows, the engaged samples are contact_ratio times the samples
                # of the revolution.
                contact_ratio = float(np.count_nonzero(pair_k > 0.0)) / angle.size
            else:
                contact_ratio = math.nan
        else:
            contact_ratio = check_positive("contact_ratio", contact_ratio)
        bps = (
            np.empty(0)
            if breakpoints is None
            else check_finite_array("breakpoints", breakpoints).ravel()
        )
        return cls(
            angle=angle,
            stiffness=stiffness,
            pair_stiffness=pair_k,
            n_pinion=n_pinion,
            contact_ratio=contact_ratio,
            breakpoints=bps,
            crack=crack,
            model=model,
            pair=pair,
        )

    # -- evaluation ---------------------------------------------------------------
    @property
    def _segments(self) -> tuple:
        """The interpolation rule per stretch between samples and breakpoints
        (:func:`_segment_table`). The curve is frozen, so the table is too: a simulation
        evaluates it at tens of thousands of angles per pass."""
        cache = self.__dict__
        if "_segment_table" not in cache:
            cache["_segment_table"] = _segment_table(self.angle, self.breakpoints,
                                                     self.period)
        return cache["_segment_table"]

    @property
    def mean(self) -> float:
        """[N/m] Mean stiffness over the revolution (of the piecewise-linear curve).

        Examples
        --------
        >>> import gearctrl as gc
        >>> from gearctrl.mesh import mesh_stiffness
        >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
        >>> round(mesh_stiffness(pair).mean / 1e8, 2)
        3.37
        """
        # the curve is frozen, so its mean is too: every simulation of it asks for it
        cache = self.__dict__
        if "_mean" not in cache:
            cache["_mean"] = _piecewise_mean(self.angle, self.stiffness, self.breakpoints,
                                             self.period)
        return cache["_mean"]

    @property
    def period(self) -> float:
        """[rad] Pinion angle over which the curve repeats, ``2 pi revolutions``.

        Examples
        --------
        >>> import gearctrl as gc
        >>> from gearctrl.mesh import mesh_stiffness
        >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
        >>> round(mesh_stiffness(pair).period, 4)  # one pinion revolution
        6.2832
        """
        return _TWO_PI * self.revolutions

    # -- repr: one short line, no arrays ---------------------------------------------
    def __repr__(self) -> str:
        """One line: pinion, samples, mean stiffness, crack and model (no arrays).

        >>> import gearctrl as gc
        >>> gc.mesh_stiffness(gc.baseline().pair, n_points=512)
        MeshStiffness(n_pinion=19, n_points=512, mean=3.37e+08 N/m, crack=None, model='improved')
        """
        crack = "None" if self.crack is None else (
            f"{self.crack.depth * 1e3:.4g} mm at {self.crack.angle:g} deg on tooth "
            f"{self.crack.tooth}"
        )
        return (
            f"MeshStiffness(n_pinion={self.n_pinion}, n_points={self.angle.size}, "
            f"mean={self.mean:.3g} N/m, crack={crack}, model={self.model!r})"
        )

    def __call__(self, angle: Any) -> np.ndarray:
        """[N/m] Stiffness at pinion angles ``angle`` [rad] (any real values, periodic).

        Linear interpolation between samples of the same smooth piece; near a breakpoint
        the piece's end samples are extrapolated, so the jump stays sharp. At a breakpoint
        the right-hand limit is returned; an angle within 16 rounding units (of its own
        magnitude) below a breakpoint counts as the breakpoint, so ``k(2 pi f t)`` at the
        exact time of a tooth entry gets the entered state. The result has the shape of
        ``angle``.

        Examples
        --------
        >>> import numpy as np
        >>> import gearctrl as gc
        >>> from gearctrl.mesh import mesh_stiffness
        >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
        >>> k = mesh_stiffness(pair, foundation=False)
        >>> bool(np.isclose(k(2 * np.pi), k(0.0)))
        True
        >>> round(float(k(0.0)) / 1e9, 3)  # tooth 0 enters: double contact
        0.78
        """
        theta = check_finite_array("angle", angle)  # refuses complex and ragged input
        out = _evaluate(self, self.stiffness, theta.ravel())
        return out.reshape(theta.shape)[()]

    def at_time(self, t: Any, input_speed: float) -> np.ndarray:
        """[N/m] Stiffness at times ``t`` [s] for a constant pinion speed [Hz].

        Equals ``self(2 pi input_speed t)``; the pinion angle is 0 at ``t = 0``.

        Examples
        --------
        >>> import gearctrl as gc
        >>> from gearctrl.mesh import mesh_stiffness
        >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
        >>> k = mesh_stiffness(pair, foundation=False)
        >>> bool(k.at_time(1 / 30, 30.0) == k(0.0))  # one revolution at 30 Hz
        True
        """
        speed = check_positive("input_speed", input_speed)
        times = check_finite_array("t", t)
        # Constant speed: the pinion angle is 2 pi f t.
        return self(_TWO_PI * speed * times)

    def interval_moments(self, lo: Any, hi: Any) -> tuple[np.ndarray, np.ndarray]:
        """[N/m] The mean and the first Legendre moment of the curve over angle intervals.

        For each interval ``[lo, hi]`` [rad] (``0 < hi - lo`` below one period, no
        breakpoint strictly inside), with ``u = 2 (theta - lo) / (hi - lo) - 1`` running
        from -1 to 1: ``mean = (1/2) integral k du`` and ``first = (1/2) integral k u du``,
        exact for the piecewise-linear curve (every stretch between its samples, where
        it is linear, adds its exact share). A straight stretch ``k = c + d u`` gives
        ``(c, d / 3)``. A time stepper that needs the stiffness's average and trend over
        a step reads them here instead of from point values, which a kink inside the
        step would bias.

        Examples
        --------
        Over two samples of a sawtooth the mean is the average height and the first
        moment a third of the half-rise:

        >>> import numpy as np
        >>> from gearctrl.mesh import MeshStiffness
        >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
        >>> k = MeshStiffness.from_samples(a, 1e8 * (1 + np.arange(8) % 2), n_pinion=1)
        >>> mean, first = k.interval_moments([0.0], [a[1]])
        >>> round(float(mean[0]) / 1e8, 6), round(float(first[0]) / 1e8, 6)
        (1.5, 0.166667)
        >>> mean, first = k.interval_moments([0.0], [a[2]])  # up and down: a kink
        >>> round(float(mean[0]) / 1e8, 6), round(float(first[0]) / 1e8, 6)
        (1.5, 0.0)
        """
        return _moments(self, self.stiffness, lo, hi)

    def step_angles(self, *, rtol: float = 1e-4, max_change: float = 0.03) -> np.ndarray:
        """[rad] Angles a time stepper must not step across: jumps, kinks, steep ramps.

        The curve is piecewise linear between its samples, so its slope changes at every
        sample. A fourth-order step whose node values are point values loses an order
        across such a kink where it is sharp (a jump smoothed over a few samples of a
        measured curve). So a stepper cuts at the ``breakpoints`` and at every sample
        whose slope change, times the mean sample spacing, exceeds ``rtol`` times the
        mean stiffness. A stepper that takes the curve's exact mean and trend over each
        step (:meth:`interval_moments`, as :func:`gearctrl.simulate` does at constant
        speed) steps across a mild kink at full order; it cuts at the kinks as sharp as a
        ramp's ends (``rtol = max_change``), and at the others just before a sample,
        where the stiff modes follow the bend within nanoseconds and the sample sees it.
        A steep segment (a smoothed
        jump) also changes the stiffness too fast for the steps' length: it is cut into
        equal parts over which the stiffness changes by at most ``max_change`` times its
        mean, so the steps there are as short as the stiffness needs.

        Parameters
        ----------
        rtol : float, default 1e-4
            Relative size of a kink that counts (see above).
        max_change : float, default 0.03
            Largest change of the stiffness between two angles inside a segment,
            relative to the mean stiffness.

        Returns
        -------
        ndarray
            Sorted angles in [0, 2 pi), or in ``[0, period)`` for a curve spanning the
            hunting period; read-only, found once per curve and options.

        Examples
        --------
        A potential-energy curve has only its jumps; the same curve sampled coarsely,
        with no breakpoints, has kinks at both ends of every smoothed jump:

        >>> import numpy as np, gearctrl as gc
        >>> k = gc.mesh_stiffness(gc.baseline().pair)
        >>> bool(np.array_equal(k.step_angles(), k.breakpoints))
        True
        >>> a = np.linspace(0, 2 * np.pi, 256, endpoint=False)
        >>> coarse = gc.MeshStiffness.from_samples(a, k(a), n_pinion=19)
        >>> coarse.breakpoints.size, coarse.step_angles().size >= 2 * 38
        (0, True)
        """
        rtol = check_positive("rtol", rtol)
        max_change = check_positive("max_change", max_change)
        # the curve is frozen, so its cuts are too: every simulation of it (each pass of
        # the pinion-angle iteration, each case of a study) asks for them, and over a
        # hunting period they take a tenth of a second to find
        cache = self.__dict__.setdefault("_step_angles", {})
        if (rtol, max_change) not in cache:
            cache[rtol, max_change] = _readonly(self._find_step_angles(rtol, max_change))
        return cache[rtol, max_change]

    def _find_step_angles(self, rtol: float, max_change: float) -> np.ndarray:
        """:meth:`step_angles`, computed."""
        if self.angle.size < 3:
            return self.breakpoints.copy()
        kink, parts = self._bends_and_ramps(max_change)
        angle, period = self.angle, self.period
        gap = np.diff(np.append(angle, angle[0] + period))  # [rad] to the next sample
        steep = np.flatnonzero(parts > 1)
        inside = [angle[i] + gap[i] * np.arange(1, parts[i]) / parts[i] for i in steep]
        extra = np.mod(np.concatenate(inside), period) if inside else np.empty(0)
        return np.unique(np.concatenate([self.breakpoints, angle[kink > rtol], extra]))

    def _bends_and_ramps(self, max_change: float) -> tuple[np.ndarray, np.ndarray]:
        """The bend at each sample (its slope change times the mean sample spacing, over
        the mean stiffness; 0 next to a breakpoint) and the parts each segment's steep
        ramp is cut into; the bends are kept (the frozen curve's every cut asks)."""
        angle, k = self.angle, self.stiffness
        n = angle.size
        # The curve is periodic: the segment after the last sample ends at the first sample
        # one period later.
        nxt = np.roll(np.arange(n), -1)
        period = self.period  # 2 pi, or the hunting period of a gear-tooth fault
        piece = _piece_index(angle, self.breakpoints) if self.breakpoints.size else None
        mean = self.mean  # computed once: an exact integral over every piece
        kink = self.__dict__.get("_bends")
        if kink is None:
            gap = np.diff(np.append(angle, angle[0] + period))  # [rad] to the next sample
            slope = (k[nxt] - k) / gap  # [N/m/rad] of the segment after each sample
            # The jump of the slope at each sample is a kink of the piecewise-linear
            # curve; times the mean sample spacing it is the stiffness error a step
            # across it would make.
            change = np.abs(slope - np.roll(slope, 1))  # at each sample
            # a sample next to a breakpoint is no kink: the curve never interpolates
            # across the jump, it extrapolates the piece's end segment up to it
            if piece is not None:
                inner = (piece == piece[nxt]) & (piece == piece[np.roll(np.arange(n), 1)])
                change = np.where(inner, change, 0.0)
            kink = self.__dict__["_bends"] = _readonly(change * (period / n) / mean)
        # steep segments: equal parts with at most max_change of the mean between them,
        # so that an adaptive stepper never sees more than max_change of the mean
        # stiffness between two consecutive stop angles
        parts = np.ceil(np.abs(k[nxt] - k) / (max_change * mean)).astype(int)
        if piece is not None:
            parts = np.where(piece == piece[nxt], parts, 1)  # no segment across a jump
        return kink, parts

    @property
    def cracked_tooth_zone(self) -> tuple[float, float] | None:
        """[rad] (entry, exit) angles of the cracked pinion tooth, exit possibly > 2 pi;
        None if healthy, the crack is on the gear or the contact ratio is unknown.

        Examples
        --------
        >>> import gearctrl as gc
        >>> from gearctrl.mesh import Crack, mesh_stiffness
        >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
        >>> lo, hi = mesh_stiffness(pair, crack=Crack(1e-3)).cracked_tooth_zone
        >>> round((hi - lo) * 19 / (2 * 3.141592653589793), 3)  # mesh periods
        1.646
        """
        if self.crack is None or not np.isfinite(self.contact_ratio):
            return None
        if self.crack.wheel != "pinion":  # a gear crack recurs on every pinion tooth
            return None
        period = _TWO_PI / self.n_pinion
        start = self.crack.tooth * period
        return start, start + self.contact_ratio * period


# -- piecewise evaluation helpers --------------------------------------------------
def _piece_index(theta: np.ndarray, bps: np.ndarray) -> np.ndarray:
    """Index of the smooth piece holding each angle in [0, 2 pi): piece k starts at bps[k].

    Angles before the first breakpoint belong to the last piece (it wraps around).
    """
    if bps.size == 0:
        return np.zeros(theta.shape, dtype=int)
    # Angles before the first breakpoint belong to the last piece, which wraps around the
    # period: hence the modulo.
    return (np.searchsorted(bps, theta, side="right") - 1) % bps.size


def _segment_rule(
    angle: np.ndarray, bps: np.ndarray, th: np.ndarray, period: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The interpolation rule at angles ``th`` in [0, period): sample indices ``j0``,
    ``j1`` (unwrapped), the anchor of a one-sample piece, whether it is one, and the
    angles ``x0``, ``x1`` of the two samples (unwrapped)."""
    n = angle.size
    piece_s = _piece_index(angle, bps)
    piece_q = _piece_index(th, bps)
    # unwrapped sample index j has angle angle[j % n] + 2 pi (j // n); i is the last <= th
    i = np.searchsorted(angle, th, side="right") - 1

    def same(j: np.ndarray) -> np.ndarray:
        return piece_s[j % n] == piece_q

    def ang(j: np.ndarray) -> np.ndarray:
        return angle[j % n] + period * np.floor_divide(j, n)

    # Pick the interpolation segment inside the query's piece: normally the samples
    # around th; at a piece's end, the last (or first) segment of the piece, extrapolated
    # up to the breakpoint rather than interpolated across the jump.
    left_ok, right_ok = same(i), same(i + 1)
    j0 = np.where(left_ok & right_ok, i, np.where(left_ok, i - 1, i + 1))
    j1 = j0 + 1
    anchor = np.where(left_ok, i, i + 1)
    # A piece with one sample is constant (weight 0 on the anchor sample).
    single = ~(same(j0) & same(j1)) | (n < 2)
    return j0, j1, anchor, single, ang(j0), ang(j1)


def _segment_table(angle: np.ndarray, bps: np.ndarray, period: float) -> tuple:
    """The rule of :func:`_segment_rule` on every stretch between consecutive sample
    angles and breakpoints, where it is constant: the stretches' left ends, and per
    stretch the two sample indices (wrapped), the left angle, the angle step (0 for a
    one-sample piece) and whether the piece holds one sample."""
    n = angle.size
    # which sample is the last at or before an angle, and which piece holds it, change
    # only at sample angles and breakpoints: the rule is one per stretch between them
    knots = np.unique(np.concatenate([[0.0], angle, bps]))
    j0, j1, anchor, single, x0, x1 = _segment_rule(angle, bps, knots, period)
    return (knots, np.where(single, anchor, j0) % n, j1 % n, x0,
            np.where(single, 0.0, x1 - x0), single)


def _interpolation(
    segments: tuple, bps: np.ndarray, theta: np.ndarray, period: float = _TWO_PI
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sample indices and weights of :func:`_evaluate`: ``y[j0] + w (y[j1] - y[j0])``.

    They depend on the sample angles and the breakpoints only, so curves sampled alike
    (a crack sweep) share them. The rule comes tabulated per stretch between samples and
    breakpoints (``segments``, :attr:`MeshStiffness._segments`), so an angle costs one
    search.
    """
    th = np.mod(theta, period)
    th = np.where(th >= period, 0.0, th)  # mod can round up to the period
    if bps.size:
        # an angle a few rounding errors short of a breakpoint (e.g. 2 pi f t at the exact
        # time of a tooth entry) is taken as the breakpoint: right-hand limit
        # 16 ulps of the angle's magnitude: the rounding of 2 pi f t for large t grows with t,
        # so the tolerance is relative to the angle, not to the period.
        tol = 16.0 * np.spacing(np.maximum(np.abs(theta), period))
        ext = np.append(bps, bps[0] + period)
        nxt = ext[np.searchsorted(ext, th, side="left")]
        th = np.where(nxt - th <= tol, np.mod(nxt, period), th)
    knots, j0, j1, x0, dx, single = segments
    seg = np.searchsorted(knots, th, side="right") - 1
    # the same operations as the rule at th itself: (th - x0) / (x1 - x0)
    one = single[seg]
    weight = np.where(one, 0.0, (th - x0[seg]) / np.where(one, 1.0, dx[seg]))
    return j0[seg], j1[seg], weight


def _evaluate(grid: MeshStiffness, values: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Periodic piecewise-linear evaluation that never interpolates across a breakpoint.

    Between two samples of the query's piece: linear interpolation. Between a breakpoint
    and the nearest sample of the piece: linear extrapolation of the piece's two end
    samples (constant if the piece holds one sample). ``values`` sit on the samples of
    the curve ``grid`` and may carry leading axes (several curves on the same samples).
    """
    j0, j1, w = _interpolation(grid._segments, grid.breakpoints, theta, grid.period)
    # Indexing the last axis lets one call evaluate a stack of curves on a shared grid.
    y0 = values[..., j0]
    return y0 + (values[..., j1] - y0) * w


def stiffness_of_many(meshes: Sequence[MeshStiffness], angle: Any) -> np.ndarray:
    """[N/m] Stiffness of several curves at the same pinion angles [rad].

    Curves with the same sample angles and breakpoints (e.g. a crack sweep from
    :func:`~gearctrl.mesh_stiffness`) share one interpolation, which is much faster than calling
    each curve. Returns shape ``(len(meshes), *np.shape(angle))``; each row equals
    ``meshes[i](angle)``.

    Examples
    --------
    >>> import numpy as np
    >>> import gearctrl as gc
    >>> from gearctrl.mesh import Crack, mesh_stiffness, stiffness_of_many
    >>> pair = gc.GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
    >>> sweep = [mesh_stiffness(pair, crack=Crack(d) if d else None) for d in (0, 1e-3)]
    >>> theta = np.linspace(0.0, 2 * np.pi, 7)
    >>> k = stiffness_of_many(sweep, theta)
    >>> k.shape, bool(np.array_equal(k[1], sweep[1](theta)))
    ((2, 7), True)
    """
    theta = check_finite_array("angle", angle)
    flat = theta.ravel()
    out = np.empty((len(meshes), flat.size))
    # curves on the same grid and breakpoints share the interpolation indices: one
    # vectorised call per group
    for members in _same_grids(meshes):
        values = np.stack([meshes[i].stiffness for i in members])
        out[members] = _evaluate(meshes[members[0]], values, flat)
    return out.reshape(len(meshes), *theta.shape)


def _moments(grid: MeshStiffness, values: np.ndarray, lo: Any,
             hi: Any) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`MeshStiffness.interval_moments` of the curves ``values`` (..., n) on the
    samples and breakpoints of ``grid``: shapes ``values.shape[:-1] + broadcast(lo, hi)``.

    The curve is linear on every stretch between its knots (samples and breakpoints),
    so each stretch adds its exact share: with ``k = k_mid + s (theta - mid)`` on a
    stretch of length ``d`` around ``mid``, ``integral k = k_mid d`` and ``integral k
    (theta - c) = k_mid (mid - c) d + s d^3 / 12``. The stretches depend on the grid
    only: curves sampled alike share them (one pass for a batch)."""
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    shape = np.broadcast_shapes(lo.shape, hi.shape)
    a = np.broadcast_to(lo, shape).ravel()
    b = np.broadcast_to(hi, shape).ravel()
    period = grid.period
    knots, j0, j1, x0, dx, single = grid._segments  # the linear rule per stretch
    nk = knots.size
    # each interval from its start's period on: the knots of two periods hold it (a
    # third is a margin for the rounding of the shift)
    shift = np.floor(a / period) * period
    a0, b0 = a - shift, b - shift
    all_knots = np.concatenate([knots, knots + period, knots + 2.0 * period])
    first = np.searchsorted(all_knots, a0, side="right")
    count = np.maximum(np.searchsorted(all_knots, b0, side="left") - first, 0)
    # the stretches of each interval: its ends and the knots strictly inside
    parts = count + 1
    begin = np.cumsum(parts) - parts  # each interval's first stretch
    owner = np.repeat(np.arange(a.size), parts)
    pos = np.arange(owner.size) - begin[owner]
    top = all_knots.size - 1
    seg = first[owner] + pos - 1  # the knot stretch (unwrapped) each one lies in
    left = np.where(pos == 0, a0[owner], all_knots[np.minimum(seg, top)])
    right = np.where(pos == count[owner], b0[owner], all_knots[np.minimum(seg + 1, top)])
    mid, length = 0.5 * (left + right), right - left
    wrap, s = np.divmod(seg, nk)
    one = single[s]
    step = np.where(one, 1.0, dx[s])
    weight = np.where(one, 0.0, (mid - period * wrap - x0[s]) / step)
    y0 = values[..., j0[s]]
    rise = values[..., j1[s]] - y0
    k_mid = y0 + rise * weight
    slope = np.where(one, 0.0, rise / step)
    centre, width = 0.5 * (a0 + b0), b0 - a0
    mean = np.add.reduceat(k_mid * length, begin, axis=-1) / width
    first_moment = np.add.reduceat(k_mid * ((mid - centre[owner]) * length)
                                   + slope * (length**3 / 12.0), begin, axis=-1)
    first_moment /= 0.5 * width * width
    lead = values.shape[:-1]
    return mean.reshape(*lead, *shape), first_moment.reshape(*lead, *shape)


def moments_of_many(meshes: Sequence[MeshStiffness], lo: Any,
                    hi: Any) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`MeshStiffness.interval_moments` of several curves over the same angle
    intervals: shapes ``(len(meshes), *broadcast(lo, hi))``. Curves with the same samples
    and breakpoints share one pass over the stretches (as :func:`stiffness_of_many`)."""
    shape = np.broadcast_shapes(np.shape(lo), np.shape(hi))
    mean = np.empty((len(meshes), *shape))
    first = np.empty((len(meshes), *shape))
    for members in _same_grids(meshes):
        values = np.stack([meshes[i].stiffness for i in members])
        mean[members], first[members] = _moments(meshes[members[0]], values, lo, hi)
    return mean, first


def _same_grids(meshes: Sequence[MeshStiffness]) -> list[list[int]]:
    """Indices of ``meshes`` grouped by their samples, breakpoints and period."""
    groups: dict[int, list[int]] = {}
    for i, mesh in enumerate(meshes):
        if not isinstance(mesh, MeshStiffness):
            raise TypeError(f"meshes[{i}] must be a MeshStiffness, got {type(mesh).__name__}")
        key = next(
            (k for k, members in groups.items()
             if np.array_equal(meshes[members[0]].angle, mesh.angle)
             and np.array_equal(meshes[members[0]].breakpoints, mesh.breakpoints)
             and meshes[members[0]].revolutions == mesh.revolutions),
            i,
        )
        groups.setdefault(key, []).append(i)
    return list(groups.values())


def _piecewise_mean(
    angle: np.ndarray, values: np.ndarray, bps: np.ndarray, period: float = _TWO_PI
) -> float:
    """Exact mean over [0, period) of the piecewise-linear curve of :func:`_evaluate`."""
    # Without breakpoints the curve is one periodic piece: close it with the first sample
    # one period on and integrate by the trapezoidal rule, exact for a linear interpolant.
    if bps.size == 0:
        x = np.append(angle, angle[0] + period)
        y = np.append(values, values[0])
        return float(np.trapezoid(y, x) / period)
    total = 0.0
    nb = bps.size
    piece_s = _piece_index(angle, bps)
    for k in range(nb):
        lo = bps[k]
        hi = bps[k + 1] if k + 1 < nb else bps[0] + period
        sel = np.flatnonzero(piece_s == k)
        xs = angle[sel]
        # The last piece wraps: its samples before the first breakpoint lie one period on.
        xs = np.where(xs < lo, xs + period, xs)
        order = np.argsort(xs)
        xs, ys = xs[order], values[sel][order]
        # one-sided end values by the same extrapolation as _evaluate
        y_lo = _end_value(xs, ys, lo)
        y_hi = _end_value(xs, ys, hi)
        x = np.concatenate(([lo], xs, [hi]))
        y = np.concatenate(([y_lo], ys, [y_hi]))
        total += float(np.trapezoid(y, x))
    return total / period


def _end_value(xs: np.ndarray, ys: np.ndarray, x: float) -> float:
    if xs.size == 1:
        return float(ys[0])
    if x <= xs[0]:
        x0, x1, y0, y1 = xs[0], xs[1], ys[0], ys[1]
    else:
        x0, x1, y0, y1 = xs[-2], xs[-1], ys[-2], ys[-1]
    return float(y0 + (y1 - y0) / (x1 - x0) * (x - x0))


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ...)
    return list(__all__)
