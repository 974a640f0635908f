#pragma once
// --taus and --strict-taus of the commands that compute curves (dev, fit, analyze): the grid in cluster
// sizes m or in seconds, and the listed m a statistic cannot use for a series, skipped with a note (the
// default) or refused (--strict-taus).

#include <allan/curve.hpp>
#include <allan/tau_grid.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace allan::cli {

struct TauChoice {
    std::string text;     ///< --taus as given
    bool strict = false;  ///< --strict-taus: a listed m without a term is an error
    bool force = false;   ///< --force: run --taus all however long it would take
};

/// The most seconds --taus all may take without --force.
inline constexpr double all_taus_limit_s = 60.0;

/// The --taus help line: the grids and the list forms, m or seconds.
std::string taus_help(const std::string& default_text);

/// The footer lines on the grids (what `all` means and costs, lists in seconds, skipping), for --help.
std::string taus_footer();

/// Registers --taus (default `default_text`) and --strict-taus on `cmd`.
void add_tau_options(CLI::App& cmd, TauChoice& choice, const std::string& default_text);

/// Throws allan::invalid_argument ("--taus ...") for a text that no tau0 makes valid: checked before any
/// input is read.
void check_taus(const TauChoice& choice);

/// The grid for a series at sample interval tau0 [s]; a list skips the m a statistic cannot use unless
/// --strict-taus.
TauGrid tau_grid(const TauChoice& choice, double tau0);

/// Computes the statistic of the command's series on a grid, from its first `samples` samples only.
using AllTausRun = std::function<void(const TauGrid& grid, std::int64_t samples)>;

/// --taus all on `samples` samples of `stat`: estimates the seconds it would take from timed runs of the whole
/// grid on the first samples (`run`) and how the time grows with them, and throws allan::invalid_argument,
/// saying how long, when that exceeds all_taus_limit_s and --force was not given. Does nothing for other grids
/// or when the whole curve is cheap.
void guard_all_taus(const TauChoice& choice, Statistic stat, std::int64_t samples, const AllTausRun& run);

/// The cluster sizes of a list as written (order kept, duplicates kept), e.g. for per-τ values; empty when
/// --taus is a rule (octave, decade, all, per-decade:K).
std::vector<std::int64_t> listed_cluster_sizes(const TauChoice& choice, double tau0);

/// The one-line stderr note on a curve's skipped m, e.g. "allan dev: note: column 1: m = 600, 1000 skipped
/// (oadev has no point there for 1001 phase samples; --strict-taus refuses them)\n"; "" when none was skipped.
std::string skipped_note(const std::string& command, const std::string& series, const Curve& curve);

/// The skipped m as [{"m": 600, "tau": 600.0}], τ = m·τ0 as the list asked for it.
nlohmann::json skipped_json(const Curve& curve);

}  // namespace allan::cli
