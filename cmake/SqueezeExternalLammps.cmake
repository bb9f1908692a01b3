# Our LAMMPS tests against a LAMMPS that is already built (SQUEEZE_LAMMPS_BUILD_DIR, shared
# library with PKG_PLUGIN, from the tree SQUEEZE_LAMMPS_DIR) and contains none of our styles: they
# come from the plugin in SQUEEZE_PLUGIN_DIR, which every LAMMPS instance of the tests loads
# through LAMMPS_PLUGIN_PATH (also after `clear`, in releases since 4 May 2022).
# SPDX-License-Identifier: GPL-2.0-or-later
include(${CMAKE_CURRENT_LIST_DIR}/SqueezeLammpsVersion.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/SqueezeLammpsFlags.cmake)
get_filename_component(SQUEEZE_LAMMPS_DIR ${SQUEEZE_LAMMPS_DIR} ABSOLUTE)
get_filename_component(SQUEEZE_LAMMPS_BUILD_DIR ${SQUEEZE_LAMMPS_BUILD_DIR} ABSOLUTE)
squeeze_lammps_version(${SQUEEZE_LAMMPS_DIR} SQUEEZE_LAMMPS_VERSION)
if(SQUEEZE_LAMMPS_VERSION LESS 20220504)
  message(FATAL_ERROR "squeeze-powerlaw: testing through the plugin needs LAMMPS 4 May 2022 or later (`clear` "
                      "re-loads plugins since then); LAMMPS ${SQUEEZE_LAMMPS_VERSION}: compile the styles in")
endif()
if(NOT SQUEEZE_PLUGIN_DIR OR NOT EXISTS ${SQUEEZE_PLUGIN_DIR}/squeezeplugin.so)
  message(FATAL_ERROR "squeeze-powerlaw: no squeezeplugin.so in SQUEEZE_PLUGIN_DIR='${SQUEEZE_PLUGIN_DIR}' "
                      "(scripts/build-plugin.sh makes it)")
endif()
message(STATUS "squeeze-powerlaw: LAMMPS ${SQUEEZE_LAMMPS_VERSION} in ${SQUEEZE_LAMMPS_BUILD_DIR}, styles from "
               "${SQUEEZE_PLUGIN_DIR}/squeezeplugin.so")

load_cache(${SQUEEZE_LAMMPS_BUILD_DIR} READ_WITH_PREFIX LMP_ PKG_KOKKOS)
squeeze_lammps_build_flags(${SQUEEZE_LAMMPS_BUILD_DIR} _lammps_flags)
find_library(_liblammps NAMES lammps PATHS ${SQUEEZE_LAMMPS_BUILD_DIR} NO_DEFAULT_PATH REQUIRED)
add_library(squeeze_external_lammps SHARED IMPORTED)
set_target_properties(squeeze_external_lammps PROPERTIES IMPORTED_LOCATION ${_liblammps}
                      INTERFACE_COMPILE_OPTIONS "${_lammps_flags}")
if(LMP_PKG_KOKKOS)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  set_property(TARGET squeeze_external_lammps APPEND PROPERTY INTERFACE_LINK_LIBRARIES OpenMP::OpenMP_CXX)
endif()

set(SQUEEZE_LAMMPS_HEADERS ${SQUEEZE_LAMMPS_DIR}/src)
set(SQUEEZE_LAMMPS_LIB squeeze_external_lammps)
set(SQUEEZE_LMP_EXE ${SQUEEZE_LAMMPS_BUILD_DIR}/lmp)
set(SQUEEZE_TEST_ENV "LAMMPS_POTENTIALS=${PROJECT_SOURCE_DIR}/potentials" "LAMMPS_PLUGIN_PATH=${SQUEEZE_PLUGIN_DIR}")
set(SQUEEZE_HAS_KOKKOS ${LMP_PKG_KOKKOS})
set(SQUEEZE_VIA_PLUGIN ON)

if(EXISTS ${PROJECT_SOURCE_DIR}/unittest/CMakeLists.txt)
  add_subdirectory(unittest)
endif()
