/* squeeze-powerlaw fitter: how each form's coefficients are made (uses GSL).
   SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_FIT_FORMS_H
#define SQUEEZE_FIT_FORMS_H

#include "squeeze_coeffs.h"

#include <string>
#include <vector>

namespace squeeze {
namespace fit {

// the papers' c points: 20, 40, ..., 400
std::vector<double> default_c_points();
// the papers' non-uniform set X1 (eq. 14a): 2, 5, 10, 15, 20, 30, ..., 360, 400
std::vector<double> paper_x1_points();

// Linear least squares of a paper form (absolute as the papers did, or relative: weights 1/f^2) (A4, A5, B3) to the reference f on the c points.
// residual: the root-mean-square relative residual over the points.
std::vector<double> fit_paper_form(FormKind kind, double n, const std::vector<double> &c_points,
                                   double &residual, bool relative = false);

// Our OCTAVE form: one file row (near-field Chebyshev pieces, far-field P and Q series).
// residual: the largest |coefficient| dropped when truncating each series (a truncation bound).
std::vector<double> fit_octave_row(double n, double &residual);

// Far-field functions of the OCTAVE form at u = 1/c (exact series; for tests and the fitter)
double far_p_exact(double n, double u);
double far_q_exact(double n, double u);

// Maximum relative error of a form against the reference on `points` c values, log-spaced over
// [c_lo, c_hi] with an irrational offset so that no point is a fit node or a cell boundary.
struct ErrorReport {
  double max_rel_error = 0.0;
  double at_c = 0.0;
};
ErrorReport measure_error(const FilmForm &form, double c_lo, double c_hi, int points);

// "0:3:0.05" (inclusive range) or "0.2,0.4,1"; throws std::invalid_argument naming the text
std::vector<double> parse_list(const std::string &text, const std::string &option);

}    // namespace fit
}    // namespace squeeze

#endif
