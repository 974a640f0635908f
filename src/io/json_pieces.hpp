#pragma once
// The JSON objects of curves, fits and PSDs, as the command prints them (docs/design.md §4): one
// implementation for allan::io's to_json() (results.hpp) and the allan command. Internal to the build
// (nlohmann-json is a private dependency of allan_io).

#include <allan/curve.hpp>
#include <allan/fit.hpp>
#include <allan/fit_check.hpp>
#include <allan/models.hpp>
#include <allan/psd.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace allan::io::json {

/// A number, or null where JSON has none (NaN, ±∞).
nlohmann::json number_or_null(double x);

/// `allan dev`'s points: m, tau, dev, avar, n, alpha, alpha_method, edf, ci_lo, ci_hi, eq2_error, and bias when it
/// is not 1; what a point lacks (an interval, an EDF, a noise type) is null.
nlohmann::json curve_points_json(const Curve& curve);

/// The verdict of the fit at point k of the curve it was fitted to; nullptr when the fit's verdict does not
/// cover that curve (none was made).
const PointVerdict* verdict_at(const FitResult& fit, const Curve& curve, std::size_t k);

/// The model's deviation at point k: the verdict's value where there is one, else √avar_discrete.
double model_dev_at(const FitResult& fit, const Curve& curve, std::size_t k);

/// `allan fit`'s series object: name, model (SPEC), terms [{type, params, sd, identifiable, note}], cost,
/// points_used, uncertainty, points [{m, tau, dev, edf, model_dev, ratio, inside95}], verdict (verdict_json),
/// and check (check_json) when a predictive check is given. An sd that is not finite (unknown) is null;
/// identifiable and note map each parameter name to its flag and to why it is flagged ("" when not).
nlohmann::json fit_json(const std::string& name, const Curve& curve, const FitResult& fit,
                        const PredictiveCheck* check = nullptr);

/// A fit's verdict: chi2, dof, chi2_per_dof, worst_ratio, worst_tau, outside, acceptable, warning
/// (NaN figures, e.g. chi2_per_dof without degrees of freedom, are null).
nlohmann::json verdict_json(const FitVerdict& verdict);

/// A predictive check: replicas, seed, outside, gaps (of the data; the simulated series have none),
/// points [{m, tau, lo, hi, inside}].
nlohmann::json check_json(const Curve& curve, const PredictiveCheck& check);

/// `allan psd`'s points: f, psd, n, ci_lo, ci_hi, and model_psd when a model is given.
nlohmann::json psd_points_json(const Psd& psd, const std::optional<Model>& model, double tau0);

}  // namespace allan::io::json
