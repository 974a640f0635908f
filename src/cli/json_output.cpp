#include "json_output.hpp"

#include <allan/model_spec.hpp>

#include <cmath>
#include <cstddef>
#include <cstdio>

namespace allan::cli {

std::string verdict_text(const FitVerdict& v) {
    int judged = 0;  // points with a 95 % interval: those with EDF
    for (const PointVerdict& p : v.points) judged += std::isfinite(p.lo95);
    char line[256];
    std::string text = "verdict: ";
    if (std::isfinite(v.chi2_per_dof)) {
        std::snprintf(line, sizeof line, "chi2/dof %.3g", v.chi2_per_dof);
        text += line;
    } else {
        text += "chi2/dof undefined (" + std::to_string(v.dof) + " degrees of freedom)";
    }
    if (std::isfinite(v.worst_ratio)) {
        std::snprintf(line, sizeof line, ", worst model/data %.3g at tau = ", v.worst_ratio);
        text += line + format_tau(v.worst_tau) + " s";  // as the warning writes τ
    }
    std::snprintf(line, sizeof line, ", %d of %d points outside the 95 %% interval", v.outside, judged);
    return text + line;
}

void require_check_option(int replicas) {
    if (replicas < 0) throw invalid_argument("--check must be >= 0 (0: no predictive check), got " + std::to_string(replicas));
    if (replicas == 0) return;
    try {
        require_predictive_replicas(replicas);
    } catch (const invalid_argument& e) {
        throw invalid_argument("--check " + std::to_string(replicas) + ": " + e.what());
    }
}

std::string check_text(const Curve& curve, const PredictiveCheck& check) {
    char line[320];
    const int n = static_cast<int>(check.inside.size());
    std::snprintf(line, sizeof line, "predictive check (%d series): data inside the simulated 95 %% envelope at %d of %d tau",
                  check.replicas, n - check.outside, n);
    std::string text = line;
    if (curve.gaps > 0)
        text += " (the data have " + std::to_string(curve.gaps) +
                " missing samples, the simulated series none: the data scatter more than the envelope)";
    return text;
}

}  // namespace allan::cli
