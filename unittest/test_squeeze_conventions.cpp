/* ----------------------------------------------------------------------
   squeeze-powerlaw: LAMMPS conventions of the pair style (issue 8): mixing of unlike type pairs,
   fix deform with remap v, the film radius warning.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "atom.h"
#include "exceptions.h"
#include "input.h"
#include "lammps.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <mpi.h>
#include <string>

using LAMMPS_NS::LAMMPS;
using ::testing::HasSubstr;

namespace {

std::string num(double x)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

class Scene {
 public:
  Scene()
  {
    const char *argv[] = {"conventions", "-log", "none", "-screen", "none", "-nocite"};
    lmp = new LAMMPS(6, const_cast<char **>(argv), MPI_COMM_WORLD);
  }
  ~Scene() { delete lmp; }
  void cmd(const std::string &line) { lmp->input->one(line.c_str()); }
  // two spheres of radius 0.5, types 1 and 2, surface gap h, approaching at unit speed
  void two_spheres(double h)
  {
    cmd("units lj");
    cmd("atom_style sphere");
    cmd("atom_modify map array");
    cmd("comm_modify vel yes");
    cmd("region box block -4 4 -4 4 -4 4");
    cmd("create_box 2 box");
    cmd("create_atoms 1 single 0 0 0");
    cmd("create_atoms 2 single " + num(1.0 + h) + " 0 0");
    cmd("set group all diameter 1.0");
    cmd("group first id 1");
    cmd("group second id 2");
    cmd("velocity first set 0.5 0 0");
    cmd("velocity second set -0.5 0 0");
  }
  double fx_first() { return lmp->atom->f[lmp->atom->map(1)][0]; }
  LAMMPS *lmp;
};

std::string error_of(Scene &s, const std::string &line)
{
  try {
    s.cmd(line);
  } catch (LAMMPS_NS::LAMMPSAbortException &e) {
    return e.what();
  } catch (LAMMPS_NS::LAMMPSException &e) {
    return e.what();
  }
  return "";
}

}    // namespace

// Same fluid on both types: the unlike pair takes it, with gapcut mixed geometrically
// (pair_modify mix geometric, the default): sqrt(0.2 * 0.45) = 0.3.
TEST(SqueezeConventions, UnlikePairOfOneFluidIsMixed)
{
  for (const double h : {0.29, 0.31}) {
    Scene s;
    s.two_spheres(h);
    s.cmd("pair_style squeeze/powerlaw");
    s.cmd("pair_coeff 1 1 1.0 0.5 0.2");
    s.cmd("pair_coeff 2 2 1.0 0.5 0.45");
    s.cmd("run 0 post no");
    if (h < 0.3)
      EXPECT_LT(s.fx_first(), 0.0) << "gap " << h << " inside the mixed gapcut 0.3: approach resisted";
    else
      EXPECT_EQ(s.fx_first(), 0.0) << "gap " << h << " beyond the mixed gapcut 0.3";
  }
  // the mixed pair is the like pair's force at the same gap (same fluid, same radii). One
  // LAMMPS instance at a time: a plugin's styles are registered only in the first of several
  // instances that live at once.
  auto force_with = [](const std::string &extra) {
    Scene s;
    s.two_spheres(0.1);
    s.cmd("pair_style squeeze/powerlaw");
    s.cmd("pair_coeff 1 1 1.0 0.5 0.2");
    s.cmd("pair_coeff 2 2 1.0 0.5 0.45");
    if (!extra.empty()) s.cmd(extra);
    s.cmd("run 0 post no");
    return s.fx_first();
  };
  const double mixed = force_with("");
  const double given = force_with("pair_coeff 1 2 1.0 0.5 0.3");
  EXPECT_LT(mixed, 0.0);
  EXPECT_DOUBLE_EQ(mixed, given);
}

TEST(SqueezeConventions, UnlikePairOfTwoFluidsIsAnError)
{
  Scene s;
  s.two_spheres(0.1);
  s.cmd("pair_style squeeze/powerlaw");
  s.cmd("pair_coeff 1 1 1.0 0.5 0.2");
  s.cmd("pair_coeff 2 2 2.0 0.5 0.2");
  const std::string message = error_of(s, "run 0 post no");
  EXPECT_THAT(message, HasSubstr("type pair 1 2"));
  EXPECT_THAT(message, HasSubstr("different fluids"));
}

TEST(SqueezeConventions, FixDeformMustRemapVelocities)
{
  {
    Scene s;
    s.two_spheres(0.1);
    s.cmd("change_box all triclinic");
    s.cmd("pair_style squeeze/powerlaw");
    s.cmd("pair_coeff * * 1.0 0.5 0.2");
    s.cmd("fix 1 all nve/sphere");
    s.cmd("fix shear all deform 1 xy erate 0.01 remap x");
    const std::string message = error_of(s, "run 0 post no");
    EXPECT_THAT(message, HasSubstr("remap v"));
    EXPECT_THAT(message, HasSubstr("shear"));
  }
  Scene ok;
  ok.two_spheres(0.1);
  ok.cmd("change_box all triclinic");
  ok.cmd("pair_style squeeze/powerlaw");
  ok.cmd("pair_coeff * * 1.0 0.5 0.2");
  ok.cmd("fix 1 all nve/sphere");
  ok.cmd("fix shear all deform 1 xy erate 0.01 remap v");
  EXPECT_EQ(error_of(ok, "run 0 post no"), "");
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  MPI_Finalize();
  return rc;
}
