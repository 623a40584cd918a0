#!/bin/sh
# On one node with no PML chosen, a rank runs on OpenMPI's ob1 (mpi/mpi_session.cc); a PML the
# user names (--mca pml, OMPI_MCA_pml) is left alone, and so is a job over several nodes.
# Usage: pml_choice_check.sh MPIEXEC NUMPROC_FLAG WHEELTRACK_MPI_CHECK
set -u
mpiexec=$1 np=$2 check=$3
unset OMPI_MCA_pml
run() { "$mpiexec" --allow-run-as-root --oversubscribe "$@" "$np" 2 "$check" --pml; }
got=$(run) || { echo "FAIL: the job failed"; exit 1; }
[ "$got" = "ob1" ] || { echo "FAIL: one node, no PML chosen: rank 0 has OMPI_MCA_pml='$got'"; exit 1; }
got=$(run --mca pml ^ucx) || { echo "FAIL: the job with --mca pml ^ucx failed"; exit 1; }
[ "$got" = "^ucx" ] || { echo "FAIL: --mca pml ^ucx became '$got'"; exit 1; }
echo "ok: one node: ob1 unless a PML is named (--mca pml ^ucx kept)"
