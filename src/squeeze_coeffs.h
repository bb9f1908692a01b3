/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: coefficient files, the one reader and writer used by the fitter, the
   benchmark and the pair styles. Header-only, host-only, free of LAMMPS (errors are exceptions;
   the pair styles turn them into error->all at one boundary).
   SPDX-License-Identifier: GPL-2.0-or-later

   Format (text; '#' starts a comment; numbers are whitespace separated across any lines):

     # DATE: 2026-12-14 CONTRIBUTOR: squeeze-fit 1.0.0
     # ... header: form, n values, c range of validity, measured error per n, command line
     form OCTAVE
     c_range 1e-06 1e+12
     n 0.5 max_rel_error 2.3e-15 values 278
       <278 numbers>
     n 0.55 ...

   Values per entry: A4 4 (A1..A4), A5 5 (A1..A5), B3 3 (B1..B3), OCTAVE octave::ROW_LENGTH
   (near-field Chebyshev coefficients, piece by piece, then the far-field P and Q series).
------------------------------------------------------------------------- */

#ifndef SQUEEZE_COEFFS_H
#define SQUEEZE_COEFFS_H

#include "squeeze_core.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace squeeze {

// "FILE:LINE: what was expected"
struct CoeffFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline const char *form_name(FormKind kind)
{
  switch (kind) {
    case FormKind::A4:
      return "A4";
    case FormKind::A5:
      return "A5";
    case FormKind::B3:
      return "B3";
    case FormKind::OCTAVE:
      return "OCTAVE";
    case FormKind::EXACT:
      break;
  }
  return "EXACT";
}

// accepts A4, A5, B3, OCTAVE, EXACT in any case; throws std::invalid_argument otherwise
inline FormKind parse_form_name(const std::string &name)
{
  std::string up(name);
  for (auto &ch : up) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (FormKind k : {FormKind::A4, FormKind::A5, FormKind::B3, FormKind::OCTAVE, FormKind::EXACT})
    if (up == form_name(k)) return k;
  throw std::invalid_argument("unknown form '" + name +
                              "', expected one of A4, A5, B3, OCTAVE, exact");
}

// number of values one entry of a file holds for the form
inline int form_row_length(FormKind kind)
{
  switch (kind) {
    case FormKind::A4:
      return 4;
    case FormKind::A5:
      return 5;
    case FormKind::B3:
      return 3;
    case FormKind::OCTAVE:
      return octave::ROW_LENGTH;
    case FormKind::EXACT:
      break;
  }
  return 0;
}

struct CoeffEntry {
  double n = 0.0;
  double max_rel_error = 0.0;    // measured by the fitter over the file's c_range
  std::vector<double> values;
  int line = 0;
};

// A requested n matches a file's n within this relative difference, so that 1/3 typed with nine
// or more digits, or as $(1/3), finds the entry fitted for 1/3; distinct n of one file are
// further apart (the fitter refuses closer ones). 1e-15 absolute lets n = 0 match itself.
static constexpr double N_MATCH_RELATIVE = 1e-9;
inline bool n_matches(double requested, double stored)
{
  return std::fabs(requested - stored) <= N_MATCH_RELATIVE * std::fabs(stored) + 1e-15;
}

struct CoeffFile {
  std::string path;
  FormKind form = FormKind::OCTAVE;
  std::vector<std::string> header;    // comment lines before the first keyword, without '#'
  double c_min = 0.0, c_max = 0.0;    // range of validity
  std::vector<CoeffEntry> entries;
  std::vector<double> all_n;    // every n in the file, also those not kept by read_coeff_file

  const CoeffEntry *find(double n) const
  {
    for (const auto &e : entries)
      if (n_matches(n, e.n)) return &e;
    return nullptr;
  }

  // the n values of the file that bracket n, for error messages: "0.35 and 0.4"
  std::string nearest_n(double n) const
  {
    double below = -INFINITY, above = INFINITY;
    for (double m : all_n) {
      if (m <= n && m > below) below = m;
      if (m >= n && m < above) above = m;
    }
    auto fmt = [](double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", x);
      return std::string(buf);
    };
    if (all_n.empty()) return "none (the file has no entries)";
    if (below == -INFINITY) return fmt(above) + " (smallest in the file)";
    if (above == INFINITY) return fmt(below) + " (largest in the file)";
    return fmt(below) + " and " + fmt(above);
  }
};

// How to get n into a file: `add` merges it into an existing file (fit -o would replace it).
inline std::string fit_command_hint(double n, FormKind kind, const std::string &existing = "")
{
  char buf[320];
  if (!existing.empty())
    std::snprintf(buf, sizeof buf,
                  "squeeze-fit add %s --n %.10g (into a copy of the file, if it is not yours)",
                  existing.c_str(), n);
  else
    std::snprintf(buf, sizeof buf, "squeeze-fit fit --form %s --n %.10g -o FILE", form_name(kind),
                  n);
  return buf;
}

namespace detail {
  // whitespace tokenizer that knows the line of every token, for error messages
  class TokenStream {
   public:
    TokenStream(std::istream &in, std::string path) : in_(in), path_(std::move(path)) {}

    // next token, or false at the end of the file; comment lines before the first token are kept
    bool next(std::string &token, std::vector<std::string> *header = nullptr)
    {
      while (pos_ >= tokens_.size()) {
        std::string raw;
        if (!std::getline(in_, raw)) return false;
        ++line_;
        const auto hash = raw.find('#');
        if (hash != std::string::npos) {
          if (header && !seen_token_) header->push_back(raw.substr(hash + 1));
          raw.erase(hash);
        }
        tokens_.clear();
        pos_ = 0;
        std::istringstream words(raw);
        for (std::string w; words >> w;) tokens_.push_back(w);
      }
      seen_token_ = true;
      token = tokens_[pos_++];
      return true;
    }

    [[noreturn]] void fail(const std::string &what) const
    {
      throw CoeffFileError(path_ + ":" + std::to_string(line_) + ": " + what);
    }

    double number(const std::string &what)
    {
      std::string tok;
      if (!next(tok)) fail("file ends where " + what + " was expected");
      return to_number(tok, what);
    }

    double to_number(const std::string &tok, const std::string &what) const
    {
      errno = 0;
      char *end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0')
        fail("expected a number for " + what + ", got '" + tok + "'");
      if (!std::isfinite(x)) fail(what + " must be finite, got '" + tok + "'");
      return x;
    }

    void expect(const std::string &keyword)
    {
      std::string tok;
      if (!next(tok)) fail("file ends where '" + keyword + "' was expected");
      if (tok != keyword) fail("expected '" + keyword + "', got '" + tok + "'");
    }

    int line() const { return line_; }

   private:
    std::istream &in_;
    std::string path_;
    std::vector<std::string> tokens_;
    std::size_t pos_ = 0;
    int line_ = 0;
    bool seen_token_ = false;
  };

  inline std::string fmt_n(double n)
  {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", n);
    return buf;
  }
}    // namespace detail

// Reads a coefficient file. With only_n non-empty, keeps just those n (a scene carries only what
// it needs); every n is still validated and listed in all_n.
// From a stream (the pair style parses the text that rank 0 read); path names the source in the
// messages.
inline CoeffFile read_coeff_stream(std::istream &in, const std::string &path,
                                   const std::vector<double> &only_n = {})
{
  CoeffFile file;
  file.path = path;
  detail::TokenStream ts(in, path);

  std::string tok;
  if (!ts.next(tok, &file.header)) ts.fail("file is empty, expected 'form NAME'");
  if (tok != "form") ts.fail("expected 'form NAME' first, got '" + tok + "'");
  if (!ts.next(tok)) ts.fail("file ends where the form name was expected");
  try {
    file.form = parse_form_name(tok);
  } catch (std::invalid_argument &) {
    ts.fail("unknown form '" + tok + "', expected one of A4, A5, B3, OCTAVE");
  }
  if (file.form == FormKind::EXACT) ts.fail("form 'exact' needs no coefficient file");
  const int row = form_row_length(file.form);

  ts.expect("c_range");
  file.c_min = ts.number("c_range minimum");
  file.c_max = ts.number("c_range maximum");
  if (!(file.c_min > 0.0 && file.c_max > file.c_min))
    ts.fail("c_range must satisfy 0 < min < max, got " + detail::fmt_n(file.c_min) + " " +
            detail::fmt_n(file.c_max));

  std::vector<int> first_line;
  while (ts.next(tok)) {
    if (tok != "n") ts.fail("expected 'n VALUE max_rel_error E values K', got '" + tok + "'");
    CoeffEntry e;
    e.line = ts.line();
    e.n = ts.number("flow index n");
    if (e.n < 0.0) ts.fail("flow index n must be >= 0, got " + detail::fmt_n(e.n));
    for (std::size_t k = 0; k < file.all_n.size(); ++k)
      if (n_matches(e.n, file.all_n[k]) || n_matches(file.all_n[k], e.n))
        ts.fail("duplicate entry for n = " + detail::fmt_n(e.n) + " (first at line " +
                std::to_string(first_line[k]) + ")");
    ts.expect("max_rel_error");
    e.max_rel_error = ts.number("max_rel_error of n = " + detail::fmt_n(e.n));
    ts.expect("values");
    const double count = ts.number("value count of n = " + detail::fmt_n(e.n));
    if (count != row)
      ts.fail("form " + std::string(form_name(file.form)) + " has " + std::to_string(row) +
              " values per entry, n = " + detail::fmt_n(e.n) + " declares " + detail::fmt_n(count));
    e.values.resize(row);
    for (int k = 0; k < row; ++k) {
      if (!ts.next(tok))
        ts.fail("file is truncated: n = " + detail::fmt_n(e.n) + " expects " + std::to_string(row) +
                " values, found " + std::to_string(k));
      if (tok == "n")
        ts.fail("entry n = " + detail::fmt_n(e.n) + " is truncated: expects " +
                std::to_string(row) + " values, found " + std::to_string(k));
      e.values[k] =
          ts.to_number(tok, "value " + std::to_string(k + 1) + " of n = " + detail::fmt_n(e.n));
    }
    file.all_n.push_back(e.n);
    first_line.push_back(e.line);
    bool keep = only_n.empty();
    for (double m : only_n) keep = keep || n_matches(m, e.n);
    if (keep) file.entries.push_back(std::move(e));
  }
  if (file.all_n.empty()) ts.fail("file has no entries ('n VALUE max_rel_error E values K')");
  return file;
}

// From the file at path.
inline CoeffFile read_coeff_file(const std::string &path, const std::vector<double> &only_n = {})
{
  std::ifstream in(path);
  if (!in)
    throw CoeffFileError("cannot open coefficient file '" + path + "': " + std::strerror(errno));
  return read_coeff_stream(in, path, only_n);
}

inline void write_coeff_file(std::ostream &out, const CoeffFile &file)
{
  for (const auto &h : file.header) out << '#' << h << '\n';
  char buf[64];
  out << "form " << form_name(file.form) << '\n';
  std::snprintf(buf, sizeof buf, "c_range %.10g %.10g\n", file.c_min, file.c_max);
  out << buf;
  for (const auto &e : file.entries) {
    std::snprintf(buf, sizeof buf, "n %.17g max_rel_error %.3e values %zu", e.n, e.max_rel_error,
                  e.values.size());
    out << buf;
    for (std::size_t k = 0; k < e.values.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%s%.17g", (k % 4 == 0) ? "\n " : " ", e.values[k]);
      out << buf;
    }
    out << '\n';
  }
}

inline void write_coeff_file(const std::string &path, const CoeffFile &file)
{
  std::ofstream out(path);
  if (!out)
    throw CoeffFileError("cannot write coefficient file '" + path + "': " + std::strerror(errno));
  write_coeff_file(out, file);
  if (!out) throw CoeffFileError("error while writing coefficient file '" + path + "'");
}

/* ----------------------------------------------------------------------
   From a file entry to a FilmForm a kernel can evaluate
------------------------------------------------------------------------- */

// A FilmForm with the storage its pointer refers to; copies rebind the pointer.
struct FilmFormStore {
  FilmForm form;
  std::vector<double> cells;
  std::vector<double> power;    // OCTAVE: x^n (build_power_table)

  FilmFormStore() = default;
  FilmFormStore(const FilmFormStore &o) : form(o.form), cells(o.cells), power(o.power)
  {
    rebind();
  }
  FilmFormStore(FilmFormStore &&o) noexcept
      : form(o.form), cells(std::move(o.cells)), power(std::move(o.power))
  {
    rebind();
  }
  FilmFormStore &operator=(FilmFormStore o)
  {
    form = o.form;
    cells.swap(o.cells);
    power.swap(o.power);
    rebind();
    return *this;
  }
  void rebind()
  {
    form.cells = cells.empty() ? nullptr : cells.data();
    form.power = power.empty() ? nullptr : power.data();
  }
};

// sum_k cheb[k] T_k(t) as monomial coefficients in t (degree < 16, well conditioned on [-1, 1]
// where the coefficients decay fast), in double or long double
template <class T> inline void chebyshev_to_monomial(const T *cheb, int count, T *mono)
{
  std::vector<T> t_prev(count, T(0)), t_cur(count, T(0)), t_next(count, T(0));
  for (int k = 0; k < count; ++k) mono[k] = T(0);
  t_prev[0] = T(1);    // T_0
  mono[0] += cheb[0];
  if (count == 1) return;
  t_cur[1] = T(1);    // T_1
  mono[1] += cheb[1];
  for (int k = 2; k < count; ++k) {
    // T_k = 2 t T_{k-1} - T_{k-2}
    for (int p = 0; p < count; ++p) t_next[p] = (p > 0 ? T(2) * t_cur[p - 1] : T(0)) - t_prev[p];
    for (int p = 0; p < count; ++p) mono[p] += cheb[k] * t_next[p];
    t_prev.swap(t_cur);
    t_cur.swap(t_next);
  }
}

// The x^n table of power_from_table (squeeze_core.h) for this n, in long double: each entry is
// rounded to double once.
inline void build_power_table(double n, std::vector<double> &table)
{
  table.assign(power::TABLE_SIZE, 0.0);
  const long double h = 1.0L / power::CELLS;
  for (int cell = 0; cell < power::CELLS; ++cell) {
    const long double centre = 1.0L + (cell + 0.5L) * h;
    // binom(n, k) mc^(n-k) (h/2)^k, term by term, to degree DEGREE + 3; then the top three
    // terms economised (t^k = (T_k(t) - lower terms) / 2^(k-1), T_k dropped)
    long double taylor[power::DEGREE + 4];
    long double coef = std::pow(centre, static_cast<long double>(n));
    for (int k = 0; k <= power::DEGREE + 3; ++k) {
      taylor[k] = coef;
      coef *= (static_cast<long double>(n) - k) / (k + 1) * (0.5L * h) / centre;
    }
    for (int k = power::DEGREE + 3; k > power::DEGREE; --k) {
      long double unit[power::DEGREE + 4] = {}, Tk[power::DEGREE + 4];
      unit[k] = 1.0L;
      chebyshev_to_monomial(unit, k + 1, Tk);    // T_k's monomial coefficients
      const long double top = taylor[k] / Tk[k];
      for (int i = 0; i < k; ++i) taylor[i] -= top * Tk[i];
      taylor[k] = 0.0L;
    }
    for (int k = 0; k <= power::DEGREE; ++k)
      table[static_cast<std::size_t>(cell) * power::CELL_STRIDE + k] =
          static_cast<double>(taylor[k]);
  }
  for (int e = 1; e < power::EXPONENTS - 1; ++e) {
    const double scale = static_cast<double>(
        std::pow(std::ldexp(1.0L, e - 1023), static_cast<long double>(n)));
    // a subnormal scale would lose digits: 0, not held
    table[power::CELLS * power::CELL_STRIDE + e] =
        scale < std::numeric_limits<double>::min() ? 0.0 : scale;
  }
}

namespace octave {
  // near-field piece i covers v in [lo, hi): octave i/4, quarter i%4
  inline void near_piece_bounds(int piece, double &lo, double &hi)
  {
    const double base = std::ldexp(1.0, piece / 4);
    lo = base * (1.0 + 0.25 * (piece % 4));
    hi = base * (1.0 + 0.25 * (piece % 4 + 1));
  }

  // f at v = 1 + c from the compact representation of a file row
  inline double compact_value(const FilmForm &form, const double *row, double v)
  {
    if (v < 16.0) {
      const int octave = static_cast<int>(std::floor(std::log2(v)));
      const double base = std::ldexp(1.0, octave);
      int quarter = static_cast<int>((v / base - 1.0) * 4.0);
      quarter = std::min(3, std::max(0, quarter));
      const int piece = 4 * octave + quarter;
      double lo, hi;
      near_piece_bounds(piece, lo, hi);
      const double x = (2.0 * v - lo - hi) / (hi - lo);
      return chebyshev_sum(row + piece * NEAR_COEFFS, NEAR_COEFFS, x);
    }
    return octave_far_field(form, v - 1.0);
  }

  // Chebyshev interpolation of g on [-1, 1] at m points, coefficients 0..m-1
  template <class G> std::vector<double> chebyshev_coefficients(const G &g, int m)
  {
    std::vector<double> val(m), coef(m, 0.0);
    for (int j = 0; j < m; ++j) val[j] = g(std::cos(PI * (j + 0.5) / m));
    for (int k = 0; k < m; ++k) {
      double s = 0.0;
      for (int j = 0; j < m; ++j) s += val[j] * std::cos(PI * k * (j + 0.5) / m);
      coef[k] = (k == 0 ? 1.0 : 2.0) * s / m;
    }
    return coef;
  }

  // Builds the run-time table: for each cell, Chebyshev interpolation at 16 points, truncated to
  // degree 7 (near-best), converted to monomials in the cell's local coordinate.
  inline void build_cells(const FilmForm &form, const double *row, std::vector<double> &cells)
  {
    cells.assign(TABLE_SIZE, 0.0);
    for (int cell = 0; cell < CELLS; ++cell) {
      const double base = std::ldexp(1.0, cell / CELLS_PER_OCTAVE);
      const double lo =
          base * (1.0 + static_cast<double>(cell % CELLS_PER_OCTAVE) / CELLS_PER_OCTAVE);
      const double hi = lo + base / CELLS_PER_OCTAVE;
      auto g = [&](double t) {
        return compact_value(form, row, 0.5 * (lo + hi) + 0.5 * (hi - lo) * t);
      };
      const auto cheb = chebyshev_coefficients(g, 16);
      chebyshev_to_monomial(cheb.data(), CELL_STRIDE,
                            &cells[static_cast<std::size_t>(cell) * CELL_STRIDE]);
    }
  }
}    // namespace octave

inline FilmFormStore make_exact_form(double n)
{
  FilmFormStore store;
  store.form.kind = FormKind::EXACT;
  store.form.n = n;
  store.form.a = exponent_a(n);
  store.form.b = exponent_b(n);
  return store;
}

// A4, A5, B3: use the fit on [c_lo, c_hi] only and continue it beyond (paper_form_continued).
// The fit must be positive there, or it would attract on approach: checked on a dense grid.
inline void set_paper_form_range(FilmForm &form, double c_lo, double c_hi)
{
  const double fit_lo = film_integral(form, c_lo), fit_hi = film_integral(form, c_hi);
  constexpr int points = 2001;
  for (int k = 0; k < points; ++k) {
    const double c = c_lo * std::pow(c_hi / c_lo, static_cast<double>(k) / (points - 1));
    const double f = film_integral(form, c);
    if (!(f > 0.0)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "form %s entry n = %.10g gives f = %.3g <= 0 at c = %.4g inside its c_range "
                    "[%g, %g] (a force that attracts on approach); refit it (e.g. squeeze-fit fit "
                    "--weights relative) or use form OCTAVE",
                    form_name(form.kind), form.n, f, c, c_lo, c_hi);
      throw CoeffFileError(buf);
    }
  }
  form.c_lo = c_lo;
  form.c_hi = c_hi;
  form.f_lo = fit_lo;
  form.f_hi = fit_hi;
  paper_continuation_powers(form.n, form.lo_power, form.hi_power);
}

// kind: the file's form; entry: one row of that file. The overload with the file's c range is
// what the pair styles and `squeeze-fit eval` use; this one gives the bare fit (fitter, checks).
inline FilmFormStore make_film_form(FormKind kind, const CoeffEntry &entry)
{
  FilmFormStore store = make_exact_form(entry.n);
  store.form.kind = kind;
  if (static_cast<int>(entry.values.size()) != form_row_length(kind))
    throw CoeffFileError("entry n = " + detail::fmt_n(entry.n) + " has " +
                         std::to_string(entry.values.size()) + " values, form " + form_name(kind) +
                         " needs " + std::to_string(form_row_length(kind)));
  if (kind == FormKind::OCTAVE) {
    const double *row = entry.values.data();
    const double *far = row + octave::NEAR_PIECES * octave::NEAR_COEFFS;
    std::copy(far, far + octave::FAR_COEFFS, store.form.far_p);
    std::copy(far + octave::FAR_COEFFS, far + 2 * octave::FAR_COEFFS, store.form.far_q);
    octave::build_cells(store.form, row, store.cells);
    build_power_table(entry.n, store.power);
    store.rebind();
  } else if (kind != FormKind::EXACT) {
    std::copy(entry.values.begin(), entry.values.end(), store.form.coeff);
    store.form.b3_power = 2.0 * entry.n - 1.0;
  }
  return store;
}

inline FilmFormStore make_film_form(const CoeffFile &file, const CoeffEntry &entry)
{
  FilmFormStore store = make_film_form(file.form, entry);
  if (file.form != FormKind::OCTAVE) {
    try {
      set_paper_form_range(store.form, file.c_min, file.c_max);
    } catch (CoeffFileError &e) {
      throw CoeffFileError(file.path + ":" + std::to_string(entry.line) + ": " + e.what());
    }
  }
  return store;
}

}    // namespace squeeze

#endif
