/* squeeze-fit: makes, evaluates and checks squeeze-powerlaw coefficient files.
   SPDX-License-Identifier: GPL-2.0-or-later

     squeeze-fit fit [--form FORM] --n LIST [--c LIST] [-o FILE]
     squeeze-fit add FILE --n LIST [-o OUT]   new n fitted as FILE's were, merged in (n ascending)
     squeeze-fit eval FILE        stdin "n c" lines -> "n c f" from the file's form
     squeeze-fit exact            stdin "n c" lines -> "n c f" from the reference evaluator
     squeeze-fit check FILE [--points N]   per n: maximum relative error against the reference

   FORM: OCTAVE (default), A5, A4, B3; --weights of their least squares: absolute (the papers',
   default) or relative. LIST: 0:3:0.05 (inclusive range), 0.2,0.4,1 or fractions
   such as 1/3. --c gives the least-squares points of A4/A5/B3 (default 20, 40, ..., 400). */

#include "fit_forms.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#ifndef SQUEEZE_VERSION
#define SQUEEZE_VERSION "unknown"
#endif

using namespace squeeze;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char *USAGE =
    "usage: squeeze-fit fit [--form OCTAVE|A5|A4|B3] --n LIST [--c LIST] [--weights absolute|relative] [-o FILE]\n"
    "       squeeze-fit add FILE --n LIST [-o OUT]   (fits LIST as FILE's entries were, merges them in)\n"
    "       squeeze-fit eval FILE      (reads 'n c' lines, writes 'n c f')\n"
    "       squeeze-fit exact          (reads 'n c' lines, writes 'n c f' from the reference)\n"
    "       squeeze-fit check FILE [--points N]\n"
    "LIST: FIRST:LAST:STEP, comma-separated values, or fractions such as 1/3 (also n in eval/exact)\n"
    "--c default for A4, A5, B3: 20,40,...,400\n";

// OCTAVE is valid on [1e-6, 1e12] as promised (and beyond: exact far field past the table)
constexpr double OCTAVE_C_MIN = 1e-6;
constexpr double OCTAVE_C_MAX = 1e12;
constexpr int CHECK_POINTS = 4000;
// header lines that record a paper form's least-squares points; `add` reads them back
constexpr const char *FIT_LINE_ABSOLUTE = " least squares (unweighted, as the papers) on c = ";
constexpr const char *FIT_LINE_RELATIVE = " relative least squares (weights 1/f^2) on c = ";

std::string format_list(const std::vector<double> &v)
{
  std::ostringstream s;
  s.precision(10);    // as n is matched: 1/3 must read back as 1/3 to 1e-9
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

std::string today()
{
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

// options after the subcommand: "--key value" pairs and positional arguments
struct Args {
  std::map<std::string, std::string> opt;
  std::vector<std::string> positional;
};

Args parse_args(int argc, char **argv, int first, const std::vector<std::string> &known)
{
  Args args;
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(a[1]) || a[1] == '.'))) {
      bool ok = false;
      for (const auto &k : known) ok = ok || (a == k);
      if (!ok) throw UsageError("unknown option '" + a + "'");
      if (i + 1 >= argc) throw UsageError("option '" + a + "' needs a value");
      args.opt[a] = argv[++i];
    } else {
      args.positional.push_back(a);
    }
  }
  return args;
}

// The header of a file: what the form is, how it was fitted, the measured error per n, and the
// commands that made it (fit, then any add), so that a file says how to remake it.
std::vector<std::string> make_header(FormKind kind, bool relative, const std::vector<double> &c_points,
                                     const CoeffFile &file, const std::vector<std::string> &commands)
{
  std::vector<std::string> h;
  h.push_back(" DATE: " + today() + " CONTRIBUTOR: squeeze-fit " SQUEEZE_VERSION " (squeeze-powerlaw)");
  h.push_back(" Coefficients of f(n,c) = integral_0^1 t^(n+2) (1 + c t^2)^-(2n+1) dt for pair_style squeeze/powerlaw");
  if (kind == FormKind::OCTAVE) {
    h.push_back(" form: OCTAVE. Near field c < 15: Chebyshev series (degree 15) on quarter octaves of v = 1 + c;");
    h.push_back("   far field c >= 15: f = u^a [P(u) + Q(u) (u^b - 1)/b], u = 1/c, a = (n+3)/2, b = (3n-1)/2,");
    h.push_back("   P, Q Chebyshev series (degree 10) on u in [0, 1/15]. Expanded at load time into degree-7");
    h.push_back("   polynomials on 1/32 octaves of v for c < 2^40 - 1; exact far field beyond.");
  } else if (kind == FormKind::A5) {
    h.push_back(" form: A5 (Huang & Xu 2002, eq. 7): f = A1/c + A2/c^1.5 + A3/c^2 + A4/c^3 + A5/c^4; values A1..A5");
  } else if (kind == FormKind::A4) {
    h.push_back(" form: A4 (Huang & Xu 2002, eq. 8): f = A1/c + A2/c^1.5 + A3/c^2 + A4/c^3; values A1..A4");
  } else {
    h.push_back(" form: B3 (Huang & Xu 2002, eq. 12): f = B1/c^2 + B2/(c^2 (1+c)^(2n-1)) + B3/(c^2 (1+c)^(2n)); values B1..B3");
  }
  if (kind != FormKind::OCTAVE) {
    h.push_back(std::string(relative ? FIT_LINE_RELATIVE : FIT_LINE_ABSOLUTE) + format_list(c_points));
    h.push_back(" outside c_range pair_style squeeze/powerlaw continues f with the exact law's exponents");
  }
  std::vector<double> ns;
  for (const auto &e : file.entries) ns.push_back(e.n);
  h.push_back(" n values: " + format_list(ns));
  char range[160];
  std::snprintf(range, sizeof range, " valid for c in [%g, %g]; measured maximum relative error per n against the", file.c_min, file.c_max);
  h.push_back(range);
  std::snprintf(range, sizeof range, " reference quadrature on %d log-spaced c in that range (not the fit points):", CHECK_POINTS);
  h.push_back(range);
  for (const auto &e : file.entries) {
    char line[96];
    std::snprintf(line, sizeof line, "   n = %-8.5g %.2e", e.n, e.max_rel_error);
    h.push_back(line);
  }
  for (const auto &c : commands) h.push_back(c);
  return h;
}

// The n of a list, each a new one: none twice in the list, none already in `have`.
void refuse_duplicate_n(const std::vector<double> &ns, const CoeffFile *have)
{
  for (std::size_t i = 0; i < ns.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k)
      if (n_matches(ns[i], ns[k]))
        throw UsageError("--n: n = " + detail::fmt_n(ns[i]) + " is given twice (a file holds one entry per n)");
    if (have && have->find(ns[i]))
      throw UsageError("--n: n = " + detail::fmt_n(ns[i]) + " is already in " + have->path);
  }
  for (double n : ns)
    if (!(n >= 0.0 && n <= 10.0)) throw UsageError("--n: flow index must be in [0, 10], got " + detail::fmt_n(n));
}

// Fails before a long fit, not after it, if the file cannot be written.
void check_writable(const std::string &path)
{
  std::string dir = ".";
  const auto slash = path.rfind('/');
  if (slash != std::string::npos) dir = slash == 0 ? "/" : path.substr(0, slash);
  const bool exists = access(path.c_str(), F_OK) == 0;
  if ((exists && access(path.c_str(), W_OK) != 0) || (!exists && access(dir.c_str(), W_OK) != 0))
    throw std::runtime_error("cannot write coefficient file '" + path + "': " + std::strerror(errno));
}

// Fits one entry per n and measures its error over the file's c range.
void fit_entries(CoeffFile &file, const std::vector<double> &ns, const std::vector<double> &c_points, bool relative)
{
  const FormKind kind = file.form;
  for (double n : ns) {
    CoeffEntry e;
    e.n = n;
    double residual = 0.0;
    if (kind == FormKind::OCTAVE)
      e.values = fit::fit_octave_row(n, residual);
    else
      e.values = fit::fit_paper_form(kind, n, c_points, residual, relative);
    const FilmFormStore store = make_film_form(kind, e);
    const auto rep = fit::measure_error(store.form, file.c_min, file.c_max, CHECK_POINTS);
    e.max_rel_error = rep.max_rel_error;
    std::fprintf(stderr, "squeeze-fit: %s n = %-8.5g residual %.2e  max rel. error %.2e (at c = %.3g, c in [%g, %g])\n",
                 form_name(kind), n, residual, rep.max_rel_error, rep.at_c, file.c_min, file.c_max);
    file.entries.push_back(std::move(e));
  }
  std::sort(file.entries.begin(), file.entries.end(),
            [](const CoeffEntry &x, const CoeffEntry &y) { return x.n < y.n; });
}

std::string command_line(int argc, char **argv)
{
  std::string command = "squeeze-fit";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  return command;
}

int cmd_fit(int argc, char **argv)
{
  const Args args = parse_args(argc, argv, 2, {"--form", "--n", "--c", "--weights", "-o"});
  bool relative = false;
  if (args.opt.count("--weights")) {
    const std::string w = args.opt.at("--weights");
    if (w != "absolute" && w != "relative")
      throw UsageError("--weights: expected 'absolute' or 'relative', got '" + w + "'");
    relative = (w == "relative");
  }
  if (!args.positional.empty()) throw UsageError("unexpected argument '" + args.positional[0] + "'");
  FormKind kind = FormKind::OCTAVE;
  if (args.opt.count("--form")) {
    try {
      kind = parse_form_name(args.opt.at("--form"));
    } catch (std::invalid_argument &e) {
      throw UsageError(std::string("--form: ") + e.what());
    }
    if (kind == FormKind::EXACT) throw UsageError("--form exact needs no fit: use 'squeeze-fit exact'");
  }
  if (!args.opt.count("--n")) throw UsageError("fit needs --n LIST (flow indices, e.g. 0:3:0.05)");
  std::vector<double> ns;
  std::vector<double> c_points = fit::default_c_points();
  try {
    ns = fit::parse_list(args.opt.at("--n"), "--n");
    if (args.opt.count("--c")) c_points = fit::parse_list(args.opt.at("--c"), "--c");
  } catch (std::invalid_argument &e) {
    throw UsageError(e.what());
  }
  refuse_duplicate_n(ns, nullptr);
  if (args.opt.count("--c")) {
    if (kind == FormKind::OCTAVE) throw UsageError("--c applies to the least-squares forms A4, A5, B3, not OCTAVE");
    for (double c : c_points)
      if (!(c > 0.0)) throw UsageError("--c: c points must be > 0, got " + std::to_string(c));
    if (static_cast<int>(c_points.size()) < form_row_length(kind))
      throw UsageError("--c: form " + std::string(form_name(kind)) + " needs at least " +
                       std::to_string(form_row_length(kind)) + " c points");
  }
  const std::string out = args.opt.count("-o") ? args.opt.at("-o") : "";
  if (!out.empty()) {
    check_writable(out);
    if (access(out.c_str(), F_OK) == 0)
      std::fprintf(stderr, "squeeze-fit: %s exists and will be replaced; 'squeeze-fit add %s --n LIST' merges into it\n",
                   out.c_str(), out.c_str());
  }

  CoeffFile file;
  file.form = kind;
  if (kind == FormKind::OCTAVE) {
    file.c_min = OCTAVE_C_MIN;
    file.c_max = OCTAVE_C_MAX;
  } else {
    file.c_min = *std::min_element(c_points.begin(), c_points.end());
    file.c_max = *std::max_element(c_points.begin(), c_points.end());
  }
  fit_entries(file, ns, c_points, relative);
  file.header = make_header(kind, relative, c_points, file,
                            {" fitter: squeeze-fit " SQUEEZE_VERSION "; command: " + command_line(argc, argv)});
  if (!out.empty()) {
    write_coeff_file(out, file);
    std::fprintf(stderr, "squeeze-fit: wrote %zu entries to %s\n", file.entries.size(), out.c_str());
  } else {
    write_coeff_file(std::cout, file);
  }
  return 0;
}

// squeeze-fit add FILE --n LIST [-o OUT]: new n values fitted the way FILE's were (form, c points
// and weights from its header) and merged in, n ascending, header rewritten to match.
int cmd_add(int argc, char **argv)
{
  const Args args = parse_args(argc, argv, 2, {"--n", "-o"});
  if (args.positional.size() != 1) throw UsageError("add needs exactly one coefficient FILE");
  if (!args.opt.count("--n")) throw UsageError("add needs --n LIST (the flow indices to add)");
  const std::string in = args.positional[0];
  const std::string out = args.opt.count("-o") ? args.opt.at("-o") : in;
  CoeffFile file = read_coeff_file(in);
  std::vector<double> ns;
  try {
    ns = fit::parse_list(args.opt.at("--n"), "--n");
  } catch (std::invalid_argument &e) {
    throw UsageError(e.what());
  }
  refuse_duplicate_n(ns, &file);

  // how the file was fitted, from the header line make_header() writes
  bool relative = false;
  std::vector<double> c_points;
  std::vector<std::string> commands;
  for (const auto &line : file.header) {
    for (const char *tag : {FIT_LINE_ABSOLUTE, FIT_LINE_RELATIVE}) {
      if (line.compare(0, std::strlen(tag), tag) != 0) continue;
      relative = tag == std::string(FIT_LINE_RELATIVE);
      std::istringstream words(line.substr(std::strlen(tag)));
      for (double c; words >> c;) c_points.push_back(c);
    }
    if (line.compare(0, 9, " fitter: ") == 0 || line.compare(0, 8, " added: ") == 0) commands.push_back(line);
  }
  if (file.form != FormKind::OCTAVE) {
    if (static_cast<int>(c_points.size()) < form_row_length(file.form) ||
        *std::min_element(c_points.begin(), c_points.end()) != file.c_min ||
        *std::max_element(c_points.begin(), c_points.end()) != file.c_max)
      throw std::runtime_error(in + ": its header does not state the c points of its " + form_name(file.form) +
                               " fit over its c_range (a line '" + FIT_LINE_ABSOLUTE +
                               "...'); refit it with squeeze-fit fit");
  }
  check_writable(out);
  fit_entries(file, ns, c_points, relative);
  commands.push_back(" added: " + today() + " n = " + format_list(ns) + "; command: " + command_line(argc, argv));
  file.header = make_header(file.form, relative, c_points, file, commands);
  // written next to the target and renamed, so that a failure leaves the old file whole
  const std::string temp = out + ".tmp";
  write_coeff_file(temp, file);
  if (std::rename(temp.c_str(), out.c_str()) != 0)
    throw std::runtime_error("cannot replace '" + out + "': " + std::strerror(errno));
  std::fprintf(stderr, "squeeze-fit: added %zu entries to %s (%zu in all)\n", ns.size(), out.c_str(), file.entries.size());
  return 0;
}

// "n c" lines from stdin -> "n c f"
template <class F> int eval_stream(F &&f)
{
  std::string line;
  int lineno = 0;
  while (std::getline(std::cin, line)) {
    ++lineno;
    std::istringstream in(line);
    std::string n_text, c_text, extra;
    if (!(in >> n_text)) continue;    // blank line
    if (!(in >> c_text) || (in >> extra))
      throw std::runtime_error("stdin line " + std::to_string(lineno) + ": expected 'n c', got '" + line + "'");
    // n as --n takes it (0.5, 1/3), c a number
    double n = 0.0, c = 0.0;
    try {
      if (n_text.find_first_of(":,") != std::string::npos)
        throw std::invalid_argument("n: expected a number or a fraction P/Q, got '" + n_text + "'");
      n = fit::parse_list(n_text, "n")[0];
      c = fit::parse_list(c_text, "c")[0];
      if (c_text.find_first_of(":,") != std::string::npos) throw std::invalid_argument("c: expected a number");
    } catch (std::invalid_argument &e) {
      throw std::runtime_error("stdin line " + std::to_string(lineno) + ": " + e.what());
    }
    if (!(c >= 0.0) || !(n >= 0.0))
      throw std::runtime_error("stdin line " + std::to_string(lineno) + ": need n >= 0 and c >= 0, got '" + line + "'");
    std::printf("%.17g %.17g %.17g\n", n, c, f(n, c));
  }
  return 0;
}

int cmd_eval(int argc, char **argv)
{
  const Args args = parse_args(argc, argv, 2, {});
  if (args.positional.size() != 1) throw UsageError("eval needs exactly one coefficient FILE");
  const CoeffFile file = read_coeff_file(args.positional[0]);
  std::map<double, FilmFormStore> forms;
  return eval_stream([&](double n, double c) {
    auto it = forms.find(n);
    if (it == forms.end()) {
      const CoeffEntry *e = file.find(n);
      if (!e)
        throw std::runtime_error("n = " + detail::fmt_n(n) + " is not in " + file.path + " (nearest: " +
                                 file.nearest_n(n) + "); add it with: " + fit_command_hint(n, file.form, file.path));
      // as the pair style evaluates it: paper forms continued outside the file's c range
      it = forms.emplace(n, make_film_form(file, *e)).first;
    }
    return film_integral(it->second.form, c);
  });
}

int cmd_check(int argc, char **argv)
{
  const Args args = parse_args(argc, argv, 2, {"--points"});
  if (args.positional.size() != 1) throw UsageError("check needs exactly one coefficient FILE");
  int points = 20011;    // prime: the grid shares no points with the fitter's 4000
  if (args.opt.count("--points")) {
    points = std::atoi(args.opt.at("--points").c_str());
    if (points < 10) throw UsageError("--points must be >= 10, got '" + args.opt.at("--points") + "'");
  }
  const CoeffFile file = read_coeff_file(args.positional[0]);
  std::printf("# %s: form %s, c in [%g, %g], %d points per n\n# n max_rel_error at_c stated_in_file\n",
              file.path.c_str(), form_name(file.form), file.c_min, file.c_max, points);
  double worst = 0.0;
  for (const auto &e : file.entries) {
    const FilmFormStore store = make_film_form(file.form, e);
    const auto rep = fit::measure_error(store.form, file.c_min, file.c_max, points);
    std::printf("%.10g %.3e %.6g %.3e\n", e.n, rep.max_rel_error, rep.at_c, e.max_rel_error);
    worst = std::fmax(worst, rep.max_rel_error);
  }
  std::printf("# worst %.3e\n", worst);
  return 0;
}

}    // namespace

int main(int argc, char **argv)
{
  if (argc < 2) {
    std::fputs(USAGE, stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "fit") return cmd_fit(argc, argv);
    if (cmd == "add") return cmd_add(argc, argv);
    if (cmd == "eval") return cmd_eval(argc, argv);
    if (cmd == "check") return cmd_check(argc, argv);
    if (cmd == "exact") {
      if (argc != 2) throw UsageError("exact takes no arguments");
      return eval_stream([](double n, double c) { return film_integral_reference(n, c); });
    }
    if (cmd == "-h" || cmd == "--help") {
      std::fputs(USAGE, stdout);
      return 0;
    }
    throw UsageError("unknown command '" + cmd + "'");
  } catch (UsageError &e) {
    std::fprintf(stderr, "squeeze-fit: %s\n%s", e.what(), USAGE);
    return 2;
  } catch (std::exception &e) {
    std::fprintf(stderr, "squeeze-fit: %s\n", e.what());
    return 1;
  }
}
