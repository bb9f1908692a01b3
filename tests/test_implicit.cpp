/* The coupled implicit step of `stable yes` (squeeze_implicit.h), without LAMMPS: the damper
   law against finite differences, the solve against its optimality condition evaluated from the
   papers' formula (nbody_ode.h), energy and momentum, held spheres, and short trajectories of a
   chain against RK4.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "nbody_step.h"
#include "squeeze_coeffs.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>

using namespace squeeze;
using squeeze_test::Spheres;

namespace {
const FilmForm *octave_form(double n)
{
  static std::vector<FilmFormStore> stores;
  static const auto file =
      read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz");
  for (const auto &s : stores)
    if (s.form.n == n) return &s.form;
  stores.reserve(16);
  stores.push_back(make_film_form(file.form, *file.find(n)));
  return &stores.back().form;
}

// a 7-sphere cluster (squeeze_test::make_cluster) with the shipped form of n, gapcut 0.6 and
// random velocities of up to 0.1 drawn from rng
Spheres moving_cluster(double n, std::mt19937 &rng)
{
  Spheres s = squeeze_test::make_cluster(0.1, 1.0, n, 0.5, 7);
  s.form = octave_form(n);
  s.gapcut = 0.6;
  std::uniform_real_distribution<double> U(-1, 1);
  for (auto &v : s.v) v = 0.1 * U(rng);
  return s;
}

// unit spheres (d = 1, density 1) on the x axis with these surface gaps, n = 1, floor 0.01: the
// gap-guard scenes
Spheres newtonian_row(std::initializer_list<double> gaps)
{
  Spheres s;
  s.n = 1.0;
  s.smin = 0.01;
  s.form = octave_form(1.0);
  double x = 0.0;
  s.add(x, 0, 0, 1.0, 1.0);
  for (const double gap : gaps) {
    x += 1.0 + gap;
    s.add(x, 0, 0, 1.0, 1.0);
  }
  return s;
}

double kinetic(const Spheres &s, const std::vector<double> &v)
{
  double e = 0;
  for (int i = 0; i < s.count(); i++)
    for (int c = 0; c < 3; c++) e += 0.5 * s.mass[i] * v[3 * i + c] * v[3 * i + c];
  return e;
}
}    // namespace

TEST(ImplicitLaw, PotentialForceSlopeAgreeWithFiniteDifferences)
{
  for (double n : {0.3, 0.5, 1.0, 1.5, 2.0})
    for (double vreg : {0.0, 0.2}) {
      const DamperLaw L = damper_law(3.0, n, vreg);
      for (double V : {-2.0, -0.15, 0.05, 0.19, 0.21, 0.7, 3.0}) {
        const double h = 1e-6 * std::fmax(std::fabs(V), 1e-3);
        const double dD = (damper_potential(L, V + h) - damper_potential(L, V - h)) / (2 * h);
        const double dF = (damper_force(L, V + h) - damper_force(L, V - h)) / (2 * h);
        EXPECT_NEAR(dD, damper_force(L, V), 1e-7 * std::fabs(damper_force(L, V)) + 1e-12)
            << n << " " << V;
        EXPECT_NEAR(damper_potential_from_force(L, V, damper_force(L, V)), damper_potential(L, V),
                    1e-14 * damper_potential(L, V));
        EXPECT_NEAR(dF, damper_slope(L, V), 1e-6 * damper_slope(L, V)) << n << " " << V;
        // the law itself: A |V|^n above vreg, matched linear law below
        const double s = std::fabs(V);
        const double want = s >= vreg ? 3.0 * std::pow(s, n) : 3.0 * std::pow(vreg, n) * s / vreg;
        EXPECT_NEAR(std::fabs(damper_force(L, V)), want, 1e-14 * want) << n << " " << V;
      }
      // D is continuous at vreg
      if (vreg > 0)
        EXPECT_NEAR(damper_potential(L, vreg * (1 - 1e-12)),
                    damper_potential(L, vreg * (1 + 1e-12)), 1e-10 * damper_potential(L, vreg));
    }
}

TEST(ImplicitSolve, OptimalityEnergyMomentum)
{
  // a 19-sphere cluster moving at random: the solution satisfies m (v - v*) / dt = sum of the
  // pair forces at v, with those forces evaluated here from the formula
  for (double n : {0.5, 1.0, 1.5})
    for (double dt : {1e-4, 1e-2, 0.1}) {    // (larger steps close gaps: the guard acts)
      Spheres s = squeeze_test::make_cluster(0.1, 1.0, n, 0.5, 7);
      s.form = octave_form(n);
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> U(-1, 1);
      for (auto &v : s.v) v = 0.1 * U(rng);
      ImplicitSettings set;
      set.tol = 1e-12;
      set.stiff_only = false;    // the backward-Euler step of every pair
      ImplicitStats st;
      const auto f = squeeze_test::implicit_forces(s, dt, set, &st);
      ASSERT_TRUE(st.converged) << "residual " << st.residual;
      std::vector<double> vnew(s.v), vstar(s.v);
      for (int i = 0; i < s.count(); i++)
        for (int c = 0; c < 3; c++) {
          vstar[3 * i + c] += dt * s.load[3 * i + c] / s.mass[i];
          vnew[3 * i + c] = vstar[3 * i + c] + dt * f[3 * i + c] / s.mass[i];
        }
      // optimality: the forces at the new velocities, from the formula
      std::vector<double> a;
      s.accelerations(s.x, vnew, a);
      double err = 0, scale = 0, mom[3] = {0, 0, 0}, fmax = 0;
      for (int i = 0; i < s.count(); i++)
        for (int c = 0; c < 3; c++) {
          const double want = a[3 * i + c] * s.mass[i] - s.load[3 * i + c];
          err = std::fmax(err, std::fabs(f[3 * i + c] - want));
          scale = std::fmax(scale, std::fabs(want));
          mom[c] += f[3 * i + c];
          fmax = std::fmax(fmax, std::fabs(f[3 * i + c]));
        }
      EXPECT_LE(err, 1e-9 * scale) << "n=" << n << " dt=" << dt;
      for (double m : mom) EXPECT_LE(std::fabs(m), 64 * 2.2e-16 * fmax * s.count());
      EXPECT_LE(kinetic(s, vnew), kinetic(s, vstar)) << "n=" << n << " dt=" << dt;
      std::printf("cluster n=%.1f dt=%g: newton %d cg %d residual %.2e\n", n, dt, st.newton, st.cg,
                  st.residual);
    }
}

TEST(ImplicitSolve, SplitStepsOnlyTheSoftPairsExplicitly)
{
  // the 19-sphere cluster with face pairs (gaps near 0.1) and edge pairs (gaps near 0.56); at
  // dt = 1e-2 some pairs are too stiff for the explicit step (n = 1: 27 of 78), at 1e-3 none.
  // The split's solution: explicit pairs carry F at the last drift's speed and meet the rate
  // bound, coupled pairs carry F at the new velocities; without loads the step never raises the
  // kinetic energy.
  int mixed = 0;
  for (double n : {0.5, 1.0, 1.5})
    for (double dt : {1e-3, 1e-2})
      for (bool loaded : {true, false}) {
        Spheres s = squeeze_test::make_cluster(0.1, 1.0, n, 0.5, 7);
        s.form = octave_form(n);
        s.gapcut = 0.6;
        if (!loaded) std::fill(s.load.begin(), s.load.end(), 0.0);
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> U(-1, 1);
        for (auto &v : s.v) v = 0.1 * U(rng);
        ImplicitSettings set;
        set.tol = 1e-12;
        ImplicitStats st;
        std::vector<squeeze::ImplicitPair> pairs;
        const auto f = squeeze_test::implicit_forces(s, dt, set, &st, &pairs);
        ASSERT_TRUE(st.converged) << "residual " << st.residual;
        const int N = s.count();
        std::vector<double> vstar(s.v), vnew(s.v);
        for (int i = 0; i < N; i++)
          for (int c = 0; c < 3; c++) {
            vstar[3 * i + c] += dt * s.load[3 * i + c] / s.mass[i];
            vnew[3 * i + c] = vstar[3 * i + c] + dt * f[3 * i + c] / s.mass[i];
          }
        std::vector<double> spent(N, 0.0);    // explicit pairs' rates x dt per atom
        int coupled = 0;
        double err = 0, scale = 0;
        for (const auto &p : pairs) {
          double Vlast = 0, Vnew = 0;
          for (int c = 0; c < 3; c++) {
            Vlast -= (s.v[3 * p.i + c] - s.v[3 * p.j + c]) * p.e[c];
            Vnew -= (vnew[3 * p.i + c] - vnew[3 * p.j + c]) * p.e[c];
          }
          // the pair's power law at its frozen gap, typed out: A |V|^n, sign of V
          const double want_at = [&](double V) {
            return (V > 0 ? 1 : -1) * p.law.A * std::pow(std::fabs(V), n);
          }(p.coupled ? Vnew : Vlast);
          err = std::fmax(err, std::fabs(p.force - want_at));
          scale = std::fmax(scale, std::fabs(want_at));
          coupled += p.coupled;
          if (!p.coupled) {
            // the explicit rate, typed out: the larger of secant and slope (n times the secant
            // for n > 1) at the last drift's speed and at v*'s
            double Vstar = 0;
            for (int c = 0; c < 3; c++) Vstar -= (vstar[3 * p.i + c] - vstar[3 * p.j + c]) * p.e[c];
            const double rate = std::fmax(1.0, n) * p.law.A *
                std::fmax(std::pow(std::fabs(Vlast), n - 1), std::pow(std::fabs(Vstar), n - 1));
            spent[p.i] += rate * dt;
            spent[p.j] += rate * dt;
          }
        }
        EXPECT_LE(err, 1e-9 * scale) << "n=" << n << " dt=" << dt;
        // the bound: each atom's explicit pairs spend at most m / 2 (dt lambda_max <= 1)
        for (int i = 0; i < N; i++) EXPECT_LE(spent[i], 0.5 * s.mass[i] * (1 + 1e-12)) << i;
        EXPECT_DOUBLE_EQ(st.pairs, static_cast<double>(pairs.size()));
        EXPECT_DOUBLE_EQ(st.coupled_pairs, static_cast<double>(coupled));
        if (!loaded) EXPECT_LE(kinetic(s, vnew), kinetic(s, s.v)) << "n=" << n << " dt=" << dt;
        double mom[3] = {0, 0, 0}, fmax = 0;
        for (int i = 0; i < N; i++)
          for (int c = 0; c < 3; c++) {
            mom[c] += f[3 * i + c];
            fmax = std::fmax(fmax, std::fabs(f[3 * i + c]));
          }
        for (double m : mom) EXPECT_LE(std::fabs(m), 64 * 2.2e-16 * fmax * N);
        if (coupled > 0 && coupled < static_cast<int>(pairs.size())) ++mixed;
        if (n == 1.0 && dt == 1e-2) {
          EXPECT_GT(coupled, 0);
          EXPECT_LT(coupled, static_cast<int>(pairs.size()));
        }
        // against every pair coupled (printed: the explicit pairs' forces are those of the last
        // drift's speeds, backward Euler's of the new ones; ThreeSphereChainAgainstRK4 compares
        // the trajectories)
        set.stiff_only = false;
        const auto f_all = squeeze_test::implicit_forces(s, dt, set);
        double diff = 0, fscale = 0;
        for (int k = 0; k < 3 * N; k++) {
          diff = std::fmax(diff, std::fabs(f[k] - f_all[k]));
          fscale = std::fmax(fscale, std::fabs(f_all[k]));
        }
        std::printf("cluster n=%.1f dt=%g %s: %d of %zu pairs coupled, newton %d cg %d, forces "
                    "differ from all coupled by %.2e of %.3g\n",
                    n, dt, loaded ? "loaded" : "free", coupled, pairs.size(), st.newton, st.cg,
                    diff, fscale);
      }
  EXPECT_GT(mixed, 0);
}

TEST(ImplicitSolve, StartFromTheLastForcesKeepsTheStepAndTheSplit)
{
  // The stable mode starts Newton from the last step's pair forces, u = dt f / m. Whatever the
  // start, the step is the same to the tolerance, and the explicit pairs keep the last drift's
  // speed (the split reads u's last drift, not the start): their forces are the same bit for bit.
  // From the solution's own forces (solved to 1e-12) no Newton iteration is left at 1e-10; from
  // forces 1% off the solve takes fewer passes over the pairs than from the last drift.
  for (double n : {0.5, 1.0, 1.5}) {
    std::mt19937 rng(5);
    const Spheres s = moving_cluster(n, rng);
    std::uniform_real_distribution<double> U(-1, 1);
    const double dt = 1e-2;
    ImplicitSettings set;
    set.tol = 1e-12;
    ImplicitStats solved, cold, exact, near;
    const auto f = squeeze_test::implicit_forces(s, dt, set, &solved);
    ASSERT_TRUE(solved.converged);
    set.tol = 1e-10;
    std::vector<squeeze::ImplicitPair> pairs_cold, pairs_near;
    squeeze_test::implicit_forces(s, dt, set, &cold, &pairs_cold);
    const int N = s.count();
    std::vector<double> start(3 * N), start_near(3 * N);
    for (int i = 0; i < N; i++)
      for (int c = 0; c < 3; c++) {
        start[3 * i + c] = dt * f[3 * i + c] / s.mass[i];
        start_near[3 * i + c] = dt * f[3 * i + c] * (1.0 + 0.01 * U(rng)) / s.mass[i];
      }
    const auto f_exact = squeeze_test::implicit_forces(s, dt, set, &exact, nullptr, start.data());
    const auto f_near =
        squeeze_test::implicit_forces(s, dt, set, &near, &pairs_near, start_near.data());
    ASSERT_TRUE(cold.converged && exact.converged && near.converged);
    double fscale = 0, diff_exact = 0, diff_near = 0;
    for (int k = 0; k < 3 * N; k++) {
      fscale = std::fmax(fscale, std::fabs(f[k]));
      diff_exact = std::fmax(diff_exact, std::fabs(f_exact[k] - f[k]));
      diff_near = std::fmax(diff_near, std::fabs(f_near[k] - f[k]));
    }
    EXPECT_LE(diff_exact, 1e-8 * fscale) << "n=" << n;
    EXPECT_LE(diff_near, 1e-8 * fscale) << "n=" << n;
    int explicit_pairs = 0;
    ASSERT_EQ(pairs_near.size(), pairs_cold.size());
    for (std::size_t k = 0; k < pairs_cold.size(); k++) {
      EXPECT_EQ(pairs_near[k].coupled, pairs_cold[k].coupled) << k;
      if (pairs_cold[k].coupled) continue;
      ++explicit_pairs;
      EXPECT_EQ(pairs_near[k].force, pairs_cold[k].force) << k;
    }
    EXPECT_GT(explicit_pairs, 0) << "n=" << n;
    EXPECT_GT(cold.newton, 0);
    EXPECT_EQ(exact.newton, 0) << "n=" << n << " residual " << exact.residual;
    EXPECT_LT(near.passes, cold.passes) << "n=" << n;
    std::printf("cluster n=%.1f dt=%g: newton (passes) from the last drift %d (%d), from the "
                "forces %d, from 1%% off %d (%d)\n",
                n, dt, cold.newton, cold.passes, exact.newton, near.newton, near.passes);
  }
}

TEST(ImplicitSolve, FmaLoopsGiveTheSameStep)
{
  // The CPU fix runs the solver's passes compiled for AVX2 with FMA where the CPU has them
  // (SerialExecFma; elsewhere it is SerialExec). The two differ in rounding only: the same step
  // to the tolerance, the same Newton iterations within one, on clusters of several partners.
  std::printf("this CPU %s the FMA loops\n", host_has_fma() ? "runs" : "does not run");
  for (double n : {0.5, 1.0, 1.5}) {
    std::mt19937 rng(11);
    const Spheres s = moving_cluster(n, rng);
    ImplicitSettings set;
    set.tol = 1e-10;
    ImplicitStats plain, fma;
    const auto f_plain = squeeze_test::implicit_forces<SerialExec>(s, 1e-2, set, &plain);
    const auto f_fma = squeeze_test::implicit_forces<SerialExecFma>(s, 1e-2, set, &fma);
    ASSERT_TRUE(plain.converged && fma.converged) << "n=" << n;
    EXPECT_GT(plain.newton, 0) << "n=" << n;
    EXPECT_LE(std::abs(plain.newton - fma.newton), 1) << "n=" << n;
    double fscale = 0, diff = 0;
    for (std::size_t k = 0; k < f_plain.size(); k++) {
      fscale = std::fmax(fscale, std::fabs(f_plain[k]));
      diff = std::fmax(diff, std::fabs(f_fma[k] - f_plain[k]));
    }
    EXPECT_GT(fscale, 0.0);
    EXPECT_LE(diff, 1e-8 * fscale) << "n=" << n;
  }
}

TEST(ImplicitSolve, HeldSphereIsNotMovedAndGuardKeepsTheGap)
{
  // a sphere driven hard onto a held one at a huge step: held stays at rest (u = 0), the gap
  // guard keeps the gap above half the floor
  Spheres s = newtonian_row({0.05});
  s.held[0] = 1;
  s.load[3] = -1e3;
  s.v[3] = -5.0;
  ImplicitSettings set;
  ImplicitStats st;
  const double dt = 1.0;
  const auto f = squeeze_test::implicit_forces(s, dt, set, &st);
  EXPECT_TRUE(st.converged);
  EXPECT_EQ(st.guard_violations, 0);
  const double v1 = s.v[3] + dt * (s.load[3] + f[3]) / s.mass[1];
  const double gap_next = 0.05 + dt * v1;
  EXPECT_GE(gap_next, 0.5 * s.smin);
  EXPECT_LT(gap_next, 0.05);
  EXPECT_GE(v1, s.v[3] + dt * s.load[3] / s.mass[1]);    // only slowed down
}

TEST(ImplicitSolve, PinnedPairJoinsTheCoupledSolve)
{
  // A - B - C on a line, at rest: B-C (gap 0.012, floor 0.01) is stiff and coupled, A-B (gap
  // 0.05) is soft and explicit (its rate, near the Reynolds 3 pi R^2 / (2 s) = 24, is under each
  // atom's budget m / (2 dt) = 33), with force F(0) = 0. C is driven hard onto B: the coupled
  // step sends B into A faster than A-B's gap allows, so A-B is pinned and the step solved again
  // with both pairs coupled. That is then the step of stable_pairs all, solved without the
  // split (the guard is not binding at the solution, which is then unique): the same forces.
  // With a tenth of the load nothing is pinned, and the forces differ.
  Spheres s = newtonian_row({0.05, 0.012});
  s.load[6] = -2e3;
  const double dt = 0.008;
  ImplicitSettings set;
  set.tol = 1e-12;
  ImplicitStats st, st_all;
  std::vector<squeeze::ImplicitPair> pairs;
  const auto f = squeeze_test::implicit_forces(s, dt, set, &st, &pairs);
  ASSERT_EQ(pairs.size(), 2u);
  // the premise: A-B (pair 0) was explicit by the split and pinned by its gap guard
  EXPECT_EQ(pairs[0].pinned, 1);
  EXPECT_EQ(pairs[0].coupled, 1);
  EXPECT_TRUE(st.converged) << st.residual;
  EXPECT_EQ(st.guard_violations, 0);
  EXPECT_DOUBLE_EQ(st.coupled_pairs, 2.0);
  // every gap stays above half the floor; momentum
  std::vector<double> v1(9);
  for (int k = 0; k < 9; k++) v1[k] = s.v[k] + dt * (s.load[k] + f[k]) / s.mass[k / 3];
  EXPECT_GE(0.05 - dt * (v1[0] - v1[3]), 0.5 * s.smin);
  EXPECT_GE(0.012 - dt * (v1[3] - v1[6]), 0.5 * s.smin);
  EXPECT_LT(0.05 - dt * (v1[0] - v1[3]), 0.05 - 1e-3);    // B did move onto A
  EXPECT_NEAR(f[0] + f[3] + f[6], 0.0, 1e-9 * std::fabs(f[0]));
  set.stiff_only = false;
  const auto f_all = squeeze_test::implicit_forces(s, dt, set, &st_all);
  EXPECT_TRUE(st_all.converged);
  for (int k = 0; k < 9; k++) EXPECT_NEAR(f[k], f_all[k], 1e-8 * std::fabs(s.load[6])) << k;
}

TEST(ImplicitTrajectory, ThreeSphereChainAgainstRK4)
{
  // the chain: d = 1, density 1, gaps 0.1, K = 1, n = 1, unit loads on the end spheres
  // (here with random loads on top); the per-pair mode was 8% off at 0.1 tau, 80% at tau
  for (double n : {0.5, 1.0, 1.5}) {
    Spheres s = squeeze_test::make_chain(3, 0.1, 1.0, n, 0.3, 11);
    s.form = octave_form(n);
    const auto pairs = s.close_pairs(0.2);
    Spheres ref = s;
    const double T = 0.4;
    ref.advance(T, 0.05, 1e-3);
    const auto want = ref.gaps(pairs);
    double tau = 0;
    {
      std::vector<double> a;
      Spheres probe = ref;
      probe.accelerations(probe.x, probe.v, a, &tau);
    }
    for (double ratio : {0.1, 1.0, 10.0})
      for (bool stiff_only : {true, false}) {
        const double dt = ratio * tau;
        const long steps = std::lround(T / dt);
        ImplicitSettings set;
        set.stiff_only = stiff_only;
        squeeze_test::VerletImplicit run(s, T / steps, set);
        run.run(steps);
        const auto got = run.s.gaps(pairs);
        double err = 0;
        for (std::size_t k = 0; k < got.size(); k++)
          err = std::fmax(err, std::fabs(got[k] - want[k]));
        std::printf("chain3 n=%.1f dt/tau=%g (tau %.3g), %s: gap error %.2e (gaps %.4f %.4f)\n", n,
                    ratio, tau, stiff_only ? "stiff pairs coupled" : "all pairs coupled", err,
                    got[0], got[1]);
        EXPECT_TRUE(run.converged);
        EXPECT_LE(err, 0.02 * ratio + 1e-4) << "n=" << n << " dt/tau=" << ratio;
      }
  }
}

TEST(ImplicitTrajectory, ShearThinningClusterComesToRestConverged)
{
  // n = 0.5 without vreg: the damping A |V|^(n-1) of a pair grows without bound as it stops.
  // A 19-sphere cluster moving at random, with no other force, at 100 tau_min of its start: its
  // pairs' approach comes to rest (sliding, which normal lubrication does not resist, stays),
  // every solve converges (STOP_RATIO; without it 64 of 200 do not) and the kinetic energy of
  // the drift velocities never rises (without it, it does).
  Spheres s = squeeze_test::make_cluster(0.1, 1.0, 0.5, 0.5, 7);
  s.form = octave_form(0.5);
  std::fill(s.load.begin(), s.load.end(), 0.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (auto &v : s.v) v = 0.1 * U(rng);
  std::vector<double> a;
  double tau_min = 0;
  s.accelerations(s.x, s.v, a, &tau_min);
  ImplicitSettings set;    // the pair style's defaults: tol 1e-10, 50 Newton iterations
  squeeze_test::VerletImplicit run(s, 100 * tau_min, set);
  const double start = kinetic(run.s, run.s.v);
  double last = INFINITY, rises = 0;
  int unconverged = 0;
  for (int step = 0; step < 200; step++) {
    run.kick();
    const double e = kinetic(run.s, run.s.v);    // the drift's
    if (e > last) rises = std::fmax(rises, e / last);
    last = e;
    for (std::size_t q = 0; q < run.s.x.size(); q++) run.s.x[q] += run.dt * run.s.v[q];
    run.converged = true;
    run.f = run.forces();
    if (!run.converged) ++unconverged;
    run.kick();
  }
  EXPECT_EQ(unconverged, 0);
  EXPECT_EQ(rises, 0) << "largest rise of the kinetic energy in one step, x";
  EXPECT_LT(last, 0.2 * start);    // the approach dissipated
  std::printf("after 200 steps: kinetic energy %.3g of its start, %d solves: newton %.3g cg %.3g\n",
              last / start, run.solves, double(run.newton) / run.solves,
              double(run.cg) / run.solves);
}

TEST(ImplicitSolve, GaussSeidelDirectionSolvesTheNewtonSystem)
{
  // A stiff 19-sphere network (k dt / m up to about 1e3), one sphere held. The Newton direction
  // of the first iterate against a dense solve of the Newton matrix (assembled from the
  // solver's own products), and its CG iterations against block-Jacobi CG written out here on
  // that matrix: symmetric Gauss-Seidel must take clearly fewer.
  for (double n : {0.5, 1.0, 1.5}) {
    Spheres s = squeeze_test::make_cluster(0.02, 1.0, n, 0.5, 11);
    s.form = octave_form(n);
    s.held[3] = 1;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(-1, 1);
    for (auto &v : s.v) v = 0.1 * U(rng);
    s.v[9] = s.v[10] = s.v[11] = 0.0;
    squeeze_test::ImplicitInput in = squeeze_test::implicit_input(s, 0.1);
    const int N = s.count(), n3 = 3 * N;
    squeeze_test::SerialComm comm;
    ImplicitWorkspace<SerialExec> work;
    ImplicitSolver<SerialExec, squeeze_test::SerialComm> solver(
        in.pairs.data(), static_cast<int>(in.pairs.size()), N, N, in.mdt.data(), comm, work);
    // as solve() and solve_coupled() start
    solver.partition(in.u.data(), false);
    SerialExec::fit(work.g, n3);
    SerialExec::assign(work.p, n3, 0.0);
    SerialExec::fit(work.pair_value, in.pairs.size());
    solver.find_coupled_atoms(in.u.data());
    ASSERT_EQ(solver.nactive, static_cast<int>(in.pairs.size()));
    solver.gradient(in.u.data());
    const std::vector<double> g = work.g;
    const double eta = 1e-10;
    const int sgs = solver.newton_direction(eta, 1000);
    const std::vector<double> p = work.p;
    // the Newton matrix over the free degrees of freedom
    std::vector<int> free;
    for (int k = 0; k < n3; k++)
      if (in.mdt[k] != 0.0) free.push_back(k);
    const int F = static_cast<int>(free.size());
    std::vector<double> A(F * F), w(n3), out(n3), blocks_inv(F * F, 0.0);
    for (int b = 0; b < F; b++) {
      std::fill(w.begin(), w.end(), 0.0);
      w[free[b]] = 1.0;
      solver.product(w.data(), out.data());
      for (int a = 0; a < F; a++) A[a * F + b] = out[free[a]];
    }
    // dense solve of A x = -g by Gaussian elimination with partial pivoting
    std::vector<double> M(A), x(F);
    for (int a = 0; a < F; a++) x[a] = -g[free[a]];
    for (int c = 0; c < F; c++) {
      int piv = c;
      for (int r = c + 1; r < F; r++)
        if (std::fabs(M[r * F + c]) > std::fabs(M[piv * F + c])) piv = r;
      for (int k = 0; k < F; k++) std::swap(M[c * F + k], M[piv * F + k]);
      std::swap(x[c], x[piv]);
      for (int r = c + 1; r < F; r++) {
        const double f = M[r * F + c] / M[c * F + c];
        for (int k = c; k < F; k++) M[r * F + k] -= f * M[c * F + k];
        x[r] -= f * x[c];
      }
    }
    for (int c = F - 1; c >= 0; c--) {
      for (int k = c + 1; k < F; k++) x[c] -= M[c * F + k] * x[k];
      x[c] /= M[c * F + c];
    }
    double err = 0.0, scale = 0.0;
    for (int a = 0; a < F; a++) {
      err = std::fmax(err, std::fabs(p[free[a]] - x[a]));
      scale = std::fmax(scale, std::fabs(x[a]));
    }
    for (int k = 0; k < n3; k++)
      if (in.mdt[k] == 0.0) EXPECT_EQ(p[k], 0.0);
    EXPECT_LE(err, 1e-7 * scale) << "n=" << n;
    // block-Jacobi CG on A to the same relative residual: the blocks are each atom's 3x3 (its
    // free components), inverted densely
    std::vector<int> atom_of(F);
    for (int a = 0; a < F; a++) atom_of[a] = free[a] / 3;
    for (int a = 0; a < F;) {
      int e = a;
      while (e < F && atom_of[e] == atom_of[a]) ++e;
      const int m = e - a;
      std::vector<double> B(m * m), I(m * m, 0.0);
      for (int r = 0; r < m; r++) {
        I[r * m + r] = 1.0;
        for (int c = 0; c < m; c++) B[r * m + c] = A[(a + r) * F + a + c];
      }
      for (int c = 0; c < m; c++)    // Gauss-Jordan, SPD: no pivoting
        for (int r = 0; r < m; r++) {
          if (r == c) continue;
          const double f = B[r * m + c] / B[c * m + c];
          for (int k = 0; k < m; k++)
            B[r * m + k] -= f * B[c * m + k], I[r * m + k] -= f * I[c * m + k];
        }
      for (int r = 0; r < m; r++)
        for (int c = 0; c < m; c++) blocks_inv[(a + r) * F + a + c] = I[r * m + c] / B[r * m + r];
      a = e;
    }
    std::vector<double> r(F), z(F, 0.0), d(F), q(F);
    for (int a = 0; a < F; a++) r[a] = -g[free[a]];
    const auto precondition = [&]() {
      double rz = 0.0;
      for (int a = 0; a < F; a++) {
        z[a] = 0.0;
        for (int b = 0; b < F; b++) z[a] += blocks_inv[a * F + b] * r[b];
        rz += r[a] * z[a];
      }
      return rz;
    };
    double rz = precondition(), r0 = 0.0;
    for (int a = 0; a < F; a++) r0 += r[a] * r[a];
    r0 = std::sqrt(r0);
    d = z;
    int bj = 0;
    while (bj < 1000) {
      ++bj;
      double dq = 0.0;
      for (int a = 0; a < F; a++) {
        q[a] = 0.0;
        for (int b = 0; b < F; b++) q[a] += A[a * F + b] * d[b];
        dq += d[a] * q[a];
      }
      const double alpha = rz / dq;
      double rr = 0.0;
      for (int a = 0; a < F; a++) r[a] -= alpha * q[a], rr += r[a] * r[a];
      if (std::sqrt(rr) <= eta * r0) break;
      const double rz_new = precondition();
      for (int a = 0; a < F; a++) d[a] = z[a] + rz_new / rz * d[a];
      rz = rz_new;
    }
    EXPECT_LE(sgs, 0.8 * bj) << "n=" << n;
    std::printf("n=%.1f: %d pairs, CG iterations to %.0e: Gauss-Seidel %d, block Jacobi %d\n", n,
                solver.nactive, eta, sgs, bj);
  }
}
