"""Modal identification on the baseline gearbox, against ``gearctrl.modal_analysis``.

What is identifiable. With the printed bearing and coupling damping (kept in the
baseline preset, see docs/model.md) the 12-state model at the reference mesh stiffness has
ONE complex pole pair: -2068 +- 13314j rad/s, i.e. |s| / 2 pi = 2144.4 Hz at
zeta = 0.1535, which ``modal_analysis`` assigns to its elastic mode 1 (undamped
346.3 Hz: heavy non-proportional damping moves the damped mode far from the undamped
one). Every other elastic mode is overdamped (two real poles; zeta 270, 6.5, 1.0 and 43).
A free response or an FRF can only show damped, oscillatory modes, so the comparison is
with ``pole_frequencies_hz`` (``sqrt(s1 s2) / 2 pi`` of the damped poles) and
``damping_ratios`` of the oscillatory modes; the undamped ``natural_frequencies_hz``
are not observable here. The tests derive the oscillatory set from the poles, so they
follow the model if its damping changes.
"""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

import gearctrl as gc
from gearctrl import identification as gi

FS = 100e3  # [Hz] 47 samples per period of the 2.1 kHz mode
N_SAMPLES = 600  # 6 ms: the oscillation decays by exp(-12)
DISPLACEMENTS = ["y1", "y2", "theta1", "theta2", "theta_m", "theta_b"]


@pytest.fixture(scope="module")
def modal(box):
    return gc.modal_analysis(box)


@pytest.fixture(scope="module")
def free_response(box):
    """Free response from a unit y1 displacement (the paper's ITD initial condition)."""
    sys = box.statespace()
    x0 = np.zeros(sys.nstates)
    x0[sys.state_labels.index("y1")] = 1.0
    return ct.initial_response(sys, np.arange(N_SAMPLES) / FS, x0)


def _oscillatory(modal):
    """Indices of the modes whose damped poles form a complex pair (beyond round-off)."""
    s = modal.poles[:, 0]
    return np.flatnonzero(np.abs(s.imag) > 1e-6 * np.abs(s))


def test_the_baseline_has_one_underdamped_mode(modal):
    osc = _oscillatory(modal)
    # one damped pair only; pole tracking files it under the undamped mesh mode (mode 5)
    assert osc.size == 1
    np.testing.assert_array_equal(osc, np.flatnonzero(modal.oscillatory))
    assert np.all(modal.damping_ratios[osc] < 1.0)
    elastic = np.arange(1, 6)
    assert np.all(modal.damping_ratios[np.setdiff1d(elastic, osc)] >= 1.0 - 1e-6)


@pytest.mark.parametrize("outputs", [DISPLACEMENTS, ["y1"], ["y1", "y2", "delta"]])
def test_itd_on_the_free_response_recovers_the_underdamped_modes(modal, free_response, outputs):
    osc = _oscillatory(modal)
    res = gi.itd(free_response, outputs=outputs, model_order=24, delay=2)
    # exactly the oscillatory modes; real (overdamped, rigid-body) poles are not modes
    assert res.natural_frequencies_hz.size == osc.size
    np.testing.assert_allclose(
        res.natural_frequencies_hz, modal.pole_frequencies_hz[osc], rtol=5e-3
    )
    np.testing.assert_allclose(res.damping_ratios, modal.damping_ratios[osc], rtol=1e-2)
    assert np.all(res.mcf > 0.99)


def test_itd_on_the_noisy_free_response_rejects_computational_modes(modal, free_response):
    osc = _oscillatory(modal)
    rows = [free_response.output_labels.index(name) for name in DISPLACEMENTS]
    x = free_response.y[rows].T
    x = x + 0.01 * x.std(axis=0) * np.random.default_rng(0).standard_normal(x.shape)
    every = gi.itd(x, fs=FS, model_order=48, delay=2, mcf_threshold=0.0)
    res = gi.itd(x, fs=FS, model_order=48, delay=2)
    assert every.n_candidates > 10 * osc.size  # the over-sized model fits noise ...
    assert res.natural_frequencies_hz.size == osc.size  # ... and MCF rejects it
    np.testing.assert_allclose(
        res.natural_frequencies_hz, modal.pole_frequencies_hz[osc], rtol=5e-3
    )
    np.testing.assert_allclose(res.damping_ratios, modal.damping_ratios[osc], rtol=2e-2)


def test_itd_agrees_with_eigensystem_realization(free_response):
    rows = [free_response.output_labels.index(name) for name in DISPLACEMENTS]
    y = free_response.y[rows]
    # a free response y_k = C A^k x0 is the impulse response of (A, x0, C): Markov
    # parameters h_0 = 0 (no feed-through), h_{k+1} = y_k
    markov = np.concatenate([np.zeros((len(rows), 1, 1)), y[:, None, :]], axis=2)
    sysd, _ = ct.eigensys_realization(markov, 6, dt=1 / FS)
    s = np.log(np.linalg.eigvals(sysd.A).astype(complex)) * FS
    era = s[s.imag > 1e-6 * np.abs(s)]
    res = gi.itd(free_response, outputs=DISPLACEMENTS, model_order=24, delay=2)
    assert era.size == res.eigenvalues.size == 1
    np.testing.assert_allclose(np.abs(era) / (2 * np.pi), res.natural_frequencies_hz, rtol=5e-3)
    np.testing.assert_allclose(-era.real / np.abs(era), res.damping_ratios, rtol=1e-2)


def test_peak_picking_gives_the_damping_of_the_resonant_mode(box, modal):
    """The mesh-deflection receptance delta/F1 shows the one resonance: 2144 Hz, zeta 0.15.

    At zeta = 0.15 the half-power formula's O(zeta^2) bias depends on the FRF: the
    peak of delta/F1 sits at the pole frequency and the estimate is 1.1 % high; on
    a y2/F1 receptance (peak at w sqrt(1 - 2 zeta^2)) it is 4 % high (3.5 % from the
    formula, the rest from the overdamped modes).
    """
    (mode,) = _oscillatory(modal)
    omega = 2 * np.pi * np.linspace(1000.0, 4000.0, 3001)
    frd = gc.frf(box, omega, input="F1", output="delta", kind="receptance")
    res = gi.peak_picking(frd, band=(2 * np.pi * 1200.0, 2 * np.pi * 3900.0))
    assert res.natural_frequency_hz == pytest.approx(modal.pole_frequencies_hz[mode], rel=5e-3)
    assert res.damping_ratio == pytest.approx(modal.damping_ratios[mode], rel=0.02)


def test_peak_picking_says_where_gearbox_modes_do_not_resonate(box, modal):
    """y1/F1 receptance: the pinion bearing is overdamped; no mode gives a peak in y1."""
    omega = 2 * np.pi * np.geomspace(100.0, 20e3, 4000)
    frd = gc.frf(box, omega, input="F1", output="y1", kind="receptance")
    for mode in range(1, 6):
        f = modal.natural_frequencies_hz[mode]
        band = (2 * np.pi * f / 1.5, 2 * np.pi * min(1.5 * f, 19e3))
        with pytest.raises(ValueError, match="not resolved|half-power point falls"):
            gi.peak_picking(frd, band=band)
