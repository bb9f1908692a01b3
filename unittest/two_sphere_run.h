/* Two spheres in LAMMPS against the exact two-sphere trajectory (tests/two_sphere_ode.h): the
   driver shared by the stability tests and the stability report.
   SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_TWO_SPHERE_RUN_H
#define SQUEEZE_TWO_SPHERE_RUN_H

#include "atom.h"
#include "exceptions.h"
#include "input.h"
#include "lammps.h"

#include "two_sphere_ode.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace squeeze_test {

struct TrajectoryResult {
  std::vector<double> times, gaps, exact;    // LAMMPS and exact gap at the sample times
  double max_rel_error = 0.0;                // max |gap - exact| / exact; INFINITY on failure
  double min_gap = INFINITY;                 // smallest gap seen at a sample
  double wall_seconds = 0.0;                 // LAMMPS run time
  bool failed = false;                       // NaN, lost atoms or a LAMMPS error
  std::string what;
};

// The loaded scene of the stability checks: from gap s_init at the terminal speed V_t, tau the
// relaxation time there (dF/dV = n F / V), t_end when the exact gap has closed to half (at least
// 200 tau).
struct LoadedScene {
  double s_init, V_t, tau, t_end;
};

inline LoadedScene loaded_scene(const TwoSpheres &sys, double s_init)
{
  LoadedScene scene{s_init, sys.terminal_speed(s_init), 0.0, 0.0};
  scene.tau = sys.m_eff() * scene.V_t / (sys.n * sys.F0);
  std::vector<double> probe;
  for (int k = 1; k <= 400; ++k) probe.push_back(k * 10 * scene.tau);
  const auto probe_gaps = sys.gaps(s_init, scene.V_t, probe, nullptr, 0.5 * s_init);
  scene.t_end = probe.back();
  for (std::size_t k = 0; k < probe.size(); ++k)
    if (probe_gaps[k] < 0.5 * s_init) {
      scene.t_end = std::fmax(probe[k], 200 * scene.tau);
      break;
    }
  return scene;
}

// About `samples` times in (0, t_end], each a whole number of steps dt
inline std::vector<double> sample_times(double t_end, double dt, int samples = 40)
{
  const long chunk = std::max(1L, std::lround(t_end / (samples * dt)));
  const int count = static_cast<int>(std::floor(t_end / (chunk * dt) + 1e-9));
  std::vector<double> times;
  for (int k = 1; k <= count; ++k) times.push_back(k * chunk * dt);
  return times;
}

// Spheres 1 (at x = 0) and 2 approach along x with relative speed V_init from gap s_init, each
// pushed toward the other by sys.F0 (fix addforce), integrated by fix nve with time step dt,
// sampled at `times` (from sample_times), compared with `exact` (sys.gaps at those times).
// style_args: what follows "pair_style squeeze/powerlaw"; vreg_args: the pair_coeff vreg keyword
// (the exact trajectory is that of the plain power law, vreg 0).
inline TrajectoryResult run_two_spheres(const TwoSpheres &sys, double s_init, double V_init,
                                        const std::vector<double> &times, const std::vector<double> &exact,
                                        double dt, const std::string &style_args,
                                        const std::string &vreg_args = "vreg 0")
{
  TrajectoryResult out;
  out.times = times;
  out.exact = exact;
  const long chunk = times.empty() ? 1 : std::lround(times[0] / dt);

  const char *args[] = {"two-spheres", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
  auto *lmp = new LAMMPS_NS::LAMMPS(8, const_cast<char **>(args), MPI_COMM_WORLD);
  auto cmd = [&](const std::string &line) { lmp->input->one(line.c_str()); };
  char buf[512];
  const double x2 = sys.R1 + sys.R2 + s_init;
  const double v1 = V_init * sys.m2 / (sys.m1 + sys.m2), v2 = -V_init * sys.m1 / (sys.m1 + sys.m2);
  const double gapcut = 2.0 * s_init;
  try {
    cmd("units lj");
    cmd("atom_style sphere");
    cmd("atom_modify map array");
    cmd("boundary f f f");
    cmd("comm_modify vel yes");
    cmd("region box block -20 20 -20 20 -20 20");
    cmd("create_box 2 box");
    std::snprintf(buf, sizeof buf, "create_atoms 1 single 0 0 0 units box");
    cmd(buf);
    std::snprintf(buf, sizeof buf, "create_atoms 2 single %.17g 0 0 units box", x2);
    cmd(buf);
    std::snprintf(buf, sizeof buf, "set atom 1 diameter %.17g mass %.17g vx %.17g", 2 * sys.R1, sys.m1, v1);
    cmd(buf);
    std::snprintf(buf, sizeof buf, "set atom 2 diameter %.17g mass %.17g vx %.17g", 2 * sys.R2, sys.m2, v2);
    cmd(buf);
    cmd("pair_style squeeze/powerlaw " + style_args);
    std::snprintf(buf, sizeof buf, "pair_coeff * * %.17g %.17g %.17g film ratio %.17g smin %.17g", sys.K, sys.n,
                  gapcut, sys.film_ratio, sys.smin);
    cmd(std::string(buf) + " " + vreg_args);
    cmd("neighbor 0.5 bin");
    cmd("neigh_modify every 1 delay 0 check yes");
    cmd("group one id 1");
    cmd("group two id 2");
    std::snprintf(buf, sizeof buf, "fix load1 one addforce %.17g 0 0", sys.F0);
    cmd(buf);
    std::snprintf(buf, sizeof buf, "fix load2 two addforce %.17g 0 0", -sys.F0);
    cmd(buf);
    cmd("fix step all nve");
    std::snprintf(buf, sizeof buf, "timestep %.17g", dt);
    cmd(buf);
    cmd("thermo 0");
    cmd("run 0 post no");
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < out.times.size(); ++k) {
      std::snprintf(buf, sizeof buf, "run %ld pre no post no", chunk);
      cmd(buf);
      const int i1 = lmp->atom->map(1), i2 = lmp->atom->map(2);
      const double gap = lmp->atom->x[i2][0] - lmp->atom->x[i1][0] - sys.R1 - sys.R2;
      out.gaps.push_back(gap);
      if (!std::isfinite(gap)) throw std::runtime_error("gap is not finite");
    }
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } catch (std::exception &e) {
    out.failed = true;
    out.what = e.what();
  }
  delete lmp;
  for (std::size_t k = 0; k < out.gaps.size(); ++k) {
    out.min_gap = std::fmin(out.min_gap, out.gaps[k]);
    const double err = std::fabs(out.gaps[k] / out.exact[k] - 1.0);
    out.max_rel_error = std::isnan(err) ? INFINITY : std::fmax(out.max_rel_error, err);
  }
  if (out.failed) out.max_rel_error = INFINITY;
  return out;
}

}    // namespace squeeze_test

#endif
