# squeezeplugin.so: the squeeze-powerlaw styles as a LAMMPS plugin, for a LAMMPS built with CMake,
# PKG_PLUGIN and shared libraries (scripts/build-plugin.sh drives this). Follows LAMMPS's
# examples/plugins: one lammpsplugin_init() registers the styles; the module is not linked to
# liblammps (it resolves LAMMPS's symbols from the process that loads it).
# SPDX-License-Identifier: GPL-2.0-or-later
cmake_minimum_required(VERSION 3.16)
project(squeezeplugin LANGUAGES CXX)

set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (top directory)")
set(LAMMPS_BUILD_DIR "" CACHE PATH "the CMake build directory of that LAMMPS")
get_filename_component(_squeeze_top ${PROJECT_SOURCE_DIR}/.. ABSOLUTE)
include(${_squeeze_top}/cmake/SqueezeLammpsVersion.cmake)
include(${_squeeze_top}/cmake/SqueezeLammpsFlags.cmake)

squeeze_lammps_version(${LAMMPS_SOURCE_DIR} SQUEEZE_LAMMPS_VERSION)
load_cache(${LAMMPS_BUILD_DIR} READ_WITH_PREFIX LMP_ PKG_PLUGIN PKG_KOKKOS BUILD_SHARED_LIBS CMAKE_INSTALL_PREFIX)
if(NOT LMP_PKG_PLUGIN OR NOT LMP_BUILD_SHARED_LIBS)
  message(FATAL_ERROR "squeeze-powerlaw: the LAMMPS in ${LAMMPS_BUILD_DIR} was built without PKG_PLUGIN=on and "
                      "BUILD_SHARED_LIBS=on; a plugin needs both (or compile the styles in: ./build.sh with "
                      "LAMMPS_SOURCE_DIR)")
endif()
set(_kokkos OFF)
if(LMP_PKG_KOKKOS)
  if(SQUEEZE_LAMMPS_VERSION GREATER_EQUAL 20260101)
    message(WARNING "squeeze-powerlaw: squeeze/powerlaw/kk is tested with LAMMPS 29 Sep 2021 and 4 Feb 2025 only; "
                    "building the plugin for LAMMPS ${SQUEEZE_LAMMPS_VERSION} without it")
  else()
    set(_kokkos ON)
  endif()
endif()
squeeze_lammps_build_flags(${LAMMPS_BUILD_DIR} _lammps_flags)

set(_sources ${_squeeze_top}/src/squeeze_plugin.cpp ${_squeeze_top}/src/pair_squeeze_powerlaw.cpp
             ${_squeeze_top}/src/pair_squeeze_powerlaw_diagnostics.cpp
             ${_squeeze_top}/src/pair_squeeze_powerlaw_files.cpp ${_squeeze_top}/src/fix_squeeze_stable.cpp)
if(_kokkos)
  list(APPEND _sources ${_squeeze_top}/src/KOKKOS/pair_squeeze_powerlaw_kokkos.cpp
                       ${_squeeze_top}/src/KOKKOS/fix_squeeze_stable_kokkos.cpp)
endif()
add_library(squeezeplugin MODULE ${_sources})
set_target_properties(squeezeplugin PROPERTIES PREFIX "" SUFFIX ".so" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(squeezeplugin PRIVATE ${_lammps_flags} -O3)
target_include_directories(squeezeplugin PRIVATE ${_squeeze_top}/src ${_squeeze_top}/src/KOKKOS
                                                 ${LAMMPS_SOURCE_DIR}/src ${LAMMPS_SOURCE_DIR}/src/KOKKOS)
# the pair style looks for coefficient files, after $LAMMPS_POTENTIALS, where that LAMMPS installs
# its potentials (and where `cmake --install` of this plugin puts ours)
include(GNUInstallDirs)
set(_installed_potentials ${LMP_CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/lammps/potentials)
file(GLOB _squeeze_potentials ${_squeeze_top}/potentials/*.sqz)
install(FILES ${_squeeze_potentials} DESTINATION ${_installed_potentials})
target_compile_definitions(squeezeplugin PRIVATE SQUEEZE_LAMMPS_VERSION=${SQUEEZE_LAMMPS_VERSION}
                                                 SQUEEZE_INSTALLED_POTENTIALS="${_installed_potentials}"
                                                 $<$<BOOL:${_kokkos}>:SQUEEZE_PLUGIN_KOKKOS>)
if(_kokkos)
  # the Kokkos in liblammps was built with -fopenmp; the module needs the same OpenMP runtime
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(squeezeplugin PRIVATE OpenMP::OpenMP_CXX)
endif()
message(STATUS "squeeze-powerlaw plugin for LAMMPS ${SQUEEZE_LAMMPS_VERSION} (${LAMMPS_BUILD_DIR}), kk style: ${_kokkos}")
