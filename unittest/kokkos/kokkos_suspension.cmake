# squeeze/powerlaw/kk against squeeze/powerlaw on in.kokkos-suspension: Kokkos with 1 thread,
# 2 threads (half list, made half/thread by LAMMPS; full list with newton off, as LAMMPS requires
# since 2022), and 2 MPI ranks x 1 thread.
# Per-atom forces must agree with the CPU style to 1e-12 relative after run 0 and to 1e-9 after
# 100 steps (compare_forces.awk: |df| <= tol (|f| + tol max|f|)).
# cmake -DLMP=... -DMPIEXEC=... -DDECK=... -DAWK=compare_forces.awk -DWORK=... -P kokkos_suspension.cmake
# SPDX-License-Identifier: GPL-2.0-or-later
file(MAKE_DIRECTORY ${WORK})
set(ENV{OMP_PROC_BIND} false)
set(common -in ${DECK} -log none -screen none -var out ${WORK}/suspension)
execute_process(COMMAND ${LMP} ${common} -var setup yes WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "set-up run failed (exit ${rc})")
endif()

set(runs cpu kk1 kk2 kk2-full mpi2-kk1)
set(cmd_cpu ${LMP} ${common})
set(cmd_kk1 ${LMP} -k on t 1 -sf kk ${common})
set(cmd_kk2 ${LMP} -k on t 2 -sf kk ${common})
set(cmd_kk2-full ${LMP} -k on t 2 -sf kk -pk kokkos neigh full newton off ${common})
set(cmd_mpi2-kk1 ${MPIEXEC} --oversubscribe --allow-run-as-root -np 2 ${LMP} -k on t 1 -sf kk ${common})
foreach(run ${runs})
  execute_process(COMMAND ${cmd_${run}} -var dump ${WORK}/forces.${run} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${run} failed (exit ${rc}): ${cmd_${run}}")
  endif()
endforeach()

set(failed "")
foreach(run ${runs})
  if(run STREQUAL "cpu")
    continue()
  endif()
  foreach(step 0 100)
    if(step EQUAL 0)
      set(tol 1e-12)
    else()
      set(tol 1e-9)
    endif()
    execute_process(COMMAND awk -v tol=${tol} -f ${AWK} ${WORK}/forces.cpu.${step} ${WORK}/forces.${run}.${step}
                    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
    string(STRIP "${out}" out)
    message(STATUS "${run} against cpu, step ${step}: ${out}")
    if(NOT rc EQUAL 0)
      list(APPEND failed "${run}.${step}")
    endif()
  endforeach()
endforeach()
if(failed)
  message(FATAL_ERROR "per-atom forces differ from the CPU style beyond tolerance: ${failed}")
endif()
