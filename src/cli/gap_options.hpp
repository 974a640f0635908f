#pragma once
// The gap options of the commands that compute Allan curves (dev, fit, analyze): --gaps, --min-valid and
// --fill. The commands default to the tolerant policy for rate data (docs/design.md §2); phase data stay strict
// unless their missing points are filled on the line between their neighbours (--fill linear).

#include <allan/curve.hpp>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace allan::cli {

struct GapChoice {
    std::string policy = "tolerant";  ///< tolerant or strict
    double min_valid = 0.9;
    std::string fill = "none";        ///< none or linear
};

/// Registers --gaps, --min-valid and, for commands that may read phase data, --fill on `cmd`.
void add_gap_options(CLI::App& cmd, GapChoice& choice, bool reads_phase = true);

/// The library's options for data of this kind. Throws allan::invalid_argument for a fraction outside
/// (0, 1], or --fill linear on rate data.
GapOptions gap_options(const GapChoice& choice, DataKind kind);

/// Whether apply_fill changes the samples: --fill linear on phase data.
bool fills(const GapChoice& choice, DataKind kind);

/// Fills the missing points of phase data when --fill linear asks for it; returns how many were filled.
std::int64_t apply_fill(const GapChoice& choice, DataKind kind, Eigen::VectorXd& values);

/// "gaps": {"policy", "min_valid", "filled"} of one curve, for the JSON outputs.
nlohmann::json gaps_json(const Curve& curve, std::int64_t filled);

/// The table's words for the same: "tolerant (min-valid 0.9)", "strict", "+ 12 filled linearly".
std::string gaps_text(const Curve& curve, std::int64_t filled);

}  // namespace allan::cli
