// `allan analyze`: the paper's analysis of a static receiver's solution file end to end (Niu et al. 2013,
// results section): E/N/U errors and their accuracy figures → overlapping Allan deviation (or --stat) with
// intervals per axis → the fitted noise model per axis with uncertainties (its Table 3), its verdict and optionally a
// predictive check (`--check K`) → the PSD view; a table or JSON, and optionally the Allan and PSD plots as SVG.

#include "commands.hpp"
#include "fit_options.hpp"
#include "gap_options.hpp"
#include "json_output.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "solution_options.hpp"
#include "statistic_option.hpp"
#include "tau_options.hpp"

#include <allan/deviation.hpp>
#include <allan/error.hpp>
#include <allan/fit.hpp>
#include <allan/fit_check.hpp>
#include <allan/model_spec.hpp>
#include <allan/models.hpp>
#include <allan/psd.hpp>
#include <allan/report/analysis_plots.hpp>
#include <allan/report/svg_plot.hpp>
#include <allan/resolution.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace allan::cli {
namespace {

struct AnalyzeOptions {
    SolutionOptions solution;
    std::string model = "auto";
    std::string stat = "oadev";  // the curve shown and fitted (statistic_option.hpp's fittable_statistics)
    TauChoice taus;
    double ci = 0.683;
    int bootstrap = 100;
    int check = 0;  // predictive-check replicas; 0: no check
    std::uint64_t seed = 1;
    std::string unit = "auto";
    std::string plot, psd_plot;
    bool json = false;
    GapChoice gaps;
};

struct AxisAnalysis {
    std::string name;
    Curve curve;      // [m] of --stat: shown, and repeated by the predictive check
    Curve fit_curve;  // [m] the curve as fitted (totdev and theoh as the Allan variance)
    FitResult fit;    // [m]
    Psd psd;         // [m²/Hz]
    std::optional<PredictiveCheck> check;  // [m]
    // Why a part could not be computed ("" when it was); analyze reports it and goes on with the others.
    std::string curve_error, fit_error, check_error, psd_error;
    Resolution resolution;  // [m] a step lets the automatic fit try quant
};

struct PlotsWritten {
    bool allan = false, psd = false;
};

// The predictive check's series start at seed + 2^32, clear of the bootstrap's seed + b.
constexpr std::uint64_t kCheckSeedOffset = std::uint64_t{1} << 32;

// Millimetres for errors at the centimetre level or below (PPP, RTK, DGPS), metres above (SPP).
struct DisplayUnit {
    std::string name;
    double per_metre;
};

DisplayUnit display_unit(const std::string& requested, const io::ErrorStatistics& st) {
    constexpr double mm_level_below = 0.5;  // [m] largest axis std still shown in mm
    const double largest_std = std::max({st.e.std, st.n.std, st.u.std});
    const bool mm = requested == "mm" || (requested == "auto" && largest_std < mm_level_below);
    return mm ? DisplayUnit{"mm", 1000.0} : DisplayUnit{"m", 1.0};
}

// The unit of a fitted parameter when the data are in `u` (docs/design.md §2; term_traits.hpp holds each one).
std::string parameter_unit(const std::string& term, const std::string& name, const std::string& u) {
    for (const TermInfo& t : term_catalogue())
        if (term == t.name)
            for (std::size_t k = 0; k < t.arity; ++k)
                if (name == t.params[k].name) return unit_text(t.params[k].unit, u);
    return u;
}

Curve scaled(const Curve& c, double k) {
    Curve out = c;
    for (CurvePoint& p : out.points) {
        p.avar *= k * k;
        p.ci_lo *= k;
        p.ci_hi *= k;
    }
    return out;
}

Psd scaled(const Psd& p, double k) {
    Psd out = p;
    for (PsdPoint& q : out.points) {
        q.psd *= k * k;
        q.ci_lo *= k * k;
        q.ci_hi *= k * k;
    }
    return out;
}

// The message of the allan::error that `part` throws, "" when it throws none: a part of the analysis that
// cannot be computed is reported and the others go on.
template <class Part>
std::string failure_of(Part&& part) {
    try {
        part();
        return "";
    } catch (const error& e) {
        return e.what();
    }
}

AxisAnalysis analyse_axis(const std::string& name, const Eigen::VectorXd& errors, double tau0, const TauGrid& grid,
                          const AnalyzeOptions& o, const std::optional<Model>& start, Progress& progress) {
    AxisAnalysis a{name, {}, {}, {}, {}, std::nullopt, {}, {}, {}, {}, detect_resolution(errors)};
    progress.update(name + ": " + o.stat);
    const Statistic stat = parse_statistic(o.stat);
    const GapOptions gaps = gap_options(o.gaps, DataKind::rate);  // a bad option fails the command, not the axis
    a.curve_error = failure_of([&] {
        a.curve = statistic_curve(stat, errors, tau0, grid, DataKind::rate, IntervalOptions::at(o.ci), gaps);
        a.fit_curve = curve_for_fit(a.curve);
    });
    const FitOptions options = command_fit_options(name, stat, tau0, a.resolution.quantum, o.bootstrap, o.seed, progress);
    progress.update(name + (start ? ": fitting" : ": choosing and fitting the model"));
    a.fit_error = a.curve_error.empty() ? failure_of([&] {
                                            require_fittable_series(errors);  // a constant axis says so
                                            a.fit = start ? fit(a.fit_curve, *start, options) : fit_auto(a.fit_curve, options);
                                            if (options.bootstrap != o.bootstrap) a.fit.notes.push_back(no_bootstrap_note(stat));
                                        })
                                        : "no Allan deviation to fit";
    if (o.check > 0)
        a.check_error = a.fit_error.empty() ? failure_of([&] {
            a.check = predictive_check(a.curve, a.fit.model, o.check, o.seed + kCheckSeedOffset, [&](int done, int all) {
                progress.update(name + ": predictive check " + std::to_string(done) + "/" + std::to_string(all));
            });
        })
                                            : "no fit to check";
    progress.update(name + ": PSD");
    a.psd_error = failure_of([&] { a.psd = welch_psd(errors, tau0); });
    return a;
}

// A failure's message without the library's own "fit: " or "psd: " (the table and warning name the part).
std::string reason(const std::string& why) {
    for (const char* prefix : {"fit: ", "psd: "})
        if (why.rfind(prefix, 0) == 0) return why.substr(std::char_traits<char>::length(prefix));
    return why;
}

// Each part's failure as a warning line, after the progress line is cleared.
void warn_of_failures(const AxisAnalysis& a) {
    const std::pair<const char*, const std::string*> parts[] = {
        {"no Allan deviation", &a.curve_error}, {"no fit", &a.fit_error}, {"no predictive check", &a.check_error}, {"no PSD", &a.psd_error}};
    for (const auto& [part, why] : parts)
        if (!why->empty()) std::cerr << "allan analyze: warning: axis " << a.name << ": " << part << ": " << reason(*why) << "\n";
}

nlohmann::json axis_json(const io::AxisStatistics& s) {
    return {{"mean", s.mean}, {"std", s.std}, {"rms", s.rms}, {"max", s.max_abs}, {"count", s.count}};
}

// `allan fit`'s object, or {"error": why}; a check that failed is {"error": why} in it.
nlohmann::json axis_fit_json(const AxisAnalysis& a) {
    if (!a.fit_error.empty()) return {{"error", a.fit_error}};
    nlohmann::json fit = fit_json(a.name, a.fit_curve, a.fit);
    fit["model_curve"] = to_string(a.fit_curve.stat);
    if (a.check) fit["check"] = check_json(a.curve, *a.check);
    if (!a.check_error.empty()) fit["check"] = {{"error", a.check_error}};
    return fit;
}

// The PSD with the fitted model's density beside each point (none without a fit), or {"error": why}.
nlohmann::json axis_psd_json(const AxisAnalysis& a, double tau0) {
    if (!a.psd_error.empty()) return {{"error", a.psd_error}};
    const std::optional<Model> stationary =
        a.fit_error.empty() ? std::optional<Model>(continuous_spectrum(a.fit.model)) : std::nullopt;
    return {{"segments", a.psd.segments},
            {"skipped", a.psd.skipped},
            {"segment_length", a.psd.segment_length},
            {"requested_length", a.psd.requested_length},
            {"filled", a.psd.filled},
            {"filled_segments", a.psd.filled_segments},
            {"points", psd_points_json(a.psd, stationary, tau0)}};
}

// The reader's notes, then the convergence notes.
std::vector<std::string> all_notes(const SolutionErrors& read) {
    std::vector<std::string> notes = read.file.notes;
    notes.insert(notes.end(), read.notes.begin(), read.notes.end());
    return notes;
}

nlohmann::json analysis_json(const AnalyzeOptions& o, const SolutionErrors& read, const std::vector<AxisAnalysis>& axes,
                             const PlotsWritten& written) {
    const io::ErrorSeries& s = read.errors;
    const io::ErrorStatistics& st = read.statistics;
    nlohmann::json series = nlohmann::json::array();
    for (const AxisAnalysis& a : axes) {
        series.push_back({{"name", a.name},
                          {"samples", a.curve.samples},
                          {"gaps", a.curve.gaps},
                          {"gap_rule", gaps_json(a.curve, 0)},
                          {"resolution", resolution_json(a.resolution)},
                          {"skipped_taus", skipped_json(a.curve)},
                          {"points", curve_points_json(a.curve)},
                          {"fit", axis_fit_json(a)},
                          {"psd", axis_psd_json(a, s.grid.tau0)}});
        if (!a.curve_error.empty()) series.back()["error"] = a.curve_error;  // its points are empty
    }
    nlohmann::json out = {
        {"input", o.solution.input},
        {"format", read.file.format},
        {"time_system", io::to_string(read.file.time_system)},
        {"reference",
         {{"lat", s.reference.lat}, {"lon", s.reference.lon}, {"h", s.reference.h}, {"x", s.reference_ecef.x},
          {"y", s.reference_ecef.y}, {"z", s.reference_ecef.z}}},
        {"tau0", s.grid.tau0},
        {"epochs", s.epochs},
        {"gaps", s.gaps},
        {"filtered", s.filtered},
        {"skipped", read.file.skipped},
        {"skip_counts", skip_count_map(read.file)},
        {"notes", all_notes(read)},
        {"unit", "m"},
        {"stat", o.stat},
        {"bias_correction", to_string(BiasCorrection::stable32)},
        {"confidence", o.ci},
        {"summary",
         {{"E", axis_json(st.e)}, {"N", axis_json(st.n)}, {"U", axis_json(st.u)}, {"cep50", st.cep50}, {"drms2", st.drms2}}},
        {"series", series}};
    if (written.allan) out["plot"] = o.plot;
    if (written.psd) out["psd_plot"] = o.psd_plot;
    if (read.window) out["window"] = window_json(*read.window);
    return out;
}

void print_accuracy(const AnalyzeOptions& o, const SolutionErrors& read, const std::vector<AxisAnalysis>& axes, const DisplayUnit& u) {
    const io::ErrorSeries& s = read.errors;
    const io::ErrorStatistics& st = read.statistics;
    std::printf("# allan analyze: %s (%s, %s)\n", o.solution.input.c_str(), read.file.format.c_str(),
                io::to_string(read.file.time_system));
    std::printf("# %lld epochs at %g s (%lld gaps, %lld filtered, %lld skipped); errors about %s:\n",
                static_cast<long long>(s.epochs), s.grid.tau0, static_cast<long long>(s.gaps),
                static_cast<long long>(s.filtered), static_cast<long long>(read.file.skipped),
                read.reference == io::ReferenceChoice::Kind::mean ? "the mean position" : "the given reference");
    if (std::isfinite(s.reference.lat) && std::isfinite(s.reference.lon) && std::isfinite(s.reference.h))
        std::printf("#   lat %.9f deg, lon %.9f deg, h %.4f m\n", s.reference.lat, s.reference.lon, s.reference.h);
    else  // an e/n/u-baseline file without a "ref pos" line: its errors are relative to a base it does not name
        std::printf("#   (e/n/u baselines: the file gives no geodetic position)\n");
    std::fputs(solution_file_notes(read.file).c_str(), stdout);
    if (read.window) std::printf("# %s\n", window_text(*read.window).c_str());
    if (s.gaps > 0 && o.gaps.policy == "strict")
        std::printf("#   gaps in the Allan terms: strict (a term only if all its epochs are valid)\n");
    else if (s.gaps > 0)
        std::printf("#   gaps in the Allan terms: tolerant (a cluster mean of its valid epochs when at least %.2f of them are)\n",
                    o.gaps.min_valid);
    std::printf("\naccuracy [%s]       mean        std        rms   max|err|\n", u.name.c_str());
    const io::AxisStatistics* stats[] = {&st.e, &st.n, &st.u};
    const char* names[] = {"E", "N", "U"};
    const int decimals = u.per_metre > 1 ? 1 : 4;  // 0.1 mm either way
    const auto shown = [&](double metres) {  // a mean of −1e-9 m prints as 0.0000, not −0.0000
        const double x = metres * u.per_metre;
        return std::abs(x) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : x;
    };
    for (int k = 0; k < 3; ++k)
        std::printf("  %-12s %10.*f %10.*f %10.*f %10.*f\n", names[k], decimals, shown(stats[k]->mean), decimals,
                    stats[k]->std * u.per_metre, decimals, stats[k]->rms * u.per_metre, decimals, stats[k]->max_abs * u.per_metre);
    std::printf("  horizontal   CEP50 %.*f %s (median), 2DRMS %.*f %s\n", decimals, st.cep50 * u.per_metre, u.name.c_str(), decimals,
                st.drms2 * u.per_metre, u.name.c_str());
    for (const AxisAnalysis& a : axes)
        if (a.resolution.detected()) std::printf("  %s\n", resolution_text(a.name, a.resolution, "m").c_str());
}

// The table's and the plot's name of a statistic: "Allan deviation [mm], overlapping" for the default.
std::string statistic_heading(const std::string& stat, const std::string& unit) {
    if (stat == "oadev") return "Allan deviation [" + unit + "], overlapping";
    return stat + " [" + unit + "], " + statistic_description(parse_statistic(stat));
}

// The deviation of --stat at m = 1, 2, 5 × 10^k samples, with its interval, per axis.
void print_allan_table(const std::vector<AxisAnalysis>& axes, const DisplayUnit& u, double ci, const std::string& stat) {
    std::printf("\n%s, %.1f %% intervals\n         tau [s]", statistic_heading(stat, u.name).c_str(), 100 * ci);
    for (const AxisAnalysis& a : axes) std::printf("   %-26s", a.name.c_str());
    std::printf("\n");
    const Curve& first = std::max_element(axes.begin(), axes.end(), [](const AxisAnalysis& a, const AxisAnalysis& b) {
                             return a.curve.size() < b.curve.size();
                         })->curve;  // the longest: an axis may have none
    for (std::size_t i = 0; i < first.size(); ++i) {
        std::int64_t m = first[i].m;
        while (m % 10 == 0) m /= 10;
        if (m != 1 && m != 2 && m != 5) continue;
        std::printf("  %14.6g", first[i].tau);
        for (const AxisAnalysis& a : axes) {
            if (i >= a.curve.size() || a.curve[i].m != first[i].m) {  // the axes share their epochs, so their m
                std::printf("   %-26s", "");
                continue;
            }
            const CurvePoint& p = a.curve[i];
            char cell[64];
            std::snprintf(cell, sizeof cell, "%.4g [%.4g, %.4g]", p.dev() * u.per_metre, p.ci_lo * u.per_metre, p.ci_hi * u.per_metre);
            std::printf("   %-26s", cell);
        }
        std::printf("\n");
    }
    for (const AxisAnalysis& a : axes)
        if (!a.curve_error.empty()) std::printf("  %-4s  not computed: %s\n", a.name.c_str(), reason(a.curve_error).c_str());
}

// Niu et al. (2013) Table 3's content: each axis's terms, coefficient ± sd, in the display unit.
void print_model_table(const std::vector<AxisAnalysis>& axes, const DisplayUnit& u, const std::string& stat) {
    const auto fitted = std::find_if(axes.begin(), axes.end(), [](const AxisAnalysis& a) { return a.fit_error.empty(); });
    const std::string on = stat == "oadev"                   ? std::string("the overlapping Allan variance")
                           : stat == "totdev" || stat == "theoh" ? stat + " as the Allan variance"
                                                                 : stat;
    std::printf("\nnoise model per axis (fit on %s; sd: %s)\n"
                "  axis  term     parameter          value           sd  unit\n",
                on.c_str(), fitted == axes.end() ? "none" : fitted->fit.uncertainty.c_str());
    for (const AxisAnalysis& a : axes) {
        if (!a.fit_error.empty()) {
            std::printf("  %-4s  no fit: %s\n", a.name.c_str(), reason(a.fit_error).c_str());
            continue;
        }
        for (const FittedParameter& p : a.fit.parameters) {
            const double k = p.role == ParameterRole::amplitude ? u.per_metre : 1.0;  // times and frequencies keep their unit
            const std::string flag = p.identifiable ? "" : "  (not identifiable" + (p.note.empty() ? "" : ": " + p.note) + ")";
            std::printf("  %-4s  %-7s  %-9s  %13.5g  %11.3g  %s%s\n", a.name.c_str(), p.term.c_str(), p.name.c_str(), p.value * k,
                        p.sd * k, parameter_unit(p.term, p.name, u.name).c_str(), flag.c_str());
        }
        std::string spec;
        for (const Term& t : scaled(a.fit.model, u.per_metre).terms) spec += (spec.empty() ? "" : " + ") + report::term_label(t);
        std::printf("  %-4s  model [%s]: %s  (cost %.3g over %d points, model error %.2g)\n", a.name.c_str(), u.name.c_str(), spec.c_str(),
                    a.fit.cost, a.fit.points_used, a.fit.model_error);
        std::printf("  %-4s  %s\n", a.name.c_str(), verdict_text(a.fit.verdict).c_str());
        if (a.check) std::printf("  %-4s  %s\n", a.name.c_str(), check_text(a.curve, *a.check).c_str());
        if (!a.check_error.empty()) std::printf("  %-4s  no predictive check: %s\n", a.name.c_str(), reason(a.check_error).c_str());
    }
}

// What each axis's PSD used, shown when gaps changed it or it could not be computed (the plot shows it).
void print_psd_notes(const std::vector<AxisAnalysis>& axes) {
    const auto notable = [](const AxisAnalysis& a) {
        return !a.psd_error.empty() || a.psd.skipped > 0 || a.psd.filled > 0 || a.psd.segment_length < a.psd.requested_length;
    };
    if (std::none_of(axes.begin(), axes.end(), notable)) return;
    std::printf("\nPSD per axis (Welch; gaps filled for the PSD only)\n");
    for (const AxisAnalysis& a : axes)
        std::printf("  %-4s  %s\n", a.name.c_str(), a.psd_error.empty() ? psd_summary(a.psd).c_str() : ("not computed: " + reason(a.psd_error)).c_str());
}

std::string file_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// The fitted model in the display unit, where there is one.
std::optional<Model> shown_model(const AxisAnalysis& a, const DisplayUnit& u) {
    return a.fit_error.empty() ? std::optional<Model>(scaled(a.fit.model, u.per_metre)) : std::nullopt;
}

// Each plot holds the axes that have its part; a plot with none is not written (run_analyze says so).
PlotsWritten write_plots(const AnalyzeOptions& o, const std::vector<AxisAnalysis>& axes, double tau0, const DisplayUnit& u) {
    PlotsWritten written;
    std::vector<report::AxisCurve> curves;
    std::vector<report::AxisPsd> psds;
    for (const AxisAnalysis& a : axes) {
        // The plot draws the Allan variance's model curves: with the fit's model where the fit used them.
        if (a.curve_error.empty())
            curves.push_back(fitted_as_allan_variance(a.curve.stat) ? report::AxisCurve{a.name, scaled(a.fit_curve, u.per_metre), shown_model(a, u)}
                                                                    : report::AxisCurve{a.name, scaled(a.curve, u.per_metre), std::nullopt});
        if (a.psd_error.empty()) psds.push_back({a.name, scaled(a.psd, u.per_metre), shown_model(a, u)});
    }
    if (!o.plot.empty() && !curves.empty()) {
        const std::string what = o.stat == "oadev" ? std::string("Allan deviation") : o.stat;
        report::write_svg(report::allan_deviation_plot(curves, tau0, u.name, what + " of the E, N, U errors: " + file_name(o.solution.input)), o.plot);
        written.allan = true;
    }
    if (!o.psd_plot.empty() && !psds.empty()) {
        report::write_svg(report::psd_plot(psds, tau0, u.name, "PSD of the E, N, U errors: " + file_name(o.solution.input)), o.psd_plot);
        written.psd = true;
    }
    return written;
}

void run_analyze(const AnalyzeOptions& o) {
    if (!(o.ci > 0 && o.ci < 1)) throw invalid_argument("--ci must lie strictly between 0 and 1, got " + std::to_string(o.ci));
    if (o.bootstrap < 0) throw invalid_argument("--bootstrap must be >= 0, got " + std::to_string(o.bootstrap));
    require_check_option(o.check);
    check_taus(o.taus);  // a bad grid fails before the file is read
    const std::optional<Model> start = o.model == "auto" ? std::nullopt : std::optional<Model>(parse_model(o.model));
    require_distinct_files({{"--input", o.solution.input}, {"--ref-file", o.solution.ref_file}},
                           {{"--plot", o.plot}, {"--psd-plot", o.psd_plot}});

    Progress progress("allan analyze");
    progress.update("reading " + o.solution.input);
    const SolutionErrors read = read_solution_errors(o.solution);
    const double tau0 = read.errors.grid.tau0;
    const TauGrid grid = tau_grid(o.taus, tau0);
    guard_all_taus(o.taus, parse_statistic(o.stat), static_cast<std::int64_t>(read.errors.e.size()), [&](const TauGrid& sample, std::int64_t first) {
        statistic_curve(parse_statistic(o.stat), read.errors.e.head(first), tau0, sample, DataKind::rate, IntervalOptions::at(o.ci),
                        gap_options(o.gaps, DataKind::rate));
    });
    std::vector<AxisAnalysis> axes;
    const std::pair<const char*, const Eigen::VectorXd*> series[] = {
        {"E", &read.errors.e}, {"N", &read.errors.n}, {"U", &read.errors.u}};
    for (const auto& [name, values] : series) axes.push_back(analyse_axis(name, *values, tau0, grid, o, start, progress));
    const DisplayUnit u = display_unit(o.unit, read.statistics);
    progress.update("writing the plots");
    const PlotsWritten written = write_plots(o, axes, tau0, u);
    progress.clear();
    if (!o.json) print_notes("analyze", read.notes);
    for (const AxisAnalysis& a : axes) {
        std::cerr << skipped_note("analyze", "axis " + a.name, a.curve);
        warn_of_failures(a);
        if (a.fit_error.empty() && !a.fit.verdict.acceptable)
            std::cerr << "allan analyze: warning: axis " << a.name << ": " << a.fit.verdict.warning << "\n";
    }
    if (!o.plot.empty() && !written.allan) std::cerr << "allan analyze: warning: no axis has an Allan deviation: " << o.plot << " not written\n";
    if (!o.psd_plot.empty() && !written.psd) std::cerr << "allan analyze: warning: no axis has a PSD: " << o.psd_plot << " not written\n";
    if (o.json) {
        std::cout << analysis_json(o, read, axes, written).dump() << "\n";
        return;
    }
    print_accuracy(o, read, axes, u);
    print_allan_table(axes, u, o.ci, o.stat);
    print_model_table(axes, u, o.stat);
    print_psd_notes(axes);
    if (written.allan || written.psd) std::printf("\n");
    if (written.allan) std::printf("Allan plot written to %s\n", o.plot.c_str());
    if (written.psd) std::printf("PSD plot written to %s\n", o.psd_plot.c_str());
}

}  // namespace

void add_analyze_command(CLI::App& app) {
    auto o = std::make_shared<AnalyzeOptions>();
    CLI::App* cmd = app.add_subcommand("analyze", "the whole analysis of a solution file: accuracy, Allan deviation, noise model, PSD, plots");
    add_solution_options(*cmd, o->solution);
    cmd->add_option("--model", o->model, "auto (choose the terms), or a SPEC whose values are starting guesses");
    add_statistic_option(*cmd, o->stat, fittable_statistics(), "the curve shown and " + fit_statistic_help());
    add_tau_options(*cmd, o->taus, "per-decade:10");
    cmd->add_option("--ci", o->ci, "confidence of the Allan intervals, in (0, 1) (default 0.683)");
    cmd->add_option("--bootstrap", o->bootstrap, "parametric bootstrap replicas for the sd (default 100; 0: Gauss-Newton, understated)");
    cmd->add_option("--check", o->check,
                    "predictive check: simulate K series from each axis's model and test the data against their 95 % "
                    "envelope (K >= 20; default 0: no check)");
    cmd->add_option("--seed", o->seed, "seed of the bootstrap and predictive-check series (default 1)");
    cmd->add_option("--unit", o->unit, "unit of the table and plots: auto (mm below 0.5 m std, else m), mm or m; JSON is in m")
        ->check(CLI::IsMember({"auto", "mm", "m"}));
    cmd->add_option("--plot", o->plot, "write the Allan deviation plot (SVG) to this file (never an input, nor --psd-plot's)");
    cmd->add_option("--psd-plot", o->psd_plot, "write the PSD plot (SVG) to this file (never an input, nor --plot's)");
    cmd->add_flag("--json", o->json, "print JSON instead of the tables");
    add_gap_options(*cmd, o->gaps, false);
    cmd->footer("Statistics (--stat, in any case):\n" + statistics_footer(fittable_statistics()) + taus_footer());
    cmd->callback([o] { run_analyze(*o); });
}

}  // namespace allan::cli
