# Runs in.mpi-ranks on 1, 2 and 4 MPI ranks, at two time steps, and compares per-atom forces
# with the 1-rank run:
# |f_N - f_1| <= 1e-12 |f_1| per atom (plus 1e-12 of the largest force, for atoms whose forces
# nearly cancel). cmake -DLMP=... -DMPIEXEC=... -DDECK=... -DWORK=... -P mpi_ranks.cmake
# SPDX-License-Identifier: GPL-2.0-or-later
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${LMP} -in ${DECK} -log none -screen none -var setup yes -var out ${WORK}/suspension
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lmp set-up run failed (exit ${rc})")
endif()
# dt 0.0005: the power law; dt 0.5: the vreg auto cap binds for the n = 0.5 pairs (partner
# counts of ghost atoms from other ranks)
foreach(dt 0.0005 0.5)
  foreach(newton on off)
    foreach(np 1 2 4)
      execute_process(COMMAND ${MPIEXEC} --oversubscribe --allow-run-as-root -np ${np} ${LMP} -in ${DECK}
                              -log none -screen none -var out ${WORK}/suspension -var newton ${newton}
                              -var dt ${dt} -var dump ${WORK}/forces.${dt}.${np}.${newton}
                      WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR "lmp on ${np} ranks, newton ${newton}, dt ${dt} failed (exit ${rc})")
      endif()
    endforeach()
  endforeach()
  foreach(run 2.on 4.on 1.off 2.off 4.off)
    execute_process(COMMAND awk -f ${CMAKE_CURRENT_LIST_DIR}/compare_forces.awk ${WORK}/forces.${dt}.1.on
                            ${WORK}/forces.${dt}.${run}
                    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
    string(STRIP "${out}" out)
    message(STATUS "dt ${dt}, ranks.newton ${run} vs 1 rank, newton on: ${out}")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "per-atom forces of run ${run} (dt ${dt}) differ from 1 rank beyond 1e-12 relative")
    endif()
  endforeach()
endforeach()
# the premise of the dt 0.5 runs: the cap changed the forces
execute_process(COMMAND awk -f ${CMAKE_CURRENT_LIST_DIR}/compare_forces.awk ${WORK}/forces.0.0005.1.on
                        ${WORK}/forces.0.5.1.on
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
string(STRIP "${out}" out)
message(STATUS "dt 0.5 vs dt 0.0005 (must differ: the cap binds): ${out}")
if(rc EQUAL 0)
  message(FATAL_ERROR "forces at dt 0.5 equal those at dt 0.0005: the vreg auto cap does not bind, the check checks nothing")
endif()
