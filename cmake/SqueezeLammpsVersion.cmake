# squeeze_lammps_version(<LAMMPS source tree> <out var>): the release date in src/version.h
# ("29 Sep 2021", "4 Feb 2025", "4 Jul 2026", ...) as the integer YYYYMMDD that
# src/squeeze_compat.h compares against (SQUEEZE_LAMMPS_VERSION). No LAMMPS header defines such a
# number itself, so every build of our sources (in-tree, plugin) passes it as a definition.
# SPDX-License-Identifier: GPL-2.0-or-later
function(squeeze_lammps_version lammps_dir out_var)
  set(_header ${lammps_dir}/src/version.h)
  if(NOT EXISTS ${_header})
    message(FATAL_ERROR "squeeze-powerlaw: ${_header} not found: not a LAMMPS source tree")
  endif()
  file(STRINGS ${_header} _line REGEX "^#define LAMMPS_VERSION ")
  if(NOT _line MATCHES "\"([0-9]+) ([A-Za-z]+) ([0-9][0-9][0-9][0-9])\"")
    message(FATAL_ERROR "squeeze-powerlaw: cannot read the release date from ${_header}: '${_line}'")
  endif()
  set(_day ${CMAKE_MATCH_1})
  set(_month ${CMAKE_MATCH_2})
  set(_year ${CMAKE_MATCH_3})
  set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  list(FIND _months ${_month} _index)
  if(_index LESS 0)
    message(FATAL_ERROR "squeeze-powerlaw: unknown month '${_month}' in ${_header}")
  endif()
  math(EXPR _number "${_year} * 10000 + (${_index} + 1) * 100 + ${_day}")
  set(${out_var} ${_number} PARENT_SCOPE)
endfunction()
