# Tests of squeeze/powerlaw/kk (issue 5), included from unittest/CMakeLists.txt.
# SPDX-License-Identifier: GPL-2.0-or-later
#  - test_pair_style_kokkos: every force-style YAML case of unittest/ with the kk suffix, against
#    the YAML references and the CPU style (1e-13 relative), with 1 and 2 Kokkos threads (2021's
#    harness has no Kokkos fixture; 2025's kokkos_omp runs the cases as well, with 4 threads)
#  - SqueezeKokkosSuspension: a dense polydisperse suspension, CPU vs kk 1/2 threads and 2 MPI
#    ranks: 1e-12 after run 0, 1e-9 after 100 steps
# Expects from the parent: squeeze_harness, _cases, SQUEEZE_LMP_EXE, SQUEEZE_TEST_ENV.
add_executable(test_pair_style_kokkos test_pair_style_kokkos.cpp)
target_link_libraries(test_pair_style_kokkos PRIVATE squeeze_harness)

foreach(_case ${_cases})
  string(REGEX REPLACE "^.*atomic-pair-(.*)\\.yaml$" "\\1" _name ${_case})
  foreach(_threads 1 2)
    add_test(NAME PairStyleKokkos:${_name}:t${_threads} COMMAND test_pair_style_kokkos ${_case}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(PairStyleKokkos:${_name}:t${_threads} PROPERTIES
                         ENVIRONMENT "${SQUEEZE_TEST_ENV};SQUEEZE_KK_THREADS=${_threads};OMP_PROC_BIND=false")
  endforeach()
endforeach()

add_test(NAME SqueezeKokkosSuspension
         COMMAND ${CMAKE_COMMAND} -DLMP=${SQUEEZE_LMP_EXE} -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                 -DDECK=${CMAKE_CURRENT_SOURCE_DIR}/in.kokkos-suspension
                 -DAWK=${CMAKE_CURRENT_SOURCE_DIR}/../compare_forces.awk -DWORK=${CMAKE_BINARY_DIR}/kokkos-suspension
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/kokkos_suspension.cmake)
set_tests_properties(SqueezeKokkosSuspension PROPERTIES ENVIRONMENT "${SQUEEZE_TEST_ENV}")
