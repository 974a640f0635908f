// The lag-1 sums made while the phase is written (Lag1WhileSumming, a PhaseObserver of make_phase_series)
// against the separate pass over the finished phase (lag1_sums, itself checked against the two-pass
// autocorrelation in noise_id_test), bit for bit, for series of one block, of whole blocks and of a partial
// last block, on 1 to 3 threads; and the curve that uses them against the one that does not.
#include <allan/detail/lag1_sums.hpp>
#include <allan/detail/prefix_sum.hpp>
#include <allan/parallel.hpp>
#include <allan/simd.hpp>
#include <allan/variance.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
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

// The block lower bound of the modified sums made from the chunks' moments (Q at the multiples of the chunk only)
// against its definition computed directly: for blocks [a, b) of whole chunks, (Σ_{[a,b)} t_j)²/(b − a) summed, with
// t_j from double-double prefix sums of the finished phase. Never above it (the rounding is subtracted), within 1e-4
// of it (the rigorous rounding bound of Q, ~N^3.5 on the random walk, is ~1e-5 of its block sums there), the same
// bits on 1 to 3 threads, on every SIMD path, and 0 at the m that are not multiples of the chunk. On white, random-walk and offset-and-drift rate data (the last two make Q large).
TEST(Lag1WhileSumming, ModifiedBoundFromTheChunksIsItsDefinition) {
    constexpr std::int64_t stride = allan::detail::Lag1Pass<double>::chunk;
    const std::int64_t n = 9 * allan::detail::samples_per_block - 1;
    Eigen::VectorXd walk = allan::test::gaussian_white(n, 31), drifting = allan::test::gaussian_white(n, 37);
    for (std::int64_t k = 1; k < n; ++k) walk(k) += walk(k - 1);
    for (std::int64_t k = 0; k < n; ++k) drifting(k) += 3e4 + 1e-4 * static_cast<double>(k);
    const std::pair<const char*, Eigen::VectorXd> inputs[] = {
        {"white", allan::test::gaussian_white(n, 29)}, {"random walk", walk}, {"offset and drift", drifting}};
    for (const auto& [name, y] : inputs) {
        // On each SIMD path the machine has (the chunks' moments), then on 2 and 3 threads.
        const std::vector<allan::SimdPath> paths = allan::available_simd_paths();
        std::vector<std::shared_ptr<const allan::detail::ModifiedSumLowerBound>> bounds(paths.size() + 2);
        for (std::size_t run = 0; run < bounds.size(); ++run) {
            const allan::ScopedSimdPath path(paths[std::min(run, paths.size() - 1)]);
            const allan::ScopedThreads scoped(run < paths.size() ? 1u : static_cast<unsigned>(run - paths.size() + 2));
            allan::detail::Lag1WhileSumming<double> early(powers_of_two_up_to(1024), 30);
            allan::detail::make_phase_series<double>(y, 1.0, DataKind::rate, allan::GapOptions::strict(), &early);
            bounds[run] = early.modified_bound();
            ASSERT_TRUE(bounds[run]);
            EXPECT_EQ(bounds[run]->stride(), stride);
        }
        const auto s = allan::detail::make_phase_series<double>(y, 1.0, DataKind::rate);
        const allan::detail::PrefixSum<double> prefix(s.x.data(), s.points());
        auto t = [&](std::int64_t j, std::int64_t m) {
            return prefix.range(j + 2 * m, j + 3 * m) - 2.0 * prefix.range(j + m, j + 2 * m) + prefix.range(j, j + m);
        };
        for (std::int64_t m : {stride, 2 * stride, 3 * stride, 4 * stride, 5 * stride}) {
            // Blocks of whole chunks up to the last chunk boundary whose + 3m is at most N_x + 1.
            const std::int64_t last = (s.points() + 1) / stride * stride - 3 * m;
            std::vector<double> terms(static_cast<std::size_t>(last));
            for (std::int64_t j = 0; j < last; ++j) terms[static_cast<std::size_t>(j)] = t(j, m);
            for (std::int64_t block : {stride, m / 2 / stride * stride + stride, m, 3 * m + 5}) {
                SCOPED_TRACE(std::string(name) + ", m = " + std::to_string(m) + ", block " + std::to_string(block));
                const std::int64_t whole = (block + stride - 1) / stride * stride;
                double definition = 0;
                for (std::int64_t a = 0; a < last; a += whole) {
                    const std::int64_t b = std::min(a + whole, last);
                    double sum = 0;
                    for (std::int64_t j = a; j < b; ++j) sum += terms[static_cast<std::size_t>(j)];
                    definition += sum * sum / static_cast<double>(b - a);
                }
                for (std::size_t run = 0; run < bounds.size(); ++run) {
                    const double bound = (*bounds[run])(m, block);
                    EXPECT_LE(bound, definition) << "run " << run;
                    EXPECT_GT(bound, (1.0 - 1e-4) * definition) << "run " << run;
                }
                // Threads change nothing: the last path's bound at 1, 2 and 3 threads.
                for (std::size_t run = paths.size(); run < bounds.size(); ++run)
                    EXPECT_EQ((*bounds[run])(m, block), (*bounds[paths.size() - 1])(m, block));
            }
        }
        EXPECT_EQ((*bounds[0])(stride - 1, stride), 0.0);
        EXPECT_EQ((*bounds[0])(stride + 1000, 1), 0.0);
        EXPECT_EQ((*bounds[0])(16 * stride, stride), 0.0);  // 3m beyond the series: no terms
    }
}

}  // namespace
