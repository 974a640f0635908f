#pragma once
// The JSON pieces several commands print alike (docs/design.md §4): an Allan curve's points as `allan dev` writes
// them, a fit as `allan fit` writes it (with its verdict and predictive check), a PSD's points as `allan psd`
// writes them — made by allan_io (io/json_pieces.hpp, behind allan::io::to_json) — and the tables' one-line
// summaries of a verdict and of a predictive check.

#include <allan/curve.hpp>
#include <allan/fit.hpp>
#include <allan/fit_check.hpp>
#include <allan/models.hpp>
#include <allan/psd.hpp>

#include "io/json_pieces.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace allan::cli {

using io::json::check_json;
using io::json::curve_points_json;
using io::json::fit_json;
using io::json::psd_points_json;
using io::json::verdict_json;

/// The tables' line on a verdict: "verdict: chi2/dof 1.12, worst model/data 1.31 at tau = 512 s, 2 of 40
/// points outside the 95 % interval".
std::string verdict_text(const FitVerdict& verdict);

/// The tables' line on a predictive check: "predictive check (30 series): data inside the simulated 95 %
/// envelope at 38 of 40 tau", and a note when the data had gaps.
std::string check_text(const Curve& curve, const PredictiveCheck& check);

/// Throws invalid_argument unless `--check K` is 0 (off) or a usable number of replicas (fit and analyze
/// refuse it before fitting).
void require_check_option(int replicas);

}  // namespace allan::cli
