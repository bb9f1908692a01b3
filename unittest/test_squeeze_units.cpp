/* ----------------------------------------------------------------------
   squeeze-powerlaw: unit styles, paper forms outside their range, what the log says, n lookup
   and where coefficient files are found (issue 11), through LAMMPS's C++ API.
   SPDX-License-Identifier: GPL-2.0-or-later

   - every unit style: n = 1 against pair lubricate (COLLOID), whose squeeze term is Reynolds'
     (3/2) pi mu a^2 V / h, so ours / lubricate = (c / (1 + c))^2 exactly (c = a / h); n = 0.5 and
     1.5 against eq. (1) evaluated in SI with K in viscosity x time^(n-1) converted by hand
   - the four-sphere deck of issue 11 (form A5, film radius 0.5, smin 1e-4): kinetic energy never
     grows, no atom is lost, the evaluations outside 2 <= c <= 400 are counted and logged
   - the log names the coefficient file, its DATE, the form and the n in use
   - n within 1e-9 relative of a file's n finds it; a missing n names the nearest and `add`
   - no compiled-in path: without $LAMMPS_POTENTIALS the default file is not found
------------------------------------------------------------------------- */

#include "atom.h"
#include "exceptions.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "library.h"
#include "pair.h"

#include "squeeze_core.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mpi.h>
#include <sstream>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using ::testing::HasSubstr;

namespace {

constexpr double MY_PI = 3.14159265358979323846;

class Lammps {
public:
  explicit Lammps(const std::string &log = "none") {
    std::vector<std::string> a = {"test", "-log",    log,    "-echo",
                                  "none", "-screen", "none", "-nocite"};
    std::vector<char *> args;
    for (auto &s : a) args.push_back(&s[0]);
    lmp = new LAMMPS(static_cast<int>(args.size()), args.data(), MPI_COMM_WORLD);
  }
  ~Lammps() { delete lmp; }
  void cmd(const std::string &line) { lmp->input->one(line.c_str()); }
  void cmds(const std::vector<std::string> &lines) {
    for (const auto &l : lines) cmd(l);
  }
  double fx(int id) const { return lmp->atom->f[lmp->atom->map(id)][0]; }
  LAMMPS *lmp;
};

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Two spheres on the x axis, radii a1 (at 0) and a2 (at a1 + a2 + gap), sphere 2 moving at -V
// (approach), in the given unit style; the force on sphere 2 along x after run 0.
struct TwoSpheres {
  double a1 = 1.0, a2 = 1.0, gap = 0.02, V = 0.3;
};

std::vector<std::string> two_spheres_deck(const std::string &units, const TwoSpheres &s) {
  return {"units " + units,
          "atom_style sphere",
          "atom_modify map array",
          "boundary f f f",
          "comm_modify vel yes",
          "neighbor 0.3 bin",
          "region box block -10 10 -10 10 -10 10",
          "create_box 1 box",
          "create_atoms 1 single 0 0 0 units box",
          "create_atoms 1 single " + num(s.a1 + s.a2 + s.gap) + " 0 0 units box",
          "set atom 1 diameter " + num(2 * s.a1),
          "set atom 2 diameter " + num(2 * s.a2) + " vx " + num(-s.V)};
}

// a unit style in SI: length, time, force and viscosity of one unit (LAMMPS doc page "units";
// CODATA 2018 constants), from which K x time^(n-1) converts by hand
struct UnitStyle {
  std::string name;
  double length, time, force, viscosity;
};

const double AVOGADRO = 6.02214076e23;
const std::vector<UnitStyle> &unit_styles() {
  static const std::vector<UnitStyle> styles = {
      {"lj", 1.0, 1.0, 1.0, 1.0},    // reduced: the conversion is the identity
      {"real", 1e-10, 1e-15, 4184.0 / AVOGADRO / 1e-10, 0.1},    // A, fs, kcal/mol/A, Poise
      {"metal", 1e-10, 1e-12, 1.602176634e-19 / 1e-10, 0.1},     // A, ps, eV/A, Poise
      {"si", 1.0, 1.0, 1.0, 1.0},                                // m, s, N, Pa s
      {"cgs", 1e-2, 1.0, 1e-5, 0.1},                             // cm, s, dyne, Poise
      {"electron", 5.29177210903e-11, 1e-15, 4.3597447222071e-18 / 5.29177210903e-11,
       1.0},    // Bohr, fs, Ha/Bohr, Pa s
      {"micro", 1e-6, 1e-6, 1e-15 * 1e-6 / 1e-12,
       1e-15 / (1e-6 * 1e-6)},    // um, us, pg um/us^2, pg/(um us)
      {"nano", 1e-9, 1e-9, 1e-21 * 1e-9 / 1e-18,
       1e-21 / (1e-9 * 1e-9)},    // nm, ns, ag nm/ns^2, ag/(nm ns)
  };
  return styles;
}

}    // namespace

/* ----------------------------------------------------------------------
   units
------------------------------------------------------------------------- */

TEST(Units, NewtonianAgainstPairLubricateInEveryUnitStyle) {
  const TwoSpheres s;
  const double K = 0.7;
  const double c = s.a1 / s.gap;    // immersed, equal spheres: B = R = a
  for (const auto &u : unit_styles()) {
    double ours = 0.0, lub = 0.0;
    {
      Lammps l;
      l.cmds(two_spheres_deck(u.name, s));
      l.cmds({"pair_style squeeze/powerlaw", "pair_coeff * * " + num(K) + " 1 0.5", "run 0"});
      ours = l.fx(2);
    }
    {
      Lammps l;
      l.cmds(two_spheres_deck(u.name, s));
      // mu, no log terms, no far-field drag, inner cutoff below the gap, cutoff, 1/r terms, no
      // volume-fraction correction: only Reynolds' squeeze term 6 pi mu a (a / (4 h))
      l.cmds({"pair_style lubricate " + num(K) + " 0 0 " + num(2 * s.a1 + 1e-3 * s.gap) + " " +
                  num(2 * s.a1 + 0.5) + " 1 0",
              "pair_coeff * *", "run 0"});
      lub = l.fx(2);
    }
    EXPECT_GT(ours, 0.0) << u.name << ": approach must repel";
    EXPECT_GT(lub, 0.0) << u.name;
    EXPECT_LE(std::fabs(ours / lub / ((c / (1 + c)) * (c / (1 + c))) - 1.0), 1e-12)
        << u.name << ": ours " << ours << ", lubricate " << lub;
  }
}

TEST(Units, PowerLawAgainstTheFormulaInSI) {
  TwoSpheres s;
  s.a1 = 1.0;
  s.a2 = 1.5;
  s.gap = 0.03;
  const double K = 1.3;
  for (double n : {0.5, 1.5}) {
    for (const auto &u : unit_styles()) {
      Lammps l;
      l.cmds(two_spheres_deck(u.name, s));
      l.cmds({"pair_style squeeze/powerlaw",
              "pair_coeff * * " + num(K) + " " + num(n) + " 0.5 film ratio 0.8 vreg 0", "run 0"});
      const double got = l.fx(2);
      // eq. (1) in SI: K [viscosity x time^(n-1)] -> Pa s^n
      const double K_si = K * u.viscosity * std::pow(u.time, n - 1.0);
      const double V_si = s.V * u.length / u.time;
      const double R_si = 2 * s.a1 * s.a2 / (s.a1 + s.a2) * u.length;
      const double B_si = 0.8 * R_si, s0_si = s.gap * u.length;
      const double c = B_si * B_si / (R_si * s0_si);
      const double F_si = 2 * MY_PI * K_si * std::pow((2 * n + 1) / n, n) * std::pow(V_si, n) *
                          std::pow(B_si, n + 3) / std::pow(s0_si, 2 * n + 1) *
                          squeeze::film_integral_reference(n, c);
      // LAMMPS's vxmu2f constants differ from the CODATA 2018 values typed here by 1.7e-7
      // (real, electron) and 9.2e-8 (metal); a missing or wrong factor is off by orders
      EXPECT_LE(std::fabs(got / (F_si / u.force) - 1.0), 3e-7)
          << u.name << " n=" << n << ": got " << got << ", SI formula " << F_si / u.force;
    }
  }
}

/* ----------------------------------------------------------------------
   the four-sphere deck of issue 11: form A5 outside its fitted range
------------------------------------------------------------------------- */

namespace {
struct DeckResult {
  std::vector<double> ke;    // kinetic energy per step
  double outside_all = 0.0, cmin = 0.0, cmax = 0.0;
  bool lost = false;
  std::string log;
};

std::string read_file(const std::string &path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// four spheres (diameter 1) on a square, each edge pair closing at 0.5 from a gap of 0.02 (fast
// enough to reach smin through the film); the doc page's pair_style and pair_coeff lines, no
// contact model; dt = 1e-4, well below the pair relaxation time at smin (2.2e-3)
DeckResult four_spheres(const std::string &style, int steps) {
  DeckResult out;
  const std::string logfile = "squeeze-four-spheres.log", kefile = "squeeze-four-spheres.ke";
  {
    Lammps l(logfile);
    l.cmds({"units lj",
            "atom_style sphere",
            "atom_modify map array",
            "boundary f f f",
            "comm_modify vel yes",
            "region box block -5 5 -5 5 -5 5",
            "create_box 1 box",
            "create_atoms 1 single -0.51 -0.51 0 units box",
            "create_atoms 1 single 0.51 -0.51 0 units box",
            "create_atoms 1 single 0.51 0.51 0 units box",
            "create_atoms 1 single -0.51 0.51 0 units box",
            "set type 1 diameter 1.0",
            "set atom 1 vx 0.25 vy 0.25",
            "set atom 2 vx -0.25 vy 0.25",
            "set atom 3 vx -0.25 vy -0.25",
            "set atom 4 vx 0.25 vy -0.25",
            style,
            "pair_coeff 1 1 0.01 1.0 0.1 film radius 0.5 smin 1e-4",
            "fix 1 all nve/sphere",
            "timestep 1e-4",
            "thermo_modify lost error",
            "variable ke equal ke",
            "fix ke all print 1 \"${ke}\" file " + kefile + " screen no"});
    try {
      l.cmd("run " + std::to_string(steps));
    } catch (LAMMPS_NS::LAMMPSException &e) {
      out.lost = true;
    }
    int dim = 0;
    auto get = [&](const char *name) {
      auto *p = static_cast<double *>(l.lmp->force->pair->extract(name, dim));
      return p ? *p : -1.0;
    };
    out.outside_all = get("outside_all");
    out.cmin = get("outside_cmin");
    out.cmax = get("outside_cmax");
  }
  std::ifstream in(kefile);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out.ke.push_back(std::stod(line));
  std::remove(kefile.c_str());
  out.log = read_file(logfile);
  std::remove(logfile.c_str());
  return out;
}
}    // namespace

TEST(PaperForms, FourSphereDeckGainsNoEnergy) {
  // the gaps reach smin = 1e-4: c = B^2 / (R s0) = 0.25 / (0.5 s0) = 5000, far beyond A5's 400,
  // where the bare fit of the shipped file is negative (it gained energy and lost atoms)
  const DeckResult r = four_spheres("pair_style squeeze/powerlaw form A5", 3000);
  ASSERT_FALSE(r.lost) << r.log;
  ASSERT_EQ(r.ke.size(), 3001u) << r.log;
  for (std::size_t k = 1; k < r.ke.size(); ++k)
    ASSERT_LE(r.ke[k], r.ke[k - 1] * (1 + 1e-12)) << "kinetic energy grows at step " << k;
  EXPECT_LT(r.ke.back(), 1e-3 * r.ke.front()) << "the film must have stopped the approach";
  EXPECT_GT(r.outside_all, 0.0);
  EXPECT_GE(r.cmin, 400.0);
  EXPECT_LE(std::fabs(r.cmax / 5000.0 - 1.0), 1e-9) << "worst c: smin binding";
  // one warning for the run; the summary when the pair style goes
  const std::string warn = "pair evaluations of form A5 outside its c range [2, 400]";
  EXPECT_THAT(r.log, HasSubstr(warn));
  EXPECT_EQ(r.log.find(warn), r.log.rfind(warn));
  EXPECT_THAT(r.log, HasSubstr("pair squeeze/powerlaw: in all runs "));
  EXPECT_THAT(r.log, HasSubstr(" to 5000); f was continued there"));
}

TEST(PaperForms, DefaultFormCountsNothing) {
  const DeckResult r = four_spheres("pair_style squeeze/powerlaw", 300);
  ASSERT_FALSE(r.lost);
  EXPECT_EQ(r.outside_all, 0.0);
  EXPECT_THAT(r.log, ::testing::Not(HasSubstr("outside its c range")));
}

/* ----------------------------------------------------------------------
   what the log says, n lookup, where files are found
------------------------------------------------------------------------- */

namespace {
const std::vector<std::string> SPHERES = {"units lj",
                                          "atom_style sphere",
                                          "comm_modify vel yes",
                                          "region box block 0 10 0 10 0 10",
                                          "create_box 2 box",
                                          "create_atoms 1 single 5 5 5",
                                          "create_atoms 2 single 6.1 5 5",
                                          "set type * diameter 1.0"};

std::string error_of(const std::vector<std::string> &lines) {
  Lammps l;
  try {
    l.cmds(lines);
  } catch (LAMMPS_NS::LAMMPSException &e) {
    return e.what();
  }
  return "no error";
}

// an A5 file whose n are 1/3 (as the fitter writes it) and 1
std::string third_file() {
  const std::string path = "squeeze-test-third.sqz";
  std::ofstream out(path);
  out << "# DATE: 2026-12-15 CONTRIBUTOR: test\nform A5\nc_range 2 400\n"
         "n 0.33333333333333331 max_rel_error 1e-3 values 5\n 0.1 0.2 0.3 0.4 0.5\n"
         "n 1 max_rel_error 1e-3 values 5\n 0.1 0.2 0.3 0.4 0.5\n";
  return path;
}
}    // namespace

TEST(Log, NamesFileDateFormAndN) {
  const std::string logfile = "squeeze-announce.log";
  {
    Lammps l(logfile);
    l.cmds(SPHERES);
    l.cmds({"pair_style squeeze/powerlaw", "pair_coeff 1 1 1.0 0.5 0.3",
            "pair_coeff 1 2 1.0 1.5 0.3", "pair_coeff 2 2 1.0 0.5 0.3", "run 0", "run 0"});
  }
  const std::string log = read_file(logfile);
  std::remove(logfile.c_str());
  const std::string pot = std::getenv("LAMMPS_POTENTIALS") ? std::getenv("LAMMPS_POTENTIALS") : "";
  char resolved[4096];
  ASSERT_NE(realpath((pot + "/squeeze-default.sqz").c_str(), resolved), nullptr);
  const std::string line = std::string("pair squeeze/powerlaw: coefficients from ") + resolved +
                           " (DATE: 2026-12-14), form OCTAVE, n = 0.5 1.5\n";
  EXPECT_THAT(log, HasSubstr(line));
  // once, not at every run
  EXPECT_EQ(log.find(line), log.rfind(line));
}

TEST(NLookup, WithinRelativeOneInABillion) {
  const std::string file = third_file();
  for (const std::string &n : {"0.333333333", "0.3333333333", "$(1/3)", "0.33333333333333331"}) {
    Lammps l;
    l.cmds(SPHERES);
    l.cmds({"pair_style squeeze/powerlaw coeffs " + file, "pair_coeff * * 1.0 " + n + " 0.3"});
    SUCCEED() << n;
  }
  const std::string msg = error_of([&] {
    auto v = SPHERES;
    v.push_back("pair_style squeeze/powerlaw coeffs " + file);
    v.push_back("pair_coeff * * 1.0 0.3333 0.3");
    return v;
  }());
  EXPECT_THAT(msg, HasSubstr("flow index n = 0.3333 is not in coefficient file "));
  EXPECT_THAT(msg, HasSubstr("nearest n: 0.3333333333 (smallest in the file)"));
  EXPECT_THAT(msg, HasSubstr("squeeze-fit add "));
  EXPECT_THAT(msg, HasSubstr(file + " --n 0.3333"));
  std::remove(file.c_str());
}

TEST(Potentials, NoCompiledInPathToTheSourceTree) {
  const char *pot = std::getenv("LAMMPS_POTENTIALS");
  ASSERT_NE(pot, nullptr) << "ctest sets LAMMPS_POTENTIALS";
  const std::string saved = pot;
  unsetenv("LAMMPS_POTENTIALS");
  auto v = SPHERES;
  v.push_back("pair_style squeeze/powerlaw");
  const std::string msg = error_of(v);
  setenv("LAMMPS_POTENTIALS", saved.c_str(), 1);
  EXPECT_THAT(msg, HasSubstr("coefficient file squeeze-default.sqz not found"));
  EXPECT_THAT(msg, HasSubstr("$LAMMPS_POTENTIALS (not set)"));
  EXPECT_THAT(msg, HasSubstr("share/lammps/potentials"));
  // with it set, the same command reads the file
  EXPECT_EQ(error_of(v), "no error");
}

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleMock(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
