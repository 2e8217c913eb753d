"""The compliance a root crack adds to its tooth, from fracture mechanics (``"fracture"``).

A crack of length ``a`` releases the energy ``G = (K_I^2 + K_II^2) / E`` per unit area
as it grows (plane stress), so a tooth loaded by a unit force at the contact gains the
compliance

    dc = (2 L / E) * integral from 0 to q of (K_I(a)^2 + K_II(a)^2) da

(``L`` the face width, ``q`` the crack depth, ``K`` per unit force). The stress-intensity
factors come from the stresses the *uncracked* tooth carries on the crack's line
(superposition: the crack opens when its faces are freed of them), through the weight
function of an edge crack (Glinka & Shen 1991), times Tada's finite-width factor of an
edge crack in a strip as wide as the tooth section at the crack's mouth, with the
crack's depth across that section (Tada, Paris & Irwin 2000).

The uncracked stresses are those of the tooth on its body, idealised once: the tooth
is a beam down to its critical section (ISO 6336-3: through the points where the
fillet's tangent makes 30 deg with the centre line,
:func:`~.geometry.critical_section`), each section carrying the tractions of its own
resultants, a normal traction linear across it and a uniform shear; below that section
the body is an elastic half-plane loaded by the section's tractions, whose stresses are
Flamant's line-load fields summed over the section (Johnson 1985). A crack that starts
below the critical section (35 teeth and more at 20 deg, whose crack starts near or on
the root circle) lies wholly in the body, whose surface is then the section through the
crack's mouth; one that starts above it (the 19- and 20-tooth pinions, about 1.5 mm
above it) first crosses the neck between the two sections, where the stresses are the
beam's. The stresses are linear in the three resultants of the contact force at the
section through the mouth, the moment ``M`` about its centre, the force along the
centre line ``N`` and across it ``V`` (a section ``d`` lower carries the moment
``M - d V``), so ``dc = g^T Q g`` with ``g = (M, N, V)`` per unit force and a 3 x 3
matrix ``Q`` of the crack alone, computed once per crack (a few milliseconds); the curve
then costs a few operations per contact position. Nothing is fitted: the finite-element
reference (:func:`gearctrl.validation.fe_mesh_stiffness`) checks the result
(``docs/mesh_stiffness.md``, where the model falls short of it is stated there).

References
----------
.. [1] G. Glinka, G. Shen, "Universal features of weight functions for cracks in mode I",
   Eng. Fract. Mech. 40 (1991) 1135-1146.
.. [2] K. L. Johnson, Contact Mechanics, Cambridge University Press, 1985 (Flamant's
   solution, sections 2.2-2.6).
.. [3] H. Tada, P. C. Paris, G. R. Irwin, The Stress Analysis of Cracks Handbook, 3rd ed.,
   ASME, 2000 (the single edge-notched strip in tension).
.. [4] ISO 6336-3:2006, Calculation of load capacity of spur and helical gears, Part 3:
   calculation of tooth bending strength (the critical section at the 30-degree
   tangents).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from .geometry import (
    base_half_angle,
    crack_start,
    critical_section,
    involute_half_thickness,
    involute_height,
    neck_profile,
)

if TYPE_CHECKING:  # pragma: no cover
    from ..gear import GearPair
    from .crack import Crack

__all__ = ["CrackCompliance", "strip_width_factor"]

# Glinka & Shen's weight function of an edge crack in a half-plane
_M1, _M2, _M3 = 0.0719768, 0.246984, 0.514465
# Gauss points over the crack depth (the energy integral), along the crack for each stress
# intensity, over the section (the half-plane's loads): within 0.5 % of 80 / 64 / 400
_N_DEPTH = 24
_N_ALONG = 24
_N_CHORD = 96
_MAX_RELATIVE_DEPTH = 0.95
"""Cap of the crack's depth across the section in the finite-width factor (it diverges at
1: a crack through the section)."""


@lru_cache(maxsize=8)
def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    x, w = 0.5 * (x + 1.0), 0.5 * w  # on [0, 1]
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def strip_width_factor(relative_depth: np.ndarray) -> np.ndarray:
    """Tada's finite-width factor of an edge crack in a strip in tension, over its
    half-plane value 1.1215.

    ``F(s) = sqrt(tan(x) / x) (0.752 + 2.02 s + 0.37 (1 - sin x)^3) / cos(x)``,
    ``x = pi s / 2``, ``s`` the crack's depth over the strip's width (Tada, Paris & Irwin
    2000, within 0.5 % for any ``s``).

    Examples
    --------
    >>> import numpy as np
    >>> from gearctrl.mesh.crack_compliance import strip_width_factor
    >>> strip_width_factor(np.array([0.0, 0.25, 0.5])).round(3).tolist()
    [1.0, 1.332, 2.52]
    """
    s = np.asarray(relative_depth, dtype=float)
    x = 0.5 * np.pi * s
    ratio = np.where(s > 0.0, np.tan(x) / np.where(s > 0.0, x, 1.0), 1.0)
    return np.sqrt(ratio) * (0.752 + 2.02 * s + 0.37 * (1.0 - np.sin(x)) ** 3) / (
        np.cos(x) * 1.1215)


class CrackCompliance:
    """The compliance [m/N] a root crack adds to its tooth at contact roll angles ``phi``.

    Parameters
    ----------
    pair : GearPair
    crack : Crack
        The crack (its wheel, depth and angle; a part-width crack is sliced by the
        caller, this is the through crack's compliance).

    Examples
    --------
    >>> import numpy as np
    >>> import gearctrl as gc
    >>> from gearctrl.mesh.crack_compliance import CrackCompliance
    >>> pair = gc.baseline().pair
    >>> dc = CrackCompliance(pair, gc.Crack.from_fraction(pair, 0.5))
    >>> phi = np.array([pair.contact_start, pair.contact_end]) / pair.base_radius_pinion
    >>> c = dc(phi)  # [m/N] at the first and the last contact of the cracked tooth
    >>> bool(np.all(c > 0)), bool(c[1] > c[0])  # a longer lever at the tip
    (True, True)
    """

    def __init__(self, pair: GearPair, crack: Crack) -> None:
        wheel = crack.wheel
        n = pair.n_pinion if wheel == "pinion" else pair.n_gear
        self.base_radius = getattr(pair, f"base_radius_{wheel}")
        self.alpha2 = base_half_angle(n, pair.pressure_angle_rad)
        self.face_width = pair.face_width
        self.youngs_modulus = pair.youngs_modulus
        start = crack_start(pair, wheel)
        # the resultants are taken about the section through the crack's mouth
        self.half_width, self.section_height = start.half_thickness, start.height
        self.mouth = np.array([start.half_thickness, start.height])
        heights, half_thicknesses = neck_profile(pair, wheel)
        self.neck: tuple[np.ndarray, np.ndarray] | None = None
        if heights.size:
            # the crack starts above the critical section (small wheels: high on the
            # fillet): the neck between them is part of the beam, the body begins at
            # the critical section
            root = critical_section(pair, wheel)
            self.body_height, self.body_half_width = root.height, root.half_thickness
            self.neck = (heights, half_thicknesses)
        else:
            self.body_height, self.body_half_width = start.height, start.half_thickness
        nu = crack.angle_rad
        self.direction = np.array([-math.sin(nu), -math.cos(nu)])
        self.normal = np.array([math.cos(nu), -math.sin(nu)])
        self.q = self._flexibility(crack.depth)

    def _half_plane(self, x: np.ndarray, z: np.ndarray, b: float) -> np.ndarray:
        """(sxx, syy, sxy) per unit (M, N, V) of a section of half-width ``b`` at (x,
        depth z below it) of the half-plane it loads: the Flamant fields of the
        section's tractions, shape (3 loads, 3, n)."""
        width = self.face_width
        t, w = _gauss(_N_CHORD)
        xi, w = b * (2.0 * t - 1.0), 2.0 * b * w
        dx = x[:, None] - xi[None, :]
        zz = np.broadcast_to(z[:, None], dx.shape)
        r4 = (dx * dx + zz * zz) ** 2
        c = 2.0 / math.pi
        # Johnson (1985) eqs. 2.15-2.16: a compressive normal line load P and a
        # tangential one Q (tension positive, z into the body)
        k_p = (-c * dx * dx * zz / r4, -c * zz**3 / r4, -c * dx * zz * zz / r4)
        k_q = (-c * dx**3 / r4, -c * dx * zz * zz / r4, -c * dx * dx * zz / r4)
        # the beam's section tractions per unit resultant: sigma = N / A + M x / I; the
        # tooth pulls the body's surface where it is in tension, a negative pressure
        p_m = -1.5 * xi / (width * b**3)
        p_n = -np.full_like(xi, 0.5 / (b * width))
        q_v = np.full_like(xi, 0.5 / (b * width))
        out = np.zeros((3, 3, x.size))
        for k, (kern, load) in enumerate(((k_p, p_m), (k_p, p_n), (k_q, q_v))):
            sxx, szz, txz = ((kk * load) @ w for kk in kern)
            # z points down (-y): the shear changes sign
            out[k, 0], out[k, 1], out[k, 2] = sxx, szz, -txz
        return out

    def _stresses(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(sxx, syy, sxy) per unit (M, N, V) at the mouth's section, at points (x, y)
        of the tooth (y along the centre line), shape (3 loads, 3, n).

        In the neck each section carries the beam's tractions of its own resultants
        (the moment grows by ``V`` times the distance below the mouth); below it the
        body is loaded by those of the section where it begins."""
        out = np.zeros((3, 3, x.size))
        arm = self.section_height - self.body_height
        body = y <= self.body_height
        if body.any():
            s = self._half_plane(x[body], self.body_height - y[body], self.body_half_width)
            out[:, :, body] = s
            out[2][:, body] -= arm * s[0]  # the body's moment: M - arm V
        if self.neck is not None and not body.all():
            up = ~body
            b = np.interp(y[up], *self.neck)
            width = self.face_width
            bending = 1.5 * x[up] / (width * b**3)  # sigma per unit moment: x / I
            out[0, 1, up] = bending
            out[1, 1, up] = 0.5 / (b * width)
            out[2, 1, up] = -(self.section_height - y[up]) * bending
            # a uniform shear, as the body's section tractions take it: the beam's
            # parabolic one, zero at the free surface, has no share of the fillet's
            # stress concentration and left the pinions' shallow cracks at a fraction
            # of FE's drop (docs: numerical notes, the neck)
            out[2, 2, up] = 0.5 / (b * width)
        return out

    def _flexibility(self, depth: float) -> np.ndarray:
        """The 3 x 3 matrix Q [m/N per unit resultant^2]."""
        e, nv = self.direction, self.normal
        ta, wa = _gauss(_N_DEPTH)
        a_s, wa = depth * ta, depth * wa
        tt, wt = _gauss(_N_ALONG)
        # all crack lengths at once: xi = a (1 - t^2) takes the weight function's
        # 1 / sqrt(a - xi) at the tip
        xi = a_s[:, None] * (1.0 - tt[None, :] ** 2)  # (lengths, points)
        pts = self.mouth[None, :] + xi.reshape(-1, 1) * e[None, :]
        s = self._stresses(pts[:, 0], pts[:, 1]).reshape(3, 3, *xi.shape)
        s_nn = s[:, 0] * nv[0] ** 2 + s[:, 1] * nv[1] ** 2 + 2.0 * s[:, 2] * nv[0] * nv[1]
        s_nt = (s[:, 0] * e[0] * nv[0] + s[:, 1] * e[1] * nv[1]
                + s[:, 2] * (e[0] * nv[1] + e[1] * nv[0]))
        # m(xi, a) d xi = 2 / sqrt(2 pi a) (1 + M1 t + M2 t^2 + M3 t^3) 2 a dt
        weight = (4.0 / math.sqrt(2.0 * math.pi) * np.sqrt(a_s)[:, None]
                  * (1.0 + _M1 * tt + _M2 * tt * tt + _M3 * tt**3)[None, :] * wt[None, :])
        # the section is finite: the crack's depth across it, over its width
        across = np.minimum(a_s * abs(e[0]) / (2.0 * self.half_width), _MAX_RELATIVE_DEPTH)
        gain = strip_width_factor(across)
        k = np.stack([np.einsum("ian,an->ia", s_nn, weight),
                      np.einsum("ian,an->ia", s_nt, weight)]) * gain  # (modes, 3, lengths)
        return 2.0 * self.face_width / self.youngs_modulus * np.einsum(
            "mia,mja,a->ij", k, k, wa)

    def resultants(self, phi: np.ndarray) -> np.ndarray:
        """(M, N, V) per unit contact force at roll angles ``phi`` [rad]: shape (3, n)."""
        a1 = np.asarray(phi, dtype=float) - self.alpha2
        px = involute_half_thickness(self.base_radius, self.alpha2, a1)
        py = involute_height(self.base_radius, self.alpha2, a1)
        dx, dy = -np.cos(a1), -np.sin(a1)  # the force along the line of action
        moment = px * dy - (py - self.section_height) * dx  # about the section's centre
        return np.stack([moment, dy, dx])

    def __call__(self, phi: np.ndarray) -> np.ndarray:
        g = self.resultants(phi)
        return np.einsum("in,ij,jn->n", g, self.q, g)


def __dir__() -> list[str]:
    # tab completion offers the public names only, not the imports (np, ...)
    return list(__all__)
