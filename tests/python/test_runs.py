"""wheeltrack.simulate, Result, synth: against `wheeltrack simulate` / `synth` on the same case;
the GIL released (two threads), Ctrl-C."""

import filecmp
import hashlib
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import wheeltrack as wt
from conftest import BINARY, SOURCE_DIR, cli

# Keys of summary.json that are wall-clock measurements, not results.
TIMING_KEYS = {"wall_time_s"}
# Two runs in two threads against the same two in sequence: the bound asserted when the machine
# gives the threads two cores (process CPU time / wall time, and the same ratio of a GIL-free
# hashlib control, >= MIN_CORES_GIVEN; on a machine busy with other jobs it does not, and the
# ratio says nothing about the GIL). Held GIL: ~1.0.
MIN_THREAD_SPEEDUP = 1.5
MIN_CORES_GIVEN = 1.6
# The main thread's longest pause while a run works in another thread, as a fraction of the
# run: a scheduler's time slices on a busy machine are tens of ms, the run ~300 ms.
MAX_PAUSE_FRACTION = 0.5
# Ctrl-C: the run polls the flag every 1024 steps (a few ms); the bound covers process start-up
# noise on a loaded machine.
MAX_INTERRUPT_SECONDS = 3.0


def without_timing(summary):
    return {k: v for k, v in summary.items() if k not in TIMING_KEYS}


def test_paper_case_summary_equals_the_clis_to_the_last_digit(paper_case_file, tmp_path):
    out = tmp_path / "paper"
    process = subprocess.Popen([BINARY, "simulate", paper_case_file, "--out", str(out), "--quiet"])
    result = wt.simulate(wt.Case.load(paper_case_file))
    assert process.wait() == 0
    expected = json.loads((out / "summary.json").read_text())
    assert without_timing(result.summary) == without_timing(expected)
    assert result.summary["peak"]["contact_force_N"] > 0  # a real run


def test_arrays_shapes_dtype_units_and_no_copy(twin_case_file):
    case = wt.Case.load(twin_case_file)
    result = wt.simulate(case)
    steps = round(case.get("simulation.duration") / case.get("simulation.time_step"))
    rows = steps // case.get("output.every") + 1
    assert result.time.shape == (rows,) and result.time.dtype == np.float64
    assert result.time[0] == 0.0
    assert result.time[-1] == pytest.approx(case.get("simulation.duration"), rel=1e-12)
    assert "rail_accel:node=71" in result.channels and "contact_force" in result.channels
    for name, values in result.channels.items():
        assert values.shape == result.time.shape and values.dtype == np.float64, name
        assert not values.flags.owndata and not values.flags.writeable, name
        assert values.base is result, name
    again = result.channels["contact_force"]
    assert np.shares_memory(again, result.channels["contact_force"])  # a view of one buffer
    assert result.units["rail_accel:node=71"] == "m/s^2"
    assert result.units["rail_displacement:node=71"] == "m"
    assert result.units["contact_force"] == "N"
    step_time, step_force = result.contact_force
    assert step_time.shape == step_force.shape == (steps + 1,)
    assert step_force.max() == pytest.approx(result.summary["peak"]["contact_force_N"], rel=0, abs=0)
    del result  # the arrays keep the C++ result alive
    assert np.isfinite(again).all() and again.max() > 0


def test_save_writes_the_clis_run_folder(twin_case_file, tmp_path):
    cli("simulate", twin_case_file, "--out", str(tmp_path / "cli"), "--quiet")
    result = wt.simulate(wt.Case.load(twin_case_file))
    assert result.save(str(tmp_path / "py")) == str(tmp_path / "py")
    names = sorted(os.listdir(tmp_path / "cli"))
    assert sorted(os.listdir(tmp_path / "py")) == names
    for name in names:
        if name.endswith(".csv") or name.endswith(".toml"):
            assert filecmp.cmp(tmp_path / "cli" / name, tmp_path / "py" / name, shallow=False), name
    with pytest.raises(wt.InputError, match="exists"):
        result.save(str(tmp_path / "py"))
    result.save(str(tmp_path / "py"), overwrite=True)


def test_selected_channels_and_solver(twin_case_file):
    case = wt.Case.load(twin_case_file)
    full = wt.simulate(case)
    picked = wt.simulate(case, channels=["rail_accel:node=71", "contact_force"])
    assert list(picked.channels) == ["rail_accel:node=71", "contact_force"]
    for name in picked.channels:  # the same run, fewer channels recorded
        np.testing.assert_array_equal(picked.channels[name], full.channels[name])
    modal = wt.simulate(case, channels=["contact_force"], solver="modal")
    assert modal.summary["solver"]["integrator"] != full.summary["solver"]["integrator"]
    assert case.get("integration.solver") == "direct"  # the case itself is unchanged


def test_errors_are_exceptions(twin_case_file):
    case = wt.Case.load(twin_case_file)
    with pytest.raises(wt.InputError, match="rail_accel:node=100000"):
        wt.simulate(case, channels=["rail_accel:node=100000"])
    with pytest.raises(wt.InputError, match="integration.solver"):
        wt.simulate(case, solver="fast")
    with pytest.raises(wt.InputError, match="^--set: simulation.time_step: .*cannot resolve"):
        case.copy().set("simulation.time_step", 1e-3)
    assert issubclass(wt.SimulationError, RuntimeError)
    assert issubclass(wt.InputError, ValueError)


CSV_ROUNDING = 5e-9  # relative rounding of the CSV's 9 significant digits


def test_synth_equals_the_clis_trace(twin_case_file, tmp_path):
    args = ["--rate", "25600", "--noise-fraction", "0.05", "--offset", "0.0008", "--seed", "3"]
    cli("synth", twin_case_file, "--channel", "s8=rail_accel:node=71", *args,
        "--out", str(tmp_path / "cli.csv"))
    trace = wt.synth(wt.Case.load(twin_case_file), {"s8": "rail_accel:node=71"}, rate_hz=25600,
                     noise_fraction=0.05, offset_s=0.0008, seed=3, out=str(tmp_path / "py.csv"))
    assert filecmp.cmp(tmp_path / "cli.csv", tmp_path / "py.csv", shallow=False)
    data = np.loadtxt(tmp_path / "cli.csv", delimiter=",", skiprows=1)
    # The arrays carry full precision; the CSV rounds to 9 significant digits (half a unit in
    # the 9th digit, relative).
    np.testing.assert_allclose(trace["time"], data[:, 0], rtol=CSV_ROUNDING, atol=0)
    np.testing.assert_allclose(trace["s8"], data[:, 1], rtol=CSV_ROUNDING, atol=0)
    assert trace["units"] == {"s8": "m/s^2"}
    kept = wt.synth(wt.Case.from_dict(wt.Case.load(twin_case_file).to_dict()),
                    {"s8": "rail_accel:node=71"}, noise_fraction=0.05, offset_s=0.0008, seed=3)
    np.testing.assert_array_equal(kept["s8"], trace["s8"])
    with pytest.raises(wt.InputError, match="^--rate: "):
        wt.synth(wt.Case.load(twin_case_file), {"s8": "rail_accel:node=71"}, rate_hz=-1)


def _timed(runs, threads):
    """(wall time, process CPU time / wall time) of the runs."""
    start, cpu = time.perf_counter(), time.process_time()
    if threads:
        workers = [threading.Thread(target=run) for run in runs]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
    else:
        for run in runs:
            run()
    wall = time.perf_counter() - start
    return wall, (time.process_time() - cpu) / wall


def test_the_gil_is_released_during_a_run(twin_case_file):
    """While a run works in a thread, the main thread keeps running Python code: its longest
    pause is far below the run's length (with the GIL held it would be the whole run)."""
    case = wt.Case.load(twin_case_file)
    case.set("simulation.duration", 0.07)  # ~0.3 s a run
    worker = threading.Thread(target=lambda: wt.simulate(case, channels=["contact_force"]))
    start = time.perf_counter()
    worker.start()
    last, longest = start, 0.0
    while worker.is_alive():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    run = time.perf_counter() - start
    print(f"\nrun {run:.3f} s, longest pause of the main thread {longest:.4f} s")
    assert longest < MAX_PAUSE_FRACTION * run


def _control():
    """Work that releases the GIL in the standard library (hashlib on 64 MB), as a measure of
    what two threads of this process get from the machine now."""
    data = b"x" * (64 << 20)
    return lambda: hashlib.sha256(data).digest()


def test_two_threads_run_in_parallel(twin_case_file):
    case = wt.Case.load(twin_case_file)
    case.set("simulation.duration", 0.07)  # ~0.3 s a run
    runs = [lambda: wt.simulate(case, channels=["contact_force"]) for _ in range(2)]
    runs[0]()  # warm-up
    sequential = min(_timed(runs, False)[0] for _ in range(3))
    parallel, cores = min(_timed(runs, True) for _ in range(3))
    control = [_control()] * 2
    control_ratio = (min(_timed(control, False)[0] for _ in range(3)) /
                     min(_timed(control, True)[0] for _ in range(3)))
    ratio = sequential / parallel
    print(f"\ntwo runs: sequential {sequential:.3f} s, two threads {parallel:.3f} s, "
          f"ratio {ratio:.2f} (CPU/wall in the threads: {cores:.2f}; hashlib in two threads: "
          f"{control_ratio:.2f})")
    if min(cores, control_ratio) < MIN_CORES_GIVEN:
        pytest.skip(f"the machine gives two threads of this process {cores:.2f} cores (hashlib's "
                    f"ratio {control_ratio:.2f}), not two: busy; simulate's ratio {ratio:.2f}")
    assert ratio >= MIN_THREAD_SPEEDUP


CHILD = textwrap.dedent("""
    import os, sys, time
    import wheeltrack as wt
    case = wt.Case.load(sys.argv[1])
    case.set("vehicle.speed_kmh", 2)
    case.set("simulation.duration", 2.0)  # ~8 s: interrupted long before
    print("started", flush=True)
    try:
        wt.synth(case, {"s8": "rail_accel:node=71"}, out=sys.argv[2])
    except KeyboardInterrupt:
        print("KeyboardInterrupt", time.perf_counter(), flush=True)
    # Python's own handler is back: a second Ctrl-C interrupts plain Python code.
    short = wt.Case.load(sys.argv[1])
    short.set("simulation.duration", 0.002)
    wt.simulate(short)  # a new run after an interrupted one is not interrupted
    try:
        print("ready", flush=True)
        time.sleep(30)
    except KeyboardInterrupt:
        print("python KeyboardInterrupt", flush=True)
""")


def test_ctrl_c_raises_keyboard_interrupt_and_leaves_no_file(twin_case_file, tmp_path):
    out = tmp_path / "trace.csv"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    child = subprocess.Popen([sys.executable, "-c", CHILD, twin_case_file, str(out)],
                             stdout=subprocess.PIPE, text=True, env=env)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)  # inside the simulation
    sent = time.perf_counter()
    child.send_signal(signal.SIGINT)
    line = child.stdout.readline().split()
    assert line[0] == "KeyboardInterrupt", line
    assert float(line[1]) - sent < MAX_INTERRUPT_SECONDS
    assert child.stdout.readline().strip() == "ready"
    child.send_signal(signal.SIGINT)
    assert child.stdout.readline().strip() == "python KeyboardInterrupt"
    assert child.wait(timeout=30) == 0
    assert os.listdir(tmp_path) == []  # no trace.csv, no .partial


def test_threads_write_and_read_hdf5_together(twin_case_file, tmp_path):
    """Serial libhdf5 is not thread-safe: wheeltrack's own HDF5 calls (channels.h5 written by
    save(), read back by report()) hold one lock, so threads doing them at once give the files
    one thread alone gives (without the lock this crashes or corrupts)."""
    case = wt.Case.load(twin_case_file)
    case.set("simulation.duration", 0.01)
    case.set("output.format", "hdf5")
    run = wt.simulate(case)
    h5py = pytest.importorskip("h5py")

    def datasets(folder):
        found = {}
        with h5py.File(os.path.join(folder, "channels.h5"), "r") as f:
            f.visititems(lambda name, item: found.__setitem__(name, item[()])
                         if isinstance(item, h5py.Dataset) else None)
        return found

    expected = datasets(run.save(str(tmp_path / "reference")))
    assert len(expected) > 4
    errors = []

    def work(k):
        try:
            for i in range(6):
                folder = run.save(str(tmp_path / f"t{k}-{i}"))
                wt.report(folder)  # reads channels.h5 (the folder has no channel CSVs)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(repr(e))

    workers = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    assert errors == []
    for k in range(3):
        for i in range(6):
            got = datasets(str(tmp_path / f"t{k}-{i}"))  # h5py after the threads: alone
            assert got.keys() == expected.keys()
            for name, values in expected.items():
                np.testing.assert_array_equal(got[name], values, err_msg=name)
