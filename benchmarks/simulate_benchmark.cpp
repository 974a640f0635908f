// Speed of the simulator: white + random walk + Gauss–Markov + flicker, 1e7 samples; the
// normal deviates alone; a bootstrap's replicas of a flicker term with and without a shared cache; the
// inverse FFT at the sizes fft_size() chooses among; and simulate's text, shortest vs 17 digits, and
// format_g17 vs std::to_chars for the 17 digits.
// Reproduce: cmake --workflow --preset bench && build/bench/benchmarks/simulate_benchmark

#include <allan/io/g17_text.hpp>
#include <allan/detail/simulation_terms.hpp>
#include <allan/simulate.hpp>

#include <benchmark/benchmark.h>
#include <boost/random/normal_distribution.hpp>

#include <charconv>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

const allan::Model kFourTerms{{allan::WhiteNoise::from_density(3.9e-3), allan::RandomWalk::from_density(1e-5),
                               allan::GaussMarkov::from_sigma(175.4, 9.1e-3), allan::FlickerNoise::from_coefficient(1e-3)}};

// range(0) samples of `model` per iteration, from seed 1.
void simulate_each_iteration(benchmark::State& state, const allan::Model& model) {
    for (auto _ : state) {
        const Eigen::VectorXd y = allan::simulate(model, 1.0, state.range(0), 1);
        benchmark::DoNotOptimize(y.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_SimulateFourTerms(benchmark::State& state) { simulate_each_iteration(state, kFourTerms); }

void BM_SimulateFlicker(benchmark::State& state) {
    simulate_each_iteration(state, allan::Model{{allan::FlickerNoise::from_coefficient(1.0)}});
}

// Replicas of one length share a cache (the transfer function and FFT plans): as fit's bootstrap runs them.
void BM_SimulateFlickerCached(benchmark::State& state) {
    allan::SimulationCache cache;
    const allan::Model flicker{{allan::FlickerNoise::from_coefficient(1.0)}};
    std::uint64_t seed = 1;
    for (auto _ : state) {
        const Eigen::VectorXd y = allan::simulate(flicker, 1.0, state.range(0), seed++, cache);
        benchmark::DoNotOptimize(y.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_SimulateWhite(benchmark::State& state) {
    simulate_each_iteration(state, allan::Model{{allan::WhiteNoise::from_density(1.0)}});
}

// Standard normal deviates, 4096 per iteration: one call at a time, fill() in one block (as the add_* terms
// draw them), and the reference they equal bit for bit, Boost's ziggurat on a plain std::mt19937_64.
void BM_NormalDeviates(benchmark::State& state) {
    allan::NormalGenerator normal(1);
    for (auto _ : state) {
        double sum = 0;
        for (int k = 0; k < 4096; ++k) sum += normal();
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * 4096);
}

void BM_NormalDeviatesFill(benchmark::State& state) {
    allan::NormalGenerator normal(1);
    std::vector<double> block(4096);
    for (auto _ : state) {
        normal.fill(block.data(), block.size());
        benchmark::DoNotOptimize(block.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * 4096);
}

void BM_NormalDeviatesBoostOnEngine(benchmark::State& state) {
    std::mt19937_64 bits(1);
    boost::random::normal_distribution<double> ziggurat;
    for (auto _ : state) {
        double sum = 0;
        for (int k = 0; k < 4096; ++k) sum += ziggurat(bits);
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(state.iterations() * 4096);
}

// The real inverse FFT of L points (half spectrum in), plan made beforehand: the four-step plan the flicker
// term uses, and Eigen's kissfft as one transform; 2^20 against 5-smooth sizes.
std::vector<std::complex<double>> test_spectrum(std::size_t L) {
    std::vector<std::complex<double>> spectrum(L / 2 + 1);
    for (std::size_t k = 0; k < spectrum.size(); ++k) spectrum[k] = {std::sin(0.1 * static_cast<double>(k)), std::cos(0.37 * static_cast<double>(k))};
    return spectrum;
}

void BM_InverseFftFourStep(benchmark::State& state) {
    const std::vector<std::complex<double>> spectrum = test_spectrum(static_cast<std::size_t>(state.range(0)));
    std::vector<std::complex<double>> packed = spectrum;
    std::vector<double> series(static_cast<std::size_t>(state.range(0)));
    const allan::detail::FourStepTables tables(state.range(0));
    allan::detail::FlickerFft plan(tables);
    for (auto _ : state) {
        packed = spectrum;  // inverse() packs in place (a copy of L/2 points, in the figure)
        plan.inverse(packed.data(), series.data());
        benchmark::DoNotOptimize(series.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_InverseFftEigen(benchmark::State& state) {
    const std::vector<std::complex<double>> spectrum = test_spectrum(static_cast<std::size_t>(state.range(0)));
    std::vector<double> series(static_cast<std::size_t>(state.range(0)));
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::Unscaled);
    fft.inv(series.data(), spectrum.data(), state.range(0));  // the plan
    for (auto _ : state) {
        fft.inv(series.data(), spectrum.data(), state.range(0));
        benchmark::DoNotOptimize(series.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

// simulate's text: std::to_chars shortest (what it writes) against 17 significant digits (what it wrote).
void BM_TextShortest(benchmark::State& state) {
    const Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 1 << 16, 1);
    std::string out(static_cast<std::size_t>(y.size()) * 26, ' ');
    for (auto _ : state) {
        char* p = out.data();
        for (Eigen::Index k = 0; k < y.size(); ++k) {
            p = std::to_chars(p, p + 26, y(k)).ptr;
            *p++ = '\n';
        }
        benchmark::DoNotOptimize(p);
    }
    state.SetItemsProcessed(state.iterations() * y.size());
}

void BM_TextSeventeenDigits(benchmark::State& state) {
    const Eigen::VectorXd y = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 1 << 16, 1);
    std::string out(static_cast<std::size_t>(y.size()) * 26, ' ');
    for (auto _ : state) {
        char* p = out.data();
        for (Eigen::Index k = 0; k < y.size(); ++k) {
            p = std::to_chars(p, p + 26, y(k), std::chars_format::general, 17).ptr;
            *p++ = '\n';
        }
        benchmark::DoNotOptimize(p);
    }
    state.SetItemsProcessed(state.iterations() * y.size());
}

// simulate's 17-digit text: format_g17 (g17_text.hpp) against std::to_chars(general, 17), the same bytes,
// over 1e6 normal deviates (what white noise writes) and over normals × 10^U(-12, 17) (every decade).
std::vector<double> text_values(bool decades) {
    const Eigen::VectorXd normal = allan::simulate(allan::WhiteNoise::from_density(1.0), 1.0, 1000000, 1);
    std::vector<double> values(normal.data(), normal.data() + normal.size());
    if (decades)
        for (std::size_t k = 0; k < values.size(); ++k) values[k] *= std::pow(10.0, -12.0 + 29.0 * static_cast<double>((k * 7919) % 1000) / 1000.0);
    return values;
}

template <class Format>
void format_each_iteration(benchmark::State& state, Format format) {
    const std::vector<double> values = text_values(state.range(0) != 0);
    std::string out(values.size() * (allan::io::g17_max_chars + 1), ' ');
    for (auto _ : state) {
        char* p = out.data();
        for (double v : values) {
            p = format(p, v);
            *p++ = '\n';
        }
        benchmark::DoNotOptimize(p);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(values.size()));
}

void BM_Text17FormatG17(benchmark::State& state) {
    format_each_iteration(state, [](char* p, double v) { return allan::io::format_g17(p, v); });
}

void BM_Text17ToChars(benchmark::State& state) {
    format_each_iteration(state, [](char* p, double v) {
        return std::to_chars(p, p + allan::io::g17_max_chars, v, std::chars_format::general, 17).ptr;
    });
}

}  // namespace

BENCHMARK(BM_SimulateFourTerms)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateFlicker)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateFlickerCached)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateWhite)->Arg(10000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NormalDeviates);
BENCHMARK(BM_NormalDeviatesFill);
BENCHMARK(BM_NormalDeviatesBoostOnEngine);
// fft_size(1e6) = 1e6 = 2^6·5^6; 2^20; 1012500 = 2^2·3^4·5^5; 1036800 = 2^8·3^4·5^2.
BENCHMARK(BM_InverseFftFourStep)->Arg(1000000)->Arg(1 << 20)->Arg(1012500)->Arg(1036800)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InverseFftEigen)->Arg(1000000)->Arg(1 << 20)->Arg(1012500)->Arg(1036800)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TextShortest);
BENCHMARK(BM_TextSeventeenDigits);
// Arg 0: 1e6 normal deviates; 1: the same times 10^U(-12, 17).
BENCHMARK(BM_Text17FormatG17)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Text17ToChars)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
