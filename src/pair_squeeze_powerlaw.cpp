/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw.
   SPDX-License-Identifier: GPL-2.0-or-later

   The physics is in squeeze_core.h and squeeze_pair.h; this file parses commands, hoists the
   per-type-pair constants into squeeze::PairParams (init_one) and dispatches once per compute()
   to a loop templated on the evaluation form, the virial flag and newton, whose body is
   squeeze::partner_forces() (squeeze_pair_loop.h), as the Kokkos style's is. The diagnostics are in
   pair_squeeze_powerlaw_diagnostics.cpp, the coefficient, restart and data files in
   pair_squeeze_powerlaw_files.cpp; the stable mode is its fix's (fix_squeeze_stable.h).
------------------------------------------------------------------------- */

#include "pair_squeeze_powerlaw.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_deform.h"
#include "fix_squeeze_stable.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "squeeze_compat.h"
#include "squeeze_dispatch.h"
#include "squeeze_pair_loop.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using squeeze::FilmMode;
using squeeze::FormKind;

static const char cite_squeeze_powerlaw[] =
    "pair squeeze/powerlaw command: the force (Xu, Huang, Li 2002) and its fits (Huang, Xu "
    "2002)\n\n"
    "@Article{Xu2002,\n"
    " author = {Yong Xu and Wenbin Huang and Hongyan Li},\n"
    " title = {Normal viscous force of squeeze flow of power-law fluid between spheres},\n"
    " journal = {Transactions of the Chinese Society of Agricultural Engineering},\n"
    " year = 2002, volume = 18, number = 2, pages = {1--4}\n}\n\n"
    "@Article{Huang2002,\n"
    " author = {Wenbin Huang and Yong Xu},\n"
    " title = {A high efficiency algorithm of squeeze force in squeeze flow with power-law fluid "
    "between spheres},\n"
    " year = 2002\n}\n\n";

/* ---------------------------------------------------------------------- */

PairSqueezePowerlaw::PairSqueezePowerlaw(LAMMPS *lmp) :
    Pair(lmp), form_given(false), kind(FormKind::OCTAVE), K(nullptr), nflow(nullptr),
    gapcut(nullptr), smin_in(nullptr), vreg_in(nullptr), film_value(nullptr), film_mode(nullptr),
    maxrad(nullptr), atom_ntypes(0), pow_kind(squeeze::PowKind::GENERAL),
    fma_loop(squeeze::host_has_fma()), stable(false), stable_tol(1e-10), stable_iter(50),
    stable_all(false), stable_serial(StableSerial::AUTO), vreg_auto_any(false), shares_build(-1),
    check_every(1000), diagnose_next(true), dt_warned(false), tau_min(INFINITY), tau_reported(0.0),
    outside_run(0.0), outside_all(0.0), outside_cmin(INFINITY), outside_cmax(0.0),
    outside_warned(false), announce(true)
{
  nextra = 2;    // compute pair: tau_min, dt / tau_min
  pvector = new double[nextra];
  pvector[0] = INFINITY;
  pvector[1] = 0.0;
  comm_forward = comm_reverse = 1;    // the partner counts of vreg auto
  single_enable = 1;
  restartinfo = 1;
  writedata = 1;
  reinitflag = 1;    // fix adapt of K and n
  if (lmp->citeme) lmp->citeme->add(cite_squeeze_powerlaw);
}

PairSqueezePowerlaw::~PairSqueezePowerlaw()
{
  // the summary at the end of the simulation (the pair style outlives its runs)
  if (!copymode && outside_all > 0.0 && comm->me == 0)
    utils::logmesg(
        lmp,
        "pair squeeze/powerlaw: in all runs {:.0f} pair evaluations of form {} at the "
        "sampled steps (run set-up and every check steps) fell outside its c range [{}, {}] "
        "(c seen from {:.4g} to {:.4g}); f was continued there\n",
        outside_all, squeeze::form_name(kind), file.c_min, file.c_max, outside_cmin, outside_cmax);
  delete[] pvector;
  if (!copymode && modify->find_fix(stable_fix_id()) >= 0) modify->delete_fix(stable_fix_id());
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(K);
    memory->destroy(nflow);
    memory->destroy(gapcut);
    memory->destroy(smin_in);
    memory->destroy(vreg_in);
    memory->destroy(film_value);
    memory->destroy(film_mode);
    delete[] maxrad;
  }
}

void PairSqueezePowerlaw::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(K, n + 1, n + 1, "pair:K");
  memory->create(nflow, n + 1, n + 1, "pair:n");
  memory->create(gapcut, n + 1, n + 1, "pair:gapcut");
  memory->create(smin_in, n + 1, n + 1, "pair:smin");
  memory->create(vreg_in, n + 1, n + 1, "pair:vreg");
  memory->create(film_value, n + 1, n + 1, "pair:film_value");
  memory->create(film_mode, n + 1, n + 1, "pair:film_mode");
  maxrad = new double[n + 1];
  for (int i = 0; i <= n; i++) maxrad[i] = 0.0;
}

/* ----------------------------------------------------------------------
   compute: one dispatch to the templated loop
------------------------------------------------------------------------- */

void PairSqueezePowerlaw::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (neighbor->ago == 0) check_radii_against_cutoff();

  if (vreg_auto_any && !implicit_now() && shares_stale()) count_partners();
  // Stable mode in dynamics: no force here; fix SQUEEZE_STABLE adds the implicit ones
  // (stable_step) once every other force is known.
  if (!implicit_now()) {
    const bool newton = force->newton_pair != 0;
    squeeze::with_form(kind, pow_kind, [&](auto form, auto pow) {
      squeeze::with_cap(vreg_auto_any, [&](auto cap) {
        constexpr FormKind KIND = decltype(form)::value;
        constexpr squeeze::PowKind POW = decltype(pow)::value;
        constexpr bool CAP = decltype(cap)::value;
        if (evflag) {
          if (newton)
            eval<KIND, POW, CAP, 1, 1>();
          else
            eval<KIND, POW, CAP, 1, 0>();
        } else {
          if (newton)
            eval<KIND, POW, CAP, 0, 1>();
          else
            eval<KIND, POW, CAP, 0, 0>();
        }
      });
    });
  }

  if (vflag_fdotr) virial_fdotr_compute();

  if (diagnose_next || (check_every > 0 && update->ntimestep % check_every == 0)) diagnose();
}

template <FormKind KIND, squeeze::PowKind POW, bool CAP, int EVFLAG, int NEWTON_PAIR>
void PairSqueezePowerlaw::eval()
{
#ifdef SQUEEZE_FMA_CLONE
  // the default form only (the paper forms and `exact` are for comparisons)
  if (KIND == FormKind::OCTAVE && fma_loop) return eval_fma<KIND, POW, CAP, EVFLAG, NEWTON_PAIR>();
#endif
  eval_loop<KIND, POW, CAP, EVFLAG, NEWTON_PAIR>();
}

#ifdef SQUEEZE_FMA_CLONE
template <FormKind KIND, squeeze::PowKind POW, bool CAP, int EVFLAG, int NEWTON_PAIR>
SQUEEZE_TARGET_FMA void PairSqueezePowerlaw::eval_fma()
{
  eval_loop<KIND, POW, CAP, EVFLAG, NEWTON_PAIR>();
}
#endif

// one body for both: eval_fma() must inline it to compile it for its target
#ifdef SQUEEZE_FMA_CLONE
#define SQUEEZE_EVAL_LOOP inline __attribute__((always_inline))
#else
#define SQUEEZE_EVAL_LOOP inline
#endif
template <FormKind KIND, squeeze::PowKind POW, bool CAP, int EVFLAG, int NEWTON_PAIR>
SQUEEZE_EVAL_LOOP void PairSqueezePowerlaw::eval_loop()
{
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int *const *const firstneigh = list->firstneigh;
  const int stride = atom_ntypes + 1;

  // atom i's partners as squeeze::partner_forces() reads them (squeeze_pair_loop.h)
  struct Partners {
    PairSqueezePowerlaw *pair;
    const double *const *xs, *const *vs;
    double *const *fs;
    const double *radii, *share;
    const int *types;
    const int *jlist;
    const squeeze::PairParams *row;
    int i, nlocal;
    double dt;

    int j(int jj) const { return jlist[jj] & NEIGHMASK; }
    double x(int j, int d) const { return xs[j][d]; }
    double v(int j, int d) const { return vs[j][d]; }
    double radius(int j) const { return radii[j]; }
    const squeeze::PairParams &params(int j) const { return row[types[j]]; }
    double inv_stop_rate(const squeeze::PairParams &p, int j) const
    {
      return p.vreg_auto ? squeeze::inv_stop_rate_for(p, share[i], share[j], dt) : 0.0;
    }
    void add(int j, const double *fij, const double *del) const
    {
      if (NEWTON_PAIR || j < nlocal) {
        fs[j][0] -= fij[0];
        fs[j][1] -= fij[1];
        fs[j][2] -= fij[2];
      }
      if (EVFLAG)
        pair->ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, 0.0, 0.0, fij[0], fij[1], fij[2], del[0],
                           del[1], del[2]);
    }
  };
  // shares: counted by compute() where vreg auto is used
  Partners partners{this,       atom->x, atom->v, atom->f, atom->radius, shares.data(),
                    atom->type, nullptr, nullptr, 0,       atom->nlocal, update->dt};

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    partners.i = i;
    partners.jlist = firstneigh[i];
    partners.row = params.data() + atom->type[i] * stride;
    const double *const xi = atom->x[i], *const vi = atom->v[i];
    squeeze::partner_forces<KIND, POW, CAP, 64>(partners, xi[0], xi[1], xi[2], vi[0], vi[1], vi[2],
                                                atom->radius[i], numneigh[i], atom->f[i]);
  }
}

/* ----------------------------------------------------------------------
   stable mode (its fix: fix_squeeze_stable.h) and the partner counts of vreg auto
------------------------------------------------------------------------- */

bool PairSqueezePowerlaw::implicit_now() const
{
  return stable && update->whichflag == 1;
}

// the stable mode's fix (the Kokkos style makes its device variant), added without a suffix
FixSqueezeStable *PairSqueezePowerlaw::add_stable_fix()
{
  return static_cast<FixSqueezeStable *>(
      modify->add_fix(stable_fix_id() + " all SQUEEZE_STABLE", 0));
}

// (no list yet, as for single() before a run: the atoms only)
PairSqueezePowerlaw::HostAtoms PairSqueezePowerlaw::host_atoms() const
{
  return HostAtoms{atom->x,
                   atom->v,
                   atom->f,
                   list ? list->ilist : nullptr,
                   atom->radius,
                   atom->rmass_flag ? atom->rmass : nullptr,
                   atom->mass,
                   shares.data(),
                   static_cast<int>(shares.size()),
                   atom->type,
                   list ? list->firstneigh : nullptr,
                   list ? list->numneigh : nullptr,
                   params.data(),
                   atom_ntypes + 1};
}

// The counts hold from one neighbour-list build to the next (ghost indices and the list are
// fixed in between): counted again after a build
bool PairSqueezePowerlaw::shares_stale() const
{
  return shares_build != neighbor->ncalls ||
      static_cast<int>(shares.size()) != atom->nlocal + atom->nghost;
}

// z / m per atom (the inverse of its mass share m / z), z its vreg-auto pairs within gapcut +
// skin now, at a neighbour-list build, counted where the pair is listed, summed on the owner
// (newton on) and sent to the ghosts. Until the next build no pair moves closer by more than the
// skin, so every pair that enters gapcut is among them: z bounds the capped pairs of the atom at
// every step (a count inside gapcut at each step would be exact, at the price of a pass over the
// list every step: 10 to 70% of the pair time on a suspension).
void PairSqueezePowerlaw::count_partners()
{
  shares_build = neighbor->ncalls;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const bool newton = force->newton_pair != 0;
  shares.assign(nall, 0.0);    // the counts z first
  const HostAtoms atoms = host_atoms();
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    squeeze::atom_capped_partners(atoms, i, neighbor->skin, [&](int j) {
      shares[i] += 1.0;
      if (newton || j < nlocal) shares[j] += 1.0;
    });
  }
  if (newton) exchange(shares.data(), 1, false);
  exchange(shares.data(), 1, true);
  for (int i = 0; i < nall; i++) shares[i] = squeeze::inverse_mass_share(atoms.mass(i), shares[i]);
}

// the partner counts' exchanges (width 1): GhostExchange's pack functions
int PairSqueezePowerlaw::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  return ghosts.pack_forward(n, list_, buf);
}

void PairSqueezePowerlaw::unpack_forward_comm(int n, int first, double *buf)
{
  ghosts.unpack_forward(n, first, buf);
}

int PairSqueezePowerlaw::pack_reverse_comm(int n, int first, double *buf)
{
  return ghosts.pack_reverse(n, first, buf);
}

void PairSqueezePowerlaw::unpack_reverse_comm(int n, int *list_, double *buf)
{
  ghosts.unpack_reverse(n, list_, buf);
}

// The neighbour cutoff holds for radii up to maxrad[type] (set at init). A particle that grew
// beyond it could miss partners: stop rather than lose forces silently.
void PairSqueezePowerlaw::check_radii_against_cutoff()
{
  const double *radius = atom->radius;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++)
    if (radius[i] > maxrad[type[i]])
      error->one(
          FLERR,
          "pair squeeze/powerlaw: atom {} of type {} has radius {}, above the radius {} that the "
          "neighbour cutoff was set for at the start of the run; end the run (the next run "
          "recomputes the cutoff from the radii present)",
          atom->tag[i], type[i], radius[i], maxrad[type[i]]);
}

/* ----------------------------------------------------------------------
   pair_style squeeze/powerlaw [coeffs FILE] [form NAME] [stable yes|no] [stable_tol X]
     [stable_iter N] [stable_pairs stiff|all] [stable_serial auto|yes|no] [check N]
------------------------------------------------------------------------- */

void PairSqueezePowerlaw::settings(int narg, char **arg)
{
  coeff_request.clear();
  form_given = false;
  stable = false;
  stable_tol = 1e-10;
  stable_iter = 50;
  stable_all = false;
  stable_serial = StableSerial::AUTO;
  check_every = 1000;
  kind = FormKind::OCTAVE;
  int iarg = 0;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg)
      squeeze_compat::missing_args(lmp, FLERR, "pair_style squeeze/powerlaw " + key);
    if (key == "coeffs") {
      coeff_request = arg[iarg + 1];
    } else if (key == "form") {
      std::string failure;
      try {
        kind = squeeze::parse_form_name(arg[iarg + 1]);
      } catch (std::exception &e) {
        failure = e.what();
      }
      if (!failure.empty()) error->all(FLERR, "pair_style squeeze/powerlaw: form: {}", failure);
      form_given = true;
    } else if (key == "stable") {
      stable = squeeze_compat::logical(lmp, "pair_style squeeze/powerlaw", key, arg[iarg + 1]);
    } else if (key == "stable_tol") {
      stable_tol = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(stable_tol > 0.0 && stable_tol < 1.0))
        error->all(FLERR, "pair_style squeeze/powerlaw: stable_tol must be in (0, 1), got {}",
                   arg[iarg + 1]);
    } else if (key == "stable_iter") {
      stable_iter = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (stable_iter < 1)
        error->all(
            FLERR,
            "pair_style squeeze/powerlaw: stable_iter must be >= 1 Newton iterations, got {}",
            arg[iarg + 1]);
    } else if (key == "stable_pairs") {
      const std::string which = arg[iarg + 1];
      if (which != "stiff" && which != "all")
        error->all(FLERR,
                   "pair_style squeeze/powerlaw: stable_pairs must be stiff (only the pairs the "
                   "explicit step cannot take are solved together) or all, got {}",
                   which);
      stable_all = which == "all";
    } else if (key == "stable_serial") {
      const std::string which = arg[iarg + 1];
      if (which == "auto")
        stable_serial = StableSerial::AUTO;
      else if (which == "yes")
        stable_serial = StableSerial::YES;
      else if (which == "no")
        stable_serial = StableSerial::NO;
      else
        error->all(FLERR,
                   "pair_style squeeze/powerlaw: stable_serial must be auto, yes or no (the kk "
                   "style's solve in order on one host thread), got {}",
                   which);
    } else if (key == "check") {
      check_every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (check_every < 0)
        error->all(
            FLERR,
            "pair_style squeeze/powerlaw: check must be >= 0 steps (0: at set-up only), got {}",
            check_every);
    } else {
      error->all(
          FLERR,
          "pair_style squeeze/powerlaw: unknown keyword {}, expected coeffs FILE, form NAME, "
          "stable yes/no, stable_tol X, stable_iter N, stable_pairs stiff/all, stable_serial "
          "auto/yes/no or check N",
          key);
    }
    iarg += 2;
  }
  read_coefficients();
  announce = true;
}

/* ----------------------------------------------------------------------
   pair_coeff I J K n gapcut [film immersed | film radius B | film ratio x] [smin S] [vreg V]
------------------------------------------------------------------------- */

void PairSqueezePowerlaw::coeff(int narg, char **arg)
{
  if (narg < 5)
    error->all(
        FLERR,
        "pair_coeff squeeze/powerlaw: expected I J K n gapcut [film immersed | film radius B | "
        "film ratio x] [smin S] [vreg V], got {} arguments",
        narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const double K_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double n_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double gapcut_one = utils::numeric(FLERR, arg[4], false, lmp);
  if (!(K_one >= 0.0))
    error->all(FLERR, "pair_coeff squeeze/powerlaw: consistency K must be >= 0, got {}", K_one);
  if (!(n_one >= 0.0))
    error->all(FLERR, "pair_coeff squeeze/powerlaw: flow index n must be >= 0, got {}", n_one);
  if (!(gapcut_one > 0.0))
    error->all(FLERR, "pair_coeff squeeze/powerlaw: gapcut must be > 0, got {}", gapcut_one);

  int mode = static_cast<int>(FilmMode::IMMERSED);
  double fvalue = 0.0, smin_one = -1.0, vreg_one = VREG_DEFAULT;    // smin -1: default
  int iarg = 5;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "film") {
      if (iarg + 1 >= narg)
        error->all(FLERR, "pair_coeff squeeze/powerlaw: film needs immersed, radius B or ratio x");
      const std::string how = arg[iarg + 1];
      if (how == "immersed") {
        mode = static_cast<int>(FilmMode::IMMERSED);
        iarg += 2;
      } else if (how == "radius" || how == "ratio") {
        if (iarg + 2 >= narg)
          squeeze_compat::missing_args(lmp, FLERR, "pair_coeff squeeze/powerlaw film " + how);
        fvalue = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        if (!(fvalue > 0.0))
          error->all(FLERR, "pair_coeff squeeze/powerlaw: film {} must be > 0, got {}", how,
                     fvalue);
        mode = static_cast<int>(how == "radius" ? FilmMode::RADIUS : FilmMode::RATIO);
        iarg += 3;
      } else {
        error->all(FLERR,
                   "pair_coeff squeeze/powerlaw: film {}: expected immersed, radius B or ratio x",
                   how);
      }
    } else if (key == "smin") {
      if (iarg + 1 >= narg)
        squeeze_compat::missing_args(lmp, FLERR, "pair_coeff squeeze/powerlaw smin");
      smin_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(smin_one >= 0.0 && smin_one <= gapcut_one))
        error->all(FLERR, "pair_coeff squeeze/powerlaw: smin must be in [0, gapcut = {}], got {}",
                   gapcut_one, smin_one);
      iarg += 2;
    } else if (key == "vreg") {
      if (iarg + 1 >= narg)
        squeeze_compat::missing_args(lmp, FLERR, "pair_coeff squeeze/powerlaw vreg");
      if (strcmp(arg[iarg + 1], "auto") == 0) {
        vreg_one = VREG_AUTO;
      } else {
        vreg_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(vreg_one >= 0.0))
          error->all(FLERR, "pair_coeff squeeze/powerlaw: vreg must be >= 0 or auto, got {}",
                     vreg_one);
      }
      iarg += 2;
    } else {
      error->all(FLERR,
                 "pair_coeff squeeze/powerlaw: unknown keyword {}, expected film, smin or vreg",
                 key);
    }
  }

  film_form_for(n_one);    // n must be in the file: fail here, at the command that names it
  announce = true;

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      K[i][j] = K_one;
      nflow[i][j] = n_one;
      gapcut[i][j] = gapcut_one;
      smin_in[i][j] = smin_one;
      vreg_in[i][j] = vreg_one;
      film_mode[i][j] = mode;
      film_value[i][j] = fvalue;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairSqueezePowerlaw::init_style()
{
  if (!atom->radius_flag)
    error->all(FLERR,
               "pair squeeze/powerlaw requires atom attribute radius (atom_style sphere), atom "
               "style {} has none",
               atom->atom_style);
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "pair squeeze/powerlaw requires ghost atoms to carry velocities: add 'comm_modify "
               "vel yes'");

  if (!atom->rmass_flag && !atom->mass_setflag)
    error->all(
        FLERR,
        "pair squeeze/powerlaw needs per-atom or per-type masses (for its relaxation times)");

  squeeze_compat::request_half_list(this, neighbor, instance_me);

  // the squeeze force acts on the velocity difference of two spheres; across a periodic boundary
  // of a sheared box that difference is right only when fix deform remaps velocities (as for
  // pair lubricate)
  for (auto *fix : squeeze_compat::fixes_by_style(modify, "^deform")) {
    if (static_cast<FixDeform *>(fix)->remapflag != Domain::V_REMAP)
      error->all(FLERR,
                 "pair squeeze/powerlaw: fix {} (deform) must use 'remap v', so that velocities of "
                 "atoms across the periodic boundary of the sheared box are relative to the flow",
                 fix->id);
  }

  // stable mode: the internal fix goes last, so that its post_force() sees every other force
  if (modify->find_fix(stable_fix_id()) >= 0) modify->delete_fix(stable_fix_id());
  stable_fix = nullptr;
  if (stable) {
    // minimisation: plain forces (compute() adds them; the fix acts in dynamics only)
    if (utils::strmatch(update->integrate_style, "^respa"))
      error->all(
          FLERR,
          "pair_style squeeze/powerlaw: stable yes cannot be combined with run_style {}: the "
          "implicit step needs every force of the step at once; use run_style verlet",
          update->integrate_style);
    // one fix per pair-style instance (hybrid/overlay may hold several), told its pair directly
    stable_fix = add_stable_fix();
    stable_fix->attach(this);
  }

  // a new run: report the stiffness at its set-up, warn again if needed
  diagnose_next = true;
  outside_run = 0.0;
  outside_warned = false;
  dt_warned = false;
  tau_reported = 0.0;

  // largest radius per type, now and as announced by fix pour / fix deposit (particles to come);
  // recomputed at every init (run, minimize), checked at every reneighbouring
  const int nt = atom->ntypes;
  std::vector<double> local(nt + 1, 0.0);
  for (auto *fix : squeeze_compat::fixes_by_style(modify, "^(pour|deposit)")) {
    for (int t = 1; t <= nt; t++) {
      int itype = t;
      auto *r = static_cast<double *>(fix->extract("radius", itype));
      if (r) local[t] = MAX(local[t], *r);
    }
  }
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(&local[1], &maxrad[1], nt, MPI_DOUBLE, MPI_MAX, world);
  std::vector<double> local_min(nt + 1, INFINITY);
  for (int i = 0; i < atom->nlocal; i++)
    local_min[atom->type[i]] = MIN(local_min[atom->type[i]], atom->radius[i]);
  minrad.assign(nt + 1, INFINITY);
  MPI_Allreduce(&local_min[1], &minrad[1], nt, MPI_DOUBLE, MPI_MIN, world);

  atom_ntypes = nt;
  params.assign(static_cast<std::size_t>(nt + 1) * (nt + 1), squeeze::PairParams());
}

// An unlike type pair without pair_coeff: one fluid fills the gap, so it takes the like pairs'
// fluid (K, n, film, vreg) where both types have the same one, and mixes only the lengths gapcut
// and smin by pair_modify mix; two different fluids cannot be mixed.
void PairSqueezePowerlaw::mix_coefficients(int i, int j)
{
  if (!setflag[i][i] || !setflag[j][j])
    error->all(
        FLERR,
        "pair_coeff squeeze/powerlaw: no coefficients for type pair {} {}, and none for {} {} "
        "and {} {} to mix them from",
        i, j, i, i, j, j);
  if (K[i][i] != K[j][j] || nflow[i][i] != nflow[j][j] || film_mode[i][i] != film_mode[j][j] ||
      film_value[i][i] != film_value[j][j] || vreg_in[i][i] != vreg_in[j][j])
    error->all(
        FLERR,
        "pair_coeff squeeze/powerlaw: type pair {} {} has no coefficients and types {} and {} have "
        "different fluids (K {} and {}, n {} and {}, or film or vreg differ), which cannot be "
        "mixed: give pair_coeff {} {} K n gapcut ...",
        i, j, i, j, K[i][i], K[j][j], nflow[i][i], nflow[j][j], i, j);
  K[i][j] = K[i][i];
  nflow[i][j] = nflow[i][i];
  film_mode[i][j] = film_mode[i][i];
  film_value[i][j] = film_value[i][i];
  vreg_in[i][j] = vreg_in[i][i];
  gapcut[i][j] = mix_distance(gapcut[i][i], gapcut[j][j]);
  auto resolved_smin = [&](int t) {
    return smin_in[t][t] >= 0.0 ? smin_in[t][t] : SMIN_DEFAULT_FRACTION * gapcut[t][t];
  };
  smin_in[i][j] = (smin_in[i][i] < 0.0 && smin_in[j][j] < 0.0)
      ? -1.0    // both default: the default fraction of the mixed gapcut
      : mix_distance(resolved_smin(i), resolved_smin(j));
}

// The lubrication integral assumes the film lies on the sphere caps facing each other: a film
// radius beyond the smaller sphere's radius is outside the theory (warned at each init).
void PairSqueezePowerlaw::warn_if_film_exceeds_spheres(int i, int j)
{
  if (comm->me != 0 || minrad.size() <= static_cast<std::size_t>(MAX(i, j))) return;
  const double smaller = MIN(minrad[i], minrad[j]);
  if (!(smaller < INFINITY)) return;    // no atoms of these types yet
  const auto mode = static_cast<FilmMode>(film_mode[i][j]);
  if (mode == FilmMode::RADIUS && film_value[i][j] > smaller)
    error->warning(
        FLERR,
        "pair_coeff squeeze/powerlaw {} {}: film radius {} exceeds the smallest sphere radius "
        "{} of these types; the squeeze law assumes the film within the facing caps",
        i, j, film_value[i][j], smaller);
  else if (mode == FilmMode::RATIO && film_value[i][j] > 1.0)
    error->warning(
        FLERR,
        "pair_coeff squeeze/powerlaw {} {}: film ratio {} > 1 puts the film radius beyond the "
        "effective radius R of the pair, and so beyond the smaller sphere",
        i, j, film_value[i][j]);
}

double PairSqueezePowerlaw::init_one(int i, int j)
{
  if (setflag[i][j] == 0) mix_coefficients(i, j);

  squeeze::PairParams p;
  p.n = nflow[i][j];
  // K in the unit style's viscosity unit x time^(n-1): K V^n L^(2-n) is then viscosity x
  // velocity x length, which vxmu2f turns into force as for pair lubricate (1 for lj, si, cgs)
  p.prefactor = squeeze::force_prefactor(K[i][j], p.n) * force->vxmu2f;
  p.gapcut = gapcut[i][j];
  p.smin = smin_in[i][j] >= 0.0 ? smin_in[i][j] : SMIN_DEFAULT_FRACTION * gapcut[i][j];
  // vreg: as given, or auto (the default for n < 1: see squeeze::pair_force), or 0 (n >= 1)
  p.set_vreg(vreg_in[i][j] >= 0.0 ? vreg_in[i][j] : 0.0);
  p.vreg_auto = (vreg_in[i][j] == VREG_AUTO || (vreg_in[i][j] == VREG_DEFAULT && p.n < 1.0)) ? 1
                                                                                             : 0;
  switch (static_cast<FilmMode>(film_mode[i][j])) {
    case FilmMode::IMMERSED:
      p.film_abs = 0.0;
      p.film_rel = 1.0;
      break;
    case FilmMode::RADIUS:
      p.film_abs = film_value[i][j];
      p.film_rel = 0.0;
      break;
    case FilmMode::RATIO:
      p.film_abs = 0.0;
      p.film_rel = film_value[i][j];
      break;
  }
  warn_if_film_exceeds_spheres(i, j);
  p.form = film_form_for(p.n);
  params[i * (atom_ntypes + 1) + j] = p;
  params[j * (atom_ntypes + 1) + i] = p;

  // x^n specialisation, only when every type pair shares one special n; redone at every
  // init_one, since fix adapt may change n through reinit()
  pow_kind = squeeze::pow_kind_for(p.n);
  for (int a = 1; a <= atom_ntypes; a++)
    for (int b = a; b <= atom_ntypes; b++)
      if (setflag[a][b] && squeeze::pow_kind_for(nflow[a][b]) != pow_kind)
        pow_kind = squeeze::PowKind::TABLE;
  vreg_auto_any = false;
  for (int a = 1; a <= atom_ntypes; a++)
    for (int b = a; b <= atom_ntypes; b++)
      if (setflag[a][b] && params[a * (atom_ntypes + 1) + b].vreg_auto) vreg_auto_any = true;

  K[j][i] = K[i][j];
  nflow[j][i] = nflow[i][j];
  gapcut[j][i] = gapcut[i][j];
  smin_in[j][i] = smin_in[i][j];
  vreg_in[j][i] = vreg_in[i][j];
  film_mode[j][i] = film_mode[i][j];
  film_value[j][i] = film_value[i][j];
  // Pair::init() ends with the pair (ntypes, ntypes): all params are set
  if (announce && i == atom_ntypes && j == atom_ntypes) {
    announce_coefficients();
    announce = false;
  }
  return maxrad[i] + maxrad[j] + gapcut[i][j];
}

/* ----------------------------------------------------------------------
   single pair for compute pair/local: F_i = fforce * (x_i - x_j), no energy
------------------------------------------------------------------------- */

double PairSqueezePowerlaw::single(int i, int j, int itype, int jtype, double rsq,
                                   double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  fforce = 0.0;
  const squeeze::PairParams &p = params[itype * (atom_ntypes + 1) + jtype];
  const double radi = atom->radius[i], radj = atom->radius[j];
  const double reach = radi + radj + p.gapcut;
  if (rsq > reach * reach) return 0.0;
  double **x = atom->x, **v = atom->v;
  double dvdx = 0.0;
  for (int d = 0; d < 3; d++) dvdx += (v[i][d] - v[j][d]) * (x[i][d] - x[j][d]);
  const double r = std::sqrt(rsq);
  // the partner counts of the last force evaluation (none yet: the pair alone)
  const HostAtoms atoms = host_atoms();
  const double inv_stop = squeeze::inv_stop_rate_for(p, atoms.share(i), atoms.share(j), update->dt);
  squeeze::with_form(kind, squeeze::PowKind::GENERAL, [&](auto form, auto) {
    fforce = squeeze::pair_fpair<decltype(form)::value>(p, r, radi, radj, dvdx, inv_stop);
  });
  return 0.0;
}

void *PairSqueezePowerlaw::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "K") == 0) return (void *) K;
  if (strcmp(str, "n") == 0) return (void *) nflow;
  dim = 0;
  if (strcmp(str, "tau_min") == 0) return (void *) &tau_min;
  // stable mode: the solves of this run that did not converge
  if (strcmp(str, "stable_unconverged") == 0)
    return stable_fix ? (void *) &stable_fix->unconverged_run : (void *) &no_unconverged;
  // paper forms: pair evaluations outside the file's c range, this run and in all
  if (strcmp(str, "outside_run") == 0) return (void *) &outside_run;
  if (strcmp(str, "outside_all") == 0) return (void *) &outside_all;
  if (strcmp(str, "outside_cmin") == 0) return (void *) &outside_cmin;
  if (strcmp(str, "outside_cmax") == 0) return (void *) &outside_cmax;
  return nullptr;
}

double PairSqueezePowerlaw::memory_usage()
{
  double bytes = Pair::memory_usage();
  bytes += static_cast<double>(params.size()) * sizeof(squeeze::PairParams);
  for (const auto &s : stores)
    bytes += static_cast<double>(s->cells.size() + s->power.size()) * sizeof(double);
  return bytes;
}
