/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the LAMMPS API differences between the releases we build against, in one place.
   SPDX-License-Identifier: GPL-2.0-or-later

   Supported and tested: LAMMPS 29 Sep 2021 (update 2), 4 Feb 2025 and 4 Jul 2026 (the kk style:
   2021 and 2025). How we tell them apart: SQUEEZE_LAMMPS_VERSION, the release date YYYYMMDD
   that our CMake reads from the tree's src/version.h (cmake/SqueezeLammpsVersion.cmake) and
   passes to every build of these sources; no LAMMPS header defines a number like it.

   Differences handled here (all changed in LAMMPS 24 Mar 2022, doc/src/Developer_updating.rst):
   - neighbour list request: 2021 `neighbor->request(this, instance_me)` plus fields of
     `neighbor->requests[i]`; since then `neighbor->add_request(this, flags)` and NeighRequest
     setters (its fields are protected).
   - finding fixes by style: 2021 loops over `modify->fix`; since then `modify->get_fix_by_style()`.
   - pair- and fix-owned per-atom communication: 2021 `comm->forward_comm_pair(pair)`,
     `forward_comm_fix(fix)` and their reverse; since then overloads `comm->forward_comm(pair)`,
     `comm->forward_comm(fix)` and `reverse_comm`.
   - yes/no keywords: utils::logical() is not in 29 Sep 2021; squeeze_compat::logical() reads
     the same words in every release. Missing values: utils::missing_cmd_args() (2025, 2026).
   The rest of the Pair API the style uses (error->all with fmt arguments, utils::numeric,
   utils::get_potential_file_path, ev_tally_xyz, single, extract, restart and data hooks) is the
   same in all of them.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_COMPAT_H
#define SQUEEZE_COMPAT_H

#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_setforce.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "utils.h"

#include <cctype>
#include <string>
#include <vector>

#ifndef SQUEEZE_LAMMPS_VERSION
#error "SQUEEZE_LAMMPS_VERSION (YYYYMMDD of src/version.h) is not defined: use our CMake"
#endif

// the first release with the refactored neighbour requests, comm and modify APIs
#define SQUEEZE_LAMMPS_NEW_API (SQUEEZE_LAMMPS_VERSION >= 20220324)

#if !SQUEEZE_LAMMPS_NEW_API
#include "neigh_request.h"
#endif

namespace squeeze_compat {

// A plain half neighbour list (newton on/off as set), with the pair's per-type cutoffs. We do
// not use a size list: those keep a pair only within r < R1 + R2 + skin, which would drop pairs
// whose gap lies between skin and gapcut.
inline void request_half_list(LAMMPS_NS::Pair *pair, LAMMPS_NS::Neighbor *neighbor, int instance_me)
{
#if SQUEEZE_LAMMPS_NEW_API
  (void) instance_me;
  neighbor->add_request(pair);
#else
  neighbor->request(pair, instance_me);
#endif
}

// All fixes whose style matches the regular expression (LAMMPS's utils::strmatch syntax).
inline std::vector<LAMMPS_NS::Fix *> fixes_by_style(LAMMPS_NS::Modify *modify,
                                                    const std::string &style)
{
#if SQUEEZE_LAMMPS_NEW_API
  return modify->get_fix_by_style(style);
#else
  std::vector<LAMMPS_NS::Fix *> found;
  for (int i = 0; i < modify->nfix; ++i)
    if (LAMMPS_NS::utils::strmatch(modify->fix[i]->style, style)) found.push_back(modify->fix[i]);
  return found;
#endif
}

// Pair-owned per-atom communication (Pair::pack_forward_comm etc.): 2021 names them
// forward_comm_pair / reverse_comm_pair, newer releases overload forward_comm / reverse_comm.
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if SQUEEZE_LAMMPS_NEW_API
  comm->forward_comm(pair);
#else
  comm->forward_comm_pair(pair);
#endif
}

inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if SQUEEZE_LAMMPS_NEW_API
  comm->reverse_comm(pair);
#else
  comm->reverse_comm_pair(pair);
#endif
}

// The same for fix-owned communication (Fix::pack_forward_comm etc.): forward_comm_fix /
// reverse_comm_fix in 2021
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if SQUEEZE_LAMMPS_NEW_API
  comm->forward_comm(fix);
#else
  comm->forward_comm_fix(fix);
#endif
}

inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if SQUEEZE_LAMMPS_NEW_API
  comm->reverse_comm(fix);
#else
  comm->reverse_comm_fix(fix);
#endif
}

// A keyword without its value: utils::missing_cmd_args() where the release has it (not in 29 Sep
// 2021; we rely on it from the first release we test that has it), else the same message.
inline void missing_args(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const std::string &cmd)
{
#if SQUEEZE_LAMMPS_VERSION >= 20250204
  LAMMPS_NS::utils::missing_cmd_args(file, line, cmd, lmp->error);
#else
  lmp->error->all(file, line, "Illegal {} command: missing argument(s)", cmd);
#endif
}

// A yes/no keyword value (yes/no, on/off, true/false, 1/0), as utils::logical() reads it;
// anything else is an error naming the keyword, the value and what was expected.
inline bool logical(LAMMPS_NS::LAMMPS *lmp, const std::string &command, const std::string &keyword,
                    const std::string &value)
{
  std::string lower = value;
  for (auto &ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == "yes" || lower == "on" || lower == "true" || lower == "1") return true;
  if (lower == "no" || lower == "off" || lower == "false" || lower == "0") return false;
  lmp->error->all(FLERR, "{}: {} {}: expected yes or no (or on/off, true/false, 1/0)", command,
                  keyword, value);
  return false;
}

/* Components (bit 0: x, 1: y, 2: z) whose force a fix setforce sets, 0 for any other fix: the
   stable mode holds them in its solve. FixSetForce keeps its xstyle/ystyle/zstyle protected
   (NONE = 0 in 2021 and in 2025/2026); a class derived from it may name them as pointers to
   members of the base, which standard C++ then lets us apply to any FixSetForce. */
struct SetForcePeek : LAMMPS_NS::FixSetForce {
  static int components(LAMMPS_NS::Fix *fix)
  {
    auto *sf = dynamic_cast<LAMMPS_NS::FixSetForce *>(fix);
    if (!sf) return 0;
    int LAMMPS_NS::FixSetForce::*const styles[3] = {&SetForcePeek::xstyle, &SetForcePeek::ystyle,
                                                    &SetForcePeek::zstyle};
    int bits = 0;
    for (int d = 0; d < 3; d++)
      if (sf->*styles[d] != 0) bits |= 1 << d;
    return bits;
  }
};

inline int setforce_components(LAMMPS_NS::Fix *fix)
{
  return SetForcePeek::components(fix);
}

}    // namespace squeeze_compat

/* ----------------------------------------------------------------------
   KOKKOS (squeeze/powerlaw/kk, issue 5). After the CPU class's request_half_list() in
   init_style(), the Kokkos style turns that request into a Kokkos list on the host or device,
   half (default) or full (package kokkos neigh full):
   2021: fields of neighbor->requests[neighbor->nrequest - 1], like pair_lj_cut_kokkos.cpp;
   newer: neighbor->find_request(pair) and its set_kokkos_host/set_kokkos_device/enable_full.
------------------------------------------------------------------------- */
#include "neigh_request.h"

namespace squeeze_compat {

inline void kokkos_list_request(LAMMPS_NS::Pair *pair, LAMMPS_NS::Neighbor *neighbor, bool host,
                                bool device, bool full)
{
#if SQUEEZE_LAMMPS_NEW_API
  auto *request = neighbor->find_request(pair);
  request->set_kokkos_host(host ? 1 : 0);
  request->set_kokkos_device(device ? 1 : 0);
  if (full) request->enable_full();
#else
  (void) pair;
  LAMMPS_NS::NeighRequest *request = neighbor->requests[neighbor->nrequest - 1];
  request->kokkos_host = host ? 1 : 0;
  request->kokkos_device = device ? 1 : 0;
  request->full = full ? 1 : 0;
  request->half = full ? 0 : 1;
#endif
}

}    // namespace squeeze_compat
// ---- end of the KOKKOS block -------------------------------------------

#endif
