// Thêo1, ThêoBR and ThêoH (theo.hpp): the octave grid at N = 1e5, whose goal is 1 s or less, on the
// four power-law phase noises, whose red types need the direct sum at their small m.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/theo_benchmark

#include <allan/simulate.hpp>
#include <allan/theo.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>

namespace {

// Phase data of one power-law type: 0 white PM, 1 white FM, 2 flicker FM, 3 random-walk FM.
Eigen::VectorXd phase(int type, Eigen::Index n) {
    std::mt19937_64 bits(42);
    auto uniform = [&bits] { return (static_cast<double>(bits() >> 11) + 0.5) * 0x1.0p-53; };
    Eigen::VectorXd w(n);
    for (Eigen::Index i = 0; i < n; ++i) w(i) = std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
    if (type == 0) return w;
    Eigen::VectorXd y = type == 2 ? allan::simulate(allan::FlickerNoise::from_coefficient(1.0), 1.0, n, 7) : w;
    if (type == 3)
        for (Eigen::Index i = 1; i < n; ++i) y(i) += y(i - 1);
    Eigen::VectorXd x(n);
    x(0) = 0;
    for (Eigen::Index i = 1; i < n; ++i) x(i) = x(i - 1) + y(i - 1);
    return x;
}

const char* kNames[] = {"white PM", "white FM", "flicker FM", "random-walk FM"};

template <class Kernel>
void run(benchmark::State& state, Kernel kernel, Eigen::Index n, int type) {
    const Eigen::VectorXd x = phase(type, n);
    std::int64_t terms = 0;
    for (auto _ : state) {
        const allan::Curve c = kernel(x);
        benchmark::DoNotOptimize(c.points.data());
        for (const auto& p : c) terms += p.n;
    }
    state.SetLabel(kNames[type]);
    state.counters["terms/s"] = benchmark::Counter(static_cast<double>(terms), benchmark::Counter::kIsRate);
    state.SetItemsProcessed(state.iterations() * x.size());
}

// The kernel alone: no noise identification, no bias factor, no intervals.
void BM_Theo1Octave(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) {
        return allan::theo1(x, 1.0, allan::TauGrid::octave(), allan::DataKind::phase, allan::IntervalOptions::none(),
                            allan::GapOptions::strict(), allan::BiasCorrection::none);
    }, 100000, static_cast<int>(state.range(0)));
}

// The default call: α at every m, Stable32's bias factor and a 68.3 % interval.
void BM_Theo1OctaveDefault(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) { return allan::theo1(x, 1.0, allan::TauGrid::octave(), allan::DataKind::phase); },
        100000, static_cast<int>(state.range(0)));
}

// ThêoH (its ThêoBR ratio needs Thêo1 at every fourth m up to 2N/3): N = 3601 (one hour at 1 Hz) … 3e4.
void BM_TheoHOctave(benchmark::State& state) {
    run(state, [](const Eigen::VectorXd& x) { return allan::theoh(x, 1.0, allan::TauGrid::octave(), allan::DataKind::phase); },
        state.range(0), static_cast<int>(state.range(1)));
}

}  // namespace

BENCHMARK(BM_Theo1Octave)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Theo1OctaveDefault)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TheoHOctave)->ArgsProduct({{3601, 10001, 30001}, {1, 2}})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
