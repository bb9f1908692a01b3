# squeeze_lammps_build_flags(<LAMMPS build dir> <out var>): the compiler options with which that
# LAMMPS build compiled its library (definitions such as LAMMPS_SMALLBIG and LMP_KOKKOS, include
# paths of LAMMPS, MPI and Kokkos, -fopenmp, the C++ standard), read from the build's
# CMakeFiles/lammps.dir/flags.make. Code that is loaded into that LAMMPS (our plugin) or that
# includes its headers (our tests) must see the same configuration, and a LAMMPS build exports
# these nowhere else before it is installed.
# SPDX-License-Identifier: GPL-2.0-or-later
function(squeeze_lammps_build_flags build_dir out_var)
  set(_make ${build_dir}/CMakeFiles/lammps.dir/flags.make)
  if(NOT EXISTS ${_make})
    message(FATAL_ERROR "squeeze-powerlaw: ${_make} not found: LAMMPS_BUILD_DIR must be a CMake build of LAMMPS "
                        "made with the 'Unix Makefiles' generator (the default)")
  endif()
  file(STRINGS ${_make} _lines REGEX "^CXX_(DEFINES|INCLUDES|FLAGS) = ")
  set(_options)
  foreach(_line ${_lines})
    string(REGEX REPLACE "^CXX_[A-Z]+ = " "" _value "${_line}")
    separate_arguments(_args UNIX_COMMAND "${_value}")
    # CMake de-duplicates compile options one word at a time: keep "-isystem DIR" in one piece
    set(_pending "")
    foreach(_arg ${_args})
      if(_pending)
        list(APPEND _options "SHELL:${_pending} ${_arg}")
        set(_pending "")
      elseif(_arg STREQUAL "-isystem" OR _arg STREQUAL "-include" OR _arg STREQUAL "-Xcompiler")
        set(_pending ${_arg})
      else()
        list(APPEND _options ${_arg})
      endif()
    endforeach()
  endforeach()
  # optimisation and warning levels are ours to choose
  list(FILTER _options EXCLUDE REGEX "^-O[0-3s]?$|^-g$|^-W")
  set(${out_var} ${_options} PARENT_SCOPE)
endfunction()
