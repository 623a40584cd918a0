#!/usr/bin/env bash
# Builds the libFuzzer targets with Clang (build-fuzz/) and runs each for SECONDS (default 60).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
# -O1 and line tables only, as little compile time as the stack traces of a finding allow.
CXX=clang++ cmake -S . -B build-fuzz -DWHEELTRACK_FUZZ=ON -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only -DNDEBUG" \
  -DWHEELTRACK_BUILD_TESTS=OFF -DWHEELTRACK_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_case_loader fuzz_trace_csv fuzz_spec_loader \
  fuzz_synth_options fuzz_frf_csv fuzz_trace_mat fuzz_trace_hdf5 fuzz_study_resume
tests/fuzz/run-fuzzers.sh build-fuzz "$seconds"
