#!/usr/bin/env bash
# Installs the Debian 12 packages wheeltrack needs, only those that are missing.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev          # Eigen 3.4: linear algebra
  libtomlplusplus-dev      # toml++ 3: case files
  libcli11-dev           # CLI11: command line
  nlohmann-json3-dev     # nlohmann/json 3: the JSON files of a run folder and the report's data
  liblapack-dev libopenblas0-pthread  # LAPACK, with OpenBLAS's optimised build at run time
  libsuitesparse-dev     # SuiteSparse KLU: the track's frequency response (src/frequency/)
  libgtest-dev libgmock-dev  # GoogleTest
  libbenchmark-dev       # Google Benchmark
  libceres-dev           # Ceres Solver 2.1 (calibration/)
  libnlopt-cxx-dev       # NLopt 2.7, C++ build (calibration/)
  clang libclang-rt-14-dev  # libFuzzer targets (scripts/fuzz.sh)
  chromium               # headless browser of the report test (tests/report/)
  python3                # the layering and code-shape checks (scripts/include-graph.py, code-shape.py)
  libmatio-dev           # matio: measured traces and FRFs in MATLAB .mat files (io/trace_mat.h)
  libhdf5-dev            # HDF5: measured data in HDF5 files, channels.h5 of a run (io/trace_hdf5.h)
  pybind11-dev python3-dev python3-numpy  # the Python module (python/)
  python3-pytest         # its tests, run from ctest (tests/python/)
  python3-scipy python3-h5py  # independent writers of .mat/HDF5 test files; the SciPy cross-check
  python3-matplotlib     # the plots of examples/python/
  libboost-dev           # Boost.Random's Sobol sequence (study/sampling.h)
  libopenmpi-dev openmpi-bin  # MPI: studies and calibrations over ranks (mpi/)
  strace                 # Mpi.NoLauncherNoInit: no MPI start without mpirun (tests/mpi/)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi
