#include "json_pieces.hpp"

#include <allan/model_spec.hpp>

#include <cmath>
#include <cstddef>

namespace allan::io::json {

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

const PointVerdict* verdict_at(const FitResult& fit, const Curve& curve, std::size_t k) {
    return fit.verdict.points.size() == curve.size() ? &fit.verdict.points[k] : nullptr;
}

double model_dev_at(const FitResult& fit, const Curve& curve, std::size_t k) {
    if (const PointVerdict* v = verdict_at(fit, curve, k)) return v->model_dev;
    return std::sqrt(avar_discrete(fit.model, curve[k].m, curve.tau0));
}

nlohmann::json curve_points_json(const Curve& curve) {
    nlohmann::json points = nlohmann::json::array();
    for (const CurvePoint& p : curve) {
        const bool identified = p.alpha_method != NoiseIdMethod::none;
        nlohmann::json point = {{"m", p.m},
                                {"tau", p.tau},
                                {"dev", number_or_null(p.dev())},
                                {"avar", number_or_null(p.avar)},
                                {"n", p.n},
                                {"alpha", identified ? nlohmann::json(p.alpha) : nlohmann::json(nullptr)},
                                {"alpha_method", to_string(p.alpha_method)},
                                {"edf", number_or_null(p.edf)},
                                {"ci_lo", number_or_null(p.ci_lo)},
                                {"ci_hi", number_or_null(p.ci_hi)},
                                {"eq2_error", number_or_null(p.eq2_error)}};
        if (p.bias != 1) point["bias"] = p.bias;  // the factor the variance was divided by (BiasCorrection)
        points.push_back(point);
    }
    return points;
}

nlohmann::json fit_json(const std::string& name, const Curve& curve, const FitResult& fit, const PredictiveCheck* check) {
    nlohmann::json terms = nlohmann::json::array();
    std::size_t p = 0;
    for (const Term& t : fit.model.terms) {
        nlohmann::json params = nlohmann::json::object(), sd = nlohmann::json::object();
        nlohmann::json identifiable = nlohmann::json::object(), note = nlohmann::json::object();
        const std::string type = term_name(t);
        // Parameters come in term order; a second term of one type starts where a name repeats.
        while (p < fit.parameters.size() && fit.parameters[p].term == type && !params.contains(fit.parameters[p].name)) {
            const FittedParameter& q = fit.parameters[p];
            params[q.name] = q.value;
            sd[q.name] = number_or_null(q.sd);
            identifiable[q.name] = q.identifiable;
            note[q.name] = q.note;
            ++p;
        }
        terms.push_back({{"type", type}, {"params", params}, {"sd", sd}, {"identifiable", identifiable}, {"note", note}});
    }
    // The verdict holds the model's value at every point (as the fit evaluated it); a verdict that does not
    // match the curve (none was made) leaves the ratio and inside95 out.
    nlohmann::json points = nlohmann::json::array();
    for (std::size_t k = 0; k < curve.size(); ++k) {
        const CurvePoint& q = curve[k];
        nlohmann::json point = {{"m", q.m}, {"tau", q.tau}, {"dev", q.dev()}, {"edf", q.edf}, {"model_dev", model_dev_at(fit, curve, k)}};
        if (const PointVerdict* v = verdict_at(fit, curve, k)) {
            point["ratio"] = number_or_null(v->ratio);
            point["inside95"] = v->inside;
        }
        points.push_back(point);
    }
    nlohmann::json out = {{"name", name},          {"model", to_string(fit.model)}, {"terms", terms},
                          {"cost", fit.cost},      {"model_error", fit.model_error}, {"points_used", fit.points_used}, {"uncertainty", fit.uncertainty},
                          {"points", points},      {"verdict", verdict_json(fit.verdict)}, {"notes", fit.notes}};
    if (check) out["check"] = check_json(curve, *check);
    return out;
}

nlohmann::json verdict_json(const FitVerdict& v) {
    return {{"chi2", number_or_null(v.chi2)},
            {"dof", v.dof},
            {"chi2_per_dof", number_or_null(v.chi2_per_dof)},
            {"worst_ratio", number_or_null(v.worst_ratio)},
            {"worst_tau", number_or_null(v.worst_tau)},
            {"outside", v.outside},
            {"acceptable", v.acceptable},
            {"warning", v.warning}};
}

nlohmann::json check_json(const Curve& curve, const PredictiveCheck& check) {
    nlohmann::json points = nlohmann::json::array();
    for (std::size_t k = 0; k < check.lo.size() && k < curve.size(); ++k)
        points.push_back({{"m", curve[k].m}, {"tau", curve[k].tau}, {"lo", check.lo[k]}, {"hi", check.hi[k]},
                          {"inside", static_cast<bool>(check.inside[k])}});
    return {{"replicas", check.replicas}, {"seed", check.seed}, {"outside", check.outside}, {"gaps", curve.gaps},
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

}  // namespace allan::io::json
