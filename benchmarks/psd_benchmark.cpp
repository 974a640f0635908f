// Welch PSD with frequency averaging, and one axis of `allan analyze` (OADEV with intervals, automatic
// fit with bootstrap sd, PSD) on one day at 1 Hz of the paper's up-axis model.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/psd_benchmark

#include <allan/fit.hpp>
#include <allan/model_spec.hpp>
#include <allan/psd.hpp>
#include <allan/simulate.hpp>
#include <allan/variance.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>

namespace {

const allan::Model& paper_up_axis() {
    static const allan::Model up = allan::parse_model("white(N=3.9e-3) + gm(tc=175.4, sigma=9.1e-3) + gm(tc=1240, sigma=9.3e-3)");
    return up;
}

void BM_WelchPsd(benchmark::State& state) {
    const auto n = static_cast<std::int64_t>(state.range(0));
    const Eigen::VectorXd y = allan::simulate(paper_up_axis(), 1.0, n, 5);
    for (auto _ : state) {
        const allan::Psd p = allan::welch_psd(y, 1.0);
        benchmark::DoNotOptimize(p.points.data());
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_AnalysisOfOneDayAxis(benchmark::State& state) {
    const Eigen::VectorXd y = allan::simulate(paper_up_axis(), 1.0, 86400, 3);
    allan::FitOptions options;
    options.tau0 = 1.0;
    options.bootstrap = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const allan::Curve c = allan::overlapping_avar(y, 1.0, allan::TauGrid::per_decade(10));
        const allan::FitResult r = allan::fit_auto(c, options);
        const allan::Psd p = allan::welch_psd(y, 1.0);
        benchmark::DoNotOptimize(r.cost);
        benchmark::DoNotOptimize(p.points.data());
    }
}

}  // namespace

BENCHMARK(BM_WelchPsd)->Arg(86400)->Arg(1 << 20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalysisOfOneDayAxis)->Arg(0)->Arg(100)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
