"""Tests of gearctrl.indicators: analytic values, batches, registry, bad input."""

import math
import types

import numpy as np
import pytest
import pywt
from hypothesis import given, settings
from hypothesis import strategies as st

from gearctrl.indicators import (
    FEATURE_INDICATORS,
    INDICATOR_TABLE,
    INDICATORS,
    REVOLUTION_INDICATORS,
    SCOPES,
    WINDOW_INDICATORS,
    IndicatorSpec,
    band_energy,
    crest_factor,
    dwt_rms,
    energy_ratio,
    fm0,
    fm4,
    get_indicator,
    kurtosis,
    m6a,
    m8a,
    na4,
    nb4,
    registry,
    rms,
    sideband_index,
    sideband_level_factor,
    window_features,
)
from gearctrl.signals import Orders, difference_signal, mesh_cycle_window, residual_signal

N_TEETH = 19
MESH_AWARE = {"fm0", "fm4", "m6a", "m8a", "na4", "nb4", "energy_ratio", "sideband_index",
              "sideband_level_factor", "band_energy"}

# Asymptotic variances of the normalised sample moments of Gaussian data, times n, by the
# delta method on g = m_k / m2**(k/2) (odd moments vanish, so centring adds nothing):
#   Var(g) n = Var(x^k) - 2 c Cov(x^k, x^2) + c^2 Var(x^2),  c = (k/2) E[x^k]
#   k = 4: 96 - 2*6*12 + 36*2                      = 24
#   k = 6: 10170 - 2*45*90 + 45^2*2                = 6120
#   k = 8: 2016000 - 2*420*840 + 420^2*2           = 1663200
GAUSS = {4: (3.0, 24.0), 6: (15.0, 6120.0), 8: (105.0, 1663200.0)}
N_SE = 5  # tolerance in standard errors


def _revolution(n_points, orders, amplitudes):
    angle = 2 * np.pi * np.arange(n_points) / n_points
    return sum(a * np.cos(k * angle) for k, a in zip(orders, amplitudes, strict=True))


def _args(name):
    """The positional order options of a mesh-aware indicator (none for the others)."""
    return (N_TEETH,) if name in MESH_AWARE else ()


# -- analytic ----------------------------------------------------------------------------
def test_gaussian_noise_kurtosis_is_three():
    n = 2**18
    x = np.random.default_rng(0).standard_normal(n)
    assert abs(float(kurtosis(x)) - 3.0) < N_SE * math.sqrt(24.0 / n)


@pytest.mark.parametrize(("func", "order"), [(fm4, 4), (m6a, 6), (m8a, 8)])
def test_gaussian_difference_signal_moments(func, order):
    # 64 averaged revolutions of white Gaussian noise: the difference signal is Gaussian
    # (a linear filter removing a few orders), so FM4 ~ 3, M6A ~ 15, M8A ~ 105
    n_points, n_rev = 4096, 64
    x = np.random.default_rng(order).standard_normal((n_rev, n_points))
    expected, variance = GAUSS[order]
    values = func(x, N_TEETH)
    assert values.shape == (n_rev,)
    se = math.sqrt(variance / n_points) / math.sqrt(n_rev)
    assert abs(float(values.mean()) - expected) < N_SE * se


@settings(max_examples=40, deadline=None)
@given(
    amplitude=st.floats(1e-3, 1e3),
    cycles=st.integers(1, 20),
    n=st.integers(100, 2000),
    phase=st.floats(0.0, 2 * np.pi),
)
def test_sine_rms_and_crest_factor(amplitude, cycles, n, phase):
    x = amplitude * np.sin(2 * np.pi * cycles * np.arange(n) / n + phase)
    # over whole periods the mean of sin^2 is exactly 1/2
    assert float(rms(x)) == pytest.approx(amplitude / math.sqrt(2), rel=1e-9)
    # the sampled peak is within half a sample step of the true peak
    peak_loss = 1 - math.cos(math.pi * cycles / n)
    cf = float(crest_factor(x))
    assert math.sqrt(2) * (1 - peak_loss) - 1e-12 <= cf <= math.sqrt(2) + 1e-12


def test_sine_kurtosis_is_one_and_a_half():
    assert float(kurtosis(np.sin(2 * np.pi * 3 * np.arange(300) / 300))) == pytest.approx(1.5)


@pytest.mark.parametrize("wavelet", ["db4", "db1", "sym5"])
@pytest.mark.parametrize("level", [1, 3, 4])
@pytest.mark.parametrize("mode", ["periodization", "symmetric"])
def test_dwt_rms_equals_direct_pywt_reconstruction(wavelet, level, mode):
    x = np.random.default_rng(level).standard_normal((3, 1000))
    coeffs = pywt.wavedec(x, wavelet, mode=mode, level=level, axis=-1)
    only_detail = [np.zeros_like(c) for c in coeffs]
    only_detail[1] = coeffs[1]
    detail = pywt.waverec(only_detail, wavelet, mode=mode, axis=-1)[:, :1000]
    expected = np.sqrt(np.mean(detail**2, axis=-1))
    np.testing.assert_allclose(dwt_rms(x, wavelet=wavelet, level=level, mode=mode), expected)
    np.testing.assert_allclose(
        dwt_rms(x.T, wavelet=wavelet, level=level, mode=mode, axis=0), expected
    )


def test_fm0_of_mesh_tones():
    x = _revolution(1024, (19, 38), (1.0, 0.5))
    assert float(fm0(x, N_TEETH)) == pytest.approx(np.ptp(x) / 1.5)
    assert float(fm0(x, Orders(N_TEETH, mesh_harmonics=1))) == pytest.approx(np.ptp(x))
    # an order not at a mesh harmonic adds peak-to-peak, not mesh amplitude
    y = x + _revolution(1024, (7,), (0.2,))
    assert float(fm0(y, N_TEETH)) == pytest.approx(np.ptp(y) / 1.5)


def test_sine_moments_and_energy_ratio_of_the_difference_signal():
    x = _revolution(1024, (19, 38, 20, 7), (1.0, 0.5, 0.3, 0.1))  # order 20: a sideband
    assert float(fm4(x, N_TEETH)) == pytest.approx(1.5)
    assert float(m6a(x, N_TEETH)) == pytest.approx(5 / 16 / (1 / 8))
    assert float(m8a(x, N_TEETH)) == pytest.approx(35 / 128 / (1 / 16))
    assert float(energy_ratio(x, N_TEETH)) == pytest.approx(0.1 / math.hypot(1, 0.5))


def test_fm4_rises_with_a_local_tooth_fault():
    rng = np.random.default_rng(3)
    n_points = 1024
    healthy = _revolution(n_points, (19, 38), (1.0, 0.4)) + 0.05 * rng.standard_normal(n_points)
    angle = 2 * np.pi * np.arange(n_points) / n_points
    bump = np.exp(-(((angle - 1.0) / 0.03) ** 2))
    assert float(fm4(healthy + 0.5 * bump, N_TEETH)) > 2 * float(
        fm4(healthy, N_TEETH)
    )


def test_na4_reference_variances():
    rng = np.random.default_rng(8)
    run = rng.standard_normal((5, 256)) * np.arange(1, 6)[:, None]  # growing damage
    r = residual_signal(run, N_TEETH)
    centred = r - r.mean(axis=-1, keepdims=True)
    m2 = np.mean(centred**2, axis=-1)
    m4 = np.mean(centred**4, axis=-1)
    # running history: record M against the mean variance of records 1..M
    loop = [m4[m] / np.mean(m2[: m + 1]) ** 2 for m in range(5)]
    np.testing.assert_allclose(na4(run, N_TEETH, history_axis=0), loop)
    np.testing.assert_allclose(na4(run.T, N_TEETH, history_axis=1, axis=0), loop)
    # fixed healthy baseline
    np.testing.assert_allclose(na4(run, N_TEETH, baseline_variance=m2[0]), m4 / m2[0] ** 2)
    # neither: the record's own variance, the kurtosis of the residual
    np.testing.assert_allclose(na4(run, N_TEETH), kurtosis(r))
    assert float(na4(run, N_TEETH, history_axis=0)[0]) == pytest.approx(
        float(kurtosis(r[0]))
    )


def test_fm4_is_the_kurtosis_of_the_difference_signal():
    x = np.random.default_rng(1).standard_normal((4, 300))
    np.testing.assert_allclose(
        fm4(x, Orders(N_TEETH, sidebands=2, shaft_orders=1)),
        kurtosis(difference_signal(x, Orders(N_TEETH, sidebands=2, shaft_orders=1))),
    )


# -- batches -----------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(INDICATORS))
def test_batched_equals_loop(name):
    func = INDICATORS[name]
    rng = np.random.default_rng(len(name))
    x = rng.standard_normal((3, 2, 512)) + _revolution(512, (19, 38), (2.0, 1.0))
    args = _args(name)
    batch = func(x, *args)
    assert batch.shape == (3, 2)
    loop = np.array([[func(x[i, j], *args) for j in range(2)] for i in range(3)])
    np.testing.assert_allclose(batch, loop, rtol=1e-12)
    np.testing.assert_allclose(func(np.moveaxis(x, -1, 1), *args, axis=1), batch, rtol=1e-12)


# -- registry ----------------------------------------------------------------------------
def test_registry():
    assert set(INDICATORS) == {
        "rms", "kurtosis", "crest_factor", "dwt_rms", "fm0", "fm4", "m6a", "m8a", "na4",
        "nb4", "energy_ratio", "sideband_index", "sideband_level_factor", "band_energy",
    }  # fmt: skip
    assert get_indicator("fm4") is fm4
    with pytest.raises(TypeError):
        INDICATORS["mine"] = rms  # read-only mapping
    with pytest.raises(ValueError, match=r"unknown indicator name 'rsm'; known names: .*rms"):
        get_indicator("rsm")


# -- bad input ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(INDICATORS))
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_samples_rejected(name, bad):
    x = _revolution(256, (19, 5), (1.0, 0.3))
    x[17] = bad
    with pytest.raises(ValueError, match="NaN or inf"):
        INDICATORS[name](x, *_args(name))


def test_dwt_rms_bad_level_and_wavelet():
    with pytest.raises(
        ValueError, match=r"pywt\.dwt_max_level\(100, 'db4'\) = 3; level 4 needs at least 112"
    ):
        dwt_rms(np.ones(100), level=4)
    with pytest.raises(ValueError, match=r"not a recognized discrete wavelet.*pywt\.wavelist"):
        dwt_rms(np.ones(200), wavelet="db44", level=1)


def test_undefined_values_are_errors_not_nan():
    with pytest.raises(ValueError, match="zero variance"):
        kurtosis(np.full(100, 0.1))
    with pytest.raises(ValueError, match="crest_factor is undefined"):
        crest_factor(np.zeros(10))
    with pytest.raises(ValueError, match="no content at the mesh harmonics"):
        fm0(_revolution(256, (5,), (1.0,)), N_TEETH)
    with pytest.raises(ValueError, match="zero variance"):
        fm4(_revolution(256, (19,), (1.0,)), N_TEETH)  # nothing left
    with pytest.raises(ValueError, match="energy_ratio is undefined"):
        energy_ratio(_revolution(256, (7,), (1.0,)), N_TEETH)


def test_na4_bad_options():
    x = np.random.default_rng(0).standard_normal((3, 256))
    with pytest.raises(ValueError, match="either baseline_variance .* or history_axis"):
        na4(x, N_TEETH, baseline_variance=1.0, history_axis=0)
    with pytest.raises(ValueError, match="history_axis=1 is the revolution axis"):
        na4(x, N_TEETH, history_axis=1)
    with pytest.raises(ValueError, match="baseline_variance must be > 0"):
        na4(x, N_TEETH, baseline_variance=0.0)
    with pytest.raises(ValueError, match="NaN or inf"):
        na4(x, N_TEETH, baseline_variance=np.nan)


# -- sidebands, band energy, NB4 -----------------------------------------------------------
@pytest.mark.parametrize(("amplitude", "m", "phase"), [(1.0, 0.3, 0.0), (2.5, 0.05, 1.1)])
def test_sideband_index_and_level_factor_of_an_am_mesh_signal(amplitude, m, phase):
    # A (1 + m cos(a + p)) cos(N a): sidebands A m / 2 at N +- 1 whatever p; variance
    # A^2 (1/2 + m^2 / 4)
    angle = 2 * np.pi * np.arange(1024) / 1024
    x = amplitude * (1 + m * np.cos(angle + phase)) * np.cos(N_TEETH * angle)
    assert float(sideband_index(x, N_TEETH)) == pytest.approx(amplitude * m / 2, rel=1e-12)
    slf = m / math.sqrt(0.5 + m**2 / 4)
    assert float(sideband_level_factor(x, N_TEETH)) == pytest.approx(slf, rel=1e-12)
    # scale-free, unlike the index
    assert float(sideband_level_factor(7 * x, N_TEETH)) == pytest.approx(slf, rel=1e-12)


def test_band_energy_is_the_mean_square_of_the_band_passed_tsa():
    rng = np.random.default_rng(5)
    x = rng.standard_normal((3, 512))
    # a second way: zero every bin outside the bands, back to time, mean square
    spectrum = np.fft.rfft(x, axis=-1)
    order = np.arange(spectrum.shape[-1])
    keep = np.zeros(order.size, bool)
    for m in (1, 2, 3):
        keep |= np.abs(order - m * N_TEETH) <= 2
    spectrum[:, ~keep] = 0
    band = np.fft.irfft(spectrum, n=512, axis=-1)
    np.testing.assert_allclose(band_energy(x, N_TEETH, sidebands=2), np.mean(band**2, axis=-1),
                               rtol=1e-12)
    with pytest.raises(ValueError, match="at or above Nyquist"):
        band_energy(x[:, :100], N_TEETH, harmonics=3)  # order 58 > 50


def test_nb4_of_a_modulated_mesh_tone_and_its_references():
    from scipy.signal import hilbert

    angle = 2 * np.pi * np.arange(512) / 512
    depth = np.array([[0.1], [0.2], [0.4]])  # a modulation growing along a run
    run = (1 + depth * np.cos(angle)) * np.cos(N_TEETH * angle)
    # the envelope of the band 10 .. 28 is 1 + m cos: a sine about its mean
    np.testing.assert_allclose(nb4(run, N_TEETH), 1.5, rtol=1e-9)
    # a second way: scipy's Hilbert envelope of the band-passed TSA
    spectrum = np.fft.rfft(run, axis=-1)
    spectrum[:, :10] = 0
    spectrum[:, 29:] = 0
    envelope = np.abs(hilbert(np.fft.irfft(spectrum, n=512, axis=-1), axis=-1))
    centred = envelope - envelope.mean(axis=-1, keepdims=True)
    m2, m4 = np.mean(centred**2, axis=-1), np.mean(centred**4, axis=-1)
    loop = [m4[k] / np.mean(m2[: k + 1]) ** 2 for k in range(3)]
    np.testing.assert_allclose(nb4(run, N_TEETH, history_axis=0), loop, rtol=1e-9)
    np.testing.assert_allclose(nb4(run, N_TEETH, baseline_variance=m2[0]), m4 / m2[0] ** 2,
                               rtol=1e-9)
    # a narrower band that leaves the sidebands out has a constant envelope
    with pytest.raises(ValueError, match="zero variance"):
        nb4(run, N_TEETH, half_bandwidth=0)
    with pytest.raises(ValueError, match="must lie within"):
        nb4(run[:, :40], N_TEETH)


# -- the indicator table ---------------------------------------------------------------------
def test_every_list_is_derived_from_the_table():
    assert set(SCOPES) == {"window", "revolution"}
    assert WINDOW_INDICATORS == tuple(n for n, s in INDICATOR_TABLE.items()
                                      if s.scope == "window")
    assert REVOLUTION_INDICATORS == tuple(n for n, s in INDICATOR_TABLE.items()
                                          if s.scope == "revolution")
    assert set(FEATURE_INDICATORS) == set(INDICATOR_TABLE) == set(INDICATORS)
    assert all(INDICATORS[n] is s.function for n, s in INDICATOR_TABLE.items())
    # the studies read the same table
    from gearctrl.study import STUDY_INDICATORS

    assert STUDY_INDICATORS == FEATURE_INDICATORS
    with pytest.raises(TypeError):
        INDICATOR_TABLE["mine"] = INDICATOR_TABLE["rms"]  # read-only
    with pytest.raises(ValueError, match="scope must be one of"):
        IndicatorSpec("mine", rms, "tooth")


def test_a_new_indicator_in_the_table_is_computed_by_window_features(monkeypatch):
    angle = 2 * np.pi * np.arange(2052) / 2052
    x = np.cos(19 * angle) + np.exp(-(((angle - 2 * np.pi * 5.5 / 19) / 0.01) ** 2))

    def peak_to_peak(w, *, axis=-1):
        return np.ptp(w, axis=axis)

    def mesh_amplitude(tsa, orders, *, axis=-1):
        return 2 * np.abs(np.fft.rfft(tsa, axis=axis))[..., 19] / tsa.shape[axis]

    table = dict(INDICATOR_TABLE)
    table["peak_to_peak"] = IndicatorSpec("peak_to_peak", peak_to_peak, "window")
    table["mesh_amplitude"] = IndicatorSpec("mesh_amplitude", mesh_amplitude, "revolution")
    monkeypatch.setattr(registry, "INDICATOR_TABLE", types.MappingProxyType(table))
    out = window_features(x, 19, indicators=["mesh_amplitude", "rms", "peak_to_peak"],
                          tooth=5)
    assert list(out) == ["rms", "peak_to_peak", "mesh_amplitude"]  # table order
    residual_window = mesh_cycle_window(residual_signal(x, 19), n_teeth=19, tooth=5)
    assert float(out["peak_to_peak"]) == pytest.approx(np.ptp(residual_window))
    assert float(out["mesh_amplitude"]) == float(mesh_amplitude(x, 19))  # the whole TSA


def test_window_features_keys_of_the_studies_are_unchanged():
    x = np.random.default_rng(0).standard_normal(1026)
    out = window_features(x, 19, indicators=["dwt_rms", "fm4", "rms", "kurtosis"],
                          dwt_levels=[2, 4])
    assert list(out) == ["rms", "kurtosis", "dwt_rms@2", "dwt_rms@4", "fm4"]
    with pytest.raises(ValueError, match="unknown indicator 'rsm'"):
        window_features(x, 19, indicators=["rsm"])
    with pytest.raises(ValueError, match="repeated"):
        window_features(x, 19, indicators=["rms", "rms"])


def test_window_features_share_one_difference_signal_and_equal_each_indicator(monkeypatch):
    """Inside window_features FM4, M6A, M8A and the energy ratio read one difference
    signal of the average (computed once), and each value equals its own function's
    bit for bit."""
    import gearctrl.indicators as ind
    from gearctrl.indicators import _common, classic, window_features

    rng = np.random.default_rng(4)
    angle = 2 * np.pi * np.arange(1026) / 1026
    x = np.cos(19 * angle)[None] + 0.05 * rng.standard_normal((6, 1026))
    names = ["fm4", "m6a", "m8a", "energy_ratio"]
    calls = []
    real = _common.difference_signal

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(_common, "difference_signal", counted)
    monkeypatch.setattr(classic, "difference_signal", counted)
    feats = window_features(x, 19, indicators=names)
    assert len(calls) == 1
    for name in names:
        assert np.array_equal(feats[name], getattr(ind, name)(x, Orders(19)))
    assert len(calls) == 1 + len(names)  # outside window_features: one each


def test_window_features_decompose_once_for_every_dwt_level(monkeypatch):
    """Inside window_features the DWT-RMS of every level reads one wavelet
    decomposition of the residual (to pywt's deepest level), and each level's value
    equals dwt_rms of that level alone, and the RMS of dwt_detail, bit for bit."""
    import pywt

    from gearctrl.indicators import dwt_rms, statistical, window_features
    from gearctrl.signals import dwt_detail, mesh_cycle_window, residual_signal

    rng = np.random.default_rng(5)
    angle = 2 * np.pi * np.arange(2052) / 2052
    x = np.cos(19 * angle)[None] + 0.05 * rng.standard_normal((4, 2052))
    levels = [1, 2, 3, 4, 5, 6]
    calls = []
    real = pywt.wavedec

    def counted(*args, **kwargs):
        calls.append(kwargs.get("level"))
        return real(*args, **kwargs)

    monkeypatch.setattr(statistical.pywt, "wavedec", counted)
    feats = window_features(x, 19, indicators=["dwt_rms"], dwt_levels=levels, tooth=3)
    assert calls == [None]  # one decomposition, to the deepest level
    monkeypatch.setattr(statistical.pywt, "wavedec", real)
    residual = residual_signal(x, 19)

    def window(d):
        return mesh_cycle_window(d, n_teeth=19, tooth=3, cycles=3.0)

    for level in levels:
        alone = dwt_rms(residual, level=level, window=window)
        assert np.array_equal(feats[f"dwt_rms@{level}"], alone)
        detail = window(dwt_detail(residual, level=level))
        assert np.array_equal(alone, np.sqrt(np.mean(detail**2, axis=-1)))
