/* ----------------------------------------------------------------------
   squeeze-powerlaw: cross-check against an independent implementation, LAMMPS's own pair
   lubricate (COLLOID package).
   SPDX-License-Identifier: GPL-2.0-or-later

   For a Newtonian fluid (n = 1, K = mu) and an immersed film (B = R = a for equal spheres of
   radius a), f(1, c) = 1 / (4 (1 + c)^2) with c = a / h turns eq. (1) into
       F = 6 pi mu a^2 V / (4 h) * (a / (a + h))^2,
   which is pair lubricate's squeeze term with flaglog 0 (a_sq = 6 pi mu a / (4 h / a)) times
   (a / (a + h))^2: the papers keep the whole sphere surface, lubricate only the leading term of
   the gap expansion. Both styles run on the same two spheres, approaching along their centre line,
   at gaps from 1e-4 a to a; the ratio of the forces must be (a / (a + h))^2 to rounding.
------------------------------------------------------------------------- */

#include "atom.h"
#include "input.h"
#include "lammps.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {

constexpr double RADIUS = 0.5;
constexpr double MU = 1.7;
constexpr double SPEED = 0.3;    // each sphere's speed towards the other

std::string num(double x)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

// force on sphere 1 (x component: the centre line is the x axis) at surface gap h
double force_on_first(const std::string &pair_style, const std::string &pair_coeff, double h)
{
  const char *argv[] = {"crosscheck", "-log", "none", "-screen", "none", "-nocite"};
  auto *lmp = new LAMMPS(6, const_cast<char **>(argv), MPI_COMM_WORLD);
  auto cmd = [&](const std::string &line) { lmp->input->one(line.c_str()); };
  cmd("units lj");
  cmd("atom_style sphere");
  cmd("atom_modify map array");
  cmd("comm_modify vel yes");
  cmd("newton off");
  cmd("region box block -4 4 -4 4 -4 4");
  cmd("create_box 1 box");
  cmd("create_atoms 1 single 0 0 0");
  cmd("create_atoms 1 single " + num(2 * RADIUS + h) + " 0 0");
  cmd("set group all diameter " + num(2 * RADIUS));
  cmd("set group all density 1.0");
  cmd("velocity all set 0 0 0");
  cmd("group first id 1");
  cmd("group second id 2");
  cmd("velocity first set " + num(SPEED) + " 0 0");
  cmd("velocity second set " + num(-SPEED) + " 0 0");
  cmd("pair_style " + pair_style);
  cmd("pair_coeff " + pair_coeff);
  cmd("neighbor 0.5 bin");
  cmd("run 0 post no");
  const int i = lmp->atom->map(1);
  const double fx = lmp->atom->f[i][0];
  delete lmp;
  return fx;
}

}    // namespace

TEST(LubricateCrossCheck, NewtonianImmersedFilmIsLubricateSqueezeTimesSphereFactor)
{
  const double cut = 2 * RADIUS + 1.0 * RADIUS + 1e-9;
  for (double h = 1e-4 * RADIUS; h <= 1.0 * RADIUS; h *= 1.6) {
    const double gap = (2 * RADIUS + h) - 2 * RADIUS;    // as LAMMPS will see it
    const double ours = force_on_first("squeeze/powerlaw", "* * " + num(MU) + " 1.0 " +
                                                               num(1.0 * RADIUS + 1e-9),
                                       gap);
    const double lub = force_on_first("lubricate " + num(MU) + " 0 0 " +
                                          num(2 * RADIUS + 1e-12) + " " + num(cut),
                                      "* *", gap);
    const double factor = std::pow(RADIUS / (RADIUS + gap), 2);
    ASSERT_LT(ours, 0.0) << "approach must be resisted: sphere 1 pushed back (-x), h = " << gap;
    EXPECT_NEAR(ours / (lub * factor), 1.0, 1e-12)
        << "h / a = " << gap / RADIUS << ": squeeze/powerlaw " << ours << ", lubricate " << lub
        << ", lubricate x (a/(a+h))^2 " << lub * factor;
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
