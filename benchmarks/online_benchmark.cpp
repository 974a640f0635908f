// Streaming Allan variance (online_allan.hpp): samples pushed per second at the default exact limit
// M = 4096 on the octave grid (intervals on; curve() once at the end), and `allan dev --stream` end to end
// on a 3e7-sample .f64 file (wall time of the command, as a user runs it).
// Reproduce: cmake -B build/bench -DALLAN_BUILD_BENCHMARKS=ON && cmake --build build/bench --target online_benchmark
//            && build/bench/benchmarks/online_benchmark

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
