"""Cross-check of the calibration by an independent optimiser.

Fits the twin trace (data/calibration/twin-rail-accel.toml and .csv) twice:
  1. with wheeltrack.calibrate (Ceres, the spec as `wheeltrack calibrate` runs it);
  2. with scipy.optimize.least_squares over wheeltrack.simulate, with the residual built here in
     NumPy/SciPy from the spec: the same channel (rail acceleration at node 71), the same
     anti-alias low-pass (Butterworth order 4, zero-phase, at 0.4 x the trace's sampling rate,
     scipy.signal.sosfiltfilt with the padding of post/filters.h), the same linear resampling
     at measured time + offset, divided by the same noise sd; the same parameter scales (log for
     the stiffnesses and the damping) and bounds, from the spec's initial values, the offset
     fitted too, and a forward-difference Jacobian with the spec's step (1e-4 of each range).
The standard errors of both come from the Jacobian at the optimum: C = s^2 (J^T J)^-1,
s^2 = 2 cost / (m - n), mapped to physical units by the delta method.

Run (after the build):
  PYTHONPATH=build/python /usr/bin/python3 examples/python/scipy_cross_check.py
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
import tomllib
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
from scipy import optimize, signal

import wheeltrack as wt

ROOT = Path(__file__).resolve().parents[2]
TWIN_SPEC = ROOT / "data" / "calibration" / "twin-rail-accel.toml"
FILTER_ORDER = 4            # the spec's anti-alias filter (calibration/core/sensors.cc)
CUTOFF_FRACTION = 0.4       # trace.channel.lowpass_hz = 0: 0.4 x the sampling rate
FD_RELATIVE_STEP = 1e-4     # optimizer.fd_relative_step: of each range (optimiser coordinates)
CACHED_RUNS = 8             # model runs kept: the Jacobian's offset column reuses the base run


class TwinResidual:
    """r(z) of the twin spec, z in [0, 1]^n: each parameter's optimiser coordinate (log or
    linear; the offset relative to its initial value) scaled to its range."""

    def __init__(self, spec_path: Path, scales: Dict[str, str]) -> None:
        spec = tomllib.loads(spec_path.read_text())
        folder = spec_path.parent
        self.case = wt.Case.load(str((folder / spec["base_case"]).resolve()))
        for override in spec.get("set", []):
            key, value = override.split("=", 1)
            self.case.set(key.strip(), value.strip())
        self.case.set("output.every", 1)  # the model's series at every step
        trace, = spec["trace"]
        channel, = trace["channel"]
        measured = np.loadtxt(folder / trace["file"], delimiter=",", skiprows=1)
        self.time, self.measured = measured[:, 0], measured[:, 1]
        rate = (len(self.time) - 1) / (self.time[-1] - self.time[0])
        self.cutoff_hz = channel.get("lowpass_hz", 0) or CUTOFF_FRACTION * rate
        self.channel_id = f"{channel['output']}:node={channel['node']}"
        self.noise_sd = channel["noise_sd"]
        self.names: List[str] = [p["key"] for p in spec["parameter"]]
        self.log = [scales[name] == "log" for name in self.names]
        initial = [p["initial"] for p in spec["parameter"]]
        lower = [p["lower"] for p in spec["parameter"]]
        upper = [p["upper"] for p in spec["parameter"]]
        offset = channel["offset"]
        self.names.append(f"{channel['column']}.offset")
        self.log.append(False)
        self.origin = [0.0] * (len(initial)) + [offset["initial"]]
        initial.append(offset["initial"])
        lower.append(offset["lower"])
        upper.append(offset["upper"])
        u = lambda x, j: math.log(x) if self.log[j] else x - self.origin[j]
        self.lo = np.array([u(x, j) for j, x in enumerate(lower)])
        self.hi = np.array([u(x, j) for j, x in enumerate(upper)])
        self.z0 = (np.array([u(x, j) for j, x in enumerate(initial)]) - self.lo) / (self.hi - self.lo)
        self.cache: Dict[tuple, tuple] = {}
        self.simulations = 0

    def physical(self, z: np.ndarray) -> np.ndarray:
        u = self.lo + np.asarray(z) * (self.hi - self.lo)
        return np.array([math.exp(v) if log else v + o
                         for v, log, o in zip(u, self.log, self.origin)])

    def model(self, values: tuple) -> tuple:
        """(time, low-passed channel) of the model parameters `values` (cached: an offset change
        needs no new run)."""
        if values not in self.cache:
            case = self.case.copy()
            for name, value in zip(self.names, values):
                case.set(name, value)
            result = wt.simulate(case, channels=[self.channel_id])
            series = np.array(result.channels[self.channel_id])
            fs = 1.0 / case.get("simulation.time_step")
            sos = signal.butter(FILTER_ORDER, self.cutoff_hz, fs=fs, output="sos")
            # post/filters.h's pad: long enough for the least damped pole pair to decay by e^-20.
            padlen = max(3 * (FILTER_ORDER + 1), math.ceil(
                20 * fs / (2 * math.pi * self.cutoff_hz * math.sin(math.pi / (2 * FILTER_ORDER)))))
            filtered = signal.sosfiltfilt(sos, series, padtype="odd",
                                          padlen=min(padlen, len(series) - 1))
            if len(self.cache) >= CACHED_RUNS:
                self.cache.pop(next(iter(self.cache)))
            self.cache[values] = (np.array(result.time), filtered)
            self.simulations += 1
        return self.cache[values]

    def __call__(self, z: np.ndarray) -> np.ndarray:
        x = self.physical(z)
        model_time, model = self.model(tuple(x[:-1]))
        simulated = np.interp(self.time + x[-1], model_time, model)
        return (simulated - self.measured) / self.noise_sd

    def standard_errors(self, z: np.ndarray, jacobian: np.ndarray, cost: float) -> np.ndarray:
        """Physical SEs from J (in z) at the optimum: s^2 (J^T J)^-1, then the delta method."""
        m, n = jacobian.shape
        s2 = 2 * cost / (m - n)
        covariance = s2 * np.linalg.inv(jacobian.T @ jacobian)
        x = self.physical(z)
        dx_dz = (self.hi - self.lo) * np.where(self.log, x, 1.0)
        return np.sqrt(np.diag(covariance)) * np.abs(dx_dz)


def cross_check(spec_path: Path = TWIN_SPEC) -> Dict[str, Any]:
    start = time.perf_counter()
    fit = wt.calibrate(str(spec_path))
    ceres_s = time.perf_counter() - start
    scales = {p["name"]: p["scale"] for p in fit.summary["parameters"]}
    residual = TwinResidual(spec_path, scales)
    start = time.perf_counter()
    result = optimize.least_squares(residual, residual.z0, bounds=(0.0, 1.0), method="trf",
                                    jac="2-point", diff_step=FD_RELATIVE_STEP, x_scale=1.0,
                                    ftol=1e-10, xtol=1e-10, gtol=1e-10)
    scipy_s = time.perf_counter() - start
    values = residual.physical(result.x)
    errors = residual.standard_errors(result.x, result.jac, result.cost)
    rows = []
    for j, name in enumerate(residual.names):
        ceres_value, ceres_se = fit.values[name], fit.standard_errors[name]
        combined = math.hypot(ceres_se, errors[j])
        rows.append({"name": name, "ceres": ceres_value, "ceres_se": ceres_se,
                     "scipy": values[j], "scipy_se": errors[j],
                     "difference_in_combined_se": abs(values[j] - ceres_value) / combined})
    ceres_point = [fit.values[name] for name in residual.names]
    z_ceres = np.array([(math.log(x) if log else x - o) for x, log, o in
                        zip(ceres_point, residual.log, residual.origin)])
    cost_at_ceres = 0.5 * float(np.sum(residual((z_ceres - residual.lo) /
                                                (residual.hi - residual.lo)) ** 2))
    return {"parameters": rows, "residuals": len(residual.time),
            "ceres": {"cost": fit.summary["cost"], "evaluations": fit.summary["evaluations"],
                      "residuals": fit.summary["residuals"], "wall_s": ceres_s},
            "scipy": {"cost": float(result.cost), "evaluations": int(result.nfev),
                      "simulations": residual.simulations, "status": result.message,
                      "wall_s": scipy_s, "cost_at_ceres_optimum": cost_at_ceres}}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", default=str(TWIN_SPEC))
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    report = cross_check(Path(args.spec))
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"{'parameter':38s} {'Ceres value':>13s} {'SE':>10s} {'SciPy value':>13s} "
          f"{'SE':>10s} {'|diff|/SE':>9s}")
    for r in report["parameters"]:
        print(f"{r['name']:38s} {r['ceres']:13.6g} {r['ceres_se']:10.3g} {r['scipy']:13.6g} "
              f"{r['scipy_se']:10.3g} {r['difference_in_combined_se']:9.3f}")
    c, s = report["ceres"], report["scipy"]
    print(f"cost: Ceres {c['cost']:.6f} ({c['evaluations']} evaluations, {c['wall_s']:.1f} s), "
          f"SciPy {s['cost']:.6f} ({s['evaluations']} evaluations, {s['simulations']} "
          f"simulations, {s['wall_s']:.1f} s); SciPy's residual at Ceres' optimum: "
          f"{s['cost_at_ceres_optimum']:.6f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
