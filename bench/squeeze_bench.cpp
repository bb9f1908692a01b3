/* squeeze-powerlaw benchmark: error against run time of every way to evaluate the film integral
     f(n, c) = integral_0^1 t^(n+2) (1 + c t^2)^-(2n+1) dt.
   SPDX-License-Identifier: GPL-2.0-or-later

   One run measures, for each method,
     - the maximum relative error against the reference over n in [0.05, 3] (step 0.05, plus
       n = 1/3 and 5/3) x c in [1e-6, 1e12] (log-spaced, off every fit node and cell edge), and
       over the papers' range 2 <= c <= 400 (slow methods: every third n of that grid);
     - the time per evaluation with Google Benchmark: each benchmark loops over the same
       pre-generated inputs, one n at a time in the outer loop (a DEM run with one fluid), c
       random, 80 % log-uniform in [1, 1e6], 10 % in [1e-6, 1], 10 % in [1e6, 1e12], and sums the
       results into one accumulator.
   Then it prints `method,max_rel_error,max_rel_error_paper_range,ns_per_eval` CSV lines and the
   OCTAVE/A5 time ratio on stdout (Google Benchmark's table goes to stderr) and draws error
   against time with gnuplot.

   The reference row is measured against an independent long-double evaluation (20-point
   Gauss-Legendre, nodes computed here, on panels of width 0.75): every other row against the
   reference.

   Options (the rest goes to Google Benchmark, e.g. --benchmark_filter=A5):
     --png FILE   plot (default squeeze-bench.png; "" for none)
     --csv FILE   also write the CSV to FILE
   Defaults added unless given: --benchmark_min_time=0.1 --benchmark_repetitions=3
   --benchmark_enable_random_interleaving=true; the fastest repetition is reported.
*/

// The timing loops sum into one accumulator; keep GCC from vectorising some of the forms'
// loops (in-order reductions) and not others, so that every method is timed as scalar code, as
// it runs inside a pair style's neighbour loop.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-vectorize")
#endif

#include "fit_forms.h"
#include "squeeze_coeffs.h"
#include "squeeze_core.h"

#include <benchmark/benchmark.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_hyperg.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#ifndef SQUEEZE_POTENTIALS_DIR
#define SQUEEZE_POTENTIALS_DIR "potentials"
#endif

using namespace squeeze;

namespace {

/* ----------------------------------------------------------------------
   Methods
------------------------------------------------------------------------- */

// independent truth for the reference row: long double, 20-point Gauss-Legendre on panels of
// width 0.75 in w = ln(c / u) (the reference uses 12 points on width 1.5, in double)
struct LongDoubleTruth {
  long double x[20], w[20];
  LongDoubleTruth()
  {
    const int m = 20;
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int i = 0; i < m; ++i) {
      long double z = cosl(pi * (i + 0.75L) / (m + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= m; ++k) {
          const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = m * (z * p1 - p0) / (z * z - 1);
        const long double dz = p1 / dp;
        z -= dz;
        if (fabsl(dz) < 1e-21L) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
  long double operator()(double n, double c) const
  {
    if (c == 0.0) return 1.0L / (n + 3.0L);
    const long double a = 0.5L * (n + 3.0L), p = 2.0L * n + 1.0L, cl = c;
    const long double w_end = std::max(logl(cl), 0.0L) + 52.0L / a;
    const int panels = static_cast<int>(ceill(w_end / 0.75L));
    const long double half = 0.5L * w_end / panels;
    long double sum = 0;
    for (int k = 0; k < panels; ++k) {
      const long double mid = (2 * k + 1) * half;
      long double s = 0;
      for (int j = 0; j < 20; ++j) {
        const long double wv = mid + half * x[j];
        s += w[j] * expl(-a * wv - p * log1pl(cl * expl(-wv)));
      }
      sum += s * half;
    }
    return 0.5L * sum;
  }
};

// GSL adaptive quadrature (QAGS) on the original integrand in t
struct GslQags {
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
  ~GslQags() { gsl_integration_workspace_free(ws); }
  struct Params {
    double n, c;
  };
  static double integrand(double t, void *vp)
  {
    const auto *p = static_cast<const Params *>(vp);
    return std::pow(t, p->n + 2.0) * std::pow(1.0 + p->c * t * t, -(2.0 * p->n + 1.0));
  }
  double operator()(double n, double c) const
  {
    Params p{n, c};
    gsl_function F;
    F.function = &integrand;
    F.params = &p;
    double result = 0, abserr = 0;
    gsl_integration_qags(&F, 0.0, 1.0, 0.0, 1e-10, 1000, ws, &result, &abserr);
    return result;
  }
};

// plain Gauss-Legendre of a fixed order on t in [0, 1]; nodes from GSL
struct GaussLegendre {
  std::vector<double> log_t, t2, w;
  explicit GaussLegendre(int order)
  {
    gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc(order);
    for (int i = 0; i < order; ++i) {
      double xi, wi;
      gsl_integration_glfixed_point(0.0, 1.0, i, &xi, &wi, tab);
      log_t.push_back(std::log(xi));
      t2.push_back(xi * xi);
      w.push_back(wi);
    }
    gsl_integration_glfixed_table_free(tab);
  }
  // t^(n+2) (1 + c t^2)^-(2n+1) = exp((n+2) ln t - (2n+1) log1p(c t^2))
  double operator()(double n, double c) const
  {
    const double alpha = n + 2.0, p = 2.0 * n + 1.0;
    double s = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) s += w[i] * std::exp(alpha * log_t[i] - p * std::log1p(c * t2[i]));
    return s;
  }
};

// GSL's hypergeometric function after Pfaff's transformation to x = c / (1 + c) in [0, 1):
// f = (1+c)^-a 2F1(a - 2n, a; a + 1; c/(1+c)) / (n + 3)
double gsl_hyperg(double n, double c)
{
  const double a = exponent_a(n);
  gsl_sf_result r;
  if (gsl_sf_hyperg_2F1_e(a - 2.0 * n, a, a + 1.0, c / (1.0 + c), &r) != GSL_SUCCESS) return NAN;
  return std::pow(1.0 + c, -a) * r.val / (n + 3.0);
}

/* ----------------------------------------------------------------------
   Grids and forms
------------------------------------------------------------------------- */

struct NForms {
  double n;
  FilmFormStore a4, a5, b3, octave;
  std::vector<double> octave_row;    // the compact representation (file row)
  bool octave_from_file = false;
};

NForms make_forms(double n, const CoeffFile *file)
{
  NForms f;
  f.n = n;
  // the papers' own point set X1 spans their range 2 <= c <= 400; relative least squares gives
  // the paper forms their best relative accuracy there (absolute: up to 1.75 at n = 1.5)
  const auto cp = fit::paper_x1_points();
  double res;
  for (FormKind k : {FormKind::A4, FormKind::A5, FormKind::B3}) {
    CoeffEntry e;
    e.n = n;
    e.values = fit::fit_paper_form(k, n, cp, res, /*relative=*/true);
    (k == FormKind::A4 ? f.a4 : k == FormKind::A5 ? f.a5 : f.b3) = make_film_form(k, e);
  }
  CoeffEntry e;
  e.n = n;
  const CoeffEntry *fe = file ? file->find(n) : nullptr;
  if (fe) {
    e = *fe;
    f.octave_from_file = true;
  } else {
    e.values = fit::fit_octave_row(n, res);
  }
  f.octave_row = e.values;
  f.octave = make_film_form(FormKind::OCTAVE, e);
  return f;
}

// log-spaced points strictly inside (lo, hi) with an irrational offset, plus the given extras
std::vector<double> log_points(double lo, double hi, int count, std::vector<double> extra)
{
  const double golden = 0.6180339887498949;
  const double l0 = std::log(lo), l1 = std::log(hi);
  for (int i = 0; i < count; ++i) {
    const double frac = (i + 0.5 * std::fmod(golden * (i + 1), 1.0) + 0.25) / count;    // in (0, 1)
    extra.push_back(std::exp(l0 + (l1 - l0) * std::min(std::max(frac, 1e-9), 1.0 - 1e-9)));
  }
  return extra;
}

double rel_error(double got, double ref)
{
  const double e = std::fabs(got / ref - 1.0);
  return std::isnan(e) ? INFINITY : e;
}

/* ----------------------------------------------------------------------
   Timing
------------------------------------------------------------------------- */

constexpr int FAST_INPUTS = 2048;    // per timing n
constexpr int SLOW_INPUTS = 64;      // per timing n, for the quadratures
const double TIMING_N[] = {0.3, 0.6, 1.0, 1.8};

struct Timing {
  std::vector<NForms> forms;               // one per TIMING_N
  std::vector<std::vector<double>> c;      // inputs, per TIMING_N
};
Timing *timing = nullptr;

std::map<std::string, double> evals_per_iteration;

// Every method is timed by this same loop: outer loop over the n (the fluid), inner loop over
// the fixed inputs, results summed into one accumulator that escapes through DoNotOptimize.
template <class Eval> void register_method(const std::string &name, int inputs, Eval eval)
{
  evals_per_iteration[name] = static_cast<double>(inputs) * timing->forms.size();
  benchmark::RegisterBenchmark(name.c_str(), [inputs, eval](benchmark::State &state) {
    const Timing &T = *timing;
    for (auto _ : state) {
      double acc = 0.0;
      for (std::size_t k = 0; k < T.forms.size(); ++k) {
        const NForms &F = T.forms[k];
        const double *c = T.c[k].data();
        for (int i = 0; i < inputs; ++i) acc += eval(F, c[i]);
      }
      benchmark::DoNotOptimize(acc);
    }
    const double evals = static_cast<double>(inputs) * T.forms.size();
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * evals));
    state.counters["ns_per_eval"] =
        benchmark::Counter(evals, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  });
}

// console table on stderr; keeps the fastest repetition of each benchmark (ns per evaluation)
class CaptureReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ns;
  void ReportRuns(const std::vector<Run> &runs) override
  {
    ConsoleReporter::ReportRuns(runs);
    for (const auto &r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred || r.iterations == 0) continue;
      const std::string name = r.run_name.function_name;
      auto it = evals_per_iteration.find(name);
      if (it == evals_per_iteration.end()) continue;
      const double t = r.cpu_accumulated_time / static_cast<double>(r.iterations) / it->second * 1e9;
      auto m = ns.find(name);
      if (m == ns.end() || t < m->second) ns[name] = t;
    }
  }
};

struct Row {
  std::string method;
  double err = 0.0, err_paper = 0.0, ns = NAN;
  double err_n = NAN, err_c = NAN, paper_n = NAN, paper_c = NAN;    // where the maxima are
};

std::string fmt(double x, const char *f = "%.3e")
{
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

void write_csv(std::ostream &out, const std::vector<Row> &rows)
{
  out << "method,max_rel_error,max_rel_error_paper_range,ns_per_eval\n";
  for (const auto &r : rows) out << r.method << ',' << fmt(r.err) << ',' << fmt(r.err_paper) << ',' << fmt(r.ns, "%.4g") << '\n';
}

// error against time, log-log; errors clipped to [1e-17, 1e30] so that 0 and inf show
bool write_png(const std::string &png, const std::vector<Row> &rows)
{
  const std::string dat = png + ".dat";
  {
    std::ofstream d(dat);
    d << "# method ns err err_paper\n";
    for (const auto &r : rows) {
      if (!(r.ns > 0)) continue;
      auto clip = [](double e) { return std::min(std::max(e, 1e-17), 1e30); };
      d << '"' << r.method << "\" " << fmt(r.ns, "%.6g") << ' ' << fmt(clip(r.err)) << ' ' << fmt(clip(r.err_paper)) << '\n';
    }
  }
  const std::string script = png + ".gp";
  {
    std::ofstream g(script);
    g << "set terminal pngcairo size 1100,750 font 'sans,10'\n"
      << "set output '" << png << "'\n"
      << "set logscale xy\n"
      << "set format y '10^{%L}'\n"
      << "set xlabel 'time per evaluation [ns]'\n"
      << "set ylabel 'maximum relative error'\n"
      << "set title 'f(n,c): maximum relative error against run time (n in [0.05,3])'\n"
      << "set grid\n"
      << "set key top right\n"
      << "set offsets graph 0.05, graph 0.25, graph 0.05, graph 0.05\n"
      << "set arrow from graph 0, first 1e-12 to graph 1, first 1e-12 nohead dt 2 lc rgb 'gray40'\n"
      << "set label 'goal 1e-12' at graph 0.01, first 3e-12 left font 'sans,8' tc rgb 'gray40'\n"
      << "plot '" << dat << "' using 2:3 with points pt 7 ps 1.4 lc rgb '#1f77b4' title 'c in [1e-6, 1e12]', \\\n"
      << "     '' using 2:4 with points pt 5 ps 1.1 lc rgb '#d62728' title 'papers'' range 2 <= c <= 400', \\\n"
      << "     '' using 2:3:1 with labels offset char 1,0.6 left font 'sans,9' notitle, \\\n"
      << "     '' using 2:4:1 with labels offset char 1,-0.6 left font 'sans,8' tc rgb '#d62728' notitle\n";
  }
  const std::string cmd = "gnuplot '" + script + "'";
  const int rc = std::system(cmd.c_str());
  std::remove(script.c_str());
  std::remove(dat.c_str());
  return rc == 0;
}

}    // namespace

int main(int argc, char **argv)
{
  std::string png = "squeeze-bench.png", csv;
  std::vector<std::string> rest_s{argv[0]};
  bool has_min_time = false, has_reps = false, has_interleave = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const std::string &opt) -> std::string {
      if (a.size() > opt.size() && a.compare(0, opt.size() + 1, opt + "=") == 0) return a.substr(opt.size() + 1);
      if (i + 1 >= argc) {
        std::fprintf(stderr, "squeeze-bench: %s needs a file name\n", opt.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--png" || a.rfind("--png=", 0) == 0) png = value("--png");
    else if (a == "--csv" || a.rfind("--csv=", 0) == 0) csv = value("--csv");
    else if (a == "-h" || a == "--help") {
      std::printf("usage: squeeze-bench [--png FILE] [--csv FILE] [Google Benchmark flags]\n"
                  "  --png FILE  error-against-time plot (default squeeze-bench.png; '' for none)\n"
                  "  --csv FILE  also write the CSV table to FILE\n"
                  "Prints method,max_rel_error,max_rel_error_paper_range,ns_per_eval on stdout.\n");
      benchmark::PrintDefaultHelp();
      return 0;
    } else {
      has_min_time |= a.rfind("--benchmark_min_time", 0) == 0;
      has_reps |= a.rfind("--benchmark_repetitions", 0) == 0;
      has_interleave |= a.rfind("--benchmark_enable_random_interleaving", 0) == 0;
      rest_s.push_back(a);
    }
  }
  if (!has_min_time) rest_s.push_back("--benchmark_min_time=0.1");
  if (!has_reps) rest_s.push_back("--benchmark_repetitions=3");
  if (!has_interleave) rest_s.push_back("--benchmark_enable_random_interleaving=true");
  std::vector<char *> rest;
  for (auto &s : rest_s) rest.push_back(&s[0]);
  int bargc = static_cast<int>(rest.size());
  benchmark::Initialize(&bargc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(bargc, rest.data())) return 2;

  gsl_set_error_handler_off();
  const auto t_start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };

  // the shipped default file, where it holds the n; otherwise fit the row here
  std::unique_ptr<CoeffFile> file;
  const std::string default_file = std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz";
  try {
    file.reset(new CoeffFile(read_coeff_file(default_file)));
    if (file->form != FormKind::OCTAVE) file.reset();
  } catch (const CoeffFileError &) {
    file.reset();
  }

  // ---- grids
  std::vector<double> ns;
  for (int k = 1; k <= 60; ++k) ns.push_back(0.05 * k);
  ns.push_back(1.0 / 3.0);
  ns.push_back(5.0 / 3.0);
  std::vector<bool> slow_n(ns.size());
  for (std::size_t i = 0; i < ns.size(); ++i) slow_n[i] = (i % 3 == 0) || i >= 60;
  const std::vector<double> c_full = log_points(1e-6, 1e12, 300, {1e-6, 1e12});
  const std::vector<double> c_paper = log_points(2.0, 400.0, 200, {2.0});

  std::vector<NForms> forms;
  int from_file = 0;
  for (double n : ns) {
    forms.push_back(make_forms(n, file.get()));
    from_file += forms.back().octave_from_file;
  }
  std::fprintf(stderr, "squeeze-bench: %zu n values, %zu + %zu c values; OCTAVE rows: %d from %s, %zu fitted here (%.1f s)\n",
               ns.size(), c_full.size(), c_paper.size(), from_file, file ? default_file.c_str() : "(no file)",
               ns.size() - from_file, seconds());

  // reference values on both grids
  std::vector<std::vector<double>> ref_full(ns.size()), ref_paper(ns.size());
  for (std::size_t i = 0; i < ns.size(); ++i) {
    for (double c : c_full) ref_full[i].push_back(film_integral_reference(ns[i], c));
    for (double c : c_paper) ref_paper[i].push_back(film_integral_reference(ns[i], c));
  }

  const LongDoubleTruth truth;
  const GslQags qags;
  const int gl_orders[] = {8, 16, 32, 64};
  std::vector<GaussLegendre> gl;
  for (int m : gl_orders) gl.emplace_back(m);

  // ---- methods: name, evaluation (n's forms, c), slow (coarser n grid, fewer timing inputs)
  struct Method {
    std::string name;
    std::function<double(const NForms &, double)> eval;    // for the error sweep
    bool slow;
  };
  std::vector<Method> methods;
  methods.push_back({"reference", [](const NForms &F, double c) { return film_integral_reference(F.n, c); }, true});
  methods.push_back({"GSL-QAGS", [&](const NForms &F, double c) { return qags(F.n, c); }, true});
  for (std::size_t g = 0; g < gl.size(); ++g)
    methods.push_back({"GL" + std::to_string(gl_orders[g]), [&, g](const NForms &F, double c) { return gl[g](F.n, c); }, false});
  methods.push_back({"GSL-2F1", [](const NForms &F, double c) { return gsl_hyperg(F.n, c); }, false});
  methods.push_back({"A4", [](const NForms &F, double c) { return film_integral<FormKind::A4>(F.a4.form, c); }, false});
  methods.push_back({"A5", [](const NForms &F, double c) { return film_integral<FormKind::A5>(F.a5.form, c); }, false});
  methods.push_back({"B3", [](const NForms &F, double c) { return film_integral<FormKind::B3>(F.b3.form, c); }, false});
  methods.push_back({"OCTAVE-compact", [](const NForms &F, double c) {
                       return octave::compact_value(F.octave.form, F.octave_row.data(), 1.0 + c);
                     }, false});
  methods.push_back({"OCTAVE", [](const NForms &F, double c) { return film_integral<FormKind::OCTAVE>(F.octave.form, c); }, false});

  // ---- (a), (b): maximum relative errors
  std::vector<Row> rows;
  for (const auto &m : methods) {
    Row r;
    r.method = m.name;
    for (std::size_t i = 0; i < ns.size(); ++i) {
      if (m.slow && !slow_n[i]) continue;
      const NForms &F = forms[i];
      for (std::size_t j = 0; j < c_full.size(); ++j) {
        const double got = m.eval(F, c_full[j]);
        const double want = m.name == "reference" ? static_cast<double>(truth(F.n, c_full[j])) : ref_full[i][j];
        const double e = rel_error(got, want);
        if (!(e <= r.err)) r.err = e, r.err_n = F.n, r.err_c = c_full[j];
      }
      for (std::size_t j = 0; j < c_paper.size(); ++j) {
        const double got = m.eval(F, c_paper[j]);
        const double want = m.name == "reference" ? static_cast<double>(truth(F.n, c_paper[j])) : ref_paper[i][j];
        const double e = rel_error(got, want);
        if (!(e <= r.err_paper)) r.err_paper = e, r.paper_n = F.n, r.paper_c = c_paper[j];
      }
    }
    std::fprintf(stderr, "  %-15s max rel. error %.3e at n = %.4g, c = %.4g; paper range %.3e at n = %.4g, c = %.4g\n",
                 r.method.c_str(), r.err, r.err_n, r.err_c, r.err_paper, r.paper_n, r.paper_c);
    rows.push_back(r);
  }
  std::fprintf(stderr, "squeeze-bench: errors measured (%.1f s)\n", seconds());

  // ---- (c): timing inputs, the same for every method
  Timing T;
  std::mt19937_64 rng(20260214);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (double n : TIMING_N) {
    T.forms.push_back(make_forms(n, file.get()));
    std::vector<double> c(FAST_INPUTS);
    for (auto &x : c) {
      const double which = uni(rng);
      const double lo = which < 0.8 ? 0.0 : which < 0.9 ? -6.0 : 6.0;
      x = std::pow(10.0, lo + 6.0 * uni(rng));
    }
    T.c.push_back(c);
  }
  timing = &T;

  register_method("reference", SLOW_INPUTS, [](const NForms &F, double c) { return film_integral_reference(F.n, c); });
  register_method("GSL-QAGS", SLOW_INPUTS, [&qags](const NForms &F, double c) { return qags(F.n, c); });
  for (std::size_t g = 0; g < gl.size(); ++g) {
    const GaussLegendre *rule = &gl[g];
    register_method("GL" + std::to_string(gl_orders[g]), FAST_INPUTS, [rule](const NForms &F, double c) { return (*rule)(F.n, c); });
  }
  register_method("GSL-2F1", FAST_INPUTS / 4, [](const NForms &F, double c) { return gsl_hyperg(F.n, c); });
  register_method("A4", FAST_INPUTS, [](const NForms &F, double c) { return film_integral<FormKind::A4>(F.a4.form, c); });
  register_method("A5", FAST_INPUTS, [](const NForms &F, double c) { return film_integral<FormKind::A5>(F.a5.form, c); });
  register_method("B3", FAST_INPUTS, [](const NForms &F, double c) { return film_integral<FormKind::B3>(F.b3.form, c); });
  register_method("OCTAVE-compact", FAST_INPUTS, [](const NForms &F, double c) {
    return octave::compact_value(F.octave.form, F.octave_row.data(), 1.0 + c);
  });
  register_method("OCTAVE", FAST_INPUTS, [](const NForms &F, double c) { return film_integral<FormKind::OCTAVE>(F.octave.form, c); });

  CaptureReporter reporter;
  reporter.SetOutputStream(&std::cerr);
  reporter.SetErrorStream(&std::cerr);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (auto &r : rows) {
    auto it = reporter.ns.find(r.method);
    if (it != reporter.ns.end()) r.ns = it->second;
  }

  // ---- report
  write_csv(std::cout, rows);
  double a5 = NAN, oct = NAN, oct_err = NAN;
  for (const auto &r : rows) {
    if (r.method == "A5") a5 = r.ns;
    if (r.method == "OCTAVE") oct = r.ns, oct_err = r.err;
  }
  std::printf("OCTAVE/A5 time ratio: %.2f (goal <= 3); OCTAVE max rel. error %.2e (goal <= 1e-12)\n", oct / a5, oct_err);
  std::fflush(stdout);
  if (!csv.empty()) {
    std::ofstream out(csv);
    write_csv(out, rows);
    if (!out) std::fprintf(stderr, "squeeze-bench: cannot write %s\n", csv.c_str());
  }
  if (!png.empty() && !write_png(png, rows)) std::fprintf(stderr, "squeeze-bench: gnuplot failed for %s\n", png.c_str());
  std::fprintf(stderr, "squeeze-bench: done (%.1f s)%s%s\n", seconds(), png.empty() ? "" : ", plot ", png.c_str());
  return 0;
}
