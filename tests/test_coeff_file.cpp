/* Coefficient files: round trip, selection of n, and every malformed case.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

using namespace squeeze;

namespace {
std::string temp_path(const std::string &name)
{
  return ::testing::TempDir() + "squeeze_" + name + ".sqz";
}

std::string write_text(const std::string &name, const std::string &text)
{
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// the error message of reading `text`, or "" when it reads
std::string read_error(const std::string &name, const std::string &text)
{
  const std::string path = write_text(name, text);
  try {
    read_coeff_file(path);
  } catch (CoeffFileError &e) {
    return e.what();
  }
  return "";
}

const char *GOOD_A5 = "# DATE: 2026-12-14 CONTRIBUTOR: test\n"
                      "form A5\n"
                      "c_range 2 400\n"
                      "n 0 max_rel_error 1e-3 values 5\n 1 -1.569 0.993 -0.303 0.105\n"
                      "n 0.5 max_rel_error 1e-2 values 5\n 1 2 3\n 4 5\n";
}    // namespace

TEST(CoeffFile, ReadsHeaderFormRangeAndEntries)
{
  const auto f = read_coeff_file(write_text("good", GOOD_A5));
  EXPECT_EQ(f.form, FormKind::A5);
  ASSERT_EQ(f.entries.size(), 2u);
  EXPECT_EQ(f.header.size(), 1u);
  EXPECT_EQ(f.c_min, 2.0);
  EXPECT_EQ(f.c_max, 400.0);
  EXPECT_EQ(f.entries[1].values[4], 5.0);
  EXPECT_EQ(f.entries[1].line, 6);
  EXPECT_NE(f.find(0.5), nullptr);
  EXPECT_EQ(f.find(0.25), nullptr);
  EXPECT_EQ(f.nearest_n(0.25), "0 and 0.5");
  EXPECT_EQ(f.nearest_n(0.7), "0.5 (largest in the file)");
}

TEST(CoeffFile, KeepsOnlyTheRequestedN)
{
  const auto f = read_coeff_file(write_text("only", GOOD_A5), {0.5});
  ASSERT_EQ(f.entries.size(), 1u);
  EXPECT_EQ(f.entries[0].n, 0.5);
  EXPECT_EQ(f.all_n.size(), 2u);
}

TEST(CoeffFile, RoundTripIsBitExact)
{
  CoeffFile f;
  f.form = FormKind::OCTAVE;
  f.c_min = 1e-6;
  f.c_max = 1e12;
  f.header = {" DATE: 2026-12-14 CONTRIBUTOR: test", " second line"};
  for (double n : {1.0 / 3.0, 0.5, 2.95}) {
    CoeffEntry e;
    e.n = n;
    double residual;
    e.values = fit::fit_octave_row(n, residual);
    e.max_rel_error = 1.5e-14;
    f.entries.push_back(e);
  }
  const std::string path = temp_path("roundtrip");
  write_coeff_file(path, f);
  const auto g = read_coeff_file(path);
  EXPECT_EQ(g.header, f.header);
  EXPECT_EQ(g.form, f.form);
  ASSERT_EQ(g.entries.size(), f.entries.size());
  for (std::size_t i = 0; i < f.entries.size(); ++i) {
    EXPECT_EQ(g.entries[i].n, f.entries[i].n);
    EXPECT_EQ(g.entries[i].values, f.entries[i].values);    // %.17g: every double survives
  }
  // the form built from the file is the form built from the fit
  const auto a = make_film_form(FormKind::OCTAVE, f.entries[0]), b = make_film_form(FormKind::OCTAVE, g.entries[0]);
  for (double c : {1e-5, 0.7, 33.0, 1e9}) EXPECT_EQ(film_integral(a.form, c), film_integral(b.form, c));
}

TEST(CoeffFile, MissingFile)
{
  try {
    read_coeff_file("/nonexistent/dir/x.sqz");
    FAIL() << "no error";
  } catch (CoeffFileError &e) {
    EXPECT_NE(std::string(e.what()).find("cannot open coefficient file '/nonexistent/dir/x.sqz'"), std::string::npos) << e.what();
  }
}

TEST(CoeffFile, MalformedFilesNameFileLineAndExpectation)
{
  struct Case {
    const char *name, *text, *expect;
  };
  const Case cases[] = {
      {"empty", "# only a comment\n", ":1: file is empty, expected 'form NAME'"},
      {"noform", "c_range 2 400\n", ":1: expected 'form NAME' first, got 'c_range'"},
      {"unknownform", "form A7\n", ":1: unknown form 'A7', expected one of A4, A5, B3, OCTAVE"},
      {"norange", "form A5\nn 0 max_rel_error 0 values 5\n", ":2: expected 'c_range', got 'n'"},
      {"badrange", "form A5\nc_range 400 2\n", ":2: c_range must satisfy 0 < min < max"},
      {"nonnumeric", "form A5\nc_range 2 400\nn 0 max_rel_error 0 values 5\n1 2 x 4 5\n",
       ":4: expected a number for value 3 of n = 0, got 'x'"},
      {"nan", "form A5\nc_range 2 400\nn 0 max_rel_error 0 values 5\n1 2 nan 4 5\n",
       ":4: value 3 of n = 0 must be finite, got 'nan'"},
      {"inf", "form A5\nc_range 2 400\nn 0 max_rel_error 0 values 5\n1 2 3 4 inf\n",
       ":4: value 5 of n = 0 must be finite, got 'inf'"},
      {"truncated", "form A5\nc_range 2 400\nn 0 max_rel_error 0 values 5\n1 2 3\n",
       ":4: file is truncated: n = 0 expects 5 values, found 3"},
      {"truncatedentry", "form A5\nc_range 2 400\nn 0 max_rel_error 0 values 5\n1 2 3\nn 1 max_rel_error 0 values 5\n",
       ":5: entry n = 0 is truncated: expects 5 values, found 3"},
      {"duplicate", "form A5\nc_range 2 400\nn 0.5 max_rel_error 0 values 5\n1 2 3 4 5\nn 0.5 max_rel_error 0 values 5\n1 2 3 4 5\n",
       ":5: duplicate entry for n = 0.5 (first at line 3)"},
      {"count", "form A5\nc_range 2 400\nn 0.5 max_rel_error 0 values 4\n1 2 3 4\n",
       ":3: form A5 has 5 values per entry, n = 0.5 declares 4"},
      {"negativen", "form A5\nc_range 2 400\nn -0.5 max_rel_error 0 values 5\n1 2 3 4 5\n",
       ":3: flow index n must be >= 0, got -0.5"},
      {"noentries", "form A5\nc_range 2 400\n", ":2: file has no entries"},
      {"garbage", "form A5\nc_range 2 400\nentry 0.5\n", ":3: expected 'n VALUE max_rel_error E values K', got 'entry'"},
      {"exactform", "form exact\n", ":1: form 'exact' needs no coefficient file"},
  };
  for (const auto &c : cases) {
    const std::string msg = read_error(c.name, c.text);
    EXPECT_NE(msg.find(temp_path(c.name) + c.expect), std::string::npos) << c.name << ": got '" << msg << "'";
  }
}

TEST(CoeffFile, NNotInFileNamesNearestAndTheFitCommand)
{
  const auto f = read_coeff_file(write_text("hint", GOOD_A5));
  EXPECT_EQ(f.find(0.37), nullptr);
  EXPECT_EQ(f.nearest_n(0.37), "0 and 0.5");
  EXPECT_EQ(fit_command_hint(0.37, FormKind::A5), "squeeze-fit fit --form A5 --n 0.37 -o FILE");
}

TEST(CoeffFile, ShippedFilesReadAndHoldWhatTheirHeadersSay)
{
  const auto def = read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-default.sqz");
  EXPECT_EQ(def.form, FormKind::OCTAVE);
  EXPECT_EQ(def.entries.size(), 61u);    // n = 0, 0.05, ..., 3
  EXPECT_NE(def.find(0.35), nullptr);
  EXPECT_NE(def.find(3.0), nullptr);
  for (const auto &e : def.entries) EXPECT_LE(e.max_rel_error, 1e-12) << "n=" << e.n;
  EXPECT_NE(def.header.at(0).find("DATE:"), std::string::npos);
  // no UNITS tag: f is dimensionless, and LAMMPS's potential reader would check one against
  // the deck's unit style
  EXPECT_EQ(def.header.at(0).find("UNITS:"), std::string::npos);
  EXPECT_NE(def.header.at(0).find("CONTRIBUTOR:"), std::string::npos);
  const auto a5 = read_coeff_file(std::string(SQUEEZE_POTENTIALS_DIR) + "/squeeze-paper-A5.sqz");
  EXPECT_EQ(a5.form, FormKind::A5);
  EXPECT_EQ(a5.entries.size(), 16u);    // n = 0, 0.1, ..., 1.5
  // an entry from the shipped file evaluates f to its stated accuracy
  const auto store = make_film_form(def.form, *def.find(0.35));
  for (double c : squeeze_test::log_grid(1e-6, 1e12, 500))
    EXPECT_LE(squeeze_test::rel_err(film_integral(store.form, c), film_integral_reference(0.35, c)), 1e-12);
}

TEST(CoeffFile, NMatchesWithinOneInABillionRelative)
{
  const std::string text = "form A5\nc_range 2 400\n"
                           "n 0.33333333333333331 max_rel_error 1e-3 values 5\n 1 2 3 4 5\n"
                           "n 0 max_rel_error 1e-3 values 5\n 1 2 3 4 5\n"
                           "n 2.5 max_rel_error 1e-3 values 5\n 1 2 3 4 5\n";
  const auto f = read_coeff_file(write_text("third", text));
  for (double n : {1.0 / 3.0, 0.333333333, 0.3333333333, 0.3333333336})
    EXPECT_NE(f.find(n), nullptr) << n;
  for (double n : {0.3333, 0.33333333, 0.3333333340}) EXPECT_EQ(f.find(n), nullptr) << n;
  EXPECT_NE(f.find(0.0), nullptr);
  EXPECT_EQ(f.find(1e-12), nullptr);
  EXPECT_NE(f.find(2.5 * (1 + 9e-10)), nullptr);
  EXPECT_EQ(f.find(2.5 * (1 + 2e-9)), nullptr);
  EXPECT_EQ(f.nearest_n(0.3333), "0 and 0.3333333333");
  // two entries within the tolerance are one n twice
  const std::string dup = "form A5\nc_range 2 400\n"
                          "n 0.333333333 max_rel_error 1e-3 values 5\n 1 2 3 4 5\n"
                          "n 0.33333333333333331 max_rel_error 1e-3 values 5\n 1 2 3 4 5\n";
  EXPECT_NE(read_error("third-dup", dup).find("duplicate entry for n = 0.3333333333"), std::string::npos)
      << read_error("third-dup", dup);
  EXPECT_EQ(fit_command_hint(0.4, FormKind::OCTAVE, "my.sqz"),
            "squeeze-fit add my.sqz --n 0.4 (into a copy of the file, if it is not yours)");
}
