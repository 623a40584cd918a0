#!/usr/bin/env bash
# The speed-up of a study on 2 MPI ranks over 1 rank (docs/scaling.md): a 200-point Latin
# hypercube of short runs of the paper case, each configuration run REPS times, alternating so
# that a change in the machine's load hits both alike. As a reference measured in the same run,
# the same study on 1 and 2 threads of one process (no MPI): the machine's own 2-core ceiling.
# Prints one JSON object. Usage: scripts/bench-study.sh [BUILD_DIR] [POINTS] [REPS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build} points=${2:-200} reps=${3:-3}
bin="$PWD/$build/wheeltrack"
case_file="$PWD/data/cases/paper-60kmh.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
study=(sweep "$case_file" --set simulation.duration=0.002 --sample lhs --samples "$points"
       --seed 11 --vary track.support.pad_stiffness=5e7:5e8:log --vary vehicle.speed_kmh=30:150)
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none -n)
# Wall seconds of one run of "$@" (its folder removed after).
timed() {
  local start=$EPOCHREALTIME end
  "$@" --out "$work/run" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
  end=$EPOCHREALTIME
  rm -rf "$work/run"
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }'
}
one=() two=() t1=() t2=()
for ((r = 0; r < reps; r++)); do
  one+=("$(timed "${mpirun[@]}" 1 "$bin" "${study[@]}" --threads 1)")
  two+=("$(timed "${mpirun[@]}" 2 "$bin" "${study[@]}" --threads 1)")
  t1+=("$(timed "$bin" "${study[@]}" --threads 1)")
  t2+=("$(timed "$bin" "${study[@]}" --threads 2)")
done
/usr/bin/python3 - "$points" "${one[*]}" "${two[*]}" "${t1[*]}" "${t2[*]}" <<'PY'
import json, statistics, sys
points = int(sys.argv[1])
one, two, t1, t2 = ([float(x) for x in a.split()] for a in sys.argv[2:6])
m = statistics.median
print(json.dumps({
    "points": points,
    "one_rank_s": one, "two_ranks_s": two,
    "one_thread_s": t1, "two_threads_s": t2,
    "speedup_two_ranks": round(m(one) / m(two), 3),
    "speedup_two_threads": round(m(t1) / m(t2), 3),
    "points_per_s_two_ranks": round(points / m(two), 2),
}, indent=1))
PY
