/* ----------------------------------------------------------------------
   squeeze-powerlaw: internal fix of pair_style squeeze/powerlaw ... stable yes.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "fix_squeeze_stable.h"

#include "error.h"
#include "force.h"
#include "pair_squeeze_powerlaw.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixSqueezeStable::FixSqueezeStable(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pair(nullptr)
{
}

int FixSqueezeStable::setmask()
{
  return POST_FORCE;
}

void FixSqueezeStable::init()
{
  if (!pair)
    error->all(FLERR,
               "fix SQUEEZE_STABLE is internal to pair_style squeeze/powerlaw ... stable yes: the "
               "pair style creates it");
}

void FixSqueezeStable::setup(int vflag)
{
  post_force(vflag);
}

void FixSqueezeStable::post_force(int vflag)
{
  pair->stable_step(vflag);
}
