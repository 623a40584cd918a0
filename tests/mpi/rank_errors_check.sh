#!/bin/sh
# How the ranks of an MPI job report errors (MpiSession::RunRank, mpi/mpi_executor.h).
# Usage: rank_errors_check.sh MPIEXEC NUMPROC_FLAG WHEELTRACK WHEELTRACK_MPI_CHECK
set -u
mpirun="$1 --allow-run-as-root --oversubscribe $2" wheeltrack=$3 check=$4
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
fail() { echo "FAIL: $1"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }

# The same error on every rank: printed once (by rank 0), exit code 2; stdout once.
$mpirun 3 "$check" --exit-same >"$out" 2>"$err"
code=$?
[ "$code" -eq 2 ] || fail "--exit-same: mpirun exit $code, not 2"
[ "$(grep -c 'the same on every rank' "$err")" -eq 1 ] || fail "--exit-same: error not printed once"
[ "$(grep -c 'normal output' "$out")" -eq 1 ] || fail "--exit-same: stdout not printed once"

# An error only rank 2 sees, while rank 0 waits for it in Map: "rank 2: ..." and the job aborts.
timeout 120 $mpirun 3 "$check" --exit-rank2 >"$out" 2>"$err"
code=$?
[ "$code" -ne 0 ] && [ "$code" -ne 124 ] || fail "--exit-rank2: mpirun exit $code (0 or a hang)"
grep -q '^rank 2: wheeltrack: error: only rank 2 cannot read it' "$err" || fail "--exit-rank2: no 'rank 2:' line"

# An error only rank 2 sees, the others ending normally: rank 2 prints it, exit code 2.
$mpirun 3 "$check" --exit-rank2-alone >"$out" 2>"$err"
code=$?
[ "$code" -eq 2 ] || fail "--exit-rank2-alone: mpirun exit $code, not 2"
[ "$(grep -c 'rank 2: wheeltrack: error: only rank 2 cannot write it' "$err")" -eq 1 ] ||
  fail "--exit-rank2-alone: no single 'rank 2:' line"

# A handler that throws (a broken contract): a clear line, and the job aborts.
timeout 120 $mpirun 3 "$check" --throw >"$out" 2>"$err"
code=$?
[ "$code" -ne 0 ] && [ "$code" -ne 124 ] || fail "--throw: mpirun exit $code (0 or a hang)"
grep -q '^rank 1: wheeltrack: internal error: task [0-9]*: the handler threw (it must not): boom' \
  "$err" || fail "--throw: no 'rank 1: ... the handler threw' line"

# The binary: a bad input on 3 ranks gives one error line and exit code 2.
$mpirun 3 "$wheeltrack" simulate /nonexistent/case.toml >"$out" 2>"$err"
code=$?
[ "$code" -eq 2 ] || fail "simulate of a missing file: mpirun exit $code, not 2"
[ "$(grep -c 'wheeltrack: error' "$err")" -eq 1 ] || fail "simulate: error not printed once"
$mpirun 3 "$wheeltrack" --version >"$out" 2>"$err" || fail "--version under mpirun"
[ "$(grep -c '^wheeltrack ' "$out")" -eq 1 ] || fail "--version printed other than once"
echo "ok: rank errors"
