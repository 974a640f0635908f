// OADEV plus the automatic fit of one day at 1 Hz (the paper's up-axis model): the goal is 0.5 s or less.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/fit_benchmark
// The bootstrap's thread scaling: build/bench/benchmarks/fit_benchmark --benchmark_filter=Bootstrap

#include <allan/fit.hpp>
#include <allan/model_spec.hpp>
#include <allan/parallel.hpp>
#include <allan/variance.hpp>

#include <benchmark/benchmark.h>

namespace {

// OADEV (per-decade:10, with intervals) and fit_auto of `samples` samples at 1 Hz simulated from `spec`.
void oadev_and_auto_fit(benchmark::State& state, const char* spec, std::int64_t samples) {
    const Eigen::VectorXd y = allan::simulate(allan::parse_model(spec), 1.0, samples, 3);
    allan::FitOptions options;
    options.tau0 = 1.0;
    for (auto _ : state) {
        const allan::Curve c = allan::overlapping_avar(y, 1.0, allan::TauGrid::per_decade(10));
        const allan::FitResult r = allan::fit_auto(c, options);
        benchmark::DoNotOptimize(r.cost);
    }
}

void BM_OadevAndAutoFitOfOneDay(benchmark::State& state) {
    oadev_and_auto_fit(state, "white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)", 86400);
}

// A Selective-Availability-like case: gm2(30 m, 0.012 rad/s) + white 0.3 m, 22 000 s at 1 Hz; the curve
// rises faster than +1/2, so the automatic fit also tries the second-order GM.
void BM_OadevAndAutoFitSecondOrderGaussMarkov(benchmark::State& state) {
    oadev_and_auto_fit(state, "gm2(sigma=30, w0=0.012) + white(N=0.3)", 22000);
}

// fit() with 20 bootstrap replicas of 1e6 samples (analyze's 1e6-epoch axis, white + GM + rw) on state.range(0)
// threads: items/s = replicas/s. A replica is a simulation, the OADEV at the fitted m without intervals, and a fit.
void BM_BootstrapReplicasOfAMillionSamples(benchmark::State& state) {
    const allan::Model model = allan::parse_model("white(N=8e-3) + gm(tc=600, sigma=2e-2) + rw(K=2e-5)");
    const Eigen::VectorXd y = allan::simulate(model, 1.0, 1000000, 5);
    const allan::Curve c = allan::overlapping_avar(y, 1.0, allan::TauGrid::per_decade(10));
    allan::FitOptions options;
    options.tau0 = 1.0;
    options.bootstrap = 20;
    const allan::ScopedThreads threads(static_cast<unsigned>(state.range(0)));
    for (auto _ : state) {
        const allan::FitResult r = allan::fit(c, model, options);
        benchmark::DoNotOptimize(r.parameters.front().sd);
    }
    state.SetItemsProcessed(state.iterations() * options.bootstrap);
}

}  // namespace

BENCHMARK(BM_BootstrapReplicasOfAMillionSamples)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OadevAndAutoFitOfOneDay)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OadevAndAutoFitSecondOrderGaussMarkov)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
