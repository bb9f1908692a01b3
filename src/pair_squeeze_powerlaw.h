/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw, the squeeze-flow (lubrication) force between
   spheres in a power-law fluid. Thin LAMMPS glue over squeeze_core.h / squeeze_pair.h (physics)
   and squeeze_coeffs.h (coefficient files).
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(squeeze/powerlaw,PairSqueezePowerlaw);
// clang-format on
#else

#ifndef LMP_PAIR_SQUEEZE_POWERLAW_H
#define LMP_PAIR_SQUEEZE_POWERLAW_H

#include "pair.h"
#include "squeeze_coeffs.h"
#include "squeeze_dispatch.h"
#include "squeeze_exchange.h"
#include "squeeze_partner_passes.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class PairSqueezePowerlaw : public Pair {
 public:
  PairSqueezePowerlaw(class LAMMPS *);
  ~PairSqueezePowerlaw() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // read access for tests and the Kokkos style
  const squeeze::PairParams &pair_params(int i, int j) const
  {
    return params[i * (atom_ntypes + 1) + j];
  }
  squeeze::FormKind form_kind() const { return kind; }
  // what the stable mode's fix reads: the parameters of type pair (i, j) at i * type_stride() + j,
  // the power of x^n, the solver's settings
  const squeeze::PairParams *type_params() const { return params.data(); }
  int type_stride() const { return atom_ntypes + 1; }
  squeeze::PowKind power_kind() const { return pow_kind; }
  squeeze::ImplicitSettings stable_settings() const
  {
    squeeze::ImplicitSettings set;
    set.tol = stable_tol;
    set.max_newton = stable_iter;
    set.stiff_only = !stable_all;
    return set;
  }
  // The atoms and this style's (half) neighbour list in host memory, as the per-atom passes of
  // squeeze_partner_passes.h read them: the CPU style's and its stable fix's loops
  struct HostAtoms {
    const double *const *xs, *const *vs;
    double *const *fs;
    const int *ilists;
    const double *radii, *rmass, *type_mass, *shares;
    int nshares;
    const int *types;
    const int *const *firstneigh;
    const int *numneighs;
    const squeeze::PairParams *par;
    int stride;
    int numneigh(int i) const { return numneighs[i]; }
    int neighbor(int i, int jj) const { return firstneigh[i][jj] & NEIGHMASK; }
    double x(int i, int d) const { return xs[i][d]; }
    double v(int i, int d) const { return vs[i][d]; }
    double &f(int i, int d) const { return fs[i][d]; }
    int atom(int ii) const { return ilists[ii]; }    // the list's ii-th atom
    double radius(int i) const { return radii[i]; }
    double mass(int i) const { return rmass ? rmass[i] : type_mass[types[i]]; }
    // the partner counts of the last count (none yet: the pair alone, 1 / m)
    double share(int i) const { return i < nshares ? shares[i] : 1.0 / mass(i); }
    const squeeze::PairParams &params(int i, int j) const
    {
      return par[types[i] * stride + types[j]];
    }
    bool listed_twice(int, int) const { return false; }
  };
  HostAtoms host_atoms() const;
  // stable_serial: whether the kk style's solve runs in order on one host thread (auto: with one
  // thread, or below STABLE_SERIAL_PAIRS pairs inside gapcut on every rank); the CPU style's
  // always does
  enum class StableSerial { AUTO = 0, YES = 1, NO = 2 };    // (restart files: these values)
  StableSerial stable_serial_mode() const { return stable_serial; }
  static constexpr int STABLE_SERIAL_PAIRS = 30000;

  // vreg as stored per type pair: >= 0 a speed; VREG_AUTO: the linear law below the speed at
  // which the pair would stop within one step (squeeze::pair_force); VREG_DEFAULT: auto for
  // n < 1, 0 for n >= 1
  static constexpr double VREG_DEFAULT = -1.0;
  static constexpr double VREG_AUTO = -2.0;
  // smin when pair_coeff gives none: this fraction of gapcut
  static constexpr double SMIN_DEFAULT_FRACTION = 1e-6;

 protected:
  // settings: where the coefficients come from
  std::string coeff_request;    // file name as given (empty: the shipped default for the form)
  std::string coeff_path;       // resolved path that was read (empty for form exact)
  bool form_given;              // a form keyword was given
  squeeze::FormKind kind;       // form evaluated: the file's, or EXACT
  squeeze::CoeffFile file;      // all entries of the file (small), to resolve pair_coeff n values
  std::vector<std::unique_ptr<squeeze::FilmFormStore>> stores;    // one per n in use

  // per type pair, as given by pair_coeff (restart and data files carry these)
  double **K, **nflow, **gapcut, **smin_in, **vreg_in, **film_value;
  int **film_mode;
  double *maxrad;                // per type: largest radius now or announced by fix pour/deposit
  std::vector<double> minrad;    // per type: smallest radius at init (film radius warning)

  // per type pair, derived in init_one: what the kernel reads, row-major (ntypes+1)^2
  std::vector<squeeze::PairParams> params;
  int atom_ntypes;

  void allocate();
  void read_coefficients();
  std::string locate_coefficient_file(const std::string &name, std::string &missing);
  void broadcast_string(std::string &s);
  const squeeze::FilmForm &film_form_for(double n);
  std::string pair_coeff_line(int i, int j) const;
  void check_radii_against_cutoff();
  void mix_coefficients(int i, int j);
  void warn_if_film_exceeds_spheres(int i, int j);
  squeeze::PowKind pow_kind;    // x^n evaluation, chosen in init for the n values in use
  // CAP: vreg auto's cap is tested (some type pair has vreg auto)
  template <squeeze::FormKind KIND, squeeze::PowKind POW, bool CAP, int EVFLAG, int NEWTON_PAIR>
  void eval();
  // eval()'s body, compiled as the build asks and, where x86-64 allows, for AVX2 with FMA: the
  // loop that eval() picks for this CPU (fma_loop)
  template <squeeze::FormKind KIND, squeeze::PowKind POW, bool CAP, int EVFLAG, int NEWTON_PAIR>
  void eval_loop();
  template <squeeze::FormKind KIND, squeeze::PowKind POW, bool CAP, int EVFLAG, int NEWTON_PAIR>
  void eval_fma();
  bool fma_loop;

  // stable mode (pair_style ... stable yes): after all other forces, one coupled implicit step
  // of all pairs' dampers, by the internal fix SQUEEZE_STABLE (fix_squeeze_stable.h); in
  // dynamics compute() then adds no lubrication force
  bool stable;
  double stable_tol;            // relative residual of the solve
  int stable_iter;              // Newton iterations per solve
  bool stable_all;              // stable_pairs all: every pair coupled (default stiff: the split)
  StableSerial stable_serial;    // kk only (see stable_serial_mode)
  bool implicit_now() const;    // stable yes and dynamics (minimisation: plain forces)
  class FixSqueezeStable *stable_fix = nullptr;    // made at init_style
  virtual class FixSqueezeStable *add_stable_fix();
  double no_unconverged = 0.0;    // extract("stable_unconverged") without the stable mode

  // vreg auto in packings: per atom (owned and ghost) the number z of its vreg-auto pairs that
  // can come inside gapcut before the next neighbour-list build (within gapcut + skin at the
  // build); such a pair's cap takes the atoms' mass shares m / z (squeeze::inv_stop_rate_for),
  // which bounds the explicit step of the capped dampers of all pairs together, not of one pair
  // alone
  bool vreg_auto_any;
  std::vector<double> shares;    // per atom z / m, the inverse mass share (1 / m where z = 0)
  bigint shares_build;           // neighbor->ncalls when the shares were counted
  bool shares_stale() const;
  void count_partners();

  // the partner counts' ghost exchanges (squeeze_exchange.h)
  squeeze_exchange::GhostExchange ghosts;

  // stiffness diagnostic: smallest pair relaxation time tau = m_eff / (dF/dV), at set-up and
  // every check_every steps (0: set-up only); pvector = {tau_min, dt / tau_min}
  int check_every;
  bool diagnose_next, dt_warned;
  double tau_min, tau_reported;
  template <squeeze::FormKind KIND> double smallest_relaxation_time();
  void report_stiffness();
  void report_diagnostics();
  void diagnose();    // pair_squeeze_powerlaw_diagnostics.cpp
  // At a run's set-up and every check steps: tau_min = tau(form), the paper forms' evaluations
  // outside their c range by range(form, count, cmin, cmax) (sampled here, not paid every step),
  // and the log lines; tau and range are the style's loops (CPU or kk), form a FormTag
  template <bool WITH_EXACT, class Tau, class Range>
  void diagnose_by(const Tau &tau, const Range &range)
  {
    squeeze::with_form<WITH_EXACT>(kind, squeeze::PowKind::GENERAL, [&](auto form, auto) {
      tau_min = tau(form);
      if (squeeze::is_paper_form(decltype(form)::value)) {
        double count = 0.0, cmin = INFINITY, cmax = 0.0;
        range(form, count, cmin, cmax);
        tally_outside_range(count, cmin, cmax);
      }
    });
    report_diagnostics();
  }

  // paper forms (A4, A5, B3) outside the file's c range, where f is continued
  // (squeeze::paper_form_continued): pair evaluations counted per run and in all, with the
  // smallest and largest c seen outside; a warning once per run, a summary at the end
  double outside_run, outside_all;      // counts (global over ranks)
  double outside_cmin, outside_cmax;    // in all runs; +inf / 0 while none
  bool outside_warned;
  bool announce;    // log the coefficient file and n values at the next init
  template <squeeze::FormKind KIND>
  void count_outside_range(double &count, double &cmin, double &cmax);
  void tally_outside_range(double count, double cmin, double cmax);
  void announce_coefficients();

 public:
  // ID of the internal fix of this instance's stable mode
  std::string stable_fix_id() const { return "SQUEEZE_STABLE_" + std::to_string(instance_me); }
  // a per-atom array (owned and ghost atoms, width values each) in host memory through this
  // style's ghost exchange
  void exchange(double *data, int width, bool forward)
  {
    ghosts.exchange(lmp, static_cast<Pair *>(this), data, width, forward);
  }
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
