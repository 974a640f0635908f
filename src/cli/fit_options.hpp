#pragma once
// The FitOptions `allan fit` and `allan analyze` fit one series with: the same bootstrap rule, seed, quantum
// and progress line in both commands.

#include "progress.hpp"

#include <allan/curve.hpp>
#include <allan/fit.hpp>

#include <cstdint>
#include <string>

namespace allan::cli {

/// Options for fitting the series `name` of statistic `stat`: tau0 [s] (0 for phase data: continuous model
/// forms), the quantum the series was found rounded to (0: none), `bootstrap` replicas as asked (none for
/// ThêoH, statistic_option.hpp's bootstrap_for), and each replica reported on `progress`.
FitOptions command_fit_options(const std::string& name, Statistic stat, double tau0, double quantum, int bootstrap,
                               std::uint64_t seed, Progress& progress);

}  // namespace allan::cli
