# The short variant of examples/suspension-settle (every check, 80 spheres; about 30 s on 2 cores),
# included by unittest/CMakeLists.txt.
# SPDX-License-Identifier: GPL-2.0-or-later
add_test(NAME ExampleSuspensionSettle COMMAND bash ${PROJECT_SOURCE_DIR}/examples/suspension-settle/run.sh ${SQUEEZE_LMP_EXE})
set_tests_properties(ExampleSuspensionSettle PROPERTIES ENVIRONMENT "${SQUEEZE_TEST_ENV};WORK=${CMAKE_BINARY_DIR}/examples/suspension-settle-short;SHORT=1;KOKKOS=1")
# the drag factor X(n) that settle.drag gives LAMMPS against bench/drag-factor.py (n = 0.5, 1, 1.5)
add_test(NAME SettleDragFactor COMMAND bash ${PROJECT_SOURCE_DIR}/examples/suspension-settle/check_drag.sh ${SQUEEZE_LMP_EXE})
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/examples/settle-drag)
set_tests_properties(SettleDragFactor PROPERTIES ENVIRONMENT "${SQUEEZE_TEST_ENV}"
                     WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/examples/settle-drag)
