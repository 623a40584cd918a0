"""wheeltrack.Case, receptance, report and the errors: against the CLI on the same input."""

import csv
import copy

import numpy as np
import pytest

import wheeltrack as wt
from conftest import cli, cli_error, data


def test_round_trip_through_dicts_gives_the_same_resolved_case(twin_case_file):
    case = wt.Case.load(twin_case_file)
    case.set("vehicle.speed_kmh", 72.5)
    case.set("track.support.ballast_stiffness[0]", 1.9e8)
    again = wt.Case.from_dict(case.to_dict())
    assert again.to_toml() == case.to_toml()
    assert again.to_dict() == case.to_dict()
    assert again.name == case.name == "twin-short"


def test_to_dict_is_the_clis_case_resolved_toml(twin_case_file, tmp_path):
    cli("simulate", twin_case_file, "--set", "vehicle.speed_kmh=72.5", "--out",
        str(tmp_path / "run"), "--quiet")
    case = wt.Case.load(twin_case_file)
    case.set("vehicle.speed_kmh", 72.5)
    assert case.to_toml() == (tmp_path / "run" / "case.resolved.toml").read_text()
    loaded = wt.Case.load(str(tmp_path / "run" / "case.resolved.toml"))
    assert loaded.to_dict() == case.to_dict()


def test_set_and_get_use_the_case_files_keys_and_units(twin_case_file):
    case = wt.Case.load(twin_case_file)
    case.set("track.support.pad_stiffness", 1.5e8)
    case.set("contact.model", "point")
    case.set("vehicle.speed_kmh", np.float64(45))
    assert case.get("track.support.pad_stiffness") == 1.5e8
    assert case.get("contact.model") == "point"
    assert case.get("vehicle.speed_kmh") == 45.0
    assert case.to_dict()["track"]["support"]["pad_stiffness"] == 1.5e8
    masses = case.get("vehicle.masses")
    case.set("vehicle.masses", [m * 1.01 for m in masses])
    assert case.get("vehicle.masses") == pytest.approx([m * 1.01 for m in masses], rel=0, abs=0)
    copied = copy.copy(case)
    copied.set("vehicle.speed_kmh", 50)
    assert case.get("vehicle.speed_kmh") == 45.0 and copied.get("vehicle.speed_kmh") == 50.0


@pytest.mark.parametrize("key,value,text", [
    ("track.support.pad_stiffness", -1.0, "-1"),         # out of range
    ("track.suport.pad_stiffness", 1e8, "100000000"),    # unknown key, with a suggestion
    ("contact.model", "pointy", "pointy"),                # not a choice
    ("vehicle.masses[9]", 1.0, "1"),                      # index out of range
    ("simulation.time_step", 1.0, "1"),                   # a rule across keys
])
def test_set_refuses_with_the_clis_message(twin_case_file, key, value, text):
    case = wt.Case.load(twin_case_file)
    before = case.to_toml()
    with pytest.raises(wt.InputError) as error:
        case.set(key, value)
    expected = cli_error("simulate", twin_case_file, "--set", f"{key}={text}", "--out",
                         "/nonexistent-wheeltrack-folder/run")
    assert str(error.value) == expected
    assert isinstance(error.value, ValueError)
    assert case.to_toml() == before  # unchanged on error


def test_load_and_from_dict_errors_are_input_errors(twin_case_file, tmp_path):
    with pytest.raises(wt.InputError) as error:
        wt.Case.load(str(tmp_path / "missing.toml"))
    assert str(error.value) == cli_error("simulate", str(tmp_path / "missing.toml"))
    d = wt.Case.load(twin_case_file).to_dict()
    d["vehicle"]["speed_kmh"] = -5.0
    with pytest.raises(wt.InputError, match=r"^<dict>: vehicle\.speed_kmh: "):
        wt.Case.from_dict(d)
    with pytest.raises(wt.InputError, match="no TOML form"):
        wt.Case.from_dict({"name": object()})
    with pytest.raises(wt.InputError, match="no such key"):
        wt.Case.load(twin_case_file).get("vehicle.nothing")


def test_receptance_equals_the_clis_receptance_csv(tmp_path):
    case_file = data("cases", "paper-60kmh.toml")
    out = tmp_path / "frf"
    cli("receptance", case_file, "--excite", "rail:node=156", "--respond", "rail:node=156",
        "--respond", "sleeper:16", "--from", "50", "--to", "2000", "--points", "40", "--out",
        str(out), "--quiet")
    with open(out / "receptance.csv", newline="") as f:
        rows = list(csv.reader(f))
    columns = {h.split(" [")[0]: np.array([float(r[k]) for r in rows[1:]])
               for k, h in enumerate(rows[0])}
    result = wt.receptance(wt.Case.load(case_file), "rail:node=156",
                           ["rail:node=156", "sleeper:16"], from_hz=50, to_hz=2000, points=40)
    # The CLI writes the shortest round-trip text: the same doubles (the grid to 1 ulp of pow).
    np.testing.assert_allclose(result["frequency_hz"], columns["frequency"], rtol=1e-15)
    for point in ("rail:node=156", "sleeper:16"):
        h = result["responses"][point]
        assert h.dtype == np.complex128 and h.shape == (40,)
        np.testing.assert_allclose(h.real, columns[point + ".real"], rtol=1e-12, atol=0)
        np.testing.assert_allclose(h.imag, columns[point + ".imag"], rtol=1e-12, atol=0)
    assert result["unit"] == "m/N"
    with pytest.raises(wt.InputError, match="^respond: "):
        wt.receptance(wt.Case.load(case_file), "rail:node=156", "rail:node=99999")
    # Given frequencies: the solve's values there; a NaN or a non-increasing list is refused
    # (no silent NaN in the result).
    given = wt.receptance(wt.Case.load(case_file), "rail:node=156",
                          frequencies_hz=result["frequency_hz"][[3, 7]])
    np.testing.assert_allclose(given["responses"]["rail:node=156"],
                               result["responses"]["rail:node=156"][[3, 7]], rtol=1e-12)
    for bad, why in (([100.0, float("nan")], r"\[1\]: nan is not a positive frequency"),
                     ([200.0, 100.0], r"\[1\]: the frequencies must increase"),
                     ([0.0], r"\[0\]: 0 is not a positive frequency")):
        with pytest.raises(wt.InputError, match="^frequencies_hz: " + why):
            wt.receptance(wt.Case.load(case_file), "rail:node=156", frequencies_hz=bad)
    with pytest.raises(wt.InputError, match="^to_hz: 10: must be above from_hz"):
        wt.receptance(wt.Case.load(case_file), "rail:node=156", from_hz=50, to_hz=10)


def test_report_writes_the_clis_report(twin_case_file, tmp_path):
    run = wt.simulate(wt.Case.load(twin_case_file))
    folder = run.save(str(tmp_path / "run"))
    path = wt.report(folder)
    html = open(path).read()
    assert path == folder + "/report.html"
    assert '<meta name="generator" content="wheeltrack report">' in html
    with pytest.raises(wt.InputError):
        wt.report(str(tmp_path))
