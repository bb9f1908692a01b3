# Runs in.mpi-stable (stable yes) on 1, 2 and 4 MPI ranks, newton on and off, for n = 0.5 and 1.5:
# final positions and velocities within 1e-9 of the 1-rank run (the solver tolerance is 1e-13),
# and tau_min from compute pair the same on every rank count (it was summed over the ranks).
# cmake -DLMP=... -DMPIEXEC=... -DDECK=... -DWORK=... -P mpi_stable.cmake
# SPDX-License-Identifier: GPL-2.0-or-later
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${LMP} -in ${DECK} -log none -screen none -var setup yes -var out ${WORK}/stable
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lmp set-up run failed (exit ${rc})")
endif()
foreach(n 0.5 1.5)
  foreach(newton on off)
    foreach(np 1 2 4)
      execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np ${np} ${LMP} -in ${DECK}
                              -log ${WORK}/log.${n}.${np}.${newton} -screen none -var out ${WORK}/stable
                              -var newton ${newton} -var n ${n} -var dump ${WORK}/state.${n}.${np}.${newton}
                              -var tau ${WORK}/tau.${n}.${np}.${newton}
                      WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR "lmp on ${np} ranks, newton ${newton}, n ${n} failed (exit ${rc})")
      endif()
    endforeach()
  endforeach()
  file(READ ${WORK}/tau.${n}.1.on tau1)
  string(STRIP "${tau1}" tau1)
  foreach(run 2.on 4.on 1.off 2.off 4.off)
    execute_process(COMMAND awk -v tol=1e-9 -f ${CMAKE_CURRENT_LIST_DIR}/compare_columns.awk
                            ${WORK}/state.${n}.1.on ${WORK}/state.${n}.${run}
                    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
    string(STRIP "${out}" out)
    message(STATUS "n ${n}, ranks.newton ${run} vs 1 rank, newton on: ${out}")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "positions/velocities of run ${run} (n ${n}) differ from 1 rank beyond 1e-9")
    endif()
    file(READ ${WORK}/tau.${n}.${run} tau)
    string(STRIP "${tau}" tau)
    execute_process(COMMAND awk -v a=${tau1} -v b=${tau} "BEGIN { d = (a - b) / a; if (d < 0) d = -d; printf \"%.3g\", d; exit (d > 1e-9 || a <= 0) }"
                    OUTPUT_VARIABLE rel RESULT_VARIABLE rc)
    message(STATUS "n ${n}, ranks.newton ${run}: tau_min ${tau} vs ${tau1} on 1 rank, relative difference ${rel}")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "tau_min from compute pair on ${run} differs from 1 rank")
    endif()
  endforeach()
endforeach()
