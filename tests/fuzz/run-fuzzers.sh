#!/usr/bin/env bash
# Runs the libFuzzer targets for a bounded time each, on their seed corpora and regression
# inputs, and fails if any of them finds a crash (or a leak, timeout, out-of-memory, or exits
# with an error).
#
#   tests/fuzz/run-fuzzers.sh [BUILD_DIR [SECONDS]]
#   BUILD_DIR=build-fuzz SECONDS=300 tests/fuzz/run-fuzzers.sh
#
#   BUILD_DIR  the build folder with the fuzz_<target> binaries (default build-fuzz;
#              configure it with CXX=clang++ cmake -S . -B build-fuzz -DWHEELTRACK_FUZZ=ON)
#   SECONDS    time per target (default 60)
#   TARGETS    which targets, default "case_loader trace_csv spec_loader synth_options
#              frf_csv trace_mat trace_hdf5 study_resume"
#   FUZZ_ARGS  extra libFuzzer flags, e.g. "-jobs=2 -workers=2" or "-max_len=8192"
#
# The seed corpora (tests/fuzz/corpus/<target>/) and regressions (tests/fuzz/regressions/
# <target>/) are only read: new inputs go to BUILD_DIR/fuzz-corpus/<target>/, which persists
# between runs. Crash inputs go to BUILD_DIR/fuzz-artifacts/<time>/<target>/; reproduce one with
# BUILD_DIR/fuzz_<target> <file>, minimise it with -minimize_crash=1 -runs=10000 <file>.
#
# Exit status: 0 no finding, 1 a finding (the script names the files), 2 bad usage or missing
# binary.

# Bash counts SECONDS up from the value in the environment: read it first.
seconds_from_env=$SECONDS
set -u -o pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build_dir=${1:-${BUILD_DIR:-build-fuzz}}
seconds=${2:-${FUZZ_SECONDS:-$seconds_from_env}}
[[ $seconds == 0 && -z ${2:-} && -z ${FUZZ_SECONDS:-} ]] && seconds=60  # SECONDS not set
targets=${TARGETS:-case_loader trace_csv spec_loader synth_options frf_csv trace_mat trace_hdf5
  study_resume}
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds < 1)); then
  echo "run-fuzzers.sh: SECONDS must be a positive whole number, not '$seconds'" >&2
  exit 2
fi

declare -A seeds=([case_loader]=case [trace_csv]=trace [spec_loader]=spec [synth_options]=synth
  [frf_csv]=frf_csv [trace_mat]=trace_mat [trace_hdf5]=trace_hdf5 [study_resume]=study_resume)
stamp=$(date +%Y%m%d-%H%M%S)
status=0
for target in $targets; do
  binary=$build_dir/fuzz_$target
  if [[ ! -x $binary ]]; then
    echo "run-fuzzers.sh: no $binary; build it first (cmake -DWHEELTRACK_FUZZ=ON, target" \
      "fuzz_$target)" >&2
    exit 2
  fi
  corpus=$build_dir/fuzz-corpus/$target
  artifacts=$build_dir/fuzz-artifacts/$stamp/$target
  log=$artifacts/fuzz.log
  mkdir -p "$corpus" "$artifacts"
  inputs=("$corpus" "$here/corpus/${seeds[$target]}")
  [[ -d $here/regressions/$target ]] && inputs+=("$here/regressions/$target")
  dict=()
  [[ -f $here/$target.dict ]] && dict=("-dict=$here/$target.dict")

  echo "== fuzz_$target: ${seconds} s (log: $log)"
  # shellcheck disable=SC2086  # FUZZ_ARGS is a list of flags
  "$binary" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "${dict[@]}" ${FUZZ_ARGS:-} "${inputs[@]}" >"$log" 2>&1
  rc=$?

  findings=$(find "$artifacts" -maxdepth 1 -type f \
    \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | sort)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[bKM]*' "$log" | tail -n 1)
  echo "   exit ${rc}, ${runs:-?} executions, ${speed:-?} exec/s, ${cov:-no coverage line}"
  if [[ -n $findings ]]; then
    echo "   FINDING(S):"
    # shellcheck disable=SC2001
    sed 's/^/     /' <<<"$findings"
    grep -m 1 -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|fuzz: |wheeltrack: internal)' "$log" |
      sed 's/^/     /'
    status=1
  elif ((rc != 0)); then
    echo "   FAILED: the fuzzer exited with status $rc without a crash file; see $log" >&2
    tail -n 5 "$log" | sed 's/^/     /'
    status=1
  fi
done
exit $status
