# Runs in.mpi-stable (stable yes) on 1, 2 and 4 MPI ranks, newton on and off, for n = 0.5 and 1.5
# at dt = 0.05 (most pairs coupled) and n = 1 at dt = 0.01 (1.4 tau_min: about 12% coupled, so the
# solver's loops run over the coupled pairs' atoms, found across the ranks), and with -DKOKKOS=ON also squeeze/powerlaw/kk (1 and 2 threads, a full list with newton off,
# 2 ranks): final positions and velocities within 1e-9 of the CPU style on 1 rank (the solver
# tolerance is 1e-13), and tau_min from compute pair the same in every run to 1e-7 (it was
# summed over the ranks).
# cmake -DLMP=... -DMPIEXEC=... -DDECK=... -DWORK=... [-DKOKKOS=ON] -P mpi_stable.cmake
# SPDX-License-Identifier: GPL-2.0-or-later
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${LMP} -in ${DECK} -log none -screen none -var setup yes -var out ${WORK}/stable
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lmp set-up run failed (exit ${rc})")
endif()
# run name | ranks | newton | extra command-line arguments, comma-separated
set(_runs "1.on|1|on|" "2.on|2|on|" "4.on|4|on|" "1.off|1|off|" "2.off|2|off|" "4.off|4|off|")
if(KOKKOS)
  list(APPEND _runs "kk-t1.on|1|on|-k,on,t,1,-sf,kk" "kk-t2.on|1|on|-k,on,t,2,-sf,kk"
       "kk-t2-full.off|1|off|-k,on,t,2,-sf,kk,-pk,kokkos,newton,off,neigh,full"
       "kk-2ranks.on|2|on|-k,on,t,1,-sf,kk")
endif()
foreach(_case "0.5|0.05" "1.5|0.05" "1|0.01")
  string(REPLACE "|" ";" _case "${_case}")
  list(GET _case 0 n)
  list(GET _case 1 dt)
  foreach(_run ${_runs})
    string(REPLACE "," ";" _fields "${_run}")
    string(REPLACE "|" ";" _fields "${_fields}")
    list(GET _fields 0 run)
    list(GET _fields 1 np)
    list(GET _fields 2 newton)
    set(extra "")
    list(LENGTH _fields _count)
    if(_count GREATER 3)
      list(SUBLIST _fields 3 -1 extra)
    endif()
    execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np ${np} ${LMP} ${extra} -in ${DECK}
                            -log ${WORK}/log.${n}.${run} -screen none -var out ${WORK}/stable
                            -var newton ${newton} -var n ${n} -var dt ${dt} -var dump ${WORK}/state.${n}.${run}
                            -var tau ${WORK}/tau.${n}.${run}
                    WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "lmp run ${run} (${np} ranks, newton ${newton}, ${extra}), n ${n} failed (exit ${rc})")
    endif()
    if(run MATCHES "^kk")
      # the kk style really ran, and ran the stable mode
      file(STRINGS ${WORK}/log.${n}.${run} _kk REGEX "pair squeeze/powerlaw/kk, perpetual")
      file(STRINGS ${WORK}/log.${n}.${run} _solves REGEX "stable mode: [0-9]+ solves")
      if(NOT _kk OR NOT _solves)
        message(FATAL_ERROR "run ${run}: no squeeze/powerlaw/kk list or no stable-mode solver report in its log")
      endif()
    endif()
  endforeach()
  file(READ ${WORK}/tau.${n}.1.on tau1)
  string(STRIP "${tau1}" tau1)
  foreach(_run ${_runs})
    string(REPLACE "|" ";" _fields "${_run}")
    list(GET _fields 0 run)
    if(run STREQUAL "1.on")
      continue()
    endif()
    execute_process(COMMAND awk -v tol=1e-9 -f ${CMAKE_CURRENT_LIST_DIR}/compare_columns.awk
                            ${WORK}/state.${n}.1.on ${WORK}/state.${n}.${run}
                    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
    string(STRIP "${out}" out)
    message(STATUS "n ${n}, ${run} vs 1 rank, newton on: ${out}")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "positions/velocities of run ${run} (n ${n}) differ from 1 rank beyond 1e-9")
    endif()
    file(READ ${WORK}/tau.${n}.${run} tau)
    string(STRIP "${tau}" tau)
    # tau_min of n < 1 goes as |V|^(1 - n) at the stiffest pair, whose speed can be small: states
    # equal to 1e-14 give tau_min equal to about 1e-9. The bug this guards against (tau_min summed
    # over the ranks) was a factor of the rank count.
    execute_process(COMMAND awk -v a=${tau1} -v b=${tau} "BEGIN { d = (a - b) / a; if (d < 0) d = -d; printf \"%.3g\", d; exit (d > 1e-7 || a <= 0) }"
                    OUTPUT_VARIABLE rel RESULT_VARIABLE rc)
    message(STATUS "n ${n}, ${run}: tau_min ${tau} vs ${tau1} on 1 rank, relative difference ${rel}")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "tau_min from compute pair on ${run} differs from 1 rank")
    endif()
  endforeach()
endforeach()
