// From a static receiver's solution file to a Kalman filter's noise states, in the library's own calls
// (the README's "Using the library" shows this body): errors → Allan curve with intervals → model → states.
// Usage: solution_to_filter [SOLUTION]   (default: the bundled MADOCA SPP hour)

#include <allan/allan.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) try {
    const std::string path = argc > 1 ? argv[1] : ALLAN_EXAMPLE_SOLUTION;
    // A solution file → E/N/U errors [m] about the mean position, on a uniform grid (NaN in gaps).
    const allan::io::ErrorSeries e = allan::io::gnss_errors(allan::io::read_solution(path), allan::io::ReferenceChoice::mean());
    const double tau0 = e.grid.tau0;  // [s]
    // Overlapping Allan variance with noise type, EDF and 68.3 % chi-square interval at every τ.
    const allan::Curve c = allan::overlapping_avar(e.u, tau0, allan::TauGrid::per_decade(10));
    for (const allan::CurvePoint& p : c) std::printf("%8.0f s  %.4g m  [%.4g, %.4g]\n", p.tau, p.dev(), p.ci_lo, p.ci_hi);
    // The noise model: chosen automatically (or allan::fit(c, start, options)), with bootstrap sd.
    allan::FitOptions options;
    options.tau0 = tau0;
    options.bootstrap = 100;
    const allan::FitResult fit = allan::fit_auto(c, options);
    for (const allan::FittedParameter& q : fit.parameters) std::printf("%s %s = %.4g ± %.2g\n", q.term.c_str(), q.name.c_str(), q.value, q.sd);
    // The checks by simulation and by PSD, then the filter's states at step dt: Φ, Qd, P0, H, R.
    const Eigen::VectorXd simulated = allan::simulate(fit.model, tau0, e.u.size(), /*seed*/ 1);
    const allan::Psd psd = allan::welch_psd(e.u, tau0);
    const allan::StateSpaceModel states = allan::to_state_space(fit.model, /*dt [s]*/ 1.0);
    std::printf("%zu PSD points, %lld simulated samples; %lld filter states, R = %.3g m^2\n", psd.points.size(),
                static_cast<long long>(simulated.size()), static_cast<long long>(states.size()), states.R);
    // allan::avar_of_state_space(states, m) is the Allan variance of what that filter model predicts.
    return 0;
} catch (const std::exception& error) {
    std::fprintf(stderr, "solution_to_filter: %s\n", error.what());
    return 1;
}
