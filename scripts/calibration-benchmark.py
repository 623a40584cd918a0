#!/usr/bin/env python3
"""Twin-experiment benchmark of the calibration (issue 12): seeded draws of truth, offsets
and starting points; synthetic measurements by `wheeltrack synth`; one `wheeltrack calibrate`
per draw with the default strategy; a draw reaches the optimum when every model parameter
ends within 3 standard errors of its truth.

    scripts/calibration-benchmark.py --draws 20                  # 4 parameters + 3 offsets
    scripts/calibration-benchmark.py --draws 10 --parameters 7   # + deep ballast and shear

Each draw (seed = --seed + draw):
  * truth: each model parameter log-uniform in its TRUTH range below (the flat length
    uniform), so that no draw is the case file's default;
  * three channels sampled at --rate (rail acceleration at node 63, sleeper 7 displacement,
    wheelset acceleration), white noise of --noise x each channel's RMS, each channel with its
    own clock offset uniform in +-(--offset-range) s;
  * the spec: every parameter starts --spread off its truth (x (1 +- spread), the sign drawn),
    within fixed bounds that do not depend on the truth; every offset free within +-(--search)
    s, starting at 0; noise_sd = the true sd.
Writes DIR/results.csv (one row per draw) and DIR/summary.json; prints both.
"""
import argparse
import csv
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "data", "cases", "twin-short.toml")

# key, truth range (lo, hi), bounds (lower, upper), log-uniform truth draw
PARAMETERS_4 = [
    ("track.support.pad_stiffness", (100e6, 350e6), (30e6, 1.2e9), True),
    ("track.support.pad_damping", (20e3, 80e3), (4e3, 400e3), True),
    ("track.support.ballast_stiffness[0]", (80e6, 250e6), (20e6, 1e9), True),
    ("wheel.defect.length", (0.05, 0.09), (0.02, 0.13), False),
]
PARAMETERS_7 = PARAMETERS_4 + [
    ("track.support.ballast_damping[3]", (30e3, 80e3), (5e3, 400e3), True),
    ("track.support.ballast_stiffness[3]", (100e6, 220e6), (20e6, 1e9), True),
    ("track.support.shear_stiffness[0]", (8e6, 25e6), (1e6, 1e8), True),
]
CHANNELS = [
    ("r63", "rail_accel:node=63", {"output": "rail_accel", "node": 63}),
    ("s7", "sleeper_displacement:sleeper=7", {"output": "sleeper_displacement", "sleeper": 7}),
    ("w", "mass_accel:wheelset", {"output": "mass_accel", "mass": "wheelset"}),
]


def toml_value(v):
    if isinstance(v, str):
        return '"' + v + '"'
    return repr(v)


def draw_case(rng, parameters, args):
    truth, initial = {}, {}
    for key, (lo, hi), _, log in parameters:
        x = math.exp(rng.uniform(math.log(lo), math.log(hi))) if log else rng.uniform(lo, hi)
        truth[key] = x
        initial[key] = x * (1 + args.spread * rng.choice((-1, 1)))
    offsets = {name: rng.uniform(-args.offset_range, args.offset_range)
               for name, _, _ in CHANNELS}
    return truth, initial, offsets


def synth(wheeltrack, folder, truth, offsets, args, seed):
    """One trace file per channel (each has its own clock offset); returns the noise sds."""
    sets = []
    for key, value in truth.items():
        sets += ["--set", f"{key}={value!r}"]
    sds, files = {}, {}
    for k, (name, channel_id, _) in enumerate(CHANNELS):
        out = os.path.join(folder, f"{name}.csv")
        cmd = [wheeltrack, "synth", CASE, *sets, "--channel", f"{name}={channel_id}",
               "--rate", str(args.rate), "--noise-fraction", str(args.noise),
               "--offset", repr(offsets[name]), "--seed", str(seed * 10 + k), "--out", out]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError("synth failed: " + p.stderr.strip())
        m = re.search(rf"synth: {name}: rms \S+ \S+, noise sd (\S+)", p.stderr)
        sds[name] = float(m.group(1))
        files[name] = out
    return sds, files


def write_spec(path, parameters, initial, sds, files, args):
    lines = ['format_version = 1', 'name = "benchmark"', f'base_case = "{CASE}"', ""]
    for key, _, (lower, upper), _ in parameters:
        lines += ["[[parameter]]", f'key = "{key}"', f"initial = {initial[key]!r}",
                  f"lower = {lower!r}", f"upper = {upper!r}", ""]
    for name, _, mapping in CHANNELS:
        lines += ["[[trace]]", f'file = "{files[name]}"', "[[trace.channel]]",
                  f'column = "{name}"']
        lines += [f"{k} = {toml_value(v)}" for k, v in mapping.items()]
        lines += [f"noise_sd = {sds[name]!r}",
                  f"offset = {{ initial = 0.0, lower = {-args.search!r}, "
                  f"upper = {args.search!r}, fit = true }}", ""]
    lines += ["[optimizer]", f'method = "{args.method}"']
    lines += args.optimizer
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run_draw(wheeltrack, folder, draw, parameters, args):
    rng = random.Random(args.seed + draw)
    truth, initial, offsets = draw_case(rng, parameters, args)
    os.makedirs(folder, exist_ok=True)
    sds, files = synth(wheeltrack, folder, truth, offsets, args, args.seed + draw)
    spec = os.path.join(folder, "spec.toml")
    write_spec(spec, parameters, initial, sds, files, args)
    fit = os.path.join(folder, "fit")
    start = time.monotonic()
    p = subprocess.run([wheeltrack, "calibrate", spec, "--out", fit, "--overwrite"],
                       capture_output=True, text=True)
    wall = time.monotonic() - start
    with open(os.path.join(folder, "calibrate.log"), "w") as f:
        f.write(p.stderr)
    row = {"draw": draw, "exit": p.returncode, "wall_s": round(wall, 2)}
    result_file = os.path.join(fit, "calibration.json")
    if not os.path.exists(result_file):
        row.update(reached=False, worst_se=math.inf, success=False)
        return row
    with open(result_file) as f:
        result = json.load(f)
    worst = 0.0
    for e in result["parameters"]:
        if e["name"] in truth:
            se = e["standard_error"]
            z = abs(e["value"] - truth[e["name"]]) / se if se and se > 0 else math.inf
            worst = max(worst, z)
            row["z:" + e["name"]] = round(z, 2)
        elif e["name"].endswith(".offset"):
            row["offset_error_us:" + e["name"]] = round(
                1e6 * (e["value"] - offsets[e["name"][:-7]]), 2)
    row.update(reached=worst <= 3.0, worst_se=round(worst, 2), success=result["success"],
               s2=round(result["s2"], 4), evaluations=result["evaluations"],
               simulations=result["simulations"])
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wheeltrack", default=os.path.join(ROOT, "build", "wheeltrack"))
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--parameters", type=int, choices=(4, 7), default=4)
    ap.add_argument("--spread", type=float, default=0.4, help="start this fraction off")
    ap.add_argument("--offset-range", type=float, default=0.002, help="true offsets, s")
    ap.add_argument("--search", type=float, default=0.002, help="offset bounds, s")
    ap.add_argument("--noise", type=float, default=0.03, help="noise sd / channel RMS")
    ap.add_argument("--rate", type=float, default=20000.0, help="Hz")
    ap.add_argument("--method", default="ceres_lm")
    ap.add_argument("--optimizer", action="append", default=[],
                    help="extra [optimizer] line, e.g. 'starts = 3' (repeatable)")
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--out", default="/tmp/wheeltrack-calibration-benchmark")
    args = ap.parse_args()
    parameters = PARAMETERS_7 if args.parameters == 7 else PARAMETERS_4
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    rows = []
    for draw in range(args.draws):
        row = run_draw(args.wheeltrack, os.path.join(args.out, f"draw-{draw:02d}"), draw,
                       parameters, args)
        rows.append(row)
        print(f"draw {draw:2d}: reached={row['reached']} worst={row['worst_se']} SE "
              f"success={row['success']} exit={row['exit']} wall={row['wall_s']} s", flush=True)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(os.path.join(args.out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    walls = sorted(r["wall_s"] for r in rows)
    summary = {
        "draws": len(rows), "parameters": args.parameters, "spread": args.spread,
        "offset_range_s": args.offset_range, "search_s": args.search, "noise": args.noise,
        "method": args.method, "optimizer": args.optimizer,
        "reached": sum(r["reached"] for r in rows),
        "successful": sum(bool(r["success"]) for r in rows),
        "reached_and_successful": sum(bool(r["reached"] and r["success"]) for r in rows),
        "median_wall_s": walls[len(walls) // 2] if len(walls) % 2 else
        0.5 * (walls[len(walls) // 2 - 1] + walls[len(walls) // 2]),
        "max_wall_s": walls[-1],
    }
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
