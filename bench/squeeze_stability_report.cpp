/* squeeze-stability-report: trajectory error against time step and against wall time.
   SPDX-License-Identifier: GPL-2.0-or-later

   Two spheres under a constant approaching load (LJ units: R1 = R2 = 1, m = 1, K = 1, F0 = 1,
   immersed film, smin 1e-6, vreg 0), from gap 0.1 at the terminal speed, run by LAMMPS with
   pair_style squeeze/powerlaw until the exact gap has halved (at least 200 tau), compared with the
   exact trajectory (RK4 far below tau, f from the shipped OCTAVE table). tau = m_eff / (dF/dV) at
   the start. For n = 0.5, 1, 1.5; plain and stable mode; forms OCTAVE (default), A5, exact.
   Prints CSV: n,mode,form,dt_over_tau,steps,max_rel_error,wall_seconds */

#include "squeeze_coeffs.h"
#include "two_sphere_run.h"

#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

#ifndef SQUEEZE_POTENTIALS_DIR
#define SQUEEZE_POTENTIALS_DIR "potentials"
#endif

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  std::vector<double> ratios = {0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100};
  bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  if (quick) ratios = {0.1, 1, 10, 100};
  const auto file = squeeze::read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz");
  std::printf("n,mode,form,dt_over_tau,steps,max_rel_error,wall_seconds\n");
  for (double n : {0.5, 1.0, 1.5}) {
    const auto store = squeeze::make_film_form(file.form, *file.find(n));
    squeeze_test::TwoSpheres sys;
    sys.n = n;
    sys.F0 = 1.0;
    sys.smin = 1e-6;
    sys.form = &store.form;
    const auto scene = squeeze_test::loaded_scene(sys, 0.1);
    const double s_init = scene.s_init, V_t = scene.V_t, tau = scene.tau, t_end = scene.t_end;
    for (double ratio : ratios) {
      const double dt = ratio * tau;
      const auto times = squeeze_test::sample_times(t_end, dt);
      const auto exact = sys.gaps(s_init, V_t, times);
      for (const char *mode : {"plain", "stable"})
        for (const char *form : {"OCTAVE", "A5", "exact"}) {
          if (std::string(form) == "exact" && ratio < 0.1 && quick) continue;
          std::string args = std::string("form ") + form;
          if (std::string(mode) == "stable") args += " stable yes";
          const auto r = squeeze_test::run_two_spheres(sys, s_init, V_t, times, exact, dt, args);
          std::printf("%.2f,%s,%s,%g,%ld,%.4e,%.4e\n", n, mode, form, ratio, std::lround(times.back() / dt),
                      r.failed ? INFINITY : r.max_rel_error, r.wall_seconds);
          std::fflush(stdout);
        }
    }
  }
  MPI_Finalize();
  return 0;
}
