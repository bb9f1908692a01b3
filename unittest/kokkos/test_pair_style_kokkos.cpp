/* ----------------------------------------------------------------------
   squeeze-powerlaw: the force-style YAML cases of squeeze/powerlaw, run with squeeze/powerlaw/kk.
   SPDX-License-Identifier: GPL-2.0-or-later

   LAMMPS 29 Sep 2021's test_pair_style has no Kokkos fixture, so this program reads the same
   YAML files with the harness's own reader (test_main.cpp, test_config_reader.cpp) and, for
   newton on and off:
     1. runs the CPU style: `run 0`, then 4 steps of nve (the harness's run_lammps);
     2. runs every Kokkos variant below the same way and compares
        - forces and stress with the YAML reference data, to the case's epsilon (x5 for forces
          after the run, x10 for the stress, as the harness allows its OPENMP variant);
        - forces per atom with the CPU style: |f_kk - f_cpu| <= 1e-13 |f_cpu|; stress and the sum
          of the per-atom virial (compute stress/atom) to 1e-13 of their largest component;
     3. restarts the Kokkos run from its restart file: forces as the reference.
   Variants: half list (package kokkos default; with several threads LAMMPS makes it a
   half/thread list and the style combines the threads' forces as LAMMPS's NeedDup/AtomicDup
   choose: duplicated on OpenMP) and full list (neigh full, which LAMMPS allows with newton off
   only since 2022, so it runs with newton off in every release).
   Kokkos can be initialised once per process, so the thread count is fixed per run of this
   program: SQUEEZE_KK_THREADS (default 1); ctest runs it with 1 and 2 threads.
   The `form exact` case must fail with the Kokkos style's error message.
------------------------------------------------------------------------- */

#include "error_stats.h"
#include "test_config.h"
#include "test_main.h"

#include "atom.h"
#include "compute.h"
#include "exceptions.h"
#include "force.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "pair.h"
#include "utils.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <mpi.h>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using ::testing::HasSubstr;

// the force-style harness's main() calls this for -g/-u; references come from the CPU harness
void generate_yaml_file(const char *, const TestConfig &)
{
  std::cerr << "test_pair_style_kokkos does not write references: generate them with test_pair_style -g\n";
}

namespace {

constexpr double CPU_TOLERANCE = 1e-13;    // Kokkos against the CPU style, relative

int kokkos_threads()
{
  const char *env = std::getenv("SQUEEZE_KK_THREADS");
  return env ? std::max(1, std::atoi(env)) : 1;
}

struct Variant {
  std::string name;
  std::vector<std::string> args;    // command line after the common part
  bool needs_newton_off;
};

std::vector<Variant> kokkos_variants()
{
  const std::string t = std::to_string(kokkos_threads());
  return {{"kk t" + t + " half", {"-k", "on", "t", t, "-sf", "kk"}, false},
          {"kk t" + t + " full", {"-k", "on", "t", t, "-sf", "kk", "-pk", "kokkos", "neigh", "full", "newton", "off"},
           true}};
}

struct State {
  std::vector<coord_t> f;    // by atom id (index 0 unused)
  double stress[6];
  double vatom_sum[6];       // sum of compute stress/atom over atoms (pair part)
};

State state_of(LAMMPS *lmp)
{
  State s;
  const int nlocal = lmp->atom->nlocal;
  s.f.assign(lmp->atom->natoms + 1, coord_t{0.0, 0.0, 0.0});
  for (int i = 0; i < nlocal; ++i) {
    const int id = lmp->atom->tag[i];
    s.f[id] = coord_t{lmp->atom->f[i][0], lmp->atom->f[i][1], lmp->atom->f[i][2]};
  }
  for (int k = 0; k < 6; ++k) s.stress[k] = lmp->force->pair->virial[k];
  for (double &v : s.vatom_sum) v = 0.0;
  const int id = lmp->modify->find_compute("squeeze_vsum");
  if (id >= 0) {
    const double *sum = lmp->modify->compute[id]->vector;
    lmp->modify->compute[id]->compute_vector();
    for (int k = 0; k < 6; ++k) s.vatom_sum[k] = sum[k];
  }
  return s;
}

class LammpsRun {
 public:
  LammpsRun(const std::vector<std::string> &extra, bool newton) : newton(newton)
  {
    std::vector<std::string> words = {"PairStyleKokkos", "-log", "none", "-echo", "screen", "-nocite"};
    words.insert(words.end(), extra.begin(), extra.end());
    std::vector<char *> argv;
    for (auto &w : words) argv.push_back(&w[0]);
    quiet([&] { lmp = new LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD); });
  }
  ~LammpsRun()
  {
    if (!verbose) ::testing::internal::CaptureStdout();
    delete lmp;
    if (!verbose) ::testing::internal::GetCapturedStdout();
    std::remove(restart_file().c_str());
  }
  void cmd(const std::string &line) { lmp->input->one(line.c_str()); }

  // the harness's init_lammps(), then run 0
  void init()
  {
    quiet([&] {
      cmd(std::string("variable newton_pair index ") + (newton ? "on" : "off"));
      cmd("variable input_dir index " + INPUT_FOLDER);
      for (auto &c : test_config.pre_commands) cmd(c);
      lmp->input->file((INPUT_FOLDER + "/" + test_config.input_file).c_str());
      cmd("pair_style " + test_config.pair_style);
      for (auto &c : test_config.pair_coeff) cmd("pair_coeff " + c);
      for (auto &c : test_config.post_commands) cmd(c);
      cmd("compute squeeze_sa all stress/atom NULL pair");
      cmd("compute squeeze_vsum all reduce sum c_squeeze_sa[1] c_squeeze_sa[2] c_squeeze_sa[3] c_squeeze_sa[4] "
          "c_squeeze_sa[5] c_squeeze_sa[6]");
      cmd("thermo_style custom step temp pe press c_squeeze_vsum[1]");
      cmd("run 0 post no");
      cmd("write_restart " + restart_file());
    });
  }
  // the harness's run_lammps()
  void run()
  {
    quiet([&] {
      cmd("fix 1 all nve");
      cmd("compute pe all pe/atom pair");
      cmd("compute sum all reduce sum c_pe");
      cmd("thermo_style custom step temp pe press c_sum c_squeeze_vsum[1]");
      cmd("thermo 2");
      cmd("run 4 post no");
    });
  }
  // the harness's restart_lammps()
  void restart()
  {
    quiet([&] {
      cmd("clear");
      cmd(newton ? "newton on" : "newton off");
      cmd("read_restart " + restart_file());
      for (auto &c : test_config.post_commands) cmd(c);
      cmd("run 0 post no");
    });
  }
  template <class F> void quiet(F f)
  {
    if (!verbose) ::testing::internal::CaptureStdout();
    try {
      f();
    } catch (...) {
      if (!verbose) ::testing::internal::GetCapturedStdout();
      throw;
    }
    if (!verbose) ::testing::internal::GetCapturedStdout();
  }
  std::string style() const { return lmp->force->pair_style; }
  // per thread count: ctest may run the 1- and 2-thread tests of a case at the same time
  static std::string restart_file()
  {
    return test_config.basename + ".kk" + std::to_string(kokkos_threads()) + ".restart";
  }

  LAMMPS *lmp = nullptr;
  bool newton;
};

void expect_reference(const State &s, const std::vector<coord_t> &f_ref, const stress_t &stress_ref, double eps_f,
                      double eps_s, const std::string &what)
{
  ErrorStats stats;
  ASSERT_EQ(s.f.size(), f_ref.size()) << what;
  for (std::size_t i = 1; i < s.f.size(); ++i) {
    EXPECT_FP_LE_WITH_EPS(s.f[i].x, f_ref[i].x, eps_f);
    EXPECT_FP_LE_WITH_EPS(s.f[i].y, f_ref[i].y, eps_f);
    EXPECT_FP_LE_WITH_EPS(s.f[i].z, f_ref[i].z, eps_f);
  }
  if (print_stats) std::cerr << what << " forces against reference: " << stats << "\n";
  stats.reset();
  const double ref[6] = {stress_ref.xx, stress_ref.yy, stress_ref.zz, stress_ref.xy, stress_ref.xz, stress_ref.yz};
  for (int k = 0; k < 6; ++k) EXPECT_FP_LE_WITH_EPS(s.stress[k], ref[k], eps_s);
  if (print_stats) std::cerr << what << " stress against reference: " << stats << "\n";
}

double largest(const double *v)
{
  double m = 0.0;
  for (int k = 0; k < 6; ++k) m = std::max(m, std::fabs(v[k]));
  return m;
}

void expect_cpu(const State &kk, const State &cpu, const std::string &what)
{
  ASSERT_EQ(kk.f.size(), cpu.f.size()) << what;
  double worst = 0.0;
  for (std::size_t i = 1; i < kk.f.size(); ++i) {
    const double dx = kk.f[i].x - cpu.f[i].x, dy = kk.f[i].y - cpu.f[i].y, dz = kk.f[i].z - cpu.f[i].z;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double m = std::sqrt(cpu.f[i].x * cpu.f[i].x + cpu.f[i].y * cpu.f[i].y + cpu.f[i].z * cpu.f[i].z);
    const double rel = m > 0.0 ? d / m : d;
    worst = std::max(worst, rel);
    EXPECT_LE(rel, CPU_TOLERANCE) << what << ": atom " << i << " |f_kk - f_cpu| = " << d << ", |f_cpu| = " << m;
  }
  const double smax = largest(cpu.stress), vmax = largest(cpu.vatom_sum);
  for (int k = 0; k < 6; ++k) {
    EXPECT_LE(std::fabs(kk.stress[k] - cpu.stress[k]), CPU_TOLERANCE * smax) << what << ": stress " << k;
    EXPECT_LE(std::fabs(kk.vatom_sum[k] - cpu.vatom_sum[k]), CPU_TOLERANCE * vmax) << what << ": stress/atom sum " << k;
  }
  if (print_stats) std::cerr << what << ": largest per-atom relative difference to CPU " << worst << "\n";
}

bool is_exact_case() { return test_config.pair_style.find("exact") != std::string::npos; }

}    // namespace

TEST(PairStyleKokkos, against_reference_and_cpu)
{
  if (!LAMMPS::is_installed_pkg("KOKKOS")) GTEST_SKIP() << "LAMMPS without KOKKOS";
  if (is_exact_case()) GTEST_SKIP() << "form exact is host-only (see the exact_is_refused test)";
  const double eps = test_config.epsilon;

  for (const bool newton : {true, false}) {
    const std::string nt = newton ? "newton on" : "newton off";
    // one LAMMPS instance at a time: LAMMPS registers a plugin's styles only in the first of
    // several instances that live at once (its plugin list is per process)
    State cpu_init, cpu_run;
    {
      LammpsRun cpu({}, newton);
      cpu.init();
      cpu_init = state_of(cpu.lmp);
      cpu.run();
      cpu_run = state_of(cpu.lmp);
    }
    expect_reference(cpu_init, test_config.init_forces, test_config.init_stress, eps, eps, "cpu init, " + nt);

    for (const auto &variant : kokkos_variants()) {
      if (variant.needs_newton_off && newton) continue;
      const std::string what = variant.name + ", " + nt;
      LammpsRun kk(variant.args, newton);
      kk.init();
      ASSERT_EQ(kk.style(), test_config.pair_style.substr(0, test_config.pair_style.find(' ')) + "/kk") << what;
      const State kk_init = state_of(kk.lmp);
      expect_reference(kk_init, test_config.init_forces, test_config.init_stress, eps, 10 * eps, what + ", run 0");
      expect_cpu(kk_init, cpu_init, what + ", run 0");

      kk.run();
      const State kk_run = state_of(kk.lmp);
      expect_reference(kk_run, test_config.run_forces, test_config.run_stress, 5 * eps, 10 * eps, what + ", run 4");
      expect_cpu(kk_run, cpu_run, what + ", run 4");

      kk.restart();
      const State kk_restart = state_of(kk.lmp);
      expect_reference(kk_restart, test_config.init_forces, test_config.init_stress, eps, 10 * eps,
                       what + ", restart");
    }
  }
}

TEST(PairStyleKokkos, exact_is_refused)
{
  if (!LAMMPS::is_installed_pkg("KOKKOS")) GTEST_SKIP() << "LAMMPS without KOKKOS";
  if (!is_exact_case()) GTEST_SKIP() << "only for form exact";
  LammpsRun kk(kokkos_variants().front().args, true);
  std::string message;
  try {
    kk.init();
  } catch (LAMMPS_NS::LAMMPSException &e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr("squeeze/powerlaw/kk: form exact"));
  EXPECT_THAT(message, HasSubstr("host-only"));
}
