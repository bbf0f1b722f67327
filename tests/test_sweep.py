"""runlab.sweep: any experiment over a grid, same results whatever the worker count."""

from __future__ import annotations

import pytest

from runlab.errors import InvalidParameter
from runlab.experiments.secer_cinar import slip_demo
from runlab.sweep import sweep


def test_the_same_summaries_in_one_and_in_two_processes():
    grid = [slip_demo.DemoConfig(steps_per_phase=n) for n in (1, 2, 1)]
    one = sweep(slip_demo, grid)
    two = sweep("runlab.experiments.secer_cinar.slip_demo", grid, jobs=2)
    drop = lambda s: {k: v for k, v in s.items() if k != "wall_time_s"}  # noqa: E731
    assert [drop(s) for s in one] == [drop(s) for s in two]
    assert [s["steps_completed"] for s in one] == [5, 10, 5]
    assert one[0]["apex_height_m"] == one[2]["apex_height_m"]  # deterministic


def test_bad_worker_count():
    with pytest.raises(InvalidParameter, match="jobs"):
        sweep(slip_demo, [slip_demo.FAST], jobs=0)


# ------------------------------------------------------------------ store, resume, Dask
import json  # noqa: E402
import os  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from runlab.sweep import point_key, run_grid  # noqa: E402
from support.signals import default_sigint  # noqa: E402
from support.sweep_probe import ProbeConfig  # noqa: E402

PROBE = "support.sweep_probe"
TESTS = str(Path(__file__).parent)


def _grid(log, n=10, sleep=0.0, fail=()):
    return [ProbeConfig(float(i), str(log), sleep, i in fail) for i in range(n)]


def test_every_point_is_stored_atomically_and_keyed_by_its_config(tmp_path):
    grid = _grid(tmp_path / "log", 4)
    res = run_grid(PROBE, grid, store=tmp_path / "store")
    files = sorted((tmp_path / "store").glob("*.json"))
    assert [f.stem for f in files] == sorted(point_key(PROBE, c) for c in grid)
    rec = json.loads(files[0].read_text())
    assert set(rec) >= {"key", "module", "config", "version", "status", "summary"}
    assert [r.summary["y"] for r in res] == [i**2 + 0.5 for i in range(4)]
    assert not list((tmp_path / "store").glob(".*.tmp"))  # no half-written files left
    # A changed config is another point.
    assert point_key(PROBE, grid[0]) != point_key(PROBE, ProbeConfig(0.0, str(grid[0].log), 1.0))


def test_a_failing_point_is_recorded_and_the_sweep_goes_on(tmp_path):
    res = run_grid(PROBE, _grid(tmp_path / "log", 4, fail=(1,)), store=tmp_path / "s", jobs=2)
    assert [r.status for r in res] == ["ok", "error", "ok", "ok"]
    assert res[1].error["type"] == "ValueError" and "x = 1.0" in res[1].error["message"]
    stored = json.loads((tmp_path / "s" / f"{res[1].key}.json").read_text())
    assert stored["status"] == "error"
    with pytest.raises(RuntimeError, match="ValueError: probe failed"):
        sweep(PROBE, _grid(tmp_path / "log2", 3, fail=(2,)))
    assert len((tmp_path / "log2").read_text().split()) == 3  # every point still ran


def test_a_killed_sweep_resumes_without_recomputing_a_finished_point(tmp_path):
    store, log = tmp_path / "store", tmp_path / "log"
    code = (f"import sys; sys.path.insert(0, {TESTS!r})\n"
            "from runlab.sweep import run_grid\n"
            "from support.sweep_probe import ProbeConfig\n"
            f"run_grid({PROBE!r}, [ProbeConfig(float(i), {str(log)!r}, 0.25) for i in "
            f"range(12)], store={str(store)!r})\n")  # fmt: skip
    proc = subprocess.Popen([sys.executable, "-c", code])
    deadline = time.time() + 60
    while len(list(store.glob("*.json"))) < 4 and time.time() < deadline:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    finished = {f.stem for f in store.glob("*.json")}
    assert 4 <= len(finished) < 12
    runs_before = len(log.read_text().split())
    res = run_grid(PROBE, _grid(log, 12, 0.25), store=store, resume=True)
    new_runs = log.read_text().split()[runs_before:]
    assert len(new_runs) == 12 - len(finished)
    assert all(r.cached == (r.key in finished) for r in res)
    fresh = run_grid(PROBE, _grid(tmp_path / "l2", 12))
    assert [r.summary for r in res] == [r.summary for r in fresh]


def test_a_dask_cluster_gives_the_same_table(tmp_path):
    from distributed import Client, LocalCluster

    grid = _grid(tmp_path / "log", 6)
    local = run_grid(PROBE, grid)
    sys.path.insert(0, TESTS)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:  # fmt: skip
        client.run(lambda p: sys.path.insert(0, p) if p not in sys.path else None, TESTS)
        on_dask = run_grid(PROBE, grid, scheduler=cluster.scheduler_address,
                           store=tmp_path / "store")  # fmt: skip
        assert len(client.scheduler_info()["workers"]) == 2
    assert [r.summary for r in on_dask] == [r.summary for r in local]
    assert len(list((tmp_path / "store").glob("*.json"))) == 6


def test_a_points_own_runlab_error_stays_a_runlab_error(tmp_path):
    from runlab.errors import RunlabError

    bug = ProbeConfig(0.0, str(tmp_path / "log"), fail=True)
    refusal = ProbeConfig(1.0, str(tmp_path / "log"), fail="runlab")
    with pytest.raises(RuntimeError, match="ValueError"):
        sweep(PROBE, [bug])
    with pytest.raises(RunlabError, match="InvalidParameter"):
        sweep(PROBE, [refusal])


@pytest.mark.parametrize("jobs", [1, 2])
def test_an_interrupt_inside_a_point_stops_the_sweep_it_is_not_a_points_error(tmp_path, jobs):
    """Ctrl-C inside a compiled call reaches Python as a SystemError caused by the
    KeyboardInterrupt; recorded as the point's error, the sweep would go on (and the
    Ctrl-C be lost). It stops the sweep, as a KeyboardInterrupt; later points never run."""
    grid = [ProbeConfig(0.0, str(tmp_path / "log"), fail="interrupt")]
    grid += [ProbeConfig(float(i), str(tmp_path / "log"), 0.5) for i in range(1, 7)]
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        run_grid(PROBE, grid, jobs=jobs, store=tmp_path / "store")
    assert time.perf_counter() - t0 < 2.5  # not the 3 s of the points after it
    assert len((tmp_path / "log").read_text().split()) < len(grid)
    assert not list((tmp_path / "store").glob("*.json"))  # nothing stored as an error


def test_ctrl_c_stops_a_parallel_sweep_at_once_without_worker_tracebacks(tmp_path):
    """Ctrl-C at a terminal signals the whole process group: the workers ignore it, the
    parent cancels the pending points and stops the workers (which sleep 60 s a point)."""
    log = tmp_path / "log"
    code = (f"import sys; sys.path.insert(0, {TESTS!r})\n"
            "from runlab.sweep import run_grid\n"
            "from support.sweep_probe import ProbeConfig\n"
            "try:\n"
            f"    run_grid({PROBE!r}, [ProbeConfig(float(i), {str(log)!r}, 60.0) for i in "
            "range(8)], jobs=2)\n"
            "except KeyboardInterrupt:\n"
            "    sys.stderr.write('interrupted\\n')\n"
            "    raise SystemExit(130)\n")  # fmt: skip
    proc = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=default_sigint)  # fmt: skip
    deadline = time.time() + 60
    while (not log.exists() or len(log.read_text().split()) < 2) and time.time() < deadline:
        time.sleep(0.05)  # both workers are inside a point
    t0 = time.perf_counter()
    os.killpg(proc.pid, signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["interrupted"], err
    assert time.perf_counter() - t0 < 10.0
    assert len(log.read_text().split()) == 2  # no pending point started after the Ctrl-C
