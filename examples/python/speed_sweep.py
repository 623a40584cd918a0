"""A speed sweep of the paper case: peak contact force and wheelset acceleration against speed.

Loads data/cases/paper-60kmh.toml, runs it at each speed with the modal solver and longer steps
between the impacts (integration.max_step_factor = 16; docs/performance.md), in two Python
threads (the runs release the GIL), and plots both figures against speed with matplotlib (Agg
backend) into a PNG.

Run (after the build):
  PYTHONPATH=build/python /usr/bin/python3 examples/python/speed_sweep.py --out runs/speed_sweep.png
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import wheeltrack as wt  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
PAPER_CASE = ROOT / "data" / "cases" / "paper-60kmh.toml"


def run_at(base: wt.Case, speed_kmh: float) -> dict:
    case = base.copy()
    case.set("vehicle.speed_kmh", speed_kmh)
    result = wt.simulate(case, channels=["contact_force", "mass_accel:wheelset"], solver="modal")
    summary = result.summary
    return {"speed_kmh": speed_kmh, "peak_force_kn": summary["peak"]["contact_force_N"] / 1e3,
            "wheelset_accel_g": summary["accel_g"]["wheelset"]}


def sweep(speeds_kmh, threads: int = 2, max_step_factor: int = 16) -> list:
    base = wt.Case.load(str(PAPER_CASE))
    base.set("integration.max_step_factor", max_step_factor)
    with ThreadPoolExecutor(max_workers=threads) as pool:
        return list(pool.map(lambda v: run_at(base, v), speeds_kmh))


def plot(rows: list, path: Path) -> None:
    speed = np.array([r["speed_kmh"] for r in rows])
    fig, force_axis = plt.subplots(figsize=(7, 4))
    force_axis.plot(speed, [r["peak_force_kn"] for r in rows], "o-", color="tab:red")
    force_axis.set_xlabel("speed [km/h]")
    force_axis.set_ylabel("peak contact force [kN]", color="tab:red")
    accel_axis = force_axis.twinx()
    accel_axis.plot(speed, [r["wheelset_accel_g"] for r in rows], "s--", color="tab:blue")
    accel_axis.set_ylabel("peak wheelset acceleration [g]", color="tab:blue")
    force_axis.set_title(f"{PAPER_CASE.stem}: wheel flat impact against speed")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="runs/speed_sweep.png", help="the PNG to write")
    parser.add_argument("--speeds", default="30:120:10", help="FROM:TO:STEP in km/h")
    args = parser.parse_args()
    lo, hi, step = (float(x) for x in args.speeds.split(":"))
    rows = sweep(np.arange(lo, hi + step / 2, step))
    for r in rows:
        print(f"{r['speed_kmh']:6.1f} km/h  peak force {r['peak_force_kn']:8.1f} kN  "
              f"wheelset {r['wheelset_accel_g']:6.2f} g")
    plot(rows, Path(args.out))
    print(f"plot: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
