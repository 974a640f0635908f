#include "gap_options.hpp"

#include <allan/error.hpp>
#include <allan/gaps.hpp>

#include <cmath>
#include <sstream>

namespace allan::cli {

void add_gap_options(CLI::App& cmd, GapChoice& choice, bool reads_phase) {
    cmd.add_option("--gaps", choice.policy,
                   "tolerant (default: a cluster mean of rate data uses its valid samples when at least --min-valid "
                   "of them are valid) or strict (a term only if every sample it touches is valid, as Stable32)")
        ->check(CLI::IsMember({"tolerant", "strict"}));
    cmd.add_option("--min-valid", choice.min_valid,
                   "tolerant gaps: the fraction of a cluster's samples that must be valid, in (0, 1] (default 0.9)");
    if (!reads_phase) return;
    cmd.add_option("--fill", choice.fill,
                   "none (default) or linear: fill missing phase points on the line between their neighbours (counted)")
        ->check(CLI::IsMember({"none", "linear"}));
}

GapOptions gap_options(const GapChoice& choice, DataKind kind) {
    if (!(choice.min_valid > 0 && choice.min_valid <= 1))
        throw invalid_argument("--min-valid must lie in (0, 1], got " + std::to_string(choice.min_valid));
    if (choice.fill == "linear" && kind == DataKind::rate)
        throw invalid_argument("--fill linear is for phase data; rate data keep their gaps (see --gaps)");
    if (choice.policy == "strict" || kind == DataKind::phase) return GapOptions::strict();
    return GapOptions::tolerant(choice.min_valid);
}

bool fills(const GapChoice& choice, DataKind kind) { return choice.fill == "linear" && kind == DataKind::phase; }

std::int64_t apply_fill(const GapChoice& choice, DataKind kind, Eigen::VectorXd& values) {
    if (!fills(choice, kind)) return 0;
    return fill_linear(values);
}

nlohmann::json gaps_json(const Curve& curve, std::int64_t filled) {
    return {{"policy", to_string(curve.gap_policy)}, {"min_valid", curve.min_valid}, {"filled", filled}};
}

std::string gaps_text(const Curve& curve, std::int64_t filled) {
    std::ostringstream s;
    s << to_string(curve.gap_policy);
    if (curve.gap_policy == GapPolicy::tolerant) s << " (min-valid " << curve.min_valid << ")";
    if (filled > 0) s << ", " << filled << " filled linearly";
    return s.str();
}

}  // namespace allan::cli
