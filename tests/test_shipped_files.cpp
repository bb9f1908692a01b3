/* Every entry of every shipped coefficient file against the reference evaluator, on a grid the
   fitter did not use, and the file's stated error per n checked against what is measured; the
   papers' forms continued outside their c range: positive, continuous, F monotone in the gap.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <dirent.h>
#include <map>
#include <sstream>
#include <string>

using namespace squeeze;
using squeeze_test::rel_err;

namespace {

std::vector<std::string> shipped_files() {
  std::vector<std::string> out;
  const std::string dir = SQUEEZE_POTENTIALS_DIR;
  if (DIR *d = opendir(dir.c_str())) {
    while (dirent *e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 4 && name.substr(name.size() - 4) == ".sqz")
        out.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  return out;
}

// the "n = X E" lines of a header, as the fitter writes them
std::map<std::string, double> header_errors(const CoeffFile &file) {
  std::map<std::string, double> out;
  for (const auto &line : file.header) {
    char n[64];
    double e = 0.0;
    if (std::sscanf(line.c_str(), "   n = %63s %lf", n, &e) == 2) out[n] = e;
  }
  return out;
}

}    // namespace

TEST(ShippedFiles, EveryEntryMatchesTheReferenceToItsStatedError) {
  const auto files = shipped_files();
  ASSERT_GE(files.size(), 2u) << "no .sqz files in " << SQUEEZE_POTENTIALS_DIR;
  for (const auto &path : files) {
    const CoeffFile file = read_coeff_file(path);
    const auto stated = header_errors(file);
    EXPECT_EQ(stated.size(), file.entries.size()) << path << ": one header line per entry";
    // 5003 points: prime, none shared with the fitter's 4000 or the check's 20011
    const auto grid = squeeze_test::log_grid(file.c_min, file.c_max, 5003);
    for (const auto &e : file.entries) {
      const FilmFormStore store = make_film_form(file, e);
      double worst = 0.0;
      for (double c : grid)
        worst = std::fmax(worst,
                          rel_err(film_integral(store.form, c), film_integral_reference(e.n, c)));
      // the header's figure, as printed (%.2e), and the entry's
      const auto it = stated.find(detail::fmt_n(std::round(e.n * 1e5) / 1e5));
      ASSERT_NE(it, stated.end()) << path << ": no header line for n = " << e.n;
      EXPECT_LE(std::fabs(it->second / e.max_rel_error - 1.0), 0.01) << path << " n=" << e.n;
      // a grid of its own finds the same maximum within a factor: rounding-level errors
      // (OCTAVE) scatter between grids, a fit's smooth error curve does not
      const double slack = file.form == FormKind::OCTAVE ? 2.0 : 1.05;
      EXPECT_LE(worst, slack * e.max_rel_error + 1e-15) << path << " n=" << e.n;
      EXPECT_GE(worst, e.max_rel_error / slack)
          << path << " n=" << e.n << ": the header overstates the error";
      if (file.form == FormKind::OCTAVE) EXPECT_LE(worst, 1e-13) << path << " n=" << e.n;
    }
  }
}

TEST(ShippedFiles, DefaultFileHoldsItsAdvertisedRangeBeyondTheGrid) {
  // c below and above the stated range: the exact far field past the table, the table's first
  // cells at c -> 0
  const CoeffFile file =
      read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz");
  for (const auto &e : file.entries) {
    const FilmFormStore store = make_film_form(file, e);
    for (double c : {0.0, 1e-9, 1e-7, 2e12, 1e14})
      EXPECT_LE(rel_err(film_integral(store.form, c),
                        c == 0.0 ? 1.0 / (e.n + 3.0) : film_integral_reference(e.n, c)),
                1e-13)
          << "n=" << e.n << " c=" << c;
  }
}

namespace {
// a paper form fitted here, continued over the range it was fitted on
FilmFormStore paper_form(FormKind kind, double n, const std::vector<double> &c_points,
                         bool relative) {
  CoeffFile file;
  file.form = kind;
  file.c_min = c_points.front();
  file.c_max = c_points.back();
  CoeffEntry e;
  e.n = n;
  double residual = 0.0;
  e.values = fit::fit_paper_form(kind, n, c_points, residual, relative);
  return make_film_form(file, e);
}

// F as a function of the gap at fixed speed, up to constants: s0^-(2n+1) f(1 / s0) (R = B = 1)
double force_shape(const FilmForm &form, double s0) {
  return std::pow(s0, -(2.0 * form.n + 1.0)) * film_integral(form, 1.0 / s0);
}
}    // namespace

TEST(PaperForms, ContinuedOutsideTheirRangePositiveContinuousAndMonotone) {
  std::vector<FilmFormStore> forms;
  const CoeffFile a5 =
      read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-paper-A5.sqz");
  for (const auto &e : a5.entries) forms.push_back(make_film_form(a5, e));
  for (FormKind kind : {FormKind::A4, FormKind::B3})
    for (double n : {0.2, 0.5, 1.0, 1.5})
      forms.push_back(paper_form(kind, n, fit::default_c_points(), true));
  for (const auto &store : forms) {
    const FilmForm &form = store.form;
    const double n = form.n;
    ASSERT_GT(form.c_lo, 0.0);
    ASSERT_LT(form.c_hi, INFINITY);
    // continuous at both ends
    for (double edge : {form.c_lo, form.c_hi}) {
      EXPECT_LE(
          rel_err(film_integral(form, edge * (1 + 1e-12)), film_integral(form, edge * (1 - 1e-12))),
          1e-9)
          << form_name(form.kind) << " n=" << n << " edge c=" << edge;
    }
    // outside the range, from its ends outwards: f > 0, and F never falls as the gap closes (c
    // grows). Inside, the fit is used as it is (its error, in the file header, may bend F).
    double previous = 0.0;
    int side = 0;
    for (double c : squeeze_test::log_grid(1e-6, 1e12, 3001)) {
      const int now = c < form.c_lo ? -1 : (c > form.c_hi ? 1 : 0);
      if (now == 0) continue;
      const double f = film_integral(form, c);
      EXPECT_GT(f, 0.0) << form_name(form.kind) << " n=" << n << " c=" << c;
      const double F = force_shape(form, 1.0 / c);
      if (now == side)
        EXPECT_GE(F, previous * (1 - 1e-12)) << form_name(form.kind) << " n=" << n << " c=" << c;
      previous = F;
      side = now;
    }
    EXPECT_GE(force_shape(form, 1.0 / form.c_lo) * (1 + 1e-12),
              force_shape(form, 1.0 / (0.999 * form.c_lo)));
    EXPECT_LE(force_shape(form, 1.0 / form.c_hi),
              force_shape(form, 1.0 / (1.001 * form.c_hi)) * (1 + 1e-12));
    // beyond the range f follows the exact law's exponent: the ratio over a decade matches
    // the reference's at c = 1e11 (to the next term of the expansion)
    const double ratio = film_integral(form, 1e12) / film_integral(form, 1e11);
    const double exact = film_integral_reference(n, 1e12) / film_integral_reference(n, 1e11);
    // (near n = 1/3 the two power families c^-(n+3)/2 and c^-(2n+1) part slowly)
    EXPECT_LE(rel_err(ratio, exact), std::fabs(n - 1.0 / 3.0) < 0.15 ? 0.1 : 1e-3)
        << form_name(form.kind) << " n=" << n;
  }
}

TEST(PaperForms, ShippedA5NoLongerAttractsOnApproach) {
  // the cases of issue 11: negative f outside 2 <= c <= 400 from the bare fit
  const CoeffFile a5 =
      read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-paper-A5.sqz");
  const struct {
    double n, c;
  } cases[] = {{1.0, 2500}, {0.1, 1.0}, {0.1, 0.3}, {0.5, 1e4}, {0.9, 1e3}, {1.5, 0.1}};
  for (const auto &k : cases) {
    const CoeffEntry *e = a5.find(k.n);
    ASSERT_NE(e, nullptr);
    const FilmFormStore bare = make_film_form(a5.form, *e), used = make_film_form(a5, *e);
    EXPECT_LT(film_integral(bare.form, k.c), 0.0)
        << "n=" << k.n << " c=" << k.c << ": the bare fit's flaw";
    EXPECT_GT(film_integral(used.form, k.c), 0.0) << "n=" << k.n << " c=" << k.c;
  }
  // n = 1 below the range: the continuation (1+c)^-2 is the exact law's, 1 / (4 (1+c)^2)
  const FilmFormStore n1 = make_film_form(a5, *a5.find(1.0));
  const double scale = film_integral(n1.form, 2.0) / film_integral_n1(2.0);
  for (double c : {1e-6, 0.1, 1.0, 1.9})
    EXPECT_LE(rel_err(film_integral(n1.form, c), scale * film_integral_n1(c)), 1e-14);
}

TEST(PaperForms, AFitThatIsNegativeInsideItsRangeIsRefused) {
  CoeffFile file;
  file.path = "made-up.sqz";
  file.form = FormKind::A4;
  file.c_min = 2;
  file.c_max = 400;
  CoeffEntry e;
  e.n = 0.5;
  e.line = 7;
  e.values = {1.0, -3.0, 0.0, 0.0};    // f = 1/c - 3/c^1.5 < 0 for c < 9
  try {
    make_film_form(file, e);
    FAIL() << "accepted";
  } catch (CoeffFileError &err) {
    EXPECT_NE(std::string(err.what()).find("made-up.sqz:7: form A4 entry n = 0.5 gives f = "),
              std::string::npos)
        << err.what();
    EXPECT_NE(std::string(err.what()).find("inside its c_range [2, 400]"), std::string::npos)
        << err.what();
  }
}
