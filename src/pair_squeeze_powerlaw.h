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
#include "squeeze_implicit.h"
#include "squeeze_pair.h"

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
  template <squeeze::FormKind KIND, squeeze::PowKind POW, int EVFLAG, int NEWTON_PAIR> void eval();

  // stable mode (pair_style ... stable yes): after all other forces, one coupled implicit step
  // of all pairs' dampers (squeeze_implicit.h; fix SQUEEZE_STABLE calls stable_step()); in
  // dynamics compute() then adds no lubrication force, stable_step() adds the implicit ones
  bool stable;
  double stable_tol;            // relative residual of the solve
  int stable_iter;              // Newton iterations per solve
  bool stable_all;              // stable_pairs all: every pair coupled (default stiff: the split)
  bool implicit_now() const;    // stable yes and dynamics (minimisation: plain forces)
  std::vector<double> accel;    // per atom x 4: non-lubrication acceleration, held flag
  std::vector<double> vstar, mdt, usol, fimpl;    // per atom x 3 (mdt: owned)
  std::vector<squeeze::ImplicitPair> ipairs;      // [0, n_ipairs): this step's pairs
  int n_ipairs = 0;
  squeeze::ImplicitWorkspace<squeeze::SerialExec> iwork;
  std::vector<int> held;    // per owned atom: bits 0-2 force set by a fix, bit 3 not moved
  // which fixes hold atoms, found at init: integrators' groups, fix move, setforce, freeze
  int integrate_groups, move_groups;
  std::vector<std::pair<int, int>> set_groups;    // (groupbit, components set)
  void find_holding_fixes();
  void find_held_atoms();
  template <squeeze::FormKind KIND, squeeze::PowKind P> void build_implicit_pairs();
  // solver statistics since the last report
  long stat_solves, stat_newton, stat_cg, stat_unconverged, stat_guard, stat_passes;
  int stat_newton_max, warned_unconverged;
  double stat_residual_max, stat_pairs, stat_coupled;
  // the solves of this run that did not converge: extract("stable_unconverged")
  double unconverged_run;
  double mass_of(int i) const;    // per-atom or per-type mass

  // vreg auto in packings: per atom (owned and ghost) the number z of its vreg-auto pairs that
  // can come inside gapcut before the next neighbour-list build (within gapcut + skin at the
  // build); such a pair's cap takes the atoms' mass shares m / z (squeeze::stop_rate_for), which
  // bounds the explicit step of the capped dampers of all pairs together, not of one pair alone
  bool vreg_auto_any;
  std::vector<double> shares;    // per atom m / z (m where z = 0)
  bigint shares_build;           // neighbor->ncalls when the shares were counted
  bool shares_stale() const;
  void count_partners();
  double mass_share(int i) const
  {
    return i < static_cast<int>(shares.size()) ? shares[i] : mass_of(i);
  }

  // pair-owned communication of one per-atom array of comm_width doubles
  double *comm_ptr;
  int comm_width;
  // the solver's restriction (restrict_comm): the flags, and per swap the atoms that travel
  const double *comm_mask = nullptr;
  struct CommSubset {
    const int *list;    // the swap's send list (pack forward, unpack reverse), or nullptr and
    int first, n;       // its ghosts first .. first + n (unpack forward, pack reverse)
    std::vector<int> atoms;
  };
  std::vector<CommSubset> comm_subsets;
  const std::vector<int> &comm_subset(const int *list_, int first, int n);
  // On one rank every ghost is a periodic image of an owned atom: the exchanges are copies from
  // (forward) and sums into (reverse) that atom, without the swaps' packing and messages.
  // image_owner[g - nlocal]: the owned atom of ghost g, found by one exchange per neighbour build
  std::vector<int> image_owner;
  bigint image_build = -1;    // neighbor->ncalls when image_owner was found
  void exchange_with_images(double *data, int width, bool forward);
  void exchange_through_swaps(double *data, int width, bool forward);    // any number of ranks

  // stiffness diagnostic: smallest pair relaxation time tau = m_eff / (dF/dV), at set-up and
  // every check_every steps (0: set-up only); pvector = {tau_min, dt / tau_min}
  int check_every;
  bool diagnose_next, dt_warned;
  double tau_min, tau_reported;
  template <squeeze::FormKind KIND> double smallest_relaxation_time();
  void report_stiffness();
  void report_solver();
  void record_solve(const squeeze::ImplicitStats &st);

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
  virtual void stable_step(int vflag);    // the kk style runs it on its device
  // ID of the internal fix of this instance's stable mode
  std::string stable_fix_id() const { return "SQUEEZE_STABLE_" + std::to_string(instance_me); }
  void comm_array(double *data, int width, bool forward);
  void restrict_comm(const double *atom_flags);
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
