/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw, its files: the coefficient file (found as LAMMPS
   finds potentials, read on every rank), restart files and data files.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "pair_squeeze_powerlaw.h"

#include "comm.h"
#include "error.h"
#include "memory.h"
#include "squeeze_compat.h"
#include "utils.h"

#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace LAMMPS_NS;
using squeeze::FilmMode;
using squeeze::FormKind;

static constexpr const char *DEFAULT_FILE = "squeeze-default.sqz";      // OCTAVE, n = 0:3:0.05
static constexpr const char *PAPER_A5_FILE = "squeeze-paper-A5.sqz";    // A5, n = 0:1.5:0.1

// Resolves and reads the coefficient file on every rank (files are small).
// Where the coefficient file NAME is, as LAMMPS finds potentials (utils::get_potential_file_path:
// the working directory, then $LAMMPS_POTENTIALS); then the potentials folder of the LAMMPS
// installation this style was built for (SQUEEZE_INSTALLED_POTENTIALS, set by our CMake, where
// `cmake --install` puts the shipped files). Empty, with the reason in `missing`, where it is in
// none of them.
std::string PairSqueezePowerlaw::locate_coefficient_file(const std::string &name,
                                                         std::string &missing)
{
#ifdef SQUEEZE_INSTALLED_POTENTIALS
  const std::string installed = SQUEEZE_INSTALLED_POTENTIALS;
#else
  const std::string installed;
#endif
  std::string path = utils::get_potential_file_path(name);
  if (path.empty() && !installed.empty() && std::ifstream(installed + "/" + name).good())
    path = installed + "/" + name;
  if (path.empty()) {
    missing = fmt::format(
        "{} not found: looked in the working directory, in $LAMMPS_POTENTIALS ({}){}; set "
        "LAMMPS_POTENTIALS to the potentials folder of squeeze-powerlaw or install it (cmake "
        "--install)",
        name, getenv("LAMMPS_POTENTIALS") ? getenv("LAMMPS_POTENTIALS") : "not set",
        installed.empty() ? std::string(" (this build knows no installed share/lammps/potentials)")
                          : " and in " + installed);
    return path;
  }
  char resolved[PATH_MAX];
  if (realpath(path.c_str(), resolved)) path = resolved;
  return path;
}

void PairSqueezePowerlaw::broadcast_string(std::string &s)
{
  int length = static_cast<int>(s.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  s.resize(length);
  if (length > 0) MPI_Bcast(&s[0], length, MPI_CHAR, 0, world);
}

void PairSqueezePowerlaw::read_coefficients()
{
  stores.clear();
  file = squeeze::CoeffFile();
  coeff_path.clear();
  if (form_given && kind == FormKind::EXACT) return;    // reference evaluator: no file

  std::string name = coeff_request;
  if (name.empty()) {
    if (!form_given || kind == FormKind::OCTAVE)
      name = DEFAULT_FILE;
    else if (kind == FormKind::A5)
      name = PAPER_A5_FILE;
    else
      error->all(
          FLERR,
          "pair_style squeeze/powerlaw: no coefficient file ships with form {}; give coeffs FILE "
          "(made by: squeeze-fit fit --form {} --n N -o FILE)",
          squeeze::form_name(kind), squeeze::form_name(kind));
  }
  // Rank 0 finds and reads the file; every rank parses the same text (the reader's messages
  // name the file and line on every rank, so errors stay error->all).
  std::string path, text, missing;
  if (comm->me == 0) {
    path = locate_coefficient_file(name, missing);
    if (!path.empty()) {
      std::ifstream in(path);
      std::ostringstream content;
      content << in.rdbuf();
      if (!in) missing = fmt::format("cannot read {}", path);
      text = content.str();
    }
  }
  for (std::string *s : {&path, &text, &missing}) broadcast_string(*s);
  if (!missing.empty())
    error->all(FLERR, "pair_style squeeze/powerlaw: coefficient file {}", missing);
  std::string failure;
  try {
    std::istringstream in(text);
    file = squeeze::read_coeff_stream(in, path);
  } catch (std::exception &e) {
    failure = e.what();
  }
  if (!failure.empty()) error->all(FLERR, "pair_style squeeze/powerlaw: {}", failure);
  if (form_given && kind != file.form)
    error->all(
        FLERR,
        "pair_style squeeze/powerlaw: form {} requested, but coefficient file {} holds form {}",
        squeeze::form_name(kind), path, squeeze::form_name(file.form));
  kind = file.form;
  coeff_path = path;
}

// The evaluator for flow index n, built once per n and kept while the settings stand.
const squeeze::FilmForm &PairSqueezePowerlaw::film_form_for(double n)
{
  for (const auto &s : stores)
    if (squeeze::n_matches(n, s->form.n)) return s->form;
  const squeeze::CoeffEntry *entry = nullptr;
  if (kind != FormKind::EXACT) {
    entry = file.find(n);
    if (!entry)
      error->all(FLERR,
                 "pair_coeff squeeze/powerlaw: flow index n = {} is not in coefficient file {} "
                 "(nearest n: {}; n matches within 1e-9 relative); add it with: {}",
                 n, coeff_path, file.nearest_n(n), squeeze::fit_command_hint(n, kind, coeff_path));
  }
  std::string failure;
  try {
    // paper forms: used as fitted on the file's c range, continued outside it
    stores.emplace_back(new squeeze::FilmFormStore(entry ? squeeze::make_film_form(file, *entry)
                                                         : squeeze::make_exact_form(n)));
  } catch (std::exception &e) {
    failure = e.what();
  }
  if (!failure.empty()) error->all(FLERR, "pair_coeff squeeze/powerlaw: {}", failure);
  return stores.back()->form;
}

/* ----------------------------------------------------------------------
   restart: settings (file name as given, form) and per-pair coefficients; the file is re-read
------------------------------------------------------------------------- */

void PairSqueezePowerlaw::write_restart_settings(FILE *fp)
{
  const int len = static_cast<int>(coeff_request.size());
  const int given = form_given ? 1 : 0;
  const int k = static_cast<int>(kind);
  fwrite(&len, sizeof(int), 1, fp);
  fwrite(coeff_request.data(), sizeof(char), len, fp);
  fwrite(&given, sizeof(int), 1, fp);
  fwrite(&k, sizeof(int), 1, fp);
  // stable: 0 no, 1 yes (stable_pairs stiff), 2 yes with stable_pairs all; plus 4 x stable_serial
  // (0 auto, 1 yes, 2 no: files written before the keyword read as auto)
  const int serial = static_cast<int>(stable_serial);
  const int mode[3] = {(stable ? (stable_all ? 2 : 1) : 0) + 4 * serial, check_every, stable_iter};
  fwrite(mode, sizeof(int), 3, fp);
  fwrite(&stable_tol, sizeof(double), 1, fp);
}

void PairSqueezePowerlaw::read_restart_settings(FILE *fp)
{
  int len = 0, given = 0, k = 0, mode[3] = {0, 1000, 50};
  double tol = 1e-10;
  std::vector<char> buf;
  if (comm->me == 0) {
    utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, error);
    buf.resize(len + 1, '\0');
    utils::sfread(FLERR, buf.data(), sizeof(char), len, fp, nullptr, error);
    utils::sfread(FLERR, &given, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &k, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, mode, sizeof(int), 3, fp, nullptr, error);
    utils::sfread(FLERR, &tol, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(mode, 3, MPI_INT, 0, world);
  MPI_Bcast(&tol, 1, MPI_DOUBLE, 0, world);
  const int serial = mode[0] / 4;
  if (serial < 0 || serial > 2)
    error->all(FLERR,
               "pair_style squeeze/powerlaw: restart file holds stable mode {}, expected 0-2 plus "
               "4 x stable_serial (0-2)",
               mode[0]);
  stable_serial = static_cast<StableSerial>(serial);
  mode[0] %= 4;
  stable = mode[0] != 0;
  stable_all = mode[0] == 2;
  check_every = mode[1];
  stable_iter = mode[2];
  stable_tol = tol;
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  buf.resize(len + 1, '\0');
  MPI_Bcast(buf.data(), len + 1, MPI_CHAR, 0, world);
  MPI_Bcast(&given, 1, MPI_INT, 0, world);
  MPI_Bcast(&k, 1, MPI_INT, 0, world);
  coeff_request.assign(buf.data(), len);
  form_given = given != 0;
  kind = static_cast<FormKind>(k);
  read_coefficients();
}

void PairSqueezePowerlaw::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        const double row[6] = {K[i][j],       nflow[i][j],   gapcut[i][j],
                               smin_in[i][j], vreg_in[i][j], film_value[i][j]};
        fwrite(row, sizeof(double), 6, fp);
        fwrite(&film_mode[i][j], sizeof(int), 1, fp);
      }
    }
  }
}

void PairSqueezePowerlaw::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double row[6];
        if (me == 0) {
          utils::sfread(FLERR, row, sizeof(double), 6, fp, nullptr, error);
          utils::sfread(FLERR, &film_mode[i][j], sizeof(int), 1, fp, nullptr, error);
        }
        MPI_Bcast(row, 6, MPI_DOUBLE, 0, world);
        MPI_Bcast(&film_mode[i][j], 1, MPI_INT, 0, world);
        K[i][j] = row[0];
        nflow[i][j] = row[1];
        gapcut[i][j] = row[2];
        smin_in[i][j] = row[3];
        vreg_in[i][j] = row[4];
        film_value[i][j] = row[5];
      }
    }
  }
}

/* ----------------------------------------------------------------------
   data files: the pair_coeff arguments after I J, defaults left out
------------------------------------------------------------------------- */

std::string PairSqueezePowerlaw::pair_coeff_line(int i, int j) const
{
  std::string line = fmt::format("{:.17g} {:.17g} {:.17g}", K[i][j], nflow[i][j], gapcut[i][j]);
  switch (static_cast<FilmMode>(film_mode[i][j])) {
    case FilmMode::IMMERSED:
      break;
    case FilmMode::RADIUS:
      line += fmt::format(" film radius {:.17g}", film_value[i][j]);
      break;
    case FilmMode::RATIO:
      line += fmt::format(" film ratio {:.17g}", film_value[i][j]);
      break;
  }
  if (smin_in[i][j] >= 0.0) line += fmt::format(" smin {:.17g}", smin_in[i][j]);
  if (vreg_in[i][j] >= 0.0) line += fmt::format(" vreg {:.17g}", vreg_in[i][j]);
  if (vreg_in[i][j] == VREG_AUTO) line += " vreg auto";
  return line;
}

void PairSqueezePowerlaw::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) fmt::print(fp, "{} {}\n", i, pair_coeff_line(i, i));
}

void PairSqueezePowerlaw::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      fmt::print(fp, "{} {} {}\n", i, j, pair_coeff_line(i, j));
}
