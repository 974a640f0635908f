#pragma once
// The JSON pieces several commands print alike (DESIGN §4): an Allan curve's points as `allan dev` writes
// them, a fit as `allan fit` writes it, a PSD's points as `allan psd` writes them.

#include <allan/curve.hpp>
#include <allan/fit.hpp>
#include <allan/models.hpp>
#include <allan/psd.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace allan::cli {

/// `allan dev`'s points: m, tau, dev, avar, n, alpha, alpha_method, edf, ci_lo, ci_hi, eq2_error.
nlohmann::json curve_points_json(const Curve& curve);

/// `allan fit`'s series object: name, model (SPEC), terms [{type, params, sd}], cost, points_used,
/// uncertainty, points [{m, tau, dev, edf, model_dev}].
nlohmann::json fit_json(const std::string& name, const Curve& curve, const FitResult& fit);

/// `allan psd`'s points: f, psd, n, ci_lo, ci_hi, and model_psd when a model is given.
nlohmann::json psd_points_json(const Psd& psd, const std::optional<Model>& model, double tau0);

}  // namespace allan::cli
