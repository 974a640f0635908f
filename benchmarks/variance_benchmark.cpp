// Throughput of the statistics at octave m, reported as terms summed per second.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/variance_benchmark

#include <allan/deviation.hpp>
#include <allan/noise_id.hpp>
#include <allan/parallel.hpp>
#include <allan/simd.hpp>
#include <allan/variance.hpp>

#include "white_samples.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

Eigen::VectorXd white(Eigen::Index n) { return allan::bench::white_samples(n); }

template <class Kernel>
void run(benchmark::State& state, Kernel kernel, Eigen::Index length = 0) {
    const Eigen::VectorXd y = white(length > 0 ? length : state.range(0));
    std::int64_t terms = 0;
    for (auto _ : state) {
        const allan::Curve c = kernel(y);
        benchmark::DoNotOptimize(c.points.data());
        for (const auto& p : c) terms += p.n;
    }
    state.counters["terms/s"] = benchmark::Counter(static_cast<double>(terms), benchmark::Counter::kIsRate);
    state.SetItemsProcessed(state.iterations() * y.size());
}

// The kernels alone (no noise identification or intervals), as the speed goal is stated: at least 10× a
// vectorised numpy implementation of the same method, about 0.15 s or less at N = 1e7.
const allan::IntervalOptions kNone = allan::IntervalOptions::none();

void BM_OverlappingAvarOctave(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& y) {
        return allan::overlapping_avar(y, 1.0, allan::TauGrid::octave(), allan::DataKind::rate, kNone);
    });
}

void BM_OverlappingAvarOctavePhase(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) {
        return allan::overlapping_avar(x, 1.0, allan::TauGrid::octave(), allan::DataKind::phase, kNone);
    });
}

void BM_AvarOctave(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& y) {
        return allan::avar(y, 1.0, allan::TauGrid::octave(), allan::DataKind::rate, kNone);
    });
}

// The default call: α identified and a 68.3 % interval at every m.
void BM_OverlappingAvarOctaveWithIntervals(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& y) { return allan::overlapping_avar(y, 1.0, allan::TauGrid::octave()); });
}

// The default call at 1 and 2 threads (range 1), intervals on: the noise identification's share is
// this minus BM_OverlappingAvarOctave at the same thread count.
void BM_OverlappingAvarOctaveWithIntervalsThreads(benchmark::State& state) {
    const allan::ScopedThreads threads(static_cast<unsigned>(state.range(1)));
    run(state, [](const Eigen::VectorXd& y) { return allan::overlapping_avar(y, 1.0, allan::TauGrid::octave()); });
}

// Every m (--taus all) of 1e5 samples, with (range 0 = 1) and without intervals.
void BM_OverlappingAvarAllTaus(benchmark::State& state) {
    const allan::IntervalOptions intervals = state.range(0) ? allan::IntervalOptions{} : kNone;
    run(state, [&](const Eigen::VectorXd& y) { return allan::overlapping_avar(y, 1.0, allan::TauGrid::all(), allan::DataKind::rate, intervals); },
        100000);
}

// White PM (the white samples as phase data): every B1 point of an all-τ grid points to PM, so R(n) runs at
// every one and cannot stop early; intervals on (range 0 = 1) and off.
void BM_OverlappingAvarAllTausPhase(benchmark::State& state) {
    const allan::IntervalOptions intervals = state.range(0) ? allan::IntervalOptions{} : kNone;
    run(state, [&](const Eigen::VectorXd& x) { return allan::overlapping_avar(x, 1.0, allan::TauGrid::all(), allan::DataKind::phase, intervals); },
        100000);
}

// The default call on white PM phase data, octave grid: its share over BM_OverlappingAvarOctavePhase is the
// noise identification's (R(n) at the two B1 rungs of 1e7 points, with no early stop).
void BM_OverlappingAvarOctavePhaseWithIntervals(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) { return allan::overlapping_avar(x, 1.0, allan::TauGrid::octave(), allan::DataKind::phase); });
}

// The default call without intervals on one SIMD path (range 1: portable, avx2, avx512) and thread count
// (range 2): the dispatch and the thread scaling. A path the machine lacks is reported as skipped.
void BM_OverlappingAvarOctavePath(benchmark::State& state) {
    const auto path = static_cast<allan::SimdPath>(state.range(1));
    const std::vector<allan::SimdPath> paths = allan::available_simd_paths();
    if (std::find(paths.begin(), paths.end(), path) == paths.end()) {
        state.SkipWithError((std::string(allan::to_string(path)) + " is not available on this machine").c_str());
        return;
    }
    const allan::ScopedSimdPath scoped_path(path);
    const allan::ScopedThreads scoped_threads(static_cast<unsigned>(state.range(2)));
    state.SetLabel(std::string(allan::to_string(path)) + ", " + std::to_string(state.range(2)) + " thread(s)");
    run(state, [](const Eigen::VectorXd& y) {
        return allan::overlapping_avar(y, 1.0, allan::TauGrid::octave(), allan::DataKind::rate, kNone);
    });
}

// The one-pass floor: Σ(x[i+2] − 2x[i+1] + x[i])² once over the phase of N samples, one thread, on the
// chosen path (ALLAN_SIMD): what a single m costs when the three streams are adjacent. Bytes/s = 8·N/time.
void BM_OnePassFloor(benchmark::State& state) {
    const Eigen::VectorXd y = white(state.range(0));
    const auto s = allan::detail::make_phase_series<double>(y, 1.0, allan::DataKind::rate);
    for (auto _ : state) benchmark::DoNotOptimize(allan::detail::squared_differences(s.x.data(), 1, s.points() - 2, 2));
    state.SetLabel(allan::to_string(allan::simd_path()));
    state.SetBytesProcessed(state.iterations() * s.points() * static_cast<std::int64_t>(sizeof(double)));
}

// Every statistic at N = 1e6, octave grid, kernel alone (range 0) and with intervals (range 1).
void BM_StatisticOctave(benchmark::State& state) {
    const auto stat = static_cast<allan::Statistic>(state.range(0));
    const allan::IntervalOptions intervals = state.range(1) ? allan::IntervalOptions() : kNone;
    state.SetLabel(std::string(allan::to_string(stat)) + (state.range(1) ? " +intervals" : ""));
    run(state, [&](const Eigen::VectorXd& y) {
        return allan::statistic_curve(stat, y, 1.0, allan::TauGrid::octave(), allan::DataKind::rate, intervals);
    }, 1000000);
}

// The R(n) verdicts of an all-τ grid of 1e5 white FM samples (the ~12 000 m whose B1 ratio points to PM), one
// thread: by the scans alone (range 0) and with the block lower bound first, its construction included (range 1).
void BM_RnVerdictsAllTaus(benchmark::State& state) {
    const Eigen::VectorXd y = white(100000);
    const auto s = allan::detail::make_phase_series<double>(y, 1.0, allan::DataKind::rate);
    allan::detail::NoiseIdContext<double> context(s);
    std::vector<std::pair<std::int64_t, allan::detail::TermSum<double>>> pm;
    for (std::int64_t m = 1; m <= (s.points() - 1) / allan::detail::b1_min_clusters; ++m) {
        if (allan::detail::decimated_values(s, m) >= allan::detail::lag1_min_points) continue;
        allan::detail::TermSum<double> adev;
        if (allan::detail::b1_mu(context, m, true, adev) == -2) pm.emplace_back(m, adev);
    }
    const double max_abs_x = Eigen::Map<const Eigen::ArrayXd>(s.x.data(), s.points()).abs().maxCoeff();
    for (auto _ : state) {
        std::unique_ptr<allan::detail::ModifiedSumLowerBound> lower;
        if (state.range(0)) lower = std::make_unique<allan::detail::ModifiedSumLowerBound>(s);
        int white_fm = 0;
        for (const auto& [m, adev] : pm) white_fm += allan::detail::rn_alpha_fast(s, m, adev, max_abs_x, lower.get()) == 0;
        benchmark::DoNotOptimize(white_fm);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pm.size()));
}

}  // namespace

BENCHMARK(BM_RnVerdictsAllTaus)->Arg(0)->Arg(1)->ArgNames({"bound"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarOctave)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarOctavePhase)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AvarOctave)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarOctaveWithIntervals)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarOctavePath)
    ->ArgsProduct({{100000, 1000000, 10000000}, {0, 1, 2}, {1, 2}})
    ->ArgNames({"n", "path", "threads"})
    ->UseRealTime()  // the main thread's CPU time misses the helpers' work
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarOctaveWithIntervalsThreads)
    ->ArgsProduct({{100000, 1000000, 10000000}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarAllTaus)->Arg(0)->Arg(1)->ArgNames({"intervals"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarAllTausPhase)->Arg(0)->Arg(1)->ArgNames({"intervals"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OverlappingAvarOctavePhaseWithIntervals)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OnePassFloor)->RangeMultiplier(10)->Range(100000, 10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StatisticOctave)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6}, {0, 1}})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
