"""The study store under faults: kills, interrupts, tampering, concurrent writers, bad files.

Each test runs a tiny study (one configuration, three crack depths, one SNR, two
realisations, two revolutions: three cases), some in subprocesses that are killed
while a case is running.
"""

import concurrent.futures as cf
import json
import logging
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import gearctrl as gc
from gearctrl.study import store as store_mod
from gearctrl.study.store import ResultStore, StoreIntegrityError, StoreWarning

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

SPEC = dict(
    crack_depths=[0.0, 0.5e-3, 1.0e-3],
    snr_db=[10.0],
    indicators=["rms"],
    realizations=2,
    revolutions=2,
    points_per_revolution=1026,  # 54 samples per mesh period of the 19-tooth pinion
    rng=3,
    progress=False,
)
N_CASES = 3

# Run by a subprocess: the study on a store, with each case logged ("pid depth") to a
# marker file when it starts. FAULT_MODE "hang": every cracked case sleeps for a minute
# (to be killed); "slow": each case takes 0.3 s longer (so that two runs overlap). The
# settings come from the environment, which pool workers of every start method inherit.
SCRIPT = textwrap.dedent(
    """
    import concurrent.futures as cf, json, multiprocessing, os, signal, sys, time
    import gearctrl as gc
    from gearctrl.study import run as study

    # a shell's background job starts with SIGINT ignored, and so would this script:
    # the test interrupts it, so Python's own handler is put back
    signal.signal(signal.SIGINT, signal.default_int_handler)

    MODE, MARKER = os.environ["FAULT_MODE"], os.environ["FAULT_MARKER"]
    real = study._run_case

    def case(c):
        with open(MARKER, "a") as fh:
            fh.write(f"{os.getpid()} {c.crack_depth!r}\\n")
        if MODE == "hang" and c.crack_depth > 0:
            time.sleep(60)
        if MODE == "slow":
            time.sleep(0.3)
        return real(c)

    if __name__ == "__main__":
        executor, db, out = sys.argv[1:4]
        spec = json.loads(sys.argv[4])
        study._run_case = case
        if executor == "serial":
            res = gc.run_study([gc.baseline()], store=db, **spec)
        else:
            ctx = multiprocessing.get_context(executor)
            with cf.ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
                res = gc.run_study([gc.baseline()], store=db, executor=pool, **spec)
        res.to_csv(out)
        with open(out + ".json", "w") as fh:
            json.dump({"n_computed": res.n_computed, "n_reused": res.n_reused}, fh)
    """
)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The CSV bytes of an uninterrupted run without a store."""
    path = tmp_path_factory.mktemp("ref") / "ref.csv"
    gc.run_study([gc.baseline()], **SPEC).to_csv(path)
    return path.read_bytes()


def _start(tmp_path, name, mode, executor="serial", db=None):
    script = tmp_path / "study_script.py"
    script.write_text(SCRIPT)
    db = db or tmp_path / "study.sqlite"
    out = tmp_path / f"{name}.csv"
    marker = tmp_path / f"{name}.started"
    marker.touch()
    # the gearctrl under test, wherever the subprocess starts
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(Path(gc.__file__).parents[1]), os.environ.get("PYTHONPATH", "")]),
        "FAULT_MODE": mode, "FAULT_MARKER": str(marker)}
    # output to a file, not a pipe: orphaned workers would hold a pipe open
    with open(tmp_path / f"{name}.stderr", "wb") as err:
        proc = subprocess.Popen(
            [sys.executable, str(script), executor, str(db), str(out), json.dumps(SPEC)],
            stdout=subprocess.DEVNULL, stderr=err, env=env,
        )
    proc.stderr_path = tmp_path / f"{name}.stderr"
    return proc, out, marker


def _started(marker):
    return [line.split() for line in Path(marker).read_text().splitlines()]


def _wait_until(predicate, proc, timeout=20.0):
    end = time.monotonic() + timeout
    while not predicate():
        if proc.poll() is not None:
            raise AssertionError(f"study ended early: {proc.stderr_path.read_text()}")
        if time.monotonic() > end:
            proc.kill()
            raise AssertionError("the study did not reach the point to interrupt it")
        time.sleep(0.05)


def _n_rows(db):
    if not Path(db).exists():
        return 0
    con = sqlite3.connect(db)
    try:
        return con.execute("SELECT COUNT(*) FROM cases").fetchone()[0]
    except sqlite3.OperationalError:  # the tables are not made yet
        return 0
    finally:
        con.close()


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_killed_or_interrupted_study_resumes_with_identical_bytes(tmp_path, reference, sig):
    db = tmp_path / "study.sqlite"
    proc, _, marker = _start(tmp_path, "killed", "hang")
    # the healthy case is stored and the first cracked one is running
    _wait_until(lambda: len(_started(marker)) == 2 and _n_rows(db) == 1, proc)
    proc.send_signal(sig)
    proc.wait(timeout=20)
    assert proc.returncode != 0
    resumed = gc.run_study([gc.baseline()], store=db, **SPEC)
    assert (resumed.n_computed, resumed.n_reused) == (N_CASES - 1, 1)
    resumed.to_csv(tmp_path / "resumed.csv")
    assert (tmp_path / "resumed.csv").read_bytes() == reference
    with ResultStore(db) as store:
        assert len(store) == N_CASES
        # the dead run's claim was taken over, and the finished run left none
        assert store._con.execute("SELECT COUNT(*) FROM claims").fetchone()[0] == 0


@pytest.mark.parametrize("start_method", [
    "fork", pytest.param("forkserver", marks=pytest.mark.slow)])  # a server costs seconds
def test_pool_workers_exit_when_the_parent_is_killed(tmp_path, reference, start_method):
    db = tmp_path / "study.sqlite"
    proc, _, marker = _start(tmp_path, "pool", "hang", executor=start_method)
    # both workers are inside a (hanging) cracked case, the healthy one is stored
    _wait_until(lambda: len(_started(marker)) == 3 and _n_rows(db) == 1, proc)
    workers = {int(pid) for pid, _ in _started(marker)}
    assert len(workers) == 2 and proc.pid not in workers
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=20)
    end = time.monotonic() + 5.0
    while any(store_mod._pid_alive(p) for p in workers) and time.monotonic() < end:
        time.sleep(0.05)
    alive = [p for p in workers if store_mod._pid_alive(p)]
    for p in alive:  # do not leave them behind if the test fails
        os.kill(p, signal.SIGKILL)
    assert not alive, f"pool workers {alive} outlived their killed parent"
    resumed = gc.run_study([gc.baseline()], store=db, **SPEC)
    assert (resumed.n_computed, resumed.n_reused) == (N_CASES - 1, 1)
    assert resumed.to_csv().encode() == reference


def test_two_concurrent_writers_compute_each_case_once(tmp_path, reference):
    db = tmp_path / "shared.sqlite"
    runs = [_start(tmp_path, name, "slow", db=db) for name in ("a", "b")]
    for proc, _, _ in runs:
        proc.wait(timeout=60)
        assert proc.returncode == 0, proc.stderr_path.read_text()
    computed = [line[1] for _, _, marker in runs for line in _started(marker)]
    assert sorted(computed) == sorted(repr(d) for d in SPEC["crack_depths"])
    counts = [json.loads(Path(f"{out}.json").read_text()) for _, out, _ in runs]
    assert sum(c["n_computed"] for c in counts) == N_CASES
    assert all(c["n_computed"] + c["n_reused"] == N_CASES for c in counts)
    for _, out, _ in runs:
        assert out.read_bytes() == reference


# -- tampering and versions -------------------------------------------------------------
def _stored(db):
    gc.run_study([gc.baseline()], store=db, **SPEC)
    con = sqlite3.connect(db)
    rows = con.execute("SELECT key, result, checksum FROM cases ORDER BY key").fetchall()
    return con, rows


def _change_a_digit(text):
    i = next(i for i, ch in enumerate(text) if ch in "123456789")
    return text[:i] + str(int(text[i]) % 9 + 1) + text[i + 1:]


def test_a_changed_digit_is_detected_naming_file_and_key(tmp_path):
    db = tmp_path / "study.sqlite"
    con, rows = _stored(db)
    key, result, _ = rows[1]
    con.execute("UPDATE cases SET result = ? WHERE key = ?", (_change_a_digit(result), key))
    con.commit()
    con.close()
    with pytest.raises(StoreIntegrityError, match="checksum") as err:
        gc.run_study([gc.baseline()], store=db, **SPEC)
    assert str(db) in str(err.value) and key in str(err.value)


@pytest.mark.parametrize("columns", ["result", "result, checksum"])
def test_two_swapped_rows_are_detected(tmp_path, columns):
    db = tmp_path / "study.sqlite"
    con, rows = _stored(db)
    (k1, r1, c1), (k2, r2, c2) = rows[:2]
    values = {"result": (r1, r2), "result, checksum": ((r1, c1), (r2, c2))}[columns]
    sets = ", ".join(f"{c.strip()} = ?" for c in columns.split(","))
    first, second = (v if isinstance(v, tuple) else (v,) for v in values)
    con.execute(f"UPDATE cases SET {sets} WHERE key = ?", (*second, k1))
    con.execute(f"UPDATE cases SET {sets} WHERE key = ?", (*first, k2))
    con.commit()
    con.close()
    with pytest.raises(StoreIntegrityError, match=str(db)):
        gc.run_study([gc.baseline()], store=db, **SPEC)


def test_recompute_mode_warns_drops_and_recomputes(tmp_path, reference):
    db = tmp_path / "study.sqlite"
    con, rows = _stored(db)
    key, result, _ = rows[0]
    con.execute("UPDATE cases SET result = ? WHERE key = ?", (_change_a_digit(result), key))
    con.commit()
    con.close()
    with ResultStore(db, on_corrupt="recompute") as store:
        with pytest.warns(StoreWarning, match=key):
            res = gc.run_study([gc.baseline()], store=store, **SPEC)
    assert (res.n_computed, res.n_reused) == (1, N_CASES - 1)
    assert res.to_csv().encode() == reference


def test_results_of_another_gearctrl_version_are_recomputed(tmp_path, monkeypatch, caplog,
                                                            reference):
    db = tmp_path / "study.sqlite"
    monkeypatch.setattr(store_mod, "_VERSION", "0.0.1")
    gc.run_study([gc.baseline()], store=db, **SPEC)
    monkeypatch.undo()
    with caplog.at_level(logging.WARNING, logger="gearctrl.study.store"):
        res = gc.run_study([gc.baseline()], store=db, **SPEC)
    assert (res.n_computed, res.n_reused) == (N_CASES, 0)
    assert "0.0.1: 3" in caplog.text and str(db) in caplog.text
    # the version keys the store, not the noise: the numbers are the same
    assert res.to_csv().encode() == reference
    again = gc.run_study([gc.baseline()], store=db, **SPEC)
    assert (again.n_computed, again.n_reused) == (0, N_CASES)


# -- claims ---------------------------------------------------------------------------------
def test_claims_of_live_owners_hold_and_of_dead_or_silent_ones_are_taken_over(tmp_path):
    db = tmp_path / "claims.sqlite"
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    with ResultStore(db) as a, ResultStore(db, claim_timeout=0.5) as b:
        assert a.claim(["k1", "k2"], limit=1) == ["k1"]
        assert b.claim(["k1"]) == []  # a is alive
        with a._transaction():
            a._con.execute("UPDATE claims SET pid = ? WHERE key = 'k1'", (dead.pid,))
        assert b.claim(["k1"]) == ["k1"]  # its owner's process is gone
        assert a.claim(["k2"]) == ["k2"]
        time.sleep(0.6)
        assert b.claim(["k2"]) == ["k2"]  # silent for longer than b's timeout
        b.put({"x": 1}, 1.0)
        assert a.claim([b.key({"x": 1})]) == []  # finished: nothing to claim


def test_a_waiting_run_reads_the_cases_another_owner_finishes(tmp_path, monkeypatch,
                                                              reference):
    from gearctrl.study import run as study_mod

    donor = tmp_path / "donor.sqlite"  # the cases' parameters and results
    gc.run_study([gc.baseline()], store=donor, **SPEC)
    with ResultStore(donor) as store:
        rows = [(json.loads(p), json.loads(r))
                for p, r in store._con.execute("SELECT params, result FROM cases")]
    db = tmp_path / "study.sqlite"
    other = ResultStore(db)  # a live owner: this process, another store
    assert len(other.claim([other.key(p) for p, _ in rows])) == N_CASES

    def must_not_run(params):  # pragma: no cover - the other owner computes
        raise AssertionError("computed a case claimed by a live owner")

    monkeypatch.setattr(study_mod, "_run_case", must_not_run)
    try:
        with cf.ThreadPoolExecutor(1) as thread:
            waiting = thread.submit(gc.run_study, [gc.baseline()], store=db, **SPEC)
            time.sleep(0.3)
            assert not waiting.done()  # it waits for the live claims
            for params, result in rows:
                other.put(params, result)
            res = waiting.result(timeout=30)
    finally:
        other.close()
    assert (res.n_computed, res.n_reused) == (0, N_CASES)
    assert res.to_csv().encode() == reference


# -- files that are not a store, and bad arguments ------------------------------------------
def test_a_directory_is_refused(tmp_path):
    with pytest.raises(ValueError, match="is a directory; expected a gearctrl study store"):
        gc.run_study([gc.baseline()], store=tmp_path, **SPEC)


def test_a_file_that_is_not_sqlite_is_refused(tmp_path):
    path = tmp_path / "notes.sqlite"
    path.write_text("these are my notes\n")
    with pytest.raises(ValueError, match=r"notes\.sqlite' is not an SQLite file"):
        gc.run_study([gc.baseline()], store=path, **SPEC)


def test_a_truncated_store_is_refused(tmp_path):
    path = tmp_path / "study.sqlite"
    with ResultStore(path) as store:
        for i in range(200):  # several pages
            store.put({"i": i}, {"values": [float(i)] * 50})
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="study.sqlite") as err:
        ResultStore(path)
    assert "expected a gearctrl study store" in str(err.value)
    assert not isinstance(err.value, sqlite3.Error)
    path.write_bytes(data[:10])  # not even the header
    with pytest.raises(ValueError, match="is not an SQLite file"):
        ResultStore(path)


def test_a_foreign_database_and_other_schemas_are_refused(tmp_path):
    foreign = tmp_path / "people.db"
    con = sqlite3.connect(foreign)
    con.execute("CREATE TABLE people (name TEXT)")
    con.commit()
    con.close()
    before = foreign.read_bytes()
    with pytest.raises(ValueError, match="another program.*people"):
        ResultStore(foreign)
    assert foreign.read_bytes() == before  # refused, and left as it was
    old = tmp_path / "old.sqlite"  # the unverified store of gearctrl 0.1.0
    con = sqlite3.connect(old)
    con.execute("CREATE TABLE cases (key TEXT PRIMARY KEY, params TEXT, result TEXT)")
    con.commit()
    con.close()
    with pytest.raises(ValueError, match="schema 1"):
        ResultStore(old)
    future = tmp_path / "future.sqlite"
    ResultStore(future).close()
    con = sqlite3.connect(future)
    con.execute("UPDATE meta SET value = '99' WHERE name = 'schema'")
    con.commit()
    con.close()
    with pytest.raises(ValueError, match="schema '99'; expected .* schema 2"):
        ResultStore(future)


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("store", 3, r"store must be None, a path .* or a ResultStore, got 3 \(int\)"),
        ("store", ["a.sqlite"], r"store must be .*got \['a.sqlite'\] \(list\)"),
        ("executor", "pool", r"executor must be None \(serial\) or a concurrent.futures"
                             r".Executor.*got 'pool' \(str\)"),
    ],
)
def test_bad_store_and_executor_arguments_name_field_value_and_allowed(field, value, match):
    with pytest.raises(TypeError, match=match):
        gc.run_study([gc.baseline()], **{**SPEC, field: value})


def test_bad_store_options_are_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown on_corrupt 'ignore'; allowed: error, recompute"):
        ResultStore(tmp_path / "s.sqlite", on_corrupt="ignore")
    with pytest.raises(ValueError, match="claim_timeout must be a number > 0"):
        ResultStore(tmp_path / "s.sqlite", claim_timeout=0)
