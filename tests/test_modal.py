"""Modal analysis: the eigenproblem of the gearbox, checked against its definition."""

import numpy as np
import pytest
import scipy.linalg

import gearctrl as gc

K_MESH = 3.0e8  # [N/m] near the baseline mean


@pytest.fixture(scope="module")
def res(box):
    return gc.modal_analysis(box, K_MESH)


def test_natural_frequencies_solve_the_undamped_eigenproblem(box, res):
    # K phi = w^2 M phi: the undamped natural frequencies are sqrt of the generalised
    # eigenvalues of (K, M), the free rotation giving exactly one zero
    lam = scipy.linalg.eigh(box.stiffness_matrix(K_MESH), box.mass_matrix(), eigvals_only=True)
    expected = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    np.testing.assert_allclose(np.sort(res.natural_frequencies_hz), np.sort(expected),
                               rtol=1e-8, atol=1e-4)
    assert res.natural_frequencies_hz[0] == pytest.approx(0.0, abs=1e-6)


def test_mode_shapes_are_mass_orthogonal(box, res):
    phi = res.mode_shapes
    gram = phi.T @ box.mass_matrix() @ phi
    off = gram - np.diag(np.diag(gram))
    assert np.abs(off).max() < 1e-8 * np.abs(np.diag(gram)).max()


def test_rigid_mode_is_the_free_rotation(box, res):
    shape = res.mode_shapes[:, 0]
    rigid = box.rigid_body_mode
    cos = abs(shape @ rigid) / (np.linalg.norm(shape) * np.linalg.norm(rigid))
    assert cos == pytest.approx(1.0, abs=1e-9)


def test_a_stiffer_mesh_raises_the_mesh_mode_only(box):
    # the mesh spring acts along g; the highest mode is the one that stretches it, so
    # doubling k raises that mode by ~40 % and moves the lowest elastic (coupling) mode
    # by well under 1 %
    soft = gc.modal_analysis(box, K_MESH).natural_frequencies_hz
    stiff = gc.modal_analysis(box, 2 * K_MESH).natural_frequencies_hz
    assert stiff[-1] > 1.3 * soft[-1]
    assert stiff[1] == pytest.approx(soft[1], rel=1e-2)
    assert np.all(stiff >= soft - 1e-9)  # stiffening never lowers a frequency (Rayleigh)


def test_receptance_at_low_frequency_is_the_static_compliance(box):
    # far below the first elastic mode (346 Hz) the F1 -> y1 receptance is quasi-static:
    # a positive compliance (the bearing yields along the force), flat in frequency,
    # of the order of 1 / k_bearing
    w = 2 * np.pi * np.array([1.0, 2.0])
    h = np.asarray(gc.frf(box, w, input="F1", output="y1", k_mesh=K_MESH).frdata).ravel()
    assert np.all(h.real > 0)
    assert abs(h[0]) == pytest.approx(abs(h[1]), rel=2e-3)
    assert 0.3 < abs(h[0]) * box.bearing_stiffness_pinion < 3.0
