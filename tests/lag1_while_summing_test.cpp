// The lag-1 sums made while the phase is written (Lag1WhileSumming, a PhaseObserver of make_phase_series)
// against the separate pass over the finished phase (lag1_sums, itself checked against the two-pass
// autocorrelation in noise_id_test), bit for bit, for series of one block, of whole blocks and of a partial
// last block, on 1 to 3 threads; and the curve that uses them against the one that does not.
#include <allan/detail/lag1_sums.hpp>
#include <allan/parallel.hpp>
#include <allan/variance.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using allan::DataKind;
using allan::detail::Lag1Sums;

std::vector<std::int64_t> powers_of_two_up_to(std::int64_t top) {
    std::vector<std::int64_t> ms;
    for (std::int64_t m = 1; m <= top; m *= 2) ms.push_back(m);
    return ms;
}

void expect_same_bits(const Lag1Sums<double>& a, const Lag1Sums<double>& b) {
    EXPECT_EQ(a.n, b.n);
    EXPECT_EQ(a.sum, b.sum);
    EXPECT_EQ(a.squares, b.squares);
    EXPECT_EQ(a.lagged, b.lagged);
    EXPECT_EQ(a.last, b.last);
}

TEST(Lag1WhileSumming, SameBitsAsTheSeparatePass) {
    constexpr std::int64_t block = allan::detail::samples_per_block;
    for (std::int64_t n : {std::int64_t(1000), block, block + 1, 2 * block, 3 * block + 777, 9 * block - 1}) {
        Eigen::VectorXd y = allan::test::gaussian_white(n, static_cast<std::uint64_t>(n));
        y.array() += 3e4;  // an offset, so that the shifts matter
        for (unsigned threads : {1u, 2u, 3u}) {
            SCOPED_TRACE("n = " + std::to_string(n) + ", " + std::to_string(threads) + " thread(s)");
            const allan::ScopedThreads scoped(threads);
            allan::detail::Lag1WhileSumming<double> early(powers_of_two_up_to(std::int64_t(1) << 20), 30);
            const auto observed = allan::detail::make_phase_series<double>(y, 1.0, DataKind::rate, allan::GapOptions::strict(), &early);
            const auto plain = allan::detail::make_phase_series<double>(y, 1.0, DataKind::rate);
            ASSERT_EQ(observed.points(), plain.points());
            for (std::int64_t k = 0; k < plain.points(); ++k)
                ASSERT_EQ(observed.x[static_cast<std::size_t>(k)], plain.x[static_cast<std::size_t>(k)]) << "x_" << k;

            // Every power of two up to the pass's chunk with 30 values, and nothing beyond.
            std::vector<std::int64_t> expected;
            for (std::int64_t m : powers_of_two_up_to(allan::detail::Lag1Pass<double>::chunk))
                if (n / m >= 30) expected.push_back(m);
            ASSERT_EQ(early.cluster_sizes(), expected);
            const auto separate = allan::detail::lag1_sums(plain, expected, 0);
            ASSERT_EQ(early.sums().size(), separate.size());
            for (std::size_t j = 0; j < separate.size(); ++j) {
                SCOPED_TRACE("m = " + std::to_string(expected[j]));
                expect_same_bits(early.sums()[j], separate[j]);
            }
        }
    }
}

TEST(Lag1WhileSumming, NothingForGapsOrPhaseData) {
    Eigen::VectorXd y = allan::test::gaussian_white(100000, 5);
    y(4321) = std::numeric_limits<double>::quiet_NaN();
    allan::detail::Lag1WhileSumming<double> with_gaps(powers_of_two_up_to(1024), 30);
    allan::detail::make_phase_series<double>(y, 1.0, DataKind::rate, allan::GapOptions::strict(), &with_gaps);
    EXPECT_TRUE(with_gaps.cluster_sizes().empty());
    EXPECT_TRUE(with_gaps.sums().empty());

    y(4321) = 0.5;
    allan::detail::Lag1WhileSumming<double> phase(powers_of_two_up_to(1024), 30);
    allan::detail::make_phase_series<double>(y, 1.0, DataKind::phase, allan::GapOptions::strict(), &phase);
    EXPECT_TRUE(phase.cluster_sizes().empty());
}

// The octave curve takes its lag-1 sums from the observer; a listed grid of the same m from the later pass.
// Their noise types, EDFs and intervals must agree exactly, on a series whose type changes along τ.
TEST(Lag1WhileSumming, CurveAgreesWithTheListedGridThatDoesNotUseIt) {
    const std::int64_t n = 5 * allan::detail::samples_per_block + 12345;
    Eigen::VectorXd y = allan::test::gaussian_white(n, 11);
    double walk = 0;
    for (std::int64_t k = 0; k < n; ++k) {
        walk = 0.999 * walk + 0.05 * y(k) * std::sqrt(2.0);
        y(k) += walk;  // white FM at short τ, a Gauss–Markov hump beyond
    }
    for (unsigned threads : {1u, 2u}) {
        const allan::ScopedThreads scoped(threads);
        const auto octave = allan::overlapping_avar(y, 1.0, allan::TauGrid::octave());
        std::vector<std::int64_t> ms;
        for (const auto& p : octave.points) ms.push_back(p.m);
        const auto listed = allan::overlapping_avar(y, 1.0, allan::TauGrid::explicit_list(ms));
        ASSERT_EQ(listed.points.size(), octave.points.size());
        std::vector<int> alphas;
        for (std::size_t j = 0; j < ms.size(); ++j) {
            SCOPED_TRACE("m = " + std::to_string(ms[j]));
            EXPECT_EQ(octave.points[j].alpha, listed.points[j].alpha);
            EXPECT_EQ(octave.points[j].alpha_method, listed.points[j].alpha_method);
            EXPECT_EQ(octave.points[j].edf, listed.points[j].edf);
            EXPECT_EQ(octave.points[j].ci_lo, listed.points[j].ci_lo);
            EXPECT_EQ(octave.points[j].ci_hi, listed.points[j].ci_hi);
            alphas.push_back(octave.points[j].alpha);
        }
        EXPECT_NE(alphas.front(), alphas[ms.size() / 2]) << "the series should change type along τ";
    }
}

}  // namespace
