"""The gearbox as a python-control user meets it: exact rigid poles, bands, squeeze."""

import warnings

import control as ct
import numpy as np
import pytest

import gearctrl as gc
from gearctrl.gearbox import OUTPUT_NAMES, SPLIT_STATE_NAMES


def test_physical_default_keeps_the_named_states(box):
    sys = box.statespace()
    assert list(sys.state_labels) == list(gc.gearbox.STATE_NAMES)


def test_split_rigid_poles_are_exact_zeros(box):
    sys = box.statespace(coordinates="split")
    assert list(sys.state_labels) == list(SPLIT_STATE_NAMES)
    poles = ct.poles(sys)
    assert np.sum(poles == 0.0) == 2  # exactly, not round-off
    # python-control's damp divides Re(s) by |s|: 0/0 (a NaN zeta) at an exact zero pole
    with np.errstate(invalid="ignore"):
        wn, zeta, p = ct.damp(sys, doprint=False)
    assert np.all(p.real <= 0.0)  # no unstable pole
    assert np.sum(wn == 0.0) == 2 and np.all(zeta[wn > 0] > 0)
    # the rigid rows and columns are written as zeros, not computed
    i_rho, i_rho_dot = SPLIT_STATE_NAMES.index("rho"), SPLIT_STATE_NAMES.index("rho_dot")
    assert np.all(sys.A[:, i_rho] == 0.0)
    assert np.all(sys.A[i_rho_dot] == 0.0)
    delta = list(sys.output_labels).index("delta")
    assert sys.C[delta, i_rho] == 0.0


def test_physical_model_has_the_round_off_pair(box):
    # what the split form fixes: the free rotation of the physical form is a pole pair of
    # round-off size with a positive real part
    poles = ct.poles(box.statespace())
    assert np.sum(poles == 0.0) < 2


def test_free_angle_false_leaves_one_zero_pole(box):
    sys = box.statespace(coordinates="split", free_angle=False)
    assert "rho" not in sys.state_labels and sys.nstates == 11
    assert np.sum(ct.poles(sys) == 0.0) == 1
    assert not {"theta1", "theta2", "theta_m", "theta_b"} & set(sys.output_labels)
    assert len(sys.output_labels) == len(OUTPUT_NAMES) - 4


def test_free_angle_needs_split(box):
    with pytest.raises(ValueError, match="coordinates='split'"):
        box.statespace(free_angle=False)
    with pytest.raises(ValueError, match="'physical' or 'split'"):
        box.statespace(coordinates="modal")


def test_outputs_agree_between_coordinates(box):
    phys = box.statespace(4e8)
    w = box.frequency_band()
    h_phys = phys.frequency_response(w).complex
    # 1e-10 is below what double precision gives for this stiff model: a direct solve of
    # (K - w^2 M + j w C) X = B agrees with either state-space form only to ~1e-9
    for kw in ({"free_angle": True}, {"free_angle": False}):
        split = box.statespace(4e8, coordinates="split", **kw)
        h = split.frequency_response(w).complex
        for j, name in enumerate(split.output_labels):
            ref = h_phys[list(phys.output_labels).index(name)]
            assert np.max(np.abs(h[j] - ref)) <= 1e-8 * np.max(np.abs(ref)), name


def test_nyquist_of_speed_loop_does_not_warn(box):
    sys = box.statespace(coordinates="split", free_angle=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        response = ct.nyquist_response(sys["theta_m_dot", "M1"])
    assert response.count == 0
    # (the physical form's round-off pole pair near 0 makes python-control warn that the
    # encirclements do not match; with free_angle=True the unobservable angle rho stays
    # in the subsystem and is a closed-loop pole at exactly 0, which python-control
    # reports as on its indentation: use free_angle=False for speed loops)


def test_frequency_band_spans_modes_and_mesh(box):
    w = box.frequency_band()
    f_n = gc.modal_analysis(box).natural_frequencies_hz[1:]
    assert np.all(np.diff(w) > 0)
    assert w[0] == pytest.approx(2 * np.pi * f_n[0] / 10, rel=1e-9)
    assert w[-1] == pytest.approx(2 * np.pi * max(f_n[-1], box.mesh_frequency) * 10, rel=1e-9)
    narrow = box.frequency_band(decades_below=0, decades_above=0, points_per_decade=10)
    assert narrow[0] == pytest.approx(2 * np.pi * f_n[0], rel=1e-9) and len(narrow) < 30
    # a slow box whose mesh frequency is above its modes: the band follows the mesh
    fast = box.replace(input_speed=400.0)  # 7600 Hz mesh, above the 5882 Hz mode
    assert fast.frequency_band()[-1] == pytest.approx(2 * np.pi * 7600 * 10, rel=1e-9)
    with pytest.raises(ValueError, match="decades_below"):
        box.frequency_band(decades_below=-1)


# -- squeeze: python-control's rule for one output ----------------------------------------
@pytest.fixture(scope="module")
def cracked(box):
    # half the centre-line depth here (the shared fixture has the full depth)
    return gc.mesh_stiffness(box.pair, crack=gc.Crack.from_fraction(box.pair, 0.5))


def test_simulate_squeezes_one_output_like_python_control(box, cracked):
    one = gc.simulate(box, cracked, revolutions=0.2, outputs="y1")
    n = one.time.size
    assert one.outputs.shape == (n,)
    assert one.states.shape == (12, n) and one.inputs.shape == (4, n)
    listed = gc.simulate(box, cracked, revolutions=0.2, outputs=["y1"])
    assert listed.outputs.shape == (n,)
    kept = gc.simulate(box, cracked, revolutions=0.2, outputs="y1", squeeze=False)
    assert kept.outputs.shape == (1, n)
    np.testing.assert_array_equal(kept.outputs[0], one.outputs)
    two = gc.simulate(box, cracked, revolutions=0.2, outputs=["y1", "delta"])
    assert two.outputs.shape == (2, n)
    # python-control's own single-output response has the same shape
    sys = box.statespace(coordinates="split")
    ref = ct.initial_response(sys, one.time, output=0)
    assert ref.outputs.shape == one.outputs.shape
    with pytest.raises(ValueError, match="squeeze"):
        gc.simulate(box, cracked, revolutions=0.2, outputs="y1", squeeze="yes")


def test_simulate_batch_squeeze(box, cracked):
    meshes = [gc.mesh_stiffness(box.pair), cracked]
    res = gc.simulate_batch(box, meshes, revolutions=0.2, outputs="y1")
    n = res.time.size
    assert res.outputs.shape == (2, n)
    full = gc.simulate_batch(box, meshes, revolutions=0.2, outputs="y1", squeeze=False)
    assert full.outputs.shape == (1, 2, n)
    assert gc.simulate_batch(box, meshes, revolutions=0.2, outputs=["y1", "y2"]).outputs.shape \
        == (2, 2, n)


# -- peak picking on a plain ct.frd ------------------------------------------------------
def test_peak_picking_on_plain_frd_needs_no_kind():
    f_n, zeta, m = 37.0, 0.03, 2.0  # [Hz], [-], [kg]
    wn = 2 * np.pi * f_n
    sys = ct.tf([1.0 / m], [1.0, 2 * zeta * wn, wn**2])  # receptance of a 1-DOF oscillator
    omega = np.linspace(0.7 * wn, 1.3 * wn, 4001)
    frd = ct.frd(sys, omega)  # a plain FRD: its name says nothing of the kind
    res = gc.peak_picking(frd, band=(0.8 * wn, 1.2 * wn))
    # the receptance peak lies at wn sqrt(1 - 2 zeta^2); the damping is zeta to O(zeta^2)
    assert res.omega_r == pytest.approx(wn * np.sqrt(1 - 2 * zeta**2), rel=1e-5)
    assert res.damping_ratio == pytest.approx(zeta, rel=5e-3)
    assert res.kind is None and np.isnan(res.modal_constant)
    with_kind = gc.peak_picking(frd, band=(0.8 * wn, 1.2 * wn), kind="receptance")
    assert with_kind.modal_constant == pytest.approx(1.0 / m, rel=1e-2)
    assert with_kind.damping_ratio == res.damping_ratio
