"""Campbell diagram: mesh harmonics against the natural frequencies over speed.

:func:`campbell_diagram` puts the mesh harmonics ``h * n_pinion * speed`` against the
natural frequencies of :func:`gearctrl.modal_analysis` and finds where they cross
(:class:`CampbellDiagram`): the speeds where :func:`gearctrl.stability.speed_sweep`
should show resonances. See ``docs/stability.md``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._validate import check_choice, check_finite_array, check_integer
from ..gearbox import MAX_INPUT_SPEED, Gearbox
from ..modal import modal_analysis

__all__ = ["CampbellDiagram", "campbell_diagram"]

_FREQUENCIES = ("pole", "undamped")


# =====================================================================================
# Campbell diagram
# =====================================================================================
@dataclass(frozen=True)
class CampbellDiagram:
    """Mesh harmonics against natural frequencies over speed, and their crossings.

    The natural frequencies of the gearbox do not depend on speed (no gyroscopic
    terms), so they are horizontal lines; mesh harmonic ``h`` is the line
    ``h * n_pinion * speed``. They cross at ``speed = f_n / (h n_pinion)``, where the
    steady-state response resonates.

    Attributes
    ----------
    speeds_hz : ndarray, shape (2,)
        [Hz] Lowest and highest speed of the diagram.
    harmonics : tuple of int
        Mesh harmonics drawn.
    n_pinion : int
        Pinion tooth count.
    natural_frequencies_hz : ndarray, shape (m,)
        [Hz] Frequencies of the modes drawn, ascending.
    modes : ndarray, shape (m,), int
        Their indices in :func:`gearctrl.modal_analysis` order (1 = first elastic).
    frequencies : str
        ``"pole"``: ``|s| / 2 pi`` of the damped eigenvalues of the oscillatory modes
        (:attr:`ModalResult.pole_frequencies_hz` where
        :attr:`ModalResult.oscillatory`), what the response resonates with under heavy
        damping; ``"undamped"``: the undamped natural frequencies of all elastic modes.
    k_mesh : float
        [N/m] Mesh stiffness of the modal analysis.
    crossing_speeds_hz : ndarray, shape (c,)
        [Hz] Speeds of the crossings within the diagram, ascending.
    crossing_harmonics, crossing_modes : ndarray, shape (c,), int
        The mesh harmonic and the mode of each crossing.
    crossing_frequencies_hz : ndarray, shape (c,)
        [Hz] The natural frequency at each crossing.

    Examples
    --------
    >>> import gearctrl as gc
    >>> from gearctrl.stability import campbell_diagram
    >>> cd = campbell_diagram(gc.baseline(), [20.0, 130.0])
    >>> cd.natural_frequencies_hz.round(0)  # the one oscillatory mode [Hz]
    array([2263.])
    >>> cd.crossing_speeds_hz.round(1), cd.crossing_harmonics.tolist()
    (array([ 39.7,  59.6, 119.1]), [3, 2, 1])
    >>> cd
    CampbellDiagram(20 to 130 Hz, harmonics=(1, 2, 3), 1 mode (pole), 3 crossings)
    """

    speeds_hz: np.ndarray
    harmonics: tuple[int, ...]
    n_pinion: int
    natural_frequencies_hz: np.ndarray
    modes: np.ndarray
    frequencies: str
    k_mesh: float
    crossing_speeds_hz: np.ndarray
    crossing_harmonics: np.ndarray
    crossing_modes: np.ndarray
    crossing_frequencies_hz: np.ndarray

    def __repr__(self) -> str:
        lo, hi = self.speeds_hz
        n, c = self.natural_frequencies_hz.size, self.crossing_speeds_hz.size
        return (
            f"CampbellDiagram({lo:g} to {hi:g} Hz, harmonics={self.harmonics}, "
            f"{n} mode{'s' * (n != 1)} ({self.frequencies}), "
            f"{c} crossing{'s' * (c != 1)})"
        )

    def harmonic_frequencies_hz(self, speeds: object) -> np.ndarray:
        """[Hz] Mesh harmonic frequencies (len(speeds), n_harmonics) at speeds [Hz].

        Examples
        --------
        >>> import gearctrl as gc
        >>> from gearctrl.stability import campbell_diagram
        >>> cd = campbell_diagram(gc.baseline(), [20.0, 130.0], harmonics=(1, 2))
        >>> cd.harmonic_frequencies_hz([30.0])
        array([[ 570., 1140.]])
        """
        sp = check_finite_array("speeds", speeds).reshape(-1)
        # Harmonic h of the mesh frequency, h n_pinion f_shaft, one column per harmonic.
        return sp[:, None] * self.n_pinion * np.asarray(self.harmonics, float)[None, :]


_MAX_HARMONICS = 10_000
"""Harmonics :func:`campbell_diagram` takes whatever the speed range (more are refused
unless the range needs them): beyond, the per-element check alone takes seconds."""


def campbell_diagram(
    gearbox: Gearbox,
    speeds: Sequence[float],
    *,
    harmonics: Sequence[int] = (1, 2, 3),
    frequencies: str = "pole",
    k_mesh: float | None = None,
) -> CampbellDiagram:
    """Where the mesh harmonics cross the natural frequencies over a speed range.

    Parameters
    ----------
    gearbox : Gearbox
    speeds : sequence of float
        [Hz] The speed range (its smallest and largest value are used).
    harmonics : sequence of int, default (1, 2, 3)
        Mesh harmonics ``h >= 1``.
    frequencies : {"pole", "undamped"}, default "pole"
        Which natural frequencies: ``"pole"`` the oscillatory damped modes (under the
        printed damping only one mode oscillates, at 2.26 kHz), ``"undamped"`` the five
        undamped elastic modes (right for lightly damped gearboxes, where both agree).
    k_mesh : float, optional
        [N/m] Mesh stiffness of the modal analysis; default the mean healthy stiffness.

    Returns
    -------
    CampbellDiagram

    Raises
    ------
    ValueError
        If the speeds are not positive and finite, a harmonic is < 1, or
        ``frequencies`` is unknown.

    See Also
    --------
    gearctrl.plot.campbell_plot : the figure.
    speed_sweep : the response, whose peaks sit near the crossings.

    Examples
    --------
    All five elastic modes of the baseline, first mesh harmonic, 10-100 Hz:

    >>> import gearctrl as gc
    >>> from gearctrl.stability import campbell_diagram
    >>> cd = campbell_diagram(gc.baseline(), [10.0, 100.0], harmonics=[1],
    ...                       frequencies="undamped")
    >>> cd.modes.tolist(), cd.crossing_speeds_hz.round(1)
    ([1, 2, 3, 4, 5], array([18.2, 33.5, 50.7, 81. ]))
    """
    if not isinstance(gearbox, Gearbox):
        raise TypeError(f"gearbox must be a Gearbox, got {type(gearbox).__name__}")
    sp = check_finite_array("speeds", speeds).reshape(-1)
    if sp.size == 0 or np.any(sp <= 0.0):
        raise ValueError(f"speeds must hold positive speeds [Hz], got {speeds!r}")
    if sp.max() > MAX_INPUT_SPEED:
        raise ValueError(
            f"speeds must be pinion speeds in Hz, at most {MAX_INPUT_SPEED:g}; got "
            f"{sp.max():g} (rpm / 60 or rad/s / (2 pi) give Hz)"
        )
    if sp.min() == sp.max():
        raise ValueError(f"speeds must span a range (its smallest and largest value), got "
                         f"the one speed {sp.min():g} Hz")
    check_choice("frequencies", frequencies, _FREQUENCIES)
    modal = modal_analysis(gearbox, k_mesh)
    # Only harmonics up to f_max / (n1 lo) can reach a natural frequency in the range:
    # a list far longer than that (range(1, 10**8)) is refused before it is checked
    # element by element, with the harmonics that matter
    f_top = float(np.nanmax(np.r_[modal.natural_frequencies_hz, modal.pole_frequencies_hz]))
    useful = int(f_top / (gearbox.pair.n_pinion * sp.min()))
    count = len(harmonics) if hasattr(harmonics, "__len__") else None
    if count is not None and count > max(_MAX_HARMONICS, useful):
        raise ValueError(
            f"harmonics holds {count} values; above h = {useful} no mesh harmonic reaches "
            f"a natural frequency (at most {f_top:.0f} Hz) "
            f"from {sp.min():g} Hz up: pass harmonics=range(1, {useful + 1})")
    harm = tuple(check_integer("harmonics", h, minimum=1) for h in np.atleast_1d(harmonics))
    if not harm:
        raise ValueError("harmonics must hold at least one mesh harmonic")
    # Damped pole frequencies sqrt(s1 s2) of the oscillatory modes only: an overdamped
    # mode cannot be resonated. "undamped" takes every elastic mode (the rigid mode 0 is
    # skipped).
    if frequencies == "pole":
        modes = np.flatnonzero(modal.oscillatory)
        freqs = modal.pole_frequencies_hz[modes]
    else:
        modes = np.arange(1, modal.natural_frequencies_hz.size)
        freqs = modal.natural_frequencies_hz[modes]
    order = np.argsort(freqs)
    modes, freqs = modes[order], freqs[order]
    lo, hi = float(sp.min()), float(sp.max())
    n1 = gearbox.pair.n_pinion
    c_speed, c_harm, c_mode, c_freq = [], [], [], []
    for h in harm:
        for mode, f in zip(modes, freqs, strict=True):
            # Crossing: h n1 s = f, i.e. the shaft speed at which harmonic h of the mesh
            # frequency equals the natural frequency (the primary resonances; the parametric
            # ones of a time-varying stiffness sit near 2 f / (h n1) and are left to Floquet).
            s = f / (h * n1)
            if lo <= s <= hi:
                c_speed.append(s)
                c_harm.append(h)
                c_mode.append(int(mode))
                c_freq.append(f)
    # A stable sort keeps equal speeds in harmonic-then-mode order.
    idx = np.argsort(c_speed, kind="stable")
    arrays = dict(
        speeds_hz=np.array([lo, hi]),
        natural_frequencies_hz=np.asarray(freqs, float),
        modes=np.asarray(modes, int),
        crossing_speeds_hz=np.asarray(c_speed, float)[idx],
        crossing_harmonics=np.asarray(c_harm, int)[idx],
        crossing_modes=np.asarray(c_mode, int)[idx],
        crossing_frequencies_hz=np.asarray(c_freq, float)[idx],
    )
    for arr in arrays.values():
        arr.setflags(write=False)
    return CampbellDiagram(
        harmonics=harm, n_pinion=n1, frequencies=frequencies, k_mesh=modal.k_mesh, **arrays
    )


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ct, Callable...)
    return list(__all__)
