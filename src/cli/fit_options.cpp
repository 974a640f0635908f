#include "fit_options.hpp"

#include "statistic_option.hpp"

namespace allan::cli {

FitOptions command_fit_options(const std::string& name, Statistic stat, double tau0, double quantum, int bootstrap,
                               std::uint64_t seed, Progress& progress) {
    FitOptions options;
    options.tau0 = tau0;
    options.quantum = quantum;
    options.bootstrap = bootstrap_for(stat, bootstrap);
    options.seed = seed;
    options.on_bootstrap_replica = [name, &progress](int done, int all) {
        progress.update(name + ": bootstrap " + std::to_string(done) + "/" + std::to_string(all));
    };
    return options;
}

}  // namespace allan::cli
