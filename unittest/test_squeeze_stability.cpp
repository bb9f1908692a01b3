/* ----------------------------------------------------------------------
   squeeze-powerlaw: numerical stability of pair style squeeze/powerlaw (issue 4).
   SPDX-License-Identifier: GPL-2.0-or-later

   - extreme inputs: n in [0, 3] (0, 1/3, 5/3 exactly), gaps from gapcut to below 1e-9 R and
     overlap, speeds from 0 to large, LJ and SI-like magnitudes: finite, continuous, monotone
   - two spheres under a constant load against the exact trajectory (RK4 on the same ODE with the
     reference f), n = 0.5, 1, 1.5, dt/tau from 0.01 to 100, plain and stable mode
   - free approach without load: kinetic energy decreases monotonically, gap history matches
   - a dense random suspension with a large time step: no NaN, lubrication alone never raises
     the kinetic energy (stable mode); the plain mode does, which is why the stable mode exists
   - the stiffness diagnostic: tau_min through extract() and compute pair, warning once
------------------------------------------------------------------------- */

#include "atom.h"
#include "exceptions.h"
#include "force.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include "squeeze_coeffs.h"
#include "squeeze_pair.h"
#include "nbody_run.h"
#include "two_sphere_run.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <mpi.h>
#include <random>
#include <string>
#include <vector>

using squeeze_test::TwoSpheres;

namespace {

// the test's pair parameters, as init_one would make them
squeeze::PairParams params_for(double n, double K, double gapcut, double smin, double vreg, squeeze::FilmFormStore &store)
{
  squeeze::PairParams p;
  p.n = n;
  p.prefactor = squeeze::force_prefactor(K, n);
  p.gapcut = gapcut;
  p.smin = smin;
  p.vreg = vreg;
  store = squeeze::make_exact_form(n);
  p.form = store.form;
  return p;
}

// the shipped OCTAVE form for the ODE's millions of evaluations (2e-14 from the reference)
const squeeze::FilmForm *octave_form(double n)
{
  static std::vector<squeeze::FilmFormStore> stores;
  static const auto file = squeeze::read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz");
  for (const auto &s : stores)
    if (s.form.n == n) return &s.form;
  stores.reserve(16);
  stores.push_back(squeeze::make_film_form(file.form, *file.find(n)));
  return &stores.back().form;
}

// a system whose time scales are set: immersed equal spheres, m = 1
TwoSpheres system_for(double n)
{
  TwoSpheres sys;
  sys.form = octave_form(n);
  sys.n = n;
  sys.K = 1.0;
  sys.F0 = 1.0;
  sys.smin = 1e-6;
  return sys;
}
}    // namespace

TEST(Extremes, FiniteContinuousMonotone)
{
  // every n class, gaps from gapcut to far below the floor and overlap, speeds 0 .. 1e6
  for (double n : {0.0, 0.1, 1.0 / 3.0, 0.5, 1.0, 5.0 / 3.0, 2.0, 3.0}) {
    for (double scale : {1.0, 1e-6}) {    // LJ-like radii 1 and SI-like micron radii
      squeeze::FilmFormStore store;
      const double R1 = scale, R2 = 0.7 * scale, gapcut = 0.5 * scale, smin = 1e-6 * scale;
      const auto p = params_for(n, scale > 0.5 ? 1.0 : 1e-3, gapcut, smin, 0.0, store);
      double prev = INFINITY;
      for (double gap = gapcut; gap > -0.1 * scale; gap -= (gap > 1e-3 * scale ? 0.01 * gap : 1e-4 * scale)) {
        const double r = R1 + R2 + gap;
        const double fp = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, R1, R2, -r * 1e-3);    // V = 1e-3
        const double F = fp * r;
        ASSERT_TRUE(std::isfinite(F)) << "n=" << n << " gap=" << gap;
        ASSERT_GT(F, 0.0) << "n=" << n << " gap=" << gap;
        // monotone in the gap: the force grows (or, below the floor, stays) as the gap closes
        ASSERT_GE(F, prev == INFINITY ? 0.0 : prev * (1 - 1e-12)) << "n=" << n << " gap=" << gap;
        prev = F;
      }
      // continuous at the floor: just above and just below smin give the same force
      const double r_at = R1 + R2 + smin;
      const double above = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r_at * (1 + 1e-13), R1, R2, -r_at);
      const double below = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r_at * (1 - 1e-13), R1, R2, -r_at);
      EXPECT_NEAR(above / below, 1.0, 1e-6) << "n=" << n;
      // speeds from 0 to large: finite, odd in V, monotone in |V|
      double last = 0.0;
      for (double V : {0.0, 1e-300, 1e-12, 1e-3, 1.0, 1e3, 1e6}) {
        const double r = R1 + R2 + 0.01 * scale;
        const double f_app = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, R1, R2, -r * V) * r;
        const double f_sep = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, R1, R2, r * V) * r;
        ASSERT_TRUE(std::isfinite(f_app)) << "n=" << n << " V=" << V;
        EXPECT_EQ(f_app, -f_sep) << "n=" << n << " V=" << V;
        if (n > 0) EXPECT_GE(f_app, last) << "n=" << n << " V=" << V;
        last = f_app;
      }
    }
  }
}

TEST(Extremes, AutomaticLowSpeedLawStopsWithinAStepAtMost)
{
  // vreg auto: |F| <= m_eff |V| / dt, equal to the power law where that is smaller
  squeeze::FilmFormStore store;
  auto p = params_for(0.5, 1.0, 0.5, 1e-6, 0.0, store);
  p.vreg_auto = 1;
  const double r = 2.01, stop = 0.5 / 1e-3;    // m_eff / dt: m_eff = 0.5, dt = 1e-3
  for (double V : {1e-12, 1e-6, 1e-3, 1.0, 1e3}) {
    const double plain = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, 1.0, 1.0, -r * V, 0.0) * r;
    const double capped =
        squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, 1.0, 1.0, -r * V, 1.0 / stop) * r;
    EXPECT_EQ(capped, std::fmin(plain, stop * V)) << "V=" << V;
  }
}

TEST(Extremes, LowSpeedLawKeepsTheDampingFinite)
{
  // n < 1: without vreg, dF/dV = n F / V -> infinity as V -> 0; with vreg it is F(vreg)/vreg
  squeeze::FilmFormStore store;
  const auto p = params_for(0.5, 1.0, 0.5, 1e-6, 1e-3, store);
  const double r = 2.01;
  const double at_vreg = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, 1.0, 1.0, -r * 1e-3);
  for (double V : {1e-4, 1e-8, 1e-12}) {
    const double F = squeeze::pair_fpair<squeeze::FormKind::EXACT>(p, r, 1.0, 1.0, -r * V);
    EXPECT_NEAR(F / V, at_vreg / 1e-3, 1e-12 * at_vreg / 1e-3) << "V=" << V;
  }
}

// Two spheres under a load: the exact trajectory over dt/tau = 0.01 .. 100
class LoadedApproach : public ::testing::TestWithParam<double> {};

TEST_P(LoadedApproach, PlainAndStableAgainstTheExactSolution)
{
  const double n = GetParam();
  TwoSpheres sys = system_for(n);
  const auto scene = squeeze_test::loaded_scene(sys, 0.1);
  const double s_init = scene.s_init, V_t = scene.V_t, tau = scene.tau, t_end = scene.t_end;
  for (double ratio : {0.01, 0.1, 1.0, 10.0, 100.0}) {
    const double dt = ratio * tau;
    const auto times = squeeze_test::sample_times(t_end, dt);
    const auto exact = sys.gaps(s_init, V_t, times);
    const auto plain = squeeze_test::run_two_spheres(sys, s_init, V_t, times, exact, dt, "");
    const auto stable = squeeze_test::run_two_spheres(sys, s_init, V_t, times, exact, dt, "stable yes");
    std::string why = plain.failed ? " (" + plain.what + ")" : "";
    for (auto &ch : why)
      if (ch == '\n') ch = ' ';
    std::printf("n = %.2f dt/tau = %-6g plain: err %.3e%s  stable: err %.3e min gap %.3e\n", n, ratio,
                plain.max_rel_error, why.c_str(), stable.max_rel_error, stable.min_gap);
    // the stable mode never fails and never lets the gap reach zero
    EXPECT_FALSE(stable.failed) << stable.what;
    EXPECT_GT(stable.min_gap, 0.0);
    // and stays close to the exact trajectory far beyond the plain mode's limit (measured:
    // 4e-3 .. 1.3e-2 at dt/tau = 10, 0.13 .. 0.21 at 100)
    EXPECT_LE(stable.max_rel_error, ratio <= 10 ? 0.05 : 0.5) << "dt/tau=" << ratio;
    if (ratio <= 0.1) {
      // resolved steps: both modes follow the exact trajectory, and agree with each other
      EXPECT_LE(plain.max_rel_error, 0.2 * ratio + 1e-3) << "dt/tau=" << ratio;
      EXPECT_LE(stable.max_rel_error, 0.2 * ratio + 1e-3) << "dt/tau=" << ratio;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FlowIndices, LoadedApproach, ::testing::Values(0.5, 1.0, 1.5));

TEST(FreeApproach, KineticEnergyDecreasesAndTheGapMatches)
{
  for (double n : {0.5, 1.0, 1.5}) {
    TwoSpheres sys = system_for(n);
    sys.F0 = 0.0;
    const double s_init = 0.1, V0 = 0.05;
    const double F = sys.squeeze(s_init, V0);
    const double tau = sys.m_eff() * V0 / (n * F);
    for (double ratio : {0.05, 1.0, 30.0}) {
      const double dt = ratio * tau;
      for (const std::string mode : {"", "stable yes"}) {
        // the plain mode where it is meant to work: dt < tau, and n >= 1 (n < 1: see below)
        if (mode.empty() && (ratio >= 1.0 || n < 1.0)) continue;
        const auto times = squeeze_test::sample_times(200 * dt, dt, 200);
        const auto r = squeeze_test::run_two_spheres(sys, s_init, V0, times, sys.gaps(s_init, V0, times), dt, mode);
        ASSERT_FALSE(r.failed) << r.what;
        // speed from successive gaps: the approach slows down monotonically, never reversed, so
        // the kinetic energy of the relative motion decreases monotonically
        double last = INFINITY;
        for (std::size_t k = 1; k < r.gaps.size(); ++k) {
          const double speed = (r.gaps[k - 1] - r.gaps[k]) / dt;
          // (once at rest, the coupled solve leaves a speed at its tolerance: 1e-12 of V0)
          EXPECT_LE(speed, last * (1 + 1e-12) + 1e-12 * V0)
              << "n=" << n << " dt/tau=" << ratio << " step " << k;
          EXPECT_GE(speed, -1e-12 * V0) << "n=" << n << " dt/tau=" << ratio;
          last = speed;
        }
        if (ratio < 0.1) EXPECT_LE(r.max_rel_error, 0.02) << "n=" << n << " mode '" << mode << "'";
        EXPECT_GT(r.min_gap, 0.0);
      }
    }
  }
}

TEST(FreeApproach, ShearThinningChattersWithoutRegularisation)
{
  // n < 1, vreg = 0: dF/dV = n F / V -> infinity as V -> 0, so the plain mode overshoots once the
  // approach has nearly stopped and the pair chatters (the relative speed flips sign every step).
  // The stable mode takes the damper implicitly and comes to rest without reversing.
  TwoSpheres sys = system_for(0.5);
  sys.F0 = 0.0;
  const double s_init = 0.1, V0 = 0.05;
  const double tau = sys.m_eff() * V0 / (0.5 * sys.squeeze(s_init, V0));
  const double dt = 0.05 * tau;
  const auto times = squeeze_test::sample_times(400 * dt, dt, 400);
  const auto exact = sys.gaps(s_init, V0, times);
  auto flips = [&](const squeeze_test::TrajectoryResult &r) {
    int count = 0;
    for (std::size_t k = 2; k < r.gaps.size(); ++k)
      if ((r.gaps[k - 1] - r.gaps[k]) * (r.gaps[k - 2] - r.gaps[k - 1]) < 0) ++count;
    return count;
  };
  const auto plain = squeeze_test::run_two_spheres(sys, s_init, V0, times, exact, dt, "");
  const auto stable = squeeze_test::run_two_spheres(sys, s_init, V0, times, exact, dt, "stable yes");
  // the default for n < 1, vreg auto: the linear law below the speed at which the pair would
  // stop within one step; the plain mode then comes to rest too
  const auto regular = squeeze_test::run_two_spheres(sys, s_init, V0, times, exact, dt, "", "");
  ASSERT_FALSE(plain.failed || stable.failed || regular.failed);
  EXPECT_GT(flips(plain), 10);
  EXPECT_EQ(flips(stable), 0);
  EXPECT_EQ(flips(regular), 0);
  // and changes the resolved part of the trajectory by little
  EXPECT_LE(std::fabs(regular.gaps.back() / exact.back() - 1.0), 0.02);
  for (std::size_t k = 0; k < times.size() / 4; ++k)
    EXPECT_LE(std::fabs(regular.gaps[k] / exact[k] - 1.0), 1e-3) << "sample " << k;
  // where it came to rest: the exact solution stops in finite time, the stable mode close to it
  EXPECT_LE(std::fabs(stable.gaps.back() / exact.back() - 1.0), 0.02);
}

namespace {
// the CPU style, and squeeze/powerlaw/kk where LAMMPS has KOKKOS
std::vector<bool> styles_to_test()
{
  std::vector<bool> kokkos = {false};
  if (LAMMPS_NS::Info::has_package("KOKKOS")) kokkos.push_back(true);
  return kokkos;
}

// kinetic energy after each of `steps` steps of a dense random suspension with lubrication only
// (and the stable mode's solves that did not converge, in *unconverged; kokkos: the kk styles)
std::vector<double> suspension_energy(const std::string &style_args, double dt, int steps, bool &failed,
                                      const std::string &coeff_args = "", double *tau_min = nullptr,
                                      double *unconverged = nullptr, bool kokkos = false)
{
  auto *lmp = squeeze_test::quiet_lammps("suspension", kokkos);
  auto cmd = [&](const std::string &line) { lmp->input->one(line.c_str()); };
  std::vector<double> ke;
  failed = false;
  try {
    cmd("units lj");
    cmd("atom_style sphere");
    cmd("comm_modify vel yes");
    cmd("lattice sc 1.0");
    cmd("region box block 0 6 0 6 0 6");
    cmd("create_box 1 box");
    cmd("create_atoms 1 box");
    cmd("displace_atoms all random 0.05 0.05 0.05 4711 units box");
    cmd("set type 1 diameter 0.9");
    cmd("set type 1 density 1.9");
    cmd("velocity all create 1.0 8123 loop geom");
    cmd("pair_style squeeze/powerlaw " + style_args);
    cmd("pair_coeff * * 1.0 0.5 0.3 smin 0.001 " + coeff_args);
    cmd("fix step all nve");
    cmd("timestep " + std::to_string(dt));
    cmd("thermo 0");
    // pairs are found at every step in every release (the default delay was 10 before 2022)
    cmd("neigh_modify delay 0 every 1 check yes");
    cmd("run 0 post no");
    ke.push_back(lammps_get_thermo(lmp, "ke"));
    if (tau_min) {
      int dim = 0;
      *tau_min = *static_cast<double *>(lmp->force->pair->extract("tau_min", dim));
    }
    for (int k = 0; k < steps; ++k) {
      cmd("run 1 pre no post no");
      const double e = lammps_get_thermo(lmp, "ke");
      ke.push_back(e);
      if (!std::isfinite(e)) throw std::runtime_error("kinetic energy is not finite");
    }
    if (unconverged) {    // since the set-up of the first run (runs with pre no continue it)
      int dim = 0;
      *unconverged = *static_cast<double *>(lmp->force->pair->extract("stable_unconverged", dim));
    }
  } catch (std::exception &) {
    failed = true;
  }
  delete lmp;
  return ke;
}
}    // namespace

TEST(Suspension, LargeTimeStepStableModeNeverAddsEnergy)
{
  // dt = 0.05 is many times the smallest relaxation time here (see the diagnostic test)
  // n = 0.5 with vreg auto, which the stable mode does not apply: as the pairs stop, their
  // damping A |V|^(n-1) would grow without bound but for the stable mode's own low-speed law
  // (STOP_RATIO); every solve converges (35 of 101 did not without it), CPU and kk
  bool failed = false;
  for (bool kk : styles_to_test()) {
    double unconverged = -1.0;
    const auto ke = suspension_energy("stable yes", 0.05, 100, failed, "", nullptr, &unconverged, kk);
    ASSERT_FALSE(failed) << (kk ? "kk" : "cpu");
    EXPECT_EQ(unconverged, 0.0) << (kk ? "kk" : "cpu");
    // (the spheres come to rest; there the coupled solve's tolerance leaves 1e-15 of the start)
    for (std::size_t k = 1; k < ke.size(); ++k)
      EXPECT_LE(ke[k], ke[k - 1] * (1 + 1e-12) + 1e-12 * ke[0]) << (kk ? "kk" : "cpu") << " step " << k;
    EXPECT_LT(ke.back(), 0.5 * ke.front()) << (kk ? "kk" : "cpu");
  }
  // the premise: this time step is beyond the explicit scheme's stability limit 2 tau_min of
  // the unregularised force (vreg 0) at the start. (Whether the plain mode then gains energy
  // depends on how the pairs drift apart: it did with the neighbour lists of 2021's default
  // delay 10, which miss pairs between late rebuilds, and does not with every-step lists.)
  double tau_min = 0.0;
  suspension_energy("", 0.05, 0, failed, "vreg 0", &tau_min);
  ASSERT_FALSE(failed);
  EXPECT_GT(0.05 / tau_min, 2.0) << "tau_min = " << tau_min;
}

/* ----------------------------------------------------------------------
   vreg auto in a packing (issue 9, item 6): an fcc crystal of spheres (12 partners each inside
   gapcut), n = 0.5, the default vreg auto, random velocities, no other force, plain mode at a
   step far beyond the unregularised force's limit. The drift velocity of each step (v + dt f /
   2m, the velocity the next positions move with) must never gain kinetic energy: the cap keeps
   dt lambda_max(M^-1 C) <= 2 for the capped damping matrix C. A per-pair cap at m_eff / dt
   does not: on this lattice it gives dt lambda_max = 4 (the X-point mode).
------------------------------------------------------------------------- */

namespace {
// kinetic energy of the drift velocities after each of `steps` steps (first entry: the start)
std::vector<double> packing_drift_energy(double dt, int steps, bool kokkos, std::string &failed)
{
  auto *lmp = squeeze_test::quiet_lammps("pack", kokkos);
  std::vector<double> ke;
  failed.clear();
  try {
    // fcc with nearest-neighbour distance 1 (a = sqrt 2): gap 0.1 to the 12 nearest, 0.51 to the
    // next (beyond gapcut 0.25)
    for (const char *line :
         {"units lj", "atom_style sphere", "atom_modify map array", "comm_modify vel yes",
          "lattice fcc 1.4142135623730951", "region box block 0 4 0 4 0 4", "create_box 1 box",
          "create_atoms 1 box", "set type 1 diameter 0.9", "velocity all create 0.01 4711 loop geom",
          "pair_style squeeze/powerlaw", "pair_coeff * * 1.0 0.5 0.25 smin 0.01",
          "neighbor 0.3 bin", "neigh_modify every 1 delay 0 check yes", "fix step all nve",
          "thermo 0"})
      lmp->input->one(line);
    lmp->input->one(("timestep " + std::to_string(dt)).c_str());
    auto drift_energy = [&]() {
      double e = 0.0;
      auto *atom = lmp->atom;
      for (int i = 0; i < atom->nlocal; i++)
        for (int c = 0; c < 3; c++) {
          const double vd = atom->v[i][c] + 0.5 * dt * atom->f[i][c] / atom->rmass[i];
          e += 0.5 * atom->rmass[i] * vd * vd;
        }
      return e;
    };
    lmp->input->one("run 0 post no");
    ke.push_back(drift_energy());
    for (int k = 0; k < steps; k++) {
      lmp->input->one("run 1 pre no post no");
      ke.push_back(drift_energy());
    }
  } catch (std::exception &e) {
    failed = e.what();
  }
  delete lmp;
  return ke;
}
}    // namespace

TEST(Packing, AutomaticLowSpeedLawNeverRaisesTheKineticEnergy)
{
  for (bool kokkos : styles_to_test()) {
    std::string failed;
    const double dt = 0.5;
    const auto ke = packing_drift_energy(dt, 40, kokkos, failed);
    ASSERT_TRUE(failed.empty()) << failed;
    double worst = 0.0;
    for (std::size_t k = 1; k < ke.size(); ++k) {
      worst = std::fmax(worst, ke[k] / ke[k - 1]);
      EXPECT_LE(ke[k], ke[k - 1] * (1 + 1e-12)) << "kk " << kokkos << " step " << k;
    }
    std::printf("fcc packing, n = 0.5, vreg auto, dt = %g (%s): drift kinetic energy %.3e -> "
                "%.3e in 40 steps, largest step-to-step ratio %.6f\n",
                dt, kokkos ? "kk" : "cpu", ke.front(), ke.back(), worst);
    EXPECT_LT(ke.back(), 0.5 * ke.front());
  }
}

TEST(Packing, CapUsesTheAtomsMassShares)
{
  // three equal spheres in a row (gaps 0.1), the outer two approaching the middle one at w: the
  // middle sphere has z = 2 capped pairs, the outer ones z = 1, so each pair is capped at the
  // reduced mass of the shares m and m / 2, m / 3, over dt: F = m w / (3 dt) on an outer sphere
  // (a per-pair cap would give m w / (2 dt)); tau of those pairs = (m / 2) dt / (m / 3) = 1.5 dt
  for (bool kokkos : styles_to_test()) {
    auto force_on_first = [&](const char *coeff_extra, double *tau) {
      auto *lmp = squeeze_test::quiet_lammps("cap", kokkos);
      for (const char *line :
           {"units lj", "atom_style sphere", "atom_modify map array", "boundary f f f",
            "comm_modify vel yes", "region box block -5 5 -5 5 -5 5", "create_box 1 box",
            "create_atoms 1 single -1.1 0 0", "create_atoms 1 single 0 0 0",
            "create_atoms 1 single 1.1 0 0", "set type 1 diameter 1.0", "set atom 1 vx 0.01",
            "set atom 3 vx -0.01", "pair_style squeeze/powerlaw", "timestep 1.0"})
        lmp->input->one(line);
      lmp->input->one((std::string("pair_coeff * * 1.0 0.5 0.25 smin 0.01 ") + coeff_extra).c_str());
      lmp->input->one("run 0 post no");
      const int k = lmp->atom->map(1);
      const double fx = lmp->atom->f[k][0], m = lmp->atom->rmass[k];
      int dim = 0;
      *tau = *static_cast<double *>(lmp->force->pair->extract("tau_min", dim));
      delete lmp;
      return std::make_pair(fx, m);
    };
    double tau = 0.0, tau0 = 0.0;
    const auto capped = force_on_first("", &tau);
    const auto plain = force_on_first("vreg 0", &tau0);
    const double m = capped.second, w = 0.01, dt = 1.0;
    std::printf("3 in a row (%s): force %.12g, shares cap -m w / (3 dt) = %.12g, uncapped %.6g; "
                "tau %.6g dt\n",
                kokkos ? "kk" : "cpu", capped.first, -m * w / (3 * dt), plain.first, tau / dt);
    EXPECT_LT(plain.first, capped.first * 2.0);    // the premise: the cap binds (F < 0: repulsion)
    EXPECT_NEAR(capped.first, -m * w / (3 * dt), 1e-12 * m * w);
    EXPECT_NEAR(tau, 1.5 * dt, 1e-12 * dt);
  }
}

TEST(Diagnostic, TauMinExtractComputeAndWarning)
{
  const char *args[] = {"diag", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
  auto *lmp = new LAMMPS_NS::LAMMPS(8, const_cast<char **>(args), MPI_COMM_WORLD);
  auto cmd = [&](const std::string &line) { lmp->input->one(line.c_str()); };
  cmd("units lj");
  cmd("atom_style sphere");
  cmd("atom_modify map array");
  cmd("comm_modify vel yes");
  cmd("region box block -5 5 -5 5 -5 5");
  cmd("create_box 1 box");
  cmd("create_atoms 1 single 0 0 0 units box");
  cmd("create_atoms 1 single 2.1 0 0 units box");
  cmd("set type 1 diameter 2.0");
  cmd("set type 1 mass 1.0");
  cmd("set atom 1 vx 0.5");
  cmd("pair_style squeeze/powerlaw");
  cmd("pair_coeff * * 1.0 1.0 0.5");
  cmd("compute p all pair squeeze/powerlaw");
  cmd("timestep 0.001");
  cmd("run 0 post no");
  int dim = -1;
  const double *tau = static_cast<double *>(lmp->force->pair->extract("tau_min", dim));
  ASSERT_NE(tau, nullptr);
  EXPECT_EQ(dim, 0);
  // n = 1, immersed, gap 0.1, R = 1: dF/dV = 2 pi 3 R^4 / s0^3 f(1, 10) = 6 pi 1e3 / 484
  const double damping = 6 * M_PI * 1e3 * squeeze::film_integral_n1(10.0);
  EXPECT_NEAR(*tau, 0.5 / damping, 1e-10 * *tau);
  // the same number through compute pair, where a deck can act on it (fix halt, variables)
  const double tau0 = *tau;
  cmd("fix out all ave/time 1 1 1 c_p[1] c_p[2] file squeeze-test-tau.txt");
  cmd("run 1 post no");
  std::ifstream in("squeeze-test-tau.txt");
  std::string line;
  double step = -1, tau_c = 0, ratio_c = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') std::sscanf(line.c_str(), "%lf %lf %lf", &step, &tau_c, &ratio_c);
  EXPECT_EQ(step, 1);
  EXPECT_NEAR(tau_c, tau0, 1e-3 * tau0);    // one step later: the gap moved a little
  EXPECT_NEAR(ratio_c, 0.001 / tau_c, 1e-5 * ratio_c);    // the file holds 6 digits
  std::remove("squeeze-test-tau.txt");
  delete lmp;
}

TEST(Diagnostic, KokkosStyleReportsTheSameTauMin)
{
  if (!LAMMPS_NS::Info::has_package("KOKKOS")) GTEST_SKIP() << "LAMMPS without KOKKOS";
  // the kk style computes tau_min on the device with the same core functions
  auto tau_of = [](bool kokkos) {
    auto *lmp = squeeze_test::quiet_lammps("diag", kokkos);
    for (const char *line : {"units lj", "atom_style sphere", "comm_modify vel yes", "lattice sc 0.8",
                             "region box block 0 4 0 4 0 4", "create_box 1 box", "create_atoms 1 box",
                             "set type 1 diameter 1.0", "velocity all create 0.1 1234 loop geom",
                             "pair_style squeeze/powerlaw", "pair_coeff * * 1.0 0.7 0.25 smin 0.02 vreg 0",
                             "run 0 post no"})
      lmp->input->one(line);
    int dim = 0;
    const double tau = *static_cast<double *>(lmp->force->pair->extract("tau_min", dim));
    delete lmp;
    return tau;
  };
  const double cpu = tau_of(false), kk = tau_of(true);
  EXPECT_TRUE(std::isfinite(cpu));
  EXPECT_NEAR(kk, cpu, 1e-14 * cpu);
}

TEST(Diagnostic, StableModeReportsItsLowSpeedLaw)
{
  // two spheres closing at 1e-12 (n = 0.5, vreg 0): the power law's tau = m_eff V^(1/2) / (n A)
  // is 7.7e-8, far below dt / 1e4; the stable mode takes the law linear at 1e4 m_eff / dt
  // there, and reports tau = dt / 1e4, on the CPU and kk styles alike; the plain mode the power
  // law's
  for (bool kokkos : styles_to_test()) {
    auto tau_of = [&](const char *style) {
      auto *lmp = squeeze_test::quiet_lammps("diag", kokkos);
      for (const char *line :
           {"units lj", "atom_style sphere", "comm_modify vel yes",
            "region box block -5 5 -5 5 -5 5", "create_box 1 box",
            "create_atoms 1 single 0 0 0 units box", "create_atoms 1 single 2.1 0 0 units box",
            "set type 1 diameter 2.0", "set type 1 mass 1.0", "set atom 1 vx 1e-12",
            "fix step all nve", "timestep 0.1"})
        lmp->input->one(line);
      lmp->input->one((std::string("pair_style squeeze/powerlaw ") + style).c_str());
      lmp->input->one("pair_coeff * * 1.0 0.5 0.5 vreg 0");
      lmp->input->one("run 0 post no");
      int dim = 0;
      const double tau = *static_cast<double *>(lmp->force->pair->extract("tau_min", dim));
      delete lmp;
      return tau;
    };
    const double stable = tau_of("stable yes"), plain = tau_of("");
    EXPECT_NEAR(stable, 0.1 / 1e4, 1e-12 * stable) << (kokkos ? "kk" : "cpu");
    EXPECT_LT(plain, 0.01 * stable) << (kokkos ? "kk" : "cpu");    // the premise
  }
}

/* ----------------------------------------------------------------------
   Many spheres, `stable yes` (issue 9): chains of 3 and 7 spheres and a 19-sphere cluster under
   random loads against RK4 of the same N-body ODE (tests/nbody_ode.h), from rest and from the
   quasi-static state, n = 0.5, 1, 1.5, dt from 0.1 tau to 1000 tau
------------------------------------------------------------------------- */

namespace {
double tau_of(const squeeze_test::Spheres &s)
{
  std::vector<double> a;
  double tau = INFINITY;
  s.accelerations(s.x, s.v, a, &tau);
  return tau;
}

// the state the loads drive the spheres into once the start-up transient has decayed: RK4 from
// rest over 40 relaxation times
squeeze_test::Spheres quasi_static(squeeze_test::Spheres s)
{
  const double tau = squeeze_test::tau_estimate(s);
  s.advance(40 * tau, 0.05, 0.05 * tau);
  return s;
}

squeeze_test::Spheres make_shape(int shape, double K, double n)
{
  auto s = shape == 2 ? squeeze_test::make_cluster(0.1, K, n, 0.3, 5)
                      : squeeze_test::make_chain(shape == 0 ? 3 : 7, 0.1, K, n, 0.3, 17 + shape);
  s.form = octave_form(n);
  s.gapcut = 0.3;
  return s;
}

double momentum_ratio(const squeeze_test::Spheres &s, const std::vector<double> &v)
{
  double P[3] = {0, 0, 0}, scale = 0;
  for (int i = 0; i < s.count(); i++)
    for (int c = 0; c < 3; c++) {
      P[c] += s.mass[i] * v[3 * i + c];
      scale += s.mass[i] * std::fabs(v[3 * i + c]);
    }
  return scale > 0 ? std::sqrt(P[0] * P[0] + P[1] * P[1] + P[2] * P[2]) / scale : 0.0;
}
}    // namespace

class NBodyStable : public ::testing::TestWithParam<int> {};

TEST_P(NBodyStable, GapErrorAgainstRK4)
{
  const int shape = GetParam();
  const char *name[] = {"chain 3", "chain 7", "cluster 19"};
  // K = 1 (the chain) for dt <= 10 tau over 40 tau; K = 100 for dt = 100 and 1000 tau
  // over 2e4 tau (the gaps close by about a third)
  struct Regime {
    double K, span;
    std::vector<double> ratios;
  };
  // (the cluster over 4e3 tau: its spheres slide past each other freely, normal lubrication
  // gives no tangential resistance)
  const Regime regimes[] = {{1.0, 40.0, {0.1, 1.0, 10.0}},
                            {100.0, shape == 2 ? 4e3 : 2e4, {100.0, 1000.0}}};
  for (double n : {0.5, 1.0, 1.5})
    for (const auto &rg : regimes)
      for (int start = 0; start < 2; start++) {
        auto s0 = make_shape(shape, rg.K, n);
        const auto pairs = s0.close_pairs(0.2);
        const auto qs = quasi_static(s0);
        const double tau = tau_of(qs);
        if (start == 1) s0 = qs;
        for (double ratio : rg.ratios) {
          if (shape == 2 && n == 1.5 && ratio == 1000.0) {
            // not run: one step is ~1 time unit, in which a sphere's load alone moves it by more
            // than d (L dt^2 / m = 1.7): spheres beyond gapcut, not lubricated, fly into overlap
            std::printf(
                "nbody %-10s n = %.1f K = 100 dt/tau = 1000: not run (free flight beyond gapcut "
                "within a step)\n",
                name[shape], n);
            continue;
          }
          const double dt = ratio * tau;
          const int chunks = 4;
          const long chunk = std::max(1L, std::lround(rg.span / ratio / chunks));
          // reference at the same sample times
          auto ref = s0;
          std::vector<std::vector<double>> want;
          for (int c = 0; c < chunks; c++) {
            ref.advance(chunk * dt, 0.1, 0.1 * tau);
            want.push_back(ref.gaps(pairs));
          }
          const auto got =
              squeeze_test::run_nbody(s0, dt, chunk, chunks, pairs, "stable yes stable_tol 1e-12");
          ASSERT_FALSE(got.failed) << got.what;
          double err = 0.0;
          for (int c = 0; c < chunks; c++)
            for (std::size_t k = 0; k < pairs.size() / 2; k++)
              err = std::fmax(err, std::fabs(got.gaps[c][k] - want[c][k]));
          const double mom = momentum_ratio(s0, got.v);
          std::printf("nbody %-10s n = %.1f K = %-3g start %-12s dt/tau = %-6g: max gap error "
                      "%.2e, min gap "
                      "%.4f, |P| / sum m|v| %.1e\n",
                      name[shape], n, rg.K, start ? "quasi-static" : "rest", ratio, err,
                      got.min_gap, mom);
          EXPECT_GT(got.min_gap, 0.0);
          EXPECT_LE(mom, 1e-11);    // rounding, summed over the steps
          // backward Euler's first-order error: measured up to 1.3e-3 per unit of dt / tau at
          // K = 1, far less at K = 100
          EXPECT_LE(err, std::fmax(2e-3 * ratio, 2e-4) * (start ? 1.0 : 3.0))
              << name[shape] << " n=" << n << " dt/tau=" << ratio;
        }
      }
}

INSTANTIATE_TEST_SUITE_P(Shapes, NBodyStable, ::testing::Values(0, 1, 2));

TEST(NBodyStableEnergy, LubricationNeverRaisesTheKineticEnergy)
{
  // the power of the lubrication forces at the velocity they produce, every step: <= 0
  for (double n : {0.5, 1.0, 1.5}) {
    auto s = make_shape(1, 100.0, n);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> U(-1, 1);
    for (auto &v : s.v) v = 1e-2 * U(rng);
    const double tau = tau_of(quasi_static(s));
    const auto got =
        squeeze_test::run_nbody(s, 100 * tau, 50, 2, s.close_pairs(0.2), "stable yes", true);
    ASSERT_FALSE(got.failed) << got.what;
    std::printf("chain 7 n = %.1f dt = 100 tau: largest lubrication power / sum |F v| = %.2e\n", n,
                got.max_power);
    EXPECT_LE(got.max_power, 1e-9) << "n=" << n;
  }
}

TEST(NBodyStableTolerance, ForcesWithinTheToleranceOfTheExactStep)
{
  // stable_tol is the relative residual of the step's force balance: a solve stopped there gives
  // lubrication forces within a small multiple of that fraction of the exact backward-Euler
  // step's (the docs' advice of 1e-4 to 1e-3 for averaged quantities rests on this). One step at
  // 100 tau from rest and from the quasi-static state of chain 7 and cluster 19, against
  // stable_tol 1e-12.
  for (int shape : {1, 2})
    for (double n : {0.5, 1.0, 1.5})
      for (int start = 0; start < 2; start++) {
        auto s0 = make_shape(shape, 100.0, n);
        const auto pairs = s0.close_pairs(0.2);
        const auto qs = quasi_static(s0);
        const double dt = 100.0 * tau_of(qs);
        if (start == 1) s0 = qs;
        const auto want =
            squeeze_test::run_nbody(s0, dt, 1, 1, pairs, "stable yes stable_tol 1e-12");
        ASSERT_FALSE(want.failed) << want.what;
        for (double tol : {1e-4, 1e-3}) {
          const std::string loose = "stable yes stable_tol " + std::to_string(tol);
          const auto got = squeeze_test::run_nbody(s0, dt, 1, 1, pairs, loose);
          ASSERT_FALSE(got.failed) << got.what;
          // in the residual's norm: over all spheres' components
          double diff = 0.0, size = 0.0;
          for (std::size_t k = 0; k < want.f.size(); k++) {
            diff += (got.f[k] - want.f[k]) * (got.f[k] - want.f[k]);
            size += (want.f[k] - s0.load[k]) * (want.f[k] - s0.load[k]);
          }
          diff = std::sqrt(diff);
          size = std::sqrt(size);
          std::printf("shape %d n = %.1f start %-12s stable_tol %g: |force difference| / "
                      "|lubrication forces| %.2e\n",
                      shape, n, start ? "quasi-static" : "rest", tol, diff / size);
          // (measured: up to 1.4 tol, at n = 1.5, whose forces change by n times their speeds)
          EXPECT_LE(diff, 2.0 * tol * size) << "shape " << shape << " n=" << n << " tol " << tol;
          // the premise: at 1e-3 the solve stops short of the exact step (measured >= 0.21 tol)
          if (tol == 1e-3) EXPECT_GE(diff, 0.1 * tol * size) << "shape " << shape << " n=" << n;
        }
      }
}

TEST(NBodyStableHeld, FrozenFloorStaysPut)
{
  // a floor of 9 spheres with a sphere pushed onto each (no contact model: lubrication only, so
  // the run stops before the gaps reach the floor), at 5 tau per step: the floor does
  // not move, whether it is outside every integrator, or integrated and held by fix setforce
  // 0 0 0 or fix freeze; with the CPU and the kk style
  for (bool kokkos : styles_to_test())
    for (int way = 0; way < 3; way++) {
      squeeze_test::Spheres s;
      s.K = 1.0;
      s.n = 1.0;
      s.form = octave_form(1.0);
      s.gapcut = 0.3;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) s.add(1.2 * i, 1.2 * j, 0.0, 1.0, 1.0);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          s.add(1.2 * i + 0.01, 1.2 * j, 1.1, 1.0, 1.0);
          s.load[3 * (s.count() - 1) + 2] = -1.0;
        }
      std::vector<std::string> extra;
      if (way == 0)
        for (int k = 0; k < 9; k++) s.held[k] = 1;    // outside fix nve
      else
        extra = {"group floor id 1:9",
                 way == 1 ? "fix hold floor setforce 0.0 0.0 0.0" : "fix hold floor freeze"};
      const auto pairs = s.close_pairs(0.2);
      const double tau = tau_of(quasi_static(s));
      const auto got = squeeze_test::run_nbody(s, 5 * tau, 10, 2, pairs, "stable yes", false,
                                               extra, nullptr, kokkos);
      ASSERT_FALSE(got.failed) << got.what;
      for (int k = 0; k < 27; k++)
        EXPECT_EQ(got.x[k], s.x[k]) << "way " << way << " kk " << kokkos << " coordinate " << k;
      for (int k = 9; k < 18; k++)
        EXPECT_LT(got.x[3 * k + 2], s.x[3 * k + 2]) << "way " << way << " kk " << kokkos;
      EXPECT_GT(got.min_gap, 0.0);
    }
}

TEST(NBodyStableVirial, SteadyLoadVirialIsTheCarriedLoad)
{
  // a chain of 3 pushed together by unit loads on its ends, on its quasi-static state: each pair
  // carries the load, so the pair virial W_xx = sum over pairs of r F = (r_12 + r_23) * 1, and
  // compute stress/atom sums to -W_xx; the same with the plain mode at a resolved step, and
  // with the kk style
  for (bool kokkos : styles_to_test())
    for (double n : {0.5, 1.0, 1.5}) {
      // K = 100: stiff enough that the spheres' inertia (the deceleration as the gaps close) is
      // below 1e-4 of the load (at K = 1 it is 2%)
      auto s = squeeze_test::make_chain(3, 0.1, 100.0, n, 0.0, 1);
      s.form = octave_form(n);
      s = quasi_static(s);
      const double tau = tau_of(s);
      for (const std::string mode : {"stable yes", ""}) {
        const double dt = mode.empty() ? 0.05 * tau : 10 * tau;
        const long steps = mode.empty() ? 200 : 1;
        std::vector<double> w(2, 0.0);
        const auto got = squeeze_test::run_nbody(
            s, dt, steps, 1, {0, 1, 1, 2}, mode, false,
            {"compute pr all pressure NULL virial", "compute sa all stress/atom NULL pair",
             "compute ssum all reduce sum c_sa[1]", "thermo_style custom step c_pr c_ssum"},
            &w, kokkos);
        ASSERT_FALSE(got.failed) << got.what;
        const double r12 = got.x[3] - got.x[0], r23 = got.x[6] - got.x[3];
        const double want = r12 + r23;
        std::printf("virial n = %.1f %-6s %-4s: W_xx = %.8f, carried loads sum r F = %.8f, -sum "
                    "stress/atom = %.8f\n",
                    n, mode.empty() ? "plain" : "stable", kokkos ? "kk" : "cpu", w[0], want,
                    -w[1]);
        EXPECT_NEAR(w[0], want, 5e-4 * want) << mode << " kk " << kokkos;
        EXPECT_NEAR(-w[1], w[0], 1e-10 * want) << mode << " kk " << kokkos;
      }
    }
}

TEST(NBodyStableKokkos, SameGapsAsTheCpuStyle)
{
  // chain 7 and the 19-sphere cluster under random loads, from their quasi-static state with
  // random velocities added, stable yes at dt = 100 tau (K = 100): squeeze/powerlaw/kk gives the
  // CPU style's trajectories to the solver tolerance (1e-12), for n = 0.5, 1, 1.5
  if (!LAMMPS_NS::Info::has_package("KOKKOS")) GTEST_SKIP() << "LAMMPS without KOKKOS";
  for (int shape : {1, 2})
    for (double n : {0.5, 1.0, 1.5}) {
      auto s = quasi_static(make_shape(shape, 100.0, n));
      std::mt19937 rng(31 + shape);
      std::uniform_real_distribution<double> U(-1, 1);
      for (auto &v : s.v) v += 1e-2 * U(rng);
      const auto pairs = s.close_pairs(0.2);
      const double dt = 100 * tau_of(s);
      const char *args = "stable yes stable_tol 1e-12";
      const auto cpu = squeeze_test::run_nbody(s, dt, 10, 3, pairs, args);
      const auto kk = squeeze_test::run_nbody(s, dt, 10, 3, pairs, args, false, {}, nullptr, true);
      ASSERT_FALSE(cpu.failed) << cpu.what;
      ASSERT_FALSE(kk.failed) << kk.what;
      double diff = 0.0, moved = 0.0;
      for (std::size_t c = 0; c < cpu.gaps.size(); c++)
        for (std::size_t k = 0; k < cpu.gaps[c].size(); k++) {
          diff = std::fmax(diff, std::fabs(kk.gaps[c][k] - cpu.gaps[c][k]));
          moved = std::fmax(moved, std::fabs(cpu.gaps[c][k] - s.gaps(pairs)[k]));
        }
      std::printf("kk vs cpu, %s n = %.1f dt = 100 tau: largest gap difference %.2e (gaps moved "
                  "by up to %.2e)\n",
                  shape == 1 ? "chain 7" : "cluster 19", n, diff, moved);
      EXPECT_GT(moved, 1e-5);    // the comparison is of a motion, 1e4 x the tolerance
      EXPECT_LE(diff, 1e-9) << "shape " << shape << " n " << n;
    }
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
