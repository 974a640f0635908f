// Niu et al. (2013), introduction: a GNSS/INS filter that takes the GNSS errors as white noise gets a covariance that
// is too optimistic; one that carries the correlated terms the Allan analysis identified stays consistent.
// A static 1-D position filter is fed with up-axis errors simulated from the paper's Table 3 model (1 Hz,
// one hour per run); filter A takes them as white (R from the Allan curve at τ = 1 s), filter B appends the
// model's Gauss–Markov states from allan::to_state_space. Printed: each filter's average NEES over the runs
// at several epochs beside the 95% band of a consistent filter.
//   kalman_consistency [RUNS [SEED]]

#include "kalman_consistency.hpp"

#include <allan/model_spec.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
    try {
        allan::example::ConsistencyOptions options;
        if (argc > 1) options.runs = std::stoi(argv[1]);
        if (argc > 2) options.seed = std::stoull(argv[2]);
        const allan::Model up = allan::example::paper_table3_up();
        const allan::example::ConsistencyReport r = allan::example::nees_monte_carlo(up, options);
        std::printf("# errors: %s [m], dt %g s, %lld epochs, %d runs, prior sd %g m\n", allan::to_string(up).c_str(),
                    options.dt, static_cast<long long>(options.epochs), r.runs, options.prior_sd);
        std::printf("# filter A: position only, R = %.3e m^2 (sigma %.2f mm, read off the Allan curve at %g s)\n", r.white_R,
                    1e3 * std::sqrt(r.white_R), options.read_off_tau);
        std::printf("# filter B: position + %lld model states (allan::to_state_space)\n",
                    static_cast<long long>(r.augmented_states - 1));
        std::printf("# a consistent filter's average NEES lies in [%.3f, %.3f] with 95%% probability\n", r.band_lo, r.band_hi);
        std::printf("#   (each epoch on its own; epochs of one run are correlated, and 1 in 20 falls outside by chance)\n");
        std::printf("%8s %12s %10s %10s %10s %10s %10s %8s\n", "epoch", "NEES A", "sd A [mm]", "rms A", "NEES B", "sd B [mm]",
                    "rms B", "B band");
        for (const auto& p : r.points)
            std::printf("%8lld %12.1f %10.3f %10.3f %10.3f %10.3f %10.3f %8s\n", static_cast<long long>(p.epoch), p.white,
                        1e3 * p.white_sd, 1e3 * p.white_actual_rms, p.augmented, 1e3 * p.augmented_sd, 1e3 * p.actual_rms,
                        p.augmented >= r.band_lo && p.augmented <= r.band_hi ? "in" : "outside");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kalman_consistency: %s\n", e.what());
        return 1;
    }
    return 0;
}
