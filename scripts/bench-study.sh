#!/usr/bin/env bash
# The speed-up of a study on 2 MPI ranks over 1 rank (docs/scaling.md, "Throughput"): a
# 200-point Latin hypercube of short runs of the paper case, for each simulated duration given
# (default: 10 ms, ~50 ms of computing per point; and 2 ms, ~14 ms per point, where the fixed
# cost of starting MPI weighs most). Each configuration runs REPS times, alternating, so that a
# change in the machine's load hits all alike. As a reference measured in the same run: the
# same study on 1 and 2 threads of one process (no MPI), the machine's own 2-core ceiling.
# Speed-ups are given end to end (the wall time of the command, mpirun's start and stop
# included) and inside the study (sweep.json's wall_s: the points, their journal, their table).
# Prints one JSON object. Usage: scripts/bench-study.sh [BUILD_DIR] [POINTS] [REPS] [DURATIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build} points=${2:-200} reps=${3:-3} durations=${4:-0.01,0.002}
bin="$PWD/$build/wheeltrack"
case_file="$PWD/data/cases/paper-60kmh.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none -n)
# Appends "WALL STUDY_WALL" of one run of "$@" to $work/$name (its folder removed after).
timed() {
  local name=$1 start=$EPOCHREALTIME end study
  shift
  "$@" --out "$work/run" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
  end=$EPOCHREALTIME
  study=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["wall_s"])' \
    "$work/run/sweep.json")
  rm -rf "$work/run"
  awk -v a="$start" -v b="$end" -v s="$study" 'BEGIN { printf "%.4f %.4f\n", b - a, s }' \
    >>"$work/$name"
}
IFS=, read -r -a duration_list <<<"$durations"
for duration in "${duration_list[@]}"; do
  study=(sweep "$case_file" --set "simulation.duration=$duration" --sample lhs
         --samples "$points" --seed 11 --vary track.support.pad_stiffness=5e7:5e8:log
         --vary vehicle.speed_kmh=30:150)
  for ((r = 0; r < reps; r++)); do
    timed "$duration.one_rank" "${mpirun[@]}" 1 "$bin" "${study[@]}" --threads 1
    timed "$duration.two_ranks" "${mpirun[@]}" 2 "$bin" "${study[@]}" --threads 1
    timed "$duration.one_thread" "$bin" "${study[@]}" --threads 1
    timed "$duration.two_threads" "$bin" "${study[@]}" --threads 2
  done
done
/usr/bin/python3 - "$work" "$points" "$durations" <<'PY'
import json, statistics, sys
work, points, durations = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(",")
m = statistics.median
out = {"points": points, "by_duration": []}
for d in durations:
    runs = {}
    for name in ("one_rank", "two_ranks", "one_thread", "two_threads"):
        rows = [line.split() for line in open(f"{work}/{d}.{name}")]
        runs[name] = {"wall_s": [float(a) for a, _ in rows], "study_s": [float(b) for _, b in rows]}
    ratio = lambda a, b, k: round(m(runs[a][k]) / m(runs[b][k]), 3)
    out["by_duration"].append({
        "simulated_s": float(d),
        "point_s": round(m(runs["one_thread"]["study_s"]) / points, 4),
        **runs,
        "speedup_two_ranks": ratio("one_rank", "two_ranks", "wall_s"),
        "speedup_two_ranks_in_study": ratio("one_rank", "two_ranks", "study_s"),
        "speedup_two_threads": ratio("one_thread", "two_threads", "wall_s"),
        "speedup_two_threads_in_study": ratio("one_thread", "two_threads", "study_s"),
        "mpi_fixed_s": round(m(runs["one_rank"]["wall_s"]) - m(runs["one_rank"]["study_s"]), 3),
        "process_fixed_s": round(m(runs["one_thread"]["wall_s"]) - m(runs["one_thread"]["study_s"]), 3),
    })
print(json.dumps(out, indent=1))
PY
