// `allan kalman`: a model SPEC as Kalman-filter states (kalman.hpp): Φ, Qd, H, R and P0 at a step dt.

#include "commands.hpp"

#include <allan/error.hpp>
#include <allan/kalman.hpp>
#include <allan/model_spec.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace allan::cli {
namespace {

struct KalmanCommandOptions {
    std::string model;
    double dt = 0;
    std::vector<double> band;  ///< [lo, hi] s, for flicker terms
    double span = 0;           ///< [s] the data's span the model describes (0: 1e6·dt)
    bool json = false;
};

nlohmann::json matrix_json(const Eigen::MatrixXd& a) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index j = 0; j < a.cols(); ++j) row.push_back(a(i, j));
        rows.push_back(row);
    }
    return rows;
}

nlohmann::json state_json(const StateDescription& s) {
    nlohmann::json j = {{"type", s.type}};
    for (const StateParameter& p : s.params) j[p.name] = p.value;
    if (!s.role.empty()) j["role"] = s.role;
    j["source"] = s.source;
    j["term"] = s.term;
    return j;
}

/// {"dt","model","states","Phi","Qd","H","R","P0"} and, for flicker banks, "band", "band_worst_error".
nlohmann::json state_space_json(const std::string& spec, const StateSpaceModel& s) {
    nlohmann::json states = nlohmann::json::array();
    for (const StateDescription& d : s.states) states.push_back(state_json(d));
    nlohmann::json j = {{"dt", s.dt},
                        {"model", spec},
                        {"states", states},
                        {"Phi", matrix_json(s.Phi)},
                        {"Qd", matrix_json(s.Qd)},
                        {"H", matrix_json(s.H)},
                        {"R", matrix_json(Eigen::MatrixXd::Constant(1, 1, s.R))},
                        {"P0", matrix_json(s.P0)}};
    if (s.band) {
        j["band"] = {s.band->lo, s.band->hi};
        j["band_worst_error"] = s.band->worst_error;
        j["band_states_per_decade"] = s.band->states_per_decade;
    }
    return j;
}

void print_matrix(const char* name, const Eigen::MatrixXd& a) {
    std::printf("# %s (%lld x %lld)\n", name, static_cast<long long>(a.rows()), static_cast<long long>(a.cols()));
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
        for (Eigen::Index j = 0; j < a.cols(); ++j) std::printf("%s%14.6e", j ? " " : "", a(i, j));
        std::printf("\n");
    }
}

/// The flicker band without --band: [10·dt, 1e4·dt] (capped at --span).
constexpr double default_band_lo = 10, default_band_hi = 1e4;

bool model_has_flicker(const Model& model) {
    return std::any_of(model.terms.begin(), model.terms.end(),
                       [](const Term& t) { return std::holds_alternative<FlickerNoise>(t); });
}

void print_table(const std::string& spec, const StateSpaceModel& s) {
    std::printf("# model %s, dt %g s: %lld states, R = %.6e u^2 (white noise as measurement noise)\n", spec.c_str(), s.dt,
                static_cast<long long>(s.size()), s.R);
    if (s.band)
        std::printf("# flicker bank: ADEV within %.4f of the plateau over [%g, %g] s (%d GM states per decade)\n",
                    s.band->worst_error, s.band->lo, s.band->hi, s.band->states_per_decade);
    std::printf("# %5s  %-6s %-11s %-8s %s\n", "state", "type", "role", "source", "parameters");
    for (std::size_t i = 0; i < s.states.size(); ++i) {
        const StateDescription& d = s.states[i];
        std::string params;
        for (const StateParameter& p : d.params) params += (params.empty() ? "" : " ") + p.name + "=" + format_shortest(p.value);
        std::printf("  %5zu  %-6s %-11s %-8s %s\n", i, d.type.c_str(), d.role.empty() ? "-" : d.role.c_str(), d.source.c_str(), params.c_str());
    }
    print_matrix("Phi", s.Phi);
    print_matrix("Qd", s.Qd);
    print_matrix("H", s.H);
    print_matrix("R", Eigen::MatrixXd::Constant(1, 1, s.R));
    print_matrix("P0", s.P0);
}

void run_kalman(const KalmanCommandOptions& o) {
    const Model model = parse_model(o.model);
    KalmanOptions options;
    if (!o.band.empty()) {
        if (o.band.size() != 2) throw invalid_argument("--band takes two values LO,HI in seconds, got " + std::to_string(o.band.size()));
        options = KalmanOptions::with_band(o.band[0], o.band[1]);
    } else if (model_has_flicker(model)) {
        // No band asked for: the three decades a filter at dt usually cares about, the span permitting.
        const double hi = o.span > 0 ? std::min(default_band_hi * o.dt, o.span) : default_band_hi * o.dt;
        options = KalmanOptions::with_band(default_band_lo * o.dt, hi);
    }
    options.span = o.span;
    const StateSpaceModel s = to_state_space(model, o.dt, options);
    if (o.json) {
        std::cout << state_space_json(o.model, s).dump() << "\n";
        return;
    }
    print_table(o.model, s);
}

}  // namespace

void add_kalman_command(CLI::App& app) {
    auto o = std::make_shared<KalmanCommandOptions>();
    CLI::App* cmd = app.add_subcommand("kalman", "a model SPEC as Kalman-filter states: Phi, Qd, H, R, P0 at a step dt");
    cmd->add_option("--model", o->model, "model SPEC, e.g. 'white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3)'")->required();
    cmd->add_option("--dt", o->dt, "filter step in seconds")->required();
    cmd->add_option("--band", o->band, "LO,HI in seconds (>= two decades, LO >= dt): where a flicker term's GM bank must "
                                       "match the plateau (default 10*dt to 1e4*dt, capped at --span)")
        ->delimiter(',');
    cmd->add_option("--span", o->span, "seconds: the span of the data the model describes (default 1e6 dt); a term whose "
                                       "initial variance exceeds 1e6x the model's Allan variance up to it is refused");
    cmd->add_flag("--json", o->json, "print JSON instead of a table");
    cmd->callback([o] { run_kalman(*o); });
}

}  // namespace allan::cli
