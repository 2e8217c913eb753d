"""Fixtures shared across the tests: the baseline gearbox, its mesh with a through-depth
pinion crack, and one quick reproduction for all the report tests."""

import os

# one BLAS thread per test worker: pytest-xdist already runs a worker on every core, and
# threads on top of them only contend (read by numpy when a worker imports it)
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402

import gearctrl as gc  # noqa: E402


@pytest.fixture(scope="module")
def box():
    """The baseline gearbox."""
    return gc.baseline()


@pytest.fixture(scope="module")
def cracked(box):
    """The baseline's mesh with a crack at the full centre-line depth (test_ltv and
    test_control_fit override it with half that depth)."""
    return gc.mesh_stiffness(box.pair, crack=gc.Crack.from_fraction(box.pair, 1.0))


@pytest.fixture(scope="module")
def fine_smooth_curve(box):
    """The baseline's mean and first five mesh harmonics in 16384 samples: a smooth
    curve that bends a little at every sample, every 2 us at 30 Hz (a finely sampled FE
    or measured curve)."""
    import numpy as np

    n, n1 = 16384, box.pair.n_pinion
    coarse = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    spectrum = np.fft.rfft(gc.mesh_stiffness(box.pair)(coarse))
    kept = np.zeros(n // 2 + 1, complex)
    kept[: 5 * n1 + 1 : n1] = spectrum[: 5 * n1 + 1 : n1] * (n / coarse.size)
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return gc.MeshStiffness.from_samples(a, np.fft.irfft(kept, n), n_pinion=n1)


@pytest.fixture(scope="session")
def quick_reproduction(tmp_path_factory):
    """One ``reproduce(quick=True)`` run, shared by every report test: its folder and
    the paths it returned."""
    from gearctrl.report import reproduce

    out = tmp_path_factory.mktemp("quick_report")
    return out, reproduce(out, quick=True, progress=False)


@pytest.fixture(scope="session")
def quick_report(quick_reproduction):
    """The folder of the shared quick reproduction."""
    return quick_reproduction[0]


@pytest.fixture(autouse=True)
def _fresh_step_choices():
    """Every test starts from the step rule: a substep the step check chose for a record
    in an earlier test (kept to save later records their rerun) would change what a
    test's message says."""
    from gearctrl.simulation import simulator

    simulator._CHOSEN.clear()
    yield
