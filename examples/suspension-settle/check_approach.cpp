// Checker for in.settle-pair: one sphere settling under gravity onto a fixed sphere in a power-law
// fluid. The gap history LAMMPS printed is compared with the same model integrated here as a 1-D
// ODE by RK4 (written out from the formulas, not from LAMMPS or squeeze_pair.h):
//   m dv/dt = -m g - 3 pi K X(n) d^(2-n) |v|^(n-1) v + F_lub(s, -v),     s = z - R1 - R2,
//   F_lub = 2 pi K ((2n+1)/n)^n V^n B^(n+3) / s^(2n+1) f(n, c) for s <= gapcut (eq. 1 of
//   squeeze_core.h, plain power law: the deck sets vreg 0 and an smin the gap never reaches),
//   B = R = 2 R1 R2 / (R1 + R2), c = R / s, f from the core's reference quadrature.
// The ODE is also integrated without lubrication, for the approach time it would have.
// X is given: run.sh passes bench/drag-factor.py's computed value, not the deck's fit of it, so
// that a slip in the deck's formula shows up as a failed check.
// Prints the worst relative gap error and the approach times; exit 1 if the error is above tol.
//   check_approach FILE n K g rho d1 d2 gapcut s_end tol table.dat X
// FILE: lines "t gap vz" (a '#' line first). table.dat: t, gap LAMMPS, gap ODE, gap ODE without
// lubrication, for the plot.
// SPDX-License-Identifier: GPL-2.0-or-later
#include "squeeze_core.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Model {
  double n, K, g, m, d1, R1, R2, R, gapcut, cd, lub_prefactor;
  bool lubrication;
  // acceleration of the mobile sphere at centre height z (fixed sphere at 0), velocity v
  double accel(double z, double v) const
  {
    double F = -m * g;
    const double speed = std::fabs(v);
    if (speed > 0.0) F -= cd * std::pow(speed, n) * (v > 0.0 ? 1.0 : -1.0);
    const double s = z - R1 - R2;
    if (lubrication && s <= gapcut && speed > 0.0) {
      const double f = squeeze::film_integral_reference(n, R / s);
      const double Flub = lub_prefactor * std::pow(speed, n) * std::pow(R, n + 3.0) /
                          std::pow(s, 2.0 * n + 1.0) * f;
      F += v < 0.0 ? Flub : -Flub;    // repulsive while the gap closes
    }
    return F / m;
  }
};

struct Trajectory {
  std::vector<double> t, s;    // samples every step until s <= s_end
  double t_end = NAN;          // time at which s = s_end (linear between steps)
};

Trajectory integrate(const Model &M, double s0, double s_end, double h, double t_max)
{
  Trajectory tr;
  double z = s0 + M.R1 + M.R2, v = 0.0, t = 0.0;
  tr.t.push_back(t);
  tr.s.push_back(s0);
  while (t < t_max) {
    const double k1z = v, k1v = M.accel(z, v);
    const double k2z = v + 0.5 * h * k1v, k2v = M.accel(z + 0.5 * h * k1z, k2z);
    const double k3z = v + 0.5 * h * k2v, k3v = M.accel(z + 0.5 * h * k2z, k3z);
    const double k4z = v + h * k3v, k4v = M.accel(z + h * k3z, k4z);
    const double s_prev = z - M.R1 - M.R2;
    z += h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    t += h;
    const double s = z - M.R1 - M.R2;
    tr.t.push_back(t);
    tr.s.push_back(s);
    if (s <= s_end) {
      tr.t_end = t - h * (s_end - s) / (s_prev - s);
      break;
    }
  }
  return tr;
}

// gap at time t, linear between samples (the ODE steps are far finer than its curvature)
double gap_at(const Trajectory &tr, double t)
{
  if (t <= tr.t.front()) return tr.s.front();
  if (t >= tr.t.back()) return tr.s.back();
  const auto it = std::upper_bound(tr.t.begin(), tr.t.end(), t);
  const size_t k = it - tr.t.begin();
  const double w = (t - tr.t[k - 1]) / (tr.t[k] - tr.t[k - 1]);
  return (1.0 - w) * tr.s[k - 1] + w * tr.s[k];
}

}    // namespace

int main(int argc, char **argv)
{
  if (argc != 13) {
    std::fprintf(stderr, "usage: check_approach FILE n K g rho d1 d2 gapcut s_end tol table.dat X\n");
    return 2;
  }
  Model M;
  M.n = std::atof(argv[2]);
  M.K = std::atof(argv[3]);
  M.g = std::atof(argv[4]);
  const double rho = std::atof(argv[5]);
  M.d1 = std::atof(argv[6]);
  const double d2 = std::atof(argv[7]);
  M.gapcut = std::atof(argv[8]);
  const double s_end = std::atof(argv[9]), tol = std::atof(argv[10]);
  M.R1 = 0.5 * M.d1;
  M.R2 = 0.5 * d2;
  M.R = 2.0 * M.R1 * M.R2 / (M.R1 + M.R2);
  M.m = rho * squeeze::PI / 6.0 * M.d1 * M.d1 * M.d1;
  const double X = std::atof(argv[12]);    // F = 3 pi K d^(2-n) U^n X(n)
  M.cd = 3.0 * squeeze::PI * M.K * X * std::pow(M.d1, 2.0 - M.n);
  M.lub_prefactor = 2.0 * squeeze::PI * M.K * std::pow((2.0 * M.n + 1.0) / M.n, M.n);

  std::vector<double> t_l, s_l;
  std::ifstream in(argv[1]);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream w(line);
    double t, s, vz;
    if (w >> t >> s >> vz) {
      t_l.push_back(t);
      s_l.push_back(s);
    }
  }
  if (t_l.size() < 10) {
    std::printf("  n = %-4g FAILED: only %zu samples in %s\n", M.n, t_l.size(), argv[1]);
    return 1;
  }
  const double s0 = s_l.front();
  const double v_t = std::pow(M.m * M.g / M.cd, 1.0 / M.n);
  // RK4 step: a small fraction of the stiffest relaxation time met (the film at the closest gap,
  // 4e-4 at n = 1.5 here); the run at 2h below measures what it leaves (below 1e-5 here)
  const double t_guess = 50.0 * (s0 - s_end) / v_t;
  const double h = 2e-5;
  M.lubrication = true;
  Trajectory ode = integrate(M, s0, s_end, h, t_guess);
  Trajectory ode2 = integrate(M, s0, s_end, 2.0 * h, t_guess);
  M.lubrication = false;
  Trajectory dry = integrate(M, s0, s_end, h, t_guess);
  if (!(ode.t_end > 0.0) || !(ode2.t_end > 0.0) || !(dry.t_end > 0.0)) {
    std::printf("  n = %-4g FAILED: the ODE did not reach gap %g within t = %g\n", M.n, s_end, t_guess);
    return 1;
  }
  // RK4 at h against 2h: the ODE's own error, to be far below the tolerance
  double ode_err = 0.0;
  for (size_t k = 0; k < ode2.t.size(); ++k)
    if (ode2.t[k] <= ode.t_end) ode_err = std::fmax(ode_err, std::fabs(gap_at(ode, ode2.t[k]) / ode2.s[k] - 1.0));

  // LAMMPS samples up to the ODE's approach time (beyond it the ODE stops)
  double worst = 0.0, t_worst = 0.0, t_l_end = NAN;
  size_t used = 0;
  std::FILE *table = std::fopen(argv[11], "w");
  std::fprintf(table, "# t  gap_LAMMPS  gap_ODE  gap_ODE_without_lubrication   (n = %g, gap / R1)\n", M.n);
  for (size_t k = 0; k < t_l.size(); ++k) {
    if (k > 0 && std::isnan(t_l_end) && s_l[k] <= s_end)
      t_l_end = t_l[k - 1] + (t_l[k] - t_l[k - 1]) * (s_l[k - 1] - s_end) / (s_l[k - 1] - s_l[k]);
    if (t_l[k] > ode.t_end) continue;
    const double s_ode = gap_at(ode, t_l[k]);
    const double rel = std::fabs(s_l[k] - s_ode) / s_ode;
    if (rel > worst) { worst = rel; t_worst = t_l[k]; }
    ++used;
    std::fprintf(table, "%.8g %.10g %.10g %.10g\n", t_l[k], s_l[k] / M.R1, s_ode / M.R1,
                 t_l[k] <= dry.t_end ? gap_at(dry, t_l[k]) / M.R1 : NAN);
  }
  std::fclose(table);
  const bool ok = used >= 10 && worst <= tol && ode_err < 0.01 * tol && !std::isnan(t_l_end);
  std::printf("  n = %-4g X(n) = %.4f, v_t = %.4f: gap %.3g R1 -> %.3g R1, %zu samples: max |gap/gap_ODE - 1| = %.2e "
              "(at t = %.4g; limit %.0e; ODE step error %.1e) %s\n",
              M.n, X, v_t, s0 / M.R1, s_end / M.R1, used, worst, t_worst, tol, ode_err, ok ? "ok" : "FAILED");
  std::printf("           approach time to gap %.3g R1: LAMMPS %.5g, ODE %.5g, ODE without lubrication %.5g "
              "(lubrication slows it %.1fx)\n",
              s_end / M.R1, t_l_end, ode.t_end, dry.t_end, ode.t_end / dry.t_end);
  return ok ? 0 : 1;
}
