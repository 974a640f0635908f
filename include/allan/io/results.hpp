#pragma once
/// @file
/// Curves, fits and PSDs written out (compiled, target allan::io): JSON with the field names and meanings
/// of the command's `--json` (docs/design.md §4: a program that parses `allan dev --json` parses these), and
/// CSV with one header line, for a spreadsheet or a plotting script. NaN (no interval, no EDF) is JSON's
/// null and an empty CSV field; numbers are written with 17 significant digits, so they read back exactly.

#include <allan/curve.hpp>
#include <allan/fit.hpp>
#include <allan/psd.hpp>

#include <iosfwd>
#include <string>

namespace allan::io {

/// One series of `allan dev --json`: {"name", "stat", "kind", "tau0", "confidence", "samples", "gaps",
/// "points": [{"m", "tau", "dev", "avar", "n", "alpha", "alpha_method", "edf", "ci_lo", "ci_hi",
/// "eq2_error"}]} (and "bias" in a point whose variance was divided by one).
std::string to_json(const Curve& curve, const std::string& name = "");

/// One series of `allan fit --json`: {"name", "model" (SPEC), "terms", "cost", "model_error", "points_used",
/// "uncertainty", "points": [{"m", "tau", "dev", "edf", "model_dev", "ratio", "inside95"}], "verdict",
/// "notes"}; `curve` is the curve that was fitted.
std::string to_json(const FitResult& fit, const Curve& curve, const std::string& name = "");

/// `allan psd --json`'s points of one series: [{"f", "psd", "n", "ci_lo", "ci_hi"}].
std::string to_json(const Psd& psd);

/// The curve as CSV: m,tau,dev,avar,n,alpha,alpha_method,edf,ci_lo,ci_hi,eq2_error, one row per point.
void write_csv(std::ostream& out, const Curve& curve);

/// The fitted curve beside its model as CSV: m,tau,dev,edf,model_dev,ratio,inside95.
void write_csv(std::ostream& out, const FitResult& fit, const Curve& curve);

}  // namespace allan::io
