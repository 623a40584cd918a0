#!/usr/bin/env python3
"""Projects the throughput of a wheeltrack study to many cores (docs/scaling.md).

A discrete-event simulation of the coordinator/worker scheme of study/executor.h and
mpi/mpi_executor.h: rank 0 hands out one point at a time to the next free worker; a worker
runs the point (a cost drawn from a measured study's per-point wall times), sends the result
back (latency L), the coordinator takes it (service time S: parse, journal append, fsync,
measured by sweep.json's coordinator_s / computed), then sends the worker its next point
(latency L). The coordinator serves one result at a time, so it saturates when the workers
together finish more than 1 / S points a second. Every core is counted as a worker (rank 0's
threads compute too in wheeltrack); the coordinator's own service time is not taken from one.

Usage: project-scaling.py SWEEP_JSON [--points N] [--latency-s L] [--service-s S]
                          [--startup-s T] [--cores 1,2,...]
"""
import argparse
import heapq
import json
import random
import statistics


def simulate(costs, workers, latency, service, startup):
    """Makespan (s) of running `costs` on `workers` with one coordinator."""
    queue = list(costs)
    queue.reverse()
    events = []  # (time a result reaches the coordinator, worker)
    for w in range(min(workers, len(queue))):
        heapq.heappush(events, (startup + latency + queue.pop(), w))
    coordinator_free = 0.0
    end = 0.0
    while events:
        arrival, w = heapq.heappop(events)
        start = max(arrival, coordinator_free)
        coordinator_free = start + service
        end = max(end, coordinator_free)
        if queue:
            heapq.heappush(events, (coordinator_free + 2 * latency + queue.pop(), w))
    return end


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_json")
    parser.add_argument("--points", type=int, default=100000)
    parser.add_argument("--latency-s", type=float, default=50e-6,
                        help="one-way message latency (s); default 50 us, a TCP cluster network")
    parser.add_argument("--service-s", type=float, default=None,
                        help="coordinator time per result (s); default: coordinator_s / computed")
    parser.add_argument("--startup-s", type=float, default=10.0,
                        help="launch and setup before the first point (s); default 10")
    parser.add_argument("--cores", default="1,2,8,32,128,512,1000")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    with open(args.sweep_json) as f:
        study = json.load(f)
    measured = [r["wall_s"] for r in study["rows"] if r.get("status") == "ok" and "wall_s" in r]
    service = args.service_s
    if service is None:
        if not study.get("computed") or "coordinator_s" not in study:
            raise SystemExit(f"{args.sweep_json}: no coordinator_s and computed of a run "
                             "(a merged or older sweep.json); give --service-s")
        service = study["coordinator_s"] / study["computed"]
    rng = random.Random(args.seed)
    costs = [rng.choice(measured) for _ in range(args.points)]
    total = sum(costs)
    print(json.dumps({
        "measured_points": len(measured),
        "cost_s": {"mean": statistics.mean(measured), "median": statistics.median(measured),
                   "min": min(measured), "max": max(measured)},
        "service_s": service, "latency_s": args.latency_s, "startup_s": args.startup_s,
        "points": args.points,
        "coordinator_limit_points_per_s": 1.0 / service if service > 0 else None,
    }, indent=1))
    print("| cores | makespan (s) | points/s | speed-up | efficiency |")
    print("|---|---|---|---|---|")
    for cores in (int(c) for c in args.cores.split(",")):
        makespan = simulate(costs, cores, args.latency_s, service, args.startup_s)
        speedup = total / makespan
        print(f"| {cores} | {makespan:.1f} | {args.points / makespan:.1f} | {speedup:.1f} | "
              f"{speedup / cores:.2f} |")


if __name__ == "__main__":
    main()
