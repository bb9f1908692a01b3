/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw driven through LAMMPS's C++ API.
   SPDX-License-Identifier: GPL-2.0-or-later

   - two spheres against the formula (core reference evaluator), random radii, gaps, velocities
     and orientations, forms exact and OCTAVE: relative error <= 1e-10
   - n = 1, small gap: the Reynolds force (3/2) pi mu R^2 V / s0, R = 2 R1 R2 / (R1 + R2)
   - sign and direction, exactly equal and opposite forces (newton on and off), single()
   - every bad input gives an error naming the keyword and the value
------------------------------------------------------------------------- */

#include "atom.h"
#include "exceptions.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "pair.h"
#include "pair_squeeze_powerlaw.h"

#include "squeeze_core.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mpi.h>
#include <random>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using ::testing::HasSubstr;

namespace {

struct Sphere {
  double x[3], v[3], radius;
};

class Lammps {
 public:
  Lammps()
  {
    const char *args[] = {"test", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
    lmp = new LAMMPS(8, const_cast<char **>(args), MPI_COMM_WORLD);
  }
  ~Lammps() { delete lmp; }
  void cmd(const std::string &line) { lmp->input->one(line.c_str()); }
  void cmds(const std::vector<std::string> &lines)
  {
    for (const auto &l : lines) cmd(l);
  }
  // force on the atom with this id
  std::vector<double> force(int id) const
  {
    const int i = lmp->atom->map(id);
    return {lmp->atom->f[i][0], lmp->atom->f[i][1], lmp->atom->f[i][2]};
  }
  LAMMPS *lmp;
};

// A box with spheres (pairs far apart from each other), comm_modify vel yes.
void setup_spheres(Lammps &l, const std::vector<Sphere> &spheres, const std::string &newton = "on")
{
  double hi = 10.0;
  for (const auto &s : spheres)
    for (double c : s.x) hi = std::fmax(hi, std::fabs(c) + 10.0);
  l.cmds({"units lj", "atom_style sphere", "atom_modify map array", "boundary f f f",
          "newton " + newton, "comm_modify vel yes",
          "region box block -" + std::to_string(hi) + " " + std::to_string(hi) + " -" +
              std::to_string(hi) + " " + std::to_string(hi) + " -" + std::to_string(hi) + " " +
              std::to_string(hi),
          "create_box 1 box"});
  int id = 0;
  for (const auto &s : spheres) {
    ++id;
    char buf[512];
    std::snprintf(buf, sizeof buf, "create_atoms 1 single %.17g %.17g %.17g units box", s.x[0],
                  s.x[1], s.x[2]);
    l.cmd(buf);
    std::snprintf(buf, sizeof buf, "set atom %d diameter %.17g vx %.17g vy %.17g vz %.17g", id,
                  2.0 * s.radius, s.v[0], s.v[1], s.v[2]);
    l.cmd(buf);
  }
}

// The expected force on sphere a from sphere b, from the formula of the issue, with f from the
// core's reference evaluator; film radius B as a function of R.
std::vector<double> expected_force(const Sphere &a, const Sphere &b, double K, double n,
                                   double smin, const std::function<double(double)> &film_radius)
{
  double del[3], dv[3], r2 = 0.0, dvdx = 0.0;
  for (int d = 0; d < 3; d++) {
    del[d] = a.x[d] - b.x[d];
    dv[d] = a.v[d] - b.v[d];
    r2 += del[d] * del[d];
    dvdx += dv[d] * del[d];
  }
  const double r = std::sqrt(r2);
  const double V = -dvdx / r;
  const double R = 2.0 * a.radius * b.radius / (a.radius + b.radius);
  const double s0 = std::fmax(r - a.radius - b.radius, smin);
  const double B = film_radius(R);
  const double c = B * B / (R * s0);
  const double f = squeeze::film_integral_reference(n, c);
  const double F = 2.0 * M_PI * K * std::pow((2.0 * n + 1.0) / n, n) * std::pow(std::fabs(V), n) *
      std::pow(B, n + 3.0) / std::pow(s0, 2.0 * n + 1.0) * f;
  const double sign = V > 0 ? 1.0 : -1.0;
  return {sign * F * del[0] / r, sign * F * del[1] / r, sign * F * del[2] / r};
}

double rel_error(const std::vector<double> &got, const std::vector<double> &want)
{
  double num = 0.0, den = 0.0;
  for (int d = 0; d < 3; d++) {
    num += (got[d] - want[d]) * (got[d] - want[d]);
    den += want[d] * want[d];
  }
  return std::sqrt(num / den);
}

// count random pairs, each far from the others: radii in [0.3, 2], gap in [smin, gapcut],
// random orientation and velocities
std::vector<Sphere> random_pairs(std::mt19937_64 &rng, int count, double gapcut, double smin)
{
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Sphere> s;
  for (int p = 0; p < count; p++) {
    Sphere a{}, b{};
    a.radius = 0.3 + 1.7 * u01(rng);
    b.radius = 0.3 + 1.7 * u01(rng);
    // gaps log-uniform over [max(smin, 1e-4), gapcut]
    const double lo = std::log(std::fmax(smin, 1e-4)), hi = std::log(0.999 * gapcut);
    const double gap = std::exp(lo + (hi - lo) * u01(rng));
    double e[3], norm = 0.0;
    for (double &c : e) {
      c = gauss(rng);
      norm += c * c;
    }
    norm = std::sqrt(norm);
    const double dist = a.radius + b.radius + gap;
    for (int d = 0; d < 3; d++) {
      a.x[d] = 12.0 * ((d == 0 ? p : d == 1 ? p / 4 : p / 16) % 4);    // 4x4x4 grid of pairs
      b.x[d] = a.x[d] + dist * e[d] / norm;
      a.v[d] = gauss(rng);
      b.v[d] = gauss(rng);
    }
    s.push_back(a);
    s.push_back(b);
  }
  return s;
}

bool file_exists(const std::string &path)
{
  return std::ifstream(path).good();
}

}    // namespace

/* ---------------------------------------------------------------------- */

class TwoSpheres : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

TEST_P(TwoSpheres, ForceMatchesFormula)
{
  const std::string form = std::get<0>(GetParam());
  const double n = std::get<1>(GetParam());
  const double K = 0.7, gapcut = 0.8;
  std::mt19937_64 rng(1234 + static_cast<int>(100 * n));
  const int pairs = 40;
  const auto spheres = random_pairs(rng, pairs, gapcut, 0.0);

  struct Film {
    std::string arg;
    std::function<double(double)> B;
  };
  const std::vector<Film> films = {{"",
                                    [](double R) {
                                      return R;
                                    }},
                                   {"film radius 0.9",
                                    [](double) {
                                      return 0.9;
                                    }},
                                   {"film ratio 0.6", [](double R) {
                                      return 0.6 * R;
                                    }}};
  for (const auto &film : films) {
    Lammps l;
    setup_spheres(l, spheres);
    l.cmd("pair_style squeeze/powerlaw form " + form);
    // vreg 0: the plain power law; smin tiny so that it never binds here
    char buf[256];
    std::snprintf(buf, sizeof buf, "pair_coeff * * %.17g %.17g %.17g %s smin 1e-12 vreg 0", K, n,
                  gapcut, film.arg.c_str());
    l.cmd(buf);
    l.cmd("run 0 post no");
    double worst = 0.0;
    for (int p = 0; p < pairs; p++) {
      const Sphere &a = spheres[2 * p], &b = spheres[2 * p + 1];
      const auto want = expected_force(a, b, K, n, 1e-12, film.B);
      const auto got = l.force(2 * p + 1);
      const auto got_b = l.force(2 * p + 2);
      worst = std::fmax(worst, rel_error(got, want));
      for (int d = 0; d < 3; d++)
        EXPECT_EQ(got[d], -got_b[d]) << "pair " << p << ": not equal and opposite";
    }
    EXPECT_LE(worst, 1e-10) << "form " << form << " n = " << n << " " << film.arg;
  }
}

INSTANTIATE_TEST_SUITE_P(Forms, TwoSpheres,
                         ::testing::Combine(::testing::Values("exact", "OCTAVE"),
                                            ::testing::Values(0.0, 0.3, 0.5, 1.0, 1.5, 2.2, 3.0)));

// n = 1, s0 << R: F -> (3/2) pi mu R^2 V / s0 with relative corrections O(s0 / R)
TEST(Reynolds, NewtonianLimit)
{
  const double mu = 2.5, R1 = 1.0, R2 = 3.0, V = 0.4;
  const double R = 2.0 * R1 * R2 / (R1 + R2);
  for (double s0 : {1e-4, 1e-5, 1e-6}) {
    Sphere a{{0.0, 0.0, 0.0}, {0.5 * V, 0.0, 0.0}, R1};
    Sphere b{{R1 + R2 + s0, 0.0, 0.0}, {-0.5 * V, 0.0, 0.0}, R2};
    Lammps l;
    setup_spheres(l, {a, b});
    l.cmds(
        {"pair_style squeeze/powerlaw", "pair_coeff * * 2.5 1.0 0.5 smin 1e-12", "run 0 post no"});
    const double reynolds = 1.5 * M_PI * mu * R * R * V / s0;
    const auto f = l.force(1);
    // on approach sphere 1 (at lower x) is pushed towards -x
    EXPECT_LT(f[0], 0.0);
    EXPECT_NEAR(-f[0] / reynolds, 1.0, 3.0 * s0 / R) << "s0 = " << s0;
    EXPECT_EQ(f[1], 0.0);
    EXPECT_EQ(f[2], 0.0);
  }
}

// repulsive on approach, attractive on separation, zero for tangential motion; equal and opposite
// for newton on and off; single() gives the same force
TEST(Direction, SignEqualOppositeAndSingle)
{
  for (std::string newton : {"on", "off"}) {
    for (double vsign : {1.0, -1.0, 0.0}) {
      // sphere 2 sits at +e from sphere 1; vsign = 1: approach
      const double e[3] = {0.6, -0.48, 0.64};    // unit vector
      Sphere a{{0, 0, 0}, {0, 0, 0}, 0.8};
      Sphere b{{0, 0, 0}, {0, 0, 0}, 1.1};
      const double dist = 0.8 + 1.1 + 0.05;
      // tangential velocity t (perpendicular to e) always, normal part vsign
      const double t[3] = {0.8, 1.0, 0.0};    // t . e = 0
      for (int d = 0; d < 3; d++) {
        b.x[d] = dist * e[d];
        a.v[d] = 0.3 * vsign * e[d] + 0.7 * t[d];
        b.v[d] = -0.3 * vsign * e[d] - 0.2 * t[d];
      }
      Lammps l;
      setup_spheres(l, {a, b}, newton);
      l.cmds({"pair_style squeeze/powerlaw", "pair_coeff * * 1.0 0.5 0.3", "run 0 post no"});
      const auto f1 = l.force(1), f2 = l.force(2);
      const double along = f1[0] * e[0] + f1[1] * e[1] + f1[2] * e[2];
      if (vsign > 0) EXPECT_LT(along, 0.0) << "approach must push sphere 1 away from sphere 2";
      if (vsign < 0) EXPECT_GT(along, 0.0) << "separation must pull sphere 1 towards sphere 2";
      if (vsign == 0) EXPECT_NEAR(along, 0.0, 1e-14) << "tangential motion gives no squeeze force";
      for (int d = 0; d < 3; d++) {
        EXPECT_EQ(f1[d], -f2[d]) << "newton " << newton;
        // along the centre line: f1 = along * e
        EXPECT_NEAR(f1[d], along * e[d], 1e-14 * (1.0 + std::fabs(along)));
      }
      EXPECT_EQ(l.lmp->force->pair->eng_vdwl, 0.0);

      // single(): F_1 = fforce * (x1 - x2)
      auto *atom = l.lmp->atom;
      const int i = atom->map(1), j = atom->map(2);
      double rsq = 0.0;
      for (int d = 0; d < 3; d++)
        rsq += (atom->x[i][d] - atom->x[j][d]) * (atom->x[i][d] - atom->x[j][d]);
      double fforce = 0.0;
      const double eng = l.lmp->force->pair->single(i, j, 1, 1, rsq, 1.0, 1.0, fforce);
      EXPECT_EQ(eng, 0.0);
      for (int d = 0; d < 3; d++)
        EXPECT_NEAR(fforce * (atom->x[i][d] - atom->x[j][d]), f1[d],
                    1e-13 * (1.0 + std::fabs(along)));
    }
  }
}

// gaps below smin, and overlap, are evaluated at smin
TEST(Smin, GapBelowSminAndOverlapUseSmin)
{
  const double smin = 0.05;
  std::vector<double> forces;
  for (double gap : {0.05, 0.01, -0.1}) {
    Sphere a{{0, 0, 0}, {0.5, 0, 0}, 1.0};
    Sphere b{{2.0 + gap, 0, 0}, {-0.5, 0, 0}, 1.0};
    Lammps l;
    setup_spheres(l, {a, b});
    l.cmds(
        {"pair_style squeeze/powerlaw", "pair_coeff * * 1.0 1.5 0.3 smin 0.05", "run 0 post no"});
    const auto f = l.force(1);
    EXPECT_TRUE(std::isfinite(f[0]));
    forces.push_back(f[0]);
  }
  // the same s0 = smin, but a different centre distance: equal |F| (x components, along x)
  EXPECT_NEAR(forces[1] / forces[0], 1.0, 1e-14);
  EXPECT_NEAR(forces[2] / forces[0], 1.0, 1e-14);
  (void) smin;
}

/* ----------------------------------------------------------------------
   errors: each bad input names the command, keyword and value
------------------------------------------------------------------------- */

namespace {
// A small A5 coefficient file with n = 0.5 and 1 only (values arbitrary), so that "n not in the
// file" does not depend on the shipped files.
std::string small_a5_file()
{
  const std::string path = "squeeze-test-small-A5.sqz";
  std::ofstream out(path);
  out << "# test file\nform A5\nc_range 2 400\n"
         "n 0.5 max_rel_error 1e-3 values 5\n 0.1 0.2 0.3 0.4 0.5\n"
         "n 1 max_rel_error 1e-3 values 5\n 0.1 0.2 0.3 0.4 0.5\n";
  return path;
}

std::string error_of(const std::vector<std::string> &setup, const std::vector<std::string> &bad)
{
  Lammps l;
  l.cmds(setup);
  try {
    l.cmds(bad);
  } catch (LAMMPS_NS::LAMMPSException &e) {
    return e.what();
  }
  return "no error";
}

const std::vector<std::string> SPHERES = {"units lj",
                                          "atom_style sphere",
                                          "comm_modify vel yes",
                                          "region box block 0 10 0 10 0 10",
                                          "create_box 1 box",
                                          "create_atoms 1 single 5 5 5",
                                          "create_atoms 1 single 6.1 5 5",
                                          "set type 1 diameter 1.0"};
}    // namespace

TEST(Errors, PairCoeff)
{
  auto with_style = SPHERES;
  with_style.push_back("pair_style squeeze/powerlaw form exact");
  struct Case {
    std::string coeff, expect;
  };
  const std::vector<Case> cases = {
      {"pair_coeff * * -1 0.5 0.3", "consistency K must be >= 0, got -1"},
      {"pair_coeff * * 1 -0.5 0.3", "flow index n must be >= 0, got -0.5"},
      {"pair_coeff * * 1 0.5 0", "gapcut must be > 0, got 0"},
      {"pair_coeff * * 1 0.5 -0.2", "gapcut must be > 0, got -0.2"},
      {"pair_coeff * * 1 0.5 0.3 smin -0.1", "smin must be in [0, gapcut = 0.3], got -0.1"},
      {"pair_coeff * * 1 0.5 0.3 smin 0.4", "smin must be in [0, gapcut = 0.3], got 0.4"},
      {"pair_coeff * * 1 0.5 0.3 film radius 0", "film radius must be > 0, got 0"},
      {"pair_coeff * * 1 0.5 0.3 film radius -2", "film radius must be > 0, got -2"},
      {"pair_coeff * * 1 0.5 0.3 film ratio -1", "film ratio must be > 0, got -1"},
      {"pair_coeff * * 1 0.5 0.3 film flat", "film flat: expected immersed, radius B or ratio x"},
      {"pair_coeff * * 1 0.5 0.3 vreg -1", "vreg must be >= 0 or auto, got -1"},
      {"pair_coeff * * 1 0.5 0.3 viscosity 2", "unknown keyword viscosity"},
      {"pair_coeff * * 1 0.5", "expected I J K n gapcut"},
  };
  for (const auto &c : cases) {
    const auto msg = error_of(with_style, {c.coeff});
    EXPECT_THAT(msg, HasSubstr("pair_coeff squeeze/powerlaw: " + c.expect)) << c.coeff;
  }
}

TEST(Errors, PairStyleAndFile)
{
  const auto file = small_a5_file();
  EXPECT_THAT(
      error_of(SPHERES, {"pair_style squeeze/powerlaw coeffs no-such-file.sqz"}),
      HasSubstr("pair_style squeeze/powerlaw: coefficient file no-such-file.sqz not found"));
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw smooth yes"}),
              HasSubstr("pair_style squeeze/powerlaw: unknown keyword smooth"));
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw stable yes stable_serial maybe"}),
              HasSubstr("pair_style squeeze/powerlaw: stable_serial must be auto, yes or no"));
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw form C7"}),
              HasSubstr("unknown form 'C7'"));
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw coeffs " + file + " form OCTAVE"}),
              HasSubstr("form OCTAVE requested, but coefficient file /"));    // resolved path
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw coeffs " + file + " form OCTAVE"}),
              HasSubstr(file + " holds form A5"));
  const auto msg = error_of(
      SPHERES, {"pair_style squeeze/powerlaw coeffs " + file, "pair_coeff * * 1.0 0.7 0.3"});
  EXPECT_THAT(msg, HasSubstr("flow index n = 0.7 is not in coefficient file /"));
  EXPECT_THAT(msg, HasSubstr(file + " (nearest n: 0.5 and 1;"));
  // an existing file: merge into it (fit -o would replace it)
  EXPECT_THAT(msg, HasSubstr("squeeze-fit add /"));
  EXPECT_THAT(msg, HasSubstr(file + " --n 0.7"));
  // a file that is not a coefficient file names file and line
  {
    std::ofstream bad("squeeze-test-bad.sqz");
    bad << "# bad\nform A5\nc_range 2 400\nn 0.5 max_rel_error 1e-3 values 5\n 0.1 0.2 x 0.4 0.5\n";
  }
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw coeffs squeeze-test-bad.sqz"}),
              HasSubstr("squeeze-test-bad.sqz:5:"));
  std::remove("squeeze-test-bad.sqz");
  std::remove(file.c_str());
}

TEST(Errors, InitStyle)
{
  // atom style without radius
  EXPECT_THAT(
      error_of({"units lj", "atom_style atomic", "comm_modify vel yes",
                "region box block 0 10 0 10 0 10", "create_box 1 box",
                "create_atoms 1 single 5 5 5", "mass 1 1.0",
                "pair_style squeeze/powerlaw form exact", "pair_coeff * * 1 0.5 0.3"},
               {"run 0"}),
      HasSubstr("pair squeeze/powerlaw requires atom attribute radius (atom_style sphere)"));
  // ghost velocities missing
  auto setup = SPHERES;
  setup.erase(setup.begin() + 2);
  setup.push_back("pair_style squeeze/powerlaw form exact");
  setup.push_back("pair_coeff * * 1 0.5 0.3");
  EXPECT_THAT(error_of(setup, {"run 0"}), HasSubstr("add 'comm_modify vel yes'"));
}

TEST(Errors, StableMode)
{
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw stable yes stable_tol -1"}),
              HasSubstr("pair_style squeeze/powerlaw: stable_tol must be in (0, 1), got -1"));
  EXPECT_THAT(
      error_of(SPHERES, {"pair_style squeeze/powerlaw stable yes stable_iter 0"}),
      HasSubstr("pair_style squeeze/powerlaw: stable_iter must be >= 1 Newton iterations, got 0"));
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw stable yes stable_pairs some"}),
              HasSubstr("pair_style squeeze/powerlaw: stable_pairs must be stiff"));
  EXPECT_THAT(error_of(SPHERES, {"pair_style squeeze/powerlaw stable yes stable_pairs some"}),
              HasSubstr("or all, got some"));
  auto setup = SPHERES;
  setup.push_back("pair_style squeeze/powerlaw stable yes");
  setup.push_back("pair_coeff * * 1 0.5 0.3");
  setup.push_back("fix step all nve");
  EXPECT_THAT(error_of(setup, {"run_style respa 2 2", "run 0"}),
              HasSubstr("stable yes cannot be combined with run_style respa"));
  // fixes that project or average the forces: the implicit forces come after them
  for (const std::string fix : {"lineforce 1 0 0", "planeforce 0 0 1", "aveforce 0 NULL NULL"})
    EXPECT_THAT(error_of(setup, {"fix shape all " + fix, "run 0"}),
                HasSubstr("stable yes: fix shape (fix " + fix.substr(0, fix.find(' ')) +
                          ") reshapes the forces"))
        << fix;
  // the same deck runs with the plain mode
  auto plain = SPHERES;
  plain.push_back("pair_style squeeze/powerlaw");
  plain.push_back("pair_coeff * * 1 0.5 0.3");
  plain.push_back("fix step all nve");
  EXPECT_EQ(error_of(plain, {"fix shape all lineforce 1 0 0", "run 0"}), "no error");
}

// Minimisation with stable yes: the plain forces (the implicit step is a step of dynamics)
TEST(StableMode, MinimizationUsesThePlainForce)
{
  auto force_of = [](const std::string &style, const std::string &how) {
    Lammps l;
    l.cmds(SPHERES);
    l.cmds({"set atom 1 vx 0.3", "pair_style squeeze/powerlaw " + style, "pair_coeff * * 1 1.0 0.3",
            "timestep 0.01", how});
    return l.lmp->atom->f[0][0];    // one rank: atom 1 is the first
  };
  const double plain = force_of("", "run 0");
  ASSERT_NE(plain, 0.0);
  EXPECT_EQ(force_of("stable yes", "minimize 0 0 0 0"), plain);
  EXPECT_EQ(force_of("", "minimize 0 0 0 0"), plain);
}

// A restart keeps stable_pairs: the force of the set-up step after read_restart is the one of
// the mode the restart was written with (two spheres at gap 0.1, K = 0.1, dt = 1e-3: the pair is
// soft, stepped explicitly with stiff, coupled with all)
TEST(StableMode, RestartKeepsStablePairs)
{
  auto run_from = [](const std::string &restart, const std::string &style) {
    Lammps l;
    l.cmd("read_restart " + restart);
    if (!style.empty())
      l.cmds({"pair_style squeeze/powerlaw " + style, "pair_coeff * * 0.1 1.0 0.3"});
    l.cmds({"fix step all nve/sphere", "timestep 1e-3", "run 0"});
    return l.lmp->atom->f[0][0];    // one rank: atom 1 is the first
  };
  for (const std::string which : {"stiff", "all"}) {
    const std::string restart = "squeeze-stable-" + which + ".restart";
    {
      Lammps l;
      l.cmds(SPHERES);
      l.cmds({"set atom 1 vx 0.3", "pair_style squeeze/powerlaw stable yes stable_pairs " + which,
              "pair_coeff * * 0.1 1.0 0.3", "fix step all nve/sphere", "timestep 1e-3", "run 2",
              "write_restart " + restart});
    }
    const double stiff = run_from(restart, "stable yes stable_pairs stiff");
    const double all = run_from(restart, "stable yes stable_pairs all");
    ASSERT_NE(stiff, all);    // premise: the two modes give different forces here
    EXPECT_EQ(run_from(restart, ""), which == "stiff" ? stiff : all) << which;
    std::remove(restart.c_str());
  }
}

// A restart keeps stable_serial (stored with the stable mode: files written before it read as
// auto), beside stable_pairs all
TEST(StableMode, RestartKeepsStableSerial)
{
  using Serial = LAMMPS_NS::PairSqueezePowerlaw::StableSerial;
  const std::vector<std::pair<std::string, Serial>> cases = {
      {"", Serial::AUTO}, {"stable_serial yes", Serial::YES}, {"stable_serial no", Serial::NO}};
  for (const auto &c : cases) {
    const std::string restart = "squeeze-stable-serial.restart";
    {
      Lammps l;
      l.cmds(SPHERES);
      l.cmds({"pair_style squeeze/powerlaw stable yes stable_pairs all " + c.first,
              "pair_coeff * * 0.1 1.0 0.3", "write_restart " + restart});
    }
    Lammps l;
    l.cmd("read_restart " + restart);
    // (no dynamic_cast: as a plugin the class's type information is not in this executable)
    ASSERT_EQ(std::string(l.lmp->force->pair_style), "squeeze/powerlaw");
    const auto *pair = static_cast<LAMMPS_NS::PairSqueezePowerlaw *>(l.lmp->force->pair);
    EXPECT_EQ(pair->stable_serial_mode(), c.second) << c.first;
    std::remove(restart.c_str());
  }
}

// fix adapt of K: the force scales with K (reinit -> init_one recomputes the prefactor)
TEST(Adapt, ExtractK)
{
  Sphere a{{0, 0, 0}, {0.5, 0, 0}, 1.0};
  Sphere b{{2.1, 0, 0}, {-0.5, 0, 0}, 1.0};
  Lammps l;
  setup_spheres(l, {a, b});
  l.cmds({"pair_style squeeze/powerlaw form exact", "pair_coeff * * 1.0 0.5 0.3", "run 0 post no"});
  const double f1 = l.force(1)[0];
  l.cmds({"variable k equal 3.0", "fix ad all adapt 1 pair squeeze/powerlaw K * * v_k reset no",
          "run 0 post no"});
  EXPECT_NEAR(l.force(1)[0] / f1, 3.0, 1e-14);
  int dim = 0;
  EXPECT_NE(l.lmp->force->pair->extract("n", dim), nullptr);
  EXPECT_EQ(dim, 2);
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleMock(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
