#!/bin/sh
# The binary started without an MPI launcher must not initialise MPI: a singleton MPI_Init
# execs orted (seen by strace), which is the control that shows the check can fail.
# Usage: no_launcher_check.sh WHEELTRACK WHEELTRACK_MPI_CHECK
set -u
wheeltrack=$1 check=$2
for v in OMPI_COMM_WORLD_SIZE OMPI_COMM_WORLD_RANK PMIX_RANK PMI_RANK PMI_SIZE MPI_LOCALNRANKS; do
  unset "$v"
done
status=$("$check" --launcher)
[ "$status" = "no launcher" ] || { echo "FAIL: StartedByMpiLauncher() true without mpirun"; exit 1; }
out=$("$wheeltrack" --version) || { echo "FAIL: wheeltrack --version exits non-zero"; exit 1; }
case $out in "wheeltrack "*) ;; *) echo "FAIL: --version printed '$out'"; exit 1 ;; esac
command -v strace >/dev/null || { echo "skipped: no strace to see whether MPI starts"; exit 77; }
trace=$(mktemp)
trap 'rm -f "$trace"' EXIT
strace -f -qq -e trace=execve -o "$trace" "$check" --init-anyway
grep -q orted "$trace" || { echo "FAIL (control): a singleton MPI_Init execs no orted here"; exit 1; }
start=$(date +%s%N)
strace -f -qq -e trace=execve -o "$trace" "$wheeltrack" --version >/dev/null
ms=$(( ($(date +%s%N) - start) / 1000000 ))
if grep -q orted "$trace"; then echo "FAIL: wheeltrack --version initialised MPI"; exit 1; fi
echo "ok: wheeltrack --version without mpirun: no MPI_Init, ${ms} ms under strace"
