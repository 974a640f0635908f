// `allan dev`: the deviation of each selected column of a text series, as a table or as JSON.

#include "commands.hpp"
#include "gap_options.hpp"
#include "json_output.hpp"
#include "series_input.hpp"
#include "statistic_option.hpp"
#include "tau_options.hpp"

#include "stream_input.hpp"

#include <allan/deviation.hpp>
#include <allan/online_allan.hpp>
#include <allan/resolution.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace allan::cli {
namespace {

struct DevOptions {
    SeriesOptions series;
    std::string stat = "oadev";
    TauChoice taus;
    double ci = 0.683;
    std::vector<int> alpha;  // fixed noise type instead of identifying it: one for every τ, or one per listed τ
    bool no_bias_correction = false;
    bool json = false;
    GapChoice gaps;
    bool stream = false;  // --stream: read in blocks through OnlineAllan (stream_input.hpp)
};

BiasCorrection bias_of(const DevOptions& o) { return o.no_bias_correction ? BiasCorrection::none : BiasCorrection::stable32; }

// The α of each listed m, for --alpha with one value per τ of --taus; empty for one α (or none).
std::map<std::int64_t, int> alpha_per_m(const DevOptions& o, const std::vector<std::int64_t>& listed) {
    std::map<std::int64_t, int> by_m;
    if (o.alpha.size() < 2) return by_m;
    if (listed.empty())
        throw invalid_argument("--alpha has " + std::to_string(o.alpha.size()) +
                               " values: one per tau needs --taus as a list (m1,m2,... or 10s,100s,...), got '" + o.taus.text + "'");
    if (listed.size() != o.alpha.size())
        throw invalid_argument("--alpha has " + std::to_string(o.alpha.size()) + " values but --taus '" + o.taus.text + "' lists " +
                               std::to_string(listed.size()) + " tau: give one alpha for all, or one per tau");
    for (std::size_t k = 0; k < listed.size(); ++k) {
        const auto [it, fresh] = by_m.emplace(listed[k], o.alpha[k]);
        if (!fresh && it->second != o.alpha[k])
            throw invalid_argument("--alpha gives m = " + std::to_string(listed[k]) + " (listed twice in --taus) both " +
                                   std::to_string(it->second) + " and " + std::to_string(o.alpha[k]));
    }
    return by_m;
}

Curve curve_at(const DevOptions& o, Statistic stat, const Eigen::Ref<const Eigen::VectorXd>& data, const TauGrid& grid, DataKind kind,
               const IntervalOptions& intervals) {
    return statistic_curve(stat, data, o.series.tau0, grid, kind, intervals, gap_options(o.gaps, kind), bias_of(o));
}

// Per-τ α: one curve per distinct α (at most five), each point taken from the curve of its own α.
Curve compute(const DevOptions& o, NamedSeries& series, const TauGrid& grid, const std::map<std::int64_t, int>& alpha_of_m,
              std::int64_t& filled) {
    const DataKind kind = o.series.data_kind();
    const Statistic stat = parse_statistic(o.stat);
    if (series.mapped && fills(o.gaps, kind)) {  // a filled series is a copy
        series.values = series.mapped->values();
        series.mapped.reset();
    }
    filled = apply_fill(o.gaps, kind, series.values);
    const Eigen::Ref<const Eigen::VectorXd> data = series.samples();
    guard_all_taus(o.taus, stat, static_cast<std::int64_t>(data.size()),
                   [&](const TauGrid& sample, std::int64_t first) { curve_at(o, stat, data.head(first), sample, kind, IntervalOptions::at(o.ci)); });
    if (alpha_of_m.empty())
        return curve_at(o, stat, data, grid, kind, o.alpha.empty() ? IntervalOptions::at(o.ci) : IntervalOptions::with_alpha(o.alpha[0], o.ci));
    std::map<int, Curve> by_alpha;
    for (const auto& [m, alpha] : alpha_of_m)
        if (by_alpha.count(alpha) == 0) by_alpha.emplace(alpha, curve_at(o, stat, data, grid, kind, IntervalOptions::with_alpha(alpha, o.ci)));
    Curve out = by_alpha.begin()->second;
    for (CurvePoint& p : out.points) {
        const Curve& own = by_alpha.at(alpha_of_m.at(p.m));
        p = *std::find_if(own.begin(), own.end(), [&](const CurvePoint& q) { return q.m == p.m; });  // same grid, same points
    }
    return out;
}

// A number in a table cell of `width`, or "-" where there is none (NaN, ±∞: no interval, no EDF).
std::string cell(double v, int width, const char* format = "%.6e") {
    char number[64], out[80];
    if (std::isfinite(v))
        std::snprintf(number, sizeof number, format, v);
    else
        std::snprintf(number, sizeof number, "-");
    std::snprintf(out, sizeof out, "%*s", width, number);
    return out;
}

bool has_bias(const Curve& c) {
    return std::any_of(c.begin(), c.end(), [](const CurvePoint& p) { return p.bias != 1; });
}

std::string format_row(const CurvePoint& p, bool bias_column) {
    const bool identified = p.alpha_method != NoiseIdMethod::none;
    char line[300];
    std::snprintf(line, sizeof line, "%12lld  %s  %s  %s  %s  %3s  %-8s  %s  %9lld  %s", static_cast<long long>(p.m),
                  cell(p.tau, 14).c_str(), cell(p.ci_lo, 14).c_str(), cell(p.dev(), 14).c_str(), cell(p.ci_hi, 14).c_str(),
                  identified ? std::to_string(p.alpha).c_str() : "-", identified ? to_string(p.alpha_method) : "-",
                  cell(p.edf, 10, "%.4g").c_str(), static_cast<long long>(p.n), cell(100.0 * p.eq2_error, 8, "%.3f").c_str());
    return std::string(line) + (bias_column ? "  " + cell(p.bias, 8, "%.5f") : "") + "\n";
}

std::string series_label(const LoadedSeries& loaded, const std::string& name) {
    return (loaded.from_solution ? "series " : "column ") + name;
}

void print_table(const DevOptions& o, const std::vector<std::string>& names, const std::vector<Curve>& curves,
                 const std::vector<std::int64_t>& filled, const LoadedSeries& loaded, const std::vector<Resolution>& resolution) {
    std::cout << "# allan dev: stat=" << o.stat << " kind=" << o.series.kind << " tau0=" << o.series.tau0 << " s  confidence=" << o.ci
              << "  bias_correction=" << to_string(bias_of(o)) << "  input=" << o.series.input() << "\n";
    if (loaded.window) std::cout << "# " << window_text(*loaded.window) << "\n";
    for (std::size_t s = 0; s < curves.size(); ++s) {
        const Curve& c = curves[s];
        std::cout << "# series " << names[s] << ": " << c.samples << " samples, " << c.gaps << " missing";
        if (c.gaps > 0 || filled[s] > 0) std::cout << ", gaps " << gaps_text(c, filled[s]);
        std::cout << "\n";
        if (resolution[s].detected())
            std::cout << "# " << resolution_text((loaded.from_solution ? "" : "column ") + names[s], resolution[s], loaded.from_solution ? "m" : "")
                      << "\n";
        const bool bias_column = has_bias(c);
        std::cout << "#          m         tau [s]           ci_lo             dev           ci_hi  alpha id       "
                     "    edf          n  eq.2 [%]"
                  << (bias_column ? "      bias" : "") << "\n";
        for (const CurvePoint& p : c) std::cout << format_row(p, bias_column);
    }
}

void print_json(const DevOptions& o, const std::vector<std::string>& names, const std::vector<Curve>& curves,
                const std::vector<std::int64_t>& filled, const LoadedSeries& loaded, const std::vector<Resolution>& resolution) {
    nlohmann::json series = nlohmann::json::array();
    for (std::size_t s = 0; s < curves.size(); ++s) {
        const nlohmann::json points = curve_points_json(curves[s]);
        series.push_back({{"name", names[s]}, {"samples", curves[s].samples}, {"gaps", curves[s].gaps},
                          {"gap_rule", gaps_json(curves[s], filled[s])}, {"resolution", resolution_json(resolution[s])},
                          {"skipped_taus", skipped_json(curves[s])}, {"points", points}});
    }
    nlohmann::json out = {{"stat", o.stat},
                          {"kind", o.series.kind},
                          {"tau0", o.series.tau0},
                          {"confidence", o.ci},
                          {"bias_correction", to_string(bias_of(o))},
                          {"series", series}};
    if (loaded.window) out["window"] = window_json(*loaded.window);
    if (loaded.from_solution) out["notes"] = loaded.notes;
    std::cout << out.dump() << "\n";
}

// --stream: the input in blocks through OnlineAllan, in bounded memory; printed as the in-memory curve is.
void run_stream(const DevOptions& o) {
    if (parse_statistic(o.stat) != Statistic::oadev) throw invalid_argument("--stream computes oadev only, got --stat " + o.stat);
    if (o.series.columns.size() > 1) throw invalid_argument("--stream reads one column (--column K)");
    if (o.series.text_format.skip_rows > 0) throw invalid_argument("--stream reads the whole input: no --skip-rows");
    if (o.series.window.given()) throw invalid_argument("--stream reads the whole input: no --skip or --duration");
    if (o.alpha.size() > 1) throw invalid_argument("--stream takes one --alpha for every tau");
    if (o.gaps.fill != "none") throw invalid_argument("--stream keeps the strict gap rule: no --fill");
    const DataKind kind = o.series.data_kind();
    const IntervalOptions intervals = o.alpha.empty() ? IntervalOptions::at(o.ci) : IntervalOptions::with_alpha(o.alpha[0], o.ci);
    const ColumnChoice choice = parse_column_choice(o.series.chosen_columns(), o.series.columns.empty() ? "--column" : "--columns");
    if (!choice.names.empty()) throw invalid_argument("--stream reads a column by its number (--column K), not by name");
    const int column = choice.numbers[0];
    const std::string name = std::to_string(column);
    std::vector<Curve> curves;
    try {
        OnlineAllan online(o.series.tau0, kind, tau_grid(o.taus, o.series.tau0), OnlineAllan::default_exact_limit, intervals);
        stream_series(o.series.input(), column, o.series.format, [&](const double* v, std::size_t n) { online.push(v, n); });
        curves.push_back(online.curve());
    } catch (const parse_error&) {
        throw;
    } catch (const invalid_argument& e) {
        throw invalid_argument(o.series.input() + ", column " + name + ": " + e.what());
    }
    LoadedSeries loaded;
    loaded.tau0 = o.series.tau0;
    std::cerr << skipped_note("dev", "column " + name, curves[0]);
    if (o.json)
        print_json(o, {name}, curves, {0}, loaded, {Resolution{}});
    else
        print_table(o, {name}, curves, {0}, loaded, {Resolution{}});
}

void run(const DevOptions& given) {
    if (!(given.ci > 0 && given.ci < 1))
        throw invalid_argument("--ci must lie strictly between 0 and 1, got " + std::to_string(given.ci));
    check_taus(given.taus);
    if (given.stream) return run_stream(given);
    LoadedSeries loaded = load_series(given.series.request(given.series.input(), /*in_place=*/true));
    DevOptions o = given;
    o.series.tau0 = loaded.tau0;
    if (loaded.from_solution) o.series.kind = "rate";
    const TauGrid grid = tau_grid(o.taus, o.series.tau0);
    const std::map<std::int64_t, int> alpha_of_m = alpha_per_m(o, listed_cluster_sizes(o.taus, o.series.tau0));
    std::vector<std::string> names;
    std::vector<Curve> curves;
    std::vector<std::int64_t> filled;
    std::vector<Resolution> resolution;
    for (NamedSeries& s : loaded.series) {
        names.push_back(s.name);
        resolution.push_back(detect_resolution(s.samples()));
        try {
            filled.push_back(0);
            curves.push_back(compute(o, s, grid, alpha_of_m, filled.back()));
            s = NamedSeries{s.name, Eigen::VectorXd(), std::nullopt};  // the series' last use: let its memory go
        } catch (const invalid_argument& e) {
            throw invalid_argument(o.series.input() + ", " + series_label(loaded, s.name) + ": " + e.what());
        }
    }
    for (std::size_t k = 0; k < curves.size(); ++k) std::cerr << skipped_note("dev", series_label(loaded, names[k]), curves[k]);
    if (o.json) {
        print_json(o, names, curves, filled, loaded, resolution);
    } else {
        print_notes("dev", loaded.notes);
        print_table(o, names, curves, filled, loaded, resolution);
    }
}

std::string dev_footer() {
    return "Data kinds (--kind, default rate):\n"
           "  rate     the samples y_k are averaged over clusters of m samples (IEEE Std 952): fractional frequency\n"
           "           for a clock, position error for GNSS, angular rate for a gyro; dev is in the data's unit\n"
           "  phase    Stable32's phase data x_k in s (x_{k+1} = x_k + tau0*y_k); dev is then of the fractional\n"
           "           frequency\n"
           "Statistics (--stat, in any case):\n" +
           statistics_footer(every_statistic()) + taus_footer() +
           "Bias correction: totdev, htotdev and theo1 are divided by Stable32's bias for the point's noise type\n"
           "  (mtotdev and ttotdev have factor 1; theoh always removes Theo1's bias by its own ratio);\n"
           "  --no-bias-correction leaves them as summed.\n";
}

}  // namespace

void add_dev_command(CLI::App& app) {
    auto o = std::make_shared<DevOptions>();
    CLI::App* dev = app.add_subcommand("dev", "Allan-family deviation of text series");
    add_series_options(*dev, o->series, {"text series (one value per line or columns; .gz accepted) or GNSS solution file"});
    add_statistic_option(*dev, o->stat, every_statistic(), "the statistic (default oadev; any case; see below)");
    add_tau_options(*dev, o->taus, "octave");
    dev->add_option("--ci", o->ci, "confidence of the interval bounds, in (0, 1) (default 0.683)");
    dev->add_option("--alpha", o->alpha,
                    "use this noise type S_y ~ f^alpha (2 ... -2) for the intervals instead of identifying it: one value "
                    "for every tau, or one per tau of a --taus list (0,-1,-2)")
        ->delimiter(',')
        ->check(CLI::Range(-2, 2));
    dev->add_flag("--no-bias-correction", o->no_bias_correction,
                  "leave totdev, htotdev and theo1 as summed, not divided by Stable32's bias for their noise type");
    dev->add_flag("--json", o->json, "print JSON instead of a table");
    dev->add_flag("--stream", o->stream,
                  "read the input in 1 MiB blocks in bounded memory (a text file, - for standard input, or .f64/.f32): oadev, "
                  "exact for m <= 4096, above it a strided estimate with its own EDF; missing samples follow the strict rule");
    add_gap_options(*dev, o->gaps);
    dev->footer(dev_footer());
    dev->callback([o] {
        run(*o);
    });
}

}  // namespace allan::cli
