"""wheeltrack: railway vehicle-track dynamics with a wheel flat, from Python.

The same C++ core as the `wheeltrack` command: the same case keys, units, ranges and one-line
messages, the same results. Runs release the GIL (Python threads simulate in parallel) and stop
on Ctrl-C with KeyboardInterrupt, leaving no half-written folder. docs/python.md has the guide.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import Case, InputError, Result, SimulationError, report

__all__ = [
    "Case",
    "Fit",
    "InputError",
    "Result",
    "SimulationError",
    "calibrate",
    "receptance",
    "report",
    "simulate",
    "synth",
]


def _summary(self: Result) -> Dict[str, Any]:
    """summary.json's content as a dict (the same keys and numbers)."""
    return json.loads(self.summary_json)


Result.summary = property(_summary, doc=_summary.__doc__)


def simulate(case: Case, channels: Optional[Sequence[str]] = None,
             solver: Optional[str] = None) -> Result:
    """Runs `case`: the static equilibrium, then the time integration.

    channels: channel ids as model/output_layout.h names them ("rail_accel:node=71",
    "contact_force", "mass_accel:wheelset", ...); None records what the case's [output] asks for
    (everything `wheeltrack simulate` writes). solver: None (the case's), "direct" or "modal"
    (sets integration.solver). Raises InputError (bad channel id, solver), SimulationError (the
    run cannot complete), KeyboardInterrupt (Ctrl-C).
    """
    return _core._simulate(case, None if channels is None else list(channels), solver)


def receptance(case: Case, excite: str, respond: Union[str, Sequence[str], None] = None,
               frequencies_hz: Optional[Sequence[float]] = None, from_hz: float = 10.0,
               to_hz: float = 5000.0, points: int = 400, spacing: str = "log",
               quantity: str = "receptance", threads: int = 0) -> Dict[str, Any]:
    """The linear track's frequency response, as `wheeltrack receptance` computes it.

    excite, respond: track points ("rail:node=156", "rail:x=3.8", "sleeper:16"); respond
    defaults to the excitation point. frequencies_hz (Hz) or the grid from_hz..to_hz (Hz),
    points, spacing "log" | "linear". quantity: "receptance" (m/N), "mobility" (m/(N s)) or
    "accelerance" (m/(N s^2)). threads: 0 = every core. Returns {"frequency_hz": float64 array,
    "responses": {point id: complex128 array}, "excite": id, "quantity": str, "unit": str}.
    """
    if isinstance(respond, str):
        respond = [respond]
    return _core._receptance(
        case, excite, list(respond or []),
        None if frequencies_hz is None else [float(f) for f in frequencies_hz],
        float(from_hz), float(to_hz), int(points), spacing, quantity, int(threads))


def synth(case: Case, channels: Mapping[str, str], rate_hz: float = 25600.0,
          noise_fraction: float = 0.0, offset_s: float = 0.0, seed: int = 1,
          out: Optional[str] = None, noise: float = 0.0,
          overwrite: bool = False) -> Dict[str, np.ndarray]:
    """A synthetic measurement, as `wheeltrack synth` makes it (the same numbers).

    channels: {NAME: channel id}, e.g. {"s8": "rail_accel:node=71"}. rate_hz: sample rate (Hz).
    noise_fraction: white noise sd as a fraction of each channel's RMS; noise: absolute sd (the
    channel's unit). offset_s (s): measured time = model time - offset. seed: the noise's.
    out: the CSV to write as `wheeltrack synth --out` writes it (None: no file). Returns
    {"time": s, NAME: values} as float64 arrays at full precision (the CSV holds 9 significant
    digits), and {"units": {NAME: unit}}.
    """
    specs = [f"{name}={channel}" for name, channel in channels.items()]
    time, series = _core._synth(case, specs, float(rate_hz), float(noise), float(noise_fraction),
                                float(offset_s), int(seed), "" if out is None else os.fspath(out),
                                bool(overwrite))
    trace: Dict[str, Any] = {"time": time}
    for name, _, values in series:
        trace[name] = values
    trace["units"] = {name: unit for name, unit, _ in series}
    return trace


class Fit:
    """A calibration's outcome: what `wheeltrack calibrate` writes, as Python values.

    values, standard_errors: {parameter name: value} in the parameters' units (case keys: the
    case file's; "<column>.offset": s). parameter_names: in the spec's order. correlation:
    NumPy 2-D (parameter order). s2: residual variance factor 2 cost / (m - n). success:
    converged and the fit describes the data (calibrate's exit 0). warnings: list of str.
    evaluations: {"parameters": (evaluations x parameters), "cost": (evaluations,), "wall_s",
    "purpose": list of "residual" | "jacobian", "status"}: evaluations.csv's rows at full
    precision. summary: calibration.json as a dict. exit_code: calibrate's (0, 4 not converged,
    5 does not describe the data). folder: the folder written (out=), else None.
    """

    def __init__(self, outcome: Dict[str, Any]) -> None:
        self.summary: Dict[str, Any] = json.loads(outcome["result"])
        self.exit_code: int = int(outcome["exit_code"])
        self.folder: Optional[str] = outcome["folder"] or None
        params = self.summary["parameters"]
        self.parameter_names: List[str] = [p["name"] for p in params]
        self.values: Dict[str, float] = {p["name"]: p["value"] for p in params}
        self.standard_errors: Dict[str, float] = {
            p["name"]: p.get("standard_error", float("nan")) for p in params}
        n = len(params)
        self.correlation = np.array(self.summary.get("correlation", np.full((n, n), np.nan)),
                                    dtype=float).reshape(n, n)
        self.success: bool = bool(self.summary["success"])
        self.warnings: List[str] = list(self.summary["warnings"])
        self.s2: float = float(self.summary.get("s2", float("nan")))
        self.evaluations: Dict[str, Any] = {
            "parameters": outcome["values"], "cost": outcome["cost"],
            "wall_s": outcome["wall_s"], "purpose": list(outcome["purpose"]),
            "status": list(outcome["status"])}

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={v:.6g}" for k, v in self.values.items())
        return f"<wheeltrack.Fit success={self.success} {body}>"


def calibrate(spec: Union[str, os.PathLike, Mapping[str, Any]],
              set: Optional[Sequence[str]] = None, out: Optional[str] = None,
              overwrite: bool = False) -> Fit:
    """Fits a calibration spec, as `wheeltrack calibrate SPEC --set ... --out OUT` does.

    spec: a spec file, or a dict shaped like one (its relative paths then resolve against the
    current directory). set: ["KEY=VALUE", ...] overrides of the spec's keys. out: the folder to
    keep (calibration.json, evaluations.csv, fitted_*.csv, case.fitted.toml, spec.fitted.toml);
    None keeps none. Raises InputError for a bad spec, KeyboardInterrupt on Ctrl-C.
    """
    overrides = [str(s) for s in (set or [])]
    source = dict(spec) if isinstance(spec, Mapping) else os.fspath(spec)
    outcome = _core._calibrate(source, overrides, "" if out is None else os.fspath(out),
                               bool(overwrite))
    if outcome["exit_code"] < 0:
        raise KeyboardInterrupt("calibration interrupted by a signal")
    return Fit(outcome)
