/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: squeeze-flow force between rigid spheres in a power-law fluid.
   SPDX-License-Identifier: GPL-2.0-or-later

   Physics core, header-only and free of LAMMPS. Everything a force kernel calls is marked
   SQUEEZE_FUNCTION, which becomes KOKKOS_INLINE_FUNCTION when Kokkos is present, so the CPU and
   the Kokkos pair styles evaluate the same expressions.

   Lubrication theory (Xu, Huang & Li 2002; Huang & Xu 2002) for spheres of radii R1, R2 with
   minimum gap s0, approaching at speed V in a fluid with stress = K * shear_rate^n:

     F = 2 pi K ((2n+1)/n)^n V^n B^(n+3) / s0^(2n+1) * f(n, c)                         (1)
     f(n, c) = integral_0^1 t^(n+2) / (1 + c t^2)^(2n+1) dt,  c = B^2 / (R s0)        (2)
     1/R = 1/(2 R1) + 1/(2 R2)                                                        (4)

   With u = c t^2, x = c/(1+c), a = (n+3)/2 and b = (3n-1)/2, (2) is an incomplete beta function,
     f = (1/2) c^-a B(x; a, b) = 2F1(2n+1, a; a+1; -c) / (n+3),
   whose large-c expansion f = u^a [B(a,b)/2 + u^b H(u)], u = 1/c, has two power families that
   swap dominance at n = 1/3 (b = 0, where a log term appears).
------------------------------------------------------------------------- */

#ifndef SQUEEZE_CORE_H
#define SQUEEZE_CORE_H

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(KOKKOS_INLINE_FUNCTION)
#define SQUEEZE_FUNCTION KOKKOS_INLINE_FUNCTION
#else
#define SQUEEZE_FUNCTION inline
#endif

// A loop body that must be inlined into each caller's loop (a call per atom costs more than a
// dilute atom's pairs)
#if defined(KOKKOS_FORCEINLINE_FUNCTION)
#define SQUEEZE_FORCEINLINE_FUNCTION KOKKOS_FORCEINLINE_FUNCTION
#elif defined(KOKKOS_INLINE_FUNCTION)
#define SQUEEZE_FORCEINLINE_FUNCTION KOKKOS_INLINE_FUNCTION
#elif defined(__GNUC__)
#define SQUEEZE_FORCEINLINE_FUNCTION inline __attribute__((always_inline))
#else
#define SQUEEZE_FORCEINLINE_FUNCTION inline
#endif

namespace squeeze {

static constexpr double PI = 3.14159265358979323846;        // pi
static constexpr double TWO_PI = 6.28318530717958647693;    // 2 pi

SQUEEZE_FUNCTION double exponent_a(double n)
{
  return 0.5 * (n + 3.0);
}    // (n+3)/2
SQUEEZE_FUNCTION double exponent_b(double n)
{
  return 0.5 * (3.0 * n - 1.0);
}    // (3n-1)/2

/* ----------------------------------------------------------------------
   Closed forms of f, used as checks
------------------------------------------------------------------------- */

// f(0, c) = (1 - atan(sqrt c)/sqrt c) / c; below c = 1/2, where 1 - atan(r)/r cancels, its
// series sum_k (-c)^k / (2k+3) instead (55 terms reach rounding at c = 1/2)
SQUEEZE_FUNCTION double film_integral_n0(double c)
{
  if (c < 0.5) {
    double sum = 0.0, power = 1.0;
    for (int k = 0; k < 56; ++k, power *= -c) sum += power / (2 * k + 3);
    return sum;
  }
  const double r = std::sqrt(c);
  return (1.0 - std::atan(r) / r) / c;
}

// f(1, c) = 1 / (4 (1+c)^2)
SQUEEZE_FUNCTION double film_integral_n1(double c)
{
  return 0.25 / ((1.0 + c) * (1.0 + c));
}

/* ----------------------------------------------------------------------
   Reference evaluator: relative accuracy about 1e-14 (measured: <= 9e-15 against a long-double
   quadrature) for n in [0, 3+], c in [1e-6, 1e15].

   With s = ln(u) shifted by L = ln c, f = (1/2) int_0^inf exp(-a w) (1 + c e^-w)^-(2n+1) dw.
   The integrand is positive (no cancellation) and analytic in the strip |Im w| < pi (its only
   singularities sit at w = ln c +- i pi), so composite Gauss-Legendre on panels of width 1.5
   converges like rho^-24 with rho = 5.4 per panel: far below rounding. Plain Gauss-Legendre in t
   fails for large c because the integrand in t peaks near t = 1/sqrt(c); in w that peak is a
   smooth bump of width O(1) at w = ln c. Host only: for checks, fits and the `exact` form.
------------------------------------------------------------------------- */

namespace detail {
  // 12-point Gauss-Legendre nodes (positive half) and weights on [-1, 1]
  static constexpr double GL12_X[6] = {0.1252334085114689154724414, 0.3678314989981801937526915,
                                       0.5873179542866174472967024, 0.7699026741943046870368938,
                                       0.9041172563704748566784659, 0.9815606342467192506905491};
  static constexpr double GL12_W[6] = {0.2491470458134027850005624, 0.2334925365383548087608499,
                                       0.2031674267230659217490645, 0.1600783285433462263346525,
                                       0.1069393259953184309602547, 0.0471753363865118271946160};
}    // namespace detail

inline double film_integral_reference(double n, double c)
{
  if (c == 0.0) return 1.0 / (n + 3.0);
  const double a = exponent_a(n);
  const double p = 2.0 * n + 1.0;
  // The integrand is exp(-a w) beyond w = max(ln c, 0); stop where it is below 1e-20 of its peak.
  const double w_end = std::fmax(std::log(c), 0.0) + 46.0 / a;
  const double panel = 1.5;
  const int panels = static_cast<int>(std::ceil(w_end / panel));
  const double half = 0.5 * w_end / panels;
  double sum = 0.0;
  for (int k = 0; k < panels; ++k) {
    const double mid = (2 * k + 1) * half;
    double panel_sum = 0.0;
    for (int j = 0; j < 6; ++j) {
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const double w = mid + sgn * half * detail::GL12_X[j];
        panel_sum += detail::GL12_W[j] * std::exp(-a * w - p * std::log1p(c * std::exp(-w)));
      }
    }
    sum += panel_sum * half;
  }
  return 0.5 * sum;
}

/* ----------------------------------------------------------------------
   Fast forms of f(n, c): one row of coefficients per flow index n, from a coefficient file.

   The papers' forms (Huang & Xu 2002), fitted by linear least squares, fair only on 2 <= c <= 400:
     A5:  A1/c + A2/c^1.5 + A3/c^2 + A4/c^3 + A5/c^4
     A4:  A1/c + A2/c^1.5 + A3/c^2 + A4/c^3
     B3:  B1/c^2 + B2/(c^2 (1+c)^(2n-1)) + B3/(c^2 (1+c)^(2n))

   OCTAVE (ours, the default), relative error below 1e-12 for every n in [0, 3] and c in
   [1e-6, 1e12] (measured error per n is in the file's header). The run-time table holds a
   degree-7 polynomial for each 1/32 of every octave of v = 1 + c. Its cell index is the
   exponent and the top five mantissa bits of v, read off the bits of the double, so an
   evaluation costs one add, a few integer operations and eight fused multiply-adds, with no
   division, logarithm or power. Within a cell of width h at v, f is analytic with its nearest
   singularity at v = 0 (c = -1), a distance >= 32 h away; there f has a pole of order 2n, the
   worst case (n = 3) bounds the degree-7 truncation error by about 1e-13 (16 cells per octave:
   5e-12, measured). Working in v = 1 + c instead of c costs nothing in accuracy: f is smooth
   at c = 0, so rounding 1 + c changes f by less than one ulp for c -> 0.
   The coefficient file holds the compact representation the table is built from (squeeze_coeffs.h):
     near field, c < 15: Chebyshev series on quarter octaves of v;
     far field, c >= 15: f = u^a [P(u) + Q(u) L_b(u)], u = 1/c, L_b(u) = (u^b - 1)/b (= ln u at
       b = 0), with P = B(a,b)/2 + H and Q = b H Chebyshev series in u on [0, 1/15]; both stay
       finite through n = 1/3, which is how the log term there is carried without cancellation.
   Beyond the table (c >= 2^40 - 1 = 1.1e12) the far field is evaluated directly: exact, but slower.
------------------------------------------------------------------------- */

enum class FormKind : int { EXACT = 0, A4 = 1, A5 = 2, B3 = 3, OCTAVE = 4 };

// the forms fitted by the papers, whose coefficient files cover a c range only
SQUEEZE_FUNCTION constexpr bool is_paper_form(FormKind kind)
{
  return kind == FormKind::A5 || kind == FormKind::A4 || kind == FormKind::B3;
}

namespace octave {
  static constexpr int CELL_BITS = 5;    // top 5 mantissa bits pick the cell
  static constexpr int CELLS_PER_OCTAVE = 1 << CELL_BITS;
  static constexpr int CELL_DEGREE = 7;    // 8 coefficients: one 64-byte line per cell
  static constexpr int CELL_STRIDE = CELL_DEGREE + 1;
  static constexpr int OCTAVES = 40;    // v = 1 + c in [1, 2^40)
  static constexpr int CELLS = OCTAVES * CELLS_PER_OCTAVE;
  static constexpr int TABLE_SIZE = CELLS * CELL_STRIDE;    // doubles in FilmForm::cells
  static constexpr double C_TABLE_END = 1099511627775.0;    // 2^40 - 1 (1.1e12): table's last c
  static constexpr int NEAR_PIECES = 16;                    // quarter octaves of v in [1, 16)
  static constexpr int NEAR_COEFFS = 16;                    // Chebyshev degree 15 per piece
  static constexpr int FAR_COEFFS = 11;                     // Chebyshev degree 10 in u
  static constexpr double FAR_C_MIN = 15.0;                 // far field for c >= 15 (v >= 16)
  static constexpr double FAR_U_MAX = 1.0 / FAR_C_MIN;
  static constexpr int ROW_LENGTH = NEAR_PIECES * NEAR_COEFFS + 2 * FAR_COEFFS;    // file row
}    // namespace octave

// Everything a kernel needs to evaluate f for one n; plain data, filled once at set-up.
struct FilmForm {
  FormKind kind = FormKind::EXACT;
  double n = 0.0;
  double coeff[5] = {0, 0, 0, 0, 0};    // A1..A5 or B1..B3
  double b3_power = 0.0;                // 2n - 1, for B3
  // OCTAVE
  const double *cells = nullptr;    // octave::TABLE_SIZE: the run-time polynomials
  const double *power = nullptr;    // power::TABLE_SIZE: x^n for this n (PowKind::TABLE)
  double a = 0.0, b = 0.0;          // (n+3)/2, (3n-1)/2
  double far_p[octave::FAR_COEFFS] = {};
  double far_q[octave::FAR_COEFFS] = {};
  // A4, A5, B3: the c range of the file, where the fit is used as it is, and the form's values at
  // its ends; outside it f is continued (paper_form_continued). The defaults, no range, leave the
  // bare fit, as the fitter and the benchmark measure it.
  double c_lo = 0.0, c_hi = INFINITY;
  double f_lo = 0.0, f_hi = 0.0;
  double lo_power = 0.0, hi_power = 0.0;    // see paper_continuation_powers
};

// Chebyshev series sum_k coef[k] T_k(x), x in [-1, 1], by Clenshaw's recurrence
SQUEEZE_FUNCTION double chebyshev_sum(const double *coef, int count, double x)
{
  double b1 = 0.0, b2 = 0.0;
  for (int k = count - 1; k >= 1; --k) {
    const double t = 2.0 * x * b1 - b2 + coef[k];
    b2 = b1;
    b1 = t;
  }
  return x * b1 - b2 + coef[0];
}

// far field f = u^a [P(u) + Q(u) L_b(u)], u = 1/c; exact where the series are (c >= 15)
SQUEEZE_FUNCTION double octave_far_field(const FilmForm &form, double c)
{
  if (!(c < INFINITY)) return 0.0;
  const double u = 1.0 / c;
  const double x = 2.0 * u / octave::FAR_U_MAX - 1.0;
  const double p = chebyshev_sum(form.far_p, octave::FAR_COEFFS, x);
  const double q = chebyshev_sum(form.far_q, octave::FAR_COEFFS, x);
  const double log_u = std::log(u);
  const double l_b = (form.b == 0.0) ? log_u : std::expm1(form.b * log_u) / form.b;
  return std::exp(form.a * log_u) * (p + q * l_b);
}

// k[0] + k[1] t + ... + k[7] t^7 by Estrin's scheme: three levels of multiply-adds instead of
// Horner's seven, so that the chain from a pair's positions to its force is shorter and more
// pairs are in flight at once; as accurate as Horner for |t| <= 1 and coefficients that fall off
// as the tables' do.
SQUEEZE_FUNCTION double estrin7(const double *k, double t)
{
  const double t2 = t * t, t4 = t2 * t2;
  return ((k[0] + k[1] * t) + t2 * (k[2] + k[3] * t)) +
      t4 * ((k[4] + k[5] * t) + t2 * (k[6] + k[7] * t));
}

// the same for degree 4
SQUEEZE_FUNCTION double estrin4(const double *k, double t)
{
  const double t2 = t * t;
  return (k[0] + k[1] * t) + t2 * ((k[2] + k[3] * t) + t2 * k[4]);
}

// The table cell that holds v = 1 + c, and the local coordinate t in it: f = estrin7(cell, t).
// nullptr beyond the table (the far field). Apart from octave_table() so that a pair loop can
// locate the cells of many pairs before it evaluates their polynomials (squeeze_pair.h).
SQUEEZE_FUNCTION const double *octave_cell(const FilmForm &form, double c, double &t)
{
  const double v = 1.0 + c;
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  // sign, 11 exponent bits and the top CELL_BITS mantissa bits: (octave << CELL_BITS | cell) +
  // (1023 << CELL_BITS), since the biased exponent of v >= 1 is 1023 + octave
  constexpr int shift = 52 - octave::CELL_BITS;
  const std::uint64_t cell = (bits >> shift) - (std::uint64_t(1023) << octave::CELL_BITS);
  if (cell >= static_cast<std::uint64_t>(octave::CELLS)) return nullptr;
  // local coordinate in [-1, 1) from the remaining mantissa bits, exactly
  const std::uint64_t frac_bits =
      (bits & ((std::uint64_t(1) << shift) - 1)) | 0x3FF0000000000000ull;
  double frac;
  std::memcpy(&frac, &frac_bits, sizeof frac);    // in [1, 1 + 1/CELLS_PER_OCTAVE)
  t = (2.0 * octave::CELLS_PER_OCTAVE) * (frac - 1.0) - 1.0;
  return form.cells + cell * octave::CELL_STRIDE;
}

SQUEEZE_FUNCTION double octave_table(const FilmForm &form, double c)
{
  double t = 0.0;
  const double *cell = octave_cell(form, c, t);
  return cell ? estrin7(cell, t) : octave_far_field(form, c);
}

SQUEEZE_FUNCTION double paper_a5(const double *A, double c)
{
  const double x = 1.0 / c;
  return x * (A[0] + A[1] * std::sqrt(x) + x * (A[2] + x * (A[3] + x * A[4])));
}

SQUEEZE_FUNCTION double paper_a4(const double *A, double c)
{
  const double x = 1.0 / c;
  return x * (A[0] + A[1] * std::sqrt(x) + x * (A[2] + x * A[3]));
}

SQUEEZE_FUNCTION double paper_b3(const double *B, double power_2n_minus_1, double c)
{
  const double x = 1.0 / c;
  const double y = std::pow(1.0 + c, -power_2n_minus_1);    // (1+c)^-(2n-1)
  return x * x * (B[0] + y * (B[1] + B[2] / (1.0 + c)));
}

// The papers' fits go negative or turn over outside the c range they were fitted on (A5 of the
// shipped file: f(1, 2500) = -2e-8, an attraction on approach). Outside [c_lo, c_hi] f is
// therefore continued from the form's value at the nearer end with the exact law's exponents:
//   c > c_hi:  f = f_hi (c_hi / c)^q,                q = min((n+3)/2, 2n+1), the large-c exponent
//   c < c_lo:  f = f_lo ((1 + c_lo) / (1 + c))^p,    p = (2n+1)(n+3)/(n+5), the slope at c = 0
// Both stay positive, meet the form at the ends, and keep F ~ s0^-(2n+1) f(B^2/(R s0)) from
// falling as the gap closes: d ln f / d ln c = -q >= -(2n+1), -p c/(1+c) > -(2n+1).
inline void paper_continuation_powers(double n, double &lo_power, double &hi_power)
{
  lo_power = (2.0 * n + 1.0) * (n + 3.0) / (n + 5.0);
  hi_power = std::fmin(exponent_a(n), 2.0 * n + 1.0);
}

SQUEEZE_FUNCTION double paper_form_continued(const FilmForm &form, double c)
{
  if (c > form.c_hi) return form.f_hi * std::pow(form.c_hi / c, form.hi_power);
  return form.f_lo * std::pow((1.0 + form.c_lo) / (1.0 + c), form.lo_power);
}

template <FormKind KIND> SQUEEZE_FUNCTION double paper_form_fit(const FilmForm &form, double c)
{
  if (KIND == FormKind::A5) return paper_a5(form.coeff, c);
  if (KIND == FormKind::A4) return paper_a4(form.coeff, c);
  return paper_b3(form.coeff, form.b3_power, c);
}

// f(n, c) by the form's kind. EXACT is host-only (see film_integral_reference).
template <FormKind KIND> SQUEEZE_FUNCTION double film_integral(const FilmForm &form, double c)
{
  if (KIND == FormKind::OCTAVE) return octave_table(form, c);
  if (is_paper_form(KIND)) {
    if (c < form.c_lo || c > form.c_hi) return paper_form_continued(form, c);
    return paper_form_fit<KIND>(form, c);
  }
  return 0.0;
}

inline double film_integral(const FilmForm &form, double c)
{
  switch (form.kind) {
    case FormKind::OCTAVE:
      return film_integral<FormKind::OCTAVE>(form, c);
    case FormKind::A5:
      return film_integral<FormKind::A5>(form, c);
    case FormKind::A4:
      return film_integral<FormKind::A4>(form, c);
    case FormKind::B3:
      return film_integral<FormKind::B3>(form, c);
    case FormKind::EXACT:
      break;
  }
  return film_integral_reference(form.n, c);
}

/* ----------------------------------------------------------------------
   Force of eq. (1)
------------------------------------------------------------------------- */

// 2 pi K ((2n+1)/n)^n; ((2n+1)/n)^n = exp(n (log1p(2n) - log n)) -> 1 as n -> 0, no 1/n overflow
SQUEEZE_FUNCTION double force_prefactor(double K, double n)
{
  if (n == 0.0) return TWO_PI * K;
  return TWO_PI * K * std::exp(n * (std::log1p(2.0 * n) - std::log(n)));
}

// c = B^2 / (R s0)
SQUEEZE_FUNCTION double film_parameter(double B, double R, double s0)
{
  return (B / R) * (B / s0);
}

// x^n, chosen once per compute() for the n values in use: std::pow costs more than the rest of a
// pair's force together. HALF, ONE and THREE_HALVES are sqrt and products; TABLE is any n from
// the per-n table below (within 5 half-ulps of x^n, at about a third of std::pow's cost);
// GENERAL is std::pow, for the paper forms and `exact`, which are for comparisons.
enum class PowKind : int { GENERAL = 0, HALF = 1, ONE = 2, THREE_HALVES = 3, TABLE = 4 };

/* x^n for a fixed n from a table made once per n (build_power_table, squeeze_coeffs.h).
   For x = m 2^e, m in [1, 2): x^n = m^n (2^e)^n. (2^e)^n is one entry per biased exponent,
   each rounded once; m^n is a degree-4 polynomial on each 1/256 of [1, 2), in the cell's local
   coordinate t in [-1, 1), with m = mc + t h/2 (h = 1/256, mc the cell's centre):
     m^n = mc^n (1 + t h / (2 mc))^n = sum_k binom(n, k) mc^(n-k) (h/2)^k t^k,
   taken to degree 7 and economised to degree 4 (t^k -> t^k - T_k(t) / 2^(k-1) for k = 7, 6, 5),
   which leaves about |binom(n, 5)| (1/512)^5 / 16 < 6e-17 of m^n for every n in [0, 3]: within
   5 half-ulps of x^n, as the degree-5 Taylor table on 1/128 was, with one multiply-add less.
   The cell and t come off the bits of x (t exactly), so an evaluation is a few integer
   operations, six loads and five multiply-adds (degree 7 on 64 cells took 2% more of a pair's
   time; this table 1% less than degree 5 on 128). Zero, subnormal or infinite x and results
   outside the normal range (the exponent entry is 0 there) give 0: not held. x > 0 or not
   held, as a force's x is. */
namespace power {
  static constexpr int CELL_BITS = 8;    // top 8 mantissa bits pick the cell
  static constexpr int CELLS = 1 << CELL_BITS;
  static constexpr int DEGREE = 4;    // estrin4
  static constexpr int CELL_STRIDE = DEGREE + 1;    // packed (a 64-byte line per cell: no faster)
  static constexpr int EXPONENTS = 2048;    // one entry per biased exponent (0, 2047: unused)
  static constexpr int TABLE_SIZE = CELLS * CELL_STRIDE + EXPONENTS;
}    // namespace power

// 0 < x < inf, in one unsigned compare of x's bits (false for zero, infinite, NaN or negative x):
// a loop's guard for an over- or underflow, cheaper than two floating-point compares
SQUEEZE_FUNCTION bool positive_finite(double x)
{
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits - 1 < 0x7FEFFFFFFFFFFFFFull;    // 0x7FEF...F: the largest finite double
}

// x^n from the table of this n; 0 where the table does not hold it (see above)
SQUEEZE_FUNCTION double power_from_table(const double *table, double x)
{
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const std::uint64_t exponent = (bits >> 52) & (power::EXPONENTS - 1);    // biased
  constexpr int shift = 52 - power::CELL_BITS;
  const std::uint64_t cell = (bits >> shift) & (power::CELLS - 1);
  const std::uint64_t frac_bits =
      (bits & ((std::uint64_t(1) << shift) - 1)) | 0x3FF0000000000000ull;
  double frac;
  std::memcpy(&frac, &frac_bits, sizeof frac);    // in [1, 1 + 1/CELLS)
  const double t = (2.0 * power::CELLS) * frac - (2.0 * power::CELLS + 1.0);    // exact
  return estrin4(table + cell * power::CELL_STRIDE, t) *
      table[power::CELLS * power::CELL_STRIDE + exponent];
}

// x^n for x > 0. TABLE: 0 where the table does not hold x^n, which geometric_factor() takes as
// an underflow and evaluates in logarithms (a branch to std::pow here would cost the loop 1 ns
// per pair in register spills).
template <PowKind P>
SQUEEZE_FUNCTION double power_n(double x, double n, const double *table = nullptr)
{
  if (P == PowKind::HALF) return std::sqrt(x);
  if (P == PowKind::ONE) return x;
  if (P == PowKind::THREE_HALVES) return x * std::sqrt(x);
  if (P == PowKind::TABLE) return power_from_table(table, x);
  return std::pow(x, n);
}

// the PowKind that evaluates x^n exactly as written for this n (TABLE: any n)
inline PowKind pow_kind_for(double n)
{
  if (n == 0.5) return PowKind::HALF;
  if (n == 1.0) return PowKind::ONE;
  if (n == 1.5) return PowKind::THREE_HALVES;
  return PowKind::TABLE;
}

// V^n B^(n+3) / s0^(2n+1), written as (V w / s0)^n w B^2 with w = B / s0 so that SI inputs for
// micron particles (B^(n+3) ~ 1e-36, s0^(2n+1) ~ 1e-63) stay in range, with one power.
// Below vreg the speed law is linear, matched at vreg: V^n -> V vreg^(n-1), so that the damping
// dF/dV stays finite as V -> 0 for n < 1 (vreg = 0: the plain power law).
// geometric_terms() gives the factor as x^n rest; geometric_factor() evaluates it, so that the pair
// loop can take the power in a later stage (squeeze_pair.h).
struct GeometricTerms {
  double x = 0.0;       // the power's argument V w / s0 (vreg in place of V below it)
  double rest = 0.0;    // w B^2, times V / vreg below vreg
};

SQUEEZE_FUNCTION GeometricTerms geometric_terms(double speed, double vreg, double B,
                                                double inv_s0)
{
  GeometricTerms terms;
  const double w = B * inv_s0;
  const bool linear = speed < vreg;
  terms.x = (linear ? vreg : speed) * w * inv_s0;
  terms.rest = w * (B * B);
  if (linear) terms.rest *= speed / vreg;
  return terms;
}

// P must match n. power_table: that of n (FilmForm::power), read for P = TABLE only.
// inv_s0: 1 / s0, where the caller has it already (the pair loop)
template <PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double geometric_factor(double speed, double vreg, double n, double B, double s0,
                                         double inv_s0, const double *power_table)
{
  const GeometricTerms terms = geometric_terms(speed, vreg, B, inv_s0);
  double g = power_n<P>(terms.x, n, power_table) * terms.rest;
  if (!(g < INFINITY) || (g == 0.0 && speed > 0.0)) {
    // over- or underflow of an intermediate: the same product in logarithms
    const double v_law = speed < vreg ? vreg : speed, w = B * inv_s0;
    g = std::exp(n * (std::log(v_law) + std::log(w) - std::log(s0)) + std::log(w) +
                 2.0 * std::log(B));
    if (speed < vreg) g *= speed / vreg;
  }
  return g;
}

template <PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double geometric_factor(double speed, double vreg, double n, double B, double s0,
                                         const double *power_table = nullptr)
{
  return geometric_factor<P>(speed, vreg, n, B, s0, 1.0 / s0, power_table);
}

// Magnitude of the squeeze force (1) for approach speed `speed` >= 0:
// prefactor = force_prefactor(K, n), f = f(n, c) with c = film_parameter(B, R, s0);
// inv_s0 = 1 / s0, where the caller has it already
template <PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double squeeze_force(double prefactor, double f, double speed, double vreg,
                                      double n, double B, double s0, double inv_s0,
                                      const double *power_table)
{
  return prefactor * f * geometric_factor<P>(speed, vreg, n, B, s0, inv_s0, power_table);
}

template <PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double squeeze_force(double prefactor, double f, double speed, double vreg,
                                      double n, double B, double s0,
                                      const double *power_table = nullptr)
{
  return squeeze_force<P>(prefactor, f, speed, vreg, n, B, s0, 1.0 / s0, power_table);
}

/* ----------------------------------------------------------------------
   Stiffness and stable time integration

   The squeeze force is a damper, F = A phi(V) with phi(V) = V^n (linear below vreg), whose
   coefficient dF/dV grows like 1/s0 (n = 1) as a gap closes and like n F / V as V -> 0 (n < 1).
   With m_eff = m1 m2 / (m1 + m2), an explicit step of the pair's relative motion is free of
   overshoot for dt < tau = m_eff / (dF/dV) and unstable beyond 2 tau.
------------------------------------------------------------------------- */

// dF/dV at approach speed `speed` >= 0 for a force of magnitude F there. At speed 0, where F = 0
// says nothing about the slope, it comes from A, the force at unit speed of the power law
// (F = A V^n above vreg): A vreg^(n-1) on the linear law below vreg > 0; without it A for n = 1
// (F = A V), 0 for n > 1 and infinite for n < 1 (V^n has a vertical tangent at 0).
SQUEEZE_FUNCTION double damping_coefficient(double F, double speed, double n, double vreg, double A)
{
  if (speed >= vreg && speed > 0.0) return n * F / speed;
  if (speed > 0.0) return F / speed;
  if (vreg > 0.0) return A * std::pow(vreg, n - 1.0);
  return n < 1.0 ? INFINITY : (n == 1.0 ? A : 0.0);
}

// Relaxation time of the pair's relative normal motion, tau = m_eff / (dF/dV)
SQUEEZE_FUNCTION double relaxation_time(double m_eff, double damping)
{
  return m_eff / damping;
}

// The stable mode (pair_style ... stable yes) takes all pairs' dampers implicitly in one coupled
// step: squeeze_implicit.h.

}    // namespace squeeze

#endif
