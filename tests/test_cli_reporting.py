"""The CLI tells the user what happened: summaries, version, exit codes, early path checks,
conflicting flags and progress off a terminal (issue 12's reproducers, one test each)."""

from __future__ import annotations

import json

import pytest

from runlab import __version__
from runlab.cli import build_parser, main
from support.signals import default_sigint, python_sigint


def _one_error_line(err: str, *words: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("runlab: error:"), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"runlab {__version__}"


def test_exit_codes_are_documented():
    text = build_parser().format_help()
    for code in ("0", "1", "2", "3", "130"):
        assert f"{code} " in text
    assert "bad input" in text and "failed physically" in text


@pytest.mark.parametrize("make", ["file", "under_file", "under_dev_null"])
def test_bad_out_fails_before_any_work(tmp_path, capsys, make):
    f = tmp_path / "a_file"
    f.write_text("x")
    out = {"file": f, "under_file": f / "x", "under_dev_null": "/dev/null/x"}[make]
    rc = main(["slip", "run", "--steps", "1", "--out", str(out)])
    assert rc == 2
    _one_error_line(capsys.readouterr().err, "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


@pytest.mark.parametrize("name", ["a.avi", "a.mp4"])
def test_bad_animation_path_fails_before_the_run(tmp_path, capsys, monkeypatch, name):
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda _: False)
    rc = main(["biped", "run", "--steps", "1", "--out", str(tmp_path / "o"),
               "--animate", str(tmp_path / name)])  # fmt: skip
    assert rc == 2
    _one_error_line(capsys.readouterr().err, "--animate", ".gif")
    assert list((tmp_path / "o").iterdir()) == []


def test_unknown_figure_format_fails_before_the_run(tmp_path, capsys):
    rc = main(["bid", "run", "--scenario", "accelerate", "--fast", "--out", str(tmp_path),
               "--plot", str(tmp_path / "x.xyz")])  # fmt: skip
    assert rc == 2
    _one_error_line(capsys.readouterr().err, "--plot", ".png")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("cmd", "limit"), [(["slip", "run"], "10000"),
                                            (["biped", "run"], "1000")])  # fmt: skip
@pytest.mark.parametrize("steps", ["1000000", "99999999999999999999"])
def test_step_counts_have_a_documented_maximum(capsys, cmd, limit, steps):
    with pytest.raises(SystemExit) as info:
        main([*cmd, "--steps", steps])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"[1, {limit}]" in err and "Traceback" not in err


@pytest.mark.parametrize("argv", [
    ["slip", "run", "--schedule", "transient", "--steps", "3"],
    ["slip", "run", "--schedule", "transient", "--speed", "3"],
    ["biped", "run", "--schedule", "transient", "--speed", "3"],
    ["biped", "run", "--schedule", "transient", "--apex-height", "1.0"],
])  # fmt: skip
def test_ignored_flags_are_an_error(tmp_path, capsys, argv):
    rc = main([*argv, "--out", str(tmp_path)])
    assert rc == 2
    _one_error_line(capsys.readouterr().err, argv[-2], "left out")


def test_biped_run_says_whether_it_fell(tmp_path, capsys):
    assert main(["biped", "run", "--steps", "2", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "2 of 2 strides, no fall" in out and "largest apex pitch" in out
    rc = main(["biped", "run", "--steps", "2", "--torque-limit", "600", "--out", str(tmp_path)])
    assert rc == 1
    captured = capsys.readouterr()
    assert "FELL at t = " in captured.out
    assert "fell after" in captured.err


def test_slip_run_says_how_it_went(tmp_path, capsys):
    assert main(["slip", "run", "--steps", "2", "--no-plot", "--out", str(tmp_path)]) == 0
    assert "slip: 2 of 2 steps, no fall; 2 exact dead-beat steps" in capsys.readouterr().out


def test_transient_summary_records_no_constant_speed(tmp_path, capsys):
    assert main(["biped", "run", "--schedule", "transient", "--steps", "1", "--json",
                 "--out", str(tmp_path)]) == 0  # fmt: skip
    cfg = json.loads(capsys.readouterr().out)["config"]
    assert cfg["speed_m_per_s"] is None and cfg["schedule"] == "transient"


def test_sweep_that_fell_says_which_cells(tmp_path, capsys, monkeypatch):
    from runlab.experiments.secer_cinar import fig4_sweep

    real = fig4_sweep.run

    def fallen(cfg, progress=None, **grid):
        res = real(cfg, progress, **grid)
        res.summary["cells"][0].update(fell=True, failure_reason="pitch_limit")
        res.summary["all_completed"] = False
        return res

    monkeypatch.setattr(fig4_sweep, "run", fallen)
    rc = main(["biped", "sweep", "--speeds", "0", "--link-masses", "0.5", "--steps", "2",
               "--settle", "1", "--json", "--out", str(tmp_path)])  # fmt: skip
    assert rc == 1
    err = capsys.readouterr().err
    assert "1 of 1 cells fell" in err and "pitch_limit" in err


def test_progress_off_a_terminal_writes_lines(tmp_path, capsys):
    assert main(["slip", "run", "--steps", "3", "--no-plot", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "runlab: SLIP steps: 3/3 (100%)" in err


def test_an_internal_error_is_one_line_with_status_3(tmp_path, capsys, monkeypatch):
    from runlab.cli import slip

    def broken(args):
        raise ValueError("boom")

    monkeypatch.setattr(slip, "_cmd_gait", broken)
    rc = main(["slip", "gait"])
    assert rc == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "internal error: ValueError: boom" in err


@pytest.mark.parametrize(("content", "word"), [
    (b"start = 5\n", "start"),
    (b"segment = 5\n", "segment"),
    (b"[[segment]]\nsteps = 2\nheight = 1.0\nspeed = 5.0\nramp = \"yes\"\n", "ramp"),
    (b"\xff\xfe\x00", "UTF-8"),
    (b"[[segment]]\nsteps = 20000\nheight = 1.0\nspeed = 5.0\n", "steps"),
])  # fmt: skip
def test_malformed_schedule_files_are_one_line_errors(tmp_path, capsys, content, word):
    f = tmp_path / "s.toml"
    f.write_bytes(content)
    rc = main(["slip", "run", "--schedule", str(f), "--out", str(tmp_path / "o")])
    assert rc == 2
    _one_error_line(capsys.readouterr().err, word)


def test_a_folder_as_schedule_is_a_one_line_error(tmp_path, capsys):
    assert main(["slip", "run", "--schedule", str(tmp_path), "--out", str(tmp_path)]) == 2
    _one_error_line(capsys.readouterr().err, "not a folder")


def test_the_transient_schedule_needs_a_short_leg(tmp_path, capsys):
    assert main(["slip", "run", "--schedule", "transient", "--out", str(tmp_path)]) == 2
    _one_error_line(capsys.readouterr().err, "--model robot")
    assert main(["slip", "run", "--schedule", "transient", "--model", "robot", "--no-plot",
                 "--json", "--out", str(tmp_path)]) == 0  # fmt: skip


@pytest.mark.parametrize("argv", [
    ["--start-height", "0.09"],
    ["--stiffness", "5e-324"],
    ["--mass", "1e-300"],
    ["--mass", "1e308"],
    ["--stiffness", "1e300"],
    ["--gravity", "1e-300"],
])  # fmt: skip
def test_implausible_slip_values_are_one_line_errors(tmp_path, capsys, argv):
    rc = main(["slip", "run", "--steps", "1", "--no-plot", "--out", str(tmp_path), *argv])
    assert rc == 2
    _one_error_line(capsys.readouterr().err)


def test_slip_gait_refuses_an_overflowing_apex(capsys):
    assert main(["slip", "gait", "--speed", "1e308"]) == 2
    _one_error_line(capsys.readouterr().err, "--height/--speed")


def _progress_line(line: str) -> bool:
    return line.startswith("runlab: biped strides: ")


def test_a_long_run_stops_on_ctrl_c(tmp_path):
    """SIGINT in the middle of a run: exit 130, the one line, promptly, wherever it lands
    (Python code or a compiled call, whose Python helper then fails with a SystemError
    caused by the KeyboardInterrupt). It is sent once the run reports its first strides,
    not after a guessed sleep, so a slow start (a cold numba cache) cannot break the test."""
    import queue
    import signal
    import subprocess
    import sys
    import threading
    import time

    proc = subprocess.Popen([sys.executable, "-m", "runlab.cli", "biped", "run", "--steps",
                             "1000", "--out", str(tmp_path)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=default_sigint)  # fmt: skip
    lines: queue.Queue = queue.Queue()

    def read() -> None:
        for x in proc.stderr:
            lines.put(x)
        lines.put(None)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    err = []
    try:
        while not (err and _progress_line(err[-1])):  # the run is under way
            line = lines.get(timeout=300)
            assert line is not None, f"the run ended before its first progress line: {err}"
            err.append(line.rstrip("\n"))
        t0 = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=30)
        reader.join(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    while (line := lines.get_nowait() if not lines.empty() else None) is not None:
        err.append(line.rstrip("\n"))
    assert proc.returncode == 130, err
    assert [x for x in err if not _progress_line(x)] == ["runlab: interrupted"], err
    assert time.perf_counter() - t0 < 10.0


def test_an_interrupt_wrapped_by_a_c_call_exits_130_with_one_line(monkeypatch, capsys):
    """What a Ctrl-C inside a compiled (numba) function gives: a SystemError ("returned a
    result with an exception set") caused by the KeyboardInterrupt. It is an interrupt
    (130, one line), not an internal error (3)."""
    import runlab.cli.slip as slip_cli

    def c_call(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise SystemError("CPUDispatcher(<function f>) returned a result with an "
                              "exception set") from ki  # fmt: skip

    def cleanup_fails(args):  # an error while the interrupt unwinds: the interrupt counts
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise OSError("cleanup failed") from None

    for fn in (c_call, cleanup_fails):
        monkeypatch.setattr(slip_cli, "_cmd_gait", fn)
        assert main(["slip", "gait"]) == 130
        assert capsys.readouterr().err == "runlab: interrupted\n"


def test_a_bug_is_still_an_internal_error(monkeypatch, capsys):
    """The interrupt test's other side: a SystemError without an interrupt behind it."""
    import runlab.cli.slip as slip_cli

    def bug(args):
        raise SystemError("a real bug")

    monkeypatch.setattr(slip_cli, "_cmd_gait", bug)
    assert main(["slip", "gait"]) == 3
    err = capsys.readouterr().err
    assert err.startswith("runlab: internal error: SystemError: a real bug")
    assert err.count("\n") == 1


def test_ctrl_c_at_random_moments_of_a_run_always_ends_the_same(tmp_path, capsys):
    """Eight SIGINTs at drawn moments (fixed seed) of an in-process run: about one in
    twelve lands inside a compiled call; every one ends with 130 and the one line."""
    import os
    import random
    import signal
    import threading

    rng = random.Random(21)
    main(["biped", "run", "--steps", "2", "--out", str(tmp_path)])  # warm: kernels loaded
    capsys.readouterr()
    codes = []
    for _ in range(8):
        timer = threading.Timer(rng.uniform(0.3, 0.9), os.kill, (os.getpid(), signal.SIGINT))
        with python_sigint():
            timer.start()
            try:
                codes.append(main(["biped", "run", "--steps", "1000", "--out", str(tmp_path)]))
            finally:
                timer.join()
        assert capsys.readouterr().err.strip().splitlines()[-1] == "runlab: interrupted"
    assert codes == [130] * 8


def test_animate_with_both_controllers_is_a_one_line_error(tmp_path, capsys):
    rc = main(["biped", "run", "--controller", "both", "--animate", str(tmp_path / "a.gif"),
               "--out", str(tmp_path)])  # fmt: skip
    assert rc == 2
    _one_error_line(capsys.readouterr().err, "--animate")


def test_progress_on_a_terminal_shows_an_eta(monkeypatch):
    import sys

    import rich.progress

    from runlab.cli.common import progress

    seen = {}
    real = rich.progress.Progress

    class Spy(real):
        def __init__(self, *columns, **kw):
            seen["columns"] = columns
            super().__init__(*columns, **kw)

    monkeypatch.setattr(rich.progress, "Progress", Spy)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    with progress(3, "steps") as update:
        update(1)
    assert any(isinstance(c, rich.progress.TimeRemainingColumn) for c in seen["columns"])
    assert "ETA" in seen["columns"]


def test_sweep_stores_each_cell_and_resumes(tmp_path, capsys):
    argv = ["biped", "sweep", "--speeds", "0", "2", "--link-masses", "0.5", "--steps", "2",
            "--settle", "1", "--store", str(tmp_path / "store"), "--json", "--out",
            str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)["cells"]
    assert len(list((tmp_path / "store").glob("*.json"))) == 2
    assert main([*argv, "--resume"]) == 0
    again = json.loads(capsys.readouterr().out)["cells"]
    assert again == first
    assert main(["biped", "sweep", "--speeds", "0", "--link-masses", "0.5", "--steps", "2",
                 "--settle", "1", "--scheduler", "nowhere", "--out", str(tmp_path)]) == 2
    _one_error_line(capsys.readouterr().err, "scheduler")


def test_a_folder_as_figure_path_is_a_one_line_error(tmp_path, capsys):
    """Found by the CLI fuzz: --plot naming an existing folder crashed on writing."""
    (tmp_path / "out.gif").mkdir()
    rc = main(["bid", "run", "--scenario", "accelerate", "--fast", "--out", str(tmp_path),
               "--plot", str(tmp_path / "out.gif")])  # fmt: skip
    assert rc == 2
    _one_error_line(capsys.readouterr().err, "--plot")


def test_a_sweep_refuses_an_implausible_apex_before_running(tmp_path, capsys):
    """Found by the slow CLI fuzz: --apex-height 1001 failed inside every cell (status 3)."""
    rc = main(["biped", "sweep", "--speeds", "0", "--link-masses", "0.5", "--steps", "2",
               "--settle", "1", "--apex-height", "1001", "--out", str(tmp_path)])  # fmt: skip
    assert rc == 2
    _one_error_line(capsys.readouterr().err, "apex_height")
