/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: internal fix of pair_style squeeze/powerlaw ... stable yes.
   SPDX-License-Identifier: GPL-2.0-or-later

   The stable mode needs every other force on a pair (loads, contacts, gravity) to take the
   pair's damper implicitly over the step; those are known only after all fixes have added
   theirs. The pair style creates this fix last in init_style(), and its post_force() hands back
   to the pair style, which holds the physics.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(SQUEEZE_STABLE,FixSqueezeStable);
// clang-format on
#else

#ifndef LMP_FIX_SQUEEZE_STABLE_H
#define LMP_FIX_SQUEEZE_STABLE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSqueezeStable : public Fix {
 public:
  FixSqueezeStable(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void attach(class PairSqueezePowerlaw *owner) { pair = owner; }

 private:
  class PairSqueezePowerlaw *pair;
};

}    // namespace LAMMPS_NS

#endif
#endif
