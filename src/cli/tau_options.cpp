#include "tau_options.hpp"
#include "duration_text.hpp"

#include <allan/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace allan::cli {

std::string taus_help(const std::string& default_text) {
    return "octave, decade, all, per-decade:K, cluster sizes m1,m2,... or times in seconds 10s,100s,1e4s "
           "(default " + default_text + "; see below)";
}

std::string taus_footer() {
    return "Tau grids (--taus; tau = m*tau0):\n"
           "  octave         m = 1, 2, 4, 8, ...\n"
           "  decade         m = 1, 2, 4, 10, 20, 40, 100, ... (Stable32's spacing)\n"
           "  all            every m from 1 to the largest the statistic allows (about N/2 for oadev, N/3 for\n"
           "                 mdev and hdev): N/2 points of O(N) each, O(N^2) in all - 0.3 s for 10^5 samples of\n"
           "                 oadev, 15 s for 10^6 (2 cores); mtotdev, ttotdev and htotdev cost O(N*m) per m, O(N^3)\n"
           "                 in all - 40 s for 10^4 samples. The time is estimated first, from timed runs on the\n"
           "                 first samples, and a run of more than a minute is refused unless --force\n"
           "  per-decade:K   K log-spaced m per decade\n"
           "  1,10,100       these cluster sizes m\n"
           "  10s,100s,1e4s  these cluster times in seconds, each a whole multiple of tau0 (m = tau/tau0;\n"
           "                 a list is all in seconds or all in m)\n"
           "  A listed m the statistic cannot use for the series (too large, or every term in a gap) is\n"
           "  skipped with a note on stderr and in the JSON (skipped_taus); --strict-taus makes it an error.\n";
}

void add_tau_options(CLI::App& cmd, TauChoice& choice, const std::string& default_text) {
    choice.text = default_text;
    cmd.add_option("--taus", choice.text, taus_help(default_text));
    cmd.add_flag("--strict-taus", choice.strict, "a listed m (or tau) that the statistic cannot use is an error, not skipped");
    cmd.add_flag("--force", choice.force, "run --taus all even when it is estimated to take more than a minute");
}

void check_taus(const TauChoice& choice) {
    try {
        TauGrid::check(choice.text);
    } catch (const invalid_argument& e) {
        throw invalid_argument(std::string("--taus: ") + e.what());
    }
}

TauGrid tau_grid(const TauChoice& choice, double tau0) {
    try {
        return TauGrid::parse(choice.text, tau0).skip_out_of_range(!choice.strict);
    } catch (const invalid_argument& e) {
        throw invalid_argument(std::string("--taus: ") + e.what());
    }
}

namespace {

// How the work of one m grows: n/m terms (non-overlapping), n (overlapping), n·m (windowed totals, Thêo1).
enum class Growth { inverse, constant, linear };

Growth growth_of(Statistic stat) {
    switch (stat) {
        case Statistic::adev:
        case Statistic::hdev: return Growth::inverse;
        case Statistic::mtotdev:
        case Statistic::ttotdev:
        case Statistic::htotdev:
        case Statistic::theo1:
        case Statistic::theoh: return Growth::linear;
        default: return Growth::constant;
    }
}

// Σ over m = first … last of the work of one m, in units of n.
double work(Growth g, double first, double last) {
    if (last < first) return 0;
    switch (g) {
        case Growth::inverse: return std::log((last + 0.5) / (first - 0.5));  // Σ 1/m
        case Growth::linear: return (first + last) * (last - first + 1) / 2;
        default: return last - first + 1;
    }
}

}  // namespace

void guard_all_taus(const TauChoice& choice, Statistic stat, std::int64_t samples, const AllTausRun& run) {
    if (choice.force || choice.text != "all") return;  // TauGrid::parse takes exactly "all" for the grid
    std::int64_t largest = largest_cluster_size(stat, samples + 1);
    if (largest <= 0) largest = samples / 2;  // Thêo1, MTIE, TIE rms: about half the record
    const Growth g = growth_of(stat);
    const double n = static_cast<double>(samples);
    if (n * work(g, 1, static_cast<double>(largest)) < 2e8) return;  // well under a second on any machine this runs on
    // The same grid, every m, timed on the first `part` samples with this machine's threads, `part` doubled from
    // 1024 until the estimate is plain or a run takes a quarter of a second; the time grows with the samples as
    // N^p, p from the last doubling within [model, model + 1] (the model: 1, 2 or 3 for n/m, n or n·m terms per
    // m; below it the fixed costs of a short prefix speak, above it the cache as the series outgrows it). A
    // sample of m on the whole series instead misses what the all-τ kernel shares among neighbouring m, and
    // overstated the cost up to 40-fold.
    const double model = g == Growth::inverse ? 1.0 : g == Growth::constant ? 2.0 : 3.0;
    auto seconds_on = [&run](std::int64_t part) {
        double best = 0;
        for (int repeat = 0; repeat < 2; ++repeat) {  // the faster of two: the first also pays for fresh pages
            const auto start = std::chrono::steady_clock::now();
            run(TauGrid::all(), part);
            const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            best = repeat == 0 ? t : std::min(best, t);
        }
        return best;
    };
    std::int64_t part = std::min<std::int64_t>(samples, 1024), previous_part = 0;
    double previous = 0, estimate = 0;
    for (;; previous_part = part, part = std::min(samples, 2 * part)) {
        double t = 0;
        try {
            t = seconds_on(part);
        } catch (const invalid_argument&) {
            if (part == samples) throw;  // the data's own error
            previous = 0;
            continue;  // the first samples alone have no curve (a gap, too few): more of them
        }
        if (part == samples) return;  // done in a few seconds at most: the real run goes ahead
        double p = model;
        if (previous > 0 && t > previous)
            p = std::clamp(std::log(t / previous) / std::log(static_cast<double>(part) / static_cast<double>(previous_part)),
                           model, model + 1.0);
        estimate = t * std::pow(n / static_cast<double>(part), p);
        previous = t;
        // A short prefix overstates the time (its fixed costs weigh more, up to 30-fold at 1024 samples), so it
        // may let a run go at once; a refusal waits for a quarter-second run.
        if (estimate <= all_taus_limit_s / 4) return;
        if (t >= 0.25) break;
    }
    if (estimate <= all_taus_limit_s) return;
    throw invalid_argument("--taus all: every m from 1 to " + std::to_string(largest) + " of " + to_string(stat) + " for " +
                           std::to_string(samples) + " samples would take about " + duration_text(estimate) +
                           " here (estimated from timed runs on its first " + std::to_string(part) +
                           " samples); refused above a minute: choose octave, decade or per-decade:K, or add --force");
}

std::vector<std::int64_t> listed_cluster_sizes(const TauChoice& choice, double tau0) {
    if (!tau_grid(choice, tau0).is_explicit()) return {};
    return TauGrid::parse_list(choice.text, tau0);
}

std::string skipped_note(const std::string& command, const std::string& series, const Curve& curve) {
    if (curve.skipped.empty()) return "";
    std::string ms;
    for (std::size_t k = 0; k < curve.skipped.size(); ++k) ms += (k ? ", " : "") + std::to_string(curve.skipped[k]);
    return "allan " + command + ": note: " + series + ": m = " + ms + " skipped (" + to_string(curve.stat) + " has no point there for " +
           std::to_string(curve.samples) + " " + to_string(curve.kind) + " samples; --strict-taus refuses them)\n";
}

nlohmann::json skipped_json(const Curve& curve) {
    nlohmann::json out = nlohmann::json::array();
    for (std::int64_t m : curve.skipped) out.push_back({{"m", m}, {"tau", static_cast<double>(m) * curve.tau0}});
    return out;
}

}  // namespace allan::cli
