/* ----------------------------------------------------------------------
   squeeze-powerlaw as a LAMMPS plugin (plugin load squeezeplugin.so, or LAMMPS_PLUGIN_PATH):
   registers the pair style, the internal fix of its stable mode and, where the LAMMPS it is
   built for has KOKKOS, the Kokkos variant. Built by plugin/CMakeLists.txt only; a LAMMPS with
   the styles compiled in registers them through their style headers instead.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"

#include "fix_squeeze_stable.h"
#include "pair_squeeze_powerlaw.h"
#ifdef SQUEEZE_PLUGIN_KOKKOS
#include "fix_squeeze_stable_kokkos.h"
#include "pair_squeeze_powerlaw_kokkos.h"
#endif

using namespace LAMMPS_NS;

namespace {
Pair *make_pair(LAMMPS *lmp)
{
  return new PairSqueezePowerlaw(lmp);
}

Fix *make_stable_fix(LAMMPS *lmp, int narg, char **arg)
{
  return new FixSqueezeStable(lmp, narg, arg);
}

#ifdef SQUEEZE_PLUGIN_KOKKOS
Pair *make_pair_kk(LAMMPS *lmp)
{
  return new PairSqueezePowerlawKokkos<LMPDeviceType>(lmp);
}
Pair *make_pair_kk_host(LAMMPS *lmp)
{
  return new PairSqueezePowerlawKokkos<LMPHostType>(lmp);
}
Fix *make_stable_fix_kk(LAMMPS *lmp, int narg, char **arg)
{
  return new FixSqueezeStableKokkos<LMPDeviceType>(lmp, narg, arg);
}
Fix *make_stable_fix_kk_host(LAMMPS *lmp, int narg, char **arg)
{
  return new FixSqueezeStableKokkos<LMPHostType>(lmp, narg, arg);
}
#endif
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "squeeze-powerlaw developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "squeeze/powerlaw";
  plugin.info = "squeeze-flow force between spheres in a power-law fluid";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &make_pair;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "SQUEEZE_STABLE";
  plugin.info = "internal fix of pair squeeze/powerlaw stable yes";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &make_stable_fix;
  (*register_plugin)(&plugin, lmp);

#ifdef SQUEEZE_PLUGIN_KOKKOS
  plugin.style = "pair";
  plugin.info = "squeeze/powerlaw for Kokkos";
  plugin.name = "squeeze/powerlaw/kk";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &make_pair_kk;
  (*register_plugin)(&plugin, lmp);
  plugin.name = "squeeze/powerlaw/kk/device";
  (*register_plugin)(&plugin, lmp);
  plugin.name = "squeeze/powerlaw/kk/host";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &make_pair_kk_host;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.info = "internal fix of pair squeeze/powerlaw/kk stable yes";
  plugin.name = "SQUEEZE_STABLE/kk";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &make_stable_fix_kk;
  (*register_plugin)(&plugin, lmp);
  plugin.name = "SQUEEZE_STABLE/kk/device";
  (*register_plugin)(&plugin, lmp);
  plugin.name = "SQUEEZE_STABLE/kk/host";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &make_stable_fix_kk_host;
  (*register_plugin)(&plugin, lmp);
#endif
}
