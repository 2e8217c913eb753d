"""Bad and extreme inputs: each raises naming the field, the value and what is allowed,
or gives the correct result (issue 13). One section per class of defect."""

import os
import pathlib
import pickle

import numpy as np
import pytest

import gearctrl as gc
from gearctrl.cli import main
from gearctrl.datasets import load_dataset, simulate_dataset
from gearctrl.indicators import kurtosis, rms
from gearctrl.mesh import Crack, MeshStiffness
from gearctrl.report import basis, document, paper
from gearctrl.signals import add_noise
from gearctrl.simulation import GearboxLTV, ParametricInstabilityWarning
from gearctrl.stability import floquet, speed_sweep

BOX = gc.baseline()
MESH = gc.mesh_stiffness(BOX.pair)


def _light(box):
    """Damping ratios of 0.1-0.6 %: the principal tongue of the mesh mode opens."""
    return box.replace(bearing_damping_pinion=100.0, bearing_damping_gear=100.0,
                       coupling_damping_input=0.05, coupling_damping_output=0.05,
                       mesh_damping_factor=5e-8)


# =====================================================================================
# Silent wrong results
# =====================================================================================
# -- sampling: a rate that is not a multiple of the tooth count -------------------------
@pytest.mark.parametrize("points", [2048, 2061])
def test_study_refuses_a_rate_that_is_not_a_multiple_of_the_tooth_count(points):
    with pytest.raises(ValueError, match=r"points_per_revolution must be a multiple of the "
                       rf"pinion tooth count 20 .*got {points}.*nearest valid values are"):
        gc.run_study([gc.configuration(20, 30)], crack_depths=[0.0], snr_db=[10.0],
                     indicators=["rms"], realizations=1, revolutions=1, progress=False,
                     points_per_revolution=points)


def test_the_rule_covers_every_configuration_and_datasets():
    # 2060 suits the 20-tooth pinion but not the 19-tooth one: lcm 380
    with pytest.raises(ValueError, match=r"every pinion tooth count \[19, 20\] "
                       r"\(multiples of 380\).*got 2060.*1900 and 2280"):
        gc.run_study([gc.configuration(20, 30), BOX], crack_depths=[0.0], snr_db=[10.0],
                     indicators=["rms"], realizations=1, revolutions=1, progress=False,
                     points_per_revolution=2060)
    with pytest.raises(ValueError, match=r"tooth count 19 .*got 2048.*2033 and 2052"):
        simulate_dataset([BOX], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng=0,
                         revolutions=1, points_per_revolution=2048)


def test_a_valid_rate_leaves_the_healthy_residual_empty():
    res = gc.run_study([gc.configuration(20, 30)], crack_depths=[0.0, 2e-3], snr_db=[30.0],
                       indicators=["rms"], realizations=1, revolutions=1, progress=False,
                       points_per_revolution=2080)
    clean = {r[2]: r[5] for r in res.clean}
    assert clean[0.0] < 1e-3 * clean[2e-3]


# -- a mesh of another pair with the same pinion tooth count ----------------------------
OTHER = gc.GearPair.from_diametral_pitch(8, 19, 30, face_width=0.016)


@pytest.mark.parametrize("call", [
    lambda m: gc.simulate(BOX, m, revolutions=1),
    lambda m: floquet(BOX, m),
    lambda m: speed_sweep(BOX, m, [30.0], quantities=["rms_delta"]),
    lambda m: BOX.ltv(m),
    lambda m: GearboxLTV(BOX, m),
])
def test_a_mesh_of_another_pair_is_refused(call):
    mesh = gc.mesh_stiffness(OTHER)
    assert mesh.n_pinion == BOX.pair.n_pinion
    with pytest.raises(ValueError, match=r"mesh was computed for the pair 19/30 .* but the "
                       r"gearbox has the pair 19/48"):
        call(mesh)


def test_input_output_response_refuses_a_mesh_of_another_pair():
    import control as ct

    with pytest.raises(ValueError, match="computed for the pair 19/30"):
        gc.input_output_response(ct.interconnect([BOX.ltv(gc.mesh_stiffness(OTHER))],
                                                 inplist=["M1"], outlist=["y1"]),
                                 np.linspace(0, 1e-3, 11), 0.0)


def test_a_mesh_knows_its_pair_and_still_pickles_and_hashes():
    assert MESH.pair == BOX.pair
    back = pickle.loads(pickle.dumps(MESH))
    assert back.pair == BOX.pair and np.array_equal(back.stiffness, MESH.stiffness)
    assert MESH == MESH and len({MESH, back}) == 2  # identity equality, as before


def test_a_from_samples_curve_without_a_pair_is_the_callers_word():
    other = gc.mesh_stiffness(OTHER)
    curve = MeshStiffness.from_samples(other.angle, other.stiffness, n_pinion=19,
                                       breakpoints=other.breakpoints)
    assert curve.pair is None
    gc.simulate(BOX, curve, revolutions=0.1, outputs="delta")  # accepted: documented
    tagged = MeshStiffness.from_samples(other.angle, other.stiffness, n_pinion=19,
                                        breakpoints=other.breakpoints, pair=OTHER)
    with pytest.raises(ValueError, match="pair 19/30"):
        gc.simulate(BOX, tagged, revolutions=0.1)
    with pytest.raises(ValueError, match="pair has a 19-tooth pinion but the curve has "
                       "n_pinion=20"):
        MeshStiffness.from_samples(other.angle, other.stiffness, n_pinion=20, pair=OTHER)
    with pytest.raises(TypeError, match="pair must be a GearPair or None, got '19/30'"):
        MeshStiffness.from_samples(other.angle, other.stiffness, n_pinion=19, pair="19/30")


# -- complex input ----------------------------------------------------------------------
def test_complex_input_is_refused_everywhere():
    w = 2 * np.pi * np.array([100.0, 200.0])
    with pytest.raises(TypeError, match="omega must be real, got a complex value"):
        gc.frf(BOX, w + 1j)
    with pytest.raises(TypeError, match="angle must be real, got a complex value"):
        MESH(0.1 + 0.5j)
    with pytest.raises(TypeError, match="stiffness must be real, got a complex value"):
        MeshStiffness.from_samples(MESH.angle, MESH.stiffness + 0j, n_pinion=19)
    with pytest.raises(TypeError, match="x must be real"):
        rms(np.ones(4) + 1j)
    with pytest.raises(TypeError, match="snr_db must be real"):
        add_noise(np.sin(np.arange(8.0)), 10 + 1j, rng=0)
    with pytest.raises(TypeError, match=r"depth must be a real number, got \(0.001\+1j\)"):
        Crack(1e-3 + 1j)


# -- overflow -----------------------------------------------------------------------------
def test_snr_outside_its_range_is_refused():
    x = np.sin(np.arange(64.0))
    for snr in (-4000.0, 400.0):
        with pytest.raises(ValueError, match=r"snr_db must lie in \[-100, 300\] dB, got "
                           f"{snr:g}"):
            add_noise(x, snr, rng=0)
    assert np.all(np.isfinite(add_noise(x, -100.0, rng=0)))


def test_huge_signals_do_not_overflow():
    x = np.sin(np.arange(1000.0))
    y = add_noise(1e200 * x, 10.0, rng=1)
    assert np.all(np.isfinite(y))
    # the SNR is the requested one, and the noise is the one of the unscaled signal
    ref = add_noise(x, 10.0, rng=1)
    np.testing.assert_allclose(y / 1e200, ref, rtol=1e-12)
    assert float(rms(np.full(10, 1e200))) == pytest.approx(1e200, rel=1e-15)
    k = float(kurtosis([1e100, -1e100, 3e100, 0.0]))
    assert k == pytest.approx(float(kurtosis([1.0, -1.0, 3.0, 0.0])), rel=1e-14)
    assert float(rms(np.full(10, 1e-200))) == pytest.approx(1e-200, rel=1e-15)


def test_scaling_keeps_every_bit_of_ordinary_signals():
    x = np.random.default_rng(3).standard_normal(257)
    assert float(rms(x)) == float(np.sqrt(np.mean(x**2)))
    c = x - x.mean()
    # the fourth power as the moments take it, by squaring the square
    assert float(kurtosis(x)) == float(np.mean((c**2) ** 2) / np.mean(c**2) ** 2)


# -- parametric instability ---------------------------------------------------------------
def test_an_unstable_transient_names_the_cause_and_the_multiplier():
    box = _light(BOX).replace(input_speed=600.0)
    mesh = gc.mesh_stiffness(box.pair)
    mu = floquet(box, mesh).max_multiplier
    assert mu > 30  # the principal tongue of the mesh mode
    with pytest.warns(ParametricInstabilityWarning,
                      match=rf"parametric instability at this speed \(600 Hz\).*modulus "
                            rf"{mu:.4g}"):
        res = gc.simulate(box, mesh, revolutions=50, fs=2e5, outputs="delta",
                          steady_state=False)
    assert np.all(np.isfinite(res.outputs))
    with pytest.raises(ValueError, match="overflows: parametric instability at this speed"):
        gc.simulate(box, mesh, revolutions=600, fs=2e5, outputs="delta", steady_state=False)
    with pytest.raises(ValueError, match=r"parametric instability at this speed, the largest "
                       r"Floquet multiplier has modulus 36\.\d+ > 1"):
        gc.simulate(box, mesh, revolutions=1, fs=2e5, outputs="delta")


def test_a_stable_transient_does_not_warn():
    box = _light(BOX).replace(input_speed=560.0)
    gc.simulate(box, gc.mesh_stiffness(box.pair), revolutions=5, fs=2e5, outputs="delta",
                steady_state=False)  # a warning would be an error here


# -- geometries the default resolution did not cover --------------------------------------
def test_many_teeth_work_with_the_defaults():
    box = gc.configuration(150, 300)
    assert box.statespace().nstates == 12
    assert gc.modal_analysis(box).natural_frequencies_hz[-1] > 0
    assert gc.mesh_stiffness(box.pair).angle.size == 5136
    res = gc.run_study([box], crack_depths=[0.0], snr_db=[20.0], indicators=["rms"],
                       realizations=1, revolutions=1, progress=False)
    assert res.n_computed == 1 and np.isfinite(res.clean[0][-1])


def test_a_contact_ratio_near_one_works_with_the_defaults():
    pair = gc.GearPair(19, 48, module=3.175e-3, face_width=0.016, pressure_angle=28.0,
                       addendum_coefficient=0.7031)
    assert 1.001 < pair.contact_ratio < 1.002
    mesh = gc.mesh_stiffness(pair)
    # 3 samples in each 0.0015-period double-contact phase
    assert mesh.angle.size == 38192
    finer = gc.mesh_stiffness(pair, n_points=4 * 38192)
    assert mesh.mean == pytest.approx(finer.mean, rel=1e-6)
    box = BOX.replace(pair=pair)
    H = gc.frf(box, 2 * np.pi * np.array([100.0, 1000.0]), input="F1", output="y1")
    assert np.all(np.isfinite(H.complex))
    assert box.reference_mesh_stiffness == pytest.approx(mesh.mean)


# =====================================================================================
# Unclear errors
# =====================================================================================
def test_a_wrong_pair_or_crack_type_is_named():
    with pytest.raises(TypeError, match=r"pair must be a GearPair, got '19/48' \(str\)"):
        Crack.centre_line_depth("19/48")
    with pytest.raises(TypeError, match=r"pair must be a GearPair, got \(19, 48\)"):
        gc.mesh_stiffness((19, 48))
    with pytest.raises(TypeError, match=r"crack must be a Crack or None, got 0.002 \(float\)"):
        gc.mesh_stiffness(BOX.pair, crack=2e-3)
    with pytest.raises(TypeError, match="pair must be a GearPair"):
        BOX.replace(pair="19/48")


@pytest.mark.parametrize("call, field", [
    (lambda v: gc.frf(BOX, v), "omega"),
    (lambda v: MESH(v), "angle"),
    (lambda v: rms(v), "x"),
    (lambda v: gc.run_study([BOX], crack_depths=v, snr_db=[1.0], progress=False),
     "crack_depths"),
    (lambda v: speed_sweep(BOX, MESH, v), "speeds"),
])
def test_a_ragged_list_is_named(call, field):
    with pytest.raises(ValueError, match=rf"{field} must be a rectangular array of numbers, "
                       "got a ragged sequence"):
        call([[1.0, 2.0], [3.0]])


def test_load_dataset_on_a_non_dataset_file(tmp_path):
    (tmp_path / "a.txt").write_text("not a dataset")
    np.save(tmp_path / "b.npy", np.zeros(3))
    np.savez(tmp_path / "c.npz", x=np.zeros(3))
    (tmp_path / "d.npz").write_bytes(b"PK\x03\x04truncated")
    for name in ("a.txt", "b.npy", "c.npz", "d.npz"):
        with pytest.raises(ValueError, match=rf"{name}' is not a gearctrl dataset"):
            load_dataset(tmp_path / name)
    with pytest.raises(ValueError, match="is not a gearctrl dataset"):
        load_dataset(tmp_path)  # a directory


def test_no_message_advises_an_option_the_caller_cannot_pass():
    # an undamped gearbox: the steady state does not exist; the advice names simulate
    box = BOX.replace(bearing_damping_pinion=0.0, bearing_damping_gear=0.0,
                      coupling_damping_input=0.0, coupling_damping_output=0.0,
                      mesh_damping_factor=0.0)
    with pytest.raises(ValueError, match=r"lies on the unit circle .* no damping.*"
                       r"gearctrl.simulate\(\.\.\., steady_state=False\)") as exc:
        gc.run_study([box], crack_depths=[0.0], snr_db=[10.0], indicators=["rms"],
                     realizations=1, revolutions=1, progress=False)
    assert "is the gearbox undamped?" not in str(exc.value)
    # a window too short for the study names run_study's own option, a valid value
    with pytest.raises(ValueError, match=r"use at least points_per_revolution=(\d+)") as exc:
        gc.run_study([BOX], crack_depths=[0.0], snr_db=[10.0], indicators=["rms"],
                     realizations=1, revolutions=1, progress=False,
                     points_per_revolution=76, cycles=1.0)
    import re

    n = int(re.search(r"points_per_revolution=(\d+)", str(exc.value)).group(1))
    assert n % 19 == 0


# =====================================================================================
# Crack geometry
# =====================================================================================
def test_a_crack_that_does_not_fit_the_tooth_is_refused_at_every_entry_point():
    crack = Crack(0.3)  # 0.3 m: a slip for 0.3 mm on a 33 mm pinion
    with pytest.raises(ValueError, match=r"crack depth 0.3 m breaks the tooth.*\[0, 0.00545"):
        gc.mesh_stiffness(BOX.pair, crack=crack)
    with pytest.raises(ValueError, match="crack depth 0.3 m breaks the tooth"):
        gc.run_study([BOX], crack_depths=[0.0, 0.3], snr_db=[10.0], progress=False)
    with pytest.raises(ValueError, match="crack depth 0.3 m breaks the tooth"):
        simulate_dataset([BOX], crack_depths=[0.3], snr_db=[10.0], realizations=1, rng=0)


@pytest.mark.parametrize("angle", [120.0, 0.0, -5.0, 90.0])
def test_a_crack_angle_outside_its_range_is_refused(angle):
    match = rf"crack_angle must lie in \[1.6, 90\) deg .*got {angle!r}"
    with pytest.raises(ValueError, match=match):
        # healthy only: no Crack is built, the angle is checked all the same
        gc.run_study([BOX], crack_depths=[0.0], snr_db=[10.0], crack_angle=angle,
                     progress=False)
    with pytest.raises(ValueError, match=match):
        simulate_dataset([BOX], crack_depths=[0.0], snr_db=[10.0], crack_angle=angle,
                         realizations=1, rng=0)
    with pytest.raises(ValueError, match=r"angle must lie in \[1.6, 90\) deg"):
        Crack(1e-3, angle=angle)


def test_a_crack_angle_in_radians_gets_the_unit_hint():
    with pytest.raises(ValueError, match=r"degrees, not radians \(0.785 rad = 45 deg\)"):
        Crack(1e-3, angle=0.785)
    with pytest.raises(ValueError, match="degrees, not radians"):
        Crack.centre_line_depth(BOX.pair, angle=np.pi / 4)
    assert Crack(1e-3, angle=1.6).angle == 1.6


# =====================================================================================
# reproduce
# =====================================================================================
def test_atomic_write_replaces_whole_files_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "report.html"
    path.write_text("stale quick output")
    path.chmod(0o444)  # a read-only stale file is replaced, not left mixed in
    document.atomic_write(path, "new")
    assert path.read_text() == "new"
    document.atomic_write(tmp_path / "fig.png", b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.png", "report.html"]


def test_atomic_write_interrupted_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "table.csv"
    path.write_text("old")

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(document.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        document.atomic_write(path, "new")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]


def _no_work(monkeypatch):
    """Every section of the report raises: reaching one means work was started."""
    calls = []

    def section(*args, **kwargs):
        calls.append(1)
        raise AssertionError("a section ran")

    monkeypatch.setattr(paper, "SECTIONS", (section,))
    return calls


def test_reproduce_into_an_unwritable_folder_fails_before_any_work(tmp_path, monkeypatch,
                                                                   capsys):
    calls = _no_work(monkeypatch)
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    # a folder that cannot be created (its parent is a file) ...
    assert main(["reproduce", "--quick", "--out", str(blocker / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot write to the output folder" in err[0]
    # ... and one that exists but refuses files (read-only; simulated, as root ignores
    # permissions)
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(document.tempfile, "mkstemp", refuse)
    assert main(["reproduce", "--out", str(ro)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"gearctrl reproduce: error: cannot write to the output folder "
                   f"{str(ro)!r} (Permission denied); choose another with --out"]
    with pytest.raises(PermissionError, match="cannot write to the output folder"):
        paper.reproduce(ro)
    assert calls == []


def test_ctrl_c_prints_one_line_and_exits_130(tmp_path, monkeypatch, capsys):
    def interrupted(doc, *, quick, png):
        raise KeyboardInterrupt

    monkeypatch.setattr(paper, "SECTIONS", (interrupted,))
    assert main(["reproduce", "--quick", "--out", str(tmp_path)]) == 130
    captured = capsys.readouterr()
    # besides the "[i/n] section" progress lines, one line says what happened
    lines = [ln for ln in captured.err.strip().splitlines() if not ln.startswith("[")]
    assert lines == [f"gearctrl reproduce: interrupted; finished cases are kept in "
                     f"{tmp_path / 'studies.sqlite'}, rerun to resume"]
    assert "Traceback" not in captured.err + captured.out


def test_reproduce_keeps_a_store_a_manifest_and_no_stale_files(tmp_path, monkeypatch):
    def tiny(doc, *, quick, png):
        doc.heading("one")
        doc.table(document.Table("t1", ("a",), (("1",),)))

    def tiny_indicators(doc, *, quick, executor=None, png, progress=True, store=None):
        # the studies get the store in the output folder
        assert pathlib.Path(store) == tmp_path / "studies.sqlite"
        doc.table(document.Table("t2" if quick else "t3", ("b",), (("2",),)))

    def tiny_faults(doc, *, quick, executor=None, png, progress=True, store=None):
        # the fault study shares that store (the cases of Tables 5-6)
        assert pathlib.Path(store) == tmp_path / "studies.sqlite"
        doc.heading("faults")

    import gearctrl.report.crack_model_section as cms
    import gearctrl.report.fault_section as fs
    import gearctrl.report.study_section as ss

    monkeypatch.setattr(paper, "SECTIONS", (tiny,))
    monkeypatch.setattr(ss, "section_indicators", tiny_indicators)
    monkeypatch.setattr(fs, "section_faults", tiny_faults)
    monkeypatch.setattr(cms, "section_crack_model", tiny_faults)
    paper.reproduce(tmp_path, quick=False)
    assert (tmp_path / "t3.csv").exists()
    paper.reproduce(tmp_path, quick=True)
    import json

    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["mode"] == "quick" and manifest["mesh_model"] == "tian"
    assert manifest["files"] == ["report.html", "report.md", "t1.csv", "t2.csv"]
    # the default run's own table is gone: the folder holds one mode's output only
    assert not (tmp_path / "t3.csv").exists()
    assert "Run mode: quick" in (tmp_path / "report.md").read_text()
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


# =====================================================================================
# The report keeps the paper's tooth model (issue 14)
# =====================================================================================
def test_the_report_uses_and_states_the_papers_tooth_model():
    assert basis.PAPER_MESH_MODEL == "tian"
    assert basis.MESH_MODEL_NOTE == (
        "mesh stiffness: potential-energy model 'tian' (cantilever from the base circle, "
        "as the paper), Sainsot foundation")
    box = basis.paper_box()
    assert box.mesh_model == "tian"
    tian = gc.mesh_stiffness(box.pair, model="tian").mean
    assert box.reference_mesh_stiffness == tian
    assert BOX.reference_mesh_stiffness == gc.mesh_stiffness(BOX.pair).mean != tian
    # the studies of the report build their meshes with it
    from gearctrl.study import Case

    assert Case(box, Crack(1e-3)).mesh_stiffness().model == "tian"
    assert Case(BOX).mesh_stiffness().model == "improved"


def test_gearbox_mesh_model_is_checked_and_keys_the_case():
    from gearctrl.gearbox import _MESH_MODELS
    from gearctrl.mesh.energy import TOOTH_MODELS
    from gearctrl.study import Case

    assert set(_MESH_MODELS) == set(TOOTH_MODELS)
    with pytest.raises(ValueError, match=r"mesh_model must be one of .* got 'Tian'"):
        BOX.replace(mesh_model="Tian")
    default, tian = Case(BOX), Case(BOX.replace(mesh_model="tian"))
    assert "mesh_model" not in default.to_json()["gearbox"]  # keys of earlier studies
    assert tian.to_json()["gearbox"]["mesh_model"] == "tian"
    assert default.key != tian.key
    assert Case.from_json(tian.to_json()).gearbox.mesh_model == "tian"
    res = gc.run_study([BOX], crack_depths=[0.0], snr_db=[10.0], indicators=["rms"],
                       realizations=1, revolutions=1, progress=False, mesh_model="tian")
    assert res.n_computed == 1


# =====================================================================================
# Issue 29: no silent conversions, no leaked internals
# =====================================================================================
# -- strings, complex numbers and booleans in arrays --------------------------------------
@pytest.mark.parametrize("value, match", [
    (["0", "1e-5"], "must be numbers, got strings"),
    ("1e-5", "must be numbers, got (the string|strings)"),
    ([1.0, 2.0 + 1j], "must be real, got a complex value"),
    ([True, False], "must be numbers, got booleans"),
    (np.array([1.0, 2.0]) > 1.5, "must be numbers, got booleans"),
    ([1.0, True], "must be numbers, got booleans"),
])
@pytest.mark.parametrize("call, field", [
    (lambda v: gc.frf(BOX, v), "omega"),
    (lambda v: gc.sensitivity([0.0, 1.0], [v, v]), "values"),
    (lambda v: gc.detection_auc(v, [[1.0], [2.0]]), "healthy"),
    (lambda v: gc.monotonicity(v), "values"),
    (lambda v: gc.run_study([BOX], crack_depths=[0.0], snr_db=v, progress=False), "snr_db"),
    (lambda v: simulate_dataset([BOX], crack_depths=v, snr_db=[1.0], realizations=1, rng=0),
     "crack_depths"),
    (lambda v: gc.GrowthPath(v, [1e-4, 2e-3], fault=Crack(1e-4)), "cycles"),
    (lambda v: gc.campbell_diagram(BOX, v), "speeds"),
    (lambda v: gc.plot.indicator_trend_plot([0.0, 1.0], [v, v]), "values"),
])
def test_strings_complex_and_booleans_in_arrays_are_refused(call, field, value, match):
    with pytest.raises(TypeError, match=rf"{field} {match}"):
        call(value)


def test_the_real_array_check_names_the_argument():
    from gearctrl._validate import as_numeric_array, check_finite_array

    assert as_numeric_array("x", [1, 2]).dtype == float
    assert as_numeric_array("x", np.int32(3)).dtype == float
    with pytest.raises(TypeError, match="timepts must be numbers, got strings"):
        check_finite_array("timepts", ["0", "1e-5"])
    with pytest.raises(TypeError, match="initial_state must be real"):
        check_finite_array("initial_state", np.zeros(12) + 0j)


# -- non-boolean booleans and non-integer counts -----------------------------------------
@pytest.mark.parametrize("value", ["no", None, 1, 0.0, np.array([True])])
@pytest.mark.parametrize("call, field", [
    (lambda v: BOX.statespace(3e8, coordinates="split", free_angle=v), "free_angle"),
    (lambda v: BOX.split_matrices(3e8, free_angle=v), "free_angle"),
    (lambda v: gc.plot.mesh_stiffness_plot(MESH, shade=v), "shade"),
    (lambda v: gc.plot.mode_shapes_plot(gc.modal_analysis(BOX), normalize=v), "normalize"),
    (lambda v: gc.plot.campbell_plot(BOX, [10.0, 20.0], mark_crossings=v), "mark_crossings"),
    (lambda v: gc.plot.indicator_trend_plot([0.0, 1.0], [[0.0, 1.0]],
                                            show_realizations=v), "show_realizations"),
    (lambda v: gc.report.reproduce("/nonexistent/never", quick=v), "quick"),
])
def test_a_flag_takes_true_or_false_only(call, field, value):
    import gearctrl.report  # noqa: F401 - reproduce lives there

    with pytest.raises(TypeError, match=rf"{field} must be True or False, got "):
        call(value)


@pytest.mark.parametrize("call, field", [
    (lambda v: BOX.frequency_band(points_per_decade=v), "points_per_decade"),
    (lambda v: gc.run_study([BOX], crack_depths=[0.0], snr_db=[1.0], realizations=v,
                            progress=False), "realizations"),
    (lambda v: simulate_dataset([BOX], crack_depths=[0.0], snr_db=[1.0], realizations=v,
                                rng=0), "realizations"),
    (lambda v: gc.simulate_run_to_failure(BOX, PATH, lives=v, records=2, snr_db=1.0, rng=0),
     "lives"),
    (lambda v: gc.sensitivity([0.0, 1.0], [[0.0, 1.0], [0.0, 2.0]], n_bootstrap=v),
     "n_bootstrap"),
])
@pytest.mark.parametrize("value", [True, 2.0, "3", None])
def test_a_count_takes_an_integer_only(call, field, value):
    with pytest.raises(TypeError, match=rf"{field} must be an integer, got "):
        call(value)


PATH = gc.GrowthPath([0.0, 1e5, 2e5], [1e-4, 5e-4, 2e-3], fault=Crack(1e-4))


def _free_response():
    import control as ct

    return ct.initial_response(BOX.statespace(), np.arange(0, 2e-3, 1e-5),
                               np.r_[1.0, np.zeros(11)])


FREE = _free_response()


# -- growth constants in physical ranges, paths whose fault appears -------------------
@pytest.mark.parametrize("kwargs, match", [
    ({"c": 1.0}, r"c=1 with m=3 grows a crack by 1e\+03 m per cycle.*mm/cycle"),
    ({"c": 6.89e-30}, r"grows a crack by 6.89e-27 m per cycle.*Pa sqrt\(m\)"),
    ({"m": 0.2}, r"m must lie in \[1.0, 10.0\]"),
    ({"m": 30.0}, r"m must lie in \[1.0, 10.0\]"),
    ({"k_ic": 6e7}, r"k_ic must be <= 1000 MPa sqrt\(m\).*not Pa sqrt\(m\)"),
])
def test_paris_constants_outside_physical_ranges_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gc.ParisLaw(**kwargs)


def test_the_default_and_textbook_paris_constants_are_accepted():
    gc.ParisLaw()
    gc.ParisLaw(c=1.36e-10, m=2.25)  # martensitic steels (Barsom & Rolfe)
    with pytest.raises(ValueError, match=r"c_log_sd must lie in \[0.0, 3.0\]"):
        gc.ParisLaw().lives(BOX, Crack(5e-4), 2, rng=0, c_log_sd=1e3)


def test_a_path_whose_fault_never_appears_is_refused():
    with pytest.raises(ValueError, match="sizes never rise above 0: the fault never appears"):
        gc.GrowthPath([0.0, 1e5, 2e5], [0.0, 0.0, 0.0], fault=gc.Spall(0.0, 4e-3))
    # a fault that appears part way is a life: its early records are healthy
    path = gc.GrowthPath([0.0, 1e5, 2e5], [0.0, 0.0, 1e-3], fault=gc.Spall(0.0, 4e-3))
    assert path.size_at(0.5e5) == 0.0 and path.failure_size == 1e-3


# -- prognostic metrics of one life or of no data -----------------------------------------
def test_prognostic_metrics_of_one_life_are_nan_with_a_warning():
    from gearctrl.datasets import prognostic_metrics
    from gearctrl.datasets.prognostics import UndefinedMetricWarning

    with pytest.warns(UndefinedMetricWarning,
                      match=r"trendability and prognosability of 'hi' are undefined"):
        table = prognostic_metrics({"hi": np.array([[0.0, 1.0, 3.0]])})
    row = table.as_dict()["hi"]
    assert row["monotonicity"] == 1.0
    assert np.isnan(row["trendability"]) and np.isnan(row["prognosability"])
    assert str(table).splitlines()[1].split() == ["hi", "1.000", "n/a", "n/a"]
    with pytest.raises(ValueError, match="trendability compares paths"):
        gc.trendability([0.0, 1.0, 3.0])
    with pytest.raises(ValueError, match="prognosability compares paths"):
        gc.prognosability([[0.0, 1.0, 3.0]])


@pytest.mark.parametrize("ds, match", [
    ({}, "ds holds no trajectories"),
    ({"hi": np.zeros((0, 3))}, r"ds\['hi'\] must be a \(lives, records\) array"),
    ({"hi": [1.0, 2.0]}, r"ds\['hi'\] must be a \(lives, records\) array"),
    ({"hi": [["a", "b"]]}, r"ds\['hi'\] must be numbers, got strings"),
])
def test_prognostic_metrics_of_no_data_are_refused(ds, match):
    from gearctrl.datasets import PrognosticMetrics, prognostic_metrics

    with pytest.raises((ValueError, TypeError), match=match):
        prognostic_metrics(ds)
    # a table built by hand, even an empty one, still prints
    empty = PrognosticMetrics((), ("monotonicity",), np.zeros((0, 1)))
    assert str(empty).split() == ["monotonicity"] and "0 indicators" in repr(empty)


# -- filters of the study tables ----------------------------------------------------------
STUDY = gc.run_study([gc.configuration(20, 30)], crack_depths=[0.0, 2e-3], snr_db=[10.0],
                     indicators=["rms"], realizations=3, revolutions=2, rng=0,
                     progress=False)


@pytest.mark.parametrize("method", ["sensitivity_table", "detection_table"])
@pytest.mark.parametrize("kwargs, error, match", [
    ({"snr_db": 7.0}, ValueError, r"snr_db=7.0 is not in this study; it has \[10.0\]"),
    ({"configuration": "19/48"}, ValueError, "configuration='19/48' is not in this study"),
    ({"input_speed": 31.0}, ValueError, "input_speed=31.0 is not in this study"),
    ({"snr_db": "10"}, TypeError, r"snr_db must be a number, one of \[10.0\]; got '10'"),
    ({"snr_db": np.array([10.0, 20.0])}, TypeError, "snr_db must be a number"),
    ({"configuration": 20}, TypeError, "configuration must be a string"),
    ({"false_alarm": 1.5}, ValueError, r"false_alarm must lie in \(0.0, 1.0\)"),
])
def test_every_table_method_refuses_a_filter_the_study_lacks(method, kwargs, error, match):
    with pytest.raises(error, match=match):
        getattr(STUDY, method)(**kwargs)


@pytest.mark.parametrize("kwargs, match", [
    ({"indicator": "kurtosis"}, "indicator='kurtosis' is not in this study"),
    ({"snr_db": 7.0}, "snr_db=7.0 is not in this study"),
    ({"level": 4}, r"level=4 is not in this study; it has \[0\]"),
])
def test_values_refuses_the_same_filters(kwargs, match):
    where = {"configuration": "20/30", "input_speed": 30.0, "snr_db": 10.0,
             "indicator": "rms", **kwargs}
    with pytest.raises(ValueError, match=match):
        STUDY.values(**where)


def test_the_filters_that_match_give_the_table():
    assert len(STUDY.sensitivity_table(snr_db=10.0, configuration="20/30",
                                       input_speed=30.0)) == 1
    assert STUDY.detection_table(snr_db=np.float64(10.0))[0]["rank"] == 1


# -- figure functions: wrong objects, label counts, lists ---------------------------------
def test_figures_name_what_they_take():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gearctrl import plot

    H = gc.frf(BOX, 2 * np.pi * np.linspace(100.0, 3000.0, 50))
    cases = [
        (lambda: plot.frf_plot(np.ones(3)), TypeError,
         r"frf_plot\(\) takes FrequencyResponseData objects.*argument 0 is array"),
        (lambda: plot.frf_plot(BOX), TypeError, "frf_plot.*argument 0 is Gearbox"),
        (lambda: plot.frf_plot(), ValueError,
         r"frf_plot\(\) needs at least one FrequencyResponseData"),
        (lambda: plot.mesh_stiffness_plot(), ValueError,
         r"mesh_stiffness_plot\(\) needs at least one MeshStiffness"),
        (lambda: plot.mesh_stiffness_plot(BOX), TypeError,
         r"mesh_stiffness_plot\(\) takes MeshStiffness objects.*argument 0 is Gearbox"),
        (lambda: plot.mode_shapes_plot(BOX), TypeError, "mode_shapes_plot.*ModalResult"),
        (lambda: plot.mode_shapes_plot(gc.modal_analysis(BOX), modes=[7]), ValueError,
         r"modes must lie in 0..5"),
        (lambda: plot.mode_shapes_plot(gc.modal_analysis(BOX), modes=[]), ValueError,
         "modes must hold at least one"),
        (lambda: plot.nyquist_mode_plot(np.ones(3)), TypeError,
         "nyquist_mode_plot.*FrequencyResponseData"),
        (lambda: plot.peak_picking_plot(BOX), TypeError,
         "result_or_frd must be a PeakPickingResult or a control.FrequencyResponseData"),
        (lambda: plot.sensitivity_bars_plot({"a": 1.0}), TypeError,
         r"results\['a'\] must be a SensitivityResult"),
        (lambda: plot.free_response_plot(BOX), TypeError,
         "data must be a control.TimeResponseData"),
        (lambda: plot.frf_plot(H, ax=None) if False else plot.mesh_stiffness_plot(MESH, ax="x"),
         TypeError, "ax must be a matplotlib Axes"),
    ]
    try:
        for call, error, match in cases:
            with pytest.raises(error, match=match):
                call()
    finally:
        plt.close("all")


@pytest.mark.parametrize("labels, error, match", [
    (["a"], ValueError, r"labels must have 2 entries \(one per .*\), got 1"),
    (["a", "b", "c"], ValueError, r"labels must have 2 entries \(one per .*\), got 3"),
    ("ab", TypeError, "labels must be a sequence of 2 strings"),
    ([1, 2], TypeError, "labels must be strings, got 1"),
])
def test_figures_refuse_the_wrong_number_of_labels(labels, error, match):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cracked = gc.mesh_stiffness(BOX.pair, crack=Crack(1e-3))
    H = gc.frf(BOX, 2 * np.pi * np.linspace(100.0, 3000.0, 50))
    try:
        with pytest.raises(error, match=match):
            gc.plot.mesh_stiffness_plot(MESH, cracked, labels=labels)
        with pytest.raises(error, match=match):
            gc.plot.frf_plot(H, H, labels=labels)
    finally:
        plt.close("all")


def test_mesh_stiffness_plot_takes_a_list_as_well_as_separate_meshes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cracked = gc.mesh_stiffness(BOX.pair, crack=Crack(1e-3))
    try:
        one = gc.plot.mesh_stiffness_plot(MESH, cracked).axes[0, 0]
        both = gc.plot.mesh_stiffness_plot([MESH, cracked]).axes[0, 0]
        assert [ln.get_label() for ln in one.get_lines()] == \
            [ln.get_label() for ln in both.get_lines()]
        np.testing.assert_array_equal(one.get_lines()[1].get_ydata(),
                                      both.get_lines()[1].get_ydata())
    finally:
        plt.close("all")


# -- requests that cannot fit in memory ----------------------------------------------------
@pytest.mark.parametrize("call, match", [
    (lambda: BOX.frequency_band(points_per_decade=10**12), "the frequency band would hold"),
    (lambda: gc.run_study([BOX], crack_depths=[0.0], snr_db=[1.0], realizations=10**9,
                          progress=False), "the noisy records of one case would hold"),
    (lambda: gc.run_study([BOX], crack_depths=[0.0], snr_db=[1.0], revolutions=10**30,
                          progress=False), "the noisy records of one case would hold"),
    (lambda: simulate_dataset([BOX], crack_depths=[0.0], snr_db=[1.0], realizations=1,
                              rng=0, revolutions=10**12), "the records would hold"),
    (lambda: gc.simulate_run_to_failure(BOX, PATH, lives=10**12, records=2, snr_db=1.0,
                                        rng=0), "the records would hold"),
    (lambda: gc.sensitivity([0.0, 1.0], [[0.0, 1.0], [0.0, 2.0]], n_bootstrap=10**12),
     "the bootstrap resamples would hold"),
    (lambda: gc.run_study([BOX], crack_depths=[0.0], snr_db=[1.0], oversample=10**9,
                          realizations=1, revolutions=1, progress=False),
     "one simulated revolution would hold"),
    (lambda: simulate_dataset([BOX], crack_depths=[0.0], snr_db=[1.0], realizations=1,
                              rng=0, revolutions=1, oversample=10**9),
     "one simulated revolution would hold"),
    (lambda: speed_sweep(BOX, MESH, [30.0], quantities=["rms_delta"],
                         points_per_revolution=10**12), "one simulated revolution would hold"),
])
def test_requests_that_cannot_fit_in_memory_are_refused_with_the_size(call, match):
    with pytest.raises(ValueError, match=rf"{match} .* GB\), above the 4.3 GB limit; "):
        call()


# -- leaked messages -----------------------------------------------------------------------
LEAKED = ("truth value of an array", "could not convert string", "expected str, bytes",
          "expected string or bytes", "cannot convert float NaN", "expected non-negative",
          "object is not iterable", "has no attribute", "has no len")


@pytest.mark.parametrize("call, error, match", [
    (lambda: gc.frf(BOX, [100.0], kind=np.array(["a", "b"])), TypeError,
     "kind must be a string, one of receptance"),
    (lambda: gc.smallest_detected([1.0], [0.0, 1.0], [[1.0]], direction=np.ones(2)),
     TypeError, "direction must be a string"),
    (lambda: gc.campbell_diagram(BOX, [10.0, 20.0], frequencies=None), TypeError,
     "frequencies must be a string"),
    (lambda: gc.speed_sweep(BOX, MESH, [30.0], quantities=3), TypeError,
     r"quantities must be a name or a sequence of names \(str\), got 3"),
    (lambda: gc.run_study([BOX], crack_depths=[0.0], snr_db=[1.0], indicators=None,
                          progress=False), TypeError, "indicators must be a name or a"),
    (lambda: gc.run_study(BOX, crack_depths=[0.0], snr_db=[1.0], progress=False),
     TypeError, r"configurations must be a list of gearboxes, got one Gearbox: pass \[box\]"),
    (lambda: gc.run_study(5, crack_depths=[0.0], snr_db=[1.0], progress=False), TypeError,
     "configurations must be a list of Gearbox"),
    (lambda: gc.run_study([BOX], crack_depths=[0.0], snr_db=[1.0], progress="yes" * 0 or 2),
     TypeError, "progress must be True or False"),
    (lambda: gc.ParisLaw().grow("19/48", Crack(1e-3)), TypeError,
     "gearbox must be a Gearbox, got str"),
    (lambda: gc.ParisLaw().lives(BOX, 1e-3, 2, rng=0), TypeError,
     "crack must be a Crack, got float"),
    (lambda: gc.ParisLaw().rate("abc", 1e8, 0.01), TypeError, "depth must be numbers"),
    (lambda: gc.growth.form_factor((19, 48)), TypeError, "pair must be a GearPair"),
    (lambda: gc.growth.root_stress(BOX, wheel=np.array(["pinion"])), TypeError,
     "wheel must be a string"),
    (lambda: gc.sensitivity([0.0, 1.0], [[0.0, 1.0], [0.0, 2.0]], rng=-1), ValueError,
     "rng must be a seed >= 0, got -1"),
    (lambda: gc.study.case_key(3), TypeError, "params must be a mapping"),
    (lambda: gc.itd(FREE, outputs=3.0), TypeError,
     "outputs must be a signal name or index, or a sequence of them, got 3.0"),
    (lambda: gc.itd(FREE, outputs=[True]), TypeError,
     r"outputs must be a signal name \(str\) or an index \(int\), got True"),
    (lambda: STUDY.to_csv(True), TypeError,
     r"path must be a file path \(str or os.PathLike\), got True"),
    (lambda: STUDY.to_csv(0), TypeError, r"path must be a file path"),
    (lambda: gc.datasets.load_dataset(None), TypeError, "path must be a file path"),
    (lambda: gc.ResultStore(3.5), TypeError, "store must be a file path"),
    (lambda: gc.frf(BOX, [100.0, 200.0], k_mesh=1e30), ValueError,
     r"singular to working precision at k_mesh=1e\+30 N/m"),
])
def test_leaked_internal_messages_become_errors_naming_the_argument(call, error, match):
    with pytest.raises(error, match=match) as info:
        call()
    assert not any(text in str(info.value) for text in LEAKED), str(info.value)


# =====================================================================================
# Reprs: one line, no arrays
# =====================================================================================
def _repr_objects():
    import control as ct

    from gearctrl import datasets, metrics
    from gearctrl.study import ResultStore

    w = 2 * np.pi * np.linspace(100.0, 5000.0, 200)
    frd = gc.frf(BOX, w, input="F1", output="delta")
    free = ct.initial_response(BOX.statespace(), np.arange(0, 2e-3, 1e-5),
                               np.r_[1.0, np.zeros(11)])
    levels, values = [0.0, 1.0, 2.0], [[0.0, 1.1, 2.0], [0.1, 0.9, 2.2], [0.0, 1.0, 2.5]]
    ds = datasets.simulate_dataset([BOX], crack_depths=[0.0], snr_db=[20.0],
                                   realizations=1, rng=0, revolutions=1)
    import tempfile

    store = ResultStore(pathlib.Path(tempfile.mkdtemp()) / "s.sqlite")
    objs = {
        "Gearbox": BOX,
        "Gearbox(load_torque)": BOX.replace(load_torque=20.0),
        "MeshAffineParts": BOX.mesh_affine_parts(),
        "ModalResult": gc.modal_analysis(BOX),
        "PeakPickingResult": gc.peak_picking(frd, band=(w[0], w[-1])),
        "CircleFitResult": gc.circle_fit(gc.frf(BOX, w, input="F1", output="delta",
                                                kind="mobility"),
                                         band=(2 * np.pi * 1700, 2 * np.pi * 3300)),
        "ITDResult": gc.itd(free, outputs=["y1", "y2"], model_order=8),
        "FloquetResult": floquet(BOX, MESH),
        "SpeedSweepResult": speed_sweep(BOX, MESH, [20.0, 30.0], quantities=["rms_delta"]),
        "CampbellDiagram": gc.campbell_diagram(BOX, [10.0, 20.0]),
        "SensitivityResult": metrics.sensitivity(levels, values, n_bootstrap=50),
        "DetectionResult": metrics.smallest_detected(levels[1:], [0.0, 0.1, 0.0],
                                                     np.array(values)[:, 1:]),
        "Dataset": ds,
        "PrognosticMetrics": gc.prognostic_metrics({"hi": np.array(values)}),
        "StudyResult": STUDY,
        "ResultStore": store,
        "GrowthPath": PATH,
        "Case": gc.Case(BOX, Crack(1e-3)),
    }
    return objs, store


def test_reprs_are_one_line_without_arrays():
    objs, store = _repr_objects()
    try:
        for name, obj in objs.items():
            text = repr(obj)
            assert "\n" not in text and "array(" not in text and "...," not in text, name
            assert len(text) <= 200 if name != "Case" else len(text) <= 300, (name, text)
            assert text.startswith(type(obj).__name__ + "("), (name, text)
    finally:
        store.close()


def test_the_gearbox_repr_says_what_distinguishes_it():
    assert repr(BOX) == ("Gearbox(pair=19/48, input_speed=30 Hz, motor_torque=11.9 N m, "
                         "mesh_model='improved')")
    other = BOX.replace(input_speed=50.0, mesh_model="tian", load_torque=20.0)
    assert repr(other) == ("Gearbox(pair=19/48, input_speed=50 Hz, motor_torque=11.9 N m, "
                           "load_torque=20 N m, mesh_model='tian')")
    assert repr(gc.configuration(20, 30)).startswith("Gearbox(pair=20/30,")


# -- the simulators and loops (issue 29's simulation classes) ------------------------
def _simulation_cases():
    import control as ct

    box = gc.baseline()
    mesh = gc.mesh_stiffness(box.pair)
    sys = ct.interconnect([box.ltv(mesh)], inplist=["M1"], outlist=["y1"])
    t3 = np.linspace(0, 1e-4, 3)
    ior = gc.input_output_response
    return [
        ("strings as time points", lambda: ior(sys, ["0", "1e-5"], 0.0), TypeError, "timepts"),
        ("complex time", lambda: ior(sys, np.array([0, 1e-5]) + 0j, 0.0), TypeError,
         "timepts"),
        ("complex state", lambda: ior(sys, t3, 0.0, initial_state=np.zeros(12) + 1j),
         TypeError, "initial_state"),
        ("a string for a flag", lambda: ior(sys, t3, 0.0, return_states="no"), TypeError,
         "return_states"),
        ("an object as inputs", lambda: ior(sys, t3, object()), TypeError, "inputs"),
        ("time points 10 s apart", lambda: ior(sys, [0.0, 10.0], 0.0), ValueError,
         "substeps"),
        ("a femtosecond substep", lambda: ior(sys, t3, 0.0, max_substep=1e-15), ValueError,
         "max_substep"),
        ("a record of terabytes", lambda: gc.simulate(box, mesh, revolutions=1e12),
         ValueError, "GB"),
        ("a rate of a terahertz", lambda: gc.simulate(box, mesh, revolutions=1, fs=1e12),
         ValueError, "GB"),
        ("a speed of 1e-300 Hz", lambda: gc.simulate(box.replace(input_speed=1e-300), mesh,
                                                     revolutions=1), ValueError, "GB"),
        ("a complex for the meshes", lambda: gc.simulate_batch(box, 1j, revolutions=0.05),
         TypeError, "meshes"),
        ("a string for a gearbox", lambda: gc.steady_revolution("x", mesh, ["y1"], 2052, 2),
         TypeError, "gearbox"),
        ("a flag for a count", lambda: gc.steady_revolution(box, mesh, ["y1"], True, 2),
         TypeError, "points"),
        ("a revolution of terabytes",
         lambda: gc.steady_revolution(box, mesh, ["y1"], 10**12, 2), ValueError, "points"),
        ("an array for a law", lambda: box.ltv(mesh, mesh_angle=np.array(["a", "b"])),
         ValueError, "mesh_angle"),
    ]


@pytest.mark.parametrize("case", range(15))
def test_simulation_inputs_are_refused_naming_the_argument(case):
    label, call, kind, named = _simulation_cases()[case]
    with pytest.raises(kind, match=named):
        call()


def test_requests_too_long_to_finish_are_refused_before_the_work(monkeypatch):
    """Counts that cannot finish (1e12 fatigue lives, 1e8 mesh harmonics) are refused
    before any of the work, with what to pass instead; a sane count still runs."""
    from gearctrl.growth import ParisLaw
    from gearctrl.stability import campbell_diagram

    box = gc.baseline()

    def no_life(*args, **kwargs):
        raise AssertionError("a life was integrated before the count was refused")

    with monkeypatch.context() as m:
        m.setattr(ParisLaw, "grow", no_life)
        with pytest.raises(ValueError, match="fewer lives"):
            ParisLaw().lives(box.replace(motor_torque=250.0), gc.Crack(0.3e-3), 10**12, rng=1)

    class Endless:
        """1e8 harmonics that must not be read one by one."""

        def __len__(self):
            return 10**8

        def __iter__(self):
            raise AssertionError("the harmonics were read before their count was refused")

        __array__ = __getitem__ = __iter__

    with pytest.raises(ValueError, match=r"harmonics=range\(1, 31\)"):
        campbell_diagram(box, [10.0, 100.0], harmonics=Endless())
    with pytest.raises(ValueError, match=r"harmonics=range\(1, 31\)"):
        campbell_diagram(box, [10.0, 100.0], harmonics=range(1, 10**8))
    assert campbell_diagram(box, [10.0, 100.0], harmonics=range(1, 31)).crossing_speeds_hz.size


def test_a_case_reads_in_one_short_line():
    from gearctrl.study import Case

    options = {f"option_{i}": list(range(20)) for i in range(30)}  # a study's dozens
    case = Case(gc.configuration(20, 30), gc.Crack(1e-3, tooth=4), options)
    text = repr(case)
    assert "\n" not in text and "mappingproxy" not in text and len(text) < 200
    assert text.startswith("Case(20/30 at 30 Hz, Crack(") and case.key[:12] in text
    assert repr(Case(gc.configuration(20, 30))).startswith("Case(20/30 at 30 Hz, healthy;")
