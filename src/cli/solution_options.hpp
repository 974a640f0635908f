#pragma once
// The options that turn a GNSS solution file into its E/N/U error series, shared by `allan errors` and
// `allan analyze`: the file and its format, the reference position, the quality filter.

#include "series_input.hpp"

#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution.hpp>

#include <CLI/CLI.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace allan::cli {

struct SolutionOptions {
    std::string input;
    std::string format = "auto";
    std::string ref;       ///< lat,lon,h [deg,deg,m] or "mean"
    std::string ref_ecef;  ///< x,y,z [m]
    std::string ref_file;  ///< GSI F-format or PBO .pos file
    std::string date;      ///< UTC date YYYY-MM-DD of the first epoch of an NMEA log without RMC/ZDA dates
    std::vector<int> quality;
    WindowOptions window;  ///< --skip, --duration: applied to the epochs before gridding and the mean reference
};

/// Registers --input (required), --format, --ref, --ref-ecef, --ref-file, --quality, --date, --skip and
/// --duration on `cmd`.
void add_solution_options(CLI::App& cmd, SolutionOptions& options);

struct SolutionErrors {
    io::SolutionFile file;
    io::ReferenceChoice::Kind reference = io::ReferenceChoice::Kind::mean;  ///< what the errors are about
    io::ErrorSeries errors;
    io::ErrorStatistics statistics;
    std::optional<WindowReport> window;  ///< when --skip or --duration was given
    std::vector<std::string> notes;      ///< convergence notes (convergence_notes)
};

/// The header lines a command prints about what the reader passed over and decided: `# skipped: 3 comment
/// lines, ...` (when anything was) and one `# note: ...` per SolutionFile::notes; each ends in '\n'.
std::string solution_file_notes(const io::SolutionFile& file);

/// SolutionFile::skip_counts as a JSON-ready map, reason → count.
std::map<std::string, std::int64_t> skip_count_map(const io::SolutionFile& file);

/// Reads the file and forms its errors about the chosen reference (the mean when none is given).
/// Throws allan::error for an unreadable file, a bad reference, more than one reference option, or a
/// window that leaves fewer than 2 epochs. `file` is the whole file; the errors are the window's.
SolutionErrors read_solution_errors(const SolutionOptions& options);

}  // namespace allan::cli
