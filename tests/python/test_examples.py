"""examples/python/speed_sweep.py: the sweep's figures are the summaries of single runs, and the
plot is a PNG."""

import importlib.util

import wheeltrack as wt
from conftest import SOURCE_DIR, data

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def load_example(name):
    path = SOURCE_DIR / "examples" / "python" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_speed_sweep_runs_and_plots(tmp_path):
    example = load_example("speed_sweep")
    rows = example.sweep([40.0, 80.0], max_step_factor=16)
    case = wt.Case.load(data("cases", "paper-60kmh.toml"))
    case.set("integration.max_step_factor", 16)
    case.set("vehicle.speed_kmh", 80.0)
    single = wt.simulate(case, solver="modal").summary
    assert rows[1]["speed_kmh"] == 80.0
    assert rows[1]["peak_force_kn"] == single["peak"]["contact_force_N"] / 1e3
    assert rows[1]["wheelset_accel_g"] == single["accel_g"]["wheelset"]
    assert rows[0]["peak_force_kn"] < rows[1]["peak_force_kn"]  # a harder impact when faster
    example.plot(rows, tmp_path / "sweep.png")
    assert (tmp_path / "sweep.png").read_bytes()[:8] == PNG_SIGNATURE
