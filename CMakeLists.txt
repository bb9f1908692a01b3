# squeeze-powerlaw: squeeze-flow force between rigid spheres in a power-law fluid, for LAMMPS.
# SPDX-License-Identifier: GPL-2.0-or-later
#
# Two layers, each buildable on its own:
#  - always: the header-only physics core, the fitter (squeeze-fit), the benchmark (squeeze-bench)
#    and their GoogleTest tests; needs GSL and GoogleTest only.
#  - with -DSQUEEZE_LAMMPS_DIR=<LAMMPS source tree>: LAMMPS itself (MPI, OpenMP, KOKKOS, GRANULAR,
#    COLLOID) with our styles compiled in, that release's force-style test harness, and the LAMMPS
#    tests; adding -DSQUEEZE_LAMMPS_BUILD_DIR=<built LAMMPS> -DSQUEEZE_PLUGIN_DIR=<plugin dir>:
#    the same tests against that LAMMPS with our styles loaded as a plugin.
cmake_minimum_required(VERSION 3.16)
project(squeeze-powerlaw VERSION 1.0.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

set(SQUEEZE_LAMMPS_DIR "" CACHE PATH "LAMMPS source tree (top directory); empty: build without LAMMPS")
option(SQUEEZE_KOKKOS "Compile the Kokkos variant squeeze/powerlaw/kk (needs KOKKOS in LAMMPS)" ON)
set(SQUEEZE_POTENTIALS_DIR ${PROJECT_SOURCE_DIR}/potentials)

enable_testing()
find_package(GSL REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# ---- physics core (header-only) --------------------------------------------------------------
add_library(squeeze_core INTERFACE)
target_include_directories(squeeze_core INTERFACE ${PROJECT_SOURCE_DIR}/src)

# ---- fitter ----------------------------------------------------------------------------------
add_executable(squeeze-fit fitter/squeeze_fit.cpp fitter/fit_forms.cpp)
target_include_directories(squeeze-fit PRIVATE ${PROJECT_SOURCE_DIR}/fitter)
target_link_libraries(squeeze-fit PRIVATE squeeze_core GSL::gsl GSL::gslcblas)
target_compile_definitions(squeeze-fit PRIVATE SQUEEZE_VERSION="${PROJECT_VERSION}")

# ---- benchmark: error against run time -------------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(squeeze-bench bench/squeeze_bench.cpp fitter/fit_forms.cpp)
  target_include_directories(squeeze-bench PRIVATE ${PROJECT_SOURCE_DIR}/fitter)
  target_link_libraries(squeeze-bench PRIVATE squeeze_core GSL::gsl GSL::gslcblas benchmark::benchmark)
  target_compile_definitions(squeeze-bench PRIVATE SQUEEZE_POTENTIALS_DIR="${SQUEEZE_POTENTIALS_DIR}")
else()
  message(WARNING "Google Benchmark not found: squeeze-bench is not built")
endif()

# ---- core tests ------------------------------------------------------------------------------
add_executable(test_squeeze_core tests/test_reference.cpp tests/test_forms.cpp tests/test_coeff_file.cpp
                                 tests/test_force.cpp tests/test_fitter.cpp tests/test_stability.cpp
                                 tests/test_pair.cpp tests/test_shipped_files.cpp tests/test_implicit.cpp
                                 fitter/fit_forms.cpp)
target_include_directories(test_squeeze_core PRIVATE ${PROJECT_SOURCE_DIR}/fitter ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_squeeze_core PRIVATE squeeze_core GSL::gsl GSL::gslcblas GTest::gtest GTest::gtest_main)
target_compile_definitions(test_squeeze_core PRIVATE SQUEEZE_POTENTIALS_DIR="${SQUEEZE_POTENTIALS_DIR}"
                                                     SQUEEZE_FIT_EXE="$<TARGET_FILE:squeeze-fit>")
include(GoogleTest)
gtest_discover_tests(test_squeeze_core DISCOVERY_TIMEOUT 60)
add_test(NAME SqueezeFit.PaperRowAndCli COMMAND ${CMAKE_COMMAND} -DFIT=$<TARGET_FILE:squeeze-fit>
         -DPOT=${SQUEEZE_POTENTIALS_DIR} -DWORK=${CMAKE_BINARY_DIR}/fitcli -P ${PROJECT_SOURCE_DIR}/tests/fit_cli.cmake)

# ---- GPU readiness: the kernel code compiles as CUDA device code (compile only, no GPU) ---------
find_program(SQUEEZE_NVCC nvcc PATHS /usr/local/cuda/bin)
if(SQUEEZE_NVCC)
  add_test(NAME CudaCompileCore
           COMMAND ${SQUEEZE_NVCC} -std=c++14 -Werror all-warnings -I${PROJECT_SOURCE_DIR}/src -c
                   ${PROJECT_SOURCE_DIR}/tests/cuda_compile_check.cu -o ${CMAKE_BINARY_DIR}/cuda_compile_check.o)
endif()

# ---- LAMMPS: our styles compiled in, or a built LAMMPS with our plugin -------------------------
set(SQUEEZE_LAMMPS_BUILD_DIR "" CACHE PATH "a built LAMMPS (PKG_PLUGIN, shared) to test through the plugin")
set(SQUEEZE_PLUGIN_DIR "" CACHE PATH "where squeezeplugin.so for SQUEEZE_LAMMPS_BUILD_DIR is")
if(SQUEEZE_LAMMPS_DIR AND SQUEEZE_LAMMPS_BUILD_DIR)
  include(cmake/SqueezeExternalLammps.cmake)
elseif(SQUEEZE_LAMMPS_DIR)
  include(cmake/SqueezeLammps.cmake)
endif()
