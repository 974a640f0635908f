#include "json_output.hpp"

#include <allan/model_spec.hpp>

#include <cmath>
#include <cstddef>

namespace allan::cli {

nlohmann::json curve_points_json(const Curve& curve) {
    nlohmann::json points = nlohmann::json::array();
    for (const CurvePoint& p : curve)
        points.push_back({{"m", p.m},
                          {"tau", p.tau},
                          {"dev", p.dev()},
                          {"avar", p.avar},
                          {"n", p.n},
                          {"alpha", p.alpha},
                          {"alpha_method", to_string(p.alpha_method)},
                          {"edf", p.edf},
                          {"ci_lo", p.ci_lo},
                          {"ci_hi", p.ci_hi},
                          {"eq2_error", p.eq2_error}});
    return points;
}

nlohmann::json fit_json(const std::string& name, const Curve& curve, const FitResult& fit) {
    nlohmann::json terms = nlohmann::json::array();
    std::size_t p = 0;
    for (const Term& t : fit.model.terms) {
        nlohmann::json params = nlohmann::json::object(), sd = nlohmann::json::object();
        const std::string type = term_name(t);
        // Parameters come in term order; a second term of one type starts where a name repeats.
        while (p < fit.parameters.size() && fit.parameters[p].term == type && !params.contains(fit.parameters[p].name)) {
            params[fit.parameters[p].name] = fit.parameters[p].value;
            sd[fit.parameters[p].name] = fit.parameters[p].sd;
            ++p;
        }
        terms.push_back({{"type", type}, {"params", params}, {"sd", sd}});
    }
    nlohmann::json points = nlohmann::json::array();
    for (const CurvePoint& q : curve)
        points.push_back({{"m", q.m}, {"tau", q.tau}, {"dev", q.dev()}, {"edf", q.edf},
                          {"model_dev", std::sqrt(detail::fitting::model_avar(fit.model, q.m, q.tau, curve.tau0))}});
    return {{"name", name},          {"model", to_string(fit.model)}, {"terms", terms},
            {"cost", fit.cost},      {"points_used", fit.points_used}, {"uncertainty", fit.uncertainty},
            {"points", points}};
}

nlohmann::json psd_points_json(const Psd& psd_estimate, const std::optional<Model>& model, double tau0) {
    nlohmann::json points = nlohmann::json::array();
    for (const PsdPoint& q : psd_estimate.points) {
        nlohmann::json pt = {{"f", q.f}, {"psd", q.psd}, {"n", q.n}, {"ci_lo", q.ci_lo}, {"ci_hi", q.ci_hi}};
        if (model) pt["model_psd"] = psd(*model, q.f, tau0);
        points.push_back(pt);
    }
    return points;
}

}  // namespace allan::cli
