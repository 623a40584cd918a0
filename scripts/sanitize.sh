#!/usr/bin/env bash
# Builds with AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/) and runs the unit
# tests and the bad-input suites under them. The long runs (full paper case, twin and
# multi-start calibrations, whole calibrations through the binary) are left out to keep the
# time small; they run in the normal build, and their parts run here as unit tests.
set -euo pipefail
cd "$(dirname "$0")/.."
# -O1 without debug info: the instrumented build compiles about twice as fast as -O2 -g.
# Unity build (CMakeLists.txt, WHEELTRACK_UNITY_BUILD): the sources of a folder in buckets of 8.
# No MPI: its tests run mpirun over the normal build (an uninstrumented libmpi's allocations
# would be leak reports here); the executor's logic they use is tested here with threads.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1" -DWHEELTRACK_SANITIZE=ON \
  -DWHEELTRACK_BUILD_BENCHMARKS=OFF -DWHEELTRACK_UNITY_BUILD=ON -DWHEELTRACK_MPI=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" \
  -E '^(PaperCase60|Impacts|Twin|CalibrationPaperTargets|VerificationMovingLoad|SolverAgreement|RunCalibrationStarts|CliCalibrateNoFalseSuccess|CliInterrupt|NonlinearSupportRun|NonlinearSupportDynamic|SupportOutputRun|ReportBrowser|ReportSize|TrackFrequencyResponse\.EqualsADenseComplexSolve|HammerTest\.DirectSolverMatchesExactReceptance|CliCalibrateGoodPath\.SpecFittedToml|ReportSimulation\.(HasEveryChannel|DecimatedTraces|LoadDistribution|IsOneSelfContained)|VariableStep\.|VariableStepHint\.IrregularRail|BasisReuse\.(ModalRun|ModesDoNot|DampingOnly)|CliBench\.(PrintsOneJson|CalibrationSpecAlone)|CalibrateMeasured\.MatV5V73AndHdf5GiveTheCsvFit|CliCalibrateGoodPath\.SynthThenCalibrateWritesTheResultFolder|CliOwnership\.CalibrateTakesForceDeleteAndMarksItsFolder|ReportSimulation\.ReportCommandWritesTheSamePageWhereAsked|OutputFormatRun\.|FitAnalysisNoiseTest\.|FitAnalysisConvergence\.|RunCalibrationBudget\.|CalibrationProblemCase\.EvaluationsDoNoTomlEncodingOrDecoding|CliStudy\.KilledHalfway|Mpi\.)'
