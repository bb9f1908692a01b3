# Tests of squeeze/powerlaw/kk (issue 5), included from unittest/CMakeLists.txt.
# SPDX-License-Identifier: GPL-2.0-or-later
#  - test_pair_style_kokkos: every force-style YAML case of unittest/ with the kk suffix, against
#    the YAML references and the CPU style (1e-13 relative), with 1 and 2 Kokkos threads
#  - SqueezeKokkosSuspension: a dense polydisperse suspension, CPU vs kk 1/2 threads and 2 MPI
#    ranks: 1e-12 after run 0, 1e-9 after 100 steps
# Expects from the parent: _harness (LAMMPS's unittest/force-styles), _yaml, _cases.
add_executable(test_pair_style_kokkos test_pair_style_kokkos.cpp ${_harness}/test_main.cpp
                                      ${_harness}/test_config_reader.cpp ${_harness}/yaml_writer.cpp
                                      ${_harness}/error_stats.cpp)
target_include_directories(test_pair_style_kokkos PRIVATE ${_harness} ${SQUEEZE_LAMMPS_DIR}/src)
target_compile_definitions(test_pair_style_kokkos PRIVATE TEST_INPUT_FOLDER=${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_pair_style_kokkos PRIVATE lammps GTest::gtest GTest::gmock ${_yaml} MPI::MPI_CXX)

foreach(_case ${_cases})
  get_filename_component(_name ${_case} NAME_WE)
  foreach(_threads 1 2)
    add_test(NAME PairStyleKokkos:${_name}:t${_threads} COMMAND test_pair_style_kokkos ${_case}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(PairStyleKokkos:${_name}:t${_threads} PROPERTIES
                         ENVIRONMENT "LAMMPS_POTENTIALS=${PROJECT_SOURCE_DIR}/potentials;SQUEEZE_KK_THREADS=${_threads};OMP_PROC_BIND=false")
  endforeach()
endforeach()

add_test(NAME SqueezeKokkosSuspension
         COMMAND ${CMAKE_COMMAND} -DLMP=$<TARGET_FILE:lmp> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                 -DDECK=${CMAKE_CURRENT_SOURCE_DIR}/in.kokkos-suspension
                 -DAWK=${CMAKE_CURRENT_SOURCE_DIR}/../compare_forces.awk -DWORK=${CMAKE_BINARY_DIR}/kokkos-suspension
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/kokkos_suspension.cmake)
set_tests_properties(SqueezeKokkosSuspension PROPERTIES ENVIRONMENT "LAMMPS_POTENTIALS=${PROJECT_SOURCE_DIR}/potentials")
