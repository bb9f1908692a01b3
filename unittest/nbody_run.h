/* N spheres in LAMMPS (fix nve, loads by fix addforce, pair squeeze/powerlaw) against the
   reference trajectories of tests/nbody_ode.h: the driver of the stable-mode checks (issue 9)
   and of the stability report.
   SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_NBODY_RUN_H
#define SQUEEZE_NBODY_RUN_H

#include "atom.h"
#include "exceptions.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "pair.h"
#include "update.h"
#include "library.h"

#include "nbody_ode.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace squeeze_test {

// A LAMMPS instance that writes nothing (no log, echo, screen, citations); kokkos: with
// -k on t 1 -sf kk (squeeze/powerlaw/kk, fix nve/kk, ...)
inline LAMMPS_NS::LAMMPS *quiet_lammps(const char *name, bool kokkos = false)
{
  std::vector<const char *> args = {name, "-log", "none", "-echo", "none", "-screen", "none",
                                    "-nocite"};
  if (kokkos)
    for (const char *a : {"-k", "on", "t", "1", "-sf", "kk"}) args.push_back(a);
  return new LAMMPS_NS::LAMMPS(static_cast<int>(args.size()), const_cast<char **>(args.data()),
                               MPI_COMM_WORLD);
}

struct NBodyResult {
  std::vector<std::vector<double>> gaps;    // per sample: the listed pairs' gaps
  std::vector<double> x, v, f;    // final state, 3 per sphere (f: last step's forces)
  double min_gap = INFINITY;
  double max_power = -INFINITY;    // largest lubrication power sum F . v(next drift) / scale
  double wall_seconds = 0.0;
  bool failed = false;
  std::string what;
};

// Runs s in LAMMPS with time step dt: `chunks` samples every `chunk` steps (per_step: also the
// lubrication power after every step, which needs runs of one step). style_args follow
// "pair_style squeeze/powerlaw"; held spheres are left out of fix nve. kokkos: the run with
// the kk styles (quiet_lammps).
inline NBodyResult run_nbody(const Spheres &s, double dt, long chunk, int chunks,
                             const std::vector<int> &pairs, const std::string &style_args,
                             bool per_step = false, const std::vector<std::string> &extra = {},
                             std::vector<double> *virial = nullptr, bool kokkos = false)
{
  NBodyResult out;
  auto *lmp = quiet_lammps("nbody", kokkos);
  auto cmd = [&](const std::string &line) { lmp->input->one(line.c_str()); };
  char buf[512];
  const int N = s.count();
  try {
    cmd("units lj");
    cmd("atom_style sphere");
    cmd("atom_modify map array");
    cmd("boundary f f f");
    cmd("comm_modify vel yes");
    cmd("region box block -30 30 -30 30 -30 30");
    cmd("create_box 1 box");
    for (int i = 0; i < N; i++) {
      std::snprintf(buf, sizeof buf, "create_atoms 1 single %.17g %.17g %.17g units box",
                    s.x[3 * i], s.x[3 * i + 1], s.x[3 * i + 2]);
      cmd(buf);
    }
    cmd("group mobile empty");
    for (int i = 0; i < N; i++) {
      std::snprintf(buf, sizeof buf,
                    "set atom %d diameter %.17g mass %.17g vx %.17g vy %.17g vz %.17g", i + 1,
                    2 * s.radius[i], s.mass[i], s.v[3 * i], s.v[3 * i + 1], s.v[3 * i + 2]);
      cmd(buf);
      std::snprintf(buf, sizeof buf, "group a%d id %d", i + 1, i + 1);
      cmd(buf);
      if (!s.held[i]) cmd("group mobile union mobile a" + std::to_string(i + 1));
      const double *L = &s.load[3 * i];
      if (L[0] != 0.0 || L[1] != 0.0 || L[2] != 0.0) {
        std::snprintf(buf, sizeof buf, "fix L%d a%d addforce %.17g %.17g %.17g", i + 1, i + 1, L[0],
                      L[1], L[2]);
        cmd(buf);
      }
    }
    cmd("pair_style squeeze/powerlaw " + style_args);
    std::snprintf(buf, sizeof buf, "pair_coeff * * %.17g %.17g %.17g smin %.17g vreg 0", s.K, s.n,
                  s.gapcut, s.smin);
    cmd(buf);
    cmd("neighbor 0.3 bin");
    cmd("neigh_modify every 1 delay 0 check yes");
    cmd("fix step mobile nve");
    for (const auto &line : extra) cmd(line);
    std::snprintf(buf, sizeof buf, "timestep %.17g", dt);
    cmd(buf);
    cmd("thermo 0");
    cmd("run 0 post no");
    auto state = [&](std::vector<double> &x, std::vector<double> &v, std::vector<double> &f) {
      x.assign(3 * N, 0.0);
      v.assign(3 * N, 0.0);
      f.assign(3 * N, 0.0);
      for (int i = 0; i < N; i++) {
        const int k = lmp->atom->map(i + 1);
        if (k < 0) throw std::runtime_error("lost atom " + std::to_string(i + 1));
        for (int c = 0; c < 3; c++) {
          x[3 * i + c] = lmp->atom->x[k][c];
          v[3 * i + c] = lmp->atom->v[k][c];
          f[3 * i + c] = lmp->atom->f[k][c];
        }
      }
    };
    Spheres now = s;
    const auto start = std::chrono::steady_clock::now();
    for (int c = 0; c < chunks; c++) {
      const long runs = per_step ? chunk : 1;
      for (long r = 0; r < runs; r++) {
        std::snprintf(buf, sizeof buf, "run %ld pre no post no", per_step ? 1L : chunk);
        cmd(buf);
        if (per_step) {
          // lubrication power at the next drift velocity v + dt f / (2 m): <= 0
          state(out.x, out.v, out.f);
          double power = 0, scale = 0;
          for (int i = 0; i < N; i++)
            for (int q = 0; q < 3; q++) {
              const double lub = out.f[3 * i + q] - s.load[3 * i + q];
              const double vd = out.v[3 * i + q] + 0.5 * dt * out.f[3 * i + q] / s.mass[i];
              power += lub * vd;
              scale += std::fabs(lub * vd);
            }
          out.max_power = std::fmax(out.max_power, scale > 0 ? power / scale : 0.0);
        }
      }
      state(out.x, out.v, out.f);
      now.x = out.x;
      out.gaps.push_back(now.gaps(pairs));
      for (double g : out.gaps.back()) out.min_gap = std::fmin(out.min_gap, g);
      for (double q : out.x)
        if (!std::isfinite(q)) throw std::runtime_error("position not finite");
    }
    out.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (virial) {
      // the top-level pair's virial xx and the summed per-atom stress of the last step
      (*virial)[0] = lmp->force->pair->virial[0];
      auto *c = static_cast<double *>(lammps_extract_compute(lmp, "ssum", 0, 0));
      (*virial)[1] = c ? *c : NAN;
    }
  } catch (std::exception &e) {
    out.failed = true;
    out.what = e.what();
  }
  delete lmp;
  return out;
}

}    // namespace squeeze_test

#endif
