# Runs in.mpi-stable (stable yes) on 1, 2 and 4 MPI ranks, newton on and off, for n = 0.5 and 1.5
# at dt = 0.05 (most pairs coupled) and n = 1 at dt = 0.01 (1.4 tau_min: about 12% coupled, so the
# solver's loops run over the coupled pairs' atoms, found across the ranks), and with -DKOKKOS=ON
# also squeeze/powerlaw/kk (1 and 2 threads, full lists with newton off, 2 ranks; the solve in
# order, stable_serial auto, and as kernels, no; with package kokkos comm device, whose exchanges
# run in device memory from LAMMPS 2025 on, DEVICE_COMM): final positions and velocities within 1e-9 of
# the CPU style on 1 rank (the solver tolerance is 1e-13), and tau_min from compute pair the same
# in every run to 1e-7 (it was summed over the ranks).
# cmake -DLMP=... -DMPIEXEC=... -DDECK=... -DWORK=... [-DKOKKOS=ON [-DDEVICE_COMM=ON]] -P mpi_stable.cmake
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
  # stable_serial no: the solver's loops as kernels; auto (216 spheres): in order on one thread
  list(APPEND _runs "kk-t1.on|1|on|-k,on,t,1,-sf,kk" "kk-t1-kernels.on|1|on|-k,on,t,1,-sf,kk,-var,serial,no"
       "kk-t2.on|1|on|-k,on,t,2,-sf,kk,-var,serial,no" "kk-t2-serial.on|1|on|-k,on,t,2,-sf,kk"
       "kk-t2-full.off|1|off|-k,on,t,2,-sf,kk,-pk,kokkos,newton,off,neigh,full,-var,serial,no"
       "kk-t1-full.off|1|off|-k,on,t,1,-sf,kk,-pk,kokkos,newton,off,neigh,full"
       "kk-2ranks.on|2|on|-k,on,t,1,-sf,kk" "kk-2ranks-kernels.on|2|on|-k,on,t,1,-sf,kk,-var,serial,no"
       "kk-2ranks-device.on|2|on|-k,on,t,1,-sf,kk,-pk,kokkos,comm,device,-var,serial,no"
       "kk-2ranks-device-serial.on|2|on|-k,on,t,1,-sf,kk,-pk,kokkos,comm,device")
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
      # package kokkos comm device, LAMMPS 2025 on: the exchanges ran in device memory (the
      # style's kokkos pack functions); otherwise through the host
      file(STRINGS ${WORK}/log.${n}.${run} _device REGEX "ghost exchanges in device memory")
      if(run MATCHES "-device" AND DEVICE_COMM AND NOT _device)
        message(FATAL_ERROR "run ${run}: package kokkos comm device, but no exchange in device memory")
      elseif(_device AND NOT (run MATCHES "-device" AND DEVICE_COMM))
        message(FATAL_ERROR "run ${run}: exchanges in device memory without package kokkos comm device")
      endif()
    endif()
  endforeach()
  # stable_serial: the runs in order run the CPU style's solver, symmetric Gauss-Seidel: their CG
  # counts per solve are within 5% of the CPU style's on as many ranks (equal where the kk list
  # has the CPU list's order, as in LAMMPS 2021 on one thread; the sweeps follow the list). The
  # kernels' block Jacobi takes 1.7-2x the CG iterations.
  if(KOKKOS)
    foreach(_pair "kk-t1.on|1.on|near" "kk-2ranks.on|2.on|near" "kk-t2-serial.on|1.on|near" "kk-t1-full.off|1.off|near"
                  "kk-t1-kernels.on|1.on|differ" "kk-t2.on|1.on|differ")
      string(REPLACE "|" ";" _pair "${_pair}")
      list(GET _pair 0 _a)
      list(GET _pair 1 _b)
      list(GET _pair 2 _want)
      file(STRINGS ${WORK}/log.${n}.${_a} _ra REGEX "stable mode: [0-9]+ solves")
      file(STRINGS ${WORK}/log.${n}.${_b} _rb REGEX "stable mode: [0-9]+ solves")
      string(REPLACE "squeeze/powerlaw/kk:" "squeeze/powerlaw:" _ra "${_ra}")
      execute_process(COMMAND awk "FNR == 1 { f++ } /stable mode: [0-9]+ solves/ { match($0, /CG iterations [0-9.e+]+/); c[f, ++k[f]] = substr($0, RSTART + 14, RLENGTH - 14) } END { d = (k[1] == k[2] && k[1] > 0) ? 0 : 1; for (i = 1; i <= k[1]; i++) { r = c[1, i] / c[2, i] - 1; if (r < 0) r = -r; if (r > d) d = r } printf \"%.3g\", d }"
                              ${WORK}/log.${n}.${_a} ${WORK}/log.${n}.${_b} OUTPUT_VARIABLE _cg)
      message(STATUS "n ${n}, ${_a} vs ${_b}: CG iterations per solve differ by ${_cg} at most (relative)")
      if(_want STREQUAL "near" AND _cg GREATER 0.05)
        message(FATAL_ERROR "n ${n}: run ${_a} (stable_serial, in order) takes CG counts ${_cg} away from ${_b}'s:\n${_ra}\n${_rb}")
      elseif(_want STREQUAL "differ" AND _cg LESS 0.2)
        message(FATAL_ERROR "n ${n}: run ${_a} (stable_serial no, kernels) reports the CPU style's solve")
      endif()
    endforeach()
  endif()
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
