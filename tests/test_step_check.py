"""The step check of simulate, simulate_batch and input_output_response: its estimate
against the record's own step error (from substeps 16 times shorter), its reruns, and
its warning."""

import warnings

import numpy as np
import pytest

import gearctrl as gc
from gearctrl.simulation import StepAccuracyWarning, step_check
from gearctrl.simulation._engine import step_rule

FS = 50e3  # [Hz]
ACC = [name for name in gc.OUTPUT_NAMES if name.endswith("_ddot")]


def _acc(res):
    return np.array([res.outputs[res.output_labels.index(name)] for name in ACC])


def _error(res, ref):
    """The worst acceleration error as a share of its maximum (the accuracy target)."""
    a, r = _acc(res), _acc(ref)
    return float((np.abs(a - r).max(axis=-1) / np.abs(r).max(axis=-1)).max())


@pytest.mark.parametrize("kwargs", [
    dict(revolutions=1),  # a steady state from its start: one interval per sample
    dict(duration=0.1),  # a steady state on its phase grid (a third of a sample)
    dict(duration=0.004, steady_state=False),  # a transient from rest
])
@pytest.mark.parametrize("longest", [7.5e-6, 10e-6, 20e-6])
def test_estimate_tracks_the_records_step_error(box, cracked, monkeypatch, kwargs, longest):
    """Measured: 0.63 to 1.11 times the record's error at 7.5 to 20 us (1.6e-7 to
    1.1e-5 of the acceleration maximum). 7.5 us is the rule; 20 us is one substep per
    sample interval."""
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", longest)
    monkeypatch.setattr(step_check, "MAX_REFINEMENTS", 0)  # the estimate alone
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StepAccuracyWarning)  # tested below
        res = gc.simulate(box, cracked, fs=FS, **kwargs)
    ref = gc.simulate(box, cracked, fs=FS, max_substep=longest / 16, step_check=False,
                      **kwargs)
    true = _error(res, ref)
    assert 0.5 * true <= res.step_error <= 2.0 * true, (res.step_error, true)


@pytest.mark.parametrize("harmonic", [2, 4])
def test_estimate_at_a_mesh_harmonic_resonance(box, cracked, monkeypatch, harmonic):
    """The mesh's harmonic on the mesh mode (5.86 kHz; 154 and 77 Hz here): what the
    window sees is not an error that builds up elsewhere. The substeps are about three
    times the rule's (20 us at most): at the rule's own and at twice it, the record's
    error (1e-8 to 2e-8 of the maximum) no longer falls with the substep (rounding, not
    stepping), and an estimate of it measures nothing. Measured 0.91 and 0.97 of the
    error (0.81 at the third harmonic)."""
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", 20e-6)
    speed = step_rule.mesh_mode_frequency(box, cracked.mean) / (harmonic * box.pair.n_pinion)
    at = box.replace(input_speed=speed)
    fs = round(50e3 / (box.pair.n_pinion * speed)) * box.pair.n_pinion * speed
    res = gc.simulate(at, cracked, revolutions=2, fs=fs)
    ref = gc.simulate(at, cracked, revolutions=2, fs=fs, step_check=False,
                      max_substep=step_rule.rule_substep(at, [cracked], speed) / 16)
    true = _error(res, ref)
    assert 0.5 * true <= res.step_error <= 2.0 * true, (res.step_error, true)


def test_transient_from_rest_is_rerun_within_target(box, cracked, monkeypatch):
    """A transient from rest is the hardest record for the steps (every mode starts at
    once): at the rule's 7.5 us it meets the target (3.3e-7 of the accelerations'
    maximum over 4 ms), at 20 us it misses it (1.1e-5). The check finds it and
    reruns."""
    kwargs = dict(duration=0.004, fs=FS, steady_state=False)
    ref = gc.simulate(box, cracked, max_substep=0.3125e-6, step_check=False, **kwargs)
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", 20e-6)
    unchecked = gc.simulate(box, cracked, step_check=False, **kwargs)
    assert unchecked.message == "step check off" and unchecked.step_error is None
    assert _error(unchecked, ref) > 1.5e-6
    res = gc.simulate(box, cracked, **kwargs)
    assert "after shortening the substeps" in res.message
    assert res.step_error <= 1e-6
    assert _error(res, ref) <= 1e-6
    # the same record again starts from the substeps the check chose, without the
    # rerun, and is the same record to the last bit
    again = gc.simulate(box, cracked, **kwargs)
    assert "which the check chose for this record before" in again.message
    assert np.array_equal(again.outputs, res.outputs)


def test_estimate_falls_with_the_substep_on_a_finely_sampled_curve(box, fine_smooth_curve,
                                                                  monkeypatch):
    """A curve that bends at every sample, one bend inside a stiff tail every few
    intervals: the tail's map ends on the stiffness at the sample, so what is left is
    the steps' error, which the check sees fall with the substep (and meets by a rerun:
    test_stiff_accuracy checks that record against a stiff reference). When the tail's
    line ran through its quarter and three-quarter values, a bend inside it left the
    same estimate at every substep (the error it measured was real: 5.9e-6 of
    theta1_ddot against the stiff reference), and the record warned whatever its
    max_substep."""
    monkeypatch.setattr(step_check, "MAX_REFINEMENTS", 0)  # the estimate alone
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StepAccuracyWarning)  # 2.5 us misses the target
        coarse, fine = (gc.simulate(box, fine_smooth_curve, revolutions=1, fs=FS,
                                    max_substep=longest) for longest in (2.5e-6, 0.625e-6))
    # measured 2.6e-6 and 3.4e-7 (before: 3.26e-6 at both)
    assert fine.step_error <= coarse.step_error / 4, (coarse.step_error, fine.step_error)


def test_the_pinion_law_takes_the_shorter_share_of_the_rule(box, cracked):
    """The pinion-angle law reads the stiffness at points along its angle trajectory
    and keeps the rule of point values (5 us on the baseline); at constant speed the
    steps take the curve's exact mean and trend and the full 7.5 us."""
    from gearctrl.simulation._engine.laws import MESH_ANGLE_LAWS

    full = step_rule.rule_substep(box, [cracked], box.input_speed)
    assert full == pytest.approx(7.5e-6)
    assert step_rule.rule_substep(box, [cracked], box.input_speed,
                                  point_values=True) == pytest.approx(5e-6)
    assert [law.point_values for law in MESH_ANGLE_LAWS.values()] == [False, True]


def test_the_warning_sizes_its_advice_by_how_the_estimate_fell():
    """A record still off after its reruns: the warning's max_substep follows the order
    at which the estimate fell (fourth order from 8e-5 at 5 us to 2e-6 at 2 us: about
    1.4 us); where it did not fall (a floor no substep reaches, as a bend inside the
    stiff tail once left), it says that shorter substeps will not help."""
    with pytest.warns(StepAccuracyWarning) as fell:
        step_check.report(2e-6, 2e-6, (8e-5, 5e-6))
    assert "at the order 4.0 the estimate fell with, about max_substep=1.4e-06" in str(
        fell[0].message)
    with pytest.warns(StepAccuracyWarning) as flat:
        step_check.report(3.2e-6, 0.95e-6, (3.3e-6, 2.5e-6))
    text = str(flat[0].message)
    assert "barely fell" in text and "will not meet the target" in text
    assert "pass a shorter max_substep" not in text
    with pytest.warns(StepAccuracyWarning, match="pass a shorter max_substep"):
        step_check.report(2e-6, 5e-6, None)  # no rerun (MAX_REFINEMENTS = 0)


def test_rule_that_stays_too_coarse_warns(box, cracked, monkeypatch):
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", 40e-6)
    monkeypatch.setattr(step_check, "MAX_REFINEMENTS", 0)
    with pytest.warns(StepAccuracyWarning, match="pass a shorter max_substep"):
        res = gc.simulate(box, cracked, revolutions=1, fs=FS)
    assert res.step_error > 1e-6


def test_batch_checks_its_deepest_crack(box, cracked, monkeypatch):
    """The batch reruns for its deepest crack as simulate of that curve alone does, so
    that trace equals it to round-off (substeps of 10 us, with which a transient from
    rest misses the target)."""
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", 10e-6)
    healthy = gc.mesh_stiffness(box.pair)
    kwargs = dict(duration=0.004, fs=FS, steady_state=False, outputs="y1_ddot")
    batch = gc.simulate_batch(box, [healthy, cracked], **kwargs)
    alone = gc.simulate(box, cracked, **kwargs)
    assert "after shortening" in batch.message and batch.message == alone.message
    scale = np.abs(alone.outputs).max()
    assert np.abs(batch.outputs[1] - alone.outputs).max() <= 1e-10 * scale


def test_step_check_must_be_a_bool(box, cracked):
    with pytest.raises(TypeError, match="step_check must be True or False"):
        gc.simulate(box, cracked, revolutions=1, step_check="yes")
    sys = box.ltv(cracked)
    with pytest.raises(TypeError, match="step_check must be True or False"):
        gc.input_output_response(sys, np.arange(10) / FS, 0.0, step_check=1)


def _loop(box, cracked):
    sys = box.ltv(cracked)
    steady = gc.simulate(box, cracked, revolutions=1, fs=FS, step_check=False)
    x0 = steady.states[:, 0].copy()
    x0[6:] += 2 * np.pi * box.input_speed * box.rigid_body_mode
    t = np.arange(300) / FS
    u = [box.motor_torque, box.resolved_load_torque, 0.0, 0.0]
    return sys, t, u, x0


def test_loop_estimate_and_rerun(box, cracked, monkeypatch):
    """input_output_response checks its record as simulate does: with substeps forced
    four times longer than the rule the estimate is 0.8 to 1.2 of the record's error,
    and the rerun meets the target."""
    sys, t, u, x0 = _loop(box, cracked)
    ref = gc.input_output_response(sys, t, u, x0, max_substep=0.3125e-6, step_check=False)
    monkeypatch.setattr(step_rule, "MAX_SUBSTEP", 20e-6)
    monkeypatch.setattr(step_check, "MAX_REFINEMENTS", 0)
    with pytest.warns(StepAccuracyWarning):
        coarse = gc.input_output_response(sys, t, u, x0)
    true = _error(coarse, ref)
    estimate = float(coarse.message.split("change the accelerations by ")[1].split()[0])
    print("loop", estimate, true)
    assert 0.5 * true <= estimate <= 2.0 * true, (estimate, true)
    monkeypatch.setattr(step_check, "MAX_REFINEMENTS", 2)
    res = gc.input_output_response(sys, t, u, x0)
    assert "after shortening the substeps" in res.message
    assert _error(res, ref) <= 1e-6
