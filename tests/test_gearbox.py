"""The 6-DOF gearbox: matrices, StateSpace, modal analysis and FRFs."""

import control as ct
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

import gearctrl as gc

K_MESH = 8.9e8  # [N/m] a typical mean mesh stiffness of the baseline pair


@pytest.fixture(scope="module")
def light_box(box):
    """The baseline with light damping, so that every elastic mode oscillates."""
    return box.replace(
        bearing_damping_pinion=50.0,
        bearing_damping_gear=50.0,
        coupling_damping_input=0.5,
        coupling_damping_output=0.5,
    )


def test_matrices_follow_the_mesh_deflection(box):
    g = box.mesh_direction
    r1, r2 = box.pair.base_radius_pinion, box.pair.base_radius_gear
    np.testing.assert_array_equal(g, [-1, 1, r1, -r2, 0, 0])
    K, C = box.stiffness_matrix(K_MESH), box.damping_matrix(K_MESH)
    assert np.allclose(K, K.T) and np.allclose(C, C.T)
    # the paper's stiffness row 1 (k_t + k1, -k_t, -k_t R_b1, k_t R_b2, 0, 0)
    np.testing.assert_allclose(
        K[0], [K_MESH + 6.56e7, -K_MESH, -K_MESH * r1, K_MESH * r2, 0, 0], rtol=1e-14
    )
    # damping: same structure with c_t = mu k_t
    ct_ = box.mesh_damping_factor * K_MESH
    np.testing.assert_allclose(C[3], [ct_ * r2, -ct_ * r2, -ct_ * r1 * r2,
                                      ct_ * r2**2 + 5e5, 0, -5e5], rtol=1e-14)
    # the free rotation is a null vector of K and C
    r = box.rigid_body_mode
    assert np.allclose(K @ r, 0, atol=1e-6) and np.allclose(C @ r, 0, atol=1e-9)


def test_natural_frequencies_equal_eigh(box):
    res = gc.modal_analysis(box, K_MESH)
    w2 = scipy.linalg.eigh(box.stiffness_matrix(K_MESH), box.mass_matrix(), eigvals_only=True)
    ref = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    assert res.natural_frequencies_hz[0] == 0.0
    np.testing.assert_allclose(res.natural_frequencies_hz[1:], ref[1:], rtol=1e-10)
    assert ref[0] < 1e-3 * ref[1]  # eigh's round-off value of the free rotation
    # mass-normalised shapes diagonalise K
    phi, M, K = res.mode_shapes, box.mass_matrix(), box.stiffness_matrix(K_MESH)
    np.testing.assert_allclose(phi.T @ M @ phi, np.eye(6), atol=1e-10)
    np.testing.assert_allclose(
        phi.T @ K @ phi, np.diag(res.natural_frequencies**2), rtol=1e-9, atol=1e-3
    )


def test_damping_agrees_with_control_damp(light_box):
    res = gc.modal_analysis(light_box, K_MESH)
    assert res.oscillatory[1:].all()
    wn, zeta, _ = ct.damp(light_box.statespace(K_MESH), doprint=False)
    keep = wn > 1.0  # ct.damp sees the double zero of the free rotation as round-off
    order = np.argsort(wn[keep])
    np.testing.assert_allclose(np.sort(wn[keep])[::2], 2 * np.pi * res.pole_frequencies_hz[1:],
                               rtol=1e-7)
    np.testing.assert_allclose(zeta[keep][order][::2], res.damping_ratios[1:], rtol=1e-6)
    # light damping: damped and undamped frequencies are close
    np.testing.assert_allclose(res.pole_frequencies_hz, res.natural_frequencies_hz, rtol=0.01)


def test_printed_damping_poles_match_control(box):
    res = gc.modal_analysis(box, K_MESH)
    poles = np.sort_complex(res.poles[1:].ravel())
    ref = ct.poles(box.statespace(K_MESH))
    # drop the double zero of the free rotation: round-off splits it into a real pair
    # whose size depends on the LAPACK build (+-1e-3 on one, +-0.0101 on another, next
    # to the slow twist mode's -0.088), so the two smallest go, not those below a bound
    ref = np.sort_complex(ref[np.argsort(np.abs(ref))[2:]])
    np.testing.assert_allclose(poles, ref, rtol=1e-6)
    # the printed bearing and coupling damping leave several modes overdamped
    assert (res.damping_ratios[1:] > 1).sum() >= 3


def test_statespace_signals(box):
    sys = box.statespace(K_MESH)
    assert sys.state_labels == list(gc.STATE_NAMES)
    assert sys.input_labels == ["M1", "M2", "F1", "F2"]
    assert sys.output_labels[:6] == list(gc.DOF_NAMES)
    assert "y1_ddot" in sys.output_labels and sys.output_labels[-1] == "delta"


def test_acceleration_outputs_have_feedthrough(box):
    sys = box.statespace(K_MESH)
    d = sys.D[sys.output_labels.index("y1_ddot"), sys.input_labels.index("F1")]
    assert d == pytest.approx(1 / box.pinion_mass)
    # acceleration output = d/dt of the velocity output
    w = np.array([3e3, 2e4])
    v = ct.frequency_response(sys["y1_dot", "F1"], w).complex.ravel()
    a = ct.frequency_response(sys["y1_ddot", "F1"], w).complex.ravel()
    np.testing.assert_allclose(a, 1j * w * v, rtol=1e-9)


def _direct(box, w, i_in, i_out):
    M, K, C = box.mass_matrix(), box.stiffness_matrix(K_MESH), box.damping_matrix(K_MESH)
    return np.array(
        [np.linalg.inv(K - wk**2 * M + 1j * wk * C)[i_out, i_in] for wk in w]
    )


@pytest.mark.parametrize("source", ["gearbox", "statespace"])
def test_frf_equals_dynamic_stiffness_inverse(box, source):
    w = np.geomspace(10.0, 2e5, 60)
    sys = box if source == "gearbox" else box.statespace(K_MESH)
    kw = dict(k_mesh=K_MESH) if source == "gearbox" else {}
    H = gc.frf(sys, w, input="F1", output="y1", **kw).complex.ravel()
    # the 12-state first-order route loses a little to conditioning (|A| ~ 1e9 1/s)
    rtol = 1e-10 if source == "gearbox" else 1e-9
    np.testing.assert_allclose(H, _direct(box, w, 0, 0), rtol=rtol)
    Hv = gc.frf(sys, w, input="F1", output="y1", kind="mobility", **kw).complex.ravel()
    Ha = gc.frf(sys, w, input="F1", output="y1", kind="accelerance", **kw).complex.ravel()
    np.testing.assert_allclose(Hv, 1j * w * H, rtol=1e-12)
    np.testing.assert_allclose(Ha, -(w**2) * H, rtol=1e-12)


def test_frf_reciprocity(box):
    w = np.geomspace(10.0, 2e5, 40)
    h12 = gc.frf(box, w, input="F2", output="y1", k_mesh=K_MESH).complex.ravel()
    h21 = gc.frf(box, w, input="F1", output="y2", k_mesh=K_MESH).complex.ravel()
    # below ~100 rad/s the free rotation dominates and the cross terms cancel to 1e-14 m/N
    np.testing.assert_allclose(h12, h21, rtol=1e-8, atol=1e-9 * np.abs(h21).max())
    # force in, rotation out against torque in, displacement out
    sys = box.statespace(K_MESH)
    hm = ct.frequency_response(sys["theta_m", "F1"], w).complex.ravel()
    hy = ct.frequency_response(sys["y1", "M1"], w).complex.ravel()
    np.testing.assert_allclose(hm, hy, rtol=1e-8, atol=1e-9 * np.abs(hy).max())


def test_frf_bad_input(box):
    w = np.array([1.0, 2.0])
    with pytest.raises(ValueError, match="unknown output 'y3'; allowed: y1, y2"):
        gc.frf(box, w, output="y3", k_mesh=K_MESH)
    with pytest.raises(ValueError, match="unknown input 'F3'"):
        gc.frf(box, w, input="F3", k_mesh=K_MESH)
    with pytest.raises(ValueError, match="unknown kind 'inertance'"):
        gc.frf(box, w, kind="inertance", k_mesh=K_MESH)
    with pytest.raises(ValueError, match="strictly increasing"):
        gc.frf(box, [2.0, 1.0], k_mesh=K_MESH)
    with pytest.raises(ValueError, match="must be finite and > 0 rad/s: the free rotation"):
        gc.frf(box, [0.0, 1.0], k_mesh=K_MESH)
    with pytest.raises(ValueError, match="NaN or inf"):
        gc.frf(box, [1.0, np.nan], k_mesh=K_MESH)
    with pytest.raises(TypeError, match="Gearbox or a control.LTI"):
        gc.frf("box", w)


def test_paper_printed_reproduces_table3_in_rad_per_s():
    box = gc.paper_printed()
    # Table 3 prints 4772.276 and 8267.110 "Hz"; they are rad/s, sqrt(k2/m2) and sqrt(k1/m1)
    w = gc.modal_analysis(box, K_MESH).natural_frequencies
    assert np.any(np.isclose(w, 4772.6, atol=0.5))
    assert np.any(np.isclose(w, 8266.4, atol=0.5))
    assert w[-1] > 1e6  # the multi-MHz mesh mode of a 93.5 m pinion
    assert not box.is_balanced
    assert box.balanced_load_torque == pytest.approx(11.9 * 48 / 19)


def test_balanced_torque_step_settles_at_static_deflection(box):
    sys = box.statespace(K_MESH)
    # the printed coupling damping leaves a slow twist mode (pole -0.088 1/s): wait 300 s
    t = np.linspace(0.0, 300.0, 3001)
    u = np.zeros((4, t.size))
    u[0] = box.motor_torque
    u[1] = box.resolved_load_torque
    resp = ct.forced_response(sys, t, u)
    delta = resp.outputs[sys.output_labels.index("delta")]
    expected = box.motor_torque / (box.pair.base_radius_pinion * K_MESH)
    assert delta[-1] == pytest.approx(expected, rel=1e-6)
    # no drift: every velocity has died out, the drive train does not spin up
    vel = resp.outputs[6:12]
    # (what is left, ~1e-8 rad/s, is round-off acting on the free rotation; a 1 % torque
    # imbalance would spin the drive train up by ~2000 rad/s in this time)
    assert np.all(np.abs(vel[:, -1]) < 1e-6)


def test_statespace_plugs_into_interconnect_and_feedback(box):
    sys = box.statespace(K_MESH)
    # a proportional speed controller on the motor: M1 = -kp * theta_m_dot
    ctrl = ct.ss([], [], [], [[-0.5]], inputs=["theta_m_dot"], outputs=["M1"], name="ctrl")
    loop = ct.interconnect(
        [sys, ctrl], inplist=["M2", "F1", "F2"], outlist=["y1", "theta_m_dot"],
        check_unused=False,
    )
    assert loop.nstates == 12
    assert np.all(ct.poles(loop).real <= 1e-6 * np.abs(ct.poles(loop)).max())
    fb = ct.feedback(sys["theta_m_dot", "M1"], 0.5)
    assert fb.nstates == 12


def test_scaled_configurations(box):
    cfg = gc.configuration(40, 60, input_speed=50.0)
    assert cfg.mesh_frequency == 2000.0
    assert cfg.gear_inertia == pytest.approx(box.gear_inertia * (60 / 48) ** 4)
    assert cfg.pair.module == box.pair.module and cfg.pair.face_width == box.pair.face_width
    assert cfg.is_balanced


@pytest.mark.parametrize(
    ("field", "value", "exc", "match"),
    [
        ("pinion_mass", -1.0, ValueError, "pinion_mass must be > 0, got -1.0"),
        ("gear_inertia", float("inf"), ValueError, "gear_inertia must be finite"),
        ("bearing_stiffness_gear", 0.0, ValueError, "bearing_stiffness_gear must be > 0"),
        ("coupling_damping_input", -5.0, ValueError, "coupling_damping_input must be >= 0"),
        ("input_speed", "30", TypeError, "input_speed must be a real number"),
        ("mass", 1.0, TypeError, r"unknown Gearbox field\(s\) \['mass'\]"),
    ],
)
def test_bad_gearbox_values(box, field, value, exc, match):
    with pytest.raises(exc, match=match):
        box.replace(**{field: value})


def test_bad_mesh_stiffness(box):
    with pytest.raises(ValueError, match="k_mesh must be > 0"):
        box.statespace(-1.0)


@settings(max_examples=30, deadline=None)
@given(
    n1=st.integers(18, 60),
    ratio=st.floats(1.0, 4.0),
    k_mesh=st.floats(1e7, 5e9),
    scale=st.floats(0.2, 5.0),
)
def test_random_gearboxes_have_one_free_mode(n1, ratio, k_mesh, scale):
    n2 = int(round(n1 * ratio))
    box = gc.baseline().replace(pinion_mass=0.96 * scale, motor_inertia=0.0021 / scale)
    box = box.scaled(n1, n2)
    M, K = box.mass_matrix(), box.stiffness_matrix(k_mesh)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    lam = np.linalg.eigvalsh(K)
    assert lam.min() > -1e-9 * lam.max()  # positive semi-definite
    assert np.sum(lam < 1e-9 * lam.max()) == 1  # exactly one zero mode
    res = gc.modal_analysis(box, k_mesh)
    assert res.natural_frequencies_hz[0] == 0.0 and np.all(res.natural_frequencies_hz[1:] > 0)
