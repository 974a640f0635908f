// Streaming Allan variance (online_allan.hpp): samples pushed per second at the default exact limit
// M = 4096 on the octave grid (intervals on; curve() once at the end), its block kernels
// (detail/online_kernels.hpp) on the SIMD path simd.hpp picks (ALLAN_SIMD=portable for the baseline), and
// `allan dev --stream` end to end on a 3e7-sample .f64 file (wall time of the command, as a user runs it).
// Reproduce: cmake -B build/bench -DALLAN_BUILD_BENCHMARKS=ON && cmake --build build/bench --target online_benchmark
//            && build/bench/benchmarks/online_benchmark

#include <allan/detail/online_kernels.hpp>
#include <allan/detail/term_sums.hpp>
#include <allan/online_allan.hpp>

#include "white_samples.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <unistd.h>

namespace {

Eigen::VectorXd white(Eigen::Index n) { return allan::bench::white_samples(n); }

// Pushes in blocks of state.range(1) samples, as a reader would.
void BM_OnlinePush(benchmark::State& state) {
    const Eigen::VectorXd y = white(state.range(0));
    const auto block = static_cast<std::size_t>(state.range(1));
    for (auto _ : state) {
        allan::OnlineAllan online(1.0);
        for (std::size_t k = 0; k < static_cast<std::size_t>(y.size()); k += block)
            online.push(y.data() + k, std::min(block, static_cast<std::size_t>(y.size()) - k));
        const allan::Curve c = online.curve();
        benchmark::DoNotOptimize(c.points.data());
    }
    state.SetItemsProcessed(state.iterations() * y.size());
}
BENCHMARK(BM_OnlinePush)->Args({1 << 24, 1 << 17})->Args({1 << 24, 1})->Unit(benchmark::kMillisecond);

// The block kernels behind it, on one level-0 block (16384 terms after a history of 2M = 8192 points), in
// samples per second: the 13 octave sizes m = 1 … 4096 as two chains (7 and 6 sizes, one pass each)
// against the one-m-at-a-time kernel of the in-memory path (13 passes); and the fused lag-1 sums.
void BM_OctaveTermsChained(benchmark::State& state) {
    const Eigen::VectorXd x = white(8192 + 16384);
    double sums[allan::detail::max_chain];
    for (auto _ : state) {
        allan::detail::chain_squared_differences(x.data() + 8192, 1, 7, 16384, sums);
        benchmark::DoNotOptimize(sums[0]);
        allan::detail::chain_squared_differences(x.data() + 8192, 128, 6, 16384, sums);
        benchmark::DoNotOptimize(sums[0]);
    }
    state.SetItemsProcessed(state.iterations() * 16384);
}
BENCHMARK(BM_OctaveTermsChained);

void BM_OctaveTermsOneByOne(benchmark::State& state) {
    const Eigen::VectorXd x = white(8192 + 16384);
    for (auto _ : state)
        for (std::int64_t m = 1; m <= 4096; m *= 2)
            benchmark::DoNotOptimize(allan::detail::squared_differences(x.data() + 8192 - 2 * m, m, 16384, 2));
    state.SetItemsProcessed(state.iterations() * 16384);
}
BENCHMARK(BM_OctaveTermsOneByOne);

void BM_Lag1BlockSums(benchmark::State& state) {
    const Eigen::VectorXd u = white(16384);
    const double shift[3] = {0, 0, 0};
    allan::detail::Lag1Block b;
    for (auto _ : state) {
        allan::detail::lag1_block_sums(u.data(), 4, 16384, 1, shift, b);
        benchmark::DoNotOptimize(b.sum[0]);
    }
    state.SetItemsProcessed(state.iterations() * 16380);
}
BENCHMARK(BM_Lag1BlockSums);

#ifdef ALLAN_EXECUTABLE
// `allan dev --stream --input F.f64` on 3e7 white samples (the file is written once, in the temp folder).
void BM_DevStreamF64(benchmark::State& state) {
    const std::string path = std::string(P_tmpdir) + "/allan_online_benchmark_" + std::to_string(getpid()) + ".f64";
    {
        const Eigen::VectorXd y = white(state.range(0));
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (f == nullptr || std::fwrite(y.data(), sizeof(double), static_cast<std::size_t>(y.size()), f) != static_cast<std::size_t>(y.size())) {
            state.SkipWithError("cannot write the .f64 file");
            return;
        }
        std::fclose(f);
    }
    const std::string command = std::string("'") + ALLAN_EXECUTABLE + "' dev --stream --input '" + path + "' >/dev/null";
    for (auto _ : state)
        if (std::system(command.c_str()) != 0) state.SkipWithError("allan dev --stream failed");
    state.SetItemsProcessed(state.iterations() * state.range(0));
    std::remove(path.c_str());
}
BENCHMARK(BM_DevStreamF64)->Arg(30000000)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
