// Noise identification (noise_id.hpp) on simulated power-law noise of known type, and its fallback.
// Stable32's own α on real data is checked in deviation_test.cpp.

#include <allan/noise_id.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>

namespace {

using allan::DataKind;
using allan::NoiseId;
using allan::NoiseIdMethod;
using namespace allan::test;

Eigen::VectorXd cumulative(const Eigen::VectorXd& v) {
    Eigen::VectorXd s(v.size());
    double total = 0;
    for (Eigen::Index k = 0; k < v.size(); ++k) s(k) = total += v(k);
    return s;
}

struct Simulated {
    const char* name;
    int alpha;
    DataKind kind;
    Eigen::VectorXd (*make)(std::uint64_t seed);
};

constexpr Eigen::Index kLength = 20000;

const Simulated kTypes[] = {
    {"white PM as phase", 2, DataKind::phase, [](std::uint64_t s) { return gaussian_white(kLength, s); }},
    {"white FM as rate", 0, DataKind::rate, [](std::uint64_t s) { return gaussian_white(kLength, s); }},
    {"white FM as phase", 0, DataKind::phase, [](std::uint64_t s) { return cumulative(gaussian_white(kLength, s)); }},
    {"random-walk FM as rate", -2, DataKind::rate, [](std::uint64_t s) { return cumulative(gaussian_white(kLength, s)); }},
    {"random-walk FM as phase", -2, DataKind::phase,
     [](std::uint64_t s) { return cumulative(cumulative(gaussian_white(kLength, s))); }},
};

TEST(NoiseId, Lag1AutocorrelationFindsEachSimulatedType) {
    // At m <= 64 at least 312 points remain: the lag-1 estimate has a standard error under 0.06, far
    // inside the ±0.25 decision band of Riley & Greenhall (2004).
    for (const Simulated& type : kTypes) {
        SCOPED_TRACE(type.name);
        for (std::uint64_t seed = 1; seed <= 10; ++seed) {
            const Eigen::VectorXd data = type.make(seed);
            for (std::int64_t m : {1, 4, 16, 64}) {
                const NoiseId id = allan::identify_noise(data, m, type.kind);
                EXPECT_EQ(id.method, NoiseIdMethod::lag1_acf);
                EXPECT_EQ(id.alpha, type.alpha) << "seed " << seed << ", m = " << m << ", rho = " << id.rho;
            }
        }
    }
}

TEST(NoiseId, DifferencingStopsAtTheLimit) {
    // Random-walk FM as phase needs two differences to reach ρ < 0.25; with a limit of one the method
    // stops there, with ρ near 1/2 (the random walk's r1 → 1).
    const Eigen::VectorXd x = cumulative(cumulative(gaussian_white(kLength, 3)));
    EXPECT_EQ(allan::identify_noise(x, 1, DataKind::phase, 3).differences, 2);
    const NoiseId limited = allan::identify_noise(x, 1, DataKind::phase, 1);
    EXPECT_EQ(limited.differences, 1);
    EXPECT_GT(limited.rho, 0.4);
}

TEST(NoiseId, FewerThanThirtyPointsFallBackToB1) {
    // 24 cluster averages: the B1 ratio decides. It is a noisy statistic at this length, so the check is
    // that the true type is the clear majority over 200 series, for white and random-walk FM.
    for (int alpha : {0, -2}) {
        std::map<int, int> votes;
        for (std::uint64_t seed = 1; seed <= 200; ++seed) {
            const Eigen::VectorXd w = gaussian_white(2400, seed);
            const NoiseId id = allan::identify_noise(alpha == 0 ? w : cumulative(w), 100, DataKind::rate);
            EXPECT_EQ(id.method, NoiseIdMethod::b1_ratio);
            ++votes[id.alpha];
        }
        EXPECT_GT(votes[alpha], 140) << "alpha " << alpha << " found in " << votes[alpha] << " of 200";
    }
}

TEST(NoiseId, BadClusterSizeThrows) {
    const Eigen::VectorXd y = gaussian_white(100, 1);
    EXPECT_THROW(allan::identify_noise(y, 0), allan::invalid_argument);
    EXPECT_THROW(allan::identify_noise(y, 51), allan::invalid_argument);
    EXPECT_NO_THROW(allan::identify_noise(y, 50));
}

// The one-pass lag-1 sums (lag1_sums.hpp) against the two-pass centred autocorrelation of the series
// built point by point, for rate and phase data far from zero, every order and several m.
TEST(NoiseIdLag1Sums, OnePassSumsGiveTheTwoPassAutocorrelation) {
    for (DataKind kind : {DataKind::rate, DataKind::phase}) {
        Eigen::VectorXd data = gaussian_white(20011, 3);
        for (Eigen::Index k = 1; k < data.size(); ++k) data(k) += 0.3 * data(k - 1);  // some correlation
        data.array() += 1e6;  // an offset the shifted sums must not lose digits to
        const auto s = allan::detail::make_phase_series<double>(data, 1.0, kind, allan::GapOptions::strict());
        for (std::int64_t m : {1, 2, 3, 8, 100, 333}) {
            allan::detail::MaskedSeries series = allan::detail::series_at(s, m);
            for (int order = 0; order <= 3; ++order) {
                SCOPED_TRACE(std::string(allan::to_string(kind)) + ", m = " + std::to_string(m) + ", order " + std::to_string(order));
                const double two_pass = allan::detail::lag1_autocorrelation(series);
                const auto sums = allan::detail::lag1_sums(s, {m}, order);
                ASSERT_EQ(sums[0].n, static_cast<std::int64_t>(series.v.size()));
                EXPECT_NEAR(allan::detail::lag1_from_sums(sums[0]), two_pass, 1e-9);
                series = allan::detail::difference(series);
            }
        }
    }
}

// R(n)'s modified sum without prefix arrays (modified_sum_sliding) against the prefix-sum form, at the
// large m where the B1 fallback asks for it.
TEST(NoiseIdLag1Sums, SlidingModifiedSumMatchesThePrefixSumForm) {
    const Eigen::VectorXd data = gaussian_white(100003, 5);
    const auto s = allan::detail::make_phase_series<double>(data, 1.0, DataKind::rate, allan::GapOptions::strict());
    const allan::detail::PrefixSum<double> prefix(s.x.data(), s.points());
    for (std::int64_t m : {1000, 3333, 20000, 33334}) {
        const auto exact = allan::detail::sum_modified(s, prefix, m);
        const auto sliding = allan::detail::modified_sum_sliding(s, m);
        EXPECT_EQ(sliding.n, exact.n);
        EXPECT_NEAR(sliding.sum / exact.sum, 1.0, 1e-12) << "m = " << m;
    }
}

}  // namespace
