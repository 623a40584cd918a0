cmake_minimum_required(VERSION 3.25)
project(wheeltrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WHEELTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WHEELTRACK_BUILD_TESTS "Build the tests" ON)
option(WHEELTRACK_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

add_compile_options(-Wall -Wextra)
if(WHEELTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)

# The core library: physics and I/O. It never includes Ceres or NLopt.
file(GLOB_RECURSE WHEELTRACK_CORE_SOURCES CONFIGURE_DEPENDS src/*.cc)
list(FILTER WHEELTRACK_CORE_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cc$")
add_library(wheeltrack_core STATIC ${WHEELTRACK_CORE_SOURCES})
target_include_directories(wheeltrack_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wheeltrack_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus CLI11::CLI11
                                             Threads::Threads)
target_compile_definitions(wheeltrack_core PUBLIC WHEELTRACK_VERSION="${PROJECT_VERSION}"
                           WHEELTRACK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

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

add_executable(wheeltrack src/cli/main.cc)
target_link_libraries(wheeltrack PRIVATE wheeltrack_core wheeltrack_calibration)

if(WHEELTRACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE WHEELTRACK_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cc)
  add_executable(wheeltrack_tests ${WHEELTRACK_TEST_SOURCES})
  target_include_directories(wheeltrack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(wheeltrack_tests PRIVATE wheeltrack_core wheeltrack_calibration GTest::gtest
                                               GTest::gtest_main)
  target_compile_definitions(wheeltrack_tests PRIVATE
                             WHEELTRACK_BINARY="$<TARGET_FILE:wheeltrack>")
  add_dependencies(wheeltrack_tests wheeltrack)
  gtest_discover_tests(wheeltrack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()

if(WHEELTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB WHEELTRACK_BENCH_SOURCES CONFIGURE_DEPENDS tests/bench/*.cc)
  add_executable(wheeltrack_bench ${WHEELTRACK_BENCH_SOURCES})
  target_link_libraries(wheeltrack_bench PRIVATE wheeltrack_core benchmark::benchmark)
endif()
