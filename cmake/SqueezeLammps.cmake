# Builds LAMMPS from SQUEEZE_LAMMPS_DIR with our pair styles compiled in (in-tree, like
# `make yes-<package>`: the 2021 force-style harness runs `clear`, which unloads plugins).
# SPDX-License-Identifier: GPL-2.0-or-later
get_filename_component(SQUEEZE_LAMMPS_DIR ${SQUEEZE_LAMMPS_DIR} ABSOLUTE)
if(NOT EXISTS ${SQUEEZE_LAMMPS_DIR}/cmake/CMakeLists.txt)
  message(FATAL_ERROR "SQUEEZE_LAMMPS_DIR=${SQUEEZE_LAMMPS_DIR} is not a LAMMPS source tree (no cmake/CMakeLists.txt)")
endif()

# Only the LAMMPS packages that the examples and tests use.
set(BUILD_MPI ON CACHE BOOL "")
set(BUILD_OMP ON CACHE BOOL "")
set(PKG_GRANULAR ON CACHE BOOL "")
set(PKG_COLLOID ON CACHE BOOL "")  # pair lubricate: the n = 1 reference of the unit tests
set(PKG_KOKKOS ${SQUEEZE_KOKKOS} CACHE BOOL "")
set(Kokkos_ENABLE_OPENMP ON CACHE BOOL "")
set(Kokkos_ENABLE_SERIAL ON CACHE BOOL "")
set(LAMMPS_EXCEPTIONS ON CACHE BOOL "")
set(ENABLE_TESTING OFF CACHE BOOL "")
set(BUILD_TOOLS OFF CACHE BOOL "")
set(BUILD_SHARED_LIBS OFF CACHE BOOL "")

# Link our LAMMPS-facing sources into the tree, where LAMMPS's CMake globs sources and registers
# styles. The physics core and file reader stay here and are found through the include path.
set(_links src/pair_squeeze_powerlaw.cpp src/pair_squeeze_powerlaw.h src/fix_squeeze_stable.cpp src/fix_squeeze_stable.h)
if(SQUEEZE_KOKKOS)
  list(APPEND _links src/KOKKOS/pair_squeeze_powerlaw_kokkos.cpp src/KOKKOS/pair_squeeze_powerlaw_kokkos.h)
endif()
foreach(_f ${_links})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${_f})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_f} ${SQUEEZE_LAMMPS_DIR}/${_f} SYMBOLIC)
  endif()
endforeach()
if(NOT SQUEEZE_KOKKOS AND EXISTS ${SQUEEZE_LAMMPS_DIR}/src/KOKKOS/pair_squeeze_powerlaw_kokkos.h)
  file(REMOVE ${SQUEEZE_LAMMPS_DIR}/src/KOKKOS/pair_squeeze_powerlaw_kokkos.h
              ${SQUEEZE_LAMMPS_DIR}/src/KOKKOS/pair_squeeze_powerlaw_kokkos.cpp)
endif()

add_subdirectory(${SQUEEZE_LAMMPS_DIR}/cmake lammps)
target_include_directories(lammps PRIVATE ${PROJECT_SOURCE_DIR}/src)
# the shipped coefficient files go where LAMMPS installs its potentials (found at run time
# through $LAMMPS_POTENTIALS or bin/../share/lammps/potentials, never a path into this tree)
include(GNUInstallDirs)
file(GLOB _squeeze_potentials ${PROJECT_SOURCE_DIR}/potentials/*.sqz)
install(FILES ${_squeeze_potentials} DESTINATION ${CMAKE_INSTALL_DATADIR}/lammps/potentials)
set_target_properties(lmp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(EXISTS ${PROJECT_SOURCE_DIR}/unittest/CMakeLists.txt)
  add_subdirectory(unittest)
endif()
