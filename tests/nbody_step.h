/* The coupled implicit step of squeeze_implicit.h driven the way velocity Verlet and the pair
   style drive it, serially, for squeeze_test::Spheres: the core tests and the benchmark check
   the solver's mathematics with it, without LAMMPS.
   SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_NBODY_STEP_H
#define SQUEEZE_NBODY_STEP_H

#include "nbody_ode.h"
#include "squeeze_implicit.h"

#include <vector>

namespace squeeze_test {

struct SerialComm {
  void forward(double *, int) {}
  void reverse(double *, int) {}
  void sum(double *, int) {}
  void restrict_to(const double *) {}
};

// Lubrication forces (3 per sphere) of one implicit step at s.x, with s.v the velocity of the
// last drift and the loads the other forces; stats of the solve in *st
// (and the solved pairs in *pairs_out); Newton's start from `start` where given (ImplicitSolver::solve)
// The solver's input for that step: its pairs, m / dt per degree of freedom and u (the last
// drift's velocities minus v*)
struct ImplicitInput {
  std::vector<squeeze::ImplicitPair> pairs;
  std::vector<double> mdt, u;
};

inline ImplicitInput implicit_input(const Spheres &s, double dt)
{
  const int N = s.count();
  std::vector<double> vstar(3 * N), mdt(3 * N), u(3 * N);
  for (int i = 0; i < N; i++)
    for (int c = 0; c < 3; c++) {
      const int k = 3 * i + c;
      vstar[k] = s.held[i] ? s.v[k] : s.v[k] + dt * s.load[k] / s.mass[i];
      mdt[k] = s.held[i] ? 0.0 : s.mass[i] / dt;
      u[k] = s.held[i] ? 0.0 : s.v[k] - vstar[k];
    }
  std::vector<squeeze::ImplicitPair> pairs;
  for (int i = 0; i < N; i++)
    for (int j = i + 1; j < N; j++) {
      if (s.held[i] && s.held[j]) continue;
      double del[3], r2 = 0;
      for (int c = 0; c < 3; c++) del[c] = s.x[3 * i + c] - s.x[3 * j + c], r2 += del[c] * del[c];
      const double r = std::sqrt(r2), gap = r - s.radius[i] - s.radius[j];
      if (gap > s.gapcut) continue;
      squeeze::ImplicitPair p;
      p.i = i;
      p.j = j;
      for (int c = 0; c < 3; c++) p.e[c] = del[c] / r;
      p.law = squeeze::damper_law(s.pair_force(s.radius[i], s.radius[j], gap, 1.0), s.n, 0.0);
      p.vstar = 0;
      for (int c = 0; c < 3; c++) p.vstar -= (vstar[3 * i + c] - vstar[3 * j + c]) * p.e[c];
      const double mu = s.held[i] ? s.mass[j]
          : s.held[j]             ? s.mass[i]
                                  : s.mass[i] * s.mass[j] / (s.mass[i] + s.mass[j]);
      const double R = 2 * s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]);
      const double floor = std::fmax(s.smin, 1e-9 * R);
      squeeze::implicit_pair_settings(p, gap, floor, mu, dt);
      pairs.push_back(p);
    }
  return {pairs, mdt, u};
}

// Exec: SerialExec, or SerialExecFma (the passes compiled for AVX2 with FMA, as the CPU fix
// runs them where the CPU has them)
template <class Exec = squeeze::SerialExec>
inline std::vector<double> implicit_forces(const Spheres &s, double dt,
                                           const squeeze::ImplicitSettings &set,
                                           squeeze::ImplicitStats *st = nullptr,
                                           std::vector<squeeze::ImplicitPair> *pairs_out = nullptr,
                                           const double *start = nullptr)
{
  const int N = s.count();
  ImplicitInput in = implicit_input(s, dt);
  std::vector<squeeze::ImplicitPair> &pairs = in.pairs;
  std::vector<double> &mdt = in.mdt, &u = in.u;
  SerialComm comm;
  squeeze::ImplicitWorkspace<squeeze::SerialExec> work;
  squeeze::ImplicitSolver<Exec, SerialComm> solver(pairs.data(), static_cast<int>(pairs.size()), N,
                                                   N, mdt.data(), comm, work);
  const auto stats = solver.solve(u.data(), set, start);
  if (st) *st = stats;
  if (pairs_out) *pairs_out = pairs;
  std::vector<double> f(3 * N, 0.0);
  for (const auto &p : pairs)
    for (int c = 0; c < 3; c++) {
      f[3 * p.i + c] += p.force * p.e[c];
      f[3 * p.j + c] -= p.force * p.e[c];
    }
  return f;
}

// velocity Verlet with the implicit lubrication step, as LAMMPS runs fix nve + stable yes:
// `steps` steps of dt from the state in s (s.v: velocities at the start); the set-up force
// kicks the first half step. Returns false if a solve did not converge.
struct VerletImplicit {
  Spheres s;
  double dt;
  squeeze::ImplicitSettings set;
  std::vector<double> f;
  int newton = 0, cg = 0, solves = 0;
  bool converged = true;

  VerletImplicit(const Spheres &s0, double dt_, const squeeze::ImplicitSettings &set_) :
      s(s0), dt(dt_), set(set_)
  {
    f = forces();
  }
  std::vector<double> lubrication;    // the last step's lubrication forces: the next start
  std::vector<double> forces()
  {
    squeeze::ImplicitStats st;
    // Newton starts from the last step's lubrication forces, as the stable mode's step does
    // (squeeze_stable_step.h): u = dt f / m
    std::vector<double> start;
    for (std::size_t k = 0; k < lubrication.size(); k++) {
      const int i = static_cast<int>(k / 3);
      start.push_back(s.held[i] ? 0.0 : dt * lubrication[k] / s.mass[i]);
    }
    auto out = implicit_forces(s, dt, set, &st, nullptr, start.empty() ? nullptr : start.data());
    lubrication = out;
    newton += st.newton;
    cg += st.cg;
    ++solves;
    converged = converged && st.converged;
    for (std::size_t k = 0; k < out.size(); k++) out[k] += s.load[k];
    return out;
  }
  void kick()
  {
    for (int i = 0; i < s.count(); i++)
      for (int c = 0; c < 3; c++)
        if (!s.held[i]) s.v[3 * i + c] += 0.5 * dt * f[3 * i + c] / s.mass[i];
  }
  void run(long steps)
  {
    for (long k = 0; k < steps; k++) {
      kick();
      for (std::size_t q = 0; q < s.x.size(); q++) s.x[q] += dt * s.v[q];
      f = forces();
      kick();
    }
  }
};

}    // namespace squeeze_test

#endif
