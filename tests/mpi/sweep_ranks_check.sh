#!/bin/sh
# A study on 3 MPI ranks gives the serial run's table, bit for bit (sweep.csv and sweep.h5),
# and a study resumed under mpirun from a serial run's progress completes it to the same table.
# Usage: sweep_ranks_check.sh MPIEXEC NUMPROC_FLAG WHEELTRACK CASE
set -u
mpirun="$1 --allow-run-as-root --oversubscribe $2" wheeltrack=$3 case=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir" || exit 1
fail() { echo "FAIL: $1"; cat "$dir"/*.err 2>/dev/null; exit 1; }
# 60 short runs of the paper case whose cost differs by the speed and the stiffness.
study="sweep $case --set simulation.duration=0.002 --sample lhs --samples 60 --seed 3
  --vary track.support.pad_stiffness=5e7:5e8:log --vary vehicle.speed_kmh=30:150"

# shellcheck disable=SC2086
"$wheeltrack" $study --threads 2 --out serial >serial.out 2>serial.err || fail "serial run"
# shellcheck disable=SC2086
$mpirun 3 "$wheeltrack" $study --out ranks >ranks.out 2>ranks.err || fail "mpirun -n 3"
grep -q "3 workers on 3 processes" ranks.out || fail "the points did not run on 3 ranks: $(cat ranks.out)"
[ "$(grep -c '^results:' ranks.out)" -eq 1 ] || fail "rank output printed more than once"
cmp serial/sweep.csv ranks/sweep.csv || fail "sweep.csv differs from the serial run's"
cmp serial/sweep.h5 ranks/sweep.h5 || fail "sweep.h5 differs from the serial run's"

# A progress journal with the first 20 points of the serial run, resumed on 3 ranks.
# shellcheck disable=SC2086
"$wheeltrack" $study --shard 1/1 --out resumed --threads 1 >/dev/null 2>&1 &
pid=$!
i=0
while [ "$(cat resumed.progress/points.jsonl 2>/dev/null | wc -l)" -lt 20 ] && [ $i -lt 3000 ]; do
  sleep 0.01; i=$((i + 1))
done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
[ -d resumed ] && fail "the killed run wrote its folder"
# shellcheck disable=SC2086
$mpirun 3 "$wheeltrack" $study --shard 1/1 --out resumed --resume >resume.out 2>resume.err ||
  fail "mpirun -n 3 --resume"
cmp serial/sweep.csv resumed/sweep.csv || fail "the resumed table differs from the serial run's"
resumed=$(sed -n 's/.* computed now, \([0-9]*\) resumed.*/\1/p' resume.out)
[ "${resumed:-0}" -ge 20 ] && [ "$resumed" -lt 60 ] || fail "resumed $resumed points, not 20 to 59"
echo "ok: 3 ranks and a resume on 3 ranks give the serial table bit for bit"
