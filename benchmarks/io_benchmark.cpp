// Speed of the series readers (text_series.hpp, binary_series.hpp): bytes/s and values/s of a file of
// white samples written with %.17g (text) or as raw float64, read from the page cache.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/io_benchmark
// (mawk's '{s+=$1}' on the same text is the README's reference: benchmarks/README.md.)

#include <allan/io/binary_series.hpp>
#include <allan/io/text_series.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

// A file of n values in the system's temporary folder, written once per size; its bytes in `bytes`.
// `head`: text before the values (a header line).
std::string series_file(std::int64_t n, bool text, std::int64_t& bytes, const std::string& head = "") {
    const std::string path = (std::filesystem::temp_directory_path() / ("allan_io_benchmark_" + std::to_string(getpid()) + "_" +
                                                                        std::to_string(n) + (head.empty() ? "" : "_head") + (text ? ".txt" : ".f64"))).string();
    std::string data = head;
    char line[40];
    for (std::int64_t i = 0; i < n; ++i) {
        const double v = std::sin(0.7 * static_cast<double>(i)) * 1.2345;
        if (text) {
            data.append(line, static_cast<std::size_t>(std::snprintf(line, sizeof line, "%.17g\n", v)));
        } else {
            data.append(reinterpret_cast<const char*>(&v), sizeof v);
        }
    }
    std::ofstream(path, std::ios::binary) << data;
    bytes = static_cast<std::int64_t>(data.size());
    return path;
}

void BM_ReadTextSeries(benchmark::State& state) {
    std::int64_t bytes = 0;
    const std::string path = series_file(state.range(0), true, bytes);
    for (auto _ : state) {
        const allan::io::TextSeries t = allan::io::read_text_series(path);
        benchmark::DoNotOptimize(t.values[0].data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
    state.SetBytesProcessed(state.iterations() * bytes);
    std::remove(path.c_str());
}

// The same text after a header line, its column asked for by name: the header costs one line.
void BM_ReadTextSeriesByName(benchmark::State& state) {
    std::int64_t bytes = 0;
    const std::string path = series_file(state.range(0), true, bytes, "gx [rad s^-1]\n");
    for (auto _ : state) {
        const allan::io::TextSeries t = allan::io::read_text_series(path, std::vector<std::string>{"gx"});
        benchmark::DoNotOptimize(t.values[0].data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
    state.SetBytesProcessed(state.iterations() * bytes);
    std::remove(path.c_str());
}

void BM_ReadF64Series(benchmark::State& state) {
    std::int64_t bytes = 0;
    const std::string path = series_file(state.range(0), false, bytes);
    for (auto _ : state) {
        const allan::io::BinarySeries b = allan::io::read_binary_series(path, allan::io::SeriesFormat::f64);
        benchmark::DoNotOptimize(b.values[0].data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
    state.SetBytesProcessed(state.iterations() * bytes);
    std::remove(path.c_str());
}

}  // namespace

BENCHMARK(BM_ReadTextSeries)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTextSeriesByName)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadF64Series)->Arg(1000000)->Arg(30000000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
