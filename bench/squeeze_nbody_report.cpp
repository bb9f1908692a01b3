/* squeeze-nbody-report: the goals of `stable yes` for many spheres (issue 9, item 9), printed.
   SPDX-License-Identifier: GPL-2.0-or-later

   1. Stiff chains: 3 and 7 spheres (d = 1, density 1, gaps 0.1, K = 100, unit loads on the end
      spheres), on their quasi-static state, n = 0.5, 1, 1.5: largest gap error against RK4 of the
      N-body ODE (tests/nbody_ode.h) over 2e4 tau at dt = 1, 10, 100, 1000 tau, for LAMMPS with
      stable yes and for the same coupled backward-Euler step run serially without LAMMPS
      (tests/nbody_step.h: what the exact solve of each step gives). Goal: <= 1e-3 at 100 tau,
      <= 1e-2 at 1000 tau.
   2. Cost: a random periodic suspension of 1000 spheres (K = 1, smin 0.01, vreg 0), wall time
      per step of the plain mode at dt = 0.5 tau_min and of the stable mode at dt = 0.5, 10 and
      100 tau_min (tau_min at the start). Goal: a stable step at most 3x a plain step.
   Prints CSV blocks; `bash bench/stability-report.sh` runs it; `--cost [STEPS]`: the cost block
   alone (20 steps per run unless STEPS). */

#include "squeeze_coeffs.h"

#include "nbody_run.h"
#include "nbody_step.h"

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

#ifndef SQUEEZE_POTENTIALS_DIR
#define SQUEEZE_POTENTIALS_DIR "potentials"
#endif

namespace {
double tau_of(const squeeze_test::Spheres &s)
{
  std::vector<double> a;
  double tau = INFINITY;
  s.accelerations(s.x, s.v, a, &tau);
  return tau;
}

squeeze_test::Spheres quasi_static(squeeze_test::Spheres s)
{
  const double tau = squeeze_test::tau_estimate(s);
  s.advance(40 * tau, 0.05, 0.05 * tau);
  return s;
}

// wall seconds per step of `steps` steps of a suspension deck
double suspension_step(double n, const std::string &style, double dt, int steps, double *tau_out,
                       double *unconverged = nullptr)
{
  const char *args[] = {"bench", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
  auto *lmp = new LAMMPS_NS::LAMMPS(8, const_cast<char **>(args), MPI_COMM_WORLD);
  auto cmd = [&](const std::string &line) { lmp->input->one(line.c_str()); };
  for (const char *line : {"units lj", "atom_style sphere", "comm_modify vel yes", "lattice sc 1.0",
                           "region box block 0 10 0 10 0 10", "create_box 1 box",
                           "create_atoms 1 box", "displace_atoms all random 0.05 0.05 0.05 5412",
                           "set type 1 diameter 0.85", "velocity all create 0.05 4928 loop geom"})
    cmd(line);
  char buf[256];
  cmd("pair_style squeeze/powerlaw " + style);
  std::snprintf(buf, sizeof buf, "pair_coeff * * 1.0 %g 0.3 smin 0.01 vreg 0", n);
  cmd(buf);
  cmd("fix step all nve");
  cmd("thermo 0");
  std::snprintf(buf, sizeof buf, "timestep %.17g", dt);
  cmd(buf);
  cmd("run 0 post no");
  int dim = 0;
  if (tau_out) *tau_out = *static_cast<double *>(lmp->force->pair->extract("tau_min", dim));
  double per_step = 0.0;
  if (steps > 0) {
    const auto start = std::chrono::steady_clock::now();
    std::snprintf(buf, sizeof buf, "run %d pre no post no", steps);
    cmd(buf);
    per_step =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / steps;
    // a cost is only one where the solves converged
    if (unconverged)
      *unconverged = *static_cast<double *>(lmp->force->pair->extract("stable_unconverged", dim));
  }
  delete lmp;
  return per_step;
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const std::string option = argc > 1 ? argv[1] : "";
  const bool quick = option == "--quick";
  const bool cost_only = option == "--cost";    // the cost block alone (20 steps per run)
  // --cost STEPS: that many steps per run (the n = 0.5 scene, vreg 0, stiffens as it slows)
  const int cost_steps = cost_only && argc > 2 ? std::atoi(argv[2]) : 20;
  const auto file =
      squeeze::read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz");
  std::vector<squeeze::FilmFormStore> stores;
  stores.reserve(3);

  std::printf(
      "# stiff chains, K = 100, quasi-static start, max gap error against RK4 over 2e4 tau\n");
  std::printf("spheres,n,dt_over_tau,steps,lammps_gap_error,serial_be_gap_error,lammps_min_gap,"
              "wall_seconds\n");
  for (int N : {3, 7})
    for (double n : {0.5, 1.0, 1.5}) {
      if (cost_only) break;
      stores.push_back(squeeze::make_film_form(file.form, *file.find(n)));
      auto s = squeeze_test::make_chain(N, 0.1, 100.0, n, 0.0, 1);
      s.form = &stores.back().form;
      s = quasi_static(s);
      const double tau = tau_of(s);
      const auto pairs = s.close_pairs(0.2);
      for (double ratio : {1.0, 10.0, 100.0, 1000.0}) {
        if (quick && ratio < 10) continue;
        const int chunks = 4;
        const long chunk = std::lround(2e4 / ratio / chunks);    // 2e4 tau in all
        const double dt = ratio * tau;
        auto ref = s;
        auto be = squeeze_test::VerletImplicit(s, dt, squeeze::ImplicitSettings());
        const auto got = squeeze_test::run_nbody(s, dt, chunk, chunks, pairs, "stable yes");
        double err = 0, err_be = 0;
        for (int c = 0; c < chunks; c++) {
          ref.advance(chunk * dt, 0.1, 0.1 * tau);
          be.run(chunk);
          const auto want = ref.gaps(pairs), mine = be.s.gaps(pairs);
          for (std::size_t k = 0; k < want.size(); k++) {
            err = std::fmax(err, got.failed ? INFINITY : std::fabs(got.gaps[c][k] - want[k]));
            err_be = std::fmax(err_be, std::fabs(mine[k] - want[k]));
          }
        }
        std::printf("%d,%.1f,%g,%ld,%.3e,%.3e,%.4f,%.3e\n", N, n, ratio, chunk * chunks, err,
                    err_be, got.min_gap, got.wall_seconds);
        std::fflush(stdout);
      }
    }

  std::printf("# cost: 1000-sphere suspension, wall seconds per step\n");
  std::printf("n,mode,dt_over_tau_min,seconds_per_step,ratio_to_plain,unconverged_solves\n");
  // stable: stable_pairs stiff (the default); stable_all: stable_pairs all
  for (double n : {0.5, 1.0, 1.5}) {
    double tau = 0.0;
    suspension_step(n, "", 1e-3, 0, &tau);
    const int steps = cost_only ? cost_steps : (quick ? 20 : 100);
    const double plain = suspension_step(n, "", 0.5 * tau, steps, nullptr);
    std::printf("%.1f,plain,0.5,%.3e,1,0\n", n, plain);
    for (double ratio : {0.5, 10.0, 100.0}) {
      for (const char *mode : {"stable", "stable_all"}) {
        const std::string style = mode == std::string("stable") ? "stable yes"
                                                                 : "stable yes stable_pairs all";
        double unconverged = 0.0;
        const double t = suspension_step(n, style, ratio * tau, steps, nullptr, &unconverged);
        std::printf("%.1f,%s,%g,%.3e,%.2f,%.0f\n", n, mode, ratio, t, t / plain, unconverged);
        std::fflush(stdout);
      }
    }
  }
  MPI_Finalize();
  return 0;
}
