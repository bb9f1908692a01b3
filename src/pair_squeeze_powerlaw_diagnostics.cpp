/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw, its diagnostics: the smallest pair relaxation
   time tau_min, the paper forms' evaluations outside their c range, the log lines.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "pair_squeeze_powerlaw.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_squeeze_stable.h"
#include "neigh_list.h"
#include "squeeze_dispatch.h"
#include "update.h"
#include "utils.h"

#include <cmath>

using namespace LAMMPS_NS;
using squeeze::FormKind;

// At a run's set-up and every check steps, with this class's loops
void PairSqueezePowerlaw::diagnose()
{
  diagnose_by<true>(
      [&](auto form) {
        return smallest_relaxation_time<decltype(form)::value>();
      },
      [&](auto form, double &count, double &cmin, double &cmax) {
        count_outside_range<decltype(form)::value>(count, cmin, cmax);
      });
}

/* ----------------------------------------------------------------------
   stiffness diagnostic: tau = m_eff / (dF/dV) with the pair's own reduced mass
------------------------------------------------------------------------- */

template <FormKind KIND> double PairSqueezePowerlaw::smallest_relaxation_time()
{
  // the law as this mode applies it: the stable mode has no vreg auto cap (see stable_step), and
  // for n < 1 its linear law below the speed of STOP_RATIO
  const bool capping = !implicit_now();
  const HostAtoms atoms = host_atoms();
  double tau = INFINITY;
  for (int ii = 0; ii < list->inum; ii++)
    tau = std::fmin(
        tau, squeeze::atom_relaxation_time<KIND>(atoms, list->ilist[ii], capping, update->dt));
  double all = tau;
  MPI_Allreduce(&tau, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  return all;
}

/* ----------------------------------------------------------------------
   paper forms outside their c range: counted at the diagnostic steps by a second pass over the
   pairs, paid only by decks that chose a paper form (comparisons), so the force loop stays as
   it is
------------------------------------------------------------------------- */

template <FormKind KIND>
void PairSqueezePowerlaw::count_outside_range(double &count, double &cmin, double &cmax)
{
  const HostAtoms atoms = host_atoms();
  squeeze::OutsideTally tally = squeeze::OutsideTally::none();
  for (int ii = 0; ii < list->inum; ii++)
    squeeze::atom_outside_range<KIND>(atoms, list->ilist[ii], tally);
  count = tally.count;
  cmin = tally.cmin;
  cmax = tally.cmax;
}

// Sums over ranks; one warning per run, at the first step that has such evaluations.
void PairSqueezePowerlaw::tally_outside_range(double count, double cmin, double cmax)
{
  double all[3] = {count, cmin, cmax}, sum = 0.0, lo = INFINITY, hi = 0.0;
  MPI_Allreduce(&all[0], &sum, 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&all[1], &lo, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&all[2], &hi, 1, MPI_DOUBLE, MPI_MAX, world);
  if (sum == 0.0) return;
  outside_run += sum;
  outside_all += sum;
  outside_cmin = std::fmin(outside_cmin, lo);
  outside_cmax = std::fmax(outside_cmax, hi);
  if (!outside_warned && comm->me == 0)
    error->warning(
        FLERR,
        "pair squeeze/powerlaw: step {}: {:.0f} pair evaluations of form {} outside its "
        "c range [{}, {}] of file {} (c from {:.4g} to {:.4g}); there f is continued from "
        "the range's end with the exact law's exponents (positive, F monotone in the "
        "gap), not fitted; form OCTAVE (the default) is accurate for all c",
        update->ntimestep, sum, squeeze::form_name(kind), file.c_min, file.c_max, coeff_path, lo,
        hi);
  outside_warned = true;
}

// Which coefficients a run uses: path, DATE line, form, the n of each type pair. Logged at the
// first init after pair_style / pair_coeff, so that a file found elsewhere is not used silently.
void PairSqueezePowerlaw::announce_coefficients()
{
  if (comm->me != 0) return;
  std::string ns;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (!setflag[i][j]) continue;
      const std::string one = fmt::format("{:.10g}", params[i * (atom_ntypes + 1) + j].form.n);
      if ((" " + ns + " ").find(" " + one + " ") == std::string::npos)
        ns += (ns.empty() ? "" : " ") + one;
    }
  if (kind == FormKind::EXACT) {
    utils::logmesg(lmp,
                   "pair squeeze/powerlaw: form exact (reference quadrature, no coefficient "
                   "file), n = {}\n",
                   ns);
    return;
  }
  std::string date = "no DATE line";
  for (const auto &h : file.header) {
    const auto at = h.find("DATE:");
    if (at == std::string::npos) continue;
    // "DATE: YYYY-MM-DD", the first word after the tag (as LAMMPS's potential reader takes it)
    date = h.substr(at);
    const auto end = date.find(' ', date.find_first_not_of(' ', 5));
    if (end != std::string::npos) date.erase(end);
    break;
  }
  std::string range;
  if (kind != FormKind::OCTAVE)
    range = fmt::format(" (fitted on c in [{}, {}], continued outside)", file.c_min, file.c_max);
  utils::logmesg(lmp, "pair squeeze/powerlaw: coefficients from {} ({}), form {}{}, n = {}\n",
                 coeff_path, date, squeeze::form_name(kind), range, ns);
}

// The log lines of a diagnostic step, once tau_min is known: the stiffness, and the stable mode's
// solver (not at a run's set-up, where it has not solved yet)
void PairSqueezePowerlaw::report_diagnostics()
{
  report_stiffness();
  if (!diagnose_next && stable_fix) stable_fix->report_solver();
  diagnose_next = false;
}

// A log line at set-up and whenever tau_min moved by more than a factor of 2 since the last one;
// one warning per run when the time step is above tau_min in the plain mode.
void PairSqueezePowerlaw::report_stiffness()
{
  const double dt = update->dt;
  // compute pair sums pvector over the ranks: the (global) values on rank 0 only
  pvector[0] = comm->me == 0 ? tau_min : 0.0;
  pvector[1] = comm->me == 0 ? dt / tau_min : 0.0;
  const bool moved = !(tau_min <= 2.0 * tau_reported && tau_min >= 0.5 * tau_reported);
  if (comm->me == 0 && moved && std::isfinite(tau_min)) {
    utils::logmesg(
        lmp,
        "pair squeeze/powerlaw: step {}: smallest pair relaxation time tau_min = {:.4g}; explicit "
        "steps are free of overshoot for dt < tau_min and stable for dt < 2 tau_min; "
        "dt = {:.4g} = {:.3g} tau_min{}\n",
        update->ntimestep, tau_min, dt, dt / tau_min, stable ? " (stable mode on)" : "");
  }
  if (moved) tau_reported = tau_min;
  if (!stable && !dt_warned && dt > tau_min) {
    if (comm->me == 0)
      error->warning(
          FLERR,
          "pair squeeze/powerlaw: time step {:.4g} is above the smallest pair relaxation time "
          "tau_min = {:.4g} at step {} (overshoot above tau_min, instability above 2 tau_min): "
          "reduce the time step, raise smin or vreg, or use pair_style squeeze/powerlaw ... stable "
          "yes",
          dt, tau_min, update->ntimestep);
    dt_warned = true;
  }
}
