// NormalGenerator (normal_generator.hpp): its bulk fill(), operator() and uniform(), in any
// interleaving, against the independent reference of docs/design.md §2, a plain std::mt19937_64 driving
// boost::random::normal_distribution<double>, bit for bit; and the simulator's add_* terms, which draw in
// blocks, against the one-draw-at-a-time loops they replaced, driven by that reference.

#include <allan/detail/mt19937_64_blocks.hpp>
#include <allan/normal_generator.hpp>
#include <allan/detail/simulation_terms.hpp>
#include <allan/simd.hpp>
#include <allan/simulate.hpp>

#include <boost/random/normal_distribution.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace {

using allan::NormalGenerator;

std::uint64_t bits_of(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

/// std::mt19937_64 counting the words it gives.
struct CountingEngine {
    using result_type = std::uint64_t;
    static constexpr result_type min() { return std::mt19937_64::min(); }
    static constexpr result_type max() { return std::mt19937_64::max(); }
    explicit CountingEngine(std::uint64_t seed) : engine(seed) {}
    result_type operator()() { return ++words, engine(); }
    std::mt19937_64 engine;
    std::uint64_t words = 0;
};

/// The reference stream: Boost's ziggurat on a plain engine, with counts of the draws that took more
/// than one word (wedge and tail) and of those in the tail (|x| beyond the ziggurat's base, 3.44).
struct ReferenceNormals {
    explicit ReferenceNormals(std::uint64_t seed) : engine(seed) {}
    double operator()() {
        const std::uint64_t before = engine.words;
        const double x = ziggurat(engine);
        rare += engine.words - before > 1;
        tails += std::abs(x) > boost::random::detail::normal_table<double>::table_x[1];
        return x;
    }
    double uniform() { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; }  // one raw word's top 53 bits
    CountingEngine engine;
    boost::random::normal_distribution<double> ziggurat;
    std::int64_t rare = 0, tails = 0;
};

TEST(Mt19937_64Blocks, WordsAreStdMt19937_64sOnEveryPath) {
    // 1.2e8 words per path (4 seeds, 3e7 each: the default seed 5489, 0, 1 and all ones) against the
    // standard library's engine.
    for (allan::SimdPath path : allan::available_simd_paths()) {
        const allan::ScopedSimdPath scoped(path);
        for (std::uint64_t seed : {std::uint64_t(5489), std::uint64_t(0), std::uint64_t(1), ~std::uint64_t(0)}) {
            allan::detail::Mt19937_64Blocks blocks(seed);
            std::mt19937_64 reference(seed);
            std::uint64_t words[allan::detail::Mt19937_64Blocks::block];
            for (std::int64_t b = 0; b < 30000000 / 312 + 1; ++b) {
                blocks.generate(words);
                for (std::size_t j = 0; j < allan::detail::Mt19937_64Blocks::block; ++j)
                    ASSERT_EQ(words[j], reference()) << to_string(path) << ", seed " << seed << ", word " << b * 312 + static_cast<std::int64_t>(j);
            }
        }
    }
}

TEST(NormalGenerator, FillAndOneAtATimeAreBoostsZigguratOnAPlainEngineBitForBit) {
    // 1e7 deviates per seed from one long fill(), from operator(), and from the reference; then the words
    // consumed agree (the next uniform). The reference's own counts show the wedge and tail paths ran.
    constexpr std::int64_t n = 10000000, chunk = 1 << 16;
    for (std::uint64_t seed : {std::uint64_t(1), std::uint64_t(2024), std::uint64_t(0x9e3779b97f4a7c15)}) {
        ReferenceNormals reference(seed);
        NormalGenerator filled(seed), single(seed);
        std::vector<double> expected(chunk), got(chunk);
        for (std::int64_t first = 0; first < n; first += chunk) {
            for (double& x : expected) x = reference();
            filled.fill(got.data(), got.size());
            for (std::size_t j = 0; j < got.size(); ++j) {
                ASSERT_EQ(bits_of(got[j]), bits_of(expected[j])) << "seed " << seed << ", fill, draw " << first + j;
                const double x = single();
                ASSERT_EQ(bits_of(x), bits_of(expected[j])) << "seed " << seed << ", operator(), draw " << first + j;
            }
        }
        const double u = reference.uniform();
        EXPECT_EQ(bits_of(filled.uniform()), bits_of(u)) << "seed " << seed;
        EXPECT_EQ(bits_of(single.uniform()), bits_of(u)) << "seed " << seed;
        // Tail: 2·Φ(−3.4426)·n ≈ 5.8e3 expected; draws of more than one word: the fast path's rejections,
        // 1 − mean over the 128 layers of x[i+1]/x[i] = 2.76 % of n (2.76e5 ± 530).
        EXPECT_GT(reference.tails, 4000) << "seed " << seed;
        EXPECT_GT(reference.rare, 250000) << "seed " << seed;
    }
}

// A fixed opening (fills of 0 to 1025 around the 312-word blocks, single draws, uniforms), then random
// operations (std::mt19937, independent) until 1e7 deviates, against the reference draw for draw.
void check_interleaved_stream(std::uint64_t seed) {
    ReferenceNormals reference(seed);
    NormalGenerator g(seed);
    std::vector<double> got(5000);
    std::int64_t drawn = 0, op = 0;
    const auto do_fill = [&](std::size_t count) {
        g.fill(got.data(), count);
        for (std::size_t j = 0; j < count; ++j)
            ASSERT_EQ(bits_of(got[j]), bits_of(reference())) << "seed " << seed << ", operation " << op << ", fill of " << count << ", draw " << j;
        drawn += static_cast<std::int64_t>(count);
    };
    const auto do_single = [&] {
        const double x = g();
        ASSERT_EQ(bits_of(x), bits_of(reference())) << "seed " << seed << ", operation " << op << ", operator()";
        ++drawn;
    };
    const auto do_uniform = [&] {
        const double u = g.uniform();
        ASSERT_EQ(bits_of(u), bits_of(reference.uniform())) << "seed " << seed << ", operation " << op << ", uniform()";
    };
    do_fill(3), do_single(), do_fill(1000), do_uniform(), do_fill(0), do_fill(1), do_fill(311), do_uniform(), do_uniform();
    do_fill(312), do_single(), do_fill(313), do_fill(1025), do_uniform(), do_single(), do_single(), do_fill(2);
    if (::testing::Test::HasFatalFailure()) return;
    std::mt19937 choose(static_cast<std::uint32_t>(seed));
    std::uniform_int_distribution<int> kind(0, 9);
    std::geometric_distribution<int> size(1.0 / 600);
    while (drawn < 10000000) {
        ++op;
        const int k = kind(choose);
        if (k < 6) do_fill(std::min<std::size_t>(static_cast<std::size_t>(size(choose)), got.size()));
        else if (k < 9) do_single();
        else do_uniform();
        if (::testing::Test::HasFatalFailure()) return;
    }
    EXPECT_GT(reference.tails, 4000) << "seed " << seed;
    EXPECT_GT(reference.rare, 250000) << "seed " << seed;
}

TEST(NormalGenerator, InterleavedFillOperatorAndUniformAreOneStream) {
    for (allan::SimdPath path : allan::available_simd_paths()) {  // each engine path (mt19937_64_blocks.hpp)
        const allan::ScopedSimdPath scoped(path);
        for (std::uint64_t seed : {std::uint64_t(3), std::uint64_t(77)}) {
            SCOPED_TRACE(to_string(path));
            check_interleaved_stream(seed);
            if (HasFatalFailure()) return;
        }
    }
}

// The add_* loops as they were, one draw at a time, on the reference stream (simulate.hpp before blocks).
namespace one_at_a_time {

void add_white(Eigen::VectorXd& y, const allan::WhiteNoise& t, double tau0, ReferenceNormals& normal) {
    const double s = t.sample_std(tau0);
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += s * normal();
}

void add_random_walk(Eigen::VectorXd& y, const allan::RandomWalk& t, double tau0, ReferenceNormals& normal) {
    const double s = t.increment_std(tau0);
    double walk = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += walk += s * normal();
}

void add_gauss_markov(Eigen::VectorXd& y, const allan::GaussMarkov& t, double tau0, ReferenceNormals& normal) {
    const double phi = std::exp(-tau0 / t.tc);
    const double drive = t.sigma * std::sqrt(-std::expm1(-2.0 * tau0 / t.tc));
    double x = t.sigma * normal();
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        if (k > 0) x = phi * x + drive * normal();
        y(k) += x;
    }
}

void add_gm2(Eigen::VectorXd& y, const allan::SecondOrderGaussMarkov& t, double tau0, ReferenceNormals& normal) {
    const allan::detail::models::Gm2Step s = allan::detail::models::gm2_step(t, tau0);
    const double l11 = std::sqrt(std::max(s.qd11, 0.0)), l21 = l11 > 0 ? s.qd12 / l11 : 0.0;
    const double l22 = std::sqrt(std::max(s.qd22 - l21 * l21, 0.0));
    double x = t.sigma * normal(), v = t.w0 * t.sigma * normal();
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        if (k > 0) {
            const double n1 = normal(), n2 = normal();
            const double next_x = s.phi[0][0] * x + s.phi[0][1] * v + l11 * n1;
            v = s.phi[1][0] * x + s.phi[1][1] * v + l21 * n1 + l22 * n2;
            x = next_x;
        }
        y(k) += x;
    }
}

void add_flicker(Eigen::VectorXd& y, const allan::FlickerNoise& t, ReferenceNormals& normal) {
    const std::int64_t n = y.size(), L = allan::detail::fft_size(n);
    const std::vector<std::complex<double>> h = allan::detail::flicker_transfer(L);
    std::vector<std::complex<double>> spectrum(static_cast<std::size_t>(L / 2 + 1));
    const double s = t.B / std::sqrt(2.0 * static_cast<double>(L));
    for (std::size_t k = 1; k < static_cast<std::size_t>(L / 2); ++k) {
        const double a = s * normal(), b = s * normal();
        spectrum[k] = {h[k].real() * a - h[k].imag() * b, h[k].real() * b + h[k].imag() * a};
    }
    const std::size_t nyquist = static_cast<std::size_t>(L / 2);
    spectrum[nyquist] = h[nyquist] * (t.B / std::sqrt(static_cast<double>(L)) * normal());
    std::vector<double> series(static_cast<std::size_t>(L));
    const allan::detail::FourStepTables tables(L);
    allan::detail::FlickerFft(tables).inverse(spectrum.data(), series.data());
    for (std::int64_t k = 0; k < n; ++k) y(k) += series[static_cast<std::size_t>(k)];
}

void add_quantization(Eigen::VectorXd& y, const allan::Quantization& t, double tau0, ReferenceNormals& normal) {
    double previous = t.Q * normal();
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        const double next = t.Q * normal();
        y(k) += (next - previous) / tau0;
        previous = next;
    }
}

}  // namespace one_at_a_time

TEST(NormalGenerator, EveryTermDrawnInBlocksEqualsTheOneAtATimeLoopBitForBit) {
    // Each add_* on a non-zero series, against its former loop on the reference stream; then both streams
    // give the same next deviate (the same number of draws was taken).
    const allan::WhiteNoise white = allan::WhiteNoise::from_density(3.9e-3);
    const allan::RandomWalk walk = allan::RandomWalk::from_density(1e-5);
    const allan::GaussMarkov gm = allan::GaussMarkov::from_sigma(175.4, 9.1e-3);
    const allan::SecondOrderGaussMarkov gm2 = allan::SecondOrderGaussMarkov::from_sigma(2.0, 0.3, 0.2);
    const allan::FlickerNoise flicker = allan::FlickerNoise::from_coefficient(1e-3);
    const allan::Quantization quant = allan::Quantization::from_coefficient(2.0);
    const double tau0 = 0.5;
    allan::SimulationCache cache;
    for (std::int64_t n : {1, 2, 3, 1000, 100003})
        for (std::uint64_t seed : {std::uint64_t(1), std::uint64_t(99), std::uint64_t(123456789)})
            for (int term = 0; term < 6; ++term) {
                const Eigen::VectorXd start = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
                Eigen::VectorXd got = start, expected = start;
                NormalGenerator g(seed);
                ReferenceNormals reference(seed);
                switch (term) {
                    case 0: allan::detail::add_white(got, white, tau0, g), one_at_a_time::add_white(expected, white, tau0, reference); break;
                    case 1: allan::detail::add_random_walk(got, walk, tau0, g), one_at_a_time::add_random_walk(expected, walk, tau0, reference); break;
                    case 2: allan::detail::add_gauss_markov(got, gm, tau0, g), one_at_a_time::add_gauss_markov(expected, gm, tau0, reference); break;
                    case 3: allan::detail::add_gm2(got, gm2, tau0, g), one_at_a_time::add_gm2(expected, gm2, tau0, reference); break;
                    case 4: allan::detail::add_flicker(got, flicker, g, cache), one_at_a_time::add_flicker(expected, flicker, reference); break;
                    default: allan::detail::add_quantization(got, quant, tau0, g), one_at_a_time::add_quantization(expected, quant, tau0, reference);
                }
                for (Eigen::Index k = 0; k < n; ++k)
                    ASSERT_EQ(bits_of(got(k)), bits_of(expected(k))) << "term " << term << ", n " << n << ", seed " << seed << ", k " << k;
                EXPECT_EQ(bits_of(g()), bits_of(reference())) << "term " << term << ", n " << n << ", seed " << seed;
            }
}

}  // namespace
