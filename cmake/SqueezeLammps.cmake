# LAMMPS with our styles compiled in, from the LAMMPS source tree SQUEEZE_LAMMPS_DIR (any release
# from 29 Sep 2021 to 4 Jul 2026). The user's tree is never written to: LAMMPS is configured from
# a staged copy in the build directory, a tree of symbolic links to the user's files plus ours, so
# that LAMMPS's own CMake globs our sources and registers our styles as it does for its packages
# (the 2021 force-style harness runs `clear`, which unloads plugins, so 2021 needs them compiled in).
# SPDX-License-Identifier: GPL-2.0-or-later
include(${CMAKE_CURRENT_LIST_DIR}/SqueezeLammpsVersion.cmake)
get_filename_component(SQUEEZE_LAMMPS_DIR ${SQUEEZE_LAMMPS_DIR} ABSOLUTE)
if(NOT EXISTS ${SQUEEZE_LAMMPS_DIR}/cmake/CMakeLists.txt)
  message(FATAL_ERROR "SQUEEZE_LAMMPS_DIR=${SQUEEZE_LAMMPS_DIR} is not a LAMMPS source tree (no cmake/CMakeLists.txt)")
endif()
squeeze_lammps_version(${SQUEEZE_LAMMPS_DIR} SQUEEZE_LAMMPS_VERSION)
message(STATUS "squeeze-powerlaw: LAMMPS ${SQUEEZE_LAMMPS_VERSION} from ${SQUEEZE_LAMMPS_DIR}, our styles compiled in")

set(SQUEEZE_KOKKOS_SOURCE_DIR "" CACHE PATH "Kokkos source tree to use as lib/kokkos (for trees without one)")
if(SQUEEZE_KOKKOS)
  if(SQUEEZE_LAMMPS_VERSION GREATER_EQUAL 20260101)
    message(FATAL_ERROR "squeeze-powerlaw: squeeze/powerlaw/kk is tested with LAMMPS 29 Sep 2021 (Kokkos 3.4) and "
                        "4 Feb 2025 (Kokkos 4.5); LAMMPS ${SQUEEZE_LAMMPS_VERSION} needs Kokkos >= 5.1: configure "
                        "with -DSQUEEZE_KOKKOS=OFF")
  endif()
  if(NOT SQUEEZE_KOKKOS_SOURCE_DIR AND NOT EXISTS ${SQUEEZE_LAMMPS_DIR}/lib/kokkos/core)
    message(FATAL_ERROR "squeeze-powerlaw: ${SQUEEZE_LAMMPS_DIR}/lib/kokkos is missing: give a Kokkos source tree "
                        "with -DSQUEEZE_KOKKOS_SOURCE_DIR=..., or configure with -DSQUEEZE_KOKKOS=OFF")
  endif()
endif()

# The LAMMPS packages that the examples and tests use: DEM contacts (GRANULAR), pair lubricate
# for the cross-check (COLLOID), threads (OPENMP is not needed: KOKKOS provides them).
set(BUILD_MPI ON CACHE BOOL "")
set(BUILD_OMP ON CACHE BOOL "")
set(PKG_GRANULAR ON CACHE BOOL "" FORCE)    # the tests need both
set(PKG_COLLOID ON CACHE BOOL "" FORCE)
set(PKG_KOKKOS ${SQUEEZE_KOKKOS} CACHE BOOL "" FORCE)
set(Kokkos_ENABLE_OPENMP ON CACHE BOOL "")
set(Kokkos_ENABLE_SERIAL ON CACHE BOOL "")
set(LAMMPS_EXCEPTIONS ON CACHE BOOL "")
set(ENABLE_TESTING OFF CACHE BOOL "")
set(BUILD_TOOLS OFF CACHE BOOL "")
set(BUILD_SHARED_LIBS OFF CACHE BOOL "")

# ---- the staged tree --------------------------------------------------------------------------
# squeeze_mirror(<from> <to> <overrides>): <to> becomes a directory of links to every entry of
# <from>, except the names listed in <overrides> (the caller fills those in).
function(squeeze_mirror from to)
  file(MAKE_DIRECTORY ${to})
  file(GLOB _entries LIST_DIRECTORIES true RELATIVE ${from} ${from}/*)
  foreach(_entry ${_entries})
    if(NOT _entry IN_LIST ARGN)
      file(CREATE_LINK ${from}/${_entry} ${to}/${_entry} SYMBOLIC)
    endif()
  endforeach()
endfunction()

set(SQUEEZE_STAGED_DIR ${CMAKE_BINARY_DIR}/lammps-staged)
file(REMOVE_RECURSE ${SQUEEZE_STAGED_DIR})    # links to files that were removed must not linger
squeeze_mirror(${SQUEEZE_LAMMPS_DIR} ${SQUEEZE_STAGED_DIR} src lib)
squeeze_mirror(${SQUEEZE_LAMMPS_DIR}/lib ${SQUEEZE_STAGED_DIR}/lib kokkos)
if(SQUEEZE_KOKKOS_SOURCE_DIR)
  file(CREATE_LINK ${SQUEEZE_KOKKOS_SOURCE_DIR} ${SQUEEZE_STAGED_DIR}/lib/kokkos SYMBOLIC)
elseif(EXISTS ${SQUEEZE_LAMMPS_DIR}/lib/kokkos)
  file(CREATE_LINK ${SQUEEZE_LAMMPS_DIR}/lib/kokkos ${SQUEEZE_STAGED_DIR}/lib/kokkos SYMBOLIC)
endif()
squeeze_mirror(${SQUEEZE_LAMMPS_DIR}/src ${SQUEEZE_STAGED_DIR}/src KOKKOS)
if(EXISTS ${SQUEEZE_LAMMPS_DIR}/src/KOKKOS)
  squeeze_mirror(${SQUEEZE_LAMMPS_DIR}/src/KOKKOS ${SQUEEZE_STAGED_DIR}/src/KOKKOS)
endif()
# our LAMMPS-facing classes (the core headers are found through the include path)
file(GLOB _ours RELATIVE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/pair_*.cpp ${PROJECT_SOURCE_DIR}/src/pair_*.h
     ${PROJECT_SOURCE_DIR}/src/fix_*.cpp ${PROJECT_SOURCE_DIR}/src/fix_*.h)
if(SQUEEZE_KOKKOS)
  file(GLOB _ours_kk RELATIVE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/KOKKOS/*)
  list(APPEND _ours ${_ours_kk})
endif()
foreach(_f ${_ours})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${_f} ${SQUEEZE_STAGED_DIR}/src/${_f} SYMBOLIC)
endforeach()

add_subdirectory(${SQUEEZE_STAGED_DIR}/cmake lammps)
target_include_directories(lammps PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(lammps PRIVATE SQUEEZE_LAMMPS_VERSION=${SQUEEZE_LAMMPS_VERSION})
# the shipped coefficient files go where LAMMPS installs its potentials (found at run time
# through $LAMMPS_POTENTIALS or that installed folder, never a path into this tree)
include(GNUInstallDirs)
file(GLOB _squeeze_potentials ${PROJECT_SOURCE_DIR}/potentials/*.sqz)
install(FILES ${_squeeze_potentials} DESTINATION ${CMAKE_INSTALL_DATADIR}/lammps/potentials)
# the pair style looks there after $LAMMPS_POTENTIALS (only the file that looks gets the
# definition, so LAMMPS is not rebuilt for it)
set_property(SOURCE ${SQUEEZE_STAGED_DIR}/src/pair_squeeze_powerlaw_files.cpp TARGET_DIRECTORY lammps APPEND PROPERTY
             COMPILE_DEFINITIONS SQUEEZE_INSTALLED_POTENTIALS="${CMAKE_INSTALL_FULL_DATADIR}/lammps/potentials")
set_target_properties(lmp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# what the tests link and run
set(SQUEEZE_LAMMPS_HEADERS ${SQUEEZE_STAGED_DIR}/src)
set(SQUEEZE_LAMMPS_LIB lammps)
set(SQUEEZE_LMP_EXE $<TARGET_FILE:lmp>)
set(SQUEEZE_TEST_ENV "LAMMPS_POTENTIALS=${PROJECT_SOURCE_DIR}/potentials")
set(SQUEEZE_HAS_KOKKOS ${SQUEEZE_KOKKOS})

if(EXISTS ${PROJECT_SOURCE_DIR}/unittest/CMakeLists.txt)
  add_subdirectory(unittest)
endif()
