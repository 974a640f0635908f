// MTIE and TIE rms (time_error.hpp) on the decade grid of 1e6 phase points (the goal for MTIE:
// 0.2 s or less); MTIE costs O(N) per m whatever m (sliding extremes), so the figure is about 20 passes.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/time_error_benchmark

#include <allan/time_error.hpp>

#include <benchmark/benchmark.h>

#include <random>

namespace {

// A random walk (white FM phase) of n points.
Eigen::VectorXd random_walk(Eigen::Index n) {
    std::mt19937_64 bits(42);
    Eigen::VectorXd x(n);
    double acc = 0;
    for (Eigen::Index i = 0; i < n; ++i) x(i) = acc += static_cast<double>(bits() >> 11) * 0x1.0p-53 - 0.5;
    return x;
}

template <class Kernel>
void run(benchmark::State& state, Kernel kernel) {
    const Eigen::VectorXd x = random_walk(state.range(0));
    std::int64_t terms = 0;
    for (auto _ : state) {
        const allan::Curve c = kernel(x);
        benchmark::DoNotOptimize(c.points.data());
        for (const auto& p : c) terms += p.n;
    }
    state.counters["windows/s"] = benchmark::Counter(static_cast<double>(terms), benchmark::Counter::kIsRate);
    state.SetItemsProcessed(state.iterations() * x.size());
}

void BM_MtieDecade(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) { return allan::mtie(x, 1.0, allan::TauGrid::decade(), allan::DataKind::phase); });
}

void BM_TieRmsDecade(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) { return allan::tie_rms(x, 1.0, allan::TauGrid::decade(), allan::DataKind::phase); });
}

}  // namespace

BENCHMARK(BM_MtieDecade)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TieRmsDecade)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
