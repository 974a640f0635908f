#pragma once
// The options that turn a GNSS solution file into its E/N/U error series, shared by `allan errors` and
// `allan analyze`: the file and its format, the reference position, the quality filter.

#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace allan::cli {

struct SolutionOptions {
    std::string input;
    std::string format = "auto";
    std::string ref;       ///< lat,lon,h [deg,deg,m] or "mean"
    std::string ref_ecef;  ///< x,y,z [m]
    std::string ref_file;  ///< GSI F-format or PBO .pos file
    std::vector<int> quality;
};

/// Registers --input (required), --format, --ref, --ref-ecef, --ref-file and --quality on `cmd`.
void add_solution_options(CLI::App& cmd, SolutionOptions& options);

struct SolutionErrors {
    io::SolutionFile file;
    io::ErrorSeries errors;
    io::ErrorStatistics statistics;
};

/// Reads the file and forms its errors about the chosen reference (the mean when none is given).
/// Throws allan::error for an unreadable file, a bad reference, or more than one reference option.
SolutionErrors read_solution_errors(const SolutionOptions& options);

}  // namespace allan::cli
