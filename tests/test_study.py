"""Studies: reproducibility, executors, the resumable store and spec validation."""

import concurrent.futures as cf

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gearctrl as gc
from gearctrl.study import ResultStore
from gearctrl.study import result as result_mod
from gearctrl.study import run as study_mod

SMALL = dict(
    crack_depths=[0.0, 0.5e-3, 1.0e-3, 2.0e-3],
    snr_db=[20.0, 0.0],
    indicators=["rms", "kurtosis", "dwt_rms", "fm4"],
    dwt_levels=[2, 4],
    realizations=3,
    revolutions=4,
    points_per_revolution=1026,  # 54 samples per mesh period of the 19-tooth pinion
    progress=False,
)


@pytest.fixture(scope="module")
def serial():
    return gc.run_study([gc.baseline()], rng=7, **SMALL)


def test_table_shape_and_options(serial):
    n_ind = 2 + 2 + 1  # rms, kurtosis, dwt_rms at two levels, fm4
    assert len(serial.rows) == 4 * 2 * 3 * n_ind
    assert serial.n_computed == 4 and serial.n_reused == 0
    assert set(serial.columns) >= {"crack_depth_m", "snr_db", "indicator", "level", "value"}
    assert serial.options["revolutions"] == 4
    assert serial.options["points_per_revolution"] == 1026
    depths, values = serial.values(configuration="19/48", input_speed=30.0, snr_db=20.0,
                                   indicator="dwt_rms", level=4)
    np.testing.assert_array_equal(depths, SMALL["crack_depths"])
    assert values.shape == (3, 4) and np.all(np.isfinite(values))


def test_same_seed_same_csv_other_seed_other_numbers(serial):
    again = gc.run_study([gc.baseline()], rng=7, **SMALL)
    assert again.to_csv() == serial.to_csv()
    other = gc.run_study([gc.baseline()], rng=8, **SMALL)
    assert other.to_csv() != serial.to_csv()
    # the noise-free values do not depend on the seed
    assert other.clean == serial.clean


def test_process_pool_equals_serial(serial):
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        par = gc.run_study([gc.baseline()], rng=7, executor=pool, **SMALL)
    assert par.to_csv() == serial.to_csv()


@pytest.mark.slow  # a local cluster takes seconds to start; the threads executor is tested above
def test_dask_local_cluster_equals_serial(serial):
    distributed = pytest.importorskip("distributed")
    import dask

    # Dask's nanny starts workers with OPENBLAS_NUM_THREADS=1 (and OMP, MKL); some BLAS
    # builds (OpenBLAS 0.3.27 of numpy 2.0) round differently with another thread
    # count, so the workers keep the BLAS threads of this process, as pool workers do
    environ = dask.config.get("distributed.nanny.pre-spawn-environ")
    same_blas = {k: v for k, v in environ.items() if not k.endswith("_NUM_THREADS")}
    with (
        dask.config.set({"distributed.nanny.pre-spawn-environ": same_blas}),
        distributed.Client(
            # a free port for the dashboard: another cluster on the machine may hold 8787
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as client,
    ):
        res = gc.run_study([gc.baseline()], rng=7, executor=client.get_executor(), **SMALL)
    assert res.to_csv() == serial.to_csv()


def test_interrupted_run_resumes_with_the_same_table(tmp_path, monkeypatch, serial):
    db = tmp_path / "study.sqlite"
    real = study_mod._run_case
    calls = {"n": 0}

    def flaky(params):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt("simulated crash")
        return real(params)

    monkeypatch.setattr(study_mod, "_run_case", flaky)
    with pytest.raises(KeyboardInterrupt):
        gc.run_study([gc.baseline()], rng=7, store=db, **SMALL)
    with ResultStore(db) as store:
        assert len(store) == 2  # the two finished cases survived the crash
    monkeypatch.setattr(study_mod, "_run_case", real)
    resumed = gc.run_study([gc.baseline()], rng=7, store=db, **SMALL)
    assert resumed.n_computed == 2 and resumed.n_reused == 2
    assert resumed.to_csv() == serial.to_csv()
    # a changed parameter never reuses a stale result
    changed = gc.run_study([gc.baseline()], rng=7, store=db, **{**SMALL, "revolutions": 5})
    assert changed.n_computed == 4 and changed.n_reused == 0


def test_sensitivity_table(serial):
    table = serial.sensitivity_table(snr_db=20.0)
    names = {(row["indicator"], row["level"]) for row in table}
    assert ("rms", 0) in names and ("dwt_rms", 4) in names
    for row in table:
        assert -1.0 <= row["mean"] <= 1.0
        assert row["interval"][0] <= row["mean"] <= row["interval"][1] + 1e-12


def test_sensitivity_table_rows_equal_one_call_per_selection(serial, monkeypatch):
    """The table calls sensitivity once per batch of selections on the same sizes
    (and at most result._BATCH of them a call); each row is what a call of its own
    selection gives: the same bootstrap resamples, the sums to rounding."""
    from gearctrl.metrics import sensitivity

    monkeypatch.setattr(result_mod, "_BATCH", 3)  # the chunking, on a small table
    for row in serial.sensitivity_table():
        depths, vals = serial.values(configuration=row["configuration"],
                                     input_speed=row["input_speed_hz"],
                                     snr_db=row["snr_db"], indicator=row["indicator"],
                                     level=row["level"])
        alone = sensitivity(depths, vals, constant="zero")
        assert row["per_realization"] == tuple(float(v) for v in alone.per_realization)
        assert row["interval"] == tuple(float(v) for v in alone.interval)
        np.testing.assert_allclose([row["mean"], row["sd"], *row["bootstrap_interval"]],
                                   [alone.mean, alone.sd, *alone.bootstrap_interval],
                                   rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (dict(indicators=["rms", "spectral_kurtosis"]), "unknown indicator"),
        (dict(crack_depths=[0.0, -1e-3]), "crack_depths must be >= 0"),
        (dict(crack_depths=[]), "crack_depths must be a non-empty"),
        (dict(snr_db=[np.inf]), "snr_db must be finite"),
        (dict(snr_db=[float("nan")]), "snr_db must be finite"),
        (dict(realizations=0), "realizations must be an integer >= 1"),
        (dict(crack_depths=[0.0, 0.1]), "depth"),
    ],
)
def test_bad_specs_are_rejected_before_work(monkeypatch, change, match):
    def boom(params):  # pragma: no cover - must not run
        raise AssertionError("work started")

    monkeypatch.setattr(study_mod, "_run_case", boom)
    with pytest.raises(ValueError, match=match):
        gc.run_study([gc.baseline()], **{**SMALL, **change})


def test_empty_configurations_rejected():
    with pytest.raises(ValueError, match="at least one gearbox"):
        gc.run_study([], **SMALL)


def test_default_sampling_leaves_a_healthy_residual_empty():
    # with a whole number of samples per mesh period and the anti-aliasing filter, the
    # healthy pair (response periodic in the mesh period) has no residual; a crack does
    res = gc.run_study([gc.configuration(20, 30)], crack_depths=[0.0, 2e-3], snr_db=[30.0],
                       indicators=["rms"], realizations=2, revolutions=2, progress=False)
    clean = {r[2]: r[5] for r in res.clean}
    assert clean[0.0] < 1e-3 * clean[2e-3]
    # a rate that is not a multiple of the tooth count would leak the mesh harmonics
    # into the residual (RMS 2.26 against 1.3e-4): the rule refuses it with the nearest
    # valid rates
    with pytest.raises(ValueError, match="multiple of the pinion tooth count 20.*2040 and 2060"):
        gc.run_study([gc.configuration(20, 30)], crack_depths=[0.0, 2e-3], snr_db=[30.0],
                     indicators=["rms"], realizations=2, revolutions=2, progress=False,
                     points_per_revolution=2048, oversample=1)


def test_to_pandas_and_csv_hold_the_same_table(serial, tmp_path):
    pd = pytest.importorskip("pandas")
    frame = serial.to_pandas()
    assert list(frame.columns) == list(result_mod.COLUMNS)
    assert len(frame) == len(serial.rows)
    path = tmp_path / "study.csv"
    serial.to_csv(path)
    # before pandas 3 the default C float parser may be off by one ulp (2.2.2: 13 of 120
    # values); the CSV holds repr-exact floats, so read them back exactly (pandas 3
    # does by default, and deprecates the option)
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    back = pd.read_csv(path, **exact)
    np.testing.assert_array_equal(back["value"].to_numpy(), frame["value"].to_numpy())


def test_sensitivity_table_auc_per_level(serial):
    row = next(r for r in serial.sensitivity_table(snr_db=20.0) if r["indicator"] == "rms")
    assert sorted(row["auc"]) == SMALL["crack_depths"][1:]
    assert row["auc_smallest"] == row["auc"][SMALL["crack_depths"][1]]
    assert all(0.0 <= a <= 1.0 for a in row["auc"].values())


# -- physics: the indicators see the crack ------------------------------------------------
@pytest.fixture(scope="module")
def crack_sweep():
    box = gc.configuration(20, 30)
    q1 = gc.Crack.centre_line_depth(box.pair)
    fractions = [0.0, 0.25, 0.5, 1.0]
    res = gc.run_study([box], crack_depths=[f * q1 for f in fractions], snr_db=[20.0],
                       indicators=["rms", "dwt_rms"], dwt_levels=[1, 2, 3, 4],
                       realizations=6, revolutions=8, rng=3, progress=False)
    return res, fractions


def _clean(res, indicator, level):
    rows = [r for r in res.clean if r[3] == indicator and r[4] == level]
    return np.array([r[5] for r in sorted(rows, key=lambda r: r[2])])


def test_residual_rms_and_dwt_rms_rise_with_crack_depth(crack_sweep):
    res, _ = crack_sweep
    # noise-free: a healthy pair leaves (almost) nothing in the residual, and a deeper
    # crack softens its tooth more, so the residual in its mesh cycles grows
    rms = _clean(res, "rms", 0)
    assert np.all(np.diff(rms) > 0)
    assert rms[0] < 1e-3 * rms[-1]
    best = max(range(1, 5), key=lambda lv: _clean(res, "dwt_rms", lv)[-1])
    assert np.all(np.diff(_clean(res, "dwt_rms", best)) > 0)
    # with noise the trend survives in the mean over realisations
    depths, values = res.values(configuration="20/30", input_speed=30.0, snr_db=20.0,
                                indicator="rms")
    assert np.all(np.diff(values.mean(axis=0)) > 0)


def test_the_window_follows_the_cracked_tooth():
    # the same crack on tooth 7: the window must move with it, so the noise-free residual
    # RMS is the same as on tooth 0 (the crack's own mesh cycles), not the healthy value;
    # "the same" up to the stiffness curve's 4096 samples, which do not fall on the same
    # phases of tooth 7 as of tooth 0 (4096 / 20 is not an integer)
    box = gc.configuration(20, 30)
    depth = 0.5 * gc.Crack.centre_line_depth(box.pair)
    common = dict(crack_depths=[0.0, depth], snr_db=[30.0], indicators=["rms"],
                  realizations=2, revolutions=2, rng=0, progress=False)
    on0 = _clean(gc.run_study([box], **common), "rms", 0)
    on7 = _clean(gc.run_study([box], crack_tooth=7, **common), "rms", 0)
    assert on7[1] == pytest.approx(on0[1], rel=1e-3)
    assert on7[1] > 100 * on7[0]


# -- properties (hypothesis): seeds -------------------------------------------------------
_TINY = dict(snr_db=[10.0], indicators=["rms"], realizations=2, revolutions=2,
             points_per_revolution=1026, progress=False)


@settings(max_examples=4, deadline=None)
@given(seed=st.integers(0, 2**32),
       extra=st.floats(0.2e-3, 1.5e-3).filter(lambda d: abs(d - 1e-3) > 1e-9))
def test_same_spec_same_table_and_cases_do_not_share_noise(seed, extra):
    box = gc.baseline()
    one = gc.run_study([box], crack_depths=[1e-3], rng=seed, **_TINY)
    again = gc.run_study([box], crack_depths=[1e-3], rng=seed, **_TINY)
    assert again.rows == one.rows
    # adding a case to the sweep leaves the noise of the others unchanged
    more = gc.run_study([box], crack_depths=[extra, 1e-3], rng=seed, **_TINY)
    assert [r for r in more.rows if r[2] == 1e-3] == list(one.rows)
