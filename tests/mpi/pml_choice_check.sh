#!/bin/sh
# On one node with no PML chosen, a rank runs on OpenMPI's ob1 (mpi/mpi_session.cc); a PML the
# user names (--mca pml, OMPI_MCA_pml, a parameter file's include list) is left alone; an
# exclusion that spares ob1 (Debian's own `pml = ^ucx`) is not a choice.
# Usage: pml_choice_check.sh MPIEXEC NUMPROC_FLAG WHEELTRACK_MPI_CHECK
set -u
mpiexec=$1 np=$2 check=$3
unset OMPI_MCA_pml
run() { "$mpiexec" --allow-run-as-root --oversubscribe "$@" "$np" 2 "$check" --pml; }
got=$(run) || { echo "FAIL: the job failed"; exit 1; }
[ "$got" = "ob1" ] || { echo "FAIL: one node, no PML chosen: rank 0 has OMPI_MCA_pml='$got'"; exit 1; }
got=$(run --mca pml ^ucx) || { echo "FAIL: the job with --mca pml ^ucx failed"; exit 1; }
[ "$got" = "^ucx" ] || { echo "FAIL: --mca pml ^ucx became '$got'"; exit 1; }
conf=$(mktemp)
trap 'rm -f "$conf"' EXIT
printf '# pml = ^ucx\npml = ob1,cm\n' >"$conf"
got=$(OMPI_MCA_mca_base_param_files=$conf run) || { echo "FAIL: the job with $conf failed"; exit 1; }
[ "$got" = "(unset)" ] || { echo "FAIL: a parameter file's 'pml = ob1,cm' was overridden: '$got'"; exit 1; }
printf 'btl = ^openib\n  pml=^ucx\n' >"$conf"
got=$(OMPI_MCA_mca_base_param_files=$conf run) || { echo "FAIL: the job with $conf failed"; exit 1; }
[ "$got" = "ob1" ] || { echo "FAIL: with a file's 'pml=^ucx' rank 0 has '$got'"; exit 1; }
# The first file of the list that names a PML wins (OpenMPI reads the list from its end): the
# user's include list over the system's exclusion.
system=$(mktemp)
trap 'rm -f "$conf" "$system"' EXIT
printf 'pml = ob1,cm\n' >"$conf"
printf 'pml = ^ucx\n' >"$system"
got=$(OMPI_MCA_mca_base_param_files=$conf,$system run) || { echo "FAIL: two files"; exit 1; }
[ "$got" = "(unset)" ] || { echo "FAIL: the first file's 'pml = ob1,cm' lost to the second's: '$got'"; exit 1; }
printf 'btl = ^openib\n' >"$conf"
got=$(OMPI_MCA_mca_base_param_files=$conf,$system run) || { echo "FAIL: two files"; exit 1; }
[ "$got" = "ob1" ] || { echo "FAIL: no pml in the first file, '^ucx' in the second: '$got'"; exit 1; }
echo "ok: one node: ob1 unless a PML is named (--mca pml ^ucx, a file's include list kept;" \
  "the first file naming one wins)"
