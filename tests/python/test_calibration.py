"""wheeltrack.calibrate against `wheeltrack calibrate` on the shipped twin spec."""

import csv
import json
import os
import subprocess

import numpy as np
import pytest

import wheeltrack as wt
from conftest import BINARY, data

TWIN_SPEC = data("calibration", "twin-rail-accel.toml")
# Keys of calibration.json that are wall-clock measurements, not results.
TIMING_KEYS = {"wall_time_s"}


def without_timing(value):
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


CSV_ROUNDING = 5e-9  # relative rounding of evaluations.csv's 9 significant digits


def test_calibrate_gives_the_clis_fit(tmp_path):
    cli_out = tmp_path / "cli"
    process = subprocess.Popen([BINARY, "calibrate", TWIN_SPEC, "--out", str(cli_out)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    fit = wt.calibrate(TWIN_SPEC, out=str(tmp_path / "py"))
    assert process.wait() == 0
    expected = json.loads((cli_out / "calibration.json").read_text())
    assert without_timing(fit.summary) == without_timing(expected)
    assert fit.success and fit.exit_code == 0
    names = [p["name"] for p in expected["parameters"]]
    assert fit.parameter_names == names
    for p in expected["parameters"]:
        assert fit.values[p["name"]] == p["value"]
        assert fit.standard_errors[p["name"]] == p["standard_error"]
    assert fit.correlation.shape == (len(names), len(names))
    np.testing.assert_array_equal(fit.correlation, np.array(expected["correlation"]))
    np.testing.assert_allclose(np.diag(fit.correlation), 1.0, rtol=1e-12)
    assert fit.s2 == expected["s2"] and fit.warnings == expected["warnings"]
    with open(cli_out / "evaluations.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert fit.evaluations["parameters"].shape == (len(rows), len(names))
    assert fit.evaluations["cost"].shape == (len(rows),)
    # The same evaluations; the Jacobian's columns run in parallel, so their order in the log
    # may differ between two runs.
    # The CSV rounds to 9 significant digits; the arrays carry full precision.
    cli_points = np.array(sorted(tuple(float(r[n]) for n in names) for r in rows))
    points = np.array(sorted(map(tuple, fit.evaluations["parameters"].tolist())))
    np.testing.assert_allclose(points, cli_points, rtol=CSV_ROUNDING, atol=0)
    # The truth of the twin (the spec's comment) within 3 SE.
    truth = {"track.support.pad_stiffness": 140e6, "track.support.pad_damping": 45e3,
             "track.support.ballast_stiffness[0]": 180e6, "wheel.defect.depth": 0.001,
             "s8.offset": 0.0008}
    for name, value in truth.items():
        assert abs(fit.values[name] - value) < 3 * fit.standard_errors[name], name


def test_calibrate_from_a_dict_and_with_set(tmp_path):
    spec = {"format_version": 1, "name": "dict-spec", "base_case": data("cases", "twin-short.toml"),
            "parameter": [{"key": "track.support.pad_stiffness", "initial": 1.6e8,
                           "lower": 5e7, "upper": 4e8}],
            "trace": [{"file": data("calibration", "twin-rail-accel.csv"),
                       "channel": [{"column": "s8", "output": "rail_accel", "node": 71,
                                    "noise_sd": 11.6345,
                                    "offset": {"initial": 0.0008, "fit": False}}]}],
            "optimizer": {"method": "ceres_lm", "max_iterations": 10}}
    fit = wt.calibrate(spec, set=["optimizer.max_iterations=8", "name=dict-spec-set"])
    assert fit.parameter_names == ["track.support.pad_stiffness"]
    assert fit.summary["name"] == "dict-spec-set"  # the set= override reached the spec
    assert 1e8 < fit.values["track.support.pad_stiffness"] < 2e8
    with pytest.raises(wt.InputError, match="optimizer.nothing: unknown key"):
        wt.calibrate(TWIN_SPEC, set=["optimizer.nothing=1"])


def test_a_dict_spec_resolves_relative_paths_against_the_current_directory(tmp_path,
                                                                           monkeypatch):
    monkeypatch.chdir(data("calibration"))
    before = sorted(os.listdir("."))
    spec = {"format_version": 1, "name": "relative", "base_case": "../cases/twin-short.toml",
            "parameter": [{"key": "track.support.pad_stiffness", "initial": 1.6e8,
                           "lower": 5e7, "upper": 4e8}],
            "trace": [{"file": "twin-rail-accel.csv",
                       "channel": [{"column": "s8", "output": "rail_accel", "node": 71,
                                    "noise_sd": 11.6345,
                                    "offset": {"initial": 0.0008, "fit": False}}]}],
            "optimizer": {"method": "ceres_lm", "max_iterations": 3, "starts": 1}}
    fit = wt.calibrate(spec)
    assert fit.folder is None and fit.evaluations["cost"].size > 0
    assert sorted(os.listdir(".")) == before  # nothing written beside the spec's files
    spec["trace"][0]["file"] = "no-such-trace.csv"
    with pytest.raises(wt.InputError, match="no-such-trace.csv"):
        wt.calibrate(spec)
    spec["optimizer"]["method"] = "simplex"
    with pytest.raises(wt.InputError, match="^<dict>: optimizer.method: "):
        wt.calibrate(spec)
