"""Tests of gearctrl.signals: noise, TSA, order-domain decomposition, windows, DWT detail."""

import math

import numpy as np
import pytest
import pywt
from hypothesis import given, settings
from hypothesis import strategies as st

from gearctrl.signals import (
    Orders,
    add_noise,
    averaged_noise,
    decomposition_orders,
    difference_signal,
    dwt_detail,
    mesh_cycle_window,
    regular_signal,
    residual_signal,
    tsa,
)

N_TEETH = 19


def _snr_db(x, y, axis=-1):
    return 10 * np.log10(np.mean(x**2, axis=axis) / np.mean((y - x) ** 2, axis=axis))


def _revolution(n_points, orders, amplitudes, phases=None):
    angle = 2 * np.pi * np.arange(n_points) / n_points
    phases = np.zeros(len(orders)) if phases is None else phases
    return sum(
        a * np.cos(k * angle + p) for k, a, p in zip(orders, amplitudes, phases, strict=True)
    )


# -- add_noise ---------------------------------------------------------------------------
@settings(max_examples=30, deadline=None)
@given(
    snr=st.floats(-20.0, 60.0),
    n=st.integers(8, 400),
    seed=st.integers(0, 2**32 - 1),
    scale=st.floats(1e-6, 1e6),
)
def test_add_noise_gives_requested_snr(snr, n, seed, scale):
    x = scale * np.cos(0.3 * np.arange(n)) + scale * 0.1
    y = add_noise(x, snr, rng=seed)
    assert abs(_snr_db(x, y) - snr) < 0.01


def test_add_noise_batched_per_record_snr_and_axis():
    rng = np.random.default_rng(3)
    x = rng.standard_normal((4, 500)) * np.array([[1.0], [2.0], [0.1], [5.0]])
    snr = np.array([0.0, 10.0, 20.0, 30.0])
    y = add_noise(x, snr, rng=1)
    np.testing.assert_allclose(_snr_db(x, y), snr, atol=0.01)
    y0 = add_noise(x.T, snr, rng=1, axis=0)  # time on axis 0
    np.testing.assert_allclose(_snr_db(x.T, y0, axis=0), snr, atol=0.01)


def test_add_noise_reproducible_from_seed_and_generator():
    x = np.sin(np.arange(300) * 0.1)
    a = add_noise(x, 10.0, rng=42)
    np.testing.assert_array_equal(a, add_noise(x, 10.0, rng=42))
    np.testing.assert_array_equal(a, add_noise(x, 10.0, rng=np.random.default_rng(42)))
    assert not np.array_equal(a, add_noise(x, 10.0, rng=43))


def test_add_noise_is_gaussian_white():
    x = np.ones(2**16)
    noise = add_noise(x, 0.0, rng=0) - x
    # mean of white unit-variance noise: SE 1/sqrt(n)
    assert abs(noise.mean()) < 5 / math.sqrt(noise.size)
    lag1 = np.mean(noise[1:] * noise[:-1]) / np.mean(noise**2)
    assert abs(lag1) < 5 / math.sqrt(noise.size)


def _tsa_of_noise_drawn_whole(x, snr, n_rev, rng, n):
    """The average over revolutions of add_noise's noise: the slow way."""
    noisy = add_noise(np.broadcast_to(x, (n, x.size)), snr, rng=rng)
    return (noisy - x).reshape(n, n_rev, -1).mean(axis=1)


@pytest.mark.parametrize("n_rev, points", [(3, 4), (1, 6), (20, 2)])
def test_averaged_noise_has_the_distribution_of_the_averaged_record_noise(n_rev, points):
    """Two-sample KS tests on the average's power and on one of its samples, the noise
    of whole records averaged against averaged_noise: the same law. On records this
    short the exact-power scaling matters (a sphere, not a Gaussian), and the tests see
    it: independent sigma / sqrt(R) normals are refused."""
    import scipy.stats

    rng = np.random.default_rng(5)
    x = np.tile(rng.standard_normal(points), n_rev)
    n = 20000
    slow = _tsa_of_noise_drawn_whole(x, 3.0, n_rev, 1, n)
    fast = averaged_noise(x, 3.0, n_rev, rng=2, realizations=n)
    assert fast.shape == slow.shape == (n, points)
    # rounded to 1e-9: of one revolution the power is one value, to rounding
    for stat in (lambda e: np.sum(e**2, axis=1), lambda e: e[:, 0]):
        assert scipy.stats.ks_2samp(np.round(stat(slow), 9),
                                    np.round(stat(fast), 9)).pvalue > 1e-3
    if n_rev * points > 12:
        return  # longer records: the naive law below comes too close to tell apart here
    # the naive law (independent normals of the record's noise power over R) differs
    sigma = np.sqrt(np.mean(x**2) / 10**0.3 / n_rev)
    naive = sigma * np.random.default_rng(3).standard_normal((n, points))
    assert scipy.stats.ks_2samp(np.sum(slow**2, axis=1),
                                np.sum(naive**2, axis=1)).pvalue < 1e-6


def test_averaged_noise_refuses_a_record_of_partial_revolutions():
    with pytest.raises(ValueError, match="n_revolutions=3"):
        averaged_noise(np.ones(10), 10.0, 3, rng=0)
    with pytest.raises(ValueError, match="n_revolutions"):
        averaged_noise(np.ones(10), 10.0, 0, rng=0)


@pytest.mark.parametrize("snr", [np.nan, np.inf, -np.inf])
def test_add_noise_rejects_non_finite_snr(snr):
    with pytest.raises(ValueError, match="snr_db must be finite"):
        add_noise(np.ones(10), snr, rng=0)


def test_add_noise_rejects_bad_input():
    with pytest.raises(ValueError, match="NaN or inf"):
        add_noise(np.array([1.0, np.nan, 2.0]), 10.0, rng=0)
    with pytest.raises(ValueError, match="zero power"):
        add_noise(np.zeros((2, 5)), 10.0, rng=0)
    with pytest.raises(TypeError, match="rng must be"):
        add_noise(np.ones(5), 10.0, rng=None)
    with pytest.raises(ValueError, match="does not broadcast"):
        add_noise(np.ones((3, 5)), [1.0, 2.0], rng=0)


# -- tsa ---------------------------------------------------------------------------------
def test_tsa_integer_samples_per_revolution_is_the_plain_average():
    rng = np.random.default_rng(0)
    x = rng.standard_normal((2, 10 * 64 + 17))  # 10 whole revolutions and a tail
    res = tsa(x, 6400.0, 100.0)
    assert (res.n_revolutions, res.points_per_revolution) == (10, 64)
    loop = np.mean([x[:, r * 64 : (r + 1) * 64] for r in range(10)], axis=0)
    np.testing.assert_allclose(res.signal, loop, rtol=1e-12)
    np.testing.assert_allclose(res.angle, 2 * np.pi * np.arange(64) / 64)
    np.testing.assert_allclose(res.time, np.arange(64) / 6400.0)


@pytest.mark.parametrize(("interpolation", "tol"), [("cubic", 2e-4), ("linear", 2e-2)])
def test_tsa_non_integer_samples_per_revolution_recovers_the_revolution(interpolation, tol):
    fs, f1 = 10000.0, 33.3  # 300.3 samples per revolution
    t = np.arange(int(3 * fs)) / fs
    orders, amps = (1, 7, 19), (0.5, 0.2, 1.0)
    x = sum(a * np.cos(2 * np.pi * k * f1 * t) for k, a in zip(orders, amps, strict=True))
    res = tsa(x, fs, f1, points_per_revolution=256, interpolation=interpolation)
    assert res.n_revolutions == math.floor(t[-1] * f1 + 1 / 256)
    expected = _revolution(256, orders, amps)
    assert np.max(np.abs(res.signal - expected)) < tol


def test_tsa_noise_falls_as_one_over_sqrt_revolutions():
    # Each TSA point averages R independent noise values: error RMS = c sigma / sqrt(R)
    # (c = 1 without resampling; interpolation of white noise makes c < 1).
    fs, f1, sigma, n_points = 6000.0, 37.7, 0.5, 128  # 159.15 samples per revolution
    revolutions = np.array([4, 16, 64, 256])
    rng = np.random.default_rng(7)
    n_records = 16
    t = np.arange(math.ceil(revolutions[-1] * fs / f1) + 2) / fs
    clean = np.cos(2 * np.pi * 19 * f1 * t) + 0.3 * np.sin(2 * np.pi * 3 * f1 * t)
    x = clean + sigma * rng.standard_normal((n_records, t.size))
    expected = _revolution(n_points, (19, 3), (1.0, 0.3), (0.0, -np.pi / 2))
    averages = [
        tsa(x, fs, f1, points_per_revolution=n_points, n_revolutions=r).signal for r in revolutions
    ]
    err = np.array([np.sqrt(np.mean((avg - expected) ** 2)) for avg in averages])
    slope = np.polyfit(np.log(revolutions), np.log(err), 1)[0]
    # each RMS estimate has relative SE 1/sqrt(2 n_points n_records) = 1.6 %, so the
    # log-log slope has SE ~0.005 and the ratios below ~2.3 %: tolerances of 10 and 4 SE
    assert slope == pytest.approx(-0.5, abs=0.05)
    np.testing.assert_allclose(err * np.sqrt(revolutions), err[0] * 2, rtol=0.1)


def test_tsa_noise_without_resampling_matches_sigma_over_sqrt_r():
    sigma, n_points, n_records = 1.0, 100, 40
    rng = np.random.default_rng(11)
    for r in (4, 25, 100):
        x = sigma * rng.standard_normal((n_records, r * n_points))
        err = np.sqrt(np.mean(tsa(x, 1000.0, 10.0).signal ** 2))
        se = 1 / math.sqrt(2 * n_points * n_records)  # relative SE of an RMS estimate
        assert err * math.sqrt(r) / sigma == pytest.approx(1.0, abs=5 * se)


def test_tsa_batched_equals_loop():
    fs, f1 = 5000.0, 41.3
    rng = np.random.default_rng(2)
    x = rng.standard_normal((3, 2, 2000))
    batch = tsa(x, fs, f1).signal
    for i in range(3):
        for j in range(2):
            np.testing.assert_allclose(batch[i, j], tsa(x[i, j], fs, f1).signal, rtol=1e-12)


def test_tsa_rejects_bad_input():
    with pytest.raises(ValueError, match="at least one whole revolution"):
        tsa(np.ones(50), 1000.0, 10.0)
    with pytest.raises(ValueError, match="n_revolutions=5 exceeds the 3 whole"):
        tsa(np.ones(350), 1000.0, 10.0, n_revolutions=5)
    with pytest.raises(ValueError, match="NaN or inf"):
        tsa(np.array([1.0, np.inf] * 200), 1000.0, 10.0)
    with pytest.raises(ValueError, match="fs must be > 0"):
        tsa(np.ones(400), -1.0, 10.0)
    with pytest.raises(ValueError, match="interpolation must be one of"):
        tsa(np.ones(400), 1000.0, 10.0, interpolation="fft")


# -- decomposition -----------------------------------------------------------------------
@pytest.mark.parametrize("n_points", [256, 257, 1000])
def test_no_energy_left_at_removed_orders(n_points):
    rng = np.random.default_rng(n_points)
    x = rng.standard_normal(n_points) + 3.0
    orders = decomposition_orders(n_points, N_TEETH)
    scale = np.max(np.abs(np.fft.rfft(x)))
    res = np.abs(np.fft.rfft(residual_signal(x, N_TEETH)))
    dif = np.abs(np.fft.rfft(difference_signal(x, N_TEETH)))
    reg = np.fft.rfft(regular_signal(x, N_TEETH))
    removed = np.r_[0, orders.shaft, orders.mesh]
    assert np.all(res[removed] < 1e-12 * scale)
    assert np.all(dif[np.r_[removed, orders.sidebands]] < 1e-12 * scale)
    # every mesh harmonic up to Nyquist is removed, and nothing else changes
    assert orders.mesh.tolist() == list(range(N_TEETH, n_points // 2 + 1, N_TEETH))
    kept = np.setdiff1d(np.arange(n_points // 2 + 1), removed)
    np.testing.assert_allclose(res[kept], np.abs(np.fft.rfft(x))[kept], rtol=1e-9)
    kept_reg = np.setdiff1d(np.arange(n_points // 2 + 1), np.r_[orders.shaft, orders.mesh])
    assert np.all(np.abs(reg[kept_reg]) < 1e-12 * scale)
    # regular and residual partition the revolution without its mean
    np.testing.assert_allclose(
        regular_signal(x, N_TEETH) + residual_signal(x, N_TEETH),
        x - x.mean(),
        atol=1e-12 * scale,
    )


def test_order_options():
    orders = decomposition_orders(
        512, Orders(N_TEETH, shaft_orders=1, mesh_harmonics=3, sidebands=2)
    )
    assert orders.shaft.tolist() == [1]
    assert orders.mesh.tolist() == [19, 38, 57]
    assert orders.sidebands.tolist() == [17, 18, 20, 21, 36, 37, 39, 40, 55, 56, 58, 59]
    assert decomposition_orders(64, Orders(N_TEETH, shaft_orders=0)).shaft.size == 0
    x = _revolution(512, (19, 76, 5), (1.0, 1.0, 0.1))
    r = residual_signal(x, Orders(N_TEETH, mesh_harmonics=3))
    np.testing.assert_allclose(r, _revolution(512, (76, 5), (1.0, 0.1)), atol=1e-12)


def test_sidebands_go_into_the_difference_signal_only():
    x = _revolution(512, (19, 18, 20, 7), (1.0, 0.1, 0.1, 0.05))
    r = residual_signal(x, N_TEETH)
    d = difference_signal(x, N_TEETH)
    np.testing.assert_allclose(r, _revolution(512, (18, 20, 7), (0.1, 0.1, 0.05)), atol=1e-12)
    np.testing.assert_allclose(d, _revolution(512, (7,), (0.05,)), atol=1e-12)


@pytest.mark.parametrize("func", [regular_signal, residual_signal, difference_signal])
def test_decomposition_batched_equals_loop(func):
    rng = np.random.default_rng(5)
    x = rng.standard_normal((3, 4, 200))
    batch = func(x, N_TEETH)
    loop = np.array([[func(x[i, j], N_TEETH) for j in range(4)] for i in range(3)])
    np.testing.assert_allclose(batch, loop, atol=1e-13)
    np.testing.assert_allclose(
        func(np.moveaxis(x, -1, 0), N_TEETH, axis=0), np.moveaxis(batch, -1, 0)
    )


def test_decomposition_rejects_bad_input():
    with pytest.raises(ValueError, match="at least 38 points"):
        residual_signal(np.ones(30), N_TEETH)
    with pytest.raises(ValueError, match="sidebands must be < n_teeth / 2"):
        difference_signal(np.ones(256), Orders(N_TEETH, sidebands=10))
    with pytest.raises(ValueError, match="NaN or inf"):
        regular_signal(np.r_[np.ones(100), np.nan], N_TEETH)
    with pytest.raises(ValueError, match="shaft_orders must be an integer >= 0"):
        residual_signal(np.ones(256), Orders(N_TEETH, shaft_orders=-1))


# -- mesh-cycle window -------------------------------------------------------------------
def test_mesh_cycle_window_starts_at_tooth_entry():
    n_points = 19 * 54
    entry_tooth = np.repeat(np.arange(19), 54)
    w = mesh_cycle_window(entry_tooth, n_teeth=19, tooth=4, cycles=3)
    np.testing.assert_array_equal(w, np.repeat([4, 5, 6], 54))
    # start_angle shifts every tooth's entry
    shifted = mesh_cycle_window(
        np.roll(entry_tooth, 10), n_teeth=19, tooth=4, start_angle=2 * np.pi * 10 / n_points
    )
    np.testing.assert_array_equal(shifted, w)
    # a window that crosses the end of the revolution wraps around
    wrap = mesh_cycle_window(entry_tooth, n_teeth=19, tooth=18, cycles=2)
    np.testing.assert_array_equal(wrap, np.repeat([18, 0], 54))


def test_mesh_cycle_window_non_integer_points_per_mesh():
    n_points = 1024  # 53.9 points per mesh period
    x = np.arange(n_points)
    w = mesh_cycle_window(x, n_teeth=19, tooth=5, cycles=3)
    assert w.size == round(3 * 1024 / 19) == 162
    assert w[0] == math.ceil(5 * 1024 / 19)  # first point at or after the entry
    assert w[0] - 5 * 1024 / 19 < 1


def test_mesh_cycle_window_batched_equals_loop():
    rng = np.random.default_rng(1)
    x = rng.standard_normal((5, 512))
    batch = mesh_cycle_window(x, n_teeth=19, tooth=3, cycles=2.5)
    loop = np.array([mesh_cycle_window(row, n_teeth=19, tooth=3, cycles=2.5) for row in x])
    np.testing.assert_array_equal(batch, loop)
    np.testing.assert_array_equal(
        mesh_cycle_window(x.T, n_teeth=19, tooth=3, cycles=2.5, axis=0), batch.T
    )


def test_mesh_cycle_window_rejects_bad_input():
    x = np.zeros(512)
    with pytest.raises(ValueError, match="exceeds the revolution of 512 points"):
        mesh_cycle_window(x, n_teeth=19, cycles=20)
    with pytest.raises(ValueError, match=r"tooth must be an index 0 \.\. 18, got 19"):
        mesh_cycle_window(x, n_teeth=19, tooth=19)
    with pytest.raises(ValueError, match="tooth must be an index"):
        mesh_cycle_window(x, n_teeth=19, tooth=-1)
    with pytest.raises(ValueError, match="shorter than one point"):
        mesh_cycle_window(np.zeros(20), n_teeth=19, cycles=0.01)
    with pytest.raises(ValueError, match="NaN or inf"):
        mesh_cycle_window(np.r_[x, np.nan], n_teeth=19)
    with pytest.raises(ValueError, match="cycles must be > 0"):
        mesh_cycle_window(x, n_teeth=19, cycles=0)


# -- wavelet detail ----------------------------------------------------------------------
def test_dwt_details_and_approximation_rebuild_the_signal():
    rng = np.random.default_rng(4)
    x = rng.standard_normal(512)
    details = sum(dwt_detail(x, level=k) for k in range(1, 5))
    coeffs = pywt.wavedec(x, "db4", mode="periodization", level=4)
    approx = pywt.waverec(
        [coeffs[0]] + [np.zeros_like(c) for c in coeffs[1:]], "db4", mode="periodization"
    )
    np.testing.assert_allclose(details + approx, x, atol=1e-10)


def test_dwt_detail_rejects_short_signal_and_unknown_wavelet():
    with pytest.raises(
        ValueError, match=r"pywt\.dwt_max_level\(50, 'db4'\) = 2; level 3 needs at least 56"
    ):
        dwt_detail(np.ones(50), level=3)
    for name in ("db99", "morl", 3):
        with pytest.raises(ValueError, match=r"pywt\.wavelist\(kind='discrete'\)"):
            dwt_detail(np.ones(100), wavelet=name, level=1)
    with pytest.raises(ValueError, match="mode must be one of"):
        dwt_detail(np.ones(100), level=1, mode="mirror")
