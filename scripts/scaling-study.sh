#!/usr/bin/env bash
# The scaling study of docs/performance.md: `wheeltrack bench` on the paper case with longer
# rails and smaller time steps, one JSON object a line. Takes ~15 min (the 241-sleeper setup
# alone is several minutes: dense eigensolvers, cubic in the rail length).
#   scripts/scaling-study.sh [sleepers...]    default: 31 61 121 241, then 1/dt x 2 and x 4
set -euo pipefail
cd "$(dirname "$0")/.."
bench=(build/wheeltrack bench data/cases/paper-60kmh.toml --repeat 1 --no-throughput --quiet)
sleepers=("$@")
((${#sleepers[@]})) || sleepers=(31 61 121 241)
for n in "${sleepers[@]}"; do
  "${bench[@]}" --set "track.sleepers=$n"
done
if (($# == 0)); then
  "${bench[@]}" --set simulation.time_step=2.5e-6
  "${bench[@]}" --set simulation.time_step=1.25e-6
fi
