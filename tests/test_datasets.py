"""Tests of gearctrl.datasets: labelled records, seeds, executors and the .npz format."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest

import gearctrl as gc
from gearctrl.datasets import (
    METADATA_FIELDS,
    Dataset,
    load_dataset,
    save_dataset,
    simulate_dataset,
)
from gearctrl.signals import add_noise

SMALL = dict(revolutions=2, outputs=("y1_ddot", "delta"))


@pytest.fixture(scope="module")
def depths(box):
    q1 = gc.Crack.centre_line_depth(box.pair)
    return [0.0, 0.25 * q1, q1]


@pytest.fixture(scope="module")
def ds(box, depths):
    return simulate_dataset(
        [box], crack_depths=depths, snr_db=[20.0, 0.0], realizations=2, rng=11, **SMALL
    )


def test_records_and_labels(ds, box, depths):
    n = 3 * 2 * 2  # depths x SNRs x records
    assert len(ds) == n
    assert ds.signals.shape == (n, 2, 2 * 2052) and ds.clean.shape == (3, 2, 2 * 2052)
    assert ds.outputs == ("y1_ddot", "delta")
    # ordered by depth, then SNR, then record
    np.testing.assert_array_equal(ds.crack_depth_m, np.repeat(depths, 4))
    np.testing.assert_allclose(ds.crack_fraction, np.repeat([0.0, 0.25, 1.0], 4), rtol=1e-12)
    np.testing.assert_array_equal(ds.snr_db, np.tile([20.0, 20.0, 0.0, 0.0], 3))
    np.testing.assert_array_equal(ds.record, np.tile([0, 1], 6))
    np.testing.assert_array_equal(ds.case, np.repeat([0, 1, 2], 4))
    assert set(ds.configuration.tolist()) == {"19/48"}
    assert np.all(ds.fs_hz == 2052 * 30.0) and np.all(ds.input_speed_hz == 30.0)
    assert ds.cracked.tolist() == [False] * 4 + [True] * 8
    assert list(ds.metadata()) == list(METADATA_FIELDS)
    assert ds.options["seed"] == 11 and ds.options["points_per_revolution"] == 2052
    assert len(set(ds.seed.tolist())) == n  # every record has its own noise
    assert not ds.signals.flags.writeable


def test_noise_has_the_exact_snr_and_rebuilds_from_the_record_seed(ds):
    for i in range(len(ds)):
        clean = ds.clean[ds.case[i]]
        noise = ds.signals[i] - clean
        snr = 10 * np.log10(np.mean(clean**2, axis=-1) / np.mean(noise**2, axis=-1))
        np.testing.assert_allclose(snr, ds.snr_db[i], atol=1e-9)  # per channel
        rebuilt = add_noise(clean, ds.snr_db[i], rng=int(ds.seed[i]), axis=-1)
        np.testing.assert_array_equal(rebuilt, ds.signals[i])


def test_clean_signal_is_the_steady_state_repeated(box, depths):
    # without oversampling the ideal low-pass keeps every order: the simulator's samples
    # of a displacement; an acceleration is -w^2 times the displacement's spectrum (its
    # own samples jump with the stiffness and would alias)
    one = simulate_dataset(
        [box],
        crack_depths=depths[1:2],
        snr_db=[20.0],
        realizations=1,
        rng=0,
        oversample=1,
        **SMALL,
    )
    res = gc.simulate(
        box,
        gc.mesh_stiffness(box.pair, crack=gc.Crack(depths[1])),
        revolutions=2,
        fs=2052 * 30.0,
        outputs=["y1", "delta"],
    )
    y1, delta = np.asarray(res.outputs)
    np.testing.assert_allclose(one.clean[0][1], delta, rtol=0, atol=1e-12 * np.abs(delta).max())
    spectrum = np.fft.rfft(y1[:2052])
    omega = 2 * np.pi * 30.0 * np.arange(spectrum.size)
    spectrum = -(omega**2) * spectrum
    spectrum[-1] = spectrum[-1].real
    accel = np.fft.irfft(spectrum, 2052)
    np.testing.assert_allclose(one.clean[0][0][:2052], accel, rtol=0,
                               atol=1e-9 * np.abs(accel).max())
    # the second revolution repeats the first
    np.testing.assert_array_equal(one.clean[0][:, :2052], one.clean[0][:, 2052:])


def test_reproducible_from_the_seed(ds, box, depths):
    again = simulate_dataset(
        [box], crack_depths=depths, snr_db=[20.0, 0.0], realizations=2, rng=11, **SMALL
    )
    assert again.equals(ds)
    other = simulate_dataset(
        [box], crack_depths=depths[:1], snr_db=[20.0], realizations=1, rng=12, **SMALL
    )
    assert not np.array_equal(other.signals[0], ds.signals[0])
    # a Generator seed is reduced to one integer drawn from it: reproducible from its state
    g1 = simulate_dataset(
        [box],
        crack_depths=depths[:1],
        snr_db=[20.0],
        realizations=1,
        rng=np.random.default_rng(5),
        **SMALL,
    )
    g2 = simulate_dataset(
        [box],
        crack_depths=depths[:1],
        snr_db=[20.0],
        realizations=1,
        rng=np.random.default_rng(5),
        **SMALL,
    )
    assert g1.equals(g2)


def test_adding_cases_does_not_change_the_other_records(ds, box, depths):
    # one depth and one SNR of the full dataset, alone: the same records bit for bit
    part = simulate_dataset(
        [box], crack_depths=depths[2:], snr_db=[0.0], realizations=2, rng=11, **SMALL
    )
    sel = (ds.crack_depth_m == depths[2]) & (ds.snr_db == 0.0)
    np.testing.assert_array_equal(part.signals, ds.signals[sel])
    np.testing.assert_array_equal(part.seed, ds.seed[sel])


def test_executors_give_identical_datasets(ds, box, depths):
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        threads = simulate_dataset(
            [box],
            crack_depths=depths,
            snr_db=[20.0, 0.0],
            realizations=2,
            rng=11,
            executor=pool,
            **SMALL,
        )
    assert threads.equals(ds)
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        procs = simulate_dataset(
            [box],
            crack_depths=depths[:2],
            snr_db=[20.0],
            realizations=1,
            rng=11,
            executor=pool,
            **SMALL,
        )
    serial = simulate_dataset(
        [box], crack_depths=depths[:2], snr_db=[20.0], realizations=1, rng=11, **SMALL
    )
    assert procs.equals(serial)


def test_round_trip_through_npz_is_exact(ds, tmp_path):
    path = save_dataset(tmp_path / "records.npz", ds)
    assert path.exists()
    back = load_dataset(path)
    assert back.equals(ds) and back is not ds
    for name in ("signals", "clean", *METADATA_FIELDS):
        a, b = getattr(ds, name), getattr(back, name)
        assert a.dtype == b.dtype, name
        np.testing.assert_array_equal(a, b)
    assert back.outputs == ds.outputs and back.options == ds.options
    # np.load never needs pickles for it
    with np.load(path, allow_pickle=False) as data:
        assert str(data["format"]) == "gearctrl.dataset"
    # a name without the suffix gets it (numpy.savez does the same)
    assert ds.save(tmp_path / "plain").name == "plain.npz"
    assert Dataset.load(tmp_path / "plain.npz").equals(ds)


def test_load_rejects_other_files(tmp_path, ds):
    np.savez(tmp_path / "other.npz", x=np.arange(3))
    with pytest.raises(ValueError, match="is not a gearctrl dataset"):
        load_dataset(tmp_path / "other.npz")
    path = ds.save(tmp_path / "v.npz")
    with np.load(path) as data:
        arrays = dict(data)
    arrays["version"] = np.array(99)
    np.savez(tmp_path / "v99.npz", **arrays)
    with pytest.raises(ValueError, match="format version 99"):
        load_dataset(tmp_path / "v99.npz")
    with pytest.raises(TypeError, match="ds must be a Dataset"):
        save_dataset(tmp_path / "x.npz", {"signals": 1})


def test_several_configurations_share_one_record_shape():
    ds = simulate_dataset(
        [(20, 30), (30, 45)],
        crack_depths=[0.0],
        snr_db=[10.0],
        realizations=1,
        rng=0,
        revolutions=1,
        input_speeds=[30.0, 45.0],
        oversample=2,
    )
    # first common multiple of 20 and 30 >= 2048: 2100 samples per revolution
    assert ds.signals.shape == (4, 1, 2100)
    assert ds.configuration.tolist() == ["20/30", "20/30", "30/45", "30/45"]
    np.testing.assert_array_equal(ds.input_speed_hz, [30.0, 45.0, 30.0, 45.0])
    np.testing.assert_array_equal(ds.fs_hz, 2100 * ds.input_speed_hz)
    np.testing.assert_array_equal(ds.n_pinion, [20, 20, 30, 30])


def test_validation(box):
    with pytest.raises(ValueError, match="at least one gearbox"):
        simulate_dataset([], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng=0)
    with pytest.raises(ValueError, match="crack_depths must be >= 0.0"):
        simulate_dataset([box], crack_depths=[-1e-3], snr_db=[10.0], realizations=1, rng=0)
    with pytest.raises(ValueError, match="snr_db has repeated values"):
        simulate_dataset([box], crack_depths=[0.0], snr_db=[10.0, 10.0], realizations=1, rng=0)
    with pytest.raises(ValueError, match="realizations must be an integer >= 1"):
        simulate_dataset([box], crack_depths=[0.0], snr_db=[10.0], realizations=0, rng=0)
    with pytest.raises(ValueError, match="unknown output 'y9'"):
        simulate_dataset(
            [box], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng=0, outputs=["y9"]
        )
    with pytest.raises(TypeError, match="rng must be an integer"):
        simulate_dataset([box], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng="seed")
    with pytest.raises(TypeError, match="concurrent.futures.Executor"):
        simulate_dataset(
            [box], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng=0, executor=map
        )
    with pytest.raises(TypeError, match="Gearbox objects or"):
        simulate_dataset(["19/48"], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng=0)
    with pytest.raises(ValueError, match="common multiple"):
        simulate_dataset(
            [box, (23, 35), (29, 44)], crack_depths=[0.0], snr_db=[10.0], realizations=1, rng=0
        )
    with pytest.raises(ValueError, match="needs fs >="):
        simulate_dataset(
            [box],
            crack_depths=[0.0],
            snr_db=[10.0],
            realizations=1,
            rng=0,
            points_per_revolution=76,  # 4 samples per mesh period of the 19-tooth pinion
            oversample=1,
        )
    with pytest.raises(ValueError, match="crack"):
        simulate_dataset(
            [box], crack_depths=[0.05], snr_db=[10.0], realizations=1, rng=0
        )  # 5 cm: deeper than the tooth
    with pytest.raises(ValueError, match="signals must have shape"):
        Dataset(
            signals=np.zeros((2, 3)),
            clean=np.zeros((1, 3)),
            outputs=("y1",),
            configuration=[],
            n_pinion=[],
            n_gear=[],
            input_speed_hz=[],
            crack_depth_m=[],
            crack_fraction=[],
            snr_db=[],
            record=[],
            fs_hz=[],
            seed=[],
            case=[],
            options={},
        )
