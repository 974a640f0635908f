// `allan fit`: the noise model of each series (a SPEC's structure, or `auto`), with uncertainties, its
// verdict (is the model inside the data's intervals?) and optionally a predictive check (`--check K`), and
// for several series of one structure their repeatability (Niu et al. 2013, Tables 4–5).

#include "commands.hpp"
#include "fit_options.hpp"
#include "gap_options.hpp"
#include "json_output.hpp"
#include "progress.hpp"
#include "series_input.hpp"
#include "statistic_option.hpp"
#include "tau_options.hpp"

#include <allan/deviation.hpp>
#include <allan/error.hpp>
#include <allan/fit.hpp>
#include <allan/fit_check.hpp>
#include <allan/model_spec.hpp>
#include <allan/resolution.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace allan::cli {
namespace {

struct FitCommandOptions {
    SeriesOptions series;
    std::string model = "auto";
    std::string stat = "oadev";
    TauChoice taus;
    int bootstrap = 0;
    int check = 0;  // predictive-check replicas; 0: no check
    std::uint64_t seed = 1;
    bool json = false;
    GapChoice gaps;
};

struct Fitted {
    std::string name;
    Curve curve;      // of the statistic asked for: the predictive check repeats it
    Curve fit_curve;  // the curve as fitted (statistic_option.hpp: totdev and theoh as the Allan variance)
    FitResult fit;
    std::optional<PredictiveCheck> check;
    Resolution resolution;               // of the series: a step lets the automatic fit try quant
    std::optional<WindowReport> window;  // of its input
};

// The predictive check's series start at seed + 2^32, clear of the bootstrap's seed + b.
constexpr std::uint64_t kCheckSeedOffset = std::uint64_t{1} << 32;

// A parameter's trailing flag in the table: "  (not identifiable: why)", or nothing.
std::string identifiability_flag(const FittedParameter& p) {
    if (p.identifiable) return "";
    return "  (not identifiable" + (p.note.empty() ? std::string() : ": " + p.note) + ")";
}

// Mean and sample std per parameter over series of one structure; empty when the structures differ.
std::vector<std::string> repeatability_rows(const std::vector<Fitted>& fits, nlohmann::json& json) {
    std::vector<std::string> rows;
    if (fits.size() < 2) return rows;
    const auto same_structure = [&](const Fitted& f) {
        const auto& a = f.fit.parameters;
        const auto& b = fits.front().fit.parameters;
        return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const FittedParameter& x, const FittedParameter& y) {
                   return x.term == y.term && x.name == y.name;
               });
    };
    if (!std::all_of(fits.begin(), fits.end(), same_structure)) return rows;
    for (std::size_t i = 0; i < fits.front().fit.parameters.size(); ++i) {
        double sum = 0, sum2 = 0;
        for (const Fitted& f : fits) sum += f.fit.parameters[i].value;
        const double n = static_cast<double>(fits.size()), mean = sum / n;
        for (const Fitted& f : fits) sum2 += (f.fit.parameters[i].value - mean) * (f.fit.parameters[i].value - mean);
        const double std = std::sqrt(sum2 / (n - 1));
        const auto& p = fits.front().fit.parameters[i];
        json.push_back({{"term", p.term}, {"name", p.name}, {"mean", mean}, {"std", std}, {"series", fits.size()}});
        char line[160];
        std::snprintf(line, sizeof line, "#   %-6s %-6s mean %14.6e  std %14.6e  (%zu series)\n", p.term.c_str(), p.name.c_str(), mean, std,
                      fits.size());
        rows.push_back(line);
    }
    return rows;
}

void run_fit(const FitCommandOptions& o) {
    if (o.bootstrap < 0) throw invalid_argument("--bootstrap must be >= 0");
    require_check_option(o.check);
    const bool automatic = o.model == "auto";
    const Model start = automatic ? Model{} : parse_model(o.model);
    check_taus(o.taus);
    const Statistic stat = parse_statistic(o.stat);
    std::vector<Fitted> fits;
    std::vector<std::string> notes;  // the solutions' convergence notes
    Progress progress("allan fit");
    const std::vector<std::string>& inputs = o.series.inputs;
    for (const std::string& input : inputs) {
        const LoadedSeries loaded = load_series(o.series.request(input));
        for (const std::string& note : loaded.notes) notes.push_back(inputs.size() > 1 ? input + ": " + note : note);
        const DataKind kind = loaded.from_solution ? DataKind::rate : o.series.data_kind();
        const TauGrid grid = tau_grid(o.taus, loaded.tau0);  // a list in seconds takes each input's tau0
        for (const NamedSeries& s : loaded.series) {
            const std::string name = inputs.size() > 1 ? input + ":" + s.name : s.name;
            guard_all_taus(o.taus, stat, static_cast<std::int64_t>(s.values.size()), [&](const TauGrid& sample, std::int64_t first) {
                statistic_curve(stat, s.values.head(first), loaded.tau0, sample, kind, IntervalOptions{}, gap_options(o.gaps, kind));
            });
            try {
                Eigen::VectorXd values = s.values;
                apply_fill(o.gaps, kind, values);
                require_fittable_series(values);  // "the series is constant (every value is X)", not a failed start
                Fitted f{name,
                         statistic_curve(stat, values, loaded.tau0, grid, kind, IntervalOptions{}, gap_options(o.gaps, kind)),
                         {},
                         {},
                         std::nullopt,
                         detect_resolution(s.values),
                         loaded.window};
                f.fit_curve = curve_for_fit(f.curve);
                const FitOptions options = command_fit_options(name, stat, kind == DataKind::rate ? loaded.tau0 : 0.0,
                                                               f.resolution.quantum, o.bootstrap, o.seed, progress);
                progress.update(name + ": fitting");
                f.fit = automatic ? fit_auto(f.fit_curve, options) : fit(f.fit_curve, start, options);
                if (options.bootstrap != o.bootstrap) f.fit.notes.push_back(no_bootstrap_note(stat));
                if (o.check > 0)
                    f.check = predictive_check(f.curve, f.fit.model, o.check, o.seed + kCheckSeedOffset, [&](int done, int all) {
                        progress.update(name + ": predictive check " + std::to_string(done) + "/" + std::to_string(all));
                    });
                fits.push_back(std::move(f));
            } catch (const invalid_argument& e) {
                throw invalid_argument(input + ", series " + s.name + ": " + e.what());
            }
        }
    }
    progress.clear();
    if (!o.json) print_notes("fit", notes);
    for (const Fitted& f : fits) std::cerr << skipped_note("fit", "series " + f.name, f.curve);
    for (const Fitted& f : fits)
        if (!f.fit.verdict.acceptable)
            std::cerr << "allan fit: warning: series " << f.name << ": " << f.fit.verdict.warning << "\n";
    nlohmann::json repeat = nlohmann::json::array();
    const std::vector<std::string> rows = repeatability_rows(fits, repeat);
    if (o.json) {
        nlohmann::json series = nlohmann::json::array();
        for (const Fitted& f : fits) {
            series.push_back(fit_json(f.name, f.fit_curve, f.fit));
            if (f.check) series.back()["check"] = check_json(f.curve, *f.check);
            series.back()["model_curve"] = to_string(f.fit_curve.stat);
            series.back()["skipped_taus"] = skipped_json(f.curve);
            series.back()["resolution"] = resolution_json(f.resolution);
            if (f.window) series.back()["window"] = window_json(*f.window);
        }
        nlohmann::json out = {{"stat", o.stat}, {"bias_correction", to_string(BiasCorrection::stable32)}, {"series", series}};
        if (!repeat.empty()) out["repeatability"] = repeat;
        if (!notes.empty()) out["notes"] = notes;
        std::cout << out.dump() << "\n";
        return;
    }
    for (const Fitted& f : fits) {
        std::printf("# series %s: %s\n#   cost %.3g over %d points, model error %.2g; sd: %s\n", f.name.c_str(), to_string(f.fit.model).c_str(),
                    f.fit.cost, f.fit.points_used, f.fit.model_error, f.fit.uncertainty.c_str());
        if (f.window) std::printf("#   %s\n", window_text(*f.window).c_str());
        if (f.resolution.detected()) std::printf("#   %s\n", resolution_text("series " + f.name, f.resolution, "").c_str());
        for (const std::string& note : f.fit.notes) std::printf("#   note: %s\n", note.c_str());
        for (const FittedParameter& p : f.fit.parameters)
            std::printf("    %-7s %-6s %14.6e  ± %12.4e%s\n", p.term.c_str(), p.name.c_str(), p.value, p.sd,
                        identifiability_flag(p).c_str());
        std::printf("#   %s\n", verdict_text(f.fit.verdict).c_str());
        if (f.check) std::printf("#   %s\n", check_text(f.curve, *f.check).c_str());
    }
    if (!rows.empty()) {
        std::printf("# repeatability over the series:\n");
        for (const std::string& r : rows) std::fputs(r.c_str(), stdout);
    }
}

}  // namespace

void add_fit_command(CLI::App& app) {
    auto o = std::make_shared<FitCommandOptions>();
    CLI::App* cmd = app.add_subcommand("fit", "noise model of each series: terms, coefficients and their sd");
    add_series_options(*cmd, o->series, {"text series or GNSS solution file; give several for repeatability", /*several_inputs=*/true});
    cmd->add_option("--model", o->model, "auto, or a SPEC whose values are starting guesses");
    add_statistic_option(*cmd, o->stat, fittable_statistics(), fit_statistic_help());
    add_tau_options(*cmd, o->taus, "per-decade:10");
    cmd->add_option("--bootstrap", o->bootstrap, "parametric bootstrap replicas for honest sd (default 0: Gauss-Newton, understated)");
    cmd->add_option("--check", o->check,
                    "predictive check: simulate K series from each fitted model and test the data against their 95 % "
                    "envelope (K >= 20; default 0: no check)");
    cmd->add_option("--seed", o->seed, "seed of the bootstrap and predictive-check series (default 1)");
    cmd->add_flag("--json", o->json, "print JSON instead of a table");
    add_gap_options(*cmd, o->gaps);
    cmd->footer("Statistics (--stat, in any case):\n" + statistics_footer(fittable_statistics()) + taus_footer());
    cmd->callback([o] {
        run_fit(*o);
    });
}

}  // namespace allan::cli
