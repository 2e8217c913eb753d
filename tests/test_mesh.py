"""Tests of gearctrl.mesh: potential-energy mesh stiffness, healthy and cracked."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearctrl.gear import GearPair
from gearctrl.mesh import Crack, MeshStiffness, mesh_stiffness
from gearctrl.mesh.energy import _build_model as build_model
from gearctrl.mesh.energy import _pair_compliance as pair_compliance
from gearctrl.mesh.energy import _pair_compliance_quad as pair_compliance_quad

TWO_PI = 2.0 * math.pi


@pytest.fixture(scope="module")
def pair() -> GearPair:
    return GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)


@pytest.fixture(scope="module")
def healthy(pair):
    # the independent reference values are for the paper's model (base-circle cantilever)
    return mesh_stiffness(pair, model="tian", foundation=False)


def n_engaged(k: MeshStiffness) -> np.ndarray:
    return np.count_nonzero(k.pair_stiffness > 0.0, axis=0)


# -- fast quadrature against adaptive quad -------------------------------------------
@pytest.mark.parametrize("tooth_model", ["tian", "improved"])
@pytest.mark.parametrize("foundation", [False, True])
@pytest.mark.parametrize("fraction", [None, 0.4, 1.0, 1.25, 1.38])
def test_fixed_quadrature_matches_adaptive_quad(pair, foundation, fraction, tooth_model):
    crack = None if fraction is None else Crack.from_fraction(pair, fraction)
    model = build_model(pair, crack, foundation, tooth_model)
    if fraction == 0.4:  # the kink h_x = h_q lies inside the loaded part of the tooth
        a_top = model.pinion.load_angle(pair.contact_end / pair.base_radius_pinion)
        assert model.a_kink is not None and model.a_kink < a_top
    s = np.linspace(pair.contact_start, pair.contact_end, 5)
    fast = pair_compliance(model, s, cracked=crack is not None)
    ref = np.array([pair_compliance_quad(model, si, cracked=crack is not None) for si in s])
    np.testing.assert_allclose(fast, ref, rtol=1e-6, atol=0.0)


# -- healthy baseline ------------------------------------------------------------------
def test_baseline_without_foundation_matches_independent_values(healthy):
    n = n_engaged(healthy)
    assert set(np.unique(n)) == {1, 2}
    single, double = healthy.stiffness[n == 1], healthy.stiffness[n == 2]
    assert single.min() == pytest.approx(5.8e8, rel=0.01)
    assert double.max() == pytest.approx(1.06e9, rel=0.01)
    assert healthy.mean == pytest.approx(8.9e8, rel=0.01)


@pytest.mark.parametrize(
    ("model", "foundation", "values"),
    [
        ("tian", True, (2.43e8, 2.59e8, 4.17e8, 4.52e8, 3.75e8)),
        ("improved", False, (4.90e8, 5.05e8, 7.65e8, 8.16e8, 6.95e8)),
        ("improved", True, (2.26e8, 2.31e8, 3.82e8, 4.02e8, 3.37e8)),
    ],
)
def test_baseline_values_in_docs(pair, model, foundation, values):
    k = mesh_stiffness(pair, model=model, foundation=foundation)
    n = n_engaged(k)
    single, double = k.stiffness[n == 1], k.stiffness[n == 2]
    # values quoted in mesh_stiffness' docstring and docs/mesh_stiffness.md
    got = (single.min(), single.max(), double.min(), double.max(), k.mean)
    np.testing.assert_allclose(got, values, rtol=0.005)


def test_curve_structure(pair, healthy):
    k = healthy
    assert k.angle.shape == k.stiffness.shape == (4096,)
    assert k.pair_stiffness.shape == (19, 4096)
    np.testing.assert_allclose(k.angle, TWO_PI * np.arange(4096) / 4096, rtol=0, atol=0)
    np.testing.assert_allclose(k.pair_stiffness.sum(axis=0), k.stiffness, rtol=1e-15)
    assert k.n_pinion == 19 and k.contact_ratio == pair.contact_ratio and k.crack is None
    # tooth 0 enters at theta = 0 and stays for contact_ratio mesh periods
    period = TWO_PI / 19
    engaged0 = k.pair_stiffness[0] > 0
    local = np.mod(k.angle, TWO_PI)
    np.testing.assert_array_equal(engaged0, local < pair.contact_ratio * period)
    # every healthy tooth has the same curve, shifted by one mesh period
    j = 7
    shifted = np.mod(k.angle - j * period, TWO_PI)
    inside = shifted < pair.contact_ratio * period
    np.testing.assert_array_equal(k.pair_stiffness[j] > 0, inside)
    # breakpoints: all entries and exits, sorted, within one revolution
    entries = period * np.arange(19)
    exits = np.mod(entries + pair.contact_ratio * period, TWO_PI)
    np.testing.assert_allclose(k.breakpoints, np.sort(np.concatenate([entries, exits])))
    assert np.all(np.diff(k.breakpoints) > 0) and k.breakpoints[-1] < TWO_PI
    for arr in (k.angle, k.stiffness, k.pair_stiffness, k.breakpoints):
        assert not arr.flags.writeable


# -- cracked tooth -----------------------------------------------------------------
def test_centre_line_depth_of_baseline(pair):
    assert Crack.centre_line_depth(pair) == pytest.approx(3.905e-3, abs=0.5e-6)
    assert Crack.from_fraction(pair, 1.0).depth == pytest.approx(Crack.centre_line_depth(pair))


@pytest.mark.parametrize("foundation", [False, True])
def test_zero_depth_is_exactly_healthy(pair, foundation):
    base = mesh_stiffness(pair, foundation=foundation)
    zero = mesh_stiffness(pair, foundation=foundation, crack=Crack(0.0, tooth=3))
    np.testing.assert_array_equal(zero.stiffness, base.stiffness)
    np.testing.assert_array_equal(zero.pair_stiffness, base.pair_stiffness)
    assert zero.crack == Crack(0.0, tooth=3)


@pytest.mark.parametrize("foundation", [False, True])
def test_stiffness_never_rises_with_depth(pair, foundation):
    fractions = [0.0, 0.01, 0.05, 0.2, 0.4, 0.6, 0.8, 0.95, 1.0, 1.05, 1.2, 1.3, 1.38]
    curves = np.array(
        [
            mesh_stiffness(
                pair, foundation=foundation, crack=Crack.from_fraction(pair, f)
            ).stiffness
            for f in fractions
        ]
    )
    assert np.all(np.diff(curves, axis=0) <= 0.0)
    # and it does fall where the cracked tooth is in contact
    assert curves[-1].min() < 0.75 * curves[0].min()


@pytest.mark.parametrize("tooth", [0, 5, 18])
def test_reduction_confined_to_cracked_tooth_contact(pair, healthy, tooth):
    crack = Crack.from_fraction(pair, 0.8, tooth=tooth)
    k = mesh_stiffness(pair, model="tian", foundation=False, crack=crack)
    engaged = k.pair_stiffness[tooth] > 0
    np.testing.assert_array_equal(k.stiffness[~engaged], healthy.stiffness[~engaged])
    assert np.all(k.stiffness[engaged] < healthy.stiffness[engaged])
    # other teeth untouched
    others = np.arange(19) != tooth
    np.testing.assert_array_equal(k.pair_stiffness[others], healthy.pair_stiffness[others])
    # about 1.65 mesh periods of the revolution, starting where the tooth enters
    periods = np.count_nonzero(k.stiffness < healthy.stiffness) / k.angle.size * 19
    assert periods == pytest.approx(pair.contact_ratio, abs=19 / 4096)
    assert pair.contact_ratio == pytest.approx(1.646, abs=1e-3)
    lo, hi = k.cracked_tooth_zone
    assert lo == pytest.approx(TWO_PI * tooth / 19)
    assert (hi - lo) * 19 / TWO_PI == pytest.approx(pair.contact_ratio)


@pytest.mark.parametrize("foundation", [False, True])
def test_no_jump_at_stage_change(pair, foundation):
    q1 = Crack.centre_line_depth(pair)

    def k(q):
        return mesh_stiffness(pair, foundation=foundation, crack=Crack(q)).stiffness

    d = 1e-4 * q1
    below, at, above = k(q1 - d), k(q1), k(q1 + d)
    left = (at - below) / d  # one-sided difference quotients [N/m per m]
    right = (above - at) / d
    scale = np.abs(left).max()
    assert scale > 0
    # continuous: the change over d is O(d), and both sides agree on the slope
    assert np.abs(above - below).max() < 1e-3 * at.max()
    np.testing.assert_allclose(right, left, rtol=0, atol=0.05 * scale)


@pytest.mark.parametrize(
    ("n_pinion", "n_gear", "contact_ratio"), [(20, 30, 1.605), (30, 45, 1.695), (40, 60, 1.749)]
)
def test_scaled_pairs_give_sensible_curves(n_pinion, n_gear, contact_ratio):
    p = GearPair(n_pinion, n_gear, module=0.0254 / 8, face_width=0.016)
    assert p.contact_ratio == pytest.approx(contact_ratio, abs=1e-3)
    for foundation, (lo, hi) in ((False, (5e8, 1.3e9)), (True, (2.5e8, 4e8))):
        k = mesh_stiffness(p, foundation=foundation)
        n = n_engaged(k)
        assert set(np.unique(n)) == {1, 2}
        # double-contact share of a mesh period = contact ratio - 1
        assert np.mean(n == 2) == pytest.approx(contact_ratio - 1.0, abs=2 * n_pinion / 4096)
        single, double = k.stiffness[n == 1], k.stiffness[n == 2]
        assert single.max() < double.min()
        assert 1.5 < double.mean() / single.mean() < 1.9
        assert single.max() < k.mean < double.min()
        assert lo < k.mean < hi
        cracked = mesh_stiffness(
            p, foundation=foundation, crack=Crack.from_fraction(p, 1.0, tooth=n_pinion - 1)
        )
        assert np.all(cracked.stiffness <= k.stiffness) and cracked.mean < k.mean


# -- evaluation --------------------------------------------------------------------
def test_call_interpolates_within_pieces_and_takes_right_limits(pair, healthy):
    k = healthy
    np.testing.assert_array_equal(k(k.angle), k.stiffness)
    # periodic, any real angle
    np.testing.assert_allclose(k(k.angle[:50] + 3 * TWO_PI), k.stiffness[:50], rtol=1e-12)
    np.testing.assert_allclose(k(k.angle[:50] - TWO_PI), k.stiffness[:50], rtol=1e-12)
    # against the exact model on another grid (including points right next to jumps)
    fine = mesh_stiffness(pair, model="tian", foundation=False, n_points=4999)
    np.testing.assert_allclose(k(fine.angle), fine.stiffness, rtol=5e-5)
    # right-hand limit at a breakpoint, left-hand limit just before it
    b = k.breakpoints
    k_right, k_left = k(b), k(b - 1e-10)
    # rounding noise below a breakpoint still gives the right-hand limit
    np.testing.assert_array_equal(k(b - 4 * np.spacing(TWO_PI)), k_right)
    assert k(TWO_PI * (1 - 1e-16)) == k(0.0) == k(TWO_PI) == k(-TWO_PI)
    t_entry = 5 / 19 / 30.0  # tooth 5 enters at 30 Hz
    assert k.at_time(t_entry, 30.0) == k(TWO_PI * 5 / 19)
    jumps = np.abs(k_right - k_left)
    assert np.all(jumps > 0.2 * k.mean)
    entry = np.isclose(np.mod(b * 19 / TWO_PI, 1.0), 0.0, atol=1e-9) | np.isclose(
        np.mod(b * 19 / TWO_PI, 1.0), 1.0, atol=1e-9
    )
    assert np.all(k_right[entry] > k_left[entry])  # a tooth enters: stiffer after
    assert np.all(k_right[~entry] < k_left[~entry])  # a tooth leaves: softer after
    assert k(0.0) == k.stiffness[0]  # tooth 0 enters at 0: right-hand limit
    # scalar in, scalar out; shape preserved
    assert np.ndim(k(1.0)) == 0 and k(np.zeros((2, 3))).shape == (2, 3)


def test_at_time(healthy):
    t = np.linspace(0.0, 0.1, 7)
    np.testing.assert_array_equal(healthy.at_time(t, 30.0), healthy(TWO_PI * 30.0 * t))
    with pytest.raises(ValueError, match="input_speed"):
        healthy.at_time(t, 0.0)


def test_mean_is_the_average_of_the_curve(healthy):
    dense = np.linspace(0.0, TWO_PI, 400_000, endpoint=False)
    assert healthy.mean == pytest.approx(healthy(dense).mean(), rel=1e-5)


def test_interval_moments_match_adaptive_quadrature(healthy):
    """The mean and first Legendre moment over intervals that hold kinks, breakpoints
    at their ends, a wrap of the period, and several revolutions, against
    scipy.integrate.quad told where the kinks are."""
    from scipy.integrate import quad

    a = np.linspace(0.0, 2 * np.pi, 97, endpoint=False)
    curve = MeshStiffness.from_samples(a, healthy(a) * (1 + 0.1 * np.sin(5 * a)),
                                       n_pinion=19, breakpoints=healthy.breakpoints)
    rng = np.random.default_rng(2)
    lo = np.concatenate([rng.uniform(0, 4 * np.pi, 40), [2 * np.pi - 0.05],
                         healthy.breakpoints[:2]])
    # no breakpoint strictly inside an interval (the steppers cut there)
    nxt = np.array([curve.breakpoints[curve.breakpoints > np.mod(x, 2 * np.pi) + 1e-12].min(
        initial=2 * np.pi + curve.breakpoints[0]) - np.mod(x, 2 * np.pi) for x in lo])
    hi = lo + np.minimum(rng.uniform(0.01, 0.2, lo.size), nxt)
    mean, first = curve.interval_moments(lo, hi)
    for x0, x1, m0, m1 in zip(lo, hi, mean, first, strict=True):
        inside = [p + 2 * np.pi * r for r in range(3) for p in a if x0 < p + 2 * np.pi * r < x1]

        def u(th, x0=x0, x1=x1):
            return 2 * (th - x0) / (x1 - x0) - 1

        ref0 = quad(lambda th: float(curve(th)), x0, x1, points=inside or None,
                    epsabs=1e-12 * curve.mean * (x1 - x0), epsrel=1e-12)[0] / (x1 - x0)
        ref1 = quad(lambda th: float(curve(th)) * u(th), x0, x1, points=inside or None,
                    epsabs=1e-12 * curve.mean * (x1 - x0), epsrel=1e-12)[0] / (x1 - x0)
        assert m0 == pytest.approx(ref0, rel=1e-10)
        assert m1 == pytest.approx(ref1, rel=1e-8, abs=1e-10 * curve.mean)


def test_moments_of_many_equal_each_curves_own(pair, healthy):
    """A crack sweep on one grid shares one pass over the stretches; a curve on another
    grid takes its own: every row equals that curve's interval_moments."""
    from gearctrl.mesh.curve import moments_of_many

    sweep = [healthy] + [mesh_stiffness(pair, crack=Crack.from_fraction(pair, f))
                         for f in (0.3, 1.0)]
    a = np.linspace(0.0, 2 * np.pi, 300, endpoint=False)
    other = MeshStiffness.from_samples(a, healthy(a), n_pinion=19)
    curves = [*sweep, other]
    lo = np.random.default_rng(4).uniform(0.0, 6 * np.pi, (5, 7))
    hi = lo + 1e-4
    mean, first = moments_of_many(curves, lo, hi)
    assert mean.shape == first.shape == (4, 5, 7)
    for i, curve in enumerate(curves):
        m, f = curve.interval_moments(lo, hi)
        np.testing.assert_allclose(mean[i], m, rtol=1e-14)
        np.testing.assert_allclose(first[i], f, rtol=1e-12, atol=1e-12 * curve.mean)
    with pytest.raises(TypeError, match="meshes\\[1\\] must be a MeshStiffness"):
        moments_of_many([healthy, 3.0], lo, hi)


def test_from_samples_round_trip_and_validation(healthy):
    k = MeshStiffness.from_samples(
        healthy.angle, healthy.stiffness, n_pinion=19, breakpoints=healthy.breakpoints
    )
    np.testing.assert_array_equal(k(healthy.angle + 1e-4), healthy(healthy.angle + 1e-4))
    assert k.mean == healthy.mean
    assert np.isnan(k.contact_ratio) and np.all(np.isnan(k.pair_stiffness))
    k2 = MeshStiffness.from_samples(
        healthy.angle, healthy.stiffness, n_pinion=19, pair_stiffness=healthy.pair_stiffness
    )
    assert k2.contact_ratio == pytest.approx(healthy.contact_ratio, abs=19 / 4096)
    assert k2.breakpoints.size == 0
    a = np.linspace(0.0, TWO_PI, 100, endpoint=False)
    good = np.full(100, 1e9)
    with pytest.raises(ValueError, match="increase strictly"):
        MeshStiffness.from_samples(a[::-1], good, n_pinion=19)
    with pytest.raises(ValueError, match="increase strictly"):
        MeshStiffness.from_samples(a + 0.5, good, n_pinion=19)
    with pytest.raises(ValueError, match="> 0"):
        MeshStiffness.from_samples(a, -good, n_pinion=19)
    with pytest.raises(ValueError, match="NaN"):
        MeshStiffness.from_samples(a, np.where(a > 1, np.nan, 1e9), n_pinion=19)
    with pytest.raises(ValueError, match="shape"):
        MeshStiffness.from_samples(a, good[:-1], n_pinion=19)
    with pytest.raises(ValueError, match="at least one sample"):
        MeshStiffness.from_samples(a, good, n_pinion=19, breakpoints=[1.0, 1.0 + 1e-6])


# -- bad input ---------------------------------------------------------------------
@pytest.mark.parametrize("depth", [-1e-4, math.nan, math.inf])
def test_bad_depth(depth):
    with pytest.raises(ValueError, match="depth"):
        Crack(depth)


@pytest.mark.parametrize("angle", [0.0, 90.0, -10.0, 120.0])
def test_bad_angle(angle):
    with pytest.raises(ValueError, match=r"angle must lie in \[1.6, 90\) deg"):
        Crack(1e-3, angle=angle)


def test_depth_that_breaks_the_tooth(pair):
    q_break = Crack.breaking_depth(pair)
    assert q_break / Crack.centre_line_depth(pair) == pytest.approx(1.40, abs=0.01)
    with pytest.raises(ValueError, match=r"breaks the tooth.*\[0, 0.00545"):
        mesh_stiffness(pair, crack=Crack(q_break))
    with pytest.raises(ValueError, match=r"fraction in \[0, 1.39"):
        Crack.from_fraction(pair, 1.5)
    mesh_stiffness(pair, crack=Crack(0.999 * q_break))  # still a (very soft) tooth


def test_bad_tooth_index(pair):
    with pytest.raises(ValueError, match=r"\[0, 18\].*got 19"):
        mesh_stiffness(pair, crack=Crack(1e-3, tooth=19))
    with pytest.raises(ValueError, match=r"\[0, 18\]"):
        Crack.from_fraction(pair, 0.5, tooth=25)
    with pytest.raises(ValueError, match=">= 0"):
        Crack(1e-3, tooth=-1)
    with pytest.raises(TypeError, match="integer"):
        Crack(1e-3, tooth=1.5)


def test_n_points_too_small(pair):
    with pytest.raises(ValueError, match=r"n_points must be an integer >= 304"):
        mesh_stiffness(pair, n_points=100)
    assert mesh_stiffness(pair, n_points=304).angle.size == 304


# -- plot ----------------------------------------------------------------------------
def test_plot(pair, healthy):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    from gearctrl.plot import mesh_stiffness_plot as plot_mesh

    cracked = mesh_stiffness(pair, foundation=False, crack=Crack(2e-3, tooth=18))
    ax = plot_mesh(healthy, cracked, unit="mesh_periods").axes[0, 0]  # a ControlPlot
    assert len(ax.get_lines()) == 2 and len(ax.patches) == 2  # zone wraps past 2 pi
    assert ax.get_xlim() == (0.0, 19.0)
    ax2 = plot_mesh(cracked, labels=["q = 2 mm"]).axes[0, 0]
    assert ax2.get_lines()[0].get_label() == "q = 2 mm"
    with pytest.raises(ValueError, match="labels"):
        plot_mesh(healthy, cracked, labels=["one"])
    with pytest.raises(ValueError, match="unit"):
        plot_mesh(healthy, unit="rad")
    plt.close("all")


# -- properties (hypothesis) ---------------------------------------------------------------
_PAIR = GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
_HEALTHY = mesh_stiffness(_PAIR, n_points=608)


@settings(max_examples=12, deadline=None)
@given(
    fraction=st.floats(0.02, 1.3),
    tooth=st.integers(0, 18),
    angle=st.floats(-20.0, 20.0),
)
def test_cracked_stiffness_is_positive_periodic_and_never_above_healthy(fraction, tooth, angle):
    crack = Crack.from_fraction(_PAIR, fraction, tooth=tooth)
    cracked = mesh_stiffness(_PAIR, crack=crack, n_points=608)
    # a crack removes material: it can only soften, and only where its tooth is engaged
    assert np.all(cracked.stiffness > 0.0)
    assert np.all(cracked.stiffness <= _HEALTHY.stiffness * (1 + 1e-12))
    other = np.ones(_PAIR.n_pinion, bool)
    other[tooth] = False
    np.testing.assert_array_equal(cracked.pair_stiffness[other], _HEALTHY.pair_stiffness[other])
    # the curve is a function of the angle modulo one revolution
    np.testing.assert_allclose(cracked(angle), cracked(angle + 2 * np.pi), rtol=1e-12)


@settings(max_examples=10, deadline=None)
@given(shift=st.integers(1, 18), angle=st.floats(0.0, 2 * np.pi, exclude_max=True))
def test_healthy_stiffness_repeats_every_mesh_period(shift, angle):
    # every tooth is the same, so the healthy curve has period 2 pi / N1, away from the
    # jumps at tooth entry and exit: within a sample spacing of a jump the curve is the
    # piece's end segment extrapolated, whose error there reaches 6e-4 (angle 3.640625,
    # shift 1), and at the jump itself round-off in the shift picks a side
    period = 2 * np.pi / _PAIR.n_pinion
    phase = np.mod(_HEALTHY.breakpoints, period)
    gap = np.abs(np.mod(angle, period) - phase)
    spacing = 2 * np.pi / _HEALTHY.angle.size
    # an angle near a jump is moved past it (rather than filtered: hypothesis favours 0,
    # a tooth entry, and filtering it out too often fails its health check); the jumps
    # of a mesh period are a third of it apart, far more than these few sample spacings
    if np.min(np.minimum(gap, period - gap)) <= 1.5 * spacing:
        angle = angle + 3 * spacing
    # the samples per revolution are not a whole number per mesh period, so the
    # interpolated curve repeats only to its interpolation error (up to 2.4e-5 measured
    # on 2e5 random angles away from the jumps)
    np.testing.assert_allclose(_HEALTHY(angle + shift * period), _HEALTHY(angle), rtol=1e-4)


def test_tabulated_interpolation_rule_equals_the_rule_at_each_angle():
    """The per-stretch table gives, bit for bit, the interpolation rule applied at each
    angle itself: at breakpoints, a rounding error short of them, at samples, inside the
    one-sample pieces and outside [0, 2 pi)."""
    from gearctrl.mesh import curve

    pair = GearPair.from_diametral_pitch(8, 19, 48, face_width=0.016)
    mesh = mesh_stiffness(pair, crack=Crack(1e-3))
    angle, bps = mesh.angle, mesh.breakpoints
    rng = np.random.default_rng(3)
    theta = np.concatenate([rng.uniform(-7.0, 20.0, 20000), bps, np.nextafter(bps, 0.0),
                            bps + 2 * np.pi, angle, angle + 1e-12, [0.0, 2 * np.pi]])
    j0, j1, w = curve._interpolation(mesh._segments, bps, theta)
    # the rule at each angle directly (after the same snapping onto breakpoints)
    th = np.mod(theta, 2 * np.pi)
    tol = 16.0 * np.spacing(np.maximum(np.abs(theta), 2 * np.pi))
    ext = np.append(bps, bps[0] + 2 * np.pi)
    nxt = ext[np.searchsorted(ext, th, side="left")]
    th = np.where(nxt - th <= tol, np.mod(nxt, 2 * np.pi), th)
    r0, r1, anchor, single, x0, x1 = curve._segment_rule(angle, bps, th, 2 * np.pi)
    n = angle.size
    assert np.array_equal(j0, np.where(single, anchor, r0) % n)
    assert np.array_equal(j1, r1 % n)
    assert np.array_equal(w, np.where(single, 0.0, (th - x0) / np.where(single, 1.0, x1 - x0)))
    # the (frozen) curve tabulates its rule once
    assert mesh._segments is mesh._segments
