cmake_minimum_required(VERSION 3.25)
project(wheeltrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries are linked into the Python module (python/) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(WHEELTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WHEELTRACK_BUILD_TESTS "Build the tests" ON)
option(WHEELTRACK_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(WHEELTRACK_PYTHON "Build the Python module wheeltrack (python/; pybind11, NumPy)" ON)

add_compile_options(-Wall -Wextra)

# Unity build (scripts/sanitize.sh, scripts/fuzz.sh; off in the normal build, whose incremental
# rebuilds it would slow): the .cc files of one folder are compiled in buckets of up to
# WHEELTRACK_UNITY_GROUP_SIZE per translation unit, so the heavy headers (Eigen, nlohmann/json,
# toml++, gtest) are parsed and instantiated once per bucket. Only the folders listed below are
# bucketed; a folder not listed (a new one) compiles file by file as before. In a bucket the
# files share one anonymous namespace, so helpers there need names unique in their folder
# (QuoteFrfField, not Quote). On a clash ("redefinition of ... {anonymous}::X"): rename the
# helper; where that is wrong, mark the file
#   set_source_files_properties(path/file.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# To add a folder, list it and check that all of it compiles as one bucket:
#   cmake -S . -B build-unity -DWHEELTRACK_UNITY_BUILD=ON -DWHEELTRACK_UNITY_GROUP_SIZE=1000
option(WHEELTRACK_UNITY_BUILD "Compile the sources of each folder in buckets (unity build)" OFF)
set(WHEELTRACK_UNITY_GROUP_SIZE 8 CACHE STRING "Sources per unity-build bucket")
set(WHEELTRACK_UNITY_FOLDERS
    src/base src/contact src/frequency src/integration src/io src/model src/post src/report
    src/track src/vehicle src/wheel src/cli calibration calibration/core calibration/ceres
    calibration/nlopt tests/base tests/calibration tests/cli tests/contact tests/frequency
    tests/integration tests/io tests/model tests/post tests/regression tests/report tests/track
    tests/verification tests/wheel)
if(WHEELTRACK_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  foreach(folder ${WHEELTRACK_UNITY_FOLDERS})
    file(GLOB folder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
    list(SORT folder_sources)
    set(index 0)
    foreach(source ${folder_sources})
      math(EXPR bucket "${index} / ${WHEELTRACK_UNITY_GROUP_SIZE}")
      set_source_files_properties(${source} PROPERTIES UNITY_GROUP "${folder}/${bucket}")
      math(EXPR index "${index} + 1")
    endforeach()
  endforeach()
  # Sources without a UNITY_GROUP (other folders, generated files) compile one by one.
  function(wheeltrack_unity_group_mode directory)
    get_directory_property(targets DIRECTORY ${directory} BUILDSYSTEM_TARGETS)
    if(targets)
      set_target_properties(${targets} PROPERTIES UNITY_BUILD_MODE GROUP)
    endif()
    get_directory_property(subdirectories DIRECTORY ${directory} SUBDIRECTORIES)
    foreach(subdirectory ${subdirectories})
      wheeltrack_unity_group_mode(${subdirectory})
    endforeach()
  endfunction()
  cmake_language(DEFER CALL wheeltrack_unity_group_mode ${CMAKE_CURRENT_SOURCE_DIR})
endif()
if(WHEELTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # JSON: the run folder's files, the report's data
# LAPACK for the modal solver's dense eigenproblems (integration/dense_eigen.h); at run time
# Debian's alternatives pick the provider, OpenBLAS when installed (scripts/install-deps.sh).
set(BLA_VENDOR Generic)  # libblas/liblapack: the system alternatives, not ATLAS directly
find_package(LAPACK REQUIRED)
# SuiteSparse KLU: the sparse complex LU of the track's frequency response
# (frequency/frequency_response.h). Debian's libsuitesparse-dev has no CMake config.
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_library(SUITESPARSE_AMD_LIBRARY amd REQUIRED)
find_library(SUITESPARSE_COLAMD_LIBRARY colamd REQUIRED)
find_library(SUITESPARSE_BTF_LIBRARY btf REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
set(KLU_LIBRARIES ${KLU_LIBRARY} ${SUITESPARSE_AMD_LIBRARY} ${SUITESPARSE_COLAMD_LIBRARY}
                  ${SUITESPARSE_BTF_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})

# Measured data in MATLAB .mat files (matio: v4, v5/v7 and v7.3) and HDF5 files (the C
# library): io/trace_mat.h, io/trace_hdf5.h. Debian's matio has no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# hdf5-serial, not the alternatives link hdf5.pc (which an MPI build of HDF5 may take over):
# matio links the serial library, and both must be the same one.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)

# The core library: physics and I/O. It never includes Ceres or NLopt.
file(GLOB_RECURSE WHEELTRACK_CORE_SOURCES CONFIGURE_DEPENDS src/*.cc)
list(FILTER WHEELTRACK_CORE_SOURCES EXCLUDE REGEX ".*/src/cli/.*")
add_library(wheeltrack_core STATIC ${WHEELTRACK_CORE_SOURCES})
# The modal solver's per-mode loops: vectorised reductions (omp simd, no OpenMP runtime).
# Clang at the sanitizer builds' -O1 declines some of them and says so (-Wpass-failed).
set_source_files_properties(src/integration/modal_kernels.cc PROPERTIES COMPILE_OPTIONS
                            "-fopenmp-simd;$<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>"
                            SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(wheeltrack_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wheeltrack_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus CLI11::CLI11
                                             nlohmann_json::nlohmann_json Threads::Threads
                                             LAPACK::LAPACK ${KLU_LIBRARIES} PkgConfig::MATIO
                                             PkgConfig::HDF5 ${CMAKE_DL_LIBS})
target_include_directories(wheeltrack_core SYSTEM PUBLIC ${KLU_INCLUDE_DIR})
target_compile_definitions(wheeltrack_core PUBLIC WHEELTRACK_VERSION="${PROJECT_VERSION}")

# The report's template (report/) and uPlot (third_party/uplot/), embedded into the binary as
# byte arrays (src/report/assets.h) so that `wheeltrack report` needs no file at run time.
set(WHEELTRACK_REPORT_ASSETS
    report/template.html report/common.js report/simulation.js report/sweep.js
    report/calibration.js report/receptance.js report/hammer.js report/main.js report/report.css
    report/embed_assets.cmake
    third_party/uplot/uPlot.iife.min.js third_party/uplot/uPlot.min.css
    third_party/uplot/LICENSE third_party/uplot/VERSION)
list(TRANSFORM WHEELTRACK_REPORT_ASSETS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(WHEELTRACK_REPORT_ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cc)
add_custom_command(
  OUTPUT ${WHEELTRACK_REPORT_ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUTPUT=${WHEELTRACK_REPORT_ASSETS_CC} -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_assets.cmake
  DEPENDS ${WHEELTRACK_REPORT_ASSETS}
  COMMENT "Embedding the report template and uPlot"
  VERBATIM)
target_sources(wheeltrack_core PRIVATE ${WHEELTRACK_REPORT_ASSETS_CC})

# Calibration: optimiser adapters (Ceres, NLopt) over the core's residual function. Only this
# library includes Ceres and NLopt.
find_package(Ceres 2.1 REQUIRED)
# NLopt ships two CMake configs (C and C++ builds); the C++ one has StoGO and AGS.
find_package(NLopt 2.7 REQUIRED CONFIG NAMES NLopt
             PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
file(GLOB_RECURSE WHEELTRACK_CALIBRATION_SOURCES CONFIGURE_DEPENDS calibration/*.cc)
add_library(wheeltrack_calibration STATIC ${WHEELTRACK_CALIBRATION_SOURCES})
target_include_directories(wheeltrack_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/calibration)
target_link_libraries(wheeltrack_calibration PUBLIC wheeltrack_core Ceres::ceres NLopt::nlopt_cxx)

# The commands (src/cli/): every entry point of the binary, over the core and the calibration.
file(GLOB WHEELTRACK_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cc)
list(FILTER WHEELTRACK_CLI_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cc$")
add_library(wheeltrack_cli STATIC ${WHEELTRACK_CLI_SOURCES})
target_link_libraries(wheeltrack_cli PUBLIC wheeltrack_core wheeltrack_calibration)

add_executable(wheeltrack src/cli/main.cc)
target_link_libraries(wheeltrack PRIVATE wheeltrack_cli)

# MPI (mpi/): the study executor over ranks, installed by main() when mpirun started the binary.
# Only the binary links it; the core and the Python module never include MPI.
option(WHEELTRACK_MPI "Run studies over MPI ranks under mpirun (mpi/; needs MPI 3)" ON)
if(WHEELTRACK_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)
  find_package(MPI 3 COMPONENTS CXX)
endif()
set(WHEELTRACK_MPI_TESTS Mpi.ExecutorThreeRanks Mpi.ExecutorOneRank Mpi.NoLauncherNoInit
                         Mpi.RankErrors Mpi.SweepThreeRanksEqualsSerial)
list(APPEND WHEELTRACK_MPI_TESTS Mpi.CalibrateColumns Mpi.CalibrateStarts Mpi.PmlChoice)
set(WHEELTRACK_MPI_SKIPPED "WHEELTRACK_MPI=OFF")
if(WHEELTRACK_MPI AND MPI_CXX_FOUND)
  file(GLOB WHEELTRACK_MPI_SOURCES CONFIGURE_DEPENDS mpi/*.cc)
  add_library(wheeltrack_mpi STATIC ${WHEELTRACK_MPI_SOURCES})
  target_include_directories(wheeltrack_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wheeltrack_mpi PUBLIC wheeltrack_core MPI::MPI_CXX)
  # OpenMPI's folder of openmpi-mca-params.conf, which mpi_session.cc reads for a chosen PML
  # ("" elsewhere: then it never picks one).
  find_program(WHEELTRACK_OMPI_INFO ompi_info)
  set(ompi_sysconfdir "")
  if(WHEELTRACK_OMPI_INFO)
    execute_process(COMMAND ${WHEELTRACK_OMPI_INFO} --path sysconfdir OUTPUT_VARIABLE ompi_path
                    ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    string(REGEX REPLACE "^.*Sysconfdir: *" "" ompi_sysconfdir "${ompi_path}")
  endif()
  target_compile_definitions(wheeltrack_mpi PRIVATE
                             WHEELTRACK_OMPI_SYSCONFDIR="${ompi_sysconfdir}")
  target_link_libraries(wheeltrack PRIVATE wheeltrack_mpi)
  target_compile_definitions(wheeltrack PRIVATE WHEELTRACK_HAVE_MPI)
  set(WHEELTRACK_MPI_SKIPPED "no mpiexec found")
elseif(WHEELTRACK_MPI)
  set(WHEELTRACK_MPI_SKIPPED "MPI 3 (C bindings) not found")
endif()
if(WHEELTRACK_BUILD_TESTS AND TARGET wheeltrack_mpi AND MPIEXEC_EXECUTABLE)
  enable_testing()
  add_executable(wheeltrack_mpi_check tests/mpi/mpi_executor_check.cc)
  target_link_libraries(wheeltrack_mpi_check PRIVATE wheeltrack_mpi)
  set(WHEELTRACK_MPIRUN ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                        ${MPIEXEC_NUMPROC_FLAG})
  add_test(NAME Mpi.ExecutorThreeRanks
           COMMAND ${WHEELTRACK_MPIRUN} 3 $<TARGET_FILE:wheeltrack_mpi_check>)
  add_test(NAME Mpi.ExecutorOneRank
           COMMAND ${WHEELTRACK_MPIRUN} 1 $<TARGET_FILE:wheeltrack_mpi_check>)
  add_test(NAME Mpi.PmlChoice
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/pml_choice_check.sh
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} $<TARGET_FILE:wheeltrack_mpi_check>)
  add_test(NAME Mpi.NoLauncherNoInit
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/no_launcher_check.sh
                   $<TARGET_FILE:wheeltrack> $<TARGET_FILE:wheeltrack_mpi_check>)
  add_test(NAME Mpi.RankErrors
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/rank_errors_check.sh
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} $<TARGET_FILE:wheeltrack>
                   $<TARGET_FILE:wheeltrack_mpi_check>)
  add_test(NAME Mpi.SweepThreeRanksEqualsSerial
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/sweep_ranks_check.sh
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} $<TARGET_FILE:wheeltrack>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/cases/paper-60kmh.toml)
  # calibrate on 3 ranks (the Jacobian's columns, or the independent starts, over them) = the
  # serial run, bit for bit.
  add_test(NAME Mpi.CalibrateColumns
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/calibrate_ranks_check.sh
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} $<TARGET_FILE:wheeltrack> columns
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/calibration/twin-rail-accel.toml)
  add_test(NAME Mpi.CalibrateStarts
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/calibrate_ranks_check.sh
                   ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} $<TARGET_FILE:wheeltrack> starts
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/calibration/twin-rail-accel.toml
                   --set optimizer.starts=3 --set optimizer.stop_at_success=false
                   --set optimizer.max_iterations=4)
  set_tests_properties(${WHEELTRACK_MPI_TESTS} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
elseif(WHEELTRACK_BUILD_TESTS)
  enable_testing()
  foreach(mpi_test ${WHEELTRACK_MPI_TESTS})
    add_test(NAME ${mpi_test}
             COMMAND sh -c "echo 'skipped: ${WHEELTRACK_MPI_SKIPPED}'; exit 77")
    set_tests_properties(${mpi_test} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()

# The Python module (python/): built when pybind11 and Debian's python3 with NumPy are found.
if(WHEELTRACK_PYTHON)
  add_subdirectory(python)
endif()

if(WHEELTRACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE WHEELTRACK_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
  add_executable(wheeltrack_tests ${WHEELTRACK_TEST_SOURCES})
  target_include_directories(wheeltrack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(wheeltrack_tests PRIVATE wheeltrack_cli GTest::gtest
                                               GTest::gtest_main)
  target_compile_definitions(wheeltrack_tests PRIVATE
                             WHEELTRACK_BINARY="$<TARGET_FILE:wheeltrack>"
                             WHEELTRACK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(wheeltrack_tests wheeltrack)
  gtest_discover_tests(wheeltrack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  # The layering of the source tree (docs/decisions/0008-layered-structure.md) and the size of
  # files and functions, checked on every test run.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME Structure.IncludeRules
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/include-graph.py --check
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME Structure.CodeShape
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/code-shape.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()

if(WHEELTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB WHEELTRACK_BENCH_SOURCES CONFIGURE_DEPENDS tests/bench/*.cc)
  add_executable(wheeltrack_bench ${WHEELTRACK_BENCH_SOURCES})
  target_link_libraries(wheeltrack_bench PRIVATE wheeltrack_core benchmark::benchmark)
  target_compile_definitions(wheeltrack_bench PRIVATE
                             WHEELTRACK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

# libFuzzer targets (tests/fuzz/), Clang only:
#   CXX=clang++ cmake -S . -B build-fuzz -DWHEELTRACK_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DWHEELTRACK_BUILD_TESTS=OFF -DWHEELTRACK_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz -j --target fuzz_case_loader fuzz_trace_csv fuzz_spec_loader \
#     fuzz_synth_options fuzz_frf_csv fuzz_trace_mat fuzz_trace_hdf5 fuzz_study_resume
#   tests/fuzz/run-fuzzers.sh build-fuzz 60
option(WHEELTRACK_FUZZ "Build the libFuzzer targets fuzz_* of tests/fuzz/ (Clang)"
       OFF)
if(WHEELTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WHEELTRACK_FUZZ needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CXX=clang++")
  endif()
  # The core sources once more, instrumented for coverage and with ASan and UBSan (a UBSan
  # report aborts, so that libFuzzer saves the input). toml++ is used header-only here, so that
  # its parser is instrumented too; the ignorelist skips its one known UB (see the file).
  add_library(wheeltrack_fuzz_core STATIC ${WHEELTRACK_CORE_SOURCES} tests/fuzz/fuzz_support.cc)
  target_compile_options(wheeltrack_fuzz_core PUBLIC
      -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
      -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/ubsan_ignorelist.txt
      -fno-omit-frame-pointer -gline-tables-only)
  target_include_directories(wheeltrack_fuzz_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                         ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz)
  target_include_directories(wheeltrack_fuzz_core SYSTEM PUBLIC
      $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES> ${KLU_INCLUDE_DIR})
  target_compile_definitions(wheeltrack_fuzz_core PUBLIC TOML_HEADER_ONLY=1
                             WHEELTRACK_VERSION="${PROJECT_VERSION}"
                             WHEELTRACK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(wheeltrack_fuzz_core PUBLIC Eigen3::Eigen CLI11::CLI11
                                             nlohmann_json::nlohmann_json Threads::Threads
                                             ${KLU_LIBRARIES} PkgConfig::MATIO PkgConfig::HDF5)
  # The calibration spec loader and synth's option checks, over the instrumented core.
  add_library(wheeltrack_fuzz_calibration STATIC calibration/core/spec.cc
              calibration/core/sensors.cc src/cli/synth.cc)
  target_include_directories(wheeltrack_fuzz_calibration PUBLIC
                             ${CMAKE_CURRENT_SOURCE_DIR}/calibration)
  # synth.cc reaches the simulation, and so LAPACK (not called: the options are checked first).
  target_link_libraries(wheeltrack_fuzz_calibration PUBLIC wheeltrack_fuzz_core LAPACK::LAPACK)
  # trace_mat and trace_hdf5 write well-formed files through matio and libhdf5 (not
  # instrumented) and fuzz the readers' checks on them (tests/fuzz/measured_fuzz_support.h).
  foreach(fuzz_target case_loader trace_csv spec_loader synth_options frf_csv trace_mat
                      trace_hdf5 study_resume)
    add_executable(fuzz_${fuzz_target} tests/fuzz/${fuzz_target}_fuzz.cc)
    target_link_libraries(fuzz_${fuzz_target} PRIVATE wheeltrack_fuzz_calibration)
    # --wrap=_Exit: a WT_CHECK failure becomes a crash libFuzzer records (fuzz_support.h).
    target_link_options(fuzz_${fuzz_target} PRIVATE -fsanitize=fuzzer,address,undefined
                        -Wl,--wrap=_Exit)
  endforeach()
endif()
